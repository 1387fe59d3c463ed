"""Stern-bearing model: equilibrium, Jacobian, eigenvalues, critical mu, KBM slow flow, errors."""
import numpy as np
import pytest

from models import stern_bearing as sb
from models.kbm_averaging import SlowFlow, kbm_amplitudes
from models.numerics import NUMPY, SCALAR
from models.parameters import ParameterError

BASE = dict(m=1.0, k=12.0, k1=20.0, k2=10.0, theta_deg=45.0, c1=0.1, c2=0.1)


def test_paper_number_mu_102_for_every_F():
    """The paper: modes merge at mu = 1.02 for k_nl = 0, c1 = 0.1, whatever F is."""
    F = np.array([0.5, 5.0, 20.0, 50.0])
    mc = sb.critical_mu({**BASE, "F": F, "k_nl": 0.0})
    assert np.allclose(mc, mc[0], atol=1e-9)
    assert round(float(mc[0]), 2) == 1.02


@pytest.mark.parametrize("theta, k, k1, k2, m", [(45, 12, 20, 10, 1), (30, 8, 15, 25, 2.5), (70, 30, 5, 7, 0.5)])
def test_critical_mu_undamped_against_closed_form(theta, k, k1, k2, m):
    args = dict(m=m, k=k, k1=k1, k2=k2, theta_deg=theta, c1=0.0, c2=0.0)
    num = sb.critical_mu({**args, "F": 3.0, "k_nl": 0.0}, mu_max=20.0, n_scan=2001)
    closed = sb.critical_mu_closed_form(args)
    # undamped: the real part rises like sqrt(mu - mu_c), so the scan/bisection lands just above
    assert num == pytest.approx(closed, rel=1e-6)


@pytest.mark.parametrize("c", [0.05, 0.1, 0.3])
def test_critical_mu_equal_damping_against_closed_form(c):
    num = sb.critical_mu({**BASE, "c1": c, "c2": c, "F": 10.0, "k_nl": 0.0})
    closed = sb.critical_mu_closed_form({**BASE, "c1": c, "c2": c})
    assert num == pytest.approx(closed, rel=1e-8)
    assert closed == pytest.approx((244 + 2 * c * c * 42) / 240, rel=1e-12)  # hand calculation


def test_unequal_damping_differs_from_closed_form():
    """c1 != c2 is the damping-destabilization case: the closed form does not apply."""
    num = sb.critical_mu({**BASE, "c1": 0.0, "F": 10.0, "k_nl": 0.0})
    assert num < sb.critical_mu_closed_form({**BASE, "c1": 0.0, "c2": 0.0}) - 0.1
    with pytest.raises(ParameterError, match="equal damping"):
        sb.critical_mu_closed_form({**BASE, "c1": 0.0})


def _residual(z, p):
    return sb.rhs(0.0, z, p)


@pytest.mark.parametrize("F, k_nl, mu", [(15.0, 5.0, 0.43), (35.0, 10.0, 0.87), (3.0, -0.5, 0.2)])
def test_equilibrium_is_a_rest_point(F, k_nl, mu):
    p = dict(**BASE, v_b=0.5, F=F, k_nl=k_nl, mu=mu)
    eq = sb.equilibrium(p)
    r = _residual(np.array([float(eq.x), float(eq.y), 0.0, 0.0]), p)
    assert np.max(np.abs(r)) < 1e-10
    assert eq.iterations < 20


@pytest.mark.parametrize("F, k_nl, mu", [(15.0, 5.0, 0.43), (35.0, 10.0, 0.87), (8.0, 0.0, 1.1)])
def test_jacobian_and_eigenvalues_against_finite_differences(F, k_nl, mu):
    p = dict(**BASE, v_b=0.5, F=F, k_nl=k_nl, mu=mu)
    A, eq = sb.state_matrix(p)
    z0 = np.array([float(eq.x), float(eq.y), 0.0, 0.0])
    J = np.empty((4, 4))
    for j in range(4):
        dz = np.zeros(4)
        dz[j] = 1e-6
        J[:, j] = (_residual(z0 + dz, p) - _residual(z0 - dz, p)) / 2e-6
    assert np.allclose(A, J, atol=1e-7)
    lam = np.sort_complex(np.linalg.eigvals(J))
    assert np.allclose(np.sort_complex(sb.eigenvalues(p)), lam, atol=1e-6)


def test_vectorized_map_matches_pointwise():
    mu = np.array([0.2, 0.5, 0.9])
    F = np.array([5.0, 20.0])
    grid = sb.max_real_part({**BASE, "F": F[:, None], "k_nl": 5.0, "mu": mu[None, :]})
    for i, f in enumerate(F):
        for j, m in enumerate(mu):
            assert grid[i, j] == pytest.approx(sb.max_real_part({**BASE, "F": f, "k_nl": 5.0, "mu": m}), abs=1e-12)


def test_critical_curve_has_interior_minimum_for_nonlinear_rubber():
    F = np.linspace(1.0, 50.0, 50)
    mc = sb.critical_mu({**BASE, "F": F, "k_nl": 10.0})
    i = int(np.argmin(mc))
    assert 0 < i < len(F) - 1 and mc[i] < 0.5 * mc[0] and mc[-1] > mc[i]


def test_bad_parameters_give_clear_errors():
    with pytest.raises(ParameterError, match="'k1'"):
        sb.critical_mu({**BASE, "k1": -5.0, "F": 10.0, "k_nl": 0.0})
    with pytest.raises(ParameterError, match="theta_deg.*\\(0, 90\\)"):
        sb.critical_mu({**BASE, "theta_deg": 90.0, "F": 10.0, "k_nl": 0.0})
    with pytest.raises(ParameterError, match="theta_deg"):
        sb.paper_parameters().updated(theta_deg=0)
    with pytest.raises(ParameterError, match="'k2'"):
        sb.paper_parameters().updated(k2=-1)
    with pytest.raises(ParameterError, match="no static equilibrium"):
        sb.equilibrium({**BASE, "F": 40.0, "k_nl": -2.0, "mu": 0.3})  # softening rubber too weak


def test_amplitude_set_is_just_above_critical():
    """The set's sources claim a critical mu of 0.309, just below the paper's mu = 0.31."""
    p = sb.amplitude_parameters()
    mc = sb.critical_mu(p)
    assert mc == pytest.approx(0.309, abs=5e-4)
    assert mc < 0.31 < p["mu"]


def test_the_model_reads_any_mapping_by_name():
    """A ParameterSet, a plain dict of its values and a dict with extra names give the same
    numbers; a dict with an array entry gives the pointwise values; a missing name is named."""
    p = sb.amplitude_parameters()
    plain = {**BASE, "v_b": 0.15, "F": 15.0, "k_nl": 5.0, "mu": 0.43}
    assert sb.max_real_part(p) == sb.max_real_part(plain) == sb.max_real_part({**plain, "h": 1e-3})
    F = np.array([5.0, 10.0])
    eq = sb.equilibrium({**p, "F": F})
    assert np.allclose([float(sb.equilibrium({**p, "F": f}).y) for f in F], eq.y, rtol=1e-13, atol=0.0)
    with pytest.raises(ParameterError, match="parameter 'c2' is missing"):
        sb.max_real_part({k: v for k, v in plain.items() if k != "c2"})


LAW = dict(k11=26.0, kc=6.0, c1=0.1, k2=10.0, k_nl=5.0, mu=0.43, v_b=0.15, m=1.0, eta=0.02, tau=0.005)


def test_switch_friction_is_one_law_on_every_namespace():
    """Stick inside the band when the holding force is within mu N, else slide with mu N sgn;
    numpy arrays and plain floats give the same numbers (to the last bits of y ** 3)."""
    rng = np.random.default_rng(3)
    x, y = rng.uniform(-0.1, 0.1, 400), rng.uniform(-0.2, 1.2, 400)
    vx = LAW["v_b"] + rng.uniform(-0.05, 0.05, 400)
    f, stick = sb.switch_friction(x, y, vx, **LAW)
    scalar = [sb.switch_friction(float(a), float(b), float(c), **LAW, xp=SCALAR) for a, b, c in zip(x, y, vx)]
    assert np.allclose(f, [s[0] for s in scalar], rtol=1e-14, atol=0.0)
    assert np.array_equal(stick, [bool(s[1]) for s in scalar])
    n = sb.contact_force(y, LAW["k2"], LAW["k_nl"], NUMPY)
    assert np.all(np.abs(f) <= LAW["mu"] * n * (1 + 1e-12))
    v_rel = LAW["v_b"] - vx
    out = np.abs(v_rel) >= LAW["eta"]
    assert not stick[out].any() and np.array_equal(f[out], LAW["mu"] * n[out] * np.sign(v_rel[out]))
    hold = sb.holding_force(x, y, vx, LAW["k11"], LAW["kc"], LAW["c1"]) + LAW["m"] * v_rel / LAW["tau"]
    assert stick.any() and np.array_equal(f[stick], hold[stick])
    assert np.all(n[y < 0] == 0.0) and np.all(f[y < 0] == 0.0)  # no contact, no friction


def test_slow_flow_growth_rate_equals_linear_real_part():
    """Small amplitudes: the averaged equations grow at the linear rate (within O(sigma^2))."""
    p = {**BASE, "v_b": 0.15, "F": 15.0, "k_nl": 5.0, "mu": 0.43}
    flow = SlowFlow(p, variant="slip")
    r = flow.integrate(np.array([1e-8, 0.0], complex), t_end=20.0, n_out=200)  # stays < 1e-5 m
    a = np.abs(r.amplitude[:, 1])
    rate = np.polyfit(r.t[100:], np.log(a[100:]), 1)[0]
    assert rate == pytest.approx(flow.growth_rate, rel=0.05)


def test_kbm_variants_coincide_in_pure_slip_and_differ_in_stick_slip():
    p = {**BASE, "v_b": 0.15, "F": 15.0, "k_nl": 5.0}
    slip, stick = (kbm_amplitudes({**p, "mu": 0.31}, variant=v, t_end=300.0) for v in ("slip", "stick-slip"))
    assert slip.amp_vx < p["v_b"]  # the velocity never reaches the belt's
    assert stick.amp_y == pytest.approx(slip.amp_y, rel=1e-9)
    s43 = kbm_amplitudes({**p, "mu": 0.43}, variant="slip", t_end=300.0)
    assert s43.amp_vx > 5 * p["v_b"]  # without stick the amplitude overshoots


def test_unknown_kbm_variant():
    with pytest.raises(ValueError, match="variant"):
        SlowFlow({**BASE, "v_b": 0.5, "F": 10.0, "k_nl": 5.0, "mu": 0.5}, variant="sticky")
