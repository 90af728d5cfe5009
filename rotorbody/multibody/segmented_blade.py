"""The segment chain of an elastic blade in Exudyn: rigid segments joined by bending springs.

N rigid uniform segments of length d = L / N (their own mass, centre and inertia m d, d/2,
m d^3 / 12) in an Exudyn ``ObjectKinematicTree``; each joint is a lag joint (about the shaft,
z) followed by a flap joint (about the lead axis), with rotational springs of the bending
stiffness: EI / d between segments and 2 EI / d at the root (the half segment of the clamped
end; a rigid-finite-element or Hencky chain, converging to the Euler-Bernoulli beam as
1/N^2). A root hinge with springs K_beta, K_xi adds its flexibility in series with the
root's. :func:`rotorbody.multibody.tree.build_tree` adds one chain per blade; the analyses of the
chains are in :mod:`rotorbody.multibody.flexible_blade`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rotorbody.multibody.exudyn_api import exu
from rotorbody.multibody.scales import Scales


@dataclass(frozen=True)
class SegmentedBlade:
    """A blade's data for the segment chain, nondimensional (docs/conventions.md).

    ``flap_stiffness``, ``lag_stiffness``: EI* = EI / (I_b Omega^2 R) (uniform blade);
    ``root_flap_spring``, ``root_lag_spring``: K / (I_b Omega^2) of a root hinge, None for a
    clamped root. The mass is uniform with I_b = int_0^L m r^2 dr (the normalisation).
    """

    flap_stiffness: float
    lag_stiffness: float
    root_flap_spring: float | None = None
    root_lag_spring: float | None = None

    def __post_init__(self) -> None:
        for name in ("flap_stiffness", "lag_stiffness"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"SegmentedBlade.{name}={value!r}: valid range is > 0")
        for name in ("root_flap_spring", "root_lag_spring"):
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"SegmentedBlade.{name}={value!r}: valid is None or > 0")


def add_chain(add, hub: int, turn: np.ndarray, params, scales: Scales, blade, segments: int):
    """Add one blade's segment chain to a kinematic tree under construction (``add`` as in
    :func:`rotorbody.multibody.tree.build_tree`), its root at the hub radius along ``turn``'s x
    axis.

    Returns the root lag and flap links, the interblade pin (link, distance along its x, m)
    and every flap link (to tell flap from lag motion in a mode).
    """
    if not isinstance(segments, int) or segments < 2:
        raise ValueError(f"segments={segments!r}: valid is an integer >= 2")
    radius, inertia, moment = scales.radius, scales.flap_inertia, scales.moment
    e = params.hinge_offset
    length = (1.0 - e) * radius
    d = length / segments
    m = inertia / (length**3 / 3.0) * d  # uniform, I_b = m L^3 / 3
    flap_ei = blade.flap_stiffness * moment * radius
    lag_ei = blade.lag_stiffness * moment * radius

    def series(root: float | None, bending: float) -> float:
        return bending if root is None else 1.0 / (1.0 / (root * moment) + 1.0 / bending)

    inertia_com = np.diag([0.0, m * d**2 / 12.0, m * d**2 / 12.0])
    parent, rotation, offset = hub, turn, turn @ np.array([e * radius, 0.0, 0.0])
    h = params.interblade_attachment * radius
    flaps, pin = [], None
    for j in range(segments):
        root = j == 0
        k_lag = series(blade.root_lag_spring, 2.0 * lag_ei / d) if root else lag_ei / d
        k_flap = series(blade.root_flap_spring, 2.0 * flap_ei / d) if root else flap_ei / d
        lag = add(exu.JointType.RevoluteZ, parent, rotation, offset, k_lag)
        flap = add(
            exu.JointType.RevoluteY,
            lag,
            np.eye(3),
            [0, 0, 0],
            k_flap,
            mass=m,
            com=[d / 2.0, 0.0, 0.0],
            inertia_com=inertia_com,
        )
        if root:
            root_lag, root_flap = lag, flap
        if pin is None and (h <= (j + 1) * d or j == segments - 1):
            pin = (flap, h - j * d)
        flaps.append(flap)
        parent, rotation, offset = flap, np.eye(3), [d, 0.0, 0.0]
    return root_lag, root_flap, pin, flaps
