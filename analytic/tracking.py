"""Mode tracking along a parameter sweep: each mode keeps its label through crossings and veerings.

Labelling every point of a sweep by content alone (:mod:`analytic.modes`) makes a label jump
between eigenvalue branches where two modes mix (a veering, or the coalescence of ground
resonance), so a damping-versus-parameter curve would splice two modes. Here the labels of the
first point are kept and carried from point to point by continuation: modes i of point k - 1
and j of point k are paired by a minimum-cost assignment (Hungarian algorithm) on

    cost_ij = (1 - MAC_ij) + |s_j - s_i^pred| / delta

with the modal assurance criterion on the energy-weighted multiblade shapes,
``MAC_ij = |v_i^H W v_j|^2 / ((v_i^H W v_i) (v_j^H W v_j))`` (Allemang & Brown, "A correlation
coefficient for modal vector analysis", 1st IMAC, 1982), the eigenvalue predicted by linear
extrapolation from the two previous points, and delta the typical eigenvalue change per step
(twice the median over modes of the last step's change, at least 1e-3 per rev; 0.05 per rev at
the first step). Shapes change smoothly along a branch, so MAC tells crossing modes apart;
eigenvalues move continuously, so the predictor follows a branch through a veering or an
exceptional point where the shapes become equal.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from analytic.modes import ModeSet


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
        The label the content alone would give the same eigenvalue at each point.
    """

    parameter: str
    values: np.ndarray
    labels: tuple[str, ...]
    eigenvalues: np.ndarray
    content_labels: np.ndarray

    def real(self, label: str) -> np.ndarray:
        """Re s along the sweep for one tracked mode (> 0 unstable)."""
        return self.eigenvalues[:, self._column(label)].real

    def frequency(self, label: str) -> np.ndarray:
        """Fixed-frame frequency |Im s| along the sweep for one tracked mode."""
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


def _branches(modes: ModeSet):
    """Every eigenvalue of a ModeSet, conjugates included, with unique names.

    A ModeSet lists one exponent per conjugate pair; a sweep can turn a pair into two real
    exponents (a mode becoming overdamped), so the tracker follows all 2n eigenvalues, whose
    number never changes. The conjugate of mode ``X`` (and a real pair's second root) is
    named ``X'``.
    """
    values, shapes, names = [], [], []

    def add(value, shape, name):
        while name in names:
            name += "'"
        values.append(value)
        shapes.append(shape)
        names.append(name)

    for m in modes.modes:
        add(m.eigenvalue, m.shape, m.label)
    for m in modes.modes:
        if not m.real_solution:
            add(m.eigenvalue.conjugate(), m.shape.conj(), m.label + "'")
    return np.array(values), np.column_stack(shapes), names


def track(
    mode_sets: Sequence[ModeSet], values: Sequence[float], parameter: str = ""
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
    """
    if len(mode_sets) != len(values) or not mode_sets:
        raise ValueError(
            f"mode_sets and values must be non-empty and of equal length, "
            f"got {len(mode_sets)} and {len(values)}"
        )
    branches = [_branches(m) for m in mode_sets]
    labels = tuple(branches[0][2])
    count = len(labels)
    eigen = np.empty((len(mode_sets), count), dtype=complex)
    content = np.empty((len(mode_sets), count), dtype=object)
    eigen[0], shapes, content[0] = branches[0][0], branches[0][1], labels
    for k in range(1, len(mode_sets)):
        new_values, new_shapes, names = branches[k]
        if new_values.size != count:
            raise ValueError(
                f"point {k} has {new_values.size} eigenvalues, the first {count}: a sweep must "
                "keep the configuration's degrees of freedom"
            )
        current = mode_sets[k]
        weights = current.weights if current.weights is not None else np.ones(shapes.shape[0])
        if k >= 2:
            step = np.abs(eigen[k - 1] - eigen[k - 2])
            predicted = eigen[k - 1] + (eigen[k - 1] - eigen[k - 2])
            delta = max(2.0 * float(np.median(step)), 1e-3)
        else:
            predicted, delta = eigen[0], 0.05
        cost = 1.0 - _mac(shapes, new_shapes, weights)
        cost = cost + np.abs(new_values[None, :] - predicted[:, None]) / delta
        rows, cols = linear_sum_assignment(cost)
        order = cols[np.argsort(rows)]
        eigen[k] = new_values[order]
        content[k] = [names[j] for j in order]
        shapes = new_shapes[:, order]
    return TrackedModes(parameter, np.asarray(values, dtype=float), labels, eigen, content)
