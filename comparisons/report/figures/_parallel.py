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
import logging
import os
import sys
import time
from collections.abc import Callable, Iterable, Iterator, Sequence


def workers() -> int:
    """The number of worker processes: ``ROTORBODY_WORKERS`` if set (a positive integer),
    else the cores this process may use."""
    value = os.environ.get("ROTORBODY_WORKERS")
    if value is None:
        return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    if not value.isdigit() or int(value) < 1:
        raise ValueError(f"ROTORBODY_WORKERS={value!r}: valid is a positive integer")
    return int(value)


def _local_cluster(count: int):
    from distributed import LocalCluster

    return LocalCluster(
        n_workers=count,
        threads_per_worker=1,  # the work is NumPy in Python loops: processes, not threads
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
        silence_logs=logging.ERROR,
    )


class _Session:
    """A cluster started on first use and closed with the session."""

    def __init__(self) -> None:
        self._cluster = None
        self._client = None

    def client(self, count: int):
        if self._client is None:
            from distributed import Client

            self._cluster = _local_cluster(count)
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


class Progress:
    """Points done of a total on stderr: a bar redrawn in place on a terminal (at most four
    times a second), otherwise a line at every further tenth, with the rate and the time left.
    """

    def __init__(self, total: int, what: str, stream=None) -> None:
        self.total, self.what, self.done = total, what, 0
        self.stream = stream or sys.stderr
        self.start = self.shown = time.monotonic()
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.tenth = 0

    def step(self) -> None:
        self.done += 1
        now = time.monotonic()
        tenth = 10 * self.done // self.total
        if self.tty and (now - self.shown > 0.25 or self.done == self.total):
            self.stream.write("\r" + self.line(now))
            if self.done == self.total:
                self.stream.write("\n")
        elif not self.tty and tenth > self.tenth:
            self.stream.write(self.line(now) + "\n")
        else:
            return
        self.tenth, self.shown = tenth, now
        self.stream.flush()

    def line(self, now: float) -> str:
        elapsed = max(now - self.start, 1e-9)
        rate = self.done / elapsed
        left = (self.total - self.done) / rate if rate > 0 else float("inf")
        filled = 24 * self.done // self.total
        return (
            f"  {self.what} [{'#' * filled}{'.' * (24 - filled)}] {self.done}/{self.total} "
            f"points, {rate:.1f}/s, {left:.0f} s left"
        )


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

        cluster = stack.enter_context(_local_cluster(count))
        client = stack.enter_context(Client(cluster, set_as_default=False))
        return _gather(client, function, arguments, progress)


def _gather(client, function: Callable, arguments: list, progress: Progress) -> list:
    futures = [client.submit(function, *a, pure=False) for a in arguments]
    out = []
    for future in futures:  # in order: the count lags the fastest workers at most a little
        out.append(future.result())
        progress.step()
    return out
