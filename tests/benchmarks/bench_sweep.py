"""Throughput of per-point Exudyn sweeps: Dask (1 and 2 workers, fresh and warm) against the
process pool that rig.sweep used before (run from git history), and Dask's cost per task.

Run: ``python tests/benchmarks/bench_sweep.py [--points 20] [--duration 10]``.

Every configuration runs the same kind of points in this one run (so the ratios hold on a
loaded machine): Table 2 case 4 on the rigid frame, ``--duration`` s each, k1 varied. The
old pool is ``rig/sweep.py`` of commit ``bdbae2b`` (a ``spawn`` multiprocessing pool with a
JSON-lines checkpoint), read with ``git show`` into a temporary module. "fresh" includes
starting the cluster or pool; "warm" is a second batch of new points on the same workers
(imports done). The overhead per task is the wall time per trivial task on 2 warm workers.
"""
from __future__ import annotations

import argparse
import importlib.util
import os
import subprocess
import sys
import tempfile
import time
from functools import partial
from pathlib import Path

TOP = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(TOP))

OLD_POOL_COMMIT = "bdbae2b"


def case4_point(duration: float, point: dict) -> dict:
    """One rig run of case 4 (rigid frame) at ``point['k1']``: the block's range (m)."""
    from rig.lab_stand import rig as rl
    from rig.lab_stand.cases import CASES
    case = CASES[4]
    run = rl.simulate(case.parameters().updated(k1=point["k1"]), case.options().updated(frame="rigid"), duration)
    x = run["block_x_m"]
    return {"x_min_m": float(x.min()), "x_max_m": float(x.max()), "solve_wall_s": run.stats.wall_s}


def trivial(point: dict) -> dict:
    return {"y": point["i"] + 1}


def old_pool_module(folder: Path):
    """``rig/sweep.py`` as it was at :data:`OLD_POOL_COMMIT`, imported as ``old_pool_sweep``."""
    src = subprocess.run(["git", "-C", str(TOP), "show", f"{OLD_POOL_COMMIT}:rig/sweep.py"], check=True,
                         capture_output=True, text=True).stdout
    path = folder / "old_pool_sweep.py"
    path.write_text(src)
    sys.path.insert(0, str(folder))  # spawned pool workers import it by name
    spec = importlib.util.spec_from_file_location("old_pool_sweep", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["old_pool_sweep"] = mod
    spec.loader.exec_module(mod)
    return mod


def timed(fn) -> float:
    t0 = time.perf_counter()
    res = fn()
    wall = time.perf_counter() - t0
    assert not res.failed, [res.errors[i] for i in res.failed]
    return wall


def main(argv=None) -> int:
    from distributed import LocalCluster

    from rig import sweep

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=20)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--tasks", type=int, default=200, help="trivial tasks for the overhead")
    a = ap.parse_args(argv)
    n, func = a.points, partial(case4_point, a.duration)
    batches = iter(range(100))

    def points():  # new k1 values for each batch: nothing comes from a store
        b = next(batches)
        return [{"k1": 360.0 + b + i / n} for i in range(n)]

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        store = lambda: tmp / f"s{time.perf_counter_ns()}"  # noqa: E731
        t = timed(lambda: sweep.run_sweep(func, points(), store(), workers=1, progress=None))
        rows.append(("serial, in this process (workers=1)", t))
        old = old_pool_module(tmp)
        t = timed(lambda: old.run_sweep(func, points(), store() / "ck.jsonl", workers=2, progress=None))
        rows.append((f"old spawn pool ({OLD_POOL_COMMIT}), 2 workers, fresh", t))
        with LocalCluster(n_workers=1, threads_per_worker=1, host="127.0.0.1", dashboard_address=None,
                          scheduler_kwargs=sweep.LOOPBACK_HTTP) as one:
            for label in ("fresh", "warm"):
                t = timed(lambda: sweep.run_sweep(func, points(), store(), progress=None,
                                                  scheduler=one.scheduler_address))
                rows.append((f"Dask, 1 worker, {label}", t))
        t0 = time.perf_counter()
        sweep._client(None, 2)
        start = time.perf_counter() - t0
        for label in ("fresh", "warm"):
            t = timed(lambda: sweep.run_sweep(func, points(), store(), workers=2, progress=None))
            rows.append((f"Dask, 2 workers, {label}", t + (start if label == "fresh" else 0.0)))
        tasks = [{"i": i} for i in range(a.tasks)]
        t_dask = timed(lambda: sweep.run_sweep(trivial, tasks, store(), workers=2, progress=None))
        t_serial = timed(lambda: sweep.run_sweep(trivial, tasks, store(), workers=1, progress=None))
        sweep.close_local_cluster()

    base = rows[1][1]
    print(f"{n} points of case 4 (rigid frame), {a.duration:g} s each; load average "
          f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores at the end")
    print(f"{'configuration':<48} {'wall s':>8} {'points/s':>9} {'vs old pool':>12}")
    for label, t in rows:
        print(f"{label:<48} {t:8.2f} {n / t:9.2f} {base / t:11.2f}x")
    print(f"Dask overhead per task (2 warm workers, {a.tasks} trivial tasks, store writes included): "
          f"{1e3 * t_dask / a.tasks:.2f} ms; the same tasks serial: {1e3 * t_serial / a.tasks:.2f} ms")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
