"""The lab stand's reduced equations in scalar form: the laws of the coupling forces and the
state derivative of eqs. (7a)-(7c) with the readings of ``models.lab_stand``.

Written once with an array namespace ``xp`` and plain arithmetic, so that the same functions
serve the scipy reference (``models.lab_stand.reference_rhs``, floats), the Exudyn rig
(symbolic), the signals (numpy) and the compiled batched engine
(``models.lab_stand_batched``, which compiles these very functions with numba).
"""
from __future__ import annotations

import math

from models.friction import mu_eq9
from models.numerics import NUMPY, SCALAR

#: The constants of :func:`reduced_rates`, in the order of its argument ``c``
#: (:func:`rate_constants`); ``attached``, ``literal``, ``full`` are 1.0 or 0.0.
RATE_CONSTANTS = ("M", "J", "l", "r", "k1", "k2", "k3", "c1", "c2", "Q", "weight_torque", "m_a_g", "g",
                  "k_by", "c_by", "mu0", "alpha", "beta", "gamma", "unbalance", "d_un", "d_drive", "J_u", "J_m",
                  "r_bp", "attached", "literal", "full")


def normal_force_law(k_by, c_by, y_b, y_b_t, xp=NUMPY):
    """Normal force (N) of a soft base of stiffness ``k_by`` (N/m) and damping ``c_by``
    (N s/m) at the block's height ``y_b`` (m, < 0 pressing in) and rate ``y_b_t`` (m/s):
    a unilateral spring-damper, it pushes and never pulls."""
    return xp.maximum(-k_by * y_b - c_by * y_b_t, 0.0)


def imbalance_force_law(unbalance, theta, w, xp=NUMPY):
    """(x, y) force (N) of a rotor imbalance ``unbalance`` = m_u r_un (kg m) at angle
    ``theta`` (rad) and speed ``w`` (rad/s): m_u r_un w^2 (cos theta, sin theta), y upward."""
    f = unbalance * w * w
    return f * xp.cos(theta), f * xp.sin(theta)


def motor_torque_law(slope, w_ref, w):
    """Torque (N m) of a DC motor of torque-speed ``slope`` (N m s) driving toward ``w_ref``
    (rad/s) at the speed ``w`` (rad/s)."""
    return slope * (w_ref - w)


def lambda_r(y1, l: float, r: float):
    """Eq. (7c): non-dimensional gravity factor of the pendulum (-), y1 in m."""
    u = y1 / r
    return math.sqrt(2.0) / 2.0 * l / r * (1.0 + u - u**2 / 2.0 - u**3 / 6.0)


def reduced_rates(c, s, v_prog, w_ref, xp=SCALAR):
    """Time derivative of the state ``s`` (:data:`STATE` order, SI) by the reduced equations.

    ``c``: :func:`rate_constants`; ``v_prog`` (m/s) and ``w_ref`` (rad/s): the belt's and the
    rotor's program speeds now (the full model's belt runs at the pulley's speed, the drive
    pulls it toward ``v_prog``); ``xp``: the namespace of the laws (floats, or numpy inside
    the compiled batched engine, ``models.lab_stand_batched``). Returns a tuple of 10.
    """
    M, J, l, r, k1, k2, k3, c1, c2, Q, weight_torque, m_a_g, g = c[0], c[1], c[2], c[3], c[4], c[5], c[6], \
        c[7], c[8], c[9], c[10], c[11], c[12]
    J_u, J_m, r_bp, attached, literal, full = c[22], c[23], c[24], c[25], c[26], c[27]
    x1, y1, yb, th, x1t, y1t, ybt, wu, wp = s[0], s[1], s[2], s[3], s[5], s[6], s[7], s[8], s[9]
    vb = r_bp * wp if full else v_prog
    s3 = y1 - yb + x1 * x1 / (2.0 * r)
    s3t = y1t - ybt + x1 * x1t / r
    fux, fuy = imbalance_force_law(c[19], th, wu, xp)
    lam = lambda_r(y1, l, r) if attached else 0.0
    if literal:   # (7a), (7b), (8) as printed: rigid base, c2 on y1' only
        T3, T3_pend = k3 * s3, k3 * s3 + c2 * y1t
        N = M * g + m_a_g * lam - k3 * s3 - c2 * y1t + fuy
    else:
        T3 = k3 * s3 + c2 * s3t                          # tension of k3 (pulls the block up)
        T3_pend = T3
        N = normal_force_law(c[13], c[14], yb, ybt, xp)
    z1, z1t = x1 + y1, x1t + y1t
    F = mu_eq9(x1t - vb, c[15], c[16], c[17], c[18], xp) * N
    x1tt = (-k1 * x1 - k2 * z1 - c1 * z1t - T3 * x1 / r - F + fux) / M
    y1tt = (-k2 * z1 - c1 * z1t - T3_pend - weight_torque * lam - Q / r) * r * r / J if attached else 0.0
    ybtt = 0.0 if literal else (N - M * g + T3 + fuy) / M
    wut = motor_torque_law(c[20], w_ref, wu) / J_u
    # full model: F < 0 drags the belt back; simplified: unused, the pulley follows the program
    wpt = (motor_torque_law(c[21], v_prog / r_bp, wp) + r_bp * F) / J_m if full else 0.0
    return x1t, y1t, ybt, wu, vb / r_bp, x1tt, y1tt, ybtt, wut, wpt
