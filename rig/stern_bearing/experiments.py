"""The experiments of the stern-bearing rig, in the order ``rig list`` names them.

``wall_s`` is the wall time of a full (not ``--quick``) run measured on the 2-core machine.
Studies, parameter sets and options are named (:class:`rig.lazy.Lazy`), imported when a run or
``rig show`` first needs them, so that ``rig list`` imports none of them.
"""
from rig.lazy import Lazy
from rig.study import Experiment

GROUP = "stern-bearing"

#: Experiment name -> title (what it reproduces).
TITLES = {
    "shaft-run": "Stern bearing: one rig run (trajectories, phase portrait, spectrum)",
    "shaft-stability-map": "Stern bearing Figs. 4-5: eigenvalues over (mu, F), k_nl = 0 and 5",
    "shaft-critical-curves": "Stern bearing Figs. 6-9: critical mu over F and c1",
    "shaft-kbm-amplitudes": "Stern bearing Figs. 10-11: KBM against the rig, mu = 0.31 and 0.43",
    "shaft-linear-vs-numerical": "Stern bearing Fig. 12: linear vs numerical stability, k_nl = 10",
    "shaft-amplitudes": "Stern bearing Figs. 13-16: amplitudes over mu, c1, F, k_nl",
    "shaft-basin": "Stern bearing Fig. 12: basin of the stick-slip cycle over (mu, F) and release, k_nl = 10",
}

def _exp(name, study, parameters, default_duration, wall_s, min_duration=0.0, why="", min_rate=0.0,
         rate_why="") -> Experiment:
    """A study of the paper's switch model; ``shaft-run`` (one run) takes any friction law."""
    module = "rig.stern_bearing.basin" if name == "shaft-basin" else "rig.stern_bearing.studies"
    one_run = name == "shaft-run"
    options = "default_options" if one_run else "study_options"
    return Experiment(name, TITLES[name], GROUP, Lazy(f"{module}:{study}"),
                      Lazy(f"rig.stern_bearing.study_sets:{parameters}"), Lazy(f"rig.stern_bearing.rig:{options}"),
                      default_duration, wall_s, min_duration, why, min_rate, rate_why, takes_friction=one_run,
                      single_run=one_run)


EXPERIMENTS = [
    _exp("shaft-run", "shaft_run", "run_parameters", 300.0, 3.0, 1.0,
         "the dominant frequency (0.05-5 Hz) is read on the last 20 %, which needs 5 Hz bins", 10.0,
         "the dominant frequency is read in 0.05-5 Hz"),
    _exp("shaft-stability-map", "stability_map", "stability_parameters", None, 2.0),
    _exp("shaft-critical-curves", "critical_curves_study", "stability_parameters", None, 4.0),
    _exp("shaft-kbm-amplitudes", "kbm_study", "kbm_parameters", 305.0, 8.0),
    _exp("shaft-linear-vs-numerical", "linear_vs_numerical", "linear_vs_numerical_parameters", 250.0, 150.0),
    _exp("shaft-amplitudes", "amplitudes_study", "amplitude_parameters", 300.0, 110.0),
    _exp("shaft-basin", "basin_study", "basin_parameters", 150.0, 600.0),
]
