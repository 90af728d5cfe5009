"""A hingeless elastic blade: flap and lag bending by assumed modes (rotating Euler-Bernoulli beam).

The blade is clamped at the hub radius e and bends out of plane (flap, w) and in plane (lag, v,
positive lead) along its elastic length L = 1 - e (per R), rigid in torsion. At a distance r
from the root the deflections are Ritz sums of polynomial shapes that satisfy the clamped root,
w(0) = w'(0) = 0::

    w(r) = sum_i a_i phi_i(r),   v(r) = sum_i b_i phi_i(r),   phi_i(r) = sum_k C_ik r^(k+1)

with C the n-term Ritz modes of the uniform nonrotating unit cantilever (:func:`modal_basis`),
so that the coordinates are bending modes ordered by frequency (exactly so for a uniform blade
at rest without hinge offset, whose elastic length is the unit cantilever's; nearly so with an
offset e, the shapes then taken on the shorter 1 - e, or rotating), which is what names them in
the mode labels;
and the section moves to ``(e + r - u_f(r), v(r), w(r))`` in the root frame, with the
foreshortening ``u_f(r) = (1/2) int_0^r (v'^2 + w'^2) dr'`` of an inextensible beam. The
centrifugal stiffening of rotating beam theory (the tension int_r^L m (e + r') Omega^2 dr'
acting on the slopes) comes out of the kinetic energy through u_f, the classical route (e.g.
Hodges & Dowell, NASA TN D-7818, 1974; Bramwell, Helicopter Dynamics, 2nd ed., 2001, ch. 7),
so nothing is put in by hand.

Kinetic energy: ``T = (1/2) int m |R'|^2 dr`` by Gauss-Legendre quadrature on ``n + 3`` stations
(exact for a uniform blade at the eps^2 order: the integrand is a polynomial of degree <= 2n + 3
in r); each station is one inertial vector of the blade interface, its mass the quadrature weight
times m(r) R^3 / I_b. Strain energy: U = (1/2) int EI_ab kappa_a kappa_b dr on the curvatures
(w'', v''), with the principal axes turned by the structural pitch angle R_e theta (theta the
blade pitch, R_e = ``flap_lag_coupling``: 1 when the whole blade pitches outboard of the pitch
bearing at the root, 0 when its principal axes stay in the hub plane)::

    EI_ww = EI_f cos^2 + EI_l sin^2,  EI_vv = EI_l cos^2 + EI_f sin^2,
    EI_vw = -(EI_f - EI_l) sin cos

(the same sign as the rigid blade's Ormiston-Hodges matrix at R_e = 1). Structural damping is
stiffness-proportional, C = (2 zeta / omega_NR) K in each direction, zeta = ``flap_damping``
and ``lag_damping`` on the first nonrotating bending frequency omega_NR.

The shared parameter set needs no new fields: the bending stiffnesses EI_f, EI_l are chosen so
that the isolated blade's first rotating flap and lag frequencies are ``flap_frequency`` and
``lag_frequency`` (the paper's omega_beta0, omega_xi0), solved on this file's own Ritz matrices.
I_b is the blade's flap inertia about the root, ``int_0^L m r^2 dr`` (the rigid blade's
normalisation, the hinge being the root). Mass and stiffness distributions: uniform by default,
or tabulated (:class:`BladeProperties`, e.g. :func:`BladeProperties.from_csv`).

Variants: ``get_blade_model("elastic")`` is 2 flap + 2 lag modes; ``"elastic-N"`` is N + N
(N = 1..8), each a separate derivation cached on disk.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from rotorbody.errors import ParameterError
from rotorbody.model.blades import ritz
from rotorbody.model.blades.base import BladeModel, BladeParameters, register, register_family
from rotorbody.model.blades.ritz import (
    UNIFORM,
    BladeProperties,
    calibration,
    gauss,
    mass_scale,
    modal_basis,
    ritz_matrices,
    station_shapes,
)

if TYPE_CHECKING:
    from rotorbody.model.kinematics import Coordinate, Frame

__all__ = ["ElasticHingelessBlade"]


class ElasticHingelessBlade(BladeModel):
    """Hingeless elastic blade, ``modes`` flap and ``modes`` lag assumed modes (module doc).

    Subclasses fix ``modes`` (see :func:`elastic_blade`): ``elastic`` is 2 + 2 modes,
    ``elastic-N`` N + N; ``properties`` sets the spanwise distributions (uniform by default).

    Examples
    --------
    >>> from rotorbody.model.blades.base import get_blade_model
    >>> blade = get_blade_model("elastic-3")
    >>> blade.modes, blade.dof_names
    (3, ('w_1', 'w_2', 'w_3', 'v_1', 'v_2', 'v_3'))
    """

    modes: int = 2
    stations: ClassVar[int]  # quadrature stations, modes + 3 (set per subclass)
    properties: BladeProperties = UNIFORM

    def __init_subclass__(cls, **kwargs) -> None:
        super().__init_subclass__(**kwargs)
        n = cls.modes
        cls.stations = n + 3
        cls.dof_names = (*(f"w_{j}" for j in range(1, n + 1)), *(f"v_{j}" for j in range(1, n + 1)))
        cls.dof_kinds = ("flap",) * n + ("lag",) * n
        pairs = [(i, j) for i in range(1, n + 1) for j in range(i, n + 1)]
        cls.parameter_names = (
            "e",
            *(f"x_{k}" for k in range(1, cls.stations + 1)),
            *(f"m_{k}" for k in range(1, cls.stations + 1)),
            *(f"K_ww_{i}_{j}" for i, j in pairs),
            *(f"K_vv_{i}_{j}" for i, j in pairs),
            *(f"K_vw_{i}_{j}" for i in range(1, n + 1) for j in range(1, n + 1)),
            *(f"C_ww_{i}_{j}" for i, j in pairs),
            *(f"C_vv_{i}_{j}" for i, j in pairs),
            # the shapes and the foreshortening integrals at the quadrature stations, as
            # numbers: the Ritz basis's polynomials in x_k would multiply every term of the
            # derivation (8 coordinates: code too deep to compile; see _deflections)
            *(f"phi_{k}_{j}" for k in range(1, cls.stations + 1) for j in range(1, n + 1)),
            *(f"G_{k}_{i}_{j}" for k in range(1, cls.stations + 1) for i, j in pairs),
            # the same at the interblade pins (the derivation's station symbol h)
            *(f"phi_h_{j}" for j in range(1, n + 1)),
            *(f"G_h_{i}_{j}" for i, j in pairs),
        )

    @classmethod
    def definition_files(cls) -> tuple[Path, ...]:
        """The model files and :mod:`rotorbody.model.blades.ritz`, whose shapes enter the
        equations."""
        return (*super().definition_files(), Path(ritz.__file__))

    # ------------------------------------------------------------------ kinematics
    def _deflections(self, q: Sequence[Coordinate], station, p=None):
        """(v, w, v', w', foreshortening) at ``station`` r from the root: exact polynomials in
        the shapes of :func:`modal_basis`, or at a quadrature station (the symbol ``x_k`` of
        ``p``) or the interblade pins (``h``) its shape values ``phi_k_j`` and integrals
        ``G_k_i_j`` (numbers in :meth:`parameter_values`; the slopes, not needed there, are
        then None)."""
        import sympy as sp

        n = self.modes
        a, b = [x.q for x in q[:n]], [x.q for x in q[n:]]
        name = getattr(station, "name", "")
        k = name.removeprefix("x_")
        if p is not None and p.get(name) is station and f"phi_{k}_1" in p:
            phi = [p[f"phi_{k}_{j}"] for j in range(1, n + 1)]
            short = sp.Integer(0)
            for i in range(n):
                for j in range(n):
                    lo, hi = min(i, j) + 1, max(i, j) + 1
                    short += p[f"G_{k}_{lo}_{hi}"] * (a[i] * a[j] + b[i] * b[j])
            w = sum(a[i] * phi[i] for i in range(n))
            v = sum(b[i] * phi[i] for i in range(n))
            return v, w, None, None, short
        c = [[sp.Rational(x) for x in row] for row in modal_basis(n)]
        shape = [sum(c[i][k] * station ** (k + 2) for k in range(n)) for i in range(n)]
        slope = [sum(c[i][k] * (k + 2) * station ** (k + 1) for k in range(n)) for i in range(n)]
        w = sum(a[i] * shape[i] for i in range(n))
        v = sum(b[i] * shape[i] for i in range(n))
        dw = sum(a[i] * slope[i] for i in range(n))
        dv = sum(b[i] * slope[i] for i in range(n))
        # (1/2) int_0^r (v'^2 + w'^2): G_ij(r) = int_0^r phi_i' phi_j' / 2, exact
        short = sp.Integer(0)
        for i in range(n):
            for j in range(n):
                g = sum(
                    c[i][k]
                    * c[j][m]
                    * sp.Rational((k + 2) * (m + 2), 2 * (k + m + 3))
                    * station ** (k + m + 3)
                    for k in range(n)
                    for m in range(n)
                )
                short += g * (a[i] * a[j] + b[i] * b[j])
        return v, w, dv, dw, short

    def attachment_point(self, q, p, station):
        import sympy as sp

        v, w, _, _, short = self._deflections(q, station, p)
        return sp.Matrix([p["e"] + station - short, v, w])

    def section_axes(self, q, p, station):
        from rotorbody.model.kinematics import rot_y, rot_z

        _, _, dv, dw, _ = self._deflections(q, station)
        return rot_z(dv) * rot_y(-dw)  # the first column: the tangent to second order

    def inertia(self, frame: Frame, q, p):
        import sympy as sp

        k = range(1, self.stations + 1)
        vectors = [frame.position(self.attachment_point(q, p, p[f"x_{i}"])) for i in k]
        return vectors, sp.diag(*(p[f"m_{i}"] for i in k))

    def _quadratic(self, x, y, p, kind: str, symmetric: bool):
        total = 0
        n = self.modes
        for i in range(1, n + 1):
            for j in range(1, n + 1):
                if symmetric:
                    lo, hi = min(i, j), max(i, j)
                    total += p[f"{kind}_{lo}_{hi}"] * x[i - 1] * y[j - 1] / 2
                else:
                    total += p[f"{kind}_{i}_{j}"] * x[i - 1] * y[j - 1]
        return total

    def potential_energy(self, q, p):
        n = self.modes
        a, b = [c.q for c in q[:n]], [c.q for c in q[n:]]
        return (
            self._quadratic(a, a, p, "K_ww", True)
            + self._quadratic(b, b, p, "K_vv", True)
            + self._quadratic(b, a, p, "K_vw", False)
        )

    def dissipation(self, q, p):
        n = self.modes
        a, b = [c.qd for c in q[:n]], [c.qd for c in q[n:]]
        return self._quadratic(a, a, p, "C_ww", True) + self._quadratic(b, b, p, "C_vv", True)

    # ------------------------------------------------------------------ numbers
    def lag_angle_weights(self, params: BladeParameters) -> np.ndarray:
        """The lead angle that pitch-lag coupling sees: the tip's lag deflection per blade
        length, v(L) / L = sum_j phi_j(L) v_j / L, L = 1 - e (the shapes are polynomials in
        the distance r from the root, 1 at the unit cantilever's tip r = 1, not at the
        blade's r = L when e > 0)."""
        length = 1.0 - params.hinge_offset
        c = np.array(modal_basis(self.modes), dtype=float)
        tip = c @ length ** np.arange(2, self.modes + 2) / length  # phi_j(L) / L
        return np.concatenate([np.zeros(self.modes), tip])

    def flap_angle_weights(self, params: BladeParameters) -> np.ndarray:
        """The tip's flap deflection per blade length, w(L) / L (as :meth:`lag_angle_weights`
        for the lead)."""
        lag = self.lag_angle_weights(params)
        return np.concatenate([lag[self.modes :], np.zeros(self.modes)])

    def parameter_values(self, params: BladeParameters, pitch=0.0):
        if params.lag_damper is not None:
            raise ParameterError(
                "lag_damper",
                params.lag_damper,
                "None for the elastic blade (its damping is lag_damping, stiffness-proportional)",
            )
        e, n = params.hinge_offset, self.modes
        ritz = ritz_matrices(n, e, self.properties)
        ei_f, ei_l, nr_f, nr_l = calibration(
            n, e, params.flap_frequency, params.lag_frequency, self.properties
        )
        flap, lag = ei_f * ritz.flap_bending, ei_l * ritz.lag_bending
        c_ww = 2.0 * params.flap_damping / nr_f * flap
        c_vv = 2.0 * params.lag_damping / nr_l * lag
        values = self.beam_values(params, pitch, flap, lag, c_ww, c_vv)
        return dict(zip(self.parameter_names, values, strict=True))

    def beam_values(
        self,
        params: BladeParameters,
        pitch: np.ndarray | float,
        flap: np.ndarray,
        lag: np.ndarray,
        c_ww: np.ndarray,
        c_vv: np.ndarray,
    ) -> tuple:
        """The beam's part of ``parameter_values``.

        Parameters
        ----------
        params : BladeParameters
            The configuration (hinge offset, structural coupling, damping).
        pitch : float or ndarray
            The blade pitch, rad (one value per blade or instant).
        flap, lag : ndarray
            The bending stiffness matrices of flap and lag, per I_b Omega^2, before the turn.
        c_ww, c_vv : ndarray
            The bending damping matrices of flap and lag.

        Returns
        -------
        tuple
            The hub radius, the stations and their masses, the stiffness matrices turned to
            principal axes at R_e theta, and the damping matrices.
        """
        e, n = params.hinge_offset, self.modes
        angle = params.flap_lag_coupling * np.asarray(pitch, dtype=float)[..., None, None]
        c2, s2, sc = np.cos(angle) ** 2, np.sin(angle) ** 2, np.sin(angle) * np.cos(angle)
        k_ww = np.moveaxis(c2 * flap + s2 * lag, (-2, -1), (0, 1))
        k_vv = np.moveaxis(c2 * lag + s2 * flap, (-2, -1), (0, 1))
        k_vw = np.moveaxis(-sc * (flap - lag), (-2, -1), (0, 1))
        length = 1.0 - e
        x, w = gauss(self.stations, 0.0, length)
        m = mass_scale(e, self.properties) * self.properties.at("mass", x / length) * w
        upper = [(i, j) for i in range(n) for j in range(i, n)]
        full = [(i, j) for i in range(n) for j in range(n)]
        return (
            e,
            *x,
            *m,
            *(k_ww[i, j] for i, j in upper),
            *(k_vv[i, j] for i, j in upper),
            *(k_vw[i, j] for i, j in full),
            *(c_ww[i, j] for i, j in upper),
            *(c_vv[i, j] for i, j in upper),
            *station_shapes(n, x),
            *station_shapes(n, np.array([params.interblade_attachment])),
        )


def elastic_blade(modes: int) -> type[ElasticHingelessBlade]:
    """The registered elastic blade with ``modes`` flap and ``modes`` lag shapes (1..8)."""
    return _variant(modes)


@cache
def _variant(modes: int) -> type[ElasticHingelessBlade]:
    if not isinstance(modes, int) or not 1 <= modes <= 8:
        raise ValueError(f"elastic blade modes={modes!r}: valid is an integer 1..8")
    return register_variant(
        ElasticHingelessBlade, "elastic" if modes == 2 else f"elastic-{modes}", modes
    )


def register_variant(base: type, name: str, modes: int) -> type:
    """Register the subclass of ``base`` with ``modes`` bending modes under ``name`` (its
    module stays ``base``'s: the derivation cache is keyed by that file's text)."""
    attributes = {"name": name, "modes": modes, "__module__": base.__module__}
    return register(type(f"{base.__name__}{modes}", (base,), attributes))


_variant(2)  # "elastic": 2 flap + 2 lag modes; the contract test runs over it


@register_family("elastic")
def _family(suffix: str) -> type[ElasticHingelessBlade] | None:
    """``elastic-N``: N flap + N lag modes (``elastic-hinged-N`` is registered by
    :mod:`rotorbody.model.blades.elastic_hinged`)."""
    return _variant(int(suffix)) if suffix.isdigit() else None
