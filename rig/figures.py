"""Figures (matplotlib ``Figure`` objects, no pyplot state): :func:`new_figure` for every rig,
:func:`decimate_for_plot` for long lines, and the paper-style figure of Figs. 7-14 of paper ``001``.

One sensor signal per figure: its time history on top, then (a) the spectrogram of the high
band (0-1000 Hz) with (b) the magnitude spectrum in dB beside it, and (c) the spectrogram of
the low band (0-50 Hz) with (d) its magnitude spectrum. Spectrum and spectrogram share the
frequency axis, the time history and the spectrograms share the time axis. Write the figure
with :func:`rig.output.save_figure`.
"""
from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

from rig import signals as an

SIGNAL_COLOR = "#1f4e79"
OVERLAY_COLOR = "#d95f02"
SPECTRUM_COLOR = "#1f4e79"
EVENT_COLOR = "#2ca02c"
COLORMAP = "inferno"


def new_figure(n_rows: int = 1, n_cols: int = 1, width: float = 5.0, height: float = 3.4,
               **subplots) -> tuple[Figure, np.ndarray]:
    """A figure with an (n_rows, n_cols) array of axes; ``width``/``height`` are the size of
    the whole figure in inches. It belongs to no pyplot state (no backend is chosen, notebooks
    keep theirs); save it with :func:`rig.output.save_figure`."""
    fig = Figure(figsize=(width, height))
    axes = fig.subplots(n_rows, n_cols, squeeze=False, **subplots)
    return fig, axes


def decimate_for_plot(t, y, max_points: int = 4000, envelope: str = "minmax"):
    """Decimation for line plots that keeps each bucket's extremes.

    ``envelope="minmax"`` keeps the minimum and the maximum of each of ``max_points``
    buckets (a time history: a 200 Hz ripple still shows its envelope); ``"max"`` keeps the
    maximum only (a spectrum in dB: the peaks, not the notches between bins).

    Returns ``(t_d, y_d)``; short signals come back unchanged.
    """
    t, y = an.validate_signal(t, y)
    if int(max_points) < 2:
        raise ValueError(f"max_points must be >= 2, got {max_points}")
    if envelope not in ("minmax", "max"):
        raise ValueError(f"envelope must be 'minmax' or 'max', got {envelope!r}")
    n = t.size
    per_bucket = 2 if envelope == "minmax" else 1
    if n <= per_bucket * max_points:
        return t, y
    bucket = int(math.ceil(n / max_points))
    nb = n // bucket
    yb = y[: nb * bucket].reshape(nb, bucket)
    base = np.arange(nb) * bucket
    picks = [base + np.argmax(yb, axis=1), np.arange(nb * bucket, n)]
    if envelope == "minmax":
        picks.append(base + np.argmin(yb, axis=1))
    idx = np.sort(np.concatenate(picks))
    return t[idx], y[idx]


def paper_figure(t, y, label: str, unit: str, title: str, high_hz: float = 1000.0,
                 low_hz: float = 50.0, events: Sequence[tuple[float, str]] | None = None,
                 overlay: tuple | None = None, dynamic_range_db: float = 80.0,
                 spectra: an.PaperSpectra | None = None) -> Figure:
    """Time history, spectrograms and magnitude spectra of one signal, in two bands.

    Parameters
    ----------
    t, y : array_like
        Uniform sample times [s] and the signal [unit].
    label, unit : str
        Name and unit of the signal (``"block displacement"``, ``"mm"``); levels are shown
        in dB re 1 ``unit``.
    title : str
        Figure title.
    high_hz, low_hz : float
        Tops of the high and low bands [Hz] (the paper: 1000 and 50 Hz).
    events : sequence of (time_s, text), optional
        Instants marked by dashed lines in the time history and the spectrograms (e.g. the
        exciter switched on).
    overlay : (t, y, label, unit), optional
        A second signal drawn in the time history on a right-hand axis (e.g. belt speed).
    dynamic_range_db : float
        Colour range of the spectrograms below their maximum [dB]; the magnitude plots
        show twice this range.
    spectra : PaperSpectra, optional
        Precomputed :func:`rig.signals.paper_spectra` of ``(t, y)`` (to draw exactly what is
        recorded elsewhere); computed here if omitted.

    Returns
    -------
    matplotlib.figure.Figure
    """
    t, y = an.validate_signal(t, y)
    fs = an.sampling_rate(t)
    if spectra is None:
        spectra = an.paper_spectra(t, y, high_hz, low_hz)
    high, low, spectrum = spectra.high, spectra.low, spectra.spectrum
    high_hz, low_hz = spectra.high_hz, spectra.low_hz

    fig = Figure(figsize=(14, 10), layout="constrained")
    fig.get_layout_engine().set(w_pad=0.04, h_pad=0.06, hspace=0.04, wspace=0.0)
    grid = fig.add_gridspec(3, 3, height_ratios=[1.0, 1.35, 1.35], width_ratios=[4.2, 0.07, 1.3])
    ax_time = fig.add_subplot(grid[0, 0])
    ax_info = fig.add_subplot(grid[0, 1:])
    _plot_time_history(ax_time, t, y, label, unit, overlay)

    db_unit = f"dB re 1 {unit}"
    for row, (spec, band, letters) in enumerate([(high, high_hz, "ab"), (low, low_hz, "cd")], 1):
        ax_spec = fig.add_subplot(grid[row, 0], sharex=ax_time)
        ax_bar = fig.add_subplot(grid[row, 1])
        ax_mag = fig.add_subplot(grid[row, 2], sharey=ax_spec)
        image = _plot_spectrogram(ax_spec, spec, band, dynamic_range_db)
        cbar = fig.colorbar(image, cax=ax_bar)
        cbar.set_label(f"level [{db_unit}]")
        _plot_magnitude(ax_mag, spectrum, band, db_unit, 2.0 * dynamic_range_db)
        ax_spec.set_title(f"({letters[0]}) spectrogram 0-{band:g} Hz "
                          f"(Hann {spec.window_s:g} s, {spec.resolution_hz:g} Hz bins)",
                          loc="left", fontsize=10)
        ax_mag.set_title(f"({letters[1]}) magnitude 0-{band:g} Hz", loc="left", fontsize=10)
        if row == 1:
            ax_spec.tick_params(labelbottom=False)
        else:
            ax_spec.set_xlabel("time [s]")
        _mark_events(ax_spec, events, with_text=False, dark=True)
    _mark_events(ax_time, events, with_text=True, dark=False)
    ax_time.set_xlim(t[0], t[-1])
    ax_time.tick_params(labelbottom=False)

    _write_info(ax_info, fs, t, spectrum)
    fig.suptitle(title, fontsize=13)
    return fig


def _plot_time_history(ax, t, y, label, unit, overlay):
    td, yd = decimate_for_plot(t, y)
    ax.plot(td, yd, color=SIGNAL_COLOR, lw=0.7, label=label)
    ax.set_ylabel(f"{label} [{unit}]", color=SIGNAL_COLOR)
    ax.grid(True, alpha=0.3)
    ax.set_title("time history", loc="left", fontsize=10)
    if overlay is not None:
        t2, y2, label2, unit2 = overlay
        t2, y2 = decimate_for_plot(t2, y2)
        twin = ax.twinx()
        twin.plot(t2, y2, color=OVERLAY_COLOR, lw=1.0, alpha=0.9)
        twin.set_ylabel(f"{label2} [{unit2}]", color=OVERLAY_COLOR)
        twin.tick_params(axis="y", colors=OVERLAY_COLOR)


def _plot_spectrogram(ax, spec: an.Spectrogram, band, dynamic_range_db):
    step = spec.times_s[1] - spec.times_s[0] if len(spec.times_s) > 1 else spec.window_s
    df = spec.resolution_hz
    extent = [spec.times_s[0] - step / 2, spec.times_s[-1] + step / 2,
              spec.freqs_hz[0] - df / 2, spec.freqs_hz[-1] + df / 2]
    top = float(np.max(spec.level_db))
    image = ax.imshow(spec.level_db, origin="lower", aspect="auto", extent=extent,
                      cmap=COLORMAP, vmin=top - dynamic_range_db, vmax=top,
                      interpolation="nearest")
    ax.set_ylim(0, band)
    ax.set_ylabel("frequency [Hz]")
    return image


def _plot_magnitude(ax, spectrum: an.Spectrum, band, db_unit, span_db):
    keep = spectrum.freqs_hz <= band
    f, level = decimate_for_plot(spectrum.freqs_hz[keep], spectrum.level_db[keep], 1200,
                                     envelope="max")
    ax.plot(level, f, color=SPECTRUM_COLOR, lw=0.6)
    ax.set_xlabel(f"magnitude [{db_unit}]")
    ax.grid(True, alpha=0.3)
    ax.tick_params(labelleft=False)
    finite = level[np.isfinite(level)]
    top = float(np.max(finite))
    ax.set_xlim(max(float(np.min(finite)), top - span_db) - 5.0, top + 5.0)


def _mark_events(ax, events, with_text, dark):
    for time_s, text in events or ():
        ax.axvline(time_s, color="white" if dark else EVENT_COLOR, ls="--", lw=1.0, alpha=0.8)
        if with_text:
            ax.annotate(text, (time_s, 1.0), xycoords=("data", "axes fraction"),
                        xytext=(3, -3), textcoords="offset points", va="top", fontsize=8,
                        color=EVENT_COLOR)


def _write_info(ax, fs, t, spectrum: an.Spectrum):
    ax.axis("off")
    lines = [f"sampling {fs:g} Hz", f"record {t[-1] - t[0]:.3g} s",
             "magnitude: whole record,", f"  Hann, {spectrum.resolution_hz:.3g} Hz bins",
             "levels: a sine of amplitude A", "  shows 20 log10(A) dB"]
    ax.text(0.02, 0.95, "\n".join(lines), va="top", ha="left", fontsize=9, family="monospace",
            transform=ax.transAxes)
