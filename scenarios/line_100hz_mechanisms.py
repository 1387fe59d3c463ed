"""The mechanisms tried for the weak 100 Hz line of Fig. 8 (pendulum, exciter on).

Set-up: Table 2 case 2 on the default frame, once as it is and once per mechanism: a second
rotor at 201 Hz (half the imbalance each), the imbalance x3 and x6 (the normal force swings,
then the contact bounces), a 100 Hz ripple of the exciter motor's torque, a 100 Hz frame mode;
10 s each. docs/findings_lab_stand.md reads the table.

Run: ``python scenarios/line_100hz_mechanisms.py [--out DIR] [--quick] [--set NAME=VALUE]``.
"""
from _run import main


def report(s) -> str:
    rows = s["measured"]["mechanisms"]
    return "; ".join(f"{r['mechanism']}: laser {r['arm_laser_100hz_db']:.1f} dB, noise-free "
                     f"{r['arm_clean_100hz_db']:.1f} dB" for r in rows)


if __name__ == "__main__":
    main("line-100hz", {}, report)
