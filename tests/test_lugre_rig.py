"""The Exudyn LuGre rig against an independent scipy reference of the same ODE, its options,
and its experiments."""
import json
import math
from functools import partial

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from models.friction_materials import NAMED_SETS, lugre_from_set
from models.lugre import StaticStribeck
from models.lugre_oscillator import Drive, Oscillator
from models.parameters import ParameterError
from rig.cli import main
from rig.experiments import get
from rig.experiments import run as run_experiment
from rig.lugre.rig import parameters, run_options, simulate, simulate_model, solve_scipy
from rig.run import Run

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
    Tolerance: 2e-5 m on x (stroke ~1 m) and 2 % of the z bound on z."""
    res = simulate_model(CANUDAS, Oscillator(1.0, 0.0, 2.0), Drive("pull", Omega=0.1), 12.0)
    q, qd, z = reference_pull(CANUDAS, 1.0, 0.0, 2.0, 1.0, 0.1, res.time_s)
    assert np.max(np.abs(res["x_m"] - q)) < 2e-5
    assert np.max(np.abs(res["z_m"] - z)) < 2e-2 * CANUDAS.z_bound()
    xd = res["x_dot_m_s"]
    assert xd.max() > 0.15 and np.mean(np.abs(xd) < 1e-3) > 0.2   # it does stick-slip
    assert isinstance(res, Run) and res.rig == "lugre" and res.stats.steps == 60000  # 12 s / 0.2 ms


def test_shaft_matches_reference_nbr():
    """Torsional shaft (j = 0.01, k_s = 0.02, r = 0.1) with NBR friction, end at 1 rad/s."""
    body = Oscillator.shaft(0.01, 0.0, 0.02, 0.1)
    res = simulate_model(NBR, body, Drive("pull", Omega=1.0), 10.0)
    q, qd, z = reference_pull(NBR, 0.01, 0.0, 0.02, 0.1, 1.0, res.time_s)
    assert np.max(np.abs(res["theta_rad"] - q)) < 1e-4             # rad, on a stroke of 10 rad
    assert np.max(np.abs(res["sliding_velocity_m_s"] - 0.1 * qd)) < 5e-3   # m/s, peaks 0.22 m/s


def test_shaft_under_torque_program_matches_reference():
    """Applied torque 0.03 sin(2 pi 100 t/60) N m (above r Fs = 0.018 N m): slip with
    reversals. Step 5e-5 s (the default 2e-4 s is 4x coarser: see findings_lugre.md)."""
    body = Oscillator.shaft(0.01, 0.0, 0.0, 0.1)
    res = simulate_model(NBR, body, Drive("force", u_amp=0.03, n_rpm=100.0), 3.0, h=5e-5)
    u = lambda tt: 0.03 * math.sin(2 * math.pi * 100.0 / 60.0 * tt)  # noqa: E731
    q, qd, z = reference_pull(NBR, 0.01, 0.0, 0.0, 0.1, 0.0, res.time_s, u)
    assert np.ptp(q) * 0.1 > 1000 * NBR.z_bound()            # it slides (2 mm at the journal)
    assert np.max(np.abs(res["theta_rad"] - q)) < 1e-3 * np.ptp(q)
    assert np.max(np.abs(res["z_m"])) <= NBR.z_bound() * (1 + 1e-6)
    assert np.allclose(res["applied_torque_Nm"], [u(t) for t in res.time_s], atol=1e-12)


def test_scipy_run_is_the_same_ode():
    """solve_scipy integrates models.lugre_oscillator.rhs: it agrees with the rig and with the
    equations written out above, and returns the same kind of Run."""
    body, drive = Oscillator(1.0, 0.0, 2.0), Drive("pull", Omega=0.1)
    ref = solve_scipy(CANUDAS, body, drive, 6.0, rtol=1e-10)
    rig = simulate_model(CANUDAS, body, drive, 6.0)
    q, _, _ = reference_pull(CANUDAS, 1.0, 0.0, 2.0, 1.0, 0.1, ref.time_s)
    assert np.max(np.abs(ref["x_m"] - q)) < 2e-6
    assert np.max(np.abs(rig["x_m"] - ref["x_m"])) < 2e-5
    assert set(ref.signals) == set(rig.signals) and ref.options["solver"] == "LSODA"


def test_imposed_velocity_reaches_eq5_and_z_is_exudyn_coordinate():
    res = simulate_model(NBR, Oscillator(1.0, 0.0, 0.0), Drive("velocity", v_mean=0.2), 2e-4,
                         dt_out=1e-7, h=2.5e-8)
    assert res["friction_force_N"][-1] == pytest.approx(float(NBR.steady_force(0.2)), rel=1e-5)
    assert res.context["solver_info"]["step_s"] == 2.5e-8 and len(res.time_s) == 2001   # z from an Exudyn sensor


def test_static_stribeck_variant_runs_and_agrees_with_lugre():
    body = Oscillator.shaft(0.01, 0.0, 0.02, 0.1)
    lg = simulate_model(NBR, body, Drive("pull", Omega=1.0), 30.0)
    st = simulate_model(StaticStribeck.of(NBR), body, Drive("pull", Omega=1.0), 30.0, h=1e-4)
    assert np.max(np.abs(lg["theta_rad"] - st["theta_rad"])) < 0.05   # rad, nearly agree here
    assert "z_m" not in st.signals and st.options["friction"] == "stribeck"


def test_solvers_agree():
    drive = Drive("pull", Omega=0.1)
    body = Oscillator(1.0, 0.0, 2.0)
    a = simulate_model(CANUDAS, body, drive, 10.0, solver="GeneralizedAlpha")
    b = simulate_model(CANUDAS, body, drive, 10.0, solver="DOPRI5", rtol=1e-8)
    assert np.max(np.abs(a["x_m"] - b["x_m"])) < 2e-5
    with pytest.raises(ParameterError, match="solver 'Euler' is not one of"):
        simulate_model(CANUDAS, body, drive, 1.0, solver="Euler")


def test_simulate_from_parameters_and_options():
    """simulate(params, options) builds the shaft of the parameter set: the same run as the
    models given directly, and the Run records the set and the options."""
    ps = parameters().updated(Omega=1.0)
    run = simulate(ps, run_options(body="shaft"), 5.0)
    direct = simulate_model(NBR, Oscillator.shaft(ps["j"], ps["c_s"], ps["k_s"], ps["r"]),
                            Drive("pull", Omega=1.0), 5.0)
    assert np.array_equal(run["theta_rad"], direct["theta_rad"])
    assert run.params["Omega"] == 1.0 and run.options.changed() == {"body": "shaft"}
    sliding = parameters().updated(v_mean=0.1, sample_rate=1e5, h=1e-6)
    dahl = simulate(sliding, run_options(friction="dahl", drive="velocity"), 2e-4)
    assert dahl["friction_force_N"][-1] == pytest.approx(NBR.Fc, rel=1e-6)   # eq. (6): F -> Fc


def test_drive_is_a_named_choice(tmp_path, capsys):
    """drive=2.5 (a float switch once) is refused naming the choices; drive=pull runs."""
    assert main(["run", "lugre-run", "--set", "drive=2.5", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "drive" in err and "velocity, force, pull" in err
    assert not any(tmp_path.iterdir())
    assert main(["run", "lugre-run", "--set", "drive=pull", "--duration", "2",
                 "--out", str(tmp_path)]) == 0
    s = json.loads((tmp_path / "lugre-run" / "latest" / "summary.json").read_text())
    assert {o["name"]: o["value"] for o in s["options"]}["drive"] == "pull"
    assert s["context"]["drive"] == "pull"


def test_lugre_run_cli_sets_parameters_and_writes_outputs(tmp_path):
    rc = main(["run", "lugre-run", "--set", "sigma0=2e5", "--set", "Fn=10", "--set", "body=shaft",
               "--set", "Omega=1", "--duration", "3", "--out", str(tmp_path)])
    assert rc == 0
    folder = tmp_path / "lugre-run" / "latest"
    for name in ("summary.json", "run.rrd", "signals.parquet", "figure.png"):
        assert (folder / name).stat().st_size > 0
    s = json.loads((folder / "summary.json").read_text())
    values = {p["name"]: p for p in s["parameters"]}
    assert values["sigma0"]["value"] == 2e5 and values["Fn"]["value"] == 10
    assert values["sigma0"]["source"] == "set by user" and values["m"]["source"] != "set by user"
    assert s["measured"]["max_abs_z_over_bound"] <= 1 + 1e-6
    assert s["changed"] == {"sigma0": 2e5, "Fn": 10.0, "Omega": 1.0, "body": "shaft"}
    back = Run.load(folder)
    assert back.options["body"] == "shaft" and "theta_rad" in back.signals


def test_bad_settings_leave_no_output(tmp_path, capsys):
    assert main(["run", "lugre-run", "--set", "sigma0=-1", "--out", str(tmp_path)]) == 2
    assert "sigma0" in capsys.readouterr().err
    with pytest.raises(ParameterError, match="Fs"):
        run_experiment(get("lugre-run"), {"Fs": 0.01}, duration=1.0, out=tmp_path)
    with pytest.raises(ParameterError, match="solver"):
        run_experiment(get("lugre-run"), {"solver": "3"}, duration=1.0, out=tmp_path)
    assert not any(tmp_path.iterdir())


# Every experiment in a short form: what it writes, and a measured figure that must hold. The
# runs are made once, by tests/test_experiments.py (with these settings and durations), which
# calls the check of each here (QUICK_CHECKS).
STUDIES = [
    ("lugre-stribeck-curves", {}, None, "stribeck_curves",
     lambda m: m["largest_g"] == "NBR" and m["fastest_g_drop"] == ["NU", "NBR"]),
    ("lugre-transient", {"readings": 0}, None, "transient",
     lambda m: all(abs(r["final_mu"] / r["steady_mu"] - 1) < 1e-3 for r in m["speeds"].values())
     and m["lower_speed_higher_friction"]),
    ("lugre-hysteresis", {"readings": 0}, 0.6, "hysteresis",
     lambda m: all(r["mu_range"][1] < 0.1799 for r in m["runs"].values())),
    ("lugre-presliding", {"readings": 0}, 0.6, "presliding_loops",
     lambda m: m["larger_alpha_larger_displacement"]
     and all(r["max_z_over_bound"] <= 1 + 1e-6 for r in m["runs"].values())),
    ("lugre-breakaway", {"rate_min": 10.0, "readings": 0}, None, "breakaway",
     lambda m: all(abs(r["breakaway_force_N"] / 0.1799 - 1) < 0.01 for r in m["ramp"])),
    ("lugre-dynamic-response", {"readings": 0}, 12.0, "dynamic_response",
     lambda m: all(abs(r["psd_peak_Hz"] - r["forcing_Hz"]) < 0.2 for r in m["runs"].values())),
    ("lugre-vs-stribeck", {}, 24.0, "lugre_vs_stribeck",
     lambda m: abs(m["frequency_difference_pct"]) < 2.0),
    ("lugre-linings", {}, 6.0, "linings",
     lambda m: m["linings"]["UHMWPE"]["unstable_sliding_speeds_m_s"] is None),
]
QUICK_SETTINGS = {name: settings for name, settings, _, _, _ in STUDIES}
QUICK_DURATIONS = {name: duration for name, _, duration, _, _ in STUDIES if duration is not None}


def _check_quick(name, figure, holds, folder, summary, printed):
    """A quick run of study ``name`` (its folder and summary.json): its figure, recording and
    signals, marked quick, and its measured figure that must hold."""
    assert (folder / f"{figure}.png").stat().st_size > 10000
    assert (folder / "run.rrd").stat().st_size > 1000
    assert name == "lugre-stribeck-curves" or (folder / "signals.parquet").stat().st_size > 1000
    assert summary["quick"] and "[quick" in summary["title"]
    assert holds(summary["measured"]), summary["measured"]
    from rerun.chunk import RrdReader
    entities = RrdReader(str(folder / "run.rrd")).store().schema().entity_paths()
    assert "/notes" in entities and "/parameters" in entities and len(entities) >= 4


QUICK_CHECKS = {name: partial(_check_quick, name, figure, holds) for name, _, _, figure, holds in STUDIES}


def test_implicit_step_converges_to_a_tight_reference():
    """The rig's default solve (implicit, h = 2e-4 s) against scipy Radau at rtol 1e-10 on the
    Canudas 1995 pull test through its first slip (12 s): second-order convergence, and the
    default step within 1.5e-6 m (measured 7.9e-7; the benchmark: tests/benchmarks/bench_lugre.py)."""
    model = lugre_from_set(NAMED_SETS["Canudas1995"]())
    body, drive = Oscillator(1.0, 0.0, 2.0), Drive("pull", Omega=0.1)
    ref = solve_scipy(model, body, drive, 12.0, method="Radau", rtol=1e-10)
    assert np.mean(np.abs(ref["sliding_velocity_m_s"]) > 0.05) > 0.05      # it slips
    err = {h: float(np.max(np.abs(simulate_model(model, body, drive, 12.0, h=h)["x_m"] - ref["x_m"])))
           for h in (4e-4, 2e-4)}
    assert err[2e-4] < 1.5e-6
    assert err[4e-4] / err[2e-4] > 2.0                                     # second order: 4
