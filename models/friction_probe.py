"""The probe every friction law passes before a run, and the stiffness of a law nobody derived.

:func:`probe` evaluates a law (a built-in one or a user's, see :mod:`models.friction_laws` for
the conventions) on a grid of slip velocities (both signs, down to 1e-9 of the rig's speed
scale, and 0) and normal forces (0 to 4 times the rig's), on plain floats (a user's law need
not take arrays). A law passes when at every point

* the force (and for a state law dz/dt at z = 0) is finite;
* the force opposes the slip: ``F v >= 0`` for v != 0 (F has the sign of v, the force on the
  body is -F); a state law is judged at steady state (bristles may spring back in transients),
  a stick law outside its stick band (inside it the force holds the body);
* ``|F| <= bound N``: a coefficient above ``bound`` (10: no dry or lubricated contact we know
  of comes near it) is taken for a unit error, and with N = 0 (contact open) F must be 0;
* a state law reaches a steady state from z = 0 at constant v and N (:func:`steady_state`)
  and is dissipative there (``F v >= 0``).

A law that fails is refused with :class:`LawRefused` (a ParameterError: one line, the law and
the point). :func:`estimate_rates` measures how stiff a law is from its values (for a user's
law, whose stiffness nobody derived): the steepest chord dF/dv of a fine grid, the bristles'
relaxation rate -d(dz/dt)/dz and stiffness dF/dz at steady state.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from models.friction_laws import STATE, STICK
from models.numerics import SCALAR
from models.parameters import ParameterError, check_value

#: The probe grid: slip velocities in units of the rig's speed scale, loads in units of its N.
V_FACTORS = (1e-9, 1e-6, 1e-4, 1e-3, 1e-2, 0.1, 0.3, 1.0, 3.0, 10.0)
N_FACTORS = (0.0, 1e-3, 0.1, 0.5, 1.0, 2.0, 4.0)
#: Where a state law's steady state is checked (the same units).
STEADY_V = (1e-3, 0.01, 0.1, 1.0)
STEADY_N = (0.0, 1.0, 3.0)
#: Holding forces a stick law is probed with, in units of the rig's N.
HOLD_FACTORS = (-3.0, -0.3, 0.0, 0.3, 3.0)
#: The largest friction coefficient |F| / N a law may reach on the grid.
BOUND = 10.0
#: Beyond this |z| (m) a state law counts as having no steady state.
Z_MAX = 1e3


class LawRefused(ParameterError):
    """A friction law failed its probe; the message names the law, the point and the check."""


@dataclass(frozen=True)
class ProbeReport:
    """What the probe found: the number of points, the largest |F| / N, and a state law's
    steady states ``(v, N, z, F)`` (m/s, N, m, N)."""

    law: str
    kind: str
    points: int
    max_ratio: float
    steady: tuple = ()

    def as_dict(self) -> dict:
        """JSON-ready (a run's provenance)."""
        return {"law": self.law, "kind": self.kind, "points": self.points, "max_force_over_N": self.max_ratio,
                "steady_states": [list(s) for s in self.steady]}


def _at(v, N, z=None, hold=None) -> str:
    extra = (f", z = {z:.4g} m" if z is not None else "") + (f", hold = {hold:.4g} N" if hold is not None else "")
    return f"v = {v:.4g} m/s, N = {N:.4g} N{extra}"


def _value(law, what: str, fn, args, at: str) -> float:
    """``fn(*args)`` as a float; whatever goes wrong is a refusal naming the point."""
    try:
        out = float(fn(*args))
    except Exception as e:      # a user's code may raise anything: it is refused, not a traceback
        raise LawRefused(f"friction law {law.name!r}: {what} raised {type(e).__name__} at {at}: {e}"[:400]) from None
    if not math.isfinite(out):
        raise LawRefused(f"friction law {law.name!r}: {what} = {out!r} at {at} (not finite)")
    return out


def _check_force(law, F: float, v: float, N: float, bound: float, at: str, opposing: bool = True,
                 steady: bool = False) -> None:
    if opposing and v != 0.0 and F * v < 0.0:
        why = ("is not dissipative: at steady sliding F v < 0 feeds energy into the motion" if steady else
               "pushes along the slip (F v < 0); a law returns F with the sign of v, the force on the body is -F")
        raise LawRefused(f"friction law {law.name!r}: F = {F:.4g} N at {at} {why}")
    if abs(F) > bound * N * (1.0 + 1e-12):
        raise LawRefused(f"friction law {law.name!r}: |F| = {abs(F):.4g} N at {at} exceeds {bound * N:.4g} N = "
                         f"{bound:g} x N (a coefficient above {bound:g}, or a force that does not vanish with N; "
                         "at N = 0 the contact is open)")


def grid(speed: float, normal_force: float) -> tuple[list[float], list[float]]:
    """The probe's slip velocities (m/s, both signs and 0) and normal forces (N)."""
    v = [-speed * f for f in reversed(V_FACTORS)] + [0.0] + [speed * f for f in V_FACTORS]
    return v, [normal_force * f for f in N_FACTORS]


def probe(law, normal_force: float = 1.0, speed: float = 1.0, bound: float = BOUND) -> ProbeReport:
    """Check ``law`` on the grid of :func:`grid` (see the module doc); raise :class:`LawRefused`
    naming the first point that fails, else return what was found.

    Parameters
    ----------
    law : FrictionLaw
        A built-in law or a user's (:func:`models.friction_user.as_law`).
    normal_force : float
        The rig's normal force (N): the grid goes from 0 to 4 times it.
    speed : float
        The rig's slip speed scale (m/s): the grid goes from 1e-9 to 10 times it.
    bound : float
        The largest |F| / N allowed.
    """
    normal_force = check_value("normal_force", normal_force, 0.0, low_open=True, unit="N")
    speed = check_value("speed", speed, 0.0, low_open=True, unit="m/s")
    vs, Ns = grid(speed, normal_force)
    ratio, count, steady = 0.0, 0, []
    for N in Ns:
        for v in vs:
            if law.kind == STATE:
                at = _at(v, N, 0.0)
                _value(law, "rate", law.rate, (0.0, v, N, SCALAR), at)
                _value(law, "force", law.force, (0.0, v, N, SCALAR), at)
                count += 1
                continue
            for hold in (HOLD_FACTORS if law.kind == STICK else (None,)):
                if hold is None:
                    at, F = _at(v, N), _value(law, "force", law.force, (v, N, SCALAR), _at(v, N))
                else:
                    h = hold * normal_force
                    at = _at(v, N, hold=h)
                    F = _value(law, "force", law.force, (v, N, SCALAR, h, 1.0), at)
                _check_force(law, F, v, N, bound, at, opposing=hold is None or abs(v) >= law.eta)
                ratio = max(ratio, abs(F) / N) if N > 0 else ratio
                count += 1
    if law.kind == STATE:
        for N in (normal_force * f for f in STEADY_N):
            for v in (s * speed * f for f in STEADY_V for s in (-1.0, 1.0)):
                z = steady_state(law, v, N)
                at = _at(v, N, z)
                F = _value(law, "force", law.force, (z, v, N, SCALAR), at)
                _check_force(law, F, v, N, bound, at + " (steady state)", steady=True)
                ratio = max(ratio, abs(F) / N) if N > 0 else ratio
                steady.append((v, N, z, F))
    return ProbeReport(law.name, law.kind, count + len(steady), ratio, tuple(steady))


def steady_state(law, v: float, N: float) -> float:
    """The state z (m) a state law reaches from z = 0 at constant slip ``v`` (m/s) and load ``N`` (N).

    dz/dt = rate(z) is a scalar autonomous equation: z moves monotonically from 0 in the
    direction of rate(0) to the first zero of the rate, found here by widening steps and
    bisection (to the last bit); none up to :data:`Z_MAX` refuses the law (z grows without bound).
    """

    def rate(z):
        return _value(law, "rate", law.rate, (z, v, N, SCALAR), _at(v, N, z))

    r0 = rate(0.0)
    if r0 == 0.0:
        return 0.0
    d = math.copysign(1.0, r0)
    lo, z = 0.0, d * 1e-15
    while abs(z) <= Z_MAX:
        r = rate(z)
        if r == 0.0:
            return z
        if math.copysign(1.0, r) != d:
            return _bisect(rate, lo, z)
        lo, z = z, 4.0 * z
    raise LawRefused(f"friction law {law.name!r} is not dissipative: from z = 0 at {_at(v, N)} the state grows "
                     f"beyond {Z_MAX:g} m without reaching a steady state")


def _bisect(f, a: float, b: float) -> float:
    """The zero of ``f`` between ``a`` (f of one sign) and ``b`` (the other), to the last bit."""
    sa = math.copysign(1.0, f(a))
    while True:
        m = 0.5 * (a + b)
        if m in (a, b):
            return m
        fm = f(m)
        if fm == 0.0:
            return m
        a, b = (m, b) if math.copysign(1.0, fm) == sa else (a, m)


def estimate_rates(law, N: float, v_scale: float, inertia: float | None) -> dict[str, float]:
    """How stiff ``law`` is (1/s), measured from its values at the load ``N`` (N), the slip
    speed scale ``v_scale`` (m/s) and the inertia (kg; None: imposed velocity), keyed by
    ``"<law> slope"``, ``"<law> relaxation"``, ``"<law> stiffness"``.

    A static law: the steepest chord |dF/dv| of a grid of 8 points per decade from 1e-9 to 10
    times ``v_scale`` (both signs) on the inertia; a chord across a jump gives a huge rate, as
    it should. A state law: at its steady states at 0.01, 0.1, 1 times ``v_scale`` the
    relaxation |d(dz/dt)/dz| and, with a body, sqrt(|dF/dz| / inertia) and the damping
    |dF/dv| / inertia.
    """
    name = law.name
    if law.kind != STATE:
        if inertia is None:
            return {}
        s = v_scale * np.logspace(-9.0, 1.0, 81)
        v = np.concatenate([-s[::-1], s])
        F = np.array([_value(law, "force", law.force, (float(x), N, SCALAR), _at(x, N)) for x in v])
        return {f"{name} slope": float(np.max(np.abs(np.diff(F) / np.diff(v)))) / inertia}
    relax = stiff = damp = 0.0
    for u in (f * v_scale * s for f in (0.01, 0.1, 1.0) for s in (-1.0, 1.0)):
        z = steady_state(law, u, N)
        dz, du = 1e-6 * max(abs(z), 1e-12), 1e-6 * abs(u)

        def at(fn, zz, uu):
            return _value(law, "rate" if fn is law.rate else "force", fn, (zz, uu, N, SCALAR), _at(uu, N, zz))
        relax = max(relax, abs(at(law.rate, z + dz, u) - at(law.rate, z - dz, u)) / (2 * dz))
        stiff = max(stiff, abs(at(law.force, z + dz, u) - at(law.force, z - dz, u)) / (2 * dz))
        damp = max(damp, abs(at(law.force, z, u + du) - at(law.force, z, u - du)) / (2 * du))
    rates = {f"{name} relaxation": relax}
    if inertia is not None:
        rates[f"{name} stiffness"] = math.sqrt(stiff / inertia)
        rates[f"{name} damping"] = damp / inertia
    return rates
