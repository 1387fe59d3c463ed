"""The eight experiment cases of Table 2 of the lab-stand paper (Figs. 7-14), as runs.

Each case observes the pendulum J or the block m, with the imbalance exciter off or on, at a
constant pulley speed of 7.2 deg/s or on a linear sweep from 7.2 deg/s to 0 in 20 s.

>>> CASES[4]
Table2Case(number=4, figure=10, observed='block', forcing=True, sweep=False)
"""
from __future__ import annotations

from dataclasses import dataclass

from models import lab_stand as ls
from models.drive_programs import Constant, LinearSweep, belt_speed_from_pulley
from models.parameters import ParameterSet
from rig import _legacy as experiments
from rig.lab_stand.rig import LabStandRun, simulate
from rig.lab_stand.report import measure, write_outputs

EXCITER_ON = 1256.6      # rad/s: the MT68 near 12,000 rpm, a 200 Hz line (REFERENCE.md)
PAPER_EIGENFREQUENCIES_HZ = (9.87007, 14.1971)
QUICK_DURATION = 3.0     # s, for --quick smoke runs (about ten stick-slip cycles)


@dataclass(frozen=True)
class Table2Case:
    """One row of Table 2: figure, observed oscillator, high-frequency forcing, drive."""

    number: int
    figure: int
    observed: str   # "pendulum" or "block"
    forcing: bool
    sweep: bool

    @property
    def name(self) -> str:
        return f"case{self.number}"

    @property
    def title(self) -> str:
        drive = "sweep 7.2 deg/s -> 0 in 20 s" if self.sweep else "constant 7.2 deg/s"
        return (f"Table 2 case {self.number} (Fig. {self.figure}): {self.observed}, "
                f"forcing {'on' if self.forcing else 'off'}, {drive}")

    @property
    def default_duration(self) -> float:
        return 20.0 if self.sweep else 10.0

    def parameters(self) -> ParameterSet:
        """Table 1 with this case's exciter setting; the lasers read with their errors (sec. 4)."""
        return ls.machine_driven_chain_table1().updated(omega_un=EXCITER_ON if self.forcing else 0.0,
                                                  sensor_noise=1.0)

    def programs(self, p: ParameterSet) -> ls.Programs:
        """The belt and rotor speed programs of this case for parameters ``p``."""
        v0 = belt_speed_from_pulley(ls.pulley_speed_deg_s(p), p["r_bp"])
        belt = LinearSweep(v0, 0.0, p["t_sweep"]) if self.sweep else Constant(v0)
        return ls.Programs(belt=belt, rotor=Constant(p["omega_un"]))


CASES = {n: Table2Case(n, n + 6, obs, forcing, sweep)
         for n, (obs, forcing, sweep) in enumerate(
             [("pendulum", False, False), ("pendulum", True, False), ("block", False, False),
              ("block", True, False), ("pendulum", False, True), ("pendulum", True, True),
              ("block", False, True), ("block", True, True)], start=1)}


def run_case(case: Table2Case, settings=None, duration: float | None = None) -> tuple[LabStandRun, dict]:
    """Simulate a Table 2 case; return the run and its measured figures.

    Parameters
    ----------
    case : Table2Case
    settings : mapping, optional
        Parameter changes by name (``{"k1": 400}``), validated against Table 1's set.
    duration : float, optional
        Simulated time in s (default 10 s, 20 s for the sweeps).
    """
    experiments.check_duration(duration)
    p = case.parameters().updated(settings or {})
    if "pendulum" == case.observed and p["m_a"] == 0.0:
        from models.parameters import ParameterError
        raise ParameterError(f"{case.name} observes the pendulum: m_a must be > 0")
    run = simulate(p, case.programs(p), duration or case.default_duration)
    return run, measure(run, case.observed)


def summary(case: Table2Case, run: LabStandRun, measured: dict) -> dict:
    """The JSON summary of a case: case, measured figures, cost, modes, parameters."""
    modes = ls.linearized_modes(run.params)
    return {
        "case": {"number": case.number, "figure": case.figure, "observed": case.observed,
                 "forcing": case.forcing, "sweep": case.sweep},
        "duration_s": round(float(run.time_s[-1]), 9),
        "measured": measured,
        "solve": {"wall_s": run.stats.wall_s, "steps": run.stats.steps,
                  "real_time_factor": run.stats.real_time_factor, "step_s": run.params["h"]},
        "linearized_eigenfrequencies_hz": {"rig": modes.frequencies_hz, "paper": PAPER_EIGENFREQUENCIES_HZ},
        "chosen_values": {k: run.params.parameter(k).source for k in run.params
                          if run.params.parameter(k).source.startswith("not given")},
        "parameters": run.params.records(),
    }


def summary_markdown(s: dict) -> str:
    """A short human-readable digest of :func:`summary` for the recording."""
    m = s["measured"]
    rows = [("stick-slip fundamental (block)", f"{m['block_dominant_hz']:.2f} Hz", "~4 Hz"),
            ("dominant frequency (observed)", f"{m['observed_dominant_hz']:.2f} Hz", ""),
            ("stick fraction", f"{m['stick_fraction']:.2f}", ""),
            ("mean stick duration", f"{1e3 * m['mean_stick_s']:.1f} ms", "shorter with forcing"),
            ("block mean cycle amplitude", f"{m['block_mean_cycle_amplitude_mm']:.3f} mm", "1.223 mm (Fig. 5)"),
            ("block amplitude spread (std)", f"{m['block_cycle_amplitude_std_mm']:.3f} mm", "less regular with forcing"),
            ("200 Hz line above floor: laser / noise-free", f"{m['laser_line_200hz_above_floor_db']:.1f} / "
             f"{m['clean_line_200hz_above_floor_db']:.1f} dB", "present with forcing (pendulum)"),
            ("100 Hz line above floor: laser / noise-free", f"{m['laser_line_100hz_above_floor_db']:.1f} / "
             f"{m['clean_line_100hz_above_floor_db']:.1f} dB", "weak, with forcing (pendulum)")]
    if "sweep_plateaus_hz" in m:
        rows.append(("sweep frequency plateaus", ", ".join(f"{f:.1f}" for f in m["sweep_plateaus_hz"]) + " Hz",
                     "12 -> 10 -> 4 Hz"))
    f = s["linearized_eigenfrequencies_hz"]
    rows.append(("linearized eigenfrequencies", f"{f['rig'][0]:.2f}, {f['rig'][1]:.2f} Hz", "9.87, 14.20 Hz"))
    sol = s["solve"]
    rows.append(("solve", f"{sol['wall_s']:.2f} s wall, {sol['real_time_factor']:.0f}x real time", ""))
    body = "\n".join(f"| {a} | {b} | {c} |" for a, b, c in rows)
    chosen = "\n".join(f"- `{k}`: {v}" for k, v in s["chosen_values"].items())
    return (f"| measured | rig | paper |\n| --- | --- | --- |\n{body}\n\n"
            f"Values the paper does not give (chosen):\n{chosen}")


def experiment(case: Table2Case) -> experiments.Experiment:
    """The runnable experiment of ``case`` (writes the four files; see :func:`summary`)."""
    def run(req: experiments.RunRequest) -> dict:
        req.progress(0.0, f"{case.name}: simulating")
        duration = req.duration or (QUICK_DURATION if req.quick else None)
        sim, measured = run_case(case, req.settings, duration)
        req.progress(0.6, f"{case.name}: {sim.stats.wall_s:.2f} s solve "
                          f"({sim.stats.real_time_factor:.0f}x real time); writing outputs")
        s = summary(case, sim, measured)
        write_outputs(sim, req.folder, case.observed, case.title, summary_markdown(s))
        req.progress(1.0, f"{case.name}: done")
        return s

    return experiments.Experiment(case.name, case.title, "lab-stand", run, case.parameters,
                                  case.default_duration,
                                  ("run.rrd", "figure.png", "signals.parquet", "summary.json"))


for _case in CASES.values():
    experiments.register(experiment(_case))
