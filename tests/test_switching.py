"""The march through switching surfaces (rotorbody/numerics/switching.py) against a closed form.

The mass on a spring with Coulomb friction, x'' + x = -F sign(x') (Den Hartog, *Mechanical
Vibrations*, 4th ed., 1956, sec. 8.3): each half-swing is half a period of x'' + x = -+F about
x = -+F, so the swings end at t = k pi with x_k = (-1)^k (x_0 - 2 k F), at rest, until the
spring's force |x_k| is no more than F and the mass sticks.
"""

import numpy as np
import pytest

from rotorbody.numerics.switching import march_switched


def _friction(force):
    def rhs(t, x, mode):
        return np.array([x[1], -x[0] - force * mode[0]])

    return rhs


def _velocity(t, x):
    return x[1:]


def test_the_swings_of_coulomb_friction_end_where_the_closed_form_says():
    # from x = 10 at rest with F = 1: -8, 6, -4, 2 at pi, 2 pi, 3 pi, 4 pi, one switch each.
    # Measured at rtol 1e-12: the positions within 2.2e-12 of the closed form, the rates 3.6e-12
    # from rest, the crossings' times within 9.8e-13; the end 2.2e-12 (5.8e-12, 3.2e-12,
    # 9.0e-13 and 5.7e-12 before the restarts carried the step). The mode at the start is the
    # side past it (x'' = -10: moving down)
    times = np.pi * np.arange(1, 5)
    run = march_switched(
        _friction(1.0), _velocity, (0.0, 4.5 * np.pi), np.array([10.0, 0.0]), times, 1e-12, 1e-14
    )
    assert run.success and run.switches == 4
    expected = [(-1) ** k * (10.0 - 2.0 * k) for k in range(1, 5)]
    assert np.abs(run.y[0] - expected).max() < 1e-11
    assert np.abs(run.y[1]).max() < 6e-12  # at rest at the ends of the swings
    assert np.abs(np.array([t for t, _ in run.crossings]) - times).max() < 2e-12
    assert [float(m[0]) for _, m in run.crossings] == [1.0, -1.0, 1.0, -1.0]
    # the end: half-way through the fifth swing, from 2 towards 0 about x = 1
    assert np.abs(run.end - [1.0, -1.0]).max() < 1e-11


def test_a_state_that_slides_along_a_surface_stops_the_march_with_its_reason():
    # the fifth swing ends at x = 0 at 5 pi, where |x| < F: the mass sticks, and x' = 0 is a
    # sliding surface (Filippov): each side's force sends the state back across it. The
    # march stops there with success False and says why, rather than going on with a mode
    # the state is not on (friction pushing the mass along, back up to x = 2 by 6 pi, before
    # this check). Measured: stopped 1.5e-10 past 5 pi, at x = 4.8e-10 (rtol 1e-10 on a swing
    # of 10; the restarts begun with a fresh step, before, ended 8.8e-12 from 0 by chance:
    # the other swings' ends were 2.6e-10 off at this rtol, 4.8e-10 now)
    run = march_switched(
        _friction(1.0),
        _velocity,
        (0.0, 6.0 * np.pi),
        np.array([10.0, 0.0]),
        np.array([6.0 * np.pi]),
        1e-10,
        1e-12,
        max_switches=20,
    )
    assert not run.success and "slides along surfaces [0]" in run.message
    assert run.switches == 5 and abs(run.reached - 5 * np.pi) < 5e-10
    assert abs(run.end[0]) < 1e-9  # where it stuck: rtol times the swing
    assert run.t.size == 0  # the output at 6 pi was not reached


def test_without_surfaces_it_is_one_plain_march():
    # a smooth system through the same call: the pair's result as it is (x' = -x)
    run = march_switched(
        lambda t, x: -x, None, (0.0, 1.0), np.array([1.0]), np.array([0.5, 1.0]), 1e-12, 1e-14
    )
    assert run.success and run.switches == 0
    assert np.abs(run.y[0] - np.exp(-np.array([0.5, 1.0]))).max() < 1e-12


def _oscillator(t, x, mode=None):
    return np.array([x[1], -x[0]])


def _restart_cost(surface):
    """Evaluations of x'' = -x over 20 with the surface ``surface(t)``, which the right-hand
    side ignores: every crossing is a restart of the pair, and nothing else changes."""
    run = march_switched(
        _oscillator,
        lambda t, x: np.atleast_1d(surface(np.asarray(t))),
        (0.0, 20.0),
        np.array([1.0, 0.0]),
        np.linspace(2.0, 20.0, 10),
        1e-10,
        1e-12,
    )
    assert run.success and abs(run.end - [np.cos(20.0), -np.sin(20.0)]).max() < 2e-10
    return run.nfev, run.switches


def test_a_restart_at_a_crossing_costs_about_one_step():
    # The same march with a surface that never crosses (962 evaluations) and with one that
    # crosses 19 times: each restart begins with the last full step before it and costs 12.1
    # evaluations (one DOP853 step is 12 stages, plus 3 for its dense output; the step cut at
    # the crossing is the loss). Restarted with solve_ivp's own first step, as before, each
    # cost 28.1. The end within 1.4e-10 of cos, -sin.
    never, none = _restart_cost(lambda t: 2.0 + np.sin(3.0 * t))
    crossing, switches = _restart_cost(lambda t: np.sin(3.0 * t + 0.1))
    assert none == 0 and switches == 19
    assert (crossing - never) / switches < 15.0


def test_the_last_full_step_carries_into_the_next_march():
    # two marches over halves, the second begun with the first's step: the same end as one
    # march within the tolerance, for fewer evaluations than a fresh second start
    surface = lambda t, x: np.atleast_1d(np.sin(3.0 * np.asarray(t) + 0.1))  # noqa: E731
    first = march_switched(
        _oscillator, surface, (0.0, 10.0), np.array([1.0, 0.0]), [10.0], 1e-10, 1e-12
    )
    assert first.step is not None and 0.0 < first.step < 10.0
    runs = {
        carried: march_switched(
            _oscillator,
            surface,
            (10.0, 20.0),
            first.end,
            [20.0],
            1e-10,
            1e-12,
            first.mode,
            first_step=first.step if carried else None,
        )  # fmt: skip
        for carried in (True, False)
    }
    exact = np.array([np.cos(20.0), -np.sin(20.0)])
    assert all(abs(run.end - exact).max() < 2e-10 for run in runs.values())
    assert runs[True].nfev < runs[False].nfev


def _dip(t, x):
    # g = (t - 1/2)^2 - 1e-4: below zero for |t - 1/2| < 0.01 only, inside one step of the
    # pair (x' = m: the state is the time, so the steps are long)
    return np.asarray((np.asarray(t) - 0.5) ** 2 - 1e-4)[None, ...]


def test_a_dip_across_a_surface_and_back_inside_one_step_is_found():
    # x' = m with the mode +1 outside the dip and -1 in it: x(1) = 1 - 2 (0.02) = 0.96. The
    # events alone see g > 0 at both ends of the pair's one step and miss it (x(1) = 1); the
    # steps' interior samples find it. Measured: 0.96 within 1.1e-16. After the switch at
    # 0.49 the restart's step (the last full one, cut to the span) spans the exit at 0.51:
    # the search begins just past the restart, which it found again and again (10000
    # switches at 0.49) when it began at the restart itself
    run = march_switched(
        lambda t, x, m: np.array([m[0]]), _dip, (0.0, 1.0), np.array([0.0]), [1.0], 1e-10, 1e-12
    )
    assert run.success and run.switches == 2
    assert abs(run.end[0] - 0.96) < 1e-12
    assert np.abs(np.array([t for t, _ in run.crossings]) - [0.49, 0.51]).max() < 1e-12


def test_a_crossing_at_the_span_s_end_ends_the_march():
    # g = 1 - t reaches zero at the end itself: one switch, the end's sample, success (it
    # looped to max_switches on empty spans before)
    run = march_switched(
        lambda t, x, m: np.array([1.0]),
        lambda t, x: np.asarray(1.0 - np.asarray(t))[None, ...],
        (0.0, 1.0),
        np.array([0.0]),
        [0.5, 1.0],
        1e-10,
        1e-12,
    )
    assert run.success and run.switches == 1 and run.t.tolist() == [0.5, 1.0]
    assert abs(run.y[0, -1] - 1.0) < 1e-12


def test_an_output_at_the_span_s_start_is_the_start():
    # the outputs are the times asked for, the start's included (shifted by one before)
    run = march_switched(
        lambda t, x, m: -x, _dip, (0.0, 1.0), np.array([1.0]), [0.0, 0.25], 1e-12, 1e-14
    )
    assert run.t.tolist() == [0.0, 0.25]
    assert run.y[0, 0] == 1.0 and abs(run.y[0, 1] - np.exp(-0.25)) < 1e-12


def test_saltation_matrix_of_a_kink_against_the_flow_s_central_differences():
    # x' = f- (constant) until the surface g = x_0 - 3 t reaches zero, then f+: the flow to
    # t = 1 is piecewise linear in the start, so its central differences are exact to
    # round-off, and they are the saltation matrix S = I + (f+ - f-) grad(g)^T / (grad g . f-
    # + dg/dt) (Leine & Nijmeijer 2004, sec. 7.3): measured 1e-10 apart
    from rotorbody.numerics.switching import saltation_matrix

    f_minus, f_plus = np.array([1.0, 0.5]), np.array([-2.0, 1.5])
    gradient, g_t = np.array([1.0, 0.0]), -3.0

    def flow(x, t_end=1.0):
        t_star = x[0] / (3.0 - f_minus[0])  # x_0 + t - 3 t = 0
        return x + f_minus * t_star + f_plus * (t_end - t_star)

    x, h = np.array([0.6, 0.2]), 1e-6
    numeric = np.column_stack([(flow(x + h * e) - flow(x - h * e)) / (2 * h) for e in np.eye(2)])
    matrix = saltation_matrix(f_minus, f_plus, gradient, g_t)
    assert np.abs(matrix - numeric).max() < 1e-9
    assert np.abs(matrix - np.eye(2)).max() > 1.0  # the jump matters
    with pytest.raises(ValueError, match="grazes"):
        saltation_matrix(f_minus, f_plus, gradient, -1.0)  # grad g . f- + dg/dt = 0


def test_bracketed_roots_find_every_root_at_once():
    from rotorbody.numerics.switching import bracketed_roots

    shifts = np.array([-0.9, -0.5, 0.0, 0.3, 0.99])
    calls = []

    def function(index, t):
        calls.append(t.size)
        return np.sin(t) + shifts[index]

    roots = bracketed_roots(function, np.full(5, -np.pi / 2), np.full(5, np.pi / 2))
    assert np.abs(roots - np.arcsin(-shifts)).max() < 1e-15  # measured 5.6e-17
    assert len(calls) < 20  # superlinear: measured 14 calls (2 for the brackets' ends)
    with pytest.raises(ValueError, match="does not change sign"):
        bracketed_roots(function, np.zeros(5) + 1.0, np.zeros(5) + 1.5)


def test_bracketed_roots_converge_where_the_ends_differ_by_many_orders():
    # exp(k t) - 1 on [-1, 1]: at k = 200 the ends' values are -1 and e^200, where the Illinois
    # steps crawl (it returned -1.0 after 100 iterations, unconverged, before the bisection
    # past BISECT_AFTER iterations): the root 0 within 1e-12 (measured 0.0, 23 calls)
    from rotorbody.errors import ConvergenceError
    from rotorbody.numerics.switching import bracketed_roots

    for k in (40.0, 200.0):
        root = bracketed_roots(
            lambda i, t, k=k: np.exp(k * t) - 1.0, np.array([-1.0]), np.array([1.0])
        )
        assert abs(root[0]) < 1e-12, k
    with pytest.raises(ConvergenceError, match="did not converge in 10 iterations"):
        bracketed_roots(
            lambda i, t: np.exp(200 * t) - 1, np.array([-1.0]), np.array([1.0]), 1e-14, 10
        )
    with pytest.raises(ValueError, match="not finite"), np.errstate(over="ignore"):
        bracketed_roots(lambda i, t: np.exp(1000 * t) - 1, np.array([-1.0]), np.array([1.0]))
