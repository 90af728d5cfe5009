"""Propulsive trim, periodic response and loads in forward flight.

References:
- Trim equilibrium (the trim's own conditions, checked on the converged state): mean rotor
  force = (-mu^2 f / 2, 0, C_T), mean c.g. moments zero; hover in flight equals the hover
  trim of tests/test_aerodynamics.py (two independent solvers: a steady Newton solve and
  periodic shooting).
- The collective's "power bucket" over advance ratio and the disk's forward tilt growing with
  the fuselage drag (Johnson, *Helicopter Theory*, 1980, secs. 5.3-5.4): qualitative.
- Autopilot (Peters, Kim & Chen, J. Guidance 7(5), 1984) and Newton shooting converge to the
  same periodic trim (the issue: to 1e-6).
- The paper's response claims ("Flap Response", "Lag Response", "Interblade Element Force",
  "Lag Moment Distribution"): in hover the element force is constant over azimuth; at
  mu = 0.2 the 1/rev lag root moment changes phase by about 180 deg between omega_h = 0.8
  and 1.2; for 0.8 <= omega_h <= 1.2 the lag moment near the attachment point exceeds the root
  lag moment.
- Blade equilibrium: the lag moment by force summation at the hinge equals the hinge spring
  and damper moment.
- Cyclic symmetry (the rotor unchanged by moving each blade one place on): shooting over
  1/Nb rev gives the trim of the whole revolution; each blade's samples are the next blade's
  shifted by 1/Nb rev.
"""

import math

import numpy as np
import pytest

from rotorbody.aero.aeroelastic_system import AeroelasticSystem
from rotorbody.loads import (
    bending_moments,
    lag_moment_distribution,
    root_loads,
    section_moments,
)
from rotorbody.model.params import RotorBodyParameters
from rotorbody.stability.perturbation import linearize
from rotorbody.trim.autopilot import autopilot_trim
from rotorbody.trim.propulsive import hover_trim, propulsive_trim
from rotorbody.trim.state import trim_flow

STEPS = 24


@pytest.fixture(scope="module")
def sweep():
    return {
        mu: propulsive_trim(RotorBodyParameters(advance_ratio=mu), steps=STEPS)
        for mu in (0.0, 0.1, 0.2, 0.3, 0.4)
    }


def test_trim_converges_from_hover_to_mu_0_4(sweep):
    for mu, trim in sweep.items():
        assert trim.history[-1] < 1e-9, mu
        goal = np.array([-0.5 * mu**2 * trim.params.fuselage_drag, 0.0, trim.thrust_coefficient])
        np.testing.assert_allclose(trim.force, goal, atol=1e-9)
    collective = [sweep[mu].controls.collective for mu in sweep]
    tilt = [sweep[mu].attitude[0] for mu in sweep]
    assert collective[2] < collective[0] and collective[4] > collective[2]  # the bucket
    assert np.all(np.diff(tilt) > 0)  # the disk tilts forward as the drag grows


@pytest.mark.parametrize(
    ("n_blades", "advance_ratio", "condition"),
    [(3, 0.3, "air"), (4, 0.2, "air"), (4, 0.1, "clamped"), (6, 0.2, "air")],
)
def test_one_nb_th_of_a_revolution_gives_the_revolutions_trim(n_blades, advance_ratio, condition):
    params = RotorBodyParameters(n_blades=n_blades, advance_ratio=advance_ratio)
    fast = propulsive_trim(params, condition)
    full = propulsive_trim(params, condition, symmetry=False)
    scale = max(1.0, float(np.abs(full.q).max()))
    np.testing.assert_allclose(fast.q, full.q, rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(fast.qd, full.qd, rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(fast.inflow_states, full.inflow_states, rtol=0, atol=1e-10)
    np.testing.assert_allclose(fast.force, full.force, rtol=0, atol=1e-12)
    for a, b in [
        (fast.controls.collective, full.controls.collective),
        (fast.controls.cos_cyclic, full.controls.cos_cyclic),
        (fast.controls.sin_cyclic, full.controls.sin_cyclic),
        *zip(fast.attitude, full.attitude, strict=True),
    ]:
        assert a == pytest.approx(b, abs=1e-10)
    # the symmetry itself, in the full revolution's own samples: blade 2 lags blade 1 by 1/Nb
    nd, shift = len(full.blade_coordinates), full.q.shape[0] // n_blades
    np.testing.assert_allclose(
        np.roll(full.q[:, :nd], -shift, axis=0), full.q[:, nd : 2 * nd], atol=1e-9
    )


def test_hover_in_flight_equals_the_hover_trim(sweep):
    hover = hover_trim(AeroelasticSystem(RotorBodyParameters(), "clamped"))
    trim = sweep[0.0]
    assert trim.controls.collective == pytest.approx(hover.controls.collective, abs=1e-9)
    assert abs(trim.controls.cos_cyclic) < 1e-9 and abs(trim.controls.sin_cyclic) < 1e-9
    np.testing.assert_allclose(
        trim.q[:, :6], np.broadcast_to(hover.q[0, :6], (STEPS, 6)), atol=1e-9
    )


def test_autopilot_and_newton_reach_the_same_trim():
    # the autopilot's transient decays at the lag mode's rate: with 4 % lag damping it takes
    # about 100 revolutions instead of 220 at Table 1's 0.5 % (the same agreement, 3e-9)
    p = RotorBodyParameters(advance_ratio=0.2, lag_damping=0.04)
    newton = propulsive_trim(p, steps=24)
    autopilot = autopilot_trim(p, steps=24, tol=1e-7)
    print(f"autopilot: {len(autopilot.history)} revolutions; Newton: {len(newton.history)} steps")
    a, b = autopilot.controls, newton.controls
    for x, y in ((a.collective, b.collective), (a.cos_cyclic, b.cos_cyclic)):
        assert x == pytest.approx(y, abs=1e-6)
    assert a.sin_cyclic == pytest.approx(b.sin_cyclic, abs=1e-6)
    np.testing.assert_allclose(autopilot.attitude, newton.attitude, atol=1e-6)
    np.testing.assert_allclose(autopilot.q, newton.q, atol=1e-6)


def test_hover_element_force_is_constant_over_azimuth():
    trim = propulsive_trim(RotorBodyParameters(interblade_stiffness=0.5), steps=STEPS)
    force = root_loads(trim).interblade_force
    assert abs(force.mean()) > 1e-6  # the coned blades compress the element
    assert np.ptp(force) < 1e-9 * abs(force.mean()) + 1e-14


@pytest.fixture(scope="module")
def stiff():
    out = {}
    for omega_h in (0.8, 1.2):
        p = RotorBodyParameters(advance_ratio=0.2, interblade_stiffness=omega_h)
        out[omega_h] = propulsive_trim(p, steps=STEPS)
    return out


def test_lag_one_per_rev_changes_phase_across_the_regressive_resonance(stiff):
    phases = {}
    for omega_h, trim in stiff.items():
        lag = root_loads(trim).lag_root_moment
        phases[omega_h] = np.angle(np.fft.fft(lag)[1])
    change = abs(math.degrees(phases[1.2] - phases[0.8])) % 360
    change = min(change, 360 - change)
    print(f"1/rev lag root moment phase change between omega_h 0.8 and 1.2: {change:.1f} deg")
    assert 150 < change <= 180


def test_lag_moment_near_the_attachment_exceeds_the_root(stiff):
    h = RotorBodyParameters().interblade_attachment
    for omega_h, trim in stiff.items():
        moments = lag_moment_distribution(trim, np.array([0.0, h]))
        ratio = np.abs(moments[:, 1]).max() / np.abs(moments[:, 0]).max()
        print(f"omega_h {omega_h}: max lag moment at the pins / at the root = {ratio:.2f}")
        assert ratio > 1.1


@pytest.mark.parametrize("inflow", ["peters-he", "uniform"])
def test_hinge_moments_by_force_summation_about_their_axes_in_hover(inflow):
    # the blade turns R_z(xi) R_y(-beta): the lag hinge's axis is the shaft, the root
    # section's normal tilted by beta (rotorbody.loads). In hover (no reverse flow) the
    # moment of the outboard loads about the shaft is the lag spring's K xi, and the flap
    # moment the flap spring's, to round-off: measured 2.4e-12 and 1.6e-13 of the largest at
    # 24 steps, 2.5e-11 and 5.1e-13 at 48; the normal component alone is the hinge moment
    # over cos(beta_0), 0.37 % more (the gap the issue found by force summation); with either
    # inflow model (the section chain is the system's: the loads take any)
    p = RotorBodyParameters(drag_coefficient=0.0)
    trim = propulsive_trim(p, steps=STEPS, ordering="exact", span_points=24, inflow=inflow)
    moment, axes = section_moments(trim, np.array([0.0]), span_points=24)
    moment, span, normal = moment[:, 0], axes[:, 0, :, 0], axes[:, 0, :, 2]
    loads = root_loads(trim)
    beta = loads.flap_angle[:, 0]
    shaft = np.sin(beta)[:, None] * span + np.cos(beta)[:, None] * normal
    lag = loads.lag_root_moment
    about_shaft = np.sum(moment * shaft, axis=-1)
    assert np.abs(about_shaft - lag).max() < 1e-10 * np.abs(lag).max()
    about_normal = np.sum(moment * normal, axis=-1)
    assert np.abs(about_normal * np.cos(beta) - lag).max() < 1e-10 * np.abs(lag).max()
    assert np.abs(np.sum(moment * span, axis=-1)).max() < 1e-10 * np.abs(lag).max()  # no torsion
    assert abs(np.mean(about_normal / lag) - 1.0 / np.cos(beta.mean())) < 1e-9
    flap, _ = bending_moments(trim, np.array([0.0]), span_points=24)
    root = loads.flap_root_moment
    assert np.abs(flap[:, 0] - root).max() < 1e-10 * np.abs(root).max()


def test_force_summation_at_the_hinge_is_the_hinge_moment():
    # in forward flight the lag moments by force summation, about the shaft or the normal,
    # differ from the hinge's by 0.3-0.4 % of the largest at mu 0.2 (measured 3.9e-3 about
    # the shaft, 3.6e-3 about the normal, at 24 steps and 24 span points); the gap grows
    # with mu (1.8e-4 at mu 0.02, 9.9e-3 at 0.3, no drag, 48 steps and span points), falls
    # 1.6-2x from 24 to 48 span points and not with steps (8.8e-3, 8.7e-3 at 48, 96 steps):
    # a spanwise quadrature error, probably the reverse-flow kink in the section loads, not
    # the axes (the hover test above); docs/flight.md, "Moments and their axes"
    p = RotorBodyParameters(advance_ratio=0.2, interblade_stiffness=1.0)
    trim = propulsive_trim(p, steps=STEPS, ordering="exact", span_points=24)
    root = root_loads(trim).lag_root_moment
    summed = lag_moment_distribution(trim, np.array([0.0]), span_points=24)[:, 0]
    assert np.abs(summed - root).max() < 0.01 * np.abs(root).max()
    # the flap moment likewise (flap spring K_beta beta, positive up)
    flap = root_loads(trim).flap_root_moment
    summed_flap = bending_moments(trim, np.array([0.0]), span_points=24)[0][:, 0]
    assert np.abs(summed_flap - flap).max() < 0.01 * np.abs(flap).max()


def test_loads_converge_with_span_points_and_steps():
    p = RotorBodyParameters(advance_ratio=0.2, interblade_stiffness=1.0)

    def one_per_rev(**kwargs):
        lag = root_loads(propulsive_trim(p, **kwargs)).lag_root_moment
        return abs(np.fft.fft(lag)[1]) * 2 / lag.size

    span = [one_per_rev(steps=24, span_points=n) for n in (4, 8, 16)]
    steps = [one_per_rev(steps=n, span_points=8) for n in (24, 48)]
    print(f"1/rev lag root moment: span 4/8/16 {span}; steps 24/48 {steps}")
    assert abs(span[1] - span[2]) < 0.5 * abs(span[0] - span[2])
    assert abs(span[1] - span[2]) < 1e-2 * span[2]
    assert abs(steps[0] - steps[1]) < 1e-3 * steps[1]


def test_floquet_about_the_periodic_trim(sweep):
    # Hover in flight: the periodic trim is constant in the rotating frame, so the Floquet
    # analysis about it equals the MBC analysis about the hover trim (tests/test_aerodynamics).
    from rotorbody.stability.aeroelastic_modes import hover_modes, trim_floquet_modes

    system = AeroelasticSystem(RotorBodyParameters(), "air")
    mbc = hover_modes(system, hover_trim(system))
    floquet = trim_floquet_modes(system, sweep[0.0])
    a = np.sort_complex(np.array([m.eigenvalue for m in mbc.modes]))
    b = np.sort_complex(np.array([m.eigenvalue for m in floquet.modes]))
    np.testing.assert_allclose(a, b, atol=1e-7)
    # Forward flight: the lag regressive damping with the default steps (half the trim's)
    # against 8 times as many.
    forward = AeroelasticSystem(RotorBodyParameters(advance_ratio=0.2), "air")
    coarse = trim_floquet_modes(forward, sweep[0.2])["lag regressive"]
    fine = trim_floquet_modes(forward, sweep[0.2], steps=4 * STEPS)["lag regressive"]
    print(f"mu 0.2 lag regressive: {coarse.eigenvalue:.6f} (default), {fine.eigenvalue:.6f} (fine)")
    assert fine.real < 0 and abs(coarse.real - fine.real) < 0.01 * abs(fine.real)
    assert abs(coarse.frequency - fine.frequency) < 1e-4


def _plain_linearization(system, trim, tau):
    """The aerodynamic Jacobian by one complex step per coordinate through loads() (no
    colouring, kinematics recomputed for every perturbation): the reference."""
    n, ns, step = system.n_dofs, system.n_inflow, 1e-30
    lam = trim_flow(trim).uniform_inflow
    q0, qd0, _, s0 = trim.state_at(tau)
    kick = 1j * step * np.eye(2 * n + ns)
    a = system.loads(
        tau[:, None],
        q0[:, None] + kick[:, :n],
        qd0[:, None] + kick[:, n : 2 * n],
        s0[:, None] + kick[:, 2 * n :],
        trim.controls,
        lam,
    )
    return (
        np.swapaxes(a.generalized.imag, -1, -2) / step,
        np.swapaxes(a.tau_cos.imag, -1, -2) / step,
    )


@pytest.mark.parametrize("case", ["forward", "hub", "uniform"])
def test_coloured_linearization_equals_the_plain_complex_step(sweep, case):
    # rotorbody.stability.perturbation.linearize perturbs coordinate d of every blade at once and
    # reuses the trim state's kinematics for the rate and inflow perturbations; it must reproduce
    # the straightforward complex step (Squire & Trapp, SIAM Rev. 40, 1998) to round-off.
    p = RotorBodyParameters(advance_ratio=0.2, interblade_mass=0.01)
    if case == "forward":
        system = AeroelasticSystem(p, "air")
        trim = propulsive_trim(p, steps=12)
    else:
        inflow = "uniform" if case == "uniform" else "peters-he"
        condition = "hub" if case == "hub" else "ground"
        system = AeroelasticSystem(p.replace(advance_ratio=0.0), condition, inflow=inflow)
        trim = hover_trim(system)
    tau = np.array([0.0, 0.7, 2.9])
    lin, coupling, inflow_rows = linearize(system, trim, tau)
    structural = system.structure.linearize(tau, *trim.state_at(tau)[:3])
    jac, dtau_c = _plain_linearization(system, trim, tau)
    n = system.n_dofs
    scale = np.abs(jac).max()
    np.testing.assert_allclose(
        structural.damping - lin.damping, jac[..., n : 2 * n], atol=1e-12 * scale
    )
    np.testing.assert_allclose(
        structural.stiffness - lin.stiffness, jac[..., :n], atol=1e-12 * scale
    )
    np.testing.assert_allclose(-coupling, jac[..., 2 * n :], atol=1e-12 * scale)
    if system.n_inflow:  # the thrust row of the inflow equations: V L^-1 s - tau_c / 2
        expected = -dtau_c[:, 0] / 2
        nc = system.inflow.n_cos
        expected[:, 2 * n : 2 * n + nc] += trim_flow(trim).damping_cos[0]
        np.testing.assert_allclose(inflow_rows[:, 0], expected, atol=1e-12 * scale)


def test_damping_converges_with_inflow_states():
    # Peters-He truncation 1, 2, 3 (3, 6, 10 states), ground contact in hover (the paper's
    # ground-resonance case at omega_h = 0): the lag regressive damping settles.
    from rotorbody.analysis import modes

    values = [
        modes(RotorBodyParameters(inflow_power=k), "ground")["lag regressive"].real
        for k in (1, 2, 3)
    ]
    print(f"lag regressive real part with 3, 6, 10 inflow states: {values}")
    assert abs(values[2] - values[1]) < abs(values[1] - values[0])
    assert all(v > 0 for v in values)  # unstable for every truncation (the paper's claim)


def test_loads_of_a_trim_with_a_blade_model_argument():
    # a trim computed with blade_model= (not the parameter) carries the model in its
    # parameters, so its loads are rebuilt with the same blade
    trim = propulsive_trim(
        RotorBodyParameters(advance_ratio=0.2), steps=24, blade_model="elastic-hinged"
    )
    assert trim.params.blade_model == "elastic-hinged"
    loads = root_loads(trim)
    assert loads.flap_angle.shape == (24, 3) and np.all(np.isfinite(loads.flap_root_moment))


def test_the_autopilot_is_refused_outside_forward_flight():
    # the autopilot trims the propulsive problem (condition air) only: asked for the hover
    # equilibrium of another condition it is refused, not silently replaced by Newton
    from rotorbody.analysis import trim

    with pytest.raises(ValueError, match="method='autopilot' is for the propulsive trim"):
        trim(RotorBodyParameters(), "ground", method="autopilot")
