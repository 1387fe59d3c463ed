"""The user's wait (issue 22): each figure against its baseline in this one run, and its target.

Run: ``python tests/benchmarks/bench_wait.py [--before REF] [--repeat 3] [--tests]``.

``--before REF`` extracts that commit of this repository (``git archive``) into a temporary
folder and times the same commands on it, alternating with this tree (before, after, before,
...), so that both see the same load; every figure is the median of ``--repeat``. Times are
CPU seconds of the process and its children (``getrusage``: robust on a shared machine) and
wall seconds (meaningful on an idle machine only: the load average is printed). The figures:

* the RK4 step of the lab stand, compliant frame against rigid (in this process);
* ``rig --version``, ``rig list``, ``rig show case4``: fresh interpreters; against a bare
  interpreter, and against ``--before``;
* the imports of a run: the modules ``rig run case4`` ends with, imported in a fresh
  interpreter in the order it imported them;
* the case figure (``figure.png``) and the recording (``run.rrd``) of a 20 s case 4, drawn from
  the run's folder;
* the whole ``rig run case4 --duration 20`` (compliant frame, the default), and on the rigid
  frame;
* a Dask sweep of 20 short case-4 points on 2 fresh workers: which tasks paid the imports
  (one per worker), against the same points in this process;
* with ``--tests``: the default test command (``python -m pytest -p no:cacheprovider``), wall.

The bytecode of the project's modules: the figures are taken as the environment runs Python
(``PYTHONDONTWRITEBYTECODE`` set here means every process compiles them again); a line says
which.
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

TOP = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(TOP))

TARGETS = {"step": 1.5, "command_cpu_s": 0.5, "figure_s": 0.3, "whole_s": 4.0, "whole_aim_s": 2.0,
           "tests_s": 300.0}
#: What the issue measured on main when it was filed (2 shared cores, a quiet machine).
FILED = {"whole_s": 12.7, "solve_s": 6.5, "imports_cpu_s": "3.2-3.7", "version_s": 4.1, "list_s": 3.1,
         "figure_s": 1.1, "tests_s": 591.0}


def child_run(args, cwd, env=None, timeout=900) -> tuple[float, float, subprocess.CompletedProcess]:
    """Run ``args``; its (wall s, CPU s of it and its children, completed process)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    done = subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, args))} in {cwd} failed:\n{done.stderr[-2000:]}")
    return wall, cpu, done


class Tree:
    """A source tree the commands run in: this one, or ``--before`` extracted."""

    def __init__(self, name: str, root: Path):
        self.name, self.root = name, root

    def rig(self, *args) -> list[str]:
        return [sys.executable, "-m", "rig", *map(str, args)]

    def env(self) -> dict:
        return {**os.environ, "PYTHONPATH": str(self.root)}

    def timed(self, args, repeat: int) -> tuple[float, float]:
        """Median (wall s, CPU s) of ``args`` run ``repeat`` times in this tree."""
        runs = [child_run(args, self.root, self.env())[:2] for _ in range(repeat)]
        return statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs)


def extract(ref: str, folder: Path) -> Tree:
    """Commit ``ref`` of this repository as a tree in ``folder``."""
    archive = subprocess.run(["git", "-C", str(TOP), "archive", ref], check=True, capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(folder)], input=archive, check=True)
    sha = subprocess.run(["git", "-C", str(TOP), "rev-parse", "--short", ref], check=True, capture_output=True,
                         text=True).stdout.strip()
    return Tree(f"before ({sha})", folder)


def paired(trees, measure, repeat: int) -> dict:
    """``measure(tree)`` for each tree, interleaved ``repeat`` times; medians by tree name."""
    got: dict = {t.name: [] for t in trees}
    for _ in range(repeat):
        for t in trees:
            got[t.name].append(measure(t))
    return {name: tuple(statistics.median(v[i] for v in vals) for i in range(len(vals[0])))
            for name, vals in got.items()}


def line(label: str, value: str, against: str = "", target: str = "") -> None:
    print(f"  {label:<44} {value:<22} {against:<34} {target}")


# --- the figures ------------------------------------------------------------------------------

def step_cost(duration: float = 2.0) -> dict:
    """µs per RK4 step of case 4 on the compliant and the rigid frame (build excluded)."""
    from rig.engine import solve, solve_settings
    from rig.lab_stand import rig as rl
    from rig.lab_stand.cases import CASES
    out = {}
    for frame in ("rigid", "compliant", "rigid", "compliant"):
        p, options = CASES[4].parameters(), CASES[4].options().updated(frame=frame)
        model = rl.build(p, options)
        period = 1.0 / p["sample_rate"]
        stats = solve(model.mbs, solve_settings("RK44", duration, p["h"], period), "RK44", sample_period=period)
        out.setdefault(frame, []).append(1e6 * stats.wall_s / stats.steps)
    return {k: min(v) for k, v in out.items()}


def command_figures(trees, repeat: int) -> None:
    print("commands (fresh interpreter; median wall s / CPU s):")
    bare = trees[-1].timed([sys.executable, "-c", "pass"], repeat)
    line("python -c pass (the floor)", f"{bare[0]:.2f} / {bare[1]:.2f}")
    limit = TARGETS["command_cpu_s"]
    for args in (["--version"], ["list"], ["show", "case4"]):
        res = paired(trees, lambda t, a=tuple(args): t.timed(t.rig(*a), 1), repeat)
        now = res[trees[-1].name]
        against = "; ".join(f"{n}: {w:.2f} / {c:.2f}" for n, (w, c) in res.items() if n != trees[-1].name)
        line(f"rig {' '.join(args)}", f"{now[0]:.2f} / {now[1]:.2f}", against,
             f"target CPU <= {limit} s: {'met' if now[1] <= limit else 'NOT met'}")


MODULES_PROBE = """
import json, sys
from rig import cli
cli.main(sys.argv[1:])
print(json.dumps([m for m in sys.modules if m not in START]))
"""
IMPORT_PROBE = """
import importlib, json, sys, time
names = json.loads(sys.stdin.read())
t0 = time.process_time()
for n in names:
    try:
        importlib.import_module(n)
    except Exception:
        pass
print(time.process_time() - t0)
"""


HELPER_PROBE = """
import time
t0 = time.process_time()
from rig import drawer
drawer._prepare("lab-stand")
print(time.process_time() - t0)
"""


def helper_imports() -> float:
    """CPU s of the drawing helper's preparation (rig.drawer) in a fresh interpreter of this tree."""
    tree = Tree("this tree", TOP)
    return float(child_run([sys.executable, "-c", HELPER_PROBE], tree.root, tree.env())[2].stdout.split()[-1])


def run_imports(tree: Tree, out: Path, repeat: int) -> float:
    """CPU s to import, in a fresh interpreter, every module ``rig run case4`` ends with."""
    probe = "import sys\nSTART = set(sys.modules)\n" + MODULES_PROBE
    _, _, done = child_run([sys.executable, "-c", probe, "run", "case4", "--duration", "0.3", "--out", str(out)],
                           tree.root, tree.env())
    names = json.loads(done.stdout.strip().splitlines()[-1])
    cpu = []
    for _ in range(repeat):
        got = subprocess.run([sys.executable, "-c", IMPORT_PROBE], input=json.dumps(names), cwd=tree.root,
                             env=tree.env(), capture_output=True, text=True, check=True)
        cpu.append(float(got.stdout.strip().splitlines()[-1]))
    return statistics.median(cpu)


DRAW_PROBE = """
import sys, tempfile, time
from pathlib import Path
from rig.output import save_figure
from rig.run import Run
run = Run.load(sys.argv[1])
out = Path(tempfile.mkdtemp())
save_figure(run.plot(), out / "warm.png")       # the first figure also loads the fonts
t0 = time.perf_counter(); save_figure(run.plot(), out / "figure.png"); fig = time.perf_counter() - t0
t0 = time.perf_counter(); run.to_rerun(out / "run.rrd"); rec = time.perf_counter() - t0
print(fig, rec)
"""


def whole_run(trees, repeat: int, work: Path) -> Path:
    print("the whole run, rig run case4 --duration 20 (wall s / CPU s; solve s from its summary):")
    folders = {}

    def measure(t: Tree, extra=()):
        out = work / f"{t.name.split()[0]}-{'-'.join(extra).strip('-') or 'compliant'}"
        args = t.rig("run", "case4", "--duration", 20, "--out", out, *extra)
        if "--in-process" in extra:   # matplotlib loaded first: rig.drawer.worth_it() says no
            code = "import sys, matplotlib; from rig import cli; sys.exit(cli.main(sys.argv[1:]))"
            args = [sys.executable, "-c", code, *map(str, args[3:-1])]
        wall, cpu, _ = child_run(args, t.root, t.env())
        folder = out / "case4" / "latest"
        folders[t.name] = folder
        summary = json.loads((folder / "summary.json").read_text())
        return wall, cpu, summary["solve"]["wall_s"]

    res = paired(trees, measure, repeat)
    for name, (wall, cpu, solve) in res.items():
        ok = "met" if wall <= TARGETS["whole_s"] else "NOT met"
        line(f"{name}: compliant frame", f"{wall:.2f} / {cpu:.2f}", f"solve {solve:.2f} s; filed: {FILED['whole_s']} s",
             f"target wall <= {TARGETS['whole_s']} s (aim {TARGETS['whole_aim_s']}): {ok}")
    rigid = paired(trees[-1:], lambda t: measure(t, ("--set", "frame=rigid")), repeat)[trees[-1].name]
    line(f"{trees[-1].name}: rigid frame", f"{rigid[0]:.2f} / {rigid[1]:.2f}", f"solve {rigid[2]:.2f} s")
    here = paired(trees[-1:], lambda t: measure(t, ("--in-process",)), repeat)[trees[-1].name]
    line(f"{trees[-1].name}: drawn in the run's process", f"{here[0]:.2f} / {here[1]:.2f}",
         f"solve {here[2]:.2f} s; no helper (matplotlib loaded first)")
    now = res[trees[-1].name]
    print(f"  {trees[-1].name}: of the compliant run's {now[0]:.2f} s wall, {now[2]:.2f} s solve, "
          f"{now[0] - now[2]:.2f} s the rest (imports, build, measures, figure, recording, files)")
    for t in trees:
        if t.name != trees[-1].name:
            before = res[t.name]
            third = before[0] / 3.0
            print(f"  {trees[-1].name} / {t.name}: wall {now[0] / before[0]:.2f}x, CPU {now[1] / before[1]:.2f}x; "
                  f"a third of it, {third:.2f} s (the issue's target read on this machine): "
                  f"{'met' if now[0] <= third else 'NOT met'}")
    return folders[trees[-1].name]


def drawing(trees, folder: Path, repeat: int) -> None:
    print("the case figure and the recording of the 20 s run (drawn from its folder; s):")
    res = paired(trees, lambda t: tuple(map(float, child_run([sys.executable, "-c", DRAW_PROBE, folder], t.root,
                                                            t.env())[2].stdout.split()[-2:])), repeat)
    for name, (fig, rec) in res.items():
        line(f"{name}: figure.png", f"{fig:.2f}", f"filed: {FILED['figure_s']} s",
             f"target <= {TARGETS['figure_s']} s: {'met' if fig <= TARGETS['figure_s'] else 'NOT met'}")
        line(f"{name}: run.rrd", f"{rec:.2f}")


def probe_point(point: dict) -> dict:
    """One short case-4 run (rigid frame) in a sweep worker: its process, whether the rig's
    modules were imported before it (an earlier task of this worker did), its CPU s."""
    import os
    import sys
    import time
    fresh = "rig.lab_stand.rig" not in sys.modules
    t0 = time.process_time()
    from rig.lab_stand import rig as rl
    from rig.lab_stand.cases import CASES
    case = CASES[4]
    run = rl.simulate(case.parameters().updated(k1=point["k1"]), case.options().updated(frame="rigid"), 0.5)
    return {"pid": os.getpid(), "fresh": fresh, "cpu_s": time.process_time() - t0,
            "x_max_m": float(run["block_x_m"].max())}


def dask_workers(work: Path, points: int = 20) -> None:
    from rig.sweep import close_local_cluster, run_sweep
    print(f"a Dask sweep of {points} short case-4 points (0.5 s each, rigid frame):")
    pts = [{"k1": 380.0 + i} for i in range(points)]
    t0 = time.perf_counter()
    res = run_sweep(probe_point, pts, work / "store-2", workers=2, progress=None)
    two = time.perf_counter() - t0
    close_local_cluster()
    t0 = time.perf_counter()
    one = run_sweep(probe_point, pts, work / "store-1", workers=1, progress=None)
    single = time.perf_counter() - t0
    rows = [r for r in res.rows() if r.get("pid") is not None]
    by_pid: dict = {}
    for r in rows:
        by_pid.setdefault(r["pid"], []).append(r)
    fresh = [r for r in rows if r["fresh"]]
    warm = [r["cpu_s"] for r in rows if not r["fresh"]]
    line("2 fresh workers (cluster start included)", f"{two:.1f} s wall", f"1 process: {single:.1f} s wall",
         f"{single / two:.2f}x")
    line("tasks that imported the rig", f"{len(fresh)} of {len(rows)}",
         f"workers: {len(by_pid)} (tasks each: {', '.join(str(len(v)) for v in by_pid.values())})")
    line("CPU s of a task: first on its worker", f"{statistics.median(r['cpu_s'] for r in fresh):.2f}",
         f"later tasks: {statistics.median(warm):.2f}" if warm else "")
    same = [a["x_max_m"] == b["x_max_m"] for a, b in zip(res.rows(), one.rows())]
    line("the same numbers in both", f"{sum(same)} of {len(same)} points")


def test_run(tree: Tree) -> None:
    print("the default test command (python -m pytest -p no:cacheprovider), wall:")
    wall, cpu, done = child_run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"], tree.root,
                                tree.env(), timeout=7200)
    tail = [s for s in done.stdout.strip().splitlines() if " passed" in s or " failed" in s]
    line(f"{tree.name}", f"{wall:.0f} s / CPU {cpu:.0f} s", f"filed: {FILED['tests_s']:.0f} s at load 2-5",
         f"target <= {TARGETS['tests_s']:.0f} s idle: {'met' if wall <= TARGETS['tests_s'] else 'NOT met'}")
    print(f"  {tail[-1] if tail else done.stdout[-300:]}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", metavar="REF", help="a commit to time beside this tree (e.g. the merge base)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--tests", action="store_true", help="also time the default test command (minutes)")
    ap.add_argument("--skip", action="append", default=[], choices=("step", "commands", "imports", "whole", "dask"))
    args = ap.parse_args(argv)
    load0, nobytecode = os.getloadavg(), os.environ.get("PYTHONDONTWRITEBYTECODE", "")
    print(f"bench_wait: {os.cpu_count()} cores, load average {load0[0]:.1f} / {load0[1]:.1f} / {load0[2]:.1f} "
          f"(1/5/15 min); PYTHONDONTWRITEBYTECODE={nobytecode!r} "
          f"({'every process compiles the project' if nobytecode else 'bytecode cached'})")
    print(f"  filed on main (quiet machine): whole run {FILED['whole_s']} s (solve {FILED['solve_s']} s), imports "
          f"{FILED['imports_cpu_s']} CPU s, rig --version {FILED['version_s']} s, rig list {FILED['list_s']} s, "
          f"figure {FILED['figure_s']} s, tests {FILED['tests_s']:.0f} s")
    with tempfile.TemporaryDirectory(prefix="bench_wait-") as tmp:
        work = Path(tmp)
        trees = [Tree("this tree", TOP)]
        if args.before:
            (work / "before").mkdir()
            trees.insert(0, extract(args.before, work / "before"))
        if "step" not in args.skip:
            us = step_cost()
            ratio = us["compliant"] / us["rigid"]
            print("the lab stand's RK4 step (case 4, h = 0.25 ms, in this process):")
            line("compliant frame / rigid frame", f"{us['compliant']:.1f} / {us['rigid']:.1f} us", f"{ratio:.2f}x",
                 f"target <= {TARGETS['step']}x: {'met' if ratio <= TARGETS['step'] else 'NOT met'}")
        if "commands" not in args.skip:
            command_figures(trees, args.repeat)
        if "imports" not in args.skip:
            print("the imports of a run (every module `rig run case4`'s own process ends with, in a fresh "
                  "interpreter; CPU s):")
            res = paired(trees, lambda t: (run_imports(t, work / "imports", 1),), args.repeat)
            for name, (cpu,) in res.items():
                line(name, f"{cpu:.2f}", f"filed: {FILED['imports_cpu_s']} CPU s")
            helper = statistics.median(helper_imports() for _ in range(args.repeat))
            line("this tree: the drawing helper's (during the solve)", f"{helper:.2f}", "on the other core")
        if "whole" not in args.skip:
            folder = whole_run(trees, args.repeat, work)
            drawing(trees, folder, args.repeat)
        if "dask" not in args.skip:
            dask_workers(work)
        if args.tests:
            test_run(trees[-1])
    load1 = os.getloadavg()
    print(f"load average at the end {load1[0]:.1f} / {load1[1]:.1f} / {load1[2]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
