"""The lab stand of paper 001: a block on a moving belt with an imbalance exciter and an
angle-bar pendulum (Table 2 cases, Fig. 4 bifurcation).

``build(params, options, programs=None, state0=None)`` assembles the Exudyn model;
``simulate(params, options=None, duration=10.0)`` runs it and returns a :class:`rig.run.Run`;
``measure(run)`` gives the paper's figures of merit. Parameters, options and speed programs
come from ``models.lab_stand`` (re-exported here). Each name is imported when first read
(:func:`rig.lazy.attributes`), so that importing a part of the rig does not load Exudyn.

>>> from rig.lab_stand import lab_stand_options, machine_driven_chain_table1, simulate
>>> run = simulate(machine_driven_chain_table1(), lab_stand_options(model="full"), duration=0.2)
>>> run.options["model"], run["belt_speed_m_s"].shape
('full', (401,))
"""
from rig.lazy import attributes

_EXPORTS = {"build": "rig.lab_stand.rig", "simulate": "rig.lab_stand.rig", "measure": "rig.lab_stand.measures",
            "CASES": "rig.lab_stand.cases", "machine_driven_chain_table1": "models.lab_stand",
            "lab_stand_options": "models.lab_stand", "default_programs": "models.lab_stand",
            "Programs": "models.lab_stand", "Constant": "models.drive_programs", "LinearSweep": "models.drive_programs"}
__all__ = list(_EXPORTS)
__getattr__ = attributes(__name__, _EXPORTS)
