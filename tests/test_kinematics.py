"""Kinematics against the paper's element vector r_hi,i+-1 ("Rotor-Body Equations").

The paper prints the vector between the attachment points of blades i and i+-1 to second
order in (beta, xi, alpha_p, alpha_r). Our exact inertial vector (the rotations of
docs/conventions.md, Geometry and kinematics) must agree with it up to third-order terms:
halving the amplitude divides the difference by ~8.
"""

import math

import numpy as np
import pytest
import sympy as sp

from rotorbody.model import derive
from rotorbody.model.blades import get_blade_model


def paper_element_vector(e, h, psi_i, psi_j, b_i, b_j, x_i, x_j, a_p, a_r):
    """The paper's r_hi,i+-1, transcribed term by term."""
    ci, cj, si, sj = math.cos(psi_i), math.cos(psi_j), math.sin(psi_i), math.sin(psi_j)
    k = 1 + e / h
    x = (
        k * (1 - 0.5 * a_p**2) * (ci - cj)
        - a_p * (b_i - b_j)
        - 0.5 * (b_i**2 * ci - b_j**2 * cj + x_i**2 * ci - x_j**2 * cj)
        - (x_i * si - x_j * sj)
    )
    y = (
        k * ((1 - 0.5 * a_r**2) * (si - sj) - a_r * a_p * (ci - cj))
        + (x_i * ci - x_j * cj)
        - 0.5 * (x_i**2 * si - x_j**2 * sj + b_i**2 * si - b_j**2 * sj)
        - a_r * (b_i - b_j)
    )
    z = (
        k * (a_p * (ci - cj) + a_r * (si - sj))
        - a_p * (x_i * si - x_j * sj)
        + a_r * (x_i * ci - x_j * cj)
        + b_i
        - b_j
    )
    return h * np.array([x, y, z])


@pytest.mark.parametrize("spacing", [2 * math.pi / 3, 2 * math.pi / 5])
def test_element_vector_matches_the_paper_to_second_order(spacing):
    model = get_blade_model("rigid")
    component = derive.element_mass_component(model)
    r_i, r_j = component.vectors
    coords = {c.name: c.q for c in component.coords}
    p = {s.name: s for s in component.params}
    psi = component.clock.psi
    alpha_n = component.inputs[1]
    names = ["beta", "beta_n", "xi", "xi_n", "alpha_p", "alpha_r"]
    f = sp.lambdify(
        [p["e"], p["h"], p["h_f"], p["X_cg"], psi, alpha_n, *(coords[n] for n in names)],
        list(r_i - r_j),
    )
    e, h, psi_i = 0.05, 0.1, 0.7
    direction = np.array([0.8, -0.5, 0.6, -0.9, 0.4, -0.7])
    differences = []
    for amplitude in (0.02, 0.01):
        b_i, b_j, x_i, x_j, a_p, a_r = amplitude * direction
        ours = np.array(f(e, h, 0.25, 0.03, psi_i, spacing, b_i, b_j, x_i, x_j, a_p, a_r), float)
        paper = paper_element_vector(e, h, psi_i, psi_i + spacing, b_i, b_j, x_i, x_j, a_p, a_r)
        differences.append(np.linalg.norm(ours - paper))
    assert differences[0] > 1e-9  # third-order terms exist
    assert differences[0] / differences[1] == pytest.approx(8.0, rel=0.1)


@pytest.mark.parametrize("model", ["rigid", "elastic-hinged-2"])
def test_total_derivative_equals_the_derivative_by_every_symbol(model):
    """The one-pass derivative of the exact derivation (kinematics.total_derivative) against
    the chain rule by each symbol (kinematics.time_derivative, SymPy's diff): the blade's
    point positions differentiated twice, and a function outside the chain rule's table."""
    from rotorbody.model.kinematics import time_derivative, total_derivative

    component = derive.blade_component(get_blade_model(model))
    coords, clock = component.coords, component.clock
    rng = np.random.default_rng(20261217)
    exprs = [x for v in component.vectors for x in v]
    if model == "rigid":
        exprs.append(sp.atan(exprs[0]) * sp.sqrt(1 + exprs[1] ** 2))  # the fallback, a power
    else:  # SymPy's route takes seconds for each of the elastic blade's
        exprs = exprs[:1]
    memo: dict = {}
    for expr in exprs:
        one = total_derivative(total_derivative(expr, coords, clock, memo), coords, clock, memo)
        ref = time_derivative(time_derivative(expr, coords, clock), coords, clock)
        symbols = sorted((one - ref).free_symbols | ref.free_symbols, key=str)
        f = sp.lambdify(symbols, [one, ref], "numpy")
        for _ in range(3):
            a, b = f(*rng.uniform(0.2, 0.9, len(symbols)))
            assert a == pytest.approx(b, rel=1e-12, abs=1e-12)
