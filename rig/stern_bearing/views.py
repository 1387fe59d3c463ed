"""How the stern-bearing rig's runs and studies look: figures (matplotlib, no pyplot) and Rerun
recordings.

The *view* of a :class:`rig.run.Run` of this rig: :func:`figure`,
:func:`blueprint`, :func:`record`. Then one figure (and recording) per study of
``rig.stern_bearing.studies``; they draw what the studies computed and compute nothing that
is measured.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from matplotlib.colors import TwoSlopeNorm

from models import stern_bearing as sb
from rig import recording as rec_
from rig.figures import new_figure
from rig.signals import magnitude_spectrum_db
from rig.stern_bearing.measures import steady_from

COLORS = {"num": "tab:red", "slip": "tab:blue", "stick-slip": "black", "linear": "tab:blue",
          "second": "tab:green"}
SHOWN_S = 5.0  # the time histories show the last 5 s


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
    top.set_xlabel("t [s]")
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
    return sb.critical_mu(run.params)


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


#: What a live viewer shows while the rig is solved (rig.viewer.LiveStream): sensor -> (title, columns).
LIVE = {"pos": ("slider position [m]", ["x", "y"]), "vel": ("slider velocity [m/s]", ["x'", "y'"]),
        "normal": ("rubber contact force [N]", ["N"])}

#: Canvas sizes (about the pixels of their panels in a 1600 x 1000 window).
CHARTS = {"phase": dict(width=540.0, height=190.0), "spectrum": dict(width=220.0, height=190.0),
          "map": dict(width=460.0, height=560.0), "curves": dict(width=680.0, height=300.0),
          "amplitudes": dict(width=420.0, height=330.0)}


def _phase_chart(x, vx, v_b) -> rec_.Chart:
    return rec_.Chart(rec_.padded(float(np.min(x)), float(np.max(x))),
                      rec_.padded(float(min(np.min(vx), v_b)), float(max(np.max(vx), v_b))),
                      "x [m]", "x' [m/s]", **CHARTS["phase"])


def mechanism_view(run, root: str = "/mechanism", name: str = "") -> rrb.Spatial2DView:
    """The 2D view of the slider drawn by :func:`mechanism` under ``root``."""
    return rec_.mechanism_view(root, name or "slider on the belt: springs k1, k (oblique), rubber k2; red: stuck",
                               *_scene(run).bounds)


#: The time series of a comparison (rig.compare): key, title, signal, scale.
COMPARE = [("x", "x [m]", "x_m", 1.0), ("y", "y [m]", "y_m", 1.0), ("vx", "x' [m/s]", "vx_m_s", 1.0),
           ("normal_force", "N [N]", "normal_force_N", 1.0),
           ("friction_force", "friction [N]", "friction_force_N", 1.0)]


def spectrum(run):
    """The magnitude spectrum of y over the steady part (for a comparison):
    ``(freqs_hz, level_db, unit, what)``."""
    w = run.window(steady_from(run))
    nyquist = 0.5 * run.params["sample_rate"] if "sample_rate" in run.params else 3.0
    spec = magnitude_spectrum_db(w.time_s, w["y_m"] - w["y_m"].mean(), f_max=min(3.0, nyquist))
    return spec.freqs_hz, spec.level_db, "m", "y, steady part"


def blueprint(run=None) -> rrb.Blueprint:
    """Layout of a run's recording: time series left (stick phases as a red band on x'); the
    slider on its belt, the phase portrait with the state at the cursor, the spectrum of y
    and the notes and events right."""
    mech = mechanism_view(run) if run is not None else rrb.Spatial2DView(origin="/mechanism",
                                                                          name="slider on the belt")
    span = (float(run.time_s[0]), float(run.time_s[-1])) if run is not None else None
    return rrb.Blueprint(rrb.Horizontal(
        rrb.Vertical(rec_.series_view("/displacement", "x, y [m]", span),
                     rec_.series_view("/velocity", "x', y' [m/s]; red band: stuck", span),
                     rec_.series_view("/force", "N, friction [N]", span)),
        rrb.Vertical(mech,
                     rec_.Chart((0, 1), (0, 1), "", "", **CHARTS["phase"]).view(
                         "/phase", "phase portrait: red steady orbit, grey belt speed, white state at the cursor"),
                     rrb.Horizontal(
                         rec_.spectrum_chart(3.0, **CHARTS["spectrum"]).view("/spectrum", "spectrum of y (steady)"),
                         rrb.Tabs(rrb.TextDocumentView(origin="/notes", name="summary"),
                                  rrb.TextDocumentView(origin="/parameters", name="parameters"),
                                  rrb.TextLogView(origin="/events", name="events (click: go there)")))),
        column_shares=[3, 2]), collapse_panels=True)


def record(run, rec) -> None:
    """Log a run: trajectories, forces, the animated slider, the steady phase portrait with
    the state at the cursor, the spectrum of y, stick and contact events, notes."""
    t = run.time_s
    stick = np.asarray(run["stick"], bool)
    rec_.log_series(rec, "/displacement", t, np.column_stack([run["x_m"], run["y_m"]]), ["x", "y"])
    rec_.log_series(rec, "/velocity", t, np.column_stack([run["vx_m_s"], run["vy_m_s"]]), ["x'", "y'"])
    rec_.log_band(rec, "/velocity/stuck", t, run["vx_m_s"], stick, "stuck (x' = v_b)")
    rec_.log_series(rec, "/force", t, np.column_stack([run["normal_force_N"], run["friction_force_N"]]),
                    ["N", "friction"])
    rec_.log_phases(rec, "/events", t, stick)
    rec_.log_phases(rec, "/events", t, run["normal_force_N"] <= 0.0, ("contact lost", "contact regained"))
    _record_phase(rec, run)
    f, level, unit, _ = spectrum(run)
    rec_.log_spectrum(rec, "/spectrum", f, level, unit=unit, label="y",
                      chart=rec_.spectrum_chart(3.0, rec_.spectrum_range_db(level, span_db=100.0), unit,
                                                **CHARTS["spectrum"]))
    mechanism(run, rec)
    from rig.readout import markdown_table
    from rig.stern_bearing.measures import MEASURES
    rec_.log_markdown(rec, "/notes", f"**{run.title}**\n\ncritical mu (linear) = {_critical_mu(run):.4f}\n\n"
                      + markdown_table(run.measured, MEASURES["shaft-run"]))
    rec_.log_markdown(rec, "/parameters", run.params.to_markdown())


def _short(v) -> str:
    """A measured value as short text (4 significant digits; a dict as its items)."""
    if isinstance(v, dict):
        return ", ".join(f"{k} {_short(x)}" for k, x in v.items())
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def _record_phase(rec, run) -> None:
    """The steady orbit x' over x, the belt speed, and the state at the time cursor."""
    t_steady = steady_from(run)
    w = run.window(t_steady)
    v_b = run.params["v_b"]
    c = _phase_chart(w["x_m"], w["vx_m_s"], v_b)
    c.log_axes(rec, "/phase")
    c.log_hline(rec, "/phase/belt", v_b, (150, 150, 150), width=1.0)
    c.log_line(rec, "/phase/steady", w["x_m"], w["vx_m_s"], rec_.PALETTE[3], 1.5)
    idx = rec_.frame_indices(run.time_s)
    rec.log("/phase/state", rr.Points2D.from_fields(colors=[(255, 255, 255)], radii=[-4.0]), static=True)
    rec.send_columns("/phase/state", indexes=rec_.time_column(run.time_s[idx]),
                     columns=rr.Points2D.columns(positions=c.points(run["x_m"][idx], run["vx_m_s"][idx])))


# --- the slider on its belt ------------------------------------------------------------------

@dataclass(frozen=True)
class _Scene:
    """Sizes of the drawn slider (m) for one run: the motion is drawn at true scale."""

    unit: float       # the drawing's length scale
    rubber: float     # free (uncompressed) height of the rubber pad
    x_rest: float     # horizontal position of the slider at rest (centre), before x

    @property
    def width(self) -> float:
        return 1.6 * self.unit

    @property
    def height(self) -> float:
        return 0.6 * self.unit

    @property
    def bounds(self):
        return (-1.75 * self.unit, 1.65 * self.unit), (-(self.rubber + self.height + 0.6 * self.unit), 0.6 * self.unit)


def _scene(run) -> _Scene:
    y = run["y_m"]
    unit = max(float(np.max(np.abs(y))), float(np.ptp(run["x_m"])), 1e-3)
    return _Scene(unit, 1.25 * max(float(np.max(y)), 0.0) + 0.3 * unit, 0.0)


def mechanism(run, rec, root: str = "/mechanism") -> None:
    """The slider on its belt under ``root``, frame by frame, at true scale: the belt (its
    marks travel at v_b), the rubber pad k2 (compressed by y; grey and labelled when the
    contact is lost), the horizontal spring k1 to the frame, the oblique spring k at theta,
    the preload F and the friction force on the slider (red while it sticks)."""
    stick = np.asarray(run["stick"], bool)
    sc = _scene(run)
    idx = rec_.frame_indices(run.time_s)
    t = run.time_s[idx]
    x, y = run["x_m"][idx], run["y_m"][idx]
    lost = (run["normal_force_N"] <= 0.0)[idx]
    friction = run["friction_force_N"][idx]
    p = run.params
    u, W, H = sc.unit, sc.width, sc.height
    grey = (150, 150, 150)  # screen coordinates: y down, the belt's surface at 0
    rec.log(f"{root}/belt", rr.Boxes2D(centers=[[0.0, 0.06 * u]], half_sizes=[[1.6 * u, 0.06 * u]],
                                          colors=[grey], radii=[-1.0]), static=True)
    rec_.send_marks(rec, f"{root}/belt/marks", t, (-1.6 * u, 1.6 * u), (0.0, 0.12 * u), 0.2 * u, p["v_b"] * t,
                    colors=[grey], radii=[-1.0])
    rec.log(f"{root}/belt/label", rr.Points2D([[-0.9 * u, 0.22 * u]], radii=[0.0001], colors=[grey],
                                                 labels=[f"belt, v_b = {p['v_b']:g} m/s ->"], show_labels=True),
            static=True)
    # the slider: its bottom rests on the rubber, y below the rubber's free height
    bottom = -(sc.rubber - y)
    centre = np.column_stack([sc.x_rest + x, bottom - H / 2])
    rec_.send_translation(rec, f"{root}/slider", t, centre)
    rec.log(f"{root}/slider/body", rr.Boxes2D(half_sizes=[[W / 2, H / 2]], radii=[-2.0]), static=True)
    colors = np.where(stick[idx, None], rec_.rgba(rec_.STICK_COLOR), rec_.rgba((70, 130, 220)))
    rec.send_columns(f"{root}/slider/body", indexes=rec_.time_column(t), columns=rr.Boxes2D.columns(colors=colors))
    rec.log(f"{root}/slider/label", rr.Points2D([[0.0, -0.05 * u]], radii=[0.0001], show_labels=True), static=True)
    rec.send_columns(f"{root}/slider/label", indexes=rec_.time_column(t), columns=rr.Points2D.columns(
        labels=np.where(stick[idx], "slider: stuck", "slider: slipping"), colors=colors))
    # the rubber pad k2 between belt and slider: compressed, or free with a gap
    top = np.where(lost, -sc.rubber, bottom)
    pad = np.column_stack([sc.x_rest + x, top / 2])
    rubber_color = np.where(lost[:, None], rec_.rgba(grey), rec_.rgba((220, 140, 60)))
    rec.send_columns(f"{root}/rubber", indexes=rec_.time_column(t), columns=rr.Boxes2D.columns(
        centers=pad, half_sizes=np.column_stack([np.full(len(t), 0.3 * W), -top / 2]), colors=rubber_color,
        labels=np.where(lost, "k2 rubber: contact lost", "k2 rubber"), radii=np.full(len(t), -1.5)))
    rec.log(f"{root}/rubber", rr.Boxes2D.from_fields(show_labels=True), static=True)
    # springs: k1 horizontal to the frame at the left, k oblique at theta to an anchor up-left
    wall = -1.6 * u
    left = centre + [-W / 2, 0.0]
    _spring_strips(rec, f"{root}/k1", t, np.column_stack([np.full(len(t), wall), left[:, 1]]), left)
    th = np.deg2rad(p["theta_deg"])
    corner = centre + [-W / 2, -H / 2]
    rest = np.array([sc.x_rest - W / 2, -sc.rubber + float(np.mean(y)) - H])
    anchor = rest - 0.9 * u * np.array([np.cos(th), np.sin(th)])
    _spring_strips(rec, f"{root}/k", t, np.broadcast_to(anchor, corner.shape), corner)
    rec.log(f"{root}/frame", rr.LineStrips2D([[[wall, -sc.rubber - H - 0.2 * u], [wall, -0.05 * u]],
                                                 [anchor - [0.15 * u, 0], anchor + [0.15 * u, 0]]],
                                                colors=[grey], radii=[-2.0]), static=True)
    # loads: the preload F on top, the friction force at the contact
    rec.log(f"{root}/slider/F", rr.Arrows2D(origins=[[0.3 * W, -H / 2 - 0.45 * u]], vectors=[[0.0, 0.4 * u]],
                                               colors=[(230, 230, 230)]), static=True)
    rec.log(f"{root}/slider/F/label", rr.Points2D([[0.3 * W + 0.35 * u, -H / 2 - 0.4 * u]], radii=[0.0001],
                                                     colors=[(230, 230, 230)], labels=[f"F = {p['F']:g} N"],
                                                     show_labels=True), static=True)
    scale = 0.8 * u / max(float(np.max(np.abs(run["friction_force_N"]))), 1e-12)
    rec.log(f"{root}/slider/friction", rr.Arrows2D.from_fields(colors=[(255, 190, 90)], labels=["friction"],
                                                                  show_labels=True), static=True)
    rec.send_columns(f"{root}/slider/friction", indexes=rec_.time_column(t), columns=rr.Arrows2D.columns(
        origins=np.tile([0.0, H / 2], (len(t), 1)), vectors=np.column_stack([scale * friction, np.zeros(len(t))])))


def _spring_strips(rec, entity: str, t, start, end) -> None:
    rec_.send_strips(rec, entity, t, np.stack([np.asarray(start, float), np.asarray(end, float)], axis=1),
                     colors=[(230, 200, 60)], radii=[-1.5], labels=[entity.rsplit("/", 1)[-1]], show_labels=True)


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
        ax.set_xlabel("mu [-]")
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
    ax.set_xlabel("mu [-]")
    ax.set_ylabel("F [N]")
    ax.set_title("(c) largest real part; black: Re = 0 (critical curve)")
    fig.suptitle(f"Eigenvalues over the (mu, F) plane, k_nl = {k_nl:g} N/m^3, c1 = {c1:g} N s/m", fontsize=10)
    fig.tight_layout()
    return fig


#: The grid of ``shaft-stability-map`` (rig.stern_bearing.studies.stability_map), used when the
#: caller does not pass it.
MAP_MU, MAP_F = (0.0, 2.0), (0.25, 50.0)


def stability_map_blueprint() -> rrb.Blueprint:
    chart = _map_chart(np.array(MAP_MU), np.array(MAP_F))
    return rrb.Blueprint(rrb.Horizontal(
        chart.view("/map/k_nl_0", "k_nl = 0: largest Re lambda over (mu, F)"),
        chart.view("/map/k_nl_5", "k_nl = 5 N/m^3: largest Re lambda over (mu, F)"),
        rrb.Vertical(rrb.TextDocumentView(origin="/notes"), rrb.TextDocumentView(origin="/parameters")),
        column_shares=[2, 2, 1]), collapse_panels=True)


def _map_chart(mu, F) -> rec_.Chart:
    return rec_.Chart((float(mu[0]), float(mu[-1])), (float(F[0]), float(F[-1])), "mu [-]", "F [N]",
                      colorbar=True, **CHARTS["map"])


def record_stability_maps(rec, maps: dict, notes: str, mu=None, F=None) -> None:
    """The largest real part over (mu, F) per k_nl (``maps``: k_nl -> eigenvalues (nF, nmu,
    4)) as images on mu and F axes, with a colour bar in 1/s and the critical curve Re = 0
    (``mu``, ``F``: the grid; default the study's, :data:`MAP_MU` x :data:`MAP_F`)."""
    for k_nl, lam in maps.items():
        n_f, n_mu = lam.shape[:2]
        mus = np.linspace(*MAP_MU, n_mu) if mu is None else np.asarray(mu, float)
        Fs = np.linspace(*MAP_F, n_f) if F is None else np.asarray(F, float)
        root, c = f"/map/k_nl_{k_nl:g}", _map_chart(mus, Fs)
        re = lam[..., 0].real
        lo, hi = float(np.nanmin(re)), float(np.nanmax(re))
        lo, hi = (lo, hi) if hi > lo else (lo - 1.0, lo + 1.0)
        dmu, dF = (mus[1] - mus[0]) / 2, (Fs[1] - Fs[0]) / 2
        c.log_axes(rec, root, grid=False)
        c.log_image(rec, f"{root}/image", re, (mus[0] - dmu, mus[-1] + dmu), (Fs[0] - dF, Fs[-1] + dF),
                    "turbo", (lo, hi))
        c.log_colorbar(rec, root, "turbo", (lo, hi), "Re lambda [1/s]")
        crossing = [(float(np.interp(0.0, [re[i, j], re[i, j + 1]], [mus[j], mus[j + 1]])), Fs[i])
                    for i in range(n_f) for j in np.flatnonzero(np.diff(np.sign(re[i])) > 0)]
        if crossing:
            c.log_points(rec, f"{root}/critical", *np.array(crossing).T, (255, 255, 255), 1.5)
        c.log_legend(rec, f"{root}/legend", [("white dots: Re lambda = 0 (critical mu)", (255, 255, 255)),
                                             ("colour: largest Re lambda (> 0: unstable)", (255, 120, 90))])
    rec_.log_markdown(rec, "/notes", notes)


# --- shaft-critical-curves (Figs. 6-9) ---------------------------------------------------------

CURVE_TITLES = {"fig6_mu_F_knl": "Fig. 6: mu-F, c1 = {c1:g} N s/m", "fig7_mu_F_c1": "Fig. 7: mu-F, k_nl = 5 N/m^3",
                "fig8_mu_c1_F": "Fig. 8: mu-c1, k_nl = 5 N/m^3", "fig9_mu_c1_knl": "Fig. 9: mu-c1, F = 5 N"}
AXES = {"F": ("F [N]", (0.25, 50.0)), "c1": ("c1 [N s/m]", (0.0, 1.0))}


def critical_curves_figure(families: dict, c1: float):
    """The four families of critical curves (name -> (axis name, axis, {label: mu_c}))."""
    fig, axs = new_figure(2, 2, width=11.0, height=8.0)
    for ax, (name, (axis, x, curves)) in zip(axs.flat, families.items()):
        for label, mc in curves.items():
            ax.plot(x, mc, lw=1.6, label=label)
        ax.set_xlabel("F [N]" if axis == "F" else "c1 [N s/m]")
        ax.set_ylabel("critical mu [-]")
        ax.set_title(CURVE_TITLES[name].format(c1=c1) + " (above: unstable)", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def _curves_chart(axis: str, x=None, curves=None) -> rec_.Chart:
    label, rng = AXES[axis]
    if x is not None:
        rng = (float(x[0]), float(x[-1]))
    finite = np.concatenate([np.asarray(m, float)[np.isfinite(m)] for m in curves.values()]) if curves else []
    top = float(np.max(finite)) if len(finite) else 3.0
    return rec_.Chart(rng, (0.0, rec_.padded(0.0, top)[1]), label, "critical mu [-]", **CHARTS["curves"])


def critical_curves_blueprint() -> rrb.Blueprint:
    views = [_curves_chart("F" if "mu_F" in name else "c1").view(f"/{name}", title.format(c1=0.1).split(",")[0]
                                                                  + " (above a curve: unstable)")
             for name, title in CURVE_TITLES.items()]
    return rrb.Blueprint(rrb.Vertical(rrb.Horizontal(*views[:2]), rrb.Horizontal(*views[2:]),
                                      rrb.Horizontal(rrb.TextDocumentView(origin="/notes"),
                                                     rrb.TextDocumentView(origin="/parameters")),
                                      row_shares=[4, 4, 1]), collapse_panels=True)


def record_critical_curves(rec, families: dict) -> None:
    """Each family of critical curves on its own chart: critical mu over F (N) or c1 (N s/m)."""
    for name, (axis, x, curves) in families.items():
        c = _curves_chart(axis, x, curves)
        c.log_axes(rec, f"/{name}")
        entries = []
        for i, (label, mc) in enumerate(curves.items()):
            color = rec_.PALETTE[i % len(rec_.PALETTE)]
            c.log_line(rec, f"/{name}/{label.replace(' ', '').replace('=', '_')}", x, mc, color, 2.0, label)
            entries.append((label, color))
        c.log_legend(rec, f"/{name}/legend", entries)
    rec_.log_markdown(rec, "/notes", "Critical friction coefficient (largest Re lambda = 0): above a curve "
                      "the steady sliding is unstable (mode coupling).")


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
    ax.set_ylabel("mu [-]")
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
    views = [_amplitude_chart(name).view(f"/{name}", f"amplitudes over {name} [m]") for name in names]
    return rrb.Blueprint(rrb.Grid(*views, rrb.TextDocumentView(origin="/notes"),
                                  rrb.TextDocumentView(origin="/parameters")), collapse_panels=True)


def _amplitude_chart(name: str, rows=None) -> rec_.Chart:
    if not rows:
        return rec_.Chart((0.0, 1.0), (1e-3, 1.0), f"{name} [{UNITS.get(name, '-')}]", "amplitude [m]",
                          log_y=True, **CHARTS["amplitudes"])
    xs = np.array([r["value"] for r in rows], float)
    amps = np.concatenate([_column(rows, series, coord) for series, _ in SERIES for coord in ("x", "y")])
    amps = amps[np.isfinite(amps) & (amps > 0)]
    lo, hi = (float(amps.min()), float(amps.max())) if len(amps) else (1e-3, 1.0)
    decades = (10 ** math.floor(math.log10(lo)), 10 ** math.ceil(math.log10(hi)))
    return rec_.Chart(rec_.padded(xs.min(), xs.max()), decades,
                      f"{name} [{UNITS.get(name, '-')}]", "amplitude [m]", log_y=True, **CHARTS["amplitudes"])


def record_amplitudes(rec, sweeps: dict) -> None:
    """Amplitudes over each swept parameter on its own chart (log amplitude axis): the rig
    and both KBM variants, x (thin) and y (thick), a marker per sweep point."""
    for name, rows in sweeps.items():
        c, xs = _amplitude_chart(name, rows), np.array([r["value"] for r in rows], float)
        c.log_axes(rec, f"/{name}")
        entries = []
        for series, color in SERIES:
            for coord, width in (("x", 1.0), ("y", 2.5)):
                amp = _column(rows, series, coord)
                c.log_line(rec, f"/{name}/{series}_{coord}", xs, amp, color, width)
                c.log_points(rec, f"/{name}/{series}_{coord}/points", xs, amp, color, 2.5)
            entries.append((f"{series.replace('_', ' ')}: x thin, y thick", color))
        c.log_legend(rec, f"/{name}/legend", entries, corner="bottom right")
    rec_.log_markdown(rec, "/notes", "Limit-cycle amplitudes [m] (half peak-to-peak) over each swept "
                      "parameter; empty where a KBM variant has no cycle.")
