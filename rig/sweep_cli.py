"""``rig sweep``: any experiment over any of its parameters, on Dask, resumable.

``rig sweep case4 --param k1=83:88:0.5 --measure block_dominant_hz --duration 10`` runs the
experiment at every point (through :meth:`rig.study.Experiment.setup` and the experiment's own
``run``), keeps every figure of each run's summary (nested keys dotted: ``measured.x``,
``solve.wall_s``) in a sweep store under ``OUT/sweep-<experiment>/.store/``, and writes a
run folder ``OUT/sweep-<experiment>/<time>-<ranges>/`` with

* ``sweep.parquet``: one row per point: the swept values, the chosen measures, ``error``,
  ``wall_s`` and every parameter of the run;
* ``sweep.png``: each measure over the swept parameter (a line) or the two (a map);
* ``run.rrd``: the same charts in Rerun; ``summary.json``.

Everything that can be checked is checked before the first point runs: the ranges (step 0,
inverted, too many points without ``--yes``), the names (unknown, of another rig), every
point's values (ranges of the parameters) and the measures (against the experiment's list,
:mod:`rig.readout`, with the close names). For a rig that lists no measures they are named by
the runs' summaries: an unknown ``--measure`` is then refused after the first point (kept in
the store), before the others. The command ends with the table of the points.
"""
from __future__ import annotations

import math
import sys
import time
from decimal import Decimal, InvalidOperation
from functools import partial
from pathlib import Path

from models.parameters import ParameterError, parse_assignments
from rig import experiments
from rig.output import check_target
from rig.readout import check_measures
from rig.sweep import SweepResult, probe_scheduler, run_sweep
from rig.sweep_store import store_path

MAX_POINTS = 1000            # points a sweep may have without --yes
HARD_MAX_POINTS = 1_000_000  # never: a typo in a step, not a study
STORE_VERSION = 1            # of a stored point (experiment_point): part of the store's key (rig.sweep_store)
_SKIP = {"parameters", "options", "notes", "title", "parameter_set", "rig", "experiment"}


# --- ranges and points ----------------------------------------------------------------------------

def _number(text: str, name: str):
    """A float where ``text`` is a number (finite), else the text (an option's value)."""
    try:
        v = float(text)
    except ValueError:
        return text
    if not math.isfinite(v):
        raise ParameterError(f"--param {name}: {text!r} is not a finite number")
    return v


def parse_param(text: str) -> tuple[str, list]:
    """``NAME=START:STOP:STEP`` (STOP included when on the grid) or ``NAME=V1,V2,...``.

    >>> parse_param("k1=83:84:0.25")
    ('k1', [83.0, 83.25, 83.5, 83.75, 84.0])
    >>> parse_param("model=simplified,full")
    ('model', ['simplified', 'full'])
    """
    name, sep, spec = (s.strip() for s in text.partition("="))
    if not sep or not name or not spec:
        raise ParameterError(f"--param expects NAME=START:STOP:STEP or NAME=V1,V2,..., got {text!r}")
    if ":" not in spec:
        values = [v.strip() for v in spec.split(",")]
        if not all(values):
            raise ParameterError(f"--param {name}: an empty value in {spec!r}")
        return name, [_number(v, name) for v in values]
    parts = spec.split(":")
    try:
        start, stop, step = (Decimal(p.strip()) for p in parts) if len(parts) == 3 else (None,) * 3
    except InvalidOperation:
        start = None
    if start is None or not all(x.is_finite() for x in (start, stop, step)):
        raise ParameterError(f"--param {name}={spec}: expected START:STOP:STEP, three finite numbers")
    if step <= 0:
        raise ParameterError(f"--param {name}={spec}: the step is {step}; it must be > 0")
    if stop < start:
        raise ParameterError(f"--param {name}={spec}: inverted range (stop {stop} < start {start}); "
                             f"write {name}={stop}:{start}:{step}")
    count = int((stop - start) / step) + 1
    if count > HARD_MAX_POINTS:
        raise ParameterError(f"--param {name}={spec}: {count} values; at most {HARD_MAX_POINTS} (is the step right?)")
    return name, [float(start + i * step) for i in range(count)]


def point_count(axes: dict[str, list], zipped: bool = False) -> int:
    """How many points the axes make (the product of their lengths, or with ``zipped`` their
    common length), from the arithmetic alone: nothing is built."""
    lengths = {n: len(v) for n, v in axes.items()}
    if zipped:
        if len(set(lengths.values())) > 1:
            raise ParameterError(f"--zip needs parameters with as many values each, got {lengths}")
        return next(iter(lengths.values()), 0)
    return math.prod(lengths.values())


def check_point_count(count: int, yes: bool) -> None:
    """Refuse more than :data:`HARD_MAX_POINTS` points, and more than :data:`MAX_POINTS`
    without ``--yes``, before any point is built."""
    if count > HARD_MAX_POINTS:
        raise ParameterError(f"{count:.4g} points; a sweep has at most {HARD_MAX_POINTS} (is a step right?)")
    if count > MAX_POINTS and not yes:
        raise ParameterError(f"{count} points (more than {MAX_POINTS}); add --yes to run them all")


def sweep_points(axes: dict[str, list], zipped: bool = False) -> list[dict]:
    """The points of the axes: every combination (the first axis slowest), or with ``zipped``
    the i-th values together (all axes of one length)."""
    names = list(axes)
    if zipped:
        lengths = {n: len(v) for n, v in axes.items()}
        if len(set(lengths.values())) > 1:
            raise ParameterError(f"--zip needs parameters with as many values each, got {lengths}")
        return [dict(zip(names, combo)) for combo in zip(*axes.values())]
    import itertools
    return [dict(zip(names, combo)) for combo in itertools.product(*axes.values())]


def _other_rig(name: str, exp) -> str | None:
    """The rig whose experiments know ``name`` when ``exp``'s does not."""
    for group, items in experiments.by_rig().items():
        if group != exp.rig and any(name in e.parameters() or name in e.options() for e in items):
            return group
    return None


def check_names(exp, names) -> None:
    """Every swept name is a parameter or option of ``exp``; a clear error otherwise."""
    params, options = exp.parameters(), exp.options()
    for n in names:
        if n in params or n in options:
            continue
        other = _other_rig(n, exp)
        if other:
            raise ParameterError(f"{n} is a parameter of the {other} rig, not of {exp.name} ({exp.rig}); "
                                 f"`rig show {exp.name}` lists what it has")
        exp.setup({n: 0.0})  # the registry's own message: unknown name, close names
        raise ParameterError(f"{exp.name} has no parameter {n!r}")  # not reached: setup refused it


# --- the work at one point --------------------------------------------------------------------------

def _flat(d, prefix="") -> dict:
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_flat(v, key + "."))
        elif not prefix and k in _SKIP:
            continue
        else:
            out[key] = v
    return out


def _quiet(fraction, message="") -> None:
    pass


def experiment_point(spec: dict, point: dict) -> dict:
    """Run the experiment of ``spec`` (name, settings, params_file, duration) changed by
    ``point``; its summary flattened (``measured.x``, ``solve.wall_s``). Raises what the run
    raises (``RunFailed``: a diverged run fails its point)."""
    from rig.limits import allow_large
    from rig.study import RunRequest
    allow_large(spec.get("yes", False))   # in a worker too
    exp = experiments.get(spec["experiment"])
    setup = exp.setup({**spec["settings"], **point}, spec["params_file"], spec["duration"], spec.get("force", False),
                      spec.get("friction"))
    result = exp.run(RunRequest(setup.params, setup.options, setup.duration, False, _quiet, None, None,
                                setup.friction))
    return _flat(result.summary())


def friction_key(text: str) -> dict:
    """What a sweep's store is keyed by for ``--friction``: the text and the SHA-256 of the file
    it names (a changed file starts a new store)."""
    import hashlib
    path = Path(text.rsplit(":", 1)[0] if text.rsplit(":", 1)[0].endswith(".py") else text)
    path = path / "fit.json" if path.is_dir() else path
    return {"text": text, "sha256": hashlib.sha256(path.read_bytes()).hexdigest() if path.is_file() else None}


def resolve_measures(names: list[str], row: dict) -> list[str]:
    """The result keys of ``names`` (a key, or a key of ``measured``); all scalar measured
    figures when ``names`` is empty. An unknown name fails, listing the known ones."""
    if not names:
        return [k for k, v in row.items() if k.startswith("measured.") and isinstance(v, (int, float, bool))
                or k.startswith("measured.") and v is None]
    keys = []
    for n in names:
        key = n if n in row else f"measured.{n}"
        if key not in row:
            known = ", ".join(k.removeprefix("measured.") for k in row if k.startswith("measured."))
            raise ParameterError(f"unknown measure {n!r}: the runs' summaries have {known} "
                                 "(and solve.wall_s, duration_s, ...)")
        keys.append(key)
    return keys


# --- the command --------------------------------------------------------------------------------------

def add_arguments(s) -> None:
    """The arguments of ``rig sweep`` (its parser made by :mod:`rig.cli`)."""
    s.add_argument("name", help="experiment name (see `rig list`)")
    s.add_argument("--param", action="append", metavar="NAME=RANGE", required=True,
                   help="a swept parameter: NAME=START:STOP:STEP or NAME=V1,V2,... (repeatable)")
    how = s.add_mutually_exclusive_group()
    how.add_argument("--grid", action="store_true", help="every combination of the values (default)")
    how.add_argument("--zip", action="store_true", help="the i-th values of every --param together")
    s.add_argument("--measure", action="append", metavar="NAME", default=[],
                   help="a figure of the run's summary to keep and plot (default: every measured figure)")
    s.add_argument("--set", action="append", metavar="NAME=VALUE", help="a fixed change (repeatable)")
    s.add_argument("--params", metavar="FILE", help="parameters and options from a TOML file")
    s.add_argument("--force", action="store_true", help="apply a parameter file of another experiment")
    from rig.cli import add_friction
    add_friction(s)
    s.add_argument("--duration", type=float, help="simulated time of each run, s")
    s.add_argument("--workers", type=int, help="local worker processes (default: all cores; 1: in this process)")
    s.add_argument("--scheduler", metavar="ADDR", help="a running Dask scheduler, tcp://HOST:PORT")
    s.add_argument("--out", default="runs", help="output directory (default: runs)")
    s.add_argument("--yes", action="store_true", help=f"allow more than {MAX_POINTS} points, and large runs "
                   "(rig.limits)")
    s.set_defaults(func=main)


def plan(args) -> dict:
    """Everything checked and laid out before the first point runs."""
    exp = experiments.get(args.name)
    check_measures(args.measure, exp)   # before the first point (a rig without a list: after it)
    axes = dict(parse_param(p) for p in args.param)
    if len(axes) < len(args.param):
        raise ParameterError("a parameter is given twice in --param")
    settings = parse_assignments(args.set or [])
    check_names(exp, axes)
    both = set(axes) & set(settings)
    if both:
        raise ParameterError(f"{', '.join(sorted(both))}: given by --set and --param; keep one")
    if args.workers is not None and args.workers < 1:
        raise ParameterError(f"--workers must be >= 1, got {args.workers}")
    if args.scheduler:
        probe_scheduler(args.scheduler)
    check_point_count(point_count(axes, zipped=args.zip), args.yes)
    if args.yes:
        from rig.limits import allow_large
        allow_large()   # the points' set-ups are checked with it
    parent = check_target(Path(args.out) / f"sweep-{exp.name}")   # before any work, as rig run's
    friction = getattr(args, "friction", None)
    base = exp.setup(settings, args.params, args.duration, args.force, friction)
    points = sweep_points(axes, zipped=args.zip)
    params = []
    for p in points:  # every point's values in their ranges, before any runs
        try:
            params.append(exp.setup({**settings, **p}, args.params, args.duration, args.force,
                                    friction).params.as_dict())
        except ParameterError as e:
            raise ParameterError(f"point {p}: {e}") from None
    # a file's law cannot be pickled: each point carries its text and each worker loads it
    spec = {"experiment": exp.name, "settings": settings, "params_file": args.params, "duration": args.duration,
            "yes": bool(args.yes), "force": args.force, "friction": friction}
    context = {"experiment": exp.name, "duration": args.duration, "params": base.params.as_dict(),
               "options": base.options.as_dict(), **({"friction": friction_key(friction)} if friction else {})}
    return {"exp": exp, "axes": axes, "points": points, "params": params, "spec": spec, "context": context,
            "store": store_path(parent / ".store", exp.name, context, STORE_VERSION), "parent": parent}


def main(args) -> int:
    """``rig sweep``: plan, run (first point first: it names the measures), write."""
    from rig import sweep_outputs
    from rig.sweep import read_store

    pl = plan(args)
    func = partial(experiment_point, pl["spec"])
    points, store = pl["points"], pl["store"]
    kw = {"context": pl["context"], "workers": args.workers, "scheduler": args.scheduler}
    print(f"rig sweep {pl['exp'].name}: {len(points)} points; store {store}", file=sys.stderr)
    t0 = time.perf_counter()
    try:
        stored = [r["result"] for r in read_store(store, pl["context"]).values() if r["error"] is None]
        first = 0
        if not stored:  # the first point, here: its summary names the measures
            print(f"  the first point, here (its summary names the measures): {points[0]}", file=sys.stderr)
            one = run_sweep(func, points[:1], store, workers=1, progress=None, context=pl["context"])
            if one.failed:
                raise ParameterError(f"the first point {points[0]} failed, before the others ran: {one.errors[0]}")
            stored, first = one.results, one.computed
        measures = resolve_measures(args.measure, stored[0])
        res = run_sweep(func, points, store, **kw)
        res.computed, res.resumed = res.computed + first, res.resumed - first  # counts of this command
    except KeyboardInterrupt:
        print(f"interrupted; the finished points are kept in {store}: the same command resumes", file=sys.stderr)
        return 130
    folder = sweep_outputs.write(pl, res, measures, args, time.perf_counter() - t0)
    print(f"\n{sweep_outputs.table_text(folder / 'sweep.parquet', pl, measures)}\n")
    print(f"wrote {folder}/ (sweep.parquet, sweep.png, run.rrd, summary.json)")
    return _report_failures(res, store)


def _report_failures(res: SweepResult, store: Path) -> int:
    if not res.failed:
        return 0
    first = "; ".join(f"{res.points[i]}: {res.errors[i]}" for i in res.failed[:3])
    print(f"error: {len(res.failed)} of {len(res.points)} points failed ({first}); their rows say so, "
          f"the store {store} keeps the rest: the same command retries only the failed ones", file=sys.stderr)
    return 3
