"""The independent multibody model of the rotor-body system in Exudyn.

Imports only :mod:`rotorbody.model.params` (the shared parameter set) and, for aerodynamic loads,
the sectional aerodynamics of :mod:`rotorbody.aero.strip_theory`. ``tree``: the kinematic-tree model
and its linearisation; ``multiblade``: its modes in multiblade coordinates; ``scales``: the
dimensional realisation. See ``docs/multibody.md``.
"""
