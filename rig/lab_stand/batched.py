"""The batched engine of the Fig. 4 study (option ``engine = batched``), checked against the rig.

The reduced equations of ``models.lab_stand`` (simplified and full model) are integrated for a
chunk of k1 values at once by the compiled kernel ``models.lab_stand_batched``, which takes
the study's two Poincaré sections during the run. Chunks are the points of a
``rig.sweep.run_sweep`` (parallel, resumable from the study's checkpoint); their results are
spread back into one row per (model, k1), so the study's measures, figure, tables and
recording are those of the Exudyn engine (``rig.lab_stand.bifurcation``).

Every batched sweep says how far it is from the Exudyn rig (:func:`engine_check`): a few
sampled k1 per model are run on the rig too, and the summary reports the pointwise deviation
of x1 over the first seconds and the deviation of the section statistics. The reduced
equations truncate the geometry (x1^2/2r, lambda_r to third order) that the rig takes exactly,
so the two differ by a few percent where the pendulum turns far (Table 1's Q turns it by
5.3 deg). What the reduced equations do not model (laser noise, a belt sweep, the compliant
frame and its parameters) is refused with a pointer to ``engine = exudyn``.
"""
from __future__ import annotations

import math
import time
from functools import partial
from pathlib import Path

import numpy as np

from models import lab_stand as ls
from models import lab_stand_batched as kernel
from models.parameters import ParameterError
from rig.lab_stand.fig4_points import MODELS, k1_values, section_measures, stand_parameters, take_sections
from rig.sweep import SweepResult, run_sweep

CHUNK = 100                 # k1 values per kernel call (a sweep point): a few seconds of work each
CHECKS_PER_MODEL = 3        # k1 values per model re-run on the Exudyn rig
COMPARE_S = 1.0             # s: the pointwise comparison window from t = 0
#: The stated tolerance of the batched engine against the rig (:func:`engine_check`): the
#: pointwise x1 deviation over the first COMPARE_S relative to the rig's x1 range there, and
#: the shift of each section's smallest and largest value relative to the rig's x1 range
#: after the transient (the stick-slip amplitude). The truncated geometry of the reduced
#: equations moves the section values by a few percent of it (docs/batched_engine.md).
TOLERANCE = {"pointwise_rel": 0.01, "section_range_rel": 0.10}
#: Options the reduced equations model only at these values.
MODELLED_OPTIONS = {"noise": "off", "belt": "constant", "frame": "rigid", "friction": "eq9"}
FRAME_PARAMETERS = ("m_f", "k_fx", "k_fy", "c_fx", "c_fy")
#: The version of a stored chunk (:func:`chunk_point`) and rig check (:func:`rig_point`), part of
#: their stores' keys (rig.sweep_store).
STORE_VERSION = 1


def refuse_unmodelled(params, options, defaults) -> None:
    """Raise a ``ParameterError`` for an option or a parameter that the reduced equations
    do not model, pointing to ``engine = exudyn``; ``defaults``: the study's default set."""
    for name, value in MODELLED_OPTIONS.items():
        if options[name] != value:
            raise ParameterError(f"option '{name}' = '{options[name]}' is not modelled by the reduced equations of "
                                 f"engine = batched (only {name} = {value}); use --set engine=exudyn")
    changed = sorted(set(params.differences(defaults)) & set(FRAME_PARAMETERS))
    if changed:
        raise ParameterError(f"parameter '{changed[0]}' belongs to the compliant frame, which the reduced equations "
                             "of engine = batched do not model; use --set engine=exudyn --set frame=compliant")


def _inputs(fixed: dict, model: str, k1s) -> tuple:
    """The kernel's inputs for the k1 values ``k1s`` (N/m) of ``model``: constants, start
    states, program speeds, and the step (the rig's step check, the stiffest k1 decides)."""
    from rig.lab_stand import rig as stand
    from rig.simulate import checked_step

    options = ls.lab_stand_options(model=model)
    rows = []
    for k1 in k1s:
        p, _note = checked_step(stand, stand_parameters(fixed, k1), options)
        programs = ls.default_programs(p, options)
        rows.append((ls.rate_constants(p, options), ls.static_state(p, options, programs),
                     programs.belt(0.0), programs.rotor(0.0), p["h"], p["sample_rate"]))
    c, s0, v, w, h, rate = (np.array(col) for col in zip(*rows))
    return c, s0, v, w, float(h.min()), float(rate[0])


def run_points(fixed: dict, model: str, k1s, n_trace: int = 0) -> kernel.Batch:
    """Run the kernel for the k1 values ``k1s`` of ``model`` with the study's ``fixed`` set-up."""
    c, s0, v, w, h, rate = _inputs(fixed, model, k1s)
    return kernel.integrate(c, s0, v, w, h, rate, fixed["duration_s"], fixed["t_transient"], fixed["v_slip"],
                            n_trace=n_trace)


def chunk_point(fixed: dict, point: dict) -> dict:
    """A sweep function: one chunk ``{"model": ..., "k1": [N/m, ...]}``; per k1 the results of
    ``fig4_points.take_sections`` (sections and their measures, x1 range) or its ``error``."""
    t0 = time.perf_counter()
    batch = run_points(fixed, point["model"], point["k1"])
    wall = (time.perf_counter() - t0) / len(point["k1"])
    per_k1 = []
    for i in range(len(point["k1"])):
        if batch.status[i] != kernel.OK:
            why = "a state became NaN/inf" if batch.status[i] == kernel.NOT_FINITE else "the state left its bounds"
            per_k1.append({"error": f"RunDiverged: {why} at t = {batch.t_fail[i]:.4f} s (batched engine)"})
            continue
        out = {"x_min_m": float(batch.x_range[i, 0]), "x_max_m": float(batch.x_range[i, 1]), "solve_wall_s": wall,
               "error": None}
        for name in kernel.SECTIONS:
            out.update(section_measures(name, batch.sections[name][i], fixed["distinct_tol"]))
        per_k1.append(out)
    return {"per_k1": per_k1, "evaluated_unix_s": time.time()}


def chunks(p, chunk: int = CHUNK) -> list[dict]:
    """The sweep points of the study: the k1 grid dealt into chunks of about ``chunk`` values
    spread over the whole range (chunk j holds every n-th k1 from the j-th), both models in
    turn: the checkpoint of an unfinished sweep covers the whole diagram at a coarser step."""
    k1 = k1_values(p).tolist()
    n = max(1, math.ceil(len(k1) / chunk))
    return [{"model": m, "k1": k1[j::n]} for j in range(n) for m in MODELS]


def run_study(p, fixed: dict, store: Path, progress="stderr", workers=None) -> SweepResult:
    """Both models over the k1 grid on the batched engine, resumable from the sweep store
    ``store``; one row per (model, k1)."""
    started = time.time()   # chunks evaluated before came from the store (whatever its form)
    res = run_sweep(partial(chunk_point, fixed), chunks(p), store, workers=workers, progress=progress,
                    context=fixed)
    return spread(res, [bool(r) and r.get("evaluated_unix_s", 0.0) < started for r in res.results])


def spread(res: SweepResult, resumed: list[bool]) -> SweepResult:
    """The chunked sweep as one row per (model, k1): a failed chunk fails each of its k1;
    ``resumed`` tells which chunks came from the checkpoint."""
    points, results, errors, walls = [], [], [], []
    for pt, r, e in zip(res.points, res.results, res.errors):
        for j, k1 in enumerate(pt["k1"]):
            row = dict(r["per_k1"][j]) if r else {"error": e or "not reached"}
            err = row.pop("error")
            points.append({"model": pt["model"], "k1": k1})
            results.append(None if err else row)
            errors.append(err)
            walls.append(row.get("solve_wall_s", math.nan))
    kept = sum(len(pt["k1"]) for pt, old in zip(res.points, resumed) if old)
    order = sorted(range(len(points)), key=lambda i: (MODELS.index(points[i]["model"]), points[i]["k1"]))
    points, results, errors, walls = ([seq[i] for i in order] for seq in (points, results, errors, walls))
    return SweepResult(points, results, errors, walls, computed=len(points) - kept, resumed=kept,
                       elapsed_s=res.elapsed_s, checkpoint=res.checkpoint)


# --- how far from the rig ---------------------------------------------------------------------

def check_k1(p, per_model: int = CHECKS_PER_MODEL) -> list[float]:
    """The sampled k1 (N/m) re-run on the rig: evenly spread over the grid, ends included."""
    k1 = k1_values(p)
    return sorted({float(k1[i]) for i in np.linspace(0, k1.size - 1, per_model).round().astype(int)})


def rig_point(fixed: dict, point: dict) -> dict:
    """A sweep function: the Exudyn rig at one (model, k1): x1 over the first ``COMPARE_S``
    and the study's sections (``fig4_points.take_sections``)."""
    from rig.lab_stand.rig import simulate

    run = simulate(stand_parameters(fixed, point["k1"]), ls.lab_stand_options(model=point["model"]),
                   fixed["duration_s"])
    return {"x_m": run["block_x_m"][run.time_s <= COMPARE_S + 1e-9], **take_sections(run, fixed)}


def engine_check(p, fixed: dict, store: Path, workers=None) -> dict:
    """Re-run the sampled k1 of both models on the rig (resumable from the sweep store
    ``store``) and compare with the batched engine.

    Returns per point the pointwise deviation of x1 over the first ``COMPARE_S`` (mm, and
    relative to the rig's x1 range there) and per section the point counts, distinct values
    and ranges of both engines; with :data:`TOLERANCE` and whether every point is within it.
    """
    points = [{"model": m, "k1": k} for m in MODELS for k in check_k1(p)]
    rig = run_sweep(partial(rig_point, fixed), points, store, workers=workers, progress=None, context=fixed)
    rows = []
    for pt, r, err in zip(rig.points, rig.results, rig.errors):
        if err:
            rows.append({**pt, "error": err})
            continue
        x_rig = np.asarray(r["x_m"])
        batch = run_points(fixed, pt["model"], [pt["k1"]], n_trace=x_rig.size)
        rows.append({**pt, **compare(batch, x_rig, r, fixed["distinct_tol"])})
    ok = [row.get("within_tolerance", False) for row in rows]
    return {"engine": "batched", "reference": "exudyn rig (rig.lab_stand.simulate)", "compare_s": COMPARE_S,
            "tolerance": TOLERANCE, "points": rows, "all_within_tolerance": all(ok),
            "max_pointwise_rel": max((row.get("pointwise_rel", math.inf) for row in rows), default=None),
            "max_section_range_rel": max((v for row in rows for v in row.get("section_range_rel", {}).values()),
                                         default=None)}


def compare(batch: kernel.Batch, x_rig: np.ndarray, rig: dict, tol: float) -> dict:
    """Deviation of one batched point from the rig's ``x_rig`` (m, from t = 0) and sections."""
    dev = float(np.max(np.abs(batch.trace[0] - x_rig)))
    span = float(np.ptp(x_rig)) or math.inf
    amplitude = rig["x_max_m"] - rig["x_min_m"]
    sections, range_rel = {}, {}
    for name in kernel.SECTIONS:
        xb, xr = np.asarray(batch.sections[name][0]), np.asarray(rig[f"{name}_x_m"])
        stats = {"n_points": [int(xb.size), int(xr.size)],
                 "n_distinct": [section_measures(name, xb, tol)[f"{name}_n_distinct"], rig[f"{name}_n_distinct"]],
                 "range_mm": [[1e3 * float(v.min()), 1e3 * float(v.max())] if v.size else None for v in (xb, xr)]}
        sections[name] = stats
        if xb.size and xr.size:
            range_rel[name] = float(max(abs(xb.min() - xr.min()), abs(xb.max() - xr.max())) / max(amplitude, tol))
    ok = dev / span <= TOLERANCE["pointwise_rel"] and all(v <= TOLERANCE["section_range_rel"]
                                                          for v in range_rel.values())
    return {"pointwise_max_mm": 1e3 * dev, "pointwise_rel": dev / span, "sections": sections,
            "section_range_rel": range_rel, "within_tolerance": bool(ok and range_rel)}
