"""``friction-laws``: three friction laws side by side on each rig.

* the lab stand, Table 2 case 3 (the block, forcing off, 7.2 deg/s): eq. (9) of paper 001,
  the Stribeck curve fitted to it, LuGre on that curve (models/lab_stand_friction.py);
* the stern bearing at its critical-curve point: the amplitude set (F = 15 N, k_nl = 5) at the
  critical mu of the paper's linear analysis (Coulomb friction), released from the perturbed
  equilibrium: the switch model (Coulomb), the NBR Stribeck curve scaled to read that mu at the
  belt's speed, LuGre on that curve (models/bearing_friction.py);
* the LuGre rig's pull test (a 1 kg mass on a 2 N/m spring dragged at 0.1 m/s): LuGre (paper
  002, NBR), its static Stribeck curve, Dahl.

Each law is probed and run on the rig as it is (``rig run case3 --set friction=lugre`` is one
of these runs); the figures measured on each run go into one table, and one figure shows each
rig's motion and its friction force against the slip, law by law.
"""
from __future__ import annotations

from models.bearing_friction import matched_nbr
from models.parameters import Parameter, ParameterSet
from rig.lugre.experiments import TITLES
from rig.study import RunRequest, StudyResult, check_duration

NAME = "friction-laws"
TITLE = TITLES[NAME]
#: The laws of each rig, the rig's own first.
LAWS = {"lab-stand": ("eq9", "stribeck", "lugre"), "stern-bearing": ("switch", "stribeck", "lugre"),
        "lugre": ("lugre", "stribeck", "dahl")}
#: What is plotted of each rig: its coordinate (signal, label) and its slip velocity.
SHOWN = {"lab-stand": ("block_x_m", "block x (mm)", "v_rel_m_s"), "stern-bearing": ("x_m", "slider x (mm)", None),
         "lugre": ("x_m", "mass x (mm)", "sliding_velocity_m_s")}
COLORS = ((31, 119, 180), (214, 39, 40), (44, 160, 44))
QUICK = {"case3_s": 0.5, "bearing_s": 10.0, "pull_s": 3.0}


def parameters() -> ParameterSet:
    """The study's durations (s); each rig runs its own defaults otherwise."""
    def d(name, value, what, high):
        return Parameter(name, value, "s", f"chosen: {what}", 0.0, high, low_open=True,
                         description=f"simulated time of the {what.split(':')[0]}")
    return ParameterSet("friction-laws", [
        d("case3_s", 10.0, "case 3 runs: its Table 2 duration", 60.0),
        d("bearing_s", 200.0, "stern-bearing runs: long enough to tell growth from decay at the critical mu", 3600.0),
        d("pull_s", 20.0, "pull tests: lugre-run's duration", 600.0)],
        "Each rig runs its own defaults; the laws' parameters are the rigs' (rig show case3, shaft-run, lugre-run).")


def _case3(law: str, duration: float):
    from rig.lab_stand.cases import CASES
    case = CASES[3]
    run = case.measured_run(RunRequest(case.parameters(), case.options().updated(friction=law), duration,
                                       progress=lambda f, m: None))
    m = run.measured
    return run, {"stick_slip_hz": m["block_dominant_hz"], "mean_stick_s": m["mean_stick_s"],
                 "block_amplitude_mm": m["block_mean_cycle_amplitude_mm"], "step_s": run.params["h"]}


def critical_point() -> tuple[ParameterSet, float]:
    """The stern bearing's amplitude set at the critical mu of the linear analysis, with the
    Stribeck and LuGre levels scaled to read it at the belt's speed; and that mu."""
    from models import stern_bearing as sb
    from rig.stern_bearing.study_sets import run_parameters
    p = run_parameters()
    mu = round(sb.critical_mu(p), 4)
    return p.updated(mu=mu, **matched_nbr(mu, p["v_b"]), source="friction-laws: the critical mu of the linear "
                     "analysis, the NBR curve scaled to it"), mu


def _bearing(law: str, duration: float):
    from rig.signals import envelope_slope
    from rig.stern_bearing import rig as bearing
    from rig.stern_bearing.measures import regime, steady_amplitudes
    p, _ = critical_point()
    run = bearing.simulate(p, bearing.default_options().updated(friction=law), duration, release=(p["dx0"], 0.0))
    amp = steady_amplitudes(run, 0.8 * duration)
    return run, {"amplitude_x_mm": 1e3 * amp["x"], "growth_ratio": amp["x"] / p["dx0"],
                 "envelope_slope_1_s": envelope_slope(run.time_s, run["x_m"], duration),
                 "stick_fraction": amp["stick_fraction"], "regime": regime(amp), "step_s": run.params["h"]}


def _pull(law: str, duration: float):
    from rig.lugre import rig as lugre
    from rig.lugre.measures import cycle_stats
    p = lugre.parameters()
    run = lugre.simulate(p, lugre.run_options(friction=law), duration)
    stats = cycle_stats(run, p["Omega"], 0.5 * duration)
    return run, {"stick_slip_period_s": stats["stick_slip_period_s"], "stick_fraction": stats["stick_fraction"],
                 "peak_friction_N": stats["peak_friction_N"], "min_friction_N": stats["min_friction_N"],
                 "step_s": run.params["h"]}


RUNS = {"lab-stand": (_case3, "case3_s"), "stern-bearing": (_bearing, "bearing_s"), "lugre": (_pull, "pull_s")}


def study(req: RunRequest) -> StudyResult:
    """Every rig under its three laws (:data:`LAWS`): the runs' figures, one table, one figure."""
    p = req.params
    if req.quick:
        mine = p.differences(parameters())
        p = p.updated({k: v for k, v in QUICK.items() if k not in mine}, source="--quick: a smoke run")
    for k in QUICK:
        check_duration(p[k], k)
    measured: dict = {"critical_mu": critical_point()[1]}
    runs, rows, n = {}, [], sum(len(v) for v in LAWS.values())
    for rig, laws in LAWS.items():
        simulate, key = RUNS[rig]
        measured[rig] = {}
        for law in laws:
            req.progress(len(rows) / n, f"friction-laws: {rig}, {law}")
            run, figures = simulate(law, p[key])
            runs[(rig, law)] = run
            measured[rig][law] = {**figures, "evaluation": run.context["friction"]["evaluation"],
                                  "solve_wall_s": run.stats.wall_s}
            rows += [{"rig": rig, "law": law, "figure": k, "value": float(v)} for k, v in figures.items()
                     if isinstance(v, (int, float))]
    req.progress(1.0, "friction-laws: done")
    table = {c: [r[c] for r in rows] for c in ("rig", "law", "figure", "value")}
    return StudyResult(NAME, TITLE, p, req.options, measured, tables={"figures": table},
                       figures={"friction_laws": lambda: figure(runs)}, record=lambda rec: record(runs, rec),
                       blueprint=blueprint,
                       notes=[f"stern bearing at the critical mu = {measured['critical_mu']:g} of the linear analysis "
                              "(F = 15 N, k_nl = 5); the laws' parameters are each rig's (rig show)"])


#: The end of each rig's runs the figure shows (s): a few cycles.
SHOWN_S = {"lab-stand": 2.0, "stern-bearing": 8.0, "lugre": 10.0}


def _window(run, rig: str):
    """The part of a run the figure shows (:data:`SHOWN_S`)."""
    return run.window(max(0.0, run.time_s[-1] - SHOWN_S[rig]))


def _slip(run, rig: str):
    signal = SHOWN[rig][2]
    return run[signal] if signal else run["vx_m_s"] - run.params["v_b"]


def figure(runs: dict):
    """Per rig (a row): its coordinate over the end of the runs, and the friction force F (with
    the sign of the slip, as the laws give it) against the slip velocity, one colour per law."""
    from rig.figures import new_figure
    fig, axes = new_figure(3, 2, width=11, height=9.5)
    for row, (rig, laws) in enumerate(LAWS.items()):
        name, label, _ = SHOWN[rig]
        for law, color in zip(laws, COLORS):
            w = _window(runs[(rig, law)], rig)
            rgb = tuple(c / 255 for c in color)
            axes[row, 0].plot(w.time_s, 1e3 * w[name], lw=0.8, color=rgb, label=law)
            axes[row, 1].plot(_slip(w, rig), w["friction_force_N"] * (-1 if rig == "stern-bearing" else 1), ".",
                              ms=1.2, color=rgb, label=law)
        axes[row, 0].set_ylabel(label)
        axes[row, 1].set_ylabel("friction force F (N)")
        axes[row, 0].set_title(rig, loc="left", fontsize=9)
        axes[row, 0].legend(fontsize=7, loc="upper right")
        axes[row, 0].set_xlabel("time (s)")
        axes[row, 1].set_xlabel("slip velocity v, body minus surface (m/s); F has the sign of v")
        for ax in axes[row]:
            ax.grid(alpha=0.3)
    fig.suptitle(TITLE, fontsize=9)
    fig.tight_layout()
    return fig


def record(runs: dict, rec) -> None:
    """Each rig's coordinate and friction force, law by law, in a Rerun recording."""
    from rig import recording
    for rig, laws in LAWS.items():
        name = SHOWN[rig][0]
        for signal, entity in ((name, "coordinate"), ("friction_force_N", "friction")):
            for law, color in zip(laws, COLORS):
                run = runs[(rig, law)]
                recording.log_series(rec, f"/{rig}/{entity}/{law}", run.time_s, run[signal], law, [color])


def blueprint():
    """One time-series view per rig and quantity."""
    import rerun.blueprint as rrb

    from rig import recording
    rows = [rrb.Horizontal(recording.series_view(f"/{rig}/coordinate", f"{rig}: {SHOWN[rig][1]}"),
                           recording.series_view(f"/{rig}/friction", f"{rig}: friction (N)")) for rig in LAWS]
    return rrb.Blueprint(rrb.Vertical(*rows))

