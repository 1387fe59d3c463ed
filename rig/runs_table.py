"""The table of kept runs: ``rig runs [EXPERIMENT] [--where k1>380] [--columns ...] [--csv FILE]``
and, from Python, :func:`runs` (``rig.runs()``), a pandas ``DataFrame``.

Every folder ``rig run`` (or :func:`rig.experiments.run`) kept under ``out/<experiment>/`` is
one row, newest first: the experiment, when it ran, what was changed from the experiment's
defaults, its options, the wall time, the code it ran with (``code``: the first digits of
:func:`rig.output.code_fingerprint`), then every parameter and option by its name and every
scalar measured figure by its summary key (nested keys dotted, ``models.full.slip.n_points``;
a figure whose name is a parameter's gets the prefix ``measured.``).
"""
from __future__ import annotations

import difflib
import json
import operator
import re
from collections.abc import Sequence
from pathlib import Path

from models.parameters import ParameterError

#: The columns every row has, in this order.
META = ("experiment", "time", "changed", "options", "wall_s", "code", "title", "quick", "kind", "folder")
_STAMP = re.compile(r"^(\d{8}-\d{6})")
_OPS = {">=": operator.ge, "<=": operator.le, "!=": operator.ne, "==": operator.eq, "=": operator.eq,
        ">": operator.gt, "<": operator.lt}
_CONDITION = re.compile(r"^\s*([^<>=!\s]+)\s*(>=|<=|!=|==|=|>|<)\s*(.+?)\s*$")


def kept(out: str | Path = "runs") -> list[tuple[Path, dict]]:
    """Every kept run folder under ``out`` (``out/<experiment>/<folder>/summary.json`` written
    by the runner; ``latest`` links, staging folders, sweeps and comparisons are not runs) with
    its summary."""
    found = []
    for path in sorted(Path(out).glob("*/*/summary.json")):
        folder = path.parent
        if folder.is_symlink() or folder.name.startswith("."):
            continue
        try:
            summary = json.loads(path.read_text())
        except (OSError, ValueError):
            continue   # a damaged folder: not a row (Run.load names what is wrong with it)
        if summary.get("experiment") == folder.parent.name and "wall_time_s" in summary:
            found.append((folder, summary))
    return found


def _text(changes: dict) -> str:
    return ", ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in changes.items())


def row(folder: Path, summary: dict) -> dict:
    """One run's row (see the module's text)."""
    from rig.readout import flat

    stamp = _STAMP.match(folder.name)
    out = {"experiment": summary["experiment"], "time": stamp.group(1) if stamp else None,
           "changed": _text(summary.get("changed", {})),
           "options": " ".join(f"{o['name']}={o['value']}" for o in summary.get("options", [])),
           "wall_s": summary.get("wall_time_s"), "code": summary.get("code", ""), "title": summary.get("title", ""),
           "quick": bool(summary.get("quick")), "kind": "run" if "rig" in summary else "study", "folder": str(folder)}
    out.update({p["name"]: p["value"] for p in summary.get("parameters", [])})
    out.update({o["name"]: o["value"] for o in summary.get("options", [])})
    for key, v in flat(summary.get("measured", {})).items():
        if v is None or isinstance(v, (int, float, str, bool)):
            out[f"measured.{key}" if key in out else key] = v
    return out


def runs(experiment: str | None = None, out: str | Path = "runs", where: Sequence[str] = ()):
    """The kept runs under ``out`` (of ``experiment``, where given) as a pandas ``DataFrame``,
    newest first, filtered by the ``where`` conditions (``"k1>380"``, ``"model=full"``: all of
    them hold); see the module's text for the columns.

    >>> df = runs(out="no-such-folder")
    >>> len(df), list(df.columns[:4])
    (0, ['experiment', 'time', 'changed', 'options'])
    """
    import pandas as pd

    found = [(f, s) for f, s in kept(out) if experiment in (None, s["experiment"])]
    if experiment is not None and not found:
        from rig import experiments
        experiments.get(experiment)   # an unknown name fails with the close ones
    df = pd.DataFrame([row(f, s) for f, s in found], columns=None if found else list(META))
    if found:   # newest first: by the folder's time, within a second by when its summary was written
        df["time"] = pd.to_datetime(df["time"], format="%Y%m%d-%H%M%S", errors="coerce")
        df["_written"] = [(f / "summary.json").stat().st_mtime for f, _ in found]
        df = df.sort_values(["time", "_written"], ascending=False, kind="stable").drop(columns="_written")
    return select(df.reset_index(drop=True), where)


def _value(text: str):
    try:
        return float(text)
    except ValueError:
        return text.strip("'\"")


def select(df, where: Sequence[str]):
    """The rows of ``df`` where every condition ``NAME OP VALUE`` holds (OP one of
    ``> < >= <= = == !=``); an unknown name fails with the close ones."""
    for cond in where:
        m = _CONDITION.match(cond)
        if not m:
            raise ParameterError(f"--where expects NAME OP VALUE (e.g. k1>380, model=full), got {cond!r}")
        name, op, value = m.group(1), _OPS[m.group(2)], _value(m.group(3))
        if name not in df.columns:
            if not len(df):
                return df
            close = difflib.get_close_matches(name, [str(c) for c in df.columns], n=3)
            hint = f"; did you mean {', '.join(close)}?" if close else ""
            raise ParameterError(f"--where {cond}: no column {name!r} in the table of runs{hint}")
        column = df[name]
        if isinstance(value, float):
            import pandas as pd
            column = pd.to_numeric(column, errors="coerce")
        elif op not in (operator.eq, operator.ne):
            raise ParameterError(f"--where {cond}: {m.group(2)} needs a number")
        else:
            column = column.astype(str)
        df = df[op(column, value).fillna(False).astype(bool)]
    return df.reset_index(drop=True)


def _measure_columns(df, experiment: str | None) -> list[str]:
    """The measures a table shows: those the experiment's end-of-run table shows, where they
    are scalar columns (at most five)."""
    if experiment is None:
        return []
    from rig import experiments
    from rig.readout import measure_list, measure_of

    measures = measure_list(experiments.get(experiment)) or []
    cols = [c for c in df.columns if c not in META and measure_of(c, measures).shown]
    return cols[:5]


def _headline(df, folders) -> list[str]:
    """One text per row: the first figure its experiment's end-of-run table shows."""
    from rig import experiments
    from rig.readout import headline

    known, out = experiments.all_experiments(), []
    for folder in folders:
        summary = json.loads((Path(folder) / "summary.json").read_text())
        rows = headline(summary, known.get(summary["experiment"]), limit=1)
        out.append(f"{rows[0][0]} = {rows[0][1]} {rows[0][2]}".rstrip(" -") if rows else "")
    return out


def display(df, experiment: str | None = None, columns: Sequence[str] | None = None) -> str:
    """The table ``rig runs`` prints: experiment, time, what was changed, the options, the
    chosen measures (``columns``; else the experiment's shown ones, or each run's first figure
    when runs of several experiments are listed), the wall time and the code key."""
    if not len(df):
        return ""
    if columns:
        missing = [c for c in columns if c not in df.columns]
        if missing:
            close = difflib.get_close_matches(missing[0], [str(c) for c in df.columns], n=3)
            hint = f"; did you mean {', '.join(close)}?" if close else ""
            raise ParameterError(f"--columns: no column {missing[0]!r} in the table of runs{hint}")
        shown = df[list(META[:4]) + list(columns) + ["wall_s", "code"]].copy()
    else:
        measures = _measure_columns(df, experiment)
        shown = df[list(META[:4]) + measures + ["wall_s", "code"]].copy()
        if not measures:
            shown.insert(4, "first figure", _headline(df, df["folder"]))
    shown["time"] = shown["time"].dt.strftime("%Y-%m-%d %H:%M:%S")
    if experiment is not None and (shown["experiment"] == experiment).all():
        shown = shown.drop(columns="experiment")
    return shown.to_string(index=False, float_format=lambda v: f"{v:.4g}", na_rep="-")


def write(df, path: str | Path, parquet: bool | None = None) -> Path:
    """Write the whole table (every column) as Parquet (``parquet``; None: by the suffix
    ``.parquet``) or CSV."""
    from rig.output import check_target

    path = Path(path)
    check_target(path.parent)
    if path.is_dir():
        raise ParameterError(f"{path} is a folder: name a file for the table")
    if parquet or (parquet is None and path.suffix == ".parquet"):
        out = df.copy()
        for c in [c for c in out.columns if out[c].dtype.kind == "O"]:   # numbers in one run, text in another?
            kinds = {type(v) for v in out[c].dropna()}
            if len(kinds) > 1:
                out[c] = out[c].map(lambda v: v if v is None else str(v))
        out.to_parquet(path, index=False)
    else:
        df.to_csv(path, index=False)
    return path


def add_arguments(r) -> None:
    """The arguments of ``rig runs`` (its parser made by :mod:`rig.cli`)."""
    r.add_argument("experiment", nargs="?", help="only the runs of this experiment")
    r.add_argument("--where", action="append", default=[], metavar="NAME<OP>VALUE",
                   help="only the runs where it holds: k1>380, model=full, block_dominant_hz<3.5 (repeatable)")
    r.add_argument("--columns", metavar="A,B,...", help="the columns shown after the options: parameters, options, "
                   "measures (default: the experiment's main measures)")
    r.add_argument("--out", default="runs", help="the folder `rig run --out` wrote into (default: runs)")
    files = r.add_mutually_exclusive_group()
    files.add_argument("--csv", metavar="FILE", help="also write the whole table (every column) as CSV")
    files.add_argument("--parquet", metavar="FILE", help="also write the whole table as Parquet")
    r.set_defaults(func=command)


def command(args) -> int:
    """``rig runs``: print the table; write it with ``--csv`` / ``--parquet``."""
    columns = [c.strip() for c in args.columns.split(",") if c.strip()] if args.columns else None
    df = runs(args.experiment, args.out, args.where)
    if not len(df):
        what = f" of {args.experiment}" if args.experiment else ""
        cond = f" where {' and '.join(args.where)}" if args.where else ""
        print(f"no kept runs{what} under {args.out}/{cond} (`rig run` keeps each run there)")
        return 0
    print(display(df, args.experiment, columns))
    print(f"\n{len(df)} runs under {args.out}/, newest first")
    target = args.csv or args.parquet
    if target:
        print(f"wrote {write(df, target, bool(args.parquet))} ({len(df)} rows, {len(df.columns)} columns)")
    return 0
