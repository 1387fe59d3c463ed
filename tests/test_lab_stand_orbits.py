"""Periodic orbits of the stand's exact equations by shooting (Fig. 4 set-up, simplified
model): the orbit closes where the simulation settles, its multiplier agrees with the
batched kernel's exponent, and the period doubling on its branch is located."""
import math

import numpy as np
import pytest

from models import lab_stand as ls
from models import lab_stand_chaos as lc
from models.lab_stand_orbits import StandOrbits
from rig.lab_stand.bifurcation import fig4_parameters, stand_parameters

SIMPLIFIED = ls.lab_stand_options(model="simplified")


def test_period_1_orbit_its_multiplier_and_its_period_doubling():
    k1 = 86.6
    p = stand_parameters(fig4_parameters().as_dict(), k1)
    c = np.array(ls.rate_constants(p, SIMPLIFIED, "exact"))
    s0 = ls.static_state(p, SIMPLIFIED, reading="exact")
    orbits = StandOrbits(c, 0.0126, p["h"])
    # at 86.6 N/m the run from the rig's start passes a chaotic transient whose length is set by
    # the start's round-off (measured: a start a few ulps away was still chaotic at 130 s and
    # settled by 160 s): 260 s lets it settle
    guess = orbits.guess(s0, k1, 1, 260.0)
    cont = orbits.continuation()
    first = cont.start(guess, k1, direction=-1.0)
    assert np.max(np.abs(first.u[:-1] - guess[:-1]) / orbits.scale) < 1e-2        # the run had settled on it
    assert first.unstable == 0
    rho = first.multipliers[np.argmax(np.abs(first.multipliers))]
    assert rho.real < -0.5 and abs(rho.imag) < 1e-9
    # the batched kernel's transverse exponent on the settled orbit, from a point of it: log|rho| / T
    on = s0.copy()
    on[orbits.idx] = first.u[:-1]
    (motion,), _ = lc.run_points(c[None], on[None], 0.0126, 0.0, p["h"])
    assert (motion.kind, motion.period) == ("period", 1)
    assert motion.exponent == pytest.approx(math.log(abs(rho)) / first.u[-1], abs=3 * motion.spread / math.sqrt(
        motion.n_windows) + 0.01)
    branch = cont.run(first, 30, lam_range=(85.3, 87.0), events=("period doubling",))
    (pd,) = [e for e in branch.events if e.kind == "period doubling"]
    assert 85.40 < pd.solution.lam < 85.47
    assert np.min(np.abs(pd.solution.multipliers + 1.0)) < 1e-4
    assert all(s.unstable == 0 for s in branch.solutions if s.lam > pd.solution.lam + 1e-3)
    assert all(s.unstable == 1 for s in branch.solutions if s.lam < pd.solution.lam - 1e-3)
