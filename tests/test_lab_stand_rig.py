"""The Exudyn stand against the paper's reduced equations solved with scipy.

Tolerances: with Q = 0 the pendulum stays within a few degrees of its rest position, where
the paper's truncated geometry (eq. 7, x1^2/2r, lambda_r to third order) and the rig's exact
geometry agree to O(angle^2); measured: 0.2% (small oscillations), 0.05% (stick-slip
frequency and amplitude). Table 1's Q = 0.0605 N m turns the pendulum by 5.3 deg and the two
differ by 2-8% (reported in docs/findings_lab_stand.md, not tested as agreement).
"""
import numpy as np
import pytest

from models.drive_programs import Constant
from models.lab_stand import (
    BaseContact,
    Programs,
    lab_stand_options,
    machine_driven_chain_table1,
    solve_reference,
    static_state,
)
from models.parameters import ParameterError
from rig import signals as an
from rig.lab_stand import rig as rl

BELT = 0.0126  # m/s, Table 2's 7.2 deg/s on the chosen pulley
SIMPLIFIED, FULL = lab_stand_options(), lab_stand_options(model="full")


def _both(p, programs, duration, state0=None, options=SIMPLIFIED):
    run = rl.simulate(p, options, duration, programs=programs, state0=state0)
    t, s = solve_reference(p, options, duration, programs=programs, state0=state0)
    assert np.allclose(run.time_s, t)
    return run, s


def test_small_oscillations_match_reference():
    p = machine_driven_chain_table1().updated(mu0=0.0, Q=0.0)
    programs = Programs(Constant(BELT), Constant(0.0))
    s0 = static_state(p, SIMPLIFIED, programs)
    s0[0] += 0.5e-3  # block pulled 0.5 mm and released
    run, ref = _both(p, programs, 2.0, s0)
    for name, col, tol in (("block_x_m", 0, 0.01), ("pendulum_y1_m", 1, 0.02)):
        span = np.ptp(ref[:, col])
        assert span > 1e-4
        assert np.max(np.abs(run[name] - ref[:, col])) < tol * span, name


@pytest.mark.parametrize("omega_un, duration", [(0.0, 8.0), (1256.6, 4.0)])
def test_stick_slip_cycle_matches_reference(omega_un, duration):
    p = machine_driven_chain_table1().updated(Q=0.0, omega_un=omega_un)
    programs = Programs(Constant(BELT), Constant(omega_un))
    run, ref = _both(p, programs, duration)
    k = run.time_s > 1.5
    t = run.time_s[k]
    f_rig = an.dominant_frequency(t, run["block_x_m"][k], 0.5, 50)
    f_ref = an.dominant_frequency(t, ref[k, 0], 0.5, 50)
    a_rig = an.amplitude_range(t, run["block_x_m"][k], f_min=0.5, f_max=50).mean_cycle_amplitude
    a_ref = an.amplitude_range(t, ref[k, 0], f_min=0.5, f_max=50).mean_cycle_amplitude
    assert 2.5 < f_ref < 5.0 and a_ref > 0.5e-3          # it is a stick-slip cycle of mm size
    assert f_rig == pytest.approx(f_ref, rel=0.005)
    assert a_rig == pytest.approx(a_ref, rel=0.01)
    # the base's normal force: the rig's (from its block) against the reference ODE's (from its
    # y_b) through the one contact law; the mean carries the weight M g = 2.35 N and k3
    n_ref = BaseContact.of(p).normal_force(ref[:, 2], ref[:, 7])
    assert run["normal_force_N"][k].mean() == pytest.approx(n_ref[k].mean(), rel=0.002)
    assert 2.0 < n_ref[k].mean() < 3.5
    if omega_un:
        # the imbalance force reaches the normal force: +-m_u r_un w^2 around the static load
        assert np.ptp(run["normal_force_N"][k]) > 1.5 * 0.14 * 1.5e-6 * omega_un**2


def test_full_model_drive_feedback_matches_reference():
    p = machine_driven_chain_table1().updated(Q=0.0)
    programs = Programs(Constant(BELT), Constant(0.0))
    run, ref = _both(p, programs, 3.0, options=FULL)
    v_ref = p["r_bp"] * ref[:, 9]
    assert BELT - v_ref[run.time_s > 1].mean() > 0.1 * BELT          # the friction load slows the belt
    # pointwise over the first cycles; later the (sensitive) cycles drift in phase
    early = run.time_s < 1.5
    assert np.max(np.abs(run["belt_speed_m_s"] - v_ref)[early]) < 0.005 * BELT
    assert np.max(np.abs(run["block_x_m"] - ref[:, 0])[early]) < 0.005 * np.ptp(ref[:, 0])
    assert run["belt_speed_m_s"].mean() == pytest.approx(v_ref.mean(), rel=0.002)


def test_detached_pendulum_runs_block_alone():
    p = machine_driven_chain_table1().updated(m_a=0.0, k2=0.0, k3=0.0)
    run = rl.simulate(p, duration=0.5)
    assert "pendulum_y1_m" not in run.signals and "laser_arm_m" not in run.signals
    assert np.all(np.isfinite(run["block_x_m"]))


def test_step_must_divide_sensor_period():
    p = machine_driven_chain_table1().updated(h=2e-4)
    with pytest.raises(ParameterError, match="must divide the sample period"):
        rl.simulate(p, duration=0.1)


def test_full_model_step_must_resolve_the_drive():
    p = machine_driven_chain_table1().updated(J_m=1e-3)   # drive rate (d_m + b_m)/J_m = 5000 1/s
    assert rl.simulate(p, SIMPLIFIED, 0.05).params["h"] == 2.5e-4   # no drive dynamics: as it is
    run = rl.simulate(p, FULL, 0.05)                     # h left at its default: a finer one chosen
    assert run.params["h"] == 5e-4 / 3 and "'d_m'" in run.notes[0]
    assert run.params.parameter("h").source.startswith("h = 0.000166667 s chosen by the step check")
    with pytest.raises(ParameterError, match=r"too coarse: the drive motor .*'d_m'.*use h = 3.84615e-05 s"):
        rl.simulate(p.updated(J_m=2e-4, h=1.25e-4), FULL, 0.05)   # a step the user set: refused


def test_a_step_the_creep_branch_makes_unstable_is_refused():
    """alpha = 2000 (a sharper eq. 9) at the user's h = 0.125 ms: the creep branch's rate x h is 2.1."""
    p = machine_driven_chain_table1().updated(alpha=2000.0)
    with pytest.raises(ParameterError, match=r"creep branch of eq. \(9\).*'alpha'"):
        rl.simulate(p.updated(h=1.25e-4), duration=0.05)
    assert rl.simulate(p, duration=0.05).params["h"] <= 1.0 / 16670.0   # default h: a finer one


def test_no_step_resolves_an_absurd_part():
    with pytest.raises(ParameterError, match=r"no step down to 1e-06 s resolves the creep branch"):
        rl.simulate(machine_driven_chain_table1().updated(r_un=0.05, omega_un=2000.0), duration=0.05)


def test_a_run_that_leaves_its_physical_range_stops_and_says_when_and_where():
    from rig.engine import RunDiverged
    # 16 times Table 1's torque: the springs hold it within a quarter turn statically (so the
    # check before the run passes; Q = 5 N m is refused there), but the step swings it over
    p = machine_driven_chain_table1().updated(Q=1.0)
    with pytest.raises(RunDiverged, match=r"t = .* s: the pendulum angle is .* beyond its bound 1.57 rad .*"
                                          r"changed from the defaults: Q = 1 N m"):
        rl.simulate(p, duration=1.0)


def test_laser_errors_have_the_papers_size():
    run = rl.simulate(machine_driven_chain_table1(), lab_stand_options(noise="laser"), 1.0)
    err = run["laser_block_m"] - run["block_x_m"]
    # sec. 4: repeatability 0.8 um (noise), linearity 12 um (a bow over the range)
    assert 1e-6 < np.max(np.abs(err)) < 12e-6 + 5 * 0.8e-6
    noise = np.diff(err) / np.sqrt(2)  # the bow is smooth; differences leave the noise
    assert np.std(noise) == pytest.approx(0.8e-6, rel=0.1)
    exact = rl.simulate(machine_driven_chain_table1(), SIMPLIFIED, 1.0)
    np.testing.assert_array_equal(exact["laser_block_m"], exact["block_x_m"])


def test_any_function_of_time_drives_the_rotor():
    p = machine_driven_chain_table1().updated(omega_un=1256.6)
    spin_up = lambda t, xp: 1256.6 * xp.minimum(t / 0.5, 1.0)  # noqa: E731
    run = rl.simulate(p, duration=1.0, programs=Programs(Constant(BELT), spin_up))
    w = run["rotor_speed_rad_s"]
    assert w[0] == 0.0
    # the motors (slope d_un, inertia J_u: time constant 21 s) follow the ramp with a lag
    assert 0.0 < w[1000] < 1256.6 * 0.5 and np.all(np.diff(w) >= -1e-9)


def test_a_soft_spring_far_from_table1_runs_to_the_end():
    """k1 = 2 N/m with the pendulum detached and a belt ten times faster: the block is dragged
    past 0.5 m (where a constant bound once stopped it, blaming the base) and runs on; its
    bounds follow from the set-up (rig.lab_stand.rig.bounds)."""
    p = machine_driven_chain_table1().updated(m_a=0.0, k2=0.0, k3=0.0, k1=2.0, omega_p=72.0)
    run = rl.simulate(p, lab_stand_options(), 8.0)
    assert run.time_s[-1] == 8.0 and np.max(run["block_x_m"]) > 0.5
