"""The time simulation of the analytic model (rotorbody/dynamics/simulation.py).

References: the exact lag pendulum of an articulated blade on a clamped hub, whose solution is
Jacobi's elliptic sine (scipy.special.ellipj; the centrifugal restoring moment e S* sin xi,
Johnson, Helicopter Theory, 1980, sec. 9.2); the MBC modes of the analytic model at small
amplitude, identified by ERA (Juang & Pappa 1985); the multibody model's time simulation.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.special import ellipj, ellipk

import rotorbody as rb
from rotorbody.dynamics.simulation import Disturbance, simulate
from rotorbody.errors import ParameterError
from rotorbody.model.params import RotorBodyParameters
from rotorbody.numerics.era import era

VACUUM = RotorBodyParameters(lock_number=0.0)
GROUND = VACUUM.replace(
    interblade_stiffness=0.3,
    interblade_damping=0.02,
    pitch_damping=0.03,
    roll_damping=0.03,
    damper_knee_rate=0.01,
)


def test_the_articulated_lag_pendulum_is_jacobi_s_elliptic_sine():
    # no lag spring (omega_xi0^2 = e S*), no damper, the hub clamped, flap at rest: the exact
    # equation of lag is xi'' + e S* sin xi = 0, whose solution from xi(0) = xi0 at rest is
    # xi = 2 asin(k sn(K(m) - w0 tau | m)), k = sin(xi0 / 2), m = k^2, w0 = sqrt(e S*).
    # Measured 2.7e-10 rad over 10 rev at rtol 1e-10; the linear pendulum is 1.6 % slower in
    # frequency, 0.2 rad off by the end: the test sees the sine
    e = 0.05
    moment = 1.5 / (1 - e)  # S* of the uniform blade
    w0 = math.sqrt(e * moment)
    p = VACUUM.replace(hinge_offset=e, lag_frequency=w0)
    xi0 = 0.5
    history = simulate(p, "clamped", Disturbance(lag=xi0), revolutions=10, samples_per_rev=32)
    tau = 2 * np.pi * history.time
    m = math.sin(xi0 / 2) ** 2
    exact = 2 * np.arcsin(math.sqrt(m) * ellipj(ellipk(m) - w0 * tau, m)[0])
    assert np.abs(history["xi_1"] - exact).max() <= 1e-9
    assert np.abs(history["beta_1"]).max() == 0.0  # in-plane motion does not flap
    linear = xi0 * np.cos(w0 * tau)
    assert np.abs(history["xi_1"] - linear).max() > 0.1
    assert history.settings["ordering"] == "exact"


@pytest.mark.parametrize("law", ["linear", "saturating"])
def test_at_small_amplitude_the_simulation_has_the_mbc_exponents(law):
    # a disturbance of 1e-6 rad (blade 1's lag and flap, the body's roll), 20 rev of the exact
    # equations, the multiblade coordinates identified by ERA (16 states): every mode's
    # exponent within 3e-7 of the MBC analysis of the linear equations (measured 1.67e-7 for
    # both laws: the saturating damper's knee is far above these rates). The error is the exact
    # equations' nonlinearity, proportional to the amplitude (1.6e-8 at 1e-7, measured)
    p = GROUND.replace(element_model=law)
    modes = rb.modes(p, "ground")
    amplitude = 1e-6
    disturbance = Disturbance(lag=amplitude, flap=amplitude, body_roll=amplitude)
    history = simulate(
        p, "ground", disturbance, revolutions=20, samples_per_rev=16, rtol=1e-12, atol=1e-16
    )
    exponents = era(history.multiblade / amplitude, 2 * np.pi / 16, order=16)
    errors = [np.min(np.abs(exponents - mode.eigenvalue)) for mode in modes.modes]
    assert len(errors) == 8
    assert max(errors) <= 3e-7


@pytest.mark.multibody
def test_the_multibody_simulation_of_the_saturating_law_has_the_mbc_exponents():
    # the same law in Exudyn (the spring-damper's user force), a cyclic lag-rate kick of 1e-6,
    # 12 rev of the trapezoidal rule at 200 and 400 steps per rev, ERA, and Richardson's
    # extrapolation in h^2 (the rule is second order): the lag and body exponents within
    # 2.5e-8 (lag) and 2e-7 (body) of the analytic MBC modes. Measured 2.8e-9 and 7.3e-9
    # (lag regressive, progressive), 6.1e-8 and 3.8e-8 (body pitch, roll); the 400-step runs
    # alone are 2e-6 to 1.1e-5 off
    from rotorbody.multibody.simulate import simulate as multibody_simulate

    p = GROUND.replace(element_model="saturating")
    modes = rb.modes(p, "ground")
    nb, amplitude = p.n_blades, 1e-6
    rates = np.zeros(2 * nb + 2)
    rates[1 : 2 * nb : 2] = amplitude * np.cos(2 * np.pi * np.arange(nb) / nb)
    labels = ("lag regressive", "lag progressive", "body pitch", "body roll")
    found = {}
    for steps in (200, 400):
        response = multibody_simulate(p, "ground", 12, steps, rates=rates)
        stride = steps // 25
        outputs = [i for i, n in enumerate(response.names) if n.startswith(("xi_1", "alpha"))]
        dt = (response.time[1] - response.time[0]) * stride
        values = era(response.fixed[::stride, outputs] / amplitude, dt, order=12)
        found[steps] = {
            label: values[np.argmin(np.abs(values - modes[label].eigenvalue))] for label in labels
        }
    for label in labels:
        extrapolated = (4 * found[400][label] - found[200][label]) / 3
        tolerance = 2.5e-8 if label.startswith("lag") else 2e-7
        assert abs(extrapolated - modes[label].eigenvalue) <= tolerance, label


def test_the_history_serialises_with_units_and_its_settings():
    p = GROUND.replace(element_model="saturating")
    fractions = []
    history = simulate(
        p,
        "ground",
        Disturbance(lag=0.02),
        revolutions=2.5,
        samples_per_rev=8,
        progress=fractions.append,
    )
    assert fractions == [0.4, 0.8, 1.0]  # one call a revolution, the last at the end
    assert history.time[-1] == 2.5 and history.q.shape == (21, 8)
    data = history.to_xarray()
    assert data["stretch"].attrs["units"] == "R"
    assert data["element_force"].attrs["units"] == "I_b Omega^2 / R"
    assert data["time"].attrs["units"] == "rev"
    # the multiblade coordinates are the inverse transform of the rotating ones
    psi = 2 * np.pi * history.time[:, None] + 2 * np.pi * np.arange(3) / 3
    lag = history.q[:, 1:6:2]
    assert np.allclose(history["xi_1c"], 2 / 3 * np.sum(lag * np.cos(psi), axis=1), atol=1e-15)
    # the element forces are the law's at the elements' stretch and rate
    assert np.abs(history.stretch).max() > 0 and np.abs(history.element_force).max() > 0
    assert history.to_dict()["settings"]["parameters"]["element_model"] == "saturating"


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"revolutions": -1.0}, "revolutions"),
        ({"samples_per_rev": 2}, "samples_per_rev"),
        ({"rtol": 1.0}, "rtol"),
        ({"condition": "water"}, "condition"),
        ({"disturbance": Disturbance(blade=4)}, "blade"),
        ({"disturbance": Disturbance(lag=math.nan)}, "lag"),
        ({"condition": "clamped", "disturbance": Disturbance(body_pitch=0.01)}, "body_pitch"),
    ],
)
def test_bad_input_is_one_line_naming_the_parameter(kwargs, name):
    with pytest.raises(ParameterError, match=name):
        simulate(GROUND, **kwargs)


def test_aerodynamics_need_the_trim_and_forward_flight_is_in_the_air_only():
    with pytest.raises(ValueError, match="lock_number"):
        simulate(GROUND.replace(lock_number=7.0))  # no trim to start from
    with pytest.raises(ParameterError, match="advance_ratio.*condition 'air'"):
        rb.analysis.simulate(GROUND.replace(lock_number=7.0, advance_ratio=0.2), "ground")
    hover = rb.analysis.trim(GROUND.replace(lock_number=7.0), "ground", ordering="exact")
    with pytest.raises(ParameterError, match="trim"):  # a trim of other settings
        simulate(GROUND.replace(lock_number=7.0), "air", trim=hover)


def test_the_command_writes_netcdf_and_a_figure(tmp_path, capsys):
    import xarray as xr

    from rotorbody.cli import main

    out, figure = tmp_path / "history.nc", tmp_path / "history.png"
    argv = ["simulate", "--set", "lock_number=0", "--set", "interblade_stiffness=0.3"]
    argv += ["--set", "element_model=saturating", "--revolutions", "2", "--samples-per-rev", "8"]
    assert main([*argv, "--lag", "0.02", "--out", str(out), "--plot", str(figure)]) == 0
    captured = capsys.readouterr()
    assert "xi_1c" in captured.out and "simulate [" in captured.err
    data = xr.open_dataset(out, engine="scipy")
    assert data["q"].shape == (17, 8) and data["element_force"].attrs["units"] == "I_b Omega^2 / R"
    assert json.loads(data.attrs["settings"])["disturbance"]["lag"] == 0.02
    data.close()
    assert figure.stat().st_size > 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["history.nc", "history.png"]


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (["--revolutions", "0"], "revolutions"),
        (["--blade", "7"], "blade"),
        (["--out", "/nonexistent/folder/h.nc"], "--out"),
        (["--set", "lock_number=7", "--set", "advance_ratio=0.2"], "advance_ratio"),
    ],
)
def test_the_command_s_bad_input_is_one_line_and_exit_2(extra, words, capsys):
    from rotorbody.cli import main

    assert main(["simulate", "--set", "lock_number=0", *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and words in err[0] and err[0].startswith("rotorbody: error:")


def test_about_the_hover_trim_the_simulation_has_the_hover_mbc_exponents():
    # with aerodynamics: the exact equations from the hover trim on the ground (the loads, the
    # Peters-He states with the mass flow held, the controls held), a disturbance of 1e-6,
    # 20 rev; the multiblade coordinates and the inflow states less the trim's, by ERA (22
    # states): the lag and body exponents within 6e-8 of the MBC analysis about the same
    # trim, the heavily damped flap ones within 3e-5. Measured 2.2e-9 to 2.1e-8 (lag, body),
    # 3.7e-6 to 1.1e-5 (flap)
    from rotorbody.model import mbc

    p = GROUND.replace(lock_number=7.0, element_model="saturating")
    modes = rb.modes(p, "ground", ordering="exact")
    trim = rb.analysis.trim(p, "ground", ordering="exact")
    amplitude = 1e-6
    disturbance = Disturbance(lag=amplitude, flap=amplitude, body_roll=amplitude)
    history = simulate(
        p, "ground", disturbance, 20, samples_per_rev=16, rtol=1e-12, atol=1e-16, trim=trim
    )
    assert history.settings["start"] == "trim"
    q0, _, _, states0 = trim.state_at(np.zeros(1))
    structure = trim.system.structure
    inverse = mbc.inverse_transformation(
        structure.azimuths(2 * np.pi * history.time), structure.model.dof_kinds, 2
    )
    fixed = np.einsum("tij,tj->ti", inverse, history.q - q0[0])
    response = np.concatenate([fixed, history.inflow_states - states0[0]], axis=1)
    exponents = era(response / amplitude, 2 * np.pi / 16, order=22)
    for mode in modes.modes:
        if mode.label.startswith("inflow"):
            continue  # decayed within a few samples
        tolerance = 3e-5 if mode.label.startswith("flap") else 6e-8
        assert np.min(np.abs(exponents - mode.eigenvalue)) <= tolerance, mode.label


@pytest.mark.multibody
def test_both_models_transients_agree_past_the_knee():
    # blade 1 released from 0.03 rad of lag with a knee of 1e-4 (the element rates reach 7.6e-4:
    # the damper saturates, and the response is 4.3e-3 rad from the linear law's), 10 rev: the
    # analytic exact equations (DOP853, rtol 1e-12) against Exudyn's trapezoidal rule at 200
    # and 400 steps per rev (1.5e-5 and 3.8e-6 off: second order), extrapolated in h^2:
    # within 6e-9 rad at every one of 2001 samples (measured 2.0e-9; 2.1e-10 from 400 and
    # 800 steps)
    from rotorbody.multibody.simulate import simulate as multibody_simulate

    p = GROUND.replace(element_model="saturating", damper_knee_rate=1e-4)
    lag, nb = 0.03, p.n_blades
    analytic = simulate(
        p, "ground", Disturbance(lag=lag), 10, samples_per_rev=200, rtol=1e-12, atol=1e-14
    )
    linear = simulate(
        p.replace(element_model="linear"), "ground", Disturbance(lag=lag), 10, samples_per_rev=200
    )
    assert np.abs(linear.q - analytic.q).max() > 1e-3  # the saturation acts
    displacements = np.zeros(2 * nb + 2)
    displacements[1] = lag
    marched = {
        steps: multibody_simulate(p, "ground", 10, steps, displacements=displacements).rotating[
            :: steps // 200
        ]
        for steps in (200, 400)
    }
    errors = {steps: np.abs(q - analytic.q).max() for steps, q in marched.items()}
    assert 3.5 < errors[200] / errors[400] < 4.5  # the trapezoidal rule's order
    extrapolated = (4 * marched[400] - marched[200]) / 3
    assert np.abs(extrapolated - analytic.q).max() <= 6e-9


# the ground-resonance case of the subcritical test: omega_h = 0.19, at the band's edge, where
# the lag regressive mode is neutral at zeta_IB = 0.016504 (brentq on the MBC modes' largest
# real part, linear law; body, flap and lag root dampers keep the other modes stable)
EDGE = VACUUM.replace(
    interblade_stiffness=0.19,
    pitch_damping=0.02,
    roll_damping=0.02,
    flap_damping=0.01,
    lag_damping=0.005,
)
CRITICAL_DAMPING = 0.01650408724703474

# Coleman's translating hub with equal masses, springs and dampers along x and y, at
# omega_h = 0.55 (the band's upper edge); the lag regressive mode is neutral at
# zeta_IB = 0.0053791 (brentq, linear law)
HUB = VACUUM.replace(
    interblade_stiffness=0.55,
    flap_damping=0.01,
    lag_damping=0.005,
    hub_damping_x=0.02,
    hub_damping_y=0.02,
)
HUB_CRITICAL_DAMPING = 0.0053791183005488


def _starts_on_the_mode(p, condition, knee):
    """The lag regressive mode of ``p`` (1.5 x critical damping, linear law), and a start on
    it whose largest element rate is ``factor`` times the describing function's cycle
    amplitude V* for the knee (N = 2/3): ``(mode, V*, start(factor))``. The rate per unit
    scale is measured on a 1e-7 start (linear)."""
    from rotorbody.dynamics.limit_cycles import describing_function_amplitude
    from rotorbody.dynamics.simulation import mode_disturbance
    from rotorbody.model.system import RotorBodySystem

    mode = rb.modes(p, condition)["lag regressive"]
    amplitude = describing_function_amplitude(1.0, 1.5, 0.0, knee)
    structure = RotorBodySystem(p, condition, ordering="exact")
    probe = simulate(
        p,
        condition,
        mode_disturbance(structure, mode.shape, mode.eigenvalue, 1e-7),
        2,
        samples_per_rev=32,
        rtol=1e-12,
        atol=1e-18,
    )
    per_scale = np.abs(probe.element_rate).max() / 1e-7  # linear: the rate per unit scale

    def start(factor):
        scale = factor * amplitude / per_scale
        return mode_disturbance(structure, mode.shape, mode.eigenvalue, scale)

    return mode, amplitude, start


def _first_and_last(params, condition, start, revolutions):
    """The largest element rate over the first and the last 5 rev (16 samples a rev)."""
    history = simulate(params, condition, start, revolutions, samples_per_rev=16, rtol=1e-8)
    rates = np.abs(history.element_rate)
    return rates[:80].max(), rates[-80:].max()


def test_a_mode_s_disturbance_starts_that_mode_alone():
    # Re(y e^(s tau)) in multiblade coordinates: the simulated response of the mode's start
    # at 1e-7 follows it within 1e-7 of the scale over 3 rev (measured 2.3e-8)
    from rotorbody.dynamics.simulation import mode_disturbance
    from rotorbody.model.system import RotorBodySystem

    p = EDGE.replace(interblade_damping=1.5 * CRITICAL_DAMPING)
    mode = rb.modes(p, "ground")["lag regressive"]
    scale = 1e-7
    start = mode_disturbance(RotorBodySystem(p), mode.shape, mode.eigenvalue, scale)
    history = simulate(p, "ground", start, 3, samples_per_rev=32, rtol=1e-12, atol=1e-18)
    tau = 2 * np.pi * history.time
    expected = (scale * mode.shape * np.exp(mode.eigenvalue * tau[:, None])).real
    assert np.abs(history.multiblade - expected).max() <= 1e-7 * scale


def test_the_saturating_damper_is_subcritical_at_the_band_s_edge():
    # zeta_IB = 1.5 x critical: linearly stable (Re s = -0.0046 per rev). The describing
    # function puts the unstable cycle where c N(v_k / V) = c_crit: N = 2/3, r = 0.5533, an
    # element-rate amplitude V* = v_k / r = 3.6e-3 for the knee v_k = 2e-3. Started on the lag
    # regressive mode with the element rates' largest value at V* the response decays (to
    # 0.08 V* in 100 rev, measured); at 1.5 V* it grows (to 2.3 V*), where the linear law
    # decays: the growth is the saturation's. Bisection of the start puts the threshold
    # between 1.32 and 1.40 V* (measured, 150 rev): the describing function's one harmonic
    # and equal elements are about 30 % low for this elliptical whirl. There is no stable
    # cycle beyond (the saturated damper tends to zeta_IB = 0, unstable)
    neutral = rb.modes(EDGE.replace(interblade_damping=CRITICAL_DAMPING), "ground")
    assert abs(neutral["lag regressive"].real) < 1e-12  # measured 8.6e-16
    p = EDGE.replace(interblade_damping=1.5 * CRITICAL_DAMPING)
    knee = 2e-3
    mode, _, start = _starts_on_the_mode(p, "ground", knee)
    assert -0.005 < mode.real < -0.004
    saturating = p.replace(element_model="saturating", damper_knee_rate=knee)
    first, last = _first_and_last(saturating, "ground", start(1.0), 100)
    assert last < 0.2 * first
    first, last = _first_and_last(saturating, "ground", start(1.5), 100)
    assert last > 1.4 * first
    first, last = _first_and_last(p, "ground", start(1.5), 100)  # the linear law, same start
    assert last < 0.2 * first


@pytest.mark.slow
def test_in_coleman_s_isotropic_hub_the_describing_function_gives_the_unstable_cycle():
    # the translating hub with equal masses, springs and dampers (Coleman & Feingold, NACA
    # Report 1351): the lag regressive mode whirls circularly, every element's rate is one
    # sinusoid of the same amplitude, and the describing function is the one-harmonic balance
    # of the damper. omega_h = 0.55 (the band's upper edge), zeta_IB = 1.5 x the critical
    # 0.0053791 (brentq, linear law), knee 1e-4 (the lag a few tenths of a degree: the
    # geometry's nonlinearity negligible). Started on the mode at 0.95 V* the response decays
    # (to 0.56 V* in 150 rev, measured), at 1.05 V* it grows (to 1.19 V*): the describing
    # function's cycle within 5 % (the runs at 0.98 and 1.02 V* both decay: within 2-5 %).
    # On the paper's anisotropic ground body the same estimate is 30 % low (the test above)
    critical = HUB_CRITICAL_DAMPING
    assert (
        abs(max(m.real for m in rb.modes(HUB.replace(interblade_damping=critical), "hub").modes))
        < 1e-10
    )
    p = HUB.replace(interblade_damping=1.5 * critical)
    knee = 1e-4
    mode, _, start = _starts_on_the_mode(p, "hub", knee)
    assert mode.real < 0
    saturating = p.replace(element_model="saturating", damper_knee_rate=knee)
    for factor, grows in ((0.95, False), (1.05, True)):
        first, last = _first_and_last(saturating, "hub", start(factor), 150)
        assert (last > 1.05 * first) if grows else (last < 0.7 * first), factor


def test_ctrl_c_stops_a_simulation_with_one_line_and_writes_nothing(tmp_path):
    # docs/reliability.md, exit status 4: SIGINT mid-run, one line, no NetCDF file or temporary
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "h.nc"
    command = [sys.executable, "-m", "rotorbody", "simulate", "--set", "lock_number=0"]
    command += ["--revolutions", "2000", "--out", str(out)]
    process = subprocess.Popen(command, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    line = ""
    while "simulate [" not in line and time.monotonic() < deadline:  # marching: the bar drew
        line = process.stderr.readline()
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 4
    lines = [x for x in err.strip().splitlines() if not x.startswith("simulate [")]
    assert lines == ["rotorbody: interrupted: simulate stopped (Ctrl-C)"]
    assert list(tmp_path.iterdir()) == []
