"""The LuGre propeller-shaft rig of paper 002 (2023): builder (:mod:`rig.lugre.rig`), parameter
sets (:mod:`rig.lugre.parameters`), studies (:mod:`rig.lugre.studies`), their figures and
recordings (:mod:`rig.lugre.views`), the experiment list (:mod:`rig.lugre.experiments`) and
``rig fit`` (:mod:`rig.lugre.fit`). The builder's names are imported when first read
(:func:`rig.lazy.attributes`)."""
from rig.lazy import attributes

_EXPORTS = dict.fromkeys(("build", "run_options", "simulate", "simulate_model", "solve_scipy"), "rig.lugre.rig")
__all__ = list(_EXPORTS)
__getattr__ = attributes(__name__, _EXPORTS)
