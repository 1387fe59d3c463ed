"""``rig compare`` of any kept folders of one kind: runs, studies or sweeps, their tables side
by side with the differences and ratios to the first.

* runs: every scalar measured figure of each run (and the overlay of their signals, where
  they are of one rig: :mod:`rig.compare`);
* studies: every scalar figure of each study's summary (nested keys dotted);
* sweeps: the points of each sweep joined on the swept values, each measure side by side
  (and, over one swept parameter, the measures' lines overlaid in ``overlay.png``).

Folders of different kinds are refused in one line (:func:`kinds`).
"""
from __future__ import annotations

import json
import os
from collections.abc import Sequence
from pathlib import Path

from models.parameters import ParameterError

KINDS = ("run", "study", "sweep")


def kind_of(folder: str | os.PathLike) -> tuple[str, dict]:
    """What a kept folder is, ``run``, ``study``, ``sweep`` (or ``comparison``,
    ``calibration``), and its summary; a folder that is none fails in one line."""
    folder = Path(folder)
    if (folder / "calibration.json").is_file():
        return "calibration", json.loads((folder / "calibration.json").read_text())
    try:
        summary = json.loads((folder / "summary.json").read_text())
    except FileNotFoundError:
        raise ParameterError(f"{folder} is not a kept run, study or sweep (no summary.json there)") from None
    except (OSError, ValueError) as e:
        raise ParameterError(f"{folder}/summary.json cannot be read ({e})") from None
    if "comparison" in summary:
        return "comparison", summary
    if "swept" in summary and (folder / "sweep.parquet").is_file():
        return "sweep", summary
    if "rig" in summary and (folder / "signals.parquet").is_file():
        return "run", summary
    if "experiment" in summary and "measured" in summary:
        return "study", summary
    raise ParameterError(f"{folder} is not a kept run, study or sweep (its summary.json is none of them)")


def _what(kind: str, summary: dict) -> str:
    name = summary.get("experiment") or summary.get("case") or summary.get("rig", "")
    return f"a {kind} ({'of ' if kind == 'sweep' else ''}{name})" if name else f"a {kind}"


def kinds(folders: Sequence[str | os.PathLike]) -> tuple[str, list[dict]]:
    """The one kind of ``folders`` and their summaries; folders of several kinds, or of a kind
    that is not compared, fail in one line."""
    found = [kind_of(f) for f in folders]
    if len(folders) < 2:
        raise ParameterError("compare needs at least two folders")
    if len({k for k, _ in found}) > 1:
        listed = "; ".join(f"{f} is {_what(k, s)}" for f, (k, s) in zip(folders, found))
        raise ParameterError(f"compare needs folders of one kind (runs, studies or sweeps): {listed}")
    kind = found[0][0]
    if kind not in KINDS:
        raise ParameterError(f"compare compares runs, studies or sweeps; {folders[0]} is {_what(kind, found[0][1])}")
    return kind, [s for _, s in found]


def figures(summary: dict) -> dict:
    """The scalar figures of a run's or a study's summary (``measured``, dotted keys)."""
    from rig.readout import flat

    return {k: v for k, v in flat(summary.get("measured", {})).items()
            if v is None or isinstance(v, (int, float, str, bool))}


def _unit(key: str, experiment: str | None) -> str:
    from rig import experiments
    from rig.readout import measure_list, measure_of

    exp = experiments.all_experiments().get(experiment or "")
    return measure_of(key, measure_list(exp) if exp else None).unit


def side_by_side(values: Sequence[dict], names: Sequence[str], experiment: str | None = None):
    """A table with one row per key (the union, in the order first seen), a unit, one column
    per folder (``names``: ``rig compare`` numbers them) and, for each folder after the first,
    its difference and ratio to the first where both are numbers."""
    import numpy as np
    import pandas as pd

    keys = list(dict.fromkeys(k for v in values for k in v))
    df = pd.DataFrame({"measure": keys, "unit": [_unit(k, experiment) for k in keys]})
    for v, name in zip(values, names):
        df[name] = pd.Series([v.get(k) for k in keys], dtype=object)
    first = pd.to_numeric(df[names[0]].map(_number), errors="coerce")
    for name in names[1:]:
        other = pd.to_numeric(df[name].map(_number), errors="coerce")
        df[f"{name} - {names[0]}"] = other - first
        with np.errstate(divide="ignore", invalid="ignore"):
            df[f"{name} / {names[0]}"] = (other / first).where(first != 0)
    return df


def _number(v):
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def sweep_table(folders: Sequence[str | os.PathLike], summaries: Sequence[dict], names: Sequence[str]):
    """The sweeps' points side by side: joined on the swept values where they sweep the same
    parameters (each measure per sweep, then its difference and ratio to the first), else
    stacked with a ``sweep`` column."""
    import pandas as pd

    swept = [list(s["swept"]) for s in summaries]
    tables = [pd.read_parquet(Path(f) / "sweep.parquet", columns=list(dict.fromkeys(p + s["measures"])))
              for f, p, s in zip(folders, swept, summaries)]
    if any(p != swept[0] for p in swept):
        return pd.concat([t.assign(sweep=n) for t, n in zip(tables, names)], ignore_index=True), None
    keys, measures = swept[0], [m for m in summaries[0]["measures"] if all(m in s["measures"] for s in summaries)]
    joined = tables[0][keys + measures].rename(columns={m: f"{m} [{names[0]}]" for m in measures})
    for t, n in zip(tables[1:], names[1:]):
        joined = joined.merge(t[keys + measures].rename(columns={m: f"{m} [{n}]" for m in measures}), on=keys,
                              how="outer")
    for m in measures:
        a = pd.to_numeric(joined[f"{m} [{names[0]}]"], errors="coerce")
        for n in names[1:]:
            b = pd.to_numeric(joined[f"{m} [{n}]"], errors="coerce")
            joined[f"{m}: {n} - {names[0]}"] = b - a
            joined[f"{m}: {n} / {names[0]}"] = (b / a).where(a != 0)
    return joined.sort_values(keys).reset_index(drop=True), (keys, measures)


def sweep_overlay(table, layout, names: Sequence[str], summaries: Sequence[dict], legend: Sequence[str]):
    """Each common measure over the one swept parameter, a line per sweep (its columns
    ``names``, its ``legend``); None where the sweeps do not share one swept parameter."""
    if layout is None or len(layout[0]) != 1 or not layout[1]:
        return None
    import pandas as pd
    from matplotlib.figure import Figure

    from rig import experiments
    from rig.sweep_outputs import label

    (x,), measures = layout
    exp = experiments.get(summaries[0]["experiment"])
    measures = [m for m in measures if pd.to_numeric(table[f"{m} [{names[0]}]"], errors="coerce").notna().any()][:6]
    if not measures:
        return None
    fig = Figure(figsize=(7.0, 2.4 * len(measures) + 0.8), layout="constrained")
    axes = fig.subplots(len(measures), 1, squeeze=False, sharex=True)
    for ax, m in zip(axes[:, 0], measures):
        for n, text in zip(names, legend):
            y = pd.to_numeric(table[f"{m} [{n}]"], errors="coerce")
            ax.plot(table[x][y.notna()], y[y.notna()], ".-", lw=1.0, ms=3, label=f"{n}: {text}")
        ax.set_ylabel(label(exp, m))
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    axes[-1, 0].set_xlabel(label(exp, x))
    fig.suptitle(f"{len(names)} sweeps of {exp.name}", fontsize=10)
    return fig


def names_of(folders: Sequence[str | os.PathLike], summaries: Sequence[dict]) -> list[str]:
    """A name per folder: its experiment and folder name (the folder name alone where all
    are of one experiment)."""
    def one(f, s):
        f = Path(f).resolve()
        exp = s.get("experiment") or ""
        return f.name if exp and all(x.get("experiment") == exp for x in summaries) else f"{exp} {f.name}".strip()
    return [one(f, s) for f, s in zip(folders, summaries)]


def shown_rows(df, summaries: Sequence[dict], limit: int = 30):
    """The rows a terminal shows: the figures the experiments' end-of-run tables show (where
    their rigs list them), else the first ``limit``."""
    from rig import experiments
    from rig.readout import measure_list, measure_of

    known = experiments.all_experiments()
    lists = [m for m in (measure_list(known[e]) for e in {s.get("experiment") for s in summaries} if e in known) if m]
    if lists:
        keep = df[[any(measure_of(k, m).shown for m in lists) for k in df["measure"]]]
        if len(keep):
            return keep
    return df.head(limit)


def text(df, limit: int | None = None) -> str:
    """A table as ``rig compare`` prints it: numbers to four digits, "-" where there is none."""
    out = df.astype(object).where(df.notna(), "-")
    return out.to_string(index=False, max_rows=limit, formatters={
        c: (lambda v: f"{v:.4g}" if isinstance(v, float) else str(v)) for c in out.columns})
