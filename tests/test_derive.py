"""The derivation: two routes agree, generated code matches SymPy, the eps^2 ordering is O(eps^3).

References: Lagrange's equations applied directly to T, V, D (the textbook operator,
``derive.lagrange_reference``) for the fast route; the definition of the eps^2 ordering (the
paper, "Analytical Model": terms up to and including eps^2 kept) for the ordering test.
"""

import numpy as np
import pytest
import sympy as sp

from rotorbody.model import derive
from rotorbody.model.blades import get_blade_model
from rotorbody.model.codegen import load_model
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.system import RotorBodySystem

RNG = np.random.default_rng(20261214)
COMPONENTS = {
    "blade": derive.blade_component,
    "element": derive.element_component,
    "element_mass": derive.element_mass_component,
    "fuselage": lambda model: derive.fuselage_component(),
    "blade_hub": lambda model: derive.blade_component(model, hub=True),
    "element_mass_hub": lambda model: derive.element_mass_component(model, hub=True),
    "hub": lambda model: derive.hub_component(),
}
# A configuration that exercises every term: hinge offset, elements with mass and damping,
# a non-nominal rotor speed, body dampers, flap-lag coupling at a nonzero pitch.
RICH = RotorBodyParameters(
    lock_number=0.0,
    hinge_offset=0.05,
    interblade_stiffness=1.1,
    interblade_damping=0.03,
    interblade_mass=0.2,
    rotor_speed=0.9,
    lag_damping=0.02,
    flap_damping=0.01,
    pitch_damping=0.05,
    roll_damping=0.04,
    cg_offset=0.03,
)


def _random_values(symbols, scale=1.0):
    return [scale * RNG.uniform(0.2, 1.0) for _ in symbols]


@pytest.mark.parametrize("name", list(COMPONENTS))
def test_fast_route_equals_lagrange_reference(name):
    """Exact equations: the d'Alembert form of Lagrange's operator equals the textbook one."""
    model = get_blade_model("rigid")
    component = COMPONENTS[name](model)
    fast = derive.equations_of_motion(component, "exact")
    reference = derive.lagrange_reference(component)
    symbols = [*fast.arguments, *component.params]
    f_fast = sp.lambdify(symbols, list(fast.residual), "numpy", cse=True)
    f_ref = sp.lambdify(symbols, list(reference.residual), "numpy", cse=True)
    for _ in range(3):
        values = _random_values(symbols)
        a, b = np.array(f_fast(*values), float), np.array(f_ref(*values), float)
        np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("ordering", ["eps2", "exact"])
@pytest.mark.parametrize("name", ["blade", "element", "fuselage", "blade_hub", "hub"])
def test_generated_code_matches_symbolic_residual(name, ordering):
    model = get_blade_model("rigid")
    component = COMPONENTS[name](model)
    eq = derive.equations_of_motion(component, ordering)
    symbols = [*eq.arguments, *component.params]
    expected = sp.lambdify(symbols, list(eq.residual), "numpy")
    generated = load_model("rigid", ordering)
    assert generated.arguments(name) == tuple(s.name for s in eq.arguments)
    values = _random_values(symbols, 0.5)
    n_args = len(eq.arguments)
    out = np.zeros(len(component.coords))
    generated.function(name)(out, values[:n_args], values[n_args:])
    np.testing.assert_allclose(out, np.array(expected(*values), float), rtol=1e-11, atol=1e-13)


def _random_state(n, amplitude):
    return [amplitude * RNG.uniform(-1, 1, n) for _ in range(3)]


def test_eps2_and_exact_differ_at_third_order():
    """Halving the state amplitude divides the eps^2 - exact difference by ~8 (O(eps^3))."""
    eps2 = RotorBodySystem(RICH, "ground", ordering="eps2")
    exact = RotorBodySystem(RICH, "ground", ordering="exact")
    direction = _random_state(eps2.n_dofs, 1.0)
    differences = []
    for amplitude in (0.04, 0.02, 0.01):
        q, qd, qdd = (amplitude * d for d in direction)
        diff = eps2.residual(0.37, q, qd, qdd) - exact.residual(0.37, q, qd, qdd)
        differences.append(np.linalg.norm(diff))
    assert differences[0] > 1e-7  # the orderings do differ
    for big, small in zip(differences, differences[1:], strict=False):
        assert big / small == pytest.approx(8.0, rel=0.08)
    # ... whereas the eps^2 terms themselves are kept: at first order the two agree exactly
    lin_a, lin_b = eps2.linearize(0.37), exact.linearize(0.37)
    for a, b in zip(
        (lin_a.mass, lin_a.damping, lin_a.stiffness),
        (lin_b.mass, lin_b.damping, lin_b.stiffness),
        strict=True,
    ):
        np.testing.assert_allclose(a, b, atol=1e-12)


@pytest.mark.parametrize("ordering", ["eps2", "exact"])
def test_mass_matrix_symmetric_positive_definite(ordering):
    system = RotorBodySystem(RICH, "ground", ordering=ordering)
    for tau in (0.0, 1.3, 4.0):
        q, qd, _ = _random_state(system.n_dofs, 0.1)
        mass = system.linearize(tau, q, qd).mass
        np.testing.assert_allclose(mass, mass.T, atol=1e-13)
        assert np.linalg.eigvalsh(mass).min() > 0


@pytest.mark.parametrize("ordering", ["eps2", "exact"])
@pytest.mark.parametrize("n_blades", [2, 3, 4, 5])
def test_zero_state_is_an_equilibrium(ordering, n_blades):
    system = RotorBodySystem(RICH.replace(n_blades=n_blades), "ground", ordering=ordering)
    zero = np.zeros(system.n_dofs)
    for tau in np.linspace(0.0, 6.0, 7):
        assert np.abs(system.residual(tau, zero, zero, zero)).max() < 1e-13


def test_element_exerts_no_moment_on_the_body():
    """A rigid rotation keeps the element's length: its spring and damper act on blades only."""
    generated = load_model("rigid", "eps2")
    assert "alpha_p" not in generated.coordinates("element")
    assert "psi" not in generated.arguments("element")


def test_cache_key_follows_the_model_definition():
    from rotorbody.model import codegen

    model = get_blade_model("rigid")
    assert codegen.model_hash(model, "eps2") != codegen.model_hash(model, "exact")
    assert codegen.model_hash(model, "eps2") == codegen.model_hash(model, "eps2")
    path = load_model("rigid", "eps2").path
    assert codegen.model_hash(model, "eps2")[:20] in path.name


@pytest.mark.parametrize("condition", ["clamped", "ground", "hub"])
def test_symbolic_zero_state_jacobian_equals_complex_step(condition):
    # Two independent routes to the same matrices: the degree-1 truncation printed
    # symbolically (used about the zero state) and the complex step of the full residual
    # (used about any other state; here asked for by passing the zero state explicitly).
    p = RICH.with_overrides(["blade[2].lag_damping=0.05", "element[1].interblade_mass=0.3"])
    system = RotorBodySystem(p, condition)
    tau = np.linspace(0.0, 7.0, 5)
    symbolic = system.linearize(tau)
    stepped = system.linearize(tau, q=np.zeros(system.n_dofs))
    for kind in ("mass", "damping", "stiffness"):
        a, b = getattr(symbolic, kind), getattr(stepped, kind)
        assert np.abs(a).max() > 0
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * np.abs(b).max())
