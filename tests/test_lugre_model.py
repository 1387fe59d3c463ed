"""LuGre model: steady state = eq. (5), bounded z, Dahl special case, validation, passivity."""
import math
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from models.friction_materials import NAMED_SETS, TABLE1, lugre_from_set, material_set
from models.lugre import LuGre, PassivityWarning, StaticStribeck, dahl, dahl_force_rate
from models.lugre_oscillator import Drive, Oscillator, rhs, signals
from models.numerics import NUMPY, SCALAR
from models.parameters import ParameterError

MODELS = {name: lugre_from_set(make()) for name, make in NAMED_SETS.items()}


def _z_history(model, v_of_t, t_end, z0=0.0, n=2000):
    t = np.linspace(0.0, t_end, n)
    sol = solve_ivp(lambda tt, y: [model.z_rate(y[0], v_of_t(tt))], (0.0, t_end), [z0],
                    method="Radau", t_eval=t, rtol=1e-10, atol=model.z_bound() * 1e-9)
    assert sol.success
    return t, sol.y[0]


@pytest.mark.parametrize("name", list(MODELS))
@pytest.mark.parametrize("v", [-0.4, -0.05, 0.002, 0.1, 0.3])
def test_steady_state_equals_eq5(name, v):
    """Integrating dz/dt at constant v from z = 0 ends at F = eq. (5) (rel. 1e-6)."""
    model = MODELS[name]
    t_end = 40 * model.g(v) / abs(v)             # 40 relaxation times
    t, z = _z_history(model, lambda tt: v, t_end)
    F_end = model.force(z[-1], v)
    expected = (model.Fc + (model.Fs - model.Fc) * math.exp(-(v / model.vs) ** 2)) \
        * math.copysign(1.0, v) + model.sigma2 * v   # eq. (5) written out
    assert F_end == pytest.approx(expected, rel=1e-6)
    assert float(model.steady_force(v)) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("name", ["NBR", "Canudas1995"])
def test_z_stays_within_bound(name):
    """|z(0)| <= Fs/sigma0 implies |z(t)| <= Fs/sigma0 for a rough velocity program."""
    model = MODELS[name]
    zmax = model.z_bound()

    def v(t):  # reversals, fast and slow, through the Stribeck range and beyond
        return 0.3 * math.sin(7 * t) + 0.2 * math.sin(31 * t) + 0.05 * math.sin(230 * t)

    for z0 in (zmax, -zmax, 0.0):
        _, z = _z_history(model, v, 0.25, z0=z0, n=2500)
        assert np.max(np.abs(z)) <= zmax * (1 + 1e-7)
    # and the bound is reached: the model does use its full range at low speed
    _, z = _z_history(model, lambda t: 1e-4, 200 * model.g(1e-4) / 1e-4)
    assert np.max(np.abs(z)) == pytest.approx(float(model.g(1e-4)), rel=1e-6)


def test_dahl_is_eq6():
    """sigma1 = sigma2 = 0, g = Fc/sigma0: dF/dt = sigma0 v (1 - F/Fc sgn v)."""
    model = dahl(sigma0=1e5, Fc=0.06)
    rng = np.random.default_rng(0)
    z = rng.uniform(-model.z_bound(), model.z_bound(), 50)
    v = rng.uniform(-0.5, 0.5, 50)
    F = model.force(z, v)
    assert np.allclose(F, model.sigma0 * z)                # no damping terms
    lhs = model.sigma0 * model.z_rate(z, v)                # dF/dt = sigma0 dz/dt
    assert np.allclose(lhs, dahl_force_rate(F, v, 1e5, 0.06), rtol=1e-12, atol=1e-12)
    assert np.allclose(model.g(v), 0.06 / 1e5)


def test_table1_reading_of_units():
    """Forces are Table 1 coefficients times the normal load; sigma0, sigma1 unchanged."""
    for mat, (Fc, Fs, vs, s2) in TABLE1.items():
        model = lugre_from_set(material_set(mat, Fn=500.0))
        assert (model.Fc, model.Fs, model.vs) == pytest.approx((500 * Fc, 500 * Fs, vs))
        assert model.sigma2 == pytest.approx(500 * s2)
        assert (model.sigma0, model.sigma1) == (1e5, 0.02)


@pytest.mark.parametrize("bad", [dict(sigma0=0.0), dict(Fs=0.01), dict(vs=-1.0), dict(Fc=0.0),
                                 dict(sigma1=-1.0), dict(sigma0=math.nan)])
def test_validation_names_the_parameter(bad):
    base = dict(sigma0=1e5, sigma1=0.02, sigma2=0.02, Fc=0.06, Fs=0.18, vs=0.33)
    with pytest.raises(ParameterError, match=list(bad)[0]):
        LuGre(**{**base, **bad})


def test_set_update_rejects_out_of_range():
    with pytest.raises(ParameterError, match=r"'sigma0'.*\(0, inf\)"):
        material_set("NBR").updated(sigma0=-5)
    with pytest.raises(ParameterError, match="Fs"):   # cross-check Fs >= Fc on building
        lugre_from_set(material_set("NBR").updated(Fs=0.01))


def test_passivity_warning():
    """Canudas' standard set (sigma1 = 316 >> sigma2) warns; a damped-enough set does not."""
    with pytest.warns(PassivityWarning, match="not passive"):
        assert not MODELS["Canudas1995"].check_passivity("Canudas1995")
    ok = LuGre(sigma0=1e5, sigma1=0.01, sigma2=0.4, Fc=1.0, Fs=1.5, vs=0.001)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert ok.check_passivity()
    assert ok.passivity_margin() == pytest.approx(0.4 * 1.0 / 0.5 - 0.01)


def test_passivity_margin_matches_a_measured_energy_balance():
    """Where the margin is negative, a fast slip in the direction of loaded bristles gives
    int F v dt < V(t) - V(0) (eq. 9 violated); where positive, eq. (9) holds for that input."""
    def energy_balance(model):
        z0 = model.z_bound() * 0.999               # loaded bristles, as after sticking
        v_fast = 50.0
        t_end = 5 * model.g(v_fast) / v_fast
        t, z = _z_history(model, lambda t: v_fast, t_end, z0=z0, n=4001)
        F = model.force(z, v_fast + 0 * t)
        work = np.trapezoid(F * v_fast, t)         # energy into the contact
        storage = 0.5 * model.sigma0 * (z[-1] ** 2 - z0 ** 2)
        return work - storage
    lossy = LuGre(sigma0=1e5, sigma1=0.5, sigma2=0.02, Fc=1.0, Fs=1.5, vs=0.01)   # margin < 0
    passive = LuGre(sigma0=1e5, sigma1=0.001, sigma2=0.02, Fc=1.0, Fs=1.5, vs=0.01)
    assert lossy.passivity_margin() < 0 < passive.passivity_margin()
    assert energy_balance(lossy) < 0 < energy_balance(passive)


def test_unstable_sliding_band_of_the_linings():
    """c + dF/dv < 0 band: NBR unstable around 0.2 m/s, UHMWPE (flat curve) never; the
    Gaussian curve is flat at v -> 0, so creep at 0.01 m/s is stable with damping."""
    from models.lugre import unstable_speeds
    nbr = unstable_speeds(MODELS["NBR"], damping=0.141)
    assert nbr is not None and nbr[0] < 0.2 < nbr[1] and nbr[0] > 0.01
    assert unstable_speeds(MODELS["UHMWPE"], damping=0.141) is None
    assert unstable_speeds(MODELS["UHMWPE"], damping=0.0) is not None   # the slope is < 0


def test_critical_pull_rate():
    """Steady sliding at v_d is damped when 2 xi sqrt(k m) > -dF/dv: k v_d is the rate."""
    from models.lugre import critical_pull_rate
    nbr = MODELS["NBR"]
    dv = 1e-6
    slope = (nbr.steady_force(0.1 + dv) - nbr.steady_force(0.1 - dv)) / (2 * dv)
    rate = critical_pull_rate(nbr, m=1.0, xi=0.01, v_d=0.1)
    k = rate / 0.1
    assert 2 * 0.01 * math.sqrt(k) == pytest.approx(-slope, rel=1e-6)
    assert critical_pull_rate(nbr, m=1.0, xi=0.0, v_d=0.1) == math.inf
    assert critical_pull_rate(nbr, m=1.0, xi=0.01, v_d=2.0) == 0.0   # rising branch: stable


def test_static_law_is_eq5_with_a_regularized_sign():
    """StaticStribeck is eq. (5) with sgn(v) -> tanh(v/v_eps): equal to the steady LuGre force
    away from v = 0, zero at v = 0, and odd."""
    nbr = MODELS["NBR"]
    static = StaticStribeck.of(nbr, v_eps=1e-4)
    v = np.array([-0.5, -0.05, 0.01, 0.2, 1.0])
    assert np.allclose(static.force(v), nbr.steady_force(v), rtol=1e-12, atol=0)
    assert static.force(0.0) == 0.0
    assert static.force(5e-5) == pytest.approx(-static.force(-5e-5), rel=1e-15)
    assert 0 < static.force(5e-5) < nbr.steady_force(5e-5)   # inside the regularization


@pytest.mark.parametrize("kind", ["velocity", "force", "pull"])
def test_rhs_is_one_formula_on_floats_and_arrays(kind):
    """The reference ODE's right-hand side gives the same numbers on the float namespace (the
    scipy reference) and on numpy, and agrees with the signals derived from the same state."""
    nbr = MODELS["NBR"]
    body = Oscillator.shaft(0.01, 0.001, 0.02, 0.1)
    drive = Drive(kind, Omega=1.0, u0=0.01, u_amp=0.02, u_rate=0.001, v_mean=0.05, v_amp=0.02,
                  n_rpm=100.0)
    cases = [(nbr, [1e-7])] if kind == "velocity" else \
        [(nbr, [0.3, 0.8, 1e-7]), (StaticStribeck.of(nbr), [0.3, 0.8])]
    for law, q in cases:
        a = rhs(0.37, q, law, body, drive, SCALAR)
        b = rhs(np.float64(0.37), np.array(q), law, body, drive, NUMPY)
        assert np.allclose(a, b, rtol=1e-14, atol=0)
        sig = {k: x[0] for k, x in signals(np.array([0.37]), np.array(q)[:, None], law, body,
                                           drive).items()}
        F, v = sig["friction_force_N"], sig["sliding_velocity_m_s"]
        if kind == "velocity":   # F = sigma0 z + sigma1 dz/dt + sigma2 v with dz/dt from rhs
            assert F == pytest.approx(nbr.sigma0 * q[0] + nbr.sigma1 * a[0] + nbr.sigma2 * v, rel=1e-12)
        else:                    # I q'' = applied + spring - r F
            acc = (sig["applied_torque_Nm"] + sig["spring_torque_Nm"] - body.lever * F) / body.inertia
            assert a[1] == pytest.approx(acc, rel=1e-12)
