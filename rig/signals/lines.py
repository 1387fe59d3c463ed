"""Lines and tracks: dominant frequencies, spectral peaks, the level of a line above its floor,
the amplitude of a line, the frequency track of a spectrogram and its plateaus.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rig.signals._checks import _band_mask, _check_band, _full_chunks, sampling_rate, validate_signal
from rig.signals.filters import band_pass
from rig.signals.peaks import find_peaks, median_filter
from rig.signals.spectra import Spectrogram, Spectrum, magnitude_spectrum_db


@dataclass(frozen=True)
class FrequencySteps:
    """Plateaus of a frequency track, in time order.

    ``levels_hz[k]`` is the median frequency of plateau k, ``spans_s[k] = (start, end)`` its
    time span [s], ``slopes_hz_per_s[k]`` the least-squares slope inside it (near 0 for a
    true step, the sweep rate for a ramp cut into pieces).
    """

    levels_hz: np.ndarray
    spans_s: np.ndarray
    slopes_hz_per_s: np.ndarray

    @property
    def durations_s(self) -> np.ndarray:
        """Length of each plateau [s]."""
        return self.spans_s[:, 1] - self.spans_s[:, 0] if len(self.spans_s) else np.zeros(0)


@dataclass(frozen=True)
class LineLevel:
    """A spectral line against its surroundings (see :func:`line_level_db`).

    Attributes
    ----------
    f_peak : float
        Interpolated frequency of the highest bin in the line window [Hz].
    level_db : float
        Its level, on the spectrum's dB scale.
    floor_db : float
        Median level of the surrounding band, line window left out (the "grass").
    above_floor_db : float
        ``level_db - floor_db``: the line's strength over the floor (an SNR).
    above_neighbours_db : float
        ``level_db`` minus the median of the highest levels of the windows of the same width
        that tile the surrounding band: ~0 dB when nothing at ``f_line`` stands out from
        its neighbourhood (noise, or a comb of stick-slip harmonics), whatever the spectrum's
        resolution. The test for "is the line there".
    """

    f_peak: float
    level_db: float
    floor_db: float
    above_floor_db: float
    above_neighbours_db: float


def _interpolated_peak(freqs: np.ndarray, level: np.ndarray, mask: np.ndarray):
    """Frequency and level of the highest bin in ``mask``, refined by a parabola through
    it and its neighbours (in dB, which fits the Hann main lobe well)."""
    idx = np.flatnonzero(mask)
    return _refine_peak(freqs, level, int(idx[np.argmax(level[idx])]))


def _refine_peak(freqs: np.ndarray, level: np.ndarray, i: int):
    """Parabolic refinement of the peak at bin i: (frequency, level). Only a true local
    maximum is refined (the vertex then lies within half a bin); a bin that is the highest
    of a window only because the spectrum falls through it (the window's edge on a slope)
    is returned as it is: a parabola through three nearly collinear levels puts its vertex
    anywhere."""
    if 0 < i < len(level) - 1:
        a, b, c = level[i - 1], level[i], level[i + 1]
        denom = a - 2 * b + c
        if denom < 0 and b >= a and b >= c:
            p = 0.5 * (a - c) / denom
            df = freqs[i + 1] - freqs[i]
            return float(freqs[i] + p * df), float(b - 0.25 * (a - c) * p)
    return float(freqs[i]), float(level[i])


def dominant_frequency(t, y, f_min, f_max, zero_pad: int = 4) -> float:
    """Frequency of the highest peak of the magnitude spectrum in ``[f_min, f_max]`` [Hz].

    The whole record is used (resolution 1 / duration); the peak bin is refined by
    parabolic interpolation on a ``zero_pad`` times zero-padded spectrum.
    """
    t, y = validate_signal(t, y)
    fs = sampling_rate(t)
    _check_band(fs, f_max)
    spec = magnitude_spectrum_db(t, y, zero_pad=zero_pad)
    mask = _band_mask(spec.freqs_hz, float(f_min), float(f_max))
    return _interpolated_peak(spec.freqs_hz, spec.level_db, mask)[0]


def frequency_track(spectrogram: Spectrogram, f_min, f_max, min_above_median_db=None, until_s=None):
    """Dominant frequency of each spectrogram column within ``[f_min, f_max]``.

    Parameters
    ----------
    spectrogram : Spectrogram
    f_min, f_max : float
        Search band [Hz].
    min_above_median_db : float, optional
        If given, columns whose peak is less than this many dB above the column's median in
        the band get NaN (no clear line there).
    until_s : float, optional
        End of the phenomenon tracked [s] (e.g. where stick-slip ends,
        :func:`rig.signals.stick_slip_end`): columns whose window reaches past it get NaN,
        so that the track does not follow what comes after (creep, a decaying ringing).

    Returns
    -------
    times_s, freqs_hz : ndarray
        Column times [s] and peak frequencies [Hz] (parabolic interpolation).
    """
    f = spectrogram.freqs_hz
    mask = _band_mask(f, float(f_min), float(f_max))
    out = np.empty(len(spectrogram.times_s))
    for j in range(len(out)):
        col = spectrogram.level_db[:, j]
        fj, lj = _interpolated_peak(f, col, mask)
        if min_above_median_db is not None and lj - np.median(col[mask]) < min_above_median_db:
            fj = math.nan
        out[j] = fj
    if until_s is not None:
        out[spectrogram.times_s + 0.5 * spectrogram.window_s > until_s] = math.nan
    return spectrogram.times_s.copy(), out


def line_amplitude(t, y, f_line, phase=None, band_hz=None) -> float:
    """Amplitude of the line at ``f_line`` (Hz) in ``y`` [unit of y].

    ``y`` is first band-passed around the line (:func:`rig.signals.band_pass`, default band
    ``f_line / sqrt 2`` to ``f_line sqrt 2``), then locked in on the line's phase with a
    Hann window: ``2 |sum(w y e^{-i phase})| / sum(w)``. The band-pass keeps a large slow
    motion (a stick-slip sawtooth of millimetres) from leaking into a line of micrometres,
    which a plain lock-in over a rectangular window does (its sidelobes fall only as
    1 / (pi df T)); the window keeps neighbouring lines (harmonics of the slow motion near
    ``f_line``) out.

    Parameters
    ----------
    t, y : array_like
        Uniform sample times [s] and the signal.
    f_line : float
        The line's frequency [Hz].
    phase : array_like, optional
        The line's phase at each sample [rad] (e.g. the angle of the rotor that makes it);
        default ``2 pi f_line t``.
    band_hz : (float, float), optional
        The band-pass edges [Hz].

    >>> t = np.arange(0, 8, 1 / 2000)
    >>> y = 1e-3 * np.sin(2 * np.pi * 3.1 * t) + 1e-6 * np.cos(2 * np.pi * 200 * t + 0.3)
    >>> round(line_amplitude(t, y, 200.0) * 1e6, 4)
    1.0
    """
    t, y = validate_signal(t, y)
    f_line = float(f_line)
    lo, hi = band_hz if band_hz is not None else (f_line / math.sqrt(2.0), f_line * math.sqrt(2.0))
    if not lo < f_line < hi:
        raise ValueError(f"f_line = {f_line:g} Hz must lie inside the band ({lo:g}, {hi:g}) Hz")
    phi = 2.0 * math.pi * f_line * t if phase is None else np.asarray(phase, dtype=float)
    if phi.shape != t.shape:
        raise ValueError(f"phase has {phi.size} samples but t has {t.size}")
    w = np.hanning(t.size)
    return float(2.0 * abs(np.sum(w * band_pass(t, y, lo, hi) * np.exp(-1j * phi))) / np.sum(w))


def frequency_steps(times, freqs, tol_hz: float = 0.5, min_duration_s: float = 1.0,
                    smooth_points: int = 5) -> FrequencySteps:
    """Plateaus (stepwise constant frequencies) in a frequency track.

    The track is median-filtered over ``smooth_points`` columns (removes single-column
    jumps), then cut greedily into runs whose points stay within ``tol_hz`` of the run's
    median; runs shorter than ``min_duration_s`` are dropped, and neighbouring runs whose
    levels differ by at most ``tol_hz`` are joined. NaN points end a run.

    A linear ramp of rate s is cut into pieces of about ``2 tol_hz / s`` seconds; each
    plateau's fitted slope (``slopes_hz_per_s``) tells a true step (slope ~ 0) from such a
    piece.

    Parameters
    ----------
    times, freqs : array_like
        Track from :func:`frequency_track` [s], [Hz].
    tol_hz : float
        Half-width of a plateau [Hz].
    min_duration_s : float
        Shortest plateau kept [s].
    smooth_points : int
        Median filter length (odd; 1 disables).
    """
    times = np.asarray(times, dtype=float)
    freqs = np.asarray(freqs, dtype=float)
    if times.ndim != 1 or times.shape != freqs.shape:
        raise ValueError(f"times and freqs must be 1-D of equal length, got {times.shape} "
                         f"and {freqs.shape}")
    if not tol_hz > 0:
        raise ValueError(f"tol_hz must be > 0, got {tol_hz}")
    if int(smooth_points) < 1 or int(smooth_points) % 2 == 0:
        raise ValueError(f"smooth_points must be an odd integer >= 1, got {smooth_points}")
    f = freqs.copy()
    if smooth_points > 1 and f.size >= smooth_points:
        finite = np.isfinite(f)
        f = np.where(finite, median_filter(np.where(finite, f, 0.0), int(smooth_points)), np.nan)
    runs: list[tuple[int, int]] = []
    i = 0
    while i < f.size:
        if not np.isfinite(f[i]):
            i += 1
            continue
        j = i + 1
        while j < f.size and np.isfinite(f[j]) and _within(f[i:j + 1], tol_hz):
            j += 1
        runs.append((i, j))
        i = j
    runs = [(a, b) for a, b in runs if times[b - 1] - times[a] >= min_duration_s]
    merged: list[tuple[int, int]] = []
    for a, b in runs:
        if merged and abs(np.median(f[a:b]) - np.median(f[slice(*merged[-1])])) <= tol_hz:
            merged[-1] = (merged[-1][0], b)
        else:
            merged.append((a, b))
    levels, spans, slopes = [], [], []
    for a, b in merged:
        seg = np.isfinite(f[a:b])
        tt, ff = times[a:b][seg], f[a:b][seg]
        levels.append(float(np.median(ff)))
        spans.append((float(times[a]), float(times[b - 1])))
        slopes.append(float(np.polyfit(tt, ff, 1)[0]) if tt.size > 1 else 0.0)
    return FrequencySteps(np.array(levels), np.array(spans).reshape(-1, 2), np.array(slopes))


def spectral_peaks(spectrum: Spectrum, f_min, f_max, n: int = 5,
                   min_prominence_db: float = 10.0):
    """The ``n`` most prominent peaks of a spectrum in ``[f_min, f_max]``, as the paper reads
    "frequencies of about 8, 6 and 4 Hz" off a magnitude plot.

    Parameters
    ----------
    spectrum : Spectrum
    f_min, f_max : float
        Band [Hz].
    n : int
        At most this many peaks.
    min_prominence_db : float
        Least prominence of a peak over its surroundings [dB].

    Returns
    -------
    freqs_hz, levels_db : ndarray
        Interpolated peak frequencies [Hz] and levels [dB], by falling level.
    """
    f, level = spectrum.freqs_hz, spectrum.level_db
    mask = _band_mask(f, float(f_min), float(f_max))
    idx = np.flatnonzero(mask)
    peaks = find_peaks(level[idx], prominence=float(min_prominence_db))
    order = np.argsort(level[idx][peaks])[::-1][: int(n)]
    found = [_refine_peak(f, level, int(idx[p])) for p in peaks[order]]
    return np.array([x[0] for x in found]), np.array([x[1] for x in found])


def _within(values: np.ndarray, tol: float) -> bool:
    """True if every value lies within ``tol`` of the values' median."""
    return bool(np.all(np.abs(values - np.median(values)) <= tol))


def line_level_db(spectrum: Spectrum, f_line, half_width_hz: float = 5.0,
                  floor_band_hz: float = 50.0) -> LineLevel:
    """Level of a spectral line (e.g. the imbalance line near 200 Hz) above its local floor.

    The line is the interpolated maximum within ``f_line +- half_width_hz``; the floor is the
    median level of ``f_line +- floor_band_hz`` without the line window. Both are on the
    spectrum's own dB scale. The surrounding band is also cut into windows as wide as the
    line window, and the line compared with the median of their maxima
    (``above_neighbours_db``).

    Against the floor, a line that is absent still returns the highest bin of its window:
    for noise ~10 dB above the median in a single FFT (10 Hz window, 40 s record), ~1 dB
    in an averaged spectrum (``magnitude_spectrum_db(..., segment_s=1.0)``); for a
    stick-slip signal whatever harmonic of the fundamental falls in the window.
    ``above_neighbours_db`` reads ~0 dB in all these cases.

    Parameters
    ----------
    spectrum : Spectrum
    f_line : float
        Expected line frequency [Hz].
    half_width_hz : float
        Half-width of the window searched for the line [Hz].
    floor_band_hz : float
        Half-width of the band the floor is taken from [Hz].
    """
    f = spectrum.freqs_hz
    if not half_width_hz > 0:
        raise ValueError(f"half_width_hz must be > 0, got {half_width_hz}")
    if not floor_band_hz > half_width_hz:
        raise ValueError(f"floor_band_hz ({floor_band_hz}) must exceed half_width_hz "
                         f"({half_width_hz})")
    f_line = float(f_line)
    if not f[0] <= f_line <= f[-1]:
        raise ValueError(f"f_line = {f_line} Hz lies outside the spectrum ({f[0]:g}..{f[-1]:g} Hz)")
    line = _band_mask(f, f_line - half_width_hz, f_line + half_width_hz,
                      "f_line - half_width_hz", "f_line + half_width_hz")
    floor = (np.abs(f - f_line) <= floor_band_hz) & ~line
    if np.count_nonzero(floor) < 3:
        raise ValueError(f"floor_band_hz = {floor_band_hz} Hz leaves fewer than 3 floor bins "
                         f"around {f_line} Hz")
    f_peak, level = _interpolated_peak(f, spectrum.level_db, line)
    floor_db = float(np.median(spectrum.level_db[floor]))
    width = int(np.count_nonzero(line))
    tops = [np.max(chunk) for side in (floor & (f < f_line), floor & (f > f_line))
            for chunk in _full_chunks(spectrum.level_db[side], width)]
    neighbours_db = float(np.median(tops)) if len(tops) >= 2 else math.nan
    return LineLevel(f_peak, level, floor_db, level - floor_db, level - neighbours_db)
