"""The ``rig`` command line: list, show and run experiments.

Examples
--------
``rig list``                                   names every experiment
``rig show case4``                             the parameters of a case, with units and sources
``rig run case4 --set k1=400 --duration 10``   one run into ``runs/case4/``
``rig run --all --out runs``                   every experiment, with progress; Ctrl-C keeps
                                               the folders already finished
``rig fit data.csv --columns v,F``             fit Fc, Fs, vs, sigma2 of the LuGre steady
                                               curve (eq. 5) to measured points
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from models.parameters import ParameterError, parse_assignments
from rig import experiments
from rig.output import staged_folder, write_json


def _cmd_list(args) -> int:
    exps = experiments.all_experiments()
    groups: dict[str, list] = {}
    for e in exps.values():
        groups.setdefault(e.group, []).append(e)
    for group, items in groups.items():
        print(f"{group}:")
        for e in items:
            dur = f" [{e.default_duration:g} s]" if e.default_duration else ""
            print(f"  {e.name:<28} {e.title}{dur}")
    return 0


def _cmd_show(args) -> int:
    exp = experiments.get(args.name)
    print(f"{exp.name}: {exp.title}")
    if exp.parameters is None:
        print("(no parameter set)")
    else:
        print(exp.parameters().to_markdown())
    return 0


def run_experiment(exp: experiments.Experiment, settings, duration, out: Path,
                   quick: bool = False, progress=experiments.progress_to_stderr) -> dict:
    """Run ``exp`` into ``out/<name>/`` atomically; return its summary (also in summary.json)."""
    experiments.check_duration(duration)
    if exp.parameters is not None:
        exp.parameters().updated(settings)  # fail before any work on a bad --set
    target = out / exp.name
    t0 = time.perf_counter()
    with staged_folder(target) as folder:
        req = experiments.RunRequest(settings=settings, duration=duration, folder=folder,
                                     progress=progress, quick=quick)
        summary = dict(exp.run(req))
        summary.setdefault("experiment", exp.name)
        summary.setdefault("title", exp.title)
        summary["wall_time_s"] = time.perf_counter() - t0
        summary["quick"] = quick
        write_json(folder / "summary.json", summary)
    return summary


def _cmd_run(args) -> int:
    exps = experiments.all_experiments()
    if args.all:
        names = [n for n, e in exps.items() if args.group in (None, e.group)]
    elif args.names:
        names = args.names
    else:
        print("error: name an experiment (see `rig list`) or give --all", file=sys.stderr)
        return 2
    settings = parse_assignments(args.set or [])
    chosen = [experiments.get(n) for n in names]
    out = Path(args.out)
    done = []
    try:
        for i, exp in enumerate(chosen, 1):
            print(f"[{i}/{len(chosen)}] {exp.name}: {exp.title}", file=sys.stderr, flush=True)
            summary = run_experiment(exp, settings, args.duration, out, quick=args.quick)
            done.append(exp.name)
            print(f"    wrote {out / exp.name}/ in {summary['wall_time_s']:.1f} s", file=sys.stderr)
    except KeyboardInterrupt:
        print(f"\ninterrupted; finished and kept: {', '.join(done) or 'none'}", file=sys.stderr)
        return 130
    return 0


def _cmd_fit(args) -> int:
    from rig.lugre.fit import fit_file

    columns = None
    if args.columns:
        parts = [c.strip() for c in args.columns.split(",")]
        if len(parts) != 2 or not all(parts):
            raise ParameterError(f"--columns expects VELOCITY,FRICTION, got {args.columns!r}")
        columns = (parts[0], parts[1])
    out = Path(args.out) if args.out else Path("runs") / f"fit-{Path(args.file).stem}"
    summary = fit_file(args.file, out, columns)
    r = summary["robust"]
    print(f"{summary['model']}\nrobust Levenberg-Marquardt (bisquare), {r['n_points']} points, "
          f"{r['n_zero_weight']} with weight 0, rmse {r['rmse']:.4g}:")
    for k, val in r["params"].items():
        lo, hi = r["ci95"][k]
        print(f"  {k:<7} = {val:.6g}   95 % CI [{lo:.6g}, {hi:.6g}]")
    if summary["rig_settings"]:
        print(f"simulate with them: rig run lugre-run {summary['rig_settings']}")
    else:
        print(summary["rig_settings_note"])
    print(f"wrote {out}/ (fit.json, fit.png, residuals.csv)")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``rig`` command."""
    p = argparse.ArgumentParser(prog="rig", description="friction-rig: virtual test rig for "
                                "friction-induced vibration")
    sub = p.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="name the experiments").set_defaults(func=_cmd_list)
    s = sub.add_parser("show", help="parameters of an experiment")
    s.add_argument("name")
    s.set_defaults(func=_cmd_show)
    r = sub.add_parser("run", help="run experiments, one output folder each")
    r.add_argument("names", nargs="*", help="experiment names (see `rig list`)")
    r.add_argument("--all", action="store_true", help="run every experiment (or every one of --group)")
    r.add_argument("--group", help="with --all: only this rig (lab-stand, stern-bearing, lugre)")
    r.add_argument("--set", action="append", metavar="NAME=VALUE",
                   help="change a parameter, named as in the paper (repeatable)")
    r.add_argument("--duration", type=float, help="simulated time in s")
    r.add_argument("--out", default="runs", help="output directory (default: runs)")
    r.add_argument("--quick", action="store_true", help="reduced resolution, for smoke tests")
    r.set_defaults(func=_cmd_run)
    f = sub.add_parser("fit", help="fit the LuGre steady curve eq. (5) to friction-velocity points")
    f.add_argument("file", help="CSV with a header row: velocity (m/s) and friction columns")
    f.add_argument("--columns", help="VELOCITY,FRICTION column names (default: found by name)")
    f.add_argument("--out", help="output folder (default: runs/fit-<file name>)")
    f.set_defaults(func=_cmd_fit)
    return p


def main(argv=None) -> int:
    """Entry point of the ``rig`` command."""
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except ParameterError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
