"""The largest Lyapunov exponent on textbook systems with known answers, and the classifier's
stated tests on constructed records."""
import math

import numba
import numpy as np
import pytest

from models.lyapunov import lyapunov_exponent
from models.motion_classes import ClassifySettings, classify, find_period, repeating_tail


@numba.njit
def _lorenz(c, s, out):
    out[0] = c[0] * (s[1] - s[0])
    out[1] = s[0] * (c[1] - s[2]) - s[1]
    out[2] = s[0] * s[1] - c[2] * s[2]


@numba.njit
def _oscillator(c, s, out):          # x'' + 2 zeta w x' + w^2 x = 0
    out[0] = s[1]
    out[1] = -2.0 * c[0] * c[1] * s[1] - c[1] * c[1] * s[0]


@pytest.mark.parametrize("transverse", [False, True])
def test_lorenz_largest_exponent_is_0_906(transverse):
    """Lorenz (sigma 10, rho 28, beta 8/3): lambda_1 = 0.9056 (Sprott 2003, to four figures)."""
    e, end = lyapunov_exponent(_lorenz, [10.0, 28.0, 8.0 / 3.0], [1.0, 1.0, 1.0], 0.01, 50.0, 10.0, 100, 0.1,
                               transverse=transverse)
    assert e.mean == pytest.approx(0.9056, abs=3 * e.standard_error + 0.01)
    assert e.standard_error < 0.02 and np.all(np.isfinite(end))


@pytest.mark.parametrize("transverse", [False, True])
def test_damped_oscillator_exponent_is_minus_zeta_omega(transverse):
    zeta, w = 0.05, 2.0
    h = math.pi / (100 * w)
    e, _ = lyapunov_exponent(_oscillator, [zeta, w], [1.0, 0.0], h, 1000 * h, 2000 * h, 10, 10 * h,
                             transverse=transverse)
    assert e.mean == pytest.approx(-zeta * w, rel=0.05)


def test_the_period_of_a_settling_section():
    s = ClassifySettings(tol_m=1e-6)
    orbit = np.array([1.0, 1.4, 0.7]) * 1e-2
    xs = np.tile(orbit, 10) + 1e-3 * 0.5 ** np.arange(30)          # a transient decaying onto period 3
    p, start = find_period(xs, s)
    assert p == 3 and np.all(1e-3 * 0.5 ** np.arange(start, 30) < 1e-6)
    assert repeating_tail(xs, 3, 1e-6) == start
    long = np.tile(np.linspace(0.01, 0.02, 16), 3)                 # period 16 needs its 48 points
    assert find_period(long, s)[0] == 16 and find_period(long[:-1], s)[0] == 0
    rng = np.random.default_rng(1)
    assert find_period(0.01 + 1e-3 * rng.random(200), s) == (0, 200)
    slow = 0.02 + 1e-5 * (-0.983) ** np.arange(60)                 # period 1 near a doubling: lag 2 repeats first
    assert repeating_tail(slow, 2, 1e-6) < 40 and repeating_tail(slow, 1, 1e-6) == 59
    assert find_period(slow, s)[0] == 1
    two = np.tile([0.02, 0.02001], 30) + 1e-7 * 0.9 ** np.arange(60)  # a true period 2 keeps its 10 um
    assert find_period(two, s)[0] == 2
    near = np.tile([0.02, 0.02001], 30) + 5e-7 * (-0.99) ** np.arange(60)   # ratios near 1, limit 10 um
    assert find_period(near, s)[0] == 2


def test_classes_from_constructed_records():
    s = ClassifySettings()
    rng = np.random.default_rng(2)
    t = np.arange(1.0, 240.0, 2.5)
    chaotic_w = 0.15 + 0.2 * rng.standard_normal(24)
    irregular = 0.01 + 1e-3 * rng.random(t.size)
    m = classify(irregular, t, chaotic_w, 10.0, 240.0, s, final=True)
    assert m.kind == "chaotic" and m.exponent > 0.05
    m = classify(irregular, t, -0.001 + 0.02 * rng.standard_normal(24), 10.0, 240.0, s, final=True)
    assert m.kind == "quasi-periodic"
    m = classify(irregular, t, 0.03 + 0.3 * rng.standard_normal(24), 10.0, 240.0, s, final=True)
    assert m.kind == "transient" and m.decided                     # exponent not known well enough
    periodic = np.where(t < 50, irregular, 0.012)
    m = classify(periodic, t, np.full(24, -0.3), 10.0, 240.0, s)
    assert (m.kind, m.period) == ("period", 1) and 50 <= m.settle_s < 53
    assert classify(periodic[t < 60], t[t < 60], np.full(6, -0.3), 10.0, 60.0, s).decided is False
    m = classify(np.zeros(0), np.zeros(0), np.full(4, -0.5), 10.0, 40.0, s)
    assert m.kind == "steady"
    assert classify(irregular[t < 100], t[t < 100], chaotic_w[:10], 10.0, 100.0, s).decided is False   # 120 s
