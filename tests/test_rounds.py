"""Computations in rounds on the Dask workers (rotorbody/report/figures/_parallel.py,
``run_rounds``): each computation gets its own results in order, as in this process, and its
next round goes out as soon as its own last round is done, not when every computation's is.

The cluster is a ``LocalCluster`` of two worker processes on 127.0.0.1.
"""

import io
import operator
import time

import pytest

from rotorbody.report.figures._parallel import Progress, dask_session, run_rounds


def _doubling(start: int, rounds: int, log: list):
    """Rounds whose tasks depend on the last round's results."""
    values = [start, start + 1]
    for k in range(rounds):
        values = yield [(operator.mul, v, 2) for v in values]
        log.append((start, k, list(values)))
    return values


def _slow(log: list):
    yield [(time.sleep, 3.0)]
    log.append("slow done")


def _quick(log: list):
    for k in range(3):
        yield [(operator.add, k, 1)]
        log.append(f"quick round {k}")


def test_rounds_on_the_workers_equal_rounds_in_this_process(monkeypatch):
    logs = {}
    for count in ("1", "2"):
        monkeypatch.setenv("ROTORBODY_WORKERS", count)
        log: list = []
        with dask_session():
            run_rounds([_doubling(1, 3, log), _doubling(10, 2, log), _doubling(5, 0, log)])
        logs[count] = sorted(log)
    assert logs["1"] == logs["2"]
    assert (1, 2, [8, 16]) in logs["2"] and (10, 1, [40, 44]) in logs["2"]


def test_a_slow_round_does_not_hold_back_another_computation(monkeypatch):
    monkeypatch.setenv("ROTORBODY_WORKERS", "2")
    log: list = []
    with dask_session():
        run_rounds([_doubling(0, 1, [])])  # the workers started
        run_rounds([_slow(log), _quick(log)])
    # rounds in lockstep would give quick round 1 only after the slow task: here the quick
    # computation's three rounds all finish on the other worker while it sleeps
    assert log == ["quick round 0", "quick round 1", "quick round 2", "slow done"]


def test_a_failing_task_stops_the_rounds_with_its_error(monkeypatch):
    monkeypatch.setenv("ROTORBODY_WORKERS", "2")

    def failing():
        yield [(operator.truediv, 1, 0)]

    with dask_session(), pytest.raises(ZeroDivisionError):
        run_rounds([failing(), _doubling(1, 2, [])])


def test_an_open_ended_count_says_what_is_known_so_far():
    log = io.StringIO()
    progress = Progress(0, "sweep", log, open_ended=True)
    progress.total = 120
    for _ in range(100):
        progress.step()
    progress.finish()
    lines = log.getvalue().splitlines()
    assert len(lines) == 3  # one line at every 50 points, then the last
    assert "100/120 points (found so far)" in lines[-1] and "s left" not in lines[-1]


def test_the_local_clusters_workers_run_without_the_statistical_profiler():
    # Dask's profiler samples each task's stack every 10 ms under the GIL: with it an analysis
    # ran 3-11 % slower on a worker than in the command's process (benchmarks/bench_study.py)
    import dask
    from distributed import Client

    from rotorbody.engine import local_cluster

    here = dask.config.get("distributed.worker.profile.enabled")
    with local_cluster(1) as cluster, Client(cluster) as client:
        enabled = client.run(lambda: dask.config.get("distributed.worker.profile.enabled"))
        histories = client.run(lambda dask_worker: len(dask_worker.profile_history))
    assert list(enabled.values()) == [False]
    assert list(histories.values()) == [0]
    assert dask.config.get("distributed.worker.profile.enabled") == here  # this one's as it was
