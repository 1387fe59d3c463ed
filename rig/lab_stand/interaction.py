"""The lab stand's coupling forces: the contact of block and belt (the soft base's normal
force, the friction law, its reactions on the pulley and the frame, a state law's rate) and
the motors, as the force functions of ``ObjectGenericODE2`` items (on the compliant frame
``rig.lab_stand.frame`` takes the contact from :func:`contact_law`), written once on the ``xp``
namespace: compiled on Exudyn's symbolic engine, or (a law that does not record) a Python
callback on floats (:class:`rig.friction.Contact`).
"""
from __future__ import annotations

import numpy as np
from exudyn.itemInterface import NodeGenericODE2, ObjectGenericODE2

from models import lab_stand as ls
from models.friction_laws import Eq9
from models.options import Options
from rig.engine import ESYM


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
    """The forces that couple block, rotor, pulley (and bristles) on the rigid frame, as one
    ObjectGenericODE2 (:func:`interaction_force`), compiled or a callback (``contact``); the
    compliant frame's are ``rig.lab_stand.frame.install``'s, with the same contact law
    (:func:`contact_law`). Returns ``[(object, node names)]``."""
    order = ["block", "rotor"] + (["pulley"] if full else []) + (["bristles"] if contact.has_state else [])
    obj = mbs.AddObject(ObjectGenericODE2(nodeNumbers=[nodes[k] for k in order]))
    contact.install(mbs, obj, lambda xp: interaction_force(p, programs, full, xp, contact.law),
                    _size(mbs, nodes, order))
    return [(obj, order)]


def contact_size(p, options: Options, state: bool) -> int:
    """The coordinates of the contact's ObjectGenericODE2 (a symbolic vector holds at most 7): on
    the rigid frame block (3), rotor [, pulley] [, bristles]; on the compliant one block (2),
    the base (the bed, 2, with a post; else the frame's body, 3), rotor [, pulley] [, bristles]
    (``rig.lab_stand.frame.stand_force``)."""
    full = options["model"] == "full"
    if options["frame"] == "compliant":
        return 2 + (2 if p["m_post"] > 0.0 else 3) + 1 + full + state
    return 3 + 1 + full + state


def contact_law(p, programs, full, xp, law=None):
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
      :func:`contact_law`), with its reaction on the pulley (full model) and, for a law with
      a state, dz/dt on the bristles' coordinate (whose velocity is z);
    * the imbalance force on the block and the two motors' torques, eqs. (1), (3), (6)
      (``models.lab_stand.Motors``).
    """
    contact, motors, r_bp = contact_law(p, programs, full, xp, law), ls.Motors.of(p), p["r_bp"]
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
