"""Uniform inflow: momentum theory's lambda everywhere on the disk, no inflow states.

lambda = lambda_m = C_T / (2 sqrt(mu^2 + lambda_T^2)) at every section (Glauert's momentum
theory, :func:`rotorbody.aero.inflow.base.momentum_inflow`): the inflow of
blade-element-momentum checks and of the cross-model comparisons, whose Exudyn model has no
wake. Held at the trim's value in a perturbation (the thrust's change does not move it).
"""

from __future__ import annotations

import numpy as np

from rotorbody.aero.inflow.base import InflowModel, MassFlow, momentum_inflow, register

__all__ = ["UniformInflow"]


@register
class UniformInflow(InflowModel):
    """Momentum inflow, the same at every section and azimuth; no states.

    Parameters
    ----------
    params : RotorBodyParameters
        The configuration (``advance_ratio``).
    radius : ndarray, (P,)
        The quadrature points' distances from the shaft, per R.
    weights : ndarray, (P,)
        Their quadrature weights.

    Examples
    --------
    >>> import numpy as np
    >>> from rotorbody.aero.inflow.uniform import UniformInflow
    >>> from rotorbody.model.params import RotorBodyParameters
    >>> model = UniformInflow(RotorBodyParameters(), np.linspace(0.2, 1.0, 5), np.full(5, 0.2))
    >>> model.n_states, model.at(np.zeros(0), np.zeros(4), 0.05).shape
    (0, (4, 5))
    """

    name = "uniform"

    @property
    def n_states(self) -> int:
        return 0

    def state_labels(self) -> list[str]:
        return []

    def at(self, states, psi, uniform_inflow, radius=None) -> np.ndarray:
        points = self.radius.size if radius is None else np.size(radius)
        lam = np.asarray(uniform_inflow)[..., None, None] * np.ones((psi.shape[-1], points))
        return np.broadcast_to(lam, np.broadcast_shapes(lam.shape, (*psi.shape, points)))

    def pressures(self, lift, psi) -> tuple[np.ndarray, np.ndarray]:
        empty = np.zeros((*np.broadcast_shapes(np.shape(lift)[:-1], np.shape(psi)), 0))
        return empty, empty

    def mass_flow(self, thrust_coefficient: float, disk_inflow: float = 0.0) -> MassFlow:
        lam, _, skew = momentum_inflow(self.advance_ratio, thrust_coefficient, disk_inflow)
        none = np.zeros(0)
        return MassFlow(lam, skew, none, none, np.zeros((0, 0)), np.zeros((0, 0)))

    def residual(self, states_dot, states, tau_c, tau_s, flow: MassFlow) -> np.ndarray:
        return np.zeros((*np.shape(states)[:-1], 0))

    def apparent_mass(self) -> np.ndarray:
        return np.zeros((0, 0))
