"""The interblade element in the derivation: an element law's axial force along a distance.

An element joins two pins a distance L apart (L0 at the zero state). Its law
(:mod:`rotorbody.model.elements`) gives the axial force F of the stretch L - L0 and the rate
L', tension positive; its generalised force on a coordinate q is -F dL/dq (the virtual work of
F along the distance). A law linear in both, F = k (L - L0) + c L', is the paper's spring and
damper: the energy k (L - L0)^2 / 2 and the dissipation c L'^2 / 2, derived as they always
were. Any other law is applied to the ordering's degree: in the eps^2 equations its Taylor
polynomial to second order in (L - L0, L'), both O(eps); in the exact ones as it is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import sympy as sp

STRETCH = sp.Symbol("_stretch", real=True)  # L - L0 in an element law's force
RATE = sp.Symbol("_rate", real=True)  # L'


@dataclass(frozen=True)
class AxialElement:
    """A force along a distance: the axial ``force`` (tension > 0) of the stretch L - L0 and
    the rate L' (the symbols :data:`STRETCH` and :data:`RATE`), whose generalised force is
    -F dL/dq. A law linear in both, F = k (L - L0) + c L', is the energy ``V = k (L - L0)^2
    / 2`` and the dissipation ``D = c L'^2 / 2`` (:meth:`linear_coefficients`).

    ``squared_excess`` is ``L^2 - L0^2`` (zero at the zero state), so ``L = sqrt(L0^2 + it)``.
    """

    squared_excess: sp.Expr
    rest_length: sp.Expr
    force: sp.Expr

    def linear_coefficients(self) -> tuple[sp.Expr, sp.Expr] | None:
        """``(k, c)`` where the force is k (L - L0) + c L' with k, c free of both, else None
        (a nonlinear law)."""
        k, c = sp.diff(self.force, STRETCH), sp.diff(self.force, RATE)
        if (k.free_symbols | c.free_symbols) & {STRETCH, RATE}:
            return None
        if sp.expand(self.force - k * STRETCH - c * RATE) != 0:
            return None
        return k, c

    def taylor_coefficients(self, degree: int) -> dict[tuple[int, int], sp.Expr]:
        """The force's Taylor coefficients in (stretch, rate) about (0, 0) to total degree
        ``degree``: ``{(i, j): d^(i+j) F / d stretch^i d rate^j / (i! j!)}``, nonzero ones."""
        out = {}
        for i in range(degree + 1):
            for j in range(degree + 1 - i):
                d = sp.diff(self.force, STRETCH, i, RATE, j) if i + j else self.force
                value = sp.simplify(d.xreplace({STRETCH: 0, RATE: 0}))
                if value != 0:
                    out[(i, j)] = value / (math.factorial(i) * math.factorial(j))
        return out


def axial_terms(alg, element: AxialElement, stretch, rate) -> list[tuple[sp.Expr, object]]:
    """The axial force as a sum of (weight, factor) pairs, each factor an element of the
    derivation's algebra ``alg`` (exact, or the eps^2 one with ``degree``, ``lift`` and
    ``truncate``) that every row multiplies by its lever dL/dq: k stretch + c rate for a
    linear law (the energy and dissipation of the paper's element), else the force's Taylor
    polynomial to the ordering's degree (eps2: the stretch and the rate are O(eps)), or the
    exact force."""
    linear = element.linear_coefficients()
    if linear is not None:
        k, c = linear
        return [(k, stretch), (c, rate)]
    if alg.exact:
        return [(sp.Integer(1), element.force.xreplace({STRETCH: stretch, RATE: rate}))]
    out = []
    for (i, j), weight in element.taylor_coefficients(alg.degree).items():
        factor = alg.lift(sp.Integer(1))
        for _ in range(i):
            factor = alg.truncate(factor * stretch)
        for _ in range(j):
            factor = alg.truncate(factor * rate)
        out.append((weight, factor))
    return out
