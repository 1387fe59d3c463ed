"""The stand's static start and linearization (numpy's Newton, models.numerics.newton_root)
against scipy's root finders, which they replaced on a run's path."""
import numpy as np
import pytest
from scipy.optimize import brentq, fsolve

import models.lab_stand as ls
from models.numerics import newton_root
from models.parameters import ParameterError
from rig.lab_stand.cases import CASES


def _fsolve_start(p, options, reading):
    """The start as scipy's fsolve found it (the code before): same residual, same initial guess."""
    s = ls.static_state(p, options, reading=reading)   # the fixed entries (rotor, pulley speeds)
    literal = reading == "literal"
    f = ls.reference_rhs(p.updated(m_u=0.0, mu0=0.0), options, reading=reading)
    idx = [ls.STATE.index(k) for k in ("x1", "y1", "y_b")]
    acc = [ls.STATE.index(k) for k in ("x1_t", "y1_t", "y_b_t")]
    fixed = ([] if p["m_a"] > 0.0 else [1]) + ([2] if literal else [])

    def res(q):
        s2 = s.copy()
        s2[idx] = q
        a = np.array(f(0.0, s2))[acc]
        return [q[i] if i in fixed else a[i] for i in range(3)]

    q0 = [0.0, 0.0, 0.0 if literal else -(p["m"] + p["m_s"]) * p["g"] / p["k_by"]]
    return fsolve(res, q0, xtol=1e-13), s[idx]


@pytest.mark.parametrize("case", [1, 4, 8])
@pytest.mark.parametrize("reading", ["project", "literal", "exact"])
@pytest.mark.parametrize("k1", [83.0, 367.0])
def test_the_start_is_fsolves_to_a_few_ulps(case, reading, k1):
    p, options = CASES[case].parameters().updated(k1=k1), CASES[case].options()
    theirs, ours = _fsolve_start(p, options, reading)
    assert np.all(np.abs(ours - theirs) <= 8 * np.spacing(np.abs(theirs)) + 1e-300)


def test_the_linearization_holds_brentqs_static_pendulum():
    p = CASES[3].parameters()
    l, r = ls.angle_bar_inertia(p["a"], p["b"], p["m_a"]).l, p["r"]
    y_s = brentq(lambda y: (p["k2"] + p["k3"]) * y + p["m_a"] * p["g"] * ls.lambda_r(y, l, r) + p["Q"] / r,
                 -0.5 * r, 0.5 * r, xtol=1e-15)
    assert ls.linearized_modes(p).y1_static == pytest.approx(y_s, rel=1e-13)


def test_newton_differences_into_a_one_sided_contact_and_refuses_what_it_cannot_solve():
    press = lambda y: [np.where(y[0] < 0, -1e6 * y[0], 0.0) - 2.0]   # noqa: E731  a base under a 2 N weight
    assert newton_root(press, [0.0], [-1e-6])[0] == pytest.approx(-2e-6, rel=1e-12)
    with pytest.raises(ArithmeticError, match="singular"):
        newton_root(press, [0.0], [1e-6])              # upwards the base feels nothing
    with pytest.raises(ParameterError, match="no static start found"):
        ls.static_state(CASES[4].parameters().updated(k_by=1e-300), CASES[4].options())
