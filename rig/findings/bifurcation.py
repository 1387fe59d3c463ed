"""docs/findings_bifurcation.md: Fig. 4 measured (``fig4-bifurcation``: classes with exponents on
the batched engine, the rig's check) and its periodic orbits continued (``fig4-orbits``).

Study keys: ``b201`` the classes at the default 201 k1 per model (exact equations, the rig's
start, with the engine check on the Exudyn rig); ``orbits`` the branches of both models over
their 101-k1 diagram; ``orbits_h2`` the simplified model's branches at half the RK4 step (how
far the located bifurcations move with the step); ``slowbelt`` the simplified model's branches
with the belt at the full model's measured mean speed (the belt-speed difference's effect).
Full resolution only: the quick forms would show nothing the tests do not.
"""
from __future__ import annotations

import math
import statistics

from rig.findings.core import Page, Results, Study, span

BATCHED = {"engine": "batched"}
#: The belt of ``slowbelt``: the pulley at 5.6 deg/s (9.8 mm/s with r_bp = 0.1 m), chosen as the
#: full model's mean belt speed near k1 = 85 N/m (measured on the page beside it: ``belt``).
SLOW_PULLEY_DEG_S = 5.6
STUDIES = (Study("b201", "fig4-bifurcation", BATCHED),
           Study("orbits", "fig4-orbits"),
           Study("orbits_h2", "fig4-orbits", {"models": "simplified", "h": 1.25e-4, "k1_count": 21}),
           Study("slowbelt", "fig4-orbits", {"models": "simplified", "omega_p": SLOW_PULLEY_DEG_S}))
MODELS = ("simplified", "full")


# --- the brute-force classes (fig4-bifurcation) ---------------------------------------------------

def model(study, name: str) -> dict:
    """One model's figures of a run (``models.<name>``)."""
    return study["models"][name]


def bands(study, name: str, limit: int = 6, digits: int = 2) -> str:
    """The widest chaotic bands (N/m) in k1 order, ``83.60-84.80, 85.20-85.55 and 7 more``."""
    every = model(study, name)["chaotic_bands_n_m"]
    widest = sorted(sorted(every, key=lambda b: b[1] - b[0], reverse=True)[:limit])
    text = ", ".join(span(b, f".{digits}f", "-") for b in widest) or "none"
    return text + (f" and {len(every) - len(widest)} narrower" if len(every) > len(widest) else "")


def count_by_class(study, name: str) -> str:
    """``period 1: 52, period 3: 3, chaotic: 34, transient: 11``."""
    return ", ".join(f"{k}: {v}" for k, v in model(study, name)["count_by_class"].items())


def chaos_end_near(study, name: str, k1: float, digits: int = 3) -> str:
    """The end of a chaotic band nearest ``k1`` (N/m): the last chaotic k1, what follows and
    how many band ends there are, ``85.520 (then period 3 at 85.545; 1 of 13 ends)``; the grid
    step is its uncertainty."""
    ends = model(study, name)["chaos_ends"]
    if not ends:
        return "none"
    e = min(ends, key=lambda e: abs(e["k1_chaotic"] - k1))
    return (f"{e['k1_chaotic']:.{digits}f} (then {e['class_next']} at {e['k1_next']:.{digits}f}; "
            f"1 of {len(ends)} ends)")


def chaotic_exponent(study, name: str) -> str:
    """The exponents of the chaotic points: median and range (1/s), ``0.14 (0.06-0.21)``."""
    m = model(study, name)
    lam = [x for x, c in zip(m["exponent_1_s"], m["class"]) if c == "chaotic"]
    if not lam:
        return "none"
    return f"{statistics.median(lam):.3f} ({min(lam):.3f}-{max(lam):.3f})"


def belt(study, name: str) -> str:
    """The model's mean belt speed over its k1 (mm/s, min-max) and its shortfall from the program."""
    v = [x for x in model(study, name)["mean_belt_m_s"] if math.isfinite(x)]
    prog = study["setup"]["belt_speed_m_s"]
    lo, hi = min(v), max(v)
    return (f"{1e3 * lo:.2f}-{1e3 * hi:.2f} mm/s ({100 * (1 - hi / prog):.0f}-{100 * (1 - lo / prog):.0f} % "
            f"below the programmed {1e3 * prog:.3f} mm/s)")


def belt_at(study, name: str, k1: float) -> float:
    """The model's mean belt speed (mm/s) at the grid k1 nearest ``k1``."""
    m = model(study, name)
    i = min(range(len(m["k1_n_m"])), key=lambda j: abs(m["k1_n_m"][j] - k1))
    return 1e3 * m["mean_belt_m_s"][i]


def classes_table(r: Results) -> str:
    """:func:`classes_markdown` of ``b201``."""
    return classes_markdown(r["b201"])


def classes_markdown(s: dict) -> str:
    """Per model of a fig4-bifurcation run's ``measured`` figures ``s``: k1 and step, counts by
    class, the chaotic fraction, the widest bands, the exponent of the chaotic points, the end
    of chaos nearest the paper's, the paper's."""
    rows = ["| model | k1 (step) | classes | chaotic | widest chaotic bands (N/m) | exponent of the chaotic "
            "points, median (range), 1/s | end of chaos nearest the paper's (N/m) | paper: chaos ends |",
            "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    step = s["resolution"]["k1_step_n_m"]
    for name in s["models"]:
        m = model(s, name)
        paper = m["paper_chaos_end_n_m"]
        rows.append(f"| {name} | {len(m['k1_n_m'])} ({step:g}) | {count_by_class(s, name)} | "
                    f"{100 * m['chaotic_fraction']:.0f} % | {bands(s, name, 4)} | {chaotic_exponent(s, name)} | "
                    f"{chaos_end_near(s, name, paper)} | {paper:g} |")
    return "\n".join(rows)


def _cls(b: dict) -> str:
    c = f"period {b['period']}" if b["kind"] == "period" else b["kind"]
    return f"{c}, {b['exponent']:+.3f} ± {b['exponent_se']:.3f}"


def engine_check_table(r: Results) -> str:
    """The engine check of ``b201``: per (model, k1) the pointwise deviation over the first
    seconds and the class and exponent (1/s, ± standard error) of each engine."""
    c = r["b201"]["engine_check"]
    rows = [f"| model, k1 (N/m) | x1, y1: max deviation over {c['compare_s']:g} s (um) | batched: class, exponent "
            "(1/s) | Exudyn rig: class, exponent (1/s) |", "| --- | --- | --- | --- |"]
    for p in c["points"]:
        if "error" in p:
            rows.append(f"| {p['model']} {p['k1']:g} | failed: {p['error']} | | |")
            continue
        pw = p["pointwise"]
        rows.append(f"| {p['model']} {p['k1']:g} | {pw['x1_max_um']:.3f}, {pw['y1_max_um']:.3f} | "
                    f"{_cls(p['batched'])} | {_cls(p['rig'])} |")
    return "\n".join(rows)


# --- the periodic orbits (fig4-orbits) -------------------------------------------------------------

def events(study, name: str, kind: str | None = None, period: int | None = None) -> list[dict]:
    """The located bifurcations of a model's branches (of ``kind`` and branch ``period``)."""
    return [e for e in model(study, name)["bifurcations"]
            if (kind is None or e["kind"] == kind) and (period is None or e["period"] == period)]


def doublings(study, name: str, digits: int = 4) -> str:
    """The period doublings, ``86.0727 (1 -> 2), 84.9423 (2 -> 4)`` (N/m)."""
    es = sorted(events(study, name, "period doubling"), key=lambda e: -e["k1_n_m"])
    return ", ".join(f"{e['k1_n_m']:.{digits}f} ({e['period']} -> {2 * e['period']})" for e in es) or "none"


def folds(study, name: str, digits: int = 4) -> str:
    """The folds, ``83.1800 (period 1), 84.3091 (period 2)`` (N/m)."""
    es = events(study, name, "fold")
    return ", ".join(f"{e['k1_n_m']:.{digits}f} (period {e['period']})" for e in es) or "none"


def stable(study, name: str, digits: int = 3) -> str:
    """Per period the k1 intervals with a stable orbit, ``period 1: 86.094-88.000; period 2: ...``."""
    st = model(study, name)["stable_k1_n_m"]
    return "; ".join(f"period {p}: " + ", ".join(span(iv, f".{digits}f", "-") for iv in ivs)
                     for p, ivs in sorted(st.items(), key=lambda kv: int(kv[0]))) or "none"


def located_all(study) -> str:
    """``all located`` when every bifurcation's secant reached its tolerance, else how many not."""
    es = [e for name in study["models"] for e in events(study, name)]
    bad = sum(not e["located"] for e in es)
    return f"all {len(es)} located" if not bad else f"{bad} of {len(es)} not located (nearest branch point given)"


def failed_starts(study) -> str:
    """The doubled branches that could not be started, ``simplified period 4 at 84.922: ...``."""
    rows = [f"{name} period {f['period']} at {f['k1_n_m']:.3f} N/m" for name in study["models"]
            for f in model(study, name)["failed_starts"]]
    return ", ".join(rows) or "none"


def shift(a, b, name: str, kind: str, period: int) -> str:
    """How far each bifurcation of ``kind`` on period-``period`` branches of run ``a`` moves in
    run ``b`` (the nearest of the same kind and period), ``86.0727 -> 86.0731 (+4.0e-4)``."""
    out = []
    for e in sorted(events(a, name, kind, period), key=lambda e: -e["k1_n_m"]):
        other = events(b, name, kind, period)
        if not other:
            out.append(f"{e['k1_n_m']:.4f} -> none")
            continue
        o = min(other, key=lambda x: abs(x["k1_n_m"] - e["k1_n_m"]))
        out.append(f"{e['k1_n_m']:.4f} -> {o['k1_n_m']:.4f} ({o['k1_n_m'] - e['k1_n_m']:+.1e})")
    return ", ".join(out) or "none"


def max_shift(a, b, name: str, kind: str = "period doubling") -> float:
    """The largest move (N/m) of a ``kind`` bifurcation between runs ``a`` and ``b`` (same
    period, nearest); NaN if a run has none."""
    moves = [min(abs(o["k1_n_m"] - e["k1_n_m"]) for o in events(b, name, kind, e["period"]))
             for e in events(a, name, kind) if events(b, name, kind, e["period"])]
    return max(moves) if moves else math.nan


def diagram_classes(study, name: str) -> str:
    """The classes of a fig4-orbits run's brute-force diagram, ``period 1: 30, chaotic: 57``."""
    return ", ".join(f"{k}: {v}" for k, v in study["diagram"][name]["count_by_class"].items())


def orbits_table(r: Results) -> str:
    """Per model of ``orbits``: the period doublings, the folds, the stable ranges, the paper's end."""
    s = r["orbits"]
    rows = ["| model | seeds (N/m) | period doublings (N/m; periods) | folds (N/m) | stable orbits (N/m) "
            "| paper: chaos ends |", "| --- | --- | --- | --- | --- | --- |"]
    for name in s["models"]:
        m = model(s, name)
        rows.append(f"| {name} | {', '.join(f'{k:g}' for k in m['seed_k1_n_m'])} | {doublings(s, name)} | "
                    f"{folds(s, name)} | {stable(s, name)} | {m['paper_chaos_end_n_m']:g} |")
    return "\n".join(rows)


def class_runs(study, name: str, label: str, lo: float = -math.inf, hi: float = math.inf, digits: int = 3) -> str:
    """The unbroken runs of k1 (N/m) of class ``label`` within [lo, hi], ``84.000-85.000, 85.875``."""
    m = model(study, name)
    runs: list[list[float]] = []
    prev = False
    for k, c in zip(m["k1_n_m"], m["class"]):
        here = c == label and lo <= k <= hi
        if here and prev:
            runs[-1][1] = k
        elif here:
            runs.append([k, k])
        prev = here
    return ", ".join(span(r, f".{digits}f", "-") for r in runs) or "none"


def doublings_along_k1(study, name: str) -> str:
    """The brute-force diagram's period doublings between neighbouring k1, ``86.050-86.075 (1 -> 2)``."""
    return ", ".join(f"{d['k1_from']:.3f}-{d['k1_to']:.3f} ({d['period_from']} -> {d['period_to']})"
                     for d in model(study, name)["period_doublings_along_k1"]) or "none"


def class_mismatches(study) -> str:
    """The engine check's points where the two engines' classes differ, ``full 88: period 1 / chaotic``."""
    def label(b):
        return f"period {b['period']}" if b["kind"] == "period" else b["kind"]
    rows = [f"{p['model']} {p['k1']:g} N/m: {label(p['batched'])} (batched, exponent {p['batched']['exponent']:+.3f} "
            f"± {p['batched']['exponent_se']:.3f} /s) against {label(p['rig'])} (rig, {p['rig']['exponent']:+.3f} "
            f"± {p['rig']['exponent_se']:.3f} /s)" for p in study["engine_check"]["points"]
            if "rig" in p and label(p["rig"]) != label(p["batched"])]
    return "; ".join(rows) or "none"


def event_k1(study, name: str, kind: str, period: int, near: float) -> float:
    """The k1 (N/m) of the located ``kind`` on period-``period`` branches nearest ``near``."""
    return min((e["k1_n_m"] for e in events(study, name, kind, period)), key=lambda k: abs(k - near))


TABLES = {"classes": classes_table, "engine_check": engine_check_table, "orbits": orbits_table}
FUNCTIONS = {f.__name__: f for f in (
    span, bands, count_by_class, chaos_end_near, chaotic_exponent, belt, belt_at, events, doublings, folds, stable,
    located_all, failed_starts, shift, max_shift, diagram_classes, class_runs, doublings_along_k1, class_mismatches,
    event_k1)}
FIGURES = {"docs/findings_bifurcation_classes.png": ("b201", "bifurcation.png"),
           "docs/findings_bifurcation_orbits.png": ("orbits", "orbits.png"),
           "docs/findings_bifurcation_orbits_slowbelt.png": ("slowbelt", "orbits.png")}
PAGE = Page("bifurcation", "docs/findings_bifurcation.md", STUDIES, TABLES, FUNCTIONS, quick=False, figures=FIGURES)
