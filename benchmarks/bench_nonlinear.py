"""Nonlinear-element benchmarks (issue 31): time simulations of both models.

Run: ``python3 benchmarks/bench_nonlinear.py``. The rigid rotor-body on the ground with the
saturating interblade damper (omega_h = 0.3, zeta_IB = 0.02, knee 0.01), released from a lag
disturbance of 0.01 rad on blade 1, each row timed once (the runs are long) after a warm-up
that derives and compiles the equations:

1. 100 revolutions of the analytic model's exact equations in vacuo (DOP853, rtol 1e-8 and
   1e-10, 32 samples per rev);
2. the same 100 revolutions of the Exudyn model (the law as the spring-damper's user force,
   the trapezoidal rule at 200 steps per rev, about 1e-5 in frequency: tests/test_simulation.py),
   and its time over the analytic model's at rtol 1e-8 (the same system and release; the
   analytic one is the more accurate);
3. 100 revolutions of the analytic model from the hover trim with aerodynamics (lock 7);
4. a limit-cycle branch of at least 50 cycles by harmonic balance (H = 12, pseudo-arclength
   from the Hopf point, each cycle's Floquet multipliers): the saturating damper (knee 1e-4)
   in Coleman's isotropic hub (omega_h = 0.55), continued in zeta_IB from the Hopf point;
   and one cycle at 1.5 times the critical damping by shooting (DOP853 at rtol 1e-12)
   against the same cycle by the balance, each from its own method's cycle at the branch's
   nearest point (the baseline does the same work: one converged cycle with its
   multipliers, from a start one branch step away).

5. 100 revolutions in forward flight (mu = 0.2, lock 7, the same element, from the
   propulsive trim, 32 samples per rev): the simulation (DOP853 at rtol 1e-8, each section's
   reverse-flow side held through the steps and switched at the located crossings), and as
   its baseline the same march, per revolution to the same samples and tolerances, with the
   side taken from the state at every stage (the code path before the switches; the force
   then jumps inside the steps). Each one's error at the end against the switched march at
   rtol 1e-12 is printed beside its time.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from rotorbody.analysis import simulate, trim  # noqa: E402
from rotorbody.dynamics.branches import (  # noqa: E402
    harmonic_balance_branch,
    harmonic_balance_cycle,
)
from rotorbody.dynamics.equations import simulation_equations  # noqa: E402
from rotorbody.dynamics.limit_cycles import describing_function_amplitude, limit_cycle  # noqa: E402
from rotorbody.dynamics.simulation import Disturbance  # noqa: E402
from rotorbody.dynamics.simulation import simulate as simulate_from  # noqa: E402
from rotorbody.model.params import RotorBodyParameters  # noqa: E402
from rotorbody.multibody.simulate import simulate as multibody_simulate  # noqa: E402
from rotorbody.numerics.switching import march_switched  # noqa: E402

REVOLUTIONS = 100
PARAMS = RotorBodyParameters(
    lock_number=0.0,
    interblade_stiffness=0.3,
    interblade_damping=0.02,
    element_model="saturating",
    damper_knee_rate=0.01,
)

HUB = RotorBodyParameters(
    lock_number=0.0,
    interblade_stiffness=0.55,
    flap_damping=0.01,
    lag_damping=0.005,
    hub_damping_x=0.02,
    hub_damping_y=0.02,
    element_model="saturating",
    damper_knee_rate=1e-4,
)
CRITICAL = 0.0053791183005488  # the lag regressive mode's boundary (tests/test_simulation.py)


def _seconds(f) -> float:
    start = time.perf_counter()
    f()
    return time.perf_counter() - start


def main() -> None:
    release = Disturbance(lag=0.01)
    simulate(PARAMS, "ground", release, 0.1)  # warm: derive and compile the exact equations
    analytic = {
        rtol: _seconds(
            lambda r=rtol: simulate(
                PARAMS, "ground", release, REVOLUTIONS, samples_per_rev=32, rtol=r
            )
        )
        for rtol in (1e-8, 1e-10)
    }
    nb = PARAMS.n_blades
    displacements = np.zeros(2 * nb + 2)
    displacements[1] = 0.01
    multibody_simulate(PARAMS, "ground", 0.1, 200, displacements=displacements)  # warm
    exudyn = _seconds(
        lambda: multibody_simulate(PARAMS, "ground", REVOLUTIONS, 200, displacements=displacements)
    )
    air = PARAMS.replace(lock_number=7.0)
    hover = trim(air, "ground", ordering="exact")
    simulate_from(air, "ground", release, 0.1, trim=hover)  # warm
    aero = _seconds(
        lambda: simulate_from(
            air, "ground", release, REVOLUTIONS, samples_per_rev=32, rtol=1e-8, trim=hover
        )
    )
    print(f"{REVOLUTIONS} rev, rigid rotor-body on the ground, saturating damper:")
    for rtol, seconds in analytic.items():
        print(f"  analytic, in vacuo, DOP853 rtol {rtol:g}: {seconds:.2f} s")
    print(
        f"  Exudyn, in vacuo, trapezoidal 200 steps/rev: {exudyn:.2f} s "
        f"({exudyn / analytic[1e-8]:.2f} x the analytic model at rtol 1e-8)"
    )
    print(f"  analytic, about the hover trim with aerodynamics, rtol 1e-8: {aero:.2f} s")
    _forward_flight(air.replace(advance_ratio=0.2), release)
    _branches()


def _flight_march(equations, start, rtol, switched):
    """The simulation's march (simulation._march's loop): per revolution to 32 samples."""
    x, mode, step = start, None, None
    rhs = equations.rhs if switched else (lambda t, y: equations.rhs(t, y, None))
    for k in range(REVOLUTIONS):
        span = (2 * np.pi * k, 2 * np.pi * (k + 1))
        samples = 2 * np.pi * (k + np.arange(1, 33) / 32)
        run = march_switched(
            rhs, equations.surfaces if switched else None, span, x, samples, rtol, rtol * 1e-2,
            mode, first_step=step,
        )  # fmt: skip
        assert run.success, run.message
        x, mode, step = run.end, (run.mode if switched else None), run.step
    return x


def _forward_flight(params, release) -> None:
    """Row 5 (module docstring)."""
    flight = trim(params, "air", ordering="exact")
    equations = simulation_equations(params, "air", "exact", flight)
    start = equations.start.copy()
    q, qd = release.state(equations.system.structure)
    n = q.size
    start[:n] += q
    start[n : 2 * n] += qd
    reference = _flight_march(equations, start, 1e-12, True)
    ends, seconds = {}, {}
    for switched in (True, False):
        began = time.perf_counter()
        ends[switched] = _flight_march(equations, start, 1e-8, switched)
        seconds[switched] = time.perf_counter() - began
    public = _seconds(
        lambda: simulate_from(
            params, "air", release, REVOLUTIONS, samples_per_rev=32, rtol=1e-8, trim=flight
        )
    )
    print(f"{REVOLUTIONS} rev in forward flight, mu 0.2, from the propulsive trim, rtol 1e-8:")
    for switched, label in ((True, "reverse flow switched"), (False, "baseline, sign per stage")):
        error = np.abs(ends[switched] - reference).max()
        print(f"  {label}: {seconds[switched]:.2f} s, end state within {error:.1e}")
    print(
        f"  ratio {seconds[False] / seconds[True]:.1f} x; rotorbody simulate's path (with the "
        f"history): {public:.2f} s (goal <= 2 s)"
    )


def _branches() -> None:
    harmonic_balance_branch(HUB, "interblade_damping", 0.004, 0.03, points=3)  # warm
    found = {}
    seconds = _seconds(
        lambda: found.setdefault(
            "branch",
            harmonic_balance_branch(
                HUB, "interblade_damping", 0.004, 0.03, points=64, max_amplitude=1e-3
            ),
        )
    )
    branch = found["branch"]
    count = branch.values.size
    verdict = "met" if count >= 50 and seconds <= 10.0 else "not met"
    print("limit cycles, saturating damper (knee 1e-4), isotropic hub, in zeta_IB:")
    print(
        f"  harmonic balance, H = 12, {count} cycles from the Hopf point with their "
        f"multipliers: {seconds:.2f} s ({seconds / count * 1e3:.0f} ms a cycle; goal: 50 "
        f"cycles in <= 10 s: {verdict})"
    )
    # one cycle at 1.5 x critical, each method from its own cycle at the branch's nearest
    # point (the same start distance: one step of the branch)
    value = 1.5 * CRITICAL
    nearest = float(branch.values[np.argmin(np.abs(branch.values - value))])
    start = describing_function_amplitude(CRITICAL, nearest, 0.0, 1e-4)
    neighbour = limit_cycle(HUB.replace(interblade_damping=nearest), start)  # untimed
    point = HUB.replace(interblade_damping=value)
    shooting = _seconds(lambda: limit_cycle(point, None, start=neighbour))
    balance = _seconds(lambda: harmonic_balance_cycle(HUB, branch, value))
    print(
        f"  one cycle at 1.5 x critical from the cycle at {nearest / CRITICAL:.4f} x: shooting "
        f"{shooting:.2f} s, harmonic balance {balance:.3f} s ({shooting / balance:.0f} x)"
    )


if __name__ == "__main__":
    main()
