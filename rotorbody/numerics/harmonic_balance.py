"""Periodic orbits of autonomous systems by harmonic balance, continued by pseudo-arclength.

An orbit of z' = f(z, p) with angular frequency omega (period T = 2 pi / omega) is a truncated
Fourier series in theta = omega tau,

    z(theta) = a sum_b X_b phi_b(theta),   phi = [1, cos theta, sin theta, ..., sin H theta]

(:func:`rotorbody.numerics.periodic.fourier_basis`), and the balance asks that the residual
omega dz/dtheta - f(z) have no component on any phi_b (Galerkin). The projection is computed
from M equally spaced samples of f (alternating frequency-time: Cameron & Griffin, J. Appl.
Mech. 56(1), 1989), M = 4 (H + 1) by default, so products of two truncated series are
projected without aliasing.

**The trivial orbit is deflated.** The amplitude a is split off, with ``|X| = 1``, and the
residual divided by it, so z = 0 (an orbit of every period) is not a solution. At a = 0 the
balance is the linearised one, f(a z) / a -> J(0) z: its solutions are the Hopf points, where
J(0) has the eigenvalues +- i omega. A phase condition (one coordinate's sin theta
coefficient is zero) fixes the orbit's time origin. The unknowns u = (X, a, omega, p) and the
N = d (2H + 1) + 2 equations g(u) = 0 define a curve: the branch, which starts at a Hopf point.

**Points and continuation.**

- Newton's method with one more equation (a or p held) gives a point.
- Pseudo-arclength continuation (Keller, "Numerical solution of bifurcation and nonlinear
  eigenvalue problems", 1977; Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed.,
  2010, sec. 4.4) predicts along the tangent (the null vector of dg/du) and corrects on the
  hyperplane normal to it. The arclength is measured in the bifurcation diagram's scaled plane
  (a / a_s, p / p_s), so the points are evenly spaced on the figure. It passes folds, where
  dp/ds changes sign; a fold is then located on the branch, by regula falsi on dp/ds between
  the two points about the sign change.

**Stability.** The Floquet multipliers are those of the variational equations
dz' = J(z(tau)) dz about the orbit: J at 2M equally spaced points of the orbit (its Fourier
series, exact between the balance's samples), its trigonometric interpolant
(:class:`rotorbody.numerics.periodic.TrigonometricInterpolant`), and the monodromy matrix by
the package's Magnus integrator (:func:`rotorbody.numerics.floquet.monodromy`, rtol 1e-10).
One multiplier, the shift along the orbit, is 1. Hill's method gives the same multipliers from
the balance's own Jacobian (:meth:`HarmonicBalance.hill_multipliers`): the eigenvalues of
Hill's matrix -dg/dX approximate lambda + i k omega, every exponent lambda repeated at every
harmonic k, and the d whose eigenvectors are most centred on the mean are taken (Lazarus &
Thomas, "A harmonic-based method for computing the stability of periodic solutions of
dynamical systems", C. R. Mecanique 338(9), 2010: the energy's centroid over the signed
harmonics of the complex series nearest zero). With J at the M samples the two agree to 1e-8
(measured); twice the samples put the trivial multiplier nearer 1 (1.4e-7 against 1.5e-5 for
the saturating damper's cycle at H = 12: ``tests/test_branches.py``), and the monodromy costs
a fifth of the eigenvectors of Hill's matrix.

The Jacobian of f at the samples is central differences with a step ``jacobian_step``, all
in one call of f; the derivatives in a and p are differences of the residual.
``tests/test_harmonic_balance.py`` checks all of it against the closed forms of Bautin's
normal form, through its fold.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from rotorbody.errors import ConvergenceError
from rotorbody.numerics.floquet import monodromy
from rotorbody.numerics.periodic import TrigonometricInterpolant, fourier_basis


@dataclass(frozen=True)
class BalancedOrbit:
    """One point of a branch: an orbit z(tau) = sum_b C_b phi_b(omega tau).

    Parameters
    ----------
    coefficients : ndarray, (2H + 1, d)
        C = a X: the mean, then the cos and sin coefficients of each harmonic.
    frequency : float
        omega, the orbit's angular frequency in tau.
    parameter : float
        p.
    residual : float
        The balance's largest residual where Newton's method stopped.
    multipliers : ndarray, (d,)
        The Floquet multipliers (:meth:`HarmonicBalance.multipliers`), largest modulus first.

    Examples
    --------
    >>> import numpy as np
    >>> from rotorbody.numerics.harmonic_balance import BalancedOrbit
    >>> orbit = BalancedOrbit(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), 2.0, 0.0, 0.0,
    ...                       np.ones(2))
    >>> orbit.state(np.pi / 4).round(12).tolist()  # (cos 2 tau, sin 2 tau)
    [0.0, 1.0]
    """

    coefficients: np.ndarray
    frequency: float
    parameter: float
    residual: float
    multipliers: np.ndarray

    @property
    def amplitude(self) -> float:
        """a = ``|C|``, the branch's amplitude coordinate."""
        return float(np.linalg.norm(self.coefficients))

    @property
    def period(self) -> float:
        """T = 2 pi / omega."""
        return 2.0 * math.pi / self.frequency

    @property
    def harmonics(self) -> int:
        """H."""
        return (self.coefficients.shape[0] - 1) // 2

    @property
    def stable(self) -> bool:
        """Every multiplier but the trivial one (the nearest to 1) inside the unit circle."""
        others = np.delete(self.multipliers, np.argmin(np.abs(self.multipliers - 1.0)))
        return bool(np.all(np.abs(others) < 1.0))

    def state(self, tau) -> np.ndarray:
        """z at the times tau: shape (*tau.shape, d)."""
        basis = fourier_basis(self.frequency * np.asarray(tau, dtype=float), self.harmonics)
        return basis @ self.coefficients


@dataclass(frozen=True)
class Fold:
    """A fold of the branch, where dp/ds changes sign (:meth:`HarmonicBalance.branch`).

    Parameters
    ----------
    parameter, amplitude : float
        p and a at the fold.
    index : int
        The branch point after which dp/ds changes sign.

    Examples
    --------
    >>> from rotorbody.numerics.harmonic_balance import Fold
    >>> Fold(-0.25, 0.707, 3).index
    3
    """

    parameter: float
    amplitude: float
    index: int


class HarmonicBalance:
    """The harmonic balance of z' = f(z, p) (module docstring).

    Parameters
    ----------
    rhs : callable
        ``f(Z, p)`` for states Z (m, d), returning (m, d); autonomous.
    dimension : int
        d.
    harmonics : int
        H >= 1.
    phase_coordinate : int
        The coordinate whose sin theta coefficient is held at zero.
    samples : int, optional
        M >= 2H + 1; default 4 (H + 1).
    amplitude_scale, parameter_scale : float
        a_s and p_s: the differences' steps (1e-6 of them, at least) and the continuation's
        plane.
    jacobian_step : float
        The central differences' step for df/dz on the orbit.
    zero_step : float
        Their step at z = 0 (the linearisation that fixes the Hopf points), default
        ``jacobian_step``.

    Examples
    --------
    A linear oscillator's orbits (every amplitude at p = 0, frequency 1):

    >>> import numpy as np
    >>> from rotorbody.numerics.harmonic_balance import HarmonicBalance
    >>> def f(z, p):
    ...     return np.stack([p * z[:, 0] - z[:, 1], z[:, 0] + p * z[:, 1]], axis=-1)
    >>> hb = HarmonicBalance(f, 2, 2, phase_coordinate=1)
    >>> u = hb.start(np.array([1.0, -1j]), 1.1, 0.2, amplitude=0.5)
    >>> orbit = hb.orbit(hb.solve(u, hold="amplitude"))
    >>> round(orbit.frequency, 12), round(abs(orbit.parameter), 12), round(orbit.amplitude, 12)
    (1.0, 0.0, 0.5)
    """

    def __init__(
        self,
        rhs: Callable[[np.ndarray, float], np.ndarray],
        dimension: int,
        harmonics: int,
        phase_coordinate: int = 0,
        samples: int | None = None,
        amplitude_scale: float = 1.0,
        parameter_scale: float = 1.0,
        jacobian_step: float = 1e-7,
        zero_step: float | None = None,
    ) -> None:
        if harmonics < 1:
            raise ValueError(f"harmonics={harmonics!r} is invalid: valid is an integer >= 1")
        samples = 4 * (harmonics + 1) if samples is None else samples
        if samples < 2 * harmonics + 1:
            raise ValueError(f"samples={samples!r} is invalid: valid is >= 2 H + 1")
        self.rhs, self.d, self.harmonics = rhs, dimension, harmonics
        self.phase_coordinate = phase_coordinate
        self.amplitude_scale, self.parameter_scale = amplitude_scale, parameter_scale
        self.jacobian_step = jacobian_step
        self.zero_step = jacobian_step if zero_step is None else zero_step
        theta = 2.0 * math.pi * np.arange(samples) / samples
        self.basis = fourier_basis(theta, harmonics)  # S (M, B)
        weights = np.full(2 * harmonics + 1, 2.0 / samples)
        weights[0] = 1.0 / samples
        self.projection = (self.basis * weights).T  # P (B, M): Galerkin coefficients
        b = 2 * harmonics + 1
        self.rate = np.zeros((b, b))  # D: d/dtheta on the coefficients
        for k in range(1, harmonics + 1):
            self.rate[2 * k - 1, 2 * k] = k  # (a cos + b sin)' = k b cos - k a sin
            self.rate[2 * k, 2 * k - 1] = -k
        self._zero_jacobians: dict[float, np.ndarray] = {}

    @property
    def size(self) -> int:
        """The number of unknowns, d (2H + 1) + 3."""
        return self.d * (2 * self.harmonics + 1) + 3

    def split(self, u: np.ndarray) -> tuple[np.ndarray, float, float, float]:
        """(X (2H + 1, d), a, omega, p) from u."""
        return u[:-3].reshape(-1, self.d), float(u[-3]), float(u[-2]), float(u[-1])

    def start(
        self, vector: np.ndarray, frequency: float, parameter: float, amplitude: float = 0.0
    ) -> np.ndarray:
        """u for the orbit a Re(v e^(i theta)) (a linear mode's), with the phase condition
        met and ``|X| = 1``.

        Parameters
        ----------
        vector : ndarray, complex (d,)
            v.
        frequency, parameter, amplitude : float
            omega, p and a.

        Returns
        -------
        ndarray
            u.
        """
        v = np.asarray(vector, dtype=complex)
        v = v * np.exp(-1j * np.angle(v[self.phase_coordinate]))  # X_sin1[phase] = -Im = 0
        x = np.zeros((2 * self.harmonics + 1, self.d))
        x[1], x[2] = v.real, -v.imag
        x /= np.linalg.norm(x)
        return np.concatenate([x.ravel(), [amplitude, frequency, parameter]])

    def linear_start(self, parameter: float, frequency: float) -> np.ndarray:
        """u at a = 0 on the eigenvector of J(0) whose eigenvalue is nearest i ``frequency``
        (the start of a search for the Hopf point near ``parameter``).

        Parameters
        ----------
        parameter : float
            p.
        frequency : float
            The mode's angular frequency, > 0.

        Returns
        -------
        ndarray
            u, with omega the eigenvalue's imaginary part.
        """
        values, vectors = np.linalg.eig(self._zero_jacobian(parameter))
        k = int(np.argmin(np.abs(values - 1j * frequency)))
        return self.start(vectors[:, k], float(values[k].imag), parameter)

    def _zero_jacobian(self, p: float) -> np.ndarray:
        if p not in self._zero_jacobians:
            self._zero_jacobians = {p: self.jacobians(np.zeros((1, self.d)), p, self.zero_step)[0]}
        return self._zero_jacobians[p]

    def jacobians(self, z: np.ndarray, p: float, step: float | None = None) -> np.ndarray:
        """df/dz at the states z (m, d): (m, d, d), central differences (``step``, default
        ``jacobian_step``) in one call of f."""
        m, d = z.shape[0], self.d
        h = self.jacobian_step if step is None else step
        shifts = h * np.eye(d)
        stacked = np.concatenate([z[:, None, :] + shifts, z[:, None, :] - shifts], axis=1)
        values = self.rhs(stacked.reshape(-1, d), p).reshape(m, 2, d, d)
        return np.swapaxes((values[:, 0] - values[:, 1]) / (2.0 * h), 1, 2)

    def _scaled_rhs(self, x: np.ndarray, a: float, p: float) -> np.ndarray:
        """f(a S X) / a at the samples (the linearised J(0) S X at a = 0)."""
        z = self.basis @ x
        if a == 0.0:
            return z @ self._zero_jacobian(p).T
        return self.rhs(a * z, p) / a

    def residual(self, u: np.ndarray) -> np.ndarray:
        """g(u): the balance (2H + 1) d, the phase condition and ``|X|^2 - 1``."""
        x, a, omega, p = self.split(u)
        balance = omega * self.rate @ x - self.projection @ self._scaled_rhs(x, a, p)
        return np.concatenate(
            [balance.ravel(), [x[2, self.phase_coordinate], x.ravel() @ x.ravel() - 1.0]]
        )

    def hill_matrix(self, u: np.ndarray) -> np.ndarray:
        """-dg/dX of the balance rows: P J S - omega D, ((2H + 1) d, (2H + 1) d)."""
        x, a, omega, p = self.split(u)
        if a == 0.0:
            jac = np.broadcast_to(self._zero_jacobian(p), (self.basis.shape[0], self.d, self.d))
        else:
            jac = self.jacobians(a * self.basis @ x, p)
        hill = np.einsum("bj,jik,jc->bick", self.projection, jac, self.basis, optimize=True)
        hill -= omega * np.einsum("bc,ik->bick", self.rate, np.eye(self.d))
        n = x.size
        return hill.reshape(n, n)

    def jacobian(self, u: np.ndarray, g: np.ndarray | None = None) -> np.ndarray:
        """dg/du, (N, N + 1): Hill's matrix for X, the rest by differences."""
        x, a, omega, p = self.split(u)
        g = self.residual(u) if g is None else g
        n = x.size
        out = np.zeros((n + 2, n + 3))
        out[:n, :n] = -self.hill_matrix(u)
        out[n, 2 * self.d + self.phase_coordinate] = 1.0
        out[n + 1, :n] = 2.0 * x.ravel()
        out[:n, n + 1] = (self.rate @ x).ravel()
        step_a = 1e-6 * max(a, self.amplitude_scale)
        out[:, n] = (self.residual(_shifted(u, -3, step_a)) - g) / step_a
        step_p = 1e-7 * max(abs(p), self.parameter_scale)
        out[:, n + 2] = (
            self.residual(_shifted(u, -1, step_p)) - self.residual(_shifted(u, -1, -step_p))
        ) / (2.0 * step_p)
        return out

    def solve(
        self,
        u: np.ndarray,
        hold: str = "amplitude",
        tol: float = 1e-11,
        max_iterations: int = 12,
        constraint: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> np.ndarray:
        """A point of the branch by Newton's method.

        Parameters
        ----------
        u : ndarray
            The start.
        hold : {"amplitude", "parameter", "arclength"}
            The extra equation: a or p held at its start's value, or ``constraint``.
        tol : float
            On the largest residual.
        max_iterations : int
        constraint : (ndarray, ndarray), optional
            (w, u0) for ``hold="arclength"``: w . (u - u0) = 0.

        Returns
        -------
        ndarray
            u on the branch.

        Raises
        ------
        ConvergenceError
            Newton's residuals did not fall below ``tol``.
        """
        index = {"amplitude": -3, "parameter": -1}.get(hold)
        target = u.copy()
        history: list[float] = []
        for iteration in range(max_iterations + 1):
            g = self.residual(u)
            if index is not None:
                extra, row = 0.0, np.zeros(u.size)
                row[index] = 1.0
            elif constraint is not None:
                row, anchor = constraint
                extra = row @ (u - anchor)
            else:
                raise ValueError(
                    f"hold={hold!r} is invalid: valid are amplitude, parameter, "
                    "or arclength with a constraint"
                )
            history.append(float(max(np.abs(g).max(), abs(extra))))
            if history[-1] <= tol:
                return u
            if iteration == max_iterations or not np.isfinite(history[-1]):
                break
            system = np.vstack([self.jacobian(u, g), row])
            u = u + np.linalg.solve(system, -np.concatenate([g, [extra]]))
            if index is not None:
                u[index] = target[index]
        raise ConvergenceError(
            f"the harmonic balance did not converge in {len(history) - 1} Newton iterations "
            f"(residuals {', '.join(f'{r:.1e}' for r in history)})",
            "take a smaller continuation step, more harmonics, or start nearer the branch",
        )

    def tangent(self, u: np.ndarray, previous: np.ndarray) -> np.ndarray:
        """The unit null vector of dg/du, oriented along ``previous``."""
        t = np.linalg.solve(
            np.vstack([self.jacobian(u), previous]), np.r_[np.zeros(u.size - 1), 1.0]
        )
        return t / np.linalg.norm(t)

    def multipliers(self, u: np.ndarray) -> np.ndarray:
        """The Floquet multipliers of the variational equations (module docstring), largest
        modulus first."""
        x, a, omega, p = self.split(u)
        count = 2 * self.basis.shape[0]
        theta = 2.0 * math.pi * np.arange(count) / count
        samples = self.jacobians(a * fourier_basis(theta, self.harmonics) @ x, p)
        jacobian = TrigonometricInterpolant.through(samples, omega)
        values = np.linalg.eigvals(monodromy(jacobian, 2.0 * math.pi / omega, rtol=1e-10))
        return values[np.argsort(-np.abs(values), kind="stable")]

    def hill_multipliers(self, u: np.ndarray) -> np.ndarray:
        """The Floquet multipliers from Hill's matrix (module docstring), largest first."""
        x, _, omega, _ = self.split(u)
        values, vectors = np.linalg.eig(self.hill_matrix(u))
        v = vectors.reshape(x.shape[0], self.d, -1)
        # the complex series sum_k c_k e^(ik theta): c_(+-k) = (a_k -+ i b_k) / 2
        energy = np.concatenate(
            [
                np.abs(v[-2:0:-2] + 1j * v[-1:0:-2]) ** 2,  # k = -H .. -1
                np.abs(2.0 * v[:1]) ** 2,
                np.abs(v[1::2] - 1j * v[2::2]) ** 2,  # k = 1 .. H
            ]
        ).sum(axis=1)
        harmonics = np.arange(-self.harmonics, self.harmonics + 1)
        centroid = np.abs(harmonics @ energy / energy.sum(axis=0))
        chosen = values[np.argsort(centroid, kind="stable")[: self.d]]
        out = np.exp(chosen * 2.0 * math.pi / omega)
        return out[np.argsort(-np.abs(out), kind="stable")]

    def orbit(self, u: np.ndarray, with_multipliers: bool = True) -> BalancedOrbit:
        """The :class:`BalancedOrbit` at u."""
        x, a, omega, p = self.split(u)
        residual = float(np.abs(self.residual(u)).max())
        multipliers = self.multipliers(u) if with_multipliers else np.full(self.d, np.nan)
        return BalancedOrbit(a * x, omega, p, residual, multipliers)

    def branch(
        self,
        u: np.ndarray,
        step: float,
        max_points: int,
        parameter_range: tuple[float, float] = (-math.inf, math.inf),
        max_amplitude: float = math.inf,
        max_step: float | None = None,
        progress: Callable[[int, int], None] | None = None,
        stop: Callable[[np.ndarray], bool] | None = None,
    ) -> tuple[list[BalancedOrbit], list[Fold]]:
        """The branch from a point u by pseudo-arclength (module docstring), towards growing
        amplitude, until ``max_points`` or it leaves the parameter range or the amplitude.

        Parameters
        ----------
        u : ndarray
            A point of the branch (a Hopf point: a = 0).
        step, max_step : float
            The first and the largest step in the scaled plane (a / a_s, p / p_s); the step
            grows by 1.5 after an easy correction and halves after a failed one.
        max_points : int
        parameter_range : (float, float)
        max_amplitude : float
        progress : callable, optional
            Called with the points done and ``max_points``.
        stop : callable, optional
            ``stop(u)``: end the branch after the point u where it is true.

        Returns
        -------
        (list of BalancedOrbit, list of Fold)

        Raises
        ------
        ConvergenceError
            The step fell below 1e-6 of ``step`` (the last residuals).
        """
        max_step = 8.0 * step if max_step is None else max_step
        scales = np.zeros(u.size)
        scales[-3], scales[-1] = 1.0 / self.amplitude_scale, 1.0 / self.parameter_scale
        direction = np.zeros(u.size)
        direction[-3] = 1.0
        t = self.tangent(u, direction)
        points, tangents = [u], [t]
        size = step
        while len(points) < max_points:
            plane = t * scales
            norm = np.linalg.norm(plane)
            while True:
                predicted = points[-1] + size * t / norm
                row = plane * scales / norm
                try:
                    corrected = self.solve(
                        predicted, "arclength", max_iterations=6, constraint=(row, predicted)
                    )
                    break
                except ConvergenceError:
                    size /= 2.0
                    if size < 1e-6 * step:
                        raise
            t = self.tangent(corrected, t)
            points.append(corrected)
            tangents.append(t)
            size = min(1.5 * size, max_step)
            if progress is not None:
                progress(len(points), max_points)
            a, p = corrected[-3], corrected[-1]
            outside = not parameter_range[0] <= p <= parameter_range[1]
            if outside or a > max_amplitude or a < 0 or (stop is not None and stop(corrected)):
                break
        orbits = [self.orbit(v) for v in points]
        folds = [
            self._fold(points[k], points[k + 1], tangents[k], k)
            for k in range(len(points) - 1)
            if tangents[k][-1] * tangents[k + 1][-1] < 0.0 and points[k][-3] > 0.0
        ]  # at a Hopf point (a = 0) dp/ds is zero: not a fold
        return orbits, folds

    def _fold(self, left, right, tangent, index) -> Fold:
        """The fold between two branch points where dp/ds changes sign: regula falsi
        (Illinois) on the fraction sigma of the chord, each trial point corrected onto the
        branch on the hyperplane normal to the chord, until dp/ds < 1e-10 of the tangent."""
        chord = right - left
        row = chord / (chord @ chord)
        ends = [(0.0, tangent[-1]), (1.0, self.tangent(right, tangent)[-1])]
        side = 0
        point = left
        for _ in range(40):
            (s0, t0), (s1, t1) = ends
            sigma = (s0 * t1 - s1 * t0) / (t1 - t0)
            anchor = left + sigma * chord
            point = self.solve(anchor, "arclength", constraint=(row, anchor))
            rate = self.tangent(point, tangent)[-1]
            if abs(rate) < 1e-10:
                break
            if rate * t0 < 0.0:
                ends[1] = (sigma, rate)
                if side == 1:
                    ends[0] = (s0, t0 / 2.0)
                side = 1
            else:
                ends[0] = (sigma, rate)
                if side == -1:
                    ends[1] = (s1, t1 / 2.0)
                side = -1
        return Fold(float(point[-1]), float(point[-3]), index)


def _shifted(u, index, step):
    out = u.copy()
    out[index] += step
    return out
