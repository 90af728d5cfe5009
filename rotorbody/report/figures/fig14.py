"""The paper's Fig. 14: the interconnected rotor against an equivalent non-interconnected one.

The equivalent system replaces the interblade elements by root lag springs that give the
cyclic lag modes the same rotating frequency: omega_xi,eq^2 = omega_xi0^2 + 4 omega_h^2
cos^2(pi/Nb) sin^2(pi/Nb) (the modal factor of the elements, tests/test_modes.py). Baseline
(Nb = 3, omega_xi0 = 0.35), lag regressive damping over omega_h, interconnected vs equivalent:
Fig. 14a in ground contact and 14b in flight (free body), both about the hover trim (MBC); 14c in
forward flight about the propulsive trim (Floquet), mu = 0.2 and 0.4 (the paper does not give
its speed; it says the error grows with it). Every curve is a tracked, resolved sweep
(:mod:`rotorbody.report.figures._sweep`): where the lag regressive frequency nears 0 in flight
(omega_h near 1.1) the mode meets the free body's roll root, a feature narrower than the grid,
which a per-point label turned into a jump to an inflow root.
"""

from __future__ import annotations

import json
import math
from functools import partial
from typing import Any

import numpy as np
import xarray as xr

from rotorbody.analysis import modes, modes_many
from rotorbody.model.params import RotorBodyParameters
from rotorbody.report.claims import Claim, part
from rotorbody.report.figures._style import mark_failures, outside_legend, segmented
from rotorbody.report.figures._sweep import (
    FLIGHT_REFINEMENTS,
    Sweep,
    align,
    content_labels,
    curve_arrays,
    failures,
    together,
    union,
)
from rotorbody.stability.tracking import REFINEMENTS

NAME = "fig14"
SWEPT = ("interblade_stiffness", "stiffness_flight")
"""The dimensions along which the curves are tracked sweeps (tests/test_report.py)."""
TITLE = "Fig. 14: lag regressive damping, interconnected vs equivalent system"
SYSTEMS = ("interconnected", "equivalent")
LABEL = "lag regressive"
DESCRIPTIONS = {
    "hover_real": ("lag regressive Re s about the hover trim (> 0 unstable)", "per rev"),
    "flight_real": ("lag regressive Re s about the propulsive trim, free body", "per rev"),
    "hover_frequency": ("lag regressive fixed-frame frequency about the hover trim", "per rev"),
    "flight_frequency": (
        "lag regressive fixed-frame frequency about the propulsive trim (0: overdamped)",
        "per rev",
    ),
    "stiffness_flight": ("interblade stiffness omega_h of the forward-flight sweeps", "per rev"),
    "condition": ("ground contact or free in flight (hover trim)", "none"),
    "system": ("rotor: interconnected or the equivalent non-interconnected one", "none"),
}
"""long_name and units of the dataset's names (:mod:`rotorbody.report.figures._describe`)."""


def equivalent(params: RotorBodyParameters) -> RotorBodyParameters:
    """The non-interconnected rotor with the equivalent root lag spring (module docstring)."""
    nb = params.n_blades
    factor = 4 * math.cos(math.pi / nb) ** 2 * math.sin(math.pi / nb) ** 2
    frequency = math.sqrt(params.lag_frequency**2 + factor * params.interblade_stiffness**2)
    return params.replace(interblade_stiffness=0.0, lag_frequency=frequency)


def _modes(base: RotorBodyParameters, system: str, condition: str, stiffness: float, start=None):
    p = base.replace(interblade_stiffness=float(stiffness))
    return modes(equivalent(p) if system == "equivalent" else p, condition, start=start)


def _modes_many(base: RotorBodyParameters, system: str, condition: str, stiffnesses):
    """:func:`_modes` at many stiffnesses at once (each trim continued from the last)."""
    sets = [base.replace(interblade_stiffness=float(w)) for w in stiffnesses]
    return modes_many([equivalent(p) if system == "equivalent" else p for p in sets], condition)


def _sweeps(base, condition: str, grid: np.ndarray) -> list[Sweep]:
    flight = base.advance_ratio != 0.0
    return [
        Sweep(
            partial(_modes, base, system, condition),
            grid,
            f"fig14 {condition} {system}",
            labels=(LABEL,),
            many=partial(_modes_many, base, system, condition) if flight else None,
            later=True,  # computed with the figure's other sweeps (together)
            refinements=FLIGHT_REFINEMENTS if flight else REFINEMENTS,
        )
        for system in SYSTEMS
    ]


def compute(params: RotorBodyParameters, quick: bool = False) -> xr.Dataset:
    conditions = ("ground", "air")
    mus = np.array([0.2]) if quick else np.array([0.2, 0.4])
    hover = [
        s for c in conditions for s in _sweeps(params, c, np.linspace(0, 2, 11 if quick else 41))
    ]
    flight = [
        s
        for mu in mus
        for s in _sweeps(
            params.replace(advance_ratio=float(mu)),
            "air",
            np.linspace(0.0, 2.0, 6 if quick else 11),
        )
    ]
    together([*hover, *flight])
    stiffness = align(hover)  # hover: MBC, cheap; flight: each sweep its own values
    stiffness_flight = union(flight)
    contents = content_labels([*hover, *flight])
    data: dict[str, Any] = {}
    for kind, sweeps, dims, values in (
        ("hover", hover, ("condition", "system", "interblade_stiffness"), stiffness),
        ("flight", flight, ("advance_ratio", "system", "stiffness_flight"), stiffness_flight),
    ):
        arrays = [curve_arrays(s, (LABEL,), contents, values) for s in sweeps]
        shape = (-1, len(SYSTEMS), arrays[0].real.shape[0])
        for name in ("real", "frequency"):
            data[f"{kind}_{name}"] = (
                dims,
                np.array([getattr(a, name)[:, 0] for a in arrays]).reshape(shape),
            )
            data[f"{kind}_{name}_segment"] = (
                dims,
                np.array([a.segment[:, 0] for a in arrays]).reshape(shape),
            )
            data[f"{kind}_{name}_content"] = (
                (*dims, "content"),
                np.array([a.content[:, 0] for a in arrays]).reshape(*shape, len(contents)),
                {"label": LABEL},
            )
    return xr.Dataset(
        data,
        coords={
            "condition": list(conditions),
            "system": list(SYSTEMS),
            "interblade_stiffness": stiffness,
            "advance_ratio": mus,
            "stiffness_flight": stiffness_flight,
            "content": contents,
        },
        attrs={
            "parameters": json.dumps(params.as_dict()),
            "units": "lag regressive Re s per rev",
            "failures": failures([*hover, *flight]),
        },
    )


def plot(ds: xr.Dataset):
    """Figs. 14a-c side by side: solid interconnected, dashed equivalent, Fig. 14c a colour
    per advance ratio; each curve broken where its root is not the lag regressive mode (an
    overdamped pair, an inflow or body root: :mod:`rotorbody.report.figures._sweep`)."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2), constrained_layout=True)
    titles = {"ground": "Fig. 14a: ground contact, hover trim", "air": "Fig. 14b: in flight, hover"}
    w = ds.interblade_stiffness.values
    for ax, condition in zip(axes, ds.condition.values, strict=False):
        for system, style in zip(SYSTEMS, ("-", "--"), strict=True):
            pick = {"condition": condition, "system": system}
            segmented(
                ax,
                w,
                ds.hover_real.sel(pick),
                ds.hover_real_segment.sel(pick),
                linestyle=style,
                color="k",
                label=system,
            )
        ax.set_title(titles.get(str(condition), str(condition)), fontsize="medium")
    ax = axes[2]
    wf = ds.stiffness_flight.values
    for k, mu in enumerate(ds.advance_ratio.values):
        for system, style in zip(SYSTEMS, ("-", "--"), strict=True):
            pick = {"advance_ratio": mu, "system": system}
            segmented(
                ax,
                wf,
                ds.flight_real.sel(pick),
                ds.flight_real_segment.sel(pick),
                linestyle=style,
                color=f"C{k}",
                label=f"{system}, mu {mu:g}",
            )
    ax.set_title("Fig. 14c: forward flight, propulsive trim", fontsize="medium")
    mark_failures(ax, ds.attrs.get("failures", ""))
    for ax in axes:
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xlabel("interblade stiffness omega_h (per rev)")
        ax.set_ylabel("lag regressive Re s (per rev, > 0 unstable)")
        outside_legend(ax)
    fig.suptitle(TITLE, fontsize="medium")
    return fig


def _gaps(ds: xr.Dataset):
    """Largest ``|Re s difference|`` for omega_h <= 0.4 and >= 1, per curve pair (hover
    conditions, then each advance ratio), over the points where both curves show the lag
    regressive mode (not broken: :mod:`rotorbody.report.figures._sweep`) at the same
    frequency (within :data:`SAME_FREQUENCY`)."""
    out = {}
    pick = [(str(c), "hover", {"condition": c}) for c in ds.condition.values]
    pick += [(f"mu {mu:g}", "flight", {"advance_ratio": mu}) for mu in ds.advance_ratio.values]
    for name, kind, where in pick:
        real = ds[f"{kind}_real"].sel(where)
        w = real[real.dims[-1]].values
        gap = np.abs(
            real.sel(system="interconnected").values - real.sel(system="equivalent").values
        )
        both = np.isfinite(gap)
        if f"{kind}_frequency" in ds:  # the same mode in both: the equivalent rotor is made
            f = ds[f"{kind}_frequency"].sel(where)  # to give the lag regressive frequency
            apart = np.asarray(np.abs(f.sel(system="interconnected") - f.sel(system="equivalent")))
            both &= apart <= SAME_FREQUENCY
        out[name] = (_largest(gap[both & (w <= 0.4)]), _largest(gap[both & (w >= 1.0)]))
    return out


def _largest(values: np.ndarray) -> float:
    """The largest value, or NaN where a window has no point to read (in flight the equivalent
    system's branch becomes an inflow mode just above omega_h = 1)."""
    return float(values.max()) if values.size else math.nan


SAME_FREQUENCY = 0.05
"""The equivalent rotor's lag regressive frequency is the interconnected one's by construction
(in vacuo); a point where the two differ by more than this (per rev) compares unlike roots
(in flight near omega_h 1.15-1.3 the equivalent branch is at 0.006-0.07 per rev against
0.10-0.18) and is not read."""
CLOSE = 0.25
"""'Close for small omega_h' against 'substantially in error' at high omega_h: the largest
difference for omega_h <= 0.4 below this fraction of that for omega_h >= 1."""


def claims(ds: xr.Dataset) -> list[Claim]:
    values = _gaps(ds)
    hover = {k: v for k, v in values.items() if k in ("ground", "air")}
    flight = {k: v for k, v in values.items() if k.startswith("mu")}
    return [_hover_claim(hover), _flight_claim(values, flight, _broken_from(ds))]


def _high_window(ds: xr.Dataset) -> dict[str, tuple[int, int, float, float]]:
    """Per advance ratio, the flight points with omega_h >= 1 that the comparison reads (both
    curves drawn, their frequencies within :data:`SAME_FREQUENCY`): (read, of, first, last)."""
    wf = ds.stiffness_flight.values
    out = {}
    for mu in ds.advance_ratio.values:
        real = ds.flight_real.sel(advance_ratio=mu)
        f = ds.flight_frequency.sel(advance_ratio=mu)
        both = np.isfinite(real).all("system").values & (
            np.abs(f.sel(system="interconnected") - f.sel(system="equivalent")).values
            <= SAME_FREQUENCY
        )
        high = wf >= 1.0
        read = wf[both & high]
        first, last = (float(read.min()), float(read.max())) if read.size else (np.nan, np.nan)
        out[f"mu {mu:g}"] = (int(read.size), int(high.sum()), first, last)
    return out


def _broken_from(ds: xr.Dataset) -> str | None:
    """What the comparison reads of the flight curves for omega_h >= 1, where it does not read
    them all (the explanation of Fig. 14c's row), or None."""
    window = _high_window(ds)
    if all(read == of for read, of, _, _ in window.values()):
        return None
    listed = "; ".join(
        f"{key}: {read} of {of}" + (f", omega_h {first:.2f}-{last:.2f}" if read else "")
        for key, (read, of, first, last) in window.items()
    )
    return (
        "for omega_h >= 1 in flight the comparison reads only the points where both rotors' "
        f"roots are the lag regressive mode with frequencies within {SAME_FREQUENCY:g} per rev "
        f"({listed}); at the others a curve meets the free body's real roots or the inflow "
        "(broken, not drawn), or the equivalent branch is another root"
    )


def _frequency_zero(ds: xr.Dataset) -> float:
    """The omega_h where the hover lag regressive fixed-frame frequency is least (ground
    contact, interconnected rotor): where it passes 0."""
    f = ds.hover_frequency.sel(condition=ds.condition.values[0], system="interconnected").values
    return float(ds.interblade_stiffness.values[int(np.nanargmin(f))])


def _hover_claim(hover: dict) -> Claim:
    parts = [
        part(
            f"{condition}: close for low omega_h (<= 0.4), in error at high omega_h (>= 1; "
            "the paper: > 0.4)",
            low < CLOSE * high,
            f"largest difference {low:.1e} for omega_h <= 0.4 below {CLOSE:g} x {high:.1e} "
            "for omega_h >= 1",
        )
        for condition, (low, high) in hover.items()
    ]
    return Claim.graded(
        "The equivalent (non-interconnected) system represents the interconnected one for "
        "low omega_h only",
        "Fig. 14a-b",
        "largest |Re s difference| of the lag regressive mode for omega_h <= 0.4 and >= 1",
        "; ".join(f"{c}: {lo:.1e} and {hi:.1e}" for c, (lo, hi) in hover.items()),
        parts,
        source="hover_real: interconnected minus equivalent, each condition, over "
        "interblade_stiffness <= 0.4 and >= 1 where both curves are drawn and their "
        "hover_frequency agree within 0.05",
    )


def _flight_claim(values: dict, flight: dict, broken_from: str | None = None) -> Claim:
    hover_high = values["air"][1]
    speeds = [high for _, high in flight.values()]
    parts = [
        part(
            "more so at high omega_h, at every advance ratio",
            all(high > low for low, high in flight.values()),
            ", ".join(f"{c}: {hi:.1e} against {lo:.1e}" for c, (lo, hi) in flight.items())
            + " (omega_h >= 1 against <= 0.4)",
        ),
        part(
            "more so in forward flight than in hover (omega_h >= 1)",
            all(high > hover_high for high in speeds),
            f"{', '.join(f'{h:.1e}' for h in speeds)} against hover's {hover_high:.1e}",
        ),
        part(
            "more so at higher forward speed",
            all(b > a for a, b in zip(speeds, speeds[1:], strict=False))
            if len(speeds) > 1
            else None,
            f"omega_h >= 1: {', '.join(f'{h:.1e}' for h in speeds)} with mu"
            if len(speeds) > 1
            else "one advance ratio in the quick run (mu = 0.2)",
        ),
    ]
    return Claim.graded(
        "In forward flight the equivalent system's damping departs from the interconnected "
        "rotor's more so at high omega_h and high forward speeds",
        "Fig. 14c",
        "largest |Re s difference| for omega_h <= 0.4 and >= 1 at each advance ratio, "
        "against hover's (air) for omega_h >= 1",
        "; ".join(f"{c}: {lo:.1e} and {hi:.1e}" for c, (lo, hi) in flight.items())
        + f"; hover {hover_high:.1e}",
        parts,
        explanation=broken_from or "",
        source="flight_real and hover_real (condition air): interconnected minus equivalent, "
        "over stiffness_flight (interblade_stiffness) >= 1 and <= 0.4 where both curves are "
        "drawn and their flight_frequency (hover_frequency) agree within 0.05",
    )


def summary(ds: xr.Dataset) -> str:
    """The section's words: what is shown, what agrees and what differs."""
    values = _gaps(ds)
    return (
        "Fig. 14 compares the lag regressive mode of the interconnected rotor with that of an "
        "equivalent rotor without elements whose root lag spring gives the cyclic lag modes "
        "the same rotating frequency, in ground contact, in hover and in forward flight. In "
        f"ground contact the two differ by at most {values['ground'][0]:.1e} per rev for "
        f"omega_h <= 0.4 and by up to {values['ground'][1]:.1e} for omega_h >= 1, as the "
        "paper finds (close at low omega_h, in error at high). In forward flight, for omega_h "
        "of 1 and above, parts of the curves are broken where the lag regressive root meets the "
        "free body's real roots or the inflow (its fixed-frame frequency passes 0 near omega_h "
        f"{_frequency_zero(ds):.2f} in hover); those points are not drawn."
    )
