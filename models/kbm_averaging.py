"""Limit-cycle amplitudes of the stern-bearing model by first-order (KBM) averaging.

Both coordinates are taken harmonic with one frequency and slowly varying offsets and
complex amplitudes (docs/stern_bearing_derivation.md, section 4):

    x = x0 + Re(X1 e^{i w t}),   y = y0 + Re(X2 e^{i w t})

with ``w`` the frequency of the unstable linear mode. Variation of parameters and averaging
over one period give the slow flow

    dXj/dt = (H1[f_j] + m w^2 Xj) / (2 i w m),      <f_j> = 0  (offsets, quasi-static)

where ``f_j`` is the full force on coordinate j (friction, springs, dampers, preload)
evaluated on the harmonic ansatz, ``H1[f] = (1/pi) int_0^{2pi} f e^{-i th} dth`` its first
harmonic and ``<f>`` its mean. The two variants differ only in the sign function:

* ``"slip"``: sgn(v_b - x') held at +1 (pure slip, the classical KBM result);
* ``"stick-slip"``: sgn(v_b - x') of the harmonic velocity; when ``w |X1| > v_b`` the
  period splits into three parts at the angles where x' = v_b, each integrated by
  Gauss-Legendre quadrature (the paper's "integration broken into three parts").

A steady state of the slow flow (|Xj| constant, common phase rotating at rate ``nu``) is
the limit cycle; its frequency is ``w + nu``.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from models.parameters import ParameterError, check_value
from models.stern_bearing import check_physical, contact_force, eigenvalues, equilibrium, stiffness

VARIANTS = ("slip", "stick-slip")
_GL_X, _GL_W = np.polynomial.legendre.leggauss(32)


@dataclass
class KBMResult:
    """Slow-flow solution and its end (limit-cycle) state.

    Attributes
    ----------
    t : ndarray
        Slow time (s).
    offset : ndarray (n, 2)
        x0, y0 (m).
    amplitude : ndarray (n, 2) complex
        X1, X2 (m), relative to the carrier e^{i w t}.
    omega : float
        Carrier frequency w (rad/s), the unstable linear mode's.
    frequency : float
        Limit-cycle angular frequency w + nu at the end (rad/s).
    variant : str
        ``"slip"`` or ``"stick-slip"``.
    second : ndarray (2,) complex
        Second-harmonic amplitudes Z at the end (m); zero in first-order KBM.
    """

    t: np.ndarray
    offset: np.ndarray
    amplitude: np.ndarray
    omega: float
    frequency: float
    variant: str
    second: np.ndarray = field(default_factory=lambda: np.zeros(2, complex))

    @property
    def amp_x(self) -> float:
        """Steady horizontal displacement amplitude |X1| (m)."""
        return float(abs(self.amplitude[-1, 0]))

    @property
    def amp_y(self) -> float:
        """Steady vertical displacement amplitude |X2| (m)."""
        return float(abs(self.amplitude[-1, 1]))

    @property
    def amp_vx(self) -> float:
        """Steady horizontal velocity amplitude (m/s)."""
        return self.frequency * self.amp_x

    @property
    def amp_vy(self) -> float:
        """Steady vertical velocity amplitude (m/s)."""
        return self.frequency * self.amp_y

    def signals(self, t):
        """The harmonic approximation x(t), y(t), x'(t), y'(t) on the slow-flow solution."""
        idx = np.clip(np.searchsorted(self.t, t), 0, len(self.t) - 1)
        ph = np.exp(1j * self.omega * np.asarray(t))
        X = self.amplitude[idx]
        x = self.offset[idx, 0] + (X[:, 0] * ph).real
        y = self.offset[idx, 1] + (X[:, 1] * ph).real
        vx = (1j * self.omega * X[:, 0] * ph).real
        vy = (1j * self.omega * X[:, 1] * ph).real
        return x, y, vx, vy

    def steady_signals(self, t):
        """The limit cycle as a pure harmonic at its own frequency (phase of X1 at t = 0)."""
        X0, X = self.offset[-1], self.amplitude[-1]
        ph = np.exp(1j * self.frequency * np.asarray(t))
        return (X0[0] + (X[0] * ph).real, X0[1] + (X[1] * ph).real,
                (1j * self.frequency * X[0] * ph).real, (1j * self.frequency * X[1] * ph).real)


class SlowFlow:
    """The averaged equations for one parameter set (see module docstring).

    Parameters
    ----------
    p : mapping
        The model parameters, every name of ``models.stern_bearing.MODEL_KEYS`` (SI units; numbers).
    variant : {"slip", "stick-slip"}
        Treatment of the sign function.
    second_harmonic : bool
        Beyond first order: add a quasi-static second harmonic ``Re(Z e^{2 i w t})`` driven by
        the quadratic part of the contact force (off = the paper's first-order KBM). It is
        integrated on a uniform 512-point grid; pure slip only.
    """

    def __init__(self, p: Mapping, variant="stick-slip", second_harmonic=False):
        if variant not in VARIANTS:
            raise ParameterError(f"variant must be one of {VARIANTS}, got {variant!r}")
        check_physical(p)
        m, c1, c2, v_b, F, k2, k_nl, mu = (p[n] for n in ("m", "c1", "c2", "v_b", "F", "k2", "k_nl", "mu"))
        if second_harmonic and variant != "slip":
            # with the sign switch on a uniform grid the slow flow turns rough and LSODA fails
            raise ValueError("the second-harmonic correction is implemented for variant='slip' only")
        self.m, self.c1, self.c2, self.v_b, self.F = m, c1, c2, v_b, F
        self.k2, self.k_nl, self.mu, self.variant = k2, k_nl, mu, variant
        self.second_harmonic = second_harmonic
        self.st = stiffness(p["k"], p["k1"], p["theta_deg"])
        eq = equilibrium(p)
        self.eq = np.array([float(eq.x), float(eq.y)])
        lam = eigenvalues(p)[0]
        self.omega = float(abs(lam.imag))
        self.growth_rate = float(lam.real)
        self._offset = self.eq.copy()
        self._Z = np.zeros(2, complex)
        # quasi-static offsets (and 2nd harmonic) are found with the equilibrium's stiffness
        kn = float(eq.k_n)
        K = np.array([[self.st.k11, self.st.kc - mu * kn], [self.st.kc, self.st.ks + kn]])
        self._Kinv = np.linalg.inv(K)
        w2 = 2.0 * self.omega
        self._D2inv = np.linalg.inv(K + 1j * w2 * np.diag([c1, c2]) - m * w2 ** 2 * np.eye(2))

    def _nodes(self, X1):
        """Angles th and weights of the quadrature over one period (split at x' = v_b)."""
        if self.second_harmonic:
            th = np.linspace(0.0, 2 * np.pi, 512, endpoint=False)
            return th, np.full(512, 2 * np.pi / 512)
        A = self.omega * abs(X1)
        phi = np.angle(X1)
        if self.variant == "slip" or A <= self.v_b:
            bounds = [0.0, 2 * np.pi]
        else:
            # x' = -A sin(psi), psi = th + phi: x' > v_b on (pi + a, 2 pi - a)
            a = np.arcsin(self.v_b / A)
            bounds = [0.0, np.pi + a, 2 * np.pi - a, 2 * np.pi]
        psi, w = [], []
        for lo, hi in zip(bounds[:-1], bounds[1:]):
            psi.append(0.5 * (hi - lo) * _GL_X + 0.5 * (hi + lo))
            w.append(0.5 * (hi - lo) * _GL_W)
        return np.concatenate(psi) - phi, np.concatenate(w)

    def forces(self, offset, X, Z=None):
        """Forces f_x, f_y (N) at the quadrature nodes, with the angles and weights."""
        th, w = self._nodes(X[0])
        e = np.exp(1j * th)
        Z = np.zeros(2, complex) if Z is None else Z
        e2 = e * e
        x = offset[0] + (X[0] * e + Z[0] * e2).real
        y = offset[1] + (X[1] * e + Z[1] * e2).real
        vx = (1j * self.omega * (X[0] * e + 2 * Z[0] * e2)).real
        vy = (1j * self.omega * (X[1] * e + 2 * Z[1] * e2)).real
        n = contact_force(y, self.k2, self.k_nl)
        s = 1.0 if self.variant == "slip" else np.where(vx > self.v_b, -1.0, 1.0)
        fx = self.mu * n * s - self.c1 * vx - self.st.k11 * x - self.st.kc * y
        fy = self.F - self.c2 * vy - self.st.kc * x - self.st.ks * y - n
        return fx, fy, th, w

    def offsets(self, X, iterations=40, tol=1e-12):
        """Offsets (x0, y0) (m), and the 2nd harmonic if enabled, for the amplitudes X.

        Fixed-point iteration on the mean force balance <f> = 0 (and on the second-harmonic
        balance H2[f] + 4 m w^2 Z = 0), with the equilibrium's stiffness as the Jacobian.
        """
        off, Z = self._offset.copy(), self._Z.copy()
        for _ in range(iterations):
            fx, fy, th, w = self.forces(off, X, Z)
            step = self._Kinv @ (np.array([w @ fx, w @ fy]) / (2 * np.pi))
            off += step
            change = np.max(np.abs(step))
            if self.second_harmonic:
                em2 = np.exp(-2j * th) * w / np.pi
                dz = self._D2inv @ (np.array([fx @ em2, fy @ em2]) + 4 * self.m * self.omega ** 2 * Z)
                Z = Z + dz
                change = max(change, np.max(np.abs(dz)))
            if change < tol:
                break
        self._offset, self._Z = off, Z
        return off

    def derivative(self, X):
        """dX/dt (m/s, complex) and the offsets for the complex amplitudes X."""
        off = self.offsets(X)
        fx, fy, th, w = self.forces(off, X, self._Z)
        em = np.exp(-1j * th) * w / np.pi
        H = np.array([fx @ em, fy @ em])
        return (H + self.m * self.omega ** 2 * X) / (2j * self.omega * self.m), off

    def integrate(self, X_start, t_end, n_out=2000) -> KBMResult:
        """Integrate the slow flow from the complex amplitudes ``X_start`` (m) to ``t_end`` s."""
        from scipy.integrate import solve_ivp  # imported where it runs: it costs a second to import

        def f(t, u):
            d, _ = self.derivative(u[:2] + 1j * u[2:])
            return np.concatenate([d.real, d.imag])

        u0 = np.concatenate([np.real(X_start), np.imag(X_start)]).astype(float)
        t_eval = np.linspace(0.0, t_end, n_out)
        # LSODA: near w|X1| = v_b the reversed friction makes the slow flow stiff
        sol = solve_ivp(f, (0.0, t_end), u0, t_eval=t_eval, method="LSODA", rtol=1e-6, atol=1e-10)
        X = (sol.y[:2] + 1j * sol.y[2:]).T
        self._offset, self._Z = self.eq.copy(), np.zeros(2, complex)
        off = np.array([self.offsets(Xi) for Xi in X])
        d, _ = self.derivative(X[-1])
        # common phase rotation rate of the end state: Im(dX/X) on the larger amplitude
        j = int(np.argmax(np.abs(X[-1])))
        nu = float((d[j] / X[-1, j]).imag) if abs(X[-1, j]) > 0 else 0.0
        return KBMResult(sol.t, off, X, self.omega, self.omega + nu, self.variant, self._Z.copy())


def start_from_displacement(dx0: float, dy0: float = 0.0):
    """Complex amplitudes matching a release from rest at (x_e + dx0, y_e + dy0).

    At t = 0 the ansatz gives x - x0 = Re X1 and x' = -w Im X1, so a release from rest
    with a displacement means real amplitudes.
    """
    return np.array([check_value("dx0", dx0, unit="m"), check_value("dy0", dy0, unit="m")], dtype=complex)


def kbm_amplitudes(p: Mapping, variant="stick-slip", dx0=0.01, t_end=600.0,
                   second_harmonic=False) -> KBMResult:
    """Limit cycle of the parameters ``p`` (see :class:`SlowFlow`) by integrating the slow flow
    from a small release ``dx0`` (m) until ``t_end`` s.

    Returns the whole slow-flow history; ``result.amp_x`` etc. give the steady amplitudes.
    If the equilibrium is stable the amplitudes decay towards 0.
    """
    for name, value in (("t_end", t_end), ("dx0", dx0)):
        if not (isinstance(value, (int, float, np.floating, np.integer)) and np.isfinite(value) and value > 0):
            raise ParameterError(f"kbm_amplitudes: {name} = {value!r} is outside the allowed range (0, inf)")
    flow = SlowFlow(p, variant, second_harmonic)
    return flow.integrate(start_from_displacement(dx0), t_end)
