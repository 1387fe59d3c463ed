"""Exudyn plumbing shared by the rigs: symbolic user functions and solving.

User functions are recorded once into Exudyn's symbolic expression trees and evaluated in
C++ (docs/engine_notes.md section 1: 2-3x faster than Python user functions). The formulas themselves live in
``models`` and take an array namespace; :data:`ESYM` is the symbolic one.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from types import SimpleNamespace

import exudyn as exu
from exudyn.advancedUtilities import CreateSymbolicUserFunction

esym = exu.symbolic

#: Symbolic namespace for the formulas of ``models`` (see ``models.numerics``).
ESYM = SimpleNamespace(abs=esym.abs, sin=esym.sin, cos=esym.cos, exp=esym.exp, tanh=esym.tanh, cosh=esym.cosh,
                       sqrt=esym.sqrt, minimum=esym.min, maximum=esym.max, sign=esym.sign,
                       where=esym.IfThenElse)


def new_system():
    """A fresh ``(SystemContainer, MainSystem)`` pair."""
    sc = exu.SystemContainer()
    return sc, sc.AddSystem()


def keep_alive(mbs, obj) -> None:
    """Keep a symbolic function alive as long as ``mbs`` (its expression tree must outlive the run)."""
    mbs.variables.setdefault("_symbolic", []).append(obj)


def install_symbolic(mbs, item, function, user_function_name: str) -> None:
    """Record ``function`` (a scalar user function) symbolically and install it on ``item``."""
    sym = CreateSymbolicUserFunction(mbs, function, user_function_name, item)
    keep_alive(mbs, sym)
    mbs.SetObjectParameter(item, user_function_name, sym)


def _install_vector_function(mbs, item, name: str, vector_args: tuple, function, n: int) -> None:
    """Record ``function(t, *vectors)`` (each vector a list of n symbolic components) as the
    user function ``name`` of ``item`` and install it.

    ``CreateSymbolicUserFunction`` records vector arguments of generic objects as empty
    vectors (docs/engine_notes.md section 2), so they are built here with the right size.
    """
    t = esym.Real("t", 0.0)
    vectors = [esym.Vector(a, [0.0] * n) for a in vector_args]
    was = esym.GetRecording()
    esym.SetRecording(True)
    try:
        out = function(t, *[[v[i] for i in range(n)] for v in vectors])
    finally:
        esym.SetRecording(was)
    fn_dict = {"functionName": name, "argList": [mbs, t, esym.Real("itemNumber", 0), *vectors],
               "argTypeList": ["MainSystem", "Real", "Index"] + ["StdVector"] * len(vectors),
               "returnValue": esym.Vector(list(out)), "returnType": "StdVector"}
    sym = esym.UserFunction()
    sym.SetUserFunctionFromDict(mbs, fn_dict, name, item, "None")
    keep_alive(mbs, sym)
    mbs.SetObjectParameter(item, name, sym)


def install_symbolic_generic_ode2_force(mbs, item, function, n: int) -> None:
    """Record the force ``function(t, q, q_t) -> list of n`` of an ``ObjectGenericODE2``
    with ``n`` coordinates symbolically and install it."""
    _install_vector_function(mbs, item, "forceUserFunction", ("q", "q_t"), function, n)


def install_symbolic_generic_ode1_rhs(mbs, item, function, n: int) -> None:
    """Record the right-hand side ``function(t, q) -> list of n`` of an ``ObjectGenericODE1``
    with ``n`` coordinates symbolically and install it."""
    _install_vector_function(mbs, item, "rhsUserFunction", ("q",), function, n)


@dataclass(frozen=True)
class SolveStats:
    """Cost of one solve: wall time (s), steps, simulated time (s)."""

    wall_s: float
    steps: int
    simulated_s: float

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall-clock second."""
        return self.simulated_s / self.wall_s if self.wall_s > 0 else float("inf")


def quiet_settings(t_end: float, n_steps: int, write_period: float):
    """``SimulationSettings`` for ``n_steps`` steps up to ``t_end`` (s), sensors written every
    ``write_period`` (s); console output and the solution file switched off.

    For adaptive solvers ``n_steps`` sets the largest step (``t_end / n_steps``).
    """
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.endTime = t_end
    ti.numberOfSteps = n_steps
    ti.verboseMode = 0
    ti.explicit.computeEndOfStepAccelerations = False
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = write_period
    ss.show.computationTime = False
    ss.show.statistics = False
    return ss


def solve_explicit(mbs, t_end: float, h: float, write_period: float,
                   solver=exu.DynamicSolverType.RK44) -> SolveStats:
    """Integrate ``mbs`` with a fixed-step explicit solver, writing sensors every ``write_period``.

    Console output and the solution file are switched off (:func:`quiet_settings`).
    """
    ss = quiet_settings(t_end, int(round(t_end / h)), write_period)
    exu.solver.solverCheckMemoryAllocationsThreshold = 1e9  # vector user functions allocate
    t0 = time.perf_counter()
    mbs.SolveDynamic(ss, solverType=solver)
    return SolveStats(time.perf_counter() - t0, ss.timeIntegration.numberOfSteps, t_end)
