"""The paper's Figs. 8 and 9: ground-resonance stability boundaries in ground contact.

About the hover trim (3-state inflow), the stability of the system (its least stable exponent;
the unstable one is lag regressive coupled with body pitch or roll) over omega_h and a second
parameter: Fig. 8, the body roll frequency omega_r for several pitch frequencies omega_p
(C_T = 0.008); Fig. 9, the lag frequency omega_xi0 at C_T = 0.001: 9a-c omega_p varied with
omega_r = 0.75, 9d-f omega_r varied with omega_p = 0.25 (Nb = 3), 9g Nb = 3, 4, 5 with
omega_r = 0.75, omega_p = 0.45. The paper does not list the pitch and roll frequencies of 9a-f;
the values here (:data:`PANELS9`) are chosen so that 9c is the Nb = 3 panel of 9g.
The boundary is the zero contour of the least stable real part: located between grid points
where it changes sign along the ordinate and refined by root finding (scipy's brentq) to 1e-3.
In Fig. 8 the omega_h beyond which each omega_r column is stable is refined too, by brentq
along omega_h between the column's last unstable grid point and the next. The plot shades the
unstable grid points as cells and draws the zero contour of the grid's values over them, the
refined points as dots: a chain of single cells is a tongue of instability about as narrow as
the grid's step (:func:`summary` measures it), which the contour joins where a quad's centre
value (the mean of its corners) is positive.

Data: ``fig8_least_stable_real`` (one map per ``fig8_pitch_frequency``) and
``fig9_least_stable_real`` (one per ``fig9_panel``, whose Nb, omega_p and omega_r are the
coordinates ``fig9_n_blades``, ``fig9_pitch_frequency``, ``fig9_roll_frequency``); the refined
boundary points ``fig8_boundary_*`` and ``fig9_boundary_*`` (NaN past a panel's last point);
``fig8_stable_beyond`` (per omega_p and omega_r); ``fig9_coincidence_real``; the thrust
coefficients of the two figures as attributes.

Coleman's coincidence (Coleman and Feingold, NACA Report 1351, 1958): in ground contact the
regressive lag mode, at 1 - omega_xi0 per rev in the fixed frame without interblade stiffness,
goes unstable where it meets a body frequency; the data keep the least stable real part at
omega_h = 0 and omega_xi0 = 1 - omega_p, 1 - omega_r of each Fig. 9 panel to check that.
"""

from __future__ import annotations

import json
import textwrap
from typing import Any

import numpy as np
import xarray as xr
from scipy.optimize import brentq

from rotorbody.analysis import modes
from rotorbody.model.params import RotorBodyParameters
from rotorbody.report.claims import Claim, Part, part
from rotorbody.report.figures._parallel import run_rounds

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
    "fig8_stable_beyond": (
        "omega_h beyond which the Fig. 8 map is stable at that omega_r (brentq to 1e-3; 0: "
        "stable at every omega_h, NaN: unstable at the grid's largest)",
        "per rev",
    ),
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
"""long_name and units of the dataset's names (:mod:`rotorbody.report.figures._describe`).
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
    for k in np.flatnonzero(np.sign(row[:-1]) != np.sign(row[1:])):

        def f(b, near=neighbours[k]):
            point = base.replace(interblade_stiffness=float(a), **{name: b})
            return _least_stable(point, near)

        points.append((float(a), brentq(f, float(y[k]), float(y[k + 1]), xtol=1e-3)))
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
    """The figure's dataset: the maps of the least stable real part, their refined boundary
    points, Fig. 8's omega_h beyond which each omega_r is stable, Coleman's coincidences."""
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
    maps8 = [(params.replace(pitch_frequency=wp), "roll_frequency", roll) for wp in pitches]
    maps9 = [(base, "lag_frequency", lag) for base in bases9]
    # one task per map row (each row its own continuation), the coincidences, then Fig. 8's
    # bisections: Fig. 8's second round goes out as soon as its rows are done, beside Fig. 9's
    found: dict = {}
    run_rounds(
        [_fig8_rounds(maps8, x, found), _fig9_rounds(maps9, bases9, x, found)],
        "fig8-9 map rows",
    )
    return _dataset(params, found, x, roll, lag, pitches, panels9)


def _fig8_rounds(maps8, x: np.ndarray, found: dict):
    """Fig. 8's rounds (:func:`rotorbody.report.figures._parallel.run_rounds`): the maps'
    rows, then for each panel and omega_r the omega_h beyond which the column is stable,
    refined between its last unstable grid point and the next (:func:`_stable_beyond`); 0
    where the column is stable at every omega_h, NaN where it is unstable at the grid's end."""
    rows = yield [(_row, base, name, float(a), y) for base, name, y in maps8 for a in x]
    found["fig8"] = [_boundary(rows[k * x.size : (k + 1) * x.size]) for k in range(len(maps8))]
    beyond = np.zeros((len(maps8), maps8[0][2].size))
    tasks, where = [], []
    for k, ((base, _, roll), (grid, _)) in enumerate(zip(maps8, found["fig8"], strict=True)):
        for j, r in enumerate(roll):
            unstable = np.flatnonzero(grid[:, j] > 0)
            if unstable.size and unstable[-1] == x.size - 1:
                beyond[k, j] = np.nan
            elif unstable.size:
                low, high = float(x[unstable[-1]]), float(x[unstable[-1] + 1])
                tasks.append((_stable_beyond, base, float(r), low, high))
                where.append((k, j))
    values = (yield tasks) if tasks else []
    for (k, j), value in zip(where, values, strict=True):
        beyond[k, j] = value
    found["fig8_beyond"] = beyond


def _fig9_rounds(maps9, bases9, x: np.ndarray, found: dict):
    """Fig. 9's one round: the maps' rows and Coleman's coincidences of every panel."""
    tasks: list[tuple] = [(_row, base, name, float(a), y) for base, name, y in maps9 for a in x]
    tasks += [(_coincidence, b, b.pitch_frequency) for b in bases9]
    tasks += [(_coincidence, b, b.roll_frequency) for b in bases9]
    results = yield tasks
    rows, coincidences = results[: len(maps9) * x.size], results[len(maps9) * x.size :]
    found["fig9"] = [_boundary(rows[k * x.size : (k + 1) * x.size]) for k in range(len(maps9))]
    found["coincidence"] = np.array(coincidences).reshape(2, len(bases9)).T  # (panel, body)


def _stable_beyond(base: RotorBodyParameters, roll: float, unstable_at: float, stable_at: float):
    """The omega_h in [``unstable_at``, ``stable_at``] (a Fig. 8 column's last unstable grid
    point and the next, stable one) where the least stable real part at omega_r = ``roll``
    crosses zero: brentq to 1e-3 (the claim reads spreads of 0.05), each evaluation's hover
    trim continued from the last's."""
    previous: list[Any] = [None]

    def least_stable(a: float) -> float:
        point = base.replace(interblade_stiffness=float(a), roll_frequency=roll)
        previous[0] = modes(point, "ground", start=previous[0])
        return max(m.real for m in previous[0].modes)

    return float(brentq(least_stable, unstable_at, stable_at, xtol=1e-3))


def _dataset(params, found: dict, x, roll, lag, pitches, panels9) -> xr.Dataset:
    """The figure's dataset from the rounds' results (:func:`compute`)."""
    results8, results9 = found["fig8"], found["fig9"]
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
            "fig8_stable_beyond": (
                ("fig8_pitch_frequency", "roll_frequency"),
                found["fig8_beyond"],
            ),
            "fig9_boundary_stiffness": (nine, boundary9[..., 0]),
            "fig9_boundary_lag_frequency": (nine, boundary9[..., 1]),
            "fig9_coincidence_real": (("fig9_panel", "body"), found["coincidence"]),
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
    """One panel per map: the unstable grid points as shaded cells, the zero contour of the
    least stable real part on the grid's values over them (a quad whose centre value, the mean
    of its corners, is positive joins two diagonal unstable points), the boundary points
    refined by root finding along the ordinate as dots and, in Fig. 8, the omega_h beyond which
    each omega_r column is stable (bisection) as crosses. A chain of single unstable cells is
    an instability tongue about as narrow as the grid's step, sampled where a grid point falls
    in it (the figure's note; :func:`summary`)."""
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap

    panels = _panels(ds)
    columns = min(4, len(panels))
    rows = -(-len(panels) // columns)
    fig, axes = plt.subplots(
        rows,
        columns,
        figsize=(3.2 * columns, 3.0 * rows + 0.4),
        squeeze=False,
        constrained_layout=True,
    )
    for ax in axes.flat[len(panels) :]:
        ax.set_visible(False)
    w = ds.interblade_stiffness.values
    cells = ListedColormap(["tab:red"])
    for ax, (title, grid, y_label, y, bx, by) in zip(axes.flat, panels, strict=False):
        unstable = np.ma.masked_where(grid.T <= 0, np.ones_like(grid.T))
        ax.pcolormesh(w, y, unstable, shading="nearest", cmap=cells, alpha=0.25, linewidth=0)
        if (grid > 0).any() and (grid < 0).any():
            ax.contour(w, y, grid.T, levels=[0.0], colors=["tab:red"], linewidths=0.8)
        keep = np.isfinite(bx)
        ax.plot(bx[keep], by[keep], "k.", ms=3)
        ax.set_xlabel("omega_h (per rev)", fontsize="small")
        ax.set_ylabel(y_label, fontsize="small")
        ax.set_title(title, fontsize="x-small")
    for ax, wp in zip(axes.flat, ds.fig8_pitch_frequency.values, strict=False):
        beyond = ds.fig8_stable_beyond.sel(fig8_pitch_frequency=wp).values
        ax.plot(beyond, ds.roll_frequency.values, "kx", ms=4)
    note = (
        "Figs. 8-9: stability boundaries, ground contact (cells: unstable grid points; line: "
        "Re s = 0 on the grid's values; dots: boundary refined by root finding; x: omega_h "
        "beyond which the omega_r column is stable, by bisection). A chain of single cells is "
        "an instability tongue about as narrow as the grid step, sampled only where a grid "
        "point falls inside it."
    )
    fig.suptitle(textwrap.fill(note, 46 * columns), fontsize="small")
    return fig


# Thresholds of the claims (each with where it comes from).
DEPENDENCE_TOLERANCE = 0.05
"""per rev: a spread over omega_r of the omega_h beyond which Fig. 8's map is stable counts as
a dependence above this: 2.5 % of the figure's omega_h axis (0 to 2), a shift a reader sees on
the paper's figure, and 50 times the bisection's tolerance (1e-3)."""
SIGNIFICANT_SHARE = 0.5
"""Fig. 9g: the regions of instability differ significantly when the grid points that change
stability from Nb = 3's are at least half as many as Nb = 3's unstable points: the change is
then of the size of the region itself, not a shift of its edges (a boundary moved by one grid
step flips the points along that edge only)."""


def claims(ds: xr.Dataset) -> list[Claim]:
    """The figure's rows of the claims table, each graded from its parts."""
    return [
        _stable_beyond_claim(ds),
        _dependence_claim(ds),
        _coincidence_claim(ds),
        _blades_claim(ds),
    ]


def _stable_beyond_claim(ds: xr.Dataset) -> Claim:
    """Figs. 8-9: every map is stable beyond some omega_h, and in Fig. 8 that omega_h depends
    on omega_r."""
    maps = {title: grid for title, grid, *_ in _panels(ds)}
    unstable = {title: float((grid > 0).mean()) for title, grid in maps.items()}
    last = {title: _last_unstable(ds.interblade_stiffness.values, g) for title, g in maps.items()}
    top = float(ds.interblade_stiffness.values.max())

    def stable_part(figure: str) -> Part:
        titles = [t for t in maps if t.startswith(figure)]
        lasts = ", ".join(f"{last[t]:.2f}" for t in titles)
        return part(
            f"{figure}: every map is stable for all omega_h beyond a certain value",
            max(last[t] for t in titles) < top,
            f"largest unstable grid omega_h per panel {lasts} < {top:g} (the grid's largest; "
            "every row above it stable)",
        )

    spreads = _spreads(ds)
    depends = part(
        "Fig. 8: that value depends on omega_r",
        all(hi - lo > DEPENDENCE_TOLERANCE for lo, hi in spreads.values()),
        "spread over omega_r of the omega_h beyond which the column is stable "
        + ", ".join(f"omega_p {wp:g}: {hi - lo:.3f}" for wp, (lo, hi) in spreads.items())
        + f" > {DEPENDENCE_TOLERANCE:g} per rev (the Fig. 8 row)",
    )
    return Claim.graded(
        "Beyond a certain value of omega_h (which depends on omega_r) the lag regressive "
        "mode is completely stable for all omega_h",
        "Figs. 8-9",
        "unstable fraction of each (omega_h, frequency) map; largest omega_h still unstable",
        ", ".join(
            f"{title.split(':')[0]} ({title.split(': ')[1].split(',')[0]}): "
            f"{unstable[title]:.0%} (up to omega_h {last[title]:.2f})"
            for title in maps
        ),
        [stable_part("Fig. 8"), stable_part("Fig. 9"), depends],
        source="fig8_least_stable_real and fig9_least_stable_real: fraction > 0 per panel; "
        "the largest interblade_stiffness with a value > 0; fig8_stable_beyond over "
        "roll_frequency",
    )


def _spreads(ds: xr.Dataset) -> dict[float, tuple[float, float]]:
    """Per Fig. 8 panel (omega_p) the least and largest omega_h beyond which an omega_r
    column is stable (a column unstable at the grid's end counts as the grid's largest)."""
    top = float(ds.interblade_stiffness.values.max())
    beyond = np.nan_to_num(ds.fig8_stable_beyond.values, nan=top)
    return {
        float(wp): (float(row.min()), float(row.max()))
        for wp, row in zip(ds.fig8_pitch_frequency.values, beyond, strict=True)
    }


def _dependence_claim(ds: xr.Dataset) -> Claim:
    """Fig. 8: the omega_h beyond which the map is stable depends on omega_r."""
    roll = ds.roll_frequency.values
    parts, values, flat = [], [], []
    for wp in ds.fig8_pitch_frequency.values:
        beyond = ds.fig8_stable_beyond.sel(fig8_pitch_frequency=wp).values
        top = float(ds.interblade_stiffness.values.max())
        filled = np.nan_to_num(beyond, nan=top)
        lo, hi = int(np.argmin(filled)), int(np.argmax(filled))
        values.append(
            f"omega_p {wp:g}: "
            + ", ".join(f"{b:.3f}" for b in beyond)
            + f" at omega_r {', '.join(f'{r:g}' for r in roll)}"
        )
        parts.append(
            part(
                f"omega_p = {wp:g}: the omega_h beyond which it is stable depends on omega_r",
                filled[hi] - filled[lo] > DEPENDENCE_TOLERANCE,
                f"from {filled[lo]:.3f} (omega_r {roll[lo]:g}) to {filled[hi]:.3f} (omega_r "
                f"{roll[hi]:g}): spread {filled[hi] - filled[lo]:.3f} > "
                f"{DEPENDENCE_TOLERANCE:g} per rev",
            )
        )
        if not parts[-1].holds:
            flat.append(
                f"at omega_p {wp:g} every omega_r column turns stable between omega_h "
                f"{filled[lo]:.3f} and {filled[hi]:.3f} (bisection)"
            )
    return Claim.graded(
        "The omega_h beyond which the lag regressive mode is stable depends on omega_r",
        "Fig. 8",
        "per omega_r, the omega_h beyond which the map is stable (bisection between the last "
        "unstable grid point and the next, to 1e-3)",
        "; ".join(values),
        parts,
        "; ".join(flat),
        source="fig8_stable_beyond per fig8_pitch_frequency over roll_frequency (from "
        "fig8_least_stable_real's last unstable interblade_stiffness per column)",
    )


def _coincidence_claim(ds: xr.Dataset) -> Claim:
    """Fig. 9a-f: Coleman's coincidences of the regressive lag with body pitch and roll."""
    coincidences = [
        (str(panel), int(ds.fig9_n_blades.values[k]), str(body), float(real))
        for k, panel in enumerate(ds.fig9_panel.values)
        for body, real in zip(ds.body.values, ds.fig9_coincidence_real.values[k], strict=True)
    ]
    parts = []
    for body in ds.body.values:
        reals = [real for _, _, b, real in coincidences if b == body]
        parts.append(
            part(
                f"the coincidence with body {body} is unstable (every panel)",
                min(reals) > 0.0,
                f"least Re s at omega_xi0 = 1 - omega_{body[0]}, omega_h = 0: "
                f"{min(reals):+.4f} > 0 per rev",
            )
        )
    return Claim.graded(
        "The regions of instability arise from the coupling between the lag regressive "
        "and the body pitch or roll modes",
        "Fig. 9a-f",
        "least stable Re s at omega_h = 0 where the regressive lag frequency 1 - omega_xi0 "
        "meets omega_p or omega_r (Coleman's coincidence)",
        ", ".join(
            f"{label if 'Nb' in label else f'{label} Nb {nb}'} {body}: {real:+.4f}"
            for label, nb, body, real in coincidences
        ),
        parts,
        source="fig9_coincidence_real, every fig9_panel and body",
    )


def _blade_changes(ds: xr.Dataset) -> dict[int, tuple[int, float]]:
    """Per Nb (4, 5) computed beside Nb = 3 in Fig. 9g: the grid points that change stability
    from Nb = 3's map, and their number per Nb = 3's unstable points."""
    by_blades = _fig9g_maps(ds)
    reference = by_blades.get(3)
    if reference is None:
        return {}
    return {
        nb: (changed := int((m != reference).sum()), changed / max(int(reference.sum()), 1))
        for nb, m in by_blades.items()
        if nb != 3
    }


def _blades_claim(ds: xr.Dataset) -> Claim:
    """Fig. 9g: the Nb = 4 and 5 regions of instability against Nb = 3's."""
    by_blades = _fig9g_maps(ds)
    changes = _blade_changes(ds)
    parts, values = [], []
    for nb in (4, 5):
        statement = f"Nb = {nb}'s region differs significantly from Nb = 3's"
        if nb not in changes:
            parts.append(part(statement, None, f"Nb = 3 and {nb} not both computed in this run"))
            continue
        changed, share = changes[nb]
        values.append(
            f"Nb {nb}: {changed} points ({changed / by_blades[3].size:.0%} of the map, "
            f"{share:.0%} of Nb 3's {int(by_blades[3].sum())} unstable)"
        )
        parts.append(
            part(
                statement,
                share >= SIGNIFICANT_SHARE,
                f"{changed} points change stability, {share:.0%} of Nb 3's unstable points; "
                f">= {SIGNIFICANT_SHARE:.0%} is significant",
            )
        )
    explanation = ""
    if changes and not all(p.holds for p in parts):
        reference = by_blades[3]
        shared = np.logical_and.reduce(list(by_blades.values()))
        moved = {nb: (m != reference) for nb, m in by_blades.items() if nb != 3}
        edge = _edge(reference)
        explanation = (
            f"{int(shared.sum())} of Nb 3's {int(reference.sum())} unstable points are unstable "
            "for every Nb computed, and every point that changes stability ("
            + ", ".join(f"{int(m.sum())} for Nb {nb}" for nb, m in moved.items())
            + ") "
            + ("borders" if all((m <= edge).all() for m in moved.values()) else "mostly borders")
            + " a point of the other stability in Nb 3's map: the regions' edges move by a grid "
            "step, the regions stay"
        )
    return Claim.graded(
        "For Nb = 3, 4, 5 (omega_r = 0.75, omega_p = 0.45) the regions of instability "
        "differ because of the interblade spacing",
        "Fig. 9g",
        "grid points of the omega_xi0-omega_h map where Nb = 4 or 5 and Nb = 3 disagree on "
        "stability, per Nb 3's unstable points",
        "; ".join(values) or "(quick: Nb 3 only)",
        parts,
        explanation,
        source="fig9_least_stable_real of the fig9_panel with fig9_pitch_frequency 0.45 and "
        "fig9_roll_frequency 0.75: sign agreement with Nb 3's",
    )


def _fig9g_maps(ds: xr.Dataset) -> dict[int, np.ndarray]:
    """The unstable points (omega_h, omega_xi0) of the Fig. 9g panels (omega_p 0.45, omega_r
    0.75), per Nb."""
    nine = ds.fig9_least_stable_real
    g = (ds.fig9_pitch_frequency == 0.45) & (ds.fig9_roll_frequency == 0.75)
    return {int(nb): nine.values[k] > 0 for k, nb in enumerate(ds.fig9_n_blades.values) if g[k]}


def _edge(unstable: np.ndarray) -> np.ndarray:
    """The grid points with a neighbour (of the eight around it) of the other stability."""
    padded = np.pad(unstable, 1, mode="edge")
    edge = np.zeros_like(unstable)
    rows, columns = unstable.shape
    for di in (0, 1, 2):
        for dj in (0, 1, 2):
            edge |= padded[di : di + rows, dj : dj + columns] != unstable
    return edge


def _last_unstable(stiffness: np.ndarray, grid: np.ndarray) -> float:
    """The largest omega_h of a map (omega_h, y) with an unstable point (0 if none)."""
    rows = np.flatnonzero((grid > 0).any(axis=1))
    return float(stiffness[rows[-1]]) if rows.size else 0.0


def summary(ds: xr.Dataset) -> str:
    """Two to four sentences for the report's section, computed from ``ds``: what the maps
    show, what agrees with the paper, what differs and why."""
    rows = {c.figure: c for c in claims(ds)}
    pitches = ", ".join(f"{wp:g}" for wp in ds.fig8_pitch_frequency.values)
    text = [
        "The least stable exponent in ground contact about the hover trim is mapped over omega_h "
        f"and omega_r for omega_p {pitches} (Fig. 8, C_T {ds.attrs['fig8_thrust_coefficient']:g}) "
        f"and over omega_h and omega_xi0 for the panels {', '.join(map(str, ds.fig9_panel.values))}"
        f" (Fig. 9, C_T {ds.attrs['fig9_thrust_coefficient']:g})."
    ]
    agree, differ = _summary_findings(ds, rows)
    if agree:
        listed = ", ".join(agree[:-1]) + " and " + agree[-1] if len(agree) > 1 else agree[0]
        text.append(f"As in the paper {listed}.")
    if differ:
        text.append(" ".join(differ))
    isolated = _isolated_cells(ds)
    chains = sorted(p for p in {p for p, _ in isolated} if sum(q == p for q, _ in isolated) >= 3)
    if chains:
        widths = [w for p, w in isolated if p in chains]
        step = float(np.diff(ds.lag_frequency.values).min())
        text.append(
            f"The chains of single unstable cells in Figs. {', '.join(chains)} are instability "
            f"tongues about as narrow as the grid's omega_xi0 step ({step:.3f}): on either side "
            f"of a single cell the refined boundary points lie {np.median(widths):.3f} apart "
            f"(median; {min(widths):.3f} to {max(widths):.3f}), and the drawn zero contour joins "
            "two diagonal cells where the mean of the four values around them is positive."
        )
    return " ".join(text)


def _summary_findings(ds: xr.Dataset, rows: dict[str, Claim]) -> tuple[list[str], list[str]]:
    """The summary's phrases of agreement and of difference, from the claims (keyed by
    figure) and ``ds``."""
    agree, differ = [], []
    maps = [grid for _, grid, *_ in _panels(ds)]
    last = max(_last_unstable(ds.interblade_stiffness.values, g) for g in maps)
    if all(p.holds for p in rows["Figs. 8-9"].parts[:2]):
        agree.append(f"every map is stable beyond an omega_h (at most {last:.2f} per nominal rev)")
    else:
        differ.append(f"Not every map is stable up to the grid's largest omega_h ({last:.2f}).")
    spreads = ", ".join(
        f"{lo:.2f} to {hi:.2f} at omega_p {wp:g}" for wp, (lo, hi) in _spreads(ds).items()
    )
    if rows["Fig. 8"].verdict == "reproduced":
        agree.append(f"that omega_h depends on omega_r in Fig. 8 (from {spreads} per nominal rev)")
    else:
        differ.append(f"In Fig. 8 that omega_h hardly depends on omega_r ({spreads}).")
    reals = ds.fig9_coincidence_real.values
    span = f"Re s {reals.min():+.4f} to {reals.max():+.4f} per nominal rev"
    if rows["Fig. 9a-f"].verdict == "reproduced":
        agree.append(
            f"each coincidence of the regressive lag with a body frequency is unstable ({span})"
        )
    else:
        differ.append(
            f"Some coincidence of the regressive lag with a body frequency is stable ({span})."
        )
    blades, changes = rows["Fig. 9g"], _blade_changes(ds)
    most = max((share for _, share in changes.values()), default=0.0)
    if blades.verdict == "not reproduced":
        differ.append(
            "Unlike the paper's significant differences, the Fig. 9g maps for Nb = 3, 4 and 5 "
            f"share most of their unstable region: at most {most:.0%} of Nb = 3's unstable grid "
            "points change stability, at the region's edges, short of the half this report "
            "takes as significant."
        )
    elif blades.verdict != "not checked":
        agree.append(f"the Fig. 9g maps differ (up to {most:.0%} of Nb = 3's unstable points)")
    return agree, differ


def _isolated_cells(ds: xr.Dataset) -> list[tuple[str, float]]:
    """(panel, width) of every Fig. 9 grid point unstable alone between two stable ones along
    omega_xi0: the width in omega_xi0 of the tongue it samples, the distance of the refined
    boundary points on either side of it."""
    found = []
    lag = ds.lag_frequency.values
    for panel in ds.fig9_panel.values:
        one = ds.sel(fig9_panel=panel)
        grid = one.fig9_least_stable_real.values > 0
        bx, by = one.fig9_boundary_stiffness.values, one.fig9_boundary_lag_frequency.values
        for i, a in enumerate(ds.interblade_stiffness.values):
            crossings = np.sort(by[np.isclose(bx, a)])
            for j in range(1, lag.size - 1):
                if grid[i, j] and not grid[i, j - 1] and not grid[i, j + 1]:
                    below, above = crossings[crossings < lag[j]], crossings[crossings > lag[j]]
                    if below.size and above.size:
                        found.append((str(panel).split()[0], float(above[0] - below[-1])))
    return found
