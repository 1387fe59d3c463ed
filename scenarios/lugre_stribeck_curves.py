"""Paper 002 (2023), sec. 5.1 (Fig. 5): g(v) and the steady friction coefficient of the
four bearing linings of Table 1 (NBR, NU, UHMWPE, PR) for v in [-0.5, 0.5] m/s.

The experiment's defaults are this set-up.

Run: `python scenarios/lugre_stribeck_curves.py [--out DIR] [--quick] [--set NAME=VALUE]` (default: runs/).
"""
from _run import main

if __name__ == "__main__":
    main("lugre-stribeck-curves", {},
         lambda s: f"largest g: {s['measured']['largest_g']}, fastest drop: {s['measured']['fastest_g_drop']}")
