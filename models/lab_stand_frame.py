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
gives the generalized forces ``(F_x, F_y, F . R'(psi) a)`` (virtual work; a = ``-kappa c0``,
:meth:`HingedBody.lever`).

Every formula takes an array namespace ``xp`` (``models.numerics``): the rig evaluates them
on Exudyn's symbolic engine, its signals on numpy arrays.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from models.angle_bar import angle_bar_inertia
from models.numerics import NUMPY
from models.parameters import Parameter

#: The frame of ``frame-mode-sweep`` and of the rig before the post (one body on its mount):
#: mass (kg), mount mode (Hz), damping ratio.
FRAME_MASS, FRAME_MODE_HZ, FRAME_DAMPING_RATIO = 2.0, 210.0, 0.05


def mount(mass: float, mode_hz: float, damping_ratio: float) -> tuple[float, float]:
    """Stiffness (N/m) and damping (N s/m) of a mount that gives ``mass`` (kg) the mode
    ``mode_hz`` (Hz) with ``damping_ratio`` (-): k = m (2 pi f)^2, c = 2 zeta sqrt(k m).

    >>> k, c = mount(2.0, 210.0, 0.05)
    >>> round(k), round(c, 1)
    (3481996, 263.9)
    """
    k = mass * (2.0 * math.pi * mode_hz) ** 2
    return k, 2.0 * damping_ratio * math.sqrt(k * mass)


def _p(name, value, unit, source, low=0.0, high=math.inf, low_open=False, description=""):
    return Parameter(name, value, unit, source, low, high, low_open, False, description)


#: The frame of the Table 2 cases (docs/lab_stand_frame.md, "The structure"): chosen masses (kg),
#: damping ratios of the foam boards and of the post's bolted joint, the bed's mode along the
#: belt (Hz), and the stiffnesses (N/m) that rig calibrate identified (STRUCTURE_CALIBRATION).
BED_MASS, POST_MASS, FOAM_DAMPING, POST_DAMPING, BED_ALONG_HZ = 4.0, 0.3, 0.05, 0.02, 1050.0
K_FY, K_PX, K_PY = 6.92e7, 1.32e6, 8.48e6
STRUCTURE_CALIBRATION = ("the three strongest lines of 250-1000 Hz in case 1's pendulum laser at 300, 600 and 850 Hz "
                         "(Fig. 7; rig calibrate case1, 6 s, 24 evaluations: 300, 600, 836 Hz, residuals 0, 0, -1.6 %, "
                         "the start from the linear modes was the best; docs/lab_stand_frame.md)")
#: The stepper drive's jolt (option drive = stepper): impulse (N s) and direction (deg).
JOLT_NS, JOLT_DEG = 0.2, 45.0
JOLT_CALIBRATION = ("Fig. 7's weakest line, 850 Hz, 8 dB out of case 1's pendulum-laser floor (rig calibrate case1, "
                    "6 s, 12 evaluations: 0.2007 N s, 7.95 dB; 4.6 dB at 0.1 N s): a jolt of 640 N peak, far beyond "
                    "what a stepper's torque gives (docs/lab_stand_frame.md)")


def one_body_frame(mode_hz: float = FRAME_MODE_HZ, damping_ratio: float = FRAME_DAMPING_RATIO,
                   mass: float = FRAME_MASS) -> dict:
    """The frame of before the structure (and of ``frame-mode-sweep``): one body of ``mass`` (kg)
    that carries the belt base, the drive, the pendulum and k1, on a mount of ``mode_hz`` (Hz)
    along and normal to the belt with ``damping_ratio``; the parameter changes (no post).

    >>> one_body_frame()["k_fx"], one_body_frame()["m_post"]
    (3482000.0, 0.0)
    """
    k, c = mount(mass, mode_hz, damping_ratio)
    k, c = round(k, -3), round(c, 1)
    return {"m_f": mass, "k_fx": k, "k_fy": k, "c_fx": c, "c_fy": c, "m_post": 0.0}


def _damper(k: float, mass: float, zeta: float) -> float:
    return round(2.0 * zeta * math.sqrt(k * mass), 1)


def frame_parameters() -> list[Parameter]:
    """The compliant frame's parameters (option ``frame = compliant``; docs/lab_stand_frame.md):
    the bed on its mount (``m_f``, ``k_fx``, ``k_fy``, ``c_fx``, ``c_fy``), the post on the bed
    that carries the pendulum's pivot and k1's clamp (``m_post``, ``k_px``, ``k_py``, ``c_px``,
    ``c_py``; ``m_post = 0``: no post, the pendulum and k1 on the bed) and the stepper drive's
    jolt on the bed (``drive_jolt_Ns``, ``drive_jolt_deg``, ``cycle_microsteps``; option
    ``drive = stepper``)."""
    k_fx = round(mount(BED_MASS, BED_ALONG_HZ, FOAM_DAMPING)[0], -3)
    return [
        _p("m_f", BED_MASS, "kg", "not given; the bed that carries the belt, its rollers and the drive unit, on the "
           "polystyrene boards (sec. 5): the order of a few kg of aluminium", low_open=True,
           description="frame (bed) mass (option frame = compliant)"),
        _p("k_fx", k_fx, "N/m", f"not given; chosen: the bed's mode along the belt at {BED_ALONG_HZ:g} Hz, above "
           "Fig. 7's band (its feet hold it on the boards along the belt; a lower mode would move the belt base "
           "under the block, which the block's laser would show)", description="mount stiffness along the belt"),
        _p("k_fy", K_FY, "N/m", f"calibrated: {STRUCTURE_CALIBRATION}", low_open=True,
           description="mount stiffness normal to the belt (the boards' compression)"),
        _p("c_fx", _damper(k_fx, BED_MASS, FOAM_DAMPING), "N s/m", f"not given; damping ratio {FOAM_DAMPING:g} of the "
           "bed on the foam boards (loss factor ~0.1)", description="mount damping along the belt"),
        _p("c_fy", _damper(K_FY, BED_MASS, FOAM_DAMPING), "N s/m", f"not given; damping ratio {FOAM_DAMPING:g}, as "
           "c_fx", description="mount damping normal to the belt"),
        _p("m_post", POST_MASS, "kg", "not given; the upright on the bed that carries the pendulum's pivot and k1's "
           "clamp (Figs. 1-3: the pendulum hangs on the stand's structure); 0: no post, both on the bed",
           description="mass of the post on the bed"),
        _p("k_px", K_PX, "N/m", f"calibrated: {STRUCTURE_CALIBRATION}", description="post on the bed, along the belt "
           "(its sway)"),
        _p("k_py", K_PY, "N/m", f"calibrated: {STRUCTURE_CALIBRATION}", description="post on the bed, normal to the "
           "belt (its length)"),
        _p("c_px", _damper(K_PX, POST_MASS, POST_DAMPING), "N s/m", f"not given; damping ratio {POST_DAMPING:g} of the "
           "post's bolted joint (aluminium, loss factor ~0.04)", description="damping of k_px"),
        _p("c_py", _damper(K_PY, POST_MASS, POST_DAMPING), "N s/m", f"not given; damping ratio {POST_DAMPING:g}, as "
           "c_px", description="damping of k_py"),
        _p("drive_jolt_Ns", JOLT_NS, "N s", f"calibrated: {JOLT_CALIBRATION}",
           description="impulse of the stepper drive's jolt on the bed, once per electrical cycle of its motor"),
        _p("drive_jolt_deg", JOLT_DEG, "deg", "not given; chosen: half along, half normal to the belt, where the three "
           "lines of Fig. 7 stand out in the pendulum's laser (normal to the belt, 90 deg, the post's sway at 300 Hz "
           "stays under the floor)", low=-360.0, high=360.0,
           description="direction of the drive's jolt from the belt (option drive = stepper)"),
        _p("cycle_microsteps", 80.0, "-", "sec. 4: micro-step 0.72/8 deg, 8 micro-steps per 0.72 deg full step of a "
           "5-phase motor (500 steps per turn), whose electrical cycle spans 10 full steps", low=1.0, high=1e4,
           description="micro-steps per electrical cycle of the stepper (the period of its pattern)"),
    ]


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
        common centre of mass's share of the pendulum (``(0, 0)``: the pivot, :meth:`lever`)."""
        return (s[0] - self.kappa * self.c0[0], s[1] - self.kappa * self.c0[1])

    def coordinates(self, u, u_t, psi, psi_t) -> tuple:
        """``(w, w_t)`` of the body at displacement ``u`` (m), velocity ``u_t`` (m/s), the
        pendulum at ``psi`` (rad), ``psi_t`` (rad/s): the start of a run."""
        cs = rotation(psi)
        rc, b, k = turned(self.c0, cs), turned_rate(self.c0, cs), self.kappa
        return ((float(u[0] + k * (rc[0] - self.c0[0])), float(u[1] + k * (rc[1] - self.c0[1]))),
                (float(u_t[0] + k * psi_t * b[0]), float(u_t[1] + k * psi_t * b[1])))

    def body(self, w, psi, xp=NUMPY) -> tuple:
        """The body's displacement (m) at ``w`` (m) and the pendulum's angle ``psi`` (rad):
        ``w + R a - a`` with ``a`` the pivot's :meth:`arm`, written as ``rho (cos(psi + phi0),
        sin(psi + phi0))`` (:meth:`lever`): one cosine and one sine where ``R a`` needs two of
        each (a symbolic expression evaluates every reference again)."""
        rho, phi0 = self._pivot_polar
        a = self.arm((0.0, 0.0))
        return (w[0] + rho * xp.cos(psi + phi0) - a[0], w[1] + rho * xp.sin(psi + phi0) - a[1])

    def body_velocity(self, w_t, psi, psi_t, xp=NUMPY) -> tuple:
        """The body's velocity (m/s) at ``w_t`` (m/s), ``psi`` (rad) and ``psi_t`` (rad/s):
        ``w' + psi' R' a``."""
        b = self.lever(psi, xp)
        return (w_t[0] + psi_t * b[0], w_t[1] + psi_t * b[1])

    def lever(self, psi, xp=NUMPY) -> tuple:
        """``R'(psi) a`` (m), ``a`` the pivot's :meth:`arm`: a force ``f`` (N) on the body gives
        the generalized forces ``(f_x, f_y, f . lever)`` on ``(w_x, w_y, psi)``."""
        rho, phi0 = self._pivot_polar
        return (-rho * xp.sin(psi + phi0), rho * xp.cos(psi + phi0))

    @property
    def _pivot_polar(self) -> tuple:
        """``(rho, phi0)``: the pivot's :meth:`arm` as length (m) and angle (rad)."""
        a = self.arm((0.0, 0.0))
        return math.hypot(a[0], a[1]), math.atan2(a[1], a[0])

    def point(self, s, w, cs) -> tuple:
        """Displacement (m) of the pendulum's point at ``s`` (m) from the pivot (reference
        position; ``(0, 0)`` is the pivot, which moves with the body): ``w + R a - a``, a the
        :meth:`arm`."""
        a = self.arm(s)
        ra = turned(a, cs)
        return (w[0] + ra[0] - a[0], w[1] + ra[1] - a[1])


def spring_damper(d, dv, k: float, c: float, length: float, xp=NUMPY):
    """The factor g (N/m) of a spring-damper of stiffness ``k``, damping ``c`` and rest
    ``length``, stretched by ``d`` = p1 - p0 (m) at the rate ``dv`` = v1 - v0 (m/s): the force on
    the end p1 is ``-g d`` (the end p0 takes ``+g d``), ``g = k (L - length) / L + c L' / L``,
    as Exudyn's ``SpringDamper`` (L = |d|)."""
    dd = d[0] * d[0] + d[1] * d[1]
    g = k - k * length / xp.sqrt(dd)
    return g + c * (d[0] * dv[0] + d[1] * dv[1]) / dd if c != 0.0 else g

@dataclass(frozen=True)
class StructureModes:
    """The linear modes of the compliant frame with the block on its soft base (no friction, the
    pendulum free to turn on its hinge, its soft springs left out: the modes above some ten Hz).

    Attributes
    ----------
    frequencies_hz : ndarray
        Undamped natural frequencies, ascending (Hz).
    shapes : ndarray
        Columns: the mode shapes on :attr:`coordinates`, each scaled to its largest entry 1.
    coordinates : tuple of str
        ``block_y``, ``bed_x``, ``bed_y`` and, with a post, ``post_x``, ``post_y`` (the pivot).
    """

    frequencies_hz: np.ndarray
    shapes: np.ndarray
    coordinates: tuple


def pendulum_apparent_mass(m_a: float, J_O: float, c0, psi: float = 0.0) -> np.ndarray:
    """The 2x2 mass (kg) the pendulum adds at its pivot when the pivot shakes faster than its
    springs follow: ``m_a (I - m_a b b^T / J_O)``, b = R'(psi) c0 (its turn takes up the part of
    the pivot's motion along b)."""
    b = np.array(turned_rate(c0, rotation(psi)), dtype=float)
    return m_a * (np.eye(2) - m_a * np.outer(b, b) / J_O)


def pendulum_cg(p) -> tuple:
    """The pendulum's centre of gravity from its pivot (m), on the diagonal of the angle bar
    (its arms to the left and downward, sec. 2.2)."""
    l = angle_bar_inertia(p["a"], p["b"], 1.0).l
    return (-l / math.sqrt(2.0), -l / math.sqrt(2.0))


def structure_modes(p, psi: float = 0.0) -> StructureModes:
    """The modes of frame and block (:class:`StructureModes`) of the parameters ``p``: the block
    (M = m + m_s) on the soft base ``k_by`` on the bed (``m_f``) on its mount (``k_fx``, ``k_fy``),
    and with a post (``m_post`` > 0) the post on the bed (``k_px``, ``k_py``) carrying the pendulum
    (``m_a``, inertia J about the pivot, sec. 2.2, at the angle ``psi``), else the pendulum on the
    bed."""
    post = p["m_post"] > 0.0
    J_O, c0 = angle_bar_inertia(p["a"], p["b"], max(p["m_a"], 1e-300)).J, pendulum_cg(p)
    names = ("block_y", "bed_x", "bed_y") + (("post_x", "post_y") if post else ())
    n = len(names)
    mass, stiff = np.zeros((n, n)), np.zeros((n, n))

    def spring(i, j, k):   # a spring between coordinates i and j (j None: to the room)
        stiff[i, i] += k
        if j is not None:
            stiff[j, j] += k
            stiff[i, j] -= k
            stiff[j, i] -= k

    mass[0, 0] = p["m"] + p["m_s"]
    mass[1, 1] = mass[2, 2] = p["m_f"]
    carrier = slice(3, 5) if post else slice(1, 3)
    mass[carrier, carrier] += pendulum_apparent_mass(p["m_a"], J_O, c0, psi) if p["m_a"] > 0.0 else 0.0
    spring(0, 2, p["k_by"])
    spring(1, None, p["k_fx"])
    spring(2, None, p["k_fy"])
    if post:
        mass[3, 3] += p["m_post"]
        mass[4, 4] += p["m_post"]
        spring(3, 1, p["k_px"])
        spring(4, 2, p["k_py"])
    w2, vec = np.linalg.eig(np.linalg.solve(mass, stiff))
    order = np.argsort(w2.real)
    shapes = vec[:, order].real
    shapes = shapes / np.abs(shapes).max(axis=0)
    return StructureModes(np.sqrt(np.maximum(w2.real[order], 0.0)) / (2.0 * math.pi), shapes, names)


#: The coordinate of a mode's largest motion -> the parameter named in the step check's message.
MODE_KEYS = {"block_y": "k_by", "bed_x": "k_fx", "bed_y": "k_fy", "post_x": "k_px", "post_y": "k_py"}


def post_rates(p) -> dict[str, float]:
    """The fastest rates (1/s) that a post adds to the step check (``m_post`` > 0; else none):
    each mode of :func:`structure_modes` whose largest motion is the post's, keyed by its
    stiffness (``k_px``, ``k_py``), and the post's dampers over its mass."""
    if p["m_post"] <= 0.0:
        return {}
    modes, rates = structure_modes(p), {}
    for f, shape in zip(modes.frequencies_hz, modes.shapes.T):
        key = MODE_KEYS[modes.coordinates[int(np.argmax(np.abs(shape)))]]
        if key in ("k_px", "k_py"):
            rates[key] = max(rates.get(key, 0.0), float(2.0 * math.pi * f))
    carrier = p["m_post"] + p["m_a"] * pendulum_cg_share(p)
    rates["c_px"], rates["c_py"] = p["c_px"] / carrier, p["c_py"] / carrier
    return rates


def pendulum_cg_share(p) -> float:
    """The smallest share of its mass the pendulum adds at a shaking pivot: J_cg / J (its turn
    takes up the rest, :func:`pendulum_apparent_mass`)."""
    if p["m_a"] <= 0.0:
        return 0.0
    bar = angle_bar_inertia(p["a"], p["b"], p["m_a"])
    return (bar.J - p["m_a"] * bar.l ** 2) / bar.J


def cycle_travel(p) -> float:
    """The belt's travel (m) per electrical cycle of the stepper: ``cycle_microsteps`` micro-steps of
    ``microstep_deg`` at the motor, through ``gear_ratio`` to the pulley of radius ``r_bp``.

    >>> from models.lab_stand import machine_driven_chain_table1
    >>> round(1e3 * cycle_travel(machine_driven_chain_table1()), 4)
    1.0053
    """
    return p["cycle_microsteps"] * math.radians(p["microstep_deg"] / p["gear_ratio"]) * p["r_bp"]


def stepper_jolt(travel, speed, p, xp=NUMPY):
    """Force (N) of the stepper drive's jolt on its mount at the belt's ``travel`` (m) and speed
    (m/s): one jolt of impulse ``drive_jolt_Ns`` per electrical cycle of the motor
    (:func:`cycle_travel` of belt), a Gaussian pulse an eighth of a micro-step's period wide
    (sigma = 1 / (8 f_microstep)); its comb of lines at the electrical frequency's multiples
    (12.5 Hz at 1000 steps/s) falls by 1.9 dB at 850 Hz. Its rate and width follow the belt's
    speed (a slower belt, slower steps)."""
    n, dx = p["cycle_microsteps"], cycle_travel(p)
    phase = xp.mod(xp.abs(travel) / dx, 1.0) - 0.5        # the jolt at mid-cycle
    return p["drive_jolt_Ns"] * 8.0 * n * xp.abs(speed) / (dx * math.sqrt(2.0 * math.pi)) * xp.exp(
        -32.0 * n * n * phase * phase)
