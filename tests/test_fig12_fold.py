"""Fig. 12's fold of limit cycles in the basin study: continuation on the regularized law gives
the lowest mu with a sustained oscillation per preload, drawn beside the basin's bracket; the
released runs find the cycle only at or above it."""
import numpy as np

from rig import experiments


def test_quick_basin_study_draws_the_fold_beside_the_bracket(tmp_path):
    outcome = experiments.run("shaft-basin", {}, out=tmp_path, quick=True, progress=None)
    m = outcome.summary["measured"]
    folds = {f["F"]: f for f in m["fold_of_cycles"]["by_F"]}
    assert sorted(folds) == [8.0, 35.0] and m["fold_of_cycles"]["eps_steps"] == [[1e-2, 4e-4]]
    for F, f in folds.items():
        assert f["kind"] == "fold" and f["by_eps"][0]["cycle_size_m"] > 0.1, f
        assert 0.3 < f["fold_fraction_of_mu_c"] < 1.0                 # below the linear critical mu: subcritical
        lowest = [ln["lowest_cycle_mu"] for ln in m["lines"] if ln["F"] == F and np.isfinite(ln["lowest_cycle_mu"])]
        assert lowest and f["fold_mu"] <= min(lowest) and f["fold_below_lowest_cycle"]
    # at the paper's red dot preload the bistable region is wide, at 8 N narrow
    assert folds[35.0]["fold_fraction_of_mu_c"] < 0.6 < 0.95 < folds[8.0]["fold_fraction_of_mu_c"]
    assert (outcome.folder / "fig12_basin.png").stat().st_size > 20_000
