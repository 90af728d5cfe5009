"""The paper's Figs. 8 and 9: ground-resonance stability boundaries in ground contact.

About the hover trim (3-state inflow), the stability of the system (its least stable exponent;
the unstable one is lag regressive coupled with body pitch or roll) over omega_h and a second
parameter: Fig. 8, the body roll frequency omega_r for several pitch frequencies omega_p
(C_T = 0.008); Fig. 9, the lag frequency omega_xi0 at C_T = 0.001: 9a-c omega_p varied with
omega_r = 0.75, 9d-f omega_r varied with omega_p = 0.25 (Nb = 3), 9g Nb = 3, 4, 5 with
omega_r = 0.75, omega_p = 0.45. The paper does not list the pitch and roll frequencies of 9a-f;
the values here (:data:`PANELS9`) are chosen so that 9c is the Nb = 3 panel of 9g.
The boundary is the zero contour of the least stable real part: located between grid points
where it changes sign and refined by root finding (scipy's brentq) to 1e-4.

Coleman's coincidence (Coleman and Feingold, NACA Report 1351, 1958): in ground contact the
regressive lag mode, at 1 - omega_xi0 per rev in the fixed frame without interblade stiffness,
goes unstable where it meets a body frequency; the data keep the least stable real part at
omega_h = 0 and omega_xi0 = 1 - omega_p, 1 - omega_r of each Fig. 9 panel to check that.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr
from scipy.optimize import brentq

from analytic.params import RotorBodyParameters
from analytic.stability import modes
from comparisons.report.claims import Claim
from comparisons.report.figures._parallel import parallel_map

NAME = "fig8-9"
TITLE = "Figs. 8-9: ground-resonance stability boundaries (ground contact, hover trim)"
LOW_THRUST_COEFFICIENT = 0.001  # Fig. 9's panels: C_T = 0.001 (Fig. 8 the baseline's 0.008)
DESCRIPTIONS = {
    **{f"fig8_{k}": (f"least stable Re s, Fig. 8 panel {k + 1}", "per rev") for k in range(8)},
    **{f"fig9_{k}": (f"least stable Re s, Fig. 9 panel {k + 1}", "per rev") for k in range(8)},
    "roll_frequency": ("body roll frequency omega_r", "per rev"),
    "lag_frequency": ("isolated-blade lag frequency omega_xi0", "per rev"),
}
"""long_name and units of the dataset's names (:mod:`comparisons.report.figures._describe`);
the panels' own parameters are in the attribute ``panels``."""


def _least_stable(p: RotorBodyParameters) -> float:
    return max(m.real for m in modes(p, "ground").modes)


def _boundary(base, name: str, x: np.ndarray, y: np.ndarray):
    """Grid of the least stable real part over (omega_h = x, name = y) and the refined
    boundary points (x, y) where it crosses zero along y."""
    grid = np.array(
        [
            [
                _least_stable(base.replace(interblade_stiffness=float(a), **{name: float(b)}))
                for b in y
            ]
            for a in x
        ]
    )
    points = []
    for i, a in enumerate(x):
        for j in np.flatnonzero(np.sign(grid[i, :-1]) != np.sign(grid[i, 1:])):

            def f(b, a=a):
                return _least_stable(base.replace(interblade_stiffness=float(a), **{name: b}))

            points.append((float(a), brentq(f, float(y[j]), float(y[j + 1]), xtol=1e-4)))
    return grid, np.array(points).reshape(-1, 2)


#: Fig. 9 panels: (label, Nb, omega_p, omega_r).
PANELS9 = (
    ("9a", 3, 0.25, 0.75),
    ("9b", 3, 0.35, 0.75),
    ("9c", 3, 0.45, 0.75),
    ("9d", 3, 0.25, 0.45),
    ("9e", 3, 0.25, 0.55),
    ("9f", 3, 0.25, 0.65),
    ("9g", 4, 0.45, 0.75),
    ("9g", 5, 0.45, 0.75),
)


def _panel9(base: RotorBodyParameters, x: np.ndarray, lag: np.ndarray):
    """One Fig. 9 panel: the map, its boundary and the least stable real part at Coleman's
    coincidences (omega_h = 0, omega_xi0 = 1 - omega_p and 1 - omega_r)."""
    grid, points = _boundary(base, "lag_frequency", x, lag)
    coincidence = {
        body: _least_stable(base.replace(interblade_stiffness=0.0, lag_frequency=1.0 - w))
        for body, w in (("pitch", base.pitch_frequency), ("roll", base.roll_frequency))
    }
    return grid, points, coincidence


def _call(function, *arguments):
    return function(*arguments)


def compute(params: RotorBodyParameters, quick: bool = False) -> xr.Dataset:
    x = np.linspace(0.0, 2.0, 9 if quick else 21)
    roll = np.linspace(0.25, 0.75, 5 if quick else 11)
    lag = np.linspace(0.1, 0.9, 5 if quick else 17)
    pitches = (0.7,) if quick else (0.15, 0.4, 0.7)
    panels9 = (PANELS9[2],) if quick else PANELS9
    low_thrust = LOW_THRUST_COEFFICIENT / params.solidity  # as blade loading C_T / sigma
    bases9 = [
        params.replace(n_blades=nb, pitch_frequency=wp, roll_frequency=wr, blade_loading=low_thrust)
        for _, nb, wp, wr in panels9
    ]
    jobs = [
        (_boundary, params.replace(pitch_frequency=wp), "roll_frequency", x, roll) for wp in pitches
    ]
    jobs += [(_panel9, base, x, lag) for base in bases9]
    results = parallel_map(_call, jobs, "fig8-9 panels")  # one pool for both: cores busy
    results8, results9 = results[: len(pitches)], results[len(pitches) :]
    data, attrs = {}, {}
    for k, (wp, (grid, points)) in enumerate(zip(pitches, results8, strict=True)):
        data[f"fig8_{k}"] = (("interblade_stiffness", "roll_frequency"), grid)
        attrs[f"fig8_{k}"] = json.dumps(
            {
                "pitch_frequency": wp,
                "thrust_coefficient": params.blade_loading * params.solidity,
                "boundary": points.tolist(),
            }
        )
    for k, ((label, nb, wp, wr), (grid, points, coincidence)) in enumerate(
        zip(panels9, results9, strict=True)
    ):
        data[f"fig9_{k}"] = (("interblade_stiffness", "lag_frequency"), grid)
        attrs[f"fig9_{k}"] = json.dumps(
            {
                "panel": label,
                "n_blades": nb,
                "pitch_frequency": wp,
                "roll_frequency": wr,
                "thrust_coefficient": LOW_THRUST_COEFFICIENT,
                "boundary": points.tolist(),
                "coincidence_real": coincidence,
            }
        )
    return xr.Dataset(
        data,
        coords={"interblade_stiffness": x, "roll_frequency": roll, "lag_frequency": lag},
        attrs={
            "parameters": json.dumps(params.as_dict()),
            "panels": json.dumps(attrs),
            "units": "least stable Re s per rev; frequencies per rev",
        },
    )


def plot(ds: xr.Dataset):
    import matplotlib.pyplot as plt

    panels = json.loads(ds.attrs["panels"])
    base = json.loads(ds.attrs["parameters"])
    baseline_ct = base["blade_loading"] * base["solidity"]
    columns = min(4, len(panels))
    rows = -(-len(panels) // columns)
    fig, axes = plt.subplots(
        rows, columns, figsize=(3.2 * columns, 3.0 * rows), squeeze=False, constrained_layout=True
    )
    for ax in axes.flat[len(panels) :]:
        ax.set_visible(False)
    for ax, (key, info) in zip(axes.flat, panels.items(), strict=False):
        info = json.loads(info)
        y_name = "roll_frequency" if key.startswith("fig8") else "lag_frequency"
        grid = ds[key].values
        if (grid > 0).any():  # the zero contour of the least stable real part, interpolated
            xy = (ds.interblade_stiffness, ds[y_name], grid.T)
            ax.contourf(*xy, levels=[0.0, grid.max()], colors=["tab:red"], alpha=0.25)
            ax.contour(*xy, levels=[0.0], colors=["tab:red"], linewidths=0.8)
        b = np.array(info["boundary"]).reshape(-1, 2)
        if b.size:
            ax.plot(b[:, 0], b[:, 1], "k.", ms=3)
        ax.set_xlabel("omega_h (per rev)", fontsize="small")
        ax.set_ylabel("omega_r" if key.startswith("fig8") else "omega_xi0", fontsize="small")
        label = (
            f"Fig. 8: omega_p {info['pitch_frequency']:g}, C_T {baseline_ct:g}"
            if key.startswith("fig8")
            else f"Fig. {info['panel']}: Nb {info['n_blades']}, omega_p "
            f"{info['pitch_frequency']:g}, omega_r {info['roll_frequency']:g}, "
            f"C_T {LOW_THRUST_COEFFICIENT:g}"
        )
        ax.set_title(label, fontsize="x-small")
    fig.suptitle(
        "Figs. 8-9: stability boundaries, ground contact (shaded: unstable; dots: "
        "boundary refined by root finding)",
        fontsize="small",
    )
    return fig


def claims(ds: xr.Dataset) -> list[Claim]:
    panels = {k: json.loads(v) for k, v in json.loads(ds.attrs["panels"]).items()}
    unstable = {k: float((ds[k].values > 0).mean()) for k in panels}
    nine = [k for k in panels if k.startswith("fig9")]
    maps = {
        panels[k]["n_blades"]: ds[k].values > 0
        for k in nine
        if panels[k]["pitch_frequency"] == 0.45 and panels[k]["roll_frequency"] == 0.75
    }
    reference = maps.get(3)
    disagree = {nb: float((m != reference).mean()) for nb, m in maps.items() if nb != 3}
    differ = bool(disagree) and min(disagree.values()) > 0.0
    removed = all(_last_unstable(ds, k) < 2.0 for k in panels)
    coincidences = [
        (panels[k]["panel"], panels[k]["n_blades"], body, real)
        for k in nine
        for body, real in panels[k]["coincidence_real"].items()
    ]
    coupled = all(real > 0.0 for *_, real in coincidences)
    return [
        Claim(
            "Beyond a certain value of omega_h (which depends on omega_r) the lag regressive "
            "mode is completely stable for all omega_h",
            "Figs. 8-9",
            "unstable fraction of each (omega_h, frequency) map; largest omega_h still unstable",
            ", ".join(
                f"{_label(panels[k])}: {unstable[k]:.0%} (up to omega_h "
                f"{_last_unstable(ds, k):.2f})"
                for k in panels
            ),
            "reproduced" if removed else "partly",
            "" if removed else "some map stays unstable up to omega_h = 2",
            source=(
                "fig8_* and fig9_* (least stable Re s maps): fraction > 0; the largest "
                "interblade_stiffness with a value > 0"
            ),
        ),
        Claim(
            "The regions of instability arise from the coupling between the lag regressive "
            "and the body pitch or roll modes",
            "Fig. 9a-f",
            "least stable Re s at omega_h = 0 where the regressive lag frequency 1 - omega_xi0 "
            "meets omega_p or omega_r (Coleman's coincidence)",
            ", ".join(
                f"{label} Nb {nb} {body}: {real:+.4f}" for label, nb, body, real in coincidences
            ),
            "reproduced" if coupled else "partly",
            ""
            if coupled
            else "some coincidence of the regressive lag and a body frequency is stable",
            source="attribute panels: coincidence_real of each Fig. 9 panel",
        ),
        Claim(
            "For Nb = 3, 4, 5 (omega_r = 0.75, omega_p = 0.45) the regions of instability "
            "differ because of the interblade spacing",
            "Fig. 9g",
            "fraction of the omega_xi0-omega_h map where Nb = 4 or 5 and Nb = 3 disagree on "
            "stability",
            ", ".join(f"Nb {nb}: {v:.0%}" for nb, v in disagree.items()) or "(quick: Nb 3 only)",
            "reproduced" if differ else "partly",
            "" if differ else "the quick run computes Nb = 3 only",
            source="fig9_* of the Fig. 9g panels (Nb 3, 4, 5): sign agreement over the map",
        ),
    ]


def _label(info: dict) -> str:
    if "panel" in info:
        return f"Fig. {info['panel']} (Nb {info['n_blades']})"
    return f"Fig. 8 (omega_p {info['pitch_frequency']:g})"


def _last_unstable(ds: xr.Dataset, key: str) -> float:
    grid = ds[key].values > 0
    rows = np.flatnonzero(grid.any(axis=1))
    return float(ds.interblade_stiffness.values[rows[-1]]) if rows.size else 0.0
