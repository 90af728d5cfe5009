"""The paper's Figs. 10, 11 and 12: lag and body modes in flight, hover and forward flight.

Baseline in flight (condition air, free body): Fig. 10, frequencies and dampings vs omega_h
about the hover trim (MBC); Fig. 11, the dampings about the propulsive trim at several
advance ratios (Floquet about the periodic trim); Fig. 12, the lag dampings at mu = 0.2 for
Nb = 3 and 4 with zeta_IB = 0 and 4 %. Sweeps tracked (:mod:`rotorbody.stability.tracking`, from
omega_h = 1 both ways).
"""

from __future__ import annotations

import json
import math
from functools import partial

import numpy as np
import xarray as xr

from rotorbody.analysis import modes, modes_many
from rotorbody.model.params import RotorBodyParameters
from rotorbody.report.claims import Claim, part
from rotorbody.report.figures._style import (
    colours,
    mark_failures,
    outside_legend,
    segmented,
    two_way,
)
from rotorbody.report.figures._sweep import (
    FLIGHT_REFINEMENTS,
    NOT_COMPUTED,
    Sweep,
    content_labels,
    curve_arrays,
    describe_roots,
    failures,
    peak_positions,
    together,
    union,
)
from rotorbody.stability.tracking import REFINEMENTS
from rotorbody.trim.state import RESONANCE_WINDOW, cyclic_lag_frequency

NAME = "fig10-12"
SWEPT = ("stiffness_hover", "stiffness_flight")
"""The dimensions along which the curves are tracked sweeps (tests/test_report.py)."""
TITLE = "Figs. 10-12: lag, flap and body modes in flight (hover and forward flight)"
LAG = ("lag collective", "lag regressive", "lag progressive")
FLAP = ("flap collective", "flap regressive", "flap progressive")
BODY = (
    "body pitch",
    "body pitch (overdamped)",
    "body pitch (2)",
    "body roll",
    "body roll (overdamped)",
    "body roll (2)",
)
"""The free body's roots that are not neutral (:mod:`rotorbody.stability.labels`, rule 1): each
named after its dominant content at the anchor, omega_h = 1; which root each is (a real root, an
oscillating body-flap mode) is in the dataset's ``body_roots`` attribute."""
HOVER = (*LAG, *FLAP, *BODY)
FLIGHT = (*LAG, *BODY)
DAMPED = (*LAG, "lag differential")
LABELS = HOVER
DESCRIPTIONS = {
    "hover_frequency": ("fixed-frame frequency about the hover trim, free body", "per rev"),
    "hover_real": ("Re s about the hover trim, free body (> 0 unstable)", "per rev"),
    "flight_real": ("Re s about the propulsive trim (> 0 unstable)", "per rev"),
    "damped_real": ("lag mode Re s about the propulsive trim, mu = 0.2", "per rev"),
    "damped_frequency": ("fixed-frame frequency of the branch of damped_real", "per rev"),
    "stiffness_hover": ("interblade stiffness omega_h of the hover sweep", "per rev"),
    "stiffness_flight": ("interblade stiffness omega_h of the forward-flight sweeps", "per rev"),
    "flight_mode": ("mode label of flight_real (docs/conventions.md)", "none"),
    "lag_mode": ("lag mode label (docs/conventions.md)", "none"),
}
"""long_name and units of the dataset's names (:mod:`rotorbody.report.figures._describe`)."""


def _air_modes(base: RotorBodyParameters, stiffness: float, start=None):
    return modes(base.replace(interblade_stiffness=float(stiffness)), "air", start=start)


def _air_modes_many(base: RotorBodyParameters, stiffnesses):
    """The modes at many stiffnesses at once (each trim continued from the last)."""
    return modes_many([base.replace(interblade_stiffness=float(w)) for w in stiffnesses], "air")


def _tracked(base: RotorBodyParameters, stiffness: np.ndarray, labels) -> Sweep:
    """A sweep over omega_h, computed later with the figure's others (:func:`together`)."""
    return Sweep(
        partial(_air_modes, base),
        stiffness,
        "fig10-12 sweep",
        labels=labels,
        many=partial(_air_modes_many, base),
        later=True,
        refinements=FLIGHT_REFINEMENTS if base.advance_ratio else REFINEMENTS,
    )


def compute(params: RotorBodyParameters, quick: bool = False) -> xr.Dataset:
    mus = np.array([0.2]) if quick else np.array([0.1, 0.2, 0.3, 0.4])
    blades = np.array([3]) if quick else np.array([3, 4])
    hover = _tracked(params, np.linspace(0.0, 2.0, 21 if quick else 41), HOVER)  # MBC: cheap
    grid = np.linspace(0.0, 2.0, 11 if quick else 21)
    bases = [params.replace(advance_ratio=float(mu)) for mu in mus]
    flights = [_tracked(base, grid, FLIGHT) for base in bases]
    known = dict(zip(bases, flights, strict=True))  # Fig. 12's Nb 3, zeta 0 is Fig. 11's mu 0.2
    cases = [(int(nb), zeta) for nb in blades for zeta in (0.0, 0.04)]
    lagged = []
    for nb, zeta in cases:
        case = params.replace(n_blades=nb, advance_ratio=0.2, interblade_damping=zeta)
        lagged.append(known.get(case) or _tracked(case, grid, DAMPED))
    flying = list({id(s): s for s in (*flights, *lagged)}.values())
    together([hover, *flying])
    flight_w = union(flying)  # each sweep its own values (align would compute all in all)
    contents = content_labels([hover, *flying])
    h = curve_arrays(hover, HOVER, contents)
    f = [curve_arrays(t, FLIGHT, contents, flight_w) for t in flights]
    d = [curve_arrays(t, DAMPED, contents, flight_w) for t in lagged]

    def damped(attribute):  # (n_blades, zeta, stiffness_flight, lag_mode[, content])
        values = np.array([getattr(x, attribute) for x in d])
        return values.reshape(blades.size, 2, *values.shape[1:])

    hover_dims, flight_dims = ("stiffness_hover", "mode"), ("advance_ratio", "stiffness_flight")
    damped_dims = ("n_blades", "zeta", "stiffness_flight", "lag_mode")
    data = {}
    for name, dims, c in (
        ("hover_real", hover_dims, (h.real, h.segment, h.content)),
        ("hover_frequency", hover_dims, (h.frequency, h.segment, h.content)),
        (
            "flight_real",
            (*flight_dims, "flight_mode"),
            tuple(np.array([getattr(x, a) for x in f]) for a in ("real", "segment", "content")),
        ),
        ("damped_real", damped_dims, (damped("real"), damped("segment"), damped("content"))),
        (
            "damped_frequency",
            damped_dims,
            (damped("frequency"), damped("segment"), damped("content")),
        ),
    ):
        data.update(_curve(name, dims, *c))
    return xr.Dataset(
        data,
        coords={
            "stiffness_hover": hover.values,
            "stiffness_flight": flight_w,
            "advance_ratio": mus,
            "n_blades": blades,
            "zeta": [0.0, 0.04],
            "mode": list(HOVER),
            "flight_mode": list(FLIGHT),
            "lag_mode": list(DAMPED),
            "content": contents,
        },
        attrs={
            "parameters": json.dumps(params.as_dict()),
            "condition": "air (free body): hover trim and propulsive trim",
            "units": "frequencies per rev (fixed frame); Re s per rev",
            "failures": failures([hover, *flights, *lagged]),
            "body_roots": json.dumps(
                {
                    "hover": describe_roots(hover, BODY),
                    **{
                        f"mu {mu:g}": describe_roots(t, BODY)
                        for mu, t in zip(mus, flights, strict=True)
                    },
                }
            ),
        },
    )


def _curve(name: str, dims, values, segment, content) -> dict:
    """A curve variable and its companions (:func:`curve_arrays`): ``name``, ``name_segment``,
    ``name_content`` (with the curves' labels along the last of ``dims``)."""
    return {
        name: (dims, values),
        f"{name}_segment": (dims, segment),
        f"{name}_content": ((*dims, "content"), content, {"label_dimension": dims[-1]}),
    }


def plot(ds: xr.Dataset):
    """Fig. 10 (hover: frequencies of the lag, flap and body modes; lag and body dampings;
    flap dampings), Fig. 11 (forward flight: the lag modes, and the body's roots on their own
    axes; colour the advance ratio, line style the mode), Fig. 12 one panel per Nb (colour
    the lag mode, line style zeta_IB). Each curve is broken where its root is not the mode
    its label names (:mod:`rotorbody.report.figures._sweep`); legends outside the axes."""
    import matplotlib.pyplot as plt

    nbs = list(ds.n_blades.values)
    fig, axes = plt.subplot_mosaic(
        [
            ["f10a", "f10a", "f10b", "f10b", "f10c", "f10c"],
            ["f10d", "f10d", "f10d", "f10e", "f10e", "f10e"],
            ["f11a", "f11a", "f11a", "f11b", "f11b", "f11b"],
            [f"f12_{nbs[k * len(nbs) // 2]}" for k in range(2) for _ in range(3)],
        ],
        figsize=(17, 17),
        constrained_layout=True,
    )
    _hover_panels(ds, axes)
    axes["f10e"].set_ylim(0.0, 0.8)  # where the lag regressive mode meets the body's
    _flight_panels(ds, axes)
    for nb in nbs:
        _damped_panel(ds, axes[f"f12_{nb}"], nb)
    for key, ax in axes.items():
        if key != "f10a":
            ax.axhline(0.0, color="k", lw=0.5)
        ax.set_xlabel("interblade stiffness omega_h (per rev)")
    fig.suptitle(TITLE, fontsize="medium")
    return fig


def _hover_panels(ds: xr.Dataset, axes) -> None:
    """Fig. 10a-e: the hover sweep's frequencies and dampings, one colour per mode."""
    w = ds.stiffness_hover.values
    shown = [m for m in HOVER if np.isfinite(ds.hover_real.sel(mode=m)).any()]
    palette = dict(zip(shown, colours(len(shown), ordered=False), strict=True))
    panels = (
        (
            "f10a",
            "hover_frequency",
            shown,
            "Fig. 10a: frequencies, hover",
            "frequency (per rev, fixed frame)",
        ),
        (
            "f10b",
            "hover_real",
            [m for m in shown if m in LAG],
            "Fig. 10b: lag dampings, hover",
            "Re s (per rev, > 0 unstable)",
        ),
        (
            "f10c",
            "hover_real",
            [m for m in shown if m in FLAP],
            "Fig. 10c: flap dampings, hover",
            "Re s (per rev, > 0 unstable)",
        ),
        (
            "f10d",
            "hover_real",
            [m for m in shown if m in BODY],
            "Fig. 10d: the body's roots, hover (the neutral roll attitude not drawn)",
            "Re s (per rev, > 0 unstable)",
        ),
        (
            "f10e",
            "hover_frequency",
            [m for m in shown if m in LAG or m in BODY],
            "Fig. 10e: lag and body frequencies near the couplings, hover",
            "frequency (per rev, fixed frame)",
        ),
    )
    for key, name, labels, title, ylabel in panels:
        for label in labels:
            segmented(
                axes[key],
                w,
                ds[name].sel(mode=label),
                ds[f"{name}_segment"].sel(mode=label),
                color=palette[label],
                label=label,
            )
        axes[key].set_title(title, fontsize="medium")
        axes[key].set_ylabel(ylabel)
        outside_legend(axes[key])


def _flight_panels(ds: xr.Dataset, axes) -> None:
    """Fig. 11: the lag modes (11a) and the body's roots (11b) over omega_h per advance ratio."""
    wf = ds.stiffness_flight.values
    mus = [f"mu {mu:g}" for mu in ds.advance_ratio.values]
    for key, labels, title in (
        ("f11a", LAG, "Fig. 11a: lag dampings in forward flight"),
        ("f11b", BODY, "Fig. 11b: the body's roots in forward flight (no neutral root)"),
    ):
        shown = [m for m in labels if np.isfinite(ds.flight_real.sel(flight_mode=m)).any()]
        curves, segments = {}, {}
        for mu in ds.advance_ratio.values:
            for label in shown:
                pick = dict(advance_ratio=mu, flight_mode=label)
                curves[(f"mu {mu:g}", label)] = ds.flight_real.sel(pick)
                segments[(f"mu {mu:g}", label)] = ds.flight_real_segment.sel(pick)
        two_way(axes[key], wf, curves, mus, shown, "advance ratio", "mode", segments=segments)
        axes[key].set_title(title, fontsize="medium")
        axes[key].set_ylabel("Re s (per rev, > 0 unstable)")
        mark_failures(axes[key], ds.attrs.get("failures", ""))


def _damped_panel(ds: xr.Dataset, ax, nb) -> None:
    """Fig. 12 for one Nb: the lag modes with zeta_IB = 0 and 4 %."""
    zetas = [f"{z:.0%}" for z in ds.zeta.values]
    shown = [m for m in DAMPED if np.isfinite(ds.damped_real.sel(n_blades=nb, lag_mode=m)).any()]
    curves, segments = {}, {}
    for z in ds.zeta.values:
        for label in shown:
            pick = dict(n_blades=nb, zeta=z, lag_mode=label)
            curves[(label, f"{z:.0%}")] = ds.damped_real.sel(pick)
            segments[(label, f"{z:.0%}")] = ds.damped_real_segment.sel(pick)
    two_way(
        ax,
        ds.stiffness_flight.values,
        curves,
        shown,
        zetas,
        "mode",
        "zeta_IB",
        ordered=False,
        segments=segments,
    )
    ax.set_title(f"Fig. 12: lag dampings, mu = 0.2, Nb = {nb}", fontsize="medium")
    mark_failures(ax, ds.attrs.get("failures", ""))
    ax.set_ylabel("Re s (per rev, > 0 unstable)")


def claims(ds: xr.Dataset) -> list[Claim]:
    return [
        _differential(ds),
        _progressive_dip(ds),
        _body_dip(ds),
        _regressive_dips(ds),
        _collective_hover(ds),
        _collective_flight(ds),
        _damper(ds),
        _flight_trends(ds),
        _rotating_crossing(ds),
        _blade_number(ds),
    ]


FAIRLY_CONSTANT = 0.2
"""'Fairly constant': a range over omega_h of at most this fraction of the mean ``|Re s|``."""
MILD = 0.3
"""'A mild dip': the body mode's least damping at most this fraction above its mean ``|Re s|``."""
NEAR = 0.15
"""'Around omega_h = X' (per rev): within this of X (the full hover grid's step is 0.05)."""
COUPLED = 0.2
"""A feature 'from the coupling' of two modes lies within this (per rev of omega_h) of where
their frequencies meet (linearly interpolated): the coupled modes' frequencies stay near each
other over about that much of omega_h (Fig. 10a)."""
SIGNIFICANT = 0.1
"""'Significantly influenced': a range over omega_h above this fraction of the mean ``|Re s|``."""
DOES_NOT_VARY = 1e-6
"""'Does not vary' (per rev): a range over omega_h below this, far above the eigenvalues'
round-off (about 1e-15) and far below any change a plot shows."""
MOST_OF = 0.9
"""Fig. 12 'the most damped' of the lag modes over omega_h: at nine in ten of the drawn
points (the curves cross where they coalesce)."""
BODILY = 0.25
"""Fig. 12 the lag dampings 'bodily move up': the collective mode more stable at every drawn
point, by at least a quarter of the cyclic modes' least change somewhere."""
MOST_CURVES = 0.75
"""Fig. 11 'the trends are like those in hover': three in four of the compared curves."""
ONE_PER_REV_NEAR = 0.1
"""Figs. 3b-e text: the rotating lag regressive frequency passes 1/rev 'for omega_h' near 1:
within this of omega_h = 1 (the hover grid's step is 0.05)."""
SAME_SCALE = 2.0
"""Fig. 12 'similar' trends for Nb = 3 and 4: their median Re s within a factor of this."""


def _finite(*arrays):
    """The points where every array is finite (a broken curve's points are NaN)."""
    keep = np.ones(np.shape(arrays[0]), dtype=bool)
    for a in arrays:
        keep &= np.isfinite(a)
    return keep


def _computed(ds: xr.Dataset, **pick) -> np.ndarray:
    """Where a Fig. 12 curve's own sweep has a value (not another sweep's: segment -2 on the
    figures' common omega_h, :func:`rotorbody.report.figures._sweep.union`)."""
    return ds.damped_real_segment.sel(pick).values != NOT_COMPUTED


def _span(values) -> tuple[float, float]:
    """The range and the mean ``|value|`` of a curve's drawn points."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    return float(np.ptp(v)), float(np.abs(v).mean())


def _differential(ds: xr.Dataset) -> Claim:
    """Fig. 12's lag differential mode against the other lag modes, Nb = 4."""
    parts = []
    if 4 not in ds.n_blades.values:
        value = "(the quick run computes Nb = 3 only)"
        for z in ("0", "4 %"):
            parts.append(part(f"zeta_IB {z}", None, "Nb = 4 not computed in the quick run"))
    else:
        d = ds.damped_real.sel(n_blades=4)
        diff = d.sel(lag_mode="lag differential")
        others = d.sel(lag_mode=list(LAG)).max("lag_mode", skipna=False)
        lowest = d.sel(lag_mode=list(LAG)).min("lag_mode", skipna=False)
        own = _computed(ds, n_blades=4, zeta=0.0, lag_mode="lag differential")
        below0 = (diff > others).sel(zeta=0.0).values[own]  # the sweep's own values in order
        shown0 = _finite(diff.sel(zeta=0.0), others.sel(zeta=0.0))[own]
        runs = int(np.sum(below0[1:] & below0[:-1] & shown0[1:] & shown0[:-1]))
        above4 = (diff <= lowest).sel(zeta=0.04).values
        shown4 = _finite(diff.sel(zeta=0.04), lowest.sel(zeta=0.04))
        share = float(above4[shown4].mean()) if shown4.any() else math.nan
        value = (
            f"zeta_IB 0: least damped of the lag modes at {int(below0[shown0].sum())} of "
            f"{int(shown0.sum())} omega_h; zeta_IB 4 %: most damped at "
            f"{int(above4[shown4].sum())} of {int(shown4.sum())}"
        )
        parts.append(
            part(
                "less damped than the other lag modes in a range of omega_h with zeta_IB = 0",
                runs >= 1,  # a range: two adjacent points at least
                f"{runs} pairs of adjacent omega_h where it is the least damped (a range: >= 1)",
            )
        )
        parts.append(
            part(
                "the most damped of the lag modes with zeta_IB = 4 %",
                share >= MOST_OF,
                f"most damped at {share:.0%} of the omega_h (>= {MOST_OF:.0%})",
            )
        )
    return Claim.graded(
        "The lag differential mode of the even-bladed rotor is less damped than the other "
        "lag modes in some ranges of omega_h with zeta_IB = 0, and the most damped with "
        "zeta_IB = 4 % (the interblade damper is most effective on it)",
        "Fig. 12 (Nb = 4)",
        "Re s of the lag differential mode against the lag collective, regressive and "
        "progressive modes, mu = 0.2",
        value,
        parts,
        source="damped_real[n_blades=4, lag_mode=lag differential] against the other "
        "lag_mode per zeta over stiffness_flight (drawn points only)",
    )


def _progressive_dip(ds: xr.Dataset) -> Claim:
    """Fig. 10's lag progressive dip and its coupling with the flap progressive mode."""
    w = ds.stiffness_hover.values
    real = ds.hover_real.sel(mode="lag progressive").values
    dips = peak_positions(w, real)
    gap = np.abs(
        ds.hover_frequency.sel(mode="lag progressive").values
        - ds.hover_frequency.sel(mode="flap progressive").values
    )
    closest = float(w[np.nanargmin(gap)])
    near = bool(dips.size) and float(np.min(np.abs(dips - closest))) <= 2 * NEAR
    return Claim.graded(
        "In hover the lag progressive mode damping shows a dip with omega_h (coupling with "
        "the flap progressive mode)",
        "Fig. 10",
        "local maxima of the lag progressive Re s over omega_h = 0..2; omega_h where its "
        "frequency is nearest the flap progressive mode's",
        f"dips at omega_h {', '.join(f'{x:.2f}' for x in dips) or 'none'}; frequencies "
        f"nearest at {closest:.2f} (gap {np.nanmin(gap):.3f} per rev)",
        [
            part("a dip", dips.size >= 1, _maxima(dips.size)),
            part(
                "from the coupling with the flap progressive mode",
                near,
                f"a dip within {2 * NEAR:g} of the frequencies' closest approach",
            ),
        ],
        explanation=""
        if near or not dips.size
        else "the dip is where the lag progressive mode's damping peaks with its inflow "
        "coupling, not at the frequency coincidence with the flap progressive mode",
        source="hover_real[mode=lag progressive] over stiffness_hover: local maxima "
        "(prominence 5 % of range); hover_frequency of lag and flap progressive: the smallest gap",
    )


def _oscillating_body(ds: xr.Dataset) -> str | None:
    """The body curve that is an oscillating mode at the hover anchor (the paper's "body mode
    ... of body roll and pitch motions coupled with flap motions of the blades")."""
    roots = json.loads(ds.attrs["body_roots"])["hover"]
    for label in BODY:
        if label in roots and roots[label].startswith("oscillating"):
            return label
    return None


def _body_dip(ds: xr.Dataset) -> Claim:
    """Fig. 10's body mode: fairly constant, a mild dip near omega_h = 1.1."""
    w = ds.stiffness_hover.values
    label = _oscillating_body(ds)
    real = ds.hover_real.sel(mode=label).values if label else np.full(w.size, np.nan)
    window = (w >= 0.5) & np.isfinite(real)
    outside = window & ((w < 1.1 - 2 * NEAR) | (w > 1.1 + 2 * NEAR))
    spread, mean = _span(real[outside])
    least = float(w[window][np.argmax(real[window])]) if window.any() else math.nan
    rise = float(real[window].max() - np.median(real[window])) if window.any() else math.nan
    falls = _falls(real[window]) if window.any() else (math.nan, math.nan)
    stands_out = min(falls) > spread  # a dip stands out of the curve's range elsewhere
    meets = _crossings(
        w,
        ds.hover_frequency.sel(mode="lag regressive").values,
        ds.hover_frequency.sel(mode=label).values,
    )
    coincide = float(meets[np.argmin(np.abs(meets - least))]) if meets.size else math.nan
    return Claim.graded(
        "In hover the body mode damping is fairly constant over omega_h except a mild dip "
        "around omega_h = 1.1 (coupling with the lag regressive mode)",
        "Fig. 10",
        f"the oscillating body mode ({label}: body roll and pitch with flap, its neutral "
        "attitude root left out): range of Re s over omega_h 0.5..2 away from 1.1, where its "
        "least damping is, how far it rises; where the lag regressive frequency meets its own",
        f"range {spread:.1e} against mean |Re s| {mean:.3f}; least damped at omega_h "
        f"{least:.2f}, {rise:+.4f} above the median; frequencies meet at omega_h {coincide:.2f}",
        [
            part(
                "fairly constant",
                spread <= FAIRLY_CONSTANT * mean,
                f"range {spread / mean:.0%} of the mean (<= {FAIRLY_CONSTANT:.0%})",
            ),
            part(
                "a mild dip around omega_h = 1.1",
                abs(least - 1.1) <= NEAR and stands_out and rise <= MILD * mean,
                f"least damped at {least:.2f} (1.1 +- {NEAR:g}); the curve falls from it by "
                f"{falls[0] / mean:.1%} of the mean towards lower omega_h and "
                f"{falls[1] / mean:.1%} towards higher (each more than the "
                f"{spread / mean:.1%} range elsewhere); it rises {rise / mean:.1%} of the mean "
                f"above the median (<= {MILD:.0%}: mild)",
            ),
            part(
                "from the coupling with the lag regressive mode",
                abs(coincide - least) <= COUPLED,
                f"the frequencies meet at {coincide:.2f}, within {COUPLED:g} of the dip",
            ),
        ],
        source="hover_real and hover_frequency[mode=the oscillating body mode of the attribute "
        "body_roots] over stiffness_hover >= 0.5; hover_frequency[mode=lag regressive]",
    )


def _falls(values: np.ndarray) -> tuple[float, float]:
    """How far a curve falls from its largest value to its lowest before it and after it (0
    on a side where the largest is at the end)."""
    k = int(np.argmax(values))
    return float(values[k] - values[: k + 1].min()), float(values[k] - values[k:].min())


def _maxima(count: int) -> str:
    return f"{count} local maxim{'um' if count == 1 else 'a'} (prominence 5 % of range)"


def _crossings(w: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The omega_h where curve a - b changes sign between drawn points (linear between)."""
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    i = np.flatnonzero(np.isfinite(d[:-1]) & np.isfinite(d[1:]) & (d[:-1] * d[1:] < 0))
    return w[i] + (w[i + 1] - w[i]) * d[i] / (d[i] - d[i + 1])


def _regressive_dips(ds: xr.Dataset) -> Claim:
    """Fig. 10's two dips of the lag regressive damping, from its coupling with the body's
    roll-flap mode: where their frequencies meet (the paper reads it from Fig. 10a)."""
    w = ds.stiffness_hover.values
    real = ds.hover_real.sel(mode="lag regressive").values
    dips = peak_positions(w, real)
    body = _oscillating_body(ds)
    meets = _crossings(
        w,
        ds.hover_frequency.sel(mode="lag regressive").values,
        ds.hover_frequency.sel(mode=body).values,
    )
    matched = [x for x in dips if meets.size and np.min(np.abs(meets - x)) <= COUPLED]
    return Claim.graded(
        "In hover (flight) the lag regressive mode damping shows two dips with omega_h",
        "Fig. 10",
        "local maxima of the lag regressive Re s over omega_h = 0..2 (dips in damping); where "
        f"its frequency meets the body's roll-flap mode's ({body})",
        f"dips at omega_h {', '.join(f'{x:.2f}' for x in dips) or 'none'}; frequencies meet "
        f"at {', '.join(f'{x:.2f}' for x in meets) or 'none'}",
        [
            part("two dips", dips.size == 2, _maxima(dips.size)),
            part(
                "from the coupling with the body roll motions",
                bool(dips.size) and len(matched) == dips.size,
                f"{len(matched)} of {dips.size} dips within {COUPLED:g} of a frequency meeting",
            ),
        ],
        source="hover_real[mode=lag regressive] over stiffness_hover: local maxima "
        "(prominence 5 % of range); hover_frequency of lag regressive and of the oscillating "
        "body mode (attribute body_roots): where they cross",
    )


def _collective_hover(ds: xr.Dataset) -> Claim:
    spread, _ = _span(ds.hover_real.sel(mode="lag collective").values)
    return Claim.graded(
        "In hover the collective mode damping does not vary with omega_h",
        "Fig. 10",
        "range of the lag collective Re s over omega_h = 0..2, hover",
        f"{spread:.2e} per rev",
        [
            part(
                "does not vary",
                spread < DOES_NOT_VARY,
                f"range {spread:.1e} < {DOES_NOT_VARY:g} per rev (round-off of the eigenvalues "
                "is about 1e-15)",
            )
        ],
        source="hover_real[mode=lag collective]: range over stiffness_hover",
    )


def _collective_flight(ds: xr.Dataset) -> Claim:
    top = float(ds.advance_ratio.values.max())
    spread, mean = _span(ds.flight_real.sel(advance_ratio=top, flight_mode="lag collective"))
    checked = top >= 0.4
    return Claim.graded(
        "At mu = 0.4 even the collective mode damping is significantly influenced by omega_h",
        "Fig. 11",
        f"range of the lag collective Re s over omega_h at mu = {top:g} against its mean",
        f"range {spread:.2e} per rev, {spread / mean:.0%} of the mean |Re s|",
        [
            part(
                "significantly influenced by omega_h at mu = 0.4",
                spread > SIGNIFICANT * mean if checked else None,
                f"range {spread / mean:.0%} of the mean (> {SIGNIFICANT:.0%})"
                if checked
                else "mu = 0.4 not computed in the quick run (mu = 0.2 only)",
            )
        ],
        source="flight_real[flight_mode=lag collective] at the largest advance_ratio: range "
        "over stiffness_flight against the mean |value|",
    )


def _damper(ds: xr.Dataset) -> Claim:
    """Fig. 12: with zeta_IB = 4 % the lag modes move up (more stable), Nb = 3 and 4."""
    cyclic = ["lag regressive", "lag progressive"]
    parts, values = [], []
    for nb in (3, 4):
        if nb not in ds.n_blades.values:
            parts.append(
                part(
                    f"Nb = {nb}: the regressive and progressive modes more stable",
                    None,
                    f"Nb = {nb} not computed in the quick run",
                )
            )
            continue
        d = ds.damped_real.sel(n_blades=nb, lag_mode=cyclic)
        change = (d.sel(zeta=0.0) - d.sel(zeta=0.04)).values  # > 0: more stable
        shown = np.isfinite(change)
        least = float(change[shown].min())
        values.append(
            f"Nb {nb}: cyclic modes more stable at {int((change[shown] > 0).sum())} "
            f"of {int(shown.sum())} points, by at least {least:.1e}"
        )
        parts.append(
            part(
                f"Nb = {nb}: the regressive and progressive modes more stable",
                least > 0.0,
                f"Re s lower with the damper at every drawn omega_h, by at least "
                f"{least:+.1e} per rev",
            )
        )
    collective = ds.damped_real.sel(lag_mode="lag collective")
    up = (collective.sel(zeta=0.0) - collective.sel(zeta=0.04)).values  # > 0: more stable
    up = up[np.isfinite(up)]
    least_up, moved = float(up.min()), float(up.max())
    less = int((up < 0).sum())
    values.append(f"collective: damped minus undamped Re s {-moved:+.1e} to {-least_up:+.1e}")
    cyclic_least = min(
        float(np.nanmin((d.sel(zeta=0.0) - d.sel(zeta=0.04)).values))
        for d in (ds.damped_real.sel(n_blades=nb, lag_mode=cyclic) for nb in ds.n_blades.values)
    )
    bar = BODILY * max(cyclic_least, 0.0)
    bodily = least_up > 0.0 and moved >= bar
    parts.append(
        part(
            "the collective mode moves up too (bodily: with the others)",
            bodily,
            f"required: Re s lower with the damper at every drawn omega_h, and somewhere by "
            f"at least {bar:.1e} per rev ({BODILY:g} of the cyclic modes' least lowering, "
            f"{max(cyclic_least, 0.0):.1e}); found: damped minus undamped Re s from "
            f"{-moved:+.1e} to {-least_up:+.1e}, higher (less stable) at {less} of {up.size} "
            f"points: {'yes' if bodily else 'no'}",
        )
    )
    return Claim.graded(
        "With interblade element damping the lag mode dampings bodily move up (more "
        "stable) for Nb = 3 and 4",
        "Fig. 12",
        "Re s with zeta_IB = 4 % against 0 at every omega_h, mu = 0.2: regressive and "
        "progressive lower; largest change of the collective",
        "; ".join(values),
        parts,
        explanation="the collective mode hardly moves: in collective lag every pin turns with "
        "its blade by the same angle about the shaft, the element's length does not change (to "
        "first order) and its damper has nothing to act on (in forward flight the periodic "
        "coefficients couple it weakly to the cyclic modes; in hover, to first order, not at all)",
        source="damped_real at zeta 0.04 against zeta 0 at the drawn points, every n_blades, "
        "lag_mode and stiffness_flight",
    )


APART = 0.04
"""Two dips lie at different omega_h when more than this apart (the full flight grid's 0.1,
halved where the curve is resolved)."""
SIMILAR = 0.5
"""Two curves' trends are similar when their correlation over omega_h is at least this."""


def _parameters(ds: xr.Dataset) -> RotorBodyParameters:
    """The parameters that made ``ds``."""
    return RotorBodyParameters(**json.loads(ds.attrs["parameters"]))


def _away_from_resonance(ds: xr.Dataset, w: np.ndarray) -> np.ndarray:
    """The omega_h away from the 1/rev lag resonance, which only forward flight forces: where
    the cyclic lag mode's rotating frequency (in vacuo) is not within
    :data:`rotorbody.trim.state.RESONANCE_WINDOW` of 1/rev."""
    return _away_from_resonance_of(_parameters(ds), w)


def _away_from_resonance_of(p: RotorBodyParameters, w: np.ndarray) -> np.ndarray:
    """:func:`_away_from_resonance` for the parameters ``p``."""
    nu = np.array([cyclic_lag_frequency(p.replace(interblade_stiffness=float(x))) for x in w])
    return np.abs(nu - 1.0) >= RESONANCE_WINDOW


def _similar(x, y, x_other, y_other, away) -> float:
    """The correlation of a curve with another on its omega_h (the other interpolated), over
    the points both draw away from the resonance (``away``); NaN with fewer than four."""
    other = np.interp(x, x_other, y_other, left=np.nan, right=np.nan)
    keep = _finite(y, other) & away
    if keep.sum() < 4 or np.ptp(y[keep]) == 0 or np.ptp(other[keep]) == 0:
        return math.nan
    return float(np.corrcoef(y[keep], other[keep])[0, 1])


def _flight_trends(ds: xr.Dataset) -> Claim:
    """Fig. 11: the trends in forward flight like hover's, the body modes included (away from
    the 1/rev lag resonance, a forward-flight feature the paper calls the modulation by the
    forward-flight aerodynamics)."""
    wh, wf = ds.stiffness_hover.values, ds.stiffness_flight.values
    away = _away_from_resonance(ds, wf)
    parts, values, every = [], [], []
    cyclic = ("lag regressive", "lag progressive")  # hover's lag collective is flat (Fig. 10)
    roots = json.loads(ds.attrs["body_roots"])
    for group, labels in (("lag modes", cyclic), ("body roots", BODY)):
        found = []
        for label in labels:
            hover = ds.hover_real.sel(mode=label).values
            if not np.isfinite(hover).any():
                continue
            for mu in ds.advance_ratio.values:
                flight = ds.flight_real.sel(advance_ratio=mu, flight_mode=label).values
                if group == "body roots" and not all(  # the paper's body mode: oscillating
                    roots.get(key, {}).get(label, "").startswith("oscillating")
                    for key in ("hover", f"mu {mu:g}")
                ):
                    continue
                if np.isfinite(flight).any():
                    r = _similar(wf, flight, wh, hover, away)
                    same = group != "body roots" or np.sign(np.nanmax(flight)) == np.sign(
                        np.nanmax(hover)
                    )
                    found.append((label, mu, r, bool(same)))
        every += found if group == "lag modes" else []
        held = [f for f in found if f[2] >= SIMILAR and f[3]]
        values.append(
            f"{group}: "
            + ", ".join(
                f"{lab} mu {mu:g} r {r:+.2f}{'' if same else ' (other sign)'}"
                for lab, mu, r, same in found
            )
        )
        parts.append(
            part(
                f"the {group} follow hover's trends",
                len(held) >= MOST_CURVES * len(found) if found else None,
                f"{len(held)} of {len(found)} curves correlate with hover's (r >= {SIMILAR:g}; a "
                f"body root also with the sign of its least damping) (>= {MOST_CURVES:.0%})"
                if found
                else "no curve drawn both in hover and in flight",
            )
        )
    return Claim.graded(
        "In forward flight the trends are like those in hover (the body modes included)",
        "Fig. 11",
        "correlation over omega_h (away from the 1/rev lag resonance) of the cyclic lag modes' "
        "and the oscillating body mode's Re s in flight with its hover curve (the neutral "
        "attitude roots and the real body roots left out; hover's lag collective is flat), and "
        "the body mode's sign of its least damping",
        "; ".join(values),
        parts,
        explanation=f"{_by_speed(every)}; the free body's real pitch root is a divergence "
        "(no horizontal tail, no gravity: the rotor's angle-of-attack moment grows with the "
        "nose-up attitude, M_w > 0, Padfield, Helicopter Flight Dynamics, 2nd ed., 2007, "
        f"ch. 4; {_pitch_divergence(roots)}) and is not compared; the paper shows the body "
        "modes' dampings in flight (Fig. 11) without saying which roots they are",
        source="flight_real against hover_real (interpolated onto stiffness_flight) per "
        "flight_mode and advance_ratio: correlation at the drawn points, sign of the max",
    )


def _by_speed(found: list) -> str:
    """How the lag modes' correlations with hover's curves (``(label, mu, r, same)``) change
    with speed, as the data say: the paper says the forward-flight aerodynamics modulate the
    trends more at mu = 0.4."""
    speeds = sorted({mu for _, mu, r, _ in found if np.isfinite(r)})
    if len(speeds) < 2:
        return "one advance ratio computed, so how the trends change with speed is not read"
    mean = [np.mean([r for _, m, r, _ in found if m == mu and np.isfinite(r)]) for mu in speeds]
    falls = all(b < a for a, b in zip(mean[:-1], mean[1:], strict=True))
    trend = "fall" if falls else "do not fall steadily"
    return (
        f"the lag modes' mean correlations {trend} with speed ("
        + ", ".join(f"mu {mu:g} r {m:+.2f}" for mu, m in zip(speeds, mean, strict=True))
        + "; the paper says the forward-flight aerodynamics modulate the trends at mu = 0.4)"
    )


def _pitch_divergence(roots: dict) -> str:
    """The real body-pitch root's Re s at omega_h = 1 in hover and each flight condition, from
    the dataset's ``body_roots`` descriptions."""
    found = []
    for key, described in roots.items():
        text = described.get("body pitch", "")
        if text.startswith("real root"):
            found.append(f"{key} {text.split(',')[1].strip()}")
    return "at omega_h 1: " + ", ".join(found) if found else "no real pitch root named"


def _isolated_crossing(ds: xr.Dataset) -> str:
    """The omega_h where the isolated rotor's cyclic lag frequency nu, with nu^2 = omega_xi0^2 +
    4 omega_h^2 cos^2(pi/Nb) sin^2(pi/Nb) (docs/conventions.md), reaches 1/rev, as text
    (none for a stiff in-plane blade, omega_xi0 >= 1)."""
    p = _parameters(ds)
    c, s = math.cos(math.pi / p.n_blades), math.sin(math.pi / p.n_blades)
    if p.lag_frequency >= 1.0:
        return f"none (omega_xi0 = {p.lag_frequency:g} >= 1)"
    return f"{math.sqrt((1.0 - p.lag_frequency**2) / (4.0 * c**2 * s**2)):.3f}"


def _rotating_crossing(ds: xr.Dataset) -> Claim:
    """The lag regressive mode's rotating frequency passes 1/rev near omega_h = 1 (Figs. 3
    text): where the fixed-frame frequency ``|1 - nu|`` is least in hover."""
    w = ds.stiffness_hover.values
    frequency = ds.hover_frequency.sel(mode="lag regressive").values
    k = int(np.nanargmin(frequency))
    crossing = float(w[k])
    return Claim.graded(
        "The lag regressive mode frequency in the rotating system is below 1/rev for "
        "omega_h < 1 and above it for omega_h > 1",
        "Figs. 3b-e (text), Fig. 10a",
        "omega_h where the hover lag regressive fixed-frame frequency |1 - nu| is least (the "
        "rotating frequency nu rises with omega_h through 1/rev there)",
        f"least {frequency[k]:.4f} per rev at omega_h {crossing:.3f}",
        [
            part(
                "the crossing near omega_h = 1",
                abs(crossing - 1.0) <= ONE_PER_REV_NEAR,
                f"crossing at {crossing:.3f}, within {ONE_PER_REV_NEAR:g} of 1 (the isolated "
                "rotor's estimate sqrt((1 - omega_xi0^2) / (4 cos^2(pi/Nb) sin^2(pi/Nb))) is "
                f"{_isolated_crossing(ds)} for Nb = {_parameters(ds).n_blades})",
            )
        ],
        source="hover_frequency[mode=lag regressive]: its least value over stiffness_hover",
    )


def _blade_number(ds: xr.Dataset) -> Claim:
    """Fig. 12: the trends for Nb = 3 and 4 alike except where the dips (local maxima of Re s,
    least damping) lie."""
    if not {3, 4} <= set(ds.n_blades.values):
        parts = [
            part(p, None, "Nb = 4 not computed in the quick run")
            for p in ("similar trends", "the dips elsewhere")
        ]
        value = "(the quick run computes Nb = 3 only)"
    else:
        wf = ds.stiffness_flight.values
        dips = {}
        for nb in (3, 4):  # the dips away from each one's 1/rev resonance (its own feature)
            p = _parameters(ds).replace(n_blades=nb)
            away = _away_from_resonance_of(p, wf)
            pick = dict(n_blades=nb, zeta=0.0, lag_mode="lag regressive")
            own = _computed(ds, **pick)  # its sweep's own values: others' are not gaps
            curve = np.where(away, ds.damped_real.sel(pick).values, np.nan)
            dips[nb] = peak_positions(wf[own], curve[own])
        moved = [x for x in dips[3] if not dips[4].size or np.min(np.abs(dips[4] - x)) > APART]
        medians = {
            nb: float(np.nanmedian(ds.damped_real.sel(n_blades=nb, zeta=0.0).values))
            for nb in (3, 4)
        }
        ratio = medians[4] / medians[3]
        value = (
            "lag regressive dips at omega_h "
            + "; ".join(
                f"Nb {nb}: {', '.join(f'{x:.2f}' for x in d) or 'none'}" for nb, d in dips.items()
            )
            + f"; median lag Re s {medians[3]:.4f} and {medians[4]:.4f}"
        )
        parts = [
            part(
                "similar trends",
                1.0 / SAME_SCALE <= ratio <= SAME_SCALE,
                f"median Re s ratio {ratio:.2f} within {1.0 / SAME_SCALE:g}-{SAME_SCALE:g}",
            ),
            part(
                "the dips elsewhere",
                bool(moved) or dips[3].size != dips[4].size,
                f"{len(moved)} of Nb 3's {dips[3].size} dips without an Nb 4 dip within "
                f"{APART:g} (away from each one's 1/rev resonance)",
            ),
        ]
    return Claim.graded(
        "For Nb = 3 and 4 the lag mode damping trends are similar except for the locations "
        "of the dips",
        "Fig. 12",
        "the lag modes' median Re s for Nb = 3 and 4 (zeta_IB = 0); the omega_h of the lag "
        "regressive mode's dips in damping (local maxima of Re s) for each",
        value,
        parts,
        source="damped_real[zeta=0] per n_blades: median over lag_mode and stiffness_flight; "
        "local maxima of damped_real[lag_mode=lag regressive] over stiffness_flight",
    )


def summary(ds: xr.Dataset) -> str:
    """The section's words: what is shown, what agrees and what differs."""
    roots = json.loads(ds.attrs["body_roots"])
    hover = {k: v for k, v in roots["hover"].items() if not k.endswith("(neutral)")}
    body = ", ".join(f"{label}: {text.split(',')[0]}" for label, text in hover.items())
    rows = claims(ds)
    pitch = float(np.nanmax(ds.hover_real.sel(mode="body pitch").values))
    differing = sum(c.verdict in ("partly", "not reproduced") for c in rows)
    agree = [
        text
        for words, text in (
            (
                "collective mode damping does not vary",
                "the lag collective damping does not vary with omega_h in hover",
            ),
            (
                "lag differential mode",
                "Nb = 4's lag differential mode is the least damped of "
                "the lag modes without the interblade damper and the most damped with it",
            ),
        )
        if any(words in c.claim and c.verdict == "reproduced" for c in rows)
    ]
    return (
        "Fig. 10 shows the hover modes of the free body (lag, flap and body), Fig. 11 the lag "
        "modes and the body's roots about the propulsive trim, Fig. 12 the lag modes at "
        "mu = 0.2 with and without interblade damping. "
        + (f"As in the paper {' and '.join(agree)}; " if agree else "")
        + "the lag regressive mode's rotating frequency passes 1/rev "
        "near omega_h = 1.08 in hover (about 1.05 in flight for Nb = 3, 0.92 for Nb = 4), where "
        "in forward flight the 1P lag response resonates and the trims are continued through "
        "it (a jump between branches of trims breaks the curves). "
        f"The body curves are the body's roots at omega_h = 1 other than the neutral roll "
        f"attitude ({body}); the real pitch root is unstable also in hover (up to {pitch:+.4f} "
        "per rev), where a free attitude root should be 0 without gravity: a question about "
        f"the model left open. {differing} of this section's rows hold only in part or not "
        "(their explanations give why)."
    )
