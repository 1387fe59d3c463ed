"""What a LuGre run measures: stick phases, stick-slip period, hysteresis loops, cycle figures.

Drawing and recording are in :mod:`rig.lugre.views`.
"""
from __future__ import annotations

import numpy as np

from rig import signals as analysis
from rig.lugre.rig import model_of
from rig.run import Run


def measure(run: Run) -> dict:
    """The figures of a ``lugre-run`` run: the stick fraction (|v| below 1 % of the driving
    speed), the largest |friction force| (N), and with bristles the largest |z| over its bound
    Fs / sigma0."""
    ps, options = run.params, run.options
    v_ref = max(abs(ps["Omega"]) * (ps["r"] if options["body"] == "shaft" else 1.0), abs(ps["v_mean"]), 1e-3)
    out = {"stick_fraction": stick_fraction(run.time_s, run["sliding_velocity_m_s"], v_ref),
           "peak_friction_N": float(np.max(np.abs(run["friction_force_N"])))}
    if "z_m" in run.signals:
        bound = run.context.get("z_bound_m") or model_of(ps, options)[0].z_bound()
        out["max_abs_z_over_bound"] = float(np.max(np.abs(run["z_m"])) / bound)
    return out


def stick_fraction(t, v, v_ref: float, tol: float = 0.01) -> float:
    """Fraction of the record with |v| < tol * v_ref (``rig.signals.stick_phases``)."""
    return analysis.stick_phases(t, v, tol * abs(v_ref)).stick_fraction


def stick_slip_period(t, v, v_ref: float, tol: float = 0.01) -> float:
    """Mean time between the starts of complete stick phases (s); NaN if fewer than two."""
    sticks = analysis.stick_phases(t, v, tol * abs(v_ref))
    starts = sticks.intervals[~sticks.truncated, 0]
    return float(np.mean(np.diff(starts))) if starts.size >= 2 else float("nan")


def forcing_section(t, ys, f_hz: float):
    """Poincare section once per forcing period: ``ys`` where sin(2 pi f t) crosses 0 upward."""
    return analysis.poincare_section(t, np.column_stack(ys), np.sin(2 * np.pi * f_hz * t),
                                     direction="up")


def loop_measures(x, F):
    """Max |x|, loop area (energy per cycle, J) and width: x span at F = 0 crossings."""
    area = float(abs(np.trapezoid(F, x)))
    s = np.sign(F)
    idx = np.nonzero(np.diff(s) != 0)[0]
    widths = x[idx]
    width = float(widths.max() - widths.min()) if widths.size >= 2 else 0.0
    return float(np.max(np.abs(x))), area, width


def loop_width_v(v, F):
    """Largest difference of F between the rising and falling branches at equal v (N)."""
    dv = np.gradient(v)
    up, down = dv > 0, dv < 0
    if up.sum() < 3 or down.sum() < 3:
        return 0.0
    grid = np.linspace(max(v[up].min(), v[down].min()), min(v[up].max(), v[down].max()), 200)
    o_up, o_dn = np.argsort(v[up]), np.argsort(v[down])
    Fu = np.interp(grid, v[up][o_up], F[up][o_up])
    Fd = np.interp(grid, v[down][o_dn], F[down][o_dn])
    return float(np.max(np.abs(Fu - Fd)))


def cycle_stats(r: Run, v_ref: float, t_drop: float) -> dict:
    win = r.time_s >= t_drop
    t, v, F = r.time_s[win], r["sliding_velocity_m_s"][win], r["friction_force_N"][win]
    period = stick_slip_period(t, v, v_ref)
    return {"stick_fraction": stick_fraction(t, v, v_ref), "velocity_ptp_m_s": float(np.ptp(v)),
            "peak_friction_N": float(F.max()), "min_friction_N": float(F.min()),
            "stick_slip_period_s": period, "stick_slip_frequency_Hz": 1.0 / period,
            "dominant_frequency_Hz": analysis.dominant_frequency(t, v, 0.02, 10.0),
            "wall_s": r.stats.wall_s, "solver": r.context["solver"]}
