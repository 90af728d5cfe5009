"""Symbolic derivation of the rotor-body equations (the paper's DEHIM-2 step, in SymPy).

The Lagrangian is split into four kinds of component that add up:

``blade``
    One blade (any registered :class:`~rotorbody.model.blades.base.BladeModel`) on the pitching and
    rolling fuselage: its kinetic energy with the hub motion, root springs and dampers.
    Coordinates: the blade's own and the body's (alpha_p, alpha_r).
``element``
    The interblade element between a blade (azimuth psi) and the next (psi + alpha_N): an axial
    spring ``V = K_IB (L - L0)^2 / 2`` and damper ``D = C_IB L'^2 / 2`` on the exact distance L
    between the attachment points (the paper's ``|r_hi,i+1|``). L depends only on the two
    blades' coordinates (a rigid rotation keeps lengths), so this component has no azimuth or
    body coordinates and exerts no net moment on the body.
``element_mass``
    The element's mass M_IB as a uniform rod between the moving pins,
    ``T = M_IB (v_i^2 + v_i.v_j + v_j^2) / 6``. Coordinates: both blades' and the body's.
``fuselage``
    The fuselage pitching and rolling about its c.g.: ``T = w.J w / 2``, ground springs and
    dampers (docs/conventions.md, Fuselage).
``blade_hub``, ``element_mass_hub``, ``hub``
    The same blade and element mass on the classic ground-resonance body instead: a hub
    translating in its plane (x_h, y_h) on springs and dampers (Coleman & Feingold, NACA
    Report 1351), ``T = (M_x x_h'^2 + M_y y_h'^2) / 2``; the hub masses exclude the blades,
    whose mass enters through their own kinetic energy.

Lagrange's equations ``d/dt dT/dq' - dT/dq + dV/dq + dD/dq' = 0`` are taken over each
component's coordinates. Only one blade and one element are derived, with the neighbour's
coordinates and the spacing alpha_N as symbols; the Nb-bladed system is assembled numerically
(:mod:`rotorbody.model.system`), so derivation time does not grow with Nb.

Two routes give the same equations:

* :func:`equations_of_motion` (used): kinetic energies come as ``T = sum m_ab r_a'.r_b' / 2``
  over inertial vectors r_a, for which Lagrange's operator is ``sum_ab m_ab r_b''.dr_a/dq``
  (since ``d r_a'/dq' = d r_a/dq`` and ``d/dt d r_a/dq = d r_a'/dq``); an axial element with
  length L contributes ``K (L - L0) dL/dq + C L' dL/dq``. Nothing is squared and T is never
  differentiated twice, which keeps the expressions small.
* :func:`lagrange_reference`: the textbook operator applied to the assembled T, V and D.
  ``tests/test_derive.py`` checks the two agree.

Ordering (the paper's): every coordinate and its time derivatives are O(eps) and the equations
keep terms up to and including eps^2 (``ordering="eps2"``). The inertial vectors and element
lengths are first truncated at degree 3 in the coordinates (their derivatives are then exact to
the degree needed) and every product is truncated at degree 2. ``ordering="exact"`` keeps
everything.

Normalisation: energies per I_b Omega^2, time tau = Omega t (nominal Omega), lengths per R.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import sympy as sp

from rotorbody.model.axial_element import RATE, STRETCH, AxialElement, axial_terms
from rotorbody.model.blades.base import BladeModel
from rotorbody.model.elements.base import ElementModel, get_element_model
from rotorbody.model.kinematics import (
    Clock,
    Coordinate,
    blade_root_frame,
    body_angular_velocity,
    rot_z,
    time_derivative,
    total_derivative,
    translating_hub_frame,
)

Ordering = Literal["eps2", "exact"]
ORDERINGS: tuple[str, ...] = ("eps2", "exact")

BODY_NAMES = ("alpha_p", "alpha_r")
HUB_NAMES = ("x_h", "y_h")
HUB_PARAMETERS = ("M_hx", "M_hy", "K_hx", "K_hy", "C_hx", "C_hy")  # not C_x: the lag damper
ROTOR_SPEED = "Omega_R"
BODY_GEOMETRY = ("h_f", "X_cg")
FUSELAGE_PARAMETERS = ("I_xx", "I_yy", "I_zz", "I_xz", "K_p", "K_r", "C_p", "C_r")


@dataclass(frozen=True)
class Component:
    """A piece of the Lagrangian with its coordinates, inputs and parameters.

    Kinetic energy ``T = sum m_ab r_a'.r_b' / 2 + kinetic_extra``; potential ``potential`` plus
    the axial elements'; dissipation ``dissipation`` plus the axial elements'.
    """

    name: str
    coords: tuple[Coordinate, ...]
    inputs: tuple[sp.Symbol, ...]  # non-coordinate arguments (azimuth, blade spacing)
    params: tuple[sp.Symbol, ...]
    clock: Clock
    vectors: tuple[sp.Matrix, ...] = ()
    inertia_matrix: sp.Matrix = field(default_factory=lambda: sp.zeros(0, 0))
    kinetic_extra: sp.Expr = sp.Integer(0)
    potential: sp.Expr = sp.Integer(0)
    dissipation: sp.Expr = sp.Integer(0)
    axial: tuple[AxialElement, ...] = ()


@dataclass(frozen=True)
class ComponentEquations:
    """Lagrange's equations of a component: the residual F(q, q', q''), one row per coordinate.

    The mass, damping and stiffness matrices dF/dq'', dF/dq', dF/dq about a general state
    are taken from the generated residual by complex-step differentiation (exact to round-off,
    see :mod:`rotorbody.model.system`), so the derivation never differentiates the full residual.
    About the zero state, the stability analyses' usual point, the eps^2 derivation also keeps
    them symbolically (``zero_state_jacobian``, from the degree-1 truncation, which is small):
    the generated code then evaluates them in a fraction of the complex step's time.
    """

    component: Component
    ordering: str
    residual: sp.Matrix
    zero_state_jacobian: tuple[sp.Matrix, ...] | None = None  # (dF/dq, dF/dq', dF/dq'') at 0

    @property
    def arguments(self) -> tuple[sp.Symbol, ...]:
        """Inputs of the generated functions, in order: q, q', q'', then the extra inputs."""
        c = self.component.coords
        return (
            *(x.q for x in c),
            *(x.qd for x in c),
            *(x.qdd for x in c),
            *self.component.inputs,
        )


# --------------------------------------------------------------------------- components
def _symbols(names: Sequence[str], **assumptions) -> dict[str, sp.Symbol]:
    return {n: sp.Symbol(n, real=True, **assumptions) for n in names}


def _body_coordinates(hub: bool = False) -> tuple[Coordinate, ...]:
    return tuple(Coordinate.make(n) for n in (HUB_NAMES if hub else BODY_NAMES))


def _root_frame(body, clock, p, hub: bool):
    if hub:
        return translating_hub_frame(body, clock)
    return blade_root_frame(body, clock, p["h_f"], p["X_cg"])


def blade_component(model: BladeModel, hub: bool = False) -> Component:
    """One blade of ``model`` on the moving fuselage (or, ``hub=True``, the translating hub)."""
    geometry = () if hub else BODY_GEOMETRY
    p = _symbols((*model.parameter_names, *geometry, ROTOR_SPEED))
    clock = Clock(sp.Symbol("psi", real=True), p[ROTOR_SPEED])
    body = _body_coordinates(hub)
    q = tuple(Coordinate.make(n) for n in model.dof_names)
    frame = _root_frame(body, clock, p, hub)
    vectors, matrix = model.inertia(frame, q, p)
    return Component(
        name="blade_hub" if hub else "blade",
        coords=(*q, *body),
        inputs=(clock.psi,),
        params=tuple(p.values()),
        clock=clock,
        vectors=tuple(vectors),
        inertia_matrix=matrix,
        potential=model.potential_energy(q, p),
        dissipation=model.dissipation(q, p),
    )


def _element_parts(model: BladeModel, hub: bool = False, law: ElementModel | None = None):
    p = _symbols((*model.parameter_names, *(() if hub else BODY_GEOMETRY), ROTOR_SPEED))
    p.update(_symbols(("h", "L0"), positive=True))
    p.update(_symbols(("m_IB", *(law.parameter_names if law is not None else ()))))
    clock = Clock(sp.Symbol("psi", real=True), p[ROTOR_SPEED])
    here = tuple(Coordinate.make(n) for n in model.dof_names)
    there = tuple(Coordinate.make(n + "_n") for n in model.dof_names)
    # Root-frame positions of the pins; blade j's root frame is blade i's turned by alpha_N.
    spacing = sp.Symbol("alpha_N", real=True)
    pin_i = model.attachment_point(here, p, p["h"])
    pin_j = rot_z(spacing) * model.attachment_point(there, p, p["h"])
    return p, clock, spacing, here, there, pin_i, pin_j


def element_component(model: BladeModel, law: ElementModel | None = None) -> Component:
    """The interblade element joining a blade and the next (psi + alpha_N), with the axial
    force of its law (:mod:`rotorbody.model.elements`; default the paper's linear one).

    Its length is the same in every frame, so the component has only the two blades'
    coordinates and the spacing alpha_N as arguments: no azimuth, no body.
    """
    law = get_element_model("linear") if law is None else law
    p, clock, spacing, here, there, pin_i, pin_j = _element_parts(model, law=law)
    d = pin_i - pin_j
    squared = d.dot(d)
    excess = squared - squared.xreplace({c.q: 0 for c in (*here, *there)})
    force = law.force(STRETCH, RATE, p, p["h"], sp)
    names = (*model.parameter_names, "h", "L0", *law.parameter_names, ROTOR_SPEED)
    return Component(
        name="element",
        coords=(*here, *there),
        inputs=(spacing,),
        params=tuple(p[n] for n in names),
        clock=clock,
        axial=(AxialElement(excess, p["L0"], force),),
    )


def element_mass_component(model: BladeModel, hub: bool = False) -> Component:
    """The interblade element's mass: a uniform rod between the pins on the moving fuselage
    (or, ``hub=True``, the translating hub)."""
    p, clock, spacing, here, there, pin_i, pin_j = _element_parts(model, hub)
    body = _body_coordinates(hub)
    frame = _root_frame(body, clock, p, hub)
    rod = p["m_IB"] / p["h"] ** 2 / 6  # T = M (v_i^2 + v_i.v_j + v_j^2) / 6
    names = (*model.parameter_names, *(() if hub else BODY_GEOMETRY), ROTOR_SPEED, "h", "m_IB")
    return Component(
        name="element_mass_hub" if hub else "element_mass",
        coords=(*here, *there, *body),
        inputs=(clock.psi, spacing),
        params=tuple(p[n] for n in names),
        clock=clock,
        vectors=(frame.position(pin_i), frame.position(pin_j)),
        inertia_matrix=sp.Matrix([[2 * rod, rod], [rod, 2 * rod]]),
    )


def fuselage_component() -> Component:
    """The fuselage: rotation about its c.g., ground springs and dampers (per I_b)."""
    p = _symbols(FUSELAGE_PARAMETERS)
    clock = Clock(sp.Symbol("psi", real=True), sp.Integer(1))
    body = _body_coordinates()
    w = body_angular_velocity(body, clock)
    inertia = sp.Matrix([[p["I_xx"], 0, -p["I_xz"]], [0, p["I_yy"], 0], [-p["I_xz"], 0, p["I_zz"]]])
    a_p, a_r = body
    return Component(
        name="fuselage",
        coords=body,
        inputs=(),
        params=tuple(p.values()),
        clock=clock,
        kinetic_extra=(w.T * inertia * w)[0, 0] / 2,
        potential=(p["K_p"] * a_p.q**2 + p["K_r"] * a_r.q**2) / 2,
        dissipation=(p["C_p"] * a_p.qd**2 + p["C_r"] * a_r.qd**2) / 2,
    )


def hub_component() -> Component:
    """The translating hub: masses, springs and dampers along x and y (per I_b, R, Omega)."""
    p = _symbols(HUB_PARAMETERS)
    clock = Clock(sp.Symbol("psi", real=True), sp.Integer(1))
    x, y = _body_coordinates(hub=True)
    return Component(
        name="hub",
        coords=(x, y),
        inputs=(),
        params=tuple(p.values()),
        clock=clock,
        kinetic_extra=(p["M_hx"] * x.qd**2 + p["M_hy"] * y.qd**2) / 2,
        potential=(p["K_hx"] * x.q**2 + p["K_hy"] * y.q**2) / 2,
        dissipation=(p["C_hx"] * x.qd**2 + p["C_hy"] * y.qd**2) / 2,
    )


@dataclass(frozen=True)
class SectionKinematics:
    """Exact kinematics of the blade section at distance x from the hinge, for the aerodynamics.

    ``outputs`` (all inertial components, lengths per R, velocities per Omega R): the section
    axes before pitch (span, lead, normal: 9 entries, column-major), the section's velocity
    (3), its partial velocities d v / d q'_k for each coordinate (3 per coordinate, in the
    order of ``coords``), so that a sectional force F does the virtual work
    ``sum_k (F . dv/dq'_k) dq_k``, and its position (3).
    """

    name: str
    coords: tuple[Coordinate, ...]
    inputs: tuple[sp.Symbol, ...]
    params: tuple[sp.Symbol, ...]
    outputs: tuple[sp.Expr, ...]

    @property
    def arguments(self) -> tuple[sp.Symbol, ...]:
        c = self.coords
        return (*(x.q for x in c), *(x.qd for x in c), *self.inputs)


def section_kinematics(model: BladeModel, hub: bool = False) -> SectionKinematics:
    """The section kinematics of ``model`` on the fuselage (or the translating hub)."""
    geometry = () if hub else BODY_GEOMETRY
    p = _symbols((*model.parameter_names, *geometry, ROTOR_SPEED))
    clock = Clock(sp.Symbol("psi", real=True), p[ROTOR_SPEED])
    station = sp.Symbol("x", real=True)
    body = _body_coordinates(hub)
    q = tuple(Coordinate.make(n) for n in model.dof_names)
    frame = _root_frame(body, clock, p, hub)
    coords = (*q, *body)
    position = frame.position(model.attachment_point(q, p, station))
    velocity = position.applyfunc(lambda e: time_derivative(e, coords, clock))
    axes = frame.rotation * model.section_axes(q, p, station)
    partial = [velocity.diff(c.qd) for c in coords]
    outputs = [*axes.T, *velocity, *(e for column in partial for e in column), *position]
    return SectionKinematics(
        "section_hub" if hub else "section",
        coords,
        (clock.psi, station),
        tuple(p.values()),
        tuple(outputs),
    )


# ---------------------------------------------------------------------------- ordering
def _state_symbols(coords: Sequence[Coordinate]) -> frozenset[sp.Symbol]:
    return frozenset(s for c in coords for s in (c.q, c.qd, c.qdd))


def _term_degree(term: sp.Expr, states: frozenset[sp.Symbol]) -> int:
    degree = 0
    for base, power in term.as_powers_dict().items():
        if base in states:
            degree += int(power)
    return degree


def taylor(expr: sp.Expr, coords: Sequence[Coordinate], degree: int) -> sp.Expr:
    """Taylor polynomial of ``expr`` to total degree ``degree`` in the states.

    Every state is scaled by eps and the eps^0..eps^degree coefficients are summed:
    ``sum_k (1/k!) d^k/d eps^k expr(eps x) at eps = 0``.
    """
    eps = sp.Symbol("_eps")
    f = expr.xreplace({s: eps * s for s in _state_symbols(coords)})
    result = sp.Integer(0)
    for k in range(degree + 1):
        result += f.xreplace({eps: 0}) / math.factorial(k)
        if k < degree:
            f = sp.diff(f, eps)
    return sp.expand(result)


# --------------------------------------------------------------------------- algebras
class _ExactAlgebra:
    """Plain SymPy arithmetic: the exact equations."""

    exact = True

    def __init__(self, component: Component) -> None:
        self.coords, self.clock = component.coords, component.clock
        self._memo: dict = {}  # the derivatives of subexpressions, shared by every dt

    def lift(self, expr: sp.Expr, degree: int = 3) -> sp.Expr:
        return expr

    def product(self, a: sp.Expr, b: sp.Expr, degree: int | None = None) -> sp.Expr:
        return a * b

    def diff(self, a: sp.Expr, symbol: sp.Symbol) -> sp.Expr:
        return sp.diff(a, symbol)

    def dt(self, a: sp.Expr) -> sp.Expr:
        return total_derivative(a, self.coords, self.clock, self._memo)

    def to_expr(self, a: sp.Expr, degree: int | None = None) -> sp.Expr:
        return a


class _OrderedAlgebra:
    """Truncated polynomial arithmetic in a sparse ring: the eps^2 equations.

    Elements are polynomials over QQ in the states, the parameters, the cosines and sines of
    the azimuth-like inputs (psi, alpha_N) and the inverses of positive parameters. Products
    drop every monomial of total state degree above ``degree`` (2: the equations' order).
    """

    exact = False

    def __init__(self, component: Component, degree: int = 2) -> None:
        from sympy.polys.rings import ring

        self.component, self.degree = component, degree
        self._parts: dict[int, tuple] = {}
        self.coords, self.clock = component.coords, component.clock
        self.angles = {}
        for angle in component.inputs:
            self.angles[angle] = (sp.Symbol("cos_" + angle.name), sp.Symbol("sin_" + angle.name))
        self.inverses = {p: sp.Symbol("inv_" + p.name) for p in component.params if p.is_positive}
        states = [s for c in self.coords for s in (c.q, c.qd, c.qdd)]
        trig = [t for pair in self.angles.values() for t in pair]
        generators = [*states, *trig, *component.params, *self.inverses.values()]
        self.ring, *gens = ring(generators, sp.QQ)
        self.gen = dict(zip(generators, gens, strict=True))
        self.state_index = [generators.index(x) for x in states]
        back = {c: sp.cos(a) for a, (c, _) in self.angles.items()}
        back.update({sn: sp.sin(a) for a, (_, sn) in self.angles.items()})
        back.update({inv: 1 / p for p, inv in self.inverses.items()})
        self.back = back

    def lift(self, expr: sp.Expr, degree: int = 3) -> object:
        poly = taylor(expr, self.coords, degree)
        forward = {sp.cos(a): c for a, (c, _) in self.angles.items()}
        forward.update({sp.sin(a): sn for a, (_, sn) in self.angles.items()})
        poly = poly.xreplace(forward)
        poly = poly.replace(
            lambda e: e.is_Pow and e.base in self.inverses and e.exp.is_negative,
            lambda e: self.inverses[e.base] ** (-e.exp),
        )
        return self.ring.from_expr(poly)

    def _degree(self, monomial) -> int:
        return sum(monomial[i] for i in self.state_index)

    def truncate(self, a, degree: int | None = None):
        top = self.degree if degree is None else degree
        return self.ring.from_dict({m: c for m, c in a.items() if self._degree(m) <= top})

    def _graded(self, a) -> dict[int, sp.Expr]:
        key = id(a)
        if key in self._parts:  # the same lifted vectors recur in every row and ordering
            return self._parts[key][1]
        parts: dict[int, dict] = {}
        for m, c in a.items():
            k = self._degree(m)
            if k <= self.degree:
                parts.setdefault(k, {})[m] = c
        graded = {k: self.to_expr(self.ring.from_dict(v)) for k, v in parts.items()}
        self._parts[key] = (a, graded)  # keep a alive: its id stays unique
        return graded

    def product(self, a, b, degree: int | None = None) -> sp.Expr:
        """The product truncated at ``degree`` (default the algebra's), as an unexpanded sum
        of products of homogeneous parts, sum_{i + j <= degree} a_i b_j: the parts recur
        across rows and common-subexpression elimination computes each once."""
        top = self.degree if degree is None else degree
        ga, gb = self._graded(a), self._graded(b)
        return sp.Add(*(x * y for i, x in ga.items() for j, y in gb.items() if i + j <= top))

    def diff(self, a, symbol: sp.Symbol):
        return a.diff(self.gen[symbol])

    def dt(self, a):
        g = self.gen
        result = self.ring.zero
        for c in self.coords:
            result += a.diff(g[c.q]) * g[c.qd] + a.diff(g[c.qd]) * g[c.qdd]
        rate = self.lift(self.clock.rate)
        for angle, (cos_, sin_) in self.angles.items():
            if angle == self.clock.psi:
                result += rate * (a.diff(g[sin_]) * g[cos_] - a.diff(g[cos_]) * g[sin_])
        return result

    def to_expr(self, a, degree: int | None = None) -> sp.Expr:
        return self.truncate(a, degree).as_expr().xreplace(self.back)


# --------------------------------------------------------------------------- equations
def equations_of_motion(component: Component, ordering: Ordering = "eps2") -> ComponentEquations:
    """Lagrange's equations of one component (the fast route), ordered to eps^2 or exact."""
    if ordering not in ORDERINGS:
        raise ValueError(f"ordering={ordering!r} is unknown: valid are {', '.join(ORDERINGS)}")
    # the two algebras share an interface (lift, product, diff, dt, to_expr), not a type
    alg: Any = _OrderedAlgebra(component) if ordering == "eps2" else _ExactAlgebra(component)
    coords = component.coords
    states = _state_symbols(coords)

    def coefficient(expr: sp.Expr) -> sp.Expr:
        if expr.free_symbols & states:
            raise ValueError(f"component {component.name}: coefficient {expr} depends on states")
        return expr

    vectors = [[alg.lift(x) for x in v] for v in component.vectors]
    accelerations = [[alg.dt(alg.dt(x)) for x in v] for v in vectors]
    lengths = [alg.lift(sp.sqrt(e.rest_length**2 + e.squared_excess)) for e in component.axial]
    stretches = [
        length - alg.lift(e.rest_length) for length, e in zip(lengths, component.axial, strict=True)
    ]
    rates = [alg.dt(length) for length in lengths]
    laws = [
        axial_terms(alg, e, s, r) for e, s, r in zip(component.axial, stretches, rates, strict=True)
    ]
    t, v, d = (
        alg.lift(e) for e in (component.kinetic_extra, component.potential, component.dissipation)
    )
    m = component.inertia_matrix
    weights = {
        (a, b): coefficient(m[a, b]) for a in range(m.rows) for b in range(m.cols) if m[a, b] != 0
    }

    def rows(degree: int | None) -> list[sp.Expr]:
        out = []
        for c in coords:
            terms = []
            for (a, b), weight in weights.items():
                lever = [alg.diff(x, c.q) for x in vectors[a]]
                dot = [alg.product(accelerations[b][k], lever[k], degree) for k in range(3)]
                terms.append(weight * sp.Add(*dot))
            for law, length in zip(laws, lengths, strict=True):
                lever = alg.diff(length, c.q)  # the force acts along the element: -F dL/dq
                for weight, factor in law:
                    terms.append(coefficient(weight) * alg.product(factor, lever, degree))
            # d/dt dT/dq' - dT/dq + dV/dq + dD/dq' for the energies given as such
            rest = alg.dt(alg.diff(t, c.qd)) - alg.diff(t, c.q) + alg.diff(v, c.q)
            terms.append(alg.to_expr(rest + alg.diff(d, c.qd), degree))
            out.append(sp.Add(*terms))
        return out

    if ordering == "eps2":
        # The degree-1 truncation is the linearisation about the zero state; its coefficients
        # are the zero-state mass, damping and stiffness matrices (cheap to print and to run).
        linear = rows(1)
        jacobian = tuple(
            sp.Matrix([[sp.diff(row, getattr(x, kind)) for x in coords] for row in linear])
            for kind in ("q", "qd", "qdd")
        )
        return ComponentEquations(component, ordering, sp.Matrix(rows(None)), jacobian)
    return ComponentEquations(component, ordering, sp.Matrix(rows(None)))


def _lagrange_operator(t, v, d, c: Coordinate, coords, clock) -> sp.Expr:
    """d/dt dT/dq' - dT/dq + dV/dq + dD/dq' for one coordinate."""
    return (
        time_derivative(sp.diff(t, c.qd), coords, clock)
        - sp.diff(t, c.q)
        + sp.diff(v, c.q)
        + sp.diff(d, c.qd)
    )


def lagrange_reference(component: Component) -> ComponentEquations:
    """Exact Lagrange's equations applied to the assembled T, V, D (the reference route)."""
    coords, clock = component.coords, component.clock
    rates = [v.applyfunc(lambda x: time_derivative(x, coords, clock)) for v in component.vectors]
    m = component.inertia_matrix
    t = component.kinetic_extra + sum(
        m[a, b] * rates[a].dot(rates[b]) / 2
        for a in range(len(rates))
        for b in range(len(rates))
        if m[a, b] != 0
    )
    v, d = component.potential, component.dissipation
    forces = []  # a nonlinear law's force and its distance: the row's F dL/dq
    for element in component.axial:
        length = sp.sqrt(element.rest_length**2 + element.squared_excess)
        stretch, rate = length - element.rest_length, time_derivative(length, coords, clock)
        linear = element.linear_coefficients()
        if linear is None:
            forces.append((element.force.xreplace({STRETCH: stretch, RATE: rate}), length))
            continue
        v += linear[0] * stretch**2 / 2
        d += linear[1] * rate**2 / 2
    rows = [
        _lagrange_operator(t, v, d, c, coords, clock)
        + sum((f * sp.diff(length, c.q) for f, length in forces), sp.Integer(0))
        for c in coords
    ]
    return ComponentEquations(component, "exact", sp.Matrix(rows))


def derive_all(
    model: BladeModel, ordering: Ordering = "eps2", law: ElementModel | None = None
) -> dict[str, ComponentEquations]:
    """The equations of every component kind for ``model`` (and the element law ``law``,
    default the linear one), keyed by component name."""
    return {
        c.name: equations_of_motion(c, ordering)
        for c in (
            blade_component(model),
            element_component(model, law),
            element_mass_component(model),
            fuselage_component(),
            blade_component(model, hub=True),
            element_mass_component(model, hub=True),
            hub_component(),
        )
    }
