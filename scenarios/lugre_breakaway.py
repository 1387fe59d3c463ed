"""Paper 002 (2023), sec. 5.5 (Fig. 9): break-away force against the rate of the applied force
(a ramp on a free 1 kg mass) and the end of stick-slip in the pull test (a lightly damped
spring dragged at v = 0.1, 0.2, 0.3 m/s, force rate k v from 0.1 to 1000 N/s).

The experiment's defaults are this set-up (Table 1 NBR, 1 kg, damping ratio 0.01).

Run: `python scenarios/lugre_breakaway.py [--out DIR] [--quick] [--set NAME=VALUE]` (default: runs/).
"""
from _run import main

if __name__ == "__main__":
    main("lugre-breakaway", {},
         lambda s: s["measured"]["critical"])
