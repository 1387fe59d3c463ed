"""The experiments of the lab stand, in the order ``rig list`` names them: the eight cases of
Table 2, then the Fig. 4 bifurcation study (long: minutes at full resolution)."""
from rig.lab_stand import bifurcation
from rig.lab_stand.cases import CASES, experiment

EXPERIMENTS = [experiment(CASES[n]) for n in range(1, 9)] + [bifurcation.EXPERIMENT]
