"""Modes of the multibody model in multiblade coordinates (route (a) of the cross-check).

The tree's matrices M, D, K (:func:`rotorbody.multibody.tree.linearize`) are those of the rotating
blade coordinates at one hub azimuth. With the multiblade transformation q = T(psi) y
(docs/conventions.md: beta_k = beta_0 + sum_n [beta_nc cos(n psi_k) + beta_ns sin(n psi_k)]
+ beta_d (-1)^(k-1), likewise xi; the body coordinates unchanged) and psi' = Omega_R per
nondimensional time,

    M T y'' + (2 Omega_R M T_psi + D T) y' + (Omega_R^2 M T_psipsi + Omega_R D T_psi + K T) y = 0,

which for an isotropic rotor with Nb >= 3 (or the body clamped) does not depend on psi: checked
at a second azimuth. Its eigenvalues are the characteristic exponents, per rev. Written here
apart from :mod:`rotorbody.model.mbc` (the multibody model shares only the parameters), so the two
transformations check each other too.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from rotorbody.model.params import RotorBodyParameters
from rotorbody.multibody.scales import DEFAULT_SCALES, Scales
from rotorbody.multibody.tree import LinearizedModel, linearize

if TYPE_CHECKING:
    import xarray as xr


__all__ = ["MultibodyModes", "multiblade_modes"]

# The tree's Jacobians are forward differences (about 5e-8 of the matrices' scale), so the
# psi-invariance is checked to that accuracy, not to round-off.
_INVARIANCE = 1e-6
PROBE_AZIMUTH = 0.6180339887  # a generic second hub azimuth (rad) for the invariance check


class NotTimeInvariantError(ValueError):
    """The multiblade equations vary with azimuth: the rotor needs a Floquet analysis."""


@dataclass(frozen=True)
class MultibodyModes:
    """Eigen-solution of the multibody model in multiblade coordinates.

    Parameters
    ----------
    eigenvalues : ndarray
        Characteristic exponents per rev, one per complex pair (Im >= 0) and every real one.
    shapes : ndarray, (n, m)
        Their eigenvectors' displacement part in the multiblade ``coordinates``.
    coordinates : tuple of str
        beta_0, beta_1c, beta_1s, ..., beta_d (even Nb), then xi likewise, then the body's:
        alpha_p, alpha_r (ground contact and flight) or x_h, y_h (translating hub).
    weights : ndarray
        diag(T^T M T): the coordinates' kinetic-energy weights (the whirl split of the labels'
        content).
    participation : ndarray, (n, m)
        Each coordinate's participation factor in each mode, complex: ``v_kj w_jk`` of the
        right and left eigenvectors of the first-order system, summed over the coordinate's
        displacement and rate (the labels' content, docs/conventions.md).

    Examples
    --------
    The multibody model's frequencies are the analytic model's (``rotorbody compare``):

    >>> import numpy as np
    >>> import rotorbody as rb
    >>> from rotorbody.multibody.multiblade import multiblade_modes
    >>> params = rb.RotorBodyParameters(lock_number=0.0, interblade_stiffness=0.3)
    >>> multibody = multiblade_modes(params, "ground")
    >>> analytic = sorted(mode.frequency for mode in rb.modes(params, "ground").modes)
    >>> bool(np.allclose(np.sort(np.abs(multibody.eigenvalues.imag)), analytic, rtol=1e-6))
    True
    >>> multibody.to_xarray()["frequency"].dims
    ('mode',)
    """

    eigenvalues: np.ndarray
    shapes: np.ndarray
    coordinates: tuple[str, ...]
    weights: np.ndarray
    participation: np.ndarray

    def to_dict(self) -> dict:
        """The solution as plain numbers.

        Returns
        -------
        dict
            The coordinates and every array as nested lists, complex arrays as their real and
            imaginary parts.
        """

        def parts(x):
            x = np.asarray(x)
            return {"real": x.real.tolist(), "imag": x.imag.tolist()}

        return {
            "coordinates": list(self.coordinates),
            "eigenvalues": parts(self.eigenvalues),
            "shapes": parts(self.shapes),
            "weights": np.asarray(self.weights).tolist(),
            "participation": parts(self.participation),
        }

    def to_xarray(self) -> xr.Dataset:
        """The solution as an ``xarray.Dataset`` over the modes and the multiblade coordinates.

        Returns
        -------
        xarray.Dataset
            Complex values as real and imaginary parts (NetCDF has no complex).
        """
        import xarray as xr

        s, shapes, share = (
            np.asarray(x) for x in (self.eigenvalues, self.shapes, self.participation)
        )
        per_rev = {"units": "per rev"}
        return xr.Dataset(
            {
                "real_part": ("mode", s.real, {**per_rev, "long_name": "Re s (> 0 unstable)"}),
                "frequency": ("mode", s.imag, {**per_rev, "long_name": "Im s"}),
                "shape_real": (("coordinate", "mode"), shapes.real, {"units": "1"}),
                "shape_imag": (("coordinate", "mode"), shapes.imag, {"units": "1"}),
                "participation_real": (("coordinate", "mode"), share.real, {"units": "1"}),
                "participation_imag": (("coordinate", "mode"), share.imag, {"units": "1"}),
                "weight": (
                    "coordinate",
                    np.asarray(self.weights),
                    {"units": "I_b", "long_name": "kinetic-energy weight diag(T^T M T)"},
                ),
            },
            coords={"coordinate": list(self.coordinates), "mode": np.arange(s.size)},
        )


def _harmonics(n_blades: int) -> range:
    return range(1, (n_blades - 1) // 2 + 1)


def multiblade_names(n_blades: int, body: tuple[str, ...] = ()) -> tuple[str, ...]:
    """Names of the multiblade coordinates in the column order of :func:`transformation`."""
    names = []
    for symbol in ("beta", "xi"):
        names.append(f"{symbol}_0")
        for n in _harmonics(n_blades):
            names += [f"{symbol}_{n}c", f"{symbol}_{n}s"]
        if n_blades % 2 == 0:
            names.append(f"{symbol}_d")
    return (*names, *body)


def transformation(
    hub_azimuth: float, n_blades: int, n_body: int, order: int = 0, per_blade: int = 2
) -> np.ndarray:
    """d^order T / d psi^order at the hub azimuth: rotating (q_1,1 .. q_1,c, q_2,1, ..., body)
    from multiblade coordinates, c = ``per_blade`` coordinates per blade (the rigid blade's
    beta, xi: :func:`multiblade_names`), each its own family of columns y_0, y_nc, y_ns, y_d."""
    columns_per_family = 1 + 2 * len(_harmonics(n_blades)) + (n_blades % 2 == 0)
    size = per_blade * n_blades + n_body
    t = np.zeros((size, size))
    for k in range(n_blades):
        psi = hub_azimuth + 2.0 * math.pi * k / n_blades
        row = [1.0 if order == 0 else 0.0]
        for n in _harmonics(n_blades):
            # the order-th derivative of cos(n psi), sin(n psi)
            row.append(n**order * math.cos(n * psi + order * math.pi / 2.0))
            row.append(n**order * math.sin(n * psi + order * math.pi / 2.0))
        if n_blades % 2 == 0:
            row.append((-1.0) ** k if order == 0 else 0.0)
        for family in range(per_blade):
            columns = slice(family * columns_per_family, (family + 1) * columns_per_family)
            t[per_blade * k + family, columns] = row
    if n_body and order == 0:
        t[per_blade * n_blades :, per_blade * n_blades :] = np.eye(n_body)
    return t


def _body_names(params: RotorBodyParameters, condition: str) -> tuple[str, ...]:
    return {"clamped": (), "hub": ("x_h", "y_h")}.get(condition, ("alpha_p", "alpha_r"))


def fixed_frame(mass, damping, stiffness, azimuth, n_blades, rotor_speed, per_blade=2):
    """M, D, K of rotating coordinates (blade by blade, ``per_blade`` each, then the body's)
    in multiblade coordinates (module docstring), and diag(T^T M T)'s matrix T^T M T."""
    body = mass.shape[0] - per_blade * n_blades
    t0, t1, t2 = (
        rotor_speed**order * transformation(azimuth, n_blades, body, order, per_blade)
        for order in (0, 1, 2)
    )
    inverse = np.linalg.inv(t0)
    return (
        inverse @ mass @ t0,
        inverse @ (2.0 * mass @ t1 + damping @ t0),
        inverse @ (mass @ t2 + damping @ t1 + stiffness @ t0),
        t0.T @ mass @ t0,
    )


def invariant_exponents(first, second, what: str, participation: bool = False):
    """Characteristic exponents (per rev) and displacement eigenvectors of the multiblade
    matrices ``first`` = (M, D, K, energy) at one azimuth, after checking that ``second``, at
    another, is the same (else :class:`NotTimeInvariantError`, ``what`` naming the case);
    with ``participation``, also each coordinate's participation factors (n, modes)."""
    scale = max(np.abs(first[2]).max(), np.abs(first[0]).max(), 1.0)
    drift = max(np.abs(a - b).max() for a, b in zip(first[:3], second[:3], strict=True))
    if drift > _INVARIANCE * scale:
        raise NotTimeInvariantError(
            f"the multiblade equations of the multibody model vary with azimuth (change "
            f"{drift:.3g}) for {what}: valid for multiblade modes are isotropic rotors with "
            "n_blades >= 3, or the clamped condition (else Floquet)"
        )
    mass, damping, stiffness, _ = first
    n = mass.shape[0]
    minv = np.linalg.inv(mass)
    state = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ stiffness, -minv @ damping]])
    values, vectors = np.linalg.eig(state)
    keep = values.imag >= -1e-10 * np.maximum(1.0, np.abs(values))
    if not participation:
        return values[keep], vectors[:n, keep]
    products = vectors * np.linalg.inv(vectors).T  # v_kj w_jk
    shares = products[:n] + products[n:]
    return values[keep], vectors[:n, keep], shares[:, keep]


def multiblade_modes(
    params: RotorBodyParameters,
    condition: str = "ground",
    scales: Scales = DEFAULT_SCALES,
    linearization: Callable[[float], LinearizedModel] | None = None,
    structural_pitch: float = 0.0,
) -> MultibodyModes:
    """Eigen-solution of the tree's linearisation in multiblade coordinates (module docstring).

    Parameters
    ----------
    params : RotorBodyParameters
        The configuration.
    condition : {"clamped", "ground", "air", "hub"}
        The body's condition.
    scales : Scales
        The dimensional realisation.
    linearization : callable, optional
        ``linearization(azimuth)``: the :class:`~rotorbody.multibody.tree.LinearizedModel` at a
        hub azimuth; default the tree in vacuo (:func:`rotorbody.multibody.tree.linearize`), or
        with aerodynamics about the hover trim
        (:func:`rotorbody.multibody.flight.linearize_with_aerodynamics`).
    structural_pitch : float, default 0.0
        The pitch the hinges of a blade with ``flap_lag_coupling`` 1 turn with
        (:func:`rotorbody.multibody.tree.build_tree`), for the default linearisation.

    Returns
    -------
    MultibodyModes
        The eigen-solution.

    Raises
    ------
    NotTimeInvariantError
        The multiblade matrices at a second azimuth differ (anisotropic rotors, Nb = 2 with a
        moving body): Floquet analysis applies there.

    Examples
    --------
    >>> from rotorbody import RotorBodyParameters
    >>> from rotorbody.multibody.multiblade import multiblade_modes
    >>> found = multiblade_modes(RotorBodyParameters(lock_number=0.0), "clamped")
    >>> found.coordinates
    ('beta_0', 'beta_1c', 'beta_1s', 'xi_0', 'xi_1c', 'xi_1s')
    """
    nb = params.n_blades
    if linearization is None:

        def linearization(psi):
            return linearize(params, condition, psi, scales, structural_pitch)

    first, second = (
        fixed_frame(lin.mass, lin.damping, lin.stiffness, lin.azimuth, nb, params.rotor_speed)
        for lin in (linearization(psi) for psi in (0.0, PROBE_AZIMUTH))
    )
    values, shapes, shares = invariant_exponents(
        first, second, f"n_blades={nb} in condition {condition!r}", participation=True
    )
    return MultibodyModes(
        values,
        shapes,
        multiblade_names(nb, _body_names(params, condition)),
        np.real(np.diag(first[3])),
        shares,
    )
