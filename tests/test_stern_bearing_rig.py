"""Stern-bearing rig: Exudyn against the event-driven scipy reference, KBM against simulation,
sweeps (resume, failed and diverged points), experiments and their outputs."""
import json

import numpy as np
import pytest

from models import stern_bearing as sb
from models.kbm_averaging import kbm_amplitudes
from models.parameters import ParameterError
from models.stern_bearing_ref import simulate as reference
from rig.engine import RunDiverged
from rig.experiments import get
from rig.experiments import run as run_experiment
from rig.run import Run
from rig.stern_bearing import rig as rig_sb
from rig.stern_bearing import studies, study_sets
from rig.stern_bearing.measures import regime, steady_amplitudes
from rig.sweep import read_store, run_sweep
from rig.sweep_store import study_store

#: mu = 0.43, F = 15 N, k_nl = 5 N/m^3, v_b = 0.15 m/s: stick-slip without contact loss
STICK_SLIP = rig_sb.parameters(sample_rate=100.0)
QUIET = dict(progress=lambda f, m: None)


def released_reference(p, t_end, dx0=0.01):
    eq = sb.equilibrium(p)
    return reference(p, z0=[float(eq.x) + dx0, float(eq.y), 0.0, 0.0], t_end=t_end, dt_out=0.01)


@pytest.fixture(scope="module")
def stick_slip_runs():
    rig = rig_sb.simulate(STICK_SLIP.updated(h=5e-4), duration=40.0)
    ref = released_reference(STICK_SLIP, 40.0)
    return rig, ref


def test_rig_starts_at_perturbed_equilibrium():
    eq = sb.equilibrium(dict(m=1.0, k=12.0, k1=20.0, k2=10.0, theta_deg=45.0, F=15.0, k_nl=5.0, mu=0.43))
    run = rig_sb.simulate(STICK_SLIP.updated(sample_rate=1000.0), duration=0.1, release=(0.01, 0.0))
    assert run["x_m"][0] == pytest.approx(float(eq.x) + 0.01, abs=1e-12)
    assert run["y_m"][0] == pytest.approx(float(eq.y), abs=1e-12)
    assert run["normal_force_N"][0] == pytest.approx(float(eq.N), rel=1e-9)
    assert run.context["equilibrium_m"] == pytest.approx([float(eq.x), float(eq.y)], abs=1e-15)
    assert np.allclose(np.diff(run.time_s), 1e-3) and run.time_s[-1] == pytest.approx(0.1)


def test_rig_matches_event_driven_reference_through_stick_slip(stick_slip_runs):
    rig, ref = stick_slip_runs
    n = min(len(rig.time_s), len(ref.t))
    assert n == 4001
    assert np.allclose(rig.time_s[:n], ref.t[:n])
    amp = np.ptp(ref.y[:n]) / 2
    assert amp > 0.3  # the run does reach stick-slip
    # measured: 0.15 % at h = 1e-3, 0.04 % at h = 5e-4, 0.01 % at h = 2.5e-4 (RK4 + switch band)
    assert np.max(np.abs(rig["y_m"][:n] - ref.y[:n])) < 1e-3 * amp
    assert np.max(np.abs(rig["x_m"][:n] - ref.x[:n])) < 1e-3 * amp
    late = ref.t[:n] > 30
    assert ref.stick[:n][late].mean() > 0.2
    assert abs(rig["stick"][:n][late].mean() - ref.stick[:n][late].mean()) < 0.01


def test_rig_forces_are_the_model_laws(stick_slip_runs):
    """The rig's symbolic rubber and friction are the numpy laws of models.stern_bearing."""
    rig, _ = stick_slip_runs
    p = rig.params
    assert np.allclose(rig["normal_force_N"], sb.contact_force(rig["y_m"], p["k2"], p["k_nl"]),
                       rtol=1e-12, atol=1e-12)
    limit = p["mu"] * rig["normal_force_N"]
    assert np.all(np.abs(rig["friction_force_N"]) <= limit * (1 + 1e-9) + 1e-12)
    # while sticking the slider moves with the belt: within the band on entry, then exactly
    dev = np.abs(rig["vx_m_s"][rig["stick"]] - p["v_b"])
    assert np.max(dev) < rig.context["stick_band_m_s"]
    assert np.percentile(dev, 90) < 1e-6


def test_contact_loss_gives_zero_normal_force():
    rig = rig_sb.simulate(STICK_SLIP.updated(v_b=5.0, F=22.0), duration=120.0)
    lost = rig["y_m"] < 0
    assert lost.any()
    assert np.all(rig["normal_force_N"][lost] == 0.0)
    assert np.all(rig["friction_force_N"][lost] == 0.0)
    assert regime(steady_amplitudes(rig)) == "limit cycle with contact loss"


def test_stable_equilibrium_decays_at_the_linear_rate():
    p = STICK_SLIP.updated(mu=0.2)
    rig = rig_sb.simulate(p, duration=60.0)
    sigma = sb.max_real_part(p)
    assert sigma < 0
    t, y = rig.time_s, rig["y_m"]
    early = np.ptp(y[(t >= 30) & (t < 40)])  # the faster mode has died out
    late = np.ptp(y[(t >= 50) & (t < 60)])
    assert late / early == pytest.approx(np.exp(sigma * 20.0), rel=0.05)


def test_bad_input_is_a_parameter_error():
    with pytest.raises(ParameterError, match="theta_deg"):
        STICK_SLIP.updated(theta_deg=95.0)
    with pytest.raises(ParameterError, match="ParameterSet"):
        rig_sb.simulate(STICK_SLIP.as_dict(), duration=1.0)
    with pytest.raises(ParameterError, match="duration"):
        rig_sb.simulate(STICK_SLIP, duration=-1.0)
    with pytest.raises(ParameterError, match="options"):
        rig_sb.simulate(STICK_SLIP, 1.0)  # the duration given where the options go
    with pytest.raises(ParameterError, match="must divide the sample period"):
        rig_sb.simulate(STICK_SLIP.updated(sample_period=2.5e-3), duration=1.0)   # the alias, in s
    with pytest.raises(ParameterError, match="lacks the stern-bearing rig's controls 'h', 'sample_rate'"):
        rig_sb.simulate(sb.amplitude_parameters(), duration=1.0)


#: m = 10 g with h = 5 ms: RK4 is unstable (h omega ~ 9 > 2.8): refused before the run
TOO_COARSE = {"m": 1e-5, "h": 5e-3, "sample_rate": 100.0}


def test_a_step_too_coarse_for_the_springs_is_refused():
    with pytest.raises(ParameterError, match=r"h = 0.005 s is too coarse: the dampers .*set by .c1."):
        rig_sb.simulate(STICK_SLIP.updated(TOO_COARSE), duration=20.0)


def test_diverged_run_stops_and_says_when():
    """A stiff rubber (k_nl = 1e6 N/m^3) pressed 1 m: the contact stiffens far beyond what the
    step check saw at the equilibrium, RK4 blows up, the run stops at once and says when."""
    with pytest.raises(RunDiverged, match=r"t = [0-9.]+ s: the slider [xy] is .* beyond its bound .*changed from "
                                          r"the defaults: k_nl = 1e\+06 N/m\^3.*the step h"):
        rig_sb.simulate(STICK_SLIP.updated(k_nl=1e6), duration=20.0, release=(0.0, 1.0))


def test_run_saves_and_loads(tmp_path):
    run = rig_sb.simulate(STICK_SLIP, duration=5.0)
    run.save(tmp_path)
    back = Run.load(tmp_path)
    assert back.rig == "stern-bearing" and set(back.signals) == set(run.signals)
    assert np.array_equal(back["y_m"], run["y_m"])
    assert np.array_equal(back["stick"], run["stick"].astype(float))
    assert back.params["h"] == run.params["h"] and back.context["equilibrium_m"] == run.context["equilibrium_m"]


@pytest.mark.parametrize("mu, variant, tol", [(0.31, "slip", 0.30), (0.31, "stick-slip", 0.30),
                                              (0.43, "stick-slip", 0.35)])
def test_kbm_against_simulation_where_valid(mu, variant, tol):
    """First-order KBM within the stated tolerance (see findings: it misses the 2nd harmonic)."""
    p = STICK_SLIP.updated(mu=mu)
    ref = released_reference(p, 300.0)
    late = ref.t > 260
    kbm = kbm_amplitudes(p, variant=variant, t_end=300.0)
    for got, want in ((kbm.amp_x, np.ptp(ref.x[late]) / 2), (kbm.amp_y, np.ptp(ref.y[late]) / 2)):
        assert abs(got - want) < tol * want


def test_pure_slip_kbm_fails_in_stick_slip():
    p = STICK_SLIP.updated(mu=0.43)
    ref = released_reference(p, 300.0)
    kbm = kbm_amplitudes(p, variant="slip", t_end=300.0)
    assert kbm.amp_x > 5 * np.ptp(ref.x[ref.t > 260]) / 2  # numerical amplitude 0.041 m


def test_second_harmonic_correction_closes_the_pure_slip_gap():
    """Beyond the paper: the 24 % first-order error is the missing 2nd harmonic (< 2 % with it)."""
    p = STICK_SLIP.updated(mu=0.31)
    ref = released_reference(p, 300.0)
    late = ref.t > 260
    kbm = kbm_amplitudes(p, variant="slip", t_end=300.0,
                         second_harmonic=True)
    assert kbm.amp_x == pytest.approx(np.ptp(ref.x[late]) / 2, rel=0.02)
    assert kbm.amp_y == pytest.approx(np.ptp(ref.y[late]) / 2, rel=0.02)


# --- sweeps ----------------------------------------------------------------------------------------

SWEEP_BASE = study_sets.amplitude_parameters()


def test_interrupted_sweep_resumes_from_checkpoint(tmp_path):
    cache = tmp_path / "store"
    first = run_sweep(studies.sweep_point_for(SWEEP_BASE, 5.0), [{"mu": 0.2}], cache, workers=1, progress=None)
    (cache / "parts" / ".tmp-cut").write_text("a part cut by a kill")  # ignored, and removed
    again = run_sweep(studies.sweep_point_for(SWEEP_BASE, 5.0), [{"mu": 0.2}, {"mu": 0.25}], cache,
                      workers=1, progress=None)
    assert again.resumed == 1 and again.computed == 1 and again.results[0] == first.results[0]
    assert again.results[1]["unstable"] is False and again.results[1]["growth_ratio"] < 1.0


def test_failed_and_diverged_points_fail_and_are_retried(tmp_path):
    """A diverged point is a failed point (not 'stable'); the next run retries only it."""
    req = studies.RunRequest(SWEEP_BASE, rig_sb.default_options(), cache=tmp_path, **QUIET)
    points = [{"mu": 0.2}, TOO_COARSE]
    with pytest.raises(studies.SweepFailed, match="1 of 2 points failed.*too coarse"), \
            study_store(req.cache, "test", {"n": 1}, studies.STORE_VERSION, keep=False) as path:
        studies._sweep(points, SWEEP_BASE, 20.0, path, req, "test sweep")
    records = read_store(path)
    assert sorted(r["error"] is None for r in records.values()) == [False, True]
    assert all(r["result"] is None for r in records.values() if r["error"])
    again = run_sweep(studies.sweep_point_for(SWEEP_BASE, 20.0), points, path, workers=1, progress=None,
                      context={"params": SWEEP_BASE.as_dict(), "duration": 20.0, "kbm_duration": None})
    assert again.resumed == 1 and again.computed == 1 and again.failed == [1]


# --- experiments ----------------------------------------------------------------------------------

def test_critical_curves_quick_run_writes_outputs(tmp_path):
    outcome = run_experiment(get("shaft-critical-curves"), {}, out=tmp_path, quick=True, **QUIET)
    folder = tmp_path / "shaft-critical-curves" / "latest"
    for name in ("critical_curves.png", "run.rrd", "summary.json"):
        assert (folder / name).stat().st_size > 0
    facts = outcome.summary["measured"]["facts"]["fig6_mu_F_knl"]
    assert facts["k_nl = 0"]["min_mu"] == pytest.approx(1.0202, abs=1e-3)
    assert json.loads((folder / "summary.json").read_text())["quick"] is True


def test_bad_setting_leaves_no_output(tmp_path):
    with pytest.raises(ParameterError, match="theta_deg"):
        run_experiment(get("shaft-run"), {"theta_deg": "120"}, out=tmp_path, quick=True, **QUIET)
    with pytest.raises(ParameterError, match="unknown parameter 'h'"):
        run_experiment(get("shaft-stability-map"), {"h": "1e-4"}, out=tmp_path, quick=True, **QUIET)
    assert not any(tmp_path.iterdir())


def test_shaft_run_and_its_recording(tmp_path):
    import rerun.chunk
    outcome = run_experiment(get("shaft-run"), {"mu": "0.31"}, duration=20.0, out=tmp_path, quick=True, **QUIET)
    run = outcome.result
    assert isinstance(run, Run) and run.measured["regime"] == "pure slip"
    assert run.measured["steady_amplitudes"]["stick_fraction"] == 0.0
    assert run.measured["dominant_frequency_hz"] == pytest.approx(0.81, abs=0.03)
    s = outcome.summary
    assert s["changed"] == {"mu": 0.31} and "mu=0.31" in s["title"]
    assert {r["name"]: r["source"] for r in s["parameters"]}["mu"] == "set by user"
    assert {r["name"]: r["source"] for r in s["parameters"]}["F"].startswith("chosen")
    paths = {str(p) for p in rerun.chunk.RrdReader(str(outcome.folder / "run.rrd")).store().schema().entity_paths()}
    assert {"/displacement", "/velocity", "/phase/steady", "/spectrum"} <= paths
    assert len(Run.load(outcome.folder).time_s) == len(run.time_s)


# The quick runs of these three studies are made once, by
# tests/test_experiments.py::test_quick_run_writes_a_complete_folder, which hands each one's
# folder, summary and printed report to its check here (QUICK_CHECKS).

def check_kbm_quick(folder, summary, printed):
    cases = summary["measured"]["cases"]
    assert cases["mu=0.31"]["regime"] == "pure slip" and cases["mu=0.43"]["regime"] == "stick-slip"
    # pure slip: the two KBM variants are the same; stick-slip: sgn = 1 overshoots
    assert cases["mu=0.31"]["kbm_slip"]["x"]["kbm"] == cases["mu=0.31"]["kbm_stick-slip"]["x"]["kbm"]
    assert cases["mu=0.43"]["kbm_slip"]["x"]["relative_error"] > 5.0
    for key, mu in (("mu0.31", 0.31), ("mu0.43", 0.43)):
        run = Run.load(folder / key)
        assert run.params["mu"] == mu and run.measured["regime"] == cases[f"mu={mu:g}"]["regime"]
        assert (folder / key / "run.rrd").stat().st_size > 0
        assert (folder / f"kbm_vs_numerical_mu{mu:g}.png").stat().st_size > 0


def check_amplitudes_quick(folder, summary, printed):
    import pyarrow.parquet as pq
    sweeps = summary["measured"]["sweeps"]
    assert [r["regime"] for r in sweeps["mu"]] == ["pure slip", "stick-slip"]
    slip = sweeps["mu"][0]
    assert slip["kbm_slip"]["x"] == pytest.approx(slip["numerical"]["x"], rel=0.05)  # 30 s: both still small
    table = pq.read_table(folder / "sweep.parquet").to_pylist()
    assert len(table) == 8 and all(np.isfinite(r["x"]) and r["kbm_slip_x"] > 0 for r in table)
    assert not (folder.parent / ".cache").exists()  # checkpoint removed when done


def check_fig12_quick(folder, summary, printed):
    """The scenario as a user runs it (a subprocess: its sweep's workers import the script)."""
    assert any("0 conflicting grid points; red dot: linear critical mu 0.794, numerical stick-slip" in line
               for line in printed)
    brackets = summary["measured"]["refined_boundary"]
    # the coarse 4 x 4 grid, bisected once: the linear critical mu lies in every bracket
    assert len(brackets) == 4
    assert all(b["numerical_mu_bracket"][0] <= b["linear_mu"] <= b["numerical_mu_bracket"][1]
               for b in brackets.values())


QUICK_CHECKS = {"shaft-kbm-amplitudes": check_kbm_quick, "shaft-amplitudes": check_amplitudes_quick,
                "shaft-linear-vs-numerical": check_fig12_quick}
