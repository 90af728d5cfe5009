"""The graded claims of the ground-contact sections and the model checks, and their summaries.

Figs. 5-7 (rotorbody/report/figures/fig5_7.py) from a quick compute; Hammond (1974) and the
structural coupling from theirs (about a second each); the two cross-model sections by
construction from their measured values (their quick computes take 12-20 s each).

Reference values and their sources:

* the paper, "Ground Resonance / Rotor Speed" (Figs. 5-7 text): stable above omega_h of about
  0.38, the pitch damping rising and falling near omega_h = 1.8, the lag progressive dip traced
  to the flap progressive mode, the 4 % interblade damper (Fig. 7c);
* this model's thresholds, bisected to 1e-4 in omega_h on the least stable of the lag
  regressive and body modes: 0.2766 without the damper, 0.3108 with it (the quick and the full
  report agree: the bisection does not depend on the grid);
* the cross-model values: the quick report (band edges 0.189103 / 0.189105 in vacuo and
  0.250724 / 0.250725 with thrust) and docs/blade-models.md ("The elastic blade in Exudyn":
  ground resonance +0.04378 / +0.04379, the Ritz excess 2.6e-3 ... 3.7e-5 over the chain's
  0.769732, ANCF errors 2.0e-3 / 3.2e-3 with 4 elements, mode differences 4.0e-5 and 4.7e-4).

Part (b) of each new or re-graded row: a copy of the dataset moved across the row's stated
tolerance changes its verdict.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
import xarray as xr

from rotorbody.model.params import RotorBodyParameters
from rotorbody.report.figures import (
    cross_elastic,
    cross_models,
    fig5_7,
    hammond1974,
    structural_coupling,
)

DAMPER = "With zeta_IB = 4 % the lag regressive mode becomes stable at a lower omega_h"
BEYOND = "With zeta_IB = 4 % the damping of the system is increased in the region of omega_h > 0.38"
PITCH = (
    "The pitch mode once again shows an increase and decrease in damping in the region of "
    "omega_h = 1.8 because of its increased coupling with the lag regressive mode"
)
PROGRESSIVE = (
    "The dip in the lag progressive mode damping can be traced to the coupling of the lag "
    "progressive mode with the flap progressive mode"
)
EXTREME = (
    "At omega_h = 0 (100 %) the body pitch mode is extremely stable, in contrast to the lag "
    "regressive mode"
)


@pytest.fixture(scope="module")
def ground() -> xr.Dataset:
    return fig5_7.compute(RotorBodyParameters(), quick=True)


@pytest.fixture(scope="module")
def hammond() -> xr.Dataset:
    return hammond1974.compute(RotorBodyParameters(), quick=True)


@pytest.fixture(scope="module")
def coupling() -> xr.Dataset:
    return structural_coupling.compute(RotorBodyParameters(), quick=True)


def _row(module, ds: xr.Dataset, figure: str, claim: str):
    rows = [c for c in module.claims(ds) if (c.figure, c.claim) == (figure, claim)]
    assert len(rows) == 1, [(c.figure, c.claim) for c in module.claims(ds)]
    return rows[0]


def _parts(row) -> dict:
    return {p.statement: p.holds for p in row.parts}


# (a) the re-graded and the new rows, with the verdicts of the quick run


def test_thresholds_are_the_bisections(ground):
    # the brief's 0.2766 (least stable of lag regressive and body modes); 0.3108 with 4 %
    assert ground.attrs["threshold"] == pytest.approx(0.2766, abs=1e-4)
    assert ground.attrs["threshold_damped"] == pytest.approx(0.3108, abs=1e-4)


def test_damper_row_is_regraded_part_by_part(ground):
    row = _row(fig5_7, ground, "Fig. 7c", DAMPER)
    # the damper raises the threshold (0.3108 against 0.2766) and moves no feature left
    assert row.verdict == "not reproduced"
    assert _parts(row) == {
        "the damping trend shifts bodily upward": False,
        "and toward the left": False,
        "stable at a lower omega_h": False,
    }
    assert "0.3108" in row.parts[2].test and "0.2766" in row.parts[2].test
    assert "mostly body pitch" in row.explanation


def test_new_rows_and_their_verdicts(ground):
    beyond = _row(fig5_7, ground, "Fig. 7c", BEYOND)
    assert beyond.verdict == "reproduced"
    assert "-0.0050" in beyond.value  # the smallest gain of damping (quick run: -0.0050)
    pitch = _row(fig5_7, ground, "Fig. 7b", PITCH)
    assert pitch.verdict == "reproduced"
    assert "1.95" in pitch.value  # the pitch damping's peak: omega_h 1.95 (paper: about 1.8)
    progressive = _row(fig5_7, ground, "Fig. 6", PROGRESSIVE)
    assert progressive.verdict == "reproduced"
    assert all(p.holds for p in progressive.parts)


def test_every_row_is_graded_and_says_its_tolerance(ground, hammond, coupling):
    for module, ds in (
        (fig5_7, ground),
        (hammond1974, hammond),
        (structural_coupling, coupling),
        (cross_models, _cross_models()),
        (cross_elastic, _cross_elastic()),
    ):
        for row in module.claims(ds):
            assert row.parts and all(p.test for p in row.parts), row.claim
            assert "issue" not in row.claim + row.explanation + row.quantity
            if row.verdict != "reproduced":
                assert row.explanation, row.claim


def test_broken_points_are_not_read(ground):
    # a broken body pitch curve at omega_h = 0: the row cannot be checked, not mis-graded
    ds = ground.copy(deep=True)
    ds["real_part"].loc[dict(rotor_speed=1.0, interblade_stiffness=0.0, mode="body pitch")] = np.nan
    row = _row(fig5_7, ds, "Fig. 7b", EXTREME)
    assert row.verdict == "not checked"
    assert "broken" in row.explanation


# (b) across each row's tolerance the verdict changes


def _shifted_damper(ds: xr.Dataset, left: float, lower: float) -> xr.Dataset:
    """Smooth stand-ins for Fig. 7c: an undamped curve unstable at omega_h = 0 (+0.05 per rev)
    with a least-damped peak at omega_h 1.15 (the flap regressive dip), the damped one the same
    moved ``left`` in omega_h and 0.01 per rev down; the damped threshold ``lower`` below."""
    out = ds.copy(deep=True)
    w = out.interblade_stiffness.values

    def curve(x):
        return 0.06 * np.exp(-((x / 0.2) ** 2)) - 0.01 + 0.006 * np.exp(-(((x - 1.15) / 0.3) ** 2))

    out["lag_regressive_real_undamped"].values[:] = curve(w)
    out["lag_regressive_real_damped"].values[:] = curve(w + left) - 0.01
    out.attrs["threshold_damped"] = out.attrs["threshold"] - lower
    return out


def test_damper_row_across_its_tolerances(ground):
    # all three parts hold: moved 0.05 left (> SHIFT 0.025), threshold 0.05 lower
    row = _row(fig5_7, _shifted_damper(ground, 0.05, 0.05), "Fig. 7c", DAMPER)
    assert row.verdict == "reproduced", row.explanation
    # moved 0.01 (< SHIFT): "toward the left" fails alone
    row = _row(fig5_7, _shifted_damper(ground, 0.01, 0.05), "Fig. 7c", DAMPER)
    assert row.verdict == "partly" and _parts(row)["and toward the left"] is False
    # the threshold lower by half the bisection tolerance: "stable at a lower omega_h" fails
    half = 0.5 * fig5_7.BISECTION
    row = _row(fig5_7, _shifted_damper(ground, 0.05, half), "Fig. 7c", DAMPER)
    assert row.verdict == "partly" and _parts(row)["stable at a lower omega_h"] is False
    # one point above the undamped curve by twice the tolerance: "bodily upward" fails
    ds = _shifted_damper(ground, 0.05, 0.05)
    w, _, undamped, _, tol = fig5_7._damper_curves(ds)
    k = int(np.argmin(np.abs(w - 0.4)))
    ds["lag_regressive_real_damped"].values[k] = undamped[k] + 2.0 * tol
    row = _row(fig5_7, ds, "Fig. 7c", DAMPER)
    assert _parts(row)["the damping trend shifts bodily upward"] is False


@pytest.mark.parametrize(("times", "verdict"), [(2.0, "reproduced"), (0.5, "not reproduced")])
def test_beyond_row_across_its_tolerance(ground, times, verdict):
    # damped = undamped - times * tol over omega_h > 0.38 (tol: 1 % of the undamped range)
    ds = ground.copy(deep=True)
    w, _, undamped, _, tol = fig5_7._damper_curves(ds)
    beyond = w > 0.38
    ds["lag_regressive_real_damped"].values[beyond] = undamped[beyond] - times * tol
    assert _row(fig5_7, ds, "Fig. 7c", BEYOND).verdict == verdict


@pytest.mark.parametrize(("shift", "verdict"), [(0.0, "reproduced"), (0.1, "partly")])
def test_pitch_row_across_its_region(ground, shift, verdict):
    # every feature moved by shift: the peak at 1.95 + shift against the region 1.8 +- 0.2
    ds = ground.assign_coords(interblade_stiffness=ground.interblade_stiffness + shift)
    row = _row(fig5_7, ds, "Fig. 7b", PITCH)
    assert row.verdict == verdict
    assert _parts(row)["in the region of omega_h = 1.8"] is (shift == 0.0)


@pytest.mark.parametrize(("scale", "holds"), [(0.2, True), (0.05, False)])
def test_pitch_row_across_its_depth(ground, scale, holds):
    # the pitch curve's deviations from its median scaled: the peak's fall 0.0063 per rev
    # against a tenth of |Re s| at it (VISIBLE)
    ds = ground.copy(deep=True)
    pick = dict(rotor_speed=1.0, mode="body pitch")
    curve = ds["real_part"].loc[pick].values
    median = np.nanmedian(curve)
    ds["real_part"].loc[pick] = median + scale * (curve - median)
    row = _row(fig5_7, ds, "Fig. 7b", PITCH)
    assert _parts(row)["an increase in damping"] is holds
    assert row.verdict == ("reproduced" if holds else "partly")


@pytest.mark.parametrize(("offset", "verdict"), [(0.1, "reproduced"), (0.4, "partly")])
def test_progressive_row_across_its_extent(ground, offset, verdict):
    # the flap progressive frequency at 100 % raised: the crossing with the lag progressive
    # moves from omega_h 0.90 to about 1.0 (inside the dip, 0.38-1.16) or 1.4 (outside)
    ds = ground.copy(deep=True)
    ds["frequency"].loc[dict(rotor_speed=1.0, mode="flap progressive")] += offset
    row = _row(fig5_7, ds, "Fig. 6", PROGRESSIVE)
    assert row.verdict == verdict


# the model-check sections by construction


def _cross_models(worst: float = 0.026) -> xr.Dataset:
    """The cross-model dataset's attributes as the quick report measured them; one load case
    at ``worst`` of its tolerance (measured 0.026)."""
    cases = [
        {
            "quantity": q,
            "label": "mu 0.2, omega_h 0.8",
            "difference": worst * 1e-4,
            "tolerance": 1e-4,
            "ok": worst <= 1.0,
        }
        for q in ("flap_root_moment", "lag_root_moment", "interblade_force")
    ]
    cases += [
        {
            "quantity": q,
            "label": "lag regressive",
            "difference": 1e-9,
            "tolerance": 1e-4,
            "ok": True,
        }
        for q in ("frequency", "real")
    ]
    thresholds = {"vacuo": [0.189103, 0.189105], "thrust": [0.250724, 0.250725]}
    return xr.Dataset(attrs={"thresholds": json.dumps(thresholds), "cases": json.dumps(cases)})


def test_cross_models_rows():
    rows = cross_models.claims(_cross_models())
    assert [r.verdict for r in rows] == ["reproduced", "reproduced"]
    assert "within the stated tolerances" in rows[1].claim
    rows = cross_models.claims(_cross_models(worst=1.5))  # a load case outside its tolerance
    assert rows[1].verdict == "partly"
    assert [p.holds for p in rows[1].parts] == [False, True, True]


def _cross_elastic(ancf_lag: float = 3.2e-3, growth: float = 1e-5) -> xr.Dataset:
    """A cross-elastic dataset with docs/blade-models.md's measured values."""
    labels = ["lag regressive", "body pitch", "lag regressive", "lag progressive"]
    case = [2, 2, 1, 1]  # hover without elements; in vacuo with omega_h 0.8
    analytic = np.array([0.04378 + 0.68j, -0.01 + 0.67j, -0.002 + 0.5j, -0.001 + 1.6j])
    error = np.array([growth, 4.0e-5, 4.7e-4, 1.0e-5])
    chain = analytic + error
    excess = np.array([2.6e-3, 4.4e-4, 4.4e-4, 2.1e-4, 9.6e-5, 3.7e-5])
    return xr.Dataset(
        {
            "analytic_real": (("mode",), analytic.real),
            "analytic_imag": (("mode",), analytic.imag),
            "chain_real": (("mode",), chain.real),
            "chain_imag": (("mode",), analytic.imag),
            "case": (("mode",), np.array(case)),
            "ritz_element_mode": (("bending_modes",), 0.769732 + excess),
            "ancf_flap": (("elements",), np.array([1.15 * (1 + 2.0e-3)])),
            "ancf_lag": (("elements",), np.array([0.7 * (1 + ancf_lag)])),
        },
        coords={"label": (("mode",), labels), "elements": [4], "bending_modes": range(1, 7)},
        attrs={
            "cases": json.dumps([c[0] for c in cross_elastic.CASES]),
            "chain_element_mode": 0.769732,
            "chain_segments": 80,
            "hingeless_targets": json.dumps([1.15, 0.7]),
        },
    )


def test_cross_elastic_rows():
    assert [r.verdict for r in cross_elastic.claims(_cross_elastic())] == ["reproduced"] * 4
    # the ANCF lag error across its 5e-3, the growth rates across their 5e-5
    ancf = cross_elastic.claims(_cross_elastic(ancf_lag=6e-3))[3]
    assert ancf.verdict == "partly"
    growth = cross_elastic.claims(_cross_elastic(growth=1e-4))[1]
    assert growth.verdict == "partly"


def test_hammond_and_structural_rows(hammond, coupling):
    assert [r.verdict for r in hammond1974.claims(hammond)] == ["reproduced"]
    assert [r.verdict for r in structural_coupling.claims(coupling)] == ["reproduced"] * 2


def _parts_of(row) -> list:
    return [p.holds for p in row.parts]


def test_cross_models_band_edges_at_their_tolerance():
    # the band edges of the two models within BAND_TOLERANCE (1e-4) of each other
    edge = cross_models.BAND_TOLERANCE
    for gap, holds in ((0.99 * edge, True), (1.01 * edge, False)):
        ds = _cross_models()
        thresholds = {"vacuo": [0.189103, 0.189103 + gap], "thrust": [0.250724, 0.250725]}
        ds.attrs["thresholds"] = json.dumps(thresholds)
        row = cross_models.claims(ds)[0]
        assert _parts_of(row)[0] is holds and row.verdict == ("reproduced" if holds else "partly")


def test_cross_elastic_rows_at_their_thresholds():
    # the unloaded modes' worst error against UNLOADED (1e-4): the body pitch case's error
    for error, holds in (
        (0.99 * cross_elastic.UNLOADED, True),
        (1.01 * cross_elastic.UNLOADED, False),
    ):
        ds = _cross_elastic()
        ds["chain_real"].values[1] = ds["analytic_real"].values[1] + error
        assert _parts_of(cross_elastic.claims(ds)[0])[0] is holds
    # the element-coupled lag modes against LOADED (3e-3)
    for error, holds in ((0.99 * cross_elastic.LOADED, True), (1.01 * cross_elastic.LOADED, False)):
        ds = _cross_elastic()
        ds["chain_real"].values[2] = ds["analytic_real"].values[2] + error
        assert _parts_of(cross_elastic.claims(ds)[0])[1] is holds
    # both unstable: the chain's growth rate just above and just below 0
    for growth, holds in ((1e-6, True), (-1e-6, False)):
        ds = _cross_elastic()
        ds["chain_real"].values[0] = growth
        ds["analytic_real"].values[0] = growth + 1e-6  # the rates still agree
        assert _parts_of(cross_elastic.claims(ds)[1])[0] is holds
    # convergence: a step up of 2e-12 (the eigensolver's round-off is 1e-12), and the 6-mode
    # excess against CONVERGED (5 %) of the 1-mode one
    for step, holds in ((0.5e-12, True), (2e-12, False)):
        ds = _cross_elastic()
        ritz = ds["ritz_element_mode"].values
        ritz[2] = ritz[1] + step
        assert _parts_of(cross_elastic.claims(ds)[2])[0] is holds
    for share, holds in ((0.99, True), (1.01, False)):
        ds = _cross_elastic()
        ritz = ds["ritz_element_mode"].values
        first = ritz[0] - 0.769732
        ritz[-1] = 0.769732 + share * cross_elastic.CONVERGED * first
        ritz[-2] = max(ritz[-2], ritz[-1])  # still falling
        assert _parts_of(cross_elastic.claims(ds)[2])[1] is holds
    # the ANCF flap error against ANCF (5e-3) (the lag one: test_cross_elastic_rows)
    for error, holds in ((0.99 * cross_elastic.ANCF, True), (1.01 * cross_elastic.ANCF, False)):
        ds = _cross_elastic()
        ds["ancf_flap"].values[-1] = 1.15 * (1 + error)
        assert _parts_of(cross_elastic.claims(ds)[3])[0] is holds


def test_hammond_row_at_zero(hammond):
    # the healthy rotor's largest Re s just below and above 0; the band gone; the band
    # reaching an end of the sweep
    for value, holds in ((-1e-9, True), (1e-9, False)):
        ds = hammond.copy(deep=True)
        healthy = ds.real_part.sel(case="healthy").values
        healthy[...] = np.minimum(healthy, -1e-3)
        healthy[0, 0] = value
        ds["real_part"].loc[dict(case="healthy")] = healthy
        assert _parts_of(hammond1974.claims(ds)[0])[0] is holds
    ds = hammond.copy(deep=True)
    inoperative = ds.real_part.sel(case="inoperative").values
    ds["real_part"].loc[dict(case="inoperative")] = np.minimum(inoperative, -1e-9)
    assert _parts_of(hammond1974.claims(ds)[0])[1:] == [False, False]
    ds = hammond.copy(deep=True)
    inoperative = ds.real_part.sel(case="inoperative").values
    inoperative[0, 0] = 1e-9  # unstable at the lowest speed: not a band inside the sweep
    ds["real_part"].loc[dict(case="inoperative")] = inoperative
    assert _parts_of(hammond1974.claims(ds)[0]) == [True, True, False]


def test_structural_rows_at_their_tolerances(coupling):
    models, moves = structural_coupling.MODELS, structural_coupling.MOVES
    for error, holds in ((0.99 * models, True), (1.01 * models, False)):
        ds = coupling.copy(deep=True)
        exudyn = ds.exudyn_frequency.values
        exudyn[...] = ds.analytic_frequency.sel(coupling=1.0).values
        exudyn.flat[0] += error
        assert _parts_of(structural_coupling.claims(ds)[0])[0] is holds
    for scale, holds in ((1.01, True), (0.99, False)):  # the pitch's largest shift at MOVES
        ds = coupling.copy(deep=True)
        one = ds.analytic_frequency.sel(coupling=1.0).values
        shift = one - one[0]
        one = one[0] + shift * scale * moves / np.abs(shift).max()
        ds["analytic_frequency"].loc[dict(coupling=1.0)] = one
        assert _parts_of(structural_coupling.claims(ds)[0])[1] is holds
    trace, still = structural_coupling.TRACE, structural_coupling.STILL
    for error, holds in ((0.5 * trace, True), (2.0 * trace, False)):
        ds = coupling.copy(deep=True)
        ds.attrs["spring_trace"] = float(
            (ds.analytic_frequency.sel(coupling=1.0).values ** 2).sum(axis=-1)[0]
        )
        one = ds.analytic_frequency.sel(coupling=1.0).values.copy()
        one[...] = one[0]  # every pitch the same trace
        one[-1, 0] = np.sqrt(one[-1, 0] ** 2 + error)
        ds["analytic_frequency"].loc[dict(coupling=1.0)] = one
        assert _parts_of(structural_coupling.claims(ds)[1])[0] is holds
    for shift, holds in ((0.5 * still, True), (2.0 * still, False)):
        ds = coupling.copy(deep=True)
        zero = ds.analytic_frequency.sel(coupling=0.0).values.copy()
        zero[...] = zero[0]
        zero[-1, 0] += shift
        ds["analytic_frequency"].loc[dict(coupling=0.0)] = zero
        assert _parts_of(structural_coupling.claims(ds)[1])[1] is holds


# (c) the summaries

_SENTENCE = re.compile(r"(?<=[.!?])\s+(?=[A-Z])")


def test_summaries_have_two_to_four_plain_sentences(ground, hammond, coupling):
    for module, ds in (
        (fig5_7, ground),
        (hammond1974, hammond),
        (structural_coupling, coupling),
        (cross_models, _cross_models()),
        (cross_elastic, _cross_elastic()),
    ):
        text = module.summary(ds)
        sentences = _SENTENCE.split(text.strip())
        assert 2 <= len(sentences) <= 4, (module.NAME, sentences)
        assert text.strip().endswith(".")
        assert "issue" not in text and not re.search(r"[*#`]|\.md\b|\.py\b", text), text
