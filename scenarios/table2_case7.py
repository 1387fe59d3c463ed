"""Table 2, case 7 (Fig. 13 of the lab-stand paper): block observed, forcing off, linear sweep
of the belt drive.

Run: ``python scenarios/table2_case7.py [--out DIR] [--quick] [--set NAME=VALUE]``; writes run.rrd,
figure.png, signals.parquet and summary.json into a new folder DIR/case7/<time>[-quick][-changes]/
(DIR/case7/latest points to it; default DIR: runs). ``rig show case7`` lists the set-up.
"""
from _run import main

from rig.lab_stand.cases import report_line

# Set-up: the block m is watched by its laser while the pulley speed falls linearly from 7.2 deg/s to 0
# in 20 s; the exciter stays off.
# Table 1 holds the rest. The experiment case7 is this set-up: the script changes nothing in it.
if __name__ == "__main__":
    main("case7", {}, report_line)
