"""Many stern-bearing simulations in parallel, resumable after an interruption.

Each task runs in a worker process that builds its own Exudyn model (models holding user
functions cannot be pickled), through the project's sweep machinery (``rig.sweep``): every
finished point is appended to a checkpoint next to the output folder at once, so Ctrl-C loses
nothing: a rerun of the same study reuses the finished points and only simulates the rest.
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from models import stern_bearing as sb
from models.kbm_averaging import kbm_amplitudes
from rig.signals import envelope_slope
from rig.sweep import run_sweep

WORKERS = 2


def simulate_point(task: dict) -> dict:
    """One point: a rig run from the perturbed equilibrium (and KBM if asked).

    ``task`` holds ``params`` (model values), ``t_end`` (s), ``dx0`` (m), ``h`` (s) and
    ``kbm`` (bool). Returns amplitudes of the last 20 % of the run, the growth ratio
    (final amplitude of x over dx0), the envelope growth rate over the second half and the
    verdict ``unstable``: grown beyond 1.5 dx0, or still growing.
    """
    from rig.stern_bearing import rig as rig_sb

    p = task["params"]
    out = {"task": task}
    t0 = time.perf_counter()
    try:
        res = rig_sb.simulate(p, task["t_end"], perturbation=(task["dx0"], 0.0), h=task["h"],
                              output_step=0.01)
        amp = res.amplitudes(0.8 * task["t_end"])
        out.update({k: float(v) for k, v in amp.items()})
        out["growth_ratio"] = out["x"] / task["dx0"]
        out["envelope_slope_1_s"] = envelope_slope(res.t, res.x, task["t_end"])
        out["unstable"] = bool(out["growth_ratio"] > 1.5 or out["envelope_slope_1_s"] > 0.0)
        out["sim_wall_s"] = res.settings["wall_time_s"]
    except Exception as e:  # a point that fails is reported, the sweep goes on
        out["error"] = f"{type(e).__name__}: {e}"
    if task.get("kbm") and "error" not in out:
        for variant in ("slip", "stick-slip"):
            try:
                r = kbm_amplitudes(**{k: p[k] for k in sb._ARG_KEYS}, variant=variant,
                                   dx0=task["dx0"], t_end=task.get("kbm_t_end", 600.0))
                out[f"kbm_{variant}"] = {"x": r.amp_x, "y": r.amp_y, "vx": r.amp_vx, "vy": r.amp_vy}
            except Exception as e:
                out[f"kbm_{variant}"] = {"error": f"{type(e).__name__}: {e}"}
    out["wall_s"] = time.perf_counter() - t0
    return out


def run_points(tasks: list[dict], cache: Path, progress, label: str) -> tuple[list[dict], dict]:
    """Run ``tasks`` on :data:`WORKERS` processes through :func:`rig.sweep.run_sweep`; return
    results in task order and timing.

    Results already in ``cache`` (the sweep's JSON-lines checkpoint) are reused; new ones are
    appended as they finish. Remove the cache once the study has written its output.
    """
    def report(state):
        progress(state.done / max(state.total, 1), f"{label}: {state}")

    res = run_sweep(simulate_point, tasks, cache, workers=WORKERS, progress=report)
    results = [r if r is not None else {"task": t, "error": e}
               for t, r, e in zip(tasks, res.results, res.errors)]
    return results, {"points": len(tasks), "reused_from_cache": res.resumed, "workers": WORKERS,
                     "wall_time_s": res.elapsed_s, "cpu_time_in_points_s": float(np.nansum(res.wall_s))}
