"""How the exciter's 200 Hz line in the pendulum laser depends on the frame's mount mode.

Set-up: Table 2 case 2 (pendulum laser, exciter on at 200 Hz) and case 1 (exciter off, the
control) on a 2 kg frame whose mount has the same mode in x and y, swept from 100 to 400 Hz in
25 Hz steps (damping ratio 0.05); 10 s each, on all cores (Ctrl-C keeps finished points).
docs/lab_stand_frame.md reads the figure.

Run: ``python scenarios/frame_mode_sweep.py [--out DIR] [--quick] [--set NAME=VALUE]``.
"""
from _run import main


def report(s) -> str:
    m = s["measured"]
    levels = ", ".join(f"{f:g} Hz: {a:.1f}/{b:.1f} dB" for f, a, b in zip(
        m["mode_hz"], m["exciter_on"]["arm_laser_200hz_db"], m["exciter_off"]["arm_laser_200hz_db"]))
    return (f"pendulum laser, 200 Hz line above floor, exciter on/off -- {levels}; target met at "
            f"{m['modes_meeting_target_hz']} Hz")


if __name__ == "__main__":  # the sweep starts worker processes that import this file
    main("frame-mode-sweep", {}, report)
