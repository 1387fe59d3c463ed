"""Cost of a simulated second of the LuGre pull test: Exudyn solvers against scipy solve_ivp.

Same equations for all (models.lugre_oscillator.rhs; Exudyn evaluates them as a recorded symbolic function
in C++, scipy calls them in Python). Mass 1 kg, k = 2 N/m, dragged at 0.1 m/s, 20 s of
stick-slip, output at 1 kHz. Accuracy: largest |x - x_ref| against LSODA at rtol 1e-10.
Median wall time of 3 runs. Run: ``python tests/benchmarks/bench_lugre.py``.
"""
import statistics
import sys
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
warnings.simplefilter("ignore")

from models.friction_materials import NAMED_SETS, lugre_from_set  # noqa: E402
from models.lugre_oscillator import Drive, Oscillator  # noqa: E402
from rig.lugre.rig import simulate_model as simulate  # noqa: E402
from rig.lugre.rig import solve_scipy  # noqa: E402

T = 20.0
CASES = [("Exudyn GeneralizedAlpha h=5e-4", lambda f, b, d: simulate(f, b, d, T, h=5e-4)),
         ("Exudyn GeneralizedAlpha h=2e-4", lambda f, b, d: simulate(f, b, d, T, h=2e-4)),
         ("Exudyn DOPRI5 rtol=1e-6", lambda f, b, d: simulate(f, b, d, T, solver="DOPRI5", rtol=1e-6)),
         ("Exudyn RK44 (stable step)", lambda f, b, d: simulate(f, b, d, T, solver="RK44")),
         ("scipy LSODA rtol=1e-8", lambda f, b, d: solve_scipy(f, b, d, T, method="LSODA", rtol=1e-8)),
         ("scipy Radau rtol=1e-6", lambda f, b, d: solve_scipy(f, b, d, T, method="Radau", rtol=1e-6))]


def main():
    body, drive = Oscillator(1.0, 0.0, 2.0), Drive("pull", Omega=0.1)
    for set_name in ("Canudas1995", "NBR"):
        model = lugre_from_set(NAMED_SETS[set_name]())
        ref = solve_scipy(model, body, drive, T, method="LSODA", rtol=1e-10)
        print(f"\n{set_name}: pull test, {T:g} s simulated "
              f"(z relaxes at up to {model.relaxation_rate(0.2):.3g} 1/s)")
        print(f"{'solver':<34}{'s per simulated s':>18}{'max |x err| [m]':>18}")
        costs = {}
        for name, run in CASES:
            walls = []
            for _ in range(3):
                r = run(model, body, drive)
                walls.append(r.stats.wall_s)
            costs[name] = statistics.median(walls) / T
            print(f"{name:<34}{costs[name]:>18.4g}{np.max(np.abs(r['x_m'] - ref['x_m'])):>18.2e}")
        best_exu = min((c, n) for n, c in costs.items() if n.startswith("Exudyn"))
        for ref_name in ("scipy LSODA rtol=1e-8", "scipy Radau rtol=1e-6"):
            print(f"ratio {best_exu[1]} / {ref_name}: {best_exu[0] / costs[ref_name]:.2f}")


if __name__ == "__main__":
    main()
