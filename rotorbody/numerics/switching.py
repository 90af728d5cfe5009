"""Marching an ODE whose right-hand side jumps on switching surfaces.

The system is ``x' = f(t, x, m)`` with a mode ``m``, one entry +1 or -1 per surface
``g_i(t, x)``: f is smooth in (t, x) for a fixed mode, and the physical system takes
``m_i = sign(g_i)``. (The loads' reverse flow is one: at U_T = 0 a section's lead force jumps,
:func:`rotorbody.aero.strip_theory.sectional_force`.) An error-controlled Runge-Kutta pair that
evaluates f with the physical mode sees each crossing as a large local error: it rejects step
after step and shrinks its step around every crossing, and its order is lost there.

Here the mode is held through every step, so that each stage sees the same smooth f, and the
crossings are located as events of ``min_i m_i g_i(t, x)`` on the pair's dense output (the
event location of SciPy's ``solve_ivp``; Hairer, Norsett & Wanner, *Solving Ordinary
Differential Equations I*, 2nd ed., 1993, sec. II.6, "discontinuous equations": integrate to
the switching point, then restart with the new right-hand side). At a crossing the new mode is
the sign of every surface a short Euler step past it (``probe`` of the time scale), so that a
surface that only touches zero and turns back keeps its side. The march is then as accurate
as the pair on a smooth problem, and much cheaper (measured on the rotor in forward flight,
docs/nonlinear.md).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

PROBE = 1e-9  # the Euler step past a crossing, per unit of the span: well above the event's xtol
MISSED = 1e-9  # a surface this far on the wrong side of its mode at the end: a missed crossing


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
        The state at the last time reached.
    mode : ndarray
        The mode there (empty without surfaces).
    switches : int
        The crossings located.
    crossings : tuple of (float, ndarray)
        Each crossing's time and the mode after it, in order.
    nfev : int
        Right-hand side evaluations of the integrator.
    success : bool
        Whether the end of the span was reached.
    message : str
        The integrator's message where it stopped.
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
) -> SwitchedMarch:
    """March ``x' = f(t, x, m)`` over ``span``, the mode held through each step and switched
    where a surface crosses zero (module docstring).

    Parameters
    ----------
    rhs : callable
        ``rhs(t, x, mode) -> x'``; without surfaces ``rhs(t, x)``.
    surfaces : callable or None
        ``surfaces(t, x) -> g`` (a flat array, one value per surface); None: a smooth
        ``rhs(t, x)``, marched by one call of ``solve_ivp``.
    span : (float, float)
        From, to.
    start : ndarray, (n,)
        The state at ``span[0]``.
    times : ndarray
        Output times inside the span, increasing.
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
        sol = solve_ivp(rhs, span, start, method=method, t_eval=times, rtol=rtol, atol=atol)
        reached = span[1] if sol.status == 0 else (sol.t[-1] if sol.t.size else span[0])
        return _result([sol.t], [sol.y], start, np.empty(0), [], sol.nfev, sol, requested, reached)
    t, x = float(span[0]), np.array(start, dtype=float)
    scale = abs(span[1] - span[0])
    if mode is None:
        mode = _mode_past(rhs, surfaces, t, x, np.ones_like(surfaces(t, x)), scale)
    pieces_t: list[np.ndarray] = []
    pieces_y: list[np.ndarray] = []
    crossings: list[tuple[float, np.ndarray]] = []
    nfev = 0
    while True:
        sol = solve_ivp(
            lambda s, y, m=mode: rhs(s, y, m),
            (t, span[1]),
            x,
            method=method,
            t_eval=times[times > t],
            rtol=rtol,
            atol=atol,
            events=_leaving(surfaces, mode),
        )
        nfev += sol.nfev
        pieces_t.append(sol.t)
        pieces_y.append(np.reshape(sol.y, (x.size, -1)))  # (n, 0) where no output was reached
        if sol.status != 1:  # the end (0) or a failure (-1), after the last output
            reached = span[1] if sol.status == 0 else (sol.t[-1] if sol.t.size else t)
            missed = _missed(surfaces, span[1], sol.y[:, -1], mode) if sol.status == 0 else ""
            return _result(
                pieces_t, pieces_y, x, mode, crossings, nfev, sol, requested, reached, missed
            )
        hit = min((e[0], i) for i, e in enumerate(sol.t_events) if e.size)[1]
        t, x = float(sol.t_events[hit][0]), sol.y_events[hit][0]
        mode, stop = _switch(rhs, surfaces, t, x, mode, scale)
        crossings.append((t, mode))
        if not stop and len(crossings) > max_switches:
            stop = f"more than {max_switches} switches (tighten rtol)"
        if stop:
            return _result(pieces_t, pieces_y, x, mode, crossings, nfev, sol, requested, t, stop)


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


def _missed(surfaces, t, x, mode) -> str:
    """'' where the end's mode is every surface's side, else the message naming the surfaces
    whose crossing was not located (beyond the rounding of a value at zero)."""
    values = mode * np.real(surfaces(t, x))
    wrong = np.flatnonzero(values < -MISSED)
    if not wrong.size:
        return ""
    return f"the crossings of surfaces {wrong.tolist()} were not located (tighten rtol)"


def _switch(rhs, surfaces, t, x, mode, scale):
    """The mode past a crossing at (t, x), and '' or why the march must stop there: another
    surface found on the wrong side of its mode (a crossing not located), or one whose new
    side sends the state back across it (the state slides along the surface, a Filippov
    sliding mode this march does not follow)."""
    t_stamp = f"at t = {t:.10g}"
    wrong = np.flatnonzero(mode * np.real(surfaces(t, x)) < -MISSED)
    if wrong.size:
        return mode, f"the crossings of surfaces {wrong.tolist()} were not located {t_stamp}"
    new = _mode_past(rhs, surfaces, t, x, mode, scale)
    sliding = np.flatnonzero(_mode_past(rhs, surfaces, t, x, new, scale) != new)
    if sliding.size:
        return new, f"the state slides along surfaces {sliding.tolist()} {t_stamp}"
    return new, ""


def _mode_past(rhs, surfaces, t, x, mode, scale):
    """The surfaces' signs a short Euler step past (t, x), with the present mode's rate."""
    h = PROBE * max(scale, 1.0)
    return mode_of(surfaces(t + h, x + h * rhs(t, x, mode)))


def _result(pieces_t, pieces_y, last, mode, crossings, nfev, sol, requested, reached, halted=None):
    """The :class:`SwitchedMarch` of the pieces; ``last`` the state where the last piece began
    (the end where no output was reached); ``halted``: stopped for too many switches."""
    t = np.concatenate(pieces_t)
    y = np.concatenate(pieces_y, axis=1) if t.size else np.empty((last.size, 0))
    success = sol.status == 0 and not halted
    end = last if halted or not t.size else y[:, -1]
    return SwitchedMarch(
        t[:requested], y[:, :requested], end, mode, len(crossings), tuple(crossings), nfev, success,
        halted or sol.message, float(reached),
    )  # fmt: skip
