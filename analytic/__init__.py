"""The reduced-order rotor-body model of the paper, derived symbolically.

Physics (:mod:`analytic.params`, :mod:`analytic.kinematics`, :mod:`analytic.blades`,
:mod:`analytic.derive`), numerics (:mod:`analytic.codegen`, :mod:`analytic.system`,
:mod:`analytic.mbc`, :mod:`analytic.modes`). Nondimensional conventions: CONVENTIONS.md,
restated in :mod:`analytic.params`.
"""
