"""The elastic blades in Exudyn (rotorbody/multibody/segmented_blade.py, flexible_blade.py,
ancf_blade.py) against the analytic elastic blades and rotating-beam theory (Southwell coefficients,
the Ritz models): convergence with segments and elements, rotor-body modes, hover with thrust.
"""

import math

import numpy as np
import pytest

from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.system import RotorBodySystem
from rotorbody.multibody.multiblade import NotTimeInvariantError

pytestmark = pytest.mark.multibody

VACUUM = RotorBodyParameters(lock_number=0.0)


def _ritz_frequencies(modes, ei_f, ei_l, springs=None):
    """The analytic elastic blade's rotating frequencies (its Ritz model, which the generated
    equations equal: tests/test_elastic_blade.py), flap and lag, per rev."""
    from scipy.linalg import eigh

    from rotorbody.model.blades.ritz import UNIFORM, ritz_matrices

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
    # (rotorbody.multibody.flexible_blade): its rotating frequencies converge to the analytic
    # assumed- mode blade's as 1/N^2 (N segments), clamped (soft-inplane hingeless) and hinged.
    from rotorbody.model.blades.elastic_hinged import hinged_calibration
    from rotorbody.model.blades.ritz import UNIFORM, calibration
    from rotorbody.multibody.flexible_blade import SegmentedBlade, isolated_frequencies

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
    from rotorbody.model.blades.ritz import UNIFORM, calibration
    from rotorbody.multibody.flexible_blade import SegmentedBlade, isolated_frequencies

    p = RotorBodyParameters(lock_number=0.0, flap_frequency=1.15, lag_frequency=0.7)
    blade = SegmentedBlade(*calibration(5, 0.0, 1.15, 0.7, UNIFORM)[:2])
    squares = []
    for speed in (0.01, 0.02):
        f, g = isolated_frequencies(p.replace(rotor_speed=speed), blade, 80)
        squares.append(np.array([f[0], g[0]]) ** 2 * speed**2)
    southwell = (squares[1] - squares[0]) / (0.02**2 - 0.01**2)
    print(f"Exudyn chain Southwell coefficients: {southwell}")
    # to the published values' rounding (+-5e-4): measured 1.19318 and 0.19319
    assert southwell[0] == pytest.approx(1.193, abs=5e-4)
    assert southwell[1] == pytest.approx(0.193, abs=5e-4)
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

    from rotorbody.model.blades.ritz import UNIFORM, modal_basis, ritz_matrices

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
    from rotorbody.model.blades.elastic_hinged import hinged_calibration
    from rotorbody.multibody.flexible_blade import SegmentedBlade

    return SegmentedBlade(*hinged_calibration(modes, 0.0, 1.05, 0.35, (3.0, 5.0)))


def _lag_cyclic(values, near):
    return values[np.argmin(np.abs(values.imag - near))]


def test_ritz_element_model_is_the_derived_hinged_elastic_blade():
    # the reference model of _ritz_element_mode equals the SymPy-derived hinged elastic blade
    # (1 and 2 bending modes, each on its own calibration) in the element-coupled lag mode
    from rotorbody.model.blades.elastic_hinged import hinged_variant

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
    from rotorbody.multibody.flexible_blade import coupled_eigenvalues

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
    from rotorbody.model.blades.elastic_hinged import hinged_variant
    from rotorbody.multibody.flexible_blade import multiblade_exponents
    from rotorbody.stability.modes import mbc_modes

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
    from rotorbody.multibody.flexible_blade import multiblade_exponents

    with pytest.raises(NotTimeInvariantError, match="n_blades=2"):
        multiblade_exponents(VACUUM.replace(n_blades=2), _hinged_data(1), 10, "ground")
    with pytest.raises(ValueError, match="lock_number"):
        multiblade_exponents(RotorBodyParameters(), _hinged_data(1), 10, "ground")
    from rotorbody.multibody.flexible_blade import hover_exponents

    with pytest.raises(ValueError, match="advance_ratio"):
        hover_exponents(RotorBodyParameters(advance_ratio=0.1), _hinged_data(1), 0.1, 0.05)
    with pytest.raises(ValueError, match="lock_number"):
        hover_exponents(VACUUM, _hinged_data(1), 0.1, 0.05)


def _ancf_errors(elements, steps_per_rev=400, hinge_offset=0.0):
    from rotorbody.model.blades.ritz import UNIFORM, calibration
    from rotorbody.multibody.ancf_blade import rotating_frequencies

    p = RotorBodyParameters(
        lock_number=0.0, flap_frequency=1.15, lag_frequency=0.7, hinge_offset=hinge_offset
    )
    ei_f, ei_l, _, _ = calibration(6, hinge_offset, 1.15, 0.7, UNIFORM)
    found = rotating_frequencies(p, ei_f, ei_l, elements, steps_per_rev=steps_per_rev)
    assert abs(found.flap_exponent.real) < 1e-4 and abs(found.lag_exponent.real) < 1e-4
    return found.flap / 1.15 - 1.0, found.lag / 0.7 - 1.0


def test_ancf_cable_blade_converges_to_the_analytic_elastic_blade():
    # The hingeless blade in Exudyn's own ANCF cable elements on a rotating clamp
    # (rotorbody.multibody.ancf_blade: centrifugal stiffening from the cable's nonlinear strain),
    # its first rotating flap and lag frequencies identified from a kicked free response, against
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
    from rotorbody.multibody.ancf_blade import rotating_frequencies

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
    # carry the shared sectional aerodynamics (rotorbody.multibody.flight's user function on the
    # bent chain: section axes and Jacobians per segment) at the analytic hover trim's collective
    # and uniform inflow (held); each model about its own hover equilibrium (the chain's by
    # Newton on Exudyn's residual), in multiblade coordinates, against the analytic
    # elastic-hinged-2 blade (exact ordering: the eps2 ordering alone moves the flap modes by
    # 8e-3 per rev at this coning). Measured: every mode below 2.5 per rev within 4e-5 per rev
    # without elements (the lag regressive ground resonance +0.04378 / +0.04379), the
    # element-coupled lag modes with omega_h = 0.6 within 2.2e-4 (the assumed modes' point-load
    # truncation, test_element_coupled_lag_mode_converges_to_the_exudyn_chain).
    from rotorbody.aero.aeroelastic_system import AeroelasticSystem
    from rotorbody.model.blades.elastic_hinged import hinged_variant
    from rotorbody.multibody.flexible_blade import hover_exponents
    from rotorbody.stability.aeroelastic_modes import hover_modes
    from rotorbody.trim.propulsive import hover_trim

    p = RotorBodyParameters(interblade_stiffness=interblade, interblade_damping=0.02 * interblade)
    model = hinged_variant(2)((3.0, 5.0))
    system = AeroelasticSystem(p, "ground", blade_model=model, ordering="exact", inflow="uniform")
    trim = hover_trim(system)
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
    assert chain.root_flap == pytest.approx(trim.q[0, 0], abs=3e-4)
    assert chain.root_lag == pytest.approx(trim.q[0, 3], abs=3e-4)
    lag_regressive = analytic["lag regressive"]
    nearest = chain.exponents[np.argmin(np.abs(chain.exponents - lag_regressive.eigenvalue))]
    assert nearest.real == pytest.approx(lag_regressive.real, abs=3e-5)
    assert (lag_regressive.real > 0.04) == (interblade == 0.0)  # unstable without elements


def test_pitched_segmented_blades_agree_with_the_elastic_blade():
    # The elastic hinged blade with R_e = 1 (its bending axes and hinge springs turned by the
    # pitch) against Exudyn's chains whose every joint turns with the pitch: ground, Nb = 3,
    # every mode below 2.5 per rev within the 2-mode truncation of the uncoupled case
    # (measured <= 1.4e-5), while the pitch moves them by far more (lag collective 0.35 ->
    # 0.34745, the ground resonance's growth 0.04088 -> 0.04211 per rev)
    from rotorbody.model.blades.elastic_hinged import hinged_variant
    from rotorbody.multibody.flexible_blade import multiblade_exponents
    from rotorbody.stability.modes import mbc_modes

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
