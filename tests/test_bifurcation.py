"""Fig. 4 study: the regimes of known class sequences, input checks, a quick end-to-end run on
the Exudyn engine, and at the study level a known period 3 read as period 3 and the rig's
known transient not read as chaos."""
import json
import math

import numpy as np
import pyarrow.parquet as pq
import pytest

from models.parameters import ParameterError
from rig import experiments
from rig.lab_stand.bifurcation import fig4_parameters, regimes, study_options, study_setup
from rig.lab_stand.fig4_points import k1_values
from rig.sweep import SweepResult


def _row(kind, period=0, exponent=-0.2):
    return {"kind": kind, "period": period, "exponent": exponent, "exponent_se": 0.01, "spread": 0.03,
            "settle_s": 20.0, "t_end_s": 60.0, "n_slips": 30, "mean_belt_m_s": 0.0126}


def test_regimes_of_a_known_class_sequence():
    # period 1, a doubling to 2 at 83.2, chaos from 83.3 to 83.4, period 3, chaos, period 1
    seq = [("period", 1), ("period", 1), ("period", 2), ("chaotic", 0), ("chaotic", 0), ("period", 3),
           ("chaotic", 0), ("transient", 0), ("period", 1)]
    k1 = [83.0 + 0.1 * i for i in range(len(seq))]
    points = [{"model": "full", "k1": k} for k in k1]
    results = [_row(kind, period, 0.1 if kind == "chaotic" else -0.2) for kind, period in seq]
    reg = regimes(SweepResult(points, results, [None] * len(k1), [0.0] * len(k1)), "full")
    assert reg["class"] == ["period 1", "period 1", "period 2", "chaotic", "chaotic", "period 3", "chaotic",
                            "transient", "period 1"]
    assert reg["count_by_class"] == {"period 1": 3, "period 2": 1, "period 3": 1, "chaotic": 3, "transient": 1}
    assert reg["period_doublings_along_k1"] == [{"k1_from": k1[1], "k1_to": k1[2], "period_from": 1, "period_to": 2}]
    assert reg["chaotic_bands_n_m"] == [[k1[3], k1[4]], [k1[6], k1[6]]]
    assert reg["longest_chaotic_band_n_m"] == [k1[3], k1[4]]
    assert reg["chaos_ends"] == [{"k1_chaotic": k1[4], "k1_next": k1[5], "class_next": "period 3"},
                                 {"k1_chaotic": k1[6], "k1_next": k1[7], "class_next": "transient"}]
    assert reg["chaos_starts"][0] == {"k1_before": k1[2], "class_before": "period 2", "k1_chaotic": k1[3]}
    assert reg["chaotic_fraction"] == pytest.approx(3 / 9)
    assert regimes(SweepResult(points, results, [None] * 9, [0.0] * 9), "simplified")["chaotic_fraction"] is None


def test_k1_grid_and_bad_input():
    p = fig4_parameters()
    k = k1_values(p)
    assert k[0] == 83.0 and k[-1] == 88.0 and k.size == 201 and np.allclose(np.diff(k), 0.025)
    assert k1_values(p.updated(k1_count=5001))[1] == 83.001        # the paper's resolution
    with pytest.raises(ParameterError, match="k1_count"):
        study_setup(p.updated(k1_count=2.5))
    with pytest.raises(ParameterError, match="k1_min"):
        k1_values(p.updated(k1_min=89))
    with pytest.raises(ParameterError, match="chaos_record"):
        study_setup(p, duration=100)
    with pytest.raises(ParameterError, match="option 'equations'.*engine = batched"):
        study_setup(p, options=study_options().updated(equations="truncated"))
    with pytest.raises(ParameterError, match="option 'frame'"):
        study_setup(p, options=study_options().updated(frame="compliant"))
    with pytest.raises(ParameterError, match="unknown parameter 'k1'.*'k1_min'"):
        experiments.get("fig4-bifurcation").setup({"k1": 85})
    with pytest.raises(ParameterError, match="--duration.*at least 20"):
        experiments.get("fig4-bifurcation").setup({}, duration=10)


def test_quick_keeps_what_the_user_set():
    p, fixed = study_setup(fig4_parameters().updated(k1_count=3), quick=True)
    assert p["k1_count"] == 3 and p["chaos_record"] == 20.0 and fixed["duration_s"] == 30.0
    assert p.parameter("k1_count").source == "set by user"
    assert p.parameter("chaos_record").source.startswith("--quick")


def test_bad_set_leaves_no_output(tmp_path):
    with pytest.raises(ParameterError, match="k1_count"):
        experiments.run("fig4-bifurcation", {"k1_count": 0}, out=tmp_path, progress=None)
    with pytest.raises(ParameterError, match="option 'model'|unknown option|unknown parameter 'model'"):
        experiments.run("fig4-bifurcation", {"model": "full"}, out=tmp_path, progress=None)
    assert list(tmp_path.iterdir()) == []


def test_quick_run_on_the_rig_writes_the_classes(tmp_path):
    exp = experiments.get("fig4-bifurcation")
    assert exp.rig == "lab-stand" and exp.long
    outcome = experiments.run(exp, {"k1_count": 2, "models": "full"}, out=tmp_path, quick=True, progress=None)
    s, out = outcome.summary, outcome.folder
    m = s["measured"]
    assert s["quick"] and m["engine"] == "exudyn" and m["resolution"]["k1_count_per_model"] == 2
    assert m["setup"]["duration_s"] == 30.0 and m["cost"]["points"] == 2 and list(m["models"]) == ["full"]
    assert json.loads((out / "summary.json").read_text())["experiment"] == "fig4-bifurcation"
    assert {p.name for p in out.iterdir()} == {"bifurcation.parquet", "classes.parquet", "sweep.parquet",
                                               "bifurcation.png", "run.rrd", "summary.json"}
    full = m["models"]["full"]
    assert not full["failed_points"] and sum(full["count_by_class"].values()) == 2
    assert full["class"][0] == "transient"            # 83 N/m settles to period 1 after more than 30 s
    assert full["exponent_1_s"][0] < -0.1             # converging: the shadow closes in
    assert 0.008 < full["mean_belt_m_s"][0] < 0.011    # the full model's belt runs slow (12.6 mm/s programmed)
    classes = pq.read_table(out / "classes.parquet").to_pylist()
    assert [(r["model"], r["k1_n_m"], r["kind"]) for r in classes] == [("full", 83.0, "transient"),
                                                                       ("full", 88.0, full["kind"][1])]
    table = pq.read_table(out / "bifurcation.parquet")
    assert table.column_names == ["k1_n_m", "model", "section", "class", "x_m"]
    x = np.array(table.column("x_m"))
    assert np.all(np.isfinite(x)) and 0.0 < x.min() < x.max() < 0.05      # block displacements, m
    assert (out / "bifurcation.png").stat().st_size > 20_000
    from rerun.chunk import RrdReader
    paths = {str(p) for p in RrdReader(str(out / "run.rrd")).store().schema().entity_paths()}
    assert {"/diagram/full/transient", "/exponent/full", "/setup", "/parameters"} <= paths
    # the checkpoint stays in the experiment's cache: the same run again computes nothing
    again = experiments.run(exp, {"k1_count": 2, "models": "full"}, out=tmp_path, quick=True, progress=None)
    assert again.summary["measured"]["cost"]["computed"] == 0 and again.summary["measured"]["cost"]["resumed"] == 2
    assert again.summary["measured"]["models"] == m["models"]


@pytest.mark.parametrize("k1, start, kind, period", [(85.56, "rest", "period", 3), (84.3, "rig", "period", 1)])
def test_the_study_reads_a_period_3_and_a_transient(tmp_path, k1, start, kind, period):
    """Full model, batched engine at the programmed belt speed (12.566 mm/s): 85.56 N/m from the
    exact rest state is period 3 (a 0.02 N/m scan of 84.5-85.58 N/m: period 3 at 85.54-85.58,
    chaotic at 85.22-85.52, 85.25 among them; tests/test_lab_stand_chaos.py's 85.25 is period 3
    at a belt of 12.6 mm/s); 84.3 N/m from the rig's start is the transient the old
    fixed 15 s read as irregular: period 1, settled after 15 s, never called chaotic."""
    settings = {"engine": "batched", "models": "full", "k1_min": k1, "k1_max": k1, "k1_count": 1,
                "check_per_model": 0, "start": start}
    m = experiments.run("fig4-bifurcation", settings, out=tmp_path, progress=None).summary["measured"]
    full = m["models"]["full"]
    assert (full["kind"], full["period"]) == ([kind], [period]), full
    assert full["exponent_1_s"][0] < 0.0 and full["decided_s"][0] < m["setup"]["duration_s"]
    assert math.isfinite(full["settle_s"][0]) and (start == "rest" or full["settle_s"][0] > 15.0)
    assert m["models"]["full"]["chaotic_bands_n_m"] == [] and m["engine_check"]["compared"] == 0



def test_a_step_every_point_would_fail_with_is_refused_before_the_sweep_and_a_diagram_of_failures_stops():
    from rig.lab_stand import bifurcation as fig4
    from rig.run import RunFailed
    from rig.sweep import SweepResult

    p = fig4.fig4_parameters().updated(h=1e-3)
    with pytest.raises(ParameterError, match="must divide the sample period"):
        fig4.study_setup(p, quick=True)
    with pytest.raises(ParameterError, match="too coarse"):
        fig4.study_setup(fig4.fig4_parameters().updated(h=5e-4), quick=True)
    points = [{"model": "full", "k1": 84.0}, {"model": "full", "k1": 85.0}]
    every = SweepResult(points, [None, {"kind": "failed", "note": "RunDiverged at t = 3 s"}], ["ValueError: x", None],
                        [0.1, 0.1])
    with pytest.raises(RunFailed, match="all 2 points failed.*ValueError: x"):
        fig4.refuse_all_failed(every)
    fig4.refuse_all_failed(SweepResult(points, [None, {"kind": "period"}], ["ValueError: x", None], [0.1, 0.1]))
