"""In-vacuo modes about the zero state in multiblade coordinates, labelled per CONVENTIONS.md.

Linearise the rotating-coordinate equations ``M q'' + C q' + K q = 0`` about the zero state,
substitute ``q = T(psi) y`` (:mod:`analytic.mbc`)::

    M T y'' + (2 M T' + C T) y' + (M T'' + C T' + K T) y = 0,   T' = dT/dtau = Omega_R dT/dpsi

and premultiply by T^-1. For an isotropic rotor (Nb >= 3) the result does not depend on the
azimuth; this is checked at a second azimuth and a periodic system is refused (its modes need
the Floquet analysis of the stability engine). The eigenvalues s of the first-order form are
the characteristic exponents per rev: ``real = Re s`` (> 0 unstable) and the fixed-frame
``frequency = |Im s|``, one entry per conjugate pair.

Labels: each eigenvector's energy-weighted content (``diag(T^T M T) |y|^2``, normalised) is
split among the labels; a cyclic pair's content is split into its forward and backward whirl
components, ``y_c + i y_s = A e^{i w t} + B e^{-i w t}``. A whirl of signed fixed-frame
frequency w on harmonic n is progressive if ``w > n Omega_R`` and regressive otherwise (the
rotating frequency nu = |w - n Omega_R|, regressive at |n Omega_R - nu|, progressive at
n Omega_R + nu). Each label then goes to one eigenvalue pair by a maximum-content assignment.

A blade model with several coordinates of a kind (an elastic blade's hinge rotation and
bending modes, coupled through the mass) is labelled in the isolated rotating blade's normal
modes instead (:class:`BladeModeBasis`): ``flap`` is the blade's lowest flap mode, ``flap 2``
its second, and a mode's content is measured in those, not in coordinates that share the
motion (the hinge and the first bending coordinate of a hinged blade move together).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import eig
from scipy.optimize import linear_sum_assignment

from analytic import mbc
from analytic.params import RotorBodyParameters
from analytic.system import RotorBodySystem, require_vacuum

BODY_LABELS = {"pitch": "body pitch", "roll": "body roll", "x": "hub x", "y": "hub y"}
_BODY_FAMILY = {"alpha_p": "pitch", "alpha_r": "roll", "x_h": "x", "y_h": "y"}
_INVARIANCE_TOLERANCE = 1e-9


class PeriodicSystemError(ValueError):
    """The multiblade system still depends on azimuth (Nb = 2 with body motion, anisotropy)."""


@dataclass(frozen=True)
class Mode:
    """One eigenvalue pair of the linearised system.

    Attributes
    ----------
    label : str
        Mode name (CONVENTIONS.md), e.g. ``"lag regressive"``.
    frequency : float
        Fixed-frame frequency |Im s|, per rev.
    real : float
        Re s, per rev (> 0 unstable): the mode's damping in the paper's sense.
    damping_ratio : float
        -Re s / |s|.
    content : dict
        Energy-weighted content by label, fractions summing to 1.
    eigenvalue : complex
        s with Im s >= 0.
    shape : ndarray
        Eigenvector in multiblade coordinates (order of :func:`analytic.mbc.coordinates`).
    real_solution : bool
        The exponent alone describes a real solution (a real MBC eigenvalue, or a real Floquet
        multiplier: an overdamped mode, or a frequency locked to a multiple of Omega_R / 2);
        otherwise it and its conjugate form one oscillating mode.
    """

    label: str
    frequency: float
    real: float
    damping_ratio: float
    content: dict[str, float]
    eigenvalue: complex
    shape: np.ndarray = field(repr=False)
    real_solution: bool = False

    def to_dict(self) -> dict:
        return {
            "label": self.label,
            "frequency": self.frequency,
            "real": self.real,
            "damping_ratio": self.damping_ratio,
            "content": dict(self.content),
        }


@dataclass(frozen=True)
class ModeSet:
    """The labelled modes of one configuration and condition."""

    parameters: RotorBodyParameters
    condition: str
    modes: tuple[Mode, ...]
    coordinates: tuple[mbc.MultibladeCoordinate, ...] = field(repr=False)
    method: str = "mbc"
    weights: np.ndarray | None = field(default=None, repr=False)  # energy weight per coordinate

    def __getitem__(self, label: str) -> Mode:
        for mode in self.modes:
            if mode.label == label:
                return mode
        raise KeyError(f"no mode labelled {label!r}: have {', '.join(self.labels)}")

    @property
    def labels(self) -> tuple[str, ...]:
        return tuple(m.label for m in self.modes)

    @property
    def max_real(self) -> float:
        """Largest real part (per rev): > 0 means the configuration is unstable."""
        return max(m.real for m in self.modes)

    def to_dict(self) -> dict:
        return {
            "parameters": self.parameters.as_dict(),
            "condition": self.condition,
            "method": self.method,
            "modes": [m.to_dict() for m in self.modes],
        }


@dataclass(frozen=True)
class BladeModeBasis:
    """The isolated blade's normal modes as the coordinates in which content is measured.

    ``shapes`` (nd, nd): column d is the rotating isolated blade's mode that names family d
    (the blade's coordinates of a kind get that kind's modes, ascending in frequency);
    ``frequencies`` their rotating frequencies, per rev. In multiblade coordinates (family-
    major, :func:`analytic.mbc.coordinates`) eta = (Phi^-1 kron I_Nb) y on the blade part.
    """

    shapes: np.ndarray
    frequencies: np.ndarray
    n_blades: int
    modal_masses: np.ndarray  # phi_d^T M_b phi_d
    blade_masses: np.ndarray  # diag(M_b)

    @classmethod
    def of(cls, system: RotorBodySystem) -> BladeModeBasis | None:
        """The basis of a system's blade model; None when every coordinate has its own kind
        (the rigid blade: the coordinates are the paper's names)."""
        kinds = system.model.dof_kinds
        if len(set(kinds)) == len(kinds):
            return None
        isolated = dataclasses.replace(
            system.params.replace(
                lock_number=0.0,
                interblade_stiffness=0.0,
                interblade_damping=0.0,
                interblade_mass=0.0,
            ),
            element_overrides=(),
        )
        # the system's own ordering (one derivation; about the zero state both are the same)
        lin = RotorBodySystem(
            isolated, "clamped", blade_model=system.model, ordering=system.generated.ordering
        ).linearize()
        nd = len(kinds)
        mass, stiffness = lin.mass[:nd, :nd], lin.stiffness[:nd, :nd]
        values, vectors = eig(stiffness, mass)
        vectors = np.real(vectors)
        frequencies = np.sqrt(np.abs(values.real))
        energy = np.diag(mass)[:, None] * vectors**2
        share = {k: energy[[i for i in range(nd) if kinds[i] == k]].sum(0) for k in set(kinds)}
        total = energy.sum(0)
        # each mode to a slot of the kind it is most of (maximum total share), then within a
        # kind the slots take its modes in ascending frequency
        rows, cols = linear_sum_assignment(
            -np.array([[share[kinds[d]][j] / total[j] for d in range(nd)] for j in range(nd)])
        )
        chosen = dict(zip(cols, rows, strict=True))  # slot -> mode
        order = np.empty(nd, dtype=int)
        for kind in set(kinds):
            slots = [d for d in range(nd) if kinds[d] == kind]
            modes = sorted((chosen[d] for d in slots), key=lambda j: frequencies[j])
            order[slots] = modes
        shapes = vectors[:, order]
        return cls(
            shapes,
            frequencies[order],
            system.n_blades,
            np.einsum("id,ij,jd->d", shapes, mass, shapes),
            np.diag(mass).copy(),
        )

    def transform(self, vectors: np.ndarray, weights: np.ndarray):
        """Multiblade eigenvectors (rows: blade part, then body and any extra states, along
        axis -2) and their coordinates' weights diag(T^T M T) in the modal coordinates."""
        nd, nb = self.shapes.shape[0], self.n_blades
        blade = nd * nb
        inverse = np.kron(np.linalg.inv(self.shapes), np.eye(nb))
        out = np.array(vectors, dtype=complex)
        out[..., :blade, :] = inverse @ out[..., :blade, :]
        factor = np.ones_like(weights)
        factor[:blade] = np.repeat(self.modal_masses / self.blade_masses, nb)
        return out, weights * factor


def mode_labels(n_blades: int, blade_kinds: tuple[str, ...], body: tuple[str, ...]) -> list[str]:
    """Every label of a configuration, one per multiblade coordinate (CONVENTIONS.md).

    A blade model with several coordinates of a kind (an elastic blade's bending modes) has
    families ``lag``, ``lag 2``, ...: the first coordinate of a kind keeps the paper's names.
    """
    labels = []
    for kind in mbc.family_names(blade_kinds):
        labels.append(f"{kind} collective")
        for n in mbc.cyclic_harmonics(n_blades):
            prefix = kind if n == 1 else f"{kind} cyclic{n}"
            labels += [f"{prefix} regressive", f"{prefix} progressive"]
        if n_blades % 2 == 0:
            labels.append(f"{kind} differential")
    labels += [BODY_LABELS[b] for b in body]
    return labels


def multiblade_system(system: RotorBodySystem, tau=0.0):
    """(M, C, K) in multiblade coordinates at time(s) tau, premultiplied by T^-1, and T^T M T.

    ``tau`` may be an array: every output then has a leading time axis.
    """
    tau = np.asarray(tau, dtype=float)
    psi = system.azimuths(tau)
    kinds = system.model.dof_kinds
    nbody = system.body_dofs
    omega = system.params.rotor_speed
    lin = system.linearize(tau)
    t0 = mbc.transformation(psi, kinds, nbody, 0)
    t1 = omega * mbc.transformation(psi, kinds, nbody, 1)
    t2 = omega**2 * mbc.transformation(psi, kinds, nbody, 2)
    inverse = mbc.inverse_transformation(psi, kinds, nbody)
    m, c, k = lin.mass, lin.damping, lin.stiffness
    return (
        inverse @ m @ t0,
        inverse @ (2.0 * m @ t1 + c @ t0),
        inverse @ (m @ t2 + c @ t1 + k @ t0),
        np.swapaxes(t0, -1, -2) @ m @ t0,
    )


METHODS: tuple[str, ...] = ("auto", "mbc", "floquet")


def in_vacuo_modes(
    params: RotorBodyParameters,
    condition: str = "ground",
    ordering: str = "eps2",
    blade_model: str | None = None,
    method: str = "auto",
) -> ModeSet:
    """Labelled modes of the linearised in-vacuo system about the zero state.

    Parameters
    ----------
    params : RotorBodyParameters
        Configuration; ``lock_number`` must be 0 (aerodynamics come with trim).
    condition : {"clamped", "ground", "air", "hub"}
        Body fixed, on its ground springs, free in flight, or the translating hub of Coleman &
        Feingold.
    ordering : {"eps2", "exact"}
        Both give the same linearisation about the zero state.
    method : {"auto", "mbc", "floquet"}
        ``mbc``: eigenvalues of the time-invariant multiblade system (refused with
        :class:`PeriodicSystemError` when it is periodic); ``floquet``: the Floquet analysis
        of :mod:`analytic.floquet_modes`; ``auto``: MBC where the multiblade system is
        time-invariant, Floquet otherwise.
    """
    require_vacuum(params, "the in-vacuo mode analysis")
    system = RotorBodySystem(params, condition, blade_model=blade_model, ordering=ordering)
    return modes_of(system, method)


def modes_of(system: RotorBodySystem, method: str = "auto") -> ModeSet:
    """Modes of an assembled system about its zero state by ``method`` (see in_vacuo_modes)."""
    if method not in METHODS:
        raise ValueError(f"method={method!r} is unknown: valid are {', '.join(METHODS)}")
    require_vacuum(system.params, "the in-vacuo mode analysis")
    if method == "floquet":
        from analytic.floquet_modes import floquet_modes

        return floquet_modes(system)
    try:
        return mbc_modes(system)
    except PeriodicSystemError:
        if method == "mbc":
            raise
        from analytic.floquet_modes import floquet_modes

        return floquet_modes(system)


def mbc_modes(system: RotorBodySystem) -> ModeSet:
    """Modes of an assembled system about its zero state (time-invariant in MBC)."""
    probe = 0.6180339887 / system.params.rotor_speed  # a generic second azimuth
    masses, dampings, stiffnesses, energies = multiblade_system(system, np.array([0.0, probe]))
    mass, damping, stiffness, energy = masses[0], dampings[0], stiffnesses[0], energies[0]
    scale = max(np.abs(stiffness).max(), np.abs(mass).max(), 1.0)
    drift = max(np.abs(x[0] - x[1]).max() for x in (masses, dampings, stiffnesses))
    if drift > _INVARIANCE_TOLERANCE * scale:
        raise PeriodicSystemError(
            f"the multiblade equations vary with azimuth (change {drift:.3g}) for "
            f"n_blades={system.n_blades} in condition {system.condition!r}: their modes need "
            "a Floquet analysis, method 'floquet' or 'auto' (valid for 'mbc': isotropic "
            "rotors with n_blades >= 3, or the clamped condition)"
        )
    n = system.n_dofs
    minv = np.linalg.inv(mass)
    state = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ stiffness, -minv @ damping]])
    values, vectors = np.linalg.eig(state)
    keep = values.imag >= -1e-10 * np.maximum(1.0, np.abs(values))
    values, shapes = values[keep], vectors[:n, keep]
    coords = mbc.coordinates(system.n_blades, system.model.dof_kinds, _body_names(system))
    labels = mode_labels(system.n_blades, system.model.dof_kinds, _body_names(system))
    weights = np.real(np.diag(energy))
    measured, measure = shapes, weights
    basis = BladeModeBasis.of(system)
    if basis is not None:
        measured, measure = basis.transform(shapes, weights)
    content = np.array(
        [
            _content(measured[:, j], values[j], coords, measure, labels, system.params.rotor_speed)
            for j in range(values.size)
        ]
    )
    return labelled_modes(system, values, shapes, content, "mbc", weights)


def labelled_modes(
    system, values, shapes, content, method: str, weights=None, real_solutions=None, inflow=0
) -> ModeSet:
    """Assign the labels by content and build the ModeSet (shared by MBC and Floquet).

    ``values`` are the characteristic exponents (Im >= 0, one per pair), ``shapes`` their
    multiblade eigenvectors (columns), ``content`` the normalised content (rows);
    ``real_solutions`` flags the exponents that stand for a real solution alone (default:
    the real ones).
    """
    if real_solutions is None:
        real_solutions = np.abs(values.imag) <= 1e-10 * np.maximum(1.0, np.abs(values))
    coords, labels = coordinates_and_labels(system, inflow)
    label_of = _assign(content, labels, values.real)
    modes = []
    for j in np.argsort([labels.index(label_of[j]) for j in range(values.size)], kind="stable"):
        s = complex(values[j])
        s = complex(s.real, abs(s.imag))
        modes.append(
            Mode(
                label=label_of[j],
                frequency=abs(s.imag),
                real=s.real,
                damping_ratio=-s.real / abs(s) if abs(s) > 0 else 0.0,
                content={lab: float(c) for lab, c in zip(labels, content[j], strict=True) if c > 0},
                eigenvalue=s,
                shape=shapes[:, j],
                real_solution=bool(real_solutions[j]),
            )
        )
    return ModeSet(system.params, system.condition, tuple(modes), tuple(coords), method, weights)


def coordinates_and_labels(system, inflow: int = 0):
    """Multiblade coordinates (then ``inflow`` Peters-He states) and the labels (CONVENTIONS)."""
    coords = mbc.coordinates(system.n_blades, system.model.dof_kinds, _body_names(system))
    labels = mode_labels(system.n_blades, system.model.dof_kinds, _body_names(system))
    if inflow:
        coords += [mbc.MultibladeCoordinate("inflow", "inflow")] * inflow
        labels.append("inflow")
    return coords, labels


def _body_names(system: RotorBodySystem) -> tuple[str, ...]:
    return tuple(_BODY_FAMILY[name] for name in system.body_names)


def _content(shape, value, coords, weights, labels, rotor_speed, normalize=True) -> np.ndarray:
    """Energy-weighted content of one eigenvector, split among the labels.

    ``normalize=False`` keeps the energies (the Floquet analysis sums them over harmonics).
    """
    share = np.zeros(len(labels))
    omega = abs(value.imag)
    energy = weights * np.abs(shape) ** 2
    if value.imag < 0:
        shape = shape.conj()
    for i, c in enumerate(coords):
        if c.kind in ("collective", "differential"):
            share[labels.index(f"{c.family} {c.kind}")] += energy[i]
        elif c.kind == "body":
            share[labels.index(BODY_LABELS[c.family])] += energy[i]
        elif c.kind == "inflow":
            share[labels.index("inflow")] += energy[i]
        elif c.kind == "cos":
            a, b = shape[i], shape[i + 1]  # the sin partner follows its cos
            pair = energy[i] + energy[i + 1]
            forward = abs(a + 1j * b) ** 2
            backward = abs(np.conj(a) + 1j * np.conj(b)) ** 2
            total = forward + backward
            prefix = c.family if c.harmonic == 1 else f"{c.family} cyclic{c.harmonic}"
            regressive = labels.index(f"{prefix} regressive")
            progressive = labels.index(f"{prefix} progressive")
            f_share = forward / total if total > 0 else 0.0
            forward_label = progressive if omega > c.harmonic * rotor_speed else regressive
            share[forward_label] += pair * f_share
            share[regressive] += pair * (1.0 - f_share)
    total = share.sum()
    return share / total if normalize and total > 0 else share


def _assign(content: np.ndarray, labels: list[str], real: np.ndarray) -> list[str]:
    """One label per eigenvalue pair, maximising the total content (Hungarian algorithm).

    An undamped coalescence (flutter) gives two eigenvalues with the same frequency, opposite
    real parts and identical content, which no content measure can tell apart; a damped one
    gives two eigenvalues both dominated by the rotor label. By convention the rotor label then
    goes to the less stable one (ground resonance is reported as an instability of the lag
    regressive mode, as in the paper).
    """
    order = np.argsort(-real, kind="stable")  # ties resolve toward the least stable first
    rows, cols = linear_sum_assignment(-content[order])
    out = [labels[int(np.argmax(content[j]))] for j in range(content.shape[0])]
    for r, c in zip(rows, cols, strict=True):
        out[order[r]] = labels[c]
    # Two eigenvalues dominated by the same rotor label (a coalescence: undamped, with
    # identical content, or damped, with the rotor content largest in both): the rotor label
    # goes to the less stable one, as the paper reports ground resonance.
    is_body = [label in BODY_LABELS.values() for label in out]
    margin = 1e-9 * max(1.0, float(np.abs(real).max()))  # round-off of undamped real parts
    for i in range(len(out)):
        for j in range(len(out)):
            if not (is_body[i] and not is_body[j]) or real[i] <= real[j] + margin:
                continue
            twins = np.abs(content[i] - content[j]).max() < 1e-6
            shared = labels[int(np.argmax(content[i]))] == out[j]
            if twins or shared:
                out[i], out[j] = out[j], out[i]
                is_body[i], is_body[j] = is_body[j], is_body[i]
    return out
