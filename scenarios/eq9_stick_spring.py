"""What-if (issue 18, item 3): the paper's eq. (9) with a stick spring in series, a law of one's own.

    rig run case3 case4 --friction scenarios/eq9_stick_spring.py:Eq9StickSpring

The contact of block and belt in stick as a spring sigma0 N (N/m) in series with eq. (9): the
LuGre form ``dz/dt = v - |v| z sigma0 / g(v)``, ``F = sigma0 N z`` with g(v) = |mu_eq9(v)|, so
that the steady force is eq. (9) exactly, and near v = 0 a Maxwell element (the spring sigma0 N
in series with eq. (9)'s creep slope mu0 alpha (1 + beta) N as a damper; relaxation time
mu0 alpha (1 + beta) / sigma0). SIGMA0 is ten times paper 002's bristles (1e5 N/m per N):
chosen so that the spring is stiffer than the block's inertia at 200 Hz (sigma0 N >> M w^2).
It runs as a Python callback (about 50 s per 10 s case). What it measured is on
docs/findings_lab_stand.md ("The block's contact in stick").
"""
from __future__ import annotations

from models.friction_laws import Eq9

SIGMA0 = 1e6                 # N/m per N of load: chosen, 10 x paper 002's sigma0
EPS = 1e-9                   # m/s: keeps |v| / tanh(alpha |v|) finite at v = 0 (its limit 1/alpha)
_T1 = Eq9()                  # Table 1's eq. (9)


class Eq9StickSpring:
    """Eq. (9) of Table 1 with a stick spring of ``SIGMA0`` N/m per N in series."""

    def force(self, z, v, N, xp):
        """F = sigma0 N z (N)."""
        return N * SIGMA0 * z

    def rate(self, z, v, N, xp):
        """dz/dt = v - sigma0 z |v| / |mu_eq9(v)| (m/s), finite at v = 0."""
        a = xp.abs(v)
        shape = (_T1.mu0 / (1.0 + _T1.gamma * a)) * (1.0 + _T1.beta / xp.cosh(_T1.alpha * v))
        return v - SIGMA0 * z * (a + EPS) / ((xp.tanh(_T1.alpha * a) + _T1.alpha * EPS) * shape)
