"""Calibration: search free parameters, inside bounds, so that measured figures hit targets.

The search is rig-independent: it is handed an ``evaluate(point) -> {figure: value}``
function (top-level and picklable, so that :func:`rig.sweep.run_sweep` can run it on worker
processes), the free parameters with their bounds and the target figures. Both methods
start from an initial design, the start point and a Latin hypercube of points inside the
bounds (``scipy.stats.qmc``), evaluated in parallel by :func:`rig.sweep.run_sweep`; then

* ``local``: ``scipy.optimize.minimize`` with the bounded Nelder-Mead method from the best
  of them, one evaluation at a time, until the budget is spent; or
* ``evolution``: ``scipy.optimize.differential_evolution`` with the design as its first
  population, each generation evaluated in parallel, for the generations the budget holds.

Neither uses gradients: stick-slip figures jump between frequency plateaus as parameters move
(docs/calibration.md), so finite differences would follow the jumps.

The cost is the sum over the targets of the squared relative residual
``((figure - target) / |target|)^2``; a figure that cannot be measured (no stick-slip, a
failed run) costs :data:`MISSING_COST` per target. Every evaluation goes into the log
(:class:`EvaluationLog`, CSV appended as it arrives) and into the sweep's checkpoint, so the
same command resumes; Ctrl-C stops the search and keeps the best so far
(:attr:`Calibration.interrupted`).
"""
from __future__ import annotations

import csv
import math
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from models.parameters import ParameterError, ParameterSet
from rig import sweep

#: Cost of one target whose figure could not be measured (a 316 % miss costs as much).
MISSING_COST = 10.0
#: Default search range of a free parameter without bounds: its start value / and * this factor.
DEFAULT_SPAN = 3.0


@dataclass(frozen=True)
class Free:
    """A free parameter and the interval it is searched in (its unit)."""

    name: str
    low: float
    high: float
    unit: str = ""

    def value(self, u: float) -> float:
        """The value at the normalized coordinate ``u`` in [0, 1]."""
        return self.low + float(np.clip(u, 0.0, 1.0)) * (self.high - self.low)

    def coordinate(self, value: float) -> float:
        """The normalized coordinate of ``value``."""
        return (value - self.low) / (self.high - self.low)


def parse_free(items: Sequence[str], params: ParameterSet) -> list[Free]:
    """``--free NAME`` or ``--free NAME=LOW:HIGH`` items as :class:`Free`, checked against ``params``.

    Without bounds, a parameter is searched from its value / :data:`DEFAULT_SPAN` to its value
    * :data:`DEFAULT_SPAN`, cut to its allowed range. Unknown names, bounds outside the
    allowed range, or LOW >= HIGH raise :class:`ParameterError` naming the item.
    """
    if not items:
        raise ParameterError("name at least one free parameter: --free NAME or --free NAME=LOW:HIGH")
    out = []
    for item in items:
        name, _, bounds = item.partition("=")
        name = name.strip()
        if name in (f.name for f in out):
            raise ParameterError(f"--free {item!r}: {name!r} is named twice")
        try:
            p = params.parameter(name)
        except ParameterError as e:
            raise ParameterError(f"--free {item!r}: {e}") from None
        if bounds:
            lo_text, sep, hi_text = bounds.partition(":")
            if not sep:
                raise ParameterError(f"--free {item!r}: bounds must be LOW:HIGH in {p.unit}")
            try:
                lo, hi = p.check(lo_text, params.name), p.check(hi_text, params.name)
            except ParameterError as e:
                raise ParameterError(f"--free {item!r}: bound {e}") from None
        else:
            if p.value == 0.0:
                raise ParameterError(f"--free {item!r}: {name} is 0, give bounds: --free {name}=LOW:HIGH "
                                     f"within {p.range_text()} {p.unit}")
            lo, hi = sorted((p.value / DEFAULT_SPAN, p.value * DEFAULT_SPAN))
            lo, hi = _clip_to_range(p, lo), _clip_to_range(p, hi)
        if not lo < hi:
            raise ParameterError(f"--free {item!r}: LOW must be below HIGH (got {lo:g}:{hi:g} {p.unit})")
        out.append(Free(name, lo, hi, p.unit))
    return out


def _clip_to_range(p, v: float) -> float:
    """``v`` moved just inside the allowed range of parameter ``p``."""
    lo = p.low if not p.low_open else p.low + 1e-9 * max(abs(p.low), 1.0)
    hi = p.high if not p.high_open else p.high - 1e-9 * max(abs(p.high), 1.0)
    return float(min(max(v, lo), hi))


def parse_targets(items: Sequence[str], known: Sequence[str]) -> dict[str, float | None]:
    """``--target NAME=VALUE`` (a measured value) or ``--target NAME`` (taken from a recording)
    as ``{name: value or None}``; an unknown name or a value that is no finite number raises
    :class:`ParameterError` naming the item and the known names."""
    out: dict[str, float | None] = {}
    for item in items:
        name, sep, text = item.partition("=")
        name = name.strip()
        if name in out:
            raise ParameterError(f"--target {name} is given twice: keep one")
        if name not in known:
            import difflib
            close = difflib.get_close_matches(name, list(known), n=3, cutoff=0.5)
            hint = f"; did you mean {' or '.join(map(repr, close))}?" if close else ""
            raise ParameterError(f"--target {item!r}: unknown figure {name!r}{hint} Known: {', '.join(known)}")
        if sep:
            try:
                value = float(text)
            except ValueError:
                value = math.nan
            if not math.isfinite(value):
                raise ParameterError(f"--target {item!r}: the value must be a finite number, got {text!r}")
            out[name] = value
        else:
            out[name] = None
    return out


def cost(figures: Mapping[str, object] | None, targets: Mapping[str, float]) -> tuple[float, dict]:
    """The cost of ``figures`` against ``targets`` and the relative residual of each target
    (figure / target - 1; NaN where the figure is missing)."""
    total, residuals = 0.0, {}
    for name, target in targets.items():
        v = (figures or {}).get(name)
        v = math.nan if v is None else float(v)
        r = (v - target) / max(abs(target), 1e-12)
        residuals[name] = r
        total += r * r if math.isfinite(r) else MISSING_COST
    return total, residuals


class EvaluationLog:
    """Every evaluation, in order: kept in memory and appended to a CSV file as it arrives."""

    def __init__(self, path: Path, free: Sequence[Free], targets: Mapping[str, float]):
        self.path, self.rows = path, []
        self.columns = (["evaluation", "stage"] + [f.name for f in free] + list(targets)
                        + [f"residual_{k}" for k in targets] + ["cost", "error", "wall_s"])
        path.parent.mkdir(parents=True, exist_ok=True)
        self._file = path.open("w", newline="", encoding="utf-8")
        self._csv = csv.DictWriter(self._file, self.columns)
        self._csv.writeheader()

    def add(self, row: dict) -> None:
        row = {"evaluation": len(self.rows), **row}
        self.rows.append(row)
        self._csv.writerow({k: row.get(k) for k in self.columns})
        self._file.flush()

    def close(self) -> None:
        self._file.close()

    def to_parquet(self, path: Path) -> None:
        """The log as a Parquet table (written atomically)."""
        from rig.output import write_table
        write_table(path, {k: [r.get(k) for r in self.rows] for k in self.columns})


def evaluations_figure(rows: Sequence[Mapping], free: Sequence[Free], targets: Mapping[str, float],
                       units: Mapping[str, str], title: str = ""):
    """The search at a glance: each target's figure over the evaluations (its target dashed,
    the best ringed), then each free parameter; every axis with its unit (``units``: figure
    name to unit)."""
    from matplotlib.figure import Figure

    names = list(targets) + [f.name for f in free]
    fig = Figure(figsize=(7.0, 1.9 * len(names) + 0.9), layout="constrained")
    axes = fig.subplots(len(names), 1, squeeze=False, sharex=True)[:, 0]
    n = np.array([r["evaluation"] for r in rows], float)
    best = int(np.nanargmin([_num(r.get("cost")) for r in rows])) if rows else None
    for ax, name in zip(axes, names):
        y = np.array([_num(r.get(name)) for r in rows])
        ax.plot(n, y, ".", ms=4, color="#1f4e79")
        if name in targets:
            ax.axhline(targets[name], ls="--", lw=1.0, color="#d95f02", label="target")
            ax.legend(fontsize=7, loc="best")
        if best is not None:
            ax.plot(n[best], y[best], "o", mfc="none", ms=9, color="#2ca02c")
        unit = units.get(name) or next((f.unit for f in free if f.name == name), "")
        ax.set_ylabel(f"{name}\n[{unit if unit not in ('', '-') else '-'}]", fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("evaluation [-] (ringed: the best)")
    fig.suptitle(title or "calibration", fontsize=10)
    return fig


@dataclass
class Calibration:
    """The outcome of a search.

    Attributes
    ----------
    free : list of Free
    targets : dict
        Figure name to target value.
    best : dict
        The best evaluation's row (free values, figures, residuals, cost).
    start : dict or None
        The start point's row (the set before calibration).
    evaluations : int
    interrupted : bool
        Ctrl-C stopped the search; ``best`` is the best so far.
    message : str
        How the local search ended.
    """

    free: list
    targets: dict
    best: dict = field(default_factory=dict)
    start: dict | None = None
    evaluations: int = 0
    interrupted: bool = False
    message: str = ""

    @property
    def values(self) -> dict[str, float]:
        """The calibrated values of the free parameters."""
        return {f.name: float(self.best[f.name]) for f in self.free}


def search(evaluate: Callable[[dict], dict], free: Sequence[Free], targets: Mapping[str, float],
           start: Mapping[str, float], log: EvaluationLog, store: Path, *, budget: int = 40,
           n_initial: int | None = None, workers: int | None = None, context: Mapping | None = None,
           baseline: Mapping[str, float] | None = None, progress=None, seed: int = 0,
           method: str = "local") -> Calibration:
    """Search the free parameters (see the module docstring).

    Parameters
    ----------
    evaluate : callable(point) -> dict
        Top-level function (or ``functools.partial`` of one): the measured figures at a point
        ``{name: value}`` of parameter values.
    free : list of Free
    targets : mapping
        Figure name to target value.
    start : mapping
        The values the search starts from (fixed settings and the free parameters' values).
    log : EvaluationLog
    store : path
        The store of the sweep machinery (a rerun of the same calibration resumes from it).
    budget : int
        Evaluations in all (baseline and initial design included).
    n_initial : int, optional
        Points of the initial design besides the start (default ``max(4, 4 * len(free))``).
    workers : int, optional
        Processes for the initial design (default: all cores).
    baseline : mapping, optional
        A point evaluated once beside the start, for comparison (not searched), e.g. Table 1.
    progress : callable(str), optional
        Told a one-line state after every evaluation.
    method : str
        ``local``: the initial design, then bounded Nelder-Mead from its best point;
        ``evolution``: differential evolution whose first population is the initial design,
        every generation evaluated in parallel.
    """
    if method not in METHODS:
        raise ParameterError(f"--method {method!r}: one of {', '.join(METHODS)}")
    d = len(free)
    n_initial = max(4, 4 * d) if n_initial is None else int(n_initial)
    needed = n_initial + 1 + (baseline is not None)
    if budget < needed:
        raise ParameterError(f"--budget {budget} is too small: the start, the initial design (and Table 1) "
                             f"take {needed} evaluations")
    result = Calibration(list(free), dict(targets))
    fixed = {k: v for k, v in start.items() if k not in {f.name for f in free}}
    say = progress or (lambda s: None)
    t0 = time.perf_counter()

    def point_of(u) -> dict:
        return {**fixed, **{f.name: f.value(x) for f, x in zip(free, u)}}

    def book(point, figures, error, wall, stage) -> float:
        c, res = cost(figures, targets) if error is None else (MISSING_COST * len(targets) * 10, {})
        row = {"stage": stage, **{f.name: point[f.name] for f in free},
               **{k: _num((figures or {}).get(k)) for k in targets},
               **{f"residual_{k}": v for k, v in res.items()}, "cost": c, "error": error, "wall_s": wall}
        log.add(row)
        if stage != "baseline" and (not result.best or c < result.best["cost"]):
            result.best = row
        result.evaluations = len(log.rows)
        if result.best:
            say(f"{len(log.rows)}/{budget} evaluations, {time.perf_counter() - t0:.0f} s; best cost "
                f"{result.best['cost']:.3g} at " + ", ".join(f"{f.name}={result.best[f.name]:.5g}" for f in free))
        return c

    def costs_of(points, stage, n_workers) -> list[float]:
        # in chunks of two points per worker, booked as each chunk ends: Ctrl-C loses at most the
        # chunk in flight from the log (its finished points stay in the store for a rerun)
        chunk = 2 * (n_workers or sweep.default_workers())
        costs = []
        for i in range(0, len(points), chunk):
            part = points[i:i + chunk]
            res = sweep.run_sweep(evaluate, part, store, workers=n_workers, context=context,
                                  progress=(lambda st: say(f"{stage}: {st}")) if len(part) > 1 else None)
            costs += [book(p, r, e, w, stage) for p, r, e, w in zip(part, res.results, res.errors, res.wall_s)]
        return costs

    from scipy.stats import qmc

    u_start = np.array([np.clip(f.coordinate(start[f.name]), 0.0, 1.0) for f in free])
    design = np.vstack([u_start, qmc.LatinHypercube(d, seed=seed).random(n_initial)])
    try:
        if baseline is not None:
            costs_of([dict(baseline)], "baseline", 1)
            result.start = log.rows[-1]
        if method == "evolution":
            _evolve(costs_of, point_of, design, budget - len(log.rows), workers, seed, result)
        else:
            costs_of([point_of(u) for u in design], "design", workers)
            _local(costs_of, point_of, free, budget, result)
        if result.start is None:
            result.start = next(r for r in log.rows if r["stage"] == "design")
    except KeyboardInterrupt:
        result.interrupted = True
        result.message = f"interrupted after {len(log.rows)} evaluations: the best so far is kept"
    return result


#: The search methods of :func:`search`.
METHODS = ("local", "evolution")


def _local(costs_of, point_of, free, budget: int, result: Calibration) -> None:
    """Bounded Nelder-Mead from the best point so far, one evaluation at a time."""
    from scipy.optimize import minimize

    left = budget - result.evaluations
    if left <= 0:
        result.message = "the budget ended with the initial design"
        return
    u_best = np.array([f.coordinate(result.best[f.name]) for f in free])

    def objective(u):
        if result.evaluations >= budget:
            raise _BudgetSpent
        return costs_of([point_of(u)], "local", 1)[0]

    try:
        opt = minimize(objective, u_best, method="Nelder-Mead", bounds=[(0.0, 1.0)] * len(free),
                       options={"maxfev": left, "initial_simplex": _initial_simplex(u_best, 0.1),
                                "xatol": 1e-4, "fatol": 1e-8})
        result.message = f"Nelder-Mead: {opt.message}"
    except _BudgetSpent:
        result.message = f"Nelder-Mead: the budget of {budget} evaluations is spent"


def _evolve(costs_of, point_of, design: np.ndarray, left: int, workers, seed: int, result: Calibration) -> None:
    """``scipy.optimize.differential_evolution`` started from ``design`` as its population,
    each generation evaluated in parallel on the sweep machinery, for as many generations as
    the budget ``left`` holds (no gradient polish: the figures jump between plateaus)."""
    from scipy.optimize import differential_evolution

    generations = left // len(design) - 1   # >= 0: search() refuses a budget below the design
    stage = ["design"]

    def evaluate_population(_func, population):
        costs = costs_of([point_of(u) for u in population], stage[0], workers)
        stage[0] = "evolution"
        return costs

    opt = differential_evolution(lambda u: math.nan, [(0.0, 1.0)] * design.shape[1], init=design,
                                 maxiter=generations, polish=False, seed=seed, tol=0.0, updating="deferred",
                                 workers=evaluate_population)
    result.message = f"differential evolution, {generations} generations of {len(design)}: {opt.message}"


class _BudgetSpent(Exception):
    """The local search reached the evaluation budget."""


def _initial_simplex(u: np.ndarray, size: float) -> np.ndarray:
    """A simplex of edge ``size`` (normalized units) at ``u``, pointing into the unit box."""
    pts = [u]
    for i in range(len(u)):
        v = u.copy()
        v[i] = u[i] + size if u[i] + size <= 1.0 else u[i] - size
        pts.append(v)
    return np.array(pts)


def _num(v) -> float:
    return math.nan if v is None else float(v)


def progress_in_place(label: str) -> Callable[[str], None]:
    """A progress report on stderr: one line rewritten in place on a terminal, else a line
    at most every 5 s."""
    last = [-math.inf]

    def report(state: str) -> None:
        if sys.stderr.isatty():
            print(f"\r\033[K  {label}: {state}", end="", file=sys.stderr, flush=True)
        elif time.monotonic() - last[0] >= 5.0:
            last[0] = time.monotonic()
            print(f"  {label}: {state}", file=sys.stderr, flush=True)
    return report
