"""A gust up through the disk (rotorbody/aero/gust.py) in the time simulation.

The "1 - cosine" pulse against its closed form (Hoblit, *Gust Loads on Aircraft*, 1988); the
analytic model's response against the multibody model's, whose inflow is the same gust
(Exudyn with the shared sectional aerodynamics: the two models share only the parameters, the
sectional aerodynamics and the gust's velocity); a gust that has not begun changes nothing;
and bad gusts are refused in one line.
"""

import subprocess
import sys

import numpy as np
import pytest

import rotorbody as rb
from rotorbody.aero.gust import Gust
from rotorbody.dynamics.simulation import Disturbance, simulate
from rotorbody.errors import ParameterError
from rotorbody.model.params import RotorBodyParameters
from rotorbody.trim.propulsive import propulsive_trim


def test_the_pulse_against_its_closed_form():
    # w = (W/2)(1 - cos(2 pi (t - t0)/T)) on [t0, t0 + T]: zero outside, W halfway, its mean
    # over the pulse W/2, and its rate continuous at the ends (zero on both sides)
    gust = Gust(velocity=0.02, start=1.0, duration=0.4)
    rev = 2 * np.pi
    assert gust.at(rev * 0.99) == 0.0 and gust.at(rev * 1.41) == 0.0
    assert gust.at(rev * 1.2) == pytest.approx(0.02, rel=1e-15)
    t = rev * np.linspace(1.0, 1.4, 40001)
    mean = np.trapezoid(gust.at(t), t) / (rev * 0.4)
    # the trapezoidal rule is exact for a whole period of a trigonometric polynomial: 0.0
    assert mean == pytest.approx(0.01, rel=1e-12)
    # the slope is continuous at the ends (zero on both sides): a central difference across an
    # end sees only the curvature inside, w'' h / 4 with w'' = (W/2)(2 pi / T)^2 there (a kink
    # would give half the jump of the slope, of order W pi / T = 1e-3 per rad here)
    h, curvature = 1e-6, 0.01 * (2 * np.pi / (rev * 0.4)) ** 2
    for edge in (1.0, 1.4):
        rate = (gust.at(rev * edge + h) - gust.at(rev * edge - h)) / (2 * h)
        assert abs(rate) == pytest.approx(curvature * h / 4, rel=1e-3)  # measured 2e-5


@pytest.mark.parametrize(
    "fields, name",
    [
        ({"velocity": 0.2}, "gust_velocity"),
        ({"velocity": float("nan")}, "gust_velocity"),
        ({"velocity": 0.01, "start": -1.0}, "gust_start"),
        ({"velocity": 0.01, "duration": 0.0}, "gust_duration"),
    ],
)
def test_a_bad_gust_names_its_field(fields, name):
    with pytest.raises(ParameterError, match=name):
        Gust(**fields)


def test_a_gust_that_has_not_begun_changes_nothing():
    # the same history, bit for bit, as the run without a gust: the loads see lambda - 0.0
    p = RotorBodyParameters(advance_ratio=0.1)
    trim = rb.analysis.trim(p, "air", ordering="exact")
    runs = [
        simulate(p, "air", Disturbance(lag=1e-3, **gust), 1, samples_per_rev=16, trim=trim)
        for gust in ({}, {"gust_velocity": 0.01, "gust_start": 5.0})
    ]
    np.testing.assert_array_equal(runs[0].q, runs[1].q)
    np.testing.assert_array_equal(runs[0].inflow_states, runs[1].inflow_states)
    assert runs[1].settings["disturbance"]["gust_velocity"] == 0.01


def test_a_gust_in_vacuo_is_refused():
    with pytest.raises(ParameterError, match="gust_velocity"):
        simulate(RotorBodyParameters(lock_number=0.0), "ground", Disturbance(gust_velocity=0.01))


def _gust_responses():
    """2 rev from the clamped propulsive trim at mu = 0.01 (exact, uniform inflow held, no
    section in reverse flow), an upward gust of 0.005 from 1.0 to 1.5 rev: the analytic
    simulation (rtol 1e-11) with and without it, and Exudyn's rotor with the shared sectional
    aerodynamics and the inflow lambda - w_g (the trapezoidal rule at 192, 384 and 768 steps a
    rev); the second revolution at 96 samples, flap angles then lag angles."""
    from rotorbody.compare import flight_inputs
    from rotorbody.multibody.flight import simulate_flight

    p = RotorBodyParameters(advance_ratio=0.01)
    trim = propulsive_trim(p, "clamped", ordering="exact", inflow="uniform")
    fields = {"gust_velocity": 0.005, "gust_start": 1.0, "gust_duration": 0.5}
    histories = [
        simulate(p, "clamped", d, 2, samples_per_rev=96, rtol=1e-11, atol=1e-13, trim=trim)
        for d in (Disturbance(**fields), Disturbance())
    ]
    analytic, still = (np.concatenate([h.q[96:192, 0::2], h.q[96:192, 1::2]], 1) for h in histories)
    inputs = flight_inputs(trim, Disturbance(**fields).gust())  # the inflow lambda - w_g
    nb = p.n_blades
    multibody = {}
    for steps in (192, 384, 768):
        r = simulate_flight(
            p, inputs, trim.q[0, : 2 * nb], trim.qd[0, : 2 * nb], revolutions=2, steps_per_rev=steps
        )
        multibody[steps] = np.concatenate(
            [r.flap_angle[:: steps // 96], r.lag_angle[:: steps // 96]], axis=1
        )
    return analytic, still, multibody


@pytest.mark.multibody
def test_both_models_respond_alike_to_a_gust():
    # The gust lifts every blade (an upward gust raises the angle of attack): 4.4e-3 rad of
    # flap at most, 1.3e-3 of lag. Exudyn's error falls as h^2 (measured 9.4e-7, 2.3e-7,
    # 5.9e-8) and its Richardson extrapolation from 384 and 768 steps is within 5.8e-12 (flap)
    # and 5.0e-11 (lag) of the analytic simulation
    analytic, still, multibody = _gust_responses()
    response = analytic - still
    assert np.abs(response[:, :3]).max() > 3e-3 and response[24, :3].min() > 0  # flap up
    errors = [np.abs(multibody[s] - analytic).max() for s in (192, 384, 768)]
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.05)
    assert errors[1] / errors[2] == pytest.approx(4.0, rel=0.05)
    extrapolated = (4.0 * multibody[768] - multibody[384]) / 3.0
    assert np.abs(extrapolated - analytic)[:, :3].max() < 1e-11
    assert np.abs(extrapolated - analytic)[:, 3:].max() < 1.5e-10


def test_the_cli_simulates_a_gust_and_refuses_a_bad_one():
    command = [sys.executable, "-m", "rotorbody", "simulate", "--condition", "clamped"]
    short = ["--revolutions", "0.5", "--samples-per-rev", "8", "--json"]
    done = subprocess.run(
        [*command, *short, "--gust-velocity", "0.005", "--gust-duration", "0.25"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    assert '"gust_velocity": 0.005' in done.stdout
    bad = subprocess.run(
        [*command, *short, "--gust-velocity", "0.5"], capture_output=True, text=True, timeout=300
    )
    assert bad.returncode == 2
    assert bad.stderr.strip().count("\n") == 0 and "gust_velocity" in bad.stderr


def test_the_figure_shades_the_gust_and_shows_the_flap(tmp_path):
    from rotorbody.plots import plot_simulation

    p = RotorBodyParameters()
    disturbance = Disturbance(gust_velocity=0.005, gust_start=0.25, gust_duration=0.25)
    history = rb.analysis.simulate(p, "clamped", disturbance, 0.75, samples_per_rev=16)
    figure = plot_simulation(history, str(tmp_path / "gust.png"))
    assert [ax.get_ylabel().split(",")[0] for ax in figure.axes] == [
        "flap",
        "lag",
        "body angles",
        "element force / (I_b Omega^2 / R)",
    ]
    spans = [patch.get_x() for ax in figure.axes for patch in ax.patches]
    widths = [patch.get_width() for ax in figure.axes for patch in ax.patches]
    assert spans == [0.25] * 4 and widths == pytest.approx([0.25] * 4)
    assert (tmp_path / "gust.png").stat().st_size > 0
