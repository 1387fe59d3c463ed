"""docs/findings_stern_bearing.md: the figures of the KBM section (``shaft-kbm-amplitudes``).
The main table (rows 1-11) is still typed (another change is editing row 10); a study and a
table here make it generated the same way. Full resolution only: the quick KBM study costs
about 10 s of CPU."""
from __future__ import annotations

from rig.findings.core import Page, Study

STUDIES = (Study("kbm", "shaft-kbm-amplitudes"),)


def error_range(case, variant: str) -> str:
    """The smallest and largest |relative error| (%) of ``variant``'s x, y, x' amplitudes, ``a–b``."""
    errs = sorted(100 * abs(case[variant][k]["relative_error"]) for k in ("x", "y", "vx"))
    return f"{errs[0]:.1f}–{errs[-1]:.1f}" if errs[-1] < 10 else f"{errs[0]:.0f}–{errs[-1]:.0f}"


PAGE = Page("stern_bearing", "docs/findings_stern_bearing.md", STUDIES, {}, {"error_range": error_range},
            quick=False)
