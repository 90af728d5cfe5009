"""The paper's Fig. 14: the interconnected rotor against an equivalent non-interconnected one.

The equivalent system replaces the interblade elements by root lag springs that give the
cyclic lag modes the same rotating frequency: omega_xi,eq^2 = omega_xi0^2 + 4 omega_h^2
cos^2(pi/Nb) sin^2(pi/Nb) (the modal factor of the elements, tests/test_modes.py). Baseline
(Nb = 3, omega_xi0 = 0.35), lag regressive damping about the hover trim in ground contact and in
flight, interconnected vs equivalent, over omega_h.
"""

from __future__ import annotations

import json
import math

import numpy as np
import xarray as xr

from analytic.params import RotorBodyParameters
from analytic.stability import modes
from comparisons.report.claims import Claim

NAME = "fig14"
TITLE = "Fig. 14: lag regressive damping, interconnected vs equivalent system"
DESCRIPTIONS = {
    "real_part": ("lag regressive Re s about the hover trim (> 0 unstable)", "per rev"),
    "system": ("rotor: interconnected or the equivalent non-interconnected one", "none"),
}
"""long_name and units of the dataset's names (:mod:`comparisons.report.figures._describe`)."""


def equivalent(params: RotorBodyParameters) -> RotorBodyParameters:
    """The non-interconnected rotor with the equivalent root lag spring (module docstring)."""
    nb = params.n_blades
    factor = 4 * math.cos(math.pi / nb) ** 2 * math.sin(math.pi / nb) ** 2
    frequency = math.sqrt(params.lag_frequency**2 + factor * params.interblade_stiffness**2)
    return params.replace(interblade_stiffness=0.0, lag_frequency=frequency)


def compute(params: RotorBodyParameters, quick: bool = False) -> xr.Dataset:
    stiffness = np.linspace(0.0, 2.0, 11 if quick else 41)
    conditions = ("ground", "air")
    real = np.zeros((len(conditions), 2, stiffness.size))
    for i, condition in enumerate(conditions):
        for k, w in enumerate(stiffness):
            p = params.replace(interblade_stiffness=float(w))
            real[i, 0, k] = modes(p, condition)["lag regressive"].real
            real[i, 1, k] = modes(equivalent(p), condition)["lag regressive"].real
    return xr.Dataset(
        {"real_part": (("condition", "system", "interblade_stiffness"), real)},
        coords={
            "condition": list(conditions),
            "system": ["interconnected", "equivalent"],
            "interblade_stiffness": stiffness,
        },
        attrs={
            "parameters": json.dumps(params.as_dict()),
            "units": "lag regressive Re s per rev, hover trim",
        },
    )


def plot(ds: xr.Dataset):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    w = ds.interblade_stiffness.values
    for ax, condition in zip(axes, ds.condition.values, strict=True):
        for system, style in (("interconnected", "-"), ("equivalent", "--")):
            ax.plot(w, ds.real_part.sel(condition=condition, system=system), style, label=system)
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_title(f"{condition}, hover trim", fontsize="medium")
        ax.set_xlabel("interblade stiffness omega_h (per rev)")
        ax.set_ylabel("lag regressive Re s (per rev)")
        ax.legend(fontsize="small")
    fig.suptitle(TITLE, fontsize="medium")
    return fig


def claims(ds: xr.Dataset) -> list[Claim]:
    w = ds.interblade_stiffness.values
    values = {}
    for condition in ds.condition.values:
        gap = np.abs(
            ds.real_part.sel(condition=condition, system="interconnected").values
            - ds.real_part.sel(condition=condition, system="equivalent").values
        )
        values[str(condition)] = (float(gap[w <= 0.4].max()), float(gap[w >= 1.0].max()))
    valid_low_only = all(low < 0.25 * high for low, high in values.values())
    return [
        Claim(
            "The equivalent (non-interconnected) system represents the interconnected one for "
            "low omega_h only",
            "Fig. 14",
            "largest |Re s difference| of the lag regressive mode for omega_h <= 0.4 and >= 1",
            "; ".join(f"{c}: {lo:.1e} and {hi:.1e}" for c, (lo, hi) in values.items()),
            "reproduced" if valid_low_only else "partly",
            ""
            if valid_low_only
            else "the difference does not grow clearly with omega_h here (see the values)",
        )
    ]
