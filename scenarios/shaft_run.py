"""One run of the stern-bearing rig: the slider released next to its equilibrium.

Set-up: the amplitude-study set as it is (the stick-slip case mu = 0.43, F = 15 N,
k_nl = 5 N/m^3, v_b = 0.15 m/s), 300 s from x_e + 0.01 m. Try ``--set mu=0.31`` (pure slip)
or ``--set mu=0.25`` (stable).

Run: ``python scenarios/shaft_run.py [--out DIR] [--quick] [--set NAME=VALUE]``.
"""
from _run import main


def report(s) -> str:
    m, amp = s["measured"], s["measured"]["steady_amplitudes"]
    return (f"{m['regime']}: amplitudes x {amp['x']:.4f} m, y {amp['y']:.4f} m, stick "
            f"{100 * amp['stick_fraction']:.0f} % of the time, {m['dominant_frequency_hz']:.3f} Hz "
            f"(linear critical mu {m['critical_mu_linear']:.3f})")


if __name__ == "__main__":  # the sweeps start worker processes that import this file
    main("shaft-run", {}, report)
