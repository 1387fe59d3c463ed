"""Findings pages whose numbers regenerate: generated regions, the studies behind them, the check.

A findings page (``docs/findings_*.md``) keeps its prose by hand; its numbers sit between
markers and are written by ``rig report``::

    <!-- report: NAME -->...<!-- /report -->

``NAME`` is either a table registered by the page (a function of the studies' results that
returns markdown; the region becomes that block) or an expression over the results written
inline with a format, e.g. ``<!-- report: case3.block_dominant_hz :.2f -->3.17<!-- /report -->``
(names are the page's study keys; a study's result reads as ``key.measured_name.sub_name``,
its parameters as ``key.parameters.NAME``; the page may offer functions to call).
The studies run through :func:`rig.experiments.run`; a run is reused only when the same
experiment, settings, duration, quick flag and code (a hash of every ``models/`` and ``rig/``
source and the versions of the numerical libraries) made it before.
"""
from __future__ import annotations

import ast
import hashlib
import json
import math
import re
import subprocess
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

from models.parameters import ParameterError
from rig.output import code_fingerprint, jsonable
from rig.study import RunRequest

ROOT = Path(__file__).resolve().parents[2]
MARKER = re.compile(r"<!-- report: (?P<spec>.+?) -->(?P<body>.*?)<!-- /report -->", re.DOTALL)
EXPONENT = re.compile(r"e([-+])0*(\d)")
NUMBER = re.compile(r"[-+−]?\d+(?:[.,]\d+)*(?:[eE][-+]?\d+)?")
#: The builtins an expression may use.
SAFE_BUILTINS: dict[str, Callable] = {f.__name__: f for f in (abs, min, max, len, round, sorted, set, str, sum, list)}
#: The region that says which command and commit made a page's numbers (not compared by --check).
STAMP = "stamp"


class PageError(ParameterError):
    """A findings page asks for what its studies do not give (a region's name, a figure): the
    command stops with the page, the region and the reason (exit 2), never a traceback."""


@dataclass(frozen=True)
class Study:
    """One run behind a page: ``key`` names its result in the page's tables and expressions."""

    key: str
    experiment: str
    settings: Mapping[str, object] = field(default_factory=dict)
    duration: float | None = None         # s; None: the experiment's default
    quick_duration: float | None = None   # s, in the quick form; None: the experiment's quick form


@dataclass(frozen=True)
class Page:
    """A findings page: its file (relative to the repository), its studies, its tables (name ->
    function of the results giving markdown) and the functions its inline expressions may call.
    ``quick = False``: a page whose quick runs would cost too much for the default tests; it is
    regenerated and checked at full resolution only (``rig report [--check]``)."""

    name: str
    path: str
    studies: tuple[Study, ...]
    tables: Mapping[str, Callable[[Results], str]]
    functions: Mapping[str, Callable] = field(default_factory=dict)
    quick: bool = True
    #: Figures the page shows, copied from its full runs by ``rig report``: the file (relative to
    #: the repository) -> (study key, file name in that run's folder).
    figures: Mapping[str, tuple[str, str]] = field(default_factory=dict)

    @property
    def quick_path(self) -> str:
        """Where the quick form's regions are kept (checked by ``rig report --quick --check``)."""
        return f"docs/findings/quick/{Path(self.path).name}"


class Results(dict):
    """The studies' ``measured`` figures by study key, read as attributes in expressions."""

    def __getattr__(self, name):
        try:
            return Figures(self[name])
        except KeyError:
            raise AttributeError(f"no study or figure {name!r} (studies: {', '.join(self)})") from None


class Figures(dict):
    """A study's figures, read as attributes or items (nested mappings too: ``a.b["c-d"].e``)."""

    def __getitem__(self, name):
        v = dict.__getitem__(self, name)
        return Figures(v) if isinstance(v, dict) else v

    def __getattr__(self, name):
        if name not in self:
            raise AttributeError(f"no figure {name!r} (has: {', '.join(self)})")
        v = self[name]
        return Figures(v) if isinstance(v, dict) else v


# --- running the studies, reusing a run only of the same code and settings -------------------

def run_key(study: Study, quick: bool, fingerprint: str) -> str:
    """The cache key of ``study``'s run: experiment, settings, duration, quick, code."""
    what = json.dumps([study.experiment, sorted((k, str(v)) for k, v in study.settings.items()),
                       study.quick_duration if quick else study.duration, quick, fingerprint])
    return hashlib.sha256(what.encode()).hexdigest()[:16]


def run_study(study: Study, quick: bool, out: Path, fingerprint: str, progress=None) -> dict:
    """The summary of ``study``'s run.

    Full: through :func:`rig.experiments.run` into ``out/<key>/`` (figures, signals and
    recording kept), read back from there if this code made it before. Quick: the same
    preparation and experiment, in memory (its files would cost more than its solve, and a
    quick run is cheap to redo: nothing is reused).
    """
    from rig import experiments
    duration = study.quick_duration if quick else study.duration
    if quick:
        setup = experiments.get(study.experiment).setup(dict(study.settings), None, duration)
        req = RunRequest(setup.params, setup.options, setup.duration, True, progress or _silent)
        return jsonable(setup.experiment.run(req).summary())   # as its summary.json would hold it
    parent = out / run_key(study, quick, fingerprint)
    done = run_folder(study, out, fingerprint) / "summary.json"
    if done.is_file():
        return json.loads(done.read_text())
    return experiments.run(study.experiment, dict(study.settings), duration=duration, out=parent,
                           progress=progress).summary


def run_folder(study: Study, out: Path, fingerprint: str) -> Path:
    """The folder of ``study``'s full run (its figures, signals and recording)."""
    return out / run_key(study, False, fingerprint) / study.experiment / "latest"


def copy_figures(page: Page, out: Path, root: Path) -> list[str]:
    """Copy the page's figures from its full runs where they differ; returns the files written."""
    fingerprint, studies, written = code_fingerprint(), {s.key: s for s in page.studies}, []
    for rel, (key, name) in page.figures.items():
        src, dst = run_folder(studies[key], out, fingerprint) / name, root / rel
        if not src.is_file():
            raise PageError(f"{page.path}: figure {rel}: the run of {key!r} has no {name}")
        data = src.read_bytes()
        if not dst.is_file() or dst.read_bytes() != data:
            dst.parent.mkdir(parents=True, exist_ok=True)
            dst.write_bytes(data)
            written.append(rel)
    return written


def _silent(fraction, message=""):
    pass


def span(values, fmt: str = ".3g", sep: str = "–") -> str:
    """The smallest and largest of ``values`` as ``a–b`` in ``fmt`` (one value when both read the
    same): the pages' way of writing a range."""
    lo, hi = format(min(values), fmt), format(max(values), fmt)
    return lo if lo == hi else f"{lo}{sep}{hi}"


# --- the regions -------------------------------------------------------------------------------

def regions(text: str) -> list[tuple[str, str]]:
    """The generated regions of a page: (spec, body) in order."""
    return [(m["spec"].strip(), m["body"]) for m in MARKER.finditer(text)]


def render(spec: str, page: Page, results: Results, stamp: str) -> str:
    """The body of region ``spec``: a registered table (a block), the stamp, or an expression."""
    if spec == STAMP:
        return stamp
    if spec in page.tables:
        return "\n" + page.tables[spec](results).strip("\n") + "\n"
    expr, _, fmt = spec.partition(" :")
    try:
        names: dict[str, object] = {"__builtins__": {}, **SAFE_BUILTINS, **page.functions}
        value = eval(expr, names, {k: Figures(v) for k, v in results.items()})  # noqa: S307 -- the expressions are the repository's own docs
        text = format(value, fmt.strip()) if fmt else str(value)
    except (AttributeError, NameError, KeyError, TypeError, SyntaxError, ZeroDivisionError, ValueError,
            IndexError, StopIteration) as e:
        raise PageError(f"{page.path}: region {spec!r}: {type(e).__name__}: {e}") from None
    return EXPONENT.sub(lambda m: f"e{m[1].replace('+', '')}{m[2]}", text)   # 7e-06 -> 7e-6, 1e+06 -> 1e6


def fill(text: str, page: Page, results: Results, stamp: str) -> str:
    """``text`` with every region's body regenerated."""
    return MARKER.sub(lambda m: (f"<!-- report: {m['spec']} -->"
                                 f"{render(m['spec'].strip(), page, results, stamp)}<!-- /report -->"), text)


def unplaced_tables(text: str, page: Page) -> list[str]:
    """Registered tables that the page does not show (a table nobody reads goes stale)."""
    placed = {spec for spec, _ in regions(text)}
    return [name for name in page.tables if name not in placed]


def unknown_names(text: str, page: Page) -> list[str]:
    """Names in the page's expressions that are neither a study, a function of the page nor an
    allowed builtin (a typo, or a study or function since removed), as ``spec: name``."""
    known = {s.key for s in page.studies} | set(page.functions) | set(SAFE_BUILTINS)
    out = []
    for spec, _ in regions(text):
        if spec == STAMP or spec in page.tables:
            continue
        try:
            tree = ast.parse(spec.partition(" :")[0], mode="eval")
        except SyntaxError as e:
            out.append(f"{spec}: {e.msg}")
            continue
        bound = {n.id for c in ast.walk(tree) if isinstance(c, ast.comprehension)
                 for n in ast.walk(c.target) if isinstance(n, ast.Name)}
        out += [f"{spec}: {n.id}" for n in ast.walk(tree)
                if isinstance(n, ast.Name) and n.id not in known | bound]
    return out


def quick_text(page: Page, text: str) -> str:
    """The quick form of a page: its regions only, in order, without the stamp."""
    head = (f"# Quick form of {page.path}\n\nWritten by `rig report --quick`; checked by "
            f"`rig report --quick --check` (a test). Regions only: the prose is in {page.path}.\n\n")
    return head + "\n\n".join(f"<!-- report: {s} -->{b}<!-- /report -->" for s, b in regions(text)
                              if s != STAMP) + "\n"


def _numbers_close(a: str, b: str) -> bool:
    """The same text with the same numbers, each within one unit of its last shown digit (a
    rounding that falls the other way on another machine is not a stale number)."""
    na, nb = NUMBER.findall(a), NUMBER.findall(b)
    if NUMBER.sub("#", a) != NUMBER.sub("#", b) or len(na) != len(nb):
        return False
    for x, y in zip(na, nb):
        if x == y:
            continue
        fx, fy = (float(s.replace("−", "-").replace(",", "")) for s in (x, y))
        digits = len(x.split(".")[1].split("e")[0].split("E")[0]) if "." in x else 0
        if not math.isclose(fx, fy, rel_tol=1e-9, abs_tol=1.01 * 10.0 ** -digits * _scale(x)):
            return False
    return True


def _scale(s: str) -> float:
    m = re.search(r"[eE]([-+]?\d+)$", s)
    return 10.0 ** int(m.group(1)) if m else 1.0


def differences(stored: str, fresh: str) -> list[str]:
    """One line per region whose stored body is not the fresh one (the stamp is not compared)."""
    a, b = regions(stored), regions(fresh)
    if [s for s, _ in a] != [s for s, _ in b]:
        return [f"the regions differ: stored {[s for s, _ in a]}, generated {[s for s, _ in b]}"]
    out = []
    for (spec, old), (_, new) in zip(a, b):
        if spec != STAMP and not _numbers_close(old, new):
            lines = [(o, n) for o, n in zip(old.splitlines(), new.splitlines()) if not _numbers_close(o, n)]
            o, n = lines[0] if lines else (old.strip(), new.strip())
            out.append(f"region {spec!r}: written {o.strip()!r}, the code gives {n.strip()!r}")
    return out


def stamp_line(command: str) -> str:
    """Which command and which commit made the numbers (``+ changes`` when the tree was dirty)."""
    def git(*args):
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    commit = git("rev-parse", "--short", "HEAD") or "unknown"
    dirty = " + uncommitted changes" if git("status", "--porcelain", "--", "models", "rig") else ""
    return f"numbers written by `{command}` from the code at commit {commit}{dirty}"
