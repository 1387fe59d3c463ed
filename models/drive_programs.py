"""Speed programs: belt speed v_b(t) or rotor speed omega(t) as functions of time.

A program is evaluated with an array namespace ``xp`` that provides ``minimum`` / ``maximum``
(numpy by default), so that the rig can record the same expression into Exudyn's symbolic
engine and keep it out of Python during a run.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from models.numerics import NUMPY


@dataclass(frozen=True)
class Constant:
    """A constant speed (m/s for the belt, rad/s for a rotor)."""

    value: float

    def __call__(self, t, xp=NUMPY):
        return self.value + 0.0 * t

    def distance(self, t, xp=NUMPY):
        """The travel (m for the belt, rad for a rotor) from t = 0 to ``t``."""
        return self.value * t


@dataclass(frozen=True)
class LinearSweep:
    """Linear change from ``start`` to ``end`` over ``duration`` s starting at ``t0``; holds after.

    Table 2 of the lab-stand paper: the pulley speed falls linearly from 7.2 deg/s to 0 in 20 s.
    """

    start: float
    end: float
    duration: float
    t0: float = 0.0

    def __post_init__(self):
        if not self.duration > 0:
            raise ValueError(f"LinearSweep duration must be > 0 s, got {self.duration!r}")

    def __call__(self, t, xp=NUMPY):
        s = xp.minimum(xp.maximum((t - self.t0) / self.duration, 0.0), 1.0)
        return self.start + (self.end - self.start) * s

    def distance(self, t, xp=NUMPY):
        """The travel from t = 0 to ``t`` (t >= 0): the integral of the program.

        >>> float(LinearSweep(2.0, 0.0, 1.0).distance(3.0))
        1.0
        """
        s = xp.minimum(xp.maximum((t - self.t0) / self.duration, 0.0), 1.0)
        past = xp.maximum(t - self.t0 - self.duration, 0.0)
        return self.start * t + (self.end - self.start) * (0.5 * self.duration * s * s + past)


def belt_speed_from_pulley(deg_per_s: float, r_bp: float) -> float:
    """Belt speed (m/s) of a pulley of radius ``r_bp`` (m) turning at ``deg_per_s``.

    >>> round(belt_speed_from_pulley(7.2, 0.1), 6)
    0.012566
    """
    return math.radians(deg_per_s) * r_bp
