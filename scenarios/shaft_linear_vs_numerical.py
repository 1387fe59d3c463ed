"""Fig. 12: linear against numerical stability boundary at k_nl = 10 N/m^3.

Set-up: the Fig. 12 set as it is (k_nl = 10 N/m^3, the paper's red dot F = 35 N, mu = 0.87).
Numerical: a 12 x 12 grid F = 4..48 N, mu = 0.2..1.3, each run 250 s from the equilibrium
displaced by dx0 = 0.01 m; unstable if the final amplitude exceeds 1.5 dx0 or still grows.
Runs on 2 worker processes; Ctrl-C keeps finished points for the next run.

Run: ``python scenarios/shaft_linear_vs_numerical.py [--out DIR] [--quick] [--set NAME=VALUE]``.
"""
from _run import main


def report(s) -> str:
    m = s["measured"]
    return (f"{len(m['conflicting_points'])} conflicting grid points; red dot: linear critical mu "
            f"{m['red_dot']['linear_critical_mu']:.3f}, numerical {m['red_dot']['numerical']}; "
            f"{m['timing']['points']} runs in {m['timing']['wall_time_s']:.0f} s on {m['timing']['workers']} workers")


if __name__ == "__main__":  # the sweeps start worker processes that import this file
    main("shaft-linear-vs-numerical", {}, report)
