"""Fig. 4 of the lab-stand paper: the motion of the block over k1, the simplified model (belt
speed prescribed, blue) and the full model (DC motor with friction feedback, red), each k1
classified by measures (period, chaotic with its Lyapunov exponent, quasi-periodic, transient).

Run: ``python scenarios/fig4_bifurcation.py [--out DIR] [--quick] [--set NAME=VALUE]``; writes
bifurcation.png, bifurcation.parquet, classes.parquet, sweep.parquet, run.rrd and summary.json
into a new folder DIR/fig4-bifurcation/<time>[-quick][-changes]/ (default DIR: runs). Ctrl-C
keeps the points done (in DIR/fig4-bifurcation/.cache); the same command resumes. ``--quick``:
5 k1 per model, at most 30 s each. The batched engine (``--set engine=batched``) solves the
same equations in one compiled loop and checks itself against the rig at sampled k1; its
numbers are on docs/findings_bifurcation.md.
"""
from _run import main

# Set-up of sec. 3: k1 from 83 to 88 N/m (201 values here, the paper's 5001 by --set k1_count),
# both models (option model = simplified and full). The paper ran 40 s per value and dropped
# the first 15 s; here each value runs until its class is decided (at most 240 s, chaos only on
# a stationary record of at least 120 s: docs/chaos_and_periodic_orbits.md). Table 1 for the
# rest. Not given by the paper for this study: the belt speed (Table 2's pulley, 7.2 deg/s =
# 12.6 mm/s) and the exciter (off).
# The experiment fig4-bifurcation is this set-up: the script changes nothing in it.


def report(s: dict) -> str:
    """Per model: the k1 by class, the last chaotic k1, against the paper's end of chaos; cost."""
    m = s["measured"]
    lines = []
    for name, mm in m["models"].items():
        end = mm["chaos_k1_max_n_m"]
        counts = ", ".join(f"{k}: {v}" for k, v in mm["count_by_class"].items())
        lines.append(f"{name:>10}: k1 by class {counts}; last chaotic k1 {'none' if end is None else f'{end:.3f}'} N/m "
                     f"(paper: chaos ends at {mm['paper_chaos_end_n_m']} N/m)")
    cost = m["cost"]
    rate = f"{cost['points_per_s']:.2f} points/s" if cost["computed"] else "all resumed from the checkpoint"
    lines.append(f"{cost['points']} simulations, {rate}")
    return "\n".join(lines)


if __name__ == "__main__":  # the sweep's worker processes import this file
    main("fig4-bifurcation", {}, report)
