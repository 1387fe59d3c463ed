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


def figure(plan: dict, table: list[dict], measures: list[str], zipped: bool):
    """One panel per measure: over the first swept parameter (a line per value of the others
    when zipped or more than two), or a map over two."""
    from matplotlib.figure import Figure
    axes, names = plan["axes"], list(plan["axes"])
    n = max(1, len(measures))
    fig = Figure(figsize=(6.0, 3.0 * n), constrained_layout=True)
    two = len(names) == 2 and not zipped
    for k, m in enumerate(measures):
        ax = fig.add_subplot(n, 1, k + 1)
        col = column_name(m)
        if two:
            (x, xl), (y, yl), z = _map(table, axes, col)
            mesh = ax.pcolormesh(x, y, np.ma.masked_invalid(z), shading="nearest")
            fig.colorbar(mesh, ax=ax, label=col)
            ax.set_ylabel(names[0])
            if yl:
                ax.set_yticks(y, yl)
        else:
            x, xl = _axis([r[names[0]] for r in table])
            ax.plot(x, _numeric([r[col] for r in table]), ".-", lw=1.0, ms=3)
            ax.set_ylabel(col)
        if xl:
            ax.set_xticks(x, xl)
        ax.set_xlabel(names[1] if two else names[0])
    fig.suptitle(f"sweep of {plan['exp'].name}")
    return fig


def record(plan: dict, table: list[dict], measures: list[str], zipped: bool, path: Path) -> None:
    """The figure's panels as Rerun charts (one 2D view each), with the sweep's summary text."""
    import rerun.blueprint as rrb

    from rig import recording as rg
    names = list(plan["axes"])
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
            chart = rg.Chart(_extent(x), _extent(y), names[1], names[0],
                             colorbar=True)
            charts.append((chart, root, lambda rec, c=chart, r=root, x=x, y=y, z=z, vr=vr, col=col: (
                c.log_image(rec, f"{r}/map", z, _extent(x), _extent(y), "viridis", vr),
                c.log_colorbar(rec, r, "viridis", vr, col))))
        else:
            x, _ = _axis([r[names[0]] for r in table])
            y = _numeric([r[col] for r in table])
            fy = y[np.isfinite(y)]
            chart = rg.Chart(rg.padded(x.min(), x.max()), rg.padded(*(fy.min(), fy.max()) if fy.size else (0, 1)),
                             names[0], col)
            charts.append((chart, root, lambda rec, c=chart, r=root, x=x, y=y: (
                c.log_line(rec, f"{r}/line", x, y, rg.PALETTE[0]), c.log_points(rec, f"{r}/points", x, y,
                                                                                 rg.PALETTE[0]))))
        views.append(chart.view(root, col))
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

    from rig.output import run_folder, run_folder_name, save_figure, write_json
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
            "workers": args.workers, "scheduler": args.scheduler, "store": str(plan["store"])})
    return folder.path
