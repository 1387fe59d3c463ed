"""Choosing a bearing lining: the four linings of Table 1 (NBR, NU, UHMWPE, PR) on the same
propeller shaft (j = 0.01 kg m^2, k_s = 0.02 N m/rad, r = 0.1 m, damping ratio 0.05; chosen,
the paper gives none), driven at journal speeds from 0.01 to 1 m/s: where does stick-slip
occur, and how large is the torque swing?

The experiment's defaults are this set-up.

Run: `python scenarios/lugre_linings.py [--out DIR] [--quick] [--set NAME=VALUE]` (default: runs/).
"""
from _run import main

if __name__ == "__main__":
    main("lugre-linings", {},
         lambda s: "\n".join(f"{mat} steady sliding unstable at {row['unstable_sliding_speeds_m_s']} m/s"
                              for mat, row in s["measured"]["linings"].items()))
