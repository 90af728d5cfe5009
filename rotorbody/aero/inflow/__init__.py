"""Inflow models: one file each, registered by name (see :mod:`rotorbody.aero.inflow.base`).

``peters-he``: the Peters-He finite-state wake (:mod:`.peters_he`); ``uniform``: momentum
theory's lambda everywhere (:mod:`.uniform`).
"""

from rotorbody.aero.inflow.base import (
    InflowModel,
    InflowRangeError,
    MassFlow,
    get_inflow_model,
    register,
    registered_inflow_models,
)

__all__ = [
    "InflowModel",
    "InflowRangeError",
    "MassFlow",
    "get_inflow_model",
    "register",
    "registered_inflow_models",
]
