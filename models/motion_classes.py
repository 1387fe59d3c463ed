"""Classes of motion from measures: a section that settles and repeats, and the largest
Lyapunov exponent over windows.

The record of a run: the values x_k (and times t_k) of a Poincaré section (one point per
cycle, e.g. the stand's slip onsets) and the exponents of consecutive windows of length W
from t = 0 (``models.lyapunov``; transverse to the flow, so a stable periodic orbit gives a
negative exponent). The tests, stated (docs/chaos_and_periodic_orbits.md):

* **period p** (p <= ``max_period``): the section repeats with lag p, |x_k - x_{k-p}| <= tol
  for every k of a tail of at least max(``min_copies`` p, ``min_points``) points; the
  transient ends at the tail's first point. A divisor q of p is taken instead where the
  lag-q differences over the last half of that tail shrink geometrically, by one ratio (within
  ``ratio_spread``) below 1 per q points, toward a limit (Aitken's extrapolation) within tol:
  an orbit of period q still converging, slowly near a period doubling (the ratio is then about
  the magnitude of its multiplier). Closer still to a doubling a finite record cannot tell a
  slowly converging period q from a period 2q of small splitting; the doubling's place is
  then the continuation's (``models.continuation``). Reported once
  ``settled_windows`` exponent windows lie after that, and only if their mean is not clearly
  positive.
* **steady**: no section point in the last two windows and a clearly negative exponent (an
  equilibrium: steady sliding or creep).
* otherwise the transient ends at the first window boundary after which the record is
  stationary: the mean exponents of its two halves agree within their standard errors (z of
  them, plus ``lambda_floor``) and so do the 5 % and 95 % quantiles of their section values
  (within a tenth of the section's spread, plus tol). On a stationary record of at least
  ``chaos_record_s``:
  **chaotic** if mean - z se > ``lambda_floor``; at the end of the run (``t_max_s``)
  **quasi-periodic** if |mean| <= z se + ``lambda_floor`` and z se <= ``lambda_resolution``
  (the exponent is known to be near 0; no period up to ``max_period``).
* **transient** (undecided): none of these by the end of the run; **failed**: the run diverged.

se is the standard error of the windows' mean (their spread over sqrt(count)).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def summarise(windows):
    """``models.lyapunov.summarise``, imported on first use (that module compiles with numba;
    ``rig list`` and ``rig show`` read this one's settings only)."""
    from models.lyapunov import summarise as mean_and_spread
    return mean_and_spread(windows)


KINDS = ("period", "steady", "quasi-periodic", "chaotic", "transient", "failed")


@dataclass(frozen=True)
class ClassifySettings:
    """The classifier's tolerances (module docstring).

    Attributes
    ----------
    tol_m : float
        Repeat tolerance of the section (m); 1 um, about the lasers' repeatability (0.8 um).
    max_period, min_copies, min_points : int
        Longest period looked for; copies of it and points a repeating tail must hold.
    ratio_spread : float
        How far the ratios of shrinking differences may differ to count as one geometric decay.
    settled_windows : int
        Exponent windows after the settle time before a period is reported.
    lambda_floor : float
        Exponents within this of 0 (1/s) count as 0.
    lambda_resolution : float
        How well (1/s, z standard errors) an exponent must be known to be called 0.
    z : float
        Width of the confidence bounds in standard errors.
    chaos_record_s : float
        Least stationary record (s) on which chaos or quasi-periodicity is called.
    t_max_s : float
        Where a run ends undecided (s).
    """

    tol_m: float = 1e-6
    max_period: int = 16
    min_copies: int = 3
    min_points: int = 7
    ratio_spread: float = 0.02
    settled_windows: int = 2
    lambda_floor: float = 0.01
    lambda_resolution: float = 0.03
    z: float = 2.0
    chaos_record_s: float = 120.0
    t_max_s: float = 240.0


@dataclass(frozen=True)
class Motion:
    """The class of one run.

    Attributes
    ----------
    kind : str
        One of :data:`KINDS`.
    period : int
        Section points per period for ``kind == "period"``, else 0.
    exponent, spread : float
        Mean and standard deviation of the window exponents after the transient (1/s).
    n_windows : int
        Windows in that mean.
    settle_s : float
        Where the transient ends (s); NaN if it did not.
    t_end_s : float
        Simulated time when the class was decided (s).
    decided : bool
        False while the run should go on.
    note : str
        Why, in words.
    """

    kind: str
    period: int
    exponent: float
    spread: float
    n_windows: int
    settle_s: float
    t_end_s: float
    decided: bool
    note: str = ""

    def as_dict(self) -> dict:
        """The fields as a dict (JSON-ready)."""
        return dict(self.__dict__)


def repeating_tail(xs: np.ndarray, p: int, tol: float) -> int:
    """The first index of the longest tail of ``xs`` that repeats with lag ``p`` within
    ``tol``: |x_k - x_{k-p}| <= tol for every k >= start + p (len(xs) if none)."""
    xs = np.asarray(xs, float)
    if xs.size <= p:
        return xs.size
    bad = np.flatnonzero(np.abs(xs[p:] - xs[:-p]) > tol)
    return int(bad[-1] + 1) if bad.size else 0


def find_period(xs, s: ClassifySettings) -> tuple[int, int]:
    """The smallest period p <= ``max_period`` whose repeating tail is long enough (or the
    divisor of p whose orbit it still converges to, module docstring), and the tail's first
    index; (0, len(xs)) if none."""
    xs = np.asarray(xs, float)
    for p in range(1, s.max_period + 1):
        start = repeating_tail(xs, p, s.tol_m)
        if xs.size - start >= max(s.min_copies * p, s.min_points):
            for q in range(1, p):
                if p % q == 0 and converging(xs[start:], q, s.ratio_spread, s.tol_m) < 1.0:
                    return q, start
            return p, start
    return 0, xs.size


def converging(xs, q: int, spread: float, tol: float) -> float:
    """The common ratio (per q points) by which the lag-q differences of the last half of
    ``xs`` shrink, if they shrink geometrically (ratios within ``spread`` of each other, below
    1) toward a limit within ``tol`` (Aitken: d_last - (d_prev - d_last) r / (1 - r)); else
    inf."""
    xs = np.asarray(xs, float)
    xs = xs[xs.size // 2:]
    d = np.abs(xs[q:] - xs[:-q])
    if d.size < 2 * q + 2 or np.any(d == 0.0):
        return np.inf
    r = d[q:] / d[:-q]
    ratio = float(np.median(r))
    if np.ptp(r) > spread or np.max(r) >= 1.0:
        return np.inf
    limit = d[-1] - (d[-1 - q] - d[-1]) * ratio / (1.0 - ratio)
    return ratio if abs(limit) <= tol else np.inf


def stationary_start(windows, xs, ts, window_s: float, s: ClassifySettings) -> int | None:
    """The first window index after which the record is stationary (module docstring) and at
    least ``chaos_record_s`` long; None if there is none."""
    w = np.asarray(windows, float)
    need = int(math.ceil(s.chaos_record_s / window_s - 1e-9))
    for d in range(0, w.size - need + 1):
        half = d + (w.size - d) // 2
        a, b = summarise(w[d:half]), summarise(w[half:])
        if abs(a.mean - b.mean) > s.z * math.hypot(a.standard_error, b.standard_error) + s.lambda_floor:
            continue
        xa, xb = xs[(ts >= d * window_s) & (ts < half * window_s)], xs[ts >= half * window_s]
        if xa.size < 4 or xb.size < 4:
            continue
        qa, qb = np.quantile(xa, [0.05, 0.95]), np.quantile(xb, [0.05, 0.95])
        spread = max(qa[1] - qa[0], qb[1] - qb[0])
        if np.all(np.abs(qa - qb) <= 0.1 * spread + s.tol_m):
            return d
    return None


def classify(xs, ts, windows, window_s: float, t_now: float, s: ClassifySettings = ClassifySettings(),
             final: bool = False, failed: bool = False, why: str = "") -> Motion:
    """The class of a record (module docstring) at the simulated time ``t_now`` (s).

    Parameters
    ----------
    xs, ts : arrays
        Section values (m) and their times (s).
    windows : array
        The exponents (1/s) of consecutive windows of ``window_s`` (s) from t = 0.
    final : bool
        The run ends here: undecided records become quasi-periodic or transient.
    failed, why : bool, str
        The run diverged, and how (the class is then ``failed``).
    """
    xs, ts, w = np.asarray(xs, float), np.asarray(ts, float), np.asarray(windows, float)
    if failed:
        return Motion("failed", 0, math.nan, math.nan, 0, math.nan, t_now, True, why)
    p, start = find_period(xs, s)
    if p:
        t_settle = float(ts[start])
        after = w[int(math.ceil(t_settle / window_s - 1e-9)):]
        if after.size >= s.settled_windows:
            e = summarise(after)
            if e.mean - s.z * e.standard_error <= s.lambda_floor:
                return Motion("period", p, e.mean, e.spread, after.size, t_settle, t_now, True,
                              f"section repeats with lag {p} within {1e6 * s.tol_m:g} um from {t_settle:.1f} s")
        elif not final:                 # settling: wait for its exponent windows
            return Motion("transient", p, math.nan, math.nan, 0, t_settle, t_now, False, "settling")
    quiet = w.size >= 2 and not np.any(ts >= t_now - 2 * window_s)
    if quiet:
        e = summarise(w[-2:])
        if e.mean < -s.lambda_floor:
            return Motion("steady", 0, e.mean, e.spread, 2, t_now - 2 * window_s, t_now, True,
                          "no section point in the last two windows, exponent negative")
    d = stationary_start(w, xs, ts, window_s, s)
    if d is not None:
        e = summarise(w[d:])
        if e.mean - s.z * e.standard_error > s.lambda_floor:
            return Motion("chaotic", 0, e.mean, e.spread, w.size - d, d * window_s, t_now, True,
                          f"exponent {e.mean:.3f} +- {e.standard_error:.3f} /s over {(w.size - d) * window_s:g} s")
        if final and abs(e.mean) <= s.z * e.standard_error + s.lambda_floor \
                and s.z * e.standard_error <= s.lambda_resolution:
            return Motion("quasi-periodic", 0, e.mean, e.spread, w.size - d, d * window_s, t_now, True,
                          f"exponent 0 within {s.z * e.standard_error + s.lambda_floor:.3f} /s, no period up to "
                          f"{s.max_period}")
    if not final:
        return Motion("transient", 0, math.nan, math.nan, 0, math.nan, t_now, False, "running")
    e = summarise(w[w.size // 2:]) if w.size >= 2 else summarise(w)
    return Motion("transient", 0, e.mean, e.spread, w.size - w.size // 2, math.nan, t_now, True,
                  _undecided(p, xs, s, e))


def _undecided(p: int, xs, s: ClassifySettings, e) -> str:
    if p:
        return f"section repeats with lag {p} but the exponent {e.mean:.3f} /s is not negative"
    if e.mean < -s.lambda_floor:
        return f"converging (exponent {e.mean:.3f} /s over the last half) but not settled within {s.t_max_s:g} s"
    return (f"not settled within {s.t_max_s:g} s ({xs.size} section points; exponent {e.mean:.3f} +- "
            f"{e.standard_error:.3f} /s over the last half: neither clearly positive nor known to be 0)")
