"""The paper's Figs. 5, 6 and 7: frequencies and dampings vs omega_h in ground contact.

Baseline (Table 1: Nb = 3, omega_xi0 = 0.35, omega_p = 0.7, omega_r = 0.8, C_T = 0.008, the
3-state Peters-He inflow), about the hover trim in ground contact, swept over the interblade
stiffness omega_h at several rotor speeds (70 to 110 %: the paper does not list its speeds;
100 % is its unstable one) and, for Fig. 7c, with zeta_IB = 4 % at 100 %. Each sweep
is tracked (:mod:`analytic.tracking`, from omega_h = 1 both ways:
:mod:`comparisons.report.figures._sweep`); the stability threshold at 100 % is refined by
bisection on the lag regressive real part, not read off the grid.
"""

from __future__ import annotations

import json
from functools import partial
from types import SimpleNamespace

import numpy as np
import xarray as xr
from scipy.integrate import trapezoid

from analytic.params import RotorBodyParameters
from analytic.stability import modes
from comparisons.report.claims import Claim
from comparisons.report.figures._style import colours, outside_legend, two_way
from comparisons.report.figures._sweep import Sweep, align

NAME = "fig5-7"
SWEPT = ("interblade_stiffness",)
"""The dimensions along which the curves are tracked sweeps (tests/test_report.py)."""
TITLE = "Figs. 5-7: frequencies and dampings with omega_h, ground contact, hover trim"
LABELS = (
    "lag collective",
    "lag regressive",
    "lag progressive",
    "flap collective",
    "flap regressive",
    "flap progressive",
    "body pitch",
    "body roll",
)
DESCRIPTIONS = {
    "frequency": ("fixed-frame frequency of the mode", "per rev"),
    "real_part": ("real part of the characteristic exponent (> 0 unstable)", "per rev"),
    "lag_regressive_real_damped": ("lag regressive Re s, zeta_IB = 4 %, 100 %", "per rev"),
    "lag_regressive_real_undamped": ("lag regressive Re s, zeta_IB = 0, 100 %", "per rev"),
}
"""long_name and units of the dataset's names (:mod:`comparisons.report.figures._describe`)."""


def _ground_modes(base: RotorBodyParameters, stiffness: float):
    return modes(base.replace(interblade_stiffness=float(stiffness)), "ground")


def _sweep(base: RotorBodyParameters, stiffness: np.ndarray) -> Sweep:
    return Sweep(partial(_ground_modes, base), stiffness, "fig5-7 sweep", labels=LABELS)


def _threshold(base: RotorBodyParameters, low=0.0, high=0.6, tol=1e-4) -> float:
    def real(w):
        return modes(base.replace(interblade_stiffness=w), "ground")["lag regressive"].real

    while high - low > tol:
        mid = 0.5 * (low + high)
        low, high = (mid, high) if real(mid) > 0 else (low, mid)
    return high


def _onset_speed(base: RotorBodyParameters, low=0.9, high=1.0, tol=1e-3) -> float:
    """The lowest rotor speed with the lag regressive mode unstable at omega_h = 0."""

    def real(speed):
        return modes(base.replace(rotor_speed=speed), "ground")["lag regressive"].real

    while high - low > tol:
        mid = 0.5 * (low + high)
        low, high = (low, mid) if real(mid) > 0 else (mid, high)
    return high


def compute(params: RotorBodyParameters, quick: bool = False) -> xr.Dataset:
    speeds = np.array([0.9, 1.0]) if quick else np.array([0.7, 0.8, 0.9, 1.0, 1.1])
    grid = np.linspace(0.0, 2.0, 11 if quick else 41)
    sweeps = [_sweep(params.replace(rotor_speed=float(speed)), grid) for speed in speeds]
    damped = _sweep(params.replace(interblade_damping=0.04), grid)
    stiffness = align([*sweeps, damped])
    frequency = np.zeros((speeds.size, stiffness.size, len(LABELS)))
    real = np.zeros_like(frequency)
    for i, tracked in enumerate(sweeps):
        for j, label in enumerate(LABELS):
            frequency[i, :, j] = tracked.frequency(label)
            real[i, :, j] = tracked.real(label)
    return xr.Dataset(
        {
            "frequency": (("rotor_speed", "interblade_stiffness", "mode"), frequency),
            "real_part": (("rotor_speed", "interblade_stiffness", "mode"), real),
            "lag_regressive_real_damped": (
                ("interblade_stiffness",),
                damped.real("lag regressive"),
            ),
            "lag_regressive_real_undamped": (
                ("interblade_stiffness",),
                real[list(speeds).index(1.0), :, LABELS.index("lag regressive")],
            ),
        },
        coords={"rotor_speed": speeds, "interblade_stiffness": stiffness, "mode": list(LABELS)},
        attrs={
            "parameters": json.dumps(params.as_dict()),
            "condition": "ground",
            "threshold": _threshold(params),
            "threshold_damped": _threshold(params.replace(interblade_damping=0.04)),
            "band_onset_speed": _onset_speed(params),
            "units": "frequencies fixed-frame per rev; real part of the exponent per rev",
        },
    )


def plot(ds: xr.Dataset):
    """Fig. 5 at every rotor speed (a panel each, colour the mode); Figs. 6 and 7a-b with colour
    the rotor speed and line style the mode; Fig. 7c; legends outside the axes."""
    import matplotlib.pyplot as plt

    speeds = list(ds.rotor_speed.values)
    top = [f"f{k}" for k in range(len(speeds))]
    fig, axes = plt.subplot_mosaic(
        [top, ["fig6"] * len(speeds), ["fig7ab"] * len(speeds), ["fig7c"] * len(speeds)],
        figsize=(11, 14),
        constrained_layout=True,
        height_ratios=(1.0, 1.1, 1.1, 0.9),
    )
    w = ds.interblade_stiffness.values
    palette = colours(len(LABELS), ordered=False)
    for k, speed in enumerate(speeds):
        ax = axes[f"f{k}"]
        for label, colour in zip(LABELS, palette, strict=True):
            ax.plot(
                w, ds["frequency"].sel(rotor_speed=speed, mode=label), color=colour, label=label
            )
        ax.set_title(f"Fig. 5: frequencies, {speed:.0%}", fontsize="small")
        ax.set_ylabel("frequency (per rev)", fontsize="small")
    outside_legend(axes[f"f{len(speeds) - 1}"])
    names = [f"{s:.0%}" for s in speeds]
    for key, labels, title in (
        (
            "fig6",
            ("lag collective", "lag progressive", "body roll"),
            "Fig. 6: lag collective, lag progressive, body roll",
        ),
        ("fig7ab", ("lag regressive", "body pitch"), "Fig. 7a-b: lag regressive and body pitch"),
    ):
        curves = {
            (f"{s:.0%}", label): ds["real_part"].sel(rotor_speed=s, mode=label)
            for s in speeds
            for label in labels
        }
        two_way(axes[key], w, curves, names, list(labels), "rotor speed", "mode")
        axes[key].set_title(title + " (C_T = 0.008 at each speed)", fontsize="medium")
        axes[key].set_ylabel("Re s (per rev, > 0 unstable)")
        axes[key].axhline(0.0, color="k", lw=0.6)
    axes["fig7ab"].axvline(ds.attrs["threshold"], color="tab:red", ls="--", lw=0.8)
    axes["fig7ab"].annotate(
        f"threshold {ds.attrs['threshold']:.3f} (paper ~0.38)",
        (ds.attrs["threshold"], 0.0),
        xytext=(5, 8),
        textcoords="offset points",
        fontsize="x-small",
        color="tab:red",
    )
    ax = axes["fig7c"]
    ax.plot(w, ds.lag_regressive_real_undamped, label="zeta_IB = 0")
    ax.plot(w, ds.lag_regressive_real_damped, "--", label="zeta_IB = 4 %")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_title("Fig. 7c: lag regressive, interblade damping, 100 %", fontsize="medium")
    ax.set_ylabel("Re s (per rev, > 0 unstable)")
    outside_legend(ax)
    for key, ax in axes.items():
        long = not key.startswith("f") or key.startswith("fig")
        ax.set_xlabel(
            "interblade stiffness omega_h (per rev)" if long else "omega_h (per rev)",
            fontsize="small",
        )
    fig.suptitle(TITLE, fontsize="medium")
    return fig


def _peak(ds: xr.Dataset, speed: float) -> float:
    return float(ds["real_part"].sel(rotor_speed=speed, mode="lag regressive").max())


def claims(ds: xr.Dataset) -> list[Claim]:
    m = _measures(ds)
    return [*_claims_1(ds, m), *_claims_2(ds, m), *_claims_more(ds, m)]


def _measures(ds: xr.Dataset) -> SimpleNamespace:
    """The quantities the claims read from the dataset."""
    at_100 = ds.sel(rotor_speed=1.0)
    lag_reg = at_100["real_part"].sel(mode="lag regressive").values
    w = ds.interblade_stiffness.values
    threshold = ds.attrs["threshold"]
    spans = {
        label: float(np.ptp(at_100["real_part"].sel(mode=label).values))
        for label in ("lag collective", "lag regressive", "lag progressive")
    }
    below = [s for s in ds.rotor_speed.values if s < 1.0]
    above = [s for s in ds.rotor_speed.values if s > 1.0]
    stable_below = all(_peak(ds, s) < 0 for s in below)
    stable_above = all(_peak(ds, s) < 0 for s in above)
    beyond = lag_reg[w > 0.38]
    peaks = [
        k
        for k in range(1, beyond.size - 1)
        if beyond[k] >= beyond[k - 1]
        and beyond[k] > beyond[k + 1]
        and beyond[k] - beyond[k + 1 :].min() > 0.1 * abs(beyond[k])
    ]
    interior = bool(peaks)
    peak = peaks[0] if peaks else int(np.argmax(beyond))
    pitch = {
        s: float(ds["real_part"].sel(rotor_speed=s, mode="body pitch").max())
        for s in ds.rotor_speed.values
    }
    roll = at_100["real_part"].sel(mode="body roll")
    roll_0, roll_08 = (
        float(roll.isel(interblade_stiffness=0)),  # the first point, omega_h = 0
        float(roll.interp(interblade_stiffness=0.8)),
    )
    pitch_100 = at_100["real_part"].sel(mode="body pitch").values
    pitch_rest = float(np.median(pitch_100[w >= 0.38]))
    extreme = pitch_100[0] <= pitch_100.min() and pitch_100[0] < 5.0 * pitch_rest
    gap = np.abs(
        at_100["frequency"].sel(mode="lag regressive").values
        - at_100["frequency"].sel(mode="body pitch").values
    )
    inside = w < 0.3
    coalesced = inside & (gap < 0.05)
    last = float(w[coalesced].max()) if coalesced.any() else 0.0
    all_inside = bool(coalesced[inside].all())
    apart = float(gap[(w >= 0.38) & (w <= 1.5)].min())
    return SimpleNamespace(**{k: v for k, v in locals().items() if k != "ds"})


def _claims_1(ds: xr.Dataset, m: SimpleNamespace) -> list[Claim]:
    """The threshold, collective and damper rows at 100 %."""
    return [
        Claim(
            "At 100 % rotor speed the lag regressive mode is highly unstable at omega_h = 0 and "
            "stable above omega_h of about 0.38",
            "Fig. 7a",
            "lag regressive Re s at omega_h = 0; stability threshold (bisection)",
            f"Re s = {m.lag_reg[0]:+.4f} per rev; stable for omega_h > {m.threshold:.3f}",
            "partly"
            if m.lag_reg[0] > 0 and np.all(m.lag_reg[m.w > 0.38] < 0)
            else "not reproduced",
            "unstable at 0 and stable above 0.38 as stated, but the threshold is "
            f"{m.threshold:.3f}: not the ordering (exact 0.266), nor the inflow (momentum "
            "inflow 0.251), nor an "
            "omega_h scaling; it moves with the fuselage inertias (I_yy x0.5: 0.300), which the "
            "paper may define with the rotor (docs/flight.md)",
            source=(
                "real_part[mode=lag regressive, rotor_speed=1] at the first interblade_stiffness; "
                "attribute threshold"
            ),
        ),
        Claim(
            "The collective mode damping is least influenced by the variation of omega_h",
            "Fig. 6",
            "range of Re s over omega_h = 0..2 at 100 %",
            ", ".join(f"{k} {v:.4f}" for k, v in m.spans.items()),
            "reproduced"
            if m.spans["lag collective"]
            < min(m.spans["lag regressive"], m.spans["lag progressive"])
            else "not reproduced",
            source=(
                "real_part[rotor_speed=1, mode=lag collective/regressive/progressive]: range over "
                "interblade_stiffness"
            ),
        ),
        Claim(
            "With zeta_IB = 4 % the lag regressive mode becomes stable at a lower omega_h",
            "Fig. 7c",
            "stability threshold with zeta_IB = 0 and 4 %",
            f"{m.threshold:.3f} and {ds.attrs['threshold_damped']:.3f}",
            "reproduced" if ds.attrs["threshold_damped"] < m.threshold else "not reproduced",
            source=(
                "attributes threshold and threshold_damped (bisection); lag_regressive_real_damped"
            ),
        ),
    ]


def _claims_2(ds: xr.Dataset, m: SimpleNamespace) -> list[Claim]:
    """The body and coupling rows at 100 % and over the rotor speeds."""
    return [
        Claim(
            "At omega_h = 0 (100 %) the body pitch mode is extremely stable, in contrast to the "
            "lag regressive mode",
            "Fig. 7b",
            "body pitch Re s at omega_h = 0 and its median over omega_h >= 0.38 (100 %)",
            f"{m.pitch_100[0]:+.4f} and {m.pitch_rest:+.4f} per rev",
            "reproduced" if m.extreme else "not reproduced",
            "" if m.extreme else "the pitch mode is not most damped at omega_h = 0",
            source=(
                "real_part[mode=body pitch, rotor_speed=1]: first interblade_stiffness and median "
                "over >= 0.38"
            ),
        ),
        Claim(
            "The lag regressive mode can couple intensely with the body pitch mode for "
            "0 < omega_h < 0.3",
            "Fig. 5",
            "fixed-frame frequency gap, lag regressive to body pitch, at each omega_h < 0.3; "
            "the largest omega_h with the two coalesced (gap < 0.05 per rev); the smallest gap "
            "for 0.38 <= omega_h <= 1.5 (100 %)",
            ", ".join(
                f"{x:g}: {g:.3f}" for x, g in zip(m.w[m.inside], m.gap[m.inside], strict=True)
            )
            + f"; coalesced up to omega_h {m.last:g}; apart >= {m.apart:.3f} per rev",
            "reproduced"
            if m.all_inside and m.apart > 0.05
            else ("partly" if m.last >= 0.15 and m.apart > 0.05 else "not reproduced"),
            ""
            if m.all_inside
            else f"coalesced up to omega_h = {m.last:g} and separating beyond: the coupling "
            f"region ends near this model's stability threshold {m.threshold:.3f} (paper 0.38; "
            "see the Fig. 7a row)",
            source=(
                "frequency[rotor_speed=1, mode=lag regressive] minus frequency[mode=body pitch] "
                "over interblade_stiffness"
            ),
        ),
        Claim(
            "Beyond omega_h = 0.38 the lag regressive damping decreases up to a certain omega_h "
            "and then increases (coupling with the flap regressive mode)",
            "Fig. 7a",
            "lag regressive Re s over omega_h > 0.38 at 100 %: a local maximum (least damped) "
            "inside the range, followed by a fall (damping rising again)",
            f"least damped Re s {float(m.beyond[m.peak]):+.4f} at omega_h "
            f"{float(m.w[m.w > 0.38][m.peak]):.2f}, then down to "
            f"{float(m.beyond[m.peak :].min()):+.4f}",
            "reproduced" if m.interior else "not reproduced",
            "" if m.interior else "the damping does not dip inside the range here",
            source=(
                "real_part[mode=lag regressive, rotor_speed=1] over interblade_stiffness > 0.38: "
                "local maxima"
            ),
        ),
        Claim(
            "The body pitch mode is stable at all rotor speeds throughout the range of omega_h",
            "Fig. 7b",
            "max body pitch Re s over omega_h at each rotor speed",
            ", ".join(f"{s:.0%}: {v:+.4f}" for s, v in m.pitch.items()),
            "reproduced" if all(v < 0 for v in m.pitch.values()) else "not reproduced",
            ""
            if all(v < 0 for v in m.pitch.values())
            else "the pitch branch takes the unstable coalescence where labels swap",
            source="real_part[mode=body pitch]: max over interblade_stiffness per rotor_speed",
        ),
        Claim(
            "The body roll damping increases steeply for 0 < omega_h < 0.8",
            "Fig. 6",
            "body roll Re s at omega_h = 0 and 0.8 (100 %)",
            f"{m.roll_0:+.4f} and {m.roll_08:+.4f}",
            "reproduced" if m.roll_08 < m.roll_0 else "not reproduced",
            "" if m.roll_08 < m.roll_0 else "the roll damping does not increase here",
            source=(
                "real_part[mode=body roll, rotor_speed=1] at interblade_stiffness 0 and "
                "interpolated at 0.8"
            ),
        ),
    ]


def _claims_more(ds: xr.Dataset, m: SimpleNamespace) -> list[Claim]:
    """The rotor-speed row (when the sweep has other speeds than 100 %)."""
    rows = []
    if m.below or m.above:
        onset = ds.attrs["band_onset_speed"]
        verdict = (
            "reproduced"
            if m.stable_below and m.stable_above
            else ("partly" if m.stable_below else "not reproduced")
        )
        rows.append(
            Claim(
                "The lag regressive mode is stable at all rotor speeds for all omega_h except "
                "at 100 %",
                "Fig. 7a",
                "max lag regressive Re s over omega_h at each rotor speed other than 100 %",
                ", ".join(f"{s:.0%}: {_peak(ds, s):+.4f}" for s in (*m.below, *m.above)),
                verdict,
                ""
                if verdict == "reproduced"
                else f"stable below 100 %; the paper does not list its rotor speeds, and here "
                f"the ground-resonance band at omega_h = 0 opens at {onset:.1%} and extends "
                "above 100 %, so speeds above 100 % are unstable at low omega_h",
                source=(
                    "real_part[mode=lag regressive]: max over interblade_stiffness per "
                    "rotor_speed; attribute band_onset_speed"
                ),
            )
        )
    if len(ds.rotor_speed) > 1:
        rows.append(_collective_trend(ds))
    return rows


def _collective_trend(ds: xr.Dataset) -> Claim:
    """The paper (Figs. 5-7): the collective mode damping increases with rotor speed; C_T is
    held at the actual rotor speed (CONVENTIONS.md), else the trend reverses."""
    speeds = ds.rotor_speed.values
    real = ds["real_part"].sel(mode="lag collective")  # (rotor_speed, interblade_stiffness)
    w = ds.interblade_stiffness.values  # the sweep's values are not evenly spaced
    mean = trapezoid(real.values, w, axis=-1) / (w[-1] - w[0])
    rising = bool(np.all(np.diff(real.values, axis=0) < 0.0))  # at every omega_h
    return Claim(
        "The collective mode damping increases with rotor speed",
        "Figs. 6-7",
        "lag collective Re s (its mean over omega_h, trapezoidal) at each rotor speed; "
        "C_T = 0.008 at the actual speed",
        ", ".join(f"{s:.0%}: {v:+.4f}" for s, v in zip(speeds, mean, strict=True)),
        "reproduced" if rising else "not reproduced",
        ""
        if rising
        else "the lag collective real part does not fall with rotor speed at every omega_h",
        source=(
            "real_part[mode=lag collective]: per rotor_speed at every interblade_stiffness, and "
            "its mean"
        ),
    )
