"""The studies of sec. 5 of paper 002 (2023) (LuGre propeller shaft) as experiments.

Group ``lugre``; every experiment writes PNG figures, ``run.rrd`` (layout embedded),
``signals.parquet`` where it is a time simulation, and returns the summary (summary.json).
The friction parameters default to Table 1's NBR lining (``Fn = 1 N``, see
:mod:`models.friction_materials` for the reading of the units) and are named as in the paper:
``rig run lugre-transient --set sigma0=2e5 --set Fs=0.2``.
"""
from __future__ import annotations

import math
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import rerun as rr  # noqa: E402
import rerun.blueprint as rrb  # noqa: E402
from scipy import signal  # noqa: E402

from models.friction_materials import (MATERIAL_NAMES, TABLE1, UNITS_NOTE,  # noqa: E402
                                       lugre_from_set, material_set)
from models.lugre import (LuGre, PassivityWarning, StaticStribeck,  # noqa: E402
                          critical_pull_rate, unstable_speeds)
from models.parameters import Parameter, ParameterError, ParameterSet  # noqa: E402
from rig import recording
from rig import signals as analysis  # noqa: E402
from rig._legacy import Experiment, RunRequest, register  # noqa: E402
from rig.lugre.rig import Drive, Oscillator, Result, simulate  # noqa: E402
from rig.output import save_figure, write_signals_parquet  # noqa: E402

PAPER = "MarineShaftLuGre2023"
RPMS = (100.0, 200.0, 300.0)
SPEEDS = (0.1, 0.2, 0.3)
ALPHAS = (0.1, 0.5, 0.9)
COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd"]


# --- parameters -------------------------------------------------------------------------
def _P(name, value, unit, source, description, low=0.0, low_open=True, high=math.inf):
    return Parameter(name, value, unit, source, low=low, low_open=low_open, high=high,
                     description=description)


def friction_entries() -> list[Parameter]:
    """NBR of Table 1 as the default friction (the paper's choice for its validation)."""
    return [material_set("NBR").parameter(k) for k in material_set("NBR")]


MASS = [_P("m", 1.0, "kg", "chosen (paper gives none; Canudas de Wit 1995 use 1 kg)",
           "mass of the slider")]
SHAFT = [
    _P("j", 0.01, "kg m^2", "chosen: equivalent mass j/r^2 = 1 kg at the journal",
       "moment of inertia of the shaft"),
    _P("k_s", 0.02, "N m/rad", "chosen: k_s/r^2 = 2 N/m, the paper's k (sec. 5.6)",
       "torsional stiffness"),
    _P("c_s", 0.0, "N m s/rad", "chosen: undamped, so the Stribeck drop can drive stick-slip",
       "torsional damping", low_open=False),
    _P("r", 0.1, "m", "chosen (paper gives no radius)", "journal radius"),
]


def study_set(name: str, extra: list[Parameter], friction: bool = True) -> ParameterSet:
    """The study's parameter set: friction (NBR) + body + drive entries."""
    entries = (friction_entries() if friction else []) + extra
    note = ("Friction: Table 1, NBR lining (nitrile rubber). " if friction else "") + UNITS_NOTE
    return ParameterSet(f"{PAPER} {name}", entries, note)


def _params(req: RunRequest, ps: ParameterSet) -> ParameterSet:
    return ps.updated(req.settings)


def _friction(ps: ParameterSet, summary: dict) -> LuGre:
    model = lugre_from_set(ps)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        model.check_passivity(ps.name)
    summary["passivity_margin_Ns_per_m"] = model.passivity_margin()
    summary["warnings"] = [str(w.message) for w in caught if issubclass(w.category, PassivityWarning)]
    summary["z_bound_m"] = model.z_bound()
    return model


def _base_summary(ps: ParameterSet, req: RunRequest) -> dict:
    s = {"parameters": ps.records(), "units_reading": ps.note}
    if req.quick:
        s["quick_note"] = "--quick: reduced resolution (fewer points/runs); numbers are rougher"
    return s


# --- rig.signals measures in this study's terms (stick threshold relative to a speed) ---
def stick_fraction(t, v, v_ref: float, tol: float = 0.01) -> float:
    """Fraction of the record with |v| < tol * v_ref (``rig.signals.stick_phases``)."""
    return analysis.stick_phases(t, v, tol * abs(v_ref)).stick_fraction


def stick_slip_period(t, v, v_ref: float, tol: float = 0.01) -> float:
    """Mean time between the starts of complete stick phases (s); NaN if fewer than two."""
    sticks = analysis.stick_phases(t, v, tol * abs(v_ref))
    starts = sticks.intervals[~sticks.truncated, 0]
    return float(np.mean(np.diff(starts))) if starts.size >= 2 else float("nan")


def forcing_section(t, ys, f_hz: float):
    """Poincare section once per forcing period: ``ys`` where sin(2 pi f t) crosses 0 upward."""
    return analysis.poincare_section(t, np.column_stack(ys), np.sin(2 * np.pi * f_hz * t),
                                     direction="up")


# --- Rerun ----------------------------------------------------------------------------
_COLOR_NAMES = ["blue", "orange", "green", "red", "purple", "brown", "pink", "grey"]
_NOTES: dict[int, list[str]] = {}


def _log_curves(rec, entity, curves, names, x_scale, y_scale, text):
    """Log curves (x, y) as 2D line strips, scaled to comparable ranges.

    2D views draw no axes or legend: ``text`` (the scaling) and the colour of each curve go
    into the notes document of the recording.
    """
    for i, ((x, y), name) in enumerate(zip(curves, names)):
        pts = np.column_stack([np.asarray(x) * x_scale, -np.asarray(y) * y_scale])  # y up
        rec.log(f"{entity}/{name}", rr.LineStrips2D([pts], colors=[recording.PALETTE[i % 8]]),
                static=True)
    colours = ", ".join(f"{_COLOR_NAMES[i % 8]} = {n}" for i, n in enumerate(names))
    _NOTES.setdefault(id(rec), []).append(f"- **/{entity}**: {text}; {colours}")


def _open(req: RunRequest, views, docs: str, title: str):
    bp = rrb.Blueprint(rrb.Horizontal(rrb.Vertical(*views), rrb.Vertical(
        rrb.TextDocumentView(origin="/notes", name=title),
        rrb.TextDocumentView(origin="/parameters", name="parameters")), column_shares=[3, 1]),
        collapse_panels=True)
    rec = recording.open_recording(req.folder / "run.rrd", bp)
    _NOTES[id(rec)] = [docs, ""]
    return rec


def _finish(rec, ps: ParameterSet):
    recording.log_markdown(rec, "notes", "\n".join(_NOTES.pop(id(rec), [])))
    recording.log_markdown(rec, "parameters", ps.to_markdown())
    recording.close_recording(rec)


def _grid(n_rows, n_cols, w=5.0, h=3.4, **kw):
    fig, ax = plt.subplots(n_rows, n_cols, figsize=(w * n_cols, h * n_rows), squeeze=False, **kw)
    return fig, ax


def _save(fig, axes, path, which: str = "major", **legend) -> None:
    """Grid (``which`` lines) and legend on each of ``axes``, then lay ``fig`` out and save it."""
    for a in axes:
        a.grid(alpha=0.3, which=which)
        a.legend(**legend)
    fig.tight_layout()
    save_figure(fig, path)


# --- 5.1 g(v) and friction coefficient ---------------------------------------------------
STRIBECK_SET = ParameterSet(f"{PAPER} sec. 5.1", [
    _P("sigma0", 1e5, "N/m", f"{PAPER}, sec. 4", "bristle stiffness (scales g)"),
    _P("Fn", 1.0, "N", "chosen: forces equal coefficients", "normal load"),
    _P("v_max", 0.5, "m/s", f"{PAPER}, sec. 5.1", "velocity range [-v_max, v_max]")],
    "The four linings of Table 1. " + UNITS_NOTE)


def run_stribeck_curves(req: RunRequest) -> dict:
    """g(v) and the steady friction coefficient of eq. (5) for the four linings."""
    ps = _params(req, STRIBECK_SET)
    summary = _base_summary(ps, req)
    v = np.linspace(-ps["v_max"], ps["v_max"], 501 if req.quick else 2001)
    fig, ax = _grid(1, 2)
    curves_mu, curves_g, rows = [], [], {}
    for i, mat in enumerate(TABLE1):
        model = lugre_from_set(material_set(mat, Fn=ps["Fn"]).updated(sigma0=ps["sigma0"]))
        mu = model.steady_force(v) / ps["Fn"]
        g_um = model.g(v) * 1e6
        ax[0, 0].plot(v, mu, color=COLORS[i], label=f"{mat} ({MATERIAL_NAMES[mat]})")
        ax[0, 1].plot(v, g_um, color=COLORS[i], label=mat)
        curves_mu.append((v, mu))
        curves_g.append((v, g_um))
        rows[mat] = {"mu_at_0plus": float(model.steady_force(1e-9) / ps["Fn"]),
                     "mu_at_vmax": float(model.steady_force(ps["v_max"]) / ps["Fn"]),
                     "g0_um": float(model.g(0.0) * 1e6),
                     "g_vmax_um": float(model.g(ps["v_max"]) * 1e6),
                     "g_drop_ratio": float(model.g(ps["v_max"]) / model.g(0.0)),
                     "max_negative_slope_N_s_per_m": float(-np.min(np.gradient(
                         model.steady_force(v[v > 0]), v[v > 0])))}
    ax[0, 0].set(xlabel="sliding velocity v [m/s]", ylabel="friction coefficient F/Fn [-]",
                 title="steady friction, eq. (5)")
    ax[0, 1].set(xlabel="sliding velocity v [m/s]", ylabel="g(v) [µm]",
                 title=f"g(v) = (Fc+(Fs-Fc)e^-(v/vs)^2)/σ0, σ0 = {ps['sigma0']:g} N/m")
    _save(fig, ax[0], req.folder / "stribeck_curves.png", fontsize=7)
    rec = _open(req, [rrb.Spatial2DView(origin="/mu", name="friction coefficient"),
                      rrb.Spatial2DView(origin="/g", name="g(v)")],
                "# g(v) and friction coefficient (sec. 5.1)\n" + ps.note, "sec. 5.1")
    _log_curves(rec, "mu", curves_mu, list(TABLE1), 1.0, 2.0,
                "x: v in m/s; y: 2 x friction coefficient (y up)")
    _log_curves(rec, "g", curves_g, list(TABLE1), 1.0, 0.5,
                "x: v in m/s; y: g(v) in µm / 2 (y up)")
    _finish(rec, ps)
    largest_g = max(rows, key=lambda k: rows[k]["g0_um"])
    fastest = sorted(rows, key=lambda k: rows[k]["g_drop_ratio"])[:2]
    summary.update({"materials": rows, "largest_g": largest_g, "fastest_g_drop": fastest,
                    "figures": ["stribeck_curves.png"]})
    return summary


# --- 5.2 friction transient --------------------------------------------------------------
TRANSIENT_SET = study_set("sec. 5.2", [])


def run_transient(req: RunRequest) -> dict:
    """Friction from rest (z = 0) at imposed v = 0.1, 0.2, 0.3 m/s."""
    ps = _params(req, TRANSIENT_SET)
    summary = _base_summary(ps, req)
    model = _friction(ps, summary)
    tau = model.g(0.0) / min(SPEEDS)               # slowest relaxation time, s
    duration = req.duration or 8 * tau
    dt = duration / (500 if req.quick else 4000)
    body = Oscillator(1.0, 0.0, 0.0)
    results, rows = {}, {}
    for i, v in enumerate(SPEEDS):
        req.progress(i / 3, f"v = {v} m/s")
        r = simulate(model, body, Drive("velocity", v_mean=v), duration, dt_out=dt, h=dt / 4)
        F_ss = float(model.steady_force(v))
        results[v] = r
        rows[str(v)] = {"steady_mu": F_ss / ps["Fn"], "final_mu": float(r.F[-1] / ps["Fn"]),
                        "settling_time_2pct_s": analysis.settling_time(r.t, r.F, F_ss),
                        "time_constant_g_over_v_s": float(model.g(v) / v),
                        "peak_mu": float(r.F.max() / ps["Fn"]), "wall_s": r.wall_s}
    fig, ax = _grid(1, 2)
    t_us = results[SPEEDS[0]].t * 1e6
    for i, v in enumerate(SPEEDS):
        r = results[v]
        ax[0, 0].plot(t_us, r.F / ps["Fn"], color=COLORS[i], label=f"v = {v} m/s")
        ax[0, 0].axhline(model.steady_force(v) / ps["Fn"], color=COLORS[i], ls=":", lw=0.8)
        ax[0, 1].plot(t_us, v - np.abs(v) * r.z / model.g(v), color=COLORS[i], label=f"v = {v} m/s")
    ax[0, 0].set(xlabel="time [µs]", ylabel="friction coefficient F/Fn [-]",
                 title="(a) friction from rest (dotted: eq. 5)")
    ax[0, 1].set(xlabel="time [µs]", ylabel="dz/dt [m/s]", title="(b) bristle velocity dz/dt")
    _save(fig, ax[0], req.folder / "transient.png")
    rec = _open(req, [rrb.TimeSeriesView(origin="/friction", name="F/Fn"),
                      rrb.TimeSeriesView(origin="/z_rate", name="dz/dt [m/s]")],
                f"# Friction transient (sec. 5.2)\nImposed sliding velocity, z(0) = 0. "
                f"The time scale is g(v)/v ~ {tau * 1e6:.1f} µs: with sigma0 = "
                f"{ps['sigma0']:g} N/m the bristles settle within microseconds.", "sec. 5.2")
    t = results[SPEEDS[0]].t
    recording.log_series(rec, "friction", t, np.column_stack(
        [results[v].F / ps["Fn"] for v in SPEEDS]), [f"v={v}" for v in SPEEDS])
    recording.log_series(rec, "z_rate", t, np.column_stack(
        [v - v * results[v].z / model.g(v) for v in SPEEDS]), [f"v={v}" for v in SPEEDS])
    _finish(rec, ps)
    write_signals_parquet(req.folder / "signals.parquet", t, {
        **{f"friction_force_v{v}_N": results[v].F for v in SPEEDS},
        **{f"z_v{v}_m": results[v].z for v in SPEEDS}})
    mus = [rows[str(v)]["steady_mu"] for v in SPEEDS]
    ts = [rows[str(v)]["settling_time_2pct_s"] for v in SPEEDS]
    summary.update({"speeds": rows, "duration_s": duration, "solver": results[0.1].solver,
                    "lower_speed_higher_friction": bool(mus[0] > mus[1] > mus[2]),
                    "lower_speed_slower_settling": bool(ts[0] > ts[1] > ts[2]),
                    "figures": ["transient.png"]})
    return summary


# --- 5.3 pre-sliding ---------------------------------------------------------------------
PRESLIDING_SET = study_set("sec. 5.3", MASS + [
    _P("cycles", 2.0, "-", "chosen: two load cycles (closure is judged on the second)",
       "load cycles per run")])


def _loop_measures(x, F):
    """Max |x|, loop area (energy per cycle, J) and width: x span at F = 0 crossings."""
    area = float(abs(np.trapezoid(F, x)))
    s = np.sign(F)
    idx = np.nonzero(np.diff(s) != 0)[0]
    widths = x[idx]
    width = float(widths.max() - widths.min()) if widths.size >= 2 else 0.0
    return float(np.max(np.abs(x))), area, width


def run_presliding(req: RunRequest) -> dict:
    """Displacement under F_u = alpha Fs sin(omega t): alpha x rpm loops of friction vs displacement."""
    ps = _params(req, PRESLIDING_SET)
    summary = _base_summary(ps, req)
    model = _friction(ps, summary)
    body = Oscillator(ps["m"], 0.0, 0.0)
    period_max = 60.0 / min(RPMS)
    duration = req.duration or ps["cycles"] * period_max
    dt = period_max / (400 if req.quick else 4000)
    fig, ax = _grid(1, 3)
    rows, cols, curves = {}, {}, []
    k = 0
    for a_i, alpha in enumerate(ALPHAS):
        for n_i, n in enumerate(RPMS):
            req.progress(k / 9, f"alpha = {alpha}, {n:g} rpm")
            k += 1
            drive = Drive("force", u_amp=alpha * model.Fs, n_rpm=n)
            r = simulate(model, body, drive, duration, dt_out=dt, h=min(dt, 2e-4))
            T = 60.0 / n
            last = r.t >= r.t[-1] - T - 1e-12  # the last full cycle
            xmax, area, width = _loop_measures(r.q[last], r.F[last])
            prev = (r.t >= r.t[-1] - 2 * T - 1e-12) & ~last
            drift = float(abs(r.q[last][-1] - r.q[prev][-1])) if prev.any() else float("nan")
            rows[f"alpha={alpha},rpm={n:g}"] = {
                "max_displacement_m": xmax, "loop_energy_J": area, "loop_width_m": width,
                "drift_per_cycle_m": drift, "closed": bool(drift < 0.01 * xmax),
                "max_z_over_bound": float(np.max(np.abs(r.z)) / model.z_bound())}
            ax[0, a_i].plot(r.q[last] * 1e6, r.F[last], color=COLORS[n_i], label=f"{n:g} rpm")
            curves.append((f"a{alpha}_{n:g}rpm", r.q[last] * 1e6, r.F[last]))
            cols[f"x_alpha{alpha}_{n:g}rpm_m"] = np.interp(np.arange(0, duration + dt / 2, dt),
                                                           r.t, r.q)
        ax[0, a_i].set(xlabel="displacement x [µm]", ylabel="friction force F [N]",
                       title=f"({'abc'[a_i]}) α = {alpha}: last cycle")
        ax[0, a_i].grid(alpha=0.3)
        ax[0, a_i].legend()
    fig.tight_layout()
    save_figure(fig, req.folder / "presliding_loops.png")
    rec = _open(req, [rrb.Spatial2DView(origin=f"/alpha{a}", name=f"alpha = {a}") for a in ALPHAS],
                "# Pre-sliding (sec. 5.3)\nF_u = alpha Fs sin(2 pi n t / 60) on a free mass; "
                "curves: friction force against displacement, last cycle.", "sec. 5.3")
    for a in ALPHAS:
        sel = [c for c in curves if c[0].startswith(f"a{a}_")]
        _log_curves(rec, f"alpha{a}", [(c[1], c[2]) for c in sel], [c[0] for c in sel],
                    1.0 / max(1e-12, max(np.abs(c[1]).max() for c in sel)),
                    1.0 / (a * model.Fs), "x: displacement / its largest |x|; y: F / (alpha Fs)")
    _finish(rec, ps)
    t = np.arange(0, duration + dt / 2, dt)
    write_signals_parquet(req.folder / "signals.parquet", t, cols)
    xm = {a: [rows[f"alpha={a},rpm={n:g}"]["max_displacement_m"] for n in RPMS] for a in ALPHAS}
    wd = {n: [rows[f"alpha={a},rpm={n:g}"]["loop_width_m"] for a in ALPHAS] for n in RPMS}
    summary.update({
        "runs": rows, "duration_s": duration,
        "max_displacement_um_alpha0.1_100rpm": xm[0.1][0] * 1e6,
        "max_displacement_um_alpha0.9_100rpm": xm[0.9][0] * 1e6,
        "paper_max_displacement_um": {"alpha=0.1": 75.0, "alpha=0.9": 300.0},
        "larger_alpha_larger_displacement": bool(all(xm[0.1][i] < xm[0.5][i] < xm[0.9][i]
                                                     for i in range(3))),
        "all_loops_closed": bool(all(r["closed"] for r in rows.values())),
        "width_alpha0.9_by_rpm_m": {f"{n:g}": wd[n][2] for n in RPMS},
        "figures": ["presliding_loops.png"]})
    return summary


# --- 5.4 hysteresis ----------------------------------------------------------------------
HYSTERESIS_SET = study_set("sec. 5.4", [
    _P("cycles", 2.0, "-", "chosen: two velocity cycles; the loop is the last", "cycles per run")])


def _loop_width_v(v, F):
    """Largest difference of F between the rising and falling branches at equal v (N)."""
    dv = np.gradient(v)
    up, down = dv > 0, dv < 0
    if up.sum() < 3 or down.sum() < 3:
        return 0.0
    grid = np.linspace(max(v[up].min(), v[down].min()), min(v[up].max(), v[down].max()), 200)
    o_up, o_dn = np.argsort(v[up]), np.argsort(v[down])
    Fu = np.interp(grid, v[up][o_up], F[up][o_up])
    Fd = np.interp(grid, v[down][o_dn], F[down][o_dn])
    return float(np.max(np.abs(Fu - Fd)))


def run_hysteresis(req: RunRequest) -> dict:
    """Friction against velocity under v0 = v (sin(2 pi n t/60) + 1.5)."""
    ps = _params(req, HYSTERESIS_SET)
    summary = _base_summary(ps, req)
    model = _friction(ps, summary)
    body = Oscillator(1.0, 0.0, 0.0)
    duration = req.duration or ps["cycles"] * 60.0 / min(RPMS)
    dt = duration / (2000 if req.quick else 12000)
    fig, ax = _grid(2, 3)
    rows, cols = {}, {}
    rec = _open(req, [rrb.Spatial2DView(origin=f"/v{v}", name=f"v = {v} m/s") for v in SPEEDS],
                "# Hysteresis (sec. 5.4)\nImposed v0 = v (sin(2 pi n t/60) + 1.5). The loops "
                "of friction against velocity are ~1e-5 of Fs wide (see hysteresis.png, top); "
                "shown here is the loop itself: F - F_ss(v) against v, last cycle.", "sec. 5.4")
    for v_i, v in enumerate(SPEEDS):
        curves = []
        for n_i, n in enumerate(RPMS):
            req.progress((3 * v_i + n_i) / 9, f"v = {v} m/s, {n:g} rpm")
            drive = Drive("velocity", v_mean=1.5 * v, v_amp=v, n_rpm=n)
            r = simulate(model, body, drive, duration, dt_out=dt, h=dt)
            last = r.t >= r.t[-1] - 60.0 / n - 1e-12
            mu = r.F[last] / ps["Fn"]
            width = _loop_width_v(r.v[last], r.F[last]) / ps["Fn"]
            rows[f"v={v},rpm={n:g}"] = {"v_range_m_s": [float(r.v.min()), float(r.v.max())],
                                        "mu_range": [float(mu.min()), float(mu.max())],
                                        "loop_width_mu": width}
            ax[0, v_i].plot(r.v[last], mu, color=COLORS[n_i], label=f"{n:g} rpm")
            lag = (r.F[last] - model.steady_force(r.v[last])) / ps["Fn"]
            ax[1, v_i].plot(r.v[last], lag * 1e6, color=COLORS[n_i], label=f"{n:g} rpm")
            curves.append((r.v[last], lag))
            cols[f"friction_force_v{v}_{n:g}rpm_N"] = r.F
        vv = np.linspace(0.5 * v, 2.5 * v, 100)
        ax[0, v_i].plot(vv, model.steady_force(vv) / ps["Fn"], "k:", lw=1, label="eq. (5)")
        ax[0, v_i].set(xlabel="sliding velocity [m/s]", ylabel="friction coefficient [-]",
                       title=f"({'abc'[v_i]}) v = {v} m/s")
        ax[1, v_i].set(xlabel="sliding velocity [m/s]", ylabel="(F - F_ss(v))/Fn [1e-6]",
                       title="the loop: deviation from eq. (5), magnified")
        for a in ax[:, v_i]:
            a.grid(alpha=0.3)
            a.legend(fontsize=8)
        lag_max = max(np.abs(c[1]).max() for c in curves) or 1.0
        _log_curves(rec, f"v{v}", curves, [f"{n:g}rpm" for n in RPMS], 1.0 / (2.5 * v),
                    0.5 / lag_max, f"x: v / (2.5 v); y: (F - F_ss(v))/Fn, largest "
                    f"|value| {lag_max:.3g} drawn as 0.5")
    fig.tight_layout()
    save_figure(fig, req.folder / "hysteresis.png")
    _finish(rec, ps)
    write_signals_parquet(req.folder / "signals.parquet", r.t, cols)
    w = {v: [rows[f"v={v},rpm={n:g}"]["loop_width_mu"] for n in RPMS] for v in SPEEDS}
    summary.update({"runs": rows, "duration_s": duration,
                    "paper": {"v=0.1": {"v": [0.05, 0.25], "mu": [0.12, 0.17]},
                              "v=0.3": {"v": [0.15, 0.75], "mu": [0.04, 0.16]}},
                    "width_grows_with_v_at_100rpm": bool(w[0.1][0] < w[0.2][0] < w[0.3][0]),
                    "width_grows_with_rpm_at_v0.1": bool(w[0.1][0] < w[0.1][1] < w[0.1][2]),
                    "figures": ["hysteresis.png"]})
    return summary


# --- 5.5 break-away force ----------------------------------------------------------------
BREAKAWAY_SET = study_set("sec. 5.5", MASS + [
    _P("rate_min", 0.1, "N/s", "chosen", "lowest force rate"),
    _P("rate_max", 1000.0, "N/s", "chosen (paper: pure sliding near 100 N/s)", "highest force rate"),
    _P("n_rates", 9.0, "-", "chosen", "number of rates (log-spaced)", low=2.0, low_open=False),
    _P("xi", 0.01, "-", "chosen: a lightly damped pulling spring (paper gives none)",
       "damping ratio of the pulling spring, c = 2 xi sqrt(k m)", low_open=False)])


def _ramp_run(model, m, rate, quick):
    """Force u = rate t on a free mass: break-away force = the first peak of the friction
    force (later maxima can come from viscous friction at high speed).

    The run lasts until the applied force is 2 Fs, plus two periods of the mass on the
    bristle stiffness (at fast rates the mass needs that long to move at all).
    """
    duration = 2.0 * model.Fs / rate + 4 * math.pi * math.sqrt(m / model.sigma0)
    dt = duration / (1000 if quick else 4000)
    r = simulate(model, Oscillator(m, 0.0, 0.0), Drive("force", u_rate=rate), duration,
                 dt_out=dt, h=min(dt, 2e-4))
    peaks, _ = signal.find_peaks(r.F, prominence=0.01 * model.Fs)
    i = int(peaks[0]) if peaks.size else int(np.argmax(r.F))
    return {"rate_N_per_s": rate, "breakaway_force_N": float(r.F[i]),
            "applied_force_at_breakaway_N": float(r.u[i]), "time_s": float(r.t[i]),
            "velocity_at_breakaway_m_s": float(r.v[i]), "wall_s": r.wall_s}


def _pull_run(model, ps, v_d, rate, quick):
    """Spring end dragged at v_d with force rate k v_d: stick-slip or pure sliding."""
    k = rate / v_d
    body = Oscillator.mass_spring(ps["m"], k, ps["xi"])
    period = 2 * math.pi * math.sqrt(ps["m"] / k)
    duration = min(max(8 * model.Fs / rate, 15 * period, 0.5), 120.0)
    dt = duration / (3000 if quick else 12000)
    r = simulate(model, body, Drive("pull", Omega=v_d), duration, dt_out=dt, h=min(dt, 5e-4))
    spring = -r.spring
    late = r.t >= 0.75 * duration
    stick = stick_fraction(r.t[late], r.v[late], v_d, tol=0.05)
    peaks, _ = signal.find_peaks(spring[late])
    first_slip = max(1, int(np.argmax(r.v > 0.5 * v_d)))
    return {"rate_N_per_s": rate, "k_N_per_m": k, "duration_s": duration,
            "first_peak_spring_force_N": float(spring[:first_slip].max()),
            "first_peak_friction_N": float(r.F[:first_slip].max()),
            "late_peak_spring_force_N": float(np.mean(spring[late][peaks])) if peaks.size else None,
            "stick_fraction_late": stick, "stick_slip": bool(stick > 0.005),
            "velocity_ptp_late_over_v": float(np.ptp(r.v[late]) / v_d), "wall_s": r.wall_s}, r


def run_breakaway(req: RunRequest) -> dict:
    """Break-away force against force rate (ramp test) and the end of stick-slip (pull test)."""
    ps = _params(req, BREAKAWAY_SET)
    summary = _base_summary(ps, req)
    model = _friction(ps, summary)
    if ps["rate_min"] >= ps["rate_max"]:
        raise ParameterError(f"rate_min = {ps['rate_min']:g} N/s must be below rate_max = "
                             f"{ps['rate_max']:g} N/s")
    rates = np.geomspace(ps["rate_min"], ps["rate_max"], 4 if req.quick else int(ps["n_rates"]))
    total = (1 + len(SPEEDS)) * len(rates)
    ramp = []
    for i, rate in enumerate(rates):
        req.progress(i / total, f"ramp, rate {rate:.3g} N/s")
        ramp.append(_ramp_run(model, ps["m"], float(rate), req.quick))
    fig, ax = _grid(1, 4, w=4.2)
    ax[0, 0].semilogx(rates, [r["breakaway_force_N"] for r in ramp], "o-", color=COLORS[0],
                      label="peak friction (break-away)")
    ax[0, 0].semilogx(rates, [r["applied_force_at_breakaway_N"] for r in ramp], "s--",
                      color=COLORS[1], label="applied force then")
    ax[0, 0].axhline(model.Fs, color="k", ls=":", lw=1, label="Fs = σ0 g(0)")
    ax[0, 0].set(xlabel="force rate [N/s]", ylabel="force [N]",
                 title="(a) ramp u = rate·t on the free mass")
    pull, critical, examples = {}, {}, {}
    for v_i, v_d in enumerate(SPEEDS):
        rows = []
        for r_i, rate in enumerate(rates):
            req.progress((len(rates) * (1 + v_i) + r_i) / total,
                         f"pull at {v_d} m/s, rate {rate:.3g} N/s")
            row, res = _pull_run(model, ps, v_d, float(rate), req.quick)
            rows.append(row)
            if r_i == 0:
                examples[v_d] = res
        pull[str(v_d)] = rows
        sliding = [r["rate_N_per_s"] for r in rows if not r["stick_slip"]]
        stuck = [r["rate_N_per_s"] for r in rows if r["stick_slip"]]
        estimate = critical_pull_rate(model, ps["m"], ps["xi"], v_d)
        critical[str(v_d)] = {"lowest_rate_pure_sliding_N_per_s": min(sliding) if sliding else None,
                              "highest_rate_stick_slip_N_per_s": max(stuck) if stuck else None,
                              "linear_estimate_N_per_s": estimate}
        a = ax[0, v_i + 1]
        a.loglog(rates, [r["first_peak_spring_force_N"] for r in rows], "o-", color=COLORS[0],
                 label="spring force at first slip")
        a.loglog(rates, [r["late_peak_spring_force_N"] if r["stick_slip"] else np.nan
                         for r in rows], "s--", color=COLORS[1], label="stick-slip peaks (late)")
        a.loglog(rates, [r["first_peak_friction_N"] for r in rows], "^-", color=COLORS[4],
                 label="peak friction at first slip")
        a.axhline(model.Fs, color="k", ls=":", lw=1, label="Fs")
        if math.isfinite(estimate) and estimate > 0:
            a.axvline(estimate, color=COLORS[3], ls="--", lw=1,
                      label=f"linear estimate {estimate:.3g} N/s")
        for r in rows:
            if not r["stick_slip"]:
                a.axvspan(r["rate_N_per_s"] / 1.3, r["rate_N_per_s"] * 1.3, color=COLORS[2],
                          alpha=0.15, lw=0)
        a.set(xlabel="force rate k·v_drive [N/s]", ylabel="force [N]",
              title=f"({'bcd'[v_i]}) pull at {v_d} m/s (green: pure sliding)")
    _save(fig, ax.flat, req.folder / "breakaway.png", which="both", fontsize=7)
    rec = _open(req, [rrb.TimeSeriesView(origin="/example/velocity", name="slider velocity [m/s]"),
                      rrb.TimeSeriesView(origin="/example/friction", name="friction force [N]")],
                "# Break-away force (sec. 5.5)\n(a) force ramp on a free mass; (b-d) a mass on "
                "a spring whose end is dragged at v_drive, force rate k v_drive. Shown: the pull "
                "test at the lowest rate, one series per v_drive.", "sec. 5.5")
    for i, (v_d, r) in enumerate(examples.items()):
        color = [recording.PALETTE[i]]
        recording.log_series(rec, f"example/velocity/v{v_d}", r.t, r.v, f"v_drive={v_d}", color)
        recording.log_series(rec, f"example/friction/v{v_d}", r.t, r.F, f"v_drive={v_d}", color)
    _finish(rec, ps)
    ex = examples[SPEEDS[0]]
    write_signals_parquet(req.folder / "signals.parquet", ex.t, {
        "slider_velocity_m_s": ex.v, "friction_force_N": ex.F, "spring_force_N": -ex.spring})
    br = [r["breakaway_force_N"] for r in ramp]
    summary.update({"rates_N_per_s": rates, "ramp": ramp, "pull": pull, "critical": critical,
                    "ramp_breakaway_falls_with_rate": bool(br[0] > br[-1]),
                    "signals_note": "signals.parquet: the pull test at the lowest rate, 0.1 m/s",
                    "figures": ["breakaway.png"]})
    return summary


# --- 5.6 dynamical response --------------------------------------------------------------
DYNAMIC_SET = study_set("sec. 5.6", MASS + [
    _P("k", 2.0, "N/m", f"{PAPER}, sec. 5.6", "spring stiffness"),
    _P("xi", 0.5, "-", f"{PAPER}, sec. 5.6", "damping ratio, c = 2 xi sqrt(k m)", low_open=False),
    _P("v", 0.1, "m/s", "chosen: the lowest speed of secs. 5.2-5.5",
       "surface speed scale: vb = v (sin(2 pi n t/60) + 1.5)"),
    _P("t_drop", 10.0, "s", "chosen: transient dropped before the Poincare section and PSD",
       "start of the analysed window")])


def run_dynamic_response(req: RunRequest) -> dict:
    """Mass-spring (k = 2 N/m, xi = 0.5) on a surface moving at v (sin(2 pi n t/60) + 1.5)."""
    ps = _params(req, DYNAMIC_SET)
    summary = _base_summary(ps, req)
    model = _friction(ps, summary)
    duration = req.duration or 40.0
    if duration <= ps["t_drop"]:
        raise ParameterError(f"duration {duration} s must exceed t_drop = {ps['t_drop']} s")
    dt = 2e-3 if req.quick else 5e-4
    body = Oscillator.mass_spring(ps["m"], ps["k"], ps["xi"])
    fig, ax = _grid(2, 2, w=6.0, h=3.6)
    rows, res = {}, {}
    for i, n in enumerate(RPMS):
        req.progress(i / 3, f"{n:g} rpm")
        drive = Drive("force", v_mean=1.5 * ps["v"], v_amp=ps["v"], n_rpm=n)
        r = simulate(model, body, drive, duration, dt_out=dt, h=min(dt, 2e-4))
        res[n] = r
        win = r.t >= ps["t_drop"]
        spectrum = analysis.psd(r.t[win], r.qd[win], f_max=8.0)
        settled = r.t >= 0.5 * (ps["t_drop"] + duration)
        _, section = forcing_section(r.t[settled], [r.q[settled], r.qd[settled]], n / 60.0)
        xk, vk = section[:, 0], section[:, 1]
        rows[f"{n:g}"] = {"psd_peak_Hz": analysis.dominant_frequency(r.t[win], r.qd[win],
                                                                     0.1, 8.0),
                          "forcing_Hz": n / 60.0, "velocity_ptp_m_s": float(np.ptp(r.qd[win])),
                          "friction_ptp_N": float(np.ptp(r.F[win])),
                          "poincare_points": int(len(xk)),
                          "poincare_spread_m": float(np.ptp(xk)),
                          "stick_fraction": stick_fraction(r.t[win], r.v[win], ps["v"]),
                          "wall_s": r.wall_s}
        c = COLORS[i]
        zoom = r.t >= r.t[-1] - 3.0
        ax[0, 0].plot(r.t[zoom], r.F[zoom], color=c, lw=0.8, label=f"{n:g} rpm")
        ax[0, 1].plot(r.t[zoom], r.qd[zoom] * 1e3, color=c, lw=0.8, label=f"{n:g} rpm")
        ax[1, 0].plot(r.q[settled] * 1e3, r.qd[settled] * 1e3, color=c, lw=0.6, alpha=0.6)
        ax[1, 0].plot(xk * 1e3, vk * 1e3, "o", color=c, ms=4, label=f"{n:g} rpm section")
        peak = rows[f"{n:g}"]["psd_peak_Hz"]
        ax[1, 1].semilogy(spectrum.freqs_hz, spectrum.linear, color=c,
                          label=f"{n:g} rpm: peak {peak:.2f} Hz")
    ax[0, 0].set(xlabel="time [s]", ylabel="friction force F [N]",
                 title="(a) friction force, last 3 s (F < 0: the surface is faster)")
    ax[0, 1].set(xlabel="time [s]", ylabel="slider velocity [mm/s]", title="(b) velocity, last 3 s")
    ax[1, 0].set(xlabel="x [mm]", ylabel="dx/dt [mm/s]",
                 title="(c) second half: phase portrait, dots: Poincaré section (period 60/n)")
    ax[1, 1].set(xlabel="frequency [Hz]", ylabel="PSD of velocity [(m/s)^2/Hz]",
                 title="(d) power spectral density", xlim=(0, 8))
    top = max(line.get_ydata().max() for line in ax[1, 1].get_lines())
    ax[1, 1].set_ylim(top * 1e-12, top * 10)
    _save(fig, ax.flat, req.folder / "dynamic_response.png", fontsize=7)
    rec = _open(req, [rrb.TimeSeriesView(origin="/friction", name="friction force [N]"),
                      rrb.TimeSeriesView(origin="/velocity", name="slider velocity [m/s]"),
                      rrb.Spatial2DView(origin="/poincare", name="phase portrait")],
                "# Dynamical response (sec. 5.6)\nMass m on spring k = 2 N/m, xi = 0.5, on a "
                "surface moving at v (sin(2 pi n t/60) + 1.5).", "sec. 5.6")
    t = res[RPMS[0]].t
    recording.log_series(rec, "friction", t, np.column_stack([res[n].F for n in RPMS]),
                         [f"{n:g} rpm" for n in RPMS])
    recording.log_series(rec, "velocity", t, np.column_stack([res[n].qd for n in RPMS]),
                         [f"{n:g} rpm" for n in RPMS])
    win = t >= 0.5 * (ps["t_drop"] + duration)
    xs = max(np.ptp(res[n].q[win]) for n in RPMS) or 1.0
    vs_ = max(np.ptp(res[n].qd[win]) for n in RPMS) or 1.0
    _log_curves(rec, "poincare", [(res[n].q[win] - res[n].q[win].mean(),
                                   res[n].qd[win] - res[n].qd[win].mean()) for n in RPMS],
                [f"{n:g}rpm" for n in RPMS], 1.0 / xs, 1.0 / vs_,
                "x: x - mean, / largest span; y: dx/dt - mean, / largest span")
    _finish(rec, ps)
    write_signals_parquet(req.folder / "signals.parquet", t, {
        **{f"friction_force_{n:g}rpm_N": res[n].F for n in RPMS},
        **{f"velocity_{n:g}rpm_m_s": res[n].qd for n in RPMS},
        **{f"x_{n:g}rpm_m": res[n].q for n in RPMS}})
    summary.update({"runs": rows, "duration_s": duration,
                    "paper_psd_peaks_Hz": [1.67, 3.33, 5.00],
                    "velocity_larger_at_100_than_300rpm": bool(
                        rows["100"]["velocity_ptp_m_s"] > rows["300"]["velocity_ptp_m_s"]),
                    "figures": ["dynamic_response.png"]})
    return summary


# --- LuGre vs Stribeck on the shaft ------------------------------------------------------
COMPARE_SET = study_set("LuGre vs Stribeck", SHAFT + [
    _P("Omega", 1.0, "rad/s", "chosen: journal surface at r*Omega = 0.1 m/s, inside the "
       "Stribeck drop", "speed of the driven end of the shaft"),
    _P("v_eps", 1e-4, "m/s", "chosen: regularization of sgn(v) in the static law",
       "regularization velocity"),
    _P("t_drop", 20.0, "s", "chosen", "transient dropped before the statistics")])


def _cycle_stats(r: Result, v_ref: float, t_drop: float) -> dict:
    win = r.t >= t_drop
    t, v = r.t[win], r.v[win]
    period = stick_slip_period(t, v, v_ref)
    return {"stick_fraction": stick_fraction(t, v, v_ref), "velocity_ptp_m_s": float(np.ptp(v)),
            "peak_friction_N": float(r.F[win].max()), "min_friction_N": float(r.F[win].min()),
            "stick_slip_period_s": period, "stick_slip_frequency_Hz": 1.0 / period,
            "dominant_frequency_Hz": analysis.dominant_frequency(t, v, 0.02, 10.0),
            "wall_s": r.wall_s, "solver": r.solver}


def run_lugre_vs_stribeck(req: RunRequest) -> dict:
    """Stick-slip of the shaft driven at constant speed: LuGre against the static law eq. (5)."""
    ps = _params(req, COMPARE_SET)
    summary = _base_summary(ps, req)
    model = _friction(ps, summary)
    static = StaticStribeck.of(model, ps["v_eps"])
    body = Oscillator.shaft(ps["j"], ps["c_s"], ps["k_s"], ps["r"])
    duration = req.duration or 60.0
    dt = 2e-3 if req.quick else 1e-3
    drive = Drive("pull", Omega=ps["Omega"])
    req.progress(0.0, "LuGre")
    lg = simulate(model, body, drive, duration, dt_out=dt, h=min(dt, 2e-4))
    req.progress(0.5, "static Stribeck")
    st = simulate(static, body, drive, duration, dt_out=dt, h=min(dt, 1e-4))
    v_ref = ps["r"] * ps["Omega"]
    t_drop = min(ps["t_drop"], 0.5 * duration)
    rows = {"LuGre": _cycle_stats(lg, v_ref, t_drop), "Stribeck": _cycle_stats(st, v_ref, t_drop)}
    fig, ax = _grid(4, 1, w=9.0, h=2.4)
    stops = np.nonzero((lg.v[:-1] > 0.01 * v_ref) & (lg.v[1:] <= 0.01 * v_ref))[0]
    t_stick = lg.t[stops[-1]] if stops.size else lg.t[len(lg.t) // 2]
    zoom = np.abs(lg.t - t_stick) < 0.4
    for r, name, c in [(lg, "LuGre", COLORS[0]), (st, "static Stribeck eq. (5)", COLORS[1])]:
        ax[0, 0].plot(r.t, r.q, color=c, label=name)
        ax[1, 0].plot(r.t, r.v, color=c, lw=0.8, label=name)
        ax[2, 0].plot(r.t, r.F * ps["r"], color=c, lw=0.8, label=name)
        ax[3, 0].plot(r.t[zoom], r.F[zoom] * ps["r"], color=c, lw=1.0, label=name)
    ax[3, 0].set(ylabel="r F [N m]", xlabel="time [s]",
                 title="zoom: the last re-stick (LuGre bristles ring at sqrt(σ0 r²/j)/2π = "
                       f"{math.sqrt(model.sigma0 * ps['r'] ** 2 / ps['j']) / (2 * math.pi):.3g} Hz)")
    ax[0, 0].plot(lg.t, ps["Omega"] * lg.t, "k:", lw=0.8, label="driven end Ω t")
    ax[0, 0].set(ylabel="θ [rad]", title="shaft driven through k_s at constant speed")
    ax[1, 0].set(ylabel="sliding velocity r dθ/dt [m/s]")
    ax[2, 0].set(ylabel="friction torque r F [N m]", xlabel="time [s]")
    for a in ax[:3, 0]:
        a.set_xlim(0, duration)
    _save(fig, ax.flat, req.folder / "lugre_vs_stribeck.png", fontsize=7, loc="upper right")
    rec = _open(req, [rrb.TimeSeriesView(origin="/velocity", name="sliding velocity [m/s]"),
                      rrb.TimeSeriesView(origin="/torque", name="friction torque [N m]")],
                "# LuGre vs static Stribeck (sec. 4 comparison)\nTorsional shaft, driven end "
                "at constant speed, bearing friction at the journal.", "LuGre vs Stribeck")
    recording.log_series(rec, "velocity", lg.t, np.column_stack([lg.v, st.v]),
                         ["LuGre", "Stribeck"])
    recording.log_series(rec, "torque", lg.t, np.column_stack([lg.F, st.F]) * ps["r"],
                         ["LuGre", "Stribeck"])
    _finish(rec, ps)
    write_signals_parquet(req.folder / "signals.parquet", lg.t, {
        "theta_lugre_rad": lg.q, "theta_stribeck_rad": st.q,
        "sliding_velocity_lugre_m_s": lg.v, "sliding_velocity_stribeck_m_s": st.v,
        "friction_torque_lugre_Nm": lg.F * ps["r"], "friction_torque_stribeck_Nm": st.F * ps["r"],
        "z_lugre_m": lg.z})
    a, b = rows["LuGre"], rows["Stribeck"]
    summary.update({"models": rows, "duration_s": duration,
                    "frequency_difference_pct": 100 * (a["stick_slip_frequency_Hz"] /
                                                       b["stick_slip_frequency_Hz"] - 1),
                    "figures": ["lugre_vs_stribeck.png"]})
    return summary


# --- the four linings on the same shaft ---------------------------------------------------
LININGS_SET = ParameterSet(f"{PAPER} linings on the shaft", [
    material_set("NBR").parameter("sigma0"), material_set("NBR").parameter("sigma1"),
    material_set("NBR").parameter("Fn"), *[p for p in SHAFT if p.name != "c_s"],
    _P("xi_s", 0.05, "-", "chosen: lightly damped shaft, so start-up transients die out",
       "torsional damping ratio, c_s = 2 xi_s sqrt(k_s j)", low_open=False),
    _P("Omega_min", 0.1, "rad/s", "chosen: journal speed r*Omega = 0.01 m/s", "lowest drive speed"),
    _P("Omega_max", 10.0, "rad/s", "chosen: journal speed 1 m/s, beyond all Stribeck drops",
       "highest drive speed"),
    _P("n_speeds", 8.0, "-", "chosen", "number of drive speeds (log-spaced)", low=2.0,
       low_open=False)],
    "Table 1's four linings with the same sigma0, sigma1 and load. " + UNITS_NOTE)


def run_linings(req: RunRequest) -> dict:
    """Stick-slip of the shaft for each lining of Table 1 over a range of drive speeds."""
    ps = _params(req, LININGS_SET)
    summary = _base_summary(ps, req)
    if ps["Omega_min"] >= ps["Omega_max"]:
        raise ParameterError(f"Omega_min = {ps['Omega_min']:g} rad/s must be below Omega_max = "
                             f"{ps['Omega_max']:g} rad/s")
    c_s = 2 * ps["xi_s"] * math.sqrt(ps["k_s"] * ps["j"])
    body = Oscillator.shaft(ps["j"], c_s, ps["k_s"], ps["r"])
    speeds = np.geomspace(ps["Omega_min"], ps["Omega_max"], 4 if req.quick else int(ps["n_speeds"]))
    duration = req.duration or 40.0
    dt = 2e-3 if req.quick else 1e-3
    rows, examples = {}, {}
    fig, ax = _grid(1, 3, w=5.0)
    total = len(TABLE1) * len(speeds)
    for m_i, mat in enumerate(TABLE1):
        lining = material_set(mat).updated({k: ps[k] for k in ("sigma0", "sigma1", "Fn")})
        model = lugre_from_set(lining)
        band = unstable_speeds(model, c_s / ps["r"] ** 2)
        runs = []
        for s_i, Omega in enumerate(speeds):
            req.progress((m_i * len(speeds) + s_i) / total, f"{mat}, Omega = {Omega:.3g} rad/s")
            r = simulate(model, body, Drive("pull", Omega=float(Omega)), duration, dt_out=dt,
                         h=min(dt, 2e-4))
            late = r.t >= 0.5 * duration
            v_ref = ps["r"] * Omega
            stuck = stick_fraction(r.t[late], r.v[late], v_ref, tol=0.05)
            runs.append({"Omega_rad_s": float(Omega), "journal_speed_m_s": float(v_ref),
                         "stick_fraction": stuck,
                         "stick_slip": bool(stuck > 0.005 and np.ptp(r.v[late]) > 0.5 * v_ref),
                         "torque_ptp_Nm": float(np.ptp(r.F[late]) * ps["r"]),
                         "velocity_ptp_over_v": float(np.ptp(r.v[late]) / v_ref),
                         "wall_s": r.wall_s})
            examples.setdefault(mat, []).append(r)
        rows[mat] = {"unstable_sliding_speeds_m_s": band, "passivity_margin_Ns_per_m":
                     model.passivity_margin(), "runs": runs}
        vj = [x["journal_speed_m_s"] for x in runs]
        ax[0, 0].semilogx(vj, [x["torque_ptp_Nm"] * 1e3 for x in runs], "o-", color=COLORS[m_i],
                          label=mat)
        text = f"{band[0]:.3g}-{band[1]:.3g} m/s" if band else "none"
        ax[0, 1].semilogx(vj, [x["stick_fraction"] for x in runs], "o-", color=COLORS[m_i],
                          label=f"{mat}: linearly unstable {text}")
        if band:
            ax[0, 1].axvspan(*band, ymin=0.97 - 0.04 * m_i, ymax=1.0 - 0.04 * m_i,
                             color=COLORS[m_i], alpha=0.8, lw=0)
    # the example: the speed of the largest stick-slip torque over all linings
    show = int(np.argmax([max(rows[m]["runs"][i]["torque_ptp_Nm"] for m in TABLE1)
                          for i in range(len(speeds))]))
    examples = {m: examples[m][show] for m in TABLE1}
    for m_i, mat in enumerate(TABLE1):
        r = examples[mat]
        last = r.t >= r.t[-1] - 0.25 * duration
        ax[0, 2].plot(r.t[last], r.F[last] * ps["r"] * 1e3, color=COLORS[m_i], lw=0.8, label=mat)
    ax[0, 0].set(xlabel="journal speed r Ω [m/s]", ylabel="friction torque peak-to-peak [mN m]",
                 title="stick-slip torque amplitude (settled half)")
    ax[0, 1].set(xlabel="journal speed r Ω [m/s]", ylabel="fraction of time stuck",
                 title="sticking (bars: speeds where steady sliding is unstable)")
    ax[0, 2].set(xlabel="time [s]", ylabel="friction torque [mN m]",
                 title=f"torque at r Ω = {ps['r'] * speeds[show]:.3g} m/s")
    _save(fig, ax.flat, req.folder / "linings.png", which="both", fontsize=7)
    rec = _open(req, [rrb.TimeSeriesView(origin="/torque", name="friction torque [N m]"),
                      rrb.TimeSeriesView(origin="/velocity", name="journal sliding velocity [m/s]")],
                f"# Bearing linings on the same shaft\nTable 1's four linings, shaft driven at "
                f"Omega = {speeds[show]:.3g} rad/s (the speed of the largest stick-slip).",
                "linings")
    t = examples["NBR"].t
    recording.log_series(rec, "torque", t, np.column_stack(
        [examples[m].F * ps["r"] for m in TABLE1]), list(TABLE1))
    recording.log_series(rec, "velocity", t, np.column_stack(
        [examples[m].v for m in TABLE1]), list(TABLE1))
    _finish(rec, ps)
    write_signals_parquet(req.folder / "signals.parquet", t, {
        **{f"friction_torque_{m}_Nm": examples[m].F * ps["r"] for m in TABLE1},
        **{f"sliding_velocity_{m}_m_s": examples[m].v for m in TABLE1}})
    amp = {m: max(x["torque_ptp_Nm"] for x in rows[m]["runs"]) for m in TABLE1}
    summary.update({"linings": rows, "duration_s": duration, "c_s_Nms_per_rad": c_s,
                    "ranking_by_largest_torque_amplitude": sorted(amp, key=amp.get),
                    "example_Omega_rad_s": float(speeds[show]),
                    "signals_note": "signals.parquet: all linings at example_Omega_rad_s",
                    "figures": ["linings.png"]})
    return summary


# --- lugre-run: any set, any drive -------------------------------------------------------
DRIVES = {1: "velocity", 2: "force", 3: "pull"}
RUN_SOLVERS = {1: "GeneralizedAlpha", 2: "DOPRI5", 3: "RK44"}
RUN_SET = study_set("lugre-run", [
    _P("torsional", 0.0, "-", "0: mass-spring (m, k, xi); 1: shaft (j, k_s, c_s, r)",
       "which rig", low_open=False, high=1.0),
    _P("drive", 3.0, "-", "1: imposed sliding velocity; 2: applied force/torque; 3: spring "
       "end dragged at Omega (pull test)", "drive program", low=1.0, low_open=False, high=3.0),
    *MASS,
    _P("k", 2.0, "N/m", "Canudas de Wit 1995 pull test", "spring stiffness (mass rig)",
       low_open=False),
    _P("xi", 0.0, "-", "chosen", "damping ratio (mass rig)", low_open=False),
    *SHAFT,
    _P("Omega", 0.1, "m/s or rad/s", "Canudas de Wit 1995 pull test (0.1 m/s)",
       "spring-end speed", low=-math.inf),
    _P("u0", 0.0, "N or N m", "chosen", "applied force/torque offset", low=-math.inf),
    _P("u_amp", 0.0, "N or N m", "chosen", "applied sine amplitude", low=-math.inf),
    _P("u_rate", 0.0, "N/s or N m/s", "chosen", "applied ramp rate", low=-math.inf),
    _P("v_mean", 0.0, "m/s", "chosen", "surface / imposed sliding velocity mean", low=-math.inf),
    _P("v_amp", 0.0, "m/s", "chosen", "its sine amplitude", low=-math.inf),
    _P("n_rpm", 100.0, "rpm", f"{PAPER}: 100, 200, 300 rpm", "frequency of the sine programs",
       low_open=False),
    _P("dt_out", 1e-3, "s", "chosen", "output period"),
    _P("solver", 1.0, "-", "1: GeneralizedAlpha (implicit), 2: DOPRI5 (adaptive), 3: RK44",
       "Exudyn solver", low=1.0, low_open=False, high=3.0),
    _P("h", 2e-4, "s", "measured: accurate to ~1e-6 m on the pull test (findings_lugre.md)",
       "step of GeneralizedAlpha / RK44")])


def run_lugre_run(req: RunRequest) -> dict:
    """One run of either rig with any drive; every parameter from --set."""
    ps = _params(req, RUN_SET)
    summary = _base_summary(ps, req)
    model = _friction(ps, summary)
    torsional = ps["torsional"] >= 0.5
    body = (Oscillator.shaft(ps["j"], ps["c_s"], ps["k_s"], ps["r"]) if torsional
            else Oscillator.mass_spring(ps["m"], ps["k"], ps["xi"]))
    kind = DRIVES[int(round(ps["drive"]))]
    drive = Drive(kind, Omega=ps["Omega"] if kind == "pull" else 0.0, u0=ps["u0"],
                  u_amp=ps["u_amp"], u_rate=ps["u_rate"], v_mean=ps["v_mean"],
                  v_amp=ps["v_amp"], n_rpm=ps["n_rpm"])
    duration = req.duration or 20.0
    dt = ps["dt_out"] * (5 if req.quick else 1)
    solver = RUN_SOLVERS[int(round(ps["solver"]))]
    r = simulate(model, body, drive, duration, dt_out=dt, solver=solver,
                 h=None if solver == "DOPRI5" else ps["h"])
    unit = "rad" if torsional else "m"
    panels = [("sliding velocity [m/s]", r.v), ("friction force [N]", r.F), ("z [µm]", r.z * 1e6)]
    if r.q is not None:
        panels.insert(0, (f"{body.label} [{unit}]", r.q))
    fig, ax = _grid(len(panels), 1, w=9.0, h=2.3, sharex=True)
    for a, (label, y) in zip(ax[:, 0], panels):
        a.plot(r.t, y, lw=0.8)
        a.set(ylabel=label)
        a.grid(alpha=0.3)
    ax[0, 0].set_title(f"{'shaft' if torsional else 'mass-spring'}, drive: {kind}, {r.solver}")
    ax[-1, 0].set_xlabel("time [s]")
    fig.tight_layout()
    save_figure(fig, req.folder / "run.png")
    rec = _open(req, [rrb.TimeSeriesView(origin=f"/{name}", name=name) for name in
                      ("velocity", "friction", "z")],
                f"# lugre-run\n{'shaft' if torsional else 'mass-spring'}, drive {kind}, "
                f"{r.solver}.", "lugre-run")
    recording.log_series(rec, "velocity", r.t, r.v, "sliding velocity [m/s]")
    recording.log_series(rec, "friction", r.t, r.F, "friction force [N]")
    recording.log_series(rec, "z", r.t, r.z * 1e6, "z [µm]")
    _finish(rec, ps)
    write_signals_parquet(req.folder / "signals.parquet", r.t, r.signals(unit))
    z_ratio = float(np.max(np.abs(r.z)) / model.z_bound())
    if z_ratio > 1.0:  # the exact solution cannot; the trapezoidal rule is not L-stable
        summary.setdefault("warnings", []).append(
            f"|z| exceeded its bound Fs/sigma0 by {z_ratio - 1:.2g} (relative): numerical "
            f"overshoot of the implicit trapezoidal step in fast reversals; reduce h")
    v_ref = max(abs(ps["Omega"]) * (ps["r"] if torsional else 1.0), abs(ps["v_mean"]), 1e-3)
    summary.update({"rig": "shaft" if torsional else "mass-spring", "drive": kind,
                    "solver": r.solver, "solver_info": r.info, "sim_wall_s": r.wall_s,
                    "max_abs_z_over_bound": z_ratio,
                    "stick_fraction": stick_fraction(r.t, r.v, v_ref),
                    "peak_friction_N": float(np.max(np.abs(r.F))), "figures": ["run.png"]})
    return summary


# --- registry ---------------------------------------------------------------------------
_TS = ("summary.json", "run.rrd", "signals.parquet")
for _exp in [
    Experiment("lugre-stribeck-curves", "002 Fig. 5: g(v) and friction coefficient, 4 linings",
               "lugre", run_stribeck_curves, lambda: STRIBECK_SET, None,
               ("stribeck_curves.png", "summary.json", "run.rrd")),
    Experiment("lugre-transient", "002 Fig. 6: friction transient at v = 0.1, 0.2, 0.3 m/s",
               "lugre", run_transient, lambda: TRANSIENT_SET, None, ("transient.png",) + _TS),
    Experiment("lugre-presliding", "002 Fig. 7: pre-sliding loops, alpha x rpm",
               "lugre", run_presliding, lambda: PRESLIDING_SET, 1.2, ("presliding_loops.png",) + _TS),
    Experiment("lugre-hysteresis", "002 Fig. 8: friction-velocity hysteresis",
               "lugre", run_hysteresis, lambda: HYSTERESIS_SET, 1.2, ("hysteresis.png",) + _TS),
    Experiment("lugre-breakaway", "002 Fig. 9: break-away force against force rate",
               "lugre", run_breakaway, lambda: BREAKAWAY_SET, None, ("breakaway.png",) + _TS),
    Experiment("lugre-dynamic-response", "002 Fig. 10: response at 100/200/300 rpm, PSD",
               "lugre", run_dynamic_response, lambda: DYNAMIC_SET, 40.0,
               ("dynamic_response.png",) + _TS),
    Experiment("lugre-vs-stribeck", "002 sec. 4: LuGre against the static Stribeck law, shaft",
               "lugre", run_lugre_vs_stribeck, lambda: COMPARE_SET, 60.0,
               ("lugre_vs_stribeck.png",) + _TS),
    Experiment("lugre-linings", "The four linings of Table 1 on the same shaft: stick-slip vs speed",
               "lugre", run_linings, lambda: LININGS_SET, 40.0, ("linings.png",) + _TS),
    Experiment("lugre-run", "LuGre rig (mass or shaft), any drive and parameter set",
               "lugre", run_lugre_run, lambda: RUN_SET, 20.0, ("run.png",) + _TS),
]:
    register(_exp)
