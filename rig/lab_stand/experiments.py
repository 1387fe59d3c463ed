"""The experiments of the lab stand, in the order ``rig list`` names them: the eight cases of
Table 2, the Fig. 4 bifurcation study and its periodic orbits (long: minutes at full
resolution), then the studies of the structure-borne path and of the references. The orbits'
study is named (:class:`rig.lazy.Lazy`): its modules compile with numba, imported when it runs."""
from rig.lab_stand import bifurcation, references, structure
from rig.lab_stand.cases import CASES, experiment
from rig.lazy import Lazy
from rig.study import Experiment

ORBITS_TITLE = "Fig. 4: periodic orbits continued in k1, folds and period doublings, over the diagram"
_ORBITS = "rig.lab_stand.fig4_orbits"
ORBITS = Experiment("fig4-orbits", ORBITS_TITLE, "lab-stand", Lazy(f"{_ORBITS}:orbits_study"),
                    Lazy(f"{_ORBITS}:orbit_parameters"), Lazy(f"{_ORBITS}:orbit_options"), wall_s=600.0)
EXPERIMENTS = ([experiment(CASES[n]) for n in range(1, 9)] + [bifurcation.EXPERIMENT, ORBITS]
               + [structure.SWEEP, structure.MECHANISMS, references.EXPERIMENT])
