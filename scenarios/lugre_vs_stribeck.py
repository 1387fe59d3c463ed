"""Paper 002 (2023), sec. 4 (Fig. 4): the LuGre model against the static Stribeck law eq. (5)
on the same torsional shaft (j = 0.01 kg m^2, k_s = 0.02 N m/rad, r = 0.1 m; chosen, the
paper gives none), its driven end turning at 1 rad/s, NBR bearing lining.

The experiment's defaults are this set-up (Table 1 NBR, shaft driven at 1 rad/s).

Run: `python scenarios/lugre_vs_stribeck.py [--out DIR] [--quick] [--set NAME=VALUE]` (default: runs/).
"""
from _run import main

if __name__ == "__main__":
    main("lugre-vs-stribeck", {},
         lambda s: "stick-slip period "
                   f"{ {m: round(r['stick_slip_period_s'], 3) for m, r in s['measured']['models'].items()} } s")
