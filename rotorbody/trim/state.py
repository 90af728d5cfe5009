"""The trimmed state: one result type for the hover and the forward-flight trims.

A :class:`Trim` carries everything a later analysis needs and the settings that made it, so
that loads, linearisations and Floquet analyses about it rebuild nothing with other settings
(:func:`system_of` gives the one system of its settings; :func:`trim_section_air` and
:func:`trim_flow` evaluate the system's section chain and wake at the trim).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from rotorbody.aero.aeroelastic_system import AeroelasticSystem, aeroelastic_system
from rotorbody.aero.inflow.base import MassFlow
from rotorbody.aero.strip_theory import Controls
from rotorbody.errors import ConvergenceError
from rotorbody.model.params import RotorBodyParameters
from rotorbody.numerics.periodic import TrigonometricInterpolant

if TYPE_CHECKING:
    import xarray as xr


__all__ = ["StartError", "Trim", "TrimError", "TrimSettings"]


class StartError(ValueError):
    """A ``start=`` trim of another problem than the trim it is to start.

    Other steps per rev, coordinates, inflow states or condition: another blade model or Nb.

    Examples
    --------
    >>> from rotorbody import RotorBodyParameters
    >>> from rotorbody.trim.propulsive import propulsive_trim
    >>> from rotorbody.trim.state import StartError
    >>> four = propulsive_trim(RotorBodyParameters(advance_ratio=0.2, n_blades=4))
    >>> try:
    ...     propulsive_trim(RotorBodyParameters(advance_ratio=0.2), start=four, fallback=False)
    ... except StartError as error:
    ...     print(type(error).__name__)
    StartError
    """


class TrimError(ConvergenceError):
    """A trim did not converge.

    Parameters
    ----------
    message : str
        What failed, with its diagnostics.
    history : sequence of float
        The residual norms of the iterations (kept as ``history``).
    params : RotorBodyParameters, optional
        The configuration; by default the advice names its parameters far from Table 1.
    advice : str, optional
        What to change, instead of the default.

    Examples
    --------
    >>> from rotorbody import RotorBodyParameters
    >>> from rotorbody.trim.state import TrimError
    >>> params = RotorBodyParameters(lock_number=1e3)
    >>> error = TrimError("trim: no convergence", [1e-2, 3e-3], params)
    >>> error.history, error.advice
    ([0.01, 0.003], "change lock_number=1000 (Table 1: 7), far from the paper's values")
    """

    def __init__(
        self,
        message: str,
        history: list[float],
        params: RotorBodyParameters | None = None,
        advice: str | None = None,
    ) -> None:
        self.history = list(history)
        tail = ", ".join(f"{h:.3g}" for h in self.history[-5:])
        if advice is None and params is not None:
            advice = trim_advice(params)
        diagnostics = f" (last residual norms: {tail})" if tail else ""
        super().__init__(f"{message}{diagnostics}", advice or "")


RESONANCE_WINDOW = 0.08
"""How near 1/rev (per rev) the cyclic lag mode's rotating frequency, estimated in vacuo, must
be for a forward-flight trim's failure to be put down to the 1/rev lag resonance: the trims
fail within about 0.04/rev of it at mu = 0.2 (Nb = 4 at omega_h 0.914-0.924, estimate
0.985-0.993/rev; Nb = 3 at 1.06-1.07, estimate 0.985-0.994/rev)."""


def cyclic_lag_frequency(params: RotorBodyParameters) -> float:
    """The cyclic lag mode's rotating frequency in vacuo (per rev), the isolated rotor's
    estimate ``sqrt(omega_xi0^2 + 4 omega_h^2 cos^2(pi / Nb) sin^2(pi / Nb))`` (the element's
    modal stiffness on the first cyclic mode: tests/test_modes.py)."""
    nb = params.n_blades
    factor = 4.0 * math.cos(math.pi / nb) ** 2 * math.sin(math.pi / nb) ** 2
    return math.sqrt(params.lag_frequency**2 + factor * params.interblade_stiffness**2)


def trim_advice(params: RotorBodyParameters) -> str:
    """What to change where a trim does not converge: in forward flight with the cyclic lag
    mode's rotating frequency within :data:`RESONANCE_WINDOW` of 1/rev, the 1/rev lag
    resonance (its cause: the 1P airloads force that mode at its own frequency, with only the
    blades' aerodynamic lag damping); else the parameters far from Table 1, or how to start
    the trim nearer its solution."""
    nu = cyclic_lag_frequency(params)
    if params.advance_ratio > 0.0 and abs(nu - 1.0) < RESONANCE_WINDOW:
        return (
            f"the cyclic lag mode's rotating frequency is near 1/rev here (about {nu:.3f}/rev "
            "in vacuo), so the 1P lag response resonates: add lag damping (lag_damping or "
            "interblade_damping), move interblade_stiffness away from the resonance, or "
            "continue the trim from a converged neighbour along the sweep "
            "(rotorbody.trim.continuation.continued_trim, as the report's sweeps do)"
        )
    far = params.far_from_table1()
    if far:
        return f"change {far}, far from the paper's values"
    return (
        "the parameters are near the paper's Table 1: start from a converged neighbouring "
        "trim (start=, or rotorbody.trim.continuation.continued_trim), or lower advance_ratio"
    )


@dataclass(frozen=True)
class TrimSettings:
    """How a trim was computed (and how the analyses about it are set up).

    Parameters
    ----------
    condition : {"clamped", "ground", "air", "hub"}
    blade_model : None or BladeModel
        None: the parameter ``blade_model`` names the model; or the configured instance the
        trim was computed with.
    ordering : {"eps2", "exact"}
    span_points : int
        Gauss-Legendre points over the span of each blade.
    inflow : str
        The inflow model (:func:`rotorbody.aero.inflow.registered_inflow_models`).
    steps_per_rev : int or None
        RK4 steps per revolution of a periodic trim; None for the hover equilibrium.
    method : str
        ``"hover"`` (Newton on the equilibrium), ``"newton"`` (periodic shooting) or
        ``"autopilot"``.
    integrator : str or None
        The time marching of a periodic trim: ``"rk4"`` (classical Runge-Kutta) or
        ``"exponential"`` (ETDRK4 about the blades' linear part,
        :mod:`rotorbody.numerics.exponential`); None for the hover equilibrium.

    Examples
    --------
    >>> import rotorbody as rb
    >>> trim = rb.analysis.trim(rb.RotorBodyParameters(), "ground")
    >>> trim.settings.method, trim.settings.inflow, trim.settings.steps_per_rev
    ('hover', 'peters-he', None)
    """

    condition: str
    blade_model: object
    ordering: str = "eps2"
    span_points: int = 8
    inflow: str = "peters-he"
    steps_per_rev: int | None = None
    method: str = "hover"
    integrator: str | None = None

    def to_dict(self) -> dict:
        """The settings in plain JSON types.

        Returns
        -------
        dict
            One entry per field (a blade model instance by its name).
        """
        model = self.blade_model
        return {
            "condition": self.condition,
            "blade_model": model if isinstance(model, str) else getattr(model, "name", str(model)),
            "ordering": self.ordering,
            "span_points": self.span_points,
            "inflow": self.inflow,
            "steps_per_rev": self.steps_per_rev,
            "method": self.method,
            "integrator": self.integrator,
        }


@dataclass(frozen=True)
class Trim:
    """A trimmed state: the hover equilibrium (one sample, constant) or a periodic revolution.

    Parameters
    ----------
    params : RotorBodyParameters
        The configuration (a blade model given by name is its ``blade_model``).
    settings : TrimSettings
    controls : Controls
        Collective and cyclics (rad; cyclics zero in hover).
    attitude : tuple of float
        Body pitch and roll (rad) in forward flight; in hover the body angles are in ``q``.
    azimuth : ndarray, (N,)
        The nondimensional time tau = Omega t (t in s, Omega the nominal rotor speed) at the
        samples, over one period 2 pi / Omega_R, end excluded: blade 1's azimuth is psi =
        Omega_R tau, equal to tau at the nominal speed only (:class:`RotorLoads` and the
        multibody results give psi itself); ``[0]`` for the hover equilibrium.
    q, qd : ndarray, (N, n)
        Rotating-coordinate displacements and rates at the samples.
    inflow_states : ndarray, (N, S)
        The inflow model's states (Peters-He: cosine then sine), none for uniform inflow.
    thrust_coefficient : float
        The trim target T / (rho pi R^2 (Omega R)^2) in nominal units: C_T Omega_R^2 with C_T
        at the actual rotor speed (``RotorBodyParameters.thrust_target``).
    uniform_inflow : float
        The momentum inflow lambda_m = C_T / (2 V_T) of the wake's mass flow.
    force : ndarray, (3,)
        Mean rotor force coefficients (inertial x aft, y starboard, z up); in hover the rotor
        force at the equilibrium.
    history : tuple of float
        Residual norms of the iterations.
    blade_coordinates, body_coordinates : tuple of str
        Names of the columns of q: each blade's coordinates (blade-major), then the body's.
    flap_weights, lag_weights : tuple of float
        The blade model's flap and lead angles as combinations of one blade's coordinates
        (:meth:`~rotorbody.model.blades.base.BladeModel.flap_angle_weights`).
    system : rotorbody.aero.aeroelastic_system.AeroelasticSystem or None
        The system the trim was computed with, carried so that its loads, linearisation and
        Floquet analysis use it without finding it again (:func:`system_of`). Not compared,
        not printed, not pickled (a trim sent to another process finds its system there from
        its settings).

    Examples
    --------
    >>> import rotorbody as rb
    >>> trim = rb.analysis.trim(rb.RotorBodyParameters(advance_ratio=0.2), "air")
    >>> trim.settings.method, trim.azimuth.size, trim.coordinate_names()[:2]
    ('newton', 24, ['beta[1]', 'xi[1]'])
    >>> trim.to_xarray()["q"].dims
    ('azimuth', 'coordinate')
    """

    params: RotorBodyParameters
    settings: TrimSettings
    controls: Controls
    attitude: tuple[float, float]
    azimuth: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    inflow_states: np.ndarray
    thrust_coefficient: float
    uniform_inflow: float
    force: np.ndarray
    history: tuple[float, ...] = ()
    blade_coordinates: tuple[str, ...] = ()
    body_coordinates: tuple[str, ...] = ()
    flap_weights: tuple[float, ...] = ()
    lag_weights: tuple[float, ...] = ()
    system: AeroelasticSystem | None = field(default=None, compare=False, repr=False)

    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        state["system"] = None  # rebuilt from the settings where it is needed (docstring)
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)

    @property
    def periodic(self) -> bool:
        """A revolution of a periodic trim (forward flight), not the hover equilibrium."""
        return self.settings.steps_per_rev is not None

    @property
    def condition(self) -> str:
        return self.settings.condition

    @property
    def ordering(self) -> str:
        return self.settings.ordering

    @property
    def steps_per_rev(self) -> int | None:
        return self.settings.steps_per_rev

    @property
    def period(self) -> float:
        return 2.0 * math.pi / self.params.rotor_speed

    @property
    def disk_inflow(self) -> float:
        """The free stream's component down through the disk, mu sin(alpha_p)."""
        return self.params.advance_ratio * math.sin(self.attitude[0])

    @cached_property
    def _interpolant(self) -> TrigonometricInterpolant:
        """The periodic state's interpolant (q, q', the inflow states), built once per trim."""
        samples = np.concatenate([self.q, self.qd, self.inflow_states], axis=1)
        return TrigonometricInterpolant.through(samples, self.params.rotor_speed)

    def state_at(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The state at some times.

        Constant for the hover trim; for a periodic trim the trigonometric interpolant of its
        samples over the revolution (:mod:`rotorbody.numerics.periodic`), differentiated
        spectrally for q''.

        Parameters
        ----------
        tau : ndarray, (k,)
            Nondimensional times tau = Omega t (blade 1 at psi = Omega_R tau), as
            :attr:`azimuth`.

        Returns
        -------
        tuple of ndarray
            q, q', q'' (k, n) and the inflow states (k, S).
        """
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        n = self.q.shape[1]
        if not self.periodic:
            q = np.broadcast_to(self.q[0], (tau.size, n))
            zero = np.zeros((tau.size, n))
            states = np.broadcast_to(self.inflow_states[0], (tau.size, self.inflow_states.shape[1]))
            return q, zero, zero, states
        interpolant = self._interpolant
        values, rates = interpolant(tau), interpolant.derivative(tau)
        return values[:, :n], values[:, n : 2 * n], rates[:, n : 2 * n], values[:, 2 * n :]

    # ------------------------------------------------------------------ serialisation
    def blade_angles(self, blade: int = 1) -> tuple[np.ndarray, np.ndarray]:
        """One blade's flap and lead angles at the samples, by the blade model's weights.

        Parameters
        ----------
        blade : int, default 1
            The blade, 1-based.

        Returns
        -------
        tuple of ndarray
            The flap and lead angles (N,), rad (a clamped blade's tip deflections per length).
        """
        nd = len(self.flap_weights)
        q = self.q[:, (blade - 1) * nd : blade * nd]
        return q @ np.asarray(self.flap_weights), q @ np.asarray(self.lag_weights)

    def coordinate_names(self) -> list[str]:
        """One name per column of q.

        Returns
        -------
        list of str
            ``beta[1]``, ``xi[1]``, ..., then the body's.
        """
        nb = self.params.n_blades
        blades = [f"{c}[{k + 1}]" for k in range(nb) for c in self.blade_coordinates]
        return [*blades, *self.body_coordinates]

    def to_dict(self) -> dict:
        """What ``rotorbody trim --json`` prints.

        Returns
        -------
        dict
            The parameters, condition, settings, controls, attitude, force, thrust, the samples and
            the residual history, in plain JSON types.
        """
        base = {
            "parameters": self.params.as_dict(),
            "condition": self.condition,
            "flight": "forward" if self.params.advance_ratio else "hover",
            "settings": self.settings.to_dict(),
            "controls": self.controls.to_dict(),
        }
        if not self.periodic:
            nd, nb = len(self.blade_coordinates), self.params.n_blades
            blades = {
                name: [float(x) for x in self.q[0, d : nb * nd : nd]]
                for d, name in enumerate(self.blade_coordinates)
            }
            body = {
                name: float(self.q[0, nb * nd + i]) for i, name in enumerate(self.body_coordinates)
            }
            return {
                **base,
                "blades": blades,
                "body": body,
                "inflow_states": [float(x) for x in self.inflow_states[0]],
                "thrust_coefficient": float(self.thrust_coefficient),
                "momentum_inflow": float(self.uniform_inflow),
                "iterations": len(self.history),
            }
        flap, lag = self.blade_angles()
        return {
            **base,
            "attitude": {"alpha_p": self.attitude[0], "alpha_r": self.attitude[1]},
            "rotor_force": dict(zip(("x", "y", "z"), map(float, self.force), strict=True)),
            "thrust_coefficient": self.thrust_coefficient,
            "azimuth": (self.params.rotor_speed * self.azimuth).tolist(),
            "flap_angle": flap.tolist(),
            "lag_angle": lag.tolist(),
            "iterations": len(self.history),
        }

    def to_xarray(self) -> xr.Dataset:
        """The trim as an ``xarray.Dataset``.

        Returns
        -------
        xarray.Dataset
            q, q', the inflow states over the azimuth of blade 1 (one sample in hover), the
            controls, attitude and force as variables, units and descriptions in attrs, the
            parameters and settings as JSON attributes.
        """
        import xarray as xr

        names = self.coordinate_names()
        if len(names) != self.q.shape[1]:
            names = [f"q{i}" for i in range(self.q.shape[1])]
        psi = self.params.rotor_speed * self.azimuth
        ds = xr.Dataset(
            {
                "q": (
                    ("azimuth", "coordinate"),
                    self.q,
                    {
                        "units": "rad (angles), per R (lengths)",
                        "description": "rotating-coordinate displacements",
                    },
                ),
                "qd": (
                    ("azimuth", "coordinate"),
                    self.qd,
                    {"units": "per rev", "description": "rates d q / d tau"},
                ),
                "inflow_states": (
                    ("azimuth", "inflow_state"),
                    self.inflow_states,
                    {"units": "per Omega R", "description": "Peters-He states"},
                ),
                "controls": (
                    ("control",),
                    [self.controls.collective, self.controls.cos_cyclic, self.controls.sin_cyclic],
                    {"units": "rad", "description": "blade pitch theta_0, theta_1c, theta_1s"},
                ),
                "attitude": (
                    ("body_angle",),
                    list(self.attitude),
                    {"units": "rad", "description": "body pitch alpha_p and roll alpha_r"},
                ),
                "rotor_force": (
                    ("axis",),
                    np.asarray(self.force, dtype=float),
                    {
                        "units": "per rho pi R^2 (Omega R)^2",
                        "description": "mean rotor force, x aft, y starboard, z up",
                    },
                ),
            },
            coords={
                "azimuth": ("azimuth", psi, {"units": "rad", "description": "psi of blade 1"}),
                "coordinate": names,
                "control": ["collective", "cos_cyclic", "sin_cyclic"],
                "body_angle": ["alpha_p", "alpha_r"],
                "axis": ["x", "y", "z"],
            },
            attrs={
                "parameters": json.dumps(self.params.as_dict()),
                "settings": json.dumps(self.settings.to_dict()),
                "thrust_coefficient": float(self.thrust_coefficient),
                "momentum_inflow": float(self.uniform_inflow),
                "iterations": len(self.history),
            },
        )
        return ds


def system_of(trim: Trim) -> AeroelasticSystem:
    """The system a trim was computed with: the one it carries, else (a trim from another
    process) :func:`~rotorbody.aero.aeroelastic_system.aeroelastic_system` of its settings."""
    if isinstance(trim.system, AeroelasticSystem):
        return trim.system
    s = trim.settings
    return aeroelastic_system(
        trim.params, s.condition, s.blade_model, s.ordering, s.span_points, s.inflow
    )


def trim_section_air(trim: Trim, stations=None, radius=None):
    """The trim's system's section chain
    (:meth:`~rotorbody.aero.aeroelastic_system.AeroelasticSystem.section_air`) over the trim's
    samples, at the system's quadrature points or at ``stations`` (distance from the hinge)
    and ``radius`` (from the shaft), both per R: ``(kinematics, air, pitch)`` with the
    sections' kinematics of :meth:`rotorbody.aero.sections.BladeSections.state`."""
    system = system_of(trim)
    stations = system.quadrature.stations if stations is None else stations
    kinematics = system.sections.state(trim.azimuth, trim.q, trim.qd, stations)
    _, air, pitch = system.section_air(
        kinematics,
        system.sections.shaft_axis(trim.q),
        trim.inflow_states,
        trim.controls,
        trim.uniform_inflow,
        system.sections.pitch_lag(trim.q),
        radius,
    )
    return kinematics, air, pitch


def trim_flow(trim: Trim) -> MassFlow:
    """The wake's flow state at a trim (the disk tilted by the body pitch)."""
    return system_of(trim).mass_flow(trim.thrust_coefficient, trim.disk_inflow)
