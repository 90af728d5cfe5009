"""The rotor-body system with aerodynamics and inflow: the loads and the inflow on the structure.

The structural and inertial equations of :class:`~rotorbody.model.system.RotorBodySystem`,
``F(tau, q, q', q'') = Q(tau, q, q', lambda)``, with the generalised aerodynamic forces Q of
:mod:`rotorbody.aero.strip_theory` evaluated on every blade at Gauss points over the span
(:mod:`rotorbody.aero.sections` gives the sections' kinematics), and the inflow of one
registered inflow model (:mod:`rotorbody.aero.inflow`, the interface
:class:`~rotorbody.aero.inflow.base.InflowModel`); the package's own are

* ``"peters-he"``: the finite-state model of :mod:`rotorbody.aero.inflow.peters_he`
  (``inflow_power``: 1 gives the paper's 3 states), ``M s' + V L^-1 s = tau / 2`` with the pressure
  coefficients tau from the blades' circulatory lift, the mass-flow parameters V from momentum
  theory at the trim thrust (lambda_m = C_T / (2 V_T)) and held at their trim values in a
  perturbation; or
* ``"uniform"``: momentum theory, lambda = C_T / (2 sqrt(mu^2 + lambda^2)) everywhere on the
  disk (for checks against blade-element-momentum theory).

The trims are in :mod:`rotorbody.trim.propulsive`, the linearisation about a
:class:`~rotorbody.trim.state.Trim` in :mod:`rotorbody.stability.perturbation`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from rotorbody.aero import strip_theory as aerodynamics
from rotorbody.aero.inflow.base import InflowModel, MassFlow, get_inflow_model
from rotorbody.aero.sections import BladeSections
from rotorbody.aero.strip_theory import Controls, control_pitch, span_quadrature
from rotorbody.errors import ParameterError
from rotorbody.model.blades import BladeModel
from rotorbody.model.compiled import selected_backend
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.system import RotorBodySystem


@dataclass(frozen=True)
class AeroLoads:
    """The aerodynamic loads of one evaluation (leading axes as the states').

    Attributes
    ----------
    generalized : ndarray, (..., n)
        Generalised aerodynamic forces per I_b Omega^2, rotating blade coordinates then body.
    tau_cos, tau_sin : ndarray
        Peters-He pressure coefficients (cosine, sine states).
    thrust : ndarray
        C_T, the rotor force along the shaft.
    rotor_force : ndarray, (..., 3)
        Rotor force coefficients, inertial axes (x aft, y starboard, z up), per rho pi R^2
        (Omega R)^2.
    """

    generalized: np.ndarray
    tau_cos: np.ndarray
    tau_sin: np.ndarray
    thrust: np.ndarray
    rotor_force: np.ndarray


class AeroelasticSystem:
    """Aerodynamic loads and inflow on the structural model of one parameter set.

    Parameters
    ----------
    params : RotorBodyParameters
        With ``lock_number`` gamma > 0 (0 gives the in-vacuo system with zero loads).
    condition : {"clamped", "ground", "air", "hub"}
    blade_model : str or BladeModel, optional
        Default: the parameter ``blade_model``.
    ordering : {"eps2", "exact"}
    span_points : int
        Gauss-Legendre points over the blade span.
    inflow : str
        A registered inflow model (:func:`rotorbody.aero.inflow.registered_inflow_models`):
        ``"peters-he"`` or ``"uniform"``, or one registered by the user.
    """

    def __init__(
        self,
        params: RotorBodyParameters,
        condition: str = "ground",
        blade_model: str | BladeModel | None = None,
        ordering: str = "eps2",
        span_points: int = 8,
        inflow: str = "peters-he",
    ) -> None:
        model = get_inflow_model(inflow)  # ValueError naming the registered models
        if params.pitch_lag_coupling != 0.0 and any(
            params.blade(k + 1).flap_lag_coupling != 0.0 for k in range(params.n_blades)
        ):
            # the root springs turn with the control pitch (structural_pitch); the lead angle's
            # pitch from pitch-lag coupling would make them depend on the state: not modelled
            raise ParameterError(
                "pitch_lag_coupling",
                params.pitch_lag_coupling,
                "0 with structural flap-lag coupling (flap_lag_coupling != 0): the root springs "
                "turn with the control pitch only",
            )
        self.params = params
        self.blade_model = blade_model  # as given: None (the parameter), a name or an instance
        self.structure = RotorBodySystem(params, condition, blade_model, ordering)
        self.sections = BladeSections(self.structure, params)
        self.inflow_model = inflow
        self.span_points = span_points
        self.quadrature = span_quadrature(span_points, params.hinge_offset)
        self.inflow: InflowModel = model(params, self.quadrature.radius, self.quadrature.weights)
        self.n_inflow = self.inflow.n_states

    @property
    def n_dofs(self) -> int:
        return self.structure.n_dofs

    # ----------------------------------------------------------------------- loads
    def inflow_at(self, states, psi, uniform, radius=None) -> np.ndarray:
        """lambda at the blades' quadrature points (..., Nb, P), or at the distances from the
        shaft ``radius`` (P,) per R, from the inflow states (..., S) and the momentum value
        ``uniform`` (:meth:`rotorbody.aero.inflow.base.InflowModel.at`)."""
        return self.inflow.at(states, psi, uniform, radius)

    def section_air(
        self,
        kinematics,
        shaft,
        states,
        controls: Controls,
        uniform_inflow,
        pitch_change=0.0,
        radius=None,
        gust=0.0,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The section chain, in the one place that computes it: from the sections'
        kinematics ``(psi, axes, velocity, partial, position)`` (as
        :meth:`rotorbody.aero.sections.BladeSections.state`) the inflow at the sections, the air's
        velocity there and the blade pitch.

        Parameters
        ----------
        kinematics : tuple
            psi (..., Nb) and the sections' axes, velocities and partial velocities.
        shaft : ndarray, (..., 3)
            The shaft direction (the induced inflow flows down it).
        states : ndarray, (..., S)
            The inflow states (none for the uniform model).
        controls : Controls
            Collective and cyclics, rad.
        uniform_inflow : float or ndarray
            The momentum inflow lambda_m (the uniform model's lambda).
        pitch_change : float or ndarray, (..., Nb)
            The pitch-lag coupling's addition to the control pitch, rad.
        radius : ndarray, (P,), optional
            The sections' distances from the shaft per R, where they are not the system's
            quadrature points.
        gust : float
            A gust's velocity w_g up the shaft, per Omega R (:mod:`rotorbody.aero.gust`): the
            inflow is the model's less it.

        Returns
        -------
        inflow : ndarray, (..., Nb, P)
            lambda, positive down the shaft, per Omega R.
        air : ndarray, (..., Nb, P, 3)
            The air's inertial velocity at the sections per Omega R: the free stream less
            the induced inflow along the shaft (:func:`rotorbody.aero.strip_theory.air_velocity`).
        pitch : ndarray, (..., Nb, P)
            theta = theta_0 + theta_1c cos psi + theta_1s sin psi + the pitch-lag change.
        """
        psi = kinematics[0]
        lam = self.inflow_at(states, psi, uniform_inflow, radius) - gust
        air = aerodynamics.air_velocity(self.params.advance_ratio, lam, shaft[..., None, None, :])
        theta = (control_pitch(controls, psi) + pitch_change)[..., None] * np.ones(lam.shape[-1])
        return lam, air, theta

    def loads(
        self, tau, q, qd, states, controls: Controls, uniform_inflow=0.0, sign=None, gust=0.0
    ) -> AeroLoads:
        """Generalised aerodynamic forces and the inflow forcing at time tau.

        Returns :class:`AeroLoads`. Leading axes of tau, q, qd and states broadcast (one per
        time and complex-step perturbation, for instance). ``sign`` (..., Nb, P): each
        section's side of the reverse-flow boundary, held (by default sign(U_T);
        :func:`rotorbody.aero.strip_theory.sectional_force`); ``gust`` a gust's velocity up the
        shaft (:meth:`section_air`).
        """
        q, qd, states = np.asarray(q), np.asarray(qd), np.asarray(states)
        kinematics = self.sections.state(
            tau, q, qd, self.quadrature.stations, batch_extra=states.shape[:-1]
        )
        shaft, pitch = self.sections.shaft_axis(q), self.sections.pitch_lag(q)
        blades = self.blade_loads(
            kinematics, shaft, states, controls, uniform_inflow, pitch, sign, gust
        )
        return AeroLoads(
            self.sections.assemble(blades.generalized),
            blades.tau_cos.sum(axis=-2),
            blades.tau_sin.sum(axis=-2),
            blades.thrust.sum(axis=-1),
            blades.rotor_force.sum(axis=-2),
        )

    def blade_loads(
        self,
        kinematics,
        shaft,
        states,
        controls,
        uniform_inflow,
        pitch_change=0.0,
        sign=None,
        gust=0.0,
    ) -> AeroLoads:
        """The loads of each blade apart (before the sums over the blades): generalised forces
        (..., Nb, K) in the section coordinates, pressure coefficients (..., Nb, S), thrust
        (..., Nb) and rotor force (..., Nb, 3). ``pitch_change`` (..., Nb): the pitch-lag
        coupling's addition to the control pitch; ``sign`` and ``gust`` as :meth:`loads`'."""
        psi = kinematics[0]
        _, air, pitch = self.section_air(
            kinematics, shaft, states, controls, uniform_inflow, pitch_change, gust=gust
        )
        blades = aerodynamics.blade_loads(
            self.params, self.quadrature, kinematics, air, pitch, shaft, sign
        )
        tau_c, tau_s = self.inflow.pressures(blades.lift, psi)
        return AeroLoads(blades.generalized, tau_c, tau_s, blades.thrust, blades.rotor_force)

    def tangential_velocity(
        self, tau, q, qd, states, controls: Controls, uniform_inflow=0.0
    ) -> np.ndarray:
        """U_T at every blade's quadrature points (..., Nb, P), per Omega R: the air's velocity
        relative to the section against the lead direction; reverse flow where it is
        negative (:func:`rotorbody.aero.strip_theory.section_velocities`). The time
        simulation switches each section's side of the boundary where it changes sign."""
        q, qd, states = np.asarray(q), np.asarray(qd), np.asarray(states)
        kinematics = self.sections.state(
            tau, q, qd, self.quadrature.stations, batch_extra=states.shape[:-1]
        )
        shaft = self.sections.shaft_axis(q)
        _, air, _ = self.section_air(kinematics, shaft, states, controls, uniform_inflow)
        return aerodynamics.section_velocities(air - kinematics[2], kinematics[1])[0]

    def structural_pitch(self, tau, controls: Controls) -> np.ndarray:
        """The blades' control pitch at the times tau, (..., Nb) rad: the pitch at which the
        root springs are taken (structural flap-lag coupling R_e, Ormiston & Hodges, NASA TN
        D-6753, 1972: the springs outboard of the pitch bearing turn with the whole pitch,
        collective and cyclic). The pitch-lag coupling's part is excluded (refused together
        with R_e). Controls may carry a batch, broadcasting against tau's axes."""
        psi = self.structure.azimuths(np.asarray(tau, dtype=float))
        return control_pitch(controls, psi)

    # ------------------------------------------------------------------ inflow
    def mass_flow(self, thrust_coefficient: float, disk_inflow: float = 0.0) -> MassFlow:
        """The wake's flow state at a thrust (:meth:`InflowModel.mass_flow
        <rotorbody.aero.inflow.base.InflowModel.mass_flow>`)."""
        return self.inflow.mass_flow(thrust_coefficient, disk_inflow)

    def inflow_residual(self, states_dot, states, tau_c, tau_s, flow) -> np.ndarray:
        """M s' + D s - tau / 2 (:meth:`InflowModel.residual
        <rotorbody.aero.inflow.base.InflowModel.residual>`)."""
        return self.inflow.residual(states_dot, states, tau_c, tau_s, flow)

    def inflow_mass(self) -> np.ndarray:
        """Block-diagonal apparent mass of the inflow states (cosine, sine)."""
        return self.inflow.apparent_mass()

    # ------------------------------------------------------------- the whole system in time
    def accelerations(
        self, tau, q, qd, states, controls: Controls, flow: MassFlow, sign=None, gust=0.0
    ):
        """q'' and the inflow states' rates s' of the whole system, every coordinate free: the
        residual is linear in q'' (:meth:`RotorBodySystem.residual_and_mass
        <rotorbody.model.system.RotorBodySystem.residual_and_mass>`), so
        q'' = M^-1 (Q - F0) with the aerodynamic forces Q of :meth:`loads`, and
        s' = -M_in^-1 (D s - tau / 2) with the mass-flow parameters ``flow`` held (the
        equations the perturbation equations linearise, :mod:`rotorbody.stability.perturbation`).
        Returns ``(qdd, states_dot)``, with the leading axes of the arguments. ``sign``: each
        section's side of the reverse-flow boundary, held (:meth:`loads`). ``gust``: a gust's
        velocity w_g up the shaft (per Omega R), uniform over the disk, which the loads see as
        the inflow lambda - w_g (:mod:`rotorbody.aero.gust`; U_T does not depend on it)."""
        structure = self.structure
        aero = self.loads(tau, q, qd, states, controls, flow.uniform_inflow, sign, gust)
        pitch = self.structural_pitch(tau, controls)
        f0, mass = structure.residual_and_mass(tau, q, qd, pitch, np.arange(structure.n_dofs))
        qdd = np.linalg.solve(mass, (aero.generalized - f0)[..., None])[..., 0]
        if not self.n_inflow:
            return qdd, np.zeros_like(states)
        r = self.inflow_residual(np.zeros_like(states), states, aero.tau_cos, aero.tau_sin, flow)
        if self._diagonal_inflow_mass is not None:  # what the solve gives: r_i / m_ii
            return qdd, -(r / self._diagonal_inflow_mass)
        return qdd, -np.linalg.solve(self.inflow_mass(), r[..., None])[..., 0]

    @cached_property
    def _diagonal_inflow_mass(self) -> np.ndarray | None:
        """The inflow's apparent mass's diagonal where the matrix is diagonal (the Peters-He
        one is), else None."""
        mass = self.inflow_mass()
        diagonal = np.diag(mass).copy()
        return diagonal if np.array_equal(mass, np.diag(diagonal)) else None


def aeroelastic_system(
    params: RotorBodyParameters,
    condition: str = "ground",
    blade_model=None,
    ordering: str = "eps2",
    span_points: int = 8,
    inflow: str = "peters-he",
) -> AeroelasticSystem:
    """The one :class:`AeroelasticSystem` of these settings (built once, then shared: a trim,
    its loads, its linearisation and its Floquet analysis use the same system). A blade model
    given by name becomes the parameter ``blade_model``."""
    if isinstance(blade_model, str):
        params, blade_model = params.replace(blade_model=blade_model), None
    backend = selected_backend()  # a system of each backend (ROTORBODY_BACKEND) is its own
    return _shared_system(params, condition, blade_model, ordering, span_points, inflow, backend)


@lru_cache(maxsize=16)
def _shared_system(params, condition, blade_model, ordering, span_points, inflow, backend):
    return AeroelasticSystem(params, condition, blade_model, ordering, span_points, inflow)
