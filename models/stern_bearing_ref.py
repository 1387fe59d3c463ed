"""Event-driven reference solution of the stern-bearing equations (scipy only).

Filippov's convention, integrated exactly phase by phase: in *slip* the friction force is
``mu N sgn(v_b - x')`` with the sign held constant until the relative velocity crosses zero;
at that instant the slider *sticks* to the belt if the force needed to keep ``x' = v_b``,
``F_req = c1 v_b + k11 x + kc y``, is within ``|F_req| <= mu N``; in *stick* ``x' = v_b``
while the vertical motion goes on, until ``|F_req|`` reaches ``mu N``. Where the rubber would
pull (N < 0) the contact force and friction vanish. This is the yardstick for the Exudyn
rig (which uses a switch model inside a velocity band) and for the KBM amplitudes.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from models.numerics import SCALAR
from models.parameters import ParameterError, check_value
from models.stern_bearing import check_physical, contact_force, holding_force, stiffness


@dataclass
class RefSolution:
    """Trajectory on a uniform grid: time (s), x, y (m), vx, vy (m/s), stick flag."""

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    stick: np.ndarray
    n_switches: int


def simulate(p: Mapping, z0, t_end, dt_out=0.01, rtol=1e-9, atol=1e-11) -> RefSolution:
    """Integrate the parameters ``p`` (every name of ``models.stern_bearing.MODEL_KEYS``) from
    state ``z0 = (x, y, x', y')`` to ``t_end`` s; output every ``dt_out`` s."""
    from scipy.integrate import solve_ivp  # imported where the reference runs (a second to import)

    check_physical(p)
    m, c1, c2, v_b, F, k2, k_nl, mu = (p[n] for n in ("m", "c1", "c2", "v_b", "F", "k2", "k_nl", "mu"))
    t_end = check_value("t_end", t_end, 0.0, low_open=True, unit="s")
    dt_out = check_value("dt_out", dt_out, 0.0, t_end, low_open=True, unit="s")
    if np.shape(z0) != (4,):
        raise ParameterError(f"z0 must be the state (x, y, x', y'): 4 numbers, got {z0!r}")
    z0 = check_value("z0", z0, unit="m, m/s")
    st = stiffness(p["k"], p["k1"], p["theta_deg"])
    k11, kc, ks = float(st.k11), float(st.kc), float(st.ks)

    def required(z):
        return holding_force(z[0], z[1], v_b, k11, kc, c1)

    def normal(z):
        return contact_force(float(z[1]), k2, k_nl, SCALAR)

    def vertical(z):
        return (F - c2 * z[3] - kc * z[0] - ks * z[1] - normal(z)) / m

    def slip_rhs(s):
        def f(t, z):
            n = normal(z)
            ax = (s * mu * n - c1 * z[2] - k11 * z[0] - kc * z[1]) / m
            return [z[2], z[3], ax, vertical(z)]
        return f

    def stick_rhs(t, z):
        return [v_b, z[3], 0.0, vertical(z)]

    def ev_vrel(t, z):
        return v_b - z[2]

    def ev_unstick(t, z):
        return mu * normal(z) - abs(required(z))

    ev_vrel.terminal = ev_unstick.terminal = True
    t_grid = np.arange(0.0, t_end + 0.5 * dt_out, dt_out)
    out = np.full((len(t_grid), 4), np.nan)
    flag = np.zeros(len(t_grid), bool)
    t, z = 0.0, np.asarray(z0, float)
    sticking = _sticks(z, v_b, mu, required, normal)
    sign = 1.0 if z[2] <= v_b else -1.0
    switches = 0
    while t < t_end - 1e-12:
        if sticking:
            z[2] = v_b
            sol = solve_ivp(stick_rhs, (t, t_end), z, events=ev_unstick, dense_output=True,
                            rtol=rtol, atol=atol, max_step=0.05)
        else:
            sol = solve_ivp(slip_rhs(sign), (t, t_end), z, events=ev_vrel, dense_output=True,
                            rtol=rtol, atol=atol, max_step=0.05)
        sel = (t_grid >= t) & (t_grid <= sol.t[-1])
        if sel.any():
            out[sel] = sol.sol(t_grid[sel]).T
            flag[sel] = sticking
        t_new, z = sol.t[-1], sol.y[:, -1].copy()
        if sol.status != 1:
            break
        switches += 1
        if sticking:
            sticking = False
            sign = float(np.sign(required(z))) or 1.0
        else:
            # the relative velocity reached zero: stick, or pass through to the other sign
            sticking = _sticks(z, v_b, mu, required, normal)
            sign = -sign
        if t_new - t < 1e-12 and not sticking:
            z[2] -= sign * 1e-12  # leave the switching surface on the new side
        t = t_new
    return RefSolution(t_grid, *out.T, flag, switches)


def _sticks(z, v_b, mu, required, normal) -> bool:
    return abs(z[2] - v_b) < 1e-9 and abs(required(z)) <= mu * normal(z)
