"""The worked example of docs/blade-models.md (the gallery's "Adding a blade model"), run
through the blade contract.

The example's model, its source up to the gallery's first cell separator (``# %%``), is written
to a module file (the generated-code cache is keyed by the model file's text), imported, which
registers it, and every contract check of ``tests/test_blade_contract.py`` runs on it.
"""

import importlib.util
import sys
from pathlib import Path

import pytest
import test_blade_contract as contract

EXAMPLE = (
    Path(__file__).resolve().parent.parent / "docs" / "examples" / "plot_adding_a_blade_model.py"
)


@pytest.fixture(scope="module")
def doc_model(tmp_path_factory):
    model, separator, _ = EXAMPLE.read_text().partition("\n# %%")
    assert separator, "the example's model is followed by its first cell"
    path = tmp_path_factory.mktemp("model") / "flap_first.py"
    path.write_text(model)
    spec = importlib.util.spec_from_file_location("doc_flap_first", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules["doc_flap_first"] = module
    spec.loader.exec_module(module)
    return module.FlapFirstBlade.name


@pytest.mark.parametrize(
    "check",
    [
        contract.test_model_declares_its_interface,
        contract.test_mass_matrix_and_equilibrium,
        contract.test_isolated_rotating_frequencies,
        contract.test_centrifugal_stiffening_vanishes_with_rotor_speed,
    ],
)
def test_the_documented_model_passes_the_contract(doc_model, check):
    check(doc_model)


def test_the_documented_model_differs_from_the_rigid_one_only_at_third_order(doc_model):
    # The two hinge sequences give span vectors that differ by terms of third order
    # (cos(beta) sin(xi) against sin(xi), ...): the eps^2 equations are the same, the exact
    # ones differ at a finite moving state.
    import numpy as np

    from rotorbody.model.system import RotorBodySystem

    p = contract.BASE
    n = 2 * p.n_blades
    q = np.zeros(n)
    q[:2] = (0.1, 0.05)
    rates, zero = np.roll(q, 1), np.zeros(n)

    def residuals(ordering):
        return [
            RotorBodySystem(p, "clamped", blade_model=m, ordering=ordering).residual(
                0.0, q, rates, zero
            )
            for m in ("rigid", doc_model)
        ]

    a, b = residuals("eps2")
    np.testing.assert_allclose(a, b, atol=1e-15)
    a, b = residuals("exact")
    assert np.abs(a - b).max() > 1e-5
