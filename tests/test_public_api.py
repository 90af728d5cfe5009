"""The public API is documented like the ecosystem's (numpydoc, checked by numpydoc itself).

The public API is what the modules list in ``__all__`` (PEP 8's declaration of a module's
public names); docs/api.rst documents those modules and only those names. The other modules'
names are the stages' interfaces to each other (not underscored, because no module imports
another's private name: tests/test_architecture.py), described by docs/ARCHITECTURE.md.

Every public function and class has a summary, a Parameters section naming exactly its
signature's parameters, a Returns section where it returns a value, and an Examples section
whose code runs as a doctest (CI: ``pytest --doctest-modules rotorbody``). Every public method
of a public class has its summary, Parameters and Returns; a method that implements an
interface is documented once, on the interface (as Sphinx's autodoc inherits it). Every one
is fully annotated, so that the type checker (mypy, in CI) checks it.
"""

from __future__ import annotations

import ast
import importlib
import inspect
import re
from pathlib import Path

import pytest
from numpydoc.validate import validate

ROOT = Path(__file__).resolve().parents[1]
# numpydoc's codes: GL08 no docstring, SS01 no summary, PR01 a parameter not documented, PR02
# a documented parameter not in the signature, RT01 no Returns section, EX01 no Examples
FUNCTION_CHECKS = ("GL08", "SS01", "PR01", "PR02", "RT01", "EX01")
METHOD_CHECKS = ("GL08", "SS01", "PR01", "PR02", "RT01")


def _declared() -> dict[str, list[str]]:
    """Each public module that declares ``__all__`` in its source, with the names it lists
    (a private module, ``_parallel``, lists its names for its own package)."""
    found = {}
    for path in sorted((ROOT / "rotorbody").rglob("*.py")):
        tree = ast.parse(path.read_text())
        for node in tree.body:
            targets = node.targets if isinstance(node, ast.Assign) else []
            if any(getattr(t, "id", None) == "__all__" for t in targets):
                parts = list(path.relative_to(ROOT).with_suffix("").parts)
                if parts[-1] == "__init__":
                    parts.pop()
                if not any(part.startswith("_") for part in parts):  # not a private module
                    found[".".join(parts)] = list(ast.literal_eval(node.value))
    return found


def _public_objects() -> list[tuple[str, object]]:
    """(qualified name, object) of every public function and class, at its home module."""
    out = {}
    for module, names in _declared().items():
        namespace = importlib.import_module(module)
        for name in names:
            obj = getattr(namespace, name)
            if inspect.ismethod(obj):  # a registry's bound ``register``: Registry.register
                continue
            if inspect.isfunction(obj) or inspect.isclass(obj):
                out[f"{obj.__module__}.{obj.__qualname__}"] = obj
    return sorted(out.items())


def _public_methods() -> list[str]:
    """The qualified names of the public methods of the public classes, less those that
    implement or specialise a method documented on a base class (their own docstring, where
    they have one, says what is particular to them)."""
    out = []
    for qualified, obj in _public_objects():
        if not inspect.isclass(obj):
            continue
        for name, value in vars(obj).items():
            if name.startswith("_") or not inspect.isfunction(value):
                continue
            inherited = any(
                getattr(getattr(base, name, None), "__doc__", None) for base in obj.__mro__[1:]
            )
            if not inherited:
                out.append(f"{qualified}.{name}")
    return out


def _problems(qualified: str, checks: tuple[str, ...]) -> list[str]:
    report = validate(qualified)
    found = [f"{code} {message}" for code, message in report["errors"] if code in checks]
    examples = re.split(r"^\s*Examples\n\s*-{8}\n", report["docstring"], flags=re.M)
    if "EX01" in checks and len(examples) > 1 and ">>>" not in examples[1]:
        found.append("EX01 the Examples section has no doctest (>>>)")
    return found


def test_the_public_api_is_declared():
    declared = _declared()
    for module in ("rotorbody", "rotorbody.analysis", "rotorbody.studies", "rotorbody.compare"):
        assert module in declared, f"{module} declares no __all__"
    assert len(_public_objects()) >= 60  # the size of the public API when this test was written


@pytest.mark.parametrize("qualified", [q for q, _ in _public_objects()])
def test_every_public_function_and_class_has_numpydoc_sections(qualified):
    assert _problems(qualified, FUNCTION_CHECKS) == []


@pytest.mark.parametrize("qualified", _public_methods())
def test_every_public_method_has_numpydoc_sections(qualified):
    assert _problems(qualified, METHOD_CHECKS) == []


def _unannotated(qualified: str, function) -> list[str]:
    """The parameters (and ``return``) of a function without a type annotation."""
    signature = inspect.signature(function)
    missing = [
        name
        for name, parameter in signature.parameters.items()
        if name not in ("self", "cls") and parameter.annotation is inspect.Parameter.empty
    ]
    if signature.return_annotation is inspect.Signature.empty and function.__name__ != "__init__":
        missing.append("return")
    return missing


def _typed() -> list[tuple[str, object]]:
    """Every public function, method and hand-written constructor, to be fully annotated
    (the type checker, CI's mypy, then checks their bodies)."""
    out = []
    for qualified, obj in _public_objects():
        if inspect.isfunction(obj):
            out.append((qualified, obj))
        elif "__init__" in vars(obj) and not hasattr(obj, "__dataclass_fields__"):
            out.append((f"{qualified}.__init__", vars(obj)["__init__"]))
    for qualified in _public_methods():
        owner, _, name = qualified.rpartition(".")
        module, _, cls = owner.rpartition(".")
        out.append((qualified, vars(getattr(importlib.import_module(module), cls))[name]))
    return out


@pytest.mark.parametrize("qualified, function", _typed(), ids=[q for q, _ in _typed()])
def test_every_public_function_is_annotated(qualified, function):
    assert _unannotated(qualified, function) == []


def _undocumented(a, b=1):
    """A function whose docstring has no sections (the checker's planted defect)."""
    return a + b


def test_the_checker_finds_a_missing_section():
    codes = {p.split()[0] for p in _problems(f"{__name__}._undocumented", FUNCTION_CHECKS)}
    assert codes == {"PR01", "RT01", "EX01"}
    assert _unannotated("_undocumented", _undocumented) == ["a", "b", "return"]


def _listed(page: str) -> set[str]:
    text = (ROOT / "docs" / page).read_text()
    listed = set(re.findall(r"^\s+(rotorbody(?:\.\w+)*)\s*$", text, re.M))  # autosummary
    return listed | set(re.findall(r"^\.\. automodule:: (rotorbody(?:\.\w+)*)", text, re.M))


def test_the_api_reference_documents_the_declared_modules():
    """docs/api.rst lists every module that declares ``__all__`` and no other; the other
    modules' docstrings are docs/internals.rst's."""
    assert _listed("api.rst") == set(_declared())
    every = {
        ".".join(p.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__")
        for p in (ROOT / "rotorbody").rglob("*.py")
        if p.name != "__main__.py"
    }
    assert _listed("internals.rst") == every - set(_declared())
