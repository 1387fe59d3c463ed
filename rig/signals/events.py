"""Events in time: stick phases, where stick-slip ends, settling, the longest run of a flag.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from rig.signals._checks import _runs, validate_signal


@dataclass(frozen=True)
class StickStats:
    """Stick phases of a contact, where ``|v_rel| < v_tol``.

    Attributes
    ----------
    stick_fraction : float
        Total stick time over the record length.
    mean_stick_s : float
        Mean duration of the complete stick phases [s] (those not cut by the record's start
        or end); if every phase is cut, the mean of all. NaN when there is no stick.
    n_sticks : int
        Number of stick phases, cut ones included.
    intervals : ndarray, shape (n, 2)
        (start, end) of each phase [s]; the ends are interpolated where ``|v_rel|``
        crosses ``v_tol``; a phase open at the record's edge starts/ends at ``t[0]``/``t[-1]``.
    truncated : ndarray of bool
        True for phases cut by the record's start or end.
    """

    stick_fraction: float
    mean_stick_s: float
    n_sticks: int
    intervals: np.ndarray = field(repr=False)
    truncated: np.ndarray = field(repr=False)

    @property
    def durations_s(self) -> np.ndarray:
        """Duration of each phase [s]."""
        return self.intervals[:, 1] - self.intervals[:, 0]


def stick_phases(t, v_rel, v_tol, min_duration_s: float = 0.0) -> StickStats:
    """Stick phases of a friction contact: where ``|v_rel| < v_tol``.

    A smooth friction law (eq. (9): tanh(alpha V)) never holds ``v_rel`` at exactly 0, so
    the threshold decides what counts as stick; a few per cent of the belt speed is a
    sensible choice (pass an array to follow a belt-speed sweep).

    Parameters
    ----------
    t : array_like
        Sample times [s] (need not be uniform).
    v_rel : array_like
        Relative sliding velocity [m/s].
    v_tol : float or array_like
        Speed below which the contact counts as sticking [m/s], > 0; a scalar or one value
        per sample.
    min_duration_s : float
        Phases shorter than this are ignored [s] (a slip that merely passes through zero
        velocity is no stick).

    Returns
    -------
    StickStats
    """
    t, v = validate_signal(t, v_rel, "v_rel")
    if t.size < 2:
        raise ValueError("t needs at least 2 samples")
    tol = np.asarray(v_tol, dtype=float)
    if tol.ndim and tol.shape != t.shape:
        raise ValueError(f"v_tol has shape {tol.shape}, expected a scalar or {t.shape}")
    tol = np.broadcast_to(tol, t.shape)
    if not np.all(tol > 0):
        raise ValueError(f"v_tol must be > 0 m/s everywhere, got minimum {np.min(tol)}")
    margin = np.abs(v) - tol  # < 0 in stick
    first, end = _runs(margin < 0)
    starts = np.array([t[0] if i0 == 0 else _zero_crossing_time(t, margin, i0 - 1)
                       for i0 in first])
    ends = np.array([t[-1] if i1 == t.size else _zero_crossing_time(t, margin, i1 - 1)
                     for i1 in end])
    truncated = (first == 0) | (end == t.size)
    keep = (ends - starts) >= min_duration_s if first.size else np.zeros(0, bool)
    starts, ends, truncated = starts[keep], ends[keep], truncated[keep]
    durations = ends - starts
    if durations.size == 0:
        mean = math.nan
    elif np.any(~truncated):
        mean = float(np.mean(durations[~truncated]))
    else:
        mean = float(np.mean(durations))
    return StickStats(float(np.sum(durations) / (t[-1] - t[0])), mean, int(durations.size),
                      np.column_stack([starts, ends]).reshape(-1, 2), truncated)


def stick_slip_end(t, v_rel, v_tol, min_duration_s: float = 0.0, min_slip=None,
                   min_quiet_s: float = 1.0) -> float:
    """Time [s] where stick-slip ends: the record's end while it goes on.

    Stick-slip is a sequence of stick phases (:func:`stick_phases`: ``|v_rel| < v_tol`` for
    at least ``min_duration_s``) and slips between them. A slip counts only if its
    ``|v_rel|`` reaches ``min_slip`` (default ``2 v_tol``): a decaying ringing that merely
    grazes the threshold is no slip. Stick-slip has ended when the contact then stays in one
    state to the end of the record for at least ``min_quiet_s``:

    * stuck or creeping with the belt (no counted slip any more): it ends where the stick
      phase after the last counted slip starts;
    * sliding (no stick phase any more): it ends where the last stick phase ends.

    Returns ``t[0]`` when the record holds no stick-slip at all (no stick phase, or no
    counted slip), ``t[-1]`` when it goes on to the end (or ends less than ``min_quiet_s``
    before it).

    Parameters
    ----------
    t, v_rel : array_like
        Sample times [s] and the sliding velocity [m/s].
    v_tol : float
        Stick threshold [m/s], as for :func:`stick_phases`.
    min_duration_s : float
        Shortest stick phase [s].
    min_slip : float, optional
        Least peak ``|v_rel|`` of a slip [m/s]; default ``2 v_tol``.
    min_quiet_s : float
        How long the final state must last [s].

    >>> t = np.arange(0.0, 10.0, 1e-3)
    >>> cycles = np.where(np.sin(2 * np.pi * 3 * t) > 0.5, 0.03, 0.0)   # slips at 3 Hz
    >>> round(stick_slip_end(t, np.where(t < 6.0, cycles, 0.0), 0.005), 3)   # then stuck
    5.806
    """
    t, v = validate_signal(t, v_rel, "v_rel")
    if not v_tol > 0:
        raise ValueError(f"v_tol must be > 0 m/s, got {v_tol}")
    min_slip = 2.0 * v_tol if min_slip is None else float(min_slip)
    sticks = stick_phases(t, v, v_tol, min_duration_s).intervals
    if not len(sticks):
        return float(t[0])
    speed = np.abs(v)
    gaps = np.column_stack([sticks[:-1, 1], sticks[1:, 0]])           # the slips between sticks
    real = [i for i, (a, b) in enumerate(gaps) if np.max(speed[(t >= a) & (t <= b)], initial=0.0) >= min_slip]
    tail = (t > sticks[-1, 1]) if sticks[-1, 1] < t[-1] else np.zeros(t.size, bool)
    if tail.any() and t[-1] - sticks[-1, 1] >= min_quiet_s and np.max(speed[tail]) >= min_slip:
        return float(sticks[-1, 1]) if real else float(t[0])          # ends sliding
    if not real:
        return float(t[0])
    end = float(gaps[real[-1], 1])                                     # the stick after the last slip
    if tail.any() and np.max(speed[tail]) >= min_slip:                 # a slip still under way at the end
        return float(t[-1])
    return end if t[-1] - end >= min_quiet_s else float(t[-1])


def _zero_crossing_time(t: np.ndarray, d: np.ndarray, i: int) -> float:
    """Time where ``d`` changes sign between samples i and i+1 (linear interpolation)."""
    a, b = d[i], d[i + 1]
    frac = a / (a - b) if a != b else 0.0
    return float(t[i] + frac * (t[i + 1] - t[i]))


def settling_time(t, y, final: float, tol: float = 0.02) -> float:
    """Settling time of a step response: the last time ``|y - final| > tol * |final|``.

    Parameters
    ----------
    t : array_like
        Sample times [s].
    y : array_like
        Response [unit].
    final : float
        Settled value [unit].
    tol : float
        Band half-width relative to ``|final|`` (-); 0.02 gives the 2 % settling time.

    Returns
    -------
    float
        Time of the last sample outside the band [s]; 0 if ``y`` never leaves it.
    """
    out = np.nonzero(np.abs(y - final) > tol * abs(final))[0]
    return float(t[out[-1]]) if out.size else 0.0


def longest_run(flags) -> tuple[int, int] | None:
    """First and last index of the longest run of consecutive true ``flags``.

    Parameters
    ----------
    flags : iterable of bool
        One flag per item (e.g. per point of a parameter grid).

    Returns
    -------
    (int, int) or None
        Inclusive index range of the longest run (the first such run on a tie); None if
        no flag is true.
    """
    starts, ends = _runs(np.asarray(list(flags), dtype=bool))
    if not starts.size:
        return None
    i = int(np.argmax(ends - starts))
    return int(starts[i]), int(ends[i]) - 1
