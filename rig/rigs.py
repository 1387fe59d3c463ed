"""The registry of rigs: for each rig its name, its builder, its views, its measures and its
experiments, in the order ``rig list`` shows them.

A rig is named by modules, imported on first use (so that ``rig list`` does not pay for Exudyn):

* ``builder``: the rig contract of :mod:`rig.simulate` (``NAME``, ``parameters``, ``options``,
  ``stiff_rates``, ``build``, ``bounds``, ``signals``, ...);
* ``views``: ``figure(run)``, ``blueprint(run)``, ``record(run, rec)`` and optionally ``LIVE``
  and ``COMPARE`` (what a live viewer and ``rig compare`` show); a missing one falls back to
  plain time histories;
* ``measures``: ``measure(run) -> dict``, the figures a run of the rig is measured by, and
  optionally ``MEASURES``, each experiment's list of them with units (:mod:`rig.readout`);
* ``experiments``: ``EXPERIMENTS``, the list ``rig list`` and ``rig run`` know.

A rig of one's own can be one file that holds all four (``tests/rigs/belt_block.py`` is one):
name its module in the environment variable :data:`PLUGINS_VARIABLE` (comma-separated
module names, importable from ``sys.path``), and every command sees it beside the built-in
rigs, Dask workers included (they inherit the environment).
"""
from __future__ import annotations

import difflib
import importlib
import os
from dataclasses import dataclass
from functools import cache
from types import ModuleType

from models.parameters import ParameterError

#: The environment variable that names the modules of extra rigs (comma-separated).
PLUGINS_VARIABLE = "FRICTION_RIG_PLUGINS"


@dataclass(frozen=True)
class RigEntry:
    """One rig of the registry: its name and the modules that make it (see the module's text)."""

    name: str
    builder: str
    views: str
    measures: str
    experiments: str

    def load(self, part: str) -> ModuleType:
        """The module of ``part`` (``builder``, ``views``, ``measures`` or ``experiments``)."""
        return importlib.import_module(getattr(self, part))

    def experiment_list(self) -> list:
        """The rig's experiments (:class:`rig.study.Experiment`), in ``rig list`` order."""
        return list(self.load("experiments").EXPERIMENTS)


def _package(name: str, package: str) -> RigEntry:
    return RigEntry(name, f"{package}.rig", f"{package}.views", f"{package}.measures", f"{package}.experiments")


BUILT_IN = (_package("lab-stand", "rig.lab_stand"), _package("stern-bearing", "rig.stern_bearing"),
            _package("lugre", "rig.lugre"))


def _plugin(module_name: str) -> RigEntry:
    """The entry of a one-file rig: its module holds the builder, views, measures and experiments."""
    try:
        module = importlib.import_module(module_name)
    except ImportError as e:
        raise ParameterError(f"{PLUGINS_VARIABLE}: cannot import the rig module {module_name!r} ({e})") from None
    name = getattr(module, "NAME", None)
    if not isinstance(name, str) or not hasattr(module, "EXPERIMENTS"):
        raise ParameterError(f"{PLUGINS_VARIABLE}: {module_name!r} is not a rig module (it needs NAME, a str, and "
                             "EXPERIMENTS; see rig.simulate for the contract)")
    return RigEntry(name, module_name, module_name, module_name, module_name)


@cache
def _registry(plugins: str) -> dict[str, RigEntry]:
    entries = list(BUILT_IN) + [_plugin(m.strip()) for m in plugins.split(",") if m.strip()]
    out: dict[str, RigEntry] = {}
    for e in entries:
        if e.name in out:
            raise ParameterError(f"two rigs are called {e.name!r} ({out[e.name].builder}, {e.builder})")
        out[e.name] = e
    return out


def registry() -> dict[str, RigEntry]:
    """Every rig by name: the built-in ones, then those of :data:`PLUGINS_VARIABLE`."""
    return _registry(os.environ.get(PLUGINS_VARIABLE, ""))


def get(name: str) -> RigEntry:
    """The rig called ``name``; an unknown name fails with the close ones."""
    rigs = registry()
    if name not in rigs:
        close = difflib.get_close_matches(name, list(rigs), n=3)
        hint = f"; did you mean {', '.join(close)}?" if close else ""
        raise ParameterError(f"unknown rig {name!r}{hint} (rigs: {', '.join(rigs)})")
    return rigs[name]


def views(name: str) -> ModuleType | None:
    """The view module of the rig ``name``, or None for a rig that is not registered (a run
    read back from a folder of a rig no longer installed)."""
    rigs = registry()
    return rigs[name].load("views") if name in rigs else None
