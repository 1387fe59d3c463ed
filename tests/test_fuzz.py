"""Bad input is refused before any work, clearly, and destroys nothing: the generated table of
``tests/fuzz_table.py`` (command lines of the three rigs and ``rig fit``, run in-process, and
API calls), each asserted to give exit 2 / ParameterError with a message naming the input, no
traceback, no hang, no simulation started and no file created, changed or removed."""
import os
import subprocess
import sys
from pathlib import Path

import pytest
from fuzz_table import Case, api_cases, cli_cases, guard, try_case

CLI, API = cli_cases(), api_cases()


def _judge(cases, tmp_path):
    bad = []
    with guard():
        for i, case in enumerate(cases):
            outcome = try_case(case, tmp_path / f"c{i}")
            if outcome.kind != "ok":
                bad.append(f"{outcome.kind}: {case.label}: {outcome.detail}")
    return bad


def test_the_table_is_large_and_covers_every_rig():
    assert len(CLI) + len(API) >= 300
    cmds = [c.argv for c in CLI]
    for rig_exp in ("case4", "shaft-run", "lugre-run"):
        assert sum(rig_exp in argv for argv in cmds) >= 40
    assert sum(argv[0] == "fit" for argv in cmds) >= 20
    assert len(API) >= 200


@pytest.mark.parametrize("part", range(4))
def test_bad_command_lines_are_refused_cleanly(part, tmp_path):
    bad = _judge(CLI[part::4], tmp_path)
    assert not bad, f"{len(bad)} of {len(CLI[part::4])}:\n" + "\n".join(bad[:30])


@pytest.mark.parametrize("part", range(2))
def test_bad_api_calls_are_refused_cleanly(part, tmp_path):
    bad = _judge(API[part::2], tmp_path)
    assert not bad, f"{len(bad)} of {len(API[part::2])}:\n" + "\n".join(bad[:30])


def test_the_harness_catches_what_it_looks_for(tmp_path):
    """A good line is not 'refused'; a file written is seen; a traceback is seen."""
    ok = try_case(Case("good", ["list"], names=("x",)), tmp_path / "a")
    assert ok.kind == "wrong-exit"
    wrote = try_case(Case("writes", call=lambda: Path("new.txt").write_text("x")), tmp_path / "b")
    assert wrote.kind == "wrong-exit" or wrote.kind == "files"
    boom = try_case(Case("boom", call=lambda: 1 / 0), tmp_path / "c")
    assert boom.kind == "traceback"
    with guard():
        ran = try_case(Case("runs", ["run", "lugre-run", "--duration", "0.01", "--out", "o"], names=("x",)),
                       tmp_path / "d")
    assert ran.kind == "ran"


@pytest.mark.parametrize("argv, word", [(["run", "case4", "--set", "k1=inf"], "k1")])
def test_real_exit_code_and_one_line(argv, word, tmp_path):
    """The installed entry point (a subprocess, as a user runs it): exit 2, one line."""
    p = subprocess.run([sys.executable, "-m", "rig", *argv], cwd=tmp_path, capture_output=True, text=True,
                       env={**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1])}, timeout=120)
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and word in lines[0] and "Traceback" not in p.stderr
    assert list(tmp_path.iterdir()) == []
