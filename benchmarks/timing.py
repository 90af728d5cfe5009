"""Timing helper shared by the benchmarks."""

from __future__ import annotations

import statistics
import time


def median_seconds(f, repeat: int) -> float:
    """Median wall time of ``repeat`` calls of ``f()``, in seconds."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return statistics.median(times)
