"""The generated-code cache can never give a wrong answer (issue 17), as real processes see it.

Every scenario runs the ``rotorbody`` command in a subprocess against its own cache folder:
a corrupt entry (a number changed in valid Python, truncated, empty, garbage, another model's)
is derived again with one line on stderr and gives the reference answer; an unwritable cache
derives in memory with a one-line warning; two cold starts at once derive once; entries follow
the user's umask. The reference answer is the same command on a freshly derived cache.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
COMMAND = ["-m", "rotorbody.cli", "modes", "--set", "lock_number=0", "--json"]


def _run(cache: Path, args=COMMAND, umask: int | None = None) -> subprocess.CompletedProcess:
    env = {**os.environ, "ROTORBODY_CACHE": str(cache), "PYTHONPATH": str(ROOT)}
    return subprocess.run(
        [sys.executable, *args],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
        preexec_fn=(lambda: os.umask(umask)) if umask is not None else None,
    )


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """A freshly derived cache (with the umask 022) and the command's answer from it."""
    cache = tmp_path_factory.mktemp("cache")
    done = _run(cache, umask=0o022)
    assert done.returncode == 0, done.stderr
    (entry,) = cache.glob("rotorbody_rigid_eps2_*.py")
    return cache, entry, json.loads(done.stdout)


def _corrupt(path: Path, kind: str) -> None:
    text = path.read_text()
    header, body = text.split("\n", 1)
    if kind == "number":  # valid Python, one coefficient doubled
        number = re.search(r"\d+\.\d+", body).group(0)
        path.write_text(header + "\n" + body.replace(number, repr(2 * float(number)), 1))
    elif kind == "truncated":
        path.write_text(text[: len(text) // 2])
    elif kind == "empty":
        path.write_text("")
    elif kind == "garbage":
        path.write_bytes(b"\x00\xff garbage \x13" * 50)
    elif kind == "other-model":
        path.write_text(re.sub(r"model=\w+", "model=" + "0" * 64, header) + "\n" + body)


@pytest.mark.parametrize("kind", ["number", "truncated", "empty", "garbage", "other-model"])
def test_a_corrupt_entry_is_derived_again(reference, tmp_path, kind):
    cache, entry, expected = reference
    shutil.copytree(cache, tmp_path / "cache")
    target = tmp_path / "cache" / entry.name
    _corrupt(target, kind)
    stale = target.with_name(target.name + "killed.tmp")  # a write killed by kill -9
    stale.write_text("half a module")
    done = _run(tmp_path / "cache")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout) == expected  # the right answer, not the corrupt one
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "failed their check" in lines[0], done.stderr
    assert not stale.exists()  # removed under the lock before the entry is written again
    again = _run(tmp_path / "cache")  # replaced: the next run trusts it, silently
    assert again.returncode == 0 and again.stderr == "" and json.loads(again.stdout) == expected


def test_an_unwritable_cache_derives_in_memory(reference, tmp_path):
    _, _, expected = reference
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")  # the cache folder cannot be created under a file
    done = _run(blocker / "cache")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout) == expected
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "cannot write the equations cache" in lines[0], done.stderr


def test_two_cold_starts_at_once_derive_once(tmp_path):
    script = (
        "from rotorbody.model.codegen import load_model; "
        "print(load_model('rigid', 'exact').derivation_seconds is not None)"
    )
    env = {**os.environ, "ROTORBODY_CACHE": str(tmp_path), "PYTHONPATH": str(ROOT)}
    processes = [
        subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True, env=env)
        for _ in range(2)
    ]
    derived = [p.communicate(timeout=600)[0].strip() for p in processes]
    assert all(p.returncode == 0 for p in processes)
    assert sorted(derived) == ["False", "True"], derived


def test_entries_follow_the_umask(reference, tmp_path):
    _, entry, _ = reference
    assert entry.stat().st_mode & 0o777 == 0o644  # derived under umask 022: readable by all
    done = _run(tmp_path, umask=0o077)
    assert done.returncode == 0
    (private,) = tmp_path.glob("rotorbody_rigid_eps2_*.py")
    assert private.stat().st_mode & 0o777 == 0o600
