"""Table 2, case 2 (Fig. 8 of the lab-stand paper): pendulum observed, forcing on,
constant belt drive.

Run: ``python scenarios/table2_case2.py [--out DIR] [--quick] [--set NAME=VALUE]``; writes run.rrd,
figure.png, signals.parquet and summary.json into DIR/case2 (default DIR: runs).
"""
from _run import main

from rig.lab_stand.cases import Table2Case, experiment

# Set-up: the same pendulum J is watched while the imbalance rotor on the block runs near 12,000 rpm
# (a small-amplitude 200 Hz forcing); the belt pulley turns at a constant 7.2 deg/s.
CASE = Table2Case(number=2, figure=8, observed="pendulum", forcing=True, sweep=False)

main(experiment(CASE), {},
     lambda s: f"stick-slip fundamental {s['measured']['block_dominant_hz']:.2f} Hz (paper ~4 Hz), "
               f"mean stick {1e3 * s['measured']['mean_stick_s']:.0f} ms, "
               f"block amplitude {s['measured']['block_mean_cycle_amplitude_mm']:.3f} mm")
