"""The Exudyn engine of the Fig. 4 study (``engine = exudyn``): one (model, k1) point classified
from runs of the rig itself, and the rig's side of the batched engine's check.

A point runs in chunks of the classifier's window: each chunk is two rig runs
(``rig.lab_stand.simulate``), the nominal one from the state where the last chunk ended, and a
shadow from that state moved ``d0`` (in the weighted norm of ``models.lab_stand_chaos``)
along the shadow's last transverse direction (at the start: the kernel's start direction).
At the window's end the two runs' distance, without its component along the flow f (the
exact equations' rates at the nominal state), gives the window's exponent; the shadow is
then put back at ``d0`` (Benettin's renormalisation every window, where the batched kernel
renormalises every 50 ms: the same exponent while the distance stays in the linear range,
at most a factor e^(10 lambda) in a window). The slip-onset and the paper's sections come
from the nominal run's sensors (x1'' from the exact equations at each sample). After each
chunk ``models.motion_classes.classify`` decides, and a decided point stops.

The rig restarts from its sensors' state (x1, y1, y_b, the rotor's angle and every rate;
the pulley's angle, which enters nothing, from 0), so only the rigid frame is classified
this way (the compliant frame's state is not in it: refused by the study).
"""
from __future__ import annotations

import math
import time

import numpy as np

from models import lab_stand as ls
from models import lab_stand_chaos as lc
from models.lyapunov import MIN_FLOW, start_shadow
from models.motion_classes import Motion
from models.numerics import NUMPY
from rig.lab_stand.fig4_points import point_result, settings, stand_parameters, start_state
from rig.run import RunFailed


def _states(run, r_bp: float, full: bool) -> np.ndarray:
    """Every sample's state (n, 10) of a rig run, ``STATE`` order; the pulley's angle 0."""
    sig, zero = run.signals, np.zeros(run.time_s.size)
    return np.column_stack([sig["block_x_m"], sig.get("pendulum_y1_m", zero), sig["block_y_m"],
                            sig["rotor_angle_rad"], zero, sig["block_vx_m_s"], sig.get("pendulum_y1_t_m_s", zero),
                            sig["block_vy_m_s"], sig["rotor_speed_rad_s"],
                            sig["belt_speed_m_s"] / r_bp if full else zero])


def _transverse(s, sh, f, w) -> np.ndarray:
    """sh - s without its component along f (weighted inner product; none where f is slow)."""
    d = sh - s
    ff = float(np.sum((w * f) ** 2))
    return d - (float(np.sum(w * w * d * f)) / ff) * f if ff > MIN_FLOW ** 2 else d


def _crossings(t, x, g):
    """(x, t) where g falls through 0, interpolated linearly."""
    k = np.flatnonzero((g[:-1] > 0) & (g[1:] <= 0))
    q = g[k] / (g[k] - g[k + 1])
    return x[k] + q * (x[k + 1] - x[k]), t[k] + q * (t[k + 1] - t[k])


def classify_on_rig(fixed: dict, model: str, k1: float) -> tuple[Motion, dict, float]:
    """The class of one point from rig runs (module docstring): the ``Motion``, the sections
    (per name the values and times from t = 0, m and s) and the belt's mean speed (m/s)."""
    from rig.lab_stand.rig import simulate

    st = settings(fixed)
    p = stand_parameters(fixed, k1)
    options = ls.lab_stand_options(model=model, **fixed.get("stand_options", {}))
    full, r_bp = model == "full", p["r_bp"]
    programs = ls.default_programs(p, options)
    v, w_ref = programs.belt(0.0), programs.rotor(0.0)
    c = ls.rate_constants(p, options, "exact")
    wt = lc.norm_weights(c)[0]
    if w_ref > 0 and p["m_u"] * p["r_un"] > 0:          # the rotor counts where its imbalance acts
        wt[3], wt[8] = 1.0, 0.1
    rec = lc.Record()
    s = start_state(fixed, p, options, programs)
    sh = np.empty_like(s)
    start_shadow(s, sh, wt, st.d0)
    t, belt_integral = 0.0, 0.0
    chunk = st.window_s
    carry = None                                        # the last sample of the chunk before
    while True:
        try:
            nominal = simulate(p, options, chunk, state0=s)
            shadow = simulate(p, options, chunk, state0=sh)
        except RunFailed as e:
            rec.status = 1
            return (Motion("failed", 0, math.nan, math.nan, 0, math.nan, t, True,
                           f"{type(e).__name__}: {e} (chunk from t = {t:g} s, Exudyn engine)"),
                    {n: rec.arrays(n) for n in lc.SECTIONS}, math.nan)
        S = _states(nominal, r_bp, full)
        tt = t + nominal.time_s
        acc = np.asarray(ls.exact_rates(c, S.T, v, w_ref, NUMPY)[5], float) + 0.0 * tt
        g = {"slip": nominal["v_rel_m_s"] + st.v_slip, "poincare": acc}
        x = S[:, 0]
        if carry is not None:                            # crossings across the chunks' seam
            x, tt = np.concatenate([[carry[0]], x[1:]]), np.concatenate([[carry[1]], tt[1:]])
            g = {n: np.concatenate([[carry[2][n]], g[n][1:]]) for n in g}
        for name in lc.SECTIONS:
            xs, ts = _crossings(tt, x, g[name])
            rec.sections[name][0].append(xs)
            rec.sections[name][1].append(ts)
        carry = (x[-1], tt[-1], {n: g[n][-1] for n in g})
        belt_integral += float(np.trapezoid(nominal["belt_speed_m_s"], nominal.time_s))
        s, s_sh = S[-1], _states(shadow, r_bp, full)[-1]
        d = _transverse(s, s_sh, np.asarray(ls.exact_rates(c, s, v, w_ref, NUMPY), float), wt)
        norm = float(np.sqrt(np.sum((wt * d) ** 2)))
        rec.windows.append(math.log(norm / st.d0) / chunk)
        sh = s + d * (st.d0 / norm)
        t += chunk
        rec.t_end = t
        motion = lc.classify_record(rec, st, t)
        if motion.decided:
            return motion, {n: rec.arrays(n) for n in lc.SECTIONS}, belt_integral / t
        if t >= st.classify.t_max_s - 1e-9:
            return lc.classify_record(rec, st, t, final=True), {n: rec.arrays(n) for n in lc.SECTIONS}, \
                belt_integral / t


def section_point(fixed: dict, point: dict) -> dict:
    """A sweep function: one ``{"model": ..., "k1": N/m}`` classified on the rig
    (``fig4_points.point_result``)."""
    t0 = time.perf_counter()
    motion, sections, belt = classify_on_rig(fixed, point["model"], point["k1"])
    return point_result(motion, sections, belt, time.perf_counter() - t0)
