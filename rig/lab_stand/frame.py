"""The lab stand on its compliant frame (option ``frame = compliant``): frame and pendulum as one
rigid body.

The frame only translates (on its mount) and the pendulum turns on a frictionless hinge at the
pivot O, so the frame moves exactly like a point mass m_f fixed to the pendulum at O: frame and
pendulum are one ``RigidBody2D`` of mass m_f + m_a about their common centre of mass, whose
angle is the pendulum's (``models.lab_stand_frame``). Its mass matrix is constant and the hinge
needs no joint. The springs k2/c1, k3/c2 are Exudyn's ``SpringDamper`` between the block and
markers on the pendulum (as on the rigid frame); everything else is one symbolic
``ObjectGenericODE2`` over block, frame, rotor (and pulley) (:func:`stand_force`): the mount,
the weights, k1, the torque Q, the soft base's normal force and the friction of eq. (9) of the
block on the belt that the frame carries, with their reactions on the frame at the pivot (the
one point of the body that moves as the frame does), the imbalance and the motors. The physics
is that of the kinematic tree this replaces (docs/lab_stand_frame.md) at a fraction of its cost
(tests/benchmarks/bench_lab_stand.py).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from exudyn.itemInterface import (
    MarkerBodyPosition,
    MassPoint2D,
    NodePoint2D,
    NodeRigidBody2D,
    ObjectGenericODE2,
    ObjectRigidBody2D,
)

from models import lab_stand as ls
from models.angle_bar import angle_bar_inertia
from models.lab_stand_frame import HingedBody, rotation, spring_damper, stepper_jolt, turned
from rig.engine import ESYM, esym, install_symbolic_generic_ode2_force
from rig.lab_stand.interaction import contact_law


@dataclass(frozen=True)
class Frame:
    """The compliant frame's handles.

    Attributes
    ----------
    node : int
        The ``NodeRigidBody2D`` of the pendulum and its carrier (the post, or the frame when the
        pendulum hangs on the frame itself): its coordinates are the displacement (m) of their
        common centre of mass and the pendulum's angle (rad).
    body : int
        Their ``RigidBody2D``; a point of the pendulum at ``s`` (m) from the pivot is its local
        position ``hinged.arm(s)``.
    pivot : int
        The marker at the pivot: it moves as the carrier does (a force on the post, or on a
        frame without a post, goes here).
    hinged : HingedBody
        The formulas of the body (``models.lab_stand_frame``).
    bed, bed_body : int or None
        With a post (``m_post`` > 0): the bed's ``NodePoint2D`` and ``MassPoint2D`` (the belt
        base and the drive sit on it, the mount holds it, the post stands on it).
    """

    node: int
    body: int
    pivot: int
    hinged: HingedBody
    bed: int | None = None
    bed_body: int | None = None

    @property
    def post(self) -> bool:
        """The pendulum stands on a post on the bed (else it hangs on the frame itself)."""
        return self.bed is not None


def hinged_body(p, geo) -> HingedBody:
    """The pendulum and its carrier (the post of mass ``m_post``, or the frame ``m_f`` without
    one) of the parameters ``p`` and the geometry ``geo`` (without a pendulum, ``m_a = 0``, the
    carrier alone)."""
    carrier = p["m_post"] if p["m_post"] > 0.0 else p["m_f"]
    if p["m_a"] <= 0.0:
        return HingedBody(carrier, 0.0, (0.0, 0.0), 0.0)
    bar = angle_bar_inertia(p["a"], p["b"], p["m_a"])
    return HingedBody(carrier, p["m_a"], geo.cg, bar.J - p["m_a"] * bar.l ** 2)   # J about the c.g.: J about O


def _on(mbs, body, local):
    return mbs.AddMarker(MarkerBodyPosition(bodyNumber=body, localPosition=list(local) + [0.0]))


def rest_heights(p, geo, st) -> tuple[float, float]:
    """``(y_bed, y_carrier)`` (m): the frame (the bed) and the pendulum's carrier at rest on their
    unloaded mounts. The mount carries every weight (:func:`models.lab_stand.frame_rest_y`); a
    post carries its own and the pendulum's weight less what the pendulum's springs k2, k3 take
    up at the start ``st`` (a free start of the post would ring its mode)."""
    y_bed = ls.frame_rest_y(p)
    if p["m_post"] <= 0.0:
        return y_bed, y_bed
    load = (p["m_post"] + p["m_a"]) * p["g"]
    if p["m_a"] > 0.0:
        h, cs = hinged_body(p, geo), rotation(-st["y1"] / p["r"])
        block = (st["x1"], st["y_b"] + y_bed)
        for s, on_block, k, length in ((geo.arm_T1, geo.block_B, p["k2"], 0.03),
                                       (geo.arm_T2, geo.block_A, p["k3"], p["r"])):
            a = h.arm(s)
            ra = turned(a, cs)
            d = tuple(on_block[i] + block[i] - (geo.pivot[i] + s[i] - a[i] + ra[i] + (y_bed if i else 0.0))
                      for i in range(2))                     # from the pendulum's end to the block's
            load -= spring_damper(d, (0.0, 0.0), k, 0.0, length) * d[1]   # a stretched spring pulls it to the block
    return y_bed, y_bed - load / p["k_py"]


def add_block(mbs, p, st, y_bed: float) -> tuple[int, int]:
    """The block, a mass point (its turn is locked by the beams), resting on the belt base at
    ``y_bed``; returns its node and body."""
    M = p["m"] + p["m_s"]
    node = mbs.AddNode(NodePoint2D(referenceCoordinates=[0.0, 0.0], initialCoordinates=[st["x1"], st["y_b"] + y_bed],
                                   initialVelocities=[st["x1_t"], st["y_b_t"]]))
    block = mbs.AddObject(MassPoint2D(nodeNumber=node, mass=M))
    return node, block


def add_frame(mbs, p, geo, st) -> Frame:
    """The frame at rest (:func:`rest_heights`): the pendulum and its carrier as one rigid body
    (module text), the pendulum at the stand's start ``st``, and with a post the bed under it
    (without a pendulum, m_a = 0, the body's angle carries nothing: no torque acts on it and
    its inertia only keeps the mass matrix regular)."""
    h = hinged_body(p, geo)
    y_bed, y_carrier = rest_heights(p, geo, st)
    pendulum = p["m_a"] > 0.0
    psi, psi_t = (-st["y1"] / p["r"], -st["y1_t"] / p["r"]) if pendulum else (0.0, 0.0)
    w, w_t = h.coordinates((0.0, y_carrier), (0.0, 0.0), psi, psi_t)
    centre = [geo.pivot[i] - h.arm((0.0, 0.0))[i] for i in range(2)]     # O + kappa c0
    node = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=centre + [0.0], initialCoordinates=list(w) + [psi],
                                       initialVelocities=list(w_t) + [psi_t]))
    body = mbs.AddObject(ObjectRigidBody2D(nodeNumber=node, mass=h.mass, inertia=h.inertia if pendulum else 1.0))
    pivot = _on(mbs, body, h.arm((0.0, 0.0)))
    if p["m_post"] <= 0.0:
        return Frame(node, body, pivot, h)
    bed = mbs.AddNode(NodePoint2D(referenceCoordinates=[0.0, 0.0], initialCoordinates=[0.0, y_bed],
                                  initialVelocities=[0.0, 0.0]))
    return Frame(node, body, pivot, h, bed, mbs.AddObject(MassPoint2D(nodeNumber=bed, mass=p["m_f"])))


def on_pendulum(mbs, frame: Frame):
    """``marker(s)``: a marker on the pendulum at ``s`` (m) from the pivot (reference position)."""
    return lambda s: _on(mbs, frame.body, frame.hinged.arm(s))


def install(mbs, p, programs, nodes: dict, full: bool, frame: Frame, contact, drive: bool = False) -> list:
    """The generic objects of the compliant frame: over block, frame (the bed with a post),
    rotor (and pulley, bristles) :func:`stand_force`, compiled or a callback as ``contact``
    (:class:`rig.friction.Contact`: the law of ``rig.lab_stand.interaction.contact_law``) runs;
    with a post also over block, bed and the pendulum's body :func:`post_force`, compiled (one
    object would need 8 coordinates or more, and Exudyn's symbolic vectors hold 7); ``drive``:
    the stepper's jolt shakes the base (option ``drive = stepper``). Returns
    ``[(object, node names)]``."""
    base = "bed" if frame.post else "frame"
    stand = ["block", base, "rotor"] + (["pulley"] if full else []) + (["bristles"] if contact.has_state else [])
    made = []
    for order, make, runs in (
            (stand, lambda xp: stand_force(p, programs, full, frame, contact_law(p, programs, full, xp, contact.law),
                                           drive, xp, contact.has_state), contact),
            *([(["block", "bed", "frame"], lambda xp: post_force(p, frame, xp), None)] if frame.post else [])):
        n = sum(len(np.atleast_1d(mbs.GetNode(nodes[k])["referenceCoordinates"])) for k in order)
        obj = mbs.AddObject(ObjectGenericODE2(nodeNumbers=[nodes[k] for k in order]))
        if runs is None:
            install_symbolic_generic_ode2_force(mbs, obj, make(ESYM), n)
        else:
            runs.install(mbs, obj, make, n)
        made.append((obj, order))
    return made


def stand_force(p, programs, full: bool, frame: Frame, contact, drive: bool = False, xp=ESYM,
                bristles: bool = False):
    """The forces on the frame's base (the frame that carries the belt: the bed with a post, else
    the frame with the pendulum) and on block, rotor and pulley but the springs k2, k3,
    ``f(t, q, q_t)`` on q = (block x, y, base (bed x, y; or the frame node's x, y, angle),
    rotor angle [, pulley angle] [, bristles]), evaluated with ``xp`` (symbolic by default):

    * between block and base: the soft base's normal force N and the friction force F of the
      law of the block over the base and the belt it carries (``contact``, the callable of
      ``rig.lab_stand.interaction.contact_law``; a law with a state: dz/dt on the bristles'
      coordinate, whose velocity is z), and k1 along
      the belt when its anchor is on the base (no post), each on the frame at the pivot
      (:meth:`HingedBody.lever`) or on the bed;
    * on the base its mount (k_fx/c_fx, k_fy/c_fy to the room) and its weight (with the
      pendulum's and the torque Q on it when it carries the pendulum); on the block its weight
      and the imbalance force;
    * the exciter's torque on the rotor; full model: the drive's and the friction's on the pulley
      (eqs. 1, 3, 6; ``models.lab_stand.Motors``);
    * with ``bristles`` (a law with a state): dz/dt on the last coordinate;
    * with ``drive``: the stepper drive's jolt on the base (``models.lab_stand_frame.stepper_jolt``)
      at the belt's travel (the program's, or the pulley's turn in the full model).

    Written as a sum of scalars times vectors (``(F + k1) a + N b + ...``): Exudyn's symbolic
    engine evaluates a scalar that multiplies a vector once, where a scalar in each of the
    vector's entries would be evaluated for every entry (docs/lab_stand_frame.md, "Cost")."""
    motors, h = ls.Motors.of(p), frame.hinged
    belt, rotor, r_bp = programs.belt, programs.rotor, p["r_bp"]
    M, g, post = p["m"] + p["m_s"], p["g"], frame.post
    n_b = 2 if post else 3                                 # the base's coordinates
    i_rot, i_pul = 2 + n_b, 3 + n_b
    base_weight = p["m_f"] * g if post else h.mass * g
    torque = p["Q"] if p["m_a"] > 0.0 and not post else 0.0   # Q on the pendulum, CCW = -y1
    angle = math.radians(p["drive_jolt_deg"])
    state = 3 + n_b + full                                 # the bristles' coordinate (a law with a state)

    def force(t, q, q_t):
        if post:
            u, u_t, fx, fy = (q[2], q[3]), (q_t[2], q_t[3]), (1.0, 0.0), (0.0, 1.0)
        else:
            u, u_t, fx, fy = _pivot(h, q, q_t, 2, xp)
        normal, friction, rate = contact(t, q[1] - u[1], q_t[1] - u_t[1], q_t[0] - u_t[0], q_t[i_pul] if full else None,
                                         q_t[state] if bristles else None)
        along = friction if post else friction + p["k1"] * (q[0] - u[0])   # block -> base along the belt
        mount = (-p["k_fx"] * u[0] - p["c_fx"] * u_t[0], -p["k_fy"] * u[1] - p["c_fy"] * u_t[1])
        f_x, f_y = motors.imbalance_force(q[i_rot], q_t[i_rot], xp)
        tail = [0.0] * (full + bristles)                  # pulley, bristles
        rest = [f_x, f_y - M * g, 0.0, -base_weight] + ([torque] if not post else []) + [
            motors.exciter_torque(rotor(t, xp), q_t[i_rot])]
        if full:
            rest.append(motors.drive_torque(belt(t, xp) / r_bp, q_t[i_pul]) + r_bp * friction)
        if bristles:
            rest.append(rate)
        pair_x = [-1.0, 0.0] + list(fx) + [0.0] + tail              # +X on the base, -X on the block
        pair_y = [0.0, 1.0] + [-c for c in fy] + [0.0] + tail       # +Y on the block, -Y on the base
        out = (along * _vector(pair_x, xp) + normal * _vector(pair_y, xp)
               + mount[0] * _vector([0.0, 0.0] + list(fx) + [0.0] + tail, xp)
               + mount[1] * _vector([0.0, 0.0] + list(fy) + [0.0] + tail, xp) + _vector(rest, xp))
        if drive:
            travel, speed = ((r_bp * q[i_pul], r_bp * q_t[i_pul]) if full else (belt.distance(t, xp), belt(t, xp)))
            on = [math.cos(angle) * a + math.sin(angle) * b for a, b in zip(fx, fy)]
            out = out + stepper_jolt(travel, speed, p, xp) * _vector([0.0, 0.0] + on + [0.0] + tail, xp)
        return out

    return force


def post_force(p, frame: Frame, xp=ESYM):
    """The forces on the post and the pendulum but the springs k2, k3, ``f(t, q, q_t)`` on q =
    (block x, y, bed x, y, the pendulum body's x, y, angle): the post's link to the bed
    (``k_px``/``c_px``, ``k_py``/``c_py`` at the pivot), k1 between the block and its anchor on
    the post, the weight of post and pendulum and the torque Q on the pendulum."""
    h = frame.hinged
    weight = h.mass * p["g"]
    torque = p["Q"] if p["m_a"] > 0.0 else 0.0             # Q on the pendulum, CCW = -y1

    def force(t, q, q_t):
        u, u_t, fx, fy = _pivot(h, q, q_t, 4, xp)
        k1 = p["k1"] * (q[0] - u[0])
        link = (-p["k_px"] * (u[0] - q[2]) - p["c_px"] * (u_t[0] - q_t[2]),
                -p["k_py"] * (u[1] - q[3]) - p["c_py"] * (u_t[1] - q_t[3]))   # on the post, from the bed
        return (k1 * _vector([-1.0, 0.0, 0.0, 0.0] + list(fx), xp)
                + link[0] * _vector([0.0, 0.0, -1.0, 0.0] + list(fx), xp)
                + link[1] * _vector([0.0, 0.0, 0.0, -1.0] + list(fy), xp)
                + _vector([0.0, 0.0, 0.0, 0.0, 0.0, -weight, torque], xp))

    return force


def _pivot(h: HingedBody, q, q_t, i: int, xp) -> tuple:
    """``(u, u_t, fx, fy)`` of the hinged body whose coordinates are ``q[i:i + 3]`` (w_x, w_y,
    psi): the pivot's displacement (m) and velocity (m/s), and the generalized forces on those
    coordinates of a newton at the pivot along x and along y (:meth:`HingedBody.lever`)."""
    w, w_t, psi, psi_t = (q[i], q[i + 1]), (q_t[i], q_t[i + 1]), q[i + 2], q_t[i + 2]
    b = h.lever(psi, xp)
    return h.body(w, psi, xp), h.body_velocity(w_t, psi, psi_t, xp), (1.0, 0.0, b[0]), (0.0, 1.0, b[1])


def _vector(items, xp):
    """``items`` as a vector of ``xp``: Exudyn's symbolic ``Vector``, else a numpy array."""
    return esym.Vector(list(items)) if xp is ESYM else np.array(items, dtype=float)


def frame_signals(frame: Frame, data: dict, geo) -> dict:
    """The frame's motion (``frame_x_m``, ``frame_y_m``, ``frame_vx_m_s``, ``frame_vy_m_s``: the
    bed's with a post, else the frame's), with a post the pivot's (``post_x_m``, ``post_y_m``,
    ``post_vx_m_s``, ``post_vy_m_s``),
    the pendulum's angle and rate (``psi``, ``psi_t``, rad, rad/s) and the arm end T1's x in the
    room (``arm_x_m``), from the sampled nodes."""
    q, q_t, h = data["frame"], data["frame_t"], frame.hinged
    u, u_t = h.body((q[:, 0], q[:, 1]), q[:, 2]), h.body_velocity((q_t[:, 0], q_t[:, 1]), q[:, 2], q_t[:, 2])
    out = {"frame_x_m": u[0], "frame_y_m": u[1], "frame_vx_m_s": u_t[0], "frame_vy_m_s": u_t[1],
           "psi": q[:, 2], "psi_t": q_t[:, 2], "arm_x_m": h.point(geo.arm_T1, (q[:, 0], q[:, 1]), rotation(q[:, 2]))[0]}
    if frame.post:
        bed, bed_t = data["bed"], data["bed_t"]
        out.update(frame_x_m=bed[:, 0], frame_y_m=bed[:, 1], frame_vx_m_s=bed_t[:, 0], frame_vy_m_s=bed_t[:, 1],
                   post_x_m=u[0], post_y_m=u[1], post_vx_m_s=u_t[0], post_vy_m_s=u_t[1])
    return out


def frame_motion(frame: Frame, q) -> tuple:
    """The pivot's displacement (m, x and y) at the frame node's coordinates ``q``."""
    return frame.hinged.body((q[0], q[1]), q[2])
