"""The README's commands and snippets run as written, and its example output is what they print."""
import re
import shlex
from pathlib import Path

import pytest

from rig import cli

README = (Path(__file__).resolve().parents[1] / "README.md").read_text()


def _blocks(kind: str) -> list[str]:
    return re.findall(rf"```{kind}\n(.*?)```", README, re.S)


def _rig_commands() -> list[list[str]]:
    """Every `rig ...` command of the sh blocks and of the first of the two commands."""
    lines = [line.split("  #")[0].strip() for block in _blocks("sh") for line in block.splitlines()]
    first = re.search(r"&& \.venv/bin/(rig run [^\n]+)", README).group(1)
    return [shlex.split(line)[1:] for line in [first, *lines] if line.startswith("rig ")]


def test_the_readme_has_commands_and_snippets():
    assert len(_rig_commands()) >= 6 and len(_blocks("python")) >= 3 and _blocks("console")


def _file_block(name: str) -> str:
    """The python block that is (or writes) the file ``name``: its first line is ``# name: ...``."""
    return next(b for b in _blocks("python") if b.startswith(f"# {name}:"))


@pytest.mark.parametrize("args", _rig_commands(), ids=" ".join)
def test_command_runs(args, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    if args[:2] == ["run", "case4"] and "--params" in args:   # the file the tour's `show --save` wrote
        assert cli.main(["show", "case4", "--set", "k1=400", "--save", "my_stand.toml"]) == 0
    if any("mylaw.py" in a for a in args):                    # the law of one's own the README shows
        (tmp_path / "mylaw.py").write_text(_file_block("mylaw.py"))
    if "curve.csv" in args or "fit" in args:                  # the curve the README writes, and its fit
        exec(compile(_file_block("curve.csv"), "README curve.csv", "exec"), {})
        if "fit" in args and args[0] != "fit":
            assert cli.main(["fit", "curve.csv", "--out", "fit"]) == 0
    assert cli.main(args) == 0


@pytest.mark.parametrize("index", range(len(_blocks("python"))))
def test_snippet_runs(index, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    exec(compile(_blocks("python")[index], f"README python block {index}", "exec"), {})


def test_console_examples_print_what_the_readme_shows(capsys):
    for block in _blocks("console"):
        lines = block.strip().splitlines()
        for i, line in enumerate(lines):
            if line.startswith("$ rig "):
                expected = lines[i + 1]
                assert cli.main(shlex.split(line[2:])[1:]) == 2
                assert capsys.readouterr().err.strip() == expected
