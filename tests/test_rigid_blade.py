"""The rigid blade's structural flap-lag coupling (Ormiston & Hodges, NASA TN D-6753, 1972).

Reference: the definition of the coupled root spring system: hub springs (flexibility fraction
1 - R) in series with blade springs rotated by the pitch theta (fraction R), compliance
``C = (1 - R) D + R Q^T D Q`` with ``D = diag(1/K_beta, 1/K_xi)``; the stiffness is C^-1.
"""

import numpy as np
import pytest

from rotorbody.model.blades.rigid_flap_lag import root_stiffness_matrix


def _by_definition(k_flap, k_lag, coupling, pitch):
    d = np.diag([1 / k_flap, 1 / k_lag])
    c, s = np.cos(pitch), np.sin(pitch)
    q = np.array([[c, -s], [s, c]])
    return np.linalg.inv((1 - coupling) * d + coupling * q.T @ d @ q)


@pytest.mark.parametrize("coupling", [0.0, 0.3, 0.7, 1.0])
@pytest.mark.parametrize("pitch", [0.0, 0.1, 0.35])
def test_root_stiffness_matrix_is_the_inverse_compliance(coupling, pitch):
    k_flap, k_lag = 0.1025, 0.1225 + 1.5  # a stiff-inplane and a soft-flap spring
    k_bb, k_bx, k_xx = root_stiffness_matrix(k_flap, k_lag, coupling, pitch)
    expected = _by_definition(k_flap, k_lag, coupling, pitch)
    np.testing.assert_allclose([[k_bb, k_bx], [k_bx, k_xx]], expected, rtol=1e-12)


def test_articulated_hinge_limits():
    # without coupling a zero spring stays a free hinge in its own axis
    assert root_stiffness_matrix(0.0, 0.04, 0.0, 0.3) == (0.0, 0.0, 0.04)
    # with coupling, free flap hinges inboard and (rotated) outboard of the pitch bearing leave
    # no stiffness at all: the limit K_beta -> 0 of the definition
    limit = _by_definition(1e-12, 0.04, 0.5, 0.3)
    np.testing.assert_allclose(root_stiffness_matrix(0.0, 0.04, 0.5, 0.3), [0.0, 0.0, 0.0])
    np.testing.assert_allclose(limit, np.zeros((2, 2)), atol=1e-10)
    # both springs zero with partial coupling is undefined: refused, naming the parameter
    with pytest.raises(ValueError, match="flap_lag_coupling"):
        root_stiffness_matrix(0.0, 0.0, 0.5, 0.3)
