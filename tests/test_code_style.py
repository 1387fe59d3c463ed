"""The linter and the type checker configured in pyproject.toml pass (ruff on everything, mypy
on the public API modules it lists). Neither writes into the source tree: ruff's cache is in the
user's cache folder (pyproject.toml; ruff keys it by the project's folder), mypy's in one of its
own for this tree (two trees checked at once must not share one)."""
import hashlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CACHE = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "friction-rig"
MYPY_CACHE = CACHE / f"mypy-{hashlib.sha1(str(ROOT).encode()).hexdigest()[:12]}"


@pytest.mark.parametrize("tool,args", [("ruff", ["check", "."]), ("mypy", ["--cache-dir", str(MYPY_CACHE)])])
def test_tool_passes(tool, args):
    exe = shutil.which(tool, path=str(Path(sys.executable).parent)) or shutil.which(tool)
    if exe is None:
        pytest.fail(f"{tool} is not installed: pip install -e '.[test]'")
    done = subprocess.run([exe, *args], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
