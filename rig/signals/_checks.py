"""Input checks and small helpers shared by the signal measures: uniform time grids, bands,
segments, runs of a boolean mask, slicing.
"""
from __future__ import annotations

import numpy as np

#: Relative deviation of a time step from the mean step that still counts as uniform.
UNIFORM_RTOL = 1e-3


def validate_signal(t, y, name_y: str = "y") -> tuple[np.ndarray, np.ndarray]:
    """``t`` and ``y`` as float arrays, checked: both 1-D, non-empty, of equal length and
    finite. Raises ValueError naming the bad argument."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.ndim != 1:
        raise ValueError(f"t must be one-dimensional, got shape {t.shape}")
    if t.size == 0:
        raise ValueError("t is empty")
    if y.ndim != 1:
        raise ValueError(f"{name_y} must be one-dimensional, got shape {y.shape}")
    if y.shape != t.shape:
        raise ValueError(f"{name_y} has {y.size} samples but t has {t.size}")
    if not np.all(np.isfinite(t)):
        raise ValueError("t contains NaN or inf")
    if not np.all(np.isfinite(y)):
        raise ValueError(f"{name_y} contains NaN or inf")
    return t, y


def sampling_rate(t) -> float:
    """Sampling rate of a uniform time grid.

    Parameters
    ----------
    t : array_like
        Sample times [s], increasing, equally spaced (each step within ``UNIFORM_RTOL`` of
        the mean step).

    Returns
    -------
    float
        Samples per second [Hz].
    """
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise ValueError(f"t needs at least 2 samples on one axis, got shape {t.shape}")
    dt = np.diff(t)
    mean_dt = (t[-1] - t[0]) / (t.size - 1)
    if not mean_dt > 0:
        raise ValueError("t must be increasing")
    worst = float(np.max(np.abs(dt - mean_dt)))
    if worst > UNIFORM_RTOL * mean_dt:
        i = int(np.argmax(np.abs(dt - mean_dt)))
        raise ValueError(f"t is not uniform: step {dt[i]:.6g} s at t = {t[i]:.6g} s differs from "
                         f"the mean step {mean_dt:.6g} s by more than {UNIFORM_RTOL:.0e} relative")
    return float(1.0 / mean_dt)


def _check_band(fs: float, f_max, name: str = "f_max") -> float:
    nyq = fs / 2.0
    if f_max is None:
        return nyq
    f_max = float(f_max)
    if not f_max > 0:
        raise ValueError(f"{name} must be > 0 Hz, got {f_max}")
    if f_max > nyq * (1 + 1e-9):
        raise ValueError(f"{name} = {f_max:g} Hz is above the Nyquist frequency {nyq:g} Hz "
                         f"(sampling rate {fs:g} Hz)")
    return f_max


def _segment_length(fs: float, n: int, window_s, name: str) -> int:
    nseg = int(round(float(window_s) * fs))
    if nseg < 4:
        raise ValueError(f"{name} = {window_s} s holds fewer than 4 samples at {fs:g} Hz")
    if nseg > n:
        raise ValueError(f"{name} = {window_s} s is longer than the signal ({n / fs:g} s)")
    return nseg


def _band_mask(freqs: np.ndarray, f_min, f_max, name_min="f_min", name_max="f_max") -> np.ndarray:
    if not f_max > f_min:
        raise ValueError(f"{name_max} ({f_max}) must be greater than {name_min} ({f_min})")
    mask = (freqs >= f_min) & (freqs <= f_max)
    if not np.any(mask):
        raise ValueError(f"no frequency bin between {name_min} = {f_min} Hz and "
                         f"{name_max} = {f_max} Hz (bins {freqs[0]:g}..{freqs[-1]:g} Hz)")
    return mask


def _full_chunks(values: np.ndarray, width: int) -> list[np.ndarray]:
    """``values`` cut into consecutive pieces of ``width`` (a shorter remainder is dropped)."""
    n = values.size // width
    return list(values[: n * width].reshape(n, width)) if n else []


def _runs(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start and end (exclusive) indices of the runs of True in ``mask``."""
    d = np.diff(np.concatenate(([0], mask.astype(np.int8), [0])))
    return np.flatnonzero(d == 1), np.flatnonzero(d == -1)


def time_slice(t, *signals, t_start=None, t_end=None):
    """The samples with ``t_start <= t <= t_end`` of ``t`` and each signal (e.g. to drop a
    transient). Returns ``(t, *signals)`` cut to that window."""
    t = np.asarray(t, dtype=float)
    lo = -np.inf if t_start is None else float(t_start)
    hi = np.inf if t_end is None else float(t_end)
    keep = (t >= lo) & (t <= hi)
    if not np.any(keep):
        raise ValueError(f"no sample between t_start = {t_start} and t_end = {t_end} "
                         f"(t runs {t[0]:g}..{t[-1]:g} s)")
    out = [t[keep]]
    for k, s in enumerate(signals):
        s = np.asarray(s)
        if s.shape[:1] != t.shape:
            raise ValueError(f"signal {k} has {s.shape[0] if s.ndim else 0} samples but t has {t.size}")
        out.append(s[keep])
    return tuple(out)

