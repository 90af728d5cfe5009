"""Propulsive trims of many parameter sets at once: one batched march for a group of points.

A sweep or a design study trims the same equations at many parameter points. The time
marching of :mod:`rotorbody.trim.propulsive` costs mostly per call of the generated code, not per
trajectory, so :func:`propulsive_trims` stacks the points that share a structure along a
leading axis of the arrays and runs their Newton iterations in lockstep: every iteration is
one march of all the points' residuals and forward differences, shape (points, unknowns + 1,
state).

Points are grouped by what fixes the arrays' shapes and the time grid: condition, blade model,
Nb, steps per rev, the cyclic symmetry, the integrator, span points, inflow model and power,
hinge offset, rotor speed and the active structural components. Within a group the points may
differ in every other parameter (the lag and interblade stiffness and damping, the advance
ratio, the thrust, the Lock number, the drag, the body...). The per-point numbers enter the
generated structural and section code as arrays (points, 1, ..., rows) and the aerodynamic
coefficients as arrays (points, 1, 1, 1); everything else is the one-point code.

Each point follows the update rule of the one-point single shooting
(``propulsive_trim(..., shooting="single")``: Newton with the step halved on overshoot, the
same stopping tests and final march), so its trim equals that one to round-off (0.0), and
the default one-point trim (multiple shooting, the same discrete equations) to the Newton
tolerance (tested to 1e-10), where the trim is unique. A point that needs more than that rule
(an iterate outside the equations' range, a singular Jacobian, a non-finite residual, or no
convergence in :data:`LOCKSTEP_ITERATIONS`) leaves the batch and is trimmed alone by
:func:`~rotorbody.trim.propulsive.propulsive_trim`, which gives its trim or its error: a failing
point fails alone, with its reason. Points with
structural flap-lag coupling or pitch-lag coupling (their structure turns with the pitch) are
trimmed alone.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Iterable
from types import SimpleNamespace
from typing import cast

import numpy as np

from rotorbody.aero.inflow.base import InflowRangeError, stack_flows
from rotorbody.errors import ConvergenceError
from rotorbody.model.params import RotorBodyParameters
from rotorbody.numerics.exponential import ExponentialStep
from rotorbody.trim.marching import Marcher
from rotorbody.trim.newton import newton_update
from rotorbody.trim.propulsive import (
    TrimProblem,
    propulsive_trim,
    shooting_residual,
    trim_problem,
)
from rotorbody.trim.shooting import DELTA, trim_variables
from rotorbody.trim.state import Trim

__all__ = ["propulsive_trims"]

LOCKSTEP_ITERATIONS = 10
"""Newton iterations in lockstep; a point not converged by then is trimmed alone (a batch
converges in 4-7; the long tail near a cyclic lag frequency of 1/rev would march its few
points step by step, where the one-point multiple shooting takes all steps at once)."""


def propulsive_trims(
    param_sets: Iterable[RotorBodyParameters],
    condition: str = "air",
    steps: int | None = None,
    span_points: int = 8,
    tol: float = 1e-10,
    max_iterations: int = 25,
    inflow: str = "peters-he",
    ordering: str = "eps2",
    integrator: str = "auto",
) -> list[Trim | Exception]:
    """The propulsive trim of every parameter set (module docstring), in their order.

    The points are trimmed in one stacked batch, Newton in lockstep; a point in trouble is
    trimmed alone. The blade model is each point's parameter ``blade_model``; the cyclic
    symmetry is used.

    Parameters
    ----------
    param_sets : iterable of RotorBodyParameters
        The points.
    condition, steps, span_points, tol, max_iterations, inflow, ordering, integrator
        As :func:`rotorbody.trim.propulsive.propulsive_trim`, for every point.

    Returns
    -------
    list of Trim or Exception
        Each point's :class:`~rotorbody.trim.state.Trim`, or the exception its one-point trim
        raises (:class:`~rotorbody.trim.state.TrimError`, or ValueError for a parameter outside
        the trim's range), so that one failing point does not stop the others.

    Examples
    --------
    >>> from rotorbody import RotorBodyParameters
    >>> from rotorbody.trim.batched import propulsive_trims
    >>> points = [RotorBodyParameters(advance_ratio=mu) for mu in (0.15, 0.2)]
    >>> [round(trim.attitude[0], 3) for trim in propulsive_trims(points)]  # alpha_p, rad
    [0.016, 0.031]
    """
    sets = list(param_sets)
    results: list[Trim | Exception | None] = [None] * len(sets)
    groups: dict[tuple, list[tuple[int, TrimProblem]]] = {}
    for i, params in enumerate(sets):
        try:
            problem = trim_problem(
                params, condition, steps, span_points, inflow, ordering, None, True, integrator
            )
        except (ValueError, ConvergenceError) as error:
            results[i] = error
            continue
        key = _group_key(problem)
        groups.setdefault(key if key is not None else ("alone", i), []).append((i, problem))

    def alone(i: int) -> Trim | Exception:
        try:
            return propulsive_trim(
                sets[i],
                condition,
                steps,
                span_points,
                tol,
                max_iterations,
                inflow,
                ordering,
                integrator=integrator,
            )
        except (ValueError, ConvergenceError) as error:
            return error

    for members in groups.values():
        if len(members) == 1:
            results[members[0][0]] = alone(members[0][0])
            continue
        trims = _lockstep(members, tol, max_iterations)
        for (i, _), trim in zip(members, trims, strict=True):
            results[i] = trim if trim is not None else alone(i)
    return results  # type: ignore[return-value]


def _group_key(problem: TrimProblem) -> tuple | None:
    """What must be equal for points to share a batch; None: trim the point alone."""
    system, m = problem.system, problem.marcher
    s, p = system.structure, system.params
    if s._pitch_dependent or p.pitch_lag_coupling != 0.0:
        return None
    return (
        problem.free_body,
        m.steps,
        m.symmetric,
        m.exponential is None,
        m.size,
        s.n_blades,
        s.model.name,
        s.generated.ordering,
        system.span_points,
        system.inflow_model,
        p.inflow_power,
        p.hinge_offset,
        p.rotor_speed,
        tuple(name for name, _ in s._active_components),
    )


def _stacked_system(systems):
    """One system whose parameters are stacks over the points (module docstring): a copy of
    the first point's with the structure's component parameters (points, 1, 1, rows), the
    sections' values (points, 1, Nb, 1) and the aerodynamic coefficients (points, 1, 1, 1)."""
    first = systems[0]
    structure = copy.copy(first.structure)
    components = []
    for k, (name, _) in enumerate(first.structure._active_components):
        arrays = zip(*(s.structure._active_components[k][1] for s in systems), strict=True)
        components.append((name, tuple(np.stack(a)[:, None, None, :] for a in arrays)))
    structure.__dict__["_active_components"] = components  # the cached property, stacked
    sections = copy.copy(first.sections)
    sections.structure = structure
    sections._values = tuple(
        np.stack(a)[:, None] for a in zip(*(s.sections._values for s in systems), strict=True)
    )

    def column(name):
        return np.array([getattr(s.params, name) for s in systems])[:, None, None, None]

    stacked = copy.copy(first)
    stacked.structure, stacked.sections = structure, sections
    stacked.params = SimpleNamespace(
        n_blades=first.params.n_blades,
        rotor_speed=first.params.rotor_speed,
        is_isotropic=True,
        **{
            name: column(name)
            for name in ("advance_ratio", "drag_coefficient", "lift_slope", "lock_number")
        },
        solidity=column("solidity"),
    )
    return stacked


class _StackedMarcher(Marcher):
    """The marcher of :mod:`rotorbody.trim.marching` over a stack of points: arrays (points,
    ...)."""

    def __init__(self, problems: list[TrimProblem]) -> None:
        self.problems = problems
        m = problems[0].marcher
        systems = [p.system for p in problems]
        super().__init__(_stacked_system(systems), m.steps, math.nan, m.symmetric)
        if m.exponential is not None:  # each point's own linear part, (points, 1, size, size)
            steps = [p.marcher.exponential for p in problems]  # one structure: none is None
            self.exponential = ExponentialStep.stack(cast("list[ExponentialStep]", steps))
        self.failed: set[int] = set()

    def flows(self, u):
        """Each point's wake flow per trajectory, from its own system and thrust. A point whose
        disk leaves momentum theory is marked failed and takes the first point's flows, so
        that the batch goes on."""
        flows = []
        for k, problem in enumerate(self.problems):
            try:
                flows += problem.marcher.flow_list(u[k])
            except InflowRangeError:
                self.failed.add(k)
                flows += self.problems[0].marcher.flow_list(np.zeros_like(u[k]))
        return stack_flows(flows, np.shape(u)[:-1])


def _lockstep(members, tol: float, max_iterations: int) -> list[Trim | None]:
    """Newton shooting of a group in lockstep (the rule of
    rotorbody.trim.newton.shooting_newton per point); None for a point that must be trimmed
    alone."""
    problems = [problem for _, problem in members]
    marcher = _StackedMarcher(problems)
    free = problems[0].free_body
    goals = np.array([p.goal for p in problems])
    count = len(problems)
    z = np.array([p.unknowns() for p in problems])
    unknowns = z.shape[1]
    history: list[list[float]] = [[] for _ in range(count)]
    step = np.zeros_like(z)
    state = np.zeros(count, dtype=int)  # 0 iterating, 1 converged, 2 alone

    def evaluate(batch, by=marcher, goal=goals[:, None, :]):
        return shooting_residual(by, goal, free, batch)

    def each_alone(active, batch):
        """The active points' residuals one by one (after a batch failed): NaN for a failing
        point."""
        values = np.full(batch.shape, np.nan)
        for j, k in enumerate(active):
            try:
                values[j] = evaluate(batch[j], problems[k].marcher, goals[k])[0]
            except (np.linalg.LinAlgError, ValueError, ConvergenceError):
                pass
        return values

    stacked, marched = marcher, np.arange(count)  # the stack of the points still iterating
    for _ in range(min(max_iterations, LOCKSTEP_ITERATIONS)):
        active = np.flatnonzero(state == 0)
        if not active.size:
            break
        if active.size != marched.size:  # converged points leave the batched march
            stacked, marched = _StackedMarcher([problems[k] for k in active]), active
        batch = z[active, None, :] + DELTA * np.vstack([np.zeros(unknowns), np.eye(unknowns)])
        stacked.failed.clear()
        with np.errstate(all="ignore"):
            try:
                values = evaluate(batch, stacked, goals[active, None, :])[0]
            except (np.linalg.LinAlgError, ValueError, ConvergenceError):
                values = each_alone(active, batch)  # which point broke the batch: each alone
        for j, k in enumerate(active):
            if j in stacked.failed or not np.all(np.isfinite(values[j])):
                state[k] = 2
                continue
            z[k], step[k], outcome = newton_update(values[j], history[k], z[k], step[k], tol, DELTA)
            state[k] = {"converged": 1, "singular": 2}.get(outcome, 0)
    state[state == 0] = 2  # not converged in the lockstep: the one-point trim decides
    return _finish(problems, z, state, history, evaluate, tol)


def _finish(problems, z, state, history, evaluate, tol) -> list[Trim | None]:
    """The final march of the converged points (one batched march, or one each where the
    batch fails) and their Trims."""
    out: list[Trim | None] = [None] * len(problems)
    size = problems[0].marcher.size
    done = np.flatnonzero(state == 1)
    if not done.size:
        return out
    subset = _StackedMarcher([problems[k] for k in done])
    goals = np.array([problems[k].goal for k in done])[:, None, :]
    with np.errstate(all="ignore"):
        try:
            values, states, force = evaluate(z[done, None, :], subset, goals)
            finals = {
                k: (values[j, 0], states[:, j, 0], force[j, 0])
                for j, k in enumerate(done)
                if j not in subset.failed
            }
        except (np.linalg.LinAlgError, ValueError, ConvergenceError):
            finals = {}
            for k in done:
                try:
                    values, states, force = evaluate(z[k], problems[k].marcher, problems[k].goal)
                    finals[k] = (values, states, force)
                except (np.linalg.LinAlgError, ValueError, ConvergenceError):
                    pass
    for k, (values, states, force) in finals.items():
        final = float(np.linalg.norm(values))
        if not final < tol:
            continue  # the one-point trim gives its error
        trail = list(history[k])
        if trail[-1] >= tol:
            trail.append(final)
        uu = trim_variables(z[k, size:], problems[k].free_body)
        revolution = problems[k].marcher.revolution(states)
        out[k] = problems[k].package(uu, revolution, force, trail, "newton")
    return out
