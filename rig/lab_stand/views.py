"""How a lab-stand run is drawn and recorded (the rig's *view*).

``figure(run)`` (the paper's kind of figure of the observed signal), ``blueprint(run)`` and
``record(run, rec)`` (signals, spectrograms, spectra, the animated stand, the summary and the
parameters). The numbers come from :mod:`rig.lab_stand.measures`.
"""
from __future__ import annotations

import math

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from rig import recording as rec_
from rig import signals as an
from rig.figures import paper_figure
from rig.lab_stand.measures import CLEAN, OBSERVED, observed, settle_time, stick_threshold
from rig.lab_stand.rig import BLOCK_HALF, geometry
from rig.run import Run

ANIMATION_GAIN = 10.0  # motion drawn x10 about its mean, so that mm show on a 12 cm block


# --- the view: figure, blueprint, recording -------------------------------------------------

#: The paper's bands (Hz) of the spectrograms and spectra (Figs. 7-14): each at most the run's
#: Nyquist frequency (a run sampled below 2000 Hz shows what its samples hold).
HIGH_HZ, LOW_HZ = 1000.0, 50.0


def bands(run: Run) -> tuple[float, float]:
    """The high and low band of ``run``'s spectra (Hz): the paper's, cut at its Nyquist frequency."""
    nyquist = 0.5 * run.params["sample_rate"] if "sample_rate" in run.params else HIGH_HZ
    return min(HIGH_HZ, nyquist), min(LOW_HZ, nyquist)


def _observed_mm(run: Run):
    """The observed laser signal in mm, its label, and its spectra (as drawn and recorded):
    the magnitude spectrum on the window the measures read (:func:`settle_time` on)."""
    sig_name, label = OBSERVED[observed(run)]
    y_mm = 1e3 * run[sig_name]
    return y_mm, label, an.paper_spectra(run.time_s, y_mm, *bands(run), analysed_from_s=settle_time(run.duration_s))


def figure(run: Run):
    """The paper's kind of figure (Figs. 7-14) of the observed laser signal, belt speed
    overlaid, the stick phases shaded, the measured fundamental marked (where measured) and
    the spectra taken on the window the measures read."""
    y_mm, label, spectra = _observed_mm(run)
    t, m = run.time_s, run.measured
    block = observed(run) == "block"
    listed = [("observed_dominant_hz", "stick-slip (measured)" if block else "dominant (measured)")] + (
        [] if block else [("block_dominant_hz", "block's stick-slip")])
    marks = [(m[k], f"{what} {m[k]:.2f} Hz") for k, what in listed
             if isinstance(m.get(k), (int, float)) and math.isfinite(m[k])]
    tracks = [(a, b, f) for f, (a, b) in zip(m.get("sweep_plateaus_hz", []), m.get("sweep_plateau_spans_s", []))]
    return paper_figure(t, y_mm, label, "mm", run.title, spectra=spectra,
                        overlay=(t, 1e3 * run["belt_speed_m_s"], "belt speed", "mm/s"),
                        phases=(stick_intervals(run), "block sticks"), marks_hz=marks, tracks=tracks)


def stick_intervals(run: Run) -> np.ndarray:
    """The (start, end) times (s) the block sticks to the belt: |V_rel| below
    :func:`stick_threshold` for at least 2 ms (the phases :func:`measure` counts)."""
    return an.stick_phases(run.time_s, run["v_rel_m_s"], stick_threshold(run.params), min_duration_s=2e-3).intervals


def stuck(run: Run) -> np.ndarray:
    """Where the block sticks (:func:`stick_intervals`), as a mask on ``run.time_s``."""
    return rec_.phase_mask(run.time_s, stick_intervals(run))


#: What a live viewer shows while the stand is solved (rig.viewer.LiveStream): sensor ->
#: (title, its columns).
LIVE = {"block": ("block position [m]", ["x1", "y"]), "block_t": ("block velocity [m/s]", ["vx", "vy"]),
        "pendulum": ("pendulum angle [rad]", ["angle"]), "rotor_t": ("exciter rotor speed [rad/s]", ["omega"]),
        "pulley_t": ("pulley speed [rad/s]", ["omega"])}

#: Canvas sizes (about the pixels of their panels in a 1600 x 1000 window).
SPECTROGRAM = dict(width=270.0, height=220.0)
SPECTRUM = dict(width=250.0, height=220.0)


def _spectrum_views(run: Run) -> list:
    """The two spectrograms, each beside the spectrum at the time cursor."""
    t_range = (float(run.time_s[0]), float(run.time_s[-1]))
    views = []
    for band, f_max in zip(("high", "low"), bands(run)):
        views.append(rec_.spectrogram_chart(t_range, f_max, **SPECTROGRAM).view(
            f"/spectrogram/{band}", f"spectrogram 0-{f_max:g} Hz (dB re 1 mm)"))
        views.append(rec_.spectrum_chart(f_max, **SPECTRUM).view(
            f"/spectrum/{band}", f"spectrum 0-{f_max:g} Hz (dB re 1 mm)"))
    return views


def mechanism_view(run: Run, root: str = "/stand", name: str = "") -> rrb.Spatial2DView:
    """The 2D view of the stand drawn by :func:`mechanism` under ``root``."""
    top = geometry(run.params).pivot[1] + 0.03
    return rec_.mechanism_view(root, name or f"stand, side view (motion x{ANIMATION_GAIN:g} about its mean; "
                               "block red while it sticks)", (-0.14, 0.11), (-top, BLOCK_HALF[1] + 0.03))


#: The time series of a comparison (rig.compare): key, title, signal, scale.
COMPARE = [("block_x1", "block x1 [mm]", "block_x_m", 1e3), ("pendulum_arm", "pendulum arm [mm]", "arm_x_m", 1e3),
           ("block_speed", "block speed [mm/s]", "block_vx_m_s", 1e3),
           ("normal_force", "normal force [N]", "normal_force_N", 1.0),
           ("friction_force", "friction force [N]", "friction_force_N", 1.0)]


def spectrum(run: Run):
    """For a comparison: the magnitude spectrum (0-1000 Hz, 1 s segments averaged, as
    :func:`measure` reads the lines) of the noise-free signal behind the observed laser,
    whose noise would hide the exciter's lines: ``(freqs_hz, level_db, unit, what)``."""
    sig_name, label = OBSERVED[observed(run)]
    t = run.time_s
    spec = an.magnitude_spectrum_db(t, 1e3 * run[CLEAN[sig_name]], f_max=bands(run)[0],
                                    segment_s=min(1.0, (t[-1] - t[0]) / 4))
    return spec.freqs_hz, spec.level_db, "mm", f"{label} (noise-free), 1 s segments"


def blueprint(run: Run) -> rrb.Blueprint:
    """The layout the recording opens in: displacements, forces and speeds (stick phases as a
    red band) beside the animated stand and the summary (the parameters and the stick/slip
    events in tabs behind it), then both spectrograms with the spectrum at the time cursor."""
    span = (float(run.time_s[0]), float(run.time_s[-1]))
    signals = rrb.Vertical(
        rec_.series_view("/signals/displacement", "displacements (mm)", span),
        rrb.Horizontal(rec_.series_view("/signals/force", "contact forces (N)", span),
                       rec_.series_view("/signals/speed", "speeds (mm/s); red band: block stuck", span)))
    side = rrb.Vertical(
        mechanism_view(run),
        rrb.Tabs(rrb.TextDocumentView(origin="/summary", name="summary"),
                 rrb.TextDocumentView(origin="/parameters", name="parameters"),
                 rrb.TextLogView(origin="/events", name="stick and slip events (click: go there)")),
        row_shares=[2, 3])
    return rrb.Blueprint(rrb.Vertical(
        rrb.Horizontal(signals, side, column_shares=[3, 2]),
        rrb.Horizontal(*_spectrum_views(run), column_shares=[4, 3, 4, 3]),
        row_shares=[5, 4]), collapse_panels=True)


def record(run: Run, rec) -> None:
    """Log ``run`` into the recording stream ``rec``: signals (stick phases as a band on the
    speeds), spectrograms with the spectrum at the cursor, the stick/slip events, the
    animated stand, the summary and the parameters."""
    t, s = run.time_s, run.signals
    stick = stuck(run)
    disp = [("block x1", s["block_x_m"])] + ([("pendulum arm", s["arm_x_m"])] if "arm_x_m" in s else [])
    rec_.log_series(rec, "/signals/displacement", t, 1e3 * np.column_stack([d for _, d in disp]),
                    [n for n, _ in disp])
    rec_.log_series(rec, "/signals/force", t, np.column_stack([s["normal_force_N"], s["friction_force_N"]]),
                    ["normal force", "friction force"])
    belt_mm = 1e3 * s["belt_speed_m_s"]
    rec_.log_series(rec, "/signals/speed", t, np.column_stack([belt_mm, 1e3 * s["block_vx_m_s"]]),
                    ["belt", "block"])
    rec_.log_band(rec, "/signals/speed/stuck", t, belt_mm, stick, "block stuck", width=6.0)
    rec_.log_phases(rec, "/events", t, stick)
    spectra = _observed_mm(run)[2]
    sp = spectra.spectrum
    window = f"from {t[0] + spectra.analysed_from_s:g} s on" if spectra.analysed_from_s else "whole record"
    t_range = (float(t[0]), float(t[-1]))
    for band, sg, f_max in (("high", spectra.high, spectra.high_hz), ("low", spectra.low, spectra.low_hz)):
        rec_.log_spectrogram(rec, f"/spectrogram/{band}", sg.times_s, sg.freqs_hz, sg.level_db, unit="mm",
                             chart=rec_.spectrogram_chart(t_range, f_max, **SPECTROGRAM))
        keep = sp.freqs_hz <= f_max
        levels = rec_.spectrum_range_db(sp.level_db[keep], sg.level_db)
        rec_.log_spectrum(rec, f"/spectrum/{band}", sp.freqs_hz[keep], sp.level_db[keep], unit="mm", label=window,
                          cursor=(sg.times_s, sg.freqs_hz, sg.level_db),
                          chart=rec_.spectrum_chart(f_max, levels, "mm", **SPECTRUM))
    mechanism(run, rec)
    rec_.log_markdown(rec, "/summary", f"**{run.title}**\n\n{summary_markdown(run)}")
    rec_.log_markdown(rec, "/parameters", f"{chosen_markdown(run)}\n\n{run.params.to_markdown()}")


def summary_markdown(run: Run) -> str:
    """A short digest of the run for the recording: the figures the end-of-run table shows,
    beside the paper's (:data:`rig.lab_stand.measures.CASE_MEASURES`: one list for both), and
    the solve cost."""
    from rig.lab_stand.measures import CASE_MEASURES
    from rig.readout import markdown_table

    st = run.stats
    return (markdown_table(run.measured, CASE_MEASURES)
            + f"\n| solve | {st.wall_s:.2f} s wall, {st.real_time_factor:.0f}x real time | |")


def chosen_markdown(run: Run) -> str:
    """The values the paper does not give, with what they were chosen as."""
    chosen = "\n".join(f"- `{k}`: {p.source}" for k, p in ((k, run.params.parameter(k)) for k in run.params)
                       if p.source.startswith("not given"))
    return f"Values the paper does not give (chosen):\n{chosen}"


BLUE, RED, GREY, GREEN, YELLOW = (70, 130, 220), rec_.STICK_COLOR, (150, 150, 150), (60, 170, 90), (230, 200, 60)


def _screen(points) -> np.ndarray:
    """Physical (x, y) points, y up, as positions in a 2D view (y down)."""
    p = np.asarray(points, float)
    return p * np.array([1.0, -1.0])


def mechanism(run: Run, rec, root: str = "/stand") -> None:
    """The stand in a side view under ``root``, frame by frame (:func:`rig.recording.frame_indices`):
    frame, belt with marks that move with it, the block (red while stuck) with its exciter
    rotor, the springs k1, k2, k3 and the pendulum; motion magnified about its mean."""
    geo, s, gain = geometry(run.params), run.signals, ANIMATION_GAIN
    stick = stuck(run)
    idx = rec_.frame_indices(run.time_s)
    t = run.time_s[idx]
    hx, hy = BLOCK_HALF
    x, y = s["block_x_m"], s["block_y_m"]
    block = np.column_stack([gain * (x - x.mean()), gain * (y - y.mean())])[idx]   # physical, y up
    wall = -hx - 0.05
    rec.log(f"{root}/frame", rr.LineStrips2D([_screen([[wall, -hy - 0.008], [wall, hy + 0.02]])],
                                            colors=[GREY], radii=[-2.0]), static=True)
    # the belt, and marks on it that travel with it (magnified like the block)
    belt_top, belt_h, half_len = -hy, 0.006, 0.13
    rec.log(f"{root}/belt", rr.Boxes2D(centers=_screen([[0.0, belt_top - belt_h / 2]]),
                                      half_sizes=[[half_len, belt_h / 2]], colors=[GREY], radii=[-1.0]), static=True)
    travel = gain * np.concatenate([[0.0], np.cumsum(0.5 * (s["belt_speed_m_s"][1:] + s["belt_speed_m_s"][:-1])
                                                     * np.diff(run.time_s))])[idx]
    rec_.send_marks(rec, f"{root}/belt/marks", t, (-half_len, half_len), (-belt_top, -belt_top + belt_h), 0.02,
                    travel, colors=[GREY], radii=[-1.0])
    _label(rec, f"{root}/belt/label", [-half_len + 0.03, belt_top - belt_h - 0.009], "belt", GREY)
    # the block, red while it sticks, and its rotor
    rec_.send_translation(rec, f"{root}/block", t, _screen(block))
    rec.log(f"{root}/block/body", rr.Boxes2D(half_sizes=[[hx, hy]], radii=[-2.0]), static=True)
    colors = np.where(stick[idx, None], rec_.rgba(RED), rec_.rgba(BLUE))
    rec.send_columns(f"{root}/block/body", indexes=rec_.time_column(t), columns=rr.Boxes2D.columns(colors=colors))
    rec.log(f"{root}/block/label", rr.Points2D([[0.012, -0.004]], radii=[0.0001], show_labels=True), static=True)
    rec.send_columns(f"{root}/block/label", indexes=rec_.time_column(t), columns=rr.Points2D.columns(
        labels=np.where(stick[idx], "block: stuck", "block: slipping"), colors=colors))
    rec.log(f"{root}/block/rotor", rr.Ellipses2D(centers=[[-0.045, 0.0]], half_sizes=[[0.006, 0.006]],
                                                colors=[(200, 80, 70)], line_radii=[-1.5]), static=True)
    # the springs: straight lines between their end points
    block_left = block + [-hx, 0.0]
    _spring(rec, f"{root}/k1", t, np.column_stack([np.full(len(t), wall), block_left[:, 1]]), block_left)
    if "pendulum_y1_m" in s:
        r = run.params["r"]
        psi = s["pendulum_y1_m"] / r
        phi = -(psi.mean() + gain * (psi - psi.mean()))[idx]
        pivot = np.array(geo.pivot)

        def on_arm(local):
            c, sn = np.cos(phi), np.sin(phi)
            return pivot + np.column_stack([c * local[0] - sn * local[1], sn * local[0] + c * local[1]])

        _spring(rec, f"{root}/k2", t, on_arm(geo.arm_T1), block + geo.block_B)
        _spring(rec, f"{root}/k3", t, block + geo.block_A, on_arm(geo.arm_T2))
        rec.log(f"{root}/pendulum", rr.Transform3D(translation=[*_screen(pivot), 0.0]), static=True)
        rec.log(f"{root}/pendulum/bar", rr.LineStrips2D([_screen([[-r, 0.0], [0.0, 0.0], [0.0, -r]])],
                                                       colors=[GREEN], radii=[-3.0]), static=True)
        rec_.send_rotation(rec, f"{root}/pendulum/bar", t, -phi)   # y down: the turn reverses
        rec.log(f"{root}/pendulum/pivot", rr.Points2D([[0.0, 0.0]], colors=[GREEN], radii=[-4.0]), static=True)
        _label(rec, f"{root}/pendulum/label", [-r / 2, 0.024], "pendulum", GREEN)


def _label(rec, entity: str, at, text: str, color) -> None:
    """A text label at the physical point ``at`` (relative to the entity's parent)."""
    rec.log(entity, rr.Points2D(_screen([at]), radii=[0.0001], colors=[color], labels=[text], show_labels=True),
            static=True)


def _spring(rec, entity: str, t: np.ndarray, start: np.ndarray, end: np.ndarray) -> None:
    """A spring drawn as a line between two (T, 2) point tracks (physical, y up), one strip
    of two points per frame handed over as one (T, 2, 2) array, labelled by its name."""
    rec_.send_strips(rec, entity, t, _screen(np.stack([start, end], axis=1)), colors=[YELLOW], radii=[-1.5],
                     labels=[entity.rsplit("/", 1)[-1]], show_labels=True)
