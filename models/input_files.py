"""The one reader of the files a command is given: checked, bounded, and refused in one line.

Every input file (a parameter file, a recording, friction-velocity points, a run's summary
and signals, a recording to view) is read by :func:`read_input`: only a regular file (a named
pipe, a device or a folder would block or mislead), at most ``limit`` bytes, and decoded by
the caller's ``decode``; any failure -- missing, unreadable, too large, not UTF-8, not the
format, nested too deeply -- is one :class:`ParameterError` naming the file.
"""
from __future__ import annotations

import os
import stat
from collections.abc import Callable
from pathlib import Path
from typing import Any

from models.parameters import ParameterError

MIB = 1 << 20


def _one_line(text: str, width: int = 240) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= width else text[: width - 3] + "..."


def check_input_file(path: str | os.PathLike, what: str, limit: int) -> Path:
    """``path`` if it is a regular file of at most ``limit`` bytes, else a
    :class:`ParameterError` naming ``what`` and the path (nothing is opened)."""
    path = Path(path)
    try:
        st = os.stat(path)
    except (FileNotFoundError, NotADirectoryError):
        raise ParameterError(f"{what} {path} does not exist") from None
    except OSError as e:
        raise ParameterError(f"{what} {path} cannot be read: {e.strerror or e}") from None
    if stat.S_ISDIR(st.st_mode):
        raise ParameterError(f"{what} {path} is a folder, not a file")
    if not stat.S_ISREG(st.st_mode):
        raise ParameterError(f"{what} {path} is not a regular file (a pipe, a device or a socket): "
                             "give a file")
    if st.st_size > limit:
        raise ParameterError(f"{what} {path} is {st.st_size / MIB:.1f} MiB; at most {limit / MIB:.3g} MiB "
                             "are read")
    return path


def read_input(path: str | os.PathLike, what: str, limit: int, decode: Callable[[Any], Any] | None = None,
               kind: str = "", as_path: bool = False) -> Any:
    """The bytes of the input file ``path`` (:func:`check_input_file`), or ``decode(bytes)``.

    Parameters
    ----------
    path : path
    what : str
        What the file is, for the message ("parameter file", "--recording").
    limit : int
        Largest size read, in bytes.
    decode : callable(bytes), optional
        Turns the bytes into what the caller wants; any exception it raises (a decode error,
        a RecursionError of a nesting too deep, ...) becomes the one-line refusal.
    kind : str
        The format, for the message ("TOML", "CSV", "Parquet").
    as_path : bool
        Hand ``decode`` the checked path instead of the bytes (a library that reads the file
        itself, a large Parquet table); its errors are turned into the refusal all the same.
    """
    path = check_input_file(path, what, limit)
    if as_path:
        return _decoded(decode, path, path, what, kind) if decode is not None else path
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)   # never blocks, should it turn into a pipe
        try:
            if not stat.S_ISREG(os.fstat(fd).st_mode):
                raise ParameterError(f"{what} {path} is not a regular file: give a file")
            with os.fdopen(fd, "rb", closefd=False) as f:
                data = f.read(limit + 1)
        finally:
            os.close(fd)
    except OSError as e:
        raise ParameterError(f"{what} {path} cannot be read: {e.strerror or e}") from None
    if len(data) > limit:
        raise ParameterError(f"{what} {path} is larger than {limit / MIB:.3g} MiB, the most that is read")
    if decode is None:
        return data
    return _decoded(decode, data, path, what, kind)


def _decoded(decode: Callable[[Any], Any], data: Any, path: Path, what: str, kind: str) -> Any:
    """``decode(data)``, any failure the one-line refusal naming ``path``."""
    try:
        return decode(data)
    except ParameterError as e:
        raise ParameterError(f"{what} {path}: {e}") from None
    except RecursionError:
        raise ParameterError(f"{what} {path} is nested too deeply to be read{f' as {kind}' if kind else ''}") from None
    except Exception as e:  # noqa: BLE001 - any decoder's complaint, said once with the file
        as_kind = f" as {kind}" if kind else ""
        reason = "not UTF-8 text" if isinstance(e, UnicodeDecodeError) else f"{type(e).__name__}: {e}"
        raise ParameterError(_one_line(f"{what} {path} cannot be read{as_kind}: {reason}")) from None
