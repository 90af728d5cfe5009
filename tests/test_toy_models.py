"""Models added from a test file alone, with no edit to the package: the seats of the redesign
(issue 29) take an inflow model as rotorbody/aero/inflow takes its own, and an interblade
element law whose stiffness depends on the stretch as rotorbody/model/elements takes its own.

The toy element law is a hardening spring, F = k (s + kappa s^3), with the paper's damper. Its
checks: the eps^2 equations drop the cubic term (it is third order); the exact equations'
generalised force is the gradient of its energy k kappa s^4 / 4 (central differences); at the
zero state its modes are the linear law's; and the Exudyn model, given the same law as its
spring-damper's user force, has the analytic exact residual at a large state.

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
from test_element_contract import both_models_at_a_lagged_state, check_element_contract
from test_inflow_contract import check_inflow_contract
from test_trim import (
    test_hinge_moments_by_force_summation_about_their_axes_in_hover as hinge_identity,
)

from rotorbody.aero.aeroelastic_system import aeroelastic_system
from rotorbody.aero.inflow import InflowModel, MassFlow, register
from rotorbody.aero.inflow.base import momentum_inflow
from rotorbody.model.elements import ElementModel
from rotorbody.model.elements import register as register_element
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.system import RotorBodySystem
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


# ----------------------------------------------------------------------- a toy element law
KAPPA = 2000.0  # per R^2: kappa s^2 = 0.45 at a stretch of 0.015 R (lag 0.05 rad at h)


@register_element
class CubicElement(ElementModel):
    """A hardening spring, F = k (s + kappa s^3), in parallel with the paper's damper: a law
    whose stiffness depends on the stretch (dF/ds = k (1 + 3 kappa s^2))."""

    name = "toy-cubic"
    parameter_names = ("w_h2", "c_IB", "kappa")

    def force(self, stretch, rate, p, arm, functions):
        spring = p["w_h2"] / arm**2 * (stretch + p["kappa"] * stretch**3)
        return spring + p["c_IB"] / arm**2 * rate

    def parameter_values(self, element) -> dict[str, float]:
        return {
            "w_h2": element.interblade_stiffness**2,
            "c_IB": element.interblade_damping_coefficient,
            "kappa": KAPPA,
        }


CUBIC = BASE.replace(lock_number=0.0, interblade_stiffness=0.6, element_model="toy-cubic")
LINEAR = CUBIC.replace(element_model="linear")


def _stretches(sections, q, params):
    """Each element's stretch L - L0 at the static state q, from the sections' kinematics
    (the pins at h on blades k and k + 1), independent of the element's derivation."""
    pins, _ = sections.stations(0.0, q, np.zeros_like(q), params.interblade_attachment)
    return np.linalg.norm(pins - np.roll(pins, -1, axis=0), axis=-1) - params.interblade_length


def _state(system, seed=7, scale=0.05):
    rng = np.random.default_rng(seed)
    return rng.normal(scale=scale, size=system.n_dofs)


def test_the_toy_element_keeps_the_contract():
    check_element_contract("toy-cubic")


def test_the_eps2_equations_drop_the_cubic_term():
    # the stretch is O(eps): k kappa s^3 is third order, so the eps^2 equations of the toy law
    # are the linear law's (to round-off: the same expressions, generated twice)
    toy, linear = (RotorBodySystem(p, "ground", ordering="eps2") for p in (CUBIC, LINEAR))
    q, qd = _state(toy), _state(toy, seed=8)
    a = toy.residual(0.3, q, qd, np.zeros_like(q))
    b = linear.residual(0.3, q, qd, np.zeros_like(q))
    assert np.abs(a - b).max() <= 1e-14 * np.abs(b).max()  # measured 0.0


def test_the_exact_equations_carry_the_law_s_energy():
    # the generalised force of the cubic term is the gradient of its energy
    # V = sum_k k kappa s_k^4 / 4, s_k = L_k(q) - L0, the stretch from the sections'
    # kinematics (not from the element's derivation); the linear parts cancel. Central
    # differences converge to it as step^2 (measured 2.6e-4, 2.6e-6, 2.6e-8 of the largest at
    # steps 1e-3, 1e-4, 1e-5); Richardson's extrapolation from 1e-4 and 5e-5: 7.4e-12
    toy, linear = (RotorBodySystem(p, "ground", ordering="exact") for p in (CUBIC, LINEAR))
    sections = aeroelastic_system(CUBIC, "ground", ordering="exact").sections
    h, nb = CUBIC.interblade_attachment, CUBIC.n_blades
    k = CUBIC.interblade_stiffness**2 / h**2

    def energy(q):
        stretch = _stretches(sections, q, CUBIC)
        return np.sum(k * KAPPA * stretch**4 / 4)

    q = _state(toy)
    zero = np.zeros_like(q)
    extra = toy.residual(0.0, q, zero, zero) - linear.residual(0.0, q, zero, zero)

    def central(step):
        return np.array(
            [(energy(q + step * e) - energy(q - step * e)) / (2 * step) for e in np.eye(q.size)]
        )

    gradient = (4 * central(5e-5) - central(1e-4)) / 3
    assert np.abs(extra).max() > 1e-4  # the cubic term is there (measured 2.1e-4)
    assert np.abs(extra - gradient).max() <= 5e-11 * np.abs(extra).max()
    assert nb == 3


def test_the_toy_element_through_modes_trim_and_loads():
    # at the zero state the cubic term has no stiffness: the in-vacuo modes are the linear
    # law's (measured 0.0 in both orderings); the hover trim with aerodynamics runs and
    # its element force is the law's at the trim's stretch
    import rotorbody as rb
    from rotorbody.loads import element_force

    for ordering in ("eps2", "exact"):
        toy = rb.modes(CUBIC, "ground", ordering=ordering)
        linear = rb.modes(LINEAR, "ground", ordering=ordering)
        for mode in linear.modes:
            assert abs(toy[mode.label].eigenvalue - mode.eigenvalue) <= 1e-12 * abs(mode.eigenvalue)
    flying = CUBIC.replace(lock_number=BASE.lock_number)
    system = aeroelastic_system(flying, "ground", ordering="exact")
    trim = hover_trim(system)
    force = element_force(system, trim)
    stretch = _stretches(system.sections, trim.q[0], flying)  # hover: q' = 0
    h = flying.interblade_attachment
    expected = flying.interblade_stiffness**2 / h**2 * (stretch + KAPPA * stretch**3)
    assert np.allclose(force[0], expected, rtol=1e-12, atol=0)
    assert abs(stretch).max() > 1e-4  # the coning shortens the chord between the pins


@pytest.mark.multibody
def test_the_toy_element_in_both_models():
    # the multibody model evaluates the same law (Exudyn's spring-damper with the law as its
    # user force): at a coned, lagged state with rates its exact nonlinear residual equals the
    # analytic exact equations' (as tests/test_multibody_tree.py finds for the linear law,
    # < 1e-12), and both differ from the linear law's by the cubic term. Measured 1.8e-16
    # (the residual is 0.33 at most; the cubic term's part 1.0e-5)
    p = CUBIC.replace(hinge_offset=0.04)
    analytic, multibody, linear = both_models_at_a_lagged_state(p, 0.5)
    assert np.abs(analytic - multibody).max() < 1e-14
    assert np.abs(multibody - linear).max() > 1e-6  # the user force is the law's, not k s


def test_the_toy_element_s_fast_route_equals_lagrange_s_textbook_one():
    # the exact equations by the fast (d'Alembert) route against Lagrange's operator on T, V,
    # D plus the law's force along the element (rotorbody.model.derive.lagrange_reference),
    # at random arguments, as tests/test_derive.py checks the linear law's: measured 1e-15
    import sympy as sp

    from rotorbody.model import derive
    from rotorbody.model.blades import get_blade_model

    component = derive.element_component(get_blade_model("rigid"), CubicElement())
    fast = derive.equations_of_motion(component, "exact")
    reference = derive.lagrange_reference(component)
    symbols = [*fast.arguments, *component.params]
    f_fast = sp.lambdify(symbols, list(fast.residual), "numpy", cse=True)
    f_ref = sp.lambdify(symbols, list(reference.residual), "numpy", cse=True)
    rng = np.random.default_rng(11)
    for _ in range(3):
        values = rng.uniform(0.2, 1.0, size=len(symbols))
        a, b = np.array(f_fast(*values), float), np.array(f_ref(*values), float)
        np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-12)
        assert np.abs(a).max() > 1e-3
