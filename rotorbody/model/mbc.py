"""Multiblade coordinates for any number of blades (docs/conventions.md).

For each blade coordinate family (flap beta, lag xi) the rotating coordinates of the Nb blades
are ``x_k = x_0 + sum_n (x_nc cos n psi_k + x_ns sin n psi_k) + x_d (-1)^(k-1)``, n from 1 to
(Nb - 1) // 2, the differential x_d for even Nb only; inversely ``x_0 = (1/Nb) sum x_k``,
``x_nc = (2/Nb) sum x_k cos n psi_k``, ``x_ns = (2/Nb) sum x_k sin n psi_k``,
``x_d = (1/Nb) sum (-1)^(k-1) x_k`` (Johnson, *Helicopter Theory*, 1980, sec. 8.4). Body
coordinates pass through unchanged.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class MultibladeCoordinate:
    """One fixed-frame coordinate: family (flap/lag/body name), kind and harmonic."""

    family: str  # "flap", "lag", a body coordinate name ("pitch", "roll"), or "inflow"
    kind: str  # "collective", "cos", "sin", "differential", "body", "inflow"
    harmonic: int = 0

    @property
    def name(self) -> str:
        if self.kind == "body":
            return self.family
        base, _, index = self.family.partition(" ")  # "lag 2": a model's second lag family
        symbol = {"flap": "beta", "lag": "xi"}.get(base, base) + index
        suffix = {"collective": "0", "differential": "d"}.get(self.kind)
        if suffix is None:
            suffix = f"{self.harmonic}{'c' if self.kind == 'cos' else 's'}"
        return f"{symbol}_{suffix}"


def family_names(blade_kinds: Sequence[str]) -> list[str]:
    """One family name per blade coordinate: its kind, numbered from the second coordinate of
    the same kind on (``("flap", "flap", "lag")`` -> ``flap, flap 2, lag``), so the first keeps
    the paper's names (``lag regressive``) and an elastic blade's higher bending families are
    ``lag 2 regressive``, ..."""
    seen: dict[str, int] = {}
    out = []
    for kind in blade_kinds:
        seen[kind] = seen.get(kind, 0) + 1
        out.append(kind if seen[kind] == 1 else f"{kind} {seen[kind]}")
    return out


def cyclic_harmonics(n_blades: int) -> range:
    """Harmonics n of the cyclic pairs: 1 <= n < Nb / 2."""
    return range(1, (n_blades - 1) // 2 + 1)


def coordinates(
    n_blades: int, blade_kinds: tuple[str, ...], body: tuple[str, ...] = ()
) -> list[MultibladeCoordinate]:
    """The fixed-frame coordinates in the order of :func:`transformation` columns.

    For each blade dof d (kind ``blade_kinds[d]``): collective, (cos, sin) per harmonic,
    differential (even Nb); then the body coordinates.
    """
    out: list[MultibladeCoordinate] = []
    for kind in family_names(blade_kinds):
        out.append(MultibladeCoordinate(kind, "collective"))
        for n in cyclic_harmonics(n_blades):
            out.append(MultibladeCoordinate(kind, "cos", n))
            out.append(MultibladeCoordinate(kind, "sin", n))
        if n_blades % 2 == 0:
            out.append(MultibladeCoordinate(kind, "differential", n_blades // 2))
    out.extend(MultibladeCoordinate(name, "body") for name in body)
    return out


def transformation(
    azimuths: np.ndarray, blade_kinds: tuple[str, ...], n_body: int, order: int = 0
) -> np.ndarray:
    """``d^order T / d psi^order`` of ``q = T(psi) y`` (rotating from fixed-frame coordinates).

    ``azimuths`` are the Nb blade azimuths psi_k, shape (..., Nb) for a stack of instants;
    rows follow the rotating layout of :class:`rotorbody.model.system.RotorBodySystem` (blade-major,
    then body), columns :func:`coordinates`.
    """
    psi = np.asarray(azimuths, dtype=float)
    nb = psi.shape[-1]
    blade_columns = [np.full(psi.shape, 1.0 if order == 0 else 0.0)]
    for n in cyclic_harmonics(nb):
        # d^k/dpsi^k of cos(n psi) = n^k cos(n psi + k pi / 2); likewise sin.
        blade_columns.append(n**order * np.cos(n * psi + order * math.pi / 2))
        blade_columns.append(n**order * np.sin(n * psi + order * math.pi / 2))
    if nb % 2 == 0:
        sign = (-1.0) ** np.arange(nb)
        blade_columns.append(np.broadcast_to(sign if order == 0 else 0.0 * sign, psi.shape))
    return _assemble(np.stack(blade_columns, axis=-1), len(blade_kinds), n_body, order == 0)


def inverse_transformation(
    azimuths: np.ndarray, blade_kinds: tuple[str, ...], n_body: int
) -> np.ndarray:
    """``T(psi)^-1``: the multiblade sums of the module docstring, (..., n, n), no solve."""
    psi = np.asarray(azimuths, dtype=float)
    nb = psi.shape[-1]
    rows = [np.full(psi.shape, 1.0 / nb)]
    for n in cyclic_harmonics(nb):
        rows.append((2.0 / nb) * np.cos(n * psi))
        rows.append((2.0 / nb) * np.sin(n * psi))
    if nb % 2 == 0:
        rows.append(np.broadcast_to((-1.0) ** np.arange(nb) / nb, psi.shape))
    per_family = np.swapaxes(np.stack(rows, axis=-1), -1, -2)  # (..., coordinate, blade)
    return _assemble(per_family, len(blade_kinds), n_body, True, inverse=True)


def _assemble(per_family, nd: int, n_body: int, identity: bool, inverse: bool = False):
    """Place one family's (Nb, Nb) block for each blade dof; the body block is I or 0."""
    nb = per_family.shape[-1]
    n = nb * nd + n_body
    t = np.zeros((*per_family.shape[:-2], n, n))
    blade_rows = np.arange(nb) * nd
    for d in range(nd):
        rotating = blade_rows + d
        fixed = np.arange(d * nb, (d + 1) * nb)
        rows, cols = (fixed, rotating) if inverse else (rotating, fixed)
        t[..., rows[:, None], cols[None, :]] = per_family
    if n_body and identity:
        t[..., nb * nd :, nb * nd :] = np.eye(n_body)
    return t


# A generic azimuth (rad), off every equally spaced grid (the golden-ratio fraction of a
# revolution's radian): where time invariance and interpolants are checked.
PROBE_AZIMUTH = 0.6180339887498949


@dataclass(frozen=True)
class SecondOrderTransform:
    """The multiblade transformation of second-order equations at a stack of instants.

    ``q = T y`` in ``M q'' + C q' + K q = f`` with ``T' = dT/dtau = Omega_R dT/dpsi``::

        M T y'' + (2 M T' + C T) y' + (M T'' + C T' + K T) y = f

    premultiplied by ``T^-1`` (:meth:`matrices`). Attributes (..., n, n): ``t0`` = T,
    ``t1`` = T', ``t2`` = T'' (time derivatives) and ``inverse`` = T^-1.
    """

    t0: np.ndarray
    t1: np.ndarray
    t2: np.ndarray
    inverse: np.ndarray

    @classmethod
    def at(
        cls, azimuths: np.ndarray, blade_kinds: tuple[str, ...], n_body: int, rotor_speed: float
    ) -> SecondOrderTransform:
        """The transform at the blade azimuths (..., Nb) of a rotor turning at ``rotor_speed``."""
        return cls(
            transformation(azimuths, blade_kinds, n_body, 0),
            rotor_speed * transformation(azimuths, blade_kinds, n_body, 1),
            rotor_speed**2 * transformation(azimuths, blade_kinds, n_body, 2),
            inverse_transformation(azimuths, blade_kinds, n_body),
        )

    def matrices(self, mass, damping, stiffness):
        """``(T^-1 M T, T^-1 (2 M T' + C T), T^-1 (M T'' + C T' + K T))``."""
        inv, t0, t1, t2 = self.inverse, self.t0, self.t1, self.t2
        return (
            inv @ mass @ t0,
            inv @ (2.0 * mass @ t1 + damping @ t0),
            inv @ (mass @ t2 + damping @ t1 + stiffness @ t0),
        )

    def energy_weights(self, mass) -> np.ndarray:
        """``T^T M T``, whose diagonal weighs the multiblade coordinates' kinetic energy."""
        return np.swapaxes(self.t0, -1, -2) @ mass @ self.t0
