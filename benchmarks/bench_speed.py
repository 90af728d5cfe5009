"""Issue 18's table: each row's time now against its goal, measured in one run.

Run: ``python3 benchmarks/bench_speed.py [--all | --monodromy | --compiled]`` (``--all`` adds
the elastic-4 trims, about 4 minutes; ``--monodromy`` runs row 5 alone, ``--compiled`` row 6
alone). Warm: the generated code loaded
and each case run once before it is timed. Medians of a few calls; read them as ratios on a
shared machine.

Rows:
1. propulsive trim, mu = 0.2, rigid blade (Newton multiple shooting, 24 RK4 steps per rev,
   over 1/Nb rev by the cyclic symmetry), against single shooting over 1/Nb rev and over the
   whole revolution (the previous algorithms) in the same run, with the controls' distance,
   and the default trim's distance to a converged 192-step trim.
   The same trim per point of a batch of 16 (``rotorbody.trim.batched.propulsive_trims`` over
   an omega_h sweep, single shooting in lockstep), and continued along the 16 (each trim
   from the last, as ``modes_many`` does), against those 16 trimmed one by one in the same
   run;
2. trim + Floquet modes at mu = 0.2 (one point of Figs. 10-12: ``modes(p, "air")``), and per
   point of ``modes_many`` over the 16 (continued);
3. modes about the hover trim with thrust (one point of Figs. 5-9, 13-14), alone and per point
   of ``modes_many`` along an omega_h sweep (each trim from the last, as Figs. 8-9 do), and
   the hover trim alone against scipy's hybrid Powell (the previous solver) on the same
   equations;
4. stiff blades: the elastic-hinged propulsive trim at mu = 0.2 by the exponential step
   (24 steps per rev) against RK4 at its 64 stable steps (the previous algorithm) in the same
   run, and (``--all``) the elastic-4 one against RK4 at 148 steps; the accuracy of the
   24-step trims where no section is in reverse flow, against RK4 at 136-192 steps;
5. the generic ``rotorbody.numerics.floquet.monodromy`` on a smooth random 16-state periodic system
   at rtol 1e-8, against scipy's ``solve_ivp`` (RK45 at rtol 1e-8 and 1e-10, atol 1e-2 rtol)
   in the same run on the same system (its matrices built once for both), each with the
   multipliers' distance to a DOP853 reference at rtol 1e-13.
6. issue 30's rows on the compiled backend (``rotorbody/model/compiled.py``), each against the
   NumPy path (the previous code) in the same run at the same point: a forward-flight point
   at mu = 0.2 (trim + Floquet), a hover point with thrust (trim + MBC), one right-hand side
   of the rigid rotor-body in flight, (``--all``) the elastic-4 trim at mu = 0.2, and the cold
   start (derive and compile the rigid blade into an empty cache, in a fresh process) against
   the derivation alone.
The report and CI rows of the issue are whole commands: docs/report.md and README.md give
their measured times.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import root

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from timing import median_seconds  # noqa: E402

from rotorbody.aero.aeroelastic_system import AeroelasticSystem  # noqa: E402
from rotorbody.analysis import modes, modes_many  # noqa: E402
from rotorbody.model.params import RotorBodyParameters  # noqa: E402
from rotorbody.numerics.floquet import monodromy  # noqa: E402
from rotorbody.trim.batched import propulsive_trims  # noqa: E402
from rotorbody.trim.hover import _HoverProblem, hover_trim  # noqa: E402
from rotorbody.trim.marching import Marcher  # noqa: E402
from rotorbody.trim.propulsive import propulsive_trim  # noqa: E402

_HARMONICS_16 = np.random.default_rng(11).standard_normal((4, 16, 16)) * 0.25
"""The smooth random 16-state system's matrices, built once: both the fast path and the
baseline call :func:`_periodic_16` (the baseline once per stage, hundreds of times), so
neither pays for building them (they were drawn again on every call: the baseline's "62x"
was mostly that cost)."""


def _periodic_16(t):
    a0, a1, b1, a2 = _HARMONICS_16
    t = np.asarray(t, dtype=float)[..., None, None]
    return a0 + a1 * np.cos(t) + b1 * np.sin(t) + a2 * np.cos(2 * t)


def _integrate(a, period, n, method, rtol, atol):
    def rhs(t, y):
        return (a(t) @ y.reshape(n, n)).ravel()

    sol = solve_ivp(rhs, (0.0, period), np.eye(n).ravel(), method=method, rtol=rtol, atol=atol)
    return sol.y[:, -1].reshape(n, n)


def _row(name: str, seconds: float, goal: float) -> None:
    scale, unit = (1e6, "us") if goal < 1e-3 else (1e3, "ms")
    print(
        f"{name:<52} {seconds * scale:10.1f} {unit}   goal {goal * scale:8.1f} {unit}   "
        f"now/goal {seconds / goal:6.1f}"
    )


def _baseline(name: str, seconds: float, fast: float, note: str = "", unit: str = "ms") -> None:
    scale = 1e6 if unit == "us" else 1e3
    print(f"{'  ' + name:<52} {seconds * scale:10.1f} {unit}   ratio {seconds / fast:.1f}x{note}")


def _controls(trim) -> np.ndarray:
    return np.array([*trim.controls.to_dict().values(), *trim.attitude], dtype=float)


def _continued(sweep) -> list:
    """The trims along a sweep, each from the last (what :func:`modes_many` does)."""
    trims, previous = [], None
    for params in sweep:
        previous = propulsive_trim(params, start=previous)
        trims.append(previous)
    return trims


def _hover_by_hybrid_powell(system) -> np.ndarray:
    """The hover equilibrium by scipy's hybrid Powell (the solver before issue 18)."""
    problem = _HoverProblem(system, system.params.thrust_target)
    return root(problem.residual, problem.start(), method="hybr", tol=1e-12).x


def main(everything: bool = False) -> None:
    flight = RotorBodyParameters(advance_ratio=0.2)
    hover = RotorBodyParameters()
    propulsive_trim(flight), modes(flight, "air"), modes(hover, "ground")  # warm
    fast = median_seconds(lambda: propulsive_trim(flight), 5)
    _row("propulsive trim, mu 0.2, rigid", fast, 0.150)
    for name, options in (
        ("single shooting over 1/Nb rev (baseline)", {"shooting": "single"}),
        ("single shooting, whole revolution (baseline)", {"shooting": "single", "symmetry": False}),
    ):
        slow = median_seconds(lambda o=options: propulsive_trim(flight, **o), 3)
        gap = np.abs(
            _controls(propulsive_trim(flight)) - _controls(propulsive_trim(flight, **options))
        ).max()
        _baseline(name, slow, fast, f"; controls within {gap:.1e} rad")
    fine = _controls(propulsive_trim(flight, steps=192))
    error = np.abs(_controls(propulsive_trim(flight)) - fine).max()
    print(
        f"{'  accuracy: 24 steps/rev against a 192-step trim':<52} controls within "
        f"{error:.1e} rad (goal 1e-6; reverse flow makes the marching first order)"
    )
    sweep = [flight.replace(interblade_stiffness=float(w)) for w in np.linspace(0.5, 0.9, 16)]
    batch = median_seconds(lambda: propulsive_trims(sweep), 1) / len(sweep)
    _row("  the same, per point of a batch of 16 (omega_h sweep)", batch, 0.150)
    alone = median_seconds(lambda: [propulsive_trim(p) for p in sweep], 1) / len(sweep)
    gap = max(
        np.abs(_controls(a) - _controls(b)).max()
        for a, b in zip(propulsive_trims(sweep), [propulsive_trim(p) for p in sweep], strict=True)
    )
    _baseline(
        "the 16 points one by one (baseline)", alone, batch, f"; controls within {gap:.1e} rad"
    )
    continued = median_seconds(lambda: _continued(sweep), 1) / len(sweep)
    gap = max(
        np.abs(_controls(a) - _controls(b)).max()
        for a, b in zip(_continued(sweep), [propulsive_trim(p) for p in sweep], strict=True)
    )
    _row("  the same, continued along the 16 (each from the last)", continued, 0.150)
    _baseline(
        "the 16 points one by one (baseline)", alone, continued, f"; controls within {gap:.1e} rad"
    )
    _row("trim + Floquet modes, mu 0.2", median_seconds(lambda: modes(flight, "air"), 3), 0.200)
    many = median_seconds(lambda: modes_many(sweep, "air"), 1) / len(sweep)
    _row("  the same, per point of modes_many over the 16", many, 0.200)
    _row(
        "modes about the hover trim with thrust",
        median_seconds(lambda: modes(hover, "ground"), 7),
        0.010,
    )
    hovering = [hover.replace(interblade_stiffness=float(w)) for w in np.linspace(0.5, 0.9, 16)]
    along = median_seconds(lambda: modes_many(hovering, "ground"), 3) / len(hovering)
    _row("  the same, per point of modes_many over 16 (continued)", along, 0.010)
    system = AeroelasticSystem(hover, "ground")
    newton = median_seconds(lambda: hover_trim(system), 7)
    powell = median_seconds(lambda: _hover_by_hybrid_powell(system), 7)
    problem = _HoverProblem(system, hover.thrust_target)
    gap = np.abs(problem.unpack(_hover_by_hybrid_powell(system))[0] - hover_trim(system).q[0])
    print(f"{'  hover trim alone (batched Newton)':<52} {newton * 1e3:10.1f} ms")
    _baseline(
        "hover trim, hybrid Powell (baseline)",
        powell,
        newton,
        f"; angles within {gap.max():.1e} rad",
    )
    hinged = flight.replace(blade_model="elastic-hinged")
    fast = median_seconds(lambda: propulsive_trim(hinged), 3)
    print(f"{'elastic-hinged propulsive trim, mu 0.2 (exponential)':<52} {fast * 1e3:10.1f} ms")
    slow = median_seconds(lambda: propulsive_trim(hinged, integrator="rk4"), 1)
    gap = np.abs(
        _controls(propulsive_trim(hinged)) - _controls(propulsive_trim(hinged, integrator="rk4"))
    ).max()
    _baseline(
        "RK4 at its 64 stable steps (baseline)", slow, fast, f"; controls within {gap:.1e} rad"
    )
    # the accuracy without reverse flow (tests/test_stiff_trim.py's point): against RK4 at
    # twice its stable steps
    smooth = RotorBodyParameters(
        advance_ratio=0.08, hinge_offset=0.1, flap_frequency=1.1, lag_frequency=0.6
    )
    for model in ("rigid", "elastic-hinged"):
        p = smooth.replace(blade_model=model)
        fine = _controls(propulsive_trim(p, steps=136 if model != "rigid" else 192))
        error = np.abs(_controls(propulsive_trim(p)) - fine).max()
        print(
            f"{'  accuracy, no reverse flow (mu 0.08, e 0.1), ' + model:<52} 24 steps within "
            f"{error:.1e} rad of a fine RK4 trim (goal 1e-6)"
        )
        if model == "rigid":  # the exponential step on the rigid blade (an option)
            error = np.abs(_controls(propulsive_trim(p, integrator="exponential")) - fine).max()
            print(
                f"{'    the same, integrator=exponential':<52} 24 steps within {error:.1e} rad "
                "(goal 1e-6)"
            )
    if everything:
        elastic = flight.replace(blade_model="elastic-4")
        propulsive_trim(elastic)  # warm: the elastic-4 code loaded, its systems built
        fast = median_seconds(lambda: propulsive_trim(elastic), 1)
        _row("elastic-4 propulsive trim, mu 0.2 (exponential)", fast, 10.0)
        slow = median_seconds(lambda: propulsive_trim(elastic, integrator="rk4"), 1)
        gap = np.abs(
            _controls(propulsive_trim(elastic))
            - _controls(propulsive_trim(elastic, integrator="rk4"))
        ).max()
        _baseline(
            "RK4 at its 148 stable steps (baseline)",
            slow,
            fast,
            f"; controls within {gap:.1e} rad",
        )
    _monodromy_rows()


def _multiplier_error(phi: np.ndarray, reference: np.ndarray) -> float:
    """The largest distance of a monodromy's multipliers to the reference ones (relative
    where they exceed 1 in modulus)."""
    got = np.linalg.eigvals(phi)
    error = np.abs(got[:, None] - reference[None, :]) / np.maximum(1.0, np.abs(reference))
    return float(error.min(axis=1).max())


def _monodromy_rows() -> None:
    """Row 5: the generic monodromy against solve_ivp on the same system (its matrices built
    once for both), each with its multipliers' distance to DOP853 at rtol 1e-13, the
    baseline at the same rtol as the fast path and at the previous row's 1e-10."""
    period = 2 * math.pi
    reference = np.linalg.eigvals(_integrate(_periodic_16, period, 16, "DOP853", 1e-13, 1e-15))
    fast = median_seconds(lambda: monodromy(_periodic_16, period, rtol=1e-8), 5)
    error = _multiplier_error(monodromy(_periodic_16, period, rtol=1e-8), reference)
    _row("generic monodromy, 16 states, rtol 1e-8", fast, 0.005)
    print(f"{'':<52} multipliers within {error:.1e} of DOP853")
    for rtol in (1e-8, 1e-10):
        slow = median_seconds(
            lambda rtol=rtol: _integrate(_periodic_16, period, 16, "RK45", rtol, rtol * 1e-2), 3
        )
        phi = _integrate(_periodic_16, period, 16, "RK45", rtol, rtol * 1e-2)
        _baseline(
            f"solve_ivp RK45 rtol {rtol:.0e} (baseline)",
            slow,
            fast,
            f" (goal >= 50x); multipliers within {_multiplier_error(phi, reference):.1e} of DOP853",
        )


@contextmanager
def _backend(name: str):
    """Run with ``ROTORBODY_BACKEND=name`` (each backend's systems are their own)."""
    before = os.environ.get("ROTORBODY_BACKEND")
    os.environ["ROTORBODY_BACKEND"] = name
    try:
        yield
    finally:
        if before is None:
            os.environ.pop("ROTORBODY_BACKEND")
        else:
            os.environ["ROTORBODY_BACKEND"] = before


def _on_both(work, repeat: int) -> tuple[float, float, object, object]:
    """``work()`` timed on the compiled and the NumPy backend (warm: each run once first),
    and the two results."""
    results, times = {}, {}
    for name in ("compiled", "numpy"):
        with _backend(name):
            results[name] = work()
            times[name] = median_seconds(work, repeat)
    return times["compiled"], times["numpy"], results["compiled"], results["numpy"]


def _cold_start(backend: str, model: str) -> float:
    """Seconds to derive (and, compiled, compile) ``model``'s equations into an empty cache, in
    a fresh process."""
    script = f"from rotorbody.model.codegen import load_model; load_model({model!r})"
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "ROTORBODY_CACHE": cache, "ROTORBODY_BACKEND": backend}
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", script], check=True, env=env)
        return time.perf_counter() - start


def _backend_rows(everything: bool) -> None:
    """Issue 30's rows: each on the compiled backend against the NumPy path (the previous
    code, the reference) in the same run, with the two answers' distance."""
    print("compiled backend (rotorbody/model/compiled.py) against the NumPy code, same run:")
    flight = RotorBodyParameters(advance_ratio=0.2, interblade_stiffness=0.62)
    fast, slow, a, b = _on_both(lambda: modes(flight, "air"), 5)
    gap = np.abs(np.array([m.eigenvalue for m in a.modes]) - [m.eigenvalue for m in b.modes])
    _row("forward-flight point, mu 0.2 (trim + Floquet)", fast, 0.030)
    _baseline("NumPy path (baseline)", slow, fast, f"; exponents within {gap.max():.1e}")
    hover = RotorBodyParameters(interblade_stiffness=0.62)
    fast, slow, a, b = _on_both(lambda: modes(hover, "ground"), 9)
    gap = np.abs(np.array([m.eigenvalue for m in a.modes]) - [m.eigenvalue for m in b.modes])
    _row("hover point with thrust (trim + MBC)", fast, 0.003)
    _baseline("NumPy path (baseline)", slow, fast, f"; exponents within {gap.max():.1e}")

    def one_rhs():
        trim = propulsive_trim(flight)
        marcher = Marcher(trim.system, 24, flight.thrust_target)
        u = np.array([*_controls(trim)])
        x = np.zeros(marcher.size)
        return lambda: marcher.rhs(0.3, x, u)

    times = {}
    for name in ("compiled", "numpy"):
        with _backend(name):
            call = one_rhs()
            call()
            times[name] = median_seconds(lambda call=call: [call() for _ in range(100)], 5) / 100
    _row("one right-hand side, rigid rotor-body in flight", times["compiled"], 50e-6)
    _baseline("NumPy path (baseline)", times["numpy"], times["compiled"], unit="us")
    if everything:
        elastic = flight.replace(blade_model="elastic-4")
        fast, slow, a, b = _on_both(lambda: propulsive_trim(elastic), 1)
        gap = np.abs(_controls(a) - _controls(b)).max()
        _row("elastic-4 trim, mu 0.2", fast, 0.5)
        _baseline("NumPy path (baseline)", slow, fast, f"; controls within {gap:.1e} rad")
    compiled_start = _cold_start("compiled", "rigid")
    numpy_start = _cold_start("numpy", "rigid")
    _row("cold start, rigid: derive and compile, empty cache", compiled_start, 60.0)
    print(f"{'  derivation alone (the NumPy backend)':<52} {numpy_start * 1e3:10.1f} ms")


if __name__ == "__main__":
    if "--monodromy" in sys.argv[1:]:  # row 5 alone
        _monodromy_rows()
    elif "--compiled" in sys.argv[1:]:  # the compiled backend's rows alone
        _backend_rows("--all" in sys.argv[1:])
    else:
        main("--all" in sys.argv[1:])
        _backend_rows("--all" in sys.argv[1:])
