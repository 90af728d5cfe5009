"""The Zarr store: opened, created aside and renamed into place, checked against the study
that resumes it."""

from __future__ import annotations

import contextlib
import json
import math
import shutil
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from rotorbody.errors import ConvergenceError, ParameterError
from rotorbody.model.params import FIELD_SPECS
from rotorbody.studies.evaluation import iter_blocks
from rotorbody.studies.spec import (
    LIMIT_CYCLE_OUTPUTS,
    LOADS_OUTPUTS,
    MAX_POINTS,
    MODE_OUTPUTS,
    PER_POINT_OUTPUTS,
    POINT_OUTPUTS,
    TODO,
    TRIM_OUTPUTS,
    Study,
    StudyError,
    StudyInterrupted,
    load,
)

if TYPE_CHECKING:
    import xarray as xr


__all__ = ["Damage", "Verification", "open", "verify_store"]


def open(store: str | Path, verify: bool = True) -> xr.Dataset:  # noqa: A001 - as xarray's
    """The study's Dataset from its Zarr store (read lazily), its chunks verified first.

    Parameters
    ----------
    store : str or Path
        The store.
    verify : bool, default True
        Read every chunk and check its checksum first (:func:`verify_store`); a damaged one
        is refused, never read as numbers.

    Returns
    -------
    xarray.Dataset
        The outputs, ``status``, ``message`` and ``run`` per point, the study in attrs.

    Raises
    ------
    StudyError
        The path holds no Zarr group, or a chunk is damaged (the line names it and the
        command that repairs it).

    Examples
    --------
    >>> import tempfile
    >>> from rotorbody.studies import StudyError, open
    >>> try:
    ...     open(tempfile.mkdtemp())
    ... except StudyError as error:
    ...     print(str(error).split(" is ")[1])
    not a study store (no Zarr group there)
    """
    import xarray as xr

    path = Path(store)
    if not (path / "zarr.json").exists() and not (path / ".zgroup").exists():
        raise StudyError(f"--store {str(path)!r} is not a study store (no Zarr group there)")
    if verify:
        verification = verify_store(path)
        if not verification.ok:
            raise StudyError(verification.refusal())
    return xr.open_zarr(path, consolidated=False)


@dataclass(frozen=True)
class Damage:
    """One chunk of a store that does not read back: its array, key and error.

    Parameters
    ----------
    array : str
        The array (``max_real``, ``status``...).
    key : str
        The chunk's key in the store (``max_real/c/3/0``).
    chunk : tuple of int
        The chunk's index along the array's dimensions.
    error : str
        What reading it raised (a checksum mismatch, a truncated file).

    Examples
    --------
    >>> from rotorbody.studies.store import Damage
    >>> Damage("max_real", "max_real/c/3/0", (3, 0), "checksum mismatch").key
    'max_real/c/3/0'
    """

    array: str
    key: str
    chunk: tuple[int, ...]
    error: str


@dataclass(frozen=True)
class Verification:
    """What :func:`verify_store` found: every chunk of every array read and checked.

    Parameters
    ----------
    path : str
        The store.
    arrays : int
        Arrays checked.
    chunks : int
        Chunks read (the written ones: an unwritten chunk is its fill value, not data).
    damaged : tuple of Damage
        The chunks that did not read back.
    unchecked : tuple of str
        Arrays written without a checksum (a store made before checksums): not verifiable.

    Examples
    --------
    >>> from rotorbody.studies.store import Verification
    >>> Verification("s.zarr", 5, 12, (), ()).line()
    's.zarr: 12 chunks of 5 arrays read, every checksum correct'
    """

    path: str
    arrays: int
    chunks: int
    damaged: tuple[Damage, ...]
    unchecked: tuple[str, ...]

    @property
    def ok(self) -> bool:
        """Every chunk read back and every array has its checksum."""
        return not self.damaged and not self.unchecked

    @property
    def repairable(self) -> bool:
        """The resume repairs every damage found: chunks of the arrays a run writes (their
        points computed again) and foreign files (removed); not a missing or unreadable
        array, a coordinate or the labels, nor arrays without checksums."""
        return not self.unchecked and all(
            d.error == FOREIGN or (d.array in REWRITTEN and d.chunk != ()) for d in self.damaged
        )

    def line(self) -> str:
        """The summary ``rotorbody study verify`` prints.

        Returns
        -------
        str
            The chunks and arrays read, and the damaged chunks or unchecked arrays.
        """
        head = f"{self.path}: {self.chunks} chunks of {self.arrays} arrays read"
        if self.ok:
            return f"{head}, every checksum correct"
        parts = []
        if self.damaged:
            keys = ", ".join(d.key for d in self.damaged[:5])
            more = f" and {len(self.damaged) - 5} more" if len(self.damaged) > 5 else ""
            first = self.damaged[0].error
            parts.append(f"{len(self.damaged)} damaged ({keys}{more}): the first {first}")
        if self.unchecked:
            parts.append(f"arrays without checksums: {', '.join(self.unchecked)}")
        return f"{head}; " + "; ".join(parts)

    def refusal(self) -> str:
        """The one line with which a reader refuses the store, and how to repair it.

        Returns
        -------
        str
            The damage and the command that repairs it.
        """
        if self.damaged:
            first = self.damaged[0]
            more = f" (and {len(self.damaged) - 1} more)" if len(self.damaged) > 1 else ""
            fix = (
                "the same `rotorbody study SPEC --store` command that made it recomputes "
                "the damaged chunks' points"
                if self.repairable
                else "an array's metadata, a coordinate or the labels are damaged: --restart "
                "makes the store again"
            )
            what = f"chunk {first.key}" if first.chunk else first.key  # or an array's metadata
            return f"--store {self.path!r}: {what}{more} is damaged ({first.error}); {fix}"
        return (
            f"--store {self.path!r} was written without checksums ({', '.join(self.unchecked)})"
            ": its chunks cannot be verified; run its study again with --restart"
        )


REWRITTEN = (
    "status",
    "message",
    "run",
    *POINT_OUTPUTS,
    *TRIM_OUTPUTS,
    *LOADS_OUTPUTS,
    *LIMIT_CYCLE_OUTPUTS,
    *MODE_OUTPUTS,
)
"""The arrays a run writes block by block: a damaged chunk of one of them is recomputed."""


def verify_store(store: str | Path) -> Verification:
    """Read every written chunk of every array of a store and check it.

    Parameters
    ----------
    store : str or Path
        The store.

    Returns
    -------
    Verification
        The chunks read, the damaged ones and the arrays without checksums.

    Examples
    --------
    A chunk with three bytes changed is found by its CRC-32C checksum:

    >>> import tempfile
    >>> from distributed import Client
    >>> from rotorbody.engine import in_process_cluster
    >>> from rotorbody.studies import run
    >>> from rotorbody.studies.store import verify_store
    >>> spec = {"study": {"analysis": "modes", "outputs": ["max_real"]},
    ...         "parameters": {"lock_number": 0.0}, "axes": {"rotor_speed": [0.9, 1.0, 1.1]}}
    >>> store = tempfile.mkdtemp() + "/s.zarr"
    >>> with in_process_cluster() as cluster, Client(cluster) as client:
    ...     _ = run(spec, store, client, progress=False)
    >>> verify_store(store).ok
    True
    >>> from pathlib import Path
    >>> chunk = Path(store) / "max_real" / "c" / "0"
    >>> data = bytearray(chunk.read_bytes())
    >>> data[3:6] = b"xyz"
    >>> _ = chunk.write_bytes(bytes(data))
    >>> [damage.key for damage in verify_store(store).damaged]
    ['max_real/c/0']
    """
    import zarr

    path = Path(store)
    try:
        attrs = dict(zarr.open_group(path, mode="r").attrs)
    except Exception as error:  # the root's zarr.json unreadable: nothing else can be trusted
        damage = Damage(
            "", "zarr.json", (), f"the store's metadata is unreadable ({_first(error)})"
        )
        return Verification(str(path), 0, 0, (damage,), ())
    present = _array_folders(path)
    damaged = [
        Damage(name, f"{name}/zarr.json", (), "array missing")
        for name in sorted(_expected_arrays(attrs) - set(present))
    ]
    unchecked, chunks, arrays = [], 0, {}
    for name in present:
        try:
            array = zarr.open_array(path / name, mode="r")
        except Exception as error:  # its zarr.json edited, truncated or emptied
            reason = f"its metadata is unreadable ({_first(error)})"
            damaged.append(Damage(name, f"{name}/zarr.json", (), reason))
            continue
        arrays[name] = array
        if not _checksummed(array):
            unchecked.append(name)
        read, found = _verified_chunks(path, name, array)
        chunks += read
        damaged += found
    if "status" in arrays:
        damaged += _layout_damage(arrays)
        damaged += _missing_chunks(path, arrays)
    return Verification(str(path), len(arrays), chunks, tuple(damaged), tuple(unchecked))


FOREIGN = "outside the array's chunk grid (a foreign file)"
"""The error of a chunk file whose index the array does not have: no data of the store (a
copy of another store's, a stray file), removed by the resume."""


def _first(error: Exception) -> str:
    """The first sentence of an exception's message."""
    return str(error).split(". ")[0].strip() or type(error).__name__


def _array_folders(path: Path) -> list[str]:
    """The arrays of the store: its folders that hold a ``zarr.json`` (whatever it says)."""
    import os

    with os.scandir(path) as entries:
        return sorted(
            e.name for e in entries if e.is_dir() and (Path(e.path) / "zarr.json").exists()
        )


def _expected_arrays(attrs: dict) -> set[str]:
    """The arrays the study that made the store writes (none where the attributes do not
    name a study): its outputs, status, message and run, its axes or its sample's index and
    columns, and the mode labels of per-mode outputs."""
    try:
        key = json.loads(attrs["study_key"])
        outputs = set(key["outputs"])
        if key["sample"]:
            coordinates = {"sample", *(row[0] for row in key["sample"]["bounds"])}
        else:
            coordinates = {name for name, _ in key["axes"]}
    except (KeyError, TypeError, ValueError, IndexError):
        return set()
    labels = {"mode"} if key.get("analysis") == "modes" and outputs & set(MODE_OUTPUTS) else set()
    return outputs | {"status", "message", "run"} | coordinates | labels


def _checksummed(array) -> bool:
    """The array's chunks carry a checksum (the CRC-32C codec, or zstd's own)."""
    from zarr.codecs import Crc32cCodec, ZstdCodec

    return any(
        isinstance(c, Crc32cCodec) or (isinstance(c, ZstdCodec) and c.checksum)
        for c in [*array.compressors, *array.filters]
    )


def _verified_chunks(path: Path, name: str, array) -> tuple[int, list[Damage]]:
    """Every chunk file of one array read and checked: how many, and the damaged ones (a
    checksum mismatch, a truncated file, a file outside the array's grid). An array the
    runs do not write (a coordinate, the labels) is written whole at its creation: each of
    its chunks must be there."""
    import itertools

    grid, read, damaged = array.cdata_shape, 0, []
    for index in _written_chunks(path / name, array.ndim):
        read += 1
        if any(i >= n for i, n in zip(index, grid, strict=True)):
            damaged.append(Damage(name, _key(name, index), index, FOREIGN))
            continue
        try:
            array.blocks[index]
        except Exception as error:  # a checksum mismatch, a truncated or foreign file
            damaged.append(Damage(name, _key(name, index), index, _first(error)))
    if name not in REWRITTEN:
        for index in itertools.product(*map(range, grid)):
            if not (path / _key(name, index)).is_file():
                damaged.append(Damage(name, _key(name, index), index, "chunk file missing"))
    return read, damaged


def _key(name: str, index: tuple[int, ...]) -> str:
    """A chunk's key in the store (the default ``c/i/j`` key encoding)."""
    return "/".join([name, "c", *map(str, index)])


def _written_chunks(folder: Path, ndim: int) -> Iterator[tuple[int, ...]]:
    """The indices of an array's chunk files (the default ``c/i/j`` key encoding), found one
    folder at a time (a store of 10^8 chunks is never listed in memory); the ``.partial``
    files of a write that a kill interrupted are not chunks."""
    import os

    def walk(folder: str, prefix: tuple[int, ...]) -> Iterator[tuple[int, ...]]:
        try:
            entries = os.scandir(folder)
        except (FileNotFoundError, NotADirectoryError):
            return
        with entries:
            for entry in entries:
                if not (entry.name.isascii() and entry.name.isdigit()):
                    continue  # zarr reads no other name as a chunk ('01' neither: not canonical)
                if str(int(entry.name)) != entry.name:
                    continue
                index = (*prefix, int(entry.name))
                if len(index) < max(ndim, 1):
                    if entry.is_dir():
                        yield from walk(entry.path, index)
                elif entry.is_file():
                    yield index

    yield from walk(str(folder / "c"), ())


def _layout_damage(arrays: dict) -> list[Damage]:
    """The arrays a run writes whose metadata disagree with the status's grid (one taken from
    another store): their shape and chunks along the study's axes, and along the mode axis
    the labels' count."""
    status, damaged = arrays["status"], []
    labels = arrays["mode"].shape[0] if "mode" in arrays else None
    for name, array in arrays.items():
        if name not in REWRITTEN or name == "status":
            continue
        ndim = status.ndim
        same = (
            tuple(array.shape[:ndim]) == tuple(status.shape)
            and tuple(array.chunks[:ndim]) == tuple(status.chunks)
            and (array.ndim == ndim or (array.ndim == ndim + 1 and array.shape[-1] == labels))
        )
        if not same:
            reason = f"its shape {tuple(array.shape)} disagrees with the status's {status.shape}"
            damaged.append(Damage(name, f"{name}/zarr.json", (), reason))
    return damaged


def _missing_chunks(path: Path, arrays: dict) -> list[Damage]:
    """The chunks missing from a computed block: every array a run writes has a chunk file
    wherever the block's status chunk is written (a run writes them all, empty or not, before
    the status), so a missing one is a lost file, whose values would read as fill values."""
    import itertools

    status = arrays["status"]
    others = [  # each array's chunks of one block: those along its axes beyond the block's
        (name, list(itertools.product(*map(range, array.cdata_shape[status.ndim :]))))
        for name, array in arrays.items()
        if name in REWRITTEN and name != "status"
    ]
    missing = []
    grid = status.cdata_shape
    for index in _written_chunks(path / "status", status.ndim):
        if any(i >= n for i, n in zip(index, grid, strict=True)):
            continue  # a foreign file (found by _verified_chunks)
        for name, tails in others:
            for tail in tails:
                key = _key(name, (*index, *tail))
                if not (path / key).is_file():
                    missing.append(Damage(name, key, (*index, *tail), "chunk file missing"))
    return missing


def _attrs(study: Study) -> dict[str, str]:
    from rotorbody.provenance import code_version

    try:
        from importlib.metadata import version

        package = version("rotorbody")
    except Exception:  # not installed: a source checkout
        package = "unknown"
    descriptions = {**PER_POINT_OUTPUTS, **MODE_OUTPUTS}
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


def mode_labels(study: Study) -> tuple[str, ...]:
    """The mode labels of the store: those of the base point's modes (none for a trim or
    loads study)."""
    from rotorbody.analysis import modes

    if study.analysis != "modes" or not set(study.outputs) & set(MODE_OUTPUTS):
        return ()
    try:
        return modes(study.base, study.condition, method=study.method).labels
    except (ParameterError, ValueError, ConvergenceError) as error:
        raise StudyError(f"the base point's modes (the store's mode labels): {error}") from None


def create_store(path: Path, study: Study, chunk_shape: tuple[int, ...]) -> None:
    """A new store with every point not yet computed, made aside and renamed into place.

    The arrays are made lazily: only their metadata and the coordinates are written (an
    unwritten chunk reads as its fill value: NaN outputs, status -1), so that making the store
    of any size costs the client no memory. A sampled design's columns are written in
    :data:`COORDINATE_CHUNK` rows at a time, generated in order. Every array carries a CRC-32C
    checksum on each chunk (:func:`verify_store`). A full disk or an unwritable folder while
    making it raises :class:`StudyInterrupted` with the free space, the partial store removed.
    """
    import zarr

    labels = mode_labels(study)
    aside = path.with_name(path.name + ".creating")
    shutil.rmtree(aside, ignore_errors=True)
    try:
        group = zarr.open_group(aside, mode="w", zarr_format=3)
        group.attrs.update(_attrs(study))
        _create_arrays(group, study, chunk_shape, labels)
        shutil.rmtree(path, ignore_errors=True)  # --restart: the old store goes only now
        aside.rename(path)
    except BaseException as error:  # a full disk, or Ctrl-C while a large sample is written
        shutil.rmtree(aside, ignore_errors=True)
        if not isinstance(error, OSError):
            raise
        raise StudyInterrupted(
            f"--store {str(path)!r} could not be made: {error.strerror or error} "
            f"({free_space(path)} free on its filesystem); nothing was computed: free space "
            "(or give another --store) and run the same command again"
        ) from None


COORDINATE_CHUNK = 1 << 20
"""Rows per chunk of a sampled design's coordinate columns (independent of ``--chunk``)."""


def _checked_array(group, name, shape, chunks, dtype, fill, dims, described):
    """One array with the store's codecs (zstd, then the CRC-32C checksum) and CF attributes."""
    from zarr.codecs import Crc32cCodec, ZstdCodec

    array = group.create_array(
        name,
        shape=shape,
        chunks=chunks,
        dtype=dtype,
        fill_value=fill,
        compressors=[ZstdCodec(level=1), Crc32cCodec()],
        dimension_names=list(dims),
    )
    long_name, units = described
    array.attrs.update(long_name=long_name, units=units)
    return array


def _described(name: str) -> tuple[str, str]:
    """An array's CF long name and units: an output's, a bookkeeping array's, or a varied
    parameter's meaning and normalisation from the one table."""
    described = {
        **PER_POINT_OUTPUTS,
        **MODE_OUTPUTS,
        "status": ("0 computed, 1 failed (see message), -1 not yet computed", "none"),
        "message": ("why the point failed (empty where it did not)", "none"),
        "run": ("the invocation that computed the point: 1 the first, 2 the first resume", "1"),
        "mode": ("mode label (docs/conventions.md)", "none"),
        "sample": ("index of the design point", "1"),
    }
    if name in described:
        return described[name]
    spec = FIELD_SPECS.get(name.split(".")[-1])
    long_name = f"{name}: {spec.description}" if spec else name
    return long_name, "the paper's normalisation (rotorbody/model/params.py)"


def _create_arrays(group, study: Study, chunk_shape: tuple[int, ...], labels) -> None:
    shape, dims = study.shape, study.dims
    names = [*study.outputs, "status", "message", "run"]
    columns = study.names if study.sample is not None else ()
    for name in names:
        per_mode = name in MODE_OUTPUTS
        kinds = {"status": ("int8", TODO), "message": (str, ""), "run": ("int16", 0)}
        dtype, fill = kinds.get(name, ("float64", np.nan))
        array = _checked_array(
            group,
            name,
            (*shape, len(labels)) if per_mode else shape,
            (*chunk_shape, len(labels)) if per_mode else chunk_shape,
            dtype,
            fill,
            (*dims, "mode") if per_mode else dims,
            _described(name),
        )
        if columns:  # the design's columns are coordinates along the sample (CF)
            array.attrs["coordinates"] = " ".join(columns)
    if labels:
        mode = _checked_array(
            group, "mode", (len(labels),), (len(labels),), str, "", ("mode",), _described("mode")
        )
        mode[:] = np.array(labels, dtype=str)
    if study.sample is None:
        for name, values in study.axes.items():
            axis = _checked_array(
                group,
                name,
                values.shape,
                values.shape,
                "float64",
                np.nan,
                (name,),
                _described(name),
            )
            axis[:] = values
        return
    n, rows = shape[0], min(shape[0], COORDINATE_CHUNK)
    index = _checked_array(
        group, "sample", (n,), (rows,), "int64", -1, ("sample",), _described("sample")
    )
    arrays = [
        _checked_array(group, name, (n,), (rows,), "float64", np.nan, ("sample",), _described(name))
        for name in columns
    ]
    start = 0
    for part in study.design_parts(rows):
        stop = start + part.shape[0]
        index[start:stop] = np.arange(start, stop)
        for k, array in enumerate(arrays):
            array[start:stop] = part[:, k]
        start = stop


def study_bytes(study: Study, labels: int) -> int:
    """The store's size uncompressed, an upper bound for its outputs (computed floats do not
    compress): 8 bytes per output value (per mode label for a per-mode output), the status,
    run number and (mostly empty) message of every point."""
    per_point = sum(8 * (labels if name in MODE_OUTPUTS else 1) for name in study.outputs)
    return math.prod(study.shape) * (per_point + 1 + 2 + 1)


def check_size(study: Study, path: Path, sizes: tuple[int, ...]) -> None:
    """Refuse, before any work, a study larger than :data:`MAX_POINTS` or than the free disk,
    with its size: points, bytes, and the time it would take by a probe of a few of its
    points in this process (:class:`StudyError`). The store that ``--restart`` replaces
    counts as free: it is deleted before the new one is written."""
    points = math.prod(study.shape)
    labels = 10 if set(study.outputs) & set(MODE_OUTPUTS) else 0  # before the labels' cost
    need = study_bytes(study, labels)
    folder = path.resolve().parent
    free = shutil.disk_usage(folder).free + _bytes_on_disk(path) if folder.is_dir() else None
    if points <= MAX_POINTS and (free is None or need <= free):
        return
    why = (
        f"more than the {MAX_POINTS:.0e} points a store holds"
        if points > MAX_POINTS
        else f"more than the {_in_units(free or 0)} free on its filesystem"
    )
    raise StudyError(
        f"the study has {points:.3g} points, about {need / 1e9:.3g} GB uncompressed, "
        f"{_probe(study, sizes)}: {why}; coarsen its axes or split it into studies"
    )


def _bytes_on_disk(path: Path) -> int:
    """The bytes of the files under ``path`` (0 where it does not exist)."""
    import os

    total = 0
    for folder, _, files in os.walk(path):
        for name in files:
            with contextlib.suppress(OSError):  # a file gone meanwhile
                total += os.stat(os.path.join(folder, name)).st_size
    return total


def _probe(study: Study, sizes: tuple[int, ...]) -> str:
    """The study's estimated time on one core, from a few of its first block's points."""
    import time

    from rotorbody.studies.evaluation import evaluate

    first = next(iter_blocks(study.shape, sizes))
    indices = first.indices()[:4]
    if study.sample is None:
        points = [study.values_at(i) for i in indices]
    else:
        rows = next(study.design_parts(len(indices)))
        points = [dict(zip(study.names, map(float, row), strict=True)) for row in rows]
    start = time.perf_counter()
    evaluate(study, points, ())
    each = (time.perf_counter() - start) / len(points)
    days = each * math.prod(study.shape) / 86400
    return f"{days:.3g} days on one core ({each * 1e3:.2g} ms a point, probed)"


def free_space(path: Path) -> str:
    """The free space on the filesystem of ``path`` (or of its nearest existing folder)."""
    folder = path.resolve()
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    try:
        return _in_units(shutil.disk_usage(folder).free)
    except OSError:
        return "unknown"


def _in_units(size: float) -> str:
    """Bytes in B, kB, MB, GB or TB (powers of 1000)."""
    for unit in ("B", "kB", "MB", "GB", "TB"):
        if size < 1000 or unit == "TB":
            return f"{size:.0f} {unit}" if unit == "B" else f"{size:.1f} {unit}"
        size /= 1000
    return "unknown"


def checked_store(path: Path, study: Study, chunk_shape: tuple[int, ...]) -> None:
    """Refuse an existing store made by another study or with another layout, from its
    metadata alone (its chunks are verified by the resume, which recomputes the damaged
    ones: nothing is read or changed before the store is known to be this study's)."""
    import zarr

    where = f"--store {str(path)!r}"
    if not (path / "zarr.json").exists():
        if is_study_store(path):
            raise StudyError(
                f"{where}: its metadata (zarr.json) is missing: give --restart to make it again"
            )
        raise StudyError(f"{where} is a folder that is not a study's store: give a new path")
    try:
        attrs = dict(zarr.open_group(path, mode="r").attrs)
    except Exception as error:  # its zarr.json edited or truncated
        raise StudyError(
            f"{where}: its metadata (zarr.json) is unreadable ({_first(error)}): give "
            "--restart to make it again"
        ) from None
    if "study_key" not in attrs:
        raise StudyError(f"{where} is a Zarr store but not a study's: give a new path")
    if attrs["study_key"] != study.key:
        raise StudyError(
            f"{where} holds another study (its study file differs): give the same study "
            "file, another --store, or --restart to start it again"
        )
    try:
        status = zarr.open_array(path / "status", mode="r")
    except Exception as error:
        raise StudyError(
            f"{where}: its status array is missing or unreadable ({_first(error)}): give "
            "--restart to make it again"
        ) from None
    if tuple(status.shape) != study.shape or tuple(status.chunks) != chunk_shape:
        raise StudyError(
            f"{where} has the shape {tuple(status.shape)} in blocks {tuple(status.chunks)} "
            f"(made with --chunk {math.prod(status.chunks)}), this study {study.shape} in "
            f"{chunk_shape}: give --chunk {math.prod(status.chunks)}, or --restart"
        )


def is_study_store(path: Path) -> bool:
    """The folder is a study's store: its group's attributes name a study, or (its root
    metadata unreadable) it has a study's status array. Read from metadata only: a damaged
    chunk must not stop the ``--restart`` that replaces it."""
    import zarr

    try:
        return "study_key" in zarr.open_group(path, mode="r").attrs
    except Exception:  # not a Zarr store, or its root metadata damaged or lost
        return all((path / name / "zarr.json").is_file() for name in ("status", "run", "message"))


def study_of_store(ds) -> Study:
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
