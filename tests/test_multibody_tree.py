"""The Exudyn multibody model in vacuo (rotorbody/multibody/tree.py, multiblade.py, simulate.py,
floquet.py) against the analytic model: matrices, modes by every route, the translating hub, element
mass, structural pitch. Reference: the analytic model, an independent derivation of the same system
(docs/multibody.md), and the published results each test names.
"""

import math

import numpy as np
import pytest

from rotorbody.compare import Tolerances, compare_modes, multibody_mode_set
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.system import RotorBodySystem
from rotorbody.multibody.multiblade import NotTimeInvariantError, multiblade_modes, transformation
from rotorbody.multibody.scales import Scales
from rotorbody.multibody.tree import linearize

pytestmark = pytest.mark.multibody

VACUUM = RotorBodyParameters(lock_number=0.0)

# The agreement the two models reach on this file's cases, not the generous tolerances of
# `rotorbody compare` (rotorbody.compare.GENEROUS: 1e-3 relative, 1e-4 per rev). Measured
# at c15e23e as the largest difference over every case of each test (a pytest plugin wrapping
# rotorbody.compare's case builders; docs/multibody.md, Agreement), with a margin of 3-10x:
# in vacuo by MBC, frequencies to 1.2e-7 relative (the free body in air; clamped 6e-14) and
# real parts to 2.9e-8 per rev (Exudyn's numerical Jacobian of the element forces, 1e-5 steps)
IN_VACUO = Tolerances(frequency=1e-6, real=3e-7)
# route (b), the multibody model's RK4 transition matrix at 64 steps per rev: its truncation,
# 2.0e-5 relative in frequency and 8.5e-8 per rev in real part (anisotropic rotors)
FLOQUET_RK4 = Tolerances(frequency=2e-4, real=8e-7)
# Hammond's rotor at 27.5 rad/s, inside its instability band: 2.4e-5 and 2.2e-6
HAMMOND = Tolerances(frequency=2e-4, real=2e-5)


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
        assert nu_flap == pytest.approx(base.flap_frequency, rel=1e-12)  # docs/conventions.md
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
    cases = compare_modes(p, condition, tolerances=IN_VACUO)
    bad = [c for c in cases if not c.ok]
    assert not bad, bad
    # every coordinate's mode is compared (a free body's double zero exponent adds one)
    assert len(cases) >= 2 * (2 * n_blades + (0 if condition == "clamped" else 2))


def test_ground_resonance_instability_in_both_models():
    # The baseline in ground contact without interblade stiffness: lag regressive coalesces
    # with body pitch (the paper's ground resonance); both models show the same exponent.
    cases = compare_modes(VACUUM, "ground", tolerances=IN_VACUO)
    real = {c.label: c for c in cases if c.quantity == "real"}
    assert real["lag regressive"].analytic > 1e-3 and real["lag regressive"].ok


def test_multiblade_transformation_is_the_conventions_sum():
    # q_k = y_0 + y_1c cos psi_k + y_1s sin psi_k + y_d (-1)^(k-1) for Nb = 4, and its
    # derivative in psi (docs/conventions.md, Multiblade coordinates).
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

    from rotorbody.cli import main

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
    from rotorbody.report.figures import cross_models as section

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


def test_ordering_error_grows_as_amplitude_cubed():
    # The eps^2 ordering keeps terms up to second order in the small angles (the paper), so at
    # a state of amplitude a its equations differ from the exact ones by O(a^3); the
    # multibody model has no ordering. Coned and lagged blades with rates, ground contact,
    # interblade springs: F(q, q', 0) of each analytic option against Exudyn's.
    from rotorbody.multibody.tree import residual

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
    from rotorbody.analysis import in_vacuo_modes
    from rotorbody.multibody.simulate import simulate
    from rotorbody.numerics.era import era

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
    # Route (b): blade 1's lag damper missing and element 2 broken (docs/conventions.md), so the
    # multiblade equations stay periodic; the multibody model's own RK4 Floquet analysis of
    # its Jacobians over a revolution against the analytic Floquet modes.
    from rotorbody.compare import compare_floquet

    p = VACUUM.replace(
        n_blades=n_blades, interblade_stiffness=0.4, interblade_damping=0.02, lag_damping=0.03
    ).with_overrides(
        [
            "blade[1].lag_damping=0",
            "element[2].interblade_stiffness=0",
            "element[2].interblade_damping=0",
        ]
    )
    cases = compare_floquet(p, condition, tolerances=FLOQUET_RK4)
    bad = [c for c in cases if not c.ok]
    assert not bad, bad
    assert {c.quantity for c in cases} == {"real", "frequency"}
    assert len(cases) >= 2 * 2 * n_blades


def test_compare_command_picks_floquet_for_an_anisotropic_rotor(capsys):
    import json

    from rotorbody.cli import main

    status = main(["compare", "--set", "blade[1].lag_damping=0.01", "--json"])
    document = json.loads(capsys.readouterr().out)
    assert status == 0 and document["route"] == "floquet"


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
    cases = compare_modes(p, "hub", tolerances=IN_VACUO)
    assert not [c for c in cases if not c.ok]
    assert {"hub x", "hub y"} <= {c.label for c in cases}


def test_hammond_one_damper_inoperative_in_both_models():
    # Hammond (JAHS 19(4), 1974, docs/stability.md): blade 1's lag damper inoperative, 27.5
    # rad/s, inside the instability band; the multibody model's Floquet analysis finds the
    # same unstable lag regressive exponent as the analytic one.
    from rotorbody.compare import compare_floquet
    from rotorbody.model.presets import hammond1974

    p = hammond1974().with_overrides(["blade[1].lag_damper=0"]).replace(rotor_speed=27.5)
    cases = compare_floquet(p, "hub", tolerances=HAMMOND)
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
        cases = compare_modes(p, condition, tolerances=IN_VACUO)
        assert not [c for c in cases if not c.ok], n_blades


@pytest.mark.parametrize("condition", ["clamped", "ground"])
@pytest.mark.parametrize("n_blades", [3, 4, 5, 6])
@pytest.mark.parametrize("interblade", [(0.0, 0.0), (0.5, 0.02)])
def test_time_domain_route_over_the_in_vacuo_cases(condition, n_blades, interblade):
    # Route (c) for the in-vacuo cases of the issue: a cyclic lag-rate kick, 12 revolutions
    # at 100 steps per rev, ERA; the lag regressive and progressive exponents against the
    # analytic ones within 0.5 % (frequency) and 5e-4 per rev (real part).
    from rotorbody.analysis import in_vacuo_modes
    from rotorbody.multibody.simulate import simulate
    from rotorbody.numerics.era import era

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


def test_multibody_routes_write_no_files(tmp_path, monkeypatch):
    # Exudyn's default settings write solution/coordinatesSolution.txt into the working
    # directory whenever a solver starts; every route here must leave the directory empty.
    from rotorbody.multibody.simulate import simulate
    from rotorbody.multibody.tree import StateEvaluator, build_tree, residual

    monkeypatch.chdir(tmp_path)
    p = VACUUM.replace(interblade_stiffness=0.5)
    linearize(p, "ground")
    residual(p, "ground", np.zeros(2 * p.n_blades + 2), np.zeros(2 * p.n_blades + 2))
    StateEvaluator(build_tree(p, "ground"))
    simulate(p, "ground", revolutions=0.1, steps_per_rev=20)
    from rotorbody.multibody.ancf_blade import _tip_response

    _tip_response(p, 1.0, 2, 0.1, 100, Scales())
    assert list(tmp_path.iterdir()) == []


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


def test_pitched_hinges_refuse_what_they_cannot_represent():
    coupled = VACUUM.replace(flap_lag_coupling=1.0)
    from rotorbody.multibody.tree import build_tree

    with pytest.raises(ValueError, match="flap_lag_coupling"):
        build_tree(coupled.replace(lock_number=5.0), "clamped")  # in vacuo only
    with pytest.raises(ValueError, match="root dampers"):
        linearize(coupled.replace(lag_damping=0.02), "clamped", structural_pitch=0.2)
    with pytest.raises(ValueError, match="structural_pitch"):
        linearize(coupled, "clamped", structural_pitch=2.0)


def test_multibody_modes_serialise_themselves(tmp_path):
    import xarray as xr

    solution = multiblade_modes(VACUUM.replace(interblade_stiffness=0.4), "ground")
    document = solution.to_dict()
    assert document["coordinates"] == list(solution.coordinates)
    s = np.array(document["eigenvalues"]["real"]) + 1j * np.array(document["eigenvalues"]["imag"])
    np.testing.assert_array_equal(s, solution.eigenvalues)
    ds = solution.to_xarray()
    ds.to_netcdf(tmp_path / "modes.nc", engine="scipy")
    back = xr.load_dataset(tmp_path / "modes.nc", engine="scipy")
    np.testing.assert_array_equal(back.real_part.values + 1j * back.frequency.values, s)
    shapes = back.shape_real.values + 1j * back.shape_imag.values
    np.testing.assert_array_equal(shapes, solution.shapes)
    assert list(back.coordinate.values) == list(solution.coordinates)
    assert back.real_part.attrs["units"] == "per rev"
