"""What an experiment is, what it is asked, and what a study gives back.

An :class:`Experiment` is a Table 2 case or a study of one of the papers: a name, a title,
its rig, its default parameters and options, and a function ``run(request) -> result``. The
result is a :class:`rig.run.Run` (one simulation) or a :class:`StudyResult` (many runs, maps,
curves); both have ``summary()``, ``plot()``, ``to_rerun(path)`` and ``save(folder)``.
The experiment computes; the runner (:func:`rig.experiments.run_experiment`) writes.
"""
from __future__ import annotations

import os
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

from models.options import Options
from models.parameter_files import read_parameter_file
from models.parameters import ParameterError, ParameterSet


class StderrProgress:
    """Progress on stderr: one line rewritten in place on a terminal, else a line per tenth."""

    def __init__(self):
        self._last = -1.0

    def __call__(self, fraction: float, message: str = "") -> None:
        line = f"  [{100 * fraction:5.1f}%] {message}"
        if sys.stderr.isatty():
            end = "\n" if fraction >= 1.0 else ""
            print(f"\r\033[K{line}", end=end, file=sys.stderr, flush=True)
        elif fraction >= 1.0 or abs(fraction - self._last) >= 0.1:
            print(line, file=sys.stderr, flush=True)
            self._last = fraction


def progress_to_stderr(fraction: float, message: str = "") -> None:
    """Default progress report (see :class:`StderrProgress`)."""
    _STDERR_PROGRESS(fraction, message)


_STDERR_PROGRESS = StderrProgress()


@dataclass
class RunRequest:
    """What a run is asked to do.

    Attributes
    ----------
    params : ParameterSet
        The experiment's parameters, already validated (defaults, ``--params FILE``, ``--set``).
    options : Options
        Its categorical choices, validated.
    duration : float or None
        Simulated time in s; None takes the experiment's default.
    quick : bool
        Reduced resolution (smoke tests): the result says so in its title and summary.
    progress : callable(fraction, message)
        Progress report.
    cache : Path or None
        A folder that outlives the run, for checkpoints of long sweeps (resumed by the same
        command after an interruption); None: keep nothing between runs.
    stream : callable or None
        The live hook of a viewer (:class:`rig.viewer.LiveStream`): an experiment that runs
        one simulation passes it to the rig's ``simulate(..., stream=)``; None: no viewer.
    friction : str, law or None
        A friction law of one's own (``--friction FILE.py:NAME``, ``FILE.csv``, a fit; or a law
        from Python), passed to the rig's ``simulate(..., friction=)`` by an experiment that
        takes one (:attr:`Experiment.takes_friction`); None: the option ``friction``.
    """

    params: ParameterSet
    options: Options
    duration: float | None = None
    quick: bool = False
    progress: Callable[[float, str], None] = progress_to_stderr
    cache: Path | None = None
    stream: Callable | None = None
    friction: object = None

    def duration_or(self, default: float, quick: float | None = None) -> float:
        """The asked duration, else ``quick`` (with ``--quick``), else ``default`` (s)."""
        if self.duration is not None:
            return float(self.duration)
        return float(quick) if self.quick and quick is not None else float(default)


class Result(Protocol):
    """What an experiment returns: a :class:`rig.run.Run` or a :class:`StudyResult`."""

    title: str

    def summary(self) -> dict: ...

    def save(self, folder: str | os.PathLike) -> dict: ...

    def to_rerun(self, path: str | os.PathLike) -> Path: ...

    def plot(self): ...


def no_options(name: str = "") -> Options:
    """The empty option set of an experiment that has no categorical choices."""
    return Options(name)


@dataclass(frozen=True)
class Experiment:
    """A runnable experiment.

    Attributes
    ----------
    name : str
        Command-line name (``case1``, ``shaft-stability-map``, ...).
    title : str
        One line: what it reproduces (paper, figure).
    rig : str
        Which rig (``lab-stand``, ``stern-bearing``, ``lugre``: :func:`rig.rigs.registry`).
    run : callable(RunRequest) -> Run or StudyResult
    parameters : callable() -> ParameterSet
        The default parameter set (for ``--set`` checks and ``rig show``).
    options : callable() -> Options
        The default options.
    default_duration : float or None
        Simulated seconds when the user gives none (None: ``--duration`` is refused).
    min_duration : float
        The shortest ``--duration`` (s) its measures can be taken on; a shorter one is
        refused before anything runs, with ``min_duration_why``.
    min_sample_rate : float
        The lowest ``sample_rate`` (Hz) its measures can be taken at (the top of the band its
        frequencies are read in, times two); a lower one is refused before anything runs,
        with ``min_sample_rate_why``. Measures beyond a rate the run has are reported as not
        available (``measured["not_available"]``), with why.
    wall_s : float
        Typical wall time of a full (not ``--quick``) run on 2 cores, s: ``rig list`` marks
        experiments of more than :data:`LONG_S` as long.
    fixed : callable(ParameterSet, Options) -> dict, optional
        What makes the experiment what its title says (a Table 2 case: the forcing on or off,
        the belt constant or swept), from its parameters and options: a parameter file that
        changes it is refused (:meth:`setup`).
    takes_friction : bool
        It passes a friction law of one's own (``--friction``, :attr:`RunRequest.friction`) to
        its runs; the others refuse one.
    single_run : bool
        Its result is one :class:`rig.run.Run` (not a study): ``rig run`` has its figure and
        recording drawn by a helper that loads its libraries during the solve (:mod:`rig.drawer`).
    """

    name: str
    title: str
    rig: str
    run: Callable[[RunRequest], Result]
    parameters: Callable[[], ParameterSet]
    options: Callable[[], Options] = no_options
    default_duration: float | None = None
    wall_s: float = 1.0
    min_duration: float = 0.0
    min_duration_why: str = ""
    min_sample_rate: float = 0.0
    min_sample_rate_why: str = ""
    fixed: Callable[[ParameterSet, Options], dict] | None = None
    takes_friction: bool = False
    single_run: bool = False

    @property
    def long(self) -> bool:
        """More than :data:`LONG_S` of wall time at full resolution."""
        return self.wall_s > LONG_S

    def setup(self, settings: Mapping[str, object] | None = None, params_file: str | os.PathLike | None = None,
              duration: float | None = None, force: bool = False, friction=None) -> Setup:
        """The validated set-up of a run of this experiment, checked before any work.

        Parameters
        ----------
        settings : mapping
            ``--set`` items (parameter or option name to value); they win over the file.
        params_file : path, optional
            A parameter file (``rig show --save``, ``rig calibrate``), applied first. A file
            written for another experiment, or one that changes what this experiment fixes
            (:attr:`fixed`), is refused unless ``force``.
        duration : float, optional
            Simulated seconds; refused for an experiment that is not a time simulation.
        force : bool
            Apply such a file anyway; the set-up says so (:attr:`Setup.forced`, in the title).
        friction : str or law, optional
            A friction law of one's own (``FILE.py:NAME``, ``FILE.csv``, a ``rig fit`` result, or
            a law from Python), for an experiment that takes one; the option ``friction``
            becomes ``user``. A law given, or chosen by the option, is loaded, fitted to the rig
            and probed here (the rig builder's ``contact_of``), so that a bad one is refused
            before any work.
        """
        check_duration(duration, "--duration", minimum=self.min_duration, why=self.min_duration_why)
        if duration is not None and self.default_duration is None:
            raise ParameterError(f"{self.name} is not a time simulation: --duration does not apply "
                                 "(its resolution is set by its parameters, see `rig show "
                                 f"{self.name}`)")
        params, options = self.parameters(), self.options()
        forced = ""
        if params_file is not None:
            pf = read_parameter_file(params_file)
            params, options = pf.apply(params, options)
            forced = self._foreign(pf, str(params_file), params, options, force)
        p_changes, o_changes = split_settings(settings or {}, params, options)
        params, options = params.updated(p_changes), options.updated(o_changes)
        if friction is not None:
            if not self.takes_friction or "friction" not in options:
                raise ParameterError(f"{self.name} runs its own friction laws: --friction applies to the experiments "
                                     "of one run (case1-case8, shaft-run, lugre-run)")
            if options["friction"] not in ("user", options.option("friction").default):
                raise ParameterError(f"friction is given twice (--set friction={options['friction']} and "
                                     "--friction); keep one")
            options = options.updated(friction="user")
        if self.takes_friction and (friction is not None or "friction" in options.changed()):
            from rig.rigs import get
            builder = get(self.rig).load("builder")   # the law loaded, fitted to the rig, probed: before any work
            builder.contact_of(params, options, friction)
        setup = Setup(self, params, options, duration, forced, friction)
        self._check_sampling(setup.params, duration or self.default_duration)
        return setup

    def _check_sampling(self, params: ParameterSet, duration: float | None) -> None:
        """The sample rate its measures need, and a run size within :mod:`rig.limits`."""
        if "sample_rate" not in params:
            return
        from rig.limits import aka, check_run_size

        rate = params["sample_rate"]
        if rate < self.min_sample_rate:
            raise ParameterError(f"parameter 'sample_rate' = {rate:g} Hz{aka('sample_rate')} is too low: its "
                                 f"measures need at least {self.min_sample_rate:g} Hz ({self.min_sample_rate_why})")
        if duration:
            check_run_size(rate, float(duration))

    def _foreign(self, pf, given: str, params: ParameterSet, options: Options, force: bool) -> str:
        """What the parameter file ``pf`` (named ``given``) does that does not belong to this
        experiment: written for another, or changing what it fixes. Refused unless ``force``;
        then the text the title carries ("" where the file belongs)."""
        other = pf.experiment if pf.experiment and pf.experiment != self.name else ""
        changed = []
        if self.fixed is not None:
            mine, theirs = self.fixed(self.parameters(), self.options()), self.fixed(params, options)
            changed = [f"{k} {theirs[k]} ({self.name}: {mine[k]})" for k in mine if theirs.get(k) != mine[k]]
        if not other and not changed:
            return ""
        if force:
            return f"--params {given}{f' of {other}' if other else ''}, forced" + (
                f": {', '.join(changed)}" if changed else "")
        what = " and ".join(([f"was written for {other}"] if other else []) + (
            ["sets " + ", ".join(changed)] if changed else []))
        instead = f"run `rig run {other} --params {given}`, or " if other else ""
        raise ParameterError(f"the parameter file {given} {what}: {instead}add --force to apply it to {self.name} "
                             "anyway (the title then says so)")


@dataclass(frozen=True)
class Setup:
    """An experiment with its validated parameters, options and duration (:meth:`Experiment.setup`)."""

    experiment: Experiment
    params: ParameterSet
    options: Options
    duration: float | None
    forced: str = ""   # a parameter file of another experiment applied with force=True: what it did
    friction: object = None   # a law of one's own (--friction): the text or the law

    def changes(self) -> dict:
        """What differs from the experiment's defaults (parameters, then options)."""
        return {**self.params.differences(self.experiment.parameters()), **self.options.changed()}


#: Wall time (s) above which an experiment is long: ``rig run --all`` skips it unless asked.
LONG_S = 120.0


def check_duration(duration: float | None, name: str = "duration", high: float = 3600.0,
                   minimum: float = 0.0, why: str = "") -> None:
    """Raise a clear error unless ``duration`` is None or in (0, high] s and at least
    ``minimum`` s (``why``: what needs that long, for the message)."""
    if duration is None:
        return
    try:
        d = float(duration)
    except (TypeError, ValueError, OverflowError):
        raise ParameterError(f"{name} must be a number of seconds in (0, {high:g}], got {duration!r}") from None
    if not (0.0 < d <= high):
        raise ParameterError(f"{name} = {duration!r} s is outside the allowed range (0, {high:g}] s")
    if d < minimum:
        raise ParameterError(f"{name} = {d:g} s is too short: at least {minimum:g} s"
                             + (f" ({why})" if why else ""))


@dataclass
class StudyResult:
    """What a study gives back: measured figures, tables, figures and a recording.

    Attributes
    ----------
    name, title : str
        The experiment and what it reproduces.
    params : ParameterSet
    options : Options
    measured : dict
        JSON-ready figures (the paper's value beside the rig's where the paper gives one).
    tables : dict of str to mapping of column to array
        Written as ``<key>.parquet``.
    figures : dict of str to callable() -> Figure
        Drawn on demand; written as ``<key>.png``.
    record : callable(rec) or None
        Logs the study into a Rerun recording stream (``run.rrd``).
    blueprint : callable() -> rerun blueprint, or None
        The layout the recording opens in.
    runs : dict of str to Run
        Single runs of the study worth keeping whole (written as ``<key>/``).
    notes : list of str
    """

    name: str
    title: str
    params: ParameterSet
    options: Options
    measured: dict = field(default_factory=dict)
    tables: dict = field(default_factory=dict)
    figures: dict = field(default_factory=dict)
    record: Callable | None = None
    blueprint: Callable | None = None
    runs: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)

    def summary(self) -> dict:
        """The JSON summary: title, measured figures, notes, options, parameters with sources."""
        return {"experiment": self.name, "title": self.title, "measured": self.measured,
                "notes": self.notes, "parameter_set": self.params.name,
                "options": self.options.records(), "parameters": self.params.records()}

    def plot(self, name: str | None = None):
        """The figure ``name`` (default: the first) as a matplotlib ``Figure``."""
        if not self.figures:
            raise ParameterError(f"{self.name} draws no figure")
        key = name or next(iter(self.figures))
        if key not in self.figures:
            raise ParameterError(f"{self.name} has no figure {key!r}; it has: {', '.join(self.figures)}")
        return self.figures[key]()

    def to_rerun(self, path: str | os.PathLike) -> Path:
        """Write the study's Rerun recording to ``path``."""
        from rig import recording
        path = Path(path)
        rec = recording.open_recording(path, self.blueprint() if self.blueprint else None)
        try:
            if self.record:
                self.record(rec)
            recording.log_markdown(rec, "/parameters", self.params.to_markdown())
        finally:
            recording.close_recording(rec)
        return path

    def save(self, folder: str | os.PathLike) -> dict:
        """Write tables, figures, the recording and ``summary.json`` into ``folder``; return
        the summary."""
        from rig.output import save_figure, write_json, write_table
        folder = Path(folder)
        for key, columns in self.tables.items():
            write_table(folder / f"{key}.parquet", columns)
        for key, draw in self.figures.items():
            save_figure(draw(), folder / f"{key}.png")
        if self.record is not None:
            self.to_rerun(folder / "run.rrd")
        for key, run in self.runs.items():
            (folder / key).mkdir()
            run.save(folder / key)
        summary = self.summary()
        write_json(folder / "summary.json", summary)
        return summary


def split_settings(settings: Mapping[str, object], params: ParameterSet,
                   options: Options) -> tuple[dict, dict]:
    """``--set`` items split into parameter changes and option changes; an unknown name fails
    with the parameters and options it could have meant."""
    p_changes, o_changes = {}, {}
    for k, v in settings.items():
        if k in options:
            o_changes[k] = v
        elif params.knows(k):
            p_changes[k] = v
        else:
            try:
                params.parameter(k)
            except ParameterError as e:
                extra = f"; options: {', '.join(options)}" if len(options) else ""
                raise ParameterError(f"{e}{extra}") from None
    return p_changes, o_changes
