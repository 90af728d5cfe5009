"""The trims: the hover equilibrium, and the propulsive trim in forward flight by periodic shooting.

**Hover** (:func:`hover_trim`, from :mod:`rotorbody.trim.hover`): every blade at the same
constant angles, Newton's method on the blades' and the body's equations at rest, the uniform
inflow equation and the thrust.

**Forward flight** (:func:`propulsive_trim`; the autopilot trim of
:mod:`rotorbody.trim.autopilot` is its check):

The helicopter flies at advance ratio mu with its body held at the trim attitude (alpha_p,
alpha_r) while the rotor settles into its periodic response; the trim then asks that, averaged
over a revolution,

* the rotor force balances the weight and the fuselage drag: ``F_z = C_T`` (the weight
  coefficient, the given thrust), ``F_x = -mu^2 f / 2`` (f the flat-plate area per pi R^2;
  x points aft, the air flows along +x), ``F_y = 0``;
* the moments about the c.g. balance: the body rows of the equations of motion, which hold the
  rotor's inertial and aerodynamic moments about the c.g. (the hub h_f above it and X_cg ahead),
  average to zero (weight and drag act at the c.g.).

Unknowns: collective, lateral and longitudinal cyclic (theta_0, theta_1c, theta_1s), body pitch
and roll, and the rotor's periodic state (blade angles and rates, inflow states) at psi = 0.

**Newton periodic shooting.** The equations are marched over one revolution (classical RK4, a
fixed number of steps per rev; q'' from the residual, which is linear in q'': its value at
q'' = 0 and its changes with unit blade accelerations, each component perturbed in its own
coordinates only, give the mass matrix exactly, :meth:`RotorBodySystem.residual_and_mass`)
and a Newton iteration drives ``[x(T) - x(0), mean loads - targets]`` to zero: residual and
forward-difference Jacobian from one batched march (a batch costs little more than one
trajectory), the step halved when it overshoots. One point is trimmed by multiple shooting
(:mod:`rotorbody.trim.shooting`: the state at every step an unknown, all the steps taken in one
batched step per iteration; the same discrete equations; far from hover its nodes start
from one march of the hover start); many parameter sets are trimmed in one batch by single
shooting in lockstep (:func:`rotorbody.trim.batched.propulsive_trims`). ``start=`` continues
from a neighbour's trim. Non-convergence raises :class:`~rotorbody.trim.state.TrimError`
with the residual history.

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

**Stiff blades.** The elastic models' higher bending modes (to about 47/rev for
``elastic-4``) would hold RK4 to 146 steps per rev, far more than the response needs. Their
trims march instead by the exponential step of :mod:`rotorbody.numerics.exponential` (ETDRK4, Cox &
Matthews 2002), which integrates a constant linear part L exactly: L is the Jacobian of the
blade rows at the start (the hover state, psi = 0), averaged over the Nb shifts of the blades
so that the cyclic symmetry holds; the rest of the equations (aerodynamics, inflow, the
nonlinear terms) is marched at fourth order with the same four right-hand sides per step. 24
steps per rev then give the elastic-hinged trim at mu = 0.2 within 1.6e-4 rad of a 256-step
RK4 trim (RK4 at its 64 stable steps: 1.7e-5; both limited by reverse flow, below), 8 times
faster; with reverse flow switched off, 4.5e-6 (24 steps) and 7e-8 (48).

Every trim returns a :class:`~rotorbody.trim.state.Trim` carrying its settings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rotorbody.aero.aeroelastic_system import AeroelasticSystem, aeroelastic_system
from rotorbody.aero.strip_theory import Controls
from rotorbody.model.params import RotorBodyParameters
from rotorbody.trim.hover import hover_trim, trim_angle_weights  # hover_trim: this module's API too
from rotorbody.trim.marching import STEPS, Marcher, stability_steps_needed, stable_steps
from rotorbody.trim.newton import flight_residual, shooting_newton
from rotorbody.trim.shooting import DELTA, load_errors, node_residual, trim_variables
from rotorbody.trim.state import StartError, Trim, TrimError, TrimSettings

__all__ = ["propulsive_trim"]


@dataclass(frozen=True)
class TrimProblem:
    """What both trim methods share: the system, the marcher, targets and the hover start."""

    system: AeroelasticSystem
    marcher: Marcher
    free_body: bool
    goal: np.ndarray
    start: np.ndarray  # the rotor state at psi = 0 from the hover trim
    collective: float
    ordering: str

    def errors(self, force, body):
        """Mean force minus its goal, and (free body) the mean c.g. moments."""
        return load_errors(force, body, self.goal, self.free_body)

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

    def first_unknowns(self, start: Trim | None):
        """The shooting's first unknowns, and the states at the revolution's steps they
        start from: :meth:`unknowns` with the hover start at every step, or a neighbouring
        trim's own (continuation along a sweep), which must have this problem's steps per
        rev, coordinates, inflow states and condition."""
        m = self.marcher
        if start is None:
            return self.unknowns(), np.broadcast_to(self.start, (m.steps, m.size))
        condition = "air" if self.free_body else "clamped"
        fits = (
            start.steps_per_rev == m.steps
            and start.q.shape == (m.steps, m.n)
            and start.inflow_states.shape == (m.steps, m.ns)
            and start.settings.condition == condition
        )
        if not fits:
            raise StartError(
                f"start= is a trim with {start.steps_per_rev} steps per rev and "
                f"{start.q.shape[-1]} coordinates ({start.settings.condition}): valid is a "
                f"trim with {m.steps} steps and {m.n} coordinates ({condition}), the same "
                "blade model, Nb and inflow"
            )
        nb = m.nb_dofs
        samples = np.concatenate([start.q[:, :nb], start.qd[:, :nb], start.inflow_states], 1)
        c = start.controls
        controls = [c.collective, c.cos_cyclic, c.sin_cyclic]
        controls += list(start.attitude) if self.free_body else []
        return np.concatenate([samples[0], controls]), samples

    def final_march(self, z):
        """March the trim once more at the unknowns z: the full controls, the states at the
        revolution's steps, the mean force and the residual norm of
        :meth:`shooting_residual`."""
        values, states, force = self.shooting_residual(z)
        uu = trim_variables(z[self.marcher.size :], self.free_body)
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
            "rk4" if m.exponential is None else "exponential",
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
            system=system,
        )


def shooting_residual(marcher: Marcher, goal, free_body: bool, z):
    """The shooting residual ``[x_end - S x0, mean loads - targets]`` for unknowns z (..., m)
    (state at psi = 0, then the controls), with the marched states at the steps and the mean
    force; ``goal`` broadcasts against the force (one point's, or a stack's)."""
    size = marcher.size
    x0, u = z[..., :size], trim_variables(z[..., size:], free_body)
    x_end, states, force, body = marcher.march(x0, u)
    gap = x_end - marcher.target_state(x0)
    values = np.concatenate([gap, load_errors(force, body, goal, free_body)], axis=-1)
    return values, states, force


def trim_problem(
    params,
    condition,
    steps,
    span_points,
    inflow,
    ordering,
    blade_model=None,
    symmetry=True,
    integrator="auto",
    hover_start: bool = True,
) -> TrimProblem:
    """The trim problem of ``params`` (:func:`propulsive_trim`'s arguments); ``hover_start``
    False leaves out the hover trim that starts Newton from nothing (a continuation starts from
    its neighbour's unknowns), except for the exponential integrator, whose linear part is
    taken about it."""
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
    integrator = _integrator(integrator, system.structure)
    if steps is None:
        steps = STEPS if integrator == "exponential" else stable_steps(system.structure)
    elif integrator == "rk4" and steps < (need := stability_steps_needed(system.structure)):
        raise ValueError(
            f"steps={steps!r} RK4 steps per revolution: valid >= {need} for this blade model "
            "(its highest structural frequency times the step must stay inside RK4's stability "
            "limit); None chooses it, or integrator='exponential'"
        )
    marcher = Marcher(system, steps, target, symmetry)
    mu, drag = params.advance_ratio, params.fuselage_drag
    nb = marcher.nb_dofs
    start, collective = np.zeros(marcher.size), 0.0
    if hover_start or integrator == "exponential":
        # the start: the hover trim of the isolated rotor at the same thrust (its own system)
        hover = aeroelastic_system(
            system.params.replace(advance_ratio=0.0), "clamped", system.blade_model, inflow=inflow
        )
        trim = hover_trim(hover, target)
        start[:nb] = trim.q[0, :nb]
        start[2 * nb : 2 * nb + marcher.ns] = trim.inflow_states[0]
        collective = trim.controls.collective
    goal = np.array([-0.5 * mu**2 * drag, 0.0, target])
    problem = TrimProblem(system, marcher, condition == "air", goal, start, collective, ordering)
    if integrator == "exponential":
        first = trim_variables(problem.unknowns()[marcher.size :], problem.free_body)
        marcher.use_exponential(start, first)
    return problem


def _integrator(integrator: str, structure) -> str:
    """ "rk4" or "exponential" from the argument; "auto": the exponential step where RK4
    would need more than :data:`STEPS` steps per rev for the blade model's stiffness."""
    if integrator not in ("auto", "rk4", "exponential"):
        raise ValueError(
            f"integrator={integrator!r} is invalid: valid are 'auto', 'rk4' and 'exponential'"
        )
    if integrator == "auto":
        return "exponential" if stability_steps_needed(structure) > STEPS else "rk4"
    return integrator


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
    integrator: str = "auto",
    shooting: str = "multiple",
    start: Trim | None = None,
    fallback: bool = True,
) -> Trim:
    """The propulsive trim at ``params.advance_ratio`` (module docstring), Newton shooting.

    Parameters
    ----------
    params : RotorBodyParameters
        The configuration.
    condition : {"air", "clamped"}
        "air" trims the five variables of the module docstring; "clamped" holds the body level
        and trims the collective and cyclics to the force alone.
    steps, span_points : int, optional
        Steps per revolution (None: 24, :data:`STEPS`, within 1e-4 rad of 192 at mu = 0.2; or
        for RK4 more where the blade model needs them, :func:`stable_steps`) and
        Gauss-Legendre points over each blade's span (8).
    tol, max_iterations : float, int
        Newton stops when its residual is below ``tol`` (1e-10), or residual and step are
        below 1e-6 with the final march below ``tol``, within ``max_iterations`` (25); near
        the solution it holds its Jacobian (chord steps, :func:`shooting_newton`), down to
        ``tol`` x 1e-4.
    inflow, ordering, blade_model : str
        The inflow model (``"peters-he"``), the ordering (``"eps2"`` or ``"exact"``) and the
        blade model (default ``params.blade_model``).
    symmetry : bool, default True
        Shoot over 1/Nb rev where the rotor's cyclic symmetry allows it (module docstring);
        False marches the whole revolution (the same trim, Nb times the work).
    integrator : {"auto", "rk4", "exponential"}
        "exponential": ETDRK4 about the blades' linear part (module docstring, "Stiff
        blades"); "auto" takes it where RK4 would need more than 24 steps per rev.
    shooting : {"multiple", "single"}
        The state at every step an unknown (:mod:`rotorbody.trim.shooting`), or the segment
        marched step after step: the same trim to 3e-14 rad at mu = 0.2. Far from hover,
        multiple shooting from one march of the hover start decides where it fails.
    start : Trim, optional
        A neighbouring trim (the same blade model, Nb, steps and inflow, else
        :class:`StartError`) whose states and controls start Newton instead of the hover trim.
    fallback : bool, default True
        Where the start from ``start`` fails, the hover start decides; False raises its
        failure (to follow one branch: :func:`rotorbody.trim.continuation.continued_trim`).

    Returns
    -------
    Trim
        The periodic trim, its samples over one revolution.

    Examples
    --------
    >>> from rotorbody import RotorBodyParameters
    >>> from rotorbody.trim.propulsive import propulsive_trim
    >>> trim = propulsive_trim(RotorBodyParameters(advance_ratio=0.2))
    >>> trim.azimuth.size, round(trim.controls.collective, 3)
    (24, 0.152)
    """
    setup = (steps, span_points, inflow, ordering, blade_model, symmetry, integrator)
    # a neighbour alone needs no hover start
    problem = trim_problem(params, condition, *setup, hover_start=start is None or fallback)
    if shooting not in ("multiple", "single"):
        raise ValueError(f"shooting={shooting!r} is invalid: valid are 'multiple' and 'single'")
    solution = _solve(problem, params, tol, max_iterations, shooting, start, fallback)
    uu, states, force, final, history = solution
    if final >= tol or history[-1] >= tol:
        history.append(final)
    if final >= tol:
        what = f"the final residual {final:.3g} is above tol={tol:g}"
        where = f"advance_ratio={params.advance_ratio}"
        raise TrimError(f"propulsive trim at {where} did not converge: {what}", history, params)
    return problem.package(uu, states, force, history, "newton")


def _solve(
    problem: TrimProblem, params, tol: float, max_iterations: int, shooting: str, start, fallback
):
    """The shooting of :func:`propulsive_trim`: from the neighbour's trim where given, then
    from the hover start; multiple shooting then tries once more from the nodes of one march
    from the hover start (its first step is single shooting's: far from hover, e.g.
    mu = 0.6, the nodes all at the hover state lead astray). The first that converges, else
    the last one's error."""
    m, free = problem.marcher, problem.free_body
    hover, _ = problem.first_unknowns(None)
    neighbour = None if start is None else problem.first_unknowns(start)

    def multiple(z, states):
        w = np.concatenate([states[: m.segment].ravel(), z[m.size :]])  # nodes, controls
        return multiple_shooting(problem, params, tol, max_iterations, w)

    def marched():
        u = trim_variables(hover[m.size :], free)
        states = flight_residual(lambda z: m.march(z, u)[1], hover[: m.size], params)
        return multiple(hover, states)

    attempts = []
    if shooting == "single":
        if neighbour is not None:
            attempts.append(
                lambda: _single_shooting(problem, params, tol, max_iterations, neighbour[0])
            )
        attempts.append(lambda: _single_shooting(problem, params, tol, max_iterations, hover))
    else:
        if neighbour is not None:
            attempts.append(lambda: multiple(*neighbour))
        attempts += [
            lambda: multiple(hover, np.broadcast_to(problem.start, (m.segment, m.size))),
            marched,
        ]
    if neighbour is not None and not fallback:
        attempts = attempts[:1]
    for attempt in attempts[:-1]:
        try:
            return attempt()
        except (TrimError, ValueError):
            continue
    return attempts[-1]()


def _single_shooting(problem: TrimProblem, params, tol: float, max_iterations: int, z):
    """Newton single shooting from the unknowns z: the controls, the revolution's states,
    the mean force, the final residual norm and the residual history."""

    def evaluate(z, jacobian=True):  # the residual and its differences in one batched march
        if not jacobian:
            return problem.shooting_residual(z[None])[0][0], None
        batch = np.vstack([z, z + DELTA * np.eye(z.size)])
        values = problem.shooting_residual(batch)[0]
        return values[0], (values[1:] - values[0]).T / DELTA

    z, history = shooting_newton(evaluate, z, params, tol, max_iterations)
    return (*problem.final_march(z), history)


def multiple_shooting(problem: TrimProblem, params, tol: float, max_iterations: int, start):
    """Newton multiple shooting (:mod:`rotorbody.trim.shooting`) from the unknowns ``start`` (the
    nodes, then the controls): what :func:`_single_shooting` returns."""
    m, goal, free = problem.marcher, problem.goal, problem.free_body
    last = {}  # the last evaluation: where Newton stops without a step, the final one

    def evaluate(w, jacobian=True):  # the residual and its Jacobian: one batched step
        last["w"], last["result"] = w.copy(), node_residual(m, goal, free, w, jacobian)
        return last["result"][:2]

    w, history = shooting_newton(evaluate, start, params, tol, max_iterations)
    if np.array_equal(last["w"], w):
        g, _, nodes, force = last["result"]
    else:
        g, _, nodes, force = flight_residual(
            lambda v: node_residual(m, goal, free, v, jacobian=False), w, params
        )
    final = float(np.linalg.norm(g))
    if final >= tol:
        raise TrimError(f"multiple shooting: final residual {final:.3g}", history, params)
    uu = trim_variables(w[m.segment * m.size :], free)
    return uu, m.revolution(nodes), force, final, history
