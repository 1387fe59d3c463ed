"""``fig4-orbits``: the periodic orbits of Fig. 4 (exact equations), continued in k1, with their
folds, period doublings and tori, drawn over the brute-force diagram.

Per model, the orbit the run from the rig's start settles on at each seed k1 (``seed_k1_*``,
``seed2_k1_*``, after ``settle`` s) is found by shooting on the slip-onset section and continued both ways
in k1 (``models.lab_stand_orbits``: pseudo-arclength, stability from the Floquet
multipliers); at each period doubling the doubled branch is started and continued in turn,
up to ``max_period`` slips per period. The located bifurcations (to 1e-6 N/m in k1 on the
discrete flow of the rig's RK4 step) are the measured thresholds; the brute-force diagram
beneath is the ``fig4-bifurcation`` study on the batched engine (``k1_count`` k1, classified),
so a branch can be read against the classes the runs give.
"""
from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np

from models import lab_stand as ls
from models import lab_stand_batched as kb
from models.continuation import ContinuationError
from models.lab_stand_orbits import StandOrbits, cascade
from models.options import Options
from models.parameters import Parameter, ParameterError, ParameterSet
from rig.lab_stand import bifurcation as fig4
from rig.lab_stand import fig4_views
from rig.lab_stand.experiments import ORBITS_TITLE
from rig.lab_stand.fig4_points import stand_parameters
from rig.study import RunRequest, StudyResult
from rig.sweep_store import study_store

NAME = "fig4-orbits"
#: Per model the k1 (N/m) of the runs whose settled period-1 orbits start the branches.
SEEDS = {"simplified": ((86.6, "chosen: the simplified model settles to period 1 there (test_lab_stand_orbits.py)"),
                        (83.3, "chosen: period 1 in the brute-force diagram, off the first seed's branch")),
         "full": ((84.3, "chosen: the full model settles to period 1 there from the rig's start (the study's test)"),
                  (86.5, "chosen: period 1 in the brute-force diagram (85.9-87.2 N/m), off the first seed's branch"))}
QUICK = {"branch_points": 8.0, "max_period": 2.0, "k1_count": 21.0, "seed2_k1_simplified": 0.0, "seed2_k1_full": 0.0}
#: Marker of each bifurcation kind in the figure.
MARKERS = {"fold": "s", "period doubling": "^", "torus": "D"}


def orbit_parameters() -> ParameterSet:
    """The Fig. 4 set-up (``fig4-bifurcation``'s parameters: the brute-force diagram) and the
    continuation's controls."""
    base = fig4.fig4_parameters()
    params = [base.parameter(k) for k in base if k != "check_per_model"]
    params = [replace(q, value=101.0, source="chosen: the brute-force diagram beneath the branches")
              if q.name == "k1_count" else q for q in params]
    for m, seeds in SEEDS.items():
        params += [Parameter(_seed(m, i), v, "N/m", why, 0.0, math.inf,
                             description=f"k1 of the {m} model's seed orbit {i + 1}" + (" (0: none)" if i else ""))
                   for i, (v, why) in enumerate(seeds)]
    params += [
        Parameter("settle", 130.0, "s", "chosen: both seeds have settled to 1 um by then", 5.0, 3600.0,
                  description="run from the rig's start to the first orbit's guess"),
        Parameter("branch_points", 150.0, "-", "chosen: covers 83-88 N/m at the step sizes taken", 2.0, 5000.0,
                  description="solutions per branch (integer)", whole=True),
        Parameter("max_period", 8.0, "-", "chosen: doubled branches up to 8 slips per period", 1.0, 64.0,
                  description="longest period continued (slip onsets per period, integer)", whole=True),
    ]
    return ParameterSet("MachineDrivenChain_Fig4_orbits", params, note=base.note)


def _seed(model: str, i: int) -> str:
    return f"seed_k1_{model}" if i == 0 else f"seed{i + 1}_k1_{model}"


def seeds(p: ParameterSet, model: str) -> list[float]:
    """The model's seed k1 (N/m) that are set (a later seed of 0 is none)."""
    return [p[_seed(model, i)] for i in range(len(SEEDS[model])) if i == 0 or p[_seed(model, i)] > 0.0]


def orbit_options() -> Options:
    """The models whose orbits are continued."""
    return Options(NAME, [fig4.MODEL_CHOICE])


def _orbits(p: ParameterSet, model: str, k1: float) -> tuple[StandOrbits, np.ndarray, ParameterSet]:
    options = ls.lab_stand_options(model=model)
    q = stand_parameters(p.as_dict(), k1)
    programs = ls.default_programs(q, options)
    c = np.array(ls.rate_constants(q, options, "exact"))
    return StandOrbits(c, programs.belt(0.0), q["h"], p["v_slip"]), ls.static_state(q, options, programs), q


def section_points(orbits: StandOrbits, u, k1: float) -> np.ndarray:
    """The slip onsets x1 (m) of the orbit ``u`` = (x0, T) at ``k1`` over one period: its
    points on the brute-force diagram."""
    c = orbits.constants.copy()
    c[kb.RATE_CONSTANTS.index("k1")] = k1
    T = float(u[-1])
    traj = kb.trajectories(c[None], orbits.full_state(u[:-1])[None], [orbits.v_prog], [0.0], orbits.h,
                           1.0 / orbits.h, T + 2 * orbits.h)[0]
    rel = traj[:, orbits.idx] @ orbits.a - orbits.b
    k = np.flatnonzero((rel[:-1] > 0) & (rel[1:] <= 0))
    q = rel[k] / (rel[k] - rel[k + 1])
    x = traj[k, 0] + q * (traj[k + 1, 0] - traj[k, 0])
    return x if x.size else np.array([u[0]])


def continue_model(p: ParameterSet, model: str) -> dict:
    """The branches of one model: from each seed both ways, each doubling's branch in turn."""
    branches, failed = [], []
    for k1 in seeds(p, model):
        orbits, s0, _q = _orbits(p, model, k1)
        cont = orbits.continuation()
        try:
            guess = orbits.guess(s0, k1, 1, p["settle"])
        except ValueError as e:
            failed.append({"period": 1, "k1_n_m": k1, "error": str(e)})
            continue
        for direction in (-1.0, 1.0):
            try:
                first = cont.start(guess, k1, direction=direction)
            except ContinuationError as e:
                failed.append({"period": 1, "k1_n_m": k1, "error": str(e)})
                continue
            found, bad = cascade(orbits, first, int(p["branch_points"]), (p["k1_min"], p["k1_max"]),
                                 int(p["max_period"]))
            branches += [_branch(orbits, period, direction, br, k1) for period, br in found]
            failed += bad
    return {"seed_k1_n_m": seeds(p, model), "branches": branches, "failed_starts": failed}


def _branch(orbits: StandOrbits, period: int, direction: float, br, seed: float) -> dict:
    sols = br.solutions
    return {"period": period, "seed_k1_n_m": seed, "direction": "down" if direction < 0 else "up",
            "k1_n_m": [float(s.lam) for s in sols], "period_s": [float(s.u[-1]) for s in sols],
            "stable": [s.unstable == 0 for s in sols],
            "max_abs_multiplier": [float(np.max(np.abs(s.multipliers))) for s in sols],
            "slip_x_m": [section_points(orbits, s.u, s.lam).tolist() for s in sols],
            "events": [{"kind": e.kind, "k1_n_m": float(e.solution.lam), "located": e.located,
                        "bracket_n_m": [float(v) for v in e.bracket], "period": period,
                        "x1_m": float(e.solution.u[0]),
                        "multipliers": [[float(m.real), float(m.imag)] for m in e.solution.multipliers
                                        if abs(m) > 0.5]} for e in br.events],
            "stopped": br.stopped}


def bifurcations(model: dict) -> list[dict]:
    """Every located bifurcation of a model's branches, in k1 order; the same point reached
    from both directions (within 1e-5 N/m) once."""
    out: list[dict] = []
    for e in sorted((e for b in model["branches"] for e in b["events"]), key=lambda e: e["k1_n_m"]):
        if not any(o["kind"] == e["kind"] and o["period"] == e["period"] and abs(o["k1_n_m"] - e["k1_n_m"]) < 1e-5
                   for o in out):
            out.append(e)
    return out


def stable_intervals(model: dict) -> dict:
    """Per period the k1 intervals (N/m) where a branch of it is stable."""
    out: dict = {}
    for b in model["branches"]:
        k, st = b["k1_n_m"], b["stable"]
        for i in range(len(k) - 1):
            if st[i] and st[i + 1]:
                lo, hi = sorted((k[i], k[i + 1]))
                out.setdefault(str(b["period"]), []).append([lo, hi])
    return {p: _merge(iv) for p, iv in out.items()}


def _merge(intervals):
    merged: list = []
    for lo, hi in sorted(intervals):
        if merged and lo <= merged[-1][1] + 1e-9:
            merged[-1][1] = max(merged[-1][1], hi)
        else:
            merged.append([lo, hi])
    return merged


def orbits_study(req: RunRequest) -> StudyResult:
    """The ``fig4-orbits`` experiment (module docstring)."""
    p = req.params
    if req.quick:
        mine = p.differences(orbit_parameters())
        p = p.updated({k: v for k, v in QUICK.items() if k not in mine}, source="--quick: short branches")
    models = fig4.swept_models(req.options)
    for m in models:
        for i in range(len(SEEDS[m])):
            name = _seed(m, i)
            if (i == 0 or p[name] > 0.0) and not p["k1_min"] <= p[name] <= p["k1_max"]:
                raise ParameterError(f"{name} = {p[name]:g} N/m must lie in k1_min-k1_max = "
                                     f"{p['k1_min']:g}-{p['k1_max']:g} N/m" + (" (or be 0: none)" if i else ""))
    fig4_p = fig4.fig4_parameters().updated({k: p[k] for k in p if k in fig4.fig4_parameters()}, check_per_model=0)
    opts = fig4.study_options().updated(engine="batched", models=req.options["models"])
    bp, fixed = fig4.study_setup(fig4_p, req.quick, None, opts)
    from rig.lab_stand import batched
    t0 = time.perf_counter()
    with study_store(req.cache, "fig4-orbits-diagram", {**fixed, "models": models}, batched.STORE_VERSION) as ck:
        req.progress(0.0, f"fig4-orbits: the brute-force diagram ({len(models)} x {int(bp['k1_count'])} k1)")
        res = batched.run_study(bp, fixed, ck, models, progress=None)
    fig4.refuse_all_failed(res)
    diagram_wall = time.perf_counter() - t0
    diagram = fig4.study_summary(bp, fixed, res, diagram_wall, req.quick, models)
    diagram["engine"] = "batched"
    measured: dict = {"models": {}, "diagram": {m: {k: diagram["models"][m][k] for k in (
        "k1_n_m", "class", "exponent_1_s", "count_by_class", "chaotic_bands_n_m")} for m in models},
        "diagram_setup": diagram["setup"], "cost": {"diagram_wall_s": diagram_wall}}
    for i, m in enumerate(models):
        req.progress(0.3 + 0.7 * i / len(models), f"fig4-orbits: continuing the {m} model's orbits")
        t1 = time.perf_counter()
        out = continue_model(p, m)
        out["bifurcations"] = bifurcations(out)
        for kind, key in (("period doubling", "period_doublings_n_m"), ("fold", "folds_n_m")):
            out[key] = [e["k1_n_m"] for e in out["bifurcations"] if e["kind"] == kind]
        out["stable_k1_n_m"] = stable_intervals(out)
        out["paper_chaos_end_n_m"] = fig4.PAPER_CHAOS_END_N_M[m]
        measured["models"][m] = out
        measured["cost"][f"{m}_continuation_wall_s"] = time.perf_counter() - t1
    req.progress(1.0, "fig4-orbits: done")
    return StudyResult(NAME, ORBITS_TITLE, p, req.options, measured,
                       tables={"branches": branch_table(measured), "bifurcations": event_table(measured)},
                       figures={"orbits": lambda: plot(res, diagram, measured)},
                       record=lambda rec: record(res, measured, rec), blueprint=lambda: blueprint(models),
                       notes=["bifurcations on the discrete flow of the rig's RK4 step; the brute-force diagram is "
                              "fig4-bifurcation on the batched engine (exact equations)", fig4.TRANSIENT_CHAOS])


def branch_table(measured: dict):
    """One row per branch solution: model, period, direction, k1_n_m, period_s, stable, max |multiplier|."""
    import pyarrow as pa
    rows = [{"model": m, "branch": j, "period": b["period"], "direction": b["direction"], "k1_n_m": k,
             "period_s": T, "stable": s, "max_abs_multiplier": r}
            for m, mm in measured["models"].items() for j, b in enumerate(mm["branches"])
            for k, T, s, r in zip(b["k1_n_m"], b["period_s"], b["stable"], b["max_abs_multiplier"])]
    return pa.Table.from_pylist(rows) if rows else pa.table({"model": pa.array([], pa.string())})


def event_table(measured: dict):
    """One row per located bifurcation: model, kind, period of its branch, k1_n_m, located."""
    import pyarrow as pa
    rows = [{"model": m, "kind": e["kind"], "period": e["period"], "k1_n_m": e["k1_n_m"], "located": e["located"],
             "bracket_lo_n_m": min(e["bracket_n_m"]), "bracket_hi_n_m": max(e["bracket_n_m"])}
            for m, mm in measured["models"].items() for e in mm["bifurcations"]]
    return pa.Table.from_pylist(rows) if rows else pa.table({"model": pa.array([], pa.string())})


def plot(res, diagram: dict, measured: dict):
    """Per model the brute-force slip-onset diagram (classes in light colours) and the branches
    over it (the slip onsets of each orbit; solid: stable, dotted: unstable), the bifurcations
    marked, as a matplotlib ``Figure``."""
    from rig.figures import new_figure

    models = list(measured["models"])
    fig, axs = new_figure(len(models), 1, width=10, height=4.2 * len(models), sharex=True)
    fig.set_layout_engine("constrained")
    for ax, m in zip(axs[:, 0], models):
        k, x, lab = fig4_views._points(res, m)
        for c in sorted({fig4_views.color_class(v) for v in lab}, key=list(fig4_views.CLASS_COLORS).index):
            sel = np.array([fig4_views.color_class(v) == c for v in lab])
            ax.scatter(k[sel], 1e3 * x[sel], s=2, lw=0, alpha=0.35, rasterized=True,
                       color=np.array(fig4_views.CLASS_COLORS[c]) / 255, label=f"runs: {c}")
        color = np.array(fig4_views.MODEL_COLORS[m]) / 255
        for b in measured["models"][m]["branches"]:
            kk = np.array(b["k1_n_m"])
            n = max(len(xs) for xs in b["slip_x_m"])
            xs = np.array([np.pad(np.sort(v), (0, n - len(v)), constant_values=np.nan) for v in b["slip_x_m"]])
            st = np.array(b["stable"])
            for j in range(n):
                ax.plot(kk, np.where(st, 1e3 * xs[:, j], np.nan), "-", lw=1.2, color=color)
                ax.plot(kk, np.where(~st, 1e3 * xs[:, j], np.nan), ":", lw=0.9, color=color)
        for e in measured["models"][m]["bifurcations"]:
            ax.plot(e["k1_n_m"], 1e3 * e["x1_m"], MARKERS[e["kind"]], ms=6, mfc="none", mec="k")
        ax.plot([], [], "-", color=color, label="orbits: stable")
        ax.plot([], [], ":", color=color, label="orbits: unstable")
        for kind, mk in MARKERS.items():
            ax.plot([], [], mk, ms=6, mfc="none", mec="k", label=kind)
        ax.axvline(measured["models"][m]["paper_chaos_end_n_m"], color=color, ls="--", lw=1, label="paper: chaos ends")
        ax.set_ylabel(f"{m} model: $x_1$ at slip onset (mm)")
        ax.legend(loc="upper right", fontsize=7, ncol=4, markerscale=2)
    axs[-1, 0].set_xlabel("$k_1$ (N/m)")
    axs[0, 0].set_title("Fig. 4: periodic orbits continued in k1 over the brute-force diagram (exact equations)",
                        fontsize=10)
    return fig


def blueprint(models):
    """The recording's layout: per model the branches over its diagram, the set-up."""
    import rerun.blueprint as rrb

    d = fig4_views._chart((0, 1), (0, 1), "", ORBIT_CHART)
    views = [d.view(f"/orbits/{m}", f"{m} model: x1 [mm] at slip onset over k1 [N/m]; lines: orbits "
                    "(dark: stable, light: unstable), dots: runs") for m in models]
    return rrb.Blueprint(rrb.Horizontal(rrb.Vertical(*views), rrb.TextDocumentView(origin="/setup", name="findings"),
                                        column_shares=[3, 1]), collapse_panels=True)


#: The bifurcations' markers in the recording (the viewer's background is dark).
MARK = (255, 200, 0)
#: The recording's chart per model: taller than the study's diagram, the branches lie close.
ORBIT_CHART = dict(width=1000.0, height=380.0)


def _light(color) -> tuple:
    return tuple(int(c + 0.6 * (255 - c)) for c in color)


def record(res, measured: dict, rec) -> None:
    """Log the branches into the recording stream ``rec``: per model the runs' slip onsets
    (grey), each orbit's slip onsets over k1 (N/m across, x1 in mm up; dark where stable,
    light where unstable), the bifurcations as black markers, the paper's chaos end; the
    located bifurcations as markdown."""
    from rig import recording as rec_

    k1 = np.array([pt["k1"] for pt in res.points])
    k1_range = rec_.padded(k1.min(), k1.max(), 0.02)
    rows = []
    for m, mm in measured["models"].items():
        k, x, _ = fig4_views._points(res, m)
        xs = [1e3 * v for b in mm["branches"] for row in b["slip_x_m"] for v in row] + list(1e3 * x)
        c = fig4_views._chart(k1_range, rec_.padded(min(xs), max(xs)) if xs else (0.0, 1.0), "x1 [mm]",
                              ORBIT_CHART)
        c.log_axes(rec, f"/orbits/{m}")
        c.log_points(rec, f"/orbits/{m}/runs", k, 1e3 * x, (170, 170, 170), 1.0)
        dark = fig4_views.MODEL_COLORS[m]
        for j, b in enumerate(mm["branches"]):
            n = max(len(v) for v in b["slip_x_m"])
            pts = np.array([np.pad(np.sort(v), (0, n - len(v)), constant_values=np.nan) for v in b["slip_x_m"]])
            st, kk = np.array(b["stable"]), np.array(b["k1_n_m"])
            for i in range(n):
                y = 1e3 * pts[:, i]
                c.log_line(rec, f"/orbits/{m}/branch{j}/stable{i}", kk, np.where(st, y, np.nan), dark, 1.5)
                c.log_line(rec, f"/orbits/{m}/branch{j}/unstable{i}", kk, np.where(~st, y, np.nan), _light(dark), 1.0)
        ev = mm["bifurcations"]
        c.log_points(rec, f"/orbits/{m}/bifurcations", [e["k1_n_m"] for e in ev], [1e3 * e["x1_m"] for e in ev],
                     MARK, 4.0)
        end = mm["paper_chaos_end_n_m"]
        c.log_line(rec, f"/orbits/{m}/paper_end", [end, end], c.y_range, dark, 1.0)
        legend = [(f"{m}: orbits, stable", dark), ("unstable", _light(dark)), ("runs (brute force)", (170, 170, 170)),
                  ("bifurcations (folds, period doublings)", MARK), (f"paper: chaos ends {end:g} N/m", dark)]
        c.log_legend(rec, f"/orbits/{m}/legend", legend)
        rows += [f"| {m} | {e['kind']} | {e['period']} | {e['k1_n_m']:.4f} | {'yes' if e['located'] else 'no'} |"
                 for e in ev]
    rec_.log_markdown(rec, "/setup", "# Fig. 4: periodic orbits continued in k1\n\nExact equations, the rig's RK4 "
                      "step; bifurcations located on the discrete flow.\n\n| model | kind | period | k1 (N/m) | "
                      "located |\n| --- | --- | --- | --- | --- |\n" + ("\n".join(rows) or "| none | | | | |"))
