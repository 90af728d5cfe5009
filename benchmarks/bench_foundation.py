"""Foundation benchmarks: cold derivation, warm load, in-vacuo modes per point.

Run: ``python3 benchmarks/bench_foundation.py`` (about a minute). Targets (issue 2): cold
derivation <= 60 s, warm load <= 1 s, in-vacuo modes of the baseline <= 5 ms per point after
load. Cold and warm are timed in fresh interpreters with a private cache folder; the per-point
time is also given as a ratio to the bare eigen-solution of the same-size state matrix measured
in the same run (the machine-speed baseline).
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CHILD = """
import json, time
t0 = time.perf_counter()
from rotorbody.model.codegen import load_model
out = {}
for ordering in ("eps2", "exact"):
    start = time.perf_counter()
    m = load_model("rigid", ordering)
    out[ordering] = {"seconds": time.perf_counter() - start, "derived": m.derivation_seconds}
out["total"] = time.perf_counter() - t0
print(json.dumps(out))
"""


def _child(cache: str) -> dict:
    env = dict(os.environ, ROTORBODY_CACHE=cache, PYTHONPATH=str(ROOT))
    run = subprocess.run(
        [sys.executable, "-c", CHILD], env=env, capture_output=True, text=True, check=True
    )
    return json.loads(run.stdout)


def main() -> None:
    with tempfile.TemporaryDirectory() as cache:
        cold = _child(cache)
        warm = _child(cache)
    print(
        f"cold derivation + code generation: eps2 {cold['eps2']['seconds']:.2f} s, "
        f"exact {cold['exact']['seconds']:.2f} s (target <= 60 s each)"
    )
    print(
        f"warm load (import + both models):  {warm['total']:.3f} s "
        f"(eps2 {warm['eps2']['seconds']:.3f} s, exact {warm['exact']['seconds']:.3f} s; "
        "target <= 1 s)"
    )

    sys.path.insert(0, str(ROOT))
    import numpy as np

    from rotorbody.analysis import in_vacuo_modes
    from rotorbody.model.params import RotorBodyParameters

    p = RotorBodyParameters(lock_number=0.0)
    in_vacuo_modes(p, "ground")  # load
    times = []
    for k in range(200):
        q = p.replace(interblade_stiffness=0.01 * (k % 100))
        start = time.perf_counter()
        in_vacuo_modes(q, "ground")
        times.append(time.perf_counter() - start)
    per_point = statistics.median(times)
    a = np.random.default_rng(0).standard_normal((16, 16))
    base = []
    for _ in range(200):
        start = time.perf_counter()
        np.linalg.eig(a)
        base.append(time.perf_counter() - start)
    baseline = statistics.median(base)
    print(
        f"in-vacuo modes, baseline in ground contact (16 states): {per_point * 1e3:.2f} ms per "
        f"point median (target <= 5 ms); {per_point / baseline:.0f}x one 16x16 eig "
        f"({baseline * 1e6:.0f} us) in the same run"
    )


if __name__ == "__main__":
    main()
