"""Route (b): Floquet analysis of the multibody model from its Jacobians over one revolution.

Where the multiblade equations stay periodic (anisotropic rotors: a damper missing, one blade
or element different), the tree's linearisation about the steady rotating state
(:func:`rotorbody.multibody.tree.linearize`) gives x' = A(psi) x for x = (q, q') in the shared
rotating coordinates. The Floquet transition matrix over one revolution is integrated here with the
classical fourth-order Runge-Kutta rule on A sampled at the steps and half steps (each sample
one Exudyn linearisation), written apart from :mod:`rotorbody.numerics.floquet` (the multibody model
shares only the parameters); its eigenvalues are the characteristic multipliers and
log(multiplier) / T the exponents, per rev, their imaginary parts defined modulo Omega_R.
"""

from __future__ import annotations

import math

import numpy as np

from rotorbody.model.params import RotorBodyParameters
from rotorbody.multibody.scales import DEFAULT_SCALES, Scales
from rotorbody.multibody.tree import linearize


def state_matrix(
    params: RotorBodyParameters, condition: str, azimuth: float, scales: Scales = DEFAULT_SCALES
) -> np.ndarray:
    """A(psi) of x' = A x, x = (q, q'), nondimensional time (per 1/Omega)."""
    lin = linearize(params, condition, azimuth, scales)
    n = lin.mass.shape[0]
    minv = np.linalg.inv(lin.mass)
    return np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ lin.stiffness, -minv @ lin.damping]])


def monodromy(
    params: RotorBodyParameters,
    condition: str = "ground",
    steps: int = 64,
    scales: Scales = DEFAULT_SCALES,
    state_matrix_at=None,
    jumps=None,
) -> np.ndarray:
    """The transition matrix over one revolution, RK4 with ``steps`` steps (A at 2 steps + 1
    azimuths). ``state_matrix_at(azimuth)``: A at a hub azimuth; default the tree in vacuo
    (:func:`state_matrix`), or with aerodynamics about a trimmed revolution
    (:class:`rotorbody.multibody.flight.TrajectoryLinearization`). ``jumps``: the
    reverse-flow crossings of that revolution with their saltation matrices
    (:func:`rotorbody.multibody.saltation.reverse_flow_jumps`); the steps are then split at
    the crossings, each piece's A taken with its segment's sides held,
    ``state_matrix_at(azimuth, sign)``, and each crossing's matrix put between the pieces."""
    if int(steps) != steps or steps < 4:
        raise ValueError(f"steps={steps!r} is invalid: valid range is an integer >= 4")
    omega = params.rotor_speed
    period = 2.0 * math.pi / omega
    h = period / steps
    if state_matrix_at is None:
        state_matrix_at = lambda psi: state_matrix(params, condition, psi, scales)  # noqa: E731
    if jumps is not None:
        return _split_monodromy(omega, period, steps, state_matrix_at, jumps)
    samples = [state_matrix_at(omega * (j * h / 2.0)) for j in range(2 * steps + 1)]
    phi = np.eye(samples[0].shape[0])
    for k in range(steps):
        a0, a_half, a1 = samples[2 * k], samples[2 * k + 1], samples[2 * k + 2]
        k1 = a0 @ phi
        k2 = a_half @ (phi + 0.5 * h * k1)
        k3 = a_half @ (phi + 0.5 * h * k2)
        k4 = a1 @ (phi + h * k3)
        phi = phi + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return phi


def _rk4(a0, a_half, a1, phi, h):
    """One classical Runge-Kutta step of Phi' = A Phi, A at the step's start, middle, end."""
    k1 = a0 @ phi
    k2 = a_half @ (phi + 0.5 * h * k1)
    k3 = a_half @ (phi + 0.5 * h * k2)
    k4 = a1 @ (phi + h * k3)
    return phi + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def _split_monodromy(omega, period, steps, state_matrix_at, jumps) -> np.ndarray:
    """:func:`monodromy` with the steps split at the crossings ``jumps.times`` (tau): RK4 on
    each piece with A at its ends and middle, the sides ``jumps.modes[m]`` of its segment m
    held, and ``jumps.matrices[m]`` applied where crossing m is passed."""
    edges = np.union1d(period * np.arange(steps + 1) / steps, jumps.times)
    cache: dict = {}

    def a_at(t, segment):
        if (t, segment) not in cache:
            cache[t, segment] = state_matrix_at(omega * t, jumps.modes[segment])
        return cache[t, segment]

    phi, passed = np.eye(a_at(0.0, 0).shape[0]), 0
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        while passed < jumps.times.size and jumps.times[passed] <= a:
            phi = jumps.matrices[passed] @ phi
            passed += 1
        phi = _rk4(a_at(a, passed), a_at(0.5 * (a + b), passed), a_at(b, passed), phi, b - a)
    for matrix in jumps.matrices[passed:]:  # a crossing at the revolution's end
        phi = matrix @ phi
    return phi


def characteristic_exponents(
    params: RotorBodyParameters,
    condition: str = "ground",
    steps: int = 64,
    scales: Scales = DEFAULT_SCALES,
    state_matrix_at=None,
    jumps=None,
) -> np.ndarray:
    """log(multiplier) / T per rev (principal logarithm) of :func:`monodromy`."""
    period = 2.0 * math.pi / params.rotor_speed
    phi = monodromy(params, condition, steps, scales, state_matrix_at, jumps)
    multipliers = np.linalg.eigvals(phi)
    return np.log(multipliers.astype(complex)) / period
