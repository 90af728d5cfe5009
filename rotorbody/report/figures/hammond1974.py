"""Hammond (1974): ground resonance with one lag damper inoperative, by Floquet analysis.

The four-bladed articulated rotor of C. E. Hammond, "An application of Floquet theory to
prediction of mechanical instability", JAHS 19(4), 1974
(:func:`rotorbody.model.presets.hammond1974`), on its translating hub, in vacuo, swept over rotor
speed. With all four lag dampers the rotor is stable at every speed; with the damper of blade 1
inoperative the multiblade equations are periodic, MBC no longer applies, and the Floquet analysis
shows an instability band where the lag regressive mode crosses the lateral (y) hub mode.

:func:`plot` draws the damping (real part of the tracked exponent, 1/s since the preset's
nominal speed is 1 rad/s) of the lag and hub modes against rotor speed, one panel per rotor.
Each curve is one tracked branch (:mod:`rotorbody.stability.tracking`) named by its label at the
lowest speed: with these large dampers the lag regressive and hub modes veer rather than cross, so
the branch that starts as lag regressive ends near the hub x frequency.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from rotorbody.analysis import in_vacuo_modes
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.presets import hammond1974
from rotorbody.report.claims import Claim, part
from rotorbody.report.figures._style import colours, outside_legend
from rotorbody.stability.labels import plain
from rotorbody.stability.stability_map import stability_boundaries
from rotorbody.stability.tracking import track

RIGID_ONLY = True  # a published case of the rigid articulated blade
NAME = "hammond1974"
SWEPT = ("rotor_speed",)
"""The dimensions along which the curves are tracked sweeps (tests/test_report.py)."""
TITLE = "Hammond (1974): one lag damper inoperative, Floquet analysis on the translating hub"
SPEED_RANGE = (5.0, 40.0)  # rad/s (our choice of range: it holds both hub-mode crossings)
COUPLED = (
    "lag collective",
    "lag regressive",
    "lag progressive",
    "lag differential",
    "hub x",
    "hub y",
)
"""The branches drawn: every mode that couples with the hub (and, anisotropic, each other)."""
CASES = ("healthy", "inoperative")
DESCRIPTIONS = {
    "real_part": ("Re s of the tracked lag and hub branches (> 0 unstable)", "1/s"),
    "rotor_speed": ("rotor speed (nominal 1 rad/s in the preset)", "rad/s"),
    "case": ("rotor: all dampers, or blade 1's lag damper inoperative", "none"),
}
"""long_name and units of the dataset's names (:mod:`rotorbody.report.figures._describe`)."""


def _tracked_real(base: RotorBodyParameters, speeds: np.ndarray) -> dict[str, np.ndarray]:
    """Re s along the speeds (1/s) of every tracked branch that starts as one of COUPLED or
    its twin (``lag regressive (2)``: with one damper off, the Floquet analysis finds two
    exponents dominated by the lag regressive content, the lightly damped one blade 1's)."""
    sets = [in_vacuo_modes(base.replace(rotor_speed=float(w)), "hub") for w in speeds]
    tracked = track(sets, speeds, "rotor_speed")
    return {label: tracked.real(label) for label in tracked.labels if plain(label) in COUPLED}


def compute(params: RotorBodyParameters, quick: bool = False) -> xr.Dataset:
    """Both sweeps (Floquet for the anisotropic rotor, MBC for the healthy one). ``params``
    is not used: the rotor is Hammond's (the preset), not the paper's Table 1."""
    speeds = np.linspace(*SPEED_RANGE, 15 if quick else 57)
    healthy = hammond1974()
    inoperative = healthy.with_overrides(["blade[1].lag_damper=0"])
    branches = [_tracked_real(p, speeds) for p in (healthy, inoperative)]
    names = list(COUPLED) + sorted({n for b in branches for n in b} - set(COUPLED))
    nan = np.full(speeds.size, np.nan)  # a twin one of the rotors does not have
    real = np.array([[b.get(n, nan) for n in names] for b in branches]).transpose(0, 2, 1)
    return xr.Dataset(
        {"real_part": (("case", "rotor_speed", "mode"), real)},
        coords={"case": list(CASES), "rotor_speed": speeds, "mode": names},
        attrs={
            "parameters": json.dumps(healthy.as_dict()),
            "condition": "hub",
            "units": "rotor speed rad/s; real part of the exponent 1/s (nominal speed 1 rad/s)",
        },
    )


def coupled_margin(params: RotorBodyParameters, rotor_speed: float) -> float:
    """The largest real part (1/s) of the lag and hub modes at one rotor speed (rad/s): the
    flap modes, uncoupled and undamped in vacuo, sit at 0 and are left out."""
    modes = in_vacuo_modes(params.replace(rotor_speed=float(rotor_speed)), "hub")
    return max(m.real for m in modes.modes if m.label.startswith(("lag", "hub")))


def instability_band(grid: np.ndarray | None = None) -> np.ndarray:
    """The edges (rad/s) of the one-damper-inoperative instability, bracketed on ``grid``
    (default 5 to 40 rad/s by 2.5) and found by root finding
    (:func:`rotorbody.stability.stability_map.stability_boundaries`, to 1e-6 rad/s)."""
    inoperative = hammond1974().with_overrides(["blade[1].lag_damper=0"])
    grid = np.arange(5.0, 40.01, 2.5) if grid is None else grid
    return stability_boundaries(lambda w: coupled_margin(inoperative, w), grid)


def least_stable(ds: xr.Dataset, case: str) -> np.ndarray:
    """Largest real part over the lag and hub branches at each speed (flap is uncoupled)."""
    return np.nanmax(ds.real_part.sel(case=case).values, axis=-1)


def unstable_speeds(ds: xr.Dataset) -> np.ndarray:
    """Speeds where the inoperative-damper rotor has an unstable lag or hub mode."""
    return ds.rotor_speed.values[least_stable(ds, "inoperative") > 0.0]


def plot(ds: xr.Dataset):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, figsize=(8.4, 6.6), sharex=True, constrained_layout=True)
    panels = (
        ("healthy", "all four lag dampers (MBC)"),
        ("inoperative", "blade 1 lag damper inoperative (Floquet)"),
    )
    speeds = ds.rotor_speed.values
    for ax, (case, title) in zip(axes, panels, strict=True):
        for label, colour in zip(ds.mode.values, colours(ds.mode.size, False), strict=True):
            values = ds.real_part.sel(case=case, mode=label)
            if np.isfinite(values).any():  # a twin the other rotor has
                ax.plot(speeds, values, color=colour, label=label)
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_ylabel("Re s, 1/s (> 0 unstable)")
        ax.set_xlabel("rotor speed, rad/s")
        ax.set_title(title, fontsize="medium")
    unstable = unstable_speeds(ds)
    if unstable.size:
        axes[1].axvspan(unstable.min(), unstable.max(), color="tab:red", alpha=0.12)
    outside_legend(axes[0])
    fig.suptitle("Hammond (1974) rotor on its translating hub, in vacuo")
    return fig


def _band(ds: xr.Dataset):
    """The healthy rotor's largest Re s (1/s; NaN if a speed has no drawn branch), the
    inoperative rotor's unstable speeds, and whether they lie inside the sweep."""
    healthy = least_stable(ds, "healthy")
    band = unstable_speeds(ds)
    speeds = ds.rotor_speed.values
    inside = bool(band.size and speeds[0] < band.min() and band.max() < speeds[-1])
    return float(np.max(healthy)), band, inside


def claims(ds: xr.Dataset) -> list[Claim]:
    """The Hammond (1974) row (the constant-coefficient analysis's blindness to the band is
    shown in tests/test_ground_resonance.py, not in this dataset).

    Parameters
    ----------
    ds : xarray.Dataset
        The section's dataset (:func:`compute`).

    Returns
    -------
    list of Claim
        Each row graded from its parts (:meth:`rotorbody.report.claims.Claim.graded`).
    """
    healthy, band, inside = _band(ds)
    where = f"{band.min():.1f} to {band.max():.1f} rad/s" if band.size else "none"
    stable = bool(healthy < 0.0)  # False where NaN
    speeds = ds.rotor_speed.values
    return [
        Claim.graded(
            "(Hammond 1974) The rotor with all four lag dampers is free of ground resonance; "
            "with one damper inoperative an instability band appears that the "
            "constant-coefficient (MBC) analysis cannot see",
            "Hammond (1974)",
            "largest Re s of the lag and hub modes, healthy; unstable speeds, one damper off",
            f"healthy: {healthy:.3g} 1/s; band: {where}",
            [
                part(
                    "all four lag dampers: free of ground resonance",
                    stable,
                    f"largest Re s of the lag and hub modes {healthy:.3g} 1/s < 0 at every "
                    f"speed {speeds[0]:g}-{speeds[-1]:g} rad/s: {'yes' if stable else 'no'}",
                ),
                part(
                    "one damper inoperative: an instability band appears",
                    band.size > 0,
                    f"unstable speeds (Re s > 0): {where}: {'yes' if band.size else 'no'}",
                ),
                part(
                    "a band (stable on both sides)",
                    inside,
                    f"unstable speeds {where} inside the sweep {speeds[0]:g}-{speeds[-1]:g} "
                    f"rad/s: {'yes' if inside else 'no'}",
                ),
            ],
            source=(
                "real_part[case=healthy] max over the lag and hub modes per rotor_speed; "
                "real_part[case=inoperative] > 0"
            ),
        )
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
    healthy, band, inside = _band(ds)
    speeds = ds.rotor_speed.values
    found = (
        f"an instability band from {band.min():.1f} to {band.max():.1f} rad/s on this grid, "
        "where the lag regressive mode meets the lateral hub mode, as Hammond reported"
        if inside
        else "no bounded instability band, unlike Hammond"
    )
    return " ".join(
        [
            "Hammond's four-bladed rotor with one lag damper inoperative is a published Floquet "
            "case: its multiblade equations stay periodic, so it checks this software's "
            "analysis where multiblade coordinates (MBC) cannot apply.",
            "With all four dampers the lag and hub modes are "
            + ("stable" if healthy < 0 else "not stable")
            + f" at every rotor speed from {speeds[0]:g} to {speeds[-1]:g} rad/s (largest Re s "
            f"{healthy:.3g} 1/s), and with blade 1's damper inoperative the Floquet analysis "
            f"finds {found}.",
        ]
    )
