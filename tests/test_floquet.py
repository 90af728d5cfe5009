"""The generic Floquet routine on the Mathieu equation x'' + (a - 2 q cos 2t) x = 0 (period pi).

Reference: the characteristic values a_m(q), b_m(q) of scipy.special.mathieu_a / mathieu_b
(Abramowitz & Stegun, ch. 20; NIST DLMF 28.2). At a = a_m or b_m a solution is periodic with
period pi (m even) or 2 pi (m odd), so the monodromy over pi has the double multiplier
(-1)^m and trace 2 (-1)^m. Between a_m and b_(m+1) the equation is stable (|trace| < 2), between
b_m and a_m unstable (|trace| > 2) for q > 0 (the Ince-Strutt chart, DLMF 28.17).
"""

import math

import numpy as np
import pytest
from scipy.special import mathieu_a, mathieu_b

from rotorbody.numerics.floquet import characteristic_exponents, monodromy


def mathieu(a, q):
    def matrix(t):
        t = np.asarray(t, dtype=float)
        out = np.zeros((*t.shape, 2, 2))
        out[..., 0, 1] = 1.0
        out[..., 1, 0] = -(a - 2.0 * q * np.cos(2.0 * t))
        return out

    return matrix


@pytest.mark.parametrize("q", [0.5, 1.0, 2.5, 5.0])
@pytest.mark.parametrize("m", [0, 1, 2, 3])
def test_trace_at_characteristic_values(m, q):
    values = [mathieu_a(m, q)] + ([mathieu_b(m, q)] if m >= 1 else [])
    for a in values:
        phi = monodromy(mathieu(a, q), math.pi, rtol=1e-10)
        assert np.trace(phi) == pytest.approx(2.0 * (-1) ** m, abs=1e-8)
        assert np.linalg.det(phi) == pytest.approx(1.0, abs=1e-10)  # Liouville: tr A = 0


@pytest.mark.parametrize("q", [0.5, 1.0, 3.0])
def test_ince_strutt_regions(q):
    def trace(a):
        return np.trace(monodromy(mathieu(a, q), math.pi))

    a0, b1, a1, b2, a2 = (
        mathieu_a(0, q),
        mathieu_b(1, q),
        mathieu_a(1, q),
        mathieu_b(2, q),
        mathieu_a(2, q),
    )
    assert abs(trace(a0 - 0.2)) > 2  # below a_0: unstable
    assert abs(trace(0.5 * (a0 + b1))) < 2  # a_0 < a < b_1: stable
    assert abs(trace(0.5 * (b1 + a1))) > 2  # b_1 < a < a_1: unstable
    assert abs(trace(0.5 * (a1 + b2))) < 2  # a_1 < a < b_2: stable
    assert abs(trace(0.5 * (b2 + a2))) > 2  # b_2 < a < a_2: unstable
    exponents = characteristic_exponents(monodromy(mathieu(0.5 * (b1 + a1), q), math.pi), math.pi)
    assert exponents.real.max() > 0


def test_sixth_order_convergence_and_scalar_callable():
    a, q = 2.3, 1.1
    exact = monodromy(mathieu(a, q), math.pi, rtol=1e-12)  # converged to 1e-12

    def scalar_only(t):  # a callable that takes one time: evaluated point by point
        return mathieu(a, q)(float(t))

    errors = [np.abs(monodromy(scalar_only, math.pi, steps=n) - exact).max() for n in (8, 16)]
    assert errors[0] / errors[1] == pytest.approx(64.0, rel=0.25)  # O(h^6)


def test_time_invariant_system_equals_matrix_exponential():
    from scipy.linalg import expm

    rng = np.random.default_rng(3)
    a = rng.standard_normal((16, 16)) * 0.3
    np.testing.assert_allclose(monodromy(lambda t: a, 2.0, steps=3), expm(2.0 * a), rtol=1e-10)
    exps = characteristic_exponents(expm(2.0 * a), 2.0)
    eig = np.linalg.eigvals(a)
    assert np.allclose(np.sort(exps.real), np.sort(eig.real), atol=1e-10)


@pytest.mark.parametrize("bad", [{"period": 0.0}, {"period": math.nan}, {"steps": 0}])
def test_bad_input(bad):
    kwargs = {"period": math.pi, **bad}
    with pytest.raises(ValueError, match=next(iter(bad))):
        monodromy(mathieu(1.0, 1.0), **kwargs)


@pytest.mark.parametrize("scale", [1e-3, 0.05, 0.3, 1.0, 3.0, 40.0])
def test_batched_exponential_equals_scipy(scale):
    # Reference: scipy.linalg.expm (Al-Mohy & Higham 2009), matrix by matrix. The scales put
    # the stack's 1-norm in each Pade-degree range of Higham (2005): 3, 5, 7, 9, 13, and 13
    # with squarings.
    from scipy.linalg import expm

    from rotorbody.numerics.floquet import expm_batch

    rng = np.random.default_rng(7)
    stack = rng.standard_normal((5, 12, 12)) * scale / 12
    ours = expm_batch(stack)
    for x, y in zip(stack, ours, strict=True):
        reference = expm(x)
        assert np.abs(y - reference).max() <= 1e-12 * max(1.0, np.abs(reference).max())


def _periodic_16(t):
    """A smooth random 16-state periodic system (seeded), A(t) = A0 + A1 cos t + B1 sin t +
    A2 cos 2t, batched over an array of times."""
    a0, a1, b1, a2 = np.random.default_rng(11).standard_normal((4, 16, 16)) * 0.25
    t = np.asarray(t, dtype=float)[..., None, None]
    return a0 + a1 * np.cos(t) + b1 * np.sin(t) + a2 * np.cos(2 * t)


def _reference_multipliers(a, period, n):
    """Multipliers by scipy's DOP853 (rtol 1e-13) on all n columns of the identity: an
    independent integrator."""
    from scipy.integrate import solve_ivp

    def rhs(t, y):
        return (a(t) @ y.reshape(n, n)).ravel()

    sol = solve_ivp(rhs, (0.0, period), np.eye(n).ravel(), method="DOP853", rtol=1e-13, atol=1e-15)
    return np.linalg.eigvals(sol.y[:, -1].reshape(n, n))


@pytest.mark.parametrize(
    "system, period, n",
    [(mathieu(2.3, 1.1), math.pi, 2), (_periodic_16, 2 * math.pi, 16)],
    ids=["mathieu", "random-16"],
)
@pytest.mark.parametrize("rtol", [1e-6, 1e-8, 1e-10])
def test_monodromy_meets_its_rtol(system, period, n, rtol):
    # the multipliers to rtol relative to max(1, |lambda|), against an independent integrator;
    # a looser rtol takes no more steps
    from rotorbody.numerics.floquet import step_sequence

    reference = _reference_multipliers(system, period, n)
    got = np.linalg.eigvals(monodromy(system, period, rtol=rtol))
    error = np.abs(got[:, None] - reference[None, :]) / np.maximum(1.0, np.abs(reference))
    assert error.min(axis=1).max() <= rtol
    finer = len(step_sequence(system, period, rtol=rtol / 100))
    assert len(step_sequence(system, period, rtol=rtol)) <= finer


def test_monodromy_refuses_a_bad_rtol():
    with pytest.raises(ValueError, match="rtol"):
        monodromy(mathieu(1.0, 1.0), math.pi, rtol=0.0)


def _piecewise(matrices, switches):
    """A(t) constant between the switch times: matrices[k] on [switches[k-1], switches[k])."""

    def a(t):
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return np.asarray(matrices)[np.searchsorted(switches, t, "right")]

    return a


def test_jumps_inside_a_step_give_the_product_of_exponentials_and_saltations():
    # A piecewise constant with state jumps S at its switches: the exact transition matrix is
    # expm(A3 (T - t2)) S2 expm(A2 (t2 - t1)) S1 expm(A1 t1). Both switches in one step of 4,
    # 16 and 37, the jumps given out of order, and by the step doubling: measured 1.6e-14
    # relative (round-off of the Pade exponentials)
    from scipy.linalg import expm

    rng = np.random.default_rng(3)
    a1, a2, a3 = (0.5 * rng.normal(size=(4, 4)) for _ in range(3))
    s1, s2 = (np.eye(4) + 0.3 * rng.normal(size=(4, 4)) for _ in range(2))
    period, t1, t2 = 2.0 * math.pi, 1.0, 1.1
    a = _piecewise([a1, a2, a3], [t1, t2])
    exact = expm(a3 * (period - t2)) @ s2 @ expm(a2 * (t2 - t1)) @ s1 @ expm(a1 * t1)
    scale = np.abs(exact).max()
    for steps in (4, 16, 37, None):
        product = monodromy(a, period, steps, jumps=[(t2, s2), (t1, s1)])
        assert np.abs(product - exact).max() < 1e-13 * scale, steps
    without = monodromy(a, period, 16)  # the jumps matter
    assert np.abs(without - exact).max() > 0.1 * scale


def test_jumps_on_the_steps_edges_and_the_period_s_ends():
    from scipy.linalg import expm

    rng = np.random.default_rng(5)
    a1 = 0.4 * rng.normal(size=(3, 3))
    s1, s2 = (np.eye(3) + 0.2 * rng.normal(size=(3, 3)) for _ in range(2))
    period = 2.0 * math.pi
    edge = 3 * period / 8  # the start of the fourth of 8 steps
    a = _piecewise([a1], [])
    product = monodromy(a, period, 8, jumps=[(0.0, s1), (edge, s2), (period, s1)])
    exact = s1 @ expm(a1 * (period - edge)) @ s2 @ expm(a1 * edge) @ s1
    assert np.abs(product - exact).max() < 1e-13 * np.abs(exact).max()
    with pytest.raises(ValueError, match="jump time"):
        monodromy(a, period, 8, jumps=[(period + 0.1, s1)])
