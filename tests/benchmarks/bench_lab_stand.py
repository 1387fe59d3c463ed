"""Speed of a 20 s lab-stand case with the exciter on (Table 2 case 4), and where the time goes.

Run: ``python tests/benchmarks/bench_lab_stand.py [--repeat 3] [--duration 20]``.
Prints medians of ``--repeat`` runs, measured side by side in this process:

* the Exudyn rig on the rigid frame (symbolic interaction function, RK4, h from the parameter
  set), and on the compliant frame (the case's default: a kinematic tree for the frame and the
  pendulum, two symbolic interaction functions);
* the same rig with the interaction function replaced by a constant force (the floor: native
  bodies, connectors, motors, sensors) and by the same formula as a Python function (the
  slow path that symbolic functions avoid);
* the paper's reduced equations in scipy ``solve_ivp`` (RK45, rtol 1e-8, atol 1e-10, output
  at 2000 Hz): the baseline most researchers would write;
* the model build and the outputs (analysis, parquet, figure, recording);
* the cost of one RK4 step (CPU microseconds, the variants interleaved in one run): the rigid
  stand, the compliant frame as it is (frame and pendulum one rigid body, ``rig.lab_stand.frame``)
  and as it was (a kinematic tree, ``kinematic_tree_frame.py``), and Exudyn's floor for the
  model's size (an empty system of as many coordinates, one generic object without forces, its
  coordinates sampled as the stand's are), each with its ratio to the rigid stand;
* ``--tree-signals T``: the largest differences of the signals of Table 2 cases 1-4 over T s
  between the two compliant formulations (noise off).
"""
from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np  # noqa: E402

from models.lab_stand import solve_reference  # noqa: E402
from models.numerics import SCALAR  # noqa: E402
from rig.engine import solve, solve_settings  # noqa: E402
from rig.lab_stand import rig as rl  # noqa: E402
from rig.lab_stand.cases import CASES  # noqa: E402
from rig.lab_stand.interaction import interaction_force  # noqa: E402
from rig.lab_stand.measures import measure  # noqa: E402
from rig.simulate import sample_period  # noqa: E402


def _median_time(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def _solve_with(p, options, duration, replace=None):
    """Build, optionally replace the contact's force function, solve; return solve time (s)."""
    model = rl.build(p, options)
    if replace is not None:
        replace(model)
    period = 1.0 / p["sample_rate"]
    return solve(model.mbs, solve_settings("RK44", duration, p["h"], period), "RK44", sample_period=period).wall_s


def _python_interaction(model):
    f = interaction_force(model.params, model.handles["programs"], model.handles["full"], xp=SCALAR)
    model.mbs.SetObjectParameter(model.handles["interaction"][0][0], "forceUserFunction",
                                 lambda mbs, t, itemNumber, q, q_t: f(t, q, q_t))


def _constant_interaction(model):
    """Only the weight balance: no friction, imbalance or motors (the cost of everything else)."""
    from rig.engine import install_symbolic_generic_ode2_force
    weight = (model.params["m"] + model.params["m_s"]) * model.params["g"]
    obj, order = model.handles["interaction"][0]
    n = len(order) + 2
    install_symbolic_generic_ode2_force(model.mbs, obj,
                                        lambda t, q, q_t: [0.0 * t, weight + 0.0 * t] + [0.0 * t] * (n - 2), n)


def _step_us(model, seconds) -> float:
    """CPU microseconds per RK4 step of ``model`` solved for ``seconds`` (sensors as built)."""
    p = model.params
    period = sample_period(p)
    t0 = time.process_time()
    solve(model.mbs, solve_settings("RK44", seconds, p["h"], period), "RK44", sample_period=period)
    return 1e6 * (time.process_time() - t0) / round(seconds / p["h"])


def _floor(n: int, p):
    """Exudyn's floor for n coordinates: one generic object with a constant mass matrix and no
    forces, its coordinates and velocities sampled at the stand's rate."""
    import exudyn as exu
    from exudyn.itemInterface import NodeGenericODE2, ObjectGenericODE2, SensorNode

    from rig.engine import Model, new_system
    sc, mbs = new_system()
    node = mbs.AddNode(NodeGenericODE2(referenceCoordinates=[0.0] * n, initialCoordinates=[1e-3] * n,
                                       initialCoordinates_t=[0.0] * n, numberOfODE2Coordinates=n))
    mbs.AddObject(ObjectGenericODE2(nodeNumbers=[node], massMatrix=np.eye(n)))
    for kind in (exu.OutputVariableType.Coordinates, exu.OutputVariableType.Coordinates_t):
        mbs.AddSensor(SensorNode(nodeNumber=node, storeInternal=True, outputVariableType=kind))
    mbs.Assemble()
    return Model(sc, mbs, p, None, {})


def _coordinates(model) -> int:
    """The model's ODE2 coordinates."""
    return len(model.mbs.systemData.GetODE2Coordinates())


def step_costs(p, rigid, compliant, seconds: float, repeat: int) -> dict:
    """Median CPU us per RK4 step of each variant (interleaved, ``repeat`` rounds)."""
    import kinematic_tree_frame as tree
    n_rigid, n_compliant = _coordinates(rl.build(p, rigid)), _coordinates(rl.build(p, compliant))
    makers = {"rigid frame": lambda: rl.build(p, rigid),
              "compliant frame, one rigid body (now)": lambda: rl.build(p, compliant),
              "compliant frame, kinematic tree (before)": lambda: tree.build(p, compliant),
              f"Exudyn floor, {n_rigid} coordinates (the rigid stand's)": lambda: _floor(n_rigid, p),
              FLOOR_COMPLIANT.format(n_compliant): lambda: _floor(n_compliant, p)}
    times: dict = {k: [] for k in makers}
    for _ in range(repeat):
        for name, make in makers.items():
            times[name].append(_step_us(make(), seconds))
    return {k: statistics.median(v) for k, v in times.items()}


FLOOR_COMPLIANT = "Exudyn floor, {} coordinates (the compliant stand's)"


def function_costs(p, compliant, seconds: float, repeat: int) -> dict:
    """Median CPU us per RK4 step of each symbolic force function of the compliant stand, each
    on a generic object of its own (a node of as many coordinates, held near rest by a large
    mass), beside the same object without a function and with a constant one: what a function
    costs to call, and what its expression costs to evaluate."""
    from exudyn.itemInterface import NodeGenericODE2, ObjectGenericODE2

    from rig.engine import ESYM, Model, esym, install_symbolic_generic_ode2_force, new_system
    from rig.lab_stand import frame as lsf
    from rig.lab_stand.interaction import contact_law

    model = rl.build(p, compliant)
    frame, programs, full, law = (model.handles[k] for k in ("frame", "programs", "full", "contact"))
    stand = lsf.stand_force(p, programs, full, frame, contact_law(p, programs, full, ESYM, law.law), False, ESYM,
                            law.has_state)
    functions = {"no function (5 coordinates)": (None, 5),
                 "a constant function (5 coordinates)": (lambda t, q, q_t: esym.Vector([0.0] * 5), 5),
                 "the contact's (stand_force, 5 coordinates)": (stand, 5),
                 "a constant function (7 coordinates)": (lambda t, q, q_t: esym.Vector([0.0] * 7), 7),
                 "the post's (post_force, 7 coordinates)": (lsf.post_force(p, frame, ESYM), 7)}

    def alone(function, n):
        sc, mbs = new_system()
        node = mbs.AddNode(NodeGenericODE2(referenceCoordinates=[0.0] * n, initialCoordinates=[0.0] * n,
                                           initialCoordinates_t=[0.0] * n, numberOfODE2Coordinates=n))
        obj = mbs.AddObject(ObjectGenericODE2(nodeNumbers=[node], massMatrix=1e9 * np.eye(n)))
        if function is not None:
            install_symbolic_generic_ode2_force(mbs, obj, function, n)
        mbs.Assemble()
        return Model(sc, mbs, p, None, {})

    times: dict = {k: [] for k in functions}
    for _ in range(repeat):
        for name, (function, n) in functions.items():
            times[name].append(_step_us(alone(function, n), seconds))
    return {k: statistics.median(v) for k, v in times.items()}


def tree_signal_differences(seconds: float) -> list[tuple]:
    """``(case, signal, largest difference, range)`` of the two compliant formulations over
    ``seconds`` s (noise off), and at the first quarter second."""
    import kinematic_tree_frame as tree

    from rig.engine import samples
    rows = []
    for n in (1, 2, 3, 4):
        case = CASES[n]
        p, options = case.parameters(), case.options().updated(noise="off")
        now = rl.simulate(p, options, seconds)
        old = tree.build(p, options)
        period = sample_period(p)
        solve(old.mbs, solve_settings("RK44", seconds, p["h"], period), "RK44", sample_period=period)
        data = {k: samples(old.mbs, s, period, seconds, p["h"])[1] for k, s in old.sensors.items()}
        before = tree.signals(old, now.time_s, data)
        quarter = now.time_s <= 0.25
        for name, y in before.items():
            d = np.abs(now[name] - y)
            rows.append((n, name, float(d[quarter].max()), float(d.max()), float(np.ptp(y))))
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--step-seconds", type=float, default=2.0, help="simulated s per step-cost measurement")
    ap.add_argument("--steps-only", action="store_true", help="only the cost of one RK4 step")
    ap.add_argument("--tree-signals", type=float, metavar="T", help="compare the two compliant frames over T s")
    a = ap.parse_args(argv)
    case = CASES[4]
    p, compliant = case.parameters(), case.options()
    options = compliant.updated(frame="rigid")
    T, R = a.duration, a.repeat
    steps_table(p, options, compliant, a.step_seconds, R)
    if a.tree_signals:
        print(f"\nsignals of the compliant frame, one rigid body (now) against the kinematic tree (before), "
              f"{a.tree_signals:g} s, noise off: largest difference (first 0.25 s | whole run), range")
        for n, name, first, whole, rng in tree_signal_differences(a.tree_signals):
            print(f"  case {n} {name:<16} {first:10.3e} | {whole:10.3e}   range {rng:10.3e}   "
                  f"relative {whole / rng if rng else 0.0:8.2e}")
    if a.steps_only:
        return 0

    rows = {}
    rows["build (assembly, symbolic recording)"] = _median_time(lambda: rl.build(p, options), R)
    rows["rig solve: symbolic interaction"] = statistics.median(_solve_with(p, options, T) for _ in range(R))
    rows["rig solve: compliant frame"] = statistics.median(_solve_with(p, compliant, T) for _ in range(R))
    rows["rig solve: no interaction forces (floor)"] = _solve_with(p, options, T, _constant_interaction)
    rows["rig solve: Python interaction"] = _solve_with(p, options, T, _python_interaction)
    run = rl.simulate(p, options, T)
    run.title, run.context = case.title, case.context()
    rows["measure (spectra, sticks, amplitudes)"] = _median_time(lambda: measure(run), R)
    with tempfile.TemporaryDirectory() as d:
        rows["run.rrd (recording)"] = _median_time(lambda: run.to_rerun(Path(d) / "run.rrd"), R)
        rows["outputs (parquet, figure, rrd, summary)"] = _median_time(lambda: run.save(Path(d)), 1)
    rows["scipy solve_ivp RK45 (reference ODE)"] = _median_time(lambda: solve_reference(p, options, T), 1)

    steps = int(round(T / p["h"]))
    sym = rows["rig solve: symbolic interaction"]
    print(f"lab stand, {case.title}, {T:g} s simulated, h = {p['h']:g} s ({steps} RK4 steps), "
          f"median of {R}")
    print(f"{'part':<42} {'wall s':>8} {'x real time':>12} {'vs rig':>8}")
    for name, w in rows.items():
        print(f"{name:<42} {w:8.3f} {T / w:12.1f} {w / sym:8.2f}")
    print(f"\nrig: {T / sym:.1f}x faster than real time (target >= 30x); "
          f"{rows['scipy solve_ivp RK45 (reference ODE)'] / sym:.1f}x faster than scipy RK45 (target >= 3x)")
    floor = rows["rig solve: no interaction forces (floor)"]
    print(f"per step: {1e6 * sym / steps:.2f} us, of which the interaction function "
          f"{1e6 * (sym - floor) / steps:.2f} us ({100 * (sym - floor) / sym:.0f}%), the rest "
          f"(native items, motors, sensors, integrator) {1e6 * floor / steps:.2f} us")
    return 0


def steps_table(p, rigid, compliant, seconds: float, repeat: int) -> None:
    """Print the cost of one RK4 step of each variant and its ratio to the rigid stand."""
    costs = step_costs(p, rigid, compliant, seconds, repeat)
    base = costs["rigid frame"]
    print(f"one RK4 step of the stand (h = {p['h']:g} s), CPU us, median of {repeat} interleaved runs of "
          f"{seconds:g} s")
    print(f"{'variant':<52} {'us/step':>8} {'vs rigid':>9}")
    for name, us in costs.items():
        print(f"{name:<52} {us:8.2f} {us / base:9.2f}")
    now, before = costs["compliant frame, one rigid body (now)"], costs["compliant frame, kinematic tree (before)"]
    n = _coordinates(rl.build(p, compliant))
    floor = costs[FLOOR_COMPLIANT.format(n)]
    print(f"compliant/rigid: {before / base:.2f} before, {now / base:.2f} now (target <= 1.5); the compliant step "
          f"is {now / floor:.1f}x Exudyn's floor for its {n} coordinates\n")
    costs = function_costs(p, compliant, seconds, repeat)
    print("the compliant stand's symbolic force functions, each on a generic object of its own, CPU us per step")
    for name, us in costs.items():
        print(f"  {name:<50} {us:8.2f}")
    call = costs["a constant function (5 coordinates)"] - costs["no function (5 coordinates)"]
    contact = costs["the contact's (stand_force, 5 coordinates)"] - costs["a constant function (5 coordinates)"]
    post = costs["the post's (post_force, 7 coordinates)"] - costs["a constant function (7 coordinates)"]
    print(f"  calling a function {call:.2f} us per step; evaluating the contact's {contact:.2f}, "
          f"the post's {post:.2f}\n")


if __name__ == "__main__":
    sys.exit(main())
