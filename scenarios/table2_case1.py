"""Table 2, case 1 (Fig. 7 of the lab-stand paper): pendulum observed, forcing off,
constant belt drive.

Run: ``python scenarios/table2_case1.py [--out DIR] [--quick] [--set NAME=VALUE]``; writes run.rrd,
figure.png, signals.parquet and summary.json into DIR/case1 (default DIR: runs).
"""
from _run import main

from rig.lab_stand.cases import Table2Case, experiment

# Set-up: the angle-body pendulum J, coupled to the block by the soft springs k2 and k3, is watched by its laser;
# the exciter on the block stays off; the stepper turns the belt pulley at a constant 7.2 deg/s.
CASE = Table2Case(number=1, figure=7, observed="pendulum", forcing=False, sweep=False)

main(experiment(CASE), {},
     lambda s: f"stick-slip fundamental {s['measured']['block_dominant_hz']:.2f} Hz (paper ~4 Hz), "
               f"mean stick {1e3 * s['measured']['mean_stick_s']:.0f} ms, "
               f"block amplitude {s['measured']['block_mean_cycle_amplitude_mm']:.3f} mm")
