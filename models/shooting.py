"""Periodic orbits of autonomous flows x' = f(x, lam) by single shooting, with their Floquet
multipliers, as problems for ``models.continuation``.

The unknowns are the start x0 (n) and the period T; the equations are the return
phi_T(x0) - x0 = 0 and a phase condition a.x0 = b that puts x0 on a section hyperplane
(the stand: the slip onset). Newton on them needs the monodromy matrix M = d phi_T / d x0,
taken by finite differences of the flow (one trajectory per coordinate, all integrated in
one call, with the same steps), the flow at the end f(phi_T(x0)) for d/dT and one more
trajectory for d/dlam. The Floquet multipliers are the eigenvalues of M; the one nearest
+1 belongs to the flow direction (trivial) and is dropped (docs/chaos_and_periodic_orbits.md).

:func:`rk4_flow` integrates any numba-compiled ``rates(c, s, out)`` (constants ``c`` per
trajectory) by the classical RK4 with T / n_steps: the textbook checks and the stern bearing
use it, the stand has its own compiled flow (``models.lab_stand_orbits``).
"""
from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from models.continuation import ContinuationError, Evaluation, Problem
from models.rk4 import rk4_step


@numba.njit
def _rk4_flow(rates, C, X, T, n_steps, out):
    n = X.shape[1]
    k1, k2, k3, k4, tmp = np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    h = T / n_steps
    for i in range(X.shape[0]):
        s, c = X[i].copy(), C[i]
        for _ in range(n_steps):
            rk4_step(rates, c, s, h, k1, k2, k3, k4, tmp)
        out[i] = s


def rk4_flow(rates, C, X, T: float, n_steps: int) -> np.ndarray:
    """phi_T of every row of ``X`` (m, n) under ``rates`` with the constants ``C[i]`` (m, k),
    by ``n_steps`` RK4 steps of T / n_steps."""
    out = np.empty_like(np.asarray(X, float))
    _rk4_flow(rates, np.ascontiguousarray(C, float), np.ascontiguousarray(X, float), float(T), int(n_steps), out)
    return out


@dataclass
class ShootingProblem(Problem):
    """Periodic orbits of a flow as a continuation problem: u = (x0, T), parameter lam.

    Parameters
    ----------
    flow : callable(X (m, n), T, lams (m,)) -> (m, n)
        phi_T of each row, row i at the parameter lams[i].
    rates : callable(x (n,), lam) -> (n,)
        f(x, lam) at one state.
    a, b : array (n,), float
        The section a.x0 = b on which the orbit starts.
    eps : array (n,)
        Finite-difference steps of the coordinates; ``eps_lam`` that of lam.
    """

    flow: object
    rates: object
    a: np.ndarray
    b: float
    eps: np.ndarray
    eps_lam: float

    def evaluate(self, u, lam):
        x0, T = np.asarray(u[:-1], float), float(u[-1])
        n = x0.size
        X = np.tile(x0, (n + 2, 1))
        X[1:n + 1] += np.diag(self.eps)
        lams = np.full(n + 2, lam)
        lams[-1] += self.eps_lam
        XT = _finite(self.flow(X, T, lams), T, lam)
        M = ((XT[1:n + 1] - XT[0]) / self.eps[:, None]).T
        G_u = np.zeros((n + 1, n + 1))
        G_u[:n, :n] = M - np.eye(n)
        G_u[:n, n] = self.rates(XT[0], lam)
        G_u[n, :n] = self.a
        G = np.append(XT[0] - x0, self.a @ x0 - self.b)
        G_lam = np.append((XT[-1] - XT[0]) / self.eps_lam, 0.0)
        return Evaluation(G, G_u, G_lam, nontrivial_multipliers(M))

    def residual(self, u, lam):
        x0, T = np.asarray(u[:-1], float), float(u[-1])
        xT = _finite(self.flow(x0[None], T, np.array([lam])), T, lam)[0]
        return np.append(xT - x0, self.a @ x0 - self.b)

    def monodromy(self, u, lam) -> np.ndarray:
        """The monodromy matrix M at (u, lam)."""
        x0, T = np.asarray(u[:-1], float), float(u[-1])
        n = x0.size
        X = np.tile(x0, (n + 1, 1))
        X[1:] += np.diag(self.eps)
        XT = self.flow(X, T, np.full(n + 1, lam))
        return ((XT[1:] - XT[0]) / self.eps[:, None]).T


def _finite(XT: np.ndarray, T: float, lam: float) -> np.ndarray:
    """The flow's end states, or a ContinuationError where one is not finite."""
    if not np.all(np.isfinite(XT)):
        raise ContinuationError(f"the flow over T = {T:g} at lam = {lam:.8g} left the finite numbers")
    return XT


def nontrivial_multipliers(M: np.ndarray) -> np.ndarray:
    """The eigenvalues of the monodromy matrix ``M`` without the one nearest +1 (the flow's)."""
    rho = np.linalg.eigvals(M)
    return np.delete(rho, int(np.argmin(np.abs(rho - 1.0))))


def flip_eigenvector(M: np.ndarray) -> np.ndarray:
    """The real eigenvector of ``M`` for its multiplier nearest -1 (the doubled orbit's direction)."""
    rho, vec = np.linalg.eig(M)
    return np.real(vec[:, int(np.argmin(np.abs(rho + 1.0)))])
