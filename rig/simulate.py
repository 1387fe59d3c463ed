"""The one simulation skeleton: every rig runs through :func:`simulate`.

A rig is a module (its *builder*, named in :mod:`rig.rigs`) that holds only what is its own:

``NAME`` : str
    The rig's name (``Run.rig``).
``parameters() -> ParameterSet``
    The default set; it holds the step ``h`` (s) and the sample rate ``sample_rate`` (Hz).
``options() -> Options``
    The default categorical choices.
``PARTS`` : dict
    A readable name for each key of ``stiff_rates`` (for the step check's message).
``stiff_rates(params, options, **extra) -> dict``
    The fastest rate (1/s) of each stiff part, keyed by the parameter that sets it.
``build(params, options, **extra) -> rig.engine.Model``
    The assembled Exudyn model, its sensors named.
``bounds(model, duration) -> list[Bound]``
    The physical range of the coordinates that can run away, from the set-up.
``signals(model, time_s, data) -> dict``
    The run's signals (names end with their unit) from the sampled sensors ``data`` (sensor
    name -> rows on ``time_s``).
``title(model, duration) -> str``

and, where it needs them, ``prepare(params, options, duration, **extra) -> (params, notes)``
(its own input checks and derived settings, before the step check; a third item, when
returned, replaces ``extra`` for the rest of the run: a friction law resolved once),
``solver(options) -> str`` (default ``"RK44"``), ``implicit_limits(params, options, **extra) ->
{name: (value, limit, what)}`` (where an implicit step stops converging, for :func:`check_work`)
and ``DEFAULT_DURATION`` (s). ``extra`` are the rig's own keywords of
``simulate`` (the lab stand's speed programs, the stern bearing's release, ...).

:func:`simulate` does the rest, the same way for every rig: input checks, the step check
against ``stiff_rates`` (:func:`rig.engine.choose_step`), the run's size and an implicit or adaptive
solver's limits (:func:`check_work`), ``build``, the solve in checked
chunks with the rig's bounds, progress and live streaming, sampling on the one grid
``k / sample_rate`` and the :class:`rig.run.Run`.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from types import ModuleType

import numpy as np

from models.options import Options
from models.parameters import ParameterError, ParameterSet, check_instance
from rig.engine import ADAPTIVE, choose_step, samples, solve, solve_settings
from rig.run import Run, RunFailed
from rig.study import check_duration

#: Solvers that take a fixed step h (the others adapt their step and are interpolated onto the grid).
FIXED_STEP = ("RK44", "GeneralizedAlpha", "TrapezoidalIndex2")
#: The implicit ones among them: not limited by stability, but by where Newton converges.
IMPLICIT = ("GeneralizedAlpha", "TrapezoidalIndex2")
#: The controls every rig's parameter set holds: the step (s) and the sample rate (Hz).
CONTROLS = ("h", "sample_rate")
#: The smallest RK44 step (s) any rig takes: a part that needs less is far from physics (a 20 s
#: run would take more than 2e8 steps).
H_MIN = 1e-7


@dataclass(frozen=True)
class Bound:
    """The physical range of one coordinate of a run: ``|read()| <= limit``.

    Attributes
    ----------
    what : str
        The coordinate, e.g. ``"block x"``.
    unit : str
    limit : float
        Largest magnitude a sound run can reach, in ``unit``, from the set-up.
    read : callable() -> float
        Reads the coordinate from the model being solved.
    depends_on : tuple of str
        The parameters the coordinate depends on (named by the message of a run that leaves it).
    why : str
        How the limit follows from the set-up (for the message).
    """

    what: str
    unit: str
    limit: float
    read: Callable[[], float]
    depends_on: tuple = ()
    why: str = ""


def sample_period(params: ParameterSet) -> float:
    """The period (s) of the one sample grid, ``1 / sample_rate``."""
    return 1.0 / params["sample_rate"]


def simulate(builder: ModuleType, params: ParameterSet, options: Options | None = None,
             duration: float | None = None, *, progress: Callable[[float], None] | None = None,
             stream=None, **extra) -> Run:
    """Build and run the rig of ``builder`` (its builder module, see the module's text) for ``duration`` s.

    Parameters
    ----------
    builder : module
        The rig's builder (``rig.lab_stand.rig``, ...; :func:`rig.rigs.get` ``.load("builder")``).
    params : ParameterSet
        The rig's parameters (``builder.parameters()`` or a variant).
    options : Options, optional
        The rig's options (default ``builder.options()``).
    duration : float, optional
        Simulated time (s); default ``builder.DEFAULT_DURATION``.
    progress : callable(fraction), optional
        Called as the solve advances.
    stream : callable, optional
        A viewer's live hook (:class:`rig.viewer.LiveStream`): the sensors as they are written.
    **extra
        The rig's own keywords (passed to its ``prepare``, ``stiff_rates`` and ``build``).

    Returns
    -------
    Run
        Signals on the grid ``k / sample_rate`` (s), the parameters actually used (a step the
        check chose says so in its source and in ``notes``), the options the model ran with
        (``model.options``: a law handed to the run reads ``friction = user``), the solve's cost.

    Raises
    ------
    ParameterError
        Bad input, or a step ``h`` set too coarse for a stiff part (the message gives the
        step needed); found before anything is solved.
    rig.run.RunFailed
        The run left its physical range or the solver gave up: when, where and the likely cause.
    """
    name = builder.NAME
    from rig.limits import aka

    check_instance("params", params, ParameterSet, f"the {name} rig's parameters()")
    missing = [k for k in CONTROLS if k not in params]
    if missing:
        raise ParameterError(f"params {params.name} lacks the {name} rig's controls {', '.join(map(repr, missing))} "
                             f"(s, Hz): start from the rig's parameters()")
    options = builder.options() if options is None else check_instance("options", options, Options,
                                                                    f"the {name} rig's options()")
    duration = float(getattr(builder, "DEFAULT_DURATION", 10.0) if duration is None else _duration(duration))
    check_duration(duration, minimum=sample_period(params),
                   why=f"one sample period, 1 / sample_rate{aka('sample_rate')}")
    notes: list[str] = []
    if hasattr(builder, "prepare"):
        prepared = _prepared(builder, params, options, duration, extra)
        params, notes = prepared[:2]
        extra = prepared[2] if len(prepared) > 2 else extra   # e.g. a friction law resolved once
    solver = builder.solver(options) if hasattr(builder, "solver") else "RK44"
    if solver in FIXED_STEP:
        params, note = checked_step(builder, params, options, solver, **extra)
        notes = notes + ([note] if note else [])
    check_work(builder, params, options, solver, duration, **extra)
    model = builder.build(params, options, **extra)
    on_chunk = (lambda t: progress(t / duration)) if progress else None
    on_chunk = stream(model.mbs, model.sensors, on_chunk) if stream else on_chunk
    period, h = sample_period(params), params["h"]
    rtol = params["rtol"] if "rtol" in params else 1e-7   # the adaptive solver's tolerance, where it has one
    stats = solve(model.mbs, solve_settings(solver, duration, h, period, rtol), solver,
                  sample_period=period if solver in FIXED_STEP else None,
                  check=health_check(builder, model, duration), on_chunk=on_chunk)
    t, data = sampled(model, duration, period, h if solver in FIXED_STEP else None)
    notes = notes + [n for n in (after(stats) for after in model.after_solve) if n]
    return Run(name, t, builder.signals(model, t, data), params, model.options, stats, builder.title(model, duration),
               context=dict(model.context), notes=notes)


def _prepared(builder: ModuleType, params: ParameterSet, options: Options, duration: float, extra: dict) -> tuple:
    """``builder.prepare``; a friction law the probe refuses names the parameters changed from
    the defaults (the law's values, its load and speed come from the set)."""
    from models.friction_probe import LawRefused

    try:
        return builder.prepare(params, options, duration, **extra)
    except LawRefused as e:
        raise LawRefused(f"{e} ({changed_from_defaults(builder, params)})") from None


def _duration(duration) -> float:
    check_duration(duration)
    return float(duration)


def checked_step(builder: ModuleType, params: ParameterSet, options: Options, solver: str = "RK44",
                 **extra) -> tuple[ParameterSet, str]:
    """``params`` with a step ``h`` that divides the sample period and, for RK44, resolves every
    stiff part of ``builder.stiff_rates`` (:func:`rig.engine.choose_step`).

    A step the user set that fails is refused with the step needed; the default step is
    replaced by the largest that passes, and the note (also the new source of ``h``) says so.
    """
    from rig.limits import aka

    h, period = params["h"], sample_period(params)
    steps = period / h
    if abs(steps - round(steps)) > 1e-9 * steps or round(steps) < 1:
        raise ParameterError(f"h = {h:g} s must divide the sample period 1/sample_rate{aka('sample_rate')} = "
                             f"{period:g} s (e.g. h = {period / max(1, math.ceil(steps - 1e-9)):g} s)")
    if solver != "RK44":   # an implicit step is not limited by stability (its accuracy is the rig's concern)
        return params, ""
    default = builder.parameters().parameter("h")
    is_default = params.parameter("h").source == default.source
    try:
        rates = builder.stiff_rates(params, options, **extra)
    except (OverflowError, ZeroDivisionError):
        rates = {"": math.inf}
    for name, rate in rates.items():
        if not math.isfinite(rate):
            part = f"the {builder.PARTS.get(name, name)} (set by '{name}')" if name else "a stiff part"
            raise ParameterError(f"{part} has no finite rate: a parameter is far outside its physical range "
                                 f"({changed_from_defaults(builder, params)})")
    try:
        h_new, note = choose_step(rates, h, period, is_default, builder.PARTS,
                                  h_min=max(params.parameter("h").low, H_MIN))
    except ParameterError as e:
        raise ParameterError(f"{e} ({changed_from_defaults(builder, params)})") from None
    return (params.updated(h=h_new, source=note) if note else params), note


#: DOPRI5's stability boundary on the negative real axis: its adaptive step keeps rate x h below
#: about this, so a stiff part of rate r takes some duration * r / 3.3 steps (measured on the LuGre
#: rig: 2 s at a bristle rate of 5.9e6 1/s took 37 s of wall time, ten times the 3.8 s at 5.9e5).
DOPRI5_RATE_STEP = 3.3


def check_work(builder: ModuleType, params: ParameterSet, options: Options, solver: str, duration: float,
               **extra) -> None:
    """Before the build: the run's samples and steps within :mod:`rig.limits` (an adaptive
    solver's steps estimated from the fastest rate of ``builder.stiff_rates``), and an implicit
    step within the limits the rig states (``builder.implicit_limits(params, options, **extra)
    -> {parameter: (value, limit, what)}``, measured where Exudyn's Newton iteration fails)."""
    from rig.limits import check_run_size, check_steps

    check_run_size(params["sample_rate"], duration, params["h"] if solver in FIXED_STEP else None)
    if solver in ADAPTIVE:
        rates = builder.stiff_rates(params, options, **extra)
        name, rate = max(rates.items(), key=lambda kv: kv[1])
        part = builder.PARTS.get(name, name)
        check_steps(duration * rate / DOPRI5_RATE_STEP, f"the {part} (rate {rate:.3g} 1/s, set by '{name}') "
                    f"over {duration:g} s with the adaptive {solver} (steps, about rate x duration / "
                    f"{DOPRI5_RATE_STEP:g}; {changed_from_defaults(builder, params)})",
                    "use an implicit or fixed-step solver, or shorten the run")
    if solver in IMPLICIT and hasattr(builder, "implicit_limits"):
        for name, (value, limit, what) in builder.implicit_limits(params, options, **extra).items():
            if not value <= limit:
                given = f" = {params[name]:g} {params.parameter(name).unit}" if name in params else ""
                raise ParameterError(f"parameter '{name}'{given}: {what} "
                                     f"is {value:.3g}, beyond the {limit:g} at which Exudyn's implicit {solver} "
                                     f"step h = {params['h']:g} s stops converging (measured); lower h by "
                                     f"{value / limit:.3g} times or more, or choose solver = RK44 "
                                     f"({changed_from_defaults(builder, params)})")


def changed_from_defaults(builder: ModuleType, params: ParameterSet) -> str:
    """``"changed from the defaults: r = 1e-09 m, ..."`` (the likely cause of a refusal), or
    that none was changed."""
    defaults = builder.parameters()
    changed = [f"{k} = {params[k]:g} {params.parameter(k).unit}" for k in params
               if k in defaults and params[k] != defaults[k] and k not in CONTROLS]
    return f"changed from the defaults: {', '.join(changed)}" if changed else "no parameter changed from the defaults"


def health_check(builder: ModuleType, model, duration: float) -> Callable[[float], str | None]:
    """The check between chunks of a solve: every bound of ``builder.bounds(model, duration)``.

    A coordinate beyond its bound stops the run; the message names the coordinate, its
    bound and how the bound follows from the set-up, the parameters it depends on (those
    changed from the rig's defaults first: the likely cause) and the step.
    """
    bounds = builder.bounds(model, duration)
    p, defaults = model.params, builder.parameters()

    def hint(b: Bound) -> str:
        names = [n for n in b.depends_on if n in p]
        changed = [n for n in names if n in defaults and p[n] != defaults[n]]
        values = lambda ns: ", ".join(f"{n} = {p[n]:g} {p.parameter(n).unit}" for n in ns)  # noqa: E731
        if changed:
            return f"changed from the defaults: {values(changed)} (it depends on {', '.join(names)})"
        return f"it depends on {values(names)}" if names else "check the parameters far from the defaults"

    def check(t: float) -> str | None:
        for b in bounds:
            v = float(b.read())
            if not abs(v) <= b.limit:
                return (f"the {b.what} is {v:.4g} {b.unit}, beyond its bound {b.limit:.3g} {b.unit}"
                        f"{f' ({b.why})' if b.why else ''}; {hint(b)}; the step h = {p['h']:g} s")
        return None

    return check


def sampled(model, duration: float, period: float, h: float | None) -> tuple[np.ndarray, dict]:
    """Every sensor of ``model`` on the grid ``k * period`` (s) up to ``duration``: a fixed-step
    solve (``h``) is read on its exact grid (:func:`rig.engine.samples`); an adaptive one is
    interpolated onto it."""
    mbs = model.mbs
    if h is not None:
        t, data = None, {}
        for name, sensor in model.sensors.items():
            t, data[name] = samples(mbs, sensor, period, duration, h)
        return t, data
    t = np.arange(0.0, duration + 0.5 * period, period)
    data = {}
    for name, sensor in model.sensors.items():
        rows = np.asarray(mbs.GetSensorStoredData(sensor))
        if not len(rows) or rows[-1, 0] < duration * (1 - 1e-9):
            raise RunFailed(f"the adaptive solve stopped at t = {rows[-1, 0] if len(rows) else 0.0:.6g} s of "
                            f"{duration:g} s: reduce the tolerance or raise sample_rate")
        data[name] = np.column_stack([np.interp(t, rows[:, 0], rows[:, i]) for i in range(1, rows.shape[1])])
    return t, data
