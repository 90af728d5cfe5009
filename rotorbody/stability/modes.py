"""In-vacuo modes about the zero state in multiblade coordinates, labelled per docs/conventions.md.

Linearise the rotating-coordinate equations ``M q'' + C q' + K q = 0`` about the zero state,
substitute ``q = T(psi) y`` (:mod:`rotorbody.model.mbc`)::

    M T y'' + (2 M T' + C T) y' + (M T'' + C T' + K T) y = 0,   T' = dT/dtau = Omega_R dT/dpsi

and premultiply by T^-1. For an isotropic rotor (Nb >= 3) the result does not depend on the
azimuth; this is checked at a second azimuth and a periodic system is refused (its modes need
the Floquet analysis of the stability engine). The eigenvalues s of the first-order form are
the characteristic exponents per rev: ``real = Re s`` (> 0 unstable) and the fixed-frame
``frequency = |Im s|``, one entry per conjugate pair.

Labels: by the modes' content, their participation factors in the multiblade coordinates,
each root named after its dominant content (:mod:`rotorbody.stability.labels`, docs/conventions.md,
How a root is named).

A blade model with several coordinates of a kind (an elastic blade's hinge rotation and
bending modes, coupled through the mass) is labelled in the isolated rotating blade's normal
modes instead (:class:`BladeModeBasis`): ``flap`` is the blade's lowest flap mode, ``flap 2``
its second, and a mode's content is measured in those, not in coordinates that share the
motion (the hinge and the first bending coordinate of a hinged blade move together).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from scipy.linalg import eig
from scipy.optimize import linear_sum_assignment

from rotorbody.model import mbc
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.system import RotorBodySystem
from rotorbody.stability import labels as labelling
from rotorbody.trim.state import Trim

if TYPE_CHECKING:
    import xarray as xr


__all__ = ["Mode", "ModeSet"]

_INVARIANCE_TOLERANCE = 1e-9


class PeriodicSystemError(ValueError):
    """The multiblade system still depends on azimuth (Nb = 2 with body motion, anisotropy)."""


@dataclass(frozen=True)
class Mode:
    """One eigenvalue pair of the linearised system.

    Parameters
    ----------
    label : str
        Mode name (docs/conventions.md, Mode names), e.g. ``"lag regressive"``.
    frequency : float
        Fixed-frame frequency ``|Im s|``, per rev.
    real : float
        Re s, per rev (> 0 unstable); the paper's damping of the mode is -Re s.
    damping_ratio : float
        -Re s / ``|s|``.
    content : dict
        Content by label (participation factors, the cyclic pairs split by whirl:
        :mod:`rotorbody.stability.labels`), fractions summing to 1.
    eigenvalue : complex
        s with Im s >= 0.
    shape : ndarray
        Eigenvector in multiblade coordinates (order of :func:`rotorbody.model.mbc.coordinates`).
    real_solution : bool
        The exponent alone describes a real solution (a real MBC eigenvalue, or a real Floquet
        multiplier: an overdamped mode, or a frequency locked to a multiple of Omega_R / 2);
        otherwise it and its conjugate form one oscillating mode.

    Examples
    --------
    >>> import rotorbody as rb
    >>> clamped = rb.in_vacuo_modes(rb.RotorBodyParameters(lock_number=0.0), "clamped")
    >>> mode = clamped["lag regressive"]
    >>> round(mode.frequency, 4), mode.dominant  # 1 - omega_xi0 in the fixed frame
    (0.65, 'lag regressive')
    """

    label: str
    frequency: float
    real: float
    damping_ratio: float
    content: dict[str, float]
    eigenvalue: complex
    shape: np.ndarray = field(repr=False)
    real_solution: bool = False

    @property
    def dominant(self) -> str:
        """The label of the largest content (the label itself except where two modes share
        one dominant content: :mod:`rotorbody.stability.labels`)."""
        return max(self.content, key=self.content.__getitem__) if self.content else self.label

    @property
    def label_agrees(self) -> bool:
        """The label agrees with the content: its share (a twin's, ``(overdamped)``, ``(2)``
        or ``(neutral)``, is its label's) is at least :data:`rotorbody.stability.labels.AGREEMENT`
        of the dominant content's (:func:`rotorbody.stability.labels.agrees`)."""
        if not self.content:
            return True
        own = self.content.get(labelling.plain(self.label), 0.0)
        return own >= labelling.AGREEMENT * max(self.content.values())

    @property
    def neutral(self) -> bool:
        """A neutral root: the free body's attitude, s = 0 (:mod:`rotorbody.stability.labels`, rule
        1); no body damping."""
        return self.label.endswith(labelling.NEUTRAL)

    def to_dict(self) -> dict:
        """The mode in plain JSON types (what ``rotorbody modes --json`` prints of it).

        Returns
        -------
        dict
            The label, frequency, real part, damping ratio, content, dominant content and whether
            the label agrees with it.
        """
        return {
            "label": self.label,
            "frequency": self.frequency,
            "real": self.real,
            "damping_ratio": self.damping_ratio,
            "content": dict(self.content),
            "dominant": self.dominant,
            "label_agrees": self.label_agrees,
        }


@dataclass(frozen=True)
class ModeSet:
    """The labelled modes of one configuration and condition.

    Index it by label (``modes["lag regressive"]``); :attr:`labels` lists them.

    Parameters
    ----------
    parameters : RotorBodyParameters
        The configuration.
    condition : {"clamped", "ground", "air", "hub"}
        The body's condition.
    modes : tuple of Mode
        One per label (a label given twice is refused).
    coordinates : tuple of MultibladeCoordinate
        The multiblade coordinates of the modes' shapes.
    method : {"mbc", "floquet"}
        How the modes were found.
    weights : ndarray, optional
        The kinetic-energy weight of each coordinate: it splits a cyclic pair's content by
        whirl, and measures the content where participation factors are not available
        (docs/conventions.md, Mode names).
    trim : Trim, optional
        The trim the modes are about (None in vacuo): a neighbouring point's start
        (``rotorbody.analysis.modes(..., start=)``, continuation along a sweep or over a grid).

    Examples
    --------
    >>> import rotorbody as rb
    >>> params = rb.RotorBodyParameters(lock_number=0.0, interblade_stiffness=0.3)
    >>> found = rb.modes(params, "ground")
    >>> found.labels[3:6]
    ('lag collective', 'lag regressive', 'lag progressive')
    >>> round(found["lag regressive"].frequency, 4), found.method
    (0.5749, 'mbc')
    >>> found.to_xarray()["frequency"].dims
    ('mode',)
    """

    parameters: RotorBodyParameters
    condition: str
    modes: tuple[Mode, ...]
    coordinates: tuple[mbc.MultibladeCoordinate, ...] = field(repr=False)
    method: str = "mbc"
    weights: np.ndarray | None = field(default=None, repr=False)  # energy weight per coordinate
    trim: Trim | None = field(default=None, repr=False, compare=False)
    """The trim the modes are about (None in vacuo): a neighbouring point's start
    (``rotorbody.analysis.modes(..., start=)``, continuation along a sweep or over a grid)."""

    def __post_init__(self) -> None:
        seen = [mode.label for mode in self.modes]
        repeated = sorted({label for label in seen if seen.count(label) > 1})
        if repeated:  # the labeller's contract (rotorbody.stability.labels): one mode per label
            raise ValueError(f"labels given to more than one mode: {', '.join(repeated)}")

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

    def least_stable(self, *labels: str) -> float:
        """The largest Re s of the modes with some labels or their twins, neutral roots left out.

        The twins are ``lag regressive (2)``...: the ground-resonance root is
        ``least_stable("lag regressive", "body pitch", "body roll")``, whichever of the coalesced
        modes carries the lag label (:mod:`rotorbody.stability.labels`, rule 4).

        Parameters
        ----------
        *labels : str
            The labels.

        Returns
        -------
        float
            Re s, per rev (> 0 unstable).

        Raises
        ------
        KeyError
            No mode has any of the labels.
        """
        values = [
            m.real for m in self.modes if labelling.plain(m.label) in labels and not m.neutral
        ]
        if not values:
            raise KeyError(f"no mode labelled {', '.join(labels)}: have {', '.join(self.labels)}")
        return max(values)

    def to_dict(self) -> dict:
        """What ``rotorbody modes --json`` prints.

        Returns
        -------
        dict
            The parameters, condition, method and each mode's :meth:`Mode.to_dict`.
        """
        return {
            "parameters": self.parameters.as_dict(),
            "condition": self.condition,
            "method": self.method,
            "modes": [m.to_dict() for m in self.modes],
        }

    def to_xarray(self) -> xr.Dataset:
        """The modes as an ``xarray.Dataset`` with a ``mode`` dimension (the labels).

        Returns
        -------
        xarray.Dataset
            Frequency, real part, damping ratio, the content by label (``mode`` x ``label``) and
            the eigenvectors in multiblade coordinates (real and imaginary parts, ``mode`` x
            ``coordinate``; NetCDF holds no complex numbers); units and descriptions in attrs, the
            parameters as JSON. Round-trips through NetCDF.
        """
        import json

        import xarray as xr

        labels = list(self.labels)
        content_labels = sorted({k for m in self.modes for k in m.content})
        content = np.array([[m.content.get(k, 0.0) for k in content_labels] for m in self.modes])
        names = [c.name for c in self.coordinates]
        shapes = np.array([m.shape for m in self.modes]).reshape(len(self.modes), -1)
        if shapes.shape[1] != len(names):
            names = [f"y{i}" for i in range(shapes.shape[1])]
        return xr.Dataset(
            {
                "frequency": (
                    "mode",
                    [m.frequency for m in self.modes],
                    {"units": "per rev", "description": "fixed-frame |Im s|"},
                ),
                "real_part": (
                    "mode",
                    [m.real for m in self.modes],
                    {"units": "per rev", "description": "Re s, > 0 unstable"},
                ),
                "damping_ratio": (
                    "mode",
                    [m.damping_ratio for m in self.modes],
                    {"units": "1", "description": "-Re s / |s|"},
                ),
                "real_solution": (
                    "mode",
                    np.array([m.real_solution for m in self.modes], int),
                    {"description": "1: the exponent alone is a real solution"},
                ),
                "content": (
                    ("mode", "label"),
                    content,
                    {"units": "1", "description": "content by label (participation share)"},
                ),
                "shape_real": (("mode", "coordinate"), shapes.real),
                "shape_imag": (("mode", "coordinate"), shapes.imag),
            },
            coords={"mode": labels, "label": content_labels, "coordinate": names},
            attrs={
                "parameters": json.dumps(self.parameters.as_dict()),
                "condition": self.condition,
                "method": self.method,
            },
        )


@dataclass(frozen=True)
class BladeModeBasis:
    """The isolated blade's normal modes as the coordinates in which content is measured.

    ``shapes`` (nd, nd): column d is the rotating isolated blade's mode that names family d
    (the blade's coordinates of a kind get that kind's modes, ascending in frequency);
    ``frequencies`` their rotating frequencies, per rev. In multiblade coordinates (family-
    major, :func:`rotorbody.model.mbc.coordinates`) eta = (Phi^-1 kron I_Nb) y on the blade part.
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

    def transform_states(self, right: np.ndarray, left: np.ndarray, n: int):
        """Right (columns, axis -2 the states) and left (rows) eigenvectors of a first-order
        system (stacks of them along leading axes) in
        (y, y', extra states) with the blade part of y and y' in the modal coordinates
        eta = (Phi^-1 kron I) y (the left ones by Phi kron I): ``left @ right`` unchanged."""
        nd, nb = self.shapes.shape[0], self.n_blades
        blade = nd * nb
        inverse = np.kron(np.linalg.inv(self.shapes), np.eye(nb))
        forward = np.kron(self.shapes, np.eye(nb))
        right, left = np.array(right, dtype=complex), np.array(left, dtype=complex)
        for start in (0, n):
            rows = slice(start, start + blade)
            right[..., rows, :] = inverse @ right[..., rows, :]
            left[..., rows] = left[..., rows] @ forward
        return right, left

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


def multiblade_system(system: RotorBodySystem, tau=0.0):
    """(M, C, K) in multiblade coordinates at time(s) tau, premultiplied by T^-1, and T^T M T.

    ``tau`` may be an array: every output then has a leading time axis.
    """
    tau = np.asarray(tau, dtype=float)
    lin = system.linearize(tau)
    transform = mbc.SecondOrderTransform.at(
        system.azimuths(tau), system.model.dof_kinds, system.body_dofs, system.params.rotor_speed
    )
    return (
        *transform.matrices(lin.mass, lin.damping, lin.stiffness),
        transform.energy_weights(lin.mass),
    )


def system_layout(system: RotorBodySystem, inflow: int | Sequence[str] = 0):
    """The multiblade coordinates and labels of an assembled system (:func:`labels.layout`)."""
    return labelling.layout(system.n_blades, system.model.dof_kinds, system.body_names, inflow)


def upper_eigenpairs(state: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eigenvalues with Im s >= 0 (one per conjugate pair), their right eigenvectors (columns)
    and their left eigenvectors (rows, ``left @ right = I``)."""
    values, vectors = np.linalg.eig(state)
    left = np.linalg.inv(vectors)
    keep = values.imag >= -1e-10 * np.maximum(1.0, np.abs(values))
    return values[keep], vectors[:, keep], left[keep]


def participations(system: RotorBodySystem, right, left, extra: int = 0, basis=None) -> np.ndarray:
    """Each multiblade coordinate's participation in each mode, (..., coordinates, modes)
    (:func:`rotorbody.stability.labels.participation`), from the right (..., states, modes) and left
    (..., modes, states) eigenvectors of the first-order system in (y, y', extra states); the
    blade coordinates are those of the isolated blade's normal modes (``basis``,
    :meth:`BladeModeBasis.of`) where the blade model has several of a kind."""
    if basis is not None:
        right, left = basis.transform_states(right, left, system.n_dofs)
    return labelling.participation(right, left, system.n_dofs, extra)


def modal_content(
    system: RotorBodySystem, values, shapes, weights, coords, labels, participation=None
) -> np.ndarray:
    """Each mode's content by label (rows): from its participation factors
    (``participation``, (coordinates, modes): :func:`participations`), the cyclic pairs
    split by the energy of their whirls (:mod:`rotorbody.stability.labels`); without them, the
    energy-weighted content. Measured in the isolated blade's normal modes where the blade
    model has several coordinates of a kind (:class:`BladeModeBasis`)."""
    measured, measure = shapes, weights
    basis = BladeModeBasis.of(system)
    if basis is not None:
        measured, measure = basis.transform(shapes, weights)
    rotor_speed = system.params.rotor_speed
    energy = [
        labelling.content(measured[:, j], values[j], coords, measure, labels, rotor_speed)
        for j in range(values.size)
    ]
    if participation is None:
        return np.array(energy)
    return np.array(
        [
            labelling.participation_content(energy[j], participation[:, j], coords, labels)
            for j in range(values.size)
        ]
    )


def mbc_modes(system: RotorBodySystem) -> ModeSet:
    """Modes of an assembled system about its zero state (time-invariant in MBC)."""
    probe = mbc.PROBE_AZIMUTH / system.params.rotor_speed  # a generic second azimuth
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
    return state_matrix_modes(system, state, energy)


def state_matrix_modes(
    system: RotorBodySystem,
    state: np.ndarray,
    energy: np.ndarray,
    extra_weights=None,
    extra_labels: Sequence[str] | None = None,
) -> ModeSet:
    """Labelled modes of a time-invariant first-order system in multiblade coordinates
    (shared by the in-vacuo MBC modes and the modes about the hover trim).

    ``state`` is A for x = (y, y', s): the multiblade coordinates, their rates, then the extra
    states s (the inflow, labelled ``inflow``) whose energy weights are ``extra_weights``;
    ``energy`` is T^T M T (the coordinates' weights on its diagonal); ``extra_labels`` the
    extra states' labels (default: Peters-He's by their number).
    """
    n = system.n_dofs
    extra = 0 if extra_weights is None else len(extra_weights)
    values, vectors, left = upper_eigenpairs(state)
    shapes = np.concatenate([vectors[:n], vectors[2 * n :]], axis=0) if extra else vectors[:n]
    coords, labels = system_layout(system, extra if extra_labels is None else extra_labels)
    weights = np.real(np.diag(energy))
    if extra:
        weights = np.concatenate([weights, extra_weights])
    shares = participations(system, vectors, left, extra, BladeModeBasis.of(system))
    content = modal_content(system, values, shapes, weights, coords, labels, shares)
    return labelled_modes(
        system.params, system.condition, coords, labels, values, shapes, content, "mbc", weights
    )


def labelled_modes(
    params: RotorBodyParameters,
    condition: str,
    coords,
    labels: list[str],
    values,
    shapes,
    content,
    method: str,
    weights=None,
    real_solutions=None,
) -> ModeSet:
    """Assign the labels by content and build the ModeSet (every analysis's last step).

    ``coords`` and ``labels`` are the layout of :func:`rotorbody.stability.labels.layout`;
    ``values`` the characteristic exponents (Im >= 0, one per pair), ``shapes`` their multiblade
    eigenvectors (columns), ``content`` the normalised content (rows); ``real_solutions``
    flags the exponents that stand for a real solution alone (default: the real ones).
    """
    if real_solutions is None:
        real_solutions = np.abs(values.imag) <= 1e-10 * np.maximum(1.0, np.abs(values))
    label_of = labelling.assign(content, labels, values, real_solutions)
    modes = []
    rank = {label: k for k, label in enumerate(labels)}  # a twin sorts after its label
    order = [rank[labelling.plain(label)] + (label not in rank) / 2 for label in label_of]
    for j in np.argsort(order, kind="stable"):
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
    return ModeSet(params, condition, tuple(modes), tuple(coords), method, weights)
