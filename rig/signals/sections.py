"""Poincare sections and the measures of a sequence of section points (distinct values,
period, return-map slope).
"""
from __future__ import annotations

import math

import numpy as np

from rig.signals._checks import validate_signal


def poincare_section(t, x, a, direction: str = "down", level: float = 0.0):
    """Poincaré section: the values of ``x`` where ``a`` crosses ``level``.

    The paper's Fig. 4 takes the block displacement whenever the block's acceleration
    crosses zero from above (``direction="down"``, ``level=0``). The crossing time and the
    value of ``x`` there are interpolated linearly between the two samples around it.

    Parameters
    ----------
    t : array_like
        Sample times [s] (need not be uniform).
    x : array_like, shape (n,) or (n, k)
        Quantity recorded at the crossings.
    a : array_like, shape (n,)
        Quantity whose crossings define the section.
    direction : {"down", "up", "both"}
        Crossing from above, from below, or either.
    level : float
        Crossing level (in the units of ``a``).

    Returns
    -------
    t_i, x_i : ndarray
        Crossing times [s] and the interpolated values of ``x``.
    """
    t, a = validate_signal(t, a, "a")
    x = np.asarray(x, dtype=float)
    if x.shape[:1] != t.shape:
        raise ValueError(f"x has {x.shape[0] if x.ndim else 0} samples but t has {t.size}")
    d0, d1 = a[:-1] - level, a[1:] - level
    down = (d0 > 0) & (d1 <= 0)
    up = (d0 < 0) & (d1 >= 0)
    if direction == "down":
        hit = down
    elif direction == "up":
        hit = up
    elif direction == "both":
        hit = down | up
    else:
        raise ValueError(f"direction must be 'down', 'up' or 'both', got {direction!r}")
    i = np.flatnonzero(hit)
    frac = d0[i] / (d0[i] - d1[i])
    t_i = t[i] + frac * (t[i + 1] - t[i])
    fr = frac.reshape((-1,) + (1,) * (x.ndim - 1))
    x_i = x[i] + fr * (x[i + 1] - x[i])
    return t_i, x_i


def distinct_count(values, tol: float) -> int:
    """Number of clusters of ``values`` whose neighbours (sorted) lie within ``tol``.

    Parameters
    ----------
    values : array_like
        Section values, e.g. Poincaré points [unit].
    tol : float
        Largest gap inside one cluster [unit].

    Returns
    -------
    int
        Number of clusters (0 for no values).
    """
    v = np.sort(np.asarray(values, float))
    return int(v.size and 1 + np.count_nonzero(np.diff(v) > tol))


def repeat_lag(values, tol: float, max_fraction: float = 1 / 3) -> int:
    """Smallest lag P with ``|v[i+P] - v[i]| <= tol`` for all i: section points per period.

    Parameters
    ----------
    values : array_like
        Section values in time order [unit].
    tol : float
        Largest difference that still counts as a repeat [unit].
    max_fraction : float
        Longest lag tried, as a fraction of the number of values (-).

    Returns
    -------
    int
        The period in section points; 0 when the sequence does not repeat within
        ``max_fraction`` of its length (irregular: chaotic, quasi-periodic or of a period
        longer than the window), or when it has fewer than 3 values.
    """
    v = np.asarray(values, float)
    if v.size < 3:
        return 0
    for lag in range(1, int(max_fraction * v.size) + 1):
        if np.all(np.abs(v[lag:] - v[:-lag]) <= tol):
            return lag
    return 0


def map_multiplier(values, tol: float = 0.0) -> float:
    """Slope of a section's return map, estimated from its steps.

    Near a fixed point x* of the map ``x[i+1] = f(x[i])``, the steps ``d[i] = x[i+1] - x[i]``
    follow ``d[i+1] = lam d[i]`` with the multiplier ``lam = f'(x*)``; ``lam`` is their
    least-squares ratio. ``lam`` near -1 marks a period doubling (a sustained period-2 gives
    exactly -1), ``|lam| < 1`` a period-1 orbit still settling. Meaningless for irregular
    sequences (uncorrelated values give about -0.5).

    Parameters
    ----------
    values : array_like
        Section values in time order [unit].
    tol : float
        Steps all within ``tol`` count as settled [unit].

    Returns
    -------
    float
        The multiplier (-); 0 when settled, NaN for fewer than 4 values.
    """
    d = np.diff(np.asarray(values, float))
    if d.size < 3:
        return math.nan
    if np.all(np.abs(d) <= tol):
        return 0.0
    return float(d[1:] @ d[:-1] / (d[:-1] @ d[:-1]))
