"""The C driver of the compiled equations: the loop over a call's elements, in C.

``DRIVER`` is the extension's common part (:func:`rotorbody.model.c_printer.c_units` adds the
kernels, their tables and the module): ``drive`` takes ``out, x, p`` as the NumPy functions
do, finds every operand's strides against ``out``'s leading axes (broadcasting as NumPy does,
refusing what NumPy refuses), and walks the elements with an odometer, calling one kernel per
element; where an axis varies in a function's split operands only, it walks that axis
innermost and calls the outer kernel once per row (``rotorbody/model/c_printer.py``).
``KERNEL_HEADER`` heads every translation unit of kernels.
"""

MAX_DIMS = 32  # the C driver's limit on an out array's dimensions (NumPy's is 64)

KERNEL_HEADER = r"""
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

DRIVER = r"""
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
    int nsplit;                 /* the split operands (0: no two-level kernels) */
    const int *split_ops;       /* their positions among the operands */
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
    /* The split path: an axis along which only the split operands vary (the stations of a
       section function; the unit accelerations of a mass matrix's columns) is walked
       innermost, and what does not depend on them is computed once per row. */
    int axis = -1;
    if (f->nsplit > 0) {
        char is_split[n > 0 ? n : 1];
        memset(is_split, 0, sizeof(is_split));
        for (int j = 0; j < f->nsplit; j++) is_split[f->split_ops[j]] = 1;
        for (int d = 0; d < nd; d++) {
            if (shape[d] < 2 || (axis >= 0 && shape[d] <= shape[axis])) continue;
            int others_constant = 1;
            for (int k = 0; others_constant && k < n; k++)
                if (!is_split[k] && strides[(size_t)k * sd + d] != 0) others_constant = 0;
            if (others_constant) axis = d;
        }
    }
    int split = axis >= 0;
    if (split && axis != nd - 1) {  /* the split axis last: the loop order does not matter */
        npy_intp t = shape[axis]; shape[axis] = shape[nd - 1]; shape[nd - 1] = t;
        t = ostr[axis]; ostr[axis] = ostr[nd - 1]; ostr[nd - 1] = t;
        for (int k = 0; k < n; k++) {
            npy_intp *st = strides + (size_t)k * sd;
            t = st[axis]; st[axis] = st[nd - 1]; st[nd - 1] = t;
        }
    }
    int outer_nd = split ? nd - 1 : nd;  /* the axes walked by the odometer */
    npy_intp inner = split ? shape[nd - 1] : 1, rows = 1;
    for (int d = 0; d < outer_nd; d++) rows *= shape[d];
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
                    for (int j = 0; j < f->nsplit; j++) {
                        int k = f->split_ops[j];
                        char *xp = ptr[k] + i * strides[(size_t)k * sd + nd - 1];
                        in_c[k] = kind[k] ? *(cplx *)xp : (cplx)(*(double *)xp);
                    }
                    f->inner_c(in_c, keep_c, res_c);
                } else f->complex_(in_c, res_c);
                for (int s = 0; s < f->nslots; s++) *(cplx *)(o + offsets[s]) = res_c[s];
            } else {
                if (split) {
                    for (int j = 0; j < f->nsplit; j++) {
                        int k = f->split_ops[j];
                        in_d[k] = *(double *)(ptr[k] + i * strides[(size_t)k * sd + nd - 1]);
                    }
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
