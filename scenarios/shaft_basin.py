"""Fig. 12 with the release: the basin of the stick-slip cycle over (mu, F) and release, k_nl = 10.

Set-up: the Fig. 12 set (k_nl = 10 N/m^3; the paper's red dot F = 35 N, mu = 0.87). Per preload
F = 8..42 N and release dx0 = 0.01, 0.1, 0.3, 1 m (at F = 35 N also 0.03, 0.6, 2 m, and
k_nl = 5, 20 at 0.3 m) the lowest mu whose 150 s run ends in stick-slip: a grid of mu at
0.3..1.02 mu_c, bisected once. Beside it the onset type of the Hopf normal form per F.
Runs on 2 worker processes; Ctrl-C keeps finished points for the next run.

Run: ``python scenarios/shaft_basin.py [--out DIR] [--quick] [--set NAME=VALUE]``.
"""
from _run import main


def report(s) -> str:
    m = s["measured"]
    dot = m["red_dot"]
    lines = [ln for ln in m["lines"] if ln["F"] == dot["F"] and ln["k_nl"] == dot["k_nl"]]
    basin = ", ".join(f"{ln['dx0']:g} m: {ln['lowest_cycle_fraction_of_mu_c']:.2f}" for ln in lines)
    return (f"F = {dot['F']:g} N, lowest stick-slip mu / mu_c by release: {basin}; "
            f"{len(m['failed_points'])} failed points; {m['timing']['points_computed']} runs in "
            f"{m['timing']['wall_time_s']:.0f} s")


if __name__ == "__main__":  # the sweeps start worker processes that import this file
    main("shaft-basin", {}, report)
