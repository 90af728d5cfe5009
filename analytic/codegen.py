"""Generated numerical code for the derived equations, cached on disk.

For each component (blade, element, fuselage) the residual F(q, q', q'') of
:mod:`analytic.derive` is printed as a NumPy function with common subexpressions eliminated::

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
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

from analytic.blades import get_blade_model
from analytic.blades.base import BladeModel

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


def model_hash(model: BladeModel, ordering: str) -> str:
    """SHA-256 of everything that defines the generated code for ``model`` and ``ordering``."""
    digest = hashlib.sha256()
    files = (
        _HERE / "kinematics.py",
        _HERE / "derive.py",
        _HERE / "codegen.py",
        _HERE / "blades" / "base.py",
        *model.definition_files(),
    )
    for path in files:
        digest.update(path.name.encode())
        digest.update(Path(path).read_bytes())
    digest.update(f"{FORMAT_VERSION}|{ordering}|{model.name}".encode())
    digest.update(_sympy_version().encode())
    return digest.hexdigest()


def _sympy_version() -> str:
    # Read the installed version without importing SymPy (a warm start must stay light).
    from importlib.metadata import version

    return version("sympy")


@dataclass(frozen=True)
class GeneratedModel:
    """The loaded numerical functions of one blade model and ordering."""

    blade_model: str
    ordering: str
    module: ModuleType
    path: Path
    derivation_seconds: float | None  # set when this call derived it (a cold start)

    def jacobian(self, component: str):
        """The zero-state Jacobian function of a component, or None (exact ordering)."""
        return getattr(self.module, f"{component}_jacobian", None)

    def function(self, component: str):
        return getattr(self.module, component)

    def section(self, hub: bool = False):
        """The section-kinematics function, its argument, coordinate and parameter names."""
        name = "section_hub" if hub else "section"
        m = self.module
        return (
            getattr(m, name),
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


_LOADED: dict[tuple[str, str], GeneratedModel] = {}


def load_model(blade_model: str = "rigid", ordering: str = "eps2") -> GeneratedModel:
    """The generated functions for ``blade_model`` and ``ordering``, deriving them if needed.

    Memoised in the process; on disk keyed by :func:`model_hash`.
    """
    key = (blade_model, ordering)
    if key in _LOADED:
        return _LOADED[key]
    if ordering not in ("eps2", "exact"):
        raise ValueError(f"ordering={ordering!r} is unknown: valid are eps2, exact")
    model = get_blade_model(blade_model)
    path = cache_dir() / f"rotorbody_{blade_model}_{ordering}_{model_hash(model, ordering)[:20]}.py"
    seconds = None
    if not path.exists():
        if sys.stderr.isatty():  # progress for a person waiting; scripts see only results
            print(
                f"rotorbody: deriving the {ordering} equations of blade model {blade_model!r} "
                f"(first run only, about 10 s) into {path.parent}",
                file=sys.stderr,
            )
        start = time.perf_counter()
        source = generate_source(model, ordering)
        _write_atomic(path, source)
        seconds = time.perf_counter() - start
    module = _import(path)
    loaded = GeneratedModel(blade_model, ordering, module, path, seconds)
    _LOADED[key] = loaded
    return loaded


def _import(path: Path) -> ModuleType:
    name = f"_rotorbody_generated_{path.stem}"
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:  # pragma: no cover - a filesystem failure
        raise ImportError(f"cannot load generated code {path}")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def _write_atomic(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as handle:
            handle.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def generate_source(model: BladeModel, ordering: str) -> str:
    """Derive every component of ``model`` and print the module text."""
    from analytic import derive

    equations = derive.derive_all(model, ordering)  # type: ignore[arg-type]
    lines = [
        f'"""Generated by analytic.codegen for blade model {model.name!r}, ordering {ordering!r}.',
        "",
        "Do not edit: derived from the model definition and cached; see analytic/codegen.py.",
        '"""',
        "import numpy",
        "",
        f"MODEL_HASH = {model_hash(model, ordering)!r}",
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
