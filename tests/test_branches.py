"""Limit-cycle branches by harmonic balance (rotorbody/dynamics/branches.py).

References: the MBC analysis of the linear law (Coleman & Feingold, NACA Report 1351, 1958;
rotorbody/stability/modes.py), whose stability boundary is the branch's Hopf point; the Hopf
normal form (Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., 2004, sec. 3.5),
by which the cycles near it have p - p_H proportional to the amplitude squared; the shooting of
rotorbody/dynamics/limit_cycles.py (tests/test_limit_cycles.py), another method on the same
equations; the rotating-frame right-hand side of that module, evaluated one state at a time.
"""

from __future__ import annotations

import numpy as np
import pytest
from test_simulation import HUB, HUB_CRITICAL_DAMPING

from rotorbody.dynamics.branches import harmonic_balance_branch, harmonic_balance_cycle
from rotorbody.dynamics.rotating_frame import rotating_frame, rotating_frame_batch
from rotorbody.errors import ParameterError

SATURATING = HUB.replace(element_model="saturating", damper_knee_rate=1e-4)


@pytest.mark.parametrize("condition", ["hub", "clamped"])
def test_the_batched_right_hand_side_is_the_one_state_one(condition):
    # 9 random states: the batch at tau = 0 against rotating_frame's f(tau, z) at other times
    # (the equations are autonomous); measured 1.7e-17 of a right-hand side of 1e-2
    f = rotating_frame(SATURATING, condition)
    d = 16 if condition == "hub" else 12
    z = np.random.default_rng(4).normal(scale=0.01, size=(9, d))
    one = np.array([f(0.3 * k, row) for k, row in enumerate(z)])
    assert np.abs(rotating_frame_batch(SATURATING, condition)(z) - one).max() <= 1e-15
    assert np.abs(one).max() > 1e-3


@pytest.mark.parametrize(
    ("params", "parameter", "low", "high"),
    [
        (HUB, "interblade_damping", 0.004, 0.012),
        (SATURATING, "interblade_damping", 0.004, 0.012),
        (HUB.replace(interblade_damping=0.004), "interblade_stiffness", 0.5, 0.7),
    ],
)
def test_the_hopf_point_is_the_linear_stability_boundary(params, parameter, low, high):
    # the balance at zero amplitude, solved from the MBC grid point nearer the boundary (1/16
    # of the range away at most) with the parameter free, against Brent's method on the MBC
    # modes' real part: within 1.0e-9 relative (measured 8e-10 to 1.0e-9: the central
    # differences of the exact equations' Jacobian at zero); the linear law's boundary in
    # zeta_IB is tests/test_simulation.py's HUB_CRITICAL_DAMPING
    branch = harmonic_balance_branch(params, parameter, low, high, points=8)
    assert branch.hopf == pytest.approx(branch.linear_boundary, rel=3e-9)
    if parameter == "interblade_damping":
        assert branch.linear_boundary == pytest.approx(HUB_CRITICAL_DAMPING, rel=1e-12)
    assert branch.values.size >= 1 and branch.element_rate_amplitude.min() > 0.0
    assert np.all((low <= branch.values) & (branch.values <= high))


def test_the_small_cycles_extrapolate_to_the_hopf_point():
    # the saturating damper's first two cycles (element rates 8.6e-6 and 2.1e-5, well below the
    # knee 1e-4): p = p_H + c A^2 through them gives p_H within 1e-7 of the MBC boundary
    # (measured 4.3e-8 relative, the next order's error; the second cycle is 2.9e-6 from it)
    branch = harmonic_balance_branch(SATURATING, "interblade_damping", 0.004, 0.012, points=50)
    (p1, p2), (a1, a2) = branch.values[:2], branch.element_rate_amplitude[:2]
    assert a2 < 0.3e-4
    extrapolated = (a2**2 * p1 - a1**2 * p2) / (a2**2 - a1**2)
    boundary = branch.linear_boundary
    assert abs(p2 - boundary) > 30 * abs(extrapolated - boundary)
    assert extrapolated == pytest.approx(boundary, rel=1e-7)


def test_the_saturating_branch_folds_near_the_knee_and_the_fold_converges():
    # the exact equations' geometry alone bends the branch back (the linear law's cycles are
    # stable, at damping below critical); the saturation turns it forward past the knee, where
    # the cycles are unstable: a fold, whose element rate is 8.14e-5, 9.27e-5, 9.71e-5 at the
    # rounding delta = 0.01, 0.005, 0.0025 (measured; its zeta_IB the same to 5e-12 with 24 or
    # 50 points): the differences fall by 2.6 per halving of delta (the regularisation
    # converges)
    folds = []
    for smoothing in (0.01, 0.005, 0.0025):
        p = SATURATING.replace(damper_smoothing=smoothing)
        branch = harmonic_balance_branch(
            p, "interblade_damping", 0.004, 0.012, points=24, max_amplitude=1.6e-4
        )
        assert len(branch.folds) == 1
        fold = branch.folds[0]
        assert fold["parameter"] < branch.hopf
        below = branch.element_rate_amplitude < 0.8 * fold["element_rate_amplitude"]
        above = branch.element_rate_amplitude > 1.2 * fold["element_rate_amplitude"]
        assert np.all(branch.stable[below]) and not np.any(branch.stable[above])
        folds.append(fold["element_rate_amplitude"])
    first, second = folds[1] - folds[0], folds[2] - folds[1]
    assert 0.0 < second < first / 2.0
    assert 0.75e-4 < folds[0] < folds[2] < 1.05e-4


def test_the_linear_law_s_cycles_are_stable_below_critical_damping():
    # the geometry's supercritical Hopf point: each cycle at damping below the boundary, its
    # amplitude growing as the damping falls, every cycle stable (multipliers inside the unit
    # circle but the trivial one)
    branch = harmonic_balance_branch(HUB, "interblade_damping", 0.001, 0.006, points=20)
    assert np.all(branch.values < branch.hopf)
    assert np.all(np.diff(branch.element_rate_amplitude) > 0.0)
    assert np.all(np.diff(branch.values) < 0.0)
    assert np.all(branch.stable) and np.all(branch.largest_multiplier < 1.0)
    assert branch.folds == ()


def test_a_cycle_between_the_branch_points():
    branch = harmonic_balance_branch(HUB, "interblade_damping", 0.001, 0.006, points=10)
    value = 0.5 * (branch.values[2] + branch.values[3])
    cycle = harmonic_balance_cycle(HUB, branch, value)
    assert cycle.settings["parameters"]["interblade_damping"] == value
    assert cycle.residual <= 1e-11
    low, high = sorted(branch.element_rate_amplitude[2:4])
    assert low < cycle.element_rate_amplitude < high
    with pytest.raises(ParameterError, match="interblade_damping"):
        harmonic_balance_cycle(HUB, branch, 0.02)


@pytest.mark.parametrize(
    ("change", "name"),
    [
        ({"parameter": "omega"}, "parameter"),
        ({"stop": 0.004}, "stop"),
        ({"points": 1}, "points"),
        ({"harmonics": 0}, "harmonics"),
        ({"max_amplitude": -1.0}, "max_amplitude"),
        ({"condition": "ground"}, "condition"),
        ({"start": 0.02, "stop": 0.03}, "stop"),  # no Hopf point in the range
        ({"mode": "wobble"}, "mode"),
    ],
)
def test_bad_input_is_one_line(change, name):
    arguments = {"parameter": "interblade_damping", "start": 0.004, "stop": 0.012, **change}
    with pytest.raises(ParameterError, match=name) as caught:
        harmonic_balance_branch(HUB, **arguments)
    assert "\n" not in str(caught.value)


def _lag_maxima(time, lag, period):
    """The largest blade lag angle in each whole period of the cycle (time in tau)."""
    count = int(time[-1] // period)
    return np.array(
        [np.abs(lag[(time >= k * period) & (time < (k + 1) * period)]).max() for k in range(count)]
    )


@pytest.mark.slow
@pytest.mark.multibody
def test_both_models_settle_on_the_balance_s_stable_cycles_inside_the_band():
    # the paper's linear law at zeta_IB = 0.5 x critical, where the lag regressive mode is
    # unstable below omega_h = 0.55407 (the Hopf point); inside the band the geometry's stable
    # cycles (H = 12) at omega_h = 0.545, 0.540, 0.535 (lag amplitudes 0.17 to 0.25 rad). Each
    # model is started on the cycle scaled by 1.05 and by 0.95 and run 60 rev: the analytic
    # exact equations (DOP853, rtol 1e-9) and Exudyn (trapezoidal, 200 steps per rev). The
    # largest lag in each period approaches the balance's from both sides: within 2 % at the
    # end (measured 0.31 % to 1.42 %), at least halving the start's 5 %. The mean of the two
    # ends is the balance's within 0.3 %, the transient cancelling to first order: measured
    # +0.05 % to +0.08 % (analytic) and +0.14 % to +0.19 % (Exudyn, its trapezoidal rule's
    # error: at 0.545, 0.19 % at 200 steps per rev and 0.11 % at 400 extrapolate in h^2 to
    # 0.083 %, the analytic model's 0.082 %). The balance's amplitude is where both models'
    # simulations settle.
    from rotorbody.dynamics.simulation import Disturbance, simulate
    from rotorbody.multibody.simulate import simulate as multibody_simulate

    p = HUB.replace(interblade_damping=0.5 * HUB_CRITICAL_DAMPING)
    branch = harmonic_balance_branch(
        p, "interblade_stiffness", 0.5, 0.6, points=40, max_amplitude=3e-2
    )
    assert 0.554 < branch.hopf < 0.5541
    n, blades, revolutions = 8, 6, 60
    for omega_h in (0.545, 0.540, 0.535):
        cycle = harmonic_balance_cycle(p, branch, omega_h)
        assert cycle.stable
        point = p.replace(interblade_stiffness=omega_h)
        ends = {}
        for scale in (1.05, 0.95):
            z = cycle.state * scale  # psi = 0: x = x_r, x' = x_r' + Omega J x_r
            q, qd = z[:n].copy(), z[n:].copy()
            qd[blades:] += point.rotor_speed * np.array([-q[blades + 1], q[blades]])
            analytic = simulate(
                point,
                "hub",
                Disturbance(coordinates=tuple(q), rates=tuple(qd)),
                revolutions,
                samples_per_rev=128,
                rtol=1e-9,
            )
            marched = multibody_simulate(point, "hub", revolutions, 200, displacements=q, rates=qd)
            for model, time, lag in (
                ("analytic", 2 * np.pi * analytic.time, analytic.q[:, 1:blades:2]),
                ("multibody", marched.time, marched.rotating[:, 1:blades:2]),
            ):
                maxima = _lag_maxima(time, np.abs(lag).max(axis=1), cycle.period)
                deviation = maxima / cycle.lag_amplitude - 1.0
                assert abs(deviation[0]) > 0.03, (model, omega_h, scale)
                assert abs(deviation[-1]) <= 0.02, (model, omega_h, scale, deviation[-1])
                assert abs(deviation[-1]) < abs(deviation[0]) / 2.0
                assert np.sign(deviation[-1]) == np.sign(scale - 1.0)
                ends.setdefault(model, []).append(deviation[-1])
        for model, (above, below) in ends.items():
            assert abs(above + below) / 2.0 <= 3e-3, (model, omega_h, above, below)


def test_the_multipliers_of_the_variational_equations_are_hill_s():
    # the saturating damper's unstable cycle at 1.5 x critical (H = 12): the monodromy of the
    # variational equations (J at twice the balance's samples) against Hill's matrix, within
    # 3e-5 (measured 1.5e-5: Hill's multiplier nearest 1 is 1 within 1.5e-5, the monodromy's
    # trivial one, its eigenvector along the orbit, within 4.0e-7, asserted 1e-6)
    from rotorbody.dynamics.branches import _balance

    branch = harmonic_balance_branch(SATURATING, "interblade_damping", 0.004, 0.012, points=50)
    hb, _, _ = _balance(SATURATING, "interblade_damping", 12, "hub", "exact", 0.008)
    value = 1.5 * HUB_CRITICAL_DAMPING
    orbit = branch.orbits[int(np.argmin(np.abs(branch.values - value)))]
    u = np.concatenate([(orbit.coefficients / orbit.amplitude).ravel()])
    u = hb.solve(np.concatenate([u, [orbit.amplitude, orbit.frequency, value]]), "parameter")
    (monodromy, trivial), hill = hb.floquet(u), hb.hill_multipliers(u)
    assert np.abs(np.sort_complex(monodromy) - np.sort_complex(hill)).max() <= 3e-5
    assert abs(monodromy[trivial] - 1.0) <= 1e-6
    assert abs(monodromy[0]) > 1.02 and trivial != 0
