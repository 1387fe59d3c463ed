"""Writing run folders: atomically, and never over another run.

Everything a run writes goes into a hidden staging folder next to the target; only when the
run has finished is the staging folder renamed onto the target. An error or Ctrl-C removes
the staging folder and leaves everything else as it was.

Runs are kept: each run of an experiment gets a folder of its own, named by when it ran and
what was changed (``runs/case4/20261215-091500-k1=400/``, ``...-quick/``), and
``runs/case4/latest`` points to the newest (:func:`run_folder`).
"""
from __future__ import annotations

import contextlib
import json
import math
import os
import re
import shutil
import tempfile
import time
from collections.abc import Mapping
from pathlib import Path

import numpy as np


@contextlib.contextmanager
def staged_folder(target: str | os.PathLike):
    """Yield a staging folder; rename it onto ``target`` when the block succeeds (an older
    folder of that name is replaced)."""
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=f".{target.name}.partial-", dir=target.parent))
    try:
        yield stage
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise
    old = None
    if target.exists():
        old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=target.parent))
        os.replace(target, old / target.name)
    os.chmod(stage, 0o755)  # mkdtemp makes it private
    os.replace(stage, target)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


LATEST = "latest"
_MAX_NAME = 96


def run_folder_name(changes: Mapping[str, object], quick: bool = False, stamp: str | None = None) -> str:
    """The folder name of a run: its time, ``quick``, and what was changed.

    >>> run_folder_name({"k1": 400.0, "model": "full"}, quick=True, stamp="20261215-091500")
    '20261215-091500-quick-k1=400-model=full'
    """
    parts = [stamp or time.strftime("%Y%m%d-%H%M%S")] + (["quick"] if quick else [])
    for k, v in changes.items():
        text = f"{v:g}" if isinstance(v, float) else str(v)
        parts.append(re.sub(r"[^\w.=+-]", "_", f"{k}={text}"))
    name = "-".join(parts)
    if len(name) > _MAX_NAME:  # many changes: keep the start, make the rest a digest
        import hashlib
        name = name[: _MAX_NAME - 9] + "-" + hashlib.sha1(name.encode()).hexdigest()[:8]
    return name


class RunFolder:
    """A run's folder in the making: write into ``stage``; after the block ``path`` is where
    it went."""

    def __init__(self, stage: Path):
        self.stage = stage
        self.path: Path | None = None


@contextlib.contextmanager
def run_folder(parent: str | os.PathLike, name: str):
    """Yield a :class:`RunFolder`; when the block succeeds its staging folder becomes
    ``parent/name`` (``name-2``, ``name-3``, ... if that is taken) and ``parent/latest``
    points to it. Nothing that exists is ever replaced; an error or Ctrl-C leaves nothing."""
    parent = Path(parent)
    # staged beside ``parent`` (same file system: the commit is a rename), so that a failed
    # run leaves not even an empty ``parent``
    parent.parent.mkdir(parents=True, exist_ok=True)
    rf = RunFolder(Path(tempfile.mkdtemp(prefix=f".{parent.name}.{name}.partial-", dir=parent.parent)))
    try:
        yield rf
    except BaseException:
        shutil.rmtree(rf.stage, ignore_errors=True)
        raise
    os.chmod(rf.stage, 0o755)  # mkdtemp makes it private
    parent.mkdir(exist_ok=True)
    target, n = parent / name, 1
    while True:
        try:
            os.mkdir(target)  # claims the name (atomic: a concurrent run gets the next one)
            break
        except FileExistsError:
            n += 1
            target = parent / f"{name}-{n}"
    os.replace(rf.stage, target)  # onto the empty folder just claimed
    rf.path = target
    link, tmp = parent / LATEST, parent / f".{LATEST}.{os.getpid()}"
    with contextlib.suppress(FileNotFoundError):
        tmp.unlink()
    os.symlink(target.name, tmp)
    os.replace(tmp, link)


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and a rename."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.chmod(tmp, 0o644)  # mkstemp makes it private
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def _jsonable(x):
    if isinstance(x, Mapping):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, (np.floating, float)):
        v = float(x)
        return v if math.isfinite(v) else None
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x


def write_json(path: str | os.PathLike, data: Mapping) -> None:
    """Write ``data`` as indented JSON (numpy scalars/arrays converted, NaN -> null)."""
    atomic_write_bytes(path, (json.dumps(_jsonable(data), indent=2) + "\n").encode())


def write_signals_parquet(path: str | os.PathLike, time_s: np.ndarray,
                          signals: Mapping[str, np.ndarray]) -> None:
    """Write a table with the column ``time_s`` and one column per signal.

    Signal names carry their unit as a suffix (``block_x_m``, ``pendulum_angle_rad``).
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    cols = {"time_s": np.asarray(time_s, dtype=float)}
    for name, y in signals.items():
        y = np.asarray(y, dtype=float)
        if y.shape != cols["time_s"].shape:
            raise ValueError(f"signal {name!r} has shape {y.shape}, time has {cols['time_s'].shape}")
        cols[name] = y
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    pq.write_table(pa.table(cols), tmp)
    os.replace(tmp, path)


def write_table(path: str | os.PathLike, columns: Mapping[str, object]) -> None:
    """Write columns (name to array or list, equal lengths) as a Parquet table, atomically."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    table = columns if isinstance(columns, pa.Table) else pa.table(
        {k: (np.asarray(v) if isinstance(v, np.ndarray) else v) for k, v in columns.items()})
    pq.write_table(table, tmp)
    os.replace(tmp, path)


def save_figure(fig, path: str | os.PathLike, dpi: int = 110) -> None:
    """Save a matplotlib figure atomically (and close it, if pyplot made it)."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp{path.suffix}")
    fig.savefig(tmp, dpi=dpi)
    if fig.canvas.manager is not None:  # a pyplot figure: free it
        import matplotlib.pyplot as plt
        plt.close(fig)
    os.replace(tmp, path)
