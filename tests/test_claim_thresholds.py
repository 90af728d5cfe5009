"""Every claim rule at its thresholds, on synthetic data (issue 33, item 4).

For each part of a claim row whose verdict turns on a threshold (the named constants of the
figure modules, each with its reason in the paper's words), a dataset built here from closed
forms puts the part's measured quantity just inside the threshold and just outside it: the part
must hold on one side and not on the other. The rules are the figure modules' own claim
functions, called on the synthetic data; nothing is computed by the models, so each case takes
milliseconds. The rows the other claim tests already cross both ways (tests/test_claims_ground.py,
tests/test_claims_loads_maps.py) are not repeated here.

References: the paper's sentences each rule reads (the figure modules' docstrings); the verdict
rules of :mod:`rotorbody.report.claims` (reproduced: every part holds; partly: some do; not
reproduced: none does).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

from rotorbody.report.figures import fig2_4

AZIMUTH = 2.0 * np.pi * np.arange(24) / 24  # the trims' 24 steps per rev
STIFFNESS = np.array([0.0, 0.4, 0.8, 1.2, 1.6])
SPAN = np.linspace(0.0, 1.0, 21)  # every 0.05 R
ATTACHMENT = 0.5  # h, R


def _holds(claim, statement: str) -> bool | None:
    """The ``holds`` of the one part of ``claim`` whose statement starts with ``statement``."""
    found = [p for p in claim.parts if p.statement.startswith(statement)]
    assert len(found) == 1, [p.statement for p in claim.parts]
    return found[0].holds


def _crosses(build, rule, statement: str, inside: float, outside: float) -> None:
    """The part ``statement`` of ``rule(build(value))`` holds at ``inside`` and not at
    ``outside``, and the row's verdict follows (:func:`rotorbody.report.claims.grade`)."""
    held = rule(build(inside))
    failed = rule(build(outside))
    assert _holds(held, statement) is True, held.parts
    assert _holds(failed, statement) is False, failed.parts
    assert held.verdict != failed.verdict, (held.verdict, failed.verdict)


# --- Figs. 2-4: loads --------------------------------------------------------------------------


def _span_profile(inboard_slope: float = 1.2, tip: float = 0.8, peak_at: float = ATTACHMENT):
    """|lag moment| along the span: 1 at ``peak_at``, falling linearly to ``tip`` at the tip
    and by ``inboard_slope`` per R towards the root."""
    return np.where(
        SPAN <= peak_at,
        1.0 - inboard_slope * (peak_at - SPAN),
        1.0 - (1.0 - tip) * (SPAN - peak_at) / (1.0 - peak_at),
    )


def _loads(**override) -> xr.Dataset:
    """A Figs. 2-4 dataset on which every rule this file tests holds: hover lag moments
    constant over azimuth and the same at every omega_h; forward-flight lag moments 1/rev with
    amplitudes 1, 1.1, 2, 3, 1.5 and the 1/rev phase turned by 180 deg from 0.8 to 1.2; an
    element force growing in hover and constant over azimuth; a spanwise lag moment peaking
    at h and dropping steeply inboard; the hover flap moment decreasing with omega_h.
    ``override``: a variable's values to use instead."""
    n_w, psi = STIFFNESS.size, AZIMUTH
    amplitude = np.array([1.0, 1.1, 2.0, 3.0, 1.5])
    phase = np.array([0.0, 0.0, 0.0, np.pi, np.pi])
    lag = np.empty((2, n_w, psi.size))
    lag[0] = 0.3  # hover: the collective response only
    lag[1] = amplitude[:, None] * np.cos(psi[None, :] + phase[:, None])
    flap = np.empty_like(lag)
    flap[0] = (1.0 - 0.01 * np.arange(n_w))[:, None]
    flap[1] = flap[0] + 0.1 * np.cos(psi)
    force = np.empty_like(lag)
    force[0] = STIFFNESS[:, None] * np.ones(psi.size)  # hover: steady, growing with omega_h
    force_amplitude = np.array([0.0, 0.2, 1.0, 1.0, 1.0])
    force[1] = force_amplitude[:, None] * np.cos(psi[None, :] + phase[:, None])
    profile = _span_profile()
    span = profile[None, None, :] * (1.0 + 0.5 * np.cos(psi))[None, :, None]
    values = {
        "lag_root_moment": lag,
        "flap_root_moment": flap,
        "interblade_force": force,
        "damped_interblade_force": np.array([np.cos(psi), np.cos(psi)]),
        "lag_moment_span_hover": np.broadcast_to(profile, (n_w, psi.size, SPAN.size)).copy(),
        "lag_moment_span": np.broadcast_to(span, (n_w, psi.size, SPAN.size)).copy(),
        "hover_flap_moment_exact": 1.0 - 0.01 * np.arange(n_w),
    }
    values.update(override)
    dims = {
        "lag_root_moment": ("advance_ratio", "interblade_stiffness", "azimuth"),
        "flap_root_moment": ("advance_ratio", "interblade_stiffness", "azimuth"),
        "interblade_force": ("advance_ratio", "interblade_stiffness", "azimuth"),
        "damped_interblade_force": ("zeta", "azimuth"),
        "lag_moment_span_hover": ("interblade_stiffness", "station_azimuth", "span"),
        "lag_moment_span": ("interblade_stiffness", "station_azimuth", "span"),
        "hover_flap_moment_exact": ("interblade_stiffness",),
    }
    return xr.Dataset(
        {name: (dims[name], value) for name, value in values.items()},
        coords={
            "advance_ratio": [0.0, 0.2],
            "interblade_stiffness": STIFFNESS,
            "azimuth": psi,
            "station_azimuth": np.arange(psi.size),
            "span": SPAN,
            "zeta": [0.0, 0.04],
        },
        attrs={"parameters": json.dumps({"interblade_attachment": ATTACHMENT})},
    )


def test_the_synthetic_loads_reproduce_every_rule_tested_here():
    ds = _loads()
    for rule in (
        fig2_4._hover_lag_claim,
        fig2_4._hover_span_claim,
        fig2_4._span_peak_claim,
        fig2_4._force_claim,
        fig2_4._damper_claim,
        fig2_4._amplification_claim,
        fig2_4._hover_force_increase_claim,
        fig2_4._hover_force_constant_claim,
        fig2_4._lag_phase_claim,
        fig2_4._attachment_ratio_claim,
    ):
        row = rule(ds)
        assert row.verdict == "reproduced", (rule.__name__, row.explanation)


def _hover_lag(wobble: float = 0.0, spread: float = 0.0) -> xr.Dataset:
    """Hover lag moments 1 + a cos(psi) (peak-to-peak ``wobble`` of the largest magnitude)
    with omega_h = 0.4's mean raised by ``spread`` of it."""
    ds = _loads()
    lag = ds.lag_root_moment.values.copy()
    a = wobble / (2.0 - wobble)  # ptp 2a over the largest magnitude 1 + a
    means = np.ones(STIFFNESS.size)
    means[1] += spread
    lag[0] = means[:, None] + a * np.cos(AZIMUTH)
    return _loads(lag_root_moment=lag)


def test_fig3a_constant_and_uninfluenced_at_their_tolerances():
    tol = fig2_4.CONSTANT_TOLERANCE
    _crosses(
        lambda x: _hover_lag(wobble=x),
        fig2_4._hover_lag_claim,
        "collective response only",
        0.9 * tol,
        1.1 * tol,
    )
    same = fig2_4.SAME_TOLERANCE  # spread over the largest magnitude 1 + spread
    _crosses(
        lambda x: _hover_lag(spread=x / (1.0 - x)),
        fig2_4._hover_lag_claim,
        "omega_h does not influence",
        0.99 * same,
        1.01 * same,
    )


def test_fig4_text_hover_span_the_same_at_its_tolerance():
    def build(spread):
        span = _loads().lag_moment_span_hover.values.copy()
        span[2] *= 1.0 + spread  # the largest |M| is 1 + spread, the difference spread
        return _loads(lag_moment_span_hover=span)

    same = fig2_4.SAME_TOLERANCE
    _crosses(
        lambda x: build(x / (1.0 - x)),
        fig2_4._hover_span_claim,
        "the hover distribution",
        0.99 * same,
        1.01 * same,
    )


def _span(profile: np.ndarray) -> xr.Dataset:
    span = profile[None, None, :] * (1.0 + 0.5 * np.cos(AZIMUTH))[None, :, None]
    return _loads(lag_moment_span=np.broadcast_to(span, (STIFFNESS.size, *span.shape[1:])).copy())


def test_fig4_peak_station_rise_and_steep_drop_at_their_thresholds():
    # the peak one station (0.05 R, STATION) inboard of h, or two (outboard, the moment
    # would no longer rise from the tip to h)
    step = SPAN[1] - SPAN[0]
    _crosses(
        lambda at: _span(_span_profile(peak_at=at)),
        fig2_4._span_peak_claim,
        "it peaks near",
        ATTACHMENT - step,
        ATTACHMENT - 2 * step,
    )

    # a station outboard of h above its inboard neighbour by size times the largest |M|,
    # against the rise's round-off tolerance 1e-12
    def bumped(size):
        profile = _span_profile()
        profile[15] = profile[14] + size * profile.max()
        return _span(profile)

    _crosses(bumped, fig2_4._span_peak_claim, "the lag moment rises", 0.5e-12, 2e-12)
    # the inboard slope against STEEP_FACTOR times the mean outboard slope (0.4 per R)
    steep = fig2_4.STEEP_FACTOR * (1.0 - 0.8) / (1.0 - ATTACHMENT)
    _crosses(
        lambda slope: _span(_span_profile(inboard_slope=slope)),
        fig2_4._span_peak_claim,
        "it drops steeply",
        1.01 * steep,
        0.99 * steep,
    )


def test_fig4_several_times_the_root_at_its_threshold():
    # |M| at h over |M| at the root is 1 / (1 - slope h): SEVERAL at slope (1 - 1/SEVERAL) / h
    slope = (1.0 - 1.0 / fig2_4.SEVERAL) / ATTACHMENT
    _crosses(
        lambda s: _span(_span_profile(inboard_slope=s)),
        fig2_4._attachment_ratio_claim,
        "",
        1.01 * slope,
        0.99 * slope,
    )


def _forward_force(amplitude_04: float = 0.2, phase_12: float = 180.0) -> xr.Dataset:
    force = _loads().interblade_force.values.copy()
    amplitude = np.array([0.0, amplitude_04, 1.0, 1.0, 1.0])
    phase = np.radians([0.0, 0.0, 0.0, phase_12, phase_12])
    force[1] = amplitude[:, None] * np.cos(AZIMUTH[None, :] + phase[:, None])
    return _loads(interblade_force=force)


def test_figs3g_j_small_amplitude_and_phase_shift_at_their_thresholds():
    small = fig2_4.SMALL_FRACTION  # peak-to-peak at 0.4 over 0.8's (amplitude 1)
    _crosses(
        lambda a: _forward_force(amplitude_04=a),
        fig2_4._force_claim,
        "the dynamic amplitude is small",
        0.99 * small,
        1.01 * small,
    )
    edge = 180.0 - fig2_4.PHASE_TOLERANCE_DEG  # "180 deg" read within 30 deg
    _crosses(
        lambda p: _forward_force(phase_12=p),
        fig2_4._force_claim,
        "its phase shifts",
        edge + 1.0,
        edge - 1.0,
    )


def test_fig3_lag_phase_shift_at_its_threshold():
    edge = 180.0 - fig2_4.PHASE_TOLERANCE_DEG

    def build(degrees):
        lag = _loads().lag_root_moment.values.copy()
        lag[1, 3] = 3.0 * np.cos(AZIMUTH + np.radians(degrees))  # omega_h 1.2 against 0.8's
        return _loads(lag_root_moment=lag)

    _crosses(build, fig2_4._lag_phase_claim, "", edge + 1.0, edge - 1.0)
    _crosses(build, fig2_4._lag_phase_claim, "", 360.0 - edge - 1.0, 360.0 - edge + 1.0)


def test_fig3_damper_appreciable_at_its_threshold():
    def build(change):  # the damped force moved by change of the undamped peak-to-peak (2)
        undamped = np.cos(AZIMUTH)
        return _loads(damped_interblade_force=np.array([undamped, undamped + 2.0 * change]))

    appreciable = fig2_4.APPRECIABLE
    _crosses(build, fig2_4._damper_claim, "", 0.99 * appreciable, 1.01 * appreciable)


def test_figs3b_e_significantly_higher_at_its_threshold():
    def build(ratio):  # omega_h 0.8 and 1.2 at ratio times the baseline's amplitude
        lag = _loads().lag_root_moment.values.copy()
        lag[1, 2] = ratio * np.cos(AZIMUTH)
        lag[1, 3] = ratio * np.cos(AZIMUTH + np.pi)
        return _loads(lag_root_moment=lag)

    significant = fig2_4.SIGNIFICANT_FACTOR
    _crosses(build, fig2_4._amplification_claim, "", 1.01 * significant, 0.99 * significant)


def test_fig3f_hover_force_increase_and_constancy_at_their_thresholds():
    def stepped(step):  # the last hover force step, 1.2 -> 1.2 + step
        force = _loads().interblade_force.values.copy()
        force[0, -1] = 1.2 + step
        return _loads(interblade_force=force)

    _crosses(stepped, fig2_4._hover_force_increase_claim, "", 1e-9, -1e-9)

    def wobbling(fraction):  # a hover peak-to-peak of fraction of the largest force (1.6)
        force = _loads().interblade_force.values.copy()
        force[0] = STIFFNESS[:, None] + 0.5 * fraction * 1.6 * np.cos(AZIMUTH)
        return _loads(interblade_force=force)

    tol = fig2_4.CONSTANT_TOLERANCE
    _crosses(wobbling, fig2_4._hover_force_constant_claim, "", 0.9 * tol, 1.1 * tol)


@pytest.mark.parametrize(
    "variable, statement",
    [
        ("flap_root_moment", "with the paper"),
        ("hover_flap_moment_exact", "with the exact"),
    ],
)
def test_fig2_hover_flap_decrease_at_its_tolerance(variable, statement):
    tol = fig2_4.DECREASE_TOLERANCE

    def build(step):  # the last step of the hover flap moment, relative
        values = 1.0 - 0.01 * np.arange(STIFFNESS.size)
        values[-1] = values[-2] * (1.0 - step)
        if variable == "hover_flap_moment_exact":
            return _loads(hover_flap_moment_exact=values)
        flap = _loads().flap_root_moment.values.copy()
        flap[0] = values[:, None]
        return _loads(flap_root_moment=flap)

    row = fig2_4._hover_flap_claim(build(2.0 * tol))
    assert [p.statement for p in row.parts]  # the statements this test reads
    _crosses(build, fig2_4._hover_flap_claim, statement, 1.5 * tol, 0.5 * tol)


# --- Figs. 5-7: ground contact -----------------------------------------------------------------

GRID = np.round(np.linspace(0.0, 2.2, 45), 10)  # omega_h every 0.05
SPEEDS = np.array([0.9, 1.0, 1.1])


def _knots(*points) -> np.ndarray:
    """A curve over GRID, linear between the (omega_h, value) ``points``."""
    x, y = zip(*points, strict=True)
    return np.interp(GRID, x, y)


def _ground_curves() -> dict[str, dict[str, np.ndarray]]:
    """At 100 %, per mode, the real part and the frequency over GRID, drawn as the paper's
    Figs. 5-7 describe them: lag regressive unstable at 0 (+0.08), stable past 0.3, its
    damping dipping (Re s up) at 1.15 where its frequency crosses the flap regressive's and
    coalesced with body pitch below 0.3; body pitch most damped at 0 (-0.3) and again at 1.8,
    where the lag regressive frequency crosses its own; body roll damping rising to 0.8; lag
    progressive damping dipping at 1.0, where it meets the flap progressive frequency."""
    return {
        "lag regressive": {
            "real": _knots((0.0, 0.08), (0.3, -0.01), (0.4, -0.06), (1.15, -0.03), (2.2, -0.06)),
            "frequency": _knots(
                (0.0, 0.49), (0.3, 0.49), (0.4, 0.07), (1.15, 0.3), (1.8, 0.5), (2.2, 0.62)
            ),
        },
        "flap regressive": {"real": np.full(GRID.size, -0.2), "frequency": np.full(GRID.size, 0.3)},
        "body pitch": {
            "real": _knots((0.0, -0.3), (0.05, -0.03), (0.4, -0.03), (1.8, -0.05), (2.2, -0.03)),
            "frequency": np.full(GRID.size, 0.5),
        },
        "body roll": {
            "real": _knots((0.0, -0.01), (0.8, -0.05), (1.5, -0.04), (2.2, -0.05)),
            "frequency": np.full(GRID.size, 0.9),
        },
        "lag collective": {
            "real": _knots((0.0, -0.02), (2.2, -0.021)),
            "frequency": np.full(GRID.size, 0.35),
        },
        "lag progressive": {
            "real": _knots((0.0, -0.08), (1.0, -0.04), (2.2, -0.08)),
            "frequency": _knots((0.0, 1.2), (1.0, 1.9), (2.2, 2.5)),
        },
        "flap collective": {"real": np.full(GRID.size, -0.3), "frequency": np.full(GRID.size, 1.1)},
        "flap progressive": {
            "real": np.full(GRID.size, -0.3),
            "frequency": _knots((0.0, 2.1), (1.0, 1.9), (2.2, 1.7)),
        },
    }


def _ground(curves=None, speed_shift: float = -0.02, **attrs) -> xr.Dataset:
    """The Figs. 5-7 dataset of :func:`_ground_curves` (or ``curves``) at 100 %; at 90 % and
    110 % the same moved by ``speed_shift`` times the speed's difference from 100 % per 10 %
    (stable there, the lag collective damping rising with speed)."""
    from rotorbody.report.figures import fig5_7

    curves = _ground_curves() if curves is None else curves
    labels = fig5_7.LABELS
    real = np.empty((SPEEDS.size, GRID.size, len(labels)))
    frequency = np.empty_like(real)
    for k, speed in enumerate(SPEEDS):
        for j, label in enumerate(labels):
            moved = curves[label]["real"].copy()
            if speed != 1.0:
                moved = moved - 0.1 if label == "lag regressive" else moved
                if label == "lag collective":
                    moved = moved + speed_shift * (speed - 1.0) / 0.1
            real[k, :, j] = moved
            frequency[k, :, j] = curves[label]["frequency"]
    undamped = curves["lag regressive"]["real"]
    values = {
        "threshold": 0.38,
        "threshold_damped": 0.30,
        "threshold_exact": 0.37,
        "threshold_momentum_inflow": 0.36,
        "threshold_half_pitch_inertia": 0.40,
        "threshold_double_pitch_inertia": 0.35,
        "band_onset_speed": 0.95,
    }
    values.update(attrs)
    return xr.Dataset(
        {
            "real_part": (("rotor_speed", "interblade_stiffness", "mode"), real),
            "frequency": (("rotor_speed", "interblade_stiffness", "mode"), frequency),
            "lag_regressive_real_undamped": (("interblade_stiffness",), undamped),
            "lag_regressive_real_damped": (("interblade_stiffness",), undamped - 0.01),
        },
        coords={"rotor_speed": SPEEDS, "interblade_stiffness": GRID, "mode": list(labels)},
        attrs=values,
    )


def _with(mode: str, name: str, values: np.ndarray) -> xr.Dataset:
    curves = _ground_curves()
    curves[mode][name] = values
    return _ground(curves)


GROUND_RULES = (
    "_threshold_row",
    "_collective_row",
    "_pitch_extreme_row",
    "_coupling_row",
    "_flap_regressive_row",
    "_pitch_stable_row",
    "_pitch_coupling_row",
    "_roll_row",
    "_lag_progressive_row",
    "_rotor_speed_row",
    "_collective_trend",
)


def test_the_synthetic_ground_curves_reproduce_every_rule_tested_here():
    from rotorbody.report.figures import fig5_7

    ds = _ground()
    for name in GROUND_RULES:
        row = getattr(fig5_7, name)(ds)
        assert row.verdict == "reproduced", (name, row.explanation)


def test_fig7a_threshold_row_at_its_thresholds():
    from rotorbody.report.figures import fig5_7

    rule = fig5_7._threshold_row
    # "about 0.38": the bisected threshold within ABOUT of it
    edge = fig5_7.PAPER_THRESHOLD + fig5_7.ABOUT
    _crosses(lambda t: _ground(threshold=t), rule, "the threshold about", edge - 1e-6, edge + 1e-6)
    edge = fig5_7.PAPER_THRESHOLD - fig5_7.ABOUT
    _crosses(lambda t: _ground(threshold=t), rule, "the threshold about", edge + 1e-6, edge - 1e-6)

    # "highly unstable at 0": Re s there above the largest decay rate beyond 0.38 (0.06)
    def start(value):
        real = _ground_curves()["lag regressive"]["real"].copy()
        real[0] = value
        return _with("lag regressive", "real", real)

    _crosses(start, rule, "highly unstable", 0.0601, 0.0599)

    # "stable above 0.38": the largest Re s beyond it below 0
    def beyond(value):
        real = _ground_curves()["lag regressive"]["real"].copy()
        real[GRID > 0.38] = np.minimum(real[GRID > 0.38], value)
        real[GRID == 2.0] = value
        return _with("lag regressive", "real", real)

    _crosses(beyond, rule, "stable above", -1e-6, 1e-6)


def test_fig7a_explanation_is_computed_and_given_only_when_the_threshold_fails():
    from rotorbody.report.figures import fig5_7

    assert fig5_7._threshold_row(_ground()).explanation == ""
    far = fig5_7._threshold_row(
        _ground(
            threshold=0.2766,
            threshold_exact=0.2714,
            threshold_momentum_inflow=0.3500,
            threshold_half_pitch_inertia=0.2994,
            threshold_double_pitch_inertia=0.2603,
        )
    )
    text = far.explanation
    assert "the threshold is 0.277" in text
    assert "not within 0.05 of 0.38: the exact ordering gives 0.271" in text
    assert "a momentum inflow held constant instead of the dynamic wake gives 0.350, within" in text
    assert "moves it by up to 0.02 (0.299 with I_yy halved, 0.260 doubled)" in text
    both = fig5_7._threshold_row(
        _ground(threshold=0.2766, threshold_exact=0.2714, threshold_momentum_inflow=0.2546)
    )
    assert (
        "no variant tried comes within 0.05 of 0.38: the exact ordering gives 0.271 and a "
        "momentum inflow held constant instead of the dynamic wake gives 0.255"
    ) in both.explanation


def test_fig6_collective_least_influenced_at_its_threshold():
    from rotorbody.report.figures import fig5_7

    curves = _ground_curves()
    ranges = [np.ptp(curves[m]["real"]) for m in ("lag regressive", "lag progressive")]
    least = min(ranges)
    _crosses(
        lambda r: _with("lag collective", "real", _knots((0.0, -0.02), (2.2, -0.02 - r))),
        fig5_7._collective_row,
        "",
        least - 1e-6,
        least + 1e-6,
    )


def test_fig7b_pitch_extremely_stable_at_its_thresholds():
    from rotorbody.report.figures import fig5_7

    rule = fig5_7._pitch_extreme_row
    pitch = _ground_curves()["body pitch"]["real"]
    rest = float(np.median(pitch[GRID >= 0.38]))

    def start(value):
        real = pitch.copy()
        real[0] = value
        return _with("body pitch", "real", real)

    edge = fig5_7.EXTREMELY * rest
    _crosses(start, rule, "extremely stable", 1.001 * edge, 0.999 * edge)

    def other(value):  # another point of the pitch curve against its value at 0 (-0.3)
        real = pitch.copy()
        real[10] = value
        return _with("body pitch", "real", real)

    _crosses(other, rule, "the pitch mode most damped", -0.3 + 1e-6, -0.3 - 1e-6)

    def lag(value):
        real = _ground_curves()["lag regressive"]["real"].copy()
        real[0] = value
        return _with("lag regressive", "real", real)

    _crosses(lag, rule, "in contrast", 1e-6, -1e-6)


def test_fig5_coupling_region_at_its_thresholds():
    from rotorbody.report.figures import fig5_7

    rule, gap = fig5_7._coupling_row, fig5_7.COALESCED

    def inside(g):  # the gap at omega_h 0.2 (the pitch frequency 0.5)
        f = _ground_curves()["lag regressive"]["frequency"].copy()
        f[GRID == 0.2] = 0.5 - g
        return _with("lag regressive", "frequency", f)

    _crosses(inside, rule, "coupled intensely", gap - 1e-6, gap + 1e-6)

    def middle(g):  # the gap at omega_h 1.0
        f = _ground_curves()["lag regressive"]["frequency"].copy()
        f[GRID == 1.0] = 0.5 - g
        return _with("lag regressive", "frequency", f)

    _crosses(middle, rule, "(only there", gap + 1e-6, gap - 1e-6)


def _dip(curve_knots, mode: str):
    return _with(mode, "real", _knots(*curve_knots))


def test_fig7a_flap_regressive_dip_at_its_depth():
    # Re s -0.06 at 0.4, v at 1.15, -0.06 at 2.2: rise and fall 0.06 + v against a tenth of |v|,
    # so the dip counts for v above -0.06 / 1.1
    from rotorbody.report.figures import fig5_7

    edge = -0.06 / (1.0 + fig5_7.VISIBLE)

    def build(v, left=-0.06, right=-0.06):
        return _dip(
            [(0.0, 0.08), (0.3, -0.01), (0.4, left), (1.15, v), (2.2, right)], "lag regressive"
        )

    rule = fig5_7._flap_regressive_row
    statements = [p.statement for p in rule(build(-0.03)).parts]
    _crosses(build, rule, statements[0], edge + 1e-5, edge - 1e-5)
    # the fall alone: the right end raised so that the fall is a tenth of |v| = 0.003
    _crosses(lambda r: build(-0.03, right=r), rule, statements[1], -0.033 - 1e-5, -0.033 + 1e-5)


def test_fig7b_pitch_rise_after_the_peak_at_its_depth():
    from rotorbody.report.figures import fig5_7

    rule = fig5_7._pitch_coupling_row
    # most damped -0.05 at 1.8: the rise after it to the right end against a tenth, 0.005
    _crosses(
        lambda r: _dip(
            [(0.0, -0.3), (0.05, -0.03), (0.4, -0.03), (1.8, -0.05), (2.2, r)], "body pitch"
        ),
        rule,
        "and decrease",
        -0.045 + 1e-5,
        -0.045 - 1e-5,
    )


def test_fig5_7_couplings_need_the_frequencies_within_coalesced():
    # the lag and flap regressive frequencies apart by g at the dip instead of crossing there
    from rotorbody.report.figures import fig5_7

    rule = fig5_7._flap_regressive_row
    statement = rule(_ground()).parts[2].statement

    def apart(g):
        f = _ground_curves()["lag regressive"]["frequency"].copy()
        f = np.maximum(f, 0.3 + g + 0.01)  # no crossing, nearest at the dip
        f[GRID == 1.15] = 0.3 + g
        return _with("lag regressive", "frequency", f)

    edge = fig5_7.COALESCED
    _crosses(apart, rule, statement, edge - 1e-6, edge + 1e-6)


def test_fig7b_pitch_peak_traced_to_the_lag_regressive_frequency():
    # the lag regressive frequency kept below the pitch's 0.5 (no crossing), nearest at 1.8
    # by g: "because of its coupling" needs g below COALESCED
    from rotorbody.report.figures import fig5_7

    rule = fig5_7._pitch_coupling_row
    statement = "because of its coupling"

    def apart(g):
        f = np.minimum(_ground_curves()["lag regressive"]["frequency"], 0.5 - g - 0.01)
        f[GRID == 1.8] = 0.5 - g
        return _with("lag regressive", "frequency", f)

    edge = fig5_7.COALESCED
    _crosses(apart, rule, statement, edge - 1e-6, edge + 1e-6)


def test_fig6_roll_increase_and_its_steepness_at_their_thresholds():
    from rotorbody.report.figures import fig5_7

    rule = fig5_7._roll_row
    # steeply: the rise 0.04 to 0.8 against the range over omega_h > 0.8
    _crosses(
        lambda p: _dip([(0.0, -0.01), (0.8, -0.05), (1.5, -0.05 + p), (2.2, -0.05)], "body roll"),
        rule,
        "steeply",
        0.04 - 1e-6,
        0.04 + 1e-6,
    )
    _crosses(
        lambda a: _dip([(0.0, -0.01), (0.8, a), (1.5, -0.04), (2.2, -0.05)], "body roll"),
        rule,
        "the roll damping increases",
        -0.01 - 1e-6,
        -0.01 + 1e-6,
    )


def test_fig6_lag_progressive_dip_depth_and_coupling_gap_at_their_thresholds():
    from rotorbody.report.figures import fig5_7

    rule = fig5_7._lag_progressive_row
    # the dip's value v at 1.0 between -0.08 at both ends: it counts above -0.08 / 1.1
    edge = -0.08 / (1.0 + fig5_7.VISIBLE)
    _crosses(
        lambda v: _dip([(0.0, -0.08), (1.0, v), (2.2, -0.08)], "lag progressive"),
        rule,
        "a dip",
        edge + 1e-5,
        edge - 1e-5,
    )

    def apart(g):  # the flap progressive frequency above the lag's by g at the dip
        f = _knots((0.0, 2.1), (1.0, 1.9 + g), (2.2, 2.6))
        return _with(
            "flap progressive",
            "frequency",
            np.maximum(f, _knots((0.0, 1.2), (1.0, 1.9), (2.2, 2.5)) + g),
        )

    edge = fig5_7.COALESCED
    _crosses(apart, rule, "traced", edge - 1e-6, edge + 1e-6)


def test_fig7a_rotor_speed_rows_at_zero():
    from rotorbody.report.figures import fig5_7

    rule = fig5_7._rotor_speed_row

    def at_speed(speed, value):
        ds = _ground()
        real = ds.real_part.values.copy()
        k, j = list(SPEEDS).index(speed), list(fig5_7.LABELS).index("lag regressive")
        real[k, :, j] = np.minimum(real[k, :, j], value)
        real[k, 20, j] = value  # its largest
        ds["real_part"] = (ds.real_part.dims, real)
        return ds

    _crosses(lambda v: at_speed(0.9, v), rule, "stable below", -1e-6, 1e-6)
    _crosses(lambda v: at_speed(1.1, v), rule, "stable above", -1e-6, 1e-6)

    def at_100(value):
        ds = _ground()
        real = ds.real_part.values.copy()
        j = list(fig5_7.LABELS).index("lag regressive")
        real[1, :, j] = np.minimum(real[1, :, j], value)
        real[1, 0, j] = value
        ds["real_part"] = (ds.real_part.dims, real)
        return ds

    _crosses(at_100, rule, "except at 100", 1e-6, -1e-6)


def test_fig7b_pitch_stable_and_collective_trend_at_zero():
    from rotorbody.report.figures import fig5_7

    def pitch(value):
        ds = _ground()
        real = ds.real_part.values.copy()
        j = list(fig5_7.LABELS).index("body pitch")
        real[2, 30, j] = value
        ds["real_part"] = (ds.real_part.dims, real)
        return ds

    _crosses(pitch, fig5_7._pitch_stable_row, "", -1e-6, 1e-6)
    # the lag collective Re s falling with rotor speed by shift per 10 %
    _crosses(lambda d: _ground(speed_shift=d), fig5_7._collective_trend, "", -1e-6, 1e-6)


# --- Figs. 10-12: in flight --------------------------------------------------------------------

HOVER_GRID = np.round(np.linspace(0.0, 2.0, 41), 10)


def _bump(w, at: float, height: float, width: float = 0.08) -> np.ndarray:
    return height * np.exp(-(((w - at) / width) ** 2))


def _flight_curves(w) -> dict[str, dict[str, np.ndarray]]:
    """Hover Re s and fixed-frame frequencies over omega_h ``w``, drawn as the paper's Figs.
    10-12 describe them: the lag regressive frequency 0.5 |omega_h - 1| (the rotating one
    through 1/rev at omega_h = 1) meets the oscillating body roll mode's 0.15 at 0.7 and 1.3,
    where the lag regressive damping dips; the body roll damping -0.1, with a mild dip at
    1.15; the lag progressive frequency 1.5 + 0.5 omega_h meets the flap progressive's 1.8 at
    0.6, where its damping dips; the lag collective flat."""
    flat = np.ones(np.size(w))
    return {
        "lag collective": {"real": -0.05 * flat, "frequency": 0.35 * flat},
        "lag regressive": {
            "real": -0.04 + _bump(w, 0.7, 0.01) + _bump(w, 1.3, 0.01),
            "frequency": 0.5 * np.abs(w - 1.0),
        },
        "lag progressive": {"real": -0.06 + _bump(w, 0.6, 0.01), "frequency": 1.5 + 0.5 * w},
        "flap collective": {"real": -0.4 * flat, "frequency": 1.1 * flat},
        "flap regressive": {"real": -0.4 * flat, "frequency": 0.1 * flat},
        "flap progressive": {"real": -0.4 * flat, "frequency": 1.8 * flat},
        "body pitch": {"real": -0.05 * flat, "frequency": 0.0 * flat},
        "body roll": {"real": -0.1 + _bump(w, 1.15, 0.004, 0.05), "frequency": 0.15 * flat},
    }


def _flight_dataset(hover=None, flight_shift=None, damped=None) -> xr.Dataset:
    """A Figs. 10-12 dataset from :func:`_flight_curves` in hover; in flight (mu 0.2, 0.4)
    the same curves (the lag collective varying by 24 % of its mean at mu 0.4); the lag modes
    of Nb 3 and 4 with zeta_IB 0 and 4 % (the damper lowering every Re s, the differential
    mode least damped for 0.3 <= omega_h <= 0.5 without it and most damped with it). Each of
    ``hover``, ``flight_shift``, ``damped``: a change applied to those arrays."""
    from rotorbody.model.params import RotorBodyParameters
    from rotorbody.report.figures import fig10_12

    w = HOVER_GRID
    curves = _flight_curves(w)
    modes, flight_modes = list(fig10_12.HOVER), list(fig10_12.FLIGHT)
    nan = np.full(w.size, np.nan)
    hover_real = np.stack([curves.get(m, {"real": nan})["real"] for m in modes], axis=-1)
    hover_frequency = np.stack([curves.get(m, {"frequency": nan})["frequency"] for m in modes], -1)
    if hover is not None:
        hover(hover_real, hover_frequency, modes)
    flight = np.stack([hover_real[:, modes.index(m)] for m in flight_modes], axis=-1)
    flight = np.stack([flight, flight.copy()])  # mu 0.2, 0.4
    flight[1, :, flight_modes.index("lag collective")] += 0.006 * np.sin(2 * np.pi * w)
    if flight_shift is not None:
        flight_shift(flight, flight_modes)
    lag = list(fig10_12.DAMPED)
    cyclic = np.stack([curves[m]["real"] for m in fig10_12.LAG], axis=-1)  # (w, 3)
    values = np.empty((2, 2, w.size, len(lag)))
    for i, nb in enumerate((3, 4)):
        moved = cyclic.copy()
        if nb == 4:  # its dips elsewhere: at 0.8 and 1.2
            moved[:, 1] = -0.04 + _bump(w, 0.8, 0.01) + _bump(w, 1.2, 0.01)
        values[i, 0, :, :3] = moved
        values[i, 1, :, :3] = moved - np.array([0.005, 0.01, 0.01])
        window = (w >= 0.3) & (w <= 0.5)
        values[i, 0, :, 3] = np.where(window, moved.max(axis=1) + 0.01, moved.min(axis=1) - 0.01)
        values[i, 1, :, 3] = values[i, 1, :, :3].min(axis=1) - 0.02
    if damped is not None:
        damped(values, lag)
    roots = {
        "body pitch": "real root, Re s +0.0083, frequency 0.0000 at omega_h 1",
        "body roll": "oscillating mode, Re s -0.1000, frequency 0.1500 at omega_h 1",
    }
    dims = ("n_blades", "zeta", "stiffness_flight", "lag_mode")
    return xr.Dataset(
        {
            "hover_real": (("stiffness_hover", "mode"), hover_real),
            "hover_frequency": (("stiffness_hover", "mode"), hover_frequency),
            "flight_real": (("advance_ratio", "stiffness_flight", "flight_mode"), flight),
            "damped_real": (dims, values),
            "damped_real_segment": (dims, np.zeros(values.shape, dtype=int)),
        },
        coords={
            "stiffness_hover": w,
            "stiffness_flight": w,
            "mode": modes,
            "flight_mode": flight_modes,
            "lag_mode": lag,
            "n_blades": [3, 4],
            "zeta": [0.0, 0.04],
            "advance_ratio": [0.2, 0.4],
        },
        attrs={
            "parameters": json.dumps(RotorBodyParameters().as_dict()),
            "body_roots": json.dumps({"hover": roots, "mu 0.2": roots, "mu 0.4": roots}),
        },
    )


FLIGHT_RULES = (
    "_differential",
    "_progressive_dip",
    "_body_dip",
    "_regressive_dips",
    "_collective_hover",
    "_collective_flight",
    "_damper",
    "_flight_trends",
    "_rotating_crossing",
    "_blade_number",
)


def test_the_synthetic_flight_curves_reproduce_every_rule():
    from rotorbody.report.figures import fig10_12

    ds = _flight_dataset()
    assert [r.claim for r in fig10_12.claims(ds)]  # every rule runs on it
    for name in FLIGHT_RULES:
        row = getattr(fig10_12, name)(ds)
        assert row.verdict == "reproduced", (name, row.explanation)


def _set_hover(mode: str, name: str, values) -> xr.Dataset:
    def change(real, frequency, modes):
        (real if name == "real" else frequency)[:, modes.index(mode)] = values

    return _flight_dataset(hover=change)


def test_fig12_differential_mode_at_its_thresholds():
    from rotorbody.report.figures import fig10_12

    rule, w = fig10_12._differential, HOVER_GRID

    def window(points):  # the differential least damped at ``points`` adjacent omega_h
        def change(values, lag):
            others = values[1, 0, :, :3]
            inside = (w >= 0.3) & (w < 0.3 + 0.05 * points - 1e-9)
            values[1, 0, :, 3] = np.where(
                inside, others.max(axis=1) + 0.01, others.min(axis=1) - 0.01
            )

        return _flight_dataset(damped=change)

    _crosses(window, rule, "less damped than the other", 2, 1)  # one adjacent pair, or none

    def most(count):  # with the damper, not the most damped at ``count`` omega_h
        def change(values, lag):
            values[1, 1, :count, 3] = values[1, 1, :count, :3].max(axis=1) + 0.01

        return _flight_dataset(damped=change)

    edge = int(np.floor((1.0 - fig10_12.MOST_OF) * HOVER_GRID.size))  # 4 of 41: 90.2 %
    _crosses(most, rule, "the most damped", edge, edge + 1)


def test_fig10_lag_progressive_dip_prominence_and_place():
    from rotorbody.report.figures import fig10_12

    rule, w = fig10_12._progressive_dip, HOVER_GRID
    # a triangle of height h at 0.6 on a curve whose range is 0.04 + h (a step at 1.5): it
    # counts above 5 % of the range (the prominence of peak_positions)
    edge = 0.05 * 0.04 / 0.95

    def triangle(h, at=0.6):
        curve = np.where(w < 1.5, -0.06, -0.1) + np.where(np.isclose(w, at), h, 0.0)
        return _set_hover("lag progressive", "real", curve)

    _crosses(triangle, rule, "a dip", 1.01 * edge, 0.99 * edge)
    # within 2 NEAR (0.3) of the frequencies' closest approach at 0.6: 0.85, not 0.95
    _crosses(lambda at: triangle(0.01, at), rule, "from the coupling", 0.85, 0.95)


def _body_roll(curve) -> xr.Dataset:
    return _set_hover("body roll", "real", curve)


def test_fig10_body_mode_fairly_constant_at_its_threshold():
    from rotorbody.report.figures import fig10_12

    w = HOVER_GRID
    outside = (w >= 0.5) & (np.abs(w - 1.1) > 2 * fig10_12.NEAR + 1e-9)
    late = float(np.mean(w[outside] >= 1.6))

    def stepped(ratio):  # range over the mean |Re s| = ratio, a step at 1.6 (and a dip 0.025
        s = 0.1 * ratio / (1.0 - ratio * late)  # high, standing out of that range)
        base = -0.1 + _bump(w, 1.15, 0.025, 0.05)
        return _body_roll(base - np.where(w >= 1.6, s, 0.0))

    edge = fig10_12.FAIRLY_CONSTANT
    _crosses(stepped, fig10_12._body_dip, "fairly constant", 0.99 * edge, 1.01 * edge)


def test_fig10_body_mode_dip_place_depth_and_mildness_at_their_thresholds():
    from rotorbody.report.figures import fig10_12

    rule, w = fig10_12._body_dip, HOVER_GRID

    def dip(height, at=1.15):
        return _body_roll(-0.1 + _bump(w, at, height, 0.05))

    statement = "a mild dip"
    _crosses(lambda at: dip(0.004, at), rule, statement, 1.2, 1.3)  # 1.1 +- NEAR (0.15)

    # it must stand out of the curve's range away from 1.1: a step of 0.002 down from 1.6
    # (range 0.002 there) against a dip 0.002 high, on the lower side of it
    def over_a_step(height):
        return _body_roll(-0.1 + _bump(w, 1.15, height, 0.05) - np.where(w >= 1.6, 0.002, 0.0))

    _crosses(over_a_step, rule, statement, 1.02 * 0.002, 0.98 * 0.002)
    assert _holds(rule(dip(0.0)), statement) is False  # a flat curve has no dip
    mild = fig10_12.MILD * 0.1
    _crosses(dip, rule, statement, 0.97 * mild, 1.03 * mild)

    # the lag regressive frequency 0.5 |omega_h - 1| meets the body's f at 1 + 2 f: within
    # COUPLED (0.2) of the dip at 1.15 for f < 0.175
    def meets(f):
        return _set_hover("body roll", "frequency", np.full(w.size, f))

    _crosses(meets, rule, "from the coupling", 0.174, 0.176)


def test_fig10_two_regressive_dips_and_their_coupling():
    from rotorbody.report.figures import fig10_12

    rule, w = fig10_12._regressive_dips, HOVER_GRID

    def dips(count):
        curve = -0.04 + sum(_bump(w, at, 0.01) for at in (0.7, 1.3, 1.8)[:count])
        return _set_hover("lag regressive", "real", curve)

    _crosses(dips, rule, "two dips", 2, 3)
    _crosses(dips, rule, "two dips", 2, 1)

    def meets(f):  # crossings at 1 +- 2 f against the dips at 0.7 and 1.3: within 0.2
        return _set_hover("body roll", "frequency", np.full(w.size, f))

    _crosses(meets, rule, "from the coupling", 0.249, 0.251)


def test_fig10_collective_does_not_vary_at_its_threshold():
    from rotorbody.report.figures import fig10_12

    edge = fig10_12.DOES_NOT_VARY
    _crosses(
        lambda r: _set_hover("lag collective", "real", -0.05 + r * HOVER_GRID / 2.0),
        fig10_12._collective_hover,
        "",
        0.9 * edge,
        1.1 * edge,
    )


def test_fig11_collective_significantly_influenced_at_its_threshold():
    from rotorbody.report.figures import fig10_12

    w = HOVER_GRID

    def varying(amplitude):  # range 2 amplitude over the mean |Re s| 0.05 at mu 0.4
        def change(flight, modes):
            column = modes.index("lag collective")
            flight[1, :, column] = -0.05 + amplitude * np.sin(2 * np.pi * w)

        return _flight_dataset(flight_shift=change)

    edge = fig10_12.SIGNIFICANT * 0.05 / 2
    _crosses(varying, fig10_12._collective_flight, "", 1.02 * edge, 0.98 * edge)


def test_fig12_damper_rows_at_their_thresholds():
    from rotorbody.report.figures import fig10_12

    rule = fig10_12._damper

    def cyclic(change_at_one):  # Nb 4's lag regressive Re s lowered by this at one omega_h
        def change(values, lag):
            values[1, 1, 20, 1] = values[1, 0, 20, 1] - change_at_one

        return _flight_dataset(damped=change)

    _crosses(cyclic, rule, "Nb = 4", 1e-9, -1e-9)

    def collective(c, at_one=None):  # the collective lowered by c, at one point by at_one
        def change(values, lag):
            values[:, 1, :, 0] = values[:, 0, :, 0] - c
            if at_one is not None:
                values[:, 1, 20, 0] = values[:, 0, 20, 0] - at_one

        return _flight_dataset(damped=change)

    statement = "the collective mode moves up"
    bar = fig10_12.BODILY * 0.01  # of the cyclic modes' least change
    _crosses(collective, rule, statement, 1.04 * bar, 0.96 * bar)
    _crosses(lambda e: collective(0.005, e), rule, statement, 1e-9, -1e-9)
    # a collective that only becomes less stable is not "moving up" however much it moves
    assert _holds(rule(collective(-0.01)), statement) is False


def test_fig11_trends_like_hover_at_their_thresholds():
    from rotorbody.report.figures import fig10_12

    rule, w = fig10_12._flight_trends, HOVER_GRID
    away = fig10_12._away_from_resonance(_flight_dataset(), w)

    def orthogonal(curve):  # a pattern uncorrelated with ``curve`` away from the resonance,
        centred = curve[away] - curve[away].mean()  # of the same spread
        pattern = np.cos(7.0 * w[away])
        pattern -= pattern.mean()
        pattern -= centred * (pattern @ centred) / (centred @ centred)
        return pattern * np.linalg.norm(centred) / np.linalg.norm(pattern)

    def correlated(r, curves=1):  # ``curves`` of the four lag curves at correlation r with
        def change(flight, modes):  # hover's (the flight curves are hover's here)
            for k in range(curves):
                mu, col = divmod(k, 2)
                column = modes.index(("lag regressive", "lag progressive")[col])
                base = flight[mu, :, column]
                noisy = base.copy()
                noisy[away] = base[away] + np.sqrt(1.0 / r**2 - 1.0) * orthogonal(base)
                flight[mu, :, column] = noisy

        return _flight_dataset(flight_shift=change)

    statement = "the lag modes follow"
    edge = fig10_12.SIMILAR
    # two of four below r 0.5: 50 % < 75 %; one: 75 %
    _crosses(lambda r: correlated(r, 2), rule, statement, 1.01 * edge, 0.99 * edge)
    _crosses(lambda n: correlated(0.2, n), rule, statement, 1, 2)

    def flipped(sign):  # the body roll mode in flight with its least damping's sign
        def change(flight, modes):
            column = modes.index("body roll")
            flight[:, :, column] = sign * np.abs(flight[:, :, column])

        return _flight_dataset(flight_shift=change)

    _crosses(flipped, rule, "the body roots follow", -1.0, 1.0)


def test_fig10a_one_per_rev_crossing_at_its_threshold():
    from rotorbody.report.figures import fig10_12

    w = HOVER_GRID
    _crosses(
        lambda at: _set_hover("lag regressive", "frequency", 0.5 * np.abs(w - at)),
        fig10_12._rotating_crossing,
        "",
        1.05,
        1.15,
    )
    row = fig10_12._rotating_crossing(_flight_dataset())
    assert "is 1.082 for Nb = 3" in row.parts[0].test  # sqrt((1 - 0.35^2) / (4 * 3/16))


def test_fig12_blade_numbers_at_their_thresholds():
    from rotorbody.report.figures import fig10_12

    rule, w = fig10_12._blade_number, HOVER_GRID

    def scaled(factor):  # Nb 4's Re s times factor: the median ratio
        def change(values, lag):
            values[1, 0] *= factor

        return _flight_dataset(damped=change)

    top = fig10_12.SAME_SCALE
    _crosses(scaled, rule, "similar trends", 0.99 * top, 1.01 * top)
    _crosses(scaled, rule, "similar trends", 1.01 / top, 0.99 / top)

    def dips_at(offset):  # Nb 4's dips at Nb 3's (0.7, 1.3) moved by offset
        def change(values, lag):
            values[1, 0, :, 1] = -0.04 + _bump(w, 0.7 + offset, 0.01) + _bump(w, 1.3 - offset, 0.01)

        return _flight_dataset(damped=change)

    # APART 0.04 against the grid's 0.05: one step away counts, the same place does not
    _crosses(dips_at, rule, "the dips elsewhere", 0.05, 0.0)


# --- Figs. 13 and 14 ---------------------------------------------------------------------------


def _dampers(ratio_3: float = 2.0, ratio_6: float = 1.0, blades=(3, 6)) -> xr.Dataset:
    """Fig. 13: the lag regressive Re s with interblade and hub dampers at zeta 0 and 4 %,
    the interblade increment ``ratio_3`` (Nb < 6) or ``ratio_6`` (Nb 6) times the hub's."""
    mus = [0.0, 0.2]
    hub = np.empty((len(mus), len(blades), 2))
    hub[..., 0], hub[..., 1] = 0.01, -0.01  # the hub dampers' increment: -0.02
    interblade = hub.copy()
    for j, nb in enumerate(blades):
        interblade[:, j, 1] = 0.01 - 0.02 * (ratio_6 if nb == 6 else ratio_3)
    dims = ("advance_ratio", "n_blades", "zeta")
    return xr.Dataset(
        {"interblade": (dims, interblade), "hub": (dims, hub)},
        coords={"advance_ratio": mus, "n_blades": list(blades), "zeta": [0.0, 0.04]},
    )


def _fig13_row(ds):
    from rotorbody.report.figures import fig13

    return fig13.claims(ds)[0]


def test_fig13_more_and_equally_effective_at_their_thresholds():
    from rotorbody.report.figures import fig13

    more, equally = fig13.MORE_EFFECTIVE, fig13.EQUALLY
    _crosses(lambda r: _dampers(ratio_3=r), _fig13_row, "more effective", 1.01 * more, 0.99 * more)
    _crosses(
        lambda r: _dampers(ratio_6=r), _fig13_row, "equally", 1 + 0.99 * equally, 1 + 1.01 * equally
    )
    _crosses(
        lambda r: _dampers(ratio_6=r), _fig13_row, "equally", 1 - 0.99 * equally, 1 - 1.01 * equally
    )
    # without a Nb < 6 or a Nb 6 the part is not checked (it was "does not hold", or raised)
    assert _holds(_fig13_row(_dampers(blades=(6,))), "more effective") is None
    assert _holds(_fig13_row(_dampers(blades=(3, 4))), "equally") is None


def test_fig14_rows_at_their_thresholds():
    from rotorbody.report.figures import fig14

    close = fig14.CLOSE

    def hover(low):  # the largest difference at low omega_h against CLOSE times the high one
        return fig14._hover_claim({"ground": (low, 1.0), "air": (0.1, 1.0)})

    _crosses(lambda x: x, hover, "ground", 0.99 * close, 1.01 * close)

    def flight(high_02, high_04=3.0, low=1.0, hover_high=1.0):
        values = {"air": (0.1, hover_high)}
        rows = {"mu 0.2": (low, high_02), "mu 0.4": (low, high_04)}
        return fig14._flight_claim({**values, **rows}, rows, None)

    _crosses(
        lambda h: flight(h, low=2.0), lambda x: x, "more so at high omega_h", 2.0 + 1e-9, 2.0 - 1e-9
    )
    _crosses(
        lambda h: flight(h, low=0.1), lambda x: x, "more so in forward", 1.0 + 1e-9, 1.0 - 1e-9
    )
    _crosses(lambda h: flight(2.0, high_04=h), lambda x: x, "more so at higher", 2.0 + 1e-9, 2.0)
    assert flight(2.0).explanation == ""  # nothing broken, nothing to explain


def test_cross_model_cases_at_their_tolerances():
    # rotorbody.compare's rule, on which the cross-model row reads ``ok``: a frequency
    # within Tolerances.frequency of max(frequency, 1e-3), a real part within .real
    from types import SimpleNamespace

    from rotorbody.compare import GENEROUS, Tolerances, _paired_cases

    def modes(*eigenvalues):
        return SimpleNamespace(
            modes=[
                SimpleNamespace(label=f"mode {k}", eigenvalue=s, frequency=abs(s.imag), real=s.real)
                for k, s in enumerate(eigenvalues)
            ]
        )

    analytic = modes(-0.01 + 0.7j, -0.02 + 0.0j)
    for tolerances in (GENEROUS, Tolerances(frequency=1e-6, real=3e-7)):
        for side, ok in ((0.99, True), (1.01, False)):
            df = side * tolerances.frequency * 0.7
            near = modes(-0.01 + (0.7 + df) * 1j, -0.02 + 0.0j)
            cases = _paired_cases(analytic, near, tolerances)
            assert [c.ok for c in cases if c.quantity == "frequency"] == [ok, True]
            # the floor: a real mode's frequency against tolerance x 1e-3
            floor = modes(-0.01 + 0.7j, -0.02 + side * tolerances.frequency * 1e-3 * 1j)
            cases = _paired_cases(analytic, floor, tolerances)
            assert [c.ok for c in cases if c.quantity == "frequency"] == [True, ok]
            moved = modes(-0.01 + side * tolerances.real + 0.7j, -0.02 + 0.0j)
            cases = _paired_cases(analytic, moved, tolerances)
            assert [c.ok for c in cases if c.quantity == "real"] == [ok, True]


def test_fig14c_explanation_counts_the_points_it_reads():
    from rotorbody.report.figures import fig14

    dims = ("advance_ratio", "system", "stiffness_flight")
    real = np.array([[[-0.01, -0.02, np.nan], [-0.01, -0.03, -0.04]]])
    frequency = np.array([[[0.3, 0.2, 0.1], [0.3, 0.2, 0.1]]])
    ds = xr.Dataset(
        {"flight_real": (dims, real), "flight_frequency": (dims, frequency)},
        coords={
            "advance_ratio": [0.2],
            "system": ["interconnected", "equivalent"],
            "stiffness_flight": [0.5, 1.0, 1.5],
        },
    )
    text = fig14._broken_from(ds)
    assert "(mu 0.2: 1 of 2, omega_h 1.00-1.00)" in text
    ds["flight_real"].values[0, 0, 2] = -0.05  # every point read: nothing to explain
    assert fig14._broken_from(ds) is None
    ds["flight_frequency"].values[0, 1, 2] = 0.1 + 1.01 * fig14.SAME_FREQUENCY  # unlike roots
    assert "1 of 2" in fig14._broken_from(ds)
