"""docs/findings_lugre.md: the linings table (``lugre-linings``). The statements of sec. 5 and
the reading of the paper are still typed (another change is editing them); a study and a
table here make them generated the same way. Full resolution only: the quick linings cost
about 16 s of CPU."""
from __future__ import annotations

from rig.findings.core import Page, Results, Study

STUDIES = (Study("linings", "lugre-linings"),)


def _speeds(values) -> str:
    return ", ".join(f"{v:.3f}" for v in values) + " m/s" if values else "none"


def linings_table(r: Results) -> str:
    """Per lining: where steady sliding is linearly unstable, where stick-slip was seen, and the
    largest friction-torque swing over the speeds."""
    rows = []
    for name, lining in r["linings"]["linings"].items():
        band = lining["unstable_sliding_speeds_m_s"]
        seen = [x["journal_speed_m_s"] for x in lining["runs"] if x["stick_slip"]]
        swing = max(x["torque_ptp_Nm"] for x in lining["runs"])
        rows.append(f"| {name} | {f'{band[0]:.3f}-{band[1]:.3f} m/s' if band else 'none'} | {_speeds(seen)} | "
                    f"{1e3 * swing:.{1 if swing > 1e-3 else 2}f} mN m |")
    head = "| lining | steady sliding linearly unstable (c + dF/dv < 0) | stick-slip seen at | largest torque swing |"
    return head + "\n| --- | --- | --- | --- |\n" + "\n".join(rows)


def creep_speeds(linings, name: str) -> str:
    """The journal speeds (m/s) below the first stick-slip of lining ``name``, as ``a-b``."""
    runs = linings.linings[name]["runs"]
    first = next(i for i, x in enumerate(runs) if x["stick_slip"])
    below = [x["journal_speed_m_s"] for x in runs[:first]]
    return f"{below[0]:.2f}-{below[-1]:.2f}" if below else "none"


PAGE = Page("lugre", "docs/findings_lugre.md", STUDIES, {"linings": linings_table},
            {"creep_speeds": creep_speeds}, quick=False)
