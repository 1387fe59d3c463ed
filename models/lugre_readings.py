"""Readings of Table 1's LuGre units: a bearing load and a bristle damping, each with its source.

Table 1 of paper 002 gives ``Fc, Fs, sigma2`` without units next to ``sigma0 = 1e5 N/m`` and
``sigma1 = 0.02 N s/m``. Read as friction coefficients (:mod:`models.friction_materials`) the
forces need a normal load ``Fn`` the paper does not give, and ``sigma1`` may be absolute or,
like ``sigma2``, per newton of load. A *reading* fixes both:

* the load ``Fn`` (N): given, inferred from one number of the paper, or the weight of a
  steel shaft span carried by the bearing (:func:`shaft_span_load`);
* ``sigma1`` (N s/m): the paper's 0.02 absolute, 0.02 per N of load, or the largest value that
  keeps LuGre passive, ``sigma2 Fn Fc / (Fs - Fc)`` (:meth:`models.lugre.LuGre.passivity_margin`);
* for a shaft load, the moving mass ``m`` (kg): the equivalent translational mass of the span
  turning in the bearing, ``j / r^2 = m_span / 2`` (a solid cylinder).

:func:`reading_set` returns a reading as a :class:`ParameterSet` (values with units, ranges,
sources); :func:`apply_reading` puts it onto any parameter set with ``Fn`` and ``sigma1``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from models.friction_materials import TABLE1
from models.parameters import Parameter, ParameterError, ParameterSet

STEEL_DENSITY = 7850.0   # kg/m^3
GRAVITY = 9.81           # m/s^2
SIGMA1_PAPER = 0.02      # N s/m, paper 002 sec. 4
PAPER_PRESLIDING = (0.1, 75e-6)   # alpha and the largest pre-sliding displacement (m), sec. 5.3


def shaft_span_load(diameter: float, span: float, density: float = STEEL_DENSITY) -> float:
    """Normal load (N) of a solid shaft span of ``diameter`` and ``span`` (m) on its bearing:
    its weight ``density g pi d^2/4 L``."""
    return density * GRAVITY * math.pi * diameter ** 2 / 4.0 * span


def presliding_displacement(alpha: float, Fs: float, Fn: float, sigma0: float) -> float:
    """Quasi-static largest pre-sliding displacement (m) under a force rising from 0 to
    ``alpha Fs Fn``: ``-g0 ln(1 - alpha)`` with ``g0 = Fs Fn / sigma0`` (docs/lugre.md)."""
    if not 0.0 < alpha < 1.0:
        raise ParameterError(f"alpha = {alpha!r} must be in (0, 1): at alpha >= 1 the body slides")
    return -Fs * Fn / sigma0 * math.log1p(-alpha)


def presliding_ratio_bound(alpha_low: float, alpha_high: float) -> float:
    """Quasi-static LuGre ratio x(alpha_high) / x(alpha_low) = ln(1-a_h)/ln(1-a_l) (-).

    Independent of every parameter and unit (g0 cancels); never below the linear-spring
    ratio ``alpha_high / alpha_low`` (the integrand 1/(1 - s) grows with s).
    """
    if not 0.0 < alpha_low < alpha_high < 1.0:
        raise ParameterError(f"need 0 < alpha_low ({alpha_low!r}) < alpha_high ({alpha_high!r}) < 1")
    return math.log1p(-alpha_high) / math.log1p(-alpha_low)


def load_from_presliding(material: str = "NBR", sigma0: float = 1e5) -> float:
    """The load (N) at which the quasi-static pre-sliding at alpha = 0.1 is the paper's 0.075 mm."""
    alpha, x = PAPER_PRESLIDING
    return x / presliding_displacement(alpha, TABLE1[material][1], 1.0, sigma0)


@dataclass(frozen=True)
class Reading:
    """One reading: how ``Fn`` and ``sigma1`` are obtained, and why (see module doc).

    ``load``: ``"given"`` (``Fn``), ``"presliding"`` (:func:`load_from_presliding`) or
    ``"shaft"`` (:func:`shaft_span_load` of ``diameter``, ``span``; also sets ``m``).
    ``sigma1``: ``"paper"``, ``"per-load"`` or ``"passive"``.
    """

    name: str
    load: str
    sigma1: str
    source: str
    Fn: float = 1.0            # N (load = "given")
    diameter: float = 0.0      # m (load = "shaft")
    span: float = 0.0          # m (load = "shaft")


READINGS = {r.name: r for r in (
    Reading("printed", "given", "paper", "Table 1 as printed: forces = coefficients (Fn = 1 N), "
            "sigma0 and sigma1 of sec. 4 absolute (the rig's default reading)", Fn=1.0),
    Reading("printed-passive", "given", "passive", "Fn = 1 N; sigma1 lowered to the largest "
            "value that keeps LuGre passive (the printed 0.02 breaks it)", Fn=1.0),
    Reading("presliding-load", "presliding", "paper", "Fn inferred from sec. 5.3: the quasi-static "
            "pre-sliding at alpha = 0.1 equals the paper's 0.075 mm; sigma1 as printed"),
    Reading("lab-shaft", "shaft", "paper", "Fn = weight of a 50 mm steel shaft over a 2 m span "
            "(chosen: a lab bench for the 184.8 N m of sec. 4); sigma1 as printed",
            diameter=0.05, span=2.0),
    Reading("lab-shaft-sigma1-per-load", "shaft", "per-load", "the lab-shaft load; sigma1 read "
            "like sigma2, per N of load (0.02 Fn N s/m)", diameter=0.05, span=2.0),
    Reading("stern-shaft", "shaft", "paper", "Fn = weight of a 200 mm steel propeller shaft over "
            "a 4 m span (chosen: a ship's stern tube bearing, ~10 kN); sigma1 as printed",
            diameter=0.2, span=4.0),
)}


def _sigma1(kind: str, Fn: float, material: str) -> tuple[float, str]:
    Fc, Fs, _, sigma2 = TABLE1[material]
    if kind == "paper":
        return SIGMA1_PAPER, "paper 002 sec. 4: 0.02 N s/m, absolute"
    if kind == "per-load":
        return SIGMA1_PAPER * Fn, "paper 002 sec. 4 read per N of load: 0.02 Fn N s/m"
    if kind == "passive":
        return sigma2 * Fn * Fc / (Fs - Fc), "passivity limit sigma2 Fn Fc/(Fs - Fc) of Table 1"
    raise ParameterError(f"unknown sigma1 choice {kind!r}; known: paper, per-load, passive")


def reading_set(name: str, material: str = "NBR", sigma0: float = 1e5, **changes) -> ParameterSet:
    """The reading ``name`` (:data:`READINGS`) for a Table 1 ``material`` as a parameter set:
    ``Fn`` (N), ``sigma1`` (N s/m) and, for a shaft load, ``m`` (kg), ``diameter`` and ``span``
    (m). ``changes`` set ``Fn`` (given load) or ``diameter`` / ``span`` (shaft load) and
    recompute what follows from them:

    >>> round(reading_set("lab-shaft", span=1.0)["Fn"], 1)
    151.2
    """
    if name not in READINGS:
        raise ParameterError(f"unknown LuGre reading {name!r}; known: {', '.join(READINGS)}")
    if material not in TABLE1:
        raise ParameterError(f"unknown material {material!r}; known: {', '.join(TABLE1)}")
    r = READINGS[name]
    allowed = {"given": {"Fn"}, "presliding": set(), "shaft": {"diameter", "span"}}[r.load]
    bad = set(changes) - allowed
    if bad:
        raise ParameterError(f"reading {name!r} cannot set {', '.join(sorted(bad))}; it sets "
                             f"{', '.join(sorted(allowed)) or 'nothing (its load is inferred)'}")
    entries = []
    if r.load == "shaft":
        d = Parameter("diameter", r.diameter, "m", r.source, low=0.0, low_open=True, high=5.0,
                      description="shaft diameter").check(changes.get("diameter", r.diameter), name)
        L = Parameter("span", r.span, "m", r.source, low=0.0, low_open=True, high=100.0,
                      description="shaft length carried by the bearing").check(
                          changes.get("span", r.span), name)
        Fn, src = shaft_span_load(d, L), f"weight of the steel span: 7850 kg/m^3 g pi d^2/4 L ({name})"
        m = Fn / GRAVITY / 2.0
        entries += [Parameter("diameter", d, "m", r.source, low=0.0, low_open=True, high=5.0,
                              description="shaft diameter"),
                    Parameter("span", L, "m", r.source, low=0.0, low_open=True, high=100.0,
                              description="shaft length carried by the bearing"),
                    Parameter("m", m, "kg", "j/r^2 of the span turning in the bearing (m_span/2)",
                              low=0.0, low_open=True, description="equivalent moving mass")]
    elif r.load == "presliding":
        Fn, src = load_from_presliding(material, sigma0), r.source
    else:
        Fn = Parameter("Fn", r.Fn, "N", r.source, low=0.0, low_open=True).check(
            changes.get("Fn", r.Fn), name)
        src = r.source
    sigma1, s1_src = _sigma1(r.sigma1, Fn, material)
    entries = [Parameter("Fn", Fn, "N", src, low=0.0, low_open=True, description="normal load"),
               Parameter("sigma1", sigma1, "N s/m", s1_src, low=0.0, description="bristle damping"),
               *entries]
    return ParameterSet(f"LuGre reading {name} ({material})", entries, r.source)


def apply_reading(params: ParameterSet, name: str, material: str = "NBR") -> ParameterSet:
    """``params`` with the reading's values for the keys it has (``Fn``, ``sigma1``, ``m``),
    each sourced to the reading; the bristle stiffness ``sigma0`` of ``params`` is kept."""
    sigma0 = params["sigma0"] if "sigma0" in params else 1e5
    reading = reading_set(name, material, sigma0)
    out = params
    for key in reading:
        if key in params:
            out = out.updated({key: reading[key]},
                              source=f"reading {name}: {reading.parameter(key).source}")
    return out
