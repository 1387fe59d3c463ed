"""Table 2, case 3 (Fig. 9 of the lab-stand paper): block observed, forcing off,
constant belt drive.

Run: ``python scenarios/table2_case3.py [--out DIR] [--quick] [--set NAME=VALUE]``; writes run.rrd,
figure.png, signals.parquet and summary.json into DIR/case3 (default DIR: runs).
"""
from _run import main

from rig.lab_stand.cases import Table2Case, experiment

# Set-up: the self-excited block m on the belt, held by the flat springs k1 and k2, is watched by its
# laser; the exciter stays off; the belt pulley turns at a constant 7.2 deg/s.
CASE = Table2Case(number=3, figure=9, observed="block", forcing=False, sweep=False)

main(experiment(CASE), {},
     lambda s: f"stick-slip fundamental {s['measured']['block_dominant_hz']:.2f} Hz (paper ~4 Hz), "
               f"mean stick {1e3 * s['measured']['mean_stick_s']:.0f} ms, "
               f"block amplitude {s['measured']['block_mean_cycle_amplitude_mm']:.3f} mm")
