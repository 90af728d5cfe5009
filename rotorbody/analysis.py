"""One entry point per analysis: modes, trim and loads of a configuration (the only dispatcher).

``lock_number = 0``: the in-vacuo modes about the zero state (:mod:`rotorbody.stability.modes`).
``lock_number > 0``: trim, then the modes of the perturbation equations with aerodynamics and
Peters-He inflow (:mod:`rotorbody.stability.aeroelastic_modes`): in hover the axisymmetric hover
trim (MBC where time-invariant, else Floquet); in forward flight (condition ``air``) the
propulsive trim of :mod:`rotorbody.trim.propulsive` and a Floquet analysis about its periodic state.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import astuple, replace
from typing import Any, TypeVar

import numpy as np

from rotorbody.aero.aeroelastic_system import aeroelastic_system
from rotorbody.aero.strip_theory import Controls
from rotorbody.dynamics.simulation import Disturbance, TimeHistory
from rotorbody.dynamics.simulation import simulate as simulate_from
from rotorbody.errors import ConvergenceError, ParameterError
from rotorbody.loads import RotorLoads, root_loads
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.system import RotorBodySystem, require_vacuum
from rotorbody.stability.aeroelastic_modes import hover_modes, trim_floquet_modes
from rotorbody.stability.floquet_modes import floquet_modes
from rotorbody.stability.modes import ModeSet, PeriodicSystemError, mbc_modes
from rotorbody.trim.autopilot import autopilot_trim
from rotorbody.trim.continuation import continued_trim, swept_parameter
from rotorbody.trim.propulsive import hover_trim, propulsive_trim
from rotorbody.trim.state import StartError, Trim, TrimError, system_of

__all__ = ["in_vacuo_modes", "loads", "modes", "modes_many", "simulate", "trim"]

T = TypeVar("T")

METHODS: tuple[str, ...] = ("auto", "mbc", "floquet")


def in_vacuo_modes(
    params: RotorBodyParameters,
    condition: str = "ground",
    ordering: str = "eps2",
    blade_model: str | None = None,
    method: str = "auto",
) -> ModeSet:
    """Labelled modes of the linearised in-vacuo system about the zero state.

    Parameters
    ----------
    params : RotorBodyParameters
        Configuration; ``lock_number`` must be 0 (aerodynamics come with trim).
    condition : {"clamped", "ground", "air", "hub"}
        Body fixed, on its ground springs, free in flight, or the translating hub of Coleman &
        Feingold.
    ordering : {"eps2", "exact"}
        Both give the same linearisation about the zero state.
    blade_model : str, optional
        A registered blade model; default ``params.blade_model``.
    method : {"auto", "mbc", "floquet"}
        ``mbc``: eigenvalues of the time-invariant multiblade system (refused with
        :class:`PeriodicSystemError` when it is periodic); ``floquet``: the Floquet analysis
        of :mod:`rotorbody.stability.floquet_modes`; ``auto``: MBC where the multiblade system is
        time-invariant, Floquet otherwise.

    Returns
    -------
    ModeSet
        One labelled mode per conjugate pair (docs/conventions.md, Mode names).

    Examples
    --------
    >>> from rotorbody import RotorBodyParameters
    >>> vacuo = in_vacuo_modes(RotorBodyParameters(lock_number=0.0), "clamped")
    >>> round(vacuo["flap collective"].frequency, 6)  # the rotating flap frequency omega_beta0
    1.05
    """
    require_vacuum(params, "the in-vacuo mode analysis")
    system = RotorBodySystem(params, condition, blade_model=blade_model, ordering=ordering)
    return modes_of(system, method)


def modes_of(system: RotorBodySystem, method: str = "auto") -> ModeSet:
    """Modes of an assembled system about its zero state by ``method`` (see in_vacuo_modes)."""
    if method not in METHODS:
        raise ValueError(f"method={method!r} is unknown: valid are {', '.join(METHODS)}")
    require_vacuum(system.params, "the in-vacuo mode analysis")
    if method == "floquet":
        return floquet_modes(system)
    try:
        return mbc_modes(system)
    except PeriodicSystemError:
        if method == "mbc":
            raise
        return floquet_modes(system)


def modes(
    params: RotorBodyParameters,
    condition: str = "ground",
    method: str = "auto",
    ordering: str = "eps2",
    blade_model: str | None = None,
    span_points: int = 8,
    start: ModeSet | Trim | Sequence[ModeSet | Trim] | None = None,
    around_folds: bool = True,
    inflow: str = "peters-he",
) -> ModeSet:
    """Labelled modes of any configuration (see the module docstring).

    The one place that chooses the analysis: in vacuo (``lock_number = 0``), about the hover
    trim (``advance_ratio = 0``), or about the propulsive trim in forward flight (condition
    ``air``); each analysis builds its system once (:func:`aeroelastic_system`). The result
    carries its trim (``ModeSet.trim``).

    Parameters
    ----------
    params : RotorBodyParameters
        The configuration (``lock_number`` 0: in vacuo; ``advance_ratio`` > 0: flight).
    condition : {"clamped", "ground", "air", "hub"}
        The body fixed, on its ground springs, free in flight, or the translating hub of
        Coleman & Feingold; forward flight is analysed in ``"air"``.
    method : {"auto", "mbc", "floquet"}
        As :func:`in_vacuo_modes`: eigenvalues of the time-invariant multiblade system, or a
        Floquet analysis (forward flight is always Floquet's).
    ordering : {"eps2", "exact"}
        The equations to second order in the small angles (the paper's) or exact.
    blade_model : str, optional
        Default: the parameter ``blade_model``.
    span_points : int
        Gauss points over the span for the aerodynamics.
    start : ModeSet, Trim or sequence of them, optional
        A neighbouring point's modes (or its trim, or several neighbours', tried in turn),
        whose trim starts this point's: the same trims to their tolerance in fewer Newton
        iterations along a sweep or over a grid; in forward flight, where Newton from it
        fails, the branch is continued from it through the 1/rev lag resonance
        (:mod:`rotorbody.trim.continuation`).
    around_folds : bool
        False stops at a fold of that branch, for a sweep that continues from the other side
        too (:func:`modes_many`).
    inflow : str
        A registered inflow model (:func:`rotorbody.aero.inflow.registered_inflow_models`).

    Returns
    -------
    ModeSet
        The labelled modes, with the trim they are about (``ModeSet.trim``; None in vacuo).

    Examples
    --------
    >>> from rotorbody import RotorBodyParameters
    >>> hover = modes(RotorBodyParameters(interblade_stiffness=0.4))
    >>> hover.method, hover.trim.periodic
    ('mbc', False)
    >>> flight = modes(RotorBodyParameters(advance_ratio=0.2), "air")
    >>> flight.method, flight.trim.periodic
    ('floquet', True)
    """
    if method not in METHODS:
        raise ValueError(f"method={method!r} is unknown: valid are {', '.join(METHODS)}")
    starts = start if isinstance(start, tuple | list) else (start,)
    begin = tuple(s if isinstance(s, Trim) else s.trim for s in starts if s is not None)
    try:
        return _modes(
            params,
            condition,
            method,
            ordering,
            blade_model,
            span_points,
            begin,
            around_folds,
            inflow,
        )
    except TrimError:
        raise
    except ConvergenceError as error:  # say which parameters make the problem hard
        far = params.far_from_table1()
        if not far:
            raise
        raise ConvergenceError(f"{error}; or change {far}, far from the paper's values") from None


def _modes(
    params,
    condition,
    method,
    ordering,
    blade_model,
    span_points,
    start,
    around_folds=True,
    inflow="peters-he",
) -> ModeSet:
    if params.lock_number == 0.0:
        return in_vacuo_modes(params, condition, ordering, blade_model, method)
    if params.advance_ratio != 0.0:
        _require_flight_condition(params, condition)
        if method == "mbc":
            raise PeriodicSystemError(
                "forward flight has periodic equations: method 'floquet' or 'auto' (valid)"
            )
        flight = tuple(s for s in start if s is not None and s.periodic)
        options = dict(
            span_points=span_points, ordering=ordering, blade_model=blade_model, inflow=inflow
        )
        trim = _flight_trim(params, flight, options, around_folds)
        return replace(trim_floquet_modes(system_of(trim), trim), trim=trim)
    system = aeroelastic_system(params, condition, blade_model, ordering, span_points, inflow)
    hover = next((s for s in start if s is not None and not s.periodic), None)
    trim = hover_trim(system, start=hover)
    return replace(_hover_modes(system, trim, method), trim=trim)


def _flight_trim(
    params: RotorBodyParameters, starts: tuple[Trim, ...], options: dict, around_folds=True
) -> Trim:
    """The propulsive trim, from ``starts`` where given (neighbours along a sweep, the one
    below first): Newton from each in turn; where none converges, each one's branch continued
    to it (:func:`continued_trim`), then (``around_folds``) the first one's around its folds
    (through the 1/rev lag resonance); where that fails too, the trim alone from the hover
    start, whose error is the one raised (not ``around_folds``: the continuation's). A start
    of another problem raises :class:`StartError` (the caller's fallback)."""
    between = _between(params, starts)
    for start in ((between,) if between is not None else ()) + tuple(starts):
        try:  # from a neighbour Newton converges in 3-5 iterations, or not: then continuation
            return propulsive_trim(
                params, "air", start=start, fallback=False, max_iterations=8, **options
            )
        except StartError:
            raise
        except (ConvergenceError, ValueError):
            continue
    attempts = [(start, False) for start in starts]
    attempts += [(start, True) for start in starts[:1] if around_folds]
    error = None
    for start, folds in attempts:  # along each neighbour's branch, then past a fold
        try:
            return continued_trim(params, start, around_folds=folds)
        except (ConvergenceError, ValueError) as failure:
            error = failure
    if error is not None and not around_folds:
        raise error  # a sweep's pass that follows its branch only (modes_many)
    return propulsive_trim(params, "air", **options)


def _between(params: RotorBodyParameters, starts: tuple[Trim, ...]) -> Trim | None:
    """The linear interpolation of two neighbours' trims at ``params`` (a sweep's value
    between theirs, in the one parameter in which they differ): Newton's best start between
    two trims of one branch (two or three iterations); None unless there are two such."""
    if len(starts) != 2:
        return None
    a, b = starts
    name = swept_parameter(a.params, b.params)
    if name is None or swept_parameter(params, a.params) not in (name, None):
        return None
    va, vb, v = (float(getattr(x, name)) for x in (a.params, b.params, params))
    if a.q.shape != b.q.shape or not min(va, vb) < v < max(va, vb):
        return None
    t = (v - va) / (vb - va)

    def mix(x, y):
        return (1.0 - t) * np.asarray(x) + t * np.asarray(y)

    controls = Controls(*mix(astuple(a.controls), astuple(b.controls)))
    return replace(
        a,
        params=params,
        controls=controls,
        attitude=tuple(mix(a.attitude, b.attitude)),
        q=mix(a.q, b.q),
        qd=mix(a.qd, b.qd),
        inflow_states=mix(a.inflow_states, b.inflow_states),
    )


def _hover_modes(system, trim, method) -> ModeSet:
    """MBC modes about the hover trim, or Floquet (asked for, or where the multiblade
    equations vary with azimuth and the method allows it)."""
    if method == "floquet":
        return trim_floquet_modes(system, trim)
    try:
        return hover_modes(system, trim)
    except PeriodicSystemError:
        if method == "mbc":
            raise
        return trim_floquet_modes(system, trim)


def modes_many(
    param_sets: Iterable[RotorBodyParameters],
    condition: str = "air",
    ordering: str = "eps2",
    *,
    method: str = "auto",
) -> list[ModeSet | Exception]:
    """:func:`modes` of many parameter sets, in their order, by continuation: each point's
    trim starts from the last trim before it in the list (``modes(..., start=)``) where that
    is a trim of the same problem (blade model, Nb, hover or flight), else from its own
    start. Each entry is the point's modes, or the exception its :func:`modes` raises (a
    trim that does not converge, a parameter out of range, an arithmetic error), so that one
    failing point does not stop the others. The same modes as point by point, the trims to
    their tolerance (flight controls to about 1e-13 rad), in fewer Newton iterations along a
    sweep: at mu = 0.2, 3 from a neighbour 0.1 away in omega_h against 5
    (``benchmarks/bench_speed.py``).

    Where the trims' branch folds (the 1/rev lag resonance in forward flight, where the trim
    is not unique: :mod:`rotorbody.trim.continuation`), the list is continued three ways: forward,
    stopping at a fold; then backward through each run of points that failed, from the next
    point that converged (the branch beyond the fold); then, for a run of failures to the
    end of the list, its last point alone (else around the fold by pseudo-arclength from the
    point before the run) and backward from it. A point that has trims on both branches
    keeps the one continued forward (a quasi-static sweep's, with its jump at the fold).

    Parameters
    ----------
    param_sets : iterable of RotorBodyParameters
        The points, neighbours in order (a sweep).
    condition, ordering, method
        As :func:`modes`.

    Returns
    -------
    list of ModeSet or Exception
        One entry per point, in order.

    Examples
    --------
    Ground resonance along omega_h, in vacuo: the coalesced lag regressive and body root's
    growth rate falls through zero as the elements stiffen the lag mode:

    >>> from rotorbody import RotorBodyParameters, modes_many
    >>> base = RotorBodyParameters(lock_number=0.0, lag_damping=0.02, pitch_damping=0.05,
    ...                            roll_damping=0.05)
    >>> sweep = [base.replace(interblade_stiffness=w) for w in (0.0, 0.2, 0.4)]
    >>> root = ("lag regressive", "body pitch", "body roll")
    >>> [round(found.least_stable(*root), 4) for found in modes_many(sweep, "ground")]
    [0.0252, 0.0016, -0.0068]
    """
    params = list(param_sets)
    results = _one_way(params, range(len(params)), condition, method, ordering)
    _backward(params, results, condition, method, ordering)
    while True:  # what is left runs to the end of the list: its last point alone (far from
        # the fold, where the trim is unique), else around the fold from before; back from it
        left = [i for i, r in enumerate(results) if isinstance(r, Exception)]
        before = [i for i in left if any(isinstance(r, ModeSet) for r in results[:i])]
        if not before:
            return results
        i = before[-1]
        previous = next(r for r in results[:i][::-1] if isinstance(r, ModeSet))
        results[i] = _attempt(params[i], condition, method, ordering, None, True)
        if isinstance(results[i], Exception):
            results[i] = _attempt(params[i], condition, method, ordering, previous, True)
        if isinstance(results[i], Exception):
            return results
        _backward(params, results, condition, method, ordering)


def _backward(params, results, condition, method, ordering) -> None:
    """Continue back through each run of failed points from the point after it that
    converged (in place)."""
    for run, after in _failed_runs(results):
        back = _one_way(params, run[::-1], condition, method, ordering, results[after])
        for i, result in zip(run[::-1], back, strict=True):
            results[i] = result


def _one_way(params, order, condition, method, ordering, previous=None, around_folds=False):
    """:func:`modes` of ``params[k]`` for k in ``order``, each from the last that converged
    (``previous`` first), not around a fold; the results in that order."""
    out = []
    for k in order:
        result = _attempt(params[k], condition, method, ordering, previous, around_folds)
        out.append(result)
        if isinstance(result, ModeSet) and result.trim is not None:
            previous = result
    return out


def _failed_runs(results) -> list[tuple[list[int], int]]:
    """The maximal runs of failed entries followed by a converged one: (their indices, the
    converged one's)."""
    runs, current = [], []
    for i, result in enumerate(results):
        if isinstance(result, Exception):
            current.append(i)
        elif current:
            if result.trim is not None:
                runs.append((current, i))
            current = []
    return runs


def _attempt(params, condition, method, ordering, previous, around_folds):
    """:func:`modes` from ``previous`` (where it is a result of the same problem), or the
    exception that stops it."""
    try:
        return from_neighbour(
            lambda start: modes(
                params, condition, method, ordering, start=start, around_folds=around_folds
            ),
            previous,
        )
    except (ValueError, ConvergenceError, ArithmeticError) as error:
        return error


def from_neighbour(analysis: Callable[[Any], T], previous) -> T:
    """``analysis(previous)``, the analysis started from a neighbouring point's result (a
    trim, or modes that carry one), where that is a result of the same problem; else (a
    :class:`StartError`: another blade model or Nb, hover against flight) or without a
    neighbour, ``analysis(None)``, the analysis from its own start."""
    if previous is not None:
        try:
            return analysis(previous)
        except StartError:
            pass
    return analysis(None)


TRIM_METHODS: tuple[str, ...] = ("newton", "autopilot")


def trim(
    params: RotorBodyParameters,
    condition: str = "ground",
    method: str = "newton",
    inflow: str = "peters-he",
    ordering: str = "eps2",
    start: Trim | None = None,
) -> Trim:
    """The trimmed state: the hover equilibrium in any condition, or in the condition ``air``
    the propulsive trim at any advance ratio.

    Parameters
    ----------
    params : RotorBodyParameters
        With ``lock_number`` > 0 (a trim needs the aerodynamics).
    condition : {"clamped", "ground", "air", "hub"}
        The body fixed, on its ground springs, free in flight, or the translating hub; forward
        flight (``advance_ratio`` > 0) is trimmed in ``"air"`` only.
    method : {"newton", "autopilot"}
        In ``"air"``: Newton periodic shooting (:mod:`rotorbody.trim.propulsive`) or the
        autopilot (:mod:`rotorbody.trim.autopilot`, its independent check); the hover
        equilibrium of the other conditions is Newton's (``"autopilot"`` is refused there).
    inflow : str
        A registered inflow model (``"peters-he"``, ``"uniform"``).
    ordering : {"eps2", "exact"}
        The equations to second order in the small angles (the paper's eps^2 ordering) or
        exact.
    start : Trim, optional
        A neighbouring point's trim to start Newton from (continuation).

    Returns
    -------
    Trim
        Controls, attitude, the state over the revolution and the settings that made it.

    Examples
    --------
    >>> from rotorbody import RotorBodyParameters
    >>> hover = trim(RotorBodyParameters())
    >>> round(float(hover.controls.collective), 4), hover.periodic
    (0.204, False)
    """
    if method not in TRIM_METHODS:
        raise ValueError(f"method={method!r} is unknown: valid are {', '.join(TRIM_METHODS)}")
    _require_aerodynamics(params, "a trim")
    if start is not None and method != "newton":
        raise ValueError(f"start= is for method 'newton' (valid), not {method!r}")
    if condition == "air":
        if method == "autopilot":
            return autopilot_trim(params, "air", inflow=inflow, ordering=ordering)
        return propulsive_trim(params, "air", inflow=inflow, ordering=ordering, start=start)
    if method == "autopilot":
        raise ValueError(
            f"method='autopilot' is for the propulsive trim in the condition 'air', not "
            f"{condition!r}: valid there is 'newton' (the hover equilibrium)"
        )
    _require_flight_condition(params, condition)
    system = aeroelastic_system(params, condition, ordering=ordering, inflow=inflow)
    return hover_trim(system, start=start)


def loads(
    params: RotorBodyParameters, ordering: str = "eps2", start: Trim | None = None
) -> RotorLoads:
    """Blade 1's root moments and element 1's force over a revolution of the propulsive trim
    in the condition ``air`` (:func:`rotorbody.loads.root_loads`).

    Parameters
    ----------
    params : RotorBodyParameters
        The configuration, in flight (``advance_ratio``, ``blade_loading``).
    ordering : {"eps2", "exact"}
        "exact" keeps the terms the paper's eps^2 ordering drops: the flap root moment's
        decrease with omega_h (the paper's Fig. 2 claim) is third order and shows only then.
    start : Trim, optional
        A neighbouring point's trim to continue from (as :func:`trim`).

    Returns
    -------
    RotorLoads
        The azimuth, the flap and lag angles, the root moments (per I_b Omega^2) and the
        element force over one revolution, with the trim (``RotorLoads.trim``).

    Examples
    --------
    >>> from rotorbody import RotorBodyParameters
    >>> flight = loads(RotorBodyParameters(advance_ratio=0.2))
    >>> flight.flap_root_moment.shape == flight.azimuth.shape
    True
    """
    _require_aerodynamics(params, "loads")
    return root_loads(propulsive_trim(params, "air", ordering=ordering, start=start))


def simulate(
    params: RotorBodyParameters,
    condition: str = "ground",
    disturbance: Disturbance | None = None,
    revolutions: float = 20.0,
    ordering: str = "exact",
    samples_per_rev: int = 64,
    rtol: float = 1e-10,
    progress: Callable[[float], None] | None = None,
) -> TimeHistory:
    """The analytic model's response to a disturbance in time
    (:func:`rotorbody.dynamics.simulation.simulate`): from the zero state in vacuo, from the
    hover trim of the same ordering with aerodynamics.

    Parameters
    ----------
    params : RotorBodyParameters
        The configuration (``element_model`` its interblade law).
    condition : {"ground", "air", "clamped", "hub"}
    disturbance : Disturbance, optional
        The initial angles and rates. Default: blade 1 lagged by 0.01 rad.
    revolutions : float
        How long, in revolutions.
    ordering : {"exact", "eps2"}
        The equations marched and trimmed.
    samples_per_rev : int
        Output points per revolution.
    rtol : float
        The integrator's relative tolerance.
    progress : callable, optional
        Called with the fraction done after each revolution.

    Returns
    -------
    TimeHistory
        The rotating and multiblade coordinates, the element forces and the settings.

    Examples
    --------
    >>> from rotorbody import RotorBodyParameters
    >>> from rotorbody.dynamics.simulation import Disturbance
    >>> history = simulate(RotorBodyParameters(), "ground", Disturbance(lag=1e-3), 0.5,
    ...                    samples_per_rev=8)
    >>> history.settings["start"], history.inflow_states.shape
    ('trim', (5, 3))
    """
    start = None
    if params.lock_number > 0.0:
        _require_flight_condition(params, condition)  # before the trim
        start = trim(params, condition, ordering=ordering)
    return simulate_from(
        params,
        condition,
        disturbance,
        revolutions,
        ordering,
        samples_per_rev,
        rtol,
        progress=progress,
        trim=start,
    )


def _require_aerodynamics(params: RotorBodyParameters, what: str) -> None:
    if params.lock_number <= 0.0:
        raise ParameterError("lock_number", params.lock_number, f"> 0 ({what} needs aerodynamics)")


def _require_flight_condition(params: RotorBodyParameters, condition: str) -> None:
    """Forward flight is analysed in the condition 'air' only (the one message)."""
    if params.advance_ratio != 0.0 and condition != "air":
        raise ParameterError(
            "advance_ratio",
            params.advance_ratio,
            f"0 (hover) in condition {condition!r}: forward flight is analysed in the "
            "condition 'air'",
        )
