"""Array namespaces for writing a formula once and evaluating it on scalars, arrays or
Exudyn symbolic expressions (the rig builds the symbolic namespace).

A namespace provides ``abs, sin, cos, exp, tanh, cosh, sqrt, minimum, maximum, sign``,
``mod(a, b)`` (the remainder of a / b with the sign of a, C's ``fmod`` as Exudyn's) and
``where(condition, a, b)`` (``a`` where the condition holds, else ``b``).
"""
import math
from types import SimpleNamespace

import numpy as np

#: Plain Python floats: the fastest choice inside a scipy right-hand side.
SCALAR = SimpleNamespace(abs=abs, sin=math.sin, cos=math.cos, exp=math.exp, tanh=math.tanh, cosh=math.cosh,
                         sqrt=math.sqrt, minimum=min, maximum=max,
                         sign=lambda x: float((x > 0) - (x < 0)), mod=math.fmod,
                         where=lambda c, a, b: a if c else b)

#: numpy arrays (the default of the formulas).
NUMPY = SimpleNamespace(abs=np.abs, sin=np.sin, cos=np.cos, exp=np.exp, tanh=np.tanh, cosh=np.cosh,
                        sqrt=np.sqrt, minimum=np.minimum, maximum=np.maximum, sign=np.sign, mod=np.fmod,
                        where=np.where)


def newton_root(f, x0, scale, xtol: float = 1e-13, max_iter: int = 50) -> np.ndarray:
    """A root of ``f`` (a vector function of a vector) by Newton's method from ``x0``.

    The Jacobian is taken by differences of ``1e-6 scale`` (``scale``: the size of each
    unknown, in its unit; a negative one differences downwards, into a one-sided contact);
    iterations stop once a step is below ``xtol`` of ``max(|x|, |scale|)`` in every unknown
    (Newton's error after such a step is far below round-off). Written here so that a run's
    start does not import ``scipy.optimize`` (0.4 s of CPU); it finds the root
    ``scipy.optimize.fsolve`` finds, to a few ulps (``tests/test_static_state.py``).
    Raises ``ArithmeticError`` after ``max_iter`` steps without convergence.
    """
    x, steps = np.array(x0, dtype=float), 1e-6 * np.asarray(scale, dtype=float)
    scale = np.abs(np.asarray(scale, dtype=float))
    for _ in range(max_iter):
        r = np.asarray(f(x), dtype=float)
        jac = np.empty((len(r), len(x)))
        for j, d in enumerate(steps):
            xd = x.copy()
            xd[j] += d
            jac[:, j] = (np.asarray(f(xd), dtype=float) - r) / d
        try:
            step = np.linalg.solve(jac, r)
        except np.linalg.LinAlgError:
            step = np.full(len(x), np.nan)
        if not np.all(np.isfinite(step)):
            raise ArithmeticError(f"Newton's method met a singular or non-finite Jacobian at ({_g(x)})")
        x = x - step
        if np.all(np.abs(step) <= xtol * np.maximum(np.abs(x), scale)):
            return x
    raise ArithmeticError(f"Newton's method did not converge in {max_iter} steps from ({_g(x0)}) (last step "
                          f"({_g(step)}))")


def _g(values) -> str:
    return ", ".join(f"{float(v):.4g}" for v in values)
