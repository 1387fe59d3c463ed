"""docs/findings_bifurcation.md: no generated region yet (its numbers are being remeasured at
full resolution; the mechanism is ready: a study of ``fig4-bifurcation`` and a table)."""
from rig.findings.core import Page

PAGE = Page("bifurcation", "docs/findings_bifurcation.md", (), {})
