"""The registry of experiments (an explicit list, rig by rig) and the runner.

``rig list`` names :func:`all_experiments`; ``rig run NAME`` takes the experiment's set-up
(:meth:`rig.study.Experiment.setup`: defaults, then ``--params FILE``, then ``--set``) and calls
:func:`run_experiment`, which runs the experiment and writes its result into a folder of its own
(``runs/<name>/<time>[-quick][-changes]/``, with ``runs/<name>/latest`` pointing to it).
"""
from __future__ import annotations

import difflib
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from models.parameters import ParameterError
from rig.output import check_target, code_fingerprint, run_folder, run_folder_name, write_json
from rig.rigs import registry
from rig.study import Experiment, RunRequest, Setup, progress_to_stderr


def by_rig() -> dict[str, list[Experiment]]:
    """Every experiment, by rig (:func:`rig.rigs.registry`), in the order ``rig list`` shows them."""
    return {name: entry.experiment_list() for name, entry in registry().items()}


def all_experiments() -> dict[str, Experiment]:
    """Every experiment by name, rig by rig, in the order ``rig list`` shows them."""
    return {e.name: e for group in by_rig().values() for e in group}


def get(name: str) -> Experiment:
    """The experiment called ``name``; a clear error lists the close names."""
    exps = all_experiments()
    if name not in exps:
        close = difflib.get_close_matches(name, list(exps), n=3)
        hint = f" Did you mean {', '.join(close)}?" if close else ""
        raise ParameterError(f"unknown experiment {name!r}.{hint} `rig list` names them all.")
    return exps[name]


@dataclass(frozen=True)
class Outcome:
    """A finished run: where it was written and its summary."""

    folder: Path
    summary: dict
    result: object


def title_with_changes(title: str, changes: Mapping, quick: bool, forced: str = "") -> str:
    """``title`` followed by what was changed, e.g. ``... [quick; k1=400]`` (a parameter file
    applied with force first: ``[--params c3.toml of case3, forced: ...; omega_un=0]``)."""
    parts = ([forced] if forced else []) + (["quick"] if quick else []) + [
        f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in changes.items()]
    return f"{title} [{'; '.join(parts)}]" if parts else title


def run_experiment(setup: Setup, out: str | Path = "runs", quick: bool = False,
                   progress=progress_to_stderr, viewer=None, draw_aside: bool = False) -> Outcome:
    """Run an experiment's set-up (:meth:`rig.study.Experiment.setup`) into a new folder
    ``out/<name>/<time>[-quick][-changes]/``.

    The folder appears complete or not at all; no earlier run is replaced;
    ``out/<name>/latest`` points to the new one. Returns where it went and the summary
    (also in its ``summary.json``). ``viewer``: a :class:`rig.viewer.Session` (or a mode,
    ``"live"``, ``"serve"``) that watches the run and then shows its recording.
    ``draw_aside``: the figure and recording of an experiment of one run
    (:attr:`rig.study.Experiment.single_run`) are drawn by a helper process that loads its
    libraries during the solve (:mod:`rig.drawer`; ``rig run`` does, where
    :func:`rig.drawer.worth_it`): the same files, sooner.
    """
    from rig import drawer as drawers
    from rig import viewer as viewers
    from rig.run import Run

    exp, changes = setup.experiment, setup.changes()
    parent = check_target(Path(out) / exp.name)  # before any work
    session = viewers.session(viewer)
    stream = session.stream(exp.rig) if session else None
    req = RunRequest(setup.params, setup.options, setup.duration, quick, progress, parent / ".cache", stream,
                     setup.friction)
    t0 = time.perf_counter()
    aside = draw_aside and exp.single_run and session is None and drawers.worth_it()
    drawer = drawers.Drawer(exp.rig) if aside else None
    try:
        with run_folder(parent, run_folder_name(changes, quick)) as folder:
            result = exp.run(req)
            result.title = title_with_changes(exp.title, changes, quick, setup.forced)
            summary = dict(result.save(folder.stage, drawer) if isinstance(result, Run) else result.save(folder.stage))
            _finish_summary(summary, setup, changes, result.title, quick, t0)
            write_json(folder.stage / "summary.json", summary)
    finally:
        if drawer:
            drawer.close()
    summary["folder"] = str(folder.path)
    if session:
        session.show(folder.path / "run.rrd", stream)
    return Outcome(folder.path, summary, result)


def _finish_summary(summary: dict, setup: Setup, changes: dict, title: str, quick: bool, t0: float) -> None:
    """What the runner adds to a result's summary: the experiment, what was changed, the time."""
    summary.update(experiment=setup.experiment.name, title=title, quick=quick, changed=changes,
                   wall_time_s=time.perf_counter() - t0, code=code_fingerprint()[:12])
    if setup.forced:
        summary["forced"] = setup.forced
    if setup.friction is not None:   # which law `friction = user` was, to rerun the run
        summary["friction_law"] = (str(setup.friction) if isinstance(setup.friction, (str, Path))
                                   else type(setup.friction).__name__)


def run(experiment: str | Experiment, settings: Mapping[str, object] | None = None, *,
        params_file: str | Path | None = None, duration: float | None = None,
        out: str | Path = "runs", quick: bool = False, progress=progress_to_stderr,
        viewer=None, force: bool = False, friction=None, draw_aside: bool = False) -> Outcome:
    """Prepare and run an experiment by name (as ``rig run``); see :func:`run_experiment`
    (``viewer``: ``"live"``, ``"serve"`` or a :class:`rig.viewer.Session`; ``force``: apply a
    parameter file of another experiment, :meth:`rig.study.Experiment.setup`; ``friction``: a
    law of one's own, as ``--friction``; ``draw_aside``: the drawing helper, as ``rig run``
    and the scenario scripts use it).

    >>> import tempfile
    >>> outcome = run("case3", {"k1": 400}, duration=0.5, out=tempfile.mkdtemp(), progress=None)
    >>> outcome.folder.name.endswith("-k1=400"), outcome.summary["changed"]
    (True, {'k1': 400.0})
    """
    exp = get(experiment) if isinstance(experiment, str) else experiment
    return run_experiment(exp.setup(settings, params_file, duration, force, friction), out, quick,
                          progress or (lambda f, m: None), viewer, draw_aside)
