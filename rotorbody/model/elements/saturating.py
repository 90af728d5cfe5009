"""A saturating interblade damper: a bilinear force-velocity law with a rounded knee.

Hydraulic lag and interblade dampers limit their force at a relief valve: the force grows as
c v up to a knee velocity v_k, then with a much smaller slope beta c. The ground-resonance
limit-cycle literature models them so (Tongue, "Limit cycle oscillations of a nonlinear
rotorcraft model", AIAA J. 22(7), 1984; Tang & Dowell, "Influence of nonlinear blade damping
on helicopter ground resonance instability", J. Aircraft 23(2), 1986). Here the damper acts
along the element, in parallel with the paper's linear spring:

    F = (omega_h^2 / h^2) s + (c_IB / h^2) g(v),     s = L - L0,  v = L',

    g(v) = beta v + (1 - beta) sat(v),

    sat(v) = sqrt(1 + delta^2) / 2 * ( sqrt((v + v_k)^2 + delta^2 v_k^2)
                                     - sqrt((v - v_k)^2 + delta^2 v_k^2) ).

``sat`` is the clip of v to [-v_k, v_k] with its corners rounded over about delta v_k
(a hyperbola's; it is smooth, so the Newton solvers, the implicit integrators and the complex
step see a derivative everywhere). Its factor sqrt(1 + delta^2) makes the slope at v = 0 exactly
1: at small amplitude the law is the paper's linear damper for every delta, so the linear
analysis and its stability boundary are the nonlinear law's Hopf points. As delta -> 0 the
law tends to the bilinear one, with an error of at most about delta v_k / 2 at the knee
(``tests/test_nonlinear_elements.py`` measures it). Parameters: ``damper_knee_rate`` v_k (per
Omega R), ``damper_post_knee_ratio`` beta, ``damper_smoothing`` delta.

Its describing function (the first harmonic of g under v = V cos(w t), over V cos(w t)), for
beta = 0 and delta -> 0, is the saturation's (Gelb & Vander Velde, *Multiple-Input Describing
Functions and Nonlinear System Design*, McGraw-Hill, 1968, ch. 2):

    N(V) = (2 / pi) (asin r + r sqrt(1 - r^2)),   r = v_k / V <= 1;   N = 1 for V <= v_k,

so the damper's equivalent damping falls as c_IB N(V) with the amplitude of the element's rate:
what lets a ground-resonance instability settle on a limit cycle.

In the eps^2 equations the law enters as its Taylor polynomial to second order in (s, v): the
linear law (g is odd with slope 1). The saturation is in the exact equations
(``ordering="exact"``).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from rotorbody.model.elements.base import ElementModel, ElementParameters, register

__all__ = ["SaturatingElement", "saturation"]


def saturation(rate: Any, knee: Any, smoothing: Any, functions: Any) -> Any:
    """``sat(v)`` of the module docstring: v clipped to [-v_k, v_k], the corners rounded.

    Parameters
    ----------
    rate : float, ndarray or sympy.Expr
        The velocity v.
    knee : float or sympy.Expr
        The knee velocity v_k > 0.
    smoothing : float or sympy.Expr
        The rounding delta > 0, a fraction of v_k.
    functions : module
        ``numpy`` or ``sympy`` (for ``sqrt``).

    Returns
    -------
    float, ndarray or sympy.Expr
        sat(v), of the arguments' kind.

    Examples
    --------
    >>> import numpy as np
    >>> from rotorbody.model.elements.saturating import saturation
    >>> np.round(saturation(np.array([0.0, 0.5, 1.0, 3.0]), 1.0, 0.05, np), 4)
    array([0.    , 0.4998, 0.9765, 1.0011])
    """
    u = rate / knee  # per v_k: no sqrt(v_k^2) for SymPy to leave as |v_k|
    upper = functions.sqrt((u + 1) ** 2 + smoothing**2)
    lower = functions.sqrt((u - 1) ** 2 + smoothing**2)
    return knee * functions.sqrt(1 + smoothing**2) / 2 * (upper - lower)


@register
class SaturatingElement(ElementModel):
    """The linear spring in parallel with a saturating (bilinear, rounded) damper.

    ``F = (omega_h^2 / h^2) s + (c_IB / h^2) (beta v + (1 - beta) sat(v))`` (module
    docstring). Parameters: ``w_h2`` (``interblade_stiffness`` squared), ``c_IB``
    (``interblade_damping_coefficient``), ``v_k`` (``damper_knee_rate``), ``beta_k``
    (``damper_post_knee_ratio``), ``delta_k`` (``damper_smoothing``).

    Examples
    --------
    >>> import numpy as np
    >>> from rotorbody.model.elements.saturating import SaturatingElement
    >>> from rotorbody.model.params import RotorBodyParameters
    >>> law = SaturatingElement()
    >>> p = RotorBodyParameters(interblade_damping=0.1, damper_knee_rate=0.01)
    >>> values = law.parameter_values(p.element(1))
    >>> small, large = law.force(0.0, np.array([1e-4, 1.0]), values, 1.0, np)
    >>> bool(np.isclose(small, values["c_IB"] * 1e-4, rtol=1e-4))
    True
    >>> bool(np.isclose(large, values["c_IB"] * 0.01, rtol=1e-3))
    True
    """

    name = "saturating"
    parameter_names = ("w_h2", "c_IB", "v_k", "beta_k", "delta_k")

    def force(self, stretch, rate, p, arm, functions):
        damped = p["beta_k"] * rate + (1 - p["beta_k"]) * saturation(
            rate, p["v_k"], p["delta_k"], functions
        )
        return p["w_h2"] / arm**2 * stretch + p["c_IB"] / arm**2 * damped

    def parameter_values(self, element: ElementParameters) -> dict[str, float]:
        return {
            "w_h2": element.interblade_stiffness**2,
            "c_IB": element.interblade_damping_coefficient,
            "v_k": element.damper_knee_rate,
            "beta_k": element.damper_post_knee_ratio,
            "delta_k": element.damper_smoothing,
        }

    def active(self, values: Mapping[str, Any]) -> bool:
        """Whether the elements act: a spring or a damper on any element (the knee's shape
        alone is no force)."""
        import numpy as np

        return any(np.any(values[name]) for name in ("w_h2", "c_IB"))
