"""The Ritz numerics of the elastic blades: assumed bending shapes, their matrices, calibration.

The shapes are the ``modes``-term Ritz modes of the uniform nonrotating unit cantilever
(:func:`modal_basis`, polynomials r^2 .. r^(modes+1) that satisfy the clamped root); the
isolated blade's matrices in their amplitudes follow by Gauss-Legendre quadrature
(:func:`ritz_matrices`), and :func:`calibration` solves the bending stiffnesses that put the
first rotating frequencies at the shared ``flap_frequency`` and ``lag_frequency`` (the
paper's omega_beta0, omega_xi0). The blade models of :mod:`rotorbody.model.blades.elastic_hingeless`
and :mod:`rotorbody.model.blades.elastic_hinged` derive their equations from these shapes; this file
is part of their definition (it keys their generated-code cache).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from fractions import Fraction
from functools import cache, lru_cache
from pathlib import Path

import numpy as np
from scipy.linalg import eigh
from scipy.optimize import brentq

from rotorbody.errors import ParameterError


@dataclass(frozen=True)
class BladeProperties:
    """Spanwise distributions relative to their mean, tabulated over s = r / L in [0, 1].

    ``mass`` is m(s) / m_mean; ``flap_stiffness`` and ``lag_stiffness`` are EI(s) / EI_ref (the
    reference values are solved from the frequencies). Linear interpolation between rows.
    """

    s: tuple[float, ...] = (0.0, 1.0)
    mass: tuple[float, ...] = (1.0, 1.0)
    flap_stiffness: tuple[float, ...] = (1.0, 1.0)
    lag_stiffness: tuple[float, ...] = (1.0, 1.0)

    def __post_init__(self) -> None:
        n = len(self.s)
        for name in ("mass", "flap_stiffness", "lag_stiffness"):
            values = getattr(self, name)
            if len(values) != n:
                raise ValueError(f"BladeProperties.{name}: {len(values)} values for {n} stations")
            if min(values) <= 0.0 or not all(map(math.isfinite, values)):
                raise ValueError(f"BladeProperties.{name}: valid values are finite and > 0")
        if self.s[0] != 0.0 or self.s[-1] != 1.0 or any(np.diff(self.s) <= 0):
            raise ValueError("BladeProperties.s: valid is increasing from 0 to 1")

    @classmethod
    def from_csv(cls, path: str | Path) -> BladeProperties:
        """Read columns ``s, mass, flap_stiffness, lag_stiffness`` (header row) from a CSV."""
        with open(path, newline="") as handle:
            rows = list(csv.DictReader(handle))
        return cls(*(tuple(float(row[k]) for row in rows) for k in cls.__dataclass_fields__))

    def at(self, name: str, s: np.ndarray) -> np.ndarray:
        return np.interp(s, self.s, getattr(self, name))


UNIFORM = BladeProperties()


@dataclass(frozen=True)
class RitzMatrices:
    """The isolated blade's matrices in its modal amplitudes, per I_b Omega^2 (one direction).

    Shapes phi_i of :func:`modal_basis` (lengths per R). ``mass`` M_ij = int m* phi_i phi_j;
    ``flap_bending``, ``lag_bending`` B_ij = int EI_rel phi_i'' phi_j'' (times EI* the bending
    stiffness); ``tension`` G_ij = int T* phi_i' phi_j' with the centrifugal tension
    T*(r) = int_r^L m* (e + rho) d rho (per Omega^2). Flap: K = EI_f* B_f + Omega^2 G; lag:
    K = EI_l* B_l + Omega^2 (G - M).
    """

    mass: np.ndarray
    flap_bending: np.ndarray
    lag_bending: np.ndarray
    tension: np.ndarray


@cache
def _legendre(points: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on [-1, 1], once per count (the numbers are asked
    for at every evaluation of a pitch-dependent blade: computing them each time dominated)."""
    return np.polynomial.legendre.leggauss(points)


def gauss(points: int, start: float, stop: float) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on [start, stop]."""
    nodes, weights = _legendre(points)
    half = 0.5 * (stop - start)
    return start + half * (nodes + 1.0), half * weights


def mass_scale(hinge_offset: float, properties: BladeProperties) -> float:
    """m* / m_rel = R^3 / I_b per unit relative mass: 1 / int_0^L m_rel r^2 dr."""
    length = 1.0 - hinge_offset
    r, w = gauss(24, 0.0, length)
    return 1.0 / float(np.sum(w * properties.at("mass", r / length) * r**2))


def ritz_matrices(
    modes: int, hinge_offset: float, properties: BladeProperties, hinge: bool = False
) -> RitzMatrices:
    """The Ritz matrices of ``modes`` shapes, by numerical quadrature (24 points): the
    calibration's model and an evaluation of the same beam independent of the symbolic
    derivation (the tests compare the two). ``hinge`` prepends the rigid rotation about the
    root, shape r (slope 1, no curvature): the hinged blade's first coordinate."""
    length = 1.0 - hinge_offset
    r, w = gauss(24, 0.0, length)
    s = r / length
    scale = mass_scale(hinge_offset, properties)
    m = scale * properties.at("mass", s)
    tension = np.empty_like(r)
    for k, rk in enumerate(r):
        rho, weights = gauss(24, rk, length)
        tension[k] = scale * np.sum(
            weights * properties.at("mass", rho / length) * (hinge_offset + rho)
        )
    j = np.arange(1, modes + 1)[:, None]
    c = np.array(modal_basis(modes), dtype=float)
    phi, slope = c @ r ** (j + 1), c @ ((j + 1) * r**j)
    curvature = c @ ((j + 1) * j * r ** (j - 1))
    if hinge:
        phi, slope = np.vstack([r, phi]), np.vstack([np.ones_like(r), slope])
        curvature = np.vstack([np.zeros_like(r), curvature])
    return RitzMatrices(
        mass=(phi * w * m) @ phi.T,
        flap_bending=(curvature * w * properties.at("flap_stiffness", s)) @ curvature.T,
        lag_bending=(curvature * w * properties.at("lag_stiffness", s)) @ curvature.T,
        tension=(slope * w * tension) @ slope.T,
    )


@cache
def modal_basis(modes: int) -> tuple[tuple[Fraction, ...], ...]:
    """Shapes phi_i(r) = sum_k C_ik r^(k+2): the ``modes``-term Ritz modes of the uniform
    nonrotating cantilever of unit length (tip deflection 1), rows C_i as exact fractions
    (rounded to 1e-12; the symbolic and numerical sides use the same numbers). The blade's
    coordinates are then, for a uniform blade, its nonrotating bending modes, ordered by
    frequency, which is what names them: ``lag`` is the first lag bending family, ``lag 2`` the
    second."""
    k = np.arange(modes)[:, None] + 2  # powers r^k, k = 2..modes+1
    mass = 1.0 / (k + k.T + 1)
    bending = (k * (k - 1)) * (k.T * (k.T - 1)) / (k + k.T - 3)
    _, vectors = eigh(bending, mass)
    rows = []
    for column in vectors.T:
        column = column / column.sum()  # phi(1) = 1
        rows.append(tuple(Fraction(round(x * 1e12), 10**12) for x in column))
    return tuple(rows)


def lowest_eigenvalue(stiffness: np.ndarray, mass: np.ndarray) -> float:
    """The lowest generalised eigenvalue of (stiffness, mass): nu^2 of the lowest mode."""
    return float(eigh(stiffness, mass, eigvals_only=True)[0])


def bending_stiffness(
    target: float, bending: np.ndarray, rotating: np.ndarray, mass: np.ndarray, name: str
) -> float:
    """EI* with the lowest root of (EI* B + rotating) x = nu^2 M x at nu = ``target`` (per
    rev); ParameterError naming ``name`` when the target is below the zero-stiffness limit."""
    floor = lowest_eigenvalue(rotating, mass)
    if not target**2 > floor + 1e-12:
        raise ParameterError(
            name,
            target,
            f"> {math.sqrt(max(floor, 0.0)):.4f} for this elastic blade (its first rotating "
            "frequency with zero bending stiffness; more assumed modes lower it, e.g. "
            "blade_model=elastic-4, and elastic-hinged has a root hinge)",
        )

    def gap(log_stiffness: float) -> float:
        return lowest_eigenvalue(math.exp(log_stiffness) * bending + rotating, mass) - target**2

    high = 0.0
    while gap(high) < 0.0:
        high += 5.0
    return math.exp(brentq(gap, -40.0, high, xtol=1e-14, rtol=1e-14))


@lru_cache(maxsize=256)
def calibration(
    modes: int, hinge_offset: float, flap: float, lag: float, properties: BladeProperties
) -> tuple[float, float, float, float]:
    """(EI_f*, EI_l*, omega_NR flap, omega_NR lag): the bending stiffnesses that put the first
    rotating frequencies at ``flap`` and ``lag`` per rev, and the nonrotating frequencies."""
    ritz = ritz_matrices(modes, hinge_offset, properties)
    m, g = ritz.mass, ritz.tension
    ei_f = bending_stiffness(flap, ritz.flap_bending, g, m, "flap_frequency")
    ei_l = bending_stiffness(lag, ritz.lag_bending, g - m, m, "lag_frequency")
    nr_f = math.sqrt(lowest_eigenvalue(ei_f * ritz.flap_bending, m))
    nr_l = math.sqrt(lowest_eigenvalue(ei_l * ritz.lag_bending, m))
    return ei_f, ei_l, nr_f, nr_l


def station_shapes(modes: int, stations: np.ndarray) -> list[float]:
    """The shapes phi_j(x_k) and the foreshortening integrals G_ij(x_k) = int_0^x_k phi_i'
    phi_j' / 2 (i <= j) at the stations, in the order of the ``phi_k_j``, ``G_k_i_j``
    parameters (the same polynomials as :meth:`ElasticHingelessBlade._deflections`)."""
    c = np.array(modal_basis(modes), dtype=float)
    powers = np.arange(2, modes + 2)
    phi = [c[j] @ x**powers for x in stations for j in range(modes)]
    g = powers[:, None] * powers[None, :] / (2.0 * (powers[:, None] + powers[None, :] - 1))
    integrals = [
        c[i] @ (g * x ** (powers[:, None] + powers[None, :] - 1)) @ c[j]
        for x in stations
        for i in range(modes)
        for j in range(i, modes)
    ]
    return [*phi, *integrals]
