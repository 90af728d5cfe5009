"""The report's tracked sweeps (comparisons/report/figures/_sweep.py): resolution of lone
points, values that cannot be computed, common values.

References: in vacuo ground resonance of the paper's Table 1 rotor (the lag regressive mode
unstable for omega_h below its threshold, tests/test_tracking.py); the sweep's own contract.
"""

import dataclasses

import numpy as np
import pytest

from analytic.errors import ConvergenceError
from analytic.params import RotorBodyParameters
from analytic.stability import in_vacuo_modes
from analytic.tracking import spikes
from comparisons.report.figures._sweep import Sweep, align

BASE = RotorBodyParameters(lock_number=0.0)


def _modes(w):
    return in_vacuo_modes(BASE.replace(interblade_stiffness=float(w)), "ground")


def _failing(w):
    if 0.55 < w < 0.65:
        raise ConvergenceError("no trim here", "change nothing")
    return _modes(w)


def _one_short(w):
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
