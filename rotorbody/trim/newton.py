"""Newton's method of the shooting trims, with chord steps near the solution.

The propulsive trims (:mod:`rotorbody.trim.propulsive`: single and multiple shooting, and the
lockstep batches of :mod:`rotorbody.trim.batched`) solve their periodicity and load conditions
by Newton's method on a residual whose Jacobian is a batch of forward differences: with the
step halved where the residual grows or an iterate leaves the equations' range
(:func:`flight_residual` says which), the quadratic convergence's shortcut (residual and step
below 1e-6: the next residual of order its square), and, near the solution, chord steps with
the Jacobian held (:func:`shooting_newton`; Kelley, *Solving Nonlinear Equations with Newton's
Method*, SIAM, 2003, sec. 2.3).
"""

from __future__ import annotations

import numpy as np

from rotorbody.aero.inflow.base import InflowRangeError
from rotorbody.model.params import RotorBodyParameters
from rotorbody.trim.state import TrimError

_HALVINGS = 8  # step halvings in a row after an iterate outside the equations' range


def newton_update(values, history: list[float], z, step, tol: float, delta: float):
    """One iteration of the shooting Newton for one point, from the residual at z and at its
    forward differences (``values`` (m + 1, m), step ``delta``): ``(z, step, outcome)``
    (:func:`newton_step`)."""
    g = values[0]
    return newton_step(g, lambda: (values[1:] - g).T / delta, history, z, step, tol)


def newton_step(g, jacobian, history: list[float], z, step, tol: float, fresh: bool = True):
    """One iteration of the shooting Newton from the residual g at z and ``jacobian()``, its
    Jacobian (called only where a step is taken): ``(z, step, outcome)``.

    ``outcome``: "overshoot" (the residual did not decrease: half the last step is taken
    back), "converged" (the residual is below ``tol``, or, with a Jacobian ``fresh`` at z,
    residual and step are below 1e-6: quadratic convergence, the next residual of order its
    square, which the final march checks), "stepped" (the Newton step taken) or "singular"
    (the Jacobian). ``history`` receives the residual norm unless it overshot.
    """
    norm = float(np.linalg.norm(g))
    if history and norm >= history[-1]:  # the last full step overshot: take half of it
        step = 0.5 * step
        return z - step, step, "overshoot"
    history.append(norm)
    if norm < tol:
        return z, step, "converged"
    try:
        step = np.linalg.solve(jacobian(), -g)
    except np.linalg.LinAlgError:
        return z, step, "singular"
    z = z + step
    converged = fresh and norm < 1e-6 and np.linalg.norm(step) < 1e-6
    return z, step, "converged" if converged else "stepped"


_CHORD_CONTRACTION = 0.1
"""A chord step (the held Jacobian) is taken while each one divides the residual by 10 at
least; else the Jacobian is evaluated afresh where it fell short."""
_CHORD_MARGIN = 1e-4
"""The chord steps go on to ``tol`` x 1e-4: a converged Newton step lands far below ``tol``
(its residual squares), and where the Jacobian is less well conditioned (the stiff blades) a
residual of 1e-12 is still 1e-10 rad from the solution; so a trim that the chord ends is as
accurate as the Newton ones were."""
_ROUND_OFF = 1e-15
"""The chord steps' target is at least this: the round-off of a converged trim's residual.
Measured on the single-shooting trim at mu = 0.2, omega_h = 0.65, tol 1e-12 (a target of
1e-16): its converged residual came out 8.9e-17, or 1.1e-16 and then 4.6e-17 one chord step
later, as the order of the sums in the loads changed: the number of steps was a matter of
round-off."""


def _chord_target(tol: float) -> float:
    """Where the chord steps stop: ``tol`` x :data:`_CHORD_MARGIN`, not below the residual's
    round-off (:data:`_ROUND_OFF`) and never above ``tol``."""
    return min(tol, max(_CHORD_MARGIN * tol, _ROUND_OFF))


def _chord_converges(history: list[float], tol: float) -> bool:
    """Whether, after a Newton step with a fresh Jacobian, one chord step from the next
    iterate is expected to end below ``tol`` (then the next iterate is evaluated without its
    Jacobian).

    Quadratic convergence, r_next = K r^2 with K from the last two norms, predicts the next
    residual r' = K r^2; a chord step with the Jacobian held from r contracts by about the
    same factor as that Newton step did, r' / r, so it ends near r'^2 / r (Kelley, *Solving
    Nonlinear Equations with Newton's Method*, SIAM, 2003, sec. 2.3: the chord method's
    linear rate is of the order of the distance to the Jacobian's point)."""
    if len(history) < 2 or history[-2] == 0.0:
        return False
    predicted = history[-1] ** 3 / history[-2] ** 2  # K r^2
    return predicted**2 / history[-1] < tol


def shooting_newton(evaluate, z, params: RotorBodyParameters, tol: float, max_iterations: int):
    """Newton's method on a shooting residual, ``evaluate(z, jacobian) -> (residual, Jacobian
    or None)`` (one batched march or step per iteration), with step halving on overshoot
    (:func:`rotorbody.trim.propulsive.propulsive_trim`).

    Near the solution the last Jacobian is held (a chord step, Shamanskii's variant of
    Newton's method): where a chord step from the next iterate is expected to converge
    (:func:`_chord_converges`), the iterate is evaluated without its Jacobian (one trajectory
    instead of one per unknown, about a third of the work) and the step is taken with the
    held one, for as long as each such step divides the residual by
    1 / :data:`_CHORD_CONTRACTION`, down to ``tol`` x :data:`_CHORD_MARGIN` (not below the
    residual's round-off, :data:`_ROUND_OFF`); where one does
    not, the Jacobian is evaluated there. ``max_iterations`` counts the Newton iterations (each
    a Jacobian, or an iterate outside the range), not the chord steps, which are bounded by
    their contraction.
    An iterate that leaves the equations' range (an upward flow through the disk, a singular
    mass matrix, a non-finite residual) also counts as an overshoot, up to
    :data:`_HALVINGS` times in a row; the start's own failure, or the last one, is raised,
    and so is the last such failure when the iterations do not converge (it is the reason).
    Returns the unknowns and the residual norms."""
    history: list[float] = []
    step = np.zeros_like(z)
    failed, outside, held, chord = 0, None, None, False
    iterations = 0  # the Newton iterations: a chord step is not one (each divides by 10)

    def not_converged() -> Exception:
        if outside is not None:  # the iterations kept leaving the range: that is the reason
            return outside
        return TrimError(
            f"propulsive trim at advance_ratio={params.advance_ratio} did not converge in "
            f"{max_iterations} iterations",
            history,
            params,
        )

    while iterations < max_iterations or chord:
        exhausted = False
        try:
            g, jacobian = flight_residual(lambda v, c=chord: evaluate(v, not c), z, params)
            norm = np.linalg.norm(g)
            if chord and not (norm < _chord_target(tol) or norm < _CHORD_CONTRACTION * history[-1]):
                chord = False  # the chord fell short: the Jacobian here, if one is left
                exhausted = iterations >= max_iterations
                if not exhausted:
                    g, jacobian = flight_residual(evaluate, z, params)
            iterations += jacobian is not None
        except (TrimError, ValueError) as error:
            iterations += 1
            failed, outside, chord = failed + 1, error, False
            if not history or failed > _HALVINGS:
                raise
            step = 0.5 * step  # outside the range: back to halfway
            z = z - step
            continue
        if exhausted:
            raise not_converged()
        failed = 0
        fresh = jacobian is not None
        held = jacobian if fresh else held
        target = _chord_target(tol) if chord else tol
        z, step, outcome = newton_step(g, lambda j=held: j, history, z, step, target, fresh)
        if outcome == "converged":
            break
        if outcome == "singular":
            raise TrimError(
                f"propulsive trim at advance_ratio={params.advance_ratio}: the Newton Jacobian "
                f"is singular at iteration {len(history)} (residual norm {history[-1]:.3g})",
                history,
                params,
            )
        chord = outcome == "stepped" and (not fresh or _chord_converges(history, tol))
    else:
        raise not_converged()
    return z, history


def flight_residual(residual, z, params: RotorBodyParameters):
    """``residual(z)`` (an array, or a tuple of arrays and None), a non-finite value or an
    upward flow through the disk reported as what to change (:class:`TrimError` and
    ValueError naming the parameters)."""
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
    parts = values if isinstance(values, tuple) else (values,)  # residual, Jacobian, ...
    with np.errstate(over="ignore"):  # a residual too large for its norm is as infinite
        overflows = not np.isfinite(np.linalg.norm(np.ravel(parts[0])))
    if overflows or not all(np.all(np.isfinite(v)) for v in parts if v is not None):
        raise TrimError(
            f"propulsive trim at advance_ratio={params.advance_ratio} diverged: its residual "
            "became infinite or NaN",
            [],
            params,
        )
    return values
