"""Table 2, case 4 (Fig. 10 of the lab-stand paper): block observed, forcing on,
constant belt drive.

Run: ``python scenarios/table2_case4.py [--out DIR] [--quick] [--set NAME=VALUE]``; writes run.rrd,
figure.png, signals.parquet and summary.json into DIR/case4 (default DIR: runs).
"""
from _run import main

from rig.lab_stand.cases import Table2Case, experiment

# Set-up: the block m is watched while the imbalance rotor on it runs near 12,000 rpm (200 Hz);
# the belt pulley turns at a constant 7.2 deg/s.
CASE = Table2Case(number=4, figure=10, observed="block", forcing=True, sweep=False)

main(experiment(CASE), {},
     lambda s: f"stick-slip fundamental {s['measured']['block_dominant_hz']:.2f} Hz (paper ~4 Hz), "
               f"mean stick {1e3 * s['measured']['mean_stick_s']:.0f} ms, "
               f"block amplitude {s['measured']['block_mean_cycle_amplitude_mm']:.3f} mm")
