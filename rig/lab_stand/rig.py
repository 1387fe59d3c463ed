"""The lab stand of paper 001 as an Exudyn multibody model, and its runs.

Parts (global frame: x along the belt, y up; block node at the origin at rest):

* **block** C: ``RigidBody2D`` of mass M = m + m_s, rotation locked by a ground coordinate
  constraint, free in x and y (on the compliant frame a ``MassPoint2D``); its weight, the soft
  base and friction act on it;
* **frame** (option ``frame``): ``rigid`` -- the pendulum's pivot, the k1 anchor, the belt base
  and the drive are fixed to the room (eq. 7); ``compliant`` -- they sit on a frame body of
  mass m_f held by a mount (spring-dampers k_fx/c_fx, k_fy/c_fy to the room): a frame that only
  translates moves like a point mass at the pivot, so frame and pendulum are one
  ``RigidBody2D`` (``rig.lab_stand.frame``, :class:`rig.lab_stand.frame.Frame`);
* **pendulum** D: inertia J about the pivot O (sec. 2.2), arms to the left (k3 end T2) and
  downward (k2 end T1), weight m_a g at its centre of gravity on the diagonal, constant torque
  Q; on the rigid frame a ``RotationalMass1D`` about O, on the compliant one the rigid body of
  frame and pendulum;
* **springs**: k1 (block-frame, a coordinate spring along x, as the flat beam bends), k2/c1
  (horizontal, T1 to block point B), k3/c2 (vertical, T2 to block point A, length r) as
  ``SpringDamper`` connectors with exact geometry;
* **exciter** A: a ``RotationalMass1D`` rotor (J_u) driven by its DC motors toward the speed
  program; its imbalance m_u r_un acts on the block;
* **belt** B: speed program (simplified model) or a pulley ``RotationalMass1D`` driven by a
  DC motor and braked by the friction force (full model, eq. 1);
* **interaction**: an ``ObjectGenericODE2`` over the block, rotor, pulley (and frame) nodes
  whose symbolic force function gives the base's normal force (unilateral, k_by/c_by), the
  friction force of the law (option ``friction``: eq. (9) times that normal force by default,
  or another that fits, models/lab_stand_friction.py; rig/lab_stand/interaction.py), its
  reaction on the pulley, the imbalance force and the two motor torques (one symbolic function
  per step: a symbolic connector per motor cost 40% more time); a law with a state adds the
  node ``bristles``, whose velocity is z; on the compliant frame the same contact law with the
  mount, k1, the weights and the reactions on the frame (``rig.lab_stand.frame.stand_force``);
* **lasers** stand on the floor (sec. 4): the block laser reads the block's x, the arm laser
  the x of the arm end T1, both relative to the room.

Everything that depends on parameters is built from a ``ParameterSet``
(``models.lab_stand.machine_driven_chain_table1``) and the options
(``models.lab_stand.lab_stand_options``: model, noise, belt, frame, friction); the speed programs default to
``models.lab_stand.default_programs`` and may be any ``f(t, xp)``. :func:`simulate` returns a
:class:`rig.run.Run`; :func:`build` (``parts=``) lets a user add parts of their own.
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (
    CoordinateConstraint,
    CoordinateSpringDamper,
    LoadCoordinate,
    LoadForceVector,
    MarkerBodyPosition,
    MarkerNodeCoordinate,
    Node1D,
    NodePointGround,
    NodeRigidBody2D,
    ObjectRigidBody2D,
    ObjectRotationalMass1D,
    SensorMarker,
    SensorNode,
    SpringDamper,
)

from models import lab_stand as ls
from models.angle_bar import angle_bar_inertia
from models.friction import mu_eq9_peak
from models.friction_laws import Eq9
from models.friction_probe import steady_state
from models.friction_sets import USER, on_arrays
from models.numerics import NUMPY
from models.options import Options
from models.parameters import ParameterError, ParameterSet, check_value
from rig import friction as fr
from rig import simulate as skeleton
from rig.engine import Model, new_system
from rig.lab_stand import frame as lsf
from rig.lab_stand.interaction import add_bristles, contact_size, install
from rig.run import Run
from rig.simulate import Bound

OVT = exu.OutputVariableType
BLOCK_HALF = (0.06, 0.01)   # half length and half height of the drawn block, m
L2 = 0.03                   # rest length of the k2 spring, m (only its stiffness enters eq. 7)


@dataclass(frozen=True)
class Geometry:
    """Reference positions (m) of the points that connect the parts."""

    pivot: tuple            # O, global
    block_A: tuple          # k3 end on the block, block-local
    block_B: tuple          # k2 end on the block, block-local
    arm_T1: tuple           # k2 end on the pendulum, relative to O
    arm_T2: tuple           # k3 end on the pendulum, relative to O
    cg: tuple               # pendulum centre of gravity, relative to O


def geometry(p) -> Geometry:
    """Where the parts sit for the parameters ``p`` (arms of radius r, c.g. at distance l)."""
    r = p["r"]
    l = angle_bar_inertia(p["a"], p["b"], 1.0).l
    A = (-0.03, BLOCK_HALF[1])
    O = (A[0] + r, A[1] + r)
    B = (O[0] + L2, A[1])
    return Geometry(O, A, B, (0.0, -r), (-r, 0.0), (-l / math.sqrt(2), -l / math.sqrt(2)))


NAME = "lab-stand"
DEFAULT_DURATION = 10.0
parameters = ls.machine_driven_chain_table1
options = ls.lab_stand_options


def _marker_coordinate(mbs, node, coordinate=0):
    return mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=coordinate))


def _rotor(mbs, inertia, position, w0):
    """A rotor (exciter disk or belt pulley) on a Node1D; its motor torque is part of the
    interaction forces (:func:`interaction_force`), which already see its speed."""
    node = mbs.AddNode(Node1D(referenceCoordinates=[0.0], initialCoordinates=[0.0],
                              initialVelocities=[w0]))
    mbs.AddObject(ObjectRotationalMass1D(nodeNumber=node, inertia=inertia,
                                         referencePosition=list(position) + [0.0]))
    return node


def _block(mbs, p, st, ground_coord):
    """The block on the rigid frame: a planar rigid body, rotation locked (the beams keep it
    level), its weight, and k1 to the room; returns its node and body."""
    M = p["m"] + p["m_s"]
    nb = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[0, 0, 0], initialCoordinates=[st["x1"], st["y_b"], 0.0],
                                     initialVelocities=[st["x1_t"], st["y_b_t"], 0.0]))
    block = mbs.AddObject(ObjectRigidBody2D(nodeNumber=nb, mass=M, inertia=M * (4 * BLOCK_HALF[0] ** 2) / 12))
    mbs.AddObject(CoordinateConstraint(markerNumbers=[ground_coord, _marker_coordinate(mbs, nb, 2)]))
    mbs.AddObject(CoordinateSpringDamper(markerNumbers=[ground_coord, _marker_coordinate(mbs, nb, 0)],
                                         stiffness=p["k1"], damping=0.0))
    block_centre = mbs.AddMarker(MarkerBodyPosition(bodyNumber=block, localPosition=[0, 0, 0]))
    mbs.AddLoad(LoadForceVector(markerNumber=block_centre, loadVector=[0.0, -M * p["g"], 0.0]))
    return nb, block


def build(params: ParameterSet, options: Options | None = None, programs: ls.Programs | None = None,
          state0=None, parts=None, seed: int = 0, friction=None, friction_mode: str = "auto") -> Model:
    """Assemble the stand (not yet solved).

    Parameters
    ----------
    params : ParameterSet
        ``models.lab_stand.machine_driven_chain_table1()`` or a variant of it.
    options : Options, optional
        ``models.lab_stand.lab_stand_options()`` (the default) or a variant: model, belt, frame.
    programs : models.lab_stand.Programs, optional
        Belt speed (m/s) and rotor speed (rad/s) as functions ``f(t, xp)``; default
        ``models.lab_stand.default_programs(params, options)``.
    state0 : array, optional
        A reference-ODE state (``models.lab_stand.STATE``, SI units) to start from; default:
        the static equilibrium on the moving belt.
    parts : callable(Model), optional
        Adds the user's own parts (items on ``model.mbs``, attached to the block's body
        ``model.handles["block"]``, the room's coordinate marker
        ``model.handles["ground_coordinate"]`` and the compliant frame ``model.handles["frame"]``:
        a force on the frame on its marker ``.pivot``, on the pendulum on a marker of its
        ``.body``, :class:`rig.lab_stand.frame.Frame`) before the model is assembled.
    seed : int
        Draws the laser noise (option ``noise = laser``).
    friction, friction_mode : optional
        A law of one's own and how it runs (:func:`contact_of`); default the option ``friction``.

    Returns an :class:`rig.engine.Model` whose handles also hold the ``geometry``, the
    ``programs``, the ``interaction`` objects, ``full`` (the full model) and the ``contact``
    (:class:`rig.friction.Contact`: the friction law and how it runs). A law with a state adds
    the node ``bristles``: its one coordinate's velocity is the bristle deflection z (m).
    """
    p = params
    options = ls.lab_stand_options() if options is None else options
    programs = ls.default_programs(p, options) if programs is None else programs
    ls.check_pendulum(p)
    s0 = ls.static_state(p, options, programs) if state0 is None else check_value("state0", state0)
    if np.shape(s0) != (len(ls.STATE),):
        raise ParameterError(f"state0 must hold the {len(ls.STATE)} values {', '.join(ls.STATE)}, got {state0!r}")
    st = dict(zip(ls.STATE, s0))
    geo = geometry(p)
    full = options["model"] == "full"
    compliant = options["frame"] == "compliant"
    sc, mbs = new_system()
    ground_coord = _marker_coordinate(mbs, mbs.AddNode(NodePointGround()))
    nodes, sensors, frame = {}, {}, None
    if compliant:   # the pendulum and its carrier one rigid body (rig.lab_stand.frame)
        nodes["block"], block = lsf.add_block(mbs, p, st, ls.frame_rest_y(p))
        frame = lsf.add_frame(mbs, p, geo, st)
        if p["m_a"] > 0.0:
            _pendulum_springs(mbs, p, geo, block, lsf.on_pendulum(mbs, frame))
        nodes["frame"] = frame.node
        if frame.post:
            nodes["bed"] = frame.bed
    else:
        nodes["block"], block = _block(mbs, p, st, ground_coord)
        if p["m_a"] > 0.0:
            nodes["pendulum"] = _pendulum(mbs, p, geo, block, st, sensors)
    nodes["rotor"] = _rotor(mbs, p["J_u"], geo.block_A, st["w_u"])
    if full:
        nodes["pulley"] = _rotor(mbs, p["J_m"], (-0.3, -0.05), st["w_p"])
    contact = contact_of(p, options, friction, friction_mode, programs)
    if contact.has_state:   # z starts at its steady state of the start's slip and load
        v0, n0 = st["x1_t"] - programs.belt(0.0), ls.BaseContact.of(p).normal_force(st["y_b"], st["y_b_t"])
        nodes["bristles"] = add_bristles(mbs, steady_state(contact.law, float(v0), float(n0)))
    if compliant:
        interaction = lsf.install(mbs, p, programs, nodes, full, frame, contact, drive=options["drive"] == "stepper")
    else:
        interaction = install(mbs, p, programs, nodes, full, contact)

    for name, node in nodes.items():
        sensors[name] = mbs.AddSensor(SensorNode(nodeNumber=node, storeInternal=True,
                                                 outputVariableType=OVT.Coordinates))
        sensors[name + "_t"] = mbs.AddSensor(SensorNode(nodeNumber=node, storeInternal=True,
                                                        outputVariableType=OVT.Coordinates_t))
    ran = options if contact.source == "option" else options.updated(friction=USER)
    model = Model(sc, mbs, p, ran, sensors, nodes,
                  dict(geometry=geo, programs=programs, interaction=interaction, block=block,
                       ground_coordinate=ground_coord, frame=frame, full=full, seed=seed, contact=contact),
                  {"friction": contact.record()}, [lambda stats: contact.note(stats.wall_s)])
    if parts is not None:
        parts(model)
    mbs.Assemble()
    return model


def _at(mbs, body, local):
    return mbs.AddMarker(MarkerBodyPosition(bodyNumber=body, localPosition=list(local) + [0.0]))


def _pendulum_springs(mbs, p, geo, block, on_pendulum):
    """The springs k2/c1 (arm end T1 to block point B) and k3/c2 (block point A to arm end
    T2) of the pendulum; ``on_pendulum(local)`` makes a marker on the pendulum at ``local``
    (relative to its pivot). Returns the marker at T1 (the arm laser's point)."""
    t1, t2 = on_pendulum(geo.arm_T1), on_pendulum(geo.arm_T2)
    mbs.AddObject(SpringDamper(markerNumbers=[t1, _at(mbs, block, geo.block_B)], referenceLength=L2,
                               stiffness=p["k2"], damping=p["c1"]))
    mbs.AddObject(SpringDamper(markerNumbers=[_at(mbs, block, geo.block_A), t2], referenceLength=p["r"],
                               stiffness=p["k3"], damping=p["c2"]))
    return t1


def _pendulum(mbs, p, geo, block, st, sensors):
    """The angle-bar pendulum hinged to the room (rigid frame): a rotor about the pivot with
    its springs, weight and torque Q; returns its node."""
    r = p["r"]
    J = ls.pendulum_inertia(p)
    n = mbs.AddNode(Node1D(referenceCoordinates=[0.0], initialCoordinates=[-st["y1"] / r],
                           initialVelocities=[-st["y1_t"] / r]))
    pend = mbs.AddObject(ObjectRotationalMass1D(nodeNumber=n, inertia=J,
                                                referencePosition=list(geo.pivot) + [0.0]))
    t1 = _pendulum_springs(mbs, p, geo, block, lambda local: _at(mbs, pend, local))
    mbs.AddLoad(LoadForceVector(markerNumber=_at(mbs, pend, geo.cg), loadVector=[0.0, -p["m_a"] * p["g"], 0.0]))
    mbs.AddLoad(LoadCoordinate(markerNumber=_marker_coordinate(mbs, n), load=p["Q"]))  # CCW = -y1 direction
    sensors["arm"] = mbs.AddSensor(SensorMarker(markerNumber=t1, storeInternal=True, outputVariableType=OVT.Position))
    return n




# --- the rig contract (rig.simulate) ----------------------------------------------------------

def simulate(params: ParameterSet, options: Options | None = None, duration: float = DEFAULT_DURATION, *,
             programs: ls.Programs | None = None, state0=None, seed: int = 0, progress=None,
             parts=None, stream=None, friction=None, friction_mode: str = "auto") -> Run:
    """Build and run the stand for ``duration`` s (:func:`rig.simulate.simulate`); return the
    sensor signals as a :class:`Run`.

    Parameters, options, ``programs``, ``state0``, ``parts`` and ``seed`` as in :func:`build`.
    Sensors are sampled at ``params['sample_rate']`` (Hz) on the exact grid k / sample_rate.
    The signals (SI units, named with them) are the block's motion ``block_x_m``, ``block_y_m``,
    ``block_vx_m_s``, ``block_vy_m_s``; the belt speed ``belt_speed_m_s`` and ``v_rel_m_s``;
    the contact's ``normal_force_N`` and ``friction_force_N``; the rotor's ``rotor_angle_rad``
    and ``rotor_speed_rad_s``; with the pendulum ``pendulum_y1_m``, ``pendulum_y1_t_m_s`` and
    the arm end ``arm_x_m``; and the laser readings ``laser_block_m`` (``laser_arm_m``), exact
    with ``noise = off``, with the errors of sec. 4 with ``noise = laser`` (``seed`` draws the
    noise). With ``frame = compliant`` the frame's ``frame_x_m``, ``frame_y_m``,
    ``frame_vx_m_s``, ``frame_vy_m_s`` too; the block's motion and the lasers are then
    relative to the room, ``belt_speed_m_s`` and ``v_rel_m_s`` to the frame (the belt's
    drive sits on it). ``progress(fraction)`` is called as the solve advances; ``stream`` (a
    viewer's live hook, :class:`rig.viewer.LiveStream`) sends the sensors as they are written.

    The friction law is the option ``friction`` (default eq. (9)) with its parameters from
    ``params``, or ``friction``: a law of one's own (a function ``(v_rel, N, xp) -> F``, a
    state class, a law object, or ``"FILE.py:NAME"``, ``"FILE.csv"``, a ``rig fit`` result;
    :mod:`rig.friction`), probed before the run; ``friction_mode`` (``auto``, ``compiled``,
    ``callback``) says how it runs. A law with a state adds ``bristle_z_m``.

    The step h is checked against the stiff parts (:func:`stiff_rates`); a run that leaves
    its physical range (:func:`bounds`) stops with :class:`rig.run.RunDiverged`.

    >>> from models.lab_stand import machine_driven_chain_table1
    >>> run = simulate(machine_driven_chain_table1(), duration=0.5)
    >>> run.rig, len(run.time_s), run.duration_s
    ('lab-stand', 1001, 0.5)
    """
    return skeleton.simulate(sys.modules[__name__], params, options, duration, progress=progress, stream=stream,
                             programs=programs, state0=state0, seed=seed, parts=parts, friction=friction,
                             friction_mode=friction_mode)


def prepare(params: ParameterSet, options: Options, duration: float, programs=None, friction=None,
            friction_mode: str = "auto", **extra) -> tuple:
    """The stand's own input checks: the pendulum and its geometry (``models.lab_stand.check_pendulum``),
    the speed programs over the run (``models.lab_stand.check_programs``) and the friction law
    (:func:`contact_of`: fits, probed), resolved once for the run."""
    ls.check_pendulum(params)
    if programs is not None:
        ls.check_programs(programs, duration)
    if (options["drive"] == "stepper" and options["model"] == "simplified" and programs is not None
            and not hasattr(programs.belt, "distance")):
        raise ParameterError("option drive = stepper times the drive's jolts by the belt's travel: the belt program "
                             "needs a method distance(t, xp) (models.drive_programs.Constant, LinearSweep), or use "
                             "model = full (the pulley's turn)")
    contact = contact_of(params, options, friction, friction_mode, programs)
    notes = [] if _is_own_law(params, contact.law) else [f"friction law {contact.law.name!r} ({contact.law.kind}, "
                                                          f"{'compiled' if contact.compiled else 'python callback'})"]
    return params, notes, {**extra, "programs": programs, "friction": contact, "friction_mode": friction_mode}


#: The kinds of law the stand cannot run, and why (models.lab_stand_friction).
REFUSE = fr.kind_refusals(stick="it needs the holding force on the block (the springs' and the pendulum's forces), "
                                "which the stand's connectors do not hand to its contact; it runs on the stern bearing")


#: The slip speed (in belt speeds) a state law's step check resolves: case 3's slips reach 5.7.
SLIP_SCALE = 6.0


def _speed(p) -> float:
    """The belt's largest program speed (m/s)."""
    return ls.pulley_speed_deg_s(p) * math.pi / 180.0 * p["r_bp"]


def contact_of(params: ParameterSet, options: Options, friction=None, friction_mode: str = "auto",
               programs=None) -> fr.Contact:
    """The friction law of a run (:func:`rig.friction.resolve`), probed at the block's largest
    normal force (weight and imbalance, N) and the belt's speed; a resolved ``friction`` is
    returned as it is."""
    if isinstance(friction, fr.Contact):
        return friction
    law, source = fr.chosen_law(NAME, "eq9", params, options, friction)
    n_max = force_scale(params)[0]
    size = contact_size(params, options, law.has_state)
    return fr.resolve(NAME, law, source, n_max, max(_speed(params), 1e-3), mode=friction_mode, refuse=REFUSE,
                      coordinates=size)


def _is_own_law(p, law) -> bool:
    """The stand's own eq. (9) with the values of ``p``."""
    return isinstance(law, Eq9) and law == Eq9.of(p)


#: What each rate of :func:`stiff_rates` belongs to, for the step check's message.
PARTS = {"k_by": "soft base", "c_by": "soft base's damping", "alpha": "creep branch of eq. (9)",
         "v_eps": "friction law's regularized sign", "sigma0": "bristles (stiffness and relaxation)",
         "sigma1": "bristle damping", "table": "tabulated law's steepest slope",
         "k1": "block springs", "d_un": "exciter motor", "k2": "pendulum springs",
         "c1": "pendulum damping", "d_m": "drive motor", "J_m": "friction feedback on the drive",
         "k_fx": "frame's mount along the belt", "k_fy": "frame's mount normal to the belt (with the base)",
         "c_fx": "frame's mount damping along the belt", "c_fy": "frame's mount damping normal to the belt",
         "k_px": "post on the bed along the belt", "k_py": "post on the bed normal to the belt",
         "c_px": "post's damping along the belt", "c_py": "post's damping normal to the belt",
         "microstep_deg": "stepper drive's jolt (an eighth of a micro-step long)"}


def stiff_rates(params: ParameterSet, options: Options, friction=None, **_) -> dict[str, float]:
    """The fastest rate (1/s) of each stiff part (:func:`models.lab_stand.stiff_rates`); with a
    law other than eq. (9) its own rates (its ``stiff_rates`` at the largest normal force and
    six times the belt's speed: case 3's slips reach 5.7 times it, and RK4 stays stable to 2.8 times the
    rate a step resolves) on the block's inertia
    (with the frame's, compliant) and, full model, on the pulley's, in place of eq. (9)'s."""
    p = params
    rates = ls.stiff_rates(p, options)
    law = friction.law if isinstance(friction, fr.Contact) else fr.chosen_law(NAME, "eq9", p, options, friction)[0]
    if _is_own_law(p, law):
        return rates
    for key in ("alpha", "J_m"):
        rates.pop(key, None)
    M = p["m"] + p["m_s"]
    inertias = [1.0 / (1.0 / M + 1.0 / p["m_f"]) if options["frame"] == "compliant" else M]
    if options["model"] == "full":
        inertias.append(p["J_m"] / p["r_bp"] ** 2)
    n_max, v_scale = force_scale(p)[0], SLIP_SCALE * max(_speed(p), 1e-3)
    for inertia in inertias:
        for key, rate in law.stiff_rates(n_max, v_scale, inertia).items():
            rates[key] = max(rates.get(key, 0.0), rate)
    return rates


def title(model: Model, duration: float) -> str:
    """One line: model, belt program, frame, duration."""
    o = model.options
    frame = ", compliant frame" if o["frame"] == "compliant" else ""
    law = model.handles["contact"].law
    friction = "" if _is_own_law(model.params, law) else f", friction {law.name}"
    return f"lab stand, {o['model']} model, belt {o['belt']}{frame}{friction}, {duration:g} s"


def force_scale(p, mu: float | None = None) -> tuple[float, float]:
    """``(N_max, F)`` (N): the largest normal force on the block (its weight and the imbalance
    force) and the largest force on it along the belt (the friction law's peak coefficient
    ``mu``, default eq. (9)'s, on N_max, the imbalance, the pendulum's torque Q / r and
    weight m_a g through its springs)."""
    M = p["m"] + p["m_s"]
    f_imb = p["m_u"] * p["r_un"] * p["omega_un"] ** 2
    n_max = M * p["g"] + f_imb
    mu = mu_eq9_peak(p["mu0"], p["alpha"], p["beta"], p["gamma"])[1] if mu is None else mu
    return n_max, mu * n_max + f_imb + abs(p["Q"]) / p["r"] + p["m_a"] * p["g"]


def bounds(model: Model, duration: float) -> list[Bound]:
    """Where a run of the stand has left physics, from its set-up (not from Table 1), with
    N_max and F of :func:`force_scale`:

    * block x: 10 F over the springs that hold the block (k1 + k2; without springs, 10 times
      a free block's travel under F), plus twice the belt's travel over the run;
    * block y: 100 times the deepest press into the base, (N_max + F) / k_by, plus 10 times the
      forced motion of the free block under the imbalance, plus a lift of its own height;
    * pendulum angle: a quarter turn (its arms would turn past the springs' lines);
    * frame x, y (compliant frame): 100 times the weight on the mount and twice F, over the mount
      (without a mount, 10 times the frame's travel under that load).
    """
    p, mbs, nodes = model.params, model.mbs, model.nodes
    contact = model.handles["contact"]
    own = _is_own_law(p, contact.law)
    n_max, force = force_scale(p, None if own else contact.report.max_ratio)
    M, T = p["m"] + p["m_s"], duration
    v_belt = ls.pulley_speed_deg_s(p) * math.pi / 180.0 * p["r_bp"]
    hold = p["k1"] + p["k2"]
    x_lim = 10.0 * (force / hold if hold > 0 else force * T * T / (2.0 * M)) + 2.0 * v_belt * T
    w, f_imb = p["omega_un"], p["m_u"] * p["r_un"] * p["omega_un"] ** 2
    y_lim = 100.0 * (n_max + force) / p["k_by"] + (10.0 * f_imb / (M * w * w) if w > 0 else 0.0) + 2 * BLOCK_HALF[1]

    def block(i):
        return lambda: mbs.GetNodeOutput(nodes["block"], OVT.Coordinates)[i]

    body = ("m", "m_s", "k1", "k2", "mu0", "alpha", "beta", "gamma", "m_u", "r_un", "omega_un", "Q", "r", "m_a",
            "omega_p", "r_bp", "steps_per_s")
    out = [Bound("block x", "m", x_lim, block(0), body, "10 x the largest force along the belt over k1 + k2, "
                 "plus twice the belt's travel"),
           Bound("block y", "m", y_lim, block(1), ("m", "m_s", "k_by", "c_by", "k3", "m_u", "r_un", "omega_un"),
                 "100 x the deepest static press into the base, 10 x the imbalance motion, a lift of its height")]
    pendulum = ("r", "Q", "k2", "k3", "c1", "c2", "m_a", "a", "b")
    if "pendulum" in nodes:
        out.append(Bound("pendulum angle", "rad", math.pi / 2,
                         lambda: mbs.GetNodeOutput(nodes["pendulum"], OVT.Coordinates), pendulum, "a quarter turn"))
    if "frame" in nodes:
        def frame(i):
            return lambda: lsf.frame_motion(model.handles["frame"],
                                           mbs.GetNodeOutput(nodes["frame"], OVT.Coordinates))[i]
        load = (p["m_f"] + p["m_a"] + M) * p["g"] + 2.0 * force
        mount = ("m_f", "k_fx", "k_fy", "c_fx", "c_fy")
        why = ("100 x the weight on the mount and twice the largest force on the block, over the mount (a free "
               "frame: 10 x its travel under that load)")

        def reach(k):   # a mount that holds the frame, or none (a free frame)
            return 100.0 * load / k if k > 0 else 10.0 * load * T * T / (2.0 * (p["m_f"] + p["m_a"]))
        out += [Bound("frame x", "m", reach(p["k_fx"]), frame(0), mount + body, why),
                Bound("frame y", "m", reach(p["k_fy"]), frame(1), mount + ("m", "m_s", "m_a", "k_by"), why)]
        if p["m_a"] > 0.0:
            out.append(Bound("pendulum angle", "rad", math.pi / 2,
                             lambda: mbs.GetNodeOutput(nodes["frame"], OVT.Coordinates)[2], pendulum, "a quarter turn"))
    if "bristles" in nodes:
        out.append(Bound("bristle deflection z", "m", fr.bristle_limit(contact), lambda: mbs.GetNodeOutput(
            nodes["bristles"], OVT.Coordinates_t), ("sigma0", "Fc", "Fs", "Fn"), "10 x the bristles' bound"))
    return out


def signals(model: Model, t, data: dict) -> dict:
    """The run's signals (see :func:`simulate`) from the sampled sensors ``data``."""
    p = model.params
    (x, y), (xt, yt) = data["block"][:, :2].T, data["block_t"][:, :2].T
    th, wu = data["rotor"][:, 0], data["rotor_t"][:, 0]
    programs = model.handles["programs"]
    v_b = p["r_bp"] * data["pulley_t"][:, 0] if model.handles["full"] else programs.belt(t, NUMPY) + 0 * t
    base, law = ls.BaseContact.of(p), model.handles["contact"].law
    framed = "frame" in model.nodes
    if framed:   # the base and the belt sit on the frame
        moves = lsf.frame_signals(model.handles["frame"], data, model.handles["geometry"])
        xf, yf, xft, yft = (moves[k] for k in ("frame_x_m", "frame_y_m", "frame_vx_m_s", "frame_vy_m_s"))
        v_rel, normal = xt - xft - v_b, base.normal_force(y - yf, yt - yft)
    else:
        v_rel, normal = xt - v_b, base.normal_force(y, yt)
    if law.has_state:
        z = data["bristles_t"][:, 0]
        friction = on_arrays(law.force, z, v_rel, normal)
    else:
        friction = on_arrays(law.force, v_rel, normal)
    sig = {"block_x_m": x, "block_y_m": y, "block_vx_m_s": xt, "block_vy_m_s": yt,
           "belt_speed_m_s": v_b, "v_rel_m_s": v_rel, "normal_force_N": normal,
           "friction_force_N": friction, "rotor_angle_rad": th, "rotor_speed_rad_s": wu}
    if law.has_state:
        sig["bristle_z_m"] = z
    if framed:
        sig.update(frame_x_m=xf, frame_y_m=yf, frame_vx_m_s=xft, frame_vy_m_s=yft)
        sig.update({k: moves[k] for k in ("post_x_m", "post_y_m", "post_vx_m_s", "post_vy_m_s") if k in moves})
    if p["m_a"] > 0.0:
        r = p["r"]
        angle, rate = ((moves["psi"], moves["psi_t"]) if framed else (data["pendulum"][:, 0], data["pendulum_t"][:, 0]))
        sig["pendulum_y1_m"] = -r * angle
        sig["pendulum_y1_t_m_s"] = -r * rate
        geo = model.handles["geometry"]
        sig["arm_x_m"] = moves["arm_x_m"] if framed else data["arm"][:, 0] - (geo.pivot[0] + geo.arm_T1[0])
    noisy = model.options["noise"] == "laser"
    seed = model.handles["seed"]
    sig["laser_block_m"] = _laser(x, noisy, seed)
    if "arm_x_m" in sig:
        sig["laser_arm_m"] = _laser(sig["arm_x_m"], noisy, seed + 1)
    return sig


LASER_REPEATABILITY = 0.8e-6  # m, sec. 4
LASER_LINEARITY = 12e-6       # m, sec. 4
LASER_RANGE = 10e-3           # m, span over which the linearity error bows once (not given)


def _laser(x, noisy: bool, seed):
    """A laser reading of ``x``: exact, or (``noisy``) with repeatability noise and a linearity bow."""
    if not noisy:
        return x.copy()
    rng = np.random.default_rng(seed)
    bow = LASER_LINEARITY * np.sin(np.pi * (x - x.min()) / LASER_RANGE)
    return x + bow + rng.normal(0.0, LASER_REPEATABILITY, x.shape)
