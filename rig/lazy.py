"""Imports on first use, so that a command imports only what it runs.

``rig list`` reads every rig's experiments (names, titles, durations) and ``rig show`` their
parameters; neither should pay for Exudyn, Rerun, matplotlib or scipy. An experiment therefore
names its study as ``Lazy("module:function")``, imported when the study first runs, and a rig's
package re-exports its builder through :func:`attributes`, imported when first read.
"""
from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping


class Lazy:
    """The function ``"module:name"``, imported on its first call; ``args`` go before the call's
    own (as with ``functools.partial``). Picklable (it holds names, not the function), so Dask
    workers import the module themselves.

    >>> join = Lazy("os.path:join", "runs")
    >>> join("case4")
    'runs/case4'
    """

    def __init__(self, target: str, *args):
        module, sep, name = target.partition(":")
        if not (module and sep and name):
            raise ValueError(f"a lazy target is 'module:function', got {target!r}")
        self.target, self.args = target, args

    def function(self) -> Callable:
        """The function named (its module imported now)."""
        module, _, name = self.target.partition(":")
        return getattr(importlib.import_module(module), name)

    def __call__(self, *args, **kwargs):
        return self.function()(*self.args, *args, **kwargs)

    def __eq__(self, other) -> bool:
        return isinstance(other, Lazy) and (self.target, self.args) == (other.target, other.args)

    def __hash__(self) -> int:
        return hash((self.target, self.args))

    def __repr__(self) -> str:
        return f"Lazy({', '.join(map(repr, (self.target, *self.args)))})"


def attributes(package: str, exports: Mapping[str, str]) -> Callable[[str], object]:
    """A package's module ``__getattr__`` (PEP 562): each name of ``exports`` (name -> module) is
    read from its module on first use, any other name is the package's submodule of that name
    (imported then, as an eagerly imported package would have it), else no attribute."""
    def __getattr__(name: str):
        if name in exports:
            return getattr(importlib.import_module(exports[name]), name)
        if not name.startswith("__"):
            try:
                return importlib.import_module(f"{package}.{name}")
            except ModuleNotFoundError as e:
                if e.name != f"{package}.{name}":
                    raise
        raise AttributeError(f"module {package!r} has no attribute {name!r}")
    return __getattr__
