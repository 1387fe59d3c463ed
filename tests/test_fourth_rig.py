"""A fourth rig written in one file (tests/rigs/belt_block.py) and named in the registry's
environment variable runs through `rig list`, `rig run`, `rig sweep`, the viewer and
`rig compare`, with no change anywhere else."""
import json

import pyarrow.parquet as pq
import pytest

from rig import cli, rigs, viewer
from rig.viewer import free_port


@pytest.fixture(autouse=True)
def belt_block(monkeypatch, tmp_path):
    monkeypatch.setenv(rigs.PLUGINS_VARIABLE, "tests.rigs.belt_block")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))   # Rerun's analytics file


def test_the_fourth_rig_is_listed_and_shown(capsys):
    assert cli.main(["list"]) == 0
    out = capsys.readouterr().out
    assert "belt-block:" in out and "belt-block-run" in out
    assert cli.main(["show", "belt-block-run"]) == 0
    assert "mu" in capsys.readouterr().out


def test_the_fourth_rig_runs_sweeps_compares_and_is_viewed(tmp_path, capsys):
    runs = tmp_path / "runs"
    assert cli.main(["run", "belt-block-run", "--duration", "3", "--out", str(runs)]) == 0
    assert cli.main(["run", "belt-block-run", "--duration", "3", "--set", "mu=0.5", "--out", str(runs)]) == 0
    first, second = sorted(p for p in (runs / "belt-block-run").iterdir() if not p.is_symlink())
    for name in ("signals.parquet", "figure.png", "run.rrd", "summary.json"):
        assert (first / name).stat().st_size > 0
    summary = json.loads((first / "summary.json").read_text())
    x = pq.read_table(first / "signals.parquet").column("x_m").to_numpy()
    # Coulomb friction: the block swings about mu m g / k = 29.4 mm with the belt's speed as its
    # largest velocity, amplitude v_b / omega = 10 mm (omega = sqrt(k/m)), touching the belt's speed
    assert summary["rig"] == "belt-block" and 0.0 < summary["measured"]["stick_fraction"] < 0.2
    assert x.max() == pytest.approx(0.3 * 9.81 / 100 + 0.1 / 10, rel=0.01)
    assert summary["measured"]["x_ptp_m"] == pytest.approx(2 * 0.1 / 10, rel=0.15)   # less by the damping c

    assert cli.main(["sweep", "belt-block-run", "--param", "k=50:150:50", "--duration", "1", "--measure", "x_ptp_m",
                     "--workers", "1", "--out", str(tmp_path)]) == 0
    table = pq.read_table(tmp_path / "sweep-belt-block-run" / "latest" / "sweep.parquet").to_pylist()
    assert [r["k"] for r in table] == [50.0, 100.0, 150.0] and all(r["error"] is None for r in table)
    assert table[0]["x_ptp_m"] > table[2]["x_ptp_m"]          # a softer spring: longer slips

    cmp = tmp_path / "cmp"
    assert cli.main(["compare", str(first), str(second), "--out", str(cmp)]) == 0
    assert {p.name for p in cmp.iterdir()} == {"run.rrd", "overlay.png", "summary.json", "table.csv"}

    said = []
    session = viewer.view(first, port=free_port(), web_port=free_port(), say=said.append)
    try:
        assert session.mode == "serve" and any("serving the web viewer" in m for m in said)
    finally:
        session.close()

