"""Generated numerical code for the derived equations, cached on disk.

For each component (blade, element, fuselage) the residual F(q, q', q'') of
:mod:`rotorbody.model.derive` is printed as a NumPy function with common subexpressions eliminated::

    def element(out, x, p):   # x: arguments (q, q', q'', inputs), p: parameters
        ...
        out[..., 0] = ...

Every argument may be an array (blades, azimuths, a batch of complex-step perturbations); the
expressions broadcast. Only NumPy is imported, so a warm start never imports SymPy.

The module is written atomically to the cache folder (``$ROTORBODY_CACHE``, else
``$XDG_CACHE_HOME/rotorbody``, else ``~/.cache/rotorbody``) under a name carrying a SHA-256 of
the model definition: the text of the files that define it (kinematics, derivation, this code
generator, the blade model's own files), the SymPy version and the ordering. Change any of them
and the next load derives afresh; nothing generated is ever committed.

Nothing on disk is trusted blindly. Each entry's first line carries the SHA-256 of the rest of
the file and the model hash; a load verifies both and executes exactly the verified text. An
entry that fails (edited, truncated, empty, garbage, another model's) is derived again, said in
one line on stderr, and replaced atomically. Concurrent cold starts derive once (a lock file
beside the entry); a cache folder that cannot be written derives in memory with a one-line
warning. Entries are created with the user's umask.

The NumPy functions are the reference. By default (``ROTORBODY_BACKEND``, ``backend``) the
functions a :class:`GeneratedModel` hands out are their C transliteration,
:mod:`rotorbody.model.compiled`, built beside the entry on the first load and verified the
same way; the NumPy ones where no compiler works.
"""

from __future__ import annotations

import fcntl
import hashlib
import os
import sys
import tempfile
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

from rotorbody.model.blades import get_blade_model
from rotorbody.model.blades.base import BladeModel
from rotorbody.model.compiled import BACKENDS, load_compiled, selected_backend, user_file_mode
from rotorbody.model.elements.base import ElementModel, get_element_model

FORMAT_VERSION = "1"
COMPONENTS = (
    "blade",
    "element",
    "element_mass",
    "fuselage",
    "blade_hub",
    "element_mass_hub",
    "hub",
)
_HERE = Path(__file__).resolve().parent


def cache_dir() -> Path:
    """Folder of the generated-code cache (created on demand)."""
    if os.environ.get("ROTORBODY_CACHE"):
        return Path(os.environ["ROTORBODY_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "rotorbody"


def model_hash(model: BladeModel, ordering: str, law: ElementModel | None = None) -> str:
    """SHA-256 of everything that defines the generated code for ``model``, ``ordering`` and
    the element law ``law`` (default the linear one)."""
    law = get_element_model("linear") if law is None else law
    digest = hashlib.sha256()
    files = (
        _HERE / "kinematics.py",
        _HERE / "derive.py",
        _HERE / "axial_element.py",
        _HERE / "codegen.py",
        _HERE / "blades" / "base.py",
        _HERE / "elements" / "base.py",
        *model.definition_files(),
        *law.definition_files(),
    )
    for path in files:
        digest.update(path.name.encode())
        digest.update(Path(path).read_bytes())
    digest.update(f"{FORMAT_VERSION}|{ordering}|{model.name}|{law.name}".encode())
    digest.update(_sympy_version().encode())
    return digest.hexdigest()


def _sympy_version() -> str:
    # Read the installed version without importing SymPy (a warm start must stay light).
    from importlib.metadata import version

    return version("sympy")


@dataclass(frozen=True)
class GeneratedModel:
    """The loaded numerical functions of one blade model, ordering and element law."""

    blade_model: str
    ordering: str
    module: ModuleType
    path: Path
    derivation_seconds: float | None  # set when this call derived it (a cold start)
    element_model: str = "linear"
    compiled: ModuleType | None = None  # the C extension of rotorbody.model.compiled, if built

    @property
    def backend(self) -> str:
        """``compiled`` when the functions are the C extension's, else ``numpy``."""
        return "numpy" if self.compiled is None else "compiled"

    @property
    def _functions(self) -> ModuleType:
        return self.module if self.compiled is None else self.compiled

    def jacobian(self, component: str):
        """The zero-state Jacobian function of a component, or None (exact ordering)."""
        if not hasattr(self.module, f"{component}_jacobian"):
            return None
        return getattr(self._functions, f"{component}_jacobian")

    def function(self, component: str):
        return getattr(self._functions, component)

    def section(self, hub: bool = False):
        """The section-kinematics function, its argument, coordinate and parameter names."""
        name = "section_hub" if hub else "section"
        m = self.module
        return (
            getattr(self._functions, name),
            m.SECTION_ARGUMENTS[name],
            m.SECTION_COORDINATES[name],
            m.SECTION_PARAMETERS[name],
        )

    def arguments(self, component: str) -> tuple[str, ...]:
        return self.module.ARGUMENTS[component]

    def coordinates(self, component: str) -> tuple[str, ...]:
        return self.module.COORDINATES[component]

    def parameters(self, component: str) -> tuple[str, ...]:
        return self.module.PARAMETERS[component]


_LOADED: dict[tuple[str, str, str, str], GeneratedModel] = {}


def load_model(
    blade_model: str = "rigid",
    ordering: str = "eps2",
    element_model: str = "linear",
    backend: str | None = None,
) -> GeneratedModel:
    """The generated functions for ``blade_model``, ``ordering`` and the interblade element
    law ``element_model`` (:mod:`rotorbody.model.elements`), deriving them if needed.

    ``backend``: ``compiled`` (the C extension of :mod:`rotorbody.model.compiled`, built on
    the first run; the NumPy code where it cannot be) or ``numpy``; None: the environment's
    ``ROTORBODY_BACKEND``, else ``compiled``. Memoised in the process; on disk keyed by
    :func:`model_hash` and verified on load (module docstring).
    """
    backend = selected_backend() if backend is None else backend
    if backend not in BACKENDS:
        raise ValueError(f"backend={backend!r} is unknown: valid are {', '.join(BACKENDS)}")
    key = (blade_model, ordering, element_model, backend)
    if key in _LOADED:
        return _LOADED[key]
    if ordering not in ("eps2", "exact"):
        raise ValueError(f"ordering={ordering!r} is unknown: valid are eps2, exact")
    model = get_blade_model(blade_model)
    law = get_element_model(element_model)
    expected = model_hash(model, ordering, law)
    element = "" if element_model == "linear" else f"_{element_model}"
    path = cache_dir() / f"rotorbody_{blade_model}{element}_{ordering}_{expected[:20]}.py"
    text, problem = _read_entry(path, expected)
    seconds = None
    stored = True
    if text is None:
        with _locked(path):
            text, problem = _read_entry(path, expected)  # another process may have derived it
            if text is None:
                for stale in path.parent.glob(path.name + "*.tmp"):  # a write killed midway
                    stale.unlink(missing_ok=True)
                _say_deriving(path, blade_model, ordering, problem)
                start = time.perf_counter()
                text = _entry(generate_source(model, ordering, law), expected)
                seconds = time.perf_counter() - start
                stored = _store(path, text)
    module = _module(path, text)
    library = None
    if backend == "compiled" and stored:  # an in-memory derivation runs as NumPy code
        header, _, source = text.partition("\n")  # verified: the header's checksum is the body's
        checksum = _header_fields(header)["sha256"]
        library = load_compiled(path, source, checksum, expected, _locked(path))
    loaded = GeneratedModel(blade_model, ordering, module, path, seconds, element_model, library)
    _LOADED[key] = loaded
    return loaded


ENTRY_HEADER = "# rotorbody generated code"


def _entry(source: str, expected: str) -> str:
    """The cache entry of a generated module: a header line with the SHA-256 of the rest and
    the model hash, then the module text."""
    digest = hashlib.sha256(source.encode()).hexdigest()
    return f"{ENTRY_HEADER} sha256={digest} model={expected}\n{source}"


def _header_fields(first: str) -> dict[str, str]:
    """The ``key=value`` fields of an entry's header line (:func:`_entry`)."""
    return dict(item.split("=", 1) for item in first.split()[4:] if "=" in item)


def _read_entry(path: Path, expected: str) -> tuple[str | None, str | None]:
    """The verified text of a cache entry, or (None, why it is not usable)."""
    try:
        data = path.read_bytes()
    except (FileNotFoundError, NotADirectoryError):  # not there (yet)
        return None, None
    except OSError as error:
        return None, f"unreadable: {error.strerror or error}"
    first, _, body = data.partition(b"\n")
    fields = _header_fields(first.decode("ascii", "replace"))
    if not first.startswith(ENTRY_HEADER.encode()) or "sha256" not in fields:
        return None, "no checksum header: truncated, garbage or an older format"
    if fields.get("model") != expected:
        return None, "made from another model definition"
    if hashlib.sha256(body).hexdigest() != fields["sha256"]:
        return None, "its content does not match its checksum: edited or truncated"
    return data.decode(), None


def _module(path: Path, text: str) -> ModuleType:
    """The module of a verified entry, executed from that text (not re-read from disk)."""
    name = f"_rotorbody_generated_{path.stem}"
    module = ModuleType(name)
    module.__file__ = str(path)
    exec(compile(text, str(path), "exec"), module.__dict__)
    sys.modules[name] = module
    return module


def _say_deriving(path: Path, blade_model: str, ordering: str, problem: str | None) -> None:
    if problem is not None:  # a failed entry is always reported: it is replaced
        print(
            f"rotorbody: the cached equations {path} failed their check ({problem}): "
            "deriving them again",
            file=sys.stderr,
        )
    elif sys.stderr.isatty():  # progress for a person waiting; scripts see only results
        print(
            f"rotorbody: deriving the {ordering} equations of blade model {blade_model!r} "
            f"(first run only, about 10 s) into {path.parent}",
            file=sys.stderr,
        )


@contextmanager
def _locked(path: Path):
    """An exclusive lock beside ``path`` (concurrent cold starts derive once); none where the
    folder cannot be written (then every process derives in memory)."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle = open(path.with_name(path.name + ".lock"), "a")  # noqa: SIM115
    except OSError:
        yield
        return
    try:
        fcntl.flock(handle, fcntl.LOCK_EX)
        yield
    finally:
        handle.close()


def _store(path: Path, text: str) -> bool:
    """Write the entry atomically (True); an unwritable cache is said once and the run goes
    on (False) with the NumPy code, not compiled."""
    try:
        _write_atomic(path, text)
    except OSError as error:
        print(
            f"rotorbody: warning: cannot write the equations cache in {path.parent} "
            f"({error.strerror or error}): derived in memory for this run, as NumPy code "
            "(set ROTORBODY_CACHE to a writable folder to keep and compile them)",
            file=sys.stderr,
        )
        return False
    return True


def _write_atomic(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as handle:
            handle.write(text)
        os.chmod(tmp, user_file_mode())  # mkstemp's 0600 would hide a shared cache
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def generate_source(model: BladeModel, ordering: str, law: ElementModel | None = None) -> str:
    """Derive every component of ``model`` and print the module text."""
    from rotorbody.model import derive

    equations = derive.derive_all(model, ordering, law)  # type: ignore[arg-type]
    lines = [
        f'"""Generated by rotorbody.model.codegen: blade {model.name!r}, ordering {ordering!r}.',
        "",
        "Do not edit: derived from the model definition and cached (rotorbody/model/codegen.py).",
        '"""',
        "import numpy",
        "",
        f"MODEL_HASH = {model_hash(model, ordering, law)!r}",
        f"ARGUMENTS = {_meta(equations, lambda e: [s.name for s in e.arguments])}",
        f"COORDINATES = {_meta(equations, lambda e: [c.name for c in e.component.coords])}",
        f"PARAMETERS = {_meta(equations, lambda e: [s.name for s in e.component.params])}",
        "",
    ]
    for name in COMPONENTS:
        lines.extend(_function_source(name, equations[name]))
        if equations[name].zero_state_jacobian is not None:
            lines.extend(_jacobian_source(name, equations[name]))
    sections = [derive.section_kinematics(model, hub) for hub in (False, True)]
    for label, get in (
        ("ARGUMENTS", lambda s: s.arguments),
        ("COORDINATES", lambda s: [c.q for c in s.coords]),
        ("PARAMETERS", lambda s: s.params),
    ):
        table = {s.name: tuple(a.name for a in get(s)) for s in sections}
        lines.append(f"SECTION_{label} = {table!r}")
    lines.append("")
    for section in sections:
        lines.extend(_section_source(section))
    return "\n".join(lines) + "\n"


def _meta(equations: dict[str, Any], get) -> str:
    return repr({name: tuple(get(equations[name])) for name in COMPONENTS})


def _section_source(section) -> list[str]:
    """``section(out, x, p)``: the exact section kinematics (derive.SectionKinematics)."""
    import sympy as sp
    from sympy.printing.numpy import NumPyPrinter

    printer = NumPyPrinter({"fully_qualified_modules": True})
    replacements, reduced = sp.cse(
        list(section.outputs), symbols=sp.numbered_symbols("_x"), order="none"
    )
    body = [
        f"def {section.name}(out, x, p):",
        f'    """Section axes, velocity and partial velocities ({section.name})."""',
        f"    ({', '.join(a.name for a in section.arguments)},) = x",
        f"    ({', '.join(a.name for a in section.params)},) = p",
    ]
    for symbol, expr in replacements:
        body.append(f"    {symbol} = {printer.doprint(expr)}")
    for i, expr in enumerate(reduced):
        body.append(f"    out[..., {i}] = {printer.doprint(expr)}")
    body.extend(["", ""])
    return body


def _jacobian_source(name: str, eq) -> list[str]:
    """``NAME_jacobian(out, x, p)``: dF/dq, dF/dq', dF/dq'' about the zero state.

    ``x`` holds the component's extra inputs only (azimuth, blade spacing); ``out`` has shape
    (..., 3, equations, coordinates, rows) and is filled where the entry is not zero.
    """
    import sympy as sp
    from sympy.printing.numpy import NumPyPrinter

    printer = NumPyPrinter({"fully_qualified_modules": True})
    entries = [
        (k, i, j, matrix[i, j])
        for k, matrix in enumerate(eq.zero_state_jacobian)
        for i in range(matrix.rows)
        for j in range(matrix.cols)
        if matrix[i, j] != 0
    ]
    replacements, reduced = sp.cse(
        [e for *_, e in entries], symbols=sp.numbered_symbols("_x"), order="none"
    )
    body = [
        f"def {name}_jacobian(out, x, p):",
        f'    """Zero-state dF/dq, dF/dq\', dF/dq\'\' of the {name} component."""',
        f"    ({''.join(s.name + ', ' for s in eq.component.inputs)}) = x",
        f"    ({', '.join(s.name for s in eq.component.params)},) = p",
    ]
    for symbol, expr in replacements:
        body.append(f"    {symbol} = {printer.doprint(expr)}")
    for (k, i, j, _), expr in zip(entries, reduced, strict=True):
        body.append(f"    out[..., {k}, {i}, {j}, :] = {printer.doprint(expr)}")
    body.append("")
    body.append("")
    return body


def _function_source(name: str, eq) -> list[str]:
    import sympy as sp
    from sympy.printing.numpy import NumPyPrinter

    printer = NumPyPrinter({"fully_qualified_modules": True})
    rows = list(eq.residual)
    replacements, reduced = sp.cse(rows, symbols=sp.numbered_symbols("_x"), order="none")
    body = [f"def {name}(out, x, p):", f'    """Residual of the {name} component."""']
    args = [s.name for s in eq.arguments]
    params = [s.name for s in eq.component.params]
    body.append(f"    ({', '.join(args)},) = x")
    body.append(f"    ({', '.join(params)},) = p")
    for symbol, expr in replacements:
        body.append(f"    {symbol} = {printer.doprint(expr)}")
    for i, expr in enumerate(reduced):
        if expr != 0:
            body.append(f"    out[..., {i}] = {printer.doprint(expr)}")
    body.append("")
    body.append("")
    return body
