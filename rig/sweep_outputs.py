"""What ``rig sweep`` writes: the table, a figure and a Rerun recording of each measure over
the swept parameters (a line for one parameter, a map for two), and the summary."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from rig.sweep import SweepResult


def column_name(key: str) -> str:
    """A measure's column: its summary key without the ``measured.`` prefix."""
    return key.removeprefix("measured.")


#: The friction law's record in a point's result (a run's ``context.friction``, flattened).
FRICTION = "context.friction."


def rows(plan: dict, res: SweepResult, measures: list[str]) -> list[dict]:
    """One row per point: swept values, measures, error, wall time, the friction law (its name,
    how it ran, its file's hash: ``friction.*``, where the runs record one), every parameter."""
    out = []
    for point, result, err, wall, params in zip(res.points, res.results, res.errors, res.wall_s, plan["params"]):
        row = {**point, **{column_name(m): (result or {}).get(m) for m in measures}, "error": err, "wall_s": wall}
        row.update({f"friction.{k.removeprefix(FRICTION)}": v for k, v in (result or {}).items()
                    if k.startswith(FRICTION) and not isinstance(v, (dict, list))})
        out.append({**row, **{k: v for k, v in params.items() if k not in row}})
    return out


def _numeric(values) -> np.ndarray | None:
    """``values`` as floats (None and bools allowed), or None if any is not a number."""
    try:
        return np.array([math.nan if v is None else float(v) for v in values])
    except (TypeError, ValueError):
        return None


def _axis(values: list) -> tuple[np.ndarray, list | None]:
    """Positions of an axis's values and their tick labels (None for numbers)."""
    x = _numeric(values)
    return (x, None) if x is not None else (np.arange(len(values), dtype=float), [str(v) for v in values])


def plottable(table: list[dict], measures: list[str]) -> list[str]:
    """The measures whose values are numbers (lists and texts go to the table only)."""
    return [m for m in measures if _numeric([r[column_name(m)] for r in table]) is not None]


def _map(table, axes, name):
    """(x, y, Z) of a measure over a two-parameter grid: Z[i, j] at the i-th y and j-th x."""
    (ny, y_vals), (nx, x_vals) = [(n, v) for n, v in axes.items()]
    z = np.full((len(y_vals), len(x_vals)), math.nan)
    iy, ix = {v: i for i, v in enumerate(y_vals)}, {v: i for i, v in enumerate(x_vals)}
    for r in table:
        v = r[name]
        z[iy[r[ny]], ix[r[nx]]] = math.nan if v is None else float(v)
    return _axis(x_vals), _axis(y_vals), z


def label(exp, name: str) -> str:
    """An axis label of a sweep of the experiment ``exp``: a swept parameter or a measure (a
    column) with its unit, ``[-]`` for a ratio or a count, ``(option)`` for an option (the
    parameter set's unit; the measure's from its list, else from its name: :mod:`rig.readout`)."""
    from rig.readout import measure_list, measure_of

    params = exp.parameters()
    if params.knows(name):
        unit = params.parameter(name).unit
    elif name in exp.options():
        return f"{name} (option)"
    else:
        unit = measure_of(name, measure_list(exp)).unit
    return f"{name} [{unit if unit not in ('', '-') else '-'}]"


def title(plan: dict) -> str:
    """What was swept, how long each point ran and what was fixed."""
    exp = plan["exp"]
    duration = plan["spec"]["duration"] or exp.default_duration
    fixed = ", ".join(f"{k}={v}" for k, v in plan["spec"]["settings"].items())
    return (f"sweep of {exp.name}: {len(plan['points'])} points" + (f", {duration:g} s each" if duration else "")
            + (f"; {fixed}" if fixed else ""))


def figure(plan: dict, table: list[dict], measures: list[str], zipped: bool):
    """One panel per measure: over the first swept parameter (a line per value of the others
    when zipped or more than two), or a map over two; every axis with its unit."""
    from matplotlib.figure import Figure
    axes, names = plan["axes"], list(plan["axes"])
    n = max(1, len(measures))
    fig = Figure(figsize=(6.5, 2.6 * n + 0.6), layout="constrained")
    two = len(names) == 2 and not zipped
    for k, m in enumerate(measures):
        ax = fig.add_subplot(n, 1, k + 1)
        col = column_name(m)
        if two:
            (x, xl), (y, yl), z = _map(table, axes, col)
            mesh = ax.pcolormesh(x, y, np.ma.masked_invalid(z), shading="nearest")
            fig.colorbar(mesh, ax=ax).set_label(label(plan["exp"], col))
            ax.set_ylabel(label(plan["exp"], names[0]))
            if yl:
                ax.set_yticks(y, yl)
        else:
            x, xl = _axis([r[names[0]] for r in table])
            ax.plot(x, _numeric([r[col] for r in table]), ".-", lw=1.0, ms=3)
            ax.set_ylabel(label(plan["exp"], col))
            ax.grid(alpha=0.3)
        if xl:
            ax.set_xticks(x, xl)
        ax.set_xlabel(label(plan["exp"], names[1] if two else names[0]))
    fig.suptitle(title(plan), fontsize=10)
    return fig


def table_text(path: Path, plan: dict, measures: list[str], max_rows: int = 20) -> str:
    """The sweep's table as ``rig sweep`` ends with it: one row per point, the swept values and
    the measures (headers with units), the first and last rows of a long one."""
    import pandas as pd

    columns = list(plan["axes"]) + [column_name(m) for m in measures] + ["error"]
    df = pd.read_parquet(path, columns=[c for c in dict.fromkeys(columns)])
    if df["error"].isna().all():
        df = df.drop(columns="error")
    df.columns = [label(plan["exp"], c) if c != "error" else c for c in df.columns]
    return df.to_string(index=False, max_rows=max_rows, float_format=lambda v: f"{v:.5g}")


def record(plan: dict, table: list[dict], measures: list[str], zipped: bool, path: Path) -> None:
    """The figure's panels as Rerun charts (one 2D view each), with the sweep's summary text."""
    import rerun.blueprint as rrb

    from rig import recording as rg
    names, exp = list(plan["axes"]), plan["exp"]
    two = len(names) == 2 and not zipped
    views, charts = [], []
    for m in measures:
        col = column_name(m)
        root = f"sweep/{col.replace('.', '_')}"
        if two:
            (x, _), (y, _), z = _map(table, plan["axes"], col)
            finite = z[np.isfinite(z)]
            vr = (float(finite.min()), float(finite.max()) if finite.max() > finite.min() else finite.min() + 1.0) \
                if finite.size else (0.0, 1.0)
            chart = rg.Chart(_extent(x), _extent(y), label(exp, names[1]), label(exp, names[0]), colorbar=True)
            charts.append((chart, root, lambda rec, c=chart, r=root, x=x, y=y, z=z, vr=vr, col=col: (
                c.log_image(rec, f"{r}/map", z, _extent(x), _extent(y), "viridis", vr),
                c.log_colorbar(rec, r, "viridis", vr, label(exp, col)))))
        else:
            x, _ = _axis([r[names[0]] for r in table])
            y = _numeric([r[col] for r in table])
            fy = y[np.isfinite(y)]
            chart = rg.Chart(rg.padded(x.min(), x.max()), rg.padded(*(fy.min(), fy.max()) if fy.size else (0, 1)),
                             label(exp, names[0]), label(exp, col))
            charts.append((chart, root, lambda rec, c=chart, r=root, x=x, y=y: (
                c.log_line(rec, f"{r}/line", x, y, rg.PALETTE[0]), c.log_points(rec, f"{r}/points", x, y,
                                                                                 rg.PALETTE[0]))))
        views.append(chart.view(root, label(exp, col)))
    rec = rg.open_recording(path, rrb.Blueprint(rrb.Vertical(*views) if views else rrb.Vertical()))
    for chart, root, draw in charts:
        chart.log_axes(rec, root)
        draw(rec)
    rg.close_recording(rec)


def _extent(v: np.ndarray) -> tuple[float, float]:
    """The data extent of cells centred on the (evenly spaced) values ``v``."""
    half = 0.5 * (v[-1] - v[0]) / (len(v) - 1) if len(v) > 1 else 0.5
    return float(v[0] - half), float(v[-1] + half)


def write(plan: dict, res: SweepResult, measures: list[str], args, wall_s: float) -> Path:
    """The run folder of a sweep (complete or not at all); returns where it went."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    from rig.output import code_fingerprint, run_folder, run_folder_name, save_figure, write_json
    table = rows(plan, res, measures)
    shown = plottable(table, measures)
    changes = {p.partition("=")[0]: p.partition("=")[2] for p in args.param} | dict(plan["spec"]["settings"])
    with run_folder(plan["parent"], run_folder_name(changes)) as folder:
        pq.write_table(pa.Table.from_pylist(table), folder.stage / "sweep.parquet")
        if shown:
            save_figure(figure(plan, table, shown, args.zip), folder.stage / "sweep.png")
        record(plan, table, shown, args.zip, folder.stage / "run.rrd")
        write_json(folder.stage / "summary.json", {
            "experiment": plan["exp"].name, "swept": {n: {"values": len(v), "min": v[0], "max": v[-1]}
                                                      for n, v in plan["axes"].items()},
            "mode": "zip" if args.zip else "grid", "settings": plan["spec"]["settings"],
            "friction": plan["context"].get("friction"),
            "duration_s": args.duration, "measures": [column_name(m) for m in measures],
            "plotted": [column_name(m) for m in shown],
            "points": len(res.points), "computed": res.computed, "from_store": res.resumed,
            "failed": len(res.failed), "sweep_wall_s": wall_s,
            "points_per_s": res.computed / res.elapsed_s if res.elapsed_s > 0 else None,
            "workers": args.workers, "scheduler": args.scheduler, "store": str(plan["store"]),
            "code": code_fingerprint()[:12]})
    return folder.path
