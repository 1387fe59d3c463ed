"""The eight experiment cases of Table 2 of the lab-stand paper (Figs. 7-14), as experiments.

Each case observes the pendulum J or the block m, with the imbalance exciter off or on, at a
constant pulley speed of 7.2 deg/s or on a linear sweep from 7.2 deg/s to 0 in 20 s; the
lasers read with their errors of sec. 4. A case is Table 1 (``rig show case1``) with that
set-up: its exciter speed as a parameter, the sweep and the laser errors as options.

>>> CASES[4]
Table2Case(number=4, figure=10, observed='block', forcing=True, sweep=False)
>>> CASES[2].parameters().parameter("omega_un").source
'Table 2 case 2: forcing on (MT68 near 12,000 rpm)'
"""
from __future__ import annotations

from dataclasses import dataclass

from models import lab_stand as ls
from models.options import Options
from models.parameters import ParameterError, ParameterSet
from rig.lab_stand.measures import OBSERVED
from rig.run import Run
from rig.study import Experiment, RunRequest

EXCITER_ON = 1256.6      # rad/s: the MT68 near 12,000 rpm, a 200 Hz line (docs/physics_reference.md)
PAPER_EIGENFREQUENCIES_HZ = (9.87007, 14.1971)
QUICK_DURATION = 3.0     # s, for --quick smoke runs (about ten stick-slip cycles)
#: The shortest run a case is measured on (s): the lines at 100 and 200 Hz are read on the
#: analysed last 80 % in at least four spectrum segments of 0.05 s (rig.lab_stand.measures).
MIN_DURATION = 0.25
MIN_DURATION_WHY = "the 100/200 Hz line levels need four 0.05 s spectrum segments in the analysed last 80 %"
#: The lowest sample rate a case is measured at (Hz): the stick-slip frequency is read in 0.5-50 Hz
#: (the lines at 100 and 200 Hz need more; below it they are reported as not available).
MIN_SAMPLE_RATE = 100.0
MIN_SAMPLE_RATE_WHY = "the stick-slip frequency is read in 0.5-50 Hz"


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
        """Table 1 with this case's exciter speed (s)."""
        table1 = ls.machine_driven_chain_table1()
        if not self.forcing:
            return table1
        return table1.updated(omega_un=EXCITER_ON, source=f"Table 2 case {self.number}: forcing on "
                                                          "(MT68 near 12,000 rpm)")

    def options(self) -> Options:
        """The stand's options with this case's set-up: laser errors on, belt swept or constant,
        the stand on its compliant frame (the experiments' structure; ``frame = rigid`` is the
        paper's eq. 7; ``drive = stepper`` shakes it with the drive's jolts, a what-if:
        docs/lab_stand_frame.md)."""
        return ls.lab_stand_options(noise="laser", belt="sweep" if self.sweep else "constant", frame="compliant")

    @staticmethod
    def fixed(p: ParameterSet, options: Options) -> dict:
        """What a case's title fixes: the exciter on or off (``omega_un`` > 0), the belt constant
        or swept (a parameter file that changes either is refused, rig.study.Experiment.setup)."""
        return {"forcing": "on" if p["omega_un"] > 0 else "off", "belt": options["belt"]}

    def context(self) -> dict:
        """What a run of this case is (for its summary and its view)."""
        return {"case": self.number, "figure": self.figure, "observed": self.observed,
                "observed_signal": OBSERVED[self.observed][0], "forcing": self.forcing,
                "sweep": self.sweep}

    def measured_run(self, req: RunRequest) -> Run:
        """Simulate the case with the request's parameters and options; measure it."""
        from rig.lab_stand.measures import measure
        from rig.lab_stand.rig import simulate  # Exudyn: imported by a run, not by `rig list`

        p, options = req.params, req.options
        if self.observed == "pendulum" and p["m_a"] == 0.0:
            raise ParameterError(f"{self.name} observes the pendulum: m_a must be > 0")
        duration = req.duration_or(self.default_duration, QUICK_DURATION)
        req.progress(0.0, f"{self.name}: simulating {duration:g} s")
        run = simulate(p, options, duration, progress=lambda f: req.progress(
            0.6 * f, f"{self.name}: {f * duration:.1f} of {duration:g} s simulated"), stream=req.stream,
            friction=req.friction)
        req.progress(0.6, f"{self.name}: {run.stats.wall_s:.2f} s solve "
                          f"({run.stats.real_time_factor:.0f}x real time); measuring")
        run.title = self.title
        run.context = {**run.context, **self.context(), "chosen_values": {
            k: p.parameter(k).source for k in p if p.parameter(k).source.startswith("not given")}}
        modes = ls.linearized_modes(p)
        run.measured = {**measure(run), "linearized_eigenfrequencies_hz": {
            "rig": modes.frequencies_hz, "paper": PAPER_EIGENFREQUENCIES_HZ}}
        reasons: dict = {}
        for k, why in run.measured.get("not_available", {}).items():
            reasons.setdefault(why, []).append(k)
        run.notes += [f"not measured at {p['sample_rate']:g} Hz: {', '.join(ks)} ({why})"
                      for why, ks in reasons.items()]
        return run


CASES = {n: Table2Case(n, n + 6, obs, forcing, sweep)
         for n, (obs, forcing, sweep) in enumerate(
             [("pendulum", False, False), ("pendulum", True, False), ("block", False, False),
              ("block", True, False), ("pendulum", False, True), ("pendulum", True, True),
              ("block", False, True), ("block", True, True)], start=1)}


def experiment(case: Table2Case) -> Experiment:
    """The runnable experiment of ``case`` (``rig run case4``)."""
    return Experiment(case.name, case.title, "lab-stand", case.measured_run, case.parameters, case.options,
                      case.default_duration, wall_s=2.0 * case.default_duration / 10.0,
                      min_duration=MIN_DURATION, min_duration_why=MIN_DURATION_WHY,
                      min_sample_rate=MIN_SAMPLE_RATE, min_sample_rate_why=MIN_SAMPLE_RATE_WHY, fixed=case.fixed,
                      takes_friction=True, single_run=True)



def report_line(summary: dict) -> str:
    """One line on a case's summary for the scenario scripts: stick-slip, sticks, amplitude."""
    m = summary["measured"]
    return (f"stick-slip fundamental {m['block_dominant_hz']:.2f} Hz (paper ~4 Hz), "
            f"mean stick {1e3 * m['mean_stick_s']:.0f} ms, "
            f"block amplitude {m['block_mean_cycle_amplitude_mm']:.3f} mm")
