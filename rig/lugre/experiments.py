"""The experiments of the LuGre rig, in the order ``rig list`` names them.

``wall_s``: wall time of a full run (not ``--quick``), measured on the 2-core machine while
other work shared it (``rig run --all --group lugre``: 63 s in all, 2026-12-15). The five
sec. 5 studies with their readings tables: measured 2026-12-18 at a load average of 16-30 on
the 2 cores (``rig run lugre-transient ...``, docs/findings_lugre.md).
"""
from rig import friction_study
from rig.lugre import parameters as p
from rig.lugre import studies
from rig.lugre.readings import with_readings
from rig.lugre.rig import run_options
from rig.study import Experiment, no_options


def _experiment(name, run, params, default_duration=None, wall_s=1.0, options=no_options, min_duration=0.0,
                why="", takes_friction=False):
    return Experiment(name, studies.TITLES[name], "lugre", run, lambda: params, options,
                      default_duration, wall_s, min_duration, why, takes_friction)


def _sec5(name, study, params, default_duration=None, wall_s=1.0):
    """A sec. 5 study that also reports every reading of Table 1 (rig.lugre.readings)."""
    return _experiment(name, with_readings(name, study), params, default_duration, wall_s)


EXPERIMENTS = [
    _experiment("lugre-stribeck-curves", studies.stribeck_curves, p.STRIBECK_SET, wall_s=0.5),
    _sec5("lugre-transient", studies.transient, p.TRANSIENT_SET, wall_s=4.6),
    _sec5("lugre-presliding", studies.presliding, p.PRESLIDING_SET, 1.2, wall_s=12.3),
    _sec5("lugre-hysteresis", studies.hysteresis, p.HYSTERESIS_SET, 1.2, wall_s=57.5),
    _sec5("lugre-breakaway", studies.breakaway, p.BREAKAWAY_SET, wall_s=436.0),
    _sec5("lugre-dynamic-response", studies.dynamic_response, p.DYNAMIC_SET, 40.0, wall_s=347.0),
    _experiment("lugre-vs-stribeck", studies.lugre_vs_stribeck, p.COMPARE_SET, 60.0, wall_s=6.0, min_duration=0.2,
                why="the dominant frequency (0.02-10 Hz) is read on the last half, which needs 10 Hz bins"),
    _experiment("lugre-linings", studies.linings, p.LININGS_SET, 40.0, wall_s=25.0),
    _experiment("lugre-run", studies.lugre_run, p.RUN_SET, 20.0, wall_s=1.0, options=run_options, takes_friction=True),
    friction_study.EXPERIMENT,      # the three rigs under three laws each
]
