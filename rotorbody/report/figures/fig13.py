"""The paper's Fig. 13: interblade dampers against hub (blade root) dampers, Nb = 3..6.

Baseline in flight, about the hover trim and the propulsive trim at mu = 0.1 to 0.4 (the
paper's "various flight conditions"), the lag regressive damping without dampers, with an
interblade damper zeta_IB and with the paper's equivalent hub damper zeta_IB cos^2(pi / Nb)
(docs/conventions.md, Interblade element), over zeta_IB; the ratio of the damping increments
against the modal factor 4 sin^2(pi / Nb). Each row is tracked over zeta_IB from zeta_IB = 0
(:mod:`rotorbody.stability.tracking`).
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
import xarray as xr

from rotorbody.analysis import modes, modes_many
from rotorbody.model.params import RotorBodyParameters
from rotorbody.report.claims import Claim, part
from rotorbody.report.figures._parallel import parallel_map
from rotorbody.report.figures._style import two_way
from rotorbody.stability.tracking import track

NAME = "fig13"
TITLE = "Fig. 13: lag regressive damping, interblade vs hub dampers (hover, mu = 0.1-0.4)"
LABEL = "lag regressive"
ADVANCE_RATIOS = (0.0, 0.1, 0.2, 0.3, 0.4)
QUICK_ADVANCE_RATIOS = (0.0, 0.2)
DESCRIPTIONS = {
    "interblade": ("lag regressive Re s with interblade dampers", "per rev"),
    "hub": ("lag regressive Re s with the equivalent hub dampers", "per rev"),
}
"""long_name and units of the dataset's names (:mod:`rotorbody.report.figures._describe`)."""


def _tracked_real(at, params_at, zetas: np.ndarray):
    """The lag regressive Re s along zeta, tracked from zeta = 0
    (:func:`rotorbody.stability.tracking. track`, halving ambiguous steps), NaN where the tracked
    root is not the lag regressive mode
    (:meth:`rotorbody.stability.tracking.TrackedModes.identified`), and each point's content: a
    label read point by point can land on another branch where the dampers move the modes. The
    grid's modes are one :func:`modes_many` call (each trim continued from the last); the tracker's
    half steps are ``at``."""
    results = modes_many([params_at(float(z)) for z in zetas], "air")
    sets = []
    for result in results:
        if isinstance(result, Exception):
            raise result
        sets.append(result)
    tracked = track(sets, zetas, "zeta", modes_at=at)
    real = np.where(tracked.identified(LABEL), tracked.real(LABEL), np.nan)
    return real, list(tracked.contents[:, tracked.labels.index(LABEL)])


def _row(base: RotorBodyParameters, nb: int, mu: float, zetas: np.ndarray):
    """The lag regressive real part (and contents) over zeta_IB with interblade and with hub
    dampers."""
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
    zetas = np.array([0.0, 0.04]) if quick else np.linspace(0.0, 0.04, 3)  # Re s is linear
    # in zeta_IB to 2e-4 of its change (its midpoint against the line through the ends, on
    # the 5-point grid of before); the ratio reads the ends
    mus = np.array(QUICK_ADVANCE_RATIOS if quick else ADVANCE_RATIOS)
    jobs = [(params, int(nb), float(mu), zetas) for mu in mus for nb in blades]
    rows = parallel_map(_row, jobs, "fig13 rows")
    contents = list(dict.fromkeys(k for row in rows for _, cs in row for c in cs for k in c))
    shape = (mus.size, blades.size, zetas.size)
    dims = ("advance_ratio", "n_blades", "zeta")
    data: dict[str, Any] = {}
    for k, name in enumerate(("interblade", "hub")):
        data[name] = (dims, np.array([r[k][0] for r in rows]).reshape(shape))
        shares = [[[c.get(key, 0.0) for key in contents] for c in r[k][1]] for r in rows]
        data[f"{name}_content"] = (
            (*dims, "content"),
            np.array(shares).reshape(*shape, len(contents)),
            {"label": LABEL},
        )
    return xr.Dataset(
        data,
        coords={"advance_ratio": mus, "n_blades": blades, "zeta": zetas, "content": contents},
        attrs={
            "parameters": json.dumps(params.as_dict()),
            "condition": "air: hover trim and propulsive trim",
            "units": "lag regressive Re s per rev; zeta_IB fraction of critical",
        },
    )


def ratios(ds: xr.Dataset) -> xr.DataArray:
    """The lag regressive damping increment with interblade dampers over that with the
    equivalent hub dampers, at the largest zeta_IB, per advance ratio and Nb."""
    increment = {
        name: ds[name].isel(zeta=-1) - ds[name].isel(zeta=0) for name in ("interblade", "hub")
    }
    return increment["interblade"] / increment["hub"]


def plot(ds: xr.Dataset):
    """One panel per advance ratio (colour Nb, line style the damper), and the ratio of the
    damping increments, interblade over hub, against Nb beside the modal factor
    4 sin^2(pi / Nb)."""
    import matplotlib.pyplot as plt

    mus = ds.advance_ratio.values
    columns = min(3, mus.size + 1)
    rows = -(-(mus.size + 1) // columns)
    fig, axes = plt.subplots(
        rows, columns, figsize=(6.4 * columns, 4.0 * rows), squeeze=False, constrained_layout=True
    )
    for ax in axes.flat[mus.size + 1 :]:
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
    ax = axes.flat[mus.size]
    ratio = ratios(ds)
    nb = ds.n_blades.values
    dense = np.linspace(nb.min(), nb.max(), 100)
    ax.plot(dense, 4 * np.sin(np.pi / dense) ** 2, color="k", lw=0.8, label="4 sin^2(pi/Nb)")
    for k, mu in enumerate(mus):
        ax.plot(
            nb,
            ratio.sel(advance_ratio=mu),
            "o",
            color=f"C{k}",
            ms=5,
            label="hover" if mu == 0 else f"mu = {mu:g}",
        )
    ax.axhline(1.0, color="0.5", lw=0.6, ls=":")
    ax.set_xlabel("number of blades Nb")
    ax.set_ylabel("damping increment, interblade / hub")
    ax.set_title(f"ratio at zeta_IB = {ds.zeta.values[-1]:.0%}", fontsize="medium")
    ax.legend(fontsize="x-small")
    fig.suptitle(TITLE, fontsize="medium")
    return fig


MORE_EFFECTIVE = 1.1
"""'More effective': a damping increment ratio, interblade over hub, above this (10 %)."""
EQUALLY = 0.1
"""'The same damping' at Nb = 6: a ratio within this of 1."""


def claims(ds: xr.Dataset) -> list[Claim]:
    z = ds.zeta.values
    ratio = ratios(ds)
    values = {
        (float(mu), int(nb)): float(ratio.sel(advance_ratio=mu, n_blades=nb))
        for mu in ds.advance_ratio.values
        for nb in ds.n_blades.values
    }
    factor = {nb: 4 * math.sin(math.pi / nb) ** 2 for _, nb in values}
    fewer = [r for (_, nb), r in values.items() if nb < 6]
    six = [r for (_, nb), r in values.items() if nb == 6]
    mus = ", ".join(f"{mu:g}" for mu in ds.advance_ratio.values)
    return [
        Claim.graded(
            "Interblade dampers are more effective than hub mounted dampers for Nb < 6 and "
            "equally effective at Nb = 6, at all flight conditions",
            "Fig. 13, Conclusions",
            f"lag regressive damping increment, interblade / equivalent hub, zeta = {z[-1]:.0%}"
            f", mu = {mus}",
            "; ".join(f"mu {mu:g} Nb {nb}: {r:.3f}" for (mu, nb), r in values.items())
            + "; modal factor "
            + ", ".join(f"Nb {nb}: {f:.3f}" for nb, f in factor.items()),
            [
                part(
                    "more effective for Nb < 6",
                    min(fewer) > MORE_EFFECTIVE if fewer else None,
                    f"least ratio {min(fewer):.3f} > {MORE_EFFECTIVE:g} at every mu computed"
                    if fewer
                    else "no Nb < 6 computed",
                ),
                part(
                    "equally effective at Nb = 6",
                    max(abs(r - 1.0) for r in six) <= EQUALLY if six else None,
                    f"ratios {', '.join(f'{r:.3f}' for r in six)} within {EQUALLY:g} of 1"
                    if six
                    else "Nb = 6 not computed",
                ),
            ],
            source=(
                "interblade and hub at the largest zeta, per n_blades and advance_ratio, less "
                "their zeta 0 values"
            ),
        )
    ]


def summary(ds: xr.Dataset) -> str:
    """The section's words: what is shown, what agrees and what differs."""
    ratio = ratios(ds)
    nbs = ds.n_blades.values
    return (
        "Fig. 13 shows the lag regressive mode's Re s with interblade dampers and with the "
        "equivalent hub dampers (zeta_IB cos^2(pi/Nb), the paper's equivalent: the same "
        "damping moment per unit lag rate as one element's), in hover and forward flight, and "
        "the ratio of their "
        "damping increments. The ratio follows the modal factor 4 sin^2(pi/Nb) of an "
        "element on the cyclic lag modes: "
        + ", ".join(
            f"{float(ratio.sel(n_blades=nb).mean()):.2f} for Nb = {nb} "
            f"(factor {4 * math.sin(math.pi / nb) ** 2:.2f})"
            for nb in nbs
        )
        + (
            ", so the interblade damper is more effective than the hub damper up to Nb = 5 and "
            "equally effective at Nb = 6, as the paper states."
            if claims(ds)[0].verdict == "reproduced"
            else "; the paper's statement holds only in part here (see the claims)."
        )
    )
