"""The eight Table 2 cases as the command line runs them: files, recording, bad input."""
import json

import numpy as np
import pyarrow.parquet as pq
import pytest

from models.parameters import ParameterError
from rig import cli, experiments
from rig.lab_stand.cases import CASES

FILES = {"run.rrd", "figure.png", "signals.parquet", "summary.json"}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Each case for 1.5 s (about four stick-slip cycles), run once for the module."""
    out = tmp_path_factory.mktemp("runs")
    for case in CASES.values():
        experiments.run(experiments.get(case.name), {}, duration=1.5, out=out, progress=lambda f, m: None)
    return out


@pytest.mark.parametrize("number", sorted(CASES))
def test_case_writes_the_four_files(runs, number):
    folder = runs / f"case{number}" / "latest"
    assert {p.name for p in folder.iterdir()} == FILES
    s = json.loads((folder / "summary.json").read_text())
    m = s["measured"]
    assert s["case"]["forcing"] == CASES[number].forcing
    assert 1.0 < m["block_dominant_hz"] < 20.0
    assert 0.0 <= m["stick_fraction"] <= 1.0
    assert s["solve"]["real_time_factor"] > 1.0
    table = pq.read_table(folder / "signals.parquet")
    assert table.column_names[0] == "time_s" and "block_x_m" in table.column_names
    assert table.num_rows == 3001  # 1.5 s at 2000 Hz, both ends
    assert not any(p.name.startswith(".") for p in runs.iterdir())  # no staging left


def test_forcing_puts_a_200_hz_line_in_the_block(runs):
    m_off = json.loads((runs / "case3" / "latest" / "summary.json").read_text())["measured"]
    m_on = json.loads((runs / "case4" / "latest" / "summary.json").read_text())["measured"]
    assert m_on["clean_imbalance_line_hz"] == pytest.approx(200.0, abs=1.0)
    assert m_on["clean_line_200hz_above_floor_db"] > m_off["clean_line_200hz_above_floor_db"] + 10.0


def test_synchronous_response_follows_the_imbalance_force(runs):
    m = json.loads((runs / "case2" / "latest" / "summary.json").read_text())["measured"]
    # block: at most F_x / (M w^2) = m_u r_un / M (a free mass at 200 Hz); the friction's steep
    # rising branch damps it while the block creeps, so it is somewhat less
    free = 1e6 * 0.14 * 1.5e-6 / 0.24
    assert 0.5 * free < m["block_x_synchronous_amplitude_um"] < 1.02 * free
    # the pendulum arm, behind the soft springs, moves less at 200 Hz than the block
    assert 0.0 < m["arm_x_synchronous_amplitude_um"] < 0.5 * m["block_x_synchronous_amplitude_um"]


def test_block_laser_sees_the_200_hz_line(runs):
    # the block moves ~0.9 um at 200 Hz, above the laser's 0.8 um noise once averaged
    assert json.loads((runs / "case4" / "latest" / "summary.json").read_text())["measured"][
        "laser_line_200hz_above_floor_db"] > 6.0


def test_sweep_case_slows_the_belt(runs):
    s = json.loads((runs / "case7" / "latest" / "summary.json").read_text())
    speed = pq.read_table(runs / "case7" / "latest" / "signals.parquet").column("belt_speed_m_s").to_numpy()
    assert speed[-1] == pytest.approx(speed[0] * (1 - 1.5 / 20.0), rel=1e-6)
    assert s["case"]["sweep"]


def test_recording_holds_signals_spectra_and_stand(runs):
    from rerun.chunk import RrdReader

    folder = runs / "case4" / "latest"
    store = RrdReader(str(folder / "run.rrd")).store()
    paths = set(map(str, store.schema().entity_paths()))
    for e in ("/signals/displacement", "/signals/force", "/spectrogram/high", "/spectrogram/low",
              "/spectrum/high", "/spectrum/low", "/stand/block", "/stand/pendulum/bar", "/parameters", "/summary"):
        assert e in paths, e
    batches = [c.to_record_batch() for c in store.stream().filter(content="/signals/displacement",
                                                                 components="Scalars:scalars")]
    col = next(n for n in batches[0].schema.names if "Scalars:scalars" in n)
    values = np.concatenate([np.stack(b.column(col).to_pylist()) for b in batches])
    x_mm = 1e3 * pq.read_table(folder / "signals.parquet").column("block_x_m").to_numpy()
    assert values.shape == (len(x_mm), 2)
    np.testing.assert_allclose(np.sort(values[:, 0]), np.sort(x_mm), rtol=1e-5)


@pytest.mark.parametrize("settings, duration, match", [
    ({"m": "-0.1"}, 1.0, r"'m'.*outside the allowed range \(0, inf\)"),
    ({"k1": "nan"}, 1.0, r"'k1'"),
    ({"mu_0": "0.3"}, 1.0, r"unknown parameter 'mu_0'.*did you mean 'mu0'"),
    ({}, 0.0, r"duration = 0.0 s is outside the allowed range \(0, 3600\]"),
    ({"m_a": "0"}, 1.0, "k2 and k3 must be 0"),
])
def test_bad_input_is_refused_and_leaves_nothing(tmp_path, settings, duration, match):
    with pytest.raises(ParameterError, match=match):
        experiments.run(experiments.get("case3"), settings, duration=duration, out=tmp_path)
    assert list(tmp_path.iterdir()) == []


def test_cli_lists_cases_and_reports_bad_input(tmp_path, capsys):
    assert cli.main(["list"]) == 0
    listed = capsys.readouterr().out
    assert all(f"case{n}" in listed for n in range(1, 9))
    assert cli.main(["run", "case3", "--set", "alpha=-5", "--out", str(tmp_path)]) == 2
    assert "'alpha'" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []
