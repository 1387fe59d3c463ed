"""A friction law of one's own on the command line: ``rig run``/``rig sweep --friction FILE.py:NAME``
(also a measured curve ``FILE.csv`` and a ``rig fit`` result), recorded with its file's hash;
the Dask workers load the file themselves; the refusals are one line (exit 2)."""
import hashlib
import json

import numpy as np
import pyarrow.parquet as pq
import pytest

from rig.cli import main

LAW = '''def coulomb(v, N, xp):
    """Coulomb friction, mu = 0.5, over 5 mm/s."""
    return 0.5 * N * xp.tanh(v / 0.005)


def backwards(v, N, xp):
    return -0.5 * N * xp.tanh(v / 0.005)
'''


@pytest.fixture
def law_file(tmp_path):
    path = tmp_path / "mylaw.py"
    path.write_text(LAW)
    return path


def _summary(out, name):
    return json.loads((out / name / "latest" / "summary.json").read_text())


def test_rig_run_with_a_law_from_a_file(tmp_path, law_file):
    out = tmp_path / "runs"
    assert main(["run", "case3", "--friction", f"{law_file}:coulomb", "--duration", "0.3", "--out", str(out)]) == 0
    s = _summary(out, "case3")
    record = s["context"]["friction"]
    assert record["name"] == "mylaw.py:coulomb" and record["file"] == str(law_file.resolve())
    assert record["source_sha256"] == hashlib.sha256(law_file.read_bytes()).hexdigest()
    assert record["evaluation"] == "compiled" and record["probe"]["max_force_over_N"] == pytest.approx(0.5)
    assert {o["name"]: o["value"] for o in s["options"]}["friction"] == "user" and s["changed"] == {"friction": "user"}
    assert (out / "case3" / "latest").resolve().name.endswith("-friction=user")


def test_rig_run_with_a_built_in_law_and_its_parameter(tmp_path):
    out = tmp_path / "runs"
    assert main(["run", "case3", "--set", "friction=stribeck", "--set", "Fs=0.8", "--duration", "0.3",
                 "--out", str(out)]) == 0
    s = _summary(out, "case3")
    assert s["context"]["friction"]["law"] == "stribeck" and s["context"]["friction"]["parameters"]["Fs"] == 0.8


def test_a_measured_curve_and_a_fit_from_the_command_line(tmp_path):
    v = np.linspace(0.0, 0.5, 30)
    mu = 0.06 + 0.12 * np.exp(-(v / 0.33) ** 2) + 0.02 * v
    curve = tmp_path / "curve.csv"
    curve.write_text("v,mu\n" + "".join(f"{a},{b}\n" for a, b in zip(v, mu)))
    out = tmp_path / "runs"
    assert main(["run", "lugre-run", "--friction", str(curve), "--duration", "1", "--out", str(out)]) == 0
    record = _summary(out, "lugre-run")["context"]["friction"]
    assert record["law"] == "tabulated" and record["points"] == 30 and str(curve) in record["source"]
    assert record["parameters"]["v_eps"] == 1e-4          # the rig's v_eps
    fit = tmp_path / "fit"
    assert main(["fit", str(curve), "--out", str(fit)]) == 0
    assert main(["run", "lugre-run", "--friction", str(fit), "--duration", "1", "--out", str(out)]) == 0
    record = _summary(out, "lugre-run")["context"]["friction"]
    assert record["law"] == "stribeck" and record["parameters"]["Fs"] == pytest.approx(0.18, rel=0.02)


@pytest.mark.parametrize("args,match", [
    (["run", "shaft-stability-map"], "runs its own friction laws"),
    (["run", "case3", "--set", "friction=lugre"], "friction is given twice"),
    (["run", "case3"], "pushes along the slip"),
])
def test_a_law_that_cannot_run_is_refused_in_one_line(tmp_path, law_file, capsys, args, match):
    name = "backwards" if args == ["run", "case3"] else "coulomb"
    assert main([*args, "--friction", f"{law_file}:{name}", "--out", str(tmp_path / "runs")]) == 2
    err = capsys.readouterr().err.strip()
    assert match in err and len(err.splitlines()) == 1 and not (tmp_path / "runs").exists()   # before any run


@pytest.mark.parametrize("workers", ["1", "2"])
def test_rig_sweep_with_a_law_from_a_file(tmp_path, law_file, workers):
    """A file's law cannot be pickled: each point carries the file and the name, and each worker
    (its own process with 2) loads it."""
    from rig import sweep
    out = tmp_path / "runs"
    k1 = [360.0, 370.0] if workers == "1" else [350.0, 360.0, 370.0]   # two left after the first: the cluster
    assert main(["sweep", "case3", "--param", "k1=" + ",".join(f"{k:g}" for k in k1), "--friction",
                 f"{law_file}:coulomb", "--workers", workers, "--duration", "0.3", "--measure", "block_dominant_hz",
                 "--out", str(out)]) == 0
    assert workers == "1" or sweep._LOCAL.get("workers") == 2          # the points ran on 2 worker processes
    table = pq.read_table(next((out / "sweep-case3").glob("2*/sweep.parquet"))).to_pydict()
    assert table["error"] == [None] * len(k1) and table["k1"] == k1
    sha = hashlib.sha256(law_file.read_bytes()).hexdigest()
    assert table["friction.name"] == ["mylaw.py:coulomb"] * len(k1)
    assert table["friction.source_sha256"] == [sha] * len(k1)
    summary = json.loads(next((out / "sweep-case3").glob("2*/summary.json")).read_text())
    assert summary["friction"] == {"text": f"{law_file}:coulomb", "sha256": sha}
