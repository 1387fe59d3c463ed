"""Table 2, case 5 (Fig. 11 of the lab-stand paper): pendulum observed, forcing off, linear
sweep of the belt drive.

Run: ``python scenarios/table2_case5.py [--out DIR] [--quick] [--set NAME=VALUE]``; writes run.rrd,
figure.png, signals.parquet and summary.json into a new folder DIR/case5/<time>[-quick][-changes]/
(DIR/case5/latest points to it; default DIR: runs). ``rig show case5`` lists the set-up.
"""
from _run import main

from rig.lab_stand.cases import report_line

# Set-up: the pendulum J is watched by its laser while the stepper's square-wave frequency is swept down
# so that the pulley speed falls linearly from 7.2 deg/s to 0 in 20 s (option belt = sweep,
# t_sweep = 20 s); the exciter stays off.
# Table 1 holds the rest. The experiment case5 is this set-up: the script changes nothing in it.
if __name__ == "__main__":
    main("case5", {}, report_line)
