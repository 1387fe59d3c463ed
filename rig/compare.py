"""Runs side by side: one recording and one overlay figure of several runs of one rig.

``compare(runs)`` (``rig compare RUN_DIR RUN_DIR ...``) names each run by what differs
between them -- the parameters and options whose values differ, else the duration, else
the titles -- and gives a :class:`Comparison`: ``plot()`` overlays the rig's time series and
its spectrum (one line per run), ``to_rerun(path)`` records them on one shared time line
(each view one series per run, the animated rigs side by side), ``save(folder)`` writes
``run.rrd``, ``overlay.png`` and ``summary.json``. The quantities are the rig's view
module's ``COMPARE`` list (:func:`rig.rigs.views`).
"""
from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from models.parameters import ParameterError
from rig.rigs import views
from rig.run import Run

MAX_ANIMATED = 4   # rigs drawn side by side; more would be too small to read
SPECTRUM = dict(width=520.0, height=220.0)   # canvas of the spectrum chart


def load(folders: Sequence[str | os.PathLike]) -> list[Run]:
    """The runs saved in ``folders`` (``Run.load``); a folder that is not a run fails clearly."""
    return [Run.load(f) for f in folders]


def _fmt(v) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def labels(runs: Sequence[Run]) -> list[str]:
    """A name per run from what differs between them: parameters (with units) and options
    whose values are not all equal, else the durations, else the titles, else the order.

    >>> from rig.lab_stand.cases import CASES
    >>> from rig.run import SolveStats
    >>> def stub(case):  # a run without signals, for its parameters only
    ...     c = CASES[case]
    ...     return Run("lab-stand", np.zeros(1), {}, c.parameters(), c.options(), SolveStats(0, 0, 0))
    >>> labels([stub(1), stub(2)])
    ['omega_un = 0 rad/s', 'omega_un = 1257 rad/s']
    """
    if not runs:
        return []
    differ = []
    names = [n for n in runs[0].params if all(n in r.params for r in runs)]
    for n in names:
        values = [r.params[n] for r in runs]
        if any(v != values[0] for v in values):
            unit = runs[0].params.parameter(n).unit
            differ.append([f"{n} = {_fmt(v)}" + (f" {unit}" if unit not in ("", "-") else "") for v in values])
    for n in (o for o in runs[0].options if all(o in r.options for r in runs)):
        values = [r.options[n] for r in runs]
        if any(v != values[0] for v in values):
            differ.append([f"{n} = {v}" for v in values])
    if not differ:
        durations = [r.duration_s for r in runs]
        if any(d != durations[0] for d in durations):
            differ.append([f"{d:g} s" for d in durations])
        elif len({r.title for r in runs}) == len(runs):
            differ.append([r.title for r in runs])
    if not differ:
        return [f"run {i + 1}" for i in range(len(runs))]
    shown = differ[:3]
    more = f" (+{len(differ) - 3} more)" if len(differ) > 3 else ""
    out = [", ".join(col[i] for col in shown) + more for i in range(len(runs))]
    return out if len(set(out)) == len(out) else [f"{i + 1}: {s}" for i, s in enumerate(out)]


@dataclass
class Comparison:
    """Several runs of one rig, each with its name (:func:`labels`)."""

    runs: list
    names: list
    sources: list

    @property
    def view(self):
        """The view module of the runs' rig."""
        return views(self.runs[0].rig)

    def quantities(self) -> list:
        """The rig's compared time series (its view's ``COMPARE``; a rig without one: every
        signal) that every run has: (key, title, signal, scale)."""
        listed = getattr(self.view, "COMPARE", None)
        if listed is None:   # the unit from the name's suffix
            from rig.readout import unit_of
            listed = [(name, f"{name} [{unit_of(name) or '-'}]", name, 1.0) for name in self.runs[0].signals]
        return [q for q in listed if all(q[2] in r.signals for r in self.runs)]

    def plot(self):
        """The overlay figure: each quantity, then the spectrum, one line per run."""
        from rig.figures import new_figure

        qs = self.quantities()
        spectra = self._spectra()
        rows = len(qs) + (1 if spectra else 0)
        fig, axes = new_figure(rows, 1, width=11.0, height=1.9 * rows + 1.0)
        for i, (ax, (_, title, signal, scale)) in enumerate(zip(axes[:, 0], qs)):
            for run, name in zip(self.runs, self.names):
                ax.plot(run.time_s, scale * run[signal], lw=0.7, label=name)
            ax.set_ylabel(title, fontsize=8)
            ax.grid(alpha=0.3)
            if i < len(qs) - 1:   # one time axis, labelled under the last time history
                ax.sharex(axes[len(qs) - 1, 0])
                ax.tick_params(labelbottom=False)
        if qs:
            axes[len(qs) - 1, 0].set_xlabel("time [s]")
            axes[0, 0].legend(fontsize=8, loc="upper right")
        if spectra:
            ax = axes[-1, 0]
            for (f, level, _, _), name in zip(spectra, self.names):
                ax.plot(f, level, lw=0.7, label=name)
            ax.set_xlabel("frequency [Hz]")
            ax.set_ylabel(f"{spectra[0][3]}\n[dB re 1 {spectra[0][2]}]", fontsize=8)
            ax.grid(alpha=0.3)
        fig.suptitle(f"{len(self.runs)} runs of the {self.runs[0].rig}: " + "; ".join(
            f"{n}" for n in self.names), fontsize=9)
        fig.tight_layout()
        return fig

    def _spectra(self) -> list:
        spectrum = getattr(self.view, "spectrum", None)
        return [spectrum(r) for r in self.runs] if spectrum else []

    def blueprint(self):
        import rerun.blueprint as rrb

        from rig import recording as rec_

        span = (min(float(r.time_s[0]) for r in self.runs), max(float(r.time_s[-1]) for r in self.runs))
        series = [rec_.series_view(f"/compare/{key}", title, span) for key, title, _, _ in self.quantities()]
        right, shares = [], []
        if hasattr(self.view, "mechanism"):
            rigs = [self.view.mechanism_view(r, f"/rigs/{i}", name)
                    for i, (r, name) in enumerate(zip(self.runs[:MAX_ANIMATED], self.names))]
            if all(v is not None for v in rigs):
                right.append(rrb.Grid(*rigs))
                shares.append(3)
        spectra = self._spectra()
        if spectra:
            right.append(rec_.spectrum_chart(float(max(s[0][-1] for s in spectra)), **SPECTRUM).view(
                "/compare/spectrum", f"spectrum of {spectra[0][3]} [dB re 1 {spectra[0][2]}]"))
            shares.append(2)
        right.append(rrb.TextDocumentView(origin="/compare/runs", name="what differs, and the figures"))
        shares.append(2)
        return rrb.Blueprint(rrb.Horizontal(rrb.Vertical(*series), rrb.Vertical(*right, row_shares=shares),
                                            column_shares=[3, 2]), collapse_panels=True)

    def record(self, rec) -> None:
        """Log the comparison: each quantity one series per run, the spectra, the animated
        rigs under ``/rigs/<i>``, and the table of what differs."""
        from rig import recording as rec_

        colors = [rec_.PALETTE[i % len(rec_.PALETTE)] for i in range(len(self.runs))]
        for key, _, signal, scale in self.quantities():
            for i, (run, name) in enumerate(zip(self.runs, self.names)):
                rec_.log_series(rec, f"/compare/{key}/{i}", run.time_s, scale * run[signal], name, [colors[i]])
        spectra = self._spectra()
        if spectra:
            f_max = float(max(s[0][-1] for s in spectra))
            c = rec_.spectrum_chart(f_max, rec_.spectrum_range_db(*[s[1] for s in spectra], span_db=250.0),
                                    spectra[0][2], **SPECTRUM)
            c.log_axes(rec, "/compare/spectrum")
            for i, (f, level, _, _) in enumerate(spectra):   # the first widest: where they agree, all show
                c.log_line(rec, f"/compare/spectrum/{i}", f, np.maximum(level, c.y_range[0]), colors[i],
                           3.0 if i == 0 else 1.2)
            c.log_legend(rec, "/compare/spectrum/legend", list(zip(self.names, colors)))
        if hasattr(self.view, "mechanism"):
            for i, run in enumerate(self.runs[:MAX_ANIMATED]):
                self.view.mechanism(run, rec, f"/rigs/{i}")   # nothing for a run without a body
        rec_.log_markdown(rec, "/compare/runs", self.markdown())

    def markdown(self) -> str:
        """The runs (number, what differs, duration, title) and their main figures side by side
        with the ratio of each to the first's."""
        from rig.readout import flat, fmt, measure_of

        rows = "\n".join(f"| {i + 1} | {n} | {r.duration_s:g} s | {r.title} |"
                         for i, (n, r) in enumerate(zip(self.names, self.runs)))
        values = [flat(r.measured) for r in self.runs]
        listed = _measures(self.runs[0])
        keys = [k for k in values[0] if measure_of(k, listed).shown and all(k in v for v in values)]
        head = " | ".join(f"{i + 1}" for i in range(len(self.runs)))
        figures = "\n".join(
            f"| {k} [{measure_of(k, listed).unit or '-'}] | " + " | ".join(fmt(v[k]) for v in values) + " | "
            + " | ".join(_ratio(v[k], values[0][k]) for v in values[1:]) + " |" for k in keys)
        ratios = " | ".join(f"{i + 1} / 1" for i in range(1, len(self.runs)))
        table = (f"\n\n| figure | {head} | {ratios} |\n|{' --- |' * (1 + 2 * len(self.runs) - 1)}\n{figures}"
                 if keys else "")
        return ("**what differs**\n\n| # | name | duration | title |\n| --- | --- | --- | --- |\n" + rows + table)

    def to_rerun(self, path: str | os.PathLike) -> Path:
        """Write the comparison's recording to ``path``."""
        from rig import recording as rec_

        path = Path(path)
        rec = rec_.open_recording(path, self.blueprint())
        try:
            self.record(rec)
        finally:
            rec_.close_recording(rec)
        return path

    def summary(self) -> dict:
        return {"comparison": [{"name": n, "title": r.title, "source": s, "duration_s": r.duration_s,
                                "measured": r.measured} for n, r, s in zip(self.names, self.runs, self.sources)],
                "rig": self.runs[0].rig}

    def save(self, folder: str | os.PathLike) -> dict:
        """Write ``run.rrd``, ``overlay.png`` and ``summary.json`` into ``folder`` (which exists)."""
        from rig.output import save_figure, write_json

        folder = Path(folder)
        self.to_rerun(folder / "run.rrd")
        save_figure(self.plot(), folder / "overlay.png")
        summary = self.summary()
        write_json(folder / "summary.json", summary)
        return summary


def _measures(run: Run):
    """The measure list of the experiment a run's title names, else of its rig's first."""
    from rig import experiments
    from rig.readout import measure_list

    exps = [e for e in experiments.by_rig().get(run.rig, []) if run.title.startswith(e.title)]
    return measure_list(exps[0]) if exps else None


def _ratio(v, first) -> str:
    ok = all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in (v, first))
    return f"{v / first:.4g}" if ok and first != 0 else "-"


def compare(runs: Sequence, names: Sequence[str] | None = None) -> Comparison:
    """A :class:`Comparison` of ``runs`` (:class:`rig.run.Run` objects or run folders) of one
    rig, named by ``names`` or by what differs between them (:func:`labels`)."""
    sources = [str(r) if not isinstance(r, Run) else r.title for r in runs]
    runs = [r if isinstance(r, Run) else Run.load(r) for r in runs]
    if len(runs) < 2:
        raise ParameterError("compare needs at least two runs")
    rigs = {r.rig for r in runs}
    if len(rigs) > 1:
        raise ParameterError(f"compare needs runs of one rig; these are of: {', '.join(sorted(rigs))}")
    if views(next(iter(rigs))) is None:
        raise ParameterError(f"no view of the rig {next(iter(rigs))!r} to compare with")
    names = list(names) if names is not None else labels(runs)
    if len(names) != len(runs):
        raise ParameterError(f"{len(names)} names for {len(runs)} runs")
    return Comparison(runs, names, sources)


def compare_folders(folders: Sequence[str | os.PathLike], out: str | os.PathLike | None = None,
                    parent: str | os.PathLike = "runs/compare") -> tuple[Path, dict]:
    """Compare kept folders of one kind (runs, studies or sweeps: :mod:`rig.compare_tables`)
    and write the comparison into ``out`` (replacing an older one there), or into a new
    folder under ``parent``: ``table.csv`` (the tables side by side, differences and ratios to
    the first) and ``summary.json``; runs of one rig add ``run.rrd`` and ``overlay.png`` (their
    signals overlaid), sweeps over one parameter ``overlay.png``. Returns the folder and a
    dict: ``kind``, ``names``, ``table`` (a DataFrame), ``shown`` (its rows for a terminal),
    ``note``."""
    from rig import compare_tables as ct
    from rig.output import run_folder, save_figure, staged_folder, write_json

    folders = [Path(f) for f in folders]
    kind, summaries = ct.kinds(folders)
    names, note, comparison, overlay = ct.names_of(folders, summaries), "", None, None
    columns = [str(i) for i in range(1, len(folders) + 1)]   # the tables' columns: 1, 2, "2 - 1", "2 / 1"
    if kind == "run":
        rigs = {s["rig"] for s in summaries}
        if len(rigs) == 1 and views(next(iter(rigs))) is not None:
            comparison = compare(folders)
            names = comparison.names
        else:
            note = f"runs of several rigs ({', '.join(sorted(rigs))}): their figures side by side, no overlay"
    if kind == "sweep":
        table, layout = ct.sweep_table(folders, summaries, columns)
        overlay = ct.sweep_overlay(table, layout, columns, summaries, names)
        shown = table
        if layout is None:
            note = "the sweeps sweep different parameters: their points one after the other"
    else:
        exps = {s.get("experiment") for s in summaries}
        table = ct.side_by_side([ct.figures(s) for s in summaries], columns,
                                next(iter(exps)) if len(exps) == 1 else None)
        shown = ct.shown_rows(table, summaries)
    files = ("table.csv", "summary.json", "run.rrd", "overlay.png")

    def write(stage: Path) -> None:
        if comparison is not None:
            comparison.save(stage)
        if overlay is not None:
            save_figure(overlay, stage / "overlay.png")
        table.to_csv(stage / "table.csv", index=False)
        summary = {"kind": kind, "compared": [{"name": n, "source": str(f), "title": s.get("title", "")}
                                             for n, f, s in zip(names, folders, summaries)], "note": note}
        if comparison is not None:
            summary.update(comparison.summary())
        write_json(stage / "summary.json", summary)

    if out is not None:
        with staged_folder(out, files) as stage:
            write(stage)
        folder = Path(out)
    else:
        with run_folder(parent, "-vs-".join(Path(f).resolve().parent.name for f in folders)[:60]) as made:
            write(made.stage)
        assert made.path is not None
        folder = made.path
    return folder, {"kind": kind, "names": names, "sources": [str(f) for f in folders], "table": table,
                    "shown": shown, "note": note}
