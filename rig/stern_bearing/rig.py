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
  x, y, x' and returns the friction law of the option ``friction``: by default
  :func:`models.stern_bearing.switch_friction` (a switch model inside a velocity band), or any
  law that fits (models/bearing_friction.py; a law with a state adds a coordinate whose
  velocity is z, rig.friction). All user functions are symbolic (evaluated in C++,
  docs/engine_notes.md): no Python runs in the time loop, except for a law of one's own that
  does not record (a timed callback, the run says so).

Explicit RK4 with the fixed step ``h``; sensors at ``sample_rate``. :func:`simulate`
returns a :class:`rig.run.Run`; :mod:`rig.stern_bearing.measures` measures it.
"""
from __future__ import annotations

import sys

import numpy as np

from models import bearing_friction as bf
from models import stern_bearing as sb
from models.friction_laws import STICK, Switch
from models.friction_probe import steady_state
from models.friction_sets import USER, friction_option, on_arrays
from models.numerics import NUMPY
from models.options import Options
from models.parameters import Parameter, ParameterError, ParameterSet, check_value
from rig import friction as fr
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
    have = set(ps) | {e.name for e in extra}
    return ParameterSet(ps.name, [ps.parameter(k) for k in ps] + list(extra) + bf.entries(have)
                        + controls(h, sample_rate), ps.note)


def default_options() -> Options:
    """The rig's categorical choices: the friction law (``switch``, the paper's, or another
    that fits: models/bearing_friction.py; ``user``: a law of one's own)."""
    return Options(RIG, [friction_option(bf.LAWS, "switch", bf.UNFIT)])


def study_options() -> Options:
    """The options of the studies that run the paper's switch model only (eigenvalues, KBM,
    maps): none."""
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
    sb.check_physical(params)


# --- building ------------------------------------------------------------------------------------

def start_state(params: ParameterSet, release=(0.01, 0.0), start=None) -> tuple:
    """``(x, y, x', y')`` (m, m/s) at t = 0: at rest at the equilibrium plus ``release`` (dx, dy
    in m), or the absolute state ``start``; and the equilibrium ``(x_e, y_e)`` (m)."""
    eq = sb.equilibrium(params)
    xe, ye = float(eq.x), float(eq.y)
    if start is not None:
        z0 = tuple(float(v) for v in check_value("start", start, unit="m, m/s"))
        if len(z0) != 4:
            raise ParameterError(f"start must be (x, y, vx, vy), 4 numbers, got {start!r}")
        return z0, (xe, ye)
    dx, dy = _pair("release", release)
    return (xe + dx, ye + dy, 0.0, 0.0), (xe, ye)


def prepare(params: ParameterSet, options: Options, duration: float, release=(0.01, 0.0), start=None,
            friction=None, friction_mode: str = "auto") -> tuple:
    """The rig's own checks: a complete, physical set and a start it can take; the friction
    law (:func:`contact_of`: fits, probed), resolved once for the run."""
    _check(params)
    start_state(params, release, start)
    contact = contact_of(params, options, friction, friction_mode)
    how = "compiled" if contact.compiled else "python callback"
    own = contact.source == "option" and options["friction"] == "switch"
    notes = [] if own else [f"friction law {contact.law.name!r} ({contact.law.kind}, {how})"]
    return params, notes, {"release": release, "start": start, "friction": contact, "friction_mode": friction_mode}


#: The slip speed (in belt speeds) a state law's step check resolves: shaft-run's slips reach 2.5,
#: and RK4 stays stable to 2.8 times the rate a step resolves.
SLIP_SCALE = 2.0


def load_scale(params: ParameterSet) -> float:
    """The normal force (N) a law is probed and rated at: twice the equilibrium's (shaft-run
    reaches 1.2 times it)."""
    return 2.0 * float(sb.equilibrium(params).N)


def contact_of(params: ParameterSet, options: Options, friction=None, friction_mode: str = "auto") -> fr.Contact:
    """The friction law of a run (:func:`rig.friction.resolve`), probed at :func:`load_scale` and
    the belt's speed; a stick law takes the band and relaxation of the step (:func:`stick_band`).
    A resolved ``friction`` is returned as it is."""
    if isinstance(friction, fr.Contact):
        return friction
    eta, tau = stick_band(params)
    law, source = fr.chosen_law(RIG, "switch", params, options, friction, eta=eta, tau=tau)
    return fr.resolve(RIG, law, source, load_scale(params), params["v_b"], mode=friction_mode,
                      coordinates=2 + law.has_state)


def _friction_force(law, p, st, xp):
    """``f(x, y, vx, z) -> (force on the slider along x, dz/dt or None)``: the law at the slip
    x' - v_b under the rubber's normal force (the force on the slider is -F); a stick law with
    the holding force and the mass (the switch model: :func:`models.stern_bearing.switch_friction`)."""
    k11, kc, c1, k2, k_nl, v_b, m = float(st.k11), float(st.kc), p["c1"], p["k2"], p["k_nl"], p["v_b"], p["m"]

    def force(x, y, vx, z=None):
        normal = sb.contact_force(y, k2, k_nl, xp)
        if law.kind == STICK:
            return -law.force(vx - v_b, normal, xp, -sb.holding_force(x, y, vx, k11, kc, c1), m), None
        if z is None:
            return -law.force(vx - v_b, normal, xp), None
        return -law.force(z, vx - v_b, normal, xp), law.rate(z, vx - v_b, normal, xp)

    return force


def build(params: ParameterSet, options: Options | None = None, release=(0.01, 0.0), start=None, friction=None,
          friction_mode: str = "auto") -> Model:
    """The Exudyn system for ``params`` (physics, h), started from the equilibrium plus
    ``release`` (dx, dy in m) or from ``start = (x, y, x', y')`` (m, m/s); the friction law of
    the option ``friction`` or ``friction`` (:func:`contact_of`). A law with a state adds the
    node ``bristles``: its one coordinate's velocity is z (m), starting at its steady state."""
    import exudyn as exu
    import exudyn.itemInterface as ei

    from rig.engine import ESYM, install_symbolic, new_system

    _check(params)
    options = options or default_options()
    contact = contact_of(params, options, friction, friction_mode)
    state0, (xe, ye) = start_state(params, release, start)
    p = params
    st = sb.stiffness(p["k"], p["k1"], p["theta_deg"])
    th = np.deg2rad(p["theta_deg"])
    e = (float(np.cos(th)), float(np.sin(th)))
    eta, tau = stick_band(params)
    k2, k_nl = p["k2"], p["k_nl"]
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

    def friction(xp):
        force = _friction_force(contact.law, p, st, xp)
        if contact.has_state:
            def on_slider_and_bristles(t, q, q_t):
                f, rate = force(q[0], q[1], q_t[0], q_t[2])
                return [f, 0.0 * f, rate]
            return on_slider_and_bristles

        def on_slider(t, q, q_t):
            f, _ = force(q[0], q[1], q_t[0])
            return [f, 0.0 * f]
        return on_slider

    co = mbs.AddObject(ei.CartesianSpringDamper(markerNumbers=[mp_ground, mp_body],
                                                stiffness=[0, 0, 0], damping=[0, 0, 0]))
    install_symbolic(mbs, co, oblique, "springForceUserFunction")
    cr = mbs.AddObject(ei.CoordinateSpringDamper(markerNumbers=[mg, my], stiffness=k2))
    install_symbolic(mbs, cr, rubber, "springForceUserFunction")
    nodes = {"slider": node}
    if contact.has_state:   # z as the velocity of one ODE2 coordinate of unit mass (rig.friction)
        z0 = steady_state(contact.law, vx0 - p["v_b"], float(sb.contact_force(y0, k2, k_nl)))
        nodes["bristles"] = mbs.AddNode(ei.NodeGenericODE2(referenceCoordinates=[0.0], initialCoordinates=[0.0],
                                                           initialCoordinates_t=[z0], numberOfODE2Coordinates=1))
        mbs.AddObject(ei.ObjectGenericODE2(nodeNumbers=[nodes["bristles"]], massMatrix=np.eye(1)))
    n = 2 + contact.has_state
    fric = mbs.AddObject(ei.ObjectGenericODE2(nodeNumbers=list(nodes.values()), massMatrix=np.zeros((n, n)),
                                              stiffnessMatrix=np.zeros((n, n)), dampingMatrix=np.zeros((n, n))))
    contact.install(mbs, fric, friction, n)

    out = exu.OutputVariableType
    sensors = {"pos": mbs.AddSensor(ei.SensorNode(nodeNumber=node, storeInternal=True,
                                                  outputVariableType=out.Coordinates)),
               "vel": mbs.AddSensor(ei.SensorNode(nodeNumber=node, storeInternal=True,
                                                  outputVariableType=out.Coordinates_t)),
               "normal": mbs.AddSensor(ei.SensorObject(objectNumber=cr, storeInternal=True,
                                                       outputVariableType=out.Force))}
    if contact.has_state:
        sensors["bristles"] = mbs.AddSensor(ei.SensorNode(nodeNumber=nodes["bristles"], storeInternal=True,
                                                          outputVariableType=out.Coordinates_t))
    mbs.Assemble()
    context = {"equilibrium_m": [xe, ye], "start": list(state0), "stick_band_m_s": eta, "relax_time_s": tau,
               "solver": SOLVER, "friction": contact.record()}
    ran = options if contact.source == "option" else options.updated(friction=USER)
    return Model(sc, mbs, params, ran, sensors, nodes,
                 dict(stick_band_m_s=eta, relax_time_s=tau, stiffness=st, contact=contact), context,
                 [lambda stats: contact.note(stats.wall_s)])


# --- the rig contract (rig.simulate) ---------------------------------------------------------------

def simulate(params: ParameterSet, options: Options | None = None, duration: float = DEFAULT_DURATION, *,
             release=(0.01, 0.0), start=None, stream=None, progress=None, friction=None,
             friction_mode: str = "auto") -> Run:
    """Run the rig from the equilibrium plus ``release`` (dx, dy in m), or from ``start``
    (:func:`rig.simulate.simulate`).

    Parameters
    ----------
    params : ParameterSet
        m, k, k1, k2, theta_deg, c1, c2, v_b, F, k_nl, mu (SI units, theta in degrees) and the
        controls h (s), sample_rate (Hz): see :func:`parameters`.
    options : Options, optional
        The rig's options (:func:`default_options`: the friction law).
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
    friction, friction_mode : optional
        A law of one's own (a function ``(v_rel, N, xp) -> F``, a state class, a law object,
        ``"FILE.py:NAME"``, ``"FILE.csv"``, a ``rig fit`` result: :mod:`rig.friction`) in place
        of the option's, and how it runs (``auto``, ``compiled``, ``callback``).

    Returns
    -------
    Run
        Signals x_m, y_m, vx_m_s, vy_m_s, normal_force_N, friction_force_N, stick (a law
        without a stick state: the slip within the band, |x' - v_b| < eta), with a state law
        bristle_z_m; the context holds the equilibrium (m), the switch model's band and
        relaxation time and the friction law's record.

    Raises
    ------
    ParameterError
        Bad parameters or duration, or a step h too coarse for the springs
        (:func:`rig.engine.choose_step`).
    rig.run.RunDiverged
        If the state turns non-finite or leaves its range (:func:`bounds`; says when).
    """
    if options is not None and not isinstance(options, Options):
        raise ParameterError(f"options must be an Options (or None), got {options!r}; "
                             "give the duration as duration=")
    _check(params)
    return skeleton.simulate(sys.modules[__name__], params, options, duration, progress=progress, stream=stream,
                             release=release, start=start, friction=friction, friction_mode=friction_mode)


#: What each rate of :func:`stiff_rates` belongs to, for the step check's message.
PARTS = {"k": "springs and rubber contact (the oblique spring k dominates)",
         "k1": "springs and rubber contact (the horizontal spring k1 dominates)",
         "k2": "springs and rubber contact (the rubber k2, k_nl dominates)",
         "c1": "dampers (c1 + c2 on m)", "tau": "switch model's relaxation (tau = 5 h)",
         "v_eps": "friction law's regularized sign", "alpha": "creep branch of eq. (9)",
         "sigma0": "bristles (stiffness and relaxation)", "sigma1": "bristle damping",
         "table": "tabulated law's steepest slope"}


def stiff_rates(params: ParameterSet, options: Options, friction=None, **_) -> dict[str, float]:
    """The springs' and the rubber's natural frequency (rad/s), named by the one that dominates,
    the dampers' rate (c1 + c2) / m (1/s), and the friction law's own rates (its
    ``stiff_rates`` at :func:`load_scale` and twice the belt's speed on the mass m)."""
    eq = sb.equilibrium(params)
    st = sb.stiffness(params["k"], params["k1"], params["theta_deg"])
    springs = {"k": float(st.k11 - params["k1"] + st.ks), "k1": params["k1"], "k2": float(eq.k_n)}
    stiffest = max(springs, key=springs.get)
    rates = {stiffest: float(np.sqrt(sum(springs.values()) / params["m"])),
             "c1": (params["c1"] + params["c2"]) / params["m"]}
    if isinstance(friction, fr.Contact):
        law = friction.law
    else:
        eta, tau = stick_band(params)
        law = fr.chosen_law(RIG, "switch", params, options, friction, eta=eta, tau=tau)[0]
    for key, rate in law.stiff_rates(load_scale(params), SLIP_SCALE * params["v_b"], params["m"]).items():
        rates[key] = max(rates.get(key, 0.0), rate)
    return rates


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
    out = [Bound("slider x", "m", limit, coordinate(0), depends, why),
           Bound("slider y", "m", limit, coordinate(1), depends, why)]
    if "bristles" in model.nodes:
        out.append(Bound("bristle deflection z", "m", fr.bristle_limit(model.handles["contact"]),
                         lambda: mbs.GetNodeOutput(model.nodes["bristles"], exu.OutputVariableType.Coordinates_t),
                         ("sigma0", "Fc", "Fs", "Fn"), "10 x the bristles' bound"))
    return out


def signals(model: Model, t, data: dict) -> dict:
    """x, y (m), their rates (m/s), the contact's normal force (N), the friction force on the
    slider (N) and the stick flag (a stick law's own; otherwise the slip within the band
    |x' - v_b| < eta), a state law's z (m), from the sampled sensors."""
    params, st, law = model.params, model.handles["stiffness"], model.handles["contact"].law
    pos, vel, nf = data["pos"], data["vel"], data["normal"]
    x, y, vx, vy = pos[:, 0], pos[:, 1], vel[:, 0], vel[:, 1]
    out = {"x_m": x, "y_m": y, "vx_m_s": vx, "vy_m_s": vy, "normal_force_N": np.abs(nf[:, 0])}
    v_rel = vx - params["v_b"]
    normal = sb.contact_force(y, params["k2"], params["k_nl"])
    if law.kind == STICK:
        hold = -sb.holding_force(x, y, vx, st.k11, st.kc, params["c1"])
        friction, stick = law.force_and_stick(v_rel, normal, NUMPY, hold, params["m"])
        return {**out, "friction_force_N": -friction, "stick": stick}
    if law.has_state:
        z = data["bristles"][:, 0]
        out.update(friction_force_N=-on_arrays(law.force, z, v_rel, normal), bristle_z_m=z)
    else:
        out["friction_force_N"] = -on_arrays(law.force, v_rel, normal)
    return {**out, "stick": np.abs(v_rel) < model.handles["stick_band_m_s"]}


def title(model: Model, duration: float) -> str:
    """One line: mu, F, k_nl, v_b (and the friction law, where it is not the paper's)."""
    p, law = model.params, model.handles["contact"].law
    friction = "" if isinstance(law, Switch) else f", friction {law.name}"
    return (f"stern bearing: mu = {p['mu']:g}, F = {p['F']:g} N, k_nl = {p['k_nl']:g} N/m^3, "
            f"v_b = {p['v_b']:g} m/s{friction}")
