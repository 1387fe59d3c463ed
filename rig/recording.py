"""Rerun recording helpers shared by all rigs.

Every recording is written to a file (``rr.RecordingStream.save``); nothing opens a network
port. Long series go in one ``send_columns`` call (docs/engine_notes.md section 9: far faster
than per-sample logging). Spectrograms are ``DepthImage`` s (colormapped, value in dB on hover)
with the frequency axis upward; 2D views draw no ticks, so the axis ranges are written next to
them.
"""
from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

TIMELINE = "time"

PALETTE = [(31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40),
           (148, 103, 189), (140, 86, 75), (227, 119, 194), (127, 127, 127)]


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
               timeline: str = TIMELINE) -> None:
    """Log one or several scalar series sharing a time axis.

    ``values`` is (N,) or (N, k); ``names`` gives the k legend entries.
    """
    y = np.asarray(values, dtype=float)
    y2 = y.reshape(len(y), -1)
    names = [names] if isinstance(names, str) else list(names)
    if len(names) != y2.shape[1]:
        raise ValueError(f"{entity}: {y2.shape[1]} series but {len(names)} names")
    colors = list(colors) if colors is not None else PALETTE[: len(names)]
    rec.log(entity, rr.SeriesLines(names=names, colors=colors), static=True)
    rec.send_columns(entity, indexes=[rr.TimeColumn(timeline, duration=np.asarray(time_s, float))],
                     columns=rr.Scalars.columns(scalars=y2 if y2.shape[1] > 1 else y2[:, 0]))


def log_spectrogram(rec: rr.RecordingStream, entity: str, times_s: np.ndarray,
                    freqs_hz: np.ndarray, level_db: np.ndarray, floor_db: float | None = None) -> None:
    """Log a spectrogram (``level_db`` of shape (len(freqs), len(times))) as a static image.

    Low frequencies are at the bottom of the image; a text entity ``<entity>/axes`` states
    the time and frequency ranges (2D views draw no ticks).
    """
    img = _resample(np.asarray(level_db, dtype=np.float32)[::-1, :], IMAGE_SHAPE)
    hi = float(np.nanmax(img)) if img.size else 0.0
    lo = floor_db if floor_db is not None else hi - 80.0
    img = np.nan_to_num(np.clip(img, lo, hi), nan=lo)
    rec.log(entity, rr.DepthImage(img, meter=1.0, colormap="inferno", depth_range=(lo, hi)),
            static=True)
    text = (f"x: time {times_s[0]:.3g} to {times_s[-1]:.3g} s ({len(times_s)} windows); "
            f"y: frequency {freqs_hz[0]:.4g} (bottom) to {freqs_hz[-1]:.4g} Hz (top); "
            f"colour: level {lo:.0f} to {hi:.0f} dB (hover shows the value)")
    rec.log(f"{entity}/axes", rr.TextDocument(text), static=True)


IMAGE_SHAPE = (300, 600)  # rows, columns: a spectrogram image of readable aspect in any view


def _resample(img: np.ndarray, shape) -> np.ndarray:
    """Nearest-neighbour resampling to ``shape`` (cells stay sharp, values unchanged)."""
    rows = (np.arange(shape[0]) * img.shape[0] // shape[0]).clip(0, img.shape[0] - 1)
    cols = (np.arange(shape[1]) * img.shape[1] // shape[1]).clip(0, img.shape[1] - 1)
    return img[np.ix_(rows, cols)]


def log_spectrum(rec: rr.RecordingStream, entity: str, freqs_hz: np.ndarray,
                 level_db: np.ndarray, color=(31, 119, 180)) -> None:
    """Log a magnitude spectrum in dB as a static bar chart over frequency."""
    rec.log(entity, rr.BarChart(np.asarray(level_db, dtype=np.float32), color=color,
                                abscissa=np.asarray(freqs_hz, dtype=np.float32)), static=True)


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


def log_run_signals(run, rec: rr.RecordingStream) -> None:
    """The plain recording of a :class:`rig.run.Run`: every signal as its own series, the
    title and the parameters as documents (the views of a rig add more)."""
    for name, y in run.signals.items():
        log_series(rec, f"/signals/{name}", run.time_s, y, name)
    log_markdown(rec, "/summary", f"# {run.title}")
    log_markdown(rec, "/parameters", run.params.to_markdown())
