"""Spectra of sampled signals: magnitude spectra and power spectral densities in dB, spectrograms,
the paper's pair of bands.

Level conventions
-----------------
* Magnitude spectra and spectrograms are **amplitude** spectra in dB re 1 unit of the signal
  (``y`` in m gives dB re 1 m): a sine ``A sin(2 pi f t)`` shows a peak of ``20 log10(A)``
  at ``f`` (exactly when ``f`` falls on a bin, up to 1.4 dB lower between bins for the Hann
  window; :func:`rig.signals.lines.dominant_frequency` and
  :func:`rig.signals.lines.line_level_db` interpolate).
* Power spectral densities (:func:`psd`) are in dB re 1 unit**2/Hz, one-sided.

The paper's figures (Figs. 7-14 of ``001``) show each sensor signal in a high band
(0-1000 Hz) and a low band (0-50 Hz); :func:`spectrogram_db` picks a window for each band
(``100 / f_max`` seconds: 0.1 s for 1000 Hz, 2 s and 0.5 Hz bins for 50 Hz).

The transforms are numpy's (the same pocketfft as ``scipy.fft``, the same numbers), the Hann
window and the detrending computed as ``scipy.signal`` computes them; only :func:`psd` imports
``scipy.signal`` (its ``welch``), so that the measures of a run do not pay for it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from rig.signals._checks import _check_band, _segment_length, sampling_rate, validate_signal

#: Spectrogram window for band ``f_max`` is ``SPECTROGRAM_CELLS / f_max`` seconds, so that
#: the band is always covered by about this many frequency bins.
SPECTROGRAM_CELLS = 100.0


@dataclass(frozen=True)
class Spectrum:
    """A one-sided spectrum.

    Attributes
    ----------
    freqs_hz : ndarray
        Bin frequencies [Hz].
    level_db : ndarray
        ``kind == "magnitude"``: amplitude in dB re 1 unit (a sine of amplitude A shows
        20 log10 A). ``kind == "psd"``: power spectral density in dB re 1 unit**2/Hz.
    kind : str
        ``"magnitude"`` or ``"psd"``.
    enbw_hz : float
        Equivalent noise bandwidth of the window [Hz] (the resolution a line is seen with).
    """

    freqs_hz: np.ndarray = field(repr=False)
    level_db: np.ndarray = field(repr=False)
    kind: str
    enbw_hz: float

    @property
    def linear(self) -> np.ndarray:
        """Amplitude [unit] (magnitude spectra) or PSD [unit**2/Hz] (psd)."""
        return 10.0 ** (self.level_db / (20.0 if self.kind == "magnitude" else 10.0))

    @property
    def resolution_hz(self) -> float:
        """Bin spacing [Hz]."""
        return float(self.freqs_hz[1] - self.freqs_hz[0]) if len(self.freqs_hz) > 1 else math.nan


@dataclass(frozen=True)
class Spectrogram:
    """Amplitude spectrogram, ``level_db[i_freq, i_time]`` in dB re 1 unit of the signal.

    ``times_s`` are the window centres [s] on the signal's own time axis, ``window_s`` the
    window length [s], ``freqs_hz`` the bins [Hz] up to the requested ``f_max``.
    """

    times_s: np.ndarray = field(repr=False)
    freqs_hz: np.ndarray = field(repr=False)
    level_db: np.ndarray = field(repr=False)
    window_s: float

    @property
    def resolution_hz(self) -> float:
        """Bin spacing [Hz]."""
        return float(self.freqs_hz[1] - self.freqs_hz[0]) if len(self.freqs_hz) > 1 else math.nan


@dataclass(frozen=True)
class PaperSpectra:
    """What the paper's figures show of one signal: a spectrogram of the whole record and the
    magnitude spectrum from ``analysed_from_s`` on, for the high and the low band (see
    :func:`paper_spectra`)."""

    high: Spectrogram
    low: Spectrogram
    spectrum: Spectrum
    high_hz: float
    low_hz: float
    analysed_from_s: float = 0.0


def hann(n: int) -> np.ndarray:
    """The periodic Hann window of ``n`` points, for spectra (``scipy.signal.get_window("hann", n)``,
    computed as it does: ``0.5 + 0.5 cos`` on ``n + 1`` points from -pi to pi, the last dropped)."""
    if n <= 1:
        return np.ones(n)
    return (0.5 + 0.5 * np.cos(np.linspace(-np.pi, np.pi, n + 1)))[:-1]


def next_fast_len(n: int) -> int:
    """The smallest ``2**a 3**b 5**c >= n``: a length whose real FFT is fast
    (``scipy.fft.next_fast_len(n, real=True)``)."""
    best, p5 = 1 << max(int(n) - 1, 0).bit_length(), 1
    while p5 < best:
        p35 = p5
        while p35 < best:
            m = p35
            while m < n:
                m *= 2
            best, p35 = min(best, m), 3 * p35
        p5 *= 5
    return best


def detrend_linear(y: np.ndarray) -> np.ndarray:
    """``y`` less its least-squares line (``scipy.signal.detrend(y, type="linear")``: the line
    fitted on ``(k / n, 1)``, k = 1..n, by LAPACK's least squares, as it does)."""
    n = y.size
    a = np.ones((n, 2))
    a[:, 0] = np.arange(1, n + 1, dtype=float) / n
    column = y.reshape(n, 1)
    return (column - a @ np.linalg.lstsq(a, column, rcond=None)[0])[:, 0]


def _enbw_hz(window: np.ndarray, fs: float) -> float:
    return float(fs * np.sum(window ** 2) / np.sum(window) ** 2)


def _to_db(x: np.ndarray, factor: float) -> np.ndarray:
    """``factor * log10(x)`` with zeros clipped 300 dB below the maximum (no -inf)."""
    x = np.asarray(x, dtype=float)
    top = float(np.max(x)) if x.size else 0.0
    tiny = max(top * 10.0 ** (-300.0 / factor), np.finfo(float).tiny)
    return factor * np.log10(np.maximum(x, tiny))


def magnitude_spectrum_db(t, y, f_max=None, segment_s=None, zero_pad: int = 1) -> Spectrum:
    """Amplitude spectrum in dB re 1 unit of ``y`` (the paper's "magnitude plot in dB").

    The signal is linearly detrended and Hann-windowed; the one-sided FFT is scaled by
    ``2 / sum(window)`` (1 at DC and Nyquist), so a sine of amplitude A shows as
    ``20 log10(A)`` dB at its frequency.

    Parameters
    ----------
    t, y : array_like
        Uniform sample times [s] and the signal [unit].
    f_max : float, optional
        Highest frequency returned [Hz], at most the Nyquist frequency (default: Nyquist).
    segment_s : float, optional
        None (default): one FFT of the whole record (finest resolution, as in the paper).
        A length in s: Welch averaging of the power over Hann segments of this length with
        50 % overlap (smoother floor, coarser resolution), then the square root; the scale
        of a sine is the same.
    zero_pad : int
        Zero-pad each FFT to ``zero_pad`` times its length (finer bins for reading peaks).

    Returns
    -------
    Spectrum
        ``kind="magnitude"``.
    """
    t, y = validate_signal(t, y)
    fs = sampling_rate(t)
    f_max = _check_band(fs, f_max)
    if int(zero_pad) < 1:
        raise ValueError(f"zero_pad must be an integer >= 1, got {zero_pad}")
    nseg = y.size if segment_s is None else _segment_length(fs, y.size, segment_s, "segment_s")
    window = hann(nseg)
    n_fft = next_fast_len(nseg * int(zero_pad))
    step = max(nseg // 2, 1)
    starts = range(0, y.size - nseg + 1, step)
    power = np.zeros(n_fft // 2 + 1)
    for i0 in starts:
        seg = detrend_linear(y[i0:i0 + nseg])
        power += np.abs(np.fft.rfft(seg * window, n=n_fft)) ** 2
    amp = np.sqrt(power / len(starts)) * (2.0 / np.sum(window))
    amp[0] /= 2.0
    if n_fft % 2 == 0:
        amp[-1] /= 2.0
    freqs = np.fft.rfftfreq(n_fft, 1.0 / fs)
    keep = freqs <= f_max * (1 + 1e-12)
    return Spectrum(freqs[keep], _to_db(amp[keep], 20.0), "magnitude", _enbw_hz(window, fs))


def psd(t, y, f_max=None, segment_s=None) -> Spectrum:
    """One-sided power spectral density (Welch, Hann, 50 % overlap, linear detrend per segment).

    Parameters
    ----------
    t, y : array_like
        Uniform sample times [s] and the signal [unit].
    f_max : float, optional
        Highest frequency returned [Hz] (default: Nyquist).
    segment_s : float, optional
        Segment length [s]; default a quarter of the record (7 half-overlapping segments,
        resolution 4 / record length).

    Returns
    -------
    Spectrum
        ``kind="psd"``, ``level_db`` in dB re 1 unit**2/Hz; ``.linear`` gives unit**2/Hz.
        The integral of ``.linear`` over frequency is the signal's variance.
    """
    t, y = validate_signal(t, y)
    fs = sampling_rate(t)
    f_max = _check_band(fs, f_max)
    if segment_s is None:
        nseg = max(y.size // 4, min(y.size, 4))
        if y.size < 4:
            raise ValueError(f"y needs at least 4 samples for a PSD, got {y.size}")
    else:
        nseg = _segment_length(fs, y.size, segment_s, "segment_s")
    from scipy import signal  # welch: imported where a PSD is asked for

    window = hann(nseg)
    freqs, pxx = signal.welch(y, fs=fs, window=window, nperseg=nseg, noverlap=nseg // 2,
                              detrend="linear", scaling="density")
    keep = freqs <= f_max * (1 + 1e-12)
    return Spectrum(freqs[keep], _to_db(pxx[keep], 10.0), "psd", _enbw_hz(window, fs))


def default_window_s(f_max: float) -> float:
    """Default spectrogram window for a band 0..f_max: ``SPECTROGRAM_CELLS / f_max`` [s].

    0.1 s (10 Hz bins) for the 0-1000 Hz band, 2 s (0.5 Hz bins) for the 0-50 Hz band.
    """
    return SPECTROGRAM_CELLS / float(f_max)


def spectrogram_db(t, y, f_max, window_s=None, overlap: float = 0.75) -> Spectrogram:
    """Amplitude spectrogram in dB re 1 unit of ``y``.

    Hann windows of ``window_s`` seconds, each detrended (mean removed) and scaled like
    :func:`magnitude_spectrum_db`, so a steady sine of amplitude A shows ``20 log10(A)``.

    Parameters
    ----------
    t, y : array_like
        Uniform sample times [s] and the signal [unit].
    f_max : float
        Top of the band [Hz], at most Nyquist.
    window_s : float, optional
        Window length [s]. Default :func:`default_window_s` (0.1 s for 1000 Hz, 2 s for
        50 Hz), shortened to a quarter of the record if the record is shorter than 4 windows.
    overlap : float
        Fraction of a window shared with the next one, in [0, 1).

    Returns
    -------
    Spectrogram
    """
    t, y = validate_signal(t, y)
    fs = sampling_rate(t)
    f_max = _check_band(fs, f_max)
    if not 0.0 <= float(overlap) < 1.0:
        raise ValueError(f"overlap must lie in [0, 1), got {overlap}")
    if window_s is None:
        window_s = min(default_window_s(f_max), y.size / fs / 4.0)
        window_s = max(window_s, 8.0 / fs)
    nseg = _segment_length(fs, y.size, window_s, "window_s")
    window = hann(nseg)
    step = nseg - min(int(round(overlap * nseg)), nseg - 1)
    # as scipy.signal.spectrogram(mode="magnitude", scaling="spectrum", detrend="constant"):
    # each segment less its mean, windowed, transformed, scaled by 1 / sum(window)
    segments = np.lib.stride_tricks.sliding_window_view(y, nseg)[::step]
    segments = segments - np.mean(segments, axis=-1, keepdims=True)
    mag = np.abs(np.fft.rfft(window * segments, n=nseg) * np.sqrt(1.0 / np.sum(window) ** 2)).T
    times = np.arange(nseg / 2, y.size - nseg / 2 + 1, step) / float(fs)
    freqs = np.fft.rfftfreq(nseg, 1 / fs)
    mag[1:] *= 2.0  # one-sided amplitude
    if nseg % 2 == 0:
        mag[-1] /= 2.0
    keep = freqs <= f_max * (1 + 1e-12)
    return Spectrogram(times + t[0], freqs[keep], _to_db(mag[keep], 20.0), nseg / fs)


def paper_spectra(t, y, high_hz: float = 1000.0, low_hz: float = 50.0, analysed_from_s: float = 0.0) -> PaperSpectra:
    """Spectrograms of the high (0..high_hz) and low (0..low_hz) band with their default
    windows over the whole record, and the magnitude spectrum up to ``high_hz`` of the record
    from ``analysed_from_s`` on (the window a run's measures read; 0: all of it) (Figs. 7-14 of
    ``001``). Compute once, then draw (:func:`rig.figures.paper_figure`) and record
    (:func:`rig.recording.log_spectrogram`) the same numbers."""
    t, y = validate_signal(t, y)
    keep = t >= t[0] + analysed_from_s
    return PaperSpectra(spectrogram_db(t, y, f_max=high_hz), spectrogram_db(t, y, f_max=low_hz),
                        magnitude_spectrum_db(t[keep], y[keep], f_max=high_hz), float(high_hz), float(low_hz),
                        float(analysed_from_s))
