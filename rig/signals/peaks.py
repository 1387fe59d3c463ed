"""Peaks and running medians on numpy alone: the local maxima of a signal thinned by distance and
by prominence, and the median filter, as ``scipy.signal.find_peaks`` and ``scipy.signal.medfilt``
define them (the same indices and values, tests/test_analysis.py), so that a run's measures do
not import ``scipy.signal`` (about a second of CPU with what it pulls in).
"""
from __future__ import annotations

import numpy as np


def local_maxima(x: np.ndarray) -> np.ndarray:
    """Indices of the samples higher than both neighbours; a flat top (equal samples) counts
    once, at its middle sample (the left one of two). The first and last samples are none."""
    x = np.asarray(x, dtype=float)
    changes = np.flatnonzero(np.diff(x))            # x[k + 1] != x[k]
    rising = np.diff(x)[changes] > 0
    top = np.flatnonzero(rising[:-1] & ~rising[1:])  # a rise, then (after a flat top) a fall
    left, right = changes[top] + 1, changes[top + 1]
    return (left + right) // 2


def _by_distance(peaks: np.ndarray, heights: np.ndarray, distance: float) -> np.ndarray:
    """Keep-mask of ``peaks`` such that no two kept lie closer than ``distance`` samples,
    the higher peaks kept first."""
    keep = np.ones(peaks.size, dtype=bool)
    d = np.ceil(distance)
    for j in np.argsort(heights)[::-1]:
        if not keep[j]:
            continue
        k = j - 1
        while k >= 0 and peaks[j] - peaks[k] < d:
            keep[k] = False
            k -= 1
        k = j + 1
        while k < peaks.size and peaks[k] - peaks[j] < d:
            keep[k] = False
            k += 1
    return keep


def _first_higher(x: np.ndarray, i: int, step: int) -> int:
    """The first index from ``i`` in direction ``step`` (+1 or -1) where ``x`` exceeds ``x[i]``;
    -1 or ``len(x)`` where none does (searched in growing windows: a higher sample is usually
    near)."""
    n, width, start = x.size, 64, i + step
    while 0 <= start < n:
        stop = min(n, start + width) if step > 0 else max(-1, start - width)
        window = x[start:stop] if step > 0 else x[stop + 1:start + 1][::-1]
        higher = np.flatnonzero(window > x[i])
        if higher.size:
            return start + step * int(higher[0])
        start, width = stop, 4 * width
    return n if step > 0 else -1


def prominences(x: np.ndarray, peaks: np.ndarray) -> np.ndarray:
    """How far each peak stands above the higher of its two bases: the lowest sample between the
    peak and the nearest higher sample (or the signal's end) on each side."""
    x = np.asarray(x, dtype=float)
    out = np.empty(len(peaks))
    for m, p in enumerate(peaks):
        left, right = _first_higher(x, int(p), -1), _first_higher(x, int(p), 1)
        out[m] = x[p] - max(x[left + 1:p + 1].min(), x[p:right].min())
    return out


def find_peaks(x, distance: float | None = None, prominence: float | None = None) -> np.ndarray:
    """Indices of the peaks of ``x``: its local maxima (:func:`local_maxima`), then, with
    ``distance`` (samples, >= 1), thinned so that no two lie closer (the lower ones go first),
    then, with ``prominence``, only those at least that prominent (:func:`prominences`).

    >>> find_peaks([0, 2, 1, 3, 3, 0, 1, 0])
    array([1, 3, 6])
    >>> find_peaks([0, 2, 1, 3, 3, 0, 1, 0], distance=3, prominence=1.5)
    array([3])
    """
    x = np.asarray(x, dtype=float)
    if x.ndim != 1:
        raise ValueError(f"x must be one-dimensional, got shape {x.shape}")
    peaks = local_maxima(x)
    if distance is not None:
        if not distance >= 1:
            raise ValueError(f"distance must be >= 1 sample, got {distance}")
        peaks = peaks[_by_distance(peaks, x[peaks], distance)]
    if prominence is not None:
        peaks = peaks[prominences(x, peaks) >= prominence]
    return peaks


def median_filter(x, size: int) -> np.ndarray:
    """The running median of ``x`` over ``size`` samples (odd), the signal padded with zeros at
    both ends (``scipy.signal.medfilt``).

    >>> median_filter([1.0, 5.0, 2.0, 8.0, 3.0], 3)
    array([1., 2., 5., 3., 3.])
    """
    x = np.asarray(x, dtype=float)
    if int(size) < 1 or int(size) % 2 == 0:
        raise ValueError(f"size must be an odd integer >= 1, got {size}")
    half = int(size) // 2
    windows = np.lib.stride_tricks.sliding_window_view(np.pad(x, half), int(size))
    return np.median(windows, axis=1)
