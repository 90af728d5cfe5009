"""Studies that cannot be silently wrong (rotorbody/studies/, issue 32): damaged chunks are
found by every reader and recomputed by the resume; one writer per store; a full disk and a
lost scheduler end in one line and resume; a killed worker's tasks are computed again; a study
too large for a store is refused before any work.

Every scheduler and worker here listens on 127.0.0.1 only.
"""

from __future__ import annotations

import contextlib
import errno
import io
import json
import os
import shutil
import signal
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
import psutil
import pytest
from test_study import _toml  # the study dicts as TOML files

from rotorbody import studies
from rotorbody.cli import main
from rotorbody.engine import in_process_cluster

VACUO = {  # in vacuo over a small grid, per point and per mode: 6 x 4 points, chunks of 4
    "study": {"analysis": "modes", "outputs": ["max_real", "frequency"]},
    "parameters": {"lock_number": 0.0, "lag_damping": 0.02},
    "axes": {
        "interblade_stiffness": {"start": 0.0, "stop": 0.5, "num": 6},
        "rotor_speed": [0.8, 0.9, 1.0, 1.1],
    },
}
HOVER = {  # with thrust (a hover trim a point): slow enough to interrupt, 120 points
    "study": {"analysis": "modes", "condition": "ground", "outputs": ["max_real"]},
    "parameters": {"lag_damping": 0.01},
    "axes": {
        "interblade_stiffness": {"start": 0.0, "stop": 1.5, "num": 12},
        "rotor_speed": {"start": 0.8, "stop": 1.1, "num": 10},
    },
}


def _run(spec, store, **options):
    with in_process_cluster() as cluster:
        from distributed import Client

        with Client(cluster) as client:
            return studies.run(spec, store, client, progress=False, **{"chunk": 4, **options})


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """An undamaged, uninterrupted store of VACUO."""
    path = tmp_path_factory.mktemp("reference") / "vacuo.zarr"
    return path, _run(VACUO, path).load()


def _cli(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def _flip(path: Path, array: str, index: str) -> str:
    """Three bytes of one chunk file changed (a bit rot the size the issue measured)."""
    chunk = path / array / "c" / Path(*index.split("/"))
    data = bytearray(chunk.read_bytes())
    middle = len(data) // 2
    data[middle : middle + 3] = bytes(b ^ 0xFF for b in data[middle : middle + 3])
    chunk.write_bytes(bytes(data))
    return f"{array}/c/{index}"


def test_a_bit_flip_is_found_by_every_reader_and_repaired_by_the_resume(
    tmp_path, reference, capsys
):
    source, whole = reference
    store = tmp_path / "damaged.zarr"
    shutil.copytree(source, store)
    damaged = [_flip(store, "max_real", "0/0"), _flip(store, "status", "2/0")]

    with pytest.raises(studies.StudyError, match=r"chunk max_real/c/0/0 \(and 1 more\)"):
        studies.open(store)
    verification = studies.verify_store(store)
    assert sorted(d.key for d in verification.damaged) == sorted(damaged)
    code, out, _ = _cli(["study", "verify", str(store)])
    assert code == 1 and "2 damaged (max_real/c/0/0, status/c/2/0)" in out
    figure = tmp_path / "map.png"
    plot = ["study", "plot", str(store), "--x", "interblade_stiffness", "--out", str(figure)]
    code, _, err = _cli(plot)
    assert code == 2 and len(err.splitlines()) == 1 and "is damaged" in err
    assert not figure.exists()

    capsys.readouterr()
    repaired = _run(VACUO, store).load()
    said = capsys.readouterr().err
    assert "2 damaged chunk(s)" in said and "2 block(s) will be computed again" in said
    assert studies.verify_store(store).ok
    assert (repaired.status.values == 0).all()
    for name in ("max_real", "frequency"):  # the same numbers as the run never damaged
        np.testing.assert_array_equal(repaired[name].values, whole[name].values)
    again = repaired.run.values == 2  # the two damaged blocks, rows 0 and 2 (blocks of 1 x 4)
    assert again[[0, 2]].all() and not again[[1, 3, 4, 5]].any()


def test_a_damaged_sample_is_refused_by_the_sobol_indices(tmp_path):
    spec = {
        "study": {"analysis": "modes", "outputs": ["max_real"]},
        "parameters": {"lock_number": 0.0, "lag_damping": 0.02},
        "sample": {
            "kind": "saltelli",
            "n": 8,
            "seed": 3,
            "bounds": {"pitch_frequency": [0.5, 0.9], "roll_frequency": [0.6, 1.0]},
        },
    }
    store = tmp_path / "sobol.zarr"
    _run(spec, store)
    assert _cli(["study", "sobol", str(store), "--json"])[0] == 0
    _flip(store, "max_real", "1")
    code, out, err = _cli(["study", "sobol", str(store)])
    assert code == 2 and out == "" and "chunk max_real/c/1 is damaged" in err


def test_a_sampled_design_is_written_part_by_part_as_the_whole_design(tmp_path):
    # the store's coordinates are the design's rows, drawn in parts of COORDINATE_CHUNK from
    # one generator: the same numbers as Study.design() drawn at once
    for kind in ("sobol", "random", "lhs"):
        spec = {
            "study": {"analysis": "modes", "outputs": ["max_real"]},
            "parameters": {"lock_number": 0.0},
            "sample": {
                "kind": kind,
                "n": 40,
                "seed": 5,
                "bounds": {"pitch_frequency": [0.5, 0.9], "roll_frequency": [0.6, 1.0]},
            },
        }
        study = studies.load(spec)
        parts = np.vstack(list(study.design_parts(7)))
        np.testing.assert_array_equal(parts, study.design())


def _holder(store: Path, spec: dict, tmp_path: Path) -> subprocess.Popen:
    file = tmp_path / "hover.toml"
    file.write_text(_toml(spec))
    command = [sys.executable, "-m", "rotorbody.cli", "study", str(file), "--store", str(store)]
    return subprocess.Popen(
        [*command, "--workers", "1", "--chunk", "2"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )


def _wait_for(predicate, what: str, timeout: float = 120.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.1)
    raise AssertionError(f"timed out waiting for {what}")


def _stored(store: Path) -> int:
    if not (store / "status" / "zarr.json").exists():
        return 0
    return int((studies.open(store, verify=False).status.values >= 0).sum())


def test_a_second_command_on_the_same_store_exits_2_and_a_killed_ones_lock_does_not_block(
    tmp_path,
):
    store = tmp_path / "hover.zarr"
    first = _holder(store, HOVER, tmp_path)
    try:
        lock = tmp_path / "hover.zarr.lock"
        _wait_for(lambda: lock.exists() and lock.read_text() == str(first.pid), "the lock")
        file = tmp_path / "hover.toml"
        start = time.monotonic()
        code, _, err = _cli(["study", str(file), "--store", str(store), "--workers", "1"])
        assert code == 2 and time.monotonic() - start < 10  # at once, not after the first
        assert f"is in use by another study command (process {first.pid})" in err
        _wait_for(lambda: _stored(store) >= 4, "the first points")
        for child in psutil.Process(first.pid).children(recursive=True):
            child.kill()
        first.send_signal(signal.SIGKILL)
        first.wait()
    finally:
        if first.poll() is None:
            first.kill()
    kept = _stored(store)
    assert 0 < kept < 120
    again = ["study", str(file), "--store", str(store), "--workers", "2", "--chunk", "2"]
    code, _, err = _cli(again)
    assert code == 0, err  # the lock died with its holder
    final = studies.open(store).load()
    assert (final.status.values == 0).all() and int((final.run.values == 1).sum()) == kept


class _FullDisk:
    """zarr's atomic file write raising ENOSPC for the files whose path ``when`` accepts."""

    def __init__(self, monkeypatch, when):
        import zarr.storage._local as local

        self.real, self.when, self.calls = local._put, when, 0
        monkeypatch.setattr(local, "_put", self)

    def __call__(self, path, value, exclusive=False):
        if self.when(Path(path), self):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
        return self.real(path, value, exclusive=exclusive)


def test_a_full_disk_at_creation_gives_one_line_and_leaves_no_partial_store(tmp_path, monkeypatch):
    store = tmp_path / "full.zarr"
    file = tmp_path / "vacuo.toml"
    file.write_text(_toml(VACUO))
    _FullDisk(monkeypatch, lambda path, _: True)
    code, out, err = _cli(["study", str(file), "--store", str(store), "--workers", "1"])
    assert code == 4 and out == "" and len(err.splitlines()) == 1, err
    assert "No space left on device" in err and "free on its filesystem" in err
    assert "run the same command again" in err
    assert not store.exists() and not (tmp_path / "full.zarr.creating").exists()


def test_a_full_disk_mid_run_stops_with_one_line_and_the_store_resumes(
    tmp_path, monkeypatch, reference
):
    _, whole = reference
    store = tmp_path / "full.zarr"

    def third_block(path: Path, disk) -> bool:  # the status of the third block written
        if path.parts[-4:-2] == ("status", "c"):
            disk.calls += 1
            return disk.calls >= 3
        return False

    full = _FullDisk(monkeypatch, third_block)
    with pytest.raises(studies.StudyInterrupted, match=r"No space left on device while writing"):
        _run(VACUO, store)
    assert studies.verify_store(store).ok  # the atomic writes left no partial chunk
    stored = _stored(store)
    assert stored == 8  # two blocks of 4 points
    monkeypatch.setattr("zarr.storage._local._put", full.real)  # space is back
    final = _run(VACUO, store).load()
    assert (final.status.values == 0).all()
    np.testing.assert_array_equal(final.max_real.values, whole.max_real.values)


def _scheduler(tmp_path: Path, *options: str) -> tuple[subprocess.Popen, str]:
    scheduler_file = tmp_path / "scheduler.json"
    process = subprocess.Popen(
        [sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1"]
        + ["--port", "0", "--scheduler-file", str(scheduler_file), *options],  # any free port
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    _wait_for(scheduler_file.exists, "the scheduler file", 60)
    address = json.loads(scheduler_file.read_text())["address"]
    assert address.startswith("tcp://127.0.0.1:")
    return process, address


def _worker(address: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "distributed.cli.dask_worker", address, "--host", "127.0.0.1"]
        + ["--nthreads", "1", "--no-dashboard"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )


def _stop(processes: list[subprocess.Popen]) -> None:
    for process in processes:
        with contextlib.suppress(psutil.NoSuchProcess):
            for child in psutil.Process(process.pid).children(recursive=True):
                child.kill()
        process.kill()
        process.wait(timeout=30)


def _remote_study(tmp_path: Path, address: str) -> tuple[list[str], Path, subprocess.Popen]:
    """HOVER as a ``rotorbody study`` command on the scheduler at ``address``: the command
    (without its engine options), the store and the running process."""
    store = tmp_path / "hover.zarr"
    file = tmp_path / "hover.toml"
    file.write_text(_toml(HOVER))
    command = [sys.executable, "-m", "rotorbody.cli", "study", str(file), "--store", str(store)]
    study = subprocess.Popen(
        [*command, "--scheduler", address, "--chunk", "2"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    return command, store, study


def test_a_lost_scheduler_gives_one_line_exit_4_and_the_same_command_resumes(tmp_path):
    scheduler, address = _scheduler(tmp_path, "--no-dashboard")
    workers = [_worker(address)]
    try:
        command, store, study = _remote_study(tmp_path, address)
        _wait_for(lambda: _stored(store) >= 6, "the first points")
        scheduler.send_signal(signal.SIGKILL)
        _, err = study.communicate(timeout=180)
    finally:
        _stop([*workers, scheduler])
    assert study.returncode == 4, err
    lines = [x for x in err.splitlines() if x and not x.startswith("  study points [")]
    assert len(lines) == 1, err  # no traceback, no asyncio noise, no dashboard line
    assert lines[0].startswith("rotorbody: interrupted: the Dask scheduler was lost")
    kept = _stored(store)
    assert f"{kept} of 120 points are stored: the same command resumes" in lines[0]
    again = [*command, "--workers", "2", "--chunk", "2"]
    done = subprocess.run(again, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    final = studies.open(store).load()
    assert (final.status.values == 0).all()


def test_a_killed_worker_leaves_every_point_computed_exactly_once(tmp_path):
    scheduler, address = _scheduler(tmp_path, "--dashboard-address", "127.0.0.1:0")
    workers = [_worker(address), _worker(address)]
    try:
        _, store, study = _remote_study(tmp_path, address)
        _wait_for(lambda: _stored(store) >= 10, "the first points")
        victim = psutil.Process(workers[0].pid)
        for process in [*victim.children(recursive=True), victim]:
            process.kill()  # kill -9, mid-task: its tasks go back to the scheduler
        _, err = study.communicate(timeout=600)
    finally:
        _stop([*workers, scheduler])
    assert study.returncode == 0, err
    final = studies.open(store).load()
    assert (final.status.values == 0).all() and (final.run.values == 1).all()
    reference = studies.run(HOVER, tmp_path / "local.zarr", workers=2, progress=False).load()
    np.testing.assert_allclose(final.max_real.values, reference.max_real.values, rtol=0, atol=1e-12)


def test_a_grid_of_10_to_the_10_points_is_refused_before_any_allocation(tmp_path):
    spec = {
        "study": {"analysis": "modes", "outputs": ["max_real"]},
        "parameters": {"lock_number": 0.0},
        "axes": {
            "interblade_stiffness": {"start": 0.0, "stop": 1.0, "num": 100000},
            "lag_frequency": {"start": 0.2, "stop": 0.6, "num": 100000},
        },
    }
    store = tmp_path / "huge.zarr"
    tracemalloc.start()
    try:
        with pytest.raises(studies.StudyError) as refused:
            studies.run(spec, store, progress=False)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    line = str(refused.value)
    assert "1e+10 points" in line and "GB uncompressed" in line and "days on one core" in line
    assert "more than the 1e+09 points a store holds" in line
    assert peak < 50e6  # the grid (80 GB of points) was never made
    assert not store.exists() and not (tmp_path / "huge.zarr.creating").exists()


def test_a_study_larger_than_the_free_disk_is_refused_with_its_size(tmp_path, monkeypatch):
    import shutil as real

    usage = real.disk_usage(tmp_path)
    small = type(usage)(usage.total, usage.used, 1_000)  # 1 kB free
    monkeypatch.setattr("rotorbody.studies.store.shutil.disk_usage", lambda path: small)
    with pytest.raises(studies.StudyError) as refused:
        studies.run(VACUO, tmp_path / "big.zarr", progress=False)
    line = str(refused.value)  # 24 points x (8 + 8 x 10 labels + 4) bytes = 2.2 kB
    assert "the study has 24 points" in line and "more than the 1.0 kB free" in line
    assert not (tmp_path / "big.zarr").exists()


def test_a_lost_chunk_file_of_a_computed_block_is_found_and_recomputed(tmp_path, reference):
    # an output's chunk deleted from a computed block would read as NaN: every array a run
    # writes has its chunk wherever the block's status is written, so a missing one is damage
    source, whole = reference
    store = tmp_path / "lost.zarr"
    shutil.copytree(source, store)
    lost = ["max_real/c/1/0", "frequency/c/3/0/0", "message/c/4/0"]  # message: all empty
    for key in lost:
        (store / key).unlink()
    verification = studies.verify_store(store)
    assert sorted(d.key for d in verification.damaged) == sorted(lost)
    assert {d.error for d in verification.damaged} == {"chunk file missing"}
    with pytest.raises(studies.StudyError, match="is damaged .chunk file missing"):
        studies.open(store)
    repaired = _run(VACUO, store).load()
    assert studies.verify_store(store).ok and (repaired.status.values == 0).all()
    for name in ("max_real", "frequency"):
        np.testing.assert_array_equal(repaired[name].values, whole[name].values)
    assert (repaired.run.values == 2).any(axis=1).tolist() == [0, 1, 0, 1, 1, 0]


SAMPLED = {  # 13 design points in blocks of 5: the last block (10 to 12) is an edge block
    "study": {"analysis": "modes", "outputs": ["max_real", "frequency"]},
    "parameters": {"lock_number": 0.0, "lag_damping": 0.02},
    "sample": {
        "kind": "lhs",
        "n": 13,
        "seed": 9,
        "bounds": {"pitch_frequency": [0.5, 0.9], "interblade_stiffness": [0.0, 0.5]},
    },
}


def test_a_sampled_stores_edge_block_per_mode_chunk_and_truncated_chunk_are_repaired(tmp_path):
    whole = _run(SAMPLED, tmp_path / "whole.zarr", chunk=5).load()
    store = tmp_path / "sampled.zarr"
    shutil.copytree(tmp_path / "whole.zarr", store)
    damaged = [_flip(store, "status", "2"), _flip(store, "frequency", "0/0")]
    chunk = store / "max_real" / "c" / "0"  # a write cut short: half the file
    chunk.write_bytes(chunk.read_bytes()[: chunk.stat().st_size // 2])
    (store / "max_real" / "c" / "0.5f3e.partial").write_bytes(b"left by a kill -9")
    found = studies.verify_store(store)
    assert sorted(d.key for d in found.damaged) == sorted([*damaged, "max_real/c/0"])
    assert found.chunks == studies.verify_store(tmp_path / "whole.zarr").chunks  # no .partial
    repaired = _run(SAMPLED, store, chunk=5).load()
    assert studies.verify_store(store).ok
    for name in ("max_real", "frequency"):
        np.testing.assert_array_equal(repaired[name].values, whole[name].values)
    again = (repaired.run.values == 2).tolist()
    assert again == [True] * 5 + [False] * 5 + [True] * 3  # blocks 0 and 2, not 1


def test_the_window_bounds_the_tasks_in_flight(tmp_path, monkeypatch):
    # the client holds at most WINDOW_PER_WORKER tasks per worker thread: submitted and not
    # yet taken, never more (the design is generated as they finish)
    from distributed import Client

    from rotorbody.studies import runner

    counts = {"submitted": 0, "taken": 0, "most": 0}
    real_result = runner._result

    def taken(future, group, study):
        counts["taken"] += 1
        return real_result(future, group, study)

    monkeypatch.setattr(runner, "_result", taken)

    class Counting:
        def __init__(self, client):
            self.client = client

        def __getattr__(self, name):
            return getattr(self.client, name)

        def submit(self, function, *args, **kwargs):
            if function is runner.evaluate_block:  # not the study's own task
                counts["submitted"] += 1
                in_flight = counts["submitted"] - counts["taken"]
                counts["most"] = max(counts["most"], in_flight)
            return self.client.submit(function, *args, **kwargs)

    spec = {
        **VACUO,
        "axes": {**VACUO["axes"], "rotor_speed": {"start": 0.8, "stop": 1.1, "num": 20}},
    }
    with in_process_cluster() as cluster, Client(cluster) as client:
        threads = sum(client.nthreads().values())
        studies.run(spec, tmp_path / "w.zarr", Counting(client), progress=False, chunk=2)
    window = runner.WINDOW_PER_WORKER * threads
    assert counts["submitted"] == 60  # 6 x 20 points in blocks of 1 x 2
    assert counts["most"] == window  # filled, never exceeded


def test_a_killed_worker_chain_ends_in_one_line(tmp_path, reference):
    # Dask's KilledWorker (a task whose workers died one after another: out of memory, a
    # job's walltime) stops the run with one line and the points stored
    from distributed import KilledWorker

    from rotorbody.studies import runner

    class Killed:
        def result(self):
            raise KilledWorker("evaluate_block-1", "tcp://127.0.0.1:1", 3)

    import zarr

    group = zarr.open_group(reference[0], mode="r")
    with pytest.raises(studies.StudyInterrupted) as stopped:
        runner._result(Killed(), group, studies.load(VACUO))
    line = str(stopped.value)
    assert "\n" not in line and "KilledWorker" in line
    assert "24 of 24 points are stored: the same command resumes" in line


def test_the_blocks_to_compute_are_found_in_bounded_slabs(monkeypatch):
    # a study with one long axis: a slab is cut along it too, never a whole block row
    from rotorbody.studies import runner
    from rotorbody.studies.evaluation import block_count

    monkeypatch.setattr(runner, "SLAB_POINTS", 10_000)
    shape, sizes = (3, 1_000_000), (1, 1000)
    read = []

    class Status:  # every point not yet computed; records each read's size
        def __getitem__(self, region):
            values = np.full(tuple(r.stop - r.start for r in region), -1, np.int8)
            read.append(values.size)
            return values

    blocks = [
        tuple((r.start, r.stop) for r in b.region)
        for b in runner._todo_blocks(Status(), shape, sizes)
    ]
    assert max(read) == 10_000 and sum(read) == 3_000_000
    assert len(blocks) == len(set(blocks)) == block_count(shape, sizes)
    assert sum((a[1] - a[0]) * (b[1] - b[0]) for a, b in blocks) == 3_000_000


def test_a_scheduler_without_workers_waits_for_one(tmp_path):
    scheduler, address = _scheduler(tmp_path, "--no-dashboard")
    workers: list[subprocess.Popen] = []
    try:
        file = tmp_path / "vacuo.toml"
        file.write_text(_toml(VACUO))
        store = tmp_path / "wait.zarr"
        command = [sys.executable, "-m", "rotorbody.cli", "study", str(file), "--store"]
        study = subprocess.Popen(
            [*command, str(store), "--scheduler", address, "--chunk", "4"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
        )
        said = study.stderr.readline()
        assert "has no worker yet: the study waits for one" in said
        time.sleep(35)  # longer than Dask's scatter timeout (30 s), which the run does not use
        assert study.poll() is None and _stored(store) == 0
        workers.append(_worker(address))
        _, err = study.communicate(timeout=300)
    finally:
        _stop([*workers, scheduler])
    assert study.returncode == 0, err
    assert (studies.open(store).status.values == 0).all()


def test_a_disk_error_outside_a_block_write_exits_4(tmp_path, monkeypatch, reference):
    # the run number written to the group's attributes, on a full disk: one line, exit 4
    store = tmp_path / "attrs.zarr"
    shutil.copytree(reference[0], store)
    _flip(store, "max_real", "2/0")  # a block to recompute: the resume has work to do
    file = tmp_path / "vacuo.toml"
    file.write_text(_toml(VACUO))
    _FullDisk(monkeypatch, lambda path, _: path == store / "zarr.json")
    command = ["study", str(file), "--store", str(store), "--workers", "1", "--chunk", "4"]
    code, out, err = _cli(command)
    lines = [x for x in err.splitlines() if "damaged chunk(s)" not in x]
    assert code == 4 and out == "" and len(lines) == 1, err
    assert "No space left on device" in lines[0] and "the same command resumes" in lines[0]


def test_a_scheduler_address_that_does_not_answer_exits_2(tmp_path, monkeypatch):
    from rotorbody.studies import runner

    monkeypatch.setattr(runner, "SCHEDULER_TIMEOUT", 2)
    file = tmp_path / "vacuo.toml"
    file.write_text(_toml(VACUO))
    command = ["study", str(file), "--store", str(tmp_path / "s.zarr")]
    code, out, err = _cli([*command, "--scheduler", "tcp://127.0.0.1:9"])
    assert code == 2 and out == "" and len(err.splitlines()) == 1, err
    assert "--scheduler 'tcp://127.0.0.1:9': no Dask scheduler answers there" in err


def test_restart_counts_the_store_it_replaces_as_free(tmp_path, monkeypatch, reference):
    import shutil as real

    store = tmp_path / "again.zarr"
    shutil.copytree(reference[0], store)
    usage = real.disk_usage(tmp_path)
    small = type(usage)(usage.total, usage.used, 1_000)  # 1 kB free, the old store ~ 30 kB
    monkeypatch.setattr("rotorbody.studies.store.shutil.disk_usage", lambda path: small)
    with pytest.raises(studies.StudyError, match="more than the 1.0 kB free"):
        _run(VACUO, tmp_path / "new.zarr")
    again = _run(VACUO, store, restart=True).load()
    np.testing.assert_array_equal(again.max_real.values, reference[1].max_real.values)


@pytest.mark.parametrize(
    ("damage", "found"),
    [
        (lambda s: _flip(s, "rotor_speed", "0"), "rotor_speed/c/0 ("),  # a checksum mismatch
        (
            lambda s: (s / "rotor_speed" / "c" / "0").unlink(),
            "rotor_speed/c/0 (chunk file missing)",
        ),
        (lambda s: (s / "mode" / "c" / "0").unlink(), "mode/c/0 (chunk file missing)"),
        (lambda s: shutil.rmtree(s / "max_real"), "max_real/zarr.json (array missing)"),
        (lambda s: (s / "frequency" / "zarr.json").write_text("{'"), "frequency/zarr.json (its"),
    ],
    ids=["coordinate flip", "coordinate chunk", "labels chunk", "array folder", "array metadata"],
)
def test_a_lost_coordinate_label_or_array_is_found_and_restart_mends_it(
    tmp_path, reference, damage, found
):
    # a coordinate, the labels or an array's metadata cannot be recomputed by the resume:
    # every reader and the resume say --restart, and --restart (which reads no chunk to know
    # the store is a study's) works
    source, whole = reference
    store = tmp_path / "lost.zarr"
    shutil.copytree(source, store)
    damage(store)
    verification = studies.verify_store(store)
    assert not verification.ok and not verification.repairable
    assert [f"{d.key} ({d.error})" for d in verification.damaged][0].startswith(found)
    key = verification.damaged[0].key
    code, out, _ = _cli(["study", "verify", str(store)])
    assert code == 1 and f"1 damaged ({key})" in out
    with pytest.raises(studies.StudyError, match=f"{key} is damaged.*--restart makes the store"):
        studies.open(store)
    with pytest.raises(studies.StudyError, match="--restart makes the store again"):
        _run(VACUO, store)
    again = _run(VACUO, store, restart=True).load()
    assert studies.verify_store(store).ok
    for name in ("max_real", "frequency"):
        np.testing.assert_array_equal(again[name].values, whole[name].values)


def test_an_unreadable_root_metadata_is_refused_and_restart_mends_it(tmp_path, reference):
    source, whole = reference
    store = tmp_path / "root.zarr"
    shutil.copytree(source, store)
    (store / "zarr.json").write_text('{"zarr_format": 3, ')
    code, out, _ = _cli(["study", "verify", str(store)])
    assert code == 1 and "the store's metadata is unreadable" in out
    with pytest.raises(studies.StudyError, match="zarr.json.*--restart makes the store again"):
        studies.open(store)
    with pytest.raises(
        studies.StudyError, match=r"metadata \(zarr.json\) is unreadable.*--restart"
    ):
        _run(VACUO, store)
    again = _run(VACUO, store, restart=True).load()
    np.testing.assert_array_equal(again.max_real.values, whole.max_real.values)


def test_a_foreign_chunk_file_is_reported_and_removed_by_the_resume(tmp_path, reference, capsys):
    source, whole = reference
    store = tmp_path / "foreign.zarr"
    shutil.copytree(source, store)
    (store / "max_real" / "c" / "9").mkdir()
    shutil.copy(store / "max_real" / "c" / "1" / "0", store / "max_real" / "c" / "9" / "0")
    verification = studies.verify_store(store)
    assert [(d.key, d.error) for d in verification.damaged] == [
        ("max_real/c/9/0", "outside the array's chunk grid (a foreign file)")
    ]
    capsys.readouterr()
    final = _run(VACUO, store).load()
    assert "1 file(s) outside the arrays' chunks removed" in capsys.readouterr().err
    assert studies.verify_store(store).ok and not (store / "max_real" / "c" / "9" / "0").exists()
    assert (final.run.values == 1).all()  # nothing recomputed: the file was no data
    np.testing.assert_array_equal(final.max_real.values, whole.max_real.values)


def test_the_resume_checks_the_study_and_chunk_before_it_changes_anything(tmp_path, reference):
    source, _ = reference
    store = tmp_path / "other.zarr"
    shutil.copytree(source, store)
    _flip(store, "status", "2/0")
    before = {p: p.read_bytes() for p in store.rglob("*") if p.is_file()}
    with pytest.raises(studies.StudyError, match=r"made with --chunk 4.*give --chunk 4"):
        _run(VACUO, store, chunk=2)
    other = {**VACUO, "parameters": {**VACUO["parameters"], "lag_damping": 0.03}}
    with pytest.raises(studies.StudyError, match="holds another study"):
        _run(other, store)
    assert {p: p.read_bytes() for p in store.rglob("*") if p.is_file()} == before


def test_a_new_store_on_a_full_filesystem_is_refused_before_its_lock(tmp_path, monkeypatch):
    import shutil as real

    usage = real.disk_usage(tmp_path)
    full = type(usage)(usage.total, usage.total, 0)
    monkeypatch.setattr("rotorbody.studies.store.shutil.disk_usage", lambda path: full)
    with pytest.raises(studies.StudyError, match="the study has 24 points.*more than the 0 B free"):
        _run(VACUO, tmp_path / "full.zarr")
    assert list(tmp_path.iterdir()) == []  # no lock file, no store


class _InterruptedWhenFreed:
    def __del__(self):
        raise KeyboardInterrupt  # as a signal's, when it lands in a finalizer


def test_an_interrupt_a_finalizer_swallowed_is_raised_again():
    # A clean-clone CI run: the SIGTERM's KeyboardInterrupt landed in a Dask future's
    # __del__, Python printed it as ignored, and the study ran to its end (exit 0). Within
    # the study command's guard it is raised again in the main thread, and not printed
    import gc

    from rotorbody.cli import _interrupts_kept

    caught = False
    with _interrupts_kept():
        try:
            _InterruptedWhenFreed()  # freed at once: its __del__ raises, and is swallowed
            gc.collect()
            for _ in range(1000):  # the main thread's next instructions
                time.sleep(0.001)
        except KeyboardInterrupt:
            caught = True
    assert caught


def _worker_log_levels():
    import logging

    return [handler.level for handler in logging.getLogger("distributed").handlers]


def test_the_local_cluster_s_workers_print_no_error_lines():
    # The worker processes print to the run's stderr. A worker whose heartbeat met the
    # scheduler an interrupt had closed logged an ERROR with a traceback after the run's one
    # line (a clean-clone CI run, the SIGTERM case below, once): their Dask handlers are at
    # CRITICAL (ERROR before). A task's error reaches the client as its exception
    import logging

    from distributed import Client

    from rotorbody.engine import local_cluster

    with local_cluster(1) as cluster, Client(cluster) as client:
        levels = list(client.run(_worker_log_levels).values())
    assert levels == [[logging.CRITICAL]]


@pytest.mark.parametrize("how", ["SIGINT to the group", "SIGTERM"])
def test_ctrl_c_or_sigterm_stops_with_one_line_and_leaves_no_process(tmp_path, how):
    file = tmp_path / "hover.toml"
    file.write_text(_toml(HOVER))  # 120 points at about 5 a second: stopped well before its end
    store = tmp_path / "hover.zarr"
    command = [sys.executable, "-m", "rotorbody.cli", "study", str(file), "--store", str(store)]
    study = subprocess.Popen(
        [*command, "--workers", "1", "--chunk", "1"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, as a terminal's foreground job
    )
    try:
        _wait_for(lambda: _stored(store) >= 2, "the first points")
        children = psutil.Process(study.pid).children(recursive=True)
        if how == "SIGTERM":
            study.send_signal(signal.SIGTERM)
        else:
            os.killpg(study.pid, signal.SIGINT)  # what Ctrl-C sends: every process of the group
        _, err = study.communicate(timeout=120)
    finally:
        if study.poll() is None:
            study.kill()
    lines = [x for x in err.splitlines() if x and not x.startswith(("  study points [", "dask"))]
    assert study.returncode == 4 and len(lines) == 1, err
    kept = _stored(store)
    assert lines[0] == (
        f"rotorbody: interrupted: stopped (Ctrl-C or SIGTERM); {kept} of 120 points are stored: "
        "the same command resumes"
    )
    _wait_for(lambda: not any(c.is_running() for c in children), "the workers to end", 30)
    assert studies.verify_store(store).ok


def test_a_client_closed_by_a_lost_scheduler_ends_in_one_line(reference):
    # the client stops reconnecting (its timeout) and closes: submit and cancel then raise
    # ClosedClientError, which must not replace the run's one line
    import zarr
    from distributed import Client
    from distributed.client import ClosedClientError

    from rotorbody.studies import runner

    class Closed:
        calls = 0

        def submit(self, function, *args, **kwargs):
            Closed.calls += 1
            if Closed.calls > 1:
                raise ClosedClientError("closed")
            return object()  # the study's task

        def nthreads(self):
            raise AttributeError("the closed client has no scheduler")

        def cancel(self, futures):
            raise ClosedClientError("closed")

    study = studies.load(VACUO)
    group = zarr.open_group(reference[0], mode="r")
    todo = iter(runner.iter_blocks(study.shape, (1, 4)))
    done = runner.Summary(0, 0, 24, 0.0, 1)
    with in_process_cluster() as cluster, Client(cluster):  # as_completed's default client
        with pytest.raises(studies.StudyInterrupted) as stopped:
            runner._compute(Closed(), study, group, todo, (), 1, done, None)
    assert str(stopped.value) == (
        "the Dask scheduler was lost (its client closed); 24 of 24 points are stored: the "
        "same command resumes"
    )


def test_an_interruption_before_the_run_began_says_the_store_is_as_it_was(
    tmp_path, monkeypatch, reference
):
    from rotorbody.studies import runner

    store = tmp_path / "early.zarr"
    shutil.copytree(reference[0], store)

    def interrupted(path):
        raise KeyboardInterrupt  # Ctrl-C while the resume verifies a large store

    monkeypatch.setattr(runner, "verify_store", interrupted)
    with pytest.raises(studies.StudyInterrupted) as stopped:
        _run(VACUO, store)
    assert str(stopped.value) == (
        "stopped (Ctrl-C or SIGTERM); nothing was computed and the store is as it was: run "
        "the same command again"
    )


def test_ctrl_c_while_a_store_is_made_leaves_no_partial_store(tmp_path, monkeypatch):
    from rotorbody.studies import store as stores

    def interrupted(*args):
        raise KeyboardInterrupt

    monkeypatch.setattr(stores, "_create_arrays", interrupted)
    with pytest.raises(studies.StudyInterrupted, match="nothing was computed"):
        _run(VACUO, tmp_path / "new.zarr")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["new.zarr.lock"]


def test_stray_names_in_a_chunk_folder_are_not_chunks(tmp_path, reference):
    store = tmp_path / "names.zarr"
    shutil.copytree(reference[0], store)
    for name in ("²", "01", "0.tmp"):
        (store / "run" / "c" / name).mkdir()
        (store / "run" / "c" / name / "0").write_bytes(b"not a chunk")
    assert studies.verify_store(store).chunks == studies.verify_store(reference[0]).chunks
    assert studies.verify_store(store).ok


def test_an_array_whose_metadata_disagrees_with_the_status_is_damage(tmp_path, reference):
    store = tmp_path / "grid.zarr"
    shutil.copytree(reference[0], store)
    meta = store / "frequency" / "zarr.json"
    data = json.loads(meta.read_text())
    data["shape"][0] = 7  # as another grid's array
    meta.write_text(json.dumps(data))
    damage = studies.verify_store(store).damaged
    assert [(d.key, d.error.split(" disagrees")[0]) for d in damage] == [
        ("frequency/zarr.json", "its shape (7, 4, 8)")
    ]
    with pytest.raises(studies.StudyError, match="--restart makes the store again"):
        _run(VACUO, store)


def test_a_lost_root_metadata_is_mended_by_restart(tmp_path, reference):
    store = tmp_path / "root.zarr"
    shutil.copytree(reference[0], store)
    (store / "zarr.json").unlink()
    with pytest.raises(studies.StudyError, match=r"metadata \(zarr.json\) is missing.*--restart"):
        _run(VACUO, store)
    again = _run(VACUO, store, restart=True).load()
    np.testing.assert_array_equal(again.max_real.values, reference[1].max_real.values)


def test_a_bad_rotorbody_workers_is_one_line_before_any_work(tmp_path, monkeypatch):
    monkeypatch.setenv("ROTORBODY_WORKERS", "two")
    file = tmp_path / "vacuo.toml"
    file.write_text(_toml(VACUO))
    code, out, err = _cli(["study", str(file), "--store", str(tmp_path / "s.zarr")])
    assert (
        code == 2
        and out == ""
        and err.strip()
        == ("rotorbody: error: ROTORBODY_WORKERS='two': valid is a positive integer")
    )
    assert not (tmp_path / "s.zarr").exists()


def test_a_task_raising_an_unexpected_error_ends_in_one_line(tmp_path, monkeypatch):
    from rotorbody.studies import runner

    def broken(*args):
        raise TypeError("a defect planted by the test")

    monkeypatch.setattr(runner, "evaluate_block", broken)  # the in-process worker sees it
    with pytest.raises(studies.StudyInterrupted) as stopped:
        _run(VACUO, tmp_path / "broken.zarr")
    line = str(stopped.value)
    assert line.startswith("a task raised TypeError: a defect planted by the test (a defect")
    assert line.endswith("0 of 24 points are stored: the same command resumes")


def test_waiting_for_a_task_returns_to_resize_the_window(monkeypatch):
    from distributed import Client, as_completed

    from rotorbody.studies import runner

    monkeypatch.setattr(runner, "WINDOW_REFRESH", 0.3)
    with in_process_cluster() as cluster, Client(cluster):
        start = time.monotonic()
        assert runner._finished(as_completed()) == []  # none finished: back within the refresh
        assert 0.3 <= time.monotonic() - start < 1.0
