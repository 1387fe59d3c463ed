"""Shared command line of the scenario scripts: ``--out DIR``, ``--quick``, ``--set NAME=VALUE``,
``--duration S`` (as ``rig run``)."""
import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from models.parameters import parse_assignments  # noqa: E402
from rig.experiments import run  # noqa: E402


def main(experiment, settings: dict, report) -> dict:
    """Run ``experiment`` (a name or an ``Experiment``) with the scenario's ``settings``
    (overridable by ``--set``) into ``--out``; print ``report(summary)``."""
    from rig.experiments import get
    exp = get(experiment if isinstance(experiment, str) else experiment.name)
    ap = argparse.ArgumentParser(description=exp.title)
    ap.add_argument("--out", default="runs")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    ap.add_argument("--duration", type=float, metavar="S", help="simulated time in s (time simulations only)")
    args = ap.parse_args()
    outcome = run(exp, {**settings, **parse_assignments(args.set)}, duration=args.duration, out=Path(args.out),
                  quick=args.quick, draw_aside=True)
    print(report(outcome.summary))
    print(f"wrote {outcome.folder}/ in {outcome.summary['wall_time_s']:.1f} s")
    return outcome.summary
