"""The experiments of this rig, in the order ``rig list`` names them."""
from rig import _legacy
from rig.lab_stand import cases
from rig.lab_stand import bifurcation

EXPERIMENTS = _legacy.adapt(cases, bifurcation)
