"""Speed of the stern-bearing rig (prints figures; not part of the default test run).

    .venv/bin/python tests/benchmarks/bench_stern_bearing.py

* a 200 x 200 (mu, F) eigenvalue map on one core (target < 2 s);
* critical curve (120 F values, scan + bisection);
* one Exudyn rig run of 300 s at h = 1e-3 and the same with the scipy reference;
* a small numerical stability boundary (4 x 4 grid, 250 s each) on 2 workers.
"""
import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")  # one core for the map
sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

import numpy as np  # noqa: E402

from models import stern_bearing as sb  # noqa: E402
from models.stern_bearing_ref import simulate as reference  # noqa: E402
from rig.sweep import run_sweep  # noqa: E402

BASE = dict(m=1.0, k=12.0, k1=20.0, k2=10.0, theta_deg=45.0, c1=0.1, c2=0.1)


def best_of(n, fn):
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times), float(np.median(times))


def main():
    mu = np.linspace(0, 2, 200)[None, :]
    F = np.linspace(0.25, 50, 200)[:, None]
    best, med = best_of(5, lambda: sb.eigenvalues({**BASE, "F": F, "k_nl": 5.0, "mu": mu}))
    print(f"200x200 eigenvalue map (k_nl = 5, equilibrium + eigvals): best {best:.3f} s, median {med:.3f} s "
          "(target < 2 s)")
    best, med = best_of(3, lambda: sb.critical_mu({**BASE, "F": np.linspace(0.25, 50, 120), "k_nl": 5.0}))
    print(f"critical curve, 120 F values: best {best:.3f} s, median {med:.3f} s")

    from rig.stern_bearing import rig as rig_sb
    from rig.stern_bearing import studies, study_sets
    p = rig_sb.parameters(sample_rate=100.0)  # mu = 0.43, F = 15 N, k_nl = 5, v_b = 0.15 m/s
    best, med = best_of(3, lambda: rig_sb.simulate(p, duration=300.0))
    print(f"Exudyn rig, 300 s stick-slip at h = 1e-3 (300k RK4 steps): best {best:.2f} s, median {med:.2f} s")
    eq = sb.equilibrium(p)
    best, med = best_of(1, lambda: reference(p, z0=[float(eq.x) + 0.01, float(eq.y), 0, 0], t_end=300.0))
    print(f"scipy event-driven reference, same run: {best:.2f} s")

    base = study_sets.linear_vs_numerical_parameters()  # v_b = 0.5 m/s, k_nl = 10
    points = [{"F": f, "mu": m} for f in (5.0, 15.0, 30.0, 45.0) for m in (0.3, 0.6, 0.9, 1.2)]
    with tempfile.TemporaryDirectory() as d:
        res = run_sweep(studies.sweep_point_for(base, 250.0), points, Path(d) / "cache.jsonl",
                        workers=studies.WORKERS, progress=None)
    print(f"numerical boundary, 16 points x 250 s on {studies.WORKERS} workers: wall {res.elapsed_s:.1f} s, "
          f"{np.nansum(res.wall_s):.1f} s summed over points ({len(res.failed)} failed)")


if __name__ == "__main__":
    main()
