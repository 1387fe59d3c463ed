"""The Exudyn LuGre rig: a torsional shaft or a mass on a spring with LuGre bearing friction.

The equations, the drives and the scipy reference are in :mod:`models.lugre_oscillator`.
Here ``[q, q', z]`` are the coordinates of one ``NodeGenericODE1`` and the equations one
``ObjectGenericODE1`` whose right-hand side (:func:`models.lugre_oscillator.rhs`) is recorded
once as an Exudyn symbolic user function and evaluated in C++: z is an Exudyn coordinate,
not a hidden Python state.

Two levels, one result (:class:`rig.run.Run`):

* :func:`simulate` ``(params, options, duration)``: a :class:`ParameterSet` of friction, body
  and drive values (:data:`rig.lugre.parameters.RUN_SET`) and the categorical choices
  :data:`OPTIONS` (``body``, ``drive``, ``solver``, ``friction``) -- what ``rig run lugre-run``
  calls;
* :func:`simulate_model` ``(friction, body, drive, duration, ...)``: the models themselves,
  as the studies use them; :func:`solve_scipy` runs the same equations in scipy.

>>> run = simulate(parameters().updated(Omega=1.0), run_options(body="shaft"), duration=1.0)
>>> run.rig, run.options["drive"], run.options["body"], len(run.time_s), "theta_rad" in run.signals
('lugre', 'pull', 'shaft', 1001, True)
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from models.friction_materials import lugre_from_set
from models.lugre import StaticStribeck, dahl
from models.lugre_oscillator import (
    DRIVES,
    Drive,
    Oscillator,
    coordinate_names,
    initial_state,
    n_states,
    rhs,
    signals,
    solve_reference,
)
from models.options import Option, Options
from models.parameters import Parameter, ParameterError, ParameterSet, check_instance, check_value
from rig.engine import SolverFailed, SolveStats, choose_step, samples, solve
from rig.lugre.parameters import RUN_SET
from rig.run import Run
from rig.study import check_duration

SOLVERS = ("GeneralizedAlpha", "DOPRI5", "RK44")

#: The categorical choices of a run.
OPTIONS = (
    Option("body", ("mass", "shaft"), "mass",
           "mass: slider m on spring k, damping ratio xi; shaft: inertia j, k_s, c_s, journal "
           "radius r (loads in N m, friction at the journal)"),
    Option("drive", DRIVES, "pull",
           "velocity: imposed sliding velocity v_mean + v_amp sin(2 pi n_rpm t/60); force: "
           "applied u0 + u_amp sin(2 pi n_rpm t/60) + u_rate t on the body; pull: spring end "
           "dragged at Omega"),
    Option("solver", SOLVERS, "GeneralizedAlpha",
           "GeneralizedAlpha: implicit, fixed step h (trapezoidal on ODE1); DOPRI5: adaptive, "
           "steps at most dt_out; RK44: explicit, fixed step h"),
    Option("friction", ("lugre", "dahl", "stribeck"), "lugre",
           "lugre: eq. (4); dahl: eq. (6) (sigma1 = sigma2 = 0, Fs = Fc); stribeck: the static "
           "law eq. (5), sgn(v) regularized by v_eps"),
)

#: The solvers of the scipy reference (:func:`solve_scipy`).
REFERENCE_SOLVER = Option("solver", ("LSODA", "Radau"), "LSODA", "scipy solve_ivp method")


def run_options(**changes) -> Options:
    """The rig's options, defaults changed by ``changes`` (validated)."""
    return Options("lugre", OPTIONS, changes)


def parameters() -> ParameterSet:
    """The default parameters of a run (Table 1 NBR friction, both bodies, all drives)."""
    return RUN_SET


def model_of(params: ParameterSet, options: Options):
    """``(friction, body, drive)`` of a parameter set and options (see :data:`OPTIONS`)."""
    lugre = lugre_from_set(params)
    law = options["friction"]
    friction = (lugre if law == "lugre" else dahl(lugre.sigma0, lugre.Fc) if law == "dahl"
                else StaticStribeck.of(lugre, params["v_eps"]))
    body = (Oscillator.shaft(params["j"], params["c_s"], params["k_s"], params["r"])
            if options["body"] == "shaft" else Oscillator.mass_spring(params["m"], params["k"], params["xi"]))
    kind = options["drive"]
    drive = Drive(kind, Omega=params["Omega"] if kind == "pull" else 0.0, u0=params["u0"],
                  u_amp=params["u_amp"], u_rate=params["u_rate"], v_mean=params["v_mean"],
                  v_amp=params["v_amp"], n_rpm=params["n_rpm"])
    return friction, body, drive


# --- Exudyn ---------------------------------------------------------------------------
@dataclass
class System:
    """A built Exudyn rig: container, main system, the sensor of ``[q, q', z]``, state count."""

    container: object
    mbs: object
    sensor: int
    n_states: int


def build(params: ParameterSet, options: Options | None = None, z0: float = 0.0) -> System:
    """The Exudyn system of a parameter set and options (see :func:`build_model`)."""
    return build_model(*model_of(params, options or run_options()), z0=z0)


def build_model(friction, body: Oscillator, drive: Drive, z0: float = 0.0) -> System:
    """The Exudyn system: one NodeGenericODE1 [q, q', z] and one ObjectGenericODE1.

    The symbolic right-hand side is recorded once and kept alive with ``mbs``
    (:func:`rig.engine.install_symbolic_generic_ode1_rhs`).
    """
    import exudyn as exu
    import exudyn.itemInterface as eii

    from rig.engine import ESYM, install_symbolic_generic_ode1_rhs

    n = n_states(friction, drive)
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    node = mbs.AddNode(eii.NodeGenericODE1(referenceCoordinates=[0.0] * n,
                                           initialCoordinates=initial_state(friction, drive, z0),
                                           numberOfODE1Coordinates=n))
    obj = mbs.AddObject(eii.ObjectGenericODE1(nodeNumbers=[node]))
    install_symbolic_generic_ode1_rhs(mbs, obj, lambda t, q: rhs(t, q, friction, body, drive, ESYM), n)
    sensor = mbs.AddSensor(eii.SensorNode(nodeNumber=node, storeInternal=True,
                                          outputVariableType=exu.OutputVariableType.Coordinates))
    mbs.Assemble()
    return System(sc, mbs, sensor, n)


def _settings(solver: str, duration: float, h: float, dt_out: float, rtol: float):
    from rig.engine import quiet_settings, whole_steps

    # adaptive: numberOfSteps sets the largest step; keep it at the output period so the
    # sensors sample every period
    if solver == "DOPRI5":
        t_end, n_steps = duration, max(1, int(round(duration / dt_out)))
    else:   # fixed step: exactly h (the sensor grid stays exact)
        t_end, n_steps = whole_steps(duration, h)
    ss = quiet_settings(t_end, n_steps, dt_out)
    ti = ss.timeIntegration
    ti.relativeTolerance = rtol
    ti.absoluteTolerance = rtol * 1e-3
    # Exudyn's implicit step adaptation (on by default), together with modified Newton,
    # was measured to accept diverged steps on this ODE1 system (a final step with
    # |v| = 1e5 m/s; the whole run at h = 1e-5 s): keep the step fixed.
    ti.adaptiveStep = solver != "GeneralizedAlpha"
    ti.newton.useModifiedNewton = True
    return ss


def stiff_rates(friction, body: Oscillator, drive: Drive, v_scale: float) -> dict[str, float]:
    """The fastest rate (1/s) of each stiff part, keyed by the parameter that sets it, for the
    RK44 step check (:func:`rig.engine.choose_step`): the static law's regularized sign
    (slope Fs / v_eps); the bristles' relaxation |v| / g(v) at the sliding speed ``v_scale``
    (m/s) and, unless the velocity is imposed, their oscillation sqrt((sigma0 r^2 + k) / I)
    and damping (sigma1 + sigma2) r^2 / I on the body's inertia I; the body's own damping."""
    I, r2 = body.inertia, body.lever ** 2
    if isinstance(friction, StaticStribeck):
        return {"v_eps": friction.Fs * r2 / (friction.v_eps * I), "c": body.damping / I}
    rates = {"sigma0": friction.relaxation_rate(max(v_scale, 1e-6))}
    if drive.kind != "velocity":
        rates["sigma0"] = max(rates["sigma0"], math.sqrt((friction.sigma0 * r2 + body.stiffness) / I))
        rates["sigma1"] = (friction.sigma1 + friction.sigma2) * r2 / I
        rates["c"] = body.damping / I
    return rates


#: What sets each rate of :func:`stiff_rates`, for the step check's message.
_PARTS = {"v_eps": "static law's sign regularization (Fs / v_eps on the inertia m or j)",
          "sigma0": "bristles (sigma0 on the inertia m or j, relaxing at |v| / g(v))",
          "sigma1": "bristle damping (sigma1 + sigma2 on the inertia m or j)",
          "c": "body's damping (xi or c_s on the inertia m or j)"}

#: The smallest RK44 step (s) the rig takes: a part that needs less is far from physics (and
#: a 20 s run would take more than 2e8 steps).
H_MIN = 1e-7


def bristle_bound(friction, z0: float = 0.0) -> float | None:
    """Largest |z| (m) a sound run can reach: the LuGre z equation keeps |z| within
    max(|z0|, Fs / sigma0); beyond 10 times that the integration has gone wrong (None for the
    static law, which has no z)."""
    if isinstance(friction, StaticStribeck):
        return None
    return 10.0 * max(abs(z0), friction.z_bound())


def _bristle_check(system: System, friction, z0: float, h: float, solver: str):
    """The health check of a run: the bristle deflection within :func:`bristle_bound`."""
    import exudyn as exu

    bound = bristle_bound(friction, z0)
    if bound is None:
        return None

    def check(t):
        z = float(np.atleast_1d(system.mbs.GetNodeOutput(0, exu.OutputVariableType.Coordinates))[-1])
        if abs(z) > bound:
            return (f"the bristle deflection z = {z:.4g} m is beyond {bound:.3g} m (10 Fs / sigma0): the "
                    f"{solver} step h = {h:g} s is too coarse for the bristles (parameter 'sigma0', and "
                    "the inertia m or j), or a parameter is far outside its physical range")
        return None

    return check


def simulate(params: ParameterSet, options: Options | None = None, duration: float = 20.0,
             stream=None, progress=None) -> Run:
    """One run of the rig: ``params`` (:data:`rig.lugre.parameters.RUN_SET`; ``dt_out`` the
    output period, ``h`` the step of the fixed-step solvers), ``options`` (:data:`OPTIONS`),
    ``duration`` in s; ``stream``: a viewer's live hook (:class:`rig.viewer.LiveStream`);
    ``progress(fraction)`` is called as the solve advances (not inside an implicit solve).
    Returns a :class:`rig.run.Run` (``rig="lugre"``)."""
    check_instance("params", params, ParameterSet, "rig.lugre.parameters()")
    options = run_options() if options is None else check_instance("options", options, Options, "run_options()")
    friction, body, drive = model_of(params, options)
    solver = options["solver"]
    # RK44 at the default h (set for the implicit solver) takes the step its stiff parts need
    h_default = params.parameter("h").source == RUN_SET.parameter("h").source
    h = None if solver == "DOPRI5" or (solver == "RK44" and h_default) else params["h"]
    return simulate_model(friction, body, drive, duration, dt_out=params["dt_out"], solver=solver,
                          h=h, params=params, options=options, stream=stream, progress=progress)


def simulate_model(friction, body: Oscillator, drive: Drive, duration: float,
                   dt_out: float = 1e-3, solver: str = "GeneralizedAlpha", h: float | None = None,
                   rtol: float = 1e-7, z0: float = 0.0, params: ParameterSet | None = None,
                   options: Options | None = None, stream=None, progress=None) -> Run:
    """Run the Exudyn rig on the models themselves; histories on ``0, dt_out, ..., duration``.

    Parameters
    ----------
    friction : LuGre or StaticStribeck
    body : Oscillator
    drive : Drive
    duration : float, s
    dt_out : float, s
        Output period.
    solver : {"GeneralizedAlpha", "DOPRI5", "RK44"}
        Implicit GeneralizedAlpha (trapezoidal rule on ODE1 coordinates; default: measured
        fastest at the accuracy needed, see docs/findings_lugre.md) with step ``h``
        (default ``min(dt_out, 2e-4 s)``); adaptive DOPRI5 (steps at most ``dt_out``); or
        RK44 with fixed step ``h`` (default: the largest that divides ``dt_out`` and keeps every
        stiff part of :func:`stiff_rates` inside RK4's stability region, ``rig.engine.choose_step``
        -- the LuGre z equation relaxes at |v|/g(v), up to 1e5 1/s); an RK44 step ``h`` given too
        coarse is refused with the step needed.
        A fixed-step run whose bristle deflection leaves :func:`bristle_bound` stops with
        :class:`rig.engine.RunDiverged`.
    rtol : float
        Relative tolerance of DOPRI5 (absolute: rtol * 1e-3).
    z0 : float, m
        Initial bristle deflection.
    params, options : optional
        What the run records as its parameters and options (default: the models' own values).
    stream : callable, optional
        A viewer's live hook (:class:`rig.viewer.LiveStream`); the implicit solver runs in one
        chunk, so it sends at the end only.
    progress : callable(fraction), optional
        Called after every chunk of the solve (the implicit solver: at its end only).
    """

    if solver not in SOLVERS:
        raise ParameterError(f"solver {solver!r} is not one of: {', '.join(SOLVERS)}")
    check_duration(duration)
    dt_out = check_value("dt_out", dt_out, 0.0, low_open=True, unit="s")
    check_duration(duration, minimum=dt_out, why="one output period, dt_out")
    rtol = check_value("rtol", rtol, 0.0, 1.0, low_open=True, high_open=True)
    z0 = check_value("z0", z0, unit="m")
    if h is not None:
        h = check_value("h", h, 0.0, low_open=True, unit="s")
    v_scale = max(abs(drive.v_mean) + abs(drive.v_amp), abs(drive.Omega) * body.lever, 0.01)
    h_given = h is not None
    if h is None:   # RK44: the step check below picks the largest step that passes
        h = dt_out if solver == "RK44" else 2e-4
    h = min(h, dt_out)
    # the sensor grid is exact only if the step divides the output period
    h = dt_out / math.ceil(dt_out / h - 1e-9)
    note = ""
    if solver == "RK44":
        h, note = choose_step(stiff_rates(friction, body, drive, v_scale), h, dt_out, not h_given, _PARTS,
                           h_min=H_MIN)
    system = build_model(friction, body, drive, z0)
    ss = _settings(solver, duration, h, dt_out, rtol)
    fixed = solver != "DOPRI5"
    on_chunk = (lambda t: progress(t / duration)) if progress else None
    on_chunk = stream(system.mbs, {"state": system.sensor}, on_chunk) if stream else on_chunk
    stats = solve(system.mbs, ss, solver, sample_period=dt_out if fixed else None,
                  check=_bristle_check(system, friction, z0, h, solver), on_chunk=on_chunk)
    if fixed:  # on the exact output grid, checked
        t, values = samples(system.mbs, system.sensor, dt_out, duration, h)
        y = values.T
    else:      # adaptive steps: interpolated onto the output grid
        data = system.mbs.GetSensorStoredData(system.sensor)
        _check_solution(data, solver, duration)
        t = np.arange(0.0, duration + 0.5 * dt_out, dt_out)
        y = np.vstack([np.interp(t, data[:, 0], data[:, i + 1]) for i in range(data.shape[1] - 1)])
    info = {"solver": solver, "step_s": h if fixed else None, "rtol": None if fixed else rtol}
    options = options or _model_options(friction, body, drive, OPTIONS[2], solver)
    run = _run(t, y, friction, body, drive, stats, f"Exudyn {solver}", info, params, options)
    run.notes = [note] if note else []
    return run


def _check_solution(data, solver: str, duration: float) -> None:
    """Raise, saying when and why, if an adaptive solve stopped short (no silent wrong run)."""
    if len(data) and data[-1, 0] >= duration * (1 - 1e-9):
        return
    t_bad = float(data[-1, 0]) if len(data) else 0.0
    raise SolverFailed(f"Exudyn {solver} stopped at t = {t_bad:.6g} s of {duration:g} s: "
                       "reduce the tolerance or the output period dt_out")


def solve_scipy(friction, body: Oscillator, drive: Drive, duration: float,
                dt_out: float = 1e-3, method: str = "LSODA", rtol: float = 1e-8,
                z0: float = 0.0) -> Run:
    """The same equations with scipy ``solve_ivp`` (LSODA or Radau), for comparison.

    ``stats.steps`` is 0 (solve_ivp does not report them); ``context["solver_info"]`` holds
    the number of right-hand side evaluations.
    """
    method = REFERENCE_SOLVER.check(method)
    t, y, info = solve_reference(friction, body, drive, duration, dt_out, method, rtol, z0)
    opts = _model_options(friction, body, drive, REFERENCE_SOLVER, method)
    return _run(t, y, friction, body, drive, SolveStats(info["wall_s"], 0, duration),
                f"scipy {method}", {"nfev": info["nfev"]}, None, opts)


def _run(t, y, friction, body, drive, stats, solver_name, info, params, options) -> Run:
    """The :class:`Run` of a solved state history."""
    body_name = "shaft" if body.torsional else "mass"
    context = {"body": body_name, "drive": drive.kind, "solver": solver_name, "solver_info": info}
    if drive.kind != "velocity":
        context["coordinate"] = coordinate_names(body)[0]
    return Run("lugre", t, signals(t, y, friction, body, drive),
               params if params is not None else model_parameters(friction, body, drive), options,
               stats, f"LuGre rig: {body_name}, drive {drive.kind}, {solver_name}", context=context)


def _model_options(friction, body, drive, solver: Option, value: str) -> Options:
    law = "stribeck" if isinstance(friction, StaticStribeck) else "lugre"
    return Options("lugre", (*OPTIONS[:2], solver, OPTIONS[3]),
                   {"body": "shaft" if body.torsional else "mass", "drive": drive.kind,
                    "solver": value, "friction": law})


_UNITS = {"sigma0": "N/m", "sigma1": "N s/m", "sigma2": "N s/m", "Fc": "N", "Fs": "N", "vs": "m/s",
          "v_eps": "m/s", "inertia": ("kg", "kg m^2"), "damping": ("N s/m", "N m s/rad"),
          "stiffness": ("N/m", "N m/rad"), "lever": "m", "Omega": ("m/s", "rad/s"),
          "u0": ("N", "N m"), "u_amp": ("N", "N m"), "u_rate": ("N/s", "N m/s"), "v_mean": "m/s",
          "v_amp": "m/s", "n_rpm": "rpm"}


def model_parameters(friction, body: Oscillator, drive: Drive) -> ParameterSet:
    """The values of the models as a parameter set (absolute forces; what a run records when
    it was given models rather than a parameter set)."""
    entries = []
    for obj in (friction, body, drive):
        for f in fields(obj):
            value = getattr(obj, f.name)
            if isinstance(value, str):
                continue
            unit = _UNITS[f.name]
            unit = unit[body.torsional] if isinstance(unit, tuple) else unit
            entries.append(Parameter(f.name, value, unit, f"given ({type(obj).__name__})",
                                     description=f"{type(obj).__name__}.{f.name}"))
    return ParameterSet(f"lugre {type(friction).__name__}", entries,
                        "Friction in absolute units (models.lugre).")
