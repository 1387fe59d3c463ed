"""The LuGre friction model (Canudas de Wit et al. 1995) and its special cases.

The bristle state ``z`` (m) obeys, for a sliding velocity ``v`` (m/s)::

    dz/dt = v - |v| z / g(v),        g(v) = (Fc + (Fs - Fc) exp(-(v/vs)^2)) / sigma0
    F     = sigma0 z + sigma1 dz/dt + sigma2 v

Reading of the source paper (002, eq. 4). The paper prints both
``dz/dt = v - sigma0 |v| z / g(v)`` and ``sigma0 g(v) = Fc + ...``; taken together they are
inconsistent in units and would make the steady state ``Fss / sigma0`` instead of eq. (5).
We take ``g`` in metres (the second line) and drop the extra ``sigma0`` of the first, which is
the original model and reproduces the paper's own steady state eq. (5) and Dahl form eq. (6).

Units. All forces here are absolute (N, N/m, N s/m). The paper's Table 1 gives friction
*coefficients*; :mod:`models.friction_materials` multiplies them by a normal load.

Every function takes an optional array namespace ``xp`` (:mod:`models.numerics`) so that the
same expressions are evaluated with numpy, with floats (the reference ODE,
:mod:`models.lugre_oscillator`) or recorded by Exudyn's symbolic engine (the rig). The steady
curve of eq. (5) is written once, in :func:`stribeck_level` and :func:`steady_friction`.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from models.parameters import ParameterError


def stribeck_level(v, Fc, Fs, vs, xp=np):
    """Stribeck level ``Fc + (Fs - Fc) exp(-(v/vs)^2)`` (units of Fc, Fs; always > 0).

    ``v`` and ``vs`` in m/s (or any one velocity unit).
    """
    return Fc + (Fs - Fc) * xp.exp(-(v / vs) ** 2)


def steady_friction(v, Fc, Fs, vs, sigma2, xp=np, v_eps: float = 0.0):
    """Eq. (5): the steady friction ``stribeck_level(v) sgn(v) + sigma2 v``.

    With ``v_eps > 0`` (m/s) the sign is regularized as ``tanh(v / v_eps)``: the static
    Stribeck law a simulation can integrate (:class:`StaticStribeck`). Forces in the units of
    Fc, Fs; ``sigma2`` in those units per m/s.

    >>> float(steady_friction(np.float64(0.2), 1.0, 1.5, 0.1, 0.4))    # 1 + 0.5 e^-4 + 0.08
    1.0891578194443672
    """
    sign = xp.sign(v) if v_eps == 0.0 else xp.tanh(v / v_eps)
    return stribeck_level(v, Fc, Fs, vs, xp) * sign + sigma2 * v


class PassivityWarning(UserWarning):
    """A LuGre parameter set breaks the dissipativity condition (see :meth:`LuGre.passivity_margin`)."""


@dataclass(frozen=True)
class LuGre:
    """LuGre parameters in absolute units.

    Parameters
    ----------
    sigma0 : float
        Bristle stiffness, N/m (> 0).
    sigma1 : float
        Bristle damping, N s/m (>= 0).
    sigma2 : float
        Viscous friction, N s/m (>= 0).
    Fc : float
        Coulomb friction force, N (> 0).
    Fs : float
        Stiction force, N (>= Fc).
    vs : float
        Stribeck velocity, m/s (> 0).
    """

    sigma0: float
    sigma1: float
    sigma2: float
    Fc: float
    Fs: float
    vs: float

    def __post_init__(self):
        checks = [("sigma0", self.sigma0 > 0, "(0, inf) N/m"),
                  ("sigma1", self.sigma1 >= 0, "[0, inf) N s/m"),
                  ("sigma2", self.sigma2 >= 0, "[0, inf) N s/m"),
                  ("Fc", self.Fc > 0, "(0, inf) N"),
                  ("Fs", self.Fs >= self.Fc, f"[Fc, inf) = [{self.Fc:g}, inf) N"),
                  ("vs", self.vs > 0, "(0, inf) m/s")]
        for name, ok, rng in checks:
            value = getattr(self, name)
            if not ok or not math.isfinite(value):
                raise ParameterError(f"LuGre parameter '{name}' = {value!r} is outside the allowed "
                                     f"range {rng}")

    # --- the model -------------------------------------------------------------------
    #: The bristle deflection z is a state (the friction laws' interface, models.friction_laws).
    has_state = True

    def stribeck(self, v, xp=np):
        """Stribeck level ``Fc + (Fs - Fc) exp(-(v/vs)^2)`` in N (always > 0)."""
        return stribeck_level(v, self.Fc, self.Fs, self.vs, xp)

    def g(self, v, xp=np):
        """Velocity-dependent function g(v) in m: the steady bristle deflection."""
        return self.stribeck(v, xp) / self.sigma0

    def z_rate(self, z, v, xp=np):
        """dz/dt in m/s for bristle deflection ``z`` (m) and sliding velocity ``v`` (m/s)."""
        return v - xp.abs(v) * z / self.g(v, xp)

    def force(self, z, v, xp=np):
        """Friction force F = sigma0 z + sigma1 dz/dt + sigma2 v in N (opposes ``v``)."""
        return self.sigma0 * z + self.sigma1 * self.z_rate(z, v, xp) + self.sigma2 * v

    # --- properties ------------------------------------------------------------------
    def steady_force(self, v):
        """Steady-state friction force of eq. (5), N (:func:`steady_friction`)."""
        return steady_friction(np.asarray(v, dtype=float), self.Fc, self.Fs, self.vs, self.sigma2)

    def steady_z(self, v):
        """Steady-state bristle deflection ``g(v) sgn(v)``, m."""
        v = np.asarray(v, dtype=float)
        return self.g(v) * np.sign(v)

    def z_bound(self) -> float:
        """Bound of |z| in m: if |z(0)| <= this, |z(t)| stays <= this for any v(t).

        Canudas de Wit et al. 1995, property 1: ``max g = Fs / sigma0`` (as Fs >= Fc).
        """
        return self.Fs / self.sigma0

    def breakaway_estimate(self) -> float:
        """The paper's estimate of the break-away force, ``sigma0 g(0) = Fs``, in N."""
        return float(self.stribeck(0.0))

    def passivity_margin(self) -> float:
        """``sigma2 Fc / (Fs - Fc) - sigma1`` in N s/m; negative: not dissipative.

        With the storage ``sigma0 z^2 / 2`` the dissipation rate is
        ``F v - d/dt(sigma0 z^2/2) = (sigma1 + sigma2 - sigma1 s) v^2 + sigma0 g s^2 |v|``
        with ``s = z sgn(v) / g(v)``. For |v| -> inf with z at its bound (s -> Fs/Fc) the last
        term vanishes relative to v^2, so the rate stays >= 0 only if
        ``sigma1 <= sigma2 Fc / (Fs - Fc)``. This is the velocity-to-force passivity condition
        of Barabanov and Ortega (IEEE TAC 2000). Fs = Fc always satisfies it.
        """
        if self.Fs == self.Fc:
            return math.inf
        return self.sigma2 * self.Fc / (self.Fs - self.Fc) - self.sigma1

    def check_passivity(self, name: str = "LuGre set") -> bool:
        """Warn (:class:`PassivityWarning`) if the set breaks the passivity condition."""
        margin = self.passivity_margin()
        if margin < 0:
            limit = self.sigma1 + margin
            warnings.warn(f"{name}: sigma1 = {self.sigma1:g} N s/m exceeds sigma2 Fc/(Fs-Fc) = "
                          f"{limit:.4g} N s/m: the LuGre map v -> F is not passive (it can "
                          f"return energy in fast velocity transients)", PassivityWarning,
                          stacklevel=2)
            return False
        return True

    def relaxation_rate(self, v) -> float:
        """Largest rate |v| / g(v) of the z equation, 1/s: how stiff the model is at ``v`` (inf
        where it overflows: a speed far beyond vs)."""
        with np.errstate(over="ignore"):
            return float(np.abs(v) / self.g(np.float64(v)))


@dataclass(frozen=True)
class StaticStribeck:
    """The static Stribeck law of eq. (5), sign regularized: the model LuGre is compared with.

    ``F = (Fc + (Fs - Fc) exp(-(v/vs)^2)) tanh(v / v_eps) + sigma2 v``; ``v_eps`` (m/s) is the
    regularization velocity (the static law itself is discontinuous at v = 0).
    """

    Fc: float
    Fs: float
    vs: float
    sigma2: float
    v_eps: float = 1e-4

    @classmethod
    def of(cls, model: LuGre, v_eps: float = 1e-4) -> "StaticStribeck":
        """The static law with the same Fc, Fs, vs, sigma2 as ``model``."""
        if not v_eps > 0:
            raise ParameterError(f"v_eps = {v_eps!r} m/s must be > 0")
        return cls(model.Fc, model.Fs, model.vs, model.sigma2, v_eps)

    #: A static law: no state (the friction laws' interface, models.friction_laws).
    has_state = False

    def force(self, v, xp=np):
        """Friction force, N (:func:`steady_friction` with the sign regularized)."""
        return steady_friction(v, self.Fc, self.Fs, self.vs, self.sigma2, xp, self.v_eps)


def dahl(sigma0: float, Fc: float) -> LuGre:
    """The Dahl model as a LuGre special case: sigma1 = sigma2 = 0, g = Fc/sigma0 (eq. 6).

    Then ``dF/dt = sigma0 v (1 - F/Fc sgn v)``.
    """
    return LuGre(sigma0=sigma0, sigma1=0.0, sigma2=0.0, Fc=Fc, Fs=Fc, vs=1.0)


def dahl_force_rate(F, v, sigma0: float, Fc: float):
    """Eq. (6): dF/dt of the Dahl model, N/s."""
    return sigma0 * v * (1.0 - F / Fc * np.sign(v))


def critical_pull_rate(model: LuGre, m: float, xi: float, v_d: float) -> float:
    """Force rate k v_d above which steady sliding at v_d is linearly stable, N/s.

    Steady sliding is damped when c + dF/dv(v_d) > 0 with c = 2 xi sqrt(k m) (eq. 5 slope;
    the bristle dynamics are neglected): k > (-dF/dv / (2 xi))^2 / m.
    """
    dv = 1e-6
    slope = float((model.steady_force(v_d + dv) - model.steady_force(v_d - dv)) / (2 * dv))
    if slope >= 0:
        return 0.0
    if xi <= 0:
        return math.inf
    return (-slope / (2 * xi)) ** 2 / m * v_d


def unstable_speeds(model: LuGre, damping: float, v_max: float = 5.0):
    """Range (m/s) of sliding speeds where steady sliding is linearly unstable,
    ``damping + dF/dv < 0`` (damping in N s/m at the contact, bristle dynamics neglected);
    None if there is none. The Gaussian Stribeck curve is flat at v -> 0, so the range
    starts above zero when sigma2 + damping > 0."""
    v = np.linspace(1e-5, v_max, 50001)
    unstable = damping + np.gradient(model.steady_force(v), v) < 0
    return (float(v[unstable].min()), float(v[unstable].max())) if unstable.any() else None
