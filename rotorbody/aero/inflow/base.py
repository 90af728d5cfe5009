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


@dataclass(frozen=True)
class MassFlow:
    """The wake's flow state at one thrust and disk attitude (Peters & He 1995).

    Attributes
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
    """

    uniform_inflow: float | np.ndarray
    skew_angle: float | np.ndarray
    v_cos: np.ndarray
    v_sin: np.ndarray
    damping_cos: np.ndarray
    damping_sin: np.ndarray


class InflowRangeError(ValueError):
    """The free stream flows up through the disk (lambda_T <= 0): outside momentum theory."""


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
        The free stream's component down through the disk (mu tan of the disk's forward
        tilt), 0 in hover.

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

    Parameters
    ----------
    params : RotorBodyParameters
        The configuration (a model reads what it needs: the advance ratio, a truncation).
    radius : ndarray, (P,)
        The quadrature points' distances from the shaft, per R.
    weights : ndarray, (P,)
        Their quadrature weights (for the pressure coefficients' span integrals).
    """

    name: ClassVar[str]

    def __init__(self, params: RotorBodyParameters, radius, weights) -> None:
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
        """One mode label per state, in order (docs/conventions.md: ``inflow ...``)."""

    @abstractmethod
    def at(self, states, psi, uniform_inflow, radius=None) -> np.ndarray:
        """lambda, positive down the shaft per Omega R, at the blades' quadrature points
        (..., Nb, P), or at the distances ``radius`` (P',) from the shaft, from the states
        (..., S) at the blade azimuths psi (..., Nb) and the momentum value
        ``uniform_inflow`` lambda_m."""

    @abstractmethod
    def pressures(self, lift, psi) -> tuple[np.ndarray, np.ndarray]:
        """Each blade's part of the forcing tau, (..., Nb, S_c) and (..., Nb, S - S_c), from
        its circulatory lift (..., Nb, P), L / (rho Omega^2 R^3) at the quadrature points, at
        the azimuths psi; the leading axes ``...`` are the lift's and psi's broadcast."""

    @abstractmethod
    def mass_flow(self, thrust_coefficient: float, disk_inflow: float = 0.0) -> MassFlow:
        """The wake's flow state at a thrust (:func:`momentum_inflow`) with the matrices the
        residual applies to the states."""

    @abstractmethod
    def residual(self, states_dot, states, tau_c, tau_s, flow: MassFlow) -> np.ndarray:
        """M s' + D s - tau / 2, (..., S); ``flow`` one :class:`MassFlow` or a batch's
        (:func:`stack_flows`)."""

    @abstractmethod
    def apparent_mass(self) -> np.ndarray:
        """M, (S, S), symmetric positive definite."""

    def stack_flows(self, flows: list[MassFlow], shape: tuple[int, ...]) -> MassFlow:
        """The flow states of a batch (:func:`stack_flows`)."""
        return stack_flows(flows, shape)


REGISTRY: Registry[InflowModel] = Registry(
    "inflow model", "inflow", "rotorbody.aero.inflow", first=("peters-he", "uniform")
)
register = REGISTRY.register


def get_inflow_model(name: str) -> type[InflowModel]:
    """The registered inflow model ``name`` (ValueError naming the choices)."""
    return REGISTRY.get(name)


def registered_inflow_models() -> tuple[str, ...]:
    """Names of all registered inflow models, the built-in ones first."""
    return REGISTRY.names()
