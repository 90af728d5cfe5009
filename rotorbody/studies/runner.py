"""Running a study: the store made or resumed, the blocks not yet computed sent to a Dask
cluster, each finished block written, a one-line summary."""

from __future__ import annotations

import contextlib
import sys
import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from rotorbody.engine import Progress, local_cluster
from rotorbody.studies.evaluation import Block, batchable, blocks, evaluate_block
from rotorbody.studies.spec import BATCHED_CHUNK, CHUNK, FAILED, TODO, Study, StudyError, load
from rotorbody.studies.store import checked_store, create_store, open  # noqa: A004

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
    >>> from rotorbody.studies import run
    >>> spec = {"study": {"analysis": "modes", "outputs": ["frequency"]},
    ...         "parameters": {"lock_number": 0.0, "interblade_stiffness": 0.3},
    ...         "sample": {"kind": "lhs", "n": 6, "seed": 4,
    ...                    "bounds": {"pitch_frequency": [0.5, 0.9], "roll_frequency": [0.6, 1.0]}}}
    >>> store, runs = tempfile.mkdtemp() + "/body.zarr", []
    >>> with Client(processes=False, n_workers=1, dashboard_address=None) as client:
    ...     ds = run(spec, store, client, progress=False, summary=runs)
    ...     _ = run(spec, store, client, progress=False, summary=runs)
    >>> ds.frequency.sel(mode="lag regressive").shape, [s.computed for s in runs]
    ((6,), [6, 0])
    """
    entered = time.perf_counter()
    study = load(spec)
    path = Path(store)
    if workers is not None and (not isinstance(workers, int) or workers < 1):
        raise StudyError(f"--workers {workers!r}: valid is an integer >= 1")
    ds, all_blocks = _made_or_resumed(path, study, chunk, restart)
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


def _made_or_resumed(path: Path, study: Study, chunk: int | None, restart: bool):
    """The store, new (or started again with ``restart``) or checked for a resume, and the
    design's blocks of ``chunk`` points."""
    if chunk is None:
        chunk = BATCHED_CHUNK if batchable(study) else CHUNK
    if not isinstance(chunk, int) or chunk < 1:
        raise StudyError(f"--chunk {chunk!r}: valid is an integer >= 1")
    _check_writable(path)
    chunk_shape, all_blocks = blocks(study.shape, chunk)
    if path.exists() and restart:
        _replaceable(path)
    if path.exists() and not restart:
        return checked_store(path, study, chunk_shape), all_blocks
    create_store(path, study, chunk_shape)
    return open(path), all_blocks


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
