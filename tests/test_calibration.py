"""rig calibrate: the search, the inputs it refuses, a recovery from a recording made by the rig,
the parameter file it writes and the named sets shipped."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from models.parameter_files import named_parameter_files, read_parameter_file
from models.parameters import ParameterError
from rig import calibration as cal
from rig import cli, experiments
from rig.lab_stand import calibration as lab_cal
from rig.study import RunRequest

DOCS = Path(__file__).resolve().parents[1] / "docs" / "calibration"


def _bowl(point):
    """A cost landscape with a known minimum: figures that hit (2, 3) at x = 0.3, y = 0.7."""
    return {"f": 2.0 + (point["x"] - 0.3), "g": 3.0 + 2.0 * (point["y"] - 0.7)}


_CALLS = {"n": 0}


def _interrupted_after_three(point):
    _CALLS["n"] += 1
    if _CALLS["n"] > 3:
        raise KeyboardInterrupt
    return _bowl(point)


def _search(tmp_path, func, budget=40, method="local"):
    free = [cal.Free("x", 0.0, 1.0), cal.Free("y", 0.0, 1.0)]
    targets = {"f": 2.0, "g": 3.0}
    log = cal.EvaluationLog(tmp_path / "log.csv", free, targets)
    try:
        return cal.search(func, free, targets, {"x": 0.9, "y": 0.1}, log, tmp_path / "store.jsonl",
                          budget=budget, workers=1, method=method), log
    finally:
        log.close()


def test_search_finds_a_known_minimum_and_logs_every_evaluation(tmp_path):
    result, log = _search(tmp_path, _bowl)
    assert abs(result.values["x"] - 0.3) < 2e-3 and abs(result.values["y"] - 0.7) < 2e-3
    assert result.best["cost"] < 1e-5 and not result.interrupted
    lines = (tmp_path / "log.csv").read_text().strip().splitlines()
    assert len(lines) == 1 + result.evaluations == 1 + len(log.rows) and result.evaluations <= 40
    assert {r["stage"] for r in log.rows} == {"design", "local"}


def test_differential_evolution_spends_the_budget_by_generations(tmp_path):
    result, log = _search(tmp_path, _bowl, budget=45, method="evolution")   # population 9: 5 generations
    assert result.evaluations == 45 and {r["stage"] for r in log.rows} == {"design", "evolution"}
    assert result.best["cost"] < 0.02 and result.best["cost"] == min(r["cost"] for r in log.rows)


def test_ctrl_c_keeps_the_best_so_far(tmp_path):
    _CALLS["n"] = 0
    result, log = _search(tmp_path, _interrupted_after_three)
    assert result.interrupted and len(log.rows) == 2   # chunks of 2 points: the one in flight is not booked
    assert result.best["cost"] == min(r["cost"] for r in log.rows)


@pytest.mark.parametrize("argv, named", [
    (["--target", "block_dominant_hzz=4", "--free", "m_s"], "block_dominant_hzz"),
    (["--target", "block_dominant_hz=fast", "--free", "m_s"], "block_dominant_hz=fast"),
    (["--target", "block_dominant_hz=4", "--free", "m_ss"], "m_ss"),
    (["--target", "block_dominant_hz=4", "--free", "m_s=-0.1:0.2"], "m_s=-0.1:0.2"),
    (["--target", "block_dominant_hz=4", "--free", "m_s=0.2:0.1"], "m_s=0.2:0.1"),
    (["--target", "block_dominant_hz=4", "--free", "omega_un"], "omega_un"),      # 0: bounds needed
    (["--target", "block_dominant_hz=4"], "--free"),
    (["--target", "block_dominant_hz", "--free", "m_s"], "block_dominant_hz"),    # no value, no recording
    (["--target", "block_dominant_hz=4", "--free", "m_s", "--budget", "2"], "--budget 2"),
    (["--target", "laser_dominant_hz", "--free", "m_s", "--recording", "nofile.csv"], "nofile.csv"),
])
def test_bad_input_exits_2_naming_it(tmp_path, capsys, argv, named):
    code = cli.main(["calibrate", "case3", "--out", str(tmp_path / "out"), *argv])
    err = capsys.readouterr().err
    assert code == 2 and named in err and err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "out").exists()   # nothing half-written


def test_every_scalar_figure_of_a_case_can_be_a_target():
    exp = experiments.get("case4")   # exciter on, compliant frame: every measure present
    # 1 s: a record whose line spectrum resolves the rotor's own line (segments of 1/6 s or more)
    setup = exp.setup({}, None, 1.0)
    run = exp.run(RunRequest(setup.params, setup.options, 1.0, progress=lambda f, m: None))
    scalars = {k for k, v in run.measured.items() if isinstance(v, (int, float)) and not isinstance(v, bool)}
    assert scalars == set(lab_cal.MEASURED)
    figures = lab_cal.figures_of(run, lab_cal.CASES[4])
    assert set(figures) <= set(lab_cal.FIGURES) and set(lab_cal.STATIC) <= set(figures)


def test_recovers_a_value_from_a_recording_made_by_the_rig(tmp_path, capsys):
    true_m_s = 0.085
    exp = experiments.get("case3")
    setup = exp.setup({"frame": "rigid", "m_s": true_m_s}, None, 6.0)
    run = exp.run(RunRequest(setup.params, setup.options, 6.0, progress=lambda f, m: None))
    rec = tmp_path / "measured.csv"   # the laser at 500 Hz, in mm, as a measurement might come
    np.savetxt(rec, np.column_stack([run.time_s[::4], 1e3 * run["laser_block_m"][::4]]), delimiter=",",
               header="time_s,laser_block_mm", comments="")
    out = tmp_path / "cal"
    code = cli.main(["calibrate", "case3", "--recording", str(rec), "--target", "laser_dominant_hz",
                     "--free", "m_s=0.07:0.1", "--set", "frame=rigid", "--budget", "9", "--initial", "4",
                     "--workers", "1", "--out", str(out)])
    assert code == 0, capsys.readouterr().err
    pf = read_parameter_file(out / "calibrated.toml")
    m_s, source = pf.values["m_s"]
    assert abs(m_s - true_m_s) / true_m_s < 0.03, m_s
    assert source.startswith("calibrated to recording measured.csv (laser_dominant_hz=")
    assert "by rig calibrate on" in source
    loaded = exp.setup({}, out / "calibrated.toml", None)
    assert loaded.params["m_s"] == m_s and loaded.options["frame"] == "rigid"
    assert len((out / "evaluations.csv").read_text().strip().splitlines()) == 1 + 9   # Table 1 included
    table = (out / "table.md").read_text()
    assert "| `laser_dominant_hz` |" in table and "| `m_s` | 0.14 kg |" in table
    capsys.readouterr()
    assert cli.main(["show", "case3", "--params", str(out / "calibrated.toml")]) == 0
    shown = capsys.readouterr().out
    assert "calibrated to recording measured.csv" in shown and f"{m_s:.6g}" in shown


def test_named_sets_load_and_say_what_they_were_fitted_to(capsys):
    named = named_parameter_files()
    assert {"calibrated-figs579", "calibrated-eigenfrequencies"} <= set(named)
    for name in ("calibrated-figs579", "calibrated-eigenfrequencies"):
        made = DOCS / name / "calibrated.toml"   # what the documented command wrote, shipped unchanged
        assert named[name].read_text() == made.read_text()
        pf = read_parameter_file(name)
        assert "calibrated to" in pf.note and pf.experiment
        calibrated = [k for k, (v, s) in pf.values.items() if s.startswith("calibrated to")]
        assert calibrated and all(math.isfinite(v) for v, _ in pf.values.values())
        setup = experiments.get(pf.experiment).setup({}, name, None)
        assert all(setup.params[k] == pf.values[k][0] for k in pf.values)
        assert cli.main(["show", pf.experiment, "--params", name]) == 0
        assert pf.note in capsys.readouterr().out
        other = "case3" if pf.experiment != "case3" else "case7"   # the set of another case: only with --force
        with pytest.raises(ParameterError, match=f"written for {pf.experiment}.*--force"):
            experiments.get(other).setup({}, name, None)
        assert experiments.get(other).setup({}, name, None, force=True).forced.startswith(f"--params {name} of")


def test_the_tables_of_docs_calibration_are_those_the_outputs_give():
    import importlib.util
    spec = importlib.util.spec_from_file_location("tables", DOCS.parents[1] / "scenarios" / "calibration_tables.py")
    tables = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tables)
    text = tables.DOC.read_text()
    assert text.count("<!-- table: ") == 2 and tables.rewritten(text) == text
