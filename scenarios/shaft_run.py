"""One run of the stern-bearing rig: the slider released next to its equilibrium.

Set-up: the amplitude-study set as it is (the stick-slip case mu = 0.43, F = 15 N,
k_nl = 5 N/m^3, v_b = 0.15 m/s), 300 s from x_e + 0.01 m. Try ``--set mu=0.31`` (pure slip)
or ``--set mu=0.25`` (stable).

Run: ``python scenarios/shaft_run.py [--out DIR] [--quick] [--set NAME=VALUE]``.
"""
from _run import main

if __name__ == "__main__":  # the sweeps start worker processes that import this file
    main("shaft-run", {},
         lambda s: (lambda m: f"{m['regime']}: amplitudes x {m['steady_amplitudes']['x']:.4f} m, "
                              f"y {m['steady_amplitudes']['y']:.4f} m, stick {100 * m['steady_amplitudes']['stick_fraction']:.0f} % "
                              f"of the time, {m['dominant_frequency_hz']:.3f} Hz (linear critical mu "
                              f"{m['critical_mu_linear']:.3f})")(s["measured"]))
