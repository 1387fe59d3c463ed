"""Rerun recording helpers shared by all rigs: files, series, events, charts, animation frames.

A recording is written to a file (:func:`open_recording`); :mod:`rig.viewer` sends it to a
viewer as well. Long series go in one ``send_columns`` call (docs/engine_notes.md section 9:
far faster than per-sample logging).

Rerun 0.41 plots series only over the active timeline (a time-series view cannot have a
frequency or a parameter axis) and its 2D views draw no axes. Everything that is not "a
quantity over time" is therefore a :class:`Chart`: a 2D view whose data are mapped onto a
canvas with a frame, ticks, tick labels, axis titles, a legend and, for images, a colour bar
with its unit -- drawn as line strips and labelled points. A spectrogram is a colour-mapped
image placed on such a chart in seconds and hertz, with the time cursor drawn on it; the
spectrum at the cursor is a line over frequency that changes with the cursor.
"""
from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

TIMELINE = "time"

PALETTE = [(31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40),
           (148, 103, 189), (140, 86, 75), (227, 119, 194), (127, 127, 127)]
STICK_COLOR = (230, 60, 60)
CURSOR_COLOR = (255, 190, 90)
AXIS_COLOR = (170, 170, 170)
TEXT_COLOR = (235, 235, 235)
GRID_COLOR = (80, 80, 80, 140)
FRAME_RATE = 50.0   # animation frames per second of simulated time (keeps files small) ...
MAX_FRAMES = 5000   # ... and at most this many for a long run


def open_recording(path: str | os.PathLike, blueprint: rrb.Blueprint | None = None,
                   application_id: str = "friction-rig") -> rr.RecordingStream:
    """A recording stream that writes to ``path`` (a file sink only)."""
    rec = rr.RecordingStream(application_id, send_properties=False)
    rec.save(str(path), default_blueprint=blueprint)
    return rec


def close_recording(rec: rr.RecordingStream) -> None:
    """Flush and close the file behind ``rec``."""
    rec.flush()
    rec.disconnect()


def log_series(rec: rr.RecordingStream, entity: str, time_s: np.ndarray, values: np.ndarray,
               names: Sequence[str] | str, colors: Sequence | None = None,
               timeline: str = TIMELINE, widths: Sequence[float] | None = None) -> None:
    """Log one or several scalar series sharing a time axis.

    ``values`` is (N,) or (N, k); ``names`` gives the k legend entries. NaN leaves a gap.
    """
    y = np.asarray(values, dtype=float)
    y2 = y.reshape(len(y), -1)
    names = [names] if isinstance(names, str) else list(names)
    if len(names) != y2.shape[1]:
        raise ValueError(f"{entity}: {y2.shape[1]} series but {len(names)} names")
    colors = list(colors) if colors is not None else PALETTE[: len(names)]
    rec.log(entity, rr.SeriesLines(names=names, colors=colors, widths=widths), static=True)
    rec.send_columns(entity, indexes=[rr.TimeColumn(timeline, duration=np.asarray(time_s, float))],
                     columns=rr.Scalars.columns(scalars=y2 if y2.shape[1] > 1 else y2[:, 0]))


def log_markdown(rec: rr.RecordingStream, entity: str, markdown: str) -> None:
    """Log a static markdown document (parameters, findings, notes)."""
    rec.log(entity, rr.TextDocument(markdown, media_type=rr.MediaType.MARKDOWN), static=True)


def log_events(rec: rr.RecordingStream, entity: str, times_s: Sequence[float],
               messages: Sequence[str], level: str = "INFO") -> None:
    """Log text events (stick/slip transitions, contact loss, ...) at their times."""
    for t, msg in zip(times_s, messages):
        rec.set_time(TIMELINE, duration=float(t))
        rec.log(entity, rr.TextLog(msg, level=level))
    rec.reset_time()


MAX_EVENTS = 200  # per kind: a text-log view of thousands of rows helps nobody


def phase_mask(time_s: np.ndarray, intervals: np.ndarray) -> np.ndarray:
    """True where ``time_s`` lies in one of the (start, end) ``intervals`` (s)."""
    mask = np.zeros(len(time_s), bool)
    for a, b in np.asarray(intervals, float).reshape(-1, 2):
        mask[np.searchsorted(time_s, a):np.searchsorted(time_s, b, side="right")] = True
    return mask


def log_phases(rec: rr.RecordingStream, entity: str, time_s: np.ndarray, stuck: np.ndarray,
               what: tuple[str, str] = ("stick", "slip")) -> None:
    """Stick and slip phases as events: ``"<stick> begins"`` where ``stuck`` turns True and
    ``"<slip> begins"`` where it turns False (the first :data:`MAX_EVENTS` of each); both are
    routine, logged at INFO (WARN is kept for what needs the reader's attention)."""
    change = np.flatnonzero(np.diff(np.asarray(stuck, int))) + 1
    begins = change[stuck[change]][:MAX_EVENTS]
    ends = change[~stuck[change]][:MAX_EVENTS]
    log_events(rec, entity, time_s[begins], [f"{what[0]} begins"] * len(begins), level="INFO")
    log_events(rec, entity, time_s[ends], [f"{what[1]} begins"] * len(ends), level="INFO")


def band(values: np.ndarray, flags: np.ndarray) -> np.ndarray:
    """``values`` where ``flags`` holds, NaN elsewhere: a series that draws only during a phase
    (a thick coloured band along a curve, e.g. the stick phases on the belt speed)."""
    return np.where(flags, values, np.nan)


def log_band(rec: rr.RecordingStream, entity: str, time_s: np.ndarray, values: np.ndarray, flags: np.ndarray,
             name: str, color=STICK_COLOR, width: float = 5.0, max_rate_hz: float = 500.0) -> None:
    """:func:`band` as a thick series, thinned to about ``max_rate_hz`` samples per second
    but keeping the first and last sample of every phase (none is lost, each keeps its ends)."""
    t, flags = np.asarray(time_s, float), np.asarray(flags, bool)
    step = max(1, int(round(1.0 / (max_rate_hz * (t[1] - t[0]))))) if len(t) > 1 else 1
    edges = np.flatnonzero(np.diff(flags.astype(int))) + 1
    keep = np.unique(np.concatenate([np.arange(0, len(t), step), edges, edges - 1, [len(t) - 1]]))
    log_series(rec, entity, t[keep], band(np.asarray(values, float), flags)[keep], name, [color], widths=[width])


def log_run_signals(run, rec: rr.RecordingStream) -> None:
    """The plain recording of a :class:`rig.run.Run`: every signal as its own series, the
    title and the parameters as documents (the views of a rig add more)."""
    for name, y in run.signals.items():
        log_series(rec, f"/signals/{name}", run.time_s, y, name)
    log_markdown(rec, "/summary", f"# {run.title}")
    log_markdown(rec, "/parameters", run.params.to_markdown())


# --- animation frames ------------------------------------------------------------------------

def frame_indices(time_s: np.ndarray, rate_hz: float = FRAME_RATE, max_frames: int = MAX_FRAMES) -> np.ndarray:
    """Indices of the samples drawn as animation frames: about ``rate_hz`` per simulated
    second (every sample if the run is sampled slower), at most about ``max_frames``, the
    last sample always included."""
    t = np.asarray(time_s, float)
    if len(t) < 2:
        return np.arange(len(t))
    step = max(1, int(round(1.0 / (rate_hz * (t[1] - t[0])))), int(np.ceil(len(t) / max_frames)))
    idx = np.arange(0, len(t), step)
    return idx if idx[-1] == len(t) - 1 else np.append(idx, len(t) - 1)


def time_column(time_s: np.ndarray) -> list:
    """The index of ``send_columns`` on the time line."""
    return [rr.TimeColumn(TIMELINE, duration=np.asarray(time_s, float))]


def send_strips(rec: rr.RecordingStream, entity: str, time_s: np.ndarray, strips: np.ndarray,
                **static) -> None:
    """Line strips that move: ``strips`` of shape (T, n, P, 2) -- at each of the T times, n
    strips of P points -- or (T, P, 2) for one strip. ``static`` (colors, radii, labels) is
    logged once."""
    s = np.asarray(strips, np.float32)
    if s.ndim == 3:
        s = s[:, None]
    if static:
        rec.log(entity, rr.LineStrips2D.from_fields(**static), static=True)
    T, n = s.shape[:2]
    cols = rr.LineStrips2D.columns(strips=s.reshape(T * n, *s.shape[2:]))
    rec.send_columns(entity, indexes=time_column(time_s), columns=cols.partition([n] * T) if n > 1 else cols)


def send_marks(rec: rr.RecordingStream, entity: str, time_s: np.ndarray, x_range, y_range, spacing: float,
               travel: np.ndarray, **static) -> None:
    """Marks on a moving surface (a belt): short strokes from ``y_range[0]`` to ``y_range[1]``
    every ``spacing`` across ``x_range``, drawn once and shifted by ``travel`` (the surface's
    displacement at each of the times) modulo the spacing -- the same picture as moving each
    mark, for three numbers a frame."""
    lo, hi = x_range
    xs = np.arange(lo, hi - spacing + 1e-12, spacing)
    rec.log(entity, rr.LineStrips2D([[[x, y_range[0]], [x + 0.25 * spacing, y_range[1]]] for x in xs], **static),
            static=True)
    send_translation(rec, entity, time_s, np.column_stack([np.mod(travel, spacing), np.zeros(len(time_s))]))


def send_translation(rec: rr.RecordingStream, entity: str, time_s: np.ndarray, xy: np.ndarray) -> None:
    """Move ``entity`` (and its children) to the (T, 2) positions ``xy`` over time."""
    xy = np.asarray(xy, float)
    rec.send_columns(entity, indexes=time_column(time_s),
                     columns=rr.Transform3D.columns(translation=np.column_stack([xy, np.zeros(len(xy))])))


def send_rotation(rec: rr.RecordingStream, entity: str, time_s: np.ndarray, angle_rad: np.ndarray) -> None:
    """Turn ``entity`` by ``angle_rad`` about the view's normal over time (in a 2D view with
    y down, a positive angle turns clockwise on screen)."""
    half = 0.5 * np.asarray(angle_rad, float)
    zero = np.zeros_like(half)
    quat = np.column_stack([zero, zero, np.sin(half), np.cos(half)]).astype(np.float32)
    rec.send_columns(entity, indexes=time_column(time_s), columns=rr.Transform3D.columns(quaternion=quat))


def series_view(origin: str, name: str, t_range: Sequence[float] | None = None) -> rrb.TimeSeriesView:
    """A time-series view that opens on the whole run (Rerun would show a window around
    the time cursor of a long run); with ``t_range`` (s), on that range and a little more, so
    that the last time label is not cut at the right edge."""
    if t_range is None:
        whole = rr.TimeRange(start=rr.TimeRangeBoundary.infinite(), end=rr.TimeRangeBoundary.infinite())
    else:
        t0, t1 = (float(v) for v in t_range)
        pad = 0.04 * (t1 - t0)
        whole = rr.TimeRange(start=rr.TimeRangeBoundary.absolute(seconds=t0 - pad / 4),
                             end=rr.TimeRangeBoundary.absolute(seconds=t1 + pad))
    return rrb.TimeSeriesView(origin=origin, name=name, axis_x=rrb.archetypes.TimeAxis(view_range=whole))


def mechanism_view(origin: str, name: str, x_range: Sequence[float], y_range: Sequence[float]) -> rrb.Spatial2DView:
    """A 2D view of an animated mechanism drawn in its own units, showing ``x_range`` by
    ``y_range`` (y down, as Rerun's 2D views have it)."""
    return rrb.Spatial2DView(origin=origin, name=name,
                             visual_bounds=rrb.VisualBounds2D(x_range=list(x_range), y_range=list(y_range)))


def rgba(color, alpha: int = 255) -> np.ndarray:
    """An RGBA byte colour (components for ``send_columns`` colour columns)."""
    c = tuple(color)
    return np.array(c if len(c) == 4 else (*c, alpha), np.uint8)


# --- charts ----------------------------------------------------------------------------------

def nice_ticks(lo: float, hi: float, count: int = 5, log: bool = False) -> np.ndarray:
    """Round tick values between ``lo`` and ``hi``: about ``count`` of them on a 1-2-2.5-5
    sequence, or the decades (and 2, 5 between them where few) on a log axis.

    >>> nice_ticks(0.0, 20.0).tolist()
    [0.0, 5.0, 10.0, 15.0, 20.0]
    >>> nice_ticks(0.01, 10.0, log=True).tolist()
    [0.01, 0.1, 1.0, 10.0]
    """
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi <= lo:
        return np.array([lo])
    if log:
        decades = 10.0 ** np.arange(math.ceil(math.log10(lo) - 1e-9), math.floor(math.log10(hi) + 1e-9) + 1)
        if len(decades) >= 3:
            return decades
        more = np.sort(np.concatenate([d * np.array([1.0, 2.0, 5.0]) for d in 10.0 ** np.arange(
            math.floor(math.log10(lo)), math.ceil(math.log10(hi)) + 1)]))
        return more[(more >= lo * (1 - 1e-9)) & (more <= hi * (1 + 1e-9))]
    raw = (hi - lo) / count
    mag = 10.0 ** math.floor(math.log10(raw))
    step = next(s * mag for s in (1.0, 2.0, 2.5, 5.0, 10.0) if s * mag >= raw * (1 - 1e-9))
    first = math.ceil(lo / step - 1e-9) * step
    ticks = np.arange(first, hi + 1e-9 * (hi - lo), step)
    return np.where(np.abs(ticks) < 1e-12 * step, 0.0, ticks)


def tick_label(v: float) -> str:
    """A tick value as short text (``0.5``, ``200``, ``1e-05``)."""
    return f"{v:.4g}" if v != 0 else "0"


LABEL_DROP = 9.0  # Rerun draws a point's label below the point: anchors sit this much higher
CHAR_WIDTH = 9.0  # a label character's width in canvas units, generous: labels keep their pixel
                  # size however large the view shows the canvas, so texts are placed by it


@dataclass(frozen=True)
class Chart:
    """A plot in a Rerun 2D view: data (x, y) mapped onto a ``width`` x ``height`` canvas,
    with a frame, ticks, tick labels, axis titles (y title above the axis), an optional
    legend and colour bar. The canvas is in units of about a screen pixel where the view has
    its intended size; labels keep their size when the view is zoomed.

    Log entities under one root: :meth:`log_axes` draws the frame at the root, the rest goes
    into children (``<root>/<name>``); :meth:`view` is the blueprint view that shows it.
    """

    x_range: tuple
    y_range: tuple
    x_label: str
    y_label: str
    width: float = 600.0
    height: float = 320.0
    log_x: bool = False
    log_y: bool = False
    colorbar: bool = False

    MARGIN = (72.0, 24.0, 40.0, 56.0)  # left, right, top, bottom
    COLORBAR = 100.0                   # extra room on the right for the colour bar

    def _frac(self, v, rng, log: bool) -> np.ndarray:
        v = np.asarray(v, float)
        lo, hi = (math.log10(rng[0]), math.log10(rng[1])) if log else rng
        if log:
            with np.errstate(divide="ignore", invalid="ignore"):
                v = np.log10(np.where(v > 0, v, np.nan))
        return (v - lo) / (hi - lo)

    def points(self, x, y) -> np.ndarray:
        """Canvas positions (N, 2) of the data points (x, y); y grows upward on screen."""
        cx, cy = np.broadcast_arrays(self._frac(x, self.x_range, self.log_x) * self.width,
                                     (1.0 - self._frac(y, self.y_range, self.log_y)) * self.height)
        return np.column_stack([cx.ravel(), cy.ravel()]).astype(np.float32)

    def bounds(self) -> rrb.VisualBounds2D:
        left, right, top, bottom = self.MARGIN
        right += self.COLORBAR if self.colorbar else 0.0
        return rrb.VisualBounds2D(x_range=[-left, self.width + right], y_range=[-top, self.height + bottom])

    def view(self, origin: str, name: str) -> rrb.Spatial2DView:
        """The 2D view of this chart, framed to its canvas and margins."""
        return rrb.Spatial2DView(origin=origin, name=name, visual_bounds=self.bounds())

    def log_axes(self, rec: rr.RecordingStream, root: str, grid: bool = True) -> None:
        """Frame, ticks, grid, tick labels and axis titles."""
        W, H = self.width, self.height
        rec.log(root, rr.LineStrips2D([[[0, 0], [W, 0], [W, H], [0, H], [0, 0]]], colors=[AXIS_COLOR],
                                      radii=[-0.75], draw_order=[30.0]), static=True)
        xt = nice_ticks(*self.x_range, count=max(3, int(W // 110)), log=self.log_x)
        yt = nice_ticks(*self.y_range, count=max(3, int(H // 60)), log=self.log_y)
        cx = self.points(xt, np.full(len(xt), self.y_range[0]))[:, 0]
        cy = self.points(np.full(len(yt), self.x_range[0]), yt)[:, 1]
        ticks = [[[x, H], [x, H + 6]] for x in cx] + [[[0, y], [-6, y]] for y in cy]
        rec.log(f"{root}/axes/ticks", rr.LineStrips2D(ticks, colors=[AXIS_COLOR], radii=[-0.75]), static=True)
        if grid:
            lines = [[[x, 0], [x, H]] for x in cx] + [[[0, y], [W, y]] for y in cy]
            rec.log(f"{root}/axes/grid", rr.LineStrips2D(lines, colors=[GRID_COLOR], radii=[-0.5],
                                                         draw_order=[-10.0]), static=True)
        xlab = [tick_label(v) for v in xt]
        ylab = [tick_label(v) for v in yt]
        pos = [[x, H + 8] for x in cx] + [[-14 - CHAR_WIDTH * len(s) / 2, y - LABEL_DROP] for s, y in zip(ylab, cy)]
        _log_labels(rec, f"{root}/axes/tick_labels", pos, xlab + ylab, AXIS_COLOR)
        _log_labels(rec, f"{root}/axes/titles",
                    [[W / 2, H + 30], [max(CHAR_WIDTH * len(self.y_label) / 2 - 60, -40), -34]],
                    [self.x_label, self.y_label], TEXT_COLOR)

    def log_line(self, rec: rr.RecordingStream, entity: str, x, y, color, width: float = 1.5,
                 label: str | None = None) -> None:
        """A static curve (NaN or points off a log axis break it)."""
        rec.log(entity, rr.LineStrips2D(_pieces(self.points(x, y)), colors=[color], radii=[-width / 2],
                                        labels=[label] if label else None, show_labels=False), static=True)

    def send_lines(self, rec: rr.RecordingStream, entity: str, time_s: np.ndarray, x, ys: np.ndarray,
                   color, width: float = 1.5) -> None:
        """A curve that changes over time: ``ys`` (T, n) over the fixed ``x`` (n), one per time."""
        ys = np.asarray(ys, float)
        strips = np.stack([self.points(x, row) for row in ys])
        send_strips(rec, entity, time_s, strips, colors=[color], radii=[-width / 2])

    def log_points(self, rec: rr.RecordingStream, entity: str, x, y, color, radius: float = 2.0) -> None:
        """Static markers of ``radius`` UI points."""
        p = self.points(x, y)
        rec.log(entity, rr.Points2D(p[np.isfinite(p).all(axis=1)], colors=[color], radii=[-radius]), static=True)

    def log_hline(self, rec: rr.RecordingStream, entity: str, y: float, color, label: str = "",
                  width: float = 1.0) -> None:
        """A horizontal line across the chart at ``y``."""
        self.log_line(rec, entity, np.array(self.x_range, float), np.array([y, y]), color, width, label)

    def send_cursor(self, rec: rr.RecordingStream, entity: str, time_s: np.ndarray, x=None) -> None:
        """A vertical line at ``x`` (default: the time itself) that follows the time cursor."""
        t = np.asarray(time_s, float)
        cx = self.points(t if x is None else x, np.zeros(len(t)))[:, 0]
        strips = np.stack([np.column_stack([cx, np.zeros_like(cx)]),
                           np.column_stack([cx, np.full_like(cx, self.height)])], axis=1)
        send_strips(rec, entity, t, strips, colors=[(255, 255, 255, 160)], radii=[-0.75], draw_order=[40.0])

    def log_image(self, rec: rr.RecordingStream, entity: str, values: np.ndarray, x_extent, y_extent,
                  colormap: str, value_range: tuple) -> None:
        """A colour-mapped image over the data rectangle ``x_extent`` x ``y_extent``;
        ``values[i, j]`` is the cell at the i-th y (from the bottom) and the j-th x."""
        img = np.nan_to_num(np.clip(np.asarray(values, np.float32), *value_range), nan=value_range[0])[::-1]
        (x0, y0), (x1, y1) = self.points([x_extent[0], x_extent[1]], [y_extent[0], y_extent[1]])
        rows, cols = img.shape
        rec.log(entity, rr.DepthImage(img, meter=1.0, colormap=colormap, depth_range=value_range), static=True)
        rec.log(entity, rr.Transform3D(translation=[x0, y1, 0.0], scale=[(x1 - x0) / cols, (y0 - y1) / rows, 1.0]),
                static=True)

    def log_colorbar(self, rec: rr.RecordingStream, root: str, colormap: str, value_range: tuple,
                     label: str) -> None:
        """A colour bar right of the frame, ticked in the image's values, titled ``label``."""
        lo, hi = value_range
        W, H = self.width, self.height
        bar = np.linspace(hi, lo, 256, dtype=np.float32)[:, None]
        rec.log(f"{root}/colorbar", rr.DepthImage(bar, meter=1.0, colormap=colormap, depth_range=value_range),
                static=True)
        rec.log(f"{root}/colorbar", rr.Transform3D(translation=[W + 16, 0.0, 0.0], scale=[14.0, H / 256, 1.0]),
                static=True)
        ticks = nice_ticks(lo, hi, count=max(3, int(H // 60)))
        labels = [tick_label(v) for v in ticks]
        pos = [[W + 38 + CHAR_WIDTH * len(s) / 2, (hi - v) / (hi - lo) * H - LABEL_DROP]
               for s, v in zip(labels, ticks)]
        _log_labels(rec, f"{root}/colorbar_labels", pos + [[W + 50, -34]], labels + [label], AXIS_COLOR)

    def log_legend(self, rec: rr.RecordingStream, entity: str, entries: Sequence[tuple[str, tuple]],
                   corner: str = "top right") -> None:
        """Labels in the colours of their curves, stacked in a corner inside the frame."""
        rows = []
        for i, (text, _) in enumerate(entries):
            half = 1.2 * CHAR_WIDTH * len(text) / 2 + 8
            x = self.width - half if "right" in corner else half
            y = 4 + 24 * i if "top" in corner else self.height - 26 - 24 * (len(entries) - 1 - i)
            rows.append([x, y])
        if rows:
            rec.log(entity, rr.Points2D(rows, radii=[0.01], colors=[c for _, c in entries],
                                        labels=[t for t, _ in entries], show_labels=True, draw_order=[50.0]),
                    static=True)


def _log_labels(rec, entity: str, positions, texts, color) -> None:
    rec.log(entity, rr.Points2D(np.asarray(positions, np.float32), radii=[0.01], colors=[color],
                                labels=list(texts), show_labels=True, draw_order=[50.0]), static=True)


def _pieces(points: np.ndarray) -> list[np.ndarray]:
    """The runs of finite points of a curve (a NaN breaks it)."""
    ok = np.isfinite(points).all(axis=1)
    edges = np.flatnonzero(np.diff(np.r_[0, ok.astype(int), 0]))
    return [points[a:b] for a, b in zip(edges[::2], edges[1::2]) if b - a >= 2]


def padded(lo: float, hi: float, pad: float = 0.05) -> tuple[float, float]:
    """The range ``[lo, hi]`` widened by ``pad`` of its span on each side (never empty)."""
    lo, hi = float(lo), float(hi)
    span = hi - lo if hi > lo else max(abs(hi), 1e-12)
    return lo - pad * span, hi + pad * span


# --- spectra -----------------------------------------------------------------------------------

COLORMAP = "inferno"
DYNAMIC_RANGE_DB = 80.0


def spectrogram_chart(t_range, f_max: float, width: float = 420.0, height: float = 220.0) -> Chart:
    """The chart of a spectrogram: time (s) across, frequency (Hz) up, a dB colour bar."""
    return Chart(tuple(t_range), (0.0, float(f_max)), "time [s]", "frequency [Hz]", width, height,
                 colorbar=True)


def log_spectrogram(rec: rr.RecordingStream, entity: str, times_s: np.ndarray, freqs_hz: np.ndarray,
                    level_db: np.ndarray, floor_db: float | None = None, *, unit: str = "1", t_range=None,
                    chart: Chart | None = None) -> Chart:
    """A spectrogram (``level_db`` of shape (len(freqs), len(times)), dB re 1 ``unit``) on a
    chart: time in s across, frequency in Hz up, a colour bar in dB re 1 ``unit`` spanning
    :data:`DYNAMIC_RANGE_DB` below the peak, and the time cursor drawn over it."""
    times_s, freqs_hz = np.asarray(times_s, float), np.asarray(freqs_hz, float)
    t_range = tuple(t_range) if t_range is not None else (0.0, float(times_s[-1]))
    f_max = float(freqs_hz[-1])
    c = chart or spectrogram_chart(t_range, f_max)
    level = np.asarray(level_db, float)
    hi = math.ceil(float(np.nanmax(level)) / 10.0) * 10.0 if level.size else 0.0
    lo = floor_db if floor_db is not None else hi - DYNAMIC_RANGE_DB
    dt = float(times_s[1] - times_s[0]) if len(times_s) > 1 else 1.0
    df = float(freqs_hz[1] - freqs_hz[0]) if len(freqs_hz) > 1 else 1.0
    c.log_axes(rec, entity, grid=False)
    c.log_image(rec, f"{entity}/image", level, (times_s[0] - dt / 2, times_s[-1] + dt / 2),
                (max(freqs_hz[0] - df / 2, 0.0), f_max), COLORMAP, (lo, hi))
    c.log_colorbar(rec, entity, COLORMAP, (lo, hi), f"dB re 1 {unit}")
    cursor_t = np.linspace(t_range[0], t_range[1], min(1001, max(2, len(times_s) * 2)))
    c.send_cursor(rec, f"{entity}/cursor", cursor_t)
    return c


def spectrum_range_db(*levels: np.ndarray, span_db: float = 2 * DYNAMIC_RANGE_DB) -> tuple[float, float]:
    """The level axis (dB) of spectra ``levels``: from below their floor (1st percentile) to
    10 dB above their peak, in whole tens, at most ``span_db`` tall."""
    finite = [np.asarray(v, float)[np.isfinite(v)] for v in levels]
    vals = np.concatenate([v.ravel() for v in finite]) if finite else np.zeros(1)
    hi = math.ceil(float(vals.max()) / 10.0) * 10.0 + 10.0
    lo = math.floor(float(np.percentile(vals, 1)) / 10.0) * 10.0 - 10.0
    return max(lo, hi - span_db), hi


def spectrum_chart(f_max: float, level_range: tuple = (-100.0, 0.0), unit: str = "1",
                   width: float = 360.0, height: float = 220.0) -> Chart:
    """The chart of a magnitude spectrum: frequency (Hz) across, level in dB re 1 ``unit`` up."""
    return Chart((0.0, float(f_max)), tuple(level_range), "frequency [Hz]", f"level [dB re 1 {unit}]",
                 width, height)


def log_spectrum(rec: rr.RecordingStream, entity: str, freqs_hz: np.ndarray, level_db: np.ndarray,
                 color=PALETTE[0], *, unit: str = "1", label: str = "whole record", cursor=None,
                 chart: Chart | None = None) -> Chart:
    """A magnitude spectrum (dB re 1 ``unit``) as a line over frequency in Hz, on a chart.

    ``cursor``: optional ``(times_s, freqs_hz, level_db)`` of a spectrogram (``level_db`` of
    shape (len(freqs), len(times))): the spectrum of the window at the time cursor is drawn
    over the whole-record one and follows the cursor.
    """
    f, level = np.asarray(freqs_hz, float), np.asarray(level_db, float)
    c = chart or spectrum_chart(f[-1], spectrum_range_db(level, *([cursor[2]] if cursor else [])), unit)
    lo = c.y_range[0]
    c.log_axes(rec, entity)
    entries = [(label, color)]
    c.log_line(rec, f"{entity}/record", f, np.maximum(level, lo), color, 1.5, label)
    if cursor is not None:
        times, fc, sg = (np.asarray(a, float) for a in cursor)
        c.send_lines(rec, f"{entity}/at_cursor", times, fc, np.maximum(sg.T, lo), CURSOR_COLOR, 1.5)
        entries.append(("at the cursor", CURSOR_COLOR))
    c.log_legend(rec, f"{entity}/legend", entries)
    return c
