"""The solve loop of rig.engine: chunks that change nothing, exact sample grids of any length,
divergence and solver failure stop loudly, Ctrl-C ends a solve between chunks."""
import math

import exudyn as exu
import numpy as np
import pytest
from exudyn.itemInterface import (
    CoordinateSpringDamper,
    MarkerNodeCoordinate,
    Node1D,
    NodePointGround,
    ObjectMass1D,
    SensorNode,
)

from rig import engine


def oscillator(stiffness=(2 * math.pi) ** 2, x0=1.0, v0=0.0):
    """A unit mass on a spring (1 Hz by default) with a position sensor."""
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    n = mbs.AddNode(Node1D(referenceCoordinates=[0.0], initialCoordinates=[x0], initialVelocities=[v0],
                           name="mass"))
    mbs.AddObject(ObjectMass1D(nodeNumber=n, mass=1.0))
    g = mbs.AddNode(NodePointGround())
    ends = [mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=k, coordinate=0)) for k in (g, n)]
    mbs.AddObject(CoordinateSpringDamper(markerNumbers=ends, stiffness=stiffness))
    s = mbs.AddSensor(SensorNode(nodeNumber=n, storeInternal=True,
                                 outputVariableType=exu.OutputVariableType.Coordinates))
    mbs.Assemble()
    return sc, mbs, s


def fixed_step(mbs, T, h, P, **kw):
    """A fixed-step RK44 solve to T (s), step h, sensors every P (as rig.simulate runs one)."""
    return engine.solve(mbs, engine.solve_settings("RK44", T, h, P), "RK44", sample_period=P, **kw)


@pytest.mark.parametrize("h,P", [(2.5e-4, 5e-4), (1e-3, 1e-2), (1e-3, 1e-3)])
def test_chunks_change_no_step_and_no_sample(h, P):
    T = 20.0
    runs = []
    for chunks in (1, 7, 40):
        sc, mbs, s = oscillator()
        engine.solve(mbs, engine.quiet_settings(T, int(round(T / h)), P), "RK44", sample_period=P, chunks=chunks)
        runs.append(engine.samples(mbs, s, P, T, h))
    for t, x in runs[1:]:
        assert np.array_equal(t, runs[0][0]) and np.array_equal(x, runs[0][1])  # bit-identical
    t, x = runs[0]
    assert len(t) == int(round(T / P)) + 1 and t[-1] == T
    assert np.max(np.abs(x[:, 0] - np.cos(2 * math.pi * t))) < 1e-8  # and right (RK4 at h = 1 ms: 1.6e-9)


@pytest.mark.parametrize("T,h,P", [(80.0, 2.5e-4, 5e-4),   # Exudyn alone writes a sample late at 70.72 s
                                   (400.0, 1e-3, 1e-2)])   # ... and at 302 s
def test_sample_grid_is_exact_past_the_drift(T, h, P):
    sc, mbs, s = oscillator(stiffness=0.0, x0=0.0, v0=1.0)  # x = t: each value tells its own time
    fixed_step(mbs, T, h, P)
    t, x = engine.samples(mbs, s, P, T, h)
    assert len(t) == int(round(T / P)) + 1
    assert np.max(np.abs(x[:, 0] - t)) < 1e-6 * T


def test_longest_allowed_duration_in_steps():
    """3600 s (the longest --duration) sampled at the lab stand's 2000 Hz: 7.2 million samples of
    a one-coordinate node, every sample on its grid (one step per sample: the grid is what
    drifts over a long run; several steps per sample are the test above)."""
    T, h, P = 3600.0, 5e-4, 5e-4
    sc, mbs, s = oscillator(stiffness=0.0, x0=0.0, v0=1.0)
    fixed_step(mbs, T, h, P)
    t, x = engine.samples(mbs, s, P, T, h)
    assert len(t) == 7_200_001 and np.max(np.abs(x[:, 0] - t)) < 1e-5


def test_divergence_stops_the_run_and_names_node_and_time():
    sc, mbs, s = oscillator(stiffness=1e8)  # RK4 needs h < 2.8/1e4 s; 1e-3 s explodes
    with pytest.raises(engine.RunDiverged, match=r"t = .* node 'mass'"):
        fixed_step(mbs, 10.0, 1e-3, 1e-2)


def test_a_rig_check_stops_the_run():
    sc, mbs, s = oscillator()
    check = lambda t: "x beyond 0.5 m" if abs(mbs.GetNodeOutput(0, exu.OutputVariableType.Coordinates)) > 2 else None  # noqa: E731
    fixed_step(mbs, 2.0, 1e-3, 1e-2, check=check)   # |x| <= 1: passes
    sc, mbs, s = oscillator(x0=3.0)
    with pytest.raises(engine.RunDiverged, match=r"run stopped at t = 0.0[45]\d* s: x beyond"):
        fixed_step(mbs, 2.0, 1e-3, 1e-2, check=check)


def test_ctrl_c_ends_the_solve_between_chunks():
    sc, mbs, s = oscillator()
    seen = []

    def on_chunk(t):
        seen.append(t)
        if len(seen) == 3:
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        fixed_step(mbs, 10.0, 1e-3, 1e-2, on_chunk=on_chunk)
    assert seen[-1] < 10.0


def test_a_missing_sample_is_refused():
    sc, mbs, s = oscillator()
    fixed_step(mbs, 1.0, 1e-3, 1e-2)
    with pytest.raises(engine.SolverFailed, match="expected 201"):
        engine.samples(mbs, s, 5e-3, 1.0, 1e-3)   # asked for a finer grid than was written
