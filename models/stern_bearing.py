"""2-DOF mode-coupling model of a water-lubricated stern bearing (shaft journal on rubber).

A slider (the shaft journal, mass ``m``) is pressed with the preload ``F`` onto a belt moving
at ``v_b`` (the bearing surface). A horizontal spring ``k1`` (damper ``c1``), the rubber contact
``N(y) = k2 y + k_nl y^3`` (vertical damper ``c2``) and an oblique spring ``k`` at the angle
``theta`` that couples the two directions hold it:

    m x'' + c1 x' + (k1 + k cos^2 th) x + k sin th cos th y = mu N(y) sgn(v_b - x')
    m y'' + c2 y' + k sin th cos th x + k sin^2 th y + N(y)   = F

``y`` is the rubber compression; where ``N`` would be negative the contact is lost (no contact
force, no friction). The paper's equations were lost in extraction; this is the reconstruction
of docs/physics_reference.md, section "2. The stern bearing", which reproduces the paper's
mu = 1.02 (k_nl = 0, c1 = c2 = 0.1).

The functions of the model take its parameters as one mapping ``p`` (a ParameterSet, or any
mapping of the names of :data:`MODEL_KEYS` to values) and read them by name, ``p["k1"]``.
Everything here is vectorized: an entry of ``p`` may be a numpy array, arrays broadcast (a
plain dict ``{**p, "F": F[:, None], "mu": mu[None, :]}`` gives a grid of eigenvalues; a
ParameterSet holds numbers only). Derivation: docs/stern_bearing_derivation.md.
The laws the rig shares (:func:`contact_force`, :func:`switch_friction`) take a few values
and an array namespace ``xp`` (``models.numerics``), so the Exudyn rig records the same
formula symbolically.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from models.numerics import NUMPY
from models.parameters import Parameter, ParameterError, ParameterSet, check_value

#: The model's parameters: the names its functions read from a mapping ``p``.
MODEL_KEYS = ("m", "k", "k1", "k2", "theta_deg", "c1", "c2", "v_b", "F", "k_nl", "mu")
#: What the equilibrium reads, and what the linear stability reads besides mu.
_STATIC_KEYS = ("m", "k", "k1", "k2", "theta_deg", "F", "k_nl", "mu")
_LINEAR_KEYS = ("m", "k", "k1", "k2", "theta_deg", "c1", "c2", "F", "k_nl")

_POSITIVE = dict(low=0.0, low_open=True)
#: Real parts below this (1/s) count as zero when looking for the stability boundary.
_REAL_TOL = 1e-9


def paper_parameters() -> ParameterSet:
    """The stability-study parameter set of the stern-bearing paper (its Figs. 4-9).

    m, k, k1, k2, c2 and v_b are the paper's fixed values (section "Stability study");
    mu, F, k_nl and c1 vary by figure, the defaults are those of Fig. 5.
    """
    src = "paper, fixed values of the stability study"
    return ParameterSet("SternBearing2023_StabilityStudy", [
        Parameter("m", 1.0, "kg", src, description="slider (shaft journal) mass", **_POSITIVE),
        Parameter("k", 12.0, "N/m", src, description="oblique coupling spring", **_POSITIVE),
        Parameter("k1", 20.0, "N/m", src, description="horizontal spring", **_POSITIVE),
        Parameter("k2", 10.0, "N/m", src, description="linear contact (rubber) stiffness", **_POSITIVE),
        Parameter("theta_deg", 45.0, "deg", "docs/physics_reference.md, section 2 (the paper's "
                  "value is lost)",
                  low=0.0, high=90.0, low_open=True, high_open=True,
                  description="angle of the oblique spring to the belt"),
        Parameter("c1", 0.1, "N s/m", "paper, Figs. 4-6", low=0.0,
                  description="horizontal damping"),
        Parameter("c2", 0.1, "N s/m", src, low=0.0, description="vertical damping"),
        Parameter("v_b", 0.5, "m/s", src, description="belt (bearing surface) speed", **_POSITIVE),
        Parameter("F", 10.0, "N", "chosen inside the paper's F axis (0-50 N)",
                  description="preload (normal force)", **_POSITIVE),
        Parameter("k_nl", 5.0, "N/m^3", "paper, Fig. 5", low=-1e6,
                  description="cubic contact stiffness (negative: softening rubber)"),
        Parameter("mu", 0.5, "-", "chosen inside the paper's mu axis", low=0.0,
                  description="friction coefficient"),
    ], note="Authors are not named in the seed text; the funding code (3072023...) dates it 2023. "
            "The model equations are the reconstruction of docs/physics_reference.md, section "
            "\"2. The stern bearing\".")


_RANGES = paper_parameters()


@dataclass(frozen=True)
class Stiffness:
    """Linear stiffness terms of the equations of motion (N/m), arrays allowed."""

    k11: np.ndarray  # k1 + k cos^2 th, horizontal
    kc: np.ndarray   # k sin th cos th, oblique coupling
    ks: np.ndarray   # k sin^2 th, vertical part of the oblique spring


def stiffness(k, k1, theta_deg) -> Stiffness:
    """Projections of the oblique spring; see :class:`Stiffness`."""
    th = np.deg2rad(np.asarray(theta_deg, dtype=float))
    s, c = np.sin(th), np.cos(th)
    return Stiffness(k11=k1 + k * c * c, kc=k * s * c, ks=k * s * s)


def check_physical(p: Mapping, names=MODEL_KEYS) -> None:
    """Raise :class:`ParameterError` naming the first of ``names`` that the mapping ``p`` lacks
    or holds (a number or an array) outside the range of :func:`paper_parameters`.

    Every function of the model checks what it reads (a ParameterSet checks the same ranges).

    >>> check_physical({"m": 1.0, "theta_deg": 90.0}, ("m", "theta_deg"))
    Traceback (most recent call last):
    ...
    models.parameters.ParameterError: parameter 'theta_deg' = 90 deg is outside the allowed range (0, 90) deg
    """
    for name in names:
        if name not in p:
            raise ParameterError(f"parameter '{name}' is missing: the stern-bearing model reads "
                                 f"{', '.join(names)}")
        r = _RANGES.parameter(name)
        check_value(name, p[name], r.low, r.high, low_open=r.low_open, high_open=r.high_open, unit=r.unit)


def contact_force(y, k2, k_nl, xp=NUMPY):
    """Rubber contact force N(y) = k2 y + k_nl y^3 (N), zero where it would be negative.

    ``y`` is the compression (m); ``xp`` the array namespace (numpy arrays by default; the
    rig passes Exudyn's symbolic one, the reference plain floats).
    """
    return xp.maximum(k2 * y + k_nl * y ** 3, 0.0)


def holding_force(x, y, vx, k11, kc, c1):
    """The friction force (N) that holds the slider's horizontal acceleration at zero:
    the horizontal spring, coupling and damper forces ``c1 x' + k11 x + kc y``.

    It is the stick force where x' = v_b; sticking lasts while it is within mu N.
    """
    return c1 * vx + k11 * x + kc * y


def switch_friction(x, y, vx, k11, kc, c1, k2, k_nl, mu, v_b, m, eta, tau, xp=NUMPY):
    """Friction force (N) on the slider by the switch model (Leine et al. 1998), and the stick flag.

    Inside the band ``|v_b - x'| < eta`` (m/s) the slider sticks while the force that keeps it
    there, :func:`holding_force` plus a relaxation ``m (v_b - x') / tau`` that pulls x' onto
    v_b within ``tau`` (s), stays within mu N. Counting the relaxation in the stick test
    keeps a slider that only grazes the band from sticking. Outside the band, or when that
    force exceeds mu N, it slides with ``mu N sgn`` (the sign of the holding force inside the
    band, of the relative velocity outside).

    Parameters
    ----------
    x, y, vx : float, array or symbolic
        Displacement (m), rubber compression (m), horizontal velocity (m/s).
    k11, kc : float
        Horizontal and coupling stiffness (N/m), see :func:`stiffness`.
    c1, k2, k_nl, mu, v_b, m : float
        As in :func:`paper_parameters`.
    eta, tau : float
        Half-width of the stick band (m/s) and relaxation time (s).
    xp : namespace
        ``models.numerics.NUMPY`` (default), ``SCALAR`` or the rig's symbolic ``ESYM``.

    Returns
    -------
    (force, sticks)
        The friction force (N) and the stick flag (bool for numpy; 1.0/0.0 symbolic).
    """
    from models.friction_laws import Switch  # the one formula (slip and forces with the laws' sign)

    friction, sticks = Switch(mu, eta, tau).force_and_stick(vx - v_b, contact_force(y, k2, k_nl, xp), xp,
                                                            -holding_force(x, y, vx, k11, kc, c1), m)
    return -friction, sticks    # the belt's drag on the slider: the same bits as +F(v_b - x') (IEEE negation)


@dataclass(frozen=True)
class Equilibrium:
    """Static equilibrium (arrays broadcast over the inputs).

    Attributes
    ----------
    x, y : ndarray
        Horizontal displacement and rubber compression (m).
    N : ndarray
        Normal (contact) force (N).
    k_n : ndarray
        Tangent contact stiffness dN/dy = k2 + 3 k_nl y^2 (N/m).
    iterations : int
        Newton-Raphson iterations used.
    """

    x: np.ndarray
    y: np.ndarray
    N: np.ndarray
    k_n: np.ndarray
    iterations: int


def equilibrium(p: Mapping, tol=1e-12, max_iter=60) -> Equilibrium:
    """Static equilibrium of the parameters ``p`` (reads m, k, k1, k2, theta_deg, F, k_nl, mu)
    by Newton-Raphson on the two equilibrium equations (vectorized).

    Solves ``k11 x + kc y - mu N(y) = 0`` and ``kc x + ks y + N(y) - F = 0`` for (x, y) in
    sliding contact (sgn = +1: the slider rests, the belt moves). Newton starts at y = 0,
    where the first step lands on the linear (k_nl = 0) solution; for hardening rubber the
    iteration then converges monotonically, for softening rubber it climbs to the first root.

    Raises
    ------
    ParameterError
        Where no equilibrium with contact exists: the softening rubber cannot carry F, or the
        contact force at the equilibrium would be negative (contact lost).
    """
    check_physical(p, _STATIC_KEYS)
    k2, F, k_nl, mu = p["k2"], p["F"], p["k_nl"], p["mu"]
    st = stiffness(p["k"], p["k1"], p["theta_deg"])
    shape = np.broadcast(st.k11, k2, F, k_nl, mu).shape
    k11, kc, ks = (np.broadcast_to(v, shape).astype(float) for v in (st.k11, st.kc, st.ks))
    k2, F, k_nl, mu = (np.broadcast_to(np.asarray(v, float), shape) for v in (k2, F, k_nl, mu))
    x = np.zeros(shape)
    y = np.zeros(shape)
    for it in range(1, max_iter + 1):  # noqa: B007 - the count is returned
        n = k2 * y + k_nl * y ** 3
        kn = k2 + 3.0 * k_nl * y ** 2
        r1 = k11 * x + kc * y - mu * n
        r2 = kc * x + ks * y + n - F
        # 2x2 Jacobian [[k11, kc - mu kn], [kc, ks + kn]] solved in closed form
        j12, j22 = kc - mu * kn, ks + kn
        det = k11 * j22 - j12 * kc
        with np.errstate(divide="ignore", invalid="ignore"):
            dx = (j22 * r1 - j12 * r2) / det
            dy = (k11 * r2 - kc * r1) / det
        x, y = x - dx, y - dy
        if np.all(np.abs(dy) <= tol * np.maximum(np.abs(y), 1e-300)):
            break
    n = k2 * y + k_nl * y ** 3
    kn = k2 + 3.0 * k_nl * y ** 2
    resid = np.abs(kc * x + ks * y + n - F) + np.abs(k11 * x + kc * y - mu * n)
    # the reduced vertical stiffness must be positive, otherwise Newton passed a fold
    reduced = ks + kn - kc * (kc - mu * kn) / k11
    bad = ~np.isfinite(y) | (resid > 1e-8 * np.maximum(F, 1.0)) | (reduced <= 0)
    if np.any(bad):
        i = np.argwhere(bad)[0] if shape else ()
        raise ParameterError(
            f"no static equilibrium in contact for F = {F[tuple(i)]:g} N, k_nl = {k_nl[tuple(i)]:g} "
            f"N/m^3, mu = {mu[tuple(i)]:g}: the softening rubber (k_nl < 0) cannot carry the preload")
    if np.any(n <= 0) or np.any(y <= 0):
        i = np.argwhere((n <= 0) | (y <= 0))[0] if shape else ()
        raise ParameterError(f"contact lost at the equilibrium for F = {F[tuple(i)]:g} N, "
                             f"k_nl = {k_nl[tuple(i)]:g} N/m^3: N would be <= 0")
    return Equilibrium(x=x, y=y, N=n, k_n=kn, iterations=it)


def stiffness_matrix(k11, kc, ks, k_n, mu):
    """Linearized stiffness matrix (..., 2, 2) at the equilibrium, friction included (N/m).

    The friction force mu N(y) linearizes to mu k_n y on the horizontal equation: it makes
    the matrix unsymmetric, which is the mode-coupling mechanism.
    """
    shape = np.broadcast(k11, kc, ks, k_n, mu).shape
    K = np.empty(shape + (2, 2))
    K[..., 0, 0] = k11
    K[..., 0, 1] = kc - mu * k_n
    K[..., 1, 0] = kc
    K[..., 1, 1] = ks + k_n
    return K


def state_matrix(p: Mapping):
    """Jacobian (..., 4, 4) of the state equations z' = f(z), z = (x, y, x', y'), at the
    equilibrium of ``p`` (reads every name of :data:`MODEL_KEYS` but v_b).

    Returns
    -------
    A : ndarray
        The Jacobian, 1/s^2 and 1/s entries.
    eq : Equilibrium
        The equilibrium it was taken at.
    """
    check_physical(p, ("c1", "c2"))
    m, c1, c2 = p["m"], p["c1"], p["c2"]
    st = stiffness(p["k"], p["k1"], p["theta_deg"])
    eq = equilibrium(p)
    K = stiffness_matrix(st.k11, st.kc, st.ks, eq.k_n, p["mu"])
    shape = np.broadcast(K[..., 0, 0], c1, c2, m).shape
    A = np.zeros(shape + (4, 4))
    A[..., 0, 2] = 1.0
    A[..., 1, 3] = 1.0
    m = np.asarray(m, float)[..., None, None]
    A[..., 2:, :2] = -K / m
    A[..., 2, 2] = -np.asarray(c1, float) / m[..., 0, 0]
    A[..., 3, 3] = -np.asarray(c2, float) / m[..., 0, 0]
    return A, eq


def eigenvalues(p: Mapping):
    """Complex eigenvalues (..., 4) of the linearized system of ``p`` (1/s), sorted by real
    part (descending)."""
    A, _ = state_matrix(p)
    lam = np.linalg.eigvals(A)
    order = np.argsort(-lam.real, axis=-1, kind="stable")
    return np.take_along_axis(lam, order, axis=-1)


def max_real_part(p: Mapping):
    """Largest real part of the eigenvalues of ``p`` (1/s): > 0 means the equilibrium is unstable."""
    return eigenvalues(p)[..., 0].real


#: Bisection steps of :func:`critical_mu` at most: 80 halvings take a scan interval below
#: the spacing of doubles, so more can never help.
MAX_BISECTIONS = 80


def critical_mu(p: Mapping, mu_max=3.0, n_scan=301, tol=1e-10):
    """Critical friction coefficient of ``p``: the smallest mu at which the largest real part
    crosses 0 (reads every name of :data:`MODEL_KEYS` but v_b and mu).

    Vectorized over the entries of ``p`` (e.g. an array of F gives a critical curve). A scan
    of ``n_scan`` values on [0, mu_max] brackets the first crossing, bisection refines it to
    ``tol`` (> 0; at most :data:`MAX_BISECTIONS` halvings, which reach float resolution).

    Returns
    -------
    ndarray
        Critical mu (-); NaN where the equilibrium stays stable up to ``mu_max``.

    >>> round(critical_mu({**paper_parameters(), "k_nl": 0.0}), 4)
    1.0202
    """
    check_physical(p, _LINEAR_KEYS)
    check_value("mu_max", mu_max, 0.0, low_open=True, owner="critical_mu")
    check_value("tol", tol, 0.0, low_open=True, owner="critical_mu")
    check_value("n_scan", n_scan, 2, 100_000, whole=True, owner="critical_mu")
    args = dict(zip(_LINEAR_KEYS, np.broadcast_arrays(*(np.asarray(p[n], float) for n in _LINEAR_KEYS))))
    mus = np.linspace(0.0, mu_max, int(n_scan))
    grid = max_real_part({**{n: a[..., None] for n, a in args.items()}, "mu": mus})
    unstable = grid > _REAL_TOL  # an undamped system has Re = 0 up to round-off
    first = np.argmax(unstable, axis=-1)
    found = unstable.any(axis=-1) & (first > 0)
    lo = mus[np.maximum(first - 1, 0)]
    hi = mus[first]
    for _ in range(MAX_BISECTIONS):   # a tol below float resolution ends here, not never
        if not np.max(hi - lo) > tol:
            break
        mid = 0.5 * (lo + hi)
        up = max_real_part({**args, "mu": mid}) > _REAL_TOL
        hi = np.where(up, mid, hi)
        lo = np.where(up, lo, mid)
    out = np.where(found, 0.5 * (lo + hi), np.nan)
    return out if out.shape else float(out)


def critical_mu_closed_form(p: Mapping):
    """Closed-form critical mu of ``p`` for linear rubber (k_nl = 0) and equal damping
    c1 = c2 = c (reads m, k, k1, k2, theta_deg, c1, c2; c1 != c2 is refused).

    With C = c I the modes of K/m keep their shapes; they merge where the discriminant
    D = (K11 - K22)^2 + 4 kc (kc - mu k2) vanishes, and the merged pair is unstable once
    -D > 2 c^2 (K11 + K22) / m. Hence

        mu_c = [(K11 - K22)^2 + 4 kc^2 + 2 c^2 (K11 + K22) / m] / (4 kc k2)

    with K11 = k1 + k cos^2 th, K22 = k2 + k sin^2 th, kc = k sin th cos th. The formula
    holds while c^2 < ... the damped pair is underdamped (always for the paper's values).
    """
    check_physical(p, ("m", "k", "k1", "k2", "theta_deg", "c1", "c2"))
    m, k2, c = p["m"], p["k2"], p["c1"]
    if np.any(np.asarray(c) != p["c2"]):
        raise ParameterError(f"the closed form holds for equal damping only: c1 = {p['c1']} N s/m, "
                             f"c2 = {p['c2']} N s/m")
    st = stiffness(p["k"], p["k1"], p["theta_deg"])
    K22 = k2 + st.ks
    return ((st.k11 - K22) ** 2 + 4 * st.kc ** 2 + 2 * c ** 2 * (st.k11 + K22) / m) / (4 * st.kc * k2)


def rhs(t, z, p: Mapping):
    """Right-hand side of the state equations of ``p`` in pure sliding (sgn of the relative velocity).

    Only for reference and finite-difference checks: the sign is evaluated as it is, the
    stick phase is not treated (see rig/stern_bearing/rig.py and models.stern_bearing_ref).
    """
    m, c1, c2, v_b, F, mu = p["m"], p["c1"], p["c2"], p["v_b"], p["F"], p["mu"]
    st = stiffness(p["k"], p["k1"], p["theta_deg"])
    x, y, vx, vy = z
    n = contact_force(y, p["k2"], p["k_nl"])
    fric = mu * n * np.sign(v_b - vx)
    ax = (fric - c1 * vx - st.k11 * x - st.kc * y) / m
    ay = (F - c2 * vy - st.kc * x - st.ks * y - n) / m
    return np.array([vx, vy, ax, ay])


def amplitude_parameters() -> ParameterSet:
    """The parameter set of the amplitude studies (the paper's Figs. 10-16; its table is lost).

    Chosen so that the paper's two regimes occur: with k_nl = 5, F = 15 N the critical mu
    is 0.309, so mu = 0.31 gives a small pure-slip limit cycle (the Hopf bifurcation is
    supercritical on this side of the critical curve's minimum), and with v_b = 0.15 m/s
    mu = 0.43 gives stick-slip without contact loss (at v_b = 0.5 m/s it loses contact).
    """
    chosen = {"F": (15.0, "chosen: critical mu 0.309 just below the paper's mu = 0.31"),
              "k_nl": (5.0, "chosen (one of the paper's k_nl values)"),
              "v_b": (0.15, "chosen: stick-slip without contact loss at mu = 0.43"),
              "mu": (0.43, "paper, Fig. 11 (stick-slip case)")}
    base = paper_parameters()
    return with_values(base, "SternBearing2023_AmplitudeStudy", chosen,
                       "The paper's parameter table for Figs. 10-16 is lost; F, k_nl and v_b are "
                       "chosen (see sources). " + base.note)


def with_values(base: ParameterSet, name: str, values: dict, note: str) -> ParameterSet:
    """A new named set: ``values`` maps keys to (value, source); ranges stay those of ``base``."""
    params = []
    for key in base:
        p = base.parameter(key)
        if key in values:
            value, source = values[key]
            p = Parameter(p.name, value, p.unit, source, p.low, p.high, p.low_open, p.high_open,
                          p.description)
        params.append(p)
    return ParameterSet(name, params, note=note)
