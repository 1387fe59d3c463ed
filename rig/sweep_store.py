"""The store of a sweep: a folder of Parquet parts, one per finished point, and a lock.

Layout of a store folder::

    store.json                 {"format": ..., "context": ...}: what defines the sweep
    lock                       held (flock) by the one sweep writing into the store
    parts/<hash>.parquet       one row per point, named by the hash of the point's key
    packed-<n>.parquet         many parts packed into one file (at the start and end of a run)

A row has the columns ``key`` (the point as canonical JSON), ``point`` and ``result`` (JSON
text: results keep their nesting and exact floats), ``error`` (null for a success) and
``wall_s``. Each part is written under a temporary name and renamed, so a kill -9 at any
moment leaves finished points whole and nothing half-written; a retried point replaces its
part. The lock is an ``flock``: the kernel drops it when its process dies, however it dies.

Where a store lives is named by :func:`store_path` alone: a name, the context that defines
the sweep (fixed parameters, options, duration, ...) and a version. Every study, the
calibration and ``rig sweep`` get their stores from it (studies through :func:`study_store`).
The version rule: each module that defines what a stored result means (its sweep function)
has one ``STORE_VERSION``, bumped when that meaning changes; the version is part of the key,
so a bump starts a new store and the old one is never read.
"""
from __future__ import annotations

import fcntl
import hashlib
import json
import os
import shutil
import tempfile
from collections.abc import Iterator, Mapping
from contextlib import contextmanager, suppress
from pathlib import Path

from models.parameters import ParameterError
from rig.output import jsonable

FORMAT = "friction-rig sweep store 1"
PACK_AT = 64  # parts: more than this many are packed into one file when a run starts or ends


class StoreMismatch(ParameterError):
    """The path is not a sweep store, or holds a sweep with another context."""


class StoreBusy(ParameterError):
    """Another sweep holds the store's lock."""


def point_key(point: Mapping) -> str:
    """The identity of a point in a store: canonical JSON (sorted keys, exact floats)."""
    return json.dumps(jsonable(point), sort_keys=True, allow_nan=False)


def point_hash(key: str) -> str:
    """The name of a point's part: 20 hex digits of the SHA-1 of its key."""
    return hashlib.sha1(key.encode()).hexdigest()[:20]


def store_path(folder: str | os.PathLike, name: str, context: Mapping, version: int) -> Path:
    """Where the store ``name`` of the sweep defined by ``context`` (JSON-like) lives in
    ``folder``: ``<folder>/<name>-<digest>.sweep``, the digest 12 hex digits of the SHA-1 of
    the name, the version (the module's ``STORE_VERSION``) and the context. Another context
    or version: another store."""
    key = point_key({"store": name, "version": version, "context": context})
    return Path(folder) / f"{name}-{hashlib.sha1(key.encode()).hexdigest()[:12]}.sweep"


@contextmanager
def study_store(cache: str | os.PathLike | None, name: str, context: Mapping, version: int, *,
                keep: bool = True) -> Iterator[Path]:
    """The path of a study's store (:func:`store_path`) in the cache folder ``cache``.

    With no cache (``None``) nothing is kept: the store lives in a temporary folder, removed
    at the end. ``keep=False`` removes the store (and the cache folder, once empty) when the
    study has finished; a study stopped by an exception (Ctrl-C, a failed point) keeps it
    for the next run either way.
    """
    if cache is None:
        with tempfile.TemporaryDirectory(prefix=f"{name}-") as folder:
            yield store_path(folder, name, context, version)
        return
    path = store_path(cache, name, context, version)
    made = [d for d in (path.parent, *path.parent.parents) if not d.exists()]   # deepest first
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        yield path
    except BaseException:
        if not path.exists():   # refused before anything was stored: leave no empty folders behind
            for d in made:
                with suppress(OSError):
                    d.rmdir()
        raise
    if not keep:
        shutil.rmtree(path, ignore_errors=True)
        with suppress(OSError):  # the cache folder goes too once no other store is in it
            path.parent.rmdir()


def _schema():
    import pyarrow as pa
    return pa.schema([("key", pa.string()), ("point", pa.string()), ("result", pa.string()),
                      ("error", pa.string()), ("wall_s", pa.float64())])


def _table(records: list[dict]):
    import pyarrow as pa
    return pa.Table.from_pylist([{"key": r["key"], "point": json.dumps(r["point"], allow_nan=False),
                                  "result": None if r["result"] is None else json.dumps(r["result"], allow_nan=False),
                                  "error": r["error"], "wall_s": r["wall_s"]} for r in records], schema=_schema())


def _write_atomic(table, path: Path) -> None:
    import pyarrow.parquet as pq
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", dir=path.parent)
    os.close(fd)
    try:
        pq.write_table(table, tmp)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _read_rows(path: Path) -> list[dict]:
    import pyarrow.parquet as pq
    try:
        rows = pq.read_table(path).to_pylist()
    except (OSError, ValueError):
        return []  # unreadable (not ours, or the disk failed): its points are computed again
    return [{"key": r["key"], "point": json.loads(r["point"]),
             "result": None if r["result"] is None else json.loads(r["result"]),
             "error": r["error"], "wall_s": r["wall_s"]} for r in rows]


def _check_folder(path: Path) -> None:
    if path.exists() and not path.is_dir():
        raise StoreMismatch(f"{path} is a file, not a sweep store folder (a checkpoint of an earlier "
                            "version?): delete it or give another path")


def _header(path: Path) -> dict | None:
    try:
        header = json.loads((path / "store.json").read_text())
    except FileNotFoundError:
        return None
    except (OSError, ValueError):
        header = None
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        raise StoreMismatch(f"{path} is not a sweep store (its store.json is not one)")
    return header


def _check_context(path: Path, header: dict | None, context) -> None:
    if header is not None and context is not None and header.get("context") != context:
        raise StoreMismatch(f"{path} holds a sweep with another context ({header.get('context')} != "
                            f"{context}); use another store or delete this one")


def read_store(path: str | os.PathLike, context: Mapping | None = None) -> dict[str, dict]:
    """The records of a store by point key: ``{"key", "point", "result", "error", "wall_s"}``.

    A missing store is empty. Raises :class:`StoreMismatch` if the store's context differs
    from ``context`` (JSON-like, compared as stored).
    """
    path = Path(path)
    _check_folder(path)
    if not path.exists():
        return {}
    _check_context(path, _header(path), None if context is None else json.loads(json.dumps(context)))
    records = {}
    packed = sorted(path.glob("packed-*.parquet"), key=lambda p: int(p.stem.split("-")[1]))
    for f in packed + sorted((path / "parts").glob("*.parquet")):  # later files win
        for r in _read_rows(f):
            records[r["key"]] = r
    return records


class Store:
    """A store opened for writing: holds its lock until :meth:`close`.

    Raises :class:`StoreBusy` if another sweep holds the lock, :class:`StoreMismatch` if the
    folder holds another sweep.
    """

    def __init__(self, path: str | os.PathLike, context):
        self.path = Path(path)
        _check_folder(self.path)
        (self.path / "parts").mkdir(parents=True, exist_ok=True)
        self._lock = open(self.path / "lock", "a+")
        try:
            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self._lock.seek(0)
            holder = self._lock.read().strip() or "?"
            self._lock.close()
            raise StoreBusy(f"sweep store {self.path} is in use by another sweep (pid {holder}); wait for "
                            "it to finish (it computes the same points) or give another store") from None
        try:
            self._lock.truncate(0)
            self._lock.write(str(os.getpid()))
            self._lock.flush()
            header = _header(self.path)
            _check_context(self.path, header, context)
            if header is None:
                _write_text(self.path / "store.json", json.dumps({"format": FORMAT, "context": context}))
            for tmp in [*self.path.glob(".tmp-*"), *(self.path / "parts").glob(".tmp-*")]:
                tmp.unlink(missing_ok=True)  # a write cut by a kill
        except BaseException:
            self.close()
            raise

    def records(self) -> dict[str, dict]:
        """The records stored so far, by key (see :func:`read_store`)."""
        return read_store(self.path)

    def put(self, key: str, point, result, error: str | None, wall_s: float) -> None:
        """Store one finished point (replacing an earlier record of it)."""
        rec = {"key": key, "point": point, "result": result, "error": error, "wall_s": wall_s}
        _write_atomic(_table([rec]), self.path / "parts" / f"{point_hash(key)}.parquet")

    def pack(self, min_parts: int = PACK_AT) -> None:
        """Pack the parts into one file when there are more than ``min_parts``. A kill at any
        moment leaves every record readable (a record in two files has the same content)."""
        parts = list((self.path / "parts").glob("*.parquet"))
        if len(parts) <= min_parts:
            return
        old = list(self.path.glob("packed-*.parquet"))
        n = 1 + max((int(p.stem.split("-")[1]) for p in old), default=0)
        _write_atomic(_table(list(self.records().values())), self.path / f"packed-{n}.parquet")
        for f in old + parts:
            f.unlink(missing_ok=True)

    def close(self) -> None:
        """Release the lock."""
        if not self._lock.closed:
            fcntl.flock(self._lock, fcntl.LOCK_UN)
            self._lock.close()


def _write_text(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", dir=path.parent)
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, path)
