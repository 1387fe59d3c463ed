"""The batched classifier on the stand's exact equations (Fig. 4 set-up, full model): a known
period-3 point read as period 3, the rig's known transient at 84.3 N/m not read as chaos, a
chaotic point with its exponent; the kernel's exponent on a damped stand is the largest real
part of its linearization's eigenvalues."""
import numpy as np
import pytest

from models import lab_stand as ls
from models import lab_stand_chaos as lc
from models.motion_classes import ClassifySettings
from rig.lab_stand.bifurcation import fig4_parameters, stand_parameters

FULL = ls.lab_stand_options(model="full")


def _inputs(points):
    rows = []
    for k1, start in points:
        p = stand_parameters(fig4_parameters().as_dict(), k1)
        rows.append((ls.rate_constants(p, FULL, "exact"), ls.static_state(p, FULL, reading=start)))
    return np.array([r[0] for r in rows]), np.array([r[1] for r in rows])


def test_period_3_transient_and_chaos_are_told_apart():
    """Belt 12.6 mm/s (the programmed 12.566 makes 85.25 chaotic). 85.25 N/m: period 3 (found by a
    0.05 N/m scan of 84.5-85.5 N/m, docs/chaos_and_periodic_orbits.md);
    84.3 N/m from the rig's start (the truncated equations' rest state): the transient that the
    Fig. 4 study's fixed 15 s did not drop, settling to period 1; 85.1 N/m: chaotic (still so
    over 1000 s, exponent 0.150 +- 0.019 /s; 85.0 N/m, chaotic for 900 s, then settles to period 5)."""
    c, s0 = _inputs([(85.25, "exact"), (84.3, "project"), (85.1, "exact")])
    (p3, transient, chaos), records = lc.run_points(c, s0, 0.0126, 0.0, 2.5e-4)
    assert (p3.kind, p3.period) == ("period", 3), p3
    assert p3.exponent < 0.0
    xs, _ = records[0].arrays("slip")
    assert len(set(np.round(xs[-9:], 6))) == 3                      # three slip onsets, repeating
    assert (transient.kind, transient.period) == ("period", 1), transient
    assert transient.settle_s > 15.0 and transient.exponent < -0.1
    assert chaos.kind == "chaotic", chaos
    assert chaos.exponent > 0.08 and chaos.exponent - 2 * chaos.spread / np.sqrt(chaos.n_windows) > 0.01
    assert chaos.t_end_s >= ClassifySettings().chaos_record_s


def test_exponent_of_a_damped_stand_is_its_slowest_decay():
    p = stand_parameters(fig4_parameters().as_dict(), 85.0).updated(mu0=0.0, c1=1.0, c2=0.5)
    c = np.array([ls.rate_constants(p, FULL, "exact")])
    s0 = ls.static_state(p, FULL, reading="exact")
    s0[0] += 1e-3
    settings = lc.Settings(window_s=5.0, classify=ClassifySettings(t_max_s=20.0))
    (motion,), (record,) = lc.run_points(c, s0[None], 0.0126, 0.0, 2.5e-4, settings)
    rest = ls.static_state(p, FULL, reading="exact")
    idx = [0, 1, 2, 5, 6, 7, 9]
    J = np.zeros((len(idx), len(idx)))
    for k, j in enumerate(idx):
        e = np.zeros(len(ls.STATE))
        e[j] = 1e-7
        df = (np.array(ls.exact_rates(c[0], rest + e, 0.0126, 0.0)) - np.array(ls.exact_rates(c[0], rest - e, 0.0126,
                                                                                                0.0))) / 2e-7
        J[:, k] = df[idx]
    slowest = np.max(np.linalg.eigvals(J).real)
    assert -5.0 < slowest < -0.5
    assert np.mean(record.windows[1:]) == pytest.approx(slowest, rel=0.05)
    assert motion.kind == "steady"
