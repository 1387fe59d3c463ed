"""Table 2, case 6 (Fig. 12 of the lab-stand paper): pendulum observed, forcing on,
linear sweep of the belt drive.

Run: ``python scenarios/table2_case6.py [--out DIR] [--quick] [--set NAME=VALUE]``; writes run.rrd,
figure.png, signals.parquet and summary.json into DIR/case6 (default DIR: runs).
"""
from _run import main

from rig.lab_stand.cases import Table2Case, experiment

# Set-up: the pendulum J is watched during the same linear sweep 7.2 deg/s -> 0 in 20 s, with the
# imbalance rotor on the block running near 12,000 rpm (200 Hz).
CASE = Table2Case(number=6, figure=12, observed="pendulum", forcing=True, sweep=True)

main(experiment(CASE), {},
     lambda s: f"stick-slip fundamental {s['measured']['block_dominant_hz']:.2f} Hz (paper ~4 Hz), "
               f"mean stick {1e3 * s['measured']['mean_stick_s']:.0f} ms, "
               f"block amplitude {s['measured']['block_mean_cycle_amplitude_mm']:.3f} mm")
