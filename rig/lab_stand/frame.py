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
from models.lab_stand_frame import HingedBody, rotation
from models.numerics import NUMPY
from rig.engine import ESYM, esym, install_symbolic_generic_ode2_force


@dataclass(frozen=True)
class Frame:
    """The compliant frame's handles.

    Attributes
    ----------
    node : int
        The ``NodeRigidBody2D`` of frame and pendulum: its coordinates are the displacement
        (m) of their common centre of mass and the pendulum's angle (rad).
    body : int
        Their ``RigidBody2D``; a point of the pendulum at ``s`` (m) from the pivot is its
        local position ``hinged.arm(s)``.
    pivot : int
        The marker at the pivot: it moves as the frame does (a force on the frame goes here).
    hinged : HingedBody
        The formulas of the body (``models.lab_stand_frame``).
    """

    node: int
    body: int
    pivot: int
    hinged: HingedBody


def hinged_body(p, geo) -> HingedBody:
    """The frame and its pendulum of the parameters ``p`` and the geometry ``geo`` (without a
    pendulum, ``m_a = 0``, the frame alone)."""
    if p["m_a"] <= 0.0:
        return HingedBody(p["m_f"], 0.0, (0.0, 0.0), 0.0)
    bar = angle_bar_inertia(p["a"], p["b"], p["m_a"])
    return HingedBody(p["m_f"], p["m_a"], geo.cg, bar.J - p["m_a"] * bar.l ** 2)   # J about the c.g.: J about O


def _on(mbs, body, local):
    return mbs.AddMarker(MarkerBodyPosition(bodyNumber=body, localPosition=list(local) + [0.0]))


def add_block(mbs, p, st, y_frame: float) -> tuple[int, int]:
    """The block, a mass point (its turn is locked by the beams), resting on the frame at
    ``y_frame``; returns its node and body."""
    M = p["m"] + p["m_s"]
    node = mbs.AddNode(NodePoint2D(referenceCoordinates=[0.0, 0.0], initialCoordinates=[st["x1"], st["y_b"] + y_frame],
                                   initialVelocities=[st["x1_t"], st["y_b_t"]]))
    block = mbs.AddObject(MassPoint2D(nodeNumber=node, mass=M))
    return node, block


def add_frame(mbs, p, geo, st, y_frame: float) -> Frame:
    """Frame and pendulum as one rigid body (module text), the frame resting on its mount at
    ``y_frame``, the pendulum at the stand's start ``st`` (without a pendulum, m_a = 0, the
    body's angle carries nothing: no torque acts on it and its inertia only keeps the mass
    matrix regular)."""
    h = hinged_body(p, geo)
    pendulum = p["m_a"] > 0.0
    psi, psi_t = (-st["y1"] / p["r"], -st["y1_t"] / p["r"]) if pendulum else (0.0, 0.0)
    w, w_t = h.coordinates((0.0, y_frame), (0.0, 0.0), psi, psi_t)
    centre = [geo.pivot[i] - h.arm((0.0, 0.0))[i] for i in range(2)]     # O + kappa c0
    node = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=centre + [0.0], initialCoordinates=list(w) + [psi],
                                       initialVelocities=list(w_t) + [psi_t]))
    body = mbs.AddObject(ObjectRigidBody2D(nodeNumber=node, mass=h.mass, inertia=h.inertia if pendulum else 1.0))
    pivot = _on(mbs, body, h.arm((0.0, 0.0)))
    return Frame(node, body, pivot, h)


def on_pendulum(mbs, frame: Frame):
    """``marker(s)``: a marker on the pendulum at ``s`` (m) from the pivot (reference position)."""
    return lambda s: _on(mbs, frame.body, frame.hinged.arm(s))


def install(mbs, p, programs, nodes: dict, full: bool, frame: Frame, contact) -> list:
    """The one symbolic generic object over block, frame, rotor (and pulley) (:func:`stand_force`);
    ``contact(xp)`` is the stand's contact law (``rig.lab_stand.rig._contact_law``). Returns
    ``[(object, node names)]``."""
    order = ["block", "frame", "rotor"] + (["pulley"] if full else [])
    n = sum(len(np.atleast_1d(mbs.GetNode(nodes[k])["referenceCoordinates"])) for k in order)
    obj = mbs.AddObject(ObjectGenericODE2(nodeNumbers=[nodes[k] for k in order]))
    install_symbolic_generic_ode2_force(mbs, obj, stand_force(p, programs, full, frame, contact), n)
    return [(obj, order)]


def stand_force(p, programs, full: bool, frame: Frame, contact, xp=ESYM):
    """The forces of the stand on its compliant frame but the springs k2, k3, ``f(t, q, q_t)`` on
    q = (block x, y, frame node x, y, angle, rotor angle [, pulley angle]), evaluated with ``xp``
    (symbolic by default):

    * between block and frame: k1 along the belt, the soft base's normal force N and the
      friction force F of eq. (9) of the block over the base and the belt that the frame carries
      (``contact(xp)``), each on the frame at the pivot (:meth:`HingedBody.on_body`);
    * on the frame its mount (k_fx/c_fx, k_fy/c_fy to the room), the weights of frame and
      pendulum, the torque Q on the pendulum; on the block its weight and the imbalance force;
    * the exciter's torque on the rotor; full model: the drive's and the friction's on the pulley
      (eqs. 1, 3, 6; ``models.lab_stand.Motors``).

    Written as a sum of scalars times vectors (``(F + k1) a + N b + ...``): Exudyn's symbolic
    engine evaluates a scalar that multiplies a vector once, where a scalar in each of the
    vector's entries would be evaluated for every entry (docs/lab_stand_frame.md, "Cost")."""
    law, motors, h = contact(xp), ls.Motors.of(p), frame.hinged
    belt, rotor, r_bp = programs.belt, programs.rotor, p["r_bp"]
    M, g = p["m"] + p["m_s"], p["g"]
    torque = p["Q"] if p["m_a"] > 0.0 else 0.0           # Q on the pendulum, CCW = -y1

    def force(t, q, q_t):
        cs = rotation(q[4], xp)
        u, u_t = h.body((q[2], q[3]), cs), h.body_velocity((q_t[2], q_t[3]), cs, q_t[4])
        normal, friction = law(t, q[1] - u[1], q_t[1] - u_t[1], q_t[0] - u_t[0], q_t[6] if full else None)
        k1 = p["k1"] * (q[0] - u[0])
        mount = (-p["k_fx"] * u[0] - p["c_fx"] * u_t[0], -p["k_fy"] * u[1] - p["c_fy"] * u_t[1])
        fx, fy = h.on_body((1.0, 0.0), cs), h.on_body((0.0, 1.0), cs)      # per N along x, y on the frame
        f_x, f_y = motors.imbalance_force(q[5], q_t[5], xp)
        tail = [0.0] if full else []
        rest = [f_x, f_y - M * g, 0.0, -h.mass * g, torque, motors.exciter_torque(rotor(t, xp), q_t[5])]
        if full:
            rest.append(motors.drive_torque(belt(t, xp) / r_bp, q_t[6]) + r_bp * friction)
        pair_x = [-1.0, 0.0] + list(fx) + [0.0] + tail              # +X on the frame, -X on the block
        pair_y = [0.0, 1.0] + [-c for c in fy] + [0.0] + tail       # +Y on the block, -Y on the frame
        return ((friction + k1) * _vector(pair_x, xp) + normal * _vector(pair_y, xp)
                + mount[0] * _vector([0.0, 0.0] + list(fx) + [0.0] + tail, xp)
                + mount[1] * _vector([0.0, 0.0] + list(fy) + [0.0] + tail, xp) + _vector(rest, xp))

    return force


def _vector(items, xp):
    """``items`` as a vector of ``xp``: Exudyn's symbolic ``Vector``, else a numpy array."""
    return esym.Vector(list(items)) if xp is ESYM else np.array(items, dtype=float)


def frame_signals(frame: Frame, data: dict, geo) -> dict:
    """The frame's motion (``frame_x_m``, ``frame_y_m``, ``frame_vx_m_s``, ``frame_vy_m_s``), the
    pendulum's angle and rate (``psi``, ``psi_t``, rad, rad/s) and the arm end T1's x in the
    room (``arm_x_m``), from the sampled frame node."""
    q, q_t, h = data["frame"], data["frame_t"], frame.hinged
    cs = rotation(q[:, 2], NUMPY)
    u, u_t = h.body((q[:, 0], q[:, 1]), cs), h.body_velocity((q_t[:, 0], q_t[:, 1]), cs, q_t[:, 2])
    return {"frame_x_m": u[0], "frame_y_m": u[1], "frame_vx_m_s": u_t[0], "frame_vy_m_s": u_t[1],
            "psi": q[:, 2], "psi_t": q_t[:, 2], "arm_x_m": h.point(geo.arm_T1, (q[:, 0], q[:, 1]), cs)[0]}


def frame_motion(frame: Frame, q) -> tuple:
    """The frame's displacement (m, x and y) at the frame node's coordinates ``q``."""
    return frame.hinged.body((q[0], q[1]), rotation(q[2], NUMPY))
