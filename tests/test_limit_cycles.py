"""Limit cycles by shooting in the rotating frame (rotorbody/dynamics/limit_cycles.py).

References: Coleman & Feingold's translating hub (NACA Report 1351, 1958), whose isotropic
support makes the rotating-frame equations autonomous; the saturation's describing function
(Gelb & Vander Velde 1968), which is the damper's one-harmonic balance and, for a circular
whirl (every element's rate one sinusoid of the same amplitude), the cycle itself up to the
geometry's nonlinearity and the knee's rounding; the time simulation of the fixed-frame
equations (rotorbody/dynamics/simulation.py), another path through the same equations.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_simulation import HUB, HUB_CRITICAL_DAMPING

from rotorbody.dynamics.limit_cycles import describing_function_amplitude, limit_cycle
from rotorbody.dynamics.rotating_frame import rotating_frame
from rotorbody.errors import ParameterError

# the isotropic hub at omega_h = 0.55, the band's upper edge; the lag regressive mode is neutral
# at zeta_IB = 0.0053791 (brentq on the MBC modes, linear law: tests/test_simulation.py)
CRITICAL = HUB_CRITICAL_DAMPING


@pytest.mark.parametrize("condition", ["hub", "clamped"])
def test_the_rotating_frame_equations_do_not_depend_on_the_time(condition):
    # an isotropic support: the right-hand side at one state is the same at every time
    # (measured 1.1e-16 to 1.7e-16 in both conditions, of a right-hand side of 1e-2)
    p = HUB.replace(element_model="saturating", interblade_damping=0.01, damper_knee_rate=1e-3)
    f = rotating_frame(p, condition)
    z = np.random.default_rng(1).normal(scale=0.01, size=16 if condition == "hub" else 12)
    reference = f(0.0, z)
    for tau in (0.7, 2.1, 2 * math.pi / 3):
        assert np.abs(f(tau, z) - reference).max() <= 1e-15
    assert np.abs(reference).max() > 1e-3


@pytest.mark.parametrize(
    ("change", "name"),
    [
        ({"condition": "ground"}, "condition"),
        ({"condition": "air"}, "condition"),
        ({"hub_mass_y": 90.0}, "hub_mass_y"),
    ],
)
def test_where_the_cycle_is_a_torus_it_is_refused_in_one_line(change, name):
    condition = change.pop("condition", "hub")
    with pytest.raises(ParameterError, match=name) as caught:
        limit_cycle(HUB.replace(**change), 1e-3, condition)
    assert "\n" not in str(caught.value)
    assert "torus" in str(caught.value)


def test_the_clamped_rotor_in_vacuo_has_no_cycle_and_is_refused():
    # every damper acts in the rotating frame: the Jacobi integral only falls
    with pytest.raises(ParameterError, match="no limit cycle"):
        limit_cycle(HUB, 1e-3, "clamped")


def test_the_describing_function_amplitude():
    # c N(v_k / V) = c_crit with N = (2/pi)(asin r + r sqrt(1 - r^2)); beta v + (1 - beta)
    # sat(v) balances at N = (c_crit / c - beta) / (1 - beta)
    v = describing_function_amplitude(1.0, 1.5, 0.0, 2e-3)
    r = 2e-3 / v
    assert 2 / math.pi * (math.asin(r) + r * math.sqrt(1 - r * r)) == pytest.approx(
        2 / 3, abs=1e-13
    )
    v = describing_function_amplitude(1.0, 2.0, 0.25, 1.0)
    r = 1.0 / v
    n = 2 / math.pi * (math.asin(r) + r * math.sqrt(1 - r * r))
    assert 2.0 * (0.25 + 0.75 * n) == pytest.approx(1.0, abs=1e-13)
    with pytest.raises(ParameterError, match="interblade_damping"):
        describing_function_amplitude(1.0, 0.9, 0.0, 1.0)  # below critical: no cycle
    with pytest.raises(ParameterError, match="damper_post_knee_ratio"):
        describing_function_amplitude(1.0, 2.0, 1.0, 1.0)  # a linear damper: no knee


SATURATING = HUB.replace(element_model="saturating", damper_knee_rate=1e-4)


@pytest.mark.slow
def test_the_saturating_damper_s_unstable_cycles_in_the_isotropic_hub():
    # the branch in zeta_IB at 1.5 and 1.8 x critical, knee 1e-4, the first cycle from the
    # describing function's start (the linear mode scaled to V* = 1.81e-4), the second from
    # the first: Newton converges (2.4e-11 in 5 iterations, then 3 from the neighbour,
    # measured); each cycle's largest element rate is its describing function's V* within
    # 0.2 % (measured +0.063 % and +0.116 %: the knee's rounding and the geometry, growing
    # with the amplitude); the trivial multiplier is 1 within 2e-4 (5.5e-5: forward
    # differences); one multiplier is outside the unit circle (1.024, 1.025): the cycles are
    # unstable, as the simulations bracketing the first show (tests/test_simulation.py); the
    # whirl is the linear mode's frequency within 1e-3 (0.42743 against 0.42782)
    from rotorbody.dynamics.limit_cycles import limit_cycle_branch
    from rotorbody.dynamics.simulation import Disturbance, simulate
    from rotorbody.model.system import RotorBodySystem
    from rotorbody.stability.modes import mbc_modes

    values = CRITICAL * np.array([1.5, 1.8])
    start = describing_function_amplitude(CRITICAL, values[0], 0.0, 1e-4)
    done = []
    branch = limit_cycle_branch(
        SATURATING, "interblade_damping", values, start, progress=lambda k, n: done.append(k)
    )
    assert done == [1, 2] and branch.to_dict()["values"] == list(values)
    for value, cycle in zip(values, branch.cycles, strict=True):
        amplitude = describing_function_amplitude(CRITICAL, value, 0.0, 1e-4)
        assert cycle.residual <= 1e-10
        assert cycle.element_rate_amplitude == pytest.approx(amplitude, rel=2e-3)
        assert np.min(np.abs(cycle.multipliers - 1.0)) <= 2e-4
        assert abs(cycle.multipliers[0]) > 1.01 and not cycle.stable
    assert len(branch.cycles[1].settings["residuals"]) < len(branch.cycles[0].settings["residuals"])
    # the same cycles by harmonic balance (H = 12, rotorbody/dynamics/branches.py), another
    # method: the largest element rate within 3e-5 (measured -2.9e-6 and -1.3e-5, the
    # shooting's 257 samples of the orbit the larger part), the period within 3e-6 (1.6e-7,
    # 1.2e-6), the largest multiplier within 1e-4 (2.9e-5, 1.4e-5: the shooting's forward
    # differences)
    from rotorbody.dynamics.branches import harmonic_balance_branch, harmonic_balance_cycle

    balanced = harmonic_balance_branch(SATURATING, "interblade_damping", 0.004, 0.012)
    for value, cycle in zip(values, branch.cycles, strict=True):
        other = harmonic_balance_cycle(SATURATING, balanced, value)
        assert other.element_rate_amplitude == pytest.approx(cycle.element_rate_amplitude, rel=3e-5)
        assert other.period == pytest.approx(cycle.period, abs=3e-6)
        assert abs(other.multipliers[0]) == pytest.approx(abs(cycle.multipliers[0]), abs=1e-4)
        assert not other.stable
    cycle, p = branch.cycles[0], SATURATING.replace(interblade_damping=values[0])
    linear = mbc_modes(RotorBodySystem(p.replace(element_model="linear"), "hub"))
    assert cycle.whirl_frequency == pytest.approx(linear["lag regressive"].frequency, abs=1e-3)
    # the fixed-frame simulation from the cycle's start returns to it after one period: the
    # rotating frame's hub, x_r = R(-psi) x, at tau = T (measured 4.3e-11 of the state)
    n, blades = 8, 6
    z = cycle.state
    q, qd = z[:n].copy(), z[n:].copy()  # psi = 0 at the start: x = x_r, x' = x_r' + J x_r
    qd[blades:] = qd[blades:] + np.array([-q[blades + 1], q[blades]])
    history = simulate(
        p,
        "hub",
        Disturbance(coordinates=tuple(q), rates=tuple(qd)),
        cycle.period / (2 * math.pi),
        samples_per_rev=64,
        rtol=1e-12,
        atol=1e-16,
    )
    psi = cycle.period
    turn = np.array([[math.cos(psi), -math.sin(psi)], [math.sin(psi), math.cos(psi)]])
    end_q, end_qd = history.q[-1].copy(), history.qd[-1].copy()
    x = turn.T @ end_q[blades:]
    xd = turn.T @ end_qd[blades:] - np.array([-x[1], x[0]])
    end = np.concatenate([end_q[:blades], x, end_qd[:blades], xd])
    assert np.abs(end - z).max() <= 3e-10 * np.abs(z).max()


@pytest.mark.slow
def test_the_command_writes_the_branch(tmp_path, capsys):
    import json

    from rotorbody.cli import main

    figure = tmp_path / "branch.png"
    value = 1.5 * CRITICAL
    argv = ["lco", "--sweep", f"interblade_damping={value}:{value}:1", "--method", "shooting"]
    argv += ["--amplitude", "1.8e-4"]
    for name in ("lock_number", "interblade_stiffness", "flap_damping", "lag_damping"):
        argv += ["--set", f"{name}={getattr(SATURATING, name)}"]
    argv += ["--set", "hub_damping_x=0.02", "--set", "hub_damping_y=0.02"]
    argv += ["--set", "element_model=saturating", "--set", "damper_knee_rate=1e-4"]
    assert main([*argv, "--json", "--plot", str(figure)]) == 0
    captured = capsys.readouterr()
    result = json.loads(captured.out)
    assert result["parameter"] == "interblade_damping" and not result["cycles"][0]["stable"]
    assert "lco [" in captured.err and figure.stat().st_size > 0


HUB_SETTINGS = [
    "--set",
    "interblade_stiffness=0.55",
    "--set",
    "flap_damping=0.01",
    "--set",
    "lag_damping=0.005",
    "--set",
    "hub_damping_x=0.02",
    "--set",
    "hub_damping_y=0.02",
]


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (["--sweep", "interblade_damping=abc", "--amplitude", "1e-3"], "--sweep"),
        (["--sweep", "nope=0:1:2", "--method", "shooting", "--amplitude", "1e-3"], "parameter"),
        (
            ["--sweep", "interblade_damping=0:1:2", "--method", "shooting", "--amplitude", "-1"],
            "amplitude",
        ),
        (
            [
                "--sweep",
                "interblade_damping=0.01:0.02:2",
                "--method",
                "shooting",
                "--amplitude",
                "1e-3",
                "--set",
                "hub_mass_y=50",
            ],
            "hub_mass_y",
        ),
        (["--sweep", "interblade_damping=0.004:0.012:5", "--amplitude", "1e-3"], "--amplitude"),
        (["--sweep", "interblade_damping=0.004:0.012:5", "--method", "shooting"], "--amplitude"),
        (["--sweep", "interblade_damping=0.004:0.012:5", "--harmonics", "0"], "harmonics"),
        (["--sweep", "interblade_damping=0.004:0.012:5", "--max-amplitude", "-1"], "max_amplitude"),
        (["--sweep", "interblade_damping=0.02:0.03:5", *HUB_SETTINGS], "no Hopf point"),
        (["--sweep", "interblade_damping=0.004:0.012:1", *HUB_SETTINGS], "COUNT >= 2"),
    ],
)
def test_the_command_s_bad_input_is_one_line_and_exit_2(extra, words, capsys):
    from rotorbody.cli import main

    assert main(["lco", "--set", "lock_number=0", *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and words in err[0] and err[0].startswith("rotorbody: error:")


def test_the_command_writes_a_harmonic_balance_branch(tmp_path, capsys):
    # the linear law's branch (the geometry's stable cycles below critical damping): the table
    # names the Hopf point and the MBC boundary; the JSON is the branch; the figure is written
    from rotorbody.cli import main

    figure = tmp_path / "branch.png"
    argv = ["lco", "--sweep", "interblade_damping=0.006:0.001:8", "--set", "lock_number=0"]
    assert main([*argv, *HUB_SETTINGS, "--plot", str(figure)]) == 0
    captured = capsys.readouterr()
    lines = captured.out.strip().splitlines()
    assert lines[0].split()[0] == "interblade_damping" and "Hopf point" in lines[-1]
    assert "0.005379118" in lines[-1] and len(lines) >= 4
    assert all(line.endswith("yes") for line in lines[1:-1])
    assert figure.stat().st_size > 0 and "lco [" in captured.err
    assert main([*argv, *HUB_SETTINGS, "--json"]) == 0
    import json

    result = json.loads(capsys.readouterr().out)
    assert result["hopf"] == pytest.approx(HUB_CRITICAL_DAMPING, rel=3e-9)
    assert result["settings"]["harmonics"] == 12 and all(result["stable"])
