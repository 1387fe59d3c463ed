"""Fig. 4 study: the period measures, input checks, and a quick end-to-end run."""
import json

import numpy as np
import pyarrow.parquet as pq
import pytest

from models.parameters import ParameterError
from rig import experiments
from rig.lab_stand.bifurcation import fig4_parameters, k1_values, study_setup
from rig.experiments import run as run_experiment


def test_k1_grid_and_bad_input():
    p = fig4_parameters()
    k = k1_values(p)
    assert k[0] == 83.0 and k[-1] == 88.0 and k.size == 201 and np.allclose(np.diff(k), 0.025)
    assert k1_values(p.updated(k1_count=5001))[1] == 83.001        # the paper's resolution
    with pytest.raises(ParameterError, match="k1_count"):
        study_setup({"k1_count": 2.5})
    with pytest.raises(ParameterError, match="k1_min"):
        k1_values(p.updated(k1_min=89))
    with pytest.raises(ParameterError, match="t_transient"):
        study_setup({"t_transient": 20}, duration=10)
    with pytest.raises(ParameterError, match="unknown parameter 'k1'.*'k1_min'"):
        study_setup({"k1": 85})


def test_bad_set_leaves_no_output(tmp_path):
    exp = experiments.get("fig4-bifurcation")
    with pytest.raises(ParameterError, match="k1_count"):
        run_experiment(exp, {"k1_count": 0}, duration=None, out=tmp_path, progress=lambda f, m: None)
    assert list(tmp_path.iterdir()) == []


def test_quick_run_writes_the_diagram(tmp_path):
    exp = experiments.get("fig4-bifurcation")
    assert exp.group == "lab-stand"
    s = run_experiment(exp, {}, duration=None, out=tmp_path, quick=True, progress=lambda f, m: None).summary
    out = tmp_path / "fig4-bifurcation" / "latest"
    assert s["quick"] and s["resolution"]["k1_count_per_model"] == 11
    assert s["setup"]["duration_s"] == 10.0 and s["cost"]["points"] == 22 and s["cost"]["points_per_s"] > 0
    assert json.loads((out / "summary.json").read_text())["experiment"] == "fig4-bifurcation"
    table = pq.read_table(out / "bifurcation.parquet")
    assert table.column_names == ["k1_n_m", "model", "section", "poincare_x_m"]
    models = set(table.column("model").to_pylist())
    assert models == {"simplified", "full"}
    x = np.array(table.column("poincare_x_m"))
    assert np.all(np.isfinite(x)) and 0.0 < x.min() < x.max() < 0.05      # block displacements, m
    for name in ("simplified", "full"):
        m = s["models"][name]
        assert m["paper_chaos_end_n_m"] in (85.7, 84.55) and not m["failed_points"]
        assert len(m["slip"]["n_distinct"]) == 11 and min(m["poincare"]["n_points"]) > 10
    # the two models are different machines: their sections differ
    sim = np.array(s["models"]["simplified"]["slip"]["n_points"])
    full = np.array(s["models"]["full"]["slip"]["n_points"])
    assert sim.sum() != full.sum() or s["models"]["simplified"]["poincare"]["n_distinct"] != \
        s["models"]["full"]["poincare"]["n_distinct"]
    assert (out / "bifurcation.png").stat().st_size > 20_000
    from rerun.chunk import RrdReader
    paths = {str(p) for p in RrdReader(str(out / "run.rrd")).store().schema().entity_paths()}
    assert {"/diagram/poincare/simplified", "/diagram/slip/full", "/setup"} <= paths
    # the checkpoint stays next to the folder: the same run again computes nothing
    again = run_experiment(exp, {}, duration=None, out=tmp_path, quick=True, progress=lambda f, m: None).summary
    assert again["cost"]["computed"] == 0 and again["cost"]["resumed"] == 22
