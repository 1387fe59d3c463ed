"""Hopf normal form of the stern-bearing model at its critical friction coefficient.

At mu_c a pair of eigenvalues crosses the imaginary axis at +-i w0. Whether the limit cycle
born there is small and stable (supercritical) or the equilibrium is surrounded by an
unstable cycle that a finite disturbance crosses into large stick-slip (subcritical) is the
sign of the first Lyapunov coefficient l1 (Kuznetsov, Elements of Applied Bifurcation
Theory, eq. 3.20):

    l1 = Re[ <p, C(q,q,q*)> - 2 <p, B(q, A^-1 B(q,q*))> + <p, B(q*, (2 i w0 - A)^-1 B(q,q))> ] / (2 w0)

with A the Jacobian, A q = i w0 q, A^T p = -i w0 p, <p, q> = 1, and B, C the quadratic and
cubic terms of the state equations. In this model only the rubber force is nonlinear:
N(y_e + eta) = N_e + k_n eta + 3 k_nl y_e eta^2 + k_nl eta^3, so B and C act on y alone.
The three terms are, in the language of averaging: the cubic force, the shift of the mean
(offsets) and the second harmonic. First-order KBM keeps the first two and drops the third;
the ratio of its amplitude to the true one at onset is sqrt(l1 / l1_without_2nd_harmonic).
Derivation: docs/stern_bearing_derivation.md, section 6. Smooth model: pure slip, contact
kept (both hold on a small cycle near the equilibrium).
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from models.stern_bearing import critical_mu, state_matrix


@dataclass(frozen=True)
class HopfPoint:
    """The Hopf normal form at mu_c.

    Attributes
    ----------
    mu_c : float
        Critical friction coefficient (-).
    omega : float
        Frequency at onset w0 (rad/s).
    l1, l1_first_order : float
        First Lyapunov coefficient (1/(m^2 s) in the eigenvector normalization of ``q``) with
        all three terms, and without the second-harmonic term (what first-order KBM keeps).
    terms : dict
        The three terms of l1: ``cubic``, ``mean_shift``, ``second_harmonic``.
    growth_slope : float
        d(max Re lambda)/d mu at mu_c (1/s).
    q : ndarray (4,) complex
        Critical eigenvector (x, y, x', y').
    """

    mu_c: float
    omega: float
    l1: float
    l1_first_order: float
    terms: dict
    growth_slope: float
    q: np.ndarray

    @property
    def onset(self) -> str:
        """``"supercritical"`` (l1 < 0: a small stable cycle) or ``"subcritical"`` (l1 > 0)."""
        return "supercritical" if self.l1 < 0 else "subcritical"

    @property
    def kbm_ratio(self) -> float:
        """First-order KBM amplitude over the true amplitude as mu -> mu_c (NaN unless both
        predict a supercritical onset)."""
        if self.l1 >= 0 or self.l1_first_order >= 0:
            return float("nan")
        return float(np.sqrt(self.l1 / self.l1_first_order))

    def amplitude_x(self, mu: float, first_order: bool = False) -> float:
        """Normal-form amplitude of x (m) at ``mu`` just above mu_c: 2 |w| |q_x| with
        |w|^2 = -growth_slope (mu - mu_c) / (w0 l1). NaN where no cycle is predicted."""
        l1 = self.l1_first_order if first_order else self.l1
        w2 = -self.growth_slope * (mu - self.mu_c) / (self.omega * l1)
        return float(2.0 * np.sqrt(w2) * abs(self.q[0])) if w2 > 0 else float("nan")


def _eigenpair(A):
    """Critical right and left eigenvectors (A q = i w q, A^T p = -i w p, p^H q = 1) and w."""
    lam, vec = np.linalg.eig(A)
    i = int(np.argmax(np.where(lam.imag > 0, lam.real, -np.inf)))
    w = float(lam[i].imag)
    q = vec[:, i] / vec[0, i] * 0.01  # scale: x component 0.01 m (l1 depends on it, ratios not)
    lamT, vecT = np.linalg.eig(A.T)
    p = vecT[:, int(np.argmin(np.abs(lamT + 1j * w)))]
    p = p / np.conj(np.vdot(p, q))  # vdot conjugates p: <p, q> = 1
    return q, p, w


def hopf_point(p: Mapping, dmu=1e-6) -> HopfPoint:
    """The normal form at the critical mu of one parameter point ``p`` (reads the names of
    ``models.stern_bearing.MODEL_KEYS`` but v_b and mu; SI units, numbers).

    Raises
    ------
    ValueError
        If the equilibrium stays stable up to mu = 3 (no Hopf point).
    """
    m, k_nl = p["m"], p["k_nl"]
    mu_c = critical_mu(p)
    if not np.isfinite(mu_c):
        raise ValueError(f"no Hopf point: the equilibrium is stable up to mu = 3 at F = {p['F']:g} N, "
                         f"k_nl = {k_nl:g} N/m^3")
    A, eq = state_matrix({**p, "mu": mu_c})
    q, p_adj, w = _eigenpair(A)  # p_adj: the left eigenvector, the p of the formula above
    e = np.array([0.0, 0.0, mu_c / m, -1.0 / m])  # where the rubber force enters (x'', y'')
    b = 6.0 * k_nl * float(eq.y)  # B(u, v) = b u_y v_y e,  C(u, v, s) = 6 k_nl u_y v_y s_y e

    def B(u, v):
        return b * u[1] * v[1] * e

    pe = np.vdot(p_adj, e)
    terms = {"cubic": 6.0 * k_nl * q[1] * q[1] * np.conj(q[1]) * pe,
             "mean_shift": -2.0 * np.vdot(p_adj, B(q, np.linalg.solve(A, B(q, np.conj(q))))),
             "second_harmonic": np.vdot(p_adj, B(np.conj(q), np.linalg.solve(2j * w * np.eye(4) - A, B(q, q))))}
    terms = {k_: float(v.real / (2.0 * w)) for k_, v in terms.items()}

    def growth(mu):
        return float(np.max(np.linalg.eigvals(state_matrix({**p, "mu": mu})[0]).real))

    slope = (growth(mu_c + dmu) - growth(mu_c - dmu)) / (2 * dmu)
    return HopfPoint(mu_c=float(mu_c), omega=w, l1=sum(terms.values()),
                     l1_first_order=terms["cubic"] + terms["mean_shift"], terms=terms,
                     growth_slope=slope, q=q)


def supercritical_ranges(p: Mapping, F_values) -> list[tuple[float, float]]:
    """The intervals of the preload F (N) on the grid ``F_values`` where the onset of ``p`` (its
    F aside) is supercritical (l1 < 0), as (first, last) grid values; subcritical elsewhere."""
    sup = [hopf_point({**p, "F": float(F)}).l1 < 0 for F in F_values]
    out, start = [], None
    for F, s, nxt in zip(F_values, sup, sup[1:] + [False]):
        start = F if s and start is None else start
        if s and not nxt:
            out.append((float(start), float(F)))
            start = None
    return out


def onset_survey(p: Mapping, k_nl_values, F_values) -> dict:
    """Over a (k_nl, F) grid around ``p``: the range of first-order KBM's amplitude ratio at
    onset (where both onsets are supercritical) and the points where first-order KBM gets the
    onset type wrong (sign of l1_first_order differs from that of l1)."""
    ratios, wrong = [], []
    for k_nl in k_nl_values:
        for F in F_values:
            h = hopf_point({**p, "F": float(F), "k_nl": float(k_nl)})
            if np.isfinite(h.kbm_ratio):
                ratios.append(h.kbm_ratio)
            if np.sign(h.l1) != np.sign(h.l1_first_order):
                wrong.append({"k_nl": float(k_nl), "F": float(F), "onset": h.onset})
    return {"kbm_ratio_min": float(min(ratios)) if ratios else float("nan"),
            "kbm_ratio_max": float(max(ratios)) if ratios else float("nan"),
            "supercritical_points": len(ratios), "points": len(k_nl_values) * len(F_values),
            "wrong_onset_type": wrong}
