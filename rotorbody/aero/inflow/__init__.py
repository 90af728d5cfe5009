"""Inflow models: the Peters-He finite-state wake (:mod:`.peters_he`)."""
