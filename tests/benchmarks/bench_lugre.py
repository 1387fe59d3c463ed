"""Cost of the LuGre pull test at equal accuracy: Exudyn solvers against scipy LSODA.

Same equations for all (models.lugre_oscillator.rhs; Exudyn evaluates them as a recorded symbolic
function in C++, scipy calls them in Python). Mass 1 kg, k = 2 N/m, dragged at 0.1 m/s, 20 s
of stick-slip, output at 1 kHz. Accuracy: largest |x - x_ref| against scipy Radau at rtol 1e-10,
itself checked against Exudyn DOPRI5 at rtol 1e-10 (printed). LSODA is no reference: its error
stops falling near 4e-6 m (Canudas set) whatever its rtol (measured here).

For every Exudyn implicit step the cheapest LSODA run at least as accurate is found and the
cost ratio printed ("LSODA cannot" when no rtol reaches that accuracy). Cost: CPU time of the
whole call (Exudyn: build, symbolic recording and solve; scipy: the solve), the least of
``--repeat`` runs (3): on a shared machine CPU time is steadier than wall time, and the ratios
are measured in one process.
``--conditioning``: the implicit error at h = 1e-3 ... 1e-4 s as the rig has it, with Newton's
tolerances tightened to 1e-10 / 1e-12, and with z integrated as z / z_bound (all states of
order one): is the error Newton's or the step's?
Run: ``python tests/benchmarks/bench_lugre.py [--repeat N] [--sets Canudas1995,NBR] [--conditioning]``.
"""
import argparse
import os
import sys
import time
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
warnings.simplefilter("ignore")

from models.friction_materials import NAMED_SETS, lugre_from_set  # noqa: E402
from models.lugre_oscillator import Drive, Oscillator  # noqa: E402
from rig.lugre.rig import simulate_model, solve_scipy  # noqa: E402

T = 20.0
LSODA_RTOLS = (1e-5, 1e-6, 1e-7, 1e-8, 1e-10)
STEPS = (1e-3, 5e-4, 2.5e-4, 2e-4, 1e-4)   # each divides the 1 ms output period


def cases():
    """(label, kind, run(model, body, drive) -> Run)."""
    out = [(f"scipy LSODA rtol={r:g}", "lsoda",
            lambda f, b, d, r=r: solve_scipy(f, b, d, T, method="LSODA", rtol=r)) for r in LSODA_RTOLS]
    out += [(f"Exudyn GeneralizedAlpha h={h:g}", "exudyn",
             lambda f, b, d, h=h: simulate_model(f, b, d, T, h=h)) for h in STEPS]
    out += [(f"Exudyn DOPRI5 rtol={r:g}", "dopri",
             lambda f, b, d, r=r: simulate_model(f, b, d, T, solver="DOPRI5", rtol=r)) for r in (1e-6, 1e-8)]
    out += [("scipy Radau rtol=1e-6", "radau", lambda f, b, d: solve_scipy(f, b, d, T, method="Radau", rtol=1e-6))]
    return out


def bench_set(set_name: str, repeat: int) -> None:
    body, drive = Oscillator(1.0, 0.0, 2.0), Drive("pull", Omega=0.1)
    model = lugre_from_set(NAMED_SETS[set_name]())
    ref = solve_scipy(model, body, drive, T, method="Radau", rtol=1e-10)
    check = simulate_model(model, body, drive, T, solver="DOPRI5", rtol=1e-10)
    print(f"\n{set_name}: pull test, {T:g} s simulated (z relaxes at up to "
          f"{model.relaxation_rate(0.2):.3g} 1/s); reference Radau 1e-10, "
          f"Exudyn DOPRI5 1e-10 differs by {np.max(np.abs(check['x_m'] - ref['x_m'])):.1e} m")
    print(f"{'solver':<34}{'CPU s per sim. s':>18}{'max |x err| [m]':>17}{'steps or nfev':>15}")
    rows = []
    for label, kind, run in cases():
        cpu = []
        for _ in range(repeat):
            t0 = time.process_time()
            r = run(model, body, drive)
            cpu.append(time.process_time() - t0)
        cost = min(cpu) / T
        err = float(np.max(np.abs(r["x_m"] - ref["x_m"])))
        count = (r.context["solver_info"].get("nfev") if kind in ("lsoda", "radau")
                 else r.stats.steps if kind == "exudyn" else None)   # DOPRI5: adaptive, not counted
        rows.append((label, kind, cost, err))
        print(f"{label:<34}{cost:>18.4g}{err:>17.2e}{count if count else '-':>15}")
    lsoda = [(c, e, n) for n, k, c, e in rows if k == "lsoda"]
    best = min(e for _, e, _ in lsoda)
    print(f"equal accuracy (LSODA's best error at any rtol: {best:.2e} m):")
    for label, kind, cost, err in rows:
        if kind != "exudyn":
            continue
        ok = [(c, n) for c, e, n in lsoda if e <= err]
        if ok:
            c, n = min(ok)
            print(f"  {label:<32} / cheapest LSODA as accurate ({n}): {cost / c:.2f}")
        else:
            print(f"  {label:<32}: LSODA cannot reach {err:.2e} m at any rtol tried")


def conditioning(set_name: str) -> None:
    """Implicit error with tight Newton tolerances and with a scaled z (see module doc)."""
    import models.lugre_oscillator as osc
    import rig.lugre.rig as lugre_rig

    body, drive = Oscillator(1.0, 0.0, 2.0), Drive("pull", Omega=0.1)
    model = lugre_from_set(NAMED_SETS[set_name]())
    ref = solve_scipy(model, body, drive, T, method="Radau", rtol=1e-10)
    settings, rhs = lugre_rig._settings, lugre_rig.rhs

    def tight(*a):
        ss = settings(*a)
        ss.timeIntegration.newton.relativeTolerance = 1e-10
        ss.timeIntegration.newton.absoluteTolerance = 1e-12
        return ss

    def scaled(t, q, friction, b, d, xp=osc.SCALAR):     # state [q, q', z / z_bound]
        zb = friction.z_bound()
        out = rhs(t, [q[0], q[1], q[2] * zb], friction, b, d, xp)
        return [out[0], out[1], out[2] * (1.0 / zb)]

    print(f"\n{set_name}: implicit error [m] against Radau 1e-10")
    try:
        for h in STEPS:
            errs = []
            for s_fn, r_fn in ((settings, rhs), (tight, rhs), (settings, scaled)):
                lugre_rig._settings, lugre_rig.rhs = s_fn, r_fn
                x = simulate_model(model, body, drive, T, h=h)["x_m"]
                errs.append(float(np.max(np.abs(x - ref["x_m"]))))
            print(f"  h = {h:<8g} as is {errs[0]:.3e}   tight Newton {errs[1]:.3e}   z / z_bound {errs[2]:.3e}")
    finally:
        lugre_rig._settings, lugre_rig.rhs = settings, rhs


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--sets", default="Canudas1995,NBR")
    ap.add_argument("--conditioning", action="store_true", help="only the conditioning check")
    args = ap.parse_args(argv)
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    for name in args.sets.split(","):
        conditioning(name) if args.conditioning else bench_set(name, args.repeat)


if __name__ == "__main__":
    main()
