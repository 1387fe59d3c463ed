"""Parameter files: a parameter set and its options as TOML, with each value's source.

``rig show case4 --save my.toml`` writes one; ``rig run case4 --params my.toml`` loads it.
The file names the set it came from and, per parameter, its value, unit and source, so a
calibrated value keeps saying what it was calibrated to::

    set = "MachineDrivenChain_Table1"
    experiment = "case4"

    [options]
    model = "simplified"

    [parameters]
    k1 = { value = 400.0, unit = "N/m", source = "set by user" }
    m_s = 0.06        # a bare number is accepted too (source: the file)

A file may carry a ``note`` (what it was made for; ``rig show`` prints it). The files in
``models/parameter_sets/`` are *named sets*: ``--params NAME`` loads ``NAME.toml`` from there
when no file of that name exists (:func:`named_parameter_files`).

Loading validates every entry against the experiment's own set and options: an unknown name
or a value out of range fails with the file, the name and the allowed range.
"""
from __future__ import annotations

import contextlib
import json
import math
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path

from models.options import Options
from models.parameters import ParameterError, ParameterSet

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib


@dataclass(frozen=True)
class ParameterFile:
    """The contents of a parameter file.

    Attributes
    ----------
    path : Path
    set_name : str
        The set the values were written from ("" if the file does not say).
    experiment : str
        The experiment it was written for ("" if none).
    values : dict of str to (float, str)
        Parameter name to (value, source).
    options : dict of str to str
    """

    path: Path
    set_name: str = ""
    experiment: str = ""
    values: dict = field(default_factory=dict)
    options: dict = field(default_factory=dict)
    note: str = ""

    def apply(self, params: ParameterSet, options: Options) -> tuple[ParameterSet, Options]:
        """``params`` and ``options`` with the file's values; every name and value validated."""
        unknown = [k for k in self.values if not params.knows(k)]
        if unknown:
            raise ParameterError(f"{self.path}: {', '.join(map(repr, unknown))} not in {params.name} "
                                 f"(known: {', '.join(params)})")
        for name, (value, source) in self.values.items():
            try:
                params = params.updated({name: value}, source=source)
            except ParameterError as e:
                raise ParameterError(f"{self.path}: {e}") from None
        if self.options:
            try:
                options = options.updated(self.options)
            except ParameterError as e:
                raise ParameterError(f"{self.path}: {e}") from None
        return params, options


#: The folder of the named parameter sets (``--params NAME``).
NAMED_SETS = Path(__file__).parent / "parameter_sets"


def named_parameter_files() -> dict[str, Path]:
    """The named parameter sets shipped with the project: name to file."""
    return {f.stem: f for f in sorted(NAMED_SETS.glob("*.toml"))}


def read_parameter_file(path: str | os.PathLike) -> ParameterFile:
    """Read a parameter file, or the named set ``path`` (:func:`named_parameter_files`) where
    no such file exists; a missing, unreadable or malformed file raises :class:`ParameterError`."""
    path = Path(path)
    named = named_parameter_files()
    if not path.exists() and str(path) in named:
        path = named[str(path)]
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        names = f" (named sets: {', '.join(named)})" if named else ""
        raise ParameterError(f"parameter file {path} does not exist{names}") from None
    except (OSError, UnicodeDecodeError) as e:
        raise ParameterError(f"parameter file {path} cannot be read: {e}") from None
    except tomllib.TOMLDecodeError as e:
        raise ParameterError(f"parameter file {path} is not valid TOML: {e}") from None
    extra = set(data) - {"set", "experiment", "note", "parameters", "options"}
    if extra:
        raise ParameterError(f"parameter file {path}: unknown keys {sorted(extra)} (allowed: set, "
                             "experiment, note, [parameters], [options])")
    values = {}
    for name, entry in data.get("parameters", {}).items():
        if isinstance(entry, dict):
            if "value" not in entry:
                raise ParameterError(f"parameter file {path}: '{name}' has no value")
            values[name] = (entry["value"], str(entry.get("source", f"from {path.name}")))
        else:
            values[name] = (entry, f"from {path.name}")
    options = {str(k): str(v) for k, v in data.get("options", {}).items()}
    return ParameterFile(path, str(data.get("set", "")), str(data.get("experiment", "")), values, options,
                         str(data.get("note", "")))


def _toml_value(v) -> str:
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)  # a JSON string is a TOML basic string
    if isinstance(v, float) and not math.isfinite(v):
        raise ValueError(f"non-finite value {v!r} has no place in a parameter file")
    return repr(float(v)) if isinstance(v, float) else str(v)


def parameter_file_text(params: ParameterSet, options: Options | None = None, experiment: str = "",
                        names=None, note: str = "") -> str:
    """The TOML text of ``params`` (every value with unit and source, or only those ``names``)
    and ``options``, with an optional ``note``."""
    lines = ["# friction-rig parameter file: `rig run EXPERIMENT --params FILE` loads it",
             f"set = {_toml_value(params.name)}"]
    if experiment:
        lines.append(f"experiment = {_toml_value(experiment)}")
    if note:
        lines.append(f"note = {_toml_value(note)}")
    if options:
        lines += ["", "[options]"] + [f"{k} = {_toml_value(v)}" for k, v in options.items()]
    lines += ["", "[parameters]"]
    for k in (params if names is None else names):
        p = params.parameter(k)
        lines.append(f"{k} = {{ value = {_toml_value(float(p.value))}, unit = {_toml_value(p.unit)}, "
                     f"source = {_toml_value(p.source)} }}")
    return "\n".join(lines) + "\n"


def write_parameter_file(path: str | os.PathLike, params: ParameterSet, options: Options | None = None,
                         experiment: str = "", names=None, note: str = "") -> Path:
    """Write ``params`` (or only those ``names``) and ``options`` to ``path`` (atomically: a
    temporary file and a rename), with an optional ``note``."""
    path = Path(path)
    if path.is_dir():
        raise ParameterError(f"{path} is a folder: name a file for the parameters")
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        tmp.write_text(parameter_file_text(params, options, experiment, names, note), encoding="utf-8")
        os.replace(tmp, path)
    except OSError as e:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise ParameterError(f"cannot write the parameter file {path}: {e.strerror or e}") from None
    return path
