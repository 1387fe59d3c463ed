"""The two readings of the paper's reduced equations, solved by the reference, beside the rig.

``reference-readings``: Table 2 case 3's set-up (exciter off, constant belt) solved with scipy in
the project's reading of eqs. (7)-(8) and in the equations as printed
(``models.lab_stand.READING``), and by the Exudyn rig on the rigid frame; each measured as a
case is (stick-slip fundamental, mean cycle amplitude, stick fraction), with the static
pendulum and the mean normal force. The rig runs with the experiment's options (default: the
rigid frame of eq. 7, noise off). Returns a :class:`rig.study.StudyResult`.
"""
from __future__ import annotations

import numpy as np

from models import lab_stand as ls
from models.drive_programs import belt_speed_from_pulley
from models.parameters import ParameterError
from rig import signals as an
from rig.lab_stand.cases import CASES, MIN_SAMPLE_RATE, MIN_SAMPLE_RATE_WHY
from rig.lab_stand.measures import settle_time, stick_threshold
from rig.study import Experiment, RunRequest, StudyResult, check_duration

QUICK_DURATION_S = 3.0
_STATE = {k: i for i, k in enumerate(ls.STATE)}


def _figures(t, x1, v_rel, p) -> dict:
    """The figures of merit of a block trace (as ``rig.lab_stand.measures.measure`` takes them)."""
    keep = t >= settle_time(t[-1])
    tk, xk = t[keep], x1[keep]
    amp = an.amplitude_range(tk, xk, f_min=0.5, f_max=50.0)
    sticks = an.stick_phases(tk, v_rel[keep], stick_threshold(p), min_duration_s=2e-3)
    return {"block_dominant_hz": an.dominant_frequency(tk, xk, 0.5, 50.0),
            "block_mean_cycle_amplitude_mm": 1e3 * amp.mean_cycle_amplitude,
            "stick_fraction": sticks.stick_fraction}


def _normal_force(p, s, reading: str) -> np.ndarray:
    """The normal force (N) along a reference solution ``s`` (rows in ``models.lab_stand.STATE``)."""
    if reading == "project":
        return ls.BaseContact.of(p).normal_force(s[:, _STATE["y_b"]], s[:, _STATE["y_b_t"]])
    l = ls.angle_bar_inertia(p["a"], p["b"], p["m_a"]).l
    x1, y1, y1t = s[:, _STATE["x1"]], s[:, _STATE["y1"]], s[:, _STATE["y1_t"]]
    lam = np.array([ls.lambda_r(y, l, p["r"]) for y in y1])
    f_uy = ls.Motors.of(p).imbalance_force(s[:, _STATE["th_u"]], s[:, _STATE["w_u"]])[1]
    return ((p["m"] + p["m_s"]) * p["g"] + p["m_a"] * p["g"] * lam - p["k3"] * (y1 + x1 ** 2 / (2 * p["r"]))
            - p["c2"] * y1t + f_uy)                                   # eq. (8) as printed


def _sensitivity(p, options, duration: float, v_b: float, proj: dict, rig: dict) -> dict:
    """How much the figures move (% of each) when only the numerics change: the project
    reference from a start one ulp away, at a tighter tolerance, and the rig at half its step.
    A difference between readings below these is not resolved by the figures."""
    from rig.lab_stand.rig import simulate
    s0 = ls.static_state(p, options)
    nudged = np.where(s0 != 0.0, np.nextafter(s0, np.inf), s0)
    runs = {"project_start_one_ulp": ls.solve_reference(p, options, duration, state0=nudged),
            "project_tight_tolerance": ls.solve_reference(p, options, duration, state0=s0, rtol=1e-10,
                                                          atol=1e-12, method="DOP853")}
    out = {}
    for name, (t, s) in runs.items():
        f = _figures(t, s[:, _STATE["x1"]], s[:, _STATE["x1_t"]] - v_b, p)
        out[name] = {k: 100.0 * (f[k] - proj[k]) / proj[k] for k in f}
    half = simulate(p.updated(h=p["h"] / 2), options, duration)
    f = _figures(half.time_s, half["block_x_m"], half["v_rel_m_s"], p)
    out["rig_half_step"] = {k: 100.0 * (f[k] - rig[k]) / rig[k] for k in f}
    return out


def reference_readings_study(req: RunRequest) -> StudyResult:
    """The ``reference-readings`` experiment."""
    from rig.lab_stand.rig import simulate
    p, options = req.params, req.options
    if options["friction"] != "eq9":
        raise ParameterError(f"reference-readings compares the rig with the reduced equations of eq. (9): option "
                             f"'friction' must be 'eq9', got {options['friction']!r}")
    duration = req.duration_or(CASES[3].default_duration, QUICK_DURATION_S)
    check_duration(duration)
    v_b = belt_speed_from_pulley(ls.pulley_speed_deg_s(p), p["r_bp"])
    out, traces = {}, {}
    for i, reading in enumerate(ls.READING.choices):
        req.progress(i / 3, f"readings: the reference, {reading}")
        t, s = ls.solve_reference(p, options, duration, reading=reading)
        x1 = s[:, _STATE["x1"]]
        out[reading] = {**_figures(t, x1, s[:, _STATE["x1_t"]] - v_b, p),
                        "static_y1_mm": 1e3 * float(s[0, _STATE["y1"]]),
                        "mean_normal_force_N": float(np.mean(_normal_force(p, s, reading)[t >= settle_time(t[-1])]))}
        traces[reading] = (t, x1)
    req.progress(2 / 3, "readings: the rig (rigid frame)")
    rig_run = simulate(p, options, duration)
    settled = rig_run.time_s >= settle_time(duration)
    out["rig"] = {**_figures(rig_run.time_s, rig_run["block_x_m"], rig_run["v_rel_m_s"], p),
                  "static_y1_mm": 1e3 * float(rig_run["pendulum_y1_m"][0]),
                  "mean_normal_force_N": float(np.mean(rig_run["normal_force_N"][settled]))}
    traces["rig"] = (rig_run.time_s, rig_run["block_x_m"])
    proj, lit = out["project"], out["literal"]
    req.progress(0.8, "readings: how much the figures move with round-off, tolerance and step")
    measured_spread = _sensitivity(p, options, duration, v_b, proj, out["rig"])
    measured = {
        "setup": {"case": 3, "duration_s": duration, "analysed_from_s": settle_time(duration),
                  "readings": {c: d for c, d in zip(ls.READING.choices, ls.READING.description.split("; "))}},
        **out,
        "literal_vs_project_percent": {k: 100.0 * (lit[k] - proj[k]) / proj[k]
                                       for k in ("block_dominant_hz", "block_mean_cycle_amplitude_mm")},
        "rig_vs_project_percent": {k: 100.0 * (out["rig"][k] - proj[k]) / proj[k]
                                   for k in ("block_dominant_hz", "block_mean_cycle_amplitude_mm")},
        "paper": {"block_dominant_hz": "near 4 Hz (Figs. 7, 9)", "block_mean_cycle_amplitude_mm": "1.223 (Fig. 5)"},
        "sensitivity_percent": measured_spread,
    }
    req.progress(1.0, "readings: done")
    table = {"source": list(out), **{k: [out[r][k] for r in out] for k in proj}}
    return StudyResult("reference-readings", EXPERIMENT.title, p, options, measured, tables={"readings": table},
                       figures={"readings": lambda: plot(traces, measured)},
                       record=lambda rec: _record(traces, measured, rec))


def plot(traces: dict, m: dict):
    """The block's x1 over the last seconds, for each reading and the rig."""
    from rig.figures import new_figure

    fig, axs = new_figure(1, 1, width=9, height=3.8)
    fig.set_layout_engine("constrained")
    ax = axs[0, 0]
    for name, (t, x) in traces.items():
        k = t >= t[-1] - min(3.0, t[-1] / 2)
        ax.plot(t[k], 1e3 * x[k], lw=0.9, label=f"{name}: {m[name]['block_dominant_hz']:.2f} Hz, "
                                                 f"{m[name]['block_mean_cycle_amplitude_mm']:.3f} mm")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("block x1 (mm)")
    ax.set_title("case 3 set-up: the reduced equations in the project's reading and as printed, and the rig",
                 fontsize=10)
    ax.legend(fontsize=8)
    return fig


def _record(traces: dict, m: dict, rec) -> None:
    from rig import recording as rec_
    for name, (t, x) in traces.items():
        rec_.log_series(rec, f"/x1/{name}", t, 1e3 * x[:, None], [f"x1 (mm), {name}"])
    rows = "\n".join(f"| {n} | {m[n]['block_dominant_hz']:.3f} | {m[n]['block_mean_cycle_amplitude_mm']:.3f} | "
                     f"{m[n]['static_y1_mm']:.2f} | {m[n]['mean_normal_force_N']:.3f} |" for n in traces)
    rec_.log_markdown(rec, "/readings", "# reference-readings\n\n| source | stick-slip Hz | mean cycle amplitude mm | "
                      f"static y1 mm | mean N (N) |\n| --- | --- | --- | --- | --- |\n{rows}")


EXPERIMENT = Experiment(
    "reference-readings", "The reduced equations (7)-(8) in the project's reading and as printed, and the rig "
    "(case 3 set-up)", "lab-stand", reference_readings_study, CASES[3].parameters, ls.lab_stand_options,
    default_duration=CASES[3].default_duration, wall_s=15.0,
    min_sample_rate=MIN_SAMPLE_RATE, min_sample_rate_why=MIN_SAMPLE_RATE_WHY)
