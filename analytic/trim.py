"""The trims: the hover equilibrium, and the propulsive trim in forward flight by periodic shooting.

**Hover** (:func:`hover_trim`, from :mod:`analytic.hover_trim`): every blade at the same
constant angles, Newton's method on the blades' and the body's equations at rest, the uniform
inflow equation and the thrust.

**Forward flight** (:func:`propulsive_trim`, :func:`autopilot_trim`):

The helicopter flies at advance ratio mu with its body held at the trim attitude (alpha_p,
alpha_r) while the rotor settles into its periodic response; the trim then asks that, averaged
over a revolution,

* the rotor force balances the weight and the fuselage drag: ``F_z = C_T`` (the weight
  coefficient, the given thrust), ``F_x = -mu^2 f / 2`` (f the flat-plate area per pi R^2;
  x points aft, the air flows along +x), ``F_y = 0``;
* the moments about the c.g. balance: the body rows of the equations of motion, which hold the
  rotor's inertial and aerodynamic moments about the c.g. (the hub h_f above it and X_cg ahead),
  average to zero (weight and drag act at the c.g.).

Unknowns: collective, longitudinal and lateral cyclic (theta_0, theta_1c, theta_1s), body pitch
and roll, and the rotor's periodic state (blade angles and rates, inflow states) at psi = 0.

**Newton periodic shooting.** The equations are marched over one revolution (classical RK4, a
fixed number of steps per rev; q'' from the residual, which is linear in q'': its value at
q'' = 0 and its changes with unit blade accelerations, each component perturbed in its own
coordinates only, give the mass matrix exactly, :meth:`RotorBodySystem.residual_and_mass`)
and a Newton iteration drives ``[x(T) - x(0), mean loads - targets]`` to zero: residual and
forward-difference Jacobian from one batched march (a batch costs little more than one
trajectory), the step halved when it overshoots. Many parameter sets are trimmed in one batch
by :func:`analytic.batched_trim.propulsive_trims`. Non-convergence raises
:class:`~analytic.aeroelastic.TrimError` with the residual history.

**Cyclic symmetry.** An isotropic rotor of Nb >= 3 blades in a closed ring of elements is
unchanged by moving every blade one place on (blade k to the azimuth of blade k + 1), and so
is the periodic trim: blade k at psi = 2 pi / Nb repeats blade k + 1 at psi = 0, the body and
the fixed-frame inflow states repeat, and the mean loads over 1/Nb rev are those over the
revolution (they are Nb/rev periodic). Where the steps per revolution are a multiple of Nb
the shooting therefore marches 1/Nb rev (Nb times fewer right-hand sides) to the condition
``x(T / Nb) = S x(0)``, S the shift by one blade, and builds the revolution's samples from
the segment's. The discrete RK4 orbit has the same symmetry (the right-hand side at tau + T/Nb
of S x is S times that at tau of x), so this is the full revolution's trim to its tolerance
(``symmetry=False`` marches the revolution, tested against it to 1e-10). The autopilot
trim marches whole revolutions (its controller acts once per revolution).

Every trim returns a :class:`~analytic.trim_state.Trim` carrying its settings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from analytic.aerodynamics import Controls
from analytic.aeroelastic_system import AeroelasticSystem, aeroelastic_system
from analytic.hover_trim import hover_trim, trim_angle_weights  # hover_trim: this module's API too
from analytic.inflow import InflowRangeError, MassFlow, stack_flows
from analytic.params import RotorBodyParameters
from analytic.trim_state import Trim, TrimError, TrimSettings


class _Marcher:
    """March a batch of trajectories over one revolution (RK4), with the mean loads."""

    def __init__(
        self, system: AeroelasticSystem, steps: int, target: float, symmetry: bool = True
    ) -> None:
        self.system, self.steps, self.target = system, steps, target
        s = system.structure
        self.nb_dofs = s.n_blades * s.blade_dofs
        self.n = s.n_dofs
        self.ns = system.n_inflow
        self.period = 2.0 * math.pi / system.params.rotor_speed
        self.size = 2 * self.nb_dofs + self.ns
        nb, nd = s.n_blades, s.blade_dofs
        # Cyclic symmetry (isotropic rotor, Nb >= 3 in a closed ring of elements): the
        # periodic response repeats every 1/Nb rev with the blades shifted by one, so the
        # shooting marches steps / Nb steps (module docstring, "Cyclic symmetry").
        self.symmetric = symmetry and nb >= 3 and steps % nb == 0 and system.params.is_isotropic
        self.segment = steps // nb if self.symmetric else steps
        # x(T / Nb)[blade k] = x(0)[blade k + 1]: the state at psi = 0 that x_end must equal
        blades = (np.arange(nb)[:, None] + 1) % nb * nd + np.arange(nd)
        rotor = np.concatenate([blades.ravel(), self.nb_dofs + blades.ravel()])
        self.shift = np.concatenate([rotor, 2 * self.nb_dofs + np.arange(self.ns)])
        if not self.symmetric:
            self.shift = np.arange(self.size)

    def target_state(self, x0):
        """What the end of the marched segment must equal for a periodic trim: ``x0`` itself
        over a full revolution, ``x0`` with the blades shifted by one over 1/Nb rev."""
        return x0[..., self.shift]

    def revolution(self, history):
        """The states at every step of the revolution from those of the marched segment:
        segment m is the first with blade k taking blade k + m's values."""
        if not self.symmetric:
            return history
        nb, blocks, index = self.system.structure.n_blades, [], np.arange(self.size)
        for _ in range(nb):
            blocks.append(history[..., index])
            index = index[self.shift]
        return np.concatenate(blocks, axis=0)

    def _full(self, x, u):
        """Full q, qd from the blade states and the attitude (body rates 0)."""
        batch = x.shape[:-1]
        q = np.zeros((*batch, self.n))
        qd = np.zeros((*batch, self.n))
        q[..., : self.nb_dofs] = x[..., : self.nb_dofs]
        qd[..., : self.nb_dofs] = x[..., self.nb_dofs : 2 * self.nb_dofs]
        if self.n > self.nb_dofs:
            q[..., self.nb_dofs :] = u[..., 3:5]
        return q, qd

    def flow_list(self, u) -> list[MassFlow]:
        """The wake's flow state of each trajectory of u (..., 5), flattened (it depends on u
        only: thrust and pitch)."""
        mu = self.system.params.advance_ratio
        disk = mu * np.sin(u[..., 3]) if self.n > self.nb_dofs else np.zeros(u.shape[:-1])
        flows: dict[float, MassFlow] = {}  # most trajectories share the body pitch
        for d in map(float, np.ravel(disk)):
            if d not in flows:
                flows[d] = self.system.mass_flow(self.target, d)
        return [flows[float(d)] for d in np.ravel(disk)]

    def flows(self, u) -> MassFlow:
        """The wake's flow states per trajectory, arrays with u's leading axes."""
        return stack_flows(self.flow_list(u), np.shape(u)[:-1])

    def rhs(self, tau, x, u, flows=None):
        """x' and the diagnostics (force coefficients, body-row residuals)."""
        system, s = self.system, self.system.structure
        q, qd = self._full(x, u)
        states = x[..., 2 * self.nb_dofs :]
        controls = Controls(u[..., 0], u[..., 1], u[..., 2])
        flow = self.flows(u) if flows is None else flows
        a = system.loads(tau, q, qd, states, controls, flow.uniform_inflow)
        q_aero, tau_c, tau_s, force = a.generalized, a.tau_cos, a.tau_sin, a.rotor_force
        # F at q'' = 0 and its columns for the blade accelerations: F is linear in q''
        nb = self.nb_dofs
        pitch = system.structural_pitch(tau, controls)  # the root springs'
        f0, columns = s.residual_and_mass(tau, q, qd, pitch, np.arange(nb))  # (..., n, nb)
        qdd_b = np.linalg.solve(columns[..., :nb, :], (q_aero - f0)[..., :nb, None])[..., 0]
        coupling = columns[..., nb:, :]  # body rows per unit blade acceleration
        body = f0[..., nb:] + np.einsum("...jk,...k->...j", coupling, qdd_b) - q_aero[..., nb:]
        out = np.empty_like(x)
        out[..., :nb] = x[..., nb : 2 * nb]
        out[..., nb : 2 * nb] = qdd_b
        if self.ns:
            r = system.inflow_residual(np.zeros_like(states), states, tau_c, tau_s, flow)
            out[..., 2 * nb :] = -np.linalg.solve(system.inflow_mass(), r[..., None])[..., 0]
        return out, force, body

    def march(self, x0, u, steps: int | None = None):
        """x at the end of the marched segment (one revolution, or 1/Nb of one where the
        rotor is cyclically symmetric), the states at its steps and the mean force and body
        residuals (over a 1/Nb segment the same as over the revolution: they are Nb/rev
        periodic). ``steps``: march that many steps instead (the autopilot's revolution)."""
        h = self.period / self.steps
        x = np.array(x0, dtype=float)
        flows = self.flows(np.asarray(u))
        history, forces, bodies = [], [], []
        for k in range(self.segment if steps is None else steps):
            t = k * h
            k1, force, body = self.rhs(t, x, u, flows)
            history.append(x)
            forces.append(force)
            bodies.append(body)
            k2 = self.rhs(t + h / 2, x + h / 2 * k1, u, flows)[0]
            k3 = self.rhs(t + h / 2, x + h / 2 * k2, u, flows)[0]
            k4 = self.rhs(t + h, x + h * k3, u, flows)[0]
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        mean_force = np.mean(forces, axis=0)  # periodic: the step average is spectrally exact
        mean_body = np.mean(bodies, axis=0)
        return x, np.array(history), mean_force, mean_body


@dataclass(frozen=True)
class _Problem:
    """What both trim methods share: the system, the marcher, targets and the hover start."""

    system: AeroelasticSystem
    marcher: _Marcher
    free_body: bool
    goal: np.ndarray
    start: np.ndarray  # the rotor state at psi = 0 from the hover trim
    collective: float
    ordering: str

    def errors(self, force, body):
        """Mean force minus its goal, and (free body) the mean c.g. moments."""
        return _load_errors(force, body, self.goal, self.free_body)

    def shooting_residual(self, z):
        """``[x_end - S x0, load errors]`` for unknowns z (..., m), the states at the steps and
        the mean force (:func:`shooting_residual`)."""
        return shooting_residual(self.marcher, self.goal, self.free_body, z)

    def unknowns(self) -> np.ndarray:
        """The shooting's first unknowns: the hover start, its collective, and (free body)
        the disk tilted forward by the drag."""
        size = self.marcher.size
        z = np.zeros(size + (5 if self.free_body else 3))
        z[:size] = self.start
        z[size] = self.collective
        if self.free_body:  # the drag tilts the disk forward
            z[size + 3] = math.atan2(-self.goal[0], self.goal[2])
        return z

    def final_march(self, z):
        """March the trim once more at the unknowns z: the full controls, the states at the
        revolution's steps, the mean force and the residual norm of
        :meth:`shooting_residual`."""
        values, states, force = self.shooting_residual(z)
        uu = _controls(z[self.marcher.size :], self.free_body)
        return uu, self.marcher.revolution(states), force, float(np.linalg.norm(values))

    def package(self, uu, states, force, history, method) -> Trim:
        """The Trim of a marched revolution (the settings it was computed with)."""
        m, system = self.marcher, self.system
        q, qd = m._full(states, np.broadcast_to(uu, (states.shape[0], 5)))
        settings = TrimSettings(
            "air" if self.free_body else "clamped",
            system.blade_model,
            self.ordering,
            system.span_points,
            system.inflow_model,
            m.steps,
            method,
        )
        flow = m.flows(np.asarray(uu))
        return Trim(
            system.params,
            settings,
            Controls(float(uu[0]), float(uu[1]), float(uu[2])),
            (float(uu[3]), float(uu[4])),
            m.period * np.arange(m.steps) / m.steps,
            q,
            qd,
            states[:, 2 * m.nb_dofs :],
            m.target,
            float(flow.uniform_inflow),
            force,
            tuple(history),
            system.structure.model.dof_names,
            system.structure.body_names,
            *trim_angle_weights(system),
        )


def _load_errors(force, body, goal, free_body: bool):
    """Mean force minus its goal, and (free body) the mean c.g. moments."""
    return np.concatenate([force - goal, body], axis=-1) if free_body else force - goal


def shooting_residual(marcher: _Marcher, goal, free_body: bool, z):
    """The shooting residual ``[x_end - S x0, mean loads - targets]`` for unknowns z (..., m)
    (state at psi = 0, then the controls), with the marched states at the steps and the mean
    force; ``goal`` broadcasts against the force (one point's, or a stack's)."""
    size = marcher.size
    x0, u = z[..., :size], _controls(z[..., size:], free_body)
    x_end, states, force, body = marcher.march(x0, u)
    gap = x_end - marcher.target_state(x0)
    values = np.concatenate([gap, _load_errors(force, body, goal, free_body)], axis=-1)
    return values, states, force


STABLE_STEP = 2.0  # nu_max * step (rad): RK4's imaginary-axis limit is 2 sqrt(2), less margin


def stable_steps(structure, minimum: int = 24) -> int:
    """RK4 steps per revolution for the trim's time marching: ``minimum`` (24, the rigid
    blade's accurate default), or more where the blade model's highest structural frequency
    nu_max (zero state, per nominal rev) needs them, nu_max * step <= :data:`STABLE_STEP`;
    rounded up to a multiple of 4 (the Floquet analysis uses half the trim's steps)."""
    return max(minimum, 4 * math.ceil(_stability_steps(structure) / 4))


def _stability_steps(structure) -> int:
    """The fewest RK4 steps per revolution with nu_max * step <= STABLE_STEP."""
    lin = structure.linearize()
    values = np.linalg.eigvals(np.linalg.solve(lin.mass, lin.stiffness))
    nu = math.sqrt(max(float(np.max(values.real)), 0.0))
    period = 2.0 * math.pi / structure.params.rotor_speed
    return math.ceil(nu * period / STABLE_STEP)


def _problem(
    params, condition, steps, span_points, inflow, ordering, blade_model=None, symmetry=True
) -> _Problem:
    if condition not in ("air", "clamped"):
        raise ValueError(
            f"condition={condition!r} for a propulsive trim: valid are air (free flight) and "
            "clamped (the body held level; cyclics trim the force only)"
        )
    if params.lock_number <= 0.0:
        raise ValueError(f"parameter lock_number={params.lock_number!r}: valid range is > 0")
    if not params.is_isotropic:
        raise ValueError("a propulsive trim needs an isotropic rotor (no overrides)")
    system = aeroelastic_system(params, condition, blade_model, ordering, span_points, inflow)
    target = params.thrust_target  # C_T at the actual rotor speed, in nominal units
    if steps is None:
        steps = stable_steps(system.structure)
    elif steps < (need := _stability_steps(system.structure)):
        raise ValueError(
            f"steps={steps!r} RK4 steps per revolution: valid >= {need} for this blade model "
            "(its highest structural frequency times the step must stay inside RK4's stability "
            "limit); None chooses it"
        )
    marcher = _Marcher(system, steps, target, symmetry)
    mu, drag = params.advance_ratio, params.fuselage_drag
    # the start: the hover trim of the isolated rotor at the same thrust (its own system)
    hover = aeroelastic_system(
        system.params.replace(advance_ratio=0.0), "clamped", system.blade_model, inflow=inflow
    )
    trim = hover_trim(hover, target)
    nb = marcher.nb_dofs
    start = np.zeros(marcher.size)
    start[:nb] = trim.q[0, :nb]
    start[2 * nb : 2 * nb + marcher.ns] = trim.inflow_states[0]
    goal = np.array([-0.5 * mu**2 * drag, 0.0, target])
    return _Problem(
        system, marcher, condition == "air", goal, start, trim.controls.collective, ordering
    )


def propulsive_trim(
    params: RotorBodyParameters,
    condition: str = "air",
    steps: int | None = None,
    span_points: int = 8,
    tol: float = 1e-10,
    max_iterations: int = 25,
    inflow: str = "peters-he",
    ordering: str = "eps2",
    blade_model: str | None = None,
    symmetry: bool = True,
) -> Trim:
    """The propulsive trim at ``params.advance_ratio`` (module docstring), Newton shooting.

    ``condition`` "air" trims the five variables of the module docstring; "clamped" holds the
    body level and trims the collective and cyclics to the force alone.

    ``steps``: RK4 steps per revolution; None: :func:`stable_steps` (24 for the rigid blade,
    more for a blade model with higher frequencies; fewer than that raises). Where a section
    enters reverse flow (U_T changes sign) its in-plane force jumps (the small-angle lift
    times the inflow angle U_P / U_T, :mod:`analytic.aerodynamics`), so the trim converges
    only at first order in the step: at mu = 0.2 the controls with 24 steps are within 1e-4
    rad of those with 192 (3.7e-5 with 72), which is why 24 is the default. Newton stops when
    its residual is below ``tol``, or when residual and step are below 1e-6 (quadratic
    convergence), the final march confirming the residual below ``tol``.

    ``symmetry``: shoot over 1/Nb rev where the rotor's cyclic symmetry allows it (module
    docstring, "Cyclic symmetry"); False marches the whole revolution (the same trim, Nb
    times the work; a check).
    """
    problem = _problem(
        params, condition, steps, span_points, inflow, ordering, blade_model, symmetry
    )

    def residual(z):
        return problem.shooting_residual(z)[0]

    z, history = _shooting_newton(residual, problem.unknowns(), params, tol, max_iterations)
    uu, states, force, final = problem.final_march(z)
    if final >= tol:
        history.append(final)
        raise TrimError(
            f"propulsive trim at advance_ratio={params.advance_ratio} did not converge: the "
            f"final residual {final:.3g} is above tol={tol:g}",
            history,
            params,
        )
    if history[-1] >= tol:
        history.append(final)
    return problem.package(uu, states, force, history, "newton")


_HALVINGS = 8  # step halvings in a row after an iterate outside the equations' range


def newton_update(values, history: list[float], z, step, tol: float, delta: float):
    """One iteration of the shooting Newton for one point, from the residual at z and at its
    forward differences (``values`` (m + 1, m), step ``delta``): ``(z, step, outcome)``.

    ``outcome``: "overshoot" (the residual did not decrease: half the last step is taken
    back), "converged" (the residual is below ``tol``, or residual and step are below 1e-6:
    quadratic convergence, the next residual of order its square, which the final march
    checks), "stepped" (the Newton step taken) or "singular" (the Jacobian). ``history``
    receives the residual norm unless it overshot.
    """
    g = values[0]
    norm = float(np.linalg.norm(g))
    if history and norm >= history[-1]:  # the last full step overshot: take half of it
        step = 0.5 * step
        return z - step, step, "overshoot"
    history.append(norm)
    if norm < tol:
        return z, step, "converged"
    try:
        step = np.linalg.solve((values[1:] - g).T / delta, -g)
    except np.linalg.LinAlgError:
        return z, step, "singular"
    z = z + step
    converged = norm < 1e-6 and np.linalg.norm(step) < 1e-6
    return z, step, "converged" if converged else "stepped"


def _shooting_newton(residual, z, params: RotorBodyParameters, tol: float, max_iterations: int):
    """Newton's method on the shooting residual with forward-difference Jacobians (one
    batched march per iteration) and step halving on overshoot (:func:`propulsive_trim`).
    An iterate that leaves the equations' range (an upward flow through the disk, a singular
    mass matrix, a non-finite residual) also counts as an overshoot, up to
    :data:`_HALVINGS` times in a row; the start's own failure, or the last one, is raised,
    and so is the last such failure when the iterations do not converge (it is the reason).
    Returns the unknowns and the residual norms."""
    history: list[float] = []
    step = np.zeros_like(z)
    failed, outside = 0, None
    for _ in range(max_iterations):
        delta = 1e-7  # the residual and its forward differences in one batched march
        try:
            batch = np.vstack([z, z + delta * np.eye(z.size)])
            values = _flight_residual(residual, batch, params)
        except (TrimError, ValueError) as error:
            failed, outside = failed + 1, error
            if not history or failed > _HALVINGS:
                raise
            step = 0.5 * step  # outside the range: back to halfway
            z = z - step
            continue
        failed = 0
        z, step, outcome = newton_update(values, history, z, step, tol, delta)
        if outcome == "converged":
            break
        if outcome == "singular":
            raise TrimError(
                f"propulsive trim at advance_ratio={params.advance_ratio}: the Newton Jacobian "
                f"is singular at iteration {len(history)} (residual norm {history[-1]:.3g})",
                history,
                params,
            )
    else:
        if outside is not None:  # the iterations kept leaving the range: that is the reason
            raise outside
        raise TrimError(
            f"propulsive trim at advance_ratio={params.advance_ratio} did not converge in "
            f"{max_iterations} iterations",
            history,
            params,
        )
    return z, history


def _flight_residual(residual, z, params: RotorBodyParameters):
    """``residual(z)``, a non-finite value or an upward flow through the disk reported as
    what to change (:class:`TrimError` and ValueError naming the parameters)."""
    try:
        with np.errstate(all="ignore"):  # non-finite values are refused below
            values = residual(z)
    except np.linalg.LinAlgError:
        raise TrimError(
            f"propulsive trim at advance_ratio={params.advance_ratio} diverged: the blade "
            "motion over the revolution left the equations' range (a singular mass matrix)",
            [],
            params,
        ) from None
    except InflowRangeError as error:
        raise ValueError(
            f"the trim at advance_ratio={params.advance_ratio:g}, fuselage_drag="
            f"{params.fuselage_drag:g} needs the disk tilted so far forward that {error}: lower "
            "advance_ratio or fuselage_drag"
        ) from None
    if not np.all(np.isfinite(values)):
        raise TrimError(
            f"propulsive trim at advance_ratio={params.advance_ratio} diverged: its residual "
            "became infinite or NaN",
            [],
            params,
        )
    return values


def autopilot_trim(
    params: RotorBodyParameters,
    condition: str = "air",
    steps: int | None = None,
    span_points: int = 8,
    tol: float = 1e-9,
    max_revolutions: int = 2000,
    gain: float = 0.7,
    inflow: str = "peters-he",
    ordering: str = "eps2",
    blade_model: str | None = None,
) -> Trim:
    """The same propulsive trim by the autopilot method (Peters, Kim & Chen, "Calculation of
    trim settings for a helicopter rotor by an optimized automatic controller", J. Guidance
    7(5), 1984): the equations are marched in time while a controller moves the trim
    variables, revolution by revolution, ``u <- u - g G (mean loads - targets)``. Its gain
    matrix G is the inverse sensitivity of the one-revolution mean loads to the trim
    variables, computed once at the start from the uniform-inflow model (the "simpler model";
    the method needs only an approximate G). It stops when the loads are within ``tol`` of
    their targets and the state repeats after a revolution within ``tol``; it is slow where
    the lag mode is lightly damped (the transient decays at the lag mode's rate).
    """
    problem = _problem(params, condition, steps, span_points, inflow, ordering, blade_model)
    simple = _problem(params, condition, steps, span_points, "uniform", ordering, blade_model)
    m = 5 if problem.free_body else 3
    u = np.zeros(m)
    u[0] = problem.collective
    # the gain matrix, once, from the uniform-inflow model's one-revolution response
    delta = 1e-6
    batch = np.vstack([u, u + delta * np.eye(m)])
    x_simple = np.broadcast_to(simple.start, (m + 1, simple.start.size))
    u_batch = _controls(batch, problem.free_body)
    _, _, force, body = simple.marcher.march(x_simple, u_batch, simple.marcher.steps)
    e = simple.errors(force, body)
    controller = np.linalg.inv(((e[1:] - e[0]) / delta).T)
    x = problem.start.copy()
    history: list[float] = []
    for _ in range(max_revolutions):
        revolution = problem.marcher.steps  # the controller acts once per revolution
        x_end, _, force, body = problem.marcher.march(
            x, _controls(u, problem.free_body), revolution
        )
        error = problem.errors(force, body)
        history.append(max(float(np.abs(error).max()), float(np.abs(x_end - x).max())))
        if history[-1] < tol:
            break
        u = u - gain * controller @ error
        x = x_end
    else:
        raise TrimError(
            f"autopilot trim at advance_ratio={params.advance_ratio} did not converge in "
            f"{max_revolutions} revolutions",
            history,
            params,
        )
    uu, states, force, _ = problem.final_march(np.concatenate([x, u]))
    return problem.package(uu, states, force, history, "autopilot")


def _controls(values, free_body: bool):
    """(theta_0, theta_1c, theta_1s, alpha_p, alpha_r) from the unknowns."""
    values = np.asarray(values)
    if free_body:
        return values
    zeros = np.zeros((*values.shape[:-1], 2))
    return np.concatenate([values, zeros], axis=-1)
