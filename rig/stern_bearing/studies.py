"""The stern-bearing paper's studies: they compute, ``rig.stern_bearing.views`` draws.

``shaft-run``                 one rig run: trajectories, phase portrait, spectrum, stick phases
``shaft-stability-map``       real/imaginary parts over (mu, F), k_nl = 0 and 5 (Figs. 4-5)
``shaft-critical-curves``     critical mu over F and c1 (Figs. 6-9)
``shaft-kbm-amplitudes``      KBM (pure slip, stick-slip) against the rig at mu = 0.31, 0.43 (Figs. 10-11)
``shaft-linear-vs-numerical`` linear against numerical stability boundary, k_nl = 10 (Fig. 12)
``shaft-amplitudes``          limit-cycle amplitudes over mu, c1, F, k_nl (Figs. 13-16)

Each takes a :class:`rig.study.RunRequest` and returns a :class:`rig.run.Run` (``shaft-run``)
or a :class:`rig.study.StudyResult`. Sweeps of rig runs go through :func:`rig.sweep.run_sweep`
on :data:`WORKERS` Dask workers with a sweep store in ``req.cache`` (:func:`rig.sweep_store.study_store`):
after Ctrl-C, or a point that failed, the same command resumes and computes only what is missing;
the store is removed when the study has finished.
"""
from __future__ import annotations

import time
from functools import partial
from pathlib import Path

import numpy as np

from models import stern_bearing as sb
from models.harmonic_balance import harmonic_balance_orders
from models.hopf import hopf_point
from models.kbm_averaging import VARIANTS, kbm_amplitudes
from models.parameters import ParameterError, ParameterSet
from rig.run import Run, RunDiverged, RunFailed
from rig.signals import dominant_frequency, envelope_slope
from rig.stern_bearing import onset_plots, views
from rig.stern_bearing.experiments import TITLES
from rig.stern_bearing.measures import regime, steady_amplitudes
from rig.stern_bearing.rig import simulate
from rig.study import RunRequest, StudyResult
from rig.sweep import run_sweep
from rig.sweep_store import study_store

WORKERS = 2
#: The version of a stored point (:func:`sweep_point`), part of its store's key (rig.sweep_store).
STORE_VERSION = 1
#: Sensor period of the Fig. 12 red-dot run (s), finer than the grid's for its figure.
RED_DOT_SAMPLE_PERIOD = 5e-3

class SweepFailed(RunFailed):
    """Points of a sweep failed; the others are kept in its checkpoint for the next run."""


def _released(p: ParameterSet, duration: float, stream=None) -> Run:
    return simulate(p, None, duration, release=(p["dx0"], 0.0), stream=stream)


def _result(name: str, req: RunRequest, measured: dict, **kw) -> StudyResult:
    return StudyResult(name, TITLES[name], req.params, req.options, measured, **kw)


# --- sweeps of rig runs ---------------------------------------------------------------------------

def sweep_point(point: dict, base: ParameterSet, duration: float, kbm_duration: float | None = None) -> dict:
    """One sweep point: a rig run of ``duration`` s from the equilibrium released by dx0, with
    ``base`` changed by ``point``; with ``kbm_duration`` (s) also both KBM variants.

    Returns the amplitudes of the last 20 % of the run, the growth ratio (final amplitude of
    x over dx0), the envelope growth rate over the second half (1/s) and the verdict
    ``unstable``: grown beyond 1.5 dx0, or still growing.

    Raises
    ------
    rig.run.RunDiverged
        If the run, or its amplitudes, are not finite: such a point fails, it is not stable.
    """
    p = base.updated(point, source="sweep point")
    run = _released(p, duration)
    out = {k: float(v) for k, v in steady_amplitudes(run, 0.8 * duration).items()}
    if not all(np.isfinite(list(out.values()))):
        raise RunDiverged(f"non-finite amplitudes at {point}: {out}")
    out["growth_ratio"] = out["x"] / p["dx0"]
    out["envelope_slope_1_s"] = envelope_slope(run.time_s, run["x_m"], duration)
    if not np.isfinite(out["growth_ratio"]) or np.isnan(out["envelope_slope_1_s"]):
        raise RunDiverged(f"non-finite growth measures at {point}: {out}")  # NaN > 1.5 is False
    out["unstable"] = bool(out["growth_ratio"] > 1.5 or out["envelope_slope_1_s"] > 0.0)
    out["sim_wall_s"] = run.stats.wall_s
    for variant in VARIANTS if kbm_duration else ():
        r = kbm_amplitudes(p, variant=variant, dx0=p["dx0"], t_end=kbm_duration)
        out[f"kbm_{variant}"] = {"x": r.amp_x, "y": r.amp_y, "vx": r.amp_vx, "vy": r.amp_vy}
    return out


def sweep_point_for(base: ParameterSet, duration: float, kbm_duration: float | None = None):
    """:func:`sweep_point` with its set-up bound: the picklable function that
    :func:`rig.sweep.run_sweep` evaluates on its workers."""
    return partial(sweep_point, base=base, duration=duration, kbm_duration=kbm_duration)


def check_step(base: ParameterSet, points: list) -> None:
    """Refuse, before any run, a step the rig's step check refuses at the sweep's first point
    (one that does not divide the sample period fails every point alike)."""
    from rig.simulate import checked_step
    from rig.stern_bearing import rig as bearing

    first = {k: v for k, v in points[0].items() if k in base} if points else {}
    checked_step(bearing, base.updated(first, source="sweep point"), bearing.default_options())


def _sweep(points: list, base: ParameterSet, duration: float, checkpoint: Path, req: RunRequest,
           label: str, kbm_duration: float | None = None):
    """Run :func:`sweep_point` over ``points``; raise :class:`SweepFailed` if any failed."""
    def report(state):
        req.progress(state.fraction, f"{label}: {state}")

    check_step(base, points)
    context = {"params": base.as_dict(), "duration": duration, "kbm_duration": kbm_duration}
    res = run_sweep(sweep_point_for(base, duration, kbm_duration), points, checkpoint, workers=WORKERS,
                    progress=report, context=context)
    if res.failed:
        first = "; ".join(f"{res.points[i]}: {res.errors[i]}" for i in res.failed[:3])
        raise SweepFailed(f"{label}: {len(res.failed)} of {len(points)} points failed ({first}); the "
                          f"others are kept in {checkpoint}: the same command retries only the failed ones")
    return res


def _timing(res) -> dict:
    return {"points": len(res.points), "reused_from_cache": res.resumed, "workers": WORKERS,
            "wall_time_s": res.elapsed_s, "cpu_time_in_points_s": float(np.nansum(res.wall_s))}


# --- shaft-run ---------------------------------------------------------------------------------------

def shaft_run(req: RunRequest) -> Run:
    """One run from the perturbed equilibrium (300 s; 30 s quick), measured over its last 20 %."""
    p = req.params
    t_end = req.duration_or(300.0, 30.0)
    req.progress(0.0, f"simulating {t_end:g} s")
    run = simulate(p, req.options, t_end, release=(p["dx0"], 0.0), stream=req.stream, friction=req.friction)
    t_steady = 0.8 * t_end
    amp = steady_amplitudes(run, t_steady)
    w = run.window(t_steady)
    f_dom = dominant_frequency(w.time_s, w["y_m"], 0.05, 5.0) if np.ptp(w["y_m"]) > 0 else float("nan")
    run.measured = {"critical_mu_linear": sb.critical_mu(p),
                    "steady_amplitudes": amp, "dominant_frequency_hz": f_dom, "regime": regime(amp)}
    run.context["steady_from_s"] = t_steady
    return run


# --- shaft-stability-map (Figs. 4-5) --------------------------------------------------------------

def eigen_map(p: ParameterSet, mu, F, k_nl):
    """Eigenvalues (nF, nmu, 4) over the grid (1/s) and the time it took (s)."""
    t0 = time.perf_counter()
    lam = sb.eigenvalues({**p, "F": F[:, None], "k_nl": k_nl, "mu": mu[None, :]})
    return lam, time.perf_counter() - t0


def stability_map(req: RunRequest) -> StudyResult:
    """Eigenvalues over mu 0-2 and F 0.25-50 N (200 x 200; 60 x 60 quick) for k_nl = 0 and 5."""
    p = req.params
    n = 60 if req.quick else 200
    mu, F = np.linspace(0.0, 2.0, n), np.linspace(0.25, 50.0, n)
    F_c = F[:: max(1, n // 20)]
    measured, maps = {"grid": f"{n} x {n}: mu 0-2, F 0.25-50 N"}, {}
    for i, k_nl in enumerate((0.0, 5.0)):
        req.progress(i / 2, f"eigenvalues on {n} x {n} grid, k_nl = {k_nl:g}")
        maps[k_nl], dt = eigen_map(p, mu, F, k_nl)
        mc = sb.critical_mu({**p, "F": F_c, "k_nl": k_nl})
        measured[f"k_nl_{k_nl:g}"] = {"map_time_s": dt,
                                      "critical_mu_over_F": {f"{f:.2f}": m for f, m in zip(F_c, mc)},
                                      "critical_mu_min": float(np.nanmin(mc)),
                                      "critical_mu_max": float(np.nanmax(mc))}
    closed = sb.critical_mu_closed_form(p) if p["c1"] == p["c2"] else None
    measured["closed_form_mu_c_knl0"] = closed
    figures = {f"stability_map_knl{k:g}": partial(views.stability_map_figure, mu, F, lam, k, p["c1"])
               for k, lam in maps.items()}
    notes = f"closed form mu_c (k_nl = 0, c1 = c2): {closed}"
    return _result("shaft-stability-map", req, measured, figures=figures,
                   record=partial(views.record_stability_maps, maps=maps, notes=notes),
                   blueprint=views.stability_map_blueprint)


# --- shaft-critical-curves (Figs. 6-9) ------------------------------------------------------------

KNL_VALUES = (0.0, 1.0, 5.0, 10.0, 20.0)
C1_VALUES = (0.0, 0.05, 0.1, 0.2, 0.5)
F_VALUES = (2.0, 5.0, 10.0, 20.0, 40.0)


def critical_curves(p: ParameterSet, n_F: int = 120, n_c1: int = 120) -> dict:
    """The four families of critical curves of Figs. 6-9: name -> (axis name, axis, {label: mu_c})."""
    def mu_c(**kw):
        return sb.critical_mu({**p, **kw})

    F, c1 = np.linspace(0.25, 50.0, n_F), np.linspace(0.0, 1.0, n_c1)
    return {"fig6_mu_F_knl": ("F", F, {f"k_nl = {v:g}": mu_c(F=F, k_nl=v) for v in KNL_VALUES}),
            "fig7_mu_F_c1": ("F", F, {f"c1 = {v:g}": mu_c(c1=v, F=F, k_nl=5.0) for v in C1_VALUES}),
            "fig8_mu_c1_F": ("c1", c1, {f"F = {v:g} N": mu_c(c1=c1, F=v, k_nl=5.0) for v in F_VALUES}),
            "fig9_mu_c1_knl": ("c1", c1, {f"k_nl = {v:g}": mu_c(c1=c1, F=5.0, k_nl=v) for v in KNL_VALUES})}


def curve_facts(families: dict) -> dict:
    """Per curve: the minimum mu_c over F (Figs. 6-7) or the maximum over c1 (Figs. 8-9), and where."""
    facts = {}
    for name, (axis, x, curves) in families.items():
        facts[name] = {}
        for label, mc in curves.items():
            i = int(np.nanargmin(mc)) if axis == "F" else int(np.nanargmax(mc))
            facts[name][label] = {("min_mu" if axis == "F" else "max_mu"): float(mc[i]), f"at_{axis}": float(x[i])}
    return facts


def critical_curves_study(req: RunRequest) -> StudyResult:
    """Figs. 6-9 on 120 points per curve (30 quick)."""
    p = req.params
    n = 30 if req.quick else 120
    req.progress(0.0, "critical curves")
    t0 = time.perf_counter()
    fams = critical_curves(p, n, n)
    measured = {"computation_time_s": time.perf_counter() - t0, "points_per_curve": n,
                "facts": curve_facts(fams)}
    return _result("shaft-critical-curves", req, measured,
                   figures={"critical_curves": partial(views.critical_curves_figure, fams, p["c1"])},
                   record=partial(views.record_critical_curves, families=fams),
                   blueprint=views.critical_curves_blueprint)


# --- shaft-kbm-amplitudes (Figs. 10-11) -----------------------------------------------------------

def _errors(kbm, amp) -> dict:
    out = {}
    for key, val in (("x", kbm.amp_x), ("y", kbm.amp_y), ("vx", kbm.amp_vx)):
        out[key] = {"kbm": val, "numerical": float(amp[key]),
                    "relative_error": (val - amp[key]) / amp[key] if amp[key] > 0 else float("nan")}
    return out


def kbm_study(req: RunRequest) -> StudyResult:
    """Figs. 10-11: the rig (305 s; 40 s quick) against both KBM variants at mu = 0.31 and 0.43;
    in pure slip also KBM with a quasi-static second harmonic (beyond the paper)."""
    base = req.params
    _harmonics(base)  # refused before any run
    t_end = req.duration_or(305.0, 40.0)
    kbm_t = max(t_end, 300.0)
    cases, runs, figures = {}, {}, {}
    for i, (mu, fig_no) in enumerate(((0.31, 10), (0.43, 11))):
        p = base.updated(mu=mu, source=f"paper, Fig. {fig_no}")
        req.progress(i / 2, f"mu = {mu}: rig run {t_end:g} s and KBM")
        run = _released(p, t_end)
        amp = steady_amplitudes(run, t_end - min(50.0, 0.2 * t_end))
        case, kbms = {"numerical": amp, "regime": regime(amp)}, {}
        for variant in VARIANTS:
            kbms[variant] = kbm_amplitudes(p, variant=variant, dx0=p["dx0"], t_end=kbm_t)
            case[f"kbm_{variant}"] = {**_errors(kbms[variant], amp), "frequency_rad_s": kbms[variant].frequency}
        case["harmonic_balance"] = _harmonic_balance(p, amp, case["kbm_slip"]["x"]["kbm"])
        if case["regime"] == "pure slip":
            figures[f"harmonic_balance_mu{mu:g}"] = partial(
                onset_plots.harmonic_balance_figure, case["harmonic_balance"]["by_N"], amp["x"],
                case["kbm_slip"]["x"]["kbm"], case["harmonic_balance"]["normal_form"], mu)
            kbms["second"] = kbm_amplitudes(p, variant="slip", dx0=p["dx0"], t_end=kbm_t,
                                            second_harmonic=True)
            case["kbm_slip_second_harmonic"] = _errors(kbms["second"], amp)
        run.measured = case
        run.context["steady_from_s"] = t_end - views.SHOWN_S
        cases[f"mu={mu:g}"] = case
        runs[f"mu{mu:g}"] = run
        figures[f"kbm_vs_numerical_mu{mu:g}"] = partial(views.kbm_figure, run, kbms, fig_no)
    hopf = hopf_point(base)
    measured = {"duration_s": t_end, "cases": cases,
                "critical_mu_linear": sb.critical_mu(base),
                "onset": {"type": hopf.onset, "l1": hopf.l1, "l1_first_order_kbm": hopf.l1_first_order,
                          "l1_terms": hopf.terms, "kbm_over_true_amplitude_at_onset": hopf.kbm_ratio,
                          "frequency_at_onset_rad_s": hopf.omega}}
    return _result("shaft-kbm-amplitudes", req, measured, figures=figures, runs=runs)


def _harmonics(p: ParameterSet) -> int:
    n = p["n_harmonics"]
    if n != int(n):
        raise ParameterError(f"parameter 'n_harmonics' = {n:g} must be a whole number in [1, 32]")
    return int(n)


def _harmonic_balance(p: ParameterSet, amp: dict, kbm_x: float) -> dict:
    """Harmonic balance with 1..n_harmonics harmonics (pure slip) against the rig's amplitudes
    ``amp`` and first-order KBM's x amplitude (m); the Hopf normal form's amplitude at mu."""
    orders = harmonic_balance_orders(p, n_max=_harmonics(p))
    rows = [{"n_harmonics": r.n_harmonics, "x": r.amp_x, "y": r.amp_y, "vx": r.amp_vx,
             "frequency_rad_s": r.omega, "pure_slip": r.pure_slip, "max_vx": r.max_vx,
             **{f"relative_error_{k}": (getattr(r, f"amp_{k}") - amp[k]) / amp[k] for k in ("x", "y", "vx")}}
            for r in orders]
    hopf = hopf_point(p)
    return {"by_N": rows, "first_order_kbm_relative_error_x": (kbm_x - amp["x"]) / amp["x"],
            "valid": orders[-1].pure_slip,
            "normal_form": {"amplitude_x": hopf.amplitude_x(p["mu"]),
                            "amplitude_x_first_order": hopf.amplitude_x(p["mu"], first_order=True)}}


# --- shaft-linear-vs-numerical (Fig. 12) ----------------------------------------------------------

def linear_vs_numerical(req: RunRequest) -> StudyResult:
    """Fig. 12: a 12 x 12 grid of rig runs (4 x 4 quick) of 250 s (30 s quick) over F and mu at
    k_nl = 10, the numerical boundary bisected per F (4 rounds; 1 quick), the linear critical
    curve, and the red dot run."""
    p = req.params
    t_end = req.duration_or(250.0, 30.0)
    nF, nmu = (4, 4) if req.quick else (12, 12)
    F, mu = np.linspace(4.0, 48.0, nF), np.linspace(0.2, 1.3, nmu)
    context = {"params": p.as_dict(), "duration": t_end}
    with study_store(req.cache, "shaft-linear-vs-numerical", context, STORE_VERSION, keep=False) as checkpoint:
        grid = _sweep([{"F": f, "mu": m} for f in F for m in mu], p, t_end, checkpoint, req,
                      "numerical stability grid")
        unstable = np.array(grid.column("unstable"), bool).reshape(nF, nmu)
        brackets, bisection = _refine_boundary(F, mu, unstable, p, t_end, checkpoint, req,
                                               rounds=1 if req.quick else 4)
        req.progress(0.9, "red dot run")
        h = p["h"]
        dot_p = p.updated(sample_rate=1.0 / (h * max(1, round(RED_DOT_SAMPLE_PERIOD / h))),
                          source="study: finer sensor period for the red dot's figure")
        dot = _released(dot_p, t_end if req.quick else max(t_end, 300.0))
    dot.context["steady_from_s"] = 0.8 * dot.time_s[-1]
    dot_amp = steady_amplitudes(dot, dot.context["steady_from_s"])
    dot.measured = {**dot_amp, "regime": regime(dot_amp)}
    measured, conflict = _fig12_measures(p, F, mu, grid, unstable, brackets, bisection, dot_amp)
    measured = {"duration_s": t_end, **measured}
    F_fine = np.linspace(1.0, 50.0, 200)
    mc_lin = sb.critical_mu({**p, "F": F_fine})
    rows = [{**row, "round": k + 1} for k, r in enumerate(bisection) for row in r.rows()]
    return _result("shaft-linear-vs-numerical", req, measured,
                   tables={"grid": grid.to_arrow(), **({"bisection": _arrow(rows)} if rows else {})},
                   figures={"linear_vs_numerical": partial(views.fig12_figure, F, mu, unstable, conflict,
                                                           F_fine, mc_lin, brackets.mean(axis=1), dot, p)},
                   record=partial(views.record, dot), blueprint=views.blueprint, runs={"red_dot": dot})


def _fig12_measures(p, F, mu, grid, unstable, brackets, bisection, dot_amp) -> tuple[dict, np.ndarray]:
    """Fig. 12's figures: boundaries (numerical, bisected, linear), conflicting points, red dot;
    and the (F, mu) mask where the linear and numerical verdicts disagree."""
    def mu_c(**kw):
        return sb.critical_mu({**p, **kw})

    unstable_lin = sb.max_real_part({**p, "F": F[:, None], "mu": mu[None, :]}) > 0
    conflict = unstable != unstable_lin
    ratio = np.array(grid.column("growth_ratio"), float).reshape(unstable.shape)
    keys = [f"{f:.1f}" for f in F]
    measured = {
        "grid": {"F": F, "mu": mu}, "timing": _timing(grid),
        "numerical_boundary_mu_over_F": dict(zip(keys, _numerical_boundary(mu, unstable))),
        "linear_boundary_mu_at_grid_F": dict(zip(keys, mu_c(F=F))),
        "conflicting_points": [{"F": float(F[i]), "mu": float(mu[j]),
                                "linear": "unstable" if unstable_lin[i, j] else "stable",
                                "numerical": "unstable" if unstable[i, j] else "stable",
                                "growth_ratio": float(ratio[i, j])} for i, j in zip(*np.nonzero(conflict))],
        # per F on its own (the vectorized bisection runs until every element has converged)
        "refined_boundary": {k: {"numerical_mu_bracket": list(b), "linear_mu": mu_c(F=float(f))}
                             for k, f, b in zip(keys, F, brackets)},
        "refine_timing": {"points": sum(len(r.points) for r in bisection),
                          "wall_time_s": sum(r.elapsed_s for r in bisection)},
        "red_dot": {"F": p["F"], "mu": p["mu"], "linear_critical_mu": mu_c(),
                    "numerical": regime(dot_amp), "amplitudes": dot_amp}}
    return measured, conflict


def _arrow(rows):
    import pyarrow as pa
    return pa.Table.from_pylist(rows)


def _refine_boundary(F, mu, unstable, p, t_end, checkpoint, req, rounds):
    """Bisect the numerical boundary between the last stable and first unstable grid mu.

    Each round runs one simulation per F (in parallel); returns per F the bracket
    (mu_stable, mu_unstable) after ``rounds`` halvings (NaN where the grid has none), and the
    sweep result of each round.
    """
    lo, hi = np.full(len(F), np.nan), np.full(len(F), np.nan)
    for i, row in enumerate(unstable):
        idx = np.flatnonzero(row)
        if len(idx) and idx[0] > 0:
            lo[i], hi[i] = mu[idx[0] - 1], mu[idx[0]]
    which = np.flatnonzero(np.isfinite(lo))
    results = []
    for r in range(rounds if len(which) else 0):
        mid = 0.5 * (lo + hi)
        res = _sweep([{"F": float(F[i]), "mu": float(mid[i])} for i in which], p, t_end, checkpoint,
                     req, f"boundary bisection round {r + 1}/{rounds}")
        for i, up in zip(which, res.column("unstable")):
            if up:
                hi[i] = mid[i]
            else:
                lo[i] = mid[i]
        results.append(res)
    return np.column_stack([lo, hi]), results


def _numerical_boundary(mu, unstable):
    """Per F row: mu halfway between the last stable and the first unstable grid point."""
    out = []
    for row in unstable:
        idx = np.flatnonzero(row)
        if len(idx) == 0 or idx[0] == 0:
            out.append(float("nan") if len(idx) == 0 else float(mu[0]))
        else:
            out.append(float(0.5 * (mu[idx[0] - 1] + mu[idx[0]])))
    return np.array(out)


# --- shaft-amplitudes (Figs. 13-16) ---------------------------------------------------------------

def amplitude_sweeps(quick: bool) -> dict:
    """The swept values of Figs. 13-16 (name -> values)."""
    if quick:
        return {"mu": [0.31, 0.43], "c1": [0.05, 0.2], "F": [14.0, 18.0], "k_nl": [4.0, 6.0]}
    return {"mu": [0.28, 0.31, 0.35, 0.39, 0.43, 0.47, 0.51],
            "c1": [0.0, 0.05, 0.1, 0.15, 0.2, 0.3],
            "F": [11.0, 13.0, 15.0, 17.0, 20.0, 24.0],
            "k_nl": [3.0, 4.0, 5.0, 6.0, 8.0, 10.0]}


def amplitudes_study(req: RunRequest) -> StudyResult:
    """Figs. 13-16: one parameter swept at a time around the base set; each point a rig run of
    300 s (30 s quick) and both KBM variants."""
    p = req.params
    t_end = req.duration_or(300.0, 30.0)
    kbm_t = t_end if req.quick else max(t_end, 300.0)
    sweeps = amplitude_sweeps(req.quick)
    points = [{name: v} for name, values in sweeps.items() for v in values]
    context = {"params": p.as_dict(), "duration": t_end, "kbm_duration": kbm_t}
    with study_store(req.cache, "shaft-amplitudes", context, STORE_VERSION, keep=False) as checkpoint:
        res = _sweep(points, p, t_end, checkpoint, req, "amplitude sweeps", kbm_duration=kbm_t)
    table, rows = {name: [] for name in sweeps}, []
    for point, r in zip(points, res.results):
        (name, value), = point.items()
        table[name].append({"value": value,
                            "numerical": {k: r[k] for k in ("x", "y", "vx", "stick_fraction", "contact_lost_fraction")},
                            "regime": regime(r), "kbm_slip": r["kbm_slip"], "kbm_stick_slip": r["kbm_stick-slip"]})
        rows.append({"sweep": name, "value": value, **{k: v for k, v in r.items() if not k.startswith("kbm")},
                     **{f"{key}_{c}": r[key][c] for key in ("kbm_slip", "kbm_stick-slip") for c in r[key]}})
    measured = {"duration_s": t_end, "timing": _timing(res), "sweeps": table}
    return _result("shaft-amplitudes", req, measured, tables={"sweep": _arrow(rows)},
                   figures={"amplitudes": partial(views.amplitudes_figure, table, p, 0.8 * t_end)},
                   record=partial(views.record_amplitudes, sweeps=table),
                   blueprint=partial(views.amplitudes_blueprint, list(sweeps)))
