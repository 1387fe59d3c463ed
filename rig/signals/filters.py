"""Filters: a zero-phase band-pass that keeps one band of a signal (a line under a large
slow motion, say) and drops the rest.
"""
from __future__ import annotations

import numpy as np

from rig.signals._checks import _check_band, sampling_rate, validate_signal


def band_pass(t, y, f_low, f_high, order: int = 4) -> np.ndarray:
    """``y`` band-passed to ``[f_low, f_high]`` (Hz), with no phase shift.

    A Butterworth band-pass of ``order`` (per edge; its slopes fall at 20 ``order`` dB per
    decade outside the band) run forward and backward (``scipy.signal.sosfiltfilt``), so
    the band's lines keep their amplitude and phase. Outside the band the attenuation is
    squared by the two passes: with ``order = 4`` a 3 Hz stick-slip cycle of millimetres
    leaves well under a nanometre in a 141-283 Hz band.

    Parameters
    ----------
    t, y : array_like
        Uniform sample times (s) and the signal (any unit).
    f_low, f_high : float
        Band edges (Hz), 0 < f_low < f_high < Nyquist.
    order : int
        Butterworth order (>= 1).

    Returns
    -------
    ndarray
        The filtered signal, same unit and length as ``y``.

    >>> t = np.arange(0, 2, 1 / 2000)
    >>> line = 1e-6 * np.sin(2 * np.pi * 200 * t)
    >>> kept = band_pass(t, 1e-3 * np.sin(2 * np.pi * 3 * t) + line, 141.0, 283.0)
    >>> bool(np.max(np.abs(kept - line)[500:-500]) < 0.01e-6)      # the edges aside
    True
    """
    t, y = validate_signal(t, y)
    fs = sampling_rate(t)
    f_high = _check_band(fs, f_high, "f_high")
    if not 0 < f_low < f_high:
        raise ValueError(f"band edges must satisfy 0 < f_low < f_high, got {f_low} and {f_high} Hz")
    if f_high >= fs / 2:
        raise ValueError(f"f_high = {f_high:g} Hz must lie below the Nyquist frequency {fs / 2:g} Hz")
    if int(order) < 1:
        raise ValueError(f"order must be >= 1, got {order}")
    from scipy import signal  # the measures' one filter design and IIR run: imported where it runs

    sos = signal.butter(int(order), [f_low, f_high], btype="bandpass", fs=fs, output="sos")
    return signal.sosfiltfilt(sos, y)
