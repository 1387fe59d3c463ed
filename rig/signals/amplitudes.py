"""Amplitudes: cycle amplitude statistics and the growth of an envelope.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from rig.signals._checks import sampling_rate, validate_signal
from rig.signals.lines import dominant_frequency
from rig.signals.peaks import find_peaks


@dataclass(frozen=True)
class AmplitudeStats:
    """Range and per-cycle amplitude of an oscillation.

    Attributes
    ----------
    peak_to_peak : float
        max - min of the whole record [unit].
    robust_range : float
        99.5th minus 0.5th percentile [unit] (insensitive to single spikes).
    mean_cycle_amplitude : float
        Mean over cycles of half the cycle's height (max - min between successive minima)
        [unit]. This is the reading the rig compares with the paper's "average amplitude of
        the sawtooth" (1.223 mm in Fig. 5; the paper does not define the term).
    std_cycle_amplitude : float
        Standard deviation of the cycle amplitudes [unit]: the regularity of the range.
    n_cycles : int
        Number of complete cycles found.
    cycle_amplitudes : ndarray
        Half-height of each cycle [unit].
    cycle_starts_s : ndarray
        Time of the minimum that starts each cycle [s].
    period_s : float
        The dominant period used to separate cycle markers [s].
    """

    peak_to_peak: float
    robust_range: float
    mean_cycle_amplitude: float
    std_cycle_amplitude: float
    n_cycles: int
    cycle_amplitudes: np.ndarray = field(repr=False)
    cycle_starts_s: np.ndarray = field(repr=False)
    period_s: float

    @property
    def mean_cycle_peak_to_peak(self) -> float:
        """Mean cycle height (max - min) [unit]: the other reading of 'amplitude'."""
        return 2.0 * self.mean_cycle_amplitude

    @property
    def cycle_variation(self) -> float:
        """Coefficient of variation of the cycle amplitudes (std / mean), dimensionless."""
        return self.std_cycle_amplitude / self.mean_cycle_amplitude if self.n_cycles else math.nan


def envelope_slope(t, x, t_end, n_windows=5) -> float:
    """Growth rate of the oscillation of ``x`` over the second half of a run.

    Half peak-to-peak amplitudes in ``n_windows`` windows of [t_end/2, t_end], then the slope
    of their logarithm: > 0 grows, < 0 decays (a saturated limit cycle gives about 0).

    Parameters
    ----------
    t : ndarray
        Sample times [s].
    x : ndarray
        Oscillating signal [unit].
    t_end : float
        End of the run [s].
    n_windows : int
        Number of windows over [t_end/2, t_end].

    Returns
    -------
    float
        Growth rate [1/s]; -inf when fewer than two windows hold a non-zero amplitude.
    """
    edges = np.linspace(0.5 * t_end, t_end, n_windows + 1)
    centers, logs = [], []
    for a, b in zip(edges[:-1], edges[1:]):
        sel = (t >= a) & (t < b)
        ptp = float(np.ptp(x[sel])) if sel.any() else 0.0
        if ptp > 0:
            centers.append(0.5 * (a + b))
            logs.append(np.log(ptp))
    return float(np.polyfit(centers, logs, 1)[0]) if len(centers) >= 2 else float("-inf")


def amplitude_range(t, y, period_s=None, f_min=None, f_max=None,
                    min_separation: float = 0.5, min_prominence: float = 0.1) -> AmplitudeStats:
    """Overall range and per-cycle amplitude of an oscillating signal.

    Cycles are cut at local minima that lie at least ``min_separation`` dominant periods
    apart and stand out by at least ``min_prominence`` times the robust range (so that
    ripple from a high-frequency forcing does not cut a cycle); a cycle's amplitude is half of
    (max - min) between two successive minima. For a
    sawtooth this is half the tooth height; the mean over cycles is the rig's reading of the
    paper's "average amplitude" (Fig. 5: 1.223 mm), the spread says how regular the range is.

    Parameters
    ----------
    t, y : array_like
        Uniform sample times [s] and the signal [unit].
    period_s : float, optional
        Dominant period [s]; default from :func:`dominant_frequency` in ``[f_min, f_max]``.
    f_min, f_max : float, optional
        Band for the dominant frequency [Hz]; default from 10 / record length (at least ten
        cycles in the record, which keeps the slow drift of a belt sweep out) to Nyquist.
        In a record whose frequency changes a lot (a sweep), pass the band or ``period_s``
        of its fastest part: markers closer than ``min_separation`` periods are merged.
    min_separation : float
        Least distance between cycle markers, in dominant periods (0 < value <= 1).
    min_prominence : float
        Least prominence of a cycle-marking minimum, as a fraction of the robust range.
    """
    t, y = validate_signal(t, y)
    fs = sampling_rate(t)
    if not 0 < min_separation <= 1:
        raise ValueError(f"min_separation must lie in (0, 1], got {min_separation}")
    if not 0 <= min_prominence < 1:
        raise ValueError(f"min_prominence must lie in [0, 1), got {min_prominence}")
    if period_s is None:
        duration = t[-1] - t[0]
        lo = 10.0 / duration if f_min is None else float(f_min)
        hi = fs / 2.0 if f_max is None else float(f_max)
        period_s = 1.0 / dominant_frequency(t, y, lo, hi)
    elif not period_s > 0:
        raise ValueError(f"period_s must be > 0 s, got {period_s}")
    lo_p, hi_p = np.percentile(y, [0.5, 99.5])
    distance = max(int(min_separation * period_s * fs), 1)
    minima = find_peaks(-y, distance=distance, prominence=float(min_prominence) * (hi_p - lo_p))
    amps = np.array([0.5 * (np.max(y[a:b + 1]) - np.min(y[a:b + 1]))
                     for a, b in zip(minima[:-1], minima[1:])])
    n = int(amps.size)
    return AmplitudeStats(
        peak_to_peak=float(np.max(y) - np.min(y)),
        robust_range=float(hi_p - lo_p),
        mean_cycle_amplitude=float(np.mean(amps)) if n else math.nan,
        std_cycle_amplitude=float(np.std(amps)) if n else math.nan,
        n_cycles=n,
        cycle_amplitudes=amps,
        cycle_starts_s=t[minima[:-1]] if n else np.zeros(0),
        period_s=float(period_s),
    )
