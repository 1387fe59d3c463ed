"""The physics as mathematics: friction laws, parameter sets, reference ODEs (numpy/scipy only).

One way to read parameters: a function of a model's named parameters takes them as one mapping
``p`` (a ParameterSet, or a plain dict whose entries may be arrays) and reads each by name,
``p["k1"]``, and a component built from a set (``BaseContact.of(p)``) reads it the same way;
only a law of a few values called inside a simulation (``contact_force(y, k2, k_nl)``) takes
them as arguments, and nothing reads parameters from a function's signature.
"""
