"""The contract every registered blade model must pass (STYLE.md, after scikit-fem's element tests).

For each model in the registry, on the isolated rotor (body clamped) and in ground contact:
positive-definite symmetric mass matrix, the zero state an equilibrium, the isolated-blade
rotating flap and lag frequencies equal to ``flap_frequency`` and ``lag_frequency`` (their
definition, CONVENTIONS.md), and the Omega -> 0 limit: centrifugal stiffening vanishes as
Omega_R^2, so the rotating frequencies squared are linear in Omega_R^2 with the nonrotating
frequency as intercept (Southwell form nu^2 = nu_NR^2 + K Omega_R^2; exact for a rigid blade).
"""

import numpy as np
import pytest

from analytic.blades import get_blade_model, registered_models
from analytic.params import RotorBodyParameters
from analytic.system import RotorBodySystem

BASE = RotorBodyParameters(lock_number=0.0, hinge_offset=0.05, interblade_stiffness=0.6)


def _rotating_frequencies_squared(params, model):
    """Rotating-frame frequencies squared, flap ones first then lag, each family sorted."""
    lin = RotorBodySystem(params, "clamped", blade_model=model).linearize()
    values, vectors = np.linalg.eig(np.linalg.solve(lin.mass, lin.stiffness))
    kinds = np.array(get_blade_model(model).dof_kinds * params.n_blades)
    dominant = kinds[np.argmax(np.abs(vectors), axis=0)]
    return np.concatenate([np.sort(values.real[dominant == k]) for k in ("flap", "lag")])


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
def test_isolated_rotating_frequencies(model):
    p = BASE.replace(interblade_stiffness=0.0)
    nu2 = _rotating_frequencies_squared(p, model)
    blade = get_blade_model(model)
    nb = p.n_blades
    flap = [p.flap_frequency**2] * nb * blade.dof_kinds.count("flap")
    lag = [p.lag_frequency**2] * nb * blade.dof_kinds.count("lag")
    np.testing.assert_allclose(nu2, flap + lag, rtol=1e-9)


@pytest.mark.parametrize("model", registered_models())
def test_centrifugal_stiffening_vanishes_with_rotor_speed(model):
    p = BASE.replace(interblade_stiffness=0.0)
    speeds = np.array([1e-3, 0.5, 1.0])
    nu2 = np.array([_rotating_frequencies_squared(p.replace(rotor_speed=s), model) for s in speeds])
    slope = (nu2[2] - nu2[1]) / (speeds[2] ** 2 - speeds[1] ** 2)
    predicted_low = nu2[1] - slope * (speeds[1] ** 2 - speeds[0] ** 2)
    np.testing.assert_allclose(nu2[0], predicted_low, rtol=1e-8, atol=1e-10)
    # and for the paper's blade the intercepts are the root springs of CONVENTIONS.md
    if model == "rigid":
        expected = [p.flap_root_stiffness] * 3 + [p.lag_root_stiffness] * 3
        np.testing.assert_allclose(nu2[0], expected, atol=1e-5)
