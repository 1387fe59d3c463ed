"""Figs. 4-5: eigenvalues of the linearized slider over the (mu, F) plane.

Set-up: the paper's stability-study values as they are (m = 1 kg, k = 12, k1 = 20, k2 = 10 N/m,
c1 = c2 = 0.1 N s/m, v_b = 0.5 m/s); the study maps k_nl = 0 (Fig. 4) and 5 N/m^3 (Fig. 5).
The paper: two modes merge at mu = 1.02 for k_nl = 0, whatever F.

Run: ``python scenarios/shaft_stability_map.py [--out DIR] [--quick] [--set NAME=VALUE]``.
"""
from _run import main


def report(s) -> str:
    m = s["measured"]
    return (f"k_nl = 0: critical mu {m['k_nl_0']['critical_mu_min']:.4f} .. {m['k_nl_0']['critical_mu_max']:.4f} "
            f"over F (closed form {m['closed_form_mu_c_knl0']:.4f}); k_nl = 5: "
            f"{m['k_nl_5']['critical_mu_min']:.3f} .. {m['k_nl_5']['critical_mu_max']:.3f}; "
            f"map time {m['k_nl_5']['map_time_s']:.2f} s")


if __name__ == "__main__":  # the sweeps start worker processes that import this file
    main("shaft-stability-map", {}, report)
