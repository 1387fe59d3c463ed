"""docs/findings_stern_bearing.md: the stern-bearing studies of paper 000 (Figs. 4-16).

Study keys: ``run`` (``shaft-run``), ``map`` (``shaft-stability-map``), ``curves``
(``shaft-critical-curves``), ``kbm`` (``shaft-kbm-amplitudes``), ``grid``
(``shaft-linear-vs-numerical``), ``amplitudes`` (``shaft-amplitudes``), ``basin`` (``shaft-basin``).
Full resolution only: the quick studies cost about 90 s of CPU.
"""
from __future__ import annotations

import math

import numpy as np

from models import stern_bearing as sb
from rig.findings.core import Page, Results, Study, span

STUDIES = (Study("run", "shaft-run"), Study("map", "shaft-stability-map"), Study("curves", "shaft-critical-curves"),
           Study("kbm", "shaft-kbm-amplitudes"), Study("grid", "shaft-linear-vs-numerical"),
           Study("amplitudes", "shaft-amplitudes"), Study("basin", "shaft-basin"))
BASIN_RELEASES = (0.01, 0.1, 0.3, 1.0)   # m: the columns of the basin table


# --- stability: the map and the critical curves --------------------------------------------------

def map_curve(study, k_nl: str) -> list[tuple[float, float]]:
    """The map's critical mu over F, as (F, mu_c) pairs (``k_nl_0`` or ``k_nl_5``)."""
    return [(float(f), mu) for f, mu in study[k_nl]["critical_mu_over_F"].items()]


def map_min(study, k_nl: str) -> tuple[float, float]:
    """(F, mu_c) where the map's critical curve is lowest."""
    return min(map_curve(study, k_nl), key=lambda p: p[1])


def undamped_mu_c(study) -> float:
    """Closed-form critical mu for k_nl = 0 without damping (c1 = c2 = 0), with the study's values."""
    p = study.parameters
    return sb.critical_mu_closed_form({**p, "c1": 0.0, "c2": 0.0})


def facts(study, family: str) -> dict:
    """One family of critical-curve facts, ``label -> {min_mu|max_mu, at_F|at_c1}``."""
    return study["facts"][family]


def knl_for_minimum_at(study, F: float) -> float:
    """The k_nl (N/m^3) whose critical curve has its minimum at ``F`` (N): log-log interpolation of
    the minimum's F over the k_nl of Fig. 6."""
    pts = sorted((float(k.split("=")[1]), v["at_F"]) for k, v in facts(study, "fig6_mu_F_knl").items()
                 if float(k.split("=")[1]) > 0)
    knl, at = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
    return float(np.exp(np.interp(math.log(F), at[::-1], knl[::-1])))


def min_mu_span(study, family: str = "fig6_mu_F_knl") -> str:
    """Smallest and largest of the curves' minimum mu_c (k_nl > 0 for Fig. 6), ``a–b``."""
    return span([f["min_mu"] for k, f in facts(study, family).items() if k != "k_nl = 0"], ".3f")


def at_c1_span(study) -> str:
    """Smallest and largest c1 of the maxima of Figs. 8-9, ``a–b``."""
    return span([f["at_c1"] for fam in ("fig8_mu_c1_F", "fig9_mu_c1_knl") for f in facts(study, fam).values()],
                ".3f")


def F_span_unstable(study, mu: float, k_nl: float) -> str:
    """The preloads F (N, of 0.25-50 on the study's grid) where ``mu`` exceeds mu_c at ``k_nl``."""
    F = np.linspace(0.25, 50.0, int(study.points_per_curve))
    mc = sb.critical_mu({**study.parameters, "F": F, "k_nl": k_nl})
    inside = F[mc < mu]
    return span(inside, ".0f") if inside.size else "none"


def c1_step(study) -> float:
    """The c1 step of Figs. 8-9 (c1 from 0 to 1 N s/m)."""
    return 1.0 / (study.points_per_curve - 1)


def mu_c_span_over_c1(study, k_nl: float, F: float) -> str:
    """Smallest and largest critical mu over c1 = 0-1 at (k_nl, F), as ``a–b``."""
    c1 = np.linspace(0.0, 1.0, int(study.points_per_curve))
    mu = sb.critical_mu({**study.parameters, "c1": c1, "F": F, "k_nl": k_nl})
    return span(mu[np.isfinite(mu)], ".2f")


# --- amplitudes: KBM, harmonic balance and the sweeps -------------------------------------------

def kbm_err(study, mu: str, variant: str, comp: str) -> float:
    """Relative error (%) of a KBM variant's amplitude ``comp`` (x, y, vx) against the rig at ``mu``."""
    return 100.0 * study["cases"][f"mu={mu}"][variant][comp]["relative_error"]


def error_range(case, variant: str) -> str:
    """The smallest and largest |relative error| (%) of ``variant``'s x, y, x' amplitudes, ``a–b``."""
    errs = [100 * abs(case[variant][k]["relative_error"]) for k in ("x", "y", "vx")]
    return span(errs, ".1f" if max(errs) < 10 else ".0f")


def hb(case, n: int) -> dict:
    """Harmonic balance with ``n`` harmonics (a row of ``harmonic_balance.by_N``)."""
    return next(r for r in case["harmonic_balance"]["by_N"] if r["n_harmonics"] == n)


def hb_last(case) -> dict:
    """Harmonic balance with the most harmonics run."""
    return case["harmonic_balance"]["by_N"][-1]


def kbm_low_span(study) -> str:
    """How far first-order KBM is low, over pure slip (mu = 0.31, either variant) and stick-slip
    (mu = 0.43, variable sign): the smallest and largest |error| (%), ``a–b``."""
    errs = [abs(kbm_err(study, mu, v, c)) for mu, v in (("0.31", "kbm_slip"), ("0.43", "kbm_stick-slip"))
            for c in ("x", "y", "vx")]
    return span(errs, ".0f")


def hb_converged_from(case, tol: float = 1e-6) -> int:
    """The fewest harmonics from which x changes by less than ``tol`` (relative) up to the last."""
    rows = case["harmonic_balance"]["by_N"]
    last = rows[-1]["x"]
    return next(r["n_harmonics"] for r in rows if abs(r["x"] - last) <= tol * abs(last))


def sweep(study, name: str) -> list:
    """The runs of one amplitude sweep (``mu``, ``c1``, ``F``, ``k_nl``), in order of value."""
    return sorted(study["sweeps"][name], key=lambda e: e["value"])


def regimes(study, name: str, field: str = "x", unit: str = "m") -> str:
    """The sweep as runs of one regime: ``0.28 rest; 0.31 pure slip (x 0.022 m); 0.35–0.51
    stick-slip (x 0.034–0.045 m)``; a rest run shows no amplitude."""
    groups: list[list] = []
    for e in sweep(study, name):
        regime = e["regime"]
        if groups and groups[-1][0] == regime:
            groups[-1][1].append(e)
        else:
            groups.append([regime, [e]])
    parts = []
    for regime, runs in groups:
        vals = [r["value"] for r in runs]
        where = f"{vals[0]:g}" if len(vals) == 1 else f"{vals[0]:g}–{vals[-1]:g}"
        amp = [r["numerical"][field] for r in runs]
        rest = "equilibrium" in regime
        regime = "at rest" if rest else regime
        what = "" if rest else (f" ({field} {amp[0]:.3f} {unit})" if len(amp) == 1
                                            else f" ({field} {amp[0]:.3f} → {amp[-1]:.3f} {unit})")
        parts.append(f"{where} {regime}{what}")
    return "; ".join(parts)


def change_pct(study, name: str, field: str = "x") -> float:
    """The spread of ``field`` over a sweep, (max - min) / min in percent."""
    v = [e["numerical"][field] for e in sweep(study, name)]
    return 100.0 * (max(v) - min(v)) / min(v)


def peak(study, name: str, field: str = "y") -> dict:
    """The run of a sweep with the largest ``field``."""
    return max(sweep(study, name), key=lambda e: e["numerical"][field])


def grid_bracket_span(study) -> str:
    """The bisected numerical boundary against the linear one: smallest and largest ratio of the
    bracket's ends to the linear mu_c over the grid's F, ``a–b``."""
    r = [e for b in study.refined_boundary.values() for e in
         (b["numerical_mu_bracket"][0] / b["linear_mu"], b["numerical_mu_bracket"][1] / b["linear_mu"])]
    return span(r, ".3f")


def lines(study, F: float | None = None, k_nl: float | None = None, dx0: float | None = None) -> list:
    """The basin's lines (one per F, k_nl, release) that match the given values."""
    return [ln for ln in study["lines"] if (F is None or ln["F"] == F) and (k_nl is None or ln["k_nl"] == k_nl)
            and (dx0 is None or math.isclose(ln["dx0"], dx0))]


def bracket(study, F: float, dx0: float, k_nl: float = 10.0) -> str:
    """The bracket of the lowest stick-slip mu, in units of the linear mu_c: ``0.675–0.750``."""
    (ln,) = lines(study, F, k_nl, dx0)
    return span(ln["bracket_fraction_of_mu_c"], ".3f")


def lowest_fraction(study, F: float, dx0: float, k_nl: float = 10.0) -> float:
    """The lowest mu (in units of mu_c) found in stick-slip from release ``dx0`` at (F, k_nl)."""
    (ln,) = lines(study, F, k_nl, dx0)
    return ln["lowest_cycle_fraction_of_mu_c"]


def mu_c_at(study, F: float, k_nl: float = 10.0) -> float:
    """The linear critical mu of the basin's line at (F, k_nl)."""
    return lines(study, F, k_nl)[0]["linear_mu_c"]


def releases(study, F: float, k_nl: float = 10.0) -> list[float]:
    """The releases (m) run at (F, k_nl)."""
    return sorted({ln["dx0"] for ln in lines(study, F, k_nl)})


def release_map(study, F: float = 35.0, k_nl: float = 10.0) -> str:
    """Per release at (F, k_nl): its bracket, ``0.01 m: 0.960–1.020; ...``."""
    return "; ".join(f"{d:g} m: {bracket(study, F, d, k_nl)}" for d in releases(study, F, k_nl))


def supercritical(study, k_nl: float) -> str:
    """Where the Hopf onset is supercritical at ``k_nl``, ``a–b N`` (or ``none``)."""
    ranges = study["supercritical_F_ranges_by_k_nl"].get(f"{k_nl:g}", [])
    return ", ".join(f"{a:g}–{b:g} N" for a, b in ranges) or "none"


def onset_agreement(study) -> str:
    """``n of m``: preloads where the basin's numerical onset type agrees with the normal form."""
    checks = study["onset_check"].values()
    return f"{sum(bool(c['agree']) for c in checks)} of {len(checks)}"


def disagreeing_F(study) -> str:
    """The preloads (N) where the basin and the normal form disagree on the onset type."""
    return ", ".join(f for f, c in study["onset_check"].items() if not c["agree"]) or "none"


def fold_of(study, F: float) -> dict:
    """The basin study's fold of cycles at preload ``F`` (``fold_of_cycles.by_F``)."""
    (f,) = [f for f in study["fold_of_cycles"]["by_F"] if f["F"] == F]
    return f


def fold_text(study, F: float) -> str:
    """The fold at ``F`` as ``0.4939 (±0.0003)`` in units of mu_c, or why there is none."""
    f = fold_of(study, F)
    if f["kind"] != "fold":
        return "no fold found" if f["kind"] == "none" else f"none ({f['kind']})"
    change = f["eps_change_mu"] / f["linear_mu_c"]
    return f"{f['fold_fraction_of_mu_c']:.4f}" + (f" (±{change:.4f})" if math.isfinite(change) else "")


def fold_in_bracket(study) -> str:
    """``n of m``: preloads whose fold lies in the widest release's bracket."""
    fs = [f for f in study["fold_of_cycles"]["by_F"] if f.get("fold_in_bracket") is not None]
    return f"{sum(f['fold_in_bracket'] for f in fs)} of {len(fs)}"


def fold_below_cycles(study) -> str:
    """``n of m``: preloads with a fold whose fold lies below the lowest mu any release found in
    stick-slip (as the exact boundary of the subcritical region must)."""
    fs = [f for f in study["fold_of_cycles"]["by_F"] if f.get("fold_below_lowest_cycle") is not None]
    return f"{sum(f['fold_below_lowest_cycle'] for f in fs)} of {len(fs)}"


def folds_missing(study) -> str:
    """The preloads (N) where the continuation found no fold, ``11, 14``."""
    return ", ".join(f"{f['F']:g}" for f in study["fold_of_cycles"]["by_F"] if f["kind"] != "fold") or "none"


def fold_eps(study) -> str:
    """The regularizations (m/s) of the fold, ``1e-2, 3e-3, 1e-3``."""
    return ", ".join(f"{e:g}" for e, _h in study["fold_of_cycles"]["eps_steps"])


FUNCTIONS = {f.__name__: f for f in (
    fold_of, fold_text, fold_in_bracket, fold_below_cycles, folds_missing, fold_eps,
    span, map_curve, map_min, min_mu_span, at_c1_span, F_span_unstable, kbm_err, undamped_mu_c, facts,
    knl_for_minimum_at, c1_step, mu_c_span_over_c1, error_range, hb, hb_last, kbm_low_span, hb_converged_from,
    regimes, change_pct, peak, grid_bracket_span, bracket, lowest_fraction, mu_c_at, release_map,
    supercritical, onset_agreement, disagreeing_F)}


def basin_table(r: Results) -> str:
    """Lowest mu in stick-slip per (F, release) at k_nl = 10, as a bracket in units of mu_c."""
    b = r["basin"]
    head = ("| F [N] | μ_c | onset (Hopf l1) | " + " | ".join(f"{d:g} m" for d in BASIN_RELEASES)
            + " | fold of cycles / μ_c (change over the last eps) |\n"
            "| --- | --- | --- | " + "--- | " * (len(BASIN_RELEASES) + 1))
    rows = []
    for F in sorted({ln["F"] for ln in lines(b, k_nl=10.0)}):
        if not all(lines(b, F, 10.0, d) for d in BASIN_RELEASES):
            continue
        onset = b["onset_by_F"][f"{F:g}"]["onset"]
        rows.append(f"| {F:g} | {mu_c_at(b, F):.3f} | {onset} | "
                    + " | ".join(bracket(b, F, d) for d in BASIN_RELEASES) + f" | {fold_text(b, F)} |")
    return head.rstrip() + "\n" + "\n".join(rows)


FIGURES = {"docs/figures/stern_bearing/fig12_basin.png": ("basin", "fig12_basin.png"),
           "docs/figures/stern_bearing/basin_map.png": ("basin", "basin_map.png"),
           "docs/figures/stern_bearing/harmonic_balance_mu0.31.png": ("kbm", "harmonic_balance_mu0.31.png")}
PAGE = Page("stern_bearing", "docs/findings_stern_bearing.md", STUDIES, {"basin": basin_table}, FUNCTIONS,
            quick=False, figures=FIGURES)
