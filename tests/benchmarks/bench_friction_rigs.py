"""What a friction law costs on each rig: compiled on Exudyn's symbolic engine against the same law
as a Python callback (``friction_mode="callback"``), and the two ways to give a state law its z.

1. Per rig, the rig's own law and LuGre, compiled and as a callback (the same numbers: the
   largest difference of the body's coordinate is printed), round-robin, median of 3; the
   ratio callback / compiled, and what the run's note measured inside the callback.
2. A mass (1 kg) on a spring (2 N/m) dragged by LuGre friction on a belt at 0.1 m/s, 0.5 s at
   h = 1e-5 s: z as the velocity of an extra ODE2 coordinate (what the rigs do), compiled and
   as a Python callback, against z as a ``NodeGenericODE1`` whose right-hand side and the
   contact force are Python functions reading the other node with ``mbs.GetNodeOutput``.

Run: .venv/bin/python tests/benchmarks/bench_friction_rigs.py
"""
import statistics
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from models import friction_laws as fl  # noqa: E402
from models import lab_stand as ls  # noqa: E402
from models.numerics import SCALAR  # noqa: E402

REPEATS = 3


def _rig_runs():
    from rig.lab_stand import rig as stand
    from rig.lugre import rig as lugre
    from rig.stern_bearing import rig as bearing
    from rig.stern_bearing.study_sets import run_parameters

    case3 = ls.machine_driven_chain_table1()
    rigid = ls.lab_stand_options()
    sb = run_parameters()
    return {
        ("lab stand (rigid), 2 s", "eq9"): lambda mode: stand.simulate(case3, rigid, 2.0, friction_mode=mode),
        ("lab stand (rigid), 2 s", "lugre"): lambda mode: stand.simulate(case3, rigid.updated(friction="lugre"), 2.0,
                                                                         friction_mode=mode),
        ("stern bearing, 60 s", "switch"): lambda mode: bearing.simulate(sb, None, 60.0, friction_mode=mode),
        ("stern bearing, 60 s", "lugre"): lambda mode: bearing.simulate(
            sb, bearing.default_options().updated(friction="lugre"), 60.0, friction_mode=mode),
        ("LuGre rig pull test, 20 s", "lugre"): lambda mode: lugre.simulate(lugre.parameters(), None, 20.0,
                                                                          friction_mode=mode),
        ("LuGre rig pull test, 20 s", "stribeck"): lambda mode: lugre.simulate(
            lugre.parameters(), lugre.run_options(friction="stribeck"), 20.0, friction_mode=mode),
    }


def _coordinate(run):
    return run[next(k for k in ("block_x_m", "x_m") if k in run.signals)]


def rigs():
    runs = _rig_runs()
    walls = {(key, mode): [] for key in runs for mode in ("compiled", "callback")}
    last = {}
    for _ in range(REPEATS):           # round-robin: a drift of the shared machine hits every case alike
        for key, mode in walls:
            run = runs[key](mode)
            walls[key, mode].append(run.stats.wall_s)
            last[key, mode] = run
    print(f"{'rig':<28s} {'law':<9s} {'compiled':>9s} {'callback':>9s} {'ratio':>6s} {'max |dx|':>9s}  note")
    for key in runs:
        c, p = (statistics.median(walls[key, m]) for m in ("compiled", "callback"))
        dx = float(np.max(np.abs(_coordinate(last[key, "compiled"]) - _coordinate(last[key, "callback"]))))
        note = next((n for n in last[key, "callback"].notes if "ran as a Python callback" in n), "")
        share = note.split("): ", 1)[-1].split(" (measured")[0] if note else ""
        print(f"{key[0]:<28s} {key[1]:<9s} {c:8.2f}s {p:8.2f}s {p / c:6.2f} {dx:9.1e}  {share}")


def _mass_on_belt(way: str, h: float = 1e-5, t_end: float = 0.5) -> tuple[float, float]:
    """Wall time (s) and the final position (m) of the mass with LuGre friction, z given ``way``."""
    import exudyn as exu
    import exudyn.itemInterface as ei

    from rig.engine import ESYM, install_symbolic_generic_ode2_force, new_system, quiet_settings, solve

    law, m, k, v_b, N = fl.LuGre(), 1.0, 2.0, 0.1, 1.0
    out = exu.OutputVariableType
    sc, mbs = new_system()
    body = mbs.AddNode(ei.NodeGenericODE2(referenceCoordinates=[0.0], initialCoordinates=[0.0],
                                          initialCoordinates_t=[0.0], numberOfODE2Coordinates=1))
    mbs.AddObject(ei.ObjectGenericODE2(nodeNumbers=[body], massMatrix=np.eye(1) * m, stiffnessMatrix=np.eye(1) * k,
                                       dampingMatrix=np.zeros((1, 1))))
    if way.startswith("ode2"):
        bristles = mbs.AddNode(ei.NodeGenericODE2(referenceCoordinates=[0.0], initialCoordinates=[0.0],
                                                  initialCoordinates_t=[0.0], numberOfODE2Coordinates=1))
        mbs.AddObject(ei.ObjectGenericODE2(nodeNumbers=[bristles], massMatrix=np.eye(1)))
        contact = mbs.AddObject(ei.ObjectGenericODE2(nodeNumbers=[body, bristles]))

        def force(t, q, q_t, xp):
            v, z = q_t[0] - v_b, q_t[1]
            return [-law.force(z, v, N, xp), law.rate(z, v, N, xp)]
        if way == "ode2 compiled":
            install_symbolic_generic_ode2_force(mbs, contact, lambda t, q, q_t: force(t, q, q_t, ESYM), 2)
        else:
            mbs.SetObjectParameter(contact, "forceUserFunction", lambda mbs_, t, i, q, q_t: force(t, q, q_t, SCALAR))
    else:
        bristles = mbs.AddNode(ei.NodeGenericODE1(referenceCoordinates=[0.0], initialCoordinates=[0.0],
                                                  numberOfODE1Coordinates=1))
        z_item = mbs.AddObject(ei.ObjectGenericODE1(nodeNumbers=[bristles]))
        mbs.SetObjectParameter(z_item, "rhsUserFunction", lambda mbs_, t, i, q: [law.rate(
            q[0], mbs_.GetNodeOutput(body, out.Coordinates_t) - v_b, N, SCALAR)])
        contact = mbs.AddObject(ei.ObjectGenericODE2(nodeNumbers=[body]))
        mbs.SetObjectParameter(contact, "forceUserFunction", lambda mbs_, t, i, q, q_t: [-law.force(
            mbs_.GetNodeOutput(bristles, out.Coordinates), q_t[0] - v_b, N, SCALAR)])
    sensor = mbs.AddSensor(ei.SensorNode(nodeNumber=body, storeInternal=True, outputVariableType=out.Coordinates))
    mbs.Assemble()
    wall = solve(mbs, quiet_settings(t_end, int(round(t_end / h)), t_end / 10), "RK44").wall_s
    return wall, float(mbs.GetSensorStoredData(sensor)[-1, 1])


def state_ways():
    ways = ("ode2 compiled", "ode2 callback", "ode1 + GetNodeOutput")
    walls, x = {w: [] for w in ways}, {}
    for _ in range(REPEATS):
        for w in ways:
            wall, x[w] = _mass_on_belt(w)
            walls[w].append(wall)
    base = statistics.median(walls[ways[0]])
    print("\nLuGre's z on a mass on a belt, 50,000 RK44 steps, median of 3; ratio to z as an ODE2 velocity, compiled")
    for w in ways:
        med = statistics.median(walls[w])
        same = x[w] == x[ways[0]]
        print(f"  {w:<22s} {med:6.2f} s  {med / base:5.2f}  final x {x[w]!r} (equal to the first: {same})")


if __name__ == "__main__":
    rigs()
    state_ways()
