"""Fig. 4 study: the period measures on known sequences, input checks, and a quick end-to-end run."""
import json

import numpy as np
import pyarrow.parquet as pq
import pytest

from models.parameters import ParameterError
from rig import experiments
from rig.lab_stand.bifurcation import fig4_parameters, regimes, study_setup
from rig.lab_stand.fig4_points import MODELS, k1_values, section_measures
from rig.sweep import SweepResult

TOL = 1e-5  # m, the study's distinct_tol


def _logistic(n: int, r: float = 3.9, x: float = 0.3) -> np.ndarray:
    """A chaotic sequence (the logistic map at r = 3.9), spread over 10 mm."""
    out = []
    for _ in range(n):
        x = r * x * (1 - x)
        out.append(x)
    return 1e-2 * np.array(out)


def test_period_measures_of_known_sequences():
    # period 1 at 83 and 84 N/m, a period doubling to 2 at 85, chaos at 86 (60 section points each)
    seqs = {83.0: np.full(60, 0.02), 84.0: np.full(60, 0.021),
            85.0: np.tile([0.020, 0.022], 30), 86.0: 0.02 + _logistic(60)}
    points = [{"model": "simplified", "k1": k} for k in seqs]
    results = [section_measures("slip", xs, TOL) for xs in seqs.values()]
    res = SweepResult(points, results, [None] * 4, [0.0] * 4)
    reg = regimes(res, "simplified", "slip", TOL)
    assert reg["repeat_lag"] == [1, 1, 2, 0]
    assert reg["n_distinct"][:3] == [1, 1, 2] and reg["n_distinct"][3] > 40
    assert reg["k1_count_by_period"] == {"1": 2, "2": 1, "irregular": 1}
    assert reg["period_doublings_along_k1"] == [{"k1_from": 84.0, "k1_to": 85.0, "period_from": 1, "period_to": 2}]
    assert reg["flip_k1_n_m"] == [85.0]                   # the period-2 return map has slope -1
    assert reg["irregular_k1_min_n_m"] == reg["irregular_k1_max_n_m"] == 86.0
    assert reg["irregular_fraction"] == 0.25 and reg["longest_irregular_run_n_m"] == [86.0, 86.0]
    assert regimes(res, "full", "slip", TOL)["irregular_fraction"] is None     # no point of that model


def test_k1_grid_and_bad_input():
    p = fig4_parameters()
    k = k1_values(p)
    assert k[0] == 83.0 and k[-1] == 88.0 and k.size == 201 and np.allclose(np.diff(k), 0.025)
    assert k1_values(p.updated(k1_count=5001))[1] == 83.001        # the paper's resolution
    with pytest.raises(ParameterError, match="k1_count"):
        study_setup(p.updated(k1_count=2.5))
    with pytest.raises(ParameterError, match="k1_min"):
        k1_values(p.updated(k1_min=89))
    with pytest.raises(ParameterError, match="t_transient"):
        study_setup(p.updated(t_transient=20), duration=10)
    with pytest.raises(ParameterError, match="unknown parameter 'k1'.*'k1_min'"):
        experiments.get("fig4-bifurcation").setup({"k1": 85})


def test_quick_keeps_what_the_user_set():
    p, fixed = study_setup(fig4_parameters().updated(k1_count=3), quick=True)
    assert p["k1_count"] == 3 and p["t_transient"] == 5.0 and fixed["duration_s"] == 10.0
    assert p.parameter("k1_count").source == "set by user"
    assert p.parameter("t_transient").source.startswith("--quick")


def test_bad_set_leaves_no_output(tmp_path):
    with pytest.raises(ParameterError, match="k1_count"):
        experiments.run("fig4-bifurcation", {"k1_count": 0}, out=tmp_path, progress=None)
    with pytest.raises(ParameterError, match="option 'model'|unknown option|unknown parameter 'model'"):
        experiments.run("fig4-bifurcation", {"model": "full"}, out=tmp_path, progress=None)
    assert list(tmp_path.iterdir()) == []


def test_quick_run_writes_the_diagram(tmp_path):
    exp = experiments.get("fig4-bifurcation")
    assert exp.rig == "lab-stand" and exp.long
    outcome = experiments.run(exp, {"k1_count": 4}, out=tmp_path, quick=True, progress=None)  # 4 of the quick 11
    s, out = outcome.summary, outcome.folder
    m = s["measured"]
    assert s["quick"] and m["resolution"]["k1_count_per_model"] == 4
    assert m["setup"]["duration_s"] == 10.0 and m["cost"]["points"] == 8 and m["cost"]["points_per_s"] > 0
    assert json.loads((out / "summary.json").read_text())["experiment"] == "fig4-bifurcation"
    assert {p.name for p in out.iterdir()} == {"bifurcation.parquet", "sweep.parquet", "bifurcation.png",
                                               "run.rrd", "summary.json"}
    table = pq.read_table(out / "bifurcation.parquet")
    assert table.column_names == ["k1_n_m", "model", "section", "poincare_x_m"]
    assert set(table.column("model").to_pylist()) == set(MODELS)
    assert set(pq.read_table(out / "sweep.parquet").column("model").to_pylist()) == set(MODELS)
    x = np.array(table.column("poincare_x_m"))
    assert np.all(np.isfinite(x)) and 0.0 < x.min() < x.max() < 0.05      # block displacements, m
    for name in MODELS:
        mm = m["models"][name]
        assert not mm["failed_points"]
        for section in ("poincare", "slip"):
            reg = mm[section]
            assert reg["k1_n_m"] == list(k1_values(fig4_parameters().updated(k1_count=4)))
            assert sum(reg["k1_count_by_period"].values()) == 4
            # the table holds every section point the summary counts
            rows = [k for k, mod, sec in zip(table.column("k1_n_m").to_pylist(), table.column("model").to_pylist(),
                                              table.column("section").to_pylist()) if (mod, sec) == (name, section)]
            assert [rows.count(k) for k in reg["k1_n_m"]] == reg["n_points"]
        assert min(mm["poincare"]["n_points"]) > 10
    # the two models are different machines: their sections differ
    rows = list(zip(table.column("model").to_pylist(), x))
    assert [v for k, v in rows if k == "simplified"] != [v for k, v in rows if k == "full"]
    assert (out / "bifurcation.png").stat().st_size > 20_000
    from rerun.chunk import RrdReader
    paths = {str(p) for p in RrdReader(str(out / "run.rrd")).store().schema().entity_paths()}
    assert {"/diagram/poincare/simplified", "/diagram/slip/full", "/setup", "/parameters"} <= paths
    # the checkpoint stays in the experiment's cache: the same run again computes nothing
    again = experiments.run(exp, {"k1_count": 4}, out=tmp_path, quick=True, progress=None)
    assert again.folder != outcome.folder
    assert again.summary["measured"]["cost"]["computed"] == 0 and again.summary["measured"]["cost"]["resumed"] == 8
    assert again.summary["measured"]["models"] == m["models"]


def test_the_regimes_table_counts_periods_and_finds_the_edges_of_chaos():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "scenarios" / "fig4_regimes.py"
    spec = importlib.util.spec_from_file_location("fig4_regimes", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    lags = [1, 1, 0, 0, 2, 1]           # period 1, chaos from 83.2, period 2 at 83.4, period 1 again
    k1 = [83.0, 83.1, 83.2, 83.3, 83.4, 83.5]
    changes = [{"k1_to": k1[i + 1], "period_from": lags[i], "period_to": lags[i + 1]}
               for i in range(len(k1) - 1) if lags[i] != lags[i + 1]]
    slip = {"repeat_lag": lags, "k1_n_m": k1, "regime_changes": changes, "irregular_fraction": 2 / 6,
            "longest_irregular_run_n_m": [83.2, 83.3]}
    summary = {"wall_time_s": 12.0, "measured": {
        "setup": {"duration_s": 40.0}, "engine": "batched",
        "cost": {"points": 6, "sweep_wall_s": 10.0, "points_per_s": 0.6},
        "models": {"full": {"slip": slip, "paper_chaos_end_n_m": 84.55}}}}
    row = mod.table(summary).splitlines()[2]
    assert row.startswith("| full | 6 | 3 / 1 / 0 / 0 / 2 | 33.3 % | 83.200-83.300 | 83.200 | none |")
