"""The experiments of this rig, in the order ``rig list`` names them."""
from rig import _legacy
from rig.lugre import studies

EXPERIMENTS = _legacy.adapt(studies)
