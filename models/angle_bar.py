"""Mass moment of inertia of the angle-bar pendulum by Steiner's theorem (sec. 2.2 of the
lab-stand paper 001).

The angle bar has two arms of length ``a`` and width ``b`` meeting at the pivot O. The
paper splits its mass into the parts of the rectangles S1 = a b (~0.53 m_a) and
S2 = b (a - b) (~0.47 m_a), applies Steiner's theorem to each about O (J1, J2), sums them into
the closed form ``J_s ~ m_a (b^2/4 + a^2/3 - a b/3)`` and then, "after the second application
of the Steiner theorem", gives ``J = m_a l^2 + J_s`` with the distance
``l = a (b - a) / (sqrt(2) (b - 2 a))`` of the centre of gravity from O.

Note: Steiner's theorem would give the inertia about the centre of gravity as
``J_s - m_a l^2``; the paper adds ``m_a l^2``. Table 1's J = 2.4423e-4 kg m^2 follows from the
paper's formula with m_a = 0.079 kg, which is what the rig uses (as the inertia about the
pivot, the quantity eq. (7b) needs). :func:`angle_bar_inertia` returns every intermediate so
that both readings can be reported.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

TABLE1_J = 2.4423e-4  # kg m^2, Table 1 of the paper


@dataclass(frozen=True)
class AngleBarInertia:
    """Intermediate and final values of sec. 2.2 (SI units).

    Attributes
    ----------
    share_S1, share_S2 : float
        Mass fractions of the rectangles S1 = a b and S2 = b (a - b) (paper: 0.53, 0.47).
    l : float
        Distance of the centre of gravity from the pivot O (m).
    J1, J2 : float
        Inertia of the two parts about O with the paper's 0.53 / 0.47 split (kg m^2).
    J_s : float
        Closed form m_a (b^2/4 + a^2/3 - a b/3) about O (kg m^2).
    J : float
        The paper's pendulum inertia J = m_a l^2 + J_s (kg m^2), Table 1's value.
    J_cg_steiner : float
        What Steiner's theorem gives about the centre of gravity, J_s - m_a l^2 (kg m^2).
    """

    share_S1: float
    share_S2: float
    l: float
    J1: float
    J2: float
    J_s: float
    J: float
    J_cg_steiner: float


def cg_distance(a: float, b: float) -> float:
    """Distance l (m) of the angle bar's centre of gravity from the pivot, sec. 2.2.

    >>> round(cg_distance(0.087, 0.01), 5)
    0.02888
    """
    return a * (b - a) / (math.sqrt(2.0) * (b - 2.0 * a))


def angle_bar_inertia(a: float, b: float, m_a: float) -> AngleBarInertia:
    """The angle bar's inertia by the paper's two applications of Steiner's theorem.

    Parameters
    ----------
    a : float
        Arm length (m), paper: 0.087.
    b : float
        Arm width (m), paper: 0.01; requires 0 < b < a.
    m_a : float
        Mass of the angle bar (kg), >= 0.

    Examples
    --------
    >>> r = angle_bar_inertia(0.087, 0.01, 0.079)
    >>> round(r.share_S1, 2), round(r.share_S2, 2)
    (0.53, 0.47)
    >>> abs(r.J - 2.4423e-4) / 2.4423e-4 < 0.01
    True
    """
    if not (0.0 < b < a):
        raise ValueError(f"angle bar needs 0 < b < a, got a={a!r} m, b={b!r} m")
    if m_a < 0.0:
        raise ValueError(f"m_a must be >= 0 kg, got {m_a!r}")
    s1, s2 = a * b, b * (a - b)
    share1, share2 = s1 / (s1 + s2), s2 / (s1 + s2)
    l = cg_distance(a, b)
    J1 = 0.53 * m_a * ((a**2 + b**2) / 12.0 + ((a - b) / 2.0) ** 2)
    J2 = 0.47 * m_a * (((a - b) ** 2 + b**2) / 12.0 + ((a - b) / 2.0 + b / 2.0) ** 2)
    J_s = m_a * (b**2 / 4.0 + a**2 / 3.0 - a * b / 3.0)
    return AngleBarInertia(share1, share2, l, J1, J2, J_s, m_a * l**2 + J_s, J_s - m_a * l**2)


def mass_for_inertia(J: float, a: float, b: float) -> float:
    """Invert the paper's formula J = m_a (l^2 + J_s/m_a) for m_a (kg).

    >>> round(mass_for_inertia(TABLE1_J, 0.087, 0.01), 4)
    0.079
    """
    unit = angle_bar_inertia(a, b, 1.0)
    return J / unit.J
