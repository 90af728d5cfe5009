"""Floquet benchmark: the generic Magnus-6 monodromy against scipy's solve_ivp (issue 3).

Run: ``python3 benchmarks/bench_floquet.py``. System: the Nb = 3 rotor-body system in ground
contact, in vacuo, rotating blade coordinates (16 states, periodic with the rotor period
2 pi / Omega_R), with interblade stiffness and dampers. Reference: solve_ivp (RK45,
rtol = atol = 1e-10) integrating all 16 columns of the identity at once. The Magnus step count
is the smallest power of two whose multipliers agree with the reference to 1e-8. Reported:
median wall times in the same run and their ratio.
"""

from __future__ import annotations

import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from analytic.floquet import monodromy  # noqa: E402
from analytic.params import RotorBodyParameters  # noqa: E402
from analytic.system import RotorBodySystem  # noqa: E402


def _median_seconds(f, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    p = RotorBodyParameters(
        lock_number=0.0, interblade_stiffness=0.5, interblade_damping=0.02, lag_damping=0.01
    )
    system = RotorBodySystem(p, "ground")
    period = 2.0 * math.pi / p.rotor_speed
    n = 2 * system.n_dofs

    def rhs(t, y):
        return (system.state_matrix(t) @ y.reshape(n, n)).ravel()

    def reference():
        sol = solve_ivp(
            rhs, (0.0, period), np.eye(n).ravel(), method="RK45", rtol=1e-10, atol=1e-10
        )
        return sol.y[:, -1].reshape(n, n)

    exact = reference()
    multipliers = np.sort_complex(np.linalg.eigvals(exact))
    steps = 4
    while True:
        phi = monodromy(system.state_matrix, period, steps=steps)
        error = np.abs(np.sort_complex(np.linalg.eigvals(phi)) - multipliers).max()
        if error < 1e-8 or steps > 4096:
            break
        steps *= 2
    t_magnus = _median_seconds(lambda: monodromy(system.state_matrix, period, steps=steps), 30)
    t_ivp = _median_seconds(reference, 3)
    print(
        f"rotor-body Floquet point (Nb = 3, ground, 16 states): Magnus-6 with {steps} steps "
        f"{t_magnus * 1e3:.2f} ms median (multipliers within {error:.1e} of the reference; "
        f"target <= 5 ms); solve_ivp RK45 rtol 1e-10 {t_ivp * 1e3:.0f} ms; "
        f"ratio {t_ivp / t_magnus:.0f}x (target >= 50x)"
    )


if __name__ == "__main__":
    main()
