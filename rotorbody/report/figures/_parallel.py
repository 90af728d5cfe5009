"""Independent pieces of a figure's computation on every core, through Dask.

The report's sweeps are many independent eigenvalue problems; :func:`parallel_map` spreads
them over the worker processes of a Dask cluster (``dask.distributed``): the default client
when there is one (a notebook's, or a cluster's), else the cluster of the enclosing
:func:`dask_session`, else a ``LocalCluster`` for this call alone. A ``LocalCluster``
listens on 127.0.0.1 only, and its workers exit when their parent dies, even by ``kill -9``
(each watches a pipe from the parent; tests/test_report_faults.py checks it).

:func:`run_rounds` runs computations that go in rounds of tasks (a tracked sweep: its
values, then the half steps its tracker asks for, ...), each computation's next round as
soon as its own is done; :func:`parallel_map` is one round. Inside :func:`tasks_kept_in`
(the report, per figure) every finished task's result is kept on disk, so a killed report
resumes without computing those again.

``function`` must be a module-level function and its arguments picklable.
``ROTORBODY_WORKERS=1`` runs everything in this process (for profiling and debugging).
"""

from __future__ import annotations

import contextlib
import contextvars
import hashlib
import os
import pickle
import tempfile
from collections.abc import Callable, Generator, Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any

from rotorbody.engine import Progress, local_cluster, workers

__all__ = [
    "KeptTasks",
    "Progress",
    "call",
    "dask_session",
    "parallel_map",
    "run_rounds",
    "tasks_kept_in",
    "workers",
]


class _Session:
    """A cluster started on first use and closed with the session."""

    def __init__(self) -> None:
        self._cluster: Any = None
        self._client: Any = None

    def client(self, count: int):
        if self._client is None:
            from distributed import Client

            self._cluster = local_cluster(count)
            self._client = Client(self._cluster, set_as_default=False)
        return self._client

    def close(self) -> None:
        if self._client is not None:
            self._client.close()
            self._cluster.close()
        self._client = self._cluster = None


_SESSION: contextvars.ContextVar[_Session | None] = contextvars.ContextVar(
    "rotorbody_dask_session", default=None
)


@contextlib.contextmanager
def dask_session() -> Iterator[None]:
    """Share one local cluster among the :func:`parallel_map` calls inside the block (the
    report: the workers start once, and only if a figure is computed)."""
    session = _Session()
    token = _SESSION.set(session)
    try:
        yield
    finally:
        _SESSION.reset(token)
        session.close()


def _default_client():
    try:
        from distributed import default_client

        return default_client()
    except ValueError:  # no client in this process
        return None


def call(function: Callable, *arguments):
    """``function(*arguments)``: with :func:`parallel_map`, tasks of different functions,
    ``parallel_map(call, [(f, *args), (g, *args), ...])``."""
    return function(*arguments)


def parallel_map(function: Callable, arguments: Iterable[Sequence], what: str = "") -> list:
    """``[function(*a) for a in arguments]``, in order, computed on the Dask workers (one
    round of :func:`run_rounds`), with a :class:`Progress` line on stderr."""
    arguments = list(arguments)
    out: list = []

    def work():
        out.extend((yield [(function, *a) for a in arguments]))

    run_rounds([work()], what or getattr(function, "__name__", "points"), total=len(arguments))
    return out


Rounds = Generator[list[tuple], list, Any]
"""A computation in rounds: a generator that yields a round of tasks ``(function, *args)``
and is sent back their results, in order, until it returns (:func:`run_rounds`)."""


def run_rounds(works: Sequence[Rounds], what: str = "", total: int | None = None) -> None:
    """Run independent computations in rounds (:data:`Rounds`) on the Dask workers, each
    round submitted as soon as its own computation's last round is done: one computation's
    few or slow tasks do not leave the workers idle while the others have work. The
    progress line counts the tasks submitted so far (of ``total`` where it is known).
    ``ROTORBODY_WORKERS=1``, or a single task: in this process, one round after another.
    Inside :func:`tasks_kept_in` each finished task's result is kept on disk and a task
    found there is not computed again (a killed report resumes)."""
    works = list(works)
    progress = Progress(total or 0, what or "tasks", open_ended=total is None)
    if workers() <= 1 or total == 1:
        _rounds_here(works, progress)
    else:
        client = _default_client()
        session = _SESSION.get()
        if client is None and session is not None:
            client = session.client(workers())
        with contextlib.ExitStack() as stack:
            if client is None:
                from distributed import Client

                cluster = stack.enter_context(local_cluster(workers()))
                client = stack.enter_context(Client(cluster, set_as_default=False))
            _rounds_on(client, works, progress)
    if total is None:
        progress.finish()


def _next_round(work: Rounds, results) -> list[tuple] | None:
    """Send ``results`` to ``work`` (None: start it): its next round, or None at its end."""
    try:
        return work.send(results)
    except StopIteration:
        return None


def _rounds_here(works: list[Rounds], progress: Progress) -> None:
    kept = _KEPT.get() or _NOTHING_KEPT
    pending = [(w, r) for w in works if (r := _next_round(w, None)) is not None]
    while pending:
        work, round_ = pending.pop(0)
        if progress.open_ended:
            progress.total += len(round_)
        results = []
        for task in round_:
            value = kept.get(task)
            if value is _MISSING:
                value = task[0](*task[1:])
                kept.put(task, value)
            results.append(value)
            progress.step()
        if (after := _next_round(work, results)) is not None:
            pending.append((work, after))


def _rounds_on(client, works: list[Rounds], progress: Progress) -> None:
    from distributed import as_completed

    done = as_completed(loop=client.loop)  # (without a loop it asks for a default client)
    where: dict[str, tuple[int, int]] = {}  # a future's key -> (computation, position)
    results: dict[int, list] = {}
    left: dict[int, int] = {}

    kept = _KEPT.get() or _NOTHING_KEPT
    tasks: dict[str, tuple] = {}

    def submit(index: int, round_: list[tuple] | None) -> None:
        while round_ is not None:
            if progress.open_ended:
                progress.total += len(round_)
            values = [kept.get(t) for t in round_]
            for value in values:
                if value is not _MISSING:
                    progress.step()
            if all(value is not _MISSING for value in values):  # kept (or empty): at once
                round_ = _next_round(works[index], values)
                continue
            results[index] = values
            left[index] = sum(value is _MISSING for value in values)
            for position, task in enumerate(round_):
                if values[position] is _MISSING:
                    future = client.submit(task[0], *task[1:], pure=False)
                    where[future.key], tasks[future.key] = (index, position), task
                    done.add(future)
            return

    for index, work in enumerate(works):
        submit(index, _next_round(work, None))
    for future in done:
        index, position = where.pop(future.key)
        value = future.result()
        kept.put(tasks.pop(future.key), value)
        results[index][position] = value
        progress.step()
        left[index] -= 1
        if not left[index]:
            submit(index, _next_round(works[index], results.pop(index)))


_MISSING = object()


class KeptTasks:
    """Finished tasks' results in a folder, one file per task: the SHA-256 of the pickled
    task ``(function, *args)`` names it, and the file holds the SHA-256 of its pickled result
    before the result. A file is written aside and renamed into place; one that fails its
    checksum or does not unpickle is deleted and the task computed again."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        folder.mkdir(parents=True, exist_ok=True)
        for stale in folder.glob(".*.tmp"):  # a write killed midway
            stale.unlink(missing_ok=True)
        self._before = {p.name for p in folder.glob("*.pickle")}
        self.found = 0
        """Tasks taken from files an earlier run left (a repeated task of this run is taken
        from its file too, and not counted)."""

    def _path(self, task: tuple) -> Path | None:
        try:
            blob = pickle.dumps(_keyed(task), protocol=5)
        except Exception:  # an unpicklable task is not kept
            return None
        return self.folder / f"{hashlib.sha256(blob).hexdigest()}.pickle"

    def get(self, task: tuple):
        path = self._path(task)
        if path is None or not path.exists():
            return _MISSING
        data = path.read_bytes()
        digest, body = data[:64], data[64:]
        try:
            if hashlib.sha256(body).hexdigest().encode() != digest:
                raise ValueError("checksum")
            value = pickle.loads(body)
        except Exception:
            path.unlink(missing_ok=True)
            return _MISSING
        self.found += path.name in self._before
        return value

    def put(self, task: tuple, value) -> None:
        path = self._path(task)
        if path is None:
            return
        try:
            body = pickle.dumps(value, protocol=5)
        except Exception:
            return
        handle, temporary = tempfile.mkstemp(
            dir=self.folder, prefix=f".{path.name}.", suffix=".tmp"
        )
        with os.fdopen(handle, "wb") as stream:
            stream.write(hashlib.sha256(body).hexdigest().encode() + body)
        os.replace(temporary, path)


class _NothingKept:
    """Outside :func:`tasks_kept_in`: no task is found and none is kept."""

    def get(self, task: tuple):
        return _MISSING

    def put(self, task: tuple, value) -> None:
        pass


_NOTHING_KEPT = _NothingKept()
_KEPT: contextvars.ContextVar[KeptTasks | None] = contextvars.ContextVar(
    "rotorbody_kept_tasks", default=None
)


@contextlib.contextmanager
def tasks_kept_in(folder: Path) -> Iterator[KeptTasks]:
    """Keep every task's result that :func:`run_rounds` (and :func:`parallel_map`) finish
    inside the block in ``folder`` (:class:`KeptTasks`), and take the ones already there."""
    kept = KeptTasks(folder)
    token = _KEPT.set(kept)
    try:
        yield kept
    finally:
        _KEPT.reset(token)


def _keyed(task):
    """A task as it is keyed on disk: an argument with a ``task_key()`` (a sweep value's
    starting neighbours, whose pickle is not the same after a round trip through the disk)
    stands for that key."""
    if hasattr(task, "task_key"):
        return ("task_key", task.task_key())
    if isinstance(task, tuple):
        return tuple(_keyed(x) for x in task)
    return task
