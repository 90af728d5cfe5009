"""The report under faults: kill -9, stale temporaries, corrupt data, partial runs, two
writers (docs/reliability.md has the table).

References: the report's own contract in issue 17 (workers die with their parent; stale
temporary files removed on the next run; an unreadable cached dataset recomputed with a
one-line notice; the manifest updated after every figure; ``--only`` keeps the other current
figures; a second concurrent report into one ``--out`` refused).
"""

import fcntl
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import psutil
import pytest
import xarray as xr

from rotorbody.cli import main
from rotorbody.report.build import build_report

CHEAP = ["hammond1974", "structural-coupling"]  # two figures of about a second each


def _alive(processes):
    return [p for p in processes if p.is_running() and p.status() != psutil.STATUS_ZOMBIE]


def test_kill_9_leaves_no_worker_behind_and_the_next_run_is_clean(tmp_path):
    # fig13 spreads its sweep over the Dask workers; kill the report once they are computing
    out = tmp_path / "report"
    env = {**os.environ, "ROTORBODY_WORKERS": "2"}
    command = [sys.executable, "-m", "rotorbody.cli", "report", "--quick", "--only", "fig13"]
    report = subprocess.Popen(
        [*command, "--out", str(out)], env=env, stderr=subprocess.PIPE, stdout=subprocess.PIPE
    )
    parent = psutil.Process(report.pid)
    children: list[psutil.Process] = []
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and report.poll() is None:
        children = parent.children(recursive=True)
        workers = [c for c in children if "python" in c.name().lower()]
        if len(workers) >= 2 and (out / "figures").exists():
            break
        time.sleep(0.2)
    assert report.poll() is None, "the report ended before the workers started"
    time.sleep(2.0)  # the workers are now inside the sweep
    children = parent.children(recursive=True)
    assert len(children) >= 2, children
    report.send_signal(signal.SIGKILL)
    report.wait()
    time.sleep(10.0)
    survivors = _alive(children)
    for process in survivors:  # do not leave them to the next test either
        process.kill()
    assert not survivors, [p.cmdline() for p in survivors]

    # a run killed between a write and its rename leaves temporaries: the next run removes them
    stale = [out / "data" / ".fig13.nc.abc123.tmp", out / "data" / "tmpq1w2e3.nc"]
    for path in stale:
        path.write_bytes(b"half a file")
    done = subprocess.run(
        [*command, "--out", str(out)], env=env, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stderr
    assert "temporary file(s) left" in done.stderr
    assert not [p for p in stale if p.exists()]
    # the data of the run after the kill are those of a run never killed
    clean = tmp_path / "clean"
    done = subprocess.run(
        [*command, "--out", str(clean)], env=env, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stderr
    _assert_same_data(
        xr.load_dataset(out / "data" / "fig13.nc", engine="scipy"),
        xr.load_dataset(clean / "data" / "fig13.nc", engine="scipy"),
    )


def _assert_same_data(a: xr.Dataset, b: xr.Dataset) -> None:
    """The same variables, coordinates and attributes, every value within 1e-12 (a
    recomputation is deterministic: measured identical, 0.0)."""
    assert set(a.data_vars) == set(b.data_vars) and set(a.coords) == set(b.coords)
    for name in [*a.data_vars, *a.coords]:
        x, y = a[name].values, b[name].values
        if x.dtype.kind in "fc":
            np.testing.assert_allclose(x, y, rtol=0, atol=1e-12, err_msg=name)
        else:
            np.testing.assert_array_equal(x, y, err_msg=name)
    assert a.attrs == b.attrs


@pytest.fixture(scope="module")
def cheap_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("cheap")
    assert main(["report", "--quick", "--only", ",".join(CHEAP), "--out", str(out)]) == 0
    return out


@pytest.mark.parametrize(
    "damage",
    [
        lambda data: data[: len(data) // 2],  # truncated
        lambda data: b"",  # empty
        lambda data: b"\x89garbage" * 40,  # not NetCDF at all
    ],
    ids=["truncated", "empty", "garbage"],
)
def test_an_unreadable_dataset_is_recomputed_with_a_notice(cheap_report, damage, capsys):
    path = cheap_report / "data" / "hammond1974.nc"
    before = xr.load_dataset(path, engine="scipy")
    path.write_bytes(damage(path.read_bytes()))
    assert main(["report", "--quick", "--only", "hammond1974", "--out", str(cheap_report)]) == 0
    err = capsys.readouterr().err
    assert "is unreadable" in err and "computing it again" in err
    assert len([line for line in err.splitlines() if "unreadable" in line]) == 1
    ds = xr.load_dataset(path, engine="scipy")
    assert ds.attrs["figure"] == "hammond1974"
    _assert_same_data(ds, before)  # the recomputed data are the data from before the damage
    manifest = json.loads((cheap_report / "manifest.json").read_text())
    assert manifest["figures"]["hammond1974"]["cached"] is False


def test_only_keeps_the_other_current_figures(cheap_report):
    # the cheap report holds two figures; a run of one of them keeps the other in every file
    assert main(["report", "--quick", "--only", CHEAP[1], "--out", str(cheap_report)]) == 0
    manifest = json.loads((cheap_report / "manifest.json").read_text())
    assert set(manifest["figures"]) == set(CHEAP)
    assert manifest["figures"]["hammond1974"]["kept"] is True
    claims = {row["figure"] for row in json.loads((cheap_report / "claims.json").read_text())}
    assert len(claims) == 2, claims
    page = (cheap_report / "report.md").read_text()
    assert "![hammond1974]" in page and "![structural-coupling]" in page
    # a figure whose data are no longer current (here: removed) leaves the report
    (cheap_report / "data" / "hammond1974.nc").unlink()
    assert main(["report", "--quick", "--only", CHEAP[1], "--out", str(cheap_report)]) == 0
    manifest = json.loads((cheap_report / "manifest.json").read_text())
    assert set(manifest["figures"]) == {CHEAP[1]}
    assert "![hammond1974]" not in (cheap_report / "report.md").read_text()


def test_the_manifest_is_written_after_every_figure(tmp_path):
    out = tmp_path / "report"
    seen = []

    def progress(message):
        if message.startswith("[2/2]") and message.endswith("..."):
            seen.append(set(json.loads((out / "manifest.json").read_text())["figures"]))

    build_report(out, quick=True, only=CHEAP, progress=progress)
    assert seen == [{CHEAP[0]}]  # the first figure was on disk before the second began


def test_a_second_report_into_the_same_directory_is_refused(tmp_path, capsys):
    out = tmp_path / "busy"
    out.mkdir()
    with open(out / ".lock", "a+") as held:  # what a running report holds
        fcntl.flock(held, fcntl.LOCK_EX)
        held.write("4242")
        held.flush()
        assert main(["report", "--quick", "--only", CHEAP[0], "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "in use by another report" in err and "--out" in err
    assert not (out / "report.html").exists()
    assert main(["report", "--quick", "--only", CHEAP[0], "--out", str(out)]) == 0  # released


def test_a_killed_run_with_its_lock_file_left_behind_does_not_block(tmp_path):
    # flock dies with its process: the file a killed report leaves is no lock at all
    out = tmp_path / "left"
    out.mkdir()
    (out / ".lock").write_text("999999")
    assert main(["report", "--quick", "--only", CHEAP[0], "--out", str(out)]) == 0
    assert Path(out / "report.html").exists()


def _point_files(out):
    return list((out / ".points").glob("*/*.pickle"))


def test_a_killed_report_resumes_from_the_points_it_finished(tmp_path):
    # issue 19: the report's sweeps keep each finished point (rotorbody/report/figures/
    # _parallel.py, KeptTasks) until the figure's data are written
    out, whole = tmp_path / "killed", tmp_path / "whole"
    env = {**os.environ, "ROTORBODY_WORKERS": "2"}
    command = [sys.executable, "-m", "rotorbody.cli", "report", "--quick", "--only", "fig8-9"]
    report = subprocess.Popen(
        [*command, "--out", str(out)], env=env, stderr=subprocess.PIPE, stdout=subprocess.PIPE
    )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and report.poll() is None and len(_point_files(out)) < 3:
        time.sleep(0.02)
    assert report.poll() is None, "the report ended before it could be killed"
    report.send_signal(signal.SIGKILL)
    report.wait()
    kept = len(_point_files(out))
    assert kept >= 3
    done = subprocess.run(
        [*command, "--out", str(out)], env=env, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stderr
    resumed = [line for line in done.stderr.splitlines() if "resumed" in line]
    assert resumed and int(resumed[0].split()[1]) >= kept, done.stderr
    assert not _point_files(out)  # the figure's data written: its points are dropped
    assert main(["report", "--quick", "--only", "fig8-9", "--out", str(whole)]) == 0
    a = xr.load_dataset(out / "data" / "fig8-9.nc", engine="scipy")
    b = xr.load_dataset(whole / "data" / "fig8-9.nc", engine="scipy")
    _assert_same_data(a, b)


def test_kept_points_are_verified_and_a_damaged_one_recomputed(tmp_path, monkeypatch):
    import operator

    from rotorbody.report.figures._parallel import parallel_map, tasks_kept_in

    monkeypatch.setenv("ROTORBODY_WORKERS", "1")
    pairs = [(k, k) for k in range(5)]
    with tasks_kept_in(tmp_path) as kept:
        assert parallel_map(operator.mul, pairs) == [0, 1, 4, 9, 16]
    files = sorted(tmp_path.glob("*.pickle"))
    assert kept.found == 0 and len(files) == 5
    files[0].write_bytes(files[0].read_bytes()[:-1] + b"\x00")  # a damaged file
    with tasks_kept_in(tmp_path) as kept:
        assert parallel_map(operator.mul, pairs) == [0, 1, 4, 9, 16]
    assert kept.found == 4  # the damaged one recomputed, the others taken
    with tasks_kept_in(tmp_path) as kept:
        assert parallel_map(operator.mul, pairs) == [0, 1, 4, 9, 16]
    assert kept.found == 5
