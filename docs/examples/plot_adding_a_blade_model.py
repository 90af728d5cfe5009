"""
Adding a blade model
====================

A blade model is one class behind :class:`rotorbody.model.blades.base.BladeModel`, registered
by name; nothing else in the package changes. Here the rigid blade with a stiffer lag hinge
spring, registered from this script, is run through an in-vacuo analysis beside the paper's
blade (docs/blade-models.md has the full walk-through).
"""

import rotorbody as rb
from rotorbody.model.blades import register
from rotorbody.model.blades.rigid_flap_lag import RigidFlapLagBlade


@register
class StiffLagBlade(RigidFlapLagBlade):
    """The paper's blade with twice the lag spring (its parameters, one changed)."""

    name = "example-stiff-lag"

    def parameter_values(self, params, pitch=0.0):
        values = dict(super().parameter_values(params, pitch))
        values["K_xx"] = 2.0 * values["K_xx"]
        return values


base = rb.RotorBodyParameters(lock_number=0.0, interblade_stiffness=0.4)
for name in ("rigid", "example-stiff-lag"):
    modes = rb.modes(base.replace(blade_model=name))
    print(f"{name}: lag regressive {modes['lag regressive'].frequency:.4f} per rev")
