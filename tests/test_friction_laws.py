"""The friction laws as components (models/friction_laws.py): each against an exact or
independent value, on floats, numpy arrays and Exudyn's symbolic engine alike."""
import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import PchipInterpolator

from models import friction_laws as fl
from models import stern_bearing as sb
from models.friction import mu_eq9
from models.friction_fit import fit_stribeck
from models.friction_materials import lugre_from_set, material_set
from models.friction_probe import estimate_rates, steady_state
from models.friction_table import MonotoneCubic
from models.lab_stand import BaseContact, machine_driven_chain_table1
from models.lab_stand import stiff_rates as stand_rates
from models.lugre import StaticStribeck, dahl
from models.numerics import NUMPY, SCALAR
from models.parameters import ParameterError

RNG = np.random.default_rng(20)
V = np.concatenate([-np.geomspace(1e-7, 3.0, 40), [0.0], np.geomspace(1e-7, 3.0, 40)])


def _table_law(n=40):
    """eq. (9) tabulated at 0 and n - 1 geometric points from 0.1 mm/s to 1 m/s."""
    v = np.concatenate([[0.0], np.geomspace(1e-4, 1.0, n - 1)])
    return fl.Tabulated(v=v, mu=fl.Eq9().force(v, 1.0), v_eps=0.0, source="eq. (9) of paper 001")


BUILT = {**{n: c() for n, c in fl.LAWS.items() if n != "tabulated"}, "tabulated": _table_law()}


# --- each law against an exact or independent value ---------------------------------------------

def test_eq9_is_the_lab_stands_law_bit_for_bit():
    p = machine_driven_chain_table1()
    law, contact = fl.Eq9.of(p), BaseContact.of(p)
    N = RNG.uniform(0.0, 5.0, V.size)
    assert np.array_equal(law.force(V, N), contact.friction_force(V, N))
    assert np.array_equal(law.force(V, N), mu_eq9(V, 0.5, 200.0, 0.7, 3.0) * N)
    # the step check's creep rate is the stand's, to the last bit
    M = p["m"] + p["m_s"]
    n_max = M * p["g"] + p["m_u"] * p["r_un"] * p["omega_un"] ** 2
    assert law.stiff_rates(n_max, 0.0126, M)["alpha"] == stand_rates(p)["alpha"]


@pytest.mark.parametrize("Fn", [1.0, 9.7e3])
def test_stribeck_is_the_lugre_rigs_static_law_bit_for_bit(Fn):
    ps = material_set("PR", Fn=Fn)
    law = fl.Stribeck.of({**ps, "v_eps": 2e-4})
    old = StaticStribeck.of(lugre_from_set(ps), 2e-4)
    assert np.array_equal(law.force(V, Fn), old.force(V))
    assert all(law.force(float(v), Fn, SCALAR) == old.force(float(v), SCALAR) for v in V)


@pytest.mark.parametrize("Fn", [1.0, 9.7e3])
def test_lugre_is_the_lugre_rigs_model_bit_for_bit(Fn):
    ps = material_set("NBR", Fn=Fn)
    law, old = fl.LuGre.of(ps), lugre_from_set(ps)
    z = RNG.uniform(-1.2, 1.2, V.size) * old.z_bound()
    assert np.array_equal(law.force(z, V, Fn), old.force(z, V))
    assert np.array_equal(law.rate(z, V, Fn), old.z_rate(z, V))
    assert law.z_bound() == old.z_bound() and law.passivity_margin() == old.passivity_margin()
    # with the velocity imposed, the step check's rate is the LuGre rig's
    assert law.stiff_rates(Fn, 0.3, None) == {"sigma0": old.relaxation_rate(0.3)}


@pytest.mark.parametrize("v", [-0.4, -0.02, 1e-3, 0.1, 0.3])
@pytest.mark.parametrize("N", [0.5, 2.35, 40.0])
def test_lugre_in_steady_sliding_is_its_stribeck_curve(v, N):
    """Under any load N the bristles settle on eq. (5) times N: the Stribeck law with the sign exact."""
    law = fl.LuGre(Fn=2.0)
    z = steady_state(law, v, N)
    stribeck = fl.Stribeck(law.Fc, law.Fs, law.vs, law.sigma2, v_eps=1e-300)
    assert law.force(z, v, N) == pytest.approx(stribeck.force(v, N), rel=1e-12)
    assert law.steady_force(v, N) == pytest.approx(stribeck.force(v, N), rel=1e-12)


def test_dahl_is_lugres_special_case_and_its_closed_form():
    law = fl.Dahl(sigma0=2e5, Fc=0.3, Fn=4.0)
    old = dahl(2e5, 1.2)
    z = RNG.uniform(-1, 1, V.size) * old.z_bound()
    assert np.array_equal(law.force(z, V, 4.0), old.force(z, V))
    assert np.array_equal(law.rate(z, V, 4.0), old.z_rate(z, V))
    # hand-derived: at constant v > 0 from z = 0, z(x) = g (1 - exp(-x/g)), g = Fc Fn / sigma0, x = v t,
    # so F(x) = N Fc (1 - exp(-sigma0 x / (Fc Fn))) under the load N
    v, N, g = 0.01, 10.0, 1.2 / 2e5
    x = np.linspace(0.0, 5 * g, 11)
    sol = solve_ivp(lambda t, y: [law.rate(y[0], v, N, SCALAR)], (0, x[-1] / v), [0.0], method="Radau",
                    t_eval=x / v, rtol=1e-11, atol=1e-16)
    F = law.force(sol.y[0], v, N)
    assert np.allclose(F, N * 0.3 * (1 - np.exp(-2e5 * x / 1.2)), rtol=1e-8, atol=1e-12)


def test_karnopp_by_hand():
    law = fl.Karnopp(mu_s=0.5, mu_k=0.4, eta=1e-3)
    N = 2.0
    cases = [  # (v, hold) -> F: in the band the holding force up to mu_s N, outside mu_k N sgn v
        (0.0, 0.3, 0.3), (5e-4, -0.9, -0.9), (-5e-4, 1.5, 1.0), (0.0, -7.0, -1.0), (2e-3, 0.3, 0.8),
        (-0.5, 0.3, -0.8), (1e-3, 0.0, 0.8)]
    for v, hold, F in cases:
        assert law.force(v, N, NUMPY, hold, 1.0) == pytest.approx(F, rel=1e-15)
        assert law.force(v, N, SCALAR, hold, 1.0) == pytest.approx(F, rel=1e-15)
    assert [bool(law.stick(v, N, NUMPY, hold, 1.0)) for v, hold, _ in cases] == [True, True, False, False, False,
                                                                            False, False]


def test_switch_is_the_stern_bearings_switch_model_bit_for_bit():
    """In the law's convention (v = slider - belt, force on the slider -F, hold = the other forces)."""
    p = sb.paper_parameters().updated(k_nl=-0.05)
    st = sb.stiffness(p["k"], p["k1"], p["theta_deg"])
    n = 4000
    x, y = RNG.normal(0, 0.5, n), RNG.uniform(-0.5, 2.0, n)
    vx = p["v_b"] + np.concatenate([RNG.normal(0, 0.01, n // 2), RNG.normal(0, 1.0, n // 2)])
    eta, tau = 0.015, 5e-3
    old, old_stick = sb.switch_friction(x, y, vx, st.k11, st.kc, p["c1"], p["k2"], p["k_nl"], p["mu"], p["v_b"],
                                        p["m"], eta, tau)
    law = fl.Switch(mu=p["mu"], eta=eta, tau=tau)
    N = sb.contact_force(y, p["k2"], p["k_nl"])
    hold = -sb.holding_force(x, y, vx, st.k11, st.kc, p["c1"])
    F, stick = law.force_and_stick(vx - p["v_b"], N, NUMPY, hold, p["m"])
    assert np.array_equal(-F, old) and np.array_equal(stick, old_stick)
    assert 0.05 < stick.mean() < 0.5          # both branches are exercised


def test_coulomb_and_viscous_by_hand():
    assert fl.Coulomb(0.3, 1e-3).force(1e-3, 2.0) == pytest.approx(0.6 * math.tanh(1.0), rel=1e-15)
    assert fl.Coulomb(0.3, 1e-3).force(-5.0, 2.0) == pytest.approx(-0.6, rel=1e-15)
    assert fl.CoulombViscous(0.3, 0.02, 1e-3).force(-5.0, 2.0) == pytest.approx(-2.0 * (0.3 + 0.1), rel=1e-15)


def test_the_monotone_cubic_is_scipys_pchip():
    for n in (2, 3, 7, 50):
        x = np.unique(RNG.uniform(0, 1, n))
        y = RNG.normal(size=x.size)
        u = np.linspace(x[0], x[-1], 2001)
        assert np.allclose(MonotoneCubic.through(x, y)(u), PchipInterpolator(x, y)(u), rtol=0, atol=1e-13)
    # the interval is found by a binary search on floats and arrays, by a tree of IfThenElse on
    # Exudyn's symbols: the same interval, the same cubic, the same bits (knots included)
    from rig.engine import ESYM, esym
    cubic, s = MonotoneCubic.through(x, y), esym.Real("u", 0.0)
    recorded = cubic(s, ESYM)
    u = np.concatenate([x, RNG.uniform(x[0], x[-1], 300)])
    for ui, ai in zip(u, cubic(u)):
        s.SetValue(float(ui))
        assert cubic(float(ui), SCALAR) == ai == recorded.Evaluate()
    x, y = np.array([0, 0.1, 0.3, 0.6, 1.0]), np.array([0, 0.5, 0.6, 0.6, 0.9])
    u = np.linspace(0, 1, 100001)
    assert MonotoneCubic.through(x, y).max_slope() == pytest.approx(
        np.max(np.abs(PchipInterpolator(x, y).derivative()(u))), rel=1e-6)


def test_tabulated_against_the_analytic_laws_it_tabulates():
    """eq. (9) at 40 points: within 1 % of mu0 (measured 0.51 %); the Stribeck curve at 40
    linear points with the same regularization: within 5e-4 (measured 1.35e-4)."""
    v = np.linspace(-1.0, 1.0, 200001)
    eq9 = fl.Eq9()
    assert np.max(np.abs(_table_law().force(v, 1.0) - eq9.force(v, 1.0))) < 0.01 * eq9.mu0
    s = fl.Stribeck()
    grid = np.linspace(0.0, 1.0, 40)
    mu = s.Fc + (s.Fs - s.Fc) * np.exp(-(grid / s.vs) ** 2) + s.sigma2 * grid
    table = fl.Tabulated(v=grid, mu=mu, v_eps=s.v_eps)
    assert np.max(np.abs(table.force(v, 1.0) - s.force(v, 1.0))) < 5e-4
    assert table.force(5.0, 3.0) == pytest.approx(3.0 * mu[-1]) and table.force(0.0, 3.0) == 0.0


def test_tabulated_from_csv_and_stribeck_from_a_fit(tmp_path):
    (tmp_path / "curve.csv").write_text("velocity,F\n0.2,1.0\n0,0\n0.05,2.0\n1.0,0.8\n")
    law = fl.Tabulated.from_csv(tmp_path / "curve.csv", load=4.0, v_eps=0.0)
    assert law.v == (0.0, 0.05, 0.2, 1.0) and law.mu == (0.0, 0.5, 0.25, 0.2)
    assert law.force(-0.05, 2.0) == -1.0 and "curve.csv" in law.provenance()["source"]
    v = np.linspace(0.001, 0.8, 60)
    truth = fl.Stribeck(0.2, 0.5, 0.1, 0.01)
    fit = fit_stribeck(v, 3.0 * truth.force(v, 1.0))             # forces at a 3 N load
    law = fl.Stribeck.from_fit(fit, load=3.0)
    assert (law.Fc, law.Fs, law.vs, law.sigma2) == pytest.approx((0.2, 0.5, 0.1, 0.01), rel=1e-6)
    (tmp_path / "fit.json").write_text('{"robust": {"params": {"Fc": 0.6, "Fs": 1.5, "vs": 0.1, "sigma2": 0.03}}}')
    assert fl.Stribeck.from_fit(tmp_path, load=3.0).Fs == pytest.approx(0.5)
    with pytest.raises(ParameterError, match="'Fs'"):
        fl.Stribeck.from_fit({"Fc": 0.5, "Fs": 0.2, "vs": 0.1, "sigma2": 0.0})


@pytest.mark.parametrize("make,match", [
    (lambda: fl.Tabulated(v=[0, 0.1, 0.1], mu=[0, 1, 2]), "increase strictly"),
    (lambda: fl.Tabulated(v=[-0.1, 0, 0.1], mu=[0, 0, 1]), "negative"),
    (lambda: fl.Tabulated(v=[0.01, 0.1], mu=[0.2, 0.1], v_eps=0.0), r"through \(0, 0\)"),
    (lambda: fl.Tabulated(v=[0, np.nan], mu=[0, 1]), "NaN"),
    (lambda: fl.Coulomb(mu=-0.1), "'mu' of coulomb"), (lambda: fl.LuGre(Fs=0.01), "'Fs'"),
    (lambda: fl.Karnopp(mu_s=0.1, mu_k=0.2), "'mu_s'"), (lambda: fl.law_named("lugr"), "did you mean 'lugre'"),
    (lambda: fl.law_named("tabulated"), "needs its points"), (lambda: fl.Eq9.of({"mu0": 1}), "needs the param")])
def test_bad_laws_are_refused_with_a_clear_message(make, match):
    with pytest.raises(ParameterError, match=match):
        make()


# --- every law on every namespace, its parameters, its stiffness ---------------------------------

def _call(law, xp, v, N, z, hold):
    if law.kind == "state":
        return law.force(z, v, N, xp), law.rate(z, v, N, xp)
    if law.kind == "stick":
        return (law.force(v, N, xp, hold, 1.5),)
    return (law.force(v, N, xp),)


@pytest.mark.parametrize("name", list(BUILT))
def test_every_law_evaluates_on_floats_arrays_and_symbols(name):
    from rig.engine import ESYM, esym

    law = BUILT[name]
    N = RNG.uniform(0.0, 5.0, V.size)
    hold = RNG.normal(0.0, 2.0, V.size)
    z = RNG.uniform(-1, 1, V.size) * (law.z_bound() if law.has_state else 0.0)
    arrays = _call(law, NUMPY, V, N, z, hold)
    sym = {k: esym.Real(k, 0.0) for k in ("v", "N", "z", "hold")}
    recorded = _call(law, ESYM, sym["v"], sym["N"], sym["z"], sym["hold"])
    for i in range(V.size):
        floats = _call(law, SCALAR, float(V[i]), float(N[i]), float(z[i]), float(hold[i]))
        for k, x in (("v", V[i]), ("N", N[i]), ("z", z[i]), ("hold", hold[i])):
            sym[k].SetValue(float(x))
        for a, f, r in zip(arrays, floats, recorded):
            assert float(f) == pytest.approx(a[i], rel=1e-13, abs=1e-300)
            assert r.Evaluate() == pytest.approx(a[i], rel=1e-13, abs=1e-300)


@pytest.mark.parametrize("name", list(BUILT))
def test_every_law_states_its_parameters(name):
    law = BUILT[name]
    ps = law.parameters()
    assert set(ps) == set(law.SPEC) and all(r["unit"] and r["source"] and r["range"] for r in ps.records())
    assert law.provenance()["law"] == name and law.provenance()["parameters"] == ps.as_dict()
    if name != "tabulated":
        assert type(law).of(ps) == law
        changed = {k: 1.5 * v for k, v in ps.items()}
        assert type(law).of({**changed, "unrelated": 1.0}).parameters().as_dict() == changed
        assert law.with_values({"nothing": 1.0}) == law
    assert law.has_state == (name in ("lugre", "dahl"))


@pytest.mark.parametrize("name", [n for n in BUILT if BUILT[n].kind != "stick"])
def test_stated_stiffness_agrees_with_the_measured_one(name):
    """The derived rates against the ones measured from the law's values (within 1 %)."""
    law = BUILT[name]
    N, v_scale, m = 2.35, 0.0126, 0.24
    stated, measured = law.stiff_rates(N, v_scale, m), estimate_rates(law, N, v_scale, m)
    if law.has_state:
        assert stated["sigma0"] == pytest.approx(max(measured[f"{name} relaxation"],
                                                     measured[f"{name} stiffness"]), rel=0.01)
    else:
        assert max(stated.values()) == pytest.approx(measured[f"{name} slope"], rel=0.01)


def test_a_law_with_a_different_load_reference_is_the_same_at_its_own_load():
    """LuGre with Fn = 2 N and sigma0 at 2 N: under N = 2 N the Fn = 1 set with sigma0/2 and sigma1/2."""
    a = fl.LuGre(Fn=2.0)
    b = replace(a, sigma0=a.sigma0 / 2, sigma1=a.sigma1 / 2, Fn=1.0)
    z = RNG.uniform(-1, 1, V.size) * a.z_bound()
    assert np.allclose(a.force(z, V, 2.0), b.force(z, V, 2.0), rtol=1e-13, atol=1e-18)
    assert np.allclose(a.rate(z, V, 2.0), b.rate(z, V, 2.0), rtol=1e-13, atol=1e-18)
