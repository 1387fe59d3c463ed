"""A friction law on a rig: the option, the law of a run, its probe, compiled or callback, its record.

Every rig takes the built-in laws that fit it (its option ``friction``) and a law of one's own
(``friction=`` as a keyword of its ``simulate``: a function, a state class, a law object, or
a text ``FILE.py:NAME``, ``FILE.csv``, a ``rig fit`` result; ``--friction`` on the command
line). :func:`resolve` turns that into a :class:`Contact` before anything is built:

1. the law: the keyword, else the option's built-in law from the rig's parameters;
2. whether it fits the rig (a kind the rig cannot run is refused saying why);
3. the probe (:func:`models.friction_probe.probe`) at the rig's normal force and speed;
4. compiled or callback: a built-in law, or a user's law that records on Exudyn's symbolic
   engine with the numbers it gives on floats (:func:`models.friction_user.records_on`), is
   compiled; otherwise, or where the contact needs more coordinates than a symbolic vector
   holds (7), it runs as a Python callback, timed, and the run's notes say how much of the
   solve it took.

A law with a state (bristles z) runs on the stand and the stern bearing as the *velocity* of
one extra ODE2 coordinate of unit mass, ``q'' = dz/dt``: the contact's ``ObjectGenericODE2``
sees z among its own velocities, so the law records on the symbolic engine like a static
one, and RK4 integrates z with its stage values (an ``NodeGenericODE1`` is not visible to a
symbolic ODE2 function; docs/friction_laws.md measures both ways).
"""
from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

from models.friction_laws import STATE, STICK, FrictionLaw
from models.friction_probe import ProbeReport, probe
from models.friction_sets import USER, law_from_set
from models.friction_user import UserLaw, UserStateLaw, as_law, records_on
from models.numerics import SCALAR
from models.parameters import ParameterError

#: Evaluation modes of a contact: compiled where the law records, else a callback; or forced.
MODES = ("auto", "compiled", "callback")
#: The largest symbolic vector Exudyn takes (8 entries abort: docs/engine_notes.md section 2).
SYMBOLIC_MAX = 7


@dataclass
class CallTimer:
    """Time spent inside a Python callback (s) and its number of calls."""

    seconds: float = 0.0
    calls: int = 0

    def wrap(self, function: Callable) -> Callable:
        """``function`` timed on every call."""
        def timed(*args):
            t0 = time.perf_counter()
            try:
                return function(*args)
            finally:
                self.seconds += time.perf_counter() - t0
                self.calls += 1
        return timed


@dataclass
class Contact:
    """The friction law of a run, as :func:`resolve` found it.

    Attributes
    ----------
    law : FrictionLaw
    compiled : bool
        Recorded on Exudyn's symbolic engine (else a Python callback).
    why : str
        Why it runs as a callback ("" when compiled).
    report : ProbeReport
        What the probe found.
    source : str
        Where the law came from: ``option``, ``keyword`` or the text given.
    timer : CallTimer
        The callback's time (a compiled law: none).
    """

    law: FrictionLaw
    compiled: bool
    why: str
    report: ProbeReport
    source: str = "option"
    timer: CallTimer = field(default_factory=CallTimer)

    @property
    def has_state(self) -> bool:
        return self.law.has_state

    def record(self) -> dict:
        """What a run's summary records: the law's provenance, how it ran, what the probe found."""
        r = self.report
        return {**self.law.provenance(), "given_as": self.source,
                "evaluation": "compiled" if self.compiled else "python callback",
                **({"callback_why": self.why} if not self.compiled else {}),
                "probe": {"points": r.points, "max_force_over_N": r.max_ratio}}

    def install(self, mbs, item, make: Callable, n: int, ode: int = 2) -> None:
        """Install the function ``make(xp)`` returns, ``f(t, *vectors) -> list of n``, on ``item``:
        the force of an ``ObjectGenericODE2`` (``ode = 2``: vectors q, q_t) or the right-hand
        side of an ``ObjectGenericODE1`` (``ode = 1``: vector q); compiled on Exudyn's symbolic
        namespace, or a timed Python callback on floats."""
        from rig.engine import ESYM, install_symbolic_generic_ode1_rhs, install_symbolic_generic_ode2_force

        if self.compiled:
            install = install_symbolic_generic_ode2_force if ode == 2 else install_symbolic_generic_ode1_rhs
            install(mbs, item, make(ESYM), n)
            return
        function = make(SCALAR)
        name = "forceUserFunction" if ode == 2 else "rhsUserFunction"
        mbs.SetObjectParameter(item, name, self.timer.wrap(lambda mbs_, t, i, *v: function(t, *v)))

    def note(self, solve_wall_s: float) -> str:
        """The run's note on a callback: why, and the share of the solve it took (measured)."""
        if self.compiled:
            return ""
        s, wall = self.timer.seconds, solve_wall_s
        ratio = f"; the solve took about {wall / (wall - s):.1f} x as long as without it" if wall > s else ""
        return (f"friction law {self.law.name!r} ran as a Python callback ({self.why}): {self.timer.calls} calls "
                f"took {s:.2f} s of the {wall:.2f} s solve{ratio} (timed inside the callback: Exudyn's call "
                "overhead comes on top; compiled and callback side by side: docs/friction_laws.md)")


def given_law(friction, params, v_eps_key: str = "v_eps") -> tuple[FrictionLaw, str]:
    """The law handed to a run (``friction=``) and where it came from: a text
    (``FILE.py:NAME``, ``FILE.csv``, a fit; a curve or a fit takes the rig's ``v_eps``), a law
    object, a function or a state class (:func:`models.friction_user.as_law`)."""
    if isinstance(friction, str):
        from models.friction_user import law_from_text
        v_eps = params[v_eps_key] if v_eps_key in params else None
        return law_from_text(friction, v_eps=v_eps), friction
    return as_law(friction), "keyword"


def chosen_law(rig: str, default: str, params, options, friction=None, **derived) -> tuple[FrictionLaw, str]:
    """The law of a run (see the module doc), not yet checked: ``(law, source)``. ``default``:
    the rig's own law (taken where ``options`` have no ``friction``); ``derived``: values the
    rig sets itself (a stick law's band from the step)."""
    choice = options["friction"] if "friction" in options else default
    if friction is None:
        if choice == USER:
            raise ParameterError(f"friction = user: give the law, --friction FILE.py:NAME (or FILE.csv, fit.json) "
                                 f"on the command line, friction=... to the {rig} rig's simulate")
        return law_from_set(choice, params, **derived), "option"
    if choice not in (USER, default):
        raise ParameterError(f"friction is given twice: option friction = {choice} and a law of one's own; keep one")
    law, source = given_law(friction, params)
    return with_rig_values(law, **derived), source


def _symbols():
    from rig.engine import esym
    return {k: esym.Real(k, 0.0) for k in ("v", "N", "z")}


def _evaluate(symbols):
    def evaluate(expr, values):
        for k, x in values.items():
            symbols[k].SetValue(x)
        return expr.Evaluate()
    return evaluate


def resolve(rig: str, law: FrictionLaw, source: str, normal_force: float, speed: float, *, mode: str = "auto",
            refuse: dict | None = None, coordinates: int = 1) -> Contact:
    """Check ``law`` for a run of ``rig`` and decide how it runs (see the module doc).

    Parameters
    ----------
    normal_force, speed : float
        The rig's normal force (N) and slip speed scale (m/s), for the probe.
    mode : {"auto", "compiled", "callback"}
        ``compiled`` refuses a law that does not record; ``callback`` runs any law in Python.
    refuse : dict, optional
        Kind (``static``, ``state``, ``stick``) -> why the rig cannot run it.
    coordinates : int
        Coordinates of the symbolic vector the contact needs (more than 7: a callback).
    """
    if mode not in MODES:
        raise ParameterError(f"friction_mode = {mode!r} is not one of: {', '.join(MODES)}")
    why = (refuse or {}).get(law.kind)
    if why:
        raise ParameterError(f"the {rig} rig cannot run the {law.kind} friction law {law.name!r}: {why}")
    report = probe(law, normal_force, speed)
    recordable, why = True, ""
    if coordinates > SYMBOLIC_MAX:
        recordable, why = False, (f"the contact needs {coordinates} coordinates, more than the {SYMBOLIC_MAX} a "
                                  "symbolic vector of Exudyn holds")
    elif isinstance(law, (UserLaw, UserStateLaw)):
        from rig.engine import ESYM
        symbols = _symbols()
        recordable, why = records_on(law, ESYM, symbols, _evaluate(symbols), normal_force, speed)
        why = f"it does not record on the symbolic engine: {why}" if why else why
    if mode == "compiled" and not recordable:
        raise ParameterError(f"friction_mode = compiled: the law {law.name!r} cannot be compiled ({why})")
    if mode == "callback" and recordable:
        recordable, why = False, "friction_mode = callback"
    return Contact(law, recordable, why, report, source)


def bristle_limit(contact: Contact, z0: float = 0.0) -> float:
    """Largest |z| (m) a sound run of a state law can reach: 10 times its bound (the built-in
    bristles' Fs / sigma0), or 10 times the largest steady |z| the probe found (a user's law),
    and 10 |z0|."""
    law = contact.law
    bound = law.z_bound() if hasattr(law, "z_bound") else max((abs(s[2]) for s in contact.report.steady), default=0.0)
    bound = max(bound, abs(z0))
    return 10.0 * bound if bound > 0.0 else math.inf     # a state that stays at 0: no bound but finiteness


def kind_refusals(**why: str) -> dict:
    """``{kind: why}`` for :func:`resolve` (kinds: static, state, stick)."""
    unknown = set(why) - {"static", STATE, STICK}
    if unknown:
        raise ValueError(f"unknown law kinds {sorted(unknown)}")
    return dict(why)


def with_rig_values(law: FrictionLaw, **values: float) -> FrictionLaw:
    """``law`` with values a rig sets itself (e.g. a stick law's band from the step), where it has them."""
    mine = {k: v for k, v in values.items() if k in law.SPEC}
    return replace(law, **mine) if mine else law
