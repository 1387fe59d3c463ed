"""Identification as in sec. 3 of paper 002 (2023): fit Fc, Fs, vs, sigma2 of eq. (5) to
friction-velocity points by Levenberg-Marquardt with bisquare robust weights, then run the
rig with the fitted lining.

The paper's measured points (its ref. [16], Fig. 2) are not available; this script makes a
stand-in: the NBR curve of Table 1 sampled at 60 speeds in [-1, 1] m/s with noise of 0.002
and four gross outliers, written to OUT_DIR/nbr_points.csv. With your own data, run
`rig fit your.csv --columns v,mu` instead.

Run: ``python scenarios/lugre_fit.py [--out DIR] [--quick]`` (default DIR: runs); ``--quick``
simulates the fitted lining for 2 s instead of 20 s.
"""
import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from models.friction_materials import material_set  # noqa: E402
from models.lugre import steady_friction  # noqa: E402
from rig.experiments import run  # noqa: E402
from rig.lugre.fit import fit_file  # noqa: E402

if __name__ == "__main__":
    ap = argparse.ArgumentParser(description="fit eq. (5) to friction-velocity points, run the fitted lining")
    ap.add_argument("--out", default="runs")
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(2023)
    v = np.concatenate([np.linspace(-1.0, -0.01, 30), np.linspace(0.01, 1.0, 30)])
    nbr = material_set("NBR")  # Table 1
    mu = steady_friction(v, **{k: nbr[k] for k in ("Fc", "Fs", "vs", "sigma2")})
    mu += rng.normal(0.0, 0.002, v.size)
    mu[[5, 20, 40, 50]] += [0.05, -0.06, 0.07, -0.05]
    csv = out / "nbr_points.csv"
    csv.write_text("v,mu\n" + "".join(f"{a:.6g},{b:.6g}\n" for a, b in zip(v, mu)))
    fit = fit_file(csv, out / "fit-nbr_points", columns=("v", "mu"))
    print("fitted:", {k: round(x, 5) for k, x in fit["robust"]["params"].items()})
    outcome = run("lugre-run", fit["robust"]["params"], duration=2.0 if args.quick else 20.0, out=out,
                  quick=args.quick)
    summary = outcome.summary
    print("pull test with the fitted lining: stuck", round(summary["measured"]["stick_fraction"], 3),
          "of the time")
    print(f"wrote {out / 'fit-nbr_points'}/ and {outcome.folder}/")
