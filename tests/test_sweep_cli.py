"""`rig sweep`: an experiment over parameter ranges writes its table, figure and recording;
a rerun takes every point from the store; bad ranges and names are refused (exit 2) before
anything runs. The points run in this process (--workers 1): the Dask paths are tested in
test_sweep.py."""
import json

import pyarrow.parquet as pq
import pytest

from rig.cli import main
from rig.sweep_cli import experiment_point, parse_param, sweep_points

CHEAP = ["lugre-run", "--duration", "0.2", "--workers", "1"]  # a 0.2 s LuGre run: milliseconds


def test_a_sweep_writes_its_table_figure_and_recording_and_resumes(tmp_path, capsys):
    argv = ["sweep", *CHEAP, "--param", "Fn=1:3:1", "--measure", "peak_friction_N", "--out", str(tmp_path)]
    assert main(argv) == 0
    folder = tmp_path / "sweep-lugre-run" / "latest"
    for name in ("sweep.parquet", "sweep.png", "run.rrd", "summary.json"):
        assert (folder / name).stat().st_size > 0
    table = pq.read_table(folder / "sweep.parquet").to_pylist()
    assert [r["Fn"] for r in table] == [1.0, 2.0, 3.0] and all(r["error"] is None for r in table)
    peaks = [r["peak_friction_N"] for r in table]
    direct = experiment_point({"experiment": "lugre-run", "settings": {}, "params_file": None, "duration": 0.2},
                              {"Fn": 2.0})
    assert peaks[1] == direct["measured.peak_friction_N"] and len(set(peaks)) == 3  # the run at Fn = 2, as is
    assert table[0]["sigma0"] == 1e5  # the run's other parameters are columns too
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["computed"] == 3 and summary["from_store"] == 0 and summary["measures"] == ["peak_friction_N"]
    capsys.readouterr()
    assert main(argv) == 0  # the same command again: nothing computed
    assert "3 of 3 points from the store" in capsys.readouterr().err
    again = pq.read_table(tmp_path / "sweep-lugre-run" / "latest" / "sweep.parquet").to_pylist()
    assert [r["peak_friction_N"] for r in again] == peaks


def test_two_parameters_make_a_map(tmp_path):
    argv = ["sweep", *CHEAP, "--param", "Fn=1,2", "--param", "sigma1=0.01,0.02,0.03", "--out", str(tmp_path)]
    assert main(argv) == 0
    folder = tmp_path / "sweep-lugre-run" / "latest"
    table = pq.read_table(folder / "sweep.parquet").to_pylist()
    assert [(r["Fn"], r["sigma1"]) for r in table][:4] == [(1.0, 0.01), (1.0, 0.02), (1.0, 0.03), (2.0, 0.01)]
    summary = json.loads((folder / "summary.json").read_text())
    assert "peak_friction_N" in summary["plotted"]  # default: every measured figure
    assert (folder / "sweep.png").stat().st_size > 0


@pytest.mark.parametrize("args, message", [
    (["--param", "Fn=1:3:0"], "the step is 0"),
    (["--param", "Fn=3:1:1"], "inverted range"),
    (["--param", "Fn=1:3"], "START:STOP:STEP"),
    (["--param", "Fn=1,,2"], "an empty value"),
    (["--param", "Fn=1,inf"], "not a finite number"),
    (["--param", "Fn"], "expects NAME=START"),
    (["--param", "nope=1,2"], "nope"),
    (["--param", "k1=83,84"], "a parameter of the lab-stand rig"),
    (["--param", "Fn=-1,1"], "Fn"),
    (["--param", "Fn=1:2000:1"], "add --yes"),
    (["--param", "Fn=1,2", "--param", "sigma1=0.01,0.02,0.03", "--zip"], "as many values"),
    (["--param", "Fn=1,2", "--set", "Fn=3"], "given by --set and --param"),
    (["--param", "Fn=1,2", "--measure", "no_such_figure"], "unknown measure 'no_such_figure'"),
])
def test_bad_ranges_are_refused_before_anything_runs(tmp_path, capsys, args, message):
    assert main(["sweep", *CHEAP, *args, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    last = err.strip().splitlines()[-1]
    assert last.startswith("error: ") and message in last and "Traceback" not in err
    assert not (tmp_path / "sweep-lugre-run" / "latest").exists()


def test_ranges_are_exact_decimals():
    assert parse_param("k1=83:88:0.001")[1][1234] == 84.234  # not 83 + 1234 * 0.001 in binary
    assert len(parse_param("k1=83:88:0.001")[1]) == 5001
    assert parse_param("c1=0.01,0.02") == ("c1", [0.01, 0.02])
    assert sweep_points({"a": [1, 2], "b": [3, 4]}, zipped=True) == [{"a": 1, "b": 3}, {"a": 2, "b": 4}]
    assert len(sweep_points({"a": [1, 2], "b": [3, 4, 5]})) == 6
