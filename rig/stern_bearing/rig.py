"""The stern-bearing slider on the moving belt, built from Exudyn parts.

One point mass (the shaft journal, ``MassPoint2D``, coordinates x and y = rubber compression)
is held by

* ``CoordinateSpringDamper`` k1, c1 (horizontal spring and damper, native);
* ``CartesianSpringDamper`` k (the oblique spring; a symbolic force function projects it on
  its axis at theta, so it acts as ``k e e^T`` exactly as in the model);
* ``CoordinateSpringDamper`` for the rubber contact, symbolic
  :func:`models.stern_bearing.contact_force`: contact is lost where N would turn negative;
* ``CoordinateSpringDamper`` c2 (vertical damper) and ``LoadCoordinate`` F (preload);
* a friction-only ``ObjectGenericODE2`` (zero mass matrix) whose symbolic force function sees
  x, y, x' and returns :func:`models.stern_bearing.switch_friction` (a switch model inside a
  velocity band). All user functions are symbolic (evaluated in C++, docs/engine_notes.md):
  no Python runs in the time loop.

Explicit RK4 with the fixed step ``h``; sensors at ``sample_rate``. :func:`simulate`
returns a :class:`rig.run.Run`; :mod:`rig.stern_bearing.measures` measures it.
"""
from __future__ import annotations

import sys

import numpy as np

from models import stern_bearing as sb
from models.options import Options
from models.parameters import Parameter, ParameterError, ParameterSet, check_value
from rig import simulate as skeleton
from rig.engine import Model
from rig.run import Run
from rig.simulate import Bound

NAME = RIG = "stern-bearing"
DEFAULT_DURATION = 300.0
#: The switch model's band and relaxation time, in units of the step h (see :func:`stick_band`).
BAND_STEPS = 2.0      # eta = BAND_STEPS * (acceleration estimate) * h / 2
RELAX_STEPS = 5.0     # tau = RELAX_STEPS * h: stable for RK4 (h / tau = 0.2)
SOLVER = "explicit RK44, fixed step"


# --- parameters ---------------------------------------------------------------------------------

def controls(h: float = 1e-3, sample_rate: float = 200.0) -> list[Parameter]:
    """The rig's numerical controls: the RK4 step (s) and the sample rate (Hz)."""
    return [Parameter("h", h, "s", "chosen: RK4 step; error against the event-driven reference in "
                      "docs/findings_stern_bearing.md", low=1e-5, high=5e-3,
                      description="integration step of the rig"),
            Parameter("sample_rate", sample_rate, "Hz", f"chosen: {1.25 * sample_rate:.0f} samples "
                      "per period of the 0.8 Hz limit cycle", low=1.0, high=1e5,
                      description="sensor sample rate; 1/sample_rate a whole multiple of h (alias sample_period, s)")]


def parameters(physics: ParameterSet | None = None, *extra: Parameter, h: float = 1e-3,
               sample_rate: float = 200.0) -> ParameterSet:
    """A parameter set the rig runs on: ``physics`` (default: the amplitude-study set of
    :func:`models.stern_bearing.amplitude_parameters`), then ``extra`` parameters (a study's own),
    then the controls h (s) and sample_rate (Hz)."""
    ps = sb.amplitude_parameters() if physics is None else physics
    return ParameterSet(ps.name, [ps.parameter(k) for k in ps] + list(extra)
                        + controls(h, sample_rate), ps.note)


def default_options() -> Options:
    """The rig's categorical choices: none (one solver, one friction model)."""
    return Options(RIG)


options = default_options


def stick_band(params: ParameterSet) -> tuple[float, float]:
    """Half-width eta (m/s) of the stick band and relaxation time tau (s) of the switch model.

    Near a stick the velocity changes by at most about a h per step, with the acceleration
    a ~ (1 + mu) F / m (friction plus spring forces of the order of the preload); a band of
    half-width BAND_STEPS * a * h / 2 catches every crossing.
    """
    h = params["h"]
    accel = (1.0 + params["mu"]) * params["F"] / params["m"]
    return float(BAND_STEPS * accel * h / 2.0), RELAX_STEPS * h


def _pair(name: str, value) -> tuple[float, float]:
    v = check_value(name, value, unit="m")
    if len(v) != 2:
        raise ParameterError(f"{name} must be (dx, dy) in m, got {value!r}")
    return float(v[0]), float(v[1])


def _check(params) -> None:
    """Raise a :class:`ParameterError` unless ``params`` is a complete, physical set."""
    if not isinstance(params, ParameterSet):
        raise ParameterError(f"params must be a ParameterSet (rig.stern_bearing.parameters()), "
                             f"got {type(params).__name__}")
    sb.check_physical(**sb.params_args(params, sb.check_physical))


# --- building ------------------------------------------------------------------------------------

def start_state(params: ParameterSet, release=(0.01, 0.0), start=None) -> tuple:
    """``(x, y, x', y')`` (m, m/s) at t = 0: at rest at the equilibrium plus ``release`` (dx, dy
    in m), or the absolute state ``start``; and the equilibrium ``(x_e, y_e)`` (m)."""
    eq = sb.equilibrium(**sb.params_args(params, sb.equilibrium))
    xe, ye = float(eq.x), float(eq.y)
    if start is not None:
        z0 = tuple(float(v) for v in check_value("start", start, unit="m, m/s"))
        if len(z0) != 4:
            raise ParameterError(f"start must be (x, y, vx, vy), 4 numbers, got {start!r}")
        return z0, (xe, ye)
    dx, dy = _pair("release", release)
    return (xe + dx, ye + dy, 0.0, 0.0), (xe, ye)


def prepare(params: ParameterSet, options: Options, duration: float, release=(0.01, 0.0), start=None) -> tuple:
    """The rig's own checks: a complete, physical set and a start it can take."""
    _check(params)
    start_state(params, release, start)
    return params, []


def build(params: ParameterSet, options: Options | None = None, release=(0.01, 0.0), start=None) -> Model:
    """The Exudyn system for ``params`` (physics, h), started from the equilibrium plus
    ``release`` (dx, dy in m) or from ``start = (x, y, x', y')`` (m, m/s)."""
    import exudyn as exu
    import exudyn.itemInterface as ei

    from rig.engine import ESYM, install_symbolic, install_symbolic_generic_ode2_force, new_system

    _check(params)
    state0, (xe, ye) = start_state(params, release, start)
    p = sb.params_args(params, sb.check_physical)
    st = sb.stiffness(p["k"], p["k1"], p["theta_deg"])
    th = np.deg2rad(p["theta_deg"])
    e = (float(np.cos(th)), float(np.sin(th)))
    eta, tau = stick_band(params)
    k2, k_nl = p["k2"], p["k_nl"]
    law = dict(k11=float(st.k11), kc=float(st.kc), c1=p["c1"], k2=k2, k_nl=k_nl, mu=p["mu"],
               v_b=p["v_b"], m=p["m"], eta=eta, tau=tau)
    x0, y0, vx0, vy0 = (float(v) for v in state0)

    sc, mbs = new_system()
    ground = mbs.AddObject(ei.ObjectGround())
    g_node = mbs.AddNode(ei.NodePointGround())
    node = mbs.AddNode(ei.NodePoint2D(referenceCoordinates=[0.0, 0.0], initialCoordinates=[x0, y0],
                                      initialVelocities=[vx0, vy0]))
    mbs.AddObject(ei.MassPoint2D(nodeNumber=node, mass=p["m"]))
    mg = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=g_node, coordinate=0))
    mx = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
    my = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=node, coordinate=1))
    mp_ground = mbs.AddMarker(ei.MarkerBodyPosition(bodyNumber=ground))
    mp_body = mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=node))

    mbs.AddObject(ei.CoordinateSpringDamper(markerNumbers=[mg, mx], stiffness=p["k1"], damping=p["c1"]))
    mbs.AddObject(ei.CoordinateSpringDamper(markerNumbers=[mg, my], stiffness=0.0, damping=p["c2"]))
    mbs.AddLoad(ei.LoadCoordinate(markerNumber=my, load=p["F"]))

    def oblique(mbs_, t, itemNumber, displacement, velocity, stiffness_, damping, offset):
        # force along the spring axis e, from the displacement projected on it
        s = p["k"] * (displacement[0] * e[0] + displacement[1] * e[1])
        return [s * e[0], s * e[1], 0.0]

    def rubber(mbs_, t, itemNumber, deltaL, deltaL_t, stiffness_, damping, offset):
        return sb.contact_force(deltaL, k2, k_nl, ESYM)

    def friction(t, q, q_t):
        f, _ = sb.switch_friction(q[0], q[1], q_t[0], **law, xp=ESYM)
        return [f, 0.0 * f]

    co = mbs.AddObject(ei.CartesianSpringDamper(markerNumbers=[mp_ground, mp_body],
                                                stiffness=[0, 0, 0], damping=[0, 0, 0]))
    install_symbolic(mbs, co, oblique, "springForceUserFunction")
    cr = mbs.AddObject(ei.CoordinateSpringDamper(markerNumbers=[mg, my], stiffness=k2))
    install_symbolic(mbs, cr, rubber, "springForceUserFunction")
    fric = mbs.AddObject(ei.ObjectGenericODE2(nodeNumbers=[node], massMatrix=np.zeros((2, 2)),
                                              stiffnessMatrix=np.zeros((2, 2)),
                                              dampingMatrix=np.zeros((2, 2))))
    install_symbolic_generic_ode2_force(mbs, fric, friction, 2)

    out = exu.OutputVariableType
    sensors = {"pos": mbs.AddSensor(ei.SensorNode(nodeNumber=node, storeInternal=True,
                                                  outputVariableType=out.Coordinates)),
               "vel": mbs.AddSensor(ei.SensorNode(nodeNumber=node, storeInternal=True,
                                                  outputVariableType=out.Coordinates_t)),
               "normal": mbs.AddSensor(ei.SensorObject(objectNumber=cr, storeInternal=True,
                                                       outputVariableType=out.Force))}
    mbs.Assemble()
    context = {"equilibrium_m": [xe, ye], "start": list(state0), "stick_band_m_s": eta, "relax_time_s": tau,
               "solver": SOLVER}
    return Model(sc, mbs, params, options or default_options(), sensors, {"slider": node},
                 dict(stick_band_m_s=eta, relax_time_s=tau, stiffness=st), context)


# --- the rig contract (rig.simulate) ---------------------------------------------------------------

def simulate(params: ParameterSet, options: Options | None = None, duration: float = DEFAULT_DURATION, *,
             release=(0.01, 0.0), start=None, stream=None, progress=None) -> Run:
    """Run the rig from the equilibrium plus ``release`` (dx, dy in m), or from ``start``
    (:func:`rig.simulate.simulate`).

    Parameters
    ----------
    params : ParameterSet
        m, k, k1, k2, theta_deg, c1, c2, v_b, F, k_nl, mu (SI units, theta in degrees) and the
        controls h (s), sample_rate (Hz): see :func:`parameters`.
    options : Options, optional
        The rig's options (:func:`default_options`; it has none).
    duration : float
        Simulated time (s).
    release : (float, float)
        Release from rest at (x_e + dx, y_e + dy) (m).
    start : (x, y, vx, vy), optional
        Absolute initial state instead (m, m/s).
    stream : callable, optional
        A viewer's live hook (:class:`rig.viewer.LiveStream`): the sensors as they are written.
    progress : callable(fraction), optional
        Called as the solve advances.

    Returns
    -------
    Run
        Signals x_m, y_m, vx_m_s, vy_m_s, normal_force_N, friction_force_N, stick; the context
        holds the equilibrium (m) and the switch model's band and relaxation time.

    Raises
    ------
    ParameterError
        Bad parameters or duration, or a step h too coarse for the springs
        (:func:`rig.engine.choose_step`).
    rig.engine.RunDiverged
        If the state turns non-finite or leaves its range (:func:`bounds`; says when).
    """
    if options is not None and not isinstance(options, Options):
        raise ParameterError(f"options must be an Options (or None), got {options!r}; "
                             "give the duration as duration=")
    _check(params)
    return skeleton.simulate(sys.modules[__name__], params, options, duration, progress=progress, stream=stream,
                             release=release, start=start)


#: What each rate of :func:`stiff_rates` belongs to, for the step check's message.
PARTS = {"k": "springs and rubber contact (the oblique spring k dominates)",
         "k1": "springs and rubber contact (the horizontal spring k1 dominates)",
         "k2": "springs and rubber contact (the rubber k2, k_nl dominates)",
         "c1": "dampers (c1 + c2 on m)"}


def stiff_rates(params: ParameterSet, options: Options, **_) -> dict[str, float]:
    """The springs' and the rubber's natural frequency (rad/s), named by the one that dominates,
    and the dampers' rate (c1 + c2) / m (1/s)."""
    eq = sb.equilibrium(**sb.params_args(params, sb.equilibrium))
    st = sb.stiffness(params["k"], params["k1"], params["theta_deg"])
    springs = {"k": float(st.k11 - params["k1"] + st.ks), "k1": params["k1"], "k2": float(eq.k_n)}
    stiffest = max(springs, key=springs.get)
    return {stiffest: float(np.sqrt(sum(springs.values()) / params["m"])),
            "c1": (params["c1"] + params["c2"]) / params["m"]}


def bounds(model: Model, duration: float) -> list[Bound]:
    """The slider within 100 times its largest static excursion, (1 + mu) F over the softer of
    k1 and k2 (the friction and the preload on the springs that hold it), plus twice the
    belt's travel over the run (a slider stuck to the belt moves with it)."""
    import exudyn as exu

    p, mbs, node = model.params, model.mbs, model.nodes["slider"]
    scale = (1.0 + p["mu"]) * p["F"] / min(p["k1"], p["k2"])
    limit = 100.0 * scale + 2.0 * p["v_b"] * duration

    def coordinate(i):
        return lambda: mbs.GetNodeOutput(node, exu.OutputVariableType.Coordinates)[i]

    depends = ("m", "k", "k1", "k2", "k_nl", "theta_deg", "c1", "c2", "mu", "F", "v_b")
    why = "100 x (1 + mu) F / min(k1, k2) plus twice the belt's travel"
    return [Bound("slider x", "m", limit, coordinate(0), depends, why),
            Bound("slider y", "m", limit, coordinate(1), depends, why)]


def signals(model: Model, t, data: dict) -> dict:
    """x, y (m), their rates (m/s), the contact's normal force (N), the switch model's friction
    force (N) and its stick flag, from the sampled sensors."""
    params, st = model.params, model.handles["stiffness"]
    pos, vel, nf = data["pos"], data["vel"], data["normal"]
    x, y, vx, vy = pos[:, 0], pos[:, 1], vel[:, 0], vel[:, 1]
    p = sb.params_args(params, sb.switch_friction)
    fr, stick = sb.switch_friction(x, y, vx, k11=st.k11, kc=st.kc, **p, eta=model.handles["stick_band_m_s"],
                                   tau=model.handles["relax_time_s"])
    return {"x_m": x, "y_m": y, "vx_m_s": vx, "vy_m_s": vy, "normal_force_N": np.abs(nf[:, 0]),
            "friction_force_N": fr, "stick": stick}


def title(model: Model, duration: float) -> str:
    """One line: mu, F, k_nl, v_b."""
    p = model.params
    return f"stern bearing: mu = {p['mu']:g}, F = {p['F']:g} N, k_nl = {p['k_nl']:g} N/m^3, v_b = {p['v_b']:g} m/s"
