"""Limit cycles by shooting in the rotating frame (rotorbody/dynamics/limit_cycles.py).

References: Coleman & Feingold's translating hub (NACA Report 1351, 1958), whose isotropic
support makes the rotating-frame equations autonomous; the saturation's describing function
(Gelb & Vander Velde 1968), which is the damper's one-harmonic balance and, for a circular
whirl (every element's rate one sinusoid of the same amplitude), the cycle itself up to the
geometry's nonlinearity and the knee's rounding; the time simulation of the fixed-frame
equations (rotorbody/dynamics/simulation.py), another path through the same equations.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorbody.dynamics.limit_cycles import (
    describing_function_amplitude,
    limit_cycle,
    rotating_frame,
)
from rotorbody.errors import ParameterError
from rotorbody.model.params import RotorBodyParameters

# the isotropic hub at omega_h = 0.55, the band's upper edge; the lag regressive mode is neutral
# at zeta_IB = 0.0053791 (brentq on the MBC modes, linear law: tests/test_simulation.py)
HUB = RotorBodyParameters(
    lock_number=0.0,
    interblade_stiffness=0.55,
    flap_damping=0.01,
    lag_damping=0.005,
    hub_damping_x=0.02,
    hub_damping_y=0.02,
)
CRITICAL = 0.0053791183005488


@pytest.mark.parametrize("condition", ["hub", "clamped"])
def test_the_rotating_frame_equations_do_not_depend_on_the_time(condition):
    # an isotropic support: the right-hand side at one state is the same at every time
    # (measured 1.1e-16 to 1.7e-16 in both conditions, of a right-hand side of 1e-2)
    p = HUB.replace(element_model="saturating", interblade_damping=0.01, damper_knee_rate=1e-3)
    f = rotating_frame(p, condition)
    z = np.random.default_rng(1).normal(scale=0.01, size=16 if condition == "hub" else 12)
    reference = f(0.0, z)
    for tau in (0.7, 2.1, 2 * math.pi / 3):
        assert np.abs(f(tau, z) - reference).max() <= 1e-15
    assert np.abs(reference).max() > 1e-3


@pytest.mark.parametrize(
    ("change", "name"),
    [
        ({"condition": "ground"}, "condition"),
        ({"condition": "air"}, "condition"),
        ({"hub_mass_y": 90.0}, "hub_mass_y"),
    ],
)
def test_where_the_cycle_is_a_torus_it_is_refused_in_one_line(change, name):
    condition = change.pop("condition", "hub")
    with pytest.raises(ParameterError, match=name) as caught:
        limit_cycle(HUB.replace(**change), 1e-3, condition)
    assert "\n" not in str(caught.value)
    assert "torus" in str(caught.value)


def test_the_describing_function_amplitude():
    # c N(v_k / V) = c_crit with N = (2/pi)(asin r + r sqrt(1 - r^2)); beta v + (1 - beta)
    # sat(v) balances at N = (c_crit / c - beta) / (1 - beta)
    v = describing_function_amplitude(1.0, 1.5, 0.0, 2e-3)
    r = 2e-3 / v
    assert 2 / math.pi * (math.asin(r) + r * math.sqrt(1 - r * r)) == pytest.approx(
        2 / 3, abs=1e-13
    )
    v = describing_function_amplitude(1.0, 2.0, 0.25, 1.0)
    r = 1.0 / v
    n = 2 / math.pi * (math.asin(r) + r * math.sqrt(1 - r * r))
    assert 2.0 * (0.25 + 0.75 * n) == pytest.approx(1.0, abs=1e-13)
    with pytest.raises(ParameterError, match="interblade_damping"):
        describing_function_amplitude(1.0, 0.9, 0.0, 1.0)  # below critical: no cycle


@pytest.mark.slow
def test_the_saturating_damper_s_unstable_cycle_in_the_isotropic_hub():
    # the shooting from the describing function's start (the linear mode scaled to
    # V* = 1.81e-4, knee 1e-4, zeta_IB = 1.5 x critical): Newton converges (2.4e-11 in 5
    # iterations, measured); the cycle's largest element rate is V* within 0.2 % (measured
    # +0.063 %: the knee's rounding and the geometry); the trivial multiplier is 1 within 2e-4
    # (5.5e-5: forward differences), one multiplier is outside the unit circle (1.024): the
    # cycle is unstable, as the simulations bracketing it show (tests/test_simulation.py); its
    # whirl is the linear mode's frequency within 1e-3 (0.42743 against 0.42782)
    from rotorbody.dynamics.simulation import Disturbance, simulate
    from rotorbody.model.system import RotorBodySystem
    from rotorbody.stability.modes import mbc_modes

    p = HUB.replace(
        interblade_damping=1.5 * CRITICAL, element_model="saturating", damper_knee_rate=1e-4
    )
    amplitude = describing_function_amplitude(CRITICAL, 1.5 * CRITICAL, 0.0, 1e-4)
    cycle = limit_cycle(p, amplitude, "hub")
    assert cycle.residual <= 1e-10
    assert cycle.element_rate_amplitude == pytest.approx(amplitude, rel=2e-3)
    assert np.min(np.abs(cycle.multipliers - 1.0)) <= 2e-4
    assert abs(cycle.multipliers[0]) > 1.01 and not cycle.stable
    linear = mbc_modes(RotorBodySystem(p.replace(element_model="linear"), "hub"))
    assert cycle.whirl_frequency == pytest.approx(linear["lag regressive"].frequency, abs=1e-3)
    # the fixed-frame simulation from the cycle's start returns to it after one period: the
    # rotating frame's hub, x_r = R(-psi) x, at tau = T (measured 4.3e-11 of the state)
    n, blades = 8, 6
    z = cycle.state
    q, qd = z[:n].copy(), z[n:].copy()  # psi = 0 at the start: x = x_r, x' = x_r' + J x_r
    qd[blades:] = qd[blades:] + np.array([-q[blades + 1], q[blades]])
    revolutions = cycle.period / (2 * math.pi)
    history = simulate(
        p,
        "hub",
        Disturbance(coordinates=tuple(q), rates=tuple(qd)),
        revolutions,
        samples_per_rev=64,
        rtol=1e-12,
        atol=1e-16,
    )
    psi = cycle.period
    turn = np.array([[math.cos(psi), -math.sin(psi)], [math.sin(psi), math.cos(psi)]])
    end_q, end_qd = history.q[-1].copy(), history.qd[-1].copy()
    x = turn.T @ end_q[blades:]
    xd = turn.T @ end_qd[blades:] - np.array([-x[1], x[0]])
    end = np.concatenate([end_q[:blades], x, end_qd[:blades], xd])
    assert np.abs(end - z).max() <= 3e-10 * np.abs(z).max()
