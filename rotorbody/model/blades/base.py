"""The blade-model interface and its registry.

A blade model is one file in ``rotorbody/model/blades/`` holding one subclass of
:class:`BladeModel`, decorated with :func:`register`. It describes a single blade in its root frame
(the hub frame turned by the blade's azimuth); :mod:`rotorbody.model.derive` composes it with the
fuselage motion, the interblade elements and Lagrange's equations, so a new model needs nothing else
in ``rotorbody/`` to change. ``tests/test_blade_contract.py`` runs every registered model through
the same checks (positive-definite mass matrix, zero state an equilibrium, the rotating-flap
frequency nu^2 = 1 + e S*/I_b + K_beta*, the Omega -> 0 limit).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, ClassVar, Protocol

import numpy as np

from rotorbody.registry import Registry, source_file

if TYPE_CHECKING:  # SymPy is imported only when deriving, never on a warm start
    import sympy as sp

    from rotorbody.model.kinematics import Coordinate, Frame

__all__ = ["BladeModel", "get_blade_model", "register", "registered_models"]


class BladeParameters(Protocol):
    """What a blade model reads of the configuration: the blade's own parameters, per
    docs/conventions.md (:class:`rotorbody.model.params.RotorBodyParameters` is one).

    The blade models see the configuration through this interface, not through the parameter
    table's class, so that the table may look the blade models up by name (its
    ``blade_model`` field) without an import cycle between the two.
    """

    @property
    def effective_blade_first_moment(self) -> float: ...

    @property
    def effective_blade_mass(self) -> float: ...

    @property
    def flap_damping(self) -> float: ...

    @property
    def flap_frequency(self) -> float: ...

    @property
    def flap_lag_coupling(self) -> float: ...

    @property
    def flap_root_damping(self) -> float: ...

    @property
    def flap_root_stiffness(self) -> float: ...

    @property
    def hinge_offset(self) -> float: ...

    @property
    def interblade_attachment(self) -> float: ...

    @property
    def lag_damper(self) -> float | None: ...

    @property
    def lag_damping(self) -> float: ...

    @property
    def lag_frequency(self) -> float: ...

    @property
    def lag_root_damping(self) -> float: ...

    @property
    def lag_root_stiffness(self) -> float: ...


@dataclass(frozen=True)
class RootHinge:
    """A blade's root hinge: its coordinates and its springs and dampers at a blade pitch.

    ``flap``, ``lag``: indices of the hinge rotations among the blade's coordinates. The root
    moments are ``M_beta = K_bb beta + K_bx xi + C_b beta'``, ``M_xi = K_bx beta + K_xx xi +
    C_x xi'`` (per I_b Omega^2; arrays where the pitch is one).
    """

    flap: int
    lag: int
    K_bb: np.ndarray | float
    K_bx: np.ndarray | float
    K_xx: np.ndarray | float
    C_b: np.ndarray | float
    C_x: np.ndarray | float

    @classmethod
    def of(cls, model: BladeModel, params: BladeParameters, pitch=0.0) -> RootHinge:
        """From a model whose coordinates include ``beta`` and ``xi`` and whose parameters
        include the hinge's ``K_bb, K_bx, K_xx, C_b, C_x`` (the rigid blade's names)."""
        values = model.parameter_values(params, pitch)
        names = model.dof_names
        return cls(
            names.index("beta"),
            names.index("xi"),
            *(values[k] for k in ("K_bb", "K_bx", "K_xx", "C_b", "C_x")),
        )


class BladeModel(ABC):
    """One blade, described in its root frame, for the symbolic derivation.

    A subclass sets the class attributes below and implements the abstract methods; decorated
    with :func:`register` (in its own file of ``rotorbody/model/blades/``, or anywhere else, a
    notebook or a test) it is a ``blade_model`` of every analysis. ``tests/test_blade_contract.py``
    checks every registered model.

    Attributes
    ----------
    name : str
        Registry key (``--set blade_model=NAME``).
    dof_names : tuple of str
        Names of the blade's generalised coordinates, e.g. ``("beta", "xi")``.
    dof_kinds : tuple of str
        ``"flap"`` or ``"lag"`` for each coordinate: which multiblade family it belongs to.
    parameter_names : tuple of str
        Names of the blade's symbolic parameters (the keys of ``parameter_values``).

    Examples
    --------
    >>> from rotorbody.model.blades.base import get_blade_model
    >>> blade = get_blade_model("rigid")
    >>> blade.dof_kinds, blade.parameter_names[:3]
    (('flap', 'lag'), ('e', 'M_b', 'S_b'))
    """

    name: ClassVar[str]
    dof_names: ClassVar[tuple[str, ...]]
    dof_kinds: ClassVar[tuple[str, ...]]
    parameter_names: ClassVar[tuple[str, ...]]

    @abstractmethod
    def inertia(
        self, frame: Frame, q: Sequence[Coordinate], p: dict[str, sp.Symbol]
    ) -> tuple[list[sp.Matrix], sp.Matrix]:
        """Inertial vectors r_a and a symmetric matrix m_ab with T = sum m_ab r_a'.r_b' / 2.

        The kinetic energy per I_b Omega^2 of the blade whose root frame is ``frame``, in the
        form from which :mod:`rotorbody.model.derive` takes Lagrange's equations without squaring T:
        ``d/dt dT/dq' - dT/dq = sum_ab m_ab r_b''.dr_a/dq``. A rigid blade has two vectors
        (hinge position and span direction); a discretised elastic blade has one per station.

        Parameters
        ----------
        frame : rotorbody.model.kinematics.Frame
            The blade's root frame (the hub frame turned by the blade's azimuth).
        q : sequence of Coordinate
            The blade's coordinates, in the order of :attr:`dof_names`.
        p : dict of str to sympy.Symbol
            The blade's symbolic parameters, keyed by :attr:`parameter_names`.

        Returns
        -------
        tuple of (list of sympy.Matrix, sympy.Matrix)
            The vectors r_a (in ``frame``'s components) and the matrix m_ab.
        """

    @abstractmethod
    def potential_energy(self, q: Sequence[Coordinate], p: dict[str, sp.Symbol]) -> sp.Expr:
        """Structural potential energy per I_b Omega^2 (root springs, bending).

        Parameters
        ----------
        q : sequence of Coordinate
            The blade's coordinates.
        p : dict of str to sympy.Symbol
            The blade's symbolic parameters.

        Returns
        -------
        sympy.Expr
            V of the blade alone (the derivation adds the interblade elements' energy).
        """

    @abstractmethod
    def dissipation(self, q: Sequence[Coordinate], p: dict[str, sp.Symbol]) -> sp.Expr:
        """Rayleigh dissipation function per I_b Omega (root dampers, structural damping).

        Parameters
        ----------
        q : sequence of Coordinate
            The blade's coordinates.
        p : dict of str to sympy.Symbol
            The blade's symbolic parameters.

        Returns
        -------
        sympy.Expr
            D, with the generalised damping forces -dD/dq'.
        """

    @abstractmethod
    def attachment_point(
        self, q: Sequence[Coordinate], p: dict[str, sp.Symbol], station: sp.Expr
    ) -> sp.Matrix:
        """Root-frame position of the material point at distance ``station`` from the hinge.

        Parameters
        ----------
        q : sequence of Coordinate
            The blade's coordinates.
        p : dict of str to sympy.Symbol
            The blade's symbolic parameters.
        station : sympy.Expr
            The distance from the hinge along the undeformed blade, per R (the interblade
            element's attachment h, a section's r - e).

        Returns
        -------
        sympy.Matrix
            The point's position (3, 1) in the root frame, per R.
        """

    @abstractmethod
    def section_axes(
        self, q: Sequence[Coordinate], p: dict[str, sp.Symbol], station: sp.Expr
    ) -> sp.Matrix:
        """Root-frame axes of the blade section at ``station``, before blade pitch.

        The aerodynamics resolve the air velocity on them.

        Parameters
        ----------
        q : sequence of Coordinate
            The blade's coordinates.
        p : dict of str to sympy.Symbol
            The blade's symbolic parameters.
        station : sympy.Expr
            The distance from the hinge along the undeformed blade, per R.

        Returns
        -------
        sympy.Matrix
            A rotation matrix (3, 3) whose columns are the span direction, the in-plane direction
            of rotation (lead) and the out-of-plane normal (up).
        """

    @abstractmethod
    def parameter_values(
        self, params: BladeParameters, pitch: np.ndarray | float = 0.0
    ) -> dict[str, np.ndarray | float]:
        """Numerical values of the symbols ``parameter_names`` for a parameter set and blade pitch.

        Parameters
        ----------
        params : BladeParameters
            The configuration (a :class:`~rotorbody.model.params.RotorBodyParameters`, or one
            blade's view of it, :meth:`~rotorbody.model.params.RotorBodyParameters.blade`).
        pitch : float or ndarray, default 0.0
            The blade pitch, rad (a structural coupling may depend on it).

        Returns
        -------
        dict of str to float or ndarray
            The values, keyed by :attr:`parameter_names` in that order (arrays where the pitch is
            one).
        """

    def root_hinge(
        self, params: BladeParameters, pitch: np.ndarray | float = 0.0
    ) -> RootHinge | None:
        """The root hinge's springs and dampers at the blade pitch.

        Parameters
        ----------
        params : BladeParameters
            The configuration.
        pitch : float or ndarray, default 0.0
            The blade pitch, rad.

        Returns
        -------
        RootHinge or None
            The hinge, or None for a clamped (hingeless) root, whose root moments are bending
            moments (:func:`rotorbody.loads.bending_moments` at the root). Default: None.
        """
        return None

    def flap_angle_weights(self, params: BladeParameters) -> np.ndarray:
        """Weights w with the blade's flap angle = w . q (the loads report it).

        Parameters
        ----------
        params : BladeParameters
            The configuration.

        Returns
        -------
        ndarray
            One weight per coordinate. Default: 1 on the coordinate named ``beta``.
        """
        if "beta" not in self.dof_names:
            raise NotImplementedError(
                f"blade model {self.name!r} has no coordinate 'beta': it must define "
                "flap_angle_weights"
            )
        return np.array([1.0 if name == "beta" else 0.0 for name in self.dof_names])

    def lag_angle_weights(self, params: BladeParameters) -> np.ndarray:
        """Weights w with the blade's lead angle = w . q (its coordinates, linear).

        The angle that pitch-lag coupling turns into pitch (``pitch_lag_coupling``). A model
        without a coordinate named ``xi`` (a lag hinge) overrides this.

        Parameters
        ----------
        params : BladeParameters
            The configuration.

        Returns
        -------
        ndarray
            One weight per coordinate. Default: 1 on the coordinate named ``xi``.
        """
        if "xi" not in self.dof_names:
            raise NotImplementedError(
                f"blade model {self.name!r} has no coordinate 'xi': it must define "
                "lag_angle_weights for pitch_lag_coupling"
            )
        return np.array([1.0 if name == "xi" else 0.0 for name in self.dof_names])

    @classmethod
    def definition_files(cls) -> tuple[Path, ...]:
        """Files whose text defines the model (hashed to key the generated-code cache).

        Returns
        -------
        tuple of Path
            The files of every blade-model class it derives from (a hinged elastic blade's
            equations come from the hingeless file's methods too), each once.
        """
        files = [
            source_file(c)
            for c in cls.__mro__
            if isinstance(c, type) and issubclass(c, BladeModel) and c is not BladeModel
        ]
        return tuple(dict.fromkeys(files))


def _check_blade_model(cls: type[BladeModel]) -> None:
    if len(cls.dof_names) != len(cls.dof_kinds):
        raise ValueError(f"blade model {cls.name!r}: dof_names and dof_kinds differ in length")


REGISTRY: Registry[BladeModel] = Registry(
    "blade model", "blade_model", "rotorbody.model.blades", check=_check_blade_model
)
register = REGISTRY.register


_FAMILIES: dict[str, Callable[[str], type[BladeModel] | None]] = {}


def register_family(prefix: str):
    """Decorator for a factory of numbered variants: ``get_blade_model("PREFIX-SUFFIX")`` calls
    ``factory(SUFFIX)``, which returns a registered class or None (unknown suffix). Variants
    are derived only when asked for; the contract test runs over the registered ones."""

    def decorate(factory):
        _FAMILIES[prefix] = factory
        return factory

    return decorate


def get_blade_model(name: str | BladeModel) -> BladeModel:
    """An instance of the registered blade model ``name``.

    An instance is returned as it is: a model whose numbers (not its equations) are configured
    on the instance, e.g. an elastic blade's bending stiffness, shares its class's derivation.

    Parameters
    ----------
    name : str or BladeModel
        A registered name (:func:`registered_models`), a numbered family's form
        (``elastic-3``, ``elastic-hinged-2``), or an instance of a registered class.

    Returns
    -------
    BladeModel
        The blade model.

    Raises
    ------
    ValueError
        For an unknown name, naming the valid ones.

    Examples
    --------
    >>> from rotorbody.model.blades.base import get_blade_model
    >>> blade = get_blade_model("rigid")
    >>> type(blade).__name__, blade.dof_names
    ('RigidFlapLagBlade', ('beta', 'xi'))
    """
    if isinstance(name, BladeModel):
        if REGISTRY.find(name.name) is not type(name):
            raise ValueError(f"blade model instance {name!r}: its class is not registered")
        return name
    if REGISTRY.find(name) is None:
        # the longest registered family prefix that the name extends ("elastic-hinged-3"
        # belongs to "elastic-hinged", "elastic-3" to "elastic")
        for prefix in sorted(_FAMILIES, key=len, reverse=True):
            suffix = str(name).removeprefix(prefix + "-")
            if suffix != str(name) and suffix:
                try:
                    _FAMILIES[prefix](suffix)
                except ValueError as error:
                    raise ValueError(f"blade_model={name!r}: {error}") from None
                break
    families = ", ".join(f"{p}-N" for p in sorted(_FAMILIES))
    return REGISTRY.get(name, also=families)()


def registered_models() -> tuple[str, ...]:
    """Names of all registered blade models.

    Returns
    -------
    tuple of str
        The registered names (a numbered family's variants are derived when first asked for).

    Examples
    --------
    >>> from rotorbody.model.blades.base import registered_models
    >>> registered_models()
    ('elastic', 'elastic-hinged', 'rigid')
    """
    return REGISTRY.names()


def accepted_names() -> tuple[str, ...]:
    """Every name ``blade_model`` accepts: the registered models, then the families' forms."""
    return (*registered_models(), *family_names())


def family_names() -> tuple[str, ...]:
    """The numbered families' forms, ``PREFIX-N`` (``elastic-N``, ``elastic-hinged-N``)."""
    REGISTRY.names()  # the built-in files register their families too
    return tuple(f"{p}-N" for p in sorted(_FAMILIES))
