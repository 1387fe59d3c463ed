"""Stern-bearing rig: Exudyn against the event-driven scipy reference, KBM against simulation, CLI."""
import json

import numpy as np
import pytest

from models import stern_bearing as sb
from models.kbm_averaging import kbm_amplitudes
from models.parameters import ParameterError
from models.stern_bearing_ref import simulate as reference
from rig.stern_bearing import rig as rig_sb
from rig.experiments import run as run_experiment
from rig.experiments import get

STICK_SLIP = dict(m=1.0, k=12.0, k1=20.0, k2=10.0, theta_deg=45.0, c1=0.1, c2=0.1, v_b=0.15,
                  F=15.0, k_nl=5.0, mu=0.43)


@pytest.fixture(scope="module")
def stick_slip_runs():
    rig = rig_sb.simulate(STICK_SLIP, 40.0, h=5e-4, output_step=0.01)
    ref = reference(**STICK_SLIP, z0=[rig.x[0], rig.y[0], 0.0, 0.0], t_end=40.0, dt_out=0.01)
    return rig, ref


def test_rig_starts_at_perturbed_equilibrium():
    eq = sb.equilibrium(1.0, 12.0, 20.0, 10.0, 45.0, 15.0, 5.0, 0.43)
    rig = rig_sb.simulate(STICK_SLIP, 0.1, perturbation=(0.01, 0.0))
    assert rig.x[0] == pytest.approx(float(eq.x) + 0.01, abs=1e-12)
    assert rig.y[0] == pytest.approx(float(eq.y), abs=1e-12)
    assert rig.normal_force[0] == pytest.approx(float(eq.N), rel=1e-9)


def test_rig_matches_event_driven_reference_through_stick_slip(stick_slip_runs):
    rig, ref = stick_slip_runs
    n = min(len(rig.t), len(ref.t))
    assert np.allclose(rig.t[:n], ref.t[:n])
    amp = np.ptp(ref.y[:n]) / 2
    assert amp > 0.3  # the run does reach stick-slip
    # measured: 0.15 % at h = 1e-3, 0.04 % at h = 5e-4, 0.01 % at h = 2.5e-4 (RK4 + switch band)
    assert np.max(np.abs(rig.y[:n] - ref.y[:n])) < 1e-3 * amp
    assert np.max(np.abs(rig.x[:n] - ref.x[:n])) < 1e-3 * amp
    late = ref.t[:n] > 30
    assert ref.stick[:n][late].mean() > 0.2
    assert abs(rig.stick[:n][late].mean() - ref.stick[:n][late].mean()) < 0.01


def test_rig_friction_respects_coulomb_limit(stick_slip_runs):
    rig, _ = stick_slip_runs
    limit = rig.parameters["mu"] * rig.normal_force
    assert np.all(np.abs(rig.friction_force) <= limit * (1 + 1e-9) + 1e-12)
    # while sticking the slider moves with the belt: within the band on entry, then exactly
    dev = np.abs(rig.vx[rig.stick] - STICK_SLIP["v_b"])
    assert np.max(dev) < rig.settings["stick_band_m_s"]
    assert np.percentile(dev, 90) < 1e-6


def test_contact_loss_gives_zero_normal_force():
    p = {**STICK_SLIP, "v_b": 5.0, "F": 22.0, "mu": 0.43}
    rig = rig_sb.simulate(p, 120.0, h=1e-3, output_step=0.01)
    lost = rig.y < 0
    assert lost.any()
    assert np.all(rig.normal_force[lost] == 0.0)
    assert np.all(rig.friction_force[lost] == 0.0)


def test_stable_equilibrium_decays_at_the_linear_rate():
    p = {**STICK_SLIP, "mu": 0.2}
    rig = rig_sb.simulate(p, 60.0, output_step=0.01)
    sigma = sb.max_real_part(**{k: p[k] for k in ("m", "k", "k1", "k2", "theta_deg", "c1", "c2", "F", "k_nl", "mu")})
    assert sigma < 0
    early = np.ptp(rig.y[(rig.t >= 30) & (rig.t < 40)])  # the faster mode has died out
    late = np.ptp(rig.y[(rig.t >= 50) & (rig.t < 60)])
    assert late / early == pytest.approx(np.exp(sigma * 20.0), rel=0.05)


def test_bad_input_is_a_parameter_error():
    with pytest.raises(ParameterError, match="theta_deg"):
        rig_sb.simulate({**STICK_SLIP, "theta_deg": 95.0}, 1.0)
    with pytest.raises(ParameterError, match="t_end"):
        rig_sb.simulate(STICK_SLIP, -1.0)


@pytest.mark.parametrize("mu, variant, tol", [(0.31, "slip", 0.30), (0.31, "stick-slip", 0.30),
                                              (0.43, "stick-slip", 0.35)])
def test_kbm_against_simulation_where_valid(mu, variant, tol):
    """First-order KBM within the stated tolerance (see findings: it misses the 2nd harmonic)."""
    p = {**STICK_SLIP, "mu": mu}
    eq = sb.equilibrium(1.0, 12.0, 20.0, 10.0, 45.0, 15.0, 5.0, mu)
    ref = reference(**p, z0=[float(eq.x) + 0.01, float(eq.y), 0.0, 0.0], t_end=300.0, dt_out=0.01)
    late = ref.t > 260
    kbm = kbm_amplitudes(**p, variant=variant, t_end=300.0)
    for got, want in ((kbm.amp_x, np.ptp(ref.x[late]) / 2), (kbm.amp_y, np.ptp(ref.y[late]) / 2)):
        assert abs(got - want) < tol * want


def test_pure_slip_kbm_fails_in_stick_slip():
    p = {**STICK_SLIP, "mu": 0.43}
    kbm = kbm_amplitudes(**p, variant="slip", t_end=300.0)
    assert kbm.amp_x > 5 * 0.041  # numerical amplitude 0.041 m (test above)


def test_cli_quick_run_writes_outputs(tmp_path):
    exp = get("shaft-critical-curves")
    summary = run_experiment(exp, {}, duration=None, out=tmp_path, quick=True, progress=lambda f, m: None).summary
    folder = tmp_path / "shaft-critical-curves" / "latest"
    for name in ("critical_curves.png", "run.rrd", "summary.json"):
        assert (folder / name).stat().st_size > 0
    facts = summary["facts"]["fig6_mu_F_knl"]
    assert facts["k_nl = 0"]["min_mu"] == pytest.approx(1.0202, abs=1e-3)
    assert json.loads((folder / "summary.json").read_text())["quick"] is True


def test_cli_bad_setting_leaves_no_output(tmp_path):
    with pytest.raises(ParameterError, match="theta_deg"):
        run_experiment(get("shaft-run"), {"theta_deg": "120"}, duration=None, out=tmp_path, quick=True)
    assert not any(tmp_path.iterdir())


def test_run_recording_is_readable(tmp_path):
    from rerun.chunk import RrdReader  # noqa: F401 - checks the API exists
    exp = get("shaft-run")
    run_experiment(exp, {}, duration=20.0, out=tmp_path, quick=True, progress=lambda f, m: None)
    rrd = tmp_path / "shaft-run" / "latest" / "run.rrd"
    import rerun.chunk
    paths = {str(p) for p in rerun.chunk.RrdReader(str(rrd)).store().schema().entity_paths()}
    assert {"/displacement", "/velocity", "/phase/steady", "/spectrum"} <= paths


def test_second_harmonic_correction_closes_the_pure_slip_gap():
    """Beyond the paper: the 24 % first-order error is the missing 2nd harmonic (< 2 % with it)."""
    p = {**STICK_SLIP, "mu": 0.31}
    eq = sb.equilibrium(1.0, 12.0, 20.0, 10.0, 45.0, 15.0, 5.0, 0.31)
    ref = reference(**p, z0=[float(eq.x) + 0.01, float(eq.y), 0.0, 0.0], t_end=300.0, dt_out=0.01)
    late = ref.t > 260
    kbm = kbm_amplitudes(**p, variant="slip", t_end=300.0, second_harmonic=True)
    assert kbm.amp_x == pytest.approx(np.ptp(ref.x[late]) / 2, rel=0.02)
    assert kbm.amp_y == pytest.approx(np.ptp(ref.y[late]) / 2, rel=0.02)


def test_interrupted_sweep_resumes_from_cache(tmp_path):
    from rig.stern_bearing.runs import run_points
    task = {"params": {**STICK_SLIP, "mu": 0.2}, "t_end": 5.0, "dx0": 0.01, "h": 1e-3}
    cache = tmp_path / "cache.jsonl"
    first, t1 = run_points([task], cache, lambda f, m: None, "t")
    with open(cache, "a") as f:
        f.write('{"key": "cut off')  # a line cut by Ctrl-C is skipped
    again, t2 = run_points([task, {**task, "t_end": 6.0}], cache, lambda f, m: None, "t")
    assert t2["reused_from_cache"] == 1 and again[0] == first[0]
    assert again[1]["task"]["t_end"] == 6.0 and not again[1]["unstable"]
