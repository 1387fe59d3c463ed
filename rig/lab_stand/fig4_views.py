"""The Fig. 4 study's outputs: its tables, the figure (the sections coloured by class, the
exponents with their uncertainty) and the Rerun recording (``rig.lab_stand.bifurcation``)."""
from __future__ import annotations

import math

import numpy as np

MODEL_COLORS = {"simplified": (31, 119, 180), "full": (214, 39, 40)}   # the paper's blue and red
#: The colour of each class; periods above 4 share one.
CLASS_COLORS = {"period 1": (44, 160, 44), "period 2": (23, 190, 207), "period 3": (148, 103, 189),
                "period 4": (255, 127, 14), "longer period": (140, 86, 75), "quasi-periodic": (188, 189, 34),
                "chaotic": (214, 39, 40), "transient": (127, 127, 127), "steady": (0, 0, 0),
                "failed": (227, 119, 194)}


def color_class(label: str) -> str:
    """The colour key of a class label (``period 7`` -> ``longer period``)."""
    return label if label in CLASS_COLORS else "longer period"


def _label(r: dict) -> str:
    return f"period {r['period']}" if r["kind"] == "period" else r["kind"]


def _points(res, model: str, section: str = "slip"):
    """(k1, x, class label) of every kept section value of one model (N/m, m)."""
    rows = [(pt["k1"], x, _label(r)) for pt, r in zip(res.points, res.results) if r and pt["model"] == model
            for x in r[f"{section}_x_m"]]
    if not rows:
        return np.zeros(0), np.zeros(0), []
    k, x, lab = zip(*rows)
    return np.array(k), np.array(x), list(lab)


def section_table(res, models):
    """One row per kept section value: k1_n_m, model, section, class, x_m (m)."""
    import pyarrow as pa
    cols: dict = {"k1_n_m": [], "model": [], "section": [], "class": [], "x_m": []}
    for m in models:
        for s in ("slip", "poincare"):
            k, x, lab = _points(res, m, s)
            cols["k1_n_m"] += k.tolist()
            cols["model"] += [m] * k.size
            cols["section"] += [s] * k.size
            cols["class"] += lab
            cols["x_m"] += x.tolist()
    types = {"k1_n_m": pa.float64(), "model": pa.string(), "section": pa.string(), "class": pa.string(),
             "x_m": pa.float64()}
    return pa.table({k: pa.array(v, types[k]) for k, v in cols.items()})


CLASS_COLUMNS = ("kind", "period", "exponent", "exponent_se", "spread", "n_windows", "settle_s", "t_end_s",
                 "n_slips", "mean_belt_m_s", "note")


def class_table(res):
    """One row per (model, k1): its class, period, exponent (1/s) and standard error, settle
    and decision times (s), slips, mean belt speed (m/s), the classifier's note, or the error."""
    import pyarrow as pa
    rows = []
    for pt, r, e in zip(res.points, res.results, res.errors):
        rows.append({"model": pt["model"], "k1_n_m": float(pt["k1"]),
                     **{c: (r[c] if r else None) for c in CLASS_COLUMNS}, "error": e})
    return pa.Table.from_pylist(rows)


def plot(res, summary: dict):
    """Per model the slip-onset section after the settle time coloured by class, the exponent
    with 2 standard errors over k1 (both models), and the paper's section overlaid as in the
    paper, as a matplotlib ``Figure``."""
    from rig.figures import new_figure

    models = list(summary["models"])
    fig, axs = new_figure(len(models) + 2, 1, width=10, height=3.0 * (len(models) + 2), sharex=True)
    fig.set_layout_engine("constrained")
    axs = axs[:, 0]
    n = max(len(summary["models"][m]["k1_n_m"]) for m in models)
    size = 0.8 if n > 100 else 6.0
    st = summary["setup"]
    for ax, m in zip(axs, models):
        k, x, lab = _points(res, m)
        seen = sorted({color_class(v) for v in lab}, key=list(CLASS_COLORS).index)
        for c in seen:
            sel = np.array([color_class(v) == c for v in lab])
            ms = summary["models"][m]
            count = sum(v for key, v in ms["count_by_class"].items() if color_class(key) == c)
            ax.scatter(k[sel], 1e3 * x[sel], s=size, color=np.array(CLASS_COLORS[c]) / 255, lw=0, rasterized=True,
                       label=f"{c} ({count} k1)")
        end = summary["models"][m]["paper_chaos_end_n_m"]
        ax.axvline(end, color=np.array(MODEL_COLORS[m]) / 255, ls="--", lw=1, label=f"paper: chaos ends at {end:g}")
        ax.set_ylabel(f"{m} model:\n$x_1$ at slip onset (mm)")
        ax.legend(loc="upper right", fontsize=7, markerscale=3 if size < 2 else 1, ncol=3)
    ax = axs[len(models)]
    for m in models:
        ms = summary["models"][m]
        e, se = np.array(ms["exponent_1_s"], float), np.array(ms["exponent_se_1_s"], float)
        color = np.array(MODEL_COLORS[m]) / 255
        ax.errorbar(ms["k1_n_m"], e, yerr=2 * np.nan_to_num(se), fmt="o", ms=1.5 if n > 100 else 3, lw=0.5,
                    color=color, label=f"{m}: exponent +- 2 standard errors")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_ylabel("largest transverse\nLyapunov exponent (1/s)")
    ax.legend(loc="lower right", fontsize=7)
    ax = axs[-1]
    for m in models:
        k, x, _ = _points(res, m, "poincare")
        ax.scatter(k, 1e3 * x, s=size / 2, color=np.array(MODEL_COLORS[m]) / 255, alpha=0.6, lw=0, rasterized=True)
        ax.scatter([], [], s=12, color=np.array(MODEL_COLORS[m]) / 255, label=f"{m} model")
    ax.set_ylabel("paper's section: $x_1$\nwhere $\\ddot x_1$ falls through 0 (mm)")
    ax.legend(loc="upper right", fontsize=7)
    ax.set_xlabel("$k_1$ (N/m)")
    lo, hi = st["k1_range_n_m"]
    pad = 0.02 * (hi - lo) or 0.05
    ax.set_xlim(lo - pad, hi + pad)
    axs[0].set_title(f"Fig. 4 by measures: {st['equations']} equations, {summary['engine']} engine, belt "
                     f"{1e3 * st['belt_speed_m_s']:.1f} mm/s, at most {st['duration_s']:g} s per point, "
                     f"{summary['resolution']['k1_count_per_model']} k1 per model"
                     f"{' (QUICK)' if summary['resolution']['quick'] else ''}", fontsize=10)
    return fig


#: Canvas sizes of the recording's charts.
DIAGRAM = dict(width=1000.0, height=230.0)
EXPONENT = dict(width=1000.0, height=180.0)


def _chart(k1_range, y_range, y_label: str, size: dict):
    from rig import recording as rec_

    return rec_.Chart(tuple(k1_range), tuple(y_range), "k1 [N/m]", y_label, **size)


def blueprint(models):
    """The recording's layout: per model its slip-onset diagram coloured by class, the
    exponents over k1, the set-up."""
    import rerun.blueprint as rrb

    d, e = _chart((0, 1), (0, 1), "", DIAGRAM), _chart((0, 1), (0, 1), "", EXPONENT)
    views = [d.view(f"/diagram/{m}", f"{m} model: x1 [mm] at slip onset over k1 [N/m], coloured by class")
             for m in models]
    views.append(e.view("/exponent", "largest transverse Lyapunov exponent [1/s] over k1 [N/m]"))
    return rrb.Blueprint(rrb.Horizontal(rrb.Vertical(*views),
                                        rrb.TextDocumentView(origin="/setup", name="set-up and findings"),
                                        column_shares=[3, 1]), collapse_panels=True)


def record(res, summary: dict, rec) -> None:
    """Log the study into the recording stream ``rec``: per model the slip-onset section
    coloured by class (k1 in N/m across, x1 in mm up), the exponents with 2 standard errors,
    the paper's chaos ends as vertical lines, the set-up and the classes as markdown."""
    from rig import recording as rec_

    models = list(summary["models"])
    k1 = np.array([pt["k1"] for pt in res.points])
    k1_range = rec_.padded(k1.min(), k1.max(), 0.02)
    for m in models:
        k, x, lab = _points(res, m)
        c = _chart(k1_range, rec_.padded(*(1e3 * x.min(), 1e3 * x.max()) if x.size else (0.0, 1.0)), "x1 [mm]",
                   DIAGRAM)
        c.log_axes(rec, f"/diagram/{m}")
        entries = []
        for key in sorted({color_class(v) for v in lab}, key=list(CLASS_COLORS).index):
            sel = np.array([color_class(v) == key for v in lab])
            c.log_points(rec, f"/diagram/{m}/{key.replace(' ', '_')}", k[sel], 1e3 * x[sel], CLASS_COLORS[key], 1.5)
            entries.append((key, CLASS_COLORS[key]))
        end = summary["models"][m]["paper_chaos_end_n_m"]
        if k1_range[0] <= end <= k1_range[1]:
            c.log_line(rec, f"/diagram/{m}/paper_end", [end, end], c.y_range, MODEL_COLORS[m], 1.0)
            entries.append((f"line: paper's chaos end {end:g} N/m", MODEL_COLORS[m]))
        c.log_legend(rec, f"/diagram/{m}/legend", entries)
    es = [(m, np.array(summary["models"][m]["k1_n_m"], float), np.array(summary["models"][m]["exponent_1_s"], float),
           np.nan_to_num(np.array(summary["models"][m]["exponent_se_1_s"], float))) for m in models]
    finite = np.concatenate([e[np.isfinite(e)] for _, _, e, _ in es] + [np.zeros(1)])
    e_chart = _chart(k1_range, rec_.padded(float(finite.min()), float(finite.max())), "exponent [1/s]", EXPONENT)
    e_chart.log_axes(rec, "/exponent")
    e_chart.log_hline(rec, "/exponent/zero", 0.0, (200, 200, 200))
    for m, kk, e, se in es:
        ok = np.isfinite(e)
        e_chart.log_points(rec, f"/exponent/{m}", kk[ok], e[ok], MODEL_COLORS[m], 1.5)
        bx = np.column_stack([kk[ok], kk[ok], np.full(ok.sum(), np.nan)]).ravel()
        by = np.column_stack([e[ok] - 2 * se[ok], e[ok] + 2 * se[ok], np.full(ok.sum(), np.nan)]).ravel()
        e_chart.log_line(rec, f"/exponent/{m}/bars", bx, by, MODEL_COLORS[m], 0.5)
    e_chart.log_legend(rec, "/exponent/legend", [(f"{m} model", MODEL_COLORS[m]) for m in models])
    rec_.log_markdown(rec, "/setup", setup_markdown(summary))


def _fmt(v, spec: str = ".3f") -> str:
    return "none" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, spec)


def setup_markdown(summary: dict) -> str:
    """The set-up and the measured classes as markdown (for the recording)."""
    st, cl, rows = summary["setup"], summary["classifier"], []
    for name, ms in summary["models"].items():
        band = ms["longest_chaotic_band_n_m"]
        counts = ", ".join(f"{k}: {v}" for k, v in ms["count_by_class"].items())
        rows.append(f"| {name} | {counts} | {'none' if band is None else f'{band[0]:.3f}-{band[1]:.3f}'} | "
                    f"{_fmt(ms['chaos_k1_max_n_m'])} | {ms['paper_chaos_end_n_m']:g} |")
    return (f"# Fig. 4 by measures\n\n{st['equations']} equations, {summary['engine']} engine; belt "
            f"{1e3 * st['belt_speed_m_s']:.2f} mm/s (pulley {st['pulley_deg_s']:g} deg/s), exciter "
            f"{st['exciter_rad_s']:g} rad/s; each point runs until decided, at most {st['duration_s']:g} s.\n\n"
            f"Classes: the slip-onset section repeats with period p (within {1e6 * cl['section_tol_m']:g} um), "
            f"or the largest Lyapunov exponent ({cl['window_s']:g} s windows) is clearly positive on a stationary "
            f"record of at least {cl['chaos_record_s']:g} s (chaotic), near 0 (quasi-periodic), the motion stops "
            f"(steady), or undecided (transient).\n\nk1 {st['k1_range_n_m'][0]:g}-{st['k1_range_n_m'][1]:g} N/m, "
            f"{summary['resolution']['k1_count_per_model']} values per model (paper: 5001)"
            f"{' - QUICK mode' if summary['resolution']['quick'] else ''}.\n\n"
            "| model | k1 by class | longest chaotic band (N/m) | last chaotic k1 (N/m) | paper: chaos ends |\n"
            "| --- | --- | --- | --- | --- |\n" + "\n".join(rows) + f"\n\nCaveat: {cl['transient_chaos_caveat']}.")
