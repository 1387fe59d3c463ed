"""What a friction law costs inside an Exudyn solve, and how close a table comes to the law it tabulates.

A mass (1 kg) on a spring (100 N/m) pressed with N = 10 N on a belt at 0.1 m/s, the friction
force from a law of models/friction_laws.py in one ObjectGenericODE2 force function; RK44 at
h = 1e-4 s for 2 s (20,000 steps). Every law is timed against Coulomb, recorded symbolically,
in the same run (median of 3); then the same laws as Python callbacks. Then the table's error
against eq. (9) and the Stribeck curve it tabulates, and the probe's time per law.

Run: .venv/bin/python tests/benchmarks/bench_friction_laws.py
"""
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from models import friction_laws as fl  # noqa: E402
from models.friction_probe import probe  # noqa: E402
from models.numerics import SCALAR  # noqa: E402

M, K, NORMAL, V_BELT, H, T_END = 1.0, 100.0, 10.0, 0.1, 1e-4, 2.0


def eq9_table(n: int) -> fl.Tabulated:
    """eq. (9) at v = 0 and n - 1 geometric points from 0.1 mm/s to 1 m/s."""
    v = np.concatenate([[0.0], np.geomspace(1e-4, 1.0, n - 1)])
    return fl.Tabulated(v=v, mu=fl.Eq9().force(v, 1.0), v_eps=0.0)


def solve_once(law, symbolic: bool) -> float:
    """Wall time (s) of the solve (the build excluded)."""
    import exudyn.itemInterface as ei

    from rig.engine import ESYM, install_symbolic_generic_ode2_force, new_system, quiet_settings, solve

    sc, mbs = new_system()
    node = mbs.AddNode(ei.NodeGenericODE2(referenceCoordinates=[0.0], initialCoordinates=[0.0],
                                          initialCoordinates_t=[0.0], numberOfODE2Coordinates=1))
    obj = mbs.AddObject(ei.ObjectGenericODE2(nodeNumbers=[node], massMatrix=np.eye(1) * M,
                                             stiffnessMatrix=np.eye(1) * K, dampingMatrix=np.zeros((1, 1))))
    if symbolic:
        install_symbolic_generic_ode2_force(mbs, obj, lambda t, q, q_t: [-law.force(q_t[0] - V_BELT, NORMAL, ESYM)],
                                            1)
    else:
        mbs.SetObjectParameter(obj, "forceUserFunction",
                               lambda mbs_, t, item, q, q_t: [-law.force(q_t[0] - V_BELT, NORMAL, SCALAR)])
    mbs.Assemble()
    ss = quiet_settings(T_END, int(round(T_END / H)), 0.01)
    return solve(mbs, ss, "RK44").wall_s


def main():
    laws = {"coulomb (v_eps = 1 mm/s)": fl.Coulomb(v_eps=1e-3), "eq9": fl.Eq9(), "stribeck": fl.Stribeck(v_eps=1e-3),
            **{f"tabulated eq9, {n} points": eq9_table(n) for n in (5, 20, 50, 200)}}
    runs = {(name, sym): [] for name in laws for sym in (True, False)}
    for _ in range(3):          # round-robin: a drift of the shared machine hits every law alike
        for name, sym in runs:
            runs[name, sym].append(solve_once(laws[name], sym))
    med = {key: statistics.median(t) for key, t in runs.items()}
    base = med["coulomb (v_eps = 1 mm/s)", True]
    print(f"{T_END / H:.0f} RK44 steps of a mass on a belt, median of 3; ratio to Coulomb recorded symbolically")
    print(f"{'law':<28s} {'symbolic':>10s} {'ratio':>6s} {'callback':>10s} {'ratio':>6s}")
    for name in laws:
        sym, py = med[name, True], med[name, False]
        print(f"{name:<28s} {sym * 1e3:8.1f} ms {sym / base:6.2f} {py * 1e3:8.1f} ms {py / base:6.2f}")
    v = np.linspace(-1.0, 1.0, 200001)
    s = fl.Stribeck()
    print("table error, max over |v| <= 1 m/s: eq. (9) (geometric points) / mu0; Stribeck (linear points)")
    for n in (10, 20, 40, 80):
        e9 = np.max(np.abs(eq9_table(n).force(v, 1.0) - fl.Eq9().force(v, 1.0))) / fl.Eq9().mu0
        grid = np.linspace(0.0, 1.0, n)
        table = fl.Tabulated(v=grid, mu=s.Fc + (s.Fs - s.Fc) * np.exp(-(grid / s.vs) ** 2) + s.sigma2 * grid,
                             v_eps=s.v_eps)
        es = np.max(np.abs(table.force(v, 1.0) - s.force(v, 1.0)))
        print(f"  {n:3d} points: eq. (9) {100 * e9:.3g} % of mu0, Stribeck {es:.3g}")
    print("probe (N = 2.35 N, speed 0.0126 m/s), median of 5")
    for name, law in {**{n: c() for n, c in fl.LAWS.items() if n != "tabulated"},
                      "tabulated (50)": eq9_table(50)}.items():
        probe(law, 2.35, 0.0126)
        t = []
        for _ in range(5):
            t0 = time.perf_counter()
            probe(law, 2.35, 0.0126)
            t.append(time.perf_counter() - t0)
        print(f"  {name:<16s} {statistics.median(t) * 1e3:6.1f} ms")


if __name__ == "__main__":
    main()
