"""Results a user reads at once (issue 23): the measures of an experiment, the table a run ends
with, the table of kept runs, comparisons of any two kept folders of one kind, the refusal of a
parameter file of another experiment, and figures whose axes say their units."""
import json

import numpy as np
import pytest

from models.parameters import ParameterError
from rig import cli, experiments, rigs
from rig.figures import axes_without_units
from rig.readout import check_measures, measure_list, unit_of


@pytest.fixture
def belt_block(monkeypatch, tmp_path):
    """The fourth rig of tests/rigs (no measure list, no views): every fallback."""
    monkeypatch.setenv(rigs.PLUGINS_VARIABLE, "tests.rigs.belt_block")
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))   # Rerun's analytics file
    monkeypatch.delenv("DISPLAY", raising=False)


def _drawn(fig):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    FigureCanvasAgg(fig).draw()
    return fig


# --- the measures --------------------------------------------------------------------------------

def test_every_built_in_experiment_lists_its_measures_with_units_and_a_few_shown():
    for exp in experiments.all_experiments().values():
        measures = measure_list(exp)
        assert measures, f"{exp.name} lists no measures"
        names = [m.name for m in measures]
        assert len(set(names)) == len(names), exp.name
        assert any(m.shown for m in measures) and all(m.meaning for m in measures), exp.name
    case = {m.name: m for m in measure_list(experiments.get("case4"))}
    assert case["block_dominant_hz"].unit == "Hz" and "4 Hz" in case["block_dominant_hz"].paper
    assert unit_of("block_mean_cycle_amplitude_mm") == "mm" and unit_of("v_m_s") == "m/s"


def test_show_measures_lists_them_and_a_rig_without_a_list_says_so(belt_block, capsys):
    assert cli.main(["show", "case4", "--measures"]) == 0
    out = capsys.readouterr().out
    assert "block_dominant_hz" in out and "Hz" in out and "near 4 Hz" in out
    assert cli.main(["show", "belt-block-run", "--measures"]) == 0
    assert "lists no measures" in capsys.readouterr().out


def test_an_unknown_measure_is_refused_before_anything_runs(tmp_path, capsys):
    args = ["sweep", "case4", "--param", "k1=360:380:10", "--measure", "block_dominat_hz", "--workers", "1",
            "--out", str(tmp_path)]
    assert cli.main(args) == 2
    err = capsys.readouterr().err.strip()
    assert "unknown measure 'block_dominat_hz'" in err and "Did you mean block_dominant_hz" in err
    assert len(err.splitlines()) == 1 and not any(tmp_path.iterdir())   # nothing ran, nothing written
    check_measures(["block_dominant_hz", "measured.stick_fraction", "solve.wall_s"], experiments.get("case4"))
    check_measures(["models.full.chaos_k1_max_n_m"], experiments.get("fig4-bifurcation"))


# --- a run's table, several runs' lines --------------------------------------------------------

def test_a_run_ends_with_its_figures_beside_the_papers_and_its_folder(tmp_path, capsys):
    assert cli.main(["run", "case3", "--duration", "0.5", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    rows = {line.split()[0]: line for line in out.splitlines() if line.strip()}
    assert "Hz" in rows["block_dominant_hz"] and "near 4 Hz" in rows["block_dominant_hz"]
    assert "mm" in rows["block_mean_cycle_amplitude_mm"] and "1.223 mm" in rows["block_mean_cycle_amplitude_mm"]
    summary = json.loads(next((tmp_path / "case3").glob("2*/summary.json")).read_text())
    assert f"{summary['measured']['block_dominant_hz']:.4g}" in rows["block_dominant_hz"]
    assert out.strip().splitlines()[-1].startswith(f"wrote {tmp_path}/case3/")
    assert len(summary["code"]) == 12


def test_several_experiments_print_a_line_each_and_a_total(belt_block, tmp_path, capsys):
    assert cli.main(["run", "belt-block-run", "lugre-stribeck-curves", "--quick", "--out", str(tmp_path)]) == 0
    out, err = capsys.readouterr()
    lines = out.strip().splitlines()
    assert lines[0].startswith("[1/2] belt-block-run") and lines[1].startswith("[2/2] lugre-stribeck-curves")
    assert "x_ptp_m = " in lines[0] and "materials.NBR.mu_at_0plus" in lines[1]
    assert lines[2].startswith("2 experiments in") and "distinct notes" in lines[2] and len(lines) == 3
    assert "note:" not in err and "Units:" not in err   # the notes are behind --verbose


# --- the table of kept runs --------------------------------------------------------------------

def test_the_table_of_three_kept_runs(belt_block, tmp_path, capsys):
    runs = tmp_path / "runs"
    for mu in (0.2, 0.4, 0.5):
        assert cli.main(["run", "belt-block-run", "--duration", "1", "--set", f"mu={mu}", "--out", str(runs)]) == 0
    capsys.readouterr()
    import rig
    df = rig.runs("belt-block-run", out=runs)
    assert list(df["mu"]) == [0.5, 0.4, 0.2]                       # newest first
    assert list(df["changed"]) == ["mu=0.5", "mu=0.4", "mu=0.2"] and (df["kind"] == "run").all()
    assert (df["x_ptp_m"] > 0).all() and df["code"].str.len().eq(12).all() and (df["wall_s"] > 0).all()
    assert list(rig.runs(out=runs, where=["mu>0.25", "x_ptp_m>0"])["mu"]) == [0.5, 0.4]

    assert cli.main(["runs", "belt-block-run", "--out", str(runs), "--where", "mu>=0.4", "--columns",
                     "mu,x_ptp_m", "--csv", str(tmp_path / "t.csv")]) == 0
    out = capsys.readouterr().out
    header = out.splitlines()[0].split()
    assert header[:2] == ["time", "changed"] and "x_ptp_m" in header and "code" in header
    assert "2 runs under" in out and "mu=0.2" not in out
    import pandas as pd
    assert len(pd.read_csv(tmp_path / "t.csv")) == 2
    assert cli.main(["runs", "--out", str(runs), "--where", "mux>1"]) == 2
    assert "did you mean mu" in capsys.readouterr().err

    from rig.run import Run
    run = Run.load(df["folder"][0])
    frame = run.to_pandas()
    assert list(frame.columns[:2]) == ["time_s", "x_m"] and np.array_equal(run["time_s"], frame["time_s"])
    assert frame.attrs["parameters"]["mu"] == 0.5


# --- comparisons of any kept folders of one kind -------------------------------------------------

def test_compare_two_studies_two_sweeps_and_refuse_a_sweep_against_a_run(belt_block, tmp_path, capsys):
    runs = tmp_path / "runs"
    assert cli.main(["run", "lugre-stribeck-curves", "--out", str(runs)]) == 0
    assert cli.main(["run", "lugre-stribeck-curves", "--set", "sigma0=2e5", "--out", str(runs)]) == 0
    first, second = sorted(p for p in (runs / "lugre-stribeck-curves").iterdir() if not p.is_symlink())
    capsys.readouterr()
    assert cli.main(["compare", str(first), str(second), "--out", str(tmp_path / "c1")]) == 0
    out = capsys.readouterr().out
    row = next(line for line in out.splitlines() if line.strip().startswith("materials.NBR.mu_at_0plus"))
    assert [float(x) for x in row.split()[-4:]] == pytest.approx([0.1799, 0.1799, 0.0, 1.0], abs=1e-4)
    import pandas as pd
    table = pd.read_csv(tmp_path / "c1" / "table.csv").set_index("measure")
    g0 = table.loc["materials.NBR.g0_um"]   # g(0) = Fs / sigma0: half with sigma0 doubled
    assert g0["unit"] == "µm" and float(g0["2"]) == pytest.approx(float(g0["1"]) / 2)
    assert g0["2 / 1"] == pytest.approx(0.5) and g0["2 - 1"] == pytest.approx(-float(g0["1"]) / 2)
    assert {p.name for p in (tmp_path / "c1").iterdir()} == {"table.csv", "summary.json"}

    for k in ("50:150:50", "60:160:50"):
        assert cli.main(["sweep", "belt-block-run", "--param", f"k={k}", "--duration", "1", "--measure", "x_ptp_m",
                         "--workers", "1", "--out", str(tmp_path)]) == 0
    sweeps = sorted(p for p in (tmp_path / "sweep-belt-block-run").iterdir() if not p.is_symlink()
                    and not p.name.startswith("."))
    capsys.readouterr()
    assert cli.main(["compare", *map(str, sweeps), "--out", str(tmp_path / "c2")]) == 0
    out = capsys.readouterr().out
    assert "x_ptp_m [1]" in out and "x_ptp_m: 2 / 1" in out
    assert (tmp_path / "c2" / "overlay.png").stat().st_size > 0

    assert cli.main(["compare", str(sweeps[0]), str(first), "--out", str(tmp_path / "c3")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "is a sweep (of belt-block-run)" in err and "is a study" in err
    assert not (tmp_path / "c3").exists()


# --- a parameter file of another experiment ------------------------------------------------------

def test_a_parameter_file_of_another_experiment_is_refused_unless_forced(tmp_path, capsys):
    c3 = tmp_path / "c3.toml"
    assert cli.main(["show", "case3", "--save", str(c3)]) == 0
    assert cli.main(["run", "case2", "--params", str(c3), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "written for case3" in err and "forcing off (case2: on)" in err
    assert "--force" in err and not (tmp_path / "case2").exists()
    forced = experiments.get("case2").setup({}, c3, 1.0, force=True)
    assert forced.params["omega_un"] == 0.0 and "forced" in forced.forced
    assert cli.main(["show", "case2", "--params", str(c3), "--force"]) == 0
    assert "[--params " in capsys.readouterr().out.splitlines()[0]

    hand = tmp_path / "hand.toml"   # no experiment named, but the belt swept: case 1 has it constant
    hand.write_text('[options]\nbelt = "sweep"\n')
    with pytest.raises(ParameterError, match="sets belt sweep \\(case1: constant\\)"):
        experiments.get("case1").setup({}, hand)
    assert experiments.get("case5").setup({}, hand).forced == ""   # case 5 sweeps the belt


def test_the_title_of_a_forced_run_says_so(tmp_path):
    from rig.experiments import run
    c3 = tmp_path / "c3.toml"
    assert cli.main(["show", "case3", "--save", str(c3)]) == 0
    outcome = run("case2", params_file=c3, duration=0.3, out=tmp_path, progress=None, force=True)
    assert "forced: forcing off" in outcome.summary["title"] and outcome.summary["forced"]


# --- figures: every axis says its unit ----------------------------------------------------------

def test_every_axis_of_the_figures_carries_its_unit(belt_block, tmp_path):
    from rig import sweep_outputs
    from rig.calibration import Free, evaluations_figure
    from rig.run import Run

    assert cli.main(["run", "case8", "--duration", "2.5", "--out", str(tmp_path)]) == 0   # sweep: belt on an axis
    case = Run.load(next((tmp_path / "case8").glob("2*")))
    fig = _drawn(case.plot())
    assert axes_without_units(fig) == []
    labels = {ax.get_ylabel() for ax in fig.axes} | {ax.get_xlabel() for ax in fig.axes}
    assert {"frequency [Hz]", "time [s]", "belt speed [mm/s]", "magnitude [dB re 1 mm]"} <= labels
    assert sum("spectrogram level [dB re 1 mm]" == ax.get_ylabel() for ax in fig.axes) == 2   # each colour bar
    texts = [t.get_text() for ax in fig.axes for t in ax.texts]
    assert any(t.startswith("stick-slip (measured)") for t in texts) and any("block sticks" in t for t in texts)

    plan = {"exp": experiments.get("case4"), "axes": {"k1": [360.0, 380.0], "mu0": [0.4, 0.45]},
            "points": [{}] * 4, "spec": {"duration": 2.0, "settings": {}}}
    table = [{"k1": k, "mu0": m, "block_dominant_hz": 3.0 + k / 1e3 + m} for k in (360.0, 380.0) for m in (0.4, 0.45)]
    for axes in (plan["axes"], {"k1": [360.0, 380.0]}):
        p = {**plan, "axes": axes}
        fig = _drawn(sweep_outputs.figure(p, table[:: 1 if len(axes) == 2 else 2], ["measured.block_dominant_hz"],
                                          False))
        assert axes_without_units(fig) == [] and "2 s each" in fig.get_suptitle()
    assert "block_dominant_hz [Hz]" in {ax.get_ylabel() for ax in fig.axes}

    free = [Free("k1", "N/m", 300.0, 800.0)]
    rows = [{"evaluation": i, "k1": 300.0 + 50 * i, "block_dominant_hz": 3.0 + 0.1 * i, "cost": abs(4 - i)}
            for i in range(6)]
    assert axes_without_units(_drawn(evaluations_figure(rows, free, {"block_dominant_hz": 3.4},
                                                        {"block_dominant_hz": "Hz"}))) == []

    assert cli.main(["run", "belt-block-run", "--duration", "1", "--out", str(tmp_path)]) == 0
    plain = Run.load(next((tmp_path / "belt-block-run").glob("2*")))
    assert axes_without_units(_drawn(plain.plot())) == []          # a rig without views: units from the names


def test_the_checker_finds_an_axis_without_a_unit():
    from matplotlib.figure import Figure
    fig = Figure()
    ax = fig.subplots()
    ax.plot([0, 1], [2, 3])
    ax.set_xlabel("time [s]")
    ax.set_ylabel("k1")
    assert axes_without_units(_drawn(fig)) == ["k1: y axis 'k1' shows numbers without a unit"]


# --- no traceback on Ctrl-C ------------------------------------------------------------------------

def test_a_ctrl_c_while_the_workers_stop_prints_no_traceback(monkeypatch, capsys):
    from rig import sweep

    def interrupted():
        raise KeyboardInterrupt
    monkeypatch.setattr(sweep, "close_local_cluster", interrupted)
    sweep._close_at_exit()                                   # at exit: swallowed, no traceback
    with pytest.raises(SystemExit) as stop:                 # at the command's end: exit 130, one line
        cli._stop_workers()
    assert stop.value.code == 130 and "interrupted" in capsys.readouterr().err


def test_units_read_from_names_are_those_of_the_summaries():
    assert [unit_of(n) for n in ("stick_slip_frequency_Hz", "torque_ptp_Nm", "passivity_margin_Ns_per_m",
                                 "rates_N_per_s", "points_per_s", "frequency_difference_pct")] == \
        ["Hz", "N m", "N s/m", "N/s", "1/s", "%"]
