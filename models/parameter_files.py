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
from models.parameters import ALIASES, ParameterError, ParameterSet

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
    units : dict of str to str
        The unit a value is given in, where the file gives one (converted by :meth:`apply`).
    """

    path: Path
    set_name: str = ""
    experiment: str = ""
    values: dict = field(default_factory=dict)
    options: dict = field(default_factory=dict)
    note: str = ""
    units: dict = field(default_factory=dict)

    def apply(self, params: ParameterSet, options: Options) -> tuple[ParameterSet, Options]:
        """``params`` and ``options`` with the file's values; every name and value validated."""
        unknown = [k for k in self.values if not params.knows(k)]
        if unknown:
            raise ParameterError(f"{self.path}: {', '.join(map(repr, unknown))} not in {params.name} "
                                 f"(known: {', '.join(params)})")
        from models.units import convert

        for name, (value, source) in self.values.items():
            unit = self.units.get(name)
            try:
                if unit is not None:
                    own = params.parameter(name).unit if name in params else None
                    if own is None:   # an alias (sensor_rate, dt_out): only in its own unit
                        own = ALIASES[name][1]
                    converted = convert(value, unit, own, name)
                    if converted != value or unit.strip() != own:
                        source = f"{source} (given as {value!r} {unit})"
                    value = converted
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


#: The largest parameter file read (bytes) and the most entries it may hold.
MAX_FILE_BYTES = 1 << 20
MAX_ENTRIES = 1000
_TOP = {"set": str, "experiment": str, "note": str, "parameters": dict, "options": dict}
_ENTRY = ("value", "unit", "source")


def read_parameter_file(path: str | os.PathLike) -> ParameterFile:
    """Read a parameter file, or the named set ``path`` (:func:`named_parameter_files`) where
    no such file exists.

    The file is read by :func:`models.input_files.read_input` (a regular file of at most
    :data:`MAX_FILE_BYTES`) and its structure checked before any value is used: the top-level
    keys and their types, each parameter a number or a table ``{value, unit, source}`` whose
    value is a number (not a boolean, not text), each option text. A value with a unit other
    than the parameter's own is converted when the file is applied (:meth:`ParameterFile.apply`,
    :func:`models.units.convert`). Anything else raises :class:`ParameterError` naming the file.
    """
    from models.input_files import read_input

    path = Path(path)
    named = named_parameter_files()
    if not path.exists() and not path.is_symlink() and str(path) in named:
        path = named[str(path)]
    elif not path.exists() and not path.is_symlink():
        names = f" (named sets: {', '.join(named)})" if named else ""
        raise ParameterError(f"parameter file {path} does not exist{names}")
    data = read_input(path, "parameter file", MAX_FILE_BYTES, lambda b: tomllib.loads(b.decode("utf-8")), "TOML")
    return _parsed(path, data)


def _parsed(path: Path, data: dict) -> ParameterFile:
    """The :class:`ParameterFile` of the decoded TOML ``data``, its structure checked."""
    where = f"parameter file {path}"
    extra = set(data) - set(_TOP)
    if extra:
        raise ParameterError(f"{where}: unknown keys {sorted(extra)} (allowed: set, experiment, note, "
                             "[parameters], [options])")
    for key, kind in _TOP.items():
        if key in data and not isinstance(data[key], kind):
            shape = "a table [" + key + "]" if kind is dict else "text"
            raise ParameterError(f"{where}: '{key}' must be {shape}, got {type(data[key]).__name__} "
                                 f"{data[key]!r}"[:300])
    params, options = data.get("parameters", {}), data.get("options", {})
    if len(params) + len(options) > MAX_ENTRIES:
        raise ParameterError(f"{where}: {len(params) + len(options)} entries; at most {MAX_ENTRIES}")
    values, units = {}, {}
    for name, entry in params.items():
        if isinstance(entry, dict):
            other = sorted(set(entry) - set(_ENTRY))
            if other:
                raise ParameterError(f"{where}: '{name}' has unknown keys {other} (allowed: {', '.join(_ENTRY)})")
            if "value" not in entry:
                raise ParameterError(f"{where}: '{name}' has no value")
            for key in ("unit", "source"):
                if key in entry and not isinstance(entry[key], str):
                    raise ParameterError(f"{where}: the {key} of '{name}' must be text, got {entry[key]!r}"[:300])
            value, unit, source = entry["value"], entry.get("unit"), entry.get("source", f"from {path.name}")
        else:
            value, unit, source = entry, None, f"from {path.name}"
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterError(f"{where}: '{name}' must be a number, got {type(value).__name__} {value!r}"[:300])
        values[name] = (value, source)
        if unit is not None:
            units[name] = unit
    for name, value in options.items():
        if not isinstance(value, str):
            raise ParameterError(f"{where}: option '{name}' must be text (one of its choices), got "
                                 f"{type(value).__name__} {value!r}"[:300])
    return ParameterFile(path, data.get("set", ""), data.get("experiment", ""), values, dict(options),
                         data.get("note", ""), units)


#: The first line of every parameter file written here (an existing file is replaced only if it has it).
HEADER = "# friction-rig parameter file: `rig run EXPERIMENT --params FILE` loads it"


def _is_parameter_file(path: Path) -> bool:
    with open(path, "rb") as f:
        return f.read(len(HEADER)) == HEADER.encode()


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
    lines = [HEADER, f"set = {_toml_value(params.name)}"]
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
    try:
        if path.is_dir():
            raise ParameterError(f"{path} is a folder: name a file for the parameters")
        if path.exists() and not _is_parameter_file(path):   # only an earlier parameter file is replaced
            raise ParameterError(f"{path} exists and is not a parameter file (it does not start with "
                                 f"{HEADER!r}): nothing replaced; name another file")
    except OSError as e:
        raise ParameterError(f"cannot write the parameter file {path}: {e.strerror or e}") from None
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        tmp.write_text(parameter_file_text(params, options, experiment, names, note), encoding="utf-8")
        os.replace(tmp, path)
    except OSError as e:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise ParameterError(f"cannot write the parameter file {path}: {e.strerror or e}") from None
    return path
