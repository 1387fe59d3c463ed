"""Table 2, case 7 (Fig. 13 of the lab-stand paper): block observed, forcing off,
linear sweep of the belt drive.

Run: ``python scenarios/table2_case7.py [--out DIR] [--quick] [--set NAME=VALUE]``; writes run.rrd,
figure.png, signals.parquet and summary.json into DIR/case7 (default DIR: runs).
"""
from _run import main

from rig.lab_stand.cases import Table2Case, experiment

# Set-up: the block m is watched while the pulley speed falls linearly from 7.2 deg/s to 0 in 20 s;
# the exciter stays off.
CASE = Table2Case(number=7, figure=13, observed="block", forcing=False, sweep=True)

main(experiment(CASE), {},
     lambda s: f"stick-slip fundamental {s['measured']['block_dominant_hz']:.2f} Hz (paper ~4 Hz), "
               f"mean stick {1e3 * s['measured']['mean_stick_s']:.0f} ms, "
               f"block amplitude {s['measured']['block_mean_cycle_amplitude_mm']:.3f} mm")
