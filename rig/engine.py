"""Exudyn plumbing shared by the rigs: symbolic user functions and solving.

User functions are recorded once into Exudyn's symbolic expression trees and evaluated in
C++ (docs/engine_notes.md section 1: 2-3x faster than Python user functions). The formulas themselves live in
``models`` and take an array namespace; :data:`ESYM` is the symbolic one.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from types import SimpleNamespace

import exudyn as exu
import numpy as np
from exudyn.advancedUtilities import CreateSymbolicUserFunction

from rig.run import RunDiverged, SolverFailed, SolveStats

esym = exu.symbolic

#: Symbolic namespace for the formulas of ``models`` (see ``models.numerics``).
ESYM = SimpleNamespace(abs=esym.abs, sin=esym.sin, cos=esym.cos, exp=esym.exp, tanh=esym.tanh, cosh=esym.cosh,
                       sqrt=esym.sqrt, minimum=esym.min, maximum=esym.max, sign=esym.sign, mod=esym.mod,
                       where=esym.IfThenElse)


def new_system():
    """A fresh ``(SystemContainer, MainSystem)`` pair."""
    sc = exu.SystemContainer()
    return sc, sc.AddSystem()


@dataclass
class Model:
    """An assembled Exudyn model of a rig, with the handles a run needs (every rig's
    ``build`` returns one; :func:`rig.simulate.simulate` solves it).

    Attributes
    ----------
    sc, mbs : exudyn SystemContainer and MainSystem
    params : ParameterSet
        The parameters it was built from (step and sample rate included).
    options : Options
    sensors : dict of str to int
        The sensors a run samples, by name (the rig's ``signals`` reads them by these names).
    nodes : dict of str to int
        The nodes of the rig's coordinates, by name (its bounds read them).
    handles : dict
        The rig's own handles (geometry, speed programs, bodies, laws, ...).
    context : dict
        JSON-ready facts a run of it records (an equilibrium, a band, the solver).
    after_solve : list of callable(SolveStats) -> str
        Called once the solve has finished; each returns a note for the run ("" for none),
        e.g. how much of the solve a Python callback took.
    """

    sc: object
    mbs: object
    params: object
    options: object
    sensors: dict
    nodes: dict = field(default_factory=dict)
    handles: dict = field(default_factory=dict)
    context: dict = field(default_factory=dict)
    after_solve: list = field(default_factory=list)


def keep_alive(mbs, obj) -> None:
    """Keep a symbolic function alive as long as ``mbs`` (its expression tree must outlive the run)."""
    mbs.variables.setdefault("_symbolic", []).append(obj)


def install_symbolic(mbs, item, function, user_function_name: str) -> None:
    """Record ``function`` (a scalar user function) symbolically and install it on ``item``."""
    sym = CreateSymbolicUserFunction(mbs, function, user_function_name, item)
    keep_alive(mbs, sym)
    mbs.SetObjectParameter(item, user_function_name, sym)


def _install_vector_function(mbs, item, name: str, vector_args: tuple, function, n: int) -> None:
    """Record ``function(t, *vectors)`` (each vector a list of n symbolic components; it returns
    a list or a symbolic ``Vector``) as the user function ``name`` of ``item`` and install it.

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
               "returnValue": out if isinstance(out, esym.Vector) else esym.Vector(list(out)),
               "returnType": "StdVector"}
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


#: Sensors are written a hair more often than the sample period, so that float round-off of
#: the accumulated write time can never put a sample one step late (measured: with exactly the
#: period, h = 0.25 ms at 2000 Hz writes one step late at t = 70.72 s); :func:`samples`
#: checks the grid.
_WRITE_EARLY = 1e-9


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
    ss.solution.sensors.writePeriod = write_period * (1.0 - _WRITE_EARLY)
    ss.show.computationTime = False
    ss.show.statistics = False
    return ss


#: Largest rate x step of a stiff part for a fixed-step RK4 solve: a third of RK4's stability
#: boundary (2.79 on the negative real axis, 2.83 on the imaginary axis), so that the fastest
#: part is resolved and not merely kept bounded (at 1.0 RK4 loses 0.6 % of an oscillation's
#: amplitude per step and misses a decay by 2 %).
RK4_RATE_STEP = 1.0


def choose_step(rates: dict, h: float, period: float, h_is_default: bool,
                what: dict | None = None, h_min: float = 0.0) -> tuple[float, str]:
    """Check a fixed RK4 step ``h`` (s) against the rates (1/s) of the stiff parts.

    Parameters
    ----------
    rates : dict of str to float
        The fastest rate of each stiff part, keyed by the parameter that sets it.
    h : float
        The step asked for (s); it must divide ``period``.
    period : float
        The sensor period (s): a chosen step is ``period / n`` for a whole n.
    h_is_default : bool
        The user left h at its default: a step too coarse is then replaced by the largest
        one that passes (and said so); a step the user set is refused instead.
    what : dict, optional
        A readable name of each part, for the message.
    h_min : float
        The smallest step allowed (s): a part that needs less is refused as absurd.

    Returns
    -------
    (h, note) : the step to use (s) and a note ("" when h passes as it is).
    """
    name, rate = max(rates.items(), key=lambda kv: kv[1])
    if rate * h <= RK4_RATE_STEP:
        return h, ""
    need = RK4_RATE_STEP / rate
    n = math.ceil(period / need - 1e-9)
    chosen = period / n
    part = (what or {}).get(name, name)
    from models.parameters import ParameterError
    if chosen < h_min:
        raise ParameterError(f"no step down to {h_min:g} s resolves the {part} (rate {rate:.4g} 1/s, set by "
                             f"'{name}', needs h <= {need:.3g} s): a parameter is far outside its physical range")
    why = (f"the {part} (rate {rate:.4g} 1/s, set by '{name}') needs h <= {need:.3g} s for RK4 "
           f"(rate x h <= {RK4_RATE_STEP:g}); h = {h:g} s gives {rate * h:.3g}")
    if not h_is_default:
        raise ParameterError(f"h = {h:g} s is too coarse: {why}; use h = {chosen:.6g} s "
                             f"(the sample period / {n})")
    return chosen, f"h = {chosen:.6g} s chosen by the step check: {why}"


_IMPLICIT = {"GeneralizedAlpha", "TrapezoidalIndex2"}


def _solver_name(solver) -> str:
    return solver if isinstance(solver, str) else str(solver).rsplit(".", 1)[-1]


def solve(mbs, ss, solver="RK44", *, sample_period: float | None = None, check=None,
          on_chunk=None, chunks: int = 40) -> SolveStats:
    """Integrate ``mbs`` with the settings ``ss`` in chunks, checking its health between them.

    Parameters
    ----------
    mbs : exudyn MainSystem
        Assembled.
    ss : SimulationSettings
        From :func:`quiet_settings` (end time, steps, sensor period).
    solver : str or DynamicSolverType
        ``"RK44"``, ``"DOPRI5"``, ``"GeneralizedAlpha"``, ...
    sample_period : float, optional
        Sensor period (s) of a fixed-step solve: chunks then end one step before a sample,
        so that the sample grid and every step are exactly those of an unchunked solve.
    check : callable(t) -> str or None, optional
        The rig's own health check after every chunk (a physical bound, say); a message
        stops the run with :class:`RunDiverged`. Non-finite coordinates always stop it.
    on_chunk : callable(t), optional
        Called after every chunk with the simulated time reached (progress, live streaming).
    chunks : int
        About how many chunks (the finer, the sooner a divergence or Ctrl-C is noticed).
        Implicit solvers run in one chunk: a restart re-initializes Exudyn's generalized-alpha
        state (measured: a 1 % jump of the velocity at the restart of a LuGre pull test), so
        their health is checked at the end only.

    Raises
    ------
    RunDiverged, SolverFailed
        With the time, the coordinate and the likely cause. Ctrl-C raises KeyboardInterrupt
        at the end of the current chunk.
    """
    name = _solver_name(solver)
    ti = ss.timeIntegration
    t_end, n_steps = float(ti.endTime), int(ti.numberOfSteps)
    implicit = name in _IMPLICIT
    chunks = 1 if implicit else max(1, int(chunks))
    ti.solverType = getattr(exu.DynamicSolverType, name)
    s = exu.MainSolverImplicitSecondOrder() if implicit else exu.MainSolverExplicit()
    t0 = time.perf_counter()
    try:
        s.InitializeSolver(mbs, ss)
    except exu.ExudynError as e:
        raise SolverFailed(f"Exudyn's {name} solver did not start: {_words(e)}") from None
    for t_stop in _chunk_ends(t_end, n_steps, sample_period, chunks):
        s.it.endTime = t_stop
        try:
            ok = _solve_steps(s, mbs, ss)
        except exu.ExudynError as e:   # the solver's own error (a singular Jacobian, ...): a failed run
            raise SolverFailed(f"Exudyn's {name} solver stopped at t = {float(s.it.currentTime):.6g} s: "
                               f"{_words(e)}") from None
        t = float(s.it.currentTime)
        if not ok:
            raise SolverFailed(f"Exudyn's {name} solver stopped at t = {t:.6g} s: "
                               f"{s.GetErrorString() or 'no reason given'}")
        _check_finite(mbs, t)
        msg = check(t) if check else None
        if msg:
            raise RunDiverged(f"run stopped at t = {t:.6g} s: {msg}")
        if on_chunk:
            on_chunk(t)
    s.FinalizeSolver(mbs, ss)
    return SolveStats(time.perf_counter() - t0, n_steps, t_end)


def _words(e: BaseException) -> str:
    """An Exudyn error's own words on one line."""
    return " ".join(str(e).split())[:300] or type(e).__name__


def _solve_steps(solver, mbs, ss) -> bool:
    """``solver.SolveSteps``; a Ctrl-C that lands inside Exudyn (it surfaces as a
    ``SystemError`` set by the KeyboardInterrupt of a user function) is a KeyboardInterrupt."""
    try:
        return solver.SolveSteps(mbs, ss)
    except SystemError as e:
        if isinstance(e.__cause__, KeyboardInterrupt) or isinstance(e.__context__, KeyboardInterrupt):
            raise KeyboardInterrupt from None
        raise


def _chunk_ends(t_end: float, n_steps: int, sample_period, chunks: int) -> list[float]:
    """The end time of each chunk, the last one ``t_end``.

    For a fixed step h = t_end/n_steps and a sensor period of m steps, a chunk ends m - 1
    steps before a sample, at the time Exudyn itself reaches there (h added step by step):
    no step then differs from an unchunked solve, and the sample grid goes on unbroken
    (measured: after a restart Exudyn's explicit solvers write m - 1 steps after the chunk's
    end, then every m steps; :func:`samples` checks the grid).
    """
    if sample_period is None or chunks <= 1:
        return [t_end * k / chunks for k in range(1, chunks)] + [t_end]
    h = t_end / n_steps
    m = max(1, int(round(sample_period / h)))
    per = max(m, (n_steps // chunks) // m * m)   # steps per chunk, a multiple of m
    ends, t, done = [], 0.0, 0
    for stop in range(per - (m - 1), n_steps - 1, per):
        t = float(np.add.accumulate(np.r_[t, np.full(stop - done, h)])[-1])
        ends.append(t)
        done = stop
    return ends + [t_end]


def _check_finite(mbs, t: float) -> None:
    """Stop a run whose coordinates turned NaN or infinite, naming the node."""
    sd = mbs.systemData
    if all(np.all(np.isfinite(get())) for get in (sd.GetODE2Coordinates, sd.GetODE2Coordinates_t,
                                                   sd.GetODE1Coordinates)):
        return
    for n in range(sd.NumberOfNodes()):
        for kind in (exu.OutputVariableType.Coordinates, exu.OutputVariableType.Coordinates_t):
            try:
                v = np.atleast_1d(mbs.GetNodeOutput(n, kind))
            except Exception:  # a node without this output (ground, ODE1 velocities)
                continue
            if not np.all(np.isfinite(v)):
                i = int(np.argmax(~np.isfinite(v)))
                what = "velocity" if kind == exu.OutputVariableType.Coordinates_t else "coordinate"
                raise RunDiverged(f"run diverged at t = {t:.6g} s: {what} {i} of node "
                                  f"'{mbs.GetNode(n)['name']}' is {v[i]} (a step too coarse for a "
                                  "stiff part, or a parameter far outside its physical range)")
    raise RunDiverged(f"run diverged at t = {t:.6g} s: a coordinate is not finite")


def samples(mbs, sensor, sample_period: float, t_end: float, h: float | None = None):
    """The stored values of ``sensor`` on the exact grid ``k * sample_period`` (s).

    Returns ``(time_s, values)`` with ``time_s = k * sample_period`` (not Exudyn's
    accumulated write time) and ``values`` of shape (n, columns). Rows written between
    samples (the end of a chunk) and repeated rows are dropped; a missing or misplaced
    sample raises :class:`SolverFailed` (never a silently shifted series).
    """
    data = np.asarray(mbs.GetSensorStoredData(sensor))
    n = int(math.floor(t_end / sample_period + 1e-9)) + 1   # the samples up to t_end
    tol = 0.5 * (h if h else sample_period * 1e-3)
    k = np.rint(data[:, 0] / sample_period)
    on_grid = np.abs(data[:, 0] - k * sample_period) <= tol
    k, rows = k[on_grid].astype(np.int64), data[on_grid, 1:]
    keep = np.concatenate([[True], np.diff(k) > 0]) if len(k) else np.zeros(0, bool)
    k, rows = k[keep], rows[keep]
    if len(k) != n or (n and (k[0] != 0 or k[-1] != n - 1)):
        missing = sorted(set(range(n)) - set(k.tolist()))[:3]
        raise SolverFailed(f"sensor {sensor}: {len(k)} samples on the {sample_period:g} s grid, "
                           f"expected {n} (first missing at t = {[m * sample_period for m in missing]} s)")
    return k * sample_period, rows


def whole_steps(t_end: float, h: float) -> tuple[float, int]:
    """``(t, n)``: the end time of a fixed-step solve of step ``h`` (s) up to ``t_end`` (s) and
    its number of steps. A ``t_end`` that is not a whole number of steps ends at the last
    whole step before it (Exudyn divides ``t_end`` evenly: a step other than h would move the
    sensor samples off their grid); the samples up to ``t_end`` all lie within."""
    n = max(1, int(math.floor(t_end / h + 1e-9)))
    return (t_end if abs(n * h - t_end) <= 1e-9 * t_end else n * h), n


ADAPTIVE = ("DOPRI5",)


def solve_settings(solver: str, duration: float, h: float, period: float, rtol: float = 1e-7):
    """``SimulationSettings`` of a solve of ``duration`` s with ``solver``, sensors every
    ``period`` (s): a fixed step ``h`` (s) up to the last whole step at or before ``duration``
    (:func:`whole_steps`); an adaptive solver's largest step is ``period``, its tolerances
    ``rtol`` (relative) and ``rtol * 1e-3`` (absolute)."""
    if solver in ADAPTIVE:
        t_end, n_steps = duration, max(1, int(round(duration / period)))
    else:
        t_end, n_steps = whole_steps(duration, h)
    ss = quiet_settings(t_end, n_steps, period)
    if solver != "RK44":
        ti = ss.timeIntegration
        ti.relativeTolerance = rtol
        ti.absoluteTolerance = rtol * 1e-3
        # Exudyn's implicit step adaptation with modified Newton was measured to accept diverged
        # steps on the LuGre ODE1 system (a final |v| = 1e5 m/s at h = 1e-5 s): keep it fixed
        ti.adaptiveStep = solver not in _IMPLICIT
        ti.newton.useModifiedNewton = True
    return ss
