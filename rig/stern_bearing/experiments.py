"""The experiments of the stern-bearing rig, in the order ``rig list`` names them.

``wall_s`` is the wall time of a full (not ``--quick``) run measured on the 2-core machine.
"""
from rig.stern_bearing import basin
from rig.stern_bearing import studies as s
from rig.stern_bearing.rig import default_options, study_options
from rig.study import Experiment

GROUP = "stern-bearing"


def _exp(name, run, parameters, default_duration, wall_s, min_duration=0.0, why="") -> Experiment:
    """A study of the paper's switch model; ``shaft-run`` (one run) takes any friction law."""
    title = basin.TITLE if name == basin.NAME else s.TITLES[name]
    one_run = name == "shaft-run"
    return Experiment(name, title, GROUP, run, parameters, default_options if one_run else study_options,
                      default_duration, wall_s, min_duration, why, takes_friction=one_run)


EXPERIMENTS = [
    _exp("shaft-run", s.shaft_run, s.run_parameters, 300.0, 3.0, 1.0,
         "the dominant frequency (0.05-5 Hz) is read on the last 20 %, which needs 5 Hz bins"),
    _exp("shaft-stability-map", s.stability_map, s.stability_parameters, None, 2.0),
    _exp("shaft-critical-curves", s.critical_curves_study, s.stability_parameters, None, 4.0),
    _exp("shaft-kbm-amplitudes", s.kbm_study, s.kbm_parameters, 305.0, 8.0),
    _exp("shaft-linear-vs-numerical", s.linear_vs_numerical, s.linear_vs_numerical_parameters, 250.0, 150.0),
    _exp("shaft-amplitudes", s.amplitudes_study, s.amplitude_parameters, 300.0, 110.0),
    _exp(basin.NAME, basin.basin_study, basin.basin_parameters, 150.0, 600.0),
]
