"""How the stern-bearing rig's runs and studies look: figures (matplotlib, no pyplot) and Rerun
recordings.

The *view* of a :class:`rig.run.Run` of this rig (``rig.run.VIEWS``): :func:`figure`,
:func:`blueprint`, :func:`record`. Then one figure (and recording) per study of
``rig.stern_bearing.studies``; they draw what the studies computed and compute nothing that
is measured.
"""
from __future__ import annotations

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from matplotlib.colors import TwoSlopeNorm

from models import stern_bearing as sb
from rig import recording as rec_
from rig.figures import new_figure
from rig.signals import magnitude_spectrum_db

COLORS = {"num": "tab:red", "slip": "tab:blue", "stick-slip": "black", "linear": "tab:blue",
          "second": "tab:green"}
SHOWN_S = 5.0  # the time histories show the last 5 s


def steady_from(run) -> float:
    """Start of the steady part of a run (s): the study's choice, else the last fifth."""
    return float(run.context.get("steady_from_s", run.time_s[0] + 0.8 * run.duration_s))


# --- the view of one run -----------------------------------------------------------------------

def figure(run, overlays=()):
    """The whole run (displacements, forces), then x, y, x' over the last 5 s and the steady
    phase portrait; ``overlays`` (dicts t, x, y, vx, label, color) are drawn on the last four."""
    fig, axs = new_figure(4, 2, width=11.0, height=11.0)
    gs = axs[0, 0].get_gridspec()
    for ax in axs[:2].flat:
        ax.remove()
    top, mid = fig.add_subplot(gs[0, :]), fig.add_subplot(gs[1, :])
    t = run.time_s
    top.plot(t, run["x_m"], lw=0.6, label="x")
    top.plot(t, run["y_m"], lw=0.6, label="y")
    top.set_ylabel("displacement [m]")
    top.set_title("whole run: from the perturbed equilibrium to the limit cycle", fontsize=9)
    mid.plot(t, run["normal_force_N"], lw=0.6, label="N")
    mid.plot(t, run["friction_force_N"], lw=0.6, label="friction")
    mid.set_ylabel("force [N]")
    mid.set_xlabel("t [s]")
    for ax in (top, mid):
        ax.legend(fontsize=8, loc="upper left")
        ax.grid(alpha=0.3)
    _window_axes(axs[2:], run, overlays)
    p = run.params
    fig.suptitle(f"{run.title}\nmu = {p['mu']:g}, F = {p['F']:g} N, k_nl = {p['k_nl']:g} N/m^3, "
                 f"v_b = {p['v_b']:g} m/s (linear critical mu {_critical_mu(run):.3f})", fontsize=10)
    fig.tight_layout()
    return fig


def _critical_mu(run) -> float:
    return sb.critical_mu(**sb.params_args(run.params, sb.critical_mu))


def _window_axes(axs, run, overlays) -> None:
    """x, y, x' over the last :data:`SHOWN_S` and the phase portrait x' over x on a 2 x 2 grid."""
    t = run.time_s
    sel = t >= t[-1] - SHOWN_S
    v_b = run.params["v_b"]
    for ax, (key, ov_key, lab) in zip(axs.flat[:3], [("x_m", "x", "x [m]"), ("y_m", "y", "y [m]"),
                                                    ("vx_m_s", "vx", "x' [m/s]")]):
        ax.plot(t[sel], run[key][sel], color=COLORS["num"], lw=0.8, label="numerical (rig)", zorder=4)
        for ov in overlays:
            ax.plot(ov["t"], ov[ov_key], color=ov["color"], lw=2.2, alpha=0.7, label=ov["label"])
        ax.set_xlabel("t [s]")
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    axs[1, 0].axhline(v_b, color="gray", ls=":", lw=1, label="belt speed v_b")
    ax = axs[1, 1]
    ax.plot(run["x_m"][sel], run["vx_m_s"][sel], color=COLORS["num"], lw=0.8, label="numerical (rig)",
            zorder=4)
    for ov in overlays:
        ax.plot(ov["x"], ov["vx"], color=ov["color"], lw=2.2, alpha=0.7, label=ov["label"])
    ax.axhline(v_b, color="gray", ls=":", lw=1)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("x' [m/s]")
    ax.set_title("phase portrait", fontsize=9)
    ax.grid(alpha=0.3)
    axs[0, 0].legend(fontsize=8, loc="upper right")


def blueprint(run=None) -> rrb.Blueprint:
    """Layout of a run's recording: time series left; phase portrait, spectrum, notes right."""
    return rrb.Blueprint(rrb.Horizontal(
        rrb.Vertical(rrb.TimeSeriesView(origin="/displacement", name="x, y [m]"),
                     rrb.TimeSeriesView(origin="/velocity", name="x', y' [m/s]"),
                     rrb.TimeSeriesView(origin="/force", name="N, friction [N]")),
        rrb.Vertical(rrb.Spatial2DView(origin="/phase", name="phase portrait x' over x"),
                     rrb.BarChartView(origin="/spectrum", name="spectrum of y, 0-3 Hz [dB above peak - 60 dB]"),
                     rrb.TextDocumentView(origin="/notes", name="parameters")),
        column_shares=[3, 2]))


def record(run, rec) -> None:
    """Log a run: trajectories, forces, steady phase portrait, spectrum of y, stick events, notes."""
    t = run.time_s
    rec_.log_series(rec, "/displacement", t, np.column_stack([run["x_m"], run["y_m"]]), ["x", "y"])
    rec_.log_series(rec, "/velocity", t, np.column_stack([run["vx_m_s"], run["vy_m_s"]]), ["x'", "y'"])
    rec_.log_series(rec, "/force", t, np.column_stack([run["normal_force_N"], run["friction_force_N"]]),
                    ["N", "friction"])
    t_steady = steady_from(run)
    w = run.window(t_steady)
    x, vx = w["x_m"], w["vx_m_s"]
    # phase portrait in a 2D view, both axes scaled to unit range; the view's y axis points
    # down, so x' is drawn negated
    sx, sv = max(np.ptp(x), 1e-12), max(np.ptp(vx), 1e-12)
    pts = np.column_stack([(x - x.min()) / sx, -(vx - vx.min()) / sv])
    rec.log("/phase/steady", rr.LineStrips2D([pts], colors=[(214, 39, 40)], radii=0.002), static=True)
    rec.log("/phase/axes", rr.TextDocument(
        f"x from {x.min():.4g} to {x.max():.4g} m (left to right); x' from {vx.min():.4g} "
        f"(bottom) to {vx.max():.4g} m/s (top); steady state t >= {t_steady:g} s"), static=True)
    spec = magnitude_spectrum_db(w.time_s, w["y_m"] - w["y_m"].mean(), f_max=3.0)
    top = float(np.max(spec.level_db))
    # bars grow from zero, so the chart shows the level above (peak - 60 dB)
    rec_.log_spectrum(rec, "/spectrum", spec.freqs_hz, np.clip(spec.level_db - (top - 60.0), 0.0, None))
    rec.log("/spectrum/axes", rr.TextDocument(f"x: 0 to 3 Hz; bar height: dB above {top - 60:.1f} dB "
                                              f"re 1 m (peak {top:.1f} dB)"), static=True)
    starts = np.flatnonzero(np.diff(run["stick"].astype(int)) == 1)[:200]
    if len(starts):
        rec_.log_events(rec, "/events", t[starts], ["stick begins"] * len(starts))
    measured = "\n".join(f"- {k}: {v}" for k, v in run.measured.items())
    rec_.log_markdown(rec, "/notes", f"# {run.title}\n\ncritical mu (linear) = {_critical_mu(run):.4f}\n\n"
                      + (f"{measured}\n\n" if measured else "") + run.params.to_markdown())


# --- shaft-stability-map (Figs. 4-5) -----------------------------------------------------------

def stability_map_figure(mu, F, lam, k_nl, c1):
    """Real and imaginary parts of the eigenvalues over (mu, F) (3D) and the largest real part."""
    fig, axs = new_figure(1, 3, width=15.0, height=4.8)
    MU, FF = np.meshgrid(mu, F)
    step = max(1, len(mu) // 50)
    sl = (slice(None, None, step), slice(None, None, step))
    im = np.sort(np.abs(lam.imag), axis=-1)[..., ::2]  # the two distinct |Im| values
    for col, (surfaces, zlabel, title) in enumerate([
            ([(lam[..., 0].real, "tab:red"), (lam[..., 1].real, "tab:blue")], "Re lambda [1/s]",
             "(a) real parts (two largest)"),
            ([(im[..., 0], "tab:green"), (im[..., 1], "tab:purple")], "|Im lambda| [rad/s]",
             "(b) imaginary parts: the modes merge")]):
        axs[0, col].remove()
        ax = fig.add_subplot(1, 3, col + 1, projection="3d")
        for z, color in surfaces:
            ax.plot_surface(MU[sl], FF[sl], z[sl], color=color, alpha=0.55, lw=0)
        ax.set_xlabel("mu")
        ax.set_ylabel("F [N]")
        ax.set_zlabel(zlabel)
        ax.set_title(title)
    ax = axs[0, 2]
    mr = lam[..., 0].real
    norm = TwoSlopeNorm(vmin=min(float(np.nanmin(mr)), -1e-3), vcenter=0.0,
                        vmax=max(float(np.nanmax(mr)), 1e-3))
    pc = ax.pcolormesh(mu, F, mr, cmap="RdBu_r", norm=norm, shading="auto")
    ax.contour(mu, F, mr, levels=[0.0], colors="k", linewidths=1.5)
    fig.colorbar(pc, ax=ax, label="largest Re lambda [1/s]")
    ax.set_xlabel("mu")
    ax.set_ylabel("F [N]")
    ax.set_title("(c) largest real part; black: Re = 0 (critical curve)")
    fig.suptitle(f"Eigenvalues over the (mu, F) plane, k_nl = {k_nl:g} N/m^3, c1 = {c1:g} N s/m", fontsize=10)
    fig.tight_layout()
    return fig


def stability_map_blueprint() -> rrb.Blueprint:
    return rrb.Blueprint(rrb.Horizontal(rrb.Spatial2DView(origin="/map/k_nl_0", name="k_nl = 0"),
                                        rrb.Spatial2DView(origin="/map/k_nl_5", name="k_nl = 5"),
                                        rrb.Vertical(rrb.TextDocumentView(origin="/notes"),
                                                     rrb.TextDocumentView(origin="/parameters"))))


def record_stability_maps(rec, maps: dict, notes: str) -> None:
    """The largest real part over (mu, F) per k_nl (``maps``: k_nl -> eigenvalues) as images."""
    for k_nl, lam in maps.items():
        tag = f"k_nl_{k_nl:g}"
        img = lam[..., 0].real[::-1, :]  # F upward
        lim = float(np.max(np.abs(img)))
        rec.log(f"/map/{tag}", rr.DepthImage(img.astype(np.float32), meter=1.0, colormap="turbo",
                                             depth_range=(-lim, lim)), static=True)
        rec.log(f"/map/{tag}/axes", rr.TextDocument("largest Re lambda (hover for value); x: mu 0 to 2 "
                                                    "(left to right), y: F 0.25 (bottom) to 50 N (top)"),
                static=True)
    rec_.log_markdown(rec, "/notes", notes)


# --- shaft-critical-curves (Figs. 6-9) ---------------------------------------------------------

CURVE_TITLES = {"fig6_mu_F_knl": "Fig. 6: mu-F, c1 = {c1:g} N s/m", "fig7_mu_F_c1": "Fig. 7: mu-F, k_nl = 5 N/m^3",
                "fig8_mu_c1_F": "Fig. 8: mu-c1, k_nl = 5 N/m^3", "fig9_mu_c1_knl": "Fig. 9: mu-c1, F = 5 N"}


def critical_curves_figure(families: dict, c1: float):
    """The four families of critical curves (name -> (axis name, axis, {label: mu_c}))."""
    fig, axs = new_figure(2, 2, width=11.0, height=8.0)
    for ax, (name, (axis, x, curves)) in zip(axs.flat, families.items()):
        for label, mc in curves.items():
            ax.plot(x, mc, lw=1.6, label=label)
        ax.set_xlabel("F [N]" if axis == "F" else "c1 [N s/m]")
        ax.set_ylabel("critical mu")
        ax.set_title(CURVE_TITLES[name].format(c1=c1) + " (above: unstable)", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def critical_curves_blueprint() -> rrb.Blueprint:
    views = [rrb.TimeSeriesView(origin=f"/{name}", name=title.format(c1=0.1).split(",")[0])
             for name, title in CURVE_TITLES.items()]
    return rrb.Blueprint(rrb.Vertical(rrb.Horizontal(*views[:2]), rrb.Horizontal(*views[2:]),
                                      rrb.Horizontal(rrb.TextDocumentView(origin="/notes"),
                                                     rrb.TextDocumentView(origin="/parameters")),
                                      row_shares=[4, 4, 1]))


def record_critical_curves(rec, families: dict) -> None:
    """Every curve over one shared timeline, the grid index (its mapping in the notes)."""
    for name, (_axis, _x, curves) in families.items():
        for label, mc in curves.items():
            ok = np.isfinite(mc)
            rec.send_columns(f"/{name}/{label.replace(' ', '')}",
                             indexes=[rr.TimeColumn("grid_index", sequence=np.flatnonzero(ok))],
                             columns=rr.Scalars.columns(scalars=mc[ok]))
    F, c1 = families["fig6_mu_F_knl"][1], families["fig8_mu_c1_F"][1]
    rec_.log_markdown(rec, "/notes", "Critical friction coefficient (largest Re lambda = 0) over the "
                      f"timeline `grid_index` i: Figs. 6-7 F = {F[0]:g} + {F[1] - F[0]:.4g} i N, "
                      f"Figs. 8-9 c1 = {c1[1] - c1[0]:.4g} i N s/m (i = 0..{len(F) - 1}).")


# --- shaft-kbm-amplitudes (Figs. 10-11) --------------------------------------------------------

def kbm_overlay(kbm, t, t_peak, label, color) -> dict:
    """The KBM limit cycle as a harmonic on ``t``, its x maximum put at ``t_peak`` (phase aligned)."""
    X1, X2 = kbm.amplitude[-1]
    ph = np.exp(1j * kbm.frequency * (t - t_peak))
    rot = np.conj(X1) / abs(X1) if abs(X1) > 0 else 1.0  # turns X1 real: x peaks at t_peak
    Z = kbm.second * rot ** 2
    x = kbm.offset[-1, 0] + (X1 * rot * ph + Z[0] * ph ** 2).real
    y = kbm.offset[-1, 1] + (X2 * rot * ph + Z[1] * ph ** 2).real
    vx = (1j * kbm.frequency * (X1 * rot * ph + 2 * Z[0] * ph ** 2)).real
    return {"t": t, "x": x, "y": y, "vx": vx, "label": label, "color": color}


KBM_LABELS = {"slip": ("KBM, sgn = 1 (pure slip)", COLORS["slip"]),
              "stick-slip": ("KBM, variable sgn (stick-slip)", COLORS["stick-slip"]),
              "second": ("KBM + 2nd harmonic (beyond the paper)", COLORS["second"])}


def kbm_figure(run, kbms: dict, fig_no: int):
    """Fig. 10/11: the rig's last 5 s and phase portrait with the KBM limit cycles
    (``kbms``: ``slip``, ``stick-slip``, optionally ``second``) phase-aligned to it."""
    w = run.window(run.time_s[-1] - SHOWN_S)
    t_peak = w.time_s[int(np.argmax(w["x_m"]))]
    overlays = [kbm_overlay(k, w.time_s, t_peak, *KBM_LABELS[key]) for key, k in kbms.items()]
    fig, axs = new_figure(2, 2, width=11.0, height=7.0)
    _window_axes(axs, run, overlays)
    p = run.params
    fig.suptitle(f"Fig. {fig_no}: mu = {p['mu']:g}, F = {p['F']:g} N, k_nl = {p['k_nl']:g}, "
                 f"v_b = {p['v_b']:g} m/s; numerical: {run.measured['regime']} (KBM phase-aligned "
                 "to the rig)", fontsize=10)
    fig.tight_layout()
    return fig


# --- shaft-linear-vs-numerical (Fig. 12) -------------------------------------------------------

def fig12_figure(F, mu, unstable_num, conflict, F_fine, mc_lin, mc_num, dot, p):
    """Fig. 12: stability in the (F, mu) plane, linear against numerical, and the red dot run."""
    fig, axs = new_figure(2, 2, width=12.0, height=8.0)
    ax = axs[0, 0]
    FF, MM = np.meshgrid(F, mu, indexing="ij")
    st = unstable_num
    ax.scatter(FF[~st], MM[~st], s=14, c="tab:green", marker="o", label="numerical: decays")
    ax.scatter(FF[st], MM[st], s=14, c="tab:red", marker="s", label="numerical: limit cycle")
    ax.scatter(FF[conflict], MM[conflict], s=90, facecolors="none", edgecolors="k", lw=1.5,
               label=f"conflict: linear and numerical disagree ({int(conflict.sum())} points)")
    ax.plot(F_fine, mc_lin, color=COLORS["linear"], lw=2, label="linear critical curve")
    ax.plot(F, mc_num, "x--", color="tab:red", lw=1.2, label="numerical boundary (bisected)")
    ax.plot([p["F"]], [p["mu"]], "o", color="red", ms=9, mec="k", label=f"red dot F={p['F']:g}, mu={p['mu']:g}")
    ax.set_xlabel("F [N]")
    ax.set_ylabel("mu")
    ax.set_title(f"(a) stability in the mu-F plane, k_nl = {p['k_nl']:g} N/m^3", fontsize=9)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3)
    t = dot.time_s
    axs[0, 1].plot(t, dot["y_m"], color=COLORS["num"], lw=0.6)
    axs[0, 1].set_xlabel("t [s]")
    axs[0, 1].set_ylabel("y [m]")
    axs[0, 1].set_title("(b) red dot: vertical displacement from the perturbed equilibrium", fontsize=9)
    w = dot.window(t[-1] - SHOWN_S)
    axs[1, 0].plot(w.time_s, w["vx_m_s"], color=COLORS["num"], lw=0.8)
    axs[1, 0].axhline(p["v_b"], color="gray", ls=":")
    axs[1, 0].set_xlabel("t [s]")
    axs[1, 0].set_ylabel("x' [m/s]")
    axs[1, 0].set_title("(c) red dot: steady horizontal velocity", fontsize=9)
    w = dot.window(steady_from(dot))
    axs[1, 1].plot(w["x_m"], w["vx_m_s"], color=COLORS["num"], lw=0.8)
    axs[1, 1].set_xlabel("x [m]")
    axs[1, 1].set_ylabel("x' [m/s]")
    axs[1, 1].set_title("(d) red dot: phase portrait", fontsize=9)
    for ax in axs.flat:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


# --- shaft-amplitudes (Figs. 13-16) ------------------------------------------------------------

UNITS = {"mu": "-", "c1": "N s/m", "F": "N", "k_nl": "N/m^3"}
SERIES = [("numerical", (214, 39, 40)), ("kbm_slip", (31, 119, 180)), ("kbm_stick_slip", (200, 200, 200))]


def amplitudes_figure(sweeps: dict, base, t_steady: float):
    """Figs. 13-16: x and y amplitudes over each swept parameter, rig and both KBM variants.

    ``sweeps`` is the study's measured table: name -> rows with ``value``, ``numerical``,
    ``kbm_slip`` and ``kbm_stick_slip`` (each a dict of amplitudes, m).
    """
    fig, axs = new_figure(2, 4, width=16.0, height=7.0)
    for col, (name, rows) in enumerate(sweeps.items()):
        xs = [r["value"] for r in rows]
        for row, coord in enumerate(("x", "y")):
            ax = axs[row, col]
            ax.plot(xs, _column(rows, "numerical", coord), "o-", color=COLORS["num"], lw=1,
                    label="numerical (rig)")
            for variant, style in (("slip", "s--"), ("stick-slip", "^-")):
                ax.plot(xs, _column(rows, f"kbm_{variant.replace('-', '_')}", coord), style,
                        color=COLORS[variant], lw=1.6, label=f"KBM {variant}")
            ax.set_xlabel(f"{name} [{UNITS[name]}]")
            ax.set_ylabel(f"{'horizontal' if coord == 'x' else 'vertical'} amplitude [m]")
            ax.set_yscale("log")
            ax.grid(alpha=0.3, which="both")
        axs[0, col].set_title(f"Fig. {13 + col}: amplitudes over {name}", fontsize=9)
    axs[0, 0].legend(fontsize=7)
    fig.suptitle(f"Limit-cycle amplitudes (half peak-to-peak, t > {t_steady:g} s); base: mu = {base['mu']:g}, "
                 f"F = {base['F']:g} N, k_nl = {base['k_nl']:g}, c1 = {base['c1']:g}, v_b = {base['v_b']:g} m/s",
                 fontsize=10)
    fig.tight_layout()
    return fig


def _column(rows, series, coord) -> np.ndarray:
    return np.array([(r[series] or {}).get(coord, np.nan) for r in rows], float)


def amplitudes_blueprint(names) -> rrb.Blueprint:
    views = [rrb.TimeSeriesView(origin=f"/{name}", name=f"amplitudes over {name}") for name in names]
    return rrb.Blueprint(rrb.Grid(*views, rrb.TextDocumentView(origin="/notes"),
                                  rrb.TextDocumentView(origin="/parameters")))


def record_amplitudes(rec, sweeps: dict) -> None:
    """Amplitudes over each sweep on one shared timeline (the point index), mapping in the notes."""
    mapping = []
    for name, rows in sweeps.items():
        idx = rr.TimeColumn("sweep_index", sequence=np.arange(len(rows)))
        mapping.append(f"- {name}: " + ", ".join(f"{i} = {r['value']:g}" for i, r in enumerate(rows)))
        for coord in ("x", "y"):
            for series, color in SERIES:
                entity = f"/{name}/{series}_{coord}"
                rec.log(entity, rr.SeriesLines(names=f"{series} ({coord})", colors=[color],
                                               widths=[1.0 if coord == "x" else 2.5]), static=True)
                rec.send_columns(entity, indexes=[idx],
                                 columns=rr.Scalars.columns(scalars=_column(rows, series, coord)))
    rec_.log_markdown(rec, "/notes", "Amplitudes [m] (half peak-to-peak) over each swept parameter; "
                      "timeline `sweep_index`:\n\n" + "\n".join(mapping))
