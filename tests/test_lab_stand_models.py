"""The lab stand's mathematics: Steiner inertia, friction law, contact, parameters, options, linear modes."""
import math

import numpy as np
import pytest

from models.angle_bar import TABLE1_J, angle_bar_inertia, cg_distance, mass_for_inertia
from models.drive_programs import Constant, LinearSweep
from models.friction import mu_eq9, mu_eq9_coulomb_limit, mu_eq9_peak
from models.lab_stand import (
    BaseContact,
    Motors,
    check_pendulum,
    default_programs,
    lab_stand_options,
    linearized_modes,
    machine_driven_chain_table1,
    pulley_speed_deg_s,
)
from models.numerics import NUMPY, SCALAR
from models.parameters import ParameterError

A, B = 0.087, 0.01  # sec. 2.2


def test_steiner_split_and_cg_distance_match_sec_2_2():
    r = angle_bar_inertia(A, B, 1.0)
    assert r.share_S1 == pytest.approx(0.53, abs=0.005)
    assert r.share_S2 == pytest.approx(0.47, abs=0.005)
    # l = a (b - a) / (sqrt 2 (b - 2a)), evaluated by hand: 0.087*0.077/(1.41421*0.164)
    assert cg_distance(A, B) == pytest.approx(0.087 * 0.077 / (math.sqrt(2) * 0.164), rel=1e-12)


def test_steiner_closed_form_close_to_sum_of_parts():
    r = angle_bar_inertia(A, B, 0.079)
    # the paper's closed form J_s ~ m_a (b^2/4 + a^2/3 - ab/3) approximates J1 + J2
    assert r.J_s == pytest.approx(r.J1 + r.J2, rel=0.02)
    assert r.J == pytest.approx(0.079 * r.l**2 + r.J_s, rel=1e-12)
    assert r.J_cg_steiner == pytest.approx(r.J_s - 0.079 * r.l**2, rel=1e-12)


def test_table1_inertia_gives_m_a_of_79_g():
    m_a = mass_for_inertia(TABLE1_J, A, B)
    assert m_a == pytest.approx(0.079, abs=5e-4)
    assert angle_bar_inertia(A, B, m_a).J == pytest.approx(TABLE1_J, rel=1e-12)


def test_steiner_rejects_bad_geometry():
    with pytest.raises(ValueError, match="0 < b < a"):
        angle_bar_inertia(0.01, 0.087, 0.079)


def test_friction_law_is_odd_and_zero_at_rest():
    v = np.linspace(-0.2, 0.2, 401)
    mu = mu_eq9(v, 0.5, 200.0, 0.7, 3.0)
    assert mu_eq9(0.0, 0.5, 200.0, 0.7, 3.0) == 0.0
    np.testing.assert_allclose(mu, -mu[::-1], atol=1e-15)


@pytest.mark.parametrize("v", [-0.3, -0.01, 0.002, 0.05, 1.0])
def test_friction_law_tends_to_its_coulomb_limit(v):
    sharp = mu_eq9(v, 0.5, 1e7, 0.7, 3.0)
    assert sharp == pytest.approx(float(mu_eq9_coulomb_limit(v, 0.5, 3.0)), rel=1e-9)


def test_friction_peak_is_below_mu0_times_1_plus_beta():
    v_peak, mu_peak = mu_eq9_peak(0.5, 200.0, 0.7, 3.0)
    assert 0.5 < mu_peak < 0.5 * 1.7
    assert 1.0 / 200 < v_peak < 3.0 / 200  # the spike sits at alpha V of order 1
    assert mu_eq9(v_peak * 1.01, 0.5, 200.0, 0.7, 3.0) < mu_peak


def test_parameter_set_has_units_and_sources_for_every_value():
    records = machine_driven_chain_table1().records()
    assert len(records) > 30
    missing = [r["name"] for r in records if not (r["unit"] and r["source"])]
    assert missing == []
    chosen = [r["name"] for r in records if r["source"].startswith("not given")]
    calibrated = [r["name"] for r in records if r["source"].startswith("calibrated")]
    frame = {"m_f", "k_fx", "c_fx", "c_fy", "m_post", "c_px", "c_py", "drive_jolt_deg"}
    assert {"m_s", "r_un", "m_a", "k_by", "r_bp", "b_m", "T_l", "d_m"} | frame <= set(chosen)
    # the frame to Fig. 7 by rig calibrate; the friction laws Fc, Fs, vs to eq. (9)
    assert set(calibrated) == {"k_fy", "k_px", "k_py", "drive_jolt_Ns", "Fc", "Fs", "vs"}


def test_chosen_values_do_what_their_sources_say():
    p = machine_driven_chain_table1()
    M = p["m"] + p["m_s"]
    w200 = 2 * math.pi * 200.0
    assert M == pytest.approx(0.24)                                         # m_s: "M = 0.24 kg"
    assert p["m_u"] * p["r_un"] * w200**2 == pytest.approx(0.33, rel=0.02)   # r_un: "0.33 N at 200 Hz"
    assert p["m_u"] * p["r_un"] * w200**2 / (M * p["g"]) == pytest.approx(0.14, abs=0.005)  # "14%"
    assert math.sqrt(p["k_by"] / M) / (2 * math.pi) == pytest.approx(325, rel=0.01)        # k_by: "~325 Hz"
    assert p["c_by"] / (2 * math.sqrt(p["k_by"] * M)) == pytest.approx(0.1, rel=0.01)     # c_by: "ratio 0.1"
    assert math.radians(p["omega_p"]) * p["r_bp"] == pytest.approx(12.6e-3, rel=0.005)    # r_bp: "12.6 mm/s"
    assert p["J_u"] == pytest.approx(0.5 * 0.14 * 0.01**2, rel=1e-12)                      # J_u: "0.14 kg, 10 mm"
    assert p["d_un"] == pytest.approx(2 * 0.21e-3 / 1267, rel=0.01)                        # d_un: "two MT68"
    assert math.sqrt(p["k_fx"] / p["m_f"]) / (2 * math.pi) == pytest.approx(1050.0, rel=1e-3)   # k_fx: "1050 Hz"
    for k, c, m, zeta in (("k_fx", "c_fx", "m_f", 0.05), ("k_fy", "c_fy", "m_f", 0.05),   # "ratio 0.05", "0.02"
                          ("k_px", "c_px", "m_post", 0.02), ("k_py", "c_py", "m_post", 0.02)):
        assert p[c] / (2 * math.sqrt(p[k] * p[m])) == pytest.approx(zeta, rel=2e-3)   # dampers to 0.1 N s/m


@pytest.mark.parametrize("change, match", [({"m": -0.1}, r"'m'.*\(0, inf\)"), ({"k1": math.nan}, "'k1'"),
                                           ({"mu_0": 0.4}, "did you mean 'mu0'"),
                                           ({"full_model": 1}, "unknown parameter 'full_model'"),
                                           ({"sensor_noise": 1}, "unknown parameter 'sensor_noise'")])
def test_bad_parameters_name_the_parameter(change, match):
    with pytest.raises(ParameterError, match=match):
        machine_driven_chain_table1().updated(change)


@pytest.mark.parametrize("change, match", [
    ({"model": "2.5"}, r"option 'model' of lab stand = '2.5' is not one of: simplified, full"),
    ({"model": "ful"}, r"did you mean 'full'"),
    ({"noise": "1"}, r"not one of: off, laser"),
    ({"belt": "pull"}, r"not one of: constant, sweep"),
    ({"drive": "sweep"}, r"not one of: smooth, stepper"),
    ({"frame": "soft"}, r"not one of: rigid, compliant"),
])
def test_bad_options_name_the_choices(change, match):
    with pytest.raises(ParameterError, match=match):
        lab_stand_options().updated(change)
    with pytest.raises(ParameterError, match=match.split(" of lab stand")[0]):
        lab_stand_options(**change)


def test_options_set_an_experiments_defaults():
    o = lab_stand_options(noise="laser", belt="sweep")
    assert o.as_dict() == {"model": "simplified", "noise": "laser", "belt": "sweep", "drive": "smooth",
                           "frame": "rigid", "friction": "eq9"}
    assert o.changed() == {} and o.updated(noise="off").changed() == {"noise": "off"}


def test_default_programs_follow_the_belt_option():
    p = machine_driven_chain_table1().updated(omega_un=1256.6)
    v0 = math.radians(7.2) * 0.1
    const = default_programs(p)
    assert const.belt == Constant(v0) and const.rotor == Constant(1256.6)
    sweep = default_programs(p, lab_stand_options(belt="sweep"))
    assert sweep.belt == LinearSweep(v0, 0.0, 20.0)
    assert sweep.belt(10.0) == pytest.approx(v0 / 2) and sweep.belt(25.0) == 0.0


def test_base_contact_pushes_and_never_pulls():
    c = BaseContact.of(machine_driven_chain_table1())
    y = np.array([-2.4e-6, -1e-6, 0.0, 1e-6])       # m; < 0 presses into the base
    n = c.normal_force(y, np.zeros(4))
    np.testing.assert_allclose(n, [2.4, 1.0, 0.0, 0.0])
    assert c.normal_force(-1e-6, -0.01, SCALAR) == pytest.approx(1.0 + 0.98)   # damping adds while pressing in
    assert c.normal_force(-1e-6, 0.05, SCALAR) == 0.0                          # lifting off fast: no pull
    # friction: mu(V) N, odd in V_rel, zero without load, eq. (9)'s far value mu0/(1 + gamma |V|)
    assert c.friction_force(1.0, 2.0, SCALAR) == pytest.approx(2.0 * 0.5 / 4.0)
    assert c.friction_force(-0.02, 2.0, NUMPY) == -c.friction_force(0.02, 2.0, NUMPY)
    assert c.friction_force(0.02, 0.0, SCALAR) == 0.0


def test_detached_pendulum_requires_no_springs():
    p = machine_driven_chain_table1().updated(m_a=0.0)
    with pytest.raises(ParameterError, match="k2 and k3 must be 0"):
        check_pendulum(p)
    check_pendulum(p.updated(k2=0.0, k3=0.0))


def test_linearized_modes_solve_the_2x2_eigenproblem():
    p = machine_driven_chain_table1()
    modes = linearized_modes(p)
    f1, f2 = modes.frequencies_hz
    # hand check of the uncoupled limits: block sqrt((k1+k2)/M), pendulum sqrt(k_eff r^2/J)
    assert 5.5 < f1 < math.sqrt((367 + 76) / 0.24) / (2 * math.pi) + 0.01
    assert f2 > 9.0
    # docs/physics_reference.md §1.5: 6.25 and 10.02 Hz for M = 0.24 kg, not the paper's 9.87 / 14.20 Hz
    assert f1 == pytest.approx(6.3, abs=0.15) and f2 == pytest.approx(10.0, abs=0.2)


def test_stepper_program_at_1000_steps_gives_table2_speed():
    p = machine_driven_chain_table1()
    assert pulley_speed_deg_s(p.updated(omega_p=3.0)) == 3.0          # no stepper: omega_p drives
    assert pulley_speed_deg_s(p.updated(steps_per_s=1000)) == pytest.approx(7.2, rel=1e-12)
    assert pulley_speed_deg_s(p.updated(steps_per_s=3000)) == pytest.approx(21.6, rel=1e-12)


def test_motors_follow_eq_1_and_the_imbalance_force():
    p = machine_driven_chain_table1()
    motors = Motors.of(p)
    fx, fy = motors.imbalance_force(np.array([0.0, math.pi / 2]), 1256.6)
    np.testing.assert_allclose(fx, [0.3316, 0.0], atol=1e-4)        # m_u r_un w^2 along the rotor angle
    np.testing.assert_allclose(fy, [0.0, 0.3316], atol=1e-4)
    w_ref, w = 1.2, 1.0
    T_e = p["d_m"] * (w_ref - w) + p["b_m"] * w_ref + p["T_l"]      # the motor law
    assert motors.drive_torque(w_ref, w) == pytest.approx(T_e - p["b_m"] * w - p["T_l"], rel=1e-12)  # eq. (1)
    assert motors.exciter_torque(1256.6, 1256.6) == 0.0 and motors.exciter_torque(1.0, 0.0) == p["d_un"]


def test_the_reference_solves_either_reading():
    """reading = literal: eqs. (7a)-(8) as printed (rigid base, M g lambda_r in 7b, N of eq. 8);
    project: the rig's reading (soft base, m_a g lambda_r in 7b, N the base's contact force)."""
    from models.lab_stand import STATE, angle_bar_inertia, lambda_r, solve_reference, static_state
    p = machine_driven_chain_table1()
    M, r, l = p["m"] + p["m_s"], p["r"], angle_bar_inertia(p["a"], p["b"], p["m_a"]).l
    x1, y1, yb = (STATE.index(k) for k in ("x1", "y1", "y_b"))
    for reading, weight in (("project", p["m_a"]), ("literal", M)):
        s = static_state(p, reading=reading)
        s3 = s[y1] - s[yb] + s[x1] ** 2 / (2 * r)              # k3's stretch
        # (7b) at rest: k2 z1 + k3 s3 + weight g lambda_r(y1) = -Q / r, z1 = x1 + y1
        assert p["k2"] * (s[x1] + s[y1]) + p["k3"] * s3 + weight * p["g"] * lambda_r(s[y1], l, r) == pytest.approx(
            -p["Q"] / r, rel=1e-9)
    literal = static_state(p, reading="literal")
    assert literal[yb] == 0.0 and literal[y1] < static_state(p)[y1] < 0.0   # three times the weight torque
    t, project_run = solve_reference(p, t_end=1.0)
    _, literal_run = solve_reference(p, t_end=1.0, reading="literal")
    assert np.all(literal_run[:, yb] == 0.0) and np.all(np.isfinite(literal_run))
    assert np.ptp(literal_run[:, 0]) > 1e-3                                   # it sticks and slips too
    assert np.max(np.abs(literal_run[:, 0] - project_run[:, 0])) > 0.05 * np.ptp(project_run[:, 0])
    with pytest.raises(ParameterError, match=r"option 'reading' of the reference = 'printed' is not one of: "
                                             r"project, literal, exact"):
        solve_reference(p, t_end=0.1, reading="printed")
