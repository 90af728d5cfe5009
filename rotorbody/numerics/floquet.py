"""Floquet analysis of linear periodic systems x' = A(t) x.

The monodromy (Floquet transition) matrix Phi(T) is built from step propagators of a
sixth-order Magnus integrator on three Gauss-Legendre points per step (Blanes, Casas & Ros,
"Improved high order integrators based on the Magnus expansion", BIT 40(3), 2000, the
``Omega^[6]`` with two nested commutators; also Blanes, Casas, Oteo & Ros, Phys. Rep. 470,
2009, sec. 5): with the Gauss values A_1, A_2, A_3 on a step of length h,

    a1 = h A_2,  a2 = (sqrt(15) h / 3) (A_3 - A_1),  a3 = (10 h / 3) (A_3 - 2 A_2 + A_1)
    C1 = [a1, a2],  C2 = -[a1, 2 a3 + C1] / 60
    Omega = a1 + a3 / 12 + [-20 a1 - a3 + C1, a2 + C2] / 240,   Phi_step = expm(Omega).

All steps are vectorised: A is evaluated at every Gauss point in one call where it accepts an
array of times, the step exponentials are one batched scaling-and-squaring Pade-13
exponential (:func:`expm_batch`), and the ordered product Phi(T) = Phi_N ... Phi_1 is a pairwise
tree of batched matrix products. No per-column ODE solve.

Step count: with ``steps=None`` the steps double from 16; the error of the finer of two
results is estimated as ``|Phi_2N - Phi_N| / 63`` (sixth order: halving h divides the error by
64) and accepted below ``rtol`` relative to max(1, ``|Phi|``) (default 1e-8; the package's analyses
ask for 1e-10, :data:`ANALYSIS_RTOL`); for multipliers that are not defective this bounds their
error relative to max(1, ``|lambda|``) by the same order.

The characteristic exponents are ``log(lambda) / T`` of its eigenvalues (principal
logarithm: the imaginary parts are known modulo 2 pi / T, Floquet's frequency ambiguity).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from rotorbody.errors import ConvergenceError

_GAUSS = np.array([0.5 - np.sqrt(15.0) / 10.0, 0.5, 0.5 + np.sqrt(15.0) / 10.0])
_TOLERANCE = 1e-8
"""The default ``rtol`` of :func:`monodromy` and :func:`step_sequence` for a user's system."""
ANALYSIS_RTOL = 1e-10
"""The ``rtol`` the package's own Floquet analyses ask for
(:mod:`rotorbody.stability.floquet_modes`): the cross-model tests compare exponents to 1e-10."""


def _evaluate(a: Callable, times: np.ndarray) -> np.ndarray:
    """A at every time, (k, n, n): one vectorised call where A accepts an array."""
    try:
        values = np.asarray(a(times))
        if values.ndim == 3 and values.shape[0] == times.size:
            return values
    except (TypeError, ValueError):
        pass
    return np.array([np.asarray(a(float(t))) for t in times])


# Pade coefficients b_k and 1-norm bounds theta_m of Higham, "The scaling and squaring method
# for the matrix exponential revisited", SIAM J. Matrix Anal. Appl. 26(4), 2005, tables 2.1
# and 2.3 (algorithm 2.3): degree m is exact to double precision for ||A||_1 <= theta_m.
_PADE = {
    3: (120.0, 60.0, 12.0, 1.0),
    5: (30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0),
    7: (17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0),
    9: (
        17643225600.0,
        8821612800.0,
        2075673600.0,
        302702400.0,
        30270240.0,
        2162160.0,
        110880.0,
        3960.0,
        90.0,
        1.0,
    ),
    13: (
        64764752532480000.0,
        32382376266240000.0,
        7771770303897600.0,
        1187353796428800.0,
        129060195264000.0,
        10559470521600.0,
        670442572800.0,
        33522128640.0,
        1323241920.0,
        40840800.0,
        960960.0,
        16380.0,
        182.0,
        1.0,
    ),
}
_THETA = {
    3: 1.495585217958292e-2,
    5: 2.539398330063230e-1,
    7: 9.504178996162932e-1,
    9: 2.097847961257068e0,
    13: 5.371920351148152e0,
}


def expm_batch(x: np.ndarray) -> np.ndarray:
    """Matrix exponentials of a stack (..., n, n): Pade with scaling and squaring.

    Higham's 2005 algorithm with one choice for the whole stack, made on the largest 1-norm:
    the lowest Pade degree m in (3, 5, 7, 9) whose theta_m bound holds, else degree 13 with
    s squarings. A few batched products and one batched solve, against a Python loop over
    the stack in ``scipy.linalg.expm``.
    """
    x = np.asarray(x, dtype=float)
    norm = np.abs(x).sum(axis=-2).max() if x.size else 0.0
    degree = next((m for m in (3, 5, 7, 9) if norm <= _THETA[m]), 13)
    squarings = 0
    if degree == 13 and norm > _THETA[13]:
        squarings = int(np.ceil(np.log2(norm / _THETA[13])))
    a = x / 2.0**squarings
    b = _PADE[degree]
    eye = np.broadcast_to(np.eye(x.shape[-1]), x.shape)
    a2 = a @ a
    if degree == 13:
        a4 = a2 @ a2
        a6 = a4 @ a2
        u = a @ (
            a6 @ (b[13] * a6 + b[11] * a4 + b[9] * a2)
            + b[7] * a6
            + b[5] * a4
            + b[3] * a2
            + b[1] * eye
        )
        v = (
            a6 @ (b[12] * a6 + b[10] * a4 + b[8] * a2)
            + b[6] * a6
            + b[4] * a4
            + b[2] * a2
            + b[0] * eye
        )
    else:
        powers = [eye, a2]
        while len(powers) < (degree + 1) // 2:
            powers.append(powers[-1] @ a2)
        u = a @ sum(b[2 * j + 1] * p for j, p in enumerate(powers))
        v = sum(b[2 * j] * p for j, p in enumerate(powers))
    r = np.linalg.solve(v - u, v + u)
    for _ in range(squarings):
        r = r @ r
    return r


def _commutator(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    return x @ y - y @ x


def step_propagators(a_values: np.ndarray, h: float | np.ndarray) -> np.ndarray:
    """Magnus-6 propagators of consecutive steps from A at their Gauss points, (N, n, n).

    ``a_values`` has shape (N, 3, n, n): A at the three Gauss points of each step; ``h`` the
    steps' length, one for all or (N,).
    """
    h = np.asarray(h, dtype=float)
    if h.ndim:
        h = h[:, None, None]
    a1_, a2_, a3_ = a_values[:, 0], a_values[:, 1], a_values[:, 2]
    b1 = h * a2_
    b2 = (np.sqrt(15.0) * h / 3.0) * (a3_ - a1_)
    b3 = (10.0 * h / 3.0) * (a3_ - 2.0 * a2_ + a1_)
    c1 = _commutator(b1, b2)
    c2 = -_commutator(b1, 2.0 * b3 + c1) / 60.0
    omega = b1 + b3 / 12.0 + _commutator(-20.0 * b1 - b3 + c1, b2 + c2) / 240.0
    return expm_batch(omega)


def ordered_product(propagators: np.ndarray) -> np.ndarray:
    """Phi_N ... Phi_2 Phi_1 of a stack (N, n, n), by a pairwise tree of batched products."""
    p = propagators
    while p.shape[0] > 1:
        if p.shape[0] % 2:
            head, p = p[:1], p[1:]
            p = p.reshape(-1, 2, *p.shape[1:])
            p = p[:, 1] @ p[:, 0]
            p[0] = p[0] @ head[0]
        else:
            p = p.reshape(-1, 2, *p.shape[1:])
            p = p[:, 1] @ p[:, 0]
    return p[0]


def monodromy(
    a: Callable[[np.ndarray], np.ndarray],
    period: float,
    steps: int | None = None,
    t0: float = 0.0,
    rtol: float = _TOLERANCE,
    jumps: Sequence[tuple[float, np.ndarray]] = (),
) -> np.ndarray:
    """Floquet transition matrix Phi(t0 + T, t0) of x' = A(t) x.

    Parameters
    ----------
    a : callable
        ``A(t) -> (n, n)``; if it also accepts an array of k times and returns (k, n, n), it is
        called once for all Gauss points.
    period : float
        The period T (> 0).
    steps : int, optional
        Magnus steps over the period. ``None`` doubles from 16 until an estimated error is
        below ``rtol`` relative: that of the finer product, ``|Phi_2N - Phi_N| / 63``, or
        that of its Richardson extrapolation (:func:`_extrapolated_product`), which is then
        returned.
    t0 : float
        Start of the period.
    rtol : float
        The relative error accepted with ``steps=None`` (1e-14 <= rtol < 1; default 1e-8;
        module docstring).
    jumps : sequence of (float, ndarray)
        Times t0 <= t_j <= t0 + T where the state jumps, x(t_j+) = S_j x(t_j-) (a saltation
        matrix, :func:`rotorbody.numerics.switching.saltation_matrix`), in any order: the
        steps that hold one are split there (module docstring). A(t) may be discontinuous at
        them.
    """
    if steps is not None:
        return ordered_product(step_sequence(a, period, steps, t0, rtol, jumps))
    _check_period(period)
    if not (1e-14 <= rtol < 1.0):
        raise ValueError(f"rtol={rtol!r} is invalid: valid range is 1e-14 <= rtol < 1")
    with np.errstate(over="ignore", invalid="ignore"):  # a coarse product may overflow
        return _extrapolated_product(a, period, t0, rtol, _checked_jumps(jumps, period, t0))


def _extrapolated_product(a, period: float, t0: float, rtol: float, jumps=()) -> np.ndarray:
    """The monodromy to ``rtol`` by Richardson extrapolation of the doubled Magnus products.

    The Gauss-point Magnus step is time-symmetric, so the product's error expands in even
    powers of the step, h^6, h^8, ... (Hairer, Lubich & Wanner, *Geometric Numerical
    Integration*, 2006, sec. II.3). From Phi_N and Phi_2N the extrapolation
    ``E_2N = Phi_2N + (Phi_2N - Phi_N) / 63`` removes the h^6 term, and two of them estimate
    its error, ``|E_2N - E_N| / 255``. The plain product is returned where its own estimate
    ``|Phi_2N - Phi_N| / 63`` meets the tolerance first (as :func:`step_sequence` accepts
    it), else the extrapolation once its estimate does: the same products, fewer doublings.
    """
    extrapolated = None
    for _, current, previous, scale, estimate in _doublings(a, period, t0, jumps):
        if estimate <= rtol * scale:
            return current
        better = current + (current - previous) / 63.0
        if extrapolated is not None:
            if np.abs(better - extrapolated).max() / 255.0 <= rtol * scale:
                return better
        extrapolated = better
    raise _not_converged(a, period, t0, rtol, _MOST_STEPS, estimate / scale)


def step_sequence(
    a: Callable[[np.ndarray], np.ndarray],
    period: float,
    steps: int | None = None,
    t0: float = 0.0,
    rtol: float = _TOLERANCE,
    jumps: Sequence[tuple[float, np.ndarray]] = (),
) -> np.ndarray:
    """The Magnus step propagators Phi(t_k+1, t_k) over one period, (N, n, n).

    Same arguments as :func:`monodromy`, whose result is their ordered product; the
    intermediate transition matrices Phi(t_k, t0) (:func:`transition_matrices`) give the
    periodic Floquet eigenvectors. The steps are equal; a step that holds jumps is the
    product of the Magnus steps between them with their matrices.
    """
    _check_period(period)
    jumps = _checked_jumps(jumps, period, t0)
    if steps is not None:
        if int(steps) != steps or steps < 1:
            raise ValueError(f"steps={steps!r} is invalid: valid range is an integer >= 1")
        return _propagators(a, period, int(steps), t0, jumps)
    if not (1e-14 <= rtol < 1.0):
        raise ValueError(f"rtol={rtol!r} is invalid: valid range is 1e-14 <= rtol < 1")
    with np.errstate(over="ignore", invalid="ignore"):  # a coarse product may overflow
        return _converged_sequence(a, period, t0, rtol, jumps)


def _checked_jumps(jumps, period: float, t0: float) -> tuple[tuple[float, np.ndarray], ...]:
    """The jumps sorted by time, each inside [t0, t0 + T]."""
    checked = sorted(((float(t), np.asarray(m)) for t, m in jumps), key=lambda j: j[0])
    for t, _ in checked:
        if not (t0 <= t <= t0 + period):
            raise ValueError(
                f"jump time={t!r} is invalid: valid range is {t0:g} <= t <= {t0 + period:g}"
            )
    return tuple(checked)


def _converged_sequence(a, period: float, t0: float, rtol: float, jumps=()) -> np.ndarray:
    """Double the steps from 16 until the product changes by less than the tolerance."""
    for sequence, _, _, scale, estimate in _doublings(a, period, t0, jumps):
        if estimate <= rtol * scale:
            return sequence
    raise _not_converged(a, period, t0, rtol, _MOST_STEPS, estimate / scale)


_MOST_STEPS = 1 << 12  # the doubling's last step count


def _doublings(a, period: float, t0: float, jumps=()):
    """The Magnus step sequences of 32, 64, ... up to :data:`_MOST_STEPS` steps, each with its
    product, the previous product (half the steps), the scale max(``|Phi|``, 1) and the estimated
    error of the product ``|Phi_2N - Phi_N| / 63`` (the sixth-order method's)."""
    n_steps = 16
    previous = ordered_product(_propagators(a, period, n_steps, t0, jumps))
    while n_steps < _MOST_STEPS:
        n_steps *= 2
        sequence = _propagators(a, period, n_steps, t0, jumps)
        current = ordered_product(sequence)
        scale = max(np.abs(current).max(), 1.0)
        yield sequence, current, previous, scale, np.abs(current - previous).max() / 63.0
        previous = current


def _check_period(period: float) -> None:
    if not (np.isfinite(period) and period > 0):
        raise ValueError(f"period={period!r} is invalid: valid range is a finite T > 0")


def _not_converged(a, period, t0, rtol, n_steps, relative) -> ConvergenceError:
    """The error of a monodromy that doubling did not converge, with what to change."""
    cycles = np.abs(np.linalg.eigvals(a(t0))).max() * period / (2.0 * np.pi)
    return ConvergenceError(
        f"monodromy did not converge to rtol={rtol:g} with {n_steps} steps "
        f"(estimated error {relative:.3g}; the fastest motion makes about "
        f"{cycles:.3g} cycles per period)",
        "give steps= explicitly (more than 20 per cycle), or for a time-invariant "
        "system the MBC method (--method mbc)",
    )


def transition_matrices(propagators: np.ndarray) -> np.ndarray:
    """Phi(t_k, t0) for k = 0 .. N - 1 from the step propagators: the running product."""
    out = np.empty_like(propagators)
    out[0] = np.eye(propagators.shape[-1])
    for k in range(1, propagators.shape[0]):
        out[k] = propagators[k - 1] @ out[k - 1]
    return out


def _propagators(a: Callable, period: float, steps: int, t0: float, jumps=()) -> np.ndarray:
    """The propagators of ``steps`` equal steps (:func:`step_sequence`)."""
    h = period / steps
    if jumps:
        return _split_propagators(a, t0 + h * np.arange(steps + 1), jumps)
    starts = t0 + h * np.arange(steps)
    return step_propagators(_gauss_values(a, starts, h), h)


def _gauss_values(a: Callable, starts: np.ndarray, lengths) -> np.ndarray:
    """A at the Gauss points of steps from ``starts`` of ``lengths``, (N, 3, n, n)."""
    lengths = np.broadcast_to(np.asarray(lengths, dtype=float), starts.shape)
    times = (starts[:, None] + lengths[:, None] * _GAUSS[None, :]).ravel()
    values = _evaluate(a, times)
    if not np.all(np.isfinite(values)):
        raise ValueError("A(t) returned a non-finite value")
    n = values.shape[-1]
    return values.reshape(starts.size, 3, n, n)


def _split_propagators(a: Callable, edges: np.ndarray, jumps) -> np.ndarray:
    """The steps between ``edges``, each that holds jumps split there into Magnus steps (A
    at all their Gauss points in one call), their product taken with the jumps' matrices."""
    steps = edges.size - 1
    holder = np.minimum(np.searchsorted(edges, [t for t, _ in jumps], "right") - 1, steps - 1)
    cuts = np.sort(np.concatenate([edges, [t for t, _ in jumps]]))
    starts, lengths = cuts[:-1], np.diff(cuts)
    starts, lengths = starts[lengths > 0], lengths[lengths > 0]
    magnus = step_propagators(_gauss_values(a, starts, lengths), lengths)
    first = np.searchsorted(starts, edges[:-1])  # each step's first Magnus step
    out = magnus[first].copy()  # a step without jumps is its one Magnus step
    n = out.shape[-1]
    for k in np.unique(holder):
        product, piece = np.eye(n), first[k]
        held = [(t, m) for (t, m), j in zip(jumps, holder, strict=True) if j == k]
        events = [*held, (edges[k + 1], None)]
        for t, matrix in events:
            if piece < starts.size and starts[piece] < t:  # the Magnus step that ends at t
                product, piece = magnus[piece] @ product, piece + 1
            if matrix is not None:
                product = matrix @ product
        out[k] = product
    return out


def characteristic_exponents(monodromy_matrix: np.ndarray, period: float) -> np.ndarray:
    """Floquet characteristic exponents ``log(lambda) / T`` (principal values, complex).

    Real parts are the modal damping (> 0 unstable); imaginary parts lie in
    (-pi / T, pi / T] and are ambiguous by multiples of 2 pi / T.
    """
    multipliers = np.linalg.eigvals(monodromy_matrix)
    return np.log(multipliers.astype(complex)) / period


def non_trivial(multipliers: np.ndarray, trivial: int | None) -> np.ndarray:
    """The Floquet multipliers of a cycle but the trivial one.

    Parameters
    ----------
    multipliers : ndarray
        All of them.
    trivial : int or None
        The trivial one's index where it is known (by its eigenvector along the orbit:
        :meth:`rotorbody.numerics.harmonic_balance.HarmonicBalance.floquet`); None: the one
        nearest 1.

    Returns
    -------
    ndarray

    Examples
    --------
    >>> import numpy as np
    >>> from rotorbody.numerics.floquet import non_trivial
    >>> non_trivial(np.array([1.02, 0.999, 0.5]), None).tolist()
    [1.02, 0.5]
    """
    k = int(np.argmin(np.abs(multipliers - 1.0))) if trivial is None else trivial
    return np.delete(multipliers, k)
