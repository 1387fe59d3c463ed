"""The compliant frame of the lab stand and the pendulum hinged to it, in coordinates where
their mass matrix is constant (docs/lab_stand_frame.md, "The formulation").

A body that only translates (displacement ``u``, mass ``m_f``) carries the pendulum on a
frictionless hinge at the pivot O; the pendulum (mass ``m_a``, centre of gravity at ``c0``
from O in its reference position, inertia ``J_cg`` about it) turns by ``psi`` from there. In
the coordinates (u, psi) its mass matrix depends on psi (the pivot's acceleration couples to
the turn through ``m_a R'(psi) c0``). In the *barycentric* coordinates

    w = u + kappa (R(psi) c0 - c0),   kappa = m_a / (m_f + m_a),

(the displacement of the common centre of mass of body and pendulum) and psi the kinetic
energy is ``(m_f + m_a) |w'|^2 / 2 + (J_cg + mu l^2) psi'^2 / 2`` with ``mu = m_f m_a / (m_f +
m_a)`` and ``l = |c0|``: the cross terms cancel and ``|R'(psi) c0| = l`` for every psi, so the
mass matrix is the constant ``diag(m_f + m_a, m_f + m_a, J_cg + mu l^2)``. This is exact (no
small-angle step); it holds because the body's mobility is the same in every direction (it
translates in x and y with one mass). A force F on the body (at any point: it does not turn)
and a force on the pendulum at ``s`` from O give the generalized forces of
:meth:`HingedBody.on_body` and :meth:`HingedBody.on_pendulum` (virtual work).

Every formula takes an array namespace ``xp`` (``models.numerics``): the rig evaluates them
on Exudyn's symbolic engine, its signals on numpy arrays.
"""
from __future__ import annotations

from dataclasses import dataclass

from models.numerics import NUMPY


def rotation(psi, xp=NUMPY) -> tuple:
    """``(cos psi, sin psi)``: the turn by ``psi`` (rad, counter-clockwise) that the functions
    below take (a symbolic expression evaluates every reference to a node again, so the
    formulas are written to use each as few times as they can)."""
    return (xp.cos(psi), xp.sin(psi))


def turned(v, cs) -> tuple:
    """``R(psi) v``: the plane vector ``v`` turned by the rotation ``cs`` (:func:`rotation`)."""
    c, s = cs
    return (c * v[0] - s * v[1], s * v[0] + c * v[1])


def turned_rate(v, cs) -> tuple:
    """``R'(psi) v = d/dpsi R(psi) v``."""
    c, s = cs
    return (-s * v[0] - c * v[1], c * v[0] - s * v[1])


@dataclass(frozen=True)
class HingedBody:
    """A translating body with the pendulum hinged to it, in barycentric coordinates
    ``(w_x, w_y, psi)`` (module text). The turn ``cs`` is :func:`rotation` of psi.

    Attributes
    ----------
    m_body : float
        Mass of the body (kg).
    m_a : float
        Mass of the pendulum (kg).
    c0 : tuple
        The pendulum's centre of gravity from the pivot, reference position (m).
    J_cg : float
        The pendulum's inertia about its centre of gravity (kg m^2).
    """

    m_body: float
    m_a: float
    c0: tuple
    J_cg: float

    @property
    def mass(self) -> float:
        """m_body + m_a (kg): the mass of both coordinates w."""
        return self.m_body + self.m_a

    @property
    def kappa(self) -> float:
        """m_a / (m_body + m_a): the pendulum's share of the common centre of mass."""
        return self.m_a / self.mass

    @property
    def inertia(self) -> float:
        """J_cg + mu l^2 (kg m^2): the inertia of the coordinate psi (mu the reduced mass)."""
        return self.J_cg + self.m_body * self.kappa * (self.c0[0] ** 2 + self.c0[1] ** 2)

    def arm(self, s) -> tuple:
        """``s - kappa c0``: the pendulum's point at ``s`` (m, from the pivot) seen from the
        common centre of mass's share of the pendulum (the lever of :meth:`on_pendulum`)."""
        return (s[0] - self.kappa * self.c0[0], s[1] - self.kappa * self.c0[1])

    def coordinates(self, u, u_t, psi, psi_t) -> tuple:
        """``(w, w_t)`` of the body at displacement ``u`` (m), velocity ``u_t`` (m/s), the
        pendulum at ``psi`` (rad), ``psi_t`` (rad/s): the start of a run."""
        cs = rotation(psi)
        rc, b, k = turned(self.c0, cs), turned_rate(self.c0, cs), self.kappa
        return ((float(u[0] + k * (rc[0] - self.c0[0])), float(u[1] + k * (rc[1] - self.c0[1]))),
                (float(u_t[0] + k * psi_t * b[0]), float(u_t[1] + k * psi_t * b[1])))

    def body(self, w, cs) -> tuple:
        """The body's displacement (m) at ``w`` (m) and the turn ``cs``."""
        return self.point((0.0, 0.0), w, cs)

    def body_velocity(self, w_t, cs, psi_t) -> tuple:
        """The body's velocity (m/s) at ``w_t`` (m/s), the turn ``cs`` and ``psi_t`` (rad/s)."""
        return self.point_velocity((0.0, 0.0), w_t, cs, psi_t)

    def point(self, s, w, cs) -> tuple:
        """Displacement (m) of the pendulum's point at ``s`` (m) from the pivot (reference
        position; ``(0, 0)`` is the pivot, which moves with the body): ``w + R a - a``, a the
        :meth:`arm`."""
        a = self.arm(s)
        ra = turned(a, cs)
        return (w[0] + ra[0] - a[0], w[1] + ra[1] - a[1])

    def point_velocity(self, s, w_t, cs, psi_t) -> tuple:
        """Velocity (m/s) of the pendulum's point at ``s`` from the pivot: ``w' + psi' R' a``."""
        b = turned_rate(self.arm(s), cs)
        return (w_t[0] + psi_t * b[0], w_t[1] + psi_t * b[1])

    def on_body(self, f, cs) -> tuple:
        """Generalized forces ``(Q_wx, Q_wy, Q_psi)`` of the force ``f`` (N) on the body."""
        return self.on_pendulum(f, (0.0, 0.0), cs)

    def on_pendulum(self, f, s, cs) -> tuple:
        """Generalized forces ``(Q_wx, Q_wy, Q_psi)`` of the force ``f`` (N) on the pendulum at
        ``s`` (m) from the pivot (``(0, 0)``: on the body): ``(f, f . R' a)``."""
        b = turned_rate(self.arm(s), cs)
        return (f[0], f[1], f[0] * b[0] + f[1] * b[1])


def spring_damper(d, dv, k: float, c: float, length: float, xp=NUMPY):
    """The factor g (N/m) of a spring-damper of stiffness ``k``, damping ``c`` and rest
    ``length``, stretched by ``d`` = p1 - p0 (m) at the rate ``dv`` = v1 - v0 (m/s): the force on
    the end p1 is ``-g d`` (the end p0 takes ``+g d``), ``g = k (L - length) / L + c L' / L``,
    as Exudyn's ``SpringDamper`` (L = |d|)."""
    dd = d[0] * d[0] + d[1] * d[1]
    g = k - k * length / xp.sqrt(dd)
    return g + c * (d[0] * dv[0] + d[1] * dv[1]) / dd if c != 0.0 else g
