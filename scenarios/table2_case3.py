"""Table 2, case 3 (Fig. 9 of the lab-stand paper): block observed, forcing off, constant belt
drive.

Run: ``python scenarios/table2_case3.py [--out DIR] [--quick] [--set NAME=VALUE]``; writes run.rrd,
figure.png, signals.parquet and summary.json into a new folder DIR/case3/<time>[-quick][-changes]/
(DIR/case3/latest points to it; default DIR: runs). ``rig show case3`` lists the set-up.
"""
from _run import main

from rig.lab_stand.cases import report_line

# Set-up: the self-excited block m on the belt, held by the flat springs k1 and k2, is watched by its
# laser; the exciter stays off; the belt pulley turns at a constant 7.2 deg/s.
# Table 1 holds the rest. The experiment case3 is this set-up: the script changes nothing in it.
if __name__ == "__main__":
    main("case3", {}, report_line)
