"""The experiments of the lab stand, in the order ``rig list`` names them: the eight cases of
Table 2, the Fig. 4 bifurcation study and its periodic orbits (long: minutes at full
resolution), then the studies of the structure-borne path and of the references."""
from rig.lab_stand import bifurcation, fig4_orbits, references, structure
from rig.lab_stand.cases import CASES, experiment

EXPERIMENTS = ([experiment(CASES[n]) for n in range(1, 9)] + [bifurcation.EXPERIMENT, fig4_orbits.EXPERIMENT]
               + [structure.SWEEP, structure.MECHANISMS, references.EXPERIMENT])
