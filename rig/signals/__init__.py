"""Signal analysis shared by all rigs, one topic per module (as in ``scipy.signal``).

Pure functions of sampled signals (numpy; ``scipy.signal`` only for the PSD, imported there:
the band-pass is written in numpy, as exact); results are small frozen dataclasses.
Sensor signals are normally sampled at 2000 Hz (Nyquist 1000 Hz), but every function takes
any uniform time grid ``t`` in seconds. Every public name is re-exported here:
``from rig import signals; signals.dominant_frequency(t, y, 0.5, 50.0)``.

* :mod:`rig.signals.spectra`: magnitude spectra, PSDs, spectrograms, the paper's two bands;
* :mod:`rig.signals.lines`: dominant frequencies, peaks, line levels and amplitudes, frequency
  tracks and steps;
* :mod:`rig.signals.filters`: the zero-phase band-pass;
* :mod:`rig.signals.peaks`: peaks by distance and prominence, the running median;
* :mod:`rig.signals.events`: stick phases, where stick-slip ends, settling, runs of a flag;
* :mod:`rig.signals.amplitudes`: cycle amplitudes, envelope growth;
* :mod:`rig.signals.sections`: Poincare sections and their period measures;
* :mod:`rig.signals._checks`: input checks and slicing.
"""
from rig.signals._checks import (
    UNIFORM_RTOL,
    sampling_rate,
    time_slice,
    validate_signal,
)
from rig.signals.amplitudes import AmplitudeStats, amplitude_range, envelope_slope
from rig.signals.events import StickStats, longest_run, settling_time, stick_phases, stick_slip_end
from rig.signals.filters import band_pass
from rig.signals.lines import (
    FrequencySteps,
    LineLevel,
    dominant_frequency,
    frequency_steps,
    frequency_track,
    line_amplitude,
    line_level_db,
    spectral_peaks,
)
from rig.signals.peaks import find_peaks, local_maxima, median_filter, prominences
from rig.signals.sections import distinct_count, map_multiplier, poincare_section, repeat_lag
from rig.signals.spectra import (
    SPECTROGRAM_CELLS,
    PaperSpectra,
    Spectrogram,
    Spectrum,
    default_window_s,
    detrend_linear,
    hann,
    magnitude_spectrum_db,
    next_fast_len,
    paper_spectra,
    psd,
    spectrogram_db,
)

__all__ = [
    'SPECTROGRAM_CELLS', 'Spectrum', 'Spectrogram', 'PaperSpectra', 'magnitude_spectrum_db', 'psd', 'hann',
    'next_fast_len', 'detrend_linear',
    'default_window_s', 'spectrogram_db', 'paper_spectra', 'FrequencySteps', 'LineLevel',
    'dominant_frequency', 'frequency_track', 'frequency_steps', 'spectral_peaks', 'line_level_db',
    'line_amplitude', 'band_pass', 'find_peaks', 'local_maxima', 'median_filter', 'prominences',
    'StickStats', 'stick_phases', 'stick_slip_end', 'settling_time',
    'longest_run', 'AmplitudeStats', 'envelope_slope', 'amplitude_range', 'poincare_section',
    'distinct_count', 'repeat_lag', 'map_multiplier', 'UNIFORM_RTOL', 'validate_signal', 'sampling_rate', 'time_slice',
]
