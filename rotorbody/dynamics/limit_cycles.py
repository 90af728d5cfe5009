"""Limit cycles of the analytic model: periodic orbits by shooting, in the rotating frame.

Where the equations are autonomous a limit cycle is a periodic orbit, found here by shooting
(Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed., Springer, 2010, sec. 7.3).
The rotor-body equations are autonomous in the rotating frame of an isotropic rotor on
Coleman's isotropic hub (:mod:`rotorbody.dynamics.rotating_frame`, which also says why the
clamped rotor has no cycle in vacuo and why the ground and air conditions' cycles are tori).

The shooting (the cycle's state z0 at the phase where the hub's x_r rate is zero and its period
T) deflates the zero state, which is a periodic orbit of every period. It writes z0 = a z_hat
with ``|z_hat| = 1`` and solves, by Newton's method:

    (phi_T(a z_hat) - a z_hat) / a = 0,   f(a z_hat)_phase / a = 0,   z_hat . z_hat = 1.

phi_T is DOP853 at rtol 1e-12, the Jacobian forward differences. The map's Jacobian in
z_hat is the monodromy matrix less I, so the Floquet multipliers come from Newton's last
Jacobian, to the forward differences' error (about 1e-4: the trivial one, the shift along the
orbit, is 1 within 5.5e-5 in the tests); the cycle is stable when every other one is inside
the unit circle (a call near a fold, a multiplier near 1, is not reliable). The start is the
linear mode with its largest element rate at tau = 0 scaled to a given amplitude (for the
saturating damper, the describing function's: :func:`describing_function_amplitude`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from rotorbody.aero.aeroelastic_system import aeroelastic_system
from rotorbody.dynamics.rotating_frame import (
    QUARTER_TURN,
    fixed_frame_state,
    rotating_frame,
)
from rotorbody.dynamics.simulation import mode_disturbance
from rotorbody.errors import ConvergenceError, ParameterError
from rotorbody.loads import element_motion
from rotorbody.model.params import FIELD_SPECS, RotorBodyParameters
from rotorbody.model.system import RotorBodySystem
from rotorbody.numerics.floquet import non_trivial
from rotorbody.stability.modes import mbc_modes

__all__ = [
    "LimitCycle",
    "LimitCycleBranch",
    "describing_function_amplitude",
    "limit_cycle",
    "limit_cycle_branch",
    "require_swept_parameter",
]


@dataclass(frozen=True)
class LimitCycle:
    """A periodic orbit of the rotating-frame equations.

    Parameters
    ----------
    period : float
        T in tau = Omega t (rad of rotor azimuth), in the rotating frame.
    whirl_frequency : float
        The support's whirl in the fixed frame, Omega_R -+ 2 pi / T per rev (minus for a whirl
        slower than the rotor, as the mode it grew from).
    state : ndarray, (2n,)
        The orbit's rotating-frame state at its phase (blade coordinates, hub x_r, y_r, then
        their rates).
    multipliers : ndarray, (2n,)
        The Floquet multipliers of the orbit, largest modulus first.
    element_rate_amplitude : float
        The largest element rate ``|L'|`` on the orbit, per Omega R.
    lag_amplitude : float
        The largest blade lag angle on the orbit, rad.
    residual : float
        The shooting residual where Newton's method stopped.
    settings : dict
        The parameters, condition, ordering and the start.
    trivial : int or None
        The index of the trivial multiplier where it is known (the harmonic balance's: the
        eigenvector along the orbit); None: the multiplier nearest 1 (the shooting's).

    Examples
    --------
    >>> from rotorbody.dynamics.limit_cycles import LimitCycle
    >>> LimitCycle.__dataclass_fields__["period"].type
    'float'
    """

    period: float
    whirl_frequency: float
    state: np.ndarray
    multipliers: np.ndarray
    element_rate_amplitude: float
    lag_amplitude: float
    residual: float
    settings: dict = field(default_factory=dict)
    trivial: int | None = None

    @property
    def stable(self) -> bool:
        """Every multiplier but the trivial one inside the unit circle."""
        return bool(np.all(np.abs(self.others) < 1.0))

    @property
    def others(self) -> np.ndarray:
        """The multipliers but the trivial one (:attr:`trivial`, or the nearest 1)."""
        return non_trivial(self.multipliers, self.trivial)

    def to_dict(self) -> dict:
        """The cycle in JSON types.

        Returns
        -------
        dict
            Its numbers, the multipliers as (real, imaginary) pairs, and the settings.
        """
        return {
            "period": self.period,
            "whirl_frequency": self.whirl_frequency,
            "state": self.state.tolist(),
            "multipliers": [[float(m.real), float(m.imag)] for m in self.multipliers],
            "element_rate_amplitude": self.element_rate_amplitude,
            "lag_amplitude": self.lag_amplitude,
            "residual": self.residual,
            "stable": self.stable,
            "trivial": self.trivial,
            "settings": self.settings,
        }


@dataclass(frozen=True)
class LimitCycleBranch:
    """Limit cycles continued in one parameter (:func:`limit_cycle_branch`).

    Parameters
    ----------
    parameter : str
        The swept parameter's name.
    values : ndarray, (k,)
        Its values.
    cycles : tuple of LimitCycle
        The cycle at each value.

    Examples
    --------
    >>> from rotorbody.dynamics.limit_cycles import LimitCycleBranch
    >>> LimitCycleBranch("interblade_damping", np.array([]), ()).to_dict()["values"]
    []
    """

    parameter: str
    values: np.ndarray
    cycles: tuple[LimitCycle, ...]

    def to_dict(self) -> dict:
        """The branch in JSON types.

        Returns
        -------
        dict
            The parameter, its values and each cycle's :meth:`LimitCycle.to_dict`.
        """
        return {
            "parameter": self.parameter,
            "values": [float(v) for v in self.values],
            "cycles": [c.to_dict() for c in self.cycles],
        }


def describing_function_amplitude(
    critical_damping: float, damping: float, post_knee_ratio: float, knee: float
) -> float:
    """The element-rate amplitude V where the saturating damper's equivalent damping
    c (beta + (1 - beta) N(v_k / V)) equals the critical c_crit (the one-harmonic balance of
    the damper; :mod:`rotorbody.model.elements.saturating` gives N).

    Parameters
    ----------
    critical_damping, damping : float
        c_crit (the linear law's stability boundary) and the damper's c, both as
        ``interblade_damping``; beta c < c_crit < c.
    post_knee_ratio : float
        beta.
    knee : float
        v_k, per Omega R.

    Returns
    -------
    float
        V, per Omega R.

    Examples
    --------
    >>> from rotorbody.dynamics.limit_cycles import describing_function_amplitude
    >>> round(describing_function_amplitude(1.0, 1.5, 0.0, 1.0), 4)  # N = 2/3 at r = 0.5533
    1.8074
    """
    if not 0.0 <= post_knee_ratio < 1.0:
        raise ParameterError("damper_post_knee_ratio", post_knee_ratio, "0 <= beta_k < 1")
    target = (critical_damping / damping - post_knee_ratio) / (1.0 - post_knee_ratio)
    if not 0.0 < target < 1.0:
        raise ParameterError(
            "interblade_damping",
            damping,
            f"between the critical {critical_damping:g} and it over the post-knee ratio "
            f"{post_knee_ratio:g}: no cycle of the damper otherwise",
        )

    def balance(r):
        return 2.0 / math.pi * (math.asin(r) + r * math.sqrt(1.0 - r * r)) - target

    return knee / brentq(balance, 1e-12, 1.0, xtol=1e-15)


def limit_cycle(
    params: RotorBodyParameters,
    amplitude: float | None,
    condition: str = "hub",
    mode: str = "lag regressive",
    ordering: str = "exact",
    tol: float = 1e-10,
    max_iterations: int = 12,
    progress: Callable[[int, float], None] | None = None,
    start: LimitCycle | None = None,
) -> LimitCycle:
    """The limit cycle near a mode at an element-rate amplitude, by shooting.

    Parameters
    ----------
    params : RotorBodyParameters
        An isotropic rotor in vacuo, the element law ``params.element_model``.
    amplitude : float or None
        The start's largest element rate (per Omega R): the linear mode ``mode`` scaled to it,
        with the period of its rotating-frame frequency (not read with ``start``).
    condition : {"hub"}
        The isotropic hub (the clamped rotor is refused: no cycle in vacuo).
    mode : str
        The label of the linear mode the cycle grows from.
    ordering : {"exact", "eps2"}
    tol : float
        Newton's tolerance on the shooting residual (module docstring).
    max_iterations : int
        Newton iterations before :class:`~rotorbody.errors.ConvergenceError`.
    progress : callable, optional
        Called with the iteration and its residual.
    start : LimitCycle, optional
        A neighbouring cycle (another parameter value) to start from instead.

    Returns
    -------
    LimitCycle

    Raises
    ------
    ParameterError
        A condition where the cycle is a torus, or a bad argument.
    ConvergenceError
        Newton's method did not converge (its residuals; start nearer).

    Examples
    --------
    See ``tests/test_limit_cycles.py``: the saturating damper's unstable cycle in Coleman's
    isotropic hub, at the describing function's amplitude to 0.06 %.

    >>> from rotorbody.dynamics.limit_cycles import limit_cycle
    >>> from rotorbody.model.params import RotorBodyParameters
    >>> limit_cycle(RotorBodyParameters(lock_number=0.0), 1e-3, "ground")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    rotorbody.errors.ParameterError: parameter condition='ground' is invalid: ...
    """
    f = rotating_frame(params, condition, ordering)
    if condition != "hub":
        raise ParameterError(
            "condition",
            condition,
            "hub: the clamped rotor in vacuo has no limit cycle (its dampers act in the "
            "rotating frame, where the Jacobi integral only falls)",
        )
    system = aeroelastic_system(params, condition, ordering=ordering)
    structure = system.structure
    n = structure.n_dofs
    blades = structure.n_blades * structure.blade_dofs
    phase = blades if n > blades else 1  # the hub's x_r rate (the clamped rotor: blade 1's)
    if start is not None:
        state, period = start.state, start.period
        regressive = bool(start.settings["regressive"])
    elif amplitude is not None and math.isfinite(amplitude) and amplitude > 0.0:
        state, period, regressive = _start(params, condition, structure, mode, amplitude, system)
    else:
        raise ParameterError("amplitude", amplitude, "> 0 (an element rate, per Omega R)")

    def flow(z, duration):
        sol = solve_ivp(f, (0.0, duration), z, method="DOP853", rtol=1e-12, atol=1e-16)
        return sol.y[:, -1]

    def residual(u):
        scale, z = u[-2], u[-2] * u[:-2]
        map_ = (flow(z, u[-1]) - z) / scale
        return np.concatenate([map_, [f(0.0, z)[phase] / scale, u[:-2] @ u[:-2] - 1.0]])

    norm = np.linalg.norm(state)
    u = np.concatenate([state / norm, [norm, period]])
    u, jacobian, history = _newton(residual, u, tol, max_iterations, progress)
    multipliers = np.linalg.eigvals(jacobian[:-2, :-2] + np.eye(2 * n))  # the monodromy
    cycle_state = u[-2] * u[:-2]
    rate, lag = _amplitudes(f, system, cycle_state, u[-1], params.rotor_speed, blades)
    settings = {
        "parameters": params.as_dict(),
        "condition": condition,
        "ordering": ordering,
        "mode": mode,
        "start": "a neighbour's cycle" if start is not None else f"amplitude {amplitude:g}",
        "regressive": regressive,
        "residuals": history,
        "method": "shooting, DOP853 rtol 1e-12, forward differences",
    }
    whirl = params.rotor_speed + (-1.0 if regressive else 1.0) * 2 * math.pi / u[-1]
    return LimitCycle(
        float(u[-1]),
        float(whirl),
        cycle_state,
        multipliers[np.argsort(-np.abs(multipliers))],
        rate,
        lag,
        history[-1],
        settings,
    )


def _newton(residual, u, tol, max_iterations, progress):
    """Newton's method on the shooting residual: the solution, the Jacobian of its last step
    (at the solution where it converged at once) and the residuals."""
    history: list[float] = []
    jacobian = None
    for iteration in range(max_iterations + 1):
        g = residual(u)
        history.append(float(np.abs(g).max()))
        if progress is not None:
            progress(iteration, history[-1])
        if history[-1] <= tol:
            break
        if iteration == max_iterations or not np.isfinite(history[-1]):
            raise ConvergenceError(
                f"the limit cycle's shooting did not converge in {iteration} Newton "
                f"iterations (residuals {', '.join(f'{r:.1e}' for r in history)})",
                "start from an amplitude nearer the cycle's, or from another mode, or take "
                "smaller steps along a branch",
            )
        jacobian = _jacobian(residual, u, g)
        u = u + np.linalg.solve(jacobian, -g)
    if jacobian is None:
        jacobian = _jacobian(residual, u, g)
    return u, jacobian, history


def limit_cycle_branch(
    params: RotorBodyParameters,
    parameter: str,
    values: Sequence[float] | np.ndarray,
    amplitude: float,
    condition: str = "hub",
    mode: str = "lag regressive",
    ordering: str = "exact",
    progress: Callable[[int, int], None] | None = None,
) -> LimitCycleBranch:
    """Limit cycles continued in one parameter: the first from ``amplitude`` as
    :func:`limit_cycle`, each next from its neighbour's cycle (natural continuation).

    Parameters
    ----------
    params : RotorBodyParameters
        The configuration at the other parameters.
    parameter : str
        The parameter swept (a numeric field of :class:`RotorBodyParameters`).
    values : sequence of float
        Its values, in the order continued.
    amplitude : float
        The first cycle's start (an element rate, per Omega R).
    condition, mode, ordering
        As :func:`limit_cycle`.
    progress : callable, optional
        Called with the points done and their number.

    Returns
    -------
    LimitCycleBranch

    Raises
    ------
    ParameterError
        An unknown parameter, or a value outside its range.
    ConvergenceError
        Where a point does not converge from its neighbour (its value named).

    Examples
    --------
    See ``tests/test_limit_cycles.py``.

    >>> from rotorbody.dynamics.limit_cycles import limit_cycle_branch
    >>> from rotorbody.model.params import RotorBodyParameters
    >>> p = RotorBodyParameters(lock_number=0.0)
    >>> limit_cycle_branch(p, "omega", [1.0], 1e-3)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    rotorbody.errors.ParameterError: parameter parameter='omega' is invalid: ...
    """
    require_swept_parameter(parameter)
    swept = np.asarray(values, dtype=float)
    cycles: list[LimitCycle] = []
    for k, value in enumerate(swept):
        point = params.replace(**{parameter: float(value)})
        previous = cycles[-1] if cycles else None
        try:
            cycles.append(limit_cycle(point, amplitude, condition, mode, ordering, start=previous))
        except ConvergenceError as error:
            raise ConvergenceError(f"at {parameter}={value:g}: {error}") from None
        if progress is not None:
            progress(k + 1, swept.size)
    return LimitCycleBranch(parameter, swept, tuple(cycles))


def require_swept_parameter(parameter: str) -> None:
    """Refuse, in one line, a swept parameter that is not a real field of the parameters.

    Parameters
    ----------
    parameter : str
        The name.

    Raises
    ------
    ParameterError
        Not a field, or a text or integer one.

    Examples
    --------
    >>> from rotorbody.dynamics.limit_cycles import require_swept_parameter
    >>> require_swept_parameter("interblade_damping")  # a real field: no error
    """
    spec = FIELD_SPECS.get(parameter)
    if spec is None or spec.text or spec.integer:
        names = ", ".join(k for k, v in FIELD_SPECS.items() if not (v.text or v.integer))
        raise ParameterError("parameter", parameter, f"a real parameter: {names}")


def _start(params, condition, structure, mode, amplitude, system):
    """The linear mode scaled to the element-rate amplitude, in the rotating frame at the
    phase where the phase coordinate's rate is zero, and its rotating-frame period."""
    linear = params.replace(element_model="linear")
    modes = mbc_modes(RotorBodySystem(linear, condition))
    if mode not in modes.labels:
        raise ParameterError("mode", mode, ", ".join(modes.labels))
    chosen = modes[mode]
    n = structure.n_dofs
    blades = structure.n_blades * structure.blade_dofs
    speed, j = params.rotor_speed, QUARTER_TURN
    best = None
    for angle in np.linspace(0.0, 2 * math.pi, 73)[:-1]:  # the phase: the hub's x_r rate = 0
        start = mode_disturbance(
            structure, chosen.shape * np.exp(1j * angle), chosen.eigenvalue, 1.0
        )
        q, qd = np.array(start.coordinates), np.array(start.rates)
        if n > blades:
            qd[blades:] = qd[blades:] - speed * j @ q[blades:]
        z = np.concatenate([q, qd])
        measure = abs(z[n + blades]) if n > blades else abs(z[n + 1])
        if best is None or measure < best[0]:
            best = (measure, z)
    z = best[1]
    fixed = fixed_frame_state(z, 0.0, speed, n, blades)
    _, rate = element_motion(system, np.zeros(1), fixed[None, :n], fixed[None, n:])
    z = z * amplitude / max(np.abs(rate).max(), 1e-300)
    frequency = abs(speed - chosen.eigenvalue.imag)  # in the rotating frame
    return z, 2 * math.pi / frequency, bool(chosen.eigenvalue.imag < speed)


def _amplitudes(f, system, state, period, speed, blades):
    """The largest element rate and lag angle on the orbit (257 points)."""
    n = system.structure.n_dofs
    times = np.linspace(0.0, period, 257)
    sol = solve_ivp(
        f, (0.0, period), state, method="DOP853", rtol=1e-12, atol=1e-16, dense_output=True
    )
    fixed = fixed_frame_state(sol.sol(times).T, times, speed, n, blades)
    _, rate = element_motion(system, times, fixed[:, :n], fixed[:, n:])
    lag = system.structure.model.lag_angle_weights(system.params.blade(1))
    nd = system.structure.blade_dofs
    angles = fixed[:, :blades].reshape(len(times), -1, nd) @ lag
    return float(np.abs(rate).max()), float(np.abs(angles).max())


def _jacobian(residual, u, g):
    """Forward differences of the shooting residual: step 1e-6 on the unit z_hat's entries,
    1e-6 relative on the scale and the period (rtol 1e-12 flows: errors about 1e-6)."""
    columns = []
    for k in range(u.size):
        step = 1e-6 * (1.0 if k < u.size - 2 else abs(u[k]))
        shifted = u.copy()
        shifted[k] += step
        columns.append((residual(shifted) - g) / step)
    return np.array(columns).T
