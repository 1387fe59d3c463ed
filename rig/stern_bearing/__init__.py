"""The stern-bearing rig (paper 000): builder and simulation (:mod:`.rig`), studies
(:mod:`.studies`), figures and recordings (:mod:`.views`), experiment list (:mod:`.experiments`).
The builder's names are imported when first read (:func:`rig.lazy.attributes`)."""
from rig.lazy import attributes

_EXPORTS = dict.fromkeys(("build", "default_options", "parameters", "simulate"), "rig.stern_bearing.rig")
__all__ = list(_EXPORTS)
__getattr__ = attributes(__name__, _EXPORTS)
