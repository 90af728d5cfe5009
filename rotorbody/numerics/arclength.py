"""A branch of periodic orbits continued by pseudo-arclength, its folds, and its orbits at one
value of the parameter.

The branch is the curve g(u) = 0 of a harmonic balance (:mod:`rotorbody.numerics.harmonic_balance`:
u = (X, a, omega, p), N equations in N + 1 unknowns), from a Hopf point (a = 0).

- **Continuation.** Pseudo-arclength (Keller, "Numerical solution of bifurcation and nonlinear
  eigenvalue problems", 1977; Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed.,
  2010, sec. 4.4): a prediction along the tangent (the null vector of dg/du), corrected on the
  hyperplane normal to it. The arclength is measured in the bifurcation diagram's scaled
  plane (a / a_s, p / p_s), so the points are evenly spaced on the figure. The step grows by
  1.5 after each accepted correction and halves after a refused one: one whose Newton's method
  failed, whose correction is longer than half the step (it has left the branch near the
  prediction, where the branch turns sharply), or whose secant from the last point goes back
  along the tangent. It passes folds, where p is extreme along the branch.
- **Folds.** A fold is located by Brent's bounded search for the extreme of p(a) about the
  point where p is extreme among its neighbours (a is a regular coordinate there).
- **Orbits at a value.** The located folds are inserted among the points first (a value
  between a fold's p and its neighbours' is crossed twice between them). Where the branch
  crosses p = value between two points, Newton's method with p held from the point
  interpolated between them gives the crossing if its amplitude lies between theirs; else
  Brent's method on p(a) - value between their amplitudes (each p(a) the balance solved with
  a held) finds it. A fold missed by the fold search (narrower than the step) can hide two
  crossings between two points.

The balance is any object with ``solve``, ``tangent``, ``orbit``, ``amplitude_scale`` and
``parameter_scale`` as :class:`~rotorbody.numerics.harmonic_balance.HarmonicBalance` has them.
``tests/test_harmonic_balance.py`` checks the continuation and the fold against the closed
forms of Bautin's normal form.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from rotorbody.errors import ConvergenceError


@dataclass(frozen=True)
class Fold:
    """A fold of the branch, where p is extreme along it (:func:`continue_branch`).

    Parameters
    ----------
    parameter, amplitude : float
        p and a at the fold.
    index : int
        The branch point (of the list :func:`continue_branch` returns) where p is extreme
        among the points.
    point : ndarray
        u at the fold.

    Examples
    --------
    >>> import numpy as np
    >>> from rotorbody.numerics.arclength import Fold
    >>> Fold(-0.25, 0.707, 3, np.zeros(3)).index
    3
    """

    parameter: float
    amplitude: float
    index: int
    point: np.ndarray = field(repr=False)


def continue_branch(
    balance: Any,
    u: np.ndarray,
    step: float,
    max_points: int,
    parameter_range: tuple[float, float] = (-math.inf, math.inf),
    max_amplitude: float = math.inf,
    max_step: float | None = None,
    progress: Callable[[int, int], None] | None = None,
    stop: Callable[[np.ndarray], bool] | None = None,
    first_step: float | None = None,
) -> tuple[list[Any], list[Fold]]:
    """The branch from a point u by pseudo-arclength (module docstring), towards growing
    amplitude, until ``max_points`` or it leaves the parameter range or the amplitude.

    Parameters
    ----------
    balance : HarmonicBalance
        The balance (module docstring).
    u : ndarray
        A point of the branch (a Hopf point: a = 0).
    step, max_step : float
        The step and the largest step in the scaled plane (a / a_s, p / p_s); the step grows
        by 1.5 after each accepted correction and halves after a refused one.
    max_points : int
    parameter_range : (float, float)
    max_amplitude : float
    progress : callable, optional
        Called with the points done and ``max_points``.
    stop : callable, optional
        ``stop(u)``: end the branch after the point u where it is true.
    first_step : float, optional
        The first step (default ``step``): smaller where the branch has a feature near its
        start that the step would pass over (a fold at a damper's knee).

    Returns
    -------
    (list of BalancedOrbit, list of Fold)

    Raises
    ------
    ConvergenceError
        The step fell below 1e-6 of ``step`` (where, and what to change).

    Examples
    --------
    Bautin's normal form, whose cycles are mu = R^4 - R^2 (``tests/test_harmonic_balance.py``):

    >>> import numpy as np
    >>> from rotorbody.numerics.arclength import continue_branch
    >>> from rotorbody.numerics.harmonic_balance import HarmonicBalance
    >>> def f(z, mu):
    ...     x, y = z[..., 0], z[..., 1]
    ...     r2 = x * x + y * y
    ...     g = mu + r2 - r2 * r2
    ...     return np.stack([g * x - y, x + g * y], -1)
    >>> hb = HarmonicBalance(f, 2, 3)
    >>> hopf = hb.solve(hb.linear_start(0.01, 1.0), "amplitude")
    >>> orbits, folds = continue_branch(hb, hopf, 0.05, 40, parameter_range=(-1.0, 0.5))
    >>> round(folds[0].parameter, 6)  # mu = -1/4 at R^2 = 1/2
    -0.25
    """
    max_step = 8.0 * step if max_step is None else max_step
    scales = np.zeros(u.size)
    scales[-3], scales[-1] = 1.0 / balance.amplitude_scale, 1.0 / balance.parameter_scale
    direction = np.zeros(u.size)
    direction[-3] = 1.0
    t = balance.tangent(u, direction)
    points = [u]
    size = step if first_step is None else first_step
    while len(points) < max_points:
        plane = t * scales
        norm = np.linalg.norm(plane)
        while True:
            predicted = points[-1] + size * t / norm
            row = plane * scales / norm
            try:
                corrected = balance.solve(
                    predicted, "arclength", max_iterations=6, constraint=(row, predicted)
                )
            except ConvergenceError:
                corrected = None
            if corrected is not None and _accepted(corrected, predicted, points[-1], t, scales):
                break
            size /= 2.0
            if size < 1e-6 * step:
                raise ConvergenceError(
                    f"the continuation's step fell below {1e-6 * step:.1e} of the scaled plane "
                    f"after a = {points[-1][-3]:.6g}, p = {points[-1][-1]:.6g}",
                    "fewer points or a smaller range",
                )
        t = balance.tangent(corrected, t)
        points.append(corrected)
        size = min(1.5 * size, max_step)
        if progress is not None:
            progress(len(points), max_points)
        a, p = corrected[-3], corrected[-1]
        outside = not parameter_range[0] <= p <= parameter_range[1]
        if outside or a > max_amplitude or a < 0 or (stop is not None and stop(corrected)):
            break
    return [balance.orbit(v) for v in points], _folds(balance, points)


def _accepted(corrected, predicted, previous, tangent, scales) -> bool:
    """Whether a correction stays on the branch near the prediction: in the scaled plane it
    moved at most half the step from it (the new point within 27 degrees of the tangent), and
    the secant from the last point goes forward along the tangent."""
    size = np.linalg.norm((predicted - previous) * scales)
    moved = np.linalg.norm((corrected - predicted) * scales)
    forward = float(((corrected - previous) * scales) @ (tangent * scales)) > 0.0
    return moved <= 0.5 * size and forward


def _folds(balance, points) -> list[Fold]:
    """The folds: each interior point where p is extreme among its neighbours (by more than
    1e-10 of p_s), located by Brent's bounded search for the extreme of p(a) between the
    neighbours, each p(a) the balance solved with a held."""
    p = np.array([u[-1] for u in points])
    a = np.array([u[-3] for u in points])
    margin = 1e-10 * balance.parameter_scale
    folds = []
    for k in range(1, len(points) - 1):
        rise, fall = p[k] - p[k - 1], p[k + 1] - p[k]
        if rise * fall >= 0.0 or min(abs(rise), abs(fall)) <= margin:
            continue
        sign = 1.0 if rise > 0.0 else -1.0  # a maximum of p: minimise -p
        solved: dict[float, np.ndarray] = {}

        def objective(amplitude, k=k, sign=sign, solved=solved):
            solved[amplitude] = balance.solve(_held(points[k], amplitude), "amplitude")
            return -sign * solved[amplitude][-1]

        found = minimize_scalar(
            objective,
            bounds=(a[k - 1], a[k + 1]),
            method="bounded",
            options={"xatol": 1e-7 * (a[k + 1] - a[k - 1])},
        )
        point = solved[found.x] if found.x in solved else points[k]
        folds.append(Fold(float(point[-1]), float(point[-3]), k, point))
    return folds


def orbits_at(
    balance: Any, points: list[np.ndarray], value: float, folds: Sequence[Fold] = ()
) -> list[np.ndarray]:
    """The branch's orbits at p = value: one where each segment between neighbouring points
    crosses it (module docstring), solved with p held.

    Parameters
    ----------
    balance : HarmonicBalance
        The balance (module docstring).
    points : list of ndarray
        The branch's points u, in order (the first may be its Hopf point, a = 0).
    value : float
        The parameter's value.
    folds : sequence of Fold
        The branch's folds (:func:`continue_branch`), inserted among the points first: a
        value between a fold's p and its neighbours' is crossed twice between them.

    Returns
    -------
    list of ndarray
        u at each crossing, in the branch's order; empty where the branch does not cross the
        value. A value that is a point's own gives that point's orbit once; the Hopf point
        (a = 0) is no orbit.

    Examples
    --------
    >>> import numpy as np
    >>> from rotorbody.numerics.arclength import continue_branch, orbits_at
    >>> from rotorbody.numerics.harmonic_balance import HarmonicBalance
    >>> def f(z, mu):
    ...     x, y = z[..., 0], z[..., 1]
    ...     r2 = x * x + y * y
    ...     g = mu + r2 - r2 * r2
    ...     return np.stack([g * x - y, x + g * y], -1)
    >>> hb = HarmonicBalance(f, 2, 3)
    >>> hopf = hb.solve(hb.linear_start(0.01, 1.0), "amplitude")
    >>> orbits, _ = continue_branch(hb, hopf, 0.05, 40, parameter_range=(-1.0, 0.5))
    >>> points = [hb.unknowns(o) if o.amplitude > 0 else hopf for o in orbits]
    >>> found = orbits_at(hb, points, -0.09)  # R^2 = (1 -+ 0.8) / 2, and a^2 = 2 R^2
    >>> [round(float(u[-3]) ** 2 / 2, 6) for u in found]
    [0.1, 0.9]
    """
    points = with_folds(points, folds)
    p = np.array([u[-1] for u in points])
    out: list[np.ndarray] = []
    last = -2
    for k in range(len(points) - 1):
        if not min(p[k], p[k + 1]) <= value <= max(p[k], p[k + 1]):
            continue
        if p[k] == value and last == k - 1:  # the previous segment's end: that orbit once
            continue
        last = k
        if p[k] == value or p[k + 1] == value:
            u = points[k] if p[k] == value else points[k + 1]
            if u[-3] <= 0.0:  # the Hopf point: the zero orbit, no cycle
                continue
        else:
            u = _crossing(balance, points[k], points[k + 1], value)
        out.append(balance.solve(_held_parameter(u, value), "parameter"))
    return out


def with_folds(points: Sequence[np.ndarray], folds: Sequence[Fold]) -> list[np.ndarray]:
    """The points with each fold's u inserted beside the point where p is extreme (before it
    or after it by amplitude).

    Parameters
    ----------
    points : sequence of ndarray
        The branch's points, in order, as :func:`continue_branch` found them.
    folds : sequence of Fold
        Its folds, whose ``index`` is into ``points``.

    Returns
    -------
    list of ndarray
        The points, the folds among them.

    Examples
    --------
    >>> import numpy as np
    >>> from rotorbody.numerics.arclength import Fold, with_folds
    >>> u = lambda a, p: np.array([a, 1.0, p])  # u's last entries: (a, omega, p)
    >>> points = [u(0.0, 0.0), u(1.0, -1.0), u(2.0, 0.5)]
    >>> fold = Fold(-1.1, 1.2, 1, u(1.2, -1.1))
    >>> [float(v[-1]) for v in with_folds(points, [fold])]
    [0.0, -1.0, -1.1, 0.5]
    """
    out = list(points)
    for fold in sorted(folds, key=lambda f: f.index, reverse=True):
        k = fold.index
        out.insert(k + 1 if fold.point[-3] > out[k][-3] else k, fold.point)
    return out


def _crossing(balance, first, second, value):
    """u where p(a) = value between two points whose p bracket it: Newton's method with p
    held from the point interpolated between them, kept where its amplitude is between
    theirs; else Brent's method on a."""
    start = second if second[-3] > 0.0 else first  # a Hopf point's X is no cycle's
    fraction = (value - first[-1]) / (second[-1] - first[-1])
    guess = _held(start, first[-3] + fraction * (second[-3] - first[-3]))
    try:
        u = balance.solve(_held_parameter(guess, value), "parameter")
        if min(first[-3], second[-3]) <= u[-3] <= max(first[-3], second[-3]):
            return u
    except ConvergenceError:
        pass  # Brent's method, below
    solved: dict[float, np.ndarray] = {}

    def offset(amplitude):
        solved[amplitude] = balance.solve(_held(start, amplitude), "amplitude")
        return solved[amplitude][-1] - value

    ends = (first[-3], second[-3])
    found = brentq(offset, *ends, xtol=1e-12 * max(ends), rtol=1e-12)
    return solved[found] if found in solved else balance.solve(_held(start, found), "amplitude")


def _held(u, amplitude):
    """u with its amplitude a replaced."""
    out = u.copy()
    out[-3] = amplitude
    return out


def _held_parameter(u, value):
    """u with its parameter p replaced."""
    out = u.copy()
    out[-1] = value
    return out
