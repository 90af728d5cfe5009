"""Cross-model section for the elastic blades: the analytic assumed-mode blades against Exudyn's.

Three Exudyn descriptions of the same blade data (docs/blade-models.md), none sharing the
analytic assumed modes:

* rotor-body modes of the segment chains (:mod:`multibody.flexible_blade`, 40 segments in
  vacuo, 20 with aerodynamics) in multiblade coordinates against the analytic hinged elastic
  blade with 2 bending modes each way (``elastic-hinged-2``): in vacuo in ground contact
  without and with interblade elements, and about each model's own hover equilibrium with the
  shared sectional aerodynamics (exact ordering; the analytic trim's collective and inflow);
* the element-coupled lag mode's convergence with the analytic modes (1..6, the blade's Ritz
  matrices on fixed blade data) towards the chain (the elements' point loads);
* the clamped blade in Exudyn's ANCF cables (:mod:`multibody.ancf_blade`), its first rotating
  flap and lag frequencies by free response, against the analytic hingeless blade.
"""

from __future__ import annotations

import json
import math

import numpy as np
import xarray as xr

from analytic.aeroelastic_modes import hover_modes
from analytic.aeroelastic_system import AeroelasticSystem
from analytic.blades.elastic_hinged import hinged_calibration, hinged_variant
from analytic.blades.ritz import UNIFORM, calibration, modal_basis, ritz_matrices
from analytic.modes import mbc_modes
from analytic.params import RotorBodyParameters
from analytic.system import RotorBodySystem
from analytic.trim import hover_trim
from comparisons.report.claims import Claim
from comparisons.report.figures._parallel import call, parallel_map

NAME = "cross-elastic"
TITLE = "Cross-model, elastic blades: the analytic assumed modes against Exudyn's chains and cables"
DESCRIPTIONS = {
    "analytic_real": ("Re s, analytic elastic-hinged-2 model", "per rev"),
    "analytic_imag": ("Im s, analytic elastic-hinged-2 model", "per rev"),
    "chain_real": ("Re s, Exudyn segment chains", "per rev"),
    "chain_imag": ("Im s, Exudyn segment chains", "per rev"),
    "case": ("index of the case in the attribute cases", "1"),
    "label": ("mode label (CONVENTIONS.md)", "none"),
    "mode": ("row: one mode of one case", "1"),
    "ritz_element_mode": ("element-coupled mode Re s with the analytic modes", "per rev"),
    "bending_modes": ("bending modes per direction of the analytic blade", "1"),
    "ancf_flap": ("first flap frequency, Exudyn ANCF cables", "per rev"),
    "ancf_lag": ("first lag frequency, Exudyn ANCF cables", "per rev"),
    "elements": ("ANCF elements per blade", "1"),
}
"""long_name and units of the dataset's names (:mod:`comparisons.report.figures._describe`)."""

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
    from multibody.flexible_blade import SegmentedBlade

    return SegmentedBlade(*hinged_calibration(modes, 0.0, 1.05, 0.35, BENDING))


def _mode_case(stiffness: float, aerodynamics: bool):
    """Analytic labelled modes below 2.5 per rev and, for each, the nearest chain exponent."""
    from multibody.flexible_blade import hover_exponents, multiblade_exponents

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

    from multibody.flexible_blade import coupled_eigenvalues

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
    from multibody.ancf_blade import rotating_frequencies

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
    jobs = [(_mode_case, stiffness, aero) for _, stiffness, aero in cases[::-1]]
    jobs += [(_element_convergence, segments)] + [(_ancf, n) for n in elements]
    results = parallel_map(call, jobs, "cross-elastic cases")
    rows = results[: len(cases)][::-1]
    (ritz, chain_limit), ancf = results[len(cases)], results[len(cases) + 1 :]
    labels, analytic, chain, case_index = [], [], [], []
    for (i, _, _), case_rows in zip(cases, rows, strict=True):
        for label, a, c in case_rows:
            labels.append(label)
            analytic.append(a)
            chain.append(c)
            case_index.append(i)
    analytic, chain = np.array(analytic), np.array(chain)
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


def claims(ds: xr.Dataset) -> list[Claim]:
    cases = json.loads(ds.attrs["cases"])
    errors = _errors(ds)
    loaded = np.array(
        [
            _element_loaded(str(label), cases[int(case)])
            for label, case in zip(ds.label.values, ds.case.values, strict=True)
        ]
    )
    unloaded_worst = float(errors[~loaded].max())
    loaded_worst = float(errors[loaded].max()) if loaded.any() else 0.0
    hover = (ds.case.values == 2) & (ds.label.values == "lag regressive")
    analytic_gr = float(ds.analytic_real[hover].values[0])
    chain_gr = float(ds.chain_real.values[hover][0])
    excess = ds.ritz_element_mode.values - ds.attrs["chain_element_mode"]
    ancf = max(
        abs(float(ds.ancf_flap[-1]) / json.loads(ds.attrs["hingeless_targets"])[0] - 1),
        abs(float(ds.ancf_lag[-1]) / json.loads(ds.attrs["hingeless_targets"])[1] - 1),
    )
    return [
        Claim(
            "(cross-model, elastic) The elastic blades' rotor-body modes agree between models",
            "model check",
            "worst |ds| per rev, modes the elements do not load; element-coupled lag modes",
            f"{unloaded_worst:.1e}; {loaded_worst:.1e}",
            "reproduced" if unloaded_worst < 1e-4 and loaded_worst < 3e-3 else "not reproduced",
            source=(
                "analytic_real/imag against chain_real/imag, case, over the modes the elements do "
                "not load and the element-coupled ones"
            ),
        ),
        Claim(
            "(cross-model, elastic) Ground resonance with thrust is the same instability",
            "model check",
            "lag regressive Re s in hover, analytic vs Exudyn chains",
            f"{analytic_gr:+.5f} vs {chain_gr:+.5f}",
            "reproduced"
            if analytic_gr > 0 and abs(analytic_gr - chain_gr) < 5e-5
            else "not reproduced",
            source="analytic_real against chain_real for the lag regressive mode in hover",
        ),
        Claim(
            "(cross-model, elastic) The analytic element-coupled mode converges to the chain",
            "model check",
            f"analytic minus chain ({ds.attrs['chain_segments']} segments), 1..6 bending modes "
            "(per rev): falls monotonically, below 5 % of the 1-mode value",
            ", ".join(f"{x:.1e}" for x in excess),
            "reproduced"
            if np.all(np.diff(excess) <= 1e-12) and excess[-1] < 0.05 * excess[0]
            else "not reproduced",
            source=(
                "ritz_element_mode against attribute chain_element_mode, per number of bending "
                "modes"
            ),
        ),
        Claim(
            "(cross-model, elastic) Exudyn's ANCF cable blade gives the analytic frequencies",
            "model check",
            f"relative error, {int(ds.elements[-1])} elements (flap, lag worst)",
            f"{ancf:.1e}",
            "reproduced" if ancf < 5e-3 else "not reproduced",
            source="ancf_flap and ancf_lag against attribute hingeless_targets, per elements",
        ),
    ]
