"""Marching an ODE whose right-hand side jumps on switching surfaces.

The system is ``x' = f(t, x, m)`` with a mode ``m``, one entry +1 or -1 per surface
``g_i(t, x)``: f is smooth in (t, x) for a fixed mode, and the physical system takes
``m_i = sign(g_i)``. (The loads' reverse flow is one: at U_T = 0 a section's lead force jumps,
:func:`rotorbody.aero.strip_theory.sectional_force`.) An error-controlled Runge-Kutta pair that
evaluates f with the physical mode sees each crossing as a large local error: it rejects step
after step and shrinks its step around every crossing, and its order is lost there.

Here the mode is held through every step, so that each stage sees the same smooth f, and each
surface's ``m_i g_i(t, x)`` falling through zero is located on the pair's dense output (SciPy's
``solve_ivp`` events, one per surface; Hairer, Norsett & Wanner, *Solving Ordinary Differential
Equations I*, 2nd ed., 1993, sec. II.6, "discontinuous equations": integrate to the switching
point, then restart with the new right-hand side). The events see a surface's sign at the
steps' ends only, so a surface that dips across zero and back inside one step would be missed:
every step's dense output is also sampled at ``DIP_SAMPLES`` interior points, and the first
sample on the wrong side starts a root search there. (A dip shorter than about a fifth of a
step can still pass unseen; its effect is that of the jump over its duration.) At a crossing
the new mode is the sign of every surface a short Euler step past it, so that a surface that
only touches zero and turns back keeps its side. Each restart begins with the last full step
the pair took before it (``first_step``), not with a step chosen afresh: a fresh start's
estimate is cautious and ramps up over several steps, which at a dozen crossings a revolution
cost a third of the evaluations.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from rotorbody.errors import ConvergenceError

PROBE = 1e-9  # the Euler step past a crossing, per unit of the span: well above the event's xtol
MISSED = 1e-9  # a surface this far on the wrong side of its mode at the end: a missed crossing
DIP_SAMPLES = 4  # interior points of every step where the surfaces' signs are checked
BISECT_AFTER = 20  # bracketed_roots' Illinois iterations before it bisects (smooth roots: < 12)


@dataclass(frozen=True)
class SwitchedMarch:
    """One march of :func:`march_switched`.

    Attributes
    ----------
    t : ndarray, (K,)
        The requested output times reached.
    y : ndarray, (n, K)
        The state there.
    end : ndarray, (n,)
        The state at ``reached``.
    mode : ndarray
        The mode there (empty without surfaces).
    switches : int
        The crossings located.
    crossings : tuple of (float, ndarray)
        Each crossing's time and the mode after it, in order.
    nfev : int
        Right-hand side evaluations of the integrator.
    step : float or None
        The last full step the pair took (a next march's ``first_step``; where a piece took
        only one, that one, cut short or not); None without surfaces (no dense output to read
        it from) or where it took none.
    success : bool
        Whether the end of the span was reached.
    message : str
        The integrator's message where it stopped, or why the switching stopped it (and what
        to change).
    halted : bool
        Whether the switching stopped it (a sliding surface, a missed crossing, too many
        switches) rather than the integrator.
    reached : float
        The last time reached.
    """

    t: np.ndarray
    y: np.ndarray
    end: np.ndarray
    mode: np.ndarray
    switches: int
    crossings: tuple[tuple[float, np.ndarray], ...]
    nfev: int
    success: bool
    message: str
    reached: float
    halted: bool = False
    step: float | None = None


def mode_of(values: np.ndarray) -> np.ndarray:
    """The mode of surface values: +1 where the real part is >= 0, else -1.

    Parameters
    ----------
    values : ndarray
        g_i, real or complex (the complex step's).

    Returns
    -------
    ndarray
        Of floats, the shape of ``values``.

    Examples
    --------
    >>> from rotorbody.numerics.switching import mode_of
    >>> mode_of([0.5, 0.0, -1e-300]).tolist()
    [1.0, 1.0, -1.0]
    """
    return np.where(np.real(values) >= 0.0, 1.0, -1.0)


def march_switched(
    rhs: Callable[..., np.ndarray],
    surfaces: Callable[[float, np.ndarray], np.ndarray] | None,
    span: tuple[float, float],
    start: np.ndarray,
    times: np.ndarray,
    rtol: float,
    atol: float,
    mode: np.ndarray | None = None,
    method: str = "DOP853",
    max_switches: int = 10_000,
    first_step: float | None = None,
) -> SwitchedMarch:
    """March ``x' = f(t, x, m)`` over ``span``, the mode held through each step and switched
    where a surface crosses zero (module docstring).

    Parameters
    ----------
    rhs : callable
        ``rhs(t, x, mode) -> x'``; without surfaces ``rhs(t, x)``.
    surfaces : callable or None
        ``surfaces(t, x) -> g``, one value per surface: (S,) for a time and a state (n,), and
        (S, M) for times (M,) and states (n, M) (the steps' interior samples). None: a smooth
        ``rhs(t, x)``, marched by one call of ``solve_ivp``.
    span : (float, float)
        From, to.
    start : ndarray, (n,)
        The state at ``span[0]``.
    times : ndarray
        Output times inside the span (its ends included), increasing.
    rtol, atol : float
        The pair's tolerances.
    mode : ndarray, optional
        The mode at the start (a previous march's ``mode``); by default that of the surfaces
        just past the start.
    method : str
        A ``solve_ivp`` method.
    max_switches : int
        More crossings than this in one march stop it (``success`` False). So does a surface
        the state would slide along (each side sends it back to the other: a Filippov
        sliding mode, which this march does not follow) or a crossing found not located.
    first_step : float, optional
        The pair's first step (a previous march's ``step``); by default ``solve_ivp``'s
        estimate. Every restart after a crossing begins with the last full step before it.

    Returns
    -------
    SwitchedMarch

    Examples
    --------
    A mass on a spring with Coulomb friction, x'' = -x - sign(x'), let go at x = 3: a
    half-period of x'' = -(x - 1) brings it to rest at x = -1 at t = pi, where the spring's
    force equals the friction's, and it stays there (one switch):

    >>> import numpy as np
    >>> from rotorbody.numerics.switching import march_switched
    >>> def rhs(t, x, mode):
    ...     return np.array([x[1], -x[0] - mode[0]])
    >>> run = march_switched(rhs, lambda t, x: x[1:], (0.0, 6.0), np.array([3.0, 0.0]),
    ...                      np.array([np.pi, 6.0]), 1e-10, 1e-12, mode=np.array([-1.0]))
    >>> round(float(run.y[0, 0]), 8), run.switches
    (-1.0, 1)
    """
    if not span[1] > span[0]:
        raise ValueError(f"span={span!r} is invalid: valid is an increasing pair of times")
    times = np.asarray(times, dtype=float)
    requested = times.size
    if not (times.size and times[-1] == span[1]):
        times = np.append(times, span[1])  # the end's state, dropped from the outputs
    if surfaces is None:
        sol = solve_ivp(
            rhs, span, start, method=method, t_eval=times, rtol=rtol, atol=atol,
            first_step=_fitting(first_step, span[1] - span[0]),
        )  # fmt: skip
        end = sol.y[:, -1] if sol.t.size else start  # the last output's, or the start's
        reached = span[1] if sol.status == 0 else (sol.t[-1] if sol.t.size else span[0])
        return _result([sol.t], [sol.y], end, np.empty(0), [], sol.nfev, sol, requested, reached)
    t, x = float(span[0]), np.array(start, dtype=float)
    scale = abs(span[1] - span[0])
    if mode is None:
        mode = _mode_past(rhs, surfaces, t, x, np.ones_like(surfaces(t, x)), scale)
    pieces_t: list[np.ndarray] = []
    pieces_y: list[np.ndarray] = []
    crossings: list[tuple[float, np.ndarray]] = []
    nfev, wanted, step = 0, times, first_step
    while True:
        sol = solve_ivp(
            lambda s, y, m=mode: rhs(s, y, m),
            (t, span[1]),
            x,
            method=method,
            t_eval=wanted,
            rtol=rtol,
            atol=atol,
            events=_leaving(surfaces, mode),
            dense_output=True,
            first_step=_fitting(step, span[1] - t),
        )
        nfev += sol.nfev
        step = _last_step(sol, step)
        found = _first_crossing(surfaces, mode, sol, PROBE * max(scale, 1.0))
        out_t = np.asarray(sol.t, dtype=float)  # a list where no output was wanted
        out_y = np.reshape(np.asarray(sol.y, dtype=float), (x.size, -1))
        kept = out_t <= found if found is not None else np.ones(out_t.size, bool)
        pieces_t.append(out_t[kept])
        pieces_y.append(out_y[:, kept])
        if found is None:  # the end (0) or a failure (-1)
            end = out_y[:, -1] if sol.status == 0 else sol.sol(sol.sol.t_max)
            reached = span[1] if sol.status == 0 else float(sol.sol.t_max)
            missed = _missed(surfaces, span[1], end, mode) if sol.status == 0 else ""
            return _result(
                pieces_t, pieces_y, end, mode, crossings, nfev, sol, requested, reached, missed,
                step,
            )  # fmt: skip
        t, x = found, sol.sol(found)
        mode, stop = _switch(rhs, surfaces, t, x, mode, scale)
        crossings.append((t, mode))
        if not stop and len(crossings) > max_switches:
            stop = f"more than {max_switches} switches (tighten rtol, or the state chatters)"
        if stop or t >= span[1]:  # a crossing at the span's end: nothing left to march
            if not stop and np.concatenate(pieces_t).size < times.size:
                pieces_t.append(np.array([span[1]]))
                pieces_y.append(x[:, None])
            return _result(
                pieces_t, pieces_y, x, mode, crossings, nfev, sol, requested, t, stop, step
            )
        wanted = times[times > t]


def _fitting(step, room):
    """A first step for ``solve_ivp`` over ``room`` (> 0): ``step``, at most the room; None
    (its own estimate) without one."""
    return min(step, room) if step is not None and step > 0.0 else None


def _last_step(sol, previous):
    """The last full step of a ``solve_ivp`` run with dense output: the longer of its last two
    (an event or the span's end cuts the last one short); its only one (cut or not) where it
    took one; else ``previous``."""
    steps = np.diff(sol.sol.ts) if sol.sol is not None else np.empty(0)
    return float(steps[-2:].max()) if steps.size else previous


def _first_crossing(surfaces, mode, sol, probe):
    """The earliest crossing of a piece: its located event, or a surface found on the wrong
    side of its mode at a step's interior sample (a dip across zero and back inside a step,
    which the events do not see), located by Brent's method on the dense output. None where
    the piece has neither. A piece that starts at a crossing starts on that surface (zero
    there, to rounding): its search from the start begins ``probe`` past it, where the mode
    was taken (:func:`_mode_past`), so that the start itself is not found again."""
    event = min((float(e[0]) for e in sol.t_events if e.size), default=None)
    steps = sol.sol.ts
    fractions = np.arange(1, DIP_SAMPLES + 1) / (DIP_SAMPLES + 1)
    samples = (steps[:-1, None] + np.diff(steps)[:, None] * fractions).ravel()
    if event is not None:
        samples = samples[samples < event]
    if not samples.size:
        return event
    values = mode[:, None] * np.real(surfaces(samples, sol.sol(samples)))  # (S, M)
    wrong = np.flatnonzero((values < 0.0).any(axis=0))
    if not wrong.size:
        return event
    k = wrong[0]
    low = samples[k - 1] if k > 0 else min(steps[0] + probe, samples[0])

    def root(i):  # where surface i leaves its side between the last good sample and k
        def side(s):
            return float(mode[i] * np.real(surfaces(s, sol.sol(s)))[i])

        return brentq(side, low, samples[k], xtol=1e-14) if side(low) > 0.0 else low

    dip = min(root(i) for i in np.flatnonzero(values[:, k] < 0.0))
    return dip if event is None else min(dip, event)


def _leaving(surfaces, mode):
    """One event per surface: ``m_i g_i`` falling through zero (the surface leaving its side).
    Apart, so that a surface just switched, a rounding below zero at the restart, does not
    hide another's crossing; the surfaces are evaluated once per (t, x)."""
    last: dict[str, tuple] = {}

    def values(t, x):
        key = (t, x.tobytes())
        if last.get("key") != key:
            last["key"], last["values"] = key, mode * np.real(surfaces(t, x))
        return last["values"]

    def crossing(i):
        def event(t, x):
            return float(values(t, x)[i])

        event.terminal = True
        event.direction = -1.0
        return event

    return [crossing(i) for i in range(mode.size)]


def _missed(surfaces, t, x, mode, where="(tighten rtol)") -> str:
    """'' where the mode at (t, x) is every surface's side, else the message naming the
    surfaces whose crossing was not located (beyond the rounding of a value at zero), then
    ``where``."""
    wrong = np.flatnonzero(mode * np.real(surfaces(t, x)) < -MISSED)
    if not wrong.size:
        return ""
    return f"the crossings of surfaces {wrong.tolist()} were not located {where}"


def _switch(rhs, surfaces, t, x, mode, scale):
    """The mode past a crossing at (t, x), and '' or why the march must stop there: another
    surface found on the wrong side of its mode (a crossing not located), or one whose new
    side sends the state back across it (the state slides along the surface, a Filippov
    sliding mode this march does not follow)."""
    t_stamp = f"at t = {t:.10g}"
    missed = _missed(surfaces, t, x, mode, t_stamp)
    if missed:
        return mode, missed
    new = _mode_past(rhs, surfaces, t, x, mode, scale)
    sliding = np.flatnonzero(_mode_past(rhs, surfaces, t, x, new, scale) != new)
    if sliding.size:
        return new, (
            f"the state slides along surfaces {sliding.tolist()} {t_stamp}, a sliding mode this "
            "march does not follow"
        )
    return new, ""


def _mode_past(rhs, surfaces, t, x, mode, scale):
    """The surfaces' signs a short Euler step past (t, x), with the present mode's rate."""
    h = PROBE * max(scale, 1.0)
    return mode_of(surfaces(t + h, x + h * rhs(t, x, mode)))


def _result(
    pieces_t, pieces_y, end, mode, crossings, nfev, sol, requested, reached, halted="", step=None
):
    """The :class:`SwitchedMarch` of the pieces, ``end`` the state at ``reached``; ``halted``:
    why the march stopped early (too many switches, a sliding surface, a missed crossing);
    ``step`` the last full step."""
    t = np.concatenate(pieces_t)
    y = np.concatenate(pieces_y, axis=1) if t.size else np.empty((np.size(end), 0))
    success = sol.status in (0, 1) and not halted
    return SwitchedMarch(
        t[:requested], y[:, :requested], end, mode, len(crossings), tuple(crossings), nfev, success,
        halted or sol.message, float(reached), bool(halted), step,
    )  # fmt: skip


def saltation_matrix(
    before: np.ndarray, after: np.ndarray, gradient: np.ndarray, time_derivative: float
) -> np.ndarray:
    """The jump of the variations where a trajectory crosses a switching surface.

    Where ``g(t, x) = 0`` switches ``x' = f-`` to ``f+``, a variation dx before the crossing
    is ``S dx`` after it, with

        S = I + (f+ - f-) grad(g)^T / (grad(g) . f- + dg/dt)

    (Aizerman & Gantmacher, "Determination of stability by linear approximation of a periodic
    solution of a system of differential equations with discontinuous right-hand sides",
    Q. J. Mech. Appl. Math. 11, 1958; Leine & Nijmeijer, *Dynamics and Bifurcations of
    Non-Smooth Mechanical Systems*, Springer, 2004, sec. 7.3): the crossing moves by
    -grad(g) . dx / (dg/dt along f-), and over that time the two fields differ by f+ - f-.

    Parameters
    ----------
    before, after : ndarray, (n,)
        f- and f+ at the crossing's time and state.
    gradient : ndarray, (n,)
        grad(g) there.
    time_derivative : float
        The explicit dg/dt there.

    Returns
    -------
    ndarray, (n, n)
        S.

    Raises
    ------
    ValueError
        Where the trajectory only grazes the surface (``grad(g) . f- + dg/dt`` is zero to
        round-off): the crossing's time is then not a smooth function of the state.

    Examples
    --------
    A bouncing-free kink: x' = 1 for x < 0 and x' = 2 past it, on the surface g = x. A start
    dx earlier reaches the surface dx sooner and runs at twice the speed for that time:

    >>> import numpy as np
    >>> from rotorbody.numerics.switching import saltation_matrix
    >>> saltation_matrix(np.array([1.0]), np.array([2.0]), np.array([1.0]), 0.0)
    array([[2.]])
    """
    rate = float(gradient @ before + time_derivative)
    scale = float(np.abs(gradient) @ np.abs(before) + abs(time_derivative))
    if not abs(rate) > 1e-12 * scale:
        raise ValueError(
            f"the trajectory grazes the surface (dg/dt = {rate:.3g} of {scale:.3g}): "
            "its crossing is not transversal, and no saltation matrix exists there"
        )
    return np.eye(before.size) + np.outer(after - before, gradient) / rate


def bracketed_roots(
    function: Callable[[np.ndarray, np.ndarray], np.ndarray],
    low: np.ndarray,
    high: np.ndarray,
    xtol: float = 1e-14,
    iterations: int = 100,
) -> np.ndarray:
    """Roots of many scalar functions at once, each bracketed, by the Illinois method.

    Regula falsi with the Illinois modification (Dowell & Jarratt, BIT 11, 1971: a kept end's
    value is halved, superlinear convergence of order about 1.44), all brackets in one
    vectorised call of ``function`` per iteration. The brackets still open after
    :data:`BISECT_AFTER` iterations are bisected, so a function whose values at the ends differ
    by many orders (where the Illinois steps crawl) still converges.

    Parameters
    ----------
    function : callable
        ``function(index, t) -> values``: the functions ``index`` (an integer array) at the
        points ``t``, one value each.
    low, high : ndarray, (B,)
        The brackets: each function changes sign between them.
    xtol : float
        The brackets' width at which to stop, relative to max(1, |t|).
    iterations : int
        The most iterations.

    Returns
    -------
    ndarray, (B,)
        The roots.

    Raises
    ------
    ValueError
        A bracket over which its function keeps its sign, or a value that is not finite.
    ConvergenceError
        A bracket still wider than ``xtol`` after ``iterations``.

    Examples
    --------
    >>> import numpy as np
    >>> from rotorbody.numerics.switching import bracketed_roots
    >>> shifts = np.array([0.5, 1.0, 2.0])
    >>> low, high = np.zeros(3), np.full(3, 3.0)
    >>> roots = bracketed_roots(lambda i, t: np.cos(t) - np.cos(shifts[i]), low, high)
    >>> bool(np.allclose(roots, shifts, atol=1e-13))
    True
    """
    index = np.arange(np.size(low))
    a, b = np.array(low, dtype=float), np.array(high, dtype=float)
    fa, fb = _finite(function(index, a), a), _finite(function(index, b), b)
    if np.any(np.sign(fa) * np.sign(fb) > 0):
        raise ValueError("a bracket of bracketed_roots does not change sign")
    side = np.zeros(index.size)  # which end was replaced last: -1 low, +1 high
    for iteration in range(iterations):
        open_ = (np.abs(b - a) > xtol * np.maximum(1.0, np.abs(a))) & (fa != 0) & (fb != 0)
        if not open_.any():
            return np.where(fa == 0, a, np.where(fb == 0, b, _secant(a, b, fa, fb)))
        # past BISECT_AFTER iterations the brackets still open are bisected: a bound on the
        # iterations where |f| differs by many orders between the ends
        c = _secant(a, b, fa, fb) if iteration < BISECT_AFTER else 0.5 * (a + b)
        c = np.where(open_, c, a)
        fc = _finite(function(index, c), c)
        left = open_ & (np.sign(fc) == np.sign(fa))  # the root is in (c, b): c replaces a
        right = open_ & ~left
        fb = np.where(left & (side == -1), fb / 2, fb)  # a kept twice: Illinois's halving
        fa = np.where(right & (side == 1), fa / 2, fa)
        a, fa = np.where(left, c, a), np.where(left, fc, fa)
        b, fb = np.where(right, c, b), np.where(right, fc, fb)
        side = np.where(left, -1, np.where(right, 1, side))
    raise ConvergenceError(
        f"bracketed_roots did not converge in {iterations} iterations (widest bracket "
        f"{np.abs(b - a).max():.3g})",
        "give tighter brackets or more iterations",
    )


def _finite(values: np.ndarray, at: np.ndarray) -> np.ndarray:
    """The function's values, refused where one is not finite."""
    values = np.asarray(values, dtype=float)
    if not np.all(np.isfinite(values)):
        bad = at[~np.isfinite(values)][0]
        raise ValueError(f"bracketed_roots: the function is not finite at t={float(bad)!r}")
    return values


def _secant(a, b, fa, fb):
    """The secant's zero between the ends a and b (their values of opposite signs), kept
    inside the bracket."""
    c = b - fb * (b - a) / np.where(fb != fa, fb - fa, 1.0)
    return np.clip(c, np.minimum(a, b), np.maximum(a, b))
