"""Design studies on the Dask engine (rotorbody/studies/): throughput and overhead.

    python3 benchmarks/bench_study.py            # the three analyses, 1 and 2 workers
    python3 benchmarks/bench_study.py --million  # and a 10^6-point in-vacuo study's memory
    python3 benchmarks/bench_study.py --scale    # the client's memory against the study's size

For each analysis (in-vacuo MBC, the batched path of max_real alone; MBC about the hover trim
with thrust; Floquet about the propulsive trim at mu = 0.2) it prints the time per point of
calling the analysis directly (``rotorbody.studies.evaluate`` in this process, on the same
blocks of points as the engine's tasks: the trims continue along a block), then points
per second of ``study.run`` on a LocalCluster of 1 and of 2 workers (127.0.0.1), timed in the
same run: the engine's overhead per point (goal <= 5 % for points of >= 10 ms) and the
1 -> 2 worker efficiency (goal >= 80 %). The overhead is given twice: one worker's wall time
from the first task on (``Summary.seconds``) against the analyses' own time on that worker
(``analysis_seconds``), within one run, so the machine's drift does not enter it; and
against the direct call, which also counts an analysis that runs slower on a worker. The
store's making before the first task (``setup_seconds``, with the base point's modes) is a
cost per run, printed apart. The clusters are started before the timing (``client=``), and
the three timings are taken in turn, three rounds of them (:data:`ROUNDS`), with medians.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

# The direct call runs with the workers' BLAS: Dask starts its workers with one thread each
# (distributed.nanny.pre-spawn-environ); with two, this process's Floquet analyses used both
# cores (CPU time twice the wall time), which is no baseline for one worker on one core.
for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_name] = "1"

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from timing import median_seconds  # noqa: E402

from rotorbody import studies as study  # noqa: E402
from rotorbody.engine import local_cluster  # noqa: E402
from rotorbody.studies.store import mode_labels  # noqa: E402

CASES = {
    "in-vacuo MBC (max_real, batched)": (
        {"condition": "ground", "outputs": ["max_real"]},
        {"lock_number": 0.0},
        32768,
        4096,  # the default for a batched study (study.BATCHED_CHUNK)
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


def _direct(spec: dict, chunk: int) -> float:
    """Seconds per point of the analysis called directly, in this process, on the same blocks
    of points as the engine's tasks: each block's trims continue from point to point and
    start alone at its first, in both (one timing: the rounds of :func:`main` repeat it)."""
    loaded = study.load(spec)
    labels = mode_labels(loaded)
    _, parts = study.blocks(loaded.shape, chunk)
    points = [[loaded.values_at(i) for i in part.indices()] for part in parts]
    study.evaluate(loaded, points[0][:2], labels)  # warm: the generated code loaded

    def every_block():
        for block in points:
            study.evaluate(loaded, block, labels)

    return median_seconds(every_block, 1) / sum(map(len, points))


def _warm(spec: dict) -> None:
    """One point of ``spec`` analysed in this (worker) process: its code and systems loaded."""
    loaded = study.load(spec)
    first = (0,) * len(loaded.shape)
    study.evaluate(loaded, [loaded.values_at(first)], mode_labels(loaded))


def _engine(spec: dict, client, chunk: int) -> tuple[float, float, float]:
    """``study.run`` with ``client`` into a fresh store: seconds per point of its wall time
    from the first task on and of the analyses' own time on the workers (summed), and the
    seconds it took to make the store (with the base point's modes) before. The workers are
    warmed first, every one of them (their generated code and systems loaded: a warm-up
    study of one point is one task, which warms one worker only)."""
    folder = Path(tempfile.mkdtemp())
    one = {**spec, "axes": {"interblade_stiffness": [0.5]}}
    try:
        study.run(one, folder / "warm.zarr", client=client, chunk=chunk, progress=False)
        client.run(_warm, one)
        summary: list = []
        options = {"client": client, "chunk": chunk, "progress": False, "summary": summary}
        study.run(spec, folder / "s.zarr", **options)
        count = int(np.prod(study.load(spec).shape))
        done = summary[0]
        return done.seconds / count, done.analysis_seconds / count, done.setup_seconds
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


SCALE_CLIENT = """
import sys
from rotorbody import studies
side = int(sys.argv[2])
spec = {
    "study": {"condition": "ground", "outputs": ["max_real"]},
    "parameters": {"lock_number": 0.0},
    "axes": {
        "interblade_stiffness": {"start": 0.0, "stop": 2.0, "num": side},
        "lag_frequency": {"start": 0.2, "stop": 0.8, "num": side},
    },
}
if __name__ == "__main__":
    try:
        studies.run(spec, sys.argv[1], workers=2, progress=False)
    except KeyboardInterrupt:  # the bench's SIGINT after its minute: what is stored stays
        pass
"""
"""The client of a --scale study, run as its own process: its memory alone is measured (the
local cluster's workers are its children, not counted; its scheduler runs in it, counted)."""


def _client_peak(points: int, seconds: float | None) -> tuple[float, int]:
    """The peak resident memory (bytes) of a study's client process over the whole run, or
    over its first ``seconds`` (then interrupted with SIGINT, as Ctrl-C), and the points it
    stored."""
    import psutil

    folder = Path(tempfile.mkdtemp())
    script = folder / "client.py"
    script.write_text(SCALE_CLIENT)
    side = round(points**0.5)
    process = subprocess.Popen([sys.executable, str(script), str(folder / "s.zarr"), str(side)])
    me, peak, start = psutil.Process(process.pid), 0, time.monotonic()
    try:
        while process.poll() is None:
            with contextlib.suppress(psutil.Error):
                peak = max(peak, me.memory_info().rss)
            if seconds is not None and time.monotonic() - start > seconds:
                process.send_signal(signal.SIGINT)
                process.wait(timeout=120)
                break
            time.sleep(0.05)
        stored = int((study.open(folder / "s.zarr", verify=False).status.values >= 0).sum())
        return peak, stored
    finally:
        if process.poll() is None:
            process.kill()
        shutil.rmtree(folder, ignore_errors=True)


def _scale() -> None:
    """The client's peak memory for in-vacuo studies of 10^5 and 10^6 points, and of 10^8
    run for its first minute and interrupted: it is the blocks in flight, not the study."""
    rows = [(1e5, None), (1e6, None), (1e8, 60.0)]
    peaks = []
    for points, seconds in rows:
        peak, stored = _client_peak(int(points), seconds)
        peaks.append(peak)
        what = "whole" if seconds is None else f"first {seconds:.0f} s, then interrupted"
        print(
            f"{points:.0e}-point in-vacuo study ({what}): client peak {peak / 1e6:.0f} MB, "
            f"{stored} points stored"
        )
    spread = max(peaks) / min(peaks) - 1.0
    print(f"largest over smallest peak: +{spread:.0%} (goal: within 20 %)")


ROUNDS = 3
"""Rounds of the direct call, one worker and two workers in turn, per analysis: the medians
of their ratios (this machine's speed drifts by tens of per cent within minutes, and a
round's three timings share its drift)."""


def main(million: bool = False, scale: bool = False) -> None:
    from distributed import Client

    if scale:
        _scale()
        return
    for name, (head, parameters, count, chunk) in CASES.items():
        spec = _spec(head, parameters, count)
        rounds = []
        for _ in range(ROUNDS):
            # the direct call with no cluster alive: a LocalCluster's scheduler runs in this
            # process, and its event loop would take the direct call's time
            direct = _direct(spec, chunk)
            timed = {}
            for workers in (1, 2):
                with local_cluster(workers) as cluster, Client(cluster) as client:
                    timed[workers] = _engine(spec, client, chunk)
            (wall_1, inside_1, setup), (wall_2, _, _) = timed[1], timed[2]
            rounds.append((direct, wall_1, inside_1, wall_2, setup))
        direct, wall_1, inside_1, wall_2, setup = np.median(np.array(rounds), axis=0)
        # the engine's overhead per point: one worker's wall time from the first task on
        # over the analyses' own time on it, in the same run (the tasks and the writes; the
        # store's making before is a cost per run, printed apart)
        overhead = np.median([r[1] / r[2] - 1.0 for r in rounds])
        # and against the direct call in this process (the goal's reading): the worker's
        # analysis time enters it too
        against_direct = np.median([r[1] / r[0] - 1.0 for r in rounds])
        efficiency = np.median([r[1] / (2.0 * r[3]) for r in rounds])
        spread = [f"{r[1] / r[0] - 1.0:+.0%}" for r in rounds]
        print(
            f"{name:<34} direct {direct * 1e3:7.2f} ms/point, on a worker "
            f"{inside_1 * 1e3:7.2f} | 1 worker {1 / wall_1:7.1f} points/s (overhead "
            f"{overhead:+.1%} on the worker, {against_direct:+.1%} against direct; rounds "
            f"{' '.join(spread)}) | 2 workers {1 / wall_2:7.1f} points/s (efficiency "
            f"{efficiency:.0%}) | store made in {setup:.2f} s (medians of {ROUNDS} rounds)"
        )
    print("goals: overhead <= 5 % for points of >= 10 ms; 1 -> 2 workers >= 80 % efficiency")
    if million:
        _million()


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--million", action="store_true", help="the 10^6-point memory run")
    parser.add_argument("--scale", action="store_true", help="the client's memory by size")
    arguments = parser.parse_args()
    main(arguments.million, arguments.scale)
