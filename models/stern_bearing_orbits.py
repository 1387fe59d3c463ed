"""Limit cycles of the stern-bearing model by shooting, continued in the friction coefficient:
the fold of cycles that bounds the subcritical (bistable) region of the paper's Fig. 12.

The model's friction ``mu N sgn(v_b - x')`` is set-valued in stick. Shooting needs a flow
with a monodromy matrix; the choice made here is the **regularized law**
``mu N tanh((v_b - x') / eps)``: the flow is smooth, stick becomes creep at a relative
velocity of order eps (m/s), and the cycles converge to those of the set-valued law as eps
-> 0 (measured by :func:`fold_mu` at decreasing eps; docs/chaos_and_periodic_orbits.md). The
other way, saltation matrices at the stick-slip switches of the event-driven solution
(``models.stern_bearing_ref``), is not taken. The contact law and the stiffness projections
are those of ``models.stern_bearing`` (contact lost where N would pull).

Below the linear critical mu_c a subcritical Hopf point leaves the equilibrium stable while a
stable stick-slip cycle surrounds an unstable one; the two merge at the fold mu_fold, the
lowest mu with a sustained oscillation: the exact boundary of the region that the basin study
brackets by released runs.
"""
from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np
from numba.extending import register_jitable

from models import stern_bearing as sb
from models.continuation import Branch, Continuation
from models.shooting import ShootingProblem, rk4_flow

register_jitable(sb.contact_force)
#: The constants of :func:`regularized_rates`, in order.
CONSTANTS = ("m", "k11", "kc", "ks", "c1", "c2", "k2", "k_nl", "F", "mu", "v_b", "eps")
MU = CONSTANTS.index("mu")


@numba.njit
def regularized_rates(c, z, out):
    """The state derivative of z = (x, y, x', y') with the regularized friction law."""
    m, k11, kc, ks, c1, c2, k2, k_nl, F, mu, v_b, eps = c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8], \
        c[9], c[10], c[11]
    n = sb.contact_force(z[1], k2, k_nl, np)
    out[0], out[1] = z[2], z[3]
    out[2] = (mu * n * np.tanh((v_b - z[2]) / eps) - c1 * z[2] - k11 * z[0] - kc * z[1]) / m
    out[3] = (F - c2 * z[3] - kc * z[0] - ks * z[1] - n) / m


def constants(p, eps: float) -> np.ndarray:
    """The constants (:data:`CONSTANTS`) of the parameter set ``p`` (``models.stern_bearing``
    names) with the regularization ``eps`` (m/s)."""
    st = sb.stiffness(p["k"], p["k1"], p["theta_deg"])
    values = {"m": p["m"], "k11": float(st.k11), "kc": float(st.kc), "ks": float(st.ks), "c1": p["c1"],
              "c2": p["c2"], "k2": p["k2"], "k_nl": p["k_nl"], "F": p["F"], "mu": p["mu"], "v_b": p["v_b"], "eps": eps}
    return np.array([values[k] for k in CONSTANTS], float)


@dataclass
class BearingCycles:
    """The cycles of the regularized model for constants ``c`` (their mu replaced), RK4 with
    the step ``h`` (s), starting on the section x' = 0."""

    c: np.ndarray
    h: float

    def __post_init__(self):
        self.c = np.asarray(self.c, float)
        self.scale = np.array([0.1, 0.1, 0.1, 0.1])
        self.problem = ShootingProblem(self.flow, self.rates, np.array([0.0, 0.0, 1.0, 0.0]), 0.0,
                                       1e-7 * self.scale, 1e-7)

    def flow(self, X, T, lams):
        C = np.tile(self.c, (X.shape[0], 1))
        C[:, MU] = lams
        return rk4_flow(regularized_rates, C, X, T, max(1, int(round(T / self.h))))

    def rates(self, z, lam):
        c = self.c.copy()
        c[MU] = lam
        out = np.empty(4)
        regularized_rates(c, np.asarray(z, float), out)
        return out

    def guess(self, z0, mu: float, t_settle: float, dt: float = 1e-3):
        """(z0, T) on the section from a run of ``t_settle`` s from ``z0`` at ``mu``: the last
        downward crossing of x' = 0 and the time since the one before."""
        c = self.c.copy()
        c[MU] = mu
        n = int(round(dt / self.h))
        zs, z = [], np.asarray(z0, float)[None]
        for _ in range(int(round(t_settle / dt))):
            z = rk4_flow(regularized_rates, c[None], z, dt, n)
            zs.append(z[0])
        zs = np.array(zs)
        k = np.flatnonzero((zs[:-1, 2] > 0) & (zs[1:, 2] <= 0))
        if k.size < 2:
            raise ValueError(f"no sustained oscillation after {t_settle:g} s at mu = {mu:g}")
        q = zs[k, 2] / (zs[k, 2] - zs[k + 1, 2])
        x = zs[k[-1]] + q[-1] * (zs[k[-1] + 1] - zs[k[-1]])
        return np.append(x, dt * ((k[-1] + q[-1]) - (k[-2] + q[-2])))

    def continuation(self, ds: float = 0.05, ds_max: float = 0.2) -> Continuation:
        return Continuation(self.problem, np.concatenate([self.scale, [1.0, 0.2]]), ds=ds, ds_min=1e-7,
                            ds_max=ds_max, tol=1e-8, lam_tol=1e-7)


def fold_mu(p, eps: float, h: float, release: float, mu_start: float, t_settle: float = 60.0,
            n_points: int = 80) -> tuple[float, Branch]:
    """The fold of cycles (lowest mu of the stable cycle) for the parameter set ``p`` at the
    regularization ``eps`` (m/s): the stable cycle found at ``mu_start`` by a run from the
    equilibrium moved by ``release`` (m in x), continued toward lower mu to its fold.

    Returns the fold's mu and the branch (NaN if the branch reached no fold). Where the onset
    is supercritical the branch shrinks onto the Hopf point at mu_c instead, and the turning
    point located there is that point (see :func:`cycle_size`)."""
    eq = sb.equilibrium({**p, "mu": mu_start})
    cycles = BearingCycles(constants(p, eps), h)
    u0 = cycles.guess([float(eq.x) + release, float(eq.y), 0.0, 0.0], mu_start, t_settle)
    cont = cycles.continuation()
    first = cont.start(u0, mu_start, direction=-1.0)
    branch = cont.run(first, n_points, lam_range=(0.0, 3.0), events=("fold",))
    folds = [e.solution.lam for e in branch.events if e.kind == "fold"]
    return (folds[0] if folds else float("nan")), branch


def cycle_size(p, solution) -> float:
    """How far (m) a cycle's start lies from the equilibrium at its mu: 0 at a Hopf point."""
    eq = sb.equilibrium({**p, "mu": solution.lam})
    return float(np.hypot(solution.u[0] - eq.x, solution.u[1] - eq.y))
