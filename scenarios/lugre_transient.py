"""Paper 002 (2023), sec. 5.2 (Fig. 6): the friction transient of the NBR lining.

The sliding velocity is imposed at v = 0.1, 0.2, 0.3 m/s from rest (z = 0): the friction
coefficient rises to its steady value, eq. (5), and the bristle rate dz/dt decays to zero.

The experiment's defaults are this set-up (Table 1 NBR).

Run: `python scenarios/lugre_transient.py [--out DIR] [--quick] [--set NAME=VALUE]` (default: runs/).
"""
from _run import main

if __name__ == "__main__":
    main("lugre-transient", {},
         lambda s: ", ".join(f"{v} m/s: {r['settling_time_2pct_s'] * 1e6:.1f} us"
                             for v, r in s["measured"]["speeds"].items()) + " to settle")
