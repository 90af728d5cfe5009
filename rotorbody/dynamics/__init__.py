"""Nonlinear dynamics of the analytic model: time simulation (:mod:`.simulation`)."""
