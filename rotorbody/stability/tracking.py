"""Mode tracking along a parameter sweep: each mode keeps its label through crossings and veerings.

Labelling every point of a sweep by content alone (:mod:`rotorbody.stability.modes`) makes a label
jump between eigenvalue branches where two modes mix (a veering, or the coalescence of ground
resonance), so a damping-versus-parameter curve would splice two modes. Here the labels of the
first point are kept and carried from point to point by continuation: modes i of point k - 1
and j of point k are paired by a minimum-cost assignment (Hungarian algorithm) on::

    cost_ij = (1 - MAC_ij) + |s_j - s_i^pred| / delta

with the modal assurance criterion on the energy-weighted multiblade shapes,
``MAC_ij = |v_i^H W v_j|^2 / ((v_i^H W v_i) (v_j^H W v_j))`` (Allemang & Brown, "A correlation
coefficient for modal vector analysis", 1st IMAC, 1982), the eigenvalue predicted by linear
extrapolation from the two previous points, and delta the typical eigenvalue change per step
(twice the median over modes of the last step's change, at least 1e-3 per rev, scaled by the
ratio of the steps; 0.05 per rev at the first step). Shapes change smoothly along a branch, so
MAC tells crossing modes apart; eigenvalues move continuously, so the predictor follows a
branch through a veering or an exceptional point where the shapes become equal.

Step refinement: where the pairing is ambiguous (a branch's second-best partner costs less than
:data:`AMBIGUOUS` more than its partner, e.g. where a lag regressive pair's fixed-frame
frequency nears 0 beside the free body's real roots), and the caller can compute modes between
the points (``modes_at``), the step is halved and the branches are followed through the middle,
up to :data:`REFINEMENTS` times. A repeated root (equal eigenvalues and shapes) is not
ambiguous: its branches are interchangeable.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from rotorbody.stability.labels import AGREEMENT, plain
from rotorbody.stability.modes import ModeSet

AMBIGUOUS = 0.3
"""A pairing whose second-best partner costs less than this more than the best is ambiguous."""
REFINEMENTS = 6
"""The most halvings of one ambiguous step (the quick report's 0.2 down to 0.003)."""


@dataclass(frozen=True)
class TrackedModes:
    """Modes followed along a sweep.

    Attributes
    ----------
    parameter : str
        Name of the swept parameter.
    values : ndarray, (points,)
        Its values.
    labels : tuple of str
        The tracked labels: those of the first point, then their conjugate branches ``X'``.
    eigenvalues : ndarray, (points, modes)
        Column j follows ``labels[j]``: characteristic exponent s, per rev (Im s >= 0 at the
        first point for the unprimed labels; a branch may become real, overdamped).
    content_labels : ndarray of str, (points, modes)
        The label each point's own labelling gives the same eigenvalue.
    contents : ndarray of dict, (points, modes)
        That mode's content by label (:mod:`rotorbody.stability.labels`).
    real_solutions : ndarray of bool, (points, modes)
        Whether the branch is a real root there (an overdamped pair's, or a real Floquet
        multiplier's) rather than one of an oscillating pair.
    """

    parameter: str
    values: np.ndarray
    labels: tuple[str, ...]
    eigenvalues: np.ndarray
    content_labels: np.ndarray
    contents: np.ndarray
    real_solutions: np.ndarray

    def identified(self, label: str) -> np.ndarray:
        """Where the branch is the mode its label names (bool per point): its content agrees
        with the label (:func:`rotorbody.stability.labels.agrees`: the label's share at least
        :data:`rotorbody.stability.labels.AGREEMENT` of the dominant one), and it is of the kind it
        is at the first point, an oscillating pair's root or a real root. Where a pair meets on the
        real axis (it becomes two real roots, or two real roots become a pair) continuity no
        longer says which root continues the mode: those points are not identified."""
        column = self._column(label)
        name = plain(label.rstrip("'"))
        agree = np.array([_agrees(name, c) for c in self.contents[:, column]])
        kind = self.real_solutions[:, column] == self.real_solutions[0, column]
        return agree & kind

    def real(self, label: str) -> np.ndarray:
        """Re s along the sweep for one tracked mode (> 0 unstable).

        Where the branch and its partner ``label'`` are both real (the pair has become
        overdamped, as where a fixed-frame frequency passes 0), the mode's Re s is the larger
        of the two: the less stable root, as a complex pair's common real part is.
        """
        branch = self.eigenvalues[:, self._column(label)]
        partner = label + "'"
        if partner not in self.labels:
            return branch.real
        other = self.eigenvalues[:, self._column(partner)]
        tolerance = 1e-9 * np.maximum(np.abs(branch), 1.0)
        both_real = (np.abs(branch.imag) < tolerance) & (np.abs(other.imag) < tolerance)
        return np.where(both_real, np.maximum(branch.real, other.real), branch.real)

    def frequency(self, label: str) -> np.ndarray:
        """Fixed-frame frequency ``|Im s|`` along the sweep for one tracked mode."""
        return np.abs(self.eigenvalues[:, self._column(label)].imag)

    def _column(self, label: str) -> int:
        try:
            return self.labels.index(label)
        except ValueError:
            raise KeyError(f"no tracked mode {label!r}: have {', '.join(self.labels)}") from None


def _mac(a: np.ndarray, b: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """MAC matrix between the columns of a and b (shapes, coordinate-major)."""
    wa = weights[:, None] * a
    cross = np.abs(wa.conj().T @ b) ** 2
    norms = np.real(np.sum(a.conj() * wa, axis=0))[:, None] * np.real(
        np.sum(b.conj() * (weights[:, None] * b), axis=0)
    )
    return cross / np.where(norms > 0, norms, 1.0)


def exponent_count(modes: ModeSet) -> int:
    """The exponents a ModeSet stands for, conjugates included (the branches :func:`track`
    follows): two per oscillating mode, one per real solution."""
    return sum(1 if m.real_solution else 2 for m in modes.modes)


def _agrees(label: str, content: dict) -> bool:
    """:func:`rotorbody.stability.labels.agrees` on a Mode's content dict."""
    if not content:
        return True
    return content.get(label, 0.0) >= AGREEMENT * max(content.values())


def _branches(modes: ModeSet):
    """Every eigenvalue of a ModeSet, conjugates included, with unique names.

    A ModeSet lists one exponent per conjugate pair; a sweep can turn a pair into two real
    exponents (a mode becoming overdamped), so the tracker follows all 2n eigenvalues, whose
    number never changes. The conjugate of mode ``X`` (and a real pair's second root) is
    named ``X'``.
    """
    values, shapes, names, modes_of = [], [], [], []

    def add(value, shape, name, mode):
        while name in names:
            name += "'"
        values.append(value)
        shapes.append(shape)
        names.append(name)
        modes_of.append(mode)

    for m in modes.modes:
        add(m.eigenvalue, m.shape, m.label, m)
    for m in modes.modes:
        if not m.real_solution:
            add(m.eigenvalue.conjugate(), m.shape.conj(), m.label + "'", m)
    return np.array(values), np.column_stack(shapes), names, modes_of


def track(
    mode_sets: Sequence[ModeSet],
    values: Sequence[float] | np.ndarray,
    parameter: str = "",
    modes_at: Callable[[float], ModeSet] | None = None,
    refinements: int = REFINEMENTS,
    finest: float = 0.0,
) -> TrackedModes:
    """Follow the modes of a sweep (one ModeSet per parameter value, same configuration family).

    Parameters
    ----------
    mode_sets : sequence of ModeSet
        The modes at each point, in sweep order (small steps: a crossing needs a few points).
    values : sequence of float
        The swept parameter's values.
    parameter : str
        Its name, for plots and reports.
    modes_at : callable, optional
        ``modes_at(value) -> ModeSet`` (or None where it cannot) at any value between two
        points. Given, a step whose pairing is ambiguous (some branch's second-best match
        within :data:`AMBIGUOUS` of its best, module docstring) is halved, up to
        ``refinements`` times, and the branches are followed through the intermediate points
        (which are not returned).
    refinements : int
        The most halvings of one step.
    finest : float
        No halving makes a step narrower than this (a caller tracking again over values that
        include earlier halvings stops where it stopped before).
    """
    if len(mode_sets) != len(values) or not mode_sets:
        raise ValueError(
            f"mode_sets and values must be non-empty and of equal length, "
            f"got {len(mode_sets)} and {len(values)}"
        )
    branches = [_branches(m) for m in mode_sets]
    labels = tuple(branches[0][2])
    count = len(labels)
    points = len(mode_sets)
    eigen = np.empty((points, count), dtype=complex)
    content = np.empty((points, count), dtype=object)
    contents = np.empty((points, count), dtype=object)
    real_solutions = np.empty((points, count), dtype=bool)
    state = _State(float(values[0]), branches[0][0], branches[0][1])
    state.period = _period(mode_sets[0])
    for k in range(points):
        new_values, new_shapes, names, modes_of = branches[k]
        if new_values.size != count:
            raise ValueError(
                f"point {k} has {new_values.size} eigenvalues, the first {count}: a sweep must "
                "keep the configuration's degrees of freedom"
            )
        if k == 0:
            order = np.arange(count)
        else:
            refine = (modes_at, refinements, finest)
            order = _advance(state, float(values[k]), mode_sets[k], branches[k], refine)
        eigen[k] = state.eigenvalues if k else new_values
        content[k] = [names[j] for j in order]
        contents[k] = [modes_of[j].content for j in order]
        real_solutions[k] = [modes_of[j].real_solution for j in order]
    return TrackedModes(
        parameter,
        np.asarray(values, dtype=float),
        labels,
        eigen,
        content,
        contents,
        real_solutions,
    )


def _period(modes: ModeSet) -> float | None:
    """The frequency (per rev) modulo which a Floquet set's exponents are known (its
    identification may take another harmonic at the next point), None for MBC."""
    return modes.parameters.rotor_speed if modes.method == "floquet" else None


@dataclass
class _State:
    """Where the tracker stands: the last value, the branches' eigenvalues and shapes there
    (in the tracked order), and the point before (value and eigenvalues, for the predictor)."""

    value: float
    eigenvalues: np.ndarray
    shapes: np.ndarray
    previous: tuple[float, np.ndarray] | None = None
    period: float | None = None  # Floquet: exponents known modulo i * period


def _advance(state: _State, value, modes, branch, refine) -> np.ndarray:
    """Pair the branches at ``value`` with the state's, halving an ambiguous step (recursively);
    move the state there and return the order of ``branch``'s eigenvalues."""
    new_values, new_shapes = branch[0], branch[1]
    order, margin, new_values = _pairing(state, value, new_values, new_shapes, modes.weights)
    modes_at, refinements, finest = refine
    wide = abs(value - state.value) > 2.0 * finest
    if margin < AMBIGUOUS and refinements > 0 and modes_at is not None and wide:
        middle = 0.5 * (state.value + value)
        inner = modes_at(middle)
        inner_branches = None if inner is None else _branches(inner)
        if inner_branches is not None and inner_branches[0].size != state.eigenvalues.size:
            inner_branches = None  # another count of exponents there: not a point of this sweep
        if inner_branches is not None:  # None: the modes there cannot be used, the step stays
            deeper = (modes_at, refinements - 1, finest)
            _advance(state, middle, inner, inner_branches, deeper)
            return _advance(state, value, modes, branch, deeper)
    state.previous = (state.value, state.eigenvalues)
    state.value, state.eigenvalues, state.shapes = value, new_values[order], new_shapes[:, order]
    return order


def _pairing(state: _State, value, new_values, new_shapes, weights):
    """The minimum-cost pairing (module docstring), its margin (the least, over branches, of
    the cost of its second-best partner less that of its partner, not counting partners
    interchangeable with it: equal eigenvalue and shape, a repeated root) and the new
    eigenvalues in their own order, a Floquet set's each moved by the multiple of
    ``i * period`` that puts it nearest the branch it continues (the frequency fixed by
    continuity, not by the point's own harmonic identification)."""
    if weights is None:
        weights = np.ones(state.shapes.shape[0])
    last = state.eigenvalues
    if state.previous is None:
        predicted, delta = last, 0.05
    else:
        before_value, before = state.previous
        ratio = (value - state.value) / (state.value - before_value)
        predicted = last + (last - before) * ratio
        delta = max(2.0 * float(np.median(np.abs(last - before))), 1e-3) * abs(ratio)
    gap = new_values[None, :] - predicted[:, None]
    if state.period is not None:  # the distance modulo i * period
        gap = gap - 1j * state.period * np.round(gap.imag / state.period)
    cost = 1.0 - _mac(state.shapes, new_shapes, weights) + np.abs(gap) / delta
    rows, cols = linear_sum_assignment(cost)
    order = cols[np.argsort(rows)]
    moved = new_values.copy()
    if state.period is not None:
        moved[order] = predicted + gap[np.arange(order.size), order]
    scale = max(float(np.abs(new_values).max()), 1.0)
    same = (np.abs(new_values[:, None] - new_values[None, :]) < 1e-7 * scale) & (
        _mac(new_shapes, new_shapes, weights) > 1.0 - 1e-6
    )
    chosen = cost[np.arange(order.size), order]
    alternatives = np.where(same[order], np.inf, cost)
    return order, float((alternatives.min(axis=1) - chosen).min()), moved


SPIKE = 2.0
"""A point stands out of its curve if it is off the line through its neighbours by more than
this many times the neighbours' own variation (:func:`spikes`)."""


def spikes(values: np.ndarray, curve: np.ndarray, multiple: float = SPIKE) -> np.ndarray:
    """Indices of the interior points that stand out of a sampled curve: a one-point spike.

    Point i is off the line through its neighbours by e_i = ``|y_i - y_lin(x_i)|``; the local
    variation is v_i, the largest change between the neighbours themselves (y_{i+1} - y_{i-1},
    y_{i-1} - y_{i-2}, y_{i+2} - y_{i+1}); the point stands out if e_i > multiple v_i + floor,
    with floor 1 % of the curve's range plus 1e-6. A smooth curve's extremum or a corner (two
    branches' maximum) is within ``multiple`` = 2 of its variation; a branch jump or a feature
    narrower than the grid is not.

    Parameters
    ----------
    values : ndarray, (points,)
        The sweep's parameter values, ascending.
    curve : ndarray, (points,)
        The sampled curve (real).
    multiple : float
        The allowed multiple of the local variation.
    """
    x = np.asarray(values, dtype=float)
    y = np.asarray(curve, dtype=float)
    n = y.size
    if n < 3:
        return np.array([], dtype=int)
    floor = 0.01 * float(np.ptp(y)) + 1e-6
    i = np.arange(1, n - 1)
    t = (x[i] - x[i - 1]) / (x[i + 1] - x[i - 1])
    off = np.abs(y[i] - (y[i - 1] + t * (y[i + 1] - y[i - 1])))
    variation = np.abs(y[i + 1] - y[i - 1])
    left = np.abs(np.diff(y))[np.maximum(i - 2, 0)]  # y_{i-1} - y_{i-2}
    left[i < 2] = 0.0
    right = np.abs(np.diff(y))[np.minimum(i + 1, n - 2)]  # y_{i+2} - y_{i+1}
    right[i + 2 > n - 1] = 0.0
    variation = np.maximum(variation, np.maximum(left, right))
    return i[off > multiple * variation + floor]
