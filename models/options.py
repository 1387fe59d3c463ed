"""Options: the categorical choices of a model (drive, solver, model variant, noise, frame),
kept apart from its numeric parameters.

An :class:`Options` is an immutable mapping ``name -> str``; every value is one of the named
choices of its :class:`Option`. A wrong choice fails with a message that lists the choices:

>>> opts = Options("demo", [Option("model", ("simplified", "full"), "simplified", "belt drive")])
>>> opts["model"]
'simplified'
>>> opts.updated(model="full")["model"]
'full'
>>> opts.updated(model="2.5")
Traceback (most recent call last):
...
models.parameters.ParameterError: option 'model' of demo = '2.5' is not one of: simplified, full
"""
from __future__ import annotations

import difflib
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass

from models.parameters import ParameterError


@dataclass(frozen=True)
class Option:
    """One categorical choice.

    Parameters
    ----------
    name : str
        Key (``model``, ``drive``, ``solver``, ...).
    choices : tuple of str
        The allowed values, the first line of ``rig show`` lists them.
    default : str
        The value taken when the user sets none.
    description : str
        What the choice is, and what each value means.
    """

    name: str
    choices: tuple[str, ...]
    default: str
    description: str = ""

    def __post_init__(self):
        if self.default not in self.choices:
            raise ValueError(f"default {self.default!r} of option {self.name!r} is not among {self.choices}")

    def check(self, value, owner: str = "") -> str:
        """``value`` as one of the choices, or a :class:`ParameterError` that lists them."""
        where = f" of {owner}" if owner else ""
        v = str(value).strip()
        if v not in self.choices:
            close = difflib.get_close_matches(v, self.choices, n=1, cutoff=0.6)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise ParameterError(f"option '{self.name}'{where} = {value!r} is not one of: "
                                 f"{', '.join(self.choices)}{hint}")
        return v


class Options(Mapping):
    """An immutable, validated set of :class:`Option` values.

    Parameters
    ----------
    name : str
        Whose options (the parameter set's or the rig's name), for messages.
    options : iterable of Option
    values : mapping, optional
        Values other than the defaults.
    """

    def __init__(self, name: str, options: Iterable[Option] = (), values: Mapping | None = None):
        self.name = name
        self._o: dict[str, Option] = {}
        for o in options:
            if o.name in self._o:
                raise ValueError(f"duplicate option {o.name!r} in {name}")
            self._o[o.name] = o
        self._v = {k: o.default for k, o in self._o.items()}
        for k, v in (values or {}).items():
            self._v[k] = self.option(k).check(v, name)

    def __getitem__(self, key: str) -> str:
        self.option(key)
        return self._v[key]

    def __contains__(self, key) -> bool:
        return key in self._o

    def __iter__(self) -> Iterator[str]:
        return iter(self._o)

    def __len__(self) -> int:
        return len(self._o)

    def __repr__(self) -> str:
        return f"Options({self.name!r}: {', '.join(f'{k}={v}' for k, v in self._v.items())})"

    def option(self, key: str) -> Option:
        """The :class:`Option` called ``key`` (its choices and description)."""
        try:
            return self._o[key]
        except KeyError:
            close = difflib.get_close_matches(str(key), list(self._o), n=3, cutoff=0.5)
            hint = f"; did you mean {' or '.join(repr(c) for c in close)}?" if close else "."
            known = ", ".join(self._o) or "none"
            raise ParameterError(f"unknown option {key!r} for {self.name}{hint} Known: {known}") from None

    def updated(self, changes: Mapping | None = None, /, **kw) -> "Options":
        """A copy with some choices changed; every change is validated."""
        return Options(self.name, self._o.values(), {**self._v, **(changes or {}), **kw})

    def changed(self) -> dict[str, str]:
        """The values that differ from the defaults."""
        return {k: v for k, v in self._v.items() if v != self._o[k].default}

    def as_dict(self) -> dict[str, str]:
        """Plain ``{name: value}``."""
        return dict(self._v)

    def records(self) -> list[dict]:
        """One JSON-ready record per option (name, value, choices, default, description)."""
        return [{"name": k, "value": self._v[k], "choices": list(o.choices), "default": o.default,
                 "description": o.description} for k, o in self._o.items()]
