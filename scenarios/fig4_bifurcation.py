"""Fig. 4 of the lab-stand paper: bifurcation diagrams of the block over k1, the simplified
model (belt speed prescribed, blue) and the full model (DC motor with friction feedback, red).

Run: ``python scenarios/fig4_bifurcation.py [--out DIR] [--quick] [--set NAME=VALUE]``; writes
bifurcation.png, bifurcation.parquet, sweep.parquet, run.rrd and summary.json into a new folder
DIR/fig4-bifurcation/<time>[-quick][-changes]/ (default DIR: runs). Ctrl-C keeps the points
done (in DIR/fig4-bifurcation/.cache); the same command resumes. ``--quick``: 11 values of 10 s,
5 s dropped. The paper's resolution: ``--set k1_count=5001 --set engine=batched`` (12 min on 2 cores;
the Exudyn rig would take hours). The settled
variant of docs/findings_bifurcation.md (the rig's orbit has not settled after the paper's 15 s):
``rig run fig4-bifurcation --duration 120 --set t_transient=80 --set k1_count=101``.
"""
from _run import main

# Set-up of sec. 3: k1 from 83 to 88 N/m (201 values), 40 s per value, the first 15 s dropped; a
# Poincaré point is x1 whenever the block's acceleration crosses zero from above; both models
# (option model = simplified and full). Table 1 for the rest. Not given by the paper for this
# study: the belt speed (Table 2's pulley, 7.2 deg/s = 12.6 mm/s) and the exciter (off).
# The experiment fig4-bifurcation is this set-up: the script changes nothing in it.


def report(s: dict) -> str:
    """Per model: periods over k1, the last irregular k1, against the paper's end of chaos."""
    m = s["measured"]
    lines = []
    for name, mm in m["models"].items():
        slip = mm["slip"]
        end = slip["irregular_k1_max_n_m"]
        lines.append(f"{name:>10}: periods over k1 {slip['k1_count_by_period']}, last irregular k1 "
                     f"{'none' if end is None else f'{end:.3f}'} N/m, longest irregular run "
                     f"{slip['longest_irregular_run_n_m']} N/m (paper: chaos ends at {mm['paper_chaos_end_n_m']} N/m)")
    cost = m["cost"]
    rate = f"{cost['points_per_s']:.2f} points/s" if cost["computed"] else "all resumed from the checkpoint"
    lines.append(f"{cost['points']} simulations, {rate}")
    return "\n".join(lines)


if __name__ == "__main__":  # the sweep's worker processes import this file
    main("fig4-bifurcation", {}, report)
