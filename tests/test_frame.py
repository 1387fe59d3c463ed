"""The lab stand's frame: the rigid one gives the signals of the code before the frame existed; the
compliant one (bed, post, pendulum) follows Lagrange's equations, keeps Newton's third law, rests on
its mount, has its modes at Fig. 7's lines and is refused a step too coarse for it; the one-body
frame of the what-if passes the exciter to the pendulum laser (docs/lab_stand_frame.md)."""
import json
import math
from pathlib import Path

import numpy as np
import pytest

from models import lab_stand as ls
from models.lab_stand_friction import MATCHED
from models.parameters import ParameterError
from rig.lab_stand import rig as rl
from rig.lab_stand.cases import CASES
from rig.lab_stand.measures import measure
from rig.run import Run

DATA = Path(__file__).resolve().parent / "data" / "lab_stand_rigid_frame.json"
RIGID, COMPLIANT = ls.lab_stand_options(), ls.lab_stand_options(frame="compliant")
QUIET = {"mu0": 0.0, "omega_un": 0.0}     # no friction, no exciter: the stand at rest
ONE = ls.one_body_frame()                  # the frame of before the structure: one body on a 210 Hz mount


@pytest.mark.parametrize("name", sorted(json.loads(DATA.read_text())["cases"]))
def test_rigid_frame_gives_the_signals_of_the_code_before_the_frame(name):
    case = json.loads(DATA.read_text())["cases"][name]
    p = ls.machine_driven_chain_table1().updated(case["params"]) if case["params"] else ls.machine_driven_chain_table1()
    run = rl.simulate(p, ls.lab_stand_options(**case["options"], frame="rigid"), case["duration_s"])
    every = case["every"]
    np.testing.assert_array_equal(run.time_s[::every], case["time_s"])
    for signal in set(case) - {"params", "options", "duration_s", "every", "time_s"}:
        old = np.array(case[signal])
        assert np.max(np.abs(run[signal][::every] - old)) <= 1e-12 * max(np.ptp(old), 1e-300), signal


def _lagrange_reference(p, duration: float):
    """The compliant stand (simplified model, exciter on) written independently of the rig: the
    frame's own coordinates (x_f, y_f, phi) with their angle-dependent mass matrix
    [[m_f + m_a, 0, m_a b_x], [0, m_f + m_a, m_a b_y], [m_a b_x, m_a b_y, J]] (b = R'(phi) c0) and
    the centripetal term m_a phi'^2 R(phi) c0, solved at every evaluation (one body, no post); scipy's DOP853 at
    rtol 1e-12. Returns the samples at 2000 Hz of block x, y, pendulum y1 and frame x."""
    from scipy.integrate import solve_ivp

    from models.friction import mu_eq9
    geo, prog, options = rl.geometry(p), ls.default_programs(p, COMPLIANT), COMPLIANT
    st = dict(zip(ls.STATE, ls.static_state(p, options, prog)))
    M, g, m_a, m_f = p["m"] + p["m_s"], p["g"], p["m_a"], p["m_f"]
    O, s1, s2, c0 = (np.array(v) for v in (geo.pivot, geo.arm_T1, geo.arm_T2, geo.cg))
    b_l, a_l = np.array(geo.block_B), np.array(geo.block_A)

    def rot(f, rate=False):
        c, s = np.cos(f), np.sin(f)
        return np.array([[-s, -c], [c, -s]]) if rate else np.array([[c, -s], [s, c]])

    def spring(p0, p1, v0, v1, k, c, length):                 # Exudyn's SpringDamper: force on p1
        d = p1 - p0
        L = np.linalg.norm(d)
        return -(k * (L - length) + c * (d / L) @ (v1 - v0)) * d / L

    def rhs(t, s):
        b, uf, ph, th, vb, vf, php, w = s[0:2], s[2:4], s[4], s[5], s[6:8], s[8:10], s[10], s[11]
        n = max(-p["k_by"] * (b[1] - uf[1]) - p["c_by"] * (vb[1] - vf[1]), 0.0)
        f = mu_eq9(vb[0] - vf[0] - prog.belt(t, np), p["mu0"], p["alpha"], p["beta"], p["gamma"]) * n
        k1 = p["k1"] * (b[0] - uf[0])
        imb = p["m_u"] * p["r_un"] * w * w * np.array([np.cos(th), np.sin(th)])
        on_block = imb + np.array([-f - k1, n - M * g])
        on_frame = np.array([f + k1 - p["k_fx"] * uf[0] - p["c_fx"] * vf[0],
                             -n - p["k_fy"] * uf[1] - p["c_fy"] * vf[1] - (m_f + m_a) * g])
        t1, t2 = O + uf + rot(ph) @ s1, O + uf + rot(ph) @ s2
        f2 = spring(t1, b + b_l, vf + php * rot(ph, True) @ s1, vb, p["k2"], p["c1"], rl.L2)   # on B
        f3 = spring(b + a_l, t2, vb, vf + php * rot(ph, True) @ s2, p["k3"], p["c2"], p["r"])  # on T2
        on_block = on_block + f2 - f3
        q_phi = p["Q"] + (rot(ph, True) @ s1) @ -f2 + (rot(ph, True) @ s2) @ f3 - m_a * g * (rot(ph, True) @ c0)[1]
        bv = m_a * rot(ph, True) @ c0
        mass = np.array([[m_f + m_a, 0.0, bv[0]], [0.0, m_f + m_a, bv[1]], [bv[0], bv[1], ls.pendulum_inertia(p)]])
        acc = np.linalg.solve(mass, np.r_[on_frame - f2 + f3 + m_a * php ** 2 * rot(ph) @ c0, q_phi])
        return np.r_[s[6:], on_block / M, acc, p["d_un"] * (prog.rotor(t, np) - w) / p["J_u"]]

    y_f = ls.frame_rest_y(p)
    s0 = [st["x1"], st["y_b"] + y_f, 0.0, y_f, -st["y1"] / p["r"], 0.0, st["x1_t"], st["y_b_t"], 0.0, 0.0,
          -st["y1_t"] / p["r"], st["w_u"]]
    t = np.arange(0.0, duration + 1e-9, 5e-4)
    y = solve_ivp(rhs, (0.0, duration), s0, method="DOP853", rtol=1e-12, atol=1e-15, t_eval=t).y
    return {"block_x_m": y[0], "block_y_m": y[1], "pendulum_y1_m": -p["r"] * y[4], "frame_x_m": y[2]}


def test_frame_and_pendulum_follow_lagranges_equations_in_the_frames_coordinates():
    """The rig's formulation (frame and pendulum one rigid body, constant mass matrix) against an
    independent one (the frame's coordinates, the angle-dependent mass matrix): over 50 ms of case
    2 the difference falls as RK4's h^4 (measured: pendulum 9.8e-10, 6.2e-11, 4.0e-12 m at
    h = 0.25, 0.125, 0.0625 ms; the kinematic tree it replaced stayed 2.3e-9 m off at every h)."""
    p = CASES[2].parameters().updated(ONE)
    ref = _lagrange_reference(p, 0.05)
    errors = []
    for h in (1.25e-4, 6.25e-5):
        run = rl.simulate(p.updated(h=h), COMPLIANT, 0.05)
        errors.append({k: np.max(np.abs(run[k] - ref[k])) for k in ref})
    assert errors[1]["pendulum_y1_m"] < 1e-11 and errors[1]["block_x_m"] < 1e-11
    assert errors[0]["pendulum_y1_m"] > 8.0 * errors[1]["pendulum_y1_m"]          # fourth order: 16 x per halving
    assert errors[1]["block_y_m"] < 1e-11 and errors[1]["frame_x_m"] < 1e-11


def _pendulum_cg_vx(run, p):
    """x velocity of the pendulum's centre of gravity in the room (m/s), from the signals: the
    pivot's (the post's with a post, else the frame's) and the turn about it."""
    cx, cy = rl.geometry(p).cg
    phi, phi_t = -run["pendulum_y1_m"] / p["r"], -run["pendulum_y1_t_m_s"] / p["r"]
    pivot = run["post_vx_m_s"] if "post_vx_m_s" in run.signals else run["frame_vx_m_s"]
    return pivot + phi_t * (-np.sin(phi) * cx - np.cos(phi) * cy)


@pytest.mark.parametrize("frame", ["structure", "one body"])
def test_a_free_frame_keeps_the_momentum_along_the_belt(frame):
    """With no mount along the belt, friction, k1, the post's link and the hinge are inner forces
    of block, bed, post and pendulum: their momentum stays zero while the block sticks and slips
    (RK4 keeps linear invariants), which holds only if every reaction reaches the frame."""
    p = ls.machine_driven_chain_table1().updated(ONE if frame == "one body" else {}).updated(k_fx=0.0, c_fx=0.0)
    run = rl.simulate(p, COMPLIANT, 1.0)
    M = p["m"] + p["m_s"]
    block = M * run["block_vx_m_s"]
    post = p["m_post"] * run["post_vx_m_s"] if p["m_post"] > 0 else 0.0
    total = block + p["m_f"] * run["frame_vx_m_s"] + post + p["m_a"] * _pendulum_cg_vx(run, p)
    assert np.ptp(run["block_x_m"]) > 1e-3 and np.max(np.abs(run["frame_vx_m_s"])) > 1e-4   # it moves
    assert np.max(np.abs(total)) < 1e-9 * np.max(np.abs(block))


def test_the_frame_rests_on_its_mount_and_carries_the_stand():
    p = ls.machine_driven_chain_table1().updated(QUIET)
    run = rl.simulate(p, COMPLIANT, 0.5)
    y0 = -(p["m_f"] + p["m_post"] + p["m_a"] + p["m"] + p["m_s"]) * p["g"] / p["k_fy"]    # every weight on the mount
    assert np.ptp(run["post_y_m"]) < 1e-2 * abs(run["post_y_m"][0]) and run["post_y_m"][0] < y0   # the post on the bed
    assert run["frame_y_m"][0] == pytest.approx(y0, rel=1e-12)
    assert np.max(np.abs(run["frame_y_m"] - y0)) < 1e-3 * abs(y0)
    assert np.max(np.abs(run["frame_x_m"])) < 1e-3 * abs(y0)    # the rig's exact geometry settles a little
    assert run["normal_force_N"].mean() == pytest.approx(
        rl.simulate(p, RIGID, 0.5)["normal_force_N"].mean(), rel=1e-5)   # the same load on the base (2e-6: settling)


def test_the_lasers_read_the_room():
    """The arm laser reads the arm end T1 relative to the floor: the frame's motion plus the
    pendulum's turn about its (moving) pivot; the block laser the block's x in the room."""
    c = CASES[2]
    run = rl.simulate(c.parameters(), COMPLIANT, 0.5)
    geo = rl.geometry(c.parameters())
    phi = -run["pendulum_y1_m"] / c.parameters()["r"]
    tx, ty = geo.arm_T1
    turned = np.cos(phi) * tx - np.sin(phi) * ty - tx
    np.testing.assert_allclose(run["laser_arm_m"], run["post_x_m"] + turned, rtol=0, atol=1e-12)   # the pivot
    np.testing.assert_array_equal(run["laser_block_m"], run["block_x_m"])
    assert np.ptp(run["post_x_m"]) > 1e-8 and np.ptp(run["frame_x_m"]) > 1e-9   # the post and the bed do move


def test_a_heavy_stiff_mount_is_the_rigid_frame():
    heavy = CASES[2].parameters().updated(ls.one_body_frame(400.0, 0.05, 1e4))   # 10 t on a 400 Hz mount
    rigid, framed = rl.simulate(heavy, RIGID, 1.0), rl.simulate(heavy, COMPLIANT, 1.0)
    for name in ("block_x_m", "pendulum_y1_m", "normal_force_N"):
        assert np.max(np.abs(framed[name] - rigid[name])) < 1e-4 * np.ptp(rigid[name]), name


def test_a_user_adds_a_part_to_the_frame():
    """``parts``: the user's own items, here a steady 1 N push on the frame along the belt."""
    from exudyn.itemInterface import LoadCoordinate, MarkerNodeCoordinate

    def push(model):
        marker = model.mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=model.handles["frame"].node, coordinate=0))
        model.mbs.AddLoad(LoadCoordinate(markerNumber=marker, load=1.0))

    p = ls.machine_driven_chain_table1().updated(QUIET)
    run = rl.simulate(p, COMPLIANT, 0.5, parts=push)
    assert np.mean(run["frame_x_m"][run.time_s > 0.25]) == pytest.approx(1.0 / p["k_fx"], rel=0.05)


@pytest.fixture(scope="module")
def quick_cases():
    """Cases 1 and 2 in their quick form (3 s) on the one-body frame of the what-if, case 2 on the rigid one."""
    out = {}
    for key, number, frame in (("case1", 1, "compliant"), ("case2", 2, "compliant"), ("case2 rigid", 2, "rigid")):
        case = CASES[number]
        run = rl.simulate(case.parameters().updated(ONE), case.options().updated(frame=frame), 3.0)
        run.context = case.context()
        block = Run(run.rig, run.time_s, run.signals, run.params, run.options, run.stats,
                       context={**case.context(), "observed": "block"})
        out[key] = (measure(run), measure(block))
    return out


def test_a_frame_mode_near_the_exciter_passes_it_to_the_pendulum_laser(quick_cases):
    """The one-body frame of the what-if (a 210 Hz mount, docs/lab_stand_frame.md), quick form:
    case 2's pendulum laser (sec. 4's errors) shows the 200 Hz line at least 15 dB above its floor,
    case 1's (exciter off) less than 3 dB; the rigid frame isolates the pendulum (the line is
    lost in the laser's noise)."""
    case1, case2, rigid = (quick_cases[k][0] for k in ("case1", "case2", "case2 rigid"))
    assert case2["laser_line_200hz_above_floor_db"] >= 15.0
    assert case1["laser_line_200hz_above_floor_db"] < 3.0
    assert rigid["laser_line_200hz_above_floor_db"] < 3.0
    assert quick_cases["case2"][1]["laser_line_200hz_above_floor_db"] >= 15.0          # the block's laser too


def test_the_200_hz_motion_goes_through_the_frame(quick_cases):
    m, rigid = quick_cases["case2"][0], quick_cases["case2 rigid"][0]
    p = CASES[2].parameters().updated(ONE)
    M, w = p["m"] + p["m_s"], 2 * math.pi * m["rotor_frequency_hz"]
    free = 1e6 * p["m_u"] * p["r_un"] / M          # um: a free mass under the imbalance force alone
    # rigid frame: the block moves about as a free mass (the friction's 200 Hz share adds up to
    # mu_peak times the normal force's 200 Hz swing, k_by y_b); the soft springs isolate the arm
    swing = p["k_by"] * 1e-6 * rigid["block_y_synchronous_amplitude_um"]
    assert 0.5 * free < rigid["block_x_synchronous_amplitude_um"] < free + 1e6 * 0.6 * swing / (M * w**2)
    assert rigid["arm_x_synchronous_amplitude_um"] < 0.005 * rigid["block_x_synchronous_amplitude_um"]
    # compliant frame: the pivot moves with the frame, the arm follows it (and turns with it)
    assert m["arm_x_synchronous_amplitude_um"] > 100 * rigid["arm_x_synchronous_amplitude_um"]
    assert m["arm_x_synchronous_amplitude_um"] > 0.5 * m["frame_x_synchronous_amplitude_um"] > 0.0


def test_the_step_check_knows_the_frame():
    p = ls.machine_driven_chain_table1().updated(k_fx=1e10)        # a mount of 11 kHz on 2 kg
    rates = ls.stiff_rates(p, COMPLIANT)
    assert rates["k_fx"] == pytest.approx(math.sqrt(1e10 / p["m_f"])) and "k_fx" not in ls.stiff_rates(p, RIGID)
    assert rates["k_by"] > ls.stiff_rates(p, RIGID)["k_by"]       # the base between block and frame
    with pytest.raises(ParameterError, match=r"too coarse: the frame's mount along the belt .*'k_fx'.*use h ="):
        rl.simulate(p.updated(h=1.25e-4), COMPLIANT, 0.01)
    run = rl.simulate(p, COMPLIANT, 0.01)                          # default h: a finer one, said so
    assert run.params["h"] * rates["k_fx"] <= 1.0 and "'k_fx'" in run.notes[0]
    assert rl.simulate(p, RIGID, 0.01).params["h"] == 2.5e-4       # the rigid frame has no mount


def test_the_mode_sweep_finds_the_line_near_the_exciter(tmp_path):
    """frame-mode-sweep, quick form (mounts of 200 and 250 Hz, 1.5 s runs): the exciter's line
    stands out in the pendulum laser only with the exciter on; the mount's own parameters belong
    to the sweep, and a rigid frame has no mount to sweep."""
    from rig import experiments
    m = experiments.run("frame-mode-sweep", {}, out=tmp_path, quick=True, progress=None).summary["measured"]
    assert m["mode_hz"] == [200.0, 250.0]
    on, off = m["exciter_on"]["arm_laser_200hz_db"], m["exciter_off"]["arm_laser_200hz_db"]
    assert min(on) > max(off) + 8.0 and max(off) < 3.0
    with pytest.raises(ParameterError, match="unknown parameter 'k_fx'"):
        experiments.run("frame-mode-sweep", {"k_fx": "1e6"}, out=tmp_path, quick=True, progress=None)
    for name in ("frame-mode-sweep", "line-100hz"):
        with pytest.raises(ParameterError, match="option 'frame' must be 'compliant'"):
            experiments.run(name, {"frame": "rigid"}, out=tmp_path, quick=True, progress=None)


def test_the_structure_has_its_modes_at_the_lines_of_fig7():
    """The default structure (bed on the boards, post on the bed: rig calibrate to Fig. 7's lines)
    has modes within 10 % of 300, 600 and 850 Hz, each moving the post (the pivot) more than the
    belt base along the belt (what the block's laser would see), and the bed's sway along the
    belt above the band; a post on the bed adds its rates to the step check."""
    from models.lab_stand_frame import post_rates, structure_modes
    p = ls.machine_driven_chain_table1()
    modes = structure_modes(p)
    names = list(modes.coordinates)
    for line in (300.0, 600.0, 850.0):
        i = int(np.argmin(np.abs(modes.frequencies_hz - line)))
        shape = np.abs(modes.shapes[:, i])
        assert abs(modes.frequencies_hz[i] - line) < 0.1 * line
        assert max(shape[names.index("post_x")], shape[names.index("post_y")]) > 5 * shape[names.index("bed_x")]
    assert modes.frequencies_hz.max() > 1000.0
    assert set(post_rates(p)) == {"k_px", "k_py", "c_px", "c_py"} and "k_px" in ls.stiff_rates(p, COMPLIANT)
    assert post_rates(p.updated(m_post=0.0)) == {}


def test_the_stepper_jolts_once_per_electrical_cycle_with_its_impulse():
    """drive = stepper: one jolt per 80 micro-steps (1.005 mm of belt at the chosen gear), of
    impulse drive_jolt_Ns, its comb of lines at 12.5 Hz and multiples, flat within 2 dB to 850 Hz."""
    from models.lab_stand_frame import cycle_travel, stepper_jolt
    p = ls.machine_driven_chain_table1()
    v, dt = ls.belt_speed_from_pulley(p["omega_p"], p["r_bp"]), 1e-5
    t = np.arange(0.0, 2.0, dt)
    f = stepper_jolt(v * t, v, p)
    cycles = v * t[-1] / cycle_travel(p)
    assert cycle_travel(p) == pytest.approx(1.0053e-3, rel=1e-4)
    assert f.sum() * dt / cycles == pytest.approx(p["drive_jolt_Ns"], rel=1e-3)
    spec = np.abs(np.fft.rfft(f)) * 2 / len(f)
    freq = np.fft.rfftfreq(len(f), dt)
    line = {x: spec[np.argmin(np.abs(freq - x))] for x in (12.5, 850.0, 856.0)}
    assert 20 * np.log10(line[12.5] / line[850.0]) < 2.0 and line[856.0] < 1e-3 * line[850.0]


def test_the_structure_lines_measure_finds_a_line_and_not_the_noise():
    """measures.structure_lines: the laser's noise alone reads at most 1.5 dB above the band's
    floor; a 0.2 um line at 600 Hz in it is the strongest line, within a bin of 600 Hz (0.1 um: 4.3 dB)."""
    from rig.lab_stand.measures import structure_lines
    rng = np.random.default_rng(3)
    t = np.arange(0.0, 8.0, 1 / 2000)
    noise = rng.normal(0.0, rl.LASER_REPEATABILITY, t.size)
    quiet = structure_lines(t, noise, "laser")
    line = structure_lines(t, noise + 2e-7 * np.sin(2 * np.pi * 600.0 * t), "laser")
    assert quiet["laser_band_peak_db"] < 1.5 and max(quiet[f"laser_level_{f}hz_db"] for f in (300, 600, 850)) < 1.5
    strongest = max((line[f"laser_line_{k}_db"], line[f"laser_line_{k}_hz"]) for k in (1, 2, 3))
    assert strongest[0] > 6.0 and abs(strongest[1] - 600.0) <= 4.0 and line["laser_level_600hz_db"] > 6.0


def test_the_drive_rings_the_structure_at_the_lines_of_fig7():
    """The what-if drive = stepper, quick form (3 s of case 1): the noise-free arm's three
    strongest lines of 250-1000 Hz lie within 10 % of 300, 600 and 850 Hz."""
    case = CASES[1]
    run = rl.simulate(case.parameters(), case.options().updated(drive="stepper", noise="off"), 3.0)
    run.context = case.context()
    m = measure(run)
    lines = sorted(m[f"clean_line_{k}_hz"] for k in (1, 2, 3))
    for found, paper in zip(lines, (300.0, 600.0, 850.0)):
        assert abs(found - paper) < 0.1 * paper, (lines, m)


def test_a_law_with_bristles_runs_on_the_compliant_frame():
    """The contact of rig.lab_stand.interaction.contact_law on the frame's object: LuGre's z is
    the last coordinate of the stand's contact object and stays within its bound."""
    p = CASES[3].parameters()
    model = rl.build(p, COMPLIANT.updated(friction="lugre"))
    assert [order for _, order in model.handles["interaction"]][0][-1] == "bristles"
    run = rl.simulate(p, COMPLIANT.updated(friction="lugre"), 0.3)
    z = run["bristle_z_m"]
    assert np.all(np.isfinite(z)) and np.max(np.abs(z)) <= model.handles["contact"].law.z_bound() * (1 + 1e-9)
    # the bristles hold at most the static level Fs N (sigma1 adds 0.2 % at the slips' speed)
    assert np.max(np.abs(run["friction_force_N"])) <= 1.01 * MATCHED["Fs"] * np.max(run["normal_force_N"])


def test_the_structure_lines_say_why_below_their_sample_rate():
    p = CASES[1].parameters().updated(sample_rate=1000.0)
    run = rl.simulate(p, COMPLIANT, 1.0)
    run.context = CASES[1].context()
    m = measure(run)
    assert m["laser_level_300hz_db"] is None and "1000 Hz" in m["not_available"]["laser_level_300hz_db"]
    assert m["laser_line_200hz_above_floor_db"] is not None   # the exciter's lines need only 600 Hz


def test_the_pivot_in_polar_form_is_the_turned_arm():
    """HingedBody writes the pivot's motion with one cosine and one sine of psi + phi0 (cheaper on
    the symbolic engine); it is R(psi) a - a and R'(psi) a of the pivot's arm a, for any angle."""
    from models.lab_stand_frame import HingedBody, rotation, turned, turned_rate
    h = HingedBody(3.0, 0.4, (-0.021, -0.034), 2e-4)
    a = h.arm((0.0, 0.0))
    psi = np.linspace(-4.0, 4.0, 81)
    cs = rotation(psi)
    w, w_t, psi_t = (0.01 * psi, -0.02 * psi), (0.3 * psi, 0.1 * psi), 5.0 * np.cos(psi)
    turned_a, lever = turned(a, cs), turned_rate(a, cs)
    for got, want in zip(h.body(w, psi), (w[0] + turned_a[0] - a[0], w[1] + turned_a[1] - a[1])):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-16)
    for got, want in zip(h.lever(psi), lever):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-16)
    for got, want in zip(h.body_velocity(w_t, psi, psi_t), (w_t[0] + psi_t * lever[0], w_t[1] + psi_t * lever[1])):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-15)
