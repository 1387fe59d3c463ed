"""Paper 002 (2023), sec. 5.6 (Fig. 10): dynamical response of a mass on a spring, k = 2 N/m,
xi = 0.5 (the paper's values), on the NBR lining moving at v (sin(2 pi n t / 60) + 1.5) with
v = 0.1 m/s, n = 100, 200, 300 rpm: friction, velocity, Poincare section and PSD.

The experiment's defaults are this set-up (Table 1 NBR, k = 2 N/m, xi = 0.5).

Run: `python scenarios/lugre_dynamic_response.py [--out DIR] [--quick] [--set NAME=VALUE]` (default: runs/).
"""
from _run import main

if __name__ == "__main__":
    main("lugre-dynamic-response", {},
         lambda s: f"{({n: round(r['psd_peak_Hz'], 3) for n, r in s['measured']['runs'].items()})} Hz "
                   "(paper: 1.67, 3.33, 5.00)")
