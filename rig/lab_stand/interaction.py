"""The lab stand's coupling forces: the contact of block and belt (the soft base's normal
force, the friction law, its reactions on the pulley and the frame, a state law's rate) and
the motors, as the force functions of ``ObjectGenericODE2`` items, written once on the ``xp``
namespace: compiled on Exudyn's symbolic engine, or (a law that does not record) a Python
callback on floats (:class:`rig.friction.Contact`).
"""
from __future__ import annotations

import numpy as np
from exudyn.itemInterface import NodeGenericODE2, ObjectGenericODE2

from models import lab_stand as ls
from models.friction_laws import Eq9
from models.options import Options
from rig.engine import ESYM, install_symbolic_generic_ode2_force


def add_bristles(mbs, z0: float) -> int:
    """The bristles' node: one ODE2 coordinate of unit mass whose velocity is z (m); the
    contact's force on it is dz/dt (rig.friction)."""
    node = mbs.AddNode(NodeGenericODE2(referenceCoordinates=[0.0], initialCoordinates=[0.0],
                                       initialCoordinates_t=[z0], numberOfODE2Coordinates=1))
    mbs.AddObject(ObjectGenericODE2(nodeNumbers=[node], massMatrix=np.eye(1)))
    return node


def _size(mbs, nodes, order) -> int:
    return sum(len(np.atleast_1d(mbs.GetNode(nodes[k])["referenceCoordinates"])) for k in order)


def install(mbs, p, programs, nodes, full, contact):
    """The forces that couple block, rotor, pulley (and frame, bristles), as ObjectGenericODE2s:
    one on the rigid frame; on the compliant frame two, the contact (block, pulley, frame,
    bristles) and the motors (block, rotor, pulley), since Exudyn's symbolic vectors hold at
    most 7 coordinates (8 abort: docs/engine_notes.md). The one with the contact is compiled
    or a callback (``contact``); the motors are always compiled. Returns the objects and their
    nodes."""
    law, state = contact.law, contact.has_state
    bristles = ["bristles"] if state else []
    if "frame" not in nodes:
        order = ["block", "rotor"] + (["pulley"] if full else []) + bristles
        objects = [(order, lambda xp: interaction_force(p, programs, full, xp, law), contact)]
    else:
        n_frame = _size(mbs, nodes, ["frame"])
        objects = [(["block"] + (["pulley"] if full else []) + ["frame"] + bristles,
                    lambda xp: framed_contact_force(p, programs, full, n_frame, xp, law), contact),
                   (["block", "rotor"] + (["pulley"] if full else []), lambda xp: motor_force(p, programs, full, xp),
                    None)]
    made = []
    for order, make, runs in objects:
        obj = mbs.AddObject(ObjectGenericODE2(nodeNumbers=[nodes[k] for k in order]))
        if runs is None:
            install_symbolic_generic_ode2_force(mbs, obj, make(ESYM), _size(mbs, nodes, order))
        else:
            runs.install(mbs, obj, make, _size(mbs, nodes, order))
        made.append((obj, order))
    return made


def contact_size(options: Options, state: bool, pendulum: bool = True) -> int:
    """The coordinates of the contact's ObjectGenericODE2 (a symbolic vector holds at most 7)."""
    full = options["model"] == "full"
    if options["frame"] == "compliant":
        return 3 + full + 2 + pendulum + state
    return 3 + 1 + full + state


def _contact_law(p, programs, full, xp, law=None):
    """``contact(t, y, y_t, v_x, w_p, z) -> (N, F, dz/dt)``: the soft base's normal force N and
    the friction force F of the law (default eq. (9) of ``p``) for the block at height ``y`` and
    vertical velocity ``y_t`` over the base, moving at ``v_x`` over the belt's frame, the belt
    at its program speed or (full model) at the pulley speed ``w_p``; with a state law at the
    bristle deflection ``z``, and its rate (None for a static law)."""
    base, r_bp, belt = ls.BaseContact.of(p), p["r_bp"], programs.belt
    law = Eq9.of(p) if law is None else law

    def contact(t, y, y_t, v_x, w_p, z=None):
        normal = base.normal_force(y, y_t, xp)
        v_b = r_bp * w_p if full else belt(t, xp)
        if z is None:
            return normal, law.force(v_x - v_b, normal, xp), None
        v = v_x - v_b
        return normal, law.force(z, v, normal, xp), law.rate(z, v, normal, xp)

    return contact


def interaction_force(p, programs, full: bool, xp=ESYM, law=None):
    """The coupling forces on the rigid frame, ``f(t, q, q_t) -> list`` on q = (block x, y,
    angle, rotor angle [, pulley angle] [, bristles]), evaluated with ``xp`` (symbolic by default):

    * the soft base's normal force N and the friction force of the law (default eq. (9),
      :func:`_contact_law`), with its reaction on the pulley (full model) and, for a law with
      a state, dz/dt on the bristles' coordinate (whose velocity is z);
    * the imbalance force on the block and the two motors' torques, eqs. (1), (3), (6)
      (``models.lab_stand.Motors``).
    """
    contact, motors, r_bp = _contact_law(p, programs, full, xp, law), ls.Motors.of(p), p["r_bp"]
    belt, rotor = programs.belt, programs.rotor
    state = law is not None and law.has_state

    def force(t, q, q_t):
        normal, friction, rate = contact(t, q[1], q_t[1], q_t[0], q_t[4] if full else None,
                                         q_t[-1] if state else None)
        f_x, f_y = motors.imbalance_force(q[3], q_t[3], xp)
        out = [f_x - friction, normal + f_y, 0.0 * t, motors.exciter_torque(rotor(t, xp), q_t[3])]
        if full:
            out.append(motors.drive_torque(belt(t, xp) / r_bp, q_t[4]) + r_bp * friction)
        return out + ([rate] if state else [])

    return force


def framed_contact_force(p, programs, full: bool, n_frame: int, xp=ESYM, law=None):
    """The contact on the compliant frame, ``f(t, q, q_t) -> list`` on q = (block x, y, angle
    [, pulley angle], frame x, frame y [, pendulum angle] [, bristles]) (``n_frame`` frame
    coordinates): the base and the belt sit on the frame, so N and V_rel are taken relative
    to it, and the frame takes the contact's reaction (the belt's drive is on it too)."""
    contact, r_bp = _contact_law(p, programs, full, xp, law), p["r_bp"]
    f = 4 if full else 3                                   # the frame's x among the coordinates
    state = law is not None and law.has_state

    def force(t, q, q_t):
        normal, friction, rate = contact(t, q[1] - q[f + 1], q_t[1] - q_t[f + 1], q_t[0] - q_t[f],
                                         q_t[3] if full else None, q_t[f + n_frame] if state else None)
        return ([-friction, normal, 0.0 * t] + ([r_bp * friction] if full else [])
                + [friction, -normal] + [0.0 * t] * (n_frame - 2) + ([rate] if state else []))

    return force


def motor_force(p, programs, full: bool, xp=ESYM):
    """The motors on the compliant frame, ``f(t, q, q_t) -> list`` on q = (block x, y, angle,
    rotor angle [, pulley angle]): the imbalance force on the block, the exciter's torque on
    the rotor, the drive's on the pulley (eqs. 1, 3, 6; ``models.lab_stand.Motors``)."""
    motors, r_bp, belt, rotor = ls.Motors.of(p), p["r_bp"], programs.belt, programs.rotor

    def force(t, q, q_t):
        f_x, f_y = motors.imbalance_force(q[3], q_t[3], xp)
        out = [f_x, f_y, 0.0 * t, motors.exciter_torque(rotor(t, xp), q_t[3])]
        if full:
            out.append(motors.drive_torque(belt(t, xp) / r_bp, q_t[4]))
        return out

    return force
