"""Every built-in friction law on every rig it fits, each against an exact or independent result
where one exists; a user's law from a file and from Python, compiled and as a callback, with the
same numbers; the refusals, each naming why (rig.friction, docs/friction_laws.md)."""
import numpy as np
import pytest

from models import friction_laws as fl
from models import lab_stand as ls
from models.friction_probe import LawRefused
from models.friction_sets import on_arrays
from models.parameters import ParameterError
from rig.lab_stand import rig as stand
from rig.lugre import rig as lugre_rig
from rig.stern_bearing import rig as bearing
from rig.stern_bearing.study_sets import run_parameters

LAWS_PY = '''
import math


def coulomb(v, N, xp):
    """Coulomb friction, mu = 0.5, over the stand's creep (written with xp: compiled)."""
    return 0.5 * N * xp.tanh(v / 0.005)


def coulomb_math(v, N, xp):
    """The same law with math (runs as a Python callback)."""
    return 0.5 * N * math.tanh(v / 0.005)


class Bristles:
    """Dahl-like bristles with xp (compiled): 1 mm deep, 0.3 N per N of load in sliding."""
    def rate(self, z, v, N, xp):
        return v - xp.abs(v) * z / 1e-3

    def force(self, z, v, N, xp):
        return N * 300.0 * z


class BristlesMath(Bristles):
    """The same bristles with Python's abs (a callback)."""
    def rate(self, z, v, N, xp):
        return v - abs(v) * z / 1e-3


def wrong_way(v, N, xp):
    return -0.3 * N * xp.tanh(v / 0.005)


from models.friction_laws import Karnopp
stick = Karnopp()
'''


@pytest.fixture(scope="module")
def laws_py(tmp_path_factory):
    path = tmp_path_factory.mktemp("laws") / "my_laws.py"
    path.write_text(LAWS_PY)
    return path


# --- the lab stand -----------------------------------------------------------------------------

def _free_block(**changes):
    """Table 1 with the pendulum detached (the block on k1 alone), exciter off."""
    return ls.machine_driven_chain_table1().updated(m_a=0.0, k2=0.0, k3=0.0, **changes)


def test_lugre_on_the_stand_in_steady_sliding_reaches_its_stribeck_curve():
    """The belt at 0.1 m/s (the rising end of the curve), a viscous term to damp the start: the
    bristles z, the velocity of an extra ODE2 coordinate, settle at the Stribeck curve of their
    law under the block's weight, to round-off (z integrated with RK4's stage values)."""
    p = _free_block(omega_p=57.2958, sigma2=2.0, sigma0=1e4)
    run = stand.simulate(p, ls.lab_stand_options(friction="lugre"), 0.3)
    late = run.time_s >= 0.25
    law = fl.LuGre.of(p)
    want = law.steady_force(run["v_rel_m_s"][late], run["normal_force_N"][late])
    assert np.max(np.abs(run["friction_force_N"][late] / want - 1.0)) < 1e-10
    assert run.context["friction"]["law"] == "lugre" and run.context["friction"]["evaluation"] == "compiled"
    assert "bristle_z_m" in run.signals and run.options["friction"] == "lugre"


def test_a_state_law_on_the_stand_converges_at_fourth_order():
    """Halving the step cuts the error of the block's position 16-fold: z is integrated inside
    the RK4 step, with its stage values (a z frozen over the step would give order 1)."""
    p, o = _free_block(), ls.lab_stand_options(friction="lugre")
    x = [stand.simulate(p.updated(h=5e-4 / n), o, 0.05)["block_x_m"][-1] for n in (20, 40, 80)]
    e1, e2 = abs(x[1] - x[0]), abs(x[2] - x[1])
    assert np.log2(e1 / e2) > 3.5


def test_a_state_law_compiled_and_as_a_callback_gives_the_same_numbers():
    p, o = _free_block(), ls.lab_stand_options(friction="lugre")
    compiled = stand.simulate(p, o, 0.1)
    callback = stand.simulate(p, o, 0.1, friction_mode="callback")
    assert np.max(np.abs(callback["block_x_m"] - compiled["block_x_m"])) <= 1e-15
    assert callback.context["friction"]["evaluation"] == "python callback"
    assert any("ran as a Python callback" in n and "s of the" in n for n in callback.notes)


@pytest.mark.parametrize("law", ["coulomb", "coulomb-viscous", "stribeck", "dahl"])
def test_every_static_and_state_law_runs_on_the_stand(law):
    p = _free_block()
    run = stand.simulate(p, ls.lab_stand_options(friction=law), 0.2)
    assert run.context["friction"]["law"] == law and np.all(np.isfinite(run["block_x_m"]))
    made = fl.LAWS[law].of(p)
    if made.has_state:       # the signal is the law at the sampled state
        want = on_arrays(made.force, run["bristle_z_m"], run["v_rel_m_s"], run["normal_force_N"])
    else:
        want = made.force(run["v_rel_m_s"], run["normal_force_N"])
    assert np.array_equal(run["friction_force_N"], want)


def test_the_tabulated_law_runs_as_the_analytic_law_it_tabulates():
    """The stand's Stribeck curve (sigma2 = 0) tabulated at n points: the run follows the
    analytic law's, closer with more points."""
    p = _free_block()
    s = fl.Stribeck.of(p)
    exact = stand.simulate(p, ls.lab_stand_options(friction="stribeck"), 0.4)["block_x_m"]
    errors = []
    for n in (20, 80):
        v = np.concatenate([[0.0], np.geomspace(1e-4, 0.2, n - 1)])
        table = fl.Tabulated(v=v, mu=s.force(v, 1.0) / np.where(v > 0, np.tanh(v / s.v_eps), 1.0), v_eps=s.v_eps)
        run = stand.simulate(p, None, 0.4, friction=table)
        errors.append(np.max(np.abs(run["block_x_m"] - exact)) / np.ptp(exact))
        assert run.options["friction"] == "user" and run.context["friction"]["law"] == "tabulated"
    assert errors[1] < 3e-3 and errors[1] < errors[0] / 4


def test_a_users_law_from_a_file_compiled_and_as_a_callback(laws_py):
    p = _free_block()
    compiled = stand.simulate(p, None, 0.3, friction=f"{laws_py}:coulomb")
    callback = stand.simulate(p, None, 0.3, friction=f"{laws_py}:coulomb_math")
    assert compiled.context["friction"]["evaluation"] == "compiled"
    assert callback.context["friction"]["evaluation"] == "python callback"
    assert np.max(np.abs(callback["block_x_m"] - compiled["block_x_m"])) < 1e-12
    assert compiled.context["friction"]["file"] == str(laws_py.resolve())
    assert len(compiled.context["friction"]["source_sha256"]) == 64


@pytest.mark.parametrize("option,law,mode,match", [
    ("karnopp", None, "auto", "holding force on the block"),
    ("tabulated", None, "auto", "a table needs its points"),
    ("user", None, "auto", "friction = user: give the law"),
    (None, "wrong_way", "auto", "pushes along the slip"),
    (None, "stick", "auto", "cannot run the stick friction law 'karnopp'"),
    (None, "coulomb_math", "compiled", "cannot be compiled"),
    ("lugre", "coulomb", "auto", "friction is given twice"),
])
def test_the_stand_refuses_a_law_it_cannot_run_saying_why(laws_py, option, law, mode, match):
    with pytest.raises(ParameterError, match=match):
        options = ls.lab_stand_options(**({"friction": option} if option else {}))
        stand.simulate(_free_block(), options, 0.1, friction=law and f"{laws_py}:{law}", friction_mode=mode)


def test_a_refused_law_names_the_point(laws_py):
    with pytest.raises(LawRefused, match=r"at v = -?[0-9.e-]+ m/s, N = [0-9.e-]+ N"):
        stand.simulate(_free_block(), None, 0.1, friction=f"{laws_py}:wrong_way")


def _run(name, settings):
    from rig import experiments
    from rig.study import RunRequest
    setup = experiments.get(name).setup(settings)
    return setup.experiment.run(RunRequest(setup.params, setup.options, setup.duration, True, lambda f, m: None))


@pytest.mark.parametrize("name,settings,match", [
    ("fig4-bifurcation", {"engine": "batched", "friction": "lugre"}, "'friction' = 'lugre' is not modelled"),
    ("reference-readings", {"friction": "stribeck"}, r"reduced equations of eq. \(9\)"),
    ("frame-mode-sweep", {"friction": "dahl"}, "runs cases 1 and 2 with their own law"),
])
def test_studies_of_eq9_alone_refuse_another_law(name, settings, match):
    with pytest.raises(ParameterError, match=match):
        _run(name, settings)


# --- the stern bearing ---------------------------------------------------------------------------

def _bearing(mu: float = 0.3, h: float = 1e-3):
    """The amplitude set below the critical mu (the slider slips all the time: no stick)."""
    return run_parameters().updated(mu=mu, h=h, source="test")


def test_coulomb_on_the_stern_bearing_is_the_switch_model_in_pure_slip():
    """Outside its stick band the switch model is mu N sgn(v); Coulomb's tanh(v / v_eps) with
    v_eps = 5 mm/s is 1 - 1e-26 at the slips of this run: the same run to round-off."""
    p = _bearing(h=5e-3 / 13).updated(v_eps=0.005)
    switch = bearing.simulate(p, None, 20.0)
    coulomb = bearing.simulate(p, bearing.default_options().updated(friction="coulomb"), 20.0)
    assert not switch["stick"].any() and np.min(np.abs(switch["vx_m_s"] - p["v_b"])) > 0.05
    assert np.max(np.abs(coulomb["x_m"] - switch["x_m"])) < 1e-12
    assert np.max(np.abs(coulomb["friction_force_N"] - switch["friction_force_N"])) < 1e-9


def test_karnopp_on_the_stern_bearing_is_the_switch_model_at_mu_k_in_pure_slip():
    """Outside their bands both are mu N sgn(v): Karnopp at mu_k = 0.3 is the switch model at
    mu = 0.3, bit for bit, while the slider slips."""
    p = _bearing().updated(mu_k=0.3, mu_s=0.35)
    karnopp = bearing.simulate(p, bearing.default_options().updated(friction="karnopp"), 20.0)
    switch = bearing.simulate(p, None, 20.0)
    assert np.min(np.abs(switch["vx_m_s"] - p["v_b"])) > 0.05
    assert np.array_equal(karnopp["x_m"], switch["x_m"]) and karnopp.context["friction"]["law"] == "karnopp"


def test_lugre_on_the_stern_bearing_in_steady_slip_reaches_its_steady_force():
    """A flat curve (Fs = Fc = mu) with a viscous term, below the critical mu: the slider
    slips, the bristles settle at g = Fc Fn / sigma0 and the force is the law's steady force
    at every sample, exactly."""
    p = _bearing().updated(Fc=0.3, Fs=0.3, sigma2=0.2)
    run = bearing.simulate(p, bearing.default_options().updated(friction="lugre"), 40.0)
    late = run.time_s >= 35.0
    v, N = run["vx_m_s"][late] - p["v_b"], run["normal_force_N"][late]
    assert np.ptp(v) > 1e-4     # the slip still varies
    assert np.max(np.abs(-run["friction_force_N"][late] / fl.LuGre.of(p).steady_force(v, N) - 1.0)) < 1e-12
    assert run.params["h"] == p["h"]      # the bristles' relaxation is resolved by the rig's step


def test_the_tabulated_law_on_the_stern_bearing_is_the_coulomb_law_it_tabulates():
    """A constant coefficient tabulated (two points) is Coulomb's law with the same v_eps: the
    same run to round-off (the products are formed in another order)."""
    p = _bearing()
    coulomb = bearing.simulate(p, bearing.default_options().updated(friction="coulomb"), 10.0)
    table = fl.Tabulated(v=(0.0, 1.0), mu=(p["mu"], p["mu"]), v_eps=p["v_eps"])
    tabulated = bearing.simulate(p, None, 10.0, friction=table)
    assert np.max(np.abs(tabulated["x_m"] - coulomb["x_m"])) < 1e-12
    assert tabulated.context["friction"]["law"] == "tabulated"


@pytest.mark.parametrize("law", ["coulomb-viscous", "eq9", "stribeck", "dahl"])
def test_every_law_runs_on_the_stern_bearing(law):
    run = bearing.simulate(_bearing(), bearing.default_options().updated(friction=law), 3.0)
    assert run.context["friction"]["law"] == law and np.all(np.isfinite(run["x_m"]))
    assert f"friction {law}" in run.title


def test_a_users_state_law_on_the_stern_bearing_compiled_and_as_a_callback(laws_py):
    p = _bearing()
    compiled = bearing.simulate(p, None, 5.0, friction=f"{laws_py}:Bristles")
    callback = bearing.simulate(p, None, 5.0, friction=f"{laws_py}:BristlesMath")
    assert (compiled.context["friction"]["evaluation"], callback.context["friction"]["evaluation"]) == (
        "compiled", "python callback")
    assert np.max(np.abs(callback["x_m"] - compiled["x_m"])) < 1e-12
    assert compiled.options["friction"] == "user"


# --- the LuGre rig -------------------------------------------------------------------------------

def test_the_lugre_rigs_own_laws_are_its_models_to_the_last_bit():
    """model_of builds the laws from the components: the same signals as the models of
    models.lugre the studies hand to simulate_model."""
    from models.friction_materials import lugre_from_set
    from models.lugre import StaticStribeck, dahl
    p = lugre_rig.parameters()
    model = lugre_from_set(p)
    for law, legacy in (("lugre", model), ("stribeck", StaticStribeck.of(model, p["v_eps"])),
                        ("dahl", dahl(model.sigma0, model.Fc))):
        run = lugre_rig.simulate(p, lugre_rig.run_options(friction=law), 2.0)
        _, body, drive = lugre_rig.model_of(p, lugre_rig.run_options(friction=law))
        ref = lugre_rig.simulate_model(legacy, body, drive, 2.0, h=p["h"])
        assert np.array_equal(run["x_m"], ref["x_m"]) and np.array_equal(run["friction_force_N"],
                                                                         ref["friction_force_N"])


@pytest.mark.parametrize("law", ["coulomb", "coulomb-viscous", "eq9"])
def test_the_other_laws_on_the_lugre_rig_agree_with_scipy(law):
    p = lugre_rig.parameters()
    o = lugre_rig.run_options(friction=law)
    run = lugre_rig.simulate(p, o, 3.0)
    friction, body, drive = lugre_rig.model_of(p, o)
    ref = lugre_rig.solve_scipy(friction, body, drive, 3.0, method="Radau", rtol=1e-10)
    assert np.max(np.abs(run["x_m"] - ref["x_m"])) < 2e-3 * np.ptp(ref["x_m"])


def test_a_users_law_on_the_lugre_rig_compiled_and_as_a_callback(laws_py):
    p = lugre_rig.parameters()
    compiled = lugre_rig.simulate(p, None, 2.0, friction=f"{laws_py}:coulomb")
    callback = lugre_rig.simulate(p, None, 2.0, friction=f"{laws_py}:coulomb_math")
    assert np.max(np.abs(callback["x_m"] - compiled["x_m"])) < 1e-9
    assert callback.context["friction"]["evaluation"] == "python callback"


@pytest.mark.parametrize("options,match", [
    ({"friction": "stribeck", "drive": "velocity"}, "imposed-velocity drive .* needs a friction law with a state"),
    ({"friction": "switch"}, "the switch model: not built"),
])
def test_the_lugre_rig_refuses_what_it_cannot_run(options, match):
    with pytest.raises(ParameterError, match=match):
        lugre_rig.simulate(lugre_rig.parameters(), lugre_rig.run_options(**options), 0.5)


# --- the rigs' chosen values are what their sources say --------------------------------------------

def test_the_stands_laws_are_matched_to_eq9_as_their_sources_say():
    from models.friction import mu_eq9
    from models.lab_stand_friction import MATCHED, matched_stribeck
    p = ls.machine_driven_chain_table1()
    fitted, error = matched_stribeck(p["mu0"], p["alpha"], p["beta"], p["gamma"])
    assert {k: round(v, 4 if k != "vs" else 5) for k, v in fitted.items()} == MATCHED and round(error, 3) == 0.046
    v_b = ls.pulley_speed_deg_s(p) * np.pi / 180 * p["r_bp"]
    assert p["mu"] == round(float(mu_eq9(v_b, p["mu0"], p["alpha"], p["beta"], p["gamma"])), 4)
    assert p["v_eps"] == 1.0 / p["alpha"] and p["sigma0"] * ls.BaseContact.of(p).normal_force(
        -(p["m"] + p["m_s"]) * p["g"] / p["k_by"], 0.0) == pytest.approx(2.35e5, rel=3e-3)   # "2.35e5 N/m"


def test_the_stern_bearings_curve_reads_its_mu_at_the_belts_speed():
    from models.bearing_friction import MU, V_B, matched_nbr
    p = run_parameters()
    assert (p["mu"], p["v_b"]) == (MU, V_B)
    assert fl.Stribeck.of(p).force(-V_B, 1.0) == pytest.approx(-MU, rel=2e-4)      # rounded to 4 digits
    scaled = matched_nbr(0.3, 0.2)
    assert fl.Stribeck(**scaled, v_eps=1e-9).force(0.2, 1.0) == pytest.approx(0.3, rel=1e-12)
