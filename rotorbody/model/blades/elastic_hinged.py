"""An elastic blade on a root hinge: the rigid blade's flap and lag hinge at e with its root
springs and dampers, and flap and lag bending outboard of it (assumed modes).

Coordinates per blade: ``beta, w_1..w_n, xi, v_1..v_n``. The hinge turns the elastic blade of
:mod:`rotorbody.model.blades.elastic_hingeless` as the rigid blade's hinge turns its span, lag first
then flap (``Rz(xi) Ry(-beta)``, docs/conventions.md): a station at r from the hinge is at
``(e, 0, 0) + Rz(xi) Ry(-beta) (r - u_f(r), v(r), w(r))``. Root springs and dampers are the
rigid blade's (Ormiston-Hodges matrix with R_e, dampers as fractions of critical on the
nonrotating hinge frequencies); the beam bends with the stiffness given on the instance as
its first nonrotating cantilever frequencies (``bending_frequencies``, per rev, default 3 in
flap and 5 in lag), undamped.

The shared ``flap_frequency`` and ``lag_frequency`` stay the isolated blade's first rotating
frequencies: the root springs are solved for them, given the bending stiffness. As the
bending frequencies grow the springs tend to the rigid blade's K_beta* = omega_beta0^2 - 1 -
e S*, K_xi* = omega_xi0^2 - e S*, and every mode to the rigid blade's: the stiff-blade limit
(tests/test_elastic_blade.py shows the trend). Unlike the clamped blade this one reaches the
paper's articulated-like baseline (omega_beta0 = 1.05, omega_xi0 = 0.35).

``get_blade_model("elastic-hinged")`` has 1 bending mode each way (4 coordinates);
``"elastic-hinged-N"`` has N. ``ElasticHingedBlade1(bending_frequencies=(f, l))`` configures
an instance, which ``RotorBodySystem(params, condition, blade_model=instance)`` accepts (the
class's derivation is reused).
"""

from __future__ import annotations

import math
from functools import cache, lru_cache

import numpy as np
from scipy.optimize import brentq

from rotorbody.errors import ParameterError
from rotorbody.model.blades.base import BladeModel, RootHinge, register_family
from rotorbody.model.blades.elastic_hingeless import ElasticHingelessBlade, register_variant
from rotorbody.model.blades.rigid_flap_lag import root_stiffness_matrix
from rotorbody.model.blades.ritz import UNIFORM, BladeProperties, lowest_eigenvalue, ritz_matrices

__all__ = ["ElasticHingedBlade"]


def _root_spring(target: float, stiffness: np.ndarray, mass: np.ndarray, name: str) -> float:
    """K >= 0 at the hinge coordinate with the lowest root of (K e0 e0^T + stiffness) at
    ``target`` per rev; ParameterError naming ``name`` when even K = 0 is too stiff."""
    unit = np.zeros_like(stiffness)
    unit[0, 0] = 1.0

    def gap(k: float) -> float:
        return lowest_eigenvalue(k * unit + stiffness, mass) - target**2

    if gap(0.0) > 0.0:
        raise ParameterError(
            name,
            target,
            f"> {math.sqrt(lowest_eigenvalue(stiffness, mass)):.4f} for this hinged elastic blade "
            "(its first rotating frequency with no root spring; soften its bending_frequencies)",
        )
    high = 1.0
    while gap(high) < 0.0:
        high *= 4.0
    return brentq(gap, 0.0, high, xtol=1e-15, rtol=1e-14)


@lru_cache(maxsize=256)
def hinged_calibration(
    modes: int,
    hinge_offset: float,
    flap: float,
    lag: float,
    bending: tuple[float, float],
    properties: BladeProperties = UNIFORM,
) -> tuple[float, float, float, float]:
    """(EI_f*, EI_l*, K_beta, K_xi): the bending stiffnesses of the given first nonrotating
    cantilever frequencies, and the root springs that put the first rotating frequencies at
    ``flap`` and ``lag``."""
    clamped = ritz_matrices(modes, hinge_offset, properties)
    ei_f = bending[0] ** 2 / lowest_eigenvalue(clamped.flap_bending, clamped.mass)
    ei_l = bending[1] ** 2 / lowest_eigenvalue(clamped.lag_bending, clamped.mass)
    ritz = ritz_matrices(modes, hinge_offset, properties, hinge=True)
    m, g = ritz.mass, ritz.tension
    k_flap = _root_spring(flap, ei_f * ritz.flap_bending + g, m, "flap_frequency")
    k_lag = _root_spring(lag, ei_l * ritz.lag_bending + g - m, m, "lag_frequency")
    return ei_f, ei_l, k_flap, k_lag


class ElasticHingedBlade(ElasticHingelessBlade):
    """Root hinge with springs and dampers, elastic bending outboard (module docstring).

    Registered as ``elastic-hinged`` (one flap and one lag bending mode) and ``elastic-hinged-N``
    (N of each, :func:`hinged_variant`).

    Parameters
    ----------
    bending_frequencies : tuple of (float, float), optional
        The first nonrotating cantilever bending frequencies (flap, lag) per rev of the elastic
        part; default the class's (3, 5).

    Examples
    --------
    >>> from rotorbody.model.blades.base import get_blade_model
    >>> blade = get_blade_model("elastic-hinged")
    >>> blade.dof_names, blade.bending_frequencies
    (('beta', 'w_1', 'xi', 'v_1'), (3.0, 5.0))
    """

    modes = 1
    bending_frequencies: tuple[float, float] = (3.0, 5.0)

    def __init__(self, bending_frequencies: tuple[float, float] | None = None) -> None:
        if bending_frequencies is not None:
            values = tuple(float(f) for f in bending_frequencies)
            if len(values) != 2 or not all(math.isfinite(f) and f > 0 for f in values):
                raise ValueError(
                    f"bending_frequencies={bending_frequencies!r}: valid are two frequencies "
                    "> 0 (flap, lag; first nonrotating cantilever frequencies per rev)"
                )
            self.bending_frequencies = values

    def __repr__(self) -> str:
        return f"{type(self).__name__}(bending_frequencies={self.bending_frequencies})"

    def __init_subclass__(cls, **kwargs) -> None:
        super().__init_subclass__(**kwargs)
        n = cls.modes
        cls.dof_names = (
            "beta",
            *(f"w_{j}" for j in range(1, n + 1)),
            "xi",
            *(f"v_{j}" for j in range(1, n + 1)),
        )
        cls.dof_kinds = ("flap",) * (n + 1) + ("lag",) * (n + 1)
        cls.parameter_names = (*cls.parameter_names, "K_bb", "K_bx", "K_xx", "C_b", "C_x")

    # ------------------------------------------------------------------ kinematics
    def root_hinge(self, params, pitch=0.0) -> RootHinge:
        """The rigid blade's hinge, springs and dampers (the bending outboard of it)."""
        return RootHinge.of(self, params, pitch)

    def flap_angle_weights(self, params) -> np.ndarray:
        """The hinge's flap angle beta (the coordinate ``beta``)."""
        return BladeModel.flap_angle_weights(self, params)

    def lag_angle_weights(self, params) -> np.ndarray:
        """The hinge's lead angle xi (the coordinate ``xi``), not the tip deflection."""
        return BladeModel.lag_angle_weights(self, params)

    def _split(self, q):
        n = self.modes
        return q[0], q[n + 1], [*q[1 : n + 1], *q[n + 2 :]]

    def _hinge(self, q):
        from rotorbody.model.kinematics import rot_y, rot_z

        beta, xi, _ = self._split(q)
        return rot_z(xi.q) * rot_y(-beta.q)

    def attachment_point(self, q, p, station):
        import sympy as sp

        _, _, bending = self._split(q)
        v, w, _, _, short = self._deflections(bending, station, p)
        return sp.Matrix([p["e"], 0, 0]) + self._hinge(q) * sp.Matrix([station - short, v, w])

    def section_axes(self, q, p, station):
        from rotorbody.model.kinematics import rot_y, rot_z

        _, _, bending = self._split(q)
        _, _, dv, dw, _ = self._deflections(bending, station)
        return self._hinge(q) * rot_z(dv) * rot_y(-dw)

    def potential_energy(self, q, p):
        beta, xi, bending = self._split(q)
        b, x = beta.q, xi.q
        springs = (p["K_bb"] * b**2 + 2 * p["K_bx"] * b * x + p["K_xx"] * x**2) / 2
        return springs + super().potential_energy(bending, p)

    def dissipation(self, q, p):
        beta, xi, _ = self._split(q)
        return (p["C_b"] * beta.qd**2 + p["C_x"] * xi.qd**2) / 2

    # ------------------------------------------------------------------ numbers
    def parameter_values(self, params, pitch=0.0):
        if params.lag_damper is not None:
            raise ParameterError(
                "lag_damper",
                params.lag_damper,
                "None for the hinged elastic blade (use lag_damping)",
            )
        n, e = self.modes, params.hinge_offset
        ei_f, ei_l, k_flap, k_lag = hinged_calibration(
            n,
            e,
            params.flap_frequency,
            params.lag_frequency,
            self.bending_frequencies,
            self.properties,
        )
        clamped = ritz_matrices(n, e, self.properties)
        flap, lag = ei_f * clamped.flap_bending, ei_l * clamped.lag_bending
        undamped = np.zeros_like(flap)  # no structural damping in bending
        k_bb, k_bx, k_xx = root_stiffness_matrix(k_flap, k_lag, params.flap_lag_coupling, pitch)
        values = (
            *self.beam_values(params, pitch, flap, lag, undamped, undamped),
            k_bb,
            k_bx,
            k_xx,
            2.0 * params.flap_damping * math.sqrt(k_flap),
            2.0 * params.lag_damping * math.sqrt(k_lag),
        )
        return dict(zip(self.parameter_names, values, strict=True))


@cache
def hinged_variant(modes: int) -> type[ElasticHingedBlade]:
    """The registered hinged elastic blade with ``modes`` bending modes each way (1..6)."""
    if not isinstance(modes, int) or not 1 <= modes <= 6:
        raise ValueError(f"hinged elastic blade modes={modes!r}: valid is an integer 1..6")
    name = "elastic-hinged" if modes == 1 else f"elastic-hinged-{modes}"
    return register_variant(ElasticHingedBlade, name, modes)


ElasticHingedBlade1 = hinged_variant(1)  # "elastic-hinged"; the contract test runs over it


@register_family("elastic-hinged")
def _family(suffix: str) -> type[ElasticHingedBlade] | None:
    """``elastic-hinged-N``: the hinged blade with N bending modes each way."""
    return hinged_variant(int(suffix)) if suffix.isdigit() else None
