"""The independent multibody model of the rotor-body system in Exudyn.

Built in a later issue (see the project's issue list); it will import only
:mod:`analytic.params`, blade data and the sectional aerodynamics of :mod:`analytic`.
"""
