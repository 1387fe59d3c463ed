"""Table 2, case 2 (Fig. 8 of the lab-stand paper): pendulum observed, forcing on, constant belt
drive.

Run: ``python scenarios/table2_case2.py [--out DIR] [--quick] [--set NAME=VALUE]``; writes run.rrd,
figure.png, signals.parquet and summary.json into a new folder DIR/case2/<time>[-quick][-changes]/
(DIR/case2/latest points to it; default DIR: runs). ``rig show case2`` lists the set-up.
"""
from _run import main

from rig.lab_stand.cases import report_line

# Set-up: the same pendulum J is watched by its laser while the imbalance rotor on the block runs near
# 12,000 rpm (omega_un = 1256.6 rad/s: a small-amplitude 200 Hz forcing); the belt pulley turns at
# a constant 7.2 deg/s.
# Table 1 holds the rest. The experiment case2 is this set-up: the script changes nothing in it.
if __name__ == "__main__":
    main("case2", {}, report_line)
