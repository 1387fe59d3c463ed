"""The stern bearing's cycles by shooting on the regularized friction law: the law is the
model's in pure slip, and the fold of cycles found by continuation is where sustained
oscillation begins in runs of the same equations (Fig. 12 set, F = 35 N, k_nl = 10)."""
import numpy as np
import pytest

from models import stern_bearing as sb
from models.shooting import rk4_flow
from models.stern_bearing_orbits import MU, BearingCycles, constants, fold_mu, regularized_rates

EPS, H = 1e-2, 4e-4


def _fig12(F=35.0):
    return sb.paper_parameters().updated(k_nl=10.0, F=F)


def test_regularized_law_is_the_models_in_pure_slip():
    p = _fig12()
    c = constants(p, 1e-4)
    rng = np.random.default_rng(0)
    for _ in range(20):
        z = np.array([rng.uniform(-1, 1), rng.uniform(0.1, 2.0), rng.uniform(-1, 0.4), rng.uniform(-1, 1)])
        out = np.empty(4)
        regularized_rates(c, z, out)
        ref = sb.rhs(0.0, z, p)
        assert np.allclose(out, ref, rtol=1e-12, atol=1e-12)


def test_fold_of_cycles_bounds_sustained_oscillation():
    p = _fig12()
    mu_c = sb.critical_mu(p)
    mu_fold, branch = fold_mu(p, EPS, H, 1.0, 1.02 * mu_c)
    assert 0.3 * mu_c < mu_fold < 0.9 * mu_c                       # a wide subcritical region
    folds = [e for e in branch.events if e.kind == "fold"]
    assert np.min(np.abs(folds[0].solution.multipliers - 1.0)) < 2e-2
    start = folds[0].solution.u[None, :4]          # on the cycle at the fold

    def late_speed(mu):             # largest x' over the last 10 of 150 s from there
        c = constants(p, EPS)
        c[MU] = mu
        z = rk4_flow(regularized_rates, c[None], start, 140.0, int(140.0 / H))
        peak = 0.0
        for _ in range(100):
            z = rk4_flow(regularized_rates, c[None], z, 0.1, int(0.1 / H))
            peak = max(peak, z[0, 2])
        return peak

    assert late_speed(mu_fold + 0.01) > 0.9 * p["v_b"]          # stick-slip lives just above the fold
    assert late_speed(mu_fold - 0.01) < 0.5 * p["v_b"]          # and dies out just below it
    eq = sb.equilibrium({**p, "mu": 1.02 * mu_c})
    guess = BearingCycles(constants(p, EPS), H).guess([float(eq.x) + 1.0, float(eq.y), 0.0, 0.0], 1.02 * mu_c, 40.0)
    assert guess[-1] == pytest.approx(branch.solutions[0].u[-1], rel=1e-2)   # the run settles on the branch
