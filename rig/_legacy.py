"""TRANSITIONAL (deleted once every rig returns results): the old experiment interface, in
which an experiment writes its files into ``request.folder`` and returns its summary.

``adapt(module, ...)`` wraps the experiments such modules register into the new
:class:`rig.study.Experiment`, whose result saves by calling the old function.
"""
from __future__ import annotations

import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

from models.parameters import ParameterError, ParameterSet

# Modules that define experiments, imported on demand (each calls ``register``).


def progress_to_stderr(fraction: float, message: str = "") -> None:
    """Default progress report: one line per call on stderr."""
    print(f"  [{100 * fraction:5.1f}%] {message}", file=sys.stderr, flush=True)


@dataclass
class RunRequest:
    """What a run is asked to do.

    Attributes
    ----------
    settings : mapping of str to str or float
        Parameter changes (``--set NAME=VALUE``), validated by the experiment's parameter set.
    duration : float or None
        Simulated time in s; None takes the experiment's default.
    folder : Path
        Where to write the output files.
    progress : callable(fraction, message)
        Progress report.
    quick : bool
        Reduced resolution (for smoke tests); experiments say in their summary if used.
    """

    settings: Mapping[str, object]
    duration: float | None
    folder: Path
    progress: Callable[[float, str], None] = progress_to_stderr
    quick: bool = False


@dataclass(frozen=True)
class Experiment:
    """A runnable experiment.

    Attributes
    ----------
    name : str
        Command-line name (``case1``, ``shaft-stability-map``, ...).
    title : str
        One line: what it reproduces (paper, figure).
    group : str
        Which rig (``lab-stand``, ``stern-bearing``, ``lugre``).
    run : callable(RunRequest) -> dict
        Writes the files, returns the summary.
    parameters : callable() -> ParameterSet or None
        The default parameter set (for ``--set`` checks and ``rig show``).
    default_duration : float or None
        Simulated seconds when the user gives none (None: not a time simulation).
    outputs : tuple of str
        The files the run writes.
    """

    name: str
    title: str
    group: str
    run: Callable[[RunRequest], dict]
    parameters: Callable[[], ParameterSet] | None = None
    default_duration: float | None = None
    outputs: tuple[str, ...] = field(default_factory=tuple)


_REGISTRY: dict[str, Experiment] = {}


def register(exp: Experiment) -> Experiment:
    """Add ``exp`` to the registry (names must be unique)."""
    if exp.name in _REGISTRY and _REGISTRY[exp.name] is not exp:
        raise ValueError(f"experiment {exp.name!r} registered twice")
    _REGISTRY[exp.name] = exp
    return exp


def check_duration(duration: float | None, name: str = "duration", high: float = 3600.0) -> None:
    """Raise a clear error unless ``duration`` is None or in (0, high] s."""
    if duration is None:
        return
    try:
        d = float(duration)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number of seconds in (0, {high:g}], got {duration!r}") from None
    if not (0.0 < d <= high):
        raise ParameterError(f"{name} = {duration!r} s is outside the allowed range (0, {high:g}] s")


class _LegacyResult:
    """A result that runs the old experiment function when it is saved."""

    def __init__(self, exp: Experiment, req):
        self.exp, self.req, self._summary = exp, req, {}
        self.title = exp.title

    def save(self, folder) -> dict:
        r = self.req
        settings = {**r.params.differences(self.exp.parameters()), **r.options.changed()} \
            if self.exp.parameters else {}
        old = RunRequest(settings=settings, duration=r.duration, folder=Path(folder), progress=r.progress,
                         quick=r.quick)
        self._summary = dict(self.exp.run(old))
        return self._summary

    def summary(self) -> dict:
        return self._summary


def adapt(*modules) -> list:
    """The new-style experiments of the old ones that ``modules`` register."""
    from models.parameters import ParameterSet
    from rig import study
    names = {m.__name__ for m in modules}
    out = []
    for e in _REGISTRY.values():
        if e.run.__module__ not in names:
            continue
        params = e.parameters or (lambda: ParameterSet("none", []))
        out.append(study.Experiment(e.name, e.title, e.group, lambda req, e=e: _LegacyResult(e, req), params,
                                    default_duration=e.default_duration))
    return out
