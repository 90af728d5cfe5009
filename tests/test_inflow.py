"""Peters-He inflow: shape functions, orthogonality, axial-flow influence, apparent mass.

References: Peters & He, J. Aircraft 32(2), 1995 (closed forms, restated in
rotorbody/aero/inflow/peters_he.py); the normalised Legendre functions from scipy.special.lpmv
(Abramowitz & Stegun ch. 8) with int_0^1 (Pbar_n^m)^2 d nu = 1; hand-expanded low-order shape
functions: phi_1^0 = sqrt(3), phi_2^1 = sqrt(15/2) r, phi_3^0 = sqrt(7) (2 - 5 r^2) / 2.
"""

import math

import numpy as np
import pytest

from rotorbody.aero.inflow.peters_he import (
    InflowField,
    normalized_legendre,
    peters_he_matrices,
    shape_function,
    states,
)

NODES, WEIGHTS = np.polynomial.legendre.leggauss(40)
NU = 0.5 * (NODES + 1.0)  # Gauss points on [0, 1]
W = 0.5 * WEIGHTS


@pytest.mark.parametrize("power, count", [(1, 3), (2, 6), (3, 10), (4, 15)])
def test_state_counts(power, count):
    m = peters_he_matrices(power, 0.3)
    assert m.n_states == count
    assert m.M_cos.shape == m.L_cos.shape == (len(m.cos_states),) * 2
    assert m.M_sin.shape == m.L_sin.shape == (len(m.sin_states),) * 2
    assert power == 1 and m.cos_states == [(0, 1), (1, 2)] and m.sin_states == [(1, 2)] or power > 1


def test_shape_functions_are_normalised_legendre_over_nu():
    r = np.linspace(0.0, 0.99, 23)
    nu = np.sqrt(1 - r**2)
    np.testing.assert_allclose(shape_function(0, 1, r), math.sqrt(3.0), rtol=1e-12)
    np.testing.assert_allclose(shape_function(1, 2, r), math.sqrt(7.5) * r, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(
        shape_function(0, 3, r), math.sqrt(7) * (2 - 5 * r**2) / 2, atol=1e-12
    )
    for m, n in states(4, "cos"):
        np.testing.assert_allclose(shape_function(m, n, r), normalized_legendre(m, n, nu) / nu)
        assert np.sum(W * normalized_legendre(m, n, NU) ** 2) == pytest.approx(1.0, abs=1e-12)
    # the tip (nu = 0) is the polynomial's limit, finite
    assert shape_function(0, 3, np.array([1.0]))[0] == pytest.approx(-1.5 * math.sqrt(7), rel=1e-9)


def test_shape_functions_orthogonal_to_normalised_legendre():
    # int_0^1 phi_j^m(r) Pbar_n^m(nu(r)) r dr = int_0^1 Pbar_j^m Pbar_n^m d nu = delta_jn for
    # n + m, j + m odd. Integrated over the disk radius through r = sin(theta) (smooth, so
    # Gauss quadrature converges), with phi evaluated as a function of r.
    theta = 0.25 * math.pi * (NODES + 1.0)
    dtheta = 0.25 * math.pi * WEIGHTS
    r, nu = np.sin(theta), np.cos(theta)
    for m in range(4):
        ns = [n for n in range(m + 1, 9, 2)]
        for j in ns:
            for n in ns:
                integrand = shape_function(m, j, r) * normalized_legendre(m, n, nu) * r * nu
                value = np.sum(dtheta * integrand)  # r dr = r cos(theta) d theta
                assert value == pytest.approx(float(j == n), abs=1e-12), (m, j, n)


@pytest.mark.parametrize("power", [1, 2, 3, 4])
def test_axial_flow_influence_is_the_projection_integral(power):
    m = peters_he_matrices(power, 0.0)
    for kind, matrix in (("cos", m.L_cos), ("sin", m.L_sin)):
        for a, (r, j) in enumerate(states(power, kind)):
            for b, (mm, n) in enumerate(states(power, kind)):
                if r != mm:
                    assert matrix[a, b] == 0.0
                    continue
                integral = np.sum(
                    W * normalized_legendre(r, j, NU) * normalized_legendre(r, n, NU) * NU
                )
                assert matrix[a, b] == pytest.approx(integral, abs=1e-12), (kind, r, j, n)


def test_apparent_mass_is_diagonal_closed_form():
    m = peters_he_matrices(2, 0.4)
    # K_n^m = (2/pi) H_n^m: H_1^0 = 1, H_3^0 = 4/9, H_2^1 = 2/3, H_3^2 = 4!!0!!/(5!!1!!) = 8/15
    expected_cos = {(0, 1): 2 / math.pi, (0, 3): 8 / (9 * math.pi), (1, 2): 4 / (3 * math.pi)}
    expected_cos[(2, 3)] = 16 / (15 * math.pi)
    assert np.count_nonzero(m.M_cos - np.diag(np.diag(m.M_cos))) == 0
    for i, s in enumerate(m.cos_states):
        assert m.M_cos[i, i] == pytest.approx(expected_cos[s], rel=1e-14)
    for i, s in enumerate(m.sin_states):
        assert m.M_sin[i, i] == pytest.approx(expected_cos[s], rel=1e-14)


def test_skewed_flow_couples_harmonics_and_vanishes_in_axial_flow():
    axial, skewed = peters_he_matrices(1, 0.0), peters_he_matrices(1, 0.6)
    assert axial.L_cos[0, 1] == 0.0 and skewed.L_cos[0, 1] != 0.0
    assert skewed.L_cos[1, 1] != skewed.L_sin[0, 0]  # cosine and sine differ in skewed flow


def test_pressure_coefficients_of_uniform_lift():
    # Uniform lift l on every blade: tau_1^0 = (1/2pi) Nb l int phi_1^0 dr = sqrt(3) Nb l/(2pi);
    # the first-harmonic ones cancel over equally spaced blades.
    m = peters_he_matrices(1, 0.0)
    r, w = NU, W
    lift = np.full((4, r.size), 0.2)
    field = InflowField.on(m, r, w)
    blade_c, blade_s = field.blade_pressures(lift, np.arange(4) * math.pi / 2 + 0.3)
    tau_c, tau_s = blade_c.sum(axis=-2), blade_s.sum(axis=-2)
    assert tau_c[0] == pytest.approx(math.sqrt(3) * 4 * 0.2 / (2 * math.pi), rel=1e-12)
    assert abs(tau_c[1]) < 1e-14 and abs(tau_s[0]) < 1e-14
    # phi_1^0 = sqrt(3) everywhere (the uniform state's shape)
    at = InflowField.on(m, [0.5]).at(np.array([1.0, 0.0, 0.0]), np.array([0.0]))
    assert at[0, 0] == pytest.approx(math.sqrt(3))


@pytest.mark.parametrize(
    "bad", [{"highest_power": 0}, {"skew_angle": 1.6}, {"skew_angle": math.nan}]
)
def test_bad_input(bad):
    kwargs = {"highest_power": 1, "skew_angle": 0.1, **bad}
    with pytest.raises(ValueError, match=next(iter(bad))):
        peters_he_matrices(**kwargs)


def test_mass_flow_in_hover_and_edgewise_flight():
    # Peters & He (1995): hover, lambda_T = lambda_m = lambda: V_T = lambda, V = 2 lambda;
    # edgewise flight (lambda_T -> 0): V_T = V = mu.
    from rotorbody.aero.inflow.peters_he import mass_flow_matrices

    m = peters_he_matrices(2, 0.0)
    v_c, v_s = mass_flow_matrices(m, 0.0, 0.06, 0.06)
    assert v_c[0, 0] == pytest.approx(0.06) and np.allclose(np.diag(v_c)[1:], 0.12)
    assert np.allclose(np.diag(v_s), 0.12)
    v_c, v_s = mass_flow_matrices(m, 0.3, 0.0, 0.0)
    assert np.allclose(np.diag(v_c), 0.3) and np.allclose(np.diag(v_s), 0.3)


def _gamma_huang_peters(r, j, m, n):
    """Gamma in the form of the Huang-Peters inflow of OpenCOPTER (Penn State,
    source/opencopter/inflow/huangpeters/system.d, after Peters & He 1995): the r + m odd
    coefficient as sign(r - m) / (sqrt(K_n^m K_j^r) sqrt((2n + 1)(2j + 1))) with
    K_n^m = (pi / 2)^((-1)^(n + m)) H_n^m: another algebraic form, written independently."""
    from rotorbody.aero.inflow.peters_he import h_factor

    def k(mm, nn):
        return (math.pi / 2.0) ** ((-1.0) ** (nn + mm)) * h_factor(mm, nn)

    if (r + m) % 2 == 0:
        return (
            2.0
            * (-1.0) ** ((n + j - 2 * r) / 2)
            * math.sqrt((2 * n + 1) * (2 * j + 1))
            / (
                math.sqrt(h_factor(m, n) * h_factor(r, j))
                * (n + j)
                * (n + j + 2)
                * ((n - j) ** 2 - 1)
            )
        )
    if abs(n - j) == 1:
        return math.copysign(1.0, r - m) / (
            math.sqrt(k(m, n) * k(r, j)) * math.sqrt((2 * n + 1) * (2 * j + 1))
        )
    return 0.0


@pytest.mark.parametrize("power", [1, 2, 4])
def test_skewed_influence_matches_an_independent_transcription(power):
    # Every L entry, including the skewed-flow ones between harmonics of different parity,
    # against the OpenCOPTER form of Gamma and its skew factors
    # X^m (r = 0), X^|m-r| +/- (-1)^min(r,m) X^(m+r) (cosine/sine), X = tan(chi/2).
    chi = 1.2
    x = math.tan(chi / 2)
    mats = peters_he_matrices(power, chi)
    for kind, rows, matrix in (
        ("cos", mats.cos_states, mats.L_cos),
        ("sin", mats.sin_states, mats.L_sin),
    ):
        for a, (r, j) in enumerate(rows):
            for b, (m, n) in enumerate(rows):
                if r == 0:
                    factor = x**m
                else:
                    sign = 1.0 if kind == "cos" else -1.0
                    factor = x ** abs(r - m) + sign * (-1.0) ** min(r, m) * x ** (r + m)
                expected = factor * _gamma_huang_peters(r, j, m, n)
                assert matrix[a, b] == pytest.approx(expected, rel=1e-12, abs=1e-15), (
                    kind,
                    r,
                    j,
                    m,
                    n,
                )


def test_thrust_in_edgewise_flow_gives_more_inflow_at_the_rear():
    # Glauert (ARC R&M 1111, 1926) and Coleman, Feingold & Stempin (NACA ARR L5E10, 1945):
    # the skewed wake makes the induced inflow grow from the front of the disk (psi = 180 deg)
    # to the rear (psi = 0), in proportion to tan(chi / 2). Steady Peters-He response to a
    # pure thrust forcing tau_1^0: alpha = L V^-1 tau / 2.
    gradients = []
    for chi in (0.3, 0.6, 1.2):
        mats = peters_he_matrices(1, chi)
        alpha = mats.L_cos[:, 0] * 0.01 / 2  # V = 1
        beta = np.zeros(len(mats.sin_states))
        field = InflowField.on(mats, [0.8])
        rear, front = field.at(np.concatenate([alpha, beta]), np.array([0.0, math.pi]))[:, 0]
        assert rear > front
        gradients.append(float((rear - front) / (rear + front)) / math.tan(chi / 2))
    np.testing.assert_allclose(gradients, gradients[0], rtol=1e-12)  # linear in tan(chi/2)
