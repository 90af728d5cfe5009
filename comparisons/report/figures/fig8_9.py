"""The paper's Figs. 8 and 9: ground-resonance stability boundaries in ground contact.

About the hover trim (3-state inflow), the stability of the system (its least stable exponent;
the unstable one is lag regressive coupled with body pitch or roll) over omega_h and a second
parameter: Fig. 8, the body roll frequency omega_r for several pitch frequencies omega_p
(C_T = 0.008); Fig. 9, the lag frequency omega_xi0 at C_T = 0.001: 9a-c omega_p varied with
omega_r = 0.75, 9d-f omega_r varied with omega_p = 0.25 (Nb = 3), 9g Nb = 3, 4, 5 with
omega_r = 0.75, omega_p = 0.45. The paper does not list the pitch and roll frequencies of 9a-f;
the values here (:data:`PANELS9`) are chosen so that 9c is the Nb = 3 panel of 9g.
The boundary is the zero contour of the least stable real part: located between grid points
where it changes sign and refined by root finding (scipy's brentq) to 1e-4. The plot shades and
draws it through the grid and the refined points together (a triangulation in which the refined
points are zeros), so the edge passes through them.

Data: ``fig8_least_stable_real`` (one map per ``fig8_pitch_frequency``) and
``fig9_least_stable_real`` (one per ``fig9_panel``, whose Nb, omega_p and omega_r are the
coordinates ``fig9_n_blades``, ``fig9_pitch_frequency``, ``fig9_roll_frequency``); the refined
boundary points ``fig8_boundary_*`` and ``fig9_boundary_*`` (NaN past a panel's last point);
``fig9_coincidence_real``; the thrust coefficients of the two figures as attributes.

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
from comparisons.report.figures._parallel import call, parallel_map

NAME = "fig8-9"
GRIDS = ("interblade_stiffness", "roll_frequency", "lag_frequency")
"""The map grids whose points the claims read (tests/test_report.py drops each in turn)."""
TITLE = "Figs. 8-9: ground-resonance stability boundaries (ground contact, hover trim)"
LOW_THRUST_COEFFICIENT = 0.001  # Fig. 9's panels: C_T = 0.001 (Fig. 8 the baseline's 0.008)
DESCRIPTIONS = {
    "fig8_least_stable_real": ("least stable Re s, Fig. 8 (C_T = 0.008)", "per rev"),
    "fig9_least_stable_real": ("least stable Re s, Fig. 9 (C_T = 0.001)", "per rev"),
    "fig8_boundary_stiffness": ("omega_h of the refined boundary points, Fig. 8", "per rev"),
    "fig8_boundary_roll_frequency": ("omega_r of the refined boundary points", "per rev"),
    "fig9_boundary_stiffness": ("omega_h of the refined boundary points, Fig. 9", "per rev"),
    "fig9_boundary_lag_frequency": ("omega_xi0 of the refined boundary points", "per rev"),
    "fig9_coincidence_real": (
        "least stable Re s at omega_h = 0, omega_xi0 = 1 - omega_p or 1 - omega_r",
        "per rev",
    ),
    "fig8_pitch_frequency": ("body pitch frequency omega_p of the Fig. 8 panel", "per rev"),
    "fig9_panel": ("the paper's panel (9g: with its Nb)", "none"),
    "fig9_n_blades": ("number of blades Nb of the Fig. 9 panel", "none"),
    "fig9_pitch_frequency": ("body pitch frequency omega_p of the Fig. 9 panel", "per rev"),
    "fig9_roll_frequency": ("body roll frequency omega_r of the Fig. 9 panel", "per rev"),
    "body": ("the body mode whose frequency the regressive lag frequency meets", "none"),
    "fig8_boundary_point": ("index of a refined boundary point (NaN past a panel's last)", "none"),
    "fig9_boundary_point": ("index of a refined boundary point (NaN past a panel's last)", "none"),
    "roll_frequency": ("body roll frequency omega_r", "per rev"),
    "lag_frequency": ("isolated-blade lag frequency omega_xi0", "per rev"),
}
"""long_name and units of the dataset's names (:mod:`comparisons.report.figures._describe`).
Each panel's own parameters are coordinates along ``fig8_pitch_frequency`` and ``fig9_panel``;
the thrust coefficients are the attributes ``fig8_thrust_coefficient`` and
``fig9_thrust_coefficient``."""


def _least_stable(p: RotorBodyParameters, start=None) -> float:
    return max(m.real for m in modes(p, "ground", start=start).modes)


def _row(base, name: str, a: float, y: np.ndarray):
    """One row of a map: the least stable real part at omega_h = a over ``name`` = y and the
    refined boundary points (a, y) where it crosses zero along y. Each point's hover trim
    starts from its neighbour's along the row (continuation: the same trims to round-off),
    and the root finding from the trim beside the crossing."""
    row = np.empty(len(y))
    neighbours = []
    previous = None
    for j, b in enumerate(y):
        point = base.replace(interblade_stiffness=float(a), **{name: float(b)})
        previous = modes(point, "ground", start=previous)
        neighbours.append(previous)
        row[j] = max(m.real for m in previous.modes)
    points = []
    for j in np.flatnonzero(np.sign(row[:-1]) != np.sign(row[1:])):

        def f(b, near=neighbours[j]):
            point = base.replace(interblade_stiffness=float(a), **{name: b})
            return _least_stable(point, near)

        points.append((float(a), brentq(f, float(y[j]), float(y[j + 1]), xtol=1e-4)))
    return row, points


def _boundary(rows) -> tuple[np.ndarray, np.ndarray]:
    """A map's grid (omega_h, second parameter) and its refined boundary points, from its
    rows (:func:`_row`, one per omega_h)."""
    grid = np.array([row for row, _ in rows])
    points = [point for _, row_points in rows for point in row_points]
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


def _coincidence(base: RotorBodyParameters, body_frequency: float) -> float:
    """The least stable real part at Coleman's coincidence omega_h = 0, omega_xi0 = 1 -
    ``body_frequency``."""
    return _least_stable(base.replace(interblade_stiffness=0.0, lag_frequency=1.0 - body_frequency))


def _padded(points: list[np.ndarray]) -> np.ndarray:
    """The panels' boundary points (n_i, 2) as one (panels, most, 2) array, NaN past each
    panel's last point (the panels have different numbers of points)."""
    most = max([len(p) for p in points] + [1])
    out = np.full((len(points), most, 2), np.nan)
    for k, p in enumerate(points):
        out[k, : len(p)] = p
    return out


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
    maps = [(params.replace(pitch_frequency=wp), "roll_frequency", roll) for wp in pitches]
    maps += [(base, "lag_frequency", lag) for base in bases9]
    # one task per map row (each row its own continuation), then the coincidences: many
    # tasks of similar size keep every worker busy to the end
    jobs = [(_row, base, name, float(a), y) for base, name, y in maps for a in x]
    jobs += [(_coincidence, b, b.pitch_frequency) for b in bases9]
    jobs += [(_coincidence, b, b.roll_frequency) for b in bases9]
    results = parallel_map(call, jobs, "fig8-9 map rows")  # one pool for all: cores busy
    rows, coincidences = results[: len(maps) * x.size], results[len(maps) * x.size :]
    boundaries = [_boundary(rows[k * x.size : (k + 1) * x.size]) for k in range(len(maps))]
    results8, results9 = boundaries[: len(pitches)], boundaries[len(pitches) :]
    coincidence = np.array(coincidences).reshape(2, len(bases9)).T  # (panel, body)
    boundary8 = _padded([points for _, points in results8])
    boundary9 = _padded([points for _, points in results9])
    eight, nine = (
        ("fig8_pitch_frequency", "fig8_boundary_point"),
        ("fig9_panel", "fig9_boundary_point"),
    )
    panel_names = [label if label != "9g" else f"9g Nb {nb}" for label, nb, _, _ in panels9]
    return xr.Dataset(
        {
            "fig8_least_stable_real": (
                ("fig8_pitch_frequency", "interblade_stiffness", "roll_frequency"),
                np.array([grid for grid, _ in results8]),
            ),
            "fig9_least_stable_real": (
                ("fig9_panel", "interblade_stiffness", "lag_frequency"),
                np.array([grid for grid, _ in results9]),
            ),
            "fig8_boundary_stiffness": (eight, boundary8[..., 0]),
            "fig8_boundary_roll_frequency": (eight, boundary8[..., 1]),
            "fig9_boundary_stiffness": (nine, boundary9[..., 0]),
            "fig9_boundary_lag_frequency": (nine, boundary9[..., 1]),
            "fig9_coincidence_real": (("fig9_panel", "body"), coincidence),
        },
        coords={
            "interblade_stiffness": x,
            "roll_frequency": roll,
            "lag_frequency": lag,
            "fig8_pitch_frequency": list(pitches),
            "fig9_panel": panel_names,
            "fig9_n_blades": ("fig9_panel", [nb for _, nb, _, _ in panels9]),
            "fig9_pitch_frequency": ("fig9_panel", [wp for _, _, wp, _ in panels9]),
            "fig9_roll_frequency": ("fig9_panel", [wr for _, _, _, wr in panels9]),
            "body": ["pitch", "roll"],
            "fig8_boundary_point": np.arange(boundary8.shape[1]),
            "fig9_boundary_point": np.arange(boundary9.shape[1]),
        },
        attrs={
            "parameters": json.dumps(params.as_dict()),
            "fig8_thrust_coefficient": params.blade_loading * params.solidity,
            "fig9_thrust_coefficient": LOW_THRUST_COEFFICIENT,
            "units": "least stable Re s per rev; frequencies per rev",
        },
    )


def _panels(ds: xr.Dataset):
    """(title, map (omega_h, y), y name, y values, boundary x, boundary y) for every panel."""
    out = []
    ct8, ct9 = ds.attrs["fig8_thrust_coefficient"], ds.attrs["fig9_thrust_coefficient"]
    for wp in ds.fig8_pitch_frequency.values:
        pick = {"fig8_pitch_frequency": wp}
        out.append(
            (
                f"Fig. 8: omega_p {wp:g}, C_T {ct8:g}",
                ds.fig8_least_stable_real.sel(pick).values,
                "omega_r",
                ds.roll_frequency.values,
                ds.fig8_boundary_stiffness.sel(pick).values,
                ds.fig8_boundary_roll_frequency.sel(pick).values,
            )
        )
    for panel in ds.fig9_panel.values:
        one = ds.sel(fig9_panel=panel)
        out.append(
            (
                f"Fig. {str(panel).split()[0]}: Nb {int(one.fig9_n_blades)}, omega_p "
                f"{float(one.fig9_pitch_frequency):g}, omega_r {float(one.fig9_roll_frequency):g}, "
                f"C_T {ct9:g}",
                one.fig9_least_stable_real.values,
                "omega_xi0",
                ds.lag_frequency.values,
                one.fig9_boundary_stiffness.values,
                one.fig9_boundary_lag_frequency.values,
            )
        )
    return out


def plot(ds: xr.Dataset):
    """One panel per map: shaded where unstable and the boundary drawn through the grid and the
    refined boundary points together (a triangulation in which the refined points are zeros),
    so that the shading's edge passes through the refined points."""
    import matplotlib.pyplot as plt
    from matplotlib.tri import Triangulation

    panels = _panels(ds)
    columns = min(4, len(panels))
    rows = -(-len(panels) // columns)
    fig, axes = plt.subplots(
        rows, columns, figsize=(3.2 * columns, 3.0 * rows), squeeze=False, constrained_layout=True
    )
    for ax in axes.flat[len(panels) :]:
        ax.set_visible(False)
    w = ds.interblade_stiffness.values
    for ax, (title, grid, y_label, y, bx, by) in zip(axes.flat, panels, strict=False):
        keep = np.isfinite(bx)
        gx, gy = np.meshgrid(w, y, indexing="ij")
        px = np.concatenate([gx.ravel(), bx[keep]])
        py = np.concatenate([gy.ravel(), by[keep]])
        pz = np.concatenate([grid.ravel(), np.zeros(keep.sum())])
        if (pz > 0).any():
            tri = Triangulation(px, py)
            ax.tricontourf(tri, pz, levels=[0.0, pz.max()], colors=["tab:red"], alpha=0.25)
            ax.tricontour(tri, pz, levels=[0.0], colors=["tab:red"], linewidths=0.8)
        ax.plot(bx[keep], by[keep], "k.", ms=3)
        ax.set_xlabel("omega_h (per rev)", fontsize="small")
        ax.set_ylabel(y_label, fontsize="small")
        ax.set_title(title, fontsize="x-small")
    fig.suptitle(
        "Figs. 8-9: stability boundaries, ground contact (shaded: unstable; dots: "
        "boundary refined by root finding)",
        fontsize="small",
    )
    return fig


def claims(ds: xr.Dataset) -> list[Claim]:
    maps = {title: grid for title, grid, *_ in _panels(ds)}
    unstable = {title: float((grid > 0).mean()) for title, grid in maps.items()}
    last = {title: _last_unstable(ds.interblade_stiffness.values, g) for title, g in maps.items()}
    nine = ds.fig9_least_stable_real
    g = (ds.fig9_pitch_frequency == 0.45) & (ds.fig9_roll_frequency == 0.75)
    by_blades = {
        int(nb): nine.values[k] > 0 for k, nb in enumerate(ds.fig9_n_blades.values) if g[k]
    }
    reference = by_blades.get(3)
    disagree = {nb: float((m != reference).mean()) for nb, m in by_blades.items() if nb != 3}
    differ = bool(disagree) and min(disagree.values()) > 0.0
    removed = all(x < 2.0 for x in last.values())
    coincidences = [
        (str(panel), int(ds.fig9_n_blades.values[k]), str(body), float(real))
        for k, panel in enumerate(ds.fig9_panel.values)
        for body, real in zip(ds.body.values, ds.fig9_coincidence_real.values[k], strict=True)
    ]
    coupled = all(real > 0.0 for *_, real in coincidences)
    return [
        Claim(
            "Beyond a certain value of omega_h (which depends on omega_r) the lag regressive "
            "mode is completely stable for all omega_h",
            "Figs. 8-9",
            "unstable fraction of each (omega_h, frequency) map; largest omega_h still unstable",
            ", ".join(
                f"{title.split(':')[0]} ({title.split(': ')[1].split(',')[0]}): "
                f"{unstable[title]:.0%} (up to omega_h {last[title]:.2f})"
                for title in maps
            ),
            "reproduced" if removed else "partly",
            "" if removed else "some map stays unstable up to omega_h = 2",
            source="fig8_least_stable_real and fig9_least_stable_real: fraction > 0 per panel; "
            "the largest interblade_stiffness with a value > 0",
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
            source="fig9_coincidence_real, every fig9_panel and body",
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
            source="fig9_least_stable_real of the fig9_panel with fig9_pitch_frequency 0.45 and "
            "fig9_roll_frequency 0.75: sign agreement with Nb 3's",
        ),
    ]


def _last_unstable(stiffness: np.ndarray, grid: np.ndarray) -> float:
    rows = np.flatnonzero((grid > 0).any(axis=1))
    return float(stiffness[rows[-1]]) if rows.size else 0.0
