"""A user's own friction law: from Python (a function or a class) or from a file (``FILE.py:NAME``).

* A static law is a function ``law(v_rel, N, xp) -> F``: the friction force (N) with the sign of
  the slip ``v_rel`` (m/s, body minus surface) under the normal force ``N`` (N).
* A state law is a class (built without arguments) or an object with
  ``force(z, v, N, xp) -> F`` and ``rate(z, v, N, xp) -> dz/dt``.
* A built-in law (:mod:`models.friction_laws`) may stand in the file too, e.g.
  ``law = Tabulated.from_csv("my_curve.csv")``.

``xp`` is the array namespace of :mod:`models.numerics` (``abs, sin, cos, exp, tanh, cosh,
sqrt, minimum, maximum, sign, where``). A law written with xp's functions and arithmetic only
can be recorded by Exudyn's symbolic engine (:func:`records_on` tells); one that uses
``math``, ``if`` on a value or other libraries runs as a Python callback (slower).

Loading a file *runs the code in it*, with the rights of the user who runs the rig: load
only files you trust. :func:`load_law` refuses a missing file, a syntax error, an error while
running the file, a missing name or a wrong signature with one line (ParameterError); the
law's numbers are checked by :func:`models.friction_probe.probe` before a run. A run records
the law by :meth:`UserLaw.provenance`: the file, the name and the SHA-256 of the source text.
"""
from __future__ import annotations

import hashlib
import inspect
import sys
import types
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from models.friction_laws import LAWS, STATE, FrictionLaw, StateLaw, StaticLaw, Stribeck, Tabulated, law_named
from models.friction_probe import estimate_rates
from models.numerics import NUMPY, SCALAR
from models.parameters import ParameterError, ParameterSet


def _sha256_of(obj) -> str | None:
    """SHA-256 of the source text of a function or class (None where Python has none)."""
    try:
        return hashlib.sha256(inspect.getsource(obj).encode()).hexdigest()
    except (OSError, TypeError):
        return None


class _UserMixin(FrictionLaw):
    """What a user's law adds to the interface: its label as name, no parameter set of its own,
    measured stiffness, and a provenance with file, name and source hash."""

    label: str
    file: str | None
    source_sha256: str | None

    @property
    def name(self) -> str:
        return self.label

    def parameters(self) -> ParameterSet:
        """None: a user's law holds its own constants (its source hash records them)."""
        return ParameterSet(f"{self.label} friction law", [], "a user's law; its constants are in its source")

    def stiff_rates(self, N, v_scale, inertia):
        """Measured from the law's values (:func:`models.friction_probe.estimate_rates`)."""
        return estimate_rates(self, N, v_scale, inertia)

    def provenance(self) -> dict:
        """The law's name, kind, file and the SHA-256 of its source text."""
        return {"law": "user", "kind": self.kind, "name": self.label, "file": self.file,
                "source_sha256": self.source_sha256}


@dataclass(frozen=True)
class UserLaw(_UserMixin, StaticLaw):
    """A user's static law ``function(v_rel, N, xp) -> F``."""

    function: Any = None
    label: str = "user"
    file: str | None = None
    source_sha256: str | None = None

    def force(self, v, N, xp=NUMPY):
        """The user's function."""
        return self.function(v, N, xp)


@dataclass(frozen=True)
class UserStateLaw(_UserMixin, StateLaw):
    """A user's state law: an object with ``force(z, v, N, xp)`` and ``rate(z, v, N, xp)``."""

    law: Any = None
    label: str = "user"
    file: str | None = None
    source_sha256: str | None = None

    def force(self, z, v, N, xp=NUMPY):
        """The user's ``force``."""
        return self.law.force(z, v, N, xp)

    def rate(self, z, v, N, xp=NUMPY):
        """The user's ``rate``."""
        return self.law.rate(z, v, N, xp)


def _check_signature(label: str, fn, n: int, call: str) -> None:
    try:
        inspect.signature(fn).bind(*([0.0] * (n - 1)), SCALAR)
    except TypeError:
        raise ParameterError(f"{label}: a friction law is called as {call}; its signature is "
                             f"{label.rsplit(':', 1)[-1]}{inspect.signature(fn)}") from None
    except ValueError:      # a builtin without a signature: tried when it is probed
        pass


def as_law(spec, *, label: str | None = None, file: str | None = None, source_sha256: str | None = None,
           **values) -> FrictionLaw:
    """A friction law from whatever the user gives.

    Parameters
    ----------
    spec : FrictionLaw, str, function, class or object
        A built-in law (returned as it is); a law name (``"lugre"``, with ``values`` changed)
        or ``"FILE.py:NAME"`` (:func:`load_law`); a function ``(v_rel, N, xp) -> F``; a class
        (built without arguments) or object with ``force(z, v, N, xp)`` and ``rate(z, v, N, xp)``.
    label, file, source_sha256 : optional
        What the provenance records (default: the function's name, no file, the hash of its source).
    """
    if isinstance(spec, FrictionLaw):
        return spec
    if isinstance(spec, str):
        return law_from_text(spec, **values)
    label = label or getattr(spec, "__qualname__", None) or type(spec).__qualname__
    if isinstance(spec, type):
        try:
            obj = spec()
        except Exception as e:
            raise ParameterError(f"{label}: a state-law class is built without arguments; {label}() raised "
                                 f"{type(e).__name__}: {e}"[:300]) from None
        return as_law(obj, label=label, file=file, source_sha256=source_sha256 or _sha256_of(spec))
    if hasattr(spec, "force") or hasattr(spec, "rate"):
        for method in ("force", "rate"):
            if not callable(getattr(spec, method, None)):
                raise ParameterError(f"{label}: a state law needs the methods force(z, v, N, xp) and "
                                     f"rate(z, v, N, xp); it has no {method}")
            _check_signature(f"{label}.{method}", getattr(spec, method), 4, f"{method}(z, v, N, xp)")
        return UserStateLaw(spec, label, file, source_sha256 or _sha256_of(type(spec)))
    if callable(spec):
        _check_signature(label, spec, 3, "law(v_rel, N, xp)")
        return UserLaw(spec, label, file, source_sha256 or _sha256_of(spec))
    raise ParameterError(f"friction must be a law name ({', '.join(LAWS)}), FILE.py:NAME, a function "
                         f"(v_rel, N, xp) -> F or a state-law class; got {type(spec).__name__} {spec!r}"[:300])


def law_from_text(spec: str, v_eps: float | None = None, **values) -> FrictionLaw:
    """The law a text names (the command line's ``--friction``): ``FILE.py:NAME`` (:func:`load_law`),
    a measured curve ``FILE.csv`` (:meth:`Tabulated.from_csv`: columns found by name, a
    coefficient column), a ``rig fit`` result (its ``fit.json`` or its folder:
    :meth:`Stribeck.from_fit`), or a built-in law's name (``values`` changed).

    ``v_eps`` (m/s): the regularization of sgn(v) a curve or a fit takes (a rig gives its own,
    resolved by its step); default the laws' 1e-4 m/s.
    """
    text = str(spec).strip()
    path = Path(text)
    eps = 1e-4 if v_eps is None else float(v_eps)
    if ":" in text and text.rsplit(":", 1)[0].endswith(".py"):
        return load_law(text)
    if text.lower().endswith(".csv"):
        return Tabulated.from_csv(path, v_eps=eps)
    if text.lower().endswith(".json") or (path.is_dir() and (path / "fit.json").is_file()):
        return Stribeck.from_fit(path, v_eps=eps)
    if text.endswith(".py") or path.exists():
        raise ParameterError(f"friction {text!r}: a file law is given as FILE.py:NAME, a measured curve as FILE.csv, "
                             "a `rig fit` result as its fit.json or folder")
    return law_named(text, **values)


def load_law(spec: str) -> FrictionLaw:
    """The law ``NAME`` of the Python file ``FILE`` (``spec = "FILE.py:NAME"``); see the module doc.

    Running the file is running its code. Every failure is one :class:`ParameterError` line.
    """
    path_text, _, name = str(spec).rpartition(":")
    if not path_text.endswith(".py") or not name.isidentifier():
        raise ParameterError(f"a friction file is given as FILE.py:NAME, got {spec!r}")
    path = Path(path_text)
    if not path.exists():
        raise ParameterError(f"{path}: no such file")
    if not path.is_file():
        raise ParameterError(f"{path}: not a regular file")
    try:
        source = path.read_bytes()
    except OSError as e:
        raise ParameterError(f"{path}: cannot be read ({e.strerror})") from None
    try:
        code = compile(source, str(path), "exec")
    except SyntaxError as e:
        raise ParameterError(f"{path}, line {e.lineno}: {e.msg}") from None
    sha = hashlib.sha256(source).hexdigest()
    module_name = f"friction_user_{sha[:16]}"
    module = types.ModuleType(module_name)
    module.__file__ = str(path)
    sys.modules[module_name] = module          # dataclasses and pickling look the module up
    try:
        exec(code, module.__dict__)
    except Exception as e:      # the user's code may raise anything: one line, not a traceback
        del sys.modules[module_name]
        raise ParameterError(f"{path}: running it raised {type(e).__name__}: {e}"[:300].replace("\n", " ")) from None
    if not hasattr(module, name):
        defined = [k for k, v in vars(module).items() if not k.startswith("_") and callable(v)
                   and getattr(v, "__module__", None) == module_name]
        raise ParameterError(f"{path} defines no {name!r}; it defines: {', '.join(defined) or 'nothing callable'}")
    return as_law(getattr(module, name), label=f"{path.name}:{name}", file=str(path.resolve()), source_sha256=sha)


def records_on(law: Any, xp, symbols: dict, evaluate, normal_force: float = 1.0, speed: float = 1.0,
               rtol: float = 1e-12) -> tuple[bool, str]:
    """Whether ``law`` can be recorded on the (symbolic) namespace ``xp`` and gives there the
    numbers it gives on floats: ``(True, "")``, or ``(False, why)``.

    ``symbols`` holds the symbolic arguments ``v``, ``N`` (and ``z`` for a state law);
    ``evaluate(expression, values)`` evaluates a recorded expression with the symbols set to
    ``values`` (a dict like ``symbols``). The recording is compared with the law on floats on
    the probe grid (:func:`models.friction_probe.grid`; a state law at z = 0 and at its steady
    state): calling is not enough, for ``math.tanh(v)`` turns a symbol into a float and would
    freeze the value it had when recorded.
    """
    from models.friction_probe import grid, steady_state

    state = law.kind == STATE
    try:
        if state:
            exprs = {"force": law.force(symbols["z"], symbols["v"], symbols["N"], xp),
                     "rate": law.rate(symbols["z"], symbols["v"], symbols["N"], xp)}
        else:
            exprs = {"force": law.force(symbols["v"], symbols["N"], xp)}
    except Exception as e:      # anything the user's code raises on symbols
        return False, f"recording raised {type(e).__name__}: {e}"[:200]
    vs, Ns = grid(speed, normal_force)
    for N in Ns[1:]:
        for v in vs:
            zs = [0.0, steady_state(law, v, N)] if state else [0.0]
            for z in zs:
                values = {"v": v, "N": N, **({"z": z} if state else {})}
                for what, expr in exprs.items():
                    args = (z, v, N, SCALAR) if state else (v, N, SCALAR)
                    want = float(getattr(law, what)(*args))
                    try:
                        got = float(evaluate(expr, values))
                    except Exception as e:      # a frozen float, a symbol Exudyn cannot evaluate
                        return False, f"the recorded {what} cannot be evaluated ({type(e).__name__}: {e})"[:200]
                    if not abs(got - want) <= rtol * max(abs(want), 1e-300) + 1e-300:
                        at = ", ".join(f"{k} = {x:.4g}" for k, x in values.items())
                        return False, (f"the recorded {what} gives {got:.6g} at {at}, the law on floats {want:.6g} "
                                       "(a math function or a branch froze a value)")
    return True, ""
