"""``rig report``: rerun the studies behind the findings pages and rewrite their numbers.

``rig report`` runs every page's studies at full resolution and rewrites the generated regions
of ``docs/findings_*.md`` (see :mod:`rig.findings.core`); ``--quick`` runs their quick forms
and writes the regions to ``docs/findings/quick/``; ``--check`` writes nothing and fails
(exit 1) when a stored number is not what the code gives. docs/findings_README.md says more.
"""
from __future__ import annotations

import sys
from pathlib import Path

from models.parameters import ParameterError
from rig.findings import bifurcation, core, lab_stand, lugre, stern_bearing
from rig.findings.core import ROOT, Page, Results

#: Every page that ``rig report`` writes, by name (``--only NAME``).
PAGES: dict[str, Page] = {p.name: p for p in (lab_stand.PAGE, stern_bearing.PAGE, lugre.PAGE,
                                                bifurcation.PAGE)}


def select(only: list[str] | None) -> list[Page]:
    """The pages named by ``--only`` (all when None); an unknown name is refused with the choices."""
    if not only:
        return list(PAGES.values())
    unknown = [n for n in only if n not in PAGES]
    if unknown:
        raise ParameterError(f"unknown findings page {unknown[0]!r}: one of {', '.join(PAGES)}")
    return [PAGES[n] for n in only]


def figures(summary: dict) -> dict:
    """What a page reads of a run's summary: its measured figures, its duration (s) and its
    parameters (name -> value)."""
    return {"duration_s": summary.get("duration_s"), **summary["measured"],
            "parameters": {p["name"]: p["value"] for p in summary["parameters"]}}


def results(page: Page, quick: bool, out: Path, progress=None, memo: dict | None = None) -> Results:
    """Every study of ``page`` run (or reused), as :class:`Results` (see :func:`figures`).
    ``memo``: summaries already made in this process, by run key (a study two pages share,
    or two studies that are the same run, runs once)."""
    fingerprint = core.code_fingerprint()
    memo = {} if memo is None else memo
    res = Results()
    for i, study in enumerate(page.studies):
        if progress:
            progress(i / max(len(page.studies), 1), f"{page.name}: {study.key} ({study.experiment})")
        key = core.run_key(study, quick, fingerprint)
        if key not in memo:
            memo[key] = core.run_study(study, quick, out, fingerprint, progress)
        res[study.key] = figures(memo[key])
    if progress:
        progress(1.0, f"{page.name}: {len(page.studies)} studies")
    return res


def report(pages: list[Page], quick: bool = False, check: bool = False, out: str | Path = "runs/report",
           progress=None, root: Path = ROOT, memo: dict | None = None) -> list[str]:
    """Regenerate ``pages`` (full: the pages themselves; quick: ``docs/findings/quick/``).

    With ``check`` nothing is written: returns one line per stale region (empty: all agree).
    Without it returns the files written. ``out``: where the runs go (reused by the same code);
    ``root``: the repository whose pages are read and written; ``memo``: see :func:`results`.
    """
    command = "rig report" + (" --quick" if quick else "")
    problems, written, memo = [], [], {} if memo is None else memo
    for page in pages:
        text = (root / page.path).read_text()
        missing = core.unplaced_tables(text, page)
        if missing:
            raise ParameterError(f"{page.path} does not place the tables {', '.join(missing)}")
        if not core.regions(text) or (quick and not page.quick):
            continue
        fresh = core.fill(text, page, results(page, quick, Path(out), progress, memo), core.stamp_line(command))
        target = root / (page.quick_path if quick else page.path)
        new = core.quick_text(page, fresh) if quick else fresh
        if check:
            stored = target.read_text() if target.is_file() else ""
            problems += [f"{target.relative_to(root)}: {d}" for d in core.differences(stored, new)]
        elif not target.is_file() or target.read_text() != new:
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(new)
            written.append(str(target.relative_to(root)))
        if not quick and not check:
            written += core.copy_figures(page, Path(out), root)
    return problems if check else written


def main(only: list[str] | None, quick: bool, check: bool, out: str, progress, **where) -> int:
    """The ``rig report`` command: 0 written or all agree, 1 a stale number (``--check``).
    ``where``: ``root`` and ``memo`` of :func:`report`."""
    pages = select(only)
    from rig.output import check_target
    check_target(out)   # the runs' folder, before any study runs (as every command's --out)
    lines = report(pages, quick, check, out, progress, **where)
    if check:
        for line in lines:
            print(f"stale: {line}", file=sys.stderr)
        print(f"{len(lines)} stale region(s) in {len(pages)} page(s)" if lines
              else f"{len(pages)} page(s) agree with the code")
        return 1 if lines else 0
    print("\n".join(f"wrote {p}" for p in lines) or "nothing changed")
    return 0
