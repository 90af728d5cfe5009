"""The independent multibody model of the rotor-body system in Exudyn.

Imports only :mod:`analytic.params` (the shared parameter set) and, for aerodynamic loads,
the sectional aerodynamics of :mod:`analytic`. ``tree``: the kinematic-tree model and its
linearisation; ``multiblade``: its modes in multiblade coordinates; ``scales``: the
dimensional realisation. See ``docs/multibody.md``.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("rotorbody")
except PackageNotFoundError:  # a source tree that is not installed
    __version__ = "unknown"
