"""Fig. 4 of the lab-stand paper: bifurcation diagrams of the block over k1, the simplified
model (belt speed prescribed, blue) and the full model (DC motor with friction feedback, red).

Run: ``python scenarios/fig4_bifurcation.py [OUT_DIR] [--quick | --settled] [--paper-resolution]``; writes
bifurcation.png, bifurcation.parquet, sweep.parquet, run.rrd and summary.json into
OUT_DIR/fig4-bifurcation (default OUT_DIR: runs/scenarios). Ctrl-C keeps the points done; the
same command resumes. ``--settled``: 120 s per value with 80 s dropped (101 values), because
the rig's stick-slip orbit has not settled after the paper's 15 s (docs/findings_bifurcation.md).
"""
import sys
from pathlib import Path

from rig import experiments

# Set-up of sec. 3: k1 from 83 to 88 N/m, 40 s per value, the first 15 s dropped; a Poincaré
# point is x1 whenever the block's acceleration crosses zero from above. Table 1 for the rest.
# Not given by the paper for this study: the belt speed (Table 2's pulley, 7.2 deg/s = 12.6 mm/s)
# and the exciter (off).
SETUP = {"k1_min": 83.0, "k1_max": 88.0, "t_transient": 15.0, "omega_p": 7.2, "omega_un": 0.0}
DURATION_S = 40.0
K1_COUNT = {"default": 201, "paper": 5001}   # the paper steps k1 by 0.001 N/m: hours on 2 cores
SETTLED = {"duration_s": 120.0, "t_transient": 80.0, "k1_count": 101}

if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    quick = "--quick" in sys.argv
    settings = dict(SETUP, k1_count=K1_COUNT["paper" if "--paper-resolution" in sys.argv else "default"])
    if quick:  # 11 values of 10 s, 5 s dropped
        settings = {k: v for k, v in settings.items() if k not in ("k1_count", "t_transient")}
    duration = None if quick else DURATION_S
    if "--settled" in sys.argv:
        settings.update(t_transient=SETTLED["t_transient"], k1_count=SETTLED["k1_count"])
        duration = SETTLED["duration_s"]
    out = Path(args[0] if args else "runs/scenarios")
    s = experiments.run("fig4-bifurcation", settings, duration=duration, out=out, quick=quick).summary
    for name, m in s["models"].items():
        slip = m["slip"]
        end = slip["irregular_k1_max_n_m"]
        print(f"{name:>10}: periods over k1 {slip['k1_count_by_period']}, last irregular k1 "
              f"{'none' if end is None else f'{end:.3f}'} N/m, longest irregular run {slip['longest_irregular_run_n_m']} "
              f"N/m (paper: chaos ends at {m['paper_chaos_end_n_m']} N/m)")
    print(f"{s['cost']['points']} simulations, {s['cost']['points_per_s']:.2f} points/s")
