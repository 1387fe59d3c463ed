"""Table 2, case 6 (Fig. 12 of the lab-stand paper): pendulum observed, forcing on, linear sweep
of the belt drive.

Run: ``python scenarios/table2_case6.py [--out DIR] [--quick] [--set NAME=VALUE]``; writes run.rrd,
figure.png, signals.parquet and summary.json into a new folder DIR/case6/<time>[-quick][-changes]/
(DIR/case6/latest points to it; default DIR: runs). ``rig show case6`` lists the set-up.
"""
from _run import main

from rig.lab_stand.cases import report_line

# Set-up: the pendulum J is watched during the same linear sweep 7.2 deg/s -> 0 in 20 s, with the
# imbalance rotor on the block running near 12,000 rpm (200 Hz).
# Table 1 holds the rest. The experiment case6 is this set-up: the script changes nothing in it.
if __name__ == "__main__":
    main("case6", {}, report_line)
