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
from rig.readout import Measure as M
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


#: The sample rate (Hz) the exciter's lines need: the 200 Hz line with its +-40 Hz floor band
#: (a spectrum to 243 Hz) and the synchronous amplitudes' band-pass to sqrt(2) x 200 = 283 Hz.
LINE_SAMPLE_RATE = 600.0
LINE_SAMPLE_RATE_WHY = "the exciter's 200 Hz line is read with a floor band to 243 Hz and a band-pass to 283 Hz"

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


def structure_line_names(reading: str) -> list[str]:
    """The names :func:`structure_lines` gives its measures for ``reading`` (``laser``, ``clean``)."""
    return ([f"{reading}_level_{int(fc)}hz_db" for fc in TABLE_LINES_HZ]
            + [f"{reading}_line_{k}_{u}" for k in range(1, STRONGEST + 1) for u in ("hz", "db")]
            + [f"{reading}_band_peak_db"])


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
    if 1.0 / (t[1] - t[0]) < 2.0 * STRUCTURE_BAND_HZ[1] * (1 - 1e-9):
        raise ValueError(f"the structure's band reaches {STRUCTURE_BAND_HZ[1]:g} Hz: it needs a sample rate of "
                         f"{2 * STRUCTURE_BAND_HZ[1]:g} Hz (its Nyquist frequency)")
    if t[-1] - t[0] < 4 * LINE_SEGMENT_S:
        raise ValueError(f"the structure's lines need an analysed record of {4 * LINE_SEGMENT_S:g} s")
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


def _unless_unavailable(out: dict, names: list, compute) -> None:
    """``compute()`` (a dict of measures) into ``out``; where its analysis cannot be done on this
    run (a line above the Nyquist frequency of its sample rate, a record too short: the analysis
    says so), ``names`` go into ``out["not_available"]`` with that reason instead."""
    try:
        out.update(compute())
    except ValueError as e:
        out.update(dict.fromkeys(names))
        out.setdefault("not_available", {}).update(dict.fromkeys(names, str(e)))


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
    250-1000 Hz). The stick-slip figures need a sample rate of 100 Hz
    (``rig.lab_stand.cases.MIN_SAMPLE_RATE``); the lines and the synchronous amplitudes that a
    lower rate or a shorter record cannot resolve are listed in ``not_available`` with the reason.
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
        _unless_unavailable(out, [f"{reading}_line_{f}hz_above_floor_db" for f in (100, 200)],
                            lambda y=y, reading=reading: _lines(tk, y, reading, f_rot))
        _unless_unavailable(out, structure_line_names(reading), lambda y=y, reading=reading: structure_lines(
            tk, y, reading))
    theta = run["rotor_angle_rad"][keep]
    for name in ("block_x_m", "block_y_m", "arm_x_m", "frame_x_m", "frame_y_m", "post_x_m", "post_y_m"):
        if name in run.signals and f_rot > 1.0:
            key = f"{name[:-2]}_synchronous_amplitude_um"
            _unless_unavailable(out, [key], lambda name=name, key=key: {
                key: 1e6 * synchronous_amplitude(tk, run[name][keep], theta, f_rot)})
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


# --- the list of measures (rig show CASE --measures; the end-of-run table; sweeps' names) ------

#: What a Table 2 case measures (:func:`measure`), on the settled part of the run (the first
#: :func:`settle_time` left out); ``shown``: the end-of-run table, beside the paper's value.
CASE_MEASURES = [
    M("block_dominant_hz", "Hz", "the block's dominant frequency in 0.5-50 Hz: the stick-slip fundamental",
      "near 4 Hz at constant drive (Figs. 7, 9)", True),
    M("observed_dominant_hz", "Hz", "the dominant frequency of the observed laser signal in 0.5-50 Hz", "", True),
    M("stick_fraction", "-", "fraction of the analysed time the block sticks to the belt", "", True),
    M("mean_stick_s", "s", "mean duration of a stick phase (at least 2 ms each)", "shorter with forcing", True),
    M("n_sticks", "", "stick phases counted"),
    M("stick_threshold_m_s", "m/s", "|V_rel| below which the block counts as stuck: the speed of eq. (9)'s peak"),
    M("stick_slip_end_s", "s", "where stick-slip ends (the end of the record while it goes on)"),
    M("block_mean_cycle_amplitude_mm", "mm", "mean half peak-to-peak of the block's stick-slip cycles",
      "1.223 mm without forcing (Fig. 5)", True),
    M("block_cycle_amplitude_std_mm", "mm", "spread (std) of the cycle amplitudes", "less regular with forcing"),
    M("block_peak_to_peak_mm", "mm", "the block's peak-to-peak displacement"),
    M("block_robust_range_mm", "mm", "the block's displacement range between its 1st and 99th percentiles"),
    M("block_n_cycles", "", "stick-slip cycles counted"),
    M("laser_line_200hz_above_floor_db", "dB", "the 200 Hz line (the exciter) above the local floor, observed laser",
      "with forcing only (Figs. 8, 10)", True),
    M("laser_line_100hz_above_floor_db", "dB", "the 100 Hz line above the local floor, observed laser",
      "weak, with forcing (Fig. 8)", True),
    M("clean_line_200hz_above_floor_db", "dB", "the 200 Hz line above the floor in the noise-free signal behind "
      "the laser"),
    M("clean_line_100hz_above_floor_db", "dB", "the 100 Hz line above the floor in the noise-free signal"),
    M("laser_imbalance_line_hz", "Hz", "where the exciter's line peaks in the laser's spectrum (rotor turning)"),
    M("clean_imbalance_line_hz", "Hz", "where the exciter's line peaks in the noise-free spectrum"),
    M("*_level_*hz_db", "dB", "the structure's lines: the highest level within 10 % of 100, 200, 300, 600, 850 Hz "
      "above the floor (laser and noise-free)", "lines near 300, 600, 850 Hz on the pendulum (Fig. 7)"),
    M("*_line_?_hz", "Hz", "the structure's three strongest lines in 250-1000 Hz, rising"),
    M("*_line_?_db", "dB", "their levels above the band's median"),
    M("*_band_peak_db", "dB", "the highest level in 250-1000 Hz above the band's median",
      "no high-frequency features on the block (Fig. 9)"),
    M("*_synchronous_amplitude_um", "µm", "amplitude of the motion synchronous with the rotor (block x, y, arm, "
      "frame x, y, post x, y), band-passed and locked in on the rotor angle"),
    M("rotor_frequency_hz", "Hz", "the exciter rotor's mean frequency"),
    M("normal_force_range_N", "N", "smallest and largest normal force"),
    M("contact_lost_fraction", "-", "fraction of the analysed time the block has lost contact with the belt"),
    M("sweep_plateaus_hz", "Hz", "belt sweep: the plateaus of the block's frequency track",
      "falling steps 12 -> 10 -> 4 Hz (Fig. 13)", True),
    M("sweep_plateau_spans_s", "s", "belt sweep: the time span of each plateau"),
    M("sweep_track_hz", "Hz", "belt sweep: the block's frequency track"),
    M("sweep_track_times_s", "s", "belt sweep: the times of the track"),
    M("linearized_eigenfrequencies_hz.rig", "Hz", "the conservative stand linearized: its two eigenfrequencies",
      "9.87, 14.20 Hz", True),
    M("linearized_eigenfrequencies_hz.paper", "Hz", "the paper's eigenfrequencies, for comparison"),
    M("analysed_from_s", "s", "start of the analysed window (the first 2 s, at most 20 %, are transient)"),
    M("observed_signal", "", "which laser signal the case observes"),
]

_FIG4 = [
    M("models.*.chaos_k1_max_n_m", "N/m", "largest k1 classified chaotic (a clearly positive exponent on a stationary "
      "record)", "chaos ends at 85.7 (simplified), 84.55 N/m (full)", True),
    M("models.*.chaotic_fraction", "-", "fraction of the k1 grid classified chaotic", "", True),
    M("models.*.count_by_class.*", "", "k1 per class: period p, chaotic, quasi-periodic, steady, transient, failed",
      "", True),
    M("models.*.paper_chaos_end_n_m", "N/m", "the paper's end of the chaotic range, by model"),
    M("models.*.chaos_k1_min_n_m", "N/m", "smallest k1 classified chaotic"),
    M("models.*.k1_n_m", "N/m", "the k1 grid"),
    M("models.*.class", "", "each k1's class"),
    M("models.*.kind", "", "each k1's kind of motion (period, chaotic, quasi-periodic, steady, transient, failed)"),
    M("models.*.period", "", "each k1's period in slip onsets (0: none)"),
    M("models.*.exponent_1_s", "1/s", "each k1's largest transverse Lyapunov exponent"),
    M("models.*.exponent_se_1_s", "1/s", "its standard error over the windows"),
    M("models.*.exponent_spread_1_s", "1/s", "the spread of the windows' exponents"),
    M("models.*.settle_s", "s", "when each k1's motion became stationary (None: not seen)"),
    M("models.*.decided_s", "s", "when each k1's class was decided (its run stopped)"),
    M("models.*.n_slips", "", "slip onsets recorded per k1"),
    M("models.*.mean_belt_m_s", "m/s", "each k1's mean belt speed"),
    M("models.*.chaotic_bands_n_m", "N/m", "the unbroken runs of chaotic k1 (first, last)"),
    M("models.*.longest_chaotic_band_n_m", "N/m", "the longest of them"),
    M("models.*.chaos_ends", "", "where a chaotic band ends: last chaotic k1, the next k1 and its class"),
    M("models.*.chaos_starts", "", "where a chaotic band starts, as chaos_ends"),
    M("models.*.period_doublings_along_k1", "", "neighbouring k1 whose periods double"),
    M("models.*.failed_points", "", "k1 points whose run failed, with why"),
    M("setup.*", "", "the set-up: k1 range (N/m), duration (s), equations, start, belt speed (m/s), exciter (rad/s)"),
    M("resolution.*", "", "k1 points per model and step (N/m) against the paper's 5001 points of 0.001 N/m"),
    M("classifier.*", "", "the classifier's settings: windows, renormalisation, tolerances, least chaotic record (s)"),
    M("cost.*", "", "sweep wall time (s), points computed and resumed, points per s, mean simulated s per point"),
    M("engine", "", "exudyn or batched"),
    M("engine_check.max_x1_um", "µm", "batched engine against the Exudyn rig: largest x1 deviation over the first "
      "compare_s from the same start", "", True),
    M("engine_check.same_class", "", "check points where both engines give the same class", "", True),
    M("engine_check.*", "", "batched engine: its check against the Exudyn rig at sampled k1 (pointwise, class, "
      "exponent)"),
]

_ORBITS = [
    M("models.*.period_doublings_n_m", "N/m", "located period doublings of the continued orbits",
      "period doubling, then chaos ending at 85.7 (simplified), 84.55 N/m (full)", True),
    M("models.*.folds_n_m", "N/m", "located folds (saddle-node) of the continued orbits", "", True),
    M("models.*.stable_k1_n_m.*", "N/m", "per period, the k1 intervals with a stable orbit", "", True),
    M("models.*.paper_chaos_end_n_m", "N/m", "the paper's end of the chaotic range, by model"),
    M("models.*.seed_k1_n_m", "N/m", "the k1 whose settled runs start the branches"),
    M("models.*.branches.*", "", "each branch: period, seed, direction, k1 (N/m), period (s), stability, "
      "multipliers, slip onsets (m), why it stopped"),
    M("models.*.bifurcations.*", "", "each located bifurcation: kind, branch period, k1 (N/m), bracket, located"),
    M("models.*.failed_starts.*", "", "doubled branches that could not be started, with why"),
    M("models.*.failed_starts", "", "doubled branches that could not be started"),
    M("models.*.bifurcations", "", "the located bifurcations (none)"),
    M("diagram.*", "", "the brute-force diagram beneath (fig4-bifurcation, batched engine): k1, class, exponent"),
    M("diagram_setup.*", "", "its set-up, as fig4-bifurcation's"),
    M("cost.*", "s", "wall time of the diagram and of each model's continuation"),
]

_FRAME = [
    M("strongest_mode_hz", "Hz", "the mount mode that puts the strongest 200 Hz line into the pendulum laser", "",
      True),
    M("modes_meeting_target_hz", "Hz", "mount modes where the line is at least target_db above the floor with the "
      "exciter on and below it off", "present in case 2, absent in case 1", True),
    M("mode_hz", "Hz", "the mount modes run"),
    M("exciter_on.*_db", "dB", "case 2 (exciter on) per mode: the 200/100 Hz lines above the floor, arm and block "
      "lasers and noise-free"),
    M("exciter_off.*_db", "dB", "case 1 (exciter off) per mode: the same lines, the control"),
    M("exciter_*.block_dominant_hz", "Hz", "stick-slip fundamental per mode"),
    M("exciter_*.*_fraction", "-", "stick and contact-lost fractions per mode"),
    M("exciter_*.*_synchronous_amplitude_um", "µm", "motion synchronous with the rotor per mode"),
    M("target_db.*", "dB", "the line level a mode must reach with the exciter on, and stay below off"),
    M("setup.*", "", "frame mass (kg), damping ratio, duration and analysed window (s), exciter (Hz), mount"),
]

_LINE100 = [
    M("mechanisms.*.arm_laser_100hz_db", "dB", "per mechanism tried: the 100 Hz line above the floor in the arm "
      "laser", "a weak line near 100 Hz with the exciter on (Fig. 8)", True),
    M("mechanisms.*.mechanism", "", "the mechanism tried"),
    M("mechanisms.*_db", "dB", "per mechanism: the 200/100 Hz lines above the floor, arm and block, laser and "
      "noise-free"),
    M("mechanisms.*_um", "µm", "per mechanism: synchronous and 100 Hz amplitudes"),
    M("mechanisms.*_N", "N", "per mechanism: the 100 Hz amplitude of the normal force"),
    M("mechanisms.*.rotor_frequency_hz", "Hz", "per mechanism: the exciter rotor's mean frequency"),
    M("mechanisms.*", "", "per mechanism: stick-slip fundamental (Hz), stick and contact-lost fractions"),
    M("duration_s", "s", "simulated time per mechanism"),
    M("analysed_from_s", "s", "start of the analysed window"),
    M("paper", "", "what the paper shows"),
]

_READINGS = [
    M("paper.*", "", "the paper's values"),
    M("*_vs_project_percent.*", "%", "literal reading and rig against the project's reading"),
    M("sensitivity_percent.*", "%", "how much the figures move with the numerics alone: the project reference "
      "from a start one ulp away or at rtol 1e-10, the rig at half its step"),
    M("*.block_dominant_hz", "Hz", "stick-slip fundamental: project reading, printed (literal) reading, rig",
      "near 4 Hz (Figs. 7, 9)", True),
    M("*.block_mean_cycle_amplitude_mm", "mm", "mean cycle amplitude by reading", "1.223 mm (Fig. 5)", True),
    M("*.stick_fraction", "-", "stick fraction by reading"),
    M("*.static_y1_mm", "mm", "static pendulum deflection y1 by reading"),
    M("*.mean_normal_force_N", "N", "mean normal force by reading"),
    M("setup.*", "", "the set-up: case, duration and analysed window (s), the readings"),
]

#: Every experiment's measures (rig.readout): the eight cases, Fig. 4, the frame studies.
MEASURES = {**{f"case{n}": CASE_MEASURES for n in range(1, 9)}, "fig4-bifurcation": _FIG4, "fig4-orbits": _ORBITS,
            "frame-mode-sweep": _FRAME, "line-100hz": _LINE100, "reference-readings": _READINGS}
