"""The fuzz table's classes of issue 21, generated like the rest (``tests/fuzz_table.py``):
parameter files of the wrong shape, units, recordings, output paths of every command,
in-range extremes, damaged run folders and recordings, work beyond the stated limits.

Every case is refused before any simulation, except the in-range extremes (``may_run``):
a value inside its allowed range may run (the harness stops it where the solve would start),
but whatever comes before the solve must refuse it cleanly or pass, never crash or hang.
"""
from __future__ import annotations

import json
import math

import numpy as np
from fuzz_table import FIFO, FULL, Case

TINY, HUGE = 1e-300, 1e300


def _params_files(name: str, exp) -> list[Case]:
    """Parameter files of the wrong shape, wrong types, wrong units, or not files at all."""
    params, options = exp.parameters(), exp.options()
    first = next(iter(params))
    opt = next(iter(options), None)
    files = {"bool value": f"[parameters]\n{first} = true\n", "text value": f'[parameters]\n{first} = "1.0"\n',
             "array value": f"[parameters]\n{first} = [1.0]\n", "date value": f"[parameters]\n{first} = 1979-05-27\n",
             "nested value": f"[parameters]\n{first} = {{ value = {{ value = 1.0 }} }}\n",
             "entry key": f'[parameters]\n{first} = {{ value = 1.0, colour = "red" }}\n',
             "bool in table": f"[parameters]\n{first} = {{ value = false }}\n",
             "parameters = 5": "parameters = 5\n", "options list": 'options = ["full"]\n',
             "set number": "set = 5\n", "note table": "[note]\nx = 1\n",
             "deep nesting": f"[parameters]\n{first} = " + "[" * 3000 + "]" * 3000 + "\n",
             "too large": "# " + "x" * (1 << 20) + "\n", "not utf-8": b"[parameters]\nm = 1.0 # \xe9\n",
             "named pipe": FIFO, "a folder": None}
    if opt is not None:
        files["option number"] = f"[options]\n{opt} = 1\n"
    cases = [Case(f"{name} --params {label}", ["run", name, "--params", "p.toml", "--out", "out"],
                  names=("p.toml",), files={"p.toml": text}) for label, text in files.items()]
    cases.append(Case(f"{name} --params /dev/zero", ["run", name, "--params", "/dev/zero", "--out", "out"],
                      names=("/dev/zero",)))
    return cases


def _other_unit(unit: str) -> str:
    """A unit of another quantity than ``unit``."""
    return "m" if unit in ("kg",) else "kg"


def _unit_cases(name: str, exp) -> list[Case]:
    """Values given in a unit that is unknown, of another quantity, or not text; angles kept
    apart from rates (Hz for rad/s)."""
    params = exp.parameters()
    cases = []
    for i, key in enumerate(params):
        unit = params.parameter(key).unit
        value = params[key] if params[key] != 0 else 1.0
        for label, given in (("unknown unit", '"blorg"'), ("another quantity", f'"{_other_unit(unit)}"'),
                             ("unit a number", "5"))[: 3 if i % 4 == 0 else 1]:
            text = f"[parameters]\n{key} = {{ value = {value!r}, unit = {given} }}\n"
            cases.append(Case(f"{name} {key} {label}", ["show", name, "--params", "p.toml"], names=("p.toml", key),
                              files={"p.toml": text}))
        if unit == "rad/s":
            text = f'[parameters]\n{key} = {{ value = {value!r}, unit = "Hz" }}\n'
            cases.append(Case(f"{name} {key} in Hz", ["show", name, "--params", "p.toml"], names=("p.toml", key),
                              files={"p.toml": text}))
    return cases


def _extremes(name: str, exp) -> list[Case]:
    """Every parameter at the ends of its allowed range (a tiny positive value for an open 0,
    1e300 for an open infinity): refused before the solve, or run (``may_run``)."""
    params, cases = exp.parameters(), []
    for key in params:
        p = params.parameter(key)
        ends = [p.low if not p.low_open and math.isfinite(p.low) else (TINY if p.low == 0 else None),
                p.high if not p.high_open and math.isfinite(p.high) else (HUGE if math.isinf(p.high) else None)]
        for v in ends:
            if v is None or v == p.value or (p.whole and v != round(v)):
                continue
            cases.append(Case(f"{name} {key}={v:g} (in range)", ["run", name, "--set", f"{key}={v!r}", "--out", "out"],
                              names=(key,), may_run=True))
    return cases


#: The issue's in-range examples that must be refused before the run (not merely reach it).
EARLY = [("case4", ["r=1e-9"], ("r",)), ("case4", ["a=1e308"], ("a",)), ("case4", ["sensor_rate=10"], ("sensor_rate",)),
         ("shaft-run", ["sample_period=1"], ("sample_period",)), ("lugre-run", ["m=1e-9"], ("m",)),
         ("lugre-run", ["sigma0=1e12"], ("sigma0",)), ("lugre-run", ["solver=DOPRI5", "sigma0=1e9"], ("sigma0",)),
         ("case4", ["b=1"], ("b",)), ("case4", ["k2=0", "k3=0"], ("k2",)), ("case4", ["r=1e200"], ("r",))]


def _early_cases() -> list[Case]:
    cases = [Case(f"{n} {' '.join(s)} (early)", ["run", n, *[a for x in s for a in ("--set", x)], "--out", "out"],
                  names=names) for n, s, names in EARLY]
    return cases + [
        Case("lugre-run dt_out=1e-9 --duration 1 (size)", ["run", "lugre-run", "--set", "dt_out=1e-9", "--duration",
                                                           "1", "--out", "out"], names=("dt_out",)),
        Case("case4 h=1e-6 100 s (steps)", ["run", "case4", "--set", "h=1e-6", "--duration", "100", "--out", "out"],
             names=("h =",)),
        Case("case4 20 kHz 3600 s (samples)", ["run", "case4", "--set", "sample_rate=20000", "--set", "h=5e-5",
                                               "--duration", "3600", "--out", "out"], names=("sample_rate",)),
        Case("sweep 1e12 points", ["sweep", "case4", "--param", "k1=1:1000000:1", "--param", "k2=1:1000000:1",
                                   "--out", "out"], names=("points",)),
        Case("run unreachable scheduler", ["run", "case4", "--scheduler", "tcp://127.0.0.1:9", "--out", "out"],
             names=("tcp://127.0.0.1:9",)),
        Case("sweep unreachable scheduler", ["sweep", "case4", "--param", "k1=83,84", "--scheduler",
                                             "tcp://127.0.0.1:9", "--out", "out"], names=("tcp://127.0.0.1:9",)),
    ]


def _duplicates() -> list[Case]:
    cal = ["calibrate", "case3", "--free", "m_s", "--out", "out"]
    cases = [Case(f"{n} --set twice", ["run", n, "--set", f"{k}=1", "--set", f"{k}=2", "--out", "out"], names=(k,))
             for n, k in (("case4", "k1"), ("shaft-run", "k1"), ("lugre-run", "m"))]
    return cases + [
        Case("calibrate --target twice", [*cal, "--target", "block_dominant_hz=4", "--target", "block_dominant_hz=5"],
             names=("block_dominant_hz",)),
        Case("sweep --param twice", ["sweep", "case4", "--param", "k1=83,84", "--param", "k1=85,86", "--out", "out"],
             names=("--param",))]


def _recording(n: int, dt: float, f, column: str = "laser_block_m") -> str:
    return f"time_s,{column}\n" + "".join(f"{i * dt:.6f},{f(i * dt):.9g}\n" for i in range(n))


def _recording_cases() -> list[Case]:
    """``rig calibrate --recording`` files it cannot use: too short, too coarse, constant, not
    uniform, not numbers, not files."""
    wave = lambda t: 1e-3 * math.sin(2 * math.pi * 4 * t)  # noqa: E731 - a 4 Hz stick-slip-like signal
    files = {"constant": _recording(5000, 1e-3, lambda t: 1e-3), "20 rows": _recording(20, 1e-3, wave),
             "0.2 s": _recording(200, 1e-3, wave), "10 Hz": _recording(100, 0.1, wave),
             "within the laser noise": _recording(5000, 1e-3, lambda t: 1e-7 * math.sin(50 * t)),
             "not uniform": "time_s,laser_block_m\n0,0\n0.001,1e-3\n0.5,0\n0.501,1e-3\n" * 1,
             "nan": _recording(5000, 1e-3, lambda t: math.nan), "text": "time_s,laser_block_m\n0,a\n1,b\n",
             "one column": "time_s\n" + "".join(f"{i / 1000}\n" for i in range(5000)), "empty": "",
             "no header": "".join(f"{i / 1000},{wave(i / 1000)}\n" for i in range(5000)),
             "three columns": "t,a,b\n" + "".join(f"{i / 1000},1,2\n" for i in range(5000)),
             "binary": b"\x00\xff\x10\x00" * 10, "named pipe": FIFO, "a folder": None}
    cal = ["calibrate", "case3", "--free", "m_s", "--out", "out"]
    cases = [Case(f"calibrate --recording {label}", [*cal, "--recording", "r.csv"], names=("r.csv",),
                  files={"r.csv": text}) for label, text in files.items()]
    cases.append(Case("calibrate --recording damaged parquet", [*cal, "--recording", "r.parquet"],
                      names=("r.parquet",), files={"r.parquet": b"PAR1" + b"\x00" * 64}))
    return cases


def _path_cases() -> list[Case]:
    """Every command's --out through the one output check: files on the way, /proc, too long."""
    long_name = "z" * 300
    cmds = {"sweep": ["sweep", "case4", "--param", "k1=83,84", "--duration", "1"],
            "calibrate": ["calibrate", "case3", "--target", "linearized_eigenfrequency_1_hz=4", "--free", "m_s",
                          "--budget", "4", "--initial", "1"],
            "fit": ["fit", "d.csv"], "compare": ["compare", "run1", "run2"],
            "report": ["report", "--check", "--only", "lab_stand"], "show": ["show", "case4"]}
    keep = {"afile": "keep"}
    cases = []
    for label, argv in cmds.items():
        given = {**(_good_runs() if label == "compare" else {}), **({"d.csv": _points()} if label == "fit" else {})}
        for what, out, names in (("is a file", "afile", ("afile",)), ("under a file", "afile/x", ("afile",)),
                                 ("in /proc", "/proc/x", ("/proc",)), ("too long", long_name, ("z" * 40,))):
            flag = "--save" if label == "show" else "--out"
            cases.append(Case(f"{label} {flag} {what}", [*argv, flag, out], names=names, files={**given, **keep}))
    return cases


def _points() -> str:
    rows = [(0.01 * (i + 1), 0.3 + 0.2 * math.exp(-((0.01 * (i + 1)) / 0.05) ** 2) + 0.001 * (i % 3))
            for i in range(30)]
    return "v,F\n" + "".join(f"{a},{b}\n" for a, b in rows)


_RUN: dict = {}


def _run_files() -> dict:
    """summary.json and signals.parquet (bytes) of a small LuGre run, written without a solve."""
    if not _RUN:
        import pyarrow as pa
        import pyarrow.parquet as pq

        from rig.engine import SolveStats
        from rig.lugre import rig as lug
        from rig.output import jsonable
        from rig.run import Run

        t = np.linspace(0.0, 1.0, 101)
        run = Run("lugre", t, {"x_m": np.sin(t), "sliding_velocity_m_s": np.cos(t), "friction_force_N": 0 * t},
                  lug.parameters(), lug.run_options(), SolveStats(0.1, 100, 1.0), "a LuGre run")
        buf = pa.BufferOutputStream()
        pq.write_table(pa.table({"time_s": t, **run.signals}), buf)
        _RUN.update(summary=json.dumps(jsonable(run.summary())), parquet=buf.getvalue().to_pybytes())
    return _RUN


def _good_runs() -> dict:
    r = _run_files()
    return {"run1/summary.json": r["summary"], "run1/signals.parquet": r["parquet"],
            "run2/summary.json": r["summary"], "run2/signals.parquet": r["parquet"]}


def _rrd_bytes() -> bytes:
    """A small valid Rerun recording (a scalar series), for the damaged copies of it."""
    if "rrd" not in _RUN:
        import tempfile
        from pathlib import Path

        from rig import recording

        with tempfile.TemporaryDirectory() as folder:
            path = Path(folder) / "run.rrd"
            rec = recording.open_recording(path)
            recording.log_series(rec, "/x", np.linspace(0, 1, 200), np.sin(np.linspace(0, 6, 200)), "x")
            recording.close_recording(rec)
            _RUN["rrd"] = path.read_bytes()
    return _RUN["rrd"]


def _damaged_cases() -> list[Case]:
    """``rig compare`` and ``rig view`` of damaged run folders and recordings."""
    r = _run_files()
    s = json.loads(r["summary"])
    bad = {"summary not json": {"summary.json": "{not json"}, "summary a list": {"summary.json": "[1, 2]"},
           "summary without rig": {"summary.json": json.dumps({k: v for k, v in s.items() if k != "rig"})},
           "parameters damaged": {"summary.json": json.dumps({**s, "parameters": [{"name": "m"}]})},
           "parameter out of range": {"summary.json": json.dumps(
               {**s, "parameters": [{**q, "value": -1.0} if q["name"] == "m" else q for q in s["parameters"]]})},
           "options damaged": {"summary.json": json.dumps({**s, "options": "x"})},
           "summary not utf-8": {"summary.json": b"\xff\xfe{}"},
           "signals missing": {"signals.parquet": "DELETE"},
           "signals truncated": {"signals.parquet": r["parquet"][: len(r["parquet"]) // 2]},
           "signals not parquet": {"signals.parquet": "time_s,x\n0,1\n"},
           "signals without time": {"signals.parquet": _table_bytes({"x_m": np.zeros(3)})},
           "signals as text": {"signals.parquet": _table_bytes({"time_s": np.zeros(3), "x_m": ["a", "b", "c"]})},
           "summary a folder": {"summary.json": "DELETE", "summary.json/": None}}
    cases = []
    for label, change in bad.items():
        files = dict(_good_runs())
        for rel, content in change.items():
            files.pop(f"run1/{rel}", None)
            if content != "DELETE":
                files[f"run1/{rel.rstrip('/')}"] = content
        cases.append(Case(f"compare {label}", ["compare", "run1", "run2", "--out", "out"], names=("run1",),
                          files=files))
    cases += [Case("compare a file as RUN_DIR", ["compare", "afile", "run2", "--out", "out"], names=("afile",),
                   files={"afile": "x", **_good_runs()}),
              Case("compare an empty folder", ["compare", "empty", "run2", "--out", "out"], names=("empty",),
                   files={"empty": None, **_good_runs()})]
    rrd = _rrd_bytes()
    for label, data in (("random", b"\x00garbage" * 100), ("truncated", rrd[: len(rrd) // 3]), ("empty", b""),
                        ("header only", rrd[:16])):
        cases.append(Case(f"view {label} .rrd", ["view", "x.rrd", "--web"], names=("x.rrd",), files={"x.rrd": data}))
    cases.append(Case("view a run folder with a damaged run.rrd", ["view", "run1", "--web"], names=("run1",),
                      files={**_good_runs(), "run1/run.rrd": b"RRF2" + b"\x00" * 40}))
    return cases


def _table_bytes(columns: dict) -> bytes:
    import pyarrow as pa
    import pyarrow.parquet as pq

    buf = pa.BufferOutputStream()
    pq.write_table(pa.table(columns), buf)
    return buf.getvalue().to_pybytes()


def input_cases() -> list[Case]:
    """The classes of issue 21, for :func:`fuzz_table.cli_cases`."""
    from rig import experiments

    cases = []
    for name in FULL:
        exp = experiments.get(name)
        cases += _params_files(name, exp) + _unit_cases(name, exp) + _extremes(name, exp)
    return cases + _early_cases() + _duplicates() + _recording_cases() + _path_cases() + _damaged_cases()


def fit_cases_degenerate(csv) -> list[Case]:
    """``rig fit`` on data that cannot determine eq. (5): one speed, a constant friction."""
    one_v = csv([(0.1, 0.3 + 0.001 * i) for i in range(20)])
    flat = csv([(0.01 * (i + 1), 0.3) for i in range(20)])
    two_v = csv([(0.1 if i < 10 else 0.2, 0.3 + 0.001 * i) for i in range(20)])
    return [Case(f"fit {label}", ["fit", "d.csv", "--out", "out"], names=("d.csv",), files={"d.csv": text})
            for label, text in (("one speed", one_v), ("constant friction", flat), ("two speeds", two_v))]

