"""The C printer of the compiled equations: the generated NumPy code transliterated into C.

:mod:`rotorbody.model.codegen` prints each function as NumPy: the arguments and parameters
unpacked from ``x`` and ``p``, common subexpressions ``_xN = ...``, then ``out[..., i] = ...``
(a residual, a section function) or ``out[..., k, i, j, :] = ...`` (a zero-state Jacobian).
:func:`c_units` parses that text with :mod:`ast` and prints every expression as C in the same
order, every operation parenthesised as Python groups it: integer powers as products (``x**2``
as ``x*x``, as NumPy computes it), half-integer ones through square roots, numbers as doubles.
Anything else in the text is a :class:`TransliterationError` (the NumPy code is used then).

Each function becomes one kernel per element (``rbk_NAME_d``, and ``rbk_NAME_c`` for complex
steps), and the driver ``drive`` (C, below) walks ``out``'s leading axes with every operand's
strides, broadcasting as NumPy does. The section functions also get a two-level kernel
(:data:`SPLIT_ARGUMENT`). :mod:`rotorbody.model.compiled` builds and caches the result.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass

_MAX_DIMS = 32  # the C driver's limit on an out array's dimensions (NumPy's is 64)
_KERNEL_HEADER = r"""
#include <complex.h>
#include <math.h>

typedef double complex cplx;

static inline double powi_d(double x, int n) {
    double r = 1.0;
    for (;;) { if (n & 1) r *= x; n >>= 1; if (!n) return r; x *= x; }
}
static inline cplx powi_c(cplx x, int n) {
    cplx r = 1.0;
    for (;;) { if (n & 1) r *= x; n >>= 1; if (!n) return r; x *= x; }
}
"""

_DRIVER = r"""
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>
#include <complex.h>
#include <string.h>

typedef double complex cplx;
#define MAXD %(maxd)d

typedef void (*kernel_d)(const double *, double *);
typedef void (*kernel_c)(const cplx *, cplx *);

typedef struct {
    const char *name;
    int nx, np, ncore;          /* arguments, parameters, core axes of out (1 or 3) */
    int nslots;                 /* entries of out written */
    const npy_intp *slots;      /* their core indices, ncore per entry */
    kernel_d real;
    kernel_c complex_;
    int split;                  /* the operand varying along the innermost axis, or -1 */
    int nkeep;                  /* temporaries the inner kernel takes from the outer one */
    void (*outer_d)(const double *, double *, double *);
    void (*inner_d)(const double *, const double *, double *);
    void (*outer_c)(const cplx *, cplx *, cplx *);
    void (*inner_c)(const cplx *, const cplx *, cplx *);
} function_info;

static inline void load_d(int n, char **ptr, double *in) {
    for (int k = 0; k < n; k++) in[k] = *(double *)ptr[k];
}
static inline void load_c(int n, char **ptr, const int *kind, cplx *in) {
    for (int k = 0; k < n; k++) in[k] = kind[k] ? *(cplx *)ptr[k] : (cplx)(*(double *)ptr[k]);
}

/* One operand broadcast against the batch: its current pointer and byte strides. */
static int take_operand(PyObject *obj, int nd, const npy_intp *shape, PyObject **keep,
                        char **ptr, npy_intp *strides, int *is_complex, int position) {
    PyArrayObject *a;
    int type = NPY_DOUBLE;
    if (PyArray_Check(obj) && PyArray_ISCOMPLEX((PyArrayObject *)obj)) type = NPY_CDOUBLE;
    else if (PyComplex_Check(obj)) type = NPY_CDOUBLE;
    a = (PyArrayObject *)PyArray_FROMANY(obj, type, 0, 0, NPY_ARRAY_ALIGNED | NPY_ARRAY_NOTSWAPPED);
    if (a == NULL) return -1;
    *keep = (PyObject *)a;
    int ad = PyArray_NDIM(a);
    if (ad > nd) {
        PyErr_Format(PyExc_ValueError,
                     "operand %%d has %%d dimensions: it does not broadcast against out's %%d",
                     position, ad, nd);
        return -1;
    }
    for (int d = 0; d < nd; d++) {
        int k = d - (nd - ad);
        if (k < 0) { strides[d] = 0; continue; }
        npy_intp size = PyArray_DIM(a, k);
        if (size == shape[d]) strides[d] = PyArray_STRIDE(a, k);
        else if (size == 1) strides[d] = 0;
        else {
            PyErr_Format(PyExc_ValueError,
                         "operand %%d of size %%zd does not broadcast against out's %%zd",
                         position, (Py_ssize_t)size, (Py_ssize_t)shape[d]);
            return -1;
        }
    }
    *ptr = PyArray_BYTES(a);
    *is_complex = (type == NPY_CDOUBLE);
    return 0;
}

static PyObject *drive(const function_info *f, PyObject *args) {
    PyObject *out_obj, *xs, *ps;
    if (!PyArg_ParseTuple(args, "OOO", &out_obj, &xs, &ps)) return NULL;
    if (!PyArray_Check(out_obj)) {
        PyErr_Format(PyExc_TypeError, "%%s: out must be a NumPy array", f->name);
        return NULL;
    }
    PyArrayObject *out = (PyArrayObject *)out_obj;
    int out_complex;
    if (PyArray_TYPE(out) == NPY_DOUBLE) out_complex = 0;
    else if (PyArray_TYPE(out) == NPY_CDOUBLE) out_complex = 1;
    else {
        PyErr_Format(PyExc_TypeError, "%%s: out must be float64 or complex128", f->name);
        return NULL;
    }
    if (!PyArray_ISWRITEABLE(out) || !PyArray_ISALIGNED(out) || !PyArray_ISNOTSWAPPED(out)) {
        PyErr_Format(PyExc_ValueError, "%%s: out must be writeable, aligned, native", f->name);
        return NULL;
    }
    int ond = PyArray_NDIM(out);
    if (ond < f->ncore + (f->ncore == 3) || ond > MAXD) {
        PyErr_Format(PyExc_ValueError, "%%s: out has %%d dimensions", f->name, ond);
        return NULL;
    }
    /* core axes: the last one (residual, section) or the three before the last (Jacobian) */
    int first_core = f->ncore == 1 ? ond - 1 : ond - 4;
    npy_intp shape[MAXD], ostr[MAXD], cstr[3], cdim[3];
    int nd = 0;
    for (int d = 0; d < ond; d++) {
        if (d >= first_core && d < first_core + f->ncore) {
            cstr[d - first_core] = PyArray_STRIDE(out, d);
            cdim[d - first_core] = PyArray_DIM(out, d);
        } else {
            shape[nd] = PyArray_DIM(out, d);
            ostr[nd] = PyArray_STRIDE(out, d);
            nd++;
        }
    }
    npy_intp offsets[%(maxslots)d];
    for (int s = 0; s < f->nslots; s++) {
        npy_intp off = 0;
        for (int c = 0; c < f->ncore; c++) {
            npy_intp i = f->slots[s * f->ncore + c];
            if (i >= cdim[c]) {
                PyErr_Format(PyExc_ValueError, "%%s: out's core axis %%d is too short", f->name, c);
                return NULL;
            }
            off += i * cstr[c];
        }
        offsets[s] = off;
    }
    PyObject *xf = PySequence_Fast(xs, "x must be a sequence");
    if (xf == NULL) return NULL;
    PyObject *pf = PySequence_Fast(ps, "p must be a sequence");
    if (pf == NULL) { Py_DECREF(xf); return NULL; }
    int n = f->nx + f->np;
    PyObject *result = NULL;
    double *keep_d = NULL;
    cplx *keep_c = NULL;
    PyObject **keep = calloc(n, sizeof(PyObject *));
    char **ptr = malloc(n * sizeof(char *));
    npy_intp *strides = malloc((size_t)n * (nd > 0 ? nd : 1) * sizeof(npy_intp));
    int *kind = malloc(n * sizeof(int));
    double *in_d = malloc(n * sizeof(double) + %(maxslots)d * sizeof(double));
    cplx *in_c = malloc(n * sizeof(cplx) + %(maxslots)d * sizeof(cplx));
    if (!keep || !ptr || !strides || !kind || !in_d || !in_c) { PyErr_NoMemory(); goto done; }
    if (PySequence_Fast_GET_SIZE(xf) != f->nx || PySequence_Fast_GET_SIZE(pf) != f->np) {
        PyErr_Format(PyExc_ValueError,
                     "%%s: %%d arguments and %%d parameters expected, got %%zd and %%zd",
                     f->name, f->nx, f->np, PySequence_Fast_GET_SIZE(xf),
                     PySequence_Fast_GET_SIZE(pf));
        goto done;
    }
    int any_complex = 0;
    for (int k = 0; k < n; k++) {
        PyObject *o = k < f->nx ? PySequence_Fast_GET_ITEM(xf, k)
                                : PySequence_Fast_GET_ITEM(pf, k - f->nx);
        if (take_operand(o, nd, shape, &keep[k], &ptr[k], strides + (size_t)k * (nd > 0 ? nd : 1),
                         &kind[k], k) < 0) goto done;
        any_complex |= kind[k];
    }
    if (any_complex && !out_complex) {
        PyErr_Format(PyExc_TypeError, "%%s: a complex operand needs a complex128 out", f->name);
        goto done;
    }
    if (any_complex && f->complex_ == NULL) {
        PyErr_Format(PyExc_TypeError, "%%s is compiled for real operands only", f->name);
        goto done;
    }
    int sd = nd > 0 ? nd : 1;
    double *res_d = in_d + n;
    cplx *res_c = in_c + n;
    char *optr = PyArray_BYTES(out);
    npy_intp idx[MAXD];
    memset(idx, 0, sizeof(idx));
    /* The split path: only the split operand varies along the innermost axis (the stations
       of a section function), so what does not depend on it is computed once per row. */
    int split = f->split >= 0 && nd >= 1;
    for (int k = 0; split && k < n; k++)
        if (k != f->split && strides[(size_t)k * sd + nd - 1] != 0) split = 0;
    int outer_nd = split ? nd - 1 : nd;  /* the axes walked by the odometer */
    npy_intp inner = split ? shape[nd - 1] : 1, rows = 1;
    for (int d = 0; d < outer_nd; d++) rows *= shape[d];
    npy_intp xstride = split ? strides[(size_t)f->split * sd + nd - 1] : 0;
    npy_intp ostep = split ? ostr[nd - 1] : 0;
    keep_d = malloc((f->nkeep + 1) * sizeof(double));
    keep_c = malloc((f->nkeep + 1) * sizeof(cplx));
    if (!keep_d || !keep_c) { PyErr_NoMemory(); goto done; }
    for (npy_intp r = 0; r < rows; r++) {
        if (any_complex) load_c(n, ptr, kind, in_c);
        else load_d(n, ptr, in_d);
        if (split && any_complex) f->outer_c(in_c, keep_c, res_c);
        else if (split) f->outer_d(in_d, keep_d, res_d);
        for (npy_intp i = 0; i < inner; i++) {
            char *o = optr + i * ostep;
            if (any_complex) {
                if (split) {
                    char *xp = ptr[f->split] + i * xstride;
                    in_c[f->split] = kind[f->split] ? *(cplx *)xp : (cplx)(*(double *)xp);
                    f->inner_c(in_c, keep_c, res_c);
                } else f->complex_(in_c, res_c);
                for (int s = 0; s < f->nslots; s++) *(cplx *)(o + offsets[s]) = res_c[s];
            } else {
                if (split) {
                    in_d[f->split] = *(double *)(ptr[f->split] + i * xstride);
                    f->inner_d(in_d, keep_d, res_d);
                } else f->real(in_d, res_d);
                if (out_complex)
                    for (int s = 0; s < f->nslots; s++) *(cplx *)(o + offsets[s]) = res_d[s];
                else
                    for (int s = 0; s < f->nslots; s++) *(double *)(o + offsets[s]) = res_d[s];
            }
        }
        for (int d = outer_nd - 1; d >= 0; d--) {  /* the odometer: the next row */
            for (int k = 0; k < n; k++) ptr[k] += strides[(size_t)k * sd + d];
            optr += ostr[d];
            if (++idx[d] < shape[d]) break;
            for (int k = 0; k < n; k++) ptr[k] -= strides[(size_t)k * sd + d] * shape[d];
            optr -= ostr[d] * shape[d];
            idx[d] = 0;
        }
    }
    Py_INCREF(Py_None);
    result = Py_None;
done:
    if (keep) for (int k = 0; k < n; k++) Py_XDECREF(keep[k]);
    free(keep); free(ptr); free(strides); free(kind); free(in_d); free(in_c);
    free(keep_d); free(keep_c);
    Py_DECREF(xf); Py_DECREF(pf);
    return result;
}
"""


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
    module = [_DRIVER % {"maxd": _MAX_DIMS, "maxslots": max_slots}]
    for f in functions:
        split = (
            f.inputs.index(SPLIT_ARGUMENT) if SPLIT_ARGUMENT in f.inputs[: f.n_arguments] else -1
        )
        variants = [(False, "d", "double")]
        if not f.name.endswith("_jacobian"):
            variants.append((True, "c", "cplx"))
        for complex_, suffix, ctype in variants:
            kernels.append(_kernel(f, complex_, suffix, ctype))
            if split >= 0:
                kernels.extend(_split_kernels(f, complex_, suffix, ctype))
        slots = ", ".join(str(i) for core, _ in f.outputs for i in core) or "0"
        module.append(f"static const npy_intp {f.name}_slots[] = {{{slots}}};")
        if split >= 0:
            kept = len(_split(f)[2])
            names = ", ".join(
                f"rbk_{f.name}_{part}_{t}" for t in "dc" for part in ("outer", "inner")
            )
            tail = f"{split}, {kept}, {names}"
        else:
            tail = "-1, 0, NULL, NULL, NULL, NULL"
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
        files[f"kernels_{k}.c"] = _KERNEL_HEADER + "\n".join(lines) + "\n"
    return files


SPLIT_ARGUMENT = "x"
"""The argument along which a function is evaluated in two levels: the section functions'
distance from the hinge ``x``, the one operand that varies along their innermost axis (the
stations). What does not depend on it is computed once per blade and instant, as NumPy's
broadcasting does; the rest once per station."""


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


def _split(f: GeneratedFunction) -> tuple[set[str], list[int], list[str]]:
    """The temporaries that depend on the split argument, the outputs that do, and the
    temporaries the inner level takes from the outer one (in order)."""
    varying = {SPLIT_ARGUMENT}
    for name, expr in f.statements:
        if _names(expr) & varying:
            varying.add(name)
    inner_outputs = [s for s, (_, expr) in enumerate(f.outputs) if _names(expr) & varying]
    used: set[str] = set()
    for name, expr in f.statements:
        if name in varying:
            used |= _names(expr)
    for s in inner_outputs:
        used |= _names(f.outputs[s][1])
    kept = [name for name, _ in f.statements if name in used and name not in varying]
    return varying, inner_outputs, kept


def _split_kernels(
    f: GeneratedFunction, complex_: bool, suffix: str, ctype: str
) -> list[tuple[str, list[str]]]:
    """``rbk_NAME_outer_d(in, keep, res)``: what does not depend on the split argument (kept
    temporaries into ``keep``, outputs into ``res``); ``rbk_NAME_inner_d(in, keep, res)``:
    the rest, per value of the split argument. Declarations and texts."""
    varying, inner_outputs, kept = _split(f)
    slot = {name: k for k, name in enumerate(kept)}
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
    for name, expr in f.statements:
        line = f"    const {ctype} v_{name} = {_print(expr, complex_)};"
        if name in varying:
            inner.append(line)
        else:
            outer.append(line)
            if name in slot:
                outer.append(f"    keep[{slot[name]}] = v_{name};")
    for s, (_, expr) in enumerate(f.outputs):
        target = inner if s in inner_outputs else outer
        target.append(f"    res[{s}] = {_print(expr, complex_)};")
    return [
        (f"{outer_signature};", [*outer, "}"]),
        (f"{inner_signature};", [*inner, "}"]),
    ]
