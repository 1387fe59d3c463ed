"""The regimes of a Fig. 4 run as a Markdown table: how many k1 are period 1, 2, 3, 4, longer
or irregular in each model's slip-onset section, the longest irregular run, where chaos is
entered from period 1 and left into it, against the paper's end of chaos.

Run: ``python scenarios/fig4_regimes.py RUN_DIR`` (a folder of ``rig run fig4-bifurcation``,
e.g. ``runs/fig4-bifurcation/latest``); prints the table that docs/findings_bifurcation.md
shows for the paper-resolution run.
"""
import argparse
import json
from pathlib import Path

from rig.findings.bifurcation import regimes_table


def table(summary: dict) -> str:
    """Markdown rows per model from a fig4-bifurcation summary.json, and a line on cost and check."""
    m = summary["measured"]
    rows = [regimes_table(m)]
    cost, check = m["cost"], m.get("engine_check", {})
    note = (f"{cost['points']} simulations of {m['setup']['duration_s']:g} s on the {m.get('engine', 'exudyn')} "
                f"engine: sweep {cost['sweep_wall_s']:.0f} s wall ({cost['points_per_s']:.1f} points/s), run "
                f"{summary['wall_time_s']:.0f} s wall with its rig check")
    if check:
        tol = check["tolerance"]
        note += (f"; rig check at {len(check['points'])} k1: pointwise deviation at most "
                    f"{100 * check['max_pointwise_rel']:.2f} % of the x1 range over {check['compare_s']:g} s, section "
                    f"ranges at most {100 * check['max_section_range_rel']:.1f} % (tolerance "
                    f"{100 * tol['pointwise_rel']:g} % / {100 * tol['section_range_rel']:g} %: "
                    f"{'within' if check['all_within_tolerance'] else 'NOT within'})")
    return "\n".join(rows + ["", note + "."])


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", type=Path, help="a fig4-bifurcation run folder")
    print(table(json.loads((ap.parse_args().run / "summary.json").read_text())))
