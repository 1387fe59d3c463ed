"""The numpy band-pass (rig.signals.filters) against scipy.signal's design and zero-phase run."""
import numpy as np
import pytest
from scipy import signal

from rig.signals import band_pass
from rig.signals.filters import butter_band_pass_sections

FS = 2000.0
T = np.arange(0.0, 5.0, 1 / FS)
RNG = np.random.default_rng(7)
# a stick-slip-like slow motion of millimetres with an offset, a micrometre line, noise
Y = 2e-3 + 1e-3 * np.sin(2 * np.pi * 3.1 * T) + 1e-6 * np.sin(2 * np.pi * 200 * T) + 1e-7 * RNG.standard_normal(len(T))


def _scipy(y, lo, hi, order, fs=FS):
    return signal.sosfiltfilt(signal.butter(order, [lo, hi], btype="bandpass", fs=fs, output="sos"), y)


@pytest.mark.parametrize("lo, hi, order", [(141.0, 283.0, 4), (90.0, 110.0, 2), (180.0, 220.0, 1),
                                           (150.0, 250.0, 6)])
def test_narrow_bands_equal_scipy_to_its_own_round_off(lo, hi, order):
    # scipy against itself with its sections in the other order differs by ~8e-16 of |y| here
    diff = np.max(np.abs(band_pass(T, Y, lo, hi, order) - _scipy(Y, lo, hi, order)))
    assert diff <= 5e-15 * np.max(np.abs(Y))


@pytest.mark.parametrize("lo, hi, order", [(10.0, 283.0, 4), (5.0, 900.0, 3), (400.0, 990.0, 3)])
def test_wide_bands_equal_scipy_to_round_off(lo, hi, order):
    # poles near z = 1 or -1: scipy's own section orders differ by 1-4e-14 of |y|, the blocks
    # by 1e-13 to 1e-12
    diff = np.max(np.abs(band_pass(T, Y, lo, hi, order) - _scipy(Y, lo, hi, order)))
    assert diff <= 5e-12 * np.max(np.abs(Y))


def test_sections_are_the_same_filter_as_scipys():
    sos = butter_band_pass_sections(4, 141.0 / 1000, 283.0 / 1000)
    ref = signal.butter(4, [141.0, 283.0], btype="bandpass", fs=FS, output="sos")
    f = np.linspace(1.0, 999.0, 500)
    mine, theirs = (np.abs(signal.sosfreqz(s, worN=f, fs=FS)[1]) for s in (sos, ref))
    assert np.max(np.abs(mine - theirs)) < 1e-12


def test_another_sample_rate_and_a_length_not_a_whole_number_of_blocks():
    t = np.arange(0.0, 1.0173, 1 / 1000.0)
    y = np.cos(2 * np.pi * 200 * t) + 0.1 * t
    diff = np.max(np.abs(band_pass(t, y, 190.0, 210.0) - _scipy(y, 190.0, 210.0, 4, fs=1000.0)))
    assert diff <= 1e-14


def test_a_signal_too_short_for_the_edges_is_refused_naming_the_need():
    t = np.arange(27) / FS
    with pytest.raises(ValueError, match="needs more than 27"):
        band_pass(t, np.ones(27), 141.0, 283.0)
    assert band_pass(np.arange(28) / FS, np.ones(28), 141.0, 283.0).shape == (28,)
