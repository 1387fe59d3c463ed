"""Signal analysis against synthetic signals whose answers are known in closed form."""
import math

import numpy as np
import pytest
from scipy import signal as ssig

from rig import signals as an

FS = 2000.0


def grid(duration_s, fs=FS):
    return np.arange(int(round(duration_s * fs))) / fs


def db(x):
    return 20 * math.log10(x)


def sawtooth(t, f_hz, amplitude):
    """Stick-slip-like sawtooth: slow rise over 80 % of the period, fast fall."""
    return amplitude * ssig.sawtooth(2 * np.pi * f_hz * t, width=0.8)


def stepped_sine(t, levels_hz, edges_s):
    """Phase-continuous sine whose frequency jumps between ``levels_hz`` at ``edges_s``."""
    f = np.select([t < e for e in edges_s] + [t >= edges_s[-1]], levels_hz[:-1] + levels_hz[-1:])
    return np.sin(2 * np.pi * np.cumsum(f) / FS)


# ---------------------------------------------------------------- sampling and errors
def test_sampling_rate_uniform_and_not():
    assert an.sampling_rate(grid(1.0)) == pytest.approx(FS, rel=1e-12)
    t = grid(1.0)
    t[500] += 0.1 / FS
    with pytest.raises(ValueError, match="not uniform"):
        an.sampling_rate(t)
    with pytest.raises(ValueError, match="increasing"):
        an.sampling_rate(grid(1.0)[::-1])
    with pytest.raises(ValueError, match="at least 2"):
        an.sampling_rate([0.0])


@pytest.mark.parametrize("call, message", [
    (lambda t, y: an.magnitude_spectrum_db([], []), "t is empty"),
    (lambda t, y: an.magnitude_spectrum_db(t, y[:-1]), "y has"),
    (lambda t, y: an.magnitude_spectrum_db(t, y, f_max=1500), "f_max = 1500"),
    (lambda t, y: an.spectrogram_db(t, y, f_max=1001), "f_max"),
    (lambda t, y: an.spectrogram_db(t, y, f_max=50, window_s=5.0), "window_s"),
    (lambda t, y: an.spectrogram_db(t, y, f_max=50, overlap=1.0), "overlap"),
    (lambda t, y: an.psd(t, np.where(t > 0.5, np.nan, y)), "NaN"),
    (lambda t, y: an.dominant_frequency(t, y, 20, 10), "f_max"),
    (lambda t, y: an.stick_phases(t, y, 0.0), "v_tol"),
    (lambda t, y: an.poincare_section(t, y, y, direction="sideways"), "direction"),
    (lambda t, y: an.line_level_db(an.magnitude_spectrum_db(t, y), 2000.0), "f_line"),
    (lambda t, y: an.amplitude_range(t, y, period_s=-1.0), "period_s"),
])
def test_bad_input_names_the_parameter(call, message):
    t = grid(2.0)
    y = np.sin(2 * np.pi * 5 * t)
    with pytest.raises(ValueError, match=message):
        call(t, y)


# ---------------------------------------------------------------- spectra
@pytest.mark.parametrize("f0", [123.4, 123.45, 7.33])
def test_sine_level_and_frequency(f0):
    """A sine of amplitude A shows 20 log10 A: exactly on a bin, within the Hann scalloping
    loss (1.42 dB) between bins, within 0.4 dB after interpolation."""
    t = grid(10.0)
    amplitude = 0.37
    y = amplitude * np.sin(2 * np.pi * f0 * t + 0.3) + 0.05  # offset removed by the detrend
    spec = an.magnitude_spectrum_db(t, y)
    assert spec.kind == "magnitude" and spec.freqs_hz[-1] == pytest.approx(1000.0)
    assert spec.resolution_hz == pytest.approx(0.1)
    peak = np.max(spec.level_db)
    assert db(amplitude) - 1.43 <= peak <= db(amplitude) + 1e-6
    line = an.line_level_db(spec, f0)
    assert line.level_db == pytest.approx(db(amplitude), abs=0.4)
    assert an.dominant_frequency(t, y, 1.0, 500.0) == pytest.approx(f0, abs=0.005)
    # the 0.05 offset is removed by the detrend (only window leakage remains at 0 Hz)
    assert spec.level_db[0] < db(0.05) - 20


def test_averaged_spectrum_keeps_the_sine_scale_and_band_limit():
    t = grid(20.0)
    y = 2e-3 * np.sin(2 * np.pi * 200.0 * t)
    spec = an.magnitude_spectrum_db(t, y, f_max=50.0 * 10, segment_s=1.0)
    assert spec.freqs_hz[-1] <= 500.0 and spec.resolution_hz == pytest.approx(1.0)
    assert np.max(spec.level_db) == pytest.approx(db(2e-3), abs=1e-6)
    assert spec.linear.max() == pytest.approx(2e-3, rel=1e-6)


def test_psd_integrates_to_variance_of_white_noise():
    rng = np.random.default_rng(3)
    t = grid(40.0)
    sigma = 0.2
    y = sigma * rng.normal(size=t.size)
    p = an.psd(t, y)
    assert p.kind == "psd"
    assert np.trapezoid(p.linear, p.freqs_hz) == pytest.approx(sigma ** 2, rel=0.05)
    # flat one-sided density 2 sigma^2 / fs
    assert np.median(p.level_db) == pytest.approx(10 * math.log10(2 * sigma ** 2 / FS), abs=0.5)


def test_psd_peaks_of_a_periodic_response():
    """LuGre-style check: harmonics at 1.67, 3.33, 5.00 Hz are found in the PSD."""
    t = grid(60.0)
    f1 = 100.0 / 60.0
    y = sum(np.sin(2 * np.pi * k * f1 * t) / k for k in (1, 2, 3))
    p = an.psd(t, y, f_max=10.0)
    peaks, _ = ssig.find_peaks(p.level_db, prominence=20)
    peaks = peaks[p.freqs_hz[peaks] > 0.5]  # the per-segment detrend leaves a bump near 0 Hz
    assert np.allclose(p.freqs_hz[peaks][:3], [f1, 2 * f1, 3 * f1], atol=p.resolution_hz)


def test_spectrogram_high_and_low_band():
    t = grid(8.0)
    amplitude = 1e-4
    y = amplitude * np.sin(2 * np.pi * 200.0 * t) + 1e-3 * np.sin(2 * np.pi * 4.0 * t)
    high = an.spectrogram_db(t, y, f_max=1000.0)
    assert high.window_s == pytest.approx(0.1) and high.resolution_hz == pytest.approx(10.0)
    assert high.level_db.shape == (len(high.freqs_hz), len(high.times_s))
    times, track = an.frequency_track(high, 100.0, 1000.0)
    assert np.allclose(track, 200.0, atol=0.5)
    assert np.all(np.diff(times) > 0) and times[0] > 0 and times[-1] < 8.0
    i200 = np.argmin(np.abs(high.freqs_hz - 200.0))
    assert np.median(high.level_db[i200]) == pytest.approx(db(amplitude), abs=0.1)

    low = an.spectrogram_db(t, y, f_max=50.0)
    assert low.window_s == pytest.approx(2.0) and low.resolution_hz == pytest.approx(0.5)
    assert low.freqs_hz[-1] <= 50.0
    _, track_low = an.frequency_track(low, 1.0, 50.0)
    assert np.allclose(track_low, 4.0, atol=0.05)


def test_spectrogram_default_window_shrinks_for_short_records():
    t = grid(2.0)
    spec = an.spectrogram_db(t, np.sin(2 * np.pi * 10 * t), f_max=50.0)
    assert spec.window_s == pytest.approx(0.5)
    assert len(spec.times_s) >= 4


def test_frequency_track_masks_columns_without_a_line():
    t = grid(10.0)
    rng = np.random.default_rng(0)
    y = np.where(t < 5.0, np.sin(2 * np.pi * 8.0 * t), 0.0) + 1e-3 * rng.normal(size=t.size)
    spec = an.spectrogram_db(t, y, f_max=50.0, window_s=1.0)
    times, track = an.frequency_track(spec, 1.0, 50.0, min_above_median_db=20.0)
    assert np.allclose(track[times < 4.0], 8.0, atol=0.1)
    assert np.all(np.isnan(track[times > 6.0]))


# ---------------------------------------------------------------- frequency steps
def test_frequency_steps_finds_the_sweep_plateaus():
    """12 -> 10 -> 4 Hz steps (the paper's Fig. 13 claim) are found with their times."""
    t = grid(20.0)
    y = stepped_sine(t, [12.0, 10.0, 4.0], [6.0, 12.0])
    spec = an.spectrogram_db(t, y, f_max=50.0)
    steps = an.frequency_steps(*an.frequency_track(spec, 1.0, 30.0))
    assert np.allclose(steps.levels_hz, [12.0, 10.0, 4.0], atol=0.1)
    assert np.allclose(steps.spans_s[:, 0], [0.0, 6.0, 12.0], atol=1.6)
    assert np.allclose(steps.spans_s[:, 1], [6.0, 12.0, 20.0], atol=1.6)
    assert np.all(np.abs(steps.slopes_hz_per_s) < 0.02)
    assert np.all(steps.durations_s > 3.0)


def test_frequency_steps_of_a_linear_ramp_show_the_ramp_slope():
    """A linear chirp 12 -> 4 Hz in 20 s has no true plateau: whatever pieces the greedy cut
    returns carry the sweep rate (-0.4 Hz/s), not ~0."""
    t = grid(20.0)
    y = ssig.chirp(t, f0=12.0, t1=20.0, f1=4.0, method="linear")
    spec = an.spectrogram_db(t, y, f_max=50.0)
    steps = an.frequency_steps(*an.frequency_track(spec, 1.0, 30.0))
    assert len(steps.levels_hz) >= 3
    assert np.all(steps.slopes_hz_per_s < -0.2)  # a true step has |slope| < 0.02
    assert np.median(steps.slopes_hz_per_s) == pytest.approx(-0.4, abs=0.02)
    assert np.all(np.diff(steps.levels_hz) < 0)


def test_frequency_steps_ignore_spikes_and_nan():
    times = np.arange(100) * 0.1
    freqs = np.where(times < 5.0, 6.0, 3.0)
    freqs[20] = 40.0  # a single wrong column
    freqs[70:73] = np.nan
    steps = an.frequency_steps(times, freqs, tol_hz=0.3, min_duration_s=1.0)
    assert np.allclose(steps.levels_hz, [6.0, 3.0])
    assert steps.spans_s[0, 0] == 0.0 and steps.spans_s[1, 1] == pytest.approx(9.9)


# ---------------------------------------------------------------- stick phases
def velocity_with_sticks(t, sticks, v_slip=-0.05):
    v = np.full_like(t, v_slip)
    for a, b in sticks:
        v[(t >= a) & (t < b)] = 0.0
    return v


def test_stick_phases_known_intervals():
    t = grid(4.0)
    sticks = [(0.5, 1.0), (2.0, 2.3), (3.0, 3.4)]
    st = an.stick_phases(t, velocity_with_sticks(t, sticks), v_tol=1e-3)
    assert st.n_sticks == 3 and not st.truncated.any()
    assert np.allclose(st.intervals, sticks, atol=1.0 / FS)
    assert st.mean_stick_s == pytest.approx(np.mean([0.5, 0.3, 0.4]), abs=1.0 / FS)
    assert st.stick_fraction == pytest.approx(1.2 / t[-1], abs=3.0 / FS)


def test_stick_phases_interpolate_the_crossing():
    t = grid(1.0)
    v = 1.0 - np.abs(2 * t - 1.0)  # 0 -> 1 -> 0: stick at both edges below 0.1
    st = an.stick_phases(t, v - 0.0, v_tol=0.1)
    assert st.n_sticks == 2 and st.truncated.all()
    assert np.allclose(st.intervals, [(0.0, 0.05), (0.95, t[-1])], atol=1e-9)
    assert st.mean_stick_s == pytest.approx(0.05 - 0.5 / FS, abs=1e-6)


def test_stick_phases_edges_and_degenerate_cases():
    t = grid(3.0)
    st = an.stick_phases(t, velocity_with_sticks(t, [(0.0, 0.4), (1.0, 1.2), (2.8, 3.1)]), 1e-3)
    assert st.n_sticks == 3
    assert st.truncated.tolist() == [True, False, True]
    assert st.intervals[0, 0] == 0.0 and st.intervals[-1, 1] == t[-1]
    assert st.mean_stick_s == pytest.approx(0.2, abs=1.0 / FS)  # the complete one only

    all_stick = an.stick_phases(t, np.zeros_like(t), 1e-3)
    assert all_stick.stick_fraction == 1.0 and all_stick.n_sticks == 1
    assert all_stick.mean_stick_s == pytest.approx(t[-1])

    no_stick = an.stick_phases(t, np.full_like(t, 0.1), 1e-3)
    assert no_stick.stick_fraction == 0.0 and no_stick.n_sticks == 0
    assert math.isnan(no_stick.mean_stick_s) and no_stick.intervals.shape == (0, 2)


def test_stick_phases_min_duration_drops_zero_passes():
    t = grid(2.0)
    v = 0.1 * np.sin(2 * np.pi * 2.0 * t + 0.1)  # passes through zero, never sticks
    assert an.stick_phases(t, v, 1e-3).n_sticks > 0
    assert an.stick_phases(t, v, 1e-3, min_duration_s=0.01).n_sticks == 0


# ---------------------------------------------------------------- amplitudes
def test_sawtooth_amplitude_stats():
    t = grid(10.0)
    amplitude = 1.223e-3  # the paper's Fig. 5 "average amplitude" [m]
    y = sawtooth(t, 4.0, amplitude) + 2e-3
    stats = an.amplitude_range(t, y, f_max=50.0)
    assert stats.period_s == pytest.approx(0.25, rel=1e-3)
    assert stats.n_cycles == 38  # minima at 0.25 k s, k = 1..39 (the edge at t = 0 is none)
    assert stats.mean_cycle_amplitude == pytest.approx(amplitude, rel=2e-3)
    assert stats.mean_cycle_peak_to_peak == pytest.approx(2 * amplitude, rel=2e-3)
    assert stats.std_cycle_amplitude < 1e-3 * amplitude
    assert stats.peak_to_peak == pytest.approx(2 * amplitude, rel=1e-3)
    assert stats.robust_range == pytest.approx(2 * amplitude, rel=0.02)


def test_amplitude_spread_and_ripple():
    """Alternating tooth heights give the known spread; a 200 Hz ripple and noise cut no
    extra cycles."""
    t = grid(10.0)
    rng = np.random.default_rng(5)
    heights = np.where(np.floor(4.0 * t) % 2 == 0, 1.0e-3, 0.6e-3)
    y = heights * (ssig.sawtooth(2 * np.pi * 4.0 * t, width=0.8) + 1)
    y += 3e-5 * np.sin(2 * np.pi * 200.0 * t) + 5e-6 * rng.normal(size=t.size)
    stats = an.amplitude_range(t, y, f_max=50.0)
    assert stats.n_cycles == 38
    # each cycle (minimum to minimum) rises with one height and falls with the next, so the
    # half-heights are 1.0 mm (rise 2 mm) or 0.6 mm (rise 1.2 mm) alternately
    assert stats.mean_cycle_amplitude == pytest.approx(0.8e-3, rel=0.03)
    assert stats.std_cycle_amplitude == pytest.approx(0.2e-3, rel=0.1)
    assert stats.cycle_variation == pytest.approx(0.25, rel=0.12)


# ---------------------------------------------------------------- spectral line
SIGMA = 1.0


def line_over_noise(snr_db, f_line=200.0, seed=11):
    """White noise of std SIGMA plus a line whose peak is ``snr_db`` above the floor of a
    1 s Hann-averaged amplitude spectrum (noise per bin: 4 sigma^2 ENBW / fs)."""
    t = grid(40.0)
    enbw = 1.5  # Hann, 1 s segment
    amplitude = 10 ** (snr_db / 20) * math.sqrt(4 * SIGMA ** 2 * enbw / FS) if snr_db else 0.0
    rng = np.random.default_rng(seed)
    return t, amplitude * np.sin(2 * np.pi * f_line * t) + SIGMA * rng.normal(size=t.size)


def test_line_level_above_floor_matches_snr():
    t, y = line_over_noise(20.0)
    line = an.line_level_db(an.magnitude_spectrum_db(t, y, segment_s=1.0), 200.0)
    assert line.above_floor_db == pytest.approx(20.0, abs=1.0)
    assert line.f_peak == pytest.approx(200.0, abs=0.2)
    assert line.floor_db == pytest.approx(10 * math.log10(4 * 1.5 / FS), abs=0.5)


def test_absent_line_reads_about_zero_db():
    t, y = line_over_noise(0.0)
    line = an.line_level_db(an.magnitude_spectrum_db(t, y, segment_s=1.0), 200.0)
    assert -0.5 < line.above_floor_db < 2.0
    # a single FFT reads the highest of many noise bins: positive, as documented
    single = an.line_level_db(an.magnitude_spectrum_db(t, y), 200.0)
    assert 5.0 < single.above_floor_db < 14.0


# ---------------------------------------------------------------- Poincaré section
def test_poincare_section_on_a_sine():
    f0 = 3.0
    t = grid(5.0)
    x = np.sin(2 * np.pi * f0 * t)
    a = -(2 * np.pi * f0) ** 2 * x  # acceleration, crosses 0 from above at phase 2 pi k
    t_i, x_i = an.poincare_section(t, x, a)
    assert len(t_i) == 14  # k = 1..14 (t = 0 starts at zero, not from above)
    assert np.allclose(t_i, np.arange(1, 15) / f0, atol=1e-9)
    assert np.allclose(x_i, 0.0, atol=1e-9)
    # the velocity section: x at the top of each swing
    t_v, x_v = an.poincare_section(t, x, np.cos(2 * np.pi * f0 * t))
    assert len(t_v) == 15 and np.allclose(x_v, 1.0, atol=1e-5)
    # a level crossing from below, and both directions, with two recorded quantities
    t_u, xy = an.poincare_section(t, np.column_stack([x, 2 * x]), x, direction="up", level=0.5)
    assert np.allclose(xy, [0.5, 1.0], atol=1e-4)
    assert np.allclose(t_u, (np.arange(15) + 1 / 12) / f0, atol=1e-5)
    assert len(an.poincare_section(t, x, x, direction="both", level=0.5)[0]) == 30


# ---------------------------------------------------------------- section sequences
def test_period_measures_on_known_sequences():
    tol = 1e-5
    period2 = np.tile([0.020, 0.021], 10) + 1e-7 * np.arange(20)   # drift far below tol
    assert an.distinct_count(period2, tol) == 2 and an.repeat_lag(period2, tol) == 2
    period3 = np.tile([0.010, 0.012, 0.011], 8)
    assert an.distinct_count(period3, tol) == 3 and an.repeat_lag(period3, tol) == 3
    assert an.repeat_lag(np.full(12, 0.02), tol) == 1
    chaotic = 0.02 + 1e-3 * np.random.default_rng(1).random(30)
    assert an.repeat_lag(chaotic, tol) == 0 and an.distinct_count(chaotic, tol) > 20
    assert an.repeat_lag([0.02, 0.02], tol) == 0 and an.distinct_count([], tol) == 0


def test_map_multiplier_and_longest_run():
    tol = 1e-5
    assert an.map_multiplier(np.tile([0.020, 0.021], 6), tol) == pytest.approx(-1.0)
    settling = 0.02 + 1e-3 * 0.5 ** np.arange(12)               # x[i+1] - x* = 0.5 (x[i] - x*)
    assert an.map_multiplier(settling) == pytest.approx(0.5)
    assert an.map_multiplier(np.full(8, 0.02), tol) == 0.0 and math.isnan(an.map_multiplier([1.0, 2.0, 3.0]))
    assert an.longest_run([False, True, True, False, True, True, True, False]) == (4, 6)
    assert an.longest_run([True, True, False, True, True]) == (0, 1)  # the first on a tie
    assert an.longest_run([False, False]) is None and an.longest_run([]) is None


# ---------------------------------------------------------------- growth and settling
def test_envelope_slope_reads_the_growth_rate():
    t = grid(10.0)
    carrier = np.sin(2 * np.pi * 20.0 * t)
    assert an.envelope_slope(t, np.exp(0.3 * t) * carrier, 10.0) == pytest.approx(0.3, rel=0.02)
    assert an.envelope_slope(t, np.exp(-0.2 * t) * carrier, 10.0) == pytest.approx(-0.2, rel=0.02)
    assert abs(an.envelope_slope(t, carrier, 10.0)) < 1e-3
    assert an.envelope_slope(t, np.zeros_like(t), 10.0) == -math.inf


def test_settling_time_of_a_first_order_step():
    t, tau = grid(1.0), 0.05
    y = 1.0 - np.exp(-t / tau)
    assert an.settling_time(t, y, 1.0) == pytest.approx(tau * math.log(50.0), abs=1.0 / FS)
    assert an.settling_time(t, np.ones_like(t), 1.0) == 0.0


# ---------------------------------------------------------------- helpers
def test_time_slice():
    t = grid(40.0)
    y = np.sin(2 * np.pi * 4.0 * t) + 0.1 * np.sin(2 * np.pi * 200.0 * t)
    ts, ys = an.time_slice(t, y, t_start=15.0)
    assert ts[0] == pytest.approx(15.0) and ts.size == ys.size == t.size - 30000
    with pytest.raises(ValueError, match="t_start"):
        an.time_slice(t, y, t_start=50.0)


def test_stick_phases_follow_a_varying_threshold():
    """A threshold array (a fraction of a swept belt speed) is followed sample by sample."""
    t = grid(2.0)
    v = np.full_like(t, 2e-3)
    tol = np.where(t < 1.0, 1e-3, 3e-3)
    st = an.stick_phases(t, v, tol)
    assert st.n_sticks == 1 and st.truncated.tolist() == [True]
    assert st.intervals[0] == pytest.approx([1.0 - 0.5 / FS, t[-1]], abs=1e-9)
    with pytest.raises(ValueError, match="v_tol"):
        an.stick_phases(t, v, tol[:-1])
    with pytest.raises(ValueError, match="v_tol"):
        an.stick_phases(t, v, tol - 2e-3)


def test_spectral_peaks_read_the_magnitude_plot():
    t = grid(20.0)
    y = 1.0 * np.sin(2 * np.pi * 4.0 * t) + 0.3 * np.sin(2 * np.pi * 6.0 * t) \
        + 0.1 * np.sin(2 * np.pi * 8.1 * t)
    freqs, levels = an.spectral_peaks(an.magnitude_spectrum_db(t, y), 1.0, 50.0, n=3)
    assert np.allclose(freqs, [4.0, 6.0, 8.1], atol=0.01)
    assert np.allclose(levels, [db(1.0), db(0.3), db(0.1)], atol=0.4)


def test_paper_spectra_and_stick_and_amplitude_figures():
    t = grid(6.0)
    y = np.sin(2 * np.pi * 4.0 * t)
    spectra = an.paper_spectra(t, y)
    assert (spectra.high_hz, spectra.low_hz) == (1000.0, 50.0)
    assert spectra.high.freqs_hz[-1] == 1000.0 and spectra.low.freqs_hz[-1] == 50.0
    assert spectra.spectrum.freqs_hz[-1] == 1000.0
    sticks = an.stick_phases(t, np.sin(2 * np.pi * 1.0 * t), 0.1)
    assert sticks.n_sticks == len(sticks.durations_s) == len(sticks.intervals) == 13
    assert isinstance(sticks.stick_fraction, float)
    amp = an.amplitude_range(t, y)
    assert amp.n_cycles == 23 and amp.mean_cycle_peak_to_peak == pytest.approx(2.0, rel=1e-3)


def test_line_against_neighbours_in_a_harmonic_comb_and_in_noise():
    """Stick-slip harmonics (every 3.13 Hz) put a peak in any window around 200 Hz: the floor
    comparison reads it, the neighbour comparison does not; a real line stands out in both."""
    t = grid(20.0)
    comb = sawtooth(t, 3.13, 1.0)
    spec = an.magnitude_spectrum_db(t, comb)
    absent = an.line_level_db(spec, 200.0)
    assert absent.above_floor_db > 10.0
    assert abs(absent.above_neighbours_db) < 2.0
    harmonic = np.max(spec.level_db[(spec.freqs_hz > 190) & (spec.freqs_hz < 210)])
    amplitude = 10 ** ((harmonic + 20.0) / 20)  # a line 20 dB above the harmonics
    present = an.line_level_db(an.magnitude_spectrum_db(
        t, comb + amplitude * np.sin(2 * np.pi * 200.0 * t)), 200.0)
    assert present.f_peak == pytest.approx(200.0, abs=0.01)
    assert present.above_neighbours_db == pytest.approx(20.0, abs=1.5)

    t, noise = line_over_noise(0.0)
    single = an.line_level_db(an.magnitude_spectrum_db(t, noise), 200.0)
    assert abs(single.above_neighbours_db) < 2.0


def test_amplitude_of_a_drifting_sawtooth():
    """A slow drift larger than the tooth (the belt sweep moves the equilibrium) neither sets
    the period nor changes the per-cycle amplitude by more than its rise over one cycle."""
    t = grid(20.0)
    y = sawtooth(t, 4.0, 1.223) + 3.0 * (t / 20.0) ** 2
    stats = an.amplitude_range(t, y)
    assert stats.period_s == pytest.approx(0.25, rel=1e-3)
    assert stats.n_cycles == 78
    assert stats.mean_cycle_amplitude == pytest.approx(1.223, rel=0.03)


# ---------------------------------------------------------------- a line under stick-slip, the end of stick-slip
def test_band_passed_amplitude_of_a_line_under_a_large_slow_sawtooth():
    """A 1 um line at 200 Hz under a 1.25 mm, 3.1 Hz sawtooth (a stick-slip cycle, its harmonics
    1.6 Hz either side of the line): within 2 % -- where a plain lock-in over the record reads
    the sawtooth's leakage, not the line."""
    t = grid(8.0)
    theta = 2 * np.pi * 200.0 * t + 0.4          # e.g. the rotor angle that makes the line
    y = sawtooth(t, 3.1, 1.25e-3) + 1e-6 * np.cos(theta)
    assert an.line_amplitude(t, y, 200.0, phase=theta) == pytest.approx(1e-6, rel=0.02)
    assert an.line_amplitude(t, y, 200.0) == pytest.approx(1e-6, rel=0.02)    # phase 2 pi f t: the same line
    plain = 2 * abs(np.mean((y - y.mean()) * np.exp(-1j * theta)))
    assert abs(plain - 1e-6) > 0.1e-6          # the leakage this measure removes
    kept = an.band_pass(t, y, 150.0, 250.0)     # the line and the sawtooth's harmonics near it
    assert np.max(np.abs(kept)) < 1e-5 < 1e-3 < np.ptp(y) / 2
    with pytest.raises(ValueError, match="inside the band"):
        an.line_amplitude(t, y, 200.0, band_hz=(250.0, 300.0))
    with pytest.raises(ValueError, match="Nyquist"):
        an.band_pass(t, y, 150.0, 1000.0)


def _stick_slip_then(t, t_end, after):
    """V_rel of a stick-slip cycle at 3 Hz (slips of 30 mm/s) until ``t_end``, then ``after``."""
    cycles = np.where(np.sin(2 * np.pi * 3.0 * t) > 0.5, 0.03, 0.0)
    return np.where(t < t_end, cycles, after)


def test_stick_slip_end_where_the_last_slip_ends():
    t = grid(20.0)
    tol = 0.007
    last_slip_end = 10.0 - 1 / 3 + 5 / 36          # the last slip before 10 s ends here
    ringing = 0.009 * np.exp(-(t - 10.0) / 0.5) * np.sin(2 * np.pi * 10.0 * t)   # grazes the threshold
    v = _stick_slip_then(t, 10.0, ringing)
    assert np.max(np.abs(ringing[(t > 10.0) & (t < 10.5)])) > tol            # it would count as a slip
    assert an.stick_slip_end(t, v, tol, 2e-3) == pytest.approx(last_slip_end, abs=2e-3)
    # ... or into steady sliding: it ends where the last stick phase ends
    slide = _stick_slip_then(t, 10.0, 0.02)
    assert an.stick_slip_end(t, slide, tol, 2e-3) == pytest.approx(10.0, abs=2e-3)      # a stick until 10 s
    # still going at the end of the record, or no stick-slip at all
    assert an.stick_slip_end(t, _stick_slip_then(t, 30.0, 0.0), tol, 2e-3) == t[-1]
    assert an.stick_slip_end(t, np.zeros_like(t), tol) == t[0]
    assert an.stick_slip_end(t, np.full_like(t, 0.02), tol) == t[0]


def test_frequency_track_ends_where_stick_slip_ends():
    t = grid(20.0)
    v = _stick_slip_then(t, 10.0, 0.0)
    x = np.where(t < 10.0, np.sin(2 * np.pi * 3.0 * t), 0.0) + 0.2 * np.sin(2 * np.pi * 1.2 * t)  # creep after
    sg = an.spectrogram_db(t, x, f_max=50.0, window_s=1.0)
    end = an.stick_slip_end(t, v, 0.007, 2e-3)
    times, f = an.frequency_track(sg, 1.0, 50.0, until_s=end)
    assert np.all(np.isnan(f[times + 0.5 > end])) and np.isfinite(f[times + 0.5 <= end]).all()
    assert np.nanmedian(f) == pytest.approx(3.0, abs=0.3)
    _, everything = an.frequency_track(sg, 1.0, 50.0)
    assert np.nanmin(everything) < 1.5                              # without the end: the creep's 1.2 Hz


def test_line_level_on_a_falling_spectrum_stays_in_its_window():
    """No line, a spectrum falling through the window (the floor of a stick-slip record): the
    window's highest bin is its edge, not a peak; the level is that bin's, the frequency in the
    window (a parabola through three nearly collinear levels once put it at -74 Hz, 24 dB up)."""
    f = np.arange(0.0, 1000.0, 1000.0 / 600)
    spec = an.Spectrum(f, -130.0 - 0.25 * f - 1e-6 * f**2, "magnitude", 2.5)   # falls, ever so slightly bent
    line = an.line_level_db(spec, 100.0, half_width_hz=3.0, floor_band_hz=40.0)
    assert 97.0 <= line.f_peak <= 103.0 and abs(line.above_floor_db) < 1.0


# ------------------------------------------- numpy in place of scipy.signal: the same numbers
def test_peaks_and_median_are_scipy_signals():
    """find_peaks (distance, prominence) and median_filter give scipy.signal's indices and values,
    on random signals with flat tops and ties (small integers) and without."""
    rng = np.random.default_rng(7)
    for trial in range(600):
        n = int(rng.integers(1, 200))
        x = rng.integers(0, 4, n).astype(float) if trial % 2 else rng.standard_normal(n)
        kw = {"distance": float(rng.uniform(1, 15))} if trial % 3 else {}
        kw.update({"prominence": float(rng.uniform(0, 1.5))} if trial % 4 else {})
        assert np.array_equal(an.find_peaks(x, **kw), ssig.find_peaks(x, **kw)[0]), (trial, kw)
        k = 2 * int(rng.integers(0, 4)) + 1
        if n >= k:
            assert np.array_equal(an.median_filter(x, k), ssig.medfilt(x, k)), (trial, k)


def test_windows_detrend_and_spectrogram_are_scipy_signals():
    rng = np.random.default_rng(8)
    for n in (1, 2, 7, 200, 4000):
        assert np.array_equal(an.hann(n), ssig.get_window("hann", n, fftbins=True))
    from scipy import fft as sfft
    assert all(an.next_fast_len(n) == sfft.next_fast_len(n, real=True) for n in range(1, 5000))
    y = rng.standard_normal(3001) + np.linspace(0.0, 5.0, 3001)
    np.testing.assert_allclose(an.detrend_linear(y), ssig.detrend(y, type="linear"), rtol=0, atol=1e-13)
    t = grid(6.0)
    y = 1e-3 * np.sin(2 * np.pi * 3.3 * t) + 1e-6 * rng.standard_normal(t.size)
    sg = an.spectrogram_db(t, y, f_max=50.0)
    nseg = int(round(sg.window_s * FS))
    f, times, mag = ssig.spectrogram(y, fs=FS, window=ssig.get_window("hann", nseg), nperseg=nseg,
                                     noverlap=int(round(0.75 * nseg)), detrend="constant", scaling="spectrum",
                                     mode="magnitude")
    mag[1:] *= 2.0
    keep = f <= 50.0
    np.testing.assert_allclose(sg.level_db, 20 * np.log10(mag[keep]), rtol=1e-12)
    assert np.array_equal(sg.times_s, times) and np.array_equal(sg.freqs_hz, f[keep])
