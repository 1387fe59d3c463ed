"""Figs. 10-11: KBM amplitudes (sgn = 1 and variable sgn) against numerical integration.

Set-up: the amplitude-study set as it is (the paper's table is lost: F = 15 N,
k_nl = 5 N/m^3, v_b = 0.15 m/s, where the paper's two regimes occur); the study runs
mu = 0.31 (pure slip) and 0.43 (stick-slip), 305 s from the perturbed equilibrium, the last
5 s shown.

Run: ``python scenarios/shaft_kbm_amplitudes.py [--out DIR] [--quick] [--set NAME=VALUE]``.
"""
from _run import main


def report(s) -> str:
    lines = []
    for case, c in s["measured"]["cases"].items():
        kbm = "; ".join(f"{v}: " + ", ".join(f"{q} {c[f'kbm_{v}'][q]['kbm']:.4f} "
                                             f"({100 * c[f'kbm_{v}'][q]['relative_error']:+.0f} %)" for q in "xy")
                        for v in ("slip", "stick-slip"))
        lines.append(f"{case}: {c['regime']}; numerical x {c['numerical']['x']:.4f} m, "
                     f"y {c['numerical']['y']:.4f} m; {kbm}")
    return "\n".join(lines)


if __name__ == "__main__":  # the sweeps start worker processes that import this file
    main("shaft-kbm-amplitudes", {}, report)
