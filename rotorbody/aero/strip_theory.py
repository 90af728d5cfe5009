"""Sectional aerodynamics: linear, incompressible, quasi-steady thin-airfoil strip theory.

A function of one blade section's kinematic state, so that the analytic and the multibody
models apply the same loads. Per unit span and per rho a c (Omega R)^2 (velocities per
Omega R), with the air velocity relative to the section resolved on the section axes before
pitch (span e_r, lead e_t in the direction of rotation, normal e_n):

    U_T = -(w . e_t),   U_P = -(w . e_n),   w = v_air - v_section

(U_P > 0 for air flowing down through the disk). With s = sign(U_T) the circulatory lift and
the section force are (Johnson, *Helicopter Theory*, 1980, secs. 5.2 and 5.5; reverse flow by
``|U_T|``, so that on the retreating side where U_T < 0 the flow meets the trailing edge and a
positive pitch gives negative lift)::

    l   = |U_T| (theta U_T - U_P) / 2
    F   = (theta U_T - U_P) (|U_T| e_n - s U_P e_t) / 2          lift, normal to the wind
        - (C_d0 / a) |U_T| (U_T e_t + U_P e_n) / 2               profile drag, along it

Generalised forces follow from virtual work, ``Q_k = gamma int F . dv/dq'_k dx`` over the
span (x from the hinge to the tip), by Gauss-Legendre quadrature: per I_b Omega^2, since
rho a c (Omega R)^2 R^2 = gamma I_b Omega^2. The sign is taken on the real part, so the
complex step differentiates these loads exactly.

Blade pitch ``theta = theta_0 + theta_1c cos psi + theta_1s sin psi`` (rad, :class:`Controls`)
plus the pitch-lag coupling's K_pxi times the lead angle; air velocity at a section (inertial,
per Omega R): the free stream (mu, 0, 0) (flying toward -x, docs/conventions.md, Geometry and
kinematics) and the induced inflow lambda(r, psi) down the shaft. Thrust coefficient
``C_T = (a sigma / Nb) sum_blades int F . z_shaft dx``.

Evaluated numerically (not in the symbolic derivation): the loads need reverse flow (a sign),
any inflow model and quadrature; the exact section kinematics come from generated code
(:func:`rotorbody.model.derive.section_kinematics`), so only the force evaluation is numerical.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Controls:
    """Blade pitch theta = collective + cos_cyclic cos psi + sin_cyclic sin psi, rad."""

    collective: float = 0.0
    cos_cyclic: float = 0.0
    sin_cyclic: float = 0.0

    def to_dict(self) -> dict:
        return {
            "collective": float(self.collective),
            "cos_cyclic": float(self.cos_cyclic),
            "sin_cyclic": float(self.sin_cyclic),
        }


def control_pitch(controls: Controls, psi) -> np.ndarray:
    """theta = theta_0 + theta_1c cos psi + theta_1s sin psi at the blade azimuths psi
    (..., Nb); the controls' own axes (a batch) lead."""
    return (
        np.asarray(controls.collective)[..., None]
        + np.asarray(controls.cos_cyclic)[..., None] * np.cos(psi)
        + np.asarray(controls.sin_cyclic)[..., None] * np.sin(psi)
    )


@dataclass(frozen=True)
class SpanQuadrature:
    """Gauss-Legendre points on the blade, x in [0, 1 - e] from the hinge.

    ``radius`` = e + x is the section's distance from the shaft (per R).
    """

    stations: np.ndarray
    weights: np.ndarray
    radius: np.ndarray


def span_quadrature(points: int, hinge_offset: float) -> SpanQuadrature:
    """``points`` Gauss-Legendre points over the blade from the hinge to the tip."""
    if isinstance(points, bool) or int(points) != points or points < 1:
        raise ValueError(f"span_points={points!r} is invalid: valid range is an integer >= 1")
    nodes, weights = np.polynomial.legendre.leggauss(int(points))
    length = 1.0 - hinge_offset
    x = 0.5 * length * (nodes + 1.0)
    return SpanQuadrature(x, 0.5 * length * weights, hinge_offset + x)


def _sign(u):
    return np.where(np.real(u) >= 0.0, 1.0, -1.0)


def section_velocities(relative_air, axes):
    """(U_T, U_P, U_R) from the air velocity relative to the section and the section axes.

    ``relative_air`` (..., 3) inertial; ``axes`` (..., 3, 3) with columns span, lead, normal.
    """
    components = (relative_air[..., None, :] @ axes)[..., 0, :]  # on span, lead, normal
    return -components[..., 1], -components[..., 2], components[..., 0]


def sectional_force(u_t, u_p, pitch, drag_ratio, sign=None):
    """Force components (lead, normal) and circulatory lift per rho a c (Omega R)^2.

    ``drag_ratio`` = C_d0 / a. Returns ``(f_lead, f_normal, lift)``; f_lead < 0 opposes
    the rotation. ``sign``: the side of the reverse-flow boundary each section is taken on,
    +1 (U_T >= 0) or -1, broadcasting against ``u_t``; by default sign(U_T). Held through an
    integrator's step, it makes the force smooth there: at U_T = 0 the lead force jumps by
    U_P^2 in size (the time simulation's switching, :mod:`rotorbody.numerics.switching`).
    """
    s = _sign(u_t) if sign is None else sign
    abs_t = s * u_t
    a = pitch * u_t - u_p
    lift = 0.5 * abs_t * a
    f_normal = 0.5 * a * abs_t - 0.5 * drag_ratio * abs_t * u_p
    f_lead = -0.5 * a * s * u_p - 0.5 * drag_ratio * abs_t * u_t
    return f_lead, f_normal, lift


def air_velocity(advance_ratio: float, inflow, shaft) -> np.ndarray:
    """The air at the sections, inertial per Omega R: the free stream (mu, 0, 0) less the
    induced inflow ``inflow`` (positive down the shaft) along the shaft direction ``shaft``
    (broadcast to the inflow's axes and a last axis of 3)."""
    free = np.zeros((*np.shape(advance_ratio), 3))  # an array of advance ratios: a stack
    free[..., 0] = advance_ratio
    return free - inflow[..., None] * shaft


def section_forces(axes, velocity, air, pitch, drag_ratio, sign=None):
    """The sectional force vectors (inertial, per rho a c (Omega R)^2, (..., P, 3)) and the
    circulatory lift (..., P) of sections with ``axes`` moving at ``velocity`` in ``air``
    (``sign``: as :func:`sectional_force`'s)."""
    u_t, u_p, _ = section_velocities(air - velocity, axes)
    f_lead, f_normal, lift = sectional_force(u_t, u_p, pitch, drag_ratio, sign)
    force = f_lead[..., None] * axes[..., :, 1] + f_normal[..., None] * axes[..., :, 2]
    return force, lift


def generalized_forces(
    axes, velocity, partial, air, pitch, drag_ratio, weights, lock_number, sign=None
):
    """Generalised aerodynamic forces of one blade by virtual work, and the sectional lift.

    Parameters
    ----------
    axes : (..., P, 3, 3)
        Section axes (columns span, lead, normal) at the P quadrature points.
    velocity : (..., P, 3)
        Section velocities (inertial, per Omega R).
    partial : (..., P, K, 3)
        Partial velocities d v / d q'_k of the K coordinates.
    air : (..., P, 3)
        Air velocity at the sections (free stream and inflow), inertial.
    pitch : (..., P)
        Blade pitch theta at the sections (rad).
    drag_ratio : float
        C_d0 / a.
    weights : (P,)
        Quadrature weights over the span.
    lock_number : float
        gamma.
    sign : (..., P), optional
        The sections' side of the reverse-flow boundary (:func:`sectional_force`).

    Returns
    -------
    forces : (..., K)
        Q_k per I_b Omega^2.
    lift : (..., P)
        Circulatory lift per rho a c (Omega R)^2 (for the inflow's pressure coefficients).
    section_force : (..., P, 3)
        The sectional force vectors, inertial, per rho a c (Omega R)^2 (for hub loads).
    """
    force, lift = section_forces(axes, velocity, air, pitch, drag_ratio, sign)
    work = (partial @ force[..., None])[..., 0]  # (..., P, K)
    return lock_number * (work.swapaxes(-1, -2) @ weights), lift, force


@dataclass(frozen=True)
class BladeLoads:
    """The aerodynamic loads of each blade apart (before the sums over the blades).

    Attributes
    ----------
    generalized : ndarray, (..., Nb, K)
        Generalised forces per I_b Omega^2 in the section kinematics' coordinates.
    lift : ndarray, (..., Nb, P)
        Circulatory lift L / (rho Omega^2 R^3) at the quadrature points (the inflow's input).
    thrust : ndarray, (..., Nb)
        Each blade's C_T, the force along the shaft.
    rotor_force : ndarray, (..., Nb, 3)
        Each blade's force coefficients, inertial axes, per rho pi R^2 (Omega R)^2.
    """

    generalized: np.ndarray
    lift: np.ndarray
    thrust: np.ndarray
    rotor_force: np.ndarray


def blade_loads(params, quadrature, kinematics, air, pitch, shaft, sign=None):
    """The loads of every blade from its section kinematics (module docstring).

    ``kinematics``: ``(psi, axes, velocity, partial, position)`` of the sections (as
    :meth:`rotorbody.aero.sections.BladeSections.state`); ``air`` the air's velocity at the sections
    (..., Nb, P, 3) and ``pitch`` the blade pitch there (..., Nb, P), from the section chain
    (:meth:`rotorbody.aero.aeroelastic_system.AeroelasticSystem.section_air`); ``shaft`` the shaft
    direction (..., 3); ``sign`` (..., Nb, P) the sections' side of the reverse-flow boundary
    (:func:`sectional_force`). Returns :class:`BladeLoads`.
    """
    p, nb = params, params.n_blades
    _, axes, velocity, partial, _ = kinematics
    forces, lift, section_force = generalized_forces(
        axes,
        velocity,
        partial,
        air,
        pitch,
        p.drag_coefficient / p.lift_slope,
        quadrature.weights,
        p.lock_number,
        sign,
    )
    w = quadrature.weights
    force = p.lift_slope * p.solidity / nb * np.einsum("...bpi,p->...bi", section_force, w)
    thrust = np.sum(force * shaft[..., None, :], axis=-1)
    lbar = p.lift_slope * math.pi * p.solidity / nb * lift  # L / (rho Omega^2 R^3)
    return BladeLoads(forces, lbar, thrust, force)
