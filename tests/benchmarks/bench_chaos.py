"""Speed (and the measured figures behind it) of the stand's measured classification and of
its periodic orbits, each beside a baseline timed in the same run.

Run: ``python tests/benchmarks/bench_chaos.py [--equations] [--fig4 [--every 50]] [--branch]``.

* ``--equations``: the exact equations against the paper's truncated ones: cost per RK4 step
  (their ratio), and how far the truncated ones run from the exact ones (= from the rig, which
  agrees with the exact ones to nm) at 1 s and 2 s and when they first part by 1 mm, at the
  issue's k1 in both models; with Q such that the pendulum rests at zero angle too.
* ``--fig4``: the classifier (exponent at every point) on Fig. 4's grid at the paper's
  resolution, 2 x 5001 k1 on 83-88 N/m, on all cores: every ``--every``-th k1 is run and
  the whole is extrapolated from the mean cost per point (the printed figure says so); the
  baseline is the Fig. 4 study's old kernel (40 s, sections only) on the same points.
* ``--branch``: a 200-point branch of the simplified model's period-1 orbits (k1 from
  86.6 N/m down), against brute-force classification of 10 of its k1.

Timings on a shared machine are guides: the load average is printed beside them.
"""
from __future__ import annotations

import argparse
import multiprocessing
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from models import lab_stand as ls  # noqa: E402
from models import lab_stand_batched as kb  # noqa: E402
from models import lab_stand_chaos as lc  # noqa: E402
from models.drive_programs import belt_speed_from_pulley  # noqa: E402
from models.lab_stand_orbits import StandOrbits  # noqa: E402

BELT, H = belt_speed_from_pulley(7.2, 0.1), 2.5e-4     # the Fig. 4 study's programmed belt (m/s), its step (s)


def _params(k1: float):
    from rig.lab_stand.bifurcation import fig4_parameters, stand_parameters
    return stand_parameters(fig4_parameters().as_dict(), k1)


def _inputs(model: str, k1s, reading: str = "exact", start: str = "exact", **changes):
    o = ls.lab_stand_options(model=model)
    rows = [(ls.rate_constants(_params(k).updated(**changes), o, reading),
             ls.static_state(_params(k).updated(**changes), o, reading=start)) for k in k1s]
    return np.array([r[0] for r in rows]), np.array([r[1] for r in rows])


def equations() -> None:
    for model in ("full", "simplified"):
        for label, changes in (("Table 1's Q", {}), ("Q for zero rest angle", {"Q": -0.0158})):
            print(f"{model} model, {label}: truncated minus exact x1 (um) at 1 s / 2 s, first 1 mm apart (s)")
            for k1 in (83.0, 84.3, 84.55, 85.0, 85.5):
                ce, s0 = _inputs(model, [k1], **changes)
                ct, _ = _inputs(model, [k1], reading="project", **changes)
                e = kb.trajectories(ce, s0, [BELT], [0.0], H, 2000.0, 40.0)[0, :, 0]
                t = kb.trajectories(ct, s0, [BELT], [0.0], H, 2000.0, 40.0)[0, :, 0]
                d = np.abs(e - t)
                far = np.flatnonzero(d > 1e-3)
                print(f"  k1 = {k1:6.2f}: {1e6 * d[:2001].max():6.1f} / {1e6 * d[:4001].max():6.1f} um, "
                      f"{far[0] / 2000.0 if far.size else float('nan'):5.2f} s; x1 max {1e3 * np.abs(e).max():.1f} mm")
    ce, s0 = _inputs("full", [85.0] * 20)
    ct, _ = _inputs("full", [85.0] * 20, reading="project")
    for c in (ct, ce):
        kb.trajectories(c[:1], s0[:1], [BELT], [0.0], H, 2000.0, 0.01)
    cost = {}
    for c, name in ((ct, "truncated"), (ce, "exact")):
        t0 = time.process_time()
        kb.trajectories(c, s0, [BELT] * 20, [0.0] * 20, H, 2000.0, 10.0)
        cost[name] = (time.process_time() - t0) / (20 * 40000)
        print(f"cost per RK4 step, {name}: {1e9 * cost[name]:.0f} ns")
    print(f"ratio exact / truncated: {cost['exact'] / cost['truncated']:.2f}")


def _classify_chunk(args):
    model, k1s = args
    c, s0 = _inputs(model, k1s)
    t0 = time.perf_counter()
    motions, _ = lc.run_points(c, s0, BELT, 0.0, H)
    return [(model, k, m.kind, m.period, m.exponent, m.t_end_s) for k, m in zip(k1s, motions)], \
        time.perf_counter() - t0


def _baseline_chunk(args):
    model, k1s = args
    c, s0 = _inputs(model, k1s)
    t0 = time.perf_counter()
    kb.integrate(c, s0, [BELT] * len(k1s), [0.0] * len(k1s), H, 2000.0, 40.0, 15.0, 0.02)
    return time.perf_counter() - t0


def fig4(every: int, workers: int = 2) -> None:
    k1 = np.round(np.linspace(83.0, 88.0, 5001), 6)[::every]
    _classify_chunk(("full", [85.0]))         # compile or load the caches outside the timing
    _baseline_chunk(("full", [85.0]))
    load0 = os.getloadavg()[0]
    # the classifier spreads a chunk's points over the cores itself (numba prange, OpenMP: no fork
    # after it); the old kernel is serial, so its baseline runs on `workers` spawned processes
    t0 = time.perf_counter()
    results = [_classify_chunk((m, k1.tolist())) for m in ("simplified", "full")]
    wall = time.perf_counter() - t0
    chunks = [(m, k1[j::workers * 4].tolist()) for m in ("simplified", "full") for j in range(workers * 4)]
    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        list(pool.map(_baseline_chunk, chunks[:workers]))   # the workers' imports and caches, untimed
        t1 = time.perf_counter()
        list(pool.map(_baseline_chunk, [c for c in chunks if c[1]]))
        base = time.perf_counter() - t1
    rows = [r for rs, _ in results for r in rs]
    n = len(rows)
    simulated = np.array([r[5] for r in rows])
    print(f"Fig. 4 classifier on every {every}-th k1 of 2 x 5001 ({n} points, all cores): {wall:.1f} s wall; "
          f"simulated {simulated.mean():.0f} s per point on average (min {simulated.min():.0f}, max "
          f"{simulated.max():.0f}); load average {load0:.1f} -> {os.getloadavg()[0]:.1f}")
    print(f"  extrapolated to the paper's 10002 points: {wall * 10002 / n:.0f} s (target 600 s)")
    print(f"  baseline, the old kernel (40 s, sections only) on the same points: {base:.1f} s; ratio "
          f"{wall / base:.1f}x")
    kinds = {}
    for r in rows:
        key = (r[0], r[2] if r[2] != "period" else f"period {r[3]}")
        kinds[key] = kinds.get(key, 0) + 1
    for key in sorted(kinds):
        print(f"  {key[0]:10s} {key[1]:15s} {kinds[key]}")


def branch(n_points: int = 200) -> None:
    c, s0 = _inputs("simplified", [86.6])
    orbits = StandOrbits(c[0], BELT, H)
    guess = orbits.guess(s0[0], 86.6, 1, 130.0)
    cont = orbits.continuation()
    first = cont.start(guess, 86.6, direction=-1.0)
    load0 = os.getloadavg()[0]
    t0 = time.perf_counter()
    br = cont.run(first, n_points, lam_range=(80.0, 90.0))
    wall = time.perf_counter() - t0
    k1 = br.lam
    print(f"branch of {len(br.solutions)} period-1 orbits, k1 {k1.min():.3f}-{k1.max():.3f} N/m: {wall:.1f} s wall "
          f"(target 60 s); events {[(e.kind, round(e.solution.lam, 6)) for e in br.events]}; load average "
          f"{load0:.1f} -> {os.getloadavg()[0]:.1f}")
    sample = np.linspace(k1.min(), k1.max(), 10)
    cs, ss = _inputs("simplified", sample)
    t1 = time.perf_counter()
    lc.run_points(cs, ss, BELT, 0.0, H)
    brute = (time.perf_counter() - t1) / 10
    print(f"  baseline, brute-force classification: {brute:.2f} s per k1; the branch costs "
          f"{wall / len(br.solutions):.2f} s per k1 (ratio {brute / (wall / len(br.solutions)):.1f}x)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--equations", action="store_true")
    ap.add_argument("--fig4", action="store_true")
    ap.add_argument("--every", type=int, default=50, help="run every n-th k1 of the paper's grid")
    ap.add_argument("--branch", action="store_true")
    a = ap.parse_args()
    if a.equations:
        equations()
    if a.fig4:
        fig4(a.every)
    if a.branch:
        branch()


if __name__ == "__main__":
    main()
