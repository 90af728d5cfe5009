"""The Exudyn model with the shared sectional aerodynamics (multibody/flight.py) against the
analytic model: modes about the hover trim with thrust, loads of the trimmed rotor, Floquet
modes in forward flight. Reference: the analytic model (docs/multibody.md).
"""

import pytest

from analytic.params import RotorBodyParameters

pytestmark = pytest.mark.multibody

VACUUM = RotorBodyParameters(lock_number=0.0)


@pytest.mark.parametrize("n_blades", [3, 4, 6])
def test_hover_modes_with_thrust_agree(n_blades):
    # Ground resonance with aerodynamics: the Exudyn tree with the shared sectional
    # aerodynamics linearised by Exudyn about the hover trim, against the analytic hover modes
    # (exact ordering, momentum inflow held), every mode within the tolerances.
    from comparisons.compare import compare_hover_modes

    for omega_h, zeta in ((0.0, 0.0), (0.6, 0.02)):
        p = RotorBodyParameters(
            n_blades=n_blades, interblade_stiffness=omega_h, interblade_damping=zeta
        )
        cases, analytic, multibody = compare_hover_modes(p)
        assert not [c for c in cases if not c.ok], (n_blades, omega_h)
    assert analytic["lag regressive"].real < 0 < analytic["flap collective"].frequency


@pytest.mark.parametrize("advance_ratio", [0.0, 0.2])
@pytest.mark.parametrize("omega_h", [0.0, 0.4, 0.8, 1.2])
def test_loads_of_the_trimmed_rotor_agree(advance_ratio, omega_h):
    # The analytic propulsive trim (exact ordering) and the Exudyn rotor with the same
    # sectional aerodynamics, controls and inflow: root flap and lag moments of blade 1 and
    # the force of element 1 over a revolution within 3 % of their peak-to-peak (the issue).
    from comparisons.compare import compare_loads

    p = RotorBodyParameters(advance_ratio=advance_ratio, interblade_stiffness=omega_h)
    cases, analytic, multibody = compare_loads(p)
    for case in cases:
        print(
            f"{case.label}: {case.quantity} measure {case.analytic:.6f}, max difference "
            f"{case.difference:.2e} (tolerance {case.tolerance:.2e})"
        )
    bad = [c for c in cases if not c.ok]
    assert not bad, bad
    assert multibody.azimuth.size == 192 and multibody.azimuth[0] == 0.0


def test_aerodynamic_loads_act_on_the_multibody_rotor():
    # More collective, more lift: the blade flaps up, in hover by about
    # d beta = (gamma / 8) d theta / nu_beta^2 (rigid hinged blade, Johnson sec. 5.7,
    # with the root spring in nu_beta^2), the inflow held.
    from dataclasses import replace

    from analytic.trim import propulsive_trim
    from comparisons.compare import flight_inputs
    from multibody.flight import simulate_flight

    p = RotorBodyParameters()
    trim = propulsive_trim(p, "air", ordering="exact")
    inputs = flight_inputs(trim)
    nb = p.n_blades
    start = (trim.q[0, : 2 * nb], trim.qd[0, : 2 * nb])
    base = simulate_flight(p, inputs, *start, revolutions=1, steps_per_rev=96)
    more = simulate_flight(
        p,
        replace(inputs, collective=inputs.collective + 0.01),
        *start,
        revolutions=1,
        steps_per_rev=96,
    )
    rise = more.flap_angle[-1, 0] - base.flap_angle[-1, 0]
    assert rise > 0.0
    assert rise == pytest.approx(p.lock_number / 8 * 0.01 / p.flap_frequency**2, rel=0.5)


@pytest.mark.parametrize("advance_ratio, omega_h", [(0.2, 0.6), (0.35, 1.2)])
def test_forward_flight_floquet_agrees(advance_ratio, omega_h):
    # Route (b) in flight: about the propulsive trim (free body, momentum inflow held), the
    # multibody model's RK4 Floquet analysis of Exudyn's equations with the shared sectional
    # aerodynamics, linearised along the analytic trim's revolution, against the analytic
    # trimmed-state Floquet modes: real parts within 1e-4 per rev, frequencies 0.1 %.
    from comparisons.compare import compare_flight_floquet

    p = RotorBodyParameters(advance_ratio=advance_ratio, interblade_stiffness=omega_h)
    cases, analytic, _ = compare_flight_floquet(p)
    bad = [c for c in cases if not c.ok]
    assert not bad, bad
    assert analytic["lag regressive"].real < 0.0
