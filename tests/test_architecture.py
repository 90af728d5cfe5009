"""The house's rules, read from the source: imports run one way, by stage, and close no cycle.

Every ``import`` and ``from ... import`` statement counts: at module level, inside a function
(a function-level import hides a cycle from Python's import machinery, not from a reader) and
under ``if TYPE_CHECKING:`` (an annotation names a dependency as surely as a call does).

The package's rooms, lowest first (docs/ARCHITECTURE.md): a module may import its own room
and the rooms below it, never one above.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("rotorbody",)
STAGES: tuple[tuple[str, ...], ...] = (
    ("rotorbody.errors", "rotorbody.numerics", "rotorbody.registry"),
    ("rotorbody.model",),
    ("rotorbody.aero",),
    ("rotorbody.trim",),
    ("rotorbody.stability",),
    ("rotorbody.loads",),
    ("rotorbody.dynamics",),
    ("rotorbody.analysis",),
    ("rotorbody",),  # the package's namespace: the notebook's entry points
    ("rotorbody.multibody",),
    ("rotorbody.compare", "rotorbody.engine", "rotorbody.locks", "rotorbody.provenance"),
    ("rotorbody.report",),
    ("rotorbody.studies", "rotorbody.plots"),
    ("rotorbody.cli", "rotorbody.__main__"),
)
ORDER = {room: rank for rank, rooms in enumerate(STAGES) for room in rooms}


def _room(module: str) -> str:
    """The room of a module: the longest room name that is the module or a package above it."""
    room = module
    while room not in ORDER:
        room = room.rpartition(".")[0]
    return room


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _modules() -> dict[str, Path]:
    return {
        _module_name(p): p for package in PACKAGES for p in sorted((ROOT / package).rglob("*.py"))
    }


def _imports(name: str, path: Path, known: set[str]) -> set[str]:
    """The project modules that ``name`` imports anywhere in its source."""
    tree = ast.parse(path.read_text(), filename=str(path))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()

    def add(target: str) -> None:
        # the longest project module that the dotted target names
        while target and target not in known:
            target = target.rpartition(".")[0]
        if target and target != name:
            found.add(target)

    for node in _executed(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                add(alias.name)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")
                anchor = anchor[: len(anchor) - node.level + 1]
                base = ".".join([*anchor, base] if base else anchor)
            for alias in node.names:
                full = f"{base}.{alias.name}"
                add(full if full in known else base)
    return found


def _executed(tree: ast.AST):
    """Every node of the tree, ``if TYPE_CHECKING:`` blocks and function bodies included."""
    yield from ast.walk(tree)


def _graph() -> dict[str, set[str]]:
    modules = _modules()
    known = set(modules)
    return {name: _imports(name, path, known) for name, path in modules.items()}


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle (as a path that returns to its start), or None."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        stack.append(node)
        for target in sorted(graph[node]):
            if state.get(target) == 1:
                return stack[stack.index(target) :] + [target]
            if target not in state:
                found = visit(target)
                if found:
                    return found
        stack.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state:
            found = visit(node)
            if found:
                return found
    return None


def test_the_graph_is_read():
    # the checker itself: it sees function-level imports and relative imports
    graph = _graph()
    assert "rotorbody.model.params" in graph["rotorbody.model.system"]
    assert "rotorbody.studies" in graph["rotorbody.cli"]  # inside a function


def test_type_checking_imports_are_counted():
    source = "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    import x\nimport y\n"
    tree = ast.parse(source)
    names = [a.name for n in _executed(tree) if isinstance(n, ast.Import) for a in n.names]
    assert sorted(names) == ["x", "y"]


def test_the_cycle_finder_finds_a_planted_cycle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None


def test_no_import_cycle_counting_function_level_and_type_checking_imports():
    cycle = _cycle(_graph())
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def test_every_module_is_in_a_room():
    # a new top-level module must be placed in the stage order, not slip in unranked
    assert all(_room(name) in ORDER for name in _modules())
    assert _room("rotorbody.model.blades.base") == "rotorbody.model"
    assert _room("rotorbody") == "rotorbody"


def test_the_rooms_checker_finds_a_planted_upward_import():
    graph = {"rotorbody.model.params": {"rotorbody.trim.state"}}
    assert _upward(graph) == ["rotorbody.model.params -> rotorbody.trim.state"]


def _upward(graph: dict[str, set[str]]) -> list[str]:
    return sorted(
        f"{source} -> {target}"
        for source, targets in graph.items()
        for target in targets
        if ORDER[_room(target)] > ORDER[_room(source)]
    )


def test_imports_run_one_way_by_stage():
    upward = _upward(_graph())
    assert not upward, "imports that run back up: " + ", ".join(upward)


def test_only_plotting_modules_import_matplotlib():
    offenders = []
    for name, path in _modules().items():
        tree = ast.parse(path.read_text())
        uses = any(
            (isinstance(n, ast.Import) and any(a.name.startswith("matplotlib") for a in n.names))
            or (isinstance(n, ast.ImportFrom) and (n.module or "").startswith("matplotlib"))
            for n in ast.walk(tree)
        )
        plotting = name == "rotorbody.plots" or name.startswith("rotorbody.report.")
        if uses and not plotting:
            offenders.append(name)
    assert not offenders, "matplotlib outside the plotting modules: " + ", ".join(offenders)


def _lines(path: Path) -> int:
    return len(path.read_text().splitlines())


def test_module_sizes():
    # one process per module: no module of the analytic rooms (up to rotorbody.analysis) over
    # 600 lines but the parameter table, and the perturbation equations a thin linearisation
    sizes = {name: _lines(path) for name, path in _modules().items()}
    analytic = {n for n in sizes if ORDER[_room(n)] <= ORDER["rotorbody.analysis"]}
    large = {n: k for n, k in sizes.items() if n in analytic and k > 600}
    assert set(large) <= {"rotorbody.model.params"}, large
    assert sizes["rotorbody.stability.perturbation"] <= 250


def _docstring_lines(node: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    first = node.body[0]
    if isinstance(first, ast.Expr) and isinstance(getattr(first, "value", None), ast.Constant):
        if isinstance(first.value.value, str):
            return first.end_lineno - first.lineno + 1
    return 0


def test_no_function_over_80_lines():
    # 80 lines of code from the def to the end: the docstring is not counted (a public
    # function's numpydoc sections and examples, tests/test_public_api.py, are documentation)
    long = []
    for name, path in _modules().items():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                length = node.end_lineno - node.lineno + 1 - _docstring_lines(node)
                if length > 80:
                    long.append(f"{name}.{node.name}: {length}")
    assert not long, long


def _private_imports(name: str, tree: ast.AST) -> list[str]:
    """``from M import _x`` of a project module M other than ``name`` (dunders are public)."""
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] in PACKAGES:
            for alias in node.names:
                private = alias.name.startswith("_") and not alias.name.endswith("__")
                if private and node.module != name:
                    found.append(f"{name}: from {node.module} import {alias.name}")
    return found


def test_the_private_import_finder_finds_a_planted_one():
    source = "from rotorbody.trim.propulsive import _hidden, public\nfrom rotorbody import x"
    assert _private_imports("rotorbody.other", ast.parse(source)) == [
        "rotorbody.other: from rotorbody.trim.propulsive import _hidden"
    ]


def test_no_module_imports_another_module_s_private_names():
    # a name with a leading underscore is its module's own; another module that needs it
    # needs a public name (issue 29: batched_trim and continuation took trim's internals)
    found = [
        line
        for name, path in _modules().items()
        for line in _private_imports(name, ast.parse(path.read_text()))
    ]
    assert not found, found
