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


def _lines(t, y, reading: str, f_rot: float) -> dict:
    """Levels above the local floor (dB) of the lines at 100 and 200 Hz (where a 200 Hz
    exciter puts them; measured with the exciter off too, as the control) and at the rotor's
    own frequency, in a 1 s-segment averaged magnitude spectrum of ``y``."""
    spec = an.magnitude_spectrum_db(t, y, segment_s=min(1.0, (t[-1] - t[0]) / 4))
    out = {}
    for f in (100.0, 200.0):
        out[f"{reading}_line_{int(f)}hz_above_floor_db"] = an.line_level_db(
            spec, f, half_width_hz=3.0, floor_band_hz=40.0).above_floor_db
    if 5.0 < f_rot < spec.freqs_hz[-1] - 60.0:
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


def blueprint(run: Run) -> rrb.Blueprint:
    """The layout the recording opens in: signals and the animated stand, forces and speeds,
    both spectrograms with their spectra, the summary and the parameters."""
    return rrb.Blueprint(rrb.Vertical(
        rrb.Horizontal(
            rrb.TimeSeriesView(origin="/signals/displacement", name="displacements (mm)"),
            rrb.Spatial3DView(origin="/stand", name=f"stand, side view (motion x{ANIMATION_GAIN:g})",
                              eye_controls=rrb.archetypes.EyeControls3D(
                                  position=[0.02, 0.05, 0.28], look_target=[0.02, 0.04, 0.0], eye_up=[0, 1, 0])),
            column_shares=[2, 1]),
        rrb.Horizontal(
            rrb.TimeSeriesView(origin="/signals/force", name="contact forces (N)"),
            rrb.TimeSeriesView(origin="/signals/speed", name="speeds (mm/s)")),
        rrb.Horizontal(
            rrb.Spatial2DView(origin="/spectrogram/high", name="spectrogram 0-1000 Hz"),
            rrb.BarChartView(origin="/spectrum/high", name="magnitude 0-1000 Hz (dB re 1 mm)"),
            rrb.Spatial2DView(origin="/spectrogram/low", name="spectrogram 0-50 Hz"),
            rrb.BarChartView(origin="/spectrum/low", name="magnitude 0-50 Hz (dB re 1 mm)")),
        rrb.Tabs(rrb.TextDocumentView(origin="/summary", name="summary"),
                 rrb.TextDocumentView(origin="/parameters", name="parameters")),
        row_shares=[3, 2, 2, 2]), collapse_panels=True)


def record(run: Run, rec) -> None:
    """Log ``run`` into the recording stream ``rec``: signals, spectrograms, spectra, the
    animated stand, the summary and the parameters."""
    t, s = run.time_s, run.signals
    disp = [("block x1", s["block_x_m"])] + ([("pendulum arm", s["arm_x_m"])] if "arm_x_m" in s else [])
    rec_.log_series(rec, "/signals/displacement", t, 1e3 * np.column_stack([d for _, d in disp]),
                    [n for n, _ in disp])
    rec_.log_series(rec, "/signals/force", t, np.column_stack([s["normal_force_N"], s["friction_force_N"]]),
                    ["normal force", "friction force"])
    rec_.log_series(rec, "/signals/speed", t, 1e3 * np.column_stack([s["belt_speed_m_s"], s["block_vx_m_s"]]),
                    ["belt", "block"])
    spectra = _observed_mm(run)[2]
    for band, sg in (("high", spectra.high), ("low", spectra.low)):
        rec_.log_spectrogram(rec, f"/spectrogram/{band}", sg.times_s, sg.freqs_hz, sg.level_db)
    sp = spectra.spectrum
    rec_.log_spectrum(rec, "/spectrum/high", sp.freqs_hz, sp.level_db)
    low = sp.freqs_hz <= spectra.low_hz
    rec_.log_spectrum(rec, "/spectrum/low", sp.freqs_hz[low], sp.level_db[low])
    _animate(rec, run)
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


def _animate(rec, run: Run) -> None:
    """The stand in 3D: frame, belt, block with its rotor, pendulum; motion magnified."""
    geo, t, s, gain = geometry(run.params), run.time_s, run.signals, ANIMATION_GAIN
    time = [rr.TimeColumn(rec_.TIMELINE, duration=t)]
    hx, hy = BLOCK_HALF
    grey, blue, red, green = (150, 150, 150), (70, 110, 200), (200, 60, 50), (60, 160, 80)
    rec.log("/stand/belt", rr.Boxes3D(centers=[[0, -hy - 0.003, 0]], half_sizes=[[0.12, 0.003, 0.03]],
                                      colors=[grey], labels=["belt"]), static=True)
    rec.log("/stand/block/body", rr.Boxes3D(half_sizes=[[hx, hy, 0.02]], colors=[blue], labels=["block"]),
            static=True)
    rec.log("/stand/block/rotor/disk", rr.Boxes3D(half_sizes=[[0.008, 0.008, 0.002]], colors=[red],
                                                  labels=["imbalance rotor"]), static=True)
    x = s["block_x_m"]
    y = s["block_y_m"]
    block_pos = np.column_stack([gain * (x - x.mean()), gain * (y - y.mean()), np.zeros_like(x)])
    rec.send_columns("/stand/block", indexes=time, columns=rr.Transform3D.columns(translation=block_pos))
    rec.log("/stand/block/rotor", rr.Transform3D(translation=[geo.block_A[0], hy + 0.008, 0.021]), static=True)
    rec.send_columns("/stand/block/rotor/disk", indexes=time,
                     columns=rr.Transform3D.columns(quaternion=_z_rotation(s["rotor_angle_rad"])))
    block_left = block_pos + [-hx, 0.0, 0.0]
    _log_spring(rec, "/stand/k1", time, block_left - [0.05, 0.0, 0.0], block_left)
    if "pendulum_y1_m" in s:
        r = run.params["r"]
        psi = s["pendulum_y1_m"] / r
        phi = -(psi.mean() + gain * (psi - psi.mean()))
        on_arm = lambda local: _rotate(local, phi) + [*geo.pivot, 0.0]  # noqa: E731
        on_block = lambda local: block_pos + [*local, 0.0]  # noqa: E731
        _log_spring(rec, "/stand/k2", time, on_arm(geo.arm_T1), on_block(geo.block_B))
        _log_spring(rec, "/stand/k3", time, on_block(geo.block_A), on_arm(geo.arm_T2))
        rec.log("/stand/pendulum", rr.Transform3D(translation=[*geo.pivot, 0.0]), static=True)
        rec.log("/stand/pendulum/bar", rr.Boxes3D(centers=[[-r / 2, 0, 0], [0, -r / 2, 0]],
                                                  half_sizes=[[r / 2, 0.003, 0.004], [0.003, r / 2, 0.004]],
                                                  colors=[green, green], labels=["pendulum", ""]), static=True)
        rec.send_columns("/stand/pendulum/bar", indexes=time,
                         columns=rr.Transform3D.columns(quaternion=_z_rotation(phi)))


def _rotate(local, angle_rad: np.ndarray) -> np.ndarray:
    """Points ``local`` (x, y) turned by ``angle_rad`` about z, as (N, 3)."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return np.column_stack([c * local[0] - s * local[1], s * local[0] + c * local[1], np.zeros_like(c)])


def _log_spring(rec, entity: str, time, start: np.ndarray, end: np.ndarray) -> None:
    """A spring drawn as a moving line between two (N, 3) point tracks: one strip of two
    points per sample, handed over as one (N, 2, 3) array (a list of N small arrays takes
    ~0.5 s to convert for N = 40,001; the array 8 ms, docs/engine_notes.md)."""
    rec.log(entity, rr.LineStrips3D.from_fields(colors=[(230, 200, 60)], radii=[0.0008],
                                                labels=[entity.rsplit("/", 1)[-1]]), static=True)
    rec.send_columns(entity, indexes=time,
                     columns=rr.LineStrips3D.columns(strips=np.stack([start, end], axis=1)))


def _z_rotation(angle_rad: np.ndarray) -> np.ndarray:
    """Quaternions (x, y, z, w) of rotations by ``angle_rad`` about z."""
    half = 0.5 * np.asarray(angle_rad, float)
    zero = np.zeros_like(half)
    return np.column_stack([zero, zero, np.sin(half), np.cos(half)]).astype(np.float32)
