"""Issue 20's study: three friction laws side by side on each rig. Table 2 case 3 of the lab
stand under eq. (9), the Stribeck curve fitted to it and LuGre on that curve; the stern bearing
at the critical mu of its linear analysis under the switch model, the NBR Stribeck curve scaled
to that mu and LuGre; the LuGre rig's pull test under LuGre, its Stribeck curve and Dahl.

Run: `python scenarios/friction_laws.py [--out DIR] [--quick] [--set NAME=VALUE]` (default: runs/).
"""
from _run import main


def report(summary: dict) -> str:
    m = summary["measured"]
    case3 = ", ".join(f"{law} {v['stick_slip_hz']:.2f} Hz" for law, v in m["lab-stand"].items())
    bearing = ", ".join(f"{law} {v['envelope_slope_1_s']:+.3g}/s" for law, v in m["stern-bearing"].items())
    pull = ", ".join(f"{law} {v['stick_slip_period_s']:.2f} s" for law, v in m["lugre"].items())
    return (f"case 3 stick-slip: {case3}; stern bearing at mu = {m['critical_mu']:g}, envelope growth: {bearing}; "
            f"pull test period: {pull}")


if __name__ == "__main__":
    main("friction-laws", {}, report)
