"""An elastic blade in Exudyn: a chain of rigid segments joined by bending springs.

The blade of :mod:`rotorbody.model.blades.elastic_hingeless` / ``elastic_hinged`` discretised the
multibody way, independently of the analytic assumed modes: N rigid uniform segments of
length d = L / N (their own mass, centre and inertia m d, d/2, m d^3 / 12) in an Exudyn
``ObjectKinematicTree``; each joint is a lag joint (about the shaft, z) followed by a flap
joint (about the lead axis), with rotational springs of the bending stiffness: EI / d between
segments and 2 EI / d at the root (the half segment of the clamped end; a rigid-finite-element
or Hencky chain, converging to the Euler-Bernoulli beam as 1/N^2). A root hinge with springs
K_beta, K_xi adds its flexibility in series with the root's. The hub turns at Omega_R (a
velocity constraint); centrifugal stiffening comes out of the multibody dynamics (nothing is
added for it), Exudyn's linearisation about the rotating state gives the rotating
frequencies.

Inputs are numbers, the blade's data (hub radius, uniform mass, the bending stiffnesses
EI* = EI / (I_b Omega^2 R) and the root springs per I_b Omega^2), so that this module imports
only the shared parameters of :mod:`rotorbody.model.params` (the comparisons take the numbers
from the analytic blade file). The rotor of chains, with the interblade elements pinned at h on the
bending blades and the body of :func:`rotorbody.multibody.tree.build_tree`, is linearised the same
way: in the clamped condition its rotating-frame eigenvalues (:func:`coupled_eigenvalues`), with a
moving body in multiblade coordinates, every chain coordinate its own family
(:func:`multiblade_exponents`). In vacuo: the chain carries no aerodynamics yet.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotorbody.model.params import RotorBodyParameters
from rotorbody.multibody.chain import BladeChain
from rotorbody.multibody.flight import FlightInputs, attach_aerodynamics
from rotorbody.multibody.multiblade import PROBE_AZIMUTH, fixed_frame, invariant_exponents
from rotorbody.multibody.scales import DEFAULT_SCALES, Scales
from rotorbody.multibody.segmented_blade import SegmentedBlade
from rotorbody.multibody.tree import (
    DIFFERENTIATION_STEP,
    StateEvaluator,
    build_tree,
    quiet_settings,
)


def _eigen(model, scales: Scales):
    mass, stiffness, damping = model.mbs.ComputeLinearizedSystem(quiet_settings())
    n = model.mbs.systemData.ODE2Size()
    keep = [i for i in range(n) if i != model.hub]
    mass, stiffness, damping = (
        np.asarray(a)[np.ix_(keep, keep)] for a in (mass, stiffness, damping)
    )
    m_inv = np.linalg.inv(mass)
    size = len(keep)
    state = np.block(
        [[np.zeros((size, size)), np.eye(size)], [-m_inv @ stiffness, -m_inv @ damping]]
    )
    values, vectors = np.linalg.eig(state)
    omega = model.params.rotor_speed * scales.rotor_speed
    return values / omega, vectors[:size], keep


def _require_vacuum(params: RotorBodyParameters) -> None:
    if params.lock_number != 0.0:
        raise ValueError(
            f"parameter lock_number={params.lock_number!r}: the segmented blades are "
            "linearised in vacuo (valid: 0)"
        )


def coupled_eigenvalues(
    params: RotorBodyParameters,
    blade: SegmentedBlade,
    segments: int = 40,
    condition: str = "ground",
    scales: Scales = DEFAULT_SCALES,
) -> np.ndarray:
    """Eigenvalues (per rev, rotating-frame blade coordinates, Im >= 0) of the rotor-body
    system with every blade a segment chain: body, hub and interblade elements as in
    :func:`rotorbody.multibody.tree.build_tree`, in vacuo (``params.lock_number`` must be 0)."""

    _require_vacuum(params)
    model = build_tree(
        params.replace(blade_model="rigid"), condition, scales, segmented=(blade, segments)
    )
    values, _, _ = _eigen(model, scales)
    return np.sort_complex(values[values.imag >= 0.0])


def _tree_matrices(model, azimuth: float):
    """The tree's M, D, K at its initial state, the hub removed, blade by blade (each chain
    root out) then the body, in the paper's normalisation (per I_b, I_b Omega, I_b Omega^2)."""

    settings = quiet_settings()
    settings.staticSolver.newton.numericalDifferentiation.relativeEpsilon = DIFFERENTIATION_STEP
    mass, stiffness, damping = model.mbs.ComputeLinearizedSystem(settings)
    order = [i for chain in model.chains for i in chain] + [i for i, _, _ in model.body]
    scales = model.scales
    return tuple(
        np.asarray(a)[np.ix_(order, order)] / unit
        for a, unit in (
            (mass, scales.flap_inertia),
            (damping, scales.rotational_damping),
            (stiffness, scales.moment),
        )
    )


def multiblade_exponents(
    params: RotorBodyParameters,
    blade: SegmentedBlade,
    segments: int = 40,
    condition: str = "ground",
    scales: Scales = DEFAULT_SCALES,
    structural_pitch: float = 0.0,
) -> np.ndarray:
    """Characteristic exponents (per rev, Im >= 0, sorted) of the rotor-body system with every
    blade a segment chain, in vacuo, from Exudyn's linearisation at two hub azimuths put in
    multiblade coordinates (:func:`rotorbody.multibody.multiblade.fixed_frame`: each of a chain's 2N
    joint coordinates its own multiblade family). Raises
    :class:`~rotorbody.multibody.multiblade.NotTimeInvariantError` for a rotor that needs Floquet
    (Nb = 2 on a moving body). ``structural_pitch``: the pitch every joint of a chain with
    ``flap_lag_coupling`` 1 turns with (:func:`rotorbody.multibody.tree.build_tree`)."""

    _require_vacuum(params)
    nb, p = params.n_blades, params.replace(blade_model="rigid")
    frames = []
    for azimuth in (0.0, PROBE_AZIMUTH):
        model = build_tree(
            p,
            condition,
            scales,
            azimuth,
            segmented=(blade, segments),
            structural_pitch=structural_pitch,
        )
        mass, damping, stiffness = _tree_matrices(model, azimuth)
        per_blade = len(model.chains[0])
        frames.append(
            fixed_frame(mass, damping, stiffness, azimuth, nb, params.rotor_speed, per_blade)
        )
    values, _ = invariant_exponents(
        frames[0],
        frames[1],
        f"n_blades={nb} with {segments}-segment blades in condition {condition!r}",
    )
    return np.sort_complex(values)


def isolated_frequencies(
    params: RotorBodyParameters,
    blade: SegmentedBlade,
    segments: int = 40,
    scales: Scales = DEFAULT_SCALES,
) -> tuple[np.ndarray, np.ndarray]:
    """Rotating flap and lag frequencies of the isolated segmented blade (per rev, sorted
    ascending, each once), from Exudyn's linearisation at Omega_R = ``params.rotor_speed``:
    the clamped-body rotor of ``params.n_blades`` chains without interblade elements."""

    if not isinstance(segments, int) or segments < 2:
        raise ValueError(f"segments={segments!r}: valid is an integer >= 2")
    p = params.replace(blade_model="rigid", interblade_stiffness=0.0, interblade_damping=0.0)
    model = build_tree(p, "clamped", scales, segmented=(blade, segments))
    mass, stiffness, _ = model.mbs.ComputeLinearizedSystem(quiet_settings())
    n = model.mbs.systemData.ODE2Size()
    keep = [i for i in range(n) if i != model.hub]
    mass, stiffness = (np.asarray(a)[np.ix_(keep, keep)] for a in (mass, stiffness))
    values, vectors = np.linalg.eig(np.linalg.solve(mass, stiffness))
    omega = params.rotor_speed * scales.rotor_speed
    frequencies = np.sqrt(np.abs(values.real)) / omega
    flap_links = model.chain_flaps
    rows = [keep.index(i) for i in flap_links]
    share = np.sum(np.abs(vectors[rows]) ** 2, axis=0) / np.sum(np.abs(vectors) ** 2, axis=0)
    nb = params.n_blades
    flap = np.sort(frequencies[share > 0.5])[::nb]  # each blade's copy once
    lag = np.sort(frequencies[share <= 0.5])[::nb]
    return flap, lag


@dataclass(frozen=True)
class ChainHover:
    """The rotor of segment chains about its own hover equilibrium, with aerodynamics.

    ``exponents``: characteristic exponents per rev (Im >= 0, sorted), multiblade coordinates;
    ``root_flap``, ``root_lag``: the equilibrium's root joint angles of blade 1 (rad, beta up,
    xi lead: the coning and lag of the chain's first segment); ``tip_flap``: the blade 1 tip's
    height above the hub plane per R (the bent blade's coning at the tip).
    """

    exponents: np.ndarray
    root_flap: float
    root_lag: float
    tip_flap: float


def _steady_state(evaluator, q, free, tolerance=1e-11, iterations=20):
    """Newton on f(q, q'_hub) = 0 over the ``free`` coordinates (the rotating-frame steady
    state of the tree with its hub turning), forward-difference Jacobian."""
    model = evaluator.model
    qd = np.zeros_like(q)
    qd[model.hub] = model.params.rotor_speed * model.scales.rotor_speed
    step = 1e-7
    for _ in range(iterations):
        f = evaluator.rhs(q, qd)[free]
        jac = np.empty((free.size, free.size))
        for column, i in enumerate(free):
            moved = q.copy()
            moved[i] += step
            jac[:, column] = (evaluator.rhs(moved, qd)[free] - f) / step
        delta = np.linalg.solve(jac, -f)
        q = q.copy()
        q[free] += delta
        if np.abs(delta).max() < tolerance:
            return q, qd
    raise RuntimeError(
        f"the chain rotor's hover equilibrium did not converge in {iterations} Newton steps "
        f"(last change {np.abs(delta).max():.3g} rad)"
    )


def hover_exponents(
    params: RotorBodyParameters,
    blade: SegmentedBlade,
    collective: float,
    inflow: float,
    segments: int = 20,
    condition: str = "ground",
    span_points: int = 8,
    scales: Scales = DEFAULT_SCALES,
) -> ChainHover:
    """The chain rotor in hover with the shared sectional aerodynamics (collective pitch
    ``collective``, rad; uniform inflow ``inflow`` per Omega R, held): its own steady
    equilibrium (Newton on Exudyn's residual with the aerodynamic user function), then its
    linearisation there (central differences of the residual, the aerodynamics' rate terms
    included) at two hub azimuths in multiblade coordinates, as :func:`multiblade_exponents`.
    The body's equilibrium is solved with the blades' (hover: level)."""

    if params.lock_number <= 0.0:
        raise ValueError(f"parameter lock_number={params.lock_number!r}: valid range is > 0")
    if params.advance_ratio != 0.0:
        raise ValueError(
            f"parameter advance_ratio={params.advance_ratio!r}: the chains' equilibrium is "
            "the hover's (valid: 0)"
        )
    inputs = FlightInputs(
        float(collective),
        0.0,
        0.0,
        np.zeros(3),
        lambda tau, radius, azimuths: np.full((azimuths.size, radius.size), inflow),
    )
    model = build_tree(
        params.replace(blade_model="rigid"), condition, scales, segmented=(blade, segments)
    )
    attach_aerodynamics(model, inputs, span_points)
    model.mbs.Assemble()
    evaluator = StateEvaluator(model)
    free = np.array([i for i in range(evaluator.n) if i != model.hub])
    q, qd = _steady_state(evaluator, np.zeros(evaluator.n), free)
    order = [i for chain in model.chains for i in chain] + [i for i, _, _ in model.body]
    nb, per_blade = params.n_blades, len(model.chains[0])
    frames = []
    for azimuth in (0.0, PROBE_AZIMUTH):
        q_at = q.copy()
        q_at[model.hub] = azimuth  # hover: the same state at every hub azimuth
        mass, damping, stiffness = evaluator.tree_matrices(q_at, qd, np.zeros_like(q))
        mass, damping, stiffness = (
            a[np.ix_(order, order)] / unit
            for a, unit in (
                (mass, scales.flap_inertia),
                (damping, scales.rotational_damping),
                (stiffness, scales.moment),
            )
        )
        frames.append(
            fixed_frame(mass, damping, stiffness, azimuth, nb, params.rotor_speed, per_blade)
        )
    values, _ = invariant_exponents(
        frames[0],
        frames[1],
        f"n_blades={nb} with {segments}-segment blades in hover, {condition!r}",
    )
    chain = model.chains[0]
    tip = np.array([(1.0 - params.hinge_offset) * scales.radius])
    _, positions, _, _ = BladeChain(model).points(q, None, tip)
    return ChainHover(
        np.sort_complex(values),
        float(-q[chain[1]]),
        float(q[chain[0]]),
        float(positions[0, 0, 2] / scales.radius - params.hub_height),
    )
