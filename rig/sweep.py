"""Parameter sweeps: one function over many parameter points, in parallel, resumable.

``run_sweep(func, points, checkpoint)`` evaluates ``func(point) -> dict`` for every point on
worker processes and appends each result to a JSON-lines checkpoint file the moment it
arrives. Ctrl-C stops the sweep and keeps what is computed; running the same sweep again
with the same checkpoint skips the points already done. An exception in one point is
recorded with its message and the sweep goes on.

``func`` must be a top-level (picklable) function; each worker builds its own model (Exudyn
models with user functions cannot be pickled, docs/engine_notes.md section 7).

>>> pts = grid(model=[0, 1], k1=[83.0, 84.0])
>>> [(p["model"], p["k1"]) for p in pts]
[(0, 83.0), (0, 84.0), (1, 83.0), (1, 84.0)]
"""
from __future__ import annotations

import itertools
import json
import math
import multiprocessing as mp
import os
import signal
import sys
import time
import traceback
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

_FORMAT = "friction-rig sweep checkpoint 1"


# --- points -----------------------------------------------------------------------------------

def _plain(x):
    """JSON-ready copy of ``x`` (numpy scalars and arrays to Python floats, ints, lists)."""
    if isinstance(x, Mapping):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple, np.ndarray)):
        return [_plain(v) for v in x]
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        v = float(x)
        return v if math.isfinite(v) else None
    return x


def grid(**axes: Iterable) -> list[dict]:
    """All combinations of the axis values, the first axis varying slowest.

    Parameters
    ----------
    **axes : iterables
        Axis name to its values, e.g. ``grid(model=[0, 1], k1=np.linspace(83, 88, 201))``.

    Returns
    -------
    list of dict
        One point per combination, values as plain Python numbers.
    """
    names = list(axes)
    values = [[_plain(v) for v in axes[n]] for n in names]
    return [dict(zip(names, combo)) for combo in itertools.product(*values)]


def point_key(point: Mapping) -> str:
    """The identity of a point in a checkpoint: canonical JSON (sorted keys, exact floats)."""
    return json.dumps(_plain(point), sort_keys=True, allow_nan=False)


# --- progress ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class SweepProgress:
    """State of a running sweep.

    Attributes
    ----------
    done, total : int
        Points finished (including those resumed from the checkpoint) and all points.
    computed : int
        Points computed in this run.
    failed : int
        Points whose function raised (in this run and resumed).
    elapsed_s : float
        Wall time of this run so far, s.
    """

    done: int
    total: int
    computed: int
    failed: int
    elapsed_s: float

    @property
    def fraction(self) -> float:
        return self.done / self.total if self.total else 1.0

    @property
    def rate_per_s(self) -> float:
        """Points computed per wall-clock second in this run."""
        return self.computed / self.elapsed_s if self.elapsed_s > 0 else 0.0

    @property
    def eta_s(self) -> float:
        """Expected wall time to finish, s (inf before the first point)."""
        rate = self.rate_per_s
        return (self.total - self.done) / rate if rate > 0 else math.inf

    def __str__(self) -> str:
        eta = "?" if math.isinf(self.eta_s) else _clock(self.eta_s)
        fail = f", {self.failed} failed" if self.failed else ""
        return (f"{self.done}/{self.total} points ({100 * self.fraction:.0f}%{fail}), "
                f"{self.rate_per_s:.2f} points/s, elapsed {_clock(self.elapsed_s)}, ETA {eta}")


def _clock(s: float) -> str:
    s = int(round(s))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"


class StderrProgress:
    """Default progress report: one line on stderr at most every ``every_s`` s, and at the end."""

    def __init__(self, every_s: float = 2.0, label: str = "sweep"):
        self.every_s, self.label, self._last = every_s, label, -math.inf

    def __call__(self, state: SweepProgress) -> None:
        now = time.monotonic()
        if now - self._last >= self.every_s or state.done == state.total:
            self._last = now
            print(f"  {self.label}: {state}", file=sys.stderr, flush=True)


# --- result -----------------------------------------------------------------------------------

@dataclass
class SweepResult:
    """The outcome of a sweep, in the order of the points given.

    Attributes
    ----------
    points : list of dict
    results : list of dict or None
        ``func(point)``; None where it failed (or was not reached).
    errors : list of str or None
        The error message of a failed point, else None.
    wall_s : list of float
        Wall time of each point's evaluation, s (NaN if not reached).
    computed, resumed : int
        Points evaluated in this run and points taken from the checkpoint.
    elapsed_s : float
        Wall time of the whole run, s.
    """

    points: list
    results: list
    errors: list
    wall_s: list
    computed: int = 0
    resumed: int = 0
    elapsed_s: float = 0.0
    checkpoint: Path | None = None

    @property
    def failed(self) -> list[int]:
        """Indices of the points whose function raised."""
        return [i for i, e in enumerate(self.errors) if e is not None]

    def rows(self) -> list[dict]:
        """One flat dict per point: its coordinates, its results, ``error`` and ``wall_s``."""
        out = []
        for p, r, e, w in zip(self.points, self.results, self.errors, self.wall_s):
            out.append({**p, **(r or {}), "error": e, "wall_s": w})
        return out

    def column(self, name: str) -> list:
        """The values of one coordinate or result over all points (None where missing)."""
        return [row.get(name) for row in self.rows()]

    def to_arrow(self):
        """The rows as a ``pyarrow.Table`` (list results become list columns)."""
        import pyarrow as pa
        return pa.Table.from_pylist(self.rows())

    def to_parquet(self, path: str | os.PathLike) -> None:
        """Write :meth:`to_arrow` to ``path`` atomically."""
        import pyarrow.parquet as pq
        path = Path(path)
        tmp = path.with_name(f".{path.name}.tmp")
        pq.write_table(self.to_arrow(), tmp)
        os.replace(tmp, path)


# --- checkpoint -------------------------------------------------------------------------------

class CheckpointMismatch(ValueError):
    """The checkpoint file belongs to a sweep with another context."""


def read_checkpoint(path: str | os.PathLike, context: Mapping | None = None) -> dict[str, dict]:
    """The records of a checkpoint by point key (the last record of a key wins).

    A last line cut short by a crash is ignored. Raises :class:`CheckpointMismatch` if the
    file's context differs from ``context``.
    """
    path = Path(path)
    if not path.exists():
        return {}
    records = {}
    with path.open("r", encoding="utf-8") as f:
        lines = f.read().split("\n")
    header = _parse(lines[0]) if lines else None
    if not header or header.get("format") != _FORMAT:
        raise CheckpointMismatch(f"{path} is not a sweep checkpoint (first line: {lines[0][:80]!r})")
    if context is not None and header.get("context") != _plain(context):
        raise CheckpointMismatch(f"{path} holds a sweep with another context "
                                 f"({header.get('context')} != {_plain(context)}); "
                                 "use another checkpoint path or delete this file")
    for line in lines[1:]:
        rec = _parse(line)
        if rec is not None and "key" in rec:
            records[rec["key"]] = rec
    return records


def _parse(line: str):
    try:
        return json.loads(line) if line.strip() else None
    except json.JSONDecodeError:
        return None  # a line cut short by a crash


class _Checkpoint:
    """Append-only JSON lines; each record is one complete line written and fsynced at once."""

    def __init__(self, path: Path, context: Mapping | None):
        path.parent.mkdir(parents=True, exist_ok=True)
        new = not path.exists() or path.stat().st_size == 0
        self.file = path.open("a", encoding="utf-8")
        if new:
            self._write({"format": _FORMAT, "context": _plain(context)})
        else:
            self._terminate_cut_line(path)

    def _terminate_cut_line(self, path: Path) -> None:
        with path.open("rb") as f:
            f.seek(-1, os.SEEK_END)
            if f.read(1) != b"\n":
                self.file.write("\n")  # a crash cut the last record: start a fresh line

    def _write(self, record: dict) -> None:
        self.file.write(json.dumps(record, allow_nan=False) + "\n")
        self.file.flush()
        os.fsync(self.file.fileno())

    def append(self, key: str, point, result, error, wall_s: float) -> None:
        self._write({"key": key, "point": _plain(point), "result": _plain(result),
                     "error": error, "wall_s": wall_s})

    def close(self) -> None:
        self.file.close()


# --- running ----------------------------------------------------------------------------------

def _ignore_sigint() -> None:
    """Workers leave Ctrl-C to the parent, which stops the pool and keeps the checkpoint."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


_INTERRUPT = "__interrupted__"


def _evaluate(task):
    """Run ``func(point)`` in a worker: ``(index, result, error, wall_s)``; never raises."""
    func, index, point = task
    t0 = time.perf_counter()
    try:
        result = func(dict(point))
        if not isinstance(result, Mapping):
            raise TypeError(f"sweep function must return a dict, got {type(result).__name__}")
        return index, _plain(result), None, time.perf_counter() - t0
    except KeyboardInterrupt:
        return index, None, _INTERRUPT, time.perf_counter() - t0
    except Exception as e:  # recorded, not fatal: the sweep goes on
        where = traceback.extract_tb(e.__traceback__)[-1]
        msg = f"{type(e).__name__}: {e} (at {Path(where.filename).name}:{where.lineno})"
        return index, None, msg, time.perf_counter() - t0


def default_workers() -> int:
    """All cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def run_sweep(func: Callable[[dict], Mapping], points: Sequence[Mapping],
              checkpoint: str | os.PathLike, workers: int | None = None,
              progress: Callable[[SweepProgress], None] | str | None = "stderr",
              context: Mapping | None = None, mp_context: str = "spawn") -> SweepResult:
    """Evaluate ``func`` at every point, in parallel, resumable from ``checkpoint``.

    Parameters
    ----------
    func : callable(dict) -> dict
        A top-level function; its result must be JSON-like (numbers, strings, lists, arrays).
    points : sequence of dict
        Parameter points (see :func:`grid`); duplicates are evaluated once.
    checkpoint : path
        JSON-lines file that receives every result as it arrives; points already in it are
        skipped (a failed point is retried).
    workers : int, optional
        Worker processes (default: all cores). 1 runs in this process, without a pool.
    progress : callable(SweepProgress), optional
        Called after every point; "stderr" (default): a line on stderr every 2 s; None: silent.
    context : mapping, optional
        What else defines the sweep (fixed parameters, duration, code version). Stored in
        the checkpoint; resuming from a checkpoint of another context raises
        :class:`CheckpointMismatch` rather than mixing results.
    mp_context : str
        ``multiprocessing`` start method ("spawn": workers start clean, safe with threads).

    Returns
    -------
    SweepResult

    Raises
    ------
    KeyboardInterrupt
        On Ctrl-C (or if ``func`` raises it), after the pool is stopped; everything computed
        so far is in the checkpoint.
    """
    checkpoint = Path(checkpoint)
    if progress == "stderr":
        progress = StderrProgress()
    points = [_plain(dict(p)) for p in points]
    keys = [point_key(p) for p in points]
    t_start = time.perf_counter()
    done = {k: r for k, r in read_checkpoint(checkpoint, context).items() if r.get("error") is None}
    result = SweepResult(points, [None] * len(points), [None] * len(points), [math.nan] * len(points),
                         checkpoint=checkpoint)
    where = {}
    for i, k in enumerate(keys):
        where.setdefault(k, []).append(i)
    for k, idx in where.items():
        if k in done:
            for i in idx:
                result.results[i], result.wall_s[i] = done[k]["result"], done[k]["wall_s"]
    result.resumed = sum(len(where[k]) for k in where if k in done)
    todo = [(func, idx[0], points[idx[0]]) for k, idx in where.items() if k not in done]
    state = {"done": result.resumed, "computed": 0, "failed": 0}

    def report():
        if progress is not None:
            progress(SweepProgress(state["done"], len(points), state["computed"], state["failed"],
                                   time.perf_counter() - t_start))

    def receive(index, res, err, wall):
        if err == _INTERRUPT:
            raise KeyboardInterrupt
        book.append(keys[index], points[index], res, err, wall)
        for i in where[keys[index]]:
            result.results[i], result.errors[i], result.wall_s[i] = res, err, wall
        state["done"] += len(where[keys[index]])
        state["computed"] += 1
        state["failed"] += err is not None
        report()

    book = _Checkpoint(checkpoint, context)
    workers = default_workers() if workers is None else int(workers)
    try:
        report()
        if workers <= 1 or len(todo) <= 1:
            for task in todo:
                receive(*_evaluate(task))
        else:
            _run_pool(todo, min(workers, len(todo)), mp_context, receive)
    except KeyboardInterrupt:
        print(f"\n  sweep interrupted: {state['done']}/{len(points)} points kept in {checkpoint}; "
              "run the same sweep again to resume", file=sys.stderr, flush=True)
        raise
    finally:
        book.close()
    result.computed = state["computed"]
    result.elapsed_s = time.perf_counter() - t_start
    return result


def _run_pool(todo, workers, mp_context, receive) -> None:
    pool = mp.get_context(mp_context).Pool(workers, initializer=_ignore_sigint)
    try:
        for item in pool.imap_unordered(_evaluate, todo, chunksize=1):
            receive(*item)
        pool.close()
    except BaseException:
        pool.terminate()  # Ctrl-C: stop the workers now, the checkpoint has the rest
        raise
    finally:
        pool.join()
