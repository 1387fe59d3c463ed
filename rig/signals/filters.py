"""Filters: a zero-phase band-pass that keeps one band of a signal (a line under a large
slow motion, say) and drops the rest.

Written in numpy, not with ``scipy.signal`` (whose import, with the ``scipy.stats`` it pulls
in, cost a run half a second of CPU): the same Butterworth design and the same forward-backward
run as ``scipy.signal.butter(..., output="sos")`` and ``sosfiltfilt`` (odd extension of
3 (2 order + 1) samples at each end, each pass started from the steady state of its first
sample), so the output is theirs to round-off (``tests/test_signal_filters.py`` checks it
against scipy: within 1e-15 of the signal's size for a band of an octave or so, as scipy
against itself with its sections in another order; 1e-13 to 1e-12 for a band of a decade or one
that reaches Nyquist, where scipy's own orders differ by 1e-14). The recursion runs in blocks of
:data:`BLOCK` samples: within a block the output is a matrix product with the filter's
impulse response, between blocks the filter's state is carried on (an exact rewriting of the
sample-by-sample recursion, in numpy's matrix products instead of a Python loop).
"""
from __future__ import annotations

import numpy as np

from rig.signals._checks import _check_band, sampling_rate, validate_signal

#: Samples per block of the filter's recursion (the matrix products grow with it, the
#: Python loop over blocks shrinks).
BLOCK = 128


def band_pass(t, y, f_low, f_high, order: int = 4) -> np.ndarray:
    """``y`` band-passed to ``[f_low, f_high]`` (Hz), with no phase shift.

    A Butterworth band-pass of ``order`` (per edge; its slopes fall at 20 ``order`` dB per
    decade outside the band) run forward and backward (as ``scipy.signal.sosfiltfilt``), so
    the band's lines keep their amplitude and phase. Outside the band the attenuation is
    squared by the two passes: with ``order = 4`` a 3 Hz stick-slip cycle of millimetres
    leaves well under a nanometre in a 141-283 Hz band.

    Parameters
    ----------
    t, y : array_like
        Uniform sample times (s) and the signal (any unit), longer than 3 (2 order + 1) samples.
    f_low, f_high : float
        Band edges (Hz), 0 < f_low < f_high < Nyquist.
    order : int
        Butterworth order (>= 1).

    Returns
    -------
    ndarray
        The filtered signal, same unit and length as ``y``.

    >>> t = np.arange(0, 2, 1 / 2000)
    >>> line = 1e-6 * np.sin(2 * np.pi * 200 * t)
    >>> kept = band_pass(t, 1e-3 * np.sin(2 * np.pi * 3 * t) + line, 141.0, 283.0)
    >>> bool(np.max(np.abs(kept - line)[500:-500]) < 0.01e-6)      # the edges aside
    True
    """
    t, y = validate_signal(t, y)
    fs = sampling_rate(t)
    f_high = _check_band(fs, f_high, "f_high")
    if not 0 < f_low < f_high:
        raise ValueError(f"band edges must satisfy 0 < f_low < f_high, got {f_low} and {f_high} Hz")
    if f_high >= fs / 2:
        raise ValueError(f"f_high = {f_high:g} Hz must lie below the Nyquist frequency {fs / 2:g} Hz")
    if int(order) < 1:
        raise ValueError(f"order must be >= 1, got {order}")
    edge = 3 * (2 * int(order) + 1)
    if len(y) <= edge:
        raise ValueError(f"the signal has {len(y)} samples; a band-pass of order {int(order)} needs more than {edge}")
    blocks = _block_form(*_state_space(butter_band_pass_sections(int(order), f_low / (fs / 2), f_high / (fs / 2))))
    ext = np.concatenate([2 * y[0] - y[edge:0:-1], y, 2 * y[-1] - y[-2:-(edge + 2):-1]])
    forward = _run(blocks, ext)
    return _run(blocks, forward[::-1])[::-1][edge:-edge]


def butter_band_pass_sections(order: int, w_low: float, w_high: float) -> np.ndarray:
    """Second-order sections ``[b0, b1, b2, 1, a1, a2]`` (one row each, ``order`` rows) of the
    digital Butterworth band-pass from ``w_low`` to ``w_high`` (fractions of the Nyquist
    frequency): the analog prototype's poles moved to the band and mapped by the bilinear
    transform with pre-warped edges, as ``scipy.signal.butter`` designs it."""
    warped = 4.0 * np.tan(np.pi * np.array([w_low, w_high]) / 2.0)   # edges of the analog filter (fs = 2)
    bw, w0 = warped[1] - warped[0], np.sqrt(warped[0] * warped[1])
    prototype = -np.exp(1j * np.pi * np.arange(-order + 1, order, 2) / (2 * order)) * bw / 2
    root = np.sqrt(prototype**2 - w0**2)
    analog = np.concatenate([prototype + root, prototype - root])
    poles = (4.0 + analog) / (4.0 - analog)
    gain = bw**order * np.real(4.0**order / np.prod(4.0 - analog))   # the band's zeros: order at 0
    upper = poles[poles.imag > 1e-12 * np.abs(poles)]
    real = np.sort(poles[np.abs(poles.imag) <= 1e-12 * np.abs(poles)].real)
    denominators = [[1.0, -2.0 * p.real, abs(p) ** 2] for p in upper]
    denominators += [[1.0, -(a + b), a * b] for a, b in zip(real[::2], real[1::2])]
    sos = np.array([[1.0, 0.0, -1.0] + d for d in denominators])   # zeros at z = 1 and z = -1
    sos[0, :3] *= gain
    return sos


def _state_space(sos: np.ndarray):
    """``(A, B, C, D)`` of the sections in cascade, each in transposed direct form II."""
    A, B, C, D = np.zeros((0, 0)), np.zeros(0), np.zeros(0), 1.0
    for b0, b1, b2, _, a1, a2 in sos:
        As = np.array([[-a1, 1.0], [-a2, 0.0]])
        Bs = np.array([b1 - a1 * b0, b2 - a2 * b0])
        n = len(B)
        A = np.block([[A, np.zeros((n, 2))], [np.outer(Bs, C), As]])   # its input: the output so far
        B, C, D = np.concatenate([B, Bs * D]), np.concatenate([b0 * C, [1.0, 0.0]]), b0 * D
    return A, B, C, D


def _block_form(A, B, C, D):
    """The filter ``(A, B, C, D)`` for runs of :data:`BLOCK` samples (both passes use it):
    ``(x1, H, O, P, G)``, its steady state per unit input ``x1``, and per block
    ``y = H u + O x`` and ``x_next = P x + G u``."""
    n, L = len(B), BLOCK
    powers = [np.eye(n)]
    for _ in range(L):
        powers.append(A @ powers[-1])
    impulse = np.concatenate([[D], [C @ P @ B for P in powers[:L - 1]]])
    k = np.arange(L)
    lag = k[:, None] - k[None, :]
    H = np.where(lag >= 0, impulse[np.clip(lag, 0, None)], 0.0)
    O = np.array([C @ P for P in powers[:L]])
    G = np.array([P @ B for P in powers[L - 1::-1]]).T
    return np.linalg.solve(np.eye(n) - A, B), H, O, powers[L], G


def _run(block_form, u: np.ndarray) -> np.ndarray:
    """The filter's output for the input ``u``, started from its steady state for ``u[0]``
    (the state a constant ``u[0]`` holds it in); ``block_form`` from :func:`_block_form`."""
    x1, H, O, P, G = block_form
    x = x1 * u[0]
    blocks = np.zeros((-(-len(u) // BLOCK), BLOCK))
    blocks.flat[:len(u)] = u
    states = np.empty((len(blocks), len(x)))
    for i, ub in enumerate(blocks):
        states[i] = x
        x = P @ x + G @ ub
    return (blocks @ H.T + states @ O.T).ravel()[:len(u)]
