"""The Exudyn multibody model: closed-form limits and cross-model agreement in vacuo.

References:
- Isolated hinged blade with root springs: nu_beta^2 = 1 + e S* + K_beta*, nu_xi^2 = e S* +
  K_xi* (Johnson, *Helicopter Theory*, 1980, secs. 9.2-9.3; CONVENTIONS.md springs), the
  fixed-frame frequencies of multiblade modes nu, |1 - nu|, 1 + nu (Johnson sec. 8.4).
- Interblade element pinned at h: cyclic-n lag frequency nu_n^2 = omega_xi0^2 + 4 omega_h^2
  cos^2(pi/Nb) sin^2(n pi/Nb) (the modal factor of tests/test_modes.py).
- The other model: the SymPy-derived analytic equations (exact ordering; at the zero state the
  eps^2 linearisation is the same), compared matrix by matrix and mode by mode with the
  issue's tolerances (frequency 0.1 %, real part 1e-4 per rev).
"""

import math

import numpy as np
import pytest

from analytic.params import RotorBodyParameters
from analytic.system import RotorBodySystem
from comparisons.compare import compare_modes, multibody_mode_set
from multibody.multiblade import NotTimeInvariantError, multiblade_modes, transformation
from multibody.scales import Scales
from multibody.tree import linearize

pytestmark = pytest.mark.multibody

VACUUM = RotorBodyParameters(lock_number=0.0)


@pytest.mark.parametrize("condition", ["clamped", "ground", "air"])
@pytest.mark.parametrize("n_blades", [3, 5])
def test_tree_matrices_equal_the_analytic_ones(condition, n_blades):
    p = VACUUM.replace(
        n_blades=n_blades, interblade_stiffness=0.6, interblade_damping=0.03, lag_damping=0.02
    )
    analytic = RotorBodySystem(p, condition, ordering="exact")
    for psi in (0.0, 1.1):
        mb = linearize(p, condition, psi)
        an = analytic.linearize(psi / p.rotor_speed)
        np.testing.assert_allclose(mb.mass, an.mass, atol=1e-12)
        np.testing.assert_allclose(mb.damping, an.damping, atol=2e-7)
        np.testing.assert_allclose(mb.stiffness, an.stiffness, atol=2e-7)


def test_results_do_not_depend_on_the_dimensional_scales():
    p = VACUUM.replace(interblade_stiffness=0.6)
    a = linearize(p, "ground", 0.3)
    b = linearize(p, "ground", 0.3, Scales(radius=5.5, rotor_speed=41.0, flap_inertia=700.0))
    np.testing.assert_allclose(a.stiffness, b.stiffness, atol=2e-7)
    np.testing.assert_allclose(a.damping, b.damping, atol=2e-7)


def test_isolated_blade_frequencies_and_interblade_modal_factor():
    for n_blades in (3, 4, 5, 6):
        base = VACUUM.replace(n_blades=n_blades, hinge_offset=0.03)
        modes = multibody_mode_set(base, "clamped")
        e, s = base.hinge_offset, base.effective_blade_first_moment
        nu_flap = math.sqrt(1 + e * s + base.flap_root_stiffness)
        nu_lag = math.sqrt(e * s + base.lag_root_stiffness)
        assert nu_flap == pytest.approx(base.flap_frequency, rel=1e-12)  # CONVENTIONS.md
        assert modes["flap collective"].frequency == pytest.approx(nu_flap, rel=1e-7)
        assert modes["lag collective"].frequency == pytest.approx(nu_lag, rel=1e-7)
        assert modes["flap progressive"].frequency == pytest.approx(1 + nu_flap, rel=1e-7)
        wh = 0.8
        stiff = multibody_mode_set(base.replace(interblade_stiffness=wh), "clamped")
        c2 = math.cos(math.pi / n_blades) ** 2
        nu_1 = math.sqrt(nu_lag**2 + 4 * wh**2 * c2 * math.sin(math.pi / n_blades) ** 2)
        assert stiff["lag regressive"].frequency == pytest.approx(abs(1 - nu_1), rel=1e-6)
        assert stiff["lag collective"].frequency == pytest.approx(nu_lag, rel=1e-7)


@pytest.mark.parametrize("condition", ["clamped", "ground", "air"])
@pytest.mark.parametrize("n_blades", [3, 4, 5, 6])
@pytest.mark.parametrize("interblade", [(0.0, 0.0), (0.8, 0.03)])
def test_in_vacuo_modes_agree_between_the_models(condition, n_blades, interblade):
    stiffness, damping = interblade
    p = VACUUM.replace(
        n_blades=n_blades,
        interblade_stiffness=stiffness,
        interblade_damping=damping,
        lag_damping=0.01,
    )
    cases = compare_modes(p, condition)
    bad = [c for c in cases if not c.ok]
    assert not bad, bad
    # every coordinate's mode is compared (a free body's double zero exponent adds one)
    assert len(cases) >= 2 * (2 * n_blades + (0 if condition == "clamped" else 2))


def test_ground_resonance_instability_in_both_models():
    # The baseline in ground contact without interblade stiffness: lag regressive coalesces
    # with body pitch (the paper's ground resonance); both models show the same exponent.
    cases = compare_modes(VACUUM, "ground")
    real = {c.label: c for c in cases if c.quantity == "real"}
    assert real["lag regressive"].analytic > 1e-3 and real["lag regressive"].ok


def test_multiblade_transformation_is_the_conventions_sum():
    # q_k = y_0 + y_1c cos psi_k + y_1s sin psi_k + y_d (-1)^(k-1) for Nb = 4, and its
    # derivative in psi (CONVENTIONS.md).
    t = transformation(0.4, 4, n_body=0)
    dt = transformation(0.4, 4, n_body=0, order=1)
    step = 1e-6
    numeric = (transformation(0.4 + step, 4, 0) - transformation(0.4 - step, 4, 0)) / (2 * step)
    np.testing.assert_allclose(dt, numeric, atol=1e-8)
    psi_3 = 0.4 + math.pi
    assert t[4, :4].tolist() == pytest.approx([1.0, math.cos(psi_3), math.sin(psi_3), 1.0])


def test_anisotropic_rotor_and_bad_input_are_refused():
    with pytest.raises(NotTimeInvariantError, match="Floquet"):
        multiblade_modes(VACUUM.with_overrides(["blade[1].lag_frequency=0.5"]), "ground")
    with pytest.raises(ValueError, match="flap_lag_coupling"):
        linearize(VACUUM.replace(flap_lag_coupling=0.5))
    with pytest.raises(ValueError, match="pitch_lag_coupling"):
        linearize(VACUUM.replace(pitch_lag_coupling=0.2))
    with pytest.raises(ValueError, match="lock_number"):
        linearize(RotorBodyParameters())
    with pytest.raises(ValueError, match="condition"):
        linearize(VACUUM, "flying")
    with pytest.raises(ValueError, match="radius"):
        Scales(radius=-1.0)


def test_compare_command_json(capsys):
    import json

    from comparisons.cli import main

    status = main(
        ["compare", "--condition", "ground", "--set", "interblade_stiffness=0.5", "--json"]
    )
    document = json.loads(capsys.readouterr().out)
    assert status == 0
    assert document["condition"] == "ground"
    keys = {"quantity", "label", "analytic", "multibody", "difference", "tolerance", "ok"}
    assert all(set(case) == keys for case in document["cases"])
    assert {c["quantity"] for c in document["cases"]} == {"frequency", "real"}
    assert "lag regressive" in {c["label"] for c in document["cases"]}


def test_ground_resonance_sweep_same_band_in_both_models():
    # The baseline's ground-resonance band over omega_h = 0..2 (the paper, "Ground Resonance"),
    # in vacuo and with thrust (hover trim, C_T = 0.008): both models' lag regressive damping
    # curves and the band's upper edge.
    from comparisons.report.figures import cross_models as section

    stiffness = np.union1d(np.linspace(0.0, 2.0, 41), np.linspace(0.0, 0.25, 26))
    thrust = RotorBodyParameters()  # Table 1 with aerodynamics: gamma 7, C_T / sigma = 0.1
    # the band edges this suite publishes (docs/multibody.md, README): 0.189103 in vacuo and
    # 0.250724 with thrust and the momentum inflow held; a change is a change of physics
    published = {"in vacuo": 0.189103, "with thrust": 0.250724}
    for case, base in (("in vacuo", thrust.replace(lock_number=0.0)), ("with thrust", thrust)):
        data = section.ground_resonance_sweep(stiffness, base)
        print(
            f"ground-resonance threshold {case}: analytic {data.analytic_threshold:.6f}, "
            f"multibody {data.multibody_threshold:.6f}"
        )
        assert abs(data.analytic_threshold - data.multibody_threshold) < 1e-5
        assert abs(data.analytic_threshold - published[case]) < 2e-6  # bisection tol 1e-6
        np.testing.assert_allclose(data.multibody, data.analytic, atol=1e-6)
        for model, edge in (
            (data.analytic, data.analytic_threshold),
            (data.multibody, data.multibody_threshold),
        ):
            unstable = model > section.NEUTRAL
            np.testing.assert_array_equal(unstable, data.stiffness < edge)
        assert data.analytic[0] > 0.01  # unstable without interblade stiffness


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


def test_ordering_error_grows_as_amplitude_cubed():
    # The eps^2 ordering keeps terms up to second order in the small angles (the paper), so at
    # a state of amplitude a its equations differ from the exact ones by O(a^3); the
    # multibody model has no ordering. Coned and lagged blades with rates, ground contact,
    # interblade springs: F(q, q', 0) of each analytic option against Exudyn's.
    from multibody.tree import residual

    p = VACUUM.replace(interblade_stiffness=1.0, hinge_offset=0.04)
    nb = p.n_blades
    amplitudes = np.array([0.01, 0.02, 0.04, 0.08])
    errors = {"eps2": [], "exact": []}
    for a in amplitudes:
        q = np.zeros(2 * nb + 2)
        q[0 : 2 * nb : 2] = a  # coning
        q[1 : 2 * nb : 2] = -0.5 * a * np.array([1.0, 0.8, 1.2])  # lag, unequal
        q[2 * nb :] = [0.3 * a, -0.2 * a]
        qd = 0.5 * a * np.roll(q / max(a, 1e-12), 1)
        multibody = residual(p, "ground", q, qd)
        for ordering in errors:
            system = RotorBodySystem(p, "ground", ordering=ordering)
            analytic = system.residual(0.0, q, qd, np.zeros_like(q))
            errors[ordering].append(np.abs(analytic - multibody).max())
    slope = np.polyfit(np.log(amplitudes), np.log(errors["eps2"]), 1)[0]
    print(f"eps^2 vs multibody: {errors['eps2']} (slope {slope:.3f}); exact: {errors['exact']}")
    assert slope == pytest.approx(3.0, abs=0.1)
    assert max(errors["exact"]) < 1e-12


def test_time_domain_identification_agrees_and_converges():
    # Route (c): a small cyclic lag-rate kick, 12 revolutions of Exudyn's implicit
    # trapezoidal rule, the response in multiblade coordinates, ERA. Against the analytic
    # lag regressive exponent: the 0.5 % and 5e-4 per rev, and second-order
    # convergence in the step (halving it divides the frequency error by about 4).
    from analytic.stability import in_vacuo_modes
    from multibody.simulate import era, simulate

    p = VACUUM.replace(
        interblade_stiffness=0.5, lag_damping=0.02, pitch_damping=0.03, roll_damping=0.03
    )
    target = in_vacuo_modes(p, "ground")["lag regressive"]
    nb = p.n_blades
    rates = np.zeros(2 * nb + 2)
    rates[1 : 2 * nb : 2] = 0.002 * np.cos(2 * np.pi * np.arange(nb) / nb)
    errors = []
    for steps in (100, 200):
        response = simulate(p, "ground", revolutions=12, steps_per_rev=steps, rates=rates)
        outputs = [i for i, n in enumerate(response.names) if n.startswith(("xi_1", "alpha"))]
        stride = steps // 25  # 25 samples per rev
        dt = (response.time[1] - response.time[0]) * stride
        values = era(response.fixed[::stride, outputs], dt, order=12)
        found = values[np.argmin(np.abs(values - target.eigenvalue))]
        errors.append(
            (abs(found.imag - target.frequency) / target.frequency, abs(found.real - target.real))
        )
    print(f"time-domain lag regressive errors (frequency rel., real) 100/200 steps: {errors}")
    assert errors[0][0] < 5e-3 and errors[0][1] < 5e-4
    assert errors[1][0] < errors[0][0] / 3.0


@pytest.mark.parametrize("n_blades, condition", [(3, "ground"), (4, "ground"), (3, "clamped")])
def test_floquet_route_agrees_for_anisotropic_rotors(n_blades, condition):
    # Route (b): blade 1's lag damper missing and element 2 broken (CONVENTIONS.md), so the
    # multiblade equations stay periodic; the multibody model's own RK4 Floquet analysis of
    # its Jacobians over a revolution against the analytic Floquet modes.
    from comparisons.compare import compare_floquet

    p = VACUUM.replace(
        n_blades=n_blades, interblade_stiffness=0.4, interblade_damping=0.02, lag_damping=0.03
    ).with_overrides(
        [
            "blade[1].lag_damping=0",
            "element[2].interblade_stiffness=0",
            "element[2].interblade_damping=0",
        ]
    )
    cases = compare_floquet(p, condition)
    bad = [c for c in cases if not c.ok]
    assert not bad, bad
    assert {c.quantity for c in cases} == {"real", "frequency"}
    assert len(cases) >= 2 * 2 * n_blades


def test_compare_command_picks_floquet_for_an_anisotropic_rotor(capsys):
    import json

    from comparisons.cli import main

    status = main(["compare", "--set", "blade[1].lag_damping=0.01", "--json"])
    document = json.loads(capsys.readouterr().out)
    assert status == 0 and document["route"] == "floquet"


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


@pytest.mark.parametrize("n_blades", [3, 4])
def test_translating_hub_modes_agree(n_blades):
    # Coleman's translating hub (condition 'hub'): two prismatic links with unequal effective
    # masses, springs and dampers, against the analytic 'hub' condition.
    p = VACUUM.replace(
        n_blades=n_blades,
        hub_mass_x=10.0,
        hub_mass_y=6.0,
        hub_frequency_x=0.6,
        hub_frequency_y=0.8,
        hub_damping_x=0.02,
        interblade_stiffness=0.3,
        lag_damping=0.02,
    )
    cases = compare_modes(p, "hub")
    assert not [c for c in cases if not c.ok]
    assert {"hub x", "hub y"} <= {c.label for c in cases}


def test_hammond_one_damper_inoperative_in_both_models():
    # Hammond (JAHS 19(4), 1974, docs/stability.md): blade 1's lag damper inoperative, 27.5
    # rad/s, inside the instability band; the multibody model's Floquet analysis finds the
    # same unstable lag regressive exponent as the analytic one.
    from analytic.presets import hammond1974
    from comparisons.compare import compare_floquet

    p = hammond1974().with_overrides(["blade[1].lag_damper=0"]).replace(rotor_speed=27.5)
    cases = compare_floquet(p, "hub")
    assert not [c for c in cases if not c.ok]
    lag = next(c for c in cases if c.quantity == "real" and c.label == "lag regressive")
    assert lag.analytic > 0.1 and lag.multibody > 0.1


@pytest.mark.parametrize("condition", ["clamped", "ground", "hub"])
def test_element_mass_agrees(condition):
    # Massive interblade elements (mu_IB = 0.05, uniform rods between the pins): the tree's
    # matrices and every mode against the analytic element-mass component, Nb = 3..6.
    for n_blades in (3, 4, 5, 6):
        p = VACUUM.replace(
            n_blades=n_blades,
            interblade_stiffness=0.6,
            interblade_mass=0.05,
            interblade_damping=0.02,
            lag_damping=0.01,
            hub_mass_x=10.0,
            hub_mass_y=8.0,
            hub_frequency_x=0.5,
            hub_frequency_y=0.6,
        )
        lin = linearize(p, condition, 0.4)
        ref = RotorBodySystem(p, condition, ordering="exact").linearize(0.4 / p.rotor_speed)
        np.testing.assert_allclose(lin.mass, ref.mass, atol=1e-12)
        # Exudyn differentiates the rods' Python forces by forward differences (relative step
        # 1e-5): ~1e-6 in D on the hub's translations (per R, so scaled by R^2)
        np.testing.assert_allclose(lin.damping, ref.damping, atol=3e-6)
        np.testing.assert_allclose(lin.stiffness, ref.stiffness, atol=1e-6)
        cases = compare_modes(p, condition)
        assert not [c for c in cases if not c.ok], n_blades


@pytest.mark.parametrize("condition", ["clamped", "ground"])
@pytest.mark.parametrize("n_blades", [3, 4, 5, 6])
@pytest.mark.parametrize("interblade", [(0.0, 0.0), (0.5, 0.02)])
def test_time_domain_route_over_the_in_vacuo_cases(condition, n_blades, interblade):
    # Route (c) for the in-vacuo cases of the issue: a cyclic lag-rate kick, 12 revolutions
    # at 100 steps per rev, ERA; the lag regressive and progressive exponents against the
    # analytic ones within 0.5 % (frequency) and 5e-4 per rev (real part).
    from analytic.stability import in_vacuo_modes
    from multibody.simulate import era, simulate

    stiffness, damping = interblade
    p = VACUUM.replace(
        n_blades=n_blades,
        interblade_stiffness=stiffness,
        interblade_damping=damping,
        lag_damping=0.02,
        pitch_damping=0.03,
        roll_damping=0.03,
    )
    modes = in_vacuo_modes(p, condition)
    rates = np.zeros(2 * n_blades + (0 if condition == "clamped" else 2))
    rates[1 : 2 * n_blades : 2] = 0.002 * np.cos(2 * np.pi * np.arange(n_blades) / n_blades)
    response = simulate(p, condition, revolutions=12, steps_per_rev=100, rates=rates)
    outputs = [i for i, n in enumerate(response.names) if n.startswith(("xi_1", "alpha"))]
    dt = (response.time[1] - response.time[0]) * 4
    values = era(response.fixed[::4, outputs], dt, order=12)
    for label in ("lag regressive", "lag progressive"):
        target = modes[label]
        found = values[np.argmin(np.abs(values - target.eigenvalue))]
        assert abs(found.imag - target.frequency) < 5e-3 * target.frequency, label
        assert abs(found.real - target.real) < 5e-4, label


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


def test_multibody_routes_write_no_files(tmp_path, monkeypatch):
    # Exudyn's default settings write solution/coordinatesSolution.txt into the working
    # directory whenever a solver starts; every route here must leave the directory empty.
    from multibody.simulate import simulate
    from multibody.tree import StateEvaluator, build_tree, residual

    monkeypatch.chdir(tmp_path)
    p = VACUUM.replace(interblade_stiffness=0.5)
    linearize(p, "ground")
    residual(p, "ground", np.zeros(2 * p.n_blades + 2), np.zeros(2 * p.n_blades + 2))
    StateEvaluator(build_tree(p, "ground"))
    simulate(p, "ground", revolutions=0.1, steps_per_rev=20)
    from multibody.ancf_blade import _tip_response

    _tip_response(p, 1.0, 2, 0.1, 100, Scales())
    assert list(tmp_path.iterdir()) == []


def _ritz_frequencies(modes, ei_f, ei_l, springs=None):
    """The analytic elastic blade's rotating frequencies (its Ritz model, which the generated
    equations equal: tests/test_elastic_blade.py), flap and lag, per rev."""
    from scipy.linalg import eigh

    from analytic.blades.ritz import UNIFORM, ritz_matrices

    ritz = ritz_matrices(modes, 0.0, UNIFORM, hinge=springs is not None)
    root = np.zeros_like(ritz.mass)
    out = []
    for k, ei, bending, rotating in (
        (0, ei_f, ritz.flap_bending, ritz.tension),
        (1, ei_l, ritz.lag_bending, ritz.tension - ritz.mass),
    ):
        extra = root.copy()
        if springs is not None:
            extra[0, 0] = springs[k]
        out.append(np.sqrt(eigh(extra + ei * bending + rotating, ritz.mass, eigvals_only=True)))
    return out


def test_segmented_exudyn_blade_converges_to_the_analytic_elastic_blade():
    # The same blade data in Exudyn as a chain of rigid segments with bending springs
    # (multibody.flexible_blade): its rotating frequencies converge to the analytic assumed-
    # mode blade's as 1/N^2 (N segments), clamped (soft-inplane hingeless) and hinged.
    from analytic.blades.elastic_hinged import hinged_calibration
    from analytic.blades.ritz import UNIFORM, calibration
    from multibody.flexible_blade import SegmentedBlade, isolated_frequencies

    hingeless = RotorBodyParameters(lock_number=0.0, flap_frequency=1.15, lag_frequency=0.7)
    ei_f, ei_l, _, _ = calibration(6, 0.0, 1.15, 0.7, UNIFORM)
    flap, lag = _ritz_frequencies(6, ei_f, ei_l)
    errors = []
    for n in (20, 40, 80):
        f, g = isolated_frequencies(hingeless, SegmentedBlade(ei_f, ei_l), n)
        errors.append(max(np.abs(f[:2] / flap[:2] - 1).max(), np.abs(g[:2] / lag[:2] - 1).max()))
    print(f"hingeless: max relative error of the first two flap and lag modes {errors}")
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.1)
    assert errors[1] / errors[2] == pytest.approx(4.0, rel=0.1)
    assert errors[2] < 5e-4

    hinged = RotorBodyParameters(lock_number=0.0)  # the paper's baseline on the hinge
    ei_f, ei_l, k_b, k_x = hinged_calibration(5, 0.0, 1.05, 0.35, (3.0, 5.0))
    flap, lag = _ritz_frequencies(5, ei_f, ei_l, (k_b, k_x))
    f, g = isolated_frequencies(hinged, SegmentedBlade(ei_f, ei_l, k_b, k_x), 80)
    print(f"hinged: Exudyn {f[:2]}, {g[:2]}; analytic {flap[:2]}, {lag[:2]}")
    np.testing.assert_allclose(f[:2], flap[:2], rtol=1e-5)
    np.testing.assert_allclose(g[:2], lag[:2], rtol=1e-5)


def test_segmented_exudyn_blade_gives_the_southwell_coefficients():
    # Southwell coefficients of the uniform cantilever from the Exudyn chain alone
    # (reference 1.193 flap, 0.193 lag: Bramwell 2001; Wright et al. 1982), nu^2 Omega^2 at
    # two small rotor speeds: centrifugal stiffening out of the multibody dynamics.
    from analytic.blades.ritz import UNIFORM, calibration
    from multibody.flexible_blade import SegmentedBlade, isolated_frequencies

    p = RotorBodyParameters(lock_number=0.0, flap_frequency=1.15, lag_frequency=0.7)
    blade = SegmentedBlade(*calibration(5, 0.0, 1.15, 0.7, UNIFORM)[:2])
    squares = []
    for speed in (0.01, 0.02):
        f, g = isolated_frequencies(p.replace(rotor_speed=speed), blade, 80)
        squares.append(np.array([f[0], g[0]]) ** 2 * speed**2)
    southwell = (squares[1] - squares[0]) / (0.02**2 - 0.01**2)
    print(f"Exudyn chain Southwell coefficients: {southwell}")
    assert southwell[0] == pytest.approx(1.193, rel=5e-3)
    assert southwell[1] == pytest.approx(0.193, rel=5e-3)
    with pytest.raises(ValueError, match="segments"):
        isolated_frequencies(p, blade, 1)


def _ritz_element_mode(modes, data, stiffness=0.8, attachment=0.1, n_blades=3):
    """The cyclic-1 lag frequency (per rev, rotating frame) of the clamped rotor of hinged
    elastic blades joined by interblade springs, from the blade's Ritz matrices alone: the
    rigid blade's element term 4 omega_h^2 cos^2(pi/Nb) sin^2(pi/Nb) for the pin's in-plane
    displacement h xi (the modal factor, tests/test_modes.py) with h xi replaced by the
    elastic pin displacement g.q = h xi + sum_i phi_i(h) v_i, so (omega_h / h)^2 4 c^2 s^2
    g g^T. In vacuo about the zero state the lag equations do not couple with flap."""
    from scipy.linalg import eigh

    from analytic.blades.ritz import UNIFORM, modal_basis, ritz_matrices

    ei_l, k_x = data.lag_stiffness, data.root_lag_spring
    ritz = ritz_matrices(modes, 0.0, UNIFORM, hinge=True)
    stiff = ei_l * ritz.lag_bending + ritz.tension - ritz.mass
    stiff[0, 0] += k_x
    shapes = np.array(modal_basis(modes), dtype=float)
    g = np.concatenate([[attachment], shapes @ attachment ** np.arange(2, modes + 2)])
    factor = 4 * math.cos(math.pi / n_blades) ** 2 * math.sin(math.pi / n_blades) ** 2
    element = (stiffness / attachment) ** 2 * factor * np.outer(g, g)
    return math.sqrt(eigh(stiff + element, ritz.mass, eigvals_only=True)[0])


def _hinged_data(modes):
    from analytic.blades.elastic_hinged import hinged_calibration
    from multibody.flexible_blade import SegmentedBlade

    return SegmentedBlade(*hinged_calibration(modes, 0.0, 1.05, 0.35, (3.0, 5.0)))


def _lag_cyclic(values, near):
    return values[np.argmin(np.abs(values.imag - near))]


def test_ritz_element_model_is_the_derived_hinged_elastic_blade():
    # the reference model of _ritz_element_mode equals the SymPy-derived hinged elastic blade
    # (1 and 2 bending modes, each on its own calibration) in the element-coupled lag mode
    from analytic.blades.elastic_hinged import hinged_variant

    p = VACUUM.replace(interblade_stiffness=0.8)
    for modes in (1, 2):
        model = hinged_variant(modes)((3.0, 5.0))
        lin = RotorBodySystem(p, "clamped", blade_model=model).linearize()
        n = lin.mass.shape[0]
        state = np.block(
            [
                [np.zeros((n, n)), np.eye(n)],
                [-np.linalg.solve(lin.mass, lin.stiffness), np.zeros((n, n))],
            ]
        )
        reference = _ritz_element_mode(modes, _hinged_data(modes))
        derived = _lag_cyclic(np.linalg.eigvals(state), reference).imag
        assert derived == pytest.approx(reference, rel=1e-9)


def test_element_coupled_lag_mode_converges_to_the_exudyn_chain():
    # The interblade elements' point loads at h bend the blade locally (a jump in shear), which
    # smooth assumed modes resolve slowly: on fixed blade data the analytic element-coupled lag
    # mode falls monotonically with the modes, 1..6 (Ritz bound from above, nested polynomial
    # spaces), towards the Exudyn chain's, which converges as 1/N^2 (N = 20, 40, 80). Measured:
    # 2.6e-3, 4.4e-4, 4.4e-4, 2.1e-4, 9.6e-5, 3.7e-5 per rev above the chain at N = 80: the
    # ~4e-4 per rev difference of the 2-mode analytic blade is the assumed-mode truncation.
    from multibody.flexible_blade import coupled_eigenvalues

    data = _hinged_data(6)
    ritz = np.array([_ritz_element_mode(n, data) for n in range(1, 7)])
    p = VACUUM.replace(interblade_stiffness=0.8)
    chain = np.array(
        [
            _lag_cyclic(coupled_eigenvalues(p, data, n, "clamped"), ritz[-1]).imag
            for n in (20, 40, 80)
        ]
    )
    print(f"Ritz 1..6 modes minus the chain at N = 80: {ritz - chain[-1]}; chain {chain}")
    assert (chain[1] - chain[0]) / (chain[2] - chain[1]) == pytest.approx(4.0, rel=0.1)
    limit = chain[2] + (chain[2] - chain[1]) / 3.0  # Richardson, 1/N^2
    assert np.all(np.diff(ritz) <= 1e-12) and np.all(ritz > limit)
    assert ritz[1] - limit > 3e-4 and ritz[-1] - limit < 5e-5


@pytest.mark.parametrize(
    "condition, n_blades, interblade",
    [("ground", 3, 0.0), ("ground", 3, 0.8), ("air", 4, 0.8), ("ground", 5, 0.8)],
)
def test_segmented_exudyn_rotor_body_modes_agree(condition, n_blades, interblade):
    # Rotor-body modes with every blade elastic, in vacuo: the Exudyn chains (40 segments,
    # moving body, put in multiblade coordinates with every chain coordinate its own family)
    # against the analytic hinged elastic blade with 2 bending modes each way, every labelled
    # mode below 2.5 per rev. Without elements (ground, Nb = 3) the baseline's ground
    # resonance: lag regressive unstable in both, the same exponent. The modes the elements do
    # not load agree to the analytic blade's assumed-mode truncation: measured 9e-6 per rev
    # (1e-6 with 3 modes), the body-coupled flap regressive in flight, which hub moments load
    # at the root, 2.7e-5 (1.0e-5 with 3 modes; 20, 40, 80 segments change it by < 4e-6).
    # The element-coupled lag cyclic modes differ by the point-load truncation of the test
    # above: measured 4.6e-4, 7.4e-4 at Nb = 4, 2.1e-3 in its differential mode.
    from analytic.blades.elastic_hinged import hinged_variant
    from analytic.modes import mbc_modes
    from multibody.flexible_blade import multiblade_exponents

    p = VACUUM.replace(
        n_blades=n_blades, interblade_stiffness=interblade, interblade_damping=0.02 * interblade
    )
    analytic = mbc_modes(RotorBodySystem(p, condition, blade_model=hinged_variant(2)((3.0, 5.0))))
    chain = multiblade_exponents(p, _hinged_data(2), 40, condition)
    compared = 0
    for mode in analytic.modes:
        if mode.frequency > 2.5:
            continue
        error = np.min(np.abs(chain - mode.eigenvalue))
        coupled = interblade > 0 and mode.label.startswith("lag") and "collective" not in mode.label
        print(f"{mode.label:18s} {mode.eigenvalue:.5f} error {error:.1e}")
        assert error < (3e-3 if coupled else 4e-5), mode.label
        compared += 1
    assert compared >= 2 * (2 + n_blades // 2)  # flap and lag families and the body
    if interblade == 0.0:
        # coalesced with body pitch (equal frequencies, opposite real parts): the largest
        assert analytic.max_real == analytic["lag regressive"].real > 0.03
        assert chain.real.max() == pytest.approx(analytic.max_real, abs=2e-5)


def test_segmented_multiblade_route_refuses_periodic_rotors():
    from multibody.flexible_blade import multiblade_exponents

    with pytest.raises(NotTimeInvariantError, match="n_blades=2"):
        multiblade_exponents(VACUUM.replace(n_blades=2), _hinged_data(1), 10, "ground")
    with pytest.raises(ValueError, match="lock_number"):
        multiblade_exponents(RotorBodyParameters(), _hinged_data(1), 10, "ground")
    from multibody.flexible_blade import hover_exponents

    with pytest.raises(ValueError, match="advance_ratio"):
        hover_exponents(RotorBodyParameters(advance_ratio=0.1), _hinged_data(1), 0.1, 0.05)
    with pytest.raises(ValueError, match="lock_number"):
        hover_exponents(VACUUM, _hinged_data(1), 0.1, 0.05)


def _ancf_errors(elements, steps_per_rev=400, hinge_offset=0.0):
    from analytic.blades.ritz import UNIFORM, calibration
    from multibody.ancf_blade import rotating_frequencies

    p = RotorBodyParameters(
        lock_number=0.0, flap_frequency=1.15, lag_frequency=0.7, hinge_offset=hinge_offset
    )
    ei_f, ei_l, _, _ = calibration(6, hinge_offset, 1.15, 0.7, UNIFORM)
    found = rotating_frequencies(p, ei_f, ei_l, elements, steps_per_rev=steps_per_rev)
    assert abs(found.flap_exponent.real) < 1e-4 and abs(found.lag_exponent.real) < 1e-4
    return found.flap / 1.15 - 1.0, found.lag / 0.7 - 1.0


def test_ancf_cable_blade_converges_to_the_analytic_elastic_blade():
    # The hingeless blade in Exudyn's own ANCF cable elements on a rotating clamp
    # (multibody.ancf_blade: centrifugal stiffening from the cable's nonlinear strain), its
    # first rotating flap and lag frequencies identified from a kicked free response, against
    # the analytic blade whose 6-mode calibration puts them at 1.15 and 0.7 per rev. Cubic
    # elements: the error falls ~h^4 (measured 2.0e-3 / 3.2e-3 with 4 elements, 1.8e-4 /
    # 1.7e-4 with 8; 1.2e-5 with 16 in the slow case).
    coarse = np.abs(_ancf_errors(4))
    fine = np.abs(_ancf_errors(8))
    print(f"ANCF blade relative errors (flap, lag): 4 elements {coarse}, 8 elements {fine}")
    assert np.all(fine < 3e-4)
    assert np.all(coarse / fine > 8.0)


@pytest.mark.slow
def test_ancf_cable_blade_with_sixteen_elements():
    # as above, 16 elements and 800 steps per rev (about 65 s), and with a hinge offset
    errors = np.abs(_ancf_errors(16, 800))
    print(f"ANCF blade, 16 elements: relative errors {errors}")
    assert np.all(errors < 3e-5)
    assert np.all(np.abs(_ancf_errors(8, hinge_offset=0.05)) < 5e-4)


def test_ancf_blade_refuses_bad_input():
    from multibody.ancf_blade import rotating_frequencies

    for kwargs, name in (
        (dict(flap_stiffness=-1.0, lag_stiffness=1.0), "flap_stiffness"),
        (dict(flap_stiffness=1.0, lag_stiffness=math.nan), "lag_stiffness"),
        (dict(flap_stiffness=1.0, lag_stiffness=1.0, elements=0), "elements"),
        (dict(flap_stiffness=1.0, lag_stiffness=1.0, steps_per_rev=20), "steps_per_rev"),
        (dict(flap_stiffness=1.0, lag_stiffness=1.0, revolutions=1.0), "revolutions"),
    ):
        with pytest.raises(ValueError, match=name):
            rotating_frequencies(VACUUM, **kwargs)


@pytest.mark.parametrize("interblade", [0.0, 0.6])
def test_segmented_exudyn_rotor_hover_modes_with_thrust_agree(interblade):
    # Ground resonance with aerodynamics and elastic blades: the Exudyn chains (20 segments)
    # carry the shared sectional aerodynamics (multibody.flight's user function on the bent
    # chain: section axes and Jacobians per segment) at the analytic hover trim's collective
    # and uniform inflow (held); each model about its own hover equilibrium (the chain's by
    # Newton on Exudyn's residual), in multiblade coordinates, against the analytic
    # elastic-hinged-2 blade (exact ordering: the eps2 ordering alone moves the flap modes by
    # 8e-3 per rev at this coning). Measured: every mode below 2.5 per rev within 4e-5 per rev
    # without elements (the lag regressive ground resonance +0.04378 / +0.04379), the
    # element-coupled lag modes with omega_h = 0.6 within 2.2e-4 (the assumed modes' point-load
    # truncation, test_element_coupled_lag_mode_converges_to_the_exudyn_chain).
    from analytic.aeroelastic import AeroelasticSystem
    from analytic.aeroelastic_modes import hover_modes
    from analytic.blades.elastic_hinged import hinged_variant
    from multibody.flexible_blade import hover_exponents

    p = RotorBodyParameters(interblade_stiffness=interblade, interblade_damping=0.02 * interblade)
    model = hinged_variant(2)((3.0, 5.0))
    system = AeroelasticSystem(p, "ground", blade_model=model, ordering="exact", inflow="uniform")
    trim = system.hover_trim()
    analytic = hover_modes(system, trim)
    chain = hover_exponents(p, _hinged_data(2), trim.controls.collective, trim.uniform_inflow)
    compared = 0
    for mode in analytic.modes:
        if mode.frequency > 2.5:
            continue
        error = np.min(np.abs(chain.exponents - mode.eigenvalue))
        coupled = interblade > 0 and mode.label in ("lag regressive", "lag progressive")
        print(f"{mode.label:18s} {mode.eigenvalue:.5f} error {error:.1e}")
        assert error < (5e-4 if coupled else 1e-4), mode.label
        compared += 1
    assert compared == 8
    # the steady state: the chain's root joints against the hinge angles (the chain's first
    # joint also carries the root's half segment of bending: differs at O(1 / N))
    assert chain.root_flap == pytest.approx(trim.q[0], abs=3e-4)
    assert chain.root_lag == pytest.approx(trim.q[3], abs=3e-4)
    lag_regressive = analytic["lag regressive"]
    nearest = chain.exponents[np.argmin(np.abs(chain.exponents - lag_regressive.eigenvalue))]
    assert nearest.real == pytest.approx(lag_regressive.real, abs=3e-5)
    assert (lag_regressive.real > 0.04) == (interblade == 0.0)  # unstable without elements


@pytest.mark.parametrize("condition", ["clamped", "ground"])
def test_pitched_hinges_are_the_ormiston_hodges_springs(condition):
    # Structural flap-lag coupling R_e = 1 two ways: the analytic blade's root springs turned
    # by the pitch in closed form (Ormiston & Hodges, NASA TN D-6753, 1972: K = Q^T K_0 Q),
    # and Exudyn's hinges themselves turned by the pitch about the span (geometry, no formula).
    # Their linearised rotor-body matrices agree to the tree's differentiation error, with a
    # flap-lag stiffness K_bx = 0.047 at 0.3 rad (root dampers zero: the pitched hinges would
    # turn them, the analytic ones stay put).
    p = VACUUM.replace(
        flap_frequency=1.15,
        lag_frequency=0.7,
        flap_lag_coupling=1.0,
        interblade_stiffness=0.6,
        interblade_damping=0.03,
    )
    theta = 0.3
    analytic = RotorBodySystem(p, condition, ordering="exact", collective_pitch=theta)
    for psi in (0.0, 1.1):
        mb = linearize(p, condition, psi, structural_pitch=theta)
        an = analytic.linearize(psi / p.rotor_speed)
        assert abs(an.stiffness[0, 1]) > 0.04  # the coupling is there to be found
        np.testing.assert_allclose(mb.mass, an.mass, atol=1e-12)
        np.testing.assert_allclose(mb.damping, an.damping, atol=2e-7)
        np.testing.assert_allclose(mb.stiffness, an.stiffness, atol=2e-7)


def test_pitched_segmented_blades_agree_with_the_elastic_blade():
    # The elastic hinged blade with R_e = 1 (its bending axes and hinge springs turned by the
    # pitch) against Exudyn's chains whose every joint turns with the pitch: ground, Nb = 3,
    # every mode below 2.5 per rev within the 2-mode truncation of the uncoupled case
    # (measured <= 1.4e-5), while the pitch moves them by far more (lag collective 0.35 ->
    # 0.34745, the ground resonance's growth 0.04088 -> 0.04211 per rev)
    from analytic.blades.elastic_hinged import hinged_variant
    from analytic.modes import mbc_modes
    from multibody.flexible_blade import multiblade_exponents

    p = VACUUM.replace(flap_lag_coupling=1.0)
    model = hinged_variant(2)((3.0, 5.0))
    theta = 0.3
    analytic = mbc_modes(RotorBodySystem(p, "ground", blade_model=model, collective_pitch=theta))
    flat = mbc_modes(RotorBodySystem(p, "ground", blade_model=model))
    chain = multiblade_exponents(p, _hinged_data(2), 40, "ground", structural_pitch=theta)
    compared = 0
    for mode in analytic.modes:
        if mode.frequency > 2.5:
            continue
        error = np.min(np.abs(chain - mode.eigenvalue))
        print(f"{mode.label:18s} {mode.eigenvalue:.5f} error {error:.1e}")
        assert error < 4e-5, mode.label
        compared += 1
    assert compared == 8
    shift = abs(analytic["lag collective"].eigenvalue - flat["lag collective"].eigenvalue)
    assert shift > 1e-3


def test_pitched_hinges_refuse_what_they_cannot_represent():
    coupled = VACUUM.replace(flap_lag_coupling=1.0)
    from multibody.tree import build_tree

    with pytest.raises(ValueError, match="flap_lag_coupling"):
        build_tree(coupled.replace(lock_number=5.0), "clamped")  # in vacuo only
    with pytest.raises(ValueError, match="root dampers"):
        linearize(coupled.replace(lag_damping=0.02), "clamped", structural_pitch=0.2)
    with pytest.raises(ValueError, match="structural_pitch"):
        linearize(coupled, "clamped", structural_pitch=2.0)
