"""The paper's Figs. 2, 3 and 4: loads of the trimmed rotor over azimuth and along the span.

Baseline (Table 1, Nb = 3, omega_xi0 = 0.35), propulsive trim in flight (hover and forward
flight), for several omega_h: blade 1's flap root moment (Fig. 2), lag root moment (Figs.
3a-e) and element 1's force (Figs. 3f-j) over a revolution, and at mu = 0.2 the lag moment
along blade 1's span at four azimuths (Fig. 4). The eps^2 ordering of the paper; the flap
claim is checked with the exact equations too (the effect is third order, docs/flight.md).
"""

from __future__ import annotations

import json
import math
from types import SimpleNamespace

import numpy as np
import xarray as xr

from analytic.loads import lag_moment_distribution, root_loads
from analytic.marching import stable_steps
from analytic.params import RotorBodyParameters
from analytic.system import RotorBodySystem
from analytic.trim import propulsive_trim
from comparisons.report.claims import Claim

NAME = "fig2-4"
TITLE = "Figs. 2-4: flap and lag root moments, element force, spanwise lag moment"
SPAN_POINTS = 21  # stations of the spanwise lag moment, hinge to tip
AZIMUTHS_DEG = (0, 90, 180, 270)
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
"""long_name and units of the dataset's names (:mod:`comparisons.report.figures._describe`)."""


def compute(params: RotorBodyParameters, quick: bool = False) -> xr.Dataset:
    span_stations = np.linspace(0.0, 1.0 - params.hinge_offset, SPAN_POINTS)
    mus = np.array([0.0, 0.2]) if quick else np.array([0.0, 0.1, 0.2, 0.3, 0.4])
    stiffness = np.array([0.0, 0.8, 1.2]) if quick else np.array([0.0, 0.4, 0.8, 1.2, 2.0])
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
    import matplotlib.pyplot as plt

    mus = ds.advance_ratio.values
    fig, axes = plt.subplots(
        4, mus.size, figsize=(3.0 * mus.size, 10), squeeze=False, constrained_layout=True
    )
    psi = ds.azimuth.values  # deg
    rows = (
        ("flap_root_moment", "Fig. 2: M_beta / I_b Omega^2"),
        ("lag_root_moment", "Fig. 3a-e: M_xi / I_b Omega^2"),
        ("interblade_force", "Fig. 3f-j: F_IB / rho pi R^4 Omega^2"),
    )
    for col, mu in enumerate(mus):
        for row, (name, label) in enumerate(rows):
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
    axes[0, 0].legend(fontsize="xx-small")
    for col, w in enumerate(ds.interblade_stiffness.values[: mus.size]):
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
    for ax in axes[3, len(ds.interblade_stiffness.values[: mus.size]) :]:
        ax.axis("off")
    fig.suptitle(TITLE, fontsize="medium")
    return fig


def _attachment(ds: xr.Dataset) -> float:
    """The interblade pins' distance h from the hinge, from the parameters that made ds."""
    return json.loads(ds.attrs["parameters"])["interblade_attachment"]


def _one_per_rev(values: np.ndarray) -> complex:
    return np.fft.fft(values)[1] / values.size


def claims(ds: xr.Dataset) -> list[Claim]:
    m = _measures(ds)
    return [*_claims_first(ds, m), *_claims_second(ds, m)]


def _measures(ds: xr.Dataset) -> SimpleNamespace:
    """The quantities the claims read from the dataset."""
    hover = ds.sel(advance_ratio=0.0)
    force = hover.interblade_force.values  # (omega_h, azimuth)
    variation = float(np.max(np.ptp(force, axis=-1)))
    forward = ds.sel(advance_ratio=0.2)
    phase = {
        w: np.angle(_one_per_rev(forward.lag_root_moment.sel(interblade_stiffness=w).values))
        for w in (0.8, 1.2)
    }
    change = abs(math.degrees(phase[1.2] - phase[0.8])) % 360
    change = min(change, 360 - change)
    attachment = int(np.argmin(np.abs(ds.span.values - _attachment(ds))))
    ratios = {
        w: float(
            np.abs(ds.lag_moment_span.sel(interblade_stiffness=w).values[:, attachment]).max()
            / np.abs(ds.lag_moment_span.sel(interblade_stiffness=w).values[:, 0]).max()
        )
        for w in (0.8, 1.2)
    }
    exact = ds.hover_flap_moment_exact.values
    ordered = hover.flap_root_moment.mean("azimuth").values
    baseline_ptp = float(np.ptp(forward.lag_root_moment.sel(interblade_stiffness=0.0).values))
    amplification = {
        w: float(np.ptp(forward.lag_root_moment.sel(interblade_stiffness=w).values)) / baseline_ptp
        for w in (0.8, 1.2)
    }
    magnitude = np.abs(force.mean(axis=-1))
    hover_lag = hover.lag_root_moment.values  # (omega_h, azimuth)
    hover_lag_spread = float(np.ptp(hover_lag.mean(axis=-1)) / np.abs(hover_lag).max())
    hover_span = ds.lag_moment_span_hover.values
    span_spread = float(
        np.abs(hover_span - hover_span[:1]).max() / max(np.abs(hover_span).max(), 1e-300)
    )
    peaks = {
        w: float(
            ds.span.values[
                np.argmax(np.abs(ds.lag_moment_span.sel(interblade_stiffness=w).values).max(axis=0))
            ]
        )
        for w in (0.8, 1.2)
    }
    peaked = all(abs(x - _attachment(ds)) <= 0.051 for x in peaks.values())
    f_phase = {
        w: np.angle(_one_per_rev(forward.interblade_force.sel(interblade_stiffness=w).values))
        for w in (0.8, 1.2)
    }
    f_change = abs(math.degrees(f_phase[1.2] - f_phase[0.8])) % 360
    f_change = min(f_change, 360 - f_change)
    f_ptp = {
        float(w): float(np.ptp(forward.interblade_force.sel(interblade_stiffness=w).values))
        for w in ds.interblade_stiffness.values
        if w > 0
    }
    small_low = 0.4 not in f_ptp or f_ptp[0.4] < 0.5 * f_ptp[0.8]
    undamped, with_damper = ds.damped_interblade_force.values
    damper_change = float(np.abs(with_damper - undamped).max() / np.ptp(undamped))
    forward_flap = {
        float(mu): ds.flap_root_moment.sel(advance_ratio=mu).values
        for mu in ds.advance_ratio.values
        if mu > 0
    }
    flap_trend = {
        mu: float(np.mean(np.abs(m[-1])) / np.mean(np.abs(m[0]))) for mu, m in forward_flap.items()
    }
    return SimpleNamespace(**{k: v for k, v in locals().items() if k != "ds"})


def _claims_first(ds: xr.Dataset, m: SimpleNamespace) -> list[Claim]:
    """The hover, spanwise and element-force rows, and the forward flap trend."""
    return [
        Claim(
            "In hover (collective lag response only) the interblade stiffness does not influence "
            "the lag root moments",
            "Fig. 3a",
            "spread over omega_h of the mean hover lag root moment, per its largest magnitude",
            f"{m.hover_lag_spread:.1e}",
            "reproduced" if m.hover_lag_spread < 1e-3 else "not reproduced",
            "" if m.hover_lag_spread < 1e-3 else "the hover lag moment changes with omega_h",
            source="lag_root_moment over azimuth at advance_ratio 0, mean per interblade_stiffness",
        ),
        Claim(
            "In hover the lag moment distribution over the span is the same as the baseline's "
            "for any omega_h (the elements' forces on either side of a blade cancel)",
            "Fig. 4 (text)",
            "largest difference of the hover spanwise lag moment from omega_h = 0's, per its "
            "largest magnitude",
            f"{m.span_spread:.1e}",
            "reproduced" if m.span_spread < 1e-3 else "not reproduced",
            "" if m.span_spread < 1e-3 else "the hover distribution changes with omega_h",
            source="lag_moment_span_hover per interblade_stiffness against 0's",
        ),
        Claim(
            "The lag moment rises from the tip to a peak near the element attachment point and "
            "drops steeply inboard of it",
            "Fig. 4",
            "station of the largest |lag moment| at mu = 0.2 (grid 0.05 R; h = "
            f"{_attachment(ds):g} R)",
            ", ".join(f"omega_h {w:g}: x = {x:.2f}" for w, x in m.peaks.items()),
            "reproduced" if m.peaked else "not reproduced",
            "" if m.peaked else "the peak is not at the attachment station",
            source="lag_moment_span at advance_ratio 0.2: span of the largest |value|",
        ),
        Claim(
            "In forward flight the element force's dynamic amplitude is small at omega_h = 0.4 "
            "against 0.8, and shifts phase by 180 deg from 0.8 to 1.2",
            "Figs. 3g-j",
            "peak-to-peak element force at mu = 0.2; phase change of its 1/rev harmonic",
            ", ".join(f"omega_h {w:g}: {v:.2e}" for w, v in m.f_ptp.items())
            + f"; phase change {m.f_change:.1f} deg",
            "reproduced" if m.small_low and m.f_change > 150 else "not reproduced",
            "" if m.small_low and m.f_change > 150 else "see the values",
            source=(
                "interblade_force at advance_ratio 0.2 over azimuth: peak-to-peak and the 1/rev "
                "harmonic's phase"
            ),
        ),
        Claim(
            "The damping of the interblade element does not change the element forces appreciably",
            "Fig. 3 (text)",
            f"largest change of the element force at mu = 0.2, omega_h = {DAMPED_STIFFNESS:g} "
            f"with zeta_IB = {DAMPED_ZETA:.0%}, per its peak-to-peak without",
            f"{m.damper_change:.1%}",
            "reproduced" if m.damper_change < 0.1 else "not reproduced",
            "" if m.damper_change < 0.1 else "the element damper changes the force by over 10 %",
            source="damped_interblade_force (without and with the damper) over azimuth",
        ),
        Claim(
            "In forward flight the flap response follows the baseline's trend with a decreased "
            "magnitude (the flap root moment decreases with omega_h in all flight conditions)",
            "Fig. 2, Conclusions",
            "mean |flap root moment| at the largest omega_h over the baseline's, per mu (eps^2)",
            ", ".join(f"mu {mu:g}: {r:.4f}" for mu, r in m.flap_trend.items()),
            "reproduced" if all(r < 1.0 for r in m.flap_trend.values()) else "partly",
            ""
            if all(r < 1.0 for r in m.flap_trend.values())
            else "not lower at every mu: as in hover the coning compression is third order "
            "(see the hover flap row)",
            source=(
                "flap_root_moment over azimuth, per advance_ratio: mean |value| at the largest "
                "interblade_stiffness over the baseline's"
            ),
        ),
    ]


def _claims_second(ds: xr.Dataset, m: SimpleNamespace) -> list[Claim]:
    """The forward-flight lag moment rows and the hover force and flap rows."""
    return [
        Claim(
            "Lag root moments can be significantly higher than the baseline (omega_h = 0) in "
            "certain ranges of omega_h",
            "Figs. 3b-e, Conclusions",
            "peak-to-peak of the lag root moment at mu = 0.2 over the baseline's",
            ", ".join(f"omega_h {w:g}: x{r:.2f}" for w, r in m.amplification.items()),
            "reproduced" if max(m.amplification.values()) > 1.5 else "not reproduced",
            "" if max(m.amplification.values()) > 1.5 else "no amplification above 1.5 here",
            source=(
                "lag_root_moment at advance_ratio 0.2 over azimuth: peak-to-peak per "
                "interblade_stiffness"
            ),
        ),
        Claim(
            "In hover the interblade element force increases with omega_h",
            "Fig. 3f",
            "|element force| in hover at each omega_h",
            ", ".join(
                f"{w:g}: {m:.2e}"
                for w, m in zip(ds.interblade_stiffness.values, m.magnitude, strict=True)
            ),
            "reproduced" if np.all(np.diff(m.magnitude) > 0) else "not reproduced",
            "" if np.all(np.diff(m.magnitude) > 0) else "not monotonic (see the values)",
            source="interblade_force at advance_ratio 0 over azimuth, per interblade_stiffness",
        ),
        Claim(
            "In hover the interblade element force is constant over the azimuth",
            "Fig. 3f",
            "largest peak-to-peak of the element force over azimuth, hover, all omega_h",
            f"{m.variation:.1e} (mean up to {float(np.abs(m.force).max()):.2e})",
            "reproduced"
            if m.variation < 1e-9 * max(float(np.abs(m.force).max()), 1e-12) + 1e-12
            else "not reproduced",
            source=(
                "interblade_force at advance_ratio 0 over azimuth: peak-to-peak, all "
                "interblade_stiffness"
            ),
        ),
        Claim(
            "At mu = 0.2 the 1/rev lag root moment changes phase by 180 deg between omega_h = "
            "0.8 and 1.2",
            "Figs. 3b-e",
            "phase change of the 1/rev harmonic of the lag root moment",
            f"{m.change:.1f} deg",
            "reproduced" if m.change > 150 else "not reproduced",
            source="lag_root_moment over azimuth: phase of its 1/rev harmonic",
        ),
        Claim(
            "The lag moment near the attachment point can be several times the root lag moment",
            "Fig. 4",
            "max |lag moment| at x = h over max |lag moment| at the root, mu = 0.2",
            ", ".join(f"omega_h {w:g}: {r:.2f}" for w, r in m.ratios.items()),
            "reproduced" if max(m.ratios.values()) > 2.0 else "partly",
            source="lag_moment_span at advance_ratio 0.2: attachment station over root",
        ),
        Claim(
            "In hover the flap root moment decreases as omega_h increases",
            "Fig. 2",
            "mean flap root moment in hover vs omega_h, eps^2 and exact equations",
            "eps^2: "
            + ", ".join(f"{v:.6f}" for v in m.ordered)
            + "; exact: "
            + ", ".join(f"{v:.6f}" for v in m.exact),
            "partly" if np.all(np.diff(m.exact) < 0) else "not reproduced",
            "the decrease (element compression by coning, a force of order K_IB h^2 beta^3) is "
            "third order in the small angles: the exact equations show it, the paper's eps^2 "
            "ordering drops it (independent of omega_h there)",
            source=(
                "flap_root_moment at advance_ratio 0 (eps^2) and hover_flap_moment_exact, mean "
                "over azimuth"
            ),
        ),
    ]
