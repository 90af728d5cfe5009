"""Mode identity and the paper's conventions (issue 16).

References: docs/conventions.md (Mode names and How a root is named: one label per eigenvalue
pair; Normalisation: ``blade_loading`` is C_T / sigma at the actual rotor speed); the paper's
Figs. 5-7 text ("the collective mode damping increases with rotor speed", at C_T = 0.008);
Peters & He (1995) for the inflow states' harmonics (lambda_1c the longitudinal, lambda_1s the
lateral gradient).
"""

import pytest

from rotorbody.analysis import modes, trim
from rotorbody.model.params import RotorBodyParameters
from rotorbody.stability.labels import inflow_labels
from rotorbody.stability.modes import Mode, ModeSet

BASE = RotorBodyParameters()


@pytest.mark.parametrize(
    "changes, condition",
    [
        ({}, "ground"),  # Table 1 baseline, hover trim with thrust
        ({"lock_number": 1000.0}, "ground"),  # where "lag collective" appeared three times
        ({"advance_ratio": 0.2}, "air"),  # Floquet about the propulsive trim
        ({"lock_number": 0.0}, "ground"),  # in vacuo
        ({"inflow_power": 3}, "clamped"),  # more inflow states than labels had names
    ],
)
def test_every_mode_set_has_unique_labels(changes, condition):
    result = modes(BASE.replace(**changes), condition)
    labels = [m.label for m in result.modes]
    assert len(set(labels)) == len(labels), labels
    for m in result.modes:  # the documented rule: the label is the dominant content unless
        # another mode has the same dominant content (coalescence or strong coupling)
        if not m.label_agrees:
            shared = [o for o in result.modes if o is not m and o.dominant == m.dominant]
            assert shared, (m.label, m.dominant)


def test_the_baseline_names_its_overdamped_and_inflow_modes():
    labels = modes(BASE, "ground").labels
    assert "inflow collective" in labels and "inflow" not in labels
    assert labels.count("flap collective") == 1
    high = modes(BASE.replace(lock_number=1000.0), "ground").labels
    assert any(label.endswith(" (overdamped)") for label in high)
    assert high.count("lag collective") == 1


def test_inflow_labels_follow_the_peters_he_states():
    assert inflow_labels(3) == ["inflow collective", "inflow longitudinal", "inflow lateral"]
    # highest power 2: cosine states (0,1) (0,3) (1,2) (2,3), sine states (1,2) (2,3)
    assert inflow_labels(6) == [
        "inflow collective",
        "inflow collective 2",
        "inflow longitudinal",
        "inflow cyclic2 cos",
        "inflow lateral",
        "inflow cyclic2 sin",
    ]
    with pytest.raises(ValueError, match="inflow states"):
        inflow_labels(4)


def test_a_mode_set_refuses_duplicate_labels():
    mode = Mode("lag regressive", 0.7, 0.01, -0.01, {"lag regressive": 1.0}, 0.01 + 0.7j, None)
    with pytest.raises(ValueError, match="more than one mode: lag regressive"):
        ModeSet(BASE, "ground", (mode, mode), ())


def test_thrust_is_held_at_the_actual_rotor_speed():
    # docs/conventions.md, Normalisation: C_T / sigma at the actual speed; the trim's target
    # in nominal units is C_T Omega_R^2 (thrust per rho pi R^2 (Omega R)^2)
    for speed in (0.8, 1.0, 1.1):
        result = trim(BASE.replace(rotor_speed=speed), "ground")
        expected = BASE.blade_loading * BASE.solidity * speed**2
        assert result.thrust_coefficient == pytest.approx(expected, rel=1e-12)
        assert result.force[2] == pytest.approx(expected, rel=1e-9)  # the rotor's own force


def test_collective_damping_increases_with_rotor_speed():
    # the paper (Figs. 5-7, C_T = 0.008): "the collective mode damping increases with rotor
    # speed"; with constant thrust instead it falls (-0.0149 at 80 % to -0.0096 at 110 %)
    real = [
        modes(BASE.replace(rotor_speed=s), "ground")["lag collective"].real
        for s in (0.8, 0.9, 1.0, 1.1)
    ]
    assert all(b < a for a, b in zip(real, real[1:], strict=False)), real
