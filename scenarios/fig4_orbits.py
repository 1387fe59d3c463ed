"""Fig. 4's periodic orbits: both models' branches continued in k1 (exact equations), with their
folds, period doublings and tori, over the brute-force diagram of ``fig4-bifurcation``.

Run: ``python scenarios/fig4_orbits.py [--out DIR] [--quick] [--set NAME=VALUE]``; writes
orbits.png, branches.parquet, bifurcations.parquet and summary.json into a new folder
DIR/fig4-orbits/<time>[-quick][-changes]/ (default DIR: runs). ``--quick``: branches of 8
solutions, period 2 at most, 21 k1 in the diagram.
"""
from _run import main


def report(s: dict) -> str:
    """Per model: the located bifurcations (kind, period of the branch, k1) and the stable ranges."""
    lines = []
    for name, mm in s["measured"]["models"].items():
        events = ", ".join(f"{e['kind']} (period {e['period']}) at {e['k1_n_m']:.6f}" for e in mm["bifurcations"])
        lines.append(f"{name:>10}: {events or 'no bifurcation located'}; stable: {mm['stable_k1_n_m']}")
    return "\n".join(lines)


if __name__ == "__main__":  # the sweep's worker processes import this file
    main("fig4-orbits", {}, report)
