"""Nonlinear dynamics of the analytic model: time simulation (:mod:`.simulation`) and limit
cycles (:mod:`.limit_cycles`)."""
