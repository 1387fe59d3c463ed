"""What a user reads at once: the measures of an experiment (name, unit, meaning, the paper's
value) and the short table a command ends with.

Each rig's measures module (:func:`rig.rigs.registry`) may hold ``MEASURES``: experiment name
to a list of :class:`Measure`, every figure the experiment's ``summary.json`` holds under
``measured`` (nested keys joined by dots; ``*`` in a name stands for any text, e.g.
``k_nl_*.critical_mu_min``). ``rig show NAME --measures`` prints that list, ``rig sweep
--measure`` is checked against it before anything runs, and the measures marked ``shown`` are
the table at the end of ``rig run``. A rig without a list (a rig of one's own) falls back to
the names themselves: every scalar figure, its unit read from its name's suffix
(:func:`unit_of`: ``_hz`` Hz, ``_mm`` mm, ``_m_s`` m/s, ...).
"""
from __future__ import annotations

import difflib
import fnmatch
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from models.parameters import ParameterError, plain_table


@dataclass(frozen=True)
class Measure:
    """One measured figure of an experiment.

    Attributes
    ----------
    name : str
        Its key in ``summary.json``'s ``measured`` (nested keys dotted; ``*``: any text).
    unit : str
        ``"-"`` for a ratio or fraction, ``""`` for a count, a flag or a text.
    meaning : str
        What it is, in a line.
    paper : str
        The paper's value where the experiment has one (as the paper gives it).
    shown : bool
        One of the few figures the end-of-run table shows.
    """

    name: str
    unit: str
    meaning: str
    paper: str = ""
    shown: bool = False

    def matches(self, key: str) -> bool:
        """Whether the flat key ``key`` is this measure (or one of its ``*`` family)."""
        return key == self.name or ("*" in self.name and fnmatch.fnmatchcase(key, self.name))


# suffix -> unit, longest first where one ends another ("_m_s" before "_s", "_per_s" before "_s")
_SUFFIXES = (("_rad_s", "rad/s"), ("_mm_s", "mm/s"), ("_m_s", "m/s"), ("_deg_s", "deg/s"), ("_n_m", "N/m"),
             ("_N_per_m", "N/m"), ("_N_per_s", "N/s"), ("_Ns_per_m", "N s/m"), ("_N_s_per_m", "N s/m"),
             ("_Nms_per_rad", "N m s/rad"), ("_Nm", "N m"), ("_per_s", "1/s"), ("_hz", "Hz"), ("_Hz", "Hz"),
             ("_mm", "mm"), ("_um", "µm"), ("_db", "dB"), ("_dB", "dB"), ("_kg", "kg"), ("_rad", "rad"),
             ("_deg", "deg"), ("_pct", "%"), ("_percent", "%"), ("_J", "J"), ("_N", "N"), ("_m", "m"),
             ("_s", "s"), ("fraction", "-"), ("_ratio", "-"))


def unit_of(name: str) -> str:
    """The unit a figure's name ends with (its last dotted part), "" where it names none.

    >>> [unit_of(n) for n in ("block_dominant_hz", "x_ptp_m", "v_rel_m_s", "stick_fraction", "n_sticks")]
    ['Hz', 'm', 'm/s', '-', '']
    """
    last = name.rsplit(".", 1)[-1]
    for suffix, unit in _SUFFIXES:
        if last.endswith(suffix):
            return unit
    return ""


def flat(measured: Mapping, prefix: str = "") -> dict:
    """``measured`` with nested mappings flattened into dotted keys, and lists of mappings by
    their index (``mechanisms.0.block_dominant_hz``); other lists are values.

    >>> flat({"a": {"b": 1.0}, "rows": [{"x": 2}], "f": [3.0, 4.0]})
    {'a.b': 1.0, 'rows.0.x': 2, 'f': [3.0, 4.0]}
    """
    out = {}
    for k, v in measured.items():
        if isinstance(v, Mapping):
            out.update(flat(v, f"{prefix}{k}."))
        elif isinstance(v, list) and v and all(isinstance(x, Mapping) for x in v):
            out.update(flat({str(i): x for i, x in enumerate(v)}, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def measure_list(experiment) -> list[Measure] | None:
    """The measures of ``experiment`` (a :class:`rig.study.Experiment`) from its rig's
    measures module, or None where the rig lists none."""
    from rig.rigs import registry

    entry = registry().get(experiment.rig)
    listed = getattr(entry.load("measures"), "MEASURES", None) if entry else None
    return list(listed[experiment.name]) if listed and experiment.name in listed else None


def measure_of(key: str, measures: Sequence[Measure] | None) -> Measure:
    """The listed measure of the flat key ``key``, else one made from its name (unit from the
    suffix, no meaning)."""
    for m in measures or ():
        if m.matches(key):
            return m
    return Measure(key, unit_of(key), "")


def check_measures(names: Sequence[str], experiment) -> None:
    """Refuse, before anything runs, a name that is none of ``experiment``'s measures (with the
    close ones); a rig without a list checks nothing here (its first run names them). Keys of
    the summary outside ``measured`` (``solve.wall_s``, ``duration_s``, ...) pass."""
    measures = measure_list(experiment)
    if measures is None:
        return
    for n in names:
        key = n.removeprefix("measured.")
        if n.startswith(("solve.", "duration_s", "wall_time_s")) or any(m.matches(key) for m in measures):
            continue
        close = difflib.get_close_matches(key, [m.name for m in measures], n=3, cutoff=0.6)
        hint = f" Did you mean {', '.join(close)}?" if close else ""
        raise ParameterError(f"unknown measure {n!r} of {experiment.name}.{hint} "
                             f"`rig show {experiment.name} --measures` lists them.")


def fmt(v, digits: int = 4) -> str:
    """A value for a table: numbers to ``digits`` significant digits, lists joined (at most
    six), None and NaN as n/a."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, float)):
        return f"{v:.{digits}g}"
    if isinstance(v, (list, tuple)):
        if not v:
            return "none"
        parts = [fmt(x, digits) for x in v[:6]]
        return ", ".join(parts) + (f", ... ({len(v)})" if len(v) > 6 else "")
    text = str(v)
    return text if len(text) <= 60 else text[:57] + "..."


def headline(summary: Mapping, experiment=None, limit: int = 10) -> list[tuple[str, str, str, str]]:
    """The rows (measure, value, unit, paper) of the figures that matter for ``summary``'s run:
    the measures marked ``shown`` in the experiment's list, in its order; without a list (or
    where none is found) the first ``limit`` scalar figures, units from their names."""
    return rows_of(summary.get("measured", {}), measure_list(experiment) if experiment is not None else None, limit)


def rows_of(measured: Mapping, measures: Sequence[Measure] | None, limit: int = 10) -> list[tuple[str, str, str, str]]:
    """:func:`headline`'s rows of the figures ``measured`` by the list ``measures``."""
    values = flat(measured)
    rows = []
    for m in [m for m in measures or () if m.shown]:
        keys = [k for k in values if measure_of(k, measures) is m]   # a key is its first match's
        rows += [(key, fmt(values[key]), m.unit, m.paper if i == 0 else "") for i, key in enumerate(keys)]
    if not rows:
        rows = [(k, fmt(v), measure_of(k, measures).unit, "") for k, v in values.items()
                if isinstance(v, (int, float)) and not isinstance(v, bool)][:limit]
    return rows


def markdown_table(measured: Mapping, measures: Sequence[Measure] | None, limit: int = 10) -> str:
    """The rows of :func:`rows_of` as a markdown table (measured | rig | paper), for a
    recording's summary panel; "" where nothing was measured."""
    rows = rows_of(measured, measures, limit)
    body = "\n".join(f"| {k} | {v}{f' {u}' if u not in ('', '-') else ''} | {p} |" for k, v, u, p in rows)
    return f"| measured | rig | paper |\n| --- | --- | --- |\n{body}" if rows else ""


def result_table(summary: Mapping, experiment=None) -> str:
    """The table a run ends with (:func:`headline`), the paper's column only where it has one."""
    rows = headline(summary, experiment)
    if not rows:
        return "(no measured figures)"
    if any(r[3] for r in rows):
        return plain_table(("measure", "rig", "unit", "paper"), rows, wrap=(0, 0, 0, 40))
    return plain_table(("measure", "rig", "unit"), [r[:3] for r in rows])


def measures_table(experiment) -> str:
    """``rig show NAME --measures``: every measure with unit, meaning and the paper's value."""
    measures = measure_list(experiment)
    if measures is None:
        return (f"the {experiment.rig} rig lists no measures (MEASURES in its measures module): the figures of "
                f"{experiment.name} are the keys of `measured` in a run's summary.json, their units read from "
                "their names")
    rows = [(("* " if m.shown else "  ") + m.name, m.unit or "", m.meaning, m.paper) for m in measures]
    return (plain_table(("measure", "unit", "meaning", "paper"), rows, wrap=(0, 0, 56, 28))
            + "\n\n* in the table at the end of `rig run`; `*` in a name stands for any text "
            "(nested figures are dotted: `rig sweep --measure a.b`)")


# --- what `rig run` prints -------------------------------------------------------------------

def _wrapped(text: str, indent: str = "    ", width: int = 100) -> str:
    import textwrap
    return textwrap.fill(text, width, initial_indent=indent, subsequent_indent=indent + "  ")


class RunReport:
    """What ``rig run`` prints. One experiment: its progress, its notes, the table of its
    figures (:func:`result_table`) and its folder. Several (``--all``): one line each (its
    first figure, the wall time, the folder), every distinct note once at the end, then a
    total; ``verbose`` prints each run's progress and notes as it goes, too.

    Results go to ``out`` (stdout), progress and notes to ``err`` (stderr)."""

    def __init__(self, count: int, verbose: bool = False, out=None, err=None):
        import sys
        import time

        from rig.study import StderrProgress
        self.count, self.verbose = count, verbose
        self.out, self.err = out or sys.stdout, err or sys.stderr
        self.single = count == 1
        self.notes: set[str] = set()
        self.done: list[str] = []
        self.t0 = time.perf_counter()
        self._progress = StderrProgress()

    def progress(self, fraction: float, message: str = "") -> None:
        """The progress of the running experiment: every run's with one experiment or ``verbose``;
        with several, only on a terminal (one line rewritten in place, erased when it is done)."""
        if self.single or self.verbose:
            self._progress(fraction, message)
        elif self.err.isatty():
            print(f"\r\033[K  [{100 * fraction:5.1f}%] {message}"[:120], end="", file=self.err, flush=True)

    def started(self, index: int, experiment) -> None:
        """Before experiment number ``index`` (from 1) runs."""
        self.index = index
        if self.single or self.verbose:
            where = "" if self.single else f"[{index}/{self.count}] "
            print(f"{where}{experiment.name}: {experiment.title}", file=self.err, flush=True)

    def finished(self, experiment, outcome) -> None:
        """After an experiment wrote its folder (``outcome``: :class:`rig.experiments.Outcome`)."""
        summary, wall = outcome.summary, outcome.summary.get("wall_time_s", 0.0)
        self.done.append(experiment.name)
        notes = summary.get("notes", [])
        if self.single or self.verbose:
            for note in notes:
                print(_wrapped(f"note: {note}"), file=self.err)
        self.notes.update(notes)
        if self.single:
            print(f"\n{result_table(summary, experiment)}\n", file=self.out)
            print(f"wrote {outcome.folder}/ in {wall:.1f} s", file=self.out, flush=True)
            return
        if self.err.isatty() and not self.verbose:
            print("\r\033[K", end="", file=self.err, flush=True)
        rows = headline(summary, experiment, limit=1)
        first = "(no measured figures)"
        if rows:
            key, value, unit, _ = rows[0]
            first = f"{key} = {value}" + (f" {unit}" if unit not in ("", "-") else "")
        first = first if len(first) <= 44 else first[:41] + "..."
        n = len(str(self.count))
        print(f"[{self.index:>{n}}/{self.count}] {experiment.name:<26} {first:<44} {wall:6.1f} s  {outcome.folder}/",
              file=self.out, flush=True)

    def close(self, interrupted: bool = False) -> None:
        """The total (several experiments), with how many distinct notes the runs left."""
        import time
        if self.single:
            return
        wall = time.perf_counter() - self.t0
        what = f"{len(self.done)} of {self.count} experiments" if interrupted else f"{len(self.done)} experiments"
        notes = "" if not self.notes or self.verbose else (
            f"; {len(self.notes)} distinct notes, in each folder's summary.json (--verbose prints them)")
        print(f"{what} in {_clock(wall)}{notes}", file=self.out, flush=True)


def _clock(seconds: float) -> str:
    """``42.0 s``, ``3 min 12 s``."""
    return f"{seconds:.1f} s" if seconds < 60 else f"{int(seconds // 60)} min {seconds % 60:.0f} s"
