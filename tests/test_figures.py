"""Figure modules compute on import; their key numbers are the physics the tests elsewhere check.

hammond1974: Hammond, JAHS 19(4), 1974 (see tests/test_ground_resonance.py): stable with all
four lag dampers, an instability band with one inoperative, found by Floquet analysis.
"""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

from comparisons.figures import hammond1974  # noqa: E402


def test_hammond_figure_data_and_plot(tmp_path):
    data = hammond1974.DATA
    assert np.all(data.least_stable("healthy") < 0.0)
    band = data.unstable_speeds()
    assert band.size > 0
    assert data.speeds[0] < band.min() and band.max() < data.speeds[-1]
    # one contiguous band
    steps = np.diff(np.flatnonzero(data.least_stable("inoperative") > 0.0))
    assert np.all(steps == 1)
    print(f"Hammond band (one damper inoperative): {band.min():.2f} to {band.max():.2f} rad/s")
    fig = hammond1974.plot(path=str(tmp_path / "hammond.png"))
    assert len(fig.axes) == 2 and (tmp_path / "hammond.png").stat().st_size > 10_000
