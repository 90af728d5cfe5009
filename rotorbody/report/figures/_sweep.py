"""Tracked, resolved sweeps for the report: one curve per mode, no branch jumps, no lone points.

A :class:`Sweep` computes the modes at every value of a parameter (on the Dask workers,
:func:`rotorbody.report.figures._parallel.run_rounds`) and follows them with
:func:`rotorbody.stability.tracking.track`, halving a step where the pairing is ambiguous; the
values it computed in between join the sweep. It then resolves the curves: where a point of a mode's
Re s or frequency deviates from its neighbours by more than
:data:`rotorbody.stability.tracking.SPIKE` times their own variation
(:func:`rotorbody.stability.tracking.spikes`: a feature narrower than the grid, e.g. the lag
regressive mode meeting the free body's roll root where its fixed-frame frequency nears 0, Fig. 14),
the two half steps beside it are computed, up to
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
one of them unstable), the unstable one is called lag regressive: the curves' form of the
point labeller's rule 4 (docs/conventions.md, How a root is named: the lag label to the less
stable of two coupled roots), and the paper's naming of the ground-resonance mode; the drawn
root's content is then checked against the curve's label like any other.

Every drawn point is the mode its label names: a curve is broken (NaN, never joined) where
its root's content does not agree with the label (:func:`agrees`) or where its branch changed
kind, two roots meeting on the real axis; after a veering another branch that now carries the
mode's character takes the curve over, as a new run (:meth:`Sweep.segments`).
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from rotorbody.errors import ConvergenceError
from rotorbody.report.figures._parallel import Rounds, run_rounds
from rotorbody.stability.labels import AGREEMENT, NEUTRAL, plain
from rotorbody.stability.modes import ModeSet
from rotorbody.stability.tracking import REFINEMENTS, TrackedModes, exponent_count, spikes, track

PASSES = 6
"""The most resolution passes (each halves the steps beside every lone point: 1/64 of a step)."""

_ROTOR, _BODIES = "lag regressive", ("body pitch", "body roll")


class Sweep:
    """The modes of ``function(value)`` over ``values``, tracked from ``anchor`` and resolved.

    Parameters
    ----------
    function : callable
        ``function(value, start=None) -> ModeSet``, ``start`` a neighbouring value's modes
        whose trim starts this one's (:func:`rotorbody.analysis.modes`); picklable (a
        module-level function or a ``functools.partial`` of one) to run on the workers.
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
        once, each continued from the last (:func:`rotorbody.analysis.modes_many`): the first
        values are one such task. Later values and the tracker's half steps use
        ``function``, each from its neighbour below.
    refinements : int
        The most halvings of an ambiguous step (:func:`rotorbody.stability.tracking.track`; a
        forward- flight sweep takes :data:`FLIGHT_REFINEMENTS`).
    later : bool
        Make the sweep without computing it: :func:`together` then computes several such
        sweeps at once (the same values and numbers as one by one, in fewer and fuller
        rounds of tasks).
    """

    def __init__(
        self,
        function: Callable[[float], ModeSet],
        values: Sequence[float] | np.ndarray,
        what: str = "sweep",
        anchor: float = 1.0,
        labels: Sequence[str] | None = None,
        many: Callable[[Sequence[float]], list] | None = None,
        later: bool = False,
        refinements: int = REFINEMENTS,
    ) -> None:
        self._function, self._what, self._anchor = function, what, anchor
        self._many = many
        self._refinements = refinements
        self._sets: dict[float, ModeSet] = {}
        self.failures: dict[float, str] = {}
        """Values whose modes could not be computed, with the error's message."""
        self._half_steps: dict[float, ModeSet | str] = {}  # every half step computed
        first = np.sort(np.asarray(values, dtype=float))
        step = float(np.diff(first).min()) if first.size > 1 else 1.0
        self._finest = step / 2**refinements  # the tracker halves a step of the first grid
        self._first = first  # at most ``refinements`` times, and no later step below that
        self._labels = tuple(labels) if labels is not None else None
        if not later:
            together([self])

    def _starting(self) -> Rounds:
        yield from self._adding(self._first)
        yield from self._resolving(PASSES)

    def has(self, label: str) -> bool:
        """Whether the anchor has a mode labelled ``label`` (labels can be absent or twinned:
        :mod:`rotorbody.stability.labels`)."""
        return label in self._up.labels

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
            lone: set = set()
            for label in self._labels or self._up.labels:
                if label.endswith("'") or label not in self._up.labels:
                    continue
                drawn, _, _, segment = self._curve(label)  # frequency + 1j * real
                raw = self._values(label)  # the branch, its broken points too
                for part in (np.real, np.imag):
                    lone.update(int(i) for i in spikes(x, part(raw)))
                    for run in runs(part(drawn), segment):  # each drawn run alone
                        index = np.arange(x.size)[run]
                        lone.update(int(index[i]) for i in spikes(x[run], part(drawn)[run]))
            lone = {i for i in lone if 0 < i < x.size - 1}
            jumps = self._jumps()  # no halving across a jump of the trims (a fold's)
            new = [
                0.5 * (x[i] + x[j]) for i in lone for j in (i - 1, i + 1) if not jumps[min(i, j)]
            ]
            if not new:
                return
            yield from self._adding(new)

    def frequency(self, label: str) -> np.ndarray:
        """Fixed-frame frequency ``|Im s|`` of a tracked mode along :attr:`values`, per rev; NaN
        where the curve is broken (:meth:`identified`)."""
        return self._curve(label)[0].real

    def real(self, label: str) -> np.ndarray:
        """Re s of a tracked mode along :attr:`values`, per rev (> 0 unstable); NaN where the
        curve is broken (:meth:`identified`)."""
        return self._curve(label)[0].imag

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
            results = yield [(_attempt, self._function, v, self._start(v)) for v in new]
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
        """The modes (or error messages) at ``values``. With ``many``, the first values are one
        task: each point continued from the last along the whole sweep, so that one branch of
        trims is followed through a resonance (:func:`rotorbody.analysis.modes_many`; the
        figures' several sweeps keep the workers busy). Other values are one task each,
        started from the nearest value computed below (:meth:`_start`)."""
        if self._many is not None and not self._sets and len(values) > 1:
            results = yield [(_attempt_many, self._many, [float(v) for v in values])]
            return results[0]
        return (yield [(_attempt, self._function, v, self._start(v)) for v in values])

    def _start(self, value: float) -> Starts:
        """The modes computed at the nearest values below and above ``value``, whose trims
        start its own in that order (continuation along the sweep's branch: a value past a
        fold of the trims takes the branch beyond it, :mod:`rotorbody.trim.continuation`)."""
        below = [v for v in self._sets if v < value]
        above = [v for v in self._sets if v > value]
        nearest = ([max(below)] if below else []) + ([min(above)] if above else [])
        return Starts(self._sets[v] for v in nearest)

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
        self._curves: dict = {}
        x = self.values
        sets = [self._sets[v] for v in x]
        k = int(np.argmin(np.abs(x - self._anchor)))
        name, finest, halvings = self._what, self._finest, self._refinements
        self._up: TrackedModes = track(
            sets[k:], x[k:], name, modes_at=modes_at, refinements=halvings, finest=finest
        )
        self._down = track(
            sets[k::-1], x[k::-1], name, modes_at=modes_at, refinements=halvings, finest=finest
        )

    def content(self, label: str) -> np.ndarray:
        """The dominant content's label of the root a curve shows at each value (where it is
        not ``label``, the branch has veered into another mode's character)."""
        return np.array([_dominant(c) for c in self._curve(label)[2]])

    def contents(self, label: str) -> list[dict]:
        """The content by label of the root a curve shows at each value (the tracked branch's,
        after the coalescence rule): what :func:`rotorbody.stability.labels.agrees` checks."""
        return self._curve(label)[2]

    def identified(self, label: str) -> np.ndarray:
        """Where the curve shows the mode its label names (bool per value): the root's content
        agrees with the label and the branch is of its anchor's kind (an oscillating pair's or
        a real root: :meth:`rotorbody.stability.tracking.TrackedModes.identified`). Elsewhere
        :meth:`real` and :meth:`frequency` are NaN: the curve is broken, never joined."""
        return self._curve(label)[1]

    def segments(self, label: str) -> np.ndarray:
        """Which tracked branch a curve shows at each value (an index; -1 where it is broken):
        the label's own branch where it is identified, else another branch whose root is the
        mode the label names there (a veering hands the character of a mode from one branch
        to another, :meth:`_curve`). A plot draws each run of one index as one line and never
        joins two (:func:`rotorbody.report.figures._style.segmented`)."""
        return self._curve(label)[3]

    def _raw(self, label: str):
        """A tracked branch along :attr:`values`, the two directions joined: frequency +
        1j * real, whether it is of its anchor's kind, its contents, and its column."""
        up, down = self._up, self._down
        column = up.labels.index(label)

        def joined(per_direction):
            a, b = (per_direction(t) for t in (down, up))
            return np.concatenate([a[::-1][:-1], b])

        values = joined(lambda t: t.frequency(label) + 1j * t.real(label))
        kind = joined(lambda t: t.real_solutions[:, column] == t.real_solutions[0, column])
        contents = joined(lambda t: t.contents[:, column])
        return [values, kind, contents, np.full(values.size, column)]

    def _values(self, label: str) -> np.ndarray:
        """frequency + 1j * real of a label's branch, after the coalescence rule (not broken:
        the values the resolution passes look at)."""
        return self._branch(label)[0]

    def _branch(self, label: str):
        """:meth:`_raw` after the coalescence rule (module docstring) for the lag regressive
        and body curves."""
        if not (_ROTOR in self._up.labels and (label == _ROTOR or label in _BODIES)):
            return self._raw(label)
        curves = {b: self._raw(b) for b in (_ROTOR, *_BODIES) if b in self._up.labels}
        lag = curves[_ROTOR]
        for body in _BODIES:
            if body not in curves:
                continue
            other = curves[body]
            close = np.abs(lag[0].real - other[0].real) < 0.1 * np.maximum(lag[0].real, 1e-3)
            swap = close & (other[0].imag > lag[0].imag) & (other[0].imag > 0.0)
            for a, b in zip(lag, other, strict=True):
                a[swap], b[swap] = b[swap], a[swap].copy()
        return curves[label]

    def _curve(self, label: str):
        """A curve (NaN where broken), where it is identified, its roots' contents and its
        branch index per value (:meth:`segments`).

        The label's branch (after the coalescence rule) is kept where it is identified: its
        root's content agrees with the label (:func:`agrees`) and it is of its anchor's kind.
        Elsewhere the curve takes the root of another branch that is identified as the
        label's mode there (the same kind as the label's anchor, its content agreeing with the
        label, and not identified as its own label: a veering has handed the character over);
        where none is, the curve is broken.
        """
        key = (label, len(self._sets))
        if key in self._curves:
            return self._curves[key]
        if label not in self._up.labels:  # no such mode at the anchor: an empty curve
            size = self.values.size
            empty = np.full(size, np.nan + 1j * np.nan)
            return empty, np.zeros(size, bool), [{}] * size, np.full(size, -1)
        name = plain(label)
        values, kind, contents, columns = self._branch(label)
        contents = list(contents)
        identified = kind & np.array([agrees(name, c) for c in contents], dtype=bool)
        anchor_kind = self._up.real_solutions[0, self._up.labels.index(label)]
        missing = np.flatnonzero(~identified)
        if missing.size:
            others = [b for b in self._up.labels if b != label and not b.endswith("'")]
            raw = {b: self._branch(b) for b in others}
            for i in map(int, missing):
                best, share = None, 0.0
                for b, (b_values, _, b_contents, b_columns) in raw.items():
                    c = b_contents[i]
                    column = int(b_columns[i])
                    same_kind = self._kind_at(column, i) == anchor_kind
                    if same_kind and agrees(name, c) and not agrees(plain(b), c):
                        if c.get(name, 0.0) > share:
                            best, share = (b_values[i], c, column), c.get(name, 0.0)
                if best is not None:
                    values[i], contents[i], columns[i] = best
                    identified[i] = True
        values = np.where(identified, values, np.nan + 1j * np.nan)
        branch = np.concatenate([[0], np.cumsum(self._jumps())])  # the trims' branch
        columns = np.where(identified, columns + _BRANCHES * branch, -1)
        self._curves[key] = (values, identified, contents, columns)
        return self._curves[key]

    def _jumps(self) -> np.ndarray:
        """Where the trims jump from one branch to another between adjacent values (bool per
        gap): past a fold of the periodic trims (the 1/rev lag resonance in forward flight,
        :mod:`rotorbody.trim.continuation`) the sweep takes the branch beyond it, a discontinuity
        that no halving resolves. A gap is a jump where the controls change, per unit of the
        parameter, by more than :data:`JUMP` times the larger rate of the gaps beside it, and by
        more than 0.005 rad. The curves are broken there (a new run) and the gap is not halved."""
        x = self.values
        controls = []
        for v in x:
            trim = self._sets[v].trim
            if trim is None or not trim.periodic:
                return np.zeros(max(x.size - 1, 0), bool)
            c = trim.controls
            controls.append((c.collective, c.cos_cyclic, c.sin_cyclic))
        change = np.linalg.norm(np.diff(np.array(controls), axis=0), axis=1)
        slope = change / np.diff(x)  # per unit of the parameter: gaps of any width compare
        beside = np.maximum(np.concatenate([[0.0], slope[:-1]]), np.concatenate([slope[1:], [0.0]]))
        return (slope > JUMP * beside) & (change > 0.005)

    def _kind_at(self, column: int, i: int) -> bool:
        """Whether tracked column ``column`` is a real root at the i-th value."""
        k = int(np.argmin(np.abs(self.values - self._anchor)))
        if i >= k:
            return bool(self._up.real_solutions[i - k, column])
        return bool(self._down.real_solutions[k - i, column])


def runs(y, segment=None) -> list[slice]:
    """The runs of a curve to draw as separate lines: maximal index ranges where ``y`` is
    finite and ``segment`` (a tracked curve's branch index per point, -1 where broken: see
    :meth:`rotorbody.report.figures._sweep.Sweep.segments`) does not change."""
    y = np.asarray(y, dtype=float)
    keep = np.isfinite(y)
    key = np.where(keep, 0 if segment is None else np.asarray(segment), -1)
    out, start = [], None
    for i in range(y.size + 1):
        ends = i == y.size or not keep[i] or (start is not None and key[i] != key[start])
        if start is not None and ends:
            out.append(slice(start, i))
            start = None
        if i < y.size and keep[i] and start is None:
            start = i
    return out


FLIGHT_REFINEMENTS = 4
"""The most halvings of an ambiguous step in a forward-flight sweep (0.1 down to 0.006): the
halvings land where the cyclic lag mode meets the body's and the inflow's roots, beside the
1/rev resonance, where each trim is continued through the resonance; the fifth and sixth
halved the steps there again at twice the cost of the sweep's other values (Nb = 3, mu = 0.2:
950 shooting residuals against 373), and a mis-paired branch is not drawn (its root's content
is checked at every point)."""

JUMP = 5.0
"""A change of the trims' controls between adjacent values more than this times the larger of
the changes beside it is a jump between branches (:meth:`Sweep._jumps`)."""
_BRANCHES = 100_000  # a curve's segment: tracked column + this times the trims' branch


def _dominant(content: dict) -> str:
    """The label of a content dict's largest share."""
    return max(content, key=content.__getitem__) if content else ""


def agrees(label: str, content: dict) -> bool:
    """Whether a root with this content (a Mode's dict) is the mode ``label`` names: the
    label's share is at least :data:`rotorbody.stability.labels.AGREEMENT` of the largest."""
    if not content:
        return True
    return content.get(label, 0.0) >= AGREEMENT * max(content.values())


class Starts(tuple):
    """The neighbours' modes that start a value's trim (:meth:`Sweep._start`); a kept task is
    keyed by their parameters and their trims' numbers (:meth:`task_key`), which a round trip
    through the disk keeps, where their pickles may not be the same bytes."""

    def task_key(self) -> tuple:
        key = []
        for modes in self:
            trim = modes.trim
            numbers = None
            if trim is not None:
                blob = b"".join(
                    np.ascontiguousarray(a).tobytes()
                    for a in (
                        trim.q,
                        trim.qd,
                        trim.inflow_states,
                        np.array(trim.attitude),
                        np.array(
                            [
                                trim.controls.collective,
                                trim.controls.cos_cyclic,
                                trim.controls.sin_cyclic,
                            ]
                        ),
                    )
                )
                numbers = hashlib.sha256(blob).hexdigest()
            key.append((json.dumps(modes.parameters.as_dict(), sort_keys=True), numbers))
        return tuple(key)


def content_labels(sweeps: Sequence[Sweep]) -> list[str]:
    """Every content label of the roots the sweeps' curves show, in order of appearance: the
    ``content`` coordinate of :func:`curve_arrays`."""
    seen: dict[str, None] = {}
    for sweep in sweeps:
        for label in sweep._up.labels:
            if label.endswith("'"):
                continue
            for c in sweep.contents(label):
                seen.update(dict.fromkeys(c))
    return list(seen)


def describe_roots(sweep: Sweep, labels: Sequence[str]) -> dict[str, str]:
    """What each of ``labels`` is at the sweep's anchor (those the anchor has): a real root or
    an oscillating mode, its Re s and frequency, its largest contents; and the neutral roots
    left out (:mod:`rotorbody.stability.labels`, rule 1). For the report's words on which root a
    body curve shows."""
    k = int(np.argmin(np.abs(sweep.values - sweep._anchor)))
    out = {}
    for label in (*labels, *(b for b in sweep._up.labels if b.endswith(NEUTRAL))):
        if not sweep.has(label):
            continue
        column = sweep._up.labels.index(label)
        s = complex(sweep._up.eigenvalues[0, column])
        content = sweep._up.contents[0, column]
        largest = sorted(content.items(), key=lambda kv: -kv[1])[:3]
        kind = "real root" if sweep._up.real_solutions[0, column] else "oscillating mode"
        out[label] = (
            f"{kind}, Re s {s.real:+.4f}, frequency {abs(s.imag):.4f} at omega_h "
            f"{sweep.values[k]:g}; " + ", ".join(f"{name} {share:.0%}" for name, share in largest)
        )
    return out


NOT_COMPUTED = -2
"""The segment of a value a sweep did not compute (another sweep's, :func:`union`): no point
there, and no break either (:func:`rotorbody.report.figures._style.segmented`)."""


def union(sweeps: Sequence[Sweep]) -> np.ndarray:
    """Every value any of the sweeps computed, ascending: one dataset coordinate for sweeps
    that each keep their own values (each curve NaN, segment :data:`NOT_COMPUTED`, at the
    others'), where :func:`align` would compute every value in every sweep."""
    return np.array(sorted(set().union(*(set(s.values) for s in sweeps))))


@dataclass(frozen=True)
class CurveArrays:
    """A sweep's curves as arrays (:func:`curve_arrays`).

    Attributes
    ----------
    real, frequency : ndarray, (points, labels)
        Re s and the fixed-frame frequency, per rev; NaN where broken or not computed.
    segment : ndarray, (points, labels)
        The branch shown (:meth:`Sweep.segments`; :data:`NOT_COMPUTED` at another sweep's
        value).
    content : ndarray, (points, labels, contents)
        Each shown root's content by label, what the root audit reads.
    """

    real: np.ndarray
    frequency: np.ndarray
    segment: np.ndarray
    content: np.ndarray


def curve_arrays(
    sweep: Sweep, labels: Sequence[str], contents: Sequence[str], values=None
) -> CurveArrays:
    """A sweep's curves for ``labels`` as arrays along :attr:`Sweep.values` (or along
    ``values``, a :func:`union` of sweeps' values: the sweep's own placed there): ``real`` and
    ``frequency`` (points, labels), NaN where broken or not computed; ``segment`` (points,
    labels), the branch shown (:meth:`Sweep.segments`; :data:`NOT_COMPUTED` at another
    sweep's value); ``content`` (points, labels, contents), each shown root's content by
    label, what the root audit reads (:mod:`rotorbody.report.audit`)."""
    real = np.array([sweep.real(label) for label in labels]).T
    frequency = np.array([sweep.frequency(label) for label in labels]).T
    segment = np.array([sweep.segments(label) for label in labels]).T
    shares = np.array(
        [[[c.get(k, 0.0) for k in contents] for c in sweep.contents(label)] for label in labels]
    ).transpose(1, 0, 2)
    if values is not None:
        where = np.searchsorted(values, sweep.values)
        if not np.array_equal(np.asarray(values)[where], sweep.values):
            raise ValueError("values must hold every value of the sweep (a union)")
        placed = [
            np.full((len(values), *a.shape[1:]), fill)
            for a, fill in (
                (real, np.nan),
                (frequency, np.nan),
                (segment, NOT_COMPUTED),
                (shares, 0.0),
            )
        ]
        for target, a in zip(placed, (real, frequency, segment, shares), strict=True):
            target[where] = a
        real, frequency, segment, shares = placed
    return CurveArrays(real=real, frequency=frequency, segment=segment, content=shares)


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


def _attempt(function: Callable, value: float, start=()) -> ModeSet | str:
    """``function(value, start=start)``, or the message of the error that stops it (a trim
    that does not converge, ConvergenceError; or one that has no solution, ValueError)."""
    try:
        return function(value, start=start)
    except (ConvergenceError, ValueError) as error:
        return f"{type(error).__name__}: {error}"


def local_maxima(curve: np.ndarray, prominence: float = 0.05) -> int:
    """How many local maxima a curve has that rise by more than ``prominence`` times its
    range above the lower of the minima on either side (scipy.signal.find_peaks): a dip in
    damping that a refined grid or one point fewer does not add or remove. A broken curve
    (NaN) is searched run by run, the prominence from its whole finite range."""
    return int(peak_positions(np.arange(np.size(curve)), curve, prominence).size)


def peak_positions(x: np.ndarray, curve: np.ndarray, prominence: float = 0.05) -> np.ndarray:
    """The x of the local maxima :func:`local_maxima` counts (over each finite run)."""
    from scipy.signal import find_peaks

    y = np.asarray(curve, dtype=float)
    x = np.asarray(x, dtype=float)
    finite = np.isfinite(y)
    if finite.sum() < 3:
        return np.array([])
    height = prominence * float(np.ptp(y[finite])) + 1e-12
    found = []
    edges = np.flatnonzero(np.diff(np.concatenate([[0], finite.astype(int), [0]])))
    for start, stop in zip(edges[::2], edges[1::2], strict=True):
        peaks, _ = find_peaks(y[start:stop], prominence=height)
        found += list(x[start:stop][peaks])
    return np.array(found)
