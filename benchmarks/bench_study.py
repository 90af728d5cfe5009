"""Design studies on the Dask engine (comparisons/study.py): throughput and overhead.

    python3 benchmarks/bench_study.py            # the three analyses, 1 and 2 workers
    python3 benchmarks/bench_study.py --million  # and a 10^6-point in-vacuo study's memory

For each analysis (in-vacuo MBC, the batched path of max_real alone; MBC about the hover trim
with thrust; Floquet about the propulsive trim at mu = 0.2) it prints the time per point of
calling the analysis directly (``comparisons.study.evaluate`` in this process), then points
per second of ``study.run`` on a LocalCluster of 1 and of 2 workers (127.0.0.1), timed in the
same run: the engine's overhead per point (1 worker against direct; goal <= 5 % for points
of >= 10 ms) and the 1 -> 2 worker efficiency (goal >= 80 %). Medians of 3; a run's fixed
cost (the store's creation with the base point's modes; a one-point study) is taken apart
from the per-point times; the clusters are started before the timing (``client=``).
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from timing import median_seconds  # noqa: E402

from comparisons import study  # noqa: E402
from comparisons.engine import local_cluster  # noqa: E402

CASES = {
    "in-vacuo MBC (max_real, batched)": (
        {"condition": "ground", "outputs": ["max_real"]},
        {"lock_number": 0.0},
        2048,
        256,
    ),
    "hover MBC with thrust": (
        {"condition": "ground", "outputs": ["max_real", "real", "frequency"]},
        {},
        256,
        32,
    ),
    "forward-flight Floquet, mu 0.2": (
        {"condition": "air", "outputs": ["max_real", "real", "frequency"]},
        {"advance_ratio": 0.2},
        32,
        4,
    ),
}


def _spec(head: dict, parameters: dict, count: int) -> dict:
    return {
        "study": {"analysis": "modes", **head},
        "parameters": parameters,
        # below omega_h 1 (the flight trims near a cyclic lag frequency of 1/rev are slow)
        "axes": {"interblade_stiffness": {"start": 0.3, "stop": 0.9, "num": count}},
    }


def _direct(spec: dict, repeat: int = 3) -> float:
    """Seconds per point of the analysis called directly, in this process (median)."""
    loaded = study.load(spec)
    points = [loaded.values_at(i) for i in np.ndindex(*loaded.shape)]
    labels = study._labels(loaded)
    study.evaluate(loaded, points[:2], labels)  # warm: the generated code loaded
    return median_seconds(lambda: study.evaluate(loaded, points, labels), repeat) / len(points)


def _engine(spec: dict, client, chunk: int, repeat: int = 3) -> tuple[float, float]:
    """``study.run`` with ``client`` into fresh stores: seconds per point (the median run
    less the fixed cost, over its points) and the fixed cost of a run (the median of a
    one-point study: the store's creation with the base point's modes, opening it)."""
    folder = Path(tempfile.mkdtemp())
    one = {**spec, "axes": {"interblade_stiffness": [0.5]}}
    runs = iter(range(10**6))

    def timed(what: dict) -> float:
        store = folder / f"s{next(runs)}.zarr"
        options = {"client": client, "chunk": chunk, "progress": False, "restart": True}
        return median_seconds(lambda: study.run(what, store, **options), repeat)

    try:
        timed(one)  # warm: the workers' generated code and systems
        fixed = timed(one)
        count = int(np.prod(study.load(spec).shape))
        return (timed(spec) - fixed) / count, fixed
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def _million() -> None:
    """A 10^6-point in-vacuo study on 2 workers: the peak memory of the study's processes."""
    import psutil

    spec = {
        "study": {"condition": "ground", "outputs": ["max_real"]},
        "parameters": {"lock_number": 0.0},
        "axes": {
            "interblade_stiffness": {"start": 0.0, "stop": 2.0, "num": 1000},
            "lag_frequency": {"start": 0.2, "stop": 0.8, "num": 1000},
        },
    }
    folder = Path(tempfile.mkdtemp())
    peak, stop = [0], threading.Event()

    def sample():
        me = psutil.Process()
        while not stop.is_set():
            total = me.memory_info().rss
            for child in me.children(recursive=True):
                try:
                    total += child.memory_info().rss
                except psutil.Error:
                    pass
            peak[0] = max(peak[0], total)
            time.sleep(0.2)

    watcher = threading.Thread(target=sample, daemon=True)
    watcher.start()
    start = time.perf_counter()
    try:
        summary: list = []
        study.run(spec, folder / "m.zarr", workers=2, chunk=8192, summary=summary)
        seconds = time.perf_counter() - start
    finally:
        stop.set()
        watcher.join()
        shutil.rmtree(folder, ignore_errors=True)
    print(
        f"10^6-point in-vacuo study, 2 workers: {seconds:.0f} s ({1e6 / seconds:.0f} points/s), "
        f"peak memory of the study's processes {peak[0] / 2**30:.2f} GiB (goal 2 GB); "
        f"{summary[0].line()}"
    )


def main(million: bool = False) -> None:
    from distributed import Client

    rows = []
    for name, (head, parameters, count, chunk) in CASES.items():
        spec = _spec(head, parameters, count)
        direct = _direct(spec)
        timings, fixed = {}, {}
        for workers in (1, 2):
            with local_cluster(workers) as cluster, Client(cluster) as client:
                timings[workers], fixed[workers] = _engine(spec, client, chunk)
        overhead = timings[1] / direct - 1.0
        efficiency = timings[1] / (2.0 * timings[2])
        rows.append((name, direct, timings, overhead, efficiency))
        print(
            f"{name:<34} direct {direct * 1e3:8.2f} ms/point | 1 worker {1 / timings[1]:8.1f} "
            f"points/s (overhead {overhead:+.1%}) | 2 workers {1 / timings[2]:8.1f} points/s "
            f"(efficiency {efficiency:.0%}) | fixed cost per run {fixed[1]:.2f} s, "
            f"{fixed[2]:.2f} s"
        )
    print("goals: overhead <= 5 % for points of >= 10 ms; 1 -> 2 workers >= 80 % efficiency")
    if million:
        _million()


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--million", action="store_true", help="the 10^6-point memory run")
    main(parser.parse_args().million)
