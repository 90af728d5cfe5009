"""Trims of stiff blade models by the exponential step (rotorbody.numerics.exponential,
rotorbody.trim.propulsive).

The elastic models' higher bending modes would hold RK4 to 64-146 steps per rev; their trims
march 24 steps by ETDRK4 about the blades' linear part. References: a trim by classical RK4 at
its stable steps (an independent integrator, converged where the flow is smooth), the same
trim over the whole revolution (the cyclic symmetry), and each point's one-point trim (the
batch).
"""

from __future__ import annotations

import numpy as np
import pytest

from rotorbody.model.params import RotorBodyParameters
from rotorbody.trim import newton
from rotorbody.trim.batched import propulsive_trims
from rotorbody.trim.propulsive import propulsive_trim

# No section in reverse flow: the innermost Gauss point is at r = 0.118 > mu = 0.08, so the
# right-hand side is smooth and the marching converges at fourth order (with reverse flow the
# in-plane force jumps where U_T changes sign, and every fixed-step march is first order)
SMOOTH = RotorBodyParameters(
    advance_ratio=0.08,
    hinge_offset=0.1,
    flap_frequency=1.1,
    lag_frequency=0.6,
    blade_model="elastic-hinged",
)


def _angles(trim) -> np.ndarray:
    return np.array([*trim.controls.to_dict().values(), *trim.attitude])


@pytest.fixture(scope="module")
def exponential():
    return propulsive_trim(SMOOTH)


def test_a_stiff_blade_is_trimmed_by_the_exponential_step_with_24_steps(exponential):
    settings = exponential.settings
    assert (settings.integrator, settings.steps_per_rev) == ("exponential", 24)
    assert settings.to_dict()["integrator"] == "exponential"
    rigid = propulsive_trim(SMOOTH.replace(blade_model="rigid"))
    assert rigid.settings.integrator == "rk4"  # the rigid blade is not stiff: unchanged


def test_the_exponential_trim_equals_a_converged_rk4_trim_to_1e_6_rad(exponential):
    # RK4 needs 68 steps per rev for this model's stability; at 68 it is within 1.6e-7 rad of
    # RK4 at 136 (measured), so it is the converged fine-step trim to this test's tolerance.
    fine = propulsive_trim(SMOOTH, steps=68, integrator="rk4")
    assert fine.settings.integrator == "rk4"
    gap = np.abs(_angles(exponential) - _angles(fine)).max()
    assert gap < 1e-6, gap  # 3.4e-7 measured against RK4 at 136 steps


def test_the_exponential_trim_keeps_the_cyclic_symmetry(exponential):
    # L is averaged over the blades' shifts, so the split equations keep the symmetry: the
    # 1/Nb-rev shooting gives the whole revolution's trim
    full = propulsive_trim(SMOOTH, symmetry=False)
    np.testing.assert_allclose(exponential.q, full.q, rtol=0, atol=1e-10)
    np.testing.assert_allclose(_angles(exponential), _angles(full), rtol=0, atol=1e-10)


def test_rk4_below_its_stable_steps_names_the_exponential_step():
    with pytest.raises(ValueError, match=r"steps=24 .* valid >= \d+ .*integrator='exponential'"):
        propulsive_trim(SMOOTH, steps=24, integrator="rk4")
    with pytest.raises(ValueError, match=r"integrator='implicit' is invalid: valid are"):
        propulsive_trim(SMOOTH, integrator="implicit")


def test_batched_exponential_trims_equal_the_one_point_trims(monkeypatch):
    # each point keeps its own linear part in the stacked step. The batch runs single
    # shooting in lockstep, so it is compared with the one-point single shooting (the default
    # one-point trim, multiple shooting, solves the same equations to the Newton tolerance:
    # here 1.1e-10 rad apart in the body pitch, the stiff model's Jacobian less well
    # conditioned). The batch's Newton takes no chord steps, so neither does the one-point
    # trim here (with them it goes on below 1e-14 and ends 1.1e-10 rad away, measured)
    monkeypatch.setattr(newton, "_chord_converges", lambda history, tol: False)
    points = [SMOOTH, SMOOTH.replace(lag_damping=0.03, advance_ratio=0.06)]
    batch = propulsive_trims(points)
    single = propulsive_trim(points[0], shooting="single")
    np.testing.assert_allclose(_angles(batch[0]), _angles(single), rtol=0, atol=1e-10)
    alone = propulsive_trim(points[1], shooting="single")
    np.testing.assert_allclose(_angles(batch[1]), _angles(alone), rtol=0, atol=1e-10)
    np.testing.assert_allclose(batch[1].q, alone.q, rtol=0, atol=1e-10)


def test_the_rigid_blade_exponential_trim_equals_a_fine_step_trim_to_1e_6_rad():
    # Without reverse flow the rigid blade's 24-step exponential trim is within 5.4e-8 rad of
    # RK4 at 192 steps (measured); the default RK4 at 24 steps is 1.4e-6 away (and 4.3e-7 at
    # 32), so a caller who needs 1e-6 asks for integrator="exponential".
    rigid = SMOOTH.replace(blade_model="rigid")
    fine = propulsive_trim(rigid, steps=192, integrator="rk4")
    fast = propulsive_trim(rigid, integrator="exponential")
    assert fast.settings.steps_per_rev == 24
    assert np.abs(_angles(fast) - _angles(fine)).max() < 1e-6
