"""docs/findings_lugre.md: the sec. 5 studies of paper 002 (each under every reading of Table 1's
units), the what-ifs of the statements table, LuGre against the static law, and the linings.

Study keys: ``stribeck``, ``transient``, ``presliding``, ``hysteresis``, ``breakaway``, ``dynamic``,
``vs_stribeck``, ``linings`` (the experiments at their defaults), ``presliding_fn380``,
``hysteresis_soft`` and ``breakaway_canudas`` (one changed value each, without the readings).
Full resolution only: the quick studies cost about 30 s of CPU.
"""
from __future__ import annotations

from functools import partial

from models.lugre_readings import presliding_ratio_bound
from rig.findings.core import Page, Results, Study, span
from rig.lugre.readings import table_markdown

CANUDAS_1995 = {"sigma1": 316.2, "sigma2": 0.4, "Fc": 1.0, "Fs": 1.5, "vs": 0.001}
STUDIES = (Study("stribeck", "lugre-stribeck-curves"), Study("transient", "lugre-transient"),
           Study("presliding", "lugre-presliding"), Study("hysteresis", "lugre-hysteresis"),
           Study("breakaway", "lugre-breakaway"), Study("dynamic", "lugre-dynamic-response"),
           Study("vs_stribeck", "lugre-vs-stribeck"), Study("linings", "lugre-linings"),
           # the what-ifs of the statements table, each as asked only (no readings)
           Study("presliding_fn380", "lugre-presliding", {"Fn": 380.0, "readings": 0}),
           Study("hysteresis_soft", "lugre-hysteresis", {"sigma0": 100.0, "readings": 0}),
           Study("breakaway_canudas", "lugre-breakaway", {**CANUDAS_1995, "readings": 0}))
READING_STUDIES = ("transient", "presliding", "hysteresis", "breakaway", "dynamic")


# --- what the prose's expressions may call -------------------------------------------------------

def nice(x: float) -> str:
    """Two significant digits without an exponent: ``3.2``, ``32``, ``100``."""
    return f"{float(f'{x:.2g}'):g}"


def names(values) -> str:
    """``NU, NBR``."""
    return ", ".join(values)


def run_values(study, field: str, scale: float = 1.0) -> list:
    """``field`` of every run of a study (``runs`` mapping), times ``scale``."""
    return [scale * run[field] for run in study.runs.values()]


def _drift_pct(run: dict) -> float:
    """Drift of a run's last cycle in percent of its largest displacement."""
    return 100 * run["drift_per_cycle_m"] / run["max_displacement_m"]


def drift_pct(presliding) -> list:
    """Drift of the last cycle in percent of the run's largest displacement, per run."""
    return [_drift_pct(r) for r in presliding.runs.values()]


def largest_drift(presliding) -> str:
    """The run (``alpha = 0.9, 100 rpm``) with the largest relative drift."""
    key = max(presliding.runs, key=lambda k: _drift_pct(presliding.runs[k]))
    return key.replace("=", " = ").replace(",", ", ")


def ratio_01_09(presliding) -> float:
    """Max displacement at alpha = 0.9 over alpha = 0.1, 100 rpm."""
    return (presliding.runs["alpha=0.9,rpm=100"].max_displacement_m
            / presliding.runs["alpha=0.1,rpm=100"].max_displacement_m)


def quasi_static_ratio() -> float:
    """LuGre's quasi-static pre-sliding ratio of alpha = 0.9 over 0.1, for any parameters."""
    return presliding_ratio_bound(0.1, 0.9)


def ramp_at(breakaway, field: str = "breakaway_force_N") -> str:
    """``field`` of each ramp run at its rate: ``1.485 N at 0.1, ...``."""
    return ", ".join(f"{r[field]:.3g} at {nice(r['rate_N_per_s'])}" for r in breakaway.ramp)


def pull_first_peaks(breakaway) -> list:
    """The first friction peak (N) of every pull-test run."""
    return [r["first_peak_friction_N"] for runs in breakaway.pull.values() for r in runs]


def reading(study, statement: str, name: str):
    """The value of ``statement`` (a row of the readings table, by its start) under reading ``name``."""
    row = next(r for r in study.readings.rows if r["statement"].startswith(statement))
    return row["values"][name]


def readings_span(study, statement: str, names_: str, fmt: str = ".3g", scale: float = 1.0) -> str:
    """The range of a statement's values under the comma-separated readings ``names_``, ``a-b``."""
    return span([scale * reading(study, statement, n) for n in names_.split(",")], fmt, "-")


def first_rate(breakaway, name: str) -> float:
    """The lowest force rate (N/s) that reading ``name`` runs in the break-away study."""
    return min(breakaway.readings.breakaway_rates[name].rates_run_N_per_s)


FUNCTIONS = {f.__name__: f for f in (nice, names, run_values, drift_pct, largest_drift, ratio_01_09,
                                     quasi_static_ratio, ramp_at, pull_first_peaks, reading, readings_span,
                                     first_rate)} | {"span": partial(span, sep="-")}   # this page writes a-b


# --- the tables ----------------------------------------------------------------------------------

def _speeds(values) -> str:
    return ", ".join(f"{v:.3f}" for v in values) + " m/s" if values else "none"


def linings_table(r: Results) -> str:
    """Per lining: where steady sliding is linearly unstable, where stick-slip was seen, and the
    largest friction-torque swing over the speeds."""
    rows = []
    for name, lining in r["linings"]["linings"].items():
        band = lining["unstable_sliding_speeds_m_s"]
        seen = [x["journal_speed_m_s"] for x in lining["runs"] if x["stick_slip"]]
        swing = max(x["torque_ptp_Nm"] for x in lining["runs"])
        rows.append(f"| {name} | {f'{band[0]:.3f}-{band[1]:.3f} m/s' if band else 'none'} | {_speeds(seen)} | "
                    f"{1e3 * swing:.{1 if swing > 1e-3 else 2}f} mN m |")
    head = "| lining | steady sliding linearly unstable (c + dF/dv < 0) | stick-slip seen at | largest torque swing |"
    return head + "\n| --- | --- | --- | --- |\n" + "\n".join(rows)


def creep_speeds(linings, name: str) -> str:
    """The journal speeds (m/s) below the first stick-slip of lining ``name``, as ``a-b``."""
    runs = linings.linings[name]["runs"]
    first = next(i for i, x in enumerate(runs) if x["stick_slip"])
    below = [x["journal_speed_m_s"] for x in runs[:first]]
    return f"{below[0]:.2f}-{below[-1]:.2f}" if below else "none"


def readings_table(key: str):
    """The table of study ``key`` under every reading (``measured.readings``)."""
    def table(r: Results) -> str:
        return table_markdown(r[key]["readings"])
    table.__doc__ = f"Study {key!r} under every reading of Table 1's units."
    return table


TABLES = {"linings": linings_table, **{f"readings_{k}": readings_table(k) for k in READING_STUDIES}}
PAGE = Page("lugre", "docs/findings_lugre.md", STUDIES, TABLES, {**FUNCTIONS, "creep_speeds": creep_speeds},
            quick=False)
