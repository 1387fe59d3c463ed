"""The lab stand of paper 001: parameters and the reduced equations.

System (docs/physics_reference.md, "1. The lab stand"): a block C of mass M = m + m_s on a moving belt B (friction law
eq. 9 with a varying normal force), held by the flat spring k1 to the frame and coupled by
k2/c1 and by the vertical spring k3/c2 to an angle-bar pendulum D (inertia J about its pivot,
constant torque Q); an imbalanced rotor A on the block; the belt driven at a prescribed speed
(*simplified* model) or by a DC motor with the friction torque fed back (*full* model, eq. 1).

Numeric values are a :class:`~models.parameters.ParameterSet`
(:func:`machine_driven_chain_table1`); the categorical choices (model variant, laser noise,
belt program) are :class:`~models.options.Options` (:func:`lab_stand_options`). The laws of
the coupling forces are written once, as functions of an array namespace ``xp``, and used by
the Exudyn rig (symbolic), by the reference ODE below (floats) and by the rig's signals
(numpy): :class:`BaseContact` (the soft base's normal force, the friction force of eq. 9)
and :class:`Motors` (the imbalance force, the exciter's and the belt drive's torques).

This module is the independent reference: eqs. (7a)-(7c) written out with the readings
stated below, solved with scipy. The Exudyn rig (``rig.lab_stand.rig``) builds the same machine
from bodies and connectors with exact geometry; the two agree to the paper's order of
truncation.

Readings taken where the paper is ambiguous or inconsistent (each reported in the findings):

* (7b) has ``M g lambda_r`` while (8) has ``m_a g lambda_r``: the gravity torque of the
  pendulum is its own weight, ``m_a g lambda_r r``, used in (7b).
* (8) adds ``m_a g lambda_r`` to the block's normal force although the pendulum pivots on the
  frame: the rig takes the normal force as the contact force of the soft base (vertical
  dynamics of the block), which balances gravity, the k3/c2 spring, the imbalance force and
  the block's inertia (the term ``M y''`` of the friction formula (2)); the pendulum's weight
  is carried by its pivot.
* Signs: ``z1 = x1 + y1`` (the k2 stretch), the k3 stretch ``s3 = y1 - y_b + x1^2/(2 r)``
  (y_b: the block's vertical displacement, < 0 pressing into the belt); the imbalance force on
  the block is ``m_u r_un w^2 (cos th, sin th)`` with y upward.
* J is the inertia about the pivot, from the paper's formula of sec. 2.2 (``models.angle_bar``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from models.angle_bar import TABLE1_J, angle_bar_inertia, mass_for_inertia
from models.drive_programs import Constant, LinearSweep, belt_speed_from_pulley
from models.friction import mu_eq9
from models.friction_sets import friction_option
from models.lab_stand_equations import (  # noqa: F401  (re-exported: the laws of the stand)
    K2_REST_LENGTH,
    RATE_CONSTANTS,
    exact_rates,
    imbalance_force_law,
    lambda_r,
    motor_torque_law,
    normal_force_law,
    paper_reduced_rates,
    stand_rates,
)
from models.lab_stand_frame import (  # noqa: F401 (re-exported: the frame's parameters)
    FRAME_DAMPING_RATIO,
    FRAME_MASS,
    FRAME_MODE_HZ,
    frame_parameters,
    mount,
    one_body_frame,
    post_rates,
)
from models.lab_stand_friction import LAWS as FRICTION_LAWS
from models.lab_stand_friction import UNFIT as FRICTION_UNFIT
from models.lab_stand_friction import entries as friction_entries
from models.numerics import NUMPY, SCALAR, newton_root
from models.options import Option, Options
from models.parameters import Parameter, ParameterError, ParameterSet, check_instance

G = 9.81  # m/s^2

_INF = math.inf


def _p(name, value, unit, source, low=0.0, high=_INF, low_open=False, description=""):
    return Parameter(name, value, unit, source, low, high, low_open, False, description)


def machine_driven_chain_table1() -> ParameterSet:
    """The lab stand's parameter set: Table 1 of paper 001 and the values it leaves out.

    Every value the paper does not give is chosen and says so in its ``source``.
    """
    a, b = 0.087, 0.01
    m_a = round(mass_for_inertia(TABLE1_J, a, b), 4)
    return ParameterSet("MachineDrivenChain_Table1", [
        _p("m", 0.1, "kg", "Table 1", low_open=True, description="block mass"),
        _p("m_s", 0.14, "kg", "not given; taken = Table 1's m_u (motors and disk ride on the block), M = 0.24 kg",
           description="mass of the exciter (motors, disk) on the block"),
        _p("m_u", 0.14, "kg", "Table 1", description="mass of the unbalanced rotor (eq. 3)"),
        _p("r_un", 1.5e-6, "m", "not given; chosen so that m_u r_un w^2 = 0.33 N at 200 Hz (14% of the block weight: "
                                "'small amplitude unbalancing')",
           high=0.05, description="eccentricity of the rotor's centre of mass"),
        _p("J_u", 7.0e-6, "kg m^2", "not given; a 0.14 kg disk of radius 10 mm", low_open=True,
           description="rotor inertia"),
        _p("omega_un", 0.0, "rad/s", "Table 2 'forcing on': 1256.6 rad/s (MT68 near 12,000 rpm, 200 Hz); 0 = exciter "
                                     "off",
           high=2000.0, description="rotor speed (program target)"),
        _p("d_un", 3.3e-7, "N m s", "not given; two MT68 motors, 0.21e-3 N m each over their 1267 rad/s no-load speed",
           low_open=True, description="rotor motor torque-speed slope"),
        _p("a", a, "m", "sec. 2.2", low_open=True, description="angle-bar arm length"),
        _p("b", b, "m", "sec. 2.2", low_open=True, description="angle-bar arm width"),
        _p("m_a", m_a, "kg", "not given; the paper's J formula (sec. 2.2) inverted with Table 1's J",
           description="angle-bar mass (0 detaches the pendulum, with k2 = k3 = 0)"),
        _p("r", 0.078, "m", "Table 1 (r1 = r2 = r)", low_open=True, description="pendulum arm radius of k2 and k3"),
        _p("Q", 0.0605, "N m", "Table 1", low=-_INF, description="constant torque on the pendulum"),
        _p("k1", 367.0, "N/m", "Table 1", description="flat spring block-frame"),
        _p("k2", 76.0, "N/m", "Table 1", description="flat spring block-pendulum"),
        _p("k3", 69.0, "N/m", "Table 1", description="vertical spring block-pendulum"),
        _p("c1", 0.0156, "N s/m", "Table 1", description="damping of k2"),
        _p("c2", 0.0, "N s/m", "Table 1", description="damping of k3"),
        _p("mu0", 0.5, "-", "Table 1", description="friction law eq. (9)"),
        _p("alpha", 200.0, "s/m", "Table 1 (written dimensionless; alpha V must be)", low_open=True,
           description="sharpness of eq. (9) near V = 0"),
        _p("beta", 0.7, "-", "Table 1", description="spike of eq. (9) near V = 0"),
        _p("gamma", 3.0, "s/m", "Table 1 (written dimensionless)", description="decay of eq. (9) with |V|"),
        _p("k_by", 1.0e6, "N/m", "not given; order of a rubber-backed belt under the block (vertical mode ~325 Hz)",
           low_open=True, description="normal stiffness of the soft base"),
        _p("c_by", 98.0, "N s/m", "not given; damping ratio 0.1 of the vertical mode", description="normal damping "
                                                                                                   "of the base"),
        *frame_parameters(),
        _p("r_bp", 0.1, "m", "not given; chosen so that 7.2 deg/s gives 12.6 mm/s, on the falling branch of eq. (9)",
           low_open=True, description="pulley radius"),
        _p("omega_p", 7.2, "deg/s", "Table 2 / Figs. 7-14", description="pulley speed (program start)"),
        _p("t_sweep", 20.0, "s", "Figs. 11-14: 7.2 deg/s to 0 in 20 s", low_open=True,
           description="duration of the linear sweep (option belt = sweep)"),
        _p("steps_per_s", 0.0, "1/s", "sec. 4: 1000, 3000, 10000 steps/s; 0 = drive set by omega_p",
           high=1e6, description="stepper square-wave frequency (replaces omega_p when > 0)"),
        _p("microstep_deg", 0.72 / 8, "deg", "sec. 4: micro-step 0.72/8 deg", low_open=True),
        _p("gear_ratio", 12.5, "-", "not given; 1000 steps/s at 0.09 deg then turn the pulley at Table 2's 7.2 deg/s",
           low_open=True, description="stepper shaft over pulley speed"),
        _p("J_m", 5.0e-3, "kg m^2", "not given; motor rotor (~1e-5 kg m^2) through a 12.5:1 gear plus a 0.1 m pulley",
           low_open=True,
           description="drive inertia at the pulley (option model = full)"),
        _p("b_m", 1.0e-3, "N m s", "not given", description="gear friction b (eq. 1)"),
        _p("T_l", 0.01, "N m", "not given", description="constant load torque (eq. 1); the motor law adds it to T_e, "
           "so it cancels"),
        _p("d_m", 5.0, "N m s", "not given; motor torque-speed slope at the pulley: ~20% speed drop under the mean "
                                "friction load, a drive soft enough for the feedback to show",
           low_open=True, description="DC motor model T_e = d_m (w_ref - w) + b w_ref + T_l"),
        _p("g", G, "m/s^2", "standard gravity", low_open=True),
        _p("sample_rate", 2000.0, "Hz", "sec. 4: laser sensors at 2000 readings/s", low=10.0, high=20000.0,
           description="sensor sample rate (alias sensor_rate)"),
        _p("h", 2.5e-4, "s", "fixed RK4 step of the rig: 20 steps per 200 Hz rotor turn, 2 per 2000 Hz sample; "
           "0.13 um from h = 5e-5 over 4 s with the exciter on", low=1e-6, high=1e-3),
        *friction_entries(("mu0", "alpha", "beta", "gamma")),
    ], note=("Paper 001 (authors and year not in the seed text): 'Influence of weak structural vibrations on a "
             "machine-driven "
             "chain of mechanical oscillators with friction under varying normal forces' (seed 001). "
             "k_bx is not modelled: with the regularized law (9) the belt surface is taken rigid along x (the "
             "bristles of friction = lugre, dahl play it). "
             "The lasers (sec. 4) stand on the floor and read x relative to the room: the block laser the block's "
             "centre, the arm laser the pendulum arm's k2 end T1 (r below the pivot); with frame = compliant the "
             "frame's motion is in both readings."))


def lab_stand_options(**defaults: str) -> Options:
    """The stand's categorical choices (``rig show case1`` lists them).

    * ``model``: ``simplified`` (the belt runs at its speed program) or ``full`` (a DC motor
      drives the pulley toward the program and the friction force brakes it, eq. 1);
    * ``noise``: ``off`` (the laser signals are the exact displacements) or ``laser`` (with the
      errors of sec. 4: repeatability 0.8 um as noise, linearity 12 um as a bow);
    * ``belt``: the belt speed program, ``constant`` (from ``omega_p``, or ``steps_per_s``) or
      ``sweep`` (linear from that speed to 0 in ``t_sweep``, Figs. 11-14);
    * ``frame``: ``rigid`` (the pendulum's pivot, the k1 anchor, the belt base and the drive are
      fixed to the room, as eq. 7 has it) or ``compliant`` (the belt base and the drive on a bed
      ``m_f`` on its mount ``k_fx``, ``k_fy``, ``c_fx``, ``c_fy``, the pivot and the k1 anchor on a
      post ``m_post`` on the bed: vibration travels through the structure, docs/lab_stand_frame.md);
    * ``friction``: the law of the block on the belt, ``eq9`` (the paper's) or another that fits
      (models/lab_stand_friction.py; ``user``: a law of one's own, docs/friction_laws.md).

    ``defaults`` makes other choices the defaults (an experiment's own set-up), e.g.
    ``lab_stand_options(noise="laser")``; a wrong choice fails with the list of choices.

    >>> lab_stand_options()["model"]
    'simplified'
    >>> lab_stand_options(belt="sweep").changed()
    {}
    """
    options = [
        Option("model", ("simplified", "full"), "simplified",
               "simplified: belt speed prescribed; full: DC motor with friction feedback (eq. 1)"),
        Option("noise", ("off", "laser"), "off",
               "off: exact laser signals; laser: the lasers' errors of sec. 4 (0.8 um noise, 12 um bow)"),
        Option("belt", ("constant", "sweep"), "constant",
               "belt speed program: constant (omega_p or steps_per_s), or a linear sweep to 0 in t_sweep"),
        Option("drive", ("smooth", "stepper"), "smooth",
               "smooth: the belt's drive shakes nothing; stepper: its jolt once per electrical cycle of the stepper "
               "motor shakes the frame's bed (drive_jolt_Ns, drive_jolt_deg, cycle_microsteps; frame = compliant)"),
        Option("frame", ("rigid", "compliant"), "rigid",
               "rigid: pendulum pivot, k1 anchor, belt base and drive fixed to the room (eq. 7); compliant: belt base "
               "and drive on a bed m_f on the boards (k_fx, k_fy, c_fx, c_fy), pivot and k1 anchor on a post m_post on "
               "the bed (k_px, k_py, c_px, c_py; m_post = 0: on the bed): the structure-borne path"),
        friction_option(FRICTION_LAWS, "eq9", FRICTION_UNFIT),
    ]
    unknown = set(defaults) - {o.name for o in options}
    if unknown:
        Options("lab stand", options).option(sorted(unknown)[0])  # raises, naming the options
    options = [replace(o, default=o.check(defaults[o.name], "lab stand")) if o.name in defaults else o
               for o in options]
    return Options("lab stand", options)


# --- the contact of block and belt (written once: rig, reference ODE, signals) ---------------

@dataclass(frozen=True)
class BaseContact:
    """The block on the belt: the soft base's normal force and the friction force of eq. (9).

    Attributes
    ----------
    k_by, c_by : float
        Normal stiffness (N/m) and damping (N s/m) of the soft base.
    mu0, alpha, beta, gamma : float
        The friction law eq. (9) (``models.friction.mu_eq9``).
    """

    k_by: float
    c_by: float
    mu0: float
    alpha: float
    beta: float
    gamma: float

    @classmethod
    def of(cls, p) -> "BaseContact":
        """The contact of the parameters ``p``."""
        return cls(p["k_by"], p["c_by"], p["mu0"], p["alpha"], p["beta"], p["gamma"])

    def normal_force(self, y_b, y_b_t, xp=NUMPY):
        """Normal force N (N) of the base on the block at its vertical displacement ``y_b``
        (m, < 0 pressing into the base) and velocity ``y_b_t`` (m/s): a unilateral
        spring-damper, the base pushes and never pulls."""
        return normal_force_law(self.k_by, self.c_by, y_b, y_b_t, xp)

    def friction_force(self, v_rel, normal, xp=NUMPY):
        """Friction force (N) on the block, ``mu_eq9(V_rel) N``, at the sliding velocity
        ``v_rel`` = x1' - v_b (m/s) under the normal force ``normal`` (N); it opposes V_rel."""
        return mu_eq9(v_rel, self.mu0, self.alpha, self.beta, self.gamma, xp) * normal


@dataclass(frozen=True)
class Motors:
    """The exciter rotor with its imbalance and the belt drive (eqs. 1, 3, 6 of paper 001).

    Attributes
    ----------
    unbalance : float
        m_u r_un, kg m.
    d_un : float
        Torque-speed slope of the exciter's motors, N m s.
    d_drive : float
        d_m + b_m, N m s: the belt drive's net slope (motor law and gear friction).
    """

    unbalance: float
    d_un: float
    d_drive: float

    @classmethod
    def of(cls, p) -> "Motors":
        """The motors of the parameters ``p``."""
        return cls(p["m_u"] * p["r_un"], p["d_un"], p["d_m"] + p["b_m"])

    def imbalance_force(self, theta, w, xp=NUMPY) -> tuple:
        """(x, y) force (N) of the rotor's imbalance on the block at rotor angle ``theta``
        (rad) and speed ``w`` (rad/s): m_u r_un w^2 (cos theta, sin theta), y upward."""
        return imbalance_force_law(self.unbalance, theta, w, xp)

    def exciter_torque(self, w_ref, w):
        """Torque (N m) of the exciter's motors driving the rotor toward ``w_ref`` (rad/s)."""
        return motor_torque_law(self.d_un, w_ref, w)

    def drive_torque(self, w_ref, w):
        """Net torque (N m) of the belt drive on the pulley, friction aside, eq. (1):
        T_e - b w - T_l with the motor law T_e = d_m (w_ref - w) + b w_ref + T_l, that is
        (d_m + b) (w_ref - w); ``w_ref``, ``w`` in rad/s."""
        return motor_torque_law(self.d_drive, w_ref, w)


# --- derived quantities ---------------------------------------------------------------------

def pulley_speed_deg_s(p) -> float:
    """Start speed of the pulley (deg/s): from the stepper program if ``steps_per_s`` > 0,
    else ``omega_p``. A stepper turns the pulley in micro-steps; the rig drives the mean speed
    (the step ripple at ``steps_per_s`` lies above the sensors' 1000 Hz band)."""
    if p["steps_per_s"] > 0.0:
        return p["steps_per_s"] * p["microstep_deg"] / p["gear_ratio"]
    return p["omega_p"]


def stiff_rates(p, options: Options | None = None) -> dict[str, float]:
    """The fastest rate (1/s) of each stiff part of the stand, for the step check.

    Oscillating parts give their natural frequency sqrt(k/m) (rad/s), damping-like parts
    their c/m; the friction law's creep branch acts as a damper of slope
    ``dF/dV = mu0 alpha (1 + beta) N`` at V = 0 (N: the weight plus the imbalance force).
    With ``frame = compliant`` the base, the creep branch and the mount act between the
    block and the frame (two masses: the block's M and the frame's m_f), the pendulum turns
    about a pivot that moves (its inertia about its centre of gravity bounds the rate), and
    the frame's mount adds its own rates; the hinge is an exact joint (no stiffness of its
    own). A fixed explicit step h is stable and accurate only if every rate times h stays
    well inside RK4's stability region (``rig.engine.choose_step``).
    """
    options = lab_stand_options() if options is None else options
    compliant = options["frame"] == "compliant"
    M = p["m"] + p["m_s"]
    n_max = M * p["g"] + p["m_u"] * p["r_un"] * p["omega_un"] ** 2
    creep = p["mu0"] * p["alpha"] * (1.0 + p["beta"]) * n_max

    def across(x):   # x over the mass of a part between the block and the frame (or the room)
        return x * (1.0 / M + 1.0 / p["m_f"]) if compliant else x / M

    rates = {"k_by": math.sqrt(across(p["k_by"])), "c_by": across(p["c_by"]), "alpha": across(creep),
             "k1": math.sqrt((p["k1"] + p["k2"] + p["k3"]) / M),
             "d_un": p["d_un"] / p["J_u"]}
    if compliant:
        rates["k_fx"] = math.sqrt(p["k_fx"] / p["m_f"])
        vertical = math.sqrt(_largest_eigenvalue([[p["k_by"] / M, -p["k_by"] / M],
                                                  [-p["k_by"] / p["m_f"], (p["k_by"] + p["k_fy"]) / p["m_f"]]]))
        # the block on the base on the mount: named by the stiffer of the two springs
        stiffer = "k_by" if p["k_by"] >= p["k_fy"] else "k_fy"
        rates[stiffer] = max(rates.get(stiffer, 0.0), vertical)
        rates["c_fx"], rates["c_fy"] = p["c_fx"] / p["m_f"], (p["c_fy"] + p["c_by"]) / p["m_f"]
        for key, rate in post_rates(p).items():   # a post on the bed (models.lab_stand_frame)
            rates[key] = max(rates.get(key, 0.0), rate)
        if options["drive"] == "stepper" and p["drive_jolt_Ns"] > 0.0:   # the jolt: sigma = 1 / (8 f_microstep)
            f_micro = pulley_speed_deg_s(p) * p["gear_ratio"] / p["microstep_deg"]
            rates["microstep_deg"] = 8.0 * f_micro
    if p["m_a"] > 0.0:
        bar = angle_bar_inertia(p["a"], p["b"], p["m_a"])
        J = bar.J - p["m_a"] * bar.l ** 2 if compliant else bar.J    # about the c.g. when the pivot moves
        rates["k2"] = math.sqrt((p["k2"] + p["k3"]) * p["r"] ** 2 / J)
        rates["c1"] = (p["c1"] + p["c2"]) * p["r"] ** 2 / J
    if options["model"] == "full":
        rates["d_m"] = (p["d_m"] + p["b_m"]) / p["J_m"]
        rates["J_m"] = creep * p["r_bp"] ** 2 / p["J_m"]   # the friction feedback on the pulley
    return rates


def _largest_eigenvalue(a) -> float:
    """Largest eigenvalue (real part) of the small matrix ``a``."""
    return float(np.max(np.linalg.eigvals(np.asarray(a, float)).real))


def frame_rest_y(p) -> float:
    """The compliant frame's height at rest (m, from the unloaded mount): its mount carries
    the frame (its bed), the post, the pendulum and the block, -(m_f + m_post + m_a + M) g / k_fy.

    >>> round(1e6 * frame_rest_y(machine_driven_chain_table1()), 2)
    -0.65
    """
    return -(p["m_f"] + p["m_post"] + p["m_a"] + p["m"] + p["m_s"]) * p["g"] / p["k_fy"]


def pendulum_inertia(p) -> float:
    """J about the pivot (kg m^2) by the paper's formula of sec. 2.2 from a, b, m_a."""
    return angle_bar_inertia(p["a"], p["b"], p["m_a"]).J


def check_pendulum(p) -> None:
    """The pendulum a run can take, refused before the run otherwise (ParameterError naming the
    parameters): a detached one (m_a = 0) requires k2 = k3 = 0 (a massless arm with springs is
    ill-posed); the angle bar needs 0 < b < a and a finite inertia (sec. 2.2); an attached one's
    springs must hold its torque Q and its weight within a quarter turn, the angle at which a run
    is stopped (``rig.lab_stand.rig.bounds``): (k2 + k3) r^2 pi/2 > |Q| + m_a g l."""
    if p["m_a"] == 0.0 and (p["k2"] != 0.0 or p["k3"] != 0.0):
        raise ParameterError("m_a = 0 detaches the pendulum: then k2 and k3 must be 0 too "
                             f"(got k2={p['k2']:g} N/m, k3={p['k3']:g} N/m)")
    a, b = p["a"], p["b"]
    try:
        bar = angle_bar_inertia(a, b, p["m_a"])
        finite = math.isfinite(bar.J) and math.isfinite(bar.l)
    except (ValueError, OverflowError):
        finite = False
    if not (0.0 < b < a) or not finite:
        raise ParameterError(f"the angle bar of a = {a:g} m, b = {b:g} m has no finite inertia (sec. 2.2 needs "
                             "0 < b < a, and lengths of a pendulum)")
    if p["m_a"] > 0.0:
        hold = (p["k2"] + p["k3"]) * p["r"] * p["r"] * math.pi / 2   # r * r: inf, not OverflowError
        load = abs(p["Q"]) + p["m_a"] * p["g"] * bar.l
        if not hold > load:
            raise ParameterError(f"the pendulum's springs cannot hold it: (k2 + k3) r^2 pi/2 = {hold:.3g} N m at a "
                                 f"quarter turn (k2 = {p['k2']:g}, k3 = {p['k3']:g} N/m, r = {p['r']:g} m) against "
                                 f"|Q| + m_a g l = {load:.3g} N m (Q = {p['Q']:g} N m, m_a = {p['m_a']:g} kg, a = "
                                 f"{a:g} m): a run would turn it past its bound")


@dataclass(frozen=True)
class LinearModes:
    """Eigenfrequencies (Hz) of the linearized conservative block-pendulum system."""

    frequencies_hz: tuple[float, float]
    mode_shapes: np.ndarray  # columns: (x1, y1) amplitudes
    y1_static: float         # pendulum equilibrium (m) about which it is linearized


def linearized_modes(p) -> LinearModes:
    """Eigenfrequencies of eq. (7a)-(7b) without damping and friction, rigid base.

    Linearized at the static equilibrium of the pendulum under Q and gravity (x1 = 0).
    """
    J = pendulum_inertia(p)
    l = angle_bar_inertia(p["a"], p["b"], max(p["m_a"], 1e-300)).l
    r, k2, k3, M = p["r"], p["k2"], p["k3"], p["m"] + p["m_s"]
    if p["m_a"] == 0.0:
        return LinearModes((math.sqrt((p["k1"] + k2) / M) / (2 * math.pi), math.nan), np.eye(2), 0.0)
    def grav(y):
        return p["m_a"] * p["g"] * lambda_r(y, l, r)
    # static y1: (k2 + k3) y1 + m_a g lambda_r(y1) = -Q/r  (x1 = 0)
    y_s = float(newton_root(lambda y: (k2 + k3) * y + grav(y[0]) + p["Q"] / r, [0.0], [r])[0])
    if not abs(y_s) < 0.5 * r:
        raise ValueError(f"the pendulum's static y1 = {y_s:.4g} m lies beyond half its arm r = {r:g} m")
    dg = (grav(y_s + 1e-7) - grav(y_s - 1e-7)) / 2e-7
    s3 = y_s  # k3 stretch at x1 = 0, rigid base
    K = np.array([[p["k1"] + k2 + k3 * s3 / r, k2], [k2, k2 + k3 + dg]])
    Mm = np.diag([M, J / r**2])
    w2, vec = np.linalg.eig(np.linalg.solve(Mm, K))
    order = np.argsort(w2.real)
    f = np.sqrt(np.maximum(w2.real[order], 0.0)) / (2 * math.pi)
    return LinearModes((float(f[0]), float(f[1])), vec[:, order].real, float(y_s))


# --- the reference ODE ----------------------------------------------------------------------

STATE = ("x1", "y1", "y_b", "th_u", "phi_p", "x1_t", "y1_t", "y_b_t", "w_u", "w_p")


@dataclass(frozen=True)
class Programs:
    """Time programs of a run: belt speed v_b(t) in m/s and rotor speed w_un(t) in rad/s.

    Each is a callable ``f(t, xp)`` written with the functions of the namespace ``xp``
    (``models.numerics``: floats, numpy, or Exudyn's symbolic engine), e.g.
    ``lambda t, xp: 1256.6 * xp.minimum(t / 5.0, 1.0)``.
    """

    belt: object
    rotor: object


def check_programs(programs, duration: float) -> Programs:
    """``programs`` if both are callables ``f(t, xp)`` giving finite speeds over [0, duration] s
    (evaluated with numpy on 201 points); else a :class:`ParameterError` naming the program."""
    check_instance("programs", programs, Programs, "Programs(belt=..., rotor=...)")
    t = np.linspace(0.0, duration, 201)
    for name in ("belt", "rotor"):
        f = getattr(programs, name)
        try:
            v = np.broadcast_to(np.asarray(f(t, NUMPY), dtype=float), t.shape)
        except Exception as e:  # noqa: BLE001 - any failure of the user's program is reported
            raise ParameterError(f"program '{name}' cannot be evaluated as f(t, xp) on numpy arrays: "
                                 f"{type(e).__name__}: {e}") from None
        if not np.all(np.isfinite(v)):
            t_bad = float(t[~np.isfinite(v)][0])
            raise ParameterError(f"program '{name}' is not finite at t = {t_bad:g} s (value {v[t == t_bad][0]})")
    return programs


def default_programs(p, options: Options | None = None) -> Programs:
    """The speed programs of the parameters ``p`` and the option ``belt``: the belt at the
    pulley speed of :func:`pulley_speed_deg_s` (constant, or falling linearly to 0 in
    ``t_sweep``), the rotor at ``omega_un``."""
    options = lab_stand_options() if options is None else options
    v0 = belt_speed_from_pulley(pulley_speed_deg_s(p), p["r_bp"])
    belt = LinearSweep(v0, 0.0, p["t_sweep"]) if options["belt"] == "sweep" else Constant(v0)
    return Programs(belt=belt, rotor=Constant(p["omega_un"]))


#: Which equations the reference solves (:func:`reference_rhs`): the project's reading of
#: the paper's truncated eqs. (7)-(8), the equations as printed, or the exact equations of
#: the rig (``models.lab_stand_equations.exact_rates``).
READING = Option("reading", ("project", "literal", "exact"), "project",
                 "project: eqs. (7a)-(7c) with a soft base (vertical block dynamics, N its contact force), "
                 "m_a g lambda_r in (7b), no m_a g lambda_r in N; literal: (7a)-(7c) and (8) as printed "
                 "(rigid base, M g lambda_r in (7b), N = M g + m_a g lambda_r - k3 (y1 + x1^2/2r) - c2 y1' + F_uy); "
                 "exact: the equations the Exudyn rig solves on the rigid frame (the project's reading with the "
                 "springs' exact geometry and the pendulum's weight at its centre of gravity)")


def rate_constants(p, options: Options | None = None, reading: str = "project") -> tuple:
    """The constants of the reduced equations for the parameters ``p``, the option
    ``model`` and the ``reading`` (:data:`READING`), in the order :data:`RATE_CONSTANTS`."""
    options = lab_stand_options() if options is None else options
    reading = READING.check(reading, "the reference")
    literal = reading == "literal"
    M, attached = p["m"] + p["m_s"], p["m_a"] > 0.0
    contact, motors = BaseContact.of(p), Motors.of(p)
    values = {"M": M, "J": pendulum_inertia(p), "l": angle_bar_inertia(p["a"], p["b"], p["m_a"]).l if attached
              else 0.0, "weight_torque": (M if literal else p["m_a"]) * p["g"],   # times lambda_r, in (7b)
              "m_a_g": p["m_a"] * p["g"], "unbalance": motors.unbalance, "d_un": motors.d_un,
              "d_drive": motors.d_drive, "attached": float(attached), "literal": float(literal),
              "full": float(options["model"] == "full"), "exact": float(reading == "exact"), "L2": K2_REST_LENGTH,
              **{k: getattr(contact, k) for k in
                                                           ("k_by", "c_by", "mu0", "alpha", "beta", "gamma")}}
    return tuple(float(values[k] if k in values else p[k]) for k in RATE_CONSTANTS)


def reference_rhs(p, options: Options | None = None, programs: Programs | None = None,
                  reading: str = "project"):
    """Right-hand side f(t, s) of the stand's equations (:func:`stand_rates`), state order
    :data:`STATE`.

    Positions x1, y1 (pendulum arc at radius r), y_b (block vertical), th_u (rotor angle),
    phi_p (pulley angle); then their velocities. ``options`` (default
    :func:`lab_stand_options`) chooses the model; ``programs`` default to
    :func:`default_programs`. In the simplified model the pulley follows the belt program
    exactly. ``reading`` (:data:`READING`) chooses the equations:

    * ``project`` (the rig's reading, the module docstring): the block rides on the soft
      base (y_b, N its unilateral contact force), the pendulum's gravity torque is its own
      weight m_a g lambda_r r, the pendulum's weight is not in N;
    * ``literal``: eqs. (7a)-(7c) and (8) as printed: a rigid base (y_b stays 0), ``M g
      lambda_r`` in (7b) with M = m + m_s, and the normal force of (8), ``M g + m_a g
      lambda_r - k3 (y1 + x1^2/2r) - c2 y1' + F_uy``, as it stands (not clipped at 0);
    * ``exact``: the equations the Exudyn rig solves on the rigid frame
      (:func:`exact_rates`): the project's reading without the truncation of the geometry.
    """
    c = rate_constants(p, options, reading)
    programs = default_programs(p, options) if programs is None else programs
    belt, rotor = programs.belt, programs.rotor

    def rhs(t, s):
        return list(stand_rates(c, s, belt(t, SCALAR), rotor(t, SCALAR)))

    return rhs


def static_state(p, options: Options | None = None, programs: Programs | None = None,
                 t0: float = 0.0, reading: str = "project") -> np.ndarray:
    """A start on the static equilibrium (x1 = 0 moving with nothing, block resting on the
    base, pendulum balanced, rotor and pulley at their program speeds), in :data:`STATE`
    order (SI units), for the equations of ``reading`` (:func:`reference_rhs`)."""
    programs = default_programs(p, options) if programs is None else programs
    literal = READING.check(reading, "the reference") == "literal"
    M = p["m"] + p["m_s"]
    s = np.zeros(len(STATE))
    s[STATE.index("w_u")] = programs.rotor(t0, SCALAR)
    s[STATE.index("w_p")] = programs.belt(t0, SCALAR) / p["r_bp"]
    quiet = p.updated(m_u=0.0, mu0=0.0)
    f = reference_rhs(quiet, options, programs, reading)
    idx = [STATE.index(k) for k in ("x1", "y1", "y_b")]
    acc = [STATE.index(k) for k in ("x1_t", "y1_t", "y_b_t")]
    fixed = ([] if p["m_a"] > 0.0 else [1]) + ([2] if literal else [])   # coordinates that stay 0

    def res(q):
        s2 = s.copy()
        s2[idx] = q
        a = np.array(f(t0, s2))[acc]
        return [q[i] if i in fixed else a[i] for i in range(3)]

    q0 = [0.0, 0.0, 0.0 if literal else -M * p["g"] / p["k_by"]]
    # the base's press sets the scale of y_b (kept within a pm and the arm r for a set-up far out of
    # range), differenced downwards: above its rest the block leaves the base and feels no stiffness
    press = min(max(M * p["g"] / p["k_by"], 1e-12), p["r"])
    try:
        s[idx] = newton_root(res, q0, [p["r"], p["r"], -press])
    except ArithmeticError as e:
        raise ParameterError(f"no static start found for this set-up ({e}): a parameter far outside its "
                             "physical range (k_by, g, Q, the springs)") from None
    return s


def solve_reference(p, options: Options | None = None, t_end: float = 10.0, programs: Programs | None = None,
                    rate_hz: float = 2000.0, state0=None, rtol: float = 1e-8, atol: float = 1e-10,
                    method: str = "RK45", reading: str = "project"):
    """Integrate the reduced equations with scipy's ``solve_ivp`` for ``t_end`` s.

    ``options``, ``programs`` and ``reading`` (``project`` or ``literal``, :data:`READING`)
    as in :func:`reference_rhs`; ``state0`` (default :func:`static_state`) in
    :data:`STATE` order.

    Returns
    -------
    t : ndarray, s
    states : ndarray (len(t), len(STATE)), SI units in :data:`STATE` order
    """
    from scipy.integrate import solve_ivp  # only where a reference runs (it costs a second to import)

    programs = default_programs(p, options) if programs is None else programs
    s0 = static_state(p, options, programs, reading=reading) if state0 is None else np.asarray(state0, float)
    t_eval = np.arange(0.0, t_end + 0.5 / rate_hz, 1.0 / rate_hz)
    sol = solve_ivp(reference_rhs(p, options, programs, reading), (0.0, t_end), s0, method=method,
                    t_eval=t_eval, rtol=rtol, atol=atol, max_step=2e-3)
    if not sol.success:
        raise RuntimeError(f"reference ODE failed: {sol.message}")
    return sol.t, sol.y.T
