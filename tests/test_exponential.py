"""The exponential (ETDRK4) step of rotorbody.numerics.exponential, against closed forms."""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from rotorbody.numerics.exponential import ExponentialStep, phi_functions


def _march(step: ExponentialStep, rhs, x0, steps: int):
    x = np.array(x0, dtype=float)
    for k in range(steps):
        x = step(rhs, k * step.step, x)
    return x


def test_phi_functions_are_the_closed_forms_under_a_similarity():
    # phi_k(V D V^-1) = V phi_k(D) V^-1, phi_1(z) = (e^z - 1)/z, phi_2 = (e^z - 1 - z)/z^2,
    # phi_3 = (e^z - 1 - z - z^2/2)/z^3 on the eigenvalues (their definitions)
    rng = np.random.default_rng(3)
    d = np.array([-3.0, -0.7, 0.4, 1.9])
    v = rng.standard_normal((4, 4)) + 4 * np.eye(4)
    z = v @ np.diag(d) @ np.linalg.inv(v)
    closed = [
        np.exp(d),
        (np.exp(d) - 1) / d,
        (np.exp(d) - 1 - d) / d**2,
        (np.exp(d) - 1 - d - d**2 / 2) / d**3,
    ]
    for found, scalar in zip(phi_functions(z), closed, strict=True):
        np.testing.assert_allclose(found, v @ np.diag(scalar) @ np.linalg.inv(v), atol=1e-12)
    # a singular z (a zero row, as the inflow rows of the trim's L): phi_k(0) = 1/k!
    zero = phi_functions(np.zeros((2, 2)))
    for k, block in enumerate(zero):
        np.testing.assert_allclose(block, np.eye(2) / math.factorial(k), atol=1e-15)


# x'' + c x' + w^2 x = cos t with w = 50: the linear part L holds the stiff spring, the rest
# (damping and forcing) is marched; exact by the exponential of the augmented constant system
# (x, x', cos t, sin t)
W, C = 50.0, 0.1
SPRING = np.array([[0.0, 1.0], [-(W**2), 0.0]])
AUGMENTED = np.array([[0, 1, 0, 0], [-(W**2), -C, 1, 0], [0, 0, 0, -1], [0, 0, 1, 0]], dtype=float)


def _oscillator(t, x):
    return np.stack([x[..., 1], -(W**2) * x[..., 0] - C * x[..., 1] + np.cos(t)], axis=-1)


def test_the_periodic_response_of_a_stiff_oscillator_with_24_steps_per_period():
    # h w = 13 rad, five times RK4's stability limit (2.8): the step follows the forcing, not
    # the stiff frequency. Start on the periodic orbit x = Re(e^{it} / (w^2 - 1 + i c)).
    period = 2 * math.pi
    amplitude = 1 / (W**2 - 1 + 1j * C)
    start = np.array([amplitude.real, (1j * amplitude).real, 1.0, 0.0])
    exact = (expm(AUGMENTED * period) @ start)[:2]
    found = _march(ExponentialStep(SPRING, period / 24), _oscillator, start[:2], 24)
    assert np.abs(found - exact).max() < 1e-6 * np.abs(exact).max()
    # classical RK4 with the same step is unstable (its amplification at h w = 13 is huge)
    x, h = start[:2].copy(), period / 24
    with np.errstate(all="ignore"):
        for k in range(24):
            t = k * h
            k1 = _oscillator(t, x)
            k2 = _oscillator(t + h / 2, x + h / 2 * k1)
            k3 = _oscillator(t + h / 2, x + h / 2 * k2)
            k4 = _oscillator(t + h, x + h * k3)
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    assert not np.abs(x - exact).max() < 1.0


def test_fourth_order_with_a_nonlinear_remainder():
    # x' = L x + N(x) with a mildly nonlinear N (a Duffing term and forcing): the error falls
    # by about 2^4 per halving of the step, against scipy's DOP853 at rtol 1e-13
    lin = np.array([[0.0, 1.0], [-4.0, -0.2]])

    def rhs(t, x):
        return np.stack(
            [x[..., 1], -4.0 * x[..., 0] - 0.2 * x[..., 1] - x[..., 0] ** 3 + np.sin(t)],
            axis=-1,
        )

    x0, span = np.array([0.5, 0.0]), 2 * math.pi
    reference = solve_ivp(rhs, (0, span), x0, method="DOP853", rtol=1e-13, atol=1e-14).y[:, -1]
    errors = [
        np.abs(_march(ExponentialStep(lin, span / n), rhs, x0, n) - reference).max()
        for n in (24, 48, 96)
    ]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders > 3.5), orders
    assert errors[-1] < 1e-7


def test_a_stacked_step_is_each_points_step():
    # one L per point of a batch (the batched trims): the stacked step equals each point's
    lins = [np.array([[0.0, 1.0], [-(w**2), -0.1]]) for w in (3.0, 7.0)]
    steps = [ExponentialStep(lin, 0.3) for lin in lins]
    stacked = ExponentialStep.stack(steps)
    x = np.array([[[0.2, -0.1], [0.0, 1.0]], [[0.4, 0.3], [1.0, 0.0]]])  # (points, 2, n)
    rhs = lambda t, y: np.stack([y[..., 1], np.cos(t) + 0 * y[..., 0]], axis=-1)  # noqa: E731
    together = stacked(rhs, 0.1, x)
    for k, step in enumerate(steps):
        np.testing.assert_allclose(together[k], step(rhs, 0.1, x[k]), atol=1e-15)
