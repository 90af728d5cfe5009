"""The report's Hammond section: its key numbers are the physics the tests elsewhere check.

hammond1974: Hammond, JAHS 19(4), 1974 (see tests/test_ground_resonance.py): stable with all
four lag dampers, an instability band with one inoperative, found by Floquet analysis.
"""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

from analytic.params import RotorBodyParameters  # noqa: E402
from comparisons.report.figures import hammond1974  # noqa: E402


def test_hammond_section_data_plot_and_claim():
    ds = hammond1974.compute(RotorBodyParameters(), quick=False)
    assert np.all(hammond1974.least_stable(ds, "healthy") < 0.0)
    band = hammond1974.unstable_speeds(ds)
    speeds = ds.rotor_speed.values
    assert band.size > 0
    assert speeds[0] < band.min() and band.max() < speeds[-1]
    # one contiguous band
    steps = np.diff(np.flatnonzero(hammond1974.least_stable(ds, "inoperative") > 0.0))
    assert np.all(steps == 1)
    # docs/stability.md: about 22.5 to 31.9 rad/s on this 57-point grid
    assert 21.0 < band.min() < 24.0 and 30.5 < band.max() < 33.0
    fig = hammond1974.plot(ds)
    assert len(fig.axes) == 2
    (claim,) = hammond1974.claims(ds)
    assert claim.verdict == "reproduced"
