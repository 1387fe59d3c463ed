"""What a LuGre run measures: stick phases, stick-slip period, hysteresis loops, cycle figures.

Drawing and recording are in :mod:`rig.lugre.views`.
"""
from __future__ import annotations

import numpy as np

from rig import signals as analysis
from rig.lugre.rig import model_of
from rig.readout import Measure as M
from rig.run import Run


def measure(run: Run) -> dict:
    """The figures of a ``lugre-run`` run: the stick fraction (|v| below 1 % of the driving
    speed), the largest |friction force| (N), and with bristles the largest |z| over its bound
    Fs / sigma0."""
    ps, options = run.params, run.options
    v_ref = max(abs(ps["Omega"]) * (ps["r"] if options["body"] == "shaft" else 1.0), abs(ps["v_mean"]), 1e-3)
    out = {"stick_fraction": stick_fraction(run.time_s, run["sliding_velocity_m_s"], v_ref),
           "peak_friction_N": float(np.max(np.abs(run["friction_force_N"])))}
    if "z_m" in run.signals:
        bound = run.context.get("z_bound_m") or model_of(ps, options)[0].z_bound()
        out["max_abs_z_over_bound"] = float(np.max(np.abs(run["z_m"])) / bound)
    return out


def stick_fraction(t, v, v_ref: float, tol: float = 0.01) -> float:
    """Fraction of the record with |v| < tol * v_ref (``rig.signals.stick_phases``)."""
    return analysis.stick_phases(t, v, tol * abs(v_ref)).stick_fraction


def stick_slip_period(t, v, v_ref: float, tol: float = 0.01) -> float:
    """Mean time between the starts of complete stick phases (s); NaN if fewer than two."""
    sticks = analysis.stick_phases(t, v, tol * abs(v_ref))
    starts = sticks.intervals[~sticks.truncated, 0]
    return float(np.mean(np.diff(starts))) if starts.size >= 2 else float("nan")


def forcing_section(t, ys, f_hz: float):
    """Poincare section once per forcing period: ``ys`` where sin(2 pi f t) crosses 0 upward."""
    return analysis.poincare_section(t, np.column_stack(ys), np.sin(2 * np.pi * f_hz * t),
                                     direction="up")


def loop_measures(x, F):
    """Max |x|, loop area (energy per cycle, J) and width: x span at F = 0 crossings."""
    area = float(abs(np.trapezoid(F, x)))
    s = np.sign(F)
    idx = np.nonzero(np.diff(s) != 0)[0]
    widths = x[idx]
    width = float(widths.max() - widths.min()) if widths.size >= 2 else 0.0
    return float(np.max(np.abs(x))), area, width


def loop_width_v(v, F):
    """Largest difference of F between the rising and falling branches at equal v (N)."""
    dv = np.gradient(v)
    up, down = dv > 0, dv < 0
    if up.sum() < 3 or down.sum() < 3:
        return 0.0
    grid = np.linspace(max(v[up].min(), v[down].min()), min(v[up].max(), v[down].max()), 200)
    o_up, o_dn = np.argsort(v[up]), np.argsort(v[down])
    Fu = np.interp(grid, v[up][o_up], F[up][o_up])
    Fd = np.interp(grid, v[down][o_dn], F[down][o_dn])
    return float(np.max(np.abs(Fu - Fd)))


def cycle_stats(r: Run, v_ref: float, t_drop: float) -> dict:
    win = r.time_s >= t_drop
    t, v, F = r.time_s[win], r["sliding_velocity_m_s"][win], r["friction_force_N"][win]
    period = stick_slip_period(t, v, v_ref)
    return {"stick_fraction": stick_fraction(t, v, v_ref), "velocity_ptp_m_s": float(np.ptp(v)),
            "peak_friction_N": float(F.max()), "min_friction_N": float(F.min()),
            "stick_slip_period_s": period, "stick_slip_frequency_Hz": 1.0 / period,
            "dominant_frequency_Hz": analysis.dominant_frequency(t, v, 0.02, 10.0),
            "wall_s": r.stats.wall_s, "solver": r.context["solver"]}


# --- the list of measures (rig show NAME --measures; the end-of-run table; sweeps' names) ------

#: What every LuGre study reports about its parameter set and, for the sec. 5 studies, the
#: readings of Table 1's units (rig.lugre.readings).
_COMMON = [
    M("passivity_margin_Ns_per_m", "N s/m", "sigma2 Fc/(Fs - Fc) - sigma1: negative where the map v -> F is not "
      "passive"),
    M("z_bound_m", "m", "the bristle deflection's bound Fs / sigma0"),
    M("readings.rows.*.statement", "", "each statement of sec. 5 checked under every reading of the units"),
    M("readings.rows.*.matching_readings", "", "the readings under which the statement holds"),
    M("readings.*", "", "the readings of Table 1's units: their values and rates run"),
    M("duration_s", "s", "simulated time"),
]


def _runs(prefix: str, what: str) -> list:
    """The cycle figures of :func:`cycle_stats` under ``prefix`` (the stick-slip frequency and
    the stick fraction in the end-of-run table)."""
    return [M(f"{prefix}stick_slip_frequency_Hz", "Hz", f"{what}: stick-slip frequency", "", True),
            M(f"{prefix}stick_fraction", "-", f"{what}: fraction of the time in stick", "", True),
            M(f"{prefix}velocity_ptp_m_s", "m/s", f"{what}: velocity peak-to-peak"),
            M(f"{prefix}*friction_N", "N", f"{what}: largest and smallest friction force"),
            M(f"{prefix}stick_slip_period_s", "s", f"{what}: mean period of the stick-slip cycle"),
            M(f"{prefix}*_Hz", "Hz", f"{what}: dominant frequency"),
            M(f"{prefix}wall_s", "s", f"{what}: wall time of the solve"), M(f"{prefix}solver", "", "the solver")]


_MEASURES = {
    "lugre-run": [
        M("stick_fraction", "-", "fraction of the record with |v| below 1 % of the driving speed", "", True),
        M("peak_friction_N", "N", "the largest |friction force|", "", True),
        M("max_abs_z_over_bound", "-", "the largest |z| over its bound Fs / sigma0 (at most 1)", "", True)],
    "lugre-stribeck-curves": [
        M("materials.*.mu_at_0plus", "-", "friction coefficient just above v = 0, per lining", "Fs of Table 1", True),
        M("materials.*.mu_at_vmax", "-", "friction coefficient at the largest speed, per lining"),
        M("materials.*.g0_um", "µm", "g(0) = Fs / sigma0, per lining"),
        M("materials.*.g_vmax_um", "µm", "g at the largest speed, per lining"),
        M("materials.*.g_drop_ratio", "-", "g(v_max) / g(0), per lining"),
        M("materials.*.max_negative_slope_N_s_per_m", "N s/m", "the steepest falling slope of the steady curve"),
        M("largest_g", "", "the lining with the largest g", "NBR", True),
        M("fastest_g_drop", "", "the linings whose g drops fastest", "", True)],
    "lugre-transient": [
        M("lower_speed_higher_friction", "", "whether the lower speed settles to the higher friction",
          "lower speed: higher friction", True),
        M("lower_speed_slower_settling", "", "whether the lower speed settles more slowly", "slower to settle", True),
        M("speeds.*.steady_mu", "-", "steady friction coefficient per speed (m/s)", "", True),
        M("speeds.*.settling_time_2pct_s", "s", "time to settle within 2 %, per speed", "", True),
        M("speeds.*_mu", "-", "final and peak friction coefficient per speed"),
        M("speeds.*_s", "s", "time constant g/v and wall time per speed"), M("solver", "", "the solver")],
    "lugre-presliding": [
        M("max_displacement_um_alpha0.9_100rpm", "µm", "largest displacement, alpha 0.9 at 100 rpm",
          "75 µm", True),
        M("max_displacement_um_alpha0.1_100rpm", "µm", "largest displacement, alpha 0.1 at 100 rpm", "", True),
        M("larger_alpha_larger_displacement", "", "whether a larger alpha gives a larger displacement", "yes", True),
        M("all_loops_closed", "", "whether every loop closes", "closed loops", True),
        M("paper_max_displacement_um.*", "µm", "the paper's largest displacement"),
        M("width_alpha0.9_by_rpm_m.*", "m", "loop width at alpha 0.9 per rpm"),
        M("runs.*_m", "m", "per alpha and rpm: largest displacement, loop width, drift per cycle"),
        M("runs.*loop_energy_J", "J", "per alpha and rpm: energy of a loop"),
        M("runs.*", "", "per alpha and rpm: closed, largest |z| over its bound")],
    "lugre-hysteresis": [
        M("width_grows_with_v_at_100rpm", "", "whether the loop widens with v at 100 rpm", "loops widen with v",
          True),
        M("width_grows_with_rpm_at_v*", "", "whether the loop widens with the rpm, per v", "", True),
        M("runs.*v_range_m_s", "m/s", "the velocity range of each loop"),
        M("runs.*mu_range", "-", "the friction coefficient's range of each loop"),
        M("runs.*loop_width_mu", "-", "the loop's width in friction coefficient"),
        M("paper.*.v", "m/s", "the paper's velocity range"), M("paper.*.mu", "-", "the paper's mu range")],
    "lugre-breakaway": [
        M("ramp_breakaway_falls_with_rate", "", "whether the break-away force falls as the rate rises",
          "falls as the rate rises", True),
        M("critical.*.lowest_rate_pure_sliding_N_per_s", "N/s", "the lowest rate with pure sliding, per mass",
          "about 100 N/s", True),
        M("ramp_breakaway_last_over_first", "-", "break-away force at the fastest over the slowest rate"),
        M("critical.*_N_per_s", "N/s", "highest rate with stick-slip; the linear estimate"),
        M("rates_N_per_s", "N/s", "the rates run"),
        M("ramp.*_N", "N", "per rate: break-away and applied force"), M("ramp.*_s", "s", "per rate: time"),
        M("ramp.*_m_s", "m/s", "per rate: velocity at break-away"),
        M("ramp.*", "", "per rate"), M("pull.*", "", "spring pull per mass and rate: peaks (N), stick-slip")],
    "lugre-dynamic-response": [
        M("runs.*.psd_peak_Hz", "Hz", "the velocity's PSD peak at 100, 200, 300 rpm", "1.67, 3.33, 5.00 Hz", True),
        M("velocity_larger_at_100_than_300rpm", "", "whether the velocity swings more at 100 than at 300 rpm", "",
          True),
        M("paper_psd_peaks_Hz", "Hz", "the paper's PSD peaks"),
        M("runs.*.forcing_Hz", "Hz", "the forcing frequency"),
        M("runs.*.velocity_ptp_m_s", "m/s", "velocity peak-to-peak"),
        M("runs.*.friction_ptp_N", "N", "friction force peak-to-peak"),
        M("runs.*.poincare_spread_m", "m", "spread of the Poincare section"),
        M("runs.*.poincare_points", "", "points of the Poincare section"),
        M("runs.*.stick_fraction", "-", "fraction in stick"), M("runs.*.wall_s", "s", "wall time")],
    "lugre-vs-stribeck": [
        M("frequency_difference_pct", "%", "LuGre's stick-slip frequency against the static Stribeck law's", "",
          True),
        *_runs("models.*.", "LuGre and Stribeck")],
    "lugre-linings": [
        M("ranking_by_largest_torque_amplitude", "", "the linings ordered by their largest torque swing", "", True),
        M("linings.*.unstable_sliding_speeds_m_s", "m/s", "the speeds where steady sliding is unstable, per lining",
          "", True),
        M("linings.*.passivity_margin_Ns_per_m", "N s/m", "passivity margin per lining"),
        M("linings.*.runs.*.journal_speed_m_s", "m/s", "journal speed per run"),
        M("linings.*.runs.*.Omega_rad_s", "rad/s", "shaft speed per run"),
        M("linings.*.runs.*.torque_ptp_Nm", "N m", "torque peak-to-peak per run"),
        M("linings.*.runs.*", "", "per run: stick fraction, stick-slip, velocity swing over v, wall time (s)"),
        M("c_s_Nms_per_rad", "N m s/rad", "the shaft's damping"), M("example_Omega_rad_s", "rad/s", "the example run")],
    "friction-laws": [
        M("critical_mu", "-", "the stern bearing's critical mu of its linear analysis (the runs' mu)", "", True),
        M("lab-stand.*.stick_slip_hz", "Hz", "case 3 per law: the block's stick-slip frequency", "", True),
        M("lab-stand.*.block_amplitude_mm", "mm", "case 3 per law: the block's mean cycle amplitude", "", True),
        M("lab-stand.*.mean_stick_s", "s", "case 3 per law: the mean stick phase"),
        M("stern-bearing.*.amplitude_x_mm", "mm", "stern bearing per law: the slider's steady amplitude", "", True),
        M("stern-bearing.*.regime", "", "stern bearing per law: the regime reached", "", True),
        M("stern-bearing.*.growth_ratio", "-", "stern bearing per law: steady amplitude over the release"),
        M("stern-bearing.*.envelope_slope_1_s", "1/s", "stern bearing per law: growth rate of the envelope"),
        M("lugre.*.stick_slip_period_s", "s", "pull test per law: the stick-slip period", "", True),
        M("lugre.*.peak_friction_N", "N", "pull test per law: the largest friction force", "", True),
        M("*.min_friction_N", "N", "pull test per law: the smallest friction force"),
        M("*.stick_fraction", "-", "per rig and law: the fraction of the time in stick"),
        M("*.step_s", "s", "per rig and law: the step the run took"),
        M("*.evaluation", "", "per rig and law: compiled or a Python callback"),
        M("*.solve_wall_s", "s", "per rig and law: wall time of the solve")],
}

#: Every experiment's measures (rig.readout); the studies report the common figures too.
MEASURES = {name: listed + ([] if name in ("lugre-stribeck-curves", "friction-laws") else _COMMON)
            for name, listed in _MEASURES.items()}
