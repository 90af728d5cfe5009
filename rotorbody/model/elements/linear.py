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

__all__ = ["LinearElement"]


@register
class LinearElement(ElementModel):
    """The linear spring-damper (the paper's).

    ``F = (omega_h^2 / h^2) (L - L0) + (c_IB / h^2) L'`` (module docstring); its parameters are
    ``w_h2`` (``interblade_stiffness`` squared) and ``c_IB`` (``interblade_damping_coefficient``).

    Examples
    --------
    >>> from rotorbody.model.elements.linear import LinearElement
    >>> from rotorbody.model.params import RotorBodyParameters
    >>> LinearElement().parameter_values(RotorBodyParameters(interblade_stiffness=0.4).element(1))
    {'w_h2': 0.16000000000000003, 'c_IB': 0.0}
    """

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
