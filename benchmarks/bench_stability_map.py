"""Stability-map benchmark (issue 3): a 100 x 100 ground-resonance map, MBC, batched.

Run: ``python3 benchmarks/bench_stability_map.py``. The paper's baseline in vacuo with a 1 %
lag damper and 2 % body dampers, swept over interblade stiffness omega_h in [0, 1] and lag
frequency omega_xi0 in [0.2, 0.8] (10 000 points). Baseline in the same run, the same work
point by point: the map's own computation (``max_real_many``, the largest real part, one
system built once) called on one point at a time, on 100 of the points, scaled to 10 000.
The labelled point-by-point analysis (``in_vacuo_modes``: eigenvectors, frequencies, labels,
a system per point) is printed beside it with no ratio: it does more work than the map
(before 2026-12-24 it was the baseline, and the ratio counted that work).
Target: <= 10 s on 2 cores.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from rotorbody.analysis import in_vacuo_modes  # noqa: E402
from rotorbody.model.params import RotorBodyParameters  # noqa: E402
from rotorbody.model.system import RotorBodySystem  # noqa: E402
from rotorbody.stability.stability_map import max_real_many, stability_map  # noqa: E402


def main() -> None:
    base = RotorBodyParameters(
        lock_number=0.0, lag_damping=0.01, pitch_damping=0.02, roll_damping=0.02
    )
    x, y = np.linspace(0.0, 1.0, 100), np.linspace(0.2, 0.8, 100)
    stability_map(base, "interblade_stiffness", x[:2], "lag_frequency", y[:2])  # load code
    start = time.perf_counter()
    result = stability_map(base, "interblade_stiffness", x, "lag_frequency", y)
    t_map = time.perf_counter() - start
    sample = [
        base.replace(interblade_stiffness=float(x[j]), lag_frequency=float(y[j]))
        for j in range(100)
    ]
    system = RotorBodySystem(base, "ground")
    max_real_many(system, sample[:1])  # warm
    start = time.perf_counter()
    one_by_one = [max_real_many(system, [p])[0] for p in sample]
    t_points = (time.perf_counter() - start) * 100
    gap = np.abs(np.array(one_by_one) - max_real_many(system, sample)).max()
    in_vacuo_modes(sample[0], "ground")  # warm
    start = time.perf_counter()
    for p in sample:
        in_vacuo_modes(p, "ground")
    t_labelled = (time.perf_counter() - start) * 100
    print(
        f"100 x 100 ground-resonance stability map (MBC, batched): {t_map:.2f} s "
        f"(target <= 10 s); {result.unstable.mean():.0%} of the points unstable;\n"
        f"  the same computation point by point (baseline): {t_points:.1f} s "
        f"(ratio {t_points / t_map:.0f}x; largest real parts within {gap:.1e});\n"
        f"  the labelled analysis point by point (more work, no ratio): {t_labelled:.1f} s"
    )


if __name__ == "__main__":
    main()
