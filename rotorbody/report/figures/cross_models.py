"""Cross-model sections: the Exudyn multibody model overlaid on the analytic results.

In-vacuo and aerodynamic ground resonance of the baseline (Table 1) in ground contact, swept
over omega_h from 0 to 2, in vacuo and with thrust (hover trim at C_T = 0.008, the paper's
"Ground Resonance" case): the real part of the lag regressive exponent from the analytic
model (MBC of the SymPy-derived equations, exact ordering with thrust, the momentum inflow
held in the perturbation) and from the Exudyn multibody model (MBC of Exudyn's linearisation
of its kinematic tree, with the same sectional aerodynamics, collective and inflow), each mode
labelled by each model's own eigenvectors. Ground resonance (lag regressive coalescing with
body pitch) is the band of positive real part at low omega_h; both models put its upper edge
at the same omega_h (:func:`threshold`). Then the loads of the trimmed rotor at mu = 0.2
(:func:`rotorbody.compare.compare_loads`, the paper's Figs. 2 and 3 quantities, omega_h 0.8
and 1.2 either side of the lag regressive resonance), with the agreement table of
:func:`rotorbody.compare.compare_modes` and the load cases.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from rotorbody.analysis import in_vacuo_modes
from rotorbody.compare import (
    GENEROUS,
    analytic_hover_modes,
    compare_loads,
    compare_modes,
    multibody_hover_modes,
    multibody_mode_set,
)
from rotorbody.model.params import RotorBodyParameters
from rotorbody.report.claims import Claim, part
from rotorbody.report.figures._parallel import call, parallel_map
from rotorbody.stability.labels import GROUND_RESONANCE

RIGID_ONLY = True  # the multibody model has the rigid blade only
NAME = "cross-models"
TITLE = "Cross-model: the Exudyn multibody model against the analytic model"
DESCRIPTIONS = {
    "vacuo_analytic": ("lag regressive Re s in vacuo, analytic model", "per rev"),
    "vacuo_multibody": ("lag regressive Re s in vacuo, Exudyn model", "per rev"),
    "thrust_analytic": ("lag regressive Re s about the hover trim, analytic model", "per rev"),
    "thrust_multibody": ("lag regressive Re s about the hover trim, Exudyn model", "per rev"),
    "analytic_flap_root_moment": ("flap root moment, analytic model", "I_b Omega^2"),
    "multibody_flap_root_moment": ("flap root moment, Exudyn model", "I_b Omega^2"),
    "analytic_lag_root_moment": ("lag root moment, analytic model", "I_b Omega^2"),
    "multibody_lag_root_moment": ("lag root moment, Exudyn model", "I_b Omega^2"),
    "analytic_interblade_force": ("element 1 force, analytic model", "rho pi R^4 Omega^2"),
    "multibody_interblade_force": ("element 1 force, Exudyn model", "rho pi R^4 Omega^2"),
    "interblade_stiffness_loads": ("interblade stiffness omega_h of the loads cases", "per rev"),
}
"""long_name and units of the dataset's names (:mod:`rotorbody.report.figures._describe`)."""


def analytic_real(omega_h: float, base: RotorBodyParameters) -> float:
    """Re s of the ground-resonance root (the least stable of the lag regressive and body
    modes, ``rotorbody.stability.labels.GROUND_RESONANCE``), analytic model, per rev."""
    p = base.replace(interblade_stiffness=omega_h)
    if p.lock_number > 0:
        return analytic_hover_modes(p).least_stable(*GROUND_RESONANCE)
    return in_vacuo_modes(p, "ground").least_stable(*GROUND_RESONANCE)


def multibody_real(omega_h: float, base: RotorBodyParameters) -> float:
    """Re s of the ground-resonance root, Exudyn model, per rev."""
    p = base.replace(interblade_stiffness=omega_h)
    if p.lock_number > 0:
        return multibody_hover_modes(p).least_stable(*GROUND_RESONANCE)
    return multibody_mode_set(p, "ground").least_stable(*GROUND_RESONANCE)


NEUTRAL = 1e-6
"""Re s below which a mode counts as neutral: above the multibody model's Jacobian noise
(~1e-8 per rev); near the threshold Re s grows like sqrt(omega_h,c - omega_h), so the cut moves
the threshold by ~(NEUTRAL / 0.05)^2 = 4e-10."""


def threshold(real, low: float = 0.0, high: float = 0.38, tol: float = 1e-6) -> float:
    """The omega_h above which ``real(omega_h) <= NEUTRAL`` (bisection; unstable at ``low``)."""
    if real(low) <= NEUTRAL or real(high) > NEUTRAL:
        raise ValueError(f"no stability threshold between omega_h = {low} and {high}")
    while high - low > tol:
        mid = 0.5 * (low + high)
        low, high = (mid, high) if real(mid) > NEUTRAL else (low, mid)
    return high


@dataclass(frozen=True)
class GroundResonanceModels:
    """Both models' lag regressive real part along ``stiffness`` and their thresholds."""

    stiffness: np.ndarray
    analytic: np.ndarray
    multibody: np.ndarray
    analytic_threshold: float
    multibody_threshold: float
    parameters: RotorBodyParameters


def ground_resonance_sweep(
    stiffness: np.ndarray, base: RotorBodyParameters
) -> GroundResonanceModels:
    """Both models' lag regressive real part over ``stiffness`` (omega_h) and both band edges,
    in vacuo (``base.lock_number == 0``) or about the hover trim with thrust."""

    def a(w):
        return analytic_real(w, base)

    def m(w):
        return multibody_real(w, base)

    return GroundResonanceModels(
        stiffness,
        np.array([a(float(w)) for w in stiffness]),
        np.array([m(float(w)) for w in stiffness]),
        threshold(a),
        threshold(m),
        base,
    )


def compute(params: RotorBodyParameters, quick: bool = False) -> xr.Dataset:
    stiffness = np.linspace(0.0, 2.0, 11 if quick else 41)
    stiffnesses = (0.8, 1.2)
    # the sweeps and the comparisons are independent: one task each on the workers
    jobs: list[tuple] = [
        (ground_resonance_sweep, stiffness, params),
        (ground_resonance_sweep, stiffness, params.replace(lock_number=0.0)),
    ]
    jobs += [
        (compare_loads, params.replace(advance_ratio=0.2, interblade_stiffness=w))
        for w in stiffnesses
    ]
    jobs += [(compare_modes, params.replace(lock_number=0.0, interblade_stiffness=0.5))]
    results = parallel_map(call, jobs, "cross-models cases")
    sweeps = {"vacuo": results[1], "thrust": results[0]}
    loads = {}
    cases = []
    for w, (load_cases, analytic, multibody) in zip(stiffnesses, results[2:4], strict=True):
        stride = multibody.azimuth.size // analytic.azimuth.size
        loads[w] = (analytic, multibody, stride)
        cases += load_cases
    cases += results[4]
    azimuth = next(iter(loads.values()))[0].azimuth
    names = ("flap_root_moment", "lag_root_moment", "interblade_force")
    data: dict[str, Any] = {}
    for name in names:
        data[f"analytic_{name}"] = (
            ("interblade_stiffness_loads", "azimuth"),
            np.array([getattr(a, name) for a, _, _ in loads.values()]),
        )
        data[f"multibody_{name}"] = (
            ("interblade_stiffness_loads", "azimuth"),
            np.array([getattr(m, name)[::s] for _, m, s in loads.values()]),
        )
    for key, sweep in sweeps.items():
        data[f"{key}_analytic"] = (("interblade_stiffness",), sweep.analytic)
        data[f"{key}_multibody"] = (("interblade_stiffness",), sweep.multibody)
    return xr.Dataset(
        data,
        coords={
            "interblade_stiffness": stiffness,
            "interblade_stiffness_loads": list(loads),
            "azimuth": np.degrees(azimuth),  # in the unit the plots use
        },
        attrs={
            "parameters": json.dumps(params.as_dict()),
            "thresholds": json.dumps(
                {k: [s.analytic_threshold, s.multibody_threshold] for k, s in sweeps.items()}
            ),
            "cases": json.dumps([c.to_dict() for c in cases]),
            "units": "Re s per rev; loads in the paper's normalisation",
        },
    )


def plot(ds: xr.Dataset):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(12, 7), constrained_layout=True)
    w = ds.interblade_stiffness.values
    for ax, key, title in (
        (axes[0, 0], "vacuo", "ground resonance in vacuo"),
        (axes[0, 1], "thrust", "ground resonance with thrust (C_T = 0.008)"),
    ):
        ax.plot(w, ds[f"{key}_analytic"], "-", label="analytic")
        ax.plot(w, ds[f"{key}_multibody"], "o", mfc="none", label="multibody (Exudyn)")
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_title(title, fontsize="small")
        ax.set_xlabel("omega_h (per rev)")
        ax.set_ylabel("lag regressive Re s (per rev)")
        ax.legend(fontsize="x-small")
    axes[0, 2].axis("off")
    cases = json.loads(ds.attrs["cases"])
    worst = max(abs(c["difference"]) / max(c["tolerance"], 1e-300) for c in cases)
    axes[0, 2].text(
        0.0,
        0.5,
        f"{len(cases)} cases compared\nall within tolerance: "
        f"{all(c['ok'] for c in cases)}\nworst difference / tolerance: {worst:.2g}",
        fontsize="small",
    )
    psi = ds.azimuth.values  # deg
    for ax, name in zip(
        axes[1], ("flap_root_moment", "lag_root_moment", "interblade_force"), strict=True
    ):
        for wl in ds.interblade_stiffness_loads.values:
            line = ax.plot(
                psi,
                ds[f"analytic_{name}"].sel(interblade_stiffness_loads=wl),
                "-",
                label=f"analytic, omega_h {wl:g}",
            )[0]
            ax.plot(
                psi,
                ds[f"multibody_{name}"].sel(interblade_stiffness_loads=wl),
                "o",
                mfc="none",
                ms=3.5,
                color=line.get_color(),
                label=f"multibody, omega_h {wl:g}",
            )
        ax.set_title(f"{name.replace('_', ' ')}, mu = 0.2", fontsize="small")
        ax.set_xlabel("psi (deg)")
        ax.set_ylabel(
            {
                "flap_root_moment": "M_beta / I_b Omega^2",
                "lag_root_moment": "M_xi / I_b Omega^2",
                "interblade_force": "F_IB / rho pi R^4 Omega^2",
            }[name],
            fontsize="small",
        )
    axes[1, 0].legend(fontsize="xx-small")
    fig.suptitle(TITLE, fontsize="medium")
    return fig


BAND_TOLERANCE = 1e-4
"""omega_h by which the two models' band edges may differ: a tenth of the last digit the report
gives them in (0.251), a hundred times the bisection's 1e-6 (:func:`threshold`); measured
2e-6 in vacuo and 7e-7 with thrust."""


def _within(cases: list[dict], quantities: tuple[str, ...], statement: str, tolerance: str):
    """The part "these cases agree within their tolerance": each case's difference against its
    tolerance (:mod:`rotorbody.compare`)."""
    chosen = [c for c in cases if c["quantity"] in quantities]
    if not chosen:
        return part(statement, None, "no such case in this run")
    ok = sum(c["ok"] for c in chosen)
    worst = max(abs(c["difference"]) / max(c["tolerance"], 1e-300) for c in chosen)
    holds = ok == len(chosen)
    return part(
        statement,
        holds,
        f"{ok} of {len(chosen)} within {tolerance}; worst difference {worst:.2g} of its "
        f"tolerance: {'yes' if holds else 'no'}",
    )


def claims(ds: xr.Dataset) -> list[Claim]:
    """The two model-check rows: the band edges, and the loads and modes cases.

    Parameters
    ----------
    ds : xarray.Dataset
        The section's dataset (:func:`compute`).

    Returns
    -------
    list of Claim
        Each row graded from its parts (:meth:`rotorbody.report.claims.Claim.graded`).
    """
    thresholds = json.loads(ds.attrs["thresholds"])
    cases = json.loads(ds.attrs["cases"])
    edges = []
    for key, statement in (("vacuo", "in vacuo"), ("thrust", "with thrust")):
        a, m = thresholds[key]
        holds = abs(a - m) < BAND_TOLERANCE
        edges.append(
            part(
                statement,
                holds,
                f"band edge {a:.6f} (analytic) against {m:.6f} (multibody), differing by "
                f"{abs(a - m):.1e} < {BAND_TOLERANCE:g}: {'yes' if holds else 'no'}",
            )
        )
    loads = ("flap_root_moment", "lag_root_moment", "interblade_force")
    return [
        Claim.graded(
            "(cross-model) Both models put the ground-resonance band at the same omega_h",
            "Figs. 6-7 (model check)",
            "band edge, analytic vs multibody: in vacuo; with thrust (momentum inflow held)",
            "; ".join(f"{k}: {a:.5f} vs {m:.5f}" for k, (a, m) in thresholds.items()),
            edges,
            source=(
                "vacuo_analytic against vacuo_multibody, thrust_analytic against thrust_multibody:"
                " the band edges"
            ),
        ),
        Claim.graded(
            "(cross-model) Loads and modes agree between the models within the stated tolerances",
            "Figs. 2-3 (model check)",
            f"cases within tolerance (loads {GENEROUS.load:.0%} of peak-to-peak, mode "
            f"frequencies {GENEROUS.frequency:.1%}, real parts {GENEROUS.real:g} per rev)",
            f"{sum(c['ok'] for c in cases)} of {len(cases)}",
            [
                _within(
                    cases,
                    loads,
                    "the loads agree",
                    f"{GENEROUS.load:.0%} of the load's peak-to-peak (of its mean where steady)",
                ),
                _within(
                    cases,
                    ("frequency",),
                    "the mode frequencies agree",
                    f"{GENEROUS.frequency:.1%} of max(frequency, 1e-3 per rev)",
                ),
                _within(
                    cases, ("real",), "the mode real parts agree", f"{GENEROUS.real:g} per rev"
                ),
            ],
            source=(
                "every analytic_* against its multibody_* (loads and modes); attribute thresholds"
            ),
        ),
    ]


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
    thresholds = json.loads(ds.attrs["thresholds"])
    cases = json.loads(ds.attrs["cases"])
    worst = max(abs(c["difference"]) / max(c["tolerance"], 1e-300) for c in cases)
    (va, vm), (ta, tm) = thresholds["vacuo"], thresholds["thrust"]
    agree = all(c["ok"] for c in cases)
    return " ".join(
        [
            "This section checks the analytic model against an independent one, the Exudyn "
            "multibody model of the same rigid blades and body, on the ground resonance of "
            "Figs. 6-7 and the loads of Figs. 2-3.",
            f"The two put the upper edge of the ground-resonance band at omega_h = {va:.4f} and "
            f"{vm:.4f} in vacuo and at {ta:.4f} and {tm:.4f} with thrust, and "
            f"{sum(c['ok'] for c in cases)} of {len(cases)} load and mode cases agree within "
            f"the stated tolerances (the worst at {worst:.2g} of its tolerance)"
            + ("." if agree else ", so the models differ somewhere."),
            "With thrust both models here use the exact ordering and hold the momentum inflow, "
            "so this band edge differs from the Figs. 5-7 section's, which uses the paper's "
            "ordering and dynamic inflow.",
        ]
    )
