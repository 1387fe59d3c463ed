"""What one run may cost, stated and checked before it starts.

A run keeps every sample of every signal in memory and writes them (``signals.parquet``,
``run.rrd``, the figure), and its solver takes every step: a sample rate or a step far from
the defaults can ask for more than the machine holds or than anyone waits for (``--set
dt_out=1e-9`` on a 1 s LuGre run: 1e9 samples). :func:`check_run_size` refuses such a run
before anything is built, naming the parameter and the limit; ``--yes`` (:func:`allow_large`)
raises the limits :data:`LARGE` times, never further.
"""
from __future__ import annotations

import math

from models.parameters import ALIASES, ParameterError

#: Samples of each signal a run may have (the defaults take 2e4-6e4; 1e6 samples of a lab-stand
#: run's 25 signals are 200 MB in memory, as much again on disk).
MAX_SAMPLES = 1_000_000
#: Solver steps a run may take (the defaults take 4e4-3e5; RK44 runs some 1e6 steps a minute).
MAX_STEPS = 50_000_000
#: How many times more ``--yes`` allows.
LARGE = 20
_STATE = {"large": False}


def allow_large(yes: bool = True) -> None:
    """Allow runs up to :data:`LARGE` times the limits in this process (``--yes``)."""
    _STATE["large"] = bool(yes)


def aka(name: str) -> str:
    """The aliases a user may have typed for ``name`` (:data:`models.parameters.ALIASES`), as
    `` (alias a, b)`` for a message, or ""."""
    names = [a for a, (target, _, _) in ALIASES.items() if target == name]
    return f" (alias {', '.join(names)})" if names else ""


def _check(count: float, limit: int, what: str, fix: str) -> None:
    allowed = limit * (LARGE if _STATE["large"] else 1)
    if count > allowed:
        more = "" if _STATE["large"] else f"; --yes allows up to {limit * LARGE:.3g}"
        raise ParameterError(f"{what} make {count:.3g}, more than the {allowed:.3g} a run may have{more}: {fix}")


def check_run_size(sample_rate: float, duration: float, h: float | None = None) -> None:
    """Refuse a run of ``duration`` s sampled at ``sample_rate`` Hz with more than
    :data:`MAX_SAMPLES` samples per signal, or (a fixed step ``h`` s) more than
    :data:`MAX_STEPS` steps (:data:`LARGE` times either with :func:`allow_large`)."""
    samples = math.floor(duration * sample_rate + 1e-9) + 1
    _check(samples, MAX_SAMPLES, f"sample_rate = {sample_rate:g} Hz{aka('sample_rate')} over {duration:g} s "
           "(samples of each signal)", "lower the sample rate or the duration")
    if h is not None:
        _check(duration / h, MAX_STEPS, f"h = {h:g} s over {duration:g} s (steps)",
               "raise h or shorten the duration")


def check_steps(steps: float, what: str, fix: str) -> None:
    """Refuse a solve of more than :data:`MAX_STEPS` steps (an estimate for an adaptive solver);
    ``what`` says what makes them, ``fix`` what to change."""
    _check(steps, MAX_STEPS, what, fix)
