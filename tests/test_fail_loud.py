"""Issue 21, the examples the fuzz table (tests/fuzz_table_inputs.py) does not judge by its exit
code alone: units converted, fits refused, work limits and --yes, Exudyn's own errors as
failed runs, measures a sample rate cannot give reported as not available, a killed
calibration's folder."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from models.parameters import ParameterError, parse_assignments
from rig import cli, experiments

ROOT = Path(__file__).resolve().parents[1]


def _setup(tmp_path, name, text):
    (tmp_path / "p.toml").write_text(text)
    return experiments.get(name).setup({}, tmp_path / "p.toml", None)


def test_units_in_a_parameter_file_are_converted_or_refused(tmp_path):
    s = _setup(tmp_path, "case4", '[parameters]\nk1 = { value = 0.4, unit = "kN/m" }\n'
               'omega_un = { value = 12000, unit = "rpm" }\nsensor_rate = { value = 1, unit = "kHz" }\n')
    assert s.params["k1"] == pytest.approx(400.0) and "given as 0.4 kN/m" in s.params.parameter("k1").source
    assert s.params["omega_un"] == pytest.approx(12000 * 2 * np.pi / 60) and s.params["sample_rate"] == 1000.0
    for unit, why in (("kg", "another quantity"), ("Hz", "counts angles otherwise"), ("blorg", "not known")):
        with pytest.raises(ParameterError, match=why):
            _setup(tmp_path, "case4", f'[parameters]\nk1 = {{ value = 1, unit = "{unit}" }}\n' if unit != "Hz" else
                   '[parameters]\nomega_un = { value = 200, unit = "Hz" }\n')
    with pytest.raises(ParameterError, match="N or N m"):   # a unit that follows an option: its own only
        _setup(tmp_path, "lugre-run", '[parameters]\nu0 = { value = 1, unit = "kN" }\n')


@pytest.mark.parametrize("text, why", [("[parameters]\nk1 = true\n", "must be a number, got bool"),
                                       ('[parameters]\nk1 = "400"\n', "must be a number, got str"),
                                       ("parameters = 5\n", "must be a table"),
                                       ('options = ["full"]\n', "must be a table"),
                                       ("[parameters]\nk1 = " + "[" * 3000 + "]" * 3000 + "\n", "nested too deeply")])
def test_a_parameter_file_of_the_wrong_shape_is_refused(tmp_path, text, why):
    with pytest.raises(ParameterError, match=why):
        _setup(tmp_path, "case4", text)


def test_a_named_pipe_is_refused_without_opening_it(tmp_path):
    os.mkfifo(tmp_path / "p.toml")   # opening it would block until a writer came
    with pytest.raises(ParameterError, match="not a regular file"):
        experiments.get("case4").setup({}, tmp_path / "p.toml", None)


def test_twice_the_same_setting_or_target_is_refused():
    with pytest.raises(ParameterError, match="k1 is given twice"):
        parse_assignments(["k1=400", "k1=300"])
    from rig.calibration import parse_targets
    with pytest.raises(ParameterError, match="given twice"):
        parse_targets(["block_dominant_hz=4", "block_dominant_hz=5"], ["block_dominant_hz"])


def test_a_fit_the_data_do_not_determine_is_refused():
    from models.friction_fit import FitError, check_fit, fit_stribeck
    from models.lugre import steady_friction

    v = np.linspace(0.01, 0.3, 30)
    F = steady_friction(v, 0.3, 0.5, 0.05, 0.1) + 0.002 * np.random.default_rng(0).normal(size=30)
    check_fit(fit_stribeck(v, F), v, F)   # a clean fit passes
    flat = np.full(30, 0.3)
    with pytest.raises(FitError, match="not finite"):
        check_fit(fit_stribeck(v, flat), v, flat)
    two = np.r_[np.full(10, 0.1), np.full(10, 0.2)]
    F2 = 0.3 + 0.001 * np.arange(20)
    with pytest.raises(FitError, match="not determined|not physical|not finite"):
        check_fit(fit_stribeck(two, F2), two, F2)


def test_a_run_beyond_the_limits_is_refused_and_yes_raises_them():
    from rig import limits

    with pytest.raises(ParameterError, match=r"sample_rate = 1e\+09 Hz .*--yes allows up to 2e\+07"):
        limits.check_run_size(1e9, 1.0)
    with pytest.raises(ParameterError, match="steps"):
        limits.check_run_size(1000.0, 100.0, h=1e-6)
    limits.check_run_size(2000.0, 20.0, h=2.5e-4)   # the defaults pass
    limits.allow_large()
    try:
        limits.check_run_size(1e6, 5.0)            # 5e6 samples: allowed with --yes ...
        with pytest.raises(ParameterError, match="more than the 2e\\+07"):
            limits.check_run_size(1e9, 1.0)        # ... but not without end
    finally:
        limits.allow_large(False)


def test_sweep_points_are_counted_not_built():
    from rig.sweep_cli import check_point_count, point_count

    axes = {"k1": range(10 ** 6), "k2": range(10 ** 6)}   # lengths only: nothing is built
    assert point_count(axes) == 10 ** 12 and point_count({"a": range(5), "b": range(5)}, zipped=True) == 5
    t0 = time.perf_counter()
    with pytest.raises(ParameterError, match="1e\\+12 points"):
        check_point_count(point_count(axes), yes=True)
    assert time.perf_counter() - t0 < 0.1


def test_exudyn_solver_errors_are_failed_runs(tmp_path, capsys, monkeypatch):
    """Exudyn's own exception (a singular Jacobian, as at m = 1e-4 kg) is a failed run: exit 3,
    one line with the time and Exudyn's words, nothing written."""
    import exudyn as exu

    from rig import engine

    def singular(solver, mbs, ss):
        raise exu.SolverError("CSolverBase::Newton: System Jacobian seems to be singular / not invertible!")
    monkeypatch.setattr(engine, "_solve_steps", singular)
    code = cli.main(["run", "lugre-run", "--duration", "0.05", "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 3 and "Traceback" not in "".join(err)
    assert err[-1].startswith("error: Exudyn's GeneralizedAlpha solver stopped at t = 0 s: CSolverBase::Newton")
    assert not (tmp_path / "o").exists()


def test_a_low_sample_rate_runs_and_says_what_it_cannot_measure(tmp_path):
    """case 4 at 100 Hz (the least its stick-slip figures need): it runs, and the lines at
    100/200 Hz and the synchronous amplitudes are not available, with the reason."""
    out = experiments.run("case4", {"sensor_rate": 100}, duration=1.0, out=tmp_path, progress=None)
    m = out.summary["measured"]
    assert np.isfinite(m["block_dominant_hz"]) and m["laser_line_200hz_above_floor_db"] is None
    assert "Nyquist" in m["not_available"]["block_x_synchronous_amplitude_um"]
    assert any(n.startswith("not measured at 100 Hz") for n in out.summary["notes"])
    assert (out.folder / "figure.png").exists() and (out.folder / "run.rrd").exists()


_CALIBRATE = ["calibrate", "case3", "--target", "block_dominant_hz=3", "--free", "m_s", "--duration", "0.3",
              "--budget", "7", "--initial", "4", "--workers", "1", "--out", "cal"]


def test_a_killed_calibration_leaves_no_folder_and_its_rerun_resumes(tmp_path):
    """kill -9 of ``rig calibrate`` mid-search: no visible folder (only a hidden, unlocked
    stage); the same command again removes the stage, resumes the finished points from the
    store and writes the folder."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    p = subprocess.Popen([sys.executable, "-m", "rig", *_CALIBRATE], cwd=tmp_path, env=env,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.monotonic() + 240
    stage = []
    while time.monotonic() < deadline and p.poll() is None:
        stage = [s for s in tmp_path.glob(".cal.partial-*") if (s / "evaluations.csv").exists()
                 and len((s / "evaluations.csv").read_text().splitlines()) >= 3]   # two evaluations booked
        if stage:
            break
        time.sleep(0.2)
    os.killpg(p.pid, signal.SIGKILL)
    p.wait(timeout=30)
    assert stage, "the calibration ended before it could be killed"
    assert not (tmp_path / "cal").exists() and stage[0].exists()   # what the kill left: hidden
    stores = list((tmp_path / ".cache").glob("calibrate-case3-*.sweep"))
    assert len(stores) == 1 and len(list((stores[0] / "parts").glob("*.parquet"))) >= 2   # the finished points
    os.chdir(tmp_path)
    try:
        assert cli.main(_CALIBRATE) == 0
    finally:
        os.chdir(ROOT)
    assert not stage[0].exists() and not list(tmp_path.glob(".cal.*"))
    assert (tmp_path / "cal" / "calibrated.toml").exists()
    rows = (tmp_path / "cal" / "evaluations.csv").read_text().splitlines()
    assert len(rows) == 1 + 7
