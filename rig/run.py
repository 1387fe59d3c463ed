"""The one run object of every rig: what a simulation gives back.

A :class:`Run` holds the time grid, the signals (names carry their unit: ``block_x_m``,
``normal_force_N``), the parameters with their sources, the options, the cost of the solve
and the measured figures. It draws itself (``run.plot()``), writes its four files
(``run.save(folder)``: ``signals.parquet``, ``figure.png``, ``run.rrd``, ``summary.json``),
records itself for Rerun (``run.to_rerun(path)``) and reads itself back
(``Run.load(folder)``).

How a run is drawn and recorded depends on its rig: each rig has a *view* module with
``figure(run) -> matplotlib Figure``, ``blueprint(run) -> rerun Blueprint`` and
``record(run, rec)`` (logs the run into a recording stream), found through the registry
(:func:`rig.rigs.views`); a rig without one (or without one of the three) falls back to
stacked time histories and plain series.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from models.options import Options
from models.parameters import Parameter, ParameterError, ParameterSet
from rig.engine import SolveStats

RUN_FILES = ("signals.parquet", "figure.png", "run.rrd", "summary.json")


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
                "parameters": self.params.records()}

    def save(self, folder: str | os.PathLike) -> dict:
        """Write ``signals.parquet``, ``figure.png``, ``run.rrd`` and ``summary.json`` into
        ``folder`` (which must exist); return the summary."""
        from rig.output import save_figure, write_json, write_signals_parquet
        folder = Path(folder)
        write_signals_parquet(folder / "signals.parquet", self.time_s, self.signals)
        save_figure(self.plot(), folder / "figure.png")
        self.to_rerun(folder / "run.rrd")
        summary = self.summary()
        write_json(folder / "summary.json", summary)
        return summary

    @classmethod
    def load(cls, folder: str | os.PathLike) -> "Run":
        """A run read back from a folder written by :meth:`save`."""
        import pyarrow.parquet as pq
        folder = Path(folder)
        try:
            s = json.loads((folder / "summary.json").read_text())
            table = pq.read_table(folder / "signals.parquet")
        except FileNotFoundError as e:
            raise ParameterError(f"{folder} is not a run folder: {Path(e.filename).name} is missing") from None
        if "rig" not in s or "parameters" not in s:
            raise ParameterError(f"{folder}/summary.json is not the summary of a run")
        cols = {name: table.column(name).to_numpy() for name in table.column_names}
        time_s = cols.pop("time_s")
        params = ParameterSet(s.get("parameter_set", "loaded"), [_parameter(r) for r in s["parameters"]])
        from models.options import Option
        options = Options(params.name, [Option(r["name"], tuple(r["choices"]), r["default"], r["description"])
                                        for r in s.get("options", [])],
                          {r["name"]: r["value"] for r in s.get("options", [])})
        sv = s.get("solve", {})
        stats = SolveStats(sv.get("wall_s", 0.0), sv.get("steps", 0), sv.get("simulated_s", 0.0))
        return cls(s["rig"], time_s, cols, params, options, stats, s.get("title", ""),
                   s.get("measured", {}), s.get("context", {}), s.get("notes", []))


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
