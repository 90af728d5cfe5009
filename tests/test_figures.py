"""The report's Hammond section: its key numbers are the physics the tests elsewhere check.

hammond1974: Hammond, JAHS 19(4), 1974 (see tests/test_ground_resonance.py): stable with all
four lag dampers, an instability band with one inoperative, found by Floquet analysis.
"""

import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

from rotorbody.model.params import RotorBodyParameters  # noqa: E402
from rotorbody.report.figures import hammond1974  # noqa: E402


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
    # the band edges by root finding lie between the grid's last stable and first unstable
    # points, and do not depend on the bracketing grid
    low, high = hammond1974.instability_band()
    assert speeds[speeds < band.min()].max() < low < band.min()
    assert band.max() < high < speeds[speeds > band.max()].min()
    finer = hammond1974.instability_band(np.arange(5.0, 40.01, 1.25))
    np.testing.assert_allclose(finer, [low, high], atol=1e-5)
    inoperative = hammond1974.hammond1974().with_overrides(["blade[1].lag_damper=0"])
    for edge in (low, high):  # the margin changes sign across each edge
        before = hammond1974.coupled_margin(inoperative, edge - 1e-3)
        after = hammond1974.coupled_margin(inoperative, edge + 1e-3)
        assert before * after < 0.0
    # docs/stability.md states these edges to 0.01 rad/s
    text = (Path(__file__).resolve().parents[1] / "docs" / "stability.md").read_text()
    stated = re.search(r"appears from\s+([\d.]+) to ([\d.]+) rad/s", text)
    assert stated and (float(stated[1]), float(stated[2])) == (round(low, 2), round(high, 2))
    fig = hammond1974.plot(ds)
    assert len(fig.axes) == 2
    (claim,) = hammond1974.claims(ds)
    assert claim.verdict == "reproduced"


def test_fig14_gaps_read_only_the_drawn_points():
    """Fig. 14's claims read the lag regressive curves where both are drawn: a point where
    either curve is broken (NaN: its root is an inflow or body root, or an overdamped pair's,
    rotorbody/report/figures/_sweep.py) or not computed by its sweep is left out."""
    import xarray as xr

    from rotorbody.report.figures.fig14 import _gaps

    w = np.array([0.2, 1.0, 1.2, 1.4])
    real = np.zeros((1, 2, 4))
    real[0, 0] = [0.01, 0.02, 0.50, 0.90]  # interconnected; the equivalent stays 0
    real[0, 1, 2] = np.nan  # the equivalent curve broken at omega_h 1.2
    real[0, 0, 3] = np.nan  # the interconnected one at 1.4 (or not computed there)
    dims = ("advance_ratio", "system", "stiffness_flight")
    ds = xr.Dataset(
        {"flight_real": (dims, real)},
        coords={
            "advance_ratio": [0.2],
            "system": ["interconnected", "equivalent"],
            "stiffness_flight": w,
            "condition": [],
        },
    )
    assert _gaps(ds)["mu 0.2"] == (0.01, 0.02)  # not 0.5 (broken) nor 0.9 (not drawn)
