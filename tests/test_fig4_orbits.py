"""fig4-orbits in its quick form: the simplified model's period-1 branch from its seed, its
period doubling located where a multiplier passes through -1, stable on one side only, drawn
over the brute-force diagram; a seed outside the swept k1 is refused."""
import numpy as np
import pyarrow.parquet as pq
import pytest

from models.parameters import ParameterError
from rig import experiments


def test_quick_orbits_locate_the_simplified_models_period_doubling(tmp_path):
    exp = experiments.get("fig4-orbits")
    assert exp.rig == "lab-stand"
    outcome = experiments.run(exp, {"models": "simplified", "branch_points": 16, "max_period": 1}, out=tmp_path,
                              quick=True, progress=None)
    m, out = outcome.summary["measured"], outcome.folder
    assert {p.name for p in out.iterdir()} >= {"orbits.png", "branches.parquet", "bifurcations.parquet",
                                               "summary.json"}
    assert (out / "orbits.png").stat().st_size > 30_000
    s = m["models"]["simplified"]
    assert s["seed_k1_n_m"] == [86.6] and not s["failed_starts"]
    (pd,) = [e for e in s["bifurcations"] if e["kind"] == "period doubling"]
    assert pd["located"] and min(pd["bracket_n_m"]) < pd["k1_n_m"] < max(pd["bracket_n_m"])
    assert 85.5 < pd["k1_n_m"] < 86.5 and pd["period"] == 1
    assert min(abs(complex(*z) + 1.0) for z in pd["multipliers"]) < 1e-4        # a multiplier at -1
    down = [b for b in s["branches"] if b["direction"] == "down"][0]
    k, st = np.array(down["k1_n_m"]), np.array(down["stable"])
    assert st[k > pd["k1_n_m"] + 1e-3].all() and not st[k < pd["k1_n_m"] - 1e-3].any()
    assert s["stable_k1_n_m"]["1"][0][0] == pytest.approx(k[st].min())
    # every branch point's slip onsets lie on the diagram's scale (m), one per slip of the orbit
    assert all(len(x) == 1 and 0.02 < x[0] < 0.026 for x in down["slip_x_m"])
    events = pq.read_table(out / "bifurcations.parquet").to_pylist()
    assert [(e["model"], e["kind"]) for e in events] == [("simplified", "period doubling")]
    assert m["diagram"]["simplified"]["k1_n_m"][0] == 83.0 and len(m["diagram"]["simplified"]["class"]) == 21


def test_a_seed_outside_the_sweep_is_refused(tmp_path):
    with pytest.raises(ParameterError, match="seed_k1_full = 90 N/m must lie in k1_min-k1_max"):
        experiments.run("fig4-orbits", {"seed_k1_full": 90.0}, out=tmp_path, quick=True, progress=None)
    assert list(tmp_path.iterdir()) == []
