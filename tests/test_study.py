"""Design studies (rotorbody/studies/, ``rotorbody study``): a grid study on a Dask cluster
equals ``rotorbody modes --json`` at every point; resumed after ``kill -9`` with the run
numbers; failed points recorded; bad study files refused with the store untouched.

References: ``rotorbody modes --json`` (the point-by-point analysis the study must equal, to
1e-12); the study's own contract in issue 19. Every cluster is on 127.0.0.1.
"""

import contextlib
import io
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import psutil
import pytest
import xarray as xr

from rotorbody import studies as study
from rotorbody.cli import main
from rotorbody.studies import evaluation, runner
from rotorbody.studies.store import study_of_store

GROUND = {  # ground resonance with thrust over omega_h and the rotor speed: 20 x 10 points
    "study": {
        "analysis": "modes",
        "condition": "ground",
        "outputs": ["max_real", "real", "frequency", "damping_ratio"],
    },
    "parameters": {"lag_damping": 0.01},
    "axes": {
        "interblade_stiffness": {"start": 0.0, "stop": 1.5, "num": 20},
        "rotor_speed": {"start": 0.8, "stop": 1.1, "num": 10},
    },
}


def _toml(spec: dict) -> str:
    """The TOML of a study dict (tables of scalars, lists and inline tables)."""

    def value(v):
        if isinstance(v, dict):
            return "{" + ", ".join(f"{k} = {value(x)}" for k, x in v.items()) + "}"
        return json.dumps(v)

    lines = []
    for section, body in spec.items():
        lines.append(f"[{section}]")
        lines += [f"{k} = {value(v)}" for k, v in body.items()]
    return "\n".join(lines) + "\n"


def _cli_modes(assignments: list[str]) -> dict:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(["modes", "--json", *[x for a in assignments for x in ("--set", a)]]) == 0
    return json.loads(out.getvalue())


@pytest.fixture(scope="module")
def ground_store(tmp_path_factory):
    path = tmp_path_factory.mktemp("study") / "ground.zarr"
    summary: list = []
    ds = study.run(GROUND, path, workers=2, chunk=16, progress=False, summary=summary)
    return path, ds.load(), summary[0]


def test_a_grid_study_equals_rotorbody_modes_json_at_every_point(ground_store):
    _, ds, summary = ground_store
    assert ds.status.size >= 200 and (ds.status.values == 0).all()
    assert summary.computed == ds.status.size and summary.failed == 0
    assert (ds.run.values == 1).all()
    labels = list(ds.mode.values)
    for i, w in enumerate(ds.interblade_stiffness.values):
        for j, speed in enumerate(ds.rotor_speed.values):
            reference = _cli_modes(
                [
                    "lag_damping=0.01",
                    f"interblade_stiffness={float(w)!r}",
                    f"rotor_speed={float(speed)!r}",
                ]
            )
            by_label = {m["label"]: m for m in reference["modes"]}
            assert ds.max_real.values[i, j] == pytest.approx(
                max(m["real"] for m in reference["modes"]), abs=1e-12
            )
            for k, label in enumerate(labels):
                for name in ("real", "frequency", "damping_ratio"):
                    got = ds[name].values[i, j, k]
                    if label in by_label:
                        assert got == pytest.approx(by_label[label][name], abs=1e-12)
                    else:
                        assert np.isnan(got)


def test_the_store_says_what_made_it(ground_store):
    _, ds, _ = ground_store
    axes = dict(json.loads(ds.attrs["study_key"])["axes"])
    assert axes["rotor_speed"][0] == 0.8
    assert study_of_store(ds).dims == ds.status.dims  # the axes in the store's order
    for name in ("package_version", "git_commit", "model_version", "units", "descriptions"):
        assert ds.attrs[name]
    assert json.loads(ds.attrs["units"])["real"] == "per rev"
    for name in (*ds.data_vars, *ds.coords):  # CF attributes on every variable
        assert ds[name].attrs["long_name"] and ds[name].attrs["units"], name
    assert ds["real"].attrs["units"] == "per rev"
    assert "rotor speed" in ds.rotor_speed.attrs["long_name"]


def test_the_same_command_again_computes_nothing(ground_store, tmp_path):
    path, ds, _ = ground_store
    copy = tmp_path / "again.zarr"
    shutil.copytree(path, copy)
    summary: list = []
    again = study.run(GROUND, copy, workers=2, chunk=16, progress=False, summary=summary)
    assert summary[0].computed == 0 and summary[0].remaining == 0
    assert (again.run.values == 1).all()
    np.testing.assert_array_equal(again["real"].values, ds["real"].values)


def test_a_failing_point_is_recorded_with_its_message(tmp_path):
    spec = {
        "study": {"condition": "ground", "outputs": ["max_real"]},
        "axes": {"advance_ratio": [0.0, 0.1]},  # forward flight needs the condition air
    }
    ds = study.run(spec, tmp_path / "f.zarr", workers=1, chunk=1, progress=False).load()
    assert list(ds.status.values) == [0, 1]
    assert np.isfinite(ds.max_real.values[0]) and np.isnan(ds.max_real.values[1])
    assert "air" in str(ds.message.values[1]) and str(ds.message.values[0]) == ""


@pytest.mark.parametrize(
    ("change", "words"),
    [
        (lambda s: s["parameters"].update(blade_lenght=1.0), "blade_lenght"),
        (lambda s: s["study"].update(outputs=["max_real", "maximum"]), "maximum"),
        (lambda s: s["axes"].update(rotor_speed=[]), "empty"),
        (lambda s: s.update(sample={"n": 8, "bounds": {"rotor_speed": [0.9, 1.1]}}), "not both"),
        (lambda s: s["axes"].update(lag_frequency=[0.3, -1.0]), "lag_frequency"),
    ],
)
def test_a_bad_study_file_is_one_line_and_exit_2(tmp_path, capsys, change, words):
    spec = json.loads(json.dumps(GROUND))
    change(spec)
    file = tmp_path / "bad.toml"
    file.write_text(_toml(spec))
    store = tmp_path / "bad.zarr"
    assert main(["study", str(file), "--store", str(store)]) == 2
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) == 1 and words in error[0], error
    assert not store.exists()


def test_an_unwritable_store_and_another_study_are_refused_untouched(tmp_path, capsys):
    small = json.loads(json.dumps(GROUND))
    small["axes"] = {"interblade_stiffness": [0.0, 0.5]}
    file = tmp_path / "small.toml"
    file.write_text(_toml(small))
    assert main(["study", str(file), "--store", "/proc/nowhere/s.zarr"]) == 2
    assert "not writable" in capsys.readouterr().err
    store = tmp_path / "s.zarr"
    assert main(["study", str(file), "--store", str(store), "--workers", "1"]) == 0
    before = {p: p.read_bytes() for p in store.rglob("*") if p.is_file()}
    small["axes"] = {"interblade_stiffness": [0.0, 0.6]}  # another study file
    file.write_text(_toml(small))
    capsys.readouterr()
    assert main(["study", str(file), "--store", str(store)]) == 2
    assert "another study" in capsys.readouterr().err
    assert {p: p.read_bytes() for p in store.rglob("*") if p.is_file()} == before
    assert main(["study", str(file), "--store", str(store), "--restart", "--workers", "1"]) == 0
    assert study.open(store).interblade_stiffness.values[1] == 0.6


def _alive(processes):
    return [p for p in processes if p.is_running() and p.status() != psutil.STATUS_ZOMBIE]


def test_kill_9_then_the_same_command_resumes(tmp_path, ground_store):
    file = tmp_path / "ground.toml"
    file.write_text(_toml(GROUND))
    store = tmp_path / "killed.zarr"
    command = [sys.executable, "-m", "rotorbody.cli", "study", str(file), "--store", str(store)]
    command += ["--workers", "2", "--chunk", "4"]
    run = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    parent = psutil.Process(run.pid)
    children: list[psutil.Process] = []
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and run.poll() is None:
        children = parent.children(recursive=True) or children
        if (store / "status").exists():
            status = study.open(store).status.values
            if (status >= 0).sum() >= 20:
                break
        time.sleep(0.1)
    assert run.poll() is None, "the study ended before it could be killed"
    children = parent.children(recursive=True) or children
    run.send_signal(signal.SIGKILL)
    run.wait()
    first = study.open(store).load()
    done_before = first.status.values >= 0
    assert 0 < done_before.sum() < first.status.size
    time.sleep(10.0)
    survivors = _alive(children)
    for process in survivors:
        process.kill()
    assert not survivors, [p.cmdline() for p in survivors]

    done = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    final = study.open(store).load()
    assert (final.status.values == 0).all()
    assert (final.run.values[done_before] == 1).all()
    assert (final.run.values[~done_before] == 2).all()
    _, whole, _ = ground_store  # an uninterrupted run of the same study
    for name in ("max_real", "real", "frequency", "damping_ratio"):
        np.testing.assert_allclose(final[name].values, whole[name].values, rtol=0, atol=1e-12)


def _served(link: str) -> int:
    """The HTTP status of the dashboard's page (on 127.0.0.1)."""
    import urllib.request

    assert link.startswith("http://127.0.0.1:"), link
    with urllib.request.urlopen(link, timeout=30) as page:
        return page.status


def _dashboard_line(err: str) -> str:
    lines = [x for x in err.splitlines() if x.startswith("dask dashboard: ")]
    assert len(lines) == 1, err
    return lines[0].removeprefix("dask dashboard: ")


def test_the_local_clusters_dashboard_address_is_printed_and_served(tmp_path, capsys):
    with runner._client(None, None, 1) as engine:
        link = runner._dashboard_link(engine)
        assert link is not None and link.endswith("/status")
        assert _served(link) == 200
    small = {**GROUND, "axes": {"interblade_stiffness": [0.0, 0.5]}}
    file = tmp_path / "small.toml"
    file.write_text(_toml(small))
    capsys.readouterr()
    assert main(["study", str(file), "--store", str(tmp_path / "s.zarr"), "--workers", "1"]) == 0
    assert _dashboard_line(capsys.readouterr().err).startswith("http://127.0.0.1:")


def test_a_study_on_a_scheduler_and_workers_started_as_commands(tmp_path, capsys):
    small = json.loads(json.dumps(GROUND))
    small["axes"] = {"interblade_stiffness": [0.0, 0.5, 1.0], "rotor_speed": [0.9, 1.0]}
    file = tmp_path / "small.toml"
    file.write_text(_toml(small))
    scheduler_file = tmp_path / "scheduler.json"
    dask = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    env = {**os.environ, "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
    processes = [
        subprocess.Popen(
            [*dask, "--host", "127.0.0.1", "--port", "0", "--scheduler-file", str(scheduler_file)]
            + ["--dashboard-address", "127.0.0.1:0"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            env=env,
        )
    ]
    try:
        deadline = time.monotonic() + 60
        while not scheduler_file.exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        address = json.loads(scheduler_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        for _ in range(2):
            processes.append(
                subprocess.Popen(
                    [
                        sys.executable,
                        "-m",
                        "distributed.cli.dask_worker",
                        "--scheduler-file",
                        str(scheduler_file),
                        "--host",
                        "127.0.0.1",
                        "--nthreads",
                        "1",
                    ],
                    stdout=subprocess.DEVNULL,
                    stderr=subprocess.DEVNULL,
                    env=env,
                )
            )
        store = tmp_path / "remote.zarr"
        capsys.readouterr()
        code = main(["study", str(file), "--store", str(store), "--scheduler", address])
        assert code == 0
        assert _served(_dashboard_line(capsys.readouterr().err)) == 200  # the scheduler's
        remote = study.open(store).load()
        local = study.run(small, tmp_path / "local.zarr", workers=1, progress=False).load()
        assert (remote.status.values == 0).all()
        np.testing.assert_allclose(remote["real"].values, local["real"].values, rtol=0, atol=1e-12)
    finally:
        for process in processes[::-1]:
            process.terminate()
        for process in processes:
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()


def test_blocks_cover_the_design_once():
    shape = (7, 3, 5)
    sizes, parts = study.blocks(shape, 8)
    assert sizes == (1, 1, 5) or np.prod(sizes) <= 8
    seen = np.zeros(shape, dtype=int)
    for block in parts:
        seen[block.region] += 1
    assert (seen == 1).all()


def test_a_sampled_design_is_in_its_bounds_and_reproducible():
    spec = {
        "study": {"condition": "ground"},
        "sample": {
            "kind": "sobol",
            "n": 16,
            "seed": 3,
            "bounds": {"pitch_frequency": [0.5, 0.9], "roll_frequency": [0.6, 1.0]},
        },
    }
    one, two = study.load(spec).design(), study.load(spec).design()
    np.testing.assert_array_equal(one, two)
    assert one.shape == (16, 2)
    assert (one[:, 0] >= 0.5).all() and (one[:, 0] <= 0.9).all()
    assert (one[:, 1] >= 0.6).all() and (one[:, 1] <= 1.0).all()


def test_the_python_api_takes_a_toml_path(tmp_path):
    file = tmp_path / "s.toml"
    small = json.loads(json.dumps(GROUND))
    small["axes"] = {"interblade_stiffness": [0.2]}
    file.write_text(_toml(small))
    loaded = study.load(file)
    assert loaded.text == file.read_text() and loaded.shape == (1,)
    assert study.load(small).key == loaded.key  # the same study, whatever its form
    assert Path(file).exists()


def test_sobol_indices_of_the_ishigami_function_match_the_closed_form():
    # Ishigami & Homma (1990), a = 7, b = 0.1 on [-pi, pi]^3: the variances of Sobol (1993)
    # in closed form (Saltelli et al., Global Sensitivity Analysis: The Primer, 2008, 4.6)
    from SALib.test_functions import Ishigami

    a, b = 7.0, 0.1
    v1 = 0.5 * (1 + b * np.pi**4 / 5) ** 2
    v2 = a**2 / 8
    vt3 = 8 * b**2 * np.pi**8 / 225
    total = a**2 / 8 + b * np.pi**4 / 5 + b**2 * np.pi**8 / 18 + 0.5
    exact = {
        "x1": (v1 / total, (v1 + vt3) / total),
        "x2": (v2 / total, v2 / total),
        "x3": (0.0, vt3 / total),
    }
    bounds = {name: [-np.pi, np.pi] for name in exact}
    design = study.saltelli_design(bounds, 2048, seed=7)
    indices = study.sobol_indices(bounds, Ishigami.evaluate(design), seed=7)
    for name, (first, whole) in exact.items():
        got = indices[name]
        assert abs(got["S1"] - first) <= max(got["S1_conf"], 1e-3), (name, got, first)
        assert abs(got["ST"] - whole) <= max(got["ST_conf"], 1e-3), (name, got, whole)


def test_rotorbody_study_sobol_on_a_saltelli_design(tmp_path, capsys):
    spec = {
        "study": {"condition": "ground", "outputs": ["max_real"]},
        "parameters": {"lock_number": 0.0, "interblade_stiffness": 0.2},
        "sample": {
            "kind": "saltelli",
            "n": 8,
            "seed": 1,
            "bounds": {"pitch_frequency": [0.4, 0.8], "lag_frequency": [0.3, 0.5]},
        },
    }
    file = tmp_path / "s.toml"
    file.write_text(_toml(spec))
    store = tmp_path / "s.zarr"
    assert main(["study", str(file), "--store", str(store), "--workers", "1"]) == 0
    ds = study.open(store)
    assert ds.status.size == 8 * (2 * 2 + 2)
    capsys.readouterr()
    assert main(["study", "sobol", str(store), "--json"]) == 0
    indices = json.loads(capsys.readouterr().out)
    assert set(indices) == {"pitch_frequency", "lag_frequency"}
    expected = study.sobol_indices(spec["sample"]["bounds"], ds.max_real.values, seed=1)
    assert indices == expected
    assert main(["study", "sobol", str(store), "--output", "real"]) == 2


def test_study_plot_draws_a_map_and_a_line_and_refines_the_boundary(tmp_path, ground_store, capsys):
    from rotorbody.analysis import modes
    from rotorbody.model.params import RotorBodyParameters

    path, _, _ = ground_store
    figure = tmp_path / "map.png"
    command = ["study", "plot", str(path), "--x", "interblade_stiffness", "--y", "rotor_speed"]
    assert main([*command, "--out", str(tmp_path / "missing" / "map.png")]) == 2
    assert "--out " in capsys.readouterr().err  # the option the path came from
    assert main([*command, "--out", str(figure)]) == 0
    assert figure.stat().st_size > 10_000
    line = tmp_path / "line.png"
    assert (
        main(
            [
                "study",
                "plot",
                str(path),
                "--x",
                "rotor_speed",
                "--output",
                "real",
                "--mode",
                "lag regressive",
                "--out",
                str(line),
            ]
        )
        == 0
    )
    assert line.exists()
    points = study.boundary(path, "interblade_stiffness", keep=("rotor_speed",))
    assert points  # the baseline crosses its ground-resonance boundary in this grid
    for point in points[:3]:  # max_real vanishes there (to the root finder's step)
        params = RotorBodyParameters.from_mapping({"lag_damping": 0.01, **point})
        assert abs(modes(params, "ground").max_real) < 1e-4
    worst = study.boundary(path, "rotor_speed")  # the worst over omega_h vanishes there
    assert worst and set(worst[0]) == {"rotor_speed"}
    assert main([*command, "--mode", "x", "--output", "real", "--out", str(figure)]) == 2


def test_an_in_vacuo_max_real_study_takes_the_batched_path_and_equals_modes():
    # one batched MBC analysis per chunk (rotorbody.stability.stability_map.max_real_many) against
    # the point-by-point labelled modes
    from rotorbody.analysis import modes
    from rotorbody.model.params import RotorBodyParameters

    spec = {
        "study": {"condition": "ground", "outputs": ["max_real"]},
        "parameters": {"lock_number": 0.0},
        "axes": {"interblade_stiffness": [0.0, 0.4, 0.8], "lag_frequency": [0.3, 0.5]},
    }
    loaded = study.load(spec)
    points = [loaded.values_at(i) for i in np.ndindex(*loaded.shape)]
    batched = evaluation._batched_max_real(loaded, points)
    assert batched is not None and (batched["status"] == 0).all()
    for values, got in zip(points, batched["max_real"], strict=True):
        expected = modes(RotorBodyParameters.from_mapping({"lock_number": 0.0, **values}))
        assert got == pytest.approx(expected.max_real, abs=1e-12)
    with_thrust = study.load({**spec, "parameters": {}})
    assert evaluation._batched_max_real(with_thrust, points) is None  # hover trims: point by point


def test_trim_and_loads_studies_equal_the_analyses(tmp_path):
    # rotorbody trim / loads at each point (rotorbody.analysis.trim and loads)
    from rotorbody.analysis import loads, trim
    from rotorbody.model.params import RotorBodyParameters

    axes = {"interblade_stiffness": [0.4, 0.8]}

    def flight_study(analysis: str, outputs: list[str]):
        spec = {
            "study": {"analysis": analysis, "condition": "air", "outputs": outputs},
            "parameters": {"advance_ratio": 0.2},
            "axes": axes,
        }
        return study.run(spec, tmp_path / f"{analysis}.zarr", workers=1, progress=False).load()

    trims = flight_study("trim", ["collective", "pitch_attitude"])
    forces = flight_study("loads", ["lag_root_moment_amplitude"])
    assert "mode" not in trims.dims and (trims.status.values == 0).all()
    previous = None  # a chunk's trims continue from the last point's (modes_many's rule)
    for k, w in enumerate(axes["interblade_stiffness"]):
        p = RotorBodyParameters(advance_ratio=0.2, interblade_stiffness=w)
        expected = trim(p, "air", start=previous)
        assert trims.collective.values[k] == pytest.approx(expected.controls.collective, abs=1e-12)
        assert trims.pitch_attitude.values[k] == pytest.approx(expected.attitude[0], abs=1e-12)
        alone = trim(p, "air")  # from its own start: the same trim to Newton's tolerance
        assert trims.collective.values[k] == pytest.approx(alone.controls.collective, abs=1e-10)
        moment = loads(p, start=previous).lag_root_moment
        half = 0.5 * (moment.max() - moment.min())
        assert forces.lag_root_moment_amplitude.values[k] == pytest.approx(half, abs=1e-12)
        assert (len(expected.history) < len(alone.history)) == (previous is not None)
        previous = expected
    with pytest.raises(study.StudyError, match="valid are collective"):
        study.load({"study": {"analysis": "trim", "outputs": ["max_real"]}, "axes": axes})


def test_restart_never_deletes_a_folder_that_is_not_a_study_store(tmp_path, capsys):
    folder = tmp_path / "precious"
    folder.mkdir()
    (folder / "thesis.tex").write_text("years of work")
    spec = tmp_path / "s.toml"
    spec.write_text(_toml({"study": {}, "axes": {"interblade_stiffness": [0.2]}}))
    assert main(["study", str(spec), "--store", str(folder), "--restart"]) == 2
    assert "not a study's store" in capsys.readouterr().err
    assert (folder / "thesis.tex").read_text() == "years of work"
    assert main(["study", str(spec), "--store", str(folder)]) == 2  # nor is it resumed
    assert (folder / "thesis.tex").exists()


def test_field_of_takes_each_outputs_worst_case_over_the_other_axes():
    # the worst case of a stability output over an axis: the largest real part, the smallest
    # damping ratio (a damping ratio's largest value would be the best case)
    import xarray as xr

    grid = (("x", "y", "mode"), np.array([[[0.1], [-0.2]], [[-0.3], [-0.4]]]))
    ds = xr.Dataset(
        {
            "real": grid,
            "damping_ratio": (grid[0], -grid[1]),
            "status": (("x", "y"), np.zeros((2, 2), dtype=np.int8)),
        },
        coords={"x": [0.0, 1.0], "y": [0.0, 1.0], "mode": ["lag regressive"]},
    )
    real = study.field_of(ds, "real", "lag regressive", keep=("x",))
    ratio = study.field_of(ds, "damping_ratio", "lag regressive", keep=("x",))
    np.testing.assert_array_equal(real.values, [0.1, -0.3])
    np.testing.assert_array_equal(ratio.values, [-0.1, 0.3])


def test_a_limit_cycle_study_gives_the_branch_s_cycles_at_each_point(tmp_path):
    # the subcritical saturating damper of tests/test_branches.py: at 1.5 x critical zeta_IB
    # the zero state is stable, the unstable cycle (lag 0.0527 rad) is the threshold and the
    # large stable cycle (0.2692) the limit cycle; at 0.9 x critical the zero state is
    # unstable (threshold 0) and the one cycle is the large stable one (0.3319). The study's
    # branch spans [zeta / 4, 4 zeta] about each point; its cycles equal those of the tests'
    # branch over [0.5, 4] x critical within 1e-10 (measured 5.9e-12: both are roots of the
    # same balance at the point)
    from test_branches import SUBCRITICAL, SUBCRITICAL_DAMPING, subcritical_branch

    from rotorbody.dynamics.branches import harmonic_balance_cycles

    values = [1.5 * SUBCRITICAL_DAMPING, 0.9 * SUBCRITICAL_DAMPING, 0.5 * SUBCRITICAL_DAMPING]
    spec = {
        "study": {
            "analysis": "limit_cycles",
            "condition": "hub",
            "outputs": ["limit_cycle_lag", "threshold_lag", "cycle_count"],
        },
        "parameters": {  # the rotor's departures from the defaults
            name: value
            for name, value in SUBCRITICAL.as_dict().items()
            if value != type(SUBCRITICAL)().as_dict()[name]
        },
        "axes": {"interblade_damping": values},
    }
    ds = study.run(spec, tmp_path / "cycles.zarr", workers=1, progress=False).load()
    # at 0.5 x critical the span [zeta / 4, 4 zeta] ends below the upper fold: the branch
    # leaves it unstable, with no stable cycle at the point, and the point fails saying so
    # (not 0: the large cycle is beyond what was computed)
    assert ds.status.values.tolist() == [0, 0, 1], ds.message.values
    assert "without a stable cycle there" in str(ds.message.values[2])
    branch = subcritical_branch()
    unstable, stable = harmonic_balance_cycles(SUBCRITICAL, branch, values[0])
    (large,) = harmonic_balance_cycles(SUBCRITICAL, branch, values[1])
    assert ds.cycle_count.values[:2].tolist() == [2, 1]
    assert ds.limit_cycle_lag.values[0] == pytest.approx(stable.lag_amplitude, abs=1e-10)
    assert ds.threshold_lag.values[0] == pytest.approx(unstable.lag_amplitude, abs=1e-10)
    assert large.stable
    assert ds.limit_cycle_lag.values[1] == pytest.approx(large.lag_amplitude, abs=1e-10)
    assert ds.threshold_lag.values[1] == 0.0
    with pytest.raises(study.StudyError, match="condition='ground' for analysis limit_cycles"):
        study.load({**spec, "study": {**spec["study"], "condition": "ground"}})
    with pytest.raises(study.StudyError, match="lock_number=7 for analysis limit_cycles"):
        study.load({**spec, "parameters": {**spec["parameters"], "lock_number": 7.0}})


def test_a_threshold_map_with_infinite_points_is_drawn_without_them(tmp_path):
    # threshold_lag is inf where nothing is unstable: left out and counted in the title, on a
    # sequential map (its sign is no verdict), in a line and in a map
    import rotorbody.plots as plots

    def dataset(values, dims, coords):
        status = np.zeros(np.shape(values), dtype=np.int8)
        return xr.Dataset(
            {"threshold_lag": (dims, values), "status": (dims, status)}, coords=coords
        )

    line = dataset([0.0, 0.02, np.inf], ("x",), {"x": [0.1, 0.2, 0.3]})
    values = [[0.0, 0.02, np.inf], [0.0, 0.05, 0.08]]
    grid = dataset(values, ("x", "y"), {"x": [0.1, 0.2], "y": [0.5, 0.6, 0.7]})
    saved = []
    real_save = plots._save_atomic

    def keep(fig, path):  # the figure as written, for its title and data
        saved.append(fig)
        real_save(fig, path)

    plots._save_atomic = keep
    try:
        plots.plot_study(line, str(tmp_path / "line.png"), "x", None, "threshold_lag", None)
        plots.plot_study(grid, str(tmp_path / "map.png"), "x", "y", "threshold_lag", None)
    finally:
        plots._save_atomic = real_save
    drawn_line, drawn_map = (fig.axes[0] for fig in saved)
    for ax in (drawn_line, drawn_map):
        assert "not drawn: 1 points at inf" in ax.get_title()
    assert np.isfinite(drawn_line.lines[0].get_ydata()).sum() == 2
    assert not drawn_line.lines[1:]  # no zero line: the sign is no verdict
    mesh = drawn_map.collections[0]
    assert mesh.get_cmap().name == "viridis" and not np.isinf(mesh.get_array()).any()
