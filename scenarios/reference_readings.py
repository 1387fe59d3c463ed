"""The reduced equations (7)-(8) in the project's reading and as printed, beside the rig.

Set-up: Table 2 case 3 (block, exciter off, constant 7.2 deg/s), 10 s, solved by the scipy
reference in both readings (``models.lab_stand.READING``) and by the rig on the rigid frame.

Run: ``python scenarios/reference_readings.py [--out DIR] [--quick] [--set NAME=VALUE]``.
"""
from _run import main


def report(s) -> str:
    m = s["measured"]
    return "; ".join(f"{n}: {m[n]['block_dominant_hz']:.3f} Hz, {m[n]['block_mean_cycle_amplitude_mm']:.3f} mm"
                     for n in ("project", "literal", "rig")) + (
        f"; literal vs project {m['literal_vs_project_percent']['block_dominant_hz']:+.1f} % in frequency")


if __name__ == "__main__":
    main("reference-readings", {}, report)
