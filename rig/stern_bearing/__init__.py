"""The stern-bearing rig (paper 000): builder and simulation (:mod:`.rig`), studies
(:mod:`.studies`), figures and recordings (:mod:`.plots`), experiment list (:mod:`.experiments`)."""
from rig.stern_bearing.rig import build, default_options, parameters, simulate

__all__ = ["build", "default_options", "parameters", "simulate"]
