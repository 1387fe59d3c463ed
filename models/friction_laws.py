"""Friction laws as components: one interface, so that one law runs on any rig.

A law is a small frozen dataclass. It knows its ``kind``

* ``static``: ``force(v, N, xp)``, a function of the slip velocity and the normal force;
* ``state``: an internal state z (bristles, m): ``force(z, v, N, xp)`` and
  ``rate(z, v, N, xp)`` = dz/dt; ``has_state`` is True;
* ``stick``: a law that needs the force that would hold the contact in stick:
  ``force(v, N, xp, hold, inertia)`` (Karnopp's and the switch model);

its parameters with units, ranges and sources (:meth:`FrictionLaw.parameters`, a
:class:`~models.parameters.ParameterSet`; :meth:`FrictionLaw.of` builds the law from any set
that holds them), and how stiff it is (:meth:`FrictionLaw.stiff_rates`, 1/s, for the RK4 step
check ``rate * h <= 1``).

Conventions, the same for every law and every rig:

* ``v`` (m/s) is the slip velocity of the body on the surface, body minus surface; ``N`` (N)
  the normal force, >= 0. The law returns the friction force ``F`` (N) with the sign of ``v``:
  the force on the body is ``-F`` (it opposes the slip).
* Every force scales with N: a coefficient (Coulomb's mu, Stribeck's Fc, Fs) times N, a
  viscous term per newton of load (``c_v``, ``sigma2`` in s/m, as paper 002's Table 1 is read
  in :mod:`models.friction_materials`). With N = 0 (contact open) there is no friction.
* The formulas take the array namespace ``xp`` (:mod:`models.numerics`): floats, numpy, or
  Exudyn's symbolic engine (the rig records them). Where a law existed before, the component
  calls it: eq. (9) is :func:`models.friction.mu_eq9`, the Stribeck curve
  :func:`models.lugre.steady_friction`, the bristles :class:`models.lugre.LuGre`, so the
  numbers are those of the rigs' own laws, bit for bit.

LuGre and Dahl under a varying load (a choice, docs/friction_laws.md): sigma0, sigma1 are
the bristle stiffness and damping at the reference load ``Fn`` (N), as paper 002 gives them;
under a load N the bristle force scales with N / Fn and the bristle deflection follows the
N-independent equation of the reference load. At N = Fn this is exactly the LuGre model of
:mod:`models.lugre` (N / Fn = 1.0); the steady force is N (Fc + (Fs - Fc) exp(-(v/vs)^2))
sgn v + sigma2 N v at any N, and an open contact (N = 0) carries no force without making the
bristle equation singular.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import ClassVar

from models import lugre
from models.friction import mu_eq9
from models.friction_materials import PAPER as PAPER_002
from models.friction_materials import TABLE1
from models.friction_table import MonotoneCubic, read_curve
from models.numerics import NUMPY
from models.parameters import Parameter, ParameterError, ParameterSet, check_value

STATIC, STATE, STICK = "static", "state", "stick"
_NBR = TABLE1["NBR"]                                     # Fc, Fs, vs, sigma2 (per N of load)
_NBR_SRC = f"{PAPER_002}, Table 1 (NBR lining, coefficients per N of load)"
_P001 = "paper 001, Table 1 (eq. 9)"
_POS = dict(low=0.0, low_open=True)
_NONNEG = dict(low=0.0)


def _spec(unit: str, source: str, description: str, **rng) -> tuple:
    return unit, source, description, rng


@dataclass(frozen=True)
class FrictionLaw:
    """The interface of every law (see the module doc). Subclasses set ``NAME``, ``KIND``,
    ``TITLE`` and ``SPEC`` (name -> unit, source, description, range of each parameter)."""

    NAME: ClassVar[str] = ""
    KIND: ClassVar[str] = STATIC
    TITLE: ClassVar[str] = ""
    SPEC: ClassVar[dict] = {}

    def __post_init__(self):
        self.parameters()           # every value checked against its range

    @property
    def name(self) -> str:
        """The law's name (``rig`` option value, provenance)."""
        return self.NAME

    @property
    def kind(self) -> str:
        """``static``, ``state`` or ``stick``."""
        return self.KIND

    @property
    def has_state(self) -> bool:
        """True for a law with an internal state z (its rig adds z to the model)."""
        return self.KIND == STATE

    def parameters(self) -> ParameterSet:
        """The law's values with units, ranges and sources (a value differing from the
        default has the source ``given``)."""
        defaults = {f.name: f.default for f in fields(self)}
        entries = []
        for key, (unit, source, description, rng) in self.SPEC.items():
            value = getattr(self, key)
            entries.append(Parameter(key, value, unit, source if value == defaults.get(key) else "given",
                                     description=description, **rng))
        return ParameterSet(f"{self.name} friction law", entries, self.TITLE)

    @classmethod
    def of(cls, params) -> "FrictionLaw":
        """The law with the values of ``params`` (a ParameterSet or mapping holding every
        parameter of the law; other keys are ignored)."""
        missing = [k for k in cls.SPEC if k not in params]
        if missing:
            raise ParameterError(f"the {cls.NAME} friction law needs the parameter(s) {', '.join(missing)}; "
                                 f"it has: {', '.join(cls.SPEC) or 'none'}")
        return cls(**{k: float(params[k]) for k in cls.SPEC})

    def with_values(self, params) -> "FrictionLaw":
        """A copy whose parameters are taken from ``params`` where it holds them (a rig's set
        after ``--set``); other keys are ignored."""
        return replace(self, **{k: float(params[k]) for k in self.SPEC if k in params})

    def stiff_rates(self, N: float, v_scale: float, inertia: float | None) -> dict[str, float]:
        """The fastest rate (1/s) of each stiff part of the law, keyed by the parameter that
        sets it, at the normal force ``N`` (N, the largest the rig reaches), the slip speed
        scale ``v_scale`` (m/s) and the inertia ``inertia`` (kg, equivalent mass at the
        contact; None: the velocity is imposed)."""
        return {}

    def provenance(self) -> dict:
        """What a run records of the law: name, kind and parameter values."""
        return {"law": self.name, "kind": self.kind, "parameters": self.parameters().as_dict()}


class StaticLaw(FrictionLaw):
    """A law ``F(v, N)`` without state."""

    def force(self, v, N, xp=NUMPY):
        """Friction force (N) with the sign of the slip ``v`` (m/s) under the load ``N`` (N)."""
        raise NotImplementedError


class StateLaw(FrictionLaw):
    """A law with an internal state z (m)."""

    KIND = STATE

    def force(self, z, v, N, xp=NUMPY):
        """Friction force (N) at the state ``z`` (m), slip ``v`` (m/s), load ``N`` (N)."""
        raise NotImplementedError

    def rate(self, z, v, N, xp=NUMPY):
        """dz/dt (m/s)."""
        raise NotImplementedError


class StickLaw(FrictionLaw):
    """A law that needs the holding force: ``hold`` (N) is the sum of the other forces on the
    body along the slip, that is the friction force that keeps the slip acceleration at zero;
    ``inertia`` (kg) the mass the friction acts on."""

    KIND = STICK

    def force_and_stick(self, v, N, xp, hold, inertia):
        """``(F, sticks)``: the friction force (N) and the stick flag (bool, or 1.0/0.0 symbolic)."""
        raise NotImplementedError

    def force(self, v, N, xp, hold, inertia):
        """Friction force (N), see :meth:`force_and_stick`."""
        return self.force_and_stick(v, N, xp, hold, inertia)[0]

    def stick(self, v, N, xp, hold, inertia):
        """The stick flag, see :meth:`force_and_stick`."""
        return self.force_and_stick(v, N, xp, hold, inertia)[1]


# --- static laws ------------------------------------------------------------------------------

_V_EPS = _spec("m/s", "chosen: the LuGre rig's regularization of sgn(v) (its static law)",
               "regularization velocity of sgn(v): tanh(v / v_eps)", **_POS)


@dataclass(frozen=True)
class Coulomb(StaticLaw):
    """Coulomb friction ``mu N sgn(v)``, the sign regularized as ``tanh(v / v_eps)``."""

    NAME = "coulomb"
    TITLE = "Coulomb friction mu N tanh(v / v_eps)"
    SPEC = {"mu": _spec("-", "chosen: the stern bearing's default (inside paper 000's mu axis)",
                        "friction coefficient", **_NONNEG), "v_eps": _V_EPS}
    mu: float = 0.5
    v_eps: float = 1e-4

    def force(self, v, N, xp=NUMPY):
        """``mu N tanh(v / v_eps)`` (N)."""
        return self.mu * N * xp.tanh(v / self.v_eps)

    def stiff_rates(self, N, v_scale, inertia):
        """The slope mu N / v_eps at v = 0 on the inertia."""
        return {} if inertia is None else {"v_eps": self.mu * N / (self.v_eps * inertia)}


@dataclass(frozen=True)
class CoulombViscous(StaticLaw):
    """Coulomb plus viscous friction ``N (mu tanh(v / v_eps) + c_v v)``; ``c_v`` per N of load."""

    NAME = "coulomb-viscous"
    TITLE = "Coulomb + viscous friction N (mu tanh(v / v_eps) + c_v v)"
    SPEC = {"mu": Coulomb.SPEC["mu"],
            "c_v": _spec("s/m", f"chosen: sigma2 of {_NBR_SRC}", "viscous coefficient per N of load "
                         "(force c_v N v)", **_NONNEG),
            "v_eps": _V_EPS}
    mu: float = 0.5
    c_v: float = _NBR[3]
    v_eps: float = 1e-4

    def force(self, v, N, xp=NUMPY):
        """``N (mu tanh(v / v_eps) + c_v v)`` (N)."""
        return N * (self.mu * xp.tanh(v / self.v_eps) + self.c_v * v)

    def stiff_rates(self, N, v_scale, inertia):
        """The slope N (mu / v_eps + c_v) at v = 0 on the inertia."""
        return {} if inertia is None else {"v_eps": N * (self.mu / self.v_eps + self.c_v) / inertia}


@dataclass(frozen=True)
class Eq9(StaticLaw):
    """Eq. (9) of paper 001 times N: ``mu0 / (1 + gamma |v|) (1 + beta / cosh(alpha v))
    tanh(alpha v) N`` (:func:`models.friction.mu_eq9`)."""

    NAME = "eq9"
    TITLE = "eq. (9) of paper 001: mu0/(1 + gamma|v|) (1 + beta/cosh(alpha v)) tanh(alpha v) N"
    SPEC = {"mu0": _spec("-", _P001, "amplitude of the coefficient", **_NONNEG),
            "alpha": _spec("s/m", _P001 + " (written dimensionless; alpha v must be)", "sharpness near v = 0",
                           **_POS),
            "beta": _spec("-", _P001, "spike near v = 0", **_NONNEG),
            "gamma": _spec("s/m", _P001 + " (written dimensionless)", "decay with |v|", **_NONNEG)}
    mu0: float = 0.5
    alpha: float = 200.0
    beta: float = 0.7
    gamma: float = 3.0

    def force(self, v, N, xp=NUMPY):
        """``mu_eq9(v) N`` (N), as the lab stand has it."""
        return mu_eq9(v, self.mu0, self.alpha, self.beta, self.gamma, xp) * N

    def stiff_rates(self, N, v_scale, inertia):
        """The creep branch's slope mu0 alpha (1 + beta) N at v = 0 on the inertia."""
        return {} if inertia is None else {"alpha": self.mu0 * self.alpha * (1.0 + self.beta) * N / inertia}


def _check_stiction(law) -> None:
    if law.Fs < law.Fc:
        raise ParameterError(f"parameter 'Fs' of {law.name} friction law = {law.Fs:g} - is outside the "
                             f"allowed range [Fc, inf) = [{law.Fc:g}, inf) -")


@dataclass(frozen=True)
class Stribeck(StaticLaw):
    """The Stribeck curve of paper 002 (eq. 5) times N, the sign regularized:
    ``N ((Fc + (Fs - Fc) exp(-(v/vs)^2)) tanh(v / v_eps) + sigma2 v)``
    (:func:`models.lugre.steady_friction`)."""

    NAME = "stribeck"
    TITLE = "Stribeck curve of paper 002 (eq. 5), coefficients per N of load"
    SPEC = {"Fc": _spec("-", _NBR_SRC, "Coulomb coefficient (force Fc N)", **_POS),
            "Fs": _spec("-", _NBR_SRC + "; row 'F' read as Fs", "stiction coefficient, >= Fc", **_POS),
            "vs": _spec("m/s", _NBR_SRC, "Stribeck velocity", **_POS),
            "sigma2": _spec("s/m", _NBR_SRC, "viscous coefficient per N of load", **_NONNEG),
            "v_eps": _V_EPS}
    Fc: float = _NBR[0]
    Fs: float = _NBR[1]
    vs: float = _NBR[2]
    sigma2: float = _NBR[3]
    v_eps: float = 1e-4

    def __post_init__(self):
        super().__post_init__()
        _check_stiction(self)

    def force(self, v, N, xp=NUMPY):
        """Eq. (5) at the load N (N): the products Fc N, Fs N, sigma2 N as the LuGre rig forms them."""
        return lugre.steady_friction(v, self.Fc * N, self.Fs * N, self.vs, self.sigma2 * N, xp, self.v_eps)

    def stiff_rates(self, N, v_scale, inertia):
        """The slope N (Fs / v_eps + sigma2) at v = 0 on the inertia."""
        return {} if inertia is None else {"v_eps": N * (self.Fs / self.v_eps + self.sigma2) / inertia}

    @classmethod
    def from_fit(cls, fit, load: float = 1.0, v_eps: float = 1e-4) -> "Stribeck":
        """The law of a ``rig fit`` result: a :class:`models.friction_fit.FitResult`, the dict of
        its ``fit.json`` (or its ``robust`` part), or the path of ``fit.json`` or of its folder.

        ``load`` (N): the normal load of the data when the friction column is a force (the
        coefficients are the fitted Fc, Fs, sigma2 divided by it); 1 for a coefficient column.
        A fit the law cannot run (Fs < Fc, sigma2 < 0) is refused naming the parameter.
        """
        if isinstance(fit, (str, os.PathLike)):
            path = Path(fit) / "fit.json" if Path(fit).is_dir() else Path(fit)
            if not path.is_file():
                raise ParameterError(f"{path}: no such file (a `rig fit` folder holds fit.json)")
            fit = json.loads(path.read_text())
        if hasattr(fit, "params"):               # a FitResult
            params = fit.params
        else:                                    # fit.json, its robust part, or the parameters
            params = fit.get("robust", fit) if isinstance(fit, dict) else fit
            params = params.get("params", params) if isinstance(params, dict) else params
        try:
            Fc, Fs, vs, sigma2 = (float(params[k]) for k in ("Fc", "Fs", "vs", "sigma2"))
        except (KeyError, TypeError, ValueError):
            raise ParameterError(f"not a `rig fit` result (it needs Fc, Fs, vs, sigma2): {fit!r}"[:300]) from None
        load = check_value("load", load, 0.0, low_open=True, unit="N")
        try:
            return cls(Fc / load, Fs / load, vs, sigma2 / load, v_eps)
        except ParameterError as e:
            raise ParameterError(f"the fitted curve cannot run as a law: {e}") from None


@dataclass(frozen=True)
class Tabulated(StaticLaw):
    """A measured coefficient curve mu(|v|) times N, odd in v: ``N mu(|v|) tanh(v / v_eps)``.

    ``v`` (m/s, >= 0, increasing) and ``mu`` (-, >= 0) are the points; between them the
    monotone cubic of :mod:`models.friction_table`, beyond them the end values. ``v_eps = 0``
    takes the exact sign, allowed only for a curve through (0, 0) (else the law jumps at
    v = 0, which no fixed step resolves). ``source`` says where the points come from.
    """

    NAME = "tabulated"
    TITLE = "tabulated coefficient mu(|v|), monotone cubic between the points"
    SPEC = {"v_eps": _spec("m/s", "chosen: the LuGre rig's regularization of sgn(v); 0: exact sign for a "
                           "curve through (0, 0)", "regularization velocity of sgn(v)", **_NONNEG)}
    v: tuple = ()
    mu: tuple = ()
    v_eps: float = 1e-4
    source: str = "given"
    _curve: MonotoneCubic = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        super().__post_init__()
        v, mu = tuple(float(x) for x in self.v), tuple(float(x) for x in self.mu)
        object.__setattr__(self, "v", v)
        object.__setattr__(self, "mu", mu)
        object.__setattr__(self, "_curve", MonotoneCubic.through(v, mu))   # checks count, finiteness, order
        for name, values, unit in (("v", v, "m/s"), ("mu", mu, "-")):
            bad = [x for x in values if x < 0.0]
            if bad:
                raise ParameterError(f"table {name} = {bad[0]:g} {unit} is negative: give the curve for v >= 0 "
                                     "with mu >= 0 (the law is odd, F(-v) = -F(v))")
        if self.v_eps == 0.0 and (v[0] != 0.0 or mu[0] != 0.0):
            raise ParameterError(f"v_eps = 0 (exact sign) needs a table through (0, 0); it starts at "
                                 f"({v[0]:g} m/s, {mu[0]:g}): give v_eps > 0")

    @classmethod
    def of(cls, params):
        raise ParameterError("a tabulated law needs its points: Tabulated(v=..., mu=...) or "
                             "Tabulated.from_csv(path); with_values(params) sets its v_eps")

    @classmethod
    def from_csv(cls, path, columns: tuple[str, str] | None = None, load: float = 1.0,
                 v_eps: float = 1e-4) -> "Tabulated":
        """The law of a CSV curve (header row; columns found by name as ``rig fit`` does, or
        ``columns=(v, friction)``). ``load`` (N): the normal load when the column is a force
        (mu = F / load); 1 for a coefficient column."""
        load = check_value("load", load, 0.0, low_open=True, unit="N")
        v, f, names = read_curve(path, columns)
        order = sorted(range(len(v)), key=lambda i: v[i])
        try:
            return cls(tuple(v[i] for i in order), tuple(f[i] / load for i in order), v_eps,
                       f"{path} (columns {names[0]}, {names[1]}{f'; / {load:g} N' if load != 1.0 else ''})")
        except ParameterError as e:
            raise ParameterError(f"{path}: {e}") from None

    def coefficient(self, u, xp=NUMPY):
        """mu at the speed ``u`` >= 0 (m/s), the end values beyond the table."""
        return self._curve(xp.minimum(xp.maximum(u, self.v[0]), self.v[-1]), xp)

    def force(self, v, N, xp=NUMPY):
        """``N mu(|v|) sgn(v)`` (N), sgn regularized unless v_eps = 0."""
        sign = xp.sign(v) if self.v_eps == 0.0 else xp.tanh(v / self.v_eps)
        return N * self.coefficient(xp.abs(v), xp) * sign

    def stiff_rates(self, N, v_scale, inertia):
        """The largest slope N (mu(0) / v_eps + max |dmu/dv|) on the inertia."""
        if inertia is None:
            return {}
        jump = self.mu[0] / self.v_eps if self.v_eps > 0.0 else 0.0
        return {"v_eps" if self.v_eps > 0.0 else "table": N * (jump + self._curve.max_slope()) / inertia}

    def provenance(self) -> dict:
        """Name, parameters, the points and their SHA-256, where they come from."""
        points = json.dumps([self.v, self.mu]).encode()
        return {**super().provenance(), "points": len(self.v), "v_m_s": list(self.v), "mu": list(self.mu),
                "points_sha256": hashlib.sha256(points).hexdigest(), "source": self.source}


# --- laws with a bristle state -----------------------------------------------------------------

_SIGMA0 = _spec("N/m", f"{PAPER_002}, sec. 4", "bristle stiffness at the reference load Fn", **_POS)
_FN = _spec("N", "chosen: 1 N makes forces equal to coefficients (paper 002 gives no load)",
            "reference load of sigma0, sigma1 (the bristle force scales with N / Fn)", **_POS)


class _Bristles(StateLaw):
    """A law whose bristles are :class:`models.lugre.LuGre` at the reference load Fn."""

    _model: lugre.LuGre       # built once in __post_init__ (not a field: _Bristles is no dataclass)

    def _build(self) -> lugre.LuGre:
        raise NotImplementedError

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "_model", self._build())

    @property
    def model(self) -> lugre.LuGre:
        """The LuGre model (absolute forces) at the reference load Fn."""
        return self._model

    def force(self, z, v, N, xp=NUMPY):
        """``(N / Fn) (sigma0 z + sigma1 dz/dt + sigma2 Fn v)`` (N)."""
        return (N / self.Fn) * self._model.force(z, v, xp)

    def rate(self, z, v, N, xp=NUMPY):
        """dz/dt = v - |v| z / g(v) (m/s), g at the reference load."""
        return self._model.z_rate(z, v, xp)

    def steady_force(self, v, N):
        """The steady force (N) at the slip ``v`` under the load ``N``: eq. (5) times N / Fn."""
        return (N / self.Fn) * self._model.steady_force(v)

    def z_bound(self) -> float:
        """|z| stays within this (m) from |z(0)| <= it, for any v(t) and N(t)."""
        return self._model.z_bound()

    def stiff_rates(self, N, v_scale, inertia):
        """The bristles' relaxation |v| / g(v) at ``v_scale``; with a body (``inertia``) also
        their oscillation sqrt(sigma0 (N/Fn) / inertia) and damping (sigma1 + sigma2 Fn)
        (N/Fn) / inertia."""
        m = self._model
        rates = {"sigma0": m.relaxation_rate(max(abs(v_scale), 1e-6))}
        if inertia is not None:
            s = N / self.Fn
            rates["sigma0"] = max(rates["sigma0"], math.sqrt(m.sigma0 * s / inertia))
            rates["sigma1"] = (m.sigma1 + m.sigma2) * s / inertia
        return rates


@dataclass(frozen=True)
class LuGre(_Bristles):
    """LuGre friction (Canudas de Wit et al. 1995; paper 002, eq. 4) with the coefficients of
    paper 002's Table 1 per N of load and the bristles sigma0, sigma1 at the reference load Fn
    (see the module doc for the load scaling)."""

    NAME = "lugre"
    TITLE = "LuGre (paper 002, eq. 4): Fc, Fs, sigma2 per N of load; sigma0, sigma1 at the load Fn"
    SPEC = {"sigma0": _SIGMA0,
            "sigma1": _spec("N s/m", f"{PAPER_002}, sec. 4", "bristle damping at the reference load Fn",
                            **_NONNEG),
            "sigma2": Stribeck.SPEC["sigma2"], "Fc": Stribeck.SPEC["Fc"], "Fs": Stribeck.SPEC["Fs"],
            "vs": Stribeck.SPEC["vs"], "Fn": _FN}
    sigma0: float = 1e5
    sigma1: float = 0.02
    sigma2: float = _NBR[3]
    Fc: float = _NBR[0]
    Fs: float = _NBR[1]
    vs: float = _NBR[2]
    Fn: float = 1.0

    def _build(self) -> lugre.LuGre:
        _check_stiction(self)
        # the products of models.friction_materials.lugre_from_set: the LuGre rig's numbers
        return lugre.LuGre(sigma0=self.sigma0, sigma1=self.sigma1, sigma2=self.sigma2 * self.Fn,
                           Fc=self.Fc * self.Fn, Fs=self.Fs * self.Fn, vs=self.vs)

    def passivity_margin(self) -> float:
        """``sigma2 Fn Fc / (Fs - Fc) - sigma1`` (N s/m); negative: not passive in fast transients
        (:meth:`models.lugre.LuGre.passivity_margin`)."""
        return self._model.passivity_margin()


@dataclass(frozen=True)
class Dahl(_Bristles):
    """Dahl friction, the LuGre special case sigma1 = sigma2 = 0, Fs = Fc (paper 002, eq. 6):
    ``dz/dt = v - |v| z sigma0 / (Fc Fn)``, ``F = (N / Fn) sigma0 z``."""

    NAME = "dahl"
    TITLE = "Dahl (paper 002, eq. 6): F = (N/Fn) sigma0 z, dz/dt = v - |v| z sigma0/(Fc Fn)"
    SPEC = {"sigma0": _SIGMA0, "Fc": Stribeck.SPEC["Fc"], "Fn": _FN}
    sigma0: float = 1e5
    Fc: float = _NBR[0]
    Fn: float = 1.0

    def _build(self) -> lugre.LuGre:
        return lugre.dahl(self.sigma0, self.Fc * self.Fn)


# --- laws that need the holding force ----------------------------------------------------------

_ETA = "half-width of the stick band |v| < eta"


@dataclass(frozen=True)
class Karnopp(StickLaw):
    """Karnopp's model (1985): inside the band |v| < eta the friction force equals the holding
    force, limited to mu_s N; outside it mu_k N sgn(v)."""

    NAME = "karnopp"
    TITLE = "Karnopp: F = hold within mu_s N inside |v| < eta, mu_k N sgn(v) outside"
    SPEC = {"mu_s": _spec("-", "chosen: as the stern bearing's mu", "static coefficient, >= mu_k", **_NONNEG),
            "mu_k": _spec("-", "chosen: 20 % below mu_s, an illustrative drop", "kinetic coefficient",
                          **_NONNEG),
            "eta": _spec("m/s", "chosen: the stern bearing's band at h = 1 ms; a rig sets it from its step", _ETA,
                         **_POS)}
    mu_s: float = 0.5
    mu_k: float = 0.4
    eta: float = 0.015

    def __post_init__(self):
        super().__post_init__()
        if self.mu_s < self.mu_k:
            raise ParameterError(f"parameter 'mu_s' of karnopp friction law = {self.mu_s:g} - is outside the "
                                 f"allowed range [mu_k, inf) = [{self.mu_k:g}, inf) -")

    def force_and_stick(self, v, N, xp, hold, inertia):
        """``(F, sticks)``; ``inertia`` is not used (no relaxation)."""
        limit = self.mu_s * N
        in_band = xp.abs(v) < self.eta
        sticks = in_band * (xp.abs(hold) <= limit)
        slip = xp.where(in_band, limit * xp.sign(hold), self.mu_k * N * xp.sign(v))
        return xp.where(sticks, hold, slip), sticks


@dataclass(frozen=True)
class Switch(StickLaw):
    """The switch model (Leine et al. 1998) with Coulomb friction, as the stern bearing runs it
    (:func:`models.stern_bearing.switch_friction`): inside |v| < eta the contact sticks while
    the holding force plus a relaxation ``inertia v / tau`` (that pulls the slip to zero within
    tau) stays within mu N; otherwise it slides with mu N sgn (of that force inside the band,
    of v outside)."""

    NAME = "switch"
    TITLE = "switch model (Leine 1998) with Coulomb friction mu N and relaxation time tau"
    SPEC = {"mu": Coulomb.SPEC["mu"],
            "eta": Karnopp.SPEC["eta"],
            "tau": _spec("s", "chosen: the stern bearing's 5 h at h = 1 ms; a rig sets it from its step",
                         "relaxation time of the slip in stick", **_POS)}
    mu: float = 0.5
    eta: float = 0.015
    tau: float = 5e-3

    def force_and_stick(self, v, N, xp, hold, inertia):
        """``(F, sticks)`` with the relaxation on ``inertia`` (kg)."""
        limit = self.mu * N
        held = hold + inertia * v / self.tau
        in_band = xp.abs(v) < self.eta
        sticks = in_band * (xp.abs(held) <= limit)
        slide_sign = xp.where(in_band, xp.sign(held), xp.sign(v))
        return xp.where(sticks, held, limit * slide_sign), sticks

    def stiff_rates(self, N, v_scale, inertia):
        """The relaxation 1/tau."""
        return {"tau": 1.0 / self.tau}


#: The built-in laws by name.
LAWS: dict[str, type[FrictionLaw]] = {c.NAME: c for c in (Coulomb, CoulombViscous, Eq9, Stribeck, Tabulated, Dahl,
                                                          LuGre, Karnopp, Switch)}


def law_named(name: str, **values) -> FrictionLaw:
    """The built-in law ``name`` with its defaults, ``values`` changed (validated)."""
    import difflib
    cls = LAWS.get(str(name).strip())
    if cls is None:
        close = difflib.get_close_matches(str(name), list(LAWS), n=1, cutoff=0.6)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ParameterError(f"friction law {name!r} is not one of: {', '.join(LAWS)}{hint}")
    unknown = [k for k in values if k not in {f.name for f in fields(cls) if f.init}]
    if unknown:
        raise ParameterError(f"unknown parameter {unknown[0]!r} for the {cls.NAME} friction law; it has: "
                             f"{', '.join(cls.SPEC)}")
    if cls is Tabulated and "v" not in values:
        cls.of({})          # its message: a table needs its points
    return cls(**values)
