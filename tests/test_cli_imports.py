"""A command imports only what it uses: ``rig --version``, ``rig list`` and ``rig show`` load no
engine, plotting, recording, sweep or scipy module (each costs a large part of a second to
import), and a run loads only the libraries of its own work. Checked by what each command
leaves in ``sys.modules`` in a fresh interpreter (not by timing: the machine may be loaded)."""
import json
import subprocess
import sys

import pytest

HEAVY = ("exudyn", "scipy", "rerun", "matplotlib", "dask", "distributed", "numba", "pyarrow")
PROBE = """
import json, sys
from rig import cli
try:
    cli.main(sys.argv[1:])
except SystemExit:
    pass
print(json.dumps(sorted(set(sys.modules) & set({names!r}))))
"""


def loaded(args: list[str], tmp_path, names=HEAVY) -> set[str]:
    """Which of the modules ``names`` a fresh interpreter has imported after ``rig ARGS``."""
    done = subprocess.run([sys.executable, "-c", PROBE.format(names=list(names)), *args], capture_output=True,
                          text=True, timeout=600, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    return set(json.loads(done.stdout.strip().splitlines()[-1]))


@pytest.mark.parametrize("args,allowed", [
    (["--version"], set()),
    (["list"], set()),
    (["show", "case4"], set()),
    (["show", "fig4-bifurcation"], set()),
    (["show", "lugre-transient"], set()),
    (["show", "shaft-run"], {"exudyn"}),          # its parameters come from the builder (the engine's module)
    (["sweep", "--help"], set()),
])
def test_a_command_that_answers_at_once_imports_nothing_heavy(args, allowed, tmp_path):
    assert loaded(args, tmp_path) <= allowed


def test_a_run_imports_only_what_it_uses(tmp_path):
    """A case: its own process loads the engine and the table writer only (no scipy: the start
    state and the band-pass are numpy; no sweep, no numba); the drawing helper (rig.drawer) loads
    matplotlib and Rerun, during the solve, and the files are all there."""
    scipy_parts = ("scipy.signal", "scipy.integrate", "scipy.stats", "scipy.optimize")
    for case in ("case3", "case4"):   # without and with the exciter (its band-pass)
        got = loaded(["run", case, "--duration", "0.3", "--out", str(tmp_path)], tmp_path, HEAVY + scipy_parts)
        assert got == {"exudyn", "pyarrow"}
        assert {f.name for f in (tmp_path / case / "latest").iterdir()} == {"figure.png", "run.rrd", "signals.parquet",
                                                                          "summary.json"}
