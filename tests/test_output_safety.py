"""Outputs never destroy: a file, the input or a foreign folder at the output path is refused
before any work; only an earlier output is replaced; write errors (full disk, no permission)
give one line and leave nothing; killed runs' staging folders go at the next run; concurrent
commits into one folder take turns."""
import errno
import math
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from rig import output
from rig.cli import main

ROOT = Path(__file__).resolve().parents[1]


def _csv(path: Path) -> Path:
    rows = [(0.01 * (i + 1), 0.3 + 0.2 * math.exp(-((0.01 * (i + 1)) / 0.05) ** 2) + 0.001 * (i % 3))
            for i in range(30)]
    path.write_text("v,F\n" + "".join(f"{a},{b}\n" for a, b in rows))
    return path


def _tree(root: Path) -> set:
    return {str(p.relative_to(root)) for p in root.rglob("*")}


def test_fit_never_over_its_input(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    data = _csv(tmp_path / "data.csv")
    text = data.read_text()
    assert main(["fit", "data.csv", "--out", "data.csv"]) == 2
    assert "data.csv" in capsys.readouterr().err and data.read_text() == text
    assert main(["fit", "data.csv", "--out", "."]) == 2       # the folder that holds it
    assert data.read_text() == text and _tree(tmp_path) == {"data.csv"}


def test_only_an_earlier_output_is_replaced(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _csv(tmp_path / "data.csv")
    assert main(["fit", "data.csv", "--out", "fit"]) == 0
    first = (tmp_path / "fit" / "fit.json").stat().st_ino
    assert main(["fit", "data.csv", "--out", "fit"]) == 0       # an earlier fit: replaced
    assert (tmp_path / "fit" / "fit.json").stat().st_ino != first
    (tmp_path / "fit" / "notes.txt").write_text("mine")
    assert main(["fit", "data.csv", "--out", "fit"]) == 2       # now it holds a user's file
    assert "notes.txt" in capsys.readouterr().err and (tmp_path / "fit" / "notes.txt").exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


@pytest.mark.parametrize("err", [errno.ENOSPC, errno.EACCES, errno.EROFS])
def test_write_errors_give_one_line_and_leave_nothing(err, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _csv(tmp_path / "data.csv")

    def fail(*a, **k):
        raise OSError(err, os.strerror(err))
    monkeypatch.setattr("rig.lugre.fit.save_figure", fail)
    assert main(["fit", "data.csv", "--out", "fit"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "fit" in lines[0] and os.strerror(err) in lines[0] and "nothing written" in lines[0]
    assert _tree(tmp_path) == {"data.csv"}


def test_commit_error_leaves_nothing_and_keeps_the_old_run(tmp_path, monkeypatch):
    """EACCES at the rename that commits: the stage goes, the earlier folder stays."""
    with output.run_folder(tmp_path / "exp", "a") as rf:
        (rf.stage / "x").write_text("1")
    real = os.replace

    def refuse(src, dst):
        if ".partial-" in str(src):
            raise PermissionError(errno.EACCES, "Permission denied")
        return real(src, dst)
    monkeypatch.setattr(os, "replace", refuse)
    with pytest.raises(output.OutputError, match="Permission denied; nothing written"):
        with output.run_folder(tmp_path / "exp", "b") as rf:
            (rf.stage / "x").write_text("2")
    assert _tree(tmp_path) == {"exp", "exp/a", "exp/a/x", "exp/latest"}


def test_concurrent_commits_take_turns(tmp_path):
    """40 threads commit into one run folder and 40 onto one replaced target at once: no
    error, no stray folder, every run kept under its own name, ``latest`` valid."""
    errors = []

    def run(i):
        try:
            with output.run_folder(tmp_path / "exp", "same") as rf:
                (rf.stage / "i").write_text(str(i))
            with output.staged_folder(tmp_path / "fit", replaces={"i"}) as stage:
                (stage / "i").write_text(str(i))
        except Exception as e:  # noqa: BLE001 - counted
            errors.append(e)
    threads = [threading.Thread(target=run, args=(i,)) for i in range(40)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    runs = [p for p in (tmp_path / "exp").iterdir() if p.name != "latest"]
    assert len(runs) == 40 and sorted(int((p / "i").read_text()) for p in runs) == list(range(40))
    assert (tmp_path / "exp" / "latest").resolve().parent == (tmp_path / "exp").resolve()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["exp", "fit"]
    assert [p.name for p in (tmp_path / "fit").iterdir()] == ["i"]


_HOLD = """
import sys, time
from rig import output
with output.run_folder(sys.argv[1], "held") as rf:
    (rf.stage / "part").write_text("half")
    print(rf.stage, flush=True)
    time.sleep(60)
"""


def test_kill_9_of_a_run_leaves_nothing_after_the_next_run(tmp_path):
    """kill -9 and SIGTERM of runs (subprocesses) leave their staging folders; a process
    still running keeps its own; the next run into that folder removes the dead ones."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    procs = [subprocess.Popen([sys.executable, "-c", _HOLD, str(tmp_path / "exp")], stdout=subprocess.PIPE,
                              text=True, env=env) for _ in range(3)]
    stages = [Path(p.stdout.readline().strip()) for p in procs]
    assert all(s.is_dir() for s in stages)
    procs[0].send_signal(signal.SIGKILL)
    procs[1].send_signal(signal.SIGTERM)
    for p in procs[:2]:
        p.wait(timeout=30)
    try:
        with output.run_folder(tmp_path / "exp", "next") as rf:
            (rf.stage / "x").write_text("1")
        assert not stages[0].exists() and not stages[1].exists()
        assert stages[2].exists()                      # alive: not touched
    finally:
        procs[2].kill()
        procs[2].wait(timeout=30)
    with output.run_folder(tmp_path / "exp", "again") as rf:
        pass
    assert sorted(_tree(tmp_path)) == ["exp", "exp/again", "exp/latest", "exp/next", "exp/next/x"]


def test_kill_9_of_rig_run(tmp_path):
    """The real command: ``rig run lugre-run`` killed with -9 mid-run; the next run into the
    same --out leaves only the finished run and ``latest``."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    p = subprocess.Popen([sys.executable, "-m", "rig", "run", "lugre-run", "--duration", "600", "--out", "out"],
                         cwd=tmp_path, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while not list(tmp_path.glob("out/.*partial-*")) and time.monotonic() < deadline:
        time.sleep(0.05)
    p.kill()
    p.wait(timeout=30)
    assert list(tmp_path.glob("out/.*partial-*"))    # what the kill left
    os.chdir(tmp_path)
    try:
        assert main(["run", "lugre-run", "--duration", "0.05", "--out", "out"]) == 0
    finally:
        os.chdir(ROOT)
    left = sorted(str(q.relative_to(tmp_path)) for q in tmp_path.glob("out/**/.*"))
    assert left == []
    assert sorted(q.name for q in (tmp_path / "out" / "lugre-run").iterdir())[-1] == "latest"
