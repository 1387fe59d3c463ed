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
import sys
from dataclasses import fields

import numpy as np

from models.friction_laws import LuGre as LuGreLaw
from models.friction_laws import Stribeck
from models.friction_sets import USER, friction_option
from models.lugre import LuGre, StaticStribeck
from models.lugre_oscillator import (
    DRIVES,
    AtLoad,
    Drive,
    Oscillator,
    coordinate_names,
    initial_state,
    n_states,
    rhs,
    solve_reference,
)
from models.lugre_oscillator import signals as lugre_signals
from models.options import Option, Options
from models.parameters import Parameter, ParameterError, ParameterSet, check_value
from rig import friction as fr
from rig import simulate as skeleton
from rig.engine import Model
from rig.lugre.parameters import FRICTION_LAWS, FRICTION_UNFIT, RUN_SET
from rig.run import Run, SolveStats
from rig.simulate import Bound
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
    friction_option(FRICTION_LAWS, "lugre", FRICTION_UNFIT),
)

#: The solvers of the scipy reference (:func:`solve_scipy`).
REFERENCE_SOLVER = Option("solver", ("LSODA", "Radau"), "LSODA", "scipy solve_ivp method")


def run_options(**changes) -> Options:
    """The rig's options, defaults changed by ``changes`` (validated)."""
    return Options("lugre", OPTIONS, changes)


def parameters() -> ParameterSet:
    """The default parameters of a run (Table 1 NBR friction, both bodies, all drives)."""
    return RUN_SET


def model_of(params: ParameterSet, options: Options, friction=None):
    """``(friction, body, drive)`` of a parameter set and options (see :data:`OPTIONS`): the law
    of the option ``friction`` (lugre: eq. (4); dahl: eq. (6); stribeck: eq. (5), sgn(v)
    regularized by v_eps; models/friction_laws.py) or ``friction`` (a law of one's own, or a
    :class:`rig.friction.Contact`), under the load Fn (:class:`models.lugre_oscillator.AtLoad`)."""
    contact = contact_of(params, options, friction)
    body = (Oscillator.shaft(params["j"], params["c_s"], params["k_s"], params["r"])
            if options["body"] == "shaft" else Oscillator.mass_spring(params["m"], params["k"], params["xi"]))
    kind = options["drive"]
    drive = Drive(kind, Omega=params["Omega"] if kind == "pull" else 0.0, u0=params["u0"],
                  u_amp=params["u_amp"], u_rate=params["u_rate"], v_mean=params["v_mean"],
                  v_amp=params["v_amp"], n_rpm=params["n_rpm"])
    return at_load(contact, params["Fn"]), body, drive


def at_load(contact: fr.Contact, N: float) -> AtLoad:
    """The law of ``contact`` under the load ``N`` (N), as the oscillator calls it."""
    return AtLoad(contact.law, N, contact.report.max_ratio * N, fr.bristle_limit(contact) / 10.0)


#: The kinds of law the LuGre rig does not run, and why (rig.lugre.parameters).
REFUSE = fr.kind_refusals(stick=dict(FRICTION_UNFIT)["karnopp"].split(": ", 1)[-1])


def _speed(params: ParameterSet) -> float:
    """The slip speed scale (m/s) of a run: the drive's sliding or spring-end speed, at least 1 cm/s."""
    lever = params["r"] if "r" in params else 1.0
    return max(abs(params["v_mean"]) + abs(params["v_amp"]), abs(params["Omega"]) * lever, 0.01)


def contact_of(params: ParameterSet, options: Options, friction=None, friction_mode: str = "auto") -> fr.Contact:
    """The friction law of a run (:func:`rig.friction.resolve`), probed at the load Fn and the
    drive's speed; a resolved ``friction`` is returned as it is."""
    if isinstance(friction, fr.Contact):
        return friction
    law, source = fr.chosen_law(NAME, "lugre", params, options, friction)
    return fr.resolve(NAME, law, source, params["Fn"], _speed(params), mode=friction_mode, refuse=REFUSE)


def as_law(friction) -> tuple:
    """``(law, N)``: the law of models.friction_laws and the load a rig's ``friction`` runs at
    (for its probe and its rates): an :class:`AtLoad` as it is; a :class:`models.lugre.LuGre`
    or :class:`models.lugre.StaticStribeck` in absolute forces (the studies' models, which the
    run itself evaluates) as coefficients of its stiction force Fs taken for the load."""
    if isinstance(friction, AtLoad):
        return friction.law, friction.N
    if isinstance(friction, StaticStribeck):
        f, n = friction, friction.Fs
        return Stribeck(f.Fc / n, 1.0, f.vs, f.sigma2 / n, f.v_eps), n
    if isinstance(friction, LuGre):
        f, n = friction, friction.Fs
        return LuGreLaw(f.sigma0, f.sigma1, f.sigma2 / n, f.Fc / n, 1.0, f.vs, n), n
    raise ParameterError(f"friction must be a models.lugre.LuGre, StaticStribeck or AtLoad, got {friction!r}"[:200])


# --- the rig contract (rig.simulate) -----------------------------------------------------
NAME = "lugre"
DEFAULT_DURATION = 20.0
options = run_options

def solver(options: Options) -> str:
    """The Exudyn solver of a run: the option ``solver``."""
    return options["solver"]


def _models(params: ParameterSet, options: Options, models=None, friction=None):
    """``(friction, body, drive)``: the given ``models``, else those of the set (:func:`model_of`)."""
    return model_of(params, options, friction) if models is None else models


def _contact(params, options, models, friction, friction_mode) -> fr.Contact:
    """The run's contact: of the law the set and options name (or ``friction``), or of the
    ``models`` given (their law at its load, probed there)."""
    if isinstance(friction, fr.Contact):
        return friction
    if models is None:
        return contact_of(params, options, friction, friction_mode)
    law, N = as_law(models[0])
    drive, body = models[2], models[1]
    speed = max(abs(drive.v_mean) + abs(drive.v_amp), abs(drive.Omega) * body.lever, 0.01)
    return fr.resolve(NAME, law, "models", N, speed, mode=friction_mode, refuse=REFUSE)


def prepare(params: ParameterSet, options: Options, duration: float, models=None, z0: float = 0.0,
            friction=None, friction_mode: str = "auto") -> tuple:
    """The rig's own checks and its step for a fixed-step solver: ``h`` at most the sample period
    and dividing it (the sensor grid is exact only then); RK44 at the default ``h`` (which is set
    for the implicit solver) starts from the sample period, so that the step check picks the
    largest step that passes. The friction law is resolved once (fits, probed)."""
    contact = _contact(params, options, models, friction, friction_mode)
    models = _models(params, options, models, contact)
    n_states(models[0], models[2])          # the drive takes the law
    check_value("z0", z0, unit="m")
    extra = {"models": models, "z0": z0, "friction": contact, "friction_mode": friction_mode}
    own = contact.source in ("option", "models") and "friction" in options and options["friction"] in (
        "lugre", "dahl", "stribeck")
    notes = [] if own else [f"friction law {contact.law.name!r} ({contact.law.kind}, "
                            f"{'compiled' if contact.compiled else 'python callback'})"]
    if options["solver"] == "DOPRI5":
        return params, notes, extra
    period = 1.0 / params["sample_rate"]
    source = params.parameter("h").source
    user_set = source != RUN_SET.parameter("h").source
    h = params["h"] if user_set or options["solver"] != "RK44" else period
    h_run = period / math.ceil(period / min(h, period) - 1e-9)
    if user_set and not math.isclose(h_run, params["h"]):
        notes.append(f"h = {params['h']:g} s set to {h_run:g} s: the fixed step divides the sample period "
                     f"1/sample_rate = {period:g} s")
    return params.updated(h=h_run, source=source), notes, extra


def stiff_rates(params: ParameterSet, options: Options, models=None, friction=None, **_) -> dict[str, float]:
    """The fastest rate (1/s) of each stiff part (:func:`model_rates`), the bristles taken at
    the drive's sliding speed."""
    friction, body, drive = _models(params, options, models, friction)
    v_scale = max(abs(drive.v_mean) + abs(drive.v_amp), abs(drive.Omega) * body.lever, 0.01)
    return model_rates(friction, body, drive, v_scale)


def model_rates(friction, body: Oscillator, drive: Drive, v_scale: float) -> dict[str, float]:
    """The fastest rate (1/s) of each stiff part, keyed by the parameter that sets it, for the
    RK44 step check (:func:`rig.engine.choose_step`): the law's own rates (its ``stiff_rates``
    at its load and the sliding speed ``v_scale``, m/s, on the equivalent mass I / r^2 at the
    contact; none with an imposed velocity but the bristles' relaxation), the body's spring
    sqrt(k / I) and damping c / I."""
    law, N = as_law(friction)
    I, r2 = body.inertia, body.lever ** 2
    velocity = drive.kind == "velocity"
    rates = dict(law.stiff_rates(N, max(v_scale, 1e-6), None if velocity else I / r2))
    if not velocity:
        rates["k"] = math.sqrt(body.stiffness / I)
        rates["c"] = body.damping / I
    return rates


#: Where Exudyn's implicit GeneralizedAlpha step stops converging on the LuGre system, measured
#: on pull tests of the mass rig at h = 2e-4 s (docs/lugre.md): the velocity change the friction
#: force Fs gives the body in one step, over vs, ran at 0.054, 0.22 and 0.3 (the Canudas 1995
#: pull test, to 2e-5 m of its reference) and failed at 0.27, 0.36, 0.54: no sharp limit below 1,
#: and every run tried at 1.1 and above failed, so the refusal is at 1 (between, a failing run
#: stops with Exudyn's words, exit 3); the bristles' rate x h ran at 1.2e6 (sigma0 = 1e10 N/m)
#: and failed at 1.2e7 and 1.2e8 (sigma0 = 1e11, 1e12).
IMPLICIT_VELOCITY_STEP = 1.0
IMPLICIT_RATE_STEP = 1e6


def implicit_limits(params: ParameterSet, options: Options, models=None, friction=None, **_) -> dict:
    """The implicit step's limits (:data:`IMPLICIT_VELOCITY_STEP`, :data:`IMPLICIT_RATE_STEP`)
    as ``{parameter: (value, limit, what)}`` (:func:`rig.simulate.check_work`), for a law with
    bristles (a static law has neither)."""
    fm, body, drive = _models(params, options, models, friction)
    law, N = as_law(fm)
    h, out = params["h"], {}
    if not law.has_state:
        return out
    rates = stiff_rates(params, options, models, friction)
    if "sigma0" in rates:
        out["sigma0"] = (rates["sigma0"] * h, IMPLICIT_RATE_STEP, "the bristles' fastest rate x h")
    vs, Fs, Fc = (getattr(law, k, None) for k in ("vs", "Fs", "Fc"))
    if drive.kind != "velocity" and vs is not None and vs < math.inf and Fs is not None and Fs != Fc:
        inertia = ("j" if body.torsional else "m") if "m" in params else "inertia"   # the models' own names
        dv = Fs * N * body.lever ** 2 / body.inertia * h
        out[inertia] = (dv / vs, IMPLICIT_VELOCITY_STEP,
                        "the velocity change that Fs gives the body in one step, over vs,")
    return out


#: What sets each rate of :func:`model_rates`, for the step check's message.
PARTS = {"v_eps": "static law's sign regularization (its slope at v = 0 on the inertia m or j)",
         "sigma0": "bristles (sigma0 on the inertia m or j, relaxing at |v| / g(v))",
         "sigma1": "bristle damping (sigma1 + sigma2 on the inertia m or j)",
         "alpha": "creep branch of eq. (9) on the inertia m or j", "table": "tabulated law's steepest slope",
         "k": "body's spring (k or k_s on the inertia m or j)",
         "c": "body's damping (xi or c_s on the inertia m or j)"}


def build(params: ParameterSet, options: Options | None = None, models=None, z0: float = 0.0, friction=None,
          friction_mode: str = "auto") -> Model:
    """The Exudyn system: one NodeGenericODE1 [q, q', z] and one ObjectGenericODE1 whose
    right-hand side (:func:`models.lugre_oscillator.rhs`) is recorded once on the symbolic
    engine and kept alive with ``mbs`` (:func:`rig.engine.install_symbolic_generic_ode1_rhs`),
    or, a law that does not record, a Python callback. ``models``: ``(friction, body, drive)``
    instead of those of the set; ``z0``: the initial bristle deflection (m); ``friction``: a law
    of one's own (:func:`contact_of`)."""
    import exudyn as exu
    import exudyn.itemInterface as eii

    from rig.engine import new_system

    options = run_options() if options is None else options
    contact = _contact(params, options, models, friction, friction_mode)
    friction, body, drive = _models(params, options, models, contact)
    n = n_states(friction, drive)
    sc, mbs = new_system()
    node = mbs.AddNode(eii.NodeGenericODE1(referenceCoordinates=[0.0] * n,
                                           initialCoordinates=initial_state(friction, drive, z0),
                                           numberOfODE1Coordinates=n))
    obj = mbs.AddObject(eii.ObjectGenericODE1(nodeNumbers=[node]))
    contact.install(mbs, obj, lambda xp: (lambda t, q: rhs(t, q, friction, body, drive, xp)), n, ode=1)
    sensor = mbs.AddSensor(eii.SensorNode(nodeNumber=node, storeInternal=True,
                                          outputVariableType=exu.OutputVariableType.Coordinates))
    mbs.Assemble()
    name = options["solver"]
    fixed = name != "DOPRI5"
    context = {"body": "shaft" if body.torsional else "mass", "drive": drive.kind, "solver": f"Exudyn {name}",
               "solver_info": {"solver": name, "step_s": params["h"] if fixed else None,
                               "rtol": None if fixed else params["rtol"]}}
    if drive.kind != "velocity":
        context["coordinate"] = coordinate_names(body)[0]
    context["friction"] = contact.record()
    if friction.has_state and math.isfinite(friction.z_bound()):
        context["z_bound_m"] = friction.z_bound()
    ran = options if contact.source in ("option", "models") else options.updated(friction=USER)
    return Model(sc, mbs, params, ran, {"state": sensor}, {"state": node},
                 dict(friction=friction, body=body, drive=drive, z0=z0, contact=contact), context,
                 [lambda stats: contact.note(stats.wall_s)])


def bristle_bound(friction, z0: float = 0.0) -> float | None:
    """Largest |z| (m) a sound run can reach: the LuGre z equation keeps |z| within
    max(|z0|, Fs / sigma0); beyond 10 times that the integration has gone wrong (None for a
    static law, which has no z)."""
    if not friction.has_state:
        return None
    return 10.0 * max(abs(z0), friction.z_bound())


def travel_bound(friction, body: Oscillator, drive: Drive, duration: float) -> float:
    """Largest |q| (m or rad) a sound run can reach: 10 times the drive's travel over the run
    (the dragged spring end, the surface), plus 10 times a free body's travel under the largest
    load (friction and applied load: what a body without a spring covers), plus 100 times that
    load over the spring."""
    load = abs(friction.Fs) * body.lever + abs(drive.u0) + abs(drive.u_amp) + abs(drive.u_rate) * duration
    travel = (abs(drive.Omega) + (abs(drive.v_mean) + abs(drive.v_amp)) / body.lever) * duration
    free = load * duration ** 2 / (2.0 * body.inertia)
    spring = 100.0 * load / body.stiffness if body.stiffness > 0 else 0.0
    return 10.0 * (travel + free) + spring


def bounds(model: Model, duration: float) -> list[Bound]:
    """The bristle deflection within :func:`bristle_bound`; the body's coordinate within
    :func:`travel_bound` (from the set-up)."""
    import exudyn as exu

    friction, body, drive = (model.handles[k] for k in ("friction", "body", "drive"))
    state = lambda: np.atleast_1d(model.mbs.GetNodeOutput(model.nodes["state"], exu.OutputVariableType.Coordinates))  # noqa: E731
    out = []
    z_bound = bristle_bound(friction, model.handles["z0"])
    if z_bound is not None:
        out.append(Bound("bristle deflection z", "m", z_bound, lambda: state()[-1],
                         ("sigma0", "sigma1", "Fs", "Fc", "vs", "m", "j", "k", "k_s", "h"),
                         "10 Fs / sigma0"))
    if drive.kind != "velocity":
        out.append(Bound(f"body's {coordinate_names(body)[0][:-2]}", "rad" if body.torsional else "m",
                         travel_bound(friction, body, drive, duration), lambda: state()[0],
                         ("Omega", "u0", "u_amp", "u_rate", "v_mean", "v_amp", "m", "j", "k", "k_s", "xi", "c_s"),
                         "10 x the drive's travel and the free body's, 100 x the largest force over the spring"))
    return out


def signals(model: Model, t, data: dict) -> dict:
    """The named signals of :func:`models.lugre_oscillator.signals` from the sampled state."""
    friction, body, drive = (model.handles[k] for k in ("friction", "body", "drive"))
    return lugre_signals(t, data["state"].T, friction, body, drive)


def title(model: Model, duration: float) -> str:
    """One line: body, drive, solver."""
    c = model.context
    return f"LuGre rig: {c['body']}, drive {c['drive']}, {c['solver']}"


def simulate(params: ParameterSet, options: Options | None = None, duration: float = DEFAULT_DURATION,
             stream=None, progress=None, friction=None, friction_mode: str = "auto") -> Run:
    """One run of the rig (:func:`rig.simulate.simulate`): ``params``
    (:data:`rig.lugre.parameters.RUN_SET`; ``sample_rate`` the output rate, ``h`` the step of
    the fixed-step solvers), ``options`` (:data:`OPTIONS`), ``duration`` in s; ``stream``: a
    viewer's live hook (:class:`rig.viewer.LiveStream`); ``progress(fraction)`` is called as
    the solve advances (not inside an implicit solve); ``friction``: a law of one's own in place
    of the option's (a function ``(v_rel, N, xp) -> F``, a state class, a law object,
    ``"FILE.py:NAME"``, ``"FILE.csv"``, a ``rig fit`` result: :mod:`rig.friction`), run at the
    load Fn; ``friction_mode``: ``auto``, ``compiled`` or ``callback``. Returns a
    :class:`rig.run.Run` (``rig="lugre"``)."""
    return skeleton.simulate(sys.modules[__name__], params, options, duration, progress=progress, stream=stream,
                             friction=friction, friction_mode=friction_mode)


def simulate_model(friction, body: Oscillator, drive: Drive, duration: float,
                   dt_out: float = 1e-3, solver: str = "GeneralizedAlpha", h: float | None = None,
                   rtol: float = 1e-7, z0: float = 0.0, params: ParameterSet | None = None,
                   options: Options | None = None, stream=None, progress=None) -> Run:
    """Run the Exudyn rig on the models themselves; histories on ``0, dt_out, ..., duration``
    (:func:`simulate` with ``models=(friction, body, drive)``).

    Parameters
    ----------
    friction : LuGre or StaticStribeck
    body : Oscillator
    drive : Drive
    duration : float, s
    dt_out : float, s
        Output period (the run's ``sample_rate`` is its inverse).
    solver : {"GeneralizedAlpha", "DOPRI5", "RK44"}
        Implicit GeneralizedAlpha (trapezoidal rule on ODE1 coordinates; default: measured
        fastest at the accuracy needed, see docs/findings_lugre.md) with step ``h``
        (default ``min(dt_out, 2e-4 s)``); adaptive DOPRI5 (steps at most ``dt_out``); or
        RK44 with fixed step ``h`` (default: the largest that divides ``dt_out`` and keeps every
        stiff part of :func:`model_rates` inside RK4's stability region, ``rig.engine.choose_step``
        -- the LuGre z equation relaxes at |v|/g(v), up to 1e5 1/s); an RK44 step ``h`` given too
        coarse is refused with the step needed. A fixed-step run whose bristle deflection leaves
        :func:`bristle_bound` stops with :class:`rig.run.RunDiverged`.
    rtol : float
        Relative tolerance of DOPRI5 (absolute: rtol * 1e-3).
    z0 : float, m
        Initial bristle deflection.
    params, options : optional
        What the run records as its parameters and options (default: the models' own values).
    stream, progress : optional
        As :func:`simulate` (the implicit solver runs in one chunk: it reports at its end only).
    """
    if solver not in SOLVERS:
        raise ParameterError(f"solver {solver!r} is not one of: {', '.join(SOLVERS)}")
    check_duration(duration)
    dt_out = check_value("dt_out", dt_out, 0.0, low_open=True, unit="s")
    rtol = check_value("rtol", rtol, 0.0, 1.0, low_open=True, high_open=True)
    if h is not None:
        h = check_value("h", h, 0.0, low_open=True, unit="s")
    ps = params if params is not None else model_parameters(friction, body, drive)
    ps = with_controls(ps, 1.0 / dt_out, h, rtol)
    opts = options or _model_options(friction, body, drive, OPTIONS[2], solver)
    return skeleton.simulate(sys.modules[__name__], ps, opts, duration, progress=progress, stream=stream,
                             models=(friction, body, drive), z0=z0)


def with_controls(ps: ParameterSet, sample_rate: float, h: float | None, rtol: float) -> ParameterSet:
    """``ps`` with the solver's controls: ``sample_rate`` (Hz), ``h`` (s; None: the default step)
    and ``rtol``; those it lacks are added with the defaults of :data:`RUN_SET`."""
    controls = [RUN_SET.parameter(k) for k in ("sample_rate", "h", "rtol")]
    ps = ParameterSet(ps.name, [ps.parameter(k) for k in ps] + [c for c in controls if c.name not in ps], ps.note)
    ps = ps.updated(sample_rate=sample_rate, rtol=rtol, source="given")
    return ps if h is None else ps.updated(h=h, source="given")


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
    body_name = "shaft" if body.torsional else "mass"
    context = {"body": body_name, "drive": drive.kind, "solver": f"scipy {method}",
               "solver_info": {"nfev": info["nfev"]}}
    if drive.kind != "velocity":
        context["coordinate"] = coordinate_names(body)[0]
    return Run(NAME, t, lugre_signals(t, y, friction, body, drive), model_parameters(friction, body, drive), opts,
               SolveStats(info["wall_s"], 0, duration), f"LuGre rig: {body_name}, drive {drive.kind}, scipy {method}",
               context=context)


def _model_options(friction, body, drive, solver: Option, value: str) -> Options:
    if isinstance(friction, AtLoad):
        law = friction.name if friction.name in OPTIONS[3].choices else USER
    else:
        law = "lugre" if friction.has_state else "stribeck"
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
    if isinstance(friction, AtLoad):    # a law's own values (per N of load) and the load
        own = friction.law.parameters()
        entries = [own.parameter(k) for k in own if k != "Fn"]
        entries.append(Parameter("Fn", friction.N, "N", "given (AtLoad)", description="normal load of the law"))
    for obj in (body, drive) if isinstance(friction, AtLoad) else (friction, body, drive):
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
