"""The paper's Figs. 10, 11 and 12: lag and body modes in flight, hover and forward flight.

Baseline in flight (condition air, free body): Fig. 10, frequencies and dampings vs omega_h
about the hover trim (MBC); Fig. 11, the dampings about the propulsive trim at several
advance ratios (Floquet about the periodic trim); Fig. 12, the lag dampings at mu = 0.2 for
Nb = 3 and 4 with zeta_IB = 0 and 4 %. Sweeps tracked (:mod:`analytic.tracking`, from
omega_h = 1 both ways).
"""

from __future__ import annotations

import json
from functools import partial
from types import SimpleNamespace

import numpy as np
import xarray as xr

from analytic.params import RotorBodyParameters
from analytic.stability import modes, modes_many
from comparisons.report.claims import Claim
from comparisons.report.figures._style import colours, outside_legend, two_way
from comparisons.report.figures._sweep import Sweep, align, failures, local_maxima, together

NAME = "fig10-12"
SWEPT = ("stiffness_hover", "stiffness_flight")
"""The dimensions along which the curves are tracked sweeps (tests/test_report.py)."""
TITLE = "Figs. 10-12: lag and body modes in flight (hover and forward flight)"
LAG = ("lag collective", "lag regressive", "lag progressive")
LABELS = (*LAG, "body pitch", "body roll")
DESCRIPTIONS = {
    "hover_frequency": ("fixed-frame frequency about the hover trim, free body", "per rev"),
    "hover_real": ("Re s about the hover trim, free body (> 0 unstable)", "per rev"),
    "differential_real": ("lag differential Re s, Nb = 4, mu = 0.2", "per rev"),
    "flight_real": ("Re s about the propulsive trim (> 0 unstable)", "per rev"),
    "damped_real": ("lag mode Re s about the propulsive trim, mu = 0.2", "per rev"),
    "damped_frequency": ("fixed-frame frequency of the branch of damped_real", "per rev"),
    "stiffness_hover": ("interblade stiffness omega_h of the hover sweep", "per rev"),
    "stiffness_flight": ("interblade stiffness omega_h of the forward-flight sweeps", "per rev"),
    "lag_mode": ("lag mode label (CONVENTIONS.md)", "none"),
}
"""long_name and units of the dataset's names (:mod:`comparisons.report.figures._describe`)."""


def _air_modes(base: RotorBodyParameters, stiffness: float):
    return modes(base.replace(interblade_stiffness=float(stiffness)), "air")


def _air_modes_many(base: RotorBodyParameters, stiffnesses):
    """The modes at many stiffnesses at once (each trim continued from the last)."""
    return modes_many([base.replace(interblade_stiffness=float(w)) for w in stiffnesses], "air")


def _tracked(base: RotorBodyParameters, stiffness: np.ndarray, labels=LABELS) -> Sweep:
    """A sweep over omega_h, computed later with the figure's others (:func:`together`)."""
    return Sweep(
        partial(_air_modes, base),
        stiffness,
        "fig10-12 sweep",
        labels=labels,
        many=partial(_air_modes_many, base),
        later=True,
    )


def compute(params: RotorBodyParameters, quick: bool = False) -> xr.Dataset:
    mus = np.array([0.2]) if quick else np.array([0.1, 0.2, 0.3, 0.4])
    blades = np.array([3]) if quick else np.array([3, 4])
    hover = _tracked(params, np.linspace(0.0, 2.0, 11 if quick else 41))
    grid = np.linspace(0.0, 2.0, 6 if quick else 21)
    bases = [params.replace(advance_ratio=float(mu)) for mu in mus]
    flights = [_tracked(base, grid) for base in bases]
    known = dict(zip(bases, flights, strict=True))  # Fig. 12's Nb 3, zeta 0 is Fig. 11's mu 0.2
    cases = [(int(nb), zeta) for nb in blades for zeta in (0.0, 0.04)]
    lagged = []
    for nb, zeta in cases:
        case = params.replace(n_blades=nb, advance_ratio=0.2, interblade_damping=zeta)
        labels = LAG + (("lag differential",) if nb == 4 else ())
        lagged.append(known.get(case) or _tracked(case, grid, labels))
    flying = list({id(s): s for s in (*flights, *lagged)}.values())
    together([hover, *flying])
    flight_w = align(flying)
    hover_w = hover.values
    hover_f = np.array([hover.frequency(lab) for lab in LABELS]).T
    hover_r = np.array([hover.real(lab) for lab in LABELS]).T
    flight = np.array([[tracked.real(lab) for lab in LABELS] for tracked in flights])
    flight = flight.transpose(0, 2, 1)  # (advance_ratio, stiffness_flight, mode)
    damped = np.zeros((blades.size, 2, flight_w.size, len(LAG)))
    damped_frequency = np.zeros(damped.shape)
    differential = np.full((2, flight_w.size), np.nan)  # Nb = 4's lag differential mode
    for (nb, zeta), tracked in zip(cases, lagged, strict=True):
        i, j = list(blades).index(nb), (0.0, 0.04).index(zeta)
        damped[i, j] = np.array([tracked.real(lab) for lab in LAG]).T
        damped_frequency[i, j] = np.array([tracked.frequency(lab) for lab in LAG]).T
        if nb == 4:
            differential[j] = tracked.real("lag differential")
    return xr.Dataset(
        {
            "hover_frequency": (("stiffness_hover", "mode"), hover_f),
            "hover_real": (("stiffness_hover", "mode"), hover_r),
            "flight_real": (("advance_ratio", "stiffness_flight", "mode"), flight),
            "damped_real": (("n_blades", "zeta", "stiffness_flight", "lag_mode"), damped),
            "damped_frequency": (
                ("n_blades", "zeta", "stiffness_flight", "lag_mode"),
                damped_frequency,
            ),
            "differential_real": (("zeta", "stiffness_flight"), differential),
        },
        coords={
            "stiffness_hover": hover_w,
            "stiffness_flight": flight_w,
            "advance_ratio": mus,
            "n_blades": blades,
            "zeta": [0.0, 0.04],
            "mode": list(LABELS),
            "lag_mode": list(LAG),
        },
        attrs={
            "parameters": json.dumps(params.as_dict()),
            "condition": "air (free body): hover trim and propulsive trim",
            "units": "frequencies per rev (fixed frame); Re s per rev",
            "failures": failures([hover, *flights, *lagged]),
        },
    )


def plot(ds: xr.Dataset):
    """Fig. 10 (hover, colour the mode); Fig. 11 (colour the advance ratio, line style the
    mode); Fig. 12 one panel per Nb (colour the lag mode, line style zeta_IB); legends
    outside the axes."""
    import matplotlib.pyplot as plt

    nbs = list(ds.n_blades.values)
    width = max(2, len(nbs))  # every mosaic row as wide: the Nb panels share the last
    fig, axes = plt.subplot_mosaic(
        [
            ["f10a"] * (width // 2) + ["f10b"] * (width - width // 2),
            ["f11"] * width,
            [f"f12_{nbs[k * len(nbs) // width]}" for k in range(width)],
        ],
        figsize=(11, 12),
        constrained_layout=True,
    )
    w = ds.stiffness_hover.values
    for label, colour in zip(LABELS, colours(len(LABELS), ordered=False), strict=True):
        axes["f10a"].plot(w, ds.hover_frequency.sel(mode=label), color=colour, label=label)
        axes["f10b"].plot(w, ds.hover_real.sel(mode=label), color=colour, label=label)
    axes["f10a"].set_title("Fig. 10a: frequencies, hover", fontsize="medium")
    axes["f10a"].set_ylabel("frequency (per rev, fixed frame)")
    axes["f10b"].set_title("Fig. 10b: dampings, hover", fontsize="medium")
    axes["f10b"].set_ylabel("Re s (per rev, > 0 unstable)")
    outside_legend(axes["f10b"])
    wf = ds.stiffness_flight.values
    mus = [f"mu {mu:g}" for mu in ds.advance_ratio.values]
    shown = ("lag collective", "lag regressive", "body pitch", "body roll")
    curves = {
        (f"mu {mu:g}", label): ds.flight_real.sel(advance_ratio=mu, mode=label)
        for mu in ds.advance_ratio.values
        for label in shown
    }
    two_way(axes["f11"], wf, curves, mus, list(shown), "advance ratio", "mode")
    axes["f11"].set_title("Fig. 11: dampings in forward flight", fontsize="medium")
    axes["f11"].set_ylabel("Re s (per rev, > 0 unstable)")
    for nb in nbs:
        ax = axes[f"f12_{nb}"]
        zetas = [f"{z:.0%}" for z in ds.zeta.values]
        curves = {
            (label, f"{z:.0%}"): ds.damped_real.sel(n_blades=nb, zeta=z, lag_mode=label)
            for z in ds.zeta.values
            for label in LAG
        }
        names = list(LAG)
        if nb == 4:  # the differential mode exists for an even Nb (a claim is about it)
            names.append("lag differential")
            for z in ds.zeta.values:
                curves[("lag differential", f"{z:.0%}")] = ds.differential_real.sel(zeta=z)
        two_way(ax, wf, curves, names, zetas, "mode", "zeta_IB", ordered=False)
        ax.set_title(f"Fig. 12: lag dampings, mu = 0.2, Nb = {nb}", fontsize="medium")
        ax.set_ylabel("Re s (per rev, > 0 unstable)")
    for key, ax in axes.items():
        if key != "f10a":
            ax.axhline(0.0, color="k", lw=0.5)
        ax.set_xlabel("interblade stiffness omega_h (per rev)")
    fig.suptitle(TITLE, fontsize="medium")
    return fig


def claims(ds: xr.Dataset) -> list[Claim]:
    m = _measures(ds)
    return [*_claims_1(ds, m), *_claims_2(ds, m)]


def _measures(ds: xr.Dataset) -> SimpleNamespace:
    """The quantities the claims read from the dataset."""
    collective_hover = float(np.ptp(ds.hover_real.sel(mode="lag collective").values))
    mus = ds.advance_ratio.values
    top = float(mus.max())
    collective_flight = float(
        np.ptp(ds.flight_real.sel(advance_ratio=top, mode="lag collective").values)
    )
    zeta0 = ds.damped_real.sel(zeta=0.0)
    zeta4 = ds.damped_real.sel(zeta=0.04)
    cyclic = ["lag regressive", "lag progressive"]
    # where a cyclic pair is overdamped (two real roots, fixed-frame frequency 0: where its
    # rotating frequency passes 1/rev, beside the free body's real roots) it has no damping
    # ratio to compare; its Re s is the larger real root, which the tracker may take from the
    # body's: those points are left out
    frequency = ds.damped_frequency.sel(lag_mode=cyclic)
    order = ("n_blades", "stiffness_flight", "lag_mode")
    own = (frequency > 1e-9).all(dim="zeta").transpose(*order).values
    lower = (zeta4 < zeta0).sel(lag_mode=cyclic).transpose(*order).values
    up = bool(np.all(lower[own]))
    overdamped = int((~own).sum())
    collective_change = float(
        np.abs(zeta4.sel(lag_mode="lag collective") - zeta0.sel(lag_mode="lag collective")).max()
    )
    change = (zeta0 - zeta4).sel(lag_mode=cyclic).transpose(*order).values
    cyclic_change = float(np.where(own, change, np.inf).min())
    regressive = ds.hover_real.sel(mode="lag regressive").values
    peaks = local_maxima(regressive)
    progressive_dips = local_maxima(ds.hover_real.sel(mode="lag progressive").values)
    w = ds.stiffness_hover.values
    body = {b: ds.hover_real.sel(mode=b).values for b in ("body pitch", "body roll")}
    # "fairly constant except a mild dip around omega_h = 1.1": the body mode's least damping
    # (largest Re s) over omega_h = 0.5..2 and where it is
    window = w >= 0.5
    body_dip = {b: float(w[window][np.argmax(v[window])]) for b, v in body.items()}
    dip_near = any(abs(x - 1.1) <= 0.2 for x in body_dip.values())
    diff = ds.differential_real.values
    has_differential = bool(np.isfinite(diff).all())
    if has_differential:
        others0 = zeta0.sel(n_blades=4).values  # (stiffness, lag_mode)
        others4 = zeta4.sel(n_blades=4).values
        lower_somewhere = bool(np.any(diff[0] > others0.max(axis=-1)))
        highest_damped = bool(np.all(diff[1] <= others4.min(axis=-1)))
        differential_value = (
            f"zeta_IB 0: least damped of the lag modes at {int(np.sum(diff[0] > others0.max(-1)))}"
            f" of {diff.shape[1]} omega_h; zeta_IB 4 %: most damped at "
            f"{int(np.sum(diff[1] <= others4.min(-1)))} of {diff.shape[1]}"
        )
    else:
        lower_somewhere = highest_damped = False
        differential_value = "(quick: Nb = 3 only)"
    return SimpleNamespace(**{k: v for k, v in locals().items() if k != "ds"})


def _claims_1(ds: xr.Dataset, m: SimpleNamespace) -> list[Claim]:
    """The lag differential, collective and damper rows."""
    return [
        Claim(
            "The lag differential mode of the even-bladed rotor is less damped than the other "
            "lag modes in some ranges of omega_h with zeta_IB = 0, and the most damped with "
            "zeta_IB = 4 % (the interblade damper is most effective on it)",
            "Fig. 12 (Nb = 4)",
            "Re s of the lag differential mode against the lag collective, regressive and "
            "progressive modes, mu = 0.2",
            m.differential_value,
            "reproduced" if m.lower_somewhere and m.highest_damped else "partly",
            ""
            if m.lower_somewhere and m.highest_damped
            else (
                "the quick run computes Nb = 3 only"
                if not m.has_differential
                else "see the counts: the ordering does not hold at every omega_h"
            ),
            source=(
                "differential_real against damped_real[n_blades=4] per zeta over stiffness_flight"
            ),
        ),
        Claim(
            "In hover the lag progressive mode damping shows a dip with omega_h (coupling with "
            "the flap progressive mode)",
            "Fig. 10",
            "local maxima of the lag progressive Re s over omega_h = 0..2",
            f"{m.progressive_dips}",
            "reproduced" if m.progressive_dips >= 1 else "not reproduced",
            "" if m.progressive_dips >= 1 else "no dip on this grid",
            source=(
                "hover_real[mode=lag progressive] over stiffness_hover: local maxima (prominence 5"
                " % of range)"
            ),
        ),
        Claim(
            "In hover the body mode damping is fairly constant over omega_h except a mild dip "
            "around omega_h = 1.1 (coupling with the lag regressive mode)",
            "Fig. 10",
            "omega_h of the least body damping over omega_h = 0.5..2, and the range of Re s",
            ", ".join(
                f"{b}: {m.body_dip[b]:.2f} (range {np.ptp(v[m.window]):.1e})"
                for b, v in m.body.items()
            ),
            "reproduced" if m.dip_near else "partly",
            "" if m.dip_near else "the least body damping is not near omega_h = 1.1",
            source=(
                "hover_real[mode=body pitch/body roll] over stiffness_hover >= 0.5: where the max "
                "is, and the range"
            ),
        ),
    ]


def _claims_2(ds: xr.Dataset, m: SimpleNamespace) -> list[Claim]:
    """The hover and flight trend rows."""
    return [
        Claim(
            "In hover (flight) the lag regressive mode damping shows two dips with omega_h",
            "Fig. 10",
            "local maxima of the lag regressive Re s over omega_h = 0..2 (dips in damping)",
            f"{m.peaks}",
            "reproduced" if m.peaks == 2 else "partly",
            "" if m.peaks == 2 else f"{m.peaks} dips here on this grid (see Fig. 10b)",
            source=(
                "hover_real[mode=lag regressive] over stiffness_hover: local maxima (prominence 5 "
                "% of range)"
            ),
        ),
        Claim(
            "In hover the collective mode damping does not vary with omega_h",
            "Fig. 10",
            "range of the lag collective Re s over omega_h = 0..2, hover, flight",
            f"{m.collective_hover:.2e} per rev",
            "reproduced" if m.collective_hover < 1e-6 else "not reproduced",
            source="hover_real[mode=lag collective]: range over stiffness_hover",
        ),
        Claim(
            "At mu = 0.4 even the collective mode damping is significantly influenced by omega_h",
            "Fig. 11",
            f"range of the lag collective Re s over omega_h at mu = {m.top:g} (hover: see Fig. 10)",
            f"{m.collective_flight:.2e} per rev",
            "reproduced" if m.top >= 0.4 and m.collective_flight > 1e-4 else "partly",
            "" if m.top >= 0.4 else "the quick run stops at mu = 0.2; the full report checks 0.4",
            source=(
                "flight_real[mode=lag collective] at the largest advance_ratio: range over "
                "stiffness_flight"
            ),
        ),
        Claim(
            "With interblade element damping the lag mode dampings bodily move up (more "
            "stable) for Nb = 3 and 4",
            "Fig. 12",
            "Re s with zeta_IB = 4 % against 0 at every omega_h, mu = 0.2: regressive and "
            "progressive lower; largest change of the collective",
            f"cyclic modes all lower: {m.up} (by at least {m.cyclic_change:.1e} per rev); "
            f"largest collective change {m.collective_change:.1e} per rev "
            f"(Nb {', '.join(str(n) for n in ds.n_blades.values)}; {m.overdamped} points where a "
            "cyclic pair is overdamped left out)",
            "partly" if m.up else "not reproduced",
            "the cyclic lag modes move up as stated; the collective one hardly moves: in "
            "collective lag every pin turns with its blade by the same angle about the shaft, "
            "the element's length does not change (to first order) and its damper has nothing "
            "to act on (in forward flight the periodic coefficients couple it weakly to the "
            "cyclic modes: the small change above; in hover it is zero, Fig. 10 row)",
            source=(
                "damped_real at zeta 0.04 against zeta 0 where damped_frequency > 0 at both, "
                "every n_blades, lag_mode and "
                "stiffness_flight"
            ),
        ),
        _body_in_flight(ds),
    ]


def _body_in_flight(ds: xr.Dataset) -> Claim:
    """The paper: the trends in forward flight are like hover's. Its figures show the lag
    modes; the free body's pitch and roll about the propulsive trim are measured here."""
    mus = ds.advance_ratio.values
    pitch = [float(ds.flight_real.sel(advance_ratio=mu, mode="body pitch").max()) for mu in mus]
    roll = [float(ds.flight_real.sel(advance_ratio=mu, mode="body roll").max()) for mu in mus]
    stable = max(pitch) < 0.0 and max(roll) < 0.0
    return Claim(
        "In forward flight the trends are like those in hover (the body modes included)",
        "Fig. 11",
        "largest Re s over omega_h of body pitch and body roll about the propulsive trim",
        "; ".join(
            f"mu {mu:g}: pitch {p:+.4f}, roll {r:+.4f}"
            for mu, p, r in zip(mus, pitch, roll, strict=True)
        ),
        "reproduced" if stable else "partly",
        ""
        if stable
        else "the lag modes follow hover's trends, but the free body is not stable in forward "
        "flight: the model, like the paper's, has no horizontal tail, so the rotor's "
        "angle-of-attack instability (its pitching moment grows with the body's nose-up "
        "attitude, M_w > 0: Padfield, Helicopter Flight Dynamics, 2nd ed., 2007, ch. 4) "
        "makes body pitch diverge, more with speed; body roll has no restoring moment in free "
        "flight without gravity (Re s 0 to round-off)"
        + (
            "; the positive roll value is not explained yet (the roll branch near the lag "
            "regressive mode's zero frequency)"
            if max(roll) > 1e-6
            else ""
        )
        + ". The paper does not show the body modes in flight",
        source=(
            "flight_real[mode=body pitch/body roll]: max over stiffness_flight per advance_ratio"
        ),
    )
