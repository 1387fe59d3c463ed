"""A point of the Fig. 4 study on either engine: the k1 grid, the stand's parameters at one k1,
the two Poincaré sections of a run and their period measures.

Shared by the study (``rig.lab_stand.bifurcation``, which runs each point on the Exudyn rig)
and the batched engine (``rig.lab_stand.batched``, which takes the same sections in its kernel
and checks itself against the rig), below both.
"""
from __future__ import annotations

import numpy as np

from models import lab_stand as ls
from models.parameters import ParameterError, ParameterSet
from rig.signals import distinct_count, poincare_section, repeat_lag

MODELS = ("simplified", "full")                          # the option ``model`` of the stand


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


def take_sections(run, fixed: dict) -> dict:
    """The two sections of a run of the stand after ``fixed["t_transient"]`` (s) and their
    measures (:func:`section_measures`), the x1 range (m) and the solve's wall time (s)."""
    t, x = run.time_s, run["block_x_m"]
    a = np.gradient(run["block_vx_m_s"], t)   # central differences at the sensor rate
    keep = t >= fixed["t_transient"]
    t, x = t[keep], x[keep]
    sections = {"poincare": poincare_section(t, x, a[keep], direction="down")[1],
                "slip": poincare_section(t, x, run["v_rel_m_s"][keep] + fixed["v_slip"], direction="down")[1]}
    out = {"x_min_m": float(x.min()), "x_max_m": float(x.max()), "solve_wall_s": run.stats.wall_s}
    for name, xs in sections.items():
        out.update(section_measures(name, xs, fixed["distinct_tol"]))
    return out


def section_measures(name: str, xs: np.ndarray, tol: float) -> dict:
    """The values ``xs`` (m) of the section ``name`` and their period measures: count,
    values distinct by more than ``tol`` (m), and the repeat lag (points per period, 0 =
    irregular)."""
    return {f"{name}_x_m": xs, f"{name}_n_points": int(xs.size),
            f"{name}_n_distinct": distinct_count(xs, tol), f"{name}_repeat_lag": repeat_lag(xs, tol)}
