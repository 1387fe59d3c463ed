"""The parameter sets of the LuGre rig and of its studies (paper 002, 2023, sec. 5).

The friction parameters default to Table 1's NBR lining (``Fn = 1 N``, see
:mod:`models.friction_materials` for the reading of the units) and are named as in the paper:
``rig run lugre-transient --set sigma0=2e5 --set Fs=0.2``. Body and drive values the paper
does not give are marked *chosen*.
"""
from __future__ import annotations

import math

from models.friction_materials import TABLE1, UNITS_NOTE, material_set
from models.friction_sets import law_entries
from models.parameters import Parameter, ParameterSet

PAPER = "MarineShaftLuGre2023"
RPMS = (100.0, 200.0, 300.0)        # rotational speeds of sec. 5.3-5.6, rpm
SPEEDS = (0.1, 0.2, 0.3)            # sliding speeds of sec. 5.2, 5.4, 5.5, m/s
ALPHAS = (0.1, 0.5, 0.9)            # load ratios F_u / Fs of sec. 5.3


def _P(name, value, unit, source, description, low=0.0, low_open=True, high=math.inf, whole=False):
    return Parameter(name, value, unit, source, low=low, low_open=low_open, high=high,
                     description=description, whole=whole)


def friction_entries() -> list[Parameter]:
    """NBR of Table 1 as the default friction (the paper's choice for its validation)."""
    return [material_set("NBR").parameter(k) for k in material_set("NBR")]


MASS = [_P("m", 1.0, "kg", "chosen (paper gives none; Canudas de Wit 1995 use 1 kg)",
           "mass of the slider")]
SHAFT = [
    _P("j", 0.01, "kg m^2", "chosen: equivalent mass j/r^2 = 1 kg at the journal",
       "moment of inertia of the shaft"),
    _P("k_s", 0.02, "N m/rad", "chosen: k_s/r^2 = 2 N/m, the paper's k (sec. 5.6)",
       "torsional stiffness"),
    _P("c_s", 0.0, "N m s/rad", "chosen: undamped, so the Stribeck drop can drive stick-slip",
       "torsional damping", low_open=False),
    _P("r", 0.1, "m", "chosen (paper gives no radius)", "journal radius"),
]


#: Whether a sec. 5 study also runs under every reading of Table 1's units (rig.lugre.readings).
READINGS = _P("readings", 1.0, "-", "chosen: on (0: the study as asked only, about 7x cheaper)",
              "1: report the study under every reading of Table 1 (models.lugre_readings)",
              low_open=False, high=1.0)


def study_set(name: str, extra: list[Parameter], friction: bool = True) -> ParameterSet:
    """The study's parameter set: friction (NBR) + body + drive entries."""
    entries = (friction_entries() if friction else []) + extra
    note = ("Friction: Table 1, NBR lining (nitrile rubber). " if friction else "") + UNITS_NOTE
    return ParameterSet(f"{PAPER} {name}", entries, note)


#: sec. 5.1: g(v) and the steady friction coefficient of the four linings.
STRIBECK_SET = ParameterSet(f"{PAPER} sec. 5.1", [
    _P("sigma0", 1e5, "N/m", f"{PAPER}, sec. 4", "bristle stiffness (scales g)"),
    _P("Fn", 1.0, "N", "chosen: forces equal coefficients", "normal load"),
    _P("v_max", 0.5, "m/s", f"{PAPER}, sec. 5.1", "velocity range [-v_max, v_max]")],
    "The four linings of Table 1. " + UNITS_NOTE)


#: sec. 5.2: friction transient from rest.
TRANSIENT_SET = study_set("sec. 5.2", [READINGS])


#: sec. 5.3: pre-sliding loops of a free mass.
PRESLIDING_SET = study_set("sec. 5.3", MASS + [
    _P("cycles", 2.0, "-", "chosen: two load cycles (closure is judged on the second)",
       "load cycles per run"), READINGS])


#: sec. 5.4: friction-velocity hysteresis.
HYSTERESIS_SET = study_set("sec. 5.4", [
    _P("cycles", 2.0, "-", "chosen: two velocity cycles; the loop is the last", "cycles per run"),
    READINGS])


#: sec. 5.5: break-away force against force rate.
BREAKAWAY_SET = study_set("sec. 5.5", MASS + [
    _P("rate_min", 0.1, "N/s", "chosen", "lowest force rate"),
    _P("rate_max", 1000.0, "N/s", "chosen (paper: pure sliding near 100 N/s)", "highest force rate"),
    _P("n_rates", 9.0, "-", "chosen", "number of rates (log-spaced)", low=2.0, low_open=False,
       whole=True),
    _P("xi", 0.01, "-", "chosen: a lightly damped pulling spring (paper gives none)",
       "damping ratio of the pulling spring, c = 2 xi sqrt(k m)", low_open=False), READINGS])


#: sec. 5.6: mass-spring on a moving surface.
DYNAMIC_SET = study_set("sec. 5.6", MASS + [
    _P("k", 2.0, "N/m", f"{PAPER}, sec. 5.6", "spring stiffness"),
    _P("xi", 0.5, "-", f"{PAPER}, sec. 5.6", "damping ratio, c = 2 xi sqrt(k m)", low_open=False),
    _P("v", 0.1, "m/s", "chosen: the lowest speed of secs. 5.2-5.5",
       "surface speed scale: vb = v (sin(2 pi n t/60) + 1.5)"),
    _P("t_drop", 10.0, "s", "chosen: transient dropped before the Poincare section and PSD",
       "start of the analysed window"), READINGS])


#: sec. 4: LuGre against the static Stribeck law on the shaft.
COMPARE_SET = study_set("LuGre vs Stribeck", SHAFT + [
    _P("Omega", 1.0, "rad/s", "chosen: journal surface at r*Omega = 0.1 m/s, inside the "
       "Stribeck drop", "speed of the driven end of the shaft"),
    _P("v_eps", 1e-4, "m/s", "chosen: regularization of sgn(v) in the static law",
       "regularization velocity"),
    _P("t_drop", 20.0, "s", "chosen", "transient dropped before the statistics")])


#: Table 1's four linings on the same shaft.
LININGS_SET = ParameterSet(f"{PAPER} linings on the shaft", [
    material_set("NBR").parameter("sigma0"), material_set("NBR").parameter("sigma1"),
    material_set("NBR").parameter("Fn"), *[p for p in SHAFT if p.name != "c_s"],
    _P("xi_s", 0.05, "-", "chosen: lightly damped shaft, so start-up transients die out",
       "torsional damping ratio, c_s = 2 xi_s sqrt(k_s j)", low_open=False),
    _P("Omega_min", 0.1, "rad/s", "chosen: journal speed r*Omega = 0.01 m/s", "lowest drive speed"),
    _P("Omega_max", 10.0, "rad/s", "chosen: journal speed 1 m/s, beyond all Stribeck drops",
       "highest drive speed"),
    _P("n_speeds", 8.0, "-", "chosen", "number of drive speeds (log-spaced)", low=2.0,
       low_open=False, whole=True)],
    "Table 1's four linings with the same sigma0, sigma1 and load. " + UNITS_NOTE)


#: The built-in laws the rig takes (its option ``friction``; the first is its own).
FRICTION_LAWS = ("lugre", "dahl", "stribeck", "coulomb", "coulomb-viscous", "eq9")
_STICK = ("not built: the LuGre rig has no stick band (its implicit default solver takes no step-set band); the "
          "stick laws run on the stern bearing")
#: Built-in laws the rig does not take, and why.
FRICTION_UNFIT = (("karnopp", f"Karnopp's law: {_STICK}"), ("switch", f"the switch model: {_STICK}"),
                  ("tabulated", "a table needs its points: give --friction FILE.csv (or "
                                "simulate(friction=Tabulated(...)))"))
_COULOMB = {"mu": (TABLE1["NBR"][0], "chosen: Table 1's Fc of the NBR lining (its Coulomb level)")}

#: The parameters of one run of either body with any drive (``rig run lugre-run``).
RUN_SET = study_set("lugre-run", [
    *MASS,
    _P("k", 2.0, "N/m", "Canudas de Wit 1995 pull test", "spring stiffness (mass rig)",
       low_open=False),
    _P("xi", 0.0, "-", "chosen", "damping ratio (mass rig)", low_open=False),
    *SHAFT,
    _P("Omega", 0.1, "m/s or rad/s", "Canudas de Wit 1995 pull test (0.1 m/s)",
       "spring-end speed", low=-math.inf),
    _P("u0", 0.0, "N or N m", "chosen", "applied force/torque offset", low=-math.inf),
    _P("u_amp", 0.0, "N or N m", "chosen", "applied sine amplitude", low=-math.inf),
    _P("u_rate", 0.0, "N/s or N m/s", "chosen", "applied ramp rate", low=-math.inf),
    _P("v_mean", 0.0, "m/s", "chosen", "surface / imposed sliding velocity mean", low=-math.inf),
    _P("v_amp", 0.0, "m/s", "chosen", "its sine amplitude", low=-math.inf),
    _P("n_rpm", 100.0, "rpm", f"{PAPER}: 100, 200, 300 rpm", "frequency of the sine programs",
       low_open=False),
    _P("sample_rate", 1000.0, "Hz", "chosen", "output rate (alias dt_out, the output period in s)"),
    _P("v_eps", 1e-4, "m/s", "chosen: regularization of sgn(v) in the static law",
       "regularization velocity (friction = stribeck)"),
    _P("h", 2e-4, "s", "measured: accurate to ~1e-6 m on the pull test (docs/findings_lugre.md)",
       "step of GeneralizedAlpha / RK44"),
    _P("rtol", 1e-7, "-", "chosen", "relative tolerance of DOPRI5 (absolute: rtol * 1e-3)", high=1.0),
    *law_entries(FRICTION_LAWS, {*material_set("NBR"), "v_eps"}, _COULOMB)])

