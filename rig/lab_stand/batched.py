"""The batched engine of the Fig. 4 study (option ``engine = batched``), checked against the rig.

Chunks of k1 values are classified at once by the compiled kernel ``models.lab_stand_chaos``
(RK4 at the rig's step, a shadow trajectory per point for its Lyapunov exponent, the sections
taken during the run, each point stopped once decided). The equations are those the Exudyn
rig solves (option ``equations = exact``, ``models.lab_stand_equations.exact_rates``), or the
paper's truncated reduced equations (``equations = truncated``, the paper's reading); every
point starts where the rig starts (``models.lab_stand.static_state``). Chunks are the points of
a ``rig.sweep.run_sweep`` (resumable from the study's checkpoint); their results are spread
back into one row per (model, k1), so the study's measures, figure, tables and recording are
those of the Exudyn engine (``rig.lab_stand.bifurcation``).

Every batched sweep says how far it is from the Exudyn rig (:func:`engine_check`): at a few
sampled k1 per model, x1 and y1 pointwise over the first :data:`COMPARE_S` (the exact
equations agree to well under :data:`POINTWISE_TOL_M`; both from the point's start), and the class, period and exponent
the rig gives there (``rig.lab_stand.fig4_rig``) beside the batched engine's. What the
equations do not model (laser noise, a belt sweep, the compliant frame and its parameters) is
refused with a pointer to ``engine = exudyn``.
"""
from __future__ import annotations

import math
import time
from functools import partial
from pathlib import Path

import numpy as np

from models import lab_stand as ls
from models import lab_stand_batched as kernel
from models import lab_stand_chaos as lc
from models.parameters import ParameterError
from rig.lab_stand.fig4_points import READINGS, k1_values, point_result, settings, stand_parameters, start_state
from rig.sweep import SweepResult, run_sweep

CHUNK = 100                 # k1 values per kernel call (a sweep point)
COMPARE_S = 2.0             # s: the pointwise comparison window from t = 0
#: The stated tolerance of the batched engine (exact equations) against the rig: x1 and y1
#: pointwise over the first COMPARE_S (m).
POINTWISE_TOL_M = 1e-6
#: Options the batched engine models only at these values.
MODELLED_OPTIONS = {"noise": "off", "belt": "constant", "frame": "rigid", "friction": "eq9"}
FRAME_PARAMETERS = ("m_f", "k_fx", "k_fy", "c_fx", "c_fy")
#: The version of a stored chunk (:func:`chunk_point`) and rig check (``fig4_rig``), part of
#: their stores' keys (rig.sweep_store).
STORE_VERSION = 2


def refuse_unmodelled(params, options, defaults) -> None:
    """Raise a ``ParameterError`` for an option or a parameter that the batched engine does
    not model, pointing to ``engine = exudyn``; ``defaults``: the study's default set."""
    for name, value in MODELLED_OPTIONS.items():
        if options[name] != value:
            raise ParameterError(f"option '{name}' = '{options[name]}' is not modelled by the equations of "
                                 f"engine = batched (only {name} = {value}); use --set engine=exudyn")
    changed = sorted(set(params.differences(defaults)) & set(FRAME_PARAMETERS))
    if changed:
        raise ParameterError(f"parameter '{changed[0]}' belongs to the compliant frame, which the equations "
                             "of engine = batched do not model; use --set engine=exudyn --set frame=compliant")


def inputs(fixed: dict, model: str, k1s) -> tuple:
    """The kernel's inputs for the k1 values ``k1s`` (N/m) of ``model``: constants (of the
    study's ``equations``), start states (the rig's), program speeds, and the step (the rig's
    step check, the stiffest k1 decides)."""
    from rig.lab_stand import rig as stand
    from rig.simulate import checked_step

    options = ls.lab_stand_options(model=model)
    rows = []
    for k1 in k1s:
        p, _note = checked_step(stand, stand_parameters(fixed, k1), options)
        programs = ls.default_programs(p, options)
        rows.append((ls.rate_constants(p, options, READINGS[fixed["equations"]]),
                     start_state(fixed, p, options, programs), programs.belt(0.0), programs.rotor(0.0), p["h"]))
    c, s0, v, w, h = (np.array(col) for col in zip(*rows))
    return c, s0, v, w, float(h.min())


def classify_points(fixed: dict, model: str, k1s) -> list[dict]:
    """Classify the k1 values ``k1s`` of ``model`` (``fig4_points.point_result`` each)."""
    c, s0, v, w, h = inputs(fixed, model, k1s)
    t0 = time.perf_counter()
    motions, records = lc.run_points(c, s0, v, w, h, settings(fixed))
    wall = (time.perf_counter() - t0) / len(k1s)
    r_bp = stand_parameters(fixed, k1s[0])["r_bp"]
    return [point_result(m, {n: rec.arrays(n) for n in lc.SECTIONS},
                         rec.mean_belt_speed(r_bp), wall) for m, rec in zip(motions, records)]


def chunk_point(fixed: dict, point: dict) -> dict:
    """A sweep function: one chunk ``{"model": ..., "k1": [N/m, ...]}``; per k1 its class and
    sections (``fig4_points.point_result``)."""
    return {"per_k1": classify_points(fixed, point["model"], point["k1"]), "evaluated_unix_s": time.time()}


def chunks(p, models, chunk: int = CHUNK) -> list[dict]:
    """The sweep points of the study: the k1 grid dealt into chunks of about ``chunk`` values
    spread over the whole range (chunk j holds every n-th k1 from the j-th), the ``models`` in
    turn: the checkpoint of an unfinished sweep covers the whole diagram at a coarser step."""
    k1 = k1_values(p).tolist()
    n = max(1, math.ceil(len(k1) / chunk))
    return [{"model": m, "k1": k1[j::n]} for j in range(n) for m in models]


def run_study(p, fixed: dict, store: Path, models, progress="stderr") -> SweepResult:
    """The ``models`` over the k1 grid on the batched engine, resumable from the sweep store
    ``store``; one row per (model, k1). One worker: the kernel itself runs on all cores."""
    started = time.time()   # chunks evaluated before came from the store (whatever its form)
    res = run_sweep(partial(chunk_point, fixed), chunks(p, models), store, workers=1, progress=progress,
                    context=fixed)
    return spread(res, [bool(r) and r.get("evaluated_unix_s", 0.0) < started for r in res.results], models)


def spread(res: SweepResult, resumed: list[bool], models) -> SweepResult:
    """The chunked sweep as one row per (model, k1): a failed chunk fails each of its k1;
    ``resumed`` tells which chunks came from the checkpoint."""
    points, results, errors, walls = [], [], [], []
    for pt, r, e in zip(res.points, res.results, res.errors):
        for j, k1 in enumerate(pt["k1"]):
            points.append({"model": pt["model"], "k1": k1})
            results.append(dict(r["per_k1"][j]) if r else None)
            errors.append(None if r else (e or "not reached"))
            walls.append(r["per_k1"][j]["solve_wall_s"] if r else math.nan)
    kept = sum(len(pt["k1"]) for pt, old in zip(res.points, resumed) if old)
    order = sorted(range(len(points)), key=lambda i: (list(models).index(points[i]["model"]), points[i]["k1"]))
    points, results, errors, walls = ([seq[i] for i in order] for seq in (points, results, errors, walls))
    return SweepResult(points, results, errors, walls, computed=len(points) - kept, resumed=kept,
                       elapsed_s=res.elapsed_s, checkpoint=res.checkpoint)


# --- how far from the rig ---------------------------------------------------------------------

def check_k1(p, per_model: int) -> list[float]:
    """The sampled k1 (N/m) re-run on the rig: evenly spread over the grid, ends included."""
    k1 = k1_values(p)
    if per_model <= 0:
        return []
    return sorted({float(k1[i]) for i in np.linspace(0, k1.size - 1, per_model).round().astype(int)})


def pointwise(fixed: dict, model: str, k1: float) -> dict:
    """x1 and y1 of the rig and of the batched engine over the first :data:`COMPARE_S` from the
    same start: their largest deviations (um) and whether both are within :data:`POINTWISE_TOL_M`."""
    from rig.lab_stand.rig import simulate

    p = stand_parameters(fixed, k1)
    c, s0, v, w, h = inputs(fixed, model, [k1])
    run = simulate(p, ls.lab_stand_options(model=model), COMPARE_S, state0=s0[0])
    rig = np.column_stack([run["block_x_m"], run["pendulum_y1_m"]])
    traj = kernel.trajectories(c, s0, v, w, h, p["sample_rate"], COMPARE_S)[0]
    dev = np.max(np.abs(traj[:, :2] - rig), axis=0)
    return {"x1_max_um": 1e6 * float(dev[0]), "y1_max_um": 1e6 * float(dev[1]),
            "x1_range_mm": 1e3 * float(np.ptp(rig[:, 0])), "within": bool(np.all(dev <= POINTWISE_TOL_M))}


def check_point(fixed: dict, point: dict) -> dict:
    """A sweep function of the engine check: the rig's own class of the point
    (``rig.lab_stand.fig4_rig.section_point``) and :func:`pointwise`."""
    from rig.lab_stand.fig4_rig import section_point

    return {**section_point(fixed, point), "pointwise": pointwise(fixed, point["model"], point["k1"])}


def engine_check(p, fixed: dict, res: SweepResult, store: Path, models, per_model: int) -> dict:
    """Re-run ``per_model`` sampled k1 of each model on the rig (resumable from the sweep store
    ``store``) and set them beside the batched rows of ``res``: per point the pointwise
    deviation over the first :data:`COMPARE_S` (:func:`pointwise`) and both engines' class,
    period, exponent and its standard error (1/s), settle and decision times (s)."""

    points = [{"model": m, "k1": k} for m in models for k in check_k1(p, per_model)]
    rig = run_sweep(partial(check_point, fixed), points, store, workers=None, progress=None, context=fixed)
    batched = {(pt["model"], pt["k1"]): r for pt, r in zip(res.points, res.results)}
    rows = []
    for pt, r, err in zip(rig.points, rig.results, rig.errors):
        row = {**pt, "batched": _brief(batched.get((pt["model"], pt["k1"])))}
        rows.append({**row, "error": err} if err else {**row, "pointwise": r["pointwise"], "rig": _brief(r)})
    equations = fixed["equations"]
    ok = [row.get("pointwise", {}).get("within", False) for row in rows]
    return {"engine": "batched", "reference": "exudyn rig (rig.lab_stand.simulate)", "equations": equations,
            "compare_s": COMPARE_S, "pointwise_tol_um": 1e6 * POINTWISE_TOL_M, "points": rows,
            "pointwise_within": all(ok) if rows else None,
            "max_x1_um": max((row["pointwise"]["x1_max_um"] for row in rows if "pointwise" in row), default=None),
            "same_class": sum(1 for row in rows if "rig" in row and _same(row["rig"], row["batched"])),
            "compared": sum(1 for row in rows if "rig" in row)}


def _brief(r: dict | None) -> dict | None:
    if r is None:
        return None
    return {k: r[k] for k in ("kind", "period", "exponent", "exponent_se", "settle_s", "t_end_s", "note")}


def _same(a: dict, b: dict | None) -> bool:
    return b is not None and (a["kind"], a["period"]) == (b["kind"], b["period"])
