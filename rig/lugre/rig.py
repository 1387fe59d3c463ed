"""Exudyn rigs with LuGre friction: a torsional shaft and a translational mass on a spring.

One equation covers both (``r = 1`` for the mass, ``q`` = x; for the shaft ``q`` = theta)::

    I q'' + c (q' - Omega) + k (q - Omega t) = u(t) - r F(z, v),     v = r q' - vb(t)
    z' = v - |v| z / g(v),      F = sigma0 z + sigma1 z' + sigma2 v          (models.lugre)

with the drives
  * ``velocity``: the sliding velocity is imposed, ``v(t) = v_mean + v_amp sin(2 pi n t/60)``
    (the body's own dynamics do not matter, only z is integrated);
  * ``force``: an applied force (torque) ``u(t) = u0 + u_amp sin(2 pi n t/60) + u_rate t``
    on the body, the surface at rest or moving at ``vb(t)``;
  * ``pull``: the far end of the spring (shaft coupling) driven at speed ``Omega``: the
    classic stick-slip test of a mass on a spring dragged at a set speed.
Programs may be combined (a pull with a force program and a moving surface).

In Exudyn, ``[q, q', z]`` are the three coordinates of one ``NodeGenericODE1`` and the
equations are one ``ObjectGenericODE1`` whose right-hand side is the friction callback
(``LuGre.force`` / ``LuGre.z_rate``) recorded once as an Exudyn symbolic user function and
evaluated in C++. z is an Exudyn coordinate, not a hidden Python state. The same right-hand
side, evaluated with floats, is what :func:`solve_scipy` integrates for comparisons.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from models.lugre import LuGre, StaticStribeck
from models.parameters import ParameterError

TWO_PI_OVER_60 = 2.0 * math.pi / 60.0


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

    @classmethod
    def mass_spring(cls, m: float, k: float, xi: float) -> "Oscillator":
        """Mass m (kg) on spring k (N/m) with damping ratio xi: c = 2 xi sqrt(k m)."""
        return cls(m, 2.0 * xi * math.sqrt(k * m), k, 1.0, "x")

    @classmethod
    def shaft(cls, j: float, c_s: float, k_s: float, r: float) -> "Oscillator":
        """Torsional shaft: inertia j (kg m^2), c_s (N m s/rad), k_s (N m/rad), journal radius r (m)."""
        return cls(j, c_s, k_s, r, "theta")


@dataclass(frozen=True)
class Drive:
    """Inputs of a run (see module doc). n_rpm sets the frequency of all sine programs."""

    kind: str = "pull"               # "velocity", "force" or "pull"
    Omega: float = 0.0               # spring-end speed, m/s or rad/s (pull)
    u0: float = 0.0                  # applied force/torque offset, N or N m
    u_amp: float = 0.0               # its sine amplitude
    u_rate: float = 0.0              # its ramp rate, N/s or N m/s
    v_mean: float = 0.0              # surface (velocity drive: sliding) velocity, m/s
    v_amp: float = 0.0               # its sine amplitude, m/s
    n_rpm: float = 0.0               # rotational frequency of the sine programs, rpm

    def __post_init__(self):
        if self.kind not in ("velocity", "force", "pull"):
            raise ParameterError(f"drive kind {self.kind!r} must be 'velocity', 'force' or 'pull'")

    def surface_velocity(self, t, m=np):
        """vb(t) (m/s): with the velocity drive, the imposed sliding velocity."""
        return self.v_mean + self.v_amp * m.sin(TWO_PI_OVER_60 * self.n_rpm * t)

    def applied(self, t, m=np):
        """u(t), N or N m."""
        return self.u0 + self.u_amp * m.sin(TWO_PI_OVER_60 * self.n_rpm * t) + self.u_rate * t


class _FloatMath:
    """Scalar math for the reference solvers (faster than numpy on floats)."""
    exp = staticmethod(math.exp)
    sin = staticmethod(math.sin)
    tanh = staticmethod(math.tanh)
    abs = staticmethod(abs)


def n_states(friction, drive: Drive) -> int:
    """1 (z only, imposed velocity), 2 (q, q': static friction) or 3 (q, q', z)."""
    if drive.kind == "velocity":
        if isinstance(friction, StaticStribeck):
            raise ParameterError("the imposed-velocity drive needs a LuGre model (a state z)")
        return 1
    return 2 if isinstance(friction, StaticStribeck) else 3


def rhs(t, q, friction, body: Oscillator, drive: Drive, m=_FloatMath):
    """Right-hand side ``d/dt [q, q', z]`` (``[z]``: imposed velocity; ``[q, q']``: static law).

    ``friction`` is a :class:`LuGre` or a :class:`StaticStribeck` -- the friction callback.
    """
    if drive.kind == "velocity":
        return [friction.z_rate(q[0], drive.surface_velocity(t, m), m)]
    pos, vel = q[0], q[1]
    v = body.lever * vel - drive.surface_velocity(t, m)
    if isinstance(friction, StaticStribeck):
        F, rates = friction.force(v, m), []
    else:
        F, rates = friction.force(q[2], v, m), [friction.z_rate(q[2], v, m)]
    spring = body.stiffness * (pos - drive.Omega * t) + body.damping * (vel - drive.Omega)
    acc = (drive.applied(t, m) - spring - body.lever * F) / body.inertia
    return [vel, acc] + rates


@dataclass
class Result:
    """Time histories of one run (uniform grid ``t``)."""

    t: np.ndarray
    z: np.ndarray
    v: np.ndarray           # sliding velocity, m/s
    F: np.ndarray           # friction force, N
    q: np.ndarray | None = None      # body coordinate (m or rad)
    qd: np.ndarray | None = None     # its rate
    u: np.ndarray | None = None      # applied force/torque
    spring: np.ndarray | None = None  # spring (+damper) force/torque on the body
    wall_s: float = 0.0
    solver: str = ""
    info: dict = field(default_factory=dict)

    def signals(self, unit_q: str = "m") -> dict:
        """Columns for signals.parquet (names carry units)."""
        out = {"z_m": self.z, "sliding_velocity_m_s": self.v, "friction_force_N": self.F}
        if self.q is not None:
            rate = "m_s" if unit_q == "m" else "rad_s"
            out.update({f"q_{unit_q}": self.q, f"q_dot_{rate}": self.qd,
                        "applied_N_or_Nm": self.u, "spring_N_or_Nm": self.spring})
        return out


def derived(t, y, friction: LuGre, body: Oscillator, drive: Drive, wall: float, solver: str,
            info: dict | None = None) -> Result:
    """Fill a :class:`Result` from the state history ``y`` (n_states, N)."""
    t = np.asarray(t, dtype=float)
    if drive.kind == "velocity":
        z = y[0]
        v = drive.surface_velocity(t) + 0 * t
        return Result(t, z, v, friction.force(z, v), wall_s=wall, solver=solver, info=info or {})
    pos, vel = y[0], y[1]
    v = body.lever * vel - drive.surface_velocity(t)
    if isinstance(friction, StaticStribeck):
        z, F = np.zeros_like(t), friction.force(v)
    else:
        z = y[2]
        F = friction.force(z, v)
    spring = body.stiffness * (pos - drive.Omega * t) + body.damping * (vel - drive.Omega)
    return Result(t, z, v, F, pos, vel, drive.applied(t) + 0 * t, spring,
                  wall, solver, info or {})


# --- Exudyn ---------------------------------------------------------------------------
SOLVERS = ("DOPRI5", "RK44", "GeneralizedAlpha")


def _settings(solver: str, duration: float, h: float, dt_out: float, rtol: float):
    from rig.engine import quiet_settings

    # adaptive: numberOfSteps sets the largest step; keep it at the output period so the
    # sensors sample every period
    n_steps = max(1, int(round(duration / (dt_out if solver == "DOPRI5" else h))))
    ss = quiet_settings(duration, n_steps, dt_out)
    ti = ss.timeIntegration
    ti.relativeTolerance = rtol
    ti.absoluteTolerance = rtol * 1e-3
    # Exudyn's implicit step adaptation (on by default), together with modified Newton,
    # was measured to accept diverged steps on this ODE1 system (a final step with
    # |v| = 1e5 m/s; the whole run at h = 1e-5 s): keep the step fixed.
    ti.adaptiveStep = solver != "GeneralizedAlpha"
    ti.newton.useModifiedNewton = True
    return ss


def build_exudyn(friction: LuGre, body: Oscillator, drive: Drive, z0: float = 0.0):
    """The Exudyn system: one NodeGenericODE1 [q, q', z] and one ObjectGenericODE1.

    Returns ``(SC, mbs, sensor)``; the symbolic right-hand side is recorded once and kept
    alive with ``mbs`` (:func:`rig.engine.install_symbolic_generic_ode1_rhs`).
    """
    import exudyn as exu
    import exudyn.itemInterface as eii

    from rig.engine import ESYM, install_symbolic_generic_ode1_rhs

    exu.config.printToConsole = False
    n = n_states(friction, drive)
    y0 = {1: [z0], 2: [0.0, 0.0], 3: [0.0, 0.0, z0]}[n]
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    node = mbs.AddNode(eii.NodeGenericODE1(referenceCoordinates=[0.0] * n, initialCoordinates=y0,
                                           numberOfODE1Coordinates=n))
    obj = mbs.AddObject(eii.ObjectGenericODE1(nodeNumbers=[node]))

    install_symbolic_generic_ode1_rhs(mbs, obj, lambda t, q: rhs(t, q, friction, body, drive, ESYM), n)
    sensor = mbs.AddSensor(eii.SensorNode(nodeNumber=node, storeInternal=True,
                                          outputVariableType=exu.OutputVariableType.Coordinates))
    mbs.Assemble()
    return SC, mbs, sensor


def default_step(friction, body: Oscillator, drive: Drive, v_scale: float) -> float:
    """A fixed step for RK44 inside its stability region: 1/4 of 2.8/(largest rate)."""
    if isinstance(friction, StaticStribeck):
        return 0.7 * friction.v_eps * body.inertia / (friction.Fs * body.lever ** 2)
    rate = friction.relaxation_rate(max(v_scale, 1e-6))
    if drive.kind != "velocity":
        stiff = friction.sigma0 * body.lever ** 2 / body.inertia
        rate = max(rate, math.sqrt(stiff + body.stiffness / body.inertia),
                   (friction.sigma1 + friction.sigma2) * body.lever ** 2 / body.inertia)
    return 0.7 / rate


def simulate(friction: LuGre, body: Oscillator, drive: Drive, duration: float,
             dt_out: float = 1e-3, solver: str = "GeneralizedAlpha", h: float | None = None,
             rtol: float = 1e-7, z0: float = 0.0) -> Result:
    """Run the Exudyn rig and return the histories on the grid ``0, dt_out, ..., duration``.

    Parameters
    ----------
    friction : LuGre
    body : Oscillator
    drive : Drive
    duration : float, s
    dt_out : float, s
        Output period.
    solver : {"GeneralizedAlpha", "DOPRI5", "RK44"}
        Implicit GeneralizedAlpha (trapezoidal rule on ODE1 coordinates; default: measured
        fastest at the accuracy needed, see docs/findings_lugre.md) with step ``h``
        (default ``min(dt_out, 2e-4 s)``); adaptive DOPRI5 (steps at most ``dt_out``); or
        RK44 with fixed step ``h`` (default from :func:`default_step`, inside its stability
        region -- the LuGre z equation relaxes at |v|/g(v), up to 1e5 1/s).
    rtol : float
        Relative tolerance of DOPRI5 (absolute: rtol * 1e-3).
    """
    import exudyn as exu

    if solver not in SOLVERS:
        raise ParameterError(f"solver {solver!r} must be one of {', '.join(SOLVERS)}")
    if not (duration > 0 and dt_out > 0):
        raise ParameterError(f"duration ({duration}) and dt_out ({dt_out}) must be > 0 s")
    v_scale = max(abs(drive.v_mean) + abs(drive.v_amp), abs(drive.Omega) * body.lever, 0.01)
    if h is None:
        h = default_step(friction, body, drive, v_scale) if solver == "RK44" else 2e-4
    h = min(h, dt_out)
    # the sensor grid is exact only if the step divides the output period
    h = dt_out / math.ceil(dt_out / h - 1e-9)
    SC, mbs, sensor = build_exudyn(friction, body, drive, z0)
    ss = _settings(solver, duration, h, dt_out, rtol)
    t0 = time.perf_counter()
    exu.SolveDynamic(mbs, ss, solverType=getattr(exu.DynamicSolverType, solver))
    wall = time.perf_counter() - t0
    data = mbs.GetSensorStoredData(sensor)
    t = np.arange(0.0, duration + 0.5 * dt_out, dt_out)
    y = np.vstack([np.interp(t, data[:, 0], data[:, i + 1]) for i in range(data.shape[1] - 1)])
    info = {"solver": solver, "step_s": h if solver != "DOPRI5" else None,
            "rtol": rtol if solver == "DOPRI5" else None, "stored_rows": int(len(data))}
    return derived(t, y, friction, body, drive, wall, f"Exudyn {solver}", info)


def solve_scipy(friction: LuGre, body: Oscillator, drive: Drive, duration: float,
                dt_out: float = 1e-3, method: str = "LSODA", rtol: float = 1e-8,
                z0: float = 0.0) -> Result:
    """The same equations with scipy ``solve_ivp`` (LSODA or Radau), for comparison."""
    from scipy.integrate import solve_ivp

    n = n_states(friction, drive)
    y0 = {1: [z0], 2: [0.0, 0.0], 3: [0.0, 0.0, z0]}[n]
    t = np.arange(0.0, duration + 0.5 * dt_out, dt_out)
    z_atol = friction.z_bound() * 1e-6 if n != 2 else None
    atol = {1: [z_atol], 2: [1e-10, 1e-9], 3: [1e-10, 1e-9, z_atol]}[n]
    t0 = time.perf_counter()
    sol = solve_ivp(lambda tt, y: rhs(tt, y, friction, body, drive), (0.0, t[-1]), y0,
                    method=method, t_eval=t, rtol=rtol, atol=atol)
    wall = time.perf_counter() - t0
    if not sol.success:
        raise RuntimeError(f"solve_ivp {method} failed: {sol.message}")
    return derived(t, sol.y, friction, body, drive, wall, f"scipy {method}",
                   {"nfev": int(sol.nfev)})
