"""Continuation of the propulsive trim in one parameter, through the 1/rev lag resonance.

Along an omega_h sweep in forward flight a cyclic lag mode's rotating frequency passes 1/rev
(Nb = 3 near omega_h = 1.05, Nb = 4 near 0.92 at mu = 0.2): the 1P lag response resonates,
lightly damped (the blades' aerodynamic lag damping only, Re s about -0.005 per rev), and its
amplitude grows to 0.3-0.9 rad peak to peak. The response is then nonlinear in the blade
angles and, like a softening Duffing oscillator's, its branch folds: at mu = 0.2, Nb = 4 the
trim continued from below ends at omega_h = 0.9140 (lag peak to peak 0.29 rad) while another,
of larger amplitude (0.80 rad at 0.915), exists from below 0.906 to 0.9235, joined to the first
by an unstable branch between the folds. A Newton trim from its neighbour, or from the hover
start, fails there or lands on either branch.

:func:`continued_trim` follows the branch of periodic trims from a converged trim (``start``)
to the parameter value asked for:

1. **Natural continuation with step control**: Newton (multiple shooting, the unknowns of
   :mod:`rotorbody.trim.shooting`) at the next value, from the secant predictor through the last two
   trims; a step that does not converge is halved, one that converges in few iterations is
   doubled.
2. **Pseudo-arclength** where the steps shrink below :data:`FOLD_STEP` of the interval (a fold:
   the branch turns back in the parameter): the parameter joins the unknowns, with the
   constraint ``t . (x - x_predicted) = 0`` on the tangent t (Keller, "Numerical solution of
   bifurcation and nonlinear eigenvalue problems", in *Applications of Bifurcation Theory*,
   1977; Allgower & Georg, *Numerical Continuation Methods*, 1990, ch. 2); d(residual)/d
   (parameter) by a forward difference. The branch is followed around the fold, along the
   unstable branch and around the second fold, until the parameter passes the value asked for;
   Newton at that value from the interpolated point then gives the trim.

So a sweep upward takes the branch continued from below up to its fold and, beyond it, the
branch the solution curve reaches next: the quasi-static sweep of a flight test, with its jump
at the fold. Where no periodic trim is reached within :data:`ARCLENGTH_STEPS` steps, a
:class:`TrimError` names the cause (the lag resonance) and what to change.
"""

from __future__ import annotations

import math
from dataclasses import fields

import numpy as np

from rotorbody.errors import ConvergenceError
from rotorbody.model.params import RotorBodyParameters
from rotorbody.trim.propulsive import TrimProblem, multiple_shooting, trim_problem
from rotorbody.trim.shooting import node_residual
from rotorbody.trim.state import StartError, Trim, TrimError

__all__ = ["continued_trim"]

FOLD_STEP = 1.0 / 8.0
"""A natural step below this fraction of the interval to go means a fold: pseudo-arclength
(three halvings: near the 1/rev lag resonance a step that fails three times is past a fold)."""
ARCLENGTH_STEPS = 80
"""The most pseudo-arclength steps of one continuation."""
_TOLERANCE = 1e-10  # the trims' residual tolerance (rotorbody.trim.propulsive.propulsive_trim)
_ITERATIONS = 6  # Newton iterations of one continuation step (3-4 where it converges)
_CORRECTOR = 8  # Newton iterations of one pseudo-arclength corrector


def swept_parameter(params: RotorBodyParameters, other: RotorBodyParameters) -> str | None:
    """The one numeric parameter in which two parameter sets differ (a sweep's), or None."""
    differ = [f.name for f in fields(params) if getattr(params, f.name) != getattr(other, f.name)]
    if len(differ) != 1:
        return None
    value = getattr(params, differ[0])
    return differ[0] if isinstance(value, float | int) and not isinstance(value, bool) else None


def continued_trim(
    params: RotorBodyParameters,
    start: Trim,
    parameter: str | None = None,
    around_folds: bool = True,
) -> Trim:
    """The propulsive trim at ``params`` on the branch continued from ``start``.

    Natural continuation in ``parameter``, and around a fold by pseudo-arclength (module
    docstring).

    Parameters
    ----------
    params : RotorBodyParameters
        Where the trim is wanted.
    start : Trim
        A converged propulsive trim of the same problem (condition air, blade model, Nb,
        steps, inflow) whose parameters differ from ``params`` in ``parameter`` only.
    parameter : str, optional
        The swept parameter (default: the one in which ``params`` and ``start.params``
        differ).
    around_folds : bool
        Follow the branch around a fold by pseudo-arclength (step 2 of the module
        docstring); False stops at a fold with :class:`TrimError` (natural continuation
        only: the branch through ``start`` alone).

    Returns
    -------
    Trim
        The trim at ``params`` on ``start``'s branch.

    Raises
    ------
    StartError
        ``start`` is not a trim of this problem in one parameter.
    TrimError
        The branch reaches no periodic trim at the value (its cause and what to change).

    Examples
    --------
    >>> from rotorbody import RotorBodyParameters
    >>> from rotorbody.trim.continuation import continued_trim
    >>> from rotorbody.trim.propulsive import propulsive_trim
    >>> first = propulsive_trim(RotorBodyParameters(advance_ratio=0.2))
    >>> next_ = continued_trim(RotorBodyParameters(advance_ratio=0.21), first)
    >>> next_.params.advance_ratio, next_.settings.method
    (0.21, 'newton')
    """
    parameter = parameter or swept_parameter(params, start.params)
    if parameter is None or swept_parameter(params, start.params) != parameter:
        raise StartError(
            "continued_trim needs a start trim whose parameters differ from the target's in "
            "one numeric parameter (valid: a neighbour along a sweep)"
        )
    if start.settings.condition != "air" or not start.periodic:
        raise StartError("continued_trim continues a forward-flight trim (condition air)")
    branch = _Branch(params, start, parameter)
    return branch.trim_at(float(getattr(params, parameter)), around_folds)


class _Branch:
    """The branch of trims in ``parameter`` through a start trim: its problems (one per
    parameter value, cached), the unknowns of a trim, and the continuation steps."""

    def __init__(self, params: RotorBodyParameters, start: Trim, parameter: str) -> None:
        self.params, self.parameter = params, parameter
        self.settings = start.settings
        self._problems: dict[float, TrimProblem] = {}
        value = float(getattr(start.params, parameter))
        self.points = [(self.unknowns(start, value), value)]  # converged (w, value), in order

    def problem(self, value: float) -> TrimProblem:
        if value not in self._problems:
            s = self.settings
            self._problems[value] = trim_problem(
                self.params.replace(**{self.parameter: value}),
                "air",
                s.steps_per_rev,
                s.span_points,
                s.inflow,
                s.ordering,
                s.blade_model,
                hover_start=False,
            )
        return self._problems[value]

    def unknowns(self, trim: Trim, value: float) -> np.ndarray:
        """The multiple-shooting unknowns (nodes, controls) of a trim."""
        problem = self.problem(value)
        z, samples = problem.first_unknowns(trim)
        m = problem.marcher
        return np.concatenate([samples[: m.segment].ravel(), z[m.size :]])

    def solve(self, w: np.ndarray, value: float, iterations: int = _ITERATIONS):
        """Newton at ``value`` from ``w``: ``(w, iterations)`` or None where it fails."""
        problem = self.problem(value)
        p = self.params.replace(**{self.parameter: value})
        try:
            uu, states, force, final, history = multiple_shooting(
                problem, p, _TOLERANCE, iterations, w
            )
        except (ConvergenceError, ValueError, ArithmeticError):
            return None
        if history[-1] >= _TOLERANCE:  # the final march's residual, as propulsive_trim's
            history.append(final)
        trim = problem.package(uu, states, force, history, "newton")
        return self.unknowns(trim, value), len(history), trim

    def trim_at(self, target: float, around_folds: bool = True) -> Trim:
        """Natural continuation to ``target``, then (``around_folds``) pseudo-arclength past a
        fold. The first step is half the interval (a caller comes here where Newton from the
        start at the target, the whole step, failed)."""
        value0 = self.points[-1][1]
        interval = target - value0
        step = 0.5 * interval
        trim = None
        while abs(self.points[-1][1] - target) > 1e-14 * max(1.0, abs(target)):
            value = self.points[-1][1]
            step = math.copysign(min(abs(step), abs(target - value)), interval)
            found = self.solve(self._predicted(value + step), value + step)
            if found is None:
                step /= 2.0
                if abs(step) < FOLD_STEP * abs(interval):
                    if not around_folds:
                        raise self._error(target, "the branch folds before it")
                    return self._around_fold(target)
                continue
            w, iterations, trim = found
            self.points.append((w, value + step))
            if iterations <= 3:
                step *= 2.0
        if trim is None:  # the start is at the target already
            found = self.solve(self.points[-1][0], target)
            if found is None:
                raise self._error(target, "the start does not converge at its own value")
            trim = found[2]
        return trim

    def _predicted(self, value: float) -> np.ndarray:
        """The secant predictor through the last two trims (the last alone at first)."""
        w1, v1 = self.points[-1]
        if len(self.points) < 2:
            return w1
        w0, v0 = self.points[-2]
        return w1 + (w1 - w0) * (value - v1) / (v1 - v0)

    def _around_fold(self, target: float) -> Trim:
        """Pseudo-arclength from the last trims until the parameter passes ``target``."""
        x = np.append(*self.points[-1])
        tangent = self._tangent(x, math.copysign(1.0, target - x[-1]))
        size = 0.5 * abs(target - x[-1]) + 1e-3
        for _ in range(ARCLENGTH_STEPS):
            result = self._corrected(x, tangent, size)
            if result is None:
                size /= 2.0
                if size < 1e-6:
                    break
                continue
            new, iterations = result
            passed = (new[-1] - target) * (x[-1] - target) <= 0.0
            if passed:  # interpolate to the target, then Newton there
                t = (target - x[-1]) / (new[-1] - x[-1])
                found = self.solve(x[:-1] + t * (new[:-1] - x[:-1]), target)
                if found is not None:
                    return found[2]
            previous, x = x, new
            secant = x - previous
            tangent = secant / np.linalg.norm(secant)
            if iterations <= 3:
                size *= 1.5
        raise self._error(target, "the branch of periodic trims reaches no trim there")

    def _residual(self, w: np.ndarray, value: float, jacobian: bool = True):
        problem = self.problem(value)
        m = problem.marcher
        g, j, _, _ = node_residual(m, problem.goal, problem.free_body, w, jacobian)
        return g, j

    def _augmented(self, x: np.ndarray, along=None):
        """The residual and its Jacobian in (w, value): d/d(value) by a forward difference,
        or ``along`` (that column, from an earlier iterate: the corrector's chord)."""
        w, value = x[:-1], float(x[-1])
        g, j = self._residual(w, value)
        if along is None:
            delta = 1e-7 * max(1.0, abs(value))
            g_plus, _ = self._residual(w, value + delta, jacobian=False)
            along = (g_plus - g) / delta
        return g, np.column_stack([j, along])

    def _tangent(self, x: np.ndarray, direction: float) -> np.ndarray:
        """The unit tangent of the branch at x (the null vector of the augmented Jacobian),
        oriented along ``direction`` in the parameter."""
        _, jacobian = self._augmented(x)
        tangent = np.linalg.svd(jacobian)[2][-1]
        return tangent * math.copysign(1.0, tangent[-1] * direction)

    def _corrected(self, x: np.ndarray, tangent: np.ndarray, size: float):
        """One pseudo-arclength step of length ``size``: ``(x, iterations)`` or None."""
        predicted = x + size * tangent
        y = predicted.copy()
        along = None  # d(residual)/d(value), taken at the predictor for every iteration
        for k in range(_CORRECTOR):
            try:
                g, jacobian = self._augmented(y, along)
                along = jacobian[:, -1]
            except (ConvergenceError, ValueError, ArithmeticError, np.linalg.LinAlgError):
                return None
            if not np.all(np.isfinite(g)):
                return None
            if np.linalg.norm(g) < _TOLERANCE:
                return y, k
            system = np.vstack([jacobian, tangent])
            rhs = -np.append(g, tangent @ (y - predicted))
            try:
                y = y + np.linalg.solve(system, rhs)
            except np.linalg.LinAlgError:
                return None
        g, _ = self._residual(y[:-1], float(y[-1]), jacobian=False)
        return (y, _CORRECTOR) if np.linalg.norm(g) < 1e-8 else None

    def _error(self, target: float, why: str) -> TrimError:
        p = self.params.replace(**{self.parameter: target})
        return TrimError(
            f"propulsive trim at advance_ratio={p.advance_ratio:g}, {self.parameter}="
            f"{target:g}: {why} (continued from {self.parameter}={self.points[0][1]:g} over "
            f"{len(self.points) - 1} steps)",
            [],
            p,
        )
