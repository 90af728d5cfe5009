"""Periodic functions of the azimuth: the one trigonometric interpolant of the package.

Through N equally spaced samples x_j = x(t_j), t_j = j T / N, of a period T the interpolant is

    x(t) = a_0 + sum_{k=1}^{H} [a_k cos(k w t) + b_k sin(k w t)]  (+ a_{N/2} cos(N w t / 2)),

w = 2 pi / T, H = (N - 1) // 2, with a_0 = (1/N) sum x_j, a_k = (2/N) sum x_j cos(k w t_j),
b_k = (2/N) sum x_j sin(k w t_j), and for even N the Nyquist cosine a_{N/2} = (1/N) sum x_j
(-1)^j (its sine vanishes at the samples): the real trigonometric polynomial of lowest degree
through the samples (the discrete Fourier transform's, with the Nyquist term split evenly
between +/- N/2). Used for the trims' periodic states (values and rates at any time), the
zero-state linearisation as a polynomial in the azimuth, and A(tau) about the hover trim.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def fourier_basis(theta, harmonics: int, nyquist: bool = False) -> np.ndarray:
    """[1, cos theta, sin theta, cos 2 theta, sin 2 theta, ...] up to ``harmonics``, then
    cos((harmonics + 1) theta) if ``nyquist``; shape (..., 2H + 1 (+ 1))."""
    m = np.arange(1, harmonics + 1)
    angles = np.asarray(theta)[..., None] * m
    out = np.empty((*np.shape(theta), 2 * harmonics + 1 + int(nyquist)))
    out[..., 0] = 1.0
    out[..., 1 : 2 * harmonics + 1 : 2] = np.cos(angles)
    out[..., 2 : 2 * harmonics + 1 : 2] = np.sin(angles)
    if nyquist:
        out[..., -1] = np.cos((harmonics + 1) * np.asarray(theta))
    return out


def _basis_rate(theta, harmonics: int, nyquist: bool) -> np.ndarray:
    """d/dtheta of :func:`fourier_basis`."""
    m = np.arange(1, harmonics + 1)
    angles = np.asarray(theta)[..., None] * m
    out = np.zeros((*np.shape(theta), 2 * harmonics + 1 + int(nyquist)))
    out[..., 1 : 2 * harmonics + 1 : 2] = -m * np.sin(angles)
    out[..., 2 : 2 * harmonics + 1 : 2] = m * np.cos(angles)
    if nyquist:
        out[..., -1] = -(harmonics + 1) * np.sin((harmonics + 1) * np.asarray(theta))
    return out


@dataclass(frozen=True)
class TrigonometricInterpolant:
    """x(t) through equally spaced samples over one period (module docstring).

    ``coefficients`` (B, ...) multiply :func:`fourier_basis` of ``omega t``: a_0, a_1, b_1,
    ..., then the Nyquist cosine where ``nyquist``.
    """

    coefficients: np.ndarray
    harmonics: int
    omega: float
    nyquist: bool = False

    @classmethod
    def through(cls, samples: np.ndarray, omega: float) -> TrigonometricInterpolant:
        """The interpolant of ``samples`` (N, ...) at t_j = j T / N, j = 0 .. N - 1, of the
        period T = 2 pi / ``omega`` (omega: the fundamental's angular frequency, e.g. the
        rotor speed Omega_R per nominal Omega for samples over one revolution in tau)."""
        samples = np.asarray(samples)
        count = samples.shape[0]
        harmonics, nyquist = (count - 1) // 2, count % 2 == 0
        theta = 2.0 * math.pi * np.arange(count) / count
        basis = fourier_basis(theta, harmonics, nyquist)  # (N, B)
        weights = np.full(basis.shape[1], 2.0 / count)
        weights[0] = 1.0 / count
        if nyquist:
            weights[-1] = 1.0 / count
        coefficients = np.einsum("jb,j...->b...", basis, samples)
        shape = (-1,) + (1,) * (samples.ndim - 1)
        return cls(coefficients * weights.reshape(shape), harmonics, omega, nyquist)

    def __call__(self, t) -> np.ndarray:
        """x at the times t: shape (*t.shape, ...)."""
        basis = fourier_basis(self.omega * np.asarray(t, dtype=float), self.harmonics, self.nyquist)
        return np.einsum(self._subscripts(), basis, self.coefficients)

    def derivative(self, t) -> np.ndarray:
        """dx/dt at the times t (spectral: exact for the interpolant)."""
        theta = self.omega * np.asarray(t, dtype=float)
        rate = self.omega * _basis_rate(theta, self.harmonics, self.nyquist)
        return np.einsum(self._subscripts(), rate, self.coefficients)

    def _subscripts(self) -> str:
        """``...b,bij->...ij`` for coefficients (B, i, j): the sum over the basis."""
        trailing = "ijklmnop"[: self.coefficients.ndim - 1]
        return f"...b,b{trailing}->...{trailing}"
