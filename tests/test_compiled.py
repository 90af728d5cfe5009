"""The compiled equations equal the NumPy code they are printed from (issue 30).

The C extension of :mod:`rotorbody.model.compiled` is a transliteration of the generated NumPy
functions, which stay the reference. Checked here:

- every generated function of every registered blade model (residuals, zero-state Jacobians,
  section kinematics), real and complex-step inputs, broadcast the ways the callers broadcast
  them, equals the NumPy function to 1e-12 relative (measured: 0 for real inputs, a few
  1e-16 for complex ones, from the order of complex products);
- a propulsive trim and its Floquet modes, and a hover point's modes, on the compiled path
  equal the NumPy path's to 1e-10 (measured: about 1e-13);
- a corrupt compiled library (a flipped byte, truncated, another model's manifest) is rebuilt
  with one line on stderr, and the answer is the reference one; a cache without a compiler
  runs the NumPy code with one line.
"""

from __future__ import annotations

import dataclasses
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rotorbody.model import c_printer, codegen
from rotorbody.model.blades import registered_models

ROOT = Path(__file__).resolve().parents[1]


def _inputs(rng, generated, function, complex_step: bool, columns: bool = False):
    """Arguments, parameters and an out array shaped as the callers shape them: a batch of
    instants against the rows (blades or elements), with one argument broadcast; with
    ``columns``, a residual's accelerations as unit kicks along their own axis, as
    :meth:`RotorBodySystem.residual_and_mass` gives them (the two-level kernels' path)."""
    name = function.name
    n_x = function.n_arguments
    n_p = len(function.inputs) - n_x
    if columns:  # (4, 1, 3) states and azimuths against (K, 1) accelerations: (4, K, 3)
        names = function.inputs[:n_x]
        kicks = 5
        x = [
            rng.uniform(-0.3, 0.3, (kicks, 1))
            if n.endswith("_dd")
            else rng.uniform(-0.3, 0.3, (4, 1, 3))
            for n in names
        ]
        p = [rng.uniform(0.5, 1.5, 3) for _ in range(n_p)]
        batch = (4, kicks, 3)
    elif name.startswith("section"):  # (..., Nb, 1) states against (P,) stations
        x = [rng.uniform(-0.3, 0.3, (4, 3, 1)) for _ in range(n_x - 1)]
        x.append(rng.uniform(0.05, 1.0, 5))
        p = [rng.uniform(0.5, 1.5, (3, 1)) for _ in range(n_p)]
        batch = (4, 3, 5)
    else:
        x = [rng.uniform(-0.3, 0.3, (4, 3)) for _ in range(n_x)]
        if x:
            x[0] = x[0][:1]  # broadcast along the instants
        p = [rng.uniform(0.5, 1.5, 3) for _ in range(n_p)]
        batch = (4, 3)
    if complex_step and x:
        x[-1] = x[-1] + 1e-30j * rng.standard_normal(np.shape(x[-1]))
    cores = [max(core[i] for core, _ in function.outputs) + 1 for i in range(function.n_core)]
    if function.n_core == 1:
        shape = (*batch, *cores)
    else:  # a Jacobian's out: (..., 3, equations, coordinates, rows)
        shape = (*batch[:-1], *cores, batch[-1])
    return x, p, np.zeros(shape, dtype=complex if complex_step else float)


def _both_backends(model: str, ordering: str):
    """The model's NumPy and compiled code, and its functions as the printer parses them."""
    reference = codegen.load_model(model, ordering, backend="numpy")
    fast = codegen.load_model(model, ordering, backend="compiled")
    assert fast.backend == "compiled", "the extension did not build (see stderr)"
    return reference, fast, c_printer.parse(reference.path.read_text().partition("\n")[2])


def _accelerations(function) -> bool:
    names = function.inputs[: function.n_arguments]
    return not function.name.startswith("section") and any(n.endswith("_dd") for n in names)


@pytest.mark.parametrize("ordering", ["eps2", "exact"])
@pytest.mark.parametrize("model", registered_models())
def test_every_compiled_function_equals_the_numpy_one(model, ordering):
    reference, fast, functions = _both_backends(model, ordering)
    rng = np.random.default_rng(7)
    assert {f.name for f in functions} >= set(codegen.COMPONENTS) | {"section", "section_hub"}
    cases = [(f, c, False) for f in functions for c in (False, True)]
    cases += [(f, c, True) for f in functions for c in (False, True) if _accelerations(f)]
    for function, complex_step, columns in cases:
        if complex_step and function.name.endswith("_jacobian"):
            continue  # real operands only (their callers')
        x, p, expected = _inputs(rng, reference, function, complex_step, columns)
        got = expected.copy()
        getattr(reference.module, function.name)(expected, x, p)
        getattr(fast.compiled, function.name)(got, x, p)
        scale = max(np.abs(expected).max(), 1e-300)
        assert np.abs(got - expected).max() <= 1e-12 * scale, function.name
        if complex_step:  # the complex step's derivative, to the same relative error
            tiny = max(np.abs(expected.imag).max(), 1e-300)
            assert np.abs(got.imag - expected.imag).max() <= 1e-12 * tiny, function.name


_TWO_LEVEL_SOURCE = """
def blade(out, x, p):
    (q, q_dd) = x
    (m, k) = p
    _x0 = numpy.cos(q)
    _x1 = m * q_dd + k * _x0 + _x0**2
    out[..., 0] = _x1 * q_dd + numpy.sin(q) * k / m
    out[..., 1] = k * _x0
"""


def test_the_inner_level_holds_only_what_depends_on_the_split_operands():
    # The printer's two levels of a residual split on its acceleration (c_printer._split):
    # every subexpression of the inner level that does not depend on q_dd is hoisted into
    # the outer one, which runs once per row (a mutant that keeps b * c inside the inner level
    # fails the first assertion), and evaluating the two levels one after the other gives the
    # function's own numbers, bit for bit, at every acceleration (a mutant that hoists a
    # subexpression of q_dd fails the second).
    import ast

    (function,) = c_printer.parse(_TWO_LEVEL_SOURCE)
    levels = c_printer._split(function)
    varying = {"q_dd"} | {name for name, _ in levels.inner}
    inner = [e for _, e in levels.inner] + [e for e, in_inner in levels.outputs if in_inner]
    for expr in inner:
        for node in ast.walk(expr):
            if isinstance(node, ast.BinOp | ast.Call):
                assert c_printer._names(node) & varying, ast.unparse(node)
    assert [name for name, _ in levels.outer if name.startswith("_h")] == ["_h0", "_h1", "_h2"]

    def value(expr, scope):
        tree = ast.fix_missing_locations(ast.Expression(expr))
        return eval(compile(tree, "<two levels>", "eval"), scope)

    def run(statements, scope):
        for name, expr in statements:
            scope[name] = value(expr, scope)
        return scope

    rng = np.random.default_rng(5)
    for q, m, k in rng.uniform(0.2, 2.0, (5, 3)):
        outer = run(levels.outer, {"numpy": np, "q": q, "m": m, "k": k})
        for q_dd in (0.0, 1.0, -0.37):
            direct = run(function.statements, {"numpy": np, "q": q, "m": m, "k": k, "q_dd": q_dd})
            two = run(levels.inner, {**outer, "q_dd": q_dd})
            for (_, expr), (split, _) in zip(function.outputs, levels.outputs, strict=True):
                assert value(split, two) == value(expr, direct)


@pytest.mark.parametrize("ordering", ["eps2", "exact"])
@pytest.mark.parametrize("model", registered_models())
def test_every_columns_kernel_is_the_residual_and_its_unit_changes(model, ordering):
    # The compiled NAME_columns of every component with accelerations (c_printer's
    # _columns_kernel: the residual folded at q'' = 0 and its derivatives in q'', one pass)
    # against the NumPy residual at zero and its change with each unit acceleration (what
    # RotorBodySystem.residual_and_mass takes on the NumPy backend), at random states of a
    # batch against the rows, to 1e-12 of the residual's scale. Every component is linear in
    # q'' as written, so each has one. Measured: about 1e-16.
    reference, fast, functions = _both_backends(model, ordering)
    rng = np.random.default_rng(8)
    checked = 0
    for function in (f for f in functions if _accelerations(f)):
        names = function.inputs[: function.n_arguments]
        accelerations = [k for k, n in enumerate(names) if n.endswith("_dd")]
        n = len(accelerations)
        x = [rng.uniform(-0.3, 0.3, (4, 3)) for _ in names]
        p = [rng.uniform(0.5, 1.5, 3) for _ in range(len(function.inputs) - len(names))]
        kicks = np.concatenate([np.zeros((1, n)), np.eye(n)])  # zero, then each unit
        for k, j in zip(accelerations, range(n), strict=True):
            x[k] = kicks[:, j, None, None]  # (1 + n, 1, 1) against (4, 3)
        values = np.zeros((1 + n, 4, 3, n))
        getattr(reference.module, function.name)(values, x, p)
        expected = np.concatenate([values[:1], values[1:] - values[:1]])  # F(0), F(e_j) - F(0)
        got = np.zeros((4, 3, (1 + n) * n))
        getattr(fast.compiled, f"{function.name}_columns")(got, _at_rest(x, accelerations), p)
        got = np.moveaxis(got.reshape(4, 3, 1 + n, n), 2, 0)
        scale = max(np.abs(values).max(), 1e-300)
        assert np.abs(got - expected).max() <= 1e-12 * scale, function.name
        checked += 1
    assert checked >= 3  # the blade, the element and the body at least


def _at_rest(x, accelerations):
    """The operands with the accelerations given as zero (the columns kernel ignores them)."""
    return [0.0 if k in accelerations else v for k, v in enumerate(x)]


def test_the_compiled_functions_refuse_what_numpy_refuses():
    fast = codegen.load_model("rigid", backend="compiled")
    blade = fast.compiled.blade
    n_x, n_p = len(fast.arguments("blade")), len(fast.parameters("blade"))
    x, p = [np.zeros((2, 3))] * n_x, [np.ones(3)] * n_p
    with pytest.raises(ValueError, match="broadcast"):
        blade(np.zeros((2, 4, 4)), x, p)  # 3 rows against 4
    with pytest.raises(ValueError, match="arguments"):
        blade(np.zeros((2, 3, 4)), x[:-1], p)
    with pytest.raises(TypeError, match="complex"):
        blade(np.zeros((2, 3, 4)), [np.zeros((2, 3), complex)] * n_x, p)
    with pytest.raises(TypeError, match="float64"):
        blade(np.zeros((2, 3, 4), dtype=np.float32), x, p)
    jacobian = fast.compiled.blade_jacobian
    n_inputs = len(fast.arguments("blade")) - 3 * len(fast.coordinates("blade"))
    with pytest.raises(TypeError, match="real operands only"):
        jacobian(np.zeros((2, 3, 4, 4, 3), complex), [np.zeros((2, 3), complex)] * n_inputs, p)


@pytest.fixture
def backend(monkeypatch):
    """Select ``ROTORBODY_BACKEND`` for the rest of the test (each backend's systems are
    their own: :func:`rotorbody.aero.aeroelastic_system.shared_system` keys on it)."""

    def switch(value):
        monkeypatch.setenv("ROTORBODY_BACKEND", value)

    return switch


def test_trim_and_floquet_modes_equal_on_both_backends(backend):
    from rotorbody.analysis import modes
    from rotorbody.model.params import RotorBodyParameters

    flight = RotorBodyParameters(advance_ratio=0.2)
    hover = RotorBodyParameters()
    results = {}
    for name in ("numpy", "compiled"):
        backend(name)
        results[name] = (modes(flight, "air"), modes(hover, "ground"))
    (air_n, ground_n), (air_c, ground_c) = results["numpy"], results["compiled"]
    assert air_c.trim.system.structure.generated.backend == "compiled"
    assert air_n.trim.system.structure.generated.backend == "numpy"
    controls = [np.array(dataclasses.astuple(t.trim.controls)) for t in (air_c, air_n)]
    np.testing.assert_allclose(controls[0], controls[1], rtol=0, atol=1e-10)
    np.testing.assert_allclose(air_c.trim.q, air_n.trim.q, rtol=0, atol=1e-10)
    for a, b in ((air_c, air_n), (ground_c, ground_n)):
        assert a.labels == b.labels
        got = np.array([m.eigenvalue for m in a.modes])
        expected = np.array([m.eigenvalue for m in b.modes])
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-10)


# ------------------------------------------------------------------ the cache, as processes see it
COMMAND = ["-m", "rotorbody.cli", "modes", "--set", "lock_number=0", "--json"]


def _run(cache: Path, **env) -> subprocess.CompletedProcess:
    environment = {**os.environ, "ROTORBODY_CACHE": str(cache), "PYTHONPATH": str(ROOT), **env}
    environment.pop("ROTORBODY_BACKEND", None) if "ROTORBODY_BACKEND" not in env else None
    return subprocess.run(
        [sys.executable, *COMMAND], capture_output=True, text=True, env=environment, timeout=600
    )


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """A cache with the rigid model derived and compiled, and the command's answer."""
    cache = tmp_path_factory.mktemp("cache")
    done = _run(cache)
    assert done.returncode == 0, done.stderr
    (library,) = cache.glob("rotorbody_rigid_eps2_*.so")
    return cache, library, json.loads(done.stdout)


def _corrupt(library: Path, kind: str) -> None:
    manifest = library.with_name(library.name + ".json")
    if kind == "flipped-byte":
        data = bytearray(library.read_bytes())
        data[len(data) // 2] ^= 0xFF
        library.write_bytes(bytes(data))
    elif kind == "truncated":
        library.write_bytes(library.read_bytes()[:4096])
    elif kind == "no-manifest":
        manifest.unlink()
    elif kind == "other-model":
        fields = json.loads(manifest.read_text())
        manifest.write_text(json.dumps({**fields, "entry_sha256": "0" * 64}))
    elif kind == "garbage-manifest":
        manifest.write_text("{not json")


@pytest.mark.parametrize(
    "kind", ["flipped-byte", "truncated", "other-model", "garbage-manifest", "no-manifest"]
)
def test_a_corrupt_library_is_rebuilt(built, tmp_path, kind):
    cache, library, expected = built
    shutil.copytree(cache, tmp_path / "cache")
    target = tmp_path / "cache" / library.name
    _corrupt(target, kind)
    stale = target.with_name(target.name + ".killed.tmp")  # a build killed by kill -9
    stale.mkdir()
    done = _run(tmp_path / "cache")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout) == expected
    lines = done.stderr.strip().splitlines()
    if kind == "no-manifest":  # as a library never built: rebuilt without a word
        assert lines == [], done.stderr
    else:
        assert len(lines) == 1 and "compiled equations" in lines[0], done.stderr
        assert "failed their check" in lines[0]
    assert not stale.exists()
    again = _run(tmp_path / "cache")
    assert again.returncode == 0 and again.stderr == "" and json.loads(again.stdout) == expected


def test_without_a_compiler_the_numpy_code_runs(built, tmp_path):
    cache, library, expected = built
    shutil.copytree(cache, tmp_path / "cache")
    for path in (tmp_path / "cache").glob("*.so*"):
        path.unlink()
    done = _run(tmp_path / "cache", PATH="/nonexistent", CC="")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout) == expected
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "no C compiler" in lines[0], done.stderr
    assert not list((tmp_path / "cache").glob("*.so"))


def test_a_bad_backend_is_one_line(tmp_path):
    done = _run(tmp_path, ROTORBODY_BACKEND="fortran")
    assert done.returncode == 2
    assert done.stderr.strip().count("\n") == 0 and "ROTORBODY_BACKEND" in done.stderr


def test_a_build_killed_by_kill_9_leaves_no_compiler(built, tmp_path):
    import signal
    import time

    psutil = pytest.importorskip("psutil")
    cache, library, expected = built
    shutil.copytree(cache, tmp_path / "cache")
    for path in (tmp_path / "cache").glob("*.so*"):
        path.unlink()
    # a compiler that takes 30 s: one the watcher did not kill would outlive the check
    slow = tmp_path / "bin"
    slow.mkdir()
    real = shutil.which("gcc") or shutil.which("cc")
    for name in ("gcc", "cc"):
        (slow / name).write_text(f'#!/bin/sh\nsleep 30\nexec {real} "$@"\n')
        (slow / name).chmod(0o755)
    env = {**os.environ, "ROTORBODY_CACHE": str(tmp_path / "cache"), "PYTHONPATH": str(ROOT)}
    env["PATH"] = f"{slow}:{env['PATH']}"
    env.pop("CC", None)
    env.pop("ROTORBODY_BACKEND", None)
    process = subprocess.Popen([sys.executable, *COMMAND], env=env, stdout=subprocess.DEVNULL)

    def compilers(work):
        found = []
        for p in psutil.process_iter(["cmdline"]):
            if any(str(work) in part for part in p.info["cmdline"] or []):
                found.append(p)
        return found

    deadline = time.monotonic() + 60
    work, running = None, []
    while not running and time.monotonic() < deadline and process.poll() is None:
        work = next(
            (p for p in (tmp_path / "cache").glob("*.so.*.tmp") if any(p.glob("*.c"))), None
        )
        running = compilers(work) if work is not None else []
        time.sleep(0.02)
    assert work is not None and running, "no compiler was seen running"
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    deadline = time.monotonic() + 5  # the watchers see their standard input close at once
    while compilers(work) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert compilers(work) == []  # a compiler left running would sleep 30 s more
    done = _run(tmp_path / "cache")  # the next run builds it, silently, and clears the folder
    assert done.returncode == 0 and done.stderr == "", done.stderr
    assert json.loads(done.stdout) == expected
    assert not work.exists() and list((tmp_path / "cache").glob("*.so"))
