"""Each sec. 5 study under every reading of Table 1's units (:mod:`models.lugre_readings`).

:func:`study_with_readings` runs a study as asked, then once per reading (the
reading's ``Fn``, ``sigma1`` and, for a shaft load, ``m`` put onto the request's parameters)
and adds to the result the table ``measured["readings"]``: for each statement of the paper
the paper's value, the rig's value under each reading and the readings that match it (by the
criterion written next to it), a figure ``readings.png`` and one printed note per statement.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from models.friction_materials import lugre_from_set
from models.lugre_readings import READINGS, apply_reading, presliding_ratio_bound
from models.parameters import ParameterError
from rig.lugre import studies
from rig.lugre.parameters import SPEEDS
from rig.study import RunRequest, StudyResult


@dataclass(frozen=True)
class Claim:
    """A statement of the paper: its value, how to read the rig's value, when they match."""

    label: str
    paper: object
    value: callable          # measured dict -> number, list or bool (None: not measured)
    matches: callable        # (value, paper) -> bool
    criterion: str


def _within(factor):
    return lambda v, p: v is not None and p / factor <= v <= p * factor


def _range_within(tol):
    return lambda v, p: v is not None and all(abs(a - b) <= tol for a, b in zip(v, p))


def _same(v, p):
    return v is not None and bool(v) == bool(p)


def _presliding_ratio(m):
    return m["max_displacement_um_alpha0.9_100rpm"] / m["max_displacement_um_alpha0.1_100rpm"]


CLAIMS = {
    "lugre-transient": [
        Claim("lower speed: higher friction", True, lambda m: m["lower_speed_higher_friction"], _same, "same"),
        Claim("lower speed: slower settling", True, lambda m: m["lower_speed_slower_settling"], _same, "same"),
        Claim("2 % settling at 0.1 m/s [ms]", "not stated",
              lambda m: 1e3 * m["speeds"]["0.1"]["settling_time_2pct_s"], lambda v, p: False,
              "no value in the text")],
    "lugre-presliding": [
        Claim("max x, alpha 0.1, 100 rpm [mm]", 0.075,
              lambda m: m["max_displacement_um_alpha0.1_100rpm"] / 1e3, _within(1.25), "within x1.25"),
        Claim("max x, alpha 0.9, 100 rpm [mm]", 0.3,
              lambda m: m["max_displacement_um_alpha0.9_100rpm"] / 1e3, _within(1.25), "within x1.25"),
        Claim("ratio alpha 0.9 / 0.1", 4.0, _presliding_ratio, _within(1.25),
              f"within x1.25 (LuGre bound: >= 9, quasi-static {presliding_ratio_bound(0.1, 0.9):.2f})"),
        Claim("loops closed", True, lambda m: m["all_loops_closed"], _same, "same")],
    "lugre-hysteresis": [
        Claim("mu range, v = 0.1, 100 rpm", [0.12, 0.17], lambda m: m["runs"]["v=0.1,rpm=100"]["mu_range"],
              _range_within(0.015), "ends within 0.015"),
        Claim("mu range, v = 0.3, 100 rpm", [0.04, 0.16], lambda m: m["runs"]["v=0.3,rpm=100"]["mu_range"],
              _range_within(0.015), "ends within 0.015"),
        Claim("loop width in mu, v = 0.1, 100 rpm", "visible (>= 0.005)",
              lambda m: m["runs"]["v=0.1,rpm=100"]["loop_width_mu"], lambda v, p: v is not None and v >= 0.005,
              ">= 0.005 (a tenth of the mu range)"),
        Claim("width grows with v", True, lambda m: m["width_grows_with_v_at_100rpm"], _same, "same"),
        Claim("width grows with rpm", True, lambda m: m["width_grows_with_rpm_at_v0.1"], _same, "same")],
    "lugre-breakaway": [
        Claim("break-away falls with force rate", True, lambda m: m["ramp_breakaway_falls_with_rate"],
              _same, "same (first / last ramp run)"),
        Claim("break-away coefficient, last / first rate", "< 1",
              lambda m: m["ramp_breakaway_last_over_first"], lambda v, p: v is not None and v < 0.95,
              "< 0.95"),
        Claim("pure sliding from [N/s], v = 0.1 m/s", 100.0,
              lambda m: m["critical"]["0.1"]["lowest_rate_pure_sliding_N_per_s"], _within(3.0),
              "within x3 (the rates are a x3.2 grid)")],
    "lugre-dynamic-response": [
        Claim("PSD peak at 100 rpm [Hz]", 1.67, lambda m: m["runs"]["100"]["psd_peak_Hz"], _within(1.02),
              "within 2 %"),
        Claim("velocity larger at 100 than 300 rpm", True,
              lambda m: m["velocity_larger_at_100_than_300rpm"], _same, "same")],
}


def breakaway_readings_measure(req: RunRequest) -> dict:
    """The break-away study's figures for one reading, cheap enough for heavy loads: the ramp
    test at the study's rates and the pull test at 0.1 m/s, each rate run only if its ramp
    (2 Fs / rate) lasts at most ``t_cap`` s (60 s; 20 s with --quick), else listed as not run."""
    ps = req.params
    model = lugre_from_set(ps)
    t_cap = 20.0 if req.quick else 60.0
    rates = np.geomspace(ps["rate_min"], ps["rate_max"], 4 if req.quick else int(ps["n_rates"]))
    run_rates = [float(r) for r in rates if 2.0 * model.Fs / r <= t_cap]
    ramp = [studies._ramp_run(model, ps["m"], r, req.quick) for r in run_rates]
    pull = [studies._pull_run(model, ps, SPEEDS[0], r, req.quick)[0] for r in run_rates]
    br = [r["breakaway_force_N"] for r in ramp]
    sliding = [r["rate_N_per_s"] for r in pull if not r["stick_slip"]]
    return {"rates_run_N_per_s": run_rates,
            "rates_not_run_N_per_s": [float(r) for r in rates if float(r) not in run_rates],
            "ramp_breakaway_mu": [b / ps["Fn"] for b in br],
            "ramp_breakaway_falls_with_rate": bool(br[0] > br[-1]) if len(br) >= 2 else None,
            "ramp_breakaway_last_over_first": br[-1] / br[0] if len(br) >= 2 else None,
            "critical": {"0.1": {"lowest_rate_pure_sliding_N_per_s": min(sliding) if sliding else None}}}


def _measure(name: str, study, req: RunRequest) -> dict:
    if name == "lugre-breakaway":
        return breakaway_readings_measure(req)
    return study(req).measured


def _value(claim: Claim, measured: dict):
    try:
        v = claim.value(measured)
    except (KeyError, TypeError, ZeroDivisionError):
        return None
    if isinstance(v, (list, tuple)):
        return [float(x) for x in v]
    return v if isinstance(v, (bool, type(None))) else float(v)


def readings_table(name: str, study, req: RunRequest, main: dict) -> dict:
    """The claims of study ``name`` under the request as asked (``"as run"``, from ``main``,
    its measured dict) and under every reading (the study run again)."""
    values = {"as run": main}
    for i, reading in enumerate(READINGS):
        req.progress(i / len(READINGS), f"reading {reading}")
        sub = replace(req, params=apply_reading(req.params, reading).updated(readings=0),
                      progress=lambda f, m="": None)
        values[reading] = _measure(name, study, sub)
    rows = []
    for claim in CLAIMS[name]:
        vals = {k: _value(claim, m) for k, m in values.items()}
        match = [k for k in READINGS
                 if claim.paper != "not stated" and claim.matches(vals[k], claim.paper)]
        rows.append({"statement": claim.label, "paper": claim.paper, "criterion": claim.criterion,
                     "values": vals, "matching_readings": match})
    extra = {k: {kk: vv for kk, vv in m.items() if kk.startswith("rates_")}
             for k, m in values.items() if name == "lugre-breakaway" and k != "as run"}
    return {"readings": {k: apply_reading(req.params, k).differences(req.params) for k in READINGS},
            "rows": rows, **({"breakaway_rates": extra} if extra else {})}


def _fmt(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, list):
        return "-".join(_fmt(x) for x in v)
    if isinstance(v, float):
        return f"{v:.3g}" if math.isfinite(v) else str(v)
    return str(v)


def table_lines(table: dict) -> list[str]:
    """One printable line per statement: paper, each reading's value, the matching readings."""
    return [f"readings | {r['statement']}: paper {_fmt(r['paper'])}; "
            + "; ".join(f"{k} {_fmt(v)}" for k, v in r["values"].items())
            + f" | matches ({r['criterion']}): {', '.join(r['matching_readings']) or 'none'}"
            for r in table["rows"]]


def table_markdown(table: dict) -> str:
    """The table as markdown (docs/findings_lugre.md): one row per statement, ``*`` = match."""
    cols = list(table["rows"][0]["values"])
    lines = ["| statement | paper | " + " | ".join(f"`{c}`" for c in cols) + " | criterion |",
             "| --- " * (len(cols) + 3) + "|"]
    for r in table["rows"]:
        cells = [_fmt(v) + (" *" if k in r["matching_readings"] else "") for k, v in r["values"].items()]
        lines.append(f"| {r['statement']} | {_fmt(r['paper'])} | " + " | ".join(cells) + f" | {r['criterion']} |")
    return "\n".join(lines)


def readings_figure(table: dict, title: str):
    """The table as a figure: statements down, paper and readings across, matches marked."""
    import matplotlib.pyplot as plt

    cols = ["paper", *table["rows"][0]["values"]]
    cells = [[_fmt(r["paper"])] + [_fmt(v) + (" *" if k in r["matching_readings"] else "")
                                   for k, v in r["values"].items()] for r in table["rows"]]
    fig, ax = plt.subplots(figsize=(2.0 + 1.55 * len(cols), 0.9 + 0.42 * len(cells)))
    ax.axis("off")
    tab = ax.table(cellText=cells, rowLabels=[r["statement"] for r in table["rows"]],
                   colLabels=[c.replace("-", "-\n", 1) if len(c) > 12 else c for c in cols],
                   loc="center", cellLoc="center")
    tab.auto_set_font_size(False)
    tab.set_fontsize(7)
    tab.scale(1.0, 1.6)
    ax.set_title(f"{title}\nunder each reading of Table 1's units (* = matches the paper)", fontsize=9)
    fig.tight_layout()
    return fig


def study_with_readings(name: str, study, req: RunRequest) -> StudyResult:
    """The study ``name`` (the function ``study``) run as ``req`` asks, followed by its readings
    table (see module doc) unless the parameter ``readings`` is 0."""
    if req.params["readings"] not in (0.0, 1.0):
        raise ParameterError(f"readings = {req.params['readings']:g} must be 0 (off) or 1 (on)")
    result = study(req)
    if req.params["readings"] == 0:
        return result
    table = readings_table(name, study, req, result.measured)
    result.measured["readings"] = table
    result.figures["readings"] = lambda: readings_figure(table, result.title)
    result.notes.extend(table_lines(table))
    return result
