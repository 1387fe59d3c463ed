"""Figs. 13-16: limit-cycle amplitudes over mu, c1, F and k_nl (rig and both KBM variants).

Set-up: the amplitude-study set as it is (base mu = 0.43, stick-slip); the study sweeps one
parameter at a time.

Run: ``python scenarios/shaft_amplitudes.py [--out DIR] [--quick] [--set NAME=VALUE]``.
"""
from _run import main

if __name__ == "__main__":  # the sweeps start worker processes that import this file
    main("shaft-amplitudes", {},
         lambda s: "\n".join(f"{name}: " + ", ".join(f"{r['value']:g}: {r['regime']} (x {r['numerical']['x']:.3g} m)"
                                                      for r in rows) for name, rows in s["measured"]["sweeps"].items()))
