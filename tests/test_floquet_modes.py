"""Floquet modes of the rotor-body system: agreement with MBC, anisotropy, Nb = 2.

References:
- For an isotropic rotor (Nb >= 3) the multiblade equations are time-invariant, so the Floquet
  exponents of the rotating-coordinate system equal the MBC eigenvalues modulo Omega_R, and
  after the frequency identification exactly (Peters & Hohenemser, JAHS 16(2), 1971; Johnson,
  *Helicopter Theory*, 1980, sec. 8.4). The MBC route is independent: one eigenvalue problem.
- A clamped rotor without interblade elements is Nb uncoupled blades; blade k's lag motion is
  ``xi'' + C_k xi' + nu_k^2 xi = 0`` in the rotating frame, so each of its exponents has real
  part -C_k / 2 (closed form), with C_k from blade k's own frequency (docs/conventions.md,
  Per-blade and per-element overrides).
- An independent monodromy: scipy's solve_ivp (DOP853, rtol 1e-12) on the same A(tau).
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from rotorbody.analysis import in_vacuo_modes, modes_of
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.system import RotorBodySystem
from rotorbody.stability.floquet_modes import floquet_modes
from rotorbody.stability.modes import PeriodicSystemError, mbc_modes

RICH = RotorBodyParameters(
    lock_number=0.0,
    interblade_stiffness=0.5,
    interblade_damping=0.02,
    interblade_mass=0.05,
    lag_damping=0.01,
    flap_damping=0.005,
    pitch_damping=0.02,
    roll_damping=0.01,
    hinge_offset=0.05,
    rotor_speed=0.9,
)


@pytest.mark.parametrize("condition", ["ground", "clamped"])
@pytest.mark.parametrize("n_blades", [3, 4, 5, 6])
def test_isotropic_floquet_equals_mbc(n_blades, condition):
    system = RotorBodySystem(RICH.replace(n_blades=n_blades), condition)
    mbc, floquet = mbc_modes(system), floquet_modes(system)
    assert floquet.method == "floquet" and mbc.method == "mbc"
    assert floquet.labels == mbc.labels
    for a, b in zip(mbc.modes, floquet.modes, strict=True):
        assert b.real == pytest.approx(a.real, abs=1e-8), a.label
        assert b.frequency == pytest.approx(a.frequency, abs=1e-8), a.label


def _reference_multipliers(system):
    period = 2.0 * math.pi / system.params.rotor_speed
    n = 2 * system.n_dofs

    def rhs(t, y):
        return (system.state_matrix(t) @ y.reshape(n, n)).ravel()

    sol = solve_ivp(rhs, (0, period), np.eye(n).ravel(), method="DOP853", rtol=1e-12, atol=1e-12)
    return np.linalg.eigvals(sol.y[:, -1].reshape(n, n))


def _match(exponents, reference, period):
    """Largest distance between exponent sets, modulo the frequency ambiguity."""
    expected = np.log(reference.astype(complex)) / period
    worst = 0.0
    for s in exponents:
        d = np.abs(np.exp((s - expected) * period) - 1.0)  # 0 when equal modulo 2 pi i / T
        worst = max(worst, d.min())
    return worst


@pytest.mark.parametrize(
    "overrides, condition",
    [
        (["blade[2].lag_damping=0"], "ground"),
        (["blade[1].lag_frequency=0.45", "element[3].interblade_stiffness=0"], "ground"),
        (["n_blades=2"], "ground"),
    ],
)
def test_floquet_exponents_match_an_independent_monodromy(overrides, condition):
    system = RotorBodySystem(RICH.with_overrides(overrides), condition)
    modes = floquet_modes(system)
    period = 2.0 * math.pi / system.params.rotor_speed
    exponents = [m.eigenvalue for m in modes.modes] + [
        m.eigenvalue.conjugate() for m in modes.modes
    ]
    assert _match(exponents, _reference_multipliers(system), period) < 1e-8


def test_anisotropic_clamped_blades_have_their_own_damping():
    p = RotorBodyParameters(lock_number=0.0, lag_damping=0.05).with_overrides(
        ["blade[1].lag_damping=0", "blade[3].lag_frequency=0.5", "blade[3].lag_damping=0.1"]
    )
    modes = in_vacuo_modes(p, "clamped")
    assert modes.method == "floquet"  # auto: the multiblade system is periodic
    lag_reals = sorted(round(m.real, 10) for m in modes.modes if m.label.startswith("lag"))
    expected = sorted(-p.blade(k).lag_root_damping / 2 for k in (1, 2, 3))
    np.testing.assert_allclose(lag_reals, expected, atol=1e-9)
    assert expected[0] < expected[1] < expected[2] == 0.0  # the three blades do differ


def test_override_equal_to_default_changes_nothing():
    base = RICH.replace(n_blades=4)
    same = base.with_overrides([f"blade[2].lag_damping={base.lag_damping}"])
    assert same.is_isotropic
    a, b = in_vacuo_modes(base, "ground"), in_vacuo_modes(same, "ground")
    assert a.method == b.method == "mbc"
    assert [m.eigenvalue for m in a.modes] == [m.eigenvalue for m in b.modes]


def test_methods_and_refusals():
    system = RotorBodySystem(RICH.with_overrides(["blade[1].lag_damping=0"]), "ground")
    with pytest.raises(PeriodicSystemError, match="floquet"):
        modes_of(system, "mbc")
    assert modes_of(system, "auto").method == "floquet"
    with pytest.raises(ValueError, match="method"):
        modes_of(system, "hill")
