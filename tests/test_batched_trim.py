"""Propulsive trims of many parameter sets in one batch (rotorbody.trim.batched), and by
continuation along a sweep (rotorbody.analysis.modes_many).

Reference: the one-point trim of rotorbody.trim.propulsive.propulsive_trim at each point (itself
tested against the autopilot trim, the hover trim and the multibody model in test_trim.py and
test_multibody_flight.py). The batch, and the continued trims, must give the same trims,
point by point, to 1e-10; a point that fails must fail alone with the one-point trim's
error, the others unaffected.
"""

import numpy as np
import pytest

from rotorbody.analysis import modes
from rotorbody.model.params import RotorBodyParameters
from rotorbody.trim.batched import propulsive_trims
from rotorbody.trim.propulsive import propulsive_trim
from rotorbody.trim.state import Trim

MIXED = [  # Table 1's rotor has Nb = 3
    RotorBodyParameters(advance_ratio=0.0),  # hover, shot as a periodic trim
    RotorBodyParameters(advance_ratio=0.2),
    RotorBodyParameters(advance_ratio=0.3, lag_frequency=0.6, lock_number=6.0),
    RotorBodyParameters(advance_ratio=0.9),  # fails: lambda_T not positive
    RotorBodyParameters(advance_ratio=0.35, blade_loading=0.08, fuselage_drag=0.02),
    RotorBodyParameters(n_blades=4, advance_ratio=0.2, interblade_stiffness=0.8),
    RotorBodyParameters(
        n_blades=4, advance_ratio=0.3, interblade_stiffness=0.7, interblade_damping=0.04
    ),
    RotorBodyParameters(n_blades=5, advance_ratio=0.2),
]


def _one_point(params, condition):
    try:
        return propulsive_trim(params, condition)
    except (ValueError, RuntimeError) as error:
        return error


@pytest.mark.parametrize("condition", ["air", "clamped"])
def test_a_batch_equals_its_one_point_trims(condition):
    batched = propulsive_trims(MIXED, condition)
    assert len(batched) == len(MIXED)
    for params, got in zip(MIXED, batched, strict=True):
        expected = _one_point(params, condition)
        if isinstance(expected, Exception):
            assert type(got) is type(expected) and str(got) == str(expected), params
            continue
        assert isinstance(got, Trim), (params, got)
        assert got.params == params
        for name in ("q", "qd", "inflow_states", "force"):
            np.testing.assert_allclose(
                getattr(got, name), getattr(expected, name), rtol=0, atol=1e-10, err_msg=name
            )
        a = [*got.controls.to_dict().values(), *got.attitude]
        b = [*expected.controls.to_dict().values(), *expected.attitude]
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-10)
        assert got.settings == expected.settings


def test_the_failing_point_is_the_only_failure():
    batched = propulsive_trims(MIXED, "air")
    failures = [i for i, r in enumerate(batched) if isinstance(r, Exception)]
    assert failures == [3]
    assert "lower advance_ratio or fuselage_drag" in str(batched[3])


def test_points_that_share_a_structure_are_trimmed_together(monkeypatch):
    import rotorbody.trim.batched as batched_trim

    alone = []

    def one_point(params, *args, **kwargs):
        alone.append(MIXED.index(params))
        return propulsive_trim(params, *args, **kwargs)

    monkeypatch.setattr(batched_trim, "propulsive_trim", one_point)
    propulsive_trims(MIXED, "air")
    # Nb = 3 (five points) and Nb = 4 (two, with elements) are batches; the lambda_T failure
    # leaves its batch for the one-point trim's error, and Nb = 5 (24 steps, not a multiple
    # of 5) is alone
    assert sorted(alone) == [3, 7]


def test_modes_many_equals_modes_point_by_point():
    from rotorbody.analysis import modes, modes_many

    sets = [
        RotorBodyParameters(advance_ratio=0.2),
        RotorBodyParameters(advance_ratio=0.25, interblade_stiffness=0.0),  # continued
        RotorBodyParameters(advance_ratio=0.9),  # fails: lambda_T not positive
        RotorBodyParameters(),  # hover: modes about the hover trim
        RotorBodyParameters(lock_number=0.0),  # in vacuo
        RotorBodyParameters(n_blades=4, advance_ratio=0.2),  # not from the Nb = 3 trim
        RotorBodyParameters(n_blades=5, advance_ratio=0.2),
    ]
    for params, got in zip(sets, modes_many(sets, "air"), strict=True):
        try:
            expected = modes(params, "air")
        except ValueError as error:
            assert type(got) is type(error) and str(got) == str(error)
            continue
        assert [m.label for m in got.modes] == [m.label for m in expected.modes]
        # each carries the trim its modes are about (None in vacuo), as modes() does
        assert (got.trim is None) == (expected.trim is None) == (params.lock_number == 0.0)
        if got.trim is not None:
            np.testing.assert_allclose(got.trim.q, expected.trim.q, rtol=0, atol=1e-10)
        np.testing.assert_allclose(
            [m.eigenvalue for m in got.modes],
            [m.eigenvalue for m in expected.modes],
            rtol=0,
            atol=1e-10,
        )


def test_modes_many_continues_each_trim_from_the_last_in_fewer_iterations():
    # continuation along a sweep (rotorbody.analysis.modes_many): each trim from the last
    # one where it is a trim of the same problem, else from its own start
    from rotorbody.analysis import modes_many

    flight = RotorBodyParameters(advance_ratio=0.2)
    hover = RotorBodyParameters()
    sweep = [flight.replace(interblade_stiffness=float(w)) for w in np.linspace(0.0, 0.5, 4)]
    hovering = [hover.replace(interblade_stiffness=float(w)) for w in (0.4, 0.5)]
    fails = RotorBodyParameters(advance_ratio=0.9)
    sets = [*sweep, fails, flight.replace(n_blades=4), *hovering, hover.replace(n_blades=5)]
    cold = {sweep[0], sets[5], hovering[0], sets[-1]}  # first of their problem after another
    for params, got in zip(sets, modes_many(sets, "air"), strict=True):
        expected = _one_point(params, "air")
        if isinstance(expected, Exception):
            assert type(got) is type(expected) and str(got) == str(expected)
            continue
        alone = modes(params, "air")
        np.testing.assert_allclose(got.trim.q, alone.trim.q, rtol=0, atol=1e-10)
        a = [*got.trim.controls.to_dict().values(), *got.trim.attitude]
        b = [*alone.trim.controls.to_dict().values(), *alone.trim.attitude]
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-10)
        np.testing.assert_allclose(
            [m.eigenvalue for m in got.modes], [m.eigenvalue for m in alone.modes], atol=1e-10
        )
        continued = len(got.trim.history) < len(alone.trim.history)
        assert continued != (params in cold), params


def test_a_trim_from_a_neighbour_of_another_problem_is_refused():
    # StartError (a ValueError) names what the start must be; modes_many and the studies
    # catch it and trim the point from its own start (rotorbody.analysis.from_neighbour)
    from rotorbody.analysis import from_neighbour, trim
    from rotorbody.trim.state import StartError

    three = trim(RotorBodyParameters(advance_ratio=0.2), "air")
    four = RotorBodyParameters(n_blades=4, advance_ratio=0.2)
    with pytest.raises(StartError, match="the same blade model, Nb and inflow"):
        trim(four, "air", start=three)
    with pytest.raises(StartError, match="hover trim"):  # nor can it start the equilibrium
        trim(RotorBodyParameters(), "ground", start=three)
    with pytest.raises(ValueError, match="start= is for method 'newton'"):
        trim(four, "air", method="autopilot", start=three)
    alone = from_neighbour(lambda start: trim(four, "air", start=start), three)
    np.testing.assert_array_equal(alone.q, trim(four, "air").q)  # from its own start
