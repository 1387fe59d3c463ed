"""A measured friction curve mu(v): monotone piecewise-cubic interpolation written on the
``xp`` namespace, and the reading of such a curve from a CSV file.

The interpolant is the shape-preserving cubic Hermite of Fritsch and Carlson (SIAM J. Numer.
Anal. 17, 1980) with the knot slopes of Fritsch and Butland (SIAM J. Sci. Stat. Comput. 5,
1984): a weighted harmonic mean of the neighbouring secants, zero where the data turn, and a
one-sided three-point formula at the ends. It passes through every point, adds no overshoot
(monotone where the data are) and has a continuous first derivative. This is the scheme of
MATLAB's ``pchip`` and scipy's ``PchipInterpolator`` (the tests compare with scipy).

:func:`evaluate` selects the interval with a balanced tree of ``xp.where``: on Exudyn's
symbolic engine (whose ``IfThenElse`` evaluates only the branch taken) a table of n points
costs about log2(n) comparisons and one cubic per evaluation; on floats and numpy arrays a
binary search selects the same interval.
"""
from __future__ import annotations

import bisect
import csv
import io
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from models.numerics import NUMPY
from models.parameters import ParameterError

#: Column names a velocity column and a friction column are found by (case-insensitive), as
#: ``rig fit`` reads its input.
#: The largest curve file read (bytes).
MAX_BYTES = 64 << 20
V_NAMES = ("v", "velocity", "v_m_s", "velocity_m_s", "speed", "sliding_velocity")
F_NAMES = ("mu", "friction_coefficient", "cof", "f", "friction", "force", "f_n", "friction_force")


def pchip_slopes(x, y) -> np.ndarray:
    """Knot slopes dy/dx of the monotone cubic through (x, y), x strictly increasing."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    h = np.diff(x)
    delta = np.diff(y) / h
    if len(x) == 2:
        return np.array([delta[0], delta[0]])
    d = np.zeros_like(y)
    w1, w2 = 2.0 * h[1:] + h[:-1], h[1:] + 2.0 * h[:-1]
    same = delta[:-1] * delta[1:] > 0.0            # the data do not turn at the knot
    with np.errstate(divide="ignore", invalid="ignore"):
        harmonic = (w1 + w2) / (w1 / delta[:-1] + w2 / delta[1:])
    d[1:-1] = np.where(same, harmonic, 0.0)
    d[0] = _end_slope(h[0], h[1], delta[0], delta[1])
    d[-1] = _end_slope(h[-1], h[-2], delta[-1], delta[-2])
    return d


def _end_slope(h0, h1, d0, d1) -> float:
    """One-sided three-point slope at an end, kept from overshooting (Fritsch-Carlson region)."""
    s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1)
    if np.sign(s) != np.sign(d0):
        return 0.0
    if np.sign(d0) != np.sign(d1) and abs(s) > 3.0 * abs(d0):
        return 3.0 * d0
    return float(s)


@dataclass(frozen=True)
class MonotoneCubic:
    """The monotone cubic through the points ``(x, y)`` (x strictly increasing, >= 2 points).

    ``coefficients[k] = (y_k, d_k, c2, c3)``: on [x_k, x_k+1] with t = u - x_k the value is
    ``y_k + t (d_k + t (c2 + t c3))``. Outside [x_0, x_n] the end values hold (the callers
    clip u).
    """

    x: tuple
    coefficients: tuple

    @classmethod
    def through(cls, x, y) -> "MonotoneCubic":
        """The interpolant of the points (checked: finite, x strictly increasing)."""
        x, y = np.asarray(x, float), np.asarray(y, float)
        if x.ndim != 1 or x.shape != y.shape or len(x) < 2:
            raise ParameterError(f"a table needs >= 2 points (v, mu) of equal count, got {x.size} and {y.size}")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
            raise ParameterError("a table holds NaN or infinite values")
        if np.any(np.diff(x) <= 0.0):
            k = int(np.nonzero(np.diff(x) <= 0.0)[0][0])
            raise ParameterError(f"table velocities must increase strictly: v[{k}] = {x[k]:g}, "
                                 f"v[{k + 1}] = {x[k + 1]:g}")
        d, h = pchip_slopes(x, y), np.diff(x)
        delta = np.diff(y) / h
        c2 = (3.0 * delta - 2.0 * d[:-1] - d[1:]) / h
        c3 = (d[:-1] + d[1:] - 2.0 * delta) / h ** 2
        coefficients = tuple((float(a), float(b), float(c), float(e)) for a, b, c, e in zip(y[:-1], d[:-1], c2, c3))
        return cls(tuple(float(v) for v in x), coefficients)

    def __call__(self, u, xp=NUMPY):
        """The interpolant at ``u`` (float, array or symbolic), within [x_0, x_n]."""
        return evaluate(u, self.x, self.coefficients, xp)

    def max_slope(self) -> float:
        """The largest |dy/dx| of the interpolant (exact: the ends and vertex of every quadratic)."""
        best = 0.0
        for (_, d, c2, c3), h in zip(self.coefficients, np.diff(self.x)):
            t = [0.0, float(h)]
            if c3 != 0.0 and 0.0 < -c2 / (3.0 * c3) < h:
                t.append(-c2 / (3.0 * c3))
            best = max(best, *(abs(d + 2.0 * c2 * s + 3.0 * c3 * s * s) for s in t))
        return best


def evaluate(u, x, coefficients, xp=NUMPY):
    """The piecewise cubic at ``u`` on the namespace ``xp`` (see :class:`MonotoneCubic`).

    The interval holding u is k with x_k <= u < x_k+1 (the last one up to x_n). On a symbolic
    namespace a balanced tree of ``xp.where`` selects it; on floats and arrays, where ``where``
    evaluates both branches, a binary search does (the same interval, the same cubic, the same
    numbers).
    """
    if isinstance(u, (float, int, np.floating)):
        return _cubic(u, bisect.bisect_right(x, u, 1, len(x) - 1) - 1, x, coefficients)
    if isinstance(u, np.ndarray):
        k = np.searchsorted(np.asarray(x[1:-1]), u, side="right")
        c = np.asarray(coefficients)[k]
        t = u - np.asarray(x)[k]
        return c[..., 0] + t * (c[..., 1] + t * (c[..., 2] + t * c[..., 3]))

    def node(lo: int, hi: int):    # the intervals lo .. hi-1
        if hi - lo == 1:
            return _cubic(u, lo, x, coefficients)
        mid = (lo + hi) // 2
        return xp.where(u < x[mid], node(lo, mid), node(mid, hi))

    return node(0, len(coefficients))


def _cubic(u, k: int, x, coefficients):
    """The cubic of interval k at u: ``y_k + t (d_k + t (c2 + t c3))``, t = u - x_k."""
    y0, d, c2, c3 = coefficients[k]
    t = u - x[k]
    return y0 + t * (d + t * (c2 + t * c3))


def read_curve(path: str | os.PathLike, columns: tuple[str, str] | None = None):
    """Read a curve (v, friction) from a CSV file with a header row.

    The columns are found by name (:data:`V_NAMES`, :data:`F_NAMES`) unless ``columns`` names
    them. Returns ``(v, f, (v_name, f_name))``; any problem is one :class:`ParameterError`
    naming the file (and line).
    """
    from models.input_files import read_input

    path = Path(path)
    text = read_input(path, "curve file", MAX_BYTES, lambda b: b.decode("utf-8-sig"), "UTF-8 text")
    rows = [r for r in csv.reader(io.StringIO(text)) if any(c.strip() for c in r)]
    if not rows:
        raise ParameterError(f"{path}: the file is empty")
    header = [h.strip() for h in rows[0]]
    lower = [h.lower() for h in header]
    if columns is not None:
        missing = [c for c in columns if c.lower() not in lower]
        if missing:
            raise ParameterError(f"{path}: column(s) {', '.join(missing)} not found; the header has: "
                                 f"{', '.join(header)}")
        iv, i_f = (lower.index(c.lower()) for c in columns)
    else:
        iv = next((lower.index(n) for n in V_NAMES if n in lower), -1)
        i_f = next((lower.index(n) for n in F_NAMES if n in lower), -1)
        if iv < 0 or i_f < 0:
            raise ParameterError(f"{path}: cannot find a velocity column ({'/'.join(V_NAMES[:3])}) and a "
                                 f"friction column ({'/'.join(F_NAMES[:3])}) in the header {', '.join(header)}")
    v, f = [], []
    for line_no, row in enumerate(rows[1:], start=2):
        try:
            v.append(float(row[iv]))
            f.append(float(row[i_f]))
        except (IndexError, ValueError):
            raise ParameterError(f"{path}, line {line_no}: not a number in column '{header[iv]}' or "
                                 f"'{header[i_f]}': {row}"[:300]) from None
        if not (math.isfinite(v[-1]) and math.isfinite(f[-1])):
            raise ParameterError(f"{path}, line {line_no}: NaN or infinite value: {row}"[:300])
    return np.array(v), np.array(f), (header[iv], header[i_f])
