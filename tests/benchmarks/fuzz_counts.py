"""Counts of the fuzz table by outcome: ``python tests/benchmarks/fuzz_counts.py [--list KIND]``.

Runs every case of ``tests/fuzz_table.py`` (bad command lines and API calls) with the
simulation guard on and prints how many were refused cleanly, gave a traceback, hung, started
a simulation (not refused up front), exited with another code, did not name the input, or
created/changed/removed a file (an in-range extreme that reached the solve is counted apart:
it was not refused, and need not be); ``--list KIND`` prints those cases.
"""
import collections
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from fuzz_table import api_cases, cli_cases, guard, try_case  # noqa: E402


def main(argv):
    show = argv[argv.index("--list") + 1] if "--list" in argv else None
    t0 = time.perf_counter()
    counts = collections.Counter()
    with tempfile.TemporaryDirectory() as tmp, guard():
        for kind, cases in (("cli", cli_cases()), ("api", api_cases())):
            for i, case in enumerate(cases):
                outcome = try_case(case, Path(tmp) / f"{kind}{i}")
                counts[(kind, "ok, in range: reached the solve" if outcome.detail == "reached the solve"
                        else outcome.kind)] += 1
                if show in (outcome.kind, "all") and outcome.kind != "ok":
                    print(f"{outcome.kind:10} {case.label}: {outcome.detail}")
    for kind in ("cli", "api"):
        total = sum(v for (k, _), v in counts.items() if k == kind)
        print(f"{kind}: {total} cases: " + ", ".join(f"{o} {v}" for (k, o), v in sorted(counts.items()) if k == kind))
    print(f"wall {time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main(sys.argv[1:])
