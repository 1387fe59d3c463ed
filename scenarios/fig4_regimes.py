"""The classes of a Fig. 4 run as a Markdown table: per model the k1 by class (period p,
chaotic, quasi-periodic, transient), the widest chaotic bands, the exponent of the chaotic
points, the end of chaos nearest the paper's, and a line on cost and the engine check.

Run: ``python scenarios/fig4_regimes.py RUN_DIR`` (a folder of ``rig run fig4-bifurcation``,
e.g. ``runs/fig4-bifurcation/latest``); prints the table that docs/findings_bifurcation.md
shows for its run.
"""
import argparse
import json
from pathlib import Path

from rig.findings.bifurcation import classes_markdown


def table(summary: dict) -> str:
    """Markdown rows per model from a fig4-bifurcation summary.json, and a line on cost and check."""
    m = summary["measured"]
    cost, check = m["cost"], m.get("engine_check") or {}
    note = (f"{cost['points']} points of at most {m['setup']['duration_s']:g} s on the {m.get('engine', 'exudyn')} "
            f"engine (mean simulated {cost['mean_simulated_s']:.0f} s): sweep {cost['sweep_wall_s']:.0f} s wall, run "
            f"{summary['wall_time_s']:.0f} s wall with its rig check")
    if check.get("points"):
        note += (f"; rig check at {len(check['points'])} k1: x1 within {check['max_x1_um']:.3f} um over "
                 f"{check['compare_s']:g} s, the same class at {check['same_class']} of {check['compared']}")
    return classes_markdown(m) + "\n\n" + note + "."


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", type=Path, help="a fig4-bifurcation run folder")
    print(table(json.loads((ap.parse_args().run / "summary.json").read_text())))
