"""What watching a run live costs the solve, and what writing its recording costs.

Run: ``python tests/benchmarks/bench_live.py [--repeat 5] [--duration 20]``.

The 20 s lab-stand case 4 is solved alternately without and with a live stream
(:class:`rig.viewer.LiveStream`) into a Rerun gRPC server started here on a free loopback
port (``rerun --serve-grpc --bind 127.0.0.1``: it receives and keeps the data as a viewer
would, without a window). Prints the median solve times and their ratio (the aim: live
costs at most 20 %), the rows the stream sent, and the time and size of the run's recording
(``Run.to_rerun``). Timings on a shared machine vary; run it on an idle one for figures.
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from rig import viewer  # noqa: E402
from rig.lab_stand.cases import CASES  # noqa: E402
from rig.lab_stand.rig import simulate  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--duration", type=float, default=20.0)
    a = ap.parse_args()
    os.environ.setdefault("XDG_CONFIG_HOME", tempfile.mkdtemp(prefix="bench-live-"))  # Rerun's analytics file
    case = CASES[4]
    p, options = case.parameters(), case.options()
    port = viewer.free_port()
    server = viewer.ViewerProcess(["--serve-grpc", "--bind", "127.0.0.1", "--port", str(port)], "127.0.0.1", port,
                                  "gRPC server")
    if not server.wait_listening():
        print("the gRPC server did not start", file=sys.stderr)
        return 1
    try:
        plain, live, rows = [], [], 0
        simulate(p, options, 1.0)   # warm up: imports, first symbolic recording
        for _ in range(a.repeat):
            plain.append(simulate(p, options, a.duration).stats.wall_s)
            stream = viewer.LiveStream(viewer.grpc_url("127.0.0.1", port), viewer._live_labels("lab-stand"))
            run = simulate(p, options, a.duration, stream=stream)
            live.append(run.stats.wall_s)
            rows = stream.rows_sent
            stream.close()
        t_plain, t_live = statistics.median(plain), statistics.median(live)
        print(f"case 4, {a.duration:g} s simulated, median of {a.repeat}:")
        print(f"  solve without a viewer   {t_plain:.3f} s")
        print(f"  solve streaming live     {t_live:.3f} s  ({rows} sensor rows sent per run)")
        print(f"  ratio live / plain       {t_live / t_plain:.3f}  (aim: <= 1.20)")
        times = []
        for _ in range(3):
            path = Path(tempfile.mkdtemp()) / "run.rrd"
            t0 = time.perf_counter()
            run.to_rerun(path)
            times.append(time.perf_counter() - t0)
        print(f"  recording (Run.to_rerun) {statistics.median(times):.3f} s, {path.stat().st_size / 1e6:.2f} MB")
    finally:
        server.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
