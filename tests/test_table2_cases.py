"""The eight Table 2 cases as the command line runs them: files, recording, provenance, bad input."""
import json

import numpy as np
import pyarrow.parquet as pq
import pytest

from models.parameters import ParameterError
from rig import cli, experiments
from rig.lab_stand.cases import CASES
from rig.run import Run

FILES = {"run.rrd", "figure.png", "signals.parquet", "summary.json"}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Each case for 1.5 s (about four stick-slip cycles), run once for the module."""
    out = tmp_path_factory.mktemp("runs")
    for case in CASES.values():
        experiments.run(case.name, {}, duration=1.5, out=out, progress=None)
    return out


def _summary(runs, name: str) -> dict:
    return json.loads((runs / name / "latest" / "summary.json").read_text())


def _signal(runs, name: str, signal: str) -> np.ndarray:
    return pq.read_table(runs / name / "latest" / "signals.parquet").column(signal).to_numpy()


@pytest.mark.parametrize("number", sorted(CASES))
def test_case_writes_the_four_files(runs, number):
    case = CASES[number]
    folder = runs / case.name / "latest"
    assert {p.name for p in folder.iterdir()} == FILES
    s = _summary(runs, case.name)
    assert {k: s["context"][k] for k in ("case", "figure", "observed", "forcing", "sweep")} == {
        "case": number, "figure": number + 6, "observed": case.observed, "forcing": case.forcing,
        "sweep": case.sweep}
    assert {o["name"]: o["value"] for o in s["options"]} == {
        "model": "simplified", "noise": "laser", "belt": "sweep" if case.sweep else "constant", "drive": "smooth",
        "frame": "compliant", "friction": "eq9"}
    assert s["context"]["friction"]["law"] == "eq9" and s["context"]["friction"]["evaluation"] == "compiled"
    m = s["measured"]
    assert 1.0 < m["block_dominant_hz"] < 20.0
    # the solve's cost is recorded (its speed is the benchmark's business: a shared machine can be slow)
    h = {r["name"]: r["value"] for r in s["parameters"]}["h"]
    assert s["solve"]["simulated_s"] == 1.5 and s["solve"]["steps"] == round(1.5 / h)
    assert s["solve"]["real_time_factor"] > 0.0
    table = pq.read_table(folder / "signals.parquet")
    assert table.column_names[0] == "time_s" and m["observed_signal"] in table.column_names
    assert table.num_rows == 3001  # 1.5 s at 2000 Hz, both ends
    assert not any(p.name.startswith(".") for p in (runs / case.name).iterdir() if p.name != ".cache")


@pytest.mark.parametrize("number", [3, 4])
def test_stick_fraction_is_the_share_of_time_below_the_threshold(runs, number):
    m = _summary(runs, f"case{number}")["measured"]
    t, v = _signal(runs, f"case{number}", "time_s"), _signal(runs, f"case{number}", "v_rel_m_s")
    k = t >= m["analysed_from_s"]
    share = np.mean(np.abs(v[k]) < m["stick_threshold_m_s"])
    # phases shorter than 2 ms are not counted as sticks: with forcing they make a small difference
    assert m["stick_fraction"] == pytest.approx(share, abs=0.03)
    assert 0.3 < m["stick_fraction"] < 0.95 and m["n_sticks"] >= 3   # stick-slip, not steady sliding


def test_forcing_puts_a_200_hz_line_in_the_block(runs):
    m_off = _summary(runs, "case3")["measured"]
    m_on = _summary(runs, "case4")["measured"]
    assert m_on["clean_imbalance_line_hz"] == pytest.approx(200.0, abs=1.0)
    assert m_on["clean_line_200hz_above_floor_db"] > m_off["clean_line_200hz_above_floor_db"] + 10.0


def test_block_laser_sees_the_200_hz_line(runs):
    # the block moves ~0.9 um at 200 Hz, above the laser's 0.8 um noise once averaged
    assert _summary(runs, "case4")["measured"]["laser_line_200hz_above_floor_db"] > 6.0


def test_sweep_case_slows_the_belt(runs):
    speed = _signal(runs, "case7", "belt_speed_m_s")
    assert speed[-1] == pytest.approx(speed[0] * (1 - 1.5 / 20.0), rel=1e-6)
    assert np.ptp(_signal(runs, "case3", "belt_speed_m_s")) == 0.0      # constant drive


def test_case_summary_keeps_modes_and_chosen_values(runs):
    s = _summary(runs, "case1")
    f = s["measured"]["linearized_eigenfrequencies_hz"]
    assert f["paper"] == [9.87007, 14.1971] and 5.0 < f["rig"][0] < f["rig"][1] < 12.0
    chosen = s["context"]["chosen_values"]
    assert {"m_s", "r_un", "k_by", "r_bp", "d_m"} <= set(chosen)
    assert all(r["source"] == chosen[r["name"]] for r in s["parameters"] if r["name"] in chosen)


def test_recording_holds_signals_spectra_and_stand(runs):
    from rerun.chunk import RrdReader

    folder = runs / "case4" / "latest"
    store = RrdReader(str(folder / "run.rrd")).store()
    paths = set(map(str, store.schema().entity_paths()))
    for e in ("/signals/displacement", "/signals/force", "/spectrogram/high", "/spectrogram/low",
              "/spectrum/high", "/spectrum/low", "/stand/block", "/stand/pendulum/bar", "/stand/k2",
              "/parameters", "/summary"):
        assert e in paths, e
    batches = [c.to_record_batch() for c in store.stream().filter(content="/signals/displacement",
                                                                 components="Scalars:scalars")]
    col = next(n for n in batches[0].schema.names if "Scalars:scalars" in n)
    values = np.concatenate([np.stack(b.column(col).to_pylist()) for b in batches])
    x_mm = 1e3 * _signal(runs, "case4", "block_x_m")
    assert values.shape == (len(x_mm), 2)
    np.testing.assert_allclose(np.sort(values[:, 0]), np.sort(x_mm), rtol=1e-5)
    # the springs: one strip of two points per animation frame (rig.recording.FRAME_RATE)
    from rig.recording import frame_indices
    strips = [s for c in store.stream().filter(content="/stand/k2") for b in [c.to_record_batch()]
              for n in b.schema.names if n.endswith(":strips") for s in b.column(n).to_pylist()]
    frames = len(frame_indices(_signal(runs, "case4", "time_s")))
    assert len(strips) == frames < len(x_mm) and all(len(s) == 1 and len(s[0]) == 2 for s in strips)


def test_run_save_load_round_trip(tmp_path):
    outcome = experiments.run("case6", {}, duration=0.5, out=tmp_path, progress=None)
    run, loaded = outcome.result, Run.load(outcome.folder)
    assert loaded.rig == "lab-stand" and loaded.title == run.title
    np.testing.assert_array_equal(loaded.time_s, run.time_s)
    assert set(loaded.signals) == set(run.signals)
    for name, y in run.signals.items():
        np.testing.assert_array_equal(loaded[name], y)
    assert loaded.params.records() == run.params.records()
    assert loaded.options.records() == run.options.records()
    written = json.loads((outcome.folder / "summary.json").read_text())
    assert loaded.context == run.context and loaded.measured == written["measured"]
    again = tmp_path / "again"
    again.mkdir()
    loaded.save(again)          # the loaded run draws and records itself like the original
    assert {p.name for p in again.iterdir()} == FILES
    assert json.loads((again / "summary.json").read_text())["measured"] == written["measured"]


def test_summary_marks_only_changed_values_as_set_by_user(tmp_path):
    # m = 0.1 kg is Table 1's value: passing it changes nothing and keeps its source
    outcome = experiments.run("case2", {"k1": "400", "m": "0.1", "noise": "laser"}, duration=0.5,
                              out=tmp_path, progress=None)
    s = outcome.summary
    sources = {r["name"]: r["source"] for r in s["parameters"]}
    assert [k for k, v in sources.items() if v == "set by user"] == ["k1"]
    assert sources["m"] == "Table 1"
    assert sources["omega_un"] == "Table 2 case 2: forcing on (MT68 near 12,000 rpm)"
    assert s["changed"] == {"k1": 400.0}
    assert outcome.folder.name.endswith("-k1=400") and "[k1=400]" in s["title"]


@pytest.mark.parametrize("settings, duration, match", [
    ({"m": "-0.1"}, 1.0, r"'m'.*outside the allowed range \(0, inf\)"),
    ({"k1": "nan"}, 1.0, r"'k1'"),
    ({"mu_0": "0.3"}, 1.0, r"unknown parameter 'mu_0'.*did you mean 'mu0'"),
    ({}, 0.0, r"duration = 0.0 s is outside the allowed range \(0, 3600\]"),
    ({"m_a": "0"}, 1.0, "k2 and k3 must be 0"),
    ({"model": "2.5"}, 1.0, r"option 'model'.*'2.5' is not one of: simplified, full"),
    ({"full_model": "1"}, 1.0, r"unknown parameter 'full_model'.*options: model, noise, belt"),
])
def test_bad_input_is_refused_and_leaves_nothing(tmp_path, settings, duration, match):
    with pytest.raises(ParameterError, match=match):
        experiments.run("case3", settings, duration=duration, out=tmp_path, progress=None)
    assert list(tmp_path.iterdir()) == []


def test_cli_lists_cases_and_reports_bad_input(tmp_path, capsys):
    assert cli.main(["list"]) == 0
    listed = capsys.readouterr().out
    assert all(f"case{n}" in listed for n in range(1, 9))
    assert "fig4-bifurcation" in listed and "(long:" in listed.split("fig4-bifurcation")[1].splitlines()[0]
    assert cli.main(["run", "case3", "--set", "alpha=-5", "--out", str(tmp_path)]) == 2
    assert "'alpha'" in capsys.readouterr().err
    assert cli.main(["run", "case4", "--set", "model=2.5", "--out", str(tmp_path)]) == 2
    assert "not one of: simplified, full" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_cli_runs_the_full_model(tmp_path):
    assert cli.main(["run", "case4", "--set", "model=full", "--duration", "0.5", "--out", str(tmp_path)]) == 0
    s = json.loads((tmp_path / "case4" / "latest" / "summary.json").read_text())
    assert s["changed"] == {"model": "full"} and (tmp_path / "case4" / "latest").resolve().name.endswith("-model=full")
    belt = pq.read_table(tmp_path / "case4" / "latest" / "signals.parquet").column("belt_speed_m_s").to_numpy()
    assert np.ptp(belt) > 1e-4      # the friction load makes the driven belt's speed vary
