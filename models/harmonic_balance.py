"""Pure-slip limit cycle of the stern-bearing model by harmonic balance with N harmonics.

Both coordinates are truncated Fourier series in theta = w t,

    x = a0 + sum_{k=1..N} (a_k cos k theta + b_k sin k theta),   y likewise,

and the residuals of the equations of motion (sgn(v_b - x') = +1, contact force
max(k2 y + k_nl y^3, 0)) are made orthogonal to every retained harmonic. The residuals are
formed in the time domain on M >= 8N samples and projected by FFT (alternating frequency-time);
the phase is fixed by b_1 of x = 0, which frees one unknown for w. N = 1 (mean plus one
harmonic) is what first-order KBM computes; the amplitude converges as N grows
(docs/stern_bearing_derivation.md, section 7).

The trivial solution (the equilibrium) is removed by solving for the shape u / A and the
amplitude A = a_1 of x: the residual divided by A has no root at A = 0 off mu_c. The start
is the Hopf normal form's cycle (``models.hopf``); each N starts from the solution with N - 1.
The result says whether its cycle really stays in pure slip (max x' < v_b) and in contact.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from models.hopf import hopf_point
from models.stern_bearing import check_physical, contact_force, equilibrium, stiffness


@dataclass(frozen=True)
class HBResult:
    """A harmonic-balance limit cycle.

    Attributes
    ----------
    n_harmonics : int
        N.
    omega : float
        Angular frequency (rad/s).
    coefficients : ndarray (2, 2N+1)
        Per coordinate (x, y): a0, a1..aN, b1..bN (m).
    amp_x, amp_y, amp_vx, amp_vy : float
        Half peak-to-peak amplitudes of x, y (m) and x', y' (m/s), as the rig measures them.
    max_vx, min_contact_force : float
        Largest x' (m/s) and smallest N (N) on the cycle.
    pure_slip : bool
        max x' < v_b and N > 0 throughout: the cycle is a solution of the full model.
    residual : float
        Largest harmonic residual (N) at the solution.
    """

    n_harmonics: int
    omega: float
    coefficients: np.ndarray
    amp_x: float
    amp_y: float
    amp_vx: float
    amp_vy: float
    max_vx: float
    min_contact_force: float
    pure_slip: bool
    residual: float


class _Balance:
    """Residual of the harmonic balance for one parameter point ``p`` and N."""

    def __init__(self, p: Mapping, n, samples=None):
        self.m, self.c, self.F, self.k2, self.k_nl, self.mu, self.n = \
            p["m"], (p["c1"], p["c2"]), p["F"], p["k2"], p["k_nl"], p["mu"], n
        st = stiffness(p["k"], p["k1"], p["theta_deg"])
        self.K = np.array([[st.k11, st.kc], [st.kc, st.ks]])
        self.M = samples or max(64, 8 * n)  # 8 samples per harmonic: the cubic term aliases little
        self.th = np.linspace(0.0, 2 * np.pi, self.M, endpoint=False)
        kk = np.arange(1, n + 1)[:, None]
        self.cos, self.sin = np.cos(kk * self.th), np.sin(kk * self.th)

    def motion(self, coef, w):
        """q, q', q'' (2, M) on the time grid from the coefficients (2, 2N+1)."""
        n = self.n
        a0, a, b = coef[:, :1], coef[:, 1:n + 1], coef[:, n + 1:]
        kw = w * np.arange(1, n + 1)
        q = a0 + a @ self.cos + b @ self.sin
        dq = (b * kw) @ self.cos - (a * kw) @ self.sin
        ddq = -(a * kw ** 2) @ self.cos - (b * kw ** 2) @ self.sin
        return q, dq, ddq

    def residual(self, coef, w):
        """Harmonic coefficients (2, 2N+1) of the force residual (N)."""
        q, dq, ddq = self.motion(coef, w)
        N = contact_force(q[1], self.k2, self.k_nl)
        r = self.m * ddq + np.array(self.c)[:, None] * dq + self.K @ q
        r[0] -= self.mu * N
        r[1] += N - self.F
        R = np.fft.rfft(r, axis=1)[:, :self.n + 1] / self.M
        return np.concatenate([R[:, :1].real, 2 * R[:, 1:].real, -2 * R[:, 1:].imag], axis=1)

    def unpack(self, u):
        """Unknowns -> coefficients (2, 2N+1) and w; u = (A, w, shape without a_1 and b_1 of x)."""
        A, w, rest = u[0], u[1], u[2:]
        return A * np.insert(rest, [1, self.n], [1.0, 0.0]).reshape(2, 2 * self.n + 1), w

    def pack(self, coef, w):
        A = coef[0, 1]
        shape = (coef / A).ravel()
        return np.concatenate([[A, w], np.delete(shape, [1, self.n + 1])])

    def equations(self, u, offset):
        coef, w = self.unpack(u)
        coef = coef + offset
        return (self.residual(coef, w) / u[0]).ravel()


def _solve(bal: _Balance, coef, w, offset):
    """Newton (MINPACK hybrd) on the scaled unknowns from (coef, w); None if it fails."""
    from scipy.optimize import root  # imported where it runs

    sol = root(bal.equations, bal.pack(coef - offset, w), args=(offset,), method="hybr",
               options={"xtol": 1e-12})
    # hybrd may report "no progress" at a start that already solves the system (N padded)
    if not (sol.success or np.max(np.abs(bal.equations(sol.x, offset))) < 1e-9):
        return None
    c, w = bal.unpack(sol.x)
    return c + offset, float(w)


def harmonic_balance(p: Mapping, n_harmonics=8) -> HBResult:
    """The pure-slip limit cycle of ``p`` with ``n_harmonics`` harmonics: the last of
    :func:`harmonic_balance_orders`."""
    return harmonic_balance_orders(p, n_harmonics)[-1]


def harmonic_balance_orders(p: Mapping, n_max=8) -> list[HBResult]:
    """The pure-slip limit cycle of the parameters ``p`` (every name of
    ``models.stern_bearing.MODEL_KEYS``, SI units; numbers) with 1, 2, ..., ``n_max`` harmonics.

    Starts from the Hopf normal form's cycle (its amplitude at ``mu``; a guess of 0.05 m where
    it predicts none: subcritical, or mu < mu_c) and raises the number of harmonics one at a
    time, each from the solution before.

    Raises
    ------
    ValueError
        ``n_max`` not an integer >= 1, or Newton found no cycle.
    """
    if int(n_max) != n_max or n_max < 1:
        raise ValueError(f"the number of harmonics must be an integer >= 1, got {n_max!r}")
    check_physical(p)
    mu = p["mu"]
    eq = equilibrium(p)
    hopf = hopf_point(p)
    A = hopf.amplitude_x(mu)
    A = A if np.isfinite(A) else 0.05
    q = hopf.q * (A / abs(hopf.q[0]))
    coef, w = np.zeros((2, 3)), hopf.omega
    coef[:, 0] = [float(eq.x), float(eq.y)]
    coef[:, 1], coef[:, 2] = q[:2].real, -q[:2].imag  # Re(q e^{i th}) = Re q cos - Im q sin
    out = []
    for n in range(1, int(n_max) + 1):
        bal = _Balance(p, n)
        if n > 1:  # pad the previous solution with a zero harmonic
            coef = np.insert(coef, [n, 2 * n - 1], 0.0, axis=1)
        offset = np.zeros_like(coef)
        offset[:, 0] = coef[:, 0]  # the mean is solved relative to its start: well scaled
        found = _solve(bal, coef, w, offset)
        if found is None:
            raise ValueError(f"harmonic balance found no cycle with {n} harmonics at mu = {mu:g}, "
                             f"F = {p['F']:g} N, k_nl = {p['k_nl']:g} N/m^3 (start amplitude {A:.3g} m)")
        coef, w = found
        out.append(_result(bal, _Balance(p, n, samples=2048), coef, w, p["v_b"]))
    return out


def _result(bal: _Balance, fine: _Balance, coef, w, v_b) -> HBResult:
    """The cycle measured on the fine grid (peaks fall between the solver's nodes)."""
    q, dq, _ = fine.motion(coef, w)
    N = contact_force(q[1], bal.k2, bal.k_nl)
    half = [float(np.ptp(s) / 2) for s in (q[0], q[1], dq[0], dq[1])]
    return HBResult(n_harmonics=bal.n, omega=w, coefficients=coef, amp_x=half[0], amp_y=half[1],
                    amp_vx=half[2], amp_vy=half[3], max_vx=float(dq[0].max()),
                    min_contact_force=float(N.min()),
                    pure_slip=bool(dq[0].max() < v_b and N.min() > 0),
                    residual=float(np.max(np.abs(bal.residual(coef, w)))))
