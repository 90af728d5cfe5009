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
) -> np.ndarray:
    """The transition matrix over one revolution, RK4 with ``steps`` steps (A at 2 steps + 1
    azimuths). ``state_matrix_at(azimuth)``: A at a hub azimuth; default the tree in vacuo
    (:func:`state_matrix`), or with aerodynamics about a trimmed revolution
    (:class:`rotorbody.multibody.flight.TrajectoryLinearization`)."""
    if int(steps) != steps or steps < 4:
        raise ValueError(f"steps={steps!r} is invalid: valid range is an integer >= 4")
    omega = params.rotor_speed
    period = 2.0 * math.pi / omega
    h = period / steps
    if state_matrix_at is None:
        state_matrix_at = lambda psi: state_matrix(params, condition, psi, scales)  # noqa: E731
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


def characteristic_exponents(
    params: RotorBodyParameters,
    condition: str = "ground",
    steps: int = 64,
    scales: Scales = DEFAULT_SCALES,
    state_matrix_at=None,
) -> np.ndarray:
    """log(multiplier) / T per rev (principal logarithm) of :func:`monodromy`."""
    period = 2.0 * math.pi / params.rotor_speed
    phi = monodromy(params, condition, steps, scales, state_matrix_at)
    multipliers = np.linalg.eigvals(phi)
    return np.log(multipliers.astype(complex)) / period
