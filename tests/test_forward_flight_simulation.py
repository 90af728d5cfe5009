"""The time simulation in forward flight, against the Floquet analysis and closed forms.

In forward flight the inboard sections of the retreating blades are in reverse flow, and where
a section's U_T changes sign its lead force jumps (rotorbody/aero/strip_theory.py). The
simulation holds each section's side through its steps and switches it where U_T crosses
zero (rotorbody/numerics/switching.py). Checked here:

* the switches: two a revolution for every blade's quadrature point inside the reverse-flow
  circle r < mu (a section at r meets U_T = r + mu sin psi = 0 twice a revolution; the lag
  angle only moves the azimuths);
* the march converges with its tolerance;
* the monodromy of the simulation (central differences over one revolution) against the
  Floquet analysis about the same propulsive trim. With the crossings held at the
  undisturbed run's times it is the linearisation with each section's sign that of the trim
  (``saltation=False``), and the multipliers agree to the trim's discretisation. With the
  crossings located, as the simulation marches, each jump adds its saltation matrix
  S = I + (f+ - f-) grad(g)^T / (grad(g) . f- + dg/dt) (Aizerman & Gantmacher, "Stability of
  periodic motions", J. Appl. Math. Mech. 22, 1958; Leine & Nijmeijer, *Dynamics and
  Bifurcations of Non-Smooth Mechanical Systems*, 2004, sec. 7.3), which the Floquet analysis
  takes in at the trim's own crossings (rotorbody/stability/saltation.py).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import rotorbody as rb
from rotorbody.dynamics.equations import simulation_equations
from rotorbody.dynamics.simulation import Disturbance, simulate
from rotorbody.model.params import RotorBodyParameters
from rotorbody.numerics.switching import march_switched, mode_of
from rotorbody.stability.aeroelastic_modes import trim_floquet_modes
from rotorbody.stability.saltation import reverse_flow_jumps
from rotorbody.trim.propulsive import propulsive_trim
from rotorbody.trim.state import system_of

FLIGHT = RotorBodyParameters(advance_ratio=0.2)
PERIOD = 2.0 * np.pi
RTOL, ATOL = 1e-11, 1e-14  # of every march of the monodromies
STEP = 1e-5  # the central differences' perturbation of each state


@pytest.mark.parametrize("advance_ratio", [0.2, 0.3])
def test_reverse_flow_switches_twice_a_revolution_at_each_inboard_section(advance_ratio):
    p = FLIGHT.replace(advance_ratio=advance_ratio)
    trim = rb.analysis.trim(p, "air", ordering="exact")
    history = simulate(
        p, "air", Disturbance(lag=1e-3), 2, samples_per_rev=8, rtol=1e-8, atol=1e-10, trim=trim
    )
    radius = system_of(trim).quadrature.radius  # 0.020, 0.102, 0.237, 0.408, ...
    expected = 2 * 2 * p.n_blades * int(np.sum(radius < advance_ratio))  # 2 rev: 24, 36
    assert history.settings["reverse_flow_switches"] == expected


def test_near_the_reverse_flow_circle_s_edge_every_crossing_is_switched():
    # mu = 0.2386, just past the Gauss point at r = 0.2372: that section dips into reverse
    # flow for about 0.2 rad, shorter than the pair's steps, so the steps' ends alone missed
    # 6 of the 18 crossings at rtol 1e-10 (and 4 at mu = 0.239, breaking the blades'
    # symmetry). The switches against U_T's sign changes along the history at 4000 samples
    p = FLIGHT.replace(advance_ratio=0.2386)
    trim = rb.analysis.trim(p, "air", ordering="exact")
    history = simulate(p, "air", Disturbance(lag=1e-3), 1, samples_per_rev=4000, trim=trim)
    eq = simulation_equations(p, "air", "exact", trim)
    states = np.concatenate([history.q, history.qd, history.inflow_states], axis=1).T
    u_t = eq.surfaces(2 * np.pi * history.time, states)  # (sections, samples)
    changes = int(np.sum(np.sign(u_t[:, 1:]) != np.sign(u_t[:, :-1])))
    assert history.settings["reverse_flow_switches"] == changes == 18


def test_the_forward_flight_march_converges_with_its_tolerance():
    # 3 rev from a lag disturbance of 1e-3: the states at rtol 1e-10 and 1e-8 against 1e-12.
    # Measured 3.8e-11 and 1.8e-9 (the pair's order kept through the jumps)
    trim = rb.analysis.trim(FLIGHT, "air", ordering="exact")
    runs = {
        rtol: simulate(
            FLIGHT,
            "air",
            Disturbance(lag=1e-3),
            3,
            samples_per_rev=16,
            rtol=rtol,
            atol=rtol * 1e-2,
            trim=trim,
        )  # fmt: skip
        for rtol in (1e-12, 1e-10, 1e-8)
    }
    states = {r: np.concatenate([h.q, h.qd, h.inflow_states], axis=1) for r, h in runs.items()}
    assert np.abs(states[1e-10] - states[1e-12]).max() < 5e-11
    assert np.abs(states[1e-8] - states[1e-12]).max() < 5e-9


def _central(march, start):
    """The monodromy by central differences of ``march`` (state -> state one period on)."""
    n = start.size
    out = np.empty((n, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = STEP
        out[:, j] = (march(start + e) - march(start - e)) / (2 * STEP)
    return out


def _saltation(equations, t, x, before, after):
    """S = I + (f+ - f-) grad(g)^T / (grad(g) . f- + dg/dt) of the one surface that switched."""
    (i,) = np.flatnonzero(after != before)
    g = lambda s, y: equations.surfaces(s, y)[i]  # noqa: E731
    h = 1e-7
    eye = np.eye(x.size)
    grad = np.array([(g(t, x + h * e) - g(t, x - h * e)) / (2 * h) for e in eye])
    rate = (g(t + h, x) - g(t - h, x)) / (2 * h)
    before_rate = equations.rhs(t, x, before)
    jump = equations.rhs(t, x, after) - before_rate
    return eye + np.outer(jump, grad) / (grad @ before_rate + rate)


@pytest.fixture(scope="module")
def monodromies():
    """The trim (96 steps a rev) and its Floquet modes (48 Magnus steps) without and with the
    saltation; the simulation's monodromy with the crossings located, and the product over
    the undisturbed run's segments of their held-mode transition matrices without and with
    the saltation at each crossing."""
    trim = propulsive_trim(FLIGHT, "air", steps=96, ordering="exact")
    floquet = {
        salted: trim_floquet_modes(system_of(trim), trim, steps=48, saltation=salted)
        for salted in (False, True)
    }
    eq = simulation_equations(FLIGHT, "air", "exact", trim)
    run = march_switched(eq.rhs, eq.surfaces, (0, PERIOD), eq.start, [PERIOD], 1e-12, 1e-15)
    times = [0.0, *(t for t, _ in run.crossings), PERIOD]
    modes = [mode_of(eq.surfaces(0.0, eq.start)), *(m for _, m in run.crossings)]

    def held(x, a, b, mode):
        rhs = lambda s, y: eq.rhs(s, y, mode)  # noqa: E731
        sol = solve_ivp(rhs, (a, b), x, "DOP853", rtol=RTOL, atol=ATOL)
        return sol.y[:, -1]

    x, plain, salted = eq.start, np.eye(eq.start.size), np.eye(eq.start.size)
    for k, mode in enumerate(modes):
        a, b = times[k], times[k + 1]
        step = _central(lambda y, a=a, b=b, m=mode: held(y, a, b, m), x)
        x = held(x, a, b, mode)
        plain, salted = step @ plain, step @ salted
        if k + 1 < len(modes):
            salted = _saltation(eq, b, x, mode, modes[k + 1]) @ salted
    located = _central(
        lambda y: march_switched(eq.rhs, eq.surfaces, (0, PERIOD), y, [PERIOD], RTOL, ATOL).end,
        eq.start,
    )
    return floquet, located, plain, salted, len(run.crossings)


def _multipliers(matrix):
    return np.linalg.eigvals(matrix)


def _worst_by_kind(modes, monodromy):
    """Each kind's largest distance from a Floquet multiplier exp(s T) to the nearest of the
    monodromy's."""
    multipliers, worst = _multipliers(monodromy), {}
    for mode in modes.modes:
        kind = mode.label.split()[0]
        error = np.min(np.abs(multipliers - np.exp(mode.eigenvalue * PERIOD)))
        worst[kind] = max(worst.get(kind, 0.0), float(error))
    return worst


def test_with_its_crossings_held_the_simulation_has_the_held_floquet_multipliers(monodromies):
    # each Floquet multiplier without the saltation against the nearest of the held
    # monodromy's. Measured: flap 2.7e-6, lag 5.8e-6, body 7.3e-5, inflow 5.3e-7 (the trim's
    # 96 steps and the Floquet analysis's 48: at 24 and 12 the body's are 1.5e-4 and 1.9e-4)
    floquet, _, held, _, crossings = monodromies
    assert crossings == 12
    tolerance = {"flap": 5e-6, "lag": 1e-5, "body": 1e-4, "inflow": 1e-6}
    for kind, error in _worst_by_kind(floquet[False], held).items():
        assert error < tolerance[kind], (kind, error)


def test_the_floquet_analysis_has_the_multipliers_of_the_located_crossings(monodromies):
    # the Floquet analysis with the saltation of the trim's 12 crossings against the
    # simulation's monodromy with its crossings located. Measured: lag 6.0e-6 (2.1e-4 without
    # the saltation), inflow 1.7e-6, flap 1.9e-5 and body 8.6e-5. The flap's and the body's
    # are the trim's distance from the simulated orbit: the air trim is not a periodic orbit
    # of the free body's equations (it holds the body's mean attitude), and they do not fall
    # with finer trims (192 steps: flap 2.7e-5); the clamped rotor's below is one
    floquet, located, _, _, _ = monodromies
    tolerance = {"flap": 4e-5, "lag": 1e-5, "body": 1.5e-4, "inflow": 4e-6}
    for kind, error in _worst_by_kind(floquet[True], located).items():
        assert error < tolerance[kind], (kind, error)
    assert _worst_by_kind(floquet[False], located)["lag"] > 1e-4  # what the saltation adds


def test_the_reverse_flow_saltation_matrices_against_the_simulation_s_equations():
    # the saltation matrices of the trim's crossings (rotorbody/stability/saltation.py: the
    # accelerations with each side held, grad(U_T) by a complex step) against the same
    # formula from the simulation's right-hand side and switching surfaces by central
    # differences at the trim's state: measured within 6.9e-13 (the differences' error), on
    # jumps S - I of 2.4e-6 to 1.8e-4
    trim = propulsive_trim(FLIGHT, "air", steps=96, ordering="exact")
    jumps = reverse_flow_jumps(system_of(trim), trim)
    eq = simulation_equations(FLIGHT, "air", "exact", trim)
    assert jumps.times.size == 12 and np.all(np.diff(jumps.times) > 0)
    assert np.array_equal(jumps.entering, np.tile([True, False], 6))
    for t, section, matrix in zip(jumps.times, jumps.sections, jumps.matrices, strict=True):
        q, qd, _, s = trim.state_at(np.array([t]))
        x = np.concatenate([q[0], qd[0], s[0]])
        assert abs(eq.surfaces(t, x)[section]) < 1e-12  # on the boundary
        before = mode_of(eq.surfaces(t - 1e-9, x))
        after = before.copy()
        after[section] *= -1.0
        reference = _saltation(eq, t, x, before, after)
        assert np.abs(reference - matrix).max() < 5e-12
        assert np.abs(matrix - np.eye(x.size)).max() > 1e-6


def test_on_the_clamped_rotor_s_periodic_orbit_the_floquet_multipliers_are_the_located_ones():
    # The clamped rotor's propulsive trim is a periodic orbit of the simulated equations (it
    # returns within 4.7e-6 after one revolution, the trim's 96 steps' error), so the
    # Floquet analysis with the saltation has the located monodromy's multipliers to the
    # trim's discretisation: measured lag 2.2e-8 (2.2e-4 without the saltation), flap 2.2e-7,
    # inflow 9.2e-9
    p = FLIGHT
    trim = propulsive_trim(p, "clamped", steps=96, ordering="exact")
    eq = simulation_equations(p, "clamped", "exact", trim)

    def march(y):
        return march_switched(eq.rhs, eq.surfaces, (0, PERIOD), y, [PERIOD], RTOL, ATOL).end

    located = _central(march, eq.start)
    salted, held = (
        trim_floquet_modes(system_of(trim), trim, steps=48, saltation=salted)
        for salted in (True, False)
    )
    tolerance = {"flap": 1e-6, "lag": 1e-7, "inflow": 5e-8}
    for kind, error in _worst_by_kind(salted, located).items():
        assert error < tolerance[kind], (kind, error)
    assert _worst_by_kind(held, located)["lag"] > 1e-4


def test_located_crossings_add_the_saltation_of_each_jump(monodromies):
    # the simulation's monodromy (crossings located) is the held segments' product with the
    # saltation matrices: measured 2.0e-9 apart (the central differences' and the marches'
    # error; 7.8e-9 when each restart took a fresh first step), the multipliers 3.0e-9.
    # Without the saltation 8.4e-4 apart, multipliers 2.1e-4: what a linearisation with each
    # section's sign held leaves out (at mu = 0.2 it moves the lag regressive damping by
    # 0.3 %, -0.004537 to -0.004550 per Omega t)
    _, located, held, salted, _ = monodromies
    assert np.abs(located - salted).max() < 5e-9
    with_jumps, without = _multipliers(located), _multipliers(held)
    assert max(np.min(np.abs(with_jumps - v)) for v in _multipliers(salted)) < 1e-8
    assert max(np.min(np.abs(with_jumps - v)) for v in without) > 1e-4  # the jumps' effect


def _both_models(advance_ratio):
    """2 rev from the clamped propulsive trim (exact, uniform inflow held), blade 1 lagged by
    0.01 rad: the analytic simulation (rtol 1e-11) and Exudyn's rotor with the shared sectional
    aerodynamics (the trapezoidal rule at 192, 384 and 768 steps a rev), the second revolution
    at 96 samples, flap angles then lag angles of the three blades."""
    from dataclasses import replace

    from rotorbody.compare import flight_inputs
    from rotorbody.multibody.flight import simulate_flight

    p = FLIGHT.replace(advance_ratio=advance_ratio)
    trim = propulsive_trim(p, "clamped", ordering="exact", inflow="uniform")
    release = Disturbance(lag=0.01)
    history = simulate(
        p, "clamped", release, 2, samples_per_rev=96, rtol=1e-11, atol=1e-13, trim=trim
    )
    analytic = history.q[96:192]
    analytic = np.concatenate([analytic[:, 0::2], analytic[:, 1::2]], axis=1)
    inflow = trim.uniform_inflow
    inputs = replace(
        flight_inputs(trim),
        inflow=lambda tau, radius, az: np.full((az.size, radius.size), inflow),
    )
    q0, qd0 = trim.q[0, : 2 * p.n_blades].copy(), trim.qd[0, : 2 * p.n_blades]
    q0[1] += release.lag
    multibody = {}
    for steps in (192, 384, 768):
        r = simulate_flight(p, inputs, q0, qd0, revolutions=2, steps_per_rev=steps)
        multibody[steps] = np.concatenate(
            [r.flap_angle[:: steps // 96], r.lag_angle[:: steps // 96]], axis=1
        )
    return history.settings["reverse_flow_switches"], analytic, multibody


@pytest.mark.multibody
def test_both_models_transients_agree_in_forward_flight_without_reverse_flow():
    # mu = 0.01: every Gauss point outside the reverse-flow circle (no switch). Exudyn's
    # error falls as h^2 (measured flap 1.1e-7, 2.7e-8, 6.7e-9; lag 4.6e-7, 1.2e-7, 2.9e-8) and
    # its Richardson extrapolation from 384 and 768 steps is within 6.0e-12 (flap) and 1.8e-10
    # (lag) of the analytic simulation, on a lag response of 1e-2
    switches, analytic, multibody = _both_models(0.01)
    assert switches == 0
    errors = [np.abs(multibody[s] - analytic).max() for s in (192, 384, 768)]
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.05)
    assert errors[1] / errors[2] == pytest.approx(4.0, rel=0.05)
    extrapolated = (4.0 * multibody[768] - multibody[384]) / 3.0
    assert np.abs(extrapolated - analytic)[:, :3].max() < 2e-11
    assert np.abs(extrapolated - analytic)[:, 3:].max() < 5e-10


@pytest.mark.multibody
def test_both_models_transients_agree_in_forward_flight_through_reverse_flow():
    # mu = 0.2, 24 switches in 2 rev. The flap still converges as h^2: observed orders
    # log2(e_h / e_h/2) 1.97 and 1.92 (errors 9.9e-6, 2.5e-6, 6.7e-7), Richardson within
    # 6.6e-8. The lag converges at first order: 5.9e-6, 2.7e-6, 1.5e-6, orders 1.12 and
    # 0.88. Exudyn's trapezoidal rule steps over the lead force's jumps, which fall anywhere
    # inside its steps, while the analytic march locates them: a jump inside a step costs a
    # one-step method an order, and the lead force acts on the lag
    switches, analytic, multibody = _both_models(0.2)
    assert switches == 24
    extrapolated = (4.0 * multibody[768] - multibody[384]) / 3.0
    assert np.abs(extrapolated - analytic)[:, :3].max() < 1.5e-7
    flap = [np.abs(multibody[s] - analytic)[:, :3].max() for s in (192, 384, 768)]
    lag = [np.abs(multibody[s] - analytic)[:, 3:].max() for s in (192, 384, 768)]
    assert lag[2] < 2e-6
    flap_orders, lag_orders = (np.log2(np.array(e[:-1]) / np.array(e[1:])) for e in (flap, lag))
    assert np.all(flap_orders > 1.85)  # second order where the jumps barely act
    assert np.all(np.abs(lag_orders - 1.0) < 0.2)  # first order: one lost to the jumps


def test_a_dip_into_reverse_flow_between_u_t_s_samples_is_found():
    # mu = 0.238225 (the default ordering's trim): the third Gauss point (r = 0.2372) dips into
    # reverse flow by about 6e-7 of U_T for about 0.005 rad, a seventh of the 2-degree spacing
    # of U_T's samples (rotorbody/stability/saltation.py): the parabola through the sampled
    # minimum finds it. Its crossings against U_T's sign changes along the trim at 40000
    # samples (found down to a depth of 1.9e-8 at mu = 0.23822438, measured)
    from rotorbody.trim.state import trim_flow

    p = FLIGHT.replace(advance_ratio=0.238225)
    trim = rb.analysis.trim(p, "air")
    system = system_of(trim)
    grid = 2 * np.pi * np.arange(40001) / 40000
    q, qd, _, s = trim.state_at(grid)
    u_t = system.tangential_velocity(grid, q, qd, s, trim.controls, trim_flow(trim).uniform_inflow)
    u_t = u_t.reshape(grid.size, -1)
    changes = int(np.sum(np.sign(u_t[1:]) != np.sign(u_t[:-1])))
    jumps = reverse_flow_jumps(system, trim)
    assert changes == jumps.times.size == 18
    shallow = np.min(np.abs(u_t.min(axis=0)[u_t.min(axis=0) < 0]))
    assert shallow < 2e-6  # the dip is shallow: its depth, measured 6e-7


@pytest.mark.multibody
def test_both_models_with_the_body_free_in_forward_flight_through_a_gust():
    # 2 rev from the free propulsive trim at mu = 0.01 (exact, uniform inflow held, no section
    # in reverse flow), blade 1 lagged by 0.01 rad and a gust of 0.005 up the shaft from 1.0 to
    # 1.5 rev: the analytic simulation (rtol 1e-11) and Exudyn's whole tree in the air
    # (rotorbody.multibody.flight.simulate_free_flight) with the shared sectional
    # aerodynamics and the inflow lambda - w_g, at 192, 384 and 768 steps a rev. Exudyn's
    # error falls as h^2 (measured 1.2e-6, 2.9e-7, 7.3e-8) and its Richardson extrapolation
    # is within 1.2e-10 of the analytic simulation in the blades' angles, 2.7e-12 in the
    # body's pitch and 1.0e-10 in its roll; the gust moves the flap by 4.4e-3 rad
    from rotorbody.compare import flight_inputs
    from rotorbody.multibody.flight import simulate_free_flight

    p = FLIGHT.replace(advance_ratio=0.01)
    trim = propulsive_trim(p, "air", ordering="exact", inflow="uniform")
    disturbance = Disturbance(lag=0.01, gust_velocity=0.005, gust_start=1.0, gust_duration=0.5)
    history = simulate(
        p, "air", disturbance, 2, samples_per_rev=96, rtol=1e-11, atol=1e-13, trim=trim
    )
    inputs = flight_inputs(trim, disturbance.gust(), free_body=True)
    q0 = trim.q[0].copy()
    q0[1] += 0.01
    multibody = {
        steps: simulate_free_flight(p, inputs, q0, trim.qd[0], 2, steps_per_rev=steps).rotating[
            :: steps // 96
        ]
        for steps in (192, 384, 768)
    }
    assert history.coordinate_names[-2:] == ("alpha_p", "alpha_r")
    errors = [np.abs(multibody[s] - history.q).max() for s in (192, 384, 768)]
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.05)
    assert errors[1] / errors[2] == pytest.approx(4.0, rel=0.05)
    extrapolated = (4.0 * multibody[768] - multibody[384]) / 3.0
    assert np.abs(extrapolated - history.q).max() < 3e-10
    without = simulate(
        p, "air", Disturbance(lag=0.01), 2, samples_per_rev=96, rtol=1e-11, atol=1e-13, trim=trim
    )
    assert np.abs(history.q - without.q)[:, 0::2][:, :3].max() > 3e-3  # the gust lifts the blades


def _synthetic_crossings(monkeypatch, velocities):
    """The crossings :func:`reverse_flow_jumps` finds on synthetic U_T(tau) (k, sections),
    with each crossing's modes before it, its saltation matrices left out."""
    from types import SimpleNamespace

    from rotorbody.stability import saltation

    seen = {}

    def modes_only(system, trim, flow, times, sections, before, after):
        seen["before"] = before
        return np.zeros((times.size, 1, 1))

    monkeypatch.setattr(saltation, "_velocities", lambda system, trim, tau, lam: velocities(tau))
    monkeypatch.setattr(saltation, "trim_flow", lambda trim: SimpleNamespace(uniform_inflow=0.0))
    monkeypatch.setattr(saltation, "_saltations", modes_only)
    params = SimpleNamespace(rotor_speed=1.0)
    system = SimpleNamespace(structure=SimpleNamespace(params=params), n_dofs=0, n_inflow=1)
    return reverse_flow_jumps(system, None), seen["before"]


def test_crossings_about_the_revolution_s_start_are_in_order_with_their_modes(monkeypatch):
    # three synthetic sections: an ordinary one, a dip centred at tau = -0.01 (its first root
    # is below 0 and wraps to T - 0.02) and one that crosses at T - 0.009. The crossings come
    # in time order, and each one's modes before it are U_T's signs just before it (a review
    # found the dip's wrapped root sorted first, and the third section's mode wrong there)
    def velocities(tau):
        tau = np.asarray(tau, dtype=float)
        return np.stack(
            [
                0.3 + np.sin(tau - 1.0),
                2000.0 * (1.0 - np.cos(tau + 0.01)) - 0.01,
                np.sin(tau + 0.009),
            ],
            axis=-1,
        )

    jumps, before = _synthetic_crossings(monkeypatch, velocities)
    assert jumps.times.size == 6 and np.all(np.diff(jumps.times) > 0)
    assert np.all((jumps.times >= 0) & (jumps.times < PERIOD))
    for t, modes in zip(jumps.times, before, strict=True):
        assert np.array_equal(modes, mode_of(velocities(t - 1e-9)))


def test_a_sample_exactly_on_the_boundary_is_a_crossing(monkeypatch):
    # U_T = sin(tau - tau_10) is zero at the tenth of the 180 samples: both of its crossings
    # are found (the zero is the forward side, as the strip theory takes it); before, a
    # sign of 0 hid the first, and the odd count stopped the analysis
    from rotorbody.stability.saltation import SAMPLES

    at = PERIOD * 10 / SAMPLES
    jumps, _ = _synthetic_crossings(
        monkeypatch, lambda tau: np.sin(np.asarray(tau) - at)[..., None]
    )
    np.testing.assert_allclose(jumps.times, [at, at + np.pi], atol=1e-12)
