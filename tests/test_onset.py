"""The onset of the stern bearing's stick-slip: the subcritical point of Fig. 12 (the release
decides), the Hopf normal form (first Lyapunov coefficient), harmonic balance against the rig."""
import numpy as np
import pytest

from models import stern_bearing as sb
from models.harmonic_balance import harmonic_balance, harmonic_balance_orders
from models.hopf import hopf_point
from rig.engine import RunDiverged
from rig.stern_bearing import basin, study_sets
from rig.stern_bearing import rig as rig_sb
from rig.stern_bearing.measures import steady_amplitudes

FIG12 = study_sets.basin_parameters()  # k_nl = 10, F = 35 N


@pytest.mark.parametrize("dx0, verdict", [(0.3, "cycle"), (0.01, "decays")])
def test_subcritical_point_below_mu_c_the_release_decides(dx0, verdict):
    """F = 35 N, mu = 0.6 (0.76 mu_c: linearly stable): 0.3 m grows into stick-slip, 0.01 m decays."""
    assert sb.critical_mu(FIG12) > 0.79
    out = basin.basin_point({"F": 35.0, "mu": 0.6, "k_nl": 10.0, "dx0": dx0}, FIG12, 30.0)
    assert out["verdict"] == verdict
    if verdict == "cycle":  # stick, not contact loss, limits the large cycle
        assert out["stick_fraction"] > 0.2 and out["contact_lost_fraction"] == 0.0 and out["x"] > 0.05
    else:  # decaying at the linear rate
        assert out["envelope_slope_1_s"] == pytest.approx(out["linear_rate_1_s"], rel=0.2)


def test_a_non_finite_measure_is_a_failed_point_never_stable():
    good = {"x": 0.01, "stick_fraction": 0.0, "contact_lost_fraction": 0.0, "growth_ratio": 1.0,
            "envelope_slope_1_s": -0.05}
    assert basin.verdict(good, -0.05) == "decays"
    assert basin.verdict(good, -0.5) == "undecided"  # decays, but far slower than linear theory says
    assert basin.verdict(good, 0.01) == "cycle"  # shrinking onto a cycle: the equilibrium repels
    for key in ("x", "growth_ratio", "envelope_slope_1_s"):
        with pytest.raises(RunDiverged, match="non-finite"):
            basin.verdict({**good, key: float("nan")}, -0.05)


@pytest.mark.parametrize("F, onset", [(8.0, "supercritical"), (35.0, "subcritical")])
def test_lyapunov_sign_gives_the_onset_type(F, onset):
    h = hopf_point({**FIG12, "F": F})
    assert h.onset == onset
    # the normal form's three terms add up; without the second harmonic (first-order KBM)
    # the coefficient keeps its sign at these two F
    assert h.l1 == pytest.approx(sum(h.terms.values()))
    assert np.sign(h.l1_first_order) == np.sign(h.l1)


def test_normal_form_gives_the_first_order_kbm_ratio_at_onset():
    """Amplitude-study set: first-order averaging gives 0.776 of the true amplitude at mu_c."""
    h = hopf_point(sb.amplitude_parameters())
    assert h.onset == "supercritical" and h.kbm_ratio == pytest.approx(0.776, abs=0.001)
    assert h.amplitude_x(0.31, first_order=True) / h.amplitude_x(0.31) == pytest.approx(h.kbm_ratio)


@pytest.fixture(scope="module")
def pure_slip_rig():
    """The rig at mu = 0.31 (pure slip), 300 s from the equilibrium + 0.01 m, steady amplitudes."""
    p = rig_sb.parameters(sample_rate=100.0).updated(mu=0.31)
    return p, steady_amplitudes(rig_sb.simulate(p, duration=300.0), 250.0)


def test_harmonic_balance_converges_to_the_rig(pure_slip_rig):
    p, amp = pure_slip_rig
    assert amp["stick_fraction"] == 0.0
    orders = harmonic_balance_orders(p, n_max=8)
    err = [abs(r.amp_x - amp["x"]) / amp["x"] for r in orders]
    assert err[0] > 0.2  # one harmonic: what first-order KBM computes, 24 % low
    assert err[1] < err[0] and err[3] < err[1]  # shrinking with N
    assert max(err[7:]) < 0.002 and abs(orders[-1].amp_y - amp["y"]) < 0.002 * amp["y"]
    assert all(r.pure_slip for r in orders)


def test_harmonic_balance_says_when_its_cycle_is_not_pure_slip():
    p = sb.amplitude_parameters().updated(mu=0.43)  # the rig sticks 31 % of the time here
    r = harmonic_balance(p, n_harmonics=4)
    assert not r.pure_slip and r.max_vx > p["v_b"]
    with pytest.raises(ValueError, match="integer >= 1"):
        harmonic_balance(p, n_harmonics=2.5)
