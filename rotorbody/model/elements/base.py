"""The interblade-element interface and its registry.

An element law is one file in ``rotorbody/model/elements/`` holding one subclass of
:class:`ElementModel`, decorated with :func:`register`. It gives the axial force of an
element, tension positive, as a function of its stretch L - L0 and its rate L' (per R and
per R per rev; the force per I_b Omega^2 / R), written once with arithmetic that SymPy and
NumPy both evaluate:

* the derivation (:mod:`rotorbody.model.derive`) applies it along the element's direction,
  Q_c = -F dL/dq_c: for a law linear in the stretch and the rate (the paper's spring and
  damper) as the energy k (L - L0)^2 / 2 and the dissipation c L'^2 / 2, and for any other
  law (a stiffness that depends on the stretch, a damper that saturates) to the ordering's
  degree, the force's Taylor polynomial to second order in eps (``eps2``) or exactly;
* the loads (:func:`rotorbody.loads.element_force`) and the multibody model evaluate the
  same :meth:`ElementModel.force` numerically.

The law reads each element's parameters through :class:`ElementParameters` (the element's
view of the parameter table, ``RotorBodyParameters.element(k)``). ``tests/test_element_contract.py``
runs every registered law through the same checks.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from pathlib import Path
from typing import Any, ClassVar, Protocol

from rotorbody.registry import Registry, source_file

__all__ = [
    "ElementModel",
    "get_element_model",
    "register",
    "registered_element_models",
]


class ElementParameters(Protocol):
    """What an element law reads of one element's view of the configuration
    (:meth:`rotorbody.model.params.RotorBodyParameters.element` is one)."""

    @property
    def interblade_stiffness(self) -> float: ...

    @property
    def interblade_damping_coefficient(self) -> float: ...

    @property
    def interblade_attachment(self) -> float: ...

    @property
    def damper_knee_rate(self) -> float: ...

    @property
    def damper_post_knee_ratio(self) -> float: ...

    @property
    def damper_smoothing(self) -> float: ...


class ElementModel(ABC):
    """One interblade element law: its axial force of stretch and rate.

    A subclass sets the class attributes below and implements :meth:`force` and
    :meth:`parameter_values`; decorated with :func:`register` it is an ``element_model`` of
    every analysis and of the multibody model (``tests/test_element_contract.py``).

    Attributes
    ----------
    name : str
        Registry key (``--set element_model=NAME``).
    parameter_names : tuple of str
        The symbols of the force, with values per element (:meth:`parameter_values`).
    linear : bool
        Whether the force is ``k stretch + c rate`` (the multibody model then uses its own
        spring-damper; the derivation its energy and dissipation).

    Examples
    --------
    >>> from rotorbody.model.elements.base import get_element_model
    >>> law = get_element_model("linear")
    >>> float(law.force(0.01, 0.0, {"w_h2": 0.16, "c_IB": 0.0}, 0.5, None))
    0.0064
    """

    name: ClassVar[str]
    parameter_names: ClassVar[tuple[str, ...]]  # symbols of the force, values per element
    linear: ClassVar[bool] = False  # F = k stretch + c rate (the multibody model's own spring)

    @abstractmethod
    def force(self, stretch: Any, rate: Any, p: Mapping[str, Any], arm: Any, functions: Any) -> Any:
        """The axial force, tension > 0, per I_b Omega^2 / R.

        Parameters
        ----------
        stretch, rate
            L - L0 per R and L' per R per rev: SymPy expressions in the derivation, arrays
            in the loads and the multibody model.
        p : mapping
            The law's :attr:`parameter_names` to their symbols or values.
        arm
            The attachment distance h per R (the paper's stiffness and damping are rotational
            about the hinge, omega_h^2 and c_IB: the axial ones are those over h^2).
        functions
            The module whose functions a nonlinear law calls (``sympy`` or ``numpy``:
            ``functions.tanh(...)``), so that one expression serves both.

        Returns
        -------
        sympy.Expr or ndarray
            The force, of the arguments' kind.
        """

    @abstractmethod
    def parameter_values(self, element: ElementParameters) -> dict[str, float]:
        """The values of :attr:`parameter_names` for one element.

        Parameters
        ----------
        element : ElementParameters
            One element's view of the configuration
            (:meth:`~rotorbody.model.params.RotorBodyParameters.element`).

        Returns
        -------
        dict of str to float
            The values, keyed by :attr:`parameter_names`.
        """

    def active(self, values: Mapping[str, Any]) -> bool:
        """Whether the elements act at all (any parameter nonzero on any element).

        Parameters
        ----------
        values : mapping
            :attr:`parameter_names` to their values, arrays over the elements.

        Returns
        -------
        bool
            False where every parameter is zero on every element: the system then skips the
            element component.
        """
        import numpy as np

        return any(np.any(values[name]) for name in self.parameter_names)

    def definition_files(self) -> tuple[Path, ...]:
        """The files that define the law (hashed into the generated code's key).

        Returns
        -------
        tuple of Path
            The source files of the law's classes, less this interface's.
        """
        files = {source_file(cls) for cls in type(self).__mro__ if cls is not object}
        here = Path(__file__)
        return tuple(sorted(f for f in files if f.suffix == ".py" and f != here))


REGISTRY: Registry[ElementModel] = Registry(
    "element model", "element_model", "rotorbody.model.elements", first=("linear",)
)
register = REGISTRY.register


def get_element_model(name: str) -> ElementModel:
    """An instance of the registered element law ``name``.

    Parameters
    ----------
    name : str
        A registered name (:func:`registered_element_models`).

    Returns
    -------
    ElementModel
        The law.

    Raises
    ------
    ValueError
        For an unknown name, naming the valid ones.

    Examples
    --------
    >>> from rotorbody.model.elements.base import get_element_model
    >>> law = get_element_model("linear")
    >>> law.parameter_names, law.linear
    (('w_h2', 'c_IB'), True)
    """
    return REGISTRY.get(name)()


def registered_element_models() -> tuple[str, ...]:
    """Names of all registered element laws, the paper's first.

    Returns
    -------
    tuple of str
        ``"linear"``, then the others sorted.

    Examples
    --------
    >>> from rotorbody.model.elements.base import registered_element_models
    >>> registered_element_models()
    ('linear', 'saturating')
    """
    return REGISTRY.names()
