"""docs/findings_lugre.md: no generated region yet."""
from rig.findings.core import Page

PAGE = Page("lugre", "docs/findings_lugre.md", (), {})
