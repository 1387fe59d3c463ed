"""Numerical health across the rigs (issue 7): every stiff part sets the step (a step set too
coarse is refused naming the parameter, the default step is replaced and the run says so);
durations too short for a run or its measures are refused with the minimum; iterative
routines end; a lab-stand case runs past the 70.72 s where Exudyn used to write a sample a
step late; Ctrl-C during a solve exits 130 and writes nothing."""
import math
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from models import lab_stand as ls
from models import stern_bearing as sb
from models.kbm_averaging import kbm_amplitudes
from models.lugre import LuGre
from models.lugre_oscillator import Drive, Oscillator
from models.parameters import ParameterError
from rig import cli
from rig.engine import RK4_RATE_STEP
from rig.lab_stand import rig as rl
from rig.lugre import rig as lugre
from rig.simulate import checked_step
from rig.stern_bearing import rig as rig_sb

TABLE1 = ls.machine_driven_chain_table1()
RIGID, COMPLIANT = ls.lab_stand_options(frame="rigid"), ls.lab_stand_options(frame="compliant")


@pytest.mark.parametrize("options", [RIGID, COMPLIANT], ids=["rigid", "compliant"])
def test_a_stiff_base_is_refused_or_given_a_step_naming_k_by(options):
    """The issue's case: k_by = 1e9 N/m ran at 0.25 ms and put the block 59 m up."""
    stiff = TABLE1.updated(k_by=1e9)
    with pytest.raises(ParameterError, match=r"h = 0.000125 s is too coarse: the soft base .*'k_by'.*use h ="):
        rl.simulate(stiff.updated(h=1.25e-4), options, 0.5)           # a step the user set
    p, note = checked_step(rl, stiff, options)                        # the default step
    assert "'k_by'" in note and p["h"] < TABLE1["h"]
    assert max(ls.stiff_rates(p, options).values()) * p["h"] <= RK4_RATE_STEP
    assert (1.0 / p["sample_rate"] / p["h"]) == pytest.approx(round(1.0 / p["sample_rate"] / p["h"]))


def test_the_creep_branch_sets_the_step():
    """alpha = 2000 s/m: the rising branch of eq. (9) is a damper of 2e4 1/s, 5 x too fast for 0.25 ms."""
    steep = TABLE1.updated(alpha=2000.0)
    with pytest.raises(ParameterError, match=r"too coarse: the creep branch of eq. \(9\) .*'alpha'"):
        rl.simulate(steep.updated(h=5e-4), RIGID, 0.5)
    p, note = checked_step(rl, steep, RIGID)
    assert "'alpha'" in note and ls.stiff_rates(p, RIGID)["alpha"] * p["h"] <= RK4_RATE_STEP < \
        ls.stiff_rates(p, RIGID)["alpha"] * TABLE1["h"]


def test_a_chosen_step_runs_sound():
    """The default step replaced for k_by = 1e9: the block stays in the base (micrometres)."""
    run = rl.simulate(TABLE1.updated(k_by=1e9), RIGID, 0.05)
    assert run.notes and "'k_by'" in run.notes[0]
    assert np.max(np.abs(run["block_y_m"])) < 1e-4 and np.all(np.isfinite(run["normal_force_N"]))


def test_the_stern_bearing_names_the_spring_and_refuses_absurd_steps():
    p = rig_sb.parameters()
    with pytest.raises(ParameterError, match=r"h = 0.0005 s is too coarse: the springs .*the oblique spring k "
                                             r"dominates.*set by 'k'"):
        rig_sb.simulate(p.updated(k=1e9, h=5e-4), duration=1.0)        # a step the user set: refused
    run = rig_sb.simulate(p.updated(k=1e9), duration=0.05)            # the default step: replaced, and said
    assert "set by 'k'" in run.notes[0] and run.params["h"] < 1e-4
    with pytest.raises(ParameterError, match=r"no step down to 1e-05 s resolves the dampers"):
        rig_sb.simulate(p.updated(m=1e-6), duration=1.0)


NBR = LuGre(sigma0=1e5, sigma1=0.02, sigma2=0.0203, Fc=0.061, Fs=0.1799, vs=0.3316)
MASS, PULL = Oscillator.mass_spring(1.0, 2.0, 0.0), Drive("pull", Omega=0.1)


def test_lugre_rk44_step_checked_against_the_bristles():
    with pytest.raises(ParameterError, match=r"h = 0.001 s is too coarse: the bristles .*'sigma0'"):
        lugre.simulate_model(NBR, MASS, PULL, 0.01, solver="RK44", h=1e-3)
    run = lugre.simulate_model(NBR, MASS, PULL, 0.01, solver="RK44")      # default: chosen, said
    rates = lugre.model_rates(NBR, MASS, PULL, 0.1)
    assert run.notes and max(rates.values()) * run.context["solver_info"]["step_s"] <= RK4_RATE_STEP
    with pytest.raises(ParameterError, match=r"no step down to 1e-07 s resolves the bristles"):
        lugre.simulate_model(LuGre(1e10, 0.02, 0.0203, 0.061, 0.1799, 0.3316), MASS, PULL, 0.01, solver="RK44")


def test_lugre_bristle_bound_stops_a_run_that_left_physics():
    from rig.simulate import health_check
    ps = lugre.with_controls(lugre.model_parameters(NBR, MASS, PULL), 1000.0, 1e-4, 1e-7)
    model = lugre.build(ps, lugre.run_options(solver="RK44"), models=(NBR, MASS, PULL))
    check = health_check(lugre, model, 1.0)
    assert check(0.0) is None
    model.mbs.systemData.SetODE1Coordinates([0.0, 0.0, 1.0])    # z = 1 m against 10 Fs/sigma0 = 18 um
    assert "the bristle deflection z is 1 m, beyond its bound 1.8e-05 m (10 Fs / sigma0)" in check(0.0)


def test_durations_too_short_are_refused_with_the_minimum(capsys):
    assert cli.main(["run", "case4", "--duration", "0.1", "--out", "/nonexistent"]) == 2
    err = capsys.readouterr().err
    assert "--duration = 0.1 s is too short: at least 0.25 s" in err and "Traceback" not in err
    assert cli.main(["run", "shaft-run", "--duration", "0.5", "--out", "/nonexistent"]) == 2
    assert "--duration = 0.5 s is too short: at least 1 s" in capsys.readouterr().err
    with pytest.raises(ParameterError, match=r"duration = 1e-05 s is too short: at least 0.0005 s"):
        rl.simulate(TABLE1, RIGID, 1e-5)
    with pytest.raises(ParameterError, match=r"duration = 0.001 s is too short: at least 0.005 s"):
        rig_sb.simulate(rig_sb.parameters(), duration=1e-3)
    with pytest.raises(ParameterError, match=r"duration = 0.0005 s is too short: at least 0.001 s"):
        lugre.simulate_model(NBR, MASS, PULL, 5e-4)


def test_a_duration_between_sample_times_ends_on_the_last_sample():
    for duration in (0.0035, 0.00355):     # 3.5 periods; and not a whole number of steps either
        run = lugre.simulate_model(NBR, MASS, PULL, duration, dt_out=1e-3, h=1e-4)
        assert np.array_equal(run.time_s, np.arange(4) * 1e-3)


def test_iterative_routines_end():
    args = {**sb.paper_parameters(), "k_nl": 0.0}
    t0 = time.process_time()
    assert sb.critical_mu(args, tol=1e-300) == pytest.approx(1.0202, abs=1e-4)   # below float resolution
    assert time.process_time() - t0 < 5.0
    for bad in ({"tol": 0.0}, {"tol": math.nan}, {"mu_max": math.inf}, {"n_scan": 1}):
        with pytest.raises(ParameterError, match=f"parameter .{next(iter(bad))}. of critical_mu .*allowed range"):
            sb.critical_mu(args, **bad)
    for bad in ({"t_end": math.nan}, {"t_end": -1.0}, {"dx0": math.inf}):
        with pytest.raises(ParameterError, match=f"kbm_amplitudes: {next(iter(bad))} = "):
            kbm_amplitudes(sb.paper_parameters(), **bad)


def test_a_lab_stand_case_runs_past_the_sample_drift():
    """80 s at h = 0.25 ms and 2000 Hz, where main's first engine wrote a sample a step late
    at 70.72 s (rigid frame: ~5 s of CPU)."""
    run = rl.simulate(TABLE1, RIGID, 80.0)
    assert len(run.time_s) == 160_001 and np.array_equal(run.time_s, np.arange(160_001) * (1 / 2000))
    assert np.all(np.isfinite(run["block_x_m"])) and np.max(np.abs(run["block_y_m"])) < 1e-3


def test_ctrl_c_during_a_solve_exits_130_and_writes_nothing(tmp_path):
    # a pytest-xdist worker ignores SIGINT, and its children would inherit that: restore it
    proc = subprocess.Popen([sys.executable, "-m", "rig", "run", "case4", "--set", "frame=rigid", "--duration",
                             "120", "--out", str(tmp_path)], stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    seen = []
    for line in proc.stderr:              # the solve has started: its progress line is out
        seen.append(line)
        if "simulating 120 s" in line:
            time.sleep(2.0)
            proc.send_signal(signal.SIGINT)
            break
    err = "".join(seen) + proc.stderr.read()
    assert proc.wait(timeout=120) == 130, err
    assert "interrupted; nothing written" in err and "Traceback" not in err
    assert not (tmp_path / "case4").exists() or not any(p.name != ".cache" for p in (tmp_path / "case4").iterdir())
    assert not _helpers_of(proc.pid)      # its drawing helper (rig.drawer) ended with it


def _helpers_of(pid: int) -> list[str]:
    """The drawing helpers still running for the run of process ``pid`` (Linux's /proc)."""
    mark, found = f"--for={pid}".encode(), []
    for cmdline in Path("/proc").glob("[0-9]*/cmdline"):
        try:
            if mark in cmdline.read_bytes().split(b"\0"):
                found.append(cmdline.parent.name)
        except OSError:   # a process that ended meanwhile
            pass
    return found
