"""The distributed engine's shared pieces: the worker count, the local Dask cluster and the
progress line (the report's sweeps, :mod:`rotorbody.report.figures._parallel`, and the
design studies, :mod:`rotorbody.studies`).
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import sys
import threading
import time
from collections.abc import Iterator


def workers() -> int:
    """The number of worker processes: ``ROTORBODY_WORKERS`` if set (a positive integer),
    else the cores this process may use."""
    value = os.environ.get("ROTORBODY_WORKERS")
    if value is None:
        if hasattr(os, "sched_getaffinity"):
            return len(os.sched_getaffinity(0))
        return os.cpu_count() or 1
    if not value.isdigit() or int(value) < 1:
        raise ValueError(f"ROTORBODY_WORKERS={value!r}: valid is a positive integer")
    return int(value)


def local_cluster(count: int, dashboard: bool = False):
    """A ``LocalCluster`` of ``count`` single-threaded worker processes on 127.0.0.1; its
    workers exit when this process dies, even by ``kill -9``. ``dashboard``: Dask's
    dashboard (it needs bokeh) on a free loopback port, else only the scheduler's HTTP
    routes (health, metrics) there: not 8787, which another cluster (a parallel test, a
    user's) may hold.

    The workers run without Dask's statistical profiler (``distributed.worker.profile``),
    which samples the running task's stack every 10 ms under the GIL: with it, an analysis
    ran 3-11 % slower on a worker than in this process (``benchmarks/bench_study.py``); the
    dashboard's profile page is then empty. A cluster of your own keeps its configuration
    (``DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED=False`` does the same there)."""
    import dask
    from distributed import LocalCluster

    # the nannies take the configuration in force when they are made to their workers; the
    # worker processes, started with Ctrl-C ignored, leave it to this process (which closes
    # them) rather than each printing its traceback
    with dask.config.set({"distributed.worker.profile.enabled": False}), _interrupts_ignored():
        return LocalCluster(
            n_workers=count,
            threads_per_worker=1,  # the work is NumPy in Python loops: processes, not threads
            processes=True,
            host="127.0.0.1",
            dashboard_address="127.0.0.1:0" if dashboard else None,
            scheduler_kwargs={} if dashboard else {"dashboard_address": "127.0.0.1:0"},
            # the worker processes print to this process's stderr: a worker whose heartbeat
            # meets the scheduler closed by an interrupt logged an ERROR with its traceback
            # (a clean-clone CI run, SIGTERM); a task's error reaches the client as its
            # exception, and the run says what happened in one line
            silence_logs=logging.CRITICAL,
        )


@contextlib.contextmanager
def _interrupts_ignored() -> Iterator[None]:
    """SIGINT ignored for the block (processes started in it inherit that), then restored;
    nothing is changed outside the main thread, where signals cannot be set."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:  # a handler installed from C reads as None: Python's own is the nearest
        signal.signal(signal.SIGINT, signal.default_int_handler if previous is None else previous)


def in_process_cluster(threads: int = 1):
    """A ``LocalCluster`` of one worker in this process (``threads`` threads), every listener
    on 127.0.0.1: for a small study from a notebook or an example, started in a fraction of a
    second (:func:`local_cluster`'s processes take seconds; they run the analyses in parallel).

    Examples
    --------
    >>> from distributed import Client
    >>> from rotorbody.engine import in_process_cluster
    >>> with in_process_cluster() as cluster, Client(cluster) as client:
    ...     client.scheduler.address.startswith("tcp://127.0.0.1:")
    True
    """
    from distributed import LocalCluster

    return LocalCluster(
        n_workers=1,
        threads_per_worker=threads,
        processes=False,
        protocol="tcp://",
        host="127.0.0.1",
        dashboard_address="127.0.0.1:0",
        silence_logs=logging.ERROR,
    )


class Progress:
    """Points done of a total on stderr: a bar redrawn in place on a terminal (at most four
    times a second), otherwise a line at every further tenth, with the rate and the time left.

    ``open_ended``: the total grows as work is found (:func:`run_rounds`); the line gives the
    points done of those known so far and the rate, no time left (a terminal's bar is
    redrawn, otherwise a line at every 50 points), and :meth:`finish` ends it.
    """

    def __init__(self, total: int, what: str, stream=None, open_ended: bool = False) -> None:
        self.total, self.what, self.done = total, what, 0
        self.open_ended = open_ended
        self.stream = stream or sys.stderr
        self.start = self.shown = time.monotonic()
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.tenth = 0

    def step(self) -> None:
        self.done += 1
        now = time.monotonic()
        if self.open_ended:
            if self.tty and now - self.shown > 0.25:
                self.stream.write("\r" + self.line(now))
            elif not self.tty and self.done % 50 == 0:
                self.stream.write(self.line(now) + "\n")
            else:
                return
            self.shown = now
            self.stream.flush()
            return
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

    def finish(self) -> None:
        """The last line of an open-ended count (none when nothing was done)."""
        if self.done:
            self.stream.write(("\r" if self.tty else "") + self.line(time.monotonic()) + "\n")
            self.stream.flush()

    def line(self, now: float) -> str:
        elapsed = max(now - self.start, 1e-9)
        rate = self.done / elapsed
        filled = 24 * self.done // max(self.total, 1)
        bar = f"  {self.what} [{'#' * filled}{'.' * (24 - filled)}] {self.done}/{self.total} points"
        if self.open_ended:
            return f"{bar} (found so far), {rate:.1f}/s"
        left = (self.total - self.done) / rate if rate > 0 else float("inf")
        return f"{bar}, {rate:.1f}/s, {left:.0f} s left"
