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
from analytic.params import RotorBodyParameters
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
        blade_model: str = "rigid",
        ordering: str = "eps2",
        span_points: int = 8,
        inflow: str = "peters-he",
    ) -> None:
        if inflow not in INFLOW_MODELS:
            raise ValueError(f"inflow={inflow!r} is unknown: valid are {', '.join(INFLOW_MODELS)}")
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
        p, s = self.params, self.structure
        q, qd, states = np.asarray(q), np.asarray(qd), np.asarray(states)
        nb, nd = s.n_blades, s.blade_dofs
        body_names = s.body_names
        psi, axes, velocity, partial, _ = self.section_state(
            tau, q, qd, self.quadrature.stations, batch_extra=states.shape[:-1]
        )
        shaft = self._shaft_axis(q)  # (..., 3)
        lam = self._inflow(states, psi, uniform_inflow)  # (..., Nb, P)
        free = np.array([p.advance_ratio, 0.0, 0.0])
        air = free - lam[..., None] * shaft[..., None, None, :]
        theta = (
            np.asarray(controls.collective)[..., None]
            + np.asarray(controls.cos_cyclic)[..., None] * np.cos(psi)
            + np.asarray(controls.sin_cyclic)[..., None] * np.sin(psi)
        )[..., None] * np.ones_like(self.quadrature.stations)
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
        total = np.zeros((*forces.shape[:-2], s.n_dofs), dtype=forces.dtype)
        for d in range(nd):
            total[..., np.arange(nb) * nd + d] = forces[..., d]
        for b, name in enumerate(self._section_coords[nd:]):
            if name in body_names:
                total[..., nb * nd + body_names.index(name)] += forces[..., nd + b].sum(axis=-1)
        w = self.quadrature.weights
        force = p.lift_slope * p.solidity / nb * np.einsum("...bpi,p->...i", section_force, w)
        thrust = np.sum(force * shaft, axis=-1)
        lbar = p.lift_slope * math.pi * p.solidity / nb * lift  # L / (rho Omega^2 R^3)
        tau_c, tau_s = self._pressure(lbar, psi)
        return AeroLoads(total, tau_c, tau_s, thrust, force)

    def stations(self, tau, q, qd, x):
        """Inertial position and velocity of every blade's section at distance x from its
        hinge, ``(position, velocity)`` each (..., Nb, 3) (exact kinematics)."""
        _, _, velocity, _, position = self.section_state(tau, q, qd, float(x))
        return position[..., 0, :], velocity[..., 0, :]

    def _pressure(self, lbar, psi):
        w = self.quadrature.weights
        tau_c = []
        for i, (m, _) in enumerate(self.matrices.cos_states):
            integral = np.einsum("...bp,p->...b", lbar, w * self._shapes_cos[i])
            scale = 1.0 / (2.0 * math.pi) if m == 0 else 1.0 / math.pi
            tau_c.append(scale * np.sum(integral * np.cos(m * psi), axis=-1))
        tau_s = []
        for i, (m, _) in enumerate(self.matrices.sin_states):
            integral = np.einsum("...bp,p->...b", lbar, w * self._shapes_sin[i])
            tau_s.append(np.sum(integral * np.sin(m * psi), axis=-1) / math.pi)
        return np.stack(tau_c, axis=-1), np.stack(tau_s, axis=-1)

    def _shaft_axis(self, q):
        """Shaft direction R_body z (inertial); the hub and clamped conditions keep it vertical."""
        names = self.structure.body_names
        if "alpha_p" not in names:
            return np.broadcast_to(np.array([0.0, 0.0, 1.0]), (*q.shape[:-1], 3))
        n0 = self.structure.n_blades * self.structure.blade_dofs
        ap, ar = q[..., n0 + names.index("alpha_p")], q[..., n0 + names.index("alpha_r")]
        return np.stack([-np.sin(ap), -np.sin(ar) * np.cos(ap), np.cos(ar) * np.cos(ap)], axis=-1)

    # ------------------------------------------------------------------ inflow
    def mass_flow(self, thrust_coefficient: float, disk_inflow: float = 0.0):
        """Momentum inflow lambda_m and the diagonals of the mass-flow matrices V_c, V_s.

        ``disk_inflow``: the free stream's component down through the disk (mu tan of the
        disk's forward tilt), 0 in hover. Solves lambda_m = C_T / (2 sqrt(mu^2 + lambda_T^2)),
        lambda_T = lambda_m + disk_inflow, by Newton's method.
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
        v_c, v_s = ph.mass_flow_matrices(self.matrices, mu, lam + disk_inflow, lam)
        return lam, np.diag(v_c), np.diag(v_s)

    def inflow_residual(self, states_dot, states, tau_c, tau_s, v_c, v_s):
        """M s' + V L^-1 s - tau / 2 (Peters-He), cosine then sine rows.

        ``v_c``, ``v_s``: the diagonals of the mass-flow matrices, (S_c,) and (S_s,) or one per
        trajectory of a batch, (..., S_c) and (..., S_s).
        """
        m = self.matrices
        nc = len(m.cos_states)
        a, b = states[..., :nc], states[..., nc:]
        ad, bd = states_dot[..., :nc], states_dot[..., nc:]
        rc = ad @ m.M_cos.T + (a @ np.linalg.inv(m.L_cos).T) * v_c - tau_c / 2
        rs = bd @ m.M_sin.T + (b @ np.linalg.inv(m.L_sin).T) * v_s - tau_s / 2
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
        lam, v_c, v_s = self.mass_flow(target)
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
            structural = s.residual(0.0, q, zero, zero)
            a = self.loads(0.0, q, zero, states, controls, lam)
            q_aero, tau_c, tau_s, ct = a.generalized, a.tau_cos, a.tau_sin, a.thrust
            eq = structural - q_aero
            rows = [eq[:nd], eq[nb * nd :], [ct - target]]
            if self.n_inflow:
                r_in = self.inflow_residual(np.zeros(self.n_inflow), states, tau_c, tau_s, v_c, v_s)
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

    def _trim_flow(self, trim):
        """Momentum inflow and mass flow of a trim (the disk tilted by the body pitch)."""
        pitch = trim.attitude[0] if hasattr(trim, "attitude") else 0.0
        disk = self.params.advance_ratio * math.sin(pitch)
        return self.mass_flow(trim.thrust_coefficient, disk)

    def linearize(self, trim, tau) -> tuple[LinearSystem, np.ndarray, np.ndarray]:
        """Perturbation equations about a trim (hover or periodic) at times tau (array of k).

        Returns the second-order structural-aerodynamic matrices (M, C - dQ/dq', K - dQ/dq)
        (k, n, n), the coupling of the inflow states into the structure ``-dQ/ds`` (k, n, S)
        and the inflow rows (dR_in/dq, dR_in/dq', dR_in/ds) stacked as (k, S, 2n + S):
        everything by complex step, the mass-flow parameters held at their trim values.
        """
        s = self.structure
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        n, ns = s.n_dofs, self.n_inflow
        lam, v_c, v_s = self._trim_flow(trim)
        q0, qd0, qdd0, states0 = self.trim_state(trim, tau)
        structural = s.linearize(tau, q0, qd0, qdd0)
        count = 2 * n + ns
        step = 1e-30
        kick = np.eye(count) * (1j * step)
        q = q0[:, None, :] + kick[:, :n]
        qd = qd0[:, None, :] + kick[:, n : 2 * n]
        states = states0[:, None, :] + kick[:, 2 * n :]
        # one call for every time and perturbation: axes (time, perturbation, ...)
        a = self.loads(tau[:, None], q, qd, states, trim.controls, lam)
        q_aero, tau_c, tau_s = a.generalized, a.tau_cos, a.tau_sin
        jac = np.swapaxes(q_aero.imag, -1, -2) / step  # (k, n, count)
        lin = LinearSystem(
            structural.mass,
            structural.damping - jac[..., n : 2 * n],
            structural.stiffness - jac[..., :n],
        )
        coupling = -jac[..., 2 * n :]
        if ns:
            zero = np.zeros((tau.size, count, ns))
            r_in = self.inflow_residual(zero, states, tau_c, tau_s, v_c, v_s)
            inflow_rows = np.swapaxes(r_in.imag, -1, -2) / step  # (k, S, count)
        else:
            inflow_rows = np.zeros((tau.size, 0, count))
        return lin, coupling, inflow_rows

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
