"""The stern-bearing paper's studies as experiments (group ``stern-bearing``).

``shaft-run``                 one rig run: trajectories, phase portrait, spectrum, stick phases
``shaft-stability-map``       real/imaginary parts over (mu, F), k_nl = 0 and 5 (Figs. 4-5)
``shaft-critical-curves``     critical mu over F and c1 (Figs. 6-9)
``shaft-kbm-amplitudes``      KBM (pure slip, stick-slip) against the rig at mu = 0.31, 0.43 (Figs. 10-11)
``shaft-linear-vs-numerical`` linear against numerical stability boundary, k_nl = 10 (Fig. 12)
``shaft-amplitudes``          limit-cycle amplitudes over mu, c1, F, k_nl (Figs. 13-16)

Each writes PNG figures, a Rerun recording (``.rrd``) and returns its summary.
"""
from __future__ import annotations

import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import rerun as rr  # noqa: E402
import rerun.blueprint as rrb  # noqa: E402

from models import stern_bearing as sb  # noqa: E402
from models.kbm_averaging import kbm_amplitudes  # noqa: E402
from models.parameters import Parameter, ParameterSet  # noqa: E402
from rig import recording as rec  # noqa: E402
from rig.stern_bearing import rig as rig_sb  # noqa: E402
from rig.signals import dominant_frequency, magnitude_spectrum_db  # noqa: E402
from rig._legacy import Experiment, RunRequest, register  # noqa: E402
from rig.output import save_figure, write_json, write_signals_parquet  # noqa: E402
from rig.stern_bearing.runs import run_points  # noqa: E402

GROUP = "stern-bearing"
COLORS = {"num": "tab:red", "slip": "tab:blue", "stick-slip": "black", "linear": "tab:blue"}


# ----------------------------------------------------------------------------------------
# parameters
# ----------------------------------------------------------------------------------------
def _with_controls(ps: ParameterSet, dx0: float = 0.01, h: float = 1e-3) -> ParameterSet:
    """Add the run controls (initial perturbation, time step) to a model parameter set."""
    extra = [Parameter("dx0", dx0, "m", "chosen: the paper's 'slightly perturbed' equilibrium",
                       low=0.0, low_open=True, description="initial horizontal offset from equilibrium"),
             Parameter("h", h, "s", "chosen: RK4 step; error against the event-driven reference "
                       "in docs/findings_stern_bearing.md", low=1e-5, high=5e-3,
                       description="integration step of the rig")]
    return ParameterSet(ps.name, [ps.parameter(k) for k in ps] + extra, ps.note)


def stability_parameters() -> ParameterSet:
    """Paper's stability-study set plus run controls."""
    return _with_controls(sb.paper_parameters())


def linear_vs_numerical_parameters() -> ParameterSet:
    """Fig. 12: the stability set at k_nl = 10 (the paper's red dot F = 35 N, mu = 0.87)."""
    base = sb.paper_parameters()
    fig12 = {"k_nl": (10.0, "paper, Fig. 12"), "F": (35.0, "paper, Fig. 12 red dot"),
             "mu": (0.87, "paper, Fig. 12 red dot")}
    return _with_controls(sb.with_values(base, "SternBearing2023_Fig12", fig12, base.note))


def amplitude_parameters() -> ParameterSet:
    """Amplitude-study set (chosen where the paper's two regimes occur) plus run controls."""
    return _with_controls(sb.amplitude_parameters())


def _model(p) -> dict:
    return {k: float(p[k]) for k in sb._ARG_KEYS}


def _linear_args(p) -> dict:
    return {k: float(p[k]) for k in ("m", "k", "k1", "k2", "theta_deg", "c1", "c2")}


def _duration(req: RunRequest, default: float, quick: float) -> float:
    return float(req.duration) if req.duration else (quick if req.quick else default)


def _params_markdown(p: ParameterSet, extra: str = "") -> str:
    return p.to_markdown() + ("\n\n" + extra if extra else "")


# ----------------------------------------------------------------------------------------
# shaft-run
# ----------------------------------------------------------------------------------------
def _run_blueprint() -> rrb.Blueprint:
    return rrb.Blueprint(rrb.Horizontal(
        rrb.Vertical(rrb.TimeSeriesView(origin="/displacement", name="x, y [m]"),
                     rrb.TimeSeriesView(origin="/velocity", name="x', y' [m/s]"),
                     rrb.TimeSeriesView(origin="/force", name="N, friction [N]")),
        rrb.Vertical(rrb.Spatial2DView(origin="/phase", name="phase portrait x' over x"),
                     rrb.BarChartView(origin="/spectrum", name="spectrum of y, 0-3 Hz [dB above peak - 60 dB]"),
                     rrb.TextDocumentView(origin="/notes", name="parameters")),
        column_shares=[3, 2]))


def record_run(path, res: rig_sb.SternBearingResult, notes: str, t_steady: float) -> None:
    """Write a run's Rerun recording: trajectories, forces, phase portrait, spectrum, stick events."""
    r = rec.open_recording(path, _run_blueprint())
    rec.log_series(r, "/displacement", res.t, np.column_stack([res.x, res.y]), ["x", "y"])
    rec.log_series(r, "/velocity", res.t, np.column_stack([res.vx, res.vy]), ["x'", "y'"])
    rec.log_series(r, "/force", res.t, np.column_stack([res.normal_force, res.friction_force]),
                   ["N", "friction"])
    w = res.window(t_steady)
    # phase portrait in a 2D view, both axes scaled to unit range; the view's y axis points
    # down, so x' is drawn negated
    sx, sv = max(np.ptp(w.x), 1e-12), max(np.ptp(w.vx), 1e-12)
    pts = np.column_stack([(w.x - w.x.min()) / sx, -(w.vx - w.vx.min()) / sv])
    r.log("/phase/steady", rr.LineStrips2D([pts], colors=[(214, 39, 40)], radii=0.002), static=True)
    r.log("/phase/axes", rr.TextDocument(
        f"x from {w.x.min():.4g} to {w.x.max():.4g} m (left to right); x' from {w.vx.min():.4g} "
        f"(bottom) to {w.vx.max():.4g} m/s (top); steady state t >= {t_steady:g} s"), static=True)
    spec = magnitude_spectrum_db(w.t, w.y - w.y.mean(), f_max=3.0)
    top = float(np.max(spec.level_db))
    # bars grow from zero, so the chart shows the level above (peak - 60 dB)
    rec.log_spectrum(r, "/spectrum", spec.freqs_hz, np.clip(spec.level_db - (top - 60.0), 0.0, None))
    r.log("/spectrum/axes", rr.TextDocument(f"x: 0 to 3 Hz; bar height: dB above {top - 60:.1f} dB re 1 m "
                                            f"(peak {top:.1f} dB)"), static=True)
    starts = np.flatnonzero(np.diff(res.stick.astype(int)) == 1)
    if len(starts):
        rec.log_events(r, "/events", res.t[starts[:200]], ["stick begins"] * len(starts[:200]))
    rec.log_markdown(r, "/notes", notes)
    rec.close_recording(r)


def _plot_run(res, t_show, title, path, overlays=()):
    """Figure: x, y, x' time histories in a window and the steady phase portrait."""
    fig, axs = plt.subplots(2, 2, figsize=(11, 7))
    sel = (res.t >= t_show[0]) & (res.t <= t_show[1])
    labels = [("x", "x [m]"), ("y", "y [m]"), ("vx", "x' [m/s]")]
    for ax, (key, lab) in zip(axs.flat[:3], labels):
        ax.plot(res.t[sel], getattr(res, key)[sel], color=COLORS["num"], lw=0.8, label="numerical (rig)", zorder=4)
        for ov in overlays:
            ax.plot(ov["t"], ov[key], color=ov["color"], lw=2.2, alpha=0.7, label=ov["label"])
        ax.set_xlabel("t [s]")
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    axs[1, 0].axhline(res.parameters["v_b"], color="gray", ls=":", lw=1, label="belt speed v_b")
    ax = axs[1, 1]
    ax.plot(res.x[sel], res.vx[sel], color=COLORS["num"], lw=0.8, label="numerical (rig)", zorder=4)
    for ov in overlays:
        ax.plot(ov["x"], ov["vx"], color=ov["color"], lw=2.2, alpha=0.7, label=ov["label"])
    ax.axhline(res.parameters["v_b"], color="gray", ls=":", lw=1)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("x' [m/s]")
    ax.set_title("phase portrait")
    ax.grid(alpha=0.3)
    axs[0, 0].legend(fontsize=8, loc="upper right")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    save_figure(fig, path)


def run_shaft_run(req: RunRequest) -> dict:
    p = amplitude_parameters().updated(req.settings)
    t_end = _duration(req, 300.0, 30.0)
    req.progress(0.0, f"simulating {t_end:g} s")
    res = rig_sb.simulate(_model(p), t_end, perturbation=(p["dx0"], 0.0), h=p["h"], output_step=5e-3)
    req.progress(0.7, "writing figures and recording")
    t_steady = 0.8 * t_end
    amp = res.amplitudes(t_steady)
    w = res.window(t_steady)
    f_dom = dominant_frequency(w.t, w.y, 0.05, 5.0) if np.ptp(w.y) > 0 else float("nan")
    mu_c = sb.critical_mu(**_linear_args(p), F=p["F"], k_nl=p["k_nl"])
    write_signals_parquet(req.folder / "signals.parquet", res.t, res.signals())
    _plot_run(res, (max(0.0, t_end - 5.0), t_end), f"shaft-run: mu = {p['mu']:g}, F = {p['F']:g} N, "
              f"k_nl = {p['k_nl']:g} N/m^3, v_b = {p['v_b']:g} m/s (critical mu {mu_c:.3f})",
              req.folder / "time_history.png")
    _plot_overview(res, req.folder / "overview.png")
    notes = _params_markdown(p, f"critical mu (linear) = {mu_c:.4f}; steady amplitudes {amp}")
    record_run(req.folder / "run.rrd", res, notes, t_steady)
    return {"parameters": p.records(), "duration_s": t_end, "critical_mu_linear": mu_c,
            "equilibrium_m": res.equilibrium, "steady_amplitudes": amp,
            "dominant_frequency_hz": f_dom, "rig_settings": res.settings,
            "regime": _regime(amp)}


def _regime(amp: dict) -> str:
    if amp["x"] < 1e-6:
        return "static equilibrium (stable)"
    if amp["contact_lost_fraction"] > 0:
        return "limit cycle with contact loss"
    return "stick-slip" if amp["stick_fraction"] > 0 else "pure slip"


def _plot_overview(res, path):
    fig, axs = plt.subplots(3, 1, figsize=(10, 7), sharex=True)
    axs[0].plot(res.t, res.x, lw=0.6, label="x")
    axs[0].plot(res.t, res.y, lw=0.6, label="y")
    axs[0].set_ylabel("displacement [m]")
    axs[1].plot(res.t, res.vx, lw=0.6, label="x'")
    axs[1].axhline(res.parameters["v_b"], color="gray", ls=":", label="v_b")
    axs[1].set_ylabel("velocity [m/s]")
    axs[2].plot(res.t, res.normal_force, lw=0.6, label="N")
    axs[2].plot(res.t, res.friction_force, lw=0.6, label="friction")
    axs[2].set_ylabel("force [N]")
    axs[2].set_xlabel("t [s]")
    for ax in axs:
        ax.legend(fontsize=8, loc="upper left")
        ax.grid(alpha=0.3)
    fig.suptitle("whole run: growth from the perturbed equilibrium to the limit cycle", fontsize=10)
    fig.tight_layout()
    save_figure(fig, path)


# ----------------------------------------------------------------------------------------
# shaft-stability-map (Figs. 4-5)
# ----------------------------------------------------------------------------------------
def eigen_map(p, mu, F, k_nl):
    """Eigenvalues (nF, nmu, 4) over the grid and the time it took (s)."""
    t0 = time.perf_counter()
    lam = sb.eigenvalues(**_linear_args(p), F=F[:, None], k_nl=k_nl, mu=mu[None, :])
    return lam, time.perf_counter() - t0


def _plot_map(mu, F, lam, k_nl, c1, path):
    fig = plt.figure(figsize=(15, 4.8))
    MU, FF = np.meshgrid(mu, F)
    step = max(1, len(mu) // 50)
    sl = (slice(None, None, step), slice(None, None, step))
    ax = fig.add_subplot(1, 3, 1, projection="3d")
    for j, col in ((0, "tab:red"), (1, "tab:blue")):
        ax.plot_surface(MU[sl], FF[sl], lam[..., j].real[sl], color=col, alpha=0.55, lw=0)
    ax.set_xlabel("mu")
    ax.set_ylabel("F [N]")
    ax.set_zlabel("Re lambda [1/s]")
    ax.set_title("(a) real parts (two largest)")
    ax = fig.add_subplot(1, 3, 2, projection="3d")
    im = np.sort(np.abs(lam.imag), axis=-1)[..., ::2]  # the two distinct |Im| values
    for j, col in ((0, "tab:green"), (1, "tab:purple")):
        ax.plot_surface(MU[sl], FF[sl], im[..., j][sl], color=col, alpha=0.55, lw=0)
    ax.set_xlabel("mu")
    ax.set_ylabel("F [N]")
    ax.set_zlabel("|Im lambda| [rad/s]")
    ax.set_title("(b) imaginary parts: the modes merge")
    ax = fig.add_subplot(1, 3, 3)
    mr = lam[..., 0].real
    norm = matplotlib.colors.TwoSlopeNorm(vmin=min(float(np.nanmin(mr)), -1e-3), vcenter=0.0,
                                          vmax=max(float(np.nanmax(mr)), 1e-3))
    pc = ax.pcolormesh(mu, F, mr, cmap="RdBu_r", norm=norm, shading="auto")
    ax.contour(mu, F, mr, levels=[0.0], colors="k", linewidths=1.5)
    fig.colorbar(pc, ax=ax, label="largest Re lambda [1/s]")
    ax.set_xlabel("mu")
    ax.set_ylabel("F [N]")
    ax.set_title("(c) largest real part; black: Re = 0 (critical curve)")
    fig.suptitle(f"Eigenvalues over the (mu, F) plane, k_nl = {k_nl:g} N/m^3, c1 = {c1:g} N s/m", fontsize=10)
    fig.tight_layout()
    save_figure(fig, path)


def run_stability_map(req: RunRequest) -> dict:
    p = stability_parameters().updated(req.settings)
    n = 60 if req.quick else 200
    mu = np.linspace(0.0, 2.0, n)
    F = np.linspace(0.25, 50.0, n)
    summary = {"parameters": p.records(), "grid": f"{n} x {n}: mu 0-2, F 0.25-50 N"}
    bp = rrb.Blueprint(rrb.Horizontal(rrb.Spatial2DView(origin="/map/k_nl_0", name="k_nl = 0"),
                                      rrb.Spatial2DView(origin="/map/k_nl_5", name="k_nl = 5"),
                                      rrb.TextDocumentView(origin="/notes")))
    r = rec.open_recording(req.folder / "run.rrd", bp)
    for i, k_nl in enumerate((0.0, 5.0)):
        req.progress(i / 2, f"eigenvalues on {n} x {n} grid, k_nl = {k_nl:g}")
        lam, dt = eigen_map(p, mu, F, k_nl)
        _plot_map(mu, F, lam, k_nl, p["c1"], req.folder / f"stability_map_knl{k_nl:g}.png")
        mc = sb.critical_mu(**_linear_args(p), F=F[:: max(1, n // 20)], k_nl=k_nl)
        tag = f"k_nl_{k_nl:g}"
        img = lam[..., 0].real[::-1, :]  # F upward
        lim = float(np.max(np.abs(img)))
        r.log(f"/map/{tag}", rr.DepthImage(img.astype(np.float32), meter=1.0, colormap="turbo",
                                           depth_range=(-lim, lim)), static=True)
        r.log(f"/map/{tag}/axes", rr.TextDocument("largest Re lambda (hover for value); x: mu 0 to 2 "
                                                  "(left to right), y: F 0.25 (bottom) to 50 N (top)"),
              static=True)
        summary[tag] = {"map_time_s": dt, "critical_mu_over_F": {f"{f:.2f}": m for f, m in
                                                                 zip(F[:: max(1, n // 20)], mc)},
                        "critical_mu_min": float(np.nanmin(mc)), "critical_mu_max": float(np.nanmax(mc))}
    closed = sb.critical_mu_closed_form(p["m"], p["k"], p["k1"], p["k2"], p["theta_deg"], p["c1"]) \
        if p["c1"] == p["c2"] else None
    summary["closed_form_mu_c_knl0"] = closed
    rec.log_markdown(r, "/notes", _params_markdown(p, f"closed form mu_c (k_nl = 0, c1 = c2): {closed}"))
    rec.close_recording(r)
    return summary


# ----------------------------------------------------------------------------------------
# shaft-critical-curves (Figs. 6-9)
# ----------------------------------------------------------------------------------------
KNL_VALUES = (0.0, 1.0, 5.0, 10.0, 20.0)
C1_VALUES = (0.0, 0.05, 0.1, 0.2, 0.5)
F_VALUES = (2.0, 5.0, 10.0, 20.0, 40.0)


def critical_curves(p, n_F=120, n_c1=120):
    """The four families of critical curves of Figs. 6-9 (dict of name -> (axis, {label: mu_c}))."""
    a = _linear_args(p)
    F = np.linspace(0.25, 50.0, n_F)
    c1 = np.linspace(0.0, 1.0, n_c1)
    fig6 = {f"k_nl = {v:g}": sb.critical_mu(**{**a, "c1": p["c1"]}, F=F, k_nl=v) for v in KNL_VALUES}
    fig7 = {f"c1 = {v:g}": sb.critical_mu(**{**a, "c1": v}, F=F, k_nl=5.0) for v in C1_VALUES}
    fig8 = {f"F = {v:g} N": sb.critical_mu(**{**a, "c1": c1}, F=v, k_nl=5.0) for v in F_VALUES}
    fig9 = {f"k_nl = {v:g}": sb.critical_mu(**{**a, "c1": c1}, F=5.0, k_nl=v) for v in KNL_VALUES}
    return {"fig6_mu_F_knl": ("F", F, fig6), "fig7_mu_F_c1": ("F", F, fig7),
            "fig8_mu_c1_F": ("c1", c1, fig8), "fig9_mu_c1_knl": ("c1", c1, fig9)}


def run_critical_curves(req: RunRequest) -> dict:
    p = stability_parameters().updated(req.settings)
    n = 30 if req.quick else 120
    req.progress(0.0, "critical curves")
    t0 = time.perf_counter()
    fams = critical_curves(p, n, n)
    dt = time.perf_counter() - t0
    titles = {"fig6_mu_F_knl": f"Fig. 6: mu-F, c1 = {p['c1']:g} N s/m",
              "fig7_mu_F_c1": "Fig. 7: mu-F, k_nl = 5 N/m^3",
              "fig8_mu_c1_F": "Fig. 8: mu-c1, k_nl = 5 N/m^3",
              "fig9_mu_c1_knl": "Fig. 9: mu-c1, F = 5 N"}
    fig, axs = plt.subplots(2, 2, figsize=(11, 8))
    facts = {}
    views = []
    r_path = req.folder / "run.rrd"
    for name in titles:
        views.append(rrb.TimeSeriesView(origin=f"/{name}", name=titles[name]))
    r = rec.open_recording(r_path, rrb.Blueprint(rrb.Vertical(
        rrb.Horizontal(*views[:2]), rrb.Horizontal(*views[2:]), rrb.TextDocumentView(origin="/notes"),
        row_shares=[4, 4, 1])))
    for ax, (name, (axis, x, curves)) in zip(axs.flat, fams.items()):
        facts[name] = {}
        for label, mc in curves.items():
            ax.plot(x, mc, lw=1.6, label=label)
            i = int(np.nanargmin(mc)) if axis == "F" else int(np.nanargmax(mc))
            facts[name][label] = {("min_mu" if axis == "F" else "max_mu"): float(mc[i]),
                                  f"at_{axis}": float(x[i])}
            # Rerun: every curve over one shared timeline, the grid index (mapping in the notes)
            ok = np.isfinite(mc)
            r.send_columns(f"/{name}/{label.replace(' ', '')}",
                           indexes=[rr.TimeColumn("grid_index", sequence=np.flatnonzero(ok))],
                           columns=rr.Scalars.columns(scalars=mc[ok]))
        ax.set_xlabel("F [N]" if axis == "F" else "c1 [N s/m]")
        ax.set_ylabel("critical mu")
        ax.set_title(titles[name] + " (above: unstable)", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, req.folder / "critical_curves.png")
    F_axis, c1_axis = fams["fig6_mu_F_knl"][1], fams["fig8_mu_c1_F"][1]
    rec.log_markdown(r, "/notes", "Critical friction coefficient (largest Re lambda = 0) over the "
                     f"timeline `grid_index` i: Figs. 6-7 F = {F_axis[0]:g} + {F_axis[1] - F_axis[0]:.4g} i N, "
                     f"Figs. 8-9 c1 = {c1_axis[1] - c1_axis[0]:.4g} i N s/m (i = 0..{len(F_axis) - 1}).")
    rec.close_recording(r)
    return {"parameters": p.records(), "computation_time_s": dt, "points_per_curve": n, "facts": facts}


# ----------------------------------------------------------------------------------------
# shaft-kbm-amplitudes (Figs. 10-11)
# ----------------------------------------------------------------------------------------
def _kbm_overlay(kbm, t, t_peak, label, color):
    """The KBM limit cycle as a harmonic, its x maximum put at ``t_peak`` (phase aligned)."""
    X1, X2 = kbm.amplitude[-1]
    W = kbm.frequency
    ph = np.exp(1j * W * (t - t_peak))
    rot = np.conj(X1) / abs(X1) if abs(X1) > 0 else 1.0  # turns X1 real: x peaks at t_peak
    Z = kbm.second * rot ** 2
    x = kbm.offset[-1, 0] + (X1 * rot * ph + Z[0] * ph ** 2).real
    y = kbm.offset[-1, 1] + (X2 * rot * ph + Z[1] * ph ** 2).real
    vx = (1j * W * (X1 * rot * ph + 2 * Z[0] * ph ** 2)).real
    return {"t": t, "x": x, "y": y, "vx": vx, "label": label, "color": color}


def _errors(kbm, amp) -> dict:
    out = {}
    for key, val in (("x", kbm.amp_x), ("y", kbm.amp_y), ("vx", kbm.amp_vx)):
        out[key] = {"kbm": val, "numerical": float(amp[key]),
                    "relative_error": (val - amp[key]) / amp[key] if amp[key] > 0 else float("nan")}
    return out


def run_kbm_amplitudes(req: RunRequest) -> dict:
    base = amplitude_parameters().updated(req.settings)
    t_end = _duration(req, 305.0, 40.0)
    cases = {}
    for i, mu in enumerate((0.31, 0.43)):
        p = base.updated(mu=mu)
        req.progress(i / 2, f"mu = {mu}: rig run {t_end:g} s and KBM")
        res = rig_sb.simulate(_model(p), t_end, perturbation=(p["dx0"], 0.0), h=p["h"], output_step=5e-3)
        t_window = (t_end - 5.0, t_end)
        amp = res.amplitudes(t_end - min(50.0, 0.2 * t_end))
        w = res.window(t_window[0])
        t_peak = w.t[int(np.argmax(w.x))]
        overlays, case = [], {"numerical": amp, "regime": _regime(amp)}
        for variant in ("slip", "stick-slip"):
            kbm = kbm_amplitudes(**_model(p), variant=variant, dx0=p["dx0"], t_end=max(t_end, 300.0))
            overlays.append(_kbm_overlay(kbm, w.t, t_peak, f"KBM, {'sgn = 1 (pure slip)' if variant == 'slip' else 'variable sgn (stick-slip)'}",
                                         COLORS[variant]))
            case[f"kbm_{variant}"] = _errors(kbm, amp)
            case[f"kbm_{variant}"]["frequency_rad_s"] = kbm.frequency
        if case["regime"] == "pure slip":
            # beyond the paper: first-order KBM plus a quasi-static second harmonic
            kbm2 = kbm_amplitudes(**_model(p), variant="slip", dx0=p["dx0"], t_end=max(t_end, 300.0),
                                  second_harmonic=True)
            overlays.append(_kbm_overlay(kbm2, w.t, t_peak, "KBM + 2nd harmonic (beyond the paper)",
                                         "tab:green"))
            case["kbm_slip_second_harmonic"] = _errors(kbm2, amp)
        fig_no = 10 if mu == 0.31 else 11
        _plot_run(res, t_window, f"Fig. {fig_no}: mu = {mu}, F = {p['F']:g} N, k_nl = {p['k_nl']:g}, "
                  f"v_b = {p['v_b']:g} m/s; numerical: {case['regime']} (KBM phase-aligned to the rig)",
                  req.folder / f"kbm_vs_numerical_mu{mu:g}.png", overlays)
        record_run(req.folder / f"run_mu{mu:g}.rrd", res, _params_markdown(p, str(case)), t_window[0])
        cases[f"mu={mu:g}"] = case
    return {"parameters": base.records(), "duration_s": t_end, "cases": cases,
            "critical_mu_linear": sb.critical_mu(**_linear_args(base), F=base["F"], k_nl=base["k_nl"])}


# ----------------------------------------------------------------------------------------
# shaft-linear-vs-numerical (Fig. 12)
# ----------------------------------------------------------------------------------------
def _cache(req: RunRequest, name: str):
    return req.folder.parent / f".{name}.partial.jsonl"


def run_linear_vs_numerical(req: RunRequest) -> dict:
    p = linear_vs_numerical_parameters().updated(req.settings)
    t_end = _duration(req, 250.0, 30.0)
    nF, nmu = (4, 4) if req.quick else (12, 12)
    F = np.linspace(4.0, 48.0, nF)
    mu = np.linspace(0.2, 1.3, nmu)
    tasks = [{"params": _model(p.updated(F=f, mu=m)), "t_end": t_end, "dx0": p["dx0"], "h": p["h"]}
             for f in F for m in mu]
    cache = _cache(req, "shaft-linear-vs-numerical")
    results, timing = run_points(tasks, cache, req.progress, "numerical stability grid")
    unstable_num = np.array([r.get("unstable", np.nan) for r in results], float).reshape(nF, nmu)
    ratio = np.array([r.get("growth_ratio", np.nan) for r in results]).reshape(nF, nmu)
    a = _linear_args(p)
    unstable_lin = sb.max_real_part(**a, F=F[:, None], k_nl=p["k_nl"], mu=mu[None, :]) > 0
    F_fine = np.linspace(1.0, 50.0, 200)
    mc_lin = sb.critical_mu(**a, F=F_fine, k_nl=p["k_nl"])
    mc_num = _numerical_boundary(mu, unstable_num)
    conflict = (unstable_num == 1) != unstable_lin
    refined, refine_timing = _refine_boundary(F, mu, unstable_num, p, t_end, cache, req,
                                              rounds=1 if req.quick else 4)
    req.progress(0.9, "red dot run")
    dot = rig_sb.simulate(_model(p), max(t_end, 300.0) if not req.quick else t_end,
                          perturbation=(p["dx0"], 0.0), h=p["h"], output_step=5e-3)
    dot_amp = dot.amplitudes(0.8 * dot.t[-1])
    _plot_fig12(F, mu, unstable_num, conflict, F_fine, mc_lin, refined.mean(axis=1), dot, p,
                req.folder / "linear_vs_numerical.png")
    record_run(req.folder / "run.rrd", dot,
               _params_markdown(p, f"red dot: F = {p['F']:g} N, mu = {p['mu']:g}; amplitudes {dot_amp}"),
               0.8 * dot.t[-1])
    conflicts = [{"F": float(F[i]), "mu": float(mu[j]), "linear": "unstable" if unstable_lin[i, j] else "stable",
                  "numerical": "unstable" if unstable_num[i, j] == 1 else "stable",
                  "growth_ratio": float(ratio[i, j])} for i, j in zip(*np.nonzero(conflict))]
    summary = {"parameters": p.records(), "duration_s": t_end, "grid": {"F": F, "mu": mu},
               "timing": timing, "numerical_boundary_mu_over_F": dict(zip([f"{f:.1f}" for f in F], mc_num)),
               "linear_boundary_mu_at_grid_F": dict(zip([f"{f:.1f}" for f in F],
                                                        sb.critical_mu(**a, F=F, k_nl=p["k_nl"]))),
               "conflicting_points": conflicts,
               "refined_boundary": {f"{f:.1f}": {"numerical_mu_bracket": list(b),
                                                 "linear_mu": float(sb.critical_mu(**a, F=f, k_nl=p["k_nl"]))}
                                    for f, b in zip(F, refined)},
               "refine_timing": refine_timing,
               "red_dot": {"F": p["F"], "mu": p["mu"], "linear_critical_mu": float(sb.critical_mu(**a, F=p["F"], k_nl=p["k_nl"])),
                           "numerical": _regime(dot_amp), "amplitudes": dot_amp},
               "errors": [r for r in results if "error" in r]}
    write_json(req.folder / "grid_results.json", {"results": results})
    cache.unlink(missing_ok=True)
    return summary


def _refine_boundary(F, mu, unstable, p, t_end, cache, req, rounds):
    """Bisect the numerical boundary between the last stable and first unstable grid mu.

    Each round runs one simulation per F (in parallel); returns per F the bracket
    (mu_stable, mu_unstable) after ``rounds`` halvings, and the timing.
    """
    lo, hi = np.full(len(F), np.nan), np.full(len(F), np.nan)
    for i, row in enumerate(unstable):
        idx = np.flatnonzero(row == 1)
        if len(idx) and idx[0] > 0:
            lo[i], hi[i] = mu[idx[0] - 1], mu[idx[0]]
    timing = {"points": 0, "wall_time_s": 0.0}
    ok = np.isfinite(lo)
    for r in range(rounds):
        mid = 0.5 * (lo + hi)
        tasks = [{"params": _model(p.updated(F=float(F[i]), mu=float(mid[i]))), "t_end": t_end,
                  "dx0": p["dx0"], "h": p["h"]} for i in np.flatnonzero(ok)]
        res, t = run_points(tasks, cache, req.progress, f"boundary bisection round {r + 1}/{rounds}")
        timing["points"] += t["points"]
        timing["wall_time_s"] += t["wall_time_s"]
        for i, out in zip(np.flatnonzero(ok), res):
            if out.get("unstable"):
                hi[i] = mid[i]
            else:
                lo[i] = mid[i]
    return np.column_stack([lo, hi]), timing


def _numerical_boundary(mu, unstable):
    """Per F row: mu halfway between the last stable and the first unstable grid point."""
    out = []
    for row in unstable:
        idx = np.flatnonzero(row == 1)
        if len(idx) == 0 or idx[0] == 0:
            out.append(float("nan") if len(idx) == 0 else float(mu[0]))
        else:
            out.append(float(0.5 * (mu[idx[0] - 1] + mu[idx[0]])))
    return np.array(out)


def _plot_fig12(F, mu, unstable_num, conflict, F_fine, mc_lin, mc_num, dot, p, path):
    fig, axs = plt.subplots(2, 2, figsize=(12, 8))
    ax = axs[0, 0]
    FF, MM = np.meshgrid(F, mu, indexing="ij")
    st = unstable_num == 1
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
    ax.grid(alpha=0.3)
    axs[0, 1].plot(dot.t, dot.y, color=COLORS["num"], lw=0.6)
    axs[0, 1].set_xlabel("t [s]")
    axs[0, 1].set_ylabel("y [m]")
    axs[0, 1].set_title("(b) red dot: vertical displacement from the perturbed equilibrium", fontsize=9)
    w = dot.window(dot.t[-1] - 5.0)
    axs[1, 0].plot(w.t, w.vx, color=COLORS["num"], lw=0.8)
    axs[1, 0].axhline(p["v_b"], color="gray", ls=":")
    axs[1, 0].set_xlabel("t [s]")
    axs[1, 0].set_ylabel("x' [m/s]")
    axs[1, 0].set_title("(c) red dot: steady horizontal velocity", fontsize=9)
    w = dot.window(0.8 * dot.t[-1])
    axs[1, 1].plot(w.x, w.vx, color=COLORS["num"], lw=0.8)
    axs[1, 1].set_xlabel("x [m]")
    axs[1, 1].set_ylabel("x' [m/s]")
    axs[1, 1].set_title("(d) red dot: phase portrait", fontsize=9)
    for ax in axs.flat[1:]:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, path)


# ----------------------------------------------------------------------------------------
# shaft-amplitudes (Figs. 13-16)
# ----------------------------------------------------------------------------------------
def amplitude_sweeps(quick: bool) -> dict:
    """The swept values of Figs. 13-16 (name -> values)."""
    if quick:
        return {"mu": [0.31, 0.43], "c1": [0.05, 0.2], "F": [14.0, 18.0], "k_nl": [4.0, 6.0]}
    return {"mu": [0.28, 0.31, 0.35, 0.39, 0.43, 0.47, 0.51],
            "c1": [0.0, 0.05, 0.1, 0.15, 0.2, 0.3],
            "F": [11.0, 13.0, 15.0, 17.0, 20.0, 24.0],
            "k_nl": [3.0, 4.0, 5.0, 6.0, 8.0, 10.0]}


def run_amplitudes(req: RunRequest) -> dict:
    p = amplitude_parameters().updated(req.settings)
    t_end = _duration(req, 300.0, 30.0)
    sweeps = amplitude_sweeps(req.quick)
    tasks = [{"params": _model(p.updated({name: v})), "t_end": t_end, "dx0": p["dx0"], "h": p["h"],
              "kbm": True, "kbm_t_end": t_end if req.quick else max(t_end, 300.0), "sweep": name}
             for name, values in sweeps.items() for v in values]
    cache = _cache(req, "shaft-amplitudes")
    results, timing = run_points(tasks, cache, req.progress, "amplitude sweeps")
    units = {"mu": "-", "c1": "N s/m", "F": "N", "k_nl": "N/m^3"}
    fig, axs = plt.subplots(2, 4, figsize=(16, 7))
    table = {}
    bp_views = []
    for col, name in enumerate(sweeps):
        rows = [r for r in results if r["task"]["sweep"] == name]
        xs = np.array([r["task"]["params"][name] for r in rows])
        table[name] = []
        for row, coord in enumerate(("x", "y")):
            ax = axs[row, col]
            num = np.array([r.get(coord, np.nan) for r in rows])
            ax.plot(xs, num, "o-", color=COLORS["num"], lw=1, label="numerical (rig)")
            for variant in ("slip", "stick-slip"):
                kv = np.array([r.get(f"kbm_{variant}", {}).get(coord, np.nan) for r in rows])
                ax.plot(xs, kv, "s--" if variant == "slip" else "^-", color=COLORS[variant], lw=1.6,
                        label=f"KBM {variant}")
            ax.set_xlabel(f"{name} [{units[name]}]")
            ax.set_ylabel(f"{'horizontal' if coord == 'x' else 'vertical'} amplitude [m]")
            ax.set_yscale("log")
            ax.grid(alpha=0.3, which="both")
        axs[0, col].set_title(f"Fig. {13 + col}: amplitudes over {name}", fontsize=9)
        for r in rows:
            table[name].append({"value": r["task"]["params"][name], "numerical": {k: r.get(k) for k in ("x", "y", "vx", "stick_fraction", "contact_lost_fraction")},
                                "regime": _regime(r) if "x" in r else r.get("error"),
                                "kbm_slip": r.get("kbm_slip"), "kbm_stick_slip": r.get("kbm_stick-slip")})
        bp_views.append(rrb.TimeSeriesView(origin=f"/{name}", name=f"amplitudes over {name}"))
    axs[0, 0].legend(fontsize=7)
    fig.suptitle(f"Limit-cycle amplitudes (half peak-to-peak, t > {0.8 * t_end:g} s); base: mu = {p['mu']:g}, "
                 f"F = {p['F']:g} N, k_nl = {p['k_nl']:g}, c1 = {p['c1']:g}, v_b = {p['v_b']:g} m/s", fontsize=10)
    fig.tight_layout()
    save_figure(fig, req.folder / "amplitudes.png")
    r = rec.open_recording(req.folder / "run.rrd",
                           rrb.Blueprint(rrb.Grid(*bp_views, rrb.TextDocumentView(origin="/notes"))))
    mapping = []
    for name, values in sweeps.items():
        rows = [x for x in results if x["task"]["sweep"] == name]
        # one shared timeline (the point index) so that all four views show at once
        idx = rr.TimeColumn("sweep_index", sequence=np.arange(len(rows)))
        mapping.append(f"- {name}: " + ", ".join(f"{i} = {v:g}" for i, v in enumerate(values)))
        for key in ("x", "y"):
            dash = " (y)" if key == "y" else " (x)"
            series = [("numerical", [x.get(key, np.nan) for x in rows], (214, 39, 40))]
            series += [(f"kbm_{v}", [x.get(f"kbm_{v}", {}).get(key, np.nan) for x in rows], col)
                       for v, col in (("slip", (31, 119, 180)), ("stick-slip", (200, 200, 200)))]
            for label, vals, col in series:
                entity = f"/{name}/{label}_{key}"
                r.log(entity, rr.SeriesLines(names=label + dash, colors=[col],
                                             widths=[1.0 if key == "x" else 2.5]), static=True)
                r.send_columns(entity, indexes=[idx], columns=rr.Scalars.columns(scalars=np.asarray(vals, float)))
    rec.log_markdown(r, "/notes", _params_markdown(p, "Amplitudes [m] (half peak-to-peak) over each "
                                                   "swept parameter; timeline `sweep_index`:\n\n"
                                                   + "\n".join(mapping)))
    rec.close_recording(r)
    write_json(req.folder / "sweep_results.json", {"results": results})
    cache.unlink(missing_ok=True)
    return {"parameters": p.records(), "duration_s": t_end, "timing": timing, "sweeps": table}


# ----------------------------------------------------------------------------------------
# registry
# ----------------------------------------------------------------------------------------
for _exp in (
    Experiment("shaft-run", "Stern bearing: one rig run (trajectories, phase portrait, spectrum)",
               GROUP, run_shaft_run, amplitude_parameters, 300.0,
               ("time_history.png", "overview.png", "signals.parquet", "run.rrd")),
    Experiment("shaft-stability-map", "Stern bearing Figs. 4-5: eigenvalues over (mu, F), k_nl = 0 and 5",
               GROUP, run_stability_map, stability_parameters, None,
               ("stability_map_knl0.png", "stability_map_knl5.png", "run.rrd")),
    Experiment("shaft-critical-curves", "Stern bearing Figs. 6-9: critical mu over F and c1",
               GROUP, run_critical_curves, stability_parameters, None,
               ("critical_curves.png", "run.rrd")),
    Experiment("shaft-kbm-amplitudes", "Stern bearing Figs. 10-11: KBM against the rig, mu = 0.31 and 0.43",
               GROUP, run_kbm_amplitudes, amplitude_parameters, 305.0,
               ("kbm_vs_numerical_mu0.31.png", "kbm_vs_numerical_mu0.43.png", "run_mu0.31.rrd",
                "run_mu0.43.rrd")),
    Experiment("shaft-linear-vs-numerical", "Stern bearing Fig. 12: linear vs numerical stability, k_nl = 10",
               GROUP, run_linear_vs_numerical, linear_vs_numerical_parameters, 250.0,
               ("linear_vs_numerical.png", "grid_results.json", "run.rrd")),
    Experiment("shaft-amplitudes", "Stern bearing Figs. 13-16: amplitudes over mu, c1, F, k_nl",
               GROUP, run_amplitudes, amplitude_parameters, 300.0,
               ("amplitudes.png", "sweep_results.json", "run.rrd")),
):
    register(_exp)
