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
import re
from collections.abc import Sequence

import numpy as np
from matplotlib import rc_context
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from rig import signals as an

SIGNAL_COLOR = "#1f4e79"
OVERLAY_COLOR = "#d95f02"
SPECTRUM_COLOR = "#1f4e79"
EVENT_COLOR = "#2ca02c"
PHASE_COLOR = "#d62728"
COLORMAP = "inferno"


def new_figure(n_rows: int = 1, n_cols: int = 1, width: float = 5.0, height: float = 3.4,
               **subplots) -> tuple[Figure, np.ndarray]:
    """A figure with an (n_rows, n_cols) array of axes; ``width``/``height`` are the size of
    the whole figure in inches. It belongs to no pyplot state (no backend is chosen, notebooks
    keep theirs); save it with :func:`rig.output.save_figure`."""
    fig = Figure(figsize=(width, height))
    axes = fig.subplots(n_rows, n_cols, squeeze=False, **subplots)
    return fig, axes


_UNIT = re.compile(r"\[[^\]]+\]|\([^)]+\)")
_NUMBER = re.compile(r"^\$?[-\u2212+]?[\d.,]+([eE][-\u2212+]?\d+)?%?\$?$|^\$.*\d.*\$$")


def axes_without_units(fig: Figure) -> list[str]:
    """Every axis of a drawn ``fig`` that shows numbers (visible tick labels that are numbers)
    and whose label names no unit (``[unit]`` or ``(unit)``; ``[-]`` for a pure number), as
    ``"<axes title or label>: x axis 'label'"`` (empty: every axis says its unit). Colour
    bars are axes of their own: their label is checked the same way. Call it after the
    figure was drawn or saved (tick labels are made when it is drawn)."""
    out = []
    for ax in fig.axes:
        if not ax.get_visible() or not ax.axison:
            continue
        name = ax.get_title(loc="left") or ax.get_title() or ax.get_ylabel() or ax.get_xlabel() or "an axes"
        for which in ("x", "y", "z"):
            axis = getattr(ax, f"{which}axis", None)
            if axis is None or not axis.get_visible():
                continue
            ticks = [t.get_text() for t in axis.get_ticklabels() if t.get_visible() and t.get_text()]
            if not any(_NUMBER.match(t.strip()) for t in ticks):
                continue
            label = axis.get_label().get_text()
            if not _UNIT.search(label):
                out.append(f"{name}: {which} axis {label!r} shows numbers without a unit")
    return out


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


#: The paper figure's layout in inches (fixed: one drawing pass, no layout engine): the figure,
#: its margins and gaps, and the widths of the spectrogram, magnitude and colour-bar columns.
PAPER_SIZE = (14.0, 10.0)
_LEFT, _RIGHT, _TOP, _BOTTOM = 0.95, 0.95, 0.8, 0.6
_GAP_X, _GAP_BAR, _BAR = 0.95, 0.15, 0.18
_GAP_TIME, _GAP_ROW = 0.45, 0.75
_RATIO_W, _RATIO_H = (4.2, 1.3), (1.0, 1.35, 1.35)


def _paper_axes(fig: Figure) -> tuple:
    """The rectangles (figure fractions) of the paper figure: the time history, the info
    panel, and per band the spectrogram, the magnitude panel and the colour bar."""
    w, h = PAPER_SIZE
    free_w = w - _LEFT - _GAP_X - _GAP_BAR - _BAR - _RIGHT
    w1, w2 = (free_w * r / sum(_RATIO_W) for r in _RATIO_W)
    free_h = h - _TOP - _GAP_TIME - _GAP_ROW - _BOTTOM
    h0, h1, h2 = (free_h * r / sum(_RATIO_H) for r in _RATIO_H)
    x_mag, x_bar = _LEFT + w1 + _GAP_X, _LEFT + w1 + _GAP_X + w2 + _GAP_BAR
    y0 = h - _TOP - h0
    y1 = y0 - _GAP_TIME - h1
    y2 = y1 - _GAP_ROW - h2
    # titles at a fixed height over their axes (no tick labels on top here): placed freely,
    # matplotlib lays out every axis's ticks once more per title when it draws
    with rc_context({"axes.titley": 1.0}):
        box = lambda x, y, bw, bh: fig.add_axes((x / w, y / h, bw / w, bh / h))  # noqa: E731
        time = box(_LEFT, y0, w1, h0)
        info = (x_mag / w, (y0 + h0) / h)   # the info text's corner: no axes of its own
        bands = [(box(_LEFT, y, w1, hh), box(x_mag, y, w2, hh), box(x_bar, y, _BAR, hh))
                 for y, hh in ((y1, h1), (y2, h2))]
    for ax in [time] + [a for band in bands for a in band[:2]]:   # few ticks: each costs ~3 ms to lay out
        ax.xaxis.set_major_locator(MaxNLocator(6 if ax.get_position().width > 0.3 else 3))
        ax.yaxis.set_major_locator(MaxNLocator(4 if ax is time else 2))
    return time, info, bands


def paper_figure(t, y, label: str, unit: str, title: str, high_hz: float = 1000.0,
                 low_hz: float = 50.0, events: Sequence[tuple[float, str]] | None = None,
                 overlay: tuple | None = None, dynamic_range_db: float = 80.0,
                 spectra: an.PaperSpectra | None = None, phases: tuple | None = None,
                 marks_hz: Sequence[tuple[float, str]] = (),
                 tracks: Sequence[tuple[float, float, float]] = ()) -> Figure:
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
        recorded elsewhere); computed here if omitted. Its ``analysed_from_s`` (the window of
        the magnitude spectra) is marked in the time history and the spectrograms.
    phases : (intervals, text), optional
        (start, end) times in s (e.g. where the block sticks), as a strip along the bottom of
        the time history.
    marks_hz : sequence of (frequency_hz, text)
        Frequencies marked in the band they fall in (e.g. the measured fundamental).
    tracks : sequence of (t_start_s, t_end_s, frequency_hz)
        Measured frequencies over time spans (e.g. the plateaus of a belt sweep), drawn over
        the low band's spectrogram.

    Returns
    -------
    matplotlib.figure.Figure
        Laid out with fixed margins (drawn once when saved).
    """
    t, y = an.validate_signal(t, y)
    fs = an.sampling_rate(t)
    if spectra is None:
        spectra = an.paper_spectra(t, y, high_hz, low_hz)
    high, low, spectrum = spectra.high, spectra.low, spectra.spectrum
    high_hz, low_hz = spectra.high_hz, spectra.low_hz
    events = list(events or ())
    if spectra.analysed_from_s > 0:
        events.append((float(t[0]) + spectra.analysed_from_s, "spectra from here"))

    fig = Figure(figsize=PAPER_SIZE)
    ax_time, ax_info, bands = _paper_axes(fig)   # ax_info: where the info text goes
    _plot_time_history(ax_time, t, y, label, unit, overlay, phases)

    db_unit = f"dB re 1 {unit}"
    for row, ((ax_spec, ax_mag, ax_bar), spec, band, letters) in enumerate(
            [(bands[0], high, high_hz, "ab"), (bands[1], low, low_hz, "cd")], 1):
        image = _plot_spectrogram(ax_spec, spec, band, dynamic_range_db)   # limits set, not shared: a saved
        ax_spec.set_xlim(t[0], t[-1])                                      # figure needs no shared zoom, and
        ax_mag.set_ylim(0, band)                                           # shared axes cost a layout each
        bar = fig.colorbar(image, cax=ax_bar, ticks=MaxNLocator(2))
        bar.set_label(f"spectrogram level [{db_unit}]")
        _plot_magnitude(ax_mag, spectrum, band, db_unit, 2.0 * dynamic_range_db)
        ax_spec.set_title(f"({letters[0]}) spectrogram 0-{band:g} Hz "
                          f"(Hann {spec.window_s:g} s, {spec.resolution_hz:g} Hz bins)",
                          loc="left", fontsize=10, y=1.0)   # a fixed y: no search for the ticks' extent
        ax_mag.set_title(f"({letters[1]}) magnitude 0-{band:g} Hz", loc="left", fontsize=10, y=1.0)
        if row == 1:   # the time axis is labelled once, under the low band
            ax_spec.tick_params(labelbottom=False)
        else:
            ax_spec.set_xlabel("time [s]")
        _mark_events(ax_spec, events, with_text=False, dark=True)
        lower = low_hz if row == 1 else 0.0
        for f, text in marks_hz:
            if lower < f <= band and (row == 2 or f > low_hz):
                _mark_frequency(ax_spec, ax_mag, f, text)
        if row == 2 and tracks:
            a, b, f = np.asarray(tracks, float).reshape(-1, 3).T
            ax_spec.hlines(f, a, b, colors="#4dd9ff", lw=2.0, label="measured plateaus")
            ax_spec.annotate("cyan: the measured plateaus", (1.0, 1.0), xycoords="axes fraction", xytext=(0, 3),
                             textcoords="offset points", ha="right", va="bottom", fontsize=8, color="#1f8fb5")
    _mark_events(ax_time, events, with_text=True, dark=False)
    ax_time.set_xlim(t[0], t[-1])
    ax_time.tick_params(labelbottom=False)

    _write_info(fig, ax_info, fs, t, spectrum, spectra.analysed_from_s)
    fig.suptitle(title, fontsize=13)
    return fig


def _plot_time_history(ax, t, y, label, unit, overlay, phases=None):
    td, yd = decimate_for_plot(t, y, 2000)   # 4000 points: more than the axis has pixels
    ax.plot(td, yd, color=SIGNAL_COLOR, lw=0.7, label=label)
    ax.set_ylabel(f"{label} [{unit}]", color=SIGNAL_COLOR)
    ax.grid(True, alpha=0.3)
    ax.set_title("time history", loc="left", fontsize=10, y=1.0)
    if phases is not None:   # a strip along the bottom, one bar per phase, named above the axes
        intervals, text = phases
        spans = [(a, b - a) for a, b in np.asarray(intervals, float).reshape(-1, 2)]
        ax.broken_barh(spans, (0.0, 0.07), transform=ax.get_xaxis_transform(), color=PHASE_COLOR, alpha=0.75,
                       lw=0)
        ax.annotate(f"bottom strip: {text}", (0.5, 1.0), xycoords="axes fraction", xytext=(0, 3),
                    textcoords="offset points", ha="center", va="bottom", fontsize=8, color=PHASE_COLOR)
    if overlay is not None:
        t2, y2, label2, unit2 = overlay
        if np.ptp(y2) <= 1e-3 * max(abs(np.mean(y2)), 1e-12):   # constant: a number, not an axis of its own
            ax.annotate(f"{label2} {np.mean(y2):.4g} {unit2} (constant)", (1.0, 1.0), xycoords="axes fraction",
                        xytext=(0, 3), textcoords="offset points", ha="right", va="bottom", fontsize=8,
                        color=OVERLAY_COLOR)
            return
        t2, y2 = decimate_for_plot(t2, y2, 2000)
        twin = ax.twinx()
        twin.plot(t2, y2, color=OVERLAY_COLOR, lw=1.0, alpha=0.9)
        twin.set_ylabel(f"{label2} [{unit2}]", color=OVERLAY_COLOR)
        twin.tick_params(axis="y", colors=OVERLAY_COLOR)
        twin.yaxis.set_major_locator(MaxNLocator(4))


def _plot_spectrogram(ax, spec: an.Spectrogram, band, dynamic_range_db):
    """The spectrogram as an image of colours computed here (matplotlib then resamples
    bytes, not a masked array: half the drawing time); returns the mappable for its colour
    bar."""
    import matplotlib as mpl

    step = spec.times_s[1] - spec.times_s[0] if len(spec.times_s) > 1 else spec.window_s
    df = spec.resolution_hz
    extent = [spec.times_s[0] - step / 2, spec.times_s[-1] + step / 2,
              spec.freqs_hz[0] - df / 2, spec.freqs_hz[-1] + df / 2]
    top = float(np.max(spec.level_db))
    scale = mpl.cm.ScalarMappable(mpl.colors.Normalize(top - dynamic_range_db, top), mpl.colormaps[COLORMAP])
    ax.imshow(scale.to_rgba(spec.level_db, bytes=True), origin="lower", aspect="auto", extent=extent,
              interpolation="nearest")
    ax.set_ylim(0, band)
    ax.set_ylabel("frequency [Hz]")
    return scale


def _plot_magnitude(ax, spectrum: an.Spectrum, band, db_unit, span_db):
    keep = spectrum.freqs_hz <= band
    f, level = decimate_for_plot(spectrum.freqs_hz[keep], spectrum.level_db[keep], 1200,
                                 envelope="max")
    ax.plot(level, f, color=SPECTRUM_COLOR, lw=0.6)
    ax.set_xlabel(f"magnitude [{db_unit}]")
    ax.set_ylabel("frequency [Hz]")
    ax.grid(True, alpha=0.3)
    finite = level[np.isfinite(level)]
    top = float(np.max(finite))
    ax.set_xlim(max(float(np.min(finite)), top - span_db) - 5.0, top + 5.0)


def _mark_frequency(ax_spec, ax_mag, f_hz: float, text: str) -> None:
    """A measured frequency: a dotted line across the spectrogram, a line and its text in the
    magnitude panel."""
    ax_spec.axhline(f_hz, color="white", ls=":", lw=1.0, alpha=0.8)
    ax_mag.axhline(f_hz, color=EVENT_COLOR, ls="--", lw=1.0)
    ax_mag.annotate(text, (0.0, f_hz), xycoords=("axes fraction", "data"), xytext=(3, 3),
                    textcoords="offset points", ha="left", va="bottom", fontsize=8, color=EVENT_COLOR)


def _mark_events(ax, events, with_text, dark):
    for time_s, text in events or ():
        ax.axvline(time_s, color="white" if dark else EVENT_COLOR, ls="--", lw=1.0, alpha=0.8)
        if with_text:
            ax.annotate(text, (time_s, 1.0), xycoords=("data", "axes fraction"),
                        xytext=(3, -3), textcoords="offset points", va="top", fontsize=8,
                        color=EVENT_COLOR)


def _write_info(fig, at, fs, t, spectrum: an.Spectrum, analysed_from_s: float = 0.0):
    window = f"from {t[0] + analysed_from_s:.3g} s on" if analysed_from_s > 0 else "whole record"
    lines = [f"sampling {fs:g} Hz", f"record {t[-1] - t[0]:.3g} s",
             f"magnitude: {window},", f"  Hann, {spectrum.resolution_hz:.3g} Hz bins",
             "levels: a sine of amplitude A", "  shows 20 log10(A) dB"]
    fig.text(at[0], at[1], "\n".join(lines), va="top", ha="left", fontsize=9)   # the one font: no second face to load
