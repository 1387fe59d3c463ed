"""The LuGre rig with the standard parameter set of Canudas de Wit et al. (1995): a 1 kg mass
on a 2 N/m spring whose end is dragged at 0.1 m/s (their stick-slip example).

Run: `python scenarios/lugre_run.py [--out DIR] [--quick] [--set NAME=VALUE]` (default: runs/).
"""
from _run import main

from models.friction_materials import canudas1995_set
from rig.lugre.rig import parameters

# the set-up changes the friction to Canudas' set; body (mass), drive (pull at 0.1 m/s),
# m = 1 kg and k = 2 N/m are the experiment's defaults
SETUP = canudas1995_set().differences(parameters())

if __name__ == "__main__":
    main("lugre-run", SETUP,
         lambda s: f"{s['measured']['stick_fraction']:.3f} of the time stuck")
