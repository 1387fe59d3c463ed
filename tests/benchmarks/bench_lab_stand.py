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
* the model build and the outputs (analysis, parquet, figure, recording).
"""
from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from models.lab_stand import solve_reference  # noqa: E402
from models.numerics import SCALAR  # noqa: E402
from rig.engine import solve, solve_settings  # noqa: E402
from rig.lab_stand import rig as rl  # noqa: E402
from rig.lab_stand.cases import CASES  # noqa: E402
from rig.lab_stand.interaction import interaction_force  # noqa: E402
from rig.lab_stand.measures import measure  # noqa: E402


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


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--duration", type=float, default=20.0)
    a = ap.parse_args(argv)
    case = CASES[4]
    p, compliant = case.parameters(), case.options()
    options = compliant.updated(frame="rigid")
    T, R = a.duration, a.repeat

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


if __name__ == "__main__":
    sys.exit(main())
