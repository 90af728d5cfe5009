"""Floquet modes of the rotor-body system, identified in multiblade coordinates.

About a periodic state (today the zero state, in rotating blade coordinates) the linearised
equations x' = A(tau) x have the period ``T = 2 pi / Omega_R`` of one revolution. With the
transition matrices Phi(tau, 0) of :mod:`rotorbody.numerics.floquet` and the monodromy Phi(T, 0) = V
L V^-1, mode j is ``x_j(tau) = exp(s_j tau) p_j(tau)`` with ``s_j = log(lambda_j) / T`` and the
periodic eigenvector ``p_j(tau) = exp(-s_j tau) Phi(tau, 0) v_j``.

**Frequency ambiguity.** ``Im s_j`` is known only modulo Omega_R. The displacement part of
p_j is transformed to multiblade coordinates, ``y(tau) = T(psi)^-1 q(tau)``, and expanded in
harmonics of the rotor frequency, ``y(tau) = sum_m c_m exp(i m Omega_R tau)``; the response
``exp(s tau) y(tau)`` then holds the components ``exp((s + i m Omega_R) tau)``. The
identified exponent is ``s + i m* Omega_R`` with m* the harmonic of largest energy-weighted
content ``sum_i w_i |c_m,i|^2``, w the diagonal of T^T M T (Peters & Hohenemser, "Application
of the Floquet transition matrix to problems of lifting rotor stability", JAHS 16(2), 1971;
Bauchau & Nikishkov, "An implicit Floquet analysis for rotorcraft stability evaluation",
JAHS 46(3), 2001). For an isotropic rotor the multiblade response is a single harmonic and
the identified exponents are the MBC eigenvalues.

**Labels** come from the content of every harmonic, each split into forward and backward
whirl at its own frequency, and the assignment of :mod:`rotorbody.stability.labels`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from rotorbody.model import mbc
from rotorbody.model.system import RotorBodySystem
from rotorbody.numerics.floquet import ANALYSIS_RTOL, step_sequence, transition_matrices
from rotorbody.stability import labels as labelling
from rotorbody.stability.modes import (
    BladeModeBasis,
    ModeSet,
    labelled_modes,
    participations,
    system_layout,
)

__all__ = ["floquet_modes"]


def floquet_modes(system: RotorBodySystem, steps: int | None = None) -> ModeSet:
    """Labelled Floquet modes of ``system`` about its zero state.

    Parameters
    ----------
    system : RotorBodySystem
        Any rotor: isotropic or with per-blade and per-element overrides, any Nb >= 2.
    steps : int, optional
        Magnus steps per revolution; ``None`` chooses them for ~1e-10 relative accuracy of the
        monodromy (:func:`rotorbody.numerics.floquet.monodromy`).

    Returns
    -------
    ModeSet
        One mode per exponent pair (Im s >= 0 after the ambiguity is resolved), with
        ``method = "floquet"``; ``shape`` is the periodic eigenvector's multiblade coordinates
        at tau = 0 (the sum of its harmonics: continuous along a sweep, where the dominant
        harmonic can change).

    Examples
    --------
    A rotor with one blade's lag frequency off the others' is periodic in multiblade
    coordinates:

    >>> from rotorbody import RotorBodyParameters
    >>> from rotorbody.model.system import RotorBodySystem
    >>> from rotorbody.stability.floquet_modes import floquet_modes
    >>> params = RotorBodyParameters(lock_number=0.0).with_overrides(["blade[1].lag_frequency=0.4"])
    >>> import rotorbody as rb
    >>> from rotorbody.stability.modes import PeriodicSystemError
    >>> try:
    ...     rb.in_vacuo_modes(params, "ground", method="mbc")
    ... except PeriodicSystemError as error:
    ...     print(str(error).split(" (")[0])
    the multiblade equations vary with azimuth
    >>> found = floquet_modes(RotorBodySystem(params, "ground"))
    >>> found.method, round(found["lag collective"].frequency, 4)  # 0.35 if all were alike
    ('floquet', 0.3688)
    """
    linear = system.periodic_linearization()
    return periodic_modes(
        system, linear.state_matrix, lambda t: linear.linear_system(t).mass, steps=steps
    )


def periodic_modes(
    system: RotorBodySystem,
    state_matrix,
    mass,
    extra_states: int = 0,
    extra_weights: np.ndarray | None = None,
    steps: int | None = None,
    extra_labels: Sequence[str] | None = None,
    jumps: Sequence[tuple[float, np.ndarray]] = (),
) -> ModeSet:
    """Floquet modes of any periodic linearisation of the rotor-body system.

    ``state_matrix(tau)`` gives A for x = (q, q', s) with ``extra_states`` fixed-frame states
    s after the structure's (the Peters-He inflow), vectorised over an array of times;
    ``mass(tau)`` the structural mass matrices (energy weights of the blade and body
    coordinates); ``extra_weights`` the weights of the extra states, ``extra_labels`` their
    labels (default: Peters-He's by their number); ``jumps`` the (time, saltation matrix) of
    each discontinuity of the state's variations over the revolution (reverse flow,
    :mod:`rotorbody.stability.saltation`), taken into the step propagators.
    """
    omega = system.params.rotor_speed
    period = 2.0 * math.pi / omega
    propagators = step_sequence(state_matrix, period, steps, rtol=ANALYSIS_RTOL, jumps=jumps)
    count = propagators.shape[0]
    phis = transition_matrices(propagators)  # Phi(t_k, 0), k = 0 .. N - 1
    monodromy = propagators[-1] @ phis[-1]
    multipliers, vectors = np.linalg.eig(monodromy)
    exponents = np.log(multipliers.astype(complex)) / period

    n = system.n_dofs
    times = period * np.arange(count) / count
    periodic = (phis @ vectors) * np.exp(-np.outer(times, exponents))[:, None, :]
    kinds, n_body = system.model.dof_kinds, system.body_dofs
    psi = system.azimuths(times)
    transforms = mbc.transformation(psi, kinds, n_body)  # (N, n, n)
    y = mbc.inverse_transformation(psi, kinds, n_body) @ periodic[:, :n, :]  # multiblade
    if extra_states:
        y = np.concatenate([y, periodic[:, 2 * n :, :]], axis=1)
    harmonics = np.fft.fft(y, axis=0) / count  # y_k = sum_m c_m exp(2 pi i m k / N)
    orders = np.rint(np.fft.fftfreq(count, 1.0 / count)).astype(int)
    weights = _energy_weights(mass, times, transforms, extra_states, extra_weights)
    for cluster in _clusters(multipliers):
        harmonics[:, :, cluster], combination = _pure_harmonics(harmonics[:, :, cluster], weights)
        vectors[:, cluster] = vectors[:, cluster] @ combination
    energy = np.einsum("i,mij->mj", weights, np.abs(harmonics) ** 2)  # (harmonic, mode)
    dominant = orders[np.argmax(energy, axis=0)]
    identified = exponents + 1j * dominant * omega
    # a real multiplier is its own conjugate: one real solution, whose frequency is |Im|
    # whichever harmonic identifies it (kept even where that harmonic is negative)
    real_solution = np.abs(multipliers.imag) <= 1e-10 * np.abs(multipliers)
    identified = np.where(real_solution, identified.real + 1j * np.abs(identified.imag), identified)

    keep = real_solution | (identified.imag >= -1e-10 * np.maximum(1.0, np.abs(identified)))
    coords, labels = system_layout(system, extra_states if extra_labels is None else extra_labels)
    measured, measure = harmonics, weights
    basis = BladeModeBasis.of(system)  # an elastic blade's content in its own modes
    if basis is not None:
        measured, measure = basis.transform(harmonics, weights)
    shares = _mean_participations(system, phis, vectors, times, transforms, basis)
    shapes, content = [], []
    for j in np.flatnonzero(keep):
        share = np.zeros(len(labels))
        for m in np.flatnonzero(energy[:, j] > 1e-14 * energy[:, j].max()):
            value = exponents[j] + 1j * orders[m] * omega
            share += labelling.content(
                measured[m, :, j], value, coords, measure, labels, omega, normalize=False
            )
        content.append(labelling.participation_content(share, shares[:, j], coords, labels))
        shapes.append(harmonics[:, :, j].sum(axis=0))  # y(0): the coordinates at tau = 0
    return labelled_modes(
        system.params,
        system.condition,
        coords,
        labels,
        identified[keep],
        np.array(shapes).T,
        np.array(content),
        "floquet",
        weights,
        real_solutions=real_solution[keep],
    )


def _energy_weights(mass, times, transforms, extra_states, extra_weights) -> np.ndarray:
    """The coordinates' energy weights: the mean of diag(T^T M T) over the revolution (16
    samples suffice for a weighting of the whirls' energies), then the extra states'."""
    stride = max(1, times.size // 16)
    sample = slice(None, None, stride)
    energy_matrices = mass(times[sample])
    weights = np.einsum(
        "kij,kil,klj->j", transforms[sample], energy_matrices, transforms[sample]
    ).real / len(times[sample])
    if not extra_states:
        return weights
    extra = np.ones(extra_states) if extra_weights is None else extra_weights
    return np.concatenate([weights, extra])


def _mean_participations(system, phis, vectors, times, transforms, basis) -> np.ndarray:
    """Each multiblade coordinate's participation in each Floquet mode, the mean over the
    revolution's steps (:mod:`rotorbody.stability.labels`), (coordinates, modes).

    Mode j's periodic right eigenvector is ``p_j(t) = exp(-s_j t) Phi(t, 0) v_j`` and its left
    one ``l_j(t) = exp(s_j t) w_j Phi(t, 0)^-1`` (``w = V^-1``), so ``l_j(t) p_j(t) = 1`` at
    every t (the exponential factors cancel in the products); both are taken to the
    multiblade state x = S(t) (y, y', s), ``q = T y``, ``q' = T' y + T y'``, and the
    coordinates' participations averaged over the steps (the mean of a periodic function; in
    an isotropic rotor they are constant).
    """
    n = system.n_dofs
    size = vectors.shape[0]
    extra = size - 2 * n
    t1 = system.params.rotor_speed * mbc.transformation(
        system.azimuths(times), system.model.dof_kinds, system.body_dofs, 1
    )
    to_state = np.zeros((times.size, size, size))
    to_state[:, :n, :n] = transforms
    to_state[:, n : 2 * n, :n] = t1
    to_state[:, n : 2 * n, n : 2 * n] = transforms
    to_state[:, 2 * n :, 2 * n :] = np.eye(extra)
    right = np.linalg.solve(to_state, phis @ vectors)
    left = np.linalg.inv(vectors)[None] @ np.linalg.solve(phis, to_state)
    return participations(system, right, left, extra, basis).mean(axis=0)


def _clusters(multipliers: np.ndarray, tolerance: float = 1e-7) -> list[np.ndarray]:
    """Groups of (numerically) repeated multipliers, e.g. the isolated blades of a clamped
    isotropic rotor: their eigenvectors are any basis of the eigenspace."""
    groups, seen = [], np.zeros(multipliers.size, dtype=bool)
    for i in range(multipliers.size):
        if seen[i]:
            continue
        close = np.abs(multipliers - multipliers[i]) <= tolerance * max(1.0, abs(multipliers[i]))
        seen |= close
        if close.sum() > 1:
            groups.append(np.flatnonzero(close))
    return groups


def _pure_harmonics(coefficients: np.ndarray, weights: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rebase a repeated multiplier's eigenspace on single-harmonic modes: the rebased
    coefficients and the combination (r, r) of the eigenvectors that gives them.

    ``coefficients`` (harmonic, coordinate, r) are the harmonic coefficients of r periodic
    eigenvectors sharing one multiplier; any combination ``a`` is a Floquet mode. Greedily take
    the combination with the largest fraction of its energy in one harmonic (a generalised
    Hermitian eigenproblem per harmonic), then continue in the energy-orthogonal complement.
    """
    from scipy.linalg import eigh, null_space

    r = coefficients.shape[-1]
    w = weights[None, :, None]
    per_harmonic = np.einsum("mia,mib->mab", coefficients.conj(), w * coefficients)
    total = per_harmonic.sum(axis=0)
    share = np.real(np.einsum("maa->m", per_harmonic))
    per_harmonic = per_harmonic[share > 1e-12 * share.sum()]  # the harmonics present
    basis = np.eye(r, dtype=complex)  # the remaining combinations, columns
    chosen: list[np.ndarray] = []
    for _ in range(r):
        reduced_total = basis.conj().T @ total @ basis
        best: tuple[float, Any] = (-1.0, None)
        for e in per_harmonic:
            values, vectors = eigh(basis.conj().T @ e @ basis, reduced_total)
            if values[-1] > best[0]:
                best = (values[-1], basis @ vectors[:, -1])
        a = best[1]
        chosen.append(a)
        if len(chosen) < r:  # the complement, orthogonal in the total energy
            basis = null_space(np.array(chosen).conj() @ total)
    combination = np.array(chosen).T
    return np.einsum("mia,ab->mib", coefficients, combination), combination
