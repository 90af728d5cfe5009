"""
Adding a blade model
====================

A blade model is one file holding one class behind
:class:`rotorbody.model.blades.base.BladeModel`, registered by name: saved in
``rotorbody/model/blades/`` it is found with the package's own models, and from anywhere else
(this script, a notebook, a test) the decorator registers it all the same. Nothing else in the
package changes. This one is the paper's rigid blade with the hinge sequence reversed, flap
first and then lag: ``u = Ry(-beta) Rz(xi) x``. ``tests/test_blade_models_doc.py`` runs this
file's model through the contract every blade model passes (docs/blade-models.md), which you
can also run on your own model by its name::

    python3 -m pytest tests/test_blade_contract.py -k flap-first
"""

import sympy as sp

from rotorbody.model.blades.base import BladeModel, register
from rotorbody.model.blades.rigid_flap_lag import RigidFlapLagBlade
from rotorbody.model.kinematics import rot_y, rot_z


@register
class FlapFirstBlade(BladeModel):
    """Rigid blade, flap hinge inboard of the lag hinge (both at e): u = Ry(-beta) Rz(xi) x."""

    name = "flap-first"
    dof_names = ("beta", "xi")  # one name per generalised coordinate
    dof_kinds = ("flap", "lag")  # the multiblade family of each
    parameter_names = ("e", "M_b", "S_b", "K_bb", "K_bx", "K_xx", "C_b", "C_x")

    @staticmethod
    def span(q):
        return rot_y(-q[0].q) * rot_z(q[1].q) * sp.Matrix([1, 0, 0])

    def inertia(self, frame, q, p):
        # T = (M_b |A'|^2 + 2 S A'.u' + I_b |u'|^2) / 2: vectors A, u and their weights
        vectors = [frame.position(sp.Matrix([p["e"], 0, 0])), frame.direction(self.span(q))]
        return vectors, sp.Matrix([[p["M_b"], p["S_b"]], [p["S_b"], 1]])

    def potential_energy(self, q, p):  # root springs, per I_b Omega^2
        b, x = q[0].q, q[1].q
        return (p["K_bb"] * b**2 + 2 * p["K_bx"] * b * x + p["K_xx"] * x**2) / 2

    def dissipation(self, q, p):  # root dampers, per I_b Omega
        return (p["C_b"] * q[0].qd ** 2 + p["C_x"] * q[1].qd ** 2) / 2

    def attachment_point(self, q, p, station):  # where the element pins and the air act
        return sp.Matrix([p["e"], 0, 0]) + station * self.span(q)

    def section_axes(self, q, p, station):  # columns: span, lead, up (before pitch)
        return rot_y(-q[0].q) * rot_z(q[1].q)

    def root_hinge(self, params, pitch=0.0):  # the hinge's springs and dampers, for the loads
        return RigidFlapLagBlade().root_hinge(params, pitch)

    def parameter_values(self, params, pitch=0.0):  # numbers for parameter_names
        return RigidFlapLagBlade().parameter_values(params, pitch)


# %%
# The two hinge sequences differ only at third order in the angles, so the paper's eps^2
# equations, and with them the modes about the zero state, are the same for both blades:

import rotorbody as rb  # noqa: E402

base = rb.RotorBodyParameters(lock_number=0.0, interblade_stiffness=0.4)
rigid, flap_first = (rb.modes(base, blade_model=name) for name in ("rigid", "flap-first"))
for mode in rigid.modes:
    other = flap_first[mode.label]
    print(f"{mode.label:>18}: {mode.frequency:.6f} and {other.frequency:.6f} per rev")

# %%
# The exact equations keep the third-order terms: about the hover trim with thrust, where the
# blades cone, the two blades' modes part, a little.

thrust = rb.RotorBodyParameters(interblade_stiffness=0.4, lag_damping=0.01)
for name in ("rigid", "flap-first"):
    found = rb.modes(thrust, "ground", ordering="exact", blade_model=name)
    lag = found["lag regressive"]
    flap, lead = (float(angle[0]) for angle in found.trim.blade_angles(1))
    print(
        f"{name:>10}: coning {flap:.4f} rad, lead {lead:.4f} rad; "
        f"lag regressive {lag.frequency:.6f} per rev, Re s {lag.real:.6f}"
    )
