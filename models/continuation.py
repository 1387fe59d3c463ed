"""Pseudo-arclength continuation of the zeros of G(u, lam) = 0, with the stability of each
solution from its multipliers and the bifurcations between them located.

A problem (:class:`Problem`) gives, at (u, lam), the residual G, its Jacobians dG/du and
dG/dlam and the multipliers that decide stability: the eigenvalues of the return map's
Jacobian (fixed points of maps, :class:`MapProblem`) or the non-trivial Floquet multipliers
(periodic orbits by shooting, ``models.shooting``). The branch is followed in scaled
variables z = (u, lam) / scale by Keller's pseudo-arclength method: a step ds along the unit
tangent, then Newton on G = 0 and the arclength condition t.(z - z_pred) = 0; the step
shrinks when Newton fails and grows when it converges fast (Keller 1977; Kuznetsov,
Elements of Applied Bifurcation Theory, ch. 10).

Between two solutions a test function that changes sign marks a bifurcation (:data:`TESTS`):

* **fold** (limit point): dlam/ds, the tangent's lam component;
* **period doubling** (flip): prod(1 + rho) over the multipliers, a real one through -1;
* **torus** (Neimark-Sacker): prod(rho_i rho_j - 1) over the pairs i < j (the bialternate
  product's determinant); it also vanishes where two real multipliers have the product 1 (a
  neutral saddle), so a located zero counts only with a complex pair on the unit circle.

Each is located by the secant method (Illinois variant) on the step length from the solution
before it, to ``lam_tol``. Newton is the chord method: the Jacobian of the solution before
(its full evaluation) serves every iteration, which costs only residuals; if it does not
converge, full Newton follows. :func:`switch_period_doubling` gives the start of the doubled
branch born at a period doubling.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

TESTS = ("fold", "period doubling", "torus")


class ContinuationError(RuntimeError):
    """Newton did not converge, or the branch could not be followed, and why."""


@dataclass(frozen=True)
class Evaluation:
    """A problem at (u, lam): residual, Jacobians, multipliers (complex, non-trivial ones)."""

    G: np.ndarray
    G_u: np.ndarray
    G_lam: np.ndarray
    multipliers: np.ndarray


class Problem:
    """G(u, lam) = 0 with its multipliers. Subclasses define :meth:`evaluate`, and
    :meth:`residual` where G alone is cheaper."""

    def evaluate(self, u: np.ndarray, lam: float) -> Evaluation:
        raise NotImplementedError

    def residual(self, u: np.ndarray, lam: float) -> np.ndarray:
        """G(u, lam) alone."""
        return self.evaluate(u, lam).G


@dataclass
class MapProblem(Problem):
    """Fixed points of the ``period``-th iterate of a map ``P(x, lam)`` with Jacobians
    ``P_x(x, lam)`` (n x n) and ``P_lam(x, lam)`` (n): G = P^p(x) - x, multipliers the
    eigenvalues of D(P^p)."""

    P: object
    P_x: object
    P_lam: object
    period: int = 1

    def evaluate(self, u, lam):
        x, D, d_lam = np.asarray(u, float), np.eye(len(u)), np.zeros(len(u))
        for _ in range(self.period):
            d_lam = self.P_x(x, lam) @ d_lam + self.P_lam(x, lam)
            D = self.P_x(x, lam) @ D
            x = self.P(x, lam)
        return Evaluation(x - u, D - np.eye(len(u)), d_lam, np.linalg.eigvals(D))


@dataclass
class Solution:
    """One point of a branch: unknowns ``u``, parameter ``lam``, multipliers, unit tangent
    (scaled), and the test functions there."""

    u: np.ndarray
    lam: float
    multipliers: np.ndarray
    tangent: np.ndarray
    tests: dict = field(default_factory=dict)
    evaluation: Evaluation | None = None

    @property
    def unstable(self) -> int:
        """Multipliers outside the unit circle."""
        return int(np.sum(np.abs(self.multipliers) > 1.0))


@dataclass(frozen=True)
class Event:
    """A located bifurcation: its ``kind`` (:data:`TESTS`), the solution there, the index of
    the branch point before it, and how well it is located: ``bracket`` the parameter values
    of the two branch points around it; ``located`` False where the secant did not reach
    ``lam_tol`` (the solution is then the nearer branch point)."""

    kind: str
    solution: Solution
    after: int
    bracket: tuple = ()
    located: bool = True


@dataclass
class Branch:
    """The solutions in order of arclength, the bifurcations located between them, and why
    the branch ends early (``stopped``: empty if it ran its course)."""

    solutions: list
    events: list
    stopped: str = ""

    @property
    def lam(self) -> np.ndarray:
        return np.array([s.lam for s in self.solutions])


def test_values(multipliers: np.ndarray, tangent_lam: float) -> dict:
    """The test functions (:data:`TESTS`) of a solution: their signs change at the bifurcations."""
    rho = np.asarray(multipliers, complex)
    i, j = np.triu_indices(rho.size, 1)
    return {"fold": float(tangent_lam), "period doubling": float(np.prod(1.0 + rho).real),
            "torus": float(np.prod(rho[i] * rho[j] - 1.0).real)}


def is_torus(multipliers: np.ndarray, tol: float = 1e-3) -> bool:
    """A complex pair of multipliers on the unit circle (a torus, not a neutral saddle)."""
    rho = np.asarray(multipliers, complex)
    return bool(np.any((np.abs(rho.imag) > tol) & (np.abs(np.abs(rho) - 1.0) < tol)))


@dataclass
class Continuation:
    """Pseudo-arclength continuation of a :class:`Problem`.

    Parameters
    ----------
    problem : Problem
    scale : array
        Scale of each unknown and (last) of lam: the continuation runs in z = (u, lam) / scale.
    ds, ds_min, ds_max : float
        Step length in scaled units, and its bounds.
    tol : float
        Newton's tolerance on the scaled correction and on G (divided by ``residual_scale``).
    residual_scale : array, optional
        Scale of each residual (default: the unknowns' scales).
    max_newton : int
        Newton iterations per point.
    lam_tol : float
        How closely a bifurcation is located in lam.
    """

    problem: Problem
    scale: np.ndarray
    ds: float = 0.05
    ds_min: float = 1e-6
    ds_max: float = 0.5
    tol: float = 1e-9
    residual_scale: np.ndarray | None = None
    max_newton: int = 10
    lam_tol: float = 1e-6

    def __post_init__(self):
        self.scale = np.asarray(self.scale, float)
        self.residual_scale = self.scale[:-1] if self.residual_scale is None else np.asarray(self.residual_scale)

    def _z(self, u, lam):
        return np.append(u, lam) / self.scale

    def _split(self, z):
        x = z * self.scale
        return x[:-1], float(x[-1])

    def _matrix(self, ev: Evaluation) -> np.ndarray:
        """The scaled n x (n+1) Jacobian [G_u, G_lam]."""
        n = ev.G.size
        J = np.zeros((n, n + 1))
        J[:, :n] = ev.G_u * self.scale[:-1] / self.residual_scale[:, None]
        J[:, n] = ev.G_lam * self.scale[-1] / self.residual_scale
        return J

    def correct(self, z_pred: np.ndarray, t: np.ndarray | None,
                chord: Evaluation | None = None) -> tuple[np.ndarray, Evaluation, int]:
        """Newton from ``z_pred`` on G = 0 and t.(z - z_pred) = 0 (``t`` None: lam fixed);
        with ``chord`` (an evaluation near by) its Jacobian serves every iteration."""
        z = z_pred.copy()
        n = z.size - 1
        last = np.zeros(n + 1)
        last[-1] = 1.0
        A = np.zeros((n + 1, n + 1))
        A[n] = last if t is None else t
        if chord is not None:
            A[:n] = self._matrix(chord)
        dz = np.full(n + 1, np.inf)
        for it in range(1, self.max_newton + (5 if chord is not None else 1)):
            u, lam = self._split(z)
            if chord is None:
                ev = self.problem.evaluate(u, lam)
                A[:n], G = self._matrix(ev), ev.G
            else:
                G = self.problem.residual(u, lam)
            rhs = np.append(G / self.residual_scale, 0.0 if t is None else t @ (z - z_pred))
            if np.max(np.abs(dz)) < self.tol and np.max(np.abs(rhs[:n])) < 1e3 * self.tol:
                return z, (self.problem.evaluate(u, lam) if chord is not None else ev), it
            previous = np.max(np.abs(dz))
            try:
                dz = np.linalg.solve(A, -rhs)
            except np.linalg.LinAlgError as e:
                raise ContinuationError(f"singular Newton system at lam = {lam:.10g}") from e
            if not np.all(np.isfinite(dz)) or (chord is not None and np.max(np.abs(dz)) > 0.5 * previous):
                break                      # the chord iteration does not contract: full Newton
            z = z + dz
        if chord is not None:
            return self.correct(z_pred, t)
        raise ContinuationError(f"Newton did not converge in {self.max_newton} iterations near lam = "
                                f"{self._split(z)[1]:.10g} (last correction {np.max(np.abs(dz)):.2e})")

    def tangent(self, ev: Evaluation, previous: np.ndarray | None) -> np.ndarray:
        """The unit tangent (scaled) of the branch, oriented along ``previous`` (or +lam)."""
        t = np.linalg.svd(self._matrix(ev))[2][-1]          # the null vector of the n x (n+1) Jacobian
        ref = previous if previous is not None else np.eye(ev.G.size + 1)[-1]
        return t if t @ ref >= 0 else -t

    def solution(self, z, ev, previous_tangent) -> Solution:
        t = self.tangent(ev, previous_tangent)
        u, lam = self._split(z)
        return Solution(u, lam, ev.multipliers, t, test_values(ev.multipliers, t[-1]), ev)

    def start(self, u0, lam0, direction: float = 1.0) -> Solution:
        """Correct (u0, lam0) at fixed lam; the tangent points toward increasing lam if
        ``direction`` > 0, else decreasing."""
        z, ev, _ = self.correct(self._z(u0, lam0), None)
        ref = np.zeros(z.size)
        ref[-1] = direction
        return self.solution(z, ev, ref)

    def step(self, s: Solution, ds: float) -> tuple[Solution, int]:
        """The next solution at arclength ``ds`` along ``s``'s tangent; Newton's iterations."""
        z0 = self._z(s.u, s.lam)
        z, ev, it = self.correct(z0 + ds * s.tangent, s.tangent, s.evaluation)
        return self.solution(z, ev, s.tangent), it

    def run(self, first: Solution, n_points: int, lam_range=(-math.inf, math.inf),
            events: tuple = TESTS) -> Branch:
        """Follow the branch from ``first`` for ``n_points`` solutions or until lam leaves
        ``lam_range``; locate the sign changes of the ``events`` test functions. Where the
        corrector fails at the smallest step the branch ends there, said in ``stopped``."""
        sols, found, ds = [first], [], self.ds
        while len(sols) < n_points:
            s = sols[-1]
            try:
                nxt, it = self.step(s, ds)
            except ContinuationError as e:
                ds *= 0.5
                if ds < self.ds_min:
                    return Branch(sols, found, f"at lam = {s.lam:.8g}: {e}")
                continue
            for kind in events:
                if np.sign(nxt.tests[kind]) != np.sign(s.tests[kind]) and s.tests[kind] != 0.0:
                    try:
                        at, located = self.locate(s, ds, kind), True
                    except ContinuationError:
                        at, located = (s if abs(s.tests[kind]) < abs(nxt.tests[kind]) else nxt), False
                    if kind != "torus" or is_torus(at.multipliers):
                        found.append(Event(kind, at, len(sols) - 1, (s.lam, nxt.lam), located))
            sols.append(nxt)
            ds = min(self.ds_max, ds * (1.3 if it <= 7 else 1.0))
            if not lam_range[0] <= nxt.lam <= lam_range[1]:
                break
        return Branch(sols, found)

    def locate(self, s: Solution, ds: float, kind: str) -> Solution:
        """The solution where the test ``kind`` vanishes between ``s`` and the step ``ds``
        beyond it (Illinois secant on the step length)."""
        a, fa, b, fb = 0.0, s.tests[kind], ds, None
        sb, _ = self.step(s, b)
        fb, best, side = sb.tests[kind], sb, 0
        for _ in range(60):
            c = b - fb * (b - a) / (fb - fa)
            sc, _ = self.step(s, c)
            fc = sc.tests[kind]
            done = abs(sc.lam - best.lam) < self.lam_tol
            best = sc
            if done or fc == 0.0:
                return sc
            if np.sign(fc) == np.sign(fb):
                a, fa = (a, fa * 0.5) if side == -1 else (a, fa)
                side = -1
            else:
                a, fa = b, fb
                side = 1
            b, fb = c, fc
        raise ContinuationError(f"the {kind} near lam = {best.lam:.10g} was not located to {self.lam_tol:g}")


def switch_period_doubling(ev_solution: Solution, eigenvector: np.ndarray, amplitude: float) -> np.ndarray:
    """A start for the doubled branch at a period doubling: the solution's unknowns moved
    by ``amplitude`` along the multiplier -1's eigenvector (the caller doubles the period)."""
    v = np.real(eigenvector)
    return ev_solution.u + amplitude * v / np.max(np.abs(v))
