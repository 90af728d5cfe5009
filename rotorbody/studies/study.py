"""Design studies: one analysis over a grid or a sampled design of parameter points, computed
on a Dask cluster in chunks, each finished chunk written into a resumable Zarr store
(docs/studies.md).

A study file (TOML, or the same as a dict) names the analysis, the base point and the design,
with the parameter names of ``--set`` (``blade[k].NAME`` too)::

    [study]
    analysis = "modes"              # modes, trim or loads
    condition = "ground"
    method = "auto"
    outputs = ["max_real", "real", "frequency", "damping_ratio"]
    [parameters]                    # the base point
    lag_damping = 0.01
    [axes]                          # a grid: each axis a list or {start, stop, num, log}
    interblade_stiffness = {start = 0.0, stop = 1.5, num = 61}
    rotor_speed = [0.8, 0.9, 1.0, 1.1]
    # or, instead of [axes]:
    # [sample]
    # kind = "sobol"                # sobol | lhs | random (scipy.stats.qmc), seed = ...
    # n = 4096
    # bounds = {pitch_frequency = [0.5, 0.9], roll_frequency = [0.6, 1.0]}

The store is an xarray Dataset: dims the axes (or ``sample``) and ``mode`` (the labels of the
base point's modes); the outputs (``max_real`` per point, the others per mode label, NaN where
a point has no mode of that label); per point ``status`` (0 computed, 1 failed, -1 not yet
computed), ``message`` (why a point failed) and ``run`` (the invocation that computed it: 1
the first, 2 the first resume, ...). Attributes: the study file's text, its canonical form
(what a resumed store is checked against), the package version, git commit, model version,
units and descriptions.

A chunk's outputs are written before its status, each write atomic per Zarr chunk, so a run
killed at any moment leaves every point either computed (status 0 or 1, with its outputs) or
not yet computed (-1): the same command again computes the -1 points only.
"""

from __future__ import annotations

import contextlib
import itertools
import json
import shutil
import sys
import time
import tomllib
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from rotorbody.analysis import METHODS
from rotorbody.engine import Progress, local_cluster
from rotorbody.errors import ConvergenceError, ParameterError
from rotorbody.model.params import FIELD_SPECS, RotorBodyParameters
from rotorbody.model.system import CONDITIONS

ANALYSES: tuple[str, ...] = ("modes", "trim", "loads")
"""``modes``: :func:`rotorbody.analysis.modes`; ``trim``: :func:`rotorbody.analysis.trim`
(Newton; the hover equilibrium, or the propulsive trim in the condition ``air``);
``loads``: :func:`rotorbody.analysis.loads` (blade 1's root moments and element 1's force
over a revolution of the propulsive trim)."""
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
MODE_OUTPUTS: dict[str, tuple[str, str]] = {
    "real": ("Re s of the mode (> 0 unstable)", "per rev"),
    "frequency": ("fixed-frame frequency |Im s| of the mode", "per rev"),
    "damping_ratio": ("damping ratio -Re s / |s| of the mode", "1"),
}
SAMPLERS: tuple[str, ...] = ("sobol", "lhs", "random", "saltelli")
"""``saltelli``: SALib's Saltelli/Sobol sampler, n base points giving n (2 d + 2) points, the
design whose Sobol indices :func:`sobol_indices` estimates (the other designs do not give
valid indices)."""
TODO, COMPUTED, FAILED = -1, 0, 1
CHUNK = 64
"""Points per task (and per Zarr chunk) by default."""
BATCHED_CHUNK = 4096
"""Points per task by default where a chunk is one batched analysis (in-vacuo max_real: a
point costs about 0.2 ms, so a task of 64 would be mostly Dask's own cost)."""


class StudyError(ValueError):
    """A study file or store that cannot be used: one line naming what and the valid choice."""


@dataclass(frozen=True)
class Study:
    """A parsed, checked study file (:func:`load`)."""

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
        """The sampled design (n, len(names)) in the bounds (a grid has none)."""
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

    def values_at(self, index: tuple[int, ...], design: np.ndarray | None = None) -> dict:
        """The varied parameters' values at a point of the design (its index along dims)."""
        if self.sample is None:
            return {n: float(v[i]) for (n, v), i in zip(self.axes.items(), index, strict=True)}
        row = (self.design() if design is None else design)[index[0]]
        return {n: float(x) for n, x in zip(self.names, row, strict=True)}


# ---------------------------------------------------------------------------- the study file
def load(spec: str | Path | Mapping[str, Any]) -> Study:
    """A study from a TOML file's path or a dict of the same sections, checked: any problem
    raises :class:`StudyError` with one line naming it and the valid choices."""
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


_PER_POINT = {**POINT_OUTPUTS, **TRIM_OUTPUTS, **LOADS_OUTPUTS}
_OUTPUTS = {
    "modes": (*POINT_OUTPUTS, *MODE_OUTPUTS),
    "trim": tuple(TRIM_OUTPUTS),
    "loads": tuple(LOADS_OUTPUTS),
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
    out = {}
    for name, pair in bounds.items():
        if not isinstance(pair, list) or len(pair) != 2 or not float(pair[0]) < float(pair[1]):
            raise StudyError(f"[sample] bounds {name} = {pair!r}: valid is [low, high], low < high")
        out[name] = [float(pair[0]), float(pair[1])]
        _check_values(base, name, out[name])
    return {"kind": kind, "n": n, "seed": seed, "bounds": out}


# ---------------------------------------------------------------------------- sensitivity
def _problem(bounds: Mapping[str, list[float]]) -> dict:
    return {
        "num_vars": len(bounds),
        "names": list(bounds),
        "bounds": [list(b) for b in bounds.values()],
    }


def saltelli_design(bounds: Mapping[str, list[float]], n: int, seed: int | None = None):
    """SALib's Saltelli/Sobol design of ``n`` base points in ``bounds`` (with second-order
    terms): n (2 d + 2) rows, in the order :func:`sobol_indices` reads them."""
    from SALib.sample import sobol as sampler

    return sampler.sample(_problem(bounds), n, calc_second_order=True, seed=seed)


def sobol_indices(
    bounds: Mapping[str, list[float]], values, seed: int | None = None
) -> dict[str, dict[str, float]]:
    """First-order and total Sobol indices (Saltelli 2010, SALib) of ``values`` on the
    Saltelli design of ``bounds`` (:func:`saltelli_design`), with their 95 % confidence
    half-widths (bootstrap): ``{name: {"S1", "S1_conf", "ST", "ST_conf"}}``."""
    from SALib.analyze import sobol as analysis

    values = np.asarray(values, dtype=float)
    if not np.isfinite(values).all():
        bad = int((~np.isfinite(values)).sum())
        raise StudyError(
            f"the Sobol indices need every point of the design: {bad} are failed or not yet "
            "computed (resume the study, or change the bounds away from failing points)"
        )
    result = analysis.analyze(_problem(bounds), values, calc_second_order=True, seed=seed)
    return {
        name: {key: float(result[key][i]) for key in ("S1", "S1_conf", "ST", "ST_conf")}
        for i, name in enumerate(bounds)
    }


def store_sobol(store: str | Path, output: str = "max_real") -> dict[str, dict[str, float]]:
    """:func:`sobol_indices` of a per-point output of a study with a ``saltelli`` sample."""
    ds = open(store)
    sample = _study_of(ds).sample
    if not sample or sample.get("kind") != "saltelli":
        raise StudyError(
            'the Sobol indices need a study with [sample] kind = "saltelli" (SALib\'s design); '
            f"this store's design is {'a grid' if not sample else sample.get('kind')}"
        )
    if output not in ds.data_vars or "mode" in ds[output].dims:
        valid = [n for n in ds.data_vars if n in _PER_POINT]
        raise StudyError(f"--output {output!r}: valid are {', '.join(valid)} (per point)")
    return sobol_indices(sample["bounds"], ds[output].values, sample.get("seed"))


# ---------------------------------------------------------------------------- analysis
def field_of(ds, output: str = "max_real", mode: str | None = None, keep=()):
    """An output of a grid study as a DataArray over the axes ``keep``: per mode outputs at
    the label ``mode``, and the largest value over the other axes (the worst case of a
    stability output across them). Points not computed or failed are NaN."""
    if output not in ds.data_vars or output in ("status", "message", "run"):
        valid = [n for n in ds.data_vars if n in _PER_POINT or n in MODE_OUTPUTS]
        raise StudyError(f"--output {output!r}: valid are {', '.join(valid)}")
    if "sample" in ds.dims:
        raise StudyError("a map or a line needs a grid study ([axes]); this one is sampled")
    values = ds[output].where(ds.status == COMPUTED)
    if "mode" in values.dims:
        labels = [str(v) for v in ds.mode.values]
        if mode not in labels:
            raise StudyError(
                f"--mode {mode!r} for --output {output}: valid are {', '.join(labels)}"
            )
        values = values.sel(mode=mode)
    for name in keep:
        if name not in values.dims:
            raise StudyError(
                f"axis {name!r} is not in the study: valid are {', '.join(values.dims)}"
            )
    others = [d for d in values.dims if d not in keep]
    return values.max(dim=others) if others else values


def boundary(store, along: str, keep=(), tol: float = 1e-6) -> list[dict[str, float]]:
    """The stability boundary (max_real = 0) of a grid study refined by root finding
    (scipy's brentq, to ``tol`` in the parameter) along the axis ``along``: one point per sign
    change of max_real between neighbouring grid points (each clear of zero by 1e-9), at each
    grid value of the axes ``keep``; over any other axis the largest max_real (the worst case
    across it, as :func:`field_of` and the plot) is what vanishes there.
    """
    from scipy.optimize import brentq

    from rotorbody.analysis import modes

    ds = open(store)
    study = _study_of(ds)
    for name in (along, *keep):
        if name not in study.axes:
            raise StudyError(
                f"axis {name!r} is not in the study: valid are {', '.join(study.axes)}"
            )
    worst = field_of(ds, "max_real", None, (along, *keep)).transpose(along, *keep).values
    others = [n for n in study.axes if n != along and n not in keep]
    combos = list(itertools.product(*(study.axes[n] for n in others)))
    grid, base = study.axes[along], study.base
    out = []
    for index in np.ndindex(*worst.shape[1:]):
        fixed = {n: float(study.axes[n][i]) for n, i in zip(keep, index, strict=True)}
        values = worst[(slice(None), *index)]
        # a crossing between grid values clear of zero: an undamped mode's Re s is 0 to
        # round-off, whose sign means nothing
        sign = np.where(values > _ZERO, 1, np.where(values < -_ZERO, -1, 0))
        for j in np.flatnonzero(sign[:-1] * sign[1:] < 0):

            def margin(x, fixed=fixed):
                return max(
                    modes(
                        RotorBodyParameters.from_mapping(
                            {**fixed, **dict(zip(others, map(float, c), strict=True)), along: x},
                            base,
                        ),
                        study.condition,
                        method=study.method,
                    ).max_real
                    for c in combos
                )

            root = brentq(margin, float(grid[j]), float(grid[j + 1]), xtol=tol)
            out.append({**fixed, along: float(root)})
    return out


_ZERO = 1e-9  # |max_real| below which a grid value is taken as on the boundary already


def _study_of(ds) -> Study:
    """The study that made a store (from its canonical form)."""
    key = json.loads(ds.attrs["study_key"])
    spec = {
        "study": {k: key[k] for k in ("analysis", "condition", "method", "outputs")},
        "parameters": key["parameters"],
    }
    if key["sample"]:
        rows = key["sample"]["bounds"]
        spec["sample"] = {**key["sample"], "bounds": {n: [lo, hi] for n, lo, hi in rows}}
    else:
        spec["axes"] = {name: values for name, values in key["axes"]}
    return load(spec)


# ---------------------------------------------------------------------------- the evaluation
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
    """The design cut into rectangles of about ``chunk`` points (full extent along the last
    axes first): the chunk shape and the blocks, in order."""
    reversed_sizes, left = [], max(chunk, 1)
    for n in reversed(shape):
        take = max(1, min(n, left))
        reversed_sizes.append(take)
        left = max(1, left // take)
    sizes = tuple(reversed(reversed_sizes))
    starts = [range(0, n, c) for n, c in zip(shape, sizes, strict=True)]
    out = [
        Block(tuple(slice(s, min(s + c, n)) for s, c, n in zip(corner, sizes, shape, strict=True)))
        for corner in itertools.product(*starts)
    ]
    return sizes, out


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
    """The outputs at ``points`` (the varied parameters' values), on a worker: a point whose
    analysis fails gets status 1 and the error's message, never stops the others. The modes
    continue each point's trim from the last one's (:func:`rotorbody.analysis.modes_many`):
    a block's points are neighbours along its last axis."""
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


def _batchable(study: Study) -> bool:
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

    if not _batchable(study):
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


# ---------------------------------------------------------------------------- the store
def open(store: str | Path):  # noqa: A001 - the module's reading function, as xarray's
    """The study's Dataset from its Zarr store (read lazily)."""
    import xarray as xr

    path = Path(store)
    if not (path / "zarr.json").exists() and not (path / ".zgroup").exists():
        raise StudyError(f"--store {str(path)!r} is not a study store (no Zarr group there)")
    return xr.open_zarr(path, consolidated=False)


def _attrs(study: Study) -> dict[str, str]:
    from rotorbody.provenance import code_version

    try:
        from importlib.metadata import version

        package = version("rotorbody")
    except Exception:  # not installed: a source checkout
        package = "unknown"
    descriptions = {**POINT_OUTPUTS, **MODE_OUTPUTS, **TRIM_OUTPUTS, **LOADS_OUTPUTS}
    return {
        "study": study.text,
        "study_key": study.key,
        "package_version": package,
        "git_commit": _git_commit(),
        "model_version": code_version(),
        "descriptions": json.dumps({n: descriptions[n][0] for n in study.outputs}),
        "units": json.dumps({n: descriptions[n][1] for n in study.outputs}),
        "status_codes": "0 computed, 1 failed (see message), -1 not yet computed",
    }


def _git_commit() -> str:
    import subprocess

    try:
        done = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=Path(__file__).resolve().parent,
            capture_output=True,
            text=True,
            timeout=10,
        )
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return done.stdout.strip() or "unknown"


def _labels(study: Study) -> tuple[str, ...]:
    """The mode labels of the store: those of the base point's modes (none for a trim or
    loads study)."""
    from rotorbody.analysis import modes

    if study.analysis != "modes" or not set(study.outputs) & set(MODE_OUTPUTS):
        return ()
    try:
        return modes(study.base, study.condition, method=study.method).labels
    except (ParameterError, ValueError, ConvergenceError) as error:
        raise StudyError(f"the base point's modes (the store's mode labels): {error}") from None


def _create(path: Path, study: Study, chunk_shape: tuple[int, ...]) -> None:
    """A new store with every point not yet computed, made aside and renamed into place."""
    import xarray as xr

    labels = _labels(study)
    shape, dims = study.shape, study.dims
    data: dict[str, Any] = {}
    for name in study.outputs:
        if name in MODE_OUTPUTS:
            data[name] = ((*dims, "mode"), np.full((*shape, len(labels)), np.nan))
        else:
            data[name] = (dims, np.full(shape, np.nan))
    data["status"] = (dims, np.full(shape, TODO, dtype=np.int8))
    data["message"] = (dims, np.full(shape, "", dtype=object))
    data["run"] = (dims, np.zeros(shape, dtype=np.int16))
    coords: dict[str, Any] = {}
    if labels:
        coords["mode"] = np.array(labels, dtype=object)  # object: Zarr v3's strings
    if study.sample is None:
        coords.update({n: v for n, v in study.axes.items()})
    else:
        coords["sample"] = np.arange(shape[0])
        for name, column in zip(study.names, study.design().T, strict=True):
            coords[name] = ("sample", column)
    ds = xr.Dataset(data, coords=coords, attrs=_attrs(study))
    described = {
        **_PER_POINT,
        **MODE_OUTPUTS,
        "status": ("0 computed, 1 failed (see message), -1 not yet computed", "none"),
        "message": ("why the point failed (empty where it did not)", "none"),
        "run": ("the invocation that computed the point: 1 the first, 2 the first resume", "1"),
        "mode": ("mode label (docs/conventions.md)", "none"),
        "sample": ("index of the design point", "1"),
    }
    for name in (*ds.data_vars, *ds.coords):  # CF long_name and units on every variable
        if name in described:
            long_name, units = described[name]
        else:  # a varied parameter: its meaning and normalisation from the one table
            spec = FIELD_SPECS.get(name.split(".")[-1])
            long_name = f"{name}: {spec.description}" if spec else name
            units = "the paper's normalisation (rotorbody/model/params.py)"
        ds[name].attrs.update(long_name=long_name, units=units)
    encoding = {
        name: {"chunks": (*chunk_shape, len(labels)) if "mode" in ds[name].dims else chunk_shape}
        for name in ds.data_vars
    }
    aside = path.with_name(path.name + ".creating")
    shutil.rmtree(aside, ignore_errors=True)
    ds.to_zarr(aside, mode="w", encoding=encoding, consolidated=False)
    shutil.rmtree(path, ignore_errors=True)  # --restart: the old store goes only now
    aside.rename(path)


def _checked_store(path: Path, study: Study, chunk_shape: tuple[int, ...]):
    """The existing store, refused where another study made it or its layout is off."""
    try:
        ds = open(path)
    except StudyError:
        raise StudyError(
            f"--store {str(path)!r} is a folder that is not a study's store: give a new path"
        ) from None
    except (OSError, ValueError, KeyError) as error:
        raise StudyError(
            f"--store {str(path)!r} cannot be read as a study's store ({error}): give "
            "--restart to make it again"
        ) from None
    if "study_key" not in ds.attrs:
        raise StudyError(
            f"--store {str(path)!r} is a Zarr store but not a study's: give a new path"
        )
    if ds.attrs.get("study_key") != study.key:
        raise StudyError(
            f"--store {str(path)!r} holds another study (its study file differs): give the "
            "same study file, another --store, or --restart to start it again"
        )
    if tuple(ds.status.shape) != study.shape or ds.status.encoding.get("chunks") != chunk_shape:
        raise StudyError(
            f"--store {str(path)!r} has the shape {tuple(ds.status.shape)} in chunks "
            f"{ds.status.encoding.get('chunks')}, this study {study.shape} in {chunk_shape}: "
            "give the --chunk it was made with, or --restart"
        )
    return ds


# ---------------------------------------------------------------------------- running
@dataclass
class Summary:
    """What a run did: points computed and failed now, those left, seconds (the run's wall
    time from its first task on; before that, making or checking the store; and the
    analyses' own time on the workers, summed)."""

    computed: int
    failed: int
    remaining: int
    seconds: float
    run: int
    analysis_seconds: float = 0.0
    setup_seconds: float = 0.0

    def line(self) -> str:
        return (
            f"run {self.run}: {self.computed} computed, {self.failed} failed, "
            f"{self.remaining} left, {self.seconds:.1f} s"
        )


def run(
    spec: str | Path | Mapping[str, Any],
    store: str | Path,
    client=None,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    chunk: int | None = None,
    restart: bool = False,
    progress: bool = True,
    summary: list | None = None,
):
    """Compute a study into its Zarr store and return the Dataset (:func:`open`).

    Parameters
    ----------
    spec : path or dict
        The study file (module docstring).
    store : path
        The Zarr store: made if absent; if present (made by the same study and ``chunk``) only
        the points not yet computed are computed, with the next run number. Another study's
        store is refused (:class:`StudyError`) unless ``restart``, which starts it again.
    client : dask.distributed.Client, optional
        An existing client; else ``scheduler`` (an address, e.g. ``tcp://127.0.0.1:8786``),
        else a ``LocalCluster`` of ``workers`` processes (default: the cores) on 127.0.0.1,
        closed at the end.
    chunk : int, optional
        Points per task and per Zarr chunk (default :data:`CHUNK`, or
        :data:`BATCHED_CHUNK` where the chunks are batched in-vacuo analyses).
    progress : bool
        A progress line on stderr (points done of the total, rate).
    summary : list, optional
        Receives the :class:`Summary` of this run.
    """
    entered = time.perf_counter()
    study = load(spec)
    path = Path(store)
    if chunk is None:
        chunk = BATCHED_CHUNK if _batchable(study) else CHUNK
    if not isinstance(chunk, int) or chunk < 1:
        raise StudyError(f"--chunk {chunk!r}: valid is an integer >= 1")
    if workers is not None and (not isinstance(workers, int) or workers < 1):
        raise StudyError(f"--workers {workers!r}: valid is an integer >= 1")
    _check_writable(path)
    chunk_shape, all_blocks = blocks(study.shape, chunk)
    if path.exists() and restart:
        _replaceable(path)
    if path.exists() and not restart:
        ds = _checked_store(path, study, chunk_shape)
    else:
        _create(path, study, chunk_shape)
        ds = open(path)
    status = ds.status.values
    number = int(ds.run.values.max()) + 1
    labels = tuple(str(v) for v in ds.mode.values) if "mode" in ds.coords else ()
    todo = [b for b in all_blocks if (status[b.region] == TODO).any()]
    design = None if study.sample is None else study.design()
    start = time.perf_counter()
    done = Summary(0, 0, int((status == TODO).sum()), 0.0, number)
    done.setup_seconds = start - entered
    meter = Progress(done.remaining, "study points") if progress and todo else None
    if todo:
        with _client(client, scheduler, workers) as engine:
            link = _dashboard_link(engine) if progress else None
            if link is not None:
                print(f"dask dashboard: {link}", file=sys.stderr)
            _compute(engine, study, path, todo, labels, design, number, done, meter)
    done.seconds = time.perf_counter() - start
    if summary is not None:
        summary.append(done)
    return open(path)


def _replaceable(path: Path) -> None:
    """``--restart`` deletes an existing store: only a study's store (or an empty folder),
    never another folder given by mistake."""
    if not path.is_dir() or not any(path.iterdir()):
        return
    try:
        ours = "study_key" in open(path).attrs
    except Exception:  # not a Zarr store, or not readable as one
        ours = False
    if not ours:
        raise StudyError(
            f"--store {str(path)!r} is a folder that is not a study's store: --restart "
            "deletes only a study's store; give a new path"
        )


def _check_writable(path: Path) -> None:
    import os

    parent = path.resolve().parent
    if not parent.is_dir() or not os.access(parent, os.W_OK):
        raise StudyError(f"--store {str(path)!r}: its folder {str(parent)!r} is not writable")
    if path.exists() and not path.is_dir():
        raise StudyError(f"--store {str(path)!r} is a file, not a Zarr store (a folder)")


def _bokeh_installed() -> bool:
    """Dask serves its dashboard only where bokeh is installed, beside the scheduler."""
    import importlib.util

    return importlib.util.find_spec("bokeh") is not None


def _dashboard_link(engine) -> str | None:
    """The address of the scheduler's dashboard, if it serves one (bokeh installed where the
    scheduler runs: this process for the local cluster, asked of a scheduler elsewhere)."""
    try:
        served = engine.run_on_scheduler(_bokeh_installed)
    except Exception:  # a scheduler that does not run code sent to it: no address to give
        return None
    return engine.dashboard_link if served else None


@contextlib.contextmanager
def _client(client, scheduler: str | None, workers: int | None) -> Iterator[Any]:
    if client is not None:
        yield client
        return
    from distributed import Client

    if scheduler is not None:
        with Client(scheduler) as own:
            yield own
        return
    from rotorbody.engine import workers as cores

    count = workers or cores()
    with local_cluster(count, dashboard=_bokeh_installed()) as cluster, Client(cluster) as own:
        yield own


def _compute(engine, study, path, todo, labels, design, number, done, meter) -> None:
    """Submit every block, write each as it finishes (outputs, then status)."""
    import zarr
    from distributed import as_completed

    group = zarr.open_group(path, mode="r+")
    futures = {}
    for block in todo:  # a grid's points are made on the worker; a sample sends its rows
        rows = None if design is None else design[block.region[0]]
        futures[engine.submit(evaluate_block, study, block, labels, rows, pure=False)] = block
    for future in as_completed(list(futures)):
        block = futures.pop(future)
        result = future.result()
        _write(group, study, block, result, number)
        done.analysis_seconds += result["seconds"]
        failed = int((result["status"] == FAILED).sum())
        done.computed += len(result["status"]) - failed
        done.failed += failed
        done.remaining -= len(result["status"])
        if meter is not None:
            for _ in result["status"]:
                meter.step()


def _write(group, study: Study, block: Block, result: dict, number: int) -> None:
    """One block into the store (its Zarr group, written through zarr: a few ms where an
    xarray region write takes tens): its outputs, messages and run number, then its status
    (each chunk file is replaced atomically, so a killed run leaves the status -1)."""
    shape = block.shape
    for name in (*study.outputs, "message"):
        values = result[name]
        if values.ndim == 2:
            group[name][(*block.region, slice(None))] = values.reshape(*shape, values.shape[-1])
        else:
            group[name][block.region] = values.reshape(shape)
    group["run"][block.region] = np.full(shape, number, dtype=np.int16)
    group["status"][block.region] = result["status"].reshape(shape)
