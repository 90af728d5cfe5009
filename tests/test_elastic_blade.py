"""The hingeless elastic blade (rotorbody/model/blades/elastic_hingeless.py) against rotating-beam
theory.

References
----------
Southwell coefficients of a uniform rotating cantilever (hub radius 0), nu^2 = nu_NR^2 +
K Omega^2 as Omega -> 0: first flap bending mode K_1 = 1.193; in plane the centrifugal
tension's stiffening loses the -Omega^2 of the in-plane motion, K_1 - 1 = 0.193 (Bramwell,
Done & Balmford, Bramwell's Helicopter Dynamics, 2nd ed., 2001, ch. 7; Wright, Smith,
Thompson & Green, "Vibration modes of centrifugally stiffened beams", J. Appl. Mech. 49,
1982). Nonrotating uniform cantilever: omega_1 = 1.8751^2 sqrt(EI / m L^4) (Euler-Bernoulli).
"""

import math

import numpy as np
import pytest
from scipy.linalg import eigh

from rotorbody.model.blades import get_blade_model
from rotorbody.model.blades.ritz import (
    UNIFORM,
    BladeProperties,
    calibration,
    ritz_matrices,
)
from rotorbody.model.params import ParameterError, RotorBodyParameters
from rotorbody.model.system import RotorBodySystem

SOUTHWELL_FLAP = 1.193  # Bramwell (2001); Wright et al. (1982)
CANTILEVER_ROOT = 1.8751040687  # beta_1 L of cos(bL) cosh(bL) = -1
ELASTIC = RotorBodyParameters(
    lock_number=0.0, flap_frequency=1.15, lag_frequency=0.7, interblade_stiffness=0.0
)


def _southwell(modes: int) -> tuple[float, float]:
    """K of the first flap and lag modes as Omega -> 0 (first-order perturbation on the Ritz
    model's own nonrotating mode, the definition of the coefficient)."""
    ritz = ritz_matrices(modes, 0.0, UNIFORM)
    out = []
    for rotating in (ritz.tension, ritz.tension - ritz.mass):
        _, shapes = eigh(ritz.flap_bending, ritz.mass)
        mode = shapes[:, 0]
        out.append(float(mode @ rotating @ mode / (mode @ ritz.mass @ mode)))
    return out[0], out[1]


def test_southwell_coefficients_converge_with_the_number_of_modes():
    table = {n: _southwell(n) for n in range(1, 7)}
    print("modes  K_flap   K_lag   (reference 1.193, 0.193)")
    for n, (flap, lag) in table.items():
        print(f"{n:5d}  {flap:.5f}  {lag:.5f}")
    # to the published value's rounding (three decimals: +-5e-4); measured 1.19334 and
    # 0.19334 from 4 modes on, 3.4e-4 from the rounded values
    for n in (4, 5, 6):
        assert table[n][0] == pytest.approx(SOUTHWELL_FLAP, abs=5e-4)
        assert table[n][1] == pytest.approx(SOUTHWELL_FLAP - 1.0, abs=5e-4)
    # a single polynomial mode is far off (the shape s^2 is not the cantilever's)
    assert abs(table[1][0] - SOUTHWELL_FLAP) > 0.1
    errors = [abs(table[n][0] - SOUTHWELL_FLAP) for n in range(1, 5)]
    assert errors == sorted(errors, reverse=True)


def test_nonrotating_cantilever_frequency():
    # omega_1 = 1.8751^2 sqrt(EI / m L^4): with m* = 3 (uniform, L = 1) and EI* = 1
    ritz = ritz_matrices(4, 0.0, UNIFORM)
    omega = math.sqrt(eigh(ritz.flap_bending, ritz.mass, eigvals_only=True)[0])
    assert omega == pytest.approx(CANTILEVER_ROOT**2 / math.sqrt(3.0), rel=1e-4)


def test_generated_equations_equal_the_ritz_model_and_give_southwell():
    # The symbolic chain (kinematics with foreshortening -> Lagrange -> eps^2 -> code) against
    # the numerical Ritz matrices of the same shapes: every rotating frequency, and the
    # Southwell coefficient as Omega_R -> 0 from the generated code.
    model = get_blade_model("elastic")
    n = model.modes
    p = ELASTIC.replace(n_blades=3)
    ritz = ritz_matrices(n, p.hinge_offset, UNIFORM)
    ei_f, ei_l, _, _ = calibration(n, 0.0, p.flap_frequency, p.lag_frequency, UNIFORM)

    def generated(speed):
        lin = RotorBodySystem(p.replace(rotor_speed=speed), "clamped", "elastic").linearize()
        k = slice(0, 2 * n)  # blade 1
        return lin.mass[k, k], lin.stiffness[k, k]

    mass, stiffness = generated(1.0)
    expected = np.concatenate(
        [
            eigh(ei_f * ritz.flap_bending + ritz.tension, ritz.mass, eigvals_only=True),
            eigh(ei_l * ritz.lag_bending + ritz.tension - ritz.mass, ritz.mass, eigvals_only=True),
        ]
    )
    np.testing.assert_allclose(
        np.sort(eigh(stiffness, mass, eigvals_only=True)), np.sort(expected), rtol=1e-10
    )
    low = [generated(s) for s in (0.01, 0.02)]
    nu2 = [np.sort(eigh(k, m, eigvals_only=True)) for m, k in low]
    slope = (nu2[1] - nu2[0]) / (0.02**2 - 0.01**2)
    flap_nr = ei_f * _nonrotating(ritz.flap_bending, ritz.mass)
    lag_nr = ei_l * _nonrotating(ritz.lag_bending, ritz.mass)
    flap, lag = (int(np.argmin(np.abs(nu2[0] - target))) for target in (flap_nr, lag_nr))
    southwell = _southwell(n)
    print(f"generated code, {n} + {n} modes: K_flap {slope[flap]:.5f}, K_lag {slope[lag]:.5f}")
    assert slope[flap] == pytest.approx(southwell[0], rel=1e-4)
    assert slope[lag] == pytest.approx(southwell[1], rel=1e-3)


def _nonrotating(bending, mass) -> float:
    return float(eigh(bending, mass, eigvals_only=True)[0])


def test_unattainable_frequencies_are_refused_with_the_valid_range():
    # A clamped blade cannot be softer in flap than its zero-stiffness (string) limit
    with pytest.raises(ParameterError, match=r"flap_frequency=1.05 .* > 1\.07.*elastic-4"):
        get_blade_model("elastic").parameter_values(RotorBodyParameters())
    # which 4 modes reach (the paper's soft rotor, flap 1.05 and lag 0.35 per rev)
    assert len(get_blade_model("elastic-4").parameter_values(RotorBodyParameters())) > 0
    with pytest.raises(ParameterError, match="lag_damper"):
        get_blade_model("elastic").parameter_values(ELASTIC.replace(lag_damper=0.1))
    with pytest.raises(ValueError, match="1..8"):
        get_blade_model("elastic-9")
    with pytest.raises(ValueError, match="valid is increasing"):
        BladeProperties(s=(0.0, 0.5), mass=(1.0, 1.0), flap_stiffness=(1, 1), lag_stiffness=(1, 1))


def test_tabulated_properties_match_uniform_when_uniform(tmp_path):
    table = tmp_path / "blade.csv"
    table.write_text("s,mass,flap_stiffness,lag_stiffness\n0,2,3,3\n0.5,2,3,3\n1,2,3,3\n")
    props = BladeProperties.from_csv(table)
    a, b = ritz_matrices(3, 0.1, props), ritz_matrices(3, 0.1, UNIFORM)
    # relative distributions: a uniform table scaled by constants is the uniform blade, with
    # the bending matrices scaled by the table's constant
    np.testing.assert_allclose(a.mass, b.mass, rtol=1e-12)
    np.testing.assert_allclose(a.tension, b.tension, rtol=1e-12)
    np.testing.assert_allclose(a.flap_bending, 3.0 * b.flap_bending, rtol=1e-12)
    # a tapered blade (mass and stiffness falling outboard) has a larger Southwell coefficient
    tapered = BladeProperties(
        s=(0.0, 1.0), mass=(1.5, 0.5), flap_stiffness=(2.0, 0.5), lag_stiffness=(2.0, 0.5)
    )
    c = ritz_matrices(4, 0.0, tapered)
    assert _nonrotating(c.flap_bending, c.mass) != pytest.approx(
        _nonrotating(b.flap_bending, b.mass)
    )


def test_pitch_couples_flap_and_lag_through_the_principal_axes():
    # At R_e = 1 and pitch theta the bending energy is the principal-axes one turned by theta:
    # the coupling block is -(EI_f - EI_l) sin cos (same sign as the rigid blade's
    # Ormiston-Hodges matrix), zero at theta = 0 or R_e = 0.
    model = get_blade_model("elastic")
    p = ELASTIC.replace(flap_lag_coupling=1.0)
    theta = 0.2
    values = model.parameter_values(p, theta)
    flat = model.parameter_values(p, 0.0)
    ww0, vv0 = flat["K_ww_1_1"], flat["K_vv_1_1"]
    assert values["K_vw_1_1"] == pytest.approx(-(ww0 - vv0) * math.sin(theta) * math.cos(theta))
    assert values["K_ww_1_1"] == pytest.approx(
        ww0 * math.cos(theta) ** 2 + vv0 * math.sin(theta) ** 2
    )
    uncoupled = model.parameter_values(ELASTIC, theta)
    assert uncoupled["K_vw_1_1"] == 0.0


def test_the_elastic_blade_runs_through_aerodynamics_trim_and_floquet():
    # The rest of rotorbody/ unchanged: in hover (ground contact, aerodynamics, Peters-He) the
    # Floquet route and the multiblade eigenvalues give the same exponents; the propulsive
    # trim at mu = 0.2 converges and its Floquet exponents are finite.
    from rotorbody.analysis import modes

    p = RotorBodyParameters(flap_frequency=1.15, lag_frequency=0.7)
    mbc = sorted(m.real for m in modes(p, "ground", "mbc", blade_model="elastic").modes)
    floquet = sorted(m.real for m in modes(p, "ground", "floquet", blade_model="elastic").modes)
    np.testing.assert_allclose(floquet, mbc, atol=1e-7)
    flight = modes(p.replace(advance_ratio=0.2), "air", blade_model="elastic")
    assert len(flight.modes) == len(mbc) and np.all(np.isfinite([m.real for m in flight.modes]))


def test_mode_labels_follow_the_bending_families():
    # The coordinates are the uniform cantilever's nonrotating modes, so the first lag family
    # carries the paper's names: in vacuo, clamped body, the "lag collective" mode is at
    # lag_frequency (its definition) and "lag 2 collective" at the second rotating lag
    # frequency of the Ritz model; likewise for flap.
    from rotorbody.analysis import in_vacuo_modes

    n = get_blade_model("elastic").modes
    found = in_vacuo_modes(ELASTIC, "clamped", blade_model="elastic")
    ritz = ritz_matrices(n, 0.0, UNIFORM)
    ei_f, ei_l, _, _ = calibration(n, 0.0, ELASTIC.flap_frequency, ELASTIC.lag_frequency, UNIFORM)
    flap = np.sqrt(eigh(ei_f * ritz.flap_bending + ritz.tension, ritz.mass, eigvals_only=True))
    lag = np.sqrt(
        eigh(ei_l * ritz.lag_bending + ritz.tension - ritz.mass, ritz.mass, eigvals_only=True)
    )
    assert found["lag collective"].frequency == pytest.approx(ELASTIC.lag_frequency, rel=1e-9)
    assert found["flap collective"].frequency == pytest.approx(ELASTIC.flap_frequency, rel=1e-9)
    assert found["lag 2 collective"].frequency == pytest.approx(lag[1], rel=1e-9)
    assert found["flap 2 collective"].frequency == pytest.approx(flap[1], rel=1e-9)
    # fixed frame: regressive at nu - 1 (|.|), progressive at nu + 1
    assert found["lag regressive"].frequency == pytest.approx(1.0 - lag[0], rel=1e-9)
    assert found["lag 2 progressive"].frequency == pytest.approx(lag[1] + 1.0, rel=1e-9)


def test_hinged_blade_labels_name_the_isolated_blade_modes():
    # The hinged blade's coordinates (hinge rotation, then cantilever bending shapes) share
    # the motion through the mass, so labels are measured in the isolated rotating blade's
    # normal modes (rotorbody.stability.modes.BladeModeBasis): "flap k" / "lag k" collective is the
    # k-th rotating frequency of that kind of the blade's Ritz model (hinge rotation r plus the
    # bending shapes), the cyclic families at |nu - 1| and nu + 1 (Johnson, Helicopter
    # Theory, 1980, sec. 8.4). Free in flight, Nb = 4, with interblade elements: the
    # body-coupled flap regressive mode near 0.18 per rev is named "flap regressive" (the
    # coordinates' content had called it "flap 3 regressive").
    from rotorbody.analysis import in_vacuo_modes
    from rotorbody.model.blades.elastic_hinged import hinged_calibration, hinged_variant

    model = hinged_variant(2)((3.0, 5.0))
    p = RotorBodyParameters(lock_number=0.0, n_blades=4)
    found = in_vacuo_modes(p, "clamped", blade_model=model)
    ei_f, ei_l, k_b, k_x = hinged_calibration(2, 0.0, 1.05, 0.35, (3.0, 5.0))
    ritz = ritz_matrices(2, 0.0, UNIFORM, hinge=True)
    root = np.zeros_like(ritz.mass)
    root[0, 0] = 1.0
    flap = np.sqrt(
        eigh(k_b * root + ei_f * ritz.flap_bending + ritz.tension, ritz.mass, eigvals_only=True)
    )
    lag = np.sqrt(
        eigh(
            k_x * root + ei_l * ritz.lag_bending + ritz.tension - ritz.mass,
            ritz.mass,
            eigvals_only=True,
        )
    )
    for kind, frequencies in (("flap", flap), ("lag", lag)):
        for k, nu in enumerate(frequencies):
            family = kind if k == 0 else f"{kind} {k + 1}"
            assert found[f"{family} collective"].frequency == pytest.approx(nu, rel=1e-8)
            assert found[f"{family} regressive"].frequency == pytest.approx(abs(nu - 1), rel=1e-8)
            assert found[f"{family} progressive"].frequency == pytest.approx(nu + 1, rel=1e-8)
    flight = in_vacuo_modes(
        p.replace(interblade_stiffness=0.8, interblade_damping=0.016), "air", blade_model=model
    )
    low = [m for m in flight.modes if 0.1 < m.frequency < 0.3 and "lag" not in m.label]
    assert [m.label for m in low] == ["flap regressive"]


STIFF_LABELS = (
    "lag collective",
    "lag regressive",
    "lag progressive",
    "body pitch",
    "body roll",
    "flap collective",
    "flap regressive",
    "flap progressive",
)


def test_stiff_blade_limit_recovers_the_rigid_blade():
    # The hinged elastic blade with the paper's baseline frequencies: its root springs are
    # solved for omega_beta0, omega_xi0 given the bending stiffness. As the first nonrotating
    # bending frequency f grows the coupled rotor-body modes (ground contact, interblade
    # elements, in vacuo) approach the rigid blade's with the root springs of
    # docs/conventions.md (Blade), the error falling as 1/f^2 (the bending flexibility).
    from rotorbody.analysis import in_vacuo_modes
    from rotorbody.model.blades.elastic_hinged import ElasticHingedBlade1, hinged_calibration

    p = RotorBodyParameters(
        lock_number=0.0,
        interblade_stiffness=0.6,
        lag_damping=0.02,
        pitch_damping=0.03,
        roll_damping=0.03,
    )
    rigid = in_vacuo_modes(p, "ground")
    stiffness = np.array([3.0, 10.0, 30.0, 100.0])
    errors = []
    for f in stiffness:
        elastic = in_vacuo_modes(p, "ground", blade_model=ElasticHingedBlade1((f, f)))
        errors.append(max(abs(elastic[k].eigenvalue - rigid[k].eigenvalue) for k in STIFF_LABELS))
    slope = np.polyfit(np.log(stiffness), np.log(errors), 1)[0]
    print(f"stiff-blade limit: max |s_elastic - s_rigid| {errors} per rev, slope {slope:.2f}")
    assert errors == sorted(errors, reverse=True)
    assert slope == pytest.approx(-2.0, abs=0.2)
    assert errors[-1] < 2e-5
    springs = [hinged_calibration(1, 0.0, 1.05, 0.35, (f, f))[2:] for f in stiffness]
    np.testing.assert_allclose(
        springs[-1], [p.flap_root_stiffness, p.lag_root_stiffness], rtol=1e-4
    )


def test_stiff_blade_limit_with_aerodynamics():
    # The same limit about the hover trim in ground contact (Lock number 7, C_T = 0.008).
    from rotorbody.analysis import modes
    from rotorbody.model.blades.elastic_hinged import ElasticHingedBlade1

    p = RotorBodyParameters(interblade_stiffness=0.6)
    rigid = modes(p, "ground")
    errors = [
        max(
            abs(
                modes(p, "ground", blade_model=ElasticHingedBlade1((f, f)))[k].eigenvalue
                - rigid[k].eigenvalue
            )
            for k in STIFF_LABELS[:5]
        )
        for f in (3.0, 10.0, 30.0)
    ]
    print(f"stiff-blade limit with aerodynamics: {errors} per rev")
    assert errors[0] > errors[1] > errors[2] and errors[2] < 2e-4


def test_hinged_blade_generated_equations_equal_its_ritz_model():
    from rotorbody.model.blades.elastic_hinged import ElasticHingedBlade1, hinged_calibration

    model = ElasticHingedBlade1((4.0, 6.0))
    p = RotorBodyParameters(lock_number=0.0)
    lin = RotorBodySystem(p, "clamped", blade_model=model).linearize()
    k = slice(0, 4)
    found = np.sort(eigh(lin.stiffness[k, k], lin.mass[k, k], eigvals_only=True))
    ei_f, ei_l, k_flap, k_lag = hinged_calibration(1, 0.0, 1.05, 0.35, (4.0, 6.0))
    ritz = ritz_matrices(1, 0.0, UNIFORM, hinge=True)
    unit = np.diag([1.0, 0.0])
    flap = eigh(
        k_flap * unit + ei_f * ritz.flap_bending + ritz.tension, ritz.mass, eigvals_only=True
    )
    lag = eigh(
        k_lag * unit + ei_l * ritz.lag_bending + ritz.tension - ritz.mass,
        ritz.mass,
        eigvals_only=True,
    )
    np.testing.assert_allclose(found, np.sort(np.concatenate([flap, lag])), rtol=1e-10)
    assert min(flap) == pytest.approx(1.05**2, rel=1e-10)
    assert min(lag) == pytest.approx(0.35**2, rel=1e-10)


def test_trim_steps_respect_rk4_stability():
    # The hinged elastic blade's bending-relative-to-hinge motion is fast (about 17 per rev):
    # RK4 needs more steps than the rigid blade's 24, and refuses fewer (the default for a
    # stiff model is the exponential step instead, tests/test_stiff_trim.py).
    from rotorbody.trim.marching import STABLE_STEP, stable_steps
    from rotorbody.trim.propulsive import propulsive_trim

    rigid = RotorBodyParameters(advance_ratio=0.2)
    elastic = rigid.replace(blade_model="elastic-hinged")
    assert stable_steps(RotorBodySystem(rigid, "air")) == 24
    steps = stable_steps(RotorBodySystem(elastic, "air"))
    lin = RotorBodySystem(elastic, "air").linearize()
    nu = math.sqrt(np.max(np.linalg.eigvals(np.linalg.solve(lin.mass, lin.stiffness)).real))
    assert nu * 2 * math.pi / steps <= STABLE_STEP < nu * 2 * math.pi / (steps - 4)
    need = math.ceil(nu * 2 * math.pi / STABLE_STEP)
    with pytest.raises(ValueError, match=f"steps=24 .* valid >= {need}"):
        propulsive_trim(elastic, steps=24, integrator="rk4")


def test_clamped_blade_root_moments_are_the_converged_bending_moments():
    # The clamped blade's root moments (rotorbody.loads.root_loads: force summation over the
    # span, the method whose hinge values equal the hinge moments, tests/test_trim.py) against
    # the modal (curvature) method EI v''(0) = EI* sum_j 2 C_j0 v_j, trimmed at mu = 0.2 with
    # elements: the curvature method converges slowly (Bisplinghoff, Ashley & Halfman,
    # Aeroelasticity, 1955, sec. 9), but towards the summed moment: the difference falls
    # from 1 to 2 modes each way (measured 86 % and 36 % of the summed peak).
    from rotorbody.loads import root_loads
    from rotorbody.model.blades.ritz import modal_basis
    from rotorbody.trim.propulsive import propulsive_trim

    p = ELASTIC.replace(
        lock_number=7.0, advance_ratio=0.2, interblade_stiffness=0.8, flap_frequency=1.2
    )
    gaps = []
    for blade_model in ("elastic-1", "elastic"):
        trim = propulsive_trim(p.replace(blade_model=blade_model), span_points=24)
        loads = root_loads(trim)
        n = get_blade_model(blade_model).modes
        _, ei_l, _, _ = calibration(n, 0.0, p.flap_frequency, p.lag_frequency, UNIFORM)
        curvature = 2.0 * np.array(modal_basis(n), dtype=float)[:, 0]
        modal = ei_l * trim.q[:, n : 2 * n] @ curvature
        summed = loads.lag_root_moment
        gaps.append(np.abs(modal - summed).max() / np.abs(summed).max())
        assert np.all(np.isfinite(loads.flap_root_moment)) and loads.flap_angle.shape[1] == 3
        assert loads.flap_root_moment.mean() > 0  # lift bends the blade up at the root
    print(f"root lag moment, curvature method vs force summation (relative): {gaps}")
    assert gaps[1] < 0.5 * gaps[0]


def _beam_elements(elements: int = 40, mass: float = 3.0):
    """The exact uniform rotating beam's reference: Hermite cubic finite elements on [0, 1],
    clamped at the root (independent of the Ritz polynomials). Bending B (EI* = 1), tension G
    (T* = m* (1 - x^2) / 2 per Omega^2) and mass M, the root's two freedoms removed."""
    n = 2 * (elements + 1)
    bending, tension, inertia = (np.zeros((n, n)) for _ in range(3))
    nodes, weights = np.polynomial.legendre.leggauss(6)
    h = 1.0 / elements
    for e in range(elements):
        for xi, w in zip((nodes + 1.0) / 2.0, weights / 2.0, strict=True):
            x = (e + xi) * h
            shape = [1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3)]
            shape += [3 * xi**2 - 2 * xi**3, h * (xi**3 - xi**2)]
            slope = (
                np.array(
                    [6 * xi**2 - 6 * xi, h * (1 - 4 * xi + 3 * xi**2)]
                    + [6 * xi - 6 * xi**2, h * (3 * xi**2 - 2 * xi)]
                )
                / h
            )
            curve = np.array([12 * xi - 6, h * (6 * xi - 4), 6 - 12 * xi, h * (6 * xi - 2)]) / h**2
            block = slice(2 * e, 2 * e + 4)
            bending[block, block] += w * h * np.outer(curve, curve)
            tension[block, block] += w * h * mass * (1 - x * x) / 2 * np.outer(slope, slope)
            inertia[block, block] += w * h * mass * np.outer(shape, shape)
    keep = slice(2, n)
    return bending[keep, keep], tension[keep, keep], inertia[keep, keep]


def test_the_finite_element_beam_reference_meets_the_closed_forms():
    bending, tension, inertia = _beam_elements()
    # nonrotating cantilever: (beta_n L)^2 sqrt(EI / m L^4), beta L = 1.8751, 4.6941 (Euler)
    nu = np.sqrt(eigh(bending, inertia, eigvals_only=True)[:2])
    expected = np.array([CANTILEVER_ROOT, 4.6940911330]) ** 2 / math.sqrt(3.0)
    # 40 elements: the discretisation error (from above, as h^4) is 1e-9 and 1.3e-7
    assert nu[0] == pytest.approx(expected[0], rel=1e-8)
    assert nu[1] == pytest.approx(expected[1], rel=1e-6) and nu[1] > expected[1]
    # Southwell's flap coefficient of the first mode (Bramwell 2001; Wright et al. 1982)
    _, shapes = eigh(bending, inertia)
    mode = shapes[:, 0]
    southwell = mode @ tension @ mode / (mode @ inertia @ mode)
    assert southwell == pytest.approx(SOUTHWELL_FLAP, rel=1e-3)


def _documented_lag_errors():
    """The table of docs/blade-models.md: (lag_frequency, model) -> {speed: error %}."""
    from pathlib import Path

    page = (Path(__file__).resolve().parents[1] / "docs" / "blade-models.md").read_text()
    header = "| lag_frequency | model |"
    lines = page[page.index(header) :].splitlines()
    speeds = [float(c) for c in lines[0].strip("|").split("|")[2:]]
    table = {}
    for line in lines[2:]:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip("|").split("|")]
        values = [float(c.rstrip(" %")) for c in cells[2:]]
        table[(float(cells[0]), cells[1].strip("`"))] = dict(zip(speeds, values, strict=True))
    return table


def test_elastic_blade_accuracy_away_from_nominal_speed_is_as_documented():
    # docs/blade-models.md: the Ritz blade's first lag frequency against the exact rotating
    # beam, both calibrated to the same nominal frequency (the Ritz numbers are those of the
    # generated code: test_generated_equations_equal_the_ritz_model_and_give_southwell)
    from scipy.optimize import brentq

    bending, tension, inertia = _beam_elements()

    def exact(stiffness, speed):
        k = stiffness * bending + speed**2 * (tension - inertia)
        return math.sqrt(eigh(k, inertia, eigvals_only=True, subset_by_index=[0, 0])[0])

    table = _documented_lag_errors()
    assert len(table) == 8
    for (lag, model), row in table.items():
        modes = {"elastic": 2, "elastic-4": 4}[model]
        beam = math.exp(brentq(lambda s, f=lag: exact(math.exp(s), 1.0) - f, -12, 6, xtol=1e-14))
        ei = calibration(modes, 0.0, 1.15, lag, UNIFORM)[1]
        ritz = ritz_matrices(modes, 0.0, UNIFORM)
        for speed, stated in row.items():
            k = ei * ritz.lag_bending + speed**2 * (ritz.tension - ritz.mass)
            nu = math.sqrt(eigh(k, ritz.mass, eigvals_only=True)[0])
            error = 100.0 * (nu - exact(beam, speed)) / exact(beam, speed)
            assert error == pytest.approx(stated, abs=0.006), (lag, model, speed)
    # the generated code of the default blade gives the same lag frequency off nominal
    from rotorbody.analysis import in_vacuo_modes

    p = RotorBodyParameters(
        blade_model="elastic",
        flap_frequency=1.15,
        lag_frequency=0.45,
        lock_number=0.0,
        rotor_speed=1.5,
    )
    ei = calibration(2, 0.0, 1.15, 0.45, UNIFORM)[1]
    ritz = ritz_matrices(2, 0.0, UNIFORM)
    k = ei * ritz.lag_bending + 1.5**2 * (ritz.tension - ritz.mass)
    expected = math.sqrt(eigh(k, ritz.mass, eigvals_only=True)[0])
    assert in_vacuo_modes(p, "clamped")["lag collective"].frequency == pytest.approx(
        expected, rel=1e-9
    )
