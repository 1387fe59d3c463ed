"""Periodic orbits of the lab stand (exact equations, constant programs, exciter off) by
shooting, continued in k1 (N/m): the branches of Fig. 4 with their period doublings, folds
and tori (``models.shooting``, ``models.continuation``).

The orbit starts on the slip-onset section (x1' - v_b = -v_slip) and closes after its period
T; the unknowns are the coordinates that carry the dynamics, x1, y1, y_b and their rates,
and in the full model the pulley's speed (:func:`active`): the pulley's angle enters nothing,
and the rotor rests (exciter off). The flow is the batched kernel's RK4
(``models.lab_stand_batched.rk4_step``) with T / round(T / h): the rig's step to within h / T.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numba
import numpy as np
from numba.np.unsafe.ndarray import to_fixed_tuple

from models import lab_stand_batched as kb
from models.continuation import Branch, Continuation, ContinuationError, Solution
from models.lab_stand_chaos import LENGTH_SCALE, SPEED_SCALE
from models.parameters import ParameterError
from models.shooting import ShootingProblem, flip_eigenvector

kb.KERNEL_MODULES.add(Path(__file__).resolve())
N, N_CONSTANTS = kb.N_STATE, kb.N_CONSTANTS
K1 = kb.RATE_CONSTANTS.index("k1")
FD_STEP = 1e-7          # finite-difference step of the monodromy, in units of the norm's scales


@numba.njit(parallel=True, **kb._JIT)
def _flow(C, X, v, w, T, n_steps, out):
    h = T / n_steps
    for i in numba.prange(X.shape[0]):     # the trajectories of a monodromy matrix on all cores
        c, s = to_fixed_tuple(C[i], N_CONSTANTS), to_fixed_tuple(X[i], N)
        for _ in range(n_steps):
            s = kb.rk4_step(c, s, v, w, h)[0]
        for j in range(N):
            out[i, j] = s[j]


def active(constants) -> list[int]:
    """The state indices (``STATE`` order) that carry the dynamics: x1, y1, y_b, their rates,
    and w_p in the full model."""
    full = constants[kb.RATE_CONSTANTS.index("full")] > 0.5
    return [0, 1, 2, 5, 6, 7] + ([9] if full else [])


@dataclass
class StandOrbits:
    """The stand's periodic orbits in k1 for the constants ``constants`` (reading 'exact',
    their k1 replaced), the belt program ``v_prog`` (m/s), the step ``h`` (s) and the slip
    section ``v_slip`` (m/s); the rotor rests (exciter off)."""

    constants: np.ndarray
    v_prog: float
    h: float
    v_slip: float = 0.02

    def __post_init__(self):
        c = np.asarray(self.constants, float)
        if c[kb.RATE_CONSTANTS.index("exact")] < 0.5:
            raise ParameterError("the stand's orbits are those of the exact equations: constants of reading 'exact'")
        self.constants, self.idx = c, active(c)
        full, r_bp = c[kb.RATE_CONSTANTS.index("full")] > 0.5, c[kb.RATE_CONSTANTS.index("r_bp")]
        n = len(self.idx)
        self.a = np.zeros(n)
        self.a[self.idx.index(5)] = 1.0
        if full:
            self.a[self.idx.index(9)] = -r_bp
        self.b = (0.0 if full else self.v_prog) - self.v_slip
        self.scale = np.array([LENGTH_SCALE if j < 5 else SPEED_SCALE for j in self.idx])
        if full:
            self.scale[-1] = SPEED_SCALE / r_bp
        self.problem = ShootingProblem(self.flow, self.rates, self.a, self.b, FD_STEP * self.scale, 1e-6)

    def full_state(self, x) -> np.ndarray:
        """The 10-state of the active coordinates ``x`` (rotor at rest, pulley angle 0)."""
        s = np.zeros(N)
        s[self.idx] = x
        return s

    def flow(self, X, T, lams):
        """phi_T of the active states ``X`` (m, n) at k1 = ``lams`` (N/m)."""
        S = np.zeros((X.shape[0], N))
        S[:, self.idx] = X
        C = np.tile(self.constants, (X.shape[0], 1))
        C[:, K1] = lams
        out = np.empty_like(S)
        _flow(C, S, self.v_prog, 0.0, float(T), max(1, int(round(T / self.h))), out)
        return out[:, self.idx]

    def rates(self, x, lam):
        """f of the active state ``x`` at k1 = ``lam``."""
        c = self.constants.copy()
        c[K1] = lam
        return np.array(kb.stand_rates(tuple(c), tuple(self.full_state(x)), self.v_prog, 0.0, np))[self.idx]

    def continuation(self, ds: float = 0.02, ds_max: float = 0.05, lam_tol: float = 1e-6) -> Continuation:
        """The continuation of these orbits in k1 (scaled: the state by the norm's scales, T in
        s, k1 in N/m)."""
        scale = np.concatenate([self.scale, [1.0, 1.0]])
        return Continuation(self.problem, scale, ds=ds, ds_min=1e-7, ds_max=ds_max, tol=1e-8,
                            residual_scale=np.append(self.scale, SPEED_SCALE), lam_tol=lam_tol)

    def guess(self, state0, k1: float, period: int, t_settle: float, rate_hz: float = 2000.0):
        """(x0, T) on the slip section from a run of ``t_settle`` s from ``state0`` (10-state)
        at k1: the last slip onset and the time to the ``period``-th before it."""
        c = self.constants.copy()
        c[K1] = k1
        traj = kb.trajectories(c[None], np.asarray(state0, float)[None], [self.v_prog], [0.0], self.h, rate_hz,
                               t_settle)[0]
        rel = traj[:, self.idx] @ self.a - self.b
        k = np.flatnonzero((rel[:-1] > 0) & (rel[1:] <= 0))
        if k.size < period + 1:
            raise ValueError(f"{k.size} slip onsets in {t_settle:g} s: too few for period {period}")
        q = rel[k] / (rel[k] - rel[k + 1])
        times = (k + q) / rate_hz
        x = traj[k[-1], self.idx] + q[-1] * (traj[k[-1] + 1, self.idx] - traj[k[-1], self.idx])
        return np.append(x, times[-1] - times[-1 - period])


def period_doubled_start(orbits: StandOrbits, at: Solution, amplitude: float = 1e-4):
    """A start (x0, 2T) for the doubled orbit born at the period doubling ``at``: its start
    moved by ``amplitude`` (m in x1, scaled alike) along the multiplier -1's eigenvector, kept
    on the section."""
    M = orbits.problem.monodromy(at.u, at.lam)
    v = flip_eigenvector(M)
    v = v - (orbits.a @ v) / (orbits.a @ orbits.a) * orbits.a         # stay on the section
    v = v / np.max(np.abs(v / orbits.scale)) * (amplitude / LENGTH_SCALE) * orbits.scale
    return np.append(at.u[:-1] + v, 2.0 * at.u[-1])


def cascade(orbits: StandOrbits, first: Solution, n_points: int, k1_range=(83.0, 88.0), max_period: int = 8,
            amplitude: float = 1e-5, offset: float = 0.02) -> tuple[list[tuple[int, Branch]], list[dict]]:
    """The branch from ``first`` (period 1) and, at each period doubling on it, the doubled
    branch, recursively up to ``max_period`` slips per period: a list of (period, branch),
    and the doubled branches that could not be started (period, k1, why).

    A doubled branch starts ``offset`` (N/m) beyond its doubling, on the side away from the
    parent's stable part, from :func:`period_doubled_start` with ``amplitude`` (m)."""
    cont = orbits.continuation()
    out, todo, failed = [], [(1, first)], []
    while todo:
        period, start = todo.pop(0)
        branch = cont.run(start, n_points, lam_range=k1_range, events=("fold", "period doubling"))
        out.append((period, branch))
        if 2 * period > max_period:
            continue
        for e in branch.events:
            if e.kind != "period doubling":
                continue
            stable_side = np.sign(branch.solutions[e.after].lam - e.solution.lam) if \
                branch.solutions[e.after].unstable == 0 else -np.sign(branch.solutions[e.after].lam - e.solution.lam)
            k1 = e.solution.lam - stable_side * offset
            u0 = period_doubled_start(orbits, e.solution, amplitude)
            try:
                todo.append((2 * period, cont.start(u0, k1, -stable_side)))
            except ContinuationError as err:
                failed.append({"period": 2 * period, "k1_n_m": k1, "error": str(err)})
    return out, failed


def summary(branch: Branch) -> dict:
    """The branch as plain numbers: k1, period, the start's x1, the largest |multiplier|, and
    the located bifurcations (kind, k1)."""
    sols = branch.solutions
    return {"k1_n_m": [s.lam for s in sols], "period_s": [float(s.u[-1]) for s in sols],
            "x1_m": [float(s.u[0]) for s in sols],
            "max_abs_multiplier": [float(np.max(np.abs(s.multipliers))) for s in sols],
            "events": [{"kind": e.kind, "k1_n_m": e.solution.lam, "period_s": float(e.solution.u[-1]),
                        "multipliers": [complex(m) for m in e.solution.multipliers
                                        if abs(m) > 0.5]} for e in branch.events],
            "stable": [s.unstable == 0 for s in sols]}
