"""Loads of a trimmed periodic state: root moments, element force, lag moment along the span.

Normalisation (docs/conventions.md): moments per I_b Omega^2; the interblade element force per
rho pi R^4 Omega^2 (the paper's) = (a sigma / (Nb gamma)) times the force per I_b Omega^2 / R.

* Root moments of blade k (the rigid blade's hinge springs and dampers, Ormiston-Hodges
  coupling at the blade's control pitch included): ``M_beta = K_bb beta + K_bx xi + C_beta beta'``,
  ``M_xi = K_bx beta + K_xx xi + C_xi xi'``; a clamped elastic blade's are its root bending
  moments by force summation (:func:`bending_moments` at the root).
* Element k (blades k and k + 1): ``F = K_IB (L - L0) + C_IB L'`` on the exact pin distance,
  positive in tension.
* Flap and lag bending moments at distance x0 from the hinge, by force summation over the
  blade outboard of x0 (uniform blade, mass M_b / (1 - e) per unit length): the moment about
  the section at x0 of the aerodynamic forces, the inertial forces -m a (accelerations by
  spectral differentiation of the periodic section velocities) and, outboard of the pins, the
  two element forces, resolved on the section's normal axis (lag, in-plane bending) and on
  minus its lead axis (flap). At the rigid blade's hinges the flap axis is the flap hinge's;
  the lag hinge turns about the shaft, the root section's normal tilted by beta, so the lag
  hinge moment is ``sin(beta) M_span + cos(beta) M_normal`` (:func:`section_moments`):
  tests/test_trim.py checks both to 1e-10 in hover.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from rotorbody.aero.aeroelastic_system import AeroelasticSystem
from rotorbody.aero.strip_theory import section_forces, span_quadrature
from rotorbody.numerics.periodic import TrigonometricInterpolant
from rotorbody.trim.state import Trim, system_of, trim_section_air

if TYPE_CHECKING:
    import xarray as xr


__all__ = ["RotorLoads", "bending_moments", "root_loads"]


@dataclass(frozen=True)
class RotorLoads:
    """Loads over one revolution (blade 1 and element 1 unless stated), paper normalisation.

    Parameters
    ----------
    azimuth : ndarray, (N,)
        psi of blade 1, rad, one period.
    flap_angle, lag_angle : ndarray, (N, Nb)
        Every blade's flap and lead angle (rad; a clamped blade's tip deflection per length).
    flap_root_moment, lag_root_moment : ndarray, (N,)
        Blade 1's root moments per I_b Omega^2.
    interblade_force : ndarray, (N,)
        Element 1's (blades 1-2) force per rho pi R^4 Omega^2, tension positive.
    trim : Trim
        The trim the loads were computed about (its parameters and settings).

    Examples
    --------
    >>> import rotorbody as rb
    >>> loads = rb.analysis.loads(rb.RotorBodyParameters(advance_ratio=0.2))
    >>> loads.to_xarray()["flap_root_moment"].dims
    ('azimuth',)
    """

    azimuth: np.ndarray
    flap_angle: np.ndarray
    lag_angle: np.ndarray
    flap_root_moment: np.ndarray
    lag_root_moment: np.ndarray
    interblade_force: np.ndarray
    trim: Trim | None = None

    def to_dict(self) -> dict:
        """What ``rotorbody loads --json`` prints.

        Returns
        -------
        dict
            The parameters, the condition and the arrays over the azimuth, in plain JSON types.
        """
        head = {}
        if self.trim is not None:
            trim = self.trim
            head = {
                "parameters": trim.params.as_dict(),
                "condition": trim.condition,
                "settings": trim.settings.to_dict(),
            }
        return {
            **head,
            "azimuth": self.azimuth.tolist(),
            "flap_root_moment": self.flap_root_moment.tolist(),
            "lag_root_moment": self.lag_root_moment.tolist(),
            "interblade_force": self.interblade_force.tolist(),
            "flap_angle": self.flap_angle.tolist(),
            "lag_angle": self.lag_angle.tolist(),
        }

    def to_xarray(self) -> xr.Dataset:
        """The loads as an ``xarray.Dataset`` over the azimuth (and the blade for the angles).

        Returns
        -------
        xarray.Dataset
            Units and descriptions in attrs, the trim's parameters and settings as JSON.
        """
        import json

        import xarray as xr

        attrs = {}
        if self.trim is not None:
            attrs = {
                "parameters": json.dumps(self.trim.params.as_dict()),
                "settings": json.dumps(self.trim.settings.to_dict()),
            }
        blade = np.arange(1, self.flap_angle.shape[1] + 1)
        return xr.Dataset(
            {
                "flap_root_moment": (
                    "azimuth",
                    self.flap_root_moment,
                    {
                        "units": "I_b Omega^2",
                        "long_name": "flap root moment about the flap hinge axis, up > 0",
                        "description": "blade 1",
                    },
                ),
                "lag_root_moment": (
                    "azimuth",
                    self.lag_root_moment,
                    {
                        "units": "I_b Omega^2",
                        "long_name": "lag root moment about the lag hinge axis (the shaft's, "
                        "the rigid blade; a clamped blade's: its root section's normal), "
                        "lead > 0",
                        "description": "blade 1",
                    },
                ),
                "interblade_force": (
                    "azimuth",
                    self.interblade_force,
                    {
                        "units": "rho pi R^4 Omega^2",
                        "description": "element 1 (blades 1-2), tension > 0",
                    },
                ),
                "flap_angle": (("azimuth", "blade"), self.flap_angle, {"units": "rad"}),
                "lag_angle": (
                    ("azimuth", "blade"),
                    self.lag_angle,
                    {"units": "rad", "description": "lead positive"},
                ),
            },
            coords={
                "azimuth": (
                    "azimuth",
                    self.azimuth,
                    {"units": "rad", "description": "psi of blade 1"},
                ),
                "blade": blade,
            },
            attrs=attrs,
        )


def root_loads(trim: Trim) -> RotorLoads:
    """Root moments and the element force over the trimmed revolution (module docstring).

    At a root hinge its springs and dampers at blade 1's control pitch (the blade model's
    :meth:`~rotorbody.model.blades.base.BladeModel.root_hinge`), else the root bending moments
    by force summation.

    Parameters
    ----------
    trim : Trim
        A trim (hover or propulsive) with aerodynamics, any inflow model.

    Returns
    -------
    RotorLoads
        Over the trim's samples.

    Examples
    --------
    >>> import rotorbody as rb
    >>> from rotorbody.loads import root_loads
    >>> loads = root_loads(rb.analysis.trim(rb.RotorBodyParameters(advance_ratio=0.2), "air"))
    >>> loads.azimuth.shape, loads.flap_angle.shape
    ((24,), (24, 3))
    """
    system = system_of(trim)
    s = system.structure
    p, model = trim.params, s.model
    nb, nd = s.n_blades, s.blade_dofs
    # the root springs at blade 1's control pitch over the revolution (R_e turns them)
    pitch = system.structural_pitch(trim.azimuth, trim.controls)[:, 0]
    hinge = model.root_hinge(p.blade(1), pitch)
    blades = trim.q[:, : nb * nd].reshape(-1, nb, nd)
    if hinge is not None:
        beta, xi = blades[..., hinge.flap], blades[..., hinge.lag]
        beta_d, xi_d = trim.qd[:, hinge.flap], trim.qd[:, hinge.lag]
        flap = hinge.K_bb * beta[:, 0] + hinge.K_bx * xi[:, 0] + hinge.C_b * beta_d
        lag = hinge.K_bx * beta[:, 0] + hinge.K_xx * xi[:, 0] + hinge.C_x * xi_d
    else:
        # a clamped blade: its root bending moments by force summation (the modal, curvature,
        # method converges far slower: off by 86 % and 36 % of the summed lag moment's peak
        # with 1 and 2 modes each way); the angles are the tip deflections per blade length
        flap, lag = bending_moments(trim, np.array([0.0]), span_points=24)
        flap, lag = flap[:, 0], lag[:, 0]
        beta = blades @ model.flap_angle_weights(p)
        xi = blades @ model.lag_angle_weights(p)
    force = element_force(system, trim)[:, 0] * p.lift_slope * p.solidity / (nb * p.lock_number)
    psi = p.rotor_speed * trim.azimuth
    return RotorLoads(psi, beta, xi, flap, lag, force, trim)


def element_force(system: AeroelasticSystem, trim: Trim) -> np.ndarray:
    """Axial force of every element (tension > 0), (N, elements), per I_b Omega^2 / R: the
    element law's (:meth:`rotorbody.model.elements.base.ElementModel.force`) at each
    element's stretch and rate, with each element's own parameters."""
    stretch, rate = element_motion(system, trim.azimuth, trim.q, trim.qd)
    return element_law_force(system, stretch, rate)


def element_motion(system: AeroelasticSystem, azimuth, q, qd) -> tuple[np.ndarray, np.ndarray]:
    """Each element's stretch L - L0 (per R) and rate L' (per Omega R), (N, elements), at the
    rotor azimuths ``azimuth`` (N,) and the states q, qd (N, n): from the exact kinematics of
    the pins (:meth:`rotorbody.aero.sections.BladeSections.stations`)."""
    p = system.params
    pos, vel = system.sections.stations(azimuth, q, qd, p.interblade_attachment)  # (N, Nb, 3)
    first = np.arange(p.n_elements)
    second = (first + 1) % p.n_blades
    d = pos[:, first] - pos[:, second]
    dv = vel[:, first] - vel[:, second]
    length = np.linalg.norm(d, axis=-1)
    return length - p.interblade_length, np.sum(d * dv, axis=-1) / length


def element_law_force(system: AeroelasticSystem, stretch, rate) -> np.ndarray:
    """The element law's axial force (tension > 0, per I_b Omega^2 / R) at the stretches and
    rates (..., elements), each element with its own parameters."""
    p = system.params
    law = system.structure.element_law  # the force of the derivation's law, evaluated
    values = [law.parameter_values(p.element(k + 1)) for k in range(p.n_elements)]
    columns = {name: np.array([v[name] for v in values]) for name in law.parameter_names}
    return law.force(stretch, rate, columns, p.interblade_attachment, np)


def lag_moment_distribution(
    trim: Trim, stations: np.ndarray, blade: int = 1, span_points: int = 24
) -> np.ndarray:
    """Lag (in-plane) bending moment of one blade at distances ``stations`` from the hinge,
    (N, stations), per I_b Omega^2, by force summation (module docstring)."""
    return bending_moments(trim, stations, blade, span_points)[1]


def bending_moments(
    trim: Trim, stations: np.ndarray, blade: int = 1, span_points: int = 24
) -> tuple[np.ndarray, np.ndarray]:
    """Flap and lag bending moments of one blade by force summation (module docstring).

    The moment of the loads outboard of the section resolved on the section's normal axis (lag,
    positive leading) and on minus its lead axis (flap, positive up: a hinge's K beta). The axes
    are the section's, flapped and lagged with it. At a rigid blade's hinges the flap axis is
    the flap hinge's, but the lag hinge turns about the shaft (the blade's rotation is R_z(xi)
    R_y(-beta)), which is the section's normal tilted by beta: the hinge's spring moment is
    ``sin(beta) M_span + cos(beta) M_normal`` of :func:`section_moments`; where the moment
    about the span is nil the normal component is that moment over cos(beta): 0.37 % more at
    the hover coning 0.086 (docs/flight.md, "Moments and their axes").

    Parameters
    ----------
    trim : Trim
        The trim.
    stations : ndarray
        Distances from the hinge, per R.
    blade : int, default 1
        The blade, 1-based.
    span_points : int, default 24
        Quadrature points of the outboard loads.

    Returns
    -------
    tuple of ndarray
        The flap and lag moments, each (N, stations), per I_b Omega^2.

    Examples
    --------
    >>> import numpy as np
    >>> import rotorbody as rb
    >>> from rotorbody.loads import bending_moments
    >>> trim = rb.analysis.trim(rb.RotorBodyParameters(advance_ratio=0.2), "air")
    >>> flap, lag = bending_moments(trim, np.array([0.0, 0.5]))
    >>> flap.shape
    (24, 2)
    """
    moment, axes = section_moments(trim, stations, blade, span_points)
    lag = np.sum(moment * axes[..., 2], axis=-1)
    flap = -np.sum(moment * axes[..., 1], axis=-1)
    return flap, lag


def section_moments(
    trim: Trim, stations: np.ndarray, blade: int = 1, span_points: int = 24
) -> tuple[np.ndarray, np.ndarray]:
    """The moment of the loads outboard of each station about the section's centre, and the
    section's axes: ``(moment (N, stations, 3), axes (N, stations, 3, 3))``, inertial
    components per I_b Omega^2, the axes' columns span, lead, normal (module docstring:
    aerodynamic, inertial and element forces; the uniform blade, any inflow model)."""
    p = trim.params
    if p.blade_mass is not None or p.blade_first_moment is not None:
        raise ValueError("the spanwise moment needs the uniform blade (blade_mass=None)")
    system = system_of(trim)
    k = blade - 1
    quad = span_quadrature(span_points, p.hinge_offset)
    tau = trim.azimuth
    positions, velocities = [], []
    for x in quad.stations:
        pos, vel = system.sections.stations(tau, trim.q, trim.qd, float(x))
        positions.append(pos[:, k])
        velocities.append(vel[:, k])
    pos, vel = np.stack(positions, axis=1), np.stack(velocities, axis=1)  # (N, P, 3)
    acc = TrigonometricInterpolant.through(vel, p.rotor_speed).derivative(tau)  # spectral
    mass = p.effective_blade_mass / (1.0 - p.hinge_offset)
    aero = _aero_forces(system, trim, quad, k)  # (N, P, 3) per I_b Omega^2 / R^2 per length
    load = aero - mass * acc
    # the section axes at each station x0 and the element pins
    h = p.interblade_attachment
    pin, _ = system.sections.stations(tau, trim.q, trim.qd, h)
    force = element_force(system, trim)  # (N, elements)
    moments = np.zeros((tau.size, len(stations), 3))
    frames = np.zeros((tau.size, len(stations), 3, 3))
    for j, x0 in enumerate(stations):
        origin, _ = system.sections.stations(tau, trim.q, trim.qd, float(x0))
        origin = origin[:, k]
        axes = _section_axes(system, trim, float(x0), k)
        outboard = quad.stations >= x0
        lever = pos[:, outboard] - origin[:, None]
        moment = np.einsum("npi,p->ni", np.cross(lever, load[:, outboard]), quad.weights[outboard])
        if h >= x0:
            moment += _element_moment(system, trim, pin, force, k, origin)
        moments[:, j], frames[:, j] = moment, axes
    return moments, frames


def _element_moment(system, trim, pin, force, k, origin):
    """Moment about ``origin`` of the element forces on blade k's pin."""
    p = trim.params
    nb = p.n_blades
    total = np.zeros((pin.shape[0], 3))
    for e in range(p.n_elements):
        a, b = e, (e + 1) % nb
        if k not in (a, b):
            continue
        other = b if k == a else a
        direction = pin[:, other] - pin[:, k]
        direction = direction / np.linalg.norm(direction, axis=-1, keepdims=True)
        f = force[:, e, None] * direction  # tension pulls the pin toward the other blade
        total += np.cross(pin[:, k] - origin, f)
    return total


def _section_axes(system, trim, x0, k):
    """The section's axes (before pitch) at x0 of blade k, (N, 3, 3), columns span, lead,
    normal: [..., 1] is the lead axis, [..., 2] the normal (each (N, 3))."""
    _, axes, *_ = system.sections.state(trim.azimuth, trim.q, trim.qd, x0)
    return axes[:, k, 0]


def _aero_forces(system, trim, quad, k):
    """Aerodynamic force per unit length on blade k at the quadrature stations, (N, P, 3),
    per I_b Omega^2 / R^2 (gamma times the sectional force)."""
    p = trim.params
    kinematics, air, theta = trim_section_air(trim, quad.stations, quad.radius)
    _, axes, velocity, _, _ = kinematics
    force, _ = section_forces(
        axes[:, k], velocity[:, k], air[:, k], theta[:, k], p.drag_coefficient / p.lift_slope
    )
    return p.lock_number * force
