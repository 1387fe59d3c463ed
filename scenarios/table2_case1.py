"""Table 2, case 1 (Fig. 7 of the lab-stand paper): pendulum observed, forcing off, constant
belt drive.

Run: ``python scenarios/table2_case1.py [--out DIR] [--quick] [--set NAME=VALUE]``; writes run.rrd,
figure.png, signals.parquet and summary.json into a new folder DIR/case1/<time>[-quick][-changes]/
(DIR/case1/latest points to it; default DIR: runs). ``rig show case1`` lists the set-up.
"""
from _run import main

from rig.lab_stand.cases import report_line

# Set-up: the angle-bar pendulum J, coupled to the block by the soft springs k2 and k3, is watched by its
# laser (with its errors: option noise = laser); the exciter on the block stays off (omega_un = 0);
# the stepper turns the belt pulley at a constant 7.2 deg/s (option belt = constant).
# Table 1 holds the rest. The experiment case1 is this set-up: the script changes nothing in it.
if __name__ == "__main__":
    main("case1", {}, report_line)
