"""The paper's Figs. 2, 3 and 4: loads of the trimmed rotor over azimuth and along the span.

Baseline (Table 1, Nb = 3, omega_xi0 = 0.35), propulsive trim in flight (hover and forward
flight), for several omega_h: blade 1's flap root moment (Fig. 2), lag root moment (Figs.
3a-e) and element 1's force (Figs. 3f-j) over a revolution, and at mu = 0.2 the lag moment
along blade 1's span at four azimuths (Fig. 4). The eps^2 ordering of the paper; the flap
claim is checked with the exact equations too (the effect is third order in the angles).
Fig. 2 is drawn as the flap moment's difference from the baseline's (the curves themselves
coincide within a line width), with the exact equations' hover difference. The quick run
computes the same omega_h (:data:`STIFFNESS`) at mu = 0 and 0.2 only.

Each claim is graded from its stated parts (:func:`rotorbody.report.claims.grade`); the
tolerances are the module's constants, each with where it comes from.
"""

from __future__ import annotations

import json
import math

import numpy as np
import xarray as xr

from rotorbody.loads import lag_moment_distribution, root_loads
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.system import RotorBodySystem
from rotorbody.report.claims import Claim, part
from rotorbody.trim.marching import stable_steps
from rotorbody.trim.propulsive import propulsive_trim

NAME = "fig2-4"
TITLE = "Figs. 2-4: flap and lag root moments, element force, spanwise lag moment"
SPAN_POINTS = 21  # stations of the spanwise lag moment, hinge to tip
AZIMUTHS_DEG = (0, 90, 180, 270)
STIFFNESS = (0.0, 0.4, 0.8, 1.2, 2.0)
"""omega_h of the curves: the paper's 0.4, 0.8, 1.2 of Figs. 3b-e and 2.0 past the resonance
(the higher-harmonic row), against the baseline 0."""
DAMPED_STIFFNESS, DAMPED_ZETA = 1.2, 0.04  # element damping check at mu = 0.2 (Fig. 3 text)
DESCRIPTIONS = {
    "lag_moment_span_hover": ("lag bending moment along blade 1, hover", "I_b Omega^2"),
    "lag_moment_span": ("lag bending moment along blade 1, forward flight", "I_b Omega^2"),
    "hover_flap_moment_exact": ("flap root moment in hover, exact ordering", "I_b Omega^2"),
    "damped_interblade_force": ("element 1 force with interblade damping", "rho pi R^4 Omega^2"),
    "flap_root_moment": ("blade 1 flap root moment", "I_b Omega^2"),
    "lag_root_moment": ("blade 1 lag root moment", "I_b Omega^2"),
    "interblade_force": ("element 1 axial force (tension > 0)", "rho pi R^4 Omega^2"),
    "span": ("distance from the hinge along blade 1", "R"),
    "station_azimuth": ("azimuth of blade 1 at the spanwise moment", "deg"),
}
"""long_name and units of the dataset's names (:mod:`rotorbody.report.figures._describe`)."""


def compute(params: RotorBodyParameters, quick: bool = False) -> xr.Dataset:
    """The figure's dataset: the trimmed loads over azimuth per advance ratio and omega_h, the
    spanwise lag moments, the exact hover flap moments and the damped element forces."""
    span_stations = np.linspace(0.0, 1.0 - params.hinge_offset, SPAN_POINTS)
    mus = np.array([0.0, 0.2]) if quick else np.array([0.0, 0.1, 0.2, 0.3, 0.4])
    stiffness = np.asarray(STIFFNESS)  # quick too: the rows at low and high omega_h need them
    # RK4 steps per rev: 24 for the rigid blade, more for a blade model with higher
    # frequencies (the largest any case needs, so every case shares the azimuths)
    steps = max(
        stable_steps(RotorBodySystem(params.replace(interblade_stiffness=float(w)), "air"))
        for w in stiffness
    )
    azimuth = 2 * math.pi * np.arange(steps) / steps
    shape = (mus.size, stiffness.size, steps)
    flap, lag, force = np.zeros(shape), np.zeros(shape), np.zeros(shape)
    span = np.zeros((stiffness.size, len(AZIMUTHS_DEG), span_stations.size))
    span_hover = np.zeros_like(span)
    pick = [round(a / 360 * steps) for a in AZIMUTHS_DEG]
    for i, mu in enumerate(mus):
        for j, w in enumerate(stiffness):
            trim = propulsive_trim(
                params.replace(advance_ratio=float(mu), interblade_stiffness=float(w)), steps=steps
            )
            loads = root_loads(trim)
            flap[i, j], lag[i, j], force[i, j] = (
                loads.flap_root_moment,
                loads.lag_root_moment,
                loads.interblade_force,
            )
            if math.isclose(mu, 0.2):
                span[j] = lag_moment_distribution(trim, span_stations)[pick]
            if mu == 0.0:
                span_hover[j] = lag_moment_distribution(trim, span_stations)[pick]
    exact = _exact_hover_flap(params, stiffness, steps)
    damped = _damped_forces(params, steps)
    return xr.Dataset(
        {
            "lag_moment_span_hover": (
                ("interblade_stiffness", "station_azimuth", "span"),
                span_hover,
            ),
            "damped_interblade_force": (("zeta", "azimuth"), np.array(list(damped.values()))),
            "flap_root_moment": (("advance_ratio", "interblade_stiffness", "azimuth"), flap),
            "lag_root_moment": (("advance_ratio", "interblade_stiffness", "azimuth"), lag),
            "interblade_force": (("advance_ratio", "interblade_stiffness", "azimuth"), force),
            "lag_moment_span": (("interblade_stiffness", "station_azimuth", "span"), span),
            "hover_flap_moment_exact": (("interblade_stiffness",), np.array(exact)),
        },
        coords={
            "advance_ratio": mus,
            "interblade_stiffness": stiffness,
            "azimuth": np.degrees(azimuth),  # in the unit the plots use
            "station_azimuth": np.asarray(AZIMUTHS_DEG, dtype=float),
            "zeta": [0.0, DAMPED_ZETA],
            "span": span_stations,
        },
        attrs={
            "parameters": json.dumps(params.as_dict()),
            "condition": "air (propulsive trim)",
            "units": "moments per I_b Omega^2; force F / (rho pi R^4 Omega^2); span x from the "
            "hinge per R; azimuth of blade 1, deg",
        },
    )


def _exact_hover_flap(params: RotorBodyParameters, stiffness, steps: int) -> list[float]:
    """The mean hover flap root moment with the exact equations, per omega_h (Fig. 2 row)."""
    return [
        float(
            np.mean(
                root_loads(
                    propulsive_trim(
                        params.replace(interblade_stiffness=float(w)), steps=steps, ordering="exact"
                    )
                ).flap_root_moment
            )
        )
        for w in stiffness
    ]


def _damped_forces(params: RotorBodyParameters, steps: int) -> dict:
    """The element force at mu = 0.2 without and with the element damper (Fig. 3 text)."""
    return {
        zeta: root_loads(
            propulsive_trim(
                params.replace(
                    advance_ratio=0.2,
                    interblade_stiffness=DAMPED_STIFFNESS,
                    interblade_damping=zeta,
                ),
                steps=steps,
            )
        ).interblade_force
        for zeta in (0.0, DAMPED_ZETA)
    }


def plot(ds: xr.Dataset):
    """Fig. 2 as the flap root moment's difference from the baseline's (omega_h = 0) over
    azimuth, with the exact equations' hover difference dashed (eps^2: none); Figs. 3a-j the
    lag root moment and element force over azimuth; Fig. 4 the lag moment along the span."""
    import matplotlib.pyplot as plt

    mus = ds.advance_ratio.values
    fig, axes = plt.subplots(
        4, mus.size, figsize=(3.0 * mus.size, 10), squeeze=False, constrained_layout=True
    )
    psi = ds.azimuth.values  # deg
    _plot_flap_difference(axes[0], ds)
    rows = (
        ("lag_root_moment", "Fig. 3a-e: M_xi / I_b Omega^2"),
        ("interblade_force", "Fig. 3f-j: F_IB / rho pi R^4 Omega^2"),
    )
    for col, mu in enumerate(mus):
        for row, (name, label) in enumerate(rows, start=1):
            ax = axes[row, col]
            for w in ds.interblade_stiffness.values:
                ax.plot(
                    psi,
                    ds[name].sel(advance_ratio=mu, interblade_stiffness=w),
                    label=f"omega_h = {w:g}",
                )
            ax.set_title(f"mu = {mu:g}", fontsize="small")
            ax.set_ylabel(label if col == 0 else label.split(": ")[-1], fontsize="x-small")
            ax.set_xlabel("psi (deg)", fontsize="small")
    axes[1, 0].legend(fontsize="xx-small")
    shown = _span_stiffnesses(ds.interblade_stiffness.values, mus.size)
    for col, w in enumerate(shown):
        ax = axes[3, col]
        for a in ds.station_azimuth.values:
            ax.plot(
                ds.span,
                ds.lag_moment_span.sel(interblade_stiffness=w, station_azimuth=a),
                label=f"psi = {a:.0f} deg",
            )
        ax.axvline(_attachment(ds), color="k", lw=0.6, ls=":")
        ax.set_title(f"Fig. 4: mu = 0.2, omega_h = {w:g}", fontsize="small")
        ax.set_xlabel("x from the hinge (per R)", fontsize="small")
        ax.set_ylabel("lag moment / I_b Omega^2", fontsize="x-small")
    axes[3, 0].legend(fontsize="xx-small")
    for ax in axes[3, len(shown) :]:
        ax.axis("off")
    fig.suptitle(TITLE, fontsize="medium")
    return fig


def _plot_flap_difference(axes, ds: xr.Dataset) -> None:
    """Fig. 2's row: per advance ratio the flap root moment minus the baseline's over azimuth
    (eps^2, solid); in hover also the exact equations' difference (dashed). The colours are
    those of the omega_h of the rows below (their legend is in the hover lag panel)."""
    from matplotlib.lines import Line2D

    psi = ds.azimuth.values
    stiffness = ds.interblade_stiffness.values
    exact = ds.hover_flap_moment_exact.values
    for col, mu in enumerate(ds.advance_ratio.values):
        ax = axes[col]
        flap = ds.flap_root_moment.sel(advance_ratio=mu)
        baseline = flap.sel(interblade_stiffness=0.0).values
        for k, w in enumerate(stiffness):
            ax.plot(psi, flap.sel(interblade_stiffness=w).values - baseline, color=f"C{k}")
            if mu == 0.0:
                ax.axhline(exact[k] - exact[0], color=f"C{k}", ls="--", lw=1.0)
        ax.axhline(0.0, color="k", lw=0.4)
        ax.set_title(f"mu = {mu:g}", fontsize="small")
        label = "Fig. 2: (M_beta - baseline's) / I_b Omega^2"
        ax.set_ylabel(label if col == 0 else label.split(": ")[-1], fontsize="x-small")
        ax.set_xlabel("psi (deg)", fontsize="small")
    styles = [
        Line2D([], [], color="k", label="eps^2 equations"),
        Line2D([], [], color="k", ls="--", label="exact equations (hover)"),
    ]
    axes[0].legend(handles=styles, fontsize="xx-small", loc="center left")


def _span_stiffnesses(stiffness: np.ndarray, columns: int) -> list[float]:
    """The omega_h of Fig. 4's panels: all where they fit, else the baseline and the paper's
    high-force cases 0.8 and 1.2 (Fig. 4's text) first."""
    values = [float(w) for w in stiffness]
    if len(values) <= columns:
        return values
    first = [w for w in values if w in (0.0, 0.8, 1.2)]
    return sorted((first + [w for w in values if w not in first])[:columns])


def _attachment(ds: xr.Dataset) -> float:
    """The interblade pins' distance h from the hinge, from the parameters that made ds."""
    return json.loads(ds.attrs["parameters"])["interblade_attachment"]


def _one_per_rev(values: np.ndarray) -> complex:
    """The 1/rev Fourier coefficient of ``values`` over one revolution."""
    return np.fft.fft(values)[1] / values.size


def _above_one_per_rev(values: np.ndarray) -> float:
    """The RMS over azimuth of what is left of ``values`` without its mean and 1/rev parts:
    its harmonic content above 1/rev."""
    spectrum = np.fft.rfft(values)
    spectrum[:2] = 0.0
    return float(np.sqrt(np.mean(np.fft.irfft(spectrum, values.size) ** 2)))


def _phase_change(a: np.ndarray, b: np.ndarray) -> float:
    """The change of the 1/rev harmonic's phase from ``a`` to ``b``, deg in [0, 180]."""
    change = abs(math.degrees(np.angle(_one_per_rev(b)) - np.angle(_one_per_rev(a)))) % 360
    return min(change, 360 - change)


def _has(ds: xr.Dataset, *stiffness: float) -> bool:
    """Whether ``ds`` holds every omega_h in ``stiffness``."""
    return all(np.isclose(ds.interblade_stiffness.values, w).any() for w in stiffness)


def _forward(ds: xr.Dataset) -> list[float]:
    """The advance ratios of ``ds`` in forward flight (mu > 0)."""
    return [float(mu) for mu in ds.advance_ratio.values if mu > 0]


def _lag(ds: xr.Dataset, mu: float, w: float) -> np.ndarray:
    """Blade 1's lag root moment over azimuth at advance ratio ``mu`` and omega_h = ``w``."""
    return ds.lag_root_moment.sel(advance_ratio=mu, interblade_stiffness=w).values


# Tolerances of the claims, each with where it comes from.
SAME_TOLERANCE = 1e-3
""""does not influence", "the same": a difference under a thousandth of the quantity's largest
magnitude, below a line width of the paper's plots and far above the trims' convergence (their
residual is under 1e-10)."""
CONSTANT_TOLERANCE = 1e-9
""""constant over the azimuth": a peak-to-peak under 1e-9 of the largest magnitude, round-off of
the trimmed periodic state (measured 1e-16 to 1e-13) with a wide margin."""
STATION = 0.05
"""Fig. 4 "near the attachment point": within one station of the spanwise grid, 0.05 R."""
STEEP_FACTOR = 2.0
"""Fig. 4 "increases gradually from the tip ... drops steeply beyond": the slope of ``|M|`` between
the attachment point and the root at least twice its mean slope from the tip to the point."""
SMALL_FRACTION = 0.5
"""Fig. 3g "quite small compared with that of omega_h = 0.8": under half its peak-to-peak."""
PHASE_TOLERANCE_DEG = 30.0
""""a phase shift of 180 deg", read off the paper's curves: within 30 deg (a twelfth of a
revolution) of 180 deg."""
APPRECIABLE = 0.1
"""Fig. 3 text, the damper "does not result in appreciable changes": a change under 10 % of the
undamped force's peak-to-peak."""
SIGNIFICANT_FACTOR = 1.5
""""significantly higher" than the baseline: a peak-to-peak at least 1.5 times the baseline's;
the same factor either way bounds "close to the magnitude of the baseline", and an "increase" of
the higher harmonics is by at least this factor, so that one scale reads the three phrases."""
SEVERAL = 2.0
""""several times higher": at least twice."""
TREND_CORRELATION = 0.99
"""Fig. 2 "trends ... very similar to those of the baseline": a correlation over azimuth with the
baseline's curve of at least 0.99 (under 2 % of the curve's variance is not the baseline's
shape)."""
DECREASE_TOLERANCE = 1e-8
"""A "decrease": lower than the baseline by more than 1e-8 of its value, above the trims'
convergence (residual under 1e-10)."""
CLOSE_TO_BASELINE = 0.05
"""Figs. 3b-e "very close to that of the baseline" at low omega_h: the largest difference over
azimuth under 5 % of the baseline's largest ``|moment|`` (the scale of the paper's plot); between
omega_h 0.4, which the paper calls very close (2 % here), and 0.8, a significant increase in
the paper (17 % here)."""


def claims(ds: xr.Dataset) -> list[Claim]:
    """The figure's rows of the claims table, each graded from its parts."""
    return [
        _hover_lag_claim(ds),
        _hover_span_claim(ds),
        _span_peak_claim(ds),
        _force_claim(ds),
        _damper_claim(ds),
        _forward_flap_claim(ds),
        _amplification_claim(ds),
        _low_stiffness_lag_claim(ds),
        _higher_harmonics_claim(ds),
        _hover_force_increase_claim(ds),
        _hover_force_constant_claim(ds),
        _lag_phase_claim(ds),
        _attachment_ratio_claim(ds),
        _hover_flap_claim(ds),
    ]


def _hover_lag_claim(ds: xr.Dataset) -> Claim:
    """Fig. 3a: in hover the lag root moment is the collective response, the same at any
    omega_h."""
    hover = ds.lag_root_moment.sel(advance_ratio=0.0).values  # (omega_h, azimuth)
    scale = max(float(np.abs(hover).max()), 1e-300)
    spread = float(np.ptp(hover.mean(axis=-1)) / scale)
    wobble = float(np.ptp(hover, axis=-1).max() / scale)
    return Claim.graded(
        "In hover (collective lag response only) the interblade stiffness does not influence "
        "the lag root moments",
        "Fig. 3a",
        "spread over omega_h of the mean hover lag root moment, per its largest magnitude",
        f"{spread:.1e} (peak-to-peak over azimuth {wobble:.1e})",
        [
            part(
                "collective response only: the hover lag root moment is constant over azimuth",
                wobble < CONSTANT_TOLERANCE,
                f"peak-to-peak per largest magnitude {wobble:.1e} < {CONSTANT_TOLERANCE:g}",
            ),
            part(
                "omega_h does not influence the hover lag root moment",
                spread < SAME_TOLERANCE,
                f"spread of the mean over omega_h per largest magnitude {spread:.1e} < "
                f"{SAME_TOLERANCE:g}",
            ),
        ],
        source="lag_root_moment over azimuth at advance_ratio 0, mean and peak-to-peak per "
        "interblade_stiffness",
    )


def _hover_span_claim(ds: xr.Dataset) -> Claim:
    """Fig. 4 (text): in hover the spanwise lag moment does not depend on omega_h."""
    span = ds.lag_moment_span_hover.values
    spread = float(np.abs(span - span[:1]).max() / max(np.abs(span).max(), 1e-300))
    return Claim.graded(
        "In hover the lag moment distribution over the span is the same as the baseline's "
        "for any omega_h (the elements' forces on either side of a blade cancel)",
        "Fig. 4 (text)",
        "largest difference of the hover spanwise lag moment from omega_h = 0's, per its "
        "largest magnitude",
        f"{spread:.1e}",
        [
            part(
                "the hover distribution is the baseline's at every omega_h",
                spread < SAME_TOLERANCE,
                f"largest difference per largest magnitude {spread:.1e} < {SAME_TOLERANCE:g}",
            )
        ],
        source="lag_moment_span_hover per interblade_stiffness against 0's",
    )


def _span_profile(ds: xr.Dataset, w: float) -> dict:
    """Fig. 4 at omega_h = w: the station of the largest ``|lag moment|`` (any azimuth), and at
    the azimuth of that largest moment whether ``|M|`` rises monotonically from the tip to the
    attachment point and its slopes inboard and outboard of the point."""
    span = ds.span.values
    moments = np.abs(ds.lag_moment_span.sel(interblade_stiffness=w).values)  # (azimuth, x)
    h = _attachment(ds)
    at = int(np.argmin(np.abs(span - h)))
    profile = moments[int(np.argmax(moments.max(axis=1)))]
    rises = bool(np.all(np.diff(profile[at:]) <= 1e-12 * profile.max()))
    inboard = (profile[at] - profile[0]) / max(span[at] - span[0], 1e-300)
    outboard = (profile[at] - profile[-1]) / max(span[-1] - span[at], 1e-300)
    peak = float(span[np.argmax(moments.max(axis=0))])
    return {"peak": peak, "rises": rises, "inboard": inboard, "outboard": outboard}


def _span_peak_claim(ds: xr.Dataset) -> Claim:
    """Fig. 4: the lag moment rises from the tip to a peak at the attachment and drops
    steeply inboard (omega_h 0.8 and 1.2, the high-force cases of the paper's text)."""
    h = _attachment(ds)
    shown = [w for w in (0.8, 1.2) if _has(ds, w)]
    profiles = {w: _span_profile(ds, w) for w in shown}
    missing = None if shown else "omega_h 0.8 and 1.2 not computed"
    peaks = ", ".join(f"omega_h {w:g}: x = {p['peak']:.2f}" for w, p in profiles.items())
    slopes = ", ".join(
        f"omega_h {w:g}: {p['inboard']:.4f} against {p['outboard']:.4f}"
        for w, p in profiles.items()
    )
    parts = [
        part(
            "the lag moment rises from the tip to the attachment point",
            all(p["rises"] for p in profiles.values()),
            missing
            or "|M| non-decreasing from the tip to x = h at the azimuth of the largest moment, "
            + ", ".join(f"omega_h {w:g}: {p['rises']}" for w, p in profiles.items()),
        ),
        part(
            "it peaks near the element attachment point",
            all(abs(p["peak"] - h) <= STATION + 1e-9 for p in profiles.values()),
            missing or f"station of the largest |M| {peaks}: within {STATION:g} R of h = {h:g} R",
        ),
        part(
            "it drops steeply inboard of the attachment point",
            all(p["inboard"] >= STEEP_FACTOR * p["outboard"] for p in profiles.values()),
            missing
            or f"slope of |M| inboard of h against its mean slope outboard {slopes}: "
            f"at least {STEEP_FACTOR:g} times",
        ),
    ]
    if missing:  # the parts' tests read no values: none is checked
        parts = [part(p.statement, None, missing) for p in parts]
    return Claim.graded(
        "The lag moment rises from the tip to a peak near the element attachment point and "
        "drops steeply inboard of it",
        "Fig. 4",
        f"station of the largest |lag moment| at mu = 0.2 (grid 0.05 R; h = {h:g} R); slopes "
        "of |M| inboard and outboard of h",
        f"{peaks}; slopes {slopes}",
        parts,
        source="lag_moment_span at advance_ratio 0.2: span of the largest |value|, and the "
        "profile over span at the station_azimuth of the largest moment",
    )


def _force_claim(ds: xr.Dataset) -> Claim:
    """Figs. 3g-j: the element force's dynamic amplitude small at omega_h 0.4 against 0.8, and
    its phase shift of 180 deg from 0.8 to 1.2 (mu = 0.2)."""
    forward = ds.interblade_force.sel(advance_ratio=0.2)
    ptp = {
        float(w): float(np.ptp(forward.sel(interblade_stiffness=w).values))
        for w in ds.interblade_stiffness.values
        if w > 0
    }
    if _has(ds, 0.4, 0.8):
        small = part(
            "the dynamic amplitude is small at omega_h = 0.4 against 0.8",
            ptp[0.4] < SMALL_FRACTION * ptp[0.8],
            f"peak-to-peak at 0.4 over 0.8's {ptp[0.4] / ptp[0.8]:.2f} < {SMALL_FRACTION:g}",
        )
    else:
        small = part(
            "the dynamic amplitude is small at omega_h = 0.4 against 0.8",
            None,
            "omega_h 0.4 or 0.8 not computed",
        )
    change = None
    if _has(ds, 0.8, 1.2):
        change = _phase_change(
            forward.sel(interblade_stiffness=0.8).values,
            forward.sel(interblade_stiffness=1.2).values,
        )
    shift = part(
        "its phase shifts by 180 deg from omega_h = 0.8 to 1.2",
        None if change is None else change > 180.0 - PHASE_TOLERANCE_DEG,
        "omega_h 0.8 or 1.2 not computed"
        if change is None
        else f"1/rev phase change {change:.1f} deg, within {PHASE_TOLERANCE_DEG:g} deg of 180",
    )
    return Claim.graded(
        "In forward flight the element force's dynamic amplitude is small at omega_h = 0.4 "
        "against 0.8, and shifts phase by 180 deg from 0.8 to 1.2",
        "Figs. 3g-j",
        "peak-to-peak element force at mu = 0.2; phase change of its 1/rev harmonic",
        ", ".join(f"omega_h {w:g}: {v:.2e}" for w, v in ptp.items())
        + ("" if change is None else f"; phase change {change:.1f} deg"),
        [small, shift],
        source=(
            "interblade_force at advance_ratio 0.2 over azimuth: peak-to-peak and the 1/rev "
            "harmonic's phase"
        ),
    )


def _damper_claim(ds: xr.Dataset) -> Claim:
    """Fig. 3 (text): the element damper hardly changes the element force."""
    undamped, with_damper = ds.damped_interblade_force.values
    change = float(np.abs(with_damper - undamped).max() / np.ptp(undamped))
    return Claim.graded(
        "The damping of the interblade element does not change the element forces appreciably",
        "Fig. 3 (text)",
        f"largest change of the element force at mu = 0.2, omega_h = {DAMPED_STIFFNESS:g} "
        f"with zeta_IB = {DAMPED_ZETA:.0%}, per its peak-to-peak without",
        f"{change:.1%}",
        [
            part(
                "the element damper does not change the force appreciably",
                change < APPRECIABLE,
                f"largest change per undamped peak-to-peak {change:.1%} < {APPRECIABLE:.0%}",
            )
        ],
        source="damped_interblade_force (without and with the damper) over azimuth",
    )


def _forward_flap_claim(ds: xr.Dataset) -> Claim:
    """Fig. 2, Conclusions: in forward flight the flap moment follows the baseline's trend over
    azimuth with a decreased magnitude, at every omega_h > 0 and advance ratio."""
    stiffness = [float(w) for w in ds.interblade_stiffness.values if w > 0]
    correlation, ratios = {}, {}
    for mu in _forward(ds):
        flap = ds.flap_root_moment.sel(advance_ratio=mu)
        baseline = flap.sel(interblade_stiffness=0.0).values
        for w in stiffness:
            values = flap.sel(interblade_stiffness=w).values
            correlation[mu, w] = float(np.corrcoef(values, baseline)[0, 1])
            ratios[mu, w] = float(np.mean(np.abs(values)) / np.mean(np.abs(baseline)))
    least = min(correlation.values(), default=np.nan)
    parts = [
        part(
            "the flap moment's trend over azimuth follows the baseline's",
            least >= TREND_CORRELATION if correlation else None,
            f"least correlation with the baseline's curve over azimuth {least:.4f} >= "
            f"{TREND_CORRELATION:g} (every mu > 0 and omega_h > 0)"
            if correlation
            else "no forward flight computed",
        )
    ]
    for mu in _forward(ds):
        listed = ", ".join(f"{ratios[mu, w]:.4f}" for w in stiffness)
        parts.append(
            part(
                f"its magnitude is decreased at mu = {mu:g}",
                all(ratios[mu, w] < 1.0 - DECREASE_TOLERANCE for w in stiffness),
                f"mean |M_beta| over the baseline's {listed} at omega_h "
                f"{', '.join(f'{w:g}' for w in stiffness)}: each < 1 - {DECREASE_TOLERANCE:g}",
            )
        )
    return Claim.graded(
        "In forward flight the flap response follows the baseline's trend with a decreased "
        "magnitude (the flap root moment decreases with omega_h in all flight conditions)",
        "Fig. 2, Conclusions",
        "correlation over azimuth with the baseline's curve; mean |flap root moment| over the "
        "baseline's, per mu and omega_h (eps^2)",
        f"correlation >= {least:.4f}; "
        + "; ".join(
            f"mu {mu:g}: " + "/".join(f"{ratios[mu, w]:.4f}" for w in stiffness)
            for mu in _forward(ds)
        )
        + f" at omega_h {'/'.join(f'{w:g}' for w in stiffness)}",
        parts,
        _flap_explanation(ds, ratios) if not all(p.holds for p in parts[1:]) else "",
        source=(
            "flap_root_moment over azimuth, per advance_ratio and interblade_stiffness: "
            "correlation with and mean |value| over the baseline's (interblade_stiffness 0)"
        ),
    )


def _flap_explanation(ds: xr.Dataset, ratios: dict) -> str:
    """Why the eps^2 flap moment does not decrease in flight: the hover exact decrease, and the
    lag resonance's rise of the mean near omega_h = 1."""
    exact = ds.hover_flap_moment_exact.values
    top = float(ds.interblade_stiffness.values[-1])
    text = (
        "the decrease comes from the element's compression by coning (a force of order K_IB "
        "h^2 beta^3), third order in the small angles: the paper's eps^2 ordering drops it, "
        f"the exact equations show it in hover ({exact[-1] / exact[0] - 1:+.1%} at omega_h "
        f"{top:g}, the hover flap row)"
    )
    near = [ratio - 1 for (mu, w), ratio in ratios.items() if np.isclose(w, 1.2)]
    if near and _has(ds, 0.0, 1.2) and 0.2 in _forward(ds):
        rise = np.ptp(_lag(ds, 0.2, 1.2)) / np.ptp(_lag(ds, 0.2, 0.0))
        text += (
            f"; in flight the eps^2 mean moves most at omega_h 1.2 ({min(near):+.1%} to "
            f"{max(near):+.1%}), where the lag response is near its resonance (peak-to-peak "
            f"x{rise:.2f} the baseline's at mu 0.2)"
        )
    return text


def _amplification(ds: xr.Dataset) -> dict[float, float]:
    """The lag root moment's peak-to-peak at mu = 0.2 over the baseline's, at omega_h 0.8 and
    1.2 (those computed): the paper's range of high lag amplitudes."""
    baseline = float(np.ptp(_lag(ds, 0.2, 0.0)))
    return {w: float(np.ptp(_lag(ds, 0.2, w))) / baseline for w in (0.8, 1.2) if _has(ds, w)}


def _low_stiffness(ds: xr.Dataset) -> list[float]:
    """The omega_h of ``ds`` above 0 and below the paper's 0.8-1.2 range: "low omega_h"."""
    return [float(w) for w in ds.interblade_stiffness.values if 0 < w < 0.8]


def _amplification_claim(ds: xr.Dataset) -> Claim:
    """Figs. 3b-e, Conclusions: the lag root moment well above the baseline's near the
    resonance (mu = 0.2)."""
    amplification = _amplification(ds)
    largest = max(amplification.values(), default=np.nan)
    return Claim.graded(
        "Lag root moments can be significantly higher than the baseline (omega_h = 0) in "
        "certain ranges of omega_h",
        "Figs. 3b-e, Conclusions",
        "peak-to-peak of the lag root moment at mu = 0.2 over the baseline's",
        ", ".join(f"omega_h {w:g}: x{r:.2f}" for w, r in amplification.items()),
        [
            part(
                "the lag root moment is significantly higher than the baseline's somewhere",
                largest > SIGNIFICANT_FACTOR if amplification else None,
                f"largest peak-to-peak over the baseline's x{largest:.2f} > {SIGNIFICANT_FACTOR:g}"
                if amplification
                else "omega_h 0.8 and 1.2 not computed",
            )
        ],
        source=(
            "lag_root_moment at advance_ratio 0.2 over azimuth: peak-to-peak per "
            "interblade_stiffness"
        ),
    )


def _lag_difference(ds: xr.Dataset, mu: float, w: float) -> float:
    """The largest difference over azimuth of the lag root moment at omega_h = w from the
    baseline's, per the baseline's largest ``|M_xi|`` (advance ratio mu)."""
    baseline = _lag(ds, mu, 0.0)
    return float(np.abs(_lag(ds, mu, w) - baseline).max() / np.abs(baseline).max())


def _between(values: dict, spec: str) -> str:
    """'least to largest' of ``values`` (one value alone where they agree to ``spec``)."""
    low, high = format(min(values.values()), spec), format(max(values.values()), spec)
    return low if low == high else f"{low} to {high}"


def _low_stiffness_lag_claim(ds: xr.Dataset) -> Claim:
    """Figs. 3b-e: at low omega_h (under the paper's 0.8-1.2 range) the lag root moments in
    forward flight are very close to the baseline's."""
    low = _low_stiffness(ds)

    parts, values = [], []
    for mu in _forward(ds):
        found = {w: _lag_difference(ds, mu, w) for w in low}
        against = f"; omega_h 0.8: {_lag_difference(ds, mu, 0.8):.1%}" if _has(ds, 0.8) else ""
        values.append(
            f"mu {mu:g}: " + ", ".join(f"omega_h {w:g} {d:.1%}" for w, d in found.items()) + against
        )
        parts.append(
            part(
                f"at mu = {mu:g} the lag moments at low omega_h are very close to the baseline's",
                all(d < CLOSE_TO_BASELINE for d in found.values()) if found else None,
                "largest difference over azimuth per the baseline's largest |M_xi| "
                + ", ".join(f"{d:.1%}" for d in found.values())
                + f" < {CLOSE_TO_BASELINE:.0%}{against}"
                if found
                else "no omega_h between 0 and 0.8 computed",
            )
        )
    if not parts:
        parts = [part("the lag moments at low omega_h are very close", None, "no forward flight")]
    return Claim.graded(
        "In forward flight, for low omega_h, the lag root moments are very close to that of "
        "the baseline",
        "Figs. 3b-e",
        "largest difference over azimuth of the lag root moment from the baseline's, per the "
        "baseline's largest |M_xi|, at each mu and omega_h under 0.8",
        "; ".join(values),
        parts,
        source="lag_root_moment over azimuth per advance_ratio > 0: interblade_stiffness "
        "between 0 and 0.8 against 0",
    )


def _higher_harmonics_claim(ds: xr.Dataset) -> Claim:
    """Figs. 3b-e: past the resonance (the largest omega_h, above 1.2) the lag root moment's
    dynamic amplitude falls back near the baseline's and its harmonics above 1/rev grow."""
    top = float(ds.interblade_stiffness.values.max())
    statements = (
        f"the dynamic amplitude decreases from omega_h 1.2 to {top:g}",
        "it is close to the baseline's",
        "the harmonics above 1/rev increase over the baseline's",
    )
    if top <= 1.2 or not _has(ds, 0.0, 1.2) or not _forward(ds):
        missing = "no omega_h above 1.2 (or no 1.2, or no forward flight) computed"
        return _harmonics_graded(top, "", [part(s, None, missing) for s in statements], "")
    falls, near, harmonics, first = _harmonic_ratios(ds, top)

    def listed(found: dict) -> str:
        return ", ".join(f"mu {mu:g}: {v:.2f}" for mu, v in found.items())

    band = f"[1/{SIGNIFICANT_FACTOR:g}, {SIGNIFICANT_FACTOR:g}]"
    parts = [
        part(
            statements[0],
            all(v < 1.0 for v in falls.values()),
            f"peak-to-peak over omega_h 1.2's {listed(falls)}: each < 1",
        ),
        part(
            statements[1],
            all(1 / SIGNIFICANT_FACTOR <= v <= SIGNIFICANT_FACTOR for v in near.values()),
            f"peak-to-peak over the baseline's {listed(near)}: each in {band}",
        ),
        part(
            statements[2],
            all(v > SIGNIFICANT_FACTOR for v in harmonics.values()),
            f"RMS above 1/rev over the baseline's {listed(harmonics)}: each > "
            f"{SIGNIFICANT_FACTOR:g}",
        ),
    ]
    explanation = ""
    if not parts[1].holds:
        explanation = (
            f"past the resonance the cyclic lag frequency is well above 1/rev, so the 1/rev "
            f"response is below the baseline's (1/rev amplitude over the baseline's "
            f"{listed(first)} at omega_h {top:g}); the peak-to-peak nears the baseline's "
            "only where the harmonics above 1/rev have grown"
        )
    value = (
        f"omega_h {top:g}: peak-to-peak over the baseline's {listed(near)}; over omega_h 1.2's "
        f"{listed(falls)}; RMS above 1/rev over the baseline's {listed(harmonics)}"
    )
    return _harmonics_graded(top, value, parts, explanation)


def _harmonic_ratios(ds: xr.Dataset, top: float) -> tuple[dict, dict, dict, dict]:
    """Per forward advance ratio, the lag root moment at omega_h = ``top``: its peak-to-peak
    over omega_h 1.2's and over the baseline's, its RMS above 1/rev and its 1/rev amplitude
    over the baseline's."""
    falls, near, harmonics, first = {}, {}, {}, {}
    for mu in _forward(ds):
        high, baseline = _lag(ds, mu, top), _lag(ds, mu, 0.0)
        falls[mu] = float(np.ptp(high) / np.ptp(_lag(ds, mu, 1.2)))
        near[mu] = float(np.ptp(high) / np.ptp(baseline))
        harmonics[mu] = _above_one_per_rev(high) / _above_one_per_rev(baseline)
        first[mu] = float(abs(_one_per_rev(high)) / abs(_one_per_rev(baseline)))
    return falls, near, harmonics, first


def _harmonics_graded(top: float, value: str, parts: list, explanation: str) -> Claim:
    """The higher-harmonic row (:func:`_higher_harmonics_claim`) from its parts."""
    return Claim.graded(
        "With a further increase of omega_h the dynamic amplitudes of the lag root moment "
        "decrease and are close to the baseline's, with an increase of higher harmonic root "
        "moments",
        "Figs. 3b-e",
        f"lag root moment at omega_h {top:g} in forward flight: peak-to-peak over the "
        "baseline's and over omega_h 1.2's; RMS of its harmonics above 1/rev over the "
        "baseline's",
        value or "(not computed)",
        parts,
        explanation,
        source="lag_root_moment over azimuth per advance_ratio > 0 at the largest "
        "interblade_stiffness, 1.2 and 0: peak-to-peak and the FFT above 1/rev",
    )


def _hover_force_increase_claim(ds: xr.Dataset) -> Claim:
    """Fig. 3f: the hover element force grows with omega_h."""
    magnitude = np.abs(ds.interblade_force.sel(advance_ratio=0.0).values.mean(axis=-1))
    steps = np.diff(magnitude)
    return Claim.graded(
        "In hover the interblade element force increases with omega_h",
        "Fig. 3f",
        "|element force| in hover at each omega_h",
        ", ".join(
            f"{w:g}: {m:.2e}"
            for w, m in zip(ds.interblade_stiffness.values, magnitude, strict=True)
        ),
        [
            part(
                "the hover element force increases with omega_h",
                bool(np.all(steps > 0)),
                f"each step up in omega_h raises |F|: least step {steps.min():+.2e} > 0",
            )
        ],
        source="interblade_force at advance_ratio 0 over azimuth, per interblade_stiffness",
    )


def _hover_force_constant_claim(ds: xr.Dataset) -> Claim:
    """Fig. 3f: the hover element force is constant over azimuth."""
    force = ds.interblade_force.sel(advance_ratio=0.0).values
    variation = float(np.max(np.ptp(force, axis=-1)))
    largest = float(np.abs(force).max())
    bound = CONSTANT_TOLERANCE * max(largest, 1e-12) + 1e-12
    return Claim.graded(
        "In hover the interblade element force is constant over the azimuth",
        "Fig. 3f",
        "largest peak-to-peak of the element force over azimuth, hover, all omega_h",
        f"{variation:.1e} (mean up to {largest:.2e})",
        [
            part(
                "the hover element force is constant over azimuth",
                variation < bound,
                f"largest peak-to-peak {variation:.1e} < {CONSTANT_TOLERANCE:g} of the largest "
                "|F| (+ 1e-12 absolute)",
            )
        ],
        source=(
            "interblade_force at advance_ratio 0 over azimuth: peak-to-peak, all "
            "interblade_stiffness"
        ),
    )


def _lag_phase_claim(ds: xr.Dataset) -> Claim:
    """Figs. 3b-e: the 1/rev lag root moment's 180 deg phase change across the resonance."""
    change = _phase_change(_lag(ds, 0.2, 0.8), _lag(ds, 0.2, 1.2)) if _has(ds, 0.8, 1.2) else None
    return Claim.graded(
        "At mu = 0.2 the 1/rev lag root moment changes phase by 180 deg between omega_h = "
        "0.8 and 1.2",
        "Figs. 3b-e",
        "phase change of the 1/rev harmonic of the lag root moment",
        "(not computed)" if change is None else f"{change:.1f} deg",
        [
            part(
                "the 1/rev lag root moment changes phase by 180 deg",
                None if change is None else change > 180.0 - PHASE_TOLERANCE_DEG,
                "omega_h 0.8 or 1.2 not computed"
                if change is None
                else f"phase change {change:.1f} deg, within {PHASE_TOLERANCE_DEG:g} deg of 180",
            )
        ],
        source="lag_root_moment over azimuth: phase of its 1/rev harmonic",
    )


def _attachment_ratio_claim(ds: xr.Dataset) -> Claim:
    """Fig. 4: the moment at the attachment point several times the root's (mu = 0.2)."""
    at = int(np.argmin(np.abs(ds.span.values - _attachment(ds))))
    ratios = {}
    for w in (0.8, 1.2):
        if _has(ds, w):
            span = np.abs(ds.lag_moment_span.sel(interblade_stiffness=w).values)
            ratios[w] = float(span[:, at].max() / span[:, 0].max())
    largest = max(ratios.values(), default=np.nan)
    return Claim.graded(
        "The lag moment near the attachment point can be several times the root lag moment",
        "Fig. 4",
        "max |lag moment| at x = h over max |lag moment| at the root, mu = 0.2",
        ", ".join(f"omega_h {w:g}: {r:.2f}" for w, r in ratios.items()),
        [
            part(
                "the moment at the attachment point is several times the root's",
                largest > SEVERAL if ratios else None,
                f"largest ratio {largest:.2f} > {SEVERAL:g}"
                if ratios
                else "omega_h 0.8 and 1.2 not computed",
            )
        ],
        source="lag_moment_span at advance_ratio 0.2: attachment station over root",
    )


def _hover_flap_claim(ds: xr.Dataset) -> Claim:
    """Fig. 2: the hover flap moment's decrease with omega_h, with the eps^2 and the exact
    equations."""
    ordered = ds.flap_root_moment.sel(advance_ratio=0.0).mean("azimuth").values
    exact = ds.hover_flap_moment_exact.values

    def decreasing(values: np.ndarray) -> bool:
        return bool(np.all(np.diff(values) < -DECREASE_TOLERANCE * np.abs(values[:-1])))

    def steps(values: np.ndarray) -> str:
        return ", ".join(f"{v:+.1e}" for v in np.diff(values) / values[:-1])

    return Claim.graded(
        "In hover the flap root moment decreases as omega_h increases",
        "Fig. 2",
        "mean flap root moment in hover vs omega_h, eps^2 and exact equations",
        "eps^2: "
        + ", ".join(f"{v:.6f}" for v in ordered)
        + "; exact: "
        + ", ".join(f"{v:.6f}" for v in exact),
        [
            part(
                "with the paper's eps^2 equations",
                decreasing(ordered),
                f"relative steps {steps(ordered)}: each < -{DECREASE_TOLERANCE:g}",
            ),
            part(
                "with the exact equations",
                decreasing(exact),
                f"relative steps {steps(exact)}: each < -{DECREASE_TOLERANCE:g}",
            ),
        ],
        "the decrease (element compression by coning, a force of order K_IB h^2 beta^3) is "
        "third order in the small angles: the exact equations show it, the paper's eps^2 "
        "ordering drops it (independent of omega_h there)",
        source=(
            "flap_root_moment at advance_ratio 0 (eps^2) and hover_flap_moment_exact, mean "
            "over azimuth"
        ),
    )


def summary(ds: xr.Dataset) -> str:
    """Two to four sentences for the report's section, computed from ``ds``: what is shown,
    what agrees with the paper, what differs and why."""
    mus = ", ".join(f"{mu:g}" for mu in ds.advance_ratio.values)
    stiffness = ", ".join(f"{w:g}" for w in ds.interblade_stiffness.values)
    text = [
        "Blade 1's flap and lag root moments and element 1's force over a revolution in "
        f"propulsive trim at mu {mus} for omega_h {stiffness} (per nominal rev), and the lag "
        "moment along the span at mu 0.2."
    ]
    agree, differ = _summary_findings(ds)
    if agree:
        listed = ", ".join(agree[:-1]) + " and " + agree[-1] if len(agree) > 1 else agree[0]
        text.append(f"As in the paper {listed}.")
    text += differ
    return " ".join(text)


def _summary_findings(ds: xr.Dataset) -> tuple[list[str], list[str]]:
    """The summary's phrases of agreement and its sentences of difference, each read from a
    claim's verdict and the values behind it."""
    agree, differ, failed = [], [], []
    checks = [
        (_hover_lag_claim, lambda: "the hover lag moments do not depend on omega_h"),
        (
            _amplification_claim,
            lambda: (
                "the lag root moment's peak-to-peak at mu 0.2 rises to "
                f"{max(_amplification(ds).values()):.1f} times the baseline's at omega_h "
                f"{max(_amplification(ds), key=_amplification(ds).__getitem__):g}"
            ),
        ),
        (
            _lag_phase_claim,
            lambda: (
                f"its 1/rev part changes phase by "
                f"{_phase_change(_lag(ds, 0.2, 0.8), _lag(ds, 0.2, 1.2)):.0f} deg from omega_h 0.8"
            ),
        ),
        (
            _low_stiffness_lag_claim,
            lambda: (
                "at low omega_h it stays within "
                + format(
                    max(
                        _lag_difference(ds, mu, w)
                        for mu in _forward(ds)
                        for w in _low_stiffness(ds)
                    ),
                    ".1%",
                )
                + " of the baseline's largest moment"
            ),
        ),
        (_span_peak_claim, lambda: "the spanwise lag moment peaks at the attachment point"),
    ]
    for claim_of, phrase in checks:
        claim = claim_of(ds)
        if claim.verdict == "reproduced":
            agree.append(phrase())
        elif claim.verdict != "not checked":
            failed.append(claim.claim)
    if _forward_flap_claim(ds).verdict != "reproduced":
        exact = ds.hover_flap_moment_exact.values
        flap = np.abs(ds.flap_root_moment.sel(advance_ratio=_forward(ds))).mean("azimuth")
        rise = flap / flap.sel(interblade_stiffness=0.0) - 1  # (advance_ratio, omega_h)
        at = rise.where(rise == rise.max(), drop=True)
        hover = ds.flap_root_moment.sel(advance_ratio=0.0).mean("azimuth").values
        change = float(np.ptp(hover) / np.abs(hover).max())
        still = "stays the baseline's" if change < SAME_TOLERANCE else f"moves by {change:.1%}"
        differ.append(
            "The flap root moment does not decrease with omega_h in the paper's eps^2 "
            f"equations (in hover it {still}, in flight its mean rises by up to "
            f"{float(rise.max()):+.1%}, at omega_h {float(at.interblade_stiffness[0]):g}): the "
            "decrease comes from the elements' compression by coning, third order in the small "
            "angles, which only the exact equations show (in hover "
            f"{exact[-1] / exact[0] - 1:+.1%} at omega_h {ds.interblade_stiffness.values[-1]:g})."
        )
    top = float(ds.interblade_stiffness.values.max())
    decrease, close, grow = (p.holds for p in _higher_harmonics_claim(ds).parts)
    if decrease and grow and close is False:
        _, near, harmonics, first = _harmonic_ratios(ds, top)
        far = [
            mu for mu, v in near.items() if not 1 / SIGNIFICANT_FACTOR <= v <= SIGNIFICANT_FACTOR
        ]
        differ.append(
            f"Past the resonance (omega_h {top:g}) the lag moment's harmonics above once per "
            f"rev grow {_between(harmonics, '.1f')} times the baseline's, as the paper says, but "
            f"its peak-to-peak is {_between(near, '.2f')} of the baseline's, outside a factor "
            f"{SIGNIFICANT_FACTOR:g} of it at mu {', '.join(f'{mu:g}' for mu in far)}, because "
            f"its 1/rev part falls to {_between(first, '.2f')} of the baseline's."
        )
    elif False in (decrease, close, grow):
        failed.append(_higher_harmonics_claim(ds).claim)
    if failed:
        differ.append("Not borne out here: " + "; ".join(failed) + ".")
    return agree, differ
