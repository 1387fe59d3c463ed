"""Fig. 4 of the lab-stand paper: the motion over k1, simplified and full model, classified by
measures.

Paper (sec. 3): k1 from 83 to 88 N/m in steps of 0.001, 40 s each, the first 15 s dropped;
a Poincaré point is the block displacement x1 whenever the block's acceleration crosses zero
from above; the simplified model (belt speed prescribed, blue) and the full model (DC motor
with friction feedback, red) overlaid. The chaotic regions end at k1 = 84.55 (full) and
85.7 N/m (simplified).

Here each (model, k1) point is classified by the measures of ``models.motion_classes``
(docs/chaos_and_periodic_orbits.md): its slip-onset section (x1 where V_rel falls through
-v_slip, one point per stick-slip cycle) repeats with a period p (settled to 1 um), or its
largest Lyapunov exponent is clearly positive on a stationary record of ``chaos_record`` s
(chaotic), near 0 (quasi-periodic), the motion stops (steady), or none of these within the
run's ``--duration`` (transient, undecided); a run that diverged is failed. The transient is
what comes before the section settles (a stated test, no fixed 15 s); a point stops once
decided. Chaos called here is chaos within the run: transient chaos longer than it is not
excluded (the caveat of every summary).

The engines (option ``engine``): ``batched`` classifies chunks of k1 at once in a compiled
loop on the rig's equations (``rig.lab_stand.batched``; ``equations = truncated`` for the
paper's truncated ones), checked against the rig at sampled k1; ``exudyn`` classifies every
point from a nominal and a shadow run of the rig (``rig.lab_stand.fig4_rig``). The sweep runs
through ``rig.sweep``, keeps its checkpoint in the request's cache folder and resumes after
Ctrl-C. The periodic orbits and their bifurcations over the same diagram are the experiment
``fig4-orbits`` (``rig.lab_stand.fig4_orbits``).
"""
from __future__ import annotations

import math
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from models import lab_stand as ls
from models.drive_programs import belt_speed_from_pulley
from models.motion_classes import KINDS, ClassifySettings
from models.options import Option, Options
from models.parameters import Parameter, ParameterError, ParameterSet
from rig.lab_stand import fig4_views as views
from rig.lab_stand.cases import MIN_SAMPLE_RATE, MIN_SAMPLE_RATE_WHY
from rig.lab_stand.fig4_points import MODELS, k1_values, stand_parameters
from rig.run import RunFailed
from rig.signals import longest_run
from rig.study import Experiment, RunRequest, StudyResult, check_duration
from rig.sweep import SweepResult, grid, run_sweep
from rig.sweep_store import study_store

PAPER_CHAOS_END_N_M = {"simplified": 85.7, "full": 84.55}
PAPER_STEP_N_M = 0.001
#: The longest a point runs (s): the classifier's time limit (``--duration``).
FIG4_DURATION_S = 240.0
QUICK_DURATION_S = 30.0
QUICK_SETTINGS = {"k1_count": 5, "chaos_record": 20.0, "check_per_model": 1}
#: The version of a stored point (``fig4_rig.section_point``), part of its store's key (rig.sweep_store).
STORE_VERSION = 3
TRANSIENT_CHAOS = ("chaotic = a clearly positive exponent on a stationary record of at least chaos_record s within "
                   "the run; transient chaos longer than that is not excluded (on the exact equations the full model "
                   "at 85.0 N/m is chaotic for about 900 s before it settles to period 5: "
                   "docs/chaos_and_periodic_orbits.md)")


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
    cs = ClassifySettings()
    params = [replace(p, value=chosen[p.name][0], source=chosen[p.name][1]) if p.name in chosen else p
              for p in (table1.parameter(k) for k in table1) if p.name != "k1"]
    params += [
        Parameter("k1_min", 83.0, "N/m", "sec. 3 (Table 1 has k1 = 367 N/m: a known inconsistency)", 0.0,
                  math.inf, description="first k1 of the sweep"),
        Parameter("k1_max", 88.0, "N/m", "sec. 3", 0.0, math.inf, description="last k1 of the sweep"),
        Parameter("k1_count", 201.0, "-", "chosen: minutes on 2 cores (batched engine); the paper: 5001 (step "
                  "0.001)", 1.0, 100001.0, description="k1 values per model (integer)", whole=True),
        Parameter("v_slip", 0.02, "m/s", "chosen: slip onset when V_rel falls below -20 mm/s (slips reach "
                  "-150 mm/s, creep is ~ -1 mm/s)", 0.0, 1.0, low_open=True,
                  description="threshold of the slip-onset section"),
        Parameter("section_tol", cs.tol_m, "m", "chosen: about the lasers' repeatability (0.8 um, sec. 4)",
                  0.0, 1e-3, low_open=True, description="a section repeats where its values agree to this"),
        Parameter("chaos_record", cs.chaos_record_s, "s", "chosen: longer than every transient seen in the scans "
                  "(docs/chaos_and_periodic_orbits.md)", 10.0, 3600.0,
                  description="least stationary record on which chaos is called"),
        Parameter("check_per_model", 3.0, "-", "chosen: k1 per model re-run on the Exudyn rig (engine = batched)",
                  0.0, 50.0, description="rig check points per model (integer)", whole=True),
    ]
    return ParameterSet("MachineDrivenChain_Fig4", params, note=table1.note)


#: The engine that integrates the points (option ``engine``).
ENGINE = Option("engine", ("exudyn", "batched"), "exudyn",
                "exudyn: every (model, k1) classified from a nominal and a shadow run of the Exudyn stand; "
                "batched: chunks of k1 classified in one compiled loop (numba) on the same equations, checked "
                "against the rig on sampled points (rig.lab_stand.batched)")
EQUATIONS = Option("equations", ("exact", "truncated"), "exact",
                   "exact: the equations the Exudyn rig solves; truncated: the paper's reduced equations (7a)-(7c) "
                   "truncated in the geometry (batched engine only)")
MODEL_CHOICE = Option("models", ("both", "simplified", "full"), "both", "the models swept")
START = Option("start", ("rig", "rest"), "rig",
               "rig: every point starts where the rig starts (the truncated equations' rest state, a few um off the "
               "exact one: the Table 2 cases' start); rest: from the exact equations' rest state")
STAND_OPTIONS = ("noise", "belt", "frame", "friction")   # the stand's options the study passes on (its model is swept)


def study_options() -> Options:
    """The study's options: engine, equations, models, start and the stand's own choices."""
    stand = ls.lab_stand_options()
    own = [ENGINE, EQUATIONS, MODEL_CHOICE, START]
    return Options("fig4-bifurcation", own + [stand.option(n) for n in STAND_OPTIONS])


def swept_models(options: Options) -> tuple[str, ...]:
    """The models the option ``models`` names."""
    return MODELS if options["models"] == "both" else (options["models"],)


# --- the study --------------------------------------------------------------------------------

def study_setup(p: ParameterSet, quick: bool = False, duration: float | None = None,
                options: Options | None = None) -> tuple[ParameterSet, dict]:
    """The study's parameters (with ``quick``: :data:`QUICK_SETTINGS` where the user changed
    nothing) and the fixed dict handed to every point; bad combinations are refused, among
    them what an engine does not model."""
    options = study_options() if options is None else options
    if options["engine"] == "batched":
        from rig.lab_stand.batched import refuse_unmodelled
        refuse_unmodelled(p, options, fig4_parameters())
    else:
        if options["equations"] != "exact":
            raise ParameterError(f"option 'equations' = '{options['equations']}' needs engine = batched: the "
                                 "Exudyn rig solves the exact equations")
        if options["frame"] != "rigid":
            raise ParameterError("option 'frame' = 'compliant' is not classified by the Fig. 4 study: its Exudyn "
                                 "engine restarts the rig from the stand's state, which holds no frame; use frame = "
                                 "rigid, or the experiment frame-mode-sweep for the frame")
    if quick:
        mine = p.differences(fig4_parameters())
        p = p.updated({k: v for k, v in QUICK_SETTINGS.items() if k not in mine},
                      source=f"--quick: a smoke run of {QUICK_SETTINGS['k1_count']} k1 values")
    k1_values(p)  # a whole count and an ordered range
    ls.check_pendulum(stand_parameters(p.as_dict(), p["k1_min"]))
    check_step(p)
    d = duration or (QUICK_DURATION_S if quick else FIG4_DURATION_S)
    check_duration(d)
    if not p["chaos_record"] < d:
        raise ParameterError(f"chaos_record = {p['chaos_record']:g} s must be shorter than the duration {d:g} s "
                             "(the longest a point runs)")
    return p, {**p.as_dict(), "duration_s": float(d), "equations": options["equations"],
               "start": options["start"], "stand_options": {n: options[n] for n in STAND_OPTIONS}}


def refuse_all_failed(res: SweepResult) -> None:
    """Stop with the first point's error where every point failed: a diagram of nothing is not
    a result (the checkpoint keeps them; a failed point among others is listed, as it is)."""
    failed = [r is None or r.get("kind") == "failed" for r in res.results]
    if res.points and all(failed):
        first = next((e for e in res.errors if e), None) or next(
            (r.get("note") or r.get("error") for r in res.results if r), "no point was reached")
        raise RunFailed(f"fig4: all {len(res.points)} points failed; the first ({res.points[0]}): {first}")


def check_step(p: ParameterSet) -> None:
    """Refuse, before any point runs, a step ``h`` the rig's step check refuses at either end
    of the k1 range in either model (a step that fails there would fail every point)."""
    from rig.lab_stand import rig as stand
    from rig.simulate import checked_step

    for model in MODELS:
        for k1 in (p["k1_min"], p["k1_max"]):
            checked_step(stand, stand_parameters(p.as_dict(), k1), ls.lab_stand_options(model=model))


def run_study(p: ParameterSet, fixed: dict, store: Path, models, progress="stderr", workers=None) -> SweepResult:
    """The ``models`` over the k1 grid on the Exudyn engine, resumable from the sweep store ``store``."""
    from functools import partial

    from rig.lab_stand import fig4_rig

    points = grid(model=list(models), k1=k1_values(p))
    return run_sweep(partial(fig4_rig.section_point, fixed), points, store, workers=workers, progress=progress,
                     context=fixed)


def _label(kind: str, period: int) -> str:
    return f"period {period}" if kind == "period" else kind


def runs_of(k1, labels, label: str) -> list[list[float]]:
    """The unbroken runs [first, last] of k1 (N/m) whose label is ``label``."""
    out, start = [], None
    for i, lab in enumerate(labels):
        if lab == label and start is None:
            start = i
        if start is not None and (lab != label or i == len(labels) - 1):
            end = i if lab == label else i - 1
            out.append([k1[start], k1[end]])
            start = None
    return out


def regimes(res: SweepResult, model: str) -> dict:
    """One model's classes over k1: per k1 the class, period, exponent and its standard error
    and spread (1/s), settle and decision times (s), the belt's mean speed (m/s); the counts by
    class; the chaotic bands, the edges of chaos (each with the grid step as its bracket) and
    the period doublings between neighbouring k1."""
    rows = [r for r in res.rows() if r["model"] == model and r["error"] is None]
    k1 = [r["k1"] for r in rows]
    labels = [_label(r["kind"], r["period"]) for r in rows]
    chaotic = [lab == "chaotic" for lab in labels]
    run = longest_run(chaotic)
    periods = [r["period"] if r["kind"] == "period" else 0 for r in rows]
    doublings = [{"k1_from": k1[i - 1], "k1_to": k1[i], "period_from": periods[i - 1], "period_to": periods[i]}
                 for i in range(1, len(rows)) if periods[i - 1] and periods[i] == 2 * periods[i - 1]]
    ends = [{"k1_chaotic": k1[i], "k1_next": k1[i + 1], "class_next": labels[i + 1]}
            for i in range(len(rows) - 1) if chaotic[i] and not chaotic[i + 1]]
    starts = [{"k1_before": k1[i - 1], "class_before": labels[i - 1], "k1_chaotic": k1[i]}
              for i in range(1, len(rows)) if chaotic[i] and not chaotic[i - 1]]
    order = [f"period {q}" for q in sorted({r["period"] for r in rows if r["kind"] == "period"})]
    order += [k for k in KINDS if k != "period"]
    return {
        "k1_n_m": k1, "class": labels, "kind": [r["kind"] for r in rows], "period": [r["period"] for r in rows],
        "exponent_1_s": [r["exponent"] for r in rows], "exponent_se_1_s": [r["exponent_se"] for r in rows],
        "exponent_spread_1_s": [r["spread"] for r in rows], "settle_s": [r["settle_s"] for r in rows],
        "decided_s": [r["t_end_s"] for r in rows], "n_slips": [r["n_slips"] for r in rows],
        "mean_belt_m_s": [r["mean_belt_m_s"] for r in rows],
        "count_by_class": {lab: labels.count(lab) for lab in order if labels.count(lab)},
        "chaotic_fraction": sum(chaotic) / len(rows) if rows else None,
        "chaotic_bands_n_m": runs_of(k1, labels, "chaotic"),
        "longest_chaotic_band_n_m": [k1[run[0]], k1[run[1]]] if run else None,
        "chaos_k1_min_n_m": min((k for k, c in zip(k1, chaotic) if c), default=None),
        "chaos_k1_max_n_m": max((k for k, c in zip(k1, chaotic) if c), default=None),
        "chaos_ends": ends, "chaos_starts": starts, "period_doublings_along_k1": doublings,
    }


def model_summary(res: SweepResult, model: str) -> dict:
    """One model's classes, the paper's threshold and the failed points."""
    return {"paper_chaos_end_n_m": PAPER_CHAOS_END_N_M[model], **regimes(res, model),
            "failed_points": [{"k1": r["k1"], "error": r["error"] or r.get("note")} for r in res.rows()
                              if r["model"] == model and (r["error"] is not None or r.get("kind") == "failed")]}


def study_summary(p: ParameterSet, fixed: dict, res: SweepResult, wall_s: float, quick: bool, models) -> dict:
    """The measured figures: set-up, the classifier, per-model classes and thresholds, cost."""
    k1 = k1_values(p)
    step = float(k1[1] - k1[0]) if k1.size > 1 else 0.0
    computed = [r["solve_wall_s"] for r in res.results if r]
    decided = [r["t_end_s"] for r in res.results if r]
    from rig.lab_stand.fig4_points import settings
    st = settings(fixed)
    return {
        "setup": setup_dict(p, fixed),
        "resolution": {"k1_count_per_model": int(k1.size), "k1_step_n_m": step, "paper_step_n_m": PAPER_STEP_N_M,
                       "paper_k1_count": 5001, "quick": quick},
        "classifier": {"window_s": st.window_s, "renormalise_s": st.renormalise_s, "d0": st.d0,
                       "section_tol_m": st.classify.tol_m, "max_period": st.classify.max_period,
                       "chaos_record_s": st.classify.chaos_record_s, "t_max_s": st.classify.t_max_s,
                       "lambda_floor_1_s": st.classify.lambda_floor, "z": st.classify.z,
                       "section": "slip onset: x1 where V_rel falls through -v_slip",
                       "transient_chaos_caveat": TRANSIENT_CHAOS},
        "models": {m: model_summary(res, m) for m in models},
        "cost": {"sweep_wall_s": wall_s, "points": len(res.points), "computed": res.computed,
                 "resumed": res.resumed, "points_per_s": res.computed / wall_s if wall_s > 0 else None,
                 "mean_solve_wall_s": float(np.mean(computed)) if computed else None,
                 "mean_simulated_s": float(np.mean(decided)) if decided else None},
    }


def setup_dict(p: ParameterSet, fixed: dict) -> dict:
    """The study's set-up in the words of the paper's sec. 3."""
    return {"k1_range_n_m": [p["k1_min"], p["k1_max"]], "duration_s": fixed["duration_s"],
            "equations": fixed["equations"], "start": fixed["start"],
            "belt_speed_m_s": belt_speed_from_pulley(p["omega_p"], p["r_bp"]), "pulley_deg_s": p["omega_p"],
            "exciter_rad_s": p["omega_un"], "v_slip_m_s": p["v_slip"],
            "models": {"simplified": "model = simplified: belt speed prescribed",
                       "full": "model = full: DC motor with friction feedback (eq. 1)"}}


class _RequestProgress:
    """Sweep progress into an experiment's ``progress(fraction, message)``, every few seconds."""

    def __init__(self, report, every_s: float = 2.0):
        self.report, self.every_s, self._last = report, every_s, -math.inf

    def __call__(self, state) -> None:
        now = time.monotonic()
        if now - self._last >= self.every_s or state.done == state.total:
            self._last = now
            self.report(0.9 * state.fraction, f"fig4: {state}")


def bifurcation_study(req: RunRequest) -> StudyResult:
    """The ``fig4-bifurcation`` experiment: the models over the k1 grid, classified."""
    p, fixed = study_setup(req.params, req.quick, req.duration, req.options)
    engine, models = req.options["engine"], swept_models(req.options)
    from rig.lab_stand import batched
    version = batched.STORE_VERSION if engine == "batched" else STORE_VERSION
    with study_store(req.cache, f"fig4-bifurcation-{engine}", {**fixed, "models": models}, version) as ck:
        req.progress(0.0, f"fig4: {len(models) * int(p['k1_count'])} points of at most {fixed['duration_s']:g} s "
                          f"on the {engine} engine (checkpoint {ck.name})")
        t0 = time.perf_counter()
        if engine == "batched":
            res = batched.run_study(p, fixed, ck, models, progress=_RequestProgress(req.progress))
        else:
            res = run_study(p, fixed, ck, models, progress=_RequestProgress(req.progress))
        wall = time.perf_counter() - t0
    refuse_all_failed(res)
    measured = study_summary(p, fixed, res, wall, req.quick, models)
    measured["engine"] = engine
    if engine == "batched":
        req.progress(0.9, "fig4: the sampled points on the Exudyn rig (engine check)")
        with study_store(req.cache, "fig4-bifurcation-engine-check", fixed, batched.STORE_VERSION) as check_ck:
            measured["engine_check"] = batched.engine_check(p, fixed, res, check_ck, models,
                                                            int(p["check_per_model"]))
    req.progress(1.0, "fig4: done")
    kept = (f"checkpoint {ck} is kept: the same command re-uses it; delete it to recompute"
            if req.cache is not None else "no cache folder: the points were not kept")
    return StudyResult("fig4-bifurcation", EXPERIMENT.title, p, req.options, measured,
                       tables={"bifurcation": views.section_table(res, models), "classes": views.class_table(res),
                               "sweep": res.to_arrow()},
                       figures={"bifurcation": lambda: views.plot(res, measured)},
                       record=lambda rec: views.record(res, measured, rec),
                       blueprint=lambda: views.blueprint(models), notes=[kept, TRANSIENT_CHAOS])


EXPERIMENT = Experiment(
    "fig4-bifurcation", "Fig. 4: the motion over k1 = 83-88 N/m, simplified vs full model, classified by measures",
    "lab-stand", bifurcation_study, fig4_parameters, study_options, default_duration=FIG4_DURATION_S, wall_s=900.0,
    min_duration=20.0, min_duration_why="a period needs 7 slip onsets and two 10 s exponent windows after them",
    min_sample_rate=MIN_SAMPLE_RATE, min_sample_rate_why=MIN_SAMPLE_RATE_WHY)
