"""The registry of experiments that ``rig list`` names and ``rig run NAME`` runs.

An experiment is a lab-stand case of Table 2, or a study of one of the other papers. Each
rig module registers its experiments with :func:`register`; :func:`all_experiments` imports
the modules listed in ``_MODULES`` so that the registry is complete.

An experiment's ``run`` receives a :class:`RunRequest` and writes its files into
``request.folder`` (a staging folder that the caller renames atomically when the run
succeeds); it returns the summary dict that goes to ``summary.json``.
"""
from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

from models.parameters import ParameterError, ParameterSet

# Modules that define experiments, imported on demand (each calls ``register``).
_MODULES = ["rig.lab_stand.cases", "rig.lab_stand.bifurcation", "rig.stern_bearing.studies", "rig.lugre.studies"]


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


def all_experiments() -> dict[str, Experiment]:
    """Every registered experiment, by name, in registration order."""
    for mod in _MODULES:
        importlib.import_module(mod)
    return dict(_REGISTRY)


def get(name: str) -> Experiment:
    """The experiment called ``name``; a clear error lists the known names."""
    exps = all_experiments()
    if name not in exps:
        import difflib
        close = difflib.get_close_matches(name, list(exps), n=3)
        hint = f" Did you mean {', '.join(close)}?" if close else ""
        raise ParameterError(f"unknown experiment {name!r}.{hint} `rig list` names them all.")
    return exps[name]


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
