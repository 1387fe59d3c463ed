"""What a stern-bearing run measures: steady amplitudes and the kind of motion.

Drawing and recording are in :mod:`rig.stern_bearing.views`.
"""
from __future__ import annotations

import numpy as np

from rig.readout import Measure as M
from rig.run import Run


def steady_from(run) -> float:
    """Start of the steady part of a run (s): the study's choice, else the last fifth."""
    return float(run.context.get("steady_from_s", run.time_s[0] + 0.8 * run.duration_s))


def steady_amplitudes(run: Run, t_start: float | None = None) -> dict:
    """Half peak-to-peak amplitudes of x, y (m), x', y' (m/s) from ``t_start`` s on (default:
    the last quarter), the fraction of samples in stick and with the contact lost."""
    t0 = run.time_s[-1] * 0.75 if t_start is None else t_start
    w = run.window(t0)
    half = {k: float(np.ptp(w[name]) / 2) for k, name in (("x", "x_m"), ("y", "y_m"), ("vx", "vx_m_s"),
                                                          ("vy", "vy_m_s"))}
    return {**half, "stick_fraction": float(w["stick"].mean()),
            "contact_lost_fraction": float((w["normal_force_N"] <= 0).mean())}


def regime(amp: dict) -> str:
    """The kind of motion that :func:`steady_amplitudes` describe."""
    if amp["x"] < 1e-6:
        return "static equilibrium (stable)"
    if amp["contact_lost_fraction"] > 0:
        return "limit cycle with contact loss"
    return "stick-slip" if amp["stick_fraction"] > 0 else "pure slip"


# --- the list of measures (rig show NAME --measures; the end-of-run table; sweeps' names) ------

def _amplitudes(prefix: str, what: str, shown: tuple = ()) -> list:
    """The half peak-to-peak amplitudes of :func:`steady_amplitudes` under ``prefix`` (those
    named in ``shown`` in the end-of-run table)."""
    listed = [("x", "m", "half peak-to-peak of x"), ("y", "m", "of y"), ("vx", "m/s", "of x'"),
              ("vy", "m/s", "of y'"), ("stick_fraction", "-", "fraction in stick"),
              ("contact_lost_fraction", "-", "fraction with the contact lost")]
    return [M(f"{prefix}{k}", unit, f"{what}: {text}", "", k in shown) for k, unit, text in listed]


_RUN = [
    M("regime", "", "the kind of motion: static equilibrium, pure slip, stick-slip, contact loss", "", True),
    *_amplitudes("steady_amplitudes.", "the steady part of the run", ("x", "y", "stick_fraction")),
    M("dominant_frequency_hz", "Hz", "dominant frequency of x in 0.05-5 Hz over the steady part", "", True),
    M("critical_mu_linear", "-", "the linearized flutter boundary: critical friction coefficient", "", True),
]

_MAP = [
    M("closed_form_mu_c_knl0", "-", "critical mu for k_nl = 0 in closed form", "1.02 for k_nl = 0, c1 = 0.1, any F",
      True),
    M("k_nl_*.critical_mu_min", "-", "smallest critical mu over F at each k_nl", "", True),
    M("k_nl_*.critical_mu_max", "-", "largest critical mu over F at each k_nl"),
    M("k_nl_*.critical_mu_over_F.*", "-", "critical mu at each F (N) of the map"),
    M("k_nl_*.map_time_s", "s", "computing time of the map"),
    M("grid", "", "the (mu, F) grid"),
]

_CURVES = [
    M("facts.fig6_mu_F_knl.*.min_mu", "-", "Fig. 6 (mu over F, by k_nl): the lowest critical mu",
      "with k_nl > 0 a minimum near F = 12-20 N", True),
    M("facts.fig6_mu_F_knl.*.at_F", "N", "Fig. 6: the F of that minimum", "12-20 N", True),
    M("facts.fig7_mu_F_c1.*.min_mu", "-", "Fig. 7 (mu over F, by c1): the lowest critical mu"),
    M("facts.fig7_mu_F_c1.*.at_F", "N", "Fig. 7: the F of that minimum"),
    M("facts.fig8_mu_c1_F.*.max_mu", "-", "Fig. 8 (mu over c1, by F): the largest critical mu"),
    M("facts.fig8_mu_c1_F.*.at_c1", "N s/m", "Fig. 8: the c1 of that maximum"),
    M("facts.fig9_mu_c1_knl.*.max_mu", "-", "Fig. 9 (mu over c1, by k_nl): the largest critical mu"),
    M("facts.fig9_mu_c1_knl.*.at_c1", "N s/m", "Fig. 9: the c1 of that maximum"),
    M("computation_time_s", "s", "computing time of the curves"),
    M("points_per_curve", "", "points on each curve"),
]

_KBM = [
    M("critical_mu_linear", "-", "the linearized flutter boundary", "", True),
    M("onset.type", "", "the onset of the cycle from the Hopf normal form: supercritical or subcritical", "", True),
    M("cases.*.regime", "", "the kind of motion at mu = 0.31 and 0.43", "pure slip at 0.31, stick-slip at 0.43",
      True),
    M("cases.*.numerical.x", "m", "the simulated steady amplitude of x", "", True),
    M("cases.*.kbm_stick-slip.x.kbm", "m", "first-order KBM (stick-slip branch): amplitude of x", "", True),
    M("cases.*relative_error*", "-", "relative errors of KBM and harmonic balance against the simulation"),
    M("cases.*.x.*", "m", "amplitude of x: KBM (slip, stick-slip, second harmonic) and the simulation"),
    M("cases.*.y.*", "m", "amplitude of y: KBM and the simulation"),
    M("cases.*.v[xy].*", "m/s", "amplitudes of x', y': KBM and the simulation"),
    M("cases.*.frequency_rad_s", "rad/s", "the cycle's angular frequency"),
    M("cases.*.harmonic_balance.by_N.*.n_harmonics", "", "harmonics in the harmonic-balance cycle"),
    M("cases.*.harmonic_balance.by_N.*.pure_slip", "", "whether the harmonic-balance cycle stays in slip"),
    M("cases.*.harmonic_balance.valid", "", "whether harmonic balance applies (pure slip)"),
    *_amplitudes("cases.*.", "amplitude (simulated, KBM, harmonic balance, normal form)"),
    M("cases.*.max_vx", "m/s", "largest x' of the harmonic-balance cycle"),
    M("cases.*amplitude_x*", "m", "normal form: amplitude of x (full and first-order)"),
    M("onset.l1*", "", "the first Lyapunov coefficient (and its terms; first-order KBM)"),
    M("onset.kbm_over_true_amplitude_at_onset", "-", "first-order KBM over the true amplitude near onset"),
    M("onset.frequency_at_onset_rad_s", "rad/s", "the angular frequency at onset"),
    M("duration_s", "s", "simulated time per run"),
]

_LINEAR = [
    M("conflicting_points", "", "grid points where the linear and the numerical verdicts disagree",
      "a conflicting region (Fig. 12)", True),
    M("red_dot.numerical", "", "the motion at the paper's red dot (F = 35 N, mu = 0.87)", "", True),
    M("red_dot.linear_critical_mu", "-", "the linear critical mu at the red dot's F", "", True),
    M("numerical_boundary_mu_over_F.*", "-", "the lowest mu with a cycle, from the simulations, at each F (N)"),
    M("linear_boundary_mu_at_grid_F.*", "-", "the linear boundary at each F (N) of the grid"),
    M("refined_boundary.*.numerical_mu_bracket", "-", "the refined bracket of the numerical boundary"),
    M("refined_boundary.*.linear_mu", "-", "the linear boundary there"),
    *_amplitudes("red_dot.amplitudes.", "red dot"),
    M("red_dot.F", "N", "the red dot's preload"), M("red_dot.mu", "-", "the red dot's friction coefficient"),
    M("grid.F", "N", "the grid's preloads"), M("grid.mu", "-", "the grid's friction coefficients"),
    M("*timing.*", "", "points, workers and wall time (s)"),
    M("duration_s", "s", "simulated time per point"),
]

_SWEEPS = [
    M("sweeps.*.numerical.x", "m", "simulated steady amplitude of x, per value of mu, c1, F, k_nl", "", True),
    M("sweeps.*.regime", "", "the kind of motion per value"),
    M("sweeps.*.value", "", "the swept value (mu -, c1 N s/m, F N, k_nl N/m^3)"),
    *_amplitudes("sweeps.*.", "amplitude (simulated, KBM slip and stick-slip branches)"),
    M("timing.*", "", "points, cache, workers and wall time (s)"),
    M("duration_s", "s", "simulated time per point"),
]

_BASIN = [
    M("onset_check.*.agree", "", "whether the normal form's onset type and the simulations agree, per F", "", True),
    M("onset_by_F.*.onset", "", "the onset type by the normal form, per F (N)", "subcritical in the conflicting "
      "region (Fig. 12)", True),
    M("red_dot.verdict_by_release.*", "", "at the red dot: cycle or decay, per release size (m)", "", True),
    M("onset_by_F.*.mu_c", "-", "the linear critical mu per F"),
    M("onset_by_F.*", "", "the first Lyapunov coefficient and first-order KBM's onset, per F"),
    M("onset_at_map_F_by_k_nl.*", "", "the onset at the map's F per k_nl (mu_c, l1, type)"),
    M("onset_check.*", "", "normal form against simulations per F: lowest cycle (fraction of mu_c)"),
    M("lines.*.*fraction_of_mu_c", "-", "per line: the lowest cycle and its bracket, as fractions of mu_c"),
    M("lines.*", "", "per line (F N, k_nl, release dx0 m): mu_c, the grid's verdicts, the lowest cycle"),
    M("supercritical_F_ranges_by_k_nl.*", "N", "the ranges of F with a supercritical onset, per k_nl"),
    M("red_dot.*", "", "the red dot: F (N), mu, k_nl, linear mu_c"),
    M("fractions_of_mu_c", "-", "the grid of mu as fractions of mu_c"),
    M("bisection_rounds", "", "bisection rounds of the boundary"),
    M("failed_points", "", "points that failed"),
    M("timing.*", "", "points, workers and wall time (s)"),
    M("duration_s", "s", "simulated time per point"),
]

#: Every experiment's measures (rig.readout).
MEASURES = {"shaft-run": _RUN, "shaft-stability-map": _MAP, "shaft-critical-curves": _CURVES,
            "shaft-kbm-amplitudes": _KBM, "shaft-linear-vs-numerical": _LINEAR, "shaft-amplitudes": _SWEEPS,
            "shaft-basin": _BASIN}
