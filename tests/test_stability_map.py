"""The batched MBC stability map equals the point-by-point labelled analysis.

Reference: :func:`rotorbody.analysis.in_vacuo_modes` at the same points, an independent route
(complex-step linearisation of the full residual per point, one eigenproblem per point) to the
same time-invariant multiblade eigenvalues (Johnson, *Helicopter Theory*, 1980, sec. 8.4).
"""

import numpy as np
import pytest

from rotorbody.analysis import in_vacuo_modes
from rotorbody.model.params import RotorBodyParameters
from rotorbody.stability.modes import PeriodicSystemError
from rotorbody.stability.stability_map import stability_map

BASE = RotorBodyParameters(lock_number=0.0, lag_damping=0.01, pitch_damping=0.02, hinge_offset=0.04)


@pytest.mark.parametrize("condition", ["ground", "clamped", "hub"])
def test_map_equals_point_by_point_modes(condition):
    x = np.linspace(0.0, 1.0, 7)
    y = np.linspace(0.3, 0.8, 5)
    result = stability_map(BASE, "interblade_stiffness", x, "lag_frequency", y, condition)
    assert result.max_real.shape == (5, 7)
    for i, j in ((0, 0), (2, 3), (4, 6), (1, 5)):
        p = BASE.replace(interblade_stiffness=float(x[j]), lag_frequency=float(y[i]))
        expected = in_vacuo_modes(p, condition, method="mbc").max_real
        assert result.max_real[i, j] == pytest.approx(expected, abs=1e-10)


def test_map_shows_the_baseline_ground_resonance_threshold():
    # tests/test_modes.py: the undamped baseline is unstable at omega_h = 0 and stable above
    # omega_h ~ 0.19 (in vacuo).
    base = RotorBodyParameters(lock_number=0.0)
    result = stability_map(base, "interblade_stiffness", [0.0, 0.1, 0.3, 0.6], "rotor_speed", [1.0])
    assert list(result.unstable[0]) == [True, True, False, False]


def test_map_refuses_periodic_systems():
    with pytest.raises(PeriodicSystemError, match="n_blades"):
        stability_map(
            BASE.replace(n_blades=2), "interblade_stiffness", [0.1], "lag_frequency", [0.4]
        )
    anisotropic = BASE.with_overrides(["blade[1].lag_damping=0"])
    with pytest.raises(ValueError, match="isotropic"):
        stability_map(anisotropic, "interblade_stiffness", [0.1], "lag_frequency", [0.4])
