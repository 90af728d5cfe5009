"""Loads of a trimmed periodic state: root moments, element force, lag moment along the span.

Normalisation (CONVENTIONS.md): moments per I_b Omega^2; the interblade element force per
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
  minus its lead axis (flap). At a hinge they equal the hinge moments, which
  tests/test_trim.py checks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from analytic.aerodynamics import section_velocities, sectional_force, span_quadrature
from analytic.aeroelastic import AeroelasticSystem
from analytic.trim import PeriodicTrim


@dataclass(frozen=True)
class RotorLoads:
    """Loads over one revolution (blade 1 and element 1 unless stated), paper normalisation."""

    azimuth: np.ndarray  # psi of blade 1, rad, one period
    flap_angle: np.ndarray  # (N, Nb)
    lag_angle: np.ndarray  # (N, Nb)
    flap_root_moment: np.ndarray  # (N,), per I_b Omega^2
    lag_root_moment: np.ndarray  # (N,)
    interblade_force: np.ndarray  # (N,), F / (rho pi R^4 Omega^2), element 1 (blades 1-2)

    def to_dict(self) -> dict:
        return {
            "azimuth": self.azimuth.tolist(),
            "flap_root_moment": self.flap_root_moment.tolist(),
            "lag_root_moment": self.lag_root_moment.tolist(),
            "interblade_force": self.interblade_force.tolist(),
            "flap_angle": self.flap_angle.tolist(),
            "lag_angle": self.lag_angle.tolist(),
        }


def _system(trim: PeriodicTrim) -> AeroelasticSystem:
    return AeroelasticSystem(trim.params, trim.condition, ordering=trim.ordering)


def root_loads(trim: PeriodicTrim) -> RotorLoads:
    """Root moments and the element force over the trimmed revolution."""
    system = _system(trim)
    s = system.structure
    p = trim.params
    nb, nd = s.n_blades, s.blade_dofs
    names, model = s.model.dof_names, s.model
    if {"beta", "xi"} <= set(names) and "K_bb" in model.parameter_names:
        # the root springs at blade 1's control pitch over the revolution (R_e turns them)
        pitch = system.structural_pitch(trim.azimuth, trim.controls)[:, 0]
        values = s._values(p.blade(1), model, pitch)
        k_b, k_bx, k_x, c_b, c_x = (values[n] for n in ("K_bb", "K_bx", "K_xx", "C_b", "C_x"))
        ib, ix = names.index("beta"), names.index("xi")
        beta, xi = trim.q[:, ib : nb * nd : nd], trim.q[:, ix : nb * nd : nd]
        beta_d, xi_d = trim.qd[:, ib], trim.qd[:, ix]
        flap = k_b * beta[:, 0] + k_bx * xi[:, 0] + c_b * beta_d
        lag = k_bx * beta[:, 0] + k_x * xi[:, 0] + c_x * xi_d
    elif "xi" not in names and hasattr(model, "lag_angle_weights"):
        # a clamped blade: its root bending moments by force summation (the modal, curvature,
        # method converges far slower: off by 86 % and 36 % of the summed lag moment's peak
        # with 1 and 2 modes each way); the angles are the tip deflections per blade length
        flap, lag = bending_moments(trim, np.array([0.0]), span_points=24)
        flap, lag = flap[:, 0], lag[:, 0]
        lag_weights = model.lag_angle_weights(p)
        flap_weights = np.roll(lag_weights, -nd // 2)  # w_j before v_j, the same shapes
        blades = trim.q[:, : nb * nd].reshape(-1, nb, nd)
        beta, xi = blades @ flap_weights, blades @ lag_weights
    else:
        raise ValueError(
            f"root_loads needs a blade with a root hinge and springs (rigid, elastic-hinged) "
            f"or a clamped root with lag_angle_weights (elastic), not {model.name!r}"
        )
    force = element_force(system, trim)[:, 0] * p.lift_slope * p.solidity / (nb * p.lock_number)
    psi = p.rotor_speed * trim.azimuth
    return RotorLoads(psi, beta, xi, flap, lag, force)


def element_force(system: AeroelasticSystem, trim: PeriodicTrim) -> np.ndarray:
    """Axial force of every element (tension > 0), (N, elements), per I_b Omega^2 / R."""
    p = trim.params
    h = p.interblade_attachment
    pos, vel = system.stations(trim.azimuth, trim.q, trim.qd, h)  # (N, Nb, 3)
    first = np.arange(p.n_elements)
    second = (first + 1) % p.n_blades
    d = pos[:, first] - pos[:, second]
    dv = vel[:, first] - vel[:, second]
    length = np.linalg.norm(d, axis=-1)
    rate = np.sum(d * dv, axis=-1) / length
    k = p.interblade_stiffness**2 / h**2
    c = p.interblade_damping_coefficient / h**2
    return k * (length - p.interblade_length) + c * rate


def lag_moment_distribution(
    trim: PeriodicTrim, stations: np.ndarray, blade: int = 1, span_points: int = 24
) -> np.ndarray:
    """Lag (in-plane) bending moment of one blade at distances ``stations`` from the hinge,
    (N, stations), per I_b Omega^2, by force summation (module docstring)."""
    return bending_moments(trim, stations, blade, span_points)[1]


def bending_moments(
    trim: PeriodicTrim, stations: np.ndarray, blade: int = 1, span_points: int = 24
) -> tuple[np.ndarray, np.ndarray]:
    """Flap and lag bending moments of one blade at distances ``stations`` from the hinge,
    each (N, stations), per I_b Omega^2, by force summation (module docstring): the moment
    of the loads outboard of the section resolved on the section's normal axis (lag, positive
    leading) and on minus its lead axis (flap, positive up: a hinge's K beta)."""
    p = trim.params
    if p.blade_mass is not None or p.blade_first_moment is not None:
        raise ValueError("the spanwise moment needs the uniform blade (blade_mass=None)")
    system = _system(trim)
    if system.inflow_model != "peters-he":
        raise ValueError("the spanwise moment is computed for the Peters-He inflow")
    k = blade - 1
    quad = span_quadrature(span_points, p.hinge_offset)
    tau = trim.azimuth
    positions, velocities = [], []
    for x in quad.stations:
        pos, vel = system.stations(tau, trim.q, trim.qd, float(x))
        positions.append(pos[:, k])
        velocities.append(vel[:, k])
    pos, vel = np.stack(positions, axis=1), np.stack(velocities, axis=1)  # (N, P, 3)
    acc = _periodic_derivative(vel, 2.0 * math.pi / p.rotor_speed)
    mass = p.effective_blade_mass / (1.0 - p.hinge_offset)
    aero = _aero_forces(system, trim, quad, k)  # (N, P, 3) per I_b Omega^2 / R^2 per length
    load = aero - mass * acc
    # the section axes at each station x0 and the element pins
    h = p.interblade_attachment
    pin, _ = system.stations(tau, trim.q, trim.qd, h)
    force = element_force(system, trim)  # (N, elements)
    flap = np.zeros((tau.size, len(stations)))
    lag = np.zeros((tau.size, len(stations)))
    for j, x0 in enumerate(stations):
        origin, _ = system.stations(tau, trim.q, trim.qd, float(x0))
        origin = origin[:, k]
        axes = _section_axes(system, trim, float(x0), k)
        outboard = quad.stations >= x0
        lever = pos[:, outboard] - origin[:, None]
        moment = np.einsum("npi,p->ni", np.cross(lever, load[:, outboard]), quad.weights[outboard])
        if h >= x0:
            moment += _element_moment(system, trim, pin, force, k, origin)
        lag[:, j] = np.sum(moment * axes[..., 2], axis=-1)
        flap[:, j] = -np.sum(moment * axes[..., 1], axis=-1)
    return flap, lag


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
    _, axes, *_ = system.section_state(trim.azimuth, trim.q, trim.qd, x0)
    return axes[:, k, 0]


def _aero_forces(system, trim, quad, k):
    """Aerodynamic force per unit length on blade k at the quadrature stations, (N, P, 3),
    per I_b Omega^2 / R^2 (gamma times the sectional force)."""
    p = trim.params
    _, axes, velocity, _, _ = system.section_state(trim.azimuth, trim.q, trim.qd, quad.stations)
    axes, velocity = axes[:, k], velocity[:, k]
    psi = system.structure.azimuths(trim.azimuth)[:, k]
    lam = _inflow_at(system, trim.inflow_states, psi, quad.radius)
    shaft = system._shaft_axis(trim.q)
    air = np.array([p.advance_ratio, 0.0, 0.0]) - lam[..., None] * shaft[:, None, :]
    u_t, u_p, _ = section_velocities(air - velocity, axes)
    c = trim.controls
    pitch_lag = np.broadcast_to(system._pitch_lag(trim.q), psi.shape[:1] + (p.n_blades,))[:, k]
    theta = (c.collective + c.cos_cyclic * np.cos(psi) + c.sin_cyclic * np.sin(psi) + pitch_lag)[
        :, None
    ]
    f_lead, f_normal, _ = sectional_force(u_t, u_p, theta, p.drag_coefficient / p.lift_slope)
    return p.lock_number * (
        f_lead[..., None] * axes[..., :, 1] + f_normal[..., None] * axes[..., :, 2]
    )


def _inflow_at(system, states, psi, radius):
    from analytic import inflow as ph

    m = system.matrices
    nc = len(m.cos_states)
    total = np.zeros((psi.size, radius.size))
    for i, (mm, n) in enumerate(m.cos_states):
        total += states[:, i, None] * np.cos(mm * psi)[:, None] * ph.shape_function(mm, n, radius)
    for i, (mm, n) in enumerate(m.sin_states):
        total += (
            states[:, nc + i, None] * np.sin(mm * psi)[:, None] * ph.shape_function(mm, n, radius)
        )
    return total


def _periodic_derivative(values: np.ndarray, period: float) -> np.ndarray:
    """d/dtau of samples over one period along axis 0 (spectral, exact for band-limited data)."""
    n = values.shape[0]
    freq = np.fft.fftfreq(n, d=period / n) * 2.0 * math.pi
    spectrum = np.fft.fft(values, axis=0)
    if n % 2 == 0:
        freq[n // 2] = 0.0  # the Nyquist term has no derivative of a real signal
    shape = (n,) + (1,) * (values.ndim - 1)
    return np.real(np.fft.ifft(1j * freq.reshape(shape) * spectrum, axis=0))
