"""The LuGre propeller-shaft rig of paper 002 (2023): builder (:mod:`rig.lugre.rig`), parameter
sets (:mod:`rig.lugre.parameters`), studies (:mod:`rig.lugre.studies`), their figures and
recordings (:mod:`rig.lugre.views`), the experiment list (:mod:`rig.lugre.experiments`) and
``rig fit`` (:mod:`rig.lugre.fit`)."""
from rig.lugre.rig import build, run_options, simulate, simulate_model, solve_scipy

__all__ = ["build", "run_options", "simulate", "simulate_model", "solve_scipy"]
