"""The Exudyn model with the shared sectional aerodynamics (rotorbody/multibody/flight.py) against
the analytic model: modes about the hover trim with thrust, loads of the trimmed rotor, Floquet
modes in forward flight. Reference: the analytic model (docs/multibody.md).
"""

import numpy as np
import pytest

from rotorbody.compare import Tolerances
from rotorbody.model.params import RotorBodyParameters

pytestmark = pytest.mark.multibody

VACUUM = RotorBodyParameters(lock_number=0.0)

# The agreement the two models reach on this file's cases, not the generous tolerances of
# `rotorbody compare` (rotorbody.compare.GENEROUS: 1e-3 relative, 1e-4 per rev, 3 % of a
# load). Measured at c15e23e as the largest difference over every case of each test (a pytest
# plugin wrapping rotorbody.compare's case builders; docs/multibody.md, Agreement):
# modes about the hover trim with thrust, 6.8e-7 relative in frequency and 1.4e-7 per rev in
# real part (Exudyn's numerical Jacobian of the aerodynamic user force)
HOVER_THRUST = Tolerances(frequency=5e-6, real=1e-6)
# the loads in hover are steady and agree to round-off: 6.7e-12 of the mean at most
# (omega_h 1.2, the lag moment; 4e-15 without elements)
HOVER_LOADS = Tolerances(load=5e-11)
# at mu = 0.2 the analytic trim's 24 steps per rev against the multibody model's 192: the
# largest difference per peak-to-peak is 2.6e-4 (flap), 1.1e-3 (lag), 6.0e-4 (element)
FLIGHT_LOADS = Tolerances(
    load={"flap_root_moment": 1e-3, "lag_root_moment": 3e-3, "interblade_force": 2e-3}
)
# Floquet in flight, 32 RK4 steps per rev in the multibody model: 2.8e-4 relative in
# frequency, 1.6e-5 per rev in real part; the generous set is already this close (3.6x, 6x)
FLIGHT_FLOQUET = Tolerances(frequency=1e-3, real=1e-4)


@pytest.mark.parametrize("n_blades", [3, 4, 6])
def test_hover_modes_with_thrust_agree(n_blades):
    # Ground resonance with aerodynamics: the Exudyn tree with the shared sectional
    # aerodynamics linearised by Exudyn about the hover trim, against the analytic hover modes
    # (exact ordering, momentum inflow held), every mode within the measured agreement.
    from rotorbody.compare import compare_hover_modes

    for omega_h, zeta in ((0.0, 0.0), (0.6, 0.02)):
        p = RotorBodyParameters(
            n_blades=n_blades, interblade_stiffness=omega_h, interblade_damping=zeta
        )
        cases, analytic, multibody = compare_hover_modes(p, tolerances=HOVER_THRUST)
        assert not [c for c in cases if not c.ok], (n_blades, omega_h)
    assert analytic["lag regressive"].real < 0 < analytic["flap collective"].frequency


@pytest.mark.parametrize("advance_ratio", [0.0, 0.2])
@pytest.mark.parametrize("omega_h", [0.0, 0.4, 0.8, 1.2])
def test_loads_of_the_trimmed_rotor_agree(advance_ratio, omega_h):
    # The analytic propulsive trim (exact ordering) and the Exudyn rotor with the same
    # sectional aerodynamics, controls and inflow: root flap and lag moments of blade 1 and
    # the force of element 1 over a revolution, to the measured agreement (HOVER_LOADS,
    # FLIGHT_LOADS; the issue asked 3 % of their peak-to-peak).
    from rotorbody.compare import compare_loads

    p = RotorBodyParameters(advance_ratio=advance_ratio, interblade_stiffness=omega_h)
    tolerances = HOVER_LOADS if advance_ratio == 0.0 else FLIGHT_LOADS
    cases, analytic, multibody = compare_loads(p, tolerances=tolerances)
    for case in cases:
        print(
            f"{case.label}: {case.quantity} measure {case.analytic:.6f}, max difference "
            f"{case.difference:.2e} (tolerance {case.tolerance:.2e})"
        )
    bad = [c for c in cases if not c.ok]
    assert not bad, bad
    assert multibody.azimuth.size == 192 and multibody.azimuth[0] == 0.0


def test_flap_response_to_a_collective_step_agrees_with_the_analytic_march():
    # More collective, more lift: from the propulsive trim at mu = 0.2 (exact ordering,
    # momentum inflow held), a collective step of 0.01 rad at psi = 0 and the flap of blade 1
    # over the next revolution, the shaft held at the trim attitude. The Exudyn rotor with the
    # shared sectional aerodynamics (trapezoidal steps) against the analytic model's own march
    # of the same equations (rotorbody.trim.marching.Marcher, RK4, the body held). Measured: the
    # rises agree to 2.5e-6 rad at 96 steps per rev, 6.3e-7 at 192 and 1.6e-7 at 384 (the
    # multibody integrator's second order; the RK4 march at 96 steps is within 1.4e-9 of its
    # own at 384), against a rise of 7.3e-3 rad at the end of the revolution, 9.7e-3 at its
    # peak. (The quasi-steady hover estimate (gamma / 8) d theta / nu_beta^2, Johnson sec. 5.7,
    # is 7.9e-3: the step response has not settled after one revolution.)
    from dataclasses import replace

    import numpy as np

    from rotorbody.compare import flight_inputs
    from rotorbody.multibody.flight import simulate_flight
    from rotorbody.trim.marching import Marcher
    from rotorbody.trim.propulsive import propulsive_trim
    from rotorbody.trim.state import system_of

    p = RotorBodyParameters()
    trim = propulsive_trim(p, "air", ordering="exact", inflow="uniform")
    nb = 2 * p.n_blades
    c, steps, step = trim.controls, 96, 0.01
    marcher = Marcher(system_of(trim), steps, p.thrust_target, symmetry=False)
    start = np.concatenate([trim.q[0, :nb], trim.qd[0, :nb]])

    def analytic(collective):
        u = np.array([collective, c.cos_cyclic, c.sin_cyclic, *trim.attitude])
        return marcher.march(start, u, steps=steps)[1][:, 0]  # blade 1's flap, psi 0 .. 2 pi

    lam = trim.uniform_inflow
    inputs = replace(
        flight_inputs(trim), inflow=lambda tau, radius, az: np.full((az.size, radius.size), lam)
    )

    def multibody(collective, steps_per_rev):
        response = simulate_flight(
            p,
            replace(inputs, collective=collective),
            trim.q[0, :nb],
            trim.qd[0, :nb],
            revolutions=1,
            steps_per_rev=steps_per_rev,
        )
        return response.flap_angle[:: steps_per_rev // steps, 0]

    rise = analytic(c.collective + step) - analytic(c.collective)
    errors = []
    for steps_per_rev in (96, 192):
        exudyn = multibody(c.collective + step, steps_per_rev) - multibody(
            c.collective, steps_per_rev
        )
        errors.append(float(np.abs(exudyn - rise).max()))
    assert rise[-1] > 5e-3 and rise.max() > 9e-3  # the blade flaps up, and overshoots
    assert errors[0] < 5e-6
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.1)  # second order: measured 4.01


@pytest.mark.parametrize("advance_ratio, omega_h", [(0.2, 0.6), (0.35, 1.2)])
def test_forward_flight_floquet_agrees(advance_ratio, omega_h):
    # Route (b) in flight: about the propulsive trim (free body, momentum inflow held), the
    # multibody model's RK4 Floquet analysis of Exudyn's equations with the shared sectional
    # aerodynamics, linearised along the analytic trim's revolution, against the analytic
    # trimmed-state Floquet modes: real parts within 1e-4 per rev, frequencies 0.1 %
    # (FLIGHT_FLOQUET, 6x and 3.6x the measured agreement).
    from rotorbody.compare import compare_flight_floquet

    p = RotorBodyParameters(advance_ratio=advance_ratio, interblade_stiffness=omega_h)
    cases, analytic, _ = compare_flight_floquet(p, tolerances=FLIGHT_FLOQUET)
    bad = [c for c in cases if not c.ok]
    assert not bad, bad
    assert analytic["lag regressive"].real < 0.0


class _OneSection:
    """A stand-in for the multibody linearisation: one section whose U_T is sin(tau + d) along
    the orbit, one coordinate, the side's jump in q'' of 1."""

    def __init__(self, d, power=1):
        from types import SimpleNamespace

        self.d, self.power = d, power
        self.params, self.to_tree = SimpleNamespace(rotor_speed=1.0), np.eye(1)

    def state(self, tau):
        return np.zeros(1), np.zeros(1), np.zeros(1)

    def tangential_velocity(self, tau, q=None, qd=None):
        return np.array([[np.sin(tau + self.d) ** self.power + (0.0 if q is None else q[0])]])

    def accelerations(self, tau, q, qd, sign):
        return np.array([float(sign[0, 0])])


def test_a_crossing_at_the_revolution_s_end_is_the_last():
    # U_T = sin(tau + 1e-14) crosses at pi - d and 2 pi - d, the second within 1e-14 of the
    # end. It stays the last crossing, after the one at pi, and the sides go +1, -1, +1 (it
    # was wrapped to tau = 0 and put first, the sides swapped for the whole revolution)
    import numpy as np

    from rotorbody.multibody.saltation import reverse_flow_jumps

    d = 1e-14
    jumps = reverse_flow_jumps(_OneSection(d))
    assert np.abs(jumps.times - [np.pi - d, 2 * np.pi - d]).max() < 1e-12
    assert jumps.modes[:, 0, 0].tolist() == [1.0, -1.0, 1.0]


def test_a_crossing_that_only_grazes_is_refused():
    # U_T = sin(tau + 0.1)^3 changes sign with a zero rate: no saltation matrix exists there,
    # and the search says so in one line rather than return one divided by round-off
    from rotorbody.multibody.saltation import reverse_flow_jumps

    with pytest.raises(ValueError, match=r"only grazes the reverse-flow boundary"):
        reverse_flow_jumps(_OneSection(0.1, power=3))


def test_a_crossing_at_the_revolution_s_start_itself_is_refused():
    # U_T = sin(tau): exactly 0 at the start (the forward side) and -2.4e-16 at the end: the
    # sides at the start and the end differ, one crossing is found, and the search says so
    # in one line (the root search failed with SciPy's message before)
    from rotorbody.multibody.saltation import reverse_flow_jumps

    with pytest.raises(ValueError, match=r"section 1 crosses .* an odd number of times"):
        reverse_flow_jumps(_OneSection(0.0))


def test_the_split_monodromy_against_the_exact_product_with_its_jumps():
    # Piecewise-constant A, each segment's own (the sign held), and two jumps S1, S2 at
    # tau = 1 and 4.5: the RK4 product with the steps split there against
    # e^{A+ (T - t2)} S2 e^{A- (t2 - t1)} S1 e^{A+ t1}. Fourth order: measured 5.3e-4, 4.1e-5,
    # 2.7e-6 at 16, 32 and 64 steps (ratios 12.9 and 15.2)
    import numpy as np
    from scipy.linalg import expm

    from rotorbody.multibody.floquet import monodromy
    from rotorbody.multibody.saltation import MultibodyJumps

    a0, b = np.array([[0.0, 1.0], [-0.8, -0.05]]), np.array([[0.0, 0.0], [0.1, -0.02]])
    s1, s2 = np.array([[1.0, 0.0], [0.03, 1.0]]), np.array([[1.0, 0.01], [-0.02, 1.0]])
    t1, t2, period = 1.0, 4.5, 2 * np.pi
    modes = np.array([1.0, -1.0, 1.0]).reshape(3, 1, 1)
    jumps = MultibodyJumps(np.array([t1, t2]), np.zeros((2, 2), int), modes, np.array([s1, s2]))
    exact = expm((a0 + b) * (period - t2)) @ s2 @ expm((a0 - b) * (t2 - t1)) @ s1
    exact = exact @ expm((a0 + b) * t1)
    errors = [
        np.abs(
            monodromy(
                VACUUM, "air", steps, state_matrix_at=lambda psi, m: a0 + m[0, 0] * b, jumps=jumps
            )
            - exact
        ).max()
        for steps in (32, 64)
    ]
    assert errors[1] < 3e-6
    assert errors[0] / errors[1] == pytest.approx(16.0, rel=0.1)


# With each model's saltation at the reverse-flow crossings (rotorbody/stability/saltation.py,
# rotorbody/multibody/saltation.py), measured at the two cases below: the lag and body modes
# agree within 2.5e-6 per rev in real part and 1.6e-5 per rev in frequency (held, without it:
# 1.2e-5 and 2.1e-5, the held route's RK4 steps straddling the crossings, where A jumps); the
# flap ones within 1.2e-5 and 4.9e-6 per rev (held 1.6e-5 and 5.8e-6: the RK4 steps')
SALTED_REAL, SALTED_FREQUENCY = 4e-6, 2.5e-5  # lag and body modes, per rev


@pytest.mark.parametrize("advance_ratio, omega_h", [(0.2, 0.6), (0.35, 1.2)])
def test_forward_flight_floquet_with_each_model_s_saltation_agrees(advance_ratio, omega_h):
    # Both models with their own saltation matrices at their own crossings of the same
    # trajectory: the same crossings (12 and 18: two a revolution for each blade's
    # quadrature points r < mu) at the same times (measured within 8.9e-16),
    # every exponent within FLIGHT_FLOQUET and the lag and body ones within SALTED_*; and what
    # the saltation adds to the lag collective mode, its own effect, the same in both models
    # within 3 % (measured 1.9 % and 2.0 % in real part, 0.2 % and 1.1 % in frequency, on
    # shifts of 3.9e-6 to 2.1e-4 per rev)
    import numpy as np

    from rotorbody.compare import compare_flight_floquet, flight_linearization
    from rotorbody.multibody.saltation import reverse_flow_jumps as multibody_jumps
    from rotorbody.stability.saltation import reverse_flow_jumps
    from rotorbody.trim.propulsive import propulsive_trim
    from rotorbody.trim.state import system_of

    p = RotorBodyParameters(advance_ratio=advance_ratio, interblade_stiffness=omega_h)
    trim = propulsive_trim(p, "air", ordering="exact", inflow="uniform")
    inboard = int(np.sum(system_of(trim).quadrature.radius < advance_ratio))
    analytic_times = reverse_flow_jumps(system_of(trim), trim).times
    times = multibody_jumps(flight_linearization(trim)).times
    assert times.size == analytic_times.size == 2 * p.n_blades * inboard
    assert np.abs(times - analytic_times).max() < 1e-12  # the root finders' xtol
    held, salted = (
        compare_flight_floquet(p, tolerances=FLIGHT_FLOQUET, saltation=s)[0] for s in (False, True)
    )
    assert all(case.ok for case in salted), [case for case in salted if not case.ok]
    bound = {"real": SALTED_REAL, "frequency": SALTED_FREQUENCY}
    for case in salted:
        if case.label.startswith(("lag", "body")):
            assert abs(case.difference) <= bound[case.quantity], case
    held_cases = {(case.quantity, case.label): case for case in held}
    salted_cases = {(case.quantity, case.label): case for case in salted}
    for key in (("real", "lag collective"), ("frequency", "lag collective")):
        analytic = salted_cases[key].analytic - held_cases[key].analytic
        multibody = salted_cases[key].multibody - held_cases[key].multibody
        assert abs(analytic) > 3e-6
        assert abs(multibody - analytic) < 0.03 * abs(analytic), (key, analytic, multibody)


def test_rotorbody_compare_in_forward_flight_has_the_floquet_modes_with_the_saltation(capsys):
    # `rotorbody compare --condition air` at mu = 0.2: after the loads, every analytic Floquet
    # mode about the propulsive trim in both models with their saltation (the test above), in
    # the JSON, each within the generous tolerances, the lag modes far closer
    import json

    from rotorbody.cli import main

    argv = ["compare", "--condition", "air", "--set", "advance_ratio=0.2", "--set"]
    assert main([*argv, "interblade_stiffness=0.6", "--json"]) == 0
    cases = json.loads(capsys.readouterr().out)["cases"]
    flight = [c for c in cases if c["label"].endswith("(flight Floquet)")]
    labels = {c["label"].removesuffix(" (flight Floquet)") for c in flight}
    assert {"lag collective", "lag regressive", "lag progressive", "body pitch"} <= labels
    assert len(flight) == 2 * len(labels) and all(c["ok"] for c in flight)
    lag = [c for c in flight if c["label"].startswith("lag") and c["quantity"] == "real"]
    assert max(abs(c["difference"]) for c in lag) < SALTED_REAL


def test_flight_response_serialises_itself(tmp_path):
    import numpy as np
    import xarray as xr

    from rotorbody.compare import flight_inputs
    from rotorbody.multibody.flight import simulate_flight
    from rotorbody.trim.propulsive import propulsive_trim

    p = RotorBodyParameters(advance_ratio=0.2, interblade_stiffness=0.6)
    trim = propulsive_trim(p, "air", ordering="exact")
    nb = 2 * p.n_blades
    response = simulate_flight(
        p, flight_inputs(trim), trim.q[0, :nb], trim.qd[0, :nb], revolutions=1, steps_per_rev=48
    )
    document = response.to_dict()
    np.testing.assert_array_equal(np.array(document["lag_angle"]), response.lag_angle)
    response.to_xarray().to_netcdf(tmp_path / "flight.nc", engine="scipy")
    back = xr.load_dataset(tmp_path / "flight.nc", engine="scipy")
    np.testing.assert_array_equal(back.interblade_force.values, response.interblade_force)
    np.testing.assert_array_equal(back.flap_angle.values, response.flap_angle)
    assert back.flap_angle.dims == ("azimuth", "blade") and back.blade.size == p.n_blades
    assert all(back[name].attrs["units"] for name in back.data_vars)
