"""The C printer of the compiled equations: the generated NumPy code transliterated into C.

:mod:`rotorbody.model.codegen` prints each function as NumPy: the arguments and parameters
unpacked from ``x`` and ``p``, common subexpressions ``_xN = ...``, then ``out[..., i] = ...``
(a residual, a section function) or ``out[..., k, i, j, :] = ...`` (a zero-state Jacobian).
:func:`c_units` parses that text with :mod:`ast` and prints every expression as C in the same
order, every operation parenthesised as Python groups it: integer powers as products (``x**2``
as ``x*x``, as NumPy computes it), half-integer ones through square roots, numbers as doubles.
Anything else in the text is a :class:`TransliterationError` (the NumPy code is used then).

Each function becomes one kernel per element (``rbk_NAME_d``, and ``rbk_NAME_c`` for complex
steps), and the driver ``drive`` (C, :mod:`rotorbody.model.c_driver`) walks ``out``'s
leading axes with every operand's strides, broadcasting as NumPy does. The section functions
get a two-level kernel (:func:`_split_operands`, :func:`_split`), used where an axis of the
call varies in the stations only. A residual, linear in the accelerations, gets instead a
columns kernel ``NAME_columns`` (:func:`_columns_kernel`): its value at zero acceleration and
its derivatives in the accelerations in one pass, the mass matrix's columns of
:meth:`RotorBodySystem.residual_and_mass <rotorbody.model.system.RotorBodySystem.residual_and_mass>`
(a residual that is not linear as written keeps a two-level kernel along them).
:mod:`rotorbody.model.compiled` builds and caches the result.
"""

from __future__ import annotations

import ast
import math
from dataclasses import dataclass

from rotorbody.model.c_driver import DRIVER, KERNEL_HEADER, MAX_DIMS


class TransliterationError(ValueError):
    """A construct of the generated NumPy code that the C printer does not know."""


@dataclass(frozen=True)
class GeneratedFunction:
    """One function of the generated NumPy text: its inputs, temporaries and outputs."""

    name: str
    inputs: tuple[str, ...]  # x's names, then p's
    n_arguments: int
    n_core: int  # 1: out[..., i]; 3: out[..., k, i, j, :]
    statements: tuple[tuple[str, ast.expr], ...]  # temporaries in order
    outputs: tuple[tuple[tuple[int, ...], ast.expr], ...]  # (core index, expression)


def parse(source: str) -> list[GeneratedFunction]:
    """The functions of a generated module's text, as (inputs, temporaries, outputs)."""
    functions = []
    for node in ast.parse(source).body:
        if not isinstance(node, ast.FunctionDef):
            continue
        names: dict[str, list[str]] = {}
        statements: list[tuple[str, ast.expr]] = []
        outputs: list[tuple[tuple[int, ...], ast.expr]] = []
        n_core = 0
        for statement in node.body:
            if isinstance(statement, ast.Expr) and isinstance(statement.value, ast.Constant):
                continue  # the docstring
            if not isinstance(statement, ast.Assign) or len(statement.targets) != 1:
                raise TransliterationError(f"{node.name}: unexpected statement")
            target, value = statement.targets[0], statement.value
            if isinstance(target, ast.Tuple) and isinstance(value, ast.Name):
                names[value.id] = [_name(t) for t in target.elts]
            elif isinstance(target, ast.Name):
                statements.append((target.id, value))
            elif isinstance(target, ast.Subscript) and _name(target.value) == "out":
                core = _core_index(target.slice)
                n_core = n_core or len(core)
                if len(core) != n_core:
                    raise TransliterationError(f"{node.name}: out indexed two ways")
                outputs.append((core, value))
            else:
                raise TransliterationError(f"{node.name}: unexpected assignment")
        x, p = names.get("x", []), names.get("p", [])
        functions.append(
            GeneratedFunction(
                node.name, tuple(x + p), len(x), n_core or 1, tuple(statements), tuple(outputs)
            )
        )
    return functions


def _name(node: ast.expr) -> str:
    if not isinstance(node, ast.Name):
        raise TransliterationError(f"expected a name, found {ast.dump(node)[:60]}")
    return node.id


def _core_index(index: ast.expr) -> tuple[int, ...]:
    """``out[..., i]`` gives (i,); ``out[..., k, i, j, :]`` gives (k, i, j)."""
    parts = index.elts if isinstance(index, ast.Tuple) else [index]
    if not parts or not (isinstance(parts[0], ast.Constant) and parts[0].value is Ellipsis):
        raise TransliterationError("out is indexed without a leading ...")
    rest = parts[1:]
    if rest and isinstance(rest[-1], ast.Slice):
        rest = rest[:-1]
        if len(rest) != 3:
            raise TransliterationError("a Jacobian's out takes three indices before ':'")
    elif len(rest) != 1:
        raise TransliterationError("a residual's out takes one index")
    values = []
    for part in rest:
        if not (isinstance(part, ast.Constant) and type(part.value) is int):
            raise TransliterationError("out's indices must be integers")
        values.append(part.value)
    return tuple(values)


_FUNCTIONS = {  # NumPy's name: C's real and complex functions
    "cos": ("cos", "ccos"),
    "sin": ("sin", "csin"),
    "sqrt": ("sqrt", "csqrt"),
    "exp": ("exp", "cexp"),
    "log": ("log", "clog"),
    "tan": ("tan", "ctan"),
    "arctan": ("atan", "catan"),
}


def _constant(node: ast.expr) -> float | None:
    """The value of a constant expression (a number, a signed one, a ratio), else None."""
    try:
        value = ast.literal_eval(node)
    except (ValueError, SyntaxError, TypeError):
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Div):
            a, b = _constant(node.left), _constant(node.right)
            if a is not None and b is not None and b != 0:
                return a / b
        return None
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    return float(value)


def _print(node: ast.expr, complex_: bool) -> str:
    """One expression of the NumPy code in C (every operation parenthesised: Python's order)."""
    value = _constant(node)
    if value is not None:
        return repr(value) if value >= 0 else f"({value!r})"
    if isinstance(node, ast.Name):
        return f"v_{node.id}"
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        return f"(-{_print(node.operand, complex_)})"
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.UAdd):
        return _print(node.operand, complex_)
    if isinstance(node, ast.BinOp):
        if isinstance(node.op, ast.Pow):
            return _power(node, complex_)
        symbol = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/"}.get(type(node.op))
        if symbol is None:
            raise TransliterationError(f"operator {type(node.op).__name__} is not printed")
        return f"({_print(node.left, complex_)} {symbol} {_print(node.right, complex_)})"
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
        if _name(node.func.value) != "numpy" or node.func.attr not in _FUNCTIONS:
            raise TransliterationError(f"function numpy.{node.func.attr} is not printed")
        if len(node.args) != 1 or node.keywords:
            raise TransliterationError(f"numpy.{node.func.attr} with several arguments")
        c = _FUNCTIONS[node.func.attr][complex_]
        return f"{c}({_print(node.args[0], complex_)})"
    raise TransliterationError(f"expression {ast.dump(node)[:80]} is not printed")


def _power(node: ast.BinOp, complex_: bool) -> str:
    base = _print(node.left, complex_)
    exponent = _constant(node.right)
    powi, root, pw = ("powi_c", "csqrt", "cpow") if complex_ else ("powi_d", "sqrt", "pow")
    if exponent is None:
        return f"{pw}({base}, {_print(node.right, complex_)})"
    if exponent == 2:  # NumPy squares exactly
        return f"(({base}) * ({base}))"
    if exponent == int(exponent) and abs(exponent) <= 64:
        n = int(exponent)
        if n == 0:
            return "1.0"
        value = f"{powi}({base}, {abs(n)})"
        return value if n > 0 else f"(1.0 / {value})"
    if 2 * exponent == int(2 * exponent) and abs(exponent) <= 64:  # x**(n/2): sqrt
        n = int(2 * exponent)
        value = f"{root}({base})" if abs(n) == 1 else f"({powi}({root}({base}), {abs(n)}))"
        return value if n > 0 else f"(1.0 / {value})"
    return f"{pw}({base}, {exponent!r})"


def c_units(python_source: str, module_name: str, units: int = 1) -> dict[str, str]:
    """The C extension's translation units for a generated module's NumPy text (module
    docstring): ``module.c`` (the driver, the tables, the module) and ``units`` files of
    kernels, balanced by size, that compile in parallel.

    Every function has a real kernel; the residuals and the section functions a complex one
    too (the complex steps run through them). The zero-state Jacobians take real operands only
    (their callers pass azimuths and parameters).
    """
    functions = parse(python_source)
    columns_of = {}
    for f in functions:
        columns = _columns_kernel(f)
        if columns is not None:
            columns_of[f.name] = columns
    slots_needed = [len(f.outputs) for f in functions] + [c[2] for c in columns_of.values()]
    kernels: list[tuple[str, list[str]]] = [c[1] for c in columns_of.values()]
    module = [DRIVER % {"maxd": MAX_DIMS, "maxslots": max(slots_needed + [1])}]
    for f in functions:
        # a residual with its columns kernel needs no two-level kernels along the accelerations
        split = [] if f.name in columns_of else _split_operands(f)
        variants = [(False, "d", "double")]
        if not f.name.endswith("_jacobian"):
            variants.append((True, "c", "cplx"))
        for complex_, suffix, ctype in variants:
            kernels.append(_kernel(f, complex_, suffix, ctype))
            if split:
                kernels.extend(_split_kernels(f, complex_, suffix, ctype))
        slots = ", ".join(str(i) for core, _ in f.outputs for i in core) or "0"
        module.append(f"static const npy_intp {f.name}_slots[] = {{{slots}}};")
        if split:
            kept = len(_split(f).kept)
            module.append(f"static const int {f.name}_split[] = {{{', '.join(map(str, split))}}};")
            names = ", ".join(
                f"rbk_{f.name}_{part}_{t}" for t in "dc" for part in ("outer", "inner")
            )
            tail = f"{len(split)}, {f.name}_split, {kept}, {names}"
        else:
            tail = "0, NULL, 0, NULL, NULL, NULL, NULL"
        complex_kernel = f"rbk_{f.name}_c" if len(variants) == 2 else "NULL"
        module += _registered(
            f.name,
            f"{f.n_arguments}, {len(f.inputs) - f.n_arguments}, {f.n_core}, {len(f.outputs)}, "
            f"{f.name}_slots, rbk_{f.name}_d, {complex_kernel}, {tail}",
        )
    for name, (f, _, n_slots) in columns_of.items():
        slots = ", ".join(map(str, range(n_slots)))
        module.append(f"static const npy_intp {name}_columns_slots[] = {{{slots}}};")
        module += _registered(
            f"{name}_columns",
            f"{f.n_arguments}, {len(f.inputs) - f.n_arguments}, 1, {n_slots}, "
            f"{name}_columns_slots, rbk_{name}_columns_d, NULL, 0, NULL, 0, NULL, NULL, NULL, NULL",
        )
    module.insert(1, "\n".join(declaration for declaration, _ in kernels))
    module.append("static PyMethodDef methods[] = {")
    for name in [f.name for f in functions] + [f"{name}_columns" for name in columns_of]:
        module.append(f'    {{"{name}", py_{name}, METH_VARARGS, "{name}(out, x, p): compiled."}},')
    module.append("    {NULL, NULL, 0, NULL}\n};")
    module.append(
        f'static struct PyModuleDef definition = {{PyModuleDef_HEAD_INIT, "{module_name}", '
        f"NULL, -1, methods}};"
    )
    module.append(
        f"PyMODINIT_FUNC PyInit_{module_name}(void) {{ import_array(); "
        "return PyModule_Create(&definition); }"
    )
    bins: list[list[str]] = [[] for _ in range(max(1, units))]
    sizes = [0] * len(bins)
    for _, text in sorted(kernels, key=lambda k: -sum(map(len, k[1]))):
        k = sizes.index(min(sizes))
        bins[k].extend(text)
        sizes[k] += sum(map(len, text))
    files = {"module.c": "\n".join(module) + "\n"}
    for k, lines in enumerate(bins):
        files[f"kernels_{k}.c"] = KERNEL_HEADER + "\n".join(lines) + "\n"
    return files


def _registered(name: str, fields: str) -> list[str]:
    """A function's ``function_info`` table (its fields after the name) and its Python
    wrapper, which hands the call to the driver."""
    return [
        f'static const function_info {name}_info = {{"{name}", {fields}}};',
        f"static PyObject *py_{name}(PyObject *self, PyObject *args) "
        f"{{ return drive(&{name}_info, args); }}",
    ]


def _split_operands(f: GeneratedFunction) -> list[int]:
    """The operands along which a function is evaluated in two levels (their positions), or
    none: a section function's distance from the hinge ``x`` (the stations, the one operand
    that varies along their innermost axis), a residual's accelerations ``*_dd`` (the unit
    accelerations of the mass matrix's columns, :meth:`RotorBodySystem.residual_and_mass`; the
    residual is linear in them). What does not depend on them is computed once per row, as
    NumPy's broadcasting does; the rest once per value. Jacobians: none."""
    if f.name.endswith("_jacobian"):
        return []
    arguments = f.inputs[: f.n_arguments]
    if f.name.startswith("section"):
        return [arguments.index("x")] if "x" in arguments else []
    return [k for k, name in enumerate(arguments) if name.endswith("_dd")]


def _kernel(f: GeneratedFunction, complex_: bool, suffix: str, ctype: str) -> tuple[str, list[str]]:
    """``rbk_NAME_d(in, res)`` (or ``_c``): every output entry of one element; its
    declaration and its text."""
    signature = f"void rbk_{f.name}_{suffix}(const {ctype} *in, {ctype} *res)"
    lines = [signature + " {"]
    for k, name in enumerate(f.inputs):
        lines.append(f"    const {ctype} v_{name} = in[{k}];")
    for name, expr in f.statements:
        lines.append(f"    const {ctype} v_{name} = {_print(expr, complex_)};")
    for s, (_, expr) in enumerate(f.outputs):
        lines.append(f"    res[{s}] = {_print(expr, complex_)};")
    lines.append("}")
    return f"{signature};", lines


def _names(node: ast.expr) -> set[str]:
    return {n.id for n in ast.walk(node) if isinstance(n, ast.Name)}


@dataclass(frozen=True)
class _TwoLevels:
    """A split function's two kernels: the outer statements (once per row), the inner ones
    (once per value of the split operands), each output's expression and level, and the
    temporaries the inner kernel takes from the outer one (in order)."""

    outer: tuple[tuple[str, ast.expr], ...]
    inner: tuple[tuple[str, ast.expr], ...]
    outputs: tuple[tuple[ast.expr, bool], ...]  # (expression, computed in the inner kernel)
    kept: tuple[str, ...]


def _split(f: GeneratedFunction) -> _TwoLevels:
    """The two levels of a split function (:func:`_split_operands`).

    What depends on the split operands is the inner level. Inside its expressions, every
    largest subexpression that does not (the ``b * c`` of ``a * x_dd + b * c``) is hoisted
    into the outer level as a temporary ``_hN``, as NumPy's broadcasting computes it once per
    row: the same operations on the same operands, so the same numbers.
    """
    varying = {f.inputs[k] for k in _split_operands(f)}
    for name, expr in f.statements:
        if _names(expr) & varying:
            varying.add(name)
    hoisted: list[tuple[str, ast.expr]] = []

    def hoist(node: ast.expr) -> ast.expr:
        if not (_names(node) & varying):
            if isinstance(node, ast.Name) or _constant(node) is not None:
                return node
            name = f"_h{len(hoisted)}"
            hoisted.append((name, node))
            return ast.Name(id=name, ctx=ast.Load())
        if isinstance(node, ast.BinOp):
            return ast.BinOp(left=hoist(node.left), op=node.op, right=hoist(node.right))
        if isinstance(node, ast.UnaryOp):
            return ast.UnaryOp(op=node.op, operand=hoist(node.operand))
        if isinstance(node, ast.Call):
            return ast.Call(func=node.func, args=[hoist(a) for a in node.args], keywords=[])
        return node  # a split operand or a temporary that depends on one

    inner = tuple((name, hoist(expr)) for name, expr in f.statements if name in varying)
    outputs = tuple(
        (hoist(expr), True) if _names(expr) & varying else (expr, False) for _, expr in f.outputs
    )
    outer = tuple((n, e) for n, e in f.statements if n not in varying) + tuple(hoisted)
    used: set[str] = set()
    for _, expr in inner:
        used |= _names(expr)
    for expr, in_inner in outputs:
        if in_inner:
            used |= _names(expr)
    kept = tuple(name for name, _ in outer if name in used)
    return _TwoLevels(outer, inner, outputs, kept)


def _split_kernels(
    f: GeneratedFunction, complex_: bool, suffix: str, ctype: str
) -> list[tuple[str, list[str]]]:
    """``rbk_NAME_outer_d(in, keep, res)``: what does not depend on the split operands (kept
    temporaries into ``keep``, outputs into ``res``); ``rbk_NAME_inner_d(in, keep, res)``:
    the rest, per value of the split operands (:func:`_split`). Declarations and texts."""
    levels = _split(f)
    slot = {name: k for k, name in enumerate(levels.kept)}
    outer_signature = (
        f"void rbk_{f.name}_outer_{suffix}(const {ctype} *in, {ctype} *keep, {ctype} *res)"
    )
    inner_signature = (
        f"void rbk_{f.name}_inner_{suffix}(const {ctype} *in, const {ctype} *keep, {ctype} *res)"
    )
    outer = [outer_signature + " {"]
    inner = [inner_signature + " {"]
    for k, name in enumerate(f.inputs):
        outer.append(f"    const {ctype} v_{name} = in[{k}];")
        inner.append(f"    const {ctype} v_{name} = in[{k}];")
    for name, k in slot.items():
        inner.append(f"    const {ctype} v_{name} = keep[{k}];")
    for name, expr in levels.outer:
        outer.append(f"    const {ctype} v_{name} = {_print(expr, complex_)};")
        if name in slot:
            outer.append(f"    keep[{slot[name]}] = v_{name};")
    for name, expr in levels.inner:
        inner.append(f"    const {ctype} v_{name} = {_print(expr, complex_)};")
    for s, (expr, in_inner) in enumerate(levels.outputs):
        (inner if in_inner else outer).append(f"    res[{s}] = {_print(expr, complex_)};")
    return [
        (f"{outer_signature};", [*outer, "}"]),
        (f"{inner_signature};", [*inner, "}"]),
    ]


def _columns_kernel(
    f: GeneratedFunction,
) -> tuple[GeneratedFunction, tuple[str, list[str]], int] | None:
    """``rbk_NAME_columns_d(in, res)``: a residual at zero accelerations and its derivatives
    in them, in one pass (the Python name ``NAME_columns``), or None for a function without
    accelerations or not linear in them as written.

    The residual is linear in the accelerations q'' (:meth:`RotorBodySystem.mass_matrix`),
    so its value at unit acceleration j is the value at zero plus the derivative, and the
    derivative is free of q''. With the two levels of :func:`_split`, the value at zero is
    the inner level folded at q'' = 0 (:func:`_fold`), and the derivatives follow the inner
    level's expressions forward (:func:`_derivatives`), each term a product of an outer
    value and one acceleration: one pass per row instead of one inner evaluation per column.
    ``res[c * n + i]`` is equation i's value (c = 0) or its derivative in acceleration c - 1,
    for the n accelerations (one per coordinate, as many as equations). The operands are the
    function's own, the accelerations' values unused. Real operands only.
    """
    if f.name.startswith("section") or f.name.endswith("_jacobian"):
        return None
    accelerations = _split_operands(f)
    if not accelerations or f.n_core != 1:
        return None
    names = [f.inputs[k] for k in accelerations]
    if any(core[0] >= len(names) for core, _ in f.outputs):
        return None  # more equations than accelerations: not a component's residual
    levels = _split(f)
    known: dict[str, float] = dict.fromkeys(names, 0.0)
    derivatives: dict[str, dict[int, ast.expr | float]] = {n: {j: 1.0} for j, n in enumerate(names)}
    n = len(names)
    signature = f"void rbk_{f.name}_columns_d(const double *in, double *res)"
    lines = [signature + " {"]
    lines += [f"    const double v_{name} = in[{k}];" for k, name in enumerate(f.inputs)]
    lines += [f"    const double v_{name} = {_print(e, False)};" for name, e in levels.outer]
    for name, expr in levels.inner:
        value = _fold(expr, known)
        if isinstance(value, float):
            known[name] = value
        else:
            lines.append(f"    const double v_{name} = {_print(value, False)};")
        found = _derivatives(expr, derivatives)
        if found is None:
            return None  # not linear in the accelerations as written
        derivatives[name] = {}
        for j, term in found.items():
            term = _fold(_node(term), {})
            if isinstance(term, float):
                derivatives[name][j] = term
            else:
                lines.append(f"    const double v__d{j}{name} = {_print(term, False)};")
                derivatives[name][j] = ast.Name(id=f"_d{j}{name}", ctx=ast.Load())
    for (core, expr), (split_expr, inner) in zip(f.outputs, levels.outputs, strict=True):
        i = core[0]
        value = _fold(split_expr, known) if inner else expr
        lines.append(f"    res[{i}] = {_number_or_print(value)};")
        found = _derivatives(split_expr, derivatives) if inner else {}
        if found is None:
            return None
        for j in range(n):
            term = _fold(_node(found[j]), {}) if j in found else 0.0
            lines.append(f"    res[{(1 + j) * n + i}] = {_number_or_print(term)};")
    lines.append("}")
    return f, (f"{signature};", lines), (1 + n) * n


def _number_or_print(value: ast.expr | float) -> str:
    return repr(value) if isinstance(value, float) else _print(value, False)


def _derivatives(
    node: ast.expr, known: dict[str, dict[int, ast.expr | float]]
) -> dict[int, ast.expr | float] | None:
    """The derivatives of ``node`` in the accelerations (index: term), from those of the
    names in ``known``; None where ``node`` is not linear in them as written (a product or
    quotient of two factors that hold them, a function or power of one)."""
    if isinstance(node, ast.Name):
        return dict(known.get(node.id, {}))
    if isinstance(node, ast.UnaryOp):
        inner = _derivatives(node.operand, known)
        if inner is None or isinstance(node.op, ast.UAdd):
            return inner
        return {j: ast.UnaryOp(op=ast.USub(), operand=_node(t)) for j, t in inner.items()}
    if isinstance(node, ast.Call):
        found = [_derivatives(a, known) for a in node.args]
        return {} if all(d == {} for d in found) else None
    if not isinstance(node, ast.BinOp):
        return {}
    a, b = _derivatives(node.left, known), _derivatives(node.right, known)
    if a is None or b is None:
        return None
    if isinstance(node.op, ast.Add | ast.Sub):
        out = dict(a)
        for j, t in b.items():
            if isinstance(node.op, ast.Sub):
                t = ast.UnaryOp(op=ast.USub(), operand=_node(t))
            out[j] = ast.BinOp(left=_node(out[j]), op=node.op, right=_node(b[j])) if j in a else t
        return out
    if isinstance(node.op, ast.Mult) and not (a and b):
        if a:
            return {
                j: ast.BinOp(left=_node(t), op=ast.Mult(), right=node.right) for j, t in a.items()
            }
        return {j: ast.BinOp(left=node.left, op=ast.Mult(), right=_node(t)) for j, t in b.items()}
    if isinstance(node.op, ast.Div) and not b:
        return {j: ast.BinOp(left=_node(t), op=ast.Div(), right=node.right) for j, t in a.items()}
    return {} if not (a or b) else None


_AT_ZERO = {"sin": 0.0, "tan": 0.0, "arctan": 0.0, "sqrt": 0.0, "cos": 1.0, "exp": 1.0}


def _fold(node: ast.expr, known: dict[str, float]) -> ast.expr | float:
    """``node`` with the names of ``known`` replaced by their values and what they make
    constant folded (a float when all of it is): ``x * 0``, ``0 / x`` to 0; ``x * 1``,
    ``x + 0``, ``x - 0``, ``x / 1`` to x; ``0 - x`` to ``-x``; numbers combined exactly as C
    combines them (IEEE double); cos, sin... at 0."""
    value = _constant(node)
    if value is not None:
        return value
    if isinstance(node, ast.Name):
        return known.get(node.id, node)
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub | ast.UAdd):
        operand = _fold(node.operand, known)
        if isinstance(operand, float):
            return -operand if isinstance(node.op, ast.USub) else operand
        return ast.UnaryOp(op=node.op, operand=operand)
    if isinstance(node, ast.Call):
        argument = _fold(node.args[0], known)
        function = getattr(node.func, "attr", "")
        if isinstance(argument, float) and argument == 0.0 and function in _AT_ZERO:
            return _AT_ZERO[function]
        return ast.Call(func=node.func, args=[_node(argument)], keywords=[])
    if not isinstance(node, ast.BinOp):
        raise TransliterationError(f"expression {ast.dump(node)[:80]} is not folded")
    a, b = _fold(node.left, known), _fold(node.right, known)
    value = _folded_binop(node.op, a, b)
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ast.BinOp(left=_node(a), op=node.op, right=_node(b))
    return value


def _folded_binop(op: ast.operator, a: ast.expr | float, b: ast.expr | float):
    """``a op b`` folded (:func:`_fold`), or None when nothing folds."""
    x = a if isinstance(a, float) else None
    y = b if isinstance(b, float) else None
    both = x is not None and y is not None
    if isinstance(op, ast.Mult):
        if x == 0.0 or y == 0.0:
            return 0.0
        if x is not None and y is not None:
            return x * y
        if x == 1.0:
            return b
        if y == 1.0:
            return a
    elif isinstance(op, ast.Add):
        if x is not None and y is not None:
            return x + y
        if x == 0.0:
            return b
        if y == 0.0:
            return a
    elif isinstance(op, ast.Sub):
        if x is not None and y is not None:
            return x - y
        if y == 0.0:
            return a
        if x == 0.0 and not both:
            return ast.UnaryOp(op=ast.USub(), operand=_node(b))
    elif isinstance(op, ast.Div):
        if x == 0.0:
            return 0.0
        if x is not None and y is not None and y != 0.0:
            return x / y
        if y == 1.0:
            return a
    elif isinstance(op, ast.Pow) and x in (0.0, 1.0) and y is not None and y > 0:
        return x  # 0 ** n = 0, 1 ** n = 1 (n > 0: the generated code's integer and half powers)
    return None


def _node(value: ast.expr | float) -> ast.expr:
    return ast.Constant(value=value) if isinstance(value, float) else value
