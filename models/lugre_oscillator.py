"""The reference ODE of the LuGre rigs: a body on a spring with LuGre (or static) friction.

One equation covers the translational mass (``r = 1``, ``q = x``) and the torsional shaft
(``q = theta``, journal radius ``r``)::

    I q'' + c (q' - Omega) + k (q - Omega t) = u(t) - r F(z, v),     v = r q' - vb(t)
    z' = v - |v| z / g(v),      F = sigma0 z + sigma1 z' + sigma2 v          (models.lugre)

with the drives (:class:`Drive`)
  * ``velocity``: the sliding velocity is imposed, ``v(t) = v_mean + v_amp sin(2 pi n t/60)``
    (the body's own dynamics do not matter, only z is integrated);
  * ``force``: an applied force (torque) ``u(t) = u0 + u_amp sin(2 pi n t/60) + u_rate t``
    on the body, the surface at rest or moving at ``vb(t)``;
  * ``pull``: the far end of the spring (shaft coupling) driven at speed ``Omega``: the
    classic stick-slip test of a mass on a spring dragged at a set speed.
Programs may be combined (a pull with a force program and a moving surface).

:func:`rhs` is written once on an array namespace ``xp``: the Exudyn rig
(:mod:`rig.lugre.rig`) records it symbolically, :func:`solve_reference` integrates it with
floats in scipy, :func:`signals` evaluates the derived signals with numpy.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from models.friction_sets import on_arrays
from models.numerics import NUMPY, SCALAR
from models.parameters import ParameterError, check_value

TWO_PI_OVER_60 = 2.0 * math.pi / 60.0

#: The drive programs (see the module doc).
DRIVES = ("velocity", "force", "pull")


@dataclass(frozen=True)
class Oscillator:
    """The body: inertia I (kg or kg m^2), damping c, stiffness k, lever r (m; 1 = translational).

    ``label`` names the coordinate: ``"x"`` (m) or ``"theta"`` (rad).
    """

    inertia: float
    damping: float
    stiffness: float
    lever: float = 1.0
    label: str = "x"

    def __post_init__(self):
        names = ("m", "c", "k", "lever") if self.label == "x" else ("j", "c_s", "k_s", "r")
        for name, value, low_open in zip(names, (self.inertia, self.damping, self.stiffness, self.lever),
                                         (True, False, False, True)):
            check_value(name, value, 0.0, low_open=low_open)

    @classmethod
    def mass_spring(cls, m: float, k: float, xi: float) -> "Oscillator":
        """Mass m (kg) on spring k (N/m) with damping ratio xi: c = 2 xi sqrt(k m)."""
        m, k = check_value("m", m, 0.0, low_open=True, unit="kg"), check_value("k", k, 0.0, unit="N/m")
        xi = check_value("xi", xi, 0.0)
        return cls(m, 2.0 * xi * math.sqrt(k * m), k, 1.0, "x")

    @classmethod
    def shaft(cls, j: float, c_s: float, k_s: float, r: float) -> "Oscillator":
        """Torsional shaft: inertia j (kg m^2), c_s (N m s/rad), k_s (N m/rad), journal radius r (m)."""
        return cls(j, c_s, k_s, r, "theta")

    @property
    def torsional(self) -> bool:
        """True for the shaft (coordinate in rad, loads in N m)."""
        return self.label == "theta"


@dataclass(frozen=True)
class Drive:
    """Inputs of a run (see module doc). n_rpm sets the frequency of all sine programs."""

    kind: str = "pull"               # one of DRIVES
    Omega: float = 0.0               # spring-end speed, m/s or rad/s (pull)
    u0: float = 0.0                  # applied force/torque offset, N or N m
    u_amp: float = 0.0               # its sine amplitude
    u_rate: float = 0.0              # its ramp rate, N/s or N m/s
    v_mean: float = 0.0              # surface (velocity drive: sliding) velocity, m/s
    v_amp: float = 0.0               # its sine amplitude, m/s
    n_rpm: float = 0.0               # rotational frequency of the sine programs, rpm

    def __post_init__(self):
        if self.kind not in DRIVES:
            raise ParameterError(f"drive {self.kind!r} is not one of: {', '.join(DRIVES)}")
        for name in ("Omega", "u0", "u_amp", "u_rate", "v_mean", "v_amp"):
            check_value(name, getattr(self, name))
        check_value("n_rpm", self.n_rpm, 0.0, unit="rpm")

    def surface_velocity(self, t, xp=NUMPY):
        """vb(t) (m/s): with the velocity drive, the imposed sliding velocity."""
        return self.v_mean + self.v_amp * xp.sin(TWO_PI_OVER_60 * self.n_rpm * t)

    def applied(self, t, xp=NUMPY):
        """u(t), N or N m."""
        return self.u0 + self.u_amp * xp.sin(TWO_PI_OVER_60 * self.n_rpm * t) + self.u_rate * t


@dataclass(frozen=True)
class AtLoad:
    """A friction law of :mod:`models.friction_laws` (a built-in one or a user's) under the
    constant normal force ``N`` (N): the interface the oscillator calls, that of
    :class:`models.lugre.LuGre` (``force(z, v)``, ``z_rate``, ``z_bound``) for a law with a
    state and of :class:`models.lugre.StaticStribeck` (``force(v)``) for a static one.

    ``peak`` (N): the largest force the law reaches (the probe's), for the run's bounds;
    ``z_max`` (m): a bound of |z| for a user's state law (the built-in bristles have their own).
    """

    law: object
    N: float
    peak: float
    z_max: float = 0.0

    @property
    def has_state(self) -> bool:
        return self.law.has_state

    @property
    def name(self) -> str:
        return self.law.name

    @property
    def Fs(self) -> float:
        """The largest friction force (N): what the bounds take for stiction."""
        return self.peak

    def force(self, *args):
        """``force(z, v[, xp])`` (a state law) or ``force(v[, xp])`` (a static one), N; on numpy
        (the default) a user's law that takes no arrays is evaluated point by point."""
        n = 2 if self.has_state else 1
        values, xp = args[:n], args[n] if len(args) > n else NUMPY
        if xp is NUMPY:
            return on_arrays(lambda *a: self.law.force(*a[:-1], self.N, a[-1]), *values)
        return self.law.force(*values, self.N, xp)

    def z_rate(self, z, v, xp=NUMPY):
        """dz/dt (m/s)."""
        return self.law.rate(z, v, self.N, xp)

    def z_bound(self) -> float:
        """|z| stays within this (m): the bristles' Fs / sigma0, or ``z_max``."""
        return self.law.z_bound() if hasattr(self.law, "z_bound") else self.z_max


def n_states(friction, drive: Drive) -> int:
    """1 (z only, imposed velocity), 2 (q, q': a static law) or 3 (q, q', z)."""
    if drive.kind == "velocity":
        if not friction.has_state:
            name = getattr(friction, "name", "stribeck")
            raise ParameterError(f"the imposed-velocity drive (drive=velocity) needs a friction law with a state "
                                 f"(lugre, dahl, or a state law of one's own), not the static law {name!r}")
        return 1
    return 3 if friction.has_state else 2


def initial_state(friction, drive: Drive, z0: float = 0.0) -> list[float]:
    """The state at t = 0: the body at rest at q = 0, the bristles at ``z0`` (m)."""
    return {1: [z0], 2: [0.0, 0.0], 3: [0.0, 0.0, z0]}[n_states(friction, drive)]


def rhs(t, q, friction, body: Oscillator, drive: Drive, xp=SCALAR):
    """Right-hand side ``d/dt [q, q', z]`` (``[z]``: imposed velocity; ``[q, q']``: static law).

    ``friction`` is a :class:`models.lugre.LuGre`, a :class:`models.lugre.StaticStribeck` or a
    law of models.friction_laws at a load (:class:`AtLoad`) -- the friction callback.
    """
    if drive.kind == "velocity":
        return [friction.z_rate(q[0], drive.surface_velocity(t, xp), xp)]
    pos, vel = q[0], q[1]
    v = body.lever * vel - drive.surface_velocity(t, xp)
    if friction.has_state:
        F, rates = friction.force(q[2], v, xp), [friction.z_rate(q[2], v, xp)]
    else:
        F, rates = friction.force(v, xp), []
    spring = body.stiffness * (pos - drive.Omega * t) + body.damping * (vel - drive.Omega)
    acc = (drive.applied(t, xp) - spring - body.lever * F) / body.inertia
    return [vel, acc] + rates


def signals(t, y, friction, body: Oscillator, drive: Drive) -> dict:
    """The named signals (unit in the name) of a state history ``y`` (n_states, N) on ``t`` (s).

    Always ``sliding_velocity_m_s`` and ``friction_force_N`` (at the contact), ``z_m`` for
    LuGre; with a body (force and pull drives) its coordinate and rate (``x_m``, ``x_dot_m_s``
    or ``theta_rad``, ``theta_dot_rad_s``), the applied load and the load of spring and damper
    on the body (``applied_force_N``, ``spring_force_N`` or ``..._torque_Nm``).
    """
    t = np.asarray(t, dtype=float)
    if drive.kind == "velocity":
        z = y[0]
        v = drive.surface_velocity(t) + 0 * t
        return {"sliding_velocity_m_s": v, "friction_force_N": friction.force(z, v), "z_m": z}
    pos, vel = y[0], y[1]
    v = body.lever * vel - drive.surface_velocity(t)
    out = {"sliding_velocity_m_s": v}
    if friction.has_state:
        out["friction_force_N"] = friction.force(y[2], v)
        out["z_m"] = y[2]
    else:
        out["friction_force_N"] = friction.force(v)
    name, unit, load = ("theta", "rad", "torque_Nm") if body.torsional else ("x", "m", "force_N")
    out[f"{name}_{unit}"] = pos
    out[f"{name}_dot_{unit}_s"] = vel
    out[f"applied_{load}"] = drive.applied(t) + 0 * t
    out[f"spring_{load}"] = -(body.stiffness * (pos - drive.Omega * t) + body.damping * (vel - drive.Omega))
    return out


def coordinate_names(body: Oscillator) -> tuple[str, str]:
    """The signal names of the body's coordinate and rate: ``("x_m", "x_dot_m_s")`` or
    ``("theta_rad", "theta_dot_rad_s")``."""
    return ("theta_rad", "theta_dot_rad_s") if body.torsional else ("x_m", "x_dot_m_s")


def solve_reference(friction, body: Oscillator, drive: Drive, duration: float,
                    dt_out: float = 1e-3, method: str = "LSODA", rtol: float = 1e-8,
                    z0: float = 0.0):
    """Integrate :func:`rhs` with scipy ``solve_ivp`` (LSODA or Radau) on floats.

    Returns ``(t, y, info)``: the output grid ``0, dt_out, ..., duration`` (s), the states
    (n_states, N) and ``{"method", "nfev", "wall_s"}``. A failed solve raises RuntimeError
    with scipy's reason.
    """
    from scipy.integrate import solve_ivp

    n = n_states(friction, drive)
    t = np.arange(0.0, duration + 0.5 * dt_out, dt_out)
    z_atol = friction.z_bound() * 1e-6 if n != 2 else None
    atol = {1: [z_atol], 2: [1e-10, 1e-9], 3: [1e-10, 1e-9, z_atol]}[n]
    t0 = time.perf_counter()
    sol = solve_ivp(lambda tt, y: rhs(tt, y, friction, body, drive), (0.0, t[-1]),
                    initial_state(friction, drive, z0), method=method, t_eval=t, rtol=rtol, atol=atol)
    wall = time.perf_counter() - t0
    if not sol.success:
        raise RuntimeError(f"solve_ivp {method} failed at t = {sol.t[-1]:.6g} s: {sol.message}")
    return t, sol.y, {"method": method, "nfev": int(sol.nfev), "wall_s": wall}
