"""What a lab-stand run reports, and how it is drawn and recorded (the rig's *view*).

``measure(run)`` turns a lab-stand :class:`rig.run.Run` into the numbers the paper talks
about (stick-slip fundamental, stick phases, amplitude range, imbalance lines, frequency
steps). The view of ``rig.run.VIEWS``: ``figure(run)`` (the paper's kind of figure of the
observed signal), ``blueprint(run)`` and ``record(run, rec)`` (signals, spectrograms,
spectra, the animated stand, the summary and the parameters). Which signal a run observes
comes from ``run.context["observed"]`` (``block`` or ``pendulum``; default ``block``).
"""
from __future__ import annotations

import math

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from models.friction import mu_eq9_peak
from rig import recording as rec_
from rig import signals as an
from rig.figures import paper_figure
from rig.lab_stand.rig import BLOCK_HALF, geometry
from rig.run import Run

#: Signals a case can observe, as the paper's lasers: (signal, label).
OBSERVED = {"block": ("laser_block_m", "block displacement x1"),
            "pendulum": ("laser_arm_m", "pendulum arm displacement")}

ANIMATION_GAIN = 10.0  # motion drawn x10 about its mean, so that mm show on a 12 cm block


def settle_time(duration: float) -> float:
    """Start of the analysed window (s): the first 2 s (at most 20% of the run) are transient."""
    return min(2.0, 0.2 * duration)


def stick_threshold(p) -> float:
    """|V_rel| below which the contact counts as stuck (m/s): the velocity of the friction
    peak of eq. (9); below it the block creeps on the rising branch."""
    return mu_eq9_peak(p["mu0"], p["alpha"], p["beta"], p["gamma"])[0]


#: The noise-free signal behind each laser.
CLEAN = {"laser_block_m": "block_x_m", "laser_arm_m": "arm_x_m"}


#: Spectrum segments for the line levels are whole multiples of this (s): their bins (20/k Hz)
#: then fall on 100 and 200 Hz for a record of any length from 4 segments (0.2 s) on.
LINE_SEGMENT_S = 0.05


def _lines(t, y, reading: str, f_rot: float) -> dict:
    """Levels above the local floor (dB) of the lines at 100 and 200 Hz (where a 200 Hz
    exciter puts them; measured with the exciter off too, as the control) and at the rotor's
    own frequency (where the bins resolve it: segments of 1/6 s or more), in a segment-averaged
    magnitude spectrum of ``y`` (1 s segments, a quarter of the record when shorter, in
    multiples of :data:`LINE_SEGMENT_S`)."""
    quarter = min(1.0, (t[-1] - t[0]) / 4)
    segment = max(LINE_SEGMENT_S, math.floor(quarter / LINE_SEGMENT_S + 1e-9) * LINE_SEGMENT_S)
    spec = an.magnitude_spectrum_db(t, y, segment_s=segment)
    out = {}
    for f in (100.0, 200.0):
        out[f"{reading}_line_{int(f)}hz_above_floor_db"] = an.line_level_db(
            spec, f, half_width_hz=3.0, floor_band_hz=40.0).above_floor_db
    if 5.0 < f_rot < spec.freqs_hz[-1] - 60.0 and 1.0 / segment <= 6.0:   # a bin within 3 Hz of any f_rot
        line = an.line_level_db(spec, f_rot, half_width_hz=3.0, floor_band_hz=40.0)
        out[f"{reading}_imbalance_line_hz"] = line.f_peak
    return out


def synchronous_amplitude(t: np.ndarray, y: np.ndarray, theta: np.ndarray, f_rot: float) -> float:
    """Amplitude of the part of ``y`` that turns with the rotor angle ``theta`` (rad) at the
    rotor frequency ``f_rot`` (Hz): ``y`` band-passed around ``f_rot``, then locked in on
    ``theta`` (:func:`rig.signals.line_amplitude`). Without the band-pass the mm-scale
    stick-slip leaks into the lock-in more than the um-scale line it measures."""
    return an.line_amplitude(t, y, f_rot, phase=theta)


def observed(run: Run) -> str:
    """Which oscillator ``run`` observes: ``run.context["observed"]``, else the block."""
    return run.context.get("observed", "block")


SWEEP_WINDOW_S = 1.0  # window of the spectrogram that tracks the frequency during a sweep
STICK_MIN_S = 2e-3    # shortest stick phase counted (a slip passing through V_rel = 0 is no stick)


def _swept(run: Run) -> bool:
    """A belt-speed sweep worth tracking: option ``belt = sweep``, the belt's speed changing by
    more than 20% over the record, and a record of at least two tracking windows."""
    belt = run["belt_speed_m_s"]
    return ("belt" in run.options and run.options["belt"] == "sweep" and run.duration_s >= 2 * SWEEP_WINDOW_S
            and np.ptp(belt) > 0.2 * max(abs(belt).max(), 1e-12))


def measure(run: Run) -> dict:
    """The paper's figures of merit, measured on the settled part of ``run``.

    Returns a JSON-ready dict: dominant (stick-slip) frequency of the block and of the
    observed signal, stick fraction and mean stick duration, where stick-slip ends
    (``stick_slip_end_s``, :func:`rig.signals.stick_slip_end`: the end of the record while
    it goes on), block amplitude statistics, levels of the lines at 100 and 200 Hz above the
    floor in the observed laser signal and in the noise-free signal behind it, the amplitude
    of the motion synchronous with the rotor (band-passed, ``*_synchronous_amplitude_um``),
    and (for belt-speed sweeps, option ``belt = sweep``) the plateaus of the block's
    frequency track, which ends where stick-slip ends.
    """
    p, t = run.params, run.time_s
    t0 = settle_time(t[-1])
    keep = t >= t0
    tk = t[keep]
    sig_name, _ = OBSERVED[observed(run)]
    obs = run[sig_name][keep]
    x = run["block_x_m"][keep]
    out = {"analysed_from_s": t0, "observed_signal": sig_name}
    out["block_dominant_hz"] = an.dominant_frequency(tk, x, 0.5, 50.0)
    out["observed_dominant_hz"] = an.dominant_frequency(tk, obs, 0.5, 50.0)
    v_tol = stick_threshold(p)
    v_rel = run["v_rel_m_s"][keep]
    st = an.stick_phases(tk, v_rel, v_tol, min_duration_s=STICK_MIN_S)
    out.update(stick_threshold_m_s=v_tol, stick_fraction=st.stick_fraction,
               mean_stick_s=st.mean_stick_s, n_sticks=st.n_sticks,
               stick_slip_end_s=an.stick_slip_end(tk, v_rel, v_tol, STICK_MIN_S, min_quiet_s=SWEEP_WINDOW_S))
    amp = an.amplitude_range(tk, x, f_min=0.5, f_max=50.0)
    out.update(block_peak_to_peak_mm=1e3 * amp.peak_to_peak, block_robust_range_mm=1e3 * amp.robust_range,
               block_mean_cycle_amplitude_mm=1e3 * amp.mean_cycle_amplitude,
               block_cycle_amplitude_std_mm=1e3 * amp.std_cycle_amplitude, block_n_cycles=amp.n_cycles)
    f_rot = float(np.mean(run["rotor_speed_rad_s"][keep])) / (2 * math.pi)
    clean = run[CLEAN[sig_name]][keep]
    for reading, y in (("laser", obs), ("clean", clean)):
        out.update(_lines(tk, y, reading, f_rot))
    theta = run["rotor_angle_rad"][keep]
    for name in ("block_x_m", "block_y_m", "arm_x_m", "frame_x_m", "frame_y_m"):
        if name in run.signals and f_rot > 1.0:
            out[f"{name[:-2]}_synchronous_amplitude_um"] = 1e6 * synchronous_amplitude(tk, run[name][keep], theta,
                                                                                        f_rot)
    out["rotor_frequency_hz"] = f_rot
    out["normal_force_range_N"] = [float(run["normal_force_N"][keep].min()), float(run["normal_force_N"][keep].max())]
    out["contact_lost_fraction"] = float(np.mean(run["normal_force_N"][keep] <= 0.0))
    if _swept(run):   # track the frequency while stick-slip lasts
        sg = an.spectrogram_db(t, run["block_x_m"], f_max=50.0, window_s=SWEEP_WINDOW_S)
        times, freqs = an.frequency_track(sg, 1.0, 50.0, min_above_median_db=10.0,
                                          until_s=out["stick_slip_end_s"])
        steps = an.frequency_steps(times, freqs, tol_hz=1.0, min_duration_s=1.0)
        out["sweep_track_times_s"] = times
        out["sweep_track_hz"] = freqs
        out["sweep_plateaus_hz"] = steps.levels_hz
        out["sweep_plateau_spans_s"] = steps.spans_s
    return out


# --- the view: figure, blueprint, recording -------------------------------------------------

def _observed_mm(run: Run):
    """The observed laser signal in mm, its label, and its spectra (as drawn and recorded)."""
    sig_name, label = OBSERVED[observed(run)]
    y_mm = 1e3 * run[sig_name]
    return y_mm, label, an.paper_spectra(run.time_s, y_mm)


def figure(run: Run):
    """The paper's kind of figure (Figs. 7-14) of the observed laser signal, belt speed overlaid."""
    y_mm, label, spectra = _observed_mm(run)
    t = run.time_s
    return paper_figure(t, y_mm, label, "mm", run.title, spectra=spectra,
                        overlay=(t, 1e3 * run["belt_speed_m_s"], "belt speed", "mm/s"))


def stuck(run: Run) -> np.ndarray:
    """Where the block sticks to the belt: |V_rel| below :func:`stick_threshold` for at least
    2 ms (the phases :func:`measure` counts), as a mask on ``run.time_s``."""
    st = an.stick_phases(run.time_s, run["v_rel_m_s"], stick_threshold(run.params), min_duration_s=2e-3)
    return rec_.phase_mask(run.time_s, st.intervals)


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
    for band, f_max in (("high", 1000.0), ("low", 50.0)):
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
    spec = an.magnitude_spectrum_db(t, 1e3 * run[CLEAN[sig_name]], f_max=1000.0,
                                    segment_s=min(1.0, (t[-1] - t[0]) / 4))
    return spec.freqs_hz, spec.level_db, "mm", f"{label} (noise-free), 1 s segments"


def blueprint(run: Run) -> rrb.Blueprint:
    """The layout the recording opens in: displacements and the animated stand, forces and
    speeds (stick phases as a red band), both spectrograms with the spectrum at the time
    cursor, the summary, the parameters and the stick/slip events."""
    return rrb.Blueprint(rrb.Vertical(
        rrb.Horizontal(
            rec_.series_view("/signals/displacement", "displacements (mm)"),
            mechanism_view(run), column_shares=[3, 2]),
        rrb.Horizontal(
            rec_.series_view("/signals/force", "contact forces (N)"),
            rec_.series_view("/signals/speed", "speeds (mm/s); red band: block stuck")),
        rrb.Horizontal(*_spectrum_views(run), column_shares=[4, 3, 4, 3]),
        rrb.Horizontal(
            rrb.Tabs(rrb.TextDocumentView(origin="/summary", name="summary"),
                     rrb.TextDocumentView(origin="/parameters", name="parameters")),
            rrb.TextLogView(origin="/events", name="stick and slip events (click: go there)"),
            column_shares=[3, 1]),
        row_shares=[3, 2, 4, 2]), collapse_panels=True)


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
    t_range = (float(t[0]), float(t[-1]))
    for band, sg, f_max in (("high", spectra.high, spectra.high_hz), ("low", spectra.low, spectra.low_hz)):
        rec_.log_spectrogram(rec, f"/spectrogram/{band}", sg.times_s, sg.freqs_hz, sg.level_db, unit="mm",
                             chart=rec_.spectrogram_chart(t_range, f_max, **SPECTROGRAM))
        keep = sp.freqs_hz <= f_max
        levels = rec_.spectrum_range_db(sp.level_db[keep], sg.level_db)
        rec_.log_spectrum(rec, f"/spectrum/{band}", sp.freqs_hz[keep], sp.level_db[keep], unit="mm",
                          cursor=(sg.times_s, sg.freqs_hz, sg.level_db),
                          chart=rec_.spectrum_chart(f_max, levels, "mm", **SPECTRUM))
    mechanism(run, rec)
    rec_.log_markdown(rec, "/summary", f"# {run.title}\n\n{summary_markdown(run)}")
    rec_.log_markdown(rec, "/parameters", run.params.to_markdown())


def _num(x, fmt: str, scale: float = 1.0) -> str:
    """``x * scale`` formatted, or ``n/a`` where nothing was measured (NaN, or None once saved)."""
    return "n/a" if x is None or not math.isfinite(x) else format(scale * x, fmt)


def summary_markdown(run: Run) -> str:
    """A short digest of the run for the recording: the measured figures beside the paper's
    (when measured), the solve cost, and the values the paper does not give."""
    rows = []
    m = run.measured
    if "block_dominant_hz" in m:
        rows += [("stick-slip fundamental (block)", f"{_num(m['block_dominant_hz'], '.2f')} Hz", "~4 Hz"),
                 ("dominant frequency (observed)", f"{_num(m['observed_dominant_hz'], '.2f')} Hz", ""),
                 ("stick fraction", _num(m["stick_fraction"], ".2f"), ""),
                 ("mean stick duration", f"{_num(m['mean_stick_s'], '.1f', 1e3)} ms", "shorter with forcing"),
                 ("block mean cycle amplitude", f"{_num(m['block_mean_cycle_amplitude_mm'], '.3f')} mm",
                  "1.223 mm (Fig. 5)"),
                 ("block amplitude spread (std)", f"{_num(m['block_cycle_amplitude_std_mm'], '.3f')} mm",
                  "less regular with forcing")]
        for f, paper in ((200, "present with forcing (pendulum)"), (100, "weak, with forcing (pendulum)")):
            rows.append((f"{f} Hz line above floor: laser / noise-free",
                         f"{_num(m[f'laser_line_{f}hz_above_floor_db'], '.1f')} / "
                         f"{_num(m[f'clean_line_{f}hz_above_floor_db'], '.1f')} dB", paper))
    if "sweep_plateaus_hz" in m:
        rows.append(("sweep frequency plateaus", ", ".join(_num(f, ".1f") for f in m["sweep_plateaus_hz"]) + " Hz",
                     "12 -> 10 -> 4 Hz"))
    if "linearized_eigenfrequencies_hz" in m:
        f = m["linearized_eigenfrequencies_hz"]
        rows.append(("linearized eigenfrequencies", ", ".join(_num(x, ".2f") for x in f["rig"]) + " Hz",
                     ", ".join(_num(x, ".2f") for x in f["paper"]) + " Hz"))
    st = run.stats
    rows.append(("solve", f"{st.wall_s:.2f} s wall, {st.real_time_factor:.0f}x real time", ""))
    body = "\n".join(f"| {a} | {b} | {c} |" for a, b, c in rows)
    chosen = "\n".join(f"- `{k}`: {p.source}" for k, p in ((k, run.params.parameter(k)) for k in run.params)
                       if p.source.startswith("not given"))
    return (f"| measured | rig | paper |\n| --- | --- | --- |\n{body}\n\n"
            f"Values the paper does not give (chosen):\n{chosen}")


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
