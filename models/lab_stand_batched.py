"""The batched engine's kernel: the lab stand's equations for many parameter points in one
compiled loop, with the Poincaré sections taken during the run (no trajectory kept).

The equations are not written here: :func:`models.lab_stand_equations.stand_rates` (the exact
equations of the rig, or the paper's truncated ones, as the constants say) and the laws it
calls are compiled as they are (numba, numpy as their namespace). Each point is
integrated by the classical RK4 with the fixed step ``h`` that the Exudyn rig takes (its
RK44), sampled at the sensor rate, and sectioned as the Fig. 4 study sections the rig's
sensor signals (``rig.lab_stand.bifurcation.section_point``): the acceleration is the central
difference of the sampled velocity (one-sided at the last sample, as ``numpy.gradient``),
a crossing between two samples after ``t_transient`` is interpolated linearly.

numba caches the compiled kernel on disk, in the user's cache folder (numba's own,
``~/.cache/numba`` on Linux; never the source tree); its cache is keyed by the source of this
module AND of the modules whose functions it compiles (:class:`_SourcesLocator`), so an edited
law is never run from a stale cache. Other kernels on the stand's equations
(``models.lab_stand_chaos``) register their module in :data:`KERNEL_MODULES` to be keyed the
same way.
"""
from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass
from pathlib import Path

import numba
import numpy as np
from numba.core import caching
from numba.extending import register_jitable
from numba.np.unsafe.ndarray import to_fixed_tuple

from models import friction, lab_stand_equations
from models.lab_stand_equations import RATE_CONSTANTS, stand_rates

_DEPENDENCIES = (Path(__file__), Path(friction.__file__), Path(lab_stand_equations.__file__))
#: The modules whose numba caches :class:`_SourcesLocator` keys (each by its own source and
#: :data:`_DEPENDENCIES`).
KERNEL_MODULES = {Path(__file__).resolve()}


class _SourcesLocator(caching.UserWideCacheLocator):
    """numba's user-wide cache for a kernel module (a folder per source folder, so trees do not
    share it), stamped with the digest of its source and of every source the kernels are
    compiled from (numba's own stamp is the file's mtime)."""

    def get_source_stamp(self):
        files = (Path(self._py_file), *_DEPENDENCIES)
        return hashlib.sha256(b"".join(p.read_bytes() for p in files)).hexdigest()

    @classmethod
    def from_function(cls, py_func, py_file):
        if Path(py_file).resolve() not in KERNEL_MODULES:
            return None
        return super().from_function(py_func, py_file)


caching.CacheImpl._locator_classes.insert(0, _SourcesLocator)
for _law in (friction.mu_eq9, lab_stand_equations.normal_force_law, lab_stand_equations.imbalance_force_law,
             lab_stand_equations.motor_torque_law, lab_stand_equations.lambda_r,
             lab_stand_equations.paper_reduced_rates, lab_stand_equations.exact_rates, stand_rates):
    register_jitable(_law)

#: numba's options: numpy's error model (no zero-division checks: a NaN is caught by the
#: health check), fast-math without the no-NaN/no-inf assumptions the health check needs.
_JIT = dict(cache=True, error_model="numpy", fastmath={"nsz", "arcp", "contract", "afn", "reassoc"})
N_STATE, N_CONSTANTS = 10, len(RATE_CONSTANTS)
SECTIONS = ("poincare", "slip")          # acceleration crossing 0 from above; V_rel falling through -v_slip
#: Status of a point: 0 ran to the end; 1 a state became NaN/inf; 2 it left :data:`BOUNDS`.
OK, NOT_FINITE, OUT_OF_BOUNDS = 0, 1, 2
#: Where a point has left physics (m, m, rad): the rig's bounds (``rig.lab_stand.rig.BOUNDS``).
BOUNDS = (0.5, 0.05, math.pi / 2)


@register_jitable
def _axpy(s, a, h):
    """s + h a for 10-tuples (tuples stay in registers: 1.8x faster than arrays)."""
    return (s[0] + h * a[0], s[1] + h * a[1], s[2] + h * a[2], s[3] + h * a[3], s[4] + h * a[4],
            s[5] + h * a[5], s[6] + h * a[6], s[7] + h * a[7], s[8] + h * a[8], s[9] + h * a[9])


@register_jitable
def _rk4_sum(s, a, b, d, e, h):
    """The classical RK4 update s + h/6 (a + 2 b + 2 d + e) for 10-tuples."""
    g = h / 6.0
    return (s[0] + g * (a[0] + 2.0 * (b[0] + d[0]) + e[0]), s[1] + g * (a[1] + 2.0 * (b[1] + d[1]) + e[1]),
            s[2] + g * (a[2] + 2.0 * (b[2] + d[2]) + e[2]), s[3] + g * (a[3] + 2.0 * (b[3] + d[3]) + e[3]),
            s[4] + g * (a[4] + 2.0 * (b[4] + d[4]) + e[4]), s[5] + g * (a[5] + 2.0 * (b[5] + d[5]) + e[5]),
            s[6] + g * (a[6] + 2.0 * (b[6] + d[6]) + e[6]), s[7] + g * (a[7] + 2.0 * (b[7] + d[7]) + e[7]),
            s[8] + g * (a[8] + 2.0 * (b[8] + d[8]) + e[8]), s[9] + g * (a[9] + 2.0 * (b[9] + d[9]) + e[9]))


@numba.njit(**_JIT)
def rk4_step(c, s, v_prog, w_ref, h):
    """One classical RK4 step ``h`` (s) of the stand's equations (:func:`stand_rates`) from the
    state ``s`` (a 10-tuple, ``STATE`` order); returns the new state and the rates at ``s``."""
    a = stand_rates(c, s, v_prog, w_ref, np)
    b = stand_rates(c, _axpy(s, a, 0.5 * h), v_prog, w_ref, np)
    d = stand_rates(c, _axpy(s, b, 0.5 * h), v_prog, w_ref, np)
    e = stand_rates(c, _axpy(s, d, h), v_prog, w_ref, np)
    return _rk4_sum(s, a, b, d, e, h), a


@numba.njit(**_JIT)
def _add(sec_x, sec_n, i, which, x):
    n = sec_n[i, which]
    if n < sec_x.shape[2]:
        sec_x[i, which, n] = x
    sec_n[i, which] = n + 1


@numba.njit(**_JIT)
def _health(s, r):
    """0, or the status of a state that has left physics."""
    for j in range(N_STATE):
        if not math.isfinite(s[j]):
            return NOT_FINITE
    if abs(s[0]) > BOUNDS[0] or abs(s[2]) > BOUNDS[1] or abs(s[1] / r) > BOUNDS[2]:
        return OUT_OF_BOUNDS
    return OK


@numba.njit(**_JIT)
def _one_point(i, c, s0, v_prog, w_ref, h, n_sub, n_samples, k_keep, dt, v_slip,
               sec_x, sec_n, x_range, trace, status, t_fail):
    """Integrate point ``i`` over ``n_samples`` sensor periods, sectioning as it goes."""
    s, c = to_fixed_tuple(s0, N_STATE), to_fixed_tuple(c, N_CONSTANTS)   # tuples: kept in registers
    full, r_bp, r = c[27] > 0.5, c[24], c[3]
    x_prev2, x_prev, v_prev2, v_prev, a_prev = 0.0, s[0], 0.0, s[5], 0.0
    rel_prev = s[5] - (r_bp * s[9] if full else v_prog) + v_slip
    x_lo, x_hi = math.inf, -math.inf
    if trace.shape[1] > 0:
        trace[i, 0] = s[0]
    if k_keep == 0:
        x_lo, x_hi = s[0], s[0]
    for k in range(1, n_samples + 1):
        for _ in range(n_sub):
            s = rk4_step(c, s, v_prog, w_ref, h)[0]
        bad = _health(s, r)
        if bad:
            status[i], t_fail[i] = bad, k * dt
            return
        x, v = s[0], s[5]
        rel = v - (r_bp * s[9] if full else v_prog) + v_slip
        if k < trace.shape[1]:
            trace[i, k] = x
        if k >= k_keep:
            x_lo, x_hi = min(x_lo, x), max(x_hi, x)
        if k >= 2:   # the acceleration at sample k - 1 is now known (central difference)
            a = (v - v_prev2) / (2.0 * dt)
            if k - 2 >= k_keep and a_prev > 0.0 and a <= 0.0:
                _add(sec_x, sec_n, i, 0, x_prev2 + a_prev / (a_prev - a) * (x_prev - x_prev2))
            a_prev = a
        else:        # the first sample's one-sided difference
            a_prev = (v - v_prev) / dt
        if k - 1 >= k_keep and rel_prev > 0.0 and rel <= 0.0:
            _add(sec_x, sec_n, i, 1, x_prev + rel_prev / (rel_prev - rel) * (x - x_prev))
        x_prev2, x_prev, v_prev2, v_prev, rel_prev = x_prev, x, v_prev, v, rel
    a_last = (v_prev - v_prev2) / dt     # one-sided at the last sample
    if n_samples - 1 >= k_keep and a_prev > 0.0 and a_last <= 0.0:
        _add(sec_x, sec_n, i, 0, x_prev2 + a_prev / (a_prev - a_last) * (x_prev - x_prev2))
    x_range[i, 0], x_range[i, 1] = x_lo, x_hi


@numba.njit(**_JIT)
def _integrate(c, s0, v_prog, w_ref, h, n_sub, n_samples, k_keep, dt, v_slip, sec_x, sec_n, x_range, trace,
               status, t_fail):
    for i in range(c.shape[0]):
        _one_point(i, c[i], s0[i], v_prog[i], w_ref[i], h, n_sub, n_samples, k_keep, dt, v_slip,
                   sec_x, sec_n, x_range, trace, status, t_fail)


@numba.njit(**_JIT)
def _trajectories(c, s0, v_prog, w_ref, h, n_sub, n_samples, out):
    for i in range(c.shape[0]):
        s, ci = to_fixed_tuple(s0[i], N_STATE), to_fixed_tuple(c[i], N_CONSTANTS)
        out[i, 0] = s0[i]
        for k in range(1, n_samples + 1):
            for _ in range(n_sub):
                s = rk4_step(ci, s, v_prog[i], w_ref[i], h)[0]
            for j in range(N_STATE):
                out[i, k, j] = s[j]


def trajectories(constants, states, v_prog, w_ref, h: float, rate_hz: float, duration_s: float) -> np.ndarray:
    """The states of P points sampled at ``rate_hz`` (Hz) from t = 0 to ``duration_s`` (s):
    an array (P, samples, 10), SI, ``STATE`` order; arguments as :func:`integrate`. For
    comparisons over short records (the whole trajectory is kept); no health check."""
    c, s0 = np.ascontiguousarray(constants, float), np.ascontiguousarray(states, float)
    n_sub, n_samples = _substeps(h, rate_hz), int(round(duration_s * rate_hz))
    out = np.empty((c.shape[0], n_samples + 1, N_STATE))
    _trajectories(c, s0, np.asarray(v_prog, float), np.asarray(w_ref, float), float(h), n_sub, n_samples, out)
    return out


def _substeps(h: float, rate_hz: float) -> int:
    """RK4 steps of ``h`` (s) per sensor period ``1 / rate_hz``; the period must be a whole number of them."""
    dt = 1.0 / rate_hz
    n_sub = int(round(dt / h))
    if n_sub < 1 or abs(n_sub * h - dt) > 1e-9 * dt:
        raise ValueError(f"h = {h:g} s must divide the sensor period {dt:g} s")
    return n_sub


@dataclass
class Batch:
    """What the kernel gives for P points.

    Attributes
    ----------
    sections : dict
        Per section name (:data:`SECTIONS`) a list of P arrays of x1 values (m).
    x_range : ndarray (P, 2)
        Smallest and largest x1 after the transient (m).
    status, t_fail : ndarray (P,)
        :data:`OK`, :data:`NOT_FINITE` or :data:`OUT_OF_BOUNDS`, and the time it happened (s).
    trace : ndarray (P, n_trace)
        x1 at the first ``n_trace`` sensor samples (m), from t = 0.
    """

    sections: dict
    x_range: np.ndarray
    status: np.ndarray
    t_fail: np.ndarray
    trace: np.ndarray


def integrate(constants, states, v_prog, w_ref, h: float, rate_hz: float, duration_s: float,
              t_transient_s: float, v_slip: float, n_trace: int = 0, capacity: int | None = None) -> Batch:
    """Integrate P points of the reduced equations and take their sections.

    Parameters
    ----------
    constants : array (P, len(RATE_CONSTANTS))
        ``models.lab_stand.rate_constants`` of each point.
    states : array (P, 10)
        Start states (``models.lab_stand.static_state``), SI, ``STATE`` order.
    v_prog, w_ref : array (P,)
        Constant belt program speed (m/s) and rotor program speed (rad/s) of each point.
    h : float
        RK4 step (s); must divide the sensor period ``1 / rate_hz`` (Hz).
    duration_s, t_transient_s : float
        Simulated time and the time dropped before sections are taken (s).
    v_slip : float
        The slip section's threshold (m/s).
    n_trace : int
        Sensor samples of x1 to keep from t = 0 (for comparisons with the rig).
    capacity : int, optional
        Section values kept per point and section (default: every crossing the samples can
        hold, one per two samples); more raise ``OverflowError``.
    """
    c = np.ascontiguousarray(constants, float)
    s0 = np.ascontiguousarray(states, float)
    p = c.shape[0]
    dt = 1.0 / rate_hz
    n_sub = _substeps(h, rate_hz)
    n_samples = int(round(duration_s * rate_hz))
    k_keep = int(math.ceil(t_transient_s * rate_hz - 1e-9))
    capacity = (n_samples - k_keep) // 2 + 1 if capacity is None else int(capacity)
    sec_x, sec_n = np.zeros((p, 2, capacity)), np.zeros((p, 2), np.int64)
    x_range, trace = np.full((p, 2), np.nan), np.zeros((p, min(n_trace, n_samples + 1)))
    status, t_fail = np.zeros(p, np.int64), np.full(p, np.nan)
    _integrate(c, s0, np.asarray(v_prog, float), np.asarray(w_ref, float), float(h), n_sub, n_samples, k_keep,
               dt, float(v_slip), sec_x, sec_n, x_range, trace, status, t_fail)
    if np.any(sec_n > capacity):
        raise OverflowError(f"a section has {int(sec_n.max())} points, more than the capacity {capacity}")
    sections = {name: [sec_x[i, j, :sec_n[i, j]].copy() for i in range(p)] for j, name in enumerate(SECTIONS)}
    return Batch(sections, x_range, status, t_fail, trace)
