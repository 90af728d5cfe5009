"""The evaluation on a worker: the design cut into blocks (one task and one Zarr chunk each)
and the analysis at a block's points."""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from rotorbody.errors import ConvergenceError, ParameterError
from rotorbody.model.params import RotorBodyParameters
from rotorbody.studies.spec import COMPUTED, FAILED, MODE_OUTPUTS, Study

__all__ = ["blocks", "evaluate", "limit_cycle_outputs"]


@dataclass(frozen=True)
class Block:
    """One task: a rectangle of the design (``region``, slices along dims)."""

    region: tuple[slice, ...]

    def indices(self) -> list[tuple[int, ...]]:
        return list(itertools.product(*(range(s.start, s.stop) for s in self.region)))

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(s.stop - s.start for s in self.region)


def blocks(shape: tuple[int, ...], chunk: int) -> tuple[tuple[int, ...], list[Block]]:
    """The design cut into rectangles of about ``chunk`` points.

    Full extent along the last axes first.

    Parameters
    ----------
    shape : tuple of int
        The design's shape.
    chunk : int
        Points per block, about.

    Returns
    -------
    tuple
        The chunk shape and the blocks (:class:`Block`), in order.

    Examples
    --------
    >>> from rotorbody.studies import blocks
    >>> sizes, found = blocks((7, 2), 4)
    >>> sizes, len(found), found[-1].shape
    ((2, 2), 4, (1, 2))
    """
    sizes = block_shape(shape, chunk)
    return sizes, list(iter_blocks(shape, sizes))


def block_shape(shape: tuple[int, ...], chunk: int) -> tuple[int, ...]:
    """The shape of a block of about ``chunk`` points (full extent along the last axes
    first): the Zarr chunk shape of the store."""
    reversed_sizes, left = [], max(chunk, 1)
    for n in reversed(shape):
        take = max(1, min(n, left))
        reversed_sizes.append(take)
        left = max(1, left // take)
    return tuple(reversed(reversed_sizes))


def iter_blocks(shape: tuple[int, ...], sizes: tuple[int, ...]) -> Iterator[Block]:
    """The blocks of ``sizes`` that tile ``shape``, in order, one at a time (never a list:
    a grid of 10^10 points has 10^8 of them)."""
    starts = [range(0, n, c) for n, c in zip(shape, sizes, strict=True)]
    for corner in itertools.product(*starts):
        yield Block(
            tuple(slice(s, min(s + c, n)) for s, c, n in zip(corner, sizes, shape, strict=True))
        )


def block_count(shape: tuple[int, ...], sizes: tuple[int, ...]) -> int:
    """How many blocks of ``sizes`` tile ``shape``."""
    return math.prod(-(-n // c) for n, c in zip(shape, sizes, strict=True))


def evaluate_block(study: Study, block: Block, labels: tuple[str, ...], rows=None) -> dict:
    """:func:`evaluate` at a block's points (``rows``: a sample's design rows of the block),
    with the seconds it took on the worker (``"seconds"``: what the engine's overhead is
    measured against, in the same run)."""
    start = time.perf_counter()
    if rows is None:
        points = [study.values_at(i) for i in block.indices()]
    else:
        points = [dict(zip(study.names, map(float, row), strict=True)) for row in rows]
    out: dict[str, Any] = evaluate(study, points, labels)
    out["seconds"] = time.perf_counter() - start
    return out


def evaluate(study: Study, points: list[dict], labels: tuple[str, ...]) -> dict[str, np.ndarray]:
    """The outputs at some points, on a worker.

    A point whose analysis fails gets status 1 and the error's message, never stops the
    others. The modes continue each point's trim from the last one's
    (:func:`rotorbody.analysis.modes_many`): a block's points are neighbours along its last
    axis.

    Parameters
    ----------
    study : Study
        The study.
    points : list of dict
        The varied parameters' values at each point.
    labels : tuple of str
        The store's mode labels (for the per-mode outputs).

    Returns
    -------
    dict of str to ndarray
        Each output, ``status`` and ``message``, one entry per point.

    Examples
    --------
    >>> from rotorbody.studies import evaluate, load
    >>> study = load({"study": {"analysis": "modes", "outputs": ["max_real"]},
    ...               "parameters": {"lock_number": 0.0},
    ...               "axes": {"interblade_stiffness": [0.0, 0.3]}})
    >>> points = [{"interblade_stiffness": 0.0}, {"interblade_stiffness": -1.0}]
    >>> out = evaluate(study, points, ())
    >>> out["status"].tolist(), out["message"][1]
    ([0, 1], 'ParameterError: parameter interblade_stiffness=-1.0 is invalid: ...')
    """
    from rotorbody.analysis import modes_many

    batched = _batched_max_real(study, points)
    if batched is not None:
        return batched
    count, width = len(points), len(labels)
    out: dict[str, np.ndarray] = {
        name: np.full((count, width) if name in MODE_OUTPUTS else count, np.nan)
        for name in study.outputs
    }
    status = np.full(count, COMPUTED, dtype=np.int8)
    message = np.full(count, "", dtype=object)
    base = study.base
    failures = (ParameterError, ValueError, ConvergenceError, ArithmeticError)
    valid: list[tuple[int, RotorBodyParameters]] = []
    previous = None  # the last trim: the next point's start (continuation)
    for k, values in enumerate(points):
        try:
            params = RotorBodyParameters.from_mapping(values, base)
            if study.analysis == "modes":
                valid.append((k, params))
                continue
            outputs, previous = _point_outputs(study, params, previous)
            for name, value in outputs.items():
                if name in out:
                    out[name][k] = value
        except failures as error:
            status[k], message[k] = FAILED, f"{type(error).__name__}: {error}"
    found = modes_many([p for _, p in valid], study.condition, method=study.method)
    for (k, _), result in zip(valid, found, strict=True):
        if isinstance(result, Exception):
            status[k], message[k] = FAILED, f"{type(result).__name__}: {result}"
            continue
        by_label = {m.label: m for m in result.modes}
        for name, array in out.items():
            if name == "max_real":
                array[k] = result.max_real
                continue
            for j, label in enumerate(labels):
                if label in by_label:
                    array[k, j] = getattr(by_label[label], name)
    out["status"], out["message"] = status, message
    return out


def _point_outputs(study: Study, params: RotorBodyParameters, previous) -> tuple[dict, Any]:
    """The trim's or the loads' outputs at one point, and its trim: the trim starts from
    ``previous``, the last point's (continuation), where that is a trim of the same problem."""
    from rotorbody.analysis import from_neighbour, loads, trim

    if study.analysis == "limit_cycles":
        return limit_cycle_outputs(params), None
    if study.analysis == "trim":
        result = from_neighbour(lambda start: trim(params, study.condition, start=start), previous)
        controls = result.controls
        outputs = {
            "collective": controls.collective,
            "cos_cyclic": controls.cos_cyclic,
            "sin_cyclic": controls.sin_cyclic,
            "pitch_attitude": result.attitude[0],
            "roll_attitude": result.attitude[1],
        }
        return outputs, result
    flight = from_neighbour(lambda start: loads(params, start=start), previous)
    out = {}
    for name in ("flap_root_moment", "lag_root_moment", "interblade_force"):
        series = np.asarray(getattr(flight, name), dtype=float)
        out[f"{name}_mean"] = float(series.mean())
        out[f"{name}_amplitude"] = float(0.5 * (series.max() - series.min()))
    return out, flight.trim


def batchable(study: Study) -> bool:
    """Whether a study's chunks can be batched MBC analyses (:func:`_batched_max_real`; each
    chunk still checks its points)."""
    return (
        study.analysis == "modes"
        and study.outputs == ("max_real",)
        and study.method != "floquet"
        and study.condition in ("clamped", "ground", "hub")
        and study.base.lock_number == 0.0
        and "lock_number" not in study.names
    )


def _batched_max_real(study: Study, points: list[dict]) -> dict[str, np.ndarray] | None:
    """``max_real`` in vacuo of a chunk's points from one batched MBC analysis
    (:func:`rotorbody.stability.stability_map.max_real_many`), where it applies: the only output, in
    vacuo, isotropic, one Nb (>= 3 with body motion), MBC allowed; else None (point by
    point). Equal to :func:`rotorbody.analysis.modes`'s ``max_real`` to round-off."""
    from rotorbody.model.system import RotorBodySystem
    from rotorbody.stability.stability_map import max_real_many

    if not batchable(study):
        return None
    count = len(points)
    status = np.full(count, COMPUTED, dtype=np.int8)
    message = np.full(count, "", dtype=object)
    params: list[RotorBodyParameters | None] = []
    base = study.base
    for k, values in enumerate(points):
        try:
            params.append(RotorBodyParameters.from_mapping(values, base))
        except (ParameterError, ValueError) as error:
            params.append(None)
            status[k], message[k] = FAILED, f"{type(error).__name__}: {error}"
    valid = [p for p in params if p is not None]
    if not valid:
        return None
    first = valid[0]
    if any(
        p.lock_number != 0.0 or not p.is_isotropic or p.n_blades != first.n_blades for p in valid
    ):
        return None
    if first.n_blades < 3 and study.condition != "clamped":
        return None
    found = max_real_many(RotorBodySystem(first, study.condition), valid)
    out = np.full(count, np.nan)
    out[[k for k, p in enumerate(params) if p is not None]] = found
    return {"max_real": out, "status": status, "message": message}


BRANCH_SPAN = 4.0
"""The limit cycles' branch in zeta_IB spans [zeta / 4, 4 zeta] about the point's zeta."""
BRANCH_POINTS = 60
BRANCH_RATE = 0.1
"""The branch ends past this element rate (per Omega R): cycles larger are not looked for."""


def limit_cycle_outputs(params: RotorBodyParameters, mode: str = "lag regressive") -> dict:
    """The limit cycles of the mode at the point: ``limit_cycle_lag``, ``threshold_lag`` and
    ``cycle_count`` (:data:`rotorbody.studies.spec.LIMIT_CYCLE_OUTPUTS`).

    The branch by harmonic balance in zeta_IB over [zeta / 4, 4 zeta] about the point's
    ``interblade_damping``, from the mode's Hopf point
    (:func:`rotorbody.dynamics.branches.harmonic_balance_branch`, 60 points, up to an element
    rate of 0.1), and its cycles at the point's zeta
    (:func:`~rotorbody.dynamics.branches.harmonic_balance_cycles`). Where the mode is stable
    over the whole span there is no Hopf point and no cycle on it: zero cycles, the zero state
    stable. Cycles off that branch (an isolated branch) are not found.

    Parameters
    ----------
    params : RotorBodyParameters
        The point: an isotropic rotor on the isotropic hub, in vacuo, ``interblade_damping``
        > 0.
    mode : str
        The MBC label of the mode whose branch it is.

    Returns
    -------
    dict
        ``limit_cycle_lag``: the largest blade lag angle on the largest stable cycle (0 where
        there is none); ``threshold_lag``: on the smallest unstable cycle where the zero
        state is stable (the disturbance a gust must exceed; 0 where the zero state is
        unstable, inf where nothing is unstable); ``cycle_count``.

    Raises
    ------
    ParameterError
        A point that is not in vacuo, not isotropic, or with zeta_IB = 0; the mode unstable
        over the whole span (no Hopf point to start from).
    ConvergenceError
        The balance or the continuation did not converge; or the branch ended (its span,
        its largest element rate, its points) with the zero state unstable and no stable
        cycle at the point, or after all its points: the answer is beyond what it computed.

    Examples
    --------
    >>> from rotorbody.model.params import RotorBodyParameters
    >>> from rotorbody.studies.evaluation import limit_cycle_outputs
    >>> far = RotorBodyParameters(  # above the band: no Hopf point, no cycle
    ...     lock_number=0.0, interblade_stiffness=0.9, interblade_damping=0.01
    ... )
    >>> limit_cycle_outputs(far)
    {'limit_cycle_lag': 0.0, 'threshold_lag': inf, 'cycle_count': 0}
    """
    from rotorbody.analysis import modes
    from rotorbody.dynamics.branches import harmonic_balance_branch, harmonic_balance_cycles

    zeta = params.interblade_damping
    if not zeta > 0.0:
        raise ParameterError(
            "interblade_damping", zeta, "> 0 (the branch is continued in it about the point)"
        )
    low, high = zeta / BRANCH_SPAN, zeta * BRANCH_SPAN
    growth = [
        modes(params.replace(interblade_damping=z), "hub")[mode].real for z in (low, zeta, high)
    ]
    if max(growth[0], growth[2]) < 0.0:
        if growth[1] > 0.0:
            raise ParameterError(
                "interblade_damping",
                zeta,
                f"a point whose {mode} mode changes stability once in [{low:g}, {high:g}] "
                f"(stable at the ends, unstable at the point: two Hopf points)",
            )
        return {"limit_cycle_lag": 0.0, "threshold_lag": math.inf, "cycle_count": 0}
    if min(growth[0], growth[2]) > 0.0:
        raise ParameterError(
            "interblade_damping",
            zeta,
            f"a point whose {mode} mode is stable somewhere in [{low:g}, {high:g}] (growth "
            f"{growth[0]:.2e} and {growth[2]:.2e} per rev at the ends: no Hopf point)",
        )
    branch = harmonic_balance_branch(
        params, "interblade_damping", low, high, points=BRANCH_POINTS, max_amplitude=BRANCH_RATE
    )
    span = np.r_[branch.hopf, branch.values]
    inside = branch.values.size > 0 and span.min() <= zeta <= span.max()
    cycles = harmonic_balance_cycles(params, branch, zeta) if inside else ()
    stable = [c.lag_amplitude for c in cycles if c.stable]
    unstable = [c.lag_amplitude for c in cycles if not c.stable]
    if branch.values.size >= BRANCH_POINTS or (growth[1] > 0.0 and not stable):
        # the branch used all its points, or the zero state is unstable with no stable cycle
        # on what was computed: the answer lies beyond it, not 0
        last = f"zeta_IB = {branch.values[-1]:.6g}" if branch.values.size else "its Hopf point"
        raise ConvergenceError(
            f"limit cycles at interblade_damping={zeta:g}: the branch from the Hopf point "
            f"({branch.values.size} cycles in [{low:g}, {high:g}], element rates up to "
            f"{BRANCH_RATE:g}) ended at {last} without "
            + ("reaching the point's answer" if stable or unstable else "a stable cycle there"),
            "the cycle is larger than the branch went, or beyond the span",
        )
    threshold = 0.0 if growth[1] > 0.0 else (min(unstable) if unstable else math.inf)
    return {
        "limit_cycle_lag": max(stable) if stable else 0.0,
        "threshold_lag": threshold,
        "cycle_count": len(cycles),
    }
