"""Hammond (1974): ground resonance with one lag damper inoperative, by Floquet analysis.

The four-bladed articulated rotor of C. E. Hammond, "An application of Floquet theory to
prediction of mechanical instability", JAHS 19(4), 1974 (:func:`analytic.presets.hammond1974`),
on its translating hub, in vacuo, swept over rotor speed. With all four lag dampers the
rotor is stable at every speed; with the damper of blade 1 inoperative the multiblade equations
are periodic, MBC no longer applies, and the Floquet analysis shows an instability band
where the lag regressive mode crosses the lateral (y) hub mode.

The data are computed on import (:data:`DATA`, about 3 s); :func:`plot` draws the damping
(real part of the tracked exponent, 1/s since the preset's nominal speed is 1 rad/s) of the
lag and hub modes against rotor speed, one panel per rotor. Each curve is one tracked branch
(:mod:`analytic.tracking`) named by its label at the lowest speed: with these large dampers
the lag regressive and hub modes veer rather than cross, so the branch that starts as lag
regressive ends near the hub x frequency. Regenerate the figure of the docs with
``python3 -m comparisons.figures.hammond1974 docs/figures/hammond1974.png``.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np

from analytic.params import RotorBodyParameters
from analytic.presets import hammond1974
from analytic.stability import in_vacuo_modes
from analytic.tracking import TrackedModes, track

SPEEDS = np.linspace(5.0, 40.0, 57)
"""Rotor speeds, rad/s (our choice of range: it holds both hub-mode crossings)."""

COUPLED = (
    "lag collective",
    "lag regressive",
    "lag progressive",
    "lag differential",
    "hub x",
    "hub y",
)
"""The branches drawn: every mode that couples with the hub (and, anisotropic, each other)."""


@dataclass(frozen=True)
class HammondSweep:
    """Tracked modes of the healthy and the one-damper-inoperative rotor along SPEEDS."""

    speeds: np.ndarray
    healthy: TrackedModes
    inoperative: TrackedModes
    parameters: dict[str, RotorBodyParameters]

    def least_stable(self, case: str) -> np.ndarray:
        """Largest real part over the lag and hub branches (flap is uncoupled and undamped)."""
        tracked = self.healthy if case == "healthy" else self.inoperative
        return np.max([tracked.real(label) for label in COUPLED], axis=0)

    def unstable_speeds(self) -> np.ndarray:
        """Speeds where the inoperative-damper rotor has an unstable lag or hub mode."""
        return self.speeds[self.least_stable("inoperative") > 0.0]


def _sweep(base: RotorBodyParameters, speeds: np.ndarray) -> TrackedModes:
    sets = [in_vacuo_modes(base.replace(rotor_speed=float(w)), "hub") for w in speeds]
    return track(sets, speeds, "rotor_speed")


def compute(speeds: np.ndarray = SPEEDS) -> HammondSweep:
    """Both sweeps (Floquet for the anisotropic rotor, MBC for the healthy one)."""
    healthy = hammond1974()
    inoperative = healthy.with_overrides(["blade[1].lag_damper=0"])
    return HammondSweep(
        speeds,
        _sweep(healthy, speeds),
        _sweep(inoperative, speeds),
        {"healthy": healthy, "inoperative": inoperative},
    )


DATA = compute()


def plot(data: HammondSweep = DATA, path: str | None = None):
    """Lag-regressive damping vs rotor speed, healthy and one damper inoperative."""
    import matplotlib

    if path is not None:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True, constrained_layout=True)
    panels = (
        (data.healthy, "all four lag dampers (MBC)"),
        (data.inoperative, "blade 1 lag damper inoperative (Floquet)"),
    )
    for ax, (tracked, title) in zip(axes, panels, strict=True):
        for label in COUPLED:
            ax.plot(data.speeds, tracked.real(label), label=label)
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_ylabel("Re s, 1/s (> 0 unstable)")
        ax.set_title(title, fontsize="medium")
    unstable = data.unstable_speeds()
    if unstable.size:
        axes[1].axvspan(unstable.min(), unstable.max(), color="tab:red", alpha=0.12)
    axes[0].legend(fontsize="small", ncol=2)
    axes[1].set_xlabel("rotor speed, rad/s")
    fig.suptitle("Hammond (1974) rotor on its translating hub, in vacuo")
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig


if __name__ == "__main__":  # pragma: no cover
    plot(path=sys.argv[1] if len(sys.argv) > 1 else "hammond1974.png")
