"""The inflow-model interface and its registry.

An inflow model is one file in ``rotorbody/aero/inflow/`` holding one subclass of
:class:`InflowModel`, decorated with :func:`register`. It carries everything inflow-specific
that the aeroelastic system (:class:`rotorbody.aero.aeroelastic_system.AeroelasticSystem`)
needs: how many states it adds, the inflow lambda at the blades' sections, the pressure
coefficients that the blades' lift puts on its states, the residual of its state equations,
their apparent mass, and the wake's mass flow at a thrust (momentum theory, shared here).
``tests/test_inflow_contract.py`` runs every registered model through the same checks.

A model's state equations are first order and linear in the states and the forcing,

    M s' + D(flow) s = tau / 2,

written as :meth:`InflowModel.residual`; the states are fixed-frame quantities (the
multiblade analyses add them after the structure's coordinates, with the labels of
:meth:`InflowModel.state_labels`).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from rotorbody.model.params import RotorBodyParameters
from rotorbody.registry import Registry

__all__ = [
    "InflowModel",
    "InflowRangeError",
    "MassFlow",
    "get_inflow_model",
    "register",
    "registered_inflow_models",
]


@dataclass(frozen=True)
class MassFlow:
    """The wake's flow state at one thrust and disk attitude (Peters & He 1995).

    Parameters
    ----------
    uniform_inflow : float or ndarray
        Momentum inflow lambda_m = C_T / (2 V_T), per Omega R.
    skew_angle : float or ndarray
        Wake skew chi = atan(mu / lambda_T), rad (0 in hover, toward pi/2 in fast flight).
    v_cos, v_sin : ndarray
        Diagonals of the mass-flow matrices V_c, V_s (empty for a model without states).
    damping_cos, damping_sin : ndarray
        The matrices on the cosine and sine states in the residual (Peters-He: V_c L_c^-1 and
        V_s L_s^-1 at the skew angle).

    Examples
    --------
    >>> import numpy as np
    >>> from rotorbody.aero.inflow.uniform import UniformInflow
    >>> from rotorbody.model.params import RotorBodyParameters
    >>> model = UniformInflow(RotorBodyParameters(), np.linspace(0.2, 1.0, 5), np.full(5, 0.2))
    >>> flow = model.mass_flow(0.005)  # hover: lambda_m = sqrt(C_T / 2)
    >>> round(float(flow.uniform_inflow), 12), float(flow.skew_angle)
    (0.05, 0.0)
    """

    uniform_inflow: float | np.ndarray
    skew_angle: float | np.ndarray
    v_cos: np.ndarray
    v_sin: np.ndarray
    damping_cos: np.ndarray
    damping_sin: np.ndarray


class InflowRangeError(ValueError):
    """The free stream flows up through the disk (lambda_T <= 0): outside momentum theory.

    Examples
    --------
    >>> from rotorbody.aero.inflow.base import InflowRangeError, momentum_inflow
    >>> try:
    ...     momentum_inflow(0.1, 0.005, disk_inflow=-0.2)
    ... except InflowRangeError as error:
    ...     print(str(error).split(" (")[0])
    the total inflow lambda_T = -0.1883 through the disk is not positive
    """


def momentum_inflow(
    advance_ratio: float, thrust_coefficient: float, disk_inflow: float = 0.0
) -> tuple[float, float, float]:
    """Momentum theory's inflow at a thrust: ``(lambda_m, lambda_T, chi)``.

    Solves lambda_m = C_T / (2 sqrt(mu^2 + lambda_T^2)), lambda_T = lambda_m + disk_inflow
    (Glauert), by Newton's method; the wake skew angle is chi = atan(mu / lambda_T)
    (Peters & He 1995).

    Parameters
    ----------
    advance_ratio : float
        mu, the free stream in the disk plane per Omega R.
    thrust_coefficient : float
        C_T = T / (rho pi R^2 (Omega R)^2).
    disk_inflow : float
        The free stream's component down through the disk, mu sin(alpha_p) for a disk tilted
        forward by the body pitch alpha_p (:attr:`rotorbody.trim.state.Trim.disk_inflow`); 0
        in hover.

    Returns
    -------
    tuple of float
        The induced inflow lambda_m, the total lambda_T and the skew angle chi (rad).

    Raises
    ------
    InflowRangeError
        Where lambda_T <= 0 (the wake does not leave the disk downward).

    Examples
    --------
    >>> import math
    >>> lam, total, skew = momentum_inflow(0.0, 0.0072)
    >>> round(lam, 6) == round(math.sqrt(0.0072 / 2), 6) and skew == 0.0
    True
    """
    mu = advance_ratio
    lam = math.sqrt(max(thrust_coefficient, 1e-12) / 2.0)
    for _ in range(100):
        lt = lam + disk_inflow
        v_t = math.hypot(mu, lt)
        f = lam - thrust_coefficient / (2.0 * v_t)
        df = 1.0 + thrust_coefficient * lt / (2.0 * v_t**3)
        step = f / df
        lam -= step
        if abs(step) < 1e-15:
            break
    total = lam + disk_inflow
    if total <= 0.0:
        raise InflowRangeError(
            f"the total inflow lambda_T = {total:.4g} through the disk is not positive (the "
            "wake does not leave the disk downward): valid range is lambda_T > 0"
        )
    return lam, total, math.atan2(mu, total)


def stack_flows(flows: list[MassFlow], shape: tuple[int, ...]) -> MassFlow:
    """Flow states of a batch of trajectories, arrays with leading axes ``shape``."""

    def stacked(name, trailing):
        values = np.array([getattr(f, name) for f in flows])
        return values.reshape((*shape, *trailing))

    first = flows[0]
    return MassFlow(
        stacked("uniform_inflow", ()),
        stacked("skew_angle", ()),
        stacked("v_cos", first.v_cos.shape),
        stacked("v_sin", first.v_sin.shape),
        stacked("damping_cos", first.damping_cos.shape),
        stacked("damping_sin", first.damping_sin.shape),
    )


class InflowModel(ABC):
    """One inflow model on one rotor's span quadrature.

    A subclass sets ``name`` and implements the abstract members; decorated with
    :func:`register` it is an ``inflow`` of every analysis (``tests/test_inflow_contract.py``).

    Parameters
    ----------
    params : RotorBodyParameters
        The configuration (a model reads what it needs: the advance ratio, a truncation).
    radius : ndarray, (P,)
        The quadrature points' distances from the shaft, per R.
    weights : ndarray, (P,)
        Their quadrature weights (for the pressure coefficients' span integrals).

    Examples
    --------
    >>> import numpy as np
    >>> from rotorbody.aero.inflow.base import get_inflow_model
    >>> from rotorbody.model.params import RotorBodyParameters
    >>> radius, weights = np.linspace(0.2, 1.0, 5), np.full(5, 0.2)
    >>> model = get_inflow_model("peters-he")(RotorBodyParameters(), radius, weights)
    >>> model.n_states, model.state_labels()[0]
    (3, 'inflow collective')
    """

    name: ClassVar[str]

    def __init__(
        self, params: RotorBodyParameters, radius: np.ndarray, weights: np.ndarray
    ) -> None:
        self.advance_ratio = params.advance_ratio
        self.radius = np.atleast_1d(np.asarray(radius, dtype=float))
        self.weights = np.asarray(weights, dtype=float)

    @property
    @abstractmethod
    def n_states(self) -> int:
        """Number of inflow states S (0 for a model without dynamics)."""

    @property
    def n_cos(self) -> int:
        """How many of the states are in the first (cosine) group of the forcing."""
        return self.n_states

    @abstractmethod
    def state_labels(self) -> list[str]:
        """One mode label per state, in order (docs/conventions.md: ``inflow ...``).

        Returns
        -------
        list of str
            S labels.
        """

    @abstractmethod
    def at(
        self,
        states: np.ndarray,
        psi: np.ndarray,
        uniform_inflow: float | np.ndarray,
        radius: np.ndarray | None = None,
    ) -> np.ndarray:
        """The inflow lambda, positive down the shaft per Omega R, from the states.

        Parameters
        ----------
        states : ndarray, (..., S)
            The inflow states.
        psi : ndarray, (..., Nb)
            The blade azimuths, rad.
        uniform_inflow : float or ndarray
            The momentum value lambda_m (of :meth:`mass_flow`).
        radius : ndarray, (P',), optional
            Distances from the shaft per R; default the quadrature points.

        Returns
        -------
        ndarray, (..., Nb, P)
            lambda at the blades' quadrature points (or at ``radius``).
        """

    @abstractmethod
    def pressures(self, lift: np.ndarray, psi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each blade's part of the forcing tau from its circulatory lift.

        Parameters
        ----------
        lift : ndarray, (..., Nb, P)
            L / (rho Omega^2 R^3) at the quadrature points.
        psi : ndarray, (..., Nb)
            The blade azimuths, rad.

        Returns
        -------
        tuple of ndarray
            The cosine and sine groups, (..., Nb, S_c) and (..., Nb, S - S_c); the leading axes
            ``...`` are the lift's and psi's broadcast.
        """

    @abstractmethod
    def mass_flow(self, thrust_coefficient: float, disk_inflow: float = 0.0) -> MassFlow:
        """The wake's flow state at a thrust, with the matrices the residual applies to the states.

        Parameters
        ----------
        thrust_coefficient : float
            C_T.
        disk_inflow : float, default 0.0
            The free stream's component down through the disk (:func:`momentum_inflow`).

        Returns
        -------
        MassFlow
            The flow state.
        """

    @abstractmethod
    def residual(
        self,
        states_dot: np.ndarray,
        states: np.ndarray,
        tau_c: np.ndarray,
        tau_s: np.ndarray,
        flow: MassFlow,
    ) -> np.ndarray:
        """The inflow equations' residual M s' + D s - tau / 2.

        Parameters
        ----------
        states_dot, states : ndarray, (..., S)
            The states' rates (per rev) and values.
        tau_c, tau_s : ndarray
            The forcing's cosine and sine groups (the blades' :meth:`pressures`, summed).
        flow : MassFlow
            One flow state, or a batch's (:func:`stack_flows`).

        Returns
        -------
        ndarray, (..., S)
            The residual.
        """

    @abstractmethod
    def apparent_mass(self) -> np.ndarray:
        """The apparent mass matrix M.

        Returns
        -------
        ndarray, (S, S)
            Symmetric positive definite.
        """

    def stack_flows(self, flows: list[MassFlow], shape: tuple[int, ...]) -> MassFlow:
        """The flow states of a batch (:func:`stack_flows`).

        Parameters
        ----------
        flows : list of MassFlow
            One per trajectory.
        shape : tuple of int
            The batch's leading axes.

        Returns
        -------
        MassFlow
            Arrays with leading axes ``shape``.
        """
        return stack_flows(flows, shape)


REGISTRY: Registry[InflowModel] = Registry(
    "inflow model", "inflow", "rotorbody.aero.inflow", first=("peters-he", "uniform")
)
register = REGISTRY.register


def get_inflow_model(name: str) -> type[InflowModel]:
    """The registered inflow model ``name``.

    Parameters
    ----------
    name : str
        A registered name (:func:`registered_inflow_models`).

    Returns
    -------
    type[InflowModel]
        The model's class (an instance is made per configuration, with its number of states).

    Raises
    ------
    ValueError
        For an unknown name, naming the valid ones.

    Examples
    --------
    >>> from rotorbody.aero.inflow.base import get_inflow_model
    >>> get_inflow_model("peters-he").__name__
    'PetersHeInflow'
    """
    return REGISTRY.get(name)


def registered_inflow_models() -> tuple[str, ...]:
    """Names of all registered inflow models, the built-in ones first.

    Returns
    -------
    tuple of str
        ``"peters-he"`` and ``"uniform"``, then any other sorted.

    Examples
    --------
    >>> from rotorbody.aero.inflow.base import registered_inflow_models
    >>> registered_inflow_models()
    ('peters-he', 'uniform')
    """
    return REGISTRY.names()
