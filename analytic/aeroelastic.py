"""The rotor-body system with aerodynamics and inflow: loads, hover trim, linearisation.

The structural and inertial equations of :class:`~analytic.system.RotorBodySystem`,
``F(tau, q, q', q'') = Q(tau, q, q', lambda)``, with the generalised aerodynamic forces Q of
:mod:`analytic.aerodynamics` evaluated on every blade at Gauss points over the span, and the
inflow either

* ``"peters-he"``: the finite-state model of :mod:`analytic.inflow` (``inflow_power``: 1 gives
  the paper's 3 states), ``M s' + V L^-1 s = tau / 2`` with the pressure coefficients tau from
  the blades' circulatory lift, the mass-flow parameters V from momentum theory at the trim
  thrust (lambda_m = C_T / (2 V_T)) and held at their trim values in a perturbation; or
* ``"uniform"``: momentum theory, lambda = C_T / (2 sqrt(mu^2 + lambda^2)) everywhere on the
  disk (for checks against blade-element-momentum theory).

Air velocity at a section (inertial, per Omega R): the free stream (mu, 0, 0) (flying toward
-x, CONVENTIONS.md) and the induced inflow lambda(r, psi) down the shaft. Blade pitch
``theta = theta_0 + theta_1c cos psi + theta_1s sin psi`` (rad). Thrust coefficient
``C_T = (a sigma / Nb) sum_blades int F . z_shaft dx``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import root

from analytic import inflow as ph
from analytic.aerodynamics import generalized_forces, span_quadrature
from analytic.params import ParameterError, RotorBodyParameters
from analytic.system import LinearSystem, RotorBodySystem

INFLOW_MODELS = ("peters-he", "uniform")


class TrimError(RuntimeError):
    """A trim did not converge; ``history`` holds the residual norms of the iterations."""

    def __init__(self, message: str, history: list[float]) -> None:
        self.history = list(history)
        tail = ", ".join(f"{h:.3g}" for h in self.history[-5:])
        super().__init__(f"{message} (last residual norms: {tail})")


@dataclass(frozen=True)
class Controls:
    """Blade pitch theta = collective + cos_cyclic cos psi + sin_cyclic sin psi, rad."""

    collective: float = 0.0
    cos_cyclic: float = 0.0
    sin_cyclic: float = 0.0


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


@dataclass(frozen=True)
class HoverTrim:
    """The axisymmetric hover equilibrium (every blade at the same constant angles).

    Attributes
    ----------
    controls : Controls
        Collective (cyclics zero in hover).
    q : ndarray
        The rotating-coordinate state (blades equal, body angles).
    inflow_states : ndarray
        Peters-He states (cosine then sine), zero for uniform inflow.
    thrust_coefficient, uniform_inflow : float
        C_T and the momentum inflow lambda_m = C_T / (2 V_T) used for the mass flow.
    history : list of float
        Residual norms of the Newton iterations.
    """

    controls: Controls
    q: np.ndarray
    inflow_states: np.ndarray
    thrust_coefficient: float
    uniform_inflow: float
    history: list[float] = field(default_factory=list)


@dataclass(frozen=True)
class MassFlow:
    """The wake's flow state at one thrust and disk attitude (Peters & He 1995).

    Attributes
    ----------
    uniform_inflow : float or ndarray
        Momentum inflow lambda_m = C_T / (2 V_T), per Omega R.
    skew_angle : float or ndarray
        Wake skew chi = atan(mu / lambda_T), rad (0 in hover, toward pi/2 in fast flight).
    v_cos, v_sin : ndarray
        Diagonals of the mass-flow matrices V_c, V_s.
    damping_cos, damping_sin : ndarray
        V_c L_c^-1 and V_s L_s^-1 at the skew angle, the matrices on the states.
    """

    uniform_inflow: float | np.ndarray
    skew_angle: float | np.ndarray
    v_cos: np.ndarray
    v_sin: np.ndarray
    damping_cos: np.ndarray
    damping_sin: np.ndarray


def stack_flows(flows: list[MassFlow], shape: tuple[int, ...]) -> MassFlow:
    """Flow states of a batch of trajectories, arrays with leading axes ``shape``."""

    def stacked(name, trailing):
        values = np.array([getattr(f, name) for f in flows])
        return values.reshape((*shape, *trailing))

    first = flows[0]
    return MassFlow(
        stacked("uniform_inflow", ()),
        stacked("skew_angle", ()),
        stacked("v_cos", first.v_cos.shape),
        stacked("v_sin", first.v_sin.shape),
        stacked("damping_cos", first.damping_cos.shape),
        stacked("damping_sin", first.damping_sin.shape),
    )


class AeroelasticSystem:
    """Aerodynamic loads and inflow on the structural model of one parameter set.

    Parameters
    ----------
    params : RotorBodyParameters
        With ``lock_number`` gamma > 0 (0 gives the in-vacuo system with zero loads).
    condition : {"clamped", "ground", "hub"}
    span_points : int
        Gauss-Legendre points over the blade span.
    inflow : {"peters-he", "uniform"}
    """

    def __init__(
        self,
        params: RotorBodyParameters,
        condition: str = "ground",
        blade_model: str | None = None,
        ordering: str = "eps2",
        span_points: int = 8,
        inflow: str = "peters-he",
    ) -> None:
        if inflow not in INFLOW_MODELS:
            raise ValueError(f"inflow={inflow!r} is unknown: valid are {', '.join(INFLOW_MODELS)}")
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
        self.structure = RotorBodySystem(params, condition, blade_model, ordering)
        self.inflow_model = inflow
        self.quadrature = span_quadrature(span_points, params.hinge_offset)
        hub = condition == "hub"
        self._section, args, coords, names = self.structure.generated.section(hub)
        self._section_coords = coords
        views = [params.blade(k + 1) for k in range(params.n_blades)]
        values = [self.structure._values(v, self.structure.model) for v in views]
        self._section_params = tuple(np.array([v[n] for v in values])[:, None] for n in names)
        self.matrices = ph.peters_he_matrices(params.inflow_power, 0.0)
        self.n_inflow = self.matrices.n_states if inflow == "peters-he" else 0
        r = self.quadrature.radius
        self._shapes_cos = np.array(
            [ph.shape_function(m, n, r) for m, n in self.matrices.cos_states]
        )
        self._shapes_sin = np.array(
            [ph.shape_function(m, n, r) for m, n in self.matrices.sin_states]
        )

    # ----------------------------------------------------------------------- loads
    @property
    def n_dofs(self) -> int:
        return self.structure.n_dofs

    def _inflow(self, states, psi, uniform):
        """lambda at (..., Nb, P) from the states (..., S) or the uniform value."""
        if self.inflow_model == "uniform":
            return np.asarray(uniform)[..., None, None] * np.ones(
                (psi.shape[-1], self._shapes_cos.shape[1])
            )
        nc = len(self.matrices.cos_states)
        total = 0.0
        for i, (m, _) in enumerate(self.matrices.cos_states):
            total = (
                total
                + states[..., i, None, None] * np.cos(m * psi)[..., None] * self._shapes_cos[i]
            )
        for i, (m, _) in enumerate(self.matrices.sin_states):
            total = (
                total
                + states[..., nc + i, None, None] * np.sin(m * psi)[..., None] * self._shapes_sin[i]
            )
        return total

    def section_state(self, tau, q, qd, stations, batch_extra=()):
        """Exact kinematics of every blade's sections at ``stations`` (distances from the
        hinges): ``(psi, axes, velocity, partial, position)`` with shapes (..., Nb),
        (..., Nb, P, 3, 3) (columns span, lead, normal), (..., Nb, P, 3), (..., Nb, P, K, 3),
        (..., Nb, P, 3). Leading axes of tau, q, qd (and ``batch_extra``) broadcast.
        """
        s = self.structure
        q, qd = np.asarray(q), np.asarray(qd)
        nb, nd = s.n_blades, s.blade_dofs
        psi = s.azimuths(np.asarray(tau, dtype=float))  # (..., Nb)
        batch = np.broadcast_shapes(q.shape[:-1], qd.shape[:-1], psi.shape[:-1], batch_extra)
        psi = np.broadcast_to(psi, (*batch, nb))
        names, body_names = s.model.dof_names, s.body_names

        def coordinate(v, name):
            if name in names:
                return v[..., np.arange(nb) * nd + names.index(name)][..., None]  # (..., Nb, 1)
            if name in body_names:
                return v[..., nb * nd + body_names.index(name)][..., None, None]
            return np.zeros(v.shape[:-1] + (1, 1))

        x = [coordinate(q, c) for c in self._section_coords]
        x += [coordinate(qd, c) for c in self._section_coords]
        x += [psi[..., None], np.atleast_1d(np.asarray(stations, dtype=float))]
        k = len(self._section_coords)
        shape = np.broadcast_shapes(*(np.shape(a) for a in x))
        out = np.zeros((*shape, 15 + 3 * k), dtype=np.result_type(q, qd, float))
        self._section(out, x, self._section_params)
        axes = out[..., :9].reshape(*shape, 3, 3).swapaxes(-1, -2)
        partial = out[..., 12 : 12 + 3 * k].reshape(*shape, k, 3)
        return psi, axes, out[..., 9:12], partial, out[..., -3:]

    def loads(self, tau, q, qd, states, controls: Controls, uniform_inflow=0.0) -> AeroLoads:
        """Generalised aerodynamic forces and the inflow forcing at time tau.

        Returns :class:`AeroLoads`. Leading axes of tau, q, qd and states broadcast (one per
        time and complex-step perturbation, for instance).
        """
        q, qd, states = np.asarray(q), np.asarray(qd), np.asarray(states)
        kinematics = self.section_state(
            tau, q, qd, self.quadrature.stations, batch_extra=states.shape[:-1]
        )
        blades = self._blade_loads(
            kinematics, self._shaft_axis(q), states, controls, uniform_inflow, self._pitch_lag(q)
        )
        return AeroLoads(
            self._assemble(blades.generalized),
            blades.tau_cos.sum(axis=-2),
            blades.tau_sin.sum(axis=-2),
            blades.thrust.sum(axis=-1),
            blades.rotor_force.sum(axis=-2),
        )

    def structural_pitch(self, tau, controls: Controls) -> np.ndarray:
        """The blades' control pitch at the times tau, (..., Nb) rad: the pitch at which the
        root springs are taken (structural flap-lag coupling R_e, Ormiston & Hodges, NASA TN
        D-6753, 1972: the springs outboard of the pitch bearing turn with the whole pitch,
        collective and cyclic). The pitch-lag coupling's part is excluded (refused together
        with R_e). Controls may carry a batch, broadcasting against tau's axes."""
        psi = self.structure.azimuths(np.asarray(tau, dtype=float))
        return control_pitch(controls, psi)

    def _pitch_lag(self, q):
        """Each blade's pitch change from pitch-lag coupling, K_pxi x its lead angle
        (``pitch_lag_coupling``; the blade model's lag_angle_weights), (..., Nb) rad."""
        s, coupling = self.structure, self.params.pitch_lag_coupling
        if coupling == 0.0:
            return 0.0
        q = np.asarray(q)
        blades = q[..., : s.n_blades * s.blade_dofs].reshape(
            *q.shape[:-1], s.n_blades, s.blade_dofs
        )
        return coupling * (blades @ s.model.lag_angle_weights(self.params))

    def _blade_loads(
        self, kinematics, shaft, states, controls, uniform_inflow, pitch_change=0.0
    ) -> AeroLoads:
        """The loads of each blade apart (before the sums over the blades): generalised forces
        (..., Nb, K) in the section coordinates, pressure coefficients (..., Nb, S), thrust
        (..., Nb) and rotor force (..., Nb, 3). ``pitch_change`` (..., Nb): the pitch-lag
        coupling's addition to the control pitch (:meth:`_pitch_lag`)."""
        p = self.params
        nb = self.structure.n_blades
        psi, axes, velocity, partial, _ = kinematics
        lam = self._inflow(states, psi, uniform_inflow)  # (..., Nb, P)
        free = np.array([p.advance_ratio, 0.0, 0.0])
        air = free - lam[..., None] * shaft[..., None, None, :]
        theta = (control_pitch(controls, psi) + pitch_change)[..., None] * np.ones_like(
            self.quadrature.stations
        )
        forces, lift, section_force = generalized_forces(
            axes,
            velocity,
            partial,
            air,
            theta,
            p.drag_coefficient / p.lift_slope,
            self.quadrature.weights,
            p.lock_number,
        )
        w = self.quadrature.weights
        force = p.lift_slope * p.solidity / nb * np.einsum("...bpi,p->...bi", section_force, w)
        thrust = np.sum(force * shaft[..., None, :], axis=-1)
        lbar = p.lift_slope * math.pi * p.solidity / nb * lift  # L / (rho Omega^2 R^3)
        tau_c, tau_s = self._pressure(lbar, psi)
        return AeroLoads(forces, tau_c, tau_s, thrust, force)

    def _assemble(self, forces):
        """Generalised forces (..., n) from the blades' (..., Nb, K): each blade's own rows,
        and the body rows summed over the blades."""
        s = self.structure
        nb, nd = s.n_blades, s.blade_dofs
        total = np.zeros((*forces.shape[:-2], s.n_dofs), dtype=forces.dtype)
        total[..., : nb * nd] = forces[..., :nd].reshape(*forces.shape[:-2], nb * nd)
        for b, name in enumerate(self._section_coords[nd:]):
            if name in s.body_names:
                total[..., nb * nd + s.body_names.index(name)] += forces[..., nd + b].sum(axis=-1)
        return total

    def stations(self, tau, q, qd, x):
        """Inertial position and velocity of every blade's section at distance x from its
        hinge, ``(position, velocity)`` each (..., Nb, 3) (exact kinematics)."""
        _, _, velocity, _, position = self.section_state(tau, q, qd, float(x))
        return position[..., 0, :], velocity[..., 0, :]

    def _pressure(self, lbar, psi):
        """Each blade's contribution to the Peters-He pressure coefficients, (..., Nb, S_c)
        and (..., Nb, S_s) (their sums over the blades are tau)."""
        w = self.quadrature.weights
        tau_c = []
        for i, (m, _) in enumerate(self.matrices.cos_states):
            integral = np.einsum("...bp,p->...b", lbar, w * self._shapes_cos[i])
            scale = 1.0 / (2.0 * math.pi) if m == 0 else 1.0 / math.pi
            tau_c.append(scale * integral * np.cos(m * psi))
        tau_s = []
        for i, (m, _) in enumerate(self.matrices.sin_states):
            integral = np.einsum("...bp,p->...b", lbar, w * self._shapes_sin[i])
            tau_s.append(integral * np.sin(m * psi) / math.pi)
        empty = np.zeros((*psi.shape, 0))
        return (
            np.stack(tau_c, axis=-1) if tau_c else empty,
            np.stack(tau_s, axis=-1) if tau_s else empty,
        )

    def _shaft_axis(self, q):
        """Shaft direction R_body z (inertial); the hub and clamped conditions keep it vertical."""
        names = self.structure.body_names
        if "alpha_p" not in names:
            return np.broadcast_to(np.array([0.0, 0.0, 1.0]), (*q.shape[:-1], 3))
        n0 = self.structure.n_blades * self.structure.blade_dofs
        ap, ar = q[..., n0 + names.index("alpha_p")], q[..., n0 + names.index("alpha_r")]
        return np.stack([-np.sin(ap), -np.sin(ar) * np.cos(ap), np.cos(ar) * np.cos(ap)], axis=-1)

    # ------------------------------------------------------------------ inflow
    def mass_flow(self, thrust_coefficient: float, disk_inflow: float = 0.0) -> MassFlow:
        """The flow state of the wake at a thrust: momentum inflow, wake skew, V L^-1.

        ``disk_inflow``: the free stream's component down through the disk (mu tan of the
        disk's forward tilt), 0 in hover. Solves lambda_m = C_T / (2 sqrt(mu^2 + lambda_T^2)),
        lambda_T = lambda_m + disk_inflow, by Newton's method; the wake skew angle is
        chi = atan(mu / lambda_T) (Peters & He 1995), which sets the influence matrices L.
        """
        mu = self.params.advance_ratio
        lam = math.sqrt(max(thrust_coefficient, 1e-12) / 2.0)
        for _ in range(100):
            lt = lam + disk_inflow
            v_t = math.hypot(mu, lt)
            f = lam - thrust_coefficient / (2.0 * v_t)
            df = 1.0 + thrust_coefficient * lt / (2.0 * v_t**3)
            step = f / df
            lam -= step
            if abs(step) < 1e-15:
                break
        total = lam + disk_inflow
        if total <= 0.0:
            raise ValueError(
                f"the total inflow lambda_T = {total:.4g} through the disk is not positive (the "
                "wake does not leave the disk downward): valid range is lambda_T > 0"
            )
        skew = math.atan2(mu, total)
        matrices = (
            self.matrices
            if skew == self.matrices.skew_angle
            else ph.peters_he_matrices(self.params.inflow_power, skew)
        )
        v_c, v_s = ph.mass_flow_matrices(matrices, mu, total, lam)
        return MassFlow(
            lam,
            skew,
            np.diag(v_c),
            np.diag(v_s),
            v_c @ np.linalg.inv(matrices.L_cos),
            v_s @ np.linalg.inv(matrices.L_sin),
        )

    def inflow_residual(self, states_dot, states, tau_c, tau_s, flow) -> np.ndarray:
        """M s' + V L^-1 s - tau / 2 (Peters-He), cosine then sine rows.

        ``flow``: a :class:`MassFlow`, or one per trajectory of a batch stacked by
        :func:`stack_flows` (its matrices (..., S, S) broadcast against the states).
        """
        m = self.matrices
        nc = len(m.cos_states)
        a, b = states[..., :nc], states[..., nc:]
        ad, bd = states_dot[..., :nc], states_dot[..., nc:]
        rc = ad @ m.M_cos.T + (flow.damping_cos @ a[..., None])[..., 0] - tau_c / 2
        rs = bd @ m.M_sin.T + (flow.damping_sin @ b[..., None])[..., 0] - tau_s / 2
        return np.concatenate([rc, rs], axis=-1)

    # -------------------------------------------------------------------- hover
    def hover_trim(self, thrust_coefficient: float | None = None, tol: float = 1e-12) -> HoverTrim:
        """The hover equilibrium at C_T (default ``blade_loading * solidity``).

        Unknowns: the blades' constant flap and lag angles (equal on every blade), the body
        angles (ground contact), the collective and the uniform Peters-He state; the other
        states vanish in hover. Conditions: each blade's and the body's equations at rest,
        the uniform inflow equation and the thrust. Newton's method (scipy's hybrid
        Powell); non-convergence raises :class:`TrimError` with the residual history.
        """
        p, s = self.params, self.structure
        if p.advance_ratio != 0.0:
            raise ValueError(
                f"parameter advance_ratio={p.advance_ratio!r}: hover_trim needs 0 (valid range "
                "for hover), forward-flight trim is not implemented yet"
            )
        if not p.is_isotropic:
            raise ValueError(
                "hover_trim needs an isotropic rotor (no blade[k]/element[k] overrides)"
            )
        target = p.blade_loading * p.solidity if thrust_coefficient is None else thrust_coefficient
        flow = self.mass_flow(target)
        lam = flow.uniform_inflow
        nd, nb, nbody = s.blade_dofs, s.n_blades, s.body_dofs
        n = s.n_dofs
        zero = np.zeros(n)
        history: list[float] = []

        def unpack(u):
            q = np.zeros(n)
            for d in range(nd):
                q[np.arange(nb) * nd + d] = u[d]
            q[nb * nd :] = u[nd : nd + nbody]
            controls = Controls(collective=u[nd + nbody])
            states = np.zeros(self.n_inflow)
            if self.n_inflow:
                states[0] = u[nd + nbody + 1]
            return q, controls, states

        def residual(u):
            q, controls, states = unpack(u)
            structural = s.residual(0.0, q, zero, zero, self.structural_pitch(0.0, controls))
            a = self.loads(0.0, q, zero, states, controls, lam)
            q_aero, tau_c, tau_s, ct = a.generalized, a.tau_cos, a.tau_sin, a.thrust
            eq = structural - q_aero
            rows = [eq[:nd], eq[nb * nd :], [ct - target]]
            if self.n_inflow:
                r_in = self.inflow_residual(np.zeros(self.n_inflow), states, tau_c, tau_s, flow)
                rows.append(r_in[:1])
            out = np.concatenate(rows)
            history.append(float(np.linalg.norm(out)))
            return out

        guess_theta = 6.0 * target / (p.solidity * p.lift_slope) + 1.5 * lam
        u0 = np.zeros(nd + nbody + 1 + (1 if self.n_inflow else 0))
        u0[nd + nbody] = guess_theta
        if self.n_inflow:
            u0[-1] = lam / math.sqrt(3.0)
        solution = root(residual, u0, method="hybr", tol=tol)
        final = residual(solution.x)
        if not solution.success or np.linalg.norm(final) > 1e-9:
            raise TrimError(f"hover trim did not converge: {solution.message}", history)
        q, controls, states = unpack(solution.x)
        return HoverTrim(controls, q, states, target, lam, history)

    # ----------------------------------------------------------------- linearise
    def trim_state(self, trim, tau):
        """q, q', q'' and the inflow states of a trim at the times tau (k,): constant for the
        hover trim; for a periodic trim (:class:`analytic.trim.PeriodicTrim`) the
        trigonometric interpolant of its samples over the revolution, differentiated
        spectrally for q''."""
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        n = self.structure.n_dofs
        if isinstance(trim, HoverTrim):
            q = np.broadcast_to(trim.q, (tau.size, n))
            zero = np.zeros((tau.size, n))
            states = np.broadcast_to(trim.inflow_states, (tau.size, self.n_inflow))
            return q, zero, zero, states
        period = 2.0 * math.pi / self.params.rotor_speed
        samples = np.concatenate([trim.q, trim.qd, trim.inflow_states], axis=1)
        values, rates = _trigonometric(samples, period, tau)
        q, qd = values[:, :n], values[:, n : 2 * n]
        return q, qd, rates[:, n : 2 * n], values[:, 2 * n :]

    def _trim_flow(self, trim) -> MassFlow:
        """The wake's flow state at a trim (the disk tilted by the body pitch)."""
        pitch = trim.attitude[0] if hasattr(trim, "attitude") else 0.0
        disk = self.params.advance_ratio * math.sin(pitch)
        return self.mass_flow(trim.thrust_coefficient, disk)

    def linearize(self, trim, tau) -> tuple[LinearSystem, np.ndarray, np.ndarray]:
        """Perturbation equations about a trim (hover or periodic) at times tau (array of k).

        Returns the second-order structural-aerodynamic matrices (M, C - dQ/dq', K - dQ/dq)
        (k, n, n), the coupling of the inflow states into the structure ``-dQ/ds`` (k, n, S)
        and the inflow rows (dR_in/dq, dR_in/dq', dR_in/ds) stacked as (k, S, 2n + S), the
        mass-flow parameters held at their trim values.

        The aerodynamic derivatives are complex steps, arranged so that the costly parts run
        on few perturbations:

        * a blade's loads depend on its own coordinates only (the blades couple through the
          body and the inflow), so one perturbation moves coordinate d of every blade at once
          and each blade's response is read apart ("colouring": Curtis, Powell & Reid,
          IMA J. Appl. Math. 13, 1974); with the body's, nd + n_body perturbations of q;
        * the section velocity is linear in q' (its coefficients are the partial velocities),
          and q' and the inflow states leave the section axes alone: their perturbations
          reuse the kinematics of the trim state, only the section kinematics of the q
          perturbations are evaluated.
        """
        s = self.structure
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        n, ns, nb, nd = s.n_dofs, self.n_inflow, s.n_blades, s.blade_dofs
        flow = self._trim_flow(trim)
        lam = flow.uniform_inflow
        q0, qd0, qdd0, states0 = self.trim_state(trim, tau)
        structural = s.linearize(tau, q0, qd0, qdd0, self.structural_pitch(tau, trim.controls))
        step = 1e-30
        blade_index = np.arange(nb) * nd
        body = n - nb * nd
        colours = nd + body  # perturbations of q (and of q'): coloured blade dofs, then body
        kick = np.zeros((colours, n))
        for d in range(nd):
            kick[d, blade_index + d] = 1.0
        kick[nd:, nb * nd :] = np.eye(body)
        stations, controls, h = self.quadrature.stations, trim.controls, 1j * step
        q_moved = q0[:, None, :] + h * kick  # (k, colours, n)
        moved = self.section_state(tau[:, None], q_moved, qd0[:, None, :], stations)
        loads_q = self._blade_loads(
            moved,
            self._shaft_axis(q_moved),
            states0[:, None],
            controls,
            lam,
            self._pitch_lag(q_moved),
        )
        # q' perturbations move the velocity along the partial velocities; the inflow
        # perturbations keep it. Both share the trim state's axes (broadcast, not copied).
        psi, axes, velocity, partial, _ = self.section_state(tau, q0, qd0, stations)
        velocities = np.repeat(velocity[:, None].astype(complex), colours + ns, axis=1)
        for c in range(colours):
            coordinate = c if c < nd else self._section_index(s.body_names[c - nd])
            if coordinate is not None:
                velocities[:, c] += h * partial[..., coordinate, :]
        states = np.repeat(states0[:, None, :].astype(complex), colours + ns, axis=1)
        states[:, colours:] += h * np.eye(ns)
        shared = (psi[:, None], axes[:, None], velocities, partial[:, None], None)
        pitch0 = self._pitch_lag(q0)
        pitch0 = pitch0 if np.isscalar(pitch0) else pitch0[:, None]
        loads_rest = self._blade_loads(
            shared, self._shaft_axis(q0)[:, None], states, controls, lam, pitch0
        )
        # per perturbation (k, 2 colours + S, ...): q, then q', then the inflow states
        join = lambda a, b: np.concatenate([a, b], axis=1).imag / step  # noqa: E731
        forces = join(loads_q.generalized, loads_rest.generalized)  # (k, count, Nb, K)
        blade_tau_c = join(loads_q.tau_cos, loads_rest.tau_cos)  # (k, count, Nb, S_c)
        blade_tau_s = join(loads_q.tau_sin, loads_rest.tau_sin)
        # back to one column per coordinate: a coloured column is read blade by blade
        count = 2 * n + ns
        jac = np.zeros((tau.size, n, count))
        tau_c = np.zeros((tau.size, count, blade_tau_c.shape[-1]))
        tau_s = np.zeros((tau.size, count, blade_tau_s.shape[-1]))
        for offset, first in ((0, 0), (n, colours)):  # q then q' columns
            for d in range(nd):
                for j in range(nb):
                    alone = np.zeros_like(forces[:, first + d])
                    alone[:, j] = forces[:, first + d, j]
                    jac[:, :, offset + blade_index[j] + d] = self._assemble(alone)
                    tau_c[:, offset + blade_index[j] + d] = blade_tau_c[:, first + d, j]
                    tau_s[:, offset + blade_index[j] + d] = blade_tau_s[:, first + d, j]
            for b in range(body):
                column, target = first + nd + b, offset + nb * nd + b
                jac[:, :, target] = self._assemble(forces[:, column])
                tau_c[:, target] = blade_tau_c[:, column].sum(axis=1)
                tau_s[:, target] = blade_tau_s[:, column].sum(axis=1)
        inflow = slice(2 * colours, 2 * colours + ns)
        jac[:, :, 2 * n :] = np.swapaxes(self._assemble(forces[:, inflow]), -1, -2)
        tau_c[:, 2 * n :] = blade_tau_c[:, inflow].sum(axis=2)
        tau_s[:, 2 * n :] = blade_tau_s[:, inflow].sum(axis=2)
        lin = LinearSystem(
            structural.mass,
            structural.damping - jac[..., n : 2 * n],
            structural.stiffness - jac[..., :n],
        )
        coupling = -jac[..., 2 * n :]
        if ns:  # the inflow equations are linear in the states and the pressure coefficients
            d_states = np.zeros((tau.size, count, ns))
            d_states[:, 2 * n :] = np.eye(ns)
            r_in = self.inflow_residual(np.zeros_like(d_states), d_states, tau_c, tau_s, flow)
            inflow_rows = np.swapaxes(r_in, -1, -2)  # (k, S, 2n + S)
        else:
            inflow_rows = np.zeros((tau.size, 0, count))
        return lin, coupling, inflow_rows

    def _section_index(self, name: str) -> int | None:
        """Index of a body coordinate among the section kinematics' coordinates."""
        coords = self._section_coords
        return coords.index(name) if name in coords else None

    def inflow_mass(self) -> np.ndarray:
        """Block-diagonal apparent mass of the inflow states (cosine, sine)."""
        m = self.matrices
        nc, ns = len(m.cos_states), len(m.sin_states)
        out = np.zeros((nc + ns, nc + ns))
        out[:nc, :nc], out[nc:, nc:] = m.M_cos, m.M_sin
        return out[: self.n_inflow, : self.n_inflow]

    def state_matrix(self, trim: HoverTrim, tau) -> np.ndarray:
        """First-order A(tau) for x = (q, q', s) about the trim, (k, 2n + S, 2n + S)."""
        lin, coupling, inflow_rows = self.linearize(trim, tau)
        n, ns = self.n_dofs, self.n_inflow
        k = lin.mass.shape[0]
        a = np.zeros((k, 2 * n + ns, 2 * n + ns))
        a[:, :n, n : 2 * n] = np.eye(n)
        rhs = np.concatenate([lin.stiffness, lin.damping, coupling], axis=-1)
        a[:, n : 2 * n, :] = -np.linalg.solve(lin.mass, rhs)
        if ns:
            a[:, 2 * n :, :] = -np.linalg.solve(self.inflow_mass(), inflow_rows)
        return a


def control_pitch(controls: Controls, psi) -> np.ndarray:
    """theta = theta_0 + theta_1c cos psi + theta_1s sin psi at the blade azimuths psi
    (..., Nb); the controls' own axes (a batch) lead."""
    return (
        np.asarray(controls.collective)[..., None]
        + np.asarray(controls.cos_cyclic)[..., None] * np.cos(psi)
        + np.asarray(controls.sin_cyclic)[..., None] * np.sin(psi)
    )


def _trigonometric(samples: np.ndarray, period: float, tau: np.ndarray):
    """The trigonometric interpolant of N equally spaced samples over a period, and its
    derivative, at the times tau: values and rates (k, dim)."""
    count = samples.shape[0]
    spectrum = np.fft.fft(samples, axis=0) / count
    orders = np.fft.fftfreq(count, 1.0 / count)
    if count % 2 == 0:  # split the Nyquist term evenly between +/- N/2 (real interpolant)
        spectrum = np.concatenate([spectrum, spectrum[count // 2 : count // 2 + 1]])
        spectrum[count // 2] *= 0.5
        spectrum[-1] *= 0.5
        orders = np.concatenate([orders, [count // 2]])
        orders[count // 2] = -count // 2
    omega = 2.0 * math.pi / period
    phase = np.exp(1j * omega * np.outer(tau, orders))  # (k, N)
    values = np.real(phase @ spectrum)
    rates = np.real((phase * (1j * omega * orders)) @ spectrum)
    return values, rates
