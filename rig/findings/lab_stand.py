"""docs/findings_lab_stand.md: the Table 2 cases on both frames, case 3 at faster belts, the two
readings of the reduced equations and the 100 Hz mechanisms.

Study keys: ``c1`` ... ``c8`` the cases on their default (compliant) frame, ``r1`` ... ``r8`` the
same on the rigid frame, ``c3x3`` / ``r3x3`` and ``c3x10`` / ``r3x10`` case 3 at 3x and 10x the
pulley speed, ``readings`` (``reference-readings``), ``line100`` (``line-100hz``); the contrast's
studies and tables are :mod:`rig.findings.lab_stand_contrast`'s.
"""
from __future__ import annotations

import math

from models import lab_stand as ls
from models.angle_bar import angle_bar_inertia
from models.drive_programs import belt_speed_from_pulley
from rig.findings import lab_stand_contrast as contrast
from rig.findings.core import Figures, Page, Results, Study

RIGID = {"frame": "rigid"}
SWEEP_QUICK_S = 5.0   # a quick case 7 long enough for its sweep to be tracked (the belt slows by 25 %)
STUDIES = (tuple(Study(f"c{n}", f"case{n}", quick_duration=SWEEP_QUICK_S if n == 7 else None) for n in range(1, 9))
           + tuple(Study(f"r{n}", f"case{n}", RIGID, quick_duration=SWEEP_QUICK_S if n == 7 else None)
                   for n in range(1, 9))
           + (Study("c3x3", "case3", {"omega_p": 21.6}), Study("r3x3", "case3", {"omega_p": 21.6, **RIGID}),
              Study("c3x10", "case3", {"omega_p": 72.0}), Study("r3x10", "case3", {"omega_p": 72.0, **RIGID}),
              Study("c8q", "case8", duration=3.0),   # as `rig run case8 --quick` (in the quick form: c8)
              Study("readings", "reference-readings"), Study("line100", "line-100hz"))
           + contrast.STUDIES)


# --- what the prose's expressions may call (each from a study's figures and parameters) ---------

def pct(before: float, after: float) -> float:
    """Change from ``before`` to ``after`` in percent."""
    return 100.0 * (after - before) / before


def belt_mm_s(case, t: float) -> float:
    """The swept belt's speed (mm/s) at ``t`` (s): the pulley's start speed falling linearly to 0
    in ``t_sweep``."""
    p = case.parameters
    v0 = belt_speed_from_pulley(ls.pulley_speed_deg_s(p), p["r_bp"])
    return 1e3 * v0 * max(0.0, 1.0 - t / p["t_sweep"])


def imbalance_n(case) -> float:
    """Amplitude of the imbalance force (N): m_u r_un omega_un^2."""
    p = case.parameters
    return p["m_u"] * p["r_un"] * p["omega_un"] ** 2


def weight_n(case) -> float:
    """Weight of the block with its exciter, (m + m_s) g (N)."""
    p = case.parameters
    return (p["m"] + p["m_s"]) * p["g"]


def free_mass_um(case) -> float:
    """Amplitude (um) of a free mass M = m + m_s under the imbalance force alone: m_u r_un / M."""
    p = case.parameters
    return 1e6 * p["m_u"] * p["r_un"] / (p["m"] + p["m_s"])


def mode_hz(k: float, m: float) -> float:
    """Natural frequency sqrt(k/m) / 2 pi (Hz)."""
    return math.sqrt(k / m) / (2.0 * math.pi)


def damping_ratio(c: float, k: float, m: float) -> float:
    """c / (2 sqrt(k m)) (-)."""
    return c / (2.0 * math.sqrt(k * m))


def bar(case):
    """The angle bar's inertia figures (models.angle_bar) of the case's parameters."""
    p = case.parameters
    return angle_bar_inertia(p["a"], p["b"], p["m_a"])


def gravity_term_n(case, y1_mm: float) -> float:
    """Eq. (8)'s m_a g lambda_r (N) at the pendulum position ``y1_mm``."""
    p = case.parameters
    return p["m_a"] * p["g"] * ls.lambda_r(1e-3 * y1_mm, bar(case).l, p["r"])


def peak_mm_s(case) -> float:
    """Velocity of the friction peak of eq. (9), the stick threshold (mm/s)."""
    return 1e3 * case.stick_threshold_m_s


def plural(n: int, word: str) -> str:
    """``one plateau``, ``2 plateaus``."""
    return f"one {word}" if n == 1 else f"{n} {word}s"


def plateaus(case) -> str:
    """The sweep's frequency plateaus with their spans, e.g. ``2.46 Hz (0.5–9.5 s)``."""
    return ", ".join(f"{f:.2f} Hz ({a:g}–{b:g} s)" for f, (a, b) in zip(case.sweep_plateaus_hz,
                                                                         case.sweep_plateau_spans_s))


def mechanism(line100, start: str) -> Figures:
    """The ``line-100hz`` row whose mechanism's name starts with ``start``."""
    return Figures(next(m for m in line100["mechanisms"] if m["mechanism"].startswith(start)))


FUNCTIONS = {**{f.__name__: f for f in (pct, belt_mm_s, imbalance_n, weight_n, free_mass_um, mode_hz,
                                        damping_ratio, bar, gravity_term_n, peak_mm_s, mechanism,
                                        plateaus, plural)}, **contrast.FUNCTIONS}


# --- the tables ---------------------------------------------------------------------------------

def readings_table(r: Results) -> str:
    """The reference in both readings beside the rig (``reference-readings``)."""
    m = r["readings"]
    rows = [("reference, project reading", "project"), ("reference, literal (as printed)", "literal"),
            ("rig (rigid frame, exact geometry)", "rig")]
    head = ("| source | stick-slip fundamental (Hz) | mean cycle amplitude (mm) | stick fraction | static y1 (mm) "
            "| mean N (N) |\n| --- | --- | --- | --- | --- | --- |")
    return head + "".join(
        f"\n| {label} | {m[k]['block_dominant_hz']:.3f} | {m[k]['block_mean_cycle_amplitude_mm']:.3f} | "
        f"{m[k]['stick_fraction']:.3f} | {m[k]['static_y1_mm']:.2f} | {m[k]['mean_normal_force_N']:.3f} |"
        for label, k in rows)


MECHANISM_LABELS = {"normal-force modulation: imbalance x3 (r_un x3)": "normal-force modulation: imbalance x3"}


def mechanisms_table(r: Results) -> str:
    """The 100 Hz mechanisms tried on case 2 (``line-100hz``)."""
    head = ("| mechanism | pendulum laser (dB) | pendulum, noise-free (dB) | block, noise-free (dB) | arm / block at "
            "100 Hz (nm) | contact lost | stick-slip (Hz) | stick fraction | exciter (Hz) |\n"
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    return head + "".join(
        f"\n| {MECHANISM_LABELS.get(m['mechanism'], m['mechanism'])} | {m['arm_laser_100hz_db']:.1f} | "
        f"{m['arm_clean_100hz_db']:.1f} | {m['block_clean_100hz_db']:.1f} | "
        f"{1e3 * m['arm_x_100hz_amplitude_um']:.1f} / {1e3 * m['block_x_100hz_amplitude_um']:.1f} | "
        f"{100 * m['contact_lost_fraction']:.0f} % | {m['block_dominant_hz']:.2f} | {m['stick_fraction']:.2f} | "
        f"{m['rotor_frequency_hz']:.1f} |"
        for m in r["line100"]["mechanisms"])


TABLES = {"readings": readings_table, "mechanisms": mechanisms_table, **contrast.TABLES}

PAGE = Page("lab_stand", "docs/findings_lab_stand.md", STUDIES, TABLES, FUNCTIONS,
            figures={"docs/figures/line_100hz.png": ("line100", "line_100hz.png")})
