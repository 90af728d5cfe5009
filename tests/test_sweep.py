"""The report's tracked sweeps (rotorbody/report/figures/_sweep.py): resolution of lone
points, values that cannot be computed, common values; the tracker's half steps computed in
rounds as the serial tracker asks for them; sweeps computed together as alone.

References: in vacuo ground resonance of the paper's Table 1 rotor (the lag regressive mode
unstable for omega_h below its threshold, tests/test_tracking.py); the sweep's own contract.
"""

import dataclasses

import numpy as np
import pytest

from rotorbody.analysis import in_vacuo_modes
from rotorbody.errors import ConvergenceError
from rotorbody.model.params import RotorBodyParameters
from rotorbody.report.figures._parallel import run_rounds
from rotorbody.report.figures._sweep import Sweep, align, together
from rotorbody.stability.tracking import spikes, track

BASE = RotorBodyParameters(lock_number=0.0)


def _modes(w, start=()):  # start: the neighbours' modes (unused in vacuo)
    return in_vacuo_modes(BASE.replace(interblade_stiffness=float(w)), "ground")


def _failing(w, start=()):
    if 0.55 < w < 0.65:
        raise ConvergenceError("no trim here", "change nothing")
    return _modes(w)


def _one_short(w, start=()):
    modes = _modes(w)
    if abs(w - 0.6) < 1e-9:  # an analysis that lost one exponent at this value
        return dataclasses.replace(modes, modes=modes.modes[:-1])
    return modes


@pytest.fixture(autouse=True)
def _in_process(monkeypatch):
    monkeypatch.setenv("ROTORBODY_WORKERS", "1")


def test_a_sweep_is_resolved_and_keeps_its_first_values():
    sweep = Sweep(_modes, np.linspace(0.0, 1.2, 7), "test", labels=("lag regressive",))
    x = sweep.values
    assert set(np.round(np.linspace(0.0, 1.2, 7), 12)) <= set(np.round(x, 12))
    assert np.all(np.diff(x) > 0)
    for curve in (sweep.real("lag regressive"), sweep.frequency("lag regressive")):
        assert spikes(x, curve).size == 0


def test_values_that_fail_are_left_out_and_said():
    sweep = Sweep(_failing, np.linspace(0.0, 1.2, 7), "test", labels=("lag regressive",))
    assert 0.6 not in sweep.values and "no trim here" in sweep.failures[0.6]
    other = Sweep(_modes, np.linspace(0.0, 1.2, 7), "test", labels=("lag regressive",))
    common = align([sweep, other])
    assert 0.6 not in common and np.array_equal(sweep.values, other.values)


def test_a_value_with_another_count_of_exponents_is_left_out():
    sweep = Sweep(_one_short, np.linspace(0.0, 1.2, 7), "test", labels=("lag regressive",))
    assert 0.6 not in sweep.values and "exponents" in sweep.failures[0.6]


def _many(values):
    """A batched analysis: the same modes for many values, a failure as its exception."""
    out = []
    for w in values:
        try:
            out.append(_failing(w))
        except ConvergenceError as error:
            out.append(error)
    return out


def test_a_batched_sweep_equals_the_point_by_point_one():
    grid = np.linspace(0.2, 1.4, 13)
    alone = Sweep(_failing, grid, "alone", labels=("lag regressive",))
    batched = Sweep(_failing, grid, "batched", labels=("lag regressive",), many=_many)
    np.testing.assert_array_equal(batched.values, alone.values)
    np.testing.assert_array_equal(batched.real("lag regressive"), alone.real("lag regressive"))
    assert batched.failures == alone.failures and batched.failures


def test_the_half_steps_are_those_the_serial_tracker_asks_for():
    # the tracker run with the modes at any value at hand (serially) against the sweep's
    # rounds: the same half steps join, the same curves
    grid = np.linspace(0.0, 1.2, 7)
    sweep = Sweep(_modes, grid, "test", labels=("lag regressive",), later=True)
    run_rounds([sweep._adding(grid)])
    asked = []

    def direct(w):
        asked.append(float(w))
        return _modes(w)

    sets = [_modes(w) for w in grid]
    k = int(np.argmin(np.abs(grid - 1.0)))  # the sweep's anchor
    for part, x in ((sets[k:], grid[k:]), (sets[k::-1], grid[k::-1])):
        track(part, x, modes_at=direct, finest=sweep._finest)
    assert asked, "this grid must make the tracker halve a step"
    assert set(sweep.values) == set(grid) | set(asked)
    values = np.array(sorted(set(grid) | set(asked)))
    every = [_modes(w) for w in values]
    k = int(np.argmin(np.abs(values - 1.0)))
    up = track(every[k:], values[k:])
    np.testing.assert_array_equal(sweep.real("lag regressive")[k:], up.real("lag regressive"))


def test_sweeps_computed_together_equal_sweeps_computed_alone():
    grid = np.linspace(0.2, 1.4, 13)
    alone = [
        Sweep(_failing, grid, "alone", labels=("lag regressive",), many=_many),
        Sweep(_modes, grid[::2], "alone", labels=("lag regressive",)),
    ]
    pending = [
        Sweep(_failing, grid, "together", labels=("lag regressive",), many=_many, later=True),
        Sweep(_modes, grid[::2], "together", labels=("lag regressive",), later=True),
    ]
    together(pending)
    for a, b in zip(alone, pending, strict=True):
        np.testing.assert_array_equal(b.values, a.values)
        np.testing.assert_array_equal(b.real("lag regressive"), a.real("lag regressive"))
        assert b.failures == a.failures
    assert pending[0].failures  # the failing sweep's values are left out alike


CALLS: list = []


def _counted(w, start=()):
    CALLS.append(float(w))
    return _modes(w)


def test_a_tracked_sweep_resumes_from_its_kept_points(tmp_path):
    # issue 19: the report's sweeps (Figs. 10-14) keep every finished task, half steps too,
    # so a killed report resumes without computing them again
    from rotorbody.report.figures._parallel import tasks_kept_in

    grid = np.linspace(0.0, 1.2, 7)  # the tracker halves a step here (the test above)
    CALLS.clear()
    with tasks_kept_in(tmp_path) as kept:
        first = Sweep(_counted, grid, "first", labels=("lag regressive",), later=True)
        together([first])
    computed = len(CALLS)
    assert kept.found == 0 and computed > len(grid)
    CALLS.clear()
    with tasks_kept_in(tmp_path) as kept:
        again = Sweep(_counted, grid, "again", labels=("lag regressive",), later=True)
        together([again])
    assert CALLS == [] and kept.found > 0  # every task taken from disk, none computed
    np.testing.assert_array_equal(again.values, first.values)
    np.testing.assert_array_equal(again.real("lag regressive"), first.real("lag regressive"))
