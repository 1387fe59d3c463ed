"""The exact equations of the lab stand (models.lab_stand_equations.exact_rates) are the ones
the Exudyn rig solves: the batched kernel on them follows the rig pointwise (<= 1 um in the
block's x1 and the pendulum's y1 over the first 2 s at the Fig. 4 set-up, both models); the
paper's truncated equations do not (tens of um)."""
import math

import numpy as np
import pytest

from models import lab_stand as ls
from models import lab_stand_batched as kernel
from rig.lab_stand import rig as rl
from rig.lab_stand.bifurcation import fig4_parameters, stand_parameters

K1 = (83.0, 84.3, 84.55, 85.0, 85.5)
COMPARE_S = 2.0


def _kernel_inputs(p, options, reading):
    programs = ls.default_programs(p, options)
    return (np.array([ls.rate_constants(p, options, reading)]), ls.static_state(p, options, programs)[None],
            [programs.belt(0.0)], [programs.rotor(0.0)])


@pytest.mark.parametrize("model", ["simplified", "full"])
def test_the_kernel_on_the_exact_equations_follows_the_rig(model):
    options = ls.lab_stand_options(model=model)
    fixed = fig4_parameters().as_dict()
    for k1 in K1:
        p = stand_parameters(fixed, k1)
        run = rl.simulate(p, options, COMPARE_S)
        rig = np.column_stack([run["block_x_m"], run["pendulum_y1_m"]])
        dev = {}
        for reading in ("exact", "project"):
            c, s0, v, w = _kernel_inputs(p, options, reading)
            states = kernel.trajectories(c, s0, v, w, p["h"], p["sample_rate"], COMPARE_S)[0]
            assert states.shape[0] == run.time_s.size
            dev[reading] = np.max(np.abs(states[:, :2] - rig), axis=0)
        assert np.ptp(rig[:, 0]) > 5e-3                                 # a stick-slip of millimetres
        assert np.all(dev["exact"] <= 1e-6), (k1, dev)
        assert dev["project"][0] > 10e-6, (k1, dev)                    # the truncation shows


def test_exact_and_truncated_equations_agree_in_the_small():
    """At the pendulum's zero angle and small displacements both sets of equations give the
    same accelerations and the same stiffness and damping (their Jacobian), to the order of
    the truncation: an independent check of the exact geometry's signs."""
    p = ls.machine_driven_chain_table1().updated(k1=85.0)
    options = ls.lab_stand_options(model="full")
    s0 = np.zeros(len(ls.STATE))
    s0[[0, 2, 5, 6, 9]] = 1e-4, -(p["m"] + p["m_s"]) * p["g"] / p["k_by"], 1e-3, -2e-3, 0.126
    ce, ct = ls.rate_constants(p, options, "exact"), ls.rate_constants(p, options, "project")

    def acc(c, rates, s):
        return np.array(rates(c, s, 0.0126, 0.0))[5:8]

    scale = np.array([p["g"], p["m_a"] * p["g"] * p["r"] / ls.pendulum_inertia(p), p["g"]])
    assert np.all(np.abs(acc(ce, ls.exact_rates, s0) - acc(ct, ls.paper_reduced_rates, s0)) <= 1e-3 * scale)
    for j, step in ((0, 1e-6), (1, 1e-6), (5, 1e-5), (6, 1e-5)):       # d(acc)/d(x1, y1, x1', y1')
        e = np.zeros(len(ls.STATE))
        e[j] = step
        de = (acc(ce, ls.exact_rates, s0 + e) - acc(ce, ls.exact_rates, s0 - e)) / (2 * step)
        dt = (acc(ct, ls.paper_reduced_rates, s0 + e) - acc(ct, ls.paper_reduced_rates, s0 - e)) / (2 * step)
        assert np.allclose(de[:2], dt[:2], rtol=0.02, atol=1e-3 * np.max(np.abs(dt[:2]))), (j, de, dt)
    assert np.allclose(np.array(ls.exact_rates(ce, s0, 0.0126, 0.0))[[0, 1, 2, 3, 4, 8, 9]],
                       np.array(ls.paper_reduced_rates(ct, s0, 0.0126, 0.0))[[0, 1, 2, 3, 4, 8, 9]])


def test_the_exact_equations_see_the_rigs_geometry():
    p = ls.machine_driven_chain_table1()
    g = rl.geometry(p)
    r, l = p["r"], ls.angle_bar_inertia(p["a"], p["b"], p["m_a"]).l
    assert rl.L2 == ls.K2_REST_LENGTH
    assert np.allclose(np.add(g.pivot, g.arm_T1), np.add(g.block_B, (-ls.K2_REST_LENGTH, 0.0)))   # k2 level
    assert np.allclose(np.add(g.pivot, g.arm_T2), np.add(g.block_A, (0.0, r)))                    # k3 upright
    assert np.allclose(g.cg, (-l / math.sqrt(2), -l / math.sqrt(2)))


def test_the_static_state_of_the_exact_equations_is_at_rest():
    p = stand_parameters(fig4_parameters().as_dict(), 85.0)
    options = ls.lab_stand_options(model="simplified")
    s = ls.static_state(p, options, reading="exact")
    quiet = ls.rate_constants(p.updated(m_u=0.0, mu0=0.0), options, "exact")
    acc = np.array(ls.exact_rates(quiet, s, 0.0126, 0.0))[5:8]
    assert np.all(np.abs(acc) < 1e-9)
    assert abs(s[1] - ls.static_state(p, options)[1]) > 1e-6   # the truncated one rests elsewhere
