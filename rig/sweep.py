"""Parameter sweeps: one function over many parameter points, on Dask, resumable.

``run_sweep(func, points, store)`` evaluates ``func(point) -> dict`` for every point and
stores each result in a Parquet store (:mod:`rig.sweep_store`) the moment it arrives. The
points run on ``dask.distributed``: an embedded local cluster by default (one single-threaded
worker process per core, every listener on 127.0.0.1, no dashboard; kept for the next sweep
of this process, so workers keep their imports), or a running cluster given by its scheduler
address; ``workers=1`` runs in this process (for debugging). Ctrl-C, kill -9 or a lost worker
lose nothing stored: the same call again computes only what is missing. A point whose
function raises (a diverged run, ``RunFailed``, a worker lost for good) is stored with its
error, and retried on the next run; the sweep goes on.

``func`` must be picklable (a top-level function or a ``functools.partial`` of one); each
worker builds its own model (Exudyn models with user functions cannot be pickled,
docs/engine_notes.md section 7).

>>> pts = grid(model=[0, 1], k1=[83.0, 84.0])
>>> [(p["model"], p["k1"]) for p in pts]
[(0, 83.0), (0, 84.0), (1, 83.0), (1, 84.0)]
"""
from __future__ import annotations

import atexit
import itertools
import math
import os
import re
import sys
import time
import traceback
import uuid
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from models.parameters import ParameterError
from rig.output import jsonable
from rig.sweep_store import Store, StoreBusy, StoreMismatch, point_key, read_store

#: The old name of :class:`rig.sweep_store.StoreMismatch` (a store of another sweep).
CheckpointMismatch = StoreMismatch
#: The old name of :func:`rig.sweep_store.read_store`.
read_checkpoint = read_store
__all__ = ["CheckpointMismatch", "StoreBusy", "StoreMismatch", "SweepProgress", "SweepResult", "grid",
           "point_key", "read_checkpoint", "read_store", "run_sweep"]


# --- points -----------------------------------------------------------------------------------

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
    values = [[jsonable(v) for v in axes[n]] for n in names]
    return [dict(zip(names, combo)) for combo in itertools.product(*values)]


# --- progress ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class SweepProgress:
    """State of a running sweep.

    Attributes
    ----------
    done, total : int
        Points finished (including those from the store) and all points.
    computed : int
        Points computed in this run (failed ones included).
    failed : int
        Points of this run whose function raised.
    elapsed_s : float
        Wall time since this run started computing, s.
    resumed : int
        Points taken from the store.
    """

    done: int
    total: int
    computed: int
    failed: int
    elapsed_s: float
    resumed: int = 0

    @property
    def fraction(self) -> float:
        return self.done / self.total if self.total else 1.0

    @property
    def left(self) -> int:
        return self.total - self.done

    @property
    def rate_per_s(self) -> float:
        """Points computed per wall-clock second in this run (0 before the first)."""
        return self.computed / self.elapsed_s if self.elapsed_s > 0 else 0.0

    @property
    def eta_s(self) -> float:
        """Expected wall time to finish, s, from this run's rate (inf before the first point)."""
        if self.left == 0:
            return 0.0
        rate = self.rate_per_s
        return self.left / rate if rate > 0 else math.inf

    def __str__(self) -> str:
        eta = "?" if math.isinf(self.eta_s) else _clock(self.eta_s)
        store = f", {self.resumed} from the store" if self.resumed else ""
        return (f"{self.done}/{self.total} points ({100 * self.fraction:.0f}%), {self.failed} failed, "
                f"{self.left} left{store}, {self.rate_per_s:.2f} points/s, elapsed {_clock(self.elapsed_s)}, "
                f"ETA {eta}")


def _clock(s: float) -> str:
    s = int(round(s))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"


class StderrProgress:
    """Default progress: one line on stderr updated in place (tqdm), and a closing line."""

    def __init__(self, label: str = "sweep"):
        self.label, self._bar = label, None

    def __call__(self, state: SweepProgress) -> None:
        from tqdm import tqdm

        if self._bar is None:
            self._bar = tqdm(total=state.total, initial=state.done, desc=f"  {self.label}:", file=sys.stderr,
                             bar_format="{desc} {n}/{total} |{bar:20}|{postfix}", dynamic_ncols=True,
                             mininterval=0.5 if sys.stderr.isatty() else 30.0)
        self._bar.set_postfix_str(str(state).split(", ", 1)[1], refresh=False)
        self._bar.update(state.done - self._bar.n)
        if state.left == 0:
            self.close()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None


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
        Points evaluated in this run and points taken from the store.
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
    checkpoint: Path | None = None  # the store folder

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


# --- running ----------------------------------------------------------------------------------

_INTERRUPT = "__interrupted__"


class _FuncInterrupt(KeyboardInterrupt):
    """``func`` itself raised KeyboardInterrupt (no signal reached the workers)."""


def _evaluate(func, index, point):
    """Run ``func(point)``: ``(index, result, error, wall_s)``; never raises."""
    t0 = time.perf_counter()
    try:
        result = func(dict(point))
        if not isinstance(result, Mapping):
            raise TypeError(f"sweep function must return a dict, got {type(result).__name__}")
        return index, jsonable(result), None, time.perf_counter() - t0
    except KeyboardInterrupt:
        return index, None, _INTERRUPT, time.perf_counter() - t0
    except Exception as e:  # recorded as a failed point, retried next run: the sweep goes on
        return index, None, _error_text(e), time.perf_counter() - t0


def _error_text(e: BaseException) -> str:
    tb = traceback.extract_tb(e.__traceback__)
    where = f" (at {Path(tb[-1].filename).name}:{tb[-1].lineno})" if tb else ""
    return f"{type(e).__name__}: {e}{where}"


def default_workers() -> int:
    """All cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def run_sweep(func: Callable[[dict], Mapping], points: Sequence[Mapping],
              store: str | os.PathLike, workers: int | None = None,
              progress: Callable[[SweepProgress], None] | str | None = "stderr",
              context: Mapping | None = None, scheduler: str | None = None) -> SweepResult:
    """Evaluate ``func`` at every point, on Dask, resumable from ``store``.

    Parameters
    ----------
    func : callable(dict) -> dict
        Picklable; its result must be JSON-like (numbers, strings, lists, arrays, dicts;
        NaN and inf are stored as null). It raises to fail a point (e.g. ``RunFailed``).
    points : sequence of dict
        Parameter points (see :func:`grid`); duplicates are evaluated once.
    store : path
        The store folder (:mod:`rig.sweep_store`); points already stored are not computed
        again, failed ones are retried. Its lock refuses a second sweep into it
        (:class:`StoreBusy`).
    workers : int, optional
        Local worker processes (default: all cores); 1 runs in this process. Ignored with
        ``scheduler``.
    progress : callable(SweepProgress), optional
        Called after every point; "stderr" (default): one line updated in place; None: silent.
    context : mapping, optional
        What else defines the sweep (fixed parameters, duration, code version), kept in the
        store: a store of another context raises :class:`StoreMismatch` rather than mixing.
    scheduler : str, optional
        Address of a running Dask scheduler (``tcp://HOST:PORT``) to run the points on.

    Returns
    -------
    SweepResult

    Raises
    ------
    KeyboardInterrupt
        On Ctrl-C (or if ``func`` raises it); everything finished so far is in the store.
    """
    store = Path(store)
    scheduler = scheduler or _SCHEDULER["address"]
    if progress == "stderr":
        progress = StderrProgress()
    points = [jsonable(dict(p)) for p in points]
    keys = [point_key(p) for p in points]
    context = None if context is None else jsonable(context)
    book = Store(store, context)
    try:
        return _run(func, points, keys, book, workers, progress, scheduler)
    finally:
        book.close()
        if hasattr(progress, "close"):
            progress.close()


def _run(func, points, keys, book, workers, progress, scheduler) -> SweepResult:
    book.pack()
    done = {k: r for k, r in book.records().items() if r["error"] is None}
    result = SweepResult(points, [None] * len(points), [None] * len(points), [math.nan] * len(points),
                         checkpoint=book.path)
    where: dict[str, list[int]] = {}
    for i, k in enumerate(keys):
        where.setdefault(k, []).append(i)
    for k in where.keys() & done.keys():
        for i in where[k]:
            result.results[i], result.wall_s[i] = done[k]["result"], done[k]["wall_s"]
    result.resumed = sum(len(where[k]) for k in where.keys() & done.keys())
    todo = [(idx[0], points[idx[0]]) for k, idx in where.items() if k not in done]
    state = {"done": result.resumed, "computed": 0, "failed": 0, "t0": time.perf_counter()}

    def report():
        if progress is not None:
            progress(SweepProgress(state["done"], len(points), state["computed"], state["failed"],
                                   time.perf_counter() - state["t0"], result.resumed))

    def receive(index, res, err, wall):
        if err == _INTERRUPT:
            raise _FuncInterrupt
        book.put(keys[index], points[index], res, err, wall)
        for i in where[keys[index]]:
            result.results[i], result.errors[i], result.wall_s[i] = res, err, wall
        state["done"] += len(where[keys[index]])
        state["computed"] += 1
        state["failed"] += err is not None
        report()

    try:
        if todo and (scheduler or (workers or default_workers()) > 1 and len(todo) > 1 and not _in_worker()):
            client = _client(scheduler, workers or default_workers())
            state["t0"] = time.perf_counter()  # the rate counts computing, not the cluster's start
            report()
            _run_dask(client, func, todo, receive, close=scheduler is not None)
        else:
            report()
            for index, point in todo:
                receive(*_evaluate(func, index, point))
    except KeyboardInterrupt:
        if hasattr(progress, "close"):
            progress.close()
        print(f"\n  sweep interrupted: {state['done']}/{len(points)} points kept in {book.path}; "
              "run the same sweep again to resume", file=sys.stderr, flush=True)
        raise
    if progress is not None and not todo:
        print(f"  sweep: {len(points)} of {len(points)} points from the store ({book.path})", file=sys.stderr)
    book.pack()
    result.computed = state["computed"]
    result.elapsed_s = time.perf_counter() - state["t0"]
    return result


# --- Dask ---------------------------------------------------------------------------------------

#: The scheduler's HTTP server (health routes; no dashboard) on a free loopback port, not 8787.
LOOPBACK_HTTP = {"dashboard": False, "dashboard_address": "127.0.0.1:0"}
_LOCAL: dict = {}  # the embedded cluster of this process: {"workers": n, "cluster": ..., "client": ...}


CONNECT_TIMEOUT_S = 20.0  # how long a scheduler address may take to answer
_SCHEDULER: dict = {"address": None}  # set by use_scheduler: where every later sweep runs
_ADDRESS = re.compile(r"^(tcp|tls)://[^\s:/]+:\d{1,5}$")


def check_scheduler(address: str) -> str:
    """``address`` if it has the form of a Dask scheduler address (``tcp://HOST:PORT``), else
    :class:`ParameterError` naming it."""
    if not isinstance(address, str) or not _ADDRESS.match(address) or not 0 < int(address.rsplit(":", 1)[1]) < 65536:
        raise ParameterError(f"scheduler {address!r} is not a Dask scheduler address: tcp://HOST:PORT "
                             "(port 1-65535)")
    return address


PROBE_TIMEOUT_S = 3.0  # how long the probe before the first point waits for a scheduler's port


def probe_scheduler(address: str) -> str:
    """``address`` (:func:`check_scheduler`) if a Dask scheduler answers there, else
    :class:`ParameterError` naming it: asked before the first point, not after it.

    A scheduler speaks first (its handshake, as soon as it accepts a connection): a ``tcp://``
    address where something accepts but says nothing is refused too (Dask's own client would
    wait for that handshake forever). A ``tls://`` address is only connected to."""
    import socket

    scheme, rest = check_scheduler(address).split("://", 1)
    host, port = rest.rsplit(":", 1)
    try:
        with socket.create_connection((host, int(port)), timeout=PROBE_TIMEOUT_S) as conn:
            if scheme == "tcp" and not conn.recv(1):
                raise ParameterError(f"scheduler {address} closed the connection at once: not a Dask scheduler")
            return address
    except socket.timeout:
        raise ParameterError(f"scheduler {address}: something accepts there but sent no Dask handshake within "
                             f"{PROBE_TIMEOUT_S:g} s: not a Dask scheduler") from None
    except OSError as e:
        raise ParameterError(f"scheduler {address}: nothing answers there within {PROBE_TIMEOUT_S:g} s "
                             f"({e.strerror or e}); start it, or leave out --scheduler to run here") from None


def use_scheduler(address: str | None) -> None:
    """Run every later sweep of this process, the studies' own included, on the Dask
    scheduler at ``address`` (``tcp://HOST:PORT``, probed now); None: back to the local cluster."""
    _SCHEDULER["address"] = None if address is None else probe_scheduler(address)


def _in_worker() -> bool:
    """True inside a Dask worker (a study sweeping inside a sweep point runs serially there)."""
    if "distributed" not in sys.modules:
        return False
    from distributed import get_worker
    try:
        get_worker()
        return True
    except ValueError:
        return False


def _client(scheduler: str | None, workers: int):
    """A client of the scheduler at ``scheduler``, or of this process's local cluster."""
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            return Client(check_scheduler(scheduler), timeout=f"{CONNECT_TIMEOUT_S}s", set_as_default=False)
        except (OSError, TimeoutError) as e:
            raise ParameterError(f"scheduler {scheduler}: no Dask scheduler answered within "
                                 f"{CONNECT_TIMEOUT_S:g} s ({e})") from None
    if _LOCAL.get("workers") != workers or _LOCAL["client"].status != "running":
        close_local_cluster()
        import logging
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=None, worker_dashboard_address=None, silence_logs=logging.ERROR,
                               scheduler_kwargs=LOOPBACK_HTTP)
        client = Client(cluster, set_as_default=False)
        client.register_plugin(_ignore_ctrl_c_plugin(), name="friction-rig-ignore-ctrl-c")
        _LOCAL.update(workers=workers, cluster=cluster, client=client)
        atexit.register(_close_at_exit)  # registered after distributed's own: runs before them
    return _LOCAL["client"]


def _ignore_ctrl_c_plugin():
    """A worker plugin: local workers leave Ctrl-C (sent to the whole terminal's process group)
    to the sweep, which stops them and keeps the store (set up on restarted workers too)."""
    from distributed import WorkerPlugin

    class IgnoreCtrlC(WorkerPlugin):
        def setup(self, worker) -> None:
            import signal
            import threading
            if threading.current_thread() is threading.main_thread():
                signal.signal(signal.SIGINT, signal.SIG_IGN)

    return IgnoreCtrlC()


def close_local_cluster() -> None:
    """Stop this process's local cluster (at exit, after Ctrl-C, or to free its workers)."""
    if _LOCAL:
        client, cluster = _LOCAL.pop("client"), _LOCAL.pop("cluster")
        _LOCAL.clear()
        try:
            client.close()
            cluster.close()
        except Exception:  # noqa: BLE001 - workers already gone (a kill, Ctrl-C): nothing left to stop
            pass


def _close_at_exit() -> None:
    """:func:`close_local_cluster` at exit, where a Ctrl-C would print a traceback."""
    try:
        close_local_cluster()
    except KeyboardInterrupt:
        pass


def _run_dask(client, func, todo, receive, close: bool) -> None:
    """Submit every point; receive results as they finish. Dask reruns the task of a lost
    worker on another; a point whose workers kept dying (``KilledWorker``) fails."""
    from distributed import as_completed

    tag = uuid.uuid4().hex[:12]
    futures = {client.submit(_evaluate, func, i, p, key=f"sweep-{tag}-{i}", pure=False): i for i, p in todo}
    try:
        for fut in as_completed(futures, loop=client.loop):
            try:
                item = fut.result()
            except Exception as e:  # noqa: BLE001 - a lost worker or a func that would not unpickle
                item = futures[fut], None, _error_text(e), math.nan
            receive(*item)
    except KeyboardInterrupt as e:
        client.cancel(list(futures))
        if not close and not isinstance(e, _FuncInterrupt):
            close_local_cluster()  # a Ctrl-C reached its workers too
        raise
    finally:
        if close:
            client.close()
