"""What a stern-bearing run measures: steady amplitudes and the kind of motion.

Drawing and recording are in :mod:`rig.stern_bearing.views`.
"""
from __future__ import annotations

import numpy as np

from rig.run import Run


def steady_from(run) -> float:
    """Start of the steady part of a run (s): the study's choice, else the last fifth."""
    return float(run.context.get("steady_from_s", run.time_s[0] + 0.8 * run.duration_s))


def steady_amplitudes(run: Run, t_start: float | None = None) -> dict:
    """Half peak-to-peak amplitudes of x, y (m), x', y' (m/s) from ``t_start`` s on (default:
    the last quarter), the fraction of samples in stick and with the contact lost."""
    t0 = run.time_s[-1] * 0.75 if t_start is None else t_start
    w = run.window(t0)
    half = {k: float(np.ptp(w[name]) / 2) for k, name in (("x", "x_m"), ("y", "y_m"), ("vx", "vx_m_s"),
                                                          ("vy", "vy_m_s"))}
    return {**half, "stick_fraction": float(w["stick"].mean()),
            "contact_lost_fraction": float((w["normal_force_N"] <= 0).mean())}


def regime(amp: dict) -> str:
    """The kind of motion that :func:`steady_amplitudes` describe."""
    if amp["x"] < 1e-6:
        return "static equilibrium (stable)"
    if amp["contact_lost_fraction"] > 0:
        return "limit cycle with contact loss"
    return "stick-slip" if amp["stick_fraction"] > 0 else "pure slip"
