"""The drawing helper (rig.drawer): the figure and the recording it writes from a run's folder
are those the run draws itself; a helper that fails leaves the run to draw them."""
import shutil

import numpy as np
import pytest
from PIL import Image
from rerun.chunk import RrdReader

from rig import experiments
from rig.drawer import Drawer
from rig.run import Run


def _recording(path):
    """A recording's content: per chunk its entity and columns, without row ids and log times."""
    out = []
    for chunk in RrdReader(str(path)).store().stream().to_chunks():
        batch = chunk.to_record_batch()
        cols = {n: batch.column(n).to_pylist() for n in batch.schema.names
                if n not in ("rerun.controls.RowId", "log_time")}
        out.append((str(chunk.entity_path), chunk.is_static, sorted(cols), repr(sorted(cols.items()))))
    return sorted(out)


def _pixels(path):
    return np.asarray(Image.open(path).convert("RGB"))


@pytest.mark.parametrize("name, duration", [("case4", 1.0), ("shaft-run", 2.0), ("lugre-run", 1.0)])
def test_the_helper_draws_what_the_run_draws(tmp_path, name, duration):
    own = experiments.run(name, duration=duration, out=tmp_path / "own", progress=None).folder
    aside = tmp_path / "aside"
    aside.mkdir()
    for f in ("signals.parquet", "summary.json"):
        shutil.copy(own / f, aside / f)
    drawer = Drawer(Run.load(own).rig)
    try:
        assert drawer.draw(aside) == [], drawer.failures
    finally:
        drawer.close()
    assert np.array_equal(_pixels(aside / "figure.png"), _pixels(own / "figure.png"))
    assert _recording(aside / "run.rrd") == _recording(own / "run.rrd")


def test_a_helper_that_cannot_draw_says_why_and_the_run_draws_itself(tmp_path, capsys):
    run = experiments.run("case3", duration=0.5, out=tmp_path / "own", progress=None).result
    drawer = Drawer("lab-stand")
    drawer.proc.kill()                  # a helper that died (killed, out of memory, ...)
    drawer.proc.wait()
    try:
        run.save(tmp_path, drawer)
    finally:
        drawer.close()
    assert set(drawer.failures) == {"figure", "recording"} and all(drawer.failures.values())
    assert "helper failed" in capsys.readouterr().err
    assert _pixels(tmp_path / "figure.png").shape[0] > 500 and (tmp_path / "run.rrd").stat().st_size > 10_000


def test_a_helper_given_no_work_ends_and_close_ends_one_still_running(tmp_path):
    drawer = Drawer("lab-stand")
    drawer.proc.stdin.close()           # the run needed no drawing: EOF
    assert drawer.proc.wait(timeout=60) == 0
    drawer.close()
    busy = Drawer("lab-stand")
    busy.close()                        # killed while it prepares (an interrupted run)
    assert busy.proc.returncode is not None


def test_a_long_run_is_drawn_in_its_own_process(tmp_path, monkeypatch):
    import rig.run as run_module
    run = experiments.run("case3", duration=0.5, out=tmp_path / "own", progress=None).result
    monkeypatch.setattr(run_module, "DRAW_ASIDE_MAX_BYTES", 1000)   # this short run counts as long
    drawer = Drawer("lab-stand")
    run.save(tmp_path, drawer)
    assert drawer.proc.returncode is not None and drawer.failures == {}   # ended unused
    assert (tmp_path / "figure.png").exists() and (tmp_path / "run.rrd").exists()
