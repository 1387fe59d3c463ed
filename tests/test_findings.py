"""``rig report``: the findings pages' generated numbers agree with the code (the quick form, as
CI runs it), a stale number fails the check, and the regions are what the pages say."""
import shutil

import pytest

from models.parameters import ParameterError
from rig import cli, findings
from rig.findings import core


@pytest.fixture(scope="module")
def memo():
    """The quick runs of every page, made once for the module (about 20 s of CPU)."""
    return {}


def _copy(root, page):
    for rel in (page.path, page.quick_path):
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(core.ROOT / rel, root / rel)


def test_the_quick_report_agrees_with_the_code(memo, tmp_path, capsys):
    # what CI runs: `rig report --quick --check` (through main, the command's function)
    assert findings.main(None, True, True, str(tmp_path), None, memo=memo) == 0, capsys.readouterr().err
    assert "agree with the code" in capsys.readouterr().out


def test_a_stale_number_fails_the_check(memo, tmp_path, capsys):
    page = findings.PAGES["lab_stand"]
    _copy(tmp_path, page)
    quick = tmp_path / page.quick_path
    text = quick.read_text()
    spec = "c3.block_dominant_hz :.2f"
    value = core.regions(text)[[s for s, _ in core.regions(text)].index(spec)][1]
    stale = f"{float(value) + 0.05:.2f}"    # five units of the last digit shown
    quick.write_text(text.replace(f"<!-- report: {spec} -->{value}<", f"<!-- report: {spec} -->{stale}<"))
    assert findings.main(["lab_stand"], True, True, str(tmp_path), None, root=tmp_path, memo=memo) == 1
    err = capsys.readouterr().err
    assert spec in err and stale in err and value in err
    # writing regenerates it, and then the check passes
    assert findings.main(["lab_stand"], True, False, str(tmp_path), None, root=tmp_path, memo=memo) == 0
    assert quick.read_text() == text
    assert findings.main(["lab_stand"], True, True, str(tmp_path), None, root=tmp_path, memo=memo) == 0


def test_a_changed_table_row_fails_and_a_rounding_does_not():
    old = "\n| a | 3.142 | 2.30 / 1e-05 |\n"
    assert core._numbers_close(old, "\n| a | 3.143 | 2.29 / 1.1e-05 |\n")       # one unit of the last digit
    assert not core._numbers_close(old, "\n| a | 3.145 | 2.30 / 1e-05 |\n")
    assert not core._numbers_close(old, "\n| a | 3.142 | 2.30 / 1e-04 |\n")
    assert not core._numbers_close(old, "\n| b | 3.142 | 2.30 / 1e-05 |\n")      # the text, too
    stored = f"<!-- report: t -->{old}<!-- /report --> <!-- report: stamp -->commit a<!-- /report -->"
    fresh = stored.replace("3.142", "3.2").replace("commit a", "commit b")
    (line,) = core.differences(stored, fresh)
    assert "region 't'" in line and "3.142" in line and "3.2" in line          # the stamp is not compared


def test_regions_render_tables_expressions_and_refuse_what_they_cannot():
    page = core.Page("p", "docs/p.md", (), {"t": lambda r: f"| x |\n| --- |\n| {r['s']['f']:.1f} |"},
                     {"twice": lambda v: 2 * v})
    res = core.Results(s={"f": 1.25, "sub": {"g": 3.0}, "parameters": {"k": 4.0}})
    text = ("<!-- report: t -->old<!-- /report --> and <!-- report: twice(s.sub.g) + s.parameters.k :.1f -->"
            "9<!-- /report -->")
    filled = core.fill(text, page, res, "")
    assert filled == ("<!-- report: t -->\n| x |\n| --- |\n| 1.2 |\n<!-- /report --> and "
                      "<!-- report: twice(s.sub.g) + s.parameters.k :.1f -->10.0<!-- /report -->")
    with pytest.raises(ValueError, match="region 's.missing'.*no figure 'missing'"):
        core.fill("<!-- report: s.missing -->1<!-- /report -->", page, res, "")
    with pytest.raises(ValueError, match=r"region .__import__\('os'\).*not defined"):
        core.fill("<!-- report: __import__('os') -->1<!-- /report -->", page, res, "")
    with pytest.raises(core.PageError, match="region 's.f :.2q'.*Unknown format code"):
        core.fill("<!-- report: s.f :.2q -->1<!-- /report -->", page, res, "")
    assert core.unplaced_tables("no regions", page) == ["t"]


def test_runs_are_reused_only_by_the_same_code_and_settings():
    s = core.Study("a", "case3", {"k1": 400.0})
    key = core.run_key(s, False, "code1")
    assert key == core.run_key(core.Study("b", "case3", {"k1": 400.0}), False, "code1")
    assert len({key, core.run_key(s, False, "code2"), core.run_key(s, True, "code1"),
                core.run_key(core.Study("a", "case3", {"k1": 401.0}), False, "code1"),
                core.run_key(core.Study("a", "case3", {"k1": 400.0}, duration=5.0), False, "code1")}) == 5


def test_an_unknown_page_is_refused(capsys):
    assert cli.main(["report", "--only", "lab-stand", "--check"]) == 2
    assert "lab_stand" in capsys.readouterr().err
    with pytest.raises(ParameterError, match="unknown findings page"):
        findings.select(["nope"])


@pytest.mark.parametrize("name", list(findings.PAGES))
def test_every_region_names_only_studies_and_functions_the_page_has(name):
    # the pages checked at full resolution only (their studies take ~30 min) are checked here
    # for what CI can see without running them: each table placed, each expression parsable and
    # naming a study, a function of the page or an allowed builtin
    page = findings.PAGES[name]
    text = (core.ROOT / page.path).read_text()
    assert core.regions(text), f"{page.path} has no generated region"
    assert core.unplaced_tables(text, page) == []
    assert core.unknown_names(text, page) == []


def test_an_unknown_name_in_a_region_is_found():
    page = core.Page("p", "docs/p.md", (core.Study("s", "case3"),), {}, {"twice": lambda v: v})
    text = ("<!-- report: twice(s.a) + ss.b :.1f -->1<!-- /report --> <!-- report: [p.x for p in s.l] -->"
            "<!-- /report --> <!-- report: s.a + -->2<!-- /report -->")
    found = core.unknown_names(text, page)
    assert found[0] == "twice(s.a) + ss.b :.1f: ss" and len(found) == 2 and found[1].startswith("s.a +")


def test_the_bifurcation_page_reads_classes_and_bifurcations():
    from rig.findings import bifurcation as b
    classes = ["period 1", "chaotic", "chaotic", "period 3", "chaotic", "transient"]
    full = {"k1_n_m": [84.0, 84.1, 84.2, 84.3, 84.4, 84.5], "class": classes, "paper_chaos_end_n_m": 84.55,
            "exponent_1_s": [-0.3, 0.12, 0.2, -0.1, 0.08, 0.05], "count_by_class": {"period 1": 1, "chaotic": 3},
            "chaotic_bands_n_m": [[84.1, 84.2], [84.4, 84.4]], "mean_belt_m_s": [0.010, 0.0098, 0.0097, 0.0099, 0.01,
                                                                                0.0101],
            "chaos_ends": [{"k1_chaotic": 84.2, "k1_next": 84.3, "class_next": "period 3"},
                           {"k1_chaotic": 84.4, "k1_next": 84.5, "class_next": "transient"}]}
    study = {"models": {"full": full}, "setup": {"belt_speed_m_s": 0.0125}}
    assert b.bands(study, "full", 1) == "84.10-84.20 and 1 narrower"
    assert b.chaos_end_near(study, "full", 84.55) == "84.400 (then transient at 84.500; 1 of 2 ends)"
    assert b.chaotic_exponent(study, "full") == "0.120 (0.080-0.200)"
    assert b.belt(study, "full") == "9.70-10.10 mm/s (19-22 % below the programmed 12.500 mm/s)"
    pd = {"kind": "period doubling", "period": 1, "k1_n_m": 86.0727, "located": True}
    orbits = {"models": {"simplified": {"bifurcations": [pd, {**pd, "period": 2, "k1_n_m": 84.9422},
                                                         {**pd, "kind": "fold", "located": False}]}}}
    half = {"models": {"simplified": {"bifurcations": [{**pd, "k1_n_m": 86.0731}]}}}
    assert b.doublings(orbits, "simplified") == "86.0727 (1 -> 2), 84.9422 (2 -> 4)"
    assert b.shift(orbits, half, "simplified", "period doubling", 1) == "86.0727 -> 86.0731 (+4.0e-04)"
    assert b.shift(orbits, half, "simplified", "period doubling", 2) == "84.9422 -> none"
    assert b.max_shift(orbits, half, "simplified") == pytest.approx(4e-4)
    assert b.located_all(orbits) == "1 of 3 not located (nearest branch point given)"


def test_a_page_figure_is_copied_from_its_run_and_a_missing_one_is_named(tmp_path):
    study = core.Study("s", "case3")
    page = core.Page("p", "docs/p.md", (study,), {}, figures={"docs/fig.png": ("s", "figure.png")})
    out, root = tmp_path / "runs", tmp_path / "repo"
    with pytest.raises(core.PageError, match="figure docs/fig.png: the run of 's' has no figure.png"):
        core.copy_figures(page, out, root)
    src = core.run_folder(study, out, core.code_fingerprint()) / "figure.png"
    src.parent.mkdir(parents=True)
    src.write_bytes(b"png bytes")
    assert core.copy_figures(page, out, root) == ["docs/fig.png"]
    assert (root / "docs/fig.png").read_bytes() == b"png bytes"
    assert core.copy_figures(page, out, root) == []        # the same bytes: nothing written
