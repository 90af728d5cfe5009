"""Aerodynamics, hover trim and ground resonance with thrust.

References:
- Quasi-steady strip theory (Johnson, *Helicopter Theory*, 1980, secs. 5.2, 5.5): normal
  force ``(theta U_T^2 - U_P U_T) / 2``, in-plane force ``(theta U_T U_P - U_P^2) / 2 +
  (C_d0/a) U_T^2 / 2`` per rho a c (Omega R)^2, reverse flow by |U_T|.
- Hover momentum theory (Johnson sec. 2.3): lambda = sqrt(C_T / 2).
- Blade-element theory with uniform inflow, exact for a rigid blade with e = 0 coned at beta_0
  (section normal velocity lambda cos(beta_0), tangential r cos(beta_0), thrust along the shaft
  a further cos(beta_0)): C_T = (sigma a / 2) cos^3(beta_0) [theta_0 / 3 - (1 + C_d0/a) lambda / 2],
  the classical theta_0 = 6 C_T / (sigma a) + 3 lambda / 2 at beta_0 = 0, C_d0 = 0
  (Johnson sec. 2.4). Flap equilibrium of the same blade: K_beta beta + sin(beta) cos(beta) =
  (gamma / 2) cos^2(beta) [theta_0 / 4 - (1 + C_d0/a) lambda / 3].
- The paper ("Ground Resonance / Rotor Speed"): baseline, C_T = 0.008, 100 % rotor speed, in
  ground contact: the lag regressive mode is unstable at omega_h = 0 and stable above about 0.38.
"""

import math

import numpy as np
import pytest

from rotorbody.aero.aeroelastic_system import AeroelasticSystem
from rotorbody.aero.strip_theory import sectional_force, span_quadrature
from rotorbody.model.params import RotorBodyParameters
from rotorbody.stability.aeroelastic_modes import hover_modes, trim_floquet_modes
from rotorbody.stability.labels import GROUND_RESONANCE
from rotorbody.trim.propulsive import hover_trim
from rotorbody.trim.state import TrimError

BASE = RotorBodyParameters()  # Table 1: gamma = 7, sigma = 0.08, C_T / sigma = 0.1


def _exact_section_force(u_t, u_p, theta, drag):
    """Forward flow without small angles, per rho a c (Omega R)^2: the air meets the section
    at W = sqrt(U_T^2 + U_P^2), inflow angle phi = atan(U_P / U_T), angle of attack theta -
    phi; lift W^2 (theta - phi) / 2 normal to W, drag W^2 (C_d0 / a) / 2 along it (Johnson,
    sec. 5.2, before the small-angle approximation). Components along the blade's normal
    (up) and its lead direction."""
    w2, phi = u_t**2 + u_p**2, math.atan2(u_p, u_t)
    lift, drag_force = 0.5 * w2 * (theta - phi), 0.5 * w2 * drag
    normal = lift * math.cos(phi) - drag_force * math.sin(phi)
    lead = -lift * math.sin(phi) - drag_force * math.cos(phi)
    return lead, normal, lift


def test_sectional_force_is_the_small_angle_limit_of_strip_theory():
    # The small-angle law against the exact strip-theory force (_exact_section_force): as the
    # pitch and inflow angle shrink together by k, the relative errors of the normal and the
    # in-plane force and the lift fall as k^2 or faster (the dropped terms are second order;
    # the in-plane force mixes its drag, O(1), with terms O(k^2)): measured ratios per halving
    # 3.93-4.61, relative errors at k = 0.05 of 8.0e-4 (lead), 1.0e-3 (normal), 1.7e-3 (lift).
    u_t, drag = 0.7, 0.002
    errors = []
    for k in (0.2, 0.1, 0.05):
        theta, u_p = 0.15 * k / 0.1, 0.05 * k / 0.1
        approx = sectional_force(u_t, u_p, theta, drag)
        exact = _exact_section_force(u_t, u_p, theta, drag)
        errors.append([abs(a / e - 1.0) for a, e in zip(approx, exact, strict=True)])
    errors = np.array(errors)
    ratios = errors[:-1] / errors[1:]
    assert np.all(ratios > 3.5), ratios
    assert errors[-1].max() < 2e-3
    # reverse flow (U_T < 0) by |U_T| (Johnson sec. 5.5): the air meets the section from its
    # trailing edge, so the section is the forward-flow one at pitch -theta seen from behind:
    # the same normal force and lift, the in-plane force reversed with the flow
    theta, u_p = 0.15, 0.05
    back = sectional_force(-0.3, u_p, theta, drag)
    mirror = sectional_force(0.3, u_p, -theta, drag)
    assert back[0] == pytest.approx(-mirror[0], rel=1e-15)
    assert back[1:] == pytest.approx(mirror[1:], rel=1e-15)
    # so a positive pitch gives negative lift where U_T < 0
    assert sectional_force(-0.3, 0.0, 0.1, 0.0)[2] < 0 < sectional_force(0.3, 0.0, 0.1, 0.0)[2]
    # the complex step sees the derivative of the small-angle normal force, d/dU_T of
    # (theta U_T^2 - U_P U_T - (C_d0/a) U_T U_P) / 2
    h = 1e-30
    d = np.imag(sectional_force(0.7 + 1j * h, u_p, theta, drag)[1]) / h
    assert d == pytest.approx(0.5 * (2 * theta * 0.7 - u_p) - 0.5 * drag * u_p, rel=1e-12)


def test_hover_uniform_inflow_is_momentum_and_blade_element_theory():
    # exact ordering: the closed forms keep sin(beta) cos(beta), which eps^2 truncates
    system = AeroelasticSystem(BASE, "clamped", ordering="exact", inflow="uniform")
    trim = hover_trim(system)
    ct = BASE.blade_loading * BASE.solidity
    assert trim.uniform_inflow == pytest.approx(math.sqrt(ct / 2), rel=1e-12)
    assert trim.thrust_coefficient == pytest.approx(ct)
    beta = trim.q[0, 0]
    lam, delta = trim.uniform_inflow, BASE.drag_coefficient / BASE.lift_slope
    sa = BASE.solidity * BASE.lift_slope
    exact = 6 * ct / (sa * math.cos(beta) ** 3) + 1.5 * lam * (1 + delta)
    assert trim.controls.collective == pytest.approx(exact, rel=1e-10)
    classical = 6 * ct / sa + 1.5 * lam
    difference = trim.controls.collective / classical - 1
    theta = trim.controls.collective
    print(f"theta_0 {theta:.6f} vs classical BEM {classical:.6f} ({difference:.2%})")
    assert 0 < difference < 0.01  # coning (cos^3 = 0.989) and the drag's normal force
    flap = BASE.flap_root_stiffness * beta + math.sin(beta) * math.cos(beta)
    moment = BASE.lock_number / 2 * math.cos(beta) ** 2 * (theta / 4 - (1 + delta) * lam / 3)
    assert flap == pytest.approx(moment, rel=1e-10)


@pytest.mark.parametrize("inflow", ["uniform", "peters-he"])
def test_span_quadrature_converges(inflow):
    # In hover every spanwise integrand is a polynomial in x of degree <= 4 (and the Peters-He
    # shapes are polynomials), so Gauss quadrature is exact from 3 points on.
    values = []
    for points in (3, 6, 12):
        system = AeroelasticSystem(BASE, "ground", span_points=points, inflow=inflow)
        trim = hover_trim(system)
        values.append((trim.controls.collective, hover_modes(system, trim)["lag regressive"].real))
    np.testing.assert_allclose(values[0], values[2], rtol=1e-10)
    np.testing.assert_allclose(values[1], values[2], rtol=1e-10)
    assert span_quadrature(3, 0.0).weights.sum() == pytest.approx(1.0)


def _lag_regressive_real(omega_h: float) -> float:
    system = AeroelasticSystem(BASE.replace(interblade_stiffness=omega_h), "ground")
    return hover_modes(system).least_stable(*GROUND_RESONANCE)


def test_paper_ground_resonance_with_thrust():
    assert _lag_regressive_real(0.0) > 0.01  # unstable without interblade elements
    for omega_h in (0.38, 0.5, 1.0, 2.0):  # stable above the paper's threshold
        assert _lag_regressive_real(omega_h) < 0.0, omega_h
    low, high = 0.0, 0.38
    while high - low > 1e-4:
        mid = 0.5 * (low + high)
        low, high = (mid, high) if _lag_regressive_real(mid) > 0 else (low, mid)
    print(f"ground-resonance threshold with thrust: omega_h = {high:.4f} (paper: about 0.38)")
    # the value this suite publishes (docs/flight.md: 0.2766, README); the paper's 0.38 is
    # not reproduced and explained there; a change here is a change of physics. The root is
    # the least stable of the coalescing modes: from omega_h 0.26 to 0.2766 it is mostly body
    # pitch (68 % at 0.273), and the rotor is unstable until then (a threshold read from the
    # lag-labelled root alone, 0.270 before issue 28, missed that hand-off)
    assert abs(high - 0.2766) < 1e-3


def test_floquet_about_the_hover_trim_equals_mbc():
    system = AeroelasticSystem(
        BASE.replace(interblade_stiffness=0.1, hinge_offset=0.03, flap_frequency=1.1), "ground"
    )
    trim = hover_trim(system)
    mbc, floquet = hover_modes(system, trim), trim_floquet_modes(system, trim)
    a = np.sort_complex(np.array([m.eigenvalue for m in mbc.modes]))
    b = np.sort_complex(np.array([m.eigenvalue for m in floquet.modes]))
    np.testing.assert_allclose(a, b, atol=1e-8)
    assert floquet["lag regressive"].real == pytest.approx(mbc["lag regressive"].real, abs=1e-8)


def test_hover_trim_refuses_forward_flight_and_reports_failure():
    with pytest.raises(ValueError, match="advance_ratio"):
        hover_trim(AeroelasticSystem(BASE.replace(advance_ratio=0.2), "ground"))
    with pytest.raises(TrimError) as info:  # an unreachable thrust for this rotor
        hover_trim(AeroelasticSystem(BASE, "clamped"), thrust_coefficient=5.0)
    assert info.value.history


def test_flap_root_moment_falls_with_interblade_stiffness_in_hover():
    # The paper ("Flap Response"): the flap root moment decreases as omega_h increases. In hover
    # the coned blades shorten the element (by h sin(pi/Nb) beta^2), whose compression then
    # pushes the pins outward, above the hinge: a flap-down moment of order K_IB h^2 beta^3,
    # third order in the paper's ordering. The exact equations show the claim; the eps^2 ones
    # drop the term and leave the flap moment independent of omega_h.
    def flap_moment(omega_h, ordering):
        p = BASE.replace(interblade_stiffness=omega_h)
        trim = hover_trim(AeroelasticSystem(p, "ground", ordering=ordering))
        return p.flap_root_stiffness * trim.q[0, 0]

    exact = [flap_moment(w, "exact") for w in (0.0, 0.8, 1.2, 2.0)]
    assert np.all(np.diff(exact) < 0)
    ordered = [flap_moment(w, "eps2") for w in (0.0, 2.0)]
    assert ordered[1] == pytest.approx(ordered[0], rel=1e-9)


def test_interblade_damping_lowers_the_ground_resonance_threshold():
    # The paper (Fig. 7c): with zeta_IB = 4 % the lag regressive mode becomes stable at a
    # lower omega_h than with 0 %, and is better damped for omega_h > 0.38.
    def real(omega_h, zeta):
        p = BASE.replace(interblade_stiffness=omega_h, interblade_damping=zeta)
        return hover_modes(AeroelasticSystem(p, "ground"))["lag regressive"].real

    def threshold(zeta):
        low, high = 0.0, 0.38
        while high - low > 1e-3:
            mid = 0.5 * (low + high)
            low, high = (mid, high) if real(mid, zeta) > 0 else (low, mid)
        return high

    undamped, damped = threshold(0.0), threshold(0.04)
    print(f"ground-resonance threshold: zeta_IB 0 -> {undamped:.3f}, 4 % -> {damped:.3f}")
    assert damped < undamped
    for omega_h in (0.5, 1.0):
        assert real(omega_h, 0.04) < real(omega_h, 0.0)


@pytest.mark.parametrize("n_blades", [3, 6])
def test_interblade_dampers_against_hub_dampers_in_hover(n_blades):
    # The paper ("Effectiveness of Interblade Dampers", Fig. 13): with the equivalent hub
    # damper zeta_IB cos^2(pi/Nb), the interconnected damper gives substantially more lag
    # regressive damping for Nb = 3 and the same for Nb = 6. The ratio of the damping
    # increments is the modal factor 4 sin^2(pi/Nb) of tests/test_modes.py (3 for Nb = 3,
    # 1 for Nb = 6); with thrust and inflow coupling it holds to a few per cent.
    from rotorbody.analysis import modes

    p = BASE.replace(n_blades=n_blades)
    zeta = 0.04
    none = modes(p, "air")["lag regressive"].real
    interblade = modes(p.replace(interblade_damping=zeta), "air")["lag regressive"].real
    hub_zeta = zeta * math.cos(math.pi / n_blades) ** 2
    hub = modes(p.replace(lag_damping=hub_zeta), "air")["lag regressive"].real
    ratio = (interblade - none) / (hub - none)
    assert ratio == pytest.approx(4 * math.sin(math.pi / n_blades) ** 2, rel=0.03)


def test_peters_he_mean_hover_inflow_tends_to_momentum_theory():
    # Linear actuator-disk theory in axial flow (Johnson, *Helicopter Theory*, sec. 2.3; the
    # basis of the Peters-He axial-flow L): the induced inflow is local, lambda(r) =
    # Delta p(r) / (2 V), so its area mean is C_T / (2 V) whatever the loading. The Peters-He
    # model is a Galerkin projection whose first shape is constant, phi_1^0 = sqrt(3): with
    # that one shape, V alpha / L_11 = tau / 2, L_11 = int_0^1 Pbar_1^0(nu)^2 nu d nu = 3/4 and
    # tau = sqrt(3) / (2 pi) sum_i int L_i dr, so the mean inflow sqrt(3) alpha is exactly
    # (9/8) (sum_i int L_i dr / pi) / (2 V) (Peters & He 1995; module docstring of
    # rotorbody.aero.inflow.peters_he). The forcing is the circulatory lift L_i, as the paper
    # defines tau (its "Inflow Equations"), not the thrust: the lift is normal to the coned blade,
    # and its normal force loses the drag's share, so sum int L_i dr / (pi C_T) = 1 / cos(beta_0)
    # exactly without drag and 1.00544 with the baseline's (1.1311 = 9/8 x 1.00544). More
    # radial shapes approach the momentum mean.
    from rotorbody.aero.inflow.peters_he import shape_function

    r = np.linspace(0.0, 1.0, 4001)

    def mean_inflow_ratio(params):
        system = AeroelasticSystem(params, "clamped")
        trim = hover_trim(system)
        lam = sum(
            value * shape_function(m, n, r)
            for value, (m, n) in zip(
                trim.inflow_states[0], system.inflow.matrices.cos_states, strict=False
            )
            if m == 0
        )
        return system, trim, np.trapezoid(lam * 2.0 * r, r) / trim.uniform_inflow

    # no drag: lift / thrust is 1 / cos(beta_0); measured to 7e-15
    _, trim, ratio = mean_inflow_ratio(BASE.replace(drag_coefficient=0.0))
    assert ratio == pytest.approx(9.0 / 8.0 / math.cos(trim.q[0, 0]), rel=1e-11)
    # with drag: lift / thrust from the forcing itself, tau_1^0 / (sqrt(3) C_T / 2); 1.2e-14
    system, trim, ratio = mean_inflow_ratio(BASE)
    loads = system.loads(
        0.0, trim.q, trim.qd, trim.inflow_states, trim.controls, trim.uniform_inflow
    )
    lift_per_thrust = float(loads.tau_cos[0, 0]) / (math.sqrt(3.0) * trim.thrust_coefficient / 2)
    assert lift_per_thrust > 1.0 / math.cos(trim.q[0, 0])  # the drag's share of the normal force
    assert ratio == pytest.approx(9.0 / 8.0 * lift_per_thrust, rel=1e-11)
    ratios = [ratio] + [mean_inflow_ratio(BASE.replace(inflow_power=power))[2] for power in (2, 4)]
    assert ratios[0] > ratios[1] > ratios[2] > 1.0
    assert ratios[2] < 1.03  # measured 1.0261 (1.0471 with powers 2 and 3)


def test_pitch_lag_coupling_is_the_flap_moment_of_the_pitch_change():
    # Quasi-steady strip theory at zero pitch, inflow and rates (Johnson sec. 5.2): the flap
    # moment of pitch theta is gamma theta / 8 for a rigid blade with e = 0, and pitch-lag
    # coupling makes theta = K_pxi xi (lead angle): d M_beta / d xi = gamma K_pxi / 8. A
    # hingeless blade's lead angle is its tip lag deflection per length, so d Q_wj / d v_i =
    # gamma K_pxi int_0^1 phi_j r^2 / 2 dr = gamma K_pxi sum_k C_jk / (2 (k + 5)) for the shapes
    # phi_j = sum_k C_jk r^(k+2) (rotorbody.model.blades.ritz.modal_basis).
    from rotorbody.aero.strip_theory import Controls
    from rotorbody.model.blades.ritz import modal_basis

    coupling, h = 0.4, 1e-30
    for blade_model in ("rigid", "elastic"):
        p = BASE.replace(pitch_lag_coupling=coupling, flap_frequency=1.15, lag_frequency=0.7)
        # the eps2 and exact orderings share the derivatives at the zero state
        system = AeroelasticSystem(p, "clamped", blade_model=blade_model, inflow="uniform")
        names = system.structure.model.dof_names
        lag = [i for i, n in enumerate(names) if n in ("xi", "v_1")][0]
        q = np.zeros(system.n_dofs, dtype=complex)
        q[lag] = 1j * h
        zero = np.zeros(system.n_dofs)
        forces = system.loads(0.0, q, zero, np.zeros(0), Controls(), 0.0).generalized.imag / h
        if blade_model == "rigid":
            assert forces[0] == pytest.approx(p.lock_number * coupling / 8, rel=1e-12)
        else:
            c = np.array(modal_basis(system.structure.model.modes), dtype=float)
            k = np.arange(c.shape[1])
            expected = p.lock_number * coupling * (c @ (1.0 / (2.0 * (k + 5))))
            np.testing.assert_allclose(forces[: c.shape[0]], expected, rtol=1e-10)
        # without the coupling the lag coordinate does not load the flap at this state
        plain = AeroelasticSystem(
            p.replace(pitch_lag_coupling=0.0), "clamped", blade_model=blade_model, inflow="uniform"
        )
        loads = plain.loads(0.0, q, zero, np.zeros(0), Controls(), 0.0).generalized
        assert np.abs(loads.imag / h).max() < 1e-12


def test_pitch_lag_coupling_enters_the_hover_trim():
    # The hover trim holds the thrust: with pitch-lag coupling the aerodynamic pitch is
    # theta_0 + K_pxi xi_0, so the trimmed state is the uncoupled one and the collective is
    # lower by exactly K_pxi xi_0 (xi_0 < 0, the steady lag back from drag).
    plain = hover_trim(AeroelasticSystem(BASE, "ground", ordering="exact", inflow="uniform"))
    coupled = hover_trim(
        AeroelasticSystem(
            BASE.replace(pitch_lag_coupling=0.3), "ground", ordering="exact", inflow="uniform"
        )
    )
    xi0 = coupled.q[0, 1]
    assert xi0 < 0
    np.testing.assert_allclose(coupled.q, plain.q, atol=1e-11)
    assert coupled.controls.collective + 0.3 * xi0 == pytest.approx(
        plain.controls.collective, abs=1e-11
    )
