"""The lab stand of paper 001: a block on a moving belt with an imbalance exciter and an
angle-bar pendulum (Table 2 cases, Fig. 4 bifurcation).

``build(params, options, programs=None, state0=None)`` assembles the Exudyn model;
``simulate(params, options=None, duration=10.0)`` runs it and returns a :class:`rig.run.Run`;
``measure(run)`` gives the paper's figures of merit. Parameters, options and speed programs
come from ``models.lab_stand`` (re-exported here).

>>> run = simulate(machine_driven_chain_table1(), lab_stand_options(model="full"), duration=0.2)
>>> run.options["model"], run["belt_speed_m_s"].shape
('full', (401,))
"""
from models.drive_programs import Constant, LinearSweep
from models.lab_stand import Programs, default_programs, lab_stand_options, machine_driven_chain_table1
from rig.lab_stand.cases import CASES
from rig.lab_stand.measures import measure
from rig.lab_stand.rig import build, simulate

__all__ = ["build", "simulate", "measure", "CASES", "machine_driven_chain_table1", "lab_stand_options",
           "default_programs", "Programs", "Constant", "LinearSweep"]
