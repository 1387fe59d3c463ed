"""Every registered experiment runs in its quick form and writes a complete, self-describing
folder -- through its scenario script where it has one, as a user runs it, so that one run
checks both; the registry and the runner keep their promises (explicit list, runs kept,
checks before any work)."""
import json
import math
import re
import runpy
import subprocess
import sys
from pathlib import Path

import pytest
from test_lugre_rig import QUICK_CHECKS as lugre_checks
from test_lugre_rig import QUICK_DURATIONS as lugre_durations
from test_lugre_rig import QUICK_SETTINGS as lugre_settings
from test_stern_bearing_rig import QUICK_CHECKS as stern_checks

from models.parameters import ParameterError
from rig import cli, experiments

EXPERIMENTS = list(experiments.all_experiments())
# quick forms that are still sweeps: fewer points here (their own tests cover the rest); the
# LuGre studies as their checks need them (tests/test_lugre_rig.py: the sec. 5 studies without
# their table of readings, which tests/test_lugre_readings.py runs once)
SETTINGS = {"fig4-bifurcation": {"k1_count": 2}, **lugre_settings}
# shorter runs than the quick forms' own where a check here needs no more (--duration): the
# basin's quick form is checked here for its machinery only (tests/test_onset.py checks results)
DURATIONS = {**lugre_durations, "shaft-basin": 15.0}
SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
# the script that runs each experiment (``main("NAME", ...)``); the others run it directly
SCRIPT = {m.group(1): p for p in sorted(SCENARIOS.glob("*.py"))
          for m in [re.search(r'main\("([\w-]+)"', p.read_text())] if m}
# sweeps whose worker processes import the script: run as a subprocess, as a user runs it
SUBPROCESS = {"shaft-linear-vs-numerical"}
# a rig's own checks of an experiment's quick run (the run is made once, here)
QUICK_CHECKS = {**stern_checks, **lugre_checks}


def _leaves(x, path=""):
    if isinstance(x, dict):
        for k, v in x.items():
            yield from _leaves(v, f"{path}/{k}")
    elif isinstance(x, list):
        for i, v in enumerate(x):
            yield from _leaves(v, f"{path}/{i}")
    else:
        yield path, x


def _arguments(settings: dict, duration: float | None) -> list[str]:
    return ([a for k, v in settings.items() for a in ("--set", f"{k}={v}")]
            + ([] if duration is None else ["--duration", f"{duration:g}"]))


def _run_script(script: Path, settings: dict, out: Path, monkeypatch, capsys, duration: float | None = None):
    """The scenario as a user runs it: ``python SCRIPT --quick --out DIR [--set ...] [--duration S]``."""
    sets = _arguments(settings, duration)
    monkeypatch.syspath_prepend(str(SCENARIOS))
    monkeypatch.setattr(sys, "argv", [script.name, "--quick", "--out", str(out), *sets])
    runpy.run_path(str(script), run_name="__main__")
    printed = capsys.readouterr().out.strip().splitlines()
    assert len(printed) >= 2 and printed[-1].startswith(f"wrote {out}")  # its report, then where
    return printed


@pytest.mark.parametrize("name", EXPERIMENTS)
def test_quick_run_writes_a_complete_folder(name, tmp_path, monkeypatch, capsys):
    settings, duration = SETTINGS.get(name, {}), DURATIONS.get(name)
    if name in SUBPROCESS:
        sets = _arguments(settings, duration)
        done = subprocess.run([sys.executable, str(SCRIPT[name]), "--quick", "--out", str(tmp_path), *sets],
                              capture_output=True, text=True, timeout=600, check=False)
        assert done.returncode == 0, done.stderr[-2000:]
        printed = done.stdout.splitlines()
        out = experiments.Outcome((tmp_path / name / "latest").resolve(), {}, None)
    elif name in SCRIPT:
        printed = _run_script(SCRIPT[name], settings, tmp_path, monkeypatch, capsys, duration)
        out = experiments.Outcome((tmp_path / name / "latest").resolve(), {}, None)
    else:
        printed = []
        out = experiments.run(name, settings, duration=duration, out=tmp_path, quick=True, progress=None)
    files = {str(p.relative_to(out.folder)) for p in out.folder.rglob("*") if p.is_file()}
    assert "summary.json" in files and any(f.endswith(".rrd") for f in files) and any(f.endswith(".png") for f in files)
    assert (tmp_path / name / "latest").resolve() == out.folder.resolve()
    s = json.loads((out.folder / "summary.json").read_text())
    assert s["experiment"] == name and s["quick"] is True and s["title"].endswith("]")
    assert s["measured"], "no measured figures"
    numbers = [v for _, v in _leaves(s["measured"]) if isinstance(v, (int, float)) and not isinstance(v, bool)]
    assert numbers and all(math.isfinite(v) for v in numbers)
    sources = {p["name"]: p["source"] for p in s["parameters"]}
    assert all(sources.values()), "a parameter without a source"
    assert set(SETTINGS.get(name, {})) <= set(s["changed"])
    # only what the run changed is marked as set by the user (options are not parameters)
    assert {k for k, v in sources.items() if v == "set by user"} == set(s["changed"]) & set(sources)
    if name in QUICK_CHECKS:
        QUICK_CHECKS[name](out.folder, s, printed)


def test_every_scenario_script_runs_a_registered_experiment():
    scripts = {p.stem for p in SCENARIOS.glob("*.py") if not p.name.startswith("_")}
    tied = {p.stem for p in SCRIPT.values()}
    assert set(SCRIPT) <= set(EXPERIMENTS)
    # not experiments: the fit (test below), two tables for the docs (tested with their pages) and the
    # README's screenshots (default runs rendered in Rerun's headless viewer: needs a Vulkan driver),
    # and a friction law of one's own for --friction (tests/test_friction_user.py)
    assert scripts - tied == {"lugre_fit", "calibration_tables", "fig4_regimes", "readme_screenshots",
                              "eq9_stick_spring"}


def test_fit_scenario_runs(tmp_path, monkeypatch, capsys):
    printed = _run_script(SCENARIOS / "lugre_fit.py", {}, tmp_path, monkeypatch, capsys)
    assert printed[0].startswith("fitted:") and "stuck" in printed[1]
    fit = json.loads((tmp_path / "fit-nbr_points" / "fit.json").read_text())
    assert abs(fit["robust"]["params"]["Fs"] - 0.1799) < 0.01      # Table 1's NBR, from noisy points


def test_registry_is_an_explicit_list_without_duplicates():
    names = [e.name for group in experiments.by_rig().values() for e in group]
    assert len(names) == len(set(names)) == len(EXPERIMENTS) >= 24
    assert all(e.rig == g for g, group in experiments.by_rig().items() for e in group)


def test_runs_are_kept_and_latest_points_to_the_newest(tmp_path):
    a = experiments.run("lugre-stribeck-curves", out=tmp_path, quick=True, progress=None)
    b = experiments.run("lugre-stribeck-curves", {"v_max": 0.4}, out=tmp_path, quick=True, progress=None)
    assert a.folder != b.folder and a.folder.exists() and b.folder.name.endswith("-quick-v_max=0.4")
    assert (tmp_path / "lugre-stribeck-curves" / "latest").resolve() == b.folder.resolve()
    assert "v_max=0.4" in json.loads((b.folder / "summary.json").read_text())["title"]


def test_set_is_checked_against_every_selected_experiment_before_any_run(tmp_path, capsys):
    # k1 is a lab-stand parameter: with --all it must be refused before the first run starts
    assert cli.main(["run", "--all", "--quick", "--set", "k1=400", "--out", str(tmp_path)]) == 2
    assert "k1" in capsys.readouterr().err and not any(tmp_path.iterdir())


def test_duration_is_refused_where_an_experiment_has_none(tmp_path):
    with pytest.raises(ParameterError, match="not a time simulation"):
        experiments.run("shaft-stability-map", duration=5.0, out=tmp_path)
    assert not any(tmp_path.iterdir())


def test_a_switch_takes_only_its_named_choices(tmp_path, capsys):
    assert cli.main(["run", "lugre-run", "--set", "drive=2.5", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "drive" in err and "velocity, force, pull" in err


def test_show_prints_a_table_and_saves_a_file_that_run_loads(tmp_path, capsys):
    path = tmp_path / "c.toml"
    assert cli.main(["show", "case3", "--set", "k1=400", "--set", "model=full", "--save", str(path)]) == 0
    shown = capsys.readouterr().out
    assert "range" in shown and "description" in shown and "choices" in shown
    out = experiments.run("case3", params_file=path, duration=0.5, out=tmp_path / "runs", progress=None)
    s = out.summary
    assert s["changed"] == {"k1": 400.0, "model": "full"}
    assert {p["name"]: p["source"] for p in s["parameters"]}["k1"] == "set by user"


def test_list_marks_long_experiments_and_version(capsys):
    assert cli.main(["list"]) == 0
    lines = [line for line in capsys.readouterr().out.splitlines() if "(long:" in line]
    assert lines and all(experiments.get(line.split()[0]).long for line in lines)
    with pytest.raises(SystemExit) as e:
        cli.main(["--version"])
    assert e.value.code == 0 and "friction-rig" in capsys.readouterr().out
