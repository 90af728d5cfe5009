"""Beyond the paper: limit cycles of the interblade elements, by harmonic balance and in both
models' time simulations.

The paper's rotor in vacuo on Coleman's translating hub with equal springs and dampers along x
and y (Coleman & Feingold, NACA Report 1351, 1958): the one support on which the rotor-body
equations are autonomous, so a ground-resonance limit cycle is a periodic orbit in the
rotating frame (:mod:`rotorbody.dynamics.rotating_frame`; on the paper's ground and in the air
it is a torus, not computed here). zeta_IB = 0.0027, half the linear law's critical damping at
omega_h = 0.55, so the lag regressive mode is unstable below omega_h = 0.5541 (the
dataset's attribute ``hopf``).

* The branches by harmonic balance (:func:`rotorbody.dynamics.branches.harmonic_balance_branch`,
  H = 12) from the Hopf point, in omega_h: the paper's linear law, whose cycles the exact
  equations' geometry makes stable inside the band; and the saturating damper with its knee at
  an element rate of 2e-3, whose branch folds twice (stable small cycles, an unstable
  middle, stable large cycles).
* Both models' time simulations of the linear law (the analytic exact equations, DOP853 at rtol
  1e-9; Exudyn, trapezoidal at 200 steps per rev), started on the balance's cycle scaled by
  1.05 and by 0.95, at omega_h = 0.545, 0.540, 0.535 (the quick report: 0.535, over half the
  revolutions). Each period's largest blade lag is recorded.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from rotorbody.dynamics.branches import harmonic_balance_branch, harmonic_balance_cycle
from rotorbody.dynamics.rotating_frame import fixed_frame_state, rotating_structure
from rotorbody.dynamics.simulation import Disturbance, simulate
from rotorbody.model.params import RotorBodyParameters
from rotorbody.report.claims import Claim, part

RIGID_ONLY = True  # the multibody simulation is the rigid blade's
NAME = "nonlinear"
TITLE = "Beyond the paper: interblade-element limit cycles on the isotropic hub (both models)"
DAMPING = 0.0027  # zeta_IB: half the linear law's critical 0.0053791 at omega_h = 0.55
KNEE = 2e-3  # the saturating damper's knee, an element rate per Omega R
RANGE = (0.5, 0.6)  # omega_h
STARTS = (1.05, 0.95)  # the simulations' starts, the cycle's state scaled
SETTLED = 0.02  # a simulation's last period within 2 % of the balance's amplitude
MEAN = 3e-3  # the mean of the two sides' ends: the transient cancels to first order
HOPF = 1e-8  # the Hopf point against the MBC boundary, relative (measured 3.3e-12 here,
# up to 1.0e-9 in tests/test_branches.py; the issue asks 1e-6)
DESCRIPTIONS = {
    "linear_omega_h": ("interblade stiffness omega_h of the linear law's cycles", "per rev"),
    "linear_lag": ("largest blade lag angle on the linear law's cycle", "rad"),
    "linear_stable": ("the linear law's cycle is stable (Floquet multipliers)", "1"),
    "saturating_omega_h": (
        "interblade stiffness omega_h of the saturating law's cycles",
        "per rev",
    ),
    "saturating_lag": ("largest blade lag angle on the saturating law's cycle", "rad"),
    "saturating_stable": ("the saturating law's cycle is stable (Floquet multipliers)", "1"),
    "balance_lag": ("largest blade lag angle on the balance's cycle (linear law)", "rad"),
    "period_lag": ("largest blade lag angle in each period of the simulation", "rad"),
    "case": ("omega_h of the simulated cycle (linear law)", "per rev"),
    "model": ("the model simulated", "none"),
    "start": ("the start: the balance's cycle scaled by", "1"),
    "period": ("the cycle's period counted from the start", "1"),
    "linear_point": ("point of the linear law's branch", "1"),
    "saturating_point": ("point of the saturating law's branch", "1"),
}
"""long_name and units of the dataset's names (:mod:`rotorbody.report.figures._describe`)."""


def _hub(params: RotorBodyParameters) -> RotorBodyParameters:
    """The report's rotor in vacuo on the isotropic hub, the tests' dampers."""
    return params.replace(
        lock_number=0.0,
        interblade_damping=DAMPING,
        flap_damping=0.01,
        lag_damping=0.005,
        hub_damping_x=0.02,
        hub_damping_y=0.02,
        element_model="linear",
    )


def _simulated(p, cycle, revolutions: int) -> dict[str, np.ndarray]:
    """Each model's largest lag per period from the cycle scaled by each start: (start,
    period) per model."""
    from rotorbody.multibody.simulate import simulate as multibody_simulate

    _, n, blades = rotating_structure(p, "hub", "exact")
    periods = int(2 * np.pi * revolutions // cycle.period)
    out: dict[str, list] = {"analytic": [], "multibody": []}
    for scale in STARTS:
        fixed = fixed_frame_state(cycle.state * scale, 0.0, p.rotor_speed, n, blades)
        q, qd = fixed[:n], fixed[n:]
        start = Disturbance(coordinates=tuple(q), rates=tuple(qd))
        analytic = simulate(p, "hub", start, revolutions, samples_per_rev=128, rtol=1e-9)
        marched = multibody_simulate(p, "hub", revolutions, 200, displacements=q, rates=qd)
        for model, time, lag in (
            ("analytic", 2 * np.pi * analytic.time, analytic.q[:, 1:blades:2]),
            ("multibody", marched.time, marched.rotating[:, 1:blades:2]),
        ):
            largest = np.abs(lag).max(axis=1)
            index = (time // cycle.period).astype(int)
            out[model].append([largest[index == k].max() for k in range(periods)])
    return {model: np.array(values) for model, values in out.items()}


def compute(params: RotorBodyParameters, quick: bool = False) -> xr.Dataset:
    p = _hub(params)
    points = 20 if quick else 40
    linear = harmonic_balance_branch(
        p, "interblade_stiffness", *RANGE, points=points, max_amplitude=1.5e-2
    )
    saturating_params = p.replace(element_model="saturating", damper_knee_rate=KNEE)
    saturating = harmonic_balance_branch(
        saturating_params, "interblade_stiffness", *RANGE, points=2 * points, max_amplitude=1.5e-2
    )
    cases = (0.535,) if quick else (0.545, 0.540, 0.535)
    revolutions = 30 if quick else 60
    balance, simulated = [], []
    for omega_h in cases:
        cycle = harmonic_balance_cycle(p, linear, omega_h)
        balance.append(cycle.lag_amplitude)
        simulated.append(_simulated(p.replace(interblade_stiffness=omega_h), cycle, revolutions))
    periods = min(s["analytic"].shape[1] for s in simulated)
    models = ("analytic", "multibody")
    period_lag = np.array(
        [[s[m][:, :periods] for s in simulated] for m in models]
    )  # (model, case, start, period)
    return xr.Dataset(
        {
            "linear_omega_h": ("linear_point", linear.values),
            "linear_lag": ("linear_point", linear.lag_amplitude),
            "linear_stable": ("linear_point", linear.stable.astype(int)),
            "saturating_omega_h": ("saturating_point", saturating.values),
            "saturating_lag": ("saturating_point", saturating.lag_amplitude),
            "saturating_stable": ("saturating_point", saturating.stable.astype(int)),
            "balance_lag": ("case", np.array(balance)),
            "period_lag": (("model", "case", "start", "period"), period_lag),
        },
        coords={
            "linear_point": np.arange(linear.values.size),
            "saturating_point": np.arange(saturating.values.size),
            "case": np.array(cases),
            "model": list(models),
            "start": np.array(STARTS),
            "period": np.arange(periods),
        },
        attrs={
            "parameters": json.dumps(p.as_dict()),
            "hopf": json.dumps(
                {
                    "linear": [linear.hopf, linear.linear_boundary],
                    "saturating": [saturating.hopf, saturating.linear_boundary],
                }
            ),
            "folds": json.dumps(list(saturating.folds)),
            "revolutions": revolutions,
        },
    )


def _branch_lines(ax, ds: xr.Dataset, hopf: dict) -> None:
    """Each law's branch from its Hopf point, one line per run of equal stability (solid
    stable, dashed unstable)."""
    for law, colour in (("linear", "C0"), ("saturating", "C1")):
        x = np.r_[hopf[law][0], ds[f"{law}_omega_h"].values]
        y = np.r_[0.0, ds[f"{law}_lag"].values]
        flags = ds[f"{law}_stable"].values.astype(bool)
        stable = np.r_[flags[:1], flags]
        start = 0
        for k in range(1, x.size + 1):
            if k == x.size or stable[k] != stable[start + 1 if start + 1 < x.size else start]:
                run = slice(start, k)
                style = "-" if stable[min(start + 1, x.size - 1)] else "--"
                ax.plot(x[run], y[run], style, color=colour, lw=1.4)
                start = k - 1
        ax.plot([], [], "-", color=colour, label=f"{law} law")


def plot(ds: xr.Dataset):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11.0, 4.8), constrained_layout=True)
    ax = axes[0]
    hopf = json.loads(ds.attrs["hopf"])
    folds = json.loads(ds.attrs["folds"])
    inset = ax.inset_axes((0.64, 0.52, 0.34, 0.42))
    for where in (ax, inset):
        _branch_lines(where, ds, hopf)
        where.axvspan(RANGE[0], hopf["linear"][0], color="0.92", zorder=0)
        where.plot([hopf["linear"][0]], [0.0], "^", color="k", ms=6)
        for fold in folds:
            where.axvline(fold["parameter"], color="C1", lw=0.6, ls=":")
    ax.plot([], [], "^", color="k", label="Hopf point")
    ax.plot([], [], ":", color="C1", label="folds (saturating)")
    ax.plot([], [], "--", color="0.4", label="dashed: unstable cycles")
    ends = ds.period_lag.isel(period=-1)
    for model, marker in (("analytic", "o"), ("multibody", "x")):
        values = ends.sel(model=model).mean("start")  # the two sides' mean (they bracket)
        ax.plot(
            ds.case.values,
            values,
            marker,
            color="k",
            ms=6,
            mfc="none",
            label=f"{model}: last period, mean of both starts",
        )
    low = min(f["parameter"] for f in folds) if folds else hopf["linear"][0]
    high = max(f["parameter"] for f in folds) if folds else hopf["linear"][0]
    pad = max(high - low, 1e-4)
    inset.set_xlim(low - 0.5 * pad, high + 0.5 * pad)
    inset.set_ylim(0.0, 0.1)
    inset.set_xticks([low, hopf["linear"][0], high])
    inset.set_xticklabels([f"{v:.4f}" for v in (low, hopf["linear"][0], high)], rotation=30)
    inset.tick_params(labelsize="xx-small")
    inset.set_title("the folds", fontsize="x-small")
    ax.set_xlim(RANGE[0] + 0.03, RANGE[1] - 0.025)
    ax.set_xlabel("interblade-element frequency omega_h, per rev (shaded: zero state unstable)")
    ax.set_ylabel("largest blade lag angle on the cycle, rad")
    ax.set_title(f"zeta_IB = {DAMPING:g}: the cycles' branches", fontsize="medium")
    ax.legend(fontsize="x-small", loc="lower left")
    ax = axes[1]
    for case, colour in zip(ds.case.values, ("C2", "C4", "C5"), strict=False):
        target = float(ds.balance_lag.sel(case=case))
        for model, style in (("analytic", "-"), ("multibody", ":")):
            for scale in ds.start.values:
                values = ds.period_lag.sel(model=model, case=case, start=scale).values
                label = f"omega_h = {case:g}, {model}" if scale == ds.start.values[0] else None
                ax.plot(ds.period.values, values / target - 1.0, style, color=colour, label=label)
    ax.axhline(0.0, color="k", lw=0.8, label="the balance's cycle")
    ax.set_xlabel("periods of the cycle from the start (one period: about 1.76 rev)")
    ax.set_ylabel("largest lag in the period / the balance's - 1")
    ax.set_title("linear law: both models from 1.05 and 0.95 x the cycle", fontsize="medium")
    ax.legend(fontsize="x-small")
    fig.suptitle("Beyond the paper: interblade-element limit cycles on the isotropic hub")
    return fig


def _measures(ds: xr.Dataset):
    """Per case and model: the two ends' deviations from the balance and the starts'."""
    ends = ds.period_lag.isel(period=-1) / ds.balance_lag - 1.0
    starts = ds.period_lag.isel(period=0) / ds.balance_lag - 1.0
    return ends, starts


def _settled(ds: xr.Dataset) -> list:
    """One part per case and model: the two ends within 2 %, at least halved, their mean."""
    ends, starts = _measures(ds)
    out = []
    for case in ds.case.values:
        for model in ds.model.values:
            end = ends.sel(case=case, model=model).values
            begun = starts.sel(case=case, model=model).values
            mean = float(end.mean())
            holds = (
                np.all(np.abs(end) <= SETTLED)
                and np.all(np.abs(end) < np.abs(begun) / 2.0)
                and abs(mean) <= MEAN
            )
            out.append(
                part(
                    f"{model} at omega_h = {case:g}",
                    holds,
                    f"last period {end[0]:+.2%} and {end[1]:+.2%} from starts {begun[0]:+.1%} "
                    f"and {begun[1]:+.1%} (within {SETTLED:.0%}, at least halved), their mean "
                    f"{mean:+.2%} (within {MEAN:.1%}): {'yes' if holds else 'no'}",
                )
            )
    return out


def claims(ds: xr.Dataset) -> list[Claim]:
    """The section's rows: the Hopf points, the settling of both models, the folds.

    Parameters
    ----------
    ds : xarray.Dataset
        The section's dataset (:func:`compute`).

    Returns
    -------
    list of Claim
        Each row graded from its parts (:meth:`rotorbody.report.claims.Claim.graded`).
    """
    hopf = json.loads(ds.attrs["hopf"])
    hopf_parts = []
    for law, (found, boundary) in hopf.items():
        error = abs(found - boundary) / boundary
        hopf_parts.append(
            part(
                f"the {law} law's branch starts at the boundary"
                + (" (the same linearisation as the linear law's)" if law != "linear" else ""),
                error < HOPF,
                f"Hopf point {found:.8f} against {boundary:.8f}, {error:.1e} < {HOPF:g}: "
                f"{'yes' if error < HOPF else 'no'}",
            )
        )
    settle_parts = _settled(ds)
    ends, _ = _measures(ds)
    folds = json.loads(ds.attrs["folds"])
    stable = ds.saturating_stable.values.astype(bool)
    flips = np.flatnonzero(np.diff(stable.astype(int))) + 0.5  # between two cycles
    at_folds = all(np.any(np.abs(flips - f["index"]) <= 1.0) for f in folds)
    changes = flips.size
    turns = changes == len(folds) and at_folds and bool(stable[0]) and bool(stable[-1])
    return [
        Claim.graded(
            "(beyond the paper) The limit-cycle branches start at the linear analysis's "
            "stability boundary",
            "nonlinear elements",
            "Hopf point of the balance against Brent's method on the MBC modes (omega_h)",
            "; ".join(f"{law}: {f:.8f} vs {b:.8f}" for law, (f, b) in hopf.items()),
            hopf_parts,
            source="attribute hopf: [the balance's, the MBC boundary] per law",
        ),
        Claim.graded(
            "(beyond the paper) Both models' time simulations converge towards the harmonic "
            "balance's stable cycles inside the band, from above and below",
            "nonlinear elements",
            "largest lag in the last period against the balance's, from 1.05 and 0.95 x the cycle",
            f"{ds.case.size} omega_h, {int(ds.attrs['revolutions'])} rev each, both models: "
            f"worst last period {float(np.abs(ends).max()):.2%}, largest mean of "
            f"the two sides {float(np.abs(ends.mean('start')).max()):.2%}",
            settle_parts,
            source="period_lag at the last period against balance_lag, per case and model",
        ),
        Claim.graded(
            "(beyond the paper) The saturating damper folds the branch: stable small cycles, "
            "an unstable middle, stable large cycles",
            "nonlinear elements",
            "folds of the saturating law's branch; changes of its stability",
            f"{len(folds)} folds, at omega_h "
            + ", ".join(f"{f['parameter']:.5f}" for f in folds)
            + f"; {changes} changes of stability",
            [
                part(
                    "two folds",
                    len(folds) == 2,
                    f"{len(folds)} folds found: {'yes' if len(folds) == 2 else 'no'}",
                ),
                part(
                    "the stability changes at each fold, and only there",
                    turns,
                    f"{changes} changes, each within a point of a fold: "
                    f"{'yes' if at_folds else 'no'}; first cycle "
                    f"{'stable' if stable[0] else 'unstable'}, last "
                    f"{'stable' if stable[-1] else 'unstable'}: {'yes' if turns else 'no'}",
                ),
            ],
            source="attribute folds; saturating_stable over saturating_point",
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
        Two to four plain sentences: what is shown, what agrees, what differs and why.
    """
    ends, _ = _measures(ds)
    worst = float(np.abs(ends).max())
    folds = json.loads(ds.attrs["folds"])
    hopf = json.loads(ds.attrs["hopf"])["linear"][0]
    beyond = [f["parameter"] for f in folds if f["parameter"] > hopf]
    window = (
        f" Past the linear boundary, from omega_h = {hopf:.5f} to {beyond[0]:.5f}, the rotor "
        "the linear analysis calls stable also has an unstable cycle and a large stable one, "
        "so by the branch's Floquet multipliers (not simulated here) a large enough "
        "disturbance reaches the large cycle; the folds move with the knee's rounding."
        if len(folds) == 2 and beyond
        else ""
    )
    return " ".join(
        [
            "The paper's interblade element is linear; this section computes the limit cycles "
            "of the exact nonlinear equations on Coleman's isotropic hub, where a "
            "ground-resonance cycle is a periodic orbit, by harmonic balance from the Hopf "
            "point of the linear analysis.",
            "Inside the band the exact equations hold the paper's linear law on a stable cycle, "
            f"but a large one (a lag of {float(ds.balance_lag.min()):.2f} to "
            f"{float(ds.balance_lag.max()):.2f} rad a few per cent of omega_h inside), and "
            "both models' time simulations started 5 % above and below the balance's cycle "
            f"come back towards it, to within {worst:.1%} after "
            f"{int(ds.attrs['revolutions'])} rev, from either side.",
            f"The saturating damper (knee {KNEE:g}) folds its branch {len(folds)} times." + window,
        ]
    )
