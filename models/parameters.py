"""Named parameter sets: values with units, allowed ranges and the source of each value.

A :class:`ParameterSet` is an immutable mapping ``name -> float``. Every entry is a
:class:`Parameter` that carries its unit, the interval it must lie in and a one-line note of
where the value comes from (the paper's table, or the reason a value was chosen where the
paper is silent). ``updated`` returns a validated copy, so a wrong key or a value out of range
fails early with a message that names the parameter and the allowed range.

>>> ps = ParameterSet("demo", [Parameter("m", 0.1, "kg", "Table 1", low=0.0)])
>>> ps["m"]
0.1
>>> ps.updated(m=0.2)["m"]
0.2
>>> ps.updated(mm=0.2)
Traceback (most recent call last):
...
models.parameters.ParameterError: unknown parameter 'mm' for demo; did you mean 'm'? Known: m
"""
from __future__ import annotations

import difflib
import math
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np


class ParameterError(ValueError):
    """A parameter name is unknown or its value lies outside the allowed range."""


@dataclass(frozen=True)
class Parameter:
    """One model parameter.

    Parameters
    ----------
    name : str
        Key as in the source paper (``k1``, ``mu0``, ...).
    value : float
        Value in ``unit``.
    unit : str
        SI unit, ``"-"`` for dimensionless.
    source : str
        Where the value comes from: a table of the paper, or why it was chosen.
    low, high : float
        Allowed interval; ``low_open``/``high_open`` make an end exclusive.
    description : str
        What the parameter is.
    whole : bool
        Only whole numbers (a count).
    """

    name: str
    value: float
    unit: str
    source: str
    low: float = -math.inf
    high: float = math.inf
    low_open: bool = False
    high_open: bool = False
    description: str = ""
    whole: bool = False

    def range_text(self) -> str:
        """The allowed interval in interval notation, e.g. ``(0, inf)``."""
        lo = "(" if self.low_open else "["
        hi = ")" if self.high_open else "]"
        if math.isinf(self.low):
            lo = "("
        if math.isinf(self.high):
            hi = ")"
        return f"{lo}{_num(self.low)}, {_num(self.high)}{hi}"

    def check(self, value, owner: str = "") -> float:
        """Return ``value`` as float, or raise :class:`ParameterError` naming the range.

        Non-finite values (NaN, inf) are always refused: every range is finite or open at inf.
        """
        if np.ndim(value) != 0:
            raise ParameterError(f"parameter '{self.name}'{f' of {owner}' if owner else ''} must be one "
                                 f"number in {self.range_text()} {self.unit}, got {value!r}"[:300])
        return check_value(self.name, value, self.low, self.high, low_open=self.low_open,
                           high_open=self.high_open, unit=self.unit, owner=owner, whole=self.whole)


def check_value(name: str, value, low: float = -math.inf, high: float = math.inf, *,
                low_open: bool = False, high_open: bool = False, unit: str = "", owner: str = "",
                whole: bool = False):
    """``value`` (a number, or an array of numbers) checked against [low, high] (an end open
    with ``low_open``/``high_open``); NaN and inf are always refused. Returns a float, or a
    float array for an array; raises :class:`ParameterError` naming ``name``, the (first) bad
    value and the allowed range. ``whole``: whole numbers only (counts).

    The one validation of the project: parameter sets and plain functions alike use it.

    >>> check_value("m", [1.0, -1.0], 0.0, low_open=True, unit="kg")
    Traceback (most recent call last):
    ...
    models.parameters.ParameterError: parameter 'm' = -1 kg is outside the allowed range (0, inf) kg
    """
    where = f" of {owner}" if owner else ""
    rng = Parameter(name, 0.0, unit, "", low, high, low_open, high_open).range_text()
    u = f" {unit}" if unit else ""
    try:
        if value is None or isinstance(value, (bool, np.bool_)):   # True is no number, though numpy takes it for 1
            raise TypeError
        arr = np.asarray(float(value) if isinstance(value, (str, bytes)) else value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise ParameterError(f"parameter '{name}'{where} must be a number in {rng}{u}, "
                             f"got {value!r}"[:300]) from None
    bad = ~np.isfinite(arr) | (arr < low) | (arr > high)
    if low_open:
        bad |= arr == low
    if high_open:
        bad |= arr == high
    if bad.any():
        first = arr[bad].ravel()[0] if arr.ndim else value
        shown = repr(first) if isinstance(first, str) else f"{float(first):g}"
        raise ParameterError(f"parameter '{name}'{where} = {shown}{u} is outside the allowed "
                             f"range {rng}{u}")
    if whole and np.any(arr != np.round(arr)):
        raise ParameterError(f"parameter '{name}'{where} must be a whole number in {rng}, got {value!r}")
    return float(arr) if arr.ndim == 0 else arr


def check_instance(name: str, value, kind: type, hint: str = ""):
    """``value`` if it is a ``kind``, else a :class:`ParameterError` naming ``name`` (``hint``:
    where to get one, e.g. ``"machine_driven_chain_table1()"``)."""
    if not isinstance(value, kind):
        where = f" (from {hint})" if hint else ""
        raise ParameterError(f"{name} must be a {kind.__name__}{where}, got {type(value).__name__} {value!r}"[:300])
    return value


def _num(x: float) -> str:
    if math.isinf(x):
        return "-inf" if x < 0 else "inf"
    return f"{x:g}"


#: Names users type for a parameter that the rigs call otherwise: alias -> (name, the alias's
#: unit, its value converted to the name's). The rigs share one sample rate, ``sample_rate`` (Hz).
ALIASES = {"sensor_rate": ("sample_rate", "Hz", lambda v: v),
           "sample_period": ("sample_rate", "s", lambda v: 1.0 / v),
           "dt_out": ("sample_rate", "s", lambda v: 1.0 / v)}


class ParameterSet(Mapping):
    """An immutable, validated set of :class:`Parameter` named after its source.

    Parameters
    ----------
    name : str
        Name of the set, e.g. ``"MachineDrivenChain_Table1"``.
    parameters : iterable of Parameter
        The entries; their values are validated on construction.
    note : str
        Free text on the set as a whole (reading of units, known inconsistencies).
    """

    def __init__(self, name: str, parameters: Iterable[Parameter], note: str = ""):
        self.name = name
        self.note = note
        self._p: dict[str, Parameter] = {}
        for p in parameters:
            if p.name in self._p:
                raise ValueError(f"duplicate parameter {p.name!r} in {name}")
            self._p[p.name] = replace(p, value=p.check(p.value, name))

    def __getitem__(self, key: str) -> float:
        return self.parameter(key).value

    def __contains__(self, key) -> bool:
        return key in self._p

    def __iter__(self) -> Iterator[str]:
        return iter(self._p)

    def __len__(self) -> int:
        return len(self._p)

    def __repr__(self) -> str:
        body = ", ".join(f"{k}={p.value:g} {p.unit}" for k, p in self._p.items())
        return f"ParameterSet({self.name!r}: {body})"

    def parameter(self, key: str) -> Parameter:
        """The full :class:`Parameter` (value, unit, range, source) for ``key``."""
        try:
            return self._p[key]
        except KeyError:
            raise ParameterError(self._unknown(key)) from None

    def _unknown(self, key: str) -> str:
        close = difflib.get_close_matches(str(key), list(self._p), n=3, cutoff=0.5)
        hint = f"; did you mean {' or '.join(repr(c) for c in close)}?" if close else "."
        return f"unknown parameter {key!r} for {self.name}{hint} Known: {', '.join(self._p)}"

    def knows(self, key: str) -> bool:
        """``key`` names a parameter of the set, itself or by an alias (:data:`ALIASES`)."""
        return key in self._p or (key in ALIASES and ALIASES[key][0] in self._p)

    def _resolved(self, changes: dict) -> dict:
        """``changes`` with aliases (:data:`ALIASES`) replaced by the names they stand for."""
        out = {}
        for key, value in changes.items():
            if key not in self._p and key in ALIASES and ALIASES[key][0] in self._p:
                name, unit, convert = ALIASES[key]
                value = convert(check_value(key, value, 0.0, low_open=True, unit=unit, owner=self.name))
                key = name
            if key in out:
                raise ParameterError(f"parameter '{key}' of {self.name} is given twice (by its name and an alias)")
            out[key] = value
        return out

    def updated(self, changes: Mapping[str, object] | None = None, /, source: str = "set by user",
                **kw) -> "ParameterSet":
        """A copy with some values changed; every change is validated.

        Values may be numbers or numeric strings (as typed on the command line). Only a value
        that differs from the current one takes ``source``; an unchanged value keeps its own.
        An alias (:data:`ALIASES`, e.g. ``dt_out`` in s for ``sample_rate`` in Hz) is converted.
        """
        changes = self._resolved({**(changes or {}), **kw})
        params = dict(self._p)
        for key, value in changes.items():
            if key not in params:
                raise ParameterError(self._unknown(key))
            p = params[key]
            v = p.check(value, self.name)
            if v != p.value:
                params[key] = replace(p, value=v, source=source)
        new = ParameterSet.__new__(ParameterSet)
        new.name, new.note, new._p = self.name, self.note, params
        return new

    def differences(self, base: "ParameterSet") -> dict[str, float]:
        """The values of this set that differ from ``base`` (same names), in order."""
        return {k: p.value for k, p in self._p.items() if k in base and base[k] != p.value}

    def as_dict(self) -> dict[str, float]:
        """Plain ``{name: value}``."""
        return {k: p.value for k, p in self._p.items()}

    def records(self) -> list[dict]:
        """One JSON-ready record per parameter (name, value, unit, range, source)."""
        return [{"name": p.name, "value": p.value, "unit": p.unit, "range": p.range_text(),
                 "source": p.source, "description": p.description} for p in self._p.values()]

    def to_markdown(self) -> str:
        """The set as a markdown table (name, value, unit, range, source)."""
        rows = [f"**{self.name}**", "", "| name | value | unit | range | source |",
                "| --- | --- | --- | --- | --- |"]
        rows += [f"| `{p.name}` | {p.value:.6g} | {p.unit} | {p.range_text()} | {p.source} |"
                 for p in self._p.values()]
        if self.note:
            rows += ["", self.note]
        return "\n".join(rows)

    def to_table(self) -> str:
        """The set as a plain-text table: name, value, unit, range, source, description."""
        head = ("name", "value", "unit", "range", "source", "description")
        body = [(p.name, f"{p.value:.6g}", p.unit, p.range_text(), p.source, p.description)
                for p in self._p.values()]
        return plain_table(head, body, wrap=(0, 0, 0, 0, 44, 32))


def plain_table(head: Sequence[str], rows: Sequence[Sequence[str]],
                wrap: Sequence[int] | None = None) -> str:
    """Columns aligned with spaces; a cell wider than its ``wrap`` width runs on over several lines.

    >>> print(plain_table(("name", "note"), [("k1", "Table 1")]))
    name  note
    ----  -------
    k1    Table 1
    """
    import textwrap

    wrap = wrap or (0,) * len(head)
    cells = [[textwrap.wrap(c, w) or [""] if w and len(c) > w else [c] for c, w in zip(r, wrap)]
             for r in rows]
    widths = [max([len(head[i])] + [len(x) for r in cells for x in r[i]]) for i in range(len(head))]
    line = lambda r: "  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip()  # noqa: E731
    out = [line(head), line(tuple("-" * w for w in widths))]
    for r in cells:
        for k in range(max(len(c) for c in r)):
            out.append(line(tuple(c[k] if k < len(c) else "" for c in r)))
    return "\n".join(out)


def parse_assignments(items: Iterable[str]) -> dict[str, str]:
    """Parse ``["k1=85", "mu0=0.4"]`` from the command line into a dict of strings.

    >>> parse_assignments(["k1=85", "mu0 = 0.4"])
    {'k1': '85', 'mu0': '0.4'}
    """
    out: dict[str, str] = {}
    for item in items:
        if "=" not in item:
            raise ParameterError(f"--set expects NAME=VALUE, got {item!r}")
        k, v = (s.strip() for s in item.split("=", 1))
        if k in out:
            raise ParameterError(f"--set {k} is given twice ({k}={out[k]}, {k}={v}): keep one")
        out[k] = v
    return out
