"""The paper's interblade element: a linear spring and a linear viscous damper in parallel.

The paper gives them as rotational about the hinge, ``omega_h^2`` (the parameter
``interblade_stiffness`` squared) and ``c_IB`` (``interblade_damping_coefficient``), per
I_b Omega^2 and I_b Omega; along the element at the attachment distance h they are the axial

    F = (omega_h^2 / h^2) (L - L0) + (c_IB / h^2) L',

the energy V = k (L - L0)^2 / 2 and the dissipation D = c L'^2 / 2 of the derivation
(docs/conventions.md, Interblade element).
"""

from __future__ import annotations

from rotorbody.model.elements.base import ElementModel, ElementParameters, register


@register
class LinearElement(ElementModel):
    """The linear spring-damper (the paper's)."""

    name = "linear"
    parameter_names = ("w_h2", "c_IB")
    linear = True

    def force(self, stretch, rate, p, arm, functions):
        return p["w_h2"] / arm**2 * stretch + p["c_IB"] / arm**2 * rate

    def parameter_values(self, element: ElementParameters) -> dict[str, float]:
        return {
            "w_h2": element.interblade_stiffness**2,
            "c_IB": element.interblade_damping_coefficient,
        }
