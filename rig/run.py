"""The one run object of every rig: what a simulation gives back.

A :class:`Run` holds the time grid, the signals (names carry their unit: ``block_x_m``,
``normal_force_N``), the parameters with their sources, the options, the cost of the solve
and the measured figures. It draws itself (``run.plot()``), writes its four files
(``run.save(folder)``: ``signals.parquet``, ``figure.png``, ``run.rrd``, ``summary.json``),
records itself for Rerun (``run.to_rerun(path)``) and reads itself back
(``Run.load(folder)``). The cost of a solve (:class:`SolveStats`) and the errors of a run that
started but could not finish (:class:`RunFailed`) are here too, without Exudyn, so that what
reads runs or reports failures (the command line) does not load the engine.

How a run is drawn and recorded depends on its rig: each rig has a *view* module with
``figure(run) -> matplotlib Figure``, ``blueprint(run) -> rerun Blueprint`` and
``record(run, rec)`` (logs the run into a recording stream), found through the registry
(:func:`rig.rigs.views`); a rig without one (or without one of the three) falls back to
stacked time histories and plain series.
"""
from __future__ import annotations

import json
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from models.options import Options
from models.parameters import Parameter, ParameterError, ParameterSet

RUN_FILES = ("signals.parquet", "figure.png", "run.rrd", "summary.json")


class RunFailed(RuntimeError):
    """A run that started could not finish right; the message says when, where and why
    (``rig`` exits with 3)."""


class RunDiverged(RunFailed):
    """A run left its physical bounds or went non-finite; the message says when, where and
    the likely cause."""


class SolverFailed(RunFailed):
    """Exudyn's solver gave up (its own error message is quoted), or its output is not what
    was asked for."""


@dataclass(frozen=True)
class SolveStats:
    """Cost of one solve: wall time (s), steps, simulated time (s)."""

    wall_s: float
    steps: int
    simulated_s: float

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall-clock second."""
        return self.simulated_s / self.wall_s if self.wall_s > 0 else float("inf")


@dataclass
class Run:
    """One simulation of a rig.

    Attributes
    ----------
    rig : str
        ``"lab-stand"``, ``"stern-bearing"`` or ``"lugre"``.
    time_s : ndarray
        Uniform sample times, s.
    signals : dict of str to ndarray
        Sampled signals on ``time_s``; each name ends with its unit (``_m``, ``_m_s``, ``_N``).
    params : ParameterSet
        The parameters, each with its unit, range and source.
    options : Options
        The categorical choices (drive, solver, model variant, ...).
    stats : SolveStats
        Wall time, steps and simulated time of the solve.
    title : str
        One line: what was run (and what was changed).
    measured : dict
        The figures measured on the run (filled by the experiment that ran it).
    context : dict
        JSON-ready facts the views need (which signal a case observes, an equilibrium, ...).
    notes : list of str
        What the reader should know (chosen values, warnings).
    """

    rig: str
    time_s: np.ndarray
    signals: dict
    params: ParameterSet
    options: Options
    stats: SolveStats
    title: str = ""
    measured: dict = field(default_factory=dict)
    context: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)

    def __post_init__(self):
        n = len(self.time_s)
        for name, y in self.signals.items():
            if np.shape(y) != (n,):
                raise ValueError(f"signal {name!r} has shape {np.shape(y)}, time has ({n},)")

    def __getitem__(self, name: str) -> np.ndarray:
        """A signal by name, or the time grid as ``"time_s"`` (the Parquet file's first column)."""
        if name == "time_s":
            return self.time_s
        try:
            return self.signals[name]
        except KeyError:
            raise KeyError(f"no signal {name!r}; this run has: time_s, {', '.join(self.signals)}") from None

    def to_pandas(self):
        """The signals as a pandas ``DataFrame``: the column ``time_s`` (s), then one column per
        signal (names end with their unit), as in ``signals.parquet``; the title, parameters,
        options and measured figures in ``DataFrame.attrs``."""
        import pandas as pd

        df = pd.DataFrame({"time_s": self.time_s, **self.signals})
        df.attrs.update(rig=self.rig, title=self.title, parameters=self.params.as_dict(),
                        options=self.options.as_dict(), measured=self.measured)
        return df

    def __repr__(self) -> str:
        return (f"Run({self.rig!r}, {self.title!r}: {len(self.time_s)} samples to "
                f"{self.time_s[-1] if len(self.time_s) else 0:g} s, signals {', '.join(self.signals)})")

    @property
    def duration_s(self) -> float:
        """Simulated time, s."""
        return float(self.time_s[-1] - self.time_s[0]) if len(self.time_s) else 0.0

    def window(self, t_start: float, t_end: float | None = None) -> "Run":
        """The part of the run with ``t_start <= t <= t_end`` (s), as a new run."""
        t = self.time_s
        keep = (t >= t_start) & (t <= (t[-1] if t_end is None else t_end))
        if not keep.any():
            raise ParameterError(f"window [{t_start:g}, {t_end}] s holds no sample of a run of "
                                 f"{t[0]:g}-{t[-1]:g} s")
        return Run(self.rig, t[keep], {k: v[keep] for k, v in self.signals.items()}, self.params,
                   self.options, self.stats, self.title, dict(self.measured), dict(self.context),
                   list(self.notes))

    def _view(self, name: str):
        """The rig's view function ``name`` (``figure``, ``blueprint``, ``record``), or None."""
        from rig.rigs import views
        return getattr(views(self.rig), name, None)

    def plot(self):
        """The rig's figure of this run (a matplotlib ``Figure``)."""
        figure = self._view("figure")
        return figure(self) if figure else time_histories(self)

    def to_rerun(self, path: str | os.PathLike) -> Path:
        """Write the Rerun recording of this run to ``path`` (``.rrd``)."""
        from rig import recording
        blueprint, record = self._view("blueprint"), self._view("record")
        path = Path(path)
        rec = recording.open_recording(path, blueprint(self) if blueprint else None)
        try:
            (record or recording.log_run_signals)(self, rec)
        finally:
            recording.close_recording(rec)
        return path

    def summary(self) -> dict:
        """The JSON summary: title, measured figures, solve cost, options, parameters with sources."""
        s = self.stats
        return {"rig": self.rig, "title": self.title, "duration_s": self.duration_s,
                "measured": self.measured, "context": self.context, "notes": self.notes,
                "solve": {"wall_s": s.wall_s, "steps": s.steps, "simulated_s": s.simulated_s,
                          "real_time_factor": s.real_time_factor},
                "parameter_set": self.params.name, "options": self.options.records(),
                "parameters": self.params.records(),
                **({"parameter_note": self.params.note} if self.params.note else {})}

    def save(self, folder: str | os.PathLike, drawer=None) -> dict:
        """Write ``signals.parquet``, ``summary.json``, ``figure.png`` and ``run.rrd`` into
        ``folder`` (which must exist); return the summary. ``drawer``: a
        :class:`rig.drawer.Drawer` that draws the last two from the first two (where it cannot,
        they are drawn here)."""
        from rig.drawer import PARTS
        from rig.output import save_figure, write_json, write_signals_parquet
        folder = Path(folder)
        write_signals_parquet(folder / "signals.parquet", self.time_s, self.signals)
        summary = self.summary()
        write_json(folder / "summary.json", summary)
        if drawer is not None and sum(np.asarray(y).nbytes for y in self.signals.values()) > DRAW_ASIDE_MAX_BYTES:
            drawer.close()   # the helper would hold a second copy of a long run's signals
            drawer = None
        left = list(PARTS) if drawer is None else drawer.draw(folder)
        for part in left:
            if drawer is not None:
                print(f"the {part} helper failed ({drawer.failures[part]}); drawing it here", file=sys.stderr)
            if part == "figure":
                save_figure(self.plot(), folder / PARTS[part])
            else:
                self.to_rerun(folder / PARTS[part])
        return summary

    @classmethod
    def load(cls, folder: str | os.PathLike) -> "Run":
        """A run read back from a folder written by :meth:`save`; a folder that is not one, or
        whose ``summary.json`` or ``signals.parquet`` is damaged, raises :class:`ParameterError`
        naming the folder and the file (both read by :func:`models.input_files.read_input`)."""
        from models.input_files import read_input

        folder = Path(folder)
        if not folder.is_dir():
            state = "does not exist" if not folder.exists() else "is a file"
            raise ParameterError(f"{folder} {state}, not a run folder")
        for name in ("summary.json", "signals.parquet"):
            if not (folder / name).exists():
                raise ParameterError(f"{folder} is not a run folder: {name} is missing")
        s = read_input(folder / "summary.json", "the summary", MAX_SUMMARY_BYTES, lambda b: json.loads(b.decode()),
                       "JSON")
        try:
            params, options, stats = _setup_of(s)
        except (KeyError, TypeError, ValueError, AttributeError, IndexError) as e:
            raise ParameterError(f"{folder}/summary.json is not the summary of a run ({type(e).__name__}: {e}; "
                                 "a run's has its rig, parameters and options)"[:400]) from None
        cols = read_input(folder / "signals.parquet", "the signals", MAX_SIGNALS_BYTES, _columns, "Parquet",
                          as_path=True)
        if "time_s" not in cols:
            raise ParameterError(f"{folder}/signals.parquet has no time_s column (columns: {', '.join(cols)})"[:300])
        time_s = cols.pop("time_s")
        return cls(s["rig"], time_s, cols, params, options, stats, str(s.get("title", "")),
                   dict(s.get("measured") or {}), dict(s.get("context") or {}), list(s.get("notes") or []))


#: The signals (bytes in memory) above which :meth:`Run.save` draws a run itself instead of in
#: the helper (rig.drawer), which would read a second copy of them (an hour at 2000 Hz: 1.4 GB).
DRAW_ASIDE_MAX_BYTES = 256 << 20

#: The largest summary.json and signals.parquet :meth:`Run.load` reads (bytes).
MAX_SUMMARY_BYTES = 64 << 20
MAX_SIGNALS_BYTES = 8 << 30


def _columns(path: Path) -> dict:
    """The columns of a run's signals table as float arrays (one length: a Parquet table's)."""
    import pyarrow.parquet as pq

    table = pq.read_table(path)
    return {name: np.asarray(table.column(name).to_numpy(), dtype=float) for name in table.column_names}


def _setup_of(s: dict) -> tuple[ParameterSet, Options, SolveStats]:
    """The parameters, options and solve cost recorded in a run's summary."""
    from models.options import Option

    if not isinstance(s, dict) or not isinstance(s["rig"], str):
        raise TypeError("no rig named")
    params = ParameterSet(str(s.get("parameter_set", "loaded")), [_parameter(r) for r in s["parameters"]],
                          str(s.get("parameter_note", "")))
    records = s.get("options") or []
    options = Options(params.name, [Option(r["name"], tuple(r["choices"]), r["default"], r.get("description", ""))
                                    for r in records], {r["name"]: r["value"] for r in records})
    sv = s.get("solve") or {}
    return params, options, SolveStats(float(sv.get("wall_s") or 0.0), int(sv.get("steps") or 0),
                                       float(sv.get("simulated_s") or 0.0))


def _parameter(r: dict) -> Parameter:
    """A :class:`Parameter` from its JSON record (``ParameterSet.records``)."""
    lo, hi = r["range"][1:-1].split(", ")
    return Parameter(r["name"], r["value"], r["unit"], r["source"], float(lo), float(hi),
                     r["range"][0] == "(", r["range"][-1] == ")", r.get("description", ""))


def time_histories(run: Run, names=None):
    """Stacked time histories of ``names`` (default: every signal), one axis each, labelled
    with the unit its name ends with (:func:`rig.readout.unit_of`)."""
    from rig.figures import new_figure
    from rig.readout import unit_of
    names = list(names or run.signals)
    fig, axes = new_figure(len(names), 1, width=9.0, height=1.6 * len(names) + 0.8, sharex=True)
    for ax, name in zip(axes[:, 0], names):
        ax.plot(run.time_s, run[name], lw=0.8)
        ax.set_ylabel(f"{name} [{unit_of(name) or '-'}]", fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time (s)")
    fig.suptitle(run.title)
    fig.tight_layout()
    return fig
