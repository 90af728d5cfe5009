"""Tracked, resolved sweeps for the report: one curve per mode, no branch jumps, no lone points.

A :class:`Sweep` computes the modes at every value of a parameter (on the Dask workers,
:func:`comparisons.report.figures._parallel.run_rounds`) and follows them with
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
from comparisons.report.figures._parallel import Rounds, run_rounds, workers

PASSES = 6
"""The most resolution passes (each halves the steps beside every lone point: 1/64 of a step)."""

CHUNK = 6
"""The most values of one batched task (``many``): along a chunk each trim continues from the
last (:func:`analytic.stability.modes_many`, about 60 % of a trim from the hover start), and
several tasks per worker keep both busy when one chunk holds slow (failing) points."""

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
    later : bool
        Make the sweep without computing it: :func:`together` then computes several such
        sweeps at once (the same values and numbers as one by one, in fewer and fuller
        rounds of tasks).
    """

    def __init__(
        self,
        function: Callable[[float], ModeSet],
        values: Sequence[float],
        what: str = "sweep",
        anchor: float = 1.0,
        labels: Sequence[str] | None = None,
        many: Callable[[Sequence[float]], list] | None = None,
        later: bool = False,
    ) -> None:
        self._function, self._what, self._anchor = function, what, anchor
        self._many = many
        self._sets: dict[float, ModeSet] = {}
        self.failures: dict[float, str] = {}
        """Values whose modes could not be computed, with the error's message."""
        self._half_steps: dict[float, ModeSet | str] = {}  # every half step computed
        first = np.sort(np.asarray(values, dtype=float))
        step = float(np.diff(first).min()) if first.size > 1 else 1.0
        self._finest = step / 2**REFINEMENTS  # the tracker halves a step of the first grid
        self._first = first  # at most REFINEMENTS times, and no later step below that
        self._labels = tuple(labels) if labels is not None else None
        if not later:
            together([self])

    def _starting(self) -> Rounds:
        yield from self._adding(self._first)
        yield from self._resolving(PASSES)

    @property
    def values(self) -> np.ndarray:
        """The parameter's values, ascending (the first ones and those added)."""
        return np.array(sorted(self._sets))

    def extend(self, values: Iterable[float]) -> None:
        """Compute the modes at more values too and track again."""
        run_rounds([self._adding(values)], self._what)

    def resolve(self, passes: int = PASSES) -> None:
        """Add the half steps beside every lone point of a resolved curve (module docstring)."""
        run_rounds([self._resolving(passes)], self._what)

    def _resolving(self, passes: int) -> Rounds:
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
            yield from self._adding([0.5 * (x[i] + x[j]) for i in lone for j in (i - 1, i + 1)])

    def frequency(self, label: str) -> np.ndarray:
        """Fixed-frame frequency |Im s| of a tracked mode along :attr:`values`, per rev."""
        return self._values(label).real

    def real(self, label: str) -> np.ndarray:
        """Re s of a tracked mode along :attr:`values`, per rev (> 0 unstable)."""
        return self._values(label).imag

    def _adding(self, values: Iterable[float]) -> Rounds:
        """Compute the modes at ``values`` (those not computed yet) and track again."""
        new = sorted({float(v) for v in values} - set(self._sets) - set(self.failures))
        if new:
            results = yield from self._computing(new)
            for value, result in zip(new, results, strict=True):
                if isinstance(result, str):
                    self.failures[value] = result
                else:
                    self._sets[value] = result
        self._drop_other_counts()
        between = yield from self._tracking_with_half_steps()
        if between:  # the half steps the tracker computed join the sweep
            self._sets.update(between)
            self._drop_other_counts()
            self._track(None)  # the same pairings, now between the sweep's own points

    def _tracking_with_half_steps(self) -> Rounds:
        """Track, computing the half steps the tracker asks for on the workers, and return
        those it used.

        A pass of the tracker that asks for a half step not computed yet notes it and goes
        on as if the modes there could not be used (the step stays); the noted half steps
        are one round of tasks (one each, on the workers) and the tracker runs again, until
        a pass asks for none that it lacks. That last pass is the serial tracker's own: the
        same half steps and the same pairings. Only the half steps it asked for join the
        sweep (and only their failures its :attr:`failures`); one that an earlier pass asked
        for and the last did not is kept aside for a later tracking that asks for it.
        """
        computed = self._half_steps  # kept: a later pass may ask for one again
        while True:
            asked: list[float] = []
            missing: set[float] = set()

            def modes_at(value: float, asked=asked, missing=missing) -> ModeSet | None:
                value = float(value)
                if value in self.failures:
                    return None
                asked.append(value)
                result = computed.get(value)
                if result is None:
                    missing.add(value)
                return result if isinstance(result, ModeSet) else None

            self._track(modes_at)
            if not missing:
                break
            new = sorted(missing)
            results = yield [(_attempt, self._function, v) for v in new]
            computed.update(zip(new, results, strict=True))
        between = {}
        for value in asked:
            result = computed[value]
            if isinstance(result, str):
                self.failures[value] = result
            else:
                between[value] = result
        return between

    def _computing(self, values: list[float]) -> Rounds:
        """The modes (or error messages) at ``values``: one task per value, or with ``many``
        one task per contiguous chunk."""
        if self._many is None or len(values) == 1:
            return (yield [(_attempt, self._function, v) for v in values])
        count = max(min(workers(), len(values)), -(-len(values) // CHUNK))
        chunks = np.array_split(np.asarray(values), count)
        results = yield [(_attempt_many, self._many, [float(v) for v in c]) for c in chunks]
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


def together(sweeps: Sequence[Sweep]) -> None:
    """Compute sweeps made with ``later=True``, all at once: each sweep's rounds of work (the
    first values, the tracker's half steps, the resolution passes) go to the workers as soon
    as its own last round is done (:func:`run_rounds`), so one sweep's few or slow points do
    not leave them idle. Each sweep computes exactly what it would alone."""
    run_rounds([s._starting() for s in sweeps], _label(sweeps))


def align(sweeps: Sequence[Sweep], rounds: int = 3) -> np.ndarray:
    """Give every sweep the same values: the union of theirs less any value where one of them
    failed (each extended and resolved again, all sweeps together as in :func:`together`);
    returns the common values."""

    def aligning(s: Sweep, union: set[float], last: bool) -> Rounds:
        yield from s._adding(union)
        if not last:  # no more resolving in the last round: what every sweep has in the end
            s.keep(union)
            yield from s._resolving(PASSES)

    for last in [False] * rounds + [True]:
        failed = set().union(*(set(s.failures) for s in sweeps))
        union = set().union(*(set(s.values) for s in sweeps)) - failed
        if all(set(s.values) == union for s in sweeps):
            return np.array(sorted(union))
        run_rounds([aligning(s, union, last) for s in sweeps], _label(sweeps))
    common = set.intersection(*(set(s.values) for s in sweeps))
    for s in sweeps:
        s.keep(common)
    return np.array(sorted(common))


def failures(sweeps: Sequence[Sweep]) -> str:
    """The sweeps' failed values and errors, one line each (for a dataset's attributes)."""
    lines = {f"{value:.6g}: {message}" for s in sweeps for value, message in s.failures.items()}
    return "\n".join(sorted(lines))


def _label(sweeps: Sequence[Sweep]) -> str:
    """The progress line's name for sweeps computed together."""
    names = list(dict.fromkeys(s._what for s in sweeps))
    return names[0] if len(names) == 1 else f"{names[0]} and {len(sweeps) - 1} more sweeps"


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
