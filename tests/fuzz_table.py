"""A generated table of bad inputs -- command lines of all three rigs and ``rig fit``, and
API calls -- and the harness that tries one and says what happened.

Every case must be refused before any simulation: exit 2 (CLI) or a ``ParameterError`` (API)
with a message naming the input, no traceback, no hang, and no file created, changed or
removed. ``tests/test_fuzz.py`` asserts it for every case; ``tests/benchmarks/fuzz_counts.py``
prints the counts by outcome.
"""
from __future__ import annotations

import contextlib
import io
import math
import os
import signal
import traceback
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

import numpy as np

from models.parameters import ParameterError

#: Parameters per rig whose every bad value is tried; other experiments get a sample.
FULL = ("case4", "shaft-run", "lugre-run")
BAD_TEXT = ("nan", "inf", "-inf", "abc", "1e400", "", "0x")
TIMEOUT_S = 10.0


class Ran(Exception):
    """A simulation started: the bad input was not refused up front."""


class Hang(Exception):
    """The case did not finish within :data:`TIMEOUT_S`."""


@dataclass
class Case:
    """One bad input: a command line (``argv``) or an API call (``call``), the words of which
    one must appear in the message, and the files it needs (name -> text, bytes, or None for
    a folder) in its working directory."""

    label: str
    argv: list | None = None
    call: object = None
    names: tuple = ()
    files: dict = field(default_factory=dict)
    may_run: bool = False   # an in-range value: reaching the solve is fine, crashing before it is not


#: A file content that makes a named pipe (a reader that opens it would block).
FIFO = "<fifo>"


@dataclass
class Outcome:
    """What a case did: ``kind`` is ok | traceback | hang | ran | wrong-exit | unnamed | files."""

    kind: str
    detail: str = ""


def _bad_values(par, i: int = 0, n_text: int = len(BAD_TEXT)) -> list[str]:
    """Values outside ``par``'s range as text: ``n_text`` of the non-numbers and non-finite
    values (taken in turn from the ``i``-th), and the values just past each end."""
    vals = [BAD_TEXT[(i + j) % len(BAD_TEXT)] for j in range(n_text)]
    if math.isfinite(par.low):
        vals.append(f"{par.low:.17g}" if par.low_open else f"{par.low - max(1.0, abs(par.low)):.17g}")
    if math.isfinite(par.high):
        vals.append(f"{par.high:.17g}" if par.high_open else f"{par.high + max(1.0, abs(par.high)):.17g}")
    return vals


def cli_cases() -> list[Case]:
    """Bad ``rig`` command lines: settings, durations, files, names, outputs, ``rig fit``."""
    from rig import experiments

    cases = []
    exps = experiments.all_experiments()
    for name, exp in exps.items():
        params, options = exp.parameters(), exp.options()
        keys = list(params) if name in FULL else list(params)[:: max(1, len(params) // 3)]
        for i, key in enumerate(keys):
            par = params.parameter(key)
            for val in _bad_values(par, i, 3 if name in FULL else 1):
                cases.append(Case(f"{name} {key}={val}", ["run", name, "--set", f"{key}={val}", "--out", "out"],
                                  names=(key,)))
        cases.append(Case(f"{name} unknown", ["run", name, "--set", "zz_nope=1", "--out", "out"], names=("zz_nope",)))
        cases.append(Case(f"{name} no =", ["run", name, "--set", "k1", "--out", "out"], names=("k1",)))
        for opt in options:
            cases.append(Case(f"{name} {opt}=bogus", ["run", name, "--set", f"{opt}=bogus", "--out", "out"],
                              names=(opt,)))
        if "h" in params and "sample_rate" in params and exp.rig != "lugre":   # in range, but no whole number
            # of steps per sample: every point of a study would fail alike, so it is refused before the
            # first (the LuGre rig's fixed step is made to divide the sample period, with a note)
            cases.append(Case(f"{name} h=9e-4", ["run", name, "--set", "h=9e-4", "--out", "out"], names=("h",)))
        durations = ("0", "-1", "nan", "inf", "1e9", "abc") if exp.default_duration else ("1",)
        for d in durations:
            cases.append(Case(f"{name} --duration {d}", ["run", name, "--duration", d, "--out", "out"],
                              names=("duration",)))
        if name in FULL:
            cases += _file_cases(name)
    cases += [
        Case("run nothing", ["run", "--out", "out"], names=("experiment",)),
        Case("run unknown", ["run", "case44", "--out", "out"], names=("case44",)),
        Case("run --all --group", ["run", "--all", "--group", "nope", "--out", "out"], names=("nope",)),
        Case("run --group w/o --all", ["run", "case4", "--group", "lugre", "--out", "out"], names=("--group",)),
        Case("run names and --all", ["run", "case4", "--all", "--out", "out"], names=("--all",)),
        Case("show unknown", ["show", "casex"], names=("casex",)),
        Case("show bad set", ["show", "case4", "--set", "k1=-1"], names=("k1",)),
        Case("compare missing", ["compare", "nope1", "nope2", "--out", "out"], names=("nope1",)),
        Case("compare one", ["compare", "nope1", "--out", "out"], names=("nope1", "two")),
        Case("view missing", ["view", "nope1"], names=("nope1",)),
        Case("bad port", ["run", "case4", "--viewer", "live", "--port", "0", "--out", "out"], names=("port",)),
        Case("bad subcommand", ["frobnicate"], names=("frobnicate",)),
    ]
    cases += cross_cases()
    cases += fit_cases()
    cases += new_command_cases()
    from fuzz_table_inputs import fit_cases_degenerate, input_cases  # the classes of issue 21

    cases += input_cases() + fit_cases_degenerate(_csv)
    if os.geteuid() == 0:  # root writes into read-only folders: the EACCES test stands in for these
        cases = [c for c in cases if "read-only" not in c.label]
    return cases


def _file_cases(name: str) -> list[Case]:
    """``--params`` files that are missing, malformed or hold bad values; outputs that are not
    usable folders."""
    run = ["run", name]
    toml = {"missing": None, "bad toml": "k1 = [", "bad key": "zzz = 1\n", "bad value":
            "[parameters]\nm = -1.0\n", "bad name": "[parameters]\nzz_nope = 1.0\n",
            "bad option": "[options]\nzz_opt = 'x'\n", "no value": "[parameters]\nm = {source = 'x'}\n",
            "binary": b"\xff\xfe\x00\x01"}
    cases = []
    for label, text in toml.items():
        files = {} if text is None else {"p.toml": text}
        cases.append(Case(f"{name} --params {label}", [*run, "--params", "p.toml", "--out", "out"],
                          names=("p.toml",), files=files))
    long_name = "x" * 300
    cases += [
        Case(f"{name} --out is a file", [*run, "--out", "afile"], names=("afile",), files={"afile": "keep me"}),
        Case(f"{name} --out under a file", [*run, "--out", "afile/sub"], names=("afile",), files={"afile": "keep"}),
        Case(f"{name} --out run folder is a file", [*run, "--out", "out"], names=(name,),
             files={"out": None, f"out/{name}": "keep me"}),
        Case(f"{name} --out name too long", [*run, "--out", long_name], names=("x" * 40,)),
        Case(f"{name} --out read-only", [*run, "--out", "ro/out"], names=("ro",), files={"ro": 0o555}),
        Case(f"{name} show --save to a folder", ["show", name, "--save", "adir"], names=("adir",),
             files={"adir": None}),
        Case(f"{name} show --save under a file", ["show", name, "--save", "afile/p.toml"], names=("afile",),
             files={"afile": "keep"}),
        Case(f"{name} show --save read-only", ["show", name, "--save", "ro/p.toml"], names=("ro",),
             files={"ro": 0o555}),
    ]
    return cases


def cross_cases() -> list[Case]:
    """Values each in range whose combination is not (ordered ranges, counts, steps)."""
    c = [("lugre-run", "Fs=0.01"), ("lugre-transient", "Fs=0.01"), ("lugre-breakaway", "rate_min=1e6"),
         ("lugre-breakaway", "n_rates=2.5"), ("lugre-linings", "Omega_min=100"), ("lugre-linings", "n_speeds=2.5"),
         ("frame-mode-sweep", "mode_min_hz=1900"), ("frame-mode-sweep", "mode_count=2.5"),
         ("lugre-run", "dt_out=100"), ("case4", "sample_rate=10.5"), ("case4", "sample_rate=3000"),
         ("case4", "sensor_rate=3000")]
    alias = {"dt_out": "sample_rate", "sensor_rate": "sample_rate"}   # an alias's error names the parameter
    return [Case(f"{n} {s} (cross)", ["run", n, "--set", s, "--out", "out"],
                 names=(alias.get(s.split("=")[0], s.split("=")[0]),)) for n, s in c]


def new_command_cases() -> list[Case]:
    """``rig sweep``, ``rig calibrate``, ``rig report`` and ``--scheduler``: bad ranges, names,
    bounds, targets, addresses."""
    sweep = ["sweep", "case4", "--duration", "1", "--out", "out"]
    cal = ["calibrate", "case3", "--duration", "2", "--out", "out"]
    c = [
        ("sweep step 0", [*sweep, "--param", "k1=83:88:0"], ("k1",)),
        ("sweep inverted", [*sweep, "--param", "k1=88:83:1"], ("k1",)),
        ("sweep nan", [*sweep, "--param", "k1=nan,1"], ("k1",)),
        ("sweep unknown", [*sweep, "--param", "zz_nope=1,2"], ("zz_nope",)),
        ("sweep other rig", [*sweep, "--param", "k_nl=1,2"], ("k_nl",)),   # the stern bearing's
        ("sweep out of range", [*sweep, "--param", "m=-1,1"], ("m",)),
        ("sweep too many", [*sweep, "--param", "k1=83:88:0.0001"], ("points",)),
        ("sweep no =", [*sweep, "--param", "k1"], ("k1",)),
        ("sweep workers 0", [*sweep, "--param", "k1=83,84", "--workers", "0"], ("workers",)),
        ("sweep zip lengths", [*sweep, "--param", "k1=83,84", "--param", "c1=0.1,0.2,0.3", "--zip"], ("zip",)),
        ("sweep bad scheduler", [*sweep, "--param", "k1=83,84", "--scheduler", "localhost"], ("localhost",)),
        ("sweep unknown experiment", ["sweep", "case44", "--param", "k1=1,2", "--out", "out"], ("case44",)),
        ("run bad scheduler", ["run", "case4", "--scheduler", "tcp://h", "--out", "out"], ("tcp://h",)),
        ("calibrate no target", [*cal, "--free", "m_s"], ("target",)),
        ("calibrate unknown target", [*cal, "--target", "zz_hz=4", "--free", "m_s"], ("zz_hz",)),
        ("calibrate bad target value", [*cal, "--target", "block_dominant_hz=abc", "--free", "m_s"],
         ("block_dominant_hz",)),
        ("calibrate unknown free", [*cal, "--target", "block_dominant_hz=4", "--free", "zz_nope"], ("zz_nope",)),
        ("calibrate bound outside range", [*cal, "--target", "block_dominant_hz=4", "--free", "m_s=-1:1"], ("m_s",)),
        ("calibrate reversed bound", [*cal, "--target", "block_dominant_hz=4", "--free", "m_s=0.3:0.1"], ("m_s",)),
        ("calibrate missing recording", [*cal, "--recording", "nope.csv", "--free", "m_s"], ("nope.csv",)),
        ("report unknown page", ["report", "--check", "--only", "zz_page"], ("zz_page",)),
    ]
    return [Case(label, argv, names=names) for label, argv, names in c]


def _csv(rows) -> str:
    return "v,F\n" + "".join(f"{a},{b}\n" for a, b in rows)


def fit_cases() -> list[Case]:
    """Bad ``rig fit`` inputs: files, columns, values, outputs (the input itself among them)."""
    good = _csv([(0.01 * (i + 1), 0.3 + 0.2 * math.exp(-((0.01 * (i + 1)) / 0.05) ** 2)) for i in range(30)])
    files = {"missing": None, "empty": "", "header only": "v,F\n", "no header names": "a,b\n1,2\n3,4\n",
             "text": _csv([(1, "x")] * 6), "nan": _csv([(0.1, "nan")] * 6), "inf": _csv([("inf", 1)] * 6),
             "short rows": "v,F\n1\n2\n3\n4\n5\n", "too few": _csv([(0.1, 1), (0.2, 1)]),
             "all zero v": _csv([(0, 1)] * 10), "binary": b"\x00\xff\x10\x00",
             "1e400": _csv([("1e400", 1)] * 6), "a folder": None}
    cases = []
    for label, text in files.items():
        f = {} if label == "missing" else {"d.csv": None} if label == "a folder" else {"d.csv": text}
        cases.append(Case(f"fit {label}", ["fit", "d.csv", "--out", "out"], names=("d.csv",), files=f))
    for cols in ("v", "v,F,G", ",F", "v,nope", "speed,F"):
        cases.append(Case(f"fit --columns {cols}", ["fit", "d.csv", "--columns", cols, "--out", "out"],
                          names=(cols.split(",")[-1] or cols, cols), files={"d.csv": good}))
    cases += [
        Case("fit --out is the input", ["fit", "d.csv", "--out", "d.csv"], names=("d.csv",), files={"d.csv": good}),
        Case("fit --out is a file", ["fit", "d.csv", "--out", "afile"], names=("afile",),
             files={"d.csv": good, "afile": "keep"}),
        Case("fit --out under a file", ["fit", "d.csv", "--out", "afile/x"], names=("afile",),
             files={"d.csv": good, "afile": "keep"}),
        Case("fit --out too long", ["fit", "d.csv", "--out", "y" * 300], names=("y" * 40,), files={"d.csv": good}),
        Case("fit --out read-only", ["fit", "d.csv", "--out", "ro/fit"], names=("ro",),
             files={"d.csv": good, "ro": 0o555}),
        Case("fit --out holds the input", ["fit", "out/d.csv", "--out", "out"], names=("out",),
             files={"out": None, "out/d.csv": good}),
    ]
    return cases


# --- API calls -----------------------------------------------------------------------------

def _stern_calls():
    from models import kbm_averaging, stern_bearing, stern_bearing_ref

    p = {**stern_bearing.paper_parameters(), "k_nl": 0.0}
    sb, all_ = stern_bearing, stern_bearing.MODEL_KEYS
    linear = tuple(n for n in all_ if n != "v_b")
    reads = {sb.equilibrium: ("m", "k", "k1", "k2", "theta_deg", "F", "k_nl", "mu"), sb.eigenvalues: linear,
             sb.state_matrix: linear, sb.max_real_part: linear, sb.critical_mu: linear[:-1],
             sb.critical_mu_closed_form: ("m", "k", "k1", "k2", "theta_deg", "c1", "c2"),
             kbm_averaging.kbm_amplitudes: all_, stern_bearing_ref.simulate: all_}
    extra = {stern_bearing_ref.simulate: {"z0": [0.0, 0.0, 0.0, 0.0], "t_end": 1.0},
             kbm_averaging.kbm_amplitudes: {"t_end": 1.0}}
    bad = {"m": (-1.0, 0.0, math.nan), "k": (-1.0, math.inf), "k1": (0.0, math.nan), "k2": (-5.0, math.inf),
           "theta_deg": (90.0, 0.0, -10.0, math.nan), "c1": (-1.0, math.nan), "c2": (-1.0, math.inf),
           "v_b": (0.0, math.nan), "F": (-1.0, math.inf), "k_nl": (math.nan, -1e9), "mu": (-0.1, math.inf)}
    cases = []
    for f, names in reads.items():
        for name in names:
            for val in bad[name]:
                cases.append(Case(f"{f.__module__}.{f.__name__}({name}={val})",
                                  call=partial(f, {**p, name: val}, **extra.get(f, {})), names=(name,)))
    for label, over, names in [("z0 nan", {"z0": [math.nan, 0, 0, 0]}, ("z0",)),
                               ("z0 short", {"z0": [0.0]}, ("z0",)),
                               ("t_end nan", {"z0": [0, 0, 0, 0], "t_end": math.nan}, ("t_end",)),
                               ("t_end -1", {"z0": [0, 0, 0, 0], "t_end": -1.0}, ("t_end",)),
                               ("dt_out 0", {"z0": [0, 0, 0, 0], "t_end": 1.0, "dt_out": 0.0}, ("dt_out",))]:
        cases.append(Case(f"stern_bearing_ref.simulate {label}",
                          call=lambda a={"t_end": 1.0, **over}: stern_bearing_ref.simulate(p, **a), names=names))
    # tolerances, iteration caps and t_end of the iterative routines: issue 7 item 4 (not here)
    for label, over, names in [("dx0 nan", {"dx0": math.nan}, ("dx0",)),
                               ("variant", {"variant": "bogus"}, ("variant",))]:
        cases.append(Case(f"kbm_amplitudes {label}", call=lambda a=over: kbm_averaging.kbm_amplitudes(p, **a),
                          names=names))
    return cases


def _rig_calls():
    from models.drive_programs import Constant
    from models.lab_stand import Programs, lab_stand_options, machine_driven_chain_table1
    from rig.lab_stand import rig as lab
    from rig.lugre import rig as lug
    from rig.stern_bearing import rig as stern

    lp, sp, up = machine_driven_chain_table1(), stern.parameters(), lug.parameters()
    sims = {"lab_stand": (lab.simulate, lp), "stern_bearing": (stern.simulate, sp), "lugre": (lug.simulate, up)}
    cases = []
    for rig_name, (sim, p) in sims.items():
        for label, kw, names in [("params=dict", {"params": dict(p)}, ("params",)),
                                 ("params=None", {"params": None}, ("params",)),
                                 ("params=3", {"params": 3}, ("params",)),
                                 ("options=dict", {"params": p, "options": {"x": 1}}, ("options",)),
                                 ("duration=0", {"params": p, "duration": 0.0}, ("duration",)),
                                 ("duration=-1", {"params": p, "duration": -1.0}, ("duration",)),
                                 ("duration=nan", {"params": p, "duration": math.nan}, ("duration",)),
                                 ("duration=inf", {"params": p, "duration": math.inf}, ("duration",)),
                                 ("duration='x'", {"params": p, "duration": "x"}, ("duration",))]:
            cases.append(Case(f"{rig_name}.simulate {label}", call=lambda s=sim, kw=kw: s(**kw), names=names))
    nan_belt = Programs(belt=Constant(math.nan), rotor=Constant(0.0))
    nan_rotor = Programs(belt=Constant(0.01), rotor=Constant(math.inf))
    opts = lab_stand_options()
    cases += [
        Case("lab_stand.simulate NaN belt program", call=lambda: lab.simulate(lp, opts, 0.5, programs=nan_belt),
             names=("belt",)),
        Case("lab_stand.simulate inf rotor program", call=lambda: lab.simulate(lp, opts, 0.5, programs=nan_rotor),
             names=("rotor",)),
        Case("lab_stand.simulate programs=3", call=lambda: lab.simulate(lp, opts, 0.5, programs=3),
             names=("programs",)),
        Case("lab_stand.simulate state0 NaN", call=lambda: lab.simulate(lp, opts, 0.5, state0=[math.nan] * 10),
             names=("state0",)),
        Case("lab_stand.simulate state0 short", call=lambda: lab.simulate(lp, opts, 0.5, state0=[0.0]),
             names=("state0",)),
        Case("stern.simulate release NaN", call=lambda: stern.simulate(sp, None, 1.0, release=(math.nan, 0.0)),
             names=("release",)),
        Case("stern.simulate start NaN", call=lambda: stern.simulate(sp, None, 1.0, start=(0, math.nan, 0, 0)),
             names=("start",)),
        Case("stern.simulate start short", call=lambda: stern.simulate(sp, None, 1.0, start=(0.0,)),
             names=("start",)),
        Case("lugre.simulate_model h=0", call=lambda: _lugre_model(lug, h=0.0), names=("h",)),
        Case("lugre.simulate_model h=nan", call=lambda: _lugre_model(lug, h=math.nan), names=("h",)),
        Case("lugre.simulate_model dt_out=0", call=lambda: _lugre_model(lug, dt_out=0.0), names=("dt_out",)),
        Case("lugre.simulate_model dt_out=-1", call=lambda: _lugre_model(lug, dt_out=-1.0), names=("dt_out",)),
        Case("lugre.simulate_model rtol=0", call=lambda: _lugre_model(lug, solver="DOPRI5", rtol=0.0),
             names=("rtol",)),
        Case("lugre.simulate_model z0=nan", call=lambda: _lugre_model(lug, z0=math.nan), names=("z0",)),
        Case("lugre.simulate_model solver", call=lambda: _lugre_model(lug, solver="Euler"), names=("solver",)),
        Case("lugre.simulate_model duration nan", call=lambda: _lugre_model(lug, duration=math.nan),
             names=("duration",)),
    ]
    return cases


def _lugre_model(lug, **kw):
    friction, body, drive = lug.model_of(lug.parameters(), lug.run_options())
    args = {"duration": 0.5, **kw}
    return lug.simulate_model(friction, body, drive, **args)


def _model_calls():
    from models import friction_fit, lugre
    from models.lab_stand import machine_driven_chain_table1
    from models.lugre_oscillator import Drive, Oscillator

    p = machine_driven_chain_table1()
    v = np.linspace(0.01, 0.3, 20)
    F = 0.3 + 0.2 * np.exp(-(v / 0.05) ** 2)
    cases = [Case(f"updated({k}={val!r})", call=lambda k=k, val=val: p.updated({k: val}), names=(k,))
             for k in ("k1", "m", "mu0", "omega_un")
             for val in (10 ** 400, math.nan, math.inf, -math.inf, "abc", None, [1.0, 2.0], "1e400", complex(1, 1))]
    cases += [Case(f"updated(zz={1})", call=lambda: p.updated(zz=1), names=("zz",))]
    for k in ("sigma0", "sigma1", "sigma2", "Fc", "Fs", "vs"):
        base = dict(sigma0=1e5, sigma1=300.0, sigma2=0.4, Fc=1.0, Fs=1.5, vs=0.01)
        for val in (math.nan, -1.0, math.inf):
            cases.append(Case(f"LuGre({k}={val})", call=lambda a={**base, k: val}: lugre.LuGre(**a), names=(k,)))
    for label, call, names in [
            ("fit v nan", lambda: friction_fit.fit_stribeck(np.r_[v, np.nan], np.r_[F, 1.0]), ("NaN",)),
            ("fit shapes", lambda: friction_fit.fit_stribeck(v, F[:-1]), ("F",)),
            ("fit too few", lambda: friction_fit.fit_stribeck(v[:3], F[:3]), ("point",)),
            ("fit p0 nan", lambda: friction_fit.fit_stribeck(v, F, p0=[math.nan, 1, 1, 0]), ("p0",)),
            ("fit p0 short", lambda: friction_fit.fit_stribeck(v, F, p0=[1.0]), ("p0",)),
            ("fit max_iter 0", lambda: friction_fit.fit_stribeck(v, F, max_iter=0), ("max_iter",)),
            ("fit tol nan", lambda: friction_fit.fit_stribeck(v, F, tol=math.nan), ("tol",)),
            ("fit tol -1", lambda: friction_fit.fit_stribeck(v, F, tol=-1.0), ("tol",)),
            ("Oscillator m=-1", lambda: Oscillator.mass_spring(-1.0, 1.0, 0.1), ("m",)),
            ("Oscillator j=nan", lambda: Oscillator.shaft(math.nan, 0.1, 1.0, 0.1), ("j",)),
            ("Drive kind", lambda: Drive("bogus"), ("bogus",)),
            ("Drive Omega nan", lambda: Drive("pull", Omega=math.nan), ("Omega",))]:
        cases.append(Case(label, call=call, names=names))
    return cases


def api_cases() -> list[Case]:
    """Bad calls of the public functions: models, the three rigs' ``simulate``, the fit."""
    return _stern_calls() + _rig_calls() + _model_calls()


# --- the harness ---------------------------------------------------------------------------

def _snapshot(root: Path) -> dict:
    """Every path under ``root`` with its kind, size and content digest (files)."""
    import hashlib

    snap = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for d in dirnames:
            snap[os.path.relpath(os.path.join(dirpath, d), root)] = "dir"
        for f in filenames:
            full = os.path.join(dirpath, f)
            if os.path.islink(full):
                snap[os.path.relpath(full, root)] = "link:" + os.readlink(full)
                continue
            if not os.path.isfile(full):   # a named pipe: opening it would block
                snap[os.path.relpath(full, root)] = "special"
                continue
            with open(full, "rb") as fh:
                snap[os.path.relpath(full, root)] = hashlib.sha1(fh.read()).hexdigest()
    return snap


def _make_files(root: Path, files: dict) -> None:
    for rel, content in files.items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        if content is None:
            path.mkdir(exist_ok=True)
        elif content == FIFO:
            os.mkfifo(path)
        elif isinstance(content, int):  # a folder with these permissions
            path.mkdir(exist_ok=True)
            path.chmod(content)
        else:
            path.write_bytes(content if isinstance(content, bytes) else content.encode())


@contextlib.contextmanager
def _deadline(seconds: float):
    def alarm(signum, frame):
        raise Hang(f"no answer within {seconds:g} s")
    old = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def _no_simulation(*a, **k):
    raise Ran("a simulation started")


@contextlib.contextmanager
def guard():
    """Make any start of a simulation raise :class:`Ran` (building the Exudyn system, or the
    skeleton's solve, is where every run of the rigs begins; the scipy-based studies are held to
    :data:`TIMEOUT_S`)."""
    import rig.engine
    import rig.lab_stand.rig
    import rig.simulate

    # the LuGre and stern-bearing builders import new_system from rig.engine when they build
    saved = [(rig.engine, "new_system", rig.engine.new_system),
             (rig.simulate, "solve", rig.simulate.solve),
             (rig.lab_stand.rig, "new_system", rig.lab_stand.rig.new_system)]
    for mod, name, _ in saved:
        setattr(mod, name, _no_simulation)
    try:
        yield
    finally:
        for mod, name, value in saved:
            setattr(mod, name, value)


def try_case(case: Case, root: Path) -> Outcome:
    """Run ``case`` in the empty folder ``root`` (made its working directory) and judge it."""
    from rig import cli

    root.mkdir(parents=True, exist_ok=True)
    _make_files(root, case.files)
    before = _snapshot(root)
    out, err = io.StringIO(), io.StringIO()
    cwd = os.getcwd()
    os.chdir(root)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), _deadline(TIMEOUT_S):
            try:
                if case.argv is not None:
                    code = cli.main(case.argv)
                    message = err.getvalue()
                else:
                    case.call()
                    return Outcome("wrong-exit", "no error raised")
            except SystemExit as e:
                code, message = e.code, err.getvalue()
            except ParameterError as e:
                if case.argv is not None:
                    raise
                code, message = 2, str(e)
    except Ran:
        if not case.may_run:
            return Outcome("ran", "a simulation started")
        code, message = "reached the solve", ""
    except Hang as e:
        return Outcome("hang", str(e))
    except BaseException as e:  # noqa: BLE001 - anything else is a traceback
        return Outcome("traceback", f"{type(e).__name__}: {e}"[:300] + " @ " +
                       traceback.extract_tb(e.__traceback__)[-1].filename.split("friction")[-1])
    finally:
        os.chdir(cwd)
        for rel, content in case.files.items():  # read-only folders: make them removable
            if isinstance(content, int):
                (root / rel).chmod(0o755)
    after = _snapshot(root)
    if after != before:
        new = sorted(set(after) - set(before))
        gone = sorted(set(before) - set(after))
        changed = sorted(k for k in set(before) & set(after) if before[k] != after[k])
        return Outcome("files", f"new {new[:4]} gone {gone[:4]} changed {changed[:4]}")
    if code == "reached the solve":
        return Outcome("ok", code)
    if code != 2:
        return Outcome("wrong-exit", f"exit {code}: {message.strip()[-200:]}")
    if "Traceback" in message:
        return Outcome("traceback", message[-300:])
    lines = [ln for ln in message.strip().splitlines() if ln.strip()]
    if not any(n.lower() in message.lower() for n in case.names):
        return Outcome("unnamed", message.strip()[-200:])
    if case.argv is not None and len([ln for ln in lines if "error" in ln]) != 1:
        return Outcome("unnamed", f"not one error line: {message.strip()[-200:]}")
    return Outcome("ok")
