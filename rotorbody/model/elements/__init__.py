"""Interblade element laws: one file each, registered by name (see
:mod:`rotorbody.model.elements.base`). ``linear``: the paper's spring and damper
(:mod:`.linear`); ``saturating``: the spring with a saturating (bilinear) damper
(:mod:`.saturating`)."""

from rotorbody.model.elements.base import (
    ElementModel,
    get_element_model,
    register,
    registered_element_models,
)

__all__ = [
    "ElementModel",
    "get_element_model",
    "register",
    "registered_element_models",
]
