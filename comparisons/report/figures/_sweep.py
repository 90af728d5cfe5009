"""Tracked, resolved sweeps for the report: one curve per mode, no branch jumps, no lone points.

A :class:`Sweep` computes the modes at every value of a parameter (on the Dask workers,
:func:`comparisons.report.figures._parallel.parallel_map`) and follows them with
:func:`analytic.tracking.track`, halving a step where the pairing is ambiguous; the values it
computed in between join the sweep. It then resolves the curves: where a point of a mode's
Re s or frequency deviates from its neighbours by more than :data:`analytic.tracking.SPIKE`
times their own variation (:func:`analytic.tracking.spikes`: a feature narrower than the
grid, e.g. the lag regressive mode meeting the free body's roll root where its fixed-frame
frequency nears 0, Fig. 14), the two half steps beside it are computed, up to
:data:`PASSES` times. The sweep's values are therefore not evenly spaced; :func:`align` gives
several sweeps of one figure the same values.

A value where the modes cannot be computed (a propulsive trim that does not converge: near a
cyclic lag frequency of 1/rev the lag response to the 1P forcing is resonant and the trim
fails) is not part of the sweep: it is kept in :attr:`Sweep.failures` with its error, which the
figure writes into its data, and a step next to it is not halved.

Names are given at an anchor inside the range (omega_h = 1 by default) and carried both ways:
at omega_h = 0 the baseline is in ground resonance (lag regressive and body pitch coalesced,
their eigenvectors nearly parallel), so names given there are ambiguous. Where the lag
regressive branch and a body branch coalesce into an instability (frequencies within 10 %,
one of them unstable), the unstable one is called lag regressive: the labelling rule of
CONVENTIONS.md (the rotor label to the less stable of modes sharing their content), and the
paper's naming of the ground-resonance mode.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence

import numpy as np

from analytic.errors import ConvergenceError
from analytic.labels import plain
from analytic.modes import ModeSet
from analytic.tracking import REFINEMENTS, TrackedModes, exponent_count, spikes, track
from comparisons.report.figures._parallel import parallel_map, workers

PASSES = 6
"""The most resolution passes (each halves the steps beside every lone point: 1/64 of a step)."""

CHUNK = 6
"""The most values of one batched task (``many``): a batch of 6 trims costs about twice one,
and several tasks per worker keep both busy when one chunk holds slow (failing) points."""

_ROTOR, _BODIES = "lag regressive", ("body pitch", "body roll")


class Sweep:
    """The modes of ``function(value)`` over ``values``, tracked from ``anchor`` and resolved.

    Parameters
    ----------
    function : callable
        ``function(value) -> ModeSet``; picklable (a module-level function or a
        ``functools.partial`` of one) to run on the workers.
    values : sequence of float
        The sweep's first values (more are added where needed).
    what : str
        Names the work on the progress line.
    anchor : float
        Where the tracked names are given.
    labels : sequence of str, optional
        The modes whose curves are resolved (default every mode of the anchor's set).
    many : callable, optional
        ``many(values) -> list`` of ModeSet or exception, the same modes for many values at
        once (a batched analysis, e.g. :func:`analytic.stability.modes_many`); the values
        are then split into contiguous chunks of at most :data:`CHUNK`, at least one per
        worker. The tracker's half steps use ``function``.
    """

    def __init__(
        self,
        function: Callable[[float], ModeSet],
        values: Sequence[float],
        what: str = "sweep",
        anchor: float = 1.0,
        labels: Sequence[str] | None = None,
        many: Callable[[Sequence[float]], list] | None = None,
    ) -> None:
        self._function, self._what, self._anchor = function, what, anchor
        self._many = many
        self._sets: dict[float, ModeSet] = {}
        self.failures: dict[float, str] = {}
        """Values whose modes could not be computed, with the error's message."""
        first = np.sort(np.asarray(values, dtype=float))
        step = float(np.diff(first).min()) if first.size > 1 else 1.0
        self._finest = step / 2**REFINEMENTS  # the tracker halves a step of the first grid
        self._add(values)  # at most REFINEMENTS times, and no later step below that
        self._labels = tuple(labels) if labels is not None else None
        self.resolve()

    @property
    def values(self) -> np.ndarray:
        """The parameter's values, ascending (the first ones and those added)."""
        return np.array(sorted(self._sets))

    def extend(self, values: Iterable[float]) -> None:
        """Compute the modes at more values too and track again."""
        self._add(values)

    def resolve(self, passes: int = PASSES) -> None:
        """Add the half steps beside every lone point of a resolved curve (module docstring)."""
        for _ in range(passes):
            x = self.values
            lone = set()
            for label in self._labels or self._up.labels:
                if label.endswith("'"):
                    continue
                both = self._values(label)  # frequency + 1j * real, computed once
                for curve in (both.imag, both.real):
                    lone.update(int(i) for i in spikes(x, curve))
            if not lone:
                return
            self._add([0.5 * (x[i] + x[j]) for i in lone for j in (i - 1, i + 1)])

    def frequency(self, label: str) -> np.ndarray:
        """Fixed-frame frequency |Im s| of a tracked mode along :attr:`values`, per rev."""
        return self._values(label).real

    def real(self, label: str) -> np.ndarray:
        """Re s of a tracked mode along :attr:`values`, per rev (> 0 unstable)."""
        return self._values(label).imag

    def _add(self, values: Iterable[float]) -> None:
        new = sorted({float(v) for v in values} - set(self._sets) - set(self.failures))
        if new:
            for value, result in zip(new, self._compute(new), strict=True):
                if isinstance(result, str):
                    self.failures[value] = result
                else:
                    self._sets[value] = result
        self._drop_other_counts()
        self._between: dict[float, ModeSet] = {}
        self._track(self._modes_between)
        if self._between:  # the half steps the tracker computed join the sweep
            self._sets.update(self._between)
            self._drop_other_counts()
            self._track(None)  # the same pairings, now between the sweep's own points

    def _compute(self, values: list[float]) -> list:
        """The modes (or error messages) at ``values``: one task per value, or with ``many``
        one task per contiguous chunk."""
        if self._many is None or len(values) == 1:
            return parallel_map(_attempt, [(self._function, v) for v in values], self._what)
        count = max(min(workers(), len(values)), -(-len(values) // CHUNK))
        chunks = np.array_split(np.asarray(values), count)
        tasks = [(self._many, [float(v) for v in chunk]) for chunk in chunks]
        results = parallel_map(_attempt_many, tasks, f"{self._what} (batches)")
        return [r for chunk in results for r in chunk]

    def _drop_other_counts(self) -> None:
        """Leave out the values whose analysis gives another number of exponents than most
        (a Floquet multiplier on the real axis counted once where its neighbours' pair counts
        twice): the tracker follows a fixed set of branches."""
        counts = {v: exponent_count(m) for v, m in self._sets.items()}
        if len(set(counts.values())) <= 1:
            return
        usual = max(set(counts.values()), key=list(counts.values()).count)
        for value, count in counts.items():
            if count != usual:
                del self._sets[value]
                self.failures[value] = (
                    f"the analysis gives {count} exponents (with conjugates) where the sweep has "
                    f"{usual}"
                )

    def keep(self, values: Iterable[float]) -> None:
        """Drop every value not in ``values`` and track again."""
        wanted = {float(v) for v in values}
        self._sets = {v: m for v, m in self._sets.items() if v in wanted}
        self._track(None)

    def _modes_between(self, value: float) -> ModeSet | None:
        value = float(value)
        if value in self.failures:
            return None
        if value not in self._between:
            result = _attempt(self._function, value)
            if isinstance(result, str):
                self.failures[value] = result
                return None
            self._between[value] = result
        return self._between[value]

    def _track(self, modes_at) -> None:
        x = self.values
        sets = [self._sets[v] for v in x]
        k = int(np.argmin(np.abs(x - self._anchor)))
        name, finest = self._what, self._finest
        self._up: TrackedModes = track(sets[k:], x[k:], name, modes_at=modes_at, finest=finest)
        self._down = track(sets[k::-1], x[k::-1], name, modes_at=modes_at, finest=finest)

    def content(self, label: str) -> np.ndarray:
        """The dominant content's label of a tracked branch along :attr:`values` (where it is
        not ``label``, the branch has veered into another mode's character)."""
        column = self._up.labels.index(label)
        up, down = self._up.content_labels[:, column], self._down.content_labels[:, column]
        return np.array([plain(c.rstrip("'")) for c in np.concatenate([down[::-1][:-1], up])])

    def _raw(self, label: str) -> np.ndarray:
        """frequency + 1j * real of a tracked branch, the two directions joined."""
        up = self._up.frequency(label) + 1j * self._up.real(label)
        down = self._down.frequency(label) + 1j * self._down.real(label)
        return np.concatenate([down[::-1][:-1], up])

    def _values(self, label: str) -> np.ndarray:
        """frequency + 1j * real of a label's branch, after the coalescence rule."""
        if label != _ROTOR and label not in _BODIES:
            return self._raw(label)
        lag = self._raw(_ROTOR)
        others = {b: self._raw(b) for b in _BODIES if b in self._up.labels}
        for values in others.values():
            close = np.abs(lag.real - values.real) < 0.1 * np.maximum(lag.real, 1e-3)
            swap = close & (values.imag > lag.imag) & (values.imag > 0.0)
            lag[swap], values[swap] = values[swap], lag[swap].copy()
        return lag if label == _ROTOR else others[label]


def align(sweeps: Sequence[Sweep], rounds: int = 3) -> np.ndarray:
    """Give every sweep the same values: the union of theirs less any value where one of them
    failed (each extended and resolved again); returns the common values."""
    for last in [False] * rounds + [True]:
        failed = set().union(*(set(s.failures) for s in sweeps))
        union = set().union(*(set(s.values) for s in sweeps)) - failed
        if all(set(s.values) == union for s in sweeps):
            return np.array(sorted(union))
        for s in sweeps:
            s.extend(union)
            if last:  # no more resolving: what every sweep has in the end
                continue
            s.keep(union)
            s.resolve()
    common = set.intersection(*(set(s.values) for s in sweeps))
    for s in sweeps:
        s.keep(common)
    return np.array(sorted(common))


def failures(sweeps: Sequence[Sweep]) -> str:
    """The sweeps' failed values and errors, one line each (for a dataset's attributes)."""
    lines = {f"{value:.6g}: {message}" for s in sweeps for value, message in s.failures.items()}
    return "\n".join(sorted(lines))


def _attempt_many(many: Callable, values: list[float]) -> list[ModeSet | str]:
    """``many(values)`` with each failure as its message (as :func:`_attempt`)."""
    return [f"{type(r).__name__}: {r}" if isinstance(r, Exception) else r for r in many(values)]


def _attempt(function: Callable[[float], ModeSet], value: float) -> ModeSet | str:
    """``function(value)``, or the message of the error that stops it (a trim that does not
    converge, ConvergenceError; or one that has no solution, ValueError)."""
    try:
        return function(value)
    except (ConvergenceError, ValueError) as error:
        return f"{type(error).__name__}: {error}"


def local_maxima(curve: np.ndarray, prominence: float = 0.05) -> int:
    """How many local maxima a curve has that rise by more than ``prominence`` times its
    range above the lower of the minima on either side (scipy.signal.find_peaks): a dip in
    damping that a refined grid or one point fewer does not add or remove."""
    from scipy.signal import find_peaks

    y = np.asarray(curve, dtype=float)
    peaks, _ = find_peaks(y, prominence=prominence * float(np.ptp(y)) + 1e-12)
    return int(peaks.size)
