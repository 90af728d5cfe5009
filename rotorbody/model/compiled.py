"""The generated equations compiled: a C extension built from the verified NumPy code.

:mod:`rotorbody.model.codegen` prints each component's residual, zero-state Jacobian and
section kinematics as NumPy functions ``NAME(out, x, p)``. Their cost is almost all NumPy's
per-operation overhead on small arrays (a rigid blade's residual: about a hundred array
operations per call, whatever the batch). This module compiles the same functions:

- **The source is the NumPy text itself**, transliterated expression by expression by
  :mod:`rotorbody.model.c_printer`, so the compiled code cannot drift from the reference it is
  tested against (``tests/test_compiled.py``: every function of every registered blade model
  agrees to 1e-12).
- **Every function keeps its signature** ``NAME(out, x, p)``: ``x`` and ``p`` are sequences of
  arrays (or numbers) broadcasting against ``out``'s leading axes (for a Jacobian, against its
  axes but the three of ``(kind, equation, coordinate)``), ``out`` a float64 or complex128
  array, written where the NumPy code writes it. A complex operand (a complex step) runs the
  complex kernel and needs a complex ``out``; the Jacobians take real operands only.
- **Built with the machine's C compiler** (``$CC``, else ``sysconfig``'s ``CC``, else ``cc``
  or ``gcc``; Python's and NumPy's headers) into a CPython extension: :data:`_FLAGS`, one
  translation unit of kernels per core (at most 8) compiled in parallel, then linked.

The extension is cached beside the NumPy entry: ``<entry>.<key>.so`` and a manifest
``<entry>.<key>.so.json`` with the library's SHA-256 and what built it (:func:`build_key`: the
entry's checksum, the printer's and this module's text, the flags, Python's and NumPy's
versions). A load checks them all before the library is opened; one that fails is rebuilt
with one line on stderr. The build runs under the entry's lock in a temporary folder, each
compiler under a watcher that kills it if the build's process dies (``kill -9`` included),
and the library is moved into place before its manifest. No compiler, a failed build, or a
cache that cannot be written: the NumPy functions are used, said in one line (once per
process). ``ROTORBODY_BACKEND=numpy`` selects them without a word.
"""

from __future__ import annotations

import hashlib
import importlib.machinery
import importlib.util
import json
import os
import shutil
import subprocess
import sys
import sysconfig
import tempfile
from pathlib import Path
from types import ModuleType

from rotorbody.model import c_driver, c_printer
from rotorbody.model.c_printer import TransliterationError, c_units

BACKENDS = ("compiled", "numpy")
"""``ROTORBODY_BACKEND``'s values: the compiled extension (the default), or the NumPy code."""

_FLAGS = ("-O1", "-fPIC", "-fcx-limited-range", "-fno-math-errno", "-w")
"""-O1: within 10 % of -O2's speed at about half its compile time (the 8-mode elastic blade's
functions take minutes at -O2); no fast-math, so IEEE semantics hold."""


# ------------------------------------------------------------------------- build and cache
def selected_backend() -> str:
    """``ROTORBODY_BACKEND`` (default ``compiled``); a bad value is a ValueError."""
    value = os.environ.get("ROTORBODY_BACKEND", "compiled") or "compiled"
    if value not in BACKENDS:
        raise ValueError(f"ROTORBODY_BACKEND={value!r} is unknown: valid are {', '.join(BACKENDS)}")
    return value


def compiler() -> list[str] | None:
    """The C compiler command (``$CC``, else sysconfig's CC, else cc or gcc on the PATH), or
    None."""
    chosen = (os.environ.get("CC") or "").split()
    configured = (sysconfig.get_config_var("CC") or "").split()
    for candidate in (chosen, configured, ["cc"], ["gcc"]):
        if candidate and shutil.which(candidate[0]):
            return candidate
    return None


def _cores() -> int:
    """The translation units of kernels: one per core this process may use, at most 8."""
    try:
        count = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        count = os.cpu_count() or 1
    return max(1, min(count, 8))


def _includes() -> list[str]:
    import numpy

    return [sysconfig.get_paths()["include"], numpy.get_include()]


def _module_name(model_hash: str) -> str:
    return f"_rotorbody_c_{model_hash[:24]}"


_SAID: set[str] = set()


def _say_once(message: str) -> None:
    if message not in _SAID:
        _SAID.add(message)
        print(f"rotorbody: {message}", file=sys.stderr)


def artefact_paths(entry: Path, key: dict[str, str]) -> tuple[Path, Path]:
    """The compiled extension beside a generated module's cache entry, and its manifest.

    The name carries a digest of the build key (:func:`build_key`), as the entry's carries the
    model hash: a new printer, new flags or another NumPy build a new library beside the old
    one, silently, and a manifest that disagrees with its name's key is damage.
    """
    digest = hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:12]
    library = entry.with_name(f"{entry.stem}.{digest}.so")
    return library, library.with_name(library.name + ".json")


_KEYS = {
    "entry_sha256": "generated module",
    "printer_sha256": "version of the C printer",
    "flags": "set of compiler flags",
    "python": "Python",
    "numpy": "NumPy",
}


def _read_manifest(library: Path, manifest: Path, expected: dict[str, str]) -> str | None:
    """None when the library and its manifest check out, else why not ("" when absent)."""
    try:
        fields = json.loads(manifest.read_text())
        data = library.read_bytes()
    except FileNotFoundError:
        return ""
    except (OSError, ValueError) as error:
        return f"unreadable: {error}"
    if not isinstance(fields, dict):
        return "its manifest is not an object"
    for key, value in expected.items():
        if fields.get(key) != value:
            return f"made from another {_KEYS.get(key, key)}"
    if hashlib.sha256(data).hexdigest() != fields.get("sha256"):
        return "its content does not match its checksum: edited or truncated"
    return None


def build_key(entry_checksum: str) -> dict[str, str]:
    """What a compiled library must have been built from: the NumPy entry (its checksum),
    this module's text (the C printer and the driver), the flags, Python's and NumPy's ABI."""
    import numpy

    digest = hashlib.sha256()
    for path in (Path(__file__), Path(c_printer.__file__), Path(c_driver.__file__)):
        digest.update(path.read_bytes())
    return {
        "entry_sha256": entry_checksum,
        "printer_sha256": digest.hexdigest(),
        "flags": " ".join(_FLAGS),
        "python": sys.implementation.cache_tag or "",
        "numpy": numpy.__version__,
    }


def load_compiled(
    entry: Path, python_source: str, checksum: str, model_hash: str, lock
) -> ModuleType | None:
    """The compiled functions of the generated module at ``entry`` (its verified module text
    ``python_source``, whose SHA-256 is ``checksum``), built if needed under ``lock`` (a
    context manager), or None (then the NumPy code is used).
    """
    name = _module_name(model_hash)
    if name in sys.modules:
        return sys.modules[name]
    expected = build_key(checksum)
    library, manifest = artefact_paths(entry, expected)
    problem = _read_manifest(library, manifest, expected)
    if problem is not None:
        with lock:
            problem = _read_manifest(library, manifest, expected)  # another process built it
            if problem is not None:
                if problem:
                    _say_once(
                        f"the compiled equations {library} failed their check ({problem}): "
                        "compiling them again"
                    )
                elif sys.stderr.isatty():  # progress for a person waiting, as the derivation's
                    print(
                        f"rotorbody: compiling the equations {entry.name} (first run only)",
                        file=sys.stderr,
                    )
                try:
                    units = c_units(python_source, name, _cores())
                except TransliterationError as error:
                    _say_once(f"the equations of {entry.name} are not compiled ({error})")
                    return None
                _build(library, manifest, units, expected)
                if _read_manifest(library, manifest, expected) is not None:
                    return None  # no compiler, or the build failed: said in one line
    return _open(library, name)


def _open(library: Path, name: str) -> ModuleType | None:
    loader = importlib.machinery.ExtensionFileLoader(name, str(library))
    spec = importlib.util.spec_from_file_location(name, str(library), loader=loader)
    if spec is None:
        return None
    try:
        module = importlib.util.module_from_spec(spec)
        loader.exec_module(module)
    except ImportError as error:
        _say_once(f"the compiled equations {library} do not load ({error}): NumPy code used")
        return None
    sys.modules[name] = module
    return module


_WATCHER = """
import os, signal, subprocess, sys, threading
child = subprocess.Popen(sys.argv[1:], stdout=subprocess.DEVNULL)
def orphaned():  # the standard input closes when the parent dies, even by kill -9
    while os.read(0, 4096):
        pass
    os.killpg(0, signal.SIGKILL)
threading.Thread(target=orphaned, daemon=True).start()
os._exit(child.wait())  # not sys.exit: the thread blocked in read must not delay the exit
"""
"""Runs one compiler command in its own process group and kills the group (the compiler's
own passes included) when the process that started it dies: a ``kill -9`` mid-build leaves no
compiler running."""


def _compile_all(commands: list[list[str]], work: Path) -> str | None:
    """Run the commands at once, each under the watcher (its standard input kept open until
    it ends); None, or the first failure's last line of output."""
    running = []
    for k, command in enumerate(commands):
        log = open(work / f"command-{k}.log", "wb")  # noqa: SIM115 (closed below)
        process = subprocess.Popen(
            [sys.executable, "-c", _WATCHER, *command],
            stdin=subprocess.PIPE,
            stderr=log,
            start_new_session=True,  # its own process group, which the watcher may kill
        )
        running.append((process, log))
    failure = None
    for process, log in running:
        process.wait()
        process.stdin.close()  # type: ignore[union-attr]
        log.close()
        if process.returncode != 0 and failure is None:
            lines = Path(log.name).read_text(errors="replace").strip().splitlines()
            failure = lines[-1] if lines else f"exit status {process.returncode}"
    return failure


def _build(library: Path, manifest: Path, units: dict[str, str], expected: dict[str, str]) -> None:
    """Compile the translation units ``units`` into ``library`` atomically, with its manifest.

    In a temporary folder beside the library (removed by the next build if a ``kill -9``
    leaves it); the kernels' units compile in parallel, then link. The library is moved into
    place before its manifest, so a manifest never names a missing or partial library. No
    compiler, a failed compilation, or a folder that cannot be written: one line, and the
    caller uses the NumPy code.
    """
    command = compiler()
    if command is None:
        _say_once("no C compiler (cc) found: the equations run as NumPy code (slower)")
        return
    for stale in library.parent.glob(library.name + ".*.tmp"):  # a build killed midway
        shutil.rmtree(stale, ignore_errors=True)
    try:
        work = Path(tempfile.mkdtemp(dir=library.parent, prefix=library.name + ".", suffix=".tmp"))
    except OSError as error:
        _say_once(
            f"cannot write the compiled equations in {library.parent} "
            f"({error.strerror or error}): the equations run as NumPy code (slower)"
        )
        return
    try:
        includes = [f"-I{path}" for path in _includes()]
        objects = []
        commands = []
        for file_name, text in units.items():
            (work / file_name).write_text(text)
            objects.append(str(work / (file_name[:-2] + ".o")))
            commands.append(
                [*command, *_FLAGS, *includes, "-c", str(work / file_name), "-o", objects[-1]]
            )
        target = work / "library.so"
        failure = _compile_all(commands, work) or _compile_all(
            [[*command, "-shared", *objects, "-o", str(target), "-lm"]], work
        )
        if failure is not None:
            _say_once(f"compiling the equations failed ({failure}): NumPy code used (slower)")
            return
        fields = {**expected, "sha256": hashlib.sha256(target.read_bytes()).hexdigest()}
        (work / "manifest.json").write_text(json.dumps(fields))
        for path in (target, work / "manifest.json"):
            os.chmod(path, user_file_mode())  # mkdtemp's 0700 folder; the files as the umask
        os.replace(target, library)
        os.replace(work / "manifest.json", manifest)
    except OSError as error:
        _say_once(f"cannot store the compiled equations ({error.strerror or error}): NumPy code")
    finally:
        shutil.rmtree(work, ignore_errors=True)


def user_file_mode() -> int:
    """0666 less the user's umask: the mode of a file the user's ``open`` would create (the
    caches' entries, against mkstemp's 0600)."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask
