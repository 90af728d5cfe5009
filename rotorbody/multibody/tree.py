"""The rotor-body system as an Exudyn kinematic tree (minimal coordinates): the linearisable model.

No reduced-order equation enters: Exudyn assembles the equations of motion of the linked rigid
bodies itself (Featherstone's recursive algorithms) and linearises them numerically about the
steady rotating state (``MainSystem.ComputeLinearizedSystem``). Only the parameter set is
shared with the analytic model (docs/conventions.md fixes every definition used here).

Links, parent first (Exudyn's ``ObjectKinematicTree``, with the blade hinge sequence of
docs/conventions.md, Geometry and kinematics):

* ground contact / flight: a massless roll link (RevoluteX, coordinate alpha_r) carrying the
  fuselage link (RevoluteY about the rolled y axis, coordinate -alpha_p, so that the body
  rotation is Rx(alpha_r) Ry(-alpha_p)); the fuselage inertia (I_xx, I_yy, I_zz, I_xz) about
  its c.g., the joints at the c.g.; ground springs and dampers on both joints (absent in
  flight); clamped: no body links;
* the hub (RevoluteZ, coordinate psi) at (-X_cg, 0, h_f) from the c.g., driven at
  Omega_R Omega by a velocity-level coordinate constraint to ground (exact: no governor);
* per blade k a massless lag link (RevoluteZ, coordinate xi_k, positive lead) at
  Rz(psi_k) (e, 0, 0) in the hub frame, turned by Rz(psi_k), psi_k = 2 pi (k - 1) / Nb; then
  the blade (RevoluteY, coordinate -beta_k, flap up positive): a line of mass along its x axis,
  mass M_b, first moment S about the hinge, flap and lag inertia I_b about the hinge (no
  chordwise extent, as the analytic blade); root springs and dampers on both joints;
* interblade elements: ``ObjectConnectorSpringDamper`` between points at distance h from the
  hinges on adjacent blades, undeformed length L0 = 2 (e + h) sin(pi / Nb), the exact
  (geometrically nonlinear) distance law; with ``interblade_mass`` > 0 each element is also a
  uniform rod between its pins (:mod:`rotorbody.multibody.element_mass`).

Units: SI at :class:`~rotorbody.multibody.scales.Scales`; :func:`linearize` returns the paper's
normalisation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from exudyn.itemInterface import (
    CoordinateConstraint,
    MarkerKinematicTreeRigid,
    MarkerNodeCoordinate,
    NodeGenericODE2,
    NodePointGround,
    ObjectConnectorSpringDamper,
    ObjectGenericODE2,
    ObjectKinematicTree,
)

from rotorbody.model.elements import get_element_model
from rotorbody.model.params import RotorBodyParameters
from rotorbody.multibody.element_mass import ElementMass
from rotorbody.multibody.exudyn_api import exu
from rotorbody.multibody.scales import DEFAULT_SCALES, Scales
from rotorbody.multibody.segmented_blade import add_chain

__all__ = ["TreeModel", "build_tree"]

CONDITIONS = ("clamped", "ground", "air", "hub")

# Forward-difference step of Exudyn's numerical Jacobians, relative. The rotating state's
# centrifugal and gyroscopic forces are large against the perturbation forces, so rounding
# limits small steps and truncation large ones; 1e-5 gives damping and stiffness matrices
# within 4e-8 and 2e-8 (per I_b Omega, I_b Omega^2) of exact ones (measured against the
# exact-ordering analytic matrices; 1e-7, the default: 2e-6).
DIFFERENTIATION_STEP = 1e-5


def quiet_settings() -> exu.SimulationSettings:
    """Exudyn simulation settings that write no files (Exudyn's default writes
    ``solution/coordinatesSolution.txt`` into the working directory on every solver start)."""
    settings = exu.SimulationSettings()
    settings.solution.file.write = False
    settings.timeIntegration.verboseMode = 0
    return settings


@dataclass(frozen=True)
class LinearizedModel:
    """M q'' + D q' + K q = 0 about the steady rotating state, the paper's normalisation.

    Coordinates ``names``: beta_1, xi_1, ..., beta_Nb, xi_Nb, then (ground contact or flight)
    alpha_p, alpha_r, with the signs of docs/conventions.md; time per 1/Omega, so the eigenvalues
    are per rev.
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    names: tuple[str, ...]
    azimuth: float


@dataclass
class TreeModel:
    """An assembled Exudyn system and where each coordinate sits in its tree.

    Made by :func:`build_tree`.

    Parameters
    ----------
    system_container, mbs : exudyn.SystemContainer, exudyn.MainSystem
        The Exudyn system, assembled.
    params : RotorBodyParameters
        The configuration.
    condition : str
        The body's condition.
    scales : Scales
        The dimensional realisation (:mod:`rotorbody.multibody.scales`).
    tree, node, hub : int
        The kinematic tree's object and node, and the hub's coordinate in it.
    flap, lag : tuple of int
        Each blade's flap and lag coordinate in the tree.
    body : tuple of (int, str, float)
        Per body coordinate its tree index, shared name and the factor f with q_tree = f q_shared
        (-1 for the pitch, whose joint turns about +y; R for the hub's translations, shared per
        R).
    user_functions : tuple
        The user functions (the interblade elements' forces), kept alive while Exudyn holds
        them.
    hinge_pitch : tuple of float
        Per blade, the angle its hinges turn about the span.
    chain_flaps : tuple of int
        Every flap link of segmented (elastic) blades.
    chains : tuple of tuple of int
        Per segmented blade its coordinates, root out.
    n_coordinates : int
        The tree's coordinates, if more than the rigid blades' (chains).

    Examples
    --------
    >>> from rotorbody import RotorBodyParameters
    >>> from rotorbody.multibody.tree import build_tree
    >>> model = build_tree(RotorBodyParameters(lock_number=0.0), "ground")
    >>> model.shared_names()[:3], model.to_shared().shape
    (('beta_1', 'xi_1', 'beta_2'), (9, 8))
    """

    system_container: exu.SystemContainer
    mbs: exu.MainSystem
    params: RotorBodyParameters
    condition: str
    scales: Scales
    tree: int
    node: int
    hub: int
    flap: tuple[int, ...]
    lag: tuple[int, ...]
    body: tuple[tuple[int, str, float], ...]
    user_functions: tuple = ()  # kept alive while Exudyn holds them
    hinge_pitch: tuple[float, ...] = ()  # per blade, the angle its hinges turn about the span
    chain_flaps: tuple[int, ...] = ()  # every flap link of segmented (elastic) blades
    chains: tuple[tuple[int, ...], ...] = ()  # per segmented blade its coordinates, root out
    n_coordinates: int = 0  # the tree's coordinates, if more than the rigid blades' (chains)

    def to_shared(self) -> np.ndarray:
        """The map S with q_tree = S q_shared: the tree's coordinates from the shared ones.

        Returns
        -------
        ndarray, (n_tree, n_shared)
            The shared coordinates are each blade's beta and xi, then the body's
            (:meth:`shared_names`).
        """
        nb = self.params.n_blades
        n_shared = 2 * nb + len(self.body)
        n_tree = max(self.n_coordinates, len(self.flap) + len(self.lag) + 1 + len(self.body))
        s = np.zeros((n_tree, n_shared))
        pitch = self.hinge_pitch or (0.0,) * nb
        for k in range(nb):
            # the hinges' small rotation (0, phi_flap, phi_lag) about axes turned by the pitch
            # theta about the span is R_x(-theta) (0, -beta, xi) (the tree's flap rotation is
            # about +y: -beta at zero pitch)
            c, sn = math.cos(pitch[k]), math.sin(pitch[k])
            s[self.flap[k], 2 * k], s[self.flap[k], 2 * k + 1] = -c, sn
            s[self.lag[k], 2 * k], s[self.lag[k], 2 * k + 1] = sn, c
        for j, (index, _, factor) in enumerate(self.body):
            s[index, 2 * nb + j] = factor
        return s

    def shared_names(self) -> tuple[str, ...]:
        """The names of the shared coordinates (those of the analytic model).

        Returns
        -------
        tuple of str
            ``beta_1``, ``xi_1``, ..., then the body's (``alpha_p``, ``alpha_r`` or ``x_h``,
            ``y_h``).
        """
        names = []
        for k in range(self.params.n_blades):
            names += [f"beta_{k + 1}", f"xi_{k + 1}"]
        return (*names, *(name for _, name, _ in self.body))


def _check(params: RotorBodyParameters, condition: str) -> None:
    if condition not in CONDITIONS:
        raise ValueError(
            f"condition={condition!r} is unknown for the multibody model: valid are "
            f"{', '.join(CONDITIONS)}"
        )
    for k in range(params.n_blades):
        coupling = params.blade(k + 1).flap_lag_coupling
        if coupling not in (0.0, 1.0):
            raise ValueError(
                f"parameter flap_lag_coupling={coupling!r}: the multibody model turns its "
                "hinges with the pitch as a whole or not at all (valid: 0 or 1)"
            )
        if coupling != 0.0 and params.lock_number != 0.0:
            raise ValueError(
                f"parameter flap_lag_coupling={coupling!r} with lock_number="
                f"{params.lock_number!r}: the multibody model's pitched hinges are in vacuo "
                "only (valid: flap_lag_coupling 0 with aerodynamics, or lock_number 0)"
            )
    if params.pitch_lag_coupling != 0.0:
        raise ValueError(
            f"parameter pitch_lag_coupling={params.pitch_lag_coupling!r}: the multibody model's "
            "aerodynamics see the control pitch only (valid: 0)"
        )
    if params.blade_model != "rigid":
        raise ValueError(
            f"parameter blade_model={params.blade_model!r}: the multibody model has the rigid "
            "blade only (valid: rigid)"
        )


class _Links:
    """The kinematic tree's links under construction: one joint each, in creation order."""

    def __init__(self) -> None:
        self.links: list[dict] = []

    def __len__(self) -> int:
        return len(self.links)

    def add(
        self,
        joint,
        parent,
        transformation,
        offset,
        kp=0.0,
        kd=0.0,
        mass=0.0,
        com=None,
        inertia_com=None,
    ) -> int:
        """Add a link (joint type, parent link, joint transformation and offset, joint spring
        ``kp`` and damper ``kd``, mass, centre and inertia about it); its index."""
        self.links.append(
            dict(
                joint=joint,
                parent=parent,
                transformation=np.asarray(transformation, dtype=float),
                offset=list(map(float, offset)),
                kp=float(kp),
                kd=float(kd),
                mass=float(mass),
                com=[0.0, 0.0, 0.0] if com is None else list(map(float, com)),
                inertia=np.zeros((3, 3)) if inertia_com is None else np.asarray(inertia_com),
            )
        )
        return len(self.links) - 1

    def column(self, key: str) -> list:
        return [link[key] for link in self.links]


def build_tree(
    params: RotorBodyParameters,
    condition: str = "ground",
    scales: Scales = DEFAULT_SCALES,
    azimuth: float = 0.0,
    rates: np.ndarray | None = None,
    displacements: np.ndarray | None = None,
    segmented: tuple[Any, int] | None = None,
    structural_pitch: float = 0.0,
) -> TreeModel:
    """Assemble the kinematic tree at a hub azimuth, rotating at Omega_R.

    The pieces, in the order they are added: the body (:func:`_add_body`), the hub joint,
    the blades (:func:`_add_blades`), the tree object with its initial state
    (:func:`_add_tree_object`), the interblade elements (:func:`_add_interblade_elements`)
    and their mass (:func:`_add_element_mass`), and the hub's speed (:func:`_drive_hub`).

    Parameters
    ----------
    params : RotorBodyParameters
        The configuration, in vacuo or with aerodynamics attached afterwards
        (:func:`rotorbody.multibody.flight.attach_aerodynamics`).
    condition : {"clamped", "ground", "air", "hub"}
        The body's condition.
    scales : Scales
        The dimensional realisation.
    azimuth : float, default 0.0
        The hub azimuth, rad.
    rates, displacements : ndarray, optional
        Initial rates (per Omega) and displacements (rad) of the shared coordinates, in the
        order of :meth:`TreeModel.shared_names` (each blade's beta and xi, then the body's).
    segmented : tuple, optional
        (:class:`rotorbody.multibody.segmented_blade.SegmentedBlade`, N) builds every blade as
        an elastic chain of N segments (its root joints stand for beta and xi in
        :meth:`TreeModel.to_shared`; the chain's other coordinates have no shared counterpart:
        :func:`rotorbody.multibody.flexible_blade.coupled_eigenvalues`).
    structural_pitch : float, default 0.0
        The blade pitch (rad) of a blade with ``flap_lag_coupling`` 1, whose hinges then turn
        with it about the span: the geometric form of Ormiston & Hodges' structural coupling
        R_e = 1 (NASA TN D-6753, 1972), in vacuo.

    Returns
    -------
    TreeModel
        The assembled system.

    Examples
    --------
    >>> from rotorbody import RotorBodyParameters
    >>> from rotorbody.multibody.tree import build_tree
    >>> model = build_tree(RotorBodyParameters(lock_number=0.0), "clamped")
    >>> model.body, model.params.n_blades
    ((), 3)
    """
    _check(params, condition)
    hinge_pitch = _hinge_pitch(params, structural_pitch)
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    links = _Links()
    hub_parent, hub_offset, body = _add_body(links, params, condition, scales)
    hub = links.add(exu.JointType.RevoluteZ, hub_parent, np.eye(3), hub_offset)
    flaps, lags, pins, chain_flaps, chains = _add_blades(
        links, hub, params, scales, segmented, hinge_pitch, structural_pitch
    )
    n = len(links)
    shell = TreeModel(
        sc, mbs, params, condition, scales, -1, -1, hub, tuple(flaps), tuple(lags), tuple(body)
    )
    shell.n_coordinates, shell.hinge_pitch = n, hinge_pitch
    q0, v0 = _initial_state(shell, azimuth, displacements, rates)
    node, tree = _add_tree_object(mbs, links, q0, v0)
    if not pins:  # the rigid blade: the pin on the flap link at h from the hinge
        pins = [(f, params.interblade_attachment * scales.radius) for f in flaps]
    _add_interblade_elements(mbs, params, scales, tree, pins)
    model = replace(shell, tree=tree, node=node)
    model.chain_flaps, model.chains = tuple(chain_flaps), tuple(chains)
    _add_element_mass(model, mbs, node, n)
    _drive_hub(mbs, node, hub, params.rotor_speed * scales.rotor_speed)
    mbs.Assemble()
    return model


def _hinge_pitch(params: RotorBodyParameters, structural_pitch: float) -> tuple[float, ...]:
    """Per blade, the angle its hinges turn about the span: R_e times the structural pitch."""
    if not math.isfinite(structural_pitch) or abs(structural_pitch) >= math.pi / 2:
        raise ValueError(
            f"structural_pitch={structural_pitch!r} rad: valid range is |pitch| < pi/2"
        )
    return tuple(
        params.blade(k + 1).flap_lag_coupling * float(structural_pitch)
        for k in range(params.n_blades)
    )


def _initial_state(shell: TreeModel, azimuth: float, displacements, rates):
    """The tree's coordinates and rates: the hub at ``azimuth`` turning at Omega_R, plus the
    shared ``displacements`` (rad) and ``rates`` (per Omega) mapped by :meth:`to_shared`."""
    n, omega = shell.n_coordinates, shell.scales.rotor_speed
    q0, v0 = np.zeros(n), np.zeros(n)
    q0[shell.hub], v0[shell.hub] = azimuth, shell.params.rotor_speed * omega
    s = shell.to_shared()
    if displacements is not None:
        q0 += s @ np.asarray(displacements, dtype=float)
    if rates is not None:
        v0 += s @ (np.asarray(rates, dtype=float) * omega)
    return q0, v0


def _add_body(links: _Links, params, condition: str, scales: Scales):
    """The body's links: the fuselage pitching and rolling about its c.g. (ground springs, or
    free in air), or Coleman's translating hub; ``(hub parent, hub offset, body)`` with body
    ``[(link, shared name, scale)]`` (none when clamped)."""
    identity, p = np.eye(3), params
    radius, omega, inertia = scales.radius, scales.rotor_speed, scales.flap_inertia
    body: list[tuple[int, str, float]] = []
    if condition in ("ground", "air"):
        springs = condition == "ground"
        k_r = p.roll_frequency**2 * p.roll_inertia if springs else 0.0
        k_p = p.pitch_frequency**2 * p.pitch_inertia if springs else 0.0
        c_r = 2.0 * p.roll_damping * p.roll_frequency * p.roll_inertia if springs else 0.0
        c_p = 2.0 * p.pitch_damping * p.pitch_frequency * p.pitch_inertia if springs else 0.0
        roll = links.add(
            exu.JointType.RevoluteX,
            -1,
            identity,
            [0, 0, 0],
            k_r * scales.moment,
            c_r * scales.rotational_damping,
        )
        body_inertia = inertia * np.array(
            [
                [p.roll_inertia, 0.0, -p.product_inertia],
                [0.0, p.pitch_inertia, 0.0],
                [-p.product_inertia, 0.0, p.yaw_inertia],
            ]
        )
        # the fuselage mass is immaterial (its c.g. is the fixed joint point): unit mass
        pitch = links.add(
            exu.JointType.RevoluteY,
            roll,
            identity,
            [0, 0, 0],
            k_p * scales.moment,
            c_p * scales.rotational_damping,
            mass=1.0,
            inertia_com=body_inertia,
        )
        body = [(pitch, "alpha_p", -1.0), (roll, "alpha_r", 1.0)]
        return pitch, [-p.cg_offset * radius, 0.0, p.hub_height * radius], body
    if condition == "hub":
        # Coleman's translating hub: two prismatic links, the outer carrying the larger
        # effective mass less the inner's (x moves both links, y the inner only, or the
        # reverse), springs and dampers per direction
        stiffness = scales.mass * omega**2  # (I_b / R^2) Omega^2, N/m per unit M* omega^2
        damping = scales.mass * omega
        axes = {
            "x": (exu.JointType.PrismaticX, p.hub_mass_x, p.hub_frequency_x, p.hub_damping_x),
            "y": (exu.JointType.PrismaticY, p.hub_mass_y, p.hub_frequency_y, p.hub_damping_y),
        }
        outer, inner = ("x", "y") if p.hub_mass_x >= p.hub_mass_y else ("y", "x")
        parent = -1
        for name in (outer, inner):
            joint, mass, frequency, ratio = axes[name]
            own = mass - (axes[inner][1] if name == outer else 0.0)
            parent = links.add(
                joint,
                parent,
                identity,
                [0, 0, 0],
                frequency**2 * mass * stiffness,
                2.0 * ratio * frequency * mass * damping,
                mass=own * scales.mass,
            )
            body.append((parent, f"{name}_h", radius))
        body.sort(key=lambda b: b[1])  # x_h, y_h
        return parent, [0.0, 0.0, 0.0], body
    return -1, [0.0, 0.0, 0.0], body


def _add_blades(links: _Links, hub: int, params, scales, segmented, hinge_pitch, pitch):
    """Every blade on the hub: a rigid blade's lag and flap hinges (turned by the structural
    pitch), or a segmented blade's chain; ``(flaps, lags, pins, chain flaps, chains)``."""
    radius, inertia, nb = scales.radius, scales.flap_inertia, params.n_blades
    flaps, lags, pins, chain_flaps, chains = [], [], [], [], []
    for k in range(nb):
        b = params.blade(k + 1)
        if segmented is not None:
            turn = _rotation_z(2.0 * math.pi * k / nb) @ _rotation_x(hinge_pitch[k])
            first = len(links)
            root_lag, root_flap, pin, chain = add_chain(links.add, hub, turn, b, scales, *segmented)
            chains.append(tuple(range(first, len(links))))
            lags.append(root_lag)
            flaps.append(root_flap)
            pins.append(pin)
            chain_flaps += chain
            continue
        if hinge_pitch[k] != 0.0 and (b.flap_root_damping or b.lag_root_damping):
            raise ValueError(
                f"blade {k + 1}: root dampers (flap {b.flap_root_damping:.4g}, lag "
                f"{b.lag_root_damping:.4g}) with structural_pitch={pitch!r} and "
                "flap_lag_coupling 1: the pitched hinges would turn the dampers, the analytic "
                "model's stay on the unpitched axes (valid: zero root damping, or zero pitch)"
            )
        mass = b.effective_blade_mass * scales.mass
        centre = b.effective_blade_first_moment * inertia / radius / mass  # S / M
        about_centre = inertia - mass * centre**2
        turn = _rotation_z(2.0 * math.pi * k / nb)
        lags.append(
            links.add(
                exu.JointType.RevoluteZ,
                hub,
                turn @ _rotation_x(hinge_pitch[k]),  # the hinges turned with the pitch
                turn @ [b.hinge_offset * radius, 0, 0],
                b.lag_root_stiffness * scales.moment,
                b.lag_root_damping * scales.rotational_damping,
            )
        )
        flaps.append(
            links.add(
                exu.JointType.RevoluteY,
                lags[-1],
                np.eye(3),
                [0, 0, 0],
                b.flap_root_stiffness * scales.moment,
                b.flap_root_damping * scales.rotational_damping,
                mass=mass,
                com=[centre, 0, 0],
                inertia_com=np.diag([0.0, about_centre, about_centre]),
            )
        )
    return flaps, lags, pins, chain_flaps, chains


def _add_tree_object(mbs, links: _Links, q0: np.ndarray, v0: np.ndarray):
    """The node of the tree's coordinates (initial state q0, v0) and the kinematic tree."""
    n = len(links)
    node = mbs.AddNode(
        NodeGenericODE2(
            referenceCoordinates=[0.0] * n,
            initialCoordinates=q0.tolist(),
            initialCoordinates_t=v0.tolist(),
            numberOfODE2Coordinates=n,
        )
    )
    tree = mbs.AddObject(
        ObjectKinematicTree(
            nodeNumber=node,
            jointTypes=links.column("joint"),
            linkParents=links.column("parent"),
            jointTransformations=exu.Matrix3DList(links.column("transformation")),
            jointOffsets=exu.Vector3DList(links.column("offset")),
            linkInertiasCOM=exu.Matrix3DList(links.column("inertia")),
            linkCOMs=exu.Vector3DList(links.column("com")),
            linkMasses=links.column("mass"),
            baseOffset=[0.0, 0.0, 0.0],
            gravity=[0.0, 0.0, 0.0],
            jointPControlVector=links.column("kp"),
            jointDControlVector=links.column("kd"),
            jointPositionOffsetVector=[0.0] * n,
            jointVelocityOffsetVector=[0.0] * n,
        )
    )
    return node, tree


def _add_element_mass(model: TreeModel, mbs, node: int, n: int) -> None:
    """The interblade elements' rods (``interblade_mass`` > 0) acting on the tree's
    coordinates (:mod:`rotorbody.multibody.element_mass`)."""
    params = model.params
    if not any(params.element(k + 1).interblade_mass > 0.0 for k in range(params.n_elements)):
        return
    rods = ElementMass(model)
    model.user_functions = (rods,)
    mbs.AddObject(
        ObjectGenericODE2(
            nodeNumbers=[node],
            massMatrix=np.zeros((n, n)),
            forceUserFunction=rods.force,
            massMatrixUserFunction=rods.mass_matrix,
        )
    )


def _drive_hub(mbs, node: int, hub: int, speed: float) -> None:
    """The hub turns at ``speed`` (rad/s): a velocity-level coordinate constraint."""
    ground = mbs.AddMarker(
        MarkerNodeCoordinate(nodeNumber=mbs.AddNode(NodePointGround()), coordinate=0)
    )
    hub_marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=hub))
    mbs.AddObject(
        CoordinateConstraint(markerNumbers=[ground, hub_marker], offset=speed, velocityLevel=True)
    )


def _add_interblade_elements(mbs, params, scales, tree, pins) -> None:
    """Spring-dampers between the pins, each (link, distance along the link's x, m)."""
    nb = params.n_blades
    law = get_element_model(params.element_model)
    values = [law.parameter_values(params.element(k + 1)) for k in range(params.n_elements)]
    if not law.active({name: [v[name] for v in values] for name in law.parameter_names}):
        return
    arm = params.interblade_attachment * scales.radius
    markers = [
        mbs.AddMarker(
            MarkerKinematicTreeRigid(objectNumber=tree, linkNumber=f, localPosition=[x, 0.0, 0.0])
        )
        for f, x in pins
    ]
    for k in range(params.n_elements):
        el = params.element(k + 1)
        # omega_h^2 = K_IB h^2 / (I_b Omega^2); C_IB h^2 / (I_b Omega) (docs/conventions.md)
        stiffness = el.interblade_stiffness**2 * scales.moment / arm**2
        damping = el.interblade_damping_coefficient * scales.rotational_damping / arm**2
        extra = {}
        if not law.linear:  # the law's own force, through Exudyn's user function
            force = _law_force(law, values[k], el.interblade_attachment, scales)
            extra["springForceUserFunction"] = force
        mbs.AddObject(
            ObjectConnectorSpringDamper(
                markerNumbers=[markers[k], markers[(k + 1) % nb]],
                referenceLength=params.interblade_length * scales.radius,
                stiffness=stiffness,
                damping=damping,
                **extra,
            )
        )


def _law_force(law, values, arm, scales):
    """Exudyn's spring-force user function for an element law: the dimensional force (N) of
    the elongation (m) and its rate (m/s), from the law's nondimensional force (per I_b
    Omega^2 / R) of the stretch per R and the rate per R per rev."""
    radius, speed, moment = scales.radius, scales.rotor_speed, scales.moment

    def force(mbs, t, item, elongation, rate, stiffness, damping, offset):
        stretch, per_rev = elongation / radius, rate / (radius * speed)
        return float(law.force(stretch, per_rev, values, arm, np)) * moment / radius

    return force


def _rotation_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rotation_x(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def linearize(
    params: RotorBodyParameters,
    condition: str = "ground",
    azimuth: float = 0.0,
    scales: Scales = DEFAULT_SCALES,
    structural_pitch: float = 0.0,
) -> LinearizedModel:
    """M, D, K of the tree about the steady rotating state at hub azimuth ``azimuth`` (rad),
    the hub coordinate removed (its speed is prescribed), in the shared coordinates and the
    paper's normalisation (:class:`LinearizedModel`). In vacuo; with aerodynamics see
    :func:`rotorbody.multibody.flight.linearize_with_aerodynamics`. ``structural_pitch``: as in
    :func:`build_tree`."""
    if params.lock_number != 0.0:
        raise ValueError(
            f"parameter lock_number={params.lock_number!r}: the tree alone is linearised in "
            "vacuo (valid: 0); with aerodynamics use "
            "rotorbody.multibody.flight.linearize_with_aerodynamics"
        )
    model = build_tree(params, condition, scales, azimuth, structural_pitch=structural_pitch)
    return linearized(model, azimuth)


def linearized(model: TreeModel, azimuth: float) -> LinearizedModel:
    """Exudyn's linearisation of an assembled tree model at its initial state, the hub row
    and column removed, in the shared coordinates and the paper's normalisation."""
    scales = model.scales
    settings = quiet_settings()
    settings.staticSolver.newton.numericalDifferentiation.relativeEpsilon = DIFFERENTIATION_STEP
    mass, stiffness, damping = model.mbs.ComputeLinearizedSystem(settings)
    s = model.to_shared()
    n_tree = s.shape[0]
    mass, stiffness, damping = (np.asarray(a)[:n_tree, :n_tree] for a in (mass, stiffness, damping))
    return LinearizedModel(
        s.T @ mass @ s / scales.flap_inertia,
        s.T @ damping @ s / scales.rotational_damping,
        s.T @ stiffness @ s / scales.moment,
        model.shared_names(),
        azimuth,
    )


def residual(
    params: RotorBodyParameters,
    condition: str,
    displacements: np.ndarray,
    rates: np.ndarray,
    azimuth: float = 0.0,
    scales: Scales = DEFAULT_SCALES,
) -> np.ndarray:
    """The equations' left side F = -f(q, q') at zero accelerations (M q'' = f in Exudyn's
    form), at any state: Exudyn's own nonlinear right-hand side, in the shared coordinates and
    per I_b Omega^2 (the form of :meth:`rotorbody.model.system.RotorBodySystem.residual`)."""
    model = build_tree(params, condition, scales, azimuth, rates=rates, displacements=displacements)
    solver = exu.MainSolverImplicitSecondOrder()
    solver.InitializeSolver(model.mbs, quiet_settings())
    solver.ComputeODE2RHS(model.mbs)
    s = model.to_shared()
    rhs = np.asarray(solver.GetSystemResidual())[: s.shape[0]]
    return -(s.T @ rhs) / scales.moment


class StateEvaluator:
    """Exudyn's equations of a tree model evaluated at any state: the right-hand side f(q, q')
    of M(q) q'' = f and the mass matrix, through the implicit solver's own routines; and the
    linearisation about a trajectory point (q, q', q'') by central differences of the
    residual R = M(q) q'' - f(q, q') (truncation h^2, here about 1e-10 relative: better than
    ``ComputeLinearizedSystem``'s forward differences, and with the (dM/dq) q'' term that a
    linearisation about a periodic trajectory needs)."""

    def __init__(self, model: TreeModel) -> None:
        self.model = model
        self.solver = exu.MainSolverImplicitSecondOrder()
        self.solver.InitializeSolver(model.mbs, quiet_settings())
        self.n = model.to_shared().shape[0]

    def _set(self, q, qd=None) -> None:
        data = self.model.mbs.systemData
        data.SetODE2Coordinates(list(map(float, q)), configuration=exu.ConfigurationType.Current)
        if qd is not None:
            data.SetODE2Coordinates_t(
                list(map(float, qd)), configuration=exu.ConfigurationType.Current
            )

    def rhs(self, q, qd) -> np.ndarray:
        self._set(q, qd)
        self.solver.ComputeODE2RHS(self.model.mbs)
        return np.array(self.solver.GetSystemResidual())[: self.n]

    def mass(self, q) -> np.ndarray:
        self._set(q)
        self.solver.ComputeMassMatrix(self.model.mbs)
        return np.array(self.solver.GetSystemMassMatrix())[: self.n, : self.n]

    def tree_matrices(self, q, qd, qdd):
        """(M, D, K) of the residual M(q) q'' - f(q, q') about (q, q', q''), central
        differences, in the tree's own SI coordinates (every coordinate, the hub's too)."""
        q, qd, qdd = (np.asarray(v, dtype=float) for v in (q, qd, qdd))
        step_q, step_v = 1e-6, 1e-6 * self.model.scales.rotor_speed

        def residual(a, b):
            return self.mass(a) @ qdd - self.rhs(a, b)

        eye = np.eye(self.n)
        stiffness = np.column_stack(
            [
                (residual(q + step_q * e, qd) - residual(q - step_q * e, qd)) / (2 * step_q)
                for e in eye
            ]
        )
        damping = np.column_stack(
            [
                (residual(q, qd + step_v * e) - residual(q, qd - step_v * e)) / (2 * step_v)
                for e in eye
            ]
        )
        return self.mass(q), damping, stiffness

    def linearize(self, q, qd, qdd, azimuth: float) -> LinearizedModel:
        """(M, D, K) of the residual about (q, q', q'') in the tree's SI coordinates, returned
        in the shared coordinates and the paper's normalisation, the hub removed."""
        mass, damping, stiffness = self.tree_matrices(q, qd, qdd)
        scales = self.model.scales
        s = self.model.to_shared()
        return LinearizedModel(
            s.T @ mass @ s / scales.flap_inertia,
            s.T @ damping @ s / scales.rotational_damping,
            s.T @ stiffness @ s / scales.moment,
            self.model.shared_names(),
            azimuth,
        )
