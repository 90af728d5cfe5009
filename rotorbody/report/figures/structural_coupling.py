"""Structural flap-lag coupling R_e: the blade pitch turning the root springs, in both models.

Ormiston & Hodges (NASA TN D-6753, 1972): the root flexibility is the hub's in series with the
blade's, which turns with the pitch; R_e is the blade's share. Here the soft in-plane
hingeless rotor they studied (rigid blades on root springs, flap 1.15 and lag 0.7 per rev,
e = 0):

* in vacuo, the rotating flap and lag frequencies over the collective pitch for R_e = 0, 0.5
  and 1 (analytic ``collective_pitch``), with Exudyn's hinges turned by the pitch about the span
  (R_e = 1 as geometry: :func:`rotorbody.multibody.tree.build_tree` ``structural_pitch``) overlaid;
  for R_e = 1 the sum of nu^2 is the pitch-independent 1 + K_beta + K_xi (the springs turn, their
  trace does not);
* in hover (gamma = 5, the isolated rotor, uniform trim over the thrust), the lag mode's
  damping against the trim collective for the same R_e: the springs taken at the trim's pitch.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from rotorbody.aero.aeroelastic_system import AeroelasticSystem
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.system import RotorBodySystem
from rotorbody.report.claims import Claim, part
from rotorbody.stability.aeroelastic_modes import hover_modes
from rotorbody.trim.propulsive import hover_trim

NAME = "structural-coupling"
TITLE = "Structural flap-lag coupling R_e: the pitch turning the root springs (both models)"
DESCRIPTIONS = {
    "exudyn_frequency": ("rotating frequency, Exudyn hinges turned by the pitch", "per rev"),
    "analytic_frequency": ("rotating frequency, analytic model", "per rev"),
    "hover_collective": ("hover trim collective pitch", "rad"),
    "hover_lag_real": ("lag Re s about the hover trim", "per rev"),
    "hover_lag_imag": ("lag Im s about the hover trim", "per rev"),
    "pitch": ("collective pitch of the blades", "rad"),
    "blade_loading": ("blade loading C_T / sigma", "1"),
    "coupling": ("structural flap-lag coupling R_e", "1"),
    "kind": ("rotating mode (flap or lag)", "none"),
}
"""long_name and units of the dataset's names (:mod:`rotorbody.report.figures._describe`)."""

ROTOR = RotorBodyParameters(lock_number=0.0, flap_frequency=1.15, lag_frequency=0.7)
COUPLINGS = (0.0, 0.5, 1.0)
LOCK = 5.0


def _frequencies(lin, n_blades: int) -> np.ndarray:
    """Rotating lag and flap frequencies (per rev) of one blade of a clamped rotor."""
    values = np.linalg.eigvals(np.linalg.solve(lin.mass, lin.stiffness)).real
    return np.sqrt(np.sort(values)[::n_blades])


def compute(params: RotorBodyParameters, quick: bool = False) -> xr.Dataset:
    from rotorbody.multibody.tree import linearize

    pitch = np.linspace(0.0, 0.5, 6 if quick else 26)
    nb = ROTOR.n_blades
    analytic = np.empty((len(COUPLINGS), pitch.size, 2))
    for i, coupling in enumerate(COUPLINGS):
        p = ROTOR.replace(flap_lag_coupling=coupling)
        for j, theta in enumerate(pitch):
            lin = RotorBodySystem(p, "clamped", collective_pitch=float(theta)).linearize()
            analytic[i, j] = _frequencies(lin, nb)
    pitched = ROTOR.replace(flap_lag_coupling=1.0)
    exudyn = np.array(
        [
            _frequencies(linearize(pitched, "clamped", 0.0, structural_pitch=float(t)), nb)
            for t in pitch
        ]
    )
    loading = np.linspace(0.02, 0.16, 6 if quick else 15)
    collective = np.empty((len(COUPLINGS), loading.size))
    lag = np.empty((len(COUPLINGS), loading.size), dtype=complex)
    for i, coupling in enumerate(COUPLINGS):
        for j, ct in enumerate(loading):
            p = ROTOR.replace(lock_number=LOCK, blade_loading=float(ct), flap_lag_coupling=coupling)
            system = AeroelasticSystem(p, "clamped")
            trim = hover_trim(system)
            collective[i, j] = trim.controls.collective
            lag[i, j] = hover_modes(system, trim)["lag collective"].eigenvalue
    return xr.Dataset(
        {
            "analytic_frequency": (("coupling", "pitch", "kind"), analytic),
            "exudyn_frequency": (("pitch", "kind"), exudyn),
            "hover_collective": (("coupling", "blade_loading"), collective),
            "hover_lag_real": (("coupling", "blade_loading"), lag.real),
            "hover_lag_imag": (("coupling", "blade_loading"), lag.imag),
        },
        coords={
            "coupling": list(COUPLINGS),
            "pitch": pitch,
            "kind": ["lag", "flap"],
            "blade_loading": loading,
        },
        attrs={
            "parameters": json.dumps(ROTOR.as_dict()),
            "hover_lock_number": LOCK,
            "spring_trace": 1.0 + ROTOR.flap_root_stiffness + ROTOR.lag_root_stiffness,
            "units": "frequencies per rev; pitch and collective rad; exponents per rev",
        },
    )


def plot(ds: xr.Dataset):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2), constrained_layout=True)
    styles = {0.0: "-", 0.5: "--", 1.0: "-."}
    for ax, kind in zip(axes[:2], ("flap", "lag"), strict=True):
        for coupling in ds.coupling.values:
            ax.plot(
                np.degrees(ds.pitch),
                ds.analytic_frequency.sel(coupling=coupling, kind=kind),
                styles[float(coupling)],
                label=f"analytic, R_e = {float(coupling):g}",
            )
        ax.plot(
            np.degrees(ds.pitch),
            ds.exudyn_frequency.sel(kind=kind),
            "kx",
            ms=5,
            label="Exudyn, hinges turned by the pitch",
        )
        ax.set_xlabel("collective pitch (deg)")
        ax.set_ylabel(f"rotating {kind} frequency (per rev)")
        ax.set_title(f"in vacuo, {kind}: the pitch turns the springs", fontsize="small")
        ax.legend(fontsize="xx-small")
    ax = axes[2]
    for coupling in ds.coupling.values:
        ax.plot(
            np.degrees(ds.hover_collective.sel(coupling=coupling)),
            -ds.hover_lag_real.sel(coupling=coupling),
            styles[float(coupling)] + "o",
            ms=3,
            label=f"R_e = {float(coupling):g}",
        )
    ax.set_xlabel("trim collective theta_0 (deg)")
    ax.set_ylabel("lag mode decay rate -Re s (per rev)")
    ax.set_title(
        f"hover, gamma = {ds.attrs['hover_lock_number']:g}: springs at the trim's pitch",
        fontsize="small",
    )
    ax.legend(fontsize="x-small")
    fig.suptitle(TITLE, fontsize="medium")
    return fig


# The tolerances (measured: tests/test_structural_coupling.py and the quick report)
MODELS = 1e-6
"""Frequency difference (per rev) between the models: far above round-off and the multibody
Jacobian's noise (~1e-8 per rev), far below the pitch's effect; measured 3e-15."""
MOVES = 1e-2
"""The least frequency shift (per rev) for the pitch to count as moving the frequencies, four
orders above :data:`MODELS`; measured 0.032."""
TRACE = 1e-10
"""``|sum nu^2 - (1 + K_beta + K_xi)|`` allowed: round-off of the eigenvalues; measured 4e-16."""
STILL = 1e-12
"""Frequency shift (per rev) allowed with R_e = 0: round-off; measured 0."""


def _yes(holds) -> str:
    return "yes" if holds else "no"


def _measures(ds: xr.Dataset) -> tuple[float, float, float, float]:
    """The worst model difference and the largest pitch shift (R_e = 1), the worst trace
    deviation (R_e = 1) and the largest shift with R_e = 0, per rev."""
    one = ds.analytic_frequency.sel(coupling=1.0).values
    models = float(np.abs(one - ds.exudyn_frequency.values).max())
    moved = float(np.abs(one - one[0]).max())
    trace = float(np.abs((one**2).sum(axis=-1) - ds.attrs["spring_trace"]).max())
    zero = ds.analytic_frequency.sel(coupling=0.0).values
    still = float(np.abs(zero - zero[0]).max())
    return models, moved, trace, still


def claims(ds: xr.Dataset) -> list[Claim]:
    """The two model-check rows of the structural flap-lag coupling.

    Parameters
    ----------
    ds : xarray.Dataset
        The section's dataset (:func:`compute`).

    Returns
    -------
    list of Claim
        Each row graded from its parts (:meth:`rotorbody.report.claims.Claim.graded`).
    """
    models, moved, trace, still = _measures(ds)
    return [
        Claim.graded(
            "(structural coupling) Exudyn's hinges turned by the pitch give the analytic "
            "Ormiston-Hodges springs' frequencies (R_e = 1)",
            "model check",
            "worst frequency difference over the pitch (per rev); largest shift the pitch makes",
            f"{models:.1e}; {moved:.3f}",
            [
                part(
                    "the models give the same frequencies",
                    models < MODELS,
                    f"worst difference {models:.1e} < {MODELS:g} per rev: {_yes(models < MODELS)}",
                ),
                part(
                    "while the pitch moves them",
                    moved > MOVES,
                    f"largest shift {moved:.3f} > {MOVES:g} per rev: {_yes(moved > MOVES)}",
                ),
            ],
            source="exudyn_frequency against analytic_frequency over the collective pitch",
        ),
        Claim.graded(
            "(structural coupling) The pitch turns the springs, not their trace: with R_e = 1 "
            "the sum of nu^2 stays 1 + K_beta + K_xi; with R_e = 0 nothing moves",
            "model check",
            "worst |sum nu^2 - (1 + K_beta + K_xi)| (R_e = 1); largest shift with R_e = 0",
            f"{trace:.1e}; {still:.1e}",
            [
                part(
                    "with R_e = 1 the sum of nu^2 stays 1 + K_beta + K_xi",
                    trace < TRACE,
                    f"worst deviation {trace:.1e} < {TRACE:g}: {_yes(trace < TRACE)}",
                ),
                part(
                    "with R_e = 0 nothing moves",
                    still < STILL,
                    f"largest shift {still:.1e} < {STILL:g} per rev: {_yes(still < STILL)}",
                ),
            ],
            source="attribute spring_trace; analytic_frequency",
        ),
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
    models, moved, trace, still = _measures(ds)
    added = ds.hover_lag_real.sel(coupling=0.0) - ds.hover_lag_real.sel(coupling=1.0)
    theta = np.degrees(ds.hover_collective.sel(coupling=1.0).values)
    return " ".join(
        [
            "The paper's Table 1 sets the structural flap-lag coupling R_e to 0, but both "
            "models implement it, so this section checks the feature in both on the soft "
            "in-plane hingeless rotor Ormiston and Hodges studied.",
            f"With R_e = 1 Exudyn's hinges turned by the pitch give the analytic rotating "
            f"frequencies to {models:.0e} per rev while the pitch moves them by up to "
            f"{moved:.3f} per rev, the sum of the squared frequencies stays at "
            f"1 + K_beta + K_xi to {trace:.0e}, and with R_e = 0 the pitch moves nothing.",
            f"In hover (Lock number {ds.attrs['hover_lock_number']:g}) R_e = 1 adds "
            f"{float(added[0]):.4f} per rev to the lag decay rate at a trim collective of "
            f"{theta[0]:.1f} deg and {float(added[-1]):.4f} per rev at {theta[-1]:.1f} deg.",
        ]
    )
