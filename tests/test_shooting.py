"""Multiple shooting of the periodic trim (rotorbody.trim.shooting) against single shooting.

Both solve the same discrete equations (the RK4 orbit over the marched segment and the mean
loads), so their trims agree to the Newton tolerance; the coloured Jacobian equals the dense
forward-difference one. Near the solution the Newton iteration holds its Jacobian (chord
steps): the same trim as Newton's own to round-off, with fewer Jacobians.
"""

from __future__ import annotations

import numpy as np
import pytest

from rotorbody.model.params import RotorBodyParameters
from rotorbody.trim import newton, propulsive
from rotorbody.trim.propulsive import propulsive_trim, trim_problem
from rotorbody.trim.shooting import node_residual
from rotorbody.trim.state import TrimError


def _angles(trim) -> np.ndarray:
    return np.array([*trim.controls.to_dict().values(), *trim.attitude])


@pytest.mark.parametrize(
    "n_blades, advance_ratio, condition",
    [(3, 0.2, "air"), (4, 0.3, "air"), (5, 0.1, "air"), (3, 0.3, "clamped")],
)
def test_multiple_shooting_gives_the_single_shooting_trim(n_blades, advance_ratio, condition):
    # measured: 3e-14 (Nb 3, mu 0.2) to 3e-12 rad (clamped, mu 0.3) apart
    p = RotorBodyParameters(n_blades=n_blades, advance_ratio=advance_ratio)
    multiple = propulsive_trim(p, condition)
    single = propulsive_trim(p, condition, shooting="single")
    np.testing.assert_allclose(_angles(multiple), _angles(single), rtol=0, atol=1e-10)
    np.testing.assert_allclose(multiple.q, single.q, rtol=0, atol=1e-10)
    np.testing.assert_allclose(multiple.qd, single.qd, rtol=0, atol=1e-10)
    np.testing.assert_allclose(multiple.force, single.force, rtol=0, atol=1e-12)


_CHORD_RULE = newton._chord_converges  # the rule itself, whatever a test patched before


def _counted_evaluations(monkeypatch) -> list[bool]:
    """Whether each multiple-shooting evaluation from here on asks for the Jacobian (a new
    list each call: the wrapper calls the original ``node_residual``, not an earlier one)."""
    asked = []

    def counted(marcher, goal, free, w, jacobian=True):
        asked.append(jacobian)
        return node_residual(marcher, goal, free, w, jacobian)

    monkeypatch.setattr(propulsive, "node_residual", counted)
    return asked


def _counted_trims(monkeypatch, params, chord_rule):
    """The trim with ``_chord_converges`` replaced by ``chord_rule`` (None: as it is) and
    whether each of its evaluations asked for the Jacobian."""
    asked = _counted_evaluations(monkeypatch)
    monkeypatch.setattr(newton, "_chord_converges", chord_rule or _CHORD_RULE)
    return propulsive_trim(params), asked


@pytest.mark.parametrize("advance_ratio", [0.2, 0.4])
def test_the_chord_steps_give_the_newton_trim_with_fewer_jacobians(monkeypatch, advance_ratio):
    # Newton's own iteration: the chord rule never fires (the algorithm before it)
    p = RotorBodyParameters(advance_ratio=advance_ratio)
    plain, plain_asked = _counted_trims(monkeypatch, p, lambda history, tol: False)
    chord, chord_asked = _counted_trims(monkeypatch, p, None)
    # forced: a chord step after every Newton step, far from the solution too, where some
    # fall short of the contraction and the Jacobian is evaluated there after all
    forced, forced_asked = _counted_trims(monkeypatch, p, lambda history, tol: True)
    assert sum(chord_asked) < sum(plain_asked)  # measured: 3 against 4 (mu 0.2), 5 against 6
    # a chord step falls short where an evaluation without the Jacobian is followed by one
    # with it (the same iterate again)
    assert any(a < b for a, b in zip(forced_asked[:-1], forced_asked[1:], strict=True))
    for trim in (chord, forced):
        assert trim.history[-1] < 1e-14  # the chord's margin below tol
        # measured: 5e-15 (mu 0.4) to 7e-14 (mu 0.2) apart
        np.testing.assert_allclose(_angles(trim), _angles(plain), rtol=0, atol=3e-13)
        np.testing.assert_allclose(trim.q, plain.q, rtol=0, atol=3e-13)


def test_max_iterations_counts_the_newton_iterations_not_the_chord_steps(monkeypatch):
    # the figures' sweeps trim with max_iterations=6 from a neighbour; chord steps counted as
    # iterations ended converging trims there (at 1.7e-13, short of the chord's margin)
    p = RotorBodyParameters(advance_ratio=0.2)
    default, asked = _counted_trims(monkeypatch, p, None)
    assert sum(asked) == 3  # measured: three Jacobians, then chord steps
    budget = propulsive_trim(p, max_iterations=sum(asked))
    np.testing.assert_array_equal(budget.q, default.q)  # the same iterations
    # a chord step that falls short after the last iteration allowed ends the trim: one
    # line, not a Jacobian more (forced chord steps: the second falls short)
    asked = _counted_evaluations(monkeypatch)
    monkeypatch.setattr(newton, "_chord_converges", lambda history, tol: True)
    with pytest.raises(TrimError, match="did not converge in 1 iterations"):
        propulsive_trim(p, max_iterations=1, fallback=False)
    # each start (the hover trim's, then its march's): a Jacobian, a chord step, the chord
    # step that falls short, and no Jacobian there
    assert asked[:3] == [True, False, False] and asked.count(True) <= 2, asked


def test_the_coloured_jacobian_is_the_dense_one():
    # one forward difference per unknown (the definition), at a point off the solution
    problem = trim_problem(
        RotorBodyParameters(advance_ratio=0.2), "air", None, 8, "peters-he", "eps2"
    )
    m = problem.marcher
    rng = np.random.default_rng(5)
    nodes = np.broadcast_to(problem.start, (m.segment, m.size))  # every node at hover
    w = np.concatenate([nodes.ravel(), problem.unknowns()[m.size :]])
    w = w + 1e-3 * rng.standard_normal(w.size)
    g, jacobian, _, _ = node_residual(m, problem.goal, True, w)
    delta, dense = 1e-7, np.empty_like(jacobian)
    for j in range(w.size):
        shifted = w.copy()
        shifted[j] += delta
        dense[:, j] = (node_residual(m, problem.goal, True, shifted, jacobian=False)[0] - g) / delta
    np.testing.assert_allclose(jacobian, dense, rtol=0, atol=1e-6 * np.abs(dense).max())


def test_an_unknown_shooting_is_refused():
    with pytest.raises(ValueError, match=r"shooting='double' is invalid: valid are"):
        propulsive_trim(RotorBodyParameters(advance_ratio=0.2), shooting="double")


def test_continuation_from_a_neighbours_trim_gives_the_same_trim_in_fewer_iterations():
    # along an omega_h sweep at mu = 0.2 (measured: 3 Newton iterations instead of 5, the
    # trims within 1.8e-11 rad at tol 1e-10); tol 1e-12 here so that two converged trims of
    # the same equations are within 1e-10 whatever their starts
    sweep = [RotorBodyParameters(advance_ratio=0.2, interblade_stiffness=w) for w in (0.6, 0.65)]
    first = propulsive_trim(sweep[0], tol=1e-12)
    cold = propulsive_trim(sweep[1], tol=1e-12)
    for shooting in ("multiple", "single"):
        warm = propulsive_trim(sweep[1], tol=1e-12, start=first, shooting=shooting)
        np.testing.assert_allclose(_angles(warm), _angles(cold), rtol=0, atol=1e-10)
        np.testing.assert_allclose(warm.q, cold.q, rtol=0, atol=1e-10)
        assert len(warm.history) < len(cold.history), (warm.history, cold.history)


def test_a_start_that_does_not_fit_is_refused():
    other = propulsive_trim(RotorBodyParameters(advance_ratio=0.2), steps=48)
    with pytest.raises(ValueError, match=r"start= is a trim with 48 steps per rev .* valid is"):
        propulsive_trim(RotorBodyParameters(advance_ratio=0.25), start=other)


def test_hover_continuation_over_a_grid():
    # the hover trim does not depend on the body roll frequency: from the neighbour's trim it
    # takes one evaluation (4 from blade-element theory); a lag frequency change moves it, and
    # it takes fewer evaluations; the modes are those computed cold
    from rotorbody.analysis import modes

    base = RotorBodyParameters()
    first = modes(base, "ground")
    assert first.trim is not None and len(first.trim.history) == 4
    for change, evaluations in (({"roll_frequency": 0.5}, 1), ({"lag_frequency": 0.4}, 3)):
        point = base.replace(**change)
        warm, cold = modes(point, "ground", start=first), modes(point, "ground")
        assert len(warm.trim.history) == evaluations < len(cold.trim.history)
        np.testing.assert_allclose(warm.trim.q, cold.trim.q, rtol=0, atol=1e-12)
        for a, b in zip(warm.modes, cold.modes, strict=True):
            assert a.label == b.label
            assert abs(a.eigenvalue - b.eigenvalue) < 1e-10


def test_a_forward_flight_trim_does_not_start_a_hover_trim():
    from rotorbody.aero.aeroelastic_system import AeroelasticSystem
    from rotorbody.trim.hover import hover_trim

    flight = propulsive_trim(RotorBodyParameters(advance_ratio=0.2))
    with pytest.raises(ValueError, match=r"start= is a periodic trim .* valid is a hover trim"):
        hover_trim(AeroelasticSystem(RotorBodyParameters(), "ground"), start=flight)


def test_far_from_hover_the_nodes_start_from_one_march():
    # at mu = 0.6 multiple shooting from every node at the hover state leaves the range (its
    # first step asks for a collective of -2.9 rad); from the nodes of one march from the
    # hover start (single shooting's first iterate) it reaches single shooting's trim
    p = RotorBodyParameters(advance_ratio=0.6)
    multiple, single = propulsive_trim(p), propulsive_trim(p, shooting="single")
    np.testing.assert_allclose(_angles(multiple), _angles(single), rtol=0, atol=1e-9)
