"""The friction laws on the stern bearing: which it takes, and their parameters matched to its Coulomb mu.

The stern bearing's own law is the switch model with Coulomb friction ``mu N`` (paper 000).
The others take values chosen so that at the amplitude study's set-up (mu = 0.43, belt at
v_b = 0.15 m/s) a change of law changes the law's form, not its level:

* Coulomb and Coulomb + viscous share ``mu``; their sign is regularized by ``v_eps`` =
  20 mm/s, about the switch model's stick band at h = 1 ms, so that the slope ``mu N / v_eps``
  on the journal is resolved by that step;
* the Stribeck curve (and LuGre's steady curve) is the NBR lining's of paper 002 (Table 1:
  the rubber of water-lubricated stern bearings) scaled so that it reads ``mu`` at ``v_b``
  (:func:`matched_nbr`), falling from the stiction level to the Coulomb level with vs;
* Karnopp's static coefficient is ``mu``, its kinetic one 20 % below;
* the bristles (LuGre, Dahl) take sigma0 = 500 N/m at 1 N: 7.5e3 N/m under the 15 N preload
  (375 times k1), the rubber's tangential stiffness in stick, soft enough that their
  relaxation |v| / g(v) at twice the belt's speed is resolved by h = 1 ms (paper 002's
  1e5 N/m would need h of a few microseconds).

These values do not follow ``mu`` when it is changed: a study that moves mu (the critical
curve) sets them with :func:`matched_nbr`.
"""
from __future__ import annotations

import math

from models.friction_materials import TABLE1
from models.friction_sets import law_entries
from models.parameters import Parameter

#: The built-in laws the stern bearing takes (the first is its own).
LAWS = ("switch", "coulomb", "coulomb-viscous", "eq9", "stribeck", "karnopp", "dahl", "lugre")
#: Built-in laws it does not take, and why.
UNFIT = (("tabulated", "a table needs its points: give --friction FILE.csv (or simulate(friction=Tabulated(...)))"),)
#: The amplitude study's mu and belt speed (m/s) the defaults are matched at.
MU, V_B = 0.43, 0.15


def matched_nbr(mu: float, v_b: float) -> dict[str, float]:
    """The NBR curve of paper 002 (Table 1) scaled to read ``mu`` at the slip speed ``v_b`` (m/s):
    ``{"Fc", "Fs", "vs", "sigma2"}`` (coefficients, m/s, s/m)."""
    Fc, Fs, vs, sigma2 = TABLE1["NBR"]
    scale = mu / (Fc + (Fs - Fc) * math.exp(-((v_b / vs) ** 2)) + sigma2 * v_b)
    return {"Fc": scale * Fc, "Fs": scale * Fs, "vs": vs, "sigma2": scale * sigma2}


_NBR = {k: round(v, 4) for k, v in matched_nbr(MU, V_B).items()}
_SCALED = (f"chosen: paper 002's NBR curve (Table 1) scaled to read mu = {MU:g} at the belt's {V_B:g} m/s "
           "(models.bearing_friction.matched_nbr)")
CHOSEN = {
    "v_eps": (0.02, "chosen: about the switch model's stick band at h = 1 ms (21 mm/s): the slope mu N / v_eps on "
                    "m resolved by that step"),
    **{k: (v, _SCALED) for k, v in _NBR.items()},
    "mu_s": (MU, "chosen: the amplitude study's mu"),
    "mu_k": (round(0.8 * MU, 4), "chosen: 20 % below mu_s, an illustrative drop"),
    "sigma0": (500.0, "chosen: 7.5e3 N/m under the 15 N preload, the rubber's tangential stiffness in stick; its "
                      "relaxation at twice the belt's speed resolved by h = 1 ms (models.bearing_friction)"),
}


def entries(have) -> list[Parameter]:
    """The parameters the stern bearing's laws add to its set (those ``have`` lacks; the
    stick band ``eta`` and the relaxation time ``tau`` follow from the step h)."""
    return law_entries(LAWS, set(have) | {"eta", "tau"}, CHOSEN)
