"""The contract every registered blade model must pass (STYLE.md, after scikit-fem's element tests).

For each model in the registry, on the isolated rotor (body clamped) and in ground contact:
positive-definite symmetric mass matrix, the zero state an equilibrium, the isolated-blade
rotating flap and lag frequencies (the lowest of each kind, for a model with several modes)
equal to ``flap_frequency`` and ``lag_frequency`` (their definition, docs/conventions.md), and the
Omega -> 0 limit: centrifugal stiffening vanishes as Omega_R^2, so the rotating frequencies
squared are smooth in Omega_R^2 with the nonrotating frequency as intercept (Southwell form
nu^2 = nu_NR^2 + K Omega_R^2 + O(Omega_R^4); exact, linear, for a one-mode-per-kind blade).
"""

import numpy as np
import pytest

from rotorbody.model.blades import get_blade_model, registered_models
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.system import RotorBodySystem

BASE = RotorBodyParameters(
    lock_number=0.0,
    hinge_offset=0.05,
    interblade_stiffness=0.6,
    flap_frequency=1.15,  # attainable by every model (a clamped elastic blade needs > 1.07)
    lag_frequency=0.7,
)


def _rotating_frequencies_squared(params, model, lowest=False):
    """Rotating-frame frequencies squared, flap ones first then lag, each family sorted
    (``lowest``: the Nb lowest of each family, one per blade)."""
    lin = RotorBodySystem(params, "clamped", blade_model=model).linearize()
    values, vectors = np.linalg.eig(np.linalg.solve(lin.mass, lin.stiffness))
    kinds = np.array(get_blade_model(model).dof_kinds * params.n_blades)
    dominant = kinds[np.argmax(np.abs(vectors), axis=0)]
    count = params.n_blades if lowest else len(kinds)
    return np.concatenate([np.sort(values.real[dominant == k])[:count] for k in ("flap", "lag")])


@pytest.mark.parametrize("model", registered_models())
def test_model_declares_its_interface(model):
    blade = get_blade_model(model)
    assert set(blade.dof_kinds) <= {"flap", "lag"}
    assert len(blade.parameter_values(BASE)) == len(blade.parameter_names)


@pytest.mark.parametrize("model", registered_models())
def test_mass_matrix_and_equilibrium(model):
    rng = np.random.default_rng(1)
    system = RotorBodySystem(BASE, "ground", blade_model=model)
    zero = np.zeros(system.n_dofs)
    assert np.abs(system.residual(0.4, zero, zero, zero)).max() < 1e-13
    mass = system.linearize(0.4, rng.uniform(-0.1, 0.1, system.n_dofs)).mass
    np.testing.assert_allclose(mass, mass.T, atol=1e-13)
    assert np.linalg.eigvalsh(mass).min() > 0


@pytest.mark.parametrize("model", registered_models())
@pytest.mark.parametrize("condition", ["clamped", "air", "hub"])
def test_residual_and_mass_equal_the_residual_and_its_complex_step(model, condition):
    # the trim's q'' comes from F at q'' = 0 and the mass matrix's columns, each component
    # perturbed in its own coordinates (RotorBodySystem.residual_and_mass): they must be F
    # itself and the complex-step mass matrix of linearize, at a random state with elements
    rng = np.random.default_rng(2)
    system = RotorBodySystem(BASE.replace(interblade_mass=0.02), condition, blade_model=model)
    n = system.n_dofs
    q, qd = rng.uniform(-0.1, 0.1, (2, 3, n))
    tau = np.array([0.1, 0.7, 2.0])
    f0, columns = system.residual_and_mass(tau, q, qd)
    np.testing.assert_allclose(f0, system.residual(tau, q, qd, np.zeros(n)), rtol=0, atol=1e-12)
    for k in range(tau.size):
        mass = system.linearize(tau[k], q[k], qd[k]).mass
        np.testing.assert_allclose(columns[k], mass, rtol=0, atol=1e-11)
    blade = np.arange(system.n_blades * system.blade_dofs)
    _, some = system.residual_and_mass(tau, q, qd, columns=blade)
    np.testing.assert_allclose(some, columns[..., blade], rtol=0, atol=1e-13)


@pytest.mark.parametrize("batch", [2, 400])
def test_the_scatter_by_rows_is_add_at_bit_for_bit(batch):
    # The components' scatter into the system's arrays (rotorbody.model.scatter.add_by_rows):
    # three rows sharing two coordinates (the body's), each with a coordinate held at zero
    # (-1, the dropped slot), onto a non-zero start; the rows path (batch 400: 4800 values)
    # and np.add.at's (batch 2) give np.add.at's numbers exactly, the dropped slot aside (a
    # mutant adding the rows in reverse order changes the shared entries' last bits). Rows
    # whose coordinates repeat go to np.add.at.
    from rotorbody.model.scatter import add_by_rows

    rng = np.random.default_rng(4)
    index = np.array([[0, 1, 6, 7, -1], [2, 3, 6, 7, -1], [4, 5, 6, 7, -1]])
    start = rng.standard_normal((batch, 9))
    values = rng.standard_normal((batch, 3, 5)) * 10.0 ** rng.integers(-8, 8, (batch, 3, 5))
    expected = start.copy()
    np.add.at(expected, (..., index), values)
    got = start.copy()
    add_by_rows(got, (index,), values, distinct=True)
    assert np.array_equal(got[:, :8], expected[:, :8])
    repeated = np.array([[0, 0, 1], [1, 2, 2]])
    expected, got = start.copy(), start.copy()
    np.add.at(expected, (..., repeated), values[:, :2, :3])
    add_by_rows(got, (repeated,), values[:, :2, :3], distinct=False)
    assert np.array_equal(got, expected)


@pytest.mark.parametrize("model", registered_models())
def test_isolated_rotating_frequencies(model):
    p = BASE.replace(interblade_stiffness=0.0)
    nu2 = _rotating_frequencies_squared(p, model, lowest=True)
    nb = p.n_blades
    np.testing.assert_allclose(
        nu2, [p.flap_frequency**2] * nb + [p.lag_frequency**2] * nb, rtol=1e-9
    )


@pytest.mark.parametrize("model", registered_models())
def test_centrifugal_stiffening_vanishes_with_rotor_speed(model):
    # nu^2(s) = a + b s^2 + c s^4 + ... in the rotor speed s = Omega_R: fitted on three small
    # speeds, the value at a fourth (smaller) one is predicted to the O(s^6) remainder.
    p = BASE.replace(interblade_stiffness=0.0)
    speeds = np.array([0.04, 0.08, 0.12])
    nu2 = np.array([_rotating_frequencies_squared(p.replace(rotor_speed=s), model) for s in speeds])
    design = np.vander(speeds**2, 3, increasing=True)
    coefficients = np.linalg.solve(design, nu2)
    low = 1e-3
    predicted = coefficients[0] + coefficients[1] * low**2 + coefficients[2] * low**4
    measured = _rotating_frequencies_squared(p.replace(rotor_speed=low), model)
    np.testing.assert_allclose(measured, predicted, rtol=1e-6, atol=1e-9)
    # and for the paper's blade the intercepts are the root springs of docs/conventions.md
    if model == "rigid":
        expected = [p.flap_root_stiffness] * 3 + [p.lag_root_stiffness] * 3
        np.testing.assert_allclose(measured, expected, atol=1e-5)


@pytest.mark.parametrize("model", registered_models())
def test_registration_and_parameter_mapping(model):
    blade = get_blade_model(model)
    assert blade.name == model and type(get_blade_model(model)) is type(blade)
    assert all(path.exists() for path in blade.definition_files())
    values = blade.parameter_values(BASE)
    assert tuple(values) == blade.parameter_names  # a mapping, in the declared order
    assert all(np.all(np.isfinite(v)) for v in values.values())


@pytest.mark.parametrize("model", registered_models())
def test_section_axes_are_rotations(model):
    # the aerodynamics resolve the air on the section axes: at any state a proper rotation
    # (columns span, lead, normal), at the zero state the hub-frame axes turned to the blade
    from rotorbody.aero.sections import BladeSections

    rng = np.random.default_rng(3)
    system = RotorBodySystem(BASE, "ground", blade_model=model, ordering="exact")
    sections = BladeSections(system, BASE)
    stations = np.array([0.1, 0.5, 0.9])
    zero = np.zeros(system.n_dofs)
    _, axes0, *_ = sections.state(0.0, zero, zero, stations)
    np.testing.assert_allclose(axes0[0, 0], np.eye(3), atol=1e-14)  # blade 1 at psi = 0
    q = rng.uniform(-0.05, 0.05, system.n_dofs)
    _, axes, *_ = sections.state(0.3, q, zero, stations)
    gram = np.swapaxes(axes, -1, -2) @ axes
    np.testing.assert_allclose(gram, np.broadcast_to(np.eye(3), gram.shape), atol=1e-12)
    assert np.all(np.linalg.det(axes) > 0)


@pytest.mark.parametrize("model", registered_models())
def test_root_hinge_and_angle_weights(model):
    # the loads' interface: a hinge's springs and dampers are the structure's own at the hinge
    # (centrifugal stiffening ~ Omega_R^2 removed by a slow rotor); without a hinge, the flap
    # and lead angles are combinations of the coordinates of their own kind
    blade = get_blade_model(model)
    kinds = np.array(blade.dof_kinds)
    flap, lag = blade.flap_angle_weights(BASE), blade.lag_angle_weights(BASE)
    assert flap.shape == lag.shape == kinds.shape
    assert np.all(flap[kinds != "flap"] == 0) and np.any(flap[kinds == "flap"] != 0)
    assert np.all(lag[kinds != "lag"] == 0) and np.any(lag[kinds == "lag"] != 0)
    hinge = blade.root_hinge(BASE)
    if hinge is None:
        assert "beta" not in blade.dof_names
        return
    slow = BASE.replace(rotor_speed=1e-4, interblade_stiffness=0.0)
    lin = RotorBodySystem(slow, "clamped", blade_model=model).linearize()
    b, x = hinge.flap, hinge.lag
    k, c = lin.stiffness, lin.damping
    np.testing.assert_allclose(
        [k[b, b], k[b, x], k[x, x]], [hinge.K_bb, hinge.K_bx, hinge.K_xx], atol=1e-6
    )
    np.testing.assert_allclose([c[b, b], c[x, x]], [hinge.C_b, hinge.C_x], atol=1e-6)
