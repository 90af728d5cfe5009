"""Peters-He finite-state inflow (the paper's "Inflow Equations"), any truncation, closed form.

The inflow over the disk is expanded as (the paper's equation)

    lambda(r, psi, t) = sum_m sum_n phi_n^m(r) [alpha_n^m(t) cos(m psi) + beta_n^m(t) sin(m psi)]

with n = m + 1, m + 3, ... and the radial shape functions ``phi_n^m(r) = Pbar_n^m(nu) / nu``,
``nu = sqrt(1 - r^2)``, where Pbar are the normalised associated Legendre functions of the first
kind, ``Pbar_n^m = (-1)^m P_n^m / rho_n^m``, ``(rho_n^m)^2 = (n + m)! / ((2n + 1) (n - m)!)``, so
that ``int_0^1 (Pbar_n^m)^2 d nu = 1`` (P_n^m with the Condon-Shortley phase, as
``scipy.special.lpmv``). The states obey

    M alpha' + V_c L_c^-1 alpha = tau^c / 2,     M beta' + V_s L_s^-1 beta = tau^s / 2.

Closed forms (D. A. Peters & C. J. He, "Finite state induced flow models. Part II:
three-dimensional rotor disk", J. Aircraft 32(2), 1995), with X = tan(chi / 2), chi the wake
skew angle, and ``H_n^m = (n + m - 1)!! (n - m - 1)!! / ((n + m)!! (n - m)!!)``:

* apparent mass, diagonal: ``K_n^m = (2 / pi) H_n^m``;
* influence coefficients between the row state (r, j) and the column state (m, n):
  ``L_c = X^m Gamma`` for r = 0, ``L_c = [X^|m-r| + (-1)^l X^(m+r)] Gamma`` and
  ``L_s = [X^|m-r| - (-1)^l X^(m+r)] Gamma`` for r >= 1, l = min(r, m), with
  ``Gamma_jn^rm = (-1)^((n+j-2r)/2) 2 sqrt((2n+1)(2j+1)) / (sqrt(H_n^m H_j^r) (n+j)(n+j+2)
  ((n-j)^2 - 1))`` for r + m even, ``pi sign(r - m) / (2 sqrt(H_n^m H_j^r) sqrt((2n+1)(2j+1)))``
  for r + m odd and ``|n - j| = 1``, and 0 otherwise. In axial flow only r = m survives and
  ``Gamma_jn^mm = int_0^1 Pbar_j^m(nu) Pbar_n^m(nu) nu d nu``: the projection of a pressure mode's
  induced flow (proportional to the pressure in axial flow) onto the inflow shapes, which
  ``tests/test_inflow.py`` checks by quadrature.

The truncation is by the highest power of r in the shape functions (phi_n^m is a polynomial of
degree n - 1 in r): ``highest_power`` 1 gives the paper's 3 states (alpha_1^0, alpha_2^1,
beta_2^1), 2 gives 6, 3 gives 10, 4 gives 15.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.special import lpmv

from rotorbody.aero.inflow.base import (
    InflowModel,
    MassFlow,
    momentum_inflow,
    register,
)
from rotorbody.model.params import RotorBodyParameters

__all__ = ["PetersHeInflow"]


def _double_factorial(k: int) -> int:
    return 1 if k <= 0 else math.prod(range(k, 0, -2))


def h_factor(m: int, n: int) -> float:
    """H_n^m = (n + m - 1)!! (n - m - 1)!! / ((n + m)!! (n - m)!!)."""
    return (
        _double_factorial(n + m - 1)
        * _double_factorial(n - m - 1)
        / (_double_factorial(n + m) * _double_factorial(n - m))
    )


def normalized_legendre(m: int, n: int, nu: np.ndarray) -> np.ndarray:
    """Pbar_n^m(nu) = (-1)^m P_n^m(nu) / rho_n^m, unit norm on [0, 1]."""
    rho2 = math.factorial(n + m) / ((2 * n + 1) * math.factorial(n - m))
    return (-1) ** m * lpmv(m, n, np.asarray(nu, dtype=float)) / math.sqrt(rho2)


def shape_function(m: int, n: int, r: np.ndarray) -> np.ndarray:
    """phi_n^m(r) = Pbar_n^m(nu) / nu, nu = sqrt(1 - r^2): a polynomial of degree n - 1 in r.

    Evaluated without the 0/0 at the tip (r = 1) by the polynomial form
    ``(-1)^m P_n^m(nu) / nu = r^m d^m P_n / d nu^m / nu`` through its values.
    """
    r = np.asarray(r, dtype=float)
    nu = np.sqrt(np.clip(1.0 - r**2, 0.0, None))
    with np.errstate(divide="ignore", invalid="ignore"):
        value = normalized_legendre(m, n, nu) / nu
    tip = nu < 1e-8
    if np.any(tip):  # continuous extension: fit the polynomial through interior points
        grid = np.linspace(0.0, 0.9, n + 2)
        coefficients = np.polyfit(grid, shape_function(m, n, grid), n - 1)
        value = np.where(tip, np.polyval(coefficients, r), value)
    return value


def states(highest_power: int, kind: str) -> list[tuple[int, int]]:
    """The (harmonic m, radial index n) of the cosine or sine states, m-major."""
    out = []
    for m in range(highest_power + 1):
        for n in range(m + 1, highest_power + 2, 2):
            if kind == "cos" or m > 0:
                out.append((m, n))
    return out


def _gamma(r: int, j: int, m: int, n: int) -> float:
    h = math.sqrt(h_factor(m, n) * h_factor(r, j))
    if (r + m) % 2 == 0:
        sign = (-1) ** ((n + j - 2 * r) // 2)
        return (
            sign
            * 2.0
            * math.sqrt((2 * n + 1) * (2 * j + 1))
            / (h * (n + j) * (n + j + 2) * ((n - j) ** 2 - 1))
        )
    if abs(n - j) == 1:
        return (
            math.pi * math.copysign(1.0, r - m) / (2.0 * h * math.sqrt((2 * n + 1) * (2 * j + 1)))
        )
    return 0.0


@dataclass(frozen=True)
class PetersHeMatrices:
    """The Peters-He apparent-mass and influence matrices of one truncation and skew angle."""

    highest_power: int
    skew_angle: float
    cos_states: list[tuple[int, int]]
    sin_states: list[tuple[int, int]]
    M_cos: np.ndarray
    M_sin: np.ndarray
    L_cos: np.ndarray
    L_sin: np.ndarray

    @property
    def n_states(self) -> int:
        return len(self.cos_states) + len(self.sin_states)


def peters_he_matrices(highest_power: int, skew_angle: float) -> PetersHeMatrices:
    """M and L of the Peters-He model (module docstring) for ``highest_power`` and chi (rad)."""
    if isinstance(highest_power, bool) or int(highest_power) != highest_power or highest_power < 1:
        raise ValueError(
            f"highest_power={highest_power!r} is invalid: valid range is an integer >= 1"
        )
    if not (math.isfinite(skew_angle) and 0.0 <= skew_angle < math.pi / 2):
        raise ValueError(
            f"skew_angle={skew_angle!r} is invalid: valid range is 0 <= chi < pi/2 (rad)"
        )
    x = math.tan(skew_angle / 2.0)
    cos_states, sin_states = states(highest_power, "cos"), states(highest_power, "sin")

    def influence(rows, cols, kind):
        out = np.zeros((len(rows), len(cols)))
        for a, (r, j) in enumerate(rows):
            for b, (m, n) in enumerate(cols):
                g = _gamma(r, j, m, n)
                if r == 0:
                    factor = x**m
                else:
                    parity = (-1) ** min(r, m)
                    sign = 1.0 if kind == "cos" else -1.0
                    factor = x ** abs(m - r) + sign * parity * x ** (m + r)
                out[a, b] = factor * g
        return out

    def mass(states_):
        return np.diag([2.0 / math.pi * h_factor(m, n) for m, n in states_])

    return PetersHeMatrices(
        highest_power,
        skew_angle,
        cos_states,
        sin_states,
        mass(cos_states),
        mass(sin_states),
        influence(cos_states, cos_states, "cos"),
        influence(sin_states, sin_states, "sin"),
    )


def mass_flow_matrices(
    matrices: PetersHeMatrices, advance_ratio: float, total_inflow: float, induced_inflow: float
) -> tuple[np.ndarray, np.ndarray]:
    """Diagonal V_c, V_s: V_T = sqrt(mu^2 + lambda_T^2) for the (0, 1) state, elsewhere
    V = [mu^2 + (lambda_T + lambda_m) lambda_T] / V_T (the paper, after Peters & He 1995:
    lambda_T the total inflow, lambda_m = C_T / (2 V_T) its thrust-induced part; in hover
    V_T = lambda and V = 2 lambda)."""
    v_t = math.hypot(advance_ratio, total_inflow)
    if v_t <= 0.0:
        raise ValueError("the mass-flow parameter V_T = sqrt(mu^2 + lambda_T^2) is zero")
    v = (advance_ratio**2 + (total_inflow + induced_inflow) * total_inflow) / v_t
    cos = np.array([v_t if s == (0, 1) else v for s in matrices.cos_states])
    sin = np.full(len(matrices.sin_states), v)
    return np.diag(cos), np.diag(sin)


@dataclass(frozen=True)
class InflowField:
    """The Peters-He inflow on a rotor's span quadrature: lambda at the blades' sections and
    the blades' pressure coefficients (the paper's equations), the one implementation.

    ``shapes_cos``, ``shapes_sin`` (S_c, P), (S_s, P): phi_n^m at the quadrature radii.
    """

    matrices: PetersHeMatrices
    weights: np.ndarray
    shapes_cos: np.ndarray
    shapes_sin: np.ndarray

    @classmethod
    def on(cls, matrices: PetersHeMatrices, radius, weights=None) -> InflowField:
        """The field at the radii (P,) with quadrature ``weights`` (needed for pressures)."""
        radius = np.atleast_1d(np.asarray(radius, dtype=float))
        return cls(
            matrices,
            np.zeros_like(radius) if weights is None else np.asarray(weights, dtype=float),
            np.array([shape_function(m, n, radius) for m, n in matrices.cos_states]),
            np.array([shape_function(m, n, radius) for m, n in matrices.sin_states]),
        )

    def at(self, states, psi) -> np.ndarray:
        """lambda(r, psi) at (..., Nb, P) from the states (..., S), cosine then sine, at the
        blade azimuths psi (..., Nb): induced inflow, positive down through the disk,
        sum_n^m phi_n^m(r) (alpha_n^m cos m psi + beta_n^m sin m psi)."""
        weighted = np.asarray(states)[..., :, None] * self._harmonics(psi)  # (..., S, Nb)
        return np.swapaxes(weighted, -1, -2) @ self._shapes

    def blade_pressures(self, lift, psi) -> tuple[np.ndarray, np.ndarray]:
        """Each blade's part of tau^c, tau^s, (..., Nb, S_c) and (..., Nb, S_s), from its
        circulatory lift ``lift`` (..., Nb, P), L / (rho Omega^2 R^3) at the quadrature points:
        ``tau_n^0c = (1/2pi) sum_i int L_i phi_n^0 dr``, ``tau_n^mc = (1/pi) sum_i int L_i
        phi_n^m cos(m psi_i) dr``, likewise sine (the sums over the blades are tau)."""
        integrals = np.asarray(lift) @ (self.weights * self._shapes).T  # (..., Nb, S)
        tau = self._scales * integrals * np.swapaxes(self._harmonics(psi), -1, -2)
        nc = len(self.matrices.cos_states)
        return tau[..., :nc], tau[..., nc:]

    def _harmonics(self, psi) -> np.ndarray:
        """cos(m psi) of the cosine states, then sin(m psi) of the sine ones, (..., S, Nb)."""
        angles = self._orders[:, None] * np.asarray(psi)[..., None, :]
        nc = len(self.matrices.cos_states)
        return np.concatenate([np.cos(angles[..., :nc, :]), np.sin(angles[..., nc:, :])], -2)

    @cached_property
    def _orders(self) -> np.ndarray:
        """Each state's harmonic m, (S,), cosine then sine."""
        m = self.matrices
        return np.array([float(h) for h, _ in (*m.cos_states, *m.sin_states)])

    @cached_property
    def _shapes(self) -> np.ndarray:
        """phi_n^m at the quadrature radii, (S, P), cosine then sine."""
        return np.concatenate([self.shapes_cos, self.shapes_sin])

    @cached_property
    def _scales(self) -> np.ndarray:
        """The pressures' factors, (S,): 1 / (2 pi) for m = 0, else 1 / pi."""
        return np.where(self._orders == 0.0, 1.0 / (2.0 * math.pi), 1.0 / math.pi)


def mass_flow(
    matrices: PetersHeMatrices,
    advance_ratio: float,
    thrust_coefficient: float,
    disk_inflow: float = 0.0,
) -> MassFlow:
    """The flow state of the wake at a thrust: momentum inflow, wake skew, V L^-1.

    ``matrices``: the truncation's matrices (any skew: they are rebuilt at the wake's skew
    angle when it differs). ``disk_inflow``: the free stream's component down through the disk
    (mu sin alpha_p, the disk tilted forward by the body pitch), 0 in hover. Solves lambda_m =
    C_T / (2 sqrt(mu^2 + lambda_T^2)), lambda_T = lambda_m + disk_inflow, by Newton's method;
    the wake skew angle is chi = atan(mu / lambda_T) (Peters & He 1995), which sets the
    influence matrices L.
    """
    mu = advance_ratio
    lam, total, skew = momentum_inflow(mu, thrust_coefficient, disk_inflow)
    if skew != matrices.skew_angle:
        matrices = peters_he_matrices(matrices.highest_power, skew)
    v_c, v_s = mass_flow_matrices(matrices, mu, total, lam)
    return MassFlow(
        lam,
        skew,
        np.diag(v_c),
        np.diag(v_s),
        v_c @ np.linalg.inv(matrices.L_cos),
        v_s @ np.linalg.inv(matrices.L_sin),
    )


def inflow_residual(
    matrices: PetersHeMatrices, states_dot, states, tau_c, tau_s, flow: MassFlow
) -> np.ndarray:
    """M s' + V L^-1 s - tau / 2 (Peters-He), cosine then sine rows.

    ``flow``: a :class:`MassFlow`, or one per trajectory of a batch stacked by
    :func:`stack_flows` (its matrices (..., S, S) broadcast against the states).
    """
    m = matrices
    nc = len(m.cos_states)
    a, b = states[..., :nc], states[..., nc:]
    ad, bd = states_dot[..., :nc], states_dot[..., nc:]
    rc = ad @ m.M_cos.T + (flow.damping_cos @ a[..., None])[..., 0] - tau_c / 2
    rs = bd @ m.M_sin.T + (flow.damping_sin @ b[..., None])[..., 0] - tau_s / 2
    return np.concatenate([rc, rs], axis=-1)


def apparent_mass(matrices: PetersHeMatrices) -> np.ndarray:
    """Block-diagonal apparent mass of the states (cosine, sine)."""
    m = matrices
    nc, ns = len(m.cos_states), len(m.sin_states)
    out = np.zeros((nc + ns, nc + ns))
    out[:nc, :nc], out[nc:, nc:] = m.M_cos, m.M_sin
    return out


def state_labels(highest_power: int) -> list[str]:
    """The mode label of each state of a truncation, in the states' order (cosine, then sine,
    each (m, n) m-major: :func:`states`): ``inflow collective`` for the uniform (0, 1) state,
    ``inflow longitudinal`` and ``inflow lateral`` for the (1, 2) cosine and sine states (the
    fore-aft and side-to-side gradients lambda_1c, lambda_1s), ``inflow cyclic2 cos`` ... for
    the higher harmonics, a number for the higher radial states (``inflow collective 2``)."""
    ordered = [(m, n, "cos") for m, n in states(highest_power, "cos")]
    ordered += [(m, n, "sin") for m, n in states(highest_power, "sin")]
    names = []
    for m, n, kind in ordered:
        if m == 0:
            base = "inflow collective"
        elif m == 1:
            base = "inflow longitudinal" if kind == "cos" else "inflow lateral"
        else:
            base = f"inflow cyclic{m} {kind}"
        radial = (n - m + 1) // 2  # 1 for the lowest radial state of the harmonic
        names.append(base if radial == 1 else f"{base} {radial}")
    return names


@register
class PetersHeInflow(InflowModel):
    """The Peters-He finite-state wake, truncated at the parameter ``inflow_power``.

    ``inflow_power`` 1 gives the paper's 3 states (module docstring: Peters & He 1995).

    Parameters
    ----------
    params : RotorBodyParameters
        The configuration (``inflow_power``, ``advance_ratio``).
    radius : ndarray, (P,)
        The quadrature points' distances from the shaft, per R.
    weights : ndarray, (P,)
        Their quadrature weights.

    Examples
    --------
    The apparent mass is diagonal, Peters-He's K_n^m = (2 / pi) H_n^m whatever the skew: 2/pi
    for the collective state (m, n) = (0, 1), 4/(3 pi) for the two (1, 2) states:

    >>> import numpy as np
    >>> from rotorbody.aero.inflow.peters_he import PetersHeInflow
    >>> from rotorbody.model.params import RotorBodyParameters
    >>> model = PetersHeInflow(RotorBodyParameters(), np.linspace(0.2, 1.0, 5), np.full(5, 0.2))
    >>> np.allclose(np.diag(model.apparent_mass()), [2 / np.pi, 4 / (3 * np.pi), 4 / (3 * np.pi)])
    True
    """

    name = "peters-he"

    def __init__(
        self, params: RotorBodyParameters, radius: np.ndarray, weights: np.ndarray
    ) -> None:
        super().__init__(params, radius, weights)
        self.matrices = peters_he_matrices(params.inflow_power, 0.0)
        self.field = InflowField.on(self.matrices, self.radius, self.weights)

    @property
    def n_states(self) -> int:
        return self.matrices.n_states

    @property
    def n_cos(self) -> int:
        return len(self.matrices.cos_states)

    def state_labels(self) -> list[str]:
        return state_labels(self.matrices.highest_power)

    def at(self, states, psi, uniform_inflow, radius=None) -> np.ndarray:
        field = self.field if radius is None else InflowField.on(self.matrices, radius)
        return field.at(states, psi)

    def pressures(self, lift, psi) -> tuple[np.ndarray, np.ndarray]:
        return self.field.blade_pressures(lift, psi)

    def mass_flow(self, thrust_coefficient: float, disk_inflow: float = 0.0) -> MassFlow:
        return mass_flow(self.matrices, self.advance_ratio, thrust_coefficient, disk_inflow)

    def residual(self, states_dot, states, tau_c, tau_s, flow: MassFlow) -> np.ndarray:
        return inflow_residual(self.matrices, states_dot, states, tau_c, tau_s, flow)

    def apparent_mass(self) -> np.ndarray:
        return apparent_mass(self.matrices)
