"""The lab stand's equations of motion in scalar form: the laws of the coupling forces, the
exact equations the Exudyn rig solves (:func:`exact_rates`) and the paper's truncated reduced
equations (7a)-(7c) in the readings of ``models.lab_stand`` (:func:`paper_reduced_rates`).

Written once with an array namespace ``xp`` and plain arithmetic, so that the same functions
serve the scipy reference (``models.lab_stand.reference_rhs``, floats), the Exudyn rig
(symbolic), the signals (numpy) and the compiled batched engine
(``models.lab_stand_batched``, which compiles these very functions with numba).

The exact equations (docs/lab_stand_exact_equations.md): the block (mass M, rotation locked)
at (x1, y_b), the pendulum turned by the angle -y1/r about its pivot O; the springs k2/c1
(arm end T1 to block point B, rest length :data:`K2_REST_LENGTH`) and k3/c2 (block point A to
arm end T2, rest length r) act along the line between their ends, their dampers on the rate
of that line's length; the pendulum's weight acts at its centre of gravity. With the block
at rest the points sit where the rig puts them: T1 = O + (0, -r), B = T1 + (L2, 0),
T2 = O + (-r, 0), A = T2 - (0, r).
"""
from __future__ import annotations

import math

from models.friction import mu_eq9
from models.numerics import NUMPY, SCALAR

#: The constants of :func:`stand_rates`, in the order of its argument ``c``
#: (``models.lab_stand.rate_constants``); ``attached``, ``literal``, ``full``, ``exact`` are
#: 1.0 or 0.0; ``L2`` is the rest length of k2 (m), which only the exact equations see.
RATE_CONSTANTS = ("M", "J", "l", "r", "k1", "k2", "k3", "c1", "c2", "Q", "weight_torque", "m_a_g", "g",
                  "k_by", "c_by", "mu0", "alpha", "beta", "gamma", "unbalance", "d_un", "d_drive", "J_u", "J_m",
                  "r_bp", "attached", "literal", "full", "exact", "L2")
#: Rest length of the k2 spring (m): it lies horizontal between T1 and B at rest. The
#: truncated equations do not see it (only its stiffness enters eq. 7); the exact ones do.
K2_REST_LENGTH = 0.03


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


def paper_reduced_rates(c, s, v_prog, w_ref, xp=SCALAR):
    """Time derivative of the state ``s`` (``models.lab_stand.STATE`` order, SI) by the
    paper's truncated reduced equations (7a)-(7c) (x1^2/2r, lambda_r to third order).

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


def exact_rates(c, s, v_prog, w_ref, xp=SCALAR):
    """Time derivative of the state ``s`` (``models.lab_stand.STATE`` order, SI) by the
    equations the Exudyn rig solves on the rigid frame: the springs k2/c1 and k3/c2 with their
    exact geometry, the pendulum's weight at its centre of gravity, and the base, friction,
    imbalance and motor laws of :func:`paper_reduced_rates` (project reading). Arguments and
    result as there; the constant ``literal`` is ignored.
    """
    M, J, l, r, k1, k2, k3, c1, c2, Q, m_a_g, g = c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8], c[9], \
        c[11], c[12]
    J_u, J_m, r_bp, attached, full, L2 = c[22], c[23], c[24], c[25], c[27], c[29]
    x1, y1, yb, th, x1t, y1t, ybt, wu, wp = s[0], s[1], s[2], s[3], s[5], s[6], s[7], s[8], s[9]
    vb = r_bp * wp if full else v_prog
    fux, fuy = imbalance_force_law(c[19], th, wu, xp)
    N = normal_force_law(c[13], c[14], yb, ybt, xp)
    F = mu_eq9(x1t - vb, c[15], c[16], c[17], c[18], xp) * N
    fx, fy, gy = fux - F - k1 * x1, fuy + N - M * g, 0.0
    if attached:
        su, cu = xp.sin(y1 / r), xp.cos(y1 / r)
        # k2/c1 from T1 = O + r (-sin u, -cos u) to B: (d2x, d2y) = B - T1, T2 its tension
        d2x, d2y = x1 + L2 + r * su, yb - r + r * cu
        n2 = xp.sqrt(d2x * d2x + d2y * d2y)
        e2x, e2y = d2x / n2, d2y / n2
        t2 = k2 * (n2 - L2) + c1 * (e2x * (x1t + cu * y1t) + e2y * (ybt - su * y1t))
        # k3/c2 from A to T2 = O + r (-cos u, sin u): (d3x, d3y) = T2 - A
        d3x, d3y = r - r * cu - x1, r + r * su - yb
        n3 = xp.sqrt(d3x * d3x + d3y * d3y)
        e3x, e3y = d3x / n3, d3y / n3
        t3 = k3 * (n3 - r) + c2 * (e3x * (su * y1t - x1t) + e3y * (cu * y1t - ybt))
        fx += t3 * e3x - t2 * e2x
        fy += t3 * e3y - t2 * e2y
        # generalized forces on y1 (dT1/dy1 = (-cos u, sin u), dT2/dy1 = (sin u, cos u)): the
        # springs, the weight m_a g at the c.g. O + l/sqrt2 (-cos u - sin u, sin u - cos u), Q
        gy = (t2 * (su * e2y - cu * e2x) - t3 * (su * e3x + cu * e3y)
              - m_a_g * l / (math.sqrt(2.0) * r) * (su + cu) - Q / r) * r * r / J
    wut = motor_torque_law(c[20], w_ref, wu) / J_u
    wpt = (motor_torque_law(c[21], v_prog / r_bp, wp) + r_bp * F) / J_m if full else 0.0
    return x1t, y1t, ybt, wu, vb / r_bp, fx / M, gy, fy / M, wut, wpt


def stand_rates(c, s, v_prog, w_ref, xp=SCALAR):
    """The state derivative by the equations the constants ``c`` name: :func:`exact_rates`
    where ``c``'s ``exact`` is 1, else :func:`paper_reduced_rates` (in its reading)."""
    if c[28] > 0.5:
        return exact_rates(c, s, v_prog, w_ref, xp)
    return paper_reduced_rates(c, s, v_prog, w_ref, xp)
