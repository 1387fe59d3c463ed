"""``rig calibrate CASE``: identify lab-stand parameters from measured figures or a recording.

A Table 2 case is simulated at points of the free parameters (:func:`rig.calibration.search`)
and its figures are measured as ``rig run`` measures them (:func:`rig.lab_stand.measures.measure`,
the names of ``summary.json``), plus:

* the structure's lines (``rig.lab_stand.measures.structure_lines``): ``laser_line_1_hz`` ...
  ``_3_hz``, the frequencies of the three strongest lines of 250-1000 Hz in the observed laser,
  rising (``clean_line_k_hz`` in the noise-free signal behind it), their levels ``..._db`` and
  the levels at 100, 200, 300, 600 and 850 Hz above the floor (``laser_level_300hz_db``, ...);
* ``linearized_eigenfrequency_1_hz``, ``_2_hz``: the conservative system linearized
  (``models.lab_stand.linearized_modes``; needs no simulation: a calibration to these alone
  runs none);
* ``sweep_plateau_1_hz``, ``_2_hz``, ...: the plateaus of the block's frequency track
  (``sweep_plateaus_hz``, sweep cases);
* ``laser_dominant_hz``, ``laser_mean_cycle_amplitude_mm``, ``laser_cycle_amplitude_std_mm``,
  ``laser_peak_to_peak_mm`` (and ``laser_sweep_plateau_N_hz`` in a sweep): the same analysis
  functions on the observed laser signal alone (:func:`laser_figures`). These are what a
  measured recording gives (``--recording FILE``: a CSV or Parquet file of time and a laser
  signal, any uniform rate), since a laser does not see the sliding velocity.

The result, in ``--out DIR`` (default ``runs/calibrate/<case>/<time>/``): ``calibrated.toml``
(``rig run CASE --params DIR/calibrated.toml`` loads it), ``calibration.json``, ``table.md``
(each target: Table 1, calibrated, residual) and ``evaluations.csv`` / ``.parquet`` (every
evaluation). docs/calibration.md has the shipped sets and the commands that made them.
"""
from __future__ import annotations

import contextlib
import functools
import math
import sys
import time
from pathlib import Path

import numpy as np

from models import lab_stand as ls
from models.parameter_files import write_parameter_file
from models.parameters import ParameterError, parse_assignments
from rig import calibration as cal
from rig import signals as an
from rig.lab_stand.cases import CASES, experiment
from rig.lab_stand.measures import OBSERVED, SWEEP_WINDOW_S, settle_time
from rig.output import RunFolder, check_replaceable, check_target, run_folder, staged_folder, write_json
from rig.study import RunRequest, check_duration, split_settings
from rig.sweep_store import store_path

#: The scalar figures of :func:`rig.lab_stand.measures.measure` (a test holds this list to it).
MEASURED = ("analysed_from_s", "block_dominant_hz", "observed_dominant_hz", "stick_threshold_m_s", "stick_fraction",
            "mean_stick_s", "n_sticks", "stick_slip_end_s", "block_peak_to_peak_mm", "block_robust_range_mm",
            "block_mean_cycle_amplitude_mm", "block_cycle_amplitude_std_mm", "block_n_cycles",
            "laser_line_100hz_above_floor_db", "laser_line_200hz_above_floor_db", "laser_imbalance_line_hz",
            "clean_line_100hz_above_floor_db", "clean_line_200hz_above_floor_db", "clean_imbalance_line_hz",
            "block_x_synchronous_amplitude_um", "block_y_synchronous_amplitude_um", "arm_x_synchronous_amplitude_um",
            "frame_x_synchronous_amplitude_um", "frame_y_synchronous_amplitude_um", "post_x_synchronous_amplitude_um",
            "post_y_synchronous_amplitude_um", "rotor_frequency_hz",
            "contact_lost_fraction") + tuple(
    f"{reading}_{name}" for reading in ("laser", "clean") for name in
    [f"level_{f}hz_db" for f in (100, 200, 300, 600, 850)] + [f"line_{k}_{u}" for k in (1, 2, 3) for u in ("hz", "db")]
    + ["band_peak_db"])
STATIC = ("linearized_eigenfrequency_1_hz", "linearized_eigenfrequency_2_hz")
MAX_PLATEAUS = 5
LASER = ("laser_dominant_hz", "laser_mean_cycle_amplitude_mm", "laser_cycle_amplitude_std_mm", "laser_peak_to_peak_mm")
PLATEAUS = tuple(f"sweep_plateau_{i}_hz" for i in range(1, MAX_PLATEAUS + 1))
LASER_PLATEAUS = tuple(f"laser_sweep_plateau_{i}_hz" for i in range(1, MAX_PLATEAUS + 1))
#: Every figure a target may name.
FIGURES = MEASURED + STATIC + PLATEAUS + LASER + LASER_PLATEAUS
#: The version of a stored evaluation (:func:`evaluate`), part of its store's key (rig.sweep_store).
STORE_VERSION = 1


def laser_figures(t, y, sweep: bool = False) -> dict:
    """What a laser signal alone gives, measured as :func:`rig.lab_stand.measures.measure` does
    (the first :func:`settle_time` left out): its dominant frequency in 0.5-50 Hz (Hz), the mean,
    spread and peak-to-peak of its cycle amplitudes (mm), and in a sweep the plateaus of its
    frequency track (Hz; with no sliding velocity the track cannot stop where stick-slip ends).

    Parameters
    ----------
    t : array
        Uniform sample times (s), any rate of at least 100 Hz.
    y : array
        The laser reading (m).
    """
    t, y = an.validate_signal(t, y)
    t = t - t[0]
    keep = t >= settle_time(t[-1])
    tk, yk = t[keep], y[keep]
    amp = an.amplitude_range(tk, yk, f_min=0.5, f_max=50.0)
    out = {"laser_dominant_hz": an.dominant_frequency(tk, yk, 0.5, 50.0),
           "laser_mean_cycle_amplitude_mm": 1e3 * amp.mean_cycle_amplitude,
           "laser_cycle_amplitude_std_mm": 1e3 * amp.std_cycle_amplitude,
           "laser_peak_to_peak_mm": 1e3 * amp.peak_to_peak}
    if sweep:
        sg = an.spectrogram_db(t, y, f_max=50.0, window_s=SWEEP_WINDOW_S)
        times, freqs = an.frequency_track(sg, 1.0, 50.0, min_above_median_db=10.0)
        levels = an.frequency_steps(times, freqs, tol_hz=1.0, min_duration_s=1.0).levels_hz
        out.update({name: float(v) for name, v in zip(LASER_PLATEAUS, levels)})
    return out


def figures_of(run, case) -> dict:
    """Every figure a target may name, of a measured case run (``run.measured`` filled)."""
    m = run.measured
    out = {k: float(m[k]) for k in MEASURED if k in m and m[k] is not None}
    out.update(zip(STATIC, m["linearized_eigenfrequencies_hz"]["rig"]))
    out.update(zip(PLATEAUS, m.get("sweep_plateaus_hz", [])))
    out.update(laser_figures(run.time_s, run[OBSERVED[case.observed][0]], case.sweep))
    return out


def evaluate(spec: dict, point: dict) -> dict:
    """The figures of case ``spec["case"]`` with options ``spec["options"]`` and the parameter
    values ``point`` (simulated for ``spec["duration"]`` s, unless every target is static)."""
    case = CASES[spec["case"]]
    params = case.parameters().updated(point, source="calibration point")
    options = case.options().updated(spec["options"])
    if not spec["simulate"]:
        return dict(zip(STATIC, ls.linearized_modes(params).frequencies_hz))
    run = case.measured_run(RunRequest(params, options, spec["duration"], progress=lambda f, m: None))
    return figures_of(run, case)


# --- recordings -----------------------------------------------------------------------------

_SCALE = {"_m": 1.0, "_mm": 1e-3, "_um": 1e-6}
#: The largest recording read (bytes): some ten million rows of CSV (1.4 h of a laser at 2 kHz).
MAX_RECORDING_BYTES = 256 << 20
#: What the laser figures need of a recording (:func:`laser_figures`): a rate that holds their
#: band (0.5-50 Hz: at least 100 Hz), and a record that, after the settling time left out,
#: still resolves the band's lowest frequency (2 s: one bin at 0.5 Hz).
MIN_RECORDING_RATE_HZ = 100.0
MIN_ANALYSED_S = 2.0


def _is_number(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False


def _decode_recording(data: bytes, suffix: str) -> dict:
    """The columns (name -> float array) of a recording's bytes: Parquet, or CSV with a header."""
    import io

    if suffix == ".parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq
        table = pq.read_table(pa.BufferReader(data))
        return {n: np.asarray(table.column(n).to_numpy(), dtype=float) for n in table.column_names}
    text = data.decode("utf-8")
    header = text.split("\n", 1)[0].split(",")
    if not any(h.strip() for h in header) or all(_is_number(h) for h in header):
        raise ValueError("its first row is no header of column names (time_s,laser_block_m)")
    arr = np.genfromtxt(io.StringIO(text), delimiter=",", names=True, dtype=float)
    if arr.dtype.names is None:
        raise ValueError("no header row of column names")
    return {n: np.atleast_1d(np.asarray(arr[n], dtype=float)) for n in arr.dtype.names}


def read_recording(path, observed: str) -> tuple[np.ndarray, np.ndarray, str]:
    """Time (s) and laser signal (m) of a measured recording, and the column read.

    The file is CSV (a header row) or Parquet, read by :func:`models.input_files.read_input`.
    Time: the column ``time_s`` (or ``t``, or the first); signal: the case's laser column
    (``laser_block_m`` / ``laser_arm_m``) if present, else the only other column. A name ending
    in ``_mm`` or ``_um`` is scaled to m. A recording the laser figures cannot use is refused
    with the reason: not uniform, a rate below :data:`MIN_RECORDING_RATE_HZ`, a record shorter
    than :data:`MIN_ANALYSED_S` after the settling time, a constant signal.
    """
    from models.input_files import read_input

    path = Path(path)
    suffix = path.suffix.lower()
    cols = read_input(path, "--recording", MAX_RECORDING_BYTES, lambda b: _decode_recording(b, suffix),
                      "Parquet" if suffix == ".parquet" else "CSV")
    names = list(cols)
    if len(names) < 2:
        raise ParameterError(f"--recording {path}: {len(names)} column(s); it needs a time and a signal column")
    t_name = next((n for n in ("time_s", "t") if n in cols), names[0])
    want = OBSERVED[observed][0]
    others = [n for n in names if n != t_name]
    if want in cols:
        y_name = want
    elif len(others) == 1:
        y_name = others[0]
    else:
        raise ParameterError(f"--recording {path}: no column {want!r} and not one signal column besides "
                             f"{t_name!r} (columns: {', '.join(names)})")
    scale = next((s for suffix, s in _SCALE.items() if y_name.endswith(suffix)), 1.0)
    t, y = cols[t_name], scale * cols[y_name]
    try:
        an.validate_signal(t, y, y_name)
        an.sampling_rate(t)
    except ValueError as e:
        raise ParameterError(f"--recording {path}: {e}") from None
    check_recording(t, y, f"--recording {path}")
    return t, y, y_name


def check_recording(t, y, what: str) -> None:
    """Refuse a recording (uniform, finite) that :func:`laser_figures` cannot read: the reason
    in one line, starting with ``what``."""
    rate, span = an.sampling_rate(t), float(t[-1] - t[0])
    if rate < MIN_RECORDING_RATE_HZ:
        raise ParameterError(f"{what}: {rate:.4g} Hz is too coarse: the laser figures (0.5-50 Hz) need at least "
                             f"{MIN_RECORDING_RATE_HZ:g} Hz")
    analysed = span - settle_time(span)
    if analysed < MIN_ANALYSED_S:
        need = MIN_ANALYSED_S + min(2.0, MIN_ANALYSED_S / 4)
        raise ParameterError(f"{what}: {span:.4g} s ({len(t)} rows at {rate:.4g} Hz) is too short: the laser "
                             f"figures are read after {settle_time(span):.3g} s of settling on at least "
                             f"{MIN_ANALYSED_S:g} s (a 0.5 Hz bin): give at least {need:g} s")
    from rig.lab_stand.rig import LASER_REPEATABILITY

    if not np.ptp(y) > 2 * LASER_REPEATABILITY:
        raise ParameterError(f"{what}: the signal spans {np.ptp(y):.3g} m, within twice the laser's repeatability "
                             f"({LASER_REPEATABILITY:g} m): constant, it holds no vibration to measure")


# --- the command ------------------------------------------------------------------------------

def _case(name: str):
    cases = {c.name: c for c in CASES.values()}
    if name not in cases:
        raise ParameterError(f"rig calibrate works on the Table 2 cases ({', '.join(cases)}), not {name!r}")
    return cases[name]


def calibration_job(args) -> dict:
    """Everything a calibration needs, validated before any run (bad input: ParameterError)."""
    case = _case(args.case)
    exp = experiment(case)
    check_duration(args.duration)
    setup = exp.setup(parse_assignments(args.set or []), args.params, None, args.force)
    free = cal.parse_free(args.free or [], setup.params)
    fixed_names = set(split_settings(parse_assignments(args.set or []), setup.params, setup.options)[0])
    clash = sorted(fixed_names & {f.name for f in free})
    if clash:
        raise ParameterError(f"{', '.join(clash)}: both --set and --free; a parameter is fixed or free")
    targets = cal.parse_targets(args.target or [], FIGURES)
    duration = args.duration
    recording = None
    if args.recording:
        t, y, column = read_recording(args.recording, case.observed)
        measured = laser_figures(t, y, case.sweep)
        asked = [k for k, v in targets.items() if v is None] or list(LASER[:2])   # Figs. 5/9's figures
        missing = [k for k in asked if k not in measured]
        if missing:
            raise ParameterError(f"--target {missing[0]}: the recording gives only {', '.join(measured)}")
        unmeasured = [k for k in asked if not math.isfinite(measured[k])]
        if unmeasured:
            raise ParameterError(f"--recording {args.recording}: {unmeasured[0]} cannot be measured on it (no "
                                 "clear oscillation in 0.5-50 Hz); nothing to calibrate to")
        targets.update({k: float(measured[k]) for k in asked})
        recording = {"file": str(args.recording), "column": column, "rate_hz": an.sampling_rate(t),
                     "duration_s": float(t[-1] - t[0]), "figures": measured}
        duration = duration or min(float(t[-1] - t[0]), 3600.0)
    bare = [k for k, v in targets.items() if v is None]
    if bare:
        raise ParameterError(f"--target {bare[0]}: give a value (NAME=VALUE) or a --recording to take it from")
    if not targets:
        raise ParameterError("name at least one target: --target NAME=VALUE (see docs/calibration.md)")
    budget = 40 if args.budget is None else args.budget
    n_init = args.initial if args.initial is not None else min(max(4, 4 * len(free)), budget - 2)
    if n_init < 1 or budget < n_init + 2:
        raise ParameterError(f"--budget {budget} --initial {n_init}: the budget must hold Table 1, the start and "
                             "at least one design point (budget >= initial + 2, initial >= 1)")
    if args.workers is not None and args.workers < 1:
        raise ParameterError(f"--workers {args.workers}: at least 1")
    duration = float(duration or case.default_duration)
    spec = {"case": case.number, "options": setup.options.changed(), "duration": duration,
            "simulate": not set(targets) <= set(STATIC)}
    start = {**setup.params.differences(exp.parameters()), **{f.name: setup.params[f.name] for f in free}}
    return {"case": case, "exp": exp, "setup": setup, "free": free, "targets": targets, "spec": spec,
            "start": start, "recording": recording, "budget": budget, "n_init": n_init,
            "fixed": sorted(set(start) - {f.name for f in free})}


def _targets_text(targets: dict, recording) -> str:
    text = ", ".join(f"{k}={v:.6g}" for k, v in targets.items())
    return f"recording {Path(recording['file']).name} ({text})" if recording else text


#: What a calibration writes (an --out folder holding only these is refused: it holds a calibration).
FILES = ("calibrated.toml", "calibration.json", "table.md", "evaluations.csv", "evaluations.parquet")


class _NothingFinished(Exception):
    """No evaluation finished: nothing is committed."""


@contextlib.contextmanager
def calibration_folder(out: str | None, case_name: str):
    """The folder of a calibration, staged as a run's is (``rig.output``): yields a
    :class:`rig.output.RunFolder` whose ``stage`` is written during the search and becomes the
    folder only when the calibration ends (``path``). ``out``: that folder (new or empty), else
    ``runs/calibrate/<case>/<time>/`` with ``latest`` beside it. A kill -9 leaves a hidden,
    unlocked stage that the next calibration there removes; the rerun resumes from the store."""
    if out is None:
        with run_folder(Path("runs") / "calibrate" / case_name, time.strftime("%Y%m%d-%H%M%S")) as rf:
            yield rf
        return
    target = Path(out)
    if (target / "calibration.json").exists():
        raise ParameterError(f"--out {target}: holds a calibration already; name another folder")
    rf = RunFolder(Path())
    with staged_folder(target) as stage:
        rf.stage = stage
        yield rf
    rf.path = target


def _check_out(out: str | None, case_name: str) -> Path:
    """The --out folder (or the default's parent) checked before any work, as rig run's."""
    if out is None:
        return check_target(Path("runs") / "calibrate" / case_name)
    where = check_target(out)
    if (where / "calibration.json").exists():
        raise ParameterError(f"--out {out}: holds a calibration already; name another folder")
    return check_replaceable(out)


def command(args) -> int:
    """``rig calibrate``: the job, the search, the outputs; 0 done, 130 interrupted (the best so
    far written)."""
    job = calibration_job(args)
    case, free, targets, spec = job["case"], job["free"], job["targets"], job["spec"]
    where = _check_out(args.out, case.name)
    context = {"spec": spec, "targets": targets}
    store = store_path((where.parent if args.out else where) / ".cache", f"calibrate-{case.name}", context,
                       STORE_VERSION)
    budget, n_init = job["budget"], job["n_init"]
    table1 = job["exp"].parameters()   # the case's defaults, with the calibration's options
    baseline = {f.name: table1[f.name] for f in free}
    try:
        with calibration_folder(args.out, case.name) as folder:
            print(f"calibrating {case.name} ({spec['duration']:g} s per run"
                  f"{'' if spec['simulate'] else ', no simulation'}): "
                  f"free {', '.join(f'{f.name} in [{f.low:g}, {f.high:g}] {f.unit}' for f in free)}; "
                  f"targets {_targets_text(targets, job['recording'])}; evaluations as they come in "
                  f"{folder.stage}/evaluations.csv", flush=True)
            log = cal.EvaluationLog(folder.stage / "evaluations.csv", free, targets)
            try:
                result = cal.search(functools.partial(evaluate, spec), free, targets, job["start"], log, store,
                                    budget=budget, n_initial=n_init, workers=args.workers, context=context,
                                    baseline=baseline, progress=cal.progress_in_place(f"calibrate {case.name}"),
                                    method=args.method)
            finally:
                log.close()
            print(flush=True)
            if not result.best:
                raise _NothingFinished(result.interrupted)
            write_outputs(folder.stage, job, result, log, args.note or "")
    except _NothingFinished as e:
        print("error: no evaluation finished; nothing written", file=sys.stderr)
        return 130 if e.args[0] else 3
    out = folder.path
    print(f"{result.message}\nbest of {result.evaluations} evaluations:\n\n{result_text(job, result)}\n")
    print(f"wrote {out}/calibrated.toml (rig run {case.name} --params {out}/calibrated.toml), calibration.json, "
          "table.md, calibration.png, evaluations.csv/.parquet")
    return 130 if result.interrupted else 0


def result_text(job: dict, result: cal.Calibration) -> str:
    """The tables ``rig calibrate`` ends with: each target (its unit, the target, the case's
    defaults, the calibrated figure, the residual), then each free parameter."""
    from models.parameters import plain_table
    from rig.lab_stand.measures import CASE_MEASURES
    from rig.readout import fmt, measure_of

    best, start = result.best, result.start or {}
    rows = [(k, measure_of(k, CASE_MEASURES).unit, fmt(v, 6), fmt(start.get(k)), fmt(best.get(k), 6),
             f"{100 * best['residual_' + k]:+.2f} %") for k, v in job["targets"].items()]
    table1 = job["exp"].parameters()
    free = [(f.name, f.unit, fmt(table1[f.name]), fmt(best[f.name], 6), f"[{f.low:g}, {f.high:g}]")
            for f in job["free"]]
    return (plain_table(("target", "unit", "value", "Table 1", "calibrated", "residual"), rows) + "\n\n"
            + plain_table(("parameter", "unit", "Table 1", "calibrated", "searched in"), free))


def write_outputs(out: Path, job: dict, result: cal.Calibration, log: cal.EvaluationLog, note: str) -> None:
    """Write calibrated.toml, calibration.json, table.md and evaluations.parquet into ``out``."""
    case, exp, setup, targets = job["case"], job["exp"], job["setup"], job["targets"]
    date = time.strftime("%Y-%m-%d")
    what = _targets_text(targets, job["recording"])
    params = setup.params.updated(result.values, source=f"calibrated to {what} by rig calibrate on {date}")
    for name in job["fixed"]:   # the values the calibration held fixed say so
        if params.parameter(name).source == "set by user":
            params = _with_source(params, name, f"held fixed (--set) in the calibration to {what} on {date}")
    names = list(job["fixed"]) + [f.name for f in result.free if f.name not in job["fixed"]]
    table1 = exp.parameters()
    gives_up = [f"{k} {table1[k]:g} -> {params[k]:g} {params.parameter(k).unit}" for k in names
                if table1.parameter(k).source.startswith("Table 1") and params[k] != table1[k]]
    if params["m_a"] != table1["m_a"]:   # m_a is Table 1's J inverted: a new m_a leaves Table 1's J
        gives_up.append(f"J {ls.pendulum_inertia(table1):.4g} -> {ls.pendulum_inertia(params):.4g} kg m^2 "
                        f"(m_a {table1['m_a']:g} -> {params['m_a']:.4g} kg)")
    auto = (f"{case.name} calibrated to {what}: " + ", ".join(
        f"{k} residual {100 * result.best['residual_' + k]:+.2f} %" for k in targets)
        + (f"; leaves Table 1: {', '.join(gives_up)}" if gives_up else "; keeps Table 1"))
    full_note = f"{note} ({auto})" if note else auto
    write_parameter_file(out / "calibrated.toml", params, _changed_options(setup.options), case.name, names,
                         full_note)
    summary = {"case": case.name, "date": date, "note": full_note, "duration_s": job["spec"]["duration"],
               "options": setup.options.changed(), "recording": job["recording"],
               "targets": targets, "fixed": {k: {"value": params[k], "table1": table1[k], "unit":
                                                 params.parameter(k).unit} for k in job["fixed"]},
               "free": [{"name": f.name, "unit": f.unit, "low": f.low, "high": f.high, "table1": table1[f.name],
                         "start": job["start"][f.name], "calibrated": result.values[f.name]} for f in result.free],
               "table1": result.start, "calibrated": result.best, "evaluations": result.evaluations,
               "interrupted": result.interrupted, "message": result.message}
    write_json(out / "calibration.json", summary)
    (out / "table.md").write_text(table_markdown(summary) + "\n", encoding="utf-8")
    log.to_parquet(out / "evaluations.parquet")
    from rig.lab_stand.measures import CASE_MEASURES
    from rig.output import save_figure
    from rig.readout import measure_of
    units = {k: measure_of(k, CASE_MEASURES).unit for k in targets}
    save_figure(cal.evaluations_figure(log.rows, result.free, targets, units, f"rig calibrate {case.name}: {what}"),
                out / "calibration.png")


def _with_source(params, name: str, source: str):
    """``params`` with the source of ``name`` replaced (its value unchanged)."""
    from dataclasses import replace

    from models.parameters import ParameterSet
    return ParameterSet(params.name, [replace(params.parameter(k), source=source) if k == name else
                                      params.parameter(k) for k in params], params.note)


def _changed_options(options):
    """The options that differ from the case's defaults, as an ordered dict (or None)."""
    changed = options.changed()
    return changed or None


def table_markdown(summary: dict) -> str:
    """The table of a calibration (``calibration.json``): each target with the figure of Table
    1 (the case's defaults, with the calibration's options), the calibrated figure and the
    residual; then each free parameter's Table 1 and calibrated value."""
    base, best = summary["table1"] or {}, summary["calibrated"]
    rows = ["| target | value | Table 1 | calibrated | residual |", "| --- | --- | --- | --- | --- |"]
    for k, v in summary["targets"].items():
        rows.append(f"| `{k}` | {v:.4g} | {_fmt(base.get(k))} | {_fmt(best.get(k))} | "
                    f"{100 * best['residual_' + k]:+.3g} % |")
    rows += ["", "| parameter | Table 1 | calibrated | searched in |", "| --- | --- | --- | --- |"]
    for f in summary["free"]:
        rows.append(f"| `{f['name']}` | {f['table1']:.4g} {f['unit']} | {f['calibrated']:.5g} {f['unit']} | "
                    f"[{f['low']:.4g}, {f['high']:.4g}] |")
    for k, v in summary["fixed"].items():
        rows.append(f"| `{k}` (held fixed, --set) | {v['table1']:.4g} {v['unit']} | {v['value']:.5g} {v['unit']} | |")
    return "\n".join(rows)


def _fmt(v) -> str:
    return "n/a" if v is None or not math.isfinite(float(v)) else f"{float(v):.4g}"


def add_arguments(c) -> None:
    """The arguments of ``rig calibrate`` (its parser made by ``rig/cli.py``)."""
    c.add_argument("case", help="a Table 2 case: case1 ... case8")
    c.add_argument("--target", action="append", metavar="NAME=VALUE",
                   help="a measured figure (summary.json names, docs/calibration.md); NAME alone with --recording")
    c.add_argument("--free", action="append", metavar="NAME[=LOW:HIGH]",
                   help="a parameter to identify, searched in [LOW, HIGH] (default: value/3 to value*3 in its range)")
    c.add_argument("--recording", metavar="FILE", help="CSV/Parquet of time and a laser signal: targets from it")
    c.add_argument("--set", action="append", metavar="NAME=VALUE", help="fix a parameter or option (repeatable)")
    c.add_argument("--params", metavar="FILE", help="start from a parameter file or a named set")
    c.add_argument("--force", action="store_true", help="start from a parameter file of another case")
    c.add_argument("--duration", type=float, help="simulated time per evaluation, s (default: the case's, or the "
                   "recording's)")
    c.add_argument("--method", choices=cal.METHODS, default="local",
                   help="local: initial design, then bounded Nelder-Mead (default); evolution: differential "
                   "evolution from the design, each generation in parallel")
    c.add_argument("--budget", type=int, help="evaluations in all, Table 1 included (default 40)")
    c.add_argument("--initial", type=int, help="points of the initial design (default 4 per free parameter)")
    c.add_argument("--workers", type=int, help="processes for the initial design (default: all cores)")
    c.add_argument("--note", help="what the set is for, written into the file")
    c.add_argument("--out", help="output folder (default runs/calibrate/<case>/<time>/)")
    c.set_defaults(func=command)


__all__ = ["FIGURES", "laser_figures", "evaluate", "read_recording", "command", "add_arguments", "table_markdown"]
