"""Exponential time differencing: a fourth-order step whose stability ignores the stiff linear part.

The elastic blade models carry bending modes far above the frequencies of the response (the
fourth flap bending mode of ``elastic-4`` is at about 47/rev), and an explicit Runge-Kutta
step must stay inside its stability limit for them: classical RK4 needs 146 steps per rev
where the response needs 24. Splitting the equations as

    x' = L x + N(tau, x),    L constant (the stiff, linear structural part),

the ETDRK4 scheme of Cox & Matthews (J. Comput. Phys. 176, 430-455, 2002, eqs. 26-29)
integrates the linear part exactly and the rest by a fourth-order Runge-Kutta rule. With
z = h L and the functions phi_1(z) = (e^z - 1) / z, phi_2(z) = (e^z - 1 - z) / z^2 and
phi_3(z) = (e^z - 1 - z - z^2 / 2) / z^3, one step from x at tau is::

    a  = e^{z/2} x + (h/2) phi_1(z/2) N(tau, x)
    b  = e^{z/2} x + (h/2) phi_1(z/2) N(tau + h/2, a)
    c  = e^{z/2} a + (h/2) phi_1(z/2) (2 N(tau + h/2, b) - N(tau, x))
    x+ = e^z x + h [f_1 N(tau, x) + 2 f_2 (N(tau + h/2, a) + N(tau + h/2, b))
                    + f_3 N(tau + h, c)]

with f_1 = phi_1 - 3 phi_2 + 4 phi_3, f_2 = phi_2 - 2 phi_3 and f_3 = 4 phi_3 - phi_2 (Cox &
Matthews' coefficients, eq. 29, written in the phi functions). The same four evaluations of
the right-hand side as RK4. The phi functions of the matrix come from one exponential of an
augmented matrix (Sidje, "Expokit", ACM TOMS 24(1), 1998, Theorem 1): the first block row of
``exp([[z, I, 0, 0], [0, 0, I, 0], [0, 0, 0, I], [0, 0, 0, 0]])`` is
``[e^z, phi_1(z), phi_2(z), phi_3(z)]``, which holds for a singular L too (rigid-body and
inflow rows of L are zero: there the scheme is an explicit fourth-order Runge-Kutta rule).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.linalg import expm


def phi_functions(z: np.ndarray, order: int = 3) -> list[np.ndarray]:
    """``[e^z, phi_1(z), ..., phi_order(z)]`` of the square matrices z (..., n, n), by the
    exponential of the augmented matrix of the module docstring."""
    z = np.asarray(z, dtype=float)
    n = z.shape[-1]
    size = (order + 1) * n
    augmented = np.zeros((*z.shape[:-2], size, size))
    augmented[..., :n, :n] = z
    for k in range(order):
        augmented[..., k * n : (k + 1) * n, (k + 1) * n : (k + 2) * n] = np.eye(n)
    top = expm(augmented)[..., :n, :]
    return [top[..., :, k * n : (k + 1) * n] for k in range(order + 1)]


def _apply(matrix: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``matrix @ x`` over the last axis, the matrices' leading axes broadcasting against x's."""
    return (matrix @ x[..., None])[..., 0]


class ExponentialStep:
    """The ETDRK4 step of size h for x' = L x + N(tau, x) (module docstring).

    Parameters
    ----------
    linear : ndarray (..., n, n)
        The constant linear part L; leading axes (one L per point of a batch) broadcast
        against the states' leading axes when the step is applied.
    step : float
        The time step h.
    """

    def __init__(self, linear: np.ndarray, step: float) -> None:
        self.linear = np.asarray(linear, dtype=float)
        self.step = float(step)
        h = self.step
        exp_full, phi1, phi2, phi3 = phi_functions(h * self.linear)
        exp_half, phi1_half = phi_functions(0.5 * h * self.linear, order=1)
        self.exp_full, self.exp_half = exp_full, exp_half
        self.half = 0.5 * h * phi1_half
        self.f1 = h * (phi1 - 3.0 * phi2 + 4.0 * phi3)
        self.f2 = h * (phi2 - 2.0 * phi3)
        self.f3 = h * (4.0 * phi3 - phi2)

    @classmethod
    def stack(cls, steps: list[ExponentialStep]) -> ExponentialStep:
        """One step for a batch of points, each with its own L (the same h): the matrices
        stacked as (points, 1, n, n), to broadcast against states (points, trajectories, n)."""
        stacked = cls.__new__(cls)
        stacked.step = steps[0].step
        for name in ("linear", "exp_full", "exp_half", "half", "f1", "f2", "f3"):
            setattr(stacked, name, np.stack([getattr(s, name) for s in steps])[:, None])
        return stacked

    def __call__(
        self,
        rhs: Callable[[float, np.ndarray], np.ndarray],
        tau: float,
        x: np.ndarray,
        slope: np.ndarray | None = None,
    ) -> np.ndarray:
        """x at tau + h from x at tau, ``rhs(tau, x)`` the whole right-hand side
        (L x + N); ``slope`` is ``rhs(tau, x)`` when the caller has it already."""
        h, lin = self.step, self.linear

        def nonlinear(t, y, value=None):
            return (rhs(t, y) if value is None else value) - _apply(lin, y)

        n0 = nonlinear(tau, x, slope)
        start = _apply(self.exp_half, x)
        a = start + _apply(self.half, n0)
        na = nonlinear(tau + 0.5 * h, a)
        b = start + _apply(self.half, na)
        nb = nonlinear(tau + 0.5 * h, b)
        c = _apply(self.exp_half, a) + _apply(self.half, 2.0 * nb - n0)
        nc = nonlinear(tau + h, c)
        return (
            _apply(self.exp_full, x)
            + _apply(self.f1, n0)
            + _apply(self.f2, 2.0 * (na + nb))
            + _apply(self.f3, nc)
        )
