"""Figures and Rerun recordings of the LuGre rig: the view of one run (``figure``,
``blueprint``, ``record``: :data:`rig.run.VIEWS`; the animated body in
:mod:`rig.lugre.animation`) and those of the studies of :mod:`rig.lugre.studies`, each drawn
from the data its study computed.

Each study ``X`` has ``X_figure(data) -> Figure``, ``X_views() -> list of rerun views`` and
``X_record(rec, data)``, where ``data`` is the dict its study in :mod:`rig.lugre.studies`
computed (units as in the signal names: s, m, m/s, N, N m).
Figures are matplotlib ``Figure`` objects without pyplot (:func:`rig.figures.new_figure`).
Curves that are not over time go on charts (:func:`plot_curves`, :class:`rig.recording.Chart`):
2D views with axes in their units and a legend.
"""
from __future__ import annotations

import math

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from models.friction_materials import MATERIAL_NAMES, TABLE1
from rig import recording
from rig.figures import new_figure
from rig.lugre import animation
from rig.lugre.parameters import ALPHAS, RPMS, SPEEDS

COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd"]
_COLOR_NAMES = ["blue", "orange", "green", "red", "purple", "brown", "pink", "grey"]


# --- shared --------------------------------------------------------------------------
def _grid(n_rows, n_cols, w=5.0, h=3.4, **kw):
    """A figure of n_rows x n_cols panels of w x h inches each."""
    return new_figure(n_rows, n_cols, width=w * n_cols, height=h * n_rows, **kw)


def _finish(fig, axes, which: str = "major", **legend):
    """Grid (``which`` lines) and legend on each of ``axes``, then lay ``fig`` out."""
    for a in axes:
        a.grid(alpha=0.3, which=which)
        a.legend(**legend)
    fig.tight_layout()
    return fig


def study_blueprint(views, title: str):
    """The views of a study beside its notes and parameters documents."""
    return rrb.Blueprint(rrb.Horizontal(rrb.Vertical(*views), rrb.Vertical(
        rrb.TextDocumentView(origin="/notes", name=title),
        rrb.TextDocumentView(origin="/parameters", name="parameters")), column_shares=[3, 1]),
        collapse_panels=True)


def _canvas(rows: int) -> dict:
    """Canvas of a chart in a study's layout of ``rows`` views (about its panel's pixels in
    a 1600 x 1000 window)."""
    return dict(width=1000.0, height=max(120.0, 900.0 / max(rows, 1) - 125.0))


def chart(x_label: str, y_label: str, x_range=(0.0, 1.0), y_range=(0.0, 1.0), rows: int = 3,
          **kw) -> recording.Chart:
    """A chart of a study's layout (axes ranges default to a placeholder for the blueprint)."""
    return recording.Chart(tuple(x_range), tuple(y_range), x_label, y_label, **{**_canvas(rows), **kw})


def series_view(origin: str, name: str):
    """A time-series view of a study, opening on the whole record."""
    return recording.series_view(origin, name)


def chart_view(origin: str, name: str, rows: int = 3) -> rrb.Spatial2DView:
    """The 2D view of a chart at ``origin`` in a study layout of ``rows`` views."""
    return chart("", "", rows=rows).view(origin, name)


def plot_curves(rec, entity: str, curves, names, x_label: str, y_label: str, rows: int = 3,
                log_x: bool = False, log_y: bool = False) -> recording.Chart:
    """Curves (x, y) on one chart with axes in their units and a legend of ``names``, in a
    study layout of ``rows`` views."""
    xs = np.concatenate([np.asarray(x, float) for x, _ in curves])
    ys = np.concatenate([np.asarray(y, float) for _, y in curves])
    xs, ys = xs[np.isfinite(xs)], ys[np.isfinite(ys)]
    x_range = (float(xs.min()), float(xs.max())) if log_x else recording.padded(xs.min(), xs.max(), 0.0)
    y_range = (float(ys.min()), float(ys.max())) if log_y else recording.padded(ys.min(), ys.max())
    c = chart(x_label, y_label, x_range, y_range, rows, log_x=log_x, log_y=log_y)
    c.log_axes(rec, entity)
    entries = []
    for i, ((x, y), name) in enumerate(zip(curves, names)):
        color = recording.PALETTE[i % len(recording.PALETTE)]
        # the name is a label ("100 rpm", "NBR (nitrile rubber)"): escaped as a path part, as
        # Rerun reads it anyway, but without its warning per unescaped character
        c.log_line(rec, f"{entity}/{rr.escape_entity_path_part(name)}", x, y, color, 1.5, name)
        entries.append((name, color))
    c.log_legend(rec, f"{entity}/legend", entries)
    return c


def log_notes(rec, notes: list) -> None:
    """The notes document of a recording."""
    recording.log_markdown(rec, "notes", "\n".join(notes))


# --- one run (rig.run.VIEWS) ----------------------------------------------------------
#: What a live viewer shows while the rig is solved (rig.viewer.LiveStream): the ODE1 state.
LIVE = {"state": ("state: coordinate, rate, bristle z (velocity drive: z only)", [])}


def _panels(run):
    panels = [("sliding velocity [m/s]", run["sliding_velocity_m_s"]),
              ("friction force [N]", run["friction_force_N"])]
    if "z_m" in run.signals:
        panels.append(("z [µm]", run["z_m"] * 1e6))
    coordinate = run.context.get("coordinate")
    if coordinate:
        name, unit = coordinate.split("_")
        panels.insert(0, (f"{name} [{unit}]", run[coordinate]))
    return panels


def _what(run) -> str:
    c = run.context
    body = "shaft" if c.get("body") == "shaft" else "mass-spring"
    return f"{body}, drive: {c.get('drive')}, {c.get('solver')}"


def figure(run):
    """Time histories of one run: coordinate, sliding velocity, friction, z."""
    panels = _panels(run)
    fig, ax = new_figure(len(panels), 1, width=9.0, height=2.3 * len(panels), sharex=True)
    for a, (label, y) in zip(ax[:, 0], panels):
        a.plot(run.time_s, y, lw=0.8)
        a.set(ylabel=label)
        a.grid(alpha=0.3)
    ax[0, 0].set_title(f"{run.title}\n{_what(run)}", fontsize=10)
    ax[-1, 0].set_xlabel("time [s]")
    fig.tight_layout()
    return fig


def mechanism(run, rec, root: str = "/mechanism") -> None:
    """The animated body with its bristles under ``root`` (:mod:`rig.lugre.animation`)."""
    animation.animate(rec, run, root)


def mechanism_view(run, root: str = "/mechanism", name: str = ""):
    """The 2D view of :func:`mechanism`, or None for a run without a body to draw."""
    sc = animation.scene(run)
    return animation.view(sc, root, name) if sc else None


#: The time series of a comparison (rig.compare): key, title, signal, scale.
COMPARE = [("velocity", "sliding velocity [m/s]", "sliding_velocity_m_s", 1.0),
           ("friction", "friction force [N]", "friction_force_N", 1.0), ("z", "z [µm]", "z_m", 1e6),
           ("x", "x [m]", "x_m", 1.0), ("theta", "theta [rad]", "theta_rad", 1.0)]


def blueprint(run):
    """Velocity (stick phases as a red band), friction and z; the animated body with its
    bristles; the notes and parameters of the run."""
    names = ["velocity", "friction"] + (["z"] if "z_m" in run.signals else [])
    titles = {"velocity": "sliding velocity [m/s] (red band: stuck)", "friction": "friction force [N]",
              "z": "bristle deflection z [µm]"}
    span = (float(run.time_s[0]), float(run.time_s[-1]))
    series = [recording.series_view(f"/{n}", titles[n], span) for n in names]
    view = mechanism_view(run)
    side = [view] if view else []
    return rrb.Blueprint(rrb.Horizontal(rrb.Vertical(*series), rrb.Vertical(
        *side, rrb.Tabs(rrb.TextDocumentView(origin="/notes", name="lugre-run"),
                        rrb.TextDocumentView(origin="/parameters", name="parameters")),
        row_shares=[2 if run.context.get("body") == "mass" else 3, 2][-len(side) - 1:]), column_shares=[3, 2]),
        collapse_panels=True)


def record(run, rec) -> None:
    """Log one run: sliding velocity (stick phases as a band), friction force, z, the
    animated body; notes and parameters."""
    t = run.time_s
    v = run["sliding_velocity_m_s"]
    stuck = animation.stuck(run)
    recording.log_series(rec, "velocity", t, v, "sliding velocity [m/s]")
    recording.log_band(rec, "velocity/stuck", t, v, stuck, "stuck")
    recording.log_series(rec, "friction", t, run["friction_force_N"], "friction force [N]")
    if "z_m" in run.signals:
        recording.log_series(rec, "z", t, run["z_m"] * 1e6, "z [µm]")
    recording.log_phases(rec, "/events", t, stuck)
    mechanism(run, rec)
    from rig.lugre.measures import MEASURES
    from rig.readout import markdown_table
    log_notes(rec, [f"**{run.title}**\n", markdown_table(run.measured, MEASURES["lugre-run"]), "", _what(run) + ".",
                    *run.notes])
    recording.log_markdown(rec, "parameters", run.params.to_markdown())


# --- 5.1 ------------------------------------------------------------------------------
def stribeck_curves_figure(d):
    fig, ax = _grid(1, 2)
    for i, mat in enumerate(TABLE1):
        ax[0, 0].plot(d["v"], d["mu"][mat], color=COLORS[i], label=f"{mat} ({MATERIAL_NAMES[mat]})")
        ax[0, 1].plot(d["v"], d["g_um"][mat], color=COLORS[i], label=mat)
    ax[0, 0].set(xlabel="sliding velocity v [m/s]", ylabel="friction coefficient F/Fn [-]",
                 title="steady friction, eq. (5)")
    ax[0, 1].set(xlabel="sliding velocity v [m/s]", ylabel="g(v) [µm]",
                 title=f"g(v) = (Fc+(Fs-Fc)e^-(v/vs)^2)/σ0, σ0 = {d['sigma0']:g} N/m")
    return _finish(fig, ax[0], fontsize=7)


def stribeck_curves_views():
    return [chart_view("/mu", "steady friction coefficient, eq. (5)", rows=2),
            chart_view("/g", "g(v) = (Fc + (Fs - Fc) exp(-(v/vs)^2)) / sigma0", rows=2)]


def stribeck_curves_record(rec, d):
    v, names = d["v"], [f"{m} ({MATERIAL_NAMES[m]})" for m in TABLE1]
    plot_curves(rec, "/mu", [(v, d["mu"][m]) for m in TABLE1], names, "sliding velocity v [m/s]",
                "friction coefficient F/Fn [-]", rows=2)
    plot_curves(rec, "/g", [(v, d["g_um"][m]) for m in TABLE1], names, "sliding velocity v [m/s]",
                "g(v) [µm]", rows=2)
    log_notes(rec, ["# g(v) and friction coefficient (sec. 5.1)\n" + d["note"]])


# --- 5.2 ------------------------------------------------------------------------------
def _z_rate(d, v):
    return v - np.abs(v) * d["runs"][v]["z_m"] / d["model"].g(v)


def transient_figure(d):
    fig, ax = _grid(1, 2)
    model, Fn = d["model"], d["Fn"]
    t_us = d["runs"][SPEEDS[0]].time_s * 1e6
    for i, v in enumerate(SPEEDS):
        ax[0, 0].plot(t_us, d["runs"][v]["friction_force_N"] / Fn, color=COLORS[i], label=f"v = {v} m/s")
        ax[0, 0].axhline(model.steady_force(v) / Fn, color=COLORS[i], ls=":", lw=0.8)
        ax[0, 1].plot(t_us, _z_rate(d, v), color=COLORS[i], label=f"v = {v} m/s")
    ax[0, 0].set(xlabel="time [µs]", ylabel="friction coefficient F/Fn [-]",
                 title="(a) friction from rest (dotted: eq. 5)")
    ax[0, 1].set(xlabel="time [µs]", ylabel="dz/dt [m/s]", title="(b) bristle velocity dz/dt")
    return _finish(fig, ax[0])


def transient_views():
    return [series_view("/friction", "F/Fn"),
            series_view("/z_rate", "dz/dt [m/s]")]


def transient_record(rec, d):
    t = d["runs"][SPEEDS[0]].time_s
    names = [f"v={v}" for v in SPEEDS]
    recording.log_series(rec, "friction", t, np.column_stack(
        [d["runs"][v]["friction_force_N"] / d["Fn"] for v in SPEEDS]), names)
    recording.log_series(rec, "z_rate", t, np.column_stack([_z_rate(d, v) for v in SPEEDS]), names)
    log_notes(rec, [f"# Friction transient (sec. 5.2)\nImposed sliding velocity, z(0) = 0. "
                    f"The time scale is g(v)/v ~ {d['tau'] * 1e6:.1f} µs: with sigma0 = "
                    f"{d['model'].sigma0:g} N/m the bristles settle within microseconds.", ""])


# --- 5.3 ------------------------------------------------------------------------------
def presliding_figure(d):
    fig, ax = _grid(1, 3)
    for a_i, alpha in enumerate(ALPHAS):
        for n_i, n in enumerate(RPMS):
            x, F = d["loops"][alpha, n]
            ax[0, a_i].plot(x * 1e6, F, color=COLORS[n_i], label=f"{n:g} rpm")
        ax[0, a_i].set(xlabel="displacement x [µm]", ylabel="friction force F [N]",
                       title=f"({'abc'[a_i]}) α = {alpha}: last cycle")
    return _finish(fig, ax[0])


def presliding_views():
    return [chart_view(f"/alpha{a}", f"alpha = {a}: friction force over displacement, last cycle")
            for a in ALPHAS]


def presliding_record(rec, d):
    for a in ALPHAS:
        curves = [(d["loops"][a, n][0] * 1e6, d["loops"][a, n][1]) for n in RPMS]
        plot_curves(rec, f"/alpha{a}", curves, [f"{n:g} rpm" for n in RPMS], "displacement x [µm]",
                    "friction force F [N]")
    log_notes(rec, ["# Pre-sliding (sec. 5.3)\nF_u = alpha Fs sin(2 pi n t / 60) on a free mass; "
                    "curves: friction force against displacement, last cycle."])


# --- 5.4 ------------------------------------------------------------------------------
def hysteresis_figure(d):
    fig, ax = _grid(2, 3)
    model, Fn = d["model"], d["Fn"]
    for v_i, v in enumerate(SPEEDS):
        for n_i, n in enumerate(RPMS):
            vel, F = d["loops"][v, n]
            ax[0, v_i].plot(vel, F / Fn, color=COLORS[n_i], label=f"{n:g} rpm")
            ax[1, v_i].plot(vel, (F - model.steady_force(vel)) / Fn * 1e6, color=COLORS[n_i],
                            label=f"{n:g} rpm")
        vv = np.linspace(0.5 * v, 2.5 * v, 100)
        ax[0, v_i].plot(vv, model.steady_force(vv) / Fn, "k:", lw=1, label="eq. (5)")
        ax[0, v_i].set(xlabel="sliding velocity [m/s]", ylabel="friction coefficient [-]",
                       title=f"({'abc'[v_i]}) v = {v} m/s")
        ax[1, v_i].set(xlabel="sliding velocity [m/s]", ylabel="(F - F_ss(v))/Fn [1e-6]",
                       title="the loop: deviation from eq. (5), magnified")
    return _finish(fig, ax.flat, fontsize=8)


def hysteresis_views():
    return [chart_view(f"/v{v}", f"v = {v} m/s: the loop, F - F_ss(v) over v, last cycle") for v in SPEEDS]


def hysteresis_record(rec, d):
    for v in SPEEDS:
        curves = [(vel, (F - d["model"].steady_force(vel)) / d["Fn"] * 1e6)
                  for vel, F in (d["loops"][v, n] for n in RPMS)]
        plot_curves(rec, f"/v{v}", curves, [f"{n:g} rpm" for n in RPMS], "sliding velocity [m/s]",
                    "(F - F_ss(v))/Fn [1e-6]")
    log_notes(rec, ["# Hysteresis (sec. 5.4)\nImposed v0 = v (sin(2 pi n t/60) + 1.5). The loops "
                    "of friction against velocity are ~1e-5 of Fs wide (see hysteresis.png, top); "
                    "shown here is the loop itself: F - F_ss(v) against v, last cycle."])


# --- 5.5 ------------------------------------------------------------------------------
def breakaway_figure(d):
    rates, ramp, Fs = d["rates"], d["ramp"], d["Fs"]
    fig, ax = _grid(1, 4, w=4.2)
    ax[0, 0].semilogx(rates, [r["breakaway_force_N"] for r in ramp], "o-", color=COLORS[0],
                      label="peak friction (break-away)")
    ax[0, 0].semilogx(rates, [r["applied_force_at_breakaway_N"] for r in ramp], "s--",
                      color=COLORS[1], label="applied force then")
    ax[0, 0].axhline(Fs, color="k", ls=":", lw=1, label="Fs = σ0 g(0)")
    ax[0, 0].set(xlabel="force rate [N/s]", ylabel="force [N]",
                 title="(a) ramp u = rate·t on the free mass")
    for v_i, v_d in enumerate(SPEEDS):
        rows, estimate = d["pull"][str(v_d)], d["critical"][str(v_d)]["linear_estimate_N_per_s"]
        a = ax[0, v_i + 1]
        a.loglog(rates, [r["first_peak_spring_force_N"] for r in rows], "o-", color=COLORS[0],
                 label="spring force at first slip")
        a.loglog(rates, [r["late_peak_spring_force_N"] if r["stick_slip"] else np.nan
                         for r in rows], "s--", color=COLORS[1], label="stick-slip peaks (late)")
        a.loglog(rates, [r["first_peak_friction_N"] for r in rows], "^-", color=COLORS[4],
                 label="peak friction at first slip")
        a.axhline(Fs, color="k", ls=":", lw=1, label="Fs")
        if math.isfinite(estimate) and estimate > 0:
            a.axvline(estimate, color=COLORS[3], ls="--", lw=1,
                      label=f"linear estimate {estimate:.3g} N/s")
        for r in rows:
            if not r["stick_slip"]:
                a.axvspan(r["rate_N_per_s"] / 1.3, r["rate_N_per_s"] * 1.3, color=COLORS[2],
                          alpha=0.15, lw=0)
        a.set(xlabel="force rate k·v_drive [N/s]", ylabel="force [N]",
              title=f"({'bcd'[v_i]}) pull at {v_d} m/s (green: pure sliding)")
    return _finish(fig, ax.flat, which="both", fontsize=7)


def breakaway_views():
    return [series_view("/example/velocity", "slider velocity [m/s]"),
            series_view("/example/friction", "friction force [N]")]


def breakaway_record(rec, d):
    for i, (v_d, r) in enumerate(d["examples"].items()):
        color = [recording.PALETTE[i]]
        recording.log_series(rec, f"example/velocity/v{v_d}", r.time_s, r["sliding_velocity_m_s"],
                             f"v_drive={v_d}", color)
        recording.log_series(rec, f"example/friction/v{v_d}", r.time_s, r["friction_force_N"],
                             f"v_drive={v_d}", color)
    log_notes(rec, ["# Break-away force (sec. 5.5)\n(a) force ramp on a free mass; (b-d) a mass "
                    "on a spring whose end is dragged at v_drive, force rate k v_drive. Shown: the "
                    "pull test at the lowest rate, one series per v_drive.", ""])


# --- 5.6 ------------------------------------------------------------------------------
def dynamic_response_figure(d):
    fig, ax = _grid(2, 2, w=6.0, h=3.6)
    for i, n in enumerate(RPMS):
        r, c = d["runs"][n], COLORS[i]
        t, x, xd = r.time_s, r["x_m"], r["x_dot_m_s"]
        zoom, settled = t >= t[-1] - 3.0, t >= d["t_settled"]
        xk, vk = d["sections"][n]
        ax[0, 0].plot(t[zoom], r["friction_force_N"][zoom], color=c, lw=0.8, label=f"{n:g} rpm")
        ax[0, 1].plot(t[zoom], xd[zoom] * 1e3, color=c, lw=0.8, label=f"{n:g} rpm")
        ax[1, 0].plot(x[settled] * 1e3, xd[settled] * 1e3, color=c, lw=0.6, alpha=0.6)
        ax[1, 0].plot(xk * 1e3, vk * 1e3, "o", color=c, ms=4, label=f"{n:g} rpm section")
        spectrum = d["spectra"][n]
        ax[1, 1].semilogy(spectrum.freqs_hz, spectrum.linear, color=c,
                          label=f"{n:g} rpm: peak {d['peaks'][n]:.2f} Hz")
    ax[0, 0].set(xlabel="time [s]", ylabel="friction force F [N]",
                 title="(a) friction force, last 3 s (F < 0: the surface is faster)")
    ax[0, 1].set(xlabel="time [s]", ylabel="slider velocity [mm/s]", title="(b) velocity, last 3 s")
    ax[1, 0].set(xlabel="x [mm]", ylabel="dx/dt [mm/s]",
                 title="(c) second half: phase portrait, dots: Poincaré section (period 60/n)")
    ax[1, 1].set(xlabel="frequency [Hz]", ylabel="PSD of velocity [(m/s)^2/Hz]",
                 title="(d) power spectral density", xlim=(0, 8))
    top = max(line.get_ydata().max() for line in ax[1, 1].get_lines())
    ax[1, 1].set_ylim(top * 1e-12, top * 10)
    return _finish(fig, ax.flat, fontsize=7)


def dynamic_response_views():
    return [series_view("/friction", "friction force [N]"),
            series_view("/velocity", "slider velocity [m/s]"),
            chart_view("/poincare", "phase portrait of the second half; dots: Poincaré section (period 60/n)")]


def dynamic_response_record(rec, d):
    runs = d["runs"]
    t = runs[RPMS[0]].time_s
    names = [f"{n:g} rpm" for n in RPMS]
    for entity, name in (("friction", "friction_force_N"), ("velocity", "x_dot_m_s")):
        recording.log_series(rec, entity, t, np.column_stack([runs[n][name] for n in RPMS]), names)
    win = t >= d["t_settled"]
    curves = [(1e3 * runs[n]["x_m"][win], 1e3 * runs[n]["x_dot_m_s"][win]) for n in RPMS]
    c = plot_curves(rec, "/poincare", curves, names, "x [mm]", "dx/dt [mm/s]")
    for i, n in enumerate(RPMS):
        xk, vk = d["sections"][n]
        c.log_points(rec, f"/poincare/section_{n:g}rpm", 1e3 * np.asarray(xk), 1e3 * np.asarray(vk),
                     recording.PALETTE[i], 3.5)
    log_notes(rec, ["# Dynamical response (sec. 5.6)\nMass m on spring k = 2 N/m, xi = 0.5, on a "
                    "surface moving at v (sin(2 pi n t/60) + 1.5)."])


# --- LuGre vs Stribeck ----------------------------------------------------------------
def lugre_vs_stribeck_figure(d):
    lg, st, r_j = d["lugre"], d["stribeck"], d["r"]
    fig, ax = _grid(4, 1, w=9.0, h=2.4)
    t = lg.time_s
    zoom = np.abs(t - d["t_stick"]) < 0.4
    for r, name, c in [(lg, "LuGre", COLORS[0]), (st, "static Stribeck eq. (5)", COLORS[1])]:
        ax[0, 0].plot(r.time_s, r["theta_rad"], color=c, label=name)
        ax[1, 0].plot(r.time_s, r["sliding_velocity_m_s"], color=c, lw=0.8, label=name)
        ax[2, 0].plot(r.time_s, r["friction_force_N"] * r_j, color=c, lw=0.8, label=name)
        ax[3, 0].plot(r.time_s[zoom], r["friction_force_N"][zoom] * r_j, color=c, lw=1.0, label=name)
    ax[3, 0].set(ylabel="r F [N m]", xlabel="time [s]",
                 title="zoom: the last re-stick (LuGre bristles ring at sqrt(σ0 r²/j)/2π = "
                       f"{d['ring_Hz']:.3g} Hz)")
    ax[0, 0].plot(t, d["Omega"] * t, "k:", lw=0.8, label="driven end Ω t")
    ax[0, 0].set(ylabel="θ [rad]", xlabel="time [s]", title="shaft driven through k_s at constant speed")
    ax[1, 0].set(ylabel="sliding velocity r dθ/dt [m/s]", xlabel="time [s]")
    ax[2, 0].set(ylabel="friction torque r F [N m]", xlabel="time [s]")
    for a in ax[:3, 0]:
        a.set_xlim(0, d["duration"])
    return _finish(fig, ax.flat, fontsize=7, loc="upper right")


def lugre_vs_stribeck_views():
    return [series_view("/velocity", "sliding velocity [m/s]"),
            series_view("/torque", "friction torque [N m]")]


def lugre_vs_stribeck_record(rec, d):
    lg, st = d["lugre"], d["stribeck"]
    names = ["LuGre", "Stribeck"]
    recording.log_series(rec, "velocity", lg.time_s, np.column_stack(
        [lg["sliding_velocity_m_s"], st["sliding_velocity_m_s"]]), names)
    recording.log_series(rec, "torque", lg.time_s, np.column_stack(
        [lg["friction_force_N"], st["friction_force_N"]]) * d["r"], names)
    log_notes(rec, ["# LuGre vs static Stribeck (sec. 4 comparison)\nTorsional shaft, driven "
                    "end at constant speed, bearing friction at the journal.", ""])


# --- linings --------------------------------------------------------------------------
def linings_figure(d):
    fig, ax = _grid(1, 3, w=5.0)
    for m_i, mat in enumerate(TABLE1):
        row, c = d["linings"][mat], COLORS[m_i]
        band = row["unstable_sliding_speeds_m_s"]
        vj = [x["journal_speed_m_s"] for x in row["runs"]]
        ax[0, 0].semilogx(vj, [x["torque_ptp_Nm"] * 1e3 for x in row["runs"]], "o-", color=c, label=mat)
        text = f"{band[0]:.3g}-{band[1]:.3g} m/s" if band else "none"
        ax[0, 1].semilogx(vj, [x["stick_fraction"] for x in row["runs"]], "o-", color=c,
                          label=f"{mat}: linearly unstable {text}")
        if band:
            ax[0, 1].axvspan(*band, ymin=0.97 - 0.04 * m_i, ymax=1.0 - 0.04 * m_i, color=c,
                             alpha=0.8, lw=0)
        r = d["examples"][mat]
        last = r.time_s >= r.time_s[-1] - 0.25 * d["duration"]
        ax[0, 2].plot(r.time_s[last], r["friction_force_N"][last] * d["r"] * 1e3, color=c, lw=0.8,
                      label=mat)
    ax[0, 0].set(xlabel="journal speed r Ω [m/s]", ylabel="friction torque peak-to-peak [mN m]",
                 title="stick-slip torque amplitude (settled half)")
    ax[0, 1].set(xlabel="journal speed r Ω [m/s]", ylabel="fraction of time stuck [-]",
                 title="sticking (bars: speeds where steady sliding is unstable)")
    ax[0, 2].set(xlabel="time [s]", ylabel="friction torque [mN m]",
                 title=f"torque at r Ω = {d['r'] * d['Omega']:.3g} m/s")
    return _finish(fig, ax.flat, which="both", fontsize=7)


def linings_views():
    return [series_view("/torque", "friction torque [N m]"),
            series_view("/velocity", "journal sliding velocity [m/s]")]


def linings_record(rec, d):
    ex = d["examples"]
    t = ex["NBR"].time_s
    recording.log_series(rec, "torque", t, np.column_stack(
        [ex[m]["friction_force_N"] * d["r"] for m in TABLE1]), list(TABLE1))
    recording.log_series(rec, "velocity", t, np.column_stack(
        [ex[m]["sliding_velocity_m_s"] for m in TABLE1]), list(TABLE1))
    log_notes(rec, [f"# Bearing linings on the same shaft\nTable 1's four linings, shaft driven at "
                    f"Omega = {d['Omega']:.3g} rad/s (the speed of the largest stick-slip).", ""])
