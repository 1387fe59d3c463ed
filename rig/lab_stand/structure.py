"""The structure-borne path of the lab stand (docs/lab_stand_frame.md), as two studies.

* ``frame-mode-sweep``: Table 2 case 2 (pendulum laser, exciter on) and case 1 (exciter off,
  the control) on frames whose mount mode runs over a band around the exciter's 200 Hz; each
  point measures the 200 Hz line above its floor in the pendulum's and the block's laser (the
  measure of ``rig.lab_stand.measures``) and the 200 Hz amplitudes of arm, block and frame.
* ``line-100hz``: the mechanisms tried for the weak 100 Hz line of Fig. 8, each a case 2 run
  with one change (a second rotor at a near speed, a stronger imbalance that modulates the
  normal force, a 100 Hz ripple of the exciter's motor torque, a 100 Hz frame mode), measured
  at 100 Hz.

Both return a :class:`rig.study.StudyResult` (a table, a figure, a recording); the sweep runs
on all cores through ``rig.sweep`` and keeps its checkpoint in the request's cache folder.
"""
from __future__ import annotations

import json
import math
from dataclasses import replace
from functools import partial

import numpy as np

from models import lab_stand as ls
from models.parameters import Parameter, ParameterError, ParameterSet
from rig import signals as an
from rig.lab_stand.cases import CASES
from rig.lab_stand.measures import LINE_SAMPLE_RATE, LINE_SAMPLE_RATE_WHY, measure, settle_time
from rig.run import Run, RunFailed
from rig.study import Experiment, RunRequest, StudyResult, check_duration
from rig.sweep import grid, run_sweep
from rig.sweep_store import study_store

TARGET_ON_DB, TARGET_OFF_DB = 15.0, 3.0   # case 2's pendulum laser at least, case 1's at most (issue 8)
QUICK_DURATION_S = 1.5          # s per point of the sweep with --quick
QUICK_MECHANISM_S = 1.0         # s per mechanism with --quick
QUICK_SWEEP = {"mode_min_hz": 200.0, "mode_max_hz": 250.0, "mode_count": 2.0}   # in this process, no pool
#: The version of a stored point (:func:`mode_point`), part of its store's key (rig.sweep_store).
STORE_VERSION = 1


def _case(number: int) -> tuple[ParameterSet, object, dict]:
    case = CASES[number]
    return case.parameters(), case.options(), case.context()


def _measured(run: Run, context: dict) -> dict:
    """The figures of ``run`` for both lasers: the observed (pendulum) and the block's."""
    run.context = context
    arm = measure(run)
    run.context = {**context, "observed": "block"}
    block = measure(run)
    keep = {k: arm[k] for k in arm if k.endswith("_synchronous_amplitude_um")}
    return {"arm_laser_200hz_db": arm["laser_line_200hz_above_floor_db"],
            "arm_clean_200hz_db": arm["clean_line_200hz_above_floor_db"],
            "block_laser_200hz_db": block["laser_line_200hz_above_floor_db"],
            "arm_laser_100hz_db": arm["laser_line_100hz_above_floor_db"],
            "arm_clean_100hz_db": arm["clean_line_100hz_above_floor_db"],
            "block_clean_100hz_db": block["clean_line_100hz_above_floor_db"],
            "block_dominant_hz": arm["block_dominant_hz"], "stick_fraction": arm["stick_fraction"],
            "contact_lost_fraction": arm["contact_lost_fraction"], "rotor_frequency_hz": arm["rotor_frequency_hz"],
            **keep}


# --- frame-mode-sweep ------------------------------------------------------------------------

def sweep_parameters() -> ParameterSet:
    """Case 2's parameters (Table 1, exciter on) on the one-body frame of the what-if (2 kg, no
    post: ``models.lab_stand_frame.one_body_frame``) and the sweep of its mount mode; the
    mount's stiffness and damping are the sweep's (not parameters of the study)."""
    p, _, _ = _case(2)
    p = p.updated({k: v for k, v in ls.one_body_frame().items() if k not in MOUNT},
                  source="frame-mode-sweep: one body carries belt base, drive, pendulum and k1 (no post)")
    return ParameterSet("MachineDrivenChain_FrameModeSweep", [p.parameter(k) for k in p if k not in MOUNT] + [
        Parameter("mode_min_hz", 100.0, "Hz", "chosen: an octave below the exciter's 200 Hz", 10.0, 2000.0,
                  description="lowest mount mode sqrt(k_f / m_f) / 2 pi of the sweep"),
        Parameter("mode_max_hz", 400.0, "Hz", "chosen: an octave above it", 10.0, 2000.0,
                  description="highest mount mode of the sweep"),
        Parameter("mode_count", 13.0, "-", "chosen: 25 Hz steps", 1.0, 1000.0, whole=True,
                  description="mount modes swept (integer), each with the exciter on (case 2) and off (case 1)"),
        Parameter("mode_damping_ratio", ls.FRAME_DAMPING_RATIO, "-", "the default frame's (k_fx's source)",
                  0.0, 1.0, description="damping ratio of the mount at every mode"),
    ], note=p.note)


MOUNT = ("k_fx", "k_fy", "c_fx", "c_fy")   # set by each point's mode and the study's damping ratio


def modes_hz(p) -> np.ndarray:
    """The swept mount modes (Hz)."""
    n = p["mode_count"]
    if n != int(n):
        raise ParameterError(f"parameter 'mode_count' must be a whole number, got {n:g}")
    if not p["mode_min_hz"] <= p["mode_max_hz"]:
        raise ParameterError(f"mode_min_hz = {p['mode_min_hz']:g} Hz must not exceed mode_max_hz = "
                             f"{p['mode_max_hz']:g} Hz")
    return np.round(np.linspace(p["mode_min_hz"], p["mode_max_hz"], int(n)), 6)


def mode_setup(fixed: dict, point: dict) -> tuple[ParameterSet, object, dict]:
    """The parameters, options and context of one point: case 2 (``exciter = on``) or case 1
    on a frame of mass ``m_f`` whose mount (x and y) has the mode ``mode_hz`` and the damping
    ratio of the study."""
    number = 2 if point["exciter"] == "on" else 1
    base, options, context = _case(number)
    k, c = ls.mount(fixed["m_f"], point["mode_hz"], fixed["mode_damping_ratio"])
    names = set(base) - {"omega_un"}
    p = base.updated({n: v for n, v in fixed.items() if n in names}, k_fx=k, k_fy=k, c_fx=c, c_fy=c)
    return p, options, context


def mode_point(fixed: dict, point: dict) -> dict:
    """One point of the sweep (a sweep function, :func:`mode_setup`): :func:`_measured` and the
    solve's wall time."""
    p, options, context = mode_setup(fixed, point)
    from rig.lab_stand.rig import simulate
    run = simulate(p, options, fixed["duration_s"])
    return {**_measured(run, context), "solve_wall_s": run.stats.wall_s}


def run_sweep_study(req: RunRequest) -> StudyResult:
    """The ``frame-mode-sweep`` experiment."""
    p = req.params
    if req.options["frame"] != "compliant":
        raise ParameterError("frame-mode-sweep sweeps the mount of the compliant frame: option 'frame' must be "
                             f"'compliant', got {req.options['frame']!r}")
    if req.options["friction"] != "eq9":
        raise ParameterError("frame-mode-sweep runs cases 1 and 2 with their own law: option 'friction' must be "
                             f"'eq9', got {req.options['friction']!r}")
    if req.quick:
        mine = p.differences(sweep_parameters())
        p = p.updated({k: v for k, v in QUICK_SWEEP.items() if k not in mine},
                      source="--quick: a smoke run of 2 modes near the exciter")
    modes = modes_hz(p)
    duration = req.duration_or(CASES[2].default_duration, QUICK_DURATION_S)
    check_duration(duration)
    fixed = {**p.as_dict(), "duration_s": duration}
    points = grid(mode_hz=[float(f) for f in modes], exciter=["on", "off"])
    from rig.lab_stand import rig as stand
    from rig.simulate import checked_step
    checked_step(stand, *mode_setup(fixed, points[-1])[:2])   # the stiffest mount: a bad step fails before any run
    with study_store(req.cache, "frame-mode-sweep", fixed, STORE_VERSION) as ck:
        req.progress(0.0, f"frame modes: {len(points)} runs of {duration:g} s")
        res = run_sweep(partial(mode_point, fixed), points, ck, workers=1 if req.quick else None,
                        progress=lambda s: req.progress(0.95 * s.fraction, f"frame modes: {s}"), context=fixed)
    failed = [f"{r['mode_hz']:g} Hz, exciter {r['exciter']}: {r['error']}" for r in res.rows() if r["error"]]
    if failed:
        raise RunFailed(f"frame-mode-sweep: {len(failed)} of {len(points)} points failed (the others are kept in "
                        f"the checkpoint {ck}): " + "; ".join(failed[:3]) + ("; ..." if len(failed) > 3 else ""))
    measured = sweep_summary(p, modes, res.rows(), duration)
    req.progress(1.0, "frame modes: done")
    return StudyResult("frame-mode-sweep", SWEEP.title, p, req.options, measured, tables={"sweep": res.to_arrow()},
                       figures={"frame_mode_sweep": lambda: plot_sweep(measured)},
                       record=lambda rec: record_sweep(measured, rec), blueprint=_sweep_blueprint,
                       notes=[f"checkpoint {ck.name} kept in the cache folder" if req.cache else
                              "no cache folder: the points were not kept"])


def sweep_summary(p, modes, rows: list[dict], duration: float) -> dict:
    """Per exciter state, each measured figure over the modes; the targets and where they hold."""
    by = {e: sorted((r for r in rows if r["exciter"] == e), key=lambda r: r["mode_hz"]) for e in ("on", "off")}
    keys = [k for k in by["on"][0] if k not in ("mode_hz", "exciter", "error", "wall_s", "solve_wall_s")]
    out = {e: {k: [r.get(k) for r in by[e]] for k in keys} for e in by}
    on, off = out["on"]["arm_laser_200hz_db"], out["off"]["arm_laser_200hz_db"]
    meets = [float(f) for f, a, b in zip(modes, on, off) if a >= TARGET_ON_DB and b < TARGET_OFF_DB]
    return {"setup": {"m_f_kg": p["m_f"], "damping_ratio": p["mode_damping_ratio"], "duration_s": duration,
                      "analysed_from_s": settle_time(duration), "exciter_hz": p["omega_un"] / (2 * math.pi),
                      "default_mode_hz": ls.FRAME_MODE_HZ, "mount": "the same mode in x and y"},
            "mode_hz": [float(f) for f in modes], "exciter_on": out["on"], "exciter_off": out["off"],
            "target_db": {"exciter_on_at_least": TARGET_ON_DB, "exciter_off_below": TARGET_OFF_DB},
            "modes_meeting_target_hz": meets,
            "strongest_mode_hz": float(modes[int(np.argmax(on))])}


def plot_sweep(m: dict):
    """The 200 Hz line above its floor in the lasers, and the 200 Hz amplitudes, over the mount mode."""
    from rig.figures import new_figure

    fig, axs = new_figure(2, 1, width=8, height=7.5, sharex=True)
    fig.set_layout_engine("constrained")
    f, on, off = m["mode_hz"], m["exciter_on"], m["exciter_off"]
    ax = axs[0, 0]
    ax.plot(f, on["arm_laser_200hz_db"], "o-", color="#1f4e79", label="pendulum laser, exciter on (case 2)")
    ax.plot(f, off["arm_laser_200hz_db"], "s--", color="#7f7f7f", label="pendulum laser, exciter off (case 1)")
    ax.plot(f, on["block_laser_200hz_db"], "^-", color="#d95f02", label="block laser, exciter on (case 4)")
    ax.plot(f, on["arm_clean_200hz_db"], ".:", color="#1f4e79", alpha=0.6, label="pendulum, noise-free, exciter on")
    ax.axhline(m["target_db"]["exciter_on_at_least"], color="#2ca02c", lw=1, ls="--", label="target: >= 15 dB on")
    ax.axhline(m["target_db"]["exciter_off_below"], color="#d62728", lw=1, ls="--", label="target: < 3 dB off")
    ax.set_ylabel("200 Hz line above its floor (dB)")
    st = m["setup"]
    ax.set_title(f"frame of {st['m_f_kg']:g} kg, mount mode swept (x and y), damping ratio "
                 f"{st['damping_ratio']:g}; {st['duration_s']:g} s runs", fontsize=10)
    ax = axs[1, 0]
    for key, label, style in (("arm_x", "pendulum arm (x)", "o-"), ("block_x", "block (x)", "^-"),
                              ("frame_x", "frame (x)", "s-"), ("frame_y", "frame (y)", "d-")):
        ax.semilogy(f, on[f"{key}_synchronous_amplitude_um"], style, label=label)
    ax.set_ylabel("200 Hz amplitude, band-passed (um)")
    ax.set_xlabel("mount mode sqrt(k_f / m_f) / 2 pi (Hz)")
    for ax in axs[:, 0]:
        ax.axvline(st["exciter_hz"], color="k", lw=0.8, ls=":")
        ax.axvline(st["default_mode_hz"], color="#2ca02c", lw=0.8, ls=":")
        ax.legend(fontsize=7, loc="best")
    return fig


def _sweep_blueprint():
    import rerun.blueprint as rrb
    return rrb.Blueprint(rrb.Horizontal(
        rrb.Vertical(rrb.TimeSeriesView(origin="/levels", name="200 Hz line above floor (dB) over the mount mode"),
                     rrb.TimeSeriesView(origin="/amplitudes", name="200 Hz amplitudes (um) over the mount mode")),
        rrb.TextDocumentView(origin="/setup", name="set-up"), column_shares=[3, 1]), collapse_panels=True)


def record_sweep(m: dict, rec) -> None:
    """The sweep's curves over the mount mode (a sequence timeline in Hz) and its set-up."""
    from rig import recording as rec_
    _log_over(rec, "/levels", m["mode_hz"], {
        "pendulum laser, on": m["exciter_on"]["arm_laser_200hz_db"],
        "pendulum laser, off": m["exciter_off"]["arm_laser_200hz_db"],
        "block laser, on": m["exciter_on"]["block_laser_200hz_db"]})
    _log_over(rec, "/amplitudes", m["mode_hz"], {k: m["exciter_on"][f"{k}_synchronous_amplitude_um"]
                                                 for k in ("arm_x", "block_x", "frame_x", "frame_y")})
    rec_.log_markdown(rec, "/setup", "# frame-mode-sweep\n\n```\n" + json.dumps(m["setup"], indent=1) +
                      f"\n```\n\nmodes meeting the target: {m['modes_meeting_target_hz']} Hz")


def _log_over(rec, entity: str, x, series: dict) -> None:
    import rerun as rr
    for name, y in series.items():
        path = f"{entity}/{name.replace(' ', '_').replace(',', '')}"
        rec.log(path, rr.SeriesLines(names=[name]), static=True)
        rec.send_columns(path, indexes=[rr.TimeColumn("mode_hz", sequence=np.round(np.asarray(x)).astype(np.int64))],
                         columns=rr.Scalars.columns(scalars=np.asarray(y, float)))


SWEEP = Experiment(
    "frame-mode-sweep", "The exciter's 200 Hz line in the pendulum laser against the frame's mount mode "
    "(cases 2 and 1 on frames of 100-400 Hz)", "lab-stand", run_sweep_study, sweep_parameters,
    CASES[2].options, default_duration=CASES[2].default_duration, wall_s=60.0,
    min_sample_rate=LINE_SAMPLE_RATE, min_sample_rate_why=LINE_SAMPLE_RATE_WHY)


# --- line-100hz ------------------------------------------------------------------------------

def second_rotor(f_hz: float, unbalance: float, phase: float = 0.0):
    """A part (for ``simulate(parts=...)``): a second imbalanced rotor on the block turning at
    ``f_hz`` (Hz, prescribed), imbalance ``unbalance`` (kg m): the force
    ``unbalance w^2 (cos(w t + phase), sin(w t + phase))`` on the block's centre."""
    from exudyn.itemInterface import LoadForceVector, MarkerBodyPosition
    w = 2.0 * math.pi * f_hz
    f0 = unbalance * w * w

    def add(model):
        mbs = model.mbs
        centre = mbs.AddMarker(MarkerBodyPosition(bodyNumber=model.handles["block"], localPosition=[0.0, 0.0, 0.0]))
        mbs.AddLoad(LoadForceVector(markerNumber=centre, loadVector=[0.0, 0.0, 0.0],
                                    loadVectorUserFunction=lambda mbs, t, load: [f0 * math.cos(w * t + phase),
                                                                                 f0 * math.sin(w * t + phase), 0.0]))
    return add


def soft_base(p, mode_hz: float) -> dict:
    """The base's normal stiffness and damping that put the block's vertical mode at ``mode_hz``
    (Hz) with the default's damping ratio (c_by / (2 sqrt(k_by M)))."""
    M = p["m"] + p["m_s"]
    k = M * (2.0 * math.pi * mode_hz) ** 2
    return {"k_by": k, "c_by": p["c_by"] * math.sqrt(k / p["k_by"])}


def mechanisms(p) -> dict:
    """The variants of case 2 tried for the 100 Hz line: name -> (parameter changes, programs
    change, parts). Each says what it changes."""
    w_un, half = p["omega_un"], 0.5 * p["m_u"] * p["r_un"]
    ripple = lambda t, xp: w_un * (1.0 + xp.sin(2.0 * math.pi * 100.0 * t))  # noqa: E731
    frame100 = ls.one_body_frame(100.0)
    return {
        "case 2 as it is": ({}, None, None),
        "two rotors at near speeds (200 and 201 Hz, half the imbalance each)":
            ({"m_u": 0.5 * p["m_u"]}, None, second_rotor(201.0, half)),
        "normal-force modulation: imbalance x3 (r_un x3)": ({"r_un": 3 * p["r_un"]}, None, None),
        "normal-force modulation: imbalance x10 (the contact bounces)": ({"r_un": 10 * p["r_un"]}, None, None),
        "exciter motor torque ripple at 100 Hz (100 % of its torque)": ({}, ripple, None),
        "a 100 Hz frame mode (x and y)": (frame100, None, None),
        "a 100 Hz frame mode, exciter off (the control)": ({**frame100, "omega_un": 0.0}, None, None),
        # issue 18, item 4: a period 2 of the contact, the loaded exciter, the two motors' phase
        "period 2 of the contact: base mode at 100 Hz (k_by)": (soft_base(p, 100.0), None, None),
        "period 2 of the contact: base mode at 100 Hz, imbalance x3": ({**soft_base(p, 100.0), "r_un": 3 * p["r_un"]},
                                                                       None, None),
        # a load T on the motors' linear law d_un (w_ref - w) is the law at w_ref - T / d_un: the loaded rotor
        # settles there (its time constant J_u / d_un is 21 s, so the run starts at it)
        "exciter loaded with 10 % of its motors' stall torque": ({"omega_un": 0.9 * w_un}, None, None),
        "exciter loaded with half its motors' stall torque": ({"omega_un": 0.5 * w_un}, None, None),
        "two motors 90 deg apart (half the imbalance each)": ({"m_u": 0.5 * p["m_u"]}, None,
                                                              second_rotor(w_un / (2 * math.pi), half, math.pi / 2)),
        "two motors 180 deg apart (half the imbalance each)": ({"m_u": 0.5 * p["m_u"]}, None,
                                                               second_rotor(w_un / (2 * math.pi), half, math.pi)),
    }


def run_mechanisms(req: RunRequest) -> StudyResult:
    """The ``line-100hz`` experiment: each mechanism, one case 2 run, measured at 100 Hz."""
    from rig.lab_stand.rig import simulate
    p, options, context = req.params, req.options, CASES[2].context()
    if options["frame"] != "compliant":
        raise ParameterError("line-100hz tries a 100 Hz mode of the compliant frame among its mechanisms: option "
                             f"'frame' must be 'compliant', got {options['frame']!r}")
    duration = req.duration_or(CASES[2].default_duration, QUICK_MECHANISM_S)
    variants = mechanisms(p)
    rows = []
    for i, (name, (changes, rotor, parts)) in enumerate(variants.items()):
        req.progress(i / len(variants), f"100 Hz: {name}")
        pv = p.updated(changes, source=f"line-100hz: {name}") if changes else p
        programs = ls.default_programs(pv, options)
        if rotor is not None:
            programs = replace(programs, rotor=rotor)
        run = simulate(pv, options, duration, programs=programs, parts=parts)
        keep = run.time_s >= settle_time(duration)
        t = run.time_s[keep]
        row = {"mechanism": name, **_measured(run, context)}
        for sig in ("arm_x_m", "block_x_m", "normal_force_N"):
            unit, scale = ("N", 1.0) if sig.endswith("_N") else ("um", 1e6)
            row[f"{sig.rsplit('_', 1)[0]}_100hz_amplitude_{unit}"] = scale * an.line_amplitude(
                t, run[sig][keep], 100.0, band_hz=(70.0, 140.0))
        rows.append(row)
    req.progress(1.0, "100 Hz: done")
    measured = {"duration_s": duration, "analysed_from_s": settle_time(duration),
                "paper": "Fig. 8: a weak line near 100 Hz appears in the pendulum's spectrum with the exciter on",
                "mechanisms": rows}
    import pyarrow as pa
    return StudyResult("line-100hz", MECHANISMS.title, p, options, measured,
                       tables={"mechanisms": pa.Table.from_pylist(rows)},
                       figures={"line_100hz": lambda: plot_mechanisms(measured)},
                       record=lambda rec: _record_mechanisms(measured, rec))


def plot_mechanisms(m: dict):
    """The 100 Hz line above its floor (pendulum laser, noise-free arm and block) per mechanism."""
    from rig.figures import new_figure

    rows = m["mechanisms"]
    fig, axs = new_figure(1, 1, width=9, height=4.8)
    fig.set_layout_engine("constrained")
    ax, y = axs[0, 0], np.arange(len(rows))
    for dy, key, label in ((-0.25, "arm_laser_100hz_db", "pendulum laser"),
                           (0.0, "arm_clean_100hz_db", "pendulum, noise-free"),
                           (0.25, "block_clean_100hz_db", "block, noise-free")):
        ax.barh(y + dy, [r[key] for r in rows], height=0.25, label=label)
    ax.set_yticks(y, [r["mechanism"] for r in rows], fontsize=7)
    ax.invert_yaxis()
    ax.axvline(3.0, color="#d62728", lw=0.8, ls="--")
    ax.set_xlabel("100 Hz line above its floor (dB)")
    ax.set_title(f"mechanisms tried for Fig. 8's 100 Hz line (case 2, {m['duration_s']:g} s)", fontsize=10)
    ax.legend(fontsize=7)
    return fig


def _record_mechanisms(m: dict, rec) -> None:
    from rig import recording as rec_
    lines = "\n".join(f"| {r['mechanism']} | {r['arm_laser_100hz_db']:.1f} | {r['arm_clean_100hz_db']:.1f} | "
                      f"{r['block_clean_100hz_db']:.1f} | {r['contact_lost_fraction']:.2f} | "
                      f"{r['block_dominant_hz']:.2f} |" for r in m["mechanisms"])
    rec_.log_markdown(rec, "/mechanisms", "# line-100hz\n\n| mechanism | pendulum laser dB | pendulum noise-free "
                      "dB | block noise-free dB | contact lost | stick-slip Hz |\n| --- | --- | --- | --- | --- | "
                      f"--- |\n{lines}")


MECHANISMS = Experiment(
    "line-100hz", "Mechanisms tried for Fig. 8's 100 Hz line: near rotor speeds, normal-force modulation, "
    "motor torque ripple, a 100 Hz frame mode (case 2)", "lab-stand", run_mechanisms, lambda: _case(2)[0],
    CASES[2].options, default_duration=CASES[2].default_duration, wall_s=20.0,
    min_sample_rate=LINE_SAMPLE_RATE, min_sample_rate_why=LINE_SAMPLE_RATE_WHY)
