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
array of times, the step exponentials are one batched ``expm``, and the ordered product
Phi(T) = Phi_N ... Phi_1 is a pairwise tree of batched matrix products. No per-column ODE
solve. The characteristic exponents are ``log(lambda) / T`` of its eigenvalues (principal
logarithm: the imaginary parts are known modulo 2 pi / T, Floquet's frequency ambiguity).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.linalg import expm

_GAUSS = np.array([0.5 - np.sqrt(15.0) / 10.0, 0.5, 0.5 + np.sqrt(15.0) / 10.0])
_TOLERANCE = 1e-10


def _evaluate(a: Callable, times: np.ndarray) -> np.ndarray:
    """A at every time, (k, n, n): one vectorised call where A accepts an array."""
    try:
        values = np.asarray(a(times))
        if values.ndim == 3 and values.shape[0] == times.size:
            return values
    except (TypeError, ValueError):
        pass
    return np.array([np.asarray(a(float(t))) for t in times])


def _commutator(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    return x @ y - y @ x


def step_propagators(a_values: np.ndarray, h: float) -> np.ndarray:
    """Magnus-6 propagators of consecutive steps from A at their Gauss points, (N, n, n).

    ``a_values`` has shape (N, 3, n, n): A at the three Gauss points of each step.
    """
    a1_, a2_, a3_ = a_values[:, 0], a_values[:, 1], a_values[:, 2]
    b1 = h * a2_
    b2 = (np.sqrt(15.0) * h / 3.0) * (a3_ - a1_)
    b3 = (10.0 * h / 3.0) * (a3_ - 2.0 * a2_ + a1_)
    c1 = _commutator(b1, b2)
    c2 = -_commutator(b1, 2.0 * b3 + c1) / 60.0
    omega = b1 + b3 / 12.0 + _commutator(-20.0 * b1 - b3 + c1, b2 + c2) / 240.0
    return expm(omega)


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
        Magnus steps over the period. ``None`` doubles from 16 until two successive results
        agree to 1e-10 relative (the finer one is returned, ~64 times more accurate).
    t0 : float
        Start of the period.
    """
    if not (np.isfinite(period) and period > 0):
        raise ValueError(f"period={period!r} is invalid: valid range is a finite T > 0")
    if steps is not None:
        if int(steps) != steps or steps < 1:
            raise ValueError(f"steps={steps!r} is invalid: valid range is an integer >= 1")
        return _monodromy(a, period, int(steps), t0)
    n_steps, previous = 16, _monodromy(a, period, 16, t0)
    while True:
        n_steps *= 2
        current = _monodromy(a, period, n_steps, t0)
        scale = max(np.abs(current).max(), 1.0)
        if np.abs(current - previous).max() <= _TOLERANCE * scale:
            return current
        if n_steps >= 1 << 16:
            raise RuntimeError(
                f"monodromy did not converge to {_TOLERANCE:g} with {n_steps} steps "
                f"(last change {np.abs(current - previous).max() / scale:.3g})"
            )
        previous = current


def _monodromy(a: Callable, period: float, steps: int, t0: float) -> np.ndarray:
    h = period / steps
    starts = t0 + h * np.arange(steps)
    times = (starts[:, None] + h * _GAUSS[None, :]).ravel()
    values = _evaluate(a, times)
    if not np.all(np.isfinite(values)):
        raise ValueError("A(t) returned a non-finite value")
    n = values.shape[-1]
    return ordered_product(step_propagators(values.reshape(steps, 3, n, n), h))


def characteristic_exponents(monodromy_matrix: np.ndarray, period: float) -> np.ndarray:
    """Floquet characteristic exponents ``log(lambda) / T`` (principal values, complex).

    Real parts are the modal damping (> 0 unstable); imaginary parts lie in
    (-pi / T, pi / T] and are ambiguous by multiples of 2 pi / T.
    """
    multipliers = np.linalg.eigvals(monodromy_matrix)
    return np.log(multipliers.astype(complex)) / period
