"""Independent pieces of a figure's computation on every core, through Dask.

The report's sweeps are many independent eigenvalue problems; :func:`parallel_map` spreads
them over the worker processes of a Dask cluster (``dask.distributed``): the default client
when there is one (a notebook's, or a cluster's), else the cluster of the enclosing
:func:`dask_session`, else a ``LocalCluster`` for this call alone. A ``LocalCluster``
listens on 127.0.0.1 only, and its workers exit when their parent dies, even by ``kill -9``
(each watches a pipe from the parent; tests/test_report_faults.py checks it).

``function`` must be a module-level function and its arguments picklable.
``ROTORBODY_WORKERS=1`` runs everything in this process (for profiling and debugging).
"""

from __future__ import annotations

import contextlib
import contextvars
from collections.abc import Callable, Generator, Iterable, Iterator, Sequence
from typing import Any

from comparisons.engine import Progress, local_cluster, workers

__all__ = ["Progress", "call", "dask_session", "parallel_map", "run_rounds", "workers"]


class _Session:
    """A cluster started on first use and closed with the session."""

    def __init__(self) -> None:
        self._cluster = None
        self._client = None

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
    """``[function(*a) for a in arguments]``, in order, computed on the Dask workers, with a
    :class:`Progress` line on stderr for more than one point (``what`` names the work)."""
    arguments = list(arguments)
    count = min(workers(), len(arguments))
    progress = Progress(len(arguments), what or getattr(function, "__name__", "points"))
    if count <= 1:
        out = []
        for a in arguments:
            out.append(function(*a))
            progress.step()
        return out
    client = _default_client()
    if client is not None:
        return _gather(client, function, arguments, progress)
    session = _SESSION.get()
    if session is not None:
        return _gather(session.client(workers()), function, arguments, progress)
    with contextlib.ExitStack() as stack:
        from distributed import Client

        cluster = stack.enter_context(local_cluster(count))
        client = stack.enter_context(Client(cluster, set_as_default=False))
        return _gather(client, function, arguments, progress)


Rounds = Generator[list[tuple], list, Any]
"""A computation in rounds: a generator that yields a round of tasks ``(function, *args)``
and is sent back their results, in order, until it returns (:func:`run_rounds`)."""


def run_rounds(works: Sequence[Rounds], what: str = "") -> None:
    """Run independent computations in rounds (:data:`Rounds`) on the Dask workers, each
    round submitted as soon as its own computation's last round is done: one computation's
    few or slow tasks do not leave the workers idle while the others have work. The
    progress line counts the tasks submitted so far. ``ROTORBODY_WORKERS=1``: in this
    process, one computation's round after another."""
    works = list(works)
    progress = Progress(0, what or "tasks", open_ended=True)
    if workers() <= 1:
        _rounds_here(works, progress)
    else:
        client = _default_client()
        if client is None and _SESSION.get() is not None:
            client = _SESSION.get().client(workers())
        with contextlib.ExitStack() as stack:
            if client is None:
                from distributed import Client

                cluster = stack.enter_context(local_cluster(workers()))
                client = stack.enter_context(Client(cluster, set_as_default=False))
            _rounds_on(client, works, progress)
    progress.finish()


def _next_round(work: Rounds, results) -> list[tuple] | None:
    """Send ``results`` to ``work`` (None: start it): its next round, or None at its end."""
    try:
        return work.send(results)
    except StopIteration:
        return None


def _rounds_here(works: list[Rounds], progress: Progress) -> None:
    pending = [(w, r) for w in works if (r := _next_round(w, None)) is not None]
    while pending:
        work, round_ = pending.pop(0)
        progress.total += len(round_)
        results = []
        for function, *arguments in round_:
            results.append(function(*arguments))
            progress.step()
        if (after := _next_round(work, results)) is not None:
            pending.append((work, after))


def _rounds_on(client, works: list[Rounds], progress: Progress) -> None:
    from distributed import as_completed

    done = as_completed(loop=client.loop)  # (without a loop it asks for a default client)
    where: dict[str, tuple[int, int]] = {}  # a future's key -> (computation, position)
    results: dict[int, list] = {}
    left: dict[int, int] = {}

    def submit(index: int, round_: list[tuple] | None) -> None:
        while round_ is not None and not round_:  # an empty round: its results at once
            round_ = _next_round(works[index], [])
        if round_ is None:
            return
        progress.total += len(round_)
        results[index], left[index] = [None] * len(round_), len(round_)
        for position, (function, *arguments) in enumerate(round_):
            future = client.submit(function, *arguments, pure=False)
            where[future.key] = (index, position)
            done.add(future)

    for index, work in enumerate(works):
        submit(index, _next_round(work, None))
    for future in done:
        index, position = where.pop(future.key)
        results[index][position] = future.result()
        progress.step()
        left[index] -= 1
        if not left[index]:
            submit(index, _next_round(works[index], results.pop(index)))


def _gather(client, function: Callable, arguments: list, progress: Progress) -> list:
    futures = [client.submit(function, *a, pure=False) for a in arguments]
    out = []
    for future in futures:  # in order: the count lags the fastest workers at most a little
        out.append(future.result())
        progress.step()
    return out
