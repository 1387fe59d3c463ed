"""Compare the summary.json of every experiment in two output folders (before and after a change).

    rig run --all --with-long --quick --out /tmp/before     # on the old code
    rig run --all --with-long --quick --out /tmp/after      # on the new code
    python tests/benchmarks/compare_summaries.py /tmp/before /tmp/after

For each experiment it reads ``<out>/<experiment>/latest/summary.json`` and compares every
number, list and text (lists of named records, the parameters and the options, by name);
times of the solve, of the run and of a study's parts (``wall_s``, ``real_time_factor``,
``wall_time_s``, ``map_time_s``, ... :data:`SKIP`) and the folder are left out, and the output
folders read as ``<out>`` in texts; ``--allow-added`` lists entries only in after (a new parameter or
option) without counting them. It prints, per experiment, "equal to the last digit",
"equal within round-off" (relative 1e-12) or the keys that differ with their largest relative
difference, and exits 1 if any number differs by more than ``--rtol``.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

SKIP = {"wall_s", "real_time_factor", "wall_time_s", "folder", "solve_s", "elapsed_s",
        # the studies' own timings
        "map_time_s", "cpu_time_in_points_s", "sweep_wall_s", "run_wall_time_summed_s", "mean_solve_wall_s",
        "computation_time_s", "points_per_s", "solve_wall_s", "sim_wall_s"}


def _walk(a, b, path: str, out: list) -> None:
    """Append ``(path, relative difference or None for a difference of kind)`` for each leaf that differs."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k in SKIP:
                continue
            if k not in a or k not in b:
                out.append((f"{path}.{k}", "only in " + ("after" if k not in a else "before")))
            else:
                _walk(a[k], b[k], f"{path}.{k}", out)
    elif isinstance(a, list) and isinstance(b, list) and (a or b) and _records(a, True) and _records(b, True):
        _walk({r["name"]: r for r in a}, {r["name"]: r for r in b}, path, out)   # parameters, options: by name
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append((path, f"length {len(a)} -> {len(b)}"))
            return
        for i, (x, y) in enumerate(zip(a, b)):
            _walk(x, y, f"{path}[{i}]", out)
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        if a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b)):
            return
        scale = max(abs(a), abs(b))
        out.append((path, abs(a - b) / scale if scale > 0 else math.inf))
    elif a != b:
        out.append((path, f"{str(a)[:60]!r} -> {str(b)[:60]!r}"))


def _records(items: list, empty: bool = False) -> bool:
    """A list of records named by their ``name`` (a summary's parameters and options); with
    ``empty``, an empty list counts as one."""
    names = [r.get("name") for r in items if isinstance(r, dict)]
    return (bool(items) or empty) and len(names) == len(items) and None not in names and len(set(names)) == len(names)


def compare(before: Path, after: Path, rtol: float, allow_added: bool = False) -> int:
    """Print the comparison; return the number of experiments with a difference beyond ``rtol``."""
    bad = 0
    names = sorted(p.name for p in before.iterdir() if (p / "latest" / "summary.json").exists())
    for name in names:
        b_file, a_file = before / name / "latest" / "summary.json", after / name / "latest" / "summary.json"
        if not a_file.exists():
            print(f"{name}: missing after")
            bad += 1
            continue
        diffs: list = []
        # the output folders themselves appear in paths (a checkpoint's): read both as <out>
        b_text = b_file.read_text().replace(str(before.resolve()), "<out>").replace(str(before), "<out>")
        a_text = a_file.read_text().replace(str(after.resolve()), "<out>").replace(str(after), "<out>")
        _walk(json.loads(b_text), json.loads(a_text), "", diffs)
        added = [p for p, d in diffs if d == "only in after"]
        if allow_added:
            diffs = [(p, d) for p, d in diffs if d != "only in after"]
        numeric = [d for _, d in diffs if isinstance(d, float)]
        other = [(p, d) for p, d in diffs if not isinstance(d, float)]
        worst = max(numeric, default=0.0)
        if not diffs and allow_added and added:
            print(f"{name}: equal to the last digit, {len(added)} entries added ({_short(added)})")
        elif not diffs:
            print(f"{name}: equal to the last digit")
        elif not other and worst <= 1e-12:
            print(f"{name}: equal within round-off ({len(numeric)} numbers, largest relative difference {worst:.1e})")
        else:
            print(f"{name}: {len(diffs)} differences, largest relative {worst:.2e}")
            for p, d in sorted(diffs, key=lambda x: -x[1] if isinstance(x[1], float) else 0)[:8]:
                print(f"    {p}: {d:.2e}" if isinstance(d, float) else f"    {p}: {d}")
        bad += bool(other) or worst > rtol
    return bad


def _short(paths: list, n: int = 4) -> str:
    return ", ".join(p.lstrip(".") for p in paths[:n]) + (f", ... {len(paths) - n} more" if len(paths) > n else "")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before", type=Path)
    ap.add_argument("after", type=Path)
    ap.add_argument("--rtol", type=float, default=1e-12, help="largest relative difference taken as equal")
    ap.add_argument("--allow-added", action="store_true", help="entries only in after (a new parameter, option or "
                    "record) are listed, not counted as differences")
    args = ap.parse_args(argv)
    return 1 if compare(args.before, args.after, args.rtol, args.allow_added) else 0


if __name__ == "__main__":
    sys.exit(main())
