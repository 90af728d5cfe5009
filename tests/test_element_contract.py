"""Every registered interblade element law through the same checks (the interface of
rotorbody.model.elements.base), as tests/test_blade_contract.py does for the blade models.

References: the paper's element (a linear spring and viscous damper, omega_h^2 and c_IB about
the hinge, docs/conventions.md) for the linear law; the interface's statement that one
expression serves SymPy and NumPy. ``check_element_contract`` also runs on the toy law of
tests/test_toy_models.py, registered from that file alone.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from rotorbody.model.axial_element import RATE, STRETCH, AxialElement
from rotorbody.model.elements import get_element_model, registered_element_models
from rotorbody.model.params import RotorBodyParameters


def check_element_contract(name: str) -> None:
    """The interface's promises for the registered law ``name`` (raises AssertionError)."""
    law = get_element_model(name)
    params = RotorBodyParameters(interblade_stiffness=0.4, interblade_damping=0.02)
    element = params.element(1)
    values = law.parameter_values(element)
    assert set(values) == set(law.parameter_names)
    arm = element.interblade_attachment
    # no force at rest, tension for a stretch: the element restores
    assert float(law.force(0.0, 0.0, values, arm, np)) == 0.0
    assert float(law.force(1e-3, 0.0, values, arm, np)) > 0.0
    # one expression for SymPy and NumPy: the symbolic force evaluated equals the numeric one
    symbols = {n: sp.Symbol(n) for n in law.parameter_names}
    h = sp.Symbol("h", positive=True)
    expression = law.force(STRETCH, RATE, symbols, h, sp)
    rng = np.random.default_rng(5)
    for stretch, rate in rng.normal(scale=0.01, size=(5, 2)):
        exact = expression.subs({STRETCH: stretch, RATE: rate, h: arm})
        exact = exact.subs({symbols[n]: v for n, v in values.items()})
        numeric = float(law.force(stretch, rate, values, arm, np))
        assert float(exact) == pytest.approx(numeric, rel=1e-13, abs=1e-300)
    # array arguments broadcast (the loads evaluate every sample and element at once)
    grid = law.force(np.full((4, 3), 1e-3), np.zeros((4, 3)), values, arm, np)
    assert np.shape(grid) == (4, 3)
    # its flag says what the derivation finds: linear laws become the energy and dissipation
    linear = AxialElement(sp.Integer(0), sp.Integer(1), expression).linear_coefficients()
    assert law.linear == (linear is not None)
    # the elements act when a parameter is nonzero, not when all are zero
    assert law.active({n: np.array([v]) for n, v in values.items()})
    assert not law.active({n: np.array([0.0]) for n in law.parameter_names})
    assert all(path.exists() for path in law.definition_files())


def both_models_at_a_lagged_state(params, rate_scale):
    """The exact residuals of the analytic and the multibody ground models at one coned, lagged
    state with rates (``rate_scale`` times the state shifted by one coordinate), and the
    multibody model's with the linear law: ``(analytic, multibody, linear)``."""
    from rotorbody.model.system import RotorBodySystem
    from rotorbody.multibody.tree import residual

    nb, a = params.n_blades, 0.08
    q = np.zeros(2 * nb + 2)
    q[0 : 2 * nb : 2] = a
    q[1 : 2 * nb : 2] = -0.5 * a * np.array([1.0, 0.8, 1.2])
    q[2 * nb :] = [0.3 * a, -0.2 * a]
    qd = rate_scale * np.roll(q, 1)
    multibody = residual(params, "ground", q, qd)
    analytic = RotorBodySystem(params, "ground", ordering="exact").residual(0.0, q, qd, 0 * q)
    linear = residual(params.replace(element_model="linear"), "ground", q, qd)
    return analytic, multibody, linear


@pytest.mark.parametrize("name", registered_element_models())
def test_every_registered_element_law_keeps_the_contract(name):
    check_element_contract(name)


def test_the_linear_law_is_the_paper_s_spring_and_damper():
    # F = (omega_h^2 / h^2)(L - L0) + (c_IB / h^2) L' (docs/conventions.md), per I_b Omega^2 / R
    law = get_element_model("linear")
    element = RotorBodyParameters(interblade_stiffness=0.4, interblade_damping=0.02).element(1)
    h = element.interblade_attachment
    values = law.parameter_values(element)
    expected = 0.4**2 / h**2 * 2e-3 + element.interblade_damping_coefficient / h**2 * 5e-3
    assert law.force(2e-3, 5e-3, values, h, np) == pytest.approx(expected, rel=1e-15)


def test_unknown_laws_are_refused_in_one_line():
    from rotorbody.errors import ParameterError

    with pytest.raises(ParameterError, match="element_model"):
        RotorBodyParameters(element_model="nope")
    with pytest.raises(ValueError, match="element_model='nope' is unknown: valid are linear"):
        get_element_model("nope")


def test_a_law_that_pushes_at_rest_fails_the_contract(monkeypatch):
    # the checker itself: a planted defect (a preload) is caught
    law = type(get_element_model("linear"))
    original = law.force
    monkeypatch.setattr(law, "force", lambda self, s, r, p, h, f: original(self, s, r, p, h, f) + 1)
    with pytest.raises(AssertionError):
        check_element_contract("linear")
