"""The batched engine's kernel: the lab stand's reduced equations for many parameter points
in one compiled loop, with the Poincaré sections taken during the run (no trajectory kept).

The equations are not written here: :func:`models.lab_stand_equations.reduced_rates` and the
laws it calls are compiled as they are (numba, numpy as their namespace). Each point is
integrated by the classical RK4 with the fixed step ``h`` that the Exudyn rig takes (its
RK44), sampled at the sensor rate, and sectioned as the Fig. 4 study sections the rig's
sensor signals (``rig.lab_stand.bifurcation.section_point``): the acceleration is the central
difference of the sampled velocity (one-sided at the last sample, as ``numpy.gradient``),
a crossing between two samples after ``t_transient`` is interpolated linearly.

numba caches the compiled kernel on disk; its cache is keyed by the source of this module
AND of the modules whose functions it compiles (:class:`_SourcesLocator`), so an edited law
is never run from a stale cache.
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


class _SourcesLocator(caching.InTreeCacheLocator):
    """numba's in-tree cache for this module, stamped with the digest of every source the
    kernel is compiled from (numba's own stamp is this file's mtime alone)."""

    def get_source_stamp(self):
        return hashlib.sha256(b"".join(p.read_bytes() for p in _DEPENDENCIES)).hexdigest()

    @classmethod
    def from_function(cls, py_func, py_file):
        if Path(py_file).resolve() != _DEPENDENCIES[0].resolve():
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


@numba.njit(**_JIT)
def _rates(c, s, v_prog, w_ref, out):
    r = stand_rates(c, s, v_prog, w_ref, np)
    for j in range(N_STATE):
        out[j] = r[j]


@numba.njit(**_JIT)
def _rk4_step(c, s, v_prog, w_ref, h, k1, k2, k3, k4, tmp):
    _rates(c, s, v_prog, w_ref, k1)
    for j in range(N_STATE):
        tmp[j] = s[j] + 0.5 * h * k1[j]
    _rates(c, tmp, v_prog, w_ref, k2)
    for j in range(N_STATE):
        tmp[j] = s[j] + 0.5 * h * k2[j]
    _rates(c, tmp, v_prog, w_ref, k3)
    for j in range(N_STATE):
        tmp[j] = s[j] + h * k3[j]
    _rates(c, tmp, v_prog, w_ref, k4)
    for j in range(N_STATE):
        s[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])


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
    s, c = s0.copy(), to_fixed_tuple(c, N_CONSTANTS)   # a tuple: constants the compiler may hoist
    k1, k2, k3, k4, tmp = (np.empty(N_STATE), np.empty(N_STATE), np.empty(N_STATE), np.empty(N_STATE),
                           np.empty(N_STATE))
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
            _rk4_step(c, s, v_prog, w_ref, h, k1, k2, k3, k4, tmp)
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
    k1, k2, k3, k4, tmp = (np.empty(N_STATE), np.empty(N_STATE), np.empty(N_STATE), np.empty(N_STATE),
                           np.empty(N_STATE))
    for i in range(c.shape[0]):
        s, ci = s0[i].copy(), to_fixed_tuple(c[i], N_CONSTANTS)
        out[i, 0] = s
        for k in range(1, n_samples + 1):
            for _ in range(n_sub):
                _rk4_step(ci, s, v_prog[i], w_ref[i], h, k1, k2, k3, k4, tmp)
            out[i, k] = s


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
