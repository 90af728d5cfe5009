"""Multibody (Exudyn) benchmarks (issue 5).

Run: ``python3 benchmarks/bench_multibody.py``. For Nb = 3 and 6, ground contact, interblade
springs and dampers:

1. one cross-model case (``rotorbody.compare.compare_modes``: the analytic MBC modes, two
   Exudyn linearisations, the multibody MBC modes and the comparison), against the analytic
   modes alone in the same run;
2. one simulated revolution of the kinematic tree (TrapezoidalIndex2, 100 and 200 steps per
   rev), from a 5-revolution run, in vacuo and (body held) with the aerodynamic loads of the
   tree's Python ``forceUserFunction`` (the slowdown is the callback's cost).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from timing import median_seconds  # noqa: E402

from rotorbody.analysis import in_vacuo_modes  # noqa: E402
from rotorbody.compare import compare_modes  # noqa: E402
from rotorbody.model.params import RotorBodyParameters  # noqa: E402
from rotorbody.multibody.flight import FlightInputs, simulate_flight  # noqa: E402
from rotorbody.multibody.simulate import simulate  # noqa: E402


def _case(nb: int) -> str:
    p = RotorBodyParameters(
        lock_number=0.0, n_blades=nb, interblade_stiffness=0.5, interblade_damping=0.02
    )
    compare_modes(p, "ground")  # warm
    t_case = median_seconds(lambda: compare_modes(p, "ground"), 7)
    t_analytic = median_seconds(lambda: in_vacuo_modes(p, "ground"), 7)
    rates = np.zeros(2 * nb + 2)
    rates[1 : 2 * nb : 2] = 0.002 * np.cos(2 * np.pi * np.arange(nb) / nb)
    per_rev = {
        steps: median_seconds(lambda s=steps: simulate(p, "ground", 5.0, s, rates=rates), 3) / 5
        for steps in (100, 200)
    }
    air = p.replace(lock_number=7.0)
    inputs = FlightInputs(
        0.2, 0.0, 0.0, np.array([0.2, 0.0, -0.01]), lambda tau, r, psi: np.full((nb, r.size), 0.05)
    )
    zero = np.zeros(2 * nb)
    vacuo = median_seconds(lambda: simulate(p, "clamped", 5.0, 100), 3)
    flight = median_seconds(
        lambda: simulate_flight(air, inputs, zero, zero, revolutions=5, steps_per_rev=100), 3
    )
    return (
        f"Nb = {nb}: cross-model case {t_case * 1e3:.1f} ms (analytic modes alone "
        f"{t_analytic * 1e3:.1f} ms, ratio {t_case / t_analytic:.1f}); simulated revolution "
        f"{per_rev[100] * 1e3:.0f} ms (100 steps/rev), {per_rev[200] * 1e3:.0f} ms (200); "
        f"clamped rotor {vacuo / 5 * 1e3:.0f} ms in vacuo, {flight / 5 * 1e3:.0f} ms with "
        f"aerodynamics (x{flight / vacuo:.2f})"
    )


def main() -> None:
    for nb in (3, 6):
        print(_case(nb))


if __name__ == "__main__":
    main()
