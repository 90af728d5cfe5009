"""Cross-model section for the elastic blades: the analytic assumed-mode blades against Exudyn's.

Three Exudyn descriptions of the same blade data (docs/blade-models.md), none sharing the
analytic assumed modes:

* rotor-body modes of the segment chains (:mod:`rotorbody.multibody.flexible_blade`, 40 segments in
  vacuo, 20 with aerodynamics) in multiblade coordinates against the analytic hinged elastic
  blade with 2 bending modes each way (``elastic-hinged-2``): in vacuo in ground contact
  without and with interblade elements, and about each model's own hover equilibrium with the
  shared sectional aerodynamics (exact ordering; the analytic trim's collective and inflow);
* the element-coupled lag mode's convergence with the analytic modes (1..6, the blade's Ritz
  matrices on fixed blade data) towards the chain (the elements' point loads);
* the clamped blade in Exudyn's ANCF cables (:mod:`rotorbody.multibody.ancf_blade`), its first
  rotating flap and lag frequencies by free response, against the analytic hingeless blade.
"""

from __future__ import annotations

import json
import math

import numpy as np
import xarray as xr

from rotorbody.aero.aeroelastic_system import AeroelasticSystem
from rotorbody.model.blades.elastic_hinged import hinged_calibration, hinged_variant
from rotorbody.model.blades.ritz import UNIFORM, calibration, modal_basis, ritz_matrices
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.system import RotorBodySystem
from rotorbody.report.claims import Claim, part
from rotorbody.report.figures._parallel import call, parallel_map
from rotorbody.stability.aeroelastic_modes import hover_modes
from rotorbody.stability.modes import mbc_modes
from rotorbody.trim.propulsive import hover_trim

NAME = "cross-elastic"
TITLE = "Cross-model, elastic blades: the analytic assumed modes against Exudyn's chains and cables"
DESCRIPTIONS = {
    "analytic_real": ("Re s, analytic elastic-hinged-2 model", "per rev"),
    "analytic_imag": ("Im s, analytic elastic-hinged-2 model", "per rev"),
    "chain_real": ("Re s, Exudyn segment chains", "per rev"),
    "chain_imag": ("Im s, Exudyn segment chains", "per rev"),
    "case": ("index of the case in the attribute cases", "1"),
    "label": ("mode label (docs/conventions.md)", "none"),
    "mode": ("row: one mode of one case", "1"),
    "ritz_element_mode": ("element-coupled mode Re s with the analytic modes", "per rev"),
    "bending_modes": ("bending modes per direction of the analytic blade", "1"),
    "ancf_flap": ("first flap frequency, Exudyn ANCF cables", "per rev"),
    "ancf_lag": ("first lag frequency, Exudyn ANCF cables", "per rev"),
    "elements": ("ANCF elements per blade", "1"),
}
"""long_name and units of the dataset's names (:mod:`rotorbody.report.figures._describe`)."""

BENDING = (3.0, 5.0)  # first nonrotating bending frequencies of the hinged blade, per rev
MODES = 2  # analytic bending modes each way
HINGELESS = (1.15, 0.7)  # the soft-inplane hingeless blade's flap and lag frequencies
CASES = (  # (label, interblade stiffness, with aerodynamics)
    ("in vacuo, no elements", 0.0, False),
    ("in vacuo, omega_h 0.8", 0.8, False),
    ("hover, no elements", 0.0, True),
    ("hover, omega_h 0.6", 0.6, True),
)


def _chain_data(modes: int):
    from rotorbody.multibody.flexible_blade import SegmentedBlade

    return SegmentedBlade(*hinged_calibration(modes, 0.0, 1.05, 0.35, BENDING))


def _mode_case(stiffness: float, aerodynamics: bool):
    """Analytic labelled modes below 2.5 per rev and, for each, the nearest chain exponent."""
    from rotorbody.multibody.flexible_blade import hover_exponents, multiblade_exponents

    model = hinged_variant(MODES)(BENDING)
    damping = 0.02 * stiffness
    if aerodynamics:
        p = RotorBodyParameters(interblade_stiffness=stiffness, interblade_damping=damping)
        system = AeroelasticSystem(
            p, "ground", blade_model=model, ordering="exact", inflow="uniform"
        )
        trim = hover_trim(system)
        analytic = hover_modes(system, trim)
        chain = hover_exponents(
            p, _chain_data(MODES), trim.controls.collective, trim.uniform_inflow, 20
        ).exponents
    else:
        p = RotorBodyParameters(
            lock_number=0.0, interblade_stiffness=stiffness, interblade_damping=damping
        )
        # the exact ordering, as with aerodynamics (one derivation; about the zero state the
        # eps2 ordering's linearisation is the same)
        analytic = mbc_modes(RotorBodySystem(p, "ground", blade_model=model, ordering="exact"))
        chain = multiblade_exponents(p, _chain_data(MODES), 40, "ground")
    rows = []
    for mode in analytic.modes:
        if mode.frequency <= 2.5:
            nearest = chain[np.argmin(np.abs(chain - mode.eigenvalue))]
            rows.append((mode.label, mode.eigenvalue, complex(nearest)))
    return rows


def _element_convergence(segments: int):
    """The cyclic-1 lag frequency with interblade springs (omega_h 0.8, clamped rotor) of the
    Ritz model with 1..6 bending modes on the 6-mode blade data, and of the chain."""
    from scipy.linalg import eigh

    from rotorbody.multibody.flexible_blade import coupled_eigenvalues

    data = _chain_data(6)
    h, wh, nb = 0.1, 0.8, 3
    factor = 4 * math.cos(math.pi / nb) ** 2 * math.sin(math.pi / nb) ** 2
    ritz = []
    for n in range(1, 7):
        r = ritz_matrices(n, 0.0, UNIFORM, hinge=True)
        stiffness = data.lag_stiffness * r.lag_bending + r.tension - r.mass
        stiffness[0, 0] += data.root_lag_spring
        g = np.concatenate([[h], np.array(modal_basis(n), dtype=float) @ h ** np.arange(2, n + 2)])
        element = (wh / h) ** 2 * factor * np.outer(g, g)
        ritz.append(math.sqrt(eigh(stiffness + element, r.mass, eigvals_only=True)[0]))
    p = RotorBodyParameters(lock_number=0.0, interblade_stiffness=wh)
    values = coupled_eigenvalues(p, data, segments, "clamped")
    chain = float(values[np.argmin(np.abs(values.imag - ritz[-1]))].imag)
    return np.array(ritz), chain


def _ancf(elements: int):
    """The hingeless blade's first rotating flap and lag frequencies in Exudyn's ANCF
    cables of ``elements`` elements."""
    from rotorbody.multibody.ancf_blade import rotating_frequencies

    flap, lag = HINGELESS
    ei_f, ei_l, _, _ = calibration(6, 0.0, flap, lag, UNIFORM)
    hingeless = RotorBodyParameters(lock_number=0.0, flap_frequency=flap, lag_frequency=lag)
    return rotating_frequencies(hingeless, ei_f, ei_l, elements)


def compute(params: RotorBodyParameters, quick: bool = False) -> xr.Dataset:
    cases = [
        (i, stiffness, aero)
        for i, (_, stiffness, aero) in enumerate(CASES)
        if not (quick and aero and stiffness > 0.0)
    ]
    segments = 40 if quick else 80
    elements = (4,) if quick else (4, 8)
    # every case, the convergence and each cable model is a task on the workers; the mode
    # cases (the costliest, and the first needs the exact elastic-hinged derivation) first
    jobs: list[tuple] = [(_mode_case, stiffness, aero) for _, stiffness, aero in cases[::-1]]
    jobs += [(_element_convergence, segments)] + [(_ancf, n) for n in elements]
    results = parallel_map(call, jobs, "cross-elastic cases")
    rows = results[: len(cases)][::-1]
    (ritz, chain_limit), ancf = results[len(cases)], results[len(cases) + 1 :]
    labels: list[str] = []
    found: tuple[list, list] = ([], [])
    case_index: list[int] = []
    for (i, _, _), case_rows in zip(cases, rows, strict=True):
        for label, a, c in case_rows:
            labels.append(label)
            found[0].append(a)
            found[1].append(c)
            case_index.append(i)
    analytic, chain = np.array(found[0]), np.array(found[1])
    return xr.Dataset(
        {
            "analytic_real": (("mode",), analytic.real),
            "analytic_imag": (("mode",), analytic.imag),
            "chain_real": (("mode",), chain.real),
            "chain_imag": (("mode",), chain.imag),
            "case": (("mode",), np.array(case_index)),
            "ritz_element_mode": (("bending_modes",), ritz),
            "ancf_flap": (("elements",), np.array([f.flap for f in ancf])),
            "ancf_lag": (("elements",), np.array([f.lag for f in ancf])),
        },
        coords={
            "mode": np.arange(len(labels)),
            "label": (("mode",), labels),
            "bending_modes": np.arange(1, 7),
            "elements": list(elements),
        },
        attrs={
            "parameters": json.dumps(RotorBodyParameters().as_dict()),
            "cases": json.dumps([c[0] for c in CASES]),
            "chain_element_mode": chain_limit,
            "chain_segments": segments,
            "hingeless_targets": json.dumps(list(HINGELESS)),
            "units": "exponents and frequencies per rev",
        },
    )


def _errors(ds: xr.Dataset) -> np.ndarray:
    return np.hypot(ds.analytic_real - ds.chain_real, ds.analytic_imag - ds.chain_imag).values


def _element_loaded(label: str, case: str) -> bool:
    return "omega_h" in case and label.startswith("lag") and "collective" not in label


def plot(ds: xr.Dataset):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 8), constrained_layout=True)
    cases = json.loads(ds.attrs["cases"])
    errors = _errors(ds)
    ax = axes[0, 0]
    hover = ds.case.values == 2
    ax.plot(ds.analytic_real[hover], ds.analytic_imag[hover], "o", mfc="none", label="analytic")
    ax.plot(ds.chain_real[hover], ds.chain_imag[hover], "x", label="Exudyn chains")
    for x, y, text in zip(
        ds.analytic_real[hover].values,
        ds.analytic_imag[hover].values,
        ds.label[hover].values,
        strict=True,
    ):
        ax.annotate(
            str(text), (x, y), fontsize="xx-small", xytext=(3, 3), textcoords="offset points"
        )
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_title("hover with thrust, no elements (ground resonance)", fontsize="small")
    ax.set_xlabel("Re s (per rev)")
    ax.set_ylabel("Im s (per rev)")
    ax.legend(fontsize="x-small")
    ax = axes[0, 1]
    for i, case in enumerate(cases):
        rows = ds.case.values == i
        if rows.any():
            ax.semilogy(np.flatnonzero(rows), errors[rows], "o", label=case)
    ax.set_xticks(range(ds.sizes["mode"]))
    ax.set_xticklabels(ds.label.values, rotation=90, fontsize="xx-small")
    ax.set_xlabel("mode (analytic label)", fontsize="small")
    ax.set_ylabel("|s_analytic - s_Exudyn| (per rev)")
    ax.set_title("every mode below 2.5 per rev, elastic-hinged-2 vs chains", fontsize="small")
    ax.legend(fontsize="xx-small")
    ax = axes[1, 0]
    excess = ds.ritz_element_mode.values - ds.attrs["chain_element_mode"]
    ax.semilogy(ds.bending_modes, excess, "o-")
    ax.set_xlabel("analytic bending modes each way")
    ax.set_ylabel(f"analytic minus chain ({ds.attrs['chain_segments']} segments), per rev")
    ax.set_title("element-coupled lag mode: the point load's truncation", fontsize="small")
    ax = axes[1, 1]
    flap, lag = json.loads(ds.attrs["hingeless_targets"])
    ax.loglog(ds.elements, np.abs(ds.ancf_flap / flap - 1), "o-", label="flap")
    ax.loglog(ds.elements, np.abs(ds.ancf_lag / lag - 1), "s-", label="lag")
    ax.set_xlabel("ANCF cable elements")
    ax.set_ylabel("relative error vs analytic")
    ax.set_title(f"hingeless blade ({flap}, {lag} per rev) in ANCF cables", fontsize="small")
    ax.legend(fontsize="x-small")
    fig.suptitle(TITLE, fontsize="medium")
    return fig


# The tolerances (docs/blade-models.md, "The elastic blade in Exudyn", measured there):
UNLOADED = 1e-4
"""``|ds|`` per rev for the modes the elements do not load: the analytic blade's 2-mode truncation
(9e-6 in the isolated blade); measured 1.3e-5 to 4.0e-5 over the cases."""
LOADED = 3e-3
"""``|ds|`` per rev for the element-coupled lag modes: the assumed modes' truncation of the
element's point load (the 1-mode excess 2.6e-3); measured 2.2e-4 to 2.7e-3 over the cases."""
GROWTH = 5e-5
"""Re s per rev by which the two ground-resonance growth rates may differ: measured 7e-6
(+0.04378 / +0.04379), against a growth rate of 0.044."""
CONVERGED = 0.05
"""The 6-mode excess over the chain as a share of the 1-mode excess: measured 1.4 % with 80
segments, 2 % with 40."""
ANCF = 5e-3
"""Relative frequency error of the ANCF cables: measured 3.2e-3 with 4 elements, 1.8e-4 with 8."""


def _yes(holds) -> str:
    return "yes" if holds else "no"


def _measures(ds: xr.Dataset):
    """The worst mode differences (not loaded, element-loaded or None), the hover ground
    resonance (analytic, chain or None), the Ritz excess and the ANCF errors (flap, lag)."""
    cases = json.loads(ds.attrs["cases"])
    errors = _errors(ds)
    loaded = np.array(
        [
            _element_loaded(str(label), cases[int(case)])
            for label, case in zip(ds.label.values, ds.case.values, strict=True)
        ]
    )
    unloaded_worst = float(errors[~loaded].max())
    loaded_worst = float(errors[loaded].max()) if loaded.any() else None
    hover = (ds.case.values == 2) & (ds.label.values == "lag regressive")
    gr = (
        (float(ds.analytic_real.values[hover][0]), float(ds.chain_real.values[hover][0]))
        if hover.any()
        else None
    )
    excess = ds.ritz_element_mode.values - ds.attrs["chain_element_mode"]
    targets = json.loads(ds.attrs["hingeless_targets"])
    ancf = (
        abs(float(ds.ancf_flap[-1]) / targets[0] - 1),
        abs(float(ds.ancf_lag[-1]) / targets[1] - 1),
    )
    return unloaded_worst, loaded_worst, gr, excess, ancf


def claims(ds: xr.Dataset) -> list[Claim]:
    """The four model-check rows of the elastic blades.

    Parameters
    ----------
    ds : xarray.Dataset
        The section's dataset (:func:`compute`).

    Returns
    -------
    list of Claim
        Each row graded from its parts (:meth:`rotorbody.report.claims.Claim.graded`).
    """
    unloaded, loaded, gr, excess, ancf = _measures(ds)
    return [
        Claim.graded(
            "(cross-model, elastic) The elastic blades' rotor-body modes agree between models",
            "model check",
            "worst |ds| per rev, modes the elements do not load; element-coupled lag modes",
            f"{unloaded:.1e}; " + ("none in this run" if loaded is None else f"{loaded:.1e}"),
            [
                part(
                    "the modes the elements do not load agree",
                    unloaded < UNLOADED,
                    f"worst {unloaded:.1e} < {UNLOADED:g} per rev: {_yes(unloaded < UNLOADED)}",
                ),
                part(
                    "the element-coupled lag modes agree",
                    None if loaded is None else loaded < LOADED,
                    "no case with interblade elements in this run"
                    if loaded is None
                    else f"worst {loaded:.1e} < {LOADED:g} per rev: {_yes(loaded < LOADED)}",
                ),
            ],
            source=(
                "analytic_real/imag against chain_real/imag, case, over the modes the elements do "
                "not load and the element-coupled ones"
            ),
        ),
        _ground_resonance(gr),
        _convergence(ds, excess),
        Claim.graded(
            "(cross-model, elastic) Exudyn's ANCF cable blade gives the analytic frequencies",
            "model check",
            f"relative error, {int(ds.elements[-1])} elements (flap, lag worst)",
            f"{max(ancf):.1e}",
            [
                part(
                    f"the {kind} frequency",
                    error < ANCF,
                    f"relative error {error:.1e} < {ANCF:g}: {_yes(error < ANCF)}",
                )
                for kind, error in zip(("flap", "lag"), ancf, strict=True)
            ],
            source="ancf_flap and ancf_lag against attribute hingeless_targets, per elements",
        ),
    ]


def _ground_resonance(gr) -> Claim:
    """The hover ground-resonance row: both unstable, at the same growth rate."""
    missing = "no hover lag regressive mode in this run"
    both = None if gr is None else gr[0] > 0 and gr[1] > 0
    same = None if gr is None else abs(gr[0] - gr[1]) < GROWTH
    return Claim.graded(
        "(cross-model, elastic) Ground resonance with thrust is the same instability",
        "model check",
        "lag regressive Re s in hover, analytic vs Exudyn chains",
        missing if gr is None else f"{gr[0]:+.5f} vs {gr[1]:+.5f}",
        [
            part(
                "unstable in both models",
                both,
                missing if gr is None else f"Re s {gr[0]:+.5f} and {gr[1]:+.5f} > 0: {_yes(both)}",
            ),
            part(
                "at the same growth rate",
                same,
                missing
                if gr is None
                else f"difference {abs(gr[0] - gr[1]):.1e} < {GROWTH:g} per rev: {_yes(same)}",
            ),
        ],
        source="analytic_real against chain_real for the lag regressive mode in hover",
    )


def _convergence(ds: xr.Dataset, excess: np.ndarray) -> Claim:
    """The element-coupled mode's convergence row."""
    falls = bool(np.all(np.diff(excess) <= 1e-12))  # 1e-12: the eigensolver's round-off
    small = bool(excess[-1] < CONVERGED * excess[0])
    return Claim.graded(
        "(cross-model, elastic) The analytic element-coupled mode converges to the chain",
        "model check",
        f"analytic minus chain ({ds.attrs['chain_segments']} segments), 1..6 bending modes "
        "(per rev): falls monotonically, below 5 % of the 1-mode value",
        ", ".join(f"{x:.1e}" for x in excess),
        [
            part(
                "falls monotonically with the bending modes",
                falls,
                f"largest step {float(np.diff(excess).max()):+.1e} <= 1e-12 per rev: {_yes(falls)}",
            ),
            part(
                "towards the chain",
                small,
                f"6-mode excess {excess[-1]:.1e} below {CONVERGED:.0%} of the 1-mode "
                f"{excess[0]:.1e}: {_yes(small)}",
            ),
        ],
        source=(
            "ritz_element_mode against attribute chain_element_mode, per number of bending modes"
        ),
    )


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
    unloaded, loaded, gr, excess, ancf = _measures(ds)
    converges = bool(np.all(np.diff(excess) <= 1e-12) and excess[-1] < CONVERGED * excess[0])
    coupled = (
        ""
        if loaded is None
        else f" and to {loaded:.1e} per rev where they do (the assumed modes resolve the "
        "element's point load slowly"
        + (", and converge to the chain as modes are added)" if converges else ")")
    )
    resonance = (
        ""
        if gr is None
        else f", and ground resonance with thrust is the same instability in both (lag "
        f"regressive Re s {gr[0]:+.5f} and {gr[1]:+.5f} per rev)"
    )
    return " ".join(
        [
            "The paper calls its rigid blades not representative enough for loads, so the "
            "elastic blades this software offers are checked here against an independent "
            "model: Exudyn's segment chains and ANCF cables built from the same blade data.",
            f"Every rotor-body mode below 2.5 per rev agrees to {unloaded:.1e} per rev where the "
            f"interblade elements do not load it{coupled}{resonance}.",
            f"Exudyn's ANCF cables with {int(ds.elements[-1])} elements give the hingeless "
            f"blade's rotating flap and lag frequencies within {max(ancf):.1e} relative error.",
        ]
    )
