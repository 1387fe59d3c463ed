"""``shaft-basin``: the basin of the stick-slip cycle over (mu, F) and the release (Fig. 12).

The paper's Fig. 12 marks a region that is linearly stable but shows stick-slip in the
simulations. Whether a run finds it depends on how far it is released: below the critical
mu a subcritical Hopf point leaves the equilibrium stable for small disturbances while a
larger one crosses the unstable cycle into stick-slip. This study searches, per preload F
and release dx0, the lowest mu whose run ends in a sustained oscillation ("cycle"):

* a grid of mu at fixed fractions of the linear mu_c(F) (:data:`FRACTIONS`), one rig run each;
* bisection between the last "decays" and the first "cycle" of each line (``rounds``).

Lines: the Fig. 12 preloads (:data:`FIG12_F`) at each release of :data:`RELEASES`; at the set's
F (35 N: the paper's red dot) more releases (:data:`MAP_RELEASES`) for the (mu, release) map,
and other k_nl (:data:`KNL_LINES`). At each Fig. 12 preload the fold of limit cycles
(``rig.stern_bearing.fold``: continuation on the regularized law) is the exact boundary the
bracket approaches from above. Each F is also classified by the Hopf normal form
(``models.hopf``): the sign of the first Lyapunov coefficient predicts where the basin
reaches below mu_c. The red dot (the set's mu and F) is run at every release.

A point's verdict (:func:`verdict`): "cycle", "decays", "undecided" (decays, but at less
than half the linear rate) or "failed" (the run diverged or gave non-finite measures: it is
never counted as stable).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import partial

import numpy as np

from models import stern_bearing as sb
from models.hopf import hopf_point, supercritical_ranges
from models.parameters import ParameterSet
from rig.run import RunDiverged, RunFailed
from rig.signals import envelope_slope
from rig.stern_bearing import fold, onset_plots
from rig.stern_bearing.experiments import TITLES
from rig.stern_bearing.measures import steady_amplitudes
from rig.stern_bearing.rig import simulate
from rig.stern_bearing.studies import check_step
from rig.study import RunRequest, StudyResult
from rig.sweep import run_sweep
from rig.sweep_store import study_store

NAME = "shaft-basin"
WORKERS = 2
#: The version of a stored point (:func:`basin_point`), part of its store's key (rig.sweep_store).
STORE_VERSION = 1
#: Bisection rounds after the grid (each halves the bracket: 0.15 mu_c -> 0.075 mu_c).
ROUNDS = 1
#: The grid of each line: mu as fractions of the linear critical mu.
FRACTIONS = (0.3, 0.45, 0.6, 0.75, 0.9, 1.02)
FIG12_F = (8.0, 11.0, 14.0, 21.0, 28.0, 35.0, 42.0)
RELEASES = (0.01, 0.1, 0.3, 1.0)
MAP_RELEASES = (0.01, 0.03, 0.1, 0.3, 0.6, 1.0, 2.0)
KNL_LINES = ((5.0, (0.3,)), (20.0, (0.3,)))
#: The preloads (N) on which the onset type is scanned (0.25 N apart).
SCAN_F = list(np.arange(1.0, 50.001, 0.25))
QUICK = {"F": (8.0, 35.0), "releases": (0.01, 0.3), "map_releases": (0.01, 0.3), "knl": (),
         "fractions": (0.75, 1.02)}


# --- one point ------------------------------------------------------------------------------------

def verdict(m: dict, linear_rate: float) -> str:
    """How a run ended, from the measures of :func:`basin_point` and the linear growth rate
    max Re lambda (1/s) of its equilibrium.

    "cycle": stick or contact loss in the last 20 % (the equilibrium slides, so neither
    happens there), or grown beyond 1.5 dx0, or still growing, or a finite oscillation about a
    linearly unstable equilibrium (it cannot settle there: a large release shrinking onto the
    small supercritical cycle just above mu_c); "decays": below mu_c, the envelope falls at
    least at half the linear rate; "undecided": below mu_c, it falls more slowly.

    Raises
    ------
    RunDiverged
        If a measure is not finite (NaN compares False and would read as stable).
    """
    values = [m["x"], m["stick_fraction"], m["contact_lost_fraction"], m["growth_ratio"], linear_rate]
    if not all(np.isfinite(values)) or np.isnan(m["envelope_slope_1_s"]):
        raise RunDiverged(f"non-finite measures {m} (linear rate {linear_rate})")
    if m["stick_fraction"] > 0 or m["contact_lost_fraction"] > 0 or m["growth_ratio"] > 1.5 \
            or m["envelope_slope_1_s"] > 0:
        return "cycle"
    if linear_rate > 0:
        return "cycle" if m["x"] > 0 else "undecided"
    return "decays" if m["envelope_slope_1_s"] <= 0.5 * linear_rate else "undecided"


def basin_point(point: dict, base: ParameterSet, duration: float) -> dict:
    """One rig run of ``duration`` s at ``point`` (F, mu, k_nl and the release dx0, m) from the
    equilibrium + (dx0, 0): amplitudes of the last 20 %, envelope slope (1/s), verdict."""
    dx0 = point["dx0"]
    p = base.updated({k: v for k, v in point.items() if k != "dx0"}, source="basin point")
    run = simulate(p, None, duration, release=(dx0, 0.0))
    out = {k: float(v) for k, v in steady_amplitudes(run, 0.8 * duration).items()}
    out["growth_ratio"] = out["x"] / dx0
    out["envelope_slope_1_s"] = envelope_slope(run.time_s, run["x_m"], duration)
    out["linear_rate_1_s"] = float(sb.max_real_part(p))
    out["verdict"] = verdict(out, out["linear_rate_1_s"])
    out["sim_wall_s"] = run.stats.wall_s
    return out


# --- the search -----------------------------------------------------------------------------------

@dataclass
class Line:
    """The search along mu at one (F, k_nl, dx0): grid verdicts, then a bracket of the boundary."""

    F: float
    k_nl: float
    dx0: float
    mu_c: float
    grid: list          # (mu, verdict)
    lo: float = float("nan")  # highest mu known to decay below the lowest cycle
    hi: float = float("nan")  # lowest mu known to end in the cycle

    def point(self, mu) -> dict:
        return {"F": self.F, "k_nl": self.k_nl, "dx0": self.dx0, "mu": float(mu)}

    def bracket_from_grid(self) -> None:
        """The first "cycle" of the grid and the point below it, if that one decays."""
        for i, (mu, v) in enumerate(self.grid):
            if v == "cycle":
                self.hi = mu
                if i > 0 and self.grid[i - 1][1] == "decays":
                    self.lo = self.grid[i - 1][0]
                return

    def as_dict(self) -> dict:
        return {"F": self.F, "k_nl": self.k_nl, "dx0": self.dx0, "linear_mu_c": self.mu_c,
                "grid": [{"mu": mu, "verdict": v} for mu, v in self.grid],
                "lowest_cycle_mu": self.hi, "highest_decay_mu_below": self.lo,
                "lowest_cycle_fraction_of_mu_c": self.hi / self.mu_c,
                "bracket_fraction_of_mu_c": [self.lo / self.mu_c, self.hi / self.mu_c]}


class _Sweeper:
    """Runs point lists through :func:`rig.sweep.run_sweep` with one checkpoint; keeps every row."""

    def __init__(self, req: RunRequest, base: ParameterSet, duration: float, checkpoint):
        self.req, self.base, self.duration, self.checkpoint = req, base, duration, checkpoint
        self.rows, self.failed, self.wall_s, self.points = [], [], 0.0, 0
        self.workers = 1 if req.quick else WORKERS  # the quick form: no pool start-up

    def __call__(self, points: list, label: str) -> list:
        """Verdicts of ``points`` ("failed" where the run raised)."""
        def report(state):
            self.req.progress(state.fraction, f"{label}: {state}")

        check_step(self.base, points)
        res = run_sweep(partial(basin_point, base=self.base, duration=self.duration), points,
                        self.checkpoint, workers=self.workers, progress=report,
                        context={"params": self.base.as_dict(), "duration": self.duration})
        out = []
        for pt, r, err in zip(res.points, res.results, res.errors):
            if err is not None or r is None:
                self.failed.append({**pt, "error": err})
                out.append("failed")
            else:
                # judged again from the measures: a checkpoint of older code keeps its numbers
                r = {**r, "verdict": verdict(r, r["linear_rate_1_s"])}
                self.rows.append({**pt, **r})
                out.append(r["verdict"])
        self.wall_s += res.elapsed_s
        self.points += res.computed
        return out


def search(lines: list[Line], fractions, rounds: int, sweep: _Sweeper) -> None:
    """Grid and bisection of every line (in place); each stage is one parallel sweep."""
    pts = [ln.point(f * ln.mu_c) for ln in lines for f in fractions]
    verdicts = iter(sweep(pts, "basin grid"))
    for ln in lines:
        ln.grid = [(f * ln.mu_c, next(verdicts)) for f in fractions]
        ln.bracket_from_grid()
    for r in range(rounds):
        todo = [ln for ln in lines if np.isfinite(ln.lo)]
        mids = [0.5 * (ln.lo + ln.hi) for ln in todo]
        for ln, mu, v in zip(todo, mids, sweep([ln.point(mu) for ln, mu in zip(todo, mids)],
                                               f"boundary bisection {r + 1}/{rounds}")):
            if v == "cycle":
                ln.hi = mu
            elif v == "decays":
                ln.lo = mu
            else:  # undecided or failed: the bracket stops here, said in the line's grid
                ln.grid.append((mu, v))
                ln.lo = float("nan")


def _mu_c(p: ParameterSet, F: float, k_nl: float) -> float:
    return float(sb.critical_mu({**p, "F": F, "k_nl": k_nl}))


def onset_types(p: ParameterSet, F_values, k_nl: float) -> dict:
    """Per F: mu_c, the first Lyapunov coefficient (Hopf normal form) and the onset it predicts."""
    out = {}
    for F in F_values:
        h = hopf_point({**p, "F": float(F), "k_nl": k_nl})
        out[f"{F:g}"] = {"mu_c": h.mu_c, "l1": h.l1, "l1_first_order_kbm": h.l1_first_order,
                         "onset": h.onset,
                         "onset_first_order_kbm": "supercritical" if h.l1_first_order < 0 else "subcritical"}
    return out


def basin_study(req: RunRequest) -> StudyResult:
    """The basin search (see module docstring): 150 s runs (30 s quick), :data:`ROUNDS` bisection rounds."""
    p = req.params
    t_end = req.duration_or(150.0, 30.0)
    cfg = QUICK if req.quick else {"F": FIG12_F, "releases": RELEASES, "map_releases": MAP_RELEASES,
                                   "knl": KNL_LINES, "fractions": FRACTIONS}
    rounds = 0 if req.quick else ROUNDS
    F0, k0 = p["F"], p["k_nl"]
    keys = {(F, k0, d) for F in cfg["F"] for d in cfg["releases"]}
    keys |= {(F0, k0, d) for d in cfg["map_releases"]} | {(F0, k, d) for k, ds in cfg["knl"] for d in ds}
    lines = [Line(F, k, d, _mu_c(p, F, k), []) for F, k, d in sorted(keys)]
    context = {"params": p.as_dict(), "duration": t_end, "rounds": rounds, "fractions": cfg["fractions"]}
    with study_store(req.cache, NAME, context, STORE_VERSION, keep=False) as checkpoint:
        sweep = _Sweeper(req, p, t_end, checkpoint)
        search(lines, cfg["fractions"], rounds, sweep)
        dot = dict(zip(cfg["releases"], sweep([{"F": F0, "k_nl": k0, "dx0": d, "mu": p["mu"]}
                                                for d in cfg["releases"]], "red dot")))
    if sweep.failed and not sweep.rows:   # a basin of nothing: no figure can be drawn, none is a result
        first = sweep.failed[0]
        raise RunFailed(f"{NAME}: all {len(sweep.failed)} runs failed; the first ({first}) - the checkpoint "
                        f"{checkpoint} keeps nothing to redo")
    onset = onset_types(p, sorted({ln.F for ln in lines if ln.k_nl == k0}), k0)
    onset_knl = {f"{k:g}": onset_types(p, [F0], k)[f"{F0:g}"] for k in sorted({ln.k_nl for ln in lines})}
    measured = {"duration_s": t_end, "fractions_of_mu_c": list(cfg["fractions"]), "bisection_rounds": rounds,
                "lines": [ln.as_dict() for ln in lines], "onset_by_F": onset, "onset_at_map_F_by_k_nl": onset_knl,
                "red_dot": {"F": F0, "mu": p["mu"], "k_nl": k0, "linear_mu_c": _mu_c(p, F0, k0),
                            "verdict_by_release": {f"{d:g}": v for d, v in dot.items()}},
                "supercritical_F_ranges_by_k_nl": {
                    f"{k:g}": supercritical_ranges({**p, "k_nl": k}, F_values=SCAN_F)
                    for k in sorted({ln.k_nl for ln in lines})},
                "failed_points": sweep.failed,
                "timing": {"points_computed": sweep.points, "wall_time_s": sweep.wall_s, "workers": sweep.workers,
                           "run_wall_time_summed_s": float(sum(r["sim_wall_s"] for r in sweep.rows))}}
    measured["onset_check"] = onset_check(measured)
    req.progress(1.0, "fold of cycles by continuation")
    eps_steps = fold.QUICK_EPS_STEPS if req.quick else fold.EPS_STEPS
    base_lines = [ln for ln in measured["lines"] if ln["k_nl"] == k0]
    measured["fold_of_cycles"] = {"eps_steps": [list(e) for e in eps_steps], "release_m": fold.RELEASE,
                                  "by_F": fold.folds(p, sorted({ln["F"] for ln in base_lines}), base_lines, eps_steps)}
    F_fine = np.linspace(2.0, 50.0, 97)
    mc_lin = sb.critical_mu({**p, "F": F_fine})
    tables = {"points": _arrow(sweep.rows + sweep.failed)}
    figures = {"fig12_basin": partial(onset_plots.fig12_basin_figure, measured, F_fine, mc_lin, p),
               "basin_map": partial(onset_plots.basin_map_figure, measured, p)}
    return StudyResult(NAME, TITLES[NAME], p, req.options, measured, tables=tables, figures=figures,
                       record=partial(onset_plots.record_basin, measured=measured, F_fine=F_fine, mu_c=mc_lin),
                       blueprint=onset_plots.basin_blueprint)


def onset_check(measured: dict) -> dict:
    """Per F of the base k_nl: the onset the normal form predicts against the basin found.

    Numerically subcritical: some release ends in the cycle at a mu whose bracket lies wholly
    below mu_c (the highest decaying mu under the lowest cycle is known, so the cycle is real
    there and not at a grid point at mu_c).
    """
    out = {}
    k0 = measured["lines"][0]["k_nl"] if measured["lines"] else None
    for key, o in measured["onset_by_F"].items():
        lns = [ln for ln in measured["lines"] if f"{ln['F']:g}" == key and ln["k_nl"] == k0]
        fr = [ln["lowest_cycle_fraction_of_mu_c"] for ln in lns if np.isfinite(ln["lowest_cycle_mu"])]
        lowest = min(fr) if fr else float("nan")
        if not np.isfinite(lowest):  # NaN < 1 is False: it must not read as "supercritical"
            numerical = "no cycle found"
        else:
            numerical = "subcritical" if lowest < 1.0 else "supercritical"
        out[key] = {"normal_form": o["onset"], "lowest_cycle_fraction_of_mu_c": lowest,
                    "numerical": numerical, "agree": numerical == o["onset"]}
    return out


def _arrow(rows):
    import pyarrow as pa
    cols = sorted({k for r in rows for k in r})
    return pa.Table.from_pylist([{k: r.get(k) for k in cols} for r in rows])
