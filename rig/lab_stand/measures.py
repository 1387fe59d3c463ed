"""What a lab-stand run measures: the numbers the paper talks about.

:func:`measure` turns a lab-stand :class:`rig.run.Run` into the stick-slip fundamental, the
stick phases, the amplitude range, the imbalance lines and the frequency steps of a belt
sweep. Which signal a run observes comes from ``run.context["observed"]`` (``block`` or
``pendulum``; default ``block``). Drawing and recording are in :mod:`rig.lab_stand.views`.
"""
from __future__ import annotations

import math

import numpy as np

from models.friction import mu_eq9_peak
from rig import signals as an
from rig.run import Run

#: Signals a case can observe, as the paper's lasers: (signal, label).
OBSERVED = {"block": ("laser_block_m", "block displacement x1"),
            "pendulum": ("laser_arm_m", "pendulum arm displacement")}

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


#: The band of the structure's lines (Hz): Fig. 7's high-frequency panel above the exciter's lines.
STRUCTURE_BAND_HZ = (250.0, 1000.0)
#: The frequencies the contrast table reads (Hz): the exciter's lines (Figs. 8, 10) and Fig. 7's.
TABLE_LINES_HZ = (100.0, 200.0, 300.0, 600.0, 850.0)
#: How many of the strongest lines in the band a run reports (Fig. 7 reads three).
STRONGEST = 3
#: Spectrum segments of the structure's lines (s): 4 Hz bins, so that an 8 s record averages 32
#: segments and the laser's noise alone reads at most 1.5 dB above the band's median (1 s
#: segments: 3.3 dB; measured on case 1 on the rigid frame, 10 s).
STRUCTURE_SEGMENT_S = 0.25


def structure_lines(t, y, reading: str) -> dict:
    """The structure's lines in ``y`` (a magnitude spectrum averaged over segments of
    :data:`STRUCTURE_SEGMENT_S`):

    * ``{reading}_level_{f}hz_db`` for f in :data:`TABLE_LINES_HZ`: the highest level within
      10 % of f above the floor, the median level of :data:`STRUCTURE_BAND_HZ` (for 100 and
      200 Hz the median of the 50 Hz on either side: the exciter's lines are sharp, the
      structure's broad, and a window of 10 % is where the paper's "approximately" puts them);
    * ``{reading}_line_{k}_hz``, ``{reading}_line_{k}_db`` (k = 1 .. :data:`STRONGEST`): the
      frequencies of the strongest lines in the band, in rising frequency, and their levels above
      the band's floor: the highest bin, then the highest more than 10 % of its frequency away
      from those found (a mode rung by a comb of lines reads as one line, as a magnitude plot
      shows it), until :data:`STRONGEST`;
    * ``{reading}_band_peak_db``: the highest level in the band above its floor.
    """
    segment = min(STRUCTURE_SEGMENT_S, max(LINE_SEGMENT_S, math.floor((t[-1] - t[0]) / 4 / LINE_SEGMENT_S) *
                                           LINE_SEGMENT_S))
    spec = an.magnitude_spectrum_db(t, y, segment_s=segment)
    f, level = spec.freqs_hz, spec.level_db
    lo, hi = STRUCTURE_BAND_HZ
    band = (f >= lo) & (f <= hi)
    floor = float(np.median(level[band]))
    out = {}
    for fc in TABLE_LINES_HZ:
        window = np.abs(f - fc) <= 0.1 * fc
        local = floor if fc >= lo else float(np.median(level[(np.abs(f - fc) <= 50.0) & ~window]))
        out[f"{reading}_level_{int(fc)}hz_db"] = float(level[window].max()) - local
    free, found = band.copy(), []
    for _ in range(STRONGEST):
        i = int(np.flatnonzero(free)[np.argmax(level[free])])
        found.append((float(f[i]), float(level[i]) - floor))
        free &= np.abs(f - f[i]) > 0.1 * f[i]
        if not free.any():
            break
    for k, (fk, dk) in enumerate(sorted(found), start=1):
        out[f"{reading}_line_{k}_hz"] = fk
        out[f"{reading}_line_{k}_db"] = dk
    out[f"{reading}_band_peak_db"] = float(level[band].max()) - floor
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
    frequency track, which ends where stick-slip ends; the structure's lines
    (:func:`structure_lines`: the levels at 100, 200, 300, 600, 850 Hz and the strongest lines of
    250-1000 Hz) where the sample rate is at least 2000 Hz.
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
        if tk[-1] - tk[0] >= 4 * LINE_SEGMENT_S and 1.0 / (tk[1] - tk[0]) >= 2.0 * STRUCTURE_BAND_HZ[1] * (1 - 1e-9):
            out.update(structure_lines(tk, y, reading))
    theta = run["rotor_angle_rad"][keep]
    for name in ("block_x_m", "block_y_m", "arm_x_m", "frame_x_m", "frame_y_m", "post_x_m", "post_y_m"):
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
