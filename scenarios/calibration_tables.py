"""Rewrite the tables of docs/calibration.md from the calibrations' outputs.

Each shipped set was made by ``rig calibrate ... --out docs/calibration/<set name>`` (the
commands are in docs/calibration.md); this script reads each ``calibration.json`` there and
replaces the block between ``<!-- table: <set name> -->`` and ``<!-- end table -->`` with the
table ``rig calibrate`` wrote (:func:`rig.lab_stand.calibration.table_markdown`): each target,
the figure of Table 1, the calibrated figure, the residual; each parameter before and after.

Run: ``python scenarios/calibration_tables.py [--check]`` (``--check``: fail if a table is stale).
"""
import argparse
import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from rig.lab_stand.calibration import table_markdown  # noqa: E402

DOC = ROOT / "docs" / "calibration.md"


def rewritten(text: str) -> str:
    """``text`` with every marked table regenerated from its calibration.json."""
    def table(m):
        summary = json.loads((ROOT / "docs" / "calibration" / m.group(1) / "calibration.json").read_text())
        return f"<!-- table: {m.group(1)} -->\n{table_markdown(summary)}\n<!-- end table -->"
    return re.sub(r"<!-- table: (\S+) -->\n.*?<!-- end table -->", table, text, flags=re.S)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="fail if docs/calibration.md is not up to date")
    args = ap.parse_args()
    old = DOC.read_text(encoding="utf-8")
    new = rewritten(old)
    if args.check:
        sys.exit("docs/calibration.md is stale: run python scenarios/calibration_tables.py" if new != old else 0)
    DOC.write_text(new, encoding="utf-8")
    print(f"rewrote the tables of {DOC.relative_to(ROOT)}")
