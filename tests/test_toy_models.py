"""Models added from a test file alone, with no edit to the package: the seats of the redesign
(issue 29) take an inflow model as rotorbody/aero/inflow takes its own.

The toy inflow is the Peters-He wake truncated to its collective state alpha_1^0, written
here from the closed forms (Peters & He, J. Aircraft 32(2), 1995): shape phi_1^0 = sqrt(3),
apparent mass K_1^0 = 2/pi, influence Gamma_11^00 = 3/4 (in axial flow), mass-flow parameter
V_T, forcing tau_1^0c = (1/2pi) sum_i int L_i phi_1^0 dr. In hover the trim's cyclic inflow
states vanish and the multiblade equations separate by harmonic (an isotropic rotor), so:

* its hover trim is the Peters-He trim (the cyclic states are zero there), to round-off;
* its collective modes (flap, lag and inflow collective) are Peters-He's, whose cyclic inflow
  states couple only to the cyclic modes.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_inflow_contract import check_inflow_contract
from test_trim import (
    test_hinge_moments_by_force_summation_about_their_axes_in_hover as hinge_identity,
)

from rotorbody.aero.aeroelastic_system import aeroelastic_system
from rotorbody.aero.inflow import InflowModel, MassFlow, register
from rotorbody.aero.inflow.base import momentum_inflow
from rotorbody.model.params import RotorBodyParameters
from rotorbody.stability.aeroelastic_modes import hover_modes
from rotorbody.trim.hover import hover_trim

SQRT3 = math.sqrt(3.0)


@register
class CollectiveInflow(InflowModel):
    """One state: the uniform part of the Peters-He wake (alpha_1^0)."""

    name = "toy-collective"

    @property
    def n_states(self) -> int:
        return 1

    def state_labels(self) -> list[str]:
        return ["inflow collective"]

    def at(self, states, psi, uniform_inflow, radius=None) -> np.ndarray:
        points = self.radius.size if radius is None else np.size(radius)
        alpha = np.asarray(states)[..., 0]
        return SQRT3 * alpha[..., None, None] * np.ones((*np.shape(psi), points))

    def pressures(self, lift, psi):
        integral = np.einsum("...bp,p->...b", lift, self.weights * SQRT3)
        tau_c = (integral / (2.0 * math.pi) * np.ones(np.shape(psi)))[..., None]
        return tau_c, np.zeros((*tau_c.shape[:-1], 0))

    def mass_flow(self, thrust_coefficient, disk_inflow=0.0) -> MassFlow:
        lam, total, skew = momentum_inflow(self.advance_ratio, thrust_coefficient, disk_inflow)
        v_t = math.hypot(self.advance_ratio, total)
        damping = np.array([[v_t / 0.75]])  # V_T L^-1, L = Gamma_11^00 = 3/4
        return MassFlow(lam, skew, np.array([v_t]), np.zeros(0), damping, np.zeros((0, 0)))

    def residual(self, states_dot, states, tau_c, tau_s, flow) -> np.ndarray:
        mass = 2.0 / math.pi
        return (
            mass * np.asarray(states_dot)
            + (flow.damping_cos @ np.asarray(states)[..., None])[..., 0]
            - tau_c / 2
        )

    def apparent_mass(self) -> np.ndarray:
        return np.array([[2.0 / math.pi]])


BASE = RotorBodyParameters(interblade_stiffness=0.4, interblade_damping=0.02)


def test_the_toy_inflow_keeps_the_contract():
    check_inflow_contract("toy-collective")


def test_the_toy_inflow_hover_trim_is_peters_he_s():
    toy = hover_trim(aeroelastic_system(BASE, "ground", inflow="toy-collective"))
    full = hover_trim(aeroelastic_system(BASE, "ground", inflow="peters-he"))
    assert toy.settings.inflow == "toy-collective"
    # the cyclic states of the Peters-He trim vanish (axisymmetric hover): measured 0.0
    assert np.abs(full.inflow_states[0, 1:]).max() < 1e-15
    # the trims agree to round-off: measured 7.6e-15 relative on the collective, 1.4e-15 on
    # q, 8.9e-15 relative on the collective inflow state
    assert toy.controls.collective == pytest.approx(full.controls.collective, rel=1e-13)
    assert np.allclose(toy.q, full.q, rtol=0, atol=1e-14)
    assert toy.inflow_states[0, 0] == pytest.approx(full.inflow_states[0, 0], rel=1e-13)


def test_the_toy_inflow_modes_are_peters_he_s_collective_modes():
    toy_system = aeroelastic_system(BASE, "ground", inflow="toy-collective")
    full_system = aeroelastic_system(BASE, "ground", inflow="peters-he")
    toy = hover_modes(toy_system, hover_trim(toy_system))
    full = hover_modes(full_system, hover_trim(full_system))
    assert [label for label in toy.labels if label.startswith("inflow")] == ["inflow collective"]
    assert {"inflow longitudinal", "inflow lateral"} & set(full.labels)  # the cyclic states
    for label in ("flap collective", "lag collective", "inflow collective"):
        a, b = toy[label].eigenvalue, full[label].eigenvalue
        # measured 3.1e-15 relative at most: the collective block is the same equations
        assert abs(a - b) <= 1e-13 * abs(b), (label, a, b)
    # and the toy has lost the cyclic inflow: the flap regressive root moves (measured 0.22)
    shift = abs(toy["flap regressive"].eigenvalue - full["flap regressive"].eigenvalue)
    assert shift > 0.05


def test_the_toy_inflow_through_the_entry_point_and_in_forward_flight():
    # rotorbody.analysis.modes takes the registered name; in forward flight the toy's trim and
    # Floquet modes run too (its skewed wake is not modelled: a contract, not a physics, check)
    import rotorbody as rb

    hover = rb.modes(BASE, "ground", inflow="toy-collective")
    assert hover.trim.settings.inflow == "toy-collective"
    flight = rb.modes(BASE.replace(advance_ratio=0.15), "air", inflow="toy-collective")
    assert flight.trim.settings.inflow == "toy-collective" and flight.trim.periodic
    assert "inflow collective" in flight.labels and "inflow lateral" not in flight.labels


def test_the_loads_work_with_the_toy_inflow():
    # the spanwise loads take the system's section chain, so any inflow model: the hover
    # hinge-moment identity of tests/test_trim.py (force summation = the springs' moments,
    # to 1e-10) holds with the toy model as with Peters-He and uniform inflow
    hinge_identity("toy-collective")

