"""The paper's Fig. 13: interblade dampers against hub (blade root) dampers, Nb = 3..6.

Baseline in flight, about the hover trim and the propulsive trim at mu = 0.1 to 0.4 (the
paper's "various flight conditions"), the lag regressive damping without dampers, with an
interblade damper zeta_IB and with the paper's equivalent hub damper zeta_IB cos^2(pi / Nb)
(CONVENTIONS.md), over zeta_IB; the ratio of the damping increments against the modal factor
4 sin^2(pi / Nb). Each row is tracked over zeta_IB from zeta_IB = 0 (:mod:`analytic.tracking`).
"""

from __future__ import annotations

import json
import math

import numpy as np
import xarray as xr

from analytic.params import RotorBodyParameters
from analytic.stability import modes, modes_many
from analytic.tracking import track
from comparisons.report.claims import Claim
from comparisons.report.figures._parallel import parallel_map
from comparisons.report.figures._style import two_way

NAME = "fig13"
TITLE = "Fig. 13: lag regressive damping, interblade vs hub dampers (hover, mu = 0.1-0.4)"
ADVANCE_RATIOS = (0.0, 0.1, 0.2, 0.3, 0.4)
QUICK_ADVANCE_RATIOS = (0.0, 0.2)
DESCRIPTIONS = {
    "interblade": ("lag regressive Re s with interblade dampers", "per rev"),
    "hub": ("lag regressive Re s with the equivalent hub dampers", "per rev"),
}
"""long_name and units of the dataset's names (:mod:`comparisons.report.figures._describe`)."""


def _tracked_real(at, params_at, zetas: np.ndarray) -> np.ndarray:
    """The lag regressive Re s along zeta, tracked from zeta = 0 (:func:`analytic.tracking.
    track`, halving ambiguous steps): a label read point by point can land on another branch
    where the dampers move the modes. The grid's modes are one :func:`modes_many` call (each
    trim continued from the last); the tracker's half steps are ``at``."""
    sets = modes_many([params_at(float(z)) for z in zetas], "air")
    for result in sets:
        if isinstance(result, Exception):
            raise result
    return track(sets, zetas, "zeta", modes_at=at).real("lag regressive")


def _row(
    base: RotorBodyParameters, nb: int, mu: float, zetas: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The lag regressive real part over zeta_IB with interblade and with hub dampers."""
    p = base.replace(n_blades=nb, advance_ratio=mu)
    factor = math.cos(math.pi / nb) ** 2

    def interblade(z):
        return p.replace(interblade_damping=z)

    def hub(z):
        return p.replace(lag_damping=z * factor)

    return tuple(
        _tracked_real(lambda z, at=at: modes(at(z), "air"), at, zetas) for at in (interblade, hub)
    )


def compute(params: RotorBodyParameters, quick: bool = False) -> xr.Dataset:
    blades = np.array([3, 6]) if quick else np.array([3, 4, 5, 6])
    zetas = np.array([0.0, 0.04]) if quick else np.linspace(0.0, 0.04, 5)
    mus = np.array(QUICK_ADVANCE_RATIOS if quick else ADVANCE_RATIOS)
    jobs = [(params, int(nb), float(mu), zetas) for mu in mus for nb in blades]
    rows = parallel_map(_row, jobs, "fig13 rows")
    interblade = np.array([r[0] for r in rows]).reshape(mus.size, blades.size, zetas.size)
    hub = np.array([r[1] for r in rows]).reshape(mus.size, blades.size, zetas.size)
    return xr.Dataset(
        {
            "interblade": (("advance_ratio", "n_blades", "zeta"), interblade),
            "hub": (("advance_ratio", "n_blades", "zeta"), hub),
        },
        coords={"advance_ratio": mus, "n_blades": blades, "zeta": zetas},
        attrs={
            "parameters": json.dumps(params.as_dict()),
            "condition": "air: hover trim and propulsive trim",
            "units": "lag regressive Re s per rev; zeta_IB fraction of critical",
        },
    )


def plot(ds: xr.Dataset):
    import matplotlib.pyplot as plt

    mus = ds.advance_ratio.values
    columns = min(3, mus.size)
    rows = -(-mus.size // columns)
    fig, axes = plt.subplots(
        rows, columns, figsize=(6.4 * columns, 4.0 * rows), squeeze=False, constrained_layout=True
    )
    for ax in axes.flat[mus.size :]:
        ax.set_visible(False)
    nbs = [f"Nb = {nb}" for nb in ds.n_blades.values]
    dampers = ["interblade", "equivalent hub damper"]
    for ax, mu in zip(axes.flat, mus, strict=False):
        curves = {}
        for nb in ds.n_blades.values:
            sel = dict(advance_ratio=mu, n_blades=nb)
            curves[(f"Nb = {nb}", dampers[0])] = ds.interblade.sel(**sel)
            curves[(f"Nb = {nb}", dampers[1])] = ds.hub.sel(**sel)
        two_way(ax, ds.zeta * 100, curves, nbs, dampers, "blades", "damper")
        ax.set_xlabel("zeta_IB (% critical)")
        ax.set_ylabel("lag regressive Re s (per rev)")
        ax.set_title("hover" if mu == 0 else f"mu = {mu:g}", fontsize="medium")
    fig.suptitle(TITLE, fontsize="medium")
    return fig


def claims(ds: xr.Dataset) -> list[Claim]:
    z = ds.zeta.values
    ratios = {}
    for mu in ds.advance_ratio.values:
        for nb in ds.n_blades.values:
            sel = dict(advance_ratio=mu, n_blades=nb)
            a, b = ds.interblade.sel(**sel).values, ds.hub.sel(**sel).values
            ratios[(float(mu), int(nb))] = float((a[-1] - a[0]) / (b[-1] - b[0]))
    factor = {nb: 4 * math.sin(math.pi / nb) ** 2 for _, nb in ratios}
    more = all(r > 1.0 for (_, nb), r in ratios.items() if nb < 6)
    equal = all(abs(r - 1.0) < 0.1 for (_, nb), r in ratios.items() if nb == 6)
    return [
        Claim(
            "Interblade dampers are more effective than hub mounted dampers for Nb < 6 and "
            "equally effective at Nb = 6, at all flight conditions",
            "Fig. 13, Conclusions",
            f"lag regressive damping increment, interblade / equivalent hub, zeta = {z[-1]:.0%}"
            ", hover and mu = " + ", ".join(f"{mu:g}" for mu in ds.advance_ratio.values[1:]),
            "; ".join(f"mu {mu:g} Nb {nb}: {r:.3f}" for (mu, nb), r in ratios.items())
            + "; modal factor "
            + ", ".join(f"Nb {nb}: {f:.3f}" for nb, f in factor.items()),
            "reproduced" if more and equal else "not reproduced",
            "" if more and equal else "see the ratios",
            source=(
                "interblade and hub at the largest zeta, per n_blades and advance_ratio, less "
                "their zeta 0 values"
            ),
        )
    ]
