"""The reduced-order rotor-body model of the paper, derived symbolically.

Physics (:mod:`analytic.params`, :mod:`analytic.presets`, :mod:`analytic.kinematics`,
:mod:`analytic.blades`, :mod:`analytic.derive`, :mod:`analytic.aerodynamics`,
:mod:`analytic.inflow`), numerics (:mod:`analytic.codegen`, :mod:`analytic.system`,
:mod:`analytic.aeroelastic`, :mod:`analytic.hover_trim`, :mod:`analytic.trim`,
:mod:`analytic.batched_trim`, :mod:`analytic.floquet`), analyses
(:mod:`analytic.mbc`, :mod:`analytic.modes`, :mod:`analytic.floquet_modes`,
:mod:`analytic.aeroelastic_modes`, :mod:`analytic.stability`, :mod:`analytic.tracking`,
:mod:`analytic.stability_map`, :mod:`analytic.loads`). Nondimensional conventions:
docs/conventions.md, restated in :mod:`analytic.params`.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("rotorbody")
except PackageNotFoundError:  # a source tree that is not installed
    __version__ = "unknown"
