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
and the residuals also get a two-level kernel (:func:`_split_operands`), used where an axis of
the call varies in the stations or the accelerations only. :mod:`rotorbody.model.compiled`
builds and caches the result.
"""

from __future__ import annotations

import ast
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
    max_slots = max([len(f.outputs) for f in functions] + [1])
    kernels: list[tuple[str, list[str]]] = []  # (declaration, text)
    module = [DRIVER % {"maxd": MAX_DIMS, "maxslots": max_slots}]
    for f in functions:
        split = _split_operands(f)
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
        module.append(
            f'static const function_info {f.name}_info = {{"{f.name}", {f.n_arguments}, '
            f"{len(f.inputs) - f.n_arguments}, {f.n_core}, {len(f.outputs)}, {f.name}_slots, "
            f"rbk_{f.name}_d, {complex_kernel}, {tail}}};"
        )
        module.append(
            f"static PyObject *py_{f.name}(PyObject *self, PyObject *args) "
            f"{{ return drive(&{f.name}_info, args); }}"
        )
    module.insert(1, "\n".join(declaration for declaration, _ in kernels))
    module.append("static PyMethodDef methods[] = {")
    for f in functions:
        module.append(
            f'    {{"{f.name}", py_{f.name}, METH_VARARGS, "{f.name}(out, x, p): compiled."}},'
        )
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
