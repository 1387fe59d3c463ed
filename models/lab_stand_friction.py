"""The friction laws on the lab stand: which it takes, and their parameters matched to Table 1's eq. (9).

The stand's own law is eq. (9) of paper 001. The others take values chosen so that a change
of law changes the law's form, not its level: Coulomb's ``mu`` is eq. (9) at the belt's speed
(the block at rest on the moving belt), every sign regularization ``v_eps`` is eq. (9)'s
``1 / alpha`` (``tanh(v / v_eps) = tanh(alpha v)``: the same creep branch), and the Stribeck
curve (also LuGre's and Dahl's levels ``Fc``, ``Fs``, ``vs``) is fitted to eq. (9) over the
slip speeds the stand's cases reach (:func:`matched_stribeck`; a test refits it). The bristles
take paper 002's sigma0, sigma1 at 1 N; under the stand's load N = M g they are sigma0 N, the
tangential stiffness ``k_bx`` of the base in stick that paper 001's eq. (5a) names and does
not give (2.35e5 N/m, a quarter of k_by).

Karnopp's and the switch model need the holding force on the block (the sum of the springs'
and the pendulum's forces), which the stand's connectors do not hand to its contact: they run
on the stern bearing.
"""
from __future__ import annotations

import numpy as np

from models.friction import mu_eq9
from models.friction_laws import Stribeck
from models.friction_sets import law_entries
from models.parameters import Parameter

#: The built-in laws the stand takes (the first is its own).
LAWS = ("eq9", "coulomb", "coulomb-viscous", "stribeck", "dahl", "lugre")
_HOLD = ("needs the holding force on the block (the springs' and the pendulum's forces), which the stand's "
         "connectors do not hand to its contact; it runs on the stern bearing")
#: Built-in laws the stand does not take, and why.
UNFIT = (("karnopp", f"Karnopp's law {_HOLD}"), ("switch", f"the switch model {_HOLD}"),
         ("tabulated", "a table needs its points: give --friction FILE.csv (or simulate(friction=Tabulated(...)))"))
#: The slip speeds (m/s) the Stribeck curve is fitted over: from rest to 0.1 m/s (the slips of
#: case 3 reach 71 mm/s).
FIT_SPEEDS = np.linspace(0.0, 0.1, 2001)
#: Stribeck values fitted to Table 1's eq. (9) by :func:`matched_stribeck` (rounded to 4 digits).
MATCHED = {"Fc": 0.4221, "Fs": 0.7144, "vs": 0.01481}
_FIT = ("calibrated: the Stribeck curve (sigma2 = 0, v_eps = 1/alpha) least-squares fitted to Table 1's eq. (9) "
        "over 0-0.1 m/s (max error 0.046, models.lab_stand_friction.matched_stribeck)")
CHOSEN = {
    "mu": (0.5291, "chosen: eq. (9) of Table 1 at the belt's 12.6 mm/s (the block at rest on the moving belt)"),
    "v_eps": (0.005, "chosen: 1/alpha of Table 1's eq. (9): tanh(v/v_eps) = tanh(alpha v), the same creep branch"),
    "Fc": (MATCHED["Fc"], _FIT), "Fs": (MATCHED["Fs"], _FIT), "vs": (MATCHED["vs"], _FIT),
    "sigma2": (0.0, "chosen: 0, eq. (9) has no viscous rise (it falls with gamma)"),
    "sigma0": (1e5, "paper 002, sec. 4, at Fn = 1 N: under the block's weight the base's tangential stiffness in "
                    "stick, k_bx of paper 001 eq. (5a) (not given): 2.35e5 N/m, a quarter of k_by"),
}


def entries(have) -> list[Parameter]:
    """The parameters the stand's laws add to its set (those ``have`` lacks)."""
    return law_entries(LAWS, have, CHOSEN)


def matched_stribeck(mu0: float = 0.5, alpha: float = 200.0, beta: float = 0.7, gamma: float = 3.0
                     ) -> tuple[dict, float]:
    """The Stribeck curve (sigma2 = 0, v_eps = 1/alpha) closest to eq. (9) in least squares over
    :data:`FIT_SPEEDS`: ``({"Fc", "Fs", "vs"}, largest error)`` (coefficients, m/s)."""
    from scipy.optimize import least_squares

    target = mu_eq9(FIT_SPEEDS, mu0, alpha, beta, gamma)

    def residual(x):
        Fc, Fs, vs = x
        return Stribeck(Fc, max(Fs, Fc), vs, 0.0, 1.0 / alpha).force(FIT_SPEEDS, 1.0) - target

    fit = least_squares(residual, [0.4, 0.6, 0.01], bounds=([0.01, 0.01, 1e-4], [2.0, 2.0, 1.0]))
    return dict(zip(("Fc", "Fs", "vs"), (float(x) for x in fit.x))), float(np.max(np.abs(fit.fun)))
