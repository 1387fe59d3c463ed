"""docs/findings_bifurcation.md: Fig. 4 (``fig4-bifurcation``) at every resolution the page shows.

Study keys: ``e201`` the Exudyn rig and ``b201`` the batched engine, both at the default 201 k1
per model, ``settled`` / ``zoom`` 120 s runs with 80 s dropped (101 k1 over 83-88, 51 k1 over
84.5-85 N/m), ``b5001`` the paper's resolution, ``ezoom`` the rig at 0.01 N/m around the paper's
threshold, and ``v10`` ... ``long17`` the exploration of the
set-up (belt speed, exciter, constant torque Q) on the batched engine. Periods are those of the
slip-onset section, by ``repeat_lag`` (section points per period; 0 = irregular).
Full resolution only: the quick forms would show nothing the lab stand's quick page does not.
"""
from __future__ import annotations

import statistics
from collections import Counter

from rig.findings.core import Page, Results, Study, span

BATCHED = {"engine": "batched"}
SETTLED = {**BATCHED, "t_transient": 80.0}
#: The exploration: pulley speed (deg/s; 7.2 deg/s = 12.6 mm/s with r_bp = 0.1 m), exciter, Q.
EXPLORATION: tuple[tuple[str, dict], ...] = (
    ("v10", {"omega_p": 5.7}), ("v126", {}), ("v17", {"omega_p": 9.7}), ("v18", {"omega_p": 10.3}),
    ("v20", {"omega_p": 11.5}), ("v50", {"omega_p": 28.6}))
EXPLORATION_3K1: tuple[tuple[str, dict], ...] = (("exc200", {"omega_un": 1256.6}), ("exc95", {"omega_un": 600.0}),
                   ("exc32", {"omega_un": 200.0}), ("q03", {"Q": 0.03}), ("q09", {"Q": 0.09}))
THREE_K1 = {"k1_min": 84.0, "k1_max": 86.0, "k1_count": 3}

STUDIES = (Study("e201", "fig4-bifurcation"),
           Study("b201", "fig4-bifurcation", BATCHED),
           Study("settled", "fig4-bifurcation", {**SETTLED, "k1_count": 101}, duration=120.0),
           Study("zoom", "fig4-bifurcation", {**SETTLED, "k1_min": 84.5, "k1_max": 85.0, "k1_count": 51},
                 duration=120.0),
           Study("b5001", "fig4-bifurcation", {**BATCHED, "k1_count": 5001}),
           Study("ezoom", "fig4-bifurcation", {"k1_min": 84.2, "k1_max": 84.8, "k1_count": 61}),
           *(Study(k, "fig4-bifurcation", {**BATCHED, "k1_count": 21, **s}) for k, s in EXPLORATION),
           *(Study(k, "fig4-bifurcation", {**BATCHED, **THREE_K1, **s}) for k, s in EXPLORATION_3K1),
           Study("long17", "fig4-bifurcation", {**BATCHED, "omega_p": 10.0, "k1_min": 84.0, "k1_max": 86.0,
                                                 "k1_count": 2}, duration=200.0))
MODELS = ("simplified", "full")


# --- measures of one model's slip-onset section ---------------------------------------------------

def section(study, model: str, name: str = "slip") -> dict:
    """One model's section summary (``models.<model>.<name>``)."""
    return study["models"][model][name]


def classes(sec: dict, periods=(1, 2, 3, 4)) -> str:
    """``a / b / c / d / irregular`` counts of k1 by period; longer periods, and k1 without a single
    section point (no slip onset: the repeat test has nothing to repeat), are named when present."""
    empty = [n == 0 for n in sec.get("n_points", [1] * len(sec["repeat_lag"]))]
    count = Counter(lag for lag, e in zip(sec["repeat_lag"], empty) if not e)
    longer = sum(v for k, v in count.items() if k not in periods and k != 0)
    text = " / ".join(str(count.get(p, 0)) for p in periods)
    return (text + (f" / {longer} longer" if longer else "") + f" / {count.get(0, 0)}"
            + (f" (and {sum(empty)} without a slip onset)" if any(empty) else ""))


def slips_per_s(study, model: str) -> float:
    """Slip onsets per second of the registered window (median over k1): ~0.6 /s is the stick-slip
    cycle; several per second, a fast oscillation crossing the -v_slip threshold."""
    return median(study, model, "n_points") / (study["setup"]["duration_s"] - study["setup"]["t_transient_s"])


def no_slip_count(study, model: str) -> int:
    """k1 without a single slip onset."""
    return sum(n == 0 for n in section(study, model)["n_points"])


def runs_of(sec: dict, period: int) -> list[tuple[float, float]]:
    """The unbroken runs of k1 (first, last; N/m) whose period is ``period`` (0: irregular)."""
    out: list[tuple[float, float]] = []
    start = last = None
    for k, lag in zip(sec["k1_n_m"], sec["repeat_lag"]):
        if lag == period:
            start = k if start is None else start
            last = k
        elif start is not None and last is not None:
            out.append((start, last))
            start = None
    if start is not None and last is not None:
        out.append((start, last))
    return out


def windows(study, model: str, period: int, digits: int = 3, longest_first: bool = False, limit: int = 12) -> str:
    """The runs of ``period`` as ``83.0-83.15, 84.0`` (N/m; the ``limit`` widest when ``longest_first``)."""
    every = runs_of(section(study, model), period)
    runs = sorted(sorted(every, key=lambda r: r[1] - r[0], reverse=True)[:limit]) if longest_first else every[:limit]
    text = ", ".join(span(r, f".{digits}f", "-") for r in runs)
    more = len(every) - len(runs)
    return (text or "none") + (f" and {more} more" if more > 0 else "")


def longest(study, model: str, digits: int = 3) -> str:
    """The longest unbroken irregular run (N/m) as ``a-b``."""
    run = section(study, model)["longest_irregular_run_n_m"]
    return f"{run[0]:.{digits}f}-{run[1]:.{digits}f}" if run else "none"


def around_longest(study, model: str, digits: int = 3) -> str:
    """What borders the longest irregular run: ``period 1 up to 84.625, period 2 from 85.425``."""
    sec = section(study, model)
    run = sec["longest_irregular_run_n_m"]
    if not run:
        return "no irregular run"
    k1, lag = sec["k1_n_m"], sec["repeat_lag"]
    i, j = k1.index(run[0]), k1.index(run[1])

    def name(p):
        return f"period {p}" if p else "irregular"
    left = f"{name(lag[i - 1])} up to {k1[i - 1]:.{digits}f}" if i > 0 else "the grid's start"
    right = f"{name(lag[j + 1])} from {k1[j + 1]:.{digits}f}" if j + 1 < len(k1) else "the grid's end"
    return f"{left}, {right}"


def _chaos_end(study, model: str, k1: float):
    """Index of the last irregular k1 below ``k1`` that a periodic k1 follows (None: none)."""
    sec = section(study, model)
    ks, lag = sec["k1_n_m"], sec["repeat_lag"]
    ends = [i for i in range(len(ks) - 1) if ks[i] < k1 and lag[i] == 0 and lag[i + 1] != 0]
    return (sec, ends[-1]) if ends else (sec, None)


def chaos_end_k1(study, model: str, k1: float) -> float:
    """The last irregular k1 (N/m) below ``k1`` that a periodic k1 follows (NaN: none)."""
    sec, i = _chaos_end(study, model, k1)
    return float("nan") if i is None else sec["k1_n_m"][i]


def chaos_end_below(study, model: str, k1: float, digits: int = 3) -> str:
    """:func:`chaos_end_k1` and the periodic window after it: ``84.450 N/m, then period 1 from
    84.475 to 85.000 N/m``."""
    sec, i = _chaos_end(study, model, k1)
    if i is None:
        return "none"
    ks, lag = sec["k1_n_m"], sec["repeat_lag"]
    window = next((a, b) for a, b in runs_of(sec, lag[i + 1]) if a == ks[i + 1])
    return (f"{ks[i]:.{digits}f} N/m, then period {lag[i + 1]} from {window[0]:.{digits}f} "
            f"to {window[1]:.{digits}f} N/m")


def regime_at(study, model: str, k1: float) -> str:
    """The class of the k1 nearest ``k1`` (N/m): ``period 1`` or ``irregular``."""
    sec = section(study, model)
    i = min(range(len(sec["k1_n_m"])), key=lambda n: abs(sec["k1_n_m"][n] - k1))
    lag = sec["repeat_lag"][i]
    return f"period {lag}" if lag else "irregular"


def median(study, model: str, field: str, name: str = "slip") -> float:
    """The median over k1 of a per-k1 list of a section (``n_points``, ``n_distinct``)."""
    return statistics.median(section(study, model, name)[field])


def irregular_pct(study, model: str) -> float:
    """Share of irregular k1 (%)."""
    return 100.0 * section(study, model)["irregular_fraction"]


def _common_lags(a, b, model: str) -> list[tuple[int, int]]:
    """(period in ``a``, period in ``b``) at every k1 the two studies share."""
    sa, sb = section(a, model), section(b, model)
    lag_b = {round(k, 6): lag for k, lag in zip(sb["k1_n_m"], sb["repeat_lag"])}
    return [(x, lag_b[round(k, 6)]) for k, x in zip(sa["k1_n_m"], sa["repeat_lag"]) if round(k, 6) in lag_b]


def same_class(a, b, model: str) -> str:
    """At the k1 both studies share: how many have the same class (period, or irregular), ``n of m``."""
    pairs = _common_lags(a, b, model)
    return f"{sum(x == y for x, y in pairs)} of {len(pairs)}"


def mismatch_kinds(a, b, model: str) -> str:
    """Where two studies disagree on a shared k1's class: ``x periodic in one and irregular in the
    other, y of different periods``."""
    pairs = _common_lags(a, b, model)
    one = sum((x == 0) != (y == 0) for x, y in pairs)
    both = sum(x != y and x and y for x, y in pairs)
    return f"{one} periodic in one engine and irregular in the other, {both} of different periods"


def doublings(study) -> int:
    """Period doublings along k1 found in both models (``period_doublings_along_k1``)."""
    return sum(len(section(study, m)["period_doublings_along_k1"]) for m in MODELS)


def edges(study, model: str, into: int, back: bool = False) -> str:
    """k1 (N/m) where the section changes from period 1 into ``into`` (``back``: from ``into`` to 1)."""
    changes = section(study, model)["regime_changes"]
    pick = [c["k1_to"] for c in changes
            if (c["period_from"], c["period_to"]) == ((into, 1) if back else (1, into))]
    return ", ".join(f"{k:.3f}" for k in pick) or "none"


def belt_mm_s(study) -> float:
    """The study's belt speed (mm/s)."""
    return 1e3 * study["setup"]["belt_speed_m_s"]


FUNCTIONS = {f.__name__: f for f in (
    classes, slips_per_s, no_slip_count, windows, longest, around_longest, chaos_end_k1, chaos_end_below, regime_at,
    median, irregular_pct, same_class, mismatch_kinds, doublings, edges, belt_mm_s)}


# --- the tables ------------------------------------------------------------------------------------

def _row(label: str, cells) -> str:
    return f"| {label} | " + " | ".join(str(c) for c in cells) + " |"


def main_drive_table(r: Results) -> str:
    """Exudyn rig and batched engine side by side at the same k1, per model."""
    cols = [(r["e201"], "simplified"), (r["b201"], "simplified"), (r["e201"], "full"), (r["b201"], "full")]
    head = ("| | simplified, Exudyn rig | simplified, batched | full, Exudyn rig | full, batched |\n"
            "| --- | --- | --- | --- | --- |")
    rows = [_row("slips per k1 (median)", [f"{median(s, m, 'n_points'):g}" for s, m in cols]),
            _row("distinct values (median)", [f"{median(s, m, 'n_distinct'):g}" for s, m in cols]),
            _row("k1 period 1 / 2 / 3 / 4 / irregular", [classes(section(s, m)) for s, m in cols]),
            _row("longest irregular run (N/m)", [longest(s, m) for s, m in cols]),
            _row("paper: chaos ends at", [s["models"][m]["paper_chaos_end_n_m"] for s, m in cols])]
    return head + "\n" + "\n".join(rows)


def settled_table(r: Results) -> str:
    """The settled run (120 s, 80 s dropped) per model: counts and windows."""
    s = r["settled"]
    head = "| | simplified (blue) | full (red) |\n| --- | --- | --- |"
    rows = [_row("k1 values period 1 / 2 / 3 / 4 / irregular", [classes(section(s, m)) for m in MODELS]),
            *(_row(f"period {p} (N/m)", [windows(s, m, p, 2) for m in MODELS]) for p in (1, 2, 3, 4)),
            _row("irregular bands, the widest (N/m)", [windows(s, m, 0, 2, longest_first=True, limit=4)
                                                       for m in MODELS]),
            _row("paper: chaos ends at", [f"{s['models'][m]['paper_chaos_end_n_m']} N/m" for m in MODELS])]
    return head + "\n" + "\n".join(rows)


def paper_resolution_table(r: Results) -> str:
    """The 5001-k1 run per model (also printed by ``scenarios/fig4_regimes.py RUN_DIR``)."""
    return regimes_table(r["b5001"])


def regimes_table(m: dict) -> str:
    """Markdown rows per model of a fig4-bifurcation run's ``measured`` figures: the k1 by period,
    the longest irregular run, where chaos is entered from period 1 and left into it."""
    rows = ["| model | k1 values | period 1 / 2 / 3 / 4 / irregular | irregular | longest irregular run (N/m) "
            "| period 1 -> irregular at (N/m) | irregular -> period 1 at (N/m) | paper: chaos ends |",
            "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for name in m["models"]:
        slip = section(m, name)
        rows.append(f"| {name} | {len(slip['k1_n_m'])} | {classes(slip)} | {100 * slip['irregular_fraction']:.1f} % "
                    f"| {longest(m, name)} | {edges(m, name, 0)} | {edges(m, name, 0, back=True)} "
                    f"| {m['models'][name]['paper_chaos_end_n_m']} N/m |")
    return "\n".join(rows)


def _fmt_range(r) -> str:
    return "-" if r is None else span(r, ".2f", "-")


def engine_check_table(r: Results) -> str:
    """The batched run's engine check: each sampled (model, k1) against the Exudyn rig."""
    check = r["b201"]["engine_check"]
    head = ("| model, k1 (N/m) | x1 over the first 1 s: max deviation (mm, of range) | Poincaré values, batched / rig: "
            "count, distinct, range (mm) | slip onsets, batched / rig: count, distinct, range (mm) |\n"
            "| --- | --- | --- | --- |")
    rows = []
    for p in check["points"]:
        cells = []
        for name in ("poincare", "slip"):
            s = p["sections"][name]
            cells.append(f"{s['n_points'][0]} / {s['n_points'][1]}, {s['n_distinct'][0]} / {s['n_distinct'][1]}, "
                         f"{_fmt_range(s['range_mm'][0])} / {_fmt_range(s['range_mm'][1])}")
        rows.append(f"| {p['model']} {p['k1']:g} | {p['pointwise_max_mm']:.4f} ({100 * p['pointwise_rel']:.2f} %) | "
                    + " | ".join(cells) + " |")
    return head + "\n" + "\n".join(rows)


def exploration_table(r: Results) -> str:
    """The set-up exploration: per study its belt, exciter, Q, k1 and each model's sections."""
    head = ("| belt (mm/s) | exciter (rad/s) | Q (N m) | duration (s) | k1 (N/m) "
            "| paper's section: points per k1, simplified / full | slip onsets per s, simplified / full "
            "| period 1 / 2 / 3 / 4 / irregular, simplified | the same, full |\n"
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    rows = []
    for key, _ in (*EXPLORATION, *EXPLORATION_3K1, ("long17", None)):
        s = r[key]
        k1 = section(s, "full")["k1_n_m"]
        rows.append(f"| {belt_mm_s(s):.1f} | {s['setup']['exciter_rad_s']:g} | {s['parameters']['Q']:g} | "
                    f"{s['setup']['duration_s']:g} | {k1[0]:g}-{k1[-1]:g} ({len(k1)}) | "
                    f"{median(s, 'simplified', 'n_points', 'poincare'):g} / "
                    f"{median(s, 'full', 'n_points', 'poincare'):g} | "
                    f"{slips_per_s(s, 'simplified'):.2g} / {slips_per_s(s, 'full'):.2g} | "
                    f"{classes(section(s, 'simplified'))} | {classes(section(s, 'full'))} |")
    return head + "\n" + "\n".join(rows)


TABLES = {"main_drive": main_drive_table, "settled": settled_table, "paper_resolution": paper_resolution_table,
          "engine_check": engine_check_table, "exploration": exploration_table}
FIGURES = {f"docs/findings_bifurcation_{name}.png": (key, "bifurcation.png")
           for name, key in (("exudyn", "e201"), ("batched", "b201"), ("batched_settled", "settled"),
                             ("batched_zoom", "zoom"), ("5001", "b5001"), ("exudyn_zoom", "ezoom"))}
PAGE = Page("bifurcation", "docs/findings_bifurcation.md", STUDIES, TABLES, FUNCTIONS, quick=False, figures=FIGURES)
