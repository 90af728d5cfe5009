"""The nonlinear interblade element laws against closed forms (rotorbody/model/elements).

References: the bilinear (saturating) damper of the ground-resonance limit-cycle literature
(Tongue, AIAA J. 22(7), 1984; Tang & Dowell, J. Aircraft 23(2), 1986); the saturation's
describing function, N = (2 / pi)(asin r + r sqrt(1 - r^2)) with r = v_k / V (Gelb & Vander
Velde, Multiple-Input Describing Functions and Nonlinear System Design, 1968, ch. 2); the
paper's linear element (docs/conventions.md), which every law must be at small amplitude.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_element_contract import both_models_at_a_lagged_state

import rotorbody as rb
from rotorbody.model.elements import get_element_model
from rotorbody.model.elements.saturating import saturation
from rotorbody.model.params import ParameterError, RotorBodyParameters
from rotorbody.model.system import RotorBodySystem

KNEE = 0.01
SATURATING = RotorBodyParameters(
    lock_number=0.0,
    interblade_stiffness=0.3,
    interblade_damping=0.05,
    element_model="saturating",
    damper_knee_rate=KNEE,
    damper_post_knee_ratio=0.2,
    damper_smoothing=1e-3,
)


def _bilinear(rate, c, knee, ratio):
    """The bilinear damper's force, written out: c v up to the knee, then c (v_k + beta (|v| -
    v_k)) with v's sign."""
    inside = np.abs(rate) <= knee
    outside = np.sign(rate) * c * (knee + ratio * (np.abs(rate) - knee))
    return np.where(inside, c * rate, outside)


def _describing_function(function, amplitude, points=200_000):
    """The first harmonic of function(V cos theta) over V cos theta, by the periodic trapezoid
    rule (spectrally accurate for a smooth periodic integrand)."""
    theta = 2.0 * np.pi * np.arange(points) / points
    return 2.0 * np.mean(function(amplitude * np.cos(theta)) * np.cos(theta)) / amplitude


def test_the_saturating_law_at_stated_points():
    # F = (w_h^2 / h^2) s + (c / h^2)(beta v + (1 - beta) sat(v)), the module's formula,
    # evaluated by hand at three rates (delta = 1e-3, v_k = 0.01, beta = 0.2):
    law = get_element_model("saturating")
    element = SATURATING.element(1)
    values = law.parameter_values(element)
    h = element.interblade_attachment
    c, k = element.interblade_damping_coefficient, element.interblade_stiffness**2
    d = 1e-3
    for rate in (0.004, 0.01, 0.05):
        u = rate / KNEE
        sat = KNEE * math.sqrt(1 + d * d) / 2 * (math.hypot(u + 1, d) - math.hypot(u - 1, d))
        expected = k / h**2 * 2e-3 + c / h**2 * (0.2 * rate + 0.8 * sat)
        assert float(law.force(2e-3, rate, values, h, np)) == pytest.approx(expected, rel=1e-14)
    # and the bilinear law it rounds: below the knee c v, beyond it c (v_k + beta (v - v_k)),
    # to the rounding's error (at most (1 - beta) delta v_k / 2 at the knee, measured 0.4998)
    for rate in (0.004, -0.004, 0.05, -0.05, 0.01):
        bilinear = _bilinear(rate, c, KNEE, 0.2) / h**2
        got = float(law.force(0.0, rate, values, h, np))
        assert abs(got - bilinear) <= 0.8 * 0.5 * d * KNEE * c / h**2


def test_the_rounding_converges_to_the_bilinear_law():
    # |sat - clip| is largest at the knee (the hyperbola's vertex), at most delta v_k / 2
    # (measured 0.440, 0.494, 0.4994, 0.49994 of delta v_k at delta = 0.1 ... 1e-4); away from
    # the knee (|v| > 2 v_k) it is O(delta^2), tending to delta^2 v_k / 2 as |v| grows (sat
    # tends to v_k sqrt(1 + delta^2)): measured 0.4987 to 0.49995 delta^2 v_k at 100 v_k
    rate = np.concatenate([np.linspace(-5 * KNEE, 5 * KNEE, 200_001), [100 * KNEE]])
    clip = np.clip(rate, -KNEE, KNEE)
    far = np.abs(rate) > 2 * KNEE
    for delta in (1e-1, 1e-2, 1e-3, 1e-4):
        error = np.abs(saturation(rate, KNEE, delta, np) - clip)
        assert error.max() <= 0.5 * delta * KNEE
        assert error.max() >= 0.43 * delta * KNEE  # the rounding is where it says
        assert error[far].max() <= 0.5 * delta**2 * KNEE
        assert error[-1] >= 0.498 * delta**2 * KNEE  # measured 0.4987 to 0.49995


@pytest.mark.parametrize("ratio", [0.2, 0.5, 0.9])
def test_the_describing_function_is_the_saturation_s(ratio):
    # beta = 0: N(V) = (2 / pi)(asin r + r sqrt(1 - r^2)), r = v_k / V. The rounded law's
    # error falls by 54 to 118 per decade of delta (delta^1.7 to delta^2.1): measured 9.0e-6,
    # 7.8e-8, 6.6e-10 (r = 0.2), 2.5e-5, 4.6e-7, 6.7e-9 (0.5), 4.2e-4, 6.6e-6, 9.1e-8 (0.9)
    # at delta = 1e-2, 1e-3, 1e-4; asserted: at least 40 per decade
    amplitude = KNEE / ratio
    exact = 2 / math.pi * (math.asin(ratio) + ratio * math.sqrt(1 - ratio**2))
    errors = [
        abs(_describing_function(lambda v, d=d: saturation(v, KNEE, d, np), amplitude) - exact)
        for d in (1e-2, 1e-3, 1e-4)
    ]
    assert errors[-1] <= 1.5e-7
    assert errors[1] <= errors[0] / 40 and errors[2] <= errors[1] / 40  # converging


def test_the_damper_s_describing_function_with_a_post_knee_slope():
    # g = beta v + (1 - beta) sat(v) is linear in its parts: N_g = beta + (1 - beta) N_sat,
    # here with beta = 0.2, delta = 1e-4, r = 0.5 (the damper of SATURATING)
    law = get_element_model("saturating")
    element = SATURATING.replace(damper_smoothing=1e-4).element(1)
    values = law.parameter_values(element)
    c, h = element.interblade_damping_coefficient, element.interblade_attachment
    r = 0.5
    sat = 2 / math.pi * (math.asin(r) + r * math.sqrt(1 - r**2))
    got = _describing_function(lambda v: law.force(0.0, v, values, h, np), KNEE / r)
    assert got / (c / h**2) == pytest.approx(0.2 + 0.8 * sat, abs=1e-8)  # measured 5e-9


@pytest.mark.parametrize("ordering", ["eps2", "exact"])
def test_at_small_amplitude_the_saturating_law_is_the_linear_one(ordering):
    # sat'(0) = 1 for every rounding: the zero state's modes are the paper's linear element's
    # (measured 0.0 in eps2, 1.2e-15 relative in the exact ones), so the linear stability boundary
    # is the nonlinear law's Hopf point
    linear = SATURATING.replace(element_model="linear")
    saturating = rb.modes(SATURATING.replace(damper_smoothing=0.3), "ground", ordering=ordering)
    reference = rb.modes(linear, "ground", ordering=ordering)
    for mode in reference.modes:
        got = saturating[mode.label].eigenvalue
        assert abs(got - mode.eigenvalue) <= 1e-13 * abs(mode.eigenvalue)


def test_the_exact_equations_carry_the_saturation():
    # at a state whose element rates are well past the knee the exact residual differs from
    # the linear law's by the damper's lost force: on each element (c / h^2)(g(v) - v), the
    # rate v from the sections' kinematics, times the lever dL/dq. Checked through the power:
    # sum_j (R_sat - R_lin)_j q'_j = sum_k (F_sat - F_lin)_k v_k (the elements' power), which
    # holds at any state because dL/dq . q' = L'
    from rotorbody.aero.aeroelastic_system import aeroelastic_system

    p = SATURATING
    saturating = RotorBodySystem(p, "ground", ordering="exact")
    linear = RotorBodySystem(p.replace(element_model="linear"), "ground", ordering="exact")
    rng = np.random.default_rng(3)
    q = rng.normal(scale=0.03, size=saturating.n_dofs)
    qd = rng.normal(scale=0.5, size=saturating.n_dofs)
    zero = np.zeros_like(q)
    extra = saturating.residual(0.0, q, qd, zero) - linear.residual(0.0, q, qd, zero)
    sections = aeroelastic_system(p, "ground", ordering="exact").sections
    pos, vel = sections.stations(0.0, q, qd, p.interblade_attachment)
    d, dv = pos - np.roll(pos, -1, axis=0), vel - np.roll(vel, -1, axis=0)
    length = np.linalg.norm(d, axis=-1)
    rate = np.sum(d * dv, axis=-1) / length
    law = get_element_model("saturating")
    values = law.parameter_values(p.element(1))
    h = p.interblade_attachment
    lost = law.force(0.0, rate, values, h, np) - p.interblade_damping_coefficient / h**2 * rate
    assert np.abs(rate).max() > 5 * KNEE  # past the knee (measured 0.11)
    assert float(extra @ qd) == pytest.approx(float(lost @ rate), rel=1e-12)  # measured 1e-16
    assert abs(float(extra @ qd)) > 1e-3


def test_bad_damper_parameters_are_refused_in_one_line():
    for name, value in (
        ("damper_knee_rate", 0.0),
        ("damper_post_knee_ratio", 1.5),
        ("damper_smoothing", 0.0),
    ):
        with pytest.raises(ParameterError, match=name):
            SATURATING.replace(**{name: value})


@pytest.mark.multibody
def test_the_saturating_law_in_both_models():
    # the multibody model applies the same law through Exudyn's spring-damper with a user
    # force: at a coned, lagged state with rates past the knee (v_k = 1e-4 here) its exact
    # nonlinear residual is the analytic exact equations' (tests/test_toy_models.py finds
    # < 1e-14 for the cubic toy law); measured 3.3e-16 of a residual of 0.47, and both differ
    # from the linear law's by 3.5e-5
    p = SATURATING.replace(hinge_offset=0.04, damper_knee_rate=1e-4)
    analytic, multibody, linear = both_models_at_a_lagged_state(p, 2.0)
    assert np.abs(analytic - multibody).max() < 1e-14
    assert np.abs(multibody - linear).max() > 1e-5  # the user force is the law's, not c v
