"""The paper's blade: rigid, flap and lag about a coincident hinge at offset e.

Kinematics (docs/conventions.md, Geometry and kinematics): in the blade root frame (x radial at
the blade's azimuth, z up the shaft) the hinge is at ``(e, 0, 0)`` and the blade's unit span
vector is
``u = Rz(xi) Ry(-beta) (1, 0, 0) = (cos beta cos xi, cos beta sin xi, sin beta)``: lag xi first
(positive lead, the direction of rotation), then flap beta (positive up).

Inertia: a slender rigid blade with mass M_b, first moment S and inertia I_b about the hinge has
kinetic energy ``T = (M_b |A'|^2 + 2 S A'.u' + I_b |u'|^2) / 2`` (A the hinge's inertial
position), exact for any spanwise mass distribution; per I_b Omega^2 the coefficients are
``M* = M_b R^2 / I_b``, ``S* = S R / I_b`` and 1. The uniform blade from hinge to tip has
``M* = 3 / (1 - e)^2`` and ``S* = 3 / (2 (1 - e))``.

Root springs: ``V = (K_bb beta^2 + 2 K_bx beta xi + K_xx xi^2) / 2`` with the stiffness matrix
of Ormiston & Hodges (NASA TN D-6753, 1972): hub springs (flexibility fraction 1 - R_e) in
series with blade springs rotated by the blade pitch theta (fraction R_e),
``C = (1 - R_e) diag(1/K_beta, 1/K_xi) + R_e Q^T diag(1/K_beta, 1/K_xi) Q``, ``K = C^-1``;
at theta = 0 or R_e = 0 it is ``diag(K_beta, K_xi)``. K_beta* = omega_beta0^2 - 1 - e S*,
K_xi* = omega_xi0^2 - e S*. Root dampers: ``D = (C_beta beta'^2 + C_xi xi'^2) / 2``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from rotorbody.model.blades.base import BladeModel, BladeParameters, RootHinge, register

if TYPE_CHECKING:
    import sympy as sp

    from rotorbody.model.kinematics import Coordinate, Frame

__all__ = ["RigidFlapLagBlade"]


@register
class RigidFlapLagBlade(BladeModel):
    """Rigid blade with flap beta and lag xi about a coincident hinge (the paper's model).

    The hinge carries root springs and dampers (Ormiston-Hodges structural flap-lag coupling at
    the blade pitch, ``flap_lag_coupling``); its parameters are the module's.

    Examples
    --------
    >>> from rotorbody.model.blades.rigid_flap_lag import RigidFlapLagBlade
    >>> from rotorbody.model.params import RotorBodyParameters

    The flap spring is the one the rotating flap frequency implies, K_beta* = omega_beta0^2 -
    1 - e S* (module docstring):

    >>> params = RotorBodyParameters(hinge_offset=0.05)
    >>> hinge = RigidFlapLagBlade().root_hinge(params)
    >>> e, s = params.hinge_offset, params.effective_blade_first_moment
    >>> implied = params.flap_frequency**2 - 1 - e * s
    >>> bool(abs(hinge.K_bb - implied) < 1e-15), (hinge.flap, hinge.lag)
    (True, (0, 1))
    """

    name = "rigid"
    dof_names = ("beta", "xi")
    dof_kinds = ("flap", "lag")
    parameter_names = ("e", "M_b", "S_b", "K_bb", "K_bx", "K_xx", "C_b", "C_x")

    @staticmethod
    def span_vector(q: Sequence[Coordinate]) -> sp.Matrix:
        """Unit span vector in the root frame, Rz(xi) Ry(-beta) x."""
        import sympy as sp

        beta, xi = q[0].q, q[1].q
        return sp.Matrix([sp.cos(beta) * sp.cos(xi), sp.cos(beta) * sp.sin(xi), sp.sin(beta)])

    def inertia(self, frame: Frame, q, p):
        import sympy as sp

        hinge = frame.position(sp.Matrix([p["e"], 0, 0]))
        span = frame.direction(self.span_vector(q))
        return [hinge, span], sp.Matrix([[p["M_b"], p["S_b"]], [p["S_b"], 1]])

    def potential_energy(self, q, p):
        beta, xi = q[0].q, q[1].q
        return (p["K_bb"] * beta**2 + 2 * p["K_bx"] * beta * xi + p["K_xx"] * xi**2) / 2

    def dissipation(self, q, p):
        return (p["C_b"] * q[0].qd ** 2 + p["C_x"] * q[1].qd ** 2) / 2

    def attachment_point(self, q, p, station):
        import sympy as sp

        return sp.Matrix([p["e"], 0, 0]) + station * self.span_vector(q)

    def section_axes(self, q, p, station):
        from rotorbody.model.kinematics import rot_y, rot_z

        return rot_z(q[1].q) * rot_y(-q[0].q)  # the span vector is its first column

    def root_hinge(self, params: BladeParameters, pitch=0.0) -> RootHinge:
        """The hinge's springs (Ormiston-Hodges at the pitch) and dampers."""
        return RootHinge.of(self, params, pitch)

    def parameter_values(self, params: BladeParameters, pitch=0.0):
        k_b, k_x = params.flap_root_stiffness, params.lag_root_stiffness
        k_bb, k_bx, k_xx = root_stiffness_matrix(k_b, k_x, params.flap_lag_coupling, pitch)
        values = (
            params.hinge_offset,
            params.effective_blade_mass,
            params.effective_blade_first_moment,
            k_bb,
            k_bx,
            k_xx,
            params.flap_root_damping,
            params.lag_root_damping,
        )
        return dict(zip(self.parameter_names, values, strict=True))


def root_stiffness_matrix(k_flap, k_lag, coupling, pitch):
    """Ormiston-Hodges root stiffness matrix (K_bb, K_bx, K_xx) for blade pitch ``pitch``.

    ``K = C^-1`` with ``C = (1 - R) D + R Q^T D Q``, ``D = diag(1/K_beta, 1/K_xi)`` and ``Q`` the
    rotation by the pitch angle; in closed form, with ``d = K_beta - K_xi`` and
    ``s, c = sin, cos(theta)``::

        Delta = K_beta K_xi + R (1 - R) d^2 s^2
        K_bb = K_beta K_xi (K_beta - R d s^2) / Delta
        K_bx = -K_beta K_xi R d s c / Delta
        K_xx = K_beta K_xi (K_xi + R d s^2) / Delta

    Without coupling (R = 0, or theta = 0) it is ``diag(K_beta, K_xi)`` exactly, also for a
    zero spring (an articulated hinge).
    """
    pitch = np.asarray(pitch, dtype=float)
    s, c = np.sin(pitch), np.cos(pitch)
    d = k_flap - k_lag
    if coupling == 0.0 or not np.any(s):
        zero = np.zeros_like(pitch)
        return k_flap + zero, zero, k_lag + zero
    if coupling == 1.0:  # all flexibility outboard: K = Q^T diag(K_beta, K_xi) Q, no inverse
        return k_flap - d * s**2, -d * s * c, k_lag + d * s**2
    product = k_flap * k_lag
    delta = product + coupling * (1.0 - coupling) * d**2 * s**2
    if np.any(delta == 0.0):
        raise ValueError(
            "flap_lag_coupling with a zero root spring: the series hub/blade springs of "
            "Ormiston & Hodges are undefined (use flap_lag_coupling = 0 or 1 with a zero spring)"
        )
    k_bb = product * (k_flap - coupling * d * s**2) / delta
    k_bx = -product * coupling * d * s * c / delta
    k_xx = product * (k_lag + coupling * d * s**2) / delta
    return k_bb, k_bx, k_xx
