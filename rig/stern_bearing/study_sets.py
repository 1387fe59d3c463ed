"""The parameter sets of the stern-bearing studies (what ``rig show NAME`` prints), apart from the
studies themselves so that reading them imports no study, view or solver of a reference."""
from __future__ import annotations

from models import stern_bearing as sb
from models.parameters import Parameter, ParameterSet
from rig.stern_bearing.rig import parameters


def _release() -> Parameter:
    return Parameter("dx0", 0.01, "m", "chosen: the paper's 'slightly perturbed' equilibrium",
                     low=0.0, low_open=True, description="initial horizontal offset from equilibrium")


def run_parameters() -> ParameterSet:
    """The amplitude-study set, the release dx0 and the rig's controls (runs sampled at 5 ms)."""
    return parameters(sb.amplitude_parameters(), _release())


def kbm_parameters() -> ParameterSet:
    """:func:`run_parameters` and the number of harmonics of the harmonic balance."""
    n = Parameter("n_harmonics", 8, "-", "chosen: the amplitude converges to 1e-6 by N = 5",
                  low=1, high=32, description="harmonics of the harmonic balance (1: what first-order KBM keeps)")
    p = run_parameters()
    return ParameterSet(p.name, [p.parameter(k) for k in p] + [n], p.note)


def stability_parameters() -> ParameterSet:
    """The paper's stability-study set (eigenvalues only: no release, no rig controls)."""
    return sb.paper_parameters()


def linear_vs_numerical_parameters() -> ParameterSet:
    """Fig. 12: the stability set at k_nl = 10 (the paper's red dot F = 35 N, mu = 0.87); the
    grid runs are sampled at 10 ms (the red dot at :data:`RED_DOT_SAMPLE_PERIOD`)."""
    base = sb.paper_parameters()
    fig12 = {"k_nl": (10.0, "paper, Fig. 12"), "F": (35.0, "paper, Fig. 12 red dot"),
             "mu": (0.87, "paper, Fig. 12 red dot")}
    return parameters(sb.with_values(base, "SternBearing2023_Fig12", fig12, base.note), _release(),
                      sample_rate=100.0)


def amplitude_parameters() -> ParameterSet:
    """The amplitude-study set, the release dx0 and the controls (sweep runs sampled at 10 ms)."""
    return parameters(sb.amplitude_parameters(), _release(), sample_rate=100.0)


def basin_parameters() -> ParameterSet:
    """The Fig. 12 set (k_nl = 10; F = 35 N, mu = 0.87: the red dot and the map's preload) and
    the rig's controls (runs sampled at 10 ms)."""
    base = sb.paper_parameters()
    fig12 = {"k_nl": (10.0, "paper, Fig. 12"), "F": (35.0, "paper, Fig. 12 red dot; the (mu, release) map"),
             "mu": (0.87, "paper, Fig. 12 red dot")}
    return parameters(sb.with_values(base, "SternBearing2023_Fig12", fig12, base.note), sample_rate=100.0)
