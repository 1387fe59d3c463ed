"""The fold of limit cycles of the ``shaft-basin`` study: per Fig. 12 preload the lowest mu
with a sustained oscillation, by continuation of the stable cycle (``models.stern_bearing_orbits``,
regularized law tanh((v_b - x') / eps)) at decreasing eps, beside the basin's bracket.

The fold is the exact boundary of the subcritical (bistable) region of the regularized flow:
above it a large enough release ends in stick-slip, below it every release decays. The
bisection of released runs brackets the same boundary from above (a release too small to
cross the unstable cycle gives a higher lowest-cycle mu); the widest release's bracket is
set beside the fold. Where the onset is supercritical the branch ends on the Hopf point at
mu_c (cycle size 0): no fold, said so.
"""
from __future__ import annotations

import time

import numpy as np

from models import stern_bearing as sb
from models.continuation import ContinuationError
from models.stern_bearing_orbits import cycle_size, fold_mu

#: (eps, RK4 step): regularizations (m/s) and steps (s) with mu N / (m eps) h below 0.4.
EPS_STEPS = ((1e-2, 2e-4), (3e-3, 1e-4), (1e-3, 5e-5))
QUICK_EPS_STEPS = ((1e-2, 4e-4),)    # the quick form: the coarsest eps at twice its step
RELEASE = 1.0                 # m: the release of the run that finds the first cycle (at 1.02 mu_c)
HOPF_SIZE = 1e-3              # m: a turning point closer than this to the equilibrium is the Hopf point


def fold_at(p, F: float, eps_steps=EPS_STEPS) -> dict:
    """The fold of cycles at preload ``F`` (N) for the parameter set ``p``: per eps its mu,
    mu / mu_c and the cycle's size there, the kind of turning point ("fold" or "hopf"), and
    the change of the fold's mu over the last eps step (its regularization uncertainty)."""
    q = {**p, "F": float(F)}
    mu_c = float(sb.critical_mu(q))
    rows = []
    for eps, h in eps_steps:
        t0 = time.perf_counter()
        try:
            mu, branch = fold_mu(q, eps, h, RELEASE, 1.02 * mu_c)
        except (ValueError, ContinuationError) as e:
            rows.append({"eps_m_s": eps, "h_s": h, "error": f"{type(e).__name__}: {e}"})
            continue
        turn = [ev for ev in branch.events if ev.kind == "fold"]
        size = cycle_size(q, turn[0].solution) if turn else float("nan")
        kind = "none" if not turn else ("hopf" if size < HOPF_SIZE else "fold")
        rows.append({"eps_m_s": eps, "h_s": h, "mu": float(mu), "fraction_of_mu_c": float(mu) / mu_c, "kind": kind,
                     "cycle_size_m": size, "stopped": branch.stopped, "wall_s": time.perf_counter() - t0})
    good = [r for r in rows if r.get("kind") == "fold"]
    out = {"F": float(F), "linear_mu_c": mu_c, "by_eps": rows,
           "kind": good[-1]["kind"] if good else (rows[-1].get("kind", "failed") if rows else "failed"),
           "fold_mu": good[-1]["mu"] if good else float("nan"),
           "fold_eps_m_s": good[-1]["eps_m_s"] if good else float("nan")}
    out["fold_fraction_of_mu_c"] = out["fold_mu"] / mu_c
    out["eps_change_mu"] = abs(good[-1]["mu"] - good[-2]["mu"]) if len(good) > 1 else float("nan")
    return out


def folds(p, F_values, lines: list, eps_steps=EPS_STEPS) -> list[dict]:
    """:func:`fold_at` at each preload of ``F_values``, each with the basin's bracket of its
    widest release (``lines``: the study's line dicts at the set's k_nl) and whether the fold
    lies in it (below or at the lowest cycle, above the highest decay below it)."""
    out = []
    for F in F_values:
        f = fold_at(p, F, eps_steps)
        mine = [ln for ln in lines if ln["F"] == F]
        if mine:
            widest = max(mine, key=lambda ln: ln["dx0"])
            lo, hi = widest["highest_decay_mu_below"], widest["lowest_cycle_mu"]
            f["basin_release_m"] = widest["dx0"]
            f["basin_bracket_mu"] = [lo, hi]
            f["fold_below_lowest_cycle"] = bool(f["fold_mu"] <= hi) if np.isfinite(f["fold_mu"] * hi) else None
            f["fold_in_bracket"] = bool(lo <= f["fold_mu"] <= hi) if np.isfinite(f["fold_mu"] * lo * hi) else None
        out.append(f)
    return out
