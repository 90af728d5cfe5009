"""Structural flap-lag coupling through the blade pitch at the root (``flap_lag_coupling`` R_e).

References:
- Ormiston & Hodges, "Linear flap-lag dynamics of hingeless helicopter rotor blades in
  hover", NASA TN D-6753 / J. AHS 17(2), 1972: the root springs are the hub's in series with
  the blade's, the blade's turned by the pitch theta; R_e = 1 puts all the flexibility
  outboard of the pitch bearing, K = Q^T diag(K_beta, K_xi) Q. For the rigid blade with e = 0
  the rotating frequencies then solve the 2 x 2 characteristic equation
  ``nu^4 - (1 + K_beta + K_xi) nu^2 + (1 + K_beta) K_xi + (K_beta - K_xi) sin^2 theta = 0``
  (expanding det(K + diag(1, 0) - nu^2 I) with the rotated springs): the pitch moves the
  frequencies apart or together but keeps their sum of squares. The same holds for any blade
  whose flap and lag shapes share a mass matrix (the elastic blades): the pitch turns the
  bending stiffness, not its trace.
- Blade equilibrium by force summation (the moment at the hinge of the inertial, aerodynamic
  and element forces outboard, :func:`rotorbody.loads.bending_moments`) equals the spring
  moment of the springs at the blade's instantaneous control pitch.
- Two solutions of the same hover equations: MBC eigenvalues and a Floquet analysis, which
  evaluates the structure at the pitch of every instant.
"""

import math

import numpy as np
import pytest

from rotorbody.aero.aeroelastic_system import AeroelasticSystem
from rotorbody.loads import bending_moments, root_loads
from rotorbody.model.params import ParameterError, RotorBodyParameters
from rotorbody.model.system import RotorBodySystem
from rotorbody.stability.aeroelastic_modes import hover_modes, trim_floquet_modes
from rotorbody.trim.propulsive import hover_trim, propulsive_trim

# a stiff in-plane-soft hingeless rotor, where K_beta - K_xi is large enough to matter
HINGELESS = dict(flap_frequency=1.15, lag_frequency=0.7, flap_lag_coupling=1.0)


def _squared_frequencies(params, model, pitch):
    lin = RotorBodySystem(params, "clamped", blade_model=model, collective_pitch=pitch).linearize()
    values = np.linalg.eigvals(np.linalg.solve(lin.mass, lin.stiffness)).real
    return np.sort(values)[:: params.n_blades]  # every blade's copy once


def test_rigid_blade_rotating_frequencies_follow_ormiston_hodges():
    p = RotorBodyParameters(lock_number=0.0, hinge_offset=0.0, **HINGELESS)
    k_b, k_x = p.flap_root_stiffness, p.lag_root_stiffness
    for theta in (0.2, 0.5):
        nu2 = _squared_frequencies(p, "rigid", theta)
        assert nu2.sum() == pytest.approx(1.0 + k_b + k_x, rel=1e-12)
        product = (1.0 + k_b) * k_x + (k_b - k_x) * math.sin(theta) ** 2
        assert nu2.prod() == pytest.approx(product, rel=1e-12)
        assert nu2[0] < 0.7**2 - 1e-3  # the lag frequency moved: the pitch reached the springs
    # without coupling the pitch leaves the blade alone
    uncoupled = p.replace(flap_lag_coupling=0.0)
    np.testing.assert_allclose(
        _squared_frequencies(uncoupled, "rigid", 0.5), [0.7**2, 1.15**2], rtol=1e-12
    )


@pytest.mark.parametrize("model", ["elastic", "elastic-hinged"])
def test_elastic_blades_pitch_turns_the_stiffness_not_its_trace(model):
    p = RotorBodyParameters(lock_number=0.0, **HINGELESS)
    flat = _squared_frequencies(p, model, 0.0)
    pitched = _squared_frequencies(p, model, 0.4)
    assert pitched.sum() == pytest.approx(flat.sum(), rel=1e-10)
    assert abs(pitched[0] / flat[0] - 1.0) > 0.01  # the fundamental lag mode moved


def test_hover_trim_is_an_equilibrium_of_the_springs_at_its_collective():
    p = RotorBodyParameters(lock_number=5.0, **HINGELESS)
    system = AeroelasticSystem(p, "clamped")
    trim = hover_trim(system)
    theta = float(trim.controls.collective)
    zero = np.zeros(system.n_dofs)
    loads = system.loads(
        0.0, trim.q[0], zero, trim.inflow_states[0], trim.controls, trim.uniform_inflow
    )

    def imbalance(pitch):
        frozen = RotorBodySystem(p, "clamped", collective_pitch=pitch)
        return np.abs(frozen.residual(0.0, trim.q[0], zero, zero) - loads.generalized).max()

    assert imbalance(theta) < 1e-10
    assert imbalance(0.0) > 1e-3  # at zero pitch the same state is far from equilibrium
    uncoupled = hover_trim(AeroelasticSystem(p.replace(flap_lag_coupling=0.0), "clamped"))
    assert abs(trim.q[0, 1] - uncoupled.q[0, 1]) > 1e-3  # the coupling moves the lag equilibrium


def test_forward_flight_root_moments_are_the_springs_at_the_control_pitch():
    # the trim marches the springs at theta_0 + theta_1c cos psi + theta_1s sin psi: the root
    # moments by force summation (independent of the springs) equal K(theta(psi)) q within 1 %
    # as for the uncoupled blade (tests/test_trim.py); with the collective alone they do not
    p = RotorBodyParameters(advance_ratio=0.2, **HINGELESS)
    trim = propulsive_trim(p, steps=24, ordering="exact", span_points=24)
    loads = root_loads(trim)
    flap, lag = (m[:, 0] for m in bending_moments(trim, np.array([0.0]), span_points=24))
    assert np.abs(flap - loads.flap_root_moment).max() < 0.01 * np.abs(flap).max()
    assert np.abs(lag - loads.lag_root_moment).max() < 0.01 * np.abs(lag).max()
    frozen = RotorBodySystem(p, "clamped", collective_pitch=trim.controls.collective)
    k = frozen.symbol_values(p, frozen.model, trim.controls.collective)
    beta, xi = loads.flap_angle[:, 0], loads.lag_angle[:, 0]
    lag_collective_only = k["K_bx"] * beta + k["K_xx"] * xi
    assert np.abs(lag - lag_collective_only).max() > 0.05 * np.abs(lag).max()


def test_hover_modes_by_mbc_and_floquet_agree_with_coupling():
    p = RotorBodyParameters(lock_number=5.0, interblade_stiffness=0.5, **HINGELESS)
    system = AeroelasticSystem(p, "ground")
    trim = hover_trim(system)
    mbc = hover_modes(system, trim)
    floquet = trim_floquet_modes(system, trim)
    uncoupled = hover_modes(AeroelasticSystem(p.replace(flap_lag_coupling=0.0), "ground"))
    for label in ("lag regressive", "lag collective", "body pitch"):
        assert floquet[label].eigenvalue == pytest.approx(mbc[label].eigenvalue, abs=1e-8)
    # the coupling reaches the modes: it moves the lag collective damping (measured: more
    # damped, by 3.7e-3 per rev here: -0.00657 uncoupled, -0.01032 with R_e = 1)
    print(
        f"lag collective {uncoupled['lag collective'].eigenvalue:.5f} uncoupled, "
        f"{mbc['lag collective'].eigenvalue:.5f} with R_e = 1"
    )
    assert abs(mbc["lag collective"].real - uncoupled["lag collective"].real) > 1e-3


def test_bad_pitch_input_is_refused():
    p = RotorBodyParameters(lock_number=0.0, **HINGELESS)
    with pytest.raises(ValueError, match="collective_pitch"):
        RotorBodySystem(p, "clamped", collective_pitch=2.0)
    with pytest.raises(ValueError, match="collective_pitch"):
        RotorBodySystem(p, "clamped", collective_pitch=math.nan)
    s = RotorBodySystem(p, "clamped")
    zero = np.zeros(s.n_dofs)
    with pytest.raises(ValueError, match="one value per blade"):
        s.residual(0.0, zero, zero, zero, pitch=np.zeros(p.n_blades + 1))
    with pytest.raises(ParameterError, match="pitch_lag_coupling"):
        AeroelasticSystem(p.replace(lock_number=5.0, pitch_lag_coupling=0.3), "clamped")
