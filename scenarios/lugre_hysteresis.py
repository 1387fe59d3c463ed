"""Paper 002 (2023), sec. 5.4 (Fig. 8): friction against velocity under the imposed sliding
velocity v0 = v (sin(2 pi omega t / 60) + 1.5), v = 0.1, 0.2, 0.3 m/s, omega = 100, 200, 300
rpm, NBR lining.

The experiment's defaults are this set-up (Table 1 NBR, two cycles).

Run: `python scenarios/lugre_hysteresis.py [--out DIR] [--quick] [--set NAME=VALUE]` (default: runs/).
"""
from _run import main

if __name__ == "__main__":
    main("lugre-hysteresis", {},
         lambda s: f"loop widths {({k: r['loop_width_mu'] for k, r in s['measured']['runs'].items()})}")
