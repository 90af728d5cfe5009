"""The baseline's ground resonance in both models: lag regressive damping vs omega_h.

The paper's baseline (Table 1) in ground contact, swept over the interblade stiffness omega_h
from 0 to 2, in vacuo and with thrust (hover trim at C_T = 0.008, the paper's "Ground
Resonance" case): the real part of the lag regressive exponent from the analytic model (MBC
of the SymPy-derived equations, exact ordering with thrust, the momentum inflow held in the
perturbation) and from the Exudyn multibody model (MBC of Exudyn's linearisation of its
kinematic tree, with the same sectional aerodynamics, collective and inflow), each mode
labelled by each model's own eigenvectors. Ground resonance (lag regressive coalescing with
body pitch) is the band of positive real part at low omega_h; both models put its upper edge
at the same omega_h (:func:`threshold`).

The data are computed on first access (:data:`DATA`, about 14 s); :func:`plot` draws both models'
curves and bands, in vacuo and with thrust. Regenerate the docs figure with
``python3 -m comparisons.figures.ground_resonance_models docs/figures/ground_resonance_models.png``.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np

from analytic.params import RotorBodyParameters
from analytic.stability import in_vacuo_modes
from comparisons.compare import analytic_hover_modes, multibody_hover_modes, multibody_mode_set

BASELINE = RotorBodyParameters(lock_number=0.0)
STIFFNESSES = np.union1d(np.linspace(0.0, 2.0, 41), np.linspace(0.0, 0.25, 26))
LABEL = "lag regressive"


THRUST = RotorBodyParameters()  # Table 1 with aerodynamics: gamma 7, C_T / sigma = 0.1


def analytic_real(omega_h: float, base: RotorBodyParameters = BASELINE) -> float:
    """Re s of the lag regressive mode, analytic model, per rev."""
    p = base.replace(interblade_stiffness=omega_h)
    if p.lock_number > 0:
        return analytic_hover_modes(p)[LABEL].real
    return in_vacuo_modes(p, "ground")[LABEL].real


def multibody_real(omega_h: float, base: RotorBodyParameters = BASELINE) -> float:
    """Re s of the lag regressive mode, Exudyn model, per rev."""
    p = base.replace(interblade_stiffness=omega_h)
    if p.lock_number > 0:
        return multibody_hover_modes(p)[LABEL].real
    return multibody_mode_set(p, "ground")[LABEL].real


NEUTRAL = 1e-6
"""Re s below which a mode counts as neutral: above the multibody model's Jacobian noise
(~1e-8 per rev); near the threshold Re s grows like sqrt(omega_h,c - omega_h), so the cut moves
the threshold by ~(NEUTRAL / 0.05)^2 = 4e-10."""


def threshold(real, low: float = 0.0, high: float = 0.38, tol: float = 1e-6) -> float:
    """The omega_h above which ``real(omega_h) <= NEUTRAL`` (bisection; unstable at ``low``)."""
    if real(low) <= NEUTRAL or real(high) > NEUTRAL:
        raise ValueError(f"no stability threshold between omega_h = {low} and {high}")
    while high - low > tol:
        mid = 0.5 * (low + high)
        low, high = (mid, high) if real(mid) > NEUTRAL else (low, mid)
    return high


@dataclass(frozen=True)
class GroundResonanceModels:
    """Both models' lag regressive real part along ``stiffness`` and their thresholds."""

    stiffness: np.ndarray
    analytic: np.ndarray
    multibody: np.ndarray
    analytic_threshold: float
    multibody_threshold: float
    parameters: RotorBodyParameters


def compute(
    stiffness: np.ndarray = STIFFNESSES, base: RotorBodyParameters = BASELINE
) -> GroundResonanceModels:
    def a(w):
        return analytic_real(w, base)

    def m(w):
        return multibody_real(w, base)

    return GroundResonanceModels(
        stiffness,
        np.array([a(float(w)) for w in stiffness]),
        np.array([m(float(w)) for w in stiffness]),
        threshold(a),
        threshold(m),
        base,
    )


def __getattr__(name: str):
    """``DATA``, both sweeps (in vacuo, with thrust), computed on first access and kept (so the
    report can import :func:`compute` without running the full sweeps)."""
    if name == "DATA":
        globals()["DATA"] = {"in vacuo": compute(), "with thrust": compute(base=THRUST)}
        return globals()["DATA"]
    raise AttributeError(name)


def plot(data: dict | None = None, path: str | None = None):
    """Lag regressive damping vs omega_h from both models, the unstable bands shaded; one
    panel in vacuo, one with thrust (default: :data:`DATA`)."""
    data = __getattr__("DATA") if data is None else data
    import matplotlib

    if path is not None:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, figsize=(6.4, 7.0), sharex=True, constrained_layout=True)
    for ax, (case, d) in zip(axes, data.items(), strict=True):
        ax.plot(d.stiffness, d.analytic, "-", color="tab:blue", label="analytic (SymPy, MBC)")
        ax.plot(
            d.stiffness,
            d.multibody,
            "o",
            mfc="none",
            color="tab:orange",
            label="multibody (Exudyn tree, MBC)",
        )
        ax.axvspan(
            0.0,
            d.analytic_threshold,
            color="tab:blue",
            alpha=0.10,
            label=f"unstable, analytic: omega_h < {d.analytic_threshold:.4f}",
        )
        ax.axvspan(
            0.0,
            d.multibody_threshold,
            color="tab:orange",
            alpha=0.10,
            label=f"unstable, multibody: omega_h < {d.multibody_threshold:.4f}",
        )
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_ylabel("lag regressive Re s\n(per rev, > 0 unstable)")
        title = "in vacuo" if case == "in vacuo" else "hover trim, C_T = 0.008 (cf. Fig. 6)"
        ax.set_title(
            f"Ground resonance, baseline (Table 1), both models: {title}", fontsize="medium"
        )
        ax.legend(fontsize="small")
    axes[-1].set_xlabel("interblade stiffness omega_h (per rev)")
    fig.suptitle(
        "Ground resonance of the baseline (Table 1) in both models (cf. the paper's Fig. 6)",
        fontsize="medium",
    )
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig


if __name__ == "__main__":  # pragma: no cover
    plot(path=sys.argv[1] if len(sys.argv) > 1 else "ground_resonance_models.png")
