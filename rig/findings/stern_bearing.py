"""docs/findings_stern_bearing.md: no generated region yet."""
from rig.findings.core import Page

PAGE = Page("stern_bearing", "docs/findings_stern_bearing.md", (), {})
