"""The paper's Figs. 5, 6 and 7: frequencies and dampings vs omega_h in ground contact.

Baseline (Table 1: Nb = 3, omega_xi0 = 0.35, omega_p = 0.7, omega_r = 0.8, C_T = 0.008, the
3-state Peters-He inflow), about the hover trim in ground contact, swept over the interblade
stiffness omega_h at several rotor speeds (70 to 110 %: the paper does not list its speeds;
100 % is its unstable one) and, for Fig. 7c, with zeta_IB = 4 % at 100 %. Each sweep
is tracked (:mod:`rotorbody.stability.tracking`, from omega_h = 1 both ways:
:mod:`rotorbody.report.figures._sweep`); the stability threshold at 100 % is refined by
bisection on the lag regressive real part, not read off the grid.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np
import xarray as xr
from scipy.integrate import trapezoid
from scipy.signal import find_peaks

from rotorbody.aero.aeroelastic_system import aeroelastic_system
from rotorbody.analysis import modes
from rotorbody.model.params import RotorBodyParameters
from rotorbody.report.claims import Claim, Part, part
from rotorbody.report.figures._style import colours, outside_legend, segmented, two_way
from rotorbody.report.figures._sweep import Sweep, align, content_labels, curve_arrays
from rotorbody.stability.aeroelastic_modes import hover_modes
from rotorbody.stability.labels import GROUND_RESONANCE
from rotorbody.trim.hover import hover_trim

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
"""long_name and units of the dataset's names (:mod:`rotorbody.report.figures._describe`)."""


def _ground_modes(base: RotorBodyParameters, stiffness: float, start=None):
    return modes(base.replace(interblade_stiffness=float(stiffness)), "ground", start=start)


def _sweep(base: RotorBodyParameters, stiffness: np.ndarray) -> Sweep:
    return Sweep(partial(_ground_modes, base), stiffness, "fig5-7 sweep", labels=LABELS)


def _least_stable(params: RotorBodyParameters, ordering: str, inflow: str) -> float:
    """Re s of the least stable of the lag regressive and body modes about the hover trim in
    ground contact, with the 3-state Peters-He inflow (the paper's) or the momentum inflow
    held in the perturbation (``inflow`` "uniform", the cross-model section's)."""
    if inflow == "peters-he":
        found = modes(params, "ground", ordering=ordering)
    else:
        system = aeroelastic_system(params, "ground", ordering=ordering, inflow=inflow)
        found = hover_modes(system, hover_trim(system))
    return found.least_stable(*GROUND_RESONANCE)


def _threshold(
    base: RotorBodyParameters,
    low=0.0,
    high=0.6,
    tol=1e-4,
    ordering: str = "eps2",
    inflow: str = "peters-he",
) -> float:
    def real(w):
        return _least_stable(base.replace(interblade_stiffness=w), ordering, inflow)

    while high - low > tol:
        mid = 0.5 * (low + high)
        low, high = (mid, high) if real(mid) > 0 else (low, mid)
    return high


def _onset_speed(base: RotorBodyParameters, low=0.9, high=1.0, tol=1e-3) -> float:
    """The lowest rotor speed with the lag regressive mode unstable at omega_h = 0."""

    def real(speed):
        return modes(base.replace(rotor_speed=speed), "ground").least_stable(*GROUND_RESONANCE)

    while high - low > tol:
        mid = 0.5 * (low + high)
        low, high = (low, mid) if real(mid) > 0 else (mid, high)
    return high


def compute(params: RotorBodyParameters, quick: bool = False) -> xr.Dataset:
    speeds = np.array([0.9, 1.0]) if quick else np.array([0.7, 0.8, 0.9, 1.0, 1.1])
    # quick: a step of 0.1; both to 2.2, past the paper's 2, where the body pitch mode's
    # damping falls again after its rise near 1.8-1.95 (Fig. 7b's row): each claim stands
    # with any one point dropped (tests/test_report.py)
    grid = np.linspace(0.0, 2.2, 23 if quick else 45)
    sweeps = [_sweep(params.replace(rotor_speed=float(speed)), grid) for speed in speeds]
    damped = _sweep(params.replace(interblade_damping=0.04), grid)
    stiffness = align([*sweeps, damped])
    contents = content_labels([*sweeps, damped])
    arrays = [curve_arrays(tracked, LABELS, contents) for tracked in sweeps]
    lag = curve_arrays(damped, ("lag regressive",), contents)
    at_100 = arrays[list(speeds).index(1.0)]
    column = LABELS.index("lag regressive")
    dims = ("rotor_speed", "interblade_stiffness", "mode")
    stacked = {a: np.array([getattr(x, a) for x in arrays]) for a in ("segment", "content")}
    data: dict[str, Any] = {}
    for name, values, segment, content, label in (
        (
            "frequency",
            np.array([x.frequency for x in arrays]),
            stacked["segment"],
            stacked["content"],
            None,
        ),
        (
            "real_part",
            np.array([x.real for x in arrays]),
            stacked["segment"],
            stacked["content"],
            None,
        ),
        (
            "lag_regressive_real_damped",
            lag.real[:, 0],
            lag.segment[:, 0],
            lag.content[:, 0],
            "lag regressive",
        ),
        (
            "lag_regressive_real_undamped",
            at_100.real[:, column],
            at_100.segment[:, column],
            at_100.content[:, column],
            "lag regressive",
        ),
    ):
        own = dims if label is None else ("interblade_stiffness",)
        attrs = {"label_dimension": "mode"} if label is None else {"label": label}
        data[name] = (own, values)
        data[f"{name}_segment"] = (own, segment)
        data[f"{name}_content"] = ((*own, "content"), content, attrs)
    return xr.Dataset(
        data,
        coords={
            "rotor_speed": speeds,
            "interblade_stiffness": stiffness,
            "mode": list(LABELS),
            "content": contents,
        },
        attrs={
            "parameters": json.dumps(params.as_dict()),
            "condition": "ground",
            "threshold": _threshold(params),
            "threshold_damped": _threshold(params.replace(interblade_damping=0.04)),
            # what the threshold does not depend on, and what it does (Fig. 7a's explanation)
            "threshold_exact": _threshold(params, ordering="exact"),
            "threshold_momentum_inflow": _threshold(params, inflow="uniform"),
            "threshold_half_pitch_inertia": _threshold(
                params.replace(pitch_inertia=0.5 * params.pitch_inertia)
            ),
            "threshold_double_pitch_inertia": _threshold(
                params.replace(pitch_inertia=2.0 * params.pitch_inertia)
            ),
            "band_onset_speed": _onset_speed(params),
            "units": "frequencies fixed-frame per rev; real part of the exponent per rev",
        },
    )


def plot(ds: xr.Dataset):
    """Fig. 5 at every rotor speed (a panel each, colour the mode); Figs. 6 and 7a-b with colour
    the rotor speed and line style the mode; Fig. 7c; legends outside the axes."""
    import matplotlib.pyplot as plt

    speeds = list(ds.rotor_speed.values)
    top: list[Any] = [f"f{k}" for k in range(len(speeds))]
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
            pick = dict(rotor_speed=speed, mode=label)
            segmented(
                ax,
                w,
                ds["frequency"].sel(pick),
                ds["frequency_segment"].sel(pick),
                color=colour,
                label=label,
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
        segments = {
            (f"{s:.0%}", label): ds["real_part_segment"].sel(rotor_speed=s, mode=label)
            for s in speeds
            for label in labels
        }
        two_way(axes[key], w, curves, names, list(labels), "rotor speed", "mode", segments=segments)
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
    _fig7c(ds, axes["fig7c"], w)
    for key, ax in axes.items():
        long = not key.startswith("f") or key.startswith("fig")
        ax.set_xlabel(
            "interblade stiffness omega_h (per rev)" if long else "omega_h (per rev)",
            fontsize="small",
        )
    fig.suptitle(TITLE, fontsize="medium")
    return fig


def _fig7c(ds: xr.Dataset, ax, w) -> None:
    """Fig. 7c: the lag regressive Re s at 100 % with and without the interblade damper, and
    both stability thresholds."""
    for name, style, label, threshold in (
        ("lag_regressive_real_undamped", "-", "zeta_IB = 0", "threshold"),
        ("lag_regressive_real_damped", "--", "zeta_IB = 4 %", "threshold_damped"),
    ):
        segmented(ax, w, ds[name], ds[f"{name}_segment"], linestyle=style, label=label)
        ax.axvline(ds.attrs[threshold], color="tab:red", ls=style, lw=0.7)
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_title(
        "Fig. 7c: lag regressive, interblade damping, 100 % (red: stability thresholds)",
        fontsize="medium",
    )
    ax.set_ylabel("Re s (per rev, > 0 unstable)")
    outside_legend(ax)


# The claims' tolerances, each with its source; tests/test_claims_ground.py moves each row's
# values across its tolerance and sees the verdict change.
PAPER_THRESHOLD = 0.38
"""The paper's Fig. 7a threshold: "stable above omega_h of about 0.38" (100 % rotor speed)."""
ABOUT = 0.05
"""omega_h tolerance of the paper's "about 0.38": its Fig. 7a read to a fortieth of the 0-2
axis (the full report's grid step)."""
REGION = 0.2
"""Half-width in omega_h of the paper's "in the region of omega_h = 1.8": a tenth of the 0-2
sweep, twice the gap between the paper's threshold and this model's (0.38 against 0.277)."""
COALESCED = 0.05
"""Frequency gap (per rev) below which two modes count as coalesced: a fourteenth of the
coalescing modes' 0.7 per rev; measured 0.011-0.019 in the ground-resonance band, >= 0.17
outside it."""
VISIBLE = 0.1
"""An extremum of a damping curve counts when Re s changes by more than this share of ``|Re s|``
at it, on each side (a dip a tenth of the damping deep)."""
TRACE = 0.01
"""Two Re s curves differ at a point when they differ by more than this share of the undamped
curve's range over the sweep (about a line width in the figure)."""
SHIFT = 0.025
"""A feature's move along omega_h counts when larger than half the full report's grid step."""
BISECTION = 1e-4
"""The thresholds' bisection tolerance in omega_h (:func:`_threshold`)."""
EXTREMELY = 5.0
"""Fig. 7b "extremely stable" at omega_h = 0: a decay rate at least five times the pitch
mode's median over omega_h >= 0.38, away from the coupling (measured 19)."""


def _yes(holds) -> str:
    return "yes" if holds else "no"


def _at(ds: xr.Dataset, mode: str, name: str = "real_part", speed: float = 1.0) -> np.ndarray:
    """A tracked curve at one rotor speed (NaN where broken)."""
    return ds[name].sel(rotor_speed=speed, mode=mode).values


def _peak(ds: xr.Dataset, speed: float) -> float:
    """The largest drawn lag regressive Re s at one rotor speed (NaN: the curve is all broken)."""
    values = _at(ds, "lag regressive", speed=speed)
    return float(np.nanmax(values)) if np.isfinite(values).any() else np.nan


@dataclass(frozen=True)
class Extremum:
    """An extremum of a damping curve (:func:`_extremum`).

    Attributes
    ----------
    at : float
        omega_h, the vertex of a parabola through the extremum and its neighbours.
    value : float
        Re s there.
    rise, fall : float
        How far Re s moves towards the extremum from the lowest point on its left, and away
        from it to the lowest point on its right, in the extremum's direction.
    extent : tuple of float
        The omega_h on each side where the curve has moved half of that side's rise or fall:
        the half-height width, each side to its own base, as the dips are lopsided.
    """

    at: float
    value: float
    rise: float
    fall: float
    extent: tuple[float, float]


def _extremum(w: np.ndarray, y: np.ndarray, kind: str = "max", mask=None) -> Extremum | None:
    """The most prominent interior local maximum (``kind="max"``, a dip in the damping) or
    minimum (``"min"``, a peak in the damping) of ``y`` over its drawn points in ``mask``.

    Parameters
    ----------
    w, y : numpy.ndarray
        omega_h and Re s along the sweep; NaN points (broken curve) are dropped, never read.
    kind : {"max", "min"}
        Which extremum of Re s.
    mask : numpy.ndarray of bool, optional
        The points to search.

    Returns
    -------
    Extremum or None
        None without an extremum.
    """
    keep = np.isfinite(y) if mask is None else np.isfinite(y) & mask
    x, v = w[keep], y[keep]
    s = v if kind == "max" else -v
    peaks, props = find_peaks(s, prominence=0.0)
    if peaks.size == 0:
        return None
    p = int(peaks[np.argmax(props["prominences"])])
    rise, fall = float(s[p] - s[:p].min()), float(s[p] - s[p + 1 :].min())
    curve = np.polyfit(x[p - 1 : p + 2], s[p - 1 : p + 2], 2)
    vertex = -curve[1] / (2.0 * curve[0]) if curve[0] < 0 else x[p]
    return Extremum(
        at=float(np.clip(vertex, x[p - 1], x[p + 1])),
        value=float(v[p]),
        rise=rise,
        fall=fall,
        extent=(
            _half_point(x[: p + 1][::-1], s[: p + 1][::-1], s[p] - 0.5 * rise),
            _half_point(x[p:], s[p:], s[p] - 0.5 * fall),
        ),
    )


def _half_point(x: np.ndarray, s: np.ndarray, level: float) -> float:
    """Where ``s``, walked from its first point, first falls to ``level`` (linearly between
    points; the last point if it never does)."""
    below = np.flatnonzero(s <= level)
    if below.size == 0:
        return float(x[-1])
    k = int(below[0])
    return float(x[k - 1] + (x[k] - x[k - 1]) * (s[k - 1] - level) / (s[k - 1] - s[k]))


def _nearest(w: np.ndarray, f1: np.ndarray, f2: np.ndarray, near: float) -> tuple[float, float]:
    """Where two frequency curves are nearest each other, over their common drawn points: the
    crossing nearest ``near`` (a sign change of ``f1 - f2`` between neighbours, placed
    linearly; gap 0), else the smallest gap. Returns (omega_h, gap per rev)."""
    keep = np.isfinite(f1) & np.isfinite(f2)
    x, d = w[keep], (f1 - f2)[keep]
    flips = np.flatnonzero(d[:-1] * d[1:] <= 0.0)
    if flips.size:
        at = x[flips] + (x[flips + 1] - x[flips]) * d[flips] / (d[flips] - d[flips + 1])
        return float(at[np.argmin(np.abs(at - near))]), 0.0
    k = int(np.argmin(np.abs(d)))
    return float(x[k]), float(abs(d[k]))


def _coupling_part(statement: str, w, extremum, f1, f2, names: str):
    """The part "the extremum is where two modes couple": their frequencies nearest each other
    (within :data:`COALESCED`) inside the extremum's extent."""
    if extremum is None:
        return part(statement, False, "no extremum to trace")
    at, gap = _nearest(w, f1, f2, extremum.at)
    low, high = extremum.extent
    holds = low <= at <= high and gap < COALESCED
    return part(
        statement,
        holds,
        f"{names} frequencies nearest at omega_h {at:.3f} (gap {gap:.3f} per rev, below "
        f"{COALESCED}), inside the extremum's extent {low:.2f}-{high:.2f}: {_yes(holds)}",
    )


def claims(ds: xr.Dataset) -> list[Claim]:
    """The rows of Figs. 5-7 (parts and tolerances: :mod:`rotorbody.report.claims`).

    Parameters
    ----------
    ds : xarray.Dataset
        The section's dataset (:func:`compute`).

    Returns
    -------
    list of Claim
        Each row graded from its parts (:meth:`rotorbody.report.claims.Claim.graded`).
    """
    rows = [
        _threshold_row(ds),
        _collective_row(ds),
        _damper_row(ds),
        _damper_beyond_row(ds),
        _pitch_extreme_row(ds),
        _coupling_row(ds),
        _flap_regressive_row(ds),
        _pitch_stable_row(ds),
        _pitch_coupling_row(ds),
        _roll_row(ds),
        _lag_progressive_row(ds),
    ]
    if len(ds.rotor_speed) > 1:
        rows += [_rotor_speed_row(ds), _collective_trend(ds)]
    return rows


def _threshold_row(ds: xr.Dataset) -> Claim:
    """Fig. 7a: unstable at omega_h = 0 (100 %), stable above about 0.38."""
    w = ds.interblade_stiffness.values
    lag = _at(ds, "lag regressive")
    beyond = lag[w > PAPER_THRESHOLD]
    decay = -float(np.nanmin(beyond))  # the mode's largest decay rate when stable
    worst = float(np.nanmax(beyond))
    threshold = float(ds.attrs["threshold"])
    start = float(lag[0])
    near = abs(threshold - PAPER_THRESHOLD) <= ABOUT
    return Claim.graded(
        "At 100 % rotor speed the lag regressive mode is highly unstable at omega_h = 0 and "
        "stable above omega_h of about 0.38",
        "Fig. 7a",
        "lag regressive Re s at omega_h = 0; stability threshold (bisection)",
        f"Re s = {start:+.4f} per rev; stable for omega_h > {threshold:.3f}",
        [
            part(
                "highly unstable at omega_h = 0",
                None if np.isnan(start) else start > decay,
                "the curve is broken at omega_h = 0"
                if np.isnan(start)
                else f"Re s = {start:+.4f} per rev above the mode's largest decay rate once "
                f"stable (omega_h > 0.38), {decay:.4f}: {_yes(start > decay)}",
            ),
            part(
                "stable above omega_h = 0.38",
                worst < 0.0,
                f"largest Re s over the drawn omega_h > 0.38 = {worst:+.4f} < 0: {_yes(worst < 0)}",
            ),
            part(
                "the threshold about 0.38",
                near,
                f"threshold {threshold:.3f} within {ABOUT} of 0.38: {_yes(near)}",
            ),
        ],
        "" if near else _threshold_explanation(ds),
        source=(
            "real_part[mode=lag regressive, rotor_speed=1] at the first interblade_stiffness and "
            "over > 0.38; attribute threshold"
        ),
    )


def _threshold_explanation(ds: xr.Dataset) -> str:
    """Why the threshold is not the paper's, from the thresholds of the variants that
    :func:`compute` bisects: whether the exact ordering or the momentum inflow would bring it
    within :data:`ABOUT` of the paper's, and how far the fuselage pitch inertia moves it."""
    a = ds.attrs
    threshold = float(a["threshold"])
    variants = {
        "the exact ordering": float(a["threshold_exact"]),
        "a momentum inflow held constant instead of the dynamic wake": float(
            a["threshold_momentum_inflow"]
        ),
    }
    half, double = (
        float(a["threshold_half_pitch_inertia"]),
        float(a["threshold_double_pitch_inertia"]),
    )
    far = {k: v for k, v in variants.items() if abs(v - PAPER_THRESHOLD) > ABOUT}
    near = {k: v for k, v in variants.items() if abs(v - PAPER_THRESHOLD) <= ABOUT}
    within = f"within {ABOUT} of {PAPER_THRESHOLD}"
    text = [
        f"the threshold is {threshold:.3f} (bisection on the least stable of the lag "
        "regressive and body modes)"
    ]
    if far:
        text.append(
            ("no variant tried comes " if not near else "not ")
            + f"{within}: "
            + " and ".join(f"{k} gives {v:.3f}" for k, v in far.items())
        )
    if near:
        text.append(" and ".join(f"{k} gives {v:.3f}, {within}" for k, v in near.items()))
    move = max(abs(half - threshold), abs(double - threshold))
    text.append(
        "the fuselage pitch inertia, which the paper's Table 1 may give with the rotor "
        f"included, moves it by up to {move:.2f} ({half:.3f} with I_yy halved, {double:.3f} "
        "doubled)"
    )
    return "; ".join(text)


def _collective_row(ds: xr.Dataset) -> Claim:
    """Fig. 6: the lag collective damping varies least with omega_h."""
    spans = {}
    for label in ("lag collective", "lag regressive", "lag progressive"):
        values = _at(ds, label)
        spans[label] = float(np.nanmax(values) - np.nanmin(values))
    least = spans["lag collective"] < min(spans["lag regressive"], spans["lag progressive"])
    return Claim.graded(
        "The collective mode damping is least influenced by the variation of omega_h",
        "Fig. 6",
        "range of Re s over omega_h = 0..2 at 100 %",
        ", ".join(f"{k} {v:.4f}" for k, v in spans.items()),
        [
            part(
                "least influenced by omega_h",
                least,
                f"lag collective range {spans['lag collective']:.4f} below the regressive's "
                f"{spans['lag regressive']:.4f} and the progressive's "
                f"{spans['lag progressive']:.4f} per rev: {_yes(least)}",
            )
        ],
        source=(
            "real_part[rotor_speed=1, mode=lag collective/regressive/progressive]: range over "
            "the drawn interblade_stiffness"
        ),
    )


def _damper_curves(ds: xr.Dataset):
    """omega_h, the 4 % and 0 % lag regressive Re s, where both are drawn, and the
    :data:`TRACE` tolerance (per rev)."""
    damped = ds.lag_regressive_real_damped.values
    undamped = ds.lag_regressive_real_undamped.values
    both = np.isfinite(damped) & np.isfinite(undamped)
    tol = TRACE * float(np.nanmax(undamped) - np.nanmin(undamped))
    return ds.interblade_stiffness.values, damped, undamped, both, tol


def _damper_row(ds: xr.Dataset) -> Claim:
    """Fig. 7c: the damper shifts the trend bodily upward and to the left, so the mode becomes
    stable at a lower omega_h (each graded; the region above 0.38 is its own row)."""
    w, damped, undamped, both, tol = _damper_curves(ds)
    t0, t4 = float(ds.attrs["threshold"]), float(ds.attrs["threshold_damped"])
    diff = np.where(both, damped - undamped, -np.inf)
    k = int(np.argmax(diff))
    upward = diff[k] <= tol and t4 <= t0 + BISECTION
    hump = (w > 0.38) & (w < 1.6)  # the least-damped hump near 1.15, short of the rise near 2
    before, after = (_extremum(w, curve, "max", hump) for curve in (undamped, damped))
    moved = None if before is None or after is None else after.at - before.at
    lower = t4 < t0 - BISECTION
    return Claim.graded(
        "With zeta_IB = 4 % the lag regressive mode becomes stable at a lower omega_h",
        "Fig. 7c",
        "stability threshold with zeta_IB = 0 and 4 %; lag regressive Re s with and without "
        "the damper (100 %)",
        f"{t0:.3f} and {t4:.3f}",
        [
            part(
                "the damping trend shifts bodily upward",
                upward,
                f"largest damped minus undamped Re s {diff[k]:+.4f} per rev at omega_h "
                f"{w[k]:.3f} (tolerance {tol:.4f}, 1 % of the undamped range); "
                + (
                    f"the ground-resonance root unstable with the damper only between "
                    f"{t0:.3f} and {t4:.3f}"
                    if t4 > t0 + BISECTION
                    else f"no omega_h unstable with the damper only (thresholds {t0:.3f}, {t4:.3f})"
                )
                + f": {_yes(upward)}",
            ),
            part(
                "and toward the left",
                None if moved is None else moved < -SHIFT,
                "no least-damped peak in 0.38-1.6 to compare"
                if before is None or after is None or moved is None
                else f"least-damped peak in 0.38-1.6 at omega_h {after.at:.3f} with the "
                f"damper, {before.at:.3f} without: moved {moved:+.3f}, left by more than "
                f"{SHIFT}: {_yes(moved < -SHIFT)}",
            ),
            part(
                "stable at a lower omega_h",
                lower,
                f"threshold {t4:.4f} with zeta_IB = 4 % against {t0:.4f} without, lower by more "
                f"than the bisection tolerance {BISECTION:g}: {_yes(lower)}",
            ),
        ],
        ""
        if t4 <= t0
        else f"the damper raises the threshold: between {t0:.3f} and {t4:.3f} the unstable "
        "root is mostly body pitch (the threshold bisects the least stable of the lag "
        "regressive and body modes), and the interblade damper, acting on the lag motion, "
        "leaves it less damped (omega_h 0.26: Re s +0.0017 without, +0.0051 with); with no "
        "damping on the body (Table 1 gives none) damping on the rotor alone widens a "
        "ground-resonance band while it slows the growth in it (Coleman & Feingold, NACA "
        "Report 1351, 1958: stability needs damping in both rotor and body); the damper "
        "hardly moves the frequencies, so the couplings and the curve's features stay in place",
        source=(
            "attributes threshold and threshold_damped (bisection); lag_regressive_real_damped "
            "against lag_regressive_real_undamped over the drawn interblade_stiffness"
        ),
    )


def _damper_beyond_row(ds: xr.Dataset) -> Claim:
    """Fig. 7c: with the damper the lag regressive mode is better damped above 0.38."""
    w, damped, undamped, both, tol = _damper_curves(ds)
    pick = both & (w > 0.38)
    diff = (damped - undamped)[pick]
    holds = None if diff.size == 0 else bool(diff.max() < -tol)
    return Claim.graded(
        "With zeta_IB = 4 % the damping of the system is increased in the region of omega_h > 0.38",
        "Fig. 7c",
        "lag regressive Re s with zeta_IB = 4 % minus without, over omega_h > 0.38 (100 %)",
        "no point drawn in both"
        if diff.size == 0
        else f"{diff.min():+.4f} to {diff.max():+.4f} per rev at {diff.size} omega_h",
        [
            part(
                "increased damping for omega_h > 0.38",
                holds,
                "no omega_h > 0.38 drawn in both curves"
                if holds is None
                else f"damped minus undamped Re s at most {diff.max():+.4f} per rev, below "
                f"-{tol:.4f} (1 % of the undamped range) at every drawn omega_h > 0.38: "
                f"{_yes(holds)}",
            )
        ],
        source=(
            "lag_regressive_real_damped minus lag_regressive_real_undamped over "
            "interblade_stiffness > 0.38 (points drawn in both)"
        ),
    )


def _pitch_extreme_row(ds: xr.Dataset) -> Claim:
    """Fig. 7b: at omega_h = 0 (100 %) the pitch mode is extremely stable."""
    w = ds.interblade_stiffness.values
    pitch = _at(ds, "body pitch")
    start, lag = float(pitch[0]), float(_at(ds, "lag regressive")[0])
    rest = float(np.nanmedian(pitch[w >= 0.38]))
    broken = "the curve is broken at omega_h = 0"
    most = None if np.isnan(start) else start <= np.nanmin(pitch)
    extreme = None if np.isnan(start) else start < EXTREMELY * rest
    contrast = None if np.isnan(lag) else lag > 0.0
    return Claim.graded(
        "At omega_h = 0 (100 %) the body pitch mode is extremely stable, in contrast to the "
        "lag regressive mode",
        "Fig. 7b",
        "body pitch Re s at omega_h = 0 and its median over omega_h >= 0.38 (100 %)",
        f"{start:+.4f} and {rest:+.4f} per rev",
        [
            part(
                "the pitch mode most damped at omega_h = 0",
                most,
                broken
                if most is None
                else f"Re s = {start:+.4f} per rev, the curve's lowest "
                f"({float(np.nanmin(pitch)):+.4f}): {_yes(most)}",
            ),
            part(
                "extremely stable",
                extreme,
                broken
                if extreme is None
                else f"decay rate {-start:.4f} at least {EXTREMELY:g} times the median "
                f"{-rest:.4f} over "
                f"omega_h >= 0.38: {_yes(extreme)}",
            ),
            part(
                "in contrast to the lag regressive mode",
                contrast,
                "the lag regressive curve is broken at omega_h = 0"
                if contrast is None
                else f"lag regressive Re s = {lag:+.4f} > 0 there: {_yes(contrast)}",
            ),
        ],
        source=(
            "real_part[mode=body pitch, rotor_speed=1]: first interblade_stiffness, minimum and "
            "median over >= 0.38; real_part[mode=lag regressive] at the first"
        ),
    )


def _coupling_row(ds: xr.Dataset) -> Claim:
    """Fig. 5: lag regressive and body pitch coalesced for 0 < omega_h < 0.3 (100 %)."""
    w = ds.interblade_stiffness.values
    gap = np.abs(
        _at(ds, "lag regressive", "frequency") - _at(ds, "body pitch", "frequency")
    )  # NaN where either curve is broken
    inside = w < 0.3
    drawn = inside & np.isfinite(gap)
    coalesced = drawn & (gap < COALESCED)
    last = float(w[coalesced].max()) if coalesced.any() else 0.0
    middle = (w >= 0.38) & (w <= 1.5) & np.isfinite(gap)
    apart = float(gap[middle].min()) if middle.any() else np.nan
    listing = ", ".join(
        f"{x:g}: {g:.3f}" if np.isfinite(g) else f"{x:g}: broken"
        for x, g in zip(w[inside], gap[inside], strict=True)
    )
    every = bool(coalesced[drawn].all()) if drawn.any() else None
    confined = None if np.isnan(apart) else apart > COALESCED
    return Claim.graded(
        "The lag regressive mode can couple intensely with the body pitch mode for "
        "0 < omega_h < 0.3",
        "Fig. 5",
        "fixed-frame frequency gap, lag regressive to body pitch, at each omega_h < 0.3; "
        f"the largest omega_h with the two coalesced (gap < {COALESCED} per rev); the smallest "
        "gap for 0.38 <= omega_h <= 1.5 (100 %)",
        f"{listing}; coalesced up to omega_h {last:g}; apart >= {apart:.3f} per rev",
        [
            part(
                "coupled intensely for 0 < omega_h < 0.3",
                every,
                "no point drawn in both curves below 0.3"
                if every is None
                else f"gap below {COALESCED} per rev at every omega_h < 0.3 drawn in both "
                f"(broken points not read): {_yes(every)}",
            ),
            part(
                "(only there: apart for 0.38 <= omega_h <= 1.5)",
                confined,
                "no point drawn in both curves"
                if confined is None
                else f"smallest gap {apart:.3f} > {COALESCED} per rev: {_yes(confined)}",
            ),
        ],
        f"the coupling region ends near this model's stability threshold "
        f"{float(ds.attrs['threshold']):.3f} (paper 0.38; see the Fig. 7a row)",
        source=(
            "frequency[rotor_speed=1, mode=lag regressive] minus frequency[mode=body pitch] "
            "over the drawn interblade_stiffness"
        ),
    )


def _flap_regressive_row(ds: xr.Dataset) -> Claim:
    """Fig. 7a: beyond 0.38 the lag regressive damping dips (flap regressive coupling)."""
    w = ds.interblade_stiffness.values
    lag = _at(ds, "lag regressive")
    dip = _extremum(w, lag, "max", w > 0.38)
    tol = np.nan if dip is None else VISIBLE * abs(dip.value)
    none = "no interior local maximum of Re s beyond 0.38"
    return Claim.graded(
        "Beyond omega_h = 0.38 the lag regressive damping decreases up to a certain omega_h "
        "and then increases (coupling with the flap regressive mode)",
        "Fig. 7a",
        "lag regressive Re s over omega_h > 0.38 at 100 %: a local maximum (least damped) "
        "inside the range, the rise to it and the fall after it; where the lag and flap "
        "regressive frequencies are nearest",
        none
        if dip is None
        else f"least damped Re s {dip.value:+.4f} at omega_h {dip.at:.2f}: up by "
        f"{dip.rise:.4f} before, down by {dip.fall:.4f} after",
        [
            *_turn_parts(
                dip,
                tol,
                none,
                ("the damping decreases up to a certain omega_h", "and then increases"),
                ("rises", "falls"),
            ),
            _coupling_part(
                "(coupling with the flap regressive mode)",
                w,
                dip,
                _at(ds, "lag regressive", "frequency"),
                _at(ds, "flap regressive", "frequency"),
                "lag and flap regressive",
            ),
        ],
        source=(
            "real_part[mode=lag regressive, rotor_speed=1] over interblade_stiffness > 0.38: "
            "the most prominent local maximum; frequency[mode=lag/flap regressive]"
        ),
    )


def _pitch_stable_row(ds: xr.Dataset) -> Claim:
    """Fig. 7b: the pitch mode is stable at every rotor speed."""
    pitch = {}
    for s in ds.rotor_speed.values:
        values = _at(ds, "body pitch", speed=s)
        pitch[float(s)] = float(np.nanmax(values)) if np.isfinite(values).any() else np.nan
    known = not any(np.isnan(v) for v in pitch.values())
    stable = known and all(v < 0 for v in pitch.values())
    listing = ", ".join(f"{s:.0%}: {v:+.4f}" for s, v in pitch.items())
    return Claim.graded(
        "The body pitch mode is stable at all rotor speeds throughout the range of omega_h",
        "Fig. 7b",
        "max body pitch Re s over omega_h at each rotor speed",
        listing,
        [
            part(
                "stable at all rotor speeds for every omega_h",
                stable if known else None,
                f"largest drawn Re s < 0 at each rotor speed ({listing}): {_yes(stable)}"
                if known
                else f"a body pitch curve is broken everywhere ({listing})",
            )
        ],
        source=(
            "real_part[mode=body pitch]: max over the drawn interblade_stiffness per rotor_speed"
        ),
    )


def _turn_parts(turn, tol: float, none: str, statements, moves) -> list[Part]:
    """The two parts of a damping that turns at ``turn`` (an :func:`_extremum`, or None):
    ``statements`` the paper's words for the change before and after it, ``moves`` how Re s
    moves then ("rises", "falls"); each change must exceed ``tol``, a tenth of ``|Re s|`` there."""
    before, after = statements
    to, then = moves
    return [
        part(
            before,
            turn is not None and turn.rise > tol,
            none
            if turn is None
            else f"Re s {to} by {turn.rise:.4f} per rev to omega_h {turn.at:.2f}, more than "
            f"a tenth of |Re s| there ({tol:.4f}): {_yes(turn.rise > tol)}",
        ),
        part(
            after,
            turn is not None and turn.fall > tol,
            none
            if turn is None
            else f"Re s {then} by {turn.fall:.4f} per rev after it, more than {tol:.4f}: "
            f"{_yes(turn.fall > tol)}",
        ),
    ]


def _pitch_coupling_row(ds: xr.Dataset) -> Claim:
    """Fig. 7b: the pitch damping rises and falls near omega_h = 1.8 (lag regressive)."""
    w = ds.interblade_stiffness.values
    pitch = _at(ds, "body pitch")
    peak = _extremum(w, pitch, "min", w >= 0.38)
    tol = np.nan if peak is None else VISIBLE * abs(peak.value)
    none = "no interior local minimum of Re s beyond 0.38"
    near = peak is not None and abs(peak.at - 1.8) <= REGION
    return Claim.graded(
        "The pitch mode once again shows an increase and decrease in damping in the region of "
        "omega_h = 1.8 because of its increased coupling with the lag regressive mode",
        "Fig. 7b",
        "body pitch Re s over omega_h >= 0.38 at 100 %: its most prominent local minimum "
        "(most damped), the fall to it and the rise after it; where the pitch and lag "
        "regressive frequencies are nearest",
        none
        if peak is None
        else f"most damped Re s {peak.value:+.4f} at omega_h {peak.at:.2f}: down by "
        f"{peak.rise:.4f} before, up by {peak.fall:.4f} after",
        [
            *_turn_parts(
                peak, tol, none, ("an increase in damping", "and decrease"), ("falls", "rises")
            ),
            part(
                "in the region of omega_h = 1.8",
                near,
                none
                if peak is None
                else f"at omega_h {peak.at:.2f}, within {REGION} of 1.8: {_yes(near)}",
            ),
            _coupling_part(
                "because of its coupling with the lag regressive mode",
                w,
                peak,
                _at(ds, "body pitch", "frequency"),
                _at(ds, "lag regressive", "frequency"),
                "body pitch and lag regressive",
            ),
        ],
        source=(
            "real_part[mode=body pitch, rotor_speed=1] over interblade_stiffness >= 0.38: the "
            "most prominent local minimum; frequency[mode=body pitch/lag regressive]"
        ),
    )


def _roll_row(ds: xr.Dataset) -> Claim:
    """Fig. 6: the roll damping rises steeply for 0 < omega_h < 0.8 (100 %)."""
    w = ds.interblade_stiffness.values
    roll = _at(ds, "body roll")
    drawn = np.isfinite(roll)
    start = float(roll[0])
    at_08 = float(np.interp(0.8, w[drawn], roll[drawn]))  # between drawn points only
    after = roll[drawn & (w > 0.8)]
    later = float(np.ptp(after)) if after.size else np.nan
    rises = None if np.isnan(start) else at_08 < start
    steep = None if np.isnan(start) or np.isnan(later) else start - at_08 > later
    return Claim.graded(
        "The body roll damping increases steeply for 0 < omega_h < 0.8",
        "Fig. 6",
        "body roll Re s at omega_h = 0 and 0.8 (100 %); its range over omega_h > 0.8",
        f"{start:+.4f} and {at_08:+.4f}; {later:.4f}",
        [
            part(
                "the roll damping increases for 0 < omega_h < 0.8",
                rises,
                "the curve is broken at omega_h = 0"
                if rises is None
                else f"Re s {at_08:+.4f} at 0.8 below {start:+.4f} at 0: {_yes(rises)}",
            ),
            # "steeply": against the rises and falls that follow in the paper's next sentence
            part(
                "steeply",
                steep,
                "the curve is not drawn at omega_h = 0 or beyond 0.8"
                if steep is None
                else f"the increase {start - at_08:.4f} per rev exceeds the range "
                f"{later:.4f} over omega_h > 0.8: {_yes(steep)}",
            ),
        ],
        source=(
            "real_part[mode=body roll, rotor_speed=1] at interblade_stiffness 0, interpolated "
            "at 0.8 between drawn points, and its range over > 0.8"
        ),
    )


def _lag_progressive_dip(ds: xr.Dataset, speed: float):
    """The lag progressive dip at one rotor speed and where the lag and flap progressive
    frequencies are nearest: (dip or None, omega_h, gap)."""
    w = ds.interblade_stiffness.values
    dip = _extremum(w, _at(ds, "lag progressive", speed=speed), "max")
    if dip is None:
        return None, np.nan, np.nan
    at, gap = _nearest(
        w,
        _at(ds, "lag progressive", "frequency", speed),
        _at(ds, "flap progressive", "frequency", speed),
        dip.at,
    )
    return dip, at, gap


def _lag_progressive_row(ds: xr.Dataset) -> Claim:
    """Fig. 6: the lag progressive dip, traced to the flap progressive coupling (Fig. 5)."""
    found = {float(s): _lag_progressive_dip(ds, s) for s in ds.rotor_speed.values}
    dips, traced, value = [], [], []
    for s, (dip, at, gap) in found.items():
        if dip is None:
            dips.append(f"{s:.0%}: none")
            traced.append(f"{s:.0%}: no dip")
            continue
        tol = VISIBLE * abs(dip.value)
        dips.append(f"{s:.0%}: up {dip.rise:.4f}, down {dip.fall:.4f} (> {tol:.1e})")
        traced.append(
            f"{s:.0%}: {at:.2f} (gap {gap:.3f}) in {dip.extent[0]:.2f}-{dip.extent[1]:.2f}"
        )
        value.append(f"{s:.0%}: dip at {dip.at:.2f} ({dip.value:+.4f}), nearest at {at:.2f}")
    deep = all(
        d is not None and min(d.rise, d.fall) > VISIBLE * abs(d.value) for d, _, _ in found.values()
    )
    inside = all(
        d is not None and d.extent[0] <= at <= d.extent[1] and gap < COALESCED
        for d, at, gap in found.values()
    )
    return Claim.graded(
        "The dip in the lag progressive mode damping can be traced to the coupling of the lag "
        "progressive mode with the flap progressive mode",
        "Fig. 6",
        "lag progressive Re s over omega_h at each rotor speed: its most prominent local "
        "maximum (least damped), the rise to it and the fall after it; where the lag and flap "
        "progressive frequencies are nearest (a crossing placed linearly)",
        "; ".join(value) or "no dip",
        [
            part(
                "a dip in the lag progressive damping",
                deep,
                "Re s up to the dip and down after it by more than a tenth of |Re s| at it, "
                f"at every rotor speed: {'; '.join(dips)}: {_yes(deep)}",
            ),
            part(
                "traced to the coupling with the flap progressive mode",
                inside,
                f"frequencies nearest (gap < {COALESCED} per rev) inside the dip's extent at "
                f"every rotor speed: {'; '.join(traced)}: {_yes(inside)}",
            ),
        ],
        source=(
            "real_part[mode=lag progressive] per rotor_speed over the drawn "
            "interblade_stiffness; frequency[mode=lag progressive] against frequency[mode=flap "
            "progressive]"
        ),
    )


def _rotor_speed_row(ds: xr.Dataset) -> Claim:
    """Fig. 7a: stable at every rotor speed but 100 %."""
    speeds = [float(s) for s in ds.rotor_speed.values]
    below = {s: _peak(ds, s) for s in speeds if s < 1.0}
    above = {s: _peak(ds, s) for s in speeds if s > 1.0}
    at_100 = _peak(ds, 1.0)
    onset = float(ds.attrs["band_onset_speed"])

    def stable(peaks: dict, where: str):
        if not peaks:
            return part(f"stable {where}", None, f"the sweep has no rotor speed {where}")
        holds = all(v < 0 for v in peaks.values())
        listing = ", ".join(f"{s:.0%}: {v:+.4f}" for s, v in peaks.items())
        return part(f"stable {where}", holds, f"largest Re s < 0 ({listing}): {_yes(holds)}")

    return Claim.graded(
        "The lag regressive mode is stable at all rotor speeds for all omega_h except at 100 %",
        "Fig. 7a",
        "max lag regressive Re s over omega_h at each rotor speed",
        ", ".join(f"{s:.0%}: {_peak(ds, s):+.4f}" for s in speeds),
        [
            stable(below, "below 100 %"),
            stable(above, "above 100 %"),
            part(
                "except at 100 %",
                at_100 > 0,
                f"largest Re s at 100 % {at_100:+.4f} > 0: {_yes(at_100 > 0)}",
            ),
        ],
        f"the paper does not list its rotor speeds; here the ground-resonance band at "
        f"omega_h = 0 opens at {onset:.1%} and extends above 100 %, so speeds above 100 % "
        "are unstable at low omega_h"
        if any(v > 0 for v in above.values())
        else "",
        source=(
            "real_part[mode=lag regressive]: max over the drawn interblade_stiffness per "
            "rotor_speed; attribute band_onset_speed"
        ),
    )


def _collective_trend(ds: xr.Dataset) -> Claim:
    """The paper (Figs. 5-7): the collective mode damping increases with rotor speed; C_T is
    held at the actual rotor speed (docs/conventions.md, Normalisation), else the trend
    reverses."""
    speeds = ds.rotor_speed.values
    real = ds["real_part"].sel(mode="lag collective").values  # (rotor_speed, stiffness)
    w = ds.interblade_stiffness.values  # the sweep's values are not evenly spaced
    means = []
    for row in real:
        drawn = np.isfinite(row)
        means.append(trapezoid(row[drawn], w[drawn]) / np.ptp(w[drawn]))
    step = np.diff(real, axis=0)
    pairs = np.isfinite(step)  # both speeds drawn at that omega_h
    rising = bool(pairs.any() and np.all(step[pairs] < 0.0))
    return Claim.graded(
        "The collective mode damping increases with rotor speed",
        "Figs. 6-7",
        "lag collective Re s (its mean over omega_h, trapezoidal) at each rotor speed; "
        "C_T = 0.008 at the actual speed",
        ", ".join(f"{s:.0%}: {v:+.4f}" for s, v in zip(speeds, means, strict=True)),
        [
            part(
                "the collective damping increases with rotor speed",
                rising,
                f"Re s falls from each rotor speed to the next at every omega_h drawn at both "
                f"({int(pairs.sum())} pairs, largest step {float(np.nanmax(step)):+.5f} < 0): "
                f"{_yes(rising)}",
            )
        ],
        source=(
            "real_part[mode=lag collective]: per rotor_speed at every drawn "
            "interblade_stiffness, and its mean"
        ),
    )


def summary(ds: xr.Dataset) -> str:
    """The report section's summary, computed from its dataset.

    Parameters
    ----------
    ds : xarray.Dataset
        The section's dataset (:func:`compute`).

    Returns
    -------
    str
        Two to four plain sentences: what is shown, what agrees with the paper, what differs
        and why.
    """
    w = ds.interblade_stiffness.values
    speeds = ds.rotor_speed.values
    t0, t4 = float(ds.attrs["threshold"]), float(ds.attrs["threshold_damped"])
    start = float(_at(ds, "lag regressive")[0])
    unstable = [float(s) for s in speeds if _peak(ds, s) > 0]
    pitch_max = max(float(np.nanmax(_at(ds, "body pitch", speed=s))) for s in speeds)
    _, damped, undamped, both, _ = _damper_curves(ds)
    pick = both & (w > 0.38)
    better = bool(pick.any() and np.all(damped[pick] < undamped[pick]))
    text = [
        f"Figs. 5-7 show the ground-contact frequencies and dampings of the baseline "
        f"rotor-body system against the interblade stiffness omega_h at rotor speeds "
        f"{100 * speeds[0]:.0f} to {100 * speeds[-1]:.0f} %, and at 100 % the lag regressive "
        "damping with a 4 % interblade damper.",
        f"As in the paper, the 100 % case is ground-resonance unstable at omega_h = 0 (lag "
        f"regressive Re s = {start:+.3f} per rev) and recovers steeply with omega_h, the "
        f"collective damping barely changes with omega_h, and the body pitch mode stays stable "
        f"(largest Re s {pitch_max:+.4f} per rev)"
        + (
            ", while here the faster speeds are unstable too (the band at omega_h = 0 opens "
            f"at {100 * float(ds.attrs['band_onset_speed']):.1f} % rotor speed)."
            if any(s > 1.0 for s in unstable)
            else "."
        ),
        f"The recovery ends at omega_h = {t0:.3f}, not the paper's about 0.38: the exact "
        f"ordering ({float(ds.attrs['threshold_exact']):.3f}) and a momentum inflow "
        f"({float(ds.attrs['threshold_momentum_inflow']):.3f}) do not explain it, while "
        "halving or doubling the fuselage pitch inertia moves it to "
        f"{float(ds.attrs['threshold_half_pitch_inertia']):.3f} and "
        f"{float(ds.attrs['threshold_double_pitch_inertia']):.3f}.",
        _damper_sentence(better, t0, t4),
    ]
    return " ".join(text)


def _damper_sentence(better: bool, t0: float, t4: float) -> str:
    """The summary's sentence on Fig. 7c."""
    above = (
        "better damped above omega_h = 0.38, as in the paper"
        if better
        else "not better damped everywhere above omega_h = 0.38, unlike the paper"
    )
    if t4 <= t0:
        return (
            f"With the damper the lag regressive mode is {above}, and the threshold falls to "
            f"{t4:.3f}."
        )
    return (
        f"With the damper the lag regressive mode is {above}, but the threshold rises to "
        f"{t4:.3f} instead of falling: just above the undamped threshold the unstable root is "
        "mostly body pitch, which the lag damper does not stabilise."
    )
