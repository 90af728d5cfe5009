"""Every registered inflow model through the same checks (the interface of
rotorbody.aero.inflow.base), as tests/test_blade_contract.py does for the blade models.

References: momentum theory (Glauert: lambda = C_T / (2 sqrt(mu^2 + lambda^2)), in hover
sqrt(C_T / 2)); the interface's own statement that the state equations are linear and first
order, M s' + D s = tau / 2 with M symmetric positive definite. ``check_inflow_contract`` is
also run on the toy model of tests/test_toy_models.py, registered from that file alone.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorbody.aero.inflow import get_inflow_model, registered_inflow_models
from rotorbody.aero.strip_theory import span_quadrature
from rotorbody.model.params import RotorBodyParameters

THRUST = 0.0072  # C_T of the paper's baseline, about sigma 0.1 x C_T/sigma 0.072


def _model(name: str, **changes):
    params = RotorBodyParameters(**changes)
    quadrature = span_quadrature(8, params.hinge_offset)
    return get_inflow_model(name)(params, quadrature.radius, quadrature.weights), quadrature


def check_inflow_contract(name: str) -> None:
    """The interface's promises for the registered model ``name`` (raises AssertionError)."""
    rng = np.random.default_rng(3)
    model, quadrature = _model(name)
    n, nc = model.n_states, model.n_cos
    assert 0 <= nc <= n
    labels = model.state_labels()
    assert len(labels) == n == len(set(labels)) and all(s.startswith("inflow") for s in labels)
    mass = model.apparent_mass()
    assert mass.shape == (n, n)
    if n:
        assert np.allclose(mass, mass.T, rtol=0, atol=1e-15)
        assert np.linalg.eigvalsh(mass).min() > 0.0

    # the field at the sections: shape (..., Nb, P), affine in the states
    psi = np.array([[0.3, 2.4, 4.5], [1.0, 3.1, 5.2]])  # two times, three blades
    s1, s2 = rng.normal(size=(2, n)), rng.normal(size=(2, n))
    lam0 = 0.05
    at = model.at(s1, psi, lam0)
    assert at.shape == (2, 3, quadrature.radius.size)
    zero = model.at(np.zeros((2, n)), psi, lam0)
    combined = model.at(2.0 * s1 - 0.5 * s2, psi, lam0)
    expected = zero + 2.0 * (at - zero) - 0.5 * (model.at(s2, psi, lam0) - zero)
    assert np.allclose(combined, expected, rtol=1e-13, atol=1e-15)
    radius = np.array([0.3, 0.7, 0.95])
    assert model.at(s1, psi, lam0, radius).shape == (2, 3, 3)

    # the pressures: each blade's part (..., Nb, S_c), (..., Nb, S - S_c), linear in the lift
    lift = rng.normal(size=(2, 3, quadrature.radius.size))
    tau_c, tau_s = model.pressures(lift, psi)
    assert tau_c.shape == (2, 3, nc) and tau_s.shape == (2, 3, n - nc)
    # leading axes: the lift's and psi's broadcast (a batch of perturbations at each time)
    batch_c, batch_s = model.pressures(np.stack([lift, 2.0 * lift], axis=1), psi[:, None])
    assert batch_c.shape == (2, 2, 3, nc) and batch_s.shape == (2, 2, 3, n - nc)
    assert np.allclose(batch_c[:, 0], tau_c, rtol=1e-15, atol=0)
    double_c, double_s = model.pressures(2.0 * lift, psi)
    assert np.allclose(double_c, 2.0 * tau_c, rtol=1e-14, atol=0)
    assert np.allclose(double_s, 2.0 * tau_s, rtol=1e-14, atol=0)

    # the mass flow: momentum theory's inflow, in hover and in forward flight
    hover = model.mass_flow(THRUST)
    assert hover.uniform_inflow == pytest.approx(math.sqrt(THRUST / 2), rel=1e-14)
    assert hover.skew_angle == 0.0
    flight_model, _ = _model(name, advance_ratio=0.2)
    disk = 0.2 * math.sin(0.05)
    flight = flight_model.mass_flow(THRUST, disk)
    lam = flight.uniform_inflow
    assert lam == pytest.approx(THRUST / (2 * math.hypot(0.2, lam + disk)), rel=1e-13)
    assert flight.skew_angle == pytest.approx(math.atan2(0.2, lam + disk), rel=1e-14)

    # the residual: M s' + D s - tau / 2, linear, zero at rest without forcing
    sums_c, sums_s = tau_c.sum(axis=-2), tau_s.sum(axis=-2)
    rest = model.residual(np.zeros((2, n)), np.zeros((2, n)), 0 * sums_c, 0 * sums_s, hover)
    assert rest.shape == (2, n) and np.all(rest == 0.0)
    sd = rng.normal(size=(2, n))
    full = model.residual(sd, s1, sums_c, sums_s, hover)
    static = model.residual(np.zeros((2, n)), s1, sums_c, sums_s, hover)
    assert np.allclose(full - static, sd @ mass.T, rtol=1e-13, atol=1e-15)
    forcing = model.residual(np.zeros((2, n)), np.zeros((2, n)), sums_c, sums_s, hover)
    tau = np.concatenate([sums_c, sums_s], axis=-1)
    assert np.allclose(forcing, -tau / 2, rtol=1e-14, atol=1e-15)

    # a batch of flows stacked: each trajectory's residual as with its own flow
    flows = [model.mass_flow(t) for t in (0.005, 0.009)]
    stacked = model.stack_flows(flows, (2,))
    batch = model.residual(sd, s1, sums_c, sums_s, stacked)
    for k, flow in enumerate(flows):
        one = model.residual(sd[k], s1[k], sums_c[k], sums_s[k], flow)
        assert np.allclose(batch[k], one, rtol=1e-14, atol=1e-15)


@pytest.mark.parametrize("name", registered_inflow_models())
def test_every_registered_inflow_model_keeps_the_contract(name):
    check_inflow_contract(name)


def test_the_builtin_models_are_registered_and_unknown_names_refused():
    assert registered_inflow_models()[:2] == ("peters-he", "uniform")
    with pytest.raises(ValueError, match="inflow='nope' is unknown: valid are peters-he, uniform"):
        get_inflow_model("nope")


def test_a_model_whose_pressures_do_not_scale_fails_the_contract(monkeypatch):
    # the checker itself: a planted defect (pressures not linear in the lift) is caught
    model = get_inflow_model("peters-he")
    original = model.pressures

    def offset(self, lift, psi):
        c, s = original(self, lift, psi)
        return c + 1e-3, s

    monkeypatch.setattr(model, "pressures", offset)
    with pytest.raises(AssertionError):
        check_inflow_contract("peters-he")


def test_the_peters_he_model_is_the_paper_s_three_states():
    # inflow_power 1: alpha_1^0, alpha_2^1, beta_2^1 (Peters & He 1995; the paper's 3 states)
    model, _ = _model("peters-he")
    assert model.state_labels() == ["inflow collective", "inflow longitudinal", "inflow lateral"]
    assert _model("peters-he", inflow_power=2)[0].n_states == 6
