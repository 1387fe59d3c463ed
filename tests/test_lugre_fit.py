"""Identification of eq. (5): the robust fit recovers known parameters; bad files fail clearly."""
import json

import numpy as np
import pytest

from models.friction_fit import NAMES, FitError, fit_stribeck
from models.lugre import steady_friction
from rig.cli import main
from rig.lugre.fit import FitFileError, fit_file

TRUE = dict(Fc=0.061, Fs=0.1799, vs=0.3316, sigma2=0.0203)   # NBR, Table 1


def synthetic(seed, n_outliers=5, noise=0.002):
    """80 points on v in [-1, 1] m/s, Gaussian noise, a few gross outliers (0.04-0.08)."""
    rng = np.random.default_rng(seed)
    v = np.concatenate([np.linspace(-1.0, -0.01, 40), np.linspace(0.01, 1.0, 40)])
    F = steady_friction(v, **TRUE) + rng.normal(0.0, noise, v.size)
    idx = rng.choice(v.size, n_outliers, replace=False)
    F[idx] += rng.choice([-1, 1], n_outliers) * rng.uniform(0.04, 0.08, n_outliers)
    return v, F


def test_exact_data_are_recovered_exactly():
    v, _ = synthetic(0)
    r = fit_stribeck(v, steady_friction(v, **TRUE))
    assert [r.params[k] for k in NAMES] == pytest.approx([TRUE[k] for k in NAMES], rel=1e-6)


def test_robust_fit_recovers_parameters_and_beats_least_squares():
    """Over 30 noisy data sets with 5 outliers each (measured when written: robust median
    errors Fc 3 %, Fs 0.3 %, vs 1.1 %, sigma2 10 %; plain 23 %, 2 %, 6 %, 73 %):
    tolerance on the median relative error: Fc 6 %, Fs 1 %, vs 3 %, sigma2 20 %; the 95 %
    intervals hold the truth in >= 80 % of cases; robust beats plain in >= 80 % of sets."""
    err_rob, err_ls, covered = [], [], []
    for seed in range(30):
        v, F = synthetic(seed)
        rob, ls = fit_stribeck(v, F), fit_stribeck(v, F, robust=False)
        err_rob.append([abs(rob.params[k] / TRUE[k] - 1) for k in NAMES])
        err_ls.append([abs(ls.params[k] / TRUE[k] - 1) for k in NAMES])
        covered.append([rob.ci95[k][0] <= TRUE[k] <= rob.ci95[k][1] for k in NAMES])
        assert np.sum(rob.weights == 0) >= 3          # the outliers are found
    med = np.median(err_rob, axis=0)
    assert np.all(med < [0.06, 0.01, 0.03, 0.20]), med
    assert np.all(np.mean(covered, axis=0) >= 0.8)
    better = np.sum(err_rob, axis=1) < np.sum(err_ls, axis=1)
    assert np.mean(better) >= 0.8
    assert np.all(np.median(err_rob, axis=0) < np.median(err_ls, axis=0))


def test_too_few_points_and_nan():
    with pytest.raises(FitError, match="need at least 5"):
        fit_stribeck([0.1, 0.2, 0.3, 0.4], [0.1, 0.1, 0.1, 0.1])
    with pytest.raises(FitError, match="NaN"):
        fit_stribeck([0.1, 0.2, np.nan, 0.4, 0.5], [0.1] * 5)


def _write(tmp_path, text, name="data.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.mark.parametrize("text,match", [
    ("a,b\n1,2\n", "cannot find a velocity column"),
    ("v,F\n" + "".join(f"{0.1 * i},0.1\n" for i in range(1, 7)) + "0.8,nan\n", "NaN"),
    ("v,F\n0.1,0.2\n0.2,0.1\n0.3,0.1\n", "needs at least 5"),
    ("v,F\n0.1,0.2\n0.2,abc\n", "not a number"),
    ("", "empty"),
])
def test_bad_files_give_clear_errors_and_no_output(tmp_path, text, match):
    out = tmp_path / "out"
    with pytest.raises(FitFileError, match=match):
        fit_file(_write(tmp_path, text), out)
    assert not out.exists()


def test_rig_fit_cli(tmp_path, capsys):
    v, F = synthetic(1)
    lines = "speed,cof\n" + "".join(f"{a},{b}\n" for a, b in zip(v, F))
    path = _write(tmp_path, lines)
    out = tmp_path / "fit"
    assert main(["fit", str(path), "--columns", "speed,cof", "--out", str(out)]) == 0
    s = json.loads((out / "fit.json").read_text())
    assert set(s["robust"]["params"]) == set(NAMES)
    assert (out / "fit.png").stat().st_size > 10000 and (out / "residuals.csv").exists()
    assert "95 % CI" in capsys.readouterr().out
    assert main(["fit", str(path), "--columns", "v,F", "--out", str(out)]) == 2
    assert "not found" in capsys.readouterr().err


@pytest.mark.parametrize("fraction", [0.01, 0.03, 0.10])
def test_gross_outliers_do_not_own_the_fit(fraction):
    """1, 3 and 10 % of 100 points replaced by gross outliers (|F| = 10 to 1e6, either sign):
    over 5 data sets the robust fit lands within 1 % of the robust fit of the clean points
    alone (every outlier gets weight 0), and within Fc 10 %, Fs 2 %, vs 5 %, sigma2 40 % of
    the truth (the clean fit's own scatter at this noise: sigma2 up to ~25 %)."""
    for seed in range(5):
        v, F = synthetic(seed, n_outliers=0)
        rng = np.random.default_rng(100 + seed)
        n = max(1, round(fraction * v.size))
        idx = rng.choice(v.size, n, replace=False)
        bad = F.copy()
        bad[idx] = rng.choice([-1, 1], n) * 10 ** rng.uniform(1, 6, n)
        keep = np.setdiff1d(np.arange(v.size), idx)
        clean, r = fit_stribeck(v[keep], F[keep]), fit_stribeck(v, bad)
        assert np.all(r.weights[np.isin(np.flatnonzero(v != 0), idx)] == 0)
        assert [r.params[k] for k in NAMES] == pytest.approx([clean.params[k] for k in NAMES], rel=0.01)
        err = [abs(r.params[k] / TRUE[k] - 1) for k in NAMES]
        assert np.all(np.array(err) < [0.10, 0.02, 0.05, 0.40]), (seed, err)


def test_one_outlier_of_1e6_among_59_points():
    """The issue's case: ``0.1,1e6`` among 59 clean points gave Fc = -1.1e13 from a plain
    least-squares start."""
    v = np.linspace(0.01, 1.0, 60)
    F = steady_friction(v, **TRUE) + np.random.default_rng(1).normal(0, 0.002, v.size)
    F[9] = 1e6
    r = fit_stribeck(v, F)
    assert r.weights[9] == 0
    assert r.params["Fc"] == pytest.approx(TRUE["Fc"], rel=0.05)
    assert r.params["Fs"] == pytest.approx(TRUE["Fs"], rel=0.02)
