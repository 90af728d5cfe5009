"""Trim and trimmed-state Floquet benchmarks (issue 4).

Run: ``python3 benchmarks/bench_trim.py``. Warm (generated code loaded, one trim already run).

1. Propulsive trim at mu = 0.2 (Nb = 3, 3 Peters-He states), Newton periodic shooting with
   24 (the default), 48 and 72 RK4 steps per revolution, and how far each trim's controls are
   from a 192-step one. Target: <= 2 s warm.
2. Floquet analysis about the trimmed state: in hover (MBC and Floquet about the hover trim,
   ground contact; Floquet with the default 1e-10 step control and with the fewest steps whose
   exponents are within 1e-8 of the MBC ones) and at mu = 0.2 (Floquet about the periodic
   trim with the default steps, half the trim's; and the lag regressive damping against a
   192-step trim with 384 Floquet steps). Target: <= 20 ms.
In-run baseline: one evaluation of the aeroelastic equations' right-hand side (the unit the
time marching repeats), so the figures can be read as multiples of it.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from timing import median_seconds  # noqa: E402

from rotorbody.aero.aeroelastic_system import AeroelasticSystem  # noqa: E402
from rotorbody.model.params import RotorBodyParameters  # noqa: E402
from rotorbody.stability.aeroelastic_modes import hover_modes, trim_floquet_modes  # noqa: E402
from rotorbody.trim.marching import Marcher  # noqa: E402
from rotorbody.trim.propulsive import hover_trim, propulsive_trim  # noqa: E402


def main() -> None:
    p = RotorBodyParameters(advance_ratio=0.2)
    propulsive_trim(p)  # warm
    marcher = Marcher(AeroelasticSystem(p, "air"), 24, 0.008)
    x = np.zeros(marcher.size)
    u = np.array([0.15, 0.02, -0.07, 0.03, 0.0])
    t_rhs = median_seconds(lambda: marcher.rhs(0.3, x, u), 50)
    t24 = median_seconds(lambda: propulsive_trim(p, steps=24), 5)
    t48 = median_seconds(lambda: propulsive_trim(p, steps=48), 3)
    t72 = median_seconds(lambda: propulsive_trim(p, steps=72), 3)
    reference = propulsive_trim(p, steps=192)

    def controls(trim):
        c = trim.controls
        return np.array([c.collective, c.cos_cyclic, c.sin_cyclic, *trim.attitude])

    error = {
        n: np.abs(controls(propulsive_trim(p, steps=n)) - controls(reference)).max()
        for n in (24, 72)
    }
    print(
        f"propulsive trim mu = 0.2: {t24:.2f} s (24 steps/rev, default), {t48:.2f} s (48), "
        f"{t72:.2f} s (72), target <= 2 s; controls within {error[24]:.1e} rad (24) and "
        f"{error[72]:.1e} rad (72) of a 192-step trim; one right-hand side {t_rhs * 1e3:.2f} ms "
        f"(24-step trim = {t24 / t_rhs:.0f} right-hand sides)"
    )
    ground = AeroelasticSystem(RotorBodyParameters(), "ground")
    hover = hover_trim(ground)
    t_mbc = median_seconds(lambda: hover_modes(ground, hover), 10)
    t_hover = median_seconds(lambda: trim_floquet_modes(ground, hover), 3)
    exact = np.sort_complex(np.array([m.eigenvalue for m in hover_modes(ground, hover).modes]))
    for steps in (16, 24, 32, 48, 64, 96):
        modes = trim_floquet_modes(ground, hover, steps=steps)
        values = np.sort_complex(np.array([m.eigenvalue for m in modes.modes]))
        error = np.abs(values - exact).max()
        if error < 1e-8:
            break
    t_matched = median_seconds(lambda: trim_floquet_modes(ground, hover, steps=steps), 5)
    trim = propulsive_trim(p)
    air = AeroelasticSystem(p, "air")
    t_forward = median_seconds(lambda: trim_floquet_modes(air, trim), 7)
    damping = trim_floquet_modes(air, trim)["lag regressive"].real
    fine = trim_floquet_modes(air, reference, steps=384)["lag regressive"].real
    print(
        f"modes about the trim: hover MBC {t_mbc * 1e3:.0f} ms; hover Floquet "
        f"{t_hover * 1e3:.0f} ms (1e-10 step control), {t_matched * 1e3:.0f} ms with {steps} "
        f"steps (exponents within {error:.1e} of MBC); mu = 0.2 Floquet "
        f"{t_forward * 1e3:.1f} ms (default {trim.steps_per_rev // 2} steps; lag regressive "
        f"damping {damping:.6f} vs {fine:.6f} fine), target <= 20 ms"
    )


if __name__ == "__main__":
    main()
