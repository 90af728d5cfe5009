"""The graded claims of Figs. 2-4 (loads) and Figs. 8-9 (stability maps).

References: the paper's sentences each row checks (the paper, "Flap Response", "Lag Response",
"Stability Boundaries for Parameters omega_xi0 and omega_h"); the verdict rules of
:mod:`rotorbody.report.claims`; the thresholds of the figure modules (each module constant
says where it comes from). Values marked "measured" are this software's own quick-run numbers
(``compute(RotorBodyParameters(), quick=True)``), pinned with a tolerance near their agreement
between runs; the paper gives none of these numbers.

Each re-graded or new row is checked twice: its verdict on the quick run, and on a copy of the
dataset moved to the other side of its threshold, where the verdict must change (the rule can
fail). Where the quick run lacks what a part needs, the row is "not checked".
"""

import re

import numpy as np
import pytest
import xarray as xr

from rotorbody.model.params import RotorBodyParameters
from rotorbody.report.claims import grade
from rotorbody.report.figures import fig2_4, fig8_9

FLAP = "In forward flight the flap response follows the baseline's trend"
LOW_LAG = "In forward flight, for low omega_h, the lag root moments are very close"
HARMONICS = "With a further increase of omega_h the dynamic amplitudes"
BEYOND = "Beyond a certain value of omega_h (which depends on omega_r)"
DEPENDENCE = "The omega_h beyond which the lag regressive mode is stable depends on omega_r"
BLADES = "For Nb = 3, 4, 5 (omega_r = 0.75, omega_p = 0.45)"


@pytest.fixture(scope="module")
def loads() -> xr.Dataset:
    return fig2_4.compute(RotorBodyParameters(), quick=True)


@pytest.fixture(scope="module")
def maps() -> xr.Dataset:
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("ROTORBODY_WORKERS", "1")  # in this process: no cluster for 50 rows
        return fig8_9.compute(RotorBodyParameters(), quick=True)


def _row(module, ds: xr.Dataset, start: str):
    """The claim row of ``module`` on ``ds`` whose text starts with ``start`` (exactly one)."""
    found = [c for c in module.claims(ds) if c.claim.startswith(start)]
    assert len(found) == 1, (start, [c.claim for c in module.claims(ds)])
    return found[0]


def _holds(claim) -> list:
    """Each part's ``holds``, in order."""
    return [p.holds for p in claim.parts]


def test_every_row_is_graded_from_its_parts(loads, maps):
    for module, ds in ((fig2_4, loads), (fig8_9, maps)):
        rows = module.claims(ds)
        assert len({(c.figure, c.claim) for c in rows}) == len(rows)  # the pinned test's key
        for claim in rows:
            assert claim.parts and claim.verdict == grade(claim.parts), claim.claim
            assert all(p.statement and p.test for p in claim.parts), claim.claim
            if claim.verdict != "reproduced":
                assert claim.explanation, claim.claim


# --- Fig. 2: the forward-flight flap row, re-graded ------------------------------------------


def test_forward_flap_row_is_partly_its_magnitude_part_failing(loads):
    # measured (quick, mu 0.2): correlation with the baseline's curve 0.9998; mean |M_beta|
    # over the baseline's 0.9999, 0.9992, 1.0040, 1.0008 at omega_h 0.4, 0.8, 1.2, 2: the
    # moment rises at 1.2 and 2, so "decreased magnitude" does not hold
    row = _row(fig2_4, loads, FLAP)
    assert row.figure == "Fig. 2, Conclusions"
    assert row.verdict == "partly" and _holds(row) == [True, False]
    assert "mu 0.2: 0.9999/0.9992/1.0040/1.0008" in row.value
    assert "third order" in row.explanation and "eps^2" in row.explanation


def test_forward_flap_row_follows_the_data_across_its_thresholds(loads):
    flap = loads.flap_root_moment
    decreased = loads.copy(deep=True)
    stiffened = flap.interblade_stiffness > 0
    # 0.1 % below the baseline at every omega_h > 0: the magnitude part holds
    baseline = flap.sel(interblade_stiffness=0.0)
    decreased["flap_root_moment"] = xr.where(stiffened, 0.999 * baseline, flap).transpose(
        *flap.dims
    )
    row = _row(fig2_4, decreased, FLAP)
    assert row.verdict == "reproduced" and _holds(row) == [True, True]
    # the same curves a quarter revolution later: no longer the baseline's trend
    shifted = decreased.copy(deep=True)
    moved = shifted.flap_root_moment.values
    moved[:, 1:] = np.roll(moved[:, 1:], moved.shape[-1] // 4, axis=-1)
    shifted["flap_root_moment"] = (flap.dims, moved)
    assert _row(fig2_4, shifted, FLAP).verdict == "partly"  # trend lost, magnitude kept
    shifted_up = loads.copy(deep=True)
    up = shifted_up.flap_root_moment.values
    up[:, 1:] = np.roll(up[:, 1:], up.shape[-1] // 4, axis=-1)
    shifted_up["flap_root_moment"] = (flap.dims, up)
    assert _row(fig2_4, shifted_up, FLAP).verdict == "not reproduced"


# --- Figs. 3b-e: the two new lag rows --------------------------------------------------------


def test_low_stiffness_lag_row_is_reproduced(loads):
    # measured (quick, mu 0.2): omega_h 0.4 differs from the baseline by 2.2 % of its largest
    # |M_xi| (threshold 5 %, fig2_4.CLOSE_TO_BASELINE); omega_h 0.8, which the paper calls a
    # significant increase, by 16.8 %
    row = _row(fig2_4, loads, LOW_LAG)
    assert row.figure == "Figs. 3b-e" and row.verdict == "reproduced"
    assert fig2_4._lag_difference(loads, 0.2, 0.4) == pytest.approx(0.022, abs=0.002)
    assert fig2_4._lag_difference(loads, 0.2, 0.8) > fig2_4.CLOSE_TO_BASELINE


def test_low_stiffness_lag_row_fails_past_its_threshold_and_needs_omega_h_04(loads):
    lag = loads.lag_root_moment
    baseline = lag.sel(advance_ratio=0.2, interblade_stiffness=0.0)
    scale = float(np.abs(baseline).max())
    for factor, verdict in ((0.9, "reproduced"), (1.1, "not reproduced")):
        moved = loads.copy(deep=True)
        step = factor * fig2_4.CLOSE_TO_BASELINE * scale
        moved.lag_root_moment.loc[{"advance_ratio": 0.2, "interblade_stiffness": 0.4}] = (
            baseline.values + step
        )
        assert _row(fig2_4, moved, LOW_LAG).verdict == verdict, factor
    without = loads.sel(interblade_stiffness=[0.0, 0.8, 1.2, 2.0])
    assert _row(fig2_4, without, LOW_LAG).verdict == "not checked"


def test_higher_harmonics_row_is_partly(loads):
    # measured (quick, mu 0.2, omega_h 2): peak-to-peak 0.13 of omega_h 1.2's (decreases) but
    # 0.47 of the baseline's (outside the factor 1.5 either way: not close), its RMS above
    # 1/rev 7.1 times the baseline's (an increase)
    row = _row(fig2_4, loads, HARMONICS)
    assert row.figure == "Figs. 3b-e" and row.verdict == "partly"
    assert _holds(row) == [True, False, True]
    falls, near, harmonics, first = fig2_4._harmonic_ratios(loads, 2.0)
    assert falls[0.2] == pytest.approx(0.13, abs=0.01)
    assert near[0.2] == pytest.approx(0.47, abs=0.01)
    assert harmonics[0.2] == pytest.approx(7.1, abs=0.2)
    assert first[0.2] == pytest.approx(0.21, abs=0.01)  # the explanation's 1/rev ratio
    assert "1/rev" in row.explanation


def test_higher_harmonics_row_follows_the_data_and_needs_an_omega_h_above_12(loads):
    psi = np.radians(loads.azimuth.values)
    at = {"advance_ratio": 0.2, "interblade_stiffness": 2.0}
    baseline = loads.lag_root_moment.sel(advance_ratio=0.2, interblade_stiffness=0.0).values
    # the baseline's curve plus a 2/rev part: as large a peak-to-peak, five times the
    # harmonic content above 1/rev: every part holds
    close = loads.copy(deep=True)
    close.lag_root_moment.loc[at] = baseline + 1e-4 * np.cos(2 * psi)
    assert _row(fig2_4, close, HARMONICS).verdict == "reproduced"
    # a pure 1/rev curve of five times the baseline's peak-to-peak: above omega_h 1.2's (3.7
    # times), far from the baseline's, and nothing above 1/rev: no part holds
    grown = loads.copy(deep=True)
    grown.lag_root_moment.loc[at] = baseline.mean() + 2.5 * np.ptp(baseline) * np.cos(psi)
    assert _row(fig2_4, grown, HARMONICS).verdict == "not reproduced"
    without = loads.sel(interblade_stiffness=[0.0, 0.4, 0.8, 1.2])
    row = _row(fig2_4, without, HARMONICS)
    assert row.verdict == "not checked" and _holds(row) == [None, None, None]


# --- Figs. 8-9 -------------------------------------------------------------------------------


def test_fig8_dependence_row_is_reproduced(maps):
    # measured (quick, omega_p 0.7): the omega_h beyond which the map is stable falls from
    # 0.756 at omega_r 0.25 to 0.292 at 0.75 (bisection to 1e-3); threshold 0.05 per rev
    row = _row(fig8_9, maps, DEPENDENCE)
    assert row.figure == "Fig. 8" and row.verdict == "reproduced"
    beyond = maps.fig8_stable_beyond.sel(fig8_pitch_frequency=0.7).values
    assert beyond[0] == pytest.approx(0.756, abs=2e-3)
    assert beyond[-1] == pytest.approx(0.292, abs=2e-3)
    # each refined value lies between its column's last unstable grid point and the next
    grid = maps.fig8_least_stable_real.sel(fig8_pitch_frequency=0.7).values
    stiffness = maps.interblade_stiffness.values
    for j, value in enumerate(beyond):
        last = np.flatnonzero(grid[:, j] > 0)[-1]
        assert stiffness[last] <= value <= stiffness[last + 1]
    assert _row(fig8_9, maps, BEYOND).verdict == "reproduced"


def test_fig8_dependence_row_fails_when_the_value_hardly_moves(maps):
    for spread, verdict in ((0.04, "not reproduced"), (0.06, "reproduced")):
        moved = maps.copy(deep=True)
        roll = moved.roll_frequency.values
        moved["fig8_stable_beyond"] = (
            ("fig8_pitch_frequency", "roll_frequency"),
            (0.5 + spread * (roll - roll[0]) / (roll[-1] - roll[0]))[None, :],
        )
        assert _row(fig8_9, moved, DEPENDENCE).verdict == verdict, spread
        assert _row(fig8_9, moved, BEYOND).verdict == (
            "partly" if verdict == "not reproduced" else "reproduced"
        )


@pytest.mark.parametrize(
    "variable, statement",
    [
        ("fig8_least_stable_real", "Fig. 8: every map"),
        ("fig9_least_stable_real", "Fig. 9: every map"),
    ],
)
def test_stable_beyond_needs_the_grid_s_last_row_stable(maps, variable, statement):
    # "beyond a certain value of omega_h ... completely stable": the largest unstable omega_h
    # of every map below the grid's largest; one point of the last row unstable, or just
    # stable, on a copy of the quick maps
    stiffness = list(maps.interblade_stiffness.values)
    top = stiffness.index(max(stiffness))
    for value, holds in ((-1e-9, True), (1e-9, False)):
        moved = maps.copy(deep=True)
        last = np.minimum(moved[variable].isel(interblade_stiffness=top).values, -1e-3)
        last.flat[0] = value
        moved[variable][{"interblade_stiffness": top}] = last
        row = _row(fig8_9, moved, BEYOND)
        found = [p.holds for p in row.parts if p.statement.startswith(statement)]
        assert found == [holds], row.parts


def test_coincidence_row_needs_every_coincidence_unstable(maps):
    # "the regions of instability arise from the coupling": Re s > 0 where the regressive lag
    # frequency meets omega_p or omega_r, on a copy with one coincidence moved to +-1e-9
    for value, verdict in ((1e-9, "reproduced"), (-1e-9, "partly")):
        moved = maps.copy(deep=True)
        real = np.abs(moved.fig9_coincidence_real.values) + 1e-3
        real[0, 0] = value
        moved["fig9_coincidence_real"] = (maps.fig9_coincidence_real.dims, real)
        assert _row(fig8_9, moved, "The regions of instability arise").verdict == verdict


def _with_blades(maps: xr.Dataset, flips: dict[int, int]) -> xr.Dataset:
    """The quick Fig. 9c panel (Nb 3) with Nb 4 and 5 panels beside it: copies of its map with
    ``flips[nb]`` of its unstable points turned stable."""
    panels = xr.concat([maps.isel(fig9_panel=[0])] * 3, dim="fig9_panel", data_vars="minimal")
    panels = panels.assign_coords(
        fig9_panel=["9c", "9g Nb 4", "9g Nb 5"], fig9_n_blades=("fig9_panel", [3, 4, 5])
    )
    real = panels.fig9_least_stable_real.values.copy()
    unstable = np.argwhere(real[0] > 0)
    for k, nb in ((1, 4), (2, 5)):
        for i, j in unstable[: flips[nb]]:
            real[k, i, j] = -1e-3
    out = maps.drop_dims("fig9_panel").merge(panels[[v for v in panels.data_vars if "fig9" in v]])
    out["fig9_least_stable_real"] = (panels.fig9_least_stable_real.dims, real)
    return out


def test_fig9g_row_is_not_checked_on_the_quick_run(maps):
    row = _row(fig8_9, maps, BLADES)
    assert row.figure == "Fig. 9g" and row.verdict == "not checked"
    assert _holds(row) == [None, None]


def test_fig9g_row_needs_half_of_the_nb3_region_to_change(maps):
    # the threshold fig8_9.SIGNIFICANT_SHARE = 0.5 of Nb 3's unstable points; the full run
    # measures 35 % (Nb 4) and 32 % (Nb 5): "not reproduced" there
    count = int((maps.fig9_least_stable_real.isel(fig9_panel=0).values > 0).sum())
    assert count >= 4  # measured: 6 unstable points on the quick 5 x 9 grid
    below = count // 2 - 1  # under half of them flipped
    at = -(-count // 2)  # at least half
    assert _row(fig8_9, _with_blades(maps, {4: below, 5: below}), BLADES).verdict == (
        "not reproduced"
    )
    assert _row(fig8_9, _with_blades(maps, {4: at, 5: below}), BLADES).verdict == "partly"
    row = _row(fig8_9, _with_blades(maps, {4: at, 5: at}), BLADES)
    assert row.verdict == "reproduced" and _holds(row) == [True, True]


# --- summaries and figures -------------------------------------------------------------------


@pytest.mark.parametrize("module", [fig2_4, fig8_9])
def test_summary_is_two_to_four_plain_sentences(module, loads, maps):
    ds = loads if module is fig2_4 else maps
    text = module.summary(ds)
    sentences = re.split(r"(?<=\.)\s+(?=[A-Z])", text)
    assert 2 <= len(sentences) <= 4, sentences
    assert not re.search(r"[*#`|\[\]]|\.nc\b|/\w+/", text), text  # no Markdown, no paths
    assert "per nominal rev" in text


def test_fig2_shows_the_difference_from_the_baseline_with_the_exact_hover_decrease(loads):
    import matplotlib

    matplotlib.use("Agg")
    fig = fig2_4.plot(loads)
    hover = fig.axes[0]
    exact = loads.hover_flap_moment_exact.values
    levels = {round(float(line.get_ydata()[0]), 12) for line in hover.get_lines()}
    for value in exact - exact[0]:
        assert round(float(value), 12) in levels  # the exact equations' hover differences
    flown = fig.axes[1].get_lines()[0].get_ydata()  # mu 0.2, omega_h 0 minus itself
    assert np.allclose(flown, 0.0)
