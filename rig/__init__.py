"""friction-rig: the virtual test rig (Exudyn builds, runs, analysis, Rerun recording, CLI)."""
__version__ = "0.1.0"


def runs(experiment: str | None = None, out="runs", where=()):
    """The kept runs under ``out`` as a pandas ``DataFrame``, newest first (``rig runs``;
    :func:`rig.runs_table.runs`): e.g. ``rig.runs("case4", where=["k1>380"])``."""
    from rig.runs_table import runs as table

    return table(experiment, out, where)
