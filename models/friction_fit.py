"""Identification of the steady LuGre curve (eq. 5) from friction-velocity points.

The paper fitted (Fc, Fs, vs, sigma2) by nonlinear least squares, Levenberg-Marquardt with
bisquare robust weights. :func:`fit_stribeck` does the same: an iteratively reweighted
Levenberg-Marquardt (scipy ``least_squares(method="lm")`` inside) with Tukey's bisquare
weights, tuning constant 4.685, residuals scaled by the median absolute deviation and
adjusted for leverage (the scheme of MATLAB's ``fit(..., 'Robust', 'Bisquare')``).
``robust=False`` gives the plain least-squares fit for comparison.

The reweighting starts from a fit that gross outliers cannot own: scipy's ``soft_l1`` loss
(linear, not quadratic, beyond a residual scale taken from the median absolute deviation at
the median-based :func:`initial_guess`). A plain least-squares start let one point of 1e6
among 59 clean ones pull Fc to -1e13, and the bisquare weights computed from that start
never recovered (``tests/test_lugre_fit.py`` checks 1, 3 and 10 % gross outliers).

Confidence intervals are the usual linearized ones: ``p +- t(0.975, n - 4) sqrt(diag(C))``
with ``C = s^2 (J^T W J)^-1`` at the solution.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy import optimize, stats

from models.lugre import steady_friction
from models.parameters import ParameterError, check_value

NAMES = ("Fc", "Fs", "vs", "sigma2")
BISQUARE_C = 4.685


class FitError(ParameterError):
    """The data cannot be fitted (too few points, not finite, degenerate)."""


def _jacobian(v, p):
    """d(eq. 5)/d(Fc, Fs, vs, sigma2) at the points ``v`` (:func:`models.lugre.steady_friction`)."""
    Fc, Fs, vs, _ = p
    e = np.exp(-(v / vs) ** 2)
    s = np.sign(v)
    return np.column_stack([(1 - e) * s, e * s, (Fs - Fc) * e * 2 * v ** 2 / vs ** 3 * s, v])


@dataclass
class FitResult:
    """Fitted parameters with 95 % confidence intervals and residuals (data units)."""

    params: dict
    ci95: dict
    residuals: np.ndarray
    weights: np.ndarray
    robust: bool
    iterations: int
    rmse: float
    n_points: int
    notes: list = field(default_factory=list)

    def as_dict(self) -> dict:
        """JSON-ready summary (no per-point arrays)."""
        return {"method": "Levenberg-Marquardt, bisquare robust weights (IRLS)" if self.robust
                else "Levenberg-Marquardt, plain least squares",
                "params": self.params, "ci95": {k: list(v) for k, v in self.ci95.items()},
                "rmse": self.rmse, "n_points": self.n_points, "iterations": self.iterations,
                "n_zero_weight": int(np.sum(self.weights == 0.0)), "notes": self.notes}


def initial_guess(v, F):
    """A starting point from the data: Fc from the fast points, Fs from the slow ones."""
    a = np.abs(v)
    Fa = F * np.sign(v)
    fast = a >= np.quantile(a, 0.8)
    slow = a <= np.quantile(a, 0.2)
    Fc = max(float(np.median(Fa[fast])), 1e-12)
    Fs = max(float(np.median(Fa[slow])), Fc)
    vs = max(float(np.quantile(a, 0.5)), 1e-9)
    return np.array([Fc, Fs, vs, 0.0])


def _lm(v, F, w, p0):
    sw = np.sqrt(w)
    res = optimize.least_squares(lambda p: sw * (steady_friction(v, *p) - F), p0,
                                 jac=lambda p: sw[:, None] * _jacobian(v, p), method="lm",
                                 ftol=1e-10, xtol=1e-10, max_nfev=4000)
    p = res.x.copy()
    p[2] = abs(p[2])  # vs enters squared
    return p


def robust_start(v, F, p0):
    """A start for the reweighting that a few gross outliers cannot own: least squares with
    scipy's ``soft_l1`` loss, its scale the MAD of the residuals at ``p0``."""
    r0 = steady_friction(v, *p0) - F
    scale = 1.4826 * float(np.median(np.abs(r0 - np.median(r0))))
    scale = max(scale, 1e-9 * max(1.0, float(np.median(np.abs(F)))))
    res = optimize.least_squares(lambda p: steady_friction(v, *p) - F, p0, jac=lambda p: _jacobian(v, p),
                                 method="trf", loss="soft_l1", f_scale=scale, x_scale="jac",
                                 ftol=1e-10, xtol=1e-10, max_nfev=4000)
    p = res.x.copy()
    p[2] = abs(p[2])
    return p


def _bisquare_weights(r, J, w_prev):
    """Tukey bisquare weights from residuals r, leverage from the (weighted) Jacobian J."""
    sw = np.sqrt(w_prev)[:, None]
    Q, _ = np.linalg.qr(sw * J)
    h = np.clip(np.sum(Q ** 2, axis=1), 0.0, 0.9999)
    radj = r / np.sqrt(1.0 - h)
    n, p = J.shape
    mad = np.median(np.abs(radj - np.median(radj))) if n > p else 0.0
    s = max(mad / 0.6745, 1e-12 * max(1.0, float(np.max(np.abs(r)))))
    u = radj / (BISQUARE_C * s)
    return np.where(np.abs(u) < 1.0, (1.0 - u ** 2) ** 2, 0.0)


def fit_stribeck(v, F, robust: bool = True, p0=None, max_iter: int = 50,
                 tol: float = 1e-8) -> FitResult:
    """Fit eq. (5) to points (v, F).

    Parameters
    ----------
    v : array, m/s
        Sliding velocities (non-zero; sign gives the direction).
    F : array
        Friction (force in N, or coefficient): the parameters come out in the same unit.
    robust : bool
        Bisquare IRLS (True) or plain least squares (False).
    p0 : sequence of 4 floats, optional
        Start (Fc, Fs, vs, sigma2); default from :func:`initial_guess`.
    max_iter, tol : int, float
        Reweighting iterations and relative parameter change that ends them.

    Returns
    -------
    FitResult
    """
    if isinstance(max_iter, bool) or not isinstance(max_iter, (int, np.integer)) or max_iter < 1:
        raise FitError(f"max_iter = {max_iter!r} must be a whole number >= 1")
    tol = check_value("tol", tol, 0.0, 1.0, low_open=True, high_open=True)
    v = np.asarray(v, dtype=float).ravel()
    F = np.asarray(F, dtype=float).ravel()
    if v.shape != F.shape:
        raise FitError(f"v has {v.size} values but F has {F.size}")
    if not (np.all(np.isfinite(v)) and np.all(np.isfinite(F))):
        bad = int(np.sum(~np.isfinite(v) | ~np.isfinite(F)))
        raise FitError(f"{bad} value(s) are NaN or infinite; remove or fill them")
    nz = v != 0.0
    notes = []
    if not np.all(nz):
        notes.append(f"{int(np.sum(~nz))} point(s) at v = 0 dropped (friction is undefined there)")
        v, F = v[nz], F[nz]
    n_par = len(NAMES)
    if v.size <= n_par:
        raise FitError(f"{v.size} usable point(s) for {n_par} parameters ({', '.join(NAMES)}): "
                       f"need at least {n_par + 1}")
    if p0 is not None:
        p0 = check_value("p0", p0)
        if np.shape(p0) != (n_par,):
            raise FitError(f"p0 must be ({', '.join(NAMES)}): {n_par} numbers, got {p0!r}")
    p = p0 if p0 is not None else initial_guess(v, F)
    w = np.ones_like(v)
    p = robust_start(v, F, p) if robust else _lm(v, F, w, p)
    iterations = 1
    if robust:
        for iterations in range(2, max_iter + 2):  # noqa: B007 - the count is reported
            w = _bisquare_weights(F - steady_friction(v, *p), _jacobian(v, p), w)
            if np.sum(w > 0) <= n_par:
                raise FitError("the robust weights leave too few points; the data do not follow eq. (5)")
            p_new = _lm(v, F, w, p)
            done = np.max(np.abs(p_new - p) / np.maximum(np.abs(p), 1e-12)) < tol
            p = p_new
            if done:
                break
    r = F - steady_friction(v, *p)
    J = _jacobian(v, p)
    dof = max(int(np.sum(w > 0)) - n_par, 1)
    s2 = float(np.sum(w * r ** 2) / dof)
    try:
        cov = s2 * np.linalg.inv(J.T @ (w[:, None] * J))
        half = stats.t.ppf(0.975, dof) * np.sqrt(np.clip(np.diag(cov), 0.0, None))
    except np.linalg.LinAlgError:
        half = np.full(n_par, np.nan)
        notes.append("singular Jacobian: confidence intervals not available")
    if p[1] < p[0]:
        notes.append("fitted Fs < Fc: the data show no Stribeck drop")
    params = {k: float(x) for k, x in zip(NAMES, p)}
    ci = {k: (float(x - h), float(x + h)) for k, x, h in zip(NAMES, p, half)}
    return FitResult(params, ci, r, w, robust, iterations, float(np.sqrt(np.mean(r ** 2))),
                     int(v.size), notes)


def check_fit(result: FitResult, v, F) -> None:
    """Raise :class:`FitError` unless ``result`` (a fit of the points ``v``, ``F``) is finite,
    physical and determined by the data: every parameter and interval finite; Fc, Fs and vs
    positive (friction opposes the sliding, vs is a speed); no interval wider than ten times
    the data's own scale (max |F| for Fc and Fs, max |v| for vs, their ratio for sigma2), nor
    of zero width where the fit leaves residuals (a parameter the data do not move)."""
    v, F = np.asarray(v, float), np.asarray(F, float)
    p, ci = result.params, result.ci95
    bad = [k for k in NAMES if not np.isfinite(p[k])]
    if bad:
        raise FitError(f"the fitted {', '.join(bad)} is not finite: the data do not determine eq. (5)")
    open_ = [k for k in NAMES if not all(np.isfinite(ci[k]))]
    if open_:
        raise FitError(f"the 95 % intervals of {', '.join(open_)} are not finite (a singular Jacobian): the data do "
                       "not determine eq. (5); they need speeds on both sides of the Stribeck drop")
    unphysical = [f"{k} = {p[k]:.4g}" for k in ("Fc", "Fs", "vs") if not p[k] > 0]
    if unphysical:
        raise FitError(f"the fit is not physical ({', '.join(unphysical)}; Fc, Fs and vs must be > 0): the data do "
                       "not follow eq. (5)")
    f_scale, v_scale = float(np.max(np.abs(F))), float(np.max(np.abs(v)))
    scale = {"Fc": f_scale, "Fs": f_scale, "vs": v_scale, "sigma2": f_scale / v_scale}
    for k in NAMES:
        half = (ci[k][1] - ci[k][0]) / 2
        if half > 10.0 * scale[k]:
            raise FitError(f"{k} is not determined by the data: its 95 % interval [{ci[k][0]:.4g}, {ci[k][1]:.4g}] "
                           f"is wider than ten times the data's scale ({scale[k]:.4g})")
        if half == 0 and result.rmse > 0:
            raise FitError(f"{k} is not determined by the data: its 95 % interval has zero width while the fit "
                           f"leaves residuals (rmse {result.rmse:.4g})")
