"""Table 2, case 4 (Fig. 10 of the lab-stand paper): block observed, forcing on, constant belt
drive.

Run: ``python scenarios/table2_case4.py [--out DIR] [--quick] [--set NAME=VALUE]``; writes run.rrd,
figure.png, signals.parquet and summary.json into a new folder DIR/case4/<time>[-quick][-changes]/
(DIR/case4/latest points to it; default DIR: runs). ``rig show case4`` lists the set-up.
"""
from _run import main

from rig.lab_stand.cases import report_line

# Set-up: the block m is watched by its laser while the imbalance rotor on it runs near 12,000 rpm
# (omega_un = 1256.6 rad/s, 200 Hz); the belt pulley turns at a constant 7.2 deg/s.
# Table 1 holds the rest. The experiment case4 is this set-up: the script changes nothing in it.
if __name__ == "__main__":
    main("case4", {}, report_line)
