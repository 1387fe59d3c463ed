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
import fcntl
import functools
import json
import math
import os
import re
import shutil
import stat
import tempfile
import time
from collections.abc import Iterable, Mapping
from pathlib import Path

import numpy as np

from models.parameters import ParameterError


class OutputError(ParameterError):
    """An output path that cannot be used (a file, the input, too long, not writable, full
    disk): nothing was written, nothing was replaced."""


def _writable(folder: Path) -> bool:
    """Whether ``folder`` can be written into. A folder that another process's commit is
    replacing at this moment (renamed away, its successor renamed in) is asked again; one that
    is gone is not refused here (its parent, checked beside it, decides)."""
    for _ in range(3):
        if os.access(folder, os.W_OK | os.X_OK):
            return True
        if not os.path.lexists(folder):
            return True
    return False


def check_target(target: str | os.PathLike, inputs: Iterable[str | os.PathLike] = ()) -> Path:
    """Refuse, before any work, an output folder that could not be written or would destroy
    something: a file on its way, one of ``inputs`` at or under it, a name too long, a parent
    that is not writable. Creates nothing; returns ``target`` as a Path."""
    target = Path(target)
    for i in inputs:
        i = Path(i).resolve()
        if i == target.resolve() or target.resolve() in i.parents:
            raise OutputError(f"output {target} would overwrite the input {i.name}: give another --out")
    long = [p for p in target.parts if len(os.fsencode(p)) > _NAME_MAX]
    if long:
        raise OutputError(f"output {target}: the name {long[0][:40]}... is longer than {_NAME_MAX} bytes")
    existing, mode = _nearest_existing(target)
    if not stat.S_ISDIR(mode):
        raise OutputError(f"output {target}: {existing} is a file, not a folder (nothing replaced; "
                          "give another --out)")
    for folder in {existing, existing.parent if existing == target else existing}:
        if not _writable(folder):
            raise OutputError(f"output {target}: {folder} is not writable")
    _probe(existing.parent if existing == target else existing, target)   # where the stage goes
    return target


def _nearest_existing(target: Path) -> tuple[Path, int]:
    """``target`` or its nearest ancestor that exists, and its mode, from one ``stat`` each (a
    folder another run replaces at this moment is read once, not seen half-way)."""
    existing = target
    while True:
        try:
            return existing, os.stat(existing).st_mode
        except (FileNotFoundError, NotADirectoryError):
            if existing == existing.parent:
                raise
            existing = existing.parent if existing.parent != Path("") else Path(".")


def _probe(folder: Path, target: Path) -> None:
    """Make and remove a folder in ``folder``: root passes every access check, and /proc or a
    read-only mount refuse only the real thing."""
    try:
        os.rmdir(tempfile.mkdtemp(prefix=".probe-", dir=folder))
    except OSError as e:
        raise OutputError(f"output {target}: cannot write in {folder} ({e.strerror or e})") from None


def _name_max() -> int:
    try:
        return os.pathconf(".", "PC_NAME_MAX")
    except (OSError, ValueError, AttributeError):
        return 255


_NAME_MAX = _name_max()


@contextlib.contextmanager
def _dir_lock(folder: Path):
    """Hold an exclusive lock on ``folder`` itself (flock on the directory: no lock file to
    leave behind), so that concurrent commits into it take turns."""
    fd = os.open(folder, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)


def _new_stage(parent: Path, prefix: str) -> tuple[Path, int]:
    """A private staging folder in ``parent``, locked (released when the process dies, so
    :func:`clean_stale_stages` can tell a killed run's folder from a running one's)."""
    made = Path(tempfile.mkdtemp(prefix=".made-", dir=parent))
    fd = os.open(made, os.O_RDONLY)
    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    stage = parent / f"{prefix}{made.name[len('.made-'):]}"
    os.rename(made, stage)  # only a locked folder carries the name the cleaner looks for
    return stage, fd


def clean_stale_stages(parent: str | os.PathLike) -> list[Path]:
    """Remove the staging folders (``.NAME.partial-*``, ``.NAME.old-*``) that runs killed by
    kill -9 or SIGTERM left in ``parent``; a running run's own stays (it holds its lock).
    Returns what was removed."""
    parent = Path(parent)
    removed: list[Path] = []
    if not parent.is_dir():
        return removed
    for stage in parent.glob(".*.partial-*"):
        try:
            fd = os.open(stage, os.O_RDONLY)
        except OSError:
            continue
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:  # held: that run is alive
            continue
        finally:
            os.close(fd)
        shutil.rmtree(stage, ignore_errors=True)
        removed.append(stage)
    with _dir_lock(parent):  # a replace in progress holds it between its two renames
        for old in parent.glob(".*.old-*"):
            shutil.rmtree(old, ignore_errors=True)
            removed.append(old)
    return removed


def _write_error(target: Path, e: OSError) -> OutputError:
    return OutputError(f"cannot write {target}: {e.strerror or e}; nothing written")


def check_replaceable(target: str | os.PathLike, replaces: Iterable[str] | None = None,
                      inputs: Iterable[str | os.PathLike] = ()) -> Path:
    """:func:`check_target`, and refuse an existing ``target`` that is not an earlier output
    (a folder holding nothing but files named in ``replaces``); see :func:`staged_folder`."""
    target = check_target(target, inputs)
    _replaceable(target, set(replaces or ()))
    return target


def _replaceable(target: Path, replaces: set) -> None:
    # one lstat and one listing: a target another commit replaces at this moment is read whole
    # or found gone (the commit checks again under the lock), never seen half-way
    try:
        mode = os.lstat(target).st_mode
    except FileNotFoundError:
        return
    if not stat.S_ISDIR(mode):
        raise OutputError(f"output {target} is a file, not a folder (nothing replaced; give another --out)")
    try:
        names = os.listdir(target)
    except FileNotFoundError:
        return
    other = sorted(n for n in names if n not in replaces)
    if other:
        raise OutputError(f"output {target} is a folder that holds other files ({', '.join(other[:3])}"
                          f"{', ...' if len(other) > 3 else ''}); only an earlier output is replaced: "
                          "give another --out")


@contextlib.contextmanager
def staged_folder(target: str | os.PathLike, replaces: Iterable[str] | None = None):
    """Yield a staging folder; rename it onto ``target`` when the block succeeds.

    An existing ``target`` is replaced only if it is an earlier output: a folder holding
    nothing but files named in ``replaces`` (None: only an empty folder). A file there, or a
    folder with anything else in it, is refused with :class:`OutputError` before the block
    runs; so is a target that cannot be written. Concurrent commits of one target take turns."""
    target = check_replaceable(target, replaces)
    replaces = set(replaces or ())
    made, stage, fd = _open_stage(target.parent, f".{target.name}.partial-", target)
    try:
        try:
            yield stage
            os.chmod(stage, 0o755)  # mkdtemp makes it private
            with _dir_lock(target.parent):
                _replaceable(target, replaces)  # again, under the lock
                old = None
                if target.exists():
                    old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=target.parent))
                    os.replace(target, old / target.name)
                os.replace(stage, target)
            if old is not None:
                shutil.rmtree(old, ignore_errors=True)
        except OSError as e:
            raise _write_error(target, e) from None
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        _remove_empty(made)
        raise
    finally:
        os.close(fd)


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
    points to it. Nothing that exists is ever replaced; an error or Ctrl-C leaves nothing;
    the staging folders of killed runs are removed first; commits into ``parent`` take turns.
    An unusable ``parent`` raises :class:`OutputError` before the block runs."""
    parent = check_target(parent)
    # staged beside ``parent`` (same file system: the commit is a rename), so that a failed
    # run leaves not even an empty ``parent``
    made, stage, fd = _open_stage(parent.parent, f".{parent.name}.{name}.partial-", parent / name)
    rf = RunFolder(stage)
    try:
        try:
            yield rf
            os.chmod(rf.stage, 0o755)  # mkdtemp makes it private
            parent.mkdir(exist_ok=True)
            with _dir_lock(parent):
                rf.path = _commit(rf.stage, parent, name)
        except OSError as e:
            raise _write_error(parent / name, e) from None
    except BaseException:
        shutil.rmtree(rf.stage, ignore_errors=True)
        _remove_empty(made)
        raise
    finally:
        os.close(fd)


def _open_stage(where: Path, prefix: str, target: Path):
    """Make ``where`` (noting the folders that were missing), remove the staging folders of
    killed runs there, and open a new stage named ``prefix...``: (made, stage, lock fd).
    An OSError becomes the one-line error naming ``target``."""
    made = _missing_folders(where)
    try:
        where.mkdir(parents=True, exist_ok=True)
        clean_stale_stages(where)
        stage, fd = _new_stage(where, prefix)
    except OSError as e:
        raise _write_error(target, e) from None
    return made, stage, fd


def _missing_folders(folder: Path) -> list[Path]:
    """``folder`` and its ancestors that do not exist yet, deepest first."""
    missing = []
    while not folder.exists() and folder != folder.parent:
        missing.append(folder)
        folder = folder.parent
    return missing


def _remove_empty(folders: list[Path]) -> None:
    """Remove the folders a failed run made (deepest first), where still empty."""
    for folder in folders:
        try:
            folder.rmdir()
        except OSError:
            return


def _commit(stage: Path, parent: Path, name: str) -> Path:
    """Rename ``stage`` to the first free ``parent/name[-n]`` and point ``latest`` to it
    (called under the lock of ``parent``)."""
    target, n = parent / name, 1
    while True:
        try:
            os.mkdir(target)  # claims the name
            break
        except FileExistsError:
            n += 1
            target = parent / f"{name}-{n}"
    try:
        os.replace(stage, target)  # onto the empty folder just claimed
    except OSError:
        os.rmdir(target)
        raise
    link, tmp = parent / LATEST, parent / f".{LATEST}.{os.getpid()}"
    with contextlib.suppress(FileNotFoundError):
        tmp.unlink()
    os.symlink(target.name, tmp)
    os.replace(tmp, link)
    return target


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


@functools.cache
def code_fingerprint() -> str:
    """A hash of every source of ``models/`` and ``rig/`` (but ``rig/findings/`` and
    ``rig/cli.py``, which compute no result) and of the numerical libraries' versions: what
    made a result. ``rig report`` reuses a run only under the same; every run folder's
    ``summary.json`` keeps its first 12 digits as ``code`` (``rig runs`` shows it)."""
    import hashlib
    from importlib import metadata

    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for folder in ("models", "rig"):
        for p in sorted((root / folder).rglob("*.py")):
            rel = p.relative_to(root)
            if "findings" not in rel.parts and rel.as_posix() != "rig/cli.py":
                h.update(rel.as_posix().encode() + b"\0" + p.read_bytes())
    for lib in ("exudyn", "numpy", "scipy"):
        h.update(f"{lib}={metadata.version(lib)}".encode())
    return h.hexdigest()


def jsonable(x):
    """A JSON-ready copy of ``x``: mappings (keys as str), lists, tuples and numpy arrays and
    scalars as plain Python; a float that is not finite becomes None (JSON null). The one
    conversion of the project: ``summary.json``, sweep stores and their keys use it."""
    if isinstance(x, Mapping):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return jsonable(x.tolist())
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
    atomic_write_bytes(path, (json.dumps(jsonable(data), indent=2) + "\n").encode())


def write_signals_parquet(path: str | os.PathLike, time_s: np.ndarray,
                          signals: Mapping[str, np.ndarray]) -> None:
    """Write a table with the column ``time_s`` and one column per signal.

    Signal names carry their unit as a suffix (``block_x_m``, ``pendulum_angle_rad``).
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    cols = {"time_s": np.ascontiguousarray(time_s, dtype=float)}
    for name, y in signals.items():
        y = np.ascontiguousarray(y, dtype=float)
        if y.shape != cols["time_s"].shape:
            raise ValueError(f"signal {name!r} has shape {y.shape}, time has {cols['time_s'].shape}")
        cols[name] = y
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    # columns from their buffers: pa.table(dict of ndarray) would import pandas (0.25 s of CPU)
    table = pa.Table.from_arrays([pa.Array.from_buffers(pa.float64(), len(y), [None, pa.py_buffer(y)])
                                  for y in cols.values()], names=list(cols))
    pq.write_table(table, tmp, use_dictionary=False)   # floats: a dictionary only costs (60 -> 14 ms, 20 % smaller)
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
    from matplotlib import rc_context

    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp{path.suffix}")
    # zlib level 3, not 6: a third of the encoding time for a file 7 % larger; text unhinted:
    # FreeType's autohinter took 12 % of the case figure (0.39 -> 0.34 s), with no visible change
    with rc_context({"text.hinting": "no_hinting"}):
        fig.savefig(tmp, dpi=dpi, **({"pil_kwargs": {"compress_level": 3}} if path.suffix == ".png" else {}))
    if fig.canvas.manager is not None:  # a pyplot figure: free it
        import matplotlib.pyplot as plt
        plt.close(fig)
    os.replace(tmp, path)
