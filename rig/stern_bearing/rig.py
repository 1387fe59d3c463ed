"""The stern-bearing slider on the moving belt, built from Exudyn parts.

One point mass (the shaft journal, ``MassPoint2D``, coordinates x and y = rubber compression)
is held by

* ``CoordinateSpringDamper`` k1, c1 (horizontal spring and damper, native);
* ``CartesianSpringDamper`` k (the oblique spring; a symbolic force function projects it on
  its axis at theta, so it acts as ``k e e^T`` exactly as in the model);
* ``CoordinateSpringDamper`` for the rubber contact, symbolic ``max(k2 y + k_nl y^3, 0)``:
  contact is lost where N would turn negative;
* ``CoordinateSpringDamper`` c2 (vertical damper) and ``LoadCoordinate`` F (preload);
* a friction-only ``ObjectGenericODE2`` (zero mass matrix) whose symbolic force function sees
  x, y, x' and returns the friction force of a **switch model** (Leine et al. 1998): inside
  the band |v_b - x'| < eta the slider sticks while the force that keeps it there,
  ``F_req = c1 x' + k11 x + kc y`` plus a relaxation term ``m (v_b - x') / tau`` that pulls
  the velocity onto v_b, stays within mu N. Outside, or when that force exceeds mu N, it
  slides with ``mu N sgn``. All user functions are symbolic (C++
  evaluated; NOTES.md): no Python runs in the time loop.

Explicit RK4 with a fixed step; sensors at ``output_step``. ``simulate`` returns a
:class:`SternBearingResult`; ``record_rerun`` writes trajectories, phase portrait, spectra.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from models.parameters import ParameterError
from models.stern_bearing import check_physical, contact_force, equilibrium, stiffness

#: Default integration settings; eta and tau are in units of h (see module docstring).
STEP = 1e-3
BAND_STEPS = 2.0      # eta = BAND_STEPS * (acceleration estimate) * h / 2, see _band
RELAX_STEPS = 5.0     # tau = RELAX_STEPS * h: stable for RK4 (h / tau = 0.2)

_KEYS = ("m", "k", "k1", "k2", "theta_deg", "c1", "c2", "v_b", "F", "k_nl", "mu")


@dataclass
class SternBearingResult:
    """Sensor signals of one run (2000 Hz by default) and what the run was.

    Attributes
    ----------
    t : ndarray
        Time (s).
    x, y : ndarray
        Horizontal displacement and rubber compression (m).
    vx, vy : ndarray
        Velocities (m/s).
    normal_force, friction_force : ndarray
        Contact force N and friction force on the slider (N).
    stick : ndarray of bool
        Sample in a stick phase (inside the band and within the friction limit).
    equilibrium : tuple
        (x_e, y_e) of the static equilibrium (m).
    parameters : dict
        The parameter values used.
    settings : dict
        Step, band, relaxation time, wall time (s).
    """

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    normal_force: np.ndarray
    friction_force: np.ndarray
    stick: np.ndarray
    equilibrium: tuple
    parameters: dict
    settings: dict = field(default_factory=dict)

    def signals(self) -> dict:
        """Signals keyed with their units, for :func:`rig.output.write_signals_parquet`."""
        return {"x_m": self.x, "y_m": self.y, "vx_m_s": self.vx, "vy_m_s": self.vy,
                "normal_force_N": self.normal_force, "friction_force_N": self.friction_force,
                "stick": self.stick.astype(float)}

    def window(self, t_start: float) -> "SternBearingResult":
        """The part of the run from ``t_start`` s on (e.g. the steady state)."""
        sel = self.t >= t_start
        arrays = {k: getattr(self, k)[sel] for k in ("t", "x", "y", "vx", "vy", "normal_force",
                                                     "friction_force", "stick")}
        return SternBearingResult(**arrays, equilibrium=self.equilibrium,
                                  parameters=self.parameters, settings=self.settings)

    def amplitudes(self, t_start: float | None = None) -> dict:
        """Half peak-to-peak amplitudes of x, y, x', y' after ``t_start`` (default: last quarter)."""
        t0 = self.t[-1] * 0.75 if t_start is None else t_start
        w = self.window(t0)
        return {"x": np.ptp(w.x) / 2, "y": np.ptp(w.y) / 2, "vx": np.ptp(w.vx) / 2,
                "vy": np.ptp(w.vy) / 2, "stick_fraction": float(w.stick.mean()),
                "contact_lost_fraction": float((w.normal_force <= 0).mean())}


def _args(p) -> dict:
    d = {k: float(p[k]) for k in _KEYS}
    check_physical(**d)
    return d


def _band(p: dict, h: float) -> float:
    """Half-width eta (m/s) of the stick band, wide enough that no step jumps across it.

    Near a stick the velocity changes by at most about a h per step, with the acceleration
    a ~ (1 + mu) F / m (friction plus spring forces of the order of the preload); a band
    of half-width BAND_STEPS * a * h / 2 catches every crossing.
    """
    accel = (1.0 + p["mu"]) * p["F"] / p["m"]
    return float(BAND_STEPS * accel * h / 2.0)


def build(p, x0, y0, vx0=0.0, vy0=0.0, h=STEP, output_step=5e-4):
    """Build the Exudyn system for parameters ``p`` with the initial state (m, m/s).

    Returns
    -------
    (SystemContainer, MainSystem, dict of sensor numbers, dict of settings)
    """
    import exudyn as exu
    import exudyn.itemInterface as ei

    from rig.engine import install_symbolic, install_symbolic_generic_ode2_force

    p = _args(p)
    st = stiffness(p["k"], p["k1"], p["theta_deg"])
    th = np.deg2rad(p["theta_deg"])
    e = (float(np.cos(th)), float(np.sin(th)))
    eta, tau = _band(p, h), RELAX_STEPS * h
    m, k2, k_nl, mu, v_b, c1 = p["m"], p["k2"], p["k_nl"], p["mu"], p["v_b"], p["c1"]
    k11, kc = float(st.k11), float(st.kc)

    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    ground = mbs.AddObject(ei.ObjectGround())
    g_node = mbs.AddNode(ei.NodePointGround())
    node = mbs.AddNode(ei.NodePoint2D(referenceCoordinates=[0.0, 0.0],
                                      initialCoordinates=[x0, y0],
                                      initialVelocities=[vx0, vy0]))
    mbs.AddObject(ei.MassPoint2D(nodeNumber=node, mass=m))
    mg = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=g_node, coordinate=0))
    mx = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
    my = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=node, coordinate=1))
    mp_ground = mbs.AddMarker(ei.MarkerBodyPosition(bodyNumber=ground))
    mp_body = mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=node))

    mbs.AddObject(ei.CoordinateSpringDamper(markerNumbers=[mg, mx], stiffness=p["k1"], damping=c1))
    mbs.AddObject(ei.CoordinateSpringDamper(markerNumbers=[mg, my], stiffness=0.0, damping=p["c2"]))
    mbs.AddLoad(ei.LoadCoordinate(markerNumber=my, load=p["F"]))

    def oblique(mbs_, t, itemNumber, displacement, velocity, stiffness_, damping, offset):
        # force along the spring axis e, from the displacement projected on it
        s = p["k"] * (displacement[0] * e[0] + displacement[1] * e[1])
        return [s * e[0], s * e[1], 0.0]

    def rubber(mbs_, t, itemNumber, deltaL, deltaL_t, stiffness_, damping, offset):
        return exu.symbolic.max(k2 * deltaL + k_nl * deltaL * deltaL * deltaL, 0.0)

    co = mbs.AddObject(ei.CartesianSpringDamper(markerNumbers=[mp_ground, mp_body],
                                                stiffness=[0, 0, 0], damping=[0, 0, 0]))
    install_symbolic(mbs, co, oblique, "springForceUserFunction")
    cr = mbs.AddObject(ei.CoordinateSpringDamper(markerNumbers=[mg, my], stiffness=k2))
    install_symbolic(mbs, cr, rubber, "springForceUserFunction")

    fric = mbs.AddObject(ei.ObjectGenericODE2(nodeNumbers=[node], massMatrix=np.zeros((2, 2)),
                                              stiffnessMatrix=np.zeros((2, 2)),
                                              dampingMatrix=np.zeros((2, 2))))
    install_symbolic_generic_ode2_force(mbs, fric, switch_friction(k11, kc, c1, k2, k_nl, mu, v_b, m, eta, tau), 2)

    s_pos = mbs.AddSensor(ei.SensorNode(nodeNumber=node, storeInternal=True,
                                        outputVariableType=exu.OutputVariableType.Coordinates))
    s_vel = mbs.AddSensor(ei.SensorNode(nodeNumber=node, storeInternal=True,
                                        outputVariableType=exu.OutputVariableType.Coordinates_t))
    s_n = mbs.AddSensor(ei.SensorObject(objectNumber=cr, storeInternal=True,
                                        outputVariableType=exu.OutputVariableType.Force))
    mbs.Assemble()
    settings = {"h_s": h, "output_step_s": output_step, "stick_band_m_s": eta, "relax_time_s": tau,
                "solver": "explicit RK44, fixed step"}
    return SC, mbs, {"pos": s_pos, "vel": s_vel, "normal": s_n}, settings


def switch_friction(k11, kc, c1, k2, k_nl, mu, v_b, m, eta, tau):
    """The switch-model friction force ``f(t, q, q_t) -> [F_x, 0]`` on q = (x, y), recorded
    symbolically by :func:`rig.engine.install_symbolic_generic_ode2_force`."""
    import exudyn as exu
    esym = exu.symbolic

    def force(t, q, q_t):
        x, y, vx = q[0], q[1], q_t[0]
        normal = esym.max(k2 * y + k_nl * y * y * y, 0.0)
        limit = mu * normal
        v_rel = v_b - vx
        # force that holds x' = v_b, plus the relaxation that pulls x' onto v_b; counting the
        # relaxation in the stick test keeps a slider that only grazes the band from sticking
        hold = c1 * vx + k11 * x + kc * y + m * v_rel / tau
        in_band = esym.abs(v_rel) < eta
        sticks = in_band * (esym.abs(hold) <= limit)  # both conditions (1.0 / 0.0)
        slide_sign = esym.IfThenElse(in_band, esym.sign(hold), esym.sign(v_rel))
        f = esym.IfThenElse(sticks, hold, limit * slide_sign)
        return [f, 0.0 * f]

    return force


def friction_state(p, x, y, vx, eta, tau):
    """Friction force (N) and stick flag of the switch model, evaluated on sampled states."""
    st = stiffness(p["k"], p["k1"], p["theta_deg"])
    n = contact_force(y, p["k2"], p["k_nl"])
    limit = p["mu"] * n
    v_rel = p["v_b"] - vx
    hold = p["c1"] * vx + st.k11 * x + st.kc * y + p["m"] * v_rel / tau
    in_band = np.abs(v_rel) < eta
    stick = in_band & (np.abs(hold) <= limit)
    slide = limit * np.where(in_band, np.sign(hold), np.sign(v_rel))
    return np.where(stick, hold, slide), stick


def simulate(p, t_end, perturbation=(0.01, 0.0), start=None, h=STEP, output_step=5e-4,
             progress=None) -> SternBearingResult:
    """Run the rig from the equilibrium plus ``perturbation`` (dx, dy in m), or from ``start``.

    Parameters
    ----------
    p : ParameterSet or mapping
        m, k, k1, k2, theta_deg, c1, c2, v_b, F, k_nl, mu (SI units, theta in degrees).
    t_end : float
        Simulated time (s).
    perturbation : (float, float)
        Release from rest at (x_e + dx, y_e + dy).
    start : (x, y, vx, vy), optional
        Absolute initial state instead (m, m/s).
    h, output_step : float
        Integration step and sensor period (s); output_step should be a multiple of h.
    """
    import exudyn as exu

    from rig.engine import solve_explicit

    if not (np.isfinite(t_end) and t_end > 0):
        raise ParameterError(f"t_end = {t_end!r} s must be > 0")
    pd = _args(p)
    eq = equilibrium(pd["m"], pd["k"], pd["k1"], pd["k2"], pd["theta_deg"], pd["F"], pd["k_nl"], pd["mu"])
    xe, ye = float(eq.x), float(eq.y)
    z0 = start if start is not None else (xe + perturbation[0], ye + perturbation[1], 0.0, 0.0)
    SC, mbs, sensors, settings = build(pd, *z0, h=h, output_step=max(output_step, h))
    exu.config.printToConsole = False
    wall = solve_explicit(mbs, t_end, h, max(output_step, h)).wall_s
    pos = mbs.GetSensorStoredData(sensors["pos"])
    vel = mbs.GetSensorStoredData(sensors["vel"])
    nf = mbs.GetSensorStoredData(sensors["normal"])
    # the sensor store may repeat the last instant; keep one sample per output step
    keep = np.concatenate([[True], np.diff(pos[:, 0]) > 0.5 * max(output_step, h)])
    pos, vel, nf = pos[keep], vel[keep], nf[keep]
    t, x, y = pos[:, 0], pos[:, 1], pos[:, 2]
    vx, vy = vel[:, 1], vel[:, 2]
    fr, stick = friction_state(pd, x, y, vx, settings["stick_band_m_s"], settings["relax_time_s"])
    settings["wall_time_s"] = wall
    return SternBearingResult(t=t, x=x, y=y, vx=vx, vy=vy, normal_force=np.abs(nf[:, 1]),
                              friction_force=fr, stick=stick, equilibrium=(xe, ye),
                              parameters=pd, settings=settings)
