"""Running a study: the store made or resumed, the blocks not yet computed sent to a Dask
cluster, each finished block written, a one-line summary."""

from __future__ import annotations

import contextlib
import math
import sys
import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from rotorbody.engine import Progress, local_cluster
from rotorbody.locks import exclusive
from rotorbody.studies.evaluation import (
    Block,
    batchable,
    block_shape,
    evaluate_block,
    iter_blocks,
)
from rotorbody.studies.spec import (
    BATCHED_CHUNK,
    CHUNK,
    FAILED,
    TODO,
    Study,
    StudyError,
    StudyInterrupted,
    load,
)
from rotorbody.studies.store import (  # noqa: A004 - open: the package's reading function
    FOREIGN,
    check_size,
    checked_store,
    create_store,
    free_space,
    is_study_store,
    open,
    verify_store,
)

if TYPE_CHECKING:
    import xarray as xr
    from distributed import Client


__all__ = ["Summary", "run"]


@dataclass
class Summary:
    """What a run did.

    Parameters
    ----------
    computed, failed, remaining : int
        Points computed and failed by this run, and those left.
    seconds : float
        The run's wall time from its first task on.
    run : int
        The run's number (1 the first, 2 the first resume, ...).
    analysis_seconds : float
        The analyses' own time on the workers, summed.
    setup_seconds : float
        Making or checking the store, before the first task.

    Examples
    --------
    >>> from rotorbody.studies import Summary
    >>> Summary(computed=14, failed=0, remaining=0, seconds=1.25, run=1).line()
    'run 1: 14 computed, 0 failed, 0 left, 1.2 s'
    """

    computed: int
    failed: int
    remaining: int
    seconds: float
    run: int
    analysis_seconds: float = 0.0
    setup_seconds: float = 0.0

    def line(self) -> str:
        """The one line ``rotorbody study`` prints.

        Returns
        -------
        str
            Points computed, failed and left, and the seconds.
        """
        return (
            f"run {self.run}: {self.computed} computed, {self.failed} failed, "
            f"{self.remaining} left, {self.seconds:.1f} s"
        )


def run(
    spec: str | Path | Mapping[str, Any],
    store: str | Path,
    client: Client | None = None,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    chunk: int | None = None,
    restart: bool = False,
    progress: bool = True,
    summary: list[Summary] | None = None,
) -> xr.Dataset:
    """Compute a study into its Zarr store and return the Dataset (:func:`open`).

    Parameters
    ----------
    spec : path or dict
        The study file (its format: :mod:`rotorbody.studies`).
    store : path
        The Zarr store: made if absent; if present (made by the same study and ``chunk``) only
        the points not yet computed are computed, with the next run number. Another study's
        store is refused (:class:`StudyError`) unless ``restart``, which starts it again.
    client, scheduler, workers : dask.distributed.Client, str, int, optional
        An existing client; else ``scheduler`` (an address, e.g. ``tcp://127.0.0.1:8786``),
        else a ``LocalCluster`` of ``workers`` processes (default: the cores) on 127.0.0.1,
        closed at the end.
    chunk : int, optional
        Points per task and per Zarr chunk (default :data:`CHUNK`, or
        :data:`BATCHED_CHUNK` where the chunks are batched in-vacuo analyses).
    restart : bool, default False
        Start the store again (another study's store, or a finished one).
    progress : bool
        A progress line on stderr (points done of the total, rate).
    summary : list, optional
        Receives the :class:`Summary` of this run.

    Returns
    -------
    xarray.Dataset
        The store, read lazily (:func:`~rotorbody.studies.store.open`).

    Examples
    --------
    The lag regressive mode's frequency over a Latin hypercube of the body's frequencies, on a
    Dask client in this process; the same command again computes nothing:

    >>> import tempfile
    >>> from distributed import Client
    >>> from rotorbody.engine import in_process_cluster
    >>> from rotorbody.studies import run
    >>> spec = {"study": {"analysis": "modes", "outputs": ["frequency"]},
    ...         "parameters": {"lock_number": 0.0, "interblade_stiffness": 0.3},
    ...         "sample": {"kind": "lhs", "n": 6, "seed": 4,
    ...                    "bounds": {"pitch_frequency": [0.5, 0.9], "roll_frequency": [0.6, 1.0]}}}
    >>> store, runs = tempfile.mkdtemp() + "/body.zarr", []
    >>> with in_process_cluster() as cluster, Client(cluster) as client:
    ...     ds = run(spec, store, client, progress=False, summary=runs)
    ...     _ = run(spec, store, client, progress=False, summary=runs)
    >>> ds.frequency.sel(mode="lag regressive").shape, [s.computed for s in runs]
    ((6,), [6, 0])
    """
    import xarray  # noqa: F401 - the result's reader, imported before hours of work, not after

    entered = time.perf_counter()
    study = load(spec)
    path = Path(store).resolve()  # "." and ".." have no name for the lock beside them
    if workers is not None and (not isinstance(workers, int) or workers < 1):
        raise StudyError(f"--workers {workers!r}: valid is an integer >= 1")
    if client is None and scheduler is None and workers is None:
        workers = _default_workers()
    _check_writable(path)
    sizes = _block_shape(study, chunk)
    if not path.exists():  # refused before the lock file is made (a full disk's, too)
        check_size(study, path, sizes)
    stage = _Stage()
    try:
        with exclusive(path.with_name(path.name + ".lock"), _busy(path)):
            engine = (client, scheduler, workers)
            done = _run_locked(path, study, sizes, restart, engine, progress, entered, stage)
    except OSError as error:  # the store's disk, or the connection to the scheduler
        raise StudyInterrupted(_interruption(path, error, stage, study)) from None
    except KeyboardInterrupt:  # Ctrl-C, or SIGTERM (a job's walltime) in the CLI
        raise StudyInterrupted(_stopped(stage, study)) from None
    if summary is not None:
        summary.append(done)
    return open(path, verify=False)  # verified before the run, written by it


@dataclass
class _Stage:
    """How far a run got, for the line of an interruption: ``group`` is the store's, once it
    is this run's (made, or checked and repaired); before, the store is as it was."""

    group: Any = None


def _default_workers() -> int:
    """The local cluster's workers (``ROTORBODY_WORKERS``, else the cores), checked before
    any work."""
    from rotorbody.engine import workers as cores

    try:
        return cores()
    except ValueError as error:
        raise StudyError(str(error)) from None


def _run_locked(path, study, sizes, restart, engine, progress, entered, stage) -> Summary:
    """The run, the store's lock held: the store made or resumed, its blocks computed on
    ``engine`` (a client, a scheduler's address, a number of workers: :func:`_client`)."""
    group = _made_or_resumed(path, study, sizes, restart)
    stage.group = group
    number = int(group.attrs.get("runs", 0)) + 1
    labels = tuple(str(v) for v in group["mode"][:]) if "mode" in group else ()
    start = time.perf_counter()
    done = Summary(0, 0, _count(group["status"], sizes, TODO), 0.0, number)
    done.setup_seconds = start - entered
    if done.remaining:
        meter = Progress(done.remaining, "study points") if progress else None
        todo = _todo_blocks(group["status"], study.shape, sizes)
        with _quiet_engine(), _client(*engine) as connected:
            group.attrs["runs"] = number  # once there is an engine to run on
            link = _dashboard_link(connected) if progress else None
            if link is not None:
                print(f"dask dashboard: {link}", file=sys.stderr)
            _compute(connected, study, group, todo, labels, number, done, meter)
    done.seconds = time.perf_counter() - start
    return done


def _interruption(path: Path, error: OSError, stage: _Stage, study: Study) -> str:
    """The one line of a run stopped by an operating-system error outside a block's write:
    the connection to the scheduler, or the store's disk (its attributes, a repair, the
    lock file)."""
    from distributed.comm.core import CommClosedError

    if isinstance(error, (ConnectionError, CommClosedError, TimeoutError)):
        what = f"the connection to the Dask scheduler was lost ({error})"
    else:
        what = (
            f"--store {str(path)!r}: {error.strerror or error} "
            f"({free_space(path)} free on its filesystem)"
        )
    return f"{what}; {_kept(stage, study)}"


def _stopped(stage: _Stage, study: Study) -> str:
    """The one line of a run stopped by Ctrl-C or SIGTERM: the points stored."""
    return f"stopped (Ctrl-C or SIGTERM); {_kept(stage, study)}"


def _kept(stage: _Stage, study: Study) -> str:
    """What an interrupted run leaves: the points stored, or the store as it was."""
    if stage.group is None:
        return "nothing was computed and the store is as it was: run the same command again"
    try:
        return f"{_stored(stage.group, study)}: the same command resumes"
    except Exception:  # the status unreadable (a damaged chunk, the disk): not counted here
        return (
            "the points stored were not counted (`rotorbody study verify` checks the store)"
            ": the same command resumes"
        )


def silence_engine() -> dict[str, int]:
    """Raise the level of Dask's, tornado's and asyncio's loggers to CRITICAL: their own lines
    (the client's reconnection attempts and tracebacks when the scheduler is lost, asyncio's
    notes on the tasks a lost connection left pending) are not printed; a run says what
    happened in one line (:class:`StudyInterrupted`). The CLI calls it for the whole command
    (the client's threads log as the process ends); returns the levels it replaced."""
    import logging

    import distributed  # noqa: F401 - its import sets its loggers' levels: set them after it

    prefixes = ("distributed", "asyncio", "tornado")
    names = [
        name
        for name in [*prefixes, *logging.root.manager.loggerDict]
        if name.split(".")[0] in prefixes
    ]
    levels = {name: logging.getLogger(name).level for name in names}
    for name in names:
        logging.getLogger(name).setLevel(logging.CRITICAL)
    return levels


@contextlib.contextmanager
def _quiet_engine() -> Iterator[None]:
    """:func:`silence_engine` for the duration of a run, the levels restored after it."""
    import logging

    levels = silence_engine()
    try:
        yield
    finally:
        for name, level in levels.items():
            logging.getLogger(name).setLevel(level)


def _busy(path: Path):
    def busy(owner: str) -> StudyError:
        return StudyError(
            f"--store {str(path)!r} is in use by another study command (process {owner}): "
            "wait for it to finish, or give another --store"
        )

    return busy


def _block_shape(study: Study, chunk: int | None) -> tuple[int, ...]:
    """The block (and chunk) shape of ``--chunk`` points, or of the default."""
    if chunk is None:
        chunk = BATCHED_CHUNK if batchable(study) else CHUNK
    if not isinstance(chunk, int) or chunk < 1:
        raise StudyError(f"--chunk {chunk!r}: valid is an integer >= 1")
    return block_shape(study.shape, chunk)


def _made_or_resumed(path: Path, study: Study, sizes: tuple[int, ...], restart: bool):
    """The store's Zarr group, new (or started again with ``restart``) or checked for a
    resume, with its damaged chunks marked for recomputing."""
    import zarr

    if path.exists() and not restart:
        checked_store(path, study, sizes)  # the study and its layout, from metadata only
        _repair(path, sizes)  # before anything reads a chunk (xarray reads the coordinates)
    else:
        if path.exists():  # --restart (a new store's size was checked before the lock)
            _replaceable(path)
            check_size(study, path, sizes)  # the store it replaces counted as free
        create_store(path, study, sizes)
    return zarr.open_group(path, mode="r+")


def _repair(path: Path, sizes: tuple[int, ...]) -> None:
    """Mark the points of every damaged chunk not yet computed (the run then recomputes and
    rewrites them) and remove the foreign files, saying so in one line; a damaged array's
    metadata, coordinate or labels are not repairable here (:class:`StudyError`)."""
    import zarr

    verification = verify_store(path)
    if not verification.repairable:
        raise StudyError(verification.refusal())
    if not verification.damaged:
        return
    foreign = [d for d in verification.damaged if d.error == FOREIGN]
    for damage in foreign:
        (path / damage.key).unlink(missing_ok=True)
    chunks = [d for d in verification.damaged if d.error != FOREIGN]
    blocks = {d.chunk[: len(sizes)] for d in chunks}  # a per-mode chunk's block
    status = zarr.open_array(path / "status", mode="r+")
    for index in blocks:
        status[tuple(slice(i * c, (i + 1) * c) for i, c in zip(index, sizes, strict=True))] = TODO
    said = []
    if chunks:
        keys = ", ".join(d.key for d in chunks[:3]) + (", ..." if len(chunks) > 3 else "")
        said.append(
            f"{len(chunks)} damaged chunk(s) ({keys}): their {len(blocks)} block(s) will be "
            "computed again"
        )
    if foreign:
        said.append(f"{len(foreign)} file(s) outside the arrays' chunks removed")
    print(f"store {path}: " + "; ".join(said), file=sys.stderr)


SLAB_POINTS = 1 << 22
"""Points of the status array read at once while looking for the blocks to compute."""


def _slabs(status, shape: tuple[int, ...], sizes: tuple[int, ...]):
    """The status array in slabs of whole blocks, each at most about :data:`SLAB_POINTS`
    points (a single block where one is larger): (the slab's region, its values). A slab
    grows along the last axis first, then the ones before it."""
    slab = list(sizes)
    for axis in reversed(range(len(shape))):
        room = max(1, SLAB_POINTS // math.prod(slab))
        slab[axis] = min(sizes[axis] * room, -(-shape[axis] // sizes[axis]) * sizes[axis])
    for part in iter_blocks(shape, tuple(slab)):
        yield part.region, status[part.region]


def _count(status, sizes: tuple[int, ...], value: int) -> int:
    """How many points have the status ``value``, read slab by slab."""
    return sum(int((values == value).sum()) for _, values in _slabs(status, status.shape, sizes))


def _todo_blocks(status, shape: tuple[int, ...], sizes: tuple[int, ...]) -> Iterator[Block]:
    """The blocks with a point not yet computed, found slab by slab (the client's memory is a
    slab's, whatever the study's size)."""
    for region, values in _slabs(status, shape, sizes):
        for block in iter_blocks(values.shape, sizes):
            if (values[block.region] == TODO).any():
                yield Block(
                    tuple(
                        slice(local.start + part.start, local.stop + part.start)
                        for local, part in zip(block.region, region, strict=True)
                    )
                )


def _replaceable(path: Path) -> None:
    """``--restart`` deletes an existing store: only a study's store (or an empty folder),
    never another folder given by mistake."""
    if not path.is_dir() or not any(path.iterdir()):
        return
    if not is_study_store(path):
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
    for folder in (path, path / "status"):
        if folder.is_dir() and not os.access(folder, os.W_OK):
            raise StudyError(f"--store {str(path)!r}: {str(folder)!r} is not writable")


def _bokeh_installed() -> bool:
    """Dask serves its dashboard only where bokeh is installed, beside the scheduler."""
    import importlib.util

    return importlib.util.find_spec("bokeh") is not None


def _dashboard_link(engine) -> str | None:
    """The address of the scheduler's dashboard where it answers (a scheduler started without
    one, or without bokeh, gives none: Dask's ``dashboard_link`` names a port all the same)."""
    import urllib.error
    import urllib.request

    link = getattr(engine, "dashboard_link", None)
    if not link:
        return None
    try:
        with urllib.request.urlopen(link, timeout=5) as page:
            return link if page.status == 200 else None
    except (urllib.error.URLError, OSError, ValueError):
        return None


SCHEDULER_TIMEOUT = 20
"""Seconds to wait for ``--scheduler`` to answer, before the run is refused."""


@contextlib.contextmanager
def _client(client, scheduler: str | None, workers: int | None) -> Iterator[Any]:
    if client is not None:
        yield client
        return
    from distributed import Client

    if scheduler is not None:
        try:
            own = Client(scheduler, timeout=SCHEDULER_TIMEOUT)
        except (OSError, ValueError, TypeError) as error:
            raise StudyError(
                f"--scheduler {scheduler!r}: no Dask scheduler answers there ({error}); give "
                "the address its scheduler printed (tcp://HOST:PORT)"
            ) from None
        with own:
            yield own
        return
    from rotorbody.engine import workers as cores

    count = workers or cores()
    try:
        cluster = local_cluster(count, dashboard=_bokeh_installed())
    except (OSError, TimeoutError) as error:
        raise StudyInterrupted(
            f"the local Dask cluster of {count} workers could not start ({error}): nothing was "
            "computed by this run; the same command resumes"
        ) from None
    with cluster, Client(cluster) as own:
        yield own


WINDOW_PER_WORKER = 4
"""Tasks in flight per worker thread: the client holds only these (the rest of the design is
generated as they finish), enough to keep every worker busy."""

WINDOW_REFRESH = 2.0
"""Seconds between two readings of the cluster's threads, which size the window (workers come
and go: an adaptive or a job-queue cluster)."""


def _compute(engine, study, group, todo, labels, number, done, meter) -> None:
    """Submit the blocks, a bounded window of them at a time, and write each as it finishes
    (outputs, then status). A full disk or a lost scheduler stops the run with one line
    (:class:`StudyInterrupted`): what is written stays, the same command resumes."""
    from distributed import as_completed
    from distributed.client import ClosedClientError

    futures: dict[Any, Block] = {}
    # The study goes to the cluster once, as a task's result (not scattered: a task waits for
    # workers where scatter would fail, and the scheduler recomputes it if its worker dies).
    shared = engine.submit(_the_study, study, pure=False)
    columns = _Columns(group, study.names) if study.sample is not None else None
    pending = as_completed()
    window = _window(engine, meter is not None)

    def fill() -> None:
        while len(futures) < window:
            block = next(todo, None)
            if block is None:
                return
            rows = columns.rows(block.region[0]) if columns is not None else None
            future = engine.submit(evaluate_block, shared, block, labels, rows, pure=False)
            futures[future] = block
            pending.add(future)

    try:
        fill()
        read = time.monotonic()
        while futures:
            for future in _finished(pending):
                block = futures.pop(future)
                result = _result(future, group, study)
                _write_or_stop(group, study, block, result, number)
                _tally(done, meter, result)
            if time.monotonic() - read > WINDOW_REFRESH:  # workers join and leave
                window, read = _window(engine, False), time.monotonic()
            fill()
    except ClosedClientError:  # the client gave up reconnecting to a lost scheduler
        raise StudyInterrupted(
            f"the Dask scheduler was lost (its client closed); {_stored(group, study)}: the "
            "same command resumes"
        ) from None
    finally:
        with contextlib.suppress(Exception):  # a closed client cannot cancel: nothing to do
            engine.cancel([*futures, shared])


def _finished(pending) -> list:
    """The tasks finished since the last call, waiting at most :data:`WINDOW_REFRESH`
    seconds for one (so that the window is resized even while none finishes)."""
    deadline = time.monotonic() + WINDOW_REFRESH
    while True:
        batch = pending.next_batch(block=False)
        if batch or time.monotonic() > deadline:
            return batch
        time.sleep(0.01)


def _the_study(study: Study) -> Study:
    """The study on a worker, where every task of the run reads it."""
    return study


def _window(engine, say: bool) -> int:
    """Tasks to keep in flight: :data:`WINDOW_PER_WORKER` per worker thread the scheduler has
    now (one window's worth while it has none: its tasks wait for the first worker, and
    ``say`` prints that the study waits)."""
    try:
        threads = sum(engine.nthreads().values())
    except Exception:  # the scheduler lost, the client closed: the next result says so
        threads = 0
    if threads == 0 and say:
        print("the Dask scheduler has no worker yet: the study waits for one", file=sys.stderr)
    return WINDOW_PER_WORKER * max(threads, 1)


class _Columns:
    """A sampled design's columns, read from the store one coordinate chunk at a time: the
    blocks come in order, so each chunk is decoded once, not once per block."""

    def __init__(self, group, names: tuple[str, ...]) -> None:
        self.arrays = [group[name] for name in names]
        self.rows_per_chunk = self.arrays[0].chunks[0]
        self.chunk, self.values = -1, np.empty((0, len(names)))

    def rows(self, region: slice) -> np.ndarray:
        """The design rows of a block (its slice along the sample)."""
        index = region.start // self.rows_per_chunk
        start = index * self.rows_per_chunk
        if region.stop > start + self.rows_per_chunk:  # a block across two chunks: read it
            return np.column_stack([array[region] for array in self.arrays])
        if index != self.chunk:
            whole = slice(start, start + self.rows_per_chunk)
            self.values = np.column_stack([array[whole] for array in self.arrays])
            self.chunk = index
        return self.values[region.start - start : region.stop - start]


def _result(future, group, study: Study) -> dict:
    """A finished task's result; a lost scheduler raises :class:`StudyInterrupted`."""
    from asyncio import CancelledError
    from concurrent.futures import CancelledError as FutureCancelled

    from distributed import KilledWorker
    from distributed.comm.core import CommClosedError

    try:
        return future.result()
    except KilledWorker:
        raise StudyInterrupted(
            "a task's workers died one after another (Dask's KilledWorker: out of memory, a "
            f"job's walltime); {_stored(group, study)}: the same command resumes"
        ) from None
    except (CancelledError, FutureCancelled, CommClosedError, TimeoutError) as error:
        raise StudyInterrupted(
            f"the Dask scheduler was lost ({type(error).__name__}); {_stored(group, study)}: "
            "the same command resumes"
        ) from None
    except Exception as error:  # evaluate_block records the analyses' failures: a defect
        raise StudyInterrupted(
            f"a task raised {type(error).__name__}: {error} (a defect of rotorbody: please "
            f"report it with the study file); {_stored(group, study)}: the same command "
            "resumes"
        ) from None


def _stored(group, study: Study) -> str:
    """``"N of M points are stored"``, read from the store's status, for an interruption."""
    total = math.prod(study.shape)
    stored = total - _count(group["status"], group["status"].chunks, TODO)
    return f"{stored} of {total} points are stored"


def _write_or_stop(group, study: Study, block: Block, result: dict, number: int) -> None:
    """:func:`_write`, a full disk or an unwritable store raising :class:`StudyInterrupted`
    (the block's status stays -1: a partly written block is computed again)."""
    try:
        _write(group, study, block, result, number)
    except OSError as error:
        store = Path(str(group.store.root))
        raise StudyInterrupted(
            f"--store {str(store)!r}: {error.strerror or error} while writing "
            f"({free_space(store)} free on its filesystem); {_stored(group, study)}: free "
            "space and run the same command again (it resumes)"
        ) from None


def _tally(done: Summary, meter: Progress | None, result: dict) -> None:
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
        array = _every_chunk(group[name])
        if values.ndim == 2:
            array[(*block.region, slice(None))] = values.reshape(*shape, values.shape[-1])
        else:
            array[block.region] = values.reshape(shape)
    _every_chunk(group["run"])[block.region] = np.full(shape, number, dtype=np.int16)
    group["status"][block.region] = result["status"].reshape(shape)


def _every_chunk(array):
    """The array, writing every chunk, even one of fill values only (Zarr's default skips
    those): a computed block's chunks are then all on disk, and a lost one is found
    (:func:`~rotorbody.studies.store.verify_store`) rather than read as NaN."""
    return array.with_config({"write_empty_chunks": True})
