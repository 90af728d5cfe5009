"""The study file: its sections checked into a :class:`Study` (the analysis, the base point,
the grid or the sampled design) and the outputs a study can store (docs/studies.md)."""

from __future__ import annotations

import json
import tomllib
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from rotorbody.analysis import METHODS
from rotorbody.errors import ParameterError
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.system import CONDITIONS

__all__ = ["Study", "StudyError", "StudyInterrupted", "load", "saltelli_design"]

ANALYSES: tuple[str, ...] = ("modes", "trim", "loads", "limit_cycles")
"""``modes``: :func:`rotorbody.analysis.modes`; ``trim``: :func:`rotorbody.analysis.trim`
(Newton; the hover equilibrium, or the propulsive trim in the condition ``air``);
``loads``: :func:`rotorbody.analysis.loads` (blade 1's root moments and element 1's force
over a revolution of the propulsive trim); ``limit_cycles``: the lag regressive mode's
limit cycles at the point, on the isotropic hub in vacuo (condition ``hub``), from the
branch by harmonic balance in zeta_IB from its Hopf point
(:func:`rotorbody.studies.evaluation.limit_cycle_outputs`)."""
POINT_OUTPUTS: dict[str, tuple[str, str]] = {
    "max_real": ("largest Re s of any mode (> 0 unstable)", "per rev"),
}
TRIM_OUTPUTS: dict[str, tuple[str, str]] = {
    "collective": ("collective pitch theta_0", "rad"),
    "cos_cyclic": ("cosine cyclic pitch theta_1c", "rad"),
    "sin_cyclic": ("sine cyclic pitch theta_1s", "rad"),
    "pitch_attitude": ("body pitch attitude alpha_p", "rad"),
    "roll_attitude": ("body roll attitude alpha_r", "rad"),
}
LOADS_OUTPUTS: dict[str, tuple[str, str]] = {
    f"{name}_{kind}": (f"{text}, {kind} over a revolution", "paper's normalisation")
    for name, text in (
        ("flap_root_moment", "blade 1's flap root moment"),
        ("lag_root_moment", "blade 1's lag root moment"),
        ("interblade_force", "element 1's axial force"),
    )
    for kind in ("mean", "amplitude")
}
"""``amplitude``: half the peak-to-peak."""
LIMIT_CYCLE_OUTPUTS: dict[str, tuple[str, str]] = {
    "limit_cycle_lag": (
        "largest blade lag angle on the largest stable limit cycle at the point (0: none)",
        "rad",
    ),
    "threshold_lag": (
        "largest blade lag angle on the smallest unstable cycle where the zero state is "
        "stable (0: the zero state is unstable; inf: no unstable cycle)",
        "rad",
    ),
    "cycle_count": ("limit cycles at the point on the branch from the Hopf point", "1"),
}
"""The cycles at the point of the branch in zeta_IB from the lag regressive mode's Hopf point
(:func:`rotorbody.studies.evaluation.limit_cycle_outputs`)."""
MODE_OUTPUTS: dict[str, tuple[str, str]] = {
    "real": ("Re s of the mode (> 0 unstable)", "per rev"),
    "frequency": ("fixed-frame frequency |Im s| of the mode", "per rev"),
    "damping_ratio": ("damping ratio -Re s / |s| of the mode", "1"),
}
SAMPLERS: tuple[str, ...] = ("sobol", "lhs", "random", "saltelli")
"""``saltelli``: SALib's Saltelli/Sobol sampler, n base points giving n (2 d + 2) points, the
design whose Sobol indices :func:`rotorbody.studies.sensitivity.sobol_indices` estimates (the
other designs do not give valid indices)."""
TODO, COMPUTED, FAILED = -1, 0, 1
MATERIALISED_POINTS = 2_000_000
"""The largest Latin hypercube or Saltelli design (made whole in the client's memory: a
permutation, SALib's matrices); the Sobol and random designs are streamed at any size."""
MAX_POINTS = 10**9
"""The largest study a store holds (its status bookkeeping and chunk count): larger ones are
refused before any work, with their size."""
CHUNK = 64
"""Points per task (and per Zarr chunk) by default."""
BATCHED_CHUNK = 4096
"""Points per task by default where a chunk is one batched analysis (in-vacuo max_real: a
point costs about 0.2 ms, so a task of 64 would be mostly Dask's own cost)."""


class StudyError(ValueError):
    """A study file or store that cannot be used: one line naming what and the valid choice.

    Examples
    --------
    >>> from rotorbody.studies import StudyError, load
    >>> try:
    ...     load({"study": {"analysis": "flutter"}})
    ... except StudyError as error:
    ...     print(error)
    [study] analysis='flutter' is unknown: valid are modes, trim, loads, limit_cycles
    """


class StudyInterrupted(RuntimeError):
    """A run stopped by its environment, not by its input: a full disk, an unwritable store, a
    lost scheduler. The points stored are kept and the same command resumes (the CLI's exit
    status 4).

    Examples
    --------
    >>> from rotorbody.studies import StudyInterrupted
    >>> issubclass(StudyInterrupted, RuntimeError)
    True
    """


@dataclass(frozen=True)
class Study:
    """A parsed, checked study file (:func:`load`).

    Parameters
    ----------
    text : str
        The study file's text (TOML), or the JSON of a dict.
    key : str
        The canonical JSON of the study: a store is resumed only by the same study.
    analysis : {"modes", "trim", "loads"}
        The analysis at every point (:data:`ANALYSES`).
    condition : str
        The body's condition.
    method : str
        The modes' method (``auto``, ``mbc``, ``floquet``).
    outputs : tuple of str
        What is stored per point or per mode.
    parameters : dict
        The base point's parameters (``[parameters]``).
    axes : dict of str to ndarray
        A grid's axes (empty for a sampled design).
    sample : dict, optional
        A sampled design's kind, size, bounds and seed.

    Examples
    --------
    >>> from rotorbody.studies import load
    >>> study = load({"study": {"analysis": "modes", "outputs": ["max_real"]},
    ...               "parameters": {"lock_number": 0.0},
    ...               "axes": {"interblade_stiffness": {"start": 0.0, "stop": 0.6, "num": 7},
    ...                        "lag_frequency": [0.3, 0.5]}})
    >>> study.dims, study.shape
    (('interblade_stiffness', 'lag_frequency'), (7, 2))
    >>> study.values_at((1, 0))
    {'interblade_stiffness': 0.09999999999999999, 'lag_frequency': 0.3}
    """

    text: str
    """The study file's text (TOML), or the JSON of a dict."""
    key: str
    """The canonical JSON of the study: a store is resumed only by the same study."""
    analysis: str
    condition: str
    method: str
    outputs: tuple[str, ...]
    parameters: dict[str, Any]
    axes: dict[str, np.ndarray] = field(default_factory=dict)
    sample: dict[str, Any] | None = None

    @property
    def base(self) -> RotorBodyParameters:
        """The base point (Table 1 with the study's ``[parameters]``)."""
        return RotorBodyParameters.from_mapping(self.parameters)

    @property
    def dims(self) -> tuple[str, ...]:
        return tuple(self.axes) if self.sample is None else ("sample",)

    @property
    def shape(self) -> tuple[int, ...]:
        if self.sample is None:
            return tuple(v.size for v in self.axes.values())
        n = int(self.sample["n"])
        return (
            (n * (2 * len(self.sample["bounds"]) + 2),)
            if self.sample["kind"] == "saltelli"
            else (n,)
        )

    @property
    def names(self) -> tuple[str, ...]:
        """The parameters the design varies."""
        return tuple(self.axes) if self.sample is None else tuple(self.sample["bounds"])

    def design(self) -> np.ndarray:
        """The sampled design in the bounds (a grid has none).

        Returns
        -------
        ndarray, (n, len(names))
            The design's points, by the study's sampler and seed.
        """
        from scipy.stats import qmc

        s = self.sample
        assert s is not None
        d, n, seed = len(s["bounds"]), int(s["n"]), s.get("seed")
        if s["kind"] == "saltelli":
            return saltelli_design(s["bounds"], n, seed)
        if s["kind"] == "sobol":
            unit = qmc.Sobol(d, scramble=True, seed=seed).random(n)
        elif s["kind"] == "lhs":
            unit = qmc.LatinHypercube(d, seed=seed).random(n)
        else:
            unit = np.random.default_rng(seed).random((n, d))
        low, high = np.array(list(s["bounds"].values()), dtype=float).T
        return low + unit * (high - low)

    def design_parts(self, rows: int) -> Iterator[np.ndarray]:
        """The sampled design in consecutive parts of ``rows`` rows, in the bounds.

        The Sobol and random designs are drawn part by part from one generator (the same
        numbers as :meth:`design`, in no more memory than a part); a Latin hypercube or a
        Saltelli design is a whole (a permutation, SALib's matrices), made at once: at most
        :data:`MATERIALISED_POINTS` points.

        Parameters
        ----------
        rows : int
            Rows per part (the last may be shorter).

        Yields
        ------
        ndarray, (rows, len(names))
            The next part.
        """
        from scipy.stats import qmc

        s = self.sample
        assert s is not None
        d, n, seed = len(s["bounds"]), self.shape[0], s.get("seed")
        low, high = np.array(list(s["bounds"].values()), dtype=float).T
        if s["kind"] in ("lhs", "saltelli"):
            whole = self.design()
            for start in range(0, n, rows):
                yield whole[start : start + rows]
            return
        sobol = qmc.Sobol(d, scramble=True, seed=seed) if s["kind"] == "sobol" else None
        rng = np.random.default_rng(seed)
        for start in range(0, n, rows):
            k = min(rows, n - start)
            unit = sobol.random(k) if sobol is not None else rng.random((k, d))
            yield low + unit * (high - low)

    def values_at(self, index: tuple[int, ...], design: np.ndarray | None = None) -> dict:
        """The varied parameters' values at a point of the design.

        Parameters
        ----------
        index : tuple of int
            The point's index along :attr:`dims`.
        design : ndarray, optional
            The sampled design, if computed already (:meth:`design`).

        Returns
        -------
        dict of str to float
            Parameter name to value.
        """
        if self.sample is None:
            return {n: float(v[i]) for (n, v), i in zip(self.axes.items(), index, strict=True)}
        row = (self.design() if design is None else design)[index[0]]
        return {n: float(x) for n, x in zip(self.names, row, strict=True)}


# ---------------------------------------------------------------------------- the study file
def load(spec: str | Path | Mapping[str, Any]) -> Study:
    """A study from a TOML file's path or a dict of the same sections, checked.

    Parameters
    ----------
    spec : str, Path or mapping
        A study file's path, or its sections as a dict (module docstring of
        :mod:`rotorbody.studies`).

    Returns
    -------
    Study
        The checked study.

    Raises
    ------
    StudyError
        Any problem, in one line naming it and the valid choices.

    Examples
    --------
    >>> from rotorbody.studies import load
    >>> study = load({"study": {"analysis": "modes", "outputs": ["max_real"]},
    ...               "axes": {"rotor_speed": [0.9, 1.0, 1.1]}})
    >>> study.analysis, study.condition, study.shape
    ('modes', 'ground', (3,))
    """
    if isinstance(spec, (str, Path)):
        path = Path(spec)
        try:
            text = path.read_text()
        except OSError as error:
            raise StudyError(f"study file {str(path)!r}: {error.strerror or error}") from None
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as error:
            raise StudyError(f"study file {str(path)!r} is not valid TOML: {error}") from None
    else:
        data = dict(spec)
        text = json.dumps(data, sort_keys=True, default=_plain)
    return _checked(data, text)


def _plain(value):
    return value.tolist() if isinstance(value, np.ndarray) else str(value)


def _checked(data: dict, text: str) -> Study:
    unknown = set(data) - {"study", "parameters", "axes", "sample"}
    if unknown:
        raise StudyError(
            f"study section [{sorted(unknown)[0]}] is unknown: valid are [study], "
            "[parameters], [axes] or [sample]"
        )
    head = dict(data.get("study", {}))
    extra = set(head) - {"analysis", "condition", "method", "outputs"}
    if extra:
        raise StudyError(
            f"[study] key {sorted(extra)[0]!r} is unknown: valid are analysis, condition, "
            "method, outputs"
        )
    analysis = _choice("analysis", head.get("analysis", "modes"), ANALYSES)
    condition = _choice("condition", head.get("condition", "ground"), CONDITIONS)
    method = _choice("method", head.get("method", "auto"), METHODS)
    if analysis == "limit_cycles" and condition != "hub":
        raise StudyError(
            f"[study] condition={condition!r} for analysis limit_cycles: valid is hub (on the "
            "paper's ground and in the air a ground-resonance cycle is a torus, not computed)"
        )
    valid = _OUTPUTS[analysis]
    outputs = head.get("outputs", [valid[0]])
    if isinstance(outputs, str) or not outputs:
        raise StudyError(f"[study] outputs={outputs!r}: valid is a list of {', '.join(valid)}")
    for name in outputs:
        _choice("output", name, valid)
    parameters = dict(data.get("parameters", {}))
    try:
        base = RotorBodyParameters.from_mapping(parameters)
    except (ParameterError, ValueError) as error:
        raise StudyError(f"[parameters]: {error}") from None
    if analysis == "limit_cycles" and (
        base.lock_number != 0.0 or "lock_number" in data.get("axes", {})
    ):
        raise StudyError(
            f"[parameters] lock_number={base.lock_number:g} for analysis limit_cycles: valid "
            "is 0, not varied (the limit cycles are computed in vacuo)"
        )
    if ("axes" in data) == ("sample" in data):
        raise StudyError(
            "a study needs one design: [axes] (a grid) or [sample] (n points in bounds), "
            f"not {'both' if 'axes' in data else 'neither'}"
        )
    axes: dict[str, np.ndarray] = {}
    sample = None
    if "axes" in data:
        if not data["axes"]:
            raise StudyError("[axes] is empty: give at least one axis, NAME = [values]")
        for name, spec in data["axes"].items():
            axes[name] = _axis(name, spec)
            _check_values(base, name, axes[name])
    else:
        sample = _sample(dict(data["sample"]), base)
    key = json.dumps(
        {
            "analysis": analysis,
            "condition": condition,
            "method": method,
            "outputs": list(outputs),
            "parameters": parameters,
            # [name, values] rows: the axes' order is the store's dims' (sort_keys keeps it)
            "axes": [[n, v.tolist()] for n, v in axes.items()],
            # the bounds as [name, low, high] rows: their order is the design's columns'
            "sample": None
            if sample is None
            else {**sample, "bounds": [[n, *b] for n, b in sample["bounds"].items()]},
        },
        sort_keys=True,
    )
    return Study(text, key, analysis, condition, method, tuple(outputs), parameters, axes, sample)


PER_POINT_OUTPUTS = {**POINT_OUTPUTS, **TRIM_OUTPUTS, **LOADS_OUTPUTS, **LIMIT_CYCLE_OUTPUTS}
_OUTPUTS = {
    "modes": (*POINT_OUTPUTS, *MODE_OUTPUTS),
    "trim": tuple(TRIM_OUTPUTS),
    "loads": tuple(LOADS_OUTPUTS),
    "limit_cycles": tuple(LIMIT_CYCLE_OUTPUTS),
}


def _choice(what: str, value, valid) -> str:
    if value not in valid:
        raise StudyError(f"[study] {what}={value!r} is unknown: valid are {', '.join(valid)}")
    return value


def _axis(name: str, spec) -> np.ndarray:
    """An axis's values: a list, or {start, stop, num} (``log = true``: geometric)."""
    if isinstance(spec, Mapping):
        extra = set(spec) - {"start", "stop", "num", "log"}
        missing = {"start", "stop", "num"} - set(spec)
        if extra or missing:
            raise StudyError(
                f"axis {name} = {dict(spec)!r}: valid keys are start, stop, num and log "
                f"({'unknown ' + sorted(extra)[0] if extra else 'missing ' + sorted(missing)[0]})"
            )
        num = spec["num"]
        if not isinstance(num, int) or num < 1:
            raise StudyError(f"axis {name} num={num!r}: valid is an integer >= 1")
        start, stop = float(spec["start"]), float(spec["stop"])
        if spec.get("log", False):
            if start <= 0.0 or stop <= 0.0:
                raise StudyError(f"axis {name}: log = true needs start and stop > 0")
            return np.geomspace(start, stop, num)
        return np.linspace(start, stop, num)
    values = np.asarray(spec, dtype=float) if isinstance(spec, list) else None
    if values is None or values.ndim != 1:
        raise StudyError(
            f"axis {name} = {spec!r}: valid is a list of numbers or {{start, stop, num}}"
        )
    if values.size == 0:
        raise StudyError(f"axis {name} is empty: give at least one value")
    if np.unique(values).size != values.size:
        raise StudyError(f"axis {name} repeats a value: valid are distinct values")
    return values


def _check_values(base: RotorBodyParameters, name: str, values) -> None:
    """Each value is a valid parameter (checked at the extremes of the axis or bounds)."""
    for value in (float(np.min(values)), float(np.max(values))):
        try:
            RotorBodyParameters.from_mapping({name: value}, base)
        except (ParameterError, ValueError) as error:
            raise StudyError(f"axis or bound {name}: {error}") from None


def _sample(sample: dict, base: RotorBodyParameters) -> dict:
    extra = set(sample) - {"kind", "n", "seed", "bounds"}
    if extra:
        raise StudyError(
            f"[sample] key {sorted(extra)[0]!r} is unknown: valid are kind, n, seed, bounds"
        )
    kind = sample.get("kind", "sobol")
    if kind not in SAMPLERS:
        raise StudyError(f"[sample] kind={kind!r} is unknown: valid are {', '.join(SAMPLERS)}")
    n = sample.get("n")
    if not isinstance(n, int) or n < 1:
        raise StudyError(f"[sample] n={n!r}: valid is an integer >= 1")
    seed = sample.get("seed")
    if seed is not None and (not isinstance(seed, int) or seed < 0):
        raise StudyError(f"[sample] seed={seed!r}: valid is an integer >= 0")
    if kind == "saltelli" and n & (n - 1):
        raise StudyError(f"[sample] n={n} for kind saltelli: valid is a power of 2 (SALib)")
    bounds = sample.get("bounds") or {}
    if not bounds:
        raise StudyError("[sample] bounds is empty: give NAME = [low, high] for each parameter")
    points = n * (2 * len(bounds) + 2) if kind == "saltelli" else n
    if kind in ("lhs", "saltelli") and points > MATERIALISED_POINTS:
        raise StudyError(
            f"[sample] kind {kind} of {points} points: valid is at most {MATERIALISED_POINTS} "
            "(the design is made whole, in memory); a sobol or random design streams any size"
        )
    out = {}
    for name, pair in bounds.items():
        if not isinstance(pair, list) or len(pair) != 2 or not float(pair[0]) < float(pair[1]):
            raise StudyError(f"[sample] bounds {name} = {pair!r}: valid is [low, high], low < high")
        out[name] = [float(pair[0]), float(pair[1])]
        _check_values(base, name, out[name])
    return {"kind": kind, "n": n, "seed": seed, "bounds": out}


def salib_problem(bounds: Mapping[str, list[float]]) -> dict:
    return {
        "num_vars": len(bounds),
        "names": list(bounds),
        "bounds": [list(b) for b in bounds.values()],
    }


def saltelli_design(
    bounds: Mapping[str, list[float]], n: int, seed: int | None = None
) -> np.ndarray:
    """SALib's Saltelli/Sobol design of ``n`` base points in ``bounds`` (second-order terms too).

    Parameters
    ----------
    bounds : mapping of str to [float, float]
        Each parameter's lower and upper bound.
    n : int
        Base points (a power of 2).
    seed : int, optional
        The scrambling's seed.

    Returns
    -------
    ndarray, (n (2 d + 2), d)
        The rows, in the order :func:`~rotorbody.studies.sensitivity.sobol_indices` reads them.

    Examples
    --------
    >>> from rotorbody.studies import saltelli_design
    >>> saltelli_design({"x": [0.0, 1.0], "y": [0.0, 1.0]}, 64, seed=1).shape
    (384, 2)
    """
    from SALib.sample import sobol as sampler

    return sampler.sample(salib_problem(bounds), n, calc_second_order=True, seed=seed)
