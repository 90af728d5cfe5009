"""Parameters: the paper's Table 1 as defaults, and every validation rule."""

import math

import numpy as np
import pytest

from rotorbody.model.glossary import GLOSSARY
from rotorbody.model.params import FIELD_SPECS, ParameterError, RotorBodyParameters

# The paper, Table 1 ("Description of baseline parameters"); C_T/sigma = 0.1 with sigma = 0.08
# is C_T = 0.008, the ground-resonance case of Figs. 5-7.
TABLE_1 = {
    "n_blades": 3,
    "solidity": 0.08,
    "lock_number": 7.0,
    "hinge_offset": 0.0,
    "cg_offset": 0.0,
    "hub_height": 0.25,
    "roll_inertia": 6.0,
    "pitch_inertia": 25.0,
    "product_inertia": 5.0,
    "flap_frequency": 1.05,
    "lag_frequency": 0.35,
    "pitch_frequency": 0.7,
    "roll_frequency": 0.8,
    "flap_lag_coupling": 0.0,
    "blade_loading": 0.1,
    "lift_slope": 2 * math.pi,
    "drag_coefficient": 0.01,
    "fuselage_drag": 0.0125,
    "inflow_power": 1,
    "interblade_stiffness": 0.0,
    "interblade_damping": 0.0,
    "interblade_mass": 0.0,
    "interblade_attachment": 0.1,
}


def test_defaults_are_table_1():
    p = RotorBodyParameters()
    for name, value in TABLE_1.items():
        assert getattr(p, name) == value, name


def test_every_field_has_a_spec_and_a_glossary_entry():
    names = list(RotorBodyParameters().as_dict())
    assert names == list(FIELD_SPECS)
    assert set(GLOSSARY) == set(names)


def test_derived_quantities_against_independent_routes():
    # The derived quantities of docs/conventions.md (Blade, Interblade element), each by a
    # route that does not retype its formula
    from scipy.integrate import quad

    from rotorbody.analysis import in_vacuo_modes

    e = 0.05
    p = RotorBodyParameters(
        hinge_offset=e,
        lock_number=0.0,
        flap_damping=0.0,
        lag_damping=0.0,
        interblade_stiffness=0.0,
    )
    # the uniform blade: a uniform rod from the hinge to the tip, integrated (per R, I_b)
    length = 1.0 - e
    mass, first, inertia = (quad(lambda r, k=k: r**k, 0.0, length)[0] for k in (0, 1, 2))
    assert p.effective_blade_mass == pytest.approx(mass / inertia, rel=1e-12)
    assert p.effective_blade_first_moment == pytest.approx(first / inertia, rel=1e-12)
    # the root springs: the derived equations' isolated rotating blade has the given
    # frequencies (nu^2 = 1 + e S / I_b + K_beta / (I_b Omega^2), and likewise in lag)
    modes = in_vacuo_modes(p, "clamped")
    assert modes["flap collective"].frequency == pytest.approx(p.flap_frequency, rel=1e-10)
    assert modes["lag collective"].frequency == pytest.approx(p.lag_frequency, rel=1e-10)
    # the element's undeformed length: the chord between the pins of adjacent blades
    radius = e + p.interblade_attachment
    pins = [radius * np.array([math.cos(a), math.sin(a)]) for a in (0.0, 2 * math.pi / 3)]
    assert p.interblade_length == pytest.approx(np.linalg.norm(pins[1] - pins[0]), rel=1e-12)


@pytest.mark.parametrize(
    "changes, name",
    [
        ({"n_blades": 1}, "n_blades"),
        ({"n_blades": 3.5}, "n_blades"),
        ({"hinge_offset": -0.1}, "hinge_offset"),
        ({"hinge_offset": 1.0}, "hinge_offset"),
        ({"flap_frequency": 0.9}, "flap_frequency"),  # negative implied flap spring
        ({"hinge_offset": 0.2, "flap_frequency": 1.3, "lag_frequency": 0.35}, "lag_frequency"),
        ({"lag_frequency": 0.0}, "lag_frequency"),
        ({"lag_damping": -0.01}, "lag_damping"),
        ({"flap_damping": -0.01}, "flap_damping"),
        ({"flap_lag_coupling": 1.5}, "flap_lag_coupling"),
        ({"pitch_lag_coupling": -1.5}, "pitch_lag_coupling"),
        ({"interblade_stiffness": -1.0}, "interblade_stiffness"),
        ({"interblade_damping": -0.01}, "interblade_damping"),
        ({"interblade_mass": -0.1}, "interblade_mass"),
        ({"interblade_attachment": 0.0}, "interblade_attachment"),
        ({"interblade_attachment": 0.99, "hinge_offset": 0.05}, "interblade_attachment"),
        ({"lock_number": -1.0}, "lock_number"),
        ({"solidity": 0.0}, "solidity"),
        ({"lift_slope": 0.0}, "lift_slope"),
        ({"drag_coefficient": -0.01}, "drag_coefficient"),
        ({"blade_loading": 0.0}, "blade_loading"),
        ({"advance_ratio": -0.1}, "advance_ratio"),
        ({"rotor_speed": 0.0}, "rotor_speed"),
        ({"pitch_frequency": -0.7}, "pitch_frequency"),
        ({"roll_frequency": -0.8}, "roll_frequency"),
        ({"pitch_damping": -0.1}, "pitch_damping"),
        ({"roll_damping": -0.1}, "roll_damping"),
        ({"cg_offset": 1.0}, "cg_offset"),
        ({"roll_inertia": 0.0}, "roll_inertia"),
        ({"pitch_inertia": -25.0}, "pitch_inertia"),
        ({"yaw_inertia": 0.0}, "yaw_inertia"),
        ({"product_inertia": 20.0}, "product_inertia"),  # I_xx I_zz <= I_xz^2
        ({"fuselage_drag": -1.0}, "fuselage_drag"),
        ({"inflow_power": 0}, "inflow_power"),
        ({"hub_height": math.nan}, "hub_height"),
        ({"lag_frequency": math.inf}, "lag_frequency"),
        ({"lock_number": True}, "lock_number"),
    ],
)
def test_invalid_values_name_the_parameter_and_its_range(changes, name):
    with pytest.raises(ParameterError) as info:
        RotorBodyParameters(**changes)
    assert info.value.name == name
    assert name in str(info.value) and "valid range" in str(info.value)


def test_unknown_name():
    with pytest.raises(ParameterError, match="'omega_h' is unknown: valid names are"):
        RotorBodyParameters().replace(omega_h=1.0)


def test_overrides_and_their_errors():
    p = RotorBodyParameters().with_overrides(["interblade_stiffness=0.4", "n_blades=4"])
    assert p.interblade_stiffness == 0.4 and p.n_blades == 4 and isinstance(p.n_blades, int)
    with pytest.raises(ParameterError, match="n_blades"):
        RotorBodyParameters().with_overrides(["n_blades=four"])
    with pytest.raises(ValueError, match="has no value: give NAME=VALUE"):
        RotorBodyParameters().with_overrides(["n_blades"])
    with pytest.raises(ValueError, match="integer k"):
        RotorBodyParameters().with_overrides(["blade[1.5].lag_frequency=0.3"])


def test_toml(tmp_path):
    path = tmp_path / "case.toml"
    path.write_text("[parameters]\nn_blades = 4\ninterblade_stiffness = 0.5\n")
    p = RotorBodyParameters.from_toml(path)
    assert (p.n_blades, p.interblade_stiffness, p.lag_frequency) == (4, 0.5, 0.35)
    flat = tmp_path / "flat.toml"
    flat.write_text("lock_number = 0\n")
    assert RotorBodyParameters.from_toml(flat).lock_number == 0.0
    bad = tmp_path / "bad.toml"
    bad.write_text("lag_frequncy = 0.3\n")
    with pytest.raises(ParameterError, match="lag_frequncy"):
        RotorBodyParameters.from_toml(bad)


def test_per_blade_and_per_element_overrides_follow_conventions():
    # docs/conventions.md, "Per-blade and per-element overrides": a blade's root spring and damper
    # follow its own frequency; the interblade damper's scale stays the rotor-wide sqrt(K_xi*).
    p = RotorBodyParameters(interblade_damping=0.02, lag_damping=0.03).with_overrides(
        ["blade[2].lag_frequency=0.5", "element[1].interblade_damping=0.04"]
    )
    own = p.blade(2)
    assert own.lag_root_stiffness == pytest.approx(0.25)
    assert own.lag_root_damping == pytest.approx(2 * 0.03 * 0.5)
    assert p.blade(1).lag_root_stiffness == pytest.approx(0.35**2)
    assert p.element(1).interblade_damping_coefficient == pytest.approx(2 * 0.04 * 0.35)
    assert p.element(2).interblade_damping_coefficient == pytest.approx(2 * 0.02 * 0.35)
    assert not p.is_isotropic
    assert RotorBodyParameters.from_mapping(p.as_dict()) == p  # manifests round-trip


@pytest.mark.parametrize(
    "assignment, name",
    [
        ("blade[0].lag_damping=0", "blade[0]"),
        ("blade[4].lag_damping=0", "blade[4]"),
        ("blade[1].hub_height=0.1", "blade[1].hub_height"),
        ("element[2].lag_damping=0", "element[2].lag_damping"),
        ("blade[1].lag_damping=-1", "blade[1].lag_damping"),
        ("blade[1].lag_frequency=0.1", "blade[1].lag_frequency"),  # negative spring with e > 0
    ],
)
def test_bad_overrides_name_the_blade(assignment, name):
    with pytest.raises(ParameterError) as info:
        RotorBodyParameters(hinge_offset=0.05).with_overrides([assignment])
    assert info.value.name == name


def test_blade_mass_properties_and_direct_lag_damper():
    p = RotorBodyParameters(
        hinge_offset=0.1,
        blade_mass=4.0,
        blade_first_moment=1.8,
        flap_frequency=1.1,
        lag_frequency=0.5,
    )
    assert p.effective_blade_first_moment == 1.8
    assert p.lag_root_stiffness == pytest.approx(0.5**2 - 0.1 * 1.8)  # K = w^2 - e S*
    with pytest.raises(ParameterError, match="blade_first_moment"):
        RotorBodyParameters(blade_mass=1.0, blade_first_moment=1.5)  # S*^2 > M* I*
    q = RotorBodyParameters(lag_damper=0.3)
    assert q.lag_root_damping == 0.3
    with pytest.raises(ParameterError, match="lag_damper"):
        RotorBodyParameters(lag_damper=0.3, lag_damping=0.01)
