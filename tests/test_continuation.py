"""The shooting and continuation core on textbook cases with known answers: the Hopf normal
form with a quintic term (a branch of cycles r^2 = (1 +- sqrt(1 + 4 mu)) / 2 and its fold at
mu = -1/4), the logistic map (period doublings at r = 3 and 1 + sqrt 6), the delayed
logistic map (a torus, Neimark-Sacker, at r = 2)."""
import math

import numba
import numpy as np
import pytest

from models.continuation import Continuation, MapProblem
from models.shooting import ShootingProblem, rk4_flow


@numba.njit
def _hopf(c, s, out):                # r' = r (mu + r^2 - r^4), theta' = 1
    r2 = s[0] * s[0] + s[1] * s[1]
    g = c[0] + r2 - r2 * r2
    out[0] = g * s[0] - s[1]
    out[1] = s[0] + g * s[1]


def _hopf_problem(n_steps=400):
    def flow(X, T, lams):
        return rk4_flow(_hopf, lams[:, None], X, T, n_steps)

    def rates(x, lam):
        out = np.empty(2)
        _hopf(np.array([lam]), x, out)
        return out

    return ShootingProblem(flow, rates, np.array([0.0, 1.0]), 0.0, np.full(2, 1e-7), 1e-7)


def test_hopf_normal_form_cycles_and_their_fold():
    cont = Continuation(_hopf_problem(), scale=np.array([1.0, 1.0, 1.0, 1.0]), ds=0.05, ds_max=0.1, lam_tol=1e-7)
    mu0 = -0.04                                         # from the outer cycle, around the fold, to the inner
    first = cont.start(np.array([math.sqrt((1 + math.sqrt(1 + 4 * mu0)) / 2), 0.0, 2 * math.pi]), mu0, direction=-1.0)
    branch = cont.run(first, 80, lam_range=(-0.3, mu0))
    folds = [e for e in branch.events if e.kind == "fold"]
    assert len(folds) == 1
    fold = folds[0].solution
    assert fold.lam == pytest.approx(-0.25, abs=1e-5)
    assert fold.u[0] ** 2 == pytest.approx(0.5, abs=1e-3)
    for s in branch.solutions:
        r2 = s.u[0] ** 2
        assert s.lam == pytest.approx(r2 * r2 - r2, abs=1e-6)             # mu + r^2 - r^4 = 0
        assert s.u[2] == pytest.approx(2 * math.pi, rel=1e-9)
        (rho,) = s.multipliers
        assert rho.real == pytest.approx(math.exp(2 * math.pi * 2 * r2 * (1 - 2 * r2)), rel=1e-4, abs=1e-9)
    outer = [s for s in branch.solutions if s.u[0] ** 2 > 0.55]
    inner = [s for s in branch.solutions if s.u[0] ** 2 < 0.45]
    assert outer and inner and all(s.unstable == 0 for s in outer) and all(s.unstable == 1 for s in inner)


def _logistic(period):
    return MapProblem(lambda x, r: r * x * (1 - x), lambda x, r: np.array([[r * (1 - 2 * x[0])]]),
                      lambda x, r: x * (1 - x), period)


def test_logistic_map_period_doublings():
    cont = Continuation(_logistic(1), scale=np.ones(2), ds=0.05, ds_max=0.05, lam_tol=1e-9)
    branch = cont.run(cont.start(np.array([0.6]), 2.5), 40, lam_range=(0.0, 3.2))
    (pd,) = [e for e in branch.events if e.kind == "period doubling"]
    assert pd.solution.lam == pytest.approx(3.0, abs=1e-8)
    # the doubled branch, from a start beside the period-1 point
    cont2 = Continuation(_logistic(2), scale=np.ones(2), ds=0.02, ds_max=0.02, lam_tol=1e-9)
    x_star = 1 - 1 / 3.1
    two = cont2.start(np.array([x_star + 0.15]), 3.1)
    assert abs(two.u[0] - x_star) > 0.05                                # not the period-1 point
    branch2 = cont2.run(two, 40, lam_range=(3.0, 3.5))
    pd2 = [e for e in branch2.events if e.kind == "period doubling"]
    assert pd2 and pd2[0].solution.lam == pytest.approx(1 + math.sqrt(6), abs=1e-8)


def test_delayed_logistic_map_torus():
    """x' = r x (1 - y), y' = x: the fixed point's multipliers have |rho|^2 = r - 1."""
    P = MapProblem(lambda x, r: np.array([r * x[0] * (1 - x[1]), x[0]]),
                   lambda x, r: np.array([[r * (1 - x[1]), -r * x[0]], [1.0, 0.0]]),
                   lambda x, r: np.array([x[0] * (1 - x[1]), 0.0]))
    cont = Continuation(P, scale=np.ones(3), ds=0.05, ds_max=0.05, lam_tol=1e-9)
    branch = cont.run(cont.start(np.array([0.4, 0.4]), 1.7), 20, lam_range=(0.0, 2.3))
    (ns,) = [e for e in branch.events if e.kind == "torus"]
    assert ns.solution.lam == pytest.approx(2.0, abs=1e-8)
    assert np.allclose(np.abs(ns.solution.multipliers), 1.0, atol=1e-7)
