"""Speed of the batched engine of Fig. 4 against the per-point Exudyn rig, and Fig. 4 at the
paper's resolution.

Run: ``python tests/benchmarks/bench_batched.py [--points 6] [--duration 10] [--fig4]``.

* the same ``--points`` (model, k1) points of the study, ``--duration`` s each, first on the
  Exudyn rig one after the other in this process (``bifurcation.section_point``: simulation
  and sections), then on the batched engine in one kernel call per model
  (``batched.run_points``, compiled beforehand): CPU and wall time of each, and their ratio;
* ``--fig4``: the whole study at the paper's resolution, ``rig run fig4-bifurcation --set
  k1_count=5001 --set engine=batched`` (2 x 5001 x 40 s, all cores, with its rig check), in a
  temporary folder: wall time against the target of 10 minutes on 2 cores.

Timings on a shared machine are guides: the load average is printed beside them; compare
the ratio, which is measured side by side.
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from rig import experiments  # noqa: E402
from rig.lab_stand import batched  # noqa: E402
from rig.lab_stand.bifurcation import fig4_parameters, section_point, study_setup  # noqa: E402


def _timed(fn):
    c0, w0 = time.process_time(), time.perf_counter()
    out = fn()
    return out, time.process_time() - c0, time.perf_counter() - w0


def compare(n_points: int, duration: float) -> None:
    p, fixed = study_setup(fig4_parameters().updated(k1_count=max(2, n_points // 2), t_transient=duration / 2),
                           duration=duration)
    k1 = batched.check_k1(p, max(1, n_points // 2))
    points = [{"model": m, "k1": k} for m in ("simplified", "full") for k in k1]
    batched.run_points(fixed, "full", k1[:1])          # compile (or load the cache) outside the timing
    _, rig_cpu, rig_wall = _timed(lambda: [section_point(fixed, pt) for pt in points])
    _, b_cpu, b_wall = _timed(lambda: [batched.run_points(fixed, m, k1) for m in ("simplified", "full")])
    print(f"{len(points)} points of {duration:g} s (load average {os.getloadavg()[0]:.1f}):")
    print(f"  exudyn rig, one run per point : {rig_cpu:7.2f} s CPU  {rig_wall:7.2f} s wall  "
          f"({rig_cpu / len(points):.3f} s CPU per point)")
    print(f"  batched engine, one call/model: {b_cpu:7.2f} s CPU  {b_wall:7.2f} s wall  "
          f"({b_cpu / len(points):.3f} s CPU per point)")
    print(f"  ratio rig / batched           : {rig_cpu / b_cpu:7.1f} x CPU  {rig_wall / b_wall:7.1f} x wall")


def fig4() -> None:
    with tempfile.TemporaryDirectory(prefix="bench-fig4-") as out:
        load0 = os.getloadavg()[0]
        t0 = time.perf_counter()
        outcome = experiments.run("fig4-bifurcation", {"k1_count": 5001, "engine": "batched"}, out=Path(out))
        wall = time.perf_counter() - t0
        m = outcome.summary["measured"]
        print(f"Fig. 4, 2 x 5001 x 40 s on the batched engine: {wall:.0f} s wall in all "
              f"(sweep {m['cost']['sweep_wall_s']:.0f} s, {m['cost']['points_per_s']:.1f} points/s), target 600 s; "
              f"load average {load0:.1f} at the start, {os.getloadavg()[0]:.1f} at the end; engine check "
              f"within tolerance: {m['engine_check']['all_within_tolerance']}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=6, help="points compared (half per model)")
    ap.add_argument("--duration", type=float, default=10.0, help="simulated seconds per point")
    ap.add_argument("--fig4", action="store_true", help="also run Fig. 4 at full resolution (minutes)")
    a = ap.parse_args()
    np.set_printoptions(precision=3)
    compare(a.points, a.duration)
    if a.fig4:
        fig4()


if __name__ == "__main__":
    main()
