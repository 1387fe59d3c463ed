"""The experiments of the LuGre rig, in the order ``rig list`` names them.

``wall_s``: wall time of a full run (not ``--quick``), measured on the 2-core machine while
other work shared it (``rig run --all --group lugre``: 63 s in all, 2026-12-15). The five
sec. 5 studies with their readings tables: measured 2026-12-18 at a load average of 16-30 on
the 2 cores (``rig run lugre-transient ...``, docs/findings_lugre.md). Studies are named
(:class:`rig.lazy.Lazy`), imported when one first runs, so that ``rig list`` imports none.
"""
from rig.lazy import Lazy
from rig.lugre import parameters as p
from rig.study import Experiment, no_options

#: Experiment name -> title (what it reproduces).
TITLES = {
    "lugre-stribeck-curves": "002 Fig. 5: g(v) and friction coefficient, 4 linings",
    "lugre-transient": "002 Fig. 6: friction transient at v = 0.1, 0.2, 0.3 m/s",
    "lugre-presliding": "002 Fig. 7: pre-sliding loops, alpha x rpm",
    "lugre-hysteresis": "002 Fig. 8: friction-velocity hysteresis",
    "lugre-breakaway": "002 Fig. 9: break-away force against force rate",
    "lugre-dynamic-response": "002 Fig. 10: response at 100/200/300 rpm, PSD",
    "lugre-vs-stribeck": "002 sec. 4: LuGre against the static Stribeck law, shaft",
    "lugre-linings": "The four linings of Table 1 on the same shaft: stick-slip vs speed",
    "lugre-run": "LuGre rig (mass or shaft), any drive and parameter set",
    "friction-laws": "Three friction laws on each rig: Table 2 case 3, the stern bearing at its critical mu, "
                     "the LuGre pull test",
}


def _experiment(name, study, params, default_duration=None, wall_s=1.0, options=no_options, min_duration=0.0,
                why="", takes_friction=False):
    run = study if isinstance(study, Lazy) else Lazy(f"rig.lugre.studies:{study}")
    return Experiment(name, TITLES[name], "lugre", run, lambda: params, options, default_duration, wall_s,
                      min_duration, why, takes_friction=takes_friction, single_run=name == "lugre-run")


def _sec5(name, study, params, default_duration=None, wall_s=1.0):
    """A sec. 5 study that also reports every reading of Table 1 (rig.lugre.readings)."""
    run = Lazy("rig.lugre.readings:study_with_readings", name, Lazy(f"rig.lugre.studies:{study}"))
    return _experiment(name, run, params, default_duration, wall_s)


EXPERIMENTS = [
    _experiment("lugre-stribeck-curves", "stribeck_curves", p.STRIBECK_SET, wall_s=0.5),
    _sec5("lugre-transient", "transient", p.TRANSIENT_SET, wall_s=4.6),
    _sec5("lugre-presliding", "presliding", p.PRESLIDING_SET, 1.2, wall_s=12.3),
    _sec5("lugre-hysteresis", "hysteresis", p.HYSTERESIS_SET, 1.2, wall_s=57.5),
    _sec5("lugre-breakaway", "breakaway", p.BREAKAWAY_SET, wall_s=436.0),
    _sec5("lugre-dynamic-response", "dynamic_response", p.DYNAMIC_SET, 40.0, wall_s=347.0),
    _experiment("lugre-vs-stribeck", "lugre_vs_stribeck", p.COMPARE_SET, 60.0, wall_s=6.0, min_duration=0.2,
                why="the dominant frequency (0.02-10 Hz) is read on the last half, which needs 10 Hz bins"),
    _experiment("lugre-linings", "linings", p.LININGS_SET, 40.0, wall_s=25.0),
    _experiment("lugre-run", "lugre_run", p.RUN_SET, 20.0, wall_s=1.0, options=Lazy("rig.lugre.rig:run_options"),
                takes_friction=True),
    Experiment("friction-laws", TITLES["friction-laws"], "lugre", Lazy("rig.friction_study:study"),   # three rigs,
               Lazy("rig.friction_study:parameters"), no_options, wall_s=65.0),                  # three laws each
]
