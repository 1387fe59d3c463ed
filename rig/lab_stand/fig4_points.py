"""A point of the Fig. 4 study on either engine: the k1 grid, the stand's parameters at one k1,
the classifier's settings, and what a classified point keeps.

Shared by the study (``rig.lab_stand.bifurcation``), the batched engine
(``rig.lab_stand.batched``, many points in one compiled loop) and the Exudyn engine
(``rig.lab_stand.fig4_rig``, one point by a nominal and a shadow rig run), below all three.
A point's class is that of ``models.motion_classes`` (docs/chaos_and_periodic_orbits.md): its
record is the slip-onset section (x1 where V_rel falls through -v_slip) and the exponent
windows; the paper's section (x1 where the block's acceleration falls through 0) is kept
beside it for the diagram.
"""
from __future__ import annotations

import math

import numpy as np

from models import lab_stand as ls
from models.motion_classes import ClassifySettings, Motion
from models.parameters import ParameterError, ParameterSet

MODELS = ("simplified", "full")                          # the option ``model`` of the stand
#: Section values kept per point for the diagram: the last ones after the settle time.
KEEP = {"slip": 128, "poincare": 256}
#: The reading of ``models.lab_stand.rate_constants`` of each choice of the option ``equations``.
READINGS = {"exact": "exact", "truncated": "project"}


def k1_values(p) -> np.ndarray:
    """The swept k1 (N/m): ``k1_count`` values from ``k1_min`` to ``k1_max``."""
    n = p["k1_count"]
    if n != int(n):
        raise ParameterError(f"parameter 'k1_count' must be a whole number, got {n:g}")
    if not p["k1_min"] <= p["k1_max"]:
        raise ParameterError(f"k1_min = {p['k1_min']:g} N/m must not exceed k1_max = {p['k1_max']:g} N/m")
    return np.round(np.linspace(p["k1_min"], p["k1_max"], int(n)), 9)


def stand_parameters(fixed: dict, k1: float) -> ParameterSet:
    """Table 1's set for one point of the study: the study's values and this k1 (N/m)."""
    table1 = ls.machine_driven_chain_table1()
    names = set(table1)
    return table1.updated({k: v for k, v in fixed.items() if k in names}, k1=k1)


def start_state(fixed: dict, p, options, programs) -> np.ndarray:
    """Where a point starts (option ``start``): the rig's start (the truncated equations' rest
    state, as every rig run) or the exact equations' rest state; ``STATE`` order, SI."""
    return ls.static_state(p, options, programs, reading="exact" if fixed.get("start") == "rest" else "project")


def settings(fixed: dict):
    """The classifier's settings of the study: its run length ``duration_s`` (the time limit),
    ``chaos_record`` (s), ``section_tol`` (m) and ``v_slip`` (m/s); the rest as stated in
    ``models.lab_stand_chaos.Settings``."""
    from models import lab_stand_chaos as lc  # numba: imported where a study runs, not by `rig show`

    cs = ClassifySettings(tol_m=fixed["section_tol"], chaos_record_s=fixed["chaos_record"],
                          t_max_s=fixed["duration_s"])
    return lc.Settings(v_slip=fixed["v_slip"], classify=cs)


def tail_after(xs: np.ndarray, ts: np.ndarray, motion: Motion, keep: int) -> np.ndarray:
    """The section values to draw: after the settle time (the last half of the record if it
    did not settle), at most the last ``keep``."""
    xs, ts = np.asarray(xs, float), np.asarray(ts, float)
    t0 = motion.settle_s if math.isfinite(motion.settle_s) else 0.5 * motion.t_end_s
    return xs[ts >= t0][-keep:]


def point_result(motion: Motion, sections: dict, mean_belt: float, wall_s: float) -> dict:
    """What a classified point keeps (a sweep result): its class (``models.motion_classes.Motion``
    fields; the exponent's standard error ``exponent_se``, 1/s), the section values to draw
    (``slip_x_m``, ``poincare_x_m``, m; :func:`tail_after`), the number of slip onsets, the mean
    belt speed over the run (m/s) and the wall time (s). ``sections``: per section name its
    values and times (m, s) from t = 0."""
    out = motion.as_dict()
    out["exponent_se"] = motion.spread / math.sqrt(motion.n_windows) if motion.n_windows > 1 else math.nan
    for name, (xs, ts) in sections.items():
        out[f"{name}_x_m"] = tail_after(xs, ts, motion, KEEP[name])
    out["n_slips"] = int(np.size(sections["slip"][0]))
    out["mean_belt_m_s"] = float(mean_belt)
    out["solve_wall_s"] = float(wall_s)
    return out
