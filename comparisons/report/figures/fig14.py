"""The paper's Fig. 14: the interconnected rotor against an equivalent non-interconnected one.

The equivalent system replaces the interblade elements by root lag springs that give the
cyclic lag modes the same rotating frequency: omega_xi,eq^2 = omega_xi0^2 + 4 omega_h^2
cos^2(pi/Nb) sin^2(pi/Nb) (the modal factor of the elements, tests/test_modes.py). Baseline
(Nb = 3, omega_xi0 = 0.35), lag regressive damping over omega_h, interconnected vs equivalent:
Fig. 14a in ground contact and 14b in flight (free body), both about the hover trim (MBC); 14c in
forward flight about the propulsive trim (Floquet), mu = 0.2 and 0.4 (the paper does not give
its speed; it says the error grows with it). Every curve is a tracked, resolved sweep
(:mod:`comparisons.report.figures._sweep`): where the lag regressive frequency nears 0 in flight
(omega_h near 1.1) the mode meets the free body's roll root, a feature narrower than the grid,
which a per-point label turned into a jump to an inflow root.
"""

from __future__ import annotations

import json
import math
from functools import partial

import numpy as np
import xarray as xr

from analytic.params import RotorBodyParameters
from analytic.stability import modes, modes_many
from comparisons.report.claims import Claim
from comparisons.report.figures._sweep import Sweep, align, failures, together

NAME = "fig14"
SWEPT = ("interblade_stiffness", "stiffness_flight")
"""The dimensions along which the curves are tracked sweeps (tests/test_report.py)."""
TITLE = "Fig. 14: lag regressive damping, interconnected vs equivalent system"
SYSTEMS = ("interconnected", "equivalent")
DESCRIPTIONS = {
    "hover_real": ("lag regressive Re s about the hover trim (> 0 unstable)", "per rev"),
    "flight_real": ("lag regressive Re s about the propulsive trim, free body", "per rev"),
    "hover_frequency": ("lag regressive fixed-frame frequency about the hover trim", "per rev"),
    "flight_frequency": (
        "lag regressive fixed-frame frequency about the propulsive trim (0: overdamped)",
        "per rev",
    ),
    "stiffness_flight": ("interblade stiffness omega_h of the forward-flight sweeps", "per rev"),
    "hover_content": ("the content's label of the tracked lag regressive branch", "none"),
    "flight_content": ("the content's label of the tracked lag regressive branch", "none"),
    "condition": ("ground contact or free in flight (hover trim)", "none"),
    "system": ("rotor: interconnected or the equivalent non-interconnected one", "none"),
}
"""long_name and units of the dataset's names (:mod:`comparisons.report.figures._describe`)."""


def equivalent(params: RotorBodyParameters) -> RotorBodyParameters:
    """The non-interconnected rotor with the equivalent root lag spring (module docstring)."""
    nb = params.n_blades
    factor = 4 * math.cos(math.pi / nb) ** 2 * math.sin(math.pi / nb) ** 2
    frequency = math.sqrt(params.lag_frequency**2 + factor * params.interblade_stiffness**2)
    return params.replace(interblade_stiffness=0.0, lag_frequency=frequency)


def _modes(base: RotorBodyParameters, system: str, condition: str, stiffness: float):
    p = base.replace(interblade_stiffness=float(stiffness))
    return modes(equivalent(p) if system == "equivalent" else p, condition)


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
            labels=("lag regressive",),
            many=partial(_modes_many, base, system, condition) if flight else None,
            later=True,  # computed with the figure's other sweeps (together)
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
    stiffness = align(hover)
    stiffness_flight = align(flight)
    shape_h = (len(conditions), len(SYSTEMS), stiffness.size)
    hover_real = np.array([s.real("lag regressive") for s in hover]).reshape(shape_h)
    hover_content = np.array([s.content("lag regressive") for s in hover]).reshape(shape_h)
    hover_frequency = np.array([s.frequency("lag regressive") for s in hover]).reshape(shape_h)
    shape = (mus.size, len(SYSTEMS), stiffness_flight.size)
    flight_real = np.array([s.real("lag regressive") for s in flight]).reshape(shape)
    flight_content = np.array([s.content("lag regressive") for s in flight]).reshape(shape)
    flight_frequency = np.array([s.frequency("lag regressive") for s in flight]).reshape(shape)
    return xr.Dataset(
        {
            "hover_real": (("condition", "system", "interblade_stiffness"), hover_real),
            "flight_real": (("advance_ratio", "system", "stiffness_flight"), flight_real),
            "hover_content": (("condition", "system", "interblade_stiffness"), hover_content),
            "flight_content": (("advance_ratio", "system", "stiffness_flight"), flight_content),
            "hover_frequency": (("condition", "system", "interblade_stiffness"), hover_frequency),
            "flight_frequency": (
                ("advance_ratio", "system", "stiffness_flight"),
                flight_frequency,
            ),
        },
        coords={
            "condition": list(conditions),
            "system": list(SYSTEMS),
            "interblade_stiffness": stiffness,
            "advance_ratio": mus,
            "stiffness_flight": stiffness_flight,
        },
        attrs={
            "parameters": json.dumps(params.as_dict()),
            "units": "lag regressive Re s per rev",
            "failures": failures(flight),
        },
    )


def plot(ds: xr.Dataset):
    """Figs. 14a-c side by side: solid interconnected, dashed equivalent, Fig. 14c a colour
    per advance ratio; open circles where a branch's content is not lag regressive."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(14, 4), constrained_layout=True)
    titles = {"ground": "Fig. 14a: ground contact, hover trim", "air": "Fig. 14b: in flight, hover"}
    w = ds.interblade_stiffness.values
    for ax, condition in zip(axes, ds.condition.values, strict=False):
        for system, style in zip(SYSTEMS, ("-", "--"), strict=True):
            pick = {"condition": condition, "system": system}
            ax.plot(w, ds.hover_real.sel(pick), style, color="k", label=system)
            _mark_veered(ax, w, ds.hover_real.sel(pick), ds.hover_content.sel(pick))
        ax.set_title(titles.get(str(condition), str(condition)), fontsize="medium")
    ax = axes[2]
    wf = ds.stiffness_flight.values
    for k, mu in enumerate(ds.advance_ratio.values):
        for system, style in zip(SYSTEMS, ("-", "--"), strict=True):
            pick = {"advance_ratio": mu, "system": system}
            ax.plot(
                wf, ds.flight_real.sel(pick), style, color=f"C{k}", label=f"{system}, mu {mu:g}"
            )
            _mark_veered(ax, wf, ds.flight_real.sel(pick), ds.flight_content.sel(pick))
    ax.set_title("Fig. 14c: forward flight, propulsive trim", fontsize="medium")
    for ax in axes:
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xlabel("interblade stiffness omega_h (per rev)")
        ax.set_ylabel("lag regressive Re s (per rev, > 0 unstable)")
        handles, labels = ax.get_legend_handles_labels()
        unique = dict(zip(labels, handles, strict=True))
        ax.legend(unique.values(), unique.keys(), fontsize="x-small")
    fig.suptitle(TITLE, fontsize="medium")
    return fig


def _mark_veered(ax, w, real, content) -> None:
    """Open circles where the tracked branch's content is not lag regressive (it has veered
    into another mode's character: in flight, near the zero fixed-frame frequency, the free
    body's roll root and the inflow)."""
    veered = content.values != "lag regressive"
    if veered.any():
        ax.plot(
            w[veered],
            real.values[veered],
            "o",
            mfc="none",
            color="0.5",
            ms=4,
            label="content not lag regressive",
        )


def _gaps(ds: xr.Dataset):
    """Largest |Re s difference| for omega_h <= 0.4 and >= 1, per curve pair (hover
    conditions, then each advance ratio), over the points where neither tracked branch has
    veered into an inflow mode's character (coupling with the body is the lag regressive
    mode's own physics: ground and air resonance) nor is overdamped or beyond an overdamped
    point from the anchor (a real root among the free body's and the inflow's real roots,
    where which one is the lag regressive mode and what its content is are the labeller's
    tie-break: round-off decides them, and so the branch that continues past them)."""
    out = {}
    pick = [(str(c), "hover", {"condition": c}) for c in ds.condition.values]
    pick += [(f"mu {mu:g}", "flight", {"advance_ratio": mu}) for mu in ds.advance_ratio.values]
    for name, kind, where in pick:
        real = ds[f"{kind}_real"].sel(where)
        content = ds[f"{kind}_content"].sel(where).values.astype(str)
        frequency = ds[f"{kind}_frequency"].sel(where).values
        w = real[real.dims[-1]].values
        gap = np.abs(
            real.sel(system="interconnected").values - real.sel(system="equivalent").values
        )
        left_out = np.char.startswith(content, "inflow") | _past_collision(frequency, w)
        both = ~left_out.any(axis=0)
        out[name] = (_largest(gap[both & (w <= 0.4)]), _largest(gap[both & (w >= 1.0)]))
    return out


def _past_collision(frequency: np.ndarray, w: np.ndarray, anchor: float = 1.0) -> np.ndarray:
    """Where each tracked branch (rows of ``frequency``, along ``w``) is overdamped or beyond
    its first overdamped point, counted from the tracker's anchor outward both ways. Past a
    collision on the real axis, continuity does not say which of the real roots goes on as
    the lag regressive mode (the tracker's choice there turns on round-off and on which
    points converge: the continued trims, which converge at omega_h 1.139 too, gave another
    branch beyond it at mu 0.4)."""
    overdamped = frequency == 0.0
    k = int(np.argmin(np.abs(w - anchor)))
    up = np.logical_or.accumulate(overdamped[..., k:], axis=-1)  # from the anchor up
    down = np.logical_or.accumulate(overdamped[..., k::-1], axis=-1)[..., ::-1]  # and down
    return np.concatenate([down[..., :-1], up], axis=-1)  # both hold the anchor's own


def _largest(values: np.ndarray) -> float:
    """The largest value, or NaN where a window has no point to read (in flight the equivalent
    system's branch becomes an inflow mode just above omega_h = 1)."""
    return float(values.max()) if values.size else math.nan


def claims(ds: xr.Dataset) -> list[Claim]:
    values = _gaps(ds)
    hover = {k: v for k, v in values.items() if k in ("ground", "air")}
    flight = {k: v for k, v in values.items() if k.startswith("mu")}
    valid_low_only = all(low < 0.25 * high for low, high in hover.values())
    worse_in_flight = all(high > values["air"][1] for _, high in flight.values())
    speeds = [high for _, high in flight.values()]
    growing = len(speeds) > 1 and all(b > a for a, b in zip(speeds, speeds[1:], strict=False))
    flight_verdict = "reproduced" if worse_in_flight and growing else "partly"
    return [
        Claim(
            "The equivalent (non-interconnected) system represents the interconnected one for "
            "low omega_h only",
            "Fig. 14a-b",
            "largest |Re s difference| of the lag regressive mode for omega_h <= 0.4 and >= 1",
            "; ".join(f"{c}: {lo:.1e} and {hi:.1e}" for c, (lo, hi) in hover.items()),
            "reproduced" if valid_low_only else "partly",
            ""
            if valid_low_only
            else "the difference does not grow clearly with omega_h here (see the values)",
            source="hover_real: interconnected minus equivalent, each condition, over "
            "interblade_stiffness <= 0.4 and >= 1 where no hover_content is an inflow mode "
            "and no hover_frequency is 0 (overdamped) there or between there and omega_h = 1",
        ),
        Claim(
            "In forward flight the equivalent system's damping departs from the interconnected "
            "rotor's more so at high omega_h and high forward speeds",
            "Fig. 14c",
            "largest |Re s difference| for omega_h <= 0.4 and >= 1 at each advance ratio, "
            "against hover's (air) for omega_h >= 1",
            "; ".join(f"{c}: {lo:.1e} and {hi:.1e}" for c, (lo, hi) in flight.items())
            + f"; hover {values['air'][1]:.1e}",
            flight_verdict,
            ""
            if flight_verdict == "reproduced"
            else (
                "no point with omega_h >= 1 where neither branch is an inflow mode or "
                "overdamped (nan)"
                if any(math.isnan(high) for high in speeds)
                else "the quick run computes mu = 0.2 only; the full report compares 0.2 and 0.4"
                if len(speeds) == 1 and worse_in_flight
                else "in flight the difference for omega_h >= 1 is not above hover's here (see "
                "the values)"
                if not worse_in_flight
                else "the difference does not grow with the forward speed here (see the values)"
            ),
            source="flight_real and hover_real (condition air): interconnected minus "
            "equivalent, over stiffness_flight (interblade_stiffness) >= 1 and <= 0.4 where "
            "no flight_content (hover_content) is an inflow mode and no flight_frequency "
            "(hover_frequency) is 0 (overdamped) there or between there and omega_h = 1",
        ),
    ]
