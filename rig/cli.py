"""The ``rig`` command line: it parses, and calls the library.

Examples
--------
``rig list``                                   names every experiment (long ones marked)
``rig show case4``                             parameters and options: value, unit, range, source
``rig show case4 --set k1=400 --save my.toml`` writes a parameter file
``rig run case4 --set k1=400 --duration 10``   one run into ``runs/case4/<time>-k1=400/``
``rig run case4 --params my.toml``             the same set-up from a file
``rig run case3 --set friction=lugre``         another friction law (``rig show case3`` lists them)
``rig run case3 --friction mylaw.py:coulomb``  a friction law of one's own (or curve.csv, fit.json)
``rig run --all --out runs``                   every experiment, with progress; Ctrl-C keeps
                                               the folders already finished
``rig run case4 --viewer live``                watch it grow in a viewer on 127.0.0.1 (or a
                                               desktop viewer started for it); run.rrd too
``rig run case4 --viewer serve``               the web viewer on 127.0.0.1 for a browser
``rig view runs/case4/latest``                 a finished run in a viewer (web where no display)
``rig compare runs/case1/latest runs/case2/latest``  the runs side by side, named by what differs
``rig sweep case4 --param k1=83:88:0.5``       case 4 at each k1, on Dask; resumable
``rig fit data.csv --columns v,F``             fit Fc, Fs, vs, sigma2 of the LuGre steady
                                               curve (eq. 5) to measured points
``rig calibrate case3 --target block_dominant_hz=4 --free m_s``  identify parameters
                                               (docs/calibration.md)
``rig report [--quick] [--check]``             rerun the findings' studies, rewrite their numbers
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys
from pathlib import Path

from rig import __version__

# Only the standard library is imported here: every command imports what it uses, so that
# `rig --version`, `rig list` and `rig show` answer at once (tests/test_cli_imports.py).


def _cmd_list(args) -> int:
    from rig import experiments
    from rig.study import LONG_S

    for group, items in experiments.by_rig().items():
        print(f"{group}:")
        for e in items:
            dur = f" [{e.default_duration:g} s]" if e.default_duration else ""
            long = f"  (long: ~{e.wall_s / 60:.0f} min; --quick for a smoke run)" if e.long else ""
            print(f"  {e.name:<28} {e.title}{dur}{long}")
    print(f"\nlong = more than {LONG_S / 60:.0f} min at full resolution; `rig run --all` skips them "
          "unless --with-long is given")
    return 0


def _cmd_show(args) -> int:
    from models.parameter_files import write_parameter_file
    from models.parameters import parse_assignments, plain_table
    from rig import experiments

    exp = experiments.get(args.name)
    if args.measures:
        from rig.readout import measures_table
        print(f"{exp.name}: {exp.title}\n\nmeasures:\n{measures_table(exp)}")
        return 0
    setup = exp.setup(parse_assignments(args.set or []), args.params, force=args.force)
    print(f"{exp.name}: {exp.title}" + (f" [{setup.forced}]" if setup.forced else "") + "\n")
    print(f"parameters ({setup.params.name}):")
    print(setup.params.to_table())
    if setup.params.note:
        print(f"\n{setup.params.note}")
    if args.params:
        from models.parameter_files import read_parameter_file
        note = read_parameter_file(args.params).note
        print(f"\nfrom {args.params}: {note}" if note else f"\nfrom {args.params}")
    if len(setup.options):
        print("\noptions:")
        rows = [(r["name"], r["value"], ", ".join(r["choices"]), r["description"])
                for r in setup.options.records()]
        print(plain_table(("name", "value", "choices", "description"), rows, wrap=(0, 0, 30, 50)))
    if exp.default_duration:
        print(f"\nduration: {exp.default_duration:g} s (--duration S)")
    if args.save:
        path = write_parameter_file(args.save, setup.params, setup.options, exp.name)
        print(f"\nwrote {path} (load it with `rig run {exp.name} --params {path}`)")
    return 0


def _chosen(args) -> list:
    from models.parameters import ParameterError
    from rig import experiments

    if args.all:
        if args.names:
            raise ParameterError("give experiment names or --all, not both")
        groups = experiments.by_rig()
        if args.group is not None and args.group not in groups:
            raise ParameterError(f"unknown group {args.group!r}: one of {', '.join(groups)}")
        chosen = [e for g, items in groups.items() if args.group in (None, g) for e in items]
        long = [e for e in chosen if e.long and not args.quick]
        if long and not args.with_long:
            print(f"skipping long experiments (add --with-long to run them): "
                  f"{', '.join(f'{e.name} (~{e.wall_s / 60:.0f} min)' for e in long)}", file=sys.stderr)
            chosen = [e for e in chosen if e not in long]
        return chosen
    if not args.names:
        raise ParameterError("name an experiment (see `rig list`) or give --all")
    if args.group:
        raise ParameterError("--group applies to --all only")
    return [experiments.get(n) for n in args.names]


def _cmd_run(args) -> int:
    if args.scheduler:  # the studies' sweeps run there (checked before anything runs)
        from rig.sweep import use_scheduler
        use_scheduler(args.scheduler)
    if args.yes:
        from rig.limits import allow_large
        allow_large()
    from models.parameters import ParameterError, parse_assignments
    from rig import experiments

    settings = parse_assignments(args.set or [])
    chosen = _chosen(args)
    # every set-up is validated before the first run starts
    setups = []
    for exp in chosen:
        try:
            setups.append(exp.setup(settings, args.params, args.duration, args.force, args.friction))
        except ParameterError as e:
            raise ParameterError(f"{exp.name}: {e}") from None
    from rig.readout import RunReport

    report = RunReport(len(setups), args.verbose)   # a table for one, a line each for several
    session = _session(args, args.viewer)
    try:
        for i, setup in enumerate(setups, 1):
            report.started(i, setup.experiment)
            outcome = experiments.run_experiment(setup, args.out, args.quick, report.progress, session,
                                                 draw_aside=True)
            report.finished(setup.experiment, outcome)
        report.close()
        if session:
            session.wait()
    except KeyboardInterrupt:
        report.close(interrupted=True)
        kept = f"finished and kept: {', '.join(report.done)}" if report.done else "nothing written"
        print(f"\ninterrupted; {kept}", file=sys.stderr)
        return 130
    finally:
        if session:
            session.close()
    return 0


def _session(args, mode):
    from rig import viewer

    return viewer.session(mode, port=args.port, web_port=args.web_port, bind=args.bind)


def _cmd_view(args) -> int:
    from rig import viewer

    session = viewer.view(args.run, web=args.web, port=args.port, web_port=args.web_port, bind=args.bind)
    session.wait()
    return 0


def _cmd_compare(args) -> int:
    from rig.compare import compare_folders
    from rig.compare_tables import text

    folder, c = compare_folders(args.runs, args.out)
    for i, (name, source) in enumerate(zip(c["names"], c["sources"]), 1):
        print(f"  {i}: {name}   ({source})")
    print(f"\n{text(c['shown'], 30)}\n" + (f"\n{c['note']}" if c["note"] else ""))
    more = f"; all {len(c['table'])} rows in table.csv" if len(c["shown"]) < len(c["table"]) else ""
    files = ", ".join(p.name for p in sorted(folder.iterdir()))
    print(f"wrote {folder}/ ({files}{more})" + (f"; open it with `rig view {folder}`" if c["kind"] == "run" and
                                                (folder / "run.rrd").exists() else ""))
    if args.viewer != "file" and (folder / "run.rrd").exists():
        from rig import viewer

        session = viewer.view(folder, web=args.viewer == "serve", port=args.port, web_port=args.web_port,
                              bind=args.bind)
        session.wait()
    return 0


def _cmd_fit(args) -> int:
    from models.parameters import ParameterError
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


def _cmd_report(args) -> int:
    from rig import experiments, findings

    try:
        return findings.main(args.only, args.quick, args.check, args.out, progress=experiments.progress_to_stderr)
    except KeyboardInterrupt:
        print(f"\ninterrupted; the finished runs are kept in {args.out}/ and reused by the next `rig report`",
              file=sys.stderr)
        return 130


def _add_settings(p: argparse.ArgumentParser) -> None:
    p.add_argument("--set", action="append", metavar="NAME=VALUE",
                   help="change a parameter or option, named as in the paper (repeatable)")
    p.add_argument("--params", metavar="FILE", help="load parameters and options from a TOML file "
                   "(`rig show NAME --save FILE` writes one); --set wins over it")
    p.add_argument("--force", action="store_true", help="apply a parameter file written for another experiment, "
                   "or one that changes what the experiment fixes (its title then says so)")


def add_friction(p: argparse.ArgumentParser) -> None:
    """The ``--friction`` argument of ``rig run`` and ``rig sweep``."""
    p.add_argument("--friction", metavar="LAW", help="a friction law of one's own: FILE.py:NAME (a function "
                   "(v_rel, N, xp) -> F or a state class; the file's code runs: trust it), FILE.csv (a measured "
                   "mu(v)), or a `rig fit` result (fit.json or its folder); docs/friction_laws.md")


def _add_viewer(p: argparse.ArgumentParser, modes: bool = True) -> None:
    from rig.viewer import MODES

    if modes:
        p.add_argument("--viewer", choices=MODES, default="file",
                       help="file: write run.rrd (default); live: also stream to a viewer on 127.0.0.1 "
                       "(started where there is a display); serve: also host the web viewer on 127.0.0.1")
    p.add_argument("--port", type=int, help=("live: the viewer's port (default 9876); serve: the data port" if modes
                                             else "the port of a viewer listening, or of the one started (9876)"))
    p.add_argument("--web-port", type=int, help="the web viewer's port (default 9090)")
    p.add_argument("--bind", default="127.0.0.1",
                   help="address viewers started here listen on (default 127.0.0.1: this machine only)")


#: Commands whose arguments are defined by a module of their own (its ``add_arguments(parser)``),
#: imported only when the command line names the command; their help is here, for ``rig --help``.
MODULE_COMMANDS = {
    "calibrate": ("rig.lab_stand.calibration",
                  "identify parameters of a Table 2 case from measured figures or a recording"),
    "sweep": ("rig.sweep_cli", "run an experiment over parameter ranges (on Dask, resumable)"),
    "runs": ("rig.runs_table", "the table of kept runs, newest first"),
}


def _module_command(sub, name: str, command: str | None) -> None:
    module, help_ = MODULE_COMMANDS[name]
    p = sub.add_parser(name, help=help_)
    if name == command:
        importlib.import_module(module).add_arguments(p)


def command_of(argv) -> str | None:
    """The command an argument list names: its first word that is not an option (``rig`` has no
    option that takes a value before the command)."""
    return next((a for a in argv if not a.startswith("-")), None)


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The argument parser of the ``rig`` command; the arguments of a command of
    :data:`MODULE_COMMANDS` are added only when it is ``command`` (:func:`command_of` the
    argument list), so that no other command imports its module."""
    p = argparse.ArgumentParser(prog="rig", description="friction-rig: virtual test rig for "
                                "friction-induced vibration")
    p.add_argument("--version", action="version", version=f"friction-rig {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="name the experiments").set_defaults(func=_cmd_list)
    s = sub.add_parser("show", help="parameters and options of an experiment")
    s.add_argument("name")
    _add_settings(s)
    s.add_argument("--save", metavar="FILE", help="write the parameters and options to a TOML file")
    s.add_argument("--measures", action="store_true", help="list what the experiment measures: unit, meaning, "
                   "the paper's value")
    s.set_defaults(func=_cmd_show)
    r = sub.add_parser("run", help="run experiments, each into a new folder")
    r.add_argument("names", nargs="*", help="experiment names (see `rig list`)")
    r.add_argument("--all", action="store_true", help="run every experiment (or every one of --group)")
    r.add_argument("--group", help="with --all: only this rig (lab-stand, stern-bearing, lugre)")
    r.add_argument("--with-long", action="store_true", help="with --all: include the long experiments")
    _add_settings(r)
    add_friction(r)
    r.add_argument("--duration", type=float, help="simulated time in s (time simulations only)")
    r.add_argument("--out", default="runs", help="output directory (default: runs)")
    r.add_argument("--quick", action="store_true", help="reduced resolution, for smoke tests")
    r.add_argument("--yes", action="store_true", help="allow large runs (up to 20x the samples and steps of "
                   "rig.limits)")
    r.add_argument("--verbose", action="store_true", help="with several experiments: each one's progress and notes")
    r.add_argument("--scheduler", metavar="ADDR", help="run the studies' sweeps (Fig. 4, the stern-bearing maps, ...) "
                   "on the Dask scheduler at tcp://HOST:PORT instead of a local cluster")
    _add_viewer(r)
    r.set_defaults(func=_cmd_run)
    v = sub.add_parser("view", help="open a finished run in a viewer (the web viewer where there is no display)")
    v.add_argument("run", help="a run folder (runs/case4/latest) or an .rrd file")
    v.add_argument("--web", action="store_true", help="serve the web viewer even where there is a display")
    _add_viewer(v, modes=False)
    v.set_defaults(func=_cmd_view)
    c = sub.add_parser("compare", help="kept runs, studies or sweeps side by side: their figures, differences, "
                       "ratios; the runs' signals overlaid")
    c.add_argument("runs", nargs="+", metavar="FOLDER", help="two or more kept folders of one kind (runs, studies "
                   "or sweeps)")
    c.add_argument("--out", help="output folder (default: a new folder under runs/compare/)")
    _add_viewer(c)
    c.set_defaults(func=_cmd_compare)
    _module_command(sub, "calibrate", command)
    f = sub.add_parser("fit", help="fit the LuGre steady curve eq. (5) to friction-velocity points")
    f.add_argument("file", help="CSV with a header row: velocity (m/s) and friction columns")
    f.add_argument("--columns", help="VELOCITY,FRICTION column names (default: found by name)")
    f.add_argument("--out", help="output folder (default: runs/fit-<file name>)")
    f.set_defaults(func=_cmd_fit)
    _module_command(sub, "sweep", command)
    _module_command(sub, "runs", command)
    rp = sub.add_parser("report", help="rerun the studies behind docs/findings_*.md and rewrite their numbers")
    rp.add_argument("--quick", action="store_true", help="the quick runs, written to docs/findings/quick/")
    rp.add_argument("--check", action="store_true", help="write nothing; exit 1 if a stored number is stale")
    rp.add_argument("--only", action="append", metavar="PAGE", help="only this page (repeatable): "
                    "lab_stand, stern_bearing, lugre, bifurcation")
    rp.add_argument("--out", default="runs/report", help="where the runs go, reused by the same code "
                    "(default: runs/report)")
    rp.set_defaults(func=_cmd_report)
    return p


def main(argv=None) -> int:
    """Entry point of the ``rig`` command: 0 done, 2 bad input (nothing ran), 3 a run that
    started but failed (diverged, solver stopped; the message says when and why), 130 Ctrl-C."""
    argv = sys.argv[1:] if argv is None else list(argv)
    try:   # Ctrl-C while the libraries load or a run is set up, too
        args = build_parser(command_of(argv)).parse_args(argv)
        from models.parameters import ParameterError
        from rig.run import RunFailed

        try:
            return args.func(args)
        except ParameterError as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
        except RunFailed as e:
            print(f"error: {e}", file=sys.stderr)
            return 3
        finally:
            if argv is None:   # the command's process ends: its workers stop here (a caller's stay)
                _stop_workers()
    except KeyboardInterrupt:
        print("\ninterrupted; nothing written", file=sys.stderr)
        return 130
    except BrokenPipeError:   # `rig ... | head`: the reader left; no traceback
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


def _stop_workers() -> None:
    """Stop the local Dask cluster of a sweep here, where a Ctrl-C is caught (at exit it would
    print a traceback and leave exit status 0)."""
    if "rig.sweep" in sys.modules:
        try:
            sys.modules["rig.sweep"].close_local_cluster()
        except KeyboardInterrupt:
            print("\ninterrupted while the workers stopped; what was written is kept", file=sys.stderr)
            raise SystemExit(130) from None
