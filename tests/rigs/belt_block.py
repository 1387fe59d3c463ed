"""A fourth rig in one file: a block on a belt, held by a spring, with Coulomb friction (sgn as
tanh). The rig contract of rig.simulate and nothing else; named in FRICTION_RIG_PLUGINS, every
command knows it (rig.rigs)."""
import sys

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (
    CoordinateSpringDamper,
    MarkerNodeCoordinate,
    Node1D,
    NodePointGround,
    ObjectMass1D,
    SensorNode,
)

from models.options import Options
from models.parameters import Parameter, ParameterSet
from rig import simulate as skeleton
from rig.engine import ESYM, Model, install_symbolic, new_system
from rig.simulate import Bound
from rig.study import Experiment

NAME, DEFAULT_DURATION, OUT = "belt-block", 10.0, exu.OutputVariableType
PARTS = {"k": "spring", "v_eps": "friction's sgn"}
VALUES = {"m": (1.0, "kg"), "k": (100.0, "N/m"), "c": (0.1, "N s/m"), "mu": (0.3, "-"), "v_b": (0.1, "m/s"),
          "v_eps": (1e-3, "m/s"), "g": (9.81, "m/s^2"), "h": (1e-4, "s"), "sample_rate": (1000.0, "Hz")}


def parameters():
    return ParameterSet("BeltBlock", [Parameter(k, v, u, "chosen (test rig)", 0.0, low_open=True) for k, (v, u) in
                                      VALUES.items()])


def options():
    return Options(NAME)


def stiff_rates(p, options, **_):
    return {"k": np.sqrt(p["k"] / p["m"]), "v_eps": p["mu"] * p["g"] / p["v_eps"]}


def build(p, options):
    sc, mbs = new_system()
    node = mbs.AddNode(Node1D(referenceCoordinates=[0.0]))
    mbs.AddObject(ObjectMass1D(nodeNumber=node, mass=p["m"]))
    ground = mbs.AddNode(NodePointGround())
    ends = [mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=n, coordinate=0)) for n in (ground, node)]
    k, c, f, v_b, v_eps = p["k"], p["c"], p["mu"] * p["m"] * p["g"], p["v_b"], p["v_eps"]
    law = lambda mbs_, t, i, x, v, k_, c_, o_: k * x + c * v + f * ESYM.tanh((v - v_b) / v_eps)  # noqa: E731
    install_symbolic(mbs, mbs.AddObject(CoordinateSpringDamper(markerNumbers=ends)), law, "springForceUserFunction")
    sensors = {n: mbs.AddSensor(SensorNode(nodeNumber=node, storeInternal=True, outputVariableType=kind))
               for n, kind in (("x", OUT.Coordinates), ("v", OUT.Coordinates_t))}
    mbs.Assemble()
    return Model(sc, mbs, p, options, sensors, {"block": node})


def bounds(model, duration):
    p, read = model.params, lambda: model.mbs.GetNodeOutput(model.nodes["block"], OUT.Coordinates)
    limit = 10 * p["mu"] * p["m"] * p["g"] / p["k"] + 2 * abs(p["v_b"]) * duration
    return [Bound("block x", "m", limit, read, ("m", "k", "mu", "v_b"), "10 x friction over k, 2 x belt travel")]


def signals(model, t, data):
    p, x, v = model.params, data["x"][:, 0], data["v"][:, 0]
    return {"x_m": x, "v_m_s": v, "friction_force_N": -p["mu"] * p["m"] * p["g"] * np.tanh((v - p["v_b"]) / p["v_eps"])}


def title(model, duration):
    return f"block on a belt, Coulomb friction, {duration:g} s"


def measure(run):
    late = run.window(run.time_s[-1] / 2)
    stuck = abs(late["v_m_s"] - late.params["v_b"]) < 1e-2
    return {"x_ptp_m": float(np.ptp(late["x_m"])), "stick_fraction": float(np.mean(stuck))}


def _run(req):
    run = skeleton.simulate(sys.modules[__name__], req.params, req.options, req.duration_or(DEFAULT_DURATION, 2.0),
                            progress=lambda f: req.progress(f, NAME), stream=req.stream)
    run.measured = measure(run)
    return run


EXPERIMENTS = [Experiment("belt-block-run", "A block on a belt, Coulomb friction (a rig in one file)", NAME, _run,
                          parameters, options, DEFAULT_DURATION, single_run=True)]
