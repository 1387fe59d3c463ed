"""The lab stand's motion classified by measures: Lyapunov exponents, settled sections and
periods, for many parameter points at once (the batched engine of the Fig. 4 study).

Each point is integrated by the kernel's RK4 (``models.lab_stand_batched.rk4_step``, the
rig's step) together with a shadow trajectory for its largest transverse Lyapunov exponent
(``models.lyapunov``), in windows of ``window_s``; the slip-onset section (x1 where V_rel
falls through -v_slip, one point per stick-slip cycle) and the paper's section (x1 where the
block's acceleration falls through 0) are taken at every step, interpolated linearly. The
run goes on in chunks; after each, :func:`models.motion_classes.classify` decides each
point's class from its record, and a decided point stops (docs/chaos_and_periodic_orbits.md).
Within a chunk the points still running are spread over the cores (numba's ``prange``): each
runs the same simulated time, so the threads stay balanced.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numba
import numpy as np
from numba.np.unsafe.ndarray import to_fixed_tuple

from models import lab_stand_batched as kb
from models.lyapunov import renormalise, start_shadow
from models.motion_classes import ClassifySettings, Motion, classify

kb.KERNEL_MODULES.add(Path(__file__).resolve())   # cached, keyed by the laws' sources too

_JIT = kb._JIT
N, N_CONSTANTS = kb.N_STATE, kb.N_CONSTANTS
SECTIONS = ("slip", "poincare")
#: Scales (m, m/s) of the norm in which the shadow's distance is measured: positions in mm,
#: velocities in 30 mm/s (the slip speeds); the belt's pulley by its belt speed.
LENGTH_SCALE, SPEED_SCALE = 1e-3, 3e-2
#: Carried between chunks per point: the last step's V_rel + v_slip, x1, x1''.
_CARRY = 3


def norm_weights(constants) -> np.ndarray:
    """The norm's weights (P, 10) of each point (1/unit): positions and velocities by
    :data:`LENGTH_SCALE` and :data:`SPEED_SCALE`; the pulley's speed (full model) by the belt
    speed it gives; the rotor by its angle (1/rad) and speed (1/(10 rad/s)) where its
    imbalance acts (exciter on), else 0; the pulley's angle 0 (nothing depends on it)."""
    c = np.atleast_2d(np.asarray(constants, float))
    w = np.zeros((c.shape[0], N))
    w[:, [0, 1, 2]] = 1.0 / LENGTH_SCALE
    w[:, [5, 6, 7]] = 1.0 / SPEED_SCALE
    full, r_bp = c[:, kb.RATE_CONSTANTS.index("full")] > 0.5, c[:, kb.RATE_CONSTANTS.index("r_bp")]
    w[:, 9] = np.where(full, r_bp / SPEED_SCALE, 0.0)
    return w


@numba.njit(**_JIT)
def _add(sec_x, sec_t, sec_n, i, which, x, t):
    n = sec_n[i, which]
    if n < sec_x.shape[2]:
        sec_x[i, which, n], sec_t[i, which, n] = x, t
    sec_n[i, which] = n + 1


@numba.njit(**_JIT)
def _point(i, c, S, SH, carry, v, w_ref, wt, h, n_windows, n_per_window, n_ren, d0, v_slip, t0,
           sec_x, sec_t, sec_n, win, status, t_fail):
    """Advance point ``i`` (state ``S[i]``, shadow ``SH[i]``) by ``n_windows`` windows."""
    c = to_fixed_tuple(c, N_CONSTANTS)
    s, sh = to_fixed_tuple(S[i], N), to_fixed_tuple(SH[i], N)
    full, r_bp, r = c[27] > 0.5, c[24], c[3]
    rel_prev, x_prev, a_prev = carry[i, 0], carry[i, 1], carry[i, 2]
    a_s, a_sh, a_f, tmp = np.empty(N), np.empty(N), np.empty(N), np.empty(N)
    k = 0
    for iw in range(n_windows):
        acc = 0.0
        for kw in range(n_per_window):
            t = t0 + k * h
            s_new, f = kb.rk4_step(c, s, v, w_ref, h)
            sh = kb.rk4_step(c, sh, v, w_ref, h)[0]
            x, a = s[0], f[5]
            rel = s[5] - (r_bp * s[9] if full else v) + v_slip
            if rel_prev > 0.0 and rel <= 0.0:
                q = rel_prev / (rel_prev - rel)
                _add(sec_x, sec_t, sec_n, i, 0, x_prev + q * (x - x_prev), t - (1.0 - q) * h)
            if a_prev > 0.0 and a <= 0.0:
                q = a_prev / (a_prev - a)
                _add(sec_x, sec_t, sec_n, i, 1, x_prev + q * (x - x_prev), t - (1.0 - q) * h)
            rel_prev, x_prev, a_prev, s = rel, x, a, s_new
            k += 1
            if (kw + 1) % n_ren == 0:
                bad = kb._health(s, r)
                if bad or not math.isfinite(sh[0] + sh[1] + sh[5] + sh[6]):
                    status[i], t_fail[i] = max(bad, 1), t0 + k * h
                    return
                f = kb.stand_rates(c, s, v, w_ref, np)
                for j in range(N):
                    a_s[j], a_sh[j], a_f[j] = s[j], sh[j], f[j]
                acc += renormalise(a_s, a_sh, a_f, wt, d0, True, tmp)
                sh = to_fixed_tuple(a_sh, N)
        win[i, iw] = acc / (n_per_window * h)
    for j in range(N):
        S[i, j], SH[i, j] = s[j], sh[j]
    carry[i, 0], carry[i, 1], carry[i, 2] = rel_prev, x_prev, a_prev


@numba.njit(parallel=True, **_JIT)
def _advance(c, S, SH, carry, v, w_ref, wt, h, n_windows, n_per_window, n_ren, d0, v_slip, t0,
             sec_x, sec_t, sec_n, win, status, t_fail):
    for i in numba.prange(c.shape[0]):
        if status[i] == kb.OK:
            _point(i, c[i], S, SH, carry, v[i], w_ref[i], wt[i], h, n_windows, n_per_window, n_ren, d0, v_slip,
                   t0, sec_x, sec_t, sec_n, win, status, t_fail)


@numba.njit(**_JIT)
def _start(c, S, SH, carry, v, wt, d0, v_slip):
    tmp = np.empty(N)
    for i in range(c.shape[0]):
        start_shadow(S[i], tmp, wt[i], d0)
        SH[i] = tmp
        full, r_bp = c[i, 27] > 0.5, c[i, 24]
        carry[i, 0] = S[i, 5] - (r_bp * S[i, 9] if full else v[i]) + v_slip
        carry[i, 1], carry[i, 2] = S[i, 0], 0.0


@dataclass
class Record:
    """What a point has gathered so far: section values and times (m, s) per section name,
    the windows' exponents (1/s), its status (``models.lab_stand_batched.OK`` ...), and where
    it stopped: the simulated time (s) and the state there (``STATE`` order, SI)."""

    sections: dict = field(default_factory=lambda: {n: ([], []) for n in SECTIONS})
    windows: list = field(default_factory=list)
    status: int = kb.OK
    t_fail: float = math.nan
    t_end: float = 0.0
    end_state: np.ndarray = field(default_factory=lambda: np.zeros(N))

    def mean_belt_speed(self, r_bp: float) -> float:
        """The belt's mean speed over the run (m/s): the pulley's angle turned over the time."""
        return r_bp * float(self.end_state[4]) / self.t_end if self.t_end > 0 else math.nan

    def arrays(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """The section ``name``'s values (m) and times (s)."""
        xs, ts = self.sections[name]
        return (np.concatenate(xs) if xs else np.zeros(0)), (np.concatenate(ts) if ts else np.zeros(0))


@dataclass(frozen=True)
class Settings:
    """The kernel's controls and the classifier's.

    window_s, renormalise_s : float
        Exponent window and renormalisation interval (s), whole numbers of the step.
    chunk_windows : int
        Windows run between two classifications (a decided point stops at the next).
    d0 : float
        The shadow's distance in the weighted norm (:func:`norm_weights`; 1e-6 = 1 nm of x1).
    v_slip : float
        The slip-onset section's threshold (m/s).
    classify : ClassifySettings
        The classifier's tolerances and its time limit ``t_max_s``.
    """

    window_s: float = 10.0
    renormalise_s: float = 0.05
    chunk_windows: int = 1
    d0: float = 1e-6
    v_slip: float = 0.02
    classify: ClassifySettings = ClassifySettings()


def run_points(constants, states, v_prog, w_ref, h: float, settings: Settings = Settings(),
               progress=None) -> tuple[list[Motion], list[Record]]:
    """Classify the motion of P points of the stand from their start states.

    Parameters
    ----------
    constants, states, v_prog, w_ref, h
        As ``models.lab_stand_batched.integrate``: (P, len(RATE_CONSTANTS)), (P, 10) SI, the
        belt's and the rotor's constant program speeds (m/s, rad/s), the RK4 step (s).
    settings : Settings
        The windows, the shadow and the classifier.
    progress : callable(t_s, active), optional
        Called after each chunk with the simulated time and the points still running.

    Returns
    -------
    (list of Motion, list of Record)
        Per point its class, period, exponent and spread, settle time (``models.motion_classes``),
        and its record (both sections, the window exponents).
    """
    c = np.ascontiguousarray(np.atleast_2d(constants), float)
    S = np.ascontiguousarray(np.atleast_2d(states), float).copy()
    p = c.shape[0]
    v, w_ref = np.broadcast_to(np.asarray(v_prog, float), (p,)).copy(), np.broadcast_to(
        np.asarray(w_ref, float), (p,)).copy()
    n_ren = _steps(settings.renormalise_s, h, "renormalise_s")
    n_per_window = _steps(settings.window_s, h, "window_s")
    if n_per_window % n_ren:
        raise ValueError(f"window_s = {settings.window_s:g} s must be a whole number of renormalise_s")
    wt = norm_weights(c)
    wt[:, 3] = np.where(w_ref > 0, 1.0, 0.0) * (c[:, kb.RATE_CONSTANTS.index("unbalance")] > 0)
    wt[:, 8] = wt[:, 3] / 10.0
    SH, carry = np.empty_like(S), np.empty((p, _CARRY))
    _start(c, S, SH, carry, v, wt, settings.d0, settings.v_slip)
    records = [Record() for _ in range(p)]
    out: list[Motion | None] = [None] * p
    active = np.arange(p)
    t, chunk_s = 0.0, settings.chunk_windows * settings.window_s
    cap = int(chunk_s / 0.05) + 8     # section values per chunk: slips and turns are > 50 ms apart
    while active.size:
        n = active.size
        sec_x, sec_t = np.zeros((n, 2, cap)), np.zeros((n, 2, cap))
        sec_n, win = np.zeros((n, 2), np.int64), np.full((n, settings.chunk_windows), np.nan)
        status, t_fail = np.zeros(n, np.int64), np.full(n, np.nan)
        Sa, SHa, ca = S[active], SH[active], carry[active]
        _advance(c[active], Sa, SHa, ca, v[active], w_ref[active], wt[active], float(h), settings.chunk_windows,
                 n_per_window, n_ren, settings.d0, settings.v_slip, t, sec_x, sec_t, sec_n, win, status, t_fail)
        if np.any(sec_n > cap):
            raise OverflowError(f"a section has {int(sec_n.max())} points in one chunk, more than {cap}")
        S[active], SH[active], carry[active] = Sa, SHa, ca
        t += chunk_s
        keep = []
        for j, i in enumerate(active):
            rec = records[i]
            rec.t_end, rec.end_state = t, S[i].copy()
            for m, name in enumerate(SECTIONS):
                rec.sections[name][0].append(sec_x[j, m, :sec_n[j, m]].copy())
                rec.sections[name][1].append(sec_t[j, m, :sec_n[j, m]].copy())
            if status[j] != kb.OK:
                rec.status, rec.t_fail = int(status[j]), float(t_fail[j])
                out[i] = classify_record(rec, settings, t, failed=True)
                continue
            rec.windows.extend(win[j].tolist())
            motion = classify_record(rec, settings, t)
            if motion.decided or t >= settings.classify.t_max_s - 1e-9:
                out[i] = motion if motion.decided else classify_record(rec, settings, t, final=True)
            else:
                keep.append(i)
        active = np.array(keep, dtype=np.int64)
        if progress is not None:
            progress(t, active.size)
    return out, records  # type: ignore[return-value]


def classify_record(rec: Record, settings: Settings, t_now: float, final: bool = False,
                    failed: bool = False) -> Motion:
    """The class of one point's record at the simulated time ``t_now`` (s)."""
    xs, ts = rec.arrays("slip")
    return classify(xs, ts, np.asarray(rec.windows), settings.window_s, t_now, settings.classify, final=final,
                    failed=failed, why=_failure(rec) if failed else "")


def _failure(rec: Record) -> str:
    why = "a state became NaN/inf" if rec.status == kb.NOT_FINITE else "the state left its bounds"
    return f"RunDiverged: {why} at t = {rec.t_fail:.4f} s (batched engine)"


def _steps(value: float, h: float, name: str) -> int:
    n = int(round(value / h))
    if n < 1 or abs(n * h - value) > 1e-9 * value:
        raise ValueError(f"{name} = {value:g} s must be a whole number of steps h = {h:g} s")
    return n
