"""The rotorbody command: table, JSON, config files, and one-line errors with status 2."""

import argparse
import json

import pytest

from rotorbody.cli import main


def test_modes_table(capsys):
    assert main(["modes", "--set", "lock_number=0"]) == 0
    out = capsys.readouterr().out
    assert "lag regressive" in out and "body pitch" in out and "condition ground" in out


def test_modes_json(capsys):
    assert main(["modes", "--condition", "clamped", "--set", "lock_number=0", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["condition"] == "clamped"
    assert data["parameters"]["lock_number"] == 0.0
    labels = {m["label"] for m in data["modes"]}
    assert labels == {
        "flap collective",
        "flap regressive",
        "flap progressive",
        "lag collective",
        "lag regressive",
        "lag progressive",
    }
    lag = next(m for m in data["modes"] if m["label"] == "lag regressive")
    assert lag["frequency"] == pytest.approx(0.65, abs=1e-8)  # |1 - omega_xi0|


def test_modes_config_file(tmp_path, capsys):
    path = tmp_path / "four.toml"
    path.write_text("n_blades = 4\nlock_number = 0\n")
    assert main(["modes", "--config", str(path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["parameters"]["n_blades"] == 4
    assert "lag differential" in {m["label"] for m in data["modes"]}


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["modes", "--set", "advance_ratio=0.2"], "advance_ratio"),  # forward flight: not yet
        (["trim", "--set", "lock_number=0"], "lock_number"),
        (["modes", "--set", "lock_number=0", "--set", "n_blades=1"], "n_blades"),
        (["modes", "--set", "lock_number=0", "--set", "omega_h=1"], "omega_h"),
        (["modes", "--set", "lock_number=0", "--set", "lag_frequency=nan"], "lag_frequency"),
        (["modes", "--set", "lock_number"], "has no value"),
        (["modes", "--condition", "sky"], "condition"),
        (["modes", "--config", "/nonexistent.toml"], "nonexistent"),
        (["modes", "--set", "lock_number=0", "--set", "n_blades=2", "--method", "mbc"], "Floquet"),
        (["modes", "--set", "lock_number=0", "--set", "blade[4].lag_damping=0"], "blade[4]"),
        (["modes", "--set", "lock_number=0", "--set", "blade[1].hub_height=0"], "blade[1]"),
        (["modes", "--set", "lock_number=0", "--method", "hill"], "method"),
    ],
)
def test_bad_input_one_line_exit_2(argv, fragment, capsys):
    with pytest.raises(SystemExit) as info:
        code = main(argv)
        raise SystemExit(code)
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("rotorbody: error:")
    assert fragment in err


def test_modes_anisotropic_rotor_uses_floquet(capsys):
    argv = ["modes", "--set", "lock_number=0", "--set", "lag_damping=0.02"]
    assert main([*argv, "--set", "blade[2].lag_damping=0", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["method"] == "floquet"
    assert data["parameters"]["blade[2].lag_damping"] == 0.0
    assert main([*argv, "--method", "floquet", "--json"]) == 0
    floquet = json.loads(capsys.readouterr().out)
    assert main([*argv, "--method", "mbc", "--json"]) == 0
    mbc = json.loads(capsys.readouterr().out)
    for a, b in zip(floquet["modes"], mbc["modes"], strict=True):
        assert a["label"] == b["label"]
        assert a["frequency"] == pytest.approx(b["frequency"], abs=1e-8)


def test_preset_config_and_set_apply_in_order(tmp_path, capsys):
    # Hammond (1974) via the preset; the config changes one field, --set another.
    path = tmp_path / "speed.toml"
    path.write_text("rotor_speed = 25.0\n")
    argv = ["modes", "--preset", "hammond1974", "--condition", "hub", "--config", str(path)]
    assert main([*argv, "--set", "blade[1].lag_damper=0", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["parameters"]["n_blades"] == 4 and data["parameters"]["rotor_speed"] == 25.0
    assert data["parameters"]["blade[1].lag_damper"] == 0.0
    assert data["method"] == "floquet"
    assert {"hub x", "hub y"} <= {m["label"] for m in data["modes"]}
    # Hammond's one-damper-inoperative instability at 25 rad/s (tests/test_ground_resonance.py)
    assert max(m["real"] for m in data["modes"]) > 0.0


def test_modes_and_trim_with_aerodynamics(capsys):
    # hover trim and modes of the paper's baseline (tests/test_aerodynamics.py for the physics)
    assert main(["trim", "--json"]) == 0
    trim = json.loads(capsys.readouterr().out)
    assert trim["flight"] == "hover" and trim["thrust_coefficient"] == pytest.approx(0.008)
    assert len(trim["blades"]["beta"]) == 3 and len(trim["inflow_states"]) == 3
    assert main(["modes", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    labels = [m["label"] for m in data["modes"]]
    assert "inflow collective" in labels and "lag regressive" in labels
    assert len(set(labels)) == len(labels)  # one mode per label
    lag = next(m for m in data["modes"] if m["label"] == "lag regressive")
    assert lag["real"] > 0  # the paper: unstable at omega_h = 0 with thrust
    assert main(["trim"]) == 0 and "hover trim" in capsys.readouterr().out


def test_forward_flight_trim_and_loads(tmp_path, capsys):
    argv = ["--set", "advance_ratio=0.2", "--set", "interblade_stiffness=1.0", "--json"]
    assert main(["trim", "--condition", "air", *argv]) == 0
    trim = json.loads(capsys.readouterr().out)
    assert trim["flight"] == "forward" and trim["rotor_force"]["z"] == pytest.approx(0.008)
    figure = tmp_path / "loads.png"
    assert main(["loads", *argv, "--plot", str(figure)]) == 0
    loads = json.loads(capsys.readouterr().out)
    for key in ("azimuth", "flap_root_moment", "lag_root_moment", "interblade_force"):
        assert len(loads[key]) == len(loads["azimuth"]) > 10
    assert loads["azimuth"][0] == 0.0 and loads["azimuth"][-1] < 2 * 3.141593
    assert figure.stat().st_size > 10_000
    assert main(["loads", "--set", "advance_ratio=0.2", "--csv"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("azimuth_deg,flap_root_moment_per_Ib_Omega2")  # units stated
    azimuth = [float(line.split(",")[0]) for line in lines[1:]]
    assert azimuth[1] - azimuth[0] == pytest.approx(360.0 / len(azimuth))  # deg, as the table


def test_every_option_of_every_command_has_help_text():
    # python-control's meta-test that every parameter is documented, for the CLI
    from rotorbody.cli import _parser

    parser = _parser()
    (subcommands,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    missing = [
        f"{name} {'/'.join(action.option_strings)}"
        for name, command in subcommands.choices.items()
        for action in command._actions
        if action.option_strings and action.dest != "help" and not (action.help or "").strip()
    ]
    assert not missing, missing
    assert all(c.description for c in subcommands.choices.values())


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["loads", "--json", "--csv"], "--json and --csv"),
        (["report", "--only", ","], "names no section"),
        (["modes", "--blade-model", "rigid", "--set", "blade_model=elastic-hinged"], "conflicts"),
        (["modes", "--set", "lag_frequncy=0.3"], "did you mean lag_frequency?"),
        (["modes", "--set", "Lock_Number=0"], "did you mean lock_number?"),
    ],
)
def test_conflicting_or_misspelt_input_is_one_line_exit_2(argv, fragment, capsys):
    # issue 17: no silent winner between conflicting options, the closest name suggested
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and fragment in err, err


def test_python_dash_m_rotorbody_is_the_command(tmp_path):
    # issue 29: `python -m rotorbody` runs the same entry point as the console script
    import subprocess
    import sys

    run = subprocess.run(
        [sys.executable, "-m", "rotorbody", "modes", "--set", "lock_number=0", "--json"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert run.returncode == 0, run.stderr
    assert any(m["label"] == "lag regressive" for m in json.loads(run.stdout)["modes"])
    bad = subprocess.run(
        [sys.executable, "-m", "rotorbody", "modes", "--set", "n_blades=1"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1, bad.stderr


def test_the_package_namespace_is_the_notebook_api():
    # import rotorbody as rb: the analyses and the parameter table at the top, the same
    # objects as in their rooms
    import rotorbody as rb
    from rotorbody import analysis
    from rotorbody.model.params import RotorBodyParameters

    assert rb.modes is analysis.modes and rb.RotorBodyParameters is RotorBodyParameters
    assert set(rb.__all__) <= set(dir(rb))
    # no top-level name shadows a room: rb.trim and rb.loads are the trim and loads rooms
    import rotorbody.loads
    import rotorbody.trim.batched  # noqa: F401  (resolves through the attribute rb.trim)

    assert rb.loads is rotorbody.loads and rb.analysis.trim is analysis.trim
    in_vacuo = rb.modes(rb.RotorBodyParameters(lock_number=0.0))
    assert in_vacuo.labels[:2] == ("flap collective", "flap regressive")


def test_version_and_the_blade_model_option_is_the_parameter(capsys):
    from rotorbody import __version__

    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0 and capsys.readouterr().out.strip() == f"rotorbody {__version__}"
    argv = ["modes", "--set", "lock_number=0", "--blade-model", "elastic-hinged", "--json"]
    assert main(argv) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["parameters"]["blade_model"] == "elastic-hinged"  # the model it used
    assert any(m["label"] == "flap 2 collective" for m in document["modes"])


def test_a_command_whose_extra_is_missing_says_which_in_one_line(monkeypatch, capsys):
    # the core install (NumPy, SciPy, SymPy) runs the analytic commands; the others name the
    # extra to install and exit 2 (pyproject.toml; .ci/run checks a real core-only install)
    import importlib.util

    real = importlib.util.find_spec
    absent = {"exudyn", "matplotlib", "xarray", "dask", "distributed", "zarr", "SALib"}
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name in absent else real(name, *a)
    )
    cases = {
        ("report", "--quick"): "report needs the [report] and [multibody] extras",
        ("compare",): "compare needs the [multibody] extra,",
        ("study", "run.json"): "study needs the [studies] extra,",
        ("loads", "--plot", "x.png"): "loads needs the [report] extra,",
    }
    for argv, fragment in cases.items():
        assert main(list(argv)) == 2, argv
        err = capsys.readouterr().err.strip()
        assert err.count("\n") == 0 and fragment in err and "pip install 'rotorbody[" in err
    assert main(["modes", "--set", "lock_number=0", "--json"]) == 0  # the core's own
    capsys.readouterr()
