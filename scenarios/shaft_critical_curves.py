"""Figs. 6-9: critical friction coefficient in the mu-F and mu-c1 planes.

Set-up: the paper's stability-study values as they are. Fig. 6: k_nl = 0, 1, 5, 10, 20 at
c1 = 0.1; Fig. 7: c1 = 0, 0.05, 0.1, 0.2, 0.5 at k_nl = 5; Fig. 8: F = 2, 5, 10, 20, 40 N at
k_nl = 5; Fig. 9: k_nl = 0..20 at F = 5 N. The paper: minimum near F = 12 N (Fig. 6), 15 N
(Fig. 7); maximum at c1 = 0.1 (Figs. 8-9).

Run: ``python scenarios/shaft_critical_curves.py [--out DIR] [--quick] [--set NAME=VALUE]``.
"""
from _run import main

if __name__ == "__main__":  # the sweeps start worker processes that import this file
    main("shaft-critical-curves", {},
         lambda s: "\n".join(f"{fig}: " + "; ".join(f"{lab}: {', '.join(f'{k} {v:.3g}' for k, v in d.items())}"
                                                    for lab, d in facts.items())
                             for fig, facts in s["measured"]["facts"].items()))
