"""Figures and recordings of the onset studies: ``shaft-basin`` (Fig. 12 with the release) and
the harmonic-balance part of ``shaft-kbm-amplitudes``. They draw what the studies measured."""
from __future__ import annotations

import numpy as np
import rerun.blueprint as rrb
from matplotlib import colormaps

from rig import recording as rec_
from rig.figures import new_figure

MARKERS = {"cycle": dict(marker="s", c="tab:red"), "decays": dict(marker="o", c="tab:green"),
           "undecided": dict(marker="D", c="tab:orange"), "failed": dict(marker="x", c="gray")}
CHART = dict(width=560.0, height=360.0)


def _base_lines(measured: dict, k_nl: float) -> list:
    return [ln for ln in measured["lines"] if ln["k_nl"] == k_nl]


def _boundaries(measured: dict, k_nl: float) -> dict:
    """Release (m) -> (F, lowest cycle mu, bracket low) over the lines of ``k_nl``, by F."""
    out = {}
    for ln in sorted(_base_lines(measured, k_nl), key=lambda ln: ln["F"]):
        out.setdefault(ln["dx0"], []).append((ln["F"], ln["lowest_cycle_mu"], ln["highest_decay_mu_below"]))
    return {d: np.array(v, float) for d, v in out.items()}


def fig12_basin_figure(measured: dict, F_fine, mu_c_lin, p):
    """(a) Fig. 12: the linear critical curve and one numerical boundary per release, the
    conflicting region shaded, onset type by F, the red dot; (b) the boundary as a fraction
    of mu_c over F."""
    fig, axs = new_figure(1, 2, width=13.0, height=5.2)
    ax, axr = axs[0]
    ax.plot(F_fine, mu_c_lin, color="tab:blue", lw=2.2, label="linear critical curve mu_c(F)")
    bounds = _boundaries(measured, p["k_nl"])
    counts = [len(b) for b in bounds.values()]
    keep = {d: b for d, b in bounds.items() if len(b) == max(counts)}  # releases run at every F
    cmap = colormaps["autumn"]
    for i, (d, b) in enumerate(sorted(keep.items())):
        color = cmap(i / max(1, len(keep) - 1) * 0.8)
        lin = np.interp(b[:, 0], F_fine, mu_c_lin)
        # measured: the lowest mu in stick-slip, bar down to the highest decaying mu below it;
        # between the preloads the fraction of mu_c is interpolated (dashed)
        ax.errorbar(b[:, 0], b[:, 1], yerr=[np.nan_to_num(b[:, 1] - b[:, 2]), 0 * b[:, 1]], fmt="o",
                    color=color, ms=4, capsize=2, label=f"numerical boundary, release {d:g} m")
        inside = (F_fine >= b[0, 0]) & (F_fine <= b[-1, 0])
        frac = np.interp(F_fine[inside], b[:, 0], b[:, 1] / lin)
        ax.plot(F_fine[inside], frac * mu_c_lin[inside], "--", color=color, lw=1.2)
        axr.plot(b[:, 0], b[:, 1] / lin, "o-", color=color, label=f"{d:g} m")
    if keep:
        widest = keep[max(keep)]
        inside = (F_fine >= widest[0, 0]) & (F_fine <= widest[-1, 0])
        frac = np.interp(F_fine[inside], widest[:, 0], widest[:, 1] / np.interp(widest[:, 0], F_fine, mu_c_lin))
        ax.fill_between(F_fine[inside], frac * mu_c_lin[inside], mu_c_lin[inside], where=frac < 1.0,
                        color="tab:red", alpha=0.12,
                        label=f"conflicting: linearly stable, stick-slip from a {max(keep):g} m release")
    _draw_folds(ax, axr, measured.get("fold_of_cycles"))
    for i, (lo, hi) in enumerate(measured["supercritical_F_ranges_by_k_nl"][f"{p['k_nl']:g}"]):
        ax.axvspan(lo, hi, color="tab:blue", alpha=0.08,
                   label=None if i else "Hopf normal form: supercritical (l1 < 0); subcritical outside")
    dot = measured["red_dot"]
    ax.plot([dot["F"]], [dot["mu"]], "o", color="red", ms=10, mec="k",
            label=f"paper's red dot F={dot['F']:g}, mu={dot['mu']:g}")
    ax.set_xlabel("F [N]")
    ax.set_ylabel("mu [-]")
    ax.set_title(f"(a) Fig. 12 with the release, k_nl = {p['k_nl']:g} N/m^3 ({measured['duration_s']:g} s runs)",
                 fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    axr.axhline(1.0, color="tab:blue", lw=1.5)
    axr.set_xlabel("F [N]")
    axr.set_ylabel("lowest stick-slip mu / linear mu_c [-]")
    axr.set_title("(b) the numerical boundary relative to the linear one", fontsize=9)
    axr.legend(fontsize=7, title="release", title_fontsize=7)
    for a in axs.flat:
        a.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def _draw_folds(ax, axr, folds: dict | None) -> None:
    """The fold of cycles per F (continuation at the smallest eps) on both panels."""
    rows = [f for f in (folds or {}).get("by_F", []) if f["kind"] == "fold"]
    if not rows:
        return
    F = np.array([f["F"] for f in rows])
    eps = min(f["fold_eps_m_s"] for f in rows)
    ax.plot(F, [f["fold_mu"] for f in rows], "k^-", ms=6, mfc="none", lw=1.0,
            label=f"fold of limit cycles (continuation, eps = {eps:g} m/s): exact boundary")
    axr.plot(F, [f["fold_fraction_of_mu_c"] for f in rows], "k^-", ms=6, mfc="none", lw=1.0, label="fold of cycles")


def basin_map_figure(measured: dict, p):
    """(a) The (mu, release) map at the set's F: every run's verdict and the bisected boundary;
    (b) the boundary over release for each k_nl (as a fraction of mu_c)."""
    fig, axs = new_figure(1, 2, width=12.0, height=5.0)
    ax, axk = axs[0]
    F0, k0 = p["F"], p["k_nl"]
    lines = sorted([ln for ln in measured["lines"] if ln["F"] == F0 and ln["k_nl"] == k0], key=lambda ln: ln["dx0"])
    seen = set()
    for ln in lines:
        for g in ln["grid"]:
            v = g["verdict"]
            ax.scatter([g["mu"]], [ln["dx0"]], s=30, label=None if v in seen else v, **MARKERS[v])
            seen.add(v)
    ax.plot([ln["lowest_cycle_mu"] for ln in lines], [ln["dx0"] for ln in lines], "k-", lw=1.2,
            label="lowest mu in stick-slip (bisected)")
    if lines:
        mu_c = lines[0]["linear_mu_c"]
        ax.axvline(mu_c, color="tab:blue", lw=2, label=f"linear mu_c = {mu_c:.3f}")
    ax.set_yscale("log")
    ax.set_xlabel("mu [-]")
    ax.set_ylabel("release dx0 [m]")
    ax.set_title(f"(a) basin of the stick-slip cycle at F = {F0:g} N, k_nl = {k0:g} N/m^3", fontsize=9)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=3)
    for k_nl in sorted({ln["k_nl"] for ln in measured["lines"] if ln["F"] == F0}):
        ls = sorted([ln for ln in measured["lines"] if ln["F"] == F0 and ln["k_nl"] == k_nl], key=lambda ln: ln["dx0"])
        axk.plot([ln["dx0"] for ln in ls], [ln["lowest_cycle_fraction_of_mu_c"] for ln in ls], "o-",
                 label=f"k_nl = {k_nl:g} N/m^3 (mu_c {ls[0]['linear_mu_c']:.3f})")
    axk.axhline(1.0, color="tab:blue", lw=1.5)
    axk.set_xscale("log")
    axk.set_xlabel("release dx0 [m]")
    axk.set_ylabel("lowest stick-slip mu / mu_c [-]")
    axk.set_title(f"(b) the boundary over the release at F = {F0:g} N", fontsize=9)
    axk.legend(fontsize=7)
    for a in axs.flat:
        a.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def record_basin(rec, measured: dict, F_fine, mu_c) -> None:
    """The Fig. 12 boundaries on a chart (linear curve, one line per release) and the notes."""
    k0 = measured["lines"][0]["k_nl"] if measured["lines"] else 0.0
    top = float(np.nanmax(mu_c)) * 1.1
    chart = rec_.Chart((float(F_fine[0]), float(F_fine[-1])), (0.0, top), "F [N]", "mu [-]", **CHART)
    chart.log_axes(rec, "/fig12")
    chart.log_line(rec, "/fig12/linear", F_fine, mu_c, rec_.PALETTE[0], 2.0, "linear")
    entries = [("linear mu_c", rec_.PALETTE[0])]
    for i, (d, b) in enumerate(sorted(_boundaries(measured, k0).items())):
        color = rec_.PALETTE[(i + 1) % len(rec_.PALETTE)]
        ok = np.isfinite(b[:, 1])
        chart.log_line(rec, f"/fig12/release_{d:g}", b[ok, 0], b[ok, 1], color, 1.5, f"{d:g} m")
        entries.append((f"release {d:g} m", color))
    chart.log_legend(rec, "/fig12/legend", entries)
    rows = "\n".join(f"| {ln['F']:g} | {ln['k_nl']:g} | {ln['dx0']:g} | {ln['linear_mu_c']:.3f} | "
                     f"{ln['lowest_cycle_mu']:.3f} | {ln['lowest_cycle_fraction_of_mu_c']:.2f} |"
                     for ln in measured["lines"])
    rec_.log_markdown(rec, "/notes", "# Basin of the stick-slip cycle\n\n| F [N] | k_nl | release [m] | "
                      "mu_c | lowest stick-slip mu | / mu_c |\n|---|---|---|---|---|---|\n" + rows)


def basin_blueprint() -> rrb.Blueprint:
    chart = rec_.Chart((2.0, 50.0), (0.0, 1.0), "F [N]", "mu [-]", **CHART)
    return rrb.Blueprint(rrb.Horizontal(chart.view("/fig12", "Fig. 12: linear and numerical boundaries"),
                                        rrb.Vertical(rrb.TextDocumentView(origin="/notes"),
                                                     rrb.TextDocumentView(origin="/parameters")),
                                        column_shares=[3, 2]), collapse_panels=True)


def harmonic_balance_figure(hb_rows: list, numerical_x: float, kbm_x: float, normal_form: dict, mu: float):
    """Amplitude of x by harmonic balance over N against the rig and first-order KBM, and the
    relative error of each (log scale)."""
    fig, axs = new_figure(1, 2, width=11.0, height=4.2)
    n = [r["n_harmonics"] for r in hb_rows]
    x = [r["x"] for r in hb_rows]
    ax, axe = axs[0]
    ax.plot(n, x, "o-", color="tab:green", label="harmonic balance, N harmonics")
    ax.axhline(numerical_x, color="tab:red", lw=1.5, label=f"rig {numerical_x:.5f} m")
    ax.axhline(kbm_x, color="tab:blue", ls="--", label=f"first-order KBM {kbm_x:.5f} m")
    for key, ls, what in (("amplitude_x", ":", "all three terms"),
                          ("amplitude_x_first_order", "-.", "without the 2nd harmonic")):
        if np.isfinite(normal_form.get(key, np.nan)):
            ax.axhline(normal_form[key], color="gray", ls=ls, label=f"Hopf normal form, {what}")
    ax.set_xlabel("N (harmonics)")
    ax.set_ylabel("x amplitude [m]")
    ax.set_title(f"(a) pure-slip cycle at mu = {mu:g}", fontsize=9)
    ax.legend(fontsize=7)
    err = np.abs(np.array(x) - numerical_x) / numerical_x
    axe.semilogy(n, np.maximum(err, 1e-8), "o-", color="tab:green", label="harmonic balance")
    axe.axhline(abs(kbm_x - numerical_x) / numerical_x, color="tab:blue", ls="--", label="first-order KBM")
    axe.set_xlabel("N (harmonics)")
    axe.set_ylabel("|relative error| against the rig [-]")
    axe.set_title("(b) relative error of the x amplitude", fontsize=9)
    axe.legend(fontsize=7)
    for a in axs.flat:
        a.grid(alpha=0.3)
    fig.tight_layout()
    return fig
