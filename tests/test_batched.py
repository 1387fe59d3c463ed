"""The batched engine of Fig. 4: the compiled kernel solves the reduced equations of
models.lab_stand and sections them as the study sections the rig's signals; against the
Exudyn rig it stays within its stated tolerance; what it does not model is refused."""
import math

import numpy as np
import pytest

from models import lab_stand as ls
from models import lab_stand_batched as kernel
from models.parameters import ParameterError
from rig import experiments
from rig.lab_stand import batched
from rig.lab_stand.bifurcation import fig4_parameters, study_options, study_setup
from rig.lab_stand.fig4_points import k1_values
from rig.signals import poincare_section
from rig.sweep import SweepResult

V_SLIP = 0.02


def _one(p, model):
    o = ls.lab_stand_options(model=model)
    pr = ls.default_programs(p, o)
    return o, np.array([ls.rate_constants(p, o)]), np.array([ls.static_state(p, o, pr)]), pr


@pytest.mark.parametrize("model", ["simplified", "full"])
def test_kernel_solves_the_reference_equations_and_sections_them_like_the_study(model):
    p = ls.machine_driven_chain_table1().updated(k1=85.0)
    o, c, s0, pr = _one(p, model)
    b = kernel.integrate(c, s0, [pr.belt(0.0)], [pr.rotor(0.0)], p["h"], 2000.0, 4.0, 1.0, V_SLIP, n_trace=8001)
    t, ref = ls.solve_reference(p, o, 4.0, rtol=1e-10, atol=1e-12)
    assert b.status[0] == kernel.OK and np.ptp(ref[:, 0]) > 5e-3          # a mm-size stick-slip
    assert np.max(np.abs(b.trace[0] - ref[:, 0])) < 1e-6                 # RK4 at h against RK45
    keep = t >= 1.0
    a = np.gradient(ref[:, 5], t)
    v_b = p["r_bp"] * ref[:, 9] if model == "full" else pr.belt(t)
    expected = {"poincare": poincare_section(t[keep], ref[keep, 0], a[keep])[1],
                "slip": poincare_section(t[keep], ref[keep, 0], (ref[:, 5] - v_b + V_SLIP)[keep])[1]}
    for name, xs in expected.items():
        got = b.sections[name][0]
        assert got.size == xs.size > 0, name
        assert np.max(np.abs(got - xs)) < 1e-5, name        # the study's 10 um distinct tolerance
    assert b.x_range[0, 0] == pytest.approx(ref[keep, 0].min(), abs=1e-6)


def test_kernel_stops_a_point_that_leaves_physics():
    p = ls.machine_driven_chain_table1().updated(k1=85.0)
    _o, c, s0, pr = _one(p, "simplified")
    c2 = np.vstack([c, c])
    c2[1, ls.RATE_CONSTANTS.index("k_by")] = 1e9            # a base far too stiff for h = 0.5 ms
    b = kernel.integrate(c2, np.vstack([s0, s0]), [pr.belt(0.0)] * 2, [0.0] * 2, 5e-4, 2000.0, 1.0, 0.0, V_SLIP)
    assert b.status[0] == kernel.OK and b.status[1] in (kernel.NOT_FINITE, kernel.OUT_OF_BOUNDS)
    assert 0.0 < b.t_fail[1] < 0.1 and np.isnan(b.t_fail[0])


@pytest.mark.parametrize("model", ["simplified", "full"])
def test_batched_engine_follows_the_rig_pointwise(model):
    """The batched engine on the exact equations and the rig from the same start: x1 and y1
    within 1 um over the first 2 s (measured: about 10 nm); the truncated equations part by
    tens of um."""
    for k1 in (83.0, 85.5):
        exact = batched.pointwise(_fixed(), model, k1)
        assert exact["within"] and exact["x1_max_um"] <= 1.0 and exact["y1_max_um"] <= 1.0, exact
        assert exact["x1_range_mm"] > 5.0                                     # a stick-slip of millimetres
    truncated = batched.pointwise({**_fixed(), "equations": "truncated"}, model, 85.5)
    assert not truncated["within"] and truncated["x1_max_um"] > 10.0


def _fixed(**options):
    return study_setup(fig4_parameters(), options=study_options().updated(engine="batched", **options))[1]


def test_engine_check_sets_the_rigs_class_and_exponent_beside_the_batched_ones(tmp_path):
    m = experiments.run("fig4-bifurcation", {"engine": "batched", "k1_count": 2, "models": "full"}, out=tmp_path,
                        quick=True, progress=None).summary["measured"]
    check = m["engine_check"]
    assert check["equations"] == "exact" and check["pointwise_within"] and check["max_x1_um"] <= 1.0
    (row,) = check["points"]                                    # check_per_model = 1 in the quick form
    assert (row["model"], row["k1"]) == ("full", 83.0) and check["compared"] == 1
    rig, bat = row["rig"], row["batched"]
    assert (rig["kind"], rig["period"]) == (bat["kind"], bat["period"]) and check["same_class"] == 1
    assert rig["exponent"] == pytest.approx(bat["exponent"], abs=2 * math.hypot(rig["exponent_se"], bat["exponent_se"]))
    assert rig["exponent"] < -0.1                             # converging onto its orbit, in both engines


@pytest.mark.parametrize("setting, match", [({"frame": "compliant"}, "option 'frame'"),
                                            ({"noise": "laser"}, "option 'noise'"),
                                            ({"belt": "sweep"}, "option 'belt'"),
                                            ({"k_fx": 1e6}, "parameter 'k_fx'")])
def test_batched_refuses_what_it_does_not_model(tmp_path, setting, match):
    with pytest.raises(ParameterError, match=f"{match}.*engine=exudyn"):
        experiments.run("fig4-bifurcation", {"engine": "batched", **setting}, out=tmp_path, progress=None)
    assert list(tmp_path.iterdir()) == []
    if "frame" not in setting:      # the Exudyn engine takes it (the frame: no, it restarts from the stand's state)
        study_setup(fig4_parameters(), options=study_options().updated({k: v for k, v in setting.items()
                                                                        if k in study_options()}))


def test_chunks_cover_the_grid_and_spread_back_in_k1_order():
    p = fig4_parameters().updated(k1_count=7)
    todo = batched.chunks(p, ("simplified", "full"), chunk=3)
    assert [pt["model"] for pt in todo] == ["simplified", "full"] * 3
    assert sorted(k for pt in todo if pt["model"] == "full" for k in pt["k1"]) == k1_values(p).tolist()
    results = [None if pt["model"] == "full" and pt["k1"][0] == 83.0 else
               {"per_k1": [{"kind": "period", "x_min_m": k, "solve_wall_s": 1.0} for k in pt["k1"]]} for pt in todo]
    errors = [None if r else "ValueError: boom" for r in results]
    res = batched.spread(SweepResult(todo, results, errors, [1.0] * 6), [True, False] * 3, ("simplified", "full"))
    assert [pt["model"] for pt in res.points] == ["simplified"] * 7 + ["full"] * 7
    assert [pt["k1"] for pt in res.points[:7]] == sorted(pt["k1"] for pt in res.points[:7])
    assert [r["x_min_m"] for r in res.results[:7]] == [pt["k1"] for pt in res.points[:7]]
    assert res.resumed == 7 and res.computed == 7
    failed = {(pt["model"], pt["k1"]): e for pt, e in zip(res.points, res.errors) if e}
    assert failed == {("full", k): "ValueError: boom" for k in k1_values(p)[::3]}     # the failed chunk's 3 k1
