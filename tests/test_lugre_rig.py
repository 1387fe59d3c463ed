"""The Exudyn LuGre rigs against an independent scipy reference of the same ODE, and runs."""
import json
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from models.friction_materials import NAMED_SETS, lugre_from_set
from models.lugre import StaticStribeck
from models.parameters import ParameterError
from rig.cli import main
from rig.experiments import run as run_experiment
from rig.experiments import get
from rig.lugre.rig import Drive, Oscillator, simulate

CANUDAS = lugre_from_set(NAMED_SETS["Canudas1995"]())
NBR = lugre_from_set(NAMED_SETS["NBR"]())


def reference_pull(p, inertia, c, k, r, Omega, t, u=lambda tt: 0.0):
    """The rig's equations written out again from the paper, solved by LSODA (tight)."""
    def f(tt, y):
        q, qd, z = y
        v = r * qd
        g = (p.Fc + (p.Fs - p.Fc) * math.exp(-(v / p.vs) ** 2)) / p.sigma0
        zd = v - abs(v) * z / g
        F = p.sigma0 * z + p.sigma1 * zd + p.sigma2 * v
        return [qd, (u(tt) - k * (q - Omega * tt) - c * (qd - Omega) - r * F) / inertia, zd]
    sol = solve_ivp(f, (0, t[-1]), [0, 0, 0], method="LSODA", t_eval=t, rtol=1e-10,
                    atol=[1e-12, 1e-11, 1e-14])
    assert sol.success
    return sol.y


def test_pull_test_matches_reference_canudas():
    """Mass 1 kg, k = 2 N/m dragged at 0.1 m/s (Canudas 1995): stick-slip.
    Tolerance: 2e-5 m on x (stroke ~1 m) and 2 % of Fs on F outside the slip onsets."""
    res = simulate(CANUDAS, Oscillator(1.0, 0.0, 2.0), Drive("pull", Omega=0.1), 12.0)
    q, qd, z = reference_pull(CANUDAS, 1.0, 0.0, 2.0, 1.0, 0.1, res.t)
    assert np.max(np.abs(res.q - q)) < 2e-5
    assert np.max(np.abs(res.z - z)) < 2e-2 * CANUDAS.z_bound()
    assert res.qd.max() > 0.15 and np.mean(np.abs(res.qd) < 1e-3) > 0.2   # it does stick-slip


def test_shaft_matches_reference_nbr():
    """Torsional shaft (j = 0.01, k_s = 0.02, r = 0.1) with NBR friction, end at 1 rad/s."""
    body = Oscillator.shaft(0.01, 0.0, 0.02, 0.1)
    res = simulate(NBR, body, Drive("pull", Omega=1.0), 10.0)
    q, qd, z = reference_pull(NBR, 0.01, 0.0, 0.02, 0.1, 1.0, res.t)
    assert np.max(np.abs(res.q - q)) < 1e-4                  # rad, on a stroke of 10 rad
    assert np.max(np.abs(res.v - 0.1 * qd)) < 5e-3           # m/s, peaks 0.22 m/s


def test_shaft_under_torque_program_matches_reference():
    """Applied torque 0.03 sin(2 pi 100 t/60) N m (above r Fs = 0.018 N m): slip with
    reversals. Step 5e-5 s (the default 2e-4 s is 4x coarser: see findings_lugre.md)."""
    body = Oscillator.shaft(0.01, 0.0, 0.0, 0.1)
    drive = Drive("force", u_amp=0.03, n_rpm=100.0)
    res = simulate(NBR, body, drive, 3.0, h=5e-5)
    u = lambda tt: 0.03 * math.sin(2 * math.pi * 100.0 / 60.0 * tt)
    q, qd, z = reference_pull(NBR, 0.01, 0.0, 0.0, 0.1, 0.0, res.t, u)
    assert np.ptp(q) * 0.1 > 1000 * NBR.z_bound()            # it slides (2 mm at the journal)
    assert np.max(np.abs(res.q - q)) < 1e-3 * np.ptp(q)
    assert np.max(np.abs(res.z)) <= NBR.z_bound() * (1 + 1e-6)


def test_imposed_velocity_reaches_eq5_and_z_is_exudyn_coordinate():
    res = simulate(NBR, Oscillator(1.0, 0.0, 0.0), Drive("velocity", v_mean=0.2), 2e-4,
                   dt_out=1e-7, h=2.5e-8)
    assert res.F[-1] == pytest.approx(float(NBR.steady_force(0.2)), rel=1e-5)
    assert res.info["stored_rows"] == len(res.t)             # z came from an Exudyn sensor


def test_static_stribeck_variant_runs_and_agrees_on_period():
    body = Oscillator.shaft(0.01, 0.0, 0.02, 0.1)
    lg = simulate(NBR, body, Drive("pull", Omega=1.0), 30.0)
    st = simulate(StaticStribeck.of(NBR), body, Drive("pull", Omega=1.0), 30.0, h=1e-4)
    assert np.max(np.abs(lg.q - st.q)) < 0.05                # rad, the models nearly agree here


def test_solvers_agree():
    drive = Drive("pull", Omega=0.1)
    body = Oscillator(1.0, 0.0, 2.0)
    a = simulate(CANUDAS, body, drive, 10.0, solver="GeneralizedAlpha")
    b = simulate(CANUDAS, body, drive, 10.0, solver="DOPRI5", rtol=1e-8)
    assert np.max(np.abs(a.q - b.q)) < 2e-5
    with pytest.raises(ParameterError, match="solver"):
        simulate(CANUDAS, body, drive, 1.0, solver="Euler")


def test_lugre_run_cli_sets_parameters_and_writes_outputs(tmp_path):
    rc = main(["run", "lugre-run", "--set", "sigma0=2e5", "--set", "Fn=10", "--duration", "3",
               "--out", str(tmp_path)])
    assert rc == 0
    folder = tmp_path / "lugre-run" / "latest"
    for name in ("summary.json", "run.rrd", "signals.parquet", "run.png"):
        assert (folder / name).stat().st_size > 0
    s = json.loads((folder / "summary.json").read_text())
    values = {p["name"]: p["value"] for p in s["parameters"]}
    assert values["sigma0"] == 2e5 and values["Fn"] == 10
    assert s["max_abs_z_over_bound"] <= 1 + 1e-6


def test_bad_settings_leave_no_output(tmp_path, capsys):
    assert main(["run", "lugre-run", "--set", "sigma0=-1", "--out", str(tmp_path)]) == 2
    assert "sigma0" in capsys.readouterr().err
    with pytest.raises(ParameterError, match="Fs"):
        run_experiment(get("lugre-run"), {"Fs": 0.01}, duration=1.0, out=tmp_path)
    assert not any(tmp_path.iterdir())


@pytest.mark.parametrize("name,duration", [("lugre-stribeck-curves", None),
                                           ("lugre-transient", None),
                                           ("lugre-hysteresis", 0.6),
                                           ("lugre-presliding", 0.6)])
def test_studies_run_quick(tmp_path, name, duration):
    s = run_experiment(get(name), {}, duration=duration, out=tmp_path, quick=True, progress=lambda *a: None).summary
    folder = tmp_path / name / "latest"
    assert (folder / "run.rrd").stat().st_size > 1000
    for fig in s["figures"]:
        assert (folder / fig).stat().st_size > 10000
    from rerun.chunk import RrdReader
    entities = RrdReader(str(folder / "run.rrd")).store().schema().entity_paths()
    assert "/notes" in entities and "/parameters" in entities and len(entities) >= 4
