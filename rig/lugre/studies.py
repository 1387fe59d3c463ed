"""The studies of sec. 5 of paper 002 (2023) (LuGre propeller shaft): what each computes.

Every study takes a :class:`rig.study.RunRequest` (parameters of :mod:`rig.lugre.parameters`,
validated) and returns a :class:`rig.study.StudyResult` (``lugre-run``: a :class:`rig.run.Run`)
whose ``measured`` holds the figures, ``tables["signals"]`` the time histories worth keeping,
and whose figures and recording are drawn by :mod:`rig.lugre.views` from the computed data.
Nothing here writes a file.
"""
from __future__ import annotations

import math
import warnings

import numpy as np

from models.friction_materials import TABLE1, lugre_from_set, material_set
from models.lugre import PassivityWarning, StaticStribeck, critical_pull_rate, unstable_speeds
from models.lugre_oscillator import Drive, Oscillator
from models.parameters import ParameterError, ParameterSet
from rig import signals as analysis
from rig.lugre import views
from rig.lugre.experiments import TITLES
from rig.lugre.measures import cycle_stats, forcing_section, loop_measures, loop_width_v, measure, stick_fraction
from rig.lugre.parameters import ALPHAS, RPMS, SPEEDS
from rig.lugre.rig import simulate, simulate_model
from rig.run import Run
from rig.study import RunRequest, StudyResult


# --- shared ---------------------------------------------------------------------------
def _friction(ps: ParameterSet, measured: dict, notes: list):
    """The LuGre model of ``ps``; its passivity margin and z bound go into ``measured``, a
    passivity warning into ``notes``."""
    model = lugre_from_set(ps)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        model.check_passivity(ps.name)
    measured["passivity_margin_Ns_per_m"] = model.passivity_margin()
    measured["z_bound_m"] = model.z_bound()
    notes += [str(w.message) for w in caught if issubclass(w.category, PassivityWarning)]
    return model


def _notes(req: RunRequest) -> list:
    notes = [f"Units: {req.params.note}"]
    if req.quick:
        notes.append("--quick: reduced resolution (fewer points/runs); numbers are rougher")
    return notes


def _result(name: str, req: RunRequest, measured: dict, notes: list, data: dict, figure: str,
            draw, record, panels, signals: dict | None = None) -> StudyResult:
    """The StudyResult of study ``name``: the figure ``figure`` drawn by ``draw(data)``, the
    recording made by ``record(rec, data)`` in the views ``panels()``, the signals table."""
    return StudyResult(name, TITLES[name], req.params, req.options, measured,
                       tables={"signals": signals} if signals else {},
                       figures={figure: lambda: draw(data)}, record=lambda rec: record(rec, data),
                       blueprint=lambda: views.study_blueprint(panels(), name), notes=notes)


# --- 5.1 g(v) and friction coefficient ---------------------------------------------------
def stribeck_curves(req: RunRequest) -> StudyResult:
    """g(v) and the steady friction coefficient of eq. (5) for the four linings."""
    ps = req.params
    v = np.linspace(-ps["v_max"], ps["v_max"], 501 if req.quick else 2001)
    data = {"v": v, "mu": {}, "g_um": {}, "sigma0": ps["sigma0"], "note": ps.note}
    rows = {}
    for mat in TABLE1:
        model = lugre_from_set(material_set(mat, Fn=ps["Fn"]).updated(sigma0=ps["sigma0"]))
        data["mu"][mat] = model.steady_force(v) / ps["Fn"]
        data["g_um"][mat] = model.g(v) * 1e6
        rows[mat] = {"mu_at_0plus": float(model.steady_force(1e-9) / ps["Fn"]),
                     "mu_at_vmax": float(model.steady_force(ps["v_max"]) / ps["Fn"]),
                     "g0_um": float(model.g(0.0) * 1e6),
                     "g_vmax_um": float(model.g(ps["v_max"]) * 1e6),
                     "g_drop_ratio": float(model.g(ps["v_max"]) / model.g(0.0)),
                     "max_negative_slope_N_s_per_m": float(-np.min(np.gradient(
                         model.steady_force(v[v > 0]), v[v > 0])))}
    measured = {"materials": rows, "largest_g": max(rows, key=lambda k: rows[k]["g0_um"]),
                "fastest_g_drop": sorted(rows, key=lambda k: rows[k]["g_drop_ratio"])[:2]}
    return _result("lugre-stribeck-curves", req, measured, _notes(req), data, "stribeck_curves",
                   views.stribeck_curves_figure, views.stribeck_curves_record, views.stribeck_curves_views)


# --- 5.2 friction transient --------------------------------------------------------------
def transient(req: RunRequest) -> StudyResult:
    """Friction from rest (z = 0) at imposed v = 0.1, 0.2, 0.3 m/s."""
    ps, measured, notes = req.params, {}, _notes(req)
    model = _friction(ps, measured, notes)
    tau = model.g(0.0) / min(SPEEDS)               # slowest relaxation time, s
    duration = req.duration_or(8 * tau)
    dt = duration / (500 if req.quick else 4000)
    body = Oscillator(1.0, 0.0, 0.0)
    runs, rows = {}, {}
    for i, v in enumerate(SPEEDS):
        req.progress(i / 3, f"v = {v} m/s")
        r = simulate_model(model, body, Drive("velocity", v_mean=v), duration, dt_out=dt, h=dt / 4)
        F, F_ss = r["friction_force_N"], float(model.steady_force(v))
        runs[v] = r
        rows[str(v)] = {"steady_mu": F_ss / ps["Fn"], "final_mu": float(F[-1] / ps["Fn"]),
                        "settling_time_2pct_s": analysis.settling_time(r.time_s, F, F_ss),
                        "time_constant_g_over_v_s": float(model.g(v) / v),
                        "peak_mu": float(F.max() / ps["Fn"]), "wall_s": r.stats.wall_s}
    mus = [rows[str(v)]["steady_mu"] for v in SPEEDS]
    ts = [rows[str(v)]["settling_time_2pct_s"] for v in SPEEDS]
    measured.update({"speeds": rows, "duration_s": duration, "solver": runs[0.1].context["solver"],
                     "lower_speed_higher_friction": bool(mus[0] > mus[1] > mus[2]),
                     "lower_speed_slower_settling": bool(ts[0] > ts[1] > ts[2])})
    table = {"time_s": runs[SPEEDS[0]].time_s,
             **{f"friction_force_v{v}_N": runs[v]["friction_force_N"] for v in SPEEDS},
             **{f"z_v{v}_m": runs[v]["z_m"] for v in SPEEDS}}
    data = {"runs": runs, "model": model, "Fn": ps["Fn"], "tau": tau}
    return _result("lugre-transient", req, measured, notes, data, "transient",
                   views.transient_figure, views.transient_record, views.transient_views, table)


# --- 5.3 pre-sliding ---------------------------------------------------------------------
def presliding(req: RunRequest) -> StudyResult:
    """Displacement under F_u = alpha Fs sin(omega t): alpha x rpm loops of friction vs displacement."""
    ps, measured, notes = req.params, {}, _notes(req)
    model = _friction(ps, measured, notes)
    body = Oscillator(ps["m"], 0.0, 0.0)
    period_max = 60.0 / min(RPMS)
    duration = req.duration_or(ps["cycles"] * period_max)
    dt = period_max / (400 if req.quick else 4000)
    t_out = np.arange(0, duration + dt / 2, dt)
    rows, table, loops = {}, {"time_s": t_out}, {}
    for k, (alpha, n) in enumerate((a, n) for a in ALPHAS for n in RPMS):
        req.progress(k / 9, f"alpha = {alpha}, {n:g} rpm")
        r = simulate_model(model, body, Drive("force", u_amp=alpha * model.Fs, n_rpm=n), duration,
                           dt_out=dt, h=min(dt, 2e-4))
        t, x, F = r.time_s, r["x_m"], r["friction_force_N"]
        T = 60.0 / n
        last = t >= t[-1] - T - 1e-12  # the last full cycle
        xmax, area, width = loop_measures(x[last], F[last])
        prev = (t >= t[-1] - 2 * T - 1e-12) & ~last
        drift = float(abs(x[last][-1] - x[prev][-1])) if prev.any() else float("nan")
        rows[f"alpha={alpha},rpm={n:g}"] = {
            "max_displacement_m": xmax, "loop_energy_J": area, "loop_width_m": width,
            "drift_per_cycle_m": drift, "closed": bool(drift < 0.01 * xmax),
            "max_z_over_bound": float(np.max(np.abs(r["z_m"])) / model.z_bound())}
        loops[alpha, n] = (x[last], F[last])
        table[f"x_alpha{alpha}_{n:g}rpm_m"] = np.interp(t_out, t, x)
    xm = {a: [rows[f"alpha={a},rpm={n:g}"]["max_displacement_m"] for n in RPMS] for a in ALPHAS}
    wd = {n: [rows[f"alpha={a},rpm={n:g}"]["loop_width_m"] for a in ALPHAS] for n in RPMS}
    measured.update({
        "runs": rows, "duration_s": duration,
        "max_displacement_um_alpha0.1_100rpm": xm[0.1][0] * 1e6,
        "max_displacement_um_alpha0.9_100rpm": xm[0.9][0] * 1e6,
        "paper_max_displacement_um": {"alpha=0.1": 75.0, "alpha=0.9": 300.0},
        "larger_alpha_larger_displacement": bool(all(xm[0.1][i] < xm[0.5][i] < xm[0.9][i]
                                                     for i in range(3))),
        "all_loops_closed": bool(all(r["closed"] for r in rows.values())),
        "width_alpha0.9_by_rpm_m": {f"{n:g}": wd[n][2] for n in RPMS}})
    data = {"loops": loops, "Fs": model.Fs}
    return _result("lugre-presliding", req, measured, notes, data, "presliding_loops",
                   views.presliding_figure, views.presliding_record, views.presliding_views, table)


# --- 5.4 hysteresis ----------------------------------------------------------------------
def hysteresis(req: RunRequest) -> StudyResult:
    """Friction against velocity under v0 = v (sin(2 pi n t/60) + 1.5)."""
    ps, measured, notes = req.params, {}, _notes(req)
    model = _friction(ps, measured, notes)
    body = Oscillator(1.0, 0.0, 0.0)
    duration = req.duration_or(ps["cycles"] * 60.0 / min(RPMS))
    dt = duration / (2000 if req.quick else 12000)
    rows, table, loops = {}, {}, {}
    for k, (v, n) in enumerate((v, n) for v in SPEEDS for n in RPMS):
        req.progress(k / 9, f"v = {v} m/s, {n:g} rpm")
        r = simulate_model(model, body, Drive("velocity", v_mean=1.5 * v, v_amp=v, n_rpm=n),
                           duration, dt_out=dt, h=dt)
        vel, F = r["sliding_velocity_m_s"], r["friction_force_N"]
        last = r.time_s >= r.time_s[-1] - 60.0 / n - 1e-12
        mu = F[last] / ps["Fn"]
        rows[f"v={v},rpm={n:g}"] = {"v_range_m_s": [float(vel.min()), float(vel.max())],
                                    "mu_range": [float(mu.min()), float(mu.max())],
                                    "loop_width_mu": loop_width_v(vel[last], F[last]) / ps["Fn"]}
        loops[v, n] = (vel[last], F[last])
        table.setdefault("time_s", r.time_s)
        table[f"friction_force_v{v}_{n:g}rpm_N"] = F
    w = {v: [rows[f"v={v},rpm={n:g}"]["loop_width_mu"] for n in RPMS] for v in SPEEDS}
    measured.update({"runs": rows, "duration_s": duration,
                     "paper": {"v=0.1": {"v": [0.05, 0.25], "mu": [0.12, 0.17]},
                               "v=0.3": {"v": [0.15, 0.75], "mu": [0.04, 0.16]}},
                     "width_grows_with_v_at_100rpm": bool(w[0.1][0] < w[0.2][0] < w[0.3][0]),
                     "width_grows_with_rpm_at_v0.1": bool(w[0.1][0] < w[0.1][1] < w[0.1][2])})
    data = {"loops": loops, "model": model, "Fn": ps["Fn"]}
    return _result("lugre-hysteresis", req, measured, notes, data, "hysteresis",
                   views.hysteresis_figure, views.hysteresis_record, views.hysteresis_views, table)


# --- 5.5 break-away force ----------------------------------------------------------------
def _ramp_run(model, m, rate, quick):
    """Force u = rate t on a free mass: break-away force = the first peak of the friction
    force (later maxima can come from viscous friction at high speed).

    The run lasts until the applied force is 2 Fs, plus two periods of the mass on the
    bristle stiffness (at fast rates the mass needs that long to move at all).
    """
    duration = 2.0 * model.Fs / rate + 4 * math.pi * math.sqrt(m / model.sigma0)
    dt = duration / (1000 if quick else 4000)
    r = simulate_model(model, Oscillator(m, 0.0, 0.0), Drive("force", u_rate=rate), duration,
                       dt_out=dt, h=min(dt, 2e-4))
    F = r["friction_force_N"]
    peaks = analysis.find_peaks(F, prominence=0.01 * model.Fs)
    i = int(peaks[0]) if peaks.size else int(np.argmax(F))
    return {"rate_N_per_s": rate, "breakaway_force_N": float(F[i]),
            "applied_force_at_breakaway_N": float(r["applied_force_N"][i]),
            "time_s": float(r.time_s[i]),
            "velocity_at_breakaway_m_s": float(r["sliding_velocity_m_s"][i]), "wall_s": r.stats.wall_s}


def _pull_run(model, ps, v_d, rate, quick):
    """Spring end dragged at v_d with force rate k v_d: stick-slip or pure sliding."""
    k = rate / v_d
    body = Oscillator.mass_spring(ps["m"], k, ps["xi"])
    period = 2 * math.pi * math.sqrt(ps["m"] / k)
    duration = min(max(8 * model.Fs / rate, 15 * period, 0.5), 120.0)
    dt = duration / (3000 if quick else 12000)
    r = simulate_model(model, body, Drive("pull", Omega=v_d), duration, dt_out=dt, h=min(dt, 5e-4))
    t, v, F, spring = r.time_s, r["sliding_velocity_m_s"], r["friction_force_N"], r["spring_force_N"]
    late = t >= 0.75 * duration
    stick = stick_fraction(t[late], v[late], v_d, tol=0.05)
    peaks = analysis.find_peaks(spring[late])
    first_slip = max(1, int(np.argmax(v > 0.5 * v_d)))
    return {"rate_N_per_s": rate, "k_N_per_m": k, "duration_s": duration,
            "first_peak_spring_force_N": float(spring[:first_slip].max()),
            "first_peak_friction_N": float(F[:first_slip].max()),
            "late_peak_spring_force_N": float(np.mean(spring[late][peaks])) if peaks.size else None,
            "stick_fraction_late": stick, "stick_slip": bool(stick > 0.005),
            "velocity_ptp_late_over_v": float(np.ptp(v[late]) / v_d), "wall_s": r.stats.wall_s}, r


def breakaway(req: RunRequest) -> StudyResult:
    """Break-away force against force rate (ramp test) and the end of stick-slip (pull test)."""
    ps, measured, notes = req.params, {}, _notes(req)
    model = _friction(ps, measured, notes)
    if ps["rate_min"] >= ps["rate_max"]:
        raise ParameterError(f"rate_min = {ps['rate_min']:g} N/s must be below rate_max = "
                             f"{ps['rate_max']:g} N/s")
    rates = np.geomspace(ps["rate_min"], ps["rate_max"], 4 if req.quick else int(ps["n_rates"]))
    total = (1 + len(SPEEDS)) * len(rates)
    ramp = []
    for i, rate in enumerate(rates):
        req.progress(i / total, f"ramp, rate {rate:.3g} N/s")
        ramp.append(_ramp_run(model, ps["m"], float(rate), req.quick))
    pull, critical, examples = {}, {}, {}
    for v_i, v_d in enumerate(SPEEDS):
        rows = []
        for r_i, rate in enumerate(rates):
            req.progress((len(rates) * (1 + v_i) + r_i) / total,
                         f"pull at {v_d} m/s, rate {rate:.3g} N/s")
            row, res = _pull_run(model, ps, v_d, float(rate), req.quick)
            rows.append(row)
            if r_i == 0:
                examples[v_d] = res
        pull[str(v_d)] = rows
        sliding = [r["rate_N_per_s"] for r in rows if not r["stick_slip"]]
        stuck = [r["rate_N_per_s"] for r in rows if r["stick_slip"]]
        critical[str(v_d)] = {"lowest_rate_pure_sliding_N_per_s": min(sliding) if sliding else None,
                              "highest_rate_stick_slip_N_per_s": max(stuck) if stuck else None,
                              "linear_estimate_N_per_s": critical_pull_rate(model, ps["m"], ps["xi"], v_d)}
    br = [r["breakaway_force_N"] for r in ramp]
    measured.update({"rates_N_per_s": rates, "ramp": ramp, "pull": pull, "critical": critical,
                     "ramp_breakaway_falls_with_rate": bool(br[0] > br[-1]),
                     "ramp_breakaway_last_over_first": br[-1] / br[0]})
    notes.append("signals.parquet: the pull test at the lowest rate, 0.1 m/s")
    ex = examples[SPEEDS[0]]
    table = {"time_s": ex.time_s, "slider_velocity_m_s": ex["sliding_velocity_m_s"],
             "friction_force_N": ex["friction_force_N"], "spring_force_N": ex["spring_force_N"]}
    data = {"rates": rates, "ramp": ramp, "pull": pull, "critical": critical, "Fs": model.Fs,
            "examples": examples}
    return _result("lugre-breakaway", req, measured, notes, data, "breakaway",
                   views.breakaway_figure, views.breakaway_record, views.breakaway_views, table)


# --- 5.6 dynamical response --------------------------------------------------------------
def dynamic_response(req: RunRequest) -> StudyResult:
    """Mass-spring (k = 2 N/m, xi = 0.5) on a surface moving at v (sin(2 pi n t/60) + 1.5)."""
    ps, measured, notes = req.params, {}, _notes(req)
    model = _friction(ps, measured, notes)
    duration = req.duration_or(40.0)
    if duration <= ps["t_drop"]:
        raise ParameterError(f"duration {duration} s must exceed t_drop = {ps['t_drop']} s")
    dt = 2e-3 if req.quick else 5e-4
    body = Oscillator.mass_spring(ps["m"], ps["k"], ps["xi"])
    t_settled = 0.5 * (ps["t_drop"] + duration)
    rows, runs, sections, spectra, peaks = {}, {}, {}, {}, {}
    for i, n in enumerate(RPMS):
        req.progress(i / 3, f"{n:g} rpm")
        drive = Drive("force", v_mean=1.5 * ps["v"], v_amp=ps["v"], n_rpm=n)
        r = simulate_model(model, body, drive, duration, dt_out=dt, h=min(dt, 2e-4))
        t, x, xd = r.time_s, r["x_m"], r["x_dot_m_s"]
        runs[n] = r
        win = t >= ps["t_drop"]
        spectra[n] = analysis.psd(t[win], xd[win], f_max=8.0)
        settled = t >= t_settled
        _, section = forcing_section(t[settled], [x[settled], xd[settled]], n / 60.0)
        sections[n] = (section[:, 0], section[:, 1])
        peaks[n] = analysis.dominant_frequency(t[win], xd[win], 0.1, 8.0)
        rows[f"{n:g}"] = {"psd_peak_Hz": peaks[n],
                          "forcing_Hz": n / 60.0, "velocity_ptp_m_s": float(np.ptp(xd[win])),
                          "friction_ptp_N": float(np.ptp(r["friction_force_N"][win])),
                          "poincare_points": int(len(section)),
                          "poincare_spread_m": float(np.ptp(section[:, 0])),
                          "stick_fraction": stick_fraction(t[win], r["sliding_velocity_m_s"][win], ps["v"]),
                          "wall_s": r.stats.wall_s}
    measured.update({"runs": rows, "duration_s": duration,
                     "paper_psd_peaks_Hz": [1.67, 3.33, 5.00],
                     "velocity_larger_at_100_than_300rpm": bool(
                         rows["100"]["velocity_ptp_m_s"] > rows["300"]["velocity_ptp_m_s"])})
    table = {"time_s": runs[RPMS[0]].time_s,
             **{f"friction_force_{n:g}rpm_N": runs[n]["friction_force_N"] for n in RPMS},
             **{f"velocity_{n:g}rpm_m_s": runs[n]["x_dot_m_s"] for n in RPMS},
             **{f"x_{n:g}rpm_m": runs[n]["x_m"] for n in RPMS}}
    data = {"runs": runs, "sections": sections, "spectra": spectra, "peaks": peaks,
            "t_settled": t_settled}
    return _result("lugre-dynamic-response", req, measured, notes, data, "dynamic_response",
                   views.dynamic_response_figure, views.dynamic_response_record,
                   views.dynamic_response_views, table)


# --- LuGre vs Stribeck on the shaft ------------------------------------------------------
def lugre_vs_stribeck(req: RunRequest) -> StudyResult:
    """Stick-slip of the shaft driven at constant speed: LuGre against the static law eq. (5)."""
    ps, measured, notes = req.params, {}, _notes(req)
    model = _friction(ps, measured, notes)
    body = Oscillator.shaft(ps["j"], ps["c_s"], ps["k_s"], ps["r"])
    duration = req.duration_or(60.0)
    dt = 2e-3 if req.quick else 1e-3
    drive = Drive("pull", Omega=ps["Omega"])
    req.progress(0.0, "LuGre")
    lg = simulate_model(model, body, drive, duration, dt_out=dt, h=min(dt, 2e-4))
    req.progress(0.5, "static Stribeck")
    st = simulate_model(StaticStribeck.of(model, ps["v_eps"]), body, drive, duration, dt_out=dt,
                        h=min(dt, 1e-4))
    v_ref = ps["r"] * ps["Omega"]
    t_drop = min(ps["t_drop"], 0.5 * duration)
    rows = {"LuGre": cycle_stats(lg, v_ref, t_drop), "Stribeck": cycle_stats(st, v_ref, t_drop)}
    a, b = rows["LuGre"], rows["Stribeck"]
    measured.update({"models": rows, "duration_s": duration,
                     "frequency_difference_pct": 100 * (a["stick_slip_frequency_Hz"] /
                                                        b["stick_slip_frequency_Hz"] - 1)})
    v = lg["sliding_velocity_m_s"]
    stops = np.nonzero((v[:-1] > 0.01 * v_ref) & (v[1:] <= 0.01 * v_ref))[0]
    r_j = ps["r"]
    table = {"time_s": lg.time_s, "theta_lugre_rad": lg["theta_rad"], "theta_stribeck_rad": st["theta_rad"],
             "sliding_velocity_lugre_m_s": v, "sliding_velocity_stribeck_m_s": st["sliding_velocity_m_s"],
             "friction_torque_lugre_Nm": lg["friction_force_N"] * r_j,
             "friction_torque_stribeck_Nm": st["friction_force_N"] * r_j, "z_lugre_m": lg["z_m"]}
    data = {"lugre": lg, "stribeck": st, "r": r_j, "Omega": ps["Omega"], "duration": duration,
            "t_stick": lg.time_s[stops[-1]] if stops.size else lg.time_s[len(lg.time_s) // 2],
            "ring_Hz": math.sqrt(model.sigma0 * r_j ** 2 / ps["j"]) / (2 * math.pi)}
    return _result("lugre-vs-stribeck", req, measured, notes, data, "lugre_vs_stribeck",
                   views.lugre_vs_stribeck_figure, views.lugre_vs_stribeck_record,
                   views.lugre_vs_stribeck_views, table)


# --- the four linings on the same shaft ---------------------------------------------------
def linings(req: RunRequest) -> StudyResult:
    """Stick-slip of the shaft for each lining of Table 1 over a range of drive speeds."""
    ps, notes = req.params, _notes(req)
    if ps["Omega_min"] >= ps["Omega_max"]:
        raise ParameterError(f"Omega_min = {ps['Omega_min']:g} rad/s must be below Omega_max = "
                             f"{ps['Omega_max']:g} rad/s")
    c_s = 2 * ps["xi_s"] * math.sqrt(ps["k_s"] * ps["j"])
    body = Oscillator.shaft(ps["j"], c_s, ps["k_s"], ps["r"])
    speeds = np.geomspace(ps["Omega_min"], ps["Omega_max"], 4 if req.quick else int(ps["n_speeds"]))
    duration = req.duration_or(40.0, 10.0)   # quick: 10 s, still 5 s of settled stick-slip to measure
    dt = 2e-3 if req.quick else 1e-3
    rows, all_runs = {}, {}
    total = len(TABLE1) * len(speeds)
    for m_i, mat in enumerate(TABLE1):
        model = lugre_from_set(material_set(mat).updated({k: ps[k] for k in ("sigma0", "sigma1", "Fn")}))
        runs = []
        for s_i, Omega in enumerate(speeds):
            req.progress((m_i * len(speeds) + s_i) / total, f"{mat}, Omega = {Omega:.3g} rad/s")
            r = simulate_model(model, body, Drive("pull", Omega=float(Omega)), duration, dt_out=dt,
                               h=min(dt, 2e-4))
            late = r.time_s >= 0.5 * duration
            v, F = r["sliding_velocity_m_s"][late], r["friction_force_N"][late]
            v_ref = ps["r"] * Omega
            stuck = stick_fraction(r.time_s[late], v, v_ref, tol=0.05)
            runs.append({"Omega_rad_s": float(Omega), "journal_speed_m_s": float(v_ref),
                         "stick_fraction": stuck,
                         "stick_slip": bool(stuck > 0.005 and np.ptp(v) > 0.5 * v_ref),
                         "torque_ptp_Nm": float(np.ptp(F) * ps["r"]),
                         "velocity_ptp_over_v": float(np.ptp(v) / v_ref), "wall_s": r.stats.wall_s})
            all_runs[mat, s_i] = r
        rows[mat] = {"unstable_sliding_speeds_m_s": unstable_speeds(model, c_s / ps["r"] ** 2),
                     "passivity_margin_Ns_per_m": model.passivity_margin(), "runs": runs}
    # the example: the speed of the largest stick-slip torque over all linings
    show = int(np.argmax([max(rows[m]["runs"][i]["torque_ptp_Nm"] for m in TABLE1)
                          for i in range(len(speeds))]))
    examples = {m: all_runs[m, show] for m in TABLE1}
    amp = {m: max(x["torque_ptp_Nm"] for x in rows[m]["runs"]) for m in TABLE1}
    measured = {"linings": rows, "duration_s": duration, "c_s_Nms_per_rad": c_s,
                "ranking_by_largest_torque_amplitude": sorted(amp, key=amp.get),
                "example_Omega_rad_s": float(speeds[show])}
    notes.append("signals.parquet: all linings at example_Omega_rad_s")
    table = {"time_s": examples["NBR"].time_s,
             **{f"friction_torque_{m}_Nm": examples[m]["friction_force_N"] * ps["r"] for m in TABLE1},
             **{f"sliding_velocity_{m}_m_s": examples[m]["sliding_velocity_m_s"] for m in TABLE1}}
    data = {"linings": rows, "examples": examples, "r": ps["r"], "Omega": float(speeds[show]),
            "duration": duration}
    return _result("lugre-linings", req, measured, notes, data, "linings",
                   views.linings_figure, views.linings_record, views.linings_views, table)


# --- lugre-run: any set, any drive -------------------------------------------------------
def lugre_run(req: RunRequest) -> Run:
    """One run of either body with any drive; parameters and options from --set."""
    ps, measured, notes = req.params, {}, _notes(req)
    if req.quick:
        ps = ps.updated(sample_rate=ps["sample_rate"] / 5, source="--quick: a fifth of the output rate")
    if req.options["friction"] == "lugre":
        _friction(ps, measured, notes)
    duration = req.duration_or(20.0)
    run = simulate(ps, req.options, duration, stream=req.stream, progress=lambda f: req.progress(
        0.9 * f, f"lugre-run: {f * duration:.3g} of {duration:g} s simulated"), friction=req.friction)
    run.notes = notes + run.notes   # the step check says which step it chose
    run.title = TITLES["lugre-run"]
    measured.update(measure(run))
    if "z_m" in run.signals:
        z_ratio = measured["max_abs_z_over_bound"]
        if z_ratio > 1.0:  # the exact solution cannot; the trapezoidal rule is not L-stable
            run.notes.append(f"|z| exceeded its bound Fs/sigma0 by {z_ratio - 1:.2g} (relative): "
                             "numerical overshoot of the implicit trapezoidal step in fast "
                             "reversals; reduce h")
    run.measured = measured
    return run
