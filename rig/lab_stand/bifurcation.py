"""Fig. 4 of the lab-stand paper: bifurcation diagrams over k1, simplified and full model.

Paper (sec. 3): k1 from 83 to 88 N/m in steps of 0.001, 40 s each, the first 15 s dropped;
a Poincaré point is the block displacement x1 whenever the block's acceleration crosses zero
from above; the simplified model (belt speed prescribed, blue) and the full model (DC motor
with friction feedback, red) overlaid. The chaotic regions end at k1 = 84.55 (full) and
85.7 N/m (simplified).

The paper gives neither the belt speed nor the forcing nor the motor data of this study;
the set-up taken here (:func:`fig4_parameters`) comes from a bounded exploration reported
in ``docs/findings_bifurcation.md``. Each (model, k1) point is one lab-stand simulation
(``rig.lab_stand.simulate`` with the option ``model`` = ``simplified`` or ``full``); the
sweep runs on all cores through ``rig.sweep``, keeps its checkpoint in the request's cache
folder and resumes after Ctrl-C: the same command again computes only what is missing.
The experiment returns a :class:`rig.study.StudyResult` (tables ``bifurcation`` and
``sweep``, figure ``bifurcation``, the recording).
"""
from __future__ import annotations

import math
import time
from dataclasses import replace
from functools import partial
from pathlib import Path

import numpy as np

from models import lab_stand as ls
from models.drive_programs import belt_speed_from_pulley
from models.options import Option, Options
from models.parameters import Parameter, ParameterError, ParameterSet
from rig.lab_stand.cases import MIN_SAMPLE_RATE, MIN_SAMPLE_RATE_WHY
from rig.lab_stand.fig4_points import MODELS, k1_values, stand_parameters, take_sections
from rig.signals import longest_run, map_multiplier
from rig.study import Experiment, RunRequest, StudyResult, check_duration
from rig.sweep import SweepResult, grid, run_sweep
from rig.sweep_store import study_store

COLORS = {"simplified": (31, 119, 180), "full": (214, 39, 40)}   # the paper's blue and red
PAPER_CHAOS_END_N_M = {"simplified": 85.7, "full": 84.55}
PAPER_STEP_N_M = 0.001
FIG4_DURATION_S = 40.0
QUICK = {"k1_count": 11, "duration_s": 10.0, "t_transient": 5.0}
QUICK_SETTINGS = {"k1_count": QUICK["k1_count"], "t_transient": QUICK["t_transient"]}
SECTIONS = {"poincare": "paper's section: x1 where the block's acceleration crosses 0 from above",
            "slip": "stick-to-slip transitions: x1 where V_rel falls through -v_slip"}
#: The version of a stored point (:func:`section_point`), part of its store's key (rig.sweep_store).
STORE_VERSION = 2


def fig4_parameters() -> ParameterSet:
    """Table 1 with the set-up of the Fig. 4 study; k1 is replaced by its sweep range.

    Values the paper does not give for this study say so in their ``source``.
    """
    table1 = ls.machine_driven_chain_table1()
    chosen = {
        "omega_p": (7.2, "not given for Fig. 4; Table 2's pulley speed (12.6 mm/s), where the stick-slip "
                         "cycle persists over k1 = 83-88 (exploration: docs/findings_bifurcation.md)"),
        "omega_un": (0.0, "not given for Fig. 4; exciter off (with it on, the acceleration section fires "
                          "on every rotor turn)"),
    }
    params = [replace(p, value=chosen[p.name][0], source=chosen[p.name][1]) if p.name in chosen else p
              for p in (table1.parameter(k) for k in table1) if p.name != "k1"]
    params += [
        Parameter("k1_min", 83.0, "N/m", "sec. 3 (Table 1 has k1 = 367 N/m: a known inconsistency)", 0.0,
                  math.inf, description="first k1 of the sweep"),
        Parameter("k1_max", 88.0, "N/m", "sec. 3", 0.0, math.inf, description="last k1 of the sweep"),
        Parameter("k1_count", 201.0, "-", "chosen: runs in minutes on 2 cores; the paper: 5001 (step 0.001)",
                  1.0, 100001.0, description="k1 values per model (integer)", whole=True),
        Parameter("t_transient", 15.0, "s", "sec. 3: registration from 15 s", 0.0, 3600.0,
                  description="time dropped before the Poincaré points are taken"),
        Parameter("v_slip", 0.02, "m/s", "chosen: slip onset when V_rel falls below -20 mm/s (slips reach "
                  "-150 mm/s, creep is ~ -1 mm/s)", 0.0, 1.0, low_open=True,
                  description="threshold of the stick-to-slip section"),
        Parameter("distinct_tol", 1e-5, "m", "chosen: Poincaré values closer than 10 um count as one "
                  "(the lasers' linearity is 12 um)", 0.0, 1e-3, low_open=True,
                  description="tolerance of the period measure"),
    ]
    return ParameterSet("MachineDrivenChain_Fig4", params, note=table1.note)


#: The engine that integrates the points (option ``engine``).
ENGINE = Option("engine", ("exudyn", "batched"), "exudyn",
                "exudyn: every (model, k1) one run of the Exudyn stand; batched: the reduced equations of "
                "models.lab_stand for chunks of k1 in one compiled loop (numba), checked against the rig on "
                "sampled points (rig.lab_stand.batched)")
STAND_OPTIONS = ("noise", "belt", "frame", "friction")   # the stand's options the study passes on (model is swept)


def study_options() -> Options:
    """The study's options: the engine and the stand's own choices (``model`` is swept)."""
    stand = ls.lab_stand_options()
    return Options("fig4-bifurcation", [ENGINE] + [stand.option(n) for n in STAND_OPTIONS])


def section_point(fixed: dict, point: dict) -> dict:
    """Simulate one (k1, model) point and take its Poincaré section (a sweep function).

    Parameters
    ----------
    fixed : dict
        The study's parameter values (:func:`fig4_parameters` as a dict) plus ``duration_s``.
    point : dict
        ``{"model": "simplified" or "full", "k1": N/m}``.

    Returns
    -------
    dict
        Per section -- ``poincare``: the paper's (block displacement at each downward zero
        crossing of its acceleration), ``slip``: the stick-to-slip transitions (V_rel falling
        through ``-v_slip``) -- the values ``<section>_x_m`` after ``t_transient`` and their
        ``_n_points``, ``_n_distinct``, ``_repeat_lag``; the displacement range and the
        solve's wall time.
    """
    from rig.lab_stand.rig import simulate

    p = stand_parameters(fixed, point["k1"])
    options = ls.lab_stand_options(model=point["model"], **fixed.get("stand_options", {}))
    return take_sections(simulate(p, options, fixed["duration_s"]), fixed)


# --- the study --------------------------------------------------------------------------------

def study_setup(p: ParameterSet, quick: bool = False, duration: float | None = None,
                options: Options | None = None) -> tuple[ParameterSet, dict]:
    """The study's parameters (with ``quick``: :data:`QUICK_SETTINGS` where the user changed
    nothing) and the fixed dict handed to every point; bad combinations are refused, among
    them what the batched engine does not model."""
    options = study_options() if options is None else options
    if options["engine"] == "batched":
        from rig.lab_stand.batched import refuse_unmodelled
        refuse_unmodelled(p, options, fig4_parameters())
    if quick:
        mine = p.differences(fig4_parameters())
        p = p.updated({k: v for k, v in QUICK_SETTINGS.items() if k not in mine},
                      source="--quick: a smoke run of 11 k1 values, 10 s each")
    k1_values(p)  # a whole count and an ordered range
    ls.check_pendulum(stand_parameters(p.as_dict(), p["k1_min"]))
    d = duration or (QUICK["duration_s"] if quick else FIG4_DURATION_S)
    check_duration(d)
    if not p["t_transient"] < d:
        raise ParameterError(f"t_transient = {p['t_transient']:g} s must be shorter than the duration {d:g} s")
    return p, {**p.as_dict(), "duration_s": float(d), "stand_options": {n: options[n] for n in STAND_OPTIONS}}


def run_study(p: ParameterSet, fixed: dict, store: Path, progress="stderr", workers=None) -> SweepResult:
    """Both models over the k1 grid, resumable from the sweep store ``store``."""
    points = grid(model=list(MODELS), k1=k1_values(p))
    return run_sweep(partial(section_point, fixed), points, store, workers=workers, progress=progress, context=fixed)


def regimes(res: SweepResult, model: str, section: str, tol: float) -> dict:
    """Per model and section: k1, point counts, period measures and where the regime changes.

    The period of a k1 is ``repeat_lag`` (section points per period, 0 = irregular).
    """
    rows = [r for r in res.rows() if r["model"] == model and r["error"] is None]
    k1 = [r["k1"] for r in rows]
    lag = [r[f"{section}_repeat_lag"] for r in rows]
    lam = [map_multiplier(r[f"{section}_x_m"], tol) for r in rows]
    changes = [{"k1_from": k1[i - 1], "k1_to": k1[i], "period_from": lag[i - 1], "period_to": lag[i]}
               for i in range(1, len(rows)) if lag[i] != lag[i - 1]]
    irregular = [k for k, l in zip(k1, lag) if l == 0]
    periods = sorted(set(lag) - {0})
    run = longest_run([l == 0 for l in lag])
    return {
        "k1_n_m": k1, "n_points": [r[f"{section}_n_points"] for r in rows],
        "n_distinct": [r[f"{section}_n_distinct"] for r in rows], "repeat_lag": lag, "map_multiplier": lam,
        "flip_k1_n_m": [k for k, l in zip(k1, lam) if -1.05 <= l <= -0.9],
        "k1_count_by_period": {str(p): lag.count(p) for p in periods} | {"irregular": len(irregular)},
        "regime_changes": changes,
        "period_doublings_along_k1": [c for c in changes
                                      if c["period_from"] and c["period_to"] == 2 * c["period_from"]],
        "irregular_fraction": len(irregular) / len(rows) if rows else None,
        "irregular_k1_min_n_m": min(irregular) if irregular else None,
        "irregular_k1_max_n_m": max(irregular) if irregular else None,
        "longest_irregular_run_n_m": [k1[run[0]], k1[run[1]]] if run else None,
    }


def model_summary(res: SweepResult, model: str, tol: float) -> dict:
    """Both sections of one model, the paper's threshold and the failed points."""
    return {"paper_chaos_end_n_m": PAPER_CHAOS_END_N_M[model],
            **{s: regimes(res, model, s, tol) for s in SECTIONS},
            "failed_points": [{"k1": r["k1"], "error": r["error"]} for r in res.rows()
                              if r["model"] == model and r["error"] is not None]}


def study_summary(p: ParameterSet, fixed: dict, res: SweepResult, wall_s: float, quick: bool) -> dict:
    """The measured figures: set-up, per-model period measures and thresholds, cost."""
    k1 = k1_values(p)
    step = float(k1[1] - k1[0]) if k1.size > 1 else 0.0
    computed = [r["solve_wall_s"] for r, w in zip(res.results, res.wall_s) if r]
    return {
        "setup": setup_dict(p, fixed),
        "resolution": {"k1_count_per_model": int(k1.size), "k1_step_n_m": step, "paper_step_n_m": PAPER_STEP_N_M,
                       "paper_k1_count": 5001, "quick": quick},
        "models": {m: model_summary(res, m, p["distinct_tol"]) for m in MODELS},
        "cost": {"sweep_wall_s": wall_s, "points": len(res.points), "computed": res.computed,
                 "resumed": res.resumed, "points_per_s": res.computed / wall_s if wall_s > 0 else None,
                 "mean_solve_wall_s": float(np.mean(computed)) if computed else None},
        "sections": SECTIONS,
        "period_measure": ("n_distinct: section values that differ by more than distinct_tol; repeat_lag: "
                           "section points per period of the sequence (0 = no repetition within a third "
                           "of the record: chaotic, quasi-periodic or a longer period); map_multiplier: "
                           "slope of the return map from successive steps (-1: period doubling; flip_k1_n_m: "
                           "the k1 with -1.05 <= multiplier <= -0.9)"),
    }


def setup_dict(p: ParameterSet, fixed: dict) -> dict:
    """The study's set-up in the words of the paper's sec. 3."""
    return {"k1_range_n_m": [p["k1_min"], p["k1_max"]], "duration_s": fixed["duration_s"],
            "t_transient_s": p["t_transient"],
            "belt_speed_m_s": belt_speed_from_pulley(p["omega_p"], p["r_bp"]), "pulley_deg_s": p["omega_p"],
            "exciter_rad_s": p["omega_un"], "v_slip_m_s": p["v_slip"], "distinct_tol_m": p["distinct_tol"],
            "models": {"simplified": "model = simplified: belt speed prescribed",
                       "full": "model = full: DC motor with friction feedback (eq. 1)"}}


# --- outputs ----------------------------------------------------------------------------------

def _section_points(res: SweepResult, model: str, section: str) -> tuple[np.ndarray, np.ndarray]:
    """(k1, x) of every section point of one model, N/m and m."""
    pts = [(pt["k1"], x) for pt, r in zip(res.points, res.results) if r and pt["model"] == model
           for x in r[f"{section}_x_m"]]
    return tuple(np.array(pts).T) if pts else (np.zeros(0), np.zeros(0))


def section_table(res: SweepResult):
    """One row per section point: k1_n_m, model, section, poincare_x_m (m)."""
    import pyarrow as pa
    cols = {"k1_n_m": [], "model": [], "section": [], "poincare_x_m": []}
    for m in MODELS:
        for s in SECTIONS:
            k, x = _section_points(res, m, s)
            cols["k1_n_m"] += k.tolist()
            cols["model"] += [m] * k.size
            cols["section"] += [s] * k.size
            cols["poincare_x_m"] += x.tolist()
    return pa.table({"k1_n_m": pa.array(cols["k1_n_m"], pa.float64()), "model": pa.array(cols["model"], pa.string()),
                     "section": pa.array(cols["section"], pa.string()),
                     "poincare_x_m": pa.array(cols["poincare_x_m"], pa.float64())})


def plot(res: SweepResult, summary: dict):
    """The paper's kind of diagram (both models overlaid), the stick-to-slip section, and its
    period measure over k1 (distinct values, and where the return map's slope is near -1), as
    a matplotlib ``Figure``."""
    from rig.figures import new_figure

    fig, axs = new_figure(3, 1, width=10, height=10, sharex=True, height_ratios=[3, 3, 1.4])
    fig.set_layout_engine("constrained")
    axs = axs[:, 0]
    size = 0.8 if len(res.points) > 100 else 4.0
    for m in MODELS:  # red drawn over blue, as in the paper
        c, name = np.array(COLORS[m]) / 255, m
        end = summary["models"][name]["paper_chaos_end_n_m"]
        for ax, s in zip(axs, SECTIONS):
            k, x = _section_points(res, m, s)
            ax.scatter(k, 1e3 * x, s=size, color=c, alpha=0.7, lw=0, rasterized=True)
            ax.scatter([], [], s=12, color=c, label=f"{name} model")
            ax.axvline(end, color=c, ls="--", lw=1, label=f"paper: chaos ends at {end:g} N/m ({name})")
        reg = summary["models"][name]["slip"]
        axs[2].plot(reg["k1_n_m"], reg["n_distinct"], ".-", ms=3, lw=0.6, color=c, label=f"{name}: distinct values")
        axs[2].plot(reg["k1_n_m"], reg["n_points"], "-", lw=0.6, color=c, alpha=0.35,
                    label=f"{name}: slips recorded")
        flips = reg["flip_k1_n_m"]
        axs[2].plot(flips, np.full(len(flips), 0.8 if m == "full" else 0.65), "^", ms=4, color=c,
                    label=f"{name}: multiplier near -1 (period 2)")
        axs[2].axvline(end, color=c, ls="--", lw=1)
    st = summary["setup"]
    exciter = "off" if st["exciter_rad_s"] == 0 else f"{st['exciter_rad_s']:g} rad/s"
    axs[0].set_title(f"Fig. 4 set-up: belt {1e3 * st['belt_speed_m_s']:.1f} mm/s, exciter {exciter}, "
                     f"{st['duration_s']:g} s per point, first {st['t_transient_s']:g} s dropped, "
                     f"{summary['resolution']['k1_count_per_model']} k1 values per model"
                     f"{' (QUICK)' if summary['resolution']['quick'] else ''}", fontsize=10)
    axs[0].set_ylabel("$x_1$ where $\\ddot x_1$ crosses 0 from above (mm)")
    axs[1].set_ylabel(f"$x_1$ at slip onset, $V_{{rel}}$ = -{1e3 * st['v_slip_m_s']:g} mm/s (mm)")
    axs[2].set_yscale("log")
    axs[2].set_ylim(0.5, 300)  # headroom for the legend
    axs[2].set_ylabel(f"slip-onset values\ndistinct by > {1e6 * st['distinct_tol_m']:g} um [count]")
    axs[2].set_xlabel("$k_1$ (N/m)")
    lo, hi = st["k1_range_n_m"]
    pad = 0.02 * (hi - lo) or 0.05
    axs[2].set_xlim(lo - pad, hi + pad)  # a paper threshold outside the sweep stays off the plot
    for ax in axs:
        ax.legend(loc="upper right", fontsize=7, markerscale=1.5, ncol=2 if ax is not axs[2] else 3)
    return fig


#: Canvas sizes of the recording's charts (about their panels' pixels in a 1600 x 1000 window).
DIAGRAM = dict(width=1000.0, height=230.0)
DISTINCT = dict(width=420.0, height=140.0)


def _chart(k1_range, y_range, y_label: str, size: dict, log_y: bool = False):
    from rig import recording as rec_

    return rec_.Chart(tuple(k1_range), tuple(y_range), "k1 [N/m]", y_label, log_y=log_y, **size)


def blueprint():
    """The recording's layout: both sections as diagrams over k1 (N/m) and x1 (mm), the
    count of distinct section values over k1, the set-up."""
    import rerun.blueprint as rrb

    diagram, distinct = _chart((0, 1), (0, 1), "", DIAGRAM), _chart((0, 1), (1, 10), "", DISTINCT, True)
    return rrb.Blueprint(rrb.Horizontal(
        rrb.Vertical(diagram.view("/diagram/poincare", "paper's section: x1 [mm] over k1 [N/m] "
                                  "(blue: simplified model, red: full model)"),
                     diagram.view("/diagram/slip", "slip-onset section: x1 [mm] over k1 [N/m]"),
                     rrb.Horizontal(*[distinct.view(f"/distinct/{s}", f"distinct {s} values over k1 [N/m]")
                                      for s in SECTIONS]),
                     row_shares=[3, 3, 2]),
        rrb.TextDocumentView(origin="/setup", name="set-up and findings"), column_shares=[3, 1]),
        collapse_panels=True)


def record(res: SweepResult, summary: dict, rec, setup_md: str) -> None:
    """Log the study into the recording stream ``rec``: both sections as diagrams (k1 in N/m
    across, x1 in mm up, a marker per section point), the count of distinct section values
    over k1, the paper's chaos ends as vertical lines, the set-up."""
    from rig import recording as rec_

    k1 = np.array([pt["k1"] for pt in res.points])
    k1_range = rec_.padded(k1.min(), k1.max(), 0.02)
    for s in SECTIONS:
        xs = np.concatenate([1e3 * _section_points(res, m, s)[1] for m in MODELS])
        c = _chart(k1_range, rec_.padded(*(xs.min(), xs.max()) if len(xs) else (0.0, 1.0)), "x1 [mm]", DIAGRAM)
        counts = [np.array(summary["models"][m][s]["n_distinct"], float) for m in MODELS]
        top = max([float(v.max()) for v in counts if len(v)] + [2.0])
        d = _chart(k1_range, (0.8, 10 ** math.ceil(math.log10(top + 1))), "distinct values", DISTINCT, True)
        c.log_axes(rec, f"/diagram/{s}")
        d.log_axes(rec, f"/distinct/{s}")
        entries = []
        for m, n in zip(MODELS, counts):
            k, x = _section_points(res, m, s)
            c.log_points(rec, f"/diagram/{s}/{m}", k, 1e3 * x, COLORS[m], 1.5)
            end = summary["models"][m]["paper_chaos_end_n_m"]
            if k1_range[0] <= end <= k1_range[1]:
                c.log_line(rec, f"/diagram/{s}/paper_end_{m}", [end, end], c.y_range, COLORS[m], 1.0)
            entries.append((f"{m} model" + (f"; line: paper's chaos end {end:g} N/m"
                                            if k1_range[0] <= end <= k1_range[1] else ""), COLORS[m]))
            reg = summary["models"][m][s]
            d.log_line(rec, f"/distinct/{s}/{m}", np.array(reg["k1_n_m"], float), n, COLORS[m], 1.5)
            d.log_points(rec, f"/distinct/{s}/{m}/points", np.array(reg["k1_n_m"], float), n, COLORS[m], 2.0)
        c.log_legend(rec, f"/diagram/{s}/legend", entries)
    rec_.log_markdown(rec, "/setup", setup_md)


def setup_markdown(summary: dict) -> str:
    """The set-up and the measured thresholds as markdown (for the recording)."""
    st, rows = summary["setup"], []
    for name, ms in summary["models"].items():
        for s in SECTIONS:
            reg = ms[s]
            end = reg["irregular_k1_max_n_m"]
            run = reg["longest_irregular_run_n_m"]
            rows.append(f"| {name} | {s} | {reg['irregular_fraction']:.2f} | "
                        f"{'none' if run is None else f'{run[0]:.3f}-{run[1]:.3f}'} | "
                        f"{'none' if end is None else f'{end:.3f}'} | {ms['paper_chaos_end_n_m']:g} | "
                        f"{len(reg['flip_k1_n_m'])} |")
    return (f"# Fig. 4: bifurcation over k1\n\nbelt {1e3 * st['belt_speed_m_s']:.2f} mm/s "
            f"(pulley {st['pulley_deg_s']:g} deg/s), exciter {st['exciter_rad_s']:g} rad/s, "
            f"{st['duration_s']:g} s per point, first {st['t_transient_s']:g} s dropped.\n\n"
            + "\n".join(f"- **{s}**: {d}" for s, d in SECTIONS.items()) +
            f"\n\nk1 {st['k1_range_n_m'][0]:g}-{st['k1_range_n_m'][1]:g} N/m, "
            f"{summary['resolution']['k1_count_per_model']} values per model "
            f"(paper: 5001){' - QUICK mode' if summary['resolution']['quick'] else ''}.\n\n"
            "| model | section | irregular fraction | longest irregular k1 run (N/m) | last irregular k1 (N/m) | "
            "paper: chaos ends | k1 with multiplier near -1 |\n| --- | --- | --- | --- | --- | --- | --- |\n"
            + "\n".join(rows) +
            "\n\nBelt speed and exciter are not given by the paper for this study: chosen after an "
            "exploration (docs/findings_bifurcation.md). Irregular = no repetition within a third "
            "of the record (chaotic, quasi-periodic, or a period longer than the window).")


class _RequestProgress:
    """Sweep progress into an experiment's ``progress(fraction, message)``, every few seconds."""

    def __init__(self, report, every_s: float = 2.0):
        self.report, self.every_s, self._last = report, every_s, -math.inf

    def __call__(self, state) -> None:
        now = time.monotonic()
        if now - self._last >= self.every_s or state.done == state.total:
            self._last = now
            self.report(0.95 * state.fraction, f"fig4: {state}")


def bifurcation_study(req: RunRequest) -> StudyResult:
    """The ``fig4-bifurcation`` experiment: both models over the k1 grid, measured."""
    p, fixed = study_setup(req.params, req.quick, req.duration, req.options)
    engine = req.options["engine"]
    version = STORE_VERSION
    if engine == "batched":
        from rig.lab_stand import batched
        version = batched.STORE_VERSION
    with study_store(req.cache, f"fig4-bifurcation-{engine}", fixed, version) as ck:
        req.progress(0.0, f"fig4: {2 * int(p['k1_count'])} simulations of {fixed['duration_s']:g} s on the "
                          f"{engine} engine (checkpoint {ck.name})")
        t0 = time.perf_counter()
        if engine == "batched":
            res = batched.run_study(p, fixed, ck, progress=_RequestProgress(req.progress))
            wall = time.perf_counter() - t0
            req.progress(0.95, "fig4: re-running sampled points on the Exudyn rig (engine check)")
            with study_store(req.cache, "fig4-bifurcation-engine-check", fixed, batched.STORE_VERSION) as check_ck:
                check = batched.engine_check(p, fixed, check_ck)
        else:
            res = run_study(p, fixed, ck, progress=_RequestProgress(req.progress))
            wall = time.perf_counter() - t0
    measured = study_summary(p, fixed, res, wall, req.quick)
    measured["engine"] = engine
    if engine == "batched":
        measured["engine_check"] = check
    req.progress(1.0, "fig4: done")
    kept = (f"checkpoint {ck} is kept: the same command re-uses it; delete it to recompute"
            if req.cache is not None else "no cache folder: the points were not kept")
    return StudyResult("fig4-bifurcation", EXPERIMENT.title, p, req.options, measured,
                       tables={"bifurcation": section_table(res), "sweep": res.to_arrow()},
                       figures={"bifurcation": lambda: plot(res, measured)},
                       record=lambda rec: record(res, measured, rec, setup_markdown(measured)),
                       blueprint=blueprint, notes=[kept])


EXPERIMENT = Experiment(
    "fig4-bifurcation", "Fig. 4: bifurcation diagrams over k1 = 83-88 N/m, simplified vs full model",
    "lab-stand", bifurcation_study, fig4_parameters, study_options, default_duration=FIG4_DURATION_S, wall_s=300.0,
    min_sample_rate=MIN_SAMPLE_RATE, min_sample_rate_why=MIN_SAMPLE_RATE_WHY)
