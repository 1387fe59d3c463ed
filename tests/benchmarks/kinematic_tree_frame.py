"""The lab stand's compliant frame as it was built before (main cb47346): frame and pendulum as one
``ObjectKinematicTree`` (two prismatic joints, then the revolute hinge), the springs k2/k3 on
markers of the tree's pendulum link, k1 and the mount as coordinate springs, the contact and the
motors as two symbolic objects. Kept as the baseline of ``bench_lab_stand.py`` (its cost per step
and its signals against the rigid-body formulation of ``rig.lab_stand.frame``); not part of the rig.
"""
from __future__ import annotations

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (
    CoordinateConstraint,
    CoordinateSpringDamper,
    LoadForceVector,
    MarkerBodyPosition,
    MarkerKinematicTreeRigid,
    NodeGenericODE2,
    NodePointGround,
    NodeRigidBody2D,
    ObjectGenericODE2,
    ObjectKinematicTree,
    ObjectRigidBody2D,
    SensorNode,
)

from models import lab_stand as ls
from models.angle_bar import angle_bar_inertia
from rig.engine import ESYM, Model, install_symbolic_generic_ode2_force, new_system
from rig.lab_stand import rig as rl
from rig.lab_stand.interaction import contact_law

OVT = exu.OutputVariableType


def build(p, options) -> Model:
    """The stand on the kinematic-tree frame (``options["frame"]`` is taken as compliant)."""
    programs = ls.default_programs(p, options)
    st = dict(zip(ls.STATE, ls.static_state(p, options, programs)))
    geo, full, M = rl.geometry(p), options["model"] == "full", p["m"] + p["m_s"]
    sc, mbs = new_system()
    ground = rl._marker_coordinate(mbs, mbs.AddNode(NodePointGround()))
    frame, tree = _tree(mbs, p, geo, st, ground)
    y_frame = ls.frame_rest_y(p)
    nb = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[0, 0, 0], initialCoordinates=[st["x1"], st["y_b"] + y_frame,
                                                                                          0.0],
                                     initialVelocities=[st["x1_t"], st["y_b_t"], 0.0]))
    block = mbs.AddObject(ObjectRigidBody2D(nodeNumber=nb, mass=M, inertia=M * (4 * rl.BLOCK_HALF[0] ** 2) / 12))
    mbs.AddObject(CoordinateConstraint(markerNumbers=[ground, rl._marker_coordinate(mbs, nb, 2)]))
    mbs.AddObject(CoordinateSpringDamper(markerNumbers=[rl._marker_coordinate(mbs, frame, 0),
                                                        rl._marker_coordinate(mbs, nb, 0)], stiffness=p["k1"]))
    mbs.AddLoad(LoadForceVector(markerNumber=mbs.AddMarker(MarkerBodyPosition(bodyNumber=block, localPosition=[0] * 3)),
                                loadVector=[0.0, -M * p["g"], 0.0]))

    def on_pendulum(local):
        return mbs.AddMarker(MarkerKinematicTreeRigid(objectNumber=tree, linkNumber=2, localPosition=list(local) + [0]))
    rl._pendulum_springs(mbs, p, geo, block, on_pendulum)
    nodes = {"block": nb, "rotor": rl._rotor(mbs, p["J_u"], geo.block_A, st["w_u"])}
    if full:
        nodes["pulley"] = rl._rotor(mbs, p["J_m"], (-0.3, -0.05), st["w_p"])
    nodes["frame"] = frame
    law, motors, r_bp = contact_law(p, programs, full, ESYM), ls.Motors.of(p), p["r_bp"]
    f = 4 if full else 3

    def contact(t, q, q_t):
        normal, friction, _ = law(t, q[1] - q[f + 1], q_t[1] - q_t[f + 1], q_t[0] - q_t[f], q_t[3] if full else None)
        return ([-friction, normal, 0.0 * t] + ([r_bp * friction] if full else []) + [friction, -normal, 0.0 * t])

    def motor(t, q, q_t):
        f_x, f_y = motors.imbalance_force(q[3], q_t[3], ESYM)
        out = [f_x, f_y, 0.0 * t, motors.exciter_torque(programs.rotor(t, ESYM), q_t[3])]
        return out + ([motors.drive_torque(programs.belt(t, ESYM) / r_bp, q_t[4])] if full else [])

    for order, force in ((["block"] + (["pulley"] if full else []) + ["frame"], contact),
                         (["block", "rotor"] + (["pulley"] if full else []), motor)):
        obj = mbs.AddObject(ObjectGenericODE2(nodeNumbers=[nodes[k] for k in order]))
        install_symbolic_generic_ode2_force(mbs, obj, force, sum(len(np.atleast_1d(
            mbs.GetNode(nodes[k])["referenceCoordinates"])) for k in order))
    sensors = {}
    for name, node in nodes.items():
        for suffix, kind in (("", OVT.Coordinates), ("_t", OVT.Coordinates_t)):
            sensors[name + suffix] = mbs.AddSensor(SensorNode(nodeNumber=node, storeInternal=True,
                                                              outputVariableType=kind))
    mbs.Assemble()
    return Model(sc, mbs, p, options, sensors, nodes, dict(programs=programs, geometry=geo))


def _tree(mbs, p, geo, st, ground) -> tuple[int, int]:
    """The frame on its mount with the pendulum hinged to it; returns the tree's node and object."""
    eye, zero = np.eye(3), np.zeros((3, 3))
    bar = angle_bar_inertia(p["a"], p["b"], p["m_a"])
    types = [exu.JointType.PrismaticX, exu.JointType.PrismaticY, exu.JointType.RevoluteZ]
    q0, v0 = [0.0, ls.frame_rest_y(p), -st["y1"] / p["r"]], [0.0, 0.0, -st["y1_t"] / p["r"]]
    node = mbs.AddNode(NodeGenericODE2(referenceCoordinates=[0.0] * 3, initialCoordinates=q0, initialCoordinates_t=v0,
                                       numberOfODE2Coordinates=3))
    tree = mbs.AddObject(ObjectKinematicTree(
        nodeNumber=node, jointTypes=types, linkParents=[-1, 0, 1], jointTransformations=exu.Matrix3DList([eye] * 3),
        jointOffsets=exu.Vector3DList([[0.0] * 3, [0.0] * 3, list(geo.pivot) + [0.0]]),
        linkInertiasCOM=exu.Matrix3DList([zero, zero, np.diag([0.0, 0.0, bar.J - p["m_a"] * bar.l ** 2])]),
        linkCOMs=exu.Vector3DList([[0.0] * 3, [0.0] * 3, list(geo.cg) + [0.0]]), linkMasses=[0.0, p["m_f"], p["m_a"]],
        gravity=[0.0, -p["g"], 0.0], jointForceVector=[0.0, 0.0, p["Q"]]))
    for i, (k, c) in enumerate(((p["k_fx"], p["c_fx"]), (p["k_fy"], p["c_fy"]))):
        mbs.AddObject(CoordinateSpringDamper(markerNumbers=[ground, rl._marker_coordinate(mbs, node, i)],
                                             stiffness=k, damping=c))
    return node, tree


def signals(model: Model, t, data: dict) -> dict:
    """The signals the benchmark compares: block, frame, pendulum (noise-free)."""
    p, geo = model.params, model.handles["geometry"]
    phi = data["frame"][:, 2]
    tx, ty = geo.arm_T1
    return {"block_x_m": data["block"][:, 0], "block_y_m": data["block"][:, 1],
            "frame_x_m": data["frame"][:, 0], "frame_y_m": data["frame"][:, 1], "pendulum_y1_m": -p["r"] * phi,
            "arm_x_m": data["frame"][:, 0] + np.cos(phi) * tx - np.sin(phi) * ty - tx}
