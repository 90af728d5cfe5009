"""Symbolic kinematics of the rotor-body system (SymPy), per docs/conventions.md.

Frames
------
Inertial frame: origin at the fuselage c.g. (the pivot of pitch and roll), z up the shaft at
rest, x toward psi = 0 (aft), y to starboard. Body (hub) frame: rotated by
``R_body = Rx(alpha_r) Ry(-alpha_p)``, so alpha_p > 0 lifts the psi = 0 side and alpha_r > 0
the psi = 90 deg side (the signs of the paper's r_hi vector). The hub centre sits at
``(-X_cg, 0, h_f)`` in the body frame. Blade i's root frame is the hub frame turned by
``Rz(psi_i)``; a blade model places its material points in that frame.

Time is nondimensional, tau = Omega t with the nominal Omega, and psi_i = Omega_R tau + phi_i,
so d psi_i / d tau = Omega_R. Time derivatives are taken by the chain rule over a list of
coordinates (q, q', q'') and the explicit azimuth dependence.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import sympy as sp


def rot_x(angle: sp.Expr) -> sp.Matrix:
    """Rotation matrix about x by ``angle`` (right hand)."""
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(angle: sp.Expr) -> sp.Matrix:
    """Rotation matrix about y by ``angle`` (right hand)."""
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(angle: sp.Expr) -> sp.Matrix:
    """Rotation matrix about z by ``angle`` (right hand)."""
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


@dataclass(frozen=True)
class Coordinate:
    """A generalised coordinate with the symbols of its value, rate and acceleration."""

    name: str
    q: sp.Symbol
    qd: sp.Symbol
    qdd: sp.Symbol

    @classmethod
    def make(cls, name: str) -> Coordinate:
        return cls(name, sp.Symbol(name), sp.Symbol(name + "_d"), sp.Symbol(name + "_dd"))


@dataclass(frozen=True)
class Clock:
    """The explicit time dependence: azimuth symbol psi with d psi / d tau = rate."""

    psi: sp.Symbol
    rate: sp.Expr


def time_derivative(expr: sp.Expr, coords: Sequence[Coordinate], clock: Clock) -> sp.Expr:
    """d/dtau of ``expr`` by the chain rule over coordinates, rates and the azimuth."""
    result = sp.diff(expr, clock.psi) * clock.rate
    for c in coords:
        result += sp.diff(expr, c.q) * c.qd + sp.diff(expr, c.qd) * c.qdd
    return result


def total_derivative(
    expr: sp.Expr, coords: Sequence[Coordinate], clock: Clock, memo: dict | None = None
) -> sp.Expr:
    """d/dtau of ``expr`` in one pass over its tree: the same derivative as
    :func:`time_derivative`, by the chain rule at each node (sums, products, powers, sine and
    cosine; any other function by its partial derivatives), each distinct subexpression
    differentiated once (``memo``, which may be shared between calls on related
    expressions). :func:`time_derivative` differentiates the whole tree once per symbol and
    is the reference it is tested against (tests/test_kinematics.py)."""
    rates: dict[sp.Symbol, sp.Expr] = {clock.psi: clock.rate}
    for c in coords:
        rates[c.q], rates[c.qd] = c.qd, c.qdd
    memo = {} if memo is None else memo
    zero = sp.Integer(0)

    def d(e: sp.Expr) -> sp.Expr:
        known = memo.get(e)
        if known is not None:
            return known
        if e.is_Symbol:
            out = rates.get(e, zero)
        elif e.is_Number or not e.args:
            out = zero
        elif e.is_Add:
            out = sp.Add(*[d(a) for a in e.args])
        elif e.is_Mul:
            args = e.args
            terms = []
            for i, a in enumerate(args):
                da = d(a)
                if da != 0:
                    terms.append(sp.Mul(*args[:i], da, *args[i + 1 :]))
            out = sp.Add(*terms)
        elif e.is_Pow:
            base, exponent = e.args
            db, de = d(base), d(exponent)
            out = exponent * base ** (exponent - 1) * db if db != 0 else zero
            if de != 0:
                out += e * sp.log(base) * de
        elif isinstance(e, sp.sin):
            out = sp.cos(e.args[0]) * d(e.args[0])
        elif isinstance(e, sp.cos):
            out = -sp.sin(e.args[0]) * d(e.args[0])
        else:
            out = time_derivative(e, coords, clock)
        memo[e] = out
        return out

    return d(expr)


def matrix_time_derivative(m: sp.Matrix, coords: Sequence[Coordinate], clock: Clock) -> sp.Matrix:
    """Element-wise ``time_derivative`` of a matrix."""
    return m.applyfunc(lambda e: time_derivative(e, coords, clock))


@dataclass(frozen=True)
class Frame:
    """A moving frame: inertial origin and rotation, with the coordinates they depend on.

    A point with frame components ``p`` (which may depend on further coordinates, e.g. the
    blade's) is at ``origin + rotation * p`` in the inertial frame.
    """

    origin: sp.Matrix
    rotation: sp.Matrix
    coords: tuple[Coordinate, ...]
    clock: Clock

    def position(self, local: sp.Matrix) -> sp.Matrix:
        """Inertial position of a point with frame components ``local``."""
        return self.origin + self.rotation * local

    def direction(self, local: sp.Matrix) -> sp.Matrix:
        """Inertial components of a frame vector (no origin)."""
        return self.rotation * local

    def velocity(self, inertial: sp.Matrix, extra: Sequence[Coordinate] = ()) -> sp.Matrix:
        """Inertial time derivative of an inertial vector built on this frame.

        ``extra`` are the coordinates of the point in the frame (e.g. the blade's own).
        """
        return matrix_time_derivative(inertial, (*self.coords, *extra), self.clock)


def blade_root_frame(
    body: Sequence[Coordinate], clock: Clock, hub_height: sp.Expr, cg_offset: sp.Expr
) -> Frame:
    """Root frame of a blade at azimuth ``clock.psi`` on the pitching and rolling fuselage.

    ``body`` is (alpha_p, alpha_r); the frame origin is the hub centre.
    """
    alpha_p, alpha_r = body
    r_body = rot_x(alpha_r.q) * rot_y(-alpha_p.q)
    hub = r_body * sp.Matrix([-cg_offset, 0, hub_height])
    return Frame(hub, r_body * rot_z(clock.psi), tuple(body), clock)


def translating_hub_frame(hub: Sequence[Coordinate], clock: Clock) -> Frame:
    """Root frame of a blade at azimuth ``clock.psi`` on a hub translating in its plane.

    ``hub`` is (x_h, y_h), the in-plane hub displacements in the nonrotating hub frame
    (Coleman & Feingold, NACA Report 1351); no rotation of the shaft.
    """
    x_h, y_h = hub
    return Frame(sp.Matrix([x_h.q, y_h.q, 0]), rot_z(clock.psi), tuple(hub), clock)


def body_rotation(body: Sequence[Coordinate]) -> sp.Matrix:
    """Fuselage rotation R_body = Rx(alpha_r) Ry(-alpha_p) (docs/conventions.md)."""
    alpha_p, alpha_r = body
    return rot_x(alpha_r.q) * rot_y(-alpha_p.q)


def body_angular_velocity(body: Sequence[Coordinate], clock: Clock) -> sp.Matrix:
    """Fuselage angular velocity in body axes, from skew(R^T R')."""
    r = body_rotation(body)
    w = r.T * matrix_time_derivative(r, body, clock)
    return sp.Matrix([w[2, 1], w[0, 2], w[1, 0]]).applyfunc(sp.simplify)
