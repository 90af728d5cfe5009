"""Floquet benchmarks (issue 3): Magnus-6 monodromy against scipy's solve_ivp in the same run.

Run: ``python3 benchmarks/bench_floquet.py``.

1. The Nb = 3 rotor-body system in ground contact, in vacuo, rotating blade coordinates
   (16 states, period 2 pi / Omega_R), with interblade stiffness and dampers. A "Floquet point"
   is everything one parameter point needs: the zero-state linearisation as a trigonometric
   polynomial (``periodic_linearization``), the monodromy and its eigenvalues. The full
   labelled analysis (``floquet_modes``: periodic eigenvectors, frequency identification,
   labels) is timed too.
2. A generic smooth 16-state periodic system, A(t) = A0 + A1 cos t + B1 sin t + A2 cos 2t with
   random matrices (seeded), through the generic ``monodromy``.

The reference multipliers for both: solve_ivp's DOP853 at rtol 1e-13 (atol 1e-15) integrating
all 16 columns of the identity at once, with the same (fastest available) A(t). The Magnus
step count is the smallest of 8, 12, 16, 24, 32, ... whose multipliers agree with the
reference to 1e-8 (relative to max(1, |lambda|)). The baselines: solve_ivp's RK45 on the same
A(t) at rtol 1e-8 (atol 1e-10), the Magnus path's accuracy, and at rtol 1e-10 (atol 1e-12),
each with its own distance to the reference (before 2026-12-24 only the second was timed,
against a Magnus path held to 1e-8: a baseline more accurate than the path it was compared
with). Reported: median wall times in this run and their ratios. Targets: <= 5 ms per point
and >= 50x.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from timing import median_seconds  # noqa: E402

from rotorbody.model.params import RotorBodyParameters  # noqa: E402
from rotorbody.model.system import RotorBodySystem  # noqa: E402
from rotorbody.numerics.floquet import monodromy  # noqa: E402
from rotorbody.stability.floquet_modes import floquet_modes  # noqa: E402

STEP_COUNTS = (8, 12, 16, 24, 32, 48, 64, 96, 128, 256)


def _integrator(a, period, n, method="RK45", rtol=1e-10, atol=1e-12):
    """solve_ivp's monodromy of x' = A(t) x (all columns at once), as a function to time."""

    def rhs(t, y):
        return (a(t) @ y.reshape(n, n)).ravel()

    def run():
        sol = solve_ivp(rhs, (0.0, period), np.eye(n).ravel(), method=method, rtol=rtol, atol=atol)
        return sol.y[:, -1].reshape(n, n)

    return run


def _reference_multipliers(a, period, n):
    return np.linalg.eigvals(_integrator(a, period, n, "DOP853", 1e-13, 1e-15)())


def _baselines(a, period, n, multipliers, fast: float) -> str:
    """RK45 at rtol 1e-8 and 1e-10: each one's time, ratio to ``fast`` and distance."""
    parts = []
    for rtol in (1e-8, 1e-10):
        run = _integrator(a, period, n, "RK45", rtol, rtol * 1e-2)
        seconds = median_seconds(run, 3)
        error = _distance(np.linalg.eigvals(run()), multipliers)
        parts.append(
            f"solve_ivp RK45 rtol {rtol:.0e} {seconds * 1e3:.0f} ms (within {error:.1e}), "
            f"ratio {seconds / fast:.0f}x"
        )
    return "; ".join(parts) + " (target >= 50x)"


def _distance(values, reference):
    """Largest distance from a multiplier to its nearest reference one, relative to
    max(1, |reference|)."""
    d = np.abs(values[:, None] - reference[None, :]) / np.maximum(1.0, np.abs(reference))
    return float(d.min(axis=1).max())


def _matched(point, multipliers):
    """The smallest step count whose multipliers match the reference to 1e-8."""
    for steps in STEP_COUNTS:
        error = _distance(np.linalg.eigvals(point(steps)), multipliers)
        if error < 1e-8:
            return steps, error
    raise RuntimeError("no step count reached 1e-8")


def rotor_body() -> None:
    p = RotorBodyParameters(
        lock_number=0.0, interblade_stiffness=0.5, interblade_damping=0.02, lag_damping=0.01
    )
    system = RotorBodySystem(p, "ground")
    period = 2.0 * math.pi / p.rotor_speed
    n = 2 * system.n_dofs
    fast_a = system.periodic_linearization().state_matrix
    multipliers = _reference_multipliers(fast_a, period, n)

    def point(steps):
        lin = system.periodic_linearization()
        return monodromy(lin.state_matrix, period, steps=steps)

    steps, error = _matched(point, multipliers)
    t_point = median_seconds(lambda: np.linalg.eigvals(point(steps)), 50)
    t_modes = median_seconds(lambda: floquet_modes(system, steps=steps), 20)
    print(
        f"rotor-body Floquet point (Nb = 3, ground, {n} states): {steps} Magnus-6 steps, "
        f"{t_point * 1e3:.2f} ms median (multipliers within {error:.1e} of DOP853; "
        f"target <= 5 ms); labelled floquet_modes {t_modes * 1e3:.2f} ms;\n  "
        + _baselines(fast_a, period, n, multipliers, t_point)
    )


def generic() -> None:
    rng = np.random.default_rng(2026)
    n = 16
    a0, a1, b1, a2 = rng.standard_normal((4, n, n)) * np.array([0.5, 0.3, 0.3, 0.2])[:, None, None]

    def a(t):
        t = np.asarray(t, dtype=float)[..., None, None]
        return a0 + a1 * np.cos(t) + b1 * np.sin(t) + a2 * np.cos(2.0 * t)

    period = 2.0 * math.pi
    multipliers = _reference_multipliers(a, period, n)
    steps, error = _matched(lambda s: monodromy(a, period, steps=s), multipliers)
    t_magnus = median_seconds(lambda: monodromy(a, period, steps=steps), 50)
    print(
        f"generic smooth periodic system ({n} states): {steps} Magnus-6 steps, "
        f"{t_magnus * 1e3:.2f} ms median (multipliers within {error:.1e} of DOP853);\n  "
        + _baselines(a, period, n, multipliers, t_magnus)
    )


if __name__ == "__main__":
    rotor_body()
    generic()
