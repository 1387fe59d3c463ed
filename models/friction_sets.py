"""The friction laws of :mod:`models.friction_laws` as part of a rig: the parameters a law
adds to a rig's set, a law built from that set, and a law evaluated on a rig's signals.

A rig names the built-in laws it takes (its option ``friction``). Their parameters join the
rig's parameter set where the rig lacks them (:func:`law_entries`), with the laws' units,
ranges and descriptions, and the values and sources the rig chooses for itself (e.g. the
lab stand's Coulomb ``mu`` is eq. (9) at the belt's speed): ``--set sigma0=2e5`` is then
checked like any other parameter. One name is one value for every law that uses it
(``Fc`` is the Stribeck curve's, LuGre's and Dahl's Coulomb level).
"""
from __future__ import annotations

from collections.abc import Container, Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from models.friction_laws import LAWS, FrictionLaw
from models.numerics import NUMPY, SCALAR
from models.options import Option
from models.parameters import Parameter, ParameterError

#: The option value of a law handed to the run (``--friction``, ``simulate(friction=...)``).
USER = "user"


def _users(name: str, laws: Iterable[str]) -> str:
    return ", ".join(n for n in laws if name in LAWS[n].SPEC)


def law_entries(laws: Iterable[str], have: Container[str] = (),
                chosen: Mapping[str, tuple[float, str]] | None = None) -> list[Parameter]:
    """The parameters of the built-in laws ``laws`` that a rig's set lacks (``have``), each once.

    Unit, range and description are the law's (:attr:`FrictionLaw.SPEC`), the description
    ending with the laws that use it; the value and source are ``chosen[name] = (value,
    source)`` where the rig chooses its own, else the law's default and its source.
    """
    laws, chosen = list(laws), dict(chosen or {})
    out, seen = [], set()
    for law in laws:
        cls = LAWS[law]
        defaults = {f: getattr(cls, f) for f in cls.SPEC}
        for name, (unit, source, description, rng) in cls.SPEC.items():
            if name in have or name in seen:
                continue
            seen.add(name)
            value, source = chosen.get(name, (defaults[name], source))
            out.append(Parameter(name, float(value), unit, source,
                                 description=f"{description} (friction = {_users(name, laws)})", **rng))
    unknown = set(chosen) - seen
    if unknown:
        raise ValueError(f"chosen values for parameters no law of {laws} has: {sorted(unknown)}")
    return out


def law_from_set(name: str, params: Mapping, **derived: float) -> FrictionLaw:
    """The built-in law ``name`` with the values of ``params`` (a rig's set) and ``derived``
    (values a rig sets itself, e.g. the stick band ``eta`` and ``tau`` from its step, where the
    law has them); its
    range checks are the law's (a ParameterError names the parameter)."""
    cls = LAWS[name]
    values = {k: float(params[k]) for k in cls.SPEC if k in params}
    values.update({k: v for k, v in derived.items() if k in cls.SPEC})
    missing = [k for k in cls.SPEC if k not in values]
    if missing:
        raise ParameterError(f"the {name} friction law needs the parameter(s) {', '.join(missing)}, which this "
                             "parameter set does not hold")
    return cls(**values)


def on_arrays(function, *args) -> np.ndarray:
    """``function(*args, NUMPY)`` on numpy arrays (a rig's sampled signals); a law that takes no
    arrays (a user's written with ``math`` or ``if``) is evaluated point by point on floats."""
    arrays = np.broadcast_arrays(*(np.asarray(a, float) for a in args))
    try:
        out = np.asarray(function(*arrays, NUMPY), float)
        if out.shape == arrays[0].shape:
            return out
    except (TypeError, ValueError):
        pass
    flat = [a.ravel() for a in arrays]
    return np.array([float(function(*(float(a[i]) for a in flat), SCALAR)) for i in range(flat[0].size)]
                    ).reshape(arrays[0].shape)


@dataclass(frozen=True)
class FrictionOption(Option):
    """The option ``friction`` of a rig: its built-in laws and ``user``; a built-in law the rig
    cannot run (``unfit``: pairs of name and why) is refused with the reason."""

    unfit: tuple = ()

    def check(self, value, owner: str = "") -> str:
        v = str(value).strip()
        for name, why in self.unfit:
            if v == name:
                raise ParameterError(f"option 'friction'{f' of {owner}' if owner else ''} = {v!r}: {why}")
        return super().check(value, owner)


def friction_option(laws: tuple[str, ...], default: str, unfit: tuple = ()) -> FrictionOption:
    """The ``friction`` option of a rig taking the built-in ``laws`` (``default`` its own law)."""
    return FrictionOption("friction", tuple(laws) + (USER,), default,
                          f"the friction law ({default}: the rig's own; models/friction_laws.py, parameters below); "
                          "user: a law of one's own, --friction FILE.py:NAME | FILE.csv | fit.json "
                          "(docs/friction_laws.md)", unfit)
