"""Loads of the multibody model with aerodynamics: the trimmed rotor's periodic response.

The rotor of the kinematic tree (:mod:`rotorbody.multibody.tree`, body held: the shaft fixed at the
trim attitude, which for a body that does not move is the same as turning the free stream
into the shaft frame) is marched in time with aerodynamic loads applied to every blade, from
the *same* sectional aerodynamics as the analytic model
(:func:`rotorbody.aero.strip_theory.section_velocities`,
:func:`rotorbody.aero.strip_theory.sectional_force`) at Gauss points over the span, with the
controls and the inflow of a given trim held fixed (:class:`FlightInputs`): the comparison then
isolates the structural dynamics.

The loads enter through the tree's ``forceUserFunction`` as generalised forces of the tree's
coordinates, Q = sum_p w_p J_p^T F_p (virtual work of the section forces F_p), with each
section's axes, velocity and Jacobian J_p from the tree's own coordinates
(:class:`rotorbody.multibody.chain.BladeChain`: exact rotation matrices and joint axes), the body
moving (ground contact, linearised about the hover trim by :func:`linearize_with_aerodynamics`),
held (:func:`simulate_flight`) or free in the air (:func:`simulate_free_flight`).

Outputs (Exudyn sensors): the joint coordinates and rates (root moments K q + C q' from the
root springs and dampers) and each interblade connector's axial force.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from exudyn.itemInterface import SensorObject

from rotorbody.aero.strip_theory import section_velocities, sectional_force, span_quadrature
from rotorbody.model.params import RotorBodyParameters
from rotorbody.multibody.chain import BladeChain
from rotorbody.multibody.exudyn_api import exu
from rotorbody.multibody.scales import DEFAULT_SCALES, Scales
from rotorbody.multibody.simulate import Response, march, node_sensors, response_of
from rotorbody.multibody.tree import LinearizedModel, StateEvaluator, build_tree, linearized

if TYPE_CHECKING:
    import xarray as xr


__all__ = ["FlightInputs", "FlightResponse", "simulate_flight", "simulate_free_flight"]


@dataclass(frozen=True)
class FlightInputs:
    """What the multibody rotor takes from a trim and holds fixed.

    :func:`rotorbody.compare.flight_inputs` makes them from an analytic trim.

    Parameters
    ----------
    collective, cos_cyclic, sin_cyclic : float
        Blade pitch theta = collective + cos_cyclic cos psi + sin_cyclic sin psi (rad).
    free_stream : ndarray, (3,)
        The free stream per Omega R in the tree's base frame: inertial for a moving body (x
        aft, z up); for the held body of :func:`simulate_flight`, the shaft frame.
    inflow : callable
        ``inflow(tau, radius, azimuths)``: the induced inflow (per Omega R, down the shaft) at
        nondimensional time tau, the section radii (P,) and the blade azimuths (Nb,), (Nb, P).

    Examples
    --------
    Uniform inflow of 0.05 in hover, the blades at 0.2 rad:

    >>> import numpy as np
    >>> from rotorbody.multibody.flight import FlightInputs
    >>> def uniform(tau, radius, azimuths):
    ...     return np.full((azimuths.size, radius.size), 0.05)
    >>> inputs = FlightInputs(0.2, 0.0, 0.0, np.zeros(3), uniform)
    >>> inputs.inflow(0.0, np.ones(4), np.zeros(3)).shape
    (3, 4)
    """

    collective: float
    cos_cyclic: float
    sin_cyclic: float
    free_stream: np.ndarray
    inflow: Callable[[float, np.ndarray, np.ndarray], np.ndarray]


@dataclass(frozen=True)
class FlightResponse:
    """The last simulated revolution, the paper's normalisation.

    Parameters
    ----------
    azimuth : ndarray, (N,)
        psi of blade 1, rad, from 0.
    flap_angle, lag_angle : ndarray, (N, Nb)
        Every blade's flap and lead angle, rad.
    flap_root_moment, lag_root_moment : ndarray, (N,)
        Blade 1's root moments, per I_b Omega^2.
    interblade_force : ndarray, (N,)
        Element 1's (blades 1-2) force, F / (rho pi R^4 Omega^2).

    Examples
    --------
    See :func:`simulate_flight`.

    >>> import numpy as np
    >>> from rotorbody.multibody.flight import FlightResponse
    >>> angles, loads = np.zeros((4, 3)), np.zeros(4)
    >>> still = FlightResponse(np.arange(4) * np.pi / 2, angles, angles, loads, loads, loads)
    >>> still.to_xarray()["flap_root_moment"].dims
    ('azimuth',)
    """

    azimuth: np.ndarray
    flap_angle: np.ndarray
    lag_angle: np.ndarray
    flap_root_moment: np.ndarray
    lag_root_moment: np.ndarray
    interblade_force: np.ndarray

    _UNITS = {
        "flap_angle": ("rad", "flap angle of each blade, up > 0"),
        "lag_angle": ("rad", "lag angle of each blade, lead > 0"),
        "flap_root_moment": ("I_b Omega^2", "flap root moment of blade 1, up > 0"),
        "lag_root_moment": ("I_b Omega^2", "lag root moment of blade 1, lead > 0"),
        "interblade_force": ("rho pi R^4 Omega^2", "axial force of element 1, tension > 0"),
    }

    def to_dict(self) -> dict:
        """Every array as nested lists, by name (azimuth in rad).

        Returns
        -------
        dict
            Field name to list.
        """
        names = ("azimuth", *self._UNITS)
        return {name: np.asarray(getattr(self, name)).tolist() for name in names}

    def to_xarray(self) -> xr.Dataset:
        """The response as an ``xarray.Dataset`` over the azimuth (and the blade for the angles).

        Returns
        -------
        xarray.Dataset
            Units and long names in attrs.
        """
        import xarray as xr

        blade = np.arange(1, np.shape(self.flap_angle)[1] + 1)
        data = {
            name: (
                ("azimuth", "blade") if name.endswith("_angle") else ("azimuth",),
                getattr(self, name),
                {"units": units, "long_name": long_name},
            )
            for name, (units, long_name) in self._UNITS.items()
        }
        azimuth = ("azimuth", self.azimuth, {"units": "rad", "long_name": "psi of blade 1"})
        blades = ("blade", blade, {"units": "1", "long_name": "blade number"})
        return xr.Dataset(data, coords={"azimuth": azimuth, "blade": blades})


class _AerodynamicForce:
    """The tree's ``forceUserFunction``: generalised aerodynamic forces of the tree's
    coordinates, Q = gamma I_b Omega^2 sum_p w_p (J_p / R)^T f_p (virtual work of the section
    forces f_p, per rho a c (Omega R)^2, at the Gauss points; J_p the point's Jacobian,
    :class:`rotorbody.multibody.chain.BladeChain`)."""

    def __init__(self, model, inputs: FlightInputs, span_points: int) -> None:
        p, scales = model.params, model.scales
        self.model, self.inputs, self.params = model, inputs, p
        self.chain = BladeChain(model)
        self.quadrature = span_quadrature(span_points, p.hinge_offset)
        self.stations = self.quadrature.stations * scales.radius
        self.phase = 2.0 * math.pi * np.arange(p.n_blades) / p.n_blades
        self.omega, self.radius = scales.rotor_speed, scales.radius
        self.scale = p.lock_number * scales.moment  # gamma I_b Omega^2
        self.calls = 0
        self.held = None  # each section's side of the reverse-flow boundary, or sign(U_T)

    def sections(self, q, q_t):
        """The sections' axes (Nb, P, 3, 3) and Jacobians (Nb, P, 3, n), their U_T and U_P
        per Omega R (Nb, P) and the blade azimuths (Nb,), at the tree's state."""
        p, quad, c = self.params, self.quadrature, self.inputs
        q, q_t = np.asarray(q), np.asarray(q_t)
        axes, _, velocity, jac = self.chain.points(q, q_t, self.stations)
        velocity = velocity / (self.omega * self.radius)  # per Omega R
        psi = q[self.model.hub] + self.phase  # blade azimuths in the hub frame
        tau = q[self.model.hub] / p.rotor_speed  # the hub azimuth is Omega_R tau
        lam = c.inflow(tau, quad.radius, psi)  # (Nb, P)
        air = c.free_stream - lam[..., None] * self.chain.shaft(q)
        # (Nb, P, 3, 3) axes: a segmented blade's turn along the span
        u_t, u_p, _ = section_velocities(air - velocity, axes)
        return axes, jac, u_t, u_p, psi

    def __call__(self, mbs, t, item, q, q_t):
        self.calls += 1
        p, quad, c = self.params, self.quadrature, self.inputs
        section_axes, jac, u_t, u_p, psi = self.sections(q, q_t)
        theta = c.collective + c.cos_cyclic * np.cos(psi) + c.sin_cyclic * np.sin(psi)
        f_lead, f_normal, _ = sectional_force(
            u_t, u_p, theta[:, None], p.drag_coefficient / p.lift_slope, self.held
        )
        force = (
            f_lead[..., None] * section_axes[..., :, 1]
            + f_normal[..., None] * section_axes[..., :, 2]
        )  # (Nb, P, 3)
        work = np.einsum("kpi,kpij,p->j", force, jac, quad.weights)
        return (self.scale * work / self.radius).tolist()


def attach_aerodynamics(model, inputs: FlightInputs, span_points: int = 8) -> _AerodynamicForce:
    """Add the aerodynamic loads to an assembled tree model (before re-assembly)."""
    if model.params.lock_number <= 0.0:
        raise ValueError(f"parameter lock_number={model.params.lock_number!r}: valid range is > 0")
    force = _AerodynamicForce(model, inputs, span_points)
    model.user_functions = (*model.user_functions, force)
    model.mbs.SetObjectParameter(model.tree, "forceUserFunction", force)
    return force


def linearize_with_aerodynamics(
    params: RotorBodyParameters,
    condition: str,
    inputs: FlightInputs,
    displacements: np.ndarray,
    azimuth: float = 0.0,
    span_points: int = 8,
    scales: Scales = DEFAULT_SCALES,
) -> LinearizedModel:
    """Exudyn's linearisation of the tree with aerodynamic loads about a steady state (the
    shared coordinates ``displacements``, rates zero, hub at ``azimuth``): for the hover trim,
    whose state is constant in the rotating frame. The inflow of ``inputs`` is held."""
    model = build_tree(params, condition, scales, azimuth, displacements=displacements)
    attach_aerodynamics(model, inputs, span_points)
    model.mbs.Assemble()
    return linearized(model, azimuth)


class TrajectoryLinearization:
    """A(psi) of the tree with aerodynamics about a periodic state (a trimmed revolution): at
    each hub azimuth the shared state from ``state(tau)`` -> (q, q', q''), linearised by
    :class:`rotorbody.multibody.tree.StateEvaluator` (the inflow of ``inputs`` held); with
    ``sign`` each section's side of the reverse-flow boundary held (by default sign(U_T)).
    The sections' U_T and the accelerations with a side held, at any shared state, are the
    reverse-flow saltation's (:mod:`rotorbody.multibody.saltation`)."""

    def __init__(
        self,
        params,
        condition,
        inputs: FlightInputs,
        state,
        span_points: int = 8,
        scales: Scales = DEFAULT_SCALES,
    ) -> None:
        self.params, self.state = params, state
        self.model = build_tree(params, condition, scales, 0.0)
        self.force = attach_aerodynamics(self.model, inputs, span_points)
        self.model.mbs.Assemble()
        self.evaluator = StateEvaluator(self.model)
        self.to_tree = self.model.to_shared()

    def tree_state(self, tau: float, q, qd, azimuth=None) -> tuple[np.ndarray, np.ndarray]:
        """The tree's coordinates and rates (SI) at the shared state (q, q') at time tau, the
        hub at its azimuth Omega_R tau (or ``azimuth``)."""
        m, omega, speed = self.model, self.model.scales.rotor_speed, self.params.rotor_speed
        tree_q, tree_qd = self.to_tree @ np.asarray(q), self.to_tree @ np.asarray(qd) * omega
        tree_q[m.hub] = speed * tau if azimuth is None else azimuth
        tree_qd[m.hub] = speed * omega
        return tree_q, tree_qd

    def tangential_velocity(self, tau: float, q=None, qd=None) -> np.ndarray:
        """U_T per Omega R at every blade's quadrature points (Nb, P), at the shared state
        (q, q') (by default the trajectory's) at time tau."""
        if q is None:
            q, qd, _ = self.state(tau)
        return self.force.sections(*self.tree_state(tau, q, qd))[2]

    def accelerations(self, tau: float, q, qd, sign) -> np.ndarray:
        """q'' of the shared coordinates (per 1/Omega^2) from Exudyn's equations at the state
        (q, q') at time tau, each section's side held at ``sign`` (Nb, P): the tree's
        M q'' = f projected on the shared coordinates (the hub's prescribed rotation drops
        out with its row)."""
        tree_q, tree_qd = self.tree_state(tau, q, qd)
        self.force.held = sign
        try:
            f, mass = self.evaluator.rhs(tree_q, tree_qd), self.evaluator.mass(tree_q)
        finally:
            self.force.held = None
        s, omega = self.to_tree, self.model.scales.rotor_speed
        return np.linalg.solve(s.T @ mass @ s, s.T @ f) / omega**2

    def __call__(self, azimuth: float, sign=None) -> np.ndarray:
        omega = self.model.scales.rotor_speed
        tau = azimuth / self.params.rotor_speed
        q, qd, qdd = (np.asarray(v, dtype=float) for v in self.state(tau))
        tree_q, tree_qd = self.tree_state(tau, q, qd, azimuth)
        tree_qdd = self.to_tree @ qdd * omega**2
        self.force.held = sign
        try:
            lin = self.evaluator.linearize(tree_q, tree_qd, tree_qdd, azimuth)
        finally:
            self.force.held = None
        n = lin.mass.shape[0]
        minv = np.linalg.inv(lin.mass)
        return np.block(
            [[np.zeros((n, n)), np.eye(n)], [-minv @ lin.stiffness, -minv @ lin.damping]]
        )


def simulate_flight(
    params: RotorBodyParameters,
    inputs: FlightInputs,
    displacements: np.ndarray,
    rates: np.ndarray,
    revolutions: int = 2,
    steps_per_rev: int = 192,
    span_points: int = 8,
    scales: Scales = DEFAULT_SCALES,
) -> FlightResponse:
    """March the rotor from a state with the aerodynamic loads of ``inputs``.

    Parameters
    ----------
    params : RotorBodyParameters
        The configuration, with aerodynamics (``lock_number`` > 0).
    inputs : FlightInputs
        The controls, the free stream and the inflow, held.
    displacements, rates : ndarray, (2 Nb,)
        The shared blade coordinates at psi = 0 (rad) and their rates (per rev).
    revolutions : int, default 2
        Revolutions marched; the last one is returned.
    steps_per_rev : int, default 192
        Time steps per revolution (Exudyn's implicit integrator).
    span_points : int, default 8
        Gauss-Legendre points of the aerodynamic loads over each blade.
    scales : Scales
        The dimensional realisation.

    Returns
    -------
    FlightResponse
        The last revolution.

    Examples
    --------
    From the analytic trim at mu = 0.2, one revolution settles on its flap response to within
    a milliradian:

    >>> import numpy as np
    >>> import rotorbody as rb
    >>> from rotorbody.compare import flight_inputs
    >>> from rotorbody.multibody.flight import simulate_flight
    >>> trim = rb.analysis.trim(rb.RotorBodyParameters(advance_ratio=0.2), "air")
    >>> response = simulate_flight(trim.params, flight_inputs(trim), trim.q[0, :6], trim.qd[0, :6],
    ...                            revolutions=1, steps_per_rev=96)
    >>> flap, _ = trim.blade_angles(1)
    >>> bool(np.abs(response.flap_angle[::4, 0] - flap).max() < 1e-3)
    True
    """
    model = _flight_tree(params, "clamped", inputs, displacements, rates, span_points, scales)
    mbs = model.mbs
    coordinates, velocities = node_sensors(
        model, exu.OutputVariableType.Coordinates, exu.OutputVariableType.Coordinates_t
    )
    element = _element_sensor(mbs)
    march(model, revolutions, steps_per_rev)
    q = np.asarray(mbs.GetSensorStoredData(coordinates))[:, 1:]
    qd = np.asarray(mbs.GetSensorStoredData(velocities))[:, 1:] / scales.rotor_speed
    last = slice(q.shape[0] - steps_per_rev - 1, q.shape[0] - 1)  # one period, end excluded
    flap = -q[last][:, list(model.flap)]
    lag = q[last][:, list(model.lag)]
    flap_rate, lag_rate = -qd[last][:, model.flap[0]], qd[last][:, model.lag[0]]
    b = params.blade(1)
    flap_moment = b.flap_root_stiffness * flap[:, 0] + b.flap_root_damping * flap_rate
    lag_moment = b.lag_root_stiffness * lag[:, 0] + b.lag_root_damping * lag_rate
    if element is None:
        tension = np.zeros(flap.shape[0])
    else:
        tension = np.asarray(mbs.GetSensorStoredData(element))[last, 1]
    force = _paper_force(tension, params, scales)
    azimuth = q[last][:, model.hub] - q[last][0, model.hub]  # blade 1, from 0
    return FlightResponse(azimuth, flap, lag, flap_moment, lag_moment, force)


def simulate_free_flight(
    params: RotorBodyParameters,
    inputs: FlightInputs,
    displacements: np.ndarray,
    rates: np.ndarray,
    revolutions: float = 2.0,
    steps_per_rev: int = 192,
    span_points: int = 8,
    scales: Scales = DEFAULT_SCALES,
) -> Response:
    """March the whole tree in the air, the body free in pitch and roll, with the aerodynamic
    loads of ``inputs`` (the controls and the inflow held; the free stream inertial).

    Parameters
    ----------
    params : RotorBodyParameters
        The configuration, with aerodynamics (``lock_number`` > 0).
    inputs : FlightInputs
        The controls, the inertial free stream (x aft, z up: ``(mu, 0, 0)`` for a level flight
        along -x) and the inflow, held.
    displacements, rates : ndarray, (2 Nb + 2,)
        The shared coordinates at psi = 0 (each blade's beta and xi, then alpha_p, alpha_r;
        rad) and their rates (per rev): a propulsive trim's state, disturbed.
    revolutions : float, default 2
        How long.
    steps_per_rev : int, default 192
        Time steps per revolution (Exudyn's implicit trapezoidal rule).
    span_points : int, default 8
        Gauss-Legendre points of the aerodynamic loads over each blade.
    scales : Scales
        The dimensional realisation.

    Returns
    -------
    Response
        Every step: the shared rotating coordinates and their multiblade ones.

    Examples
    --------
    The free helicopter from its propulsive trim at mu = 0.2 barely moves in a revolution:

    >>> import numpy as np
    >>> import rotorbody as rb
    >>> from rotorbody.multibody.flight import FlightInputs, simulate_free_flight
    >>> p = rb.RotorBodyParameters(advance_ratio=0.2)
    >>> trim = rb.analysis.trim(p, "air", ordering="exact", inflow="uniform")
    >>> c, lam = trim.controls, trim.uniform_inflow
    >>> inputs = FlightInputs(c.collective, c.cos_cyclic, c.sin_cyclic, np.array([0.2, 0, 0]),
    ...                       lambda tau, r, az: np.full((az.size, r.size), lam))
    >>> response = simulate_free_flight(p, inputs, trim.q[0], trim.qd[0], 1, steps_per_rev=48)
    >>> bool(np.abs(response.rotating[-1, -2:] - trim.q[0, -2:]).max() < 1e-3)
    True
    """
    model = _flight_tree(params, "air", inputs, displacements, rates, span_points, scales)
    (sensor,) = node_sensors(model, exu.OutputVariableType.Coordinates)
    march(model, revolutions, steps_per_rev)
    return response_of(model, sensor)


def _flight_tree(params, condition, inputs, displacements, rates, span_points, scales):
    """The tree of ``condition`` from a state, with the aerodynamic loads of ``inputs``."""
    if params.lock_number <= 0.0:
        raise ValueError(f"parameter lock_number={params.lock_number!r}: valid range is > 0")
    model = build_tree(params, condition, scales, 0.0, rates=rates, displacements=displacements)
    attach_aerodynamics(model, inputs, span_points)
    return model


def _element_sensor(mbs) -> int | None:
    """A sensor of element 1's force (the first spring-damper connector), or None."""
    connectors = [
        i
        for i in range(mbs.systemData.NumberOfObjects())
        if mbs.GetObject(i)["objectType"] == "ConnectorSpringDamper"
    ]
    if not connectors:
        return None
    return mbs.AddSensor(
        SensorObject(
            objectNumber=connectors[0],
            storeInternal=True,
            writeToFile=False,
            outputVariableType=exu.OutputVariableType.ForceLocal,
        )
    )


def _paper_force(tension: np.ndarray, params: RotorBodyParameters, scales: Scales) -> np.ndarray:
    """An axial force in N as the paper's F / (rho pi R^4 Omega^2)."""
    # F / (rho pi R^4 Omega^2) = [F / (I_b Omega^2 / R)] a sigma / (Nb gamma)
    per_moment = tension / (scales.moment / scales.radius)
    return per_moment * params.lift_slope * params.solidity / (params.n_blades * params.lock_number)
