"""Blade models: one file each, registered by name (see :mod:`rotorbody.model.blades.base`)."""

from rotorbody.model.blades.base import BladeModel, get_blade_model, register, registered_models

__all__ = ["BladeModel", "get_blade_model", "register", "registered_models"]
