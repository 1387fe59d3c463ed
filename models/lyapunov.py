"""The largest Lyapunov exponent of a flow by two nearby trajectories with renormalisation.

A shadow trajectory starts ``d0`` away from the trajectory (in a weighted norm); every
renormalisation interval the difference is measured, its logarithmic growth summed, and the
shadow put back at the distance ``d0`` along the difference (Benettin, Galgani, Giorgilli and
Strelcyn 1980). For a smooth flow and a small ``d0`` this follows the tangent linear system;
the sum over a window over its length is the window's exponent, their spread over windows
says how well the mean is known (docs/chaos_and_periodic_orbits.md).

``transverse``: the component of the difference along the flow, f(x), is removed at every
renormalisation (the projection on the weighted complement of f). The flow direction carries
the exponent 0 of every autonomous flow; without it the measured exponent is the largest of
the others: negative on a stable periodic orbit (log |largest non-trivial Floquet multiplier|
over the period), 0 on a torus, positive in chaos. Without the projection a stable periodic
orbit reads 0.

The helpers here are compiled into the kernels that call them (``register_jitable``): the
stand's batched kernel (``models.lab_stand_chaos``) and :func:`lyapunov_exponent`, which
takes any numba-compiled right-hand side ``rates(c, s, out)`` (the textbook checks).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
from numba.extending import register_jitable

from models.rk4 import rk4_step

#: A flow slower than this (norm units per time unit) is taken as an equilibrium: there is no
#: flow direction to remove.
MIN_FLOW = 1e-3


@register_jitable
def renormalise(s, sh, f, w, d0, transverse, tmp):
    """Put the shadow ``sh`` back at the distance ``d0`` from ``s`` along their difference
    (without its component along the flow ``f`` if ``transverse`` and the flow is faster
    than :data:`MIN_FLOW`), in the norm weighted by ``w``; return log(distance / d0).
    ``tmp``: scratch of the state's size."""
    dd, df, ff = 0.0, 0.0, 0.0
    for j in range(s.size):
        tmp[j] = sh[j] - s[j]
        df += w[j] * w[j] * tmp[j] * f[j]
        ff += w[j] * w[j] * f[j] * f[j]
    a = df / ff if transverse and ff > MIN_FLOW * MIN_FLOW else 0.0
    for j in range(s.size):
        tmp[j] -= a * f[j]
        dd += w[j] * w[j] * tmp[j] * tmp[j]
    norm = math.sqrt(dd)
    for j in range(s.size):
        sh[j] = s[j] + tmp[j] * (d0 / norm)
    return math.log(norm / d0)


@register_jitable
def start_shadow(s, sh, w, d0):
    """The shadow ``d0`` from ``s`` along the weighted diagonal (every weighted component)."""
    n_on = 0
    for j in range(s.size):
        n_on += w[j] > 0.0
    for j in range(s.size):
        sh[j] = s[j] + (d0 / (w[j] * math.sqrt(n_on)) if w[j] > 0.0 else 0.0)


@numba.njit
def _windows(rates, c, s0, h, n_transient, n_windows, n_per_window, n_ren, w, d0, transverse, out):
    n = s0.size
    s, sh = s0.copy(), np.empty(n)
    k1, k2, k3, k4, tmp, f = np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    for _ in range(n_transient):
        rk4_step(rates, c, s, h, k1, k2, k3, k4, tmp)
    start_shadow(s, sh, w, d0)
    for i in range(n_windows):
        acc = 0.0
        for k in range(n_per_window):
            rk4_step(rates, c, s, h, k1, k2, k3, k4, tmp)
            rk4_step(rates, c, sh, h, k1, k2, k3, k4, tmp)
            if (k + 1) % n_ren == 0:
                rates(c, s, f)
                acc += renormalise(s, sh, f, w, d0, transverse, tmp)
        out[i] = acc / (n_per_window * h)
    return s


@dataclass(frozen=True)
class Exponent:
    """The largest Lyapunov exponent over windows.

    Attributes
    ----------
    mean : float
        Mean of the windows' exponents (1/s, or 1/time unit of the system).
    spread : float
        Standard deviation of the windows' exponents (same unit).
    windows : ndarray
        The exponent of each window.
    """

    mean: float
    spread: float
    windows: np.ndarray

    @property
    def standard_error(self) -> float:
        """spread / sqrt(windows): how well the mean is known if the windows are independent."""
        return self.spread / math.sqrt(max(self.windows.size, 1))


def summarise(windows) -> Exponent:
    """The mean and spread of window exponents."""
    w = np.asarray(windows, float)
    return Exponent(float(w.mean()), float(w.std(ddof=1)) if w.size > 1 else math.nan, w)


def lyapunov_exponent(rates, c, x0, h: float, t_transient: float, window: float, n_windows: int,
                      renormalise_every: float, weights=None, d0: float = 1e-8, transverse: bool = False):
    """The largest Lyapunov exponent of ``x' = rates(c, x)`` by RK4 with the step ``h``.

    Parameters
    ----------
    rates : numba-compiled function ``rates(c, s, out)``
        Writes the state derivative of ``s`` (array) into ``out``; ``c``: its constants.
    x0 : array
        Start state; ``t_transient`` (time units) is integrated before the shadow starts.
    window, n_windows : float, int
        Window length (a whole number of ``renormalise_every``, itself of ``h``) and count.
    weights : array, optional
        Weight of each state component in the norm (1/unit; 0 leaves it out); default ones.
    d0 : float
        Distance of the shadow in that norm.
    transverse : bool
        Remove the difference's component along the flow (module docstring).

    Returns
    -------
    (Exponent, ndarray)
        The windows' exponents and the state at the end.
    """
    x0 = np.asarray(x0, float)
    w = np.ones_like(x0) if weights is None else np.asarray(weights, float)
    n_ren = _whole(renormalise_every, h, "renormalise_every")
    n_win = _whole(window, h, "window")
    if n_win % n_ren:
        raise ValueError(f"window = {window:g} must be a whole number of renormalise_every = {renormalise_every:g}")
    out = np.empty(int(n_windows))
    end = _windows(rates, np.asarray(c, float), x0, float(h), _whole(t_transient, h, "t_transient", 0), int(n_windows),
                   n_win, n_ren, w, float(d0), bool(transverse), out)
    return summarise(out), end


def _whole(value: float, h: float, name: str, low: int = 1) -> int:
    n = int(round(value / h))
    if n < low or abs(n * h - value) > 1e-9 * max(abs(value), h):
        raise ValueError(f"{name} = {value:g} must be a whole number (>= {low}) of steps h = {h:g}")
    return n
