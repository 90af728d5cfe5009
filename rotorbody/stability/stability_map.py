"""Stability maps over two parameters, batched: the least stable real part at every grid point.

For an isotropic rotor (Nb >= 3, or the clamped condition) the multiblade equations about the
zero state are time-invariant (:mod:`rotorbody.stability.modes`), so each grid point's stability is
the largest real part of one eigenvalue problem. All points are linearised in one batched call
(:meth:`rotorbody.model.system.RotorBodySystem.linearize_many`), transformed to multiblade
coordinates together and solved by one batched ``numpy.linalg.eigvals``. No labels are
assigned (that is :func:`rotorbody.analysis.in_vacuo_modes`'s job): a map answers "stable or
not, and by how much".
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from rotorbody.model import mbc
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.system import LinearSystem, RotorBodySystem, first_order, require_vacuum
from rotorbody.stability.modes import PeriodicSystemError

__all__ = ["StabilityMap", "stability_map"]


@dataclass(frozen=True)
class StabilityMap:
    """Largest real part of the characteristic exponents over a grid (per rev, > 0 unstable).

    Parameters
    ----------
    base : RotorBodyParameters
        Everything not swept.
    condition : str
        The body's condition.
    x_name, y_name : str
        The swept parameters.
    x, y : ndarray
        Their values.
    max_real : ndarray, (y.size, x.size)
        ``max_real[i, j]`` belongs to ``y[i]`` and ``x[j]``.

    Examples
    --------
    :func:`stability_map` makes one; its :attr:`unstable` points grow (Re s above 1e-9):

    >>> import numpy as np
    >>> from rotorbody import RotorBodyParameters
    >>> from rotorbody.stability.stability_map import StabilityMap
    >>> grid = StabilityMap(RotorBodyParameters(lock_number=0.0), "ground",
    ...                     "interblade_stiffness", np.array([0.0, 0.3]),
    ...                     "lag_frequency", np.array([0.3]), np.array([[0.047, -0.001]]))
    >>> grid.unstable
    array([[ True, False]])
    """

    base: RotorBodyParameters
    condition: str
    x_name: str
    x: np.ndarray
    y_name: str
    y: np.ndarray
    max_real: np.ndarray

    @property
    def unstable(self) -> np.ndarray:
        """True where some mode grows (real part above 1e-9 per rev: undamped modes sit at 0)."""
        return self.max_real > 1e-9


def stability_map(
    base: RotorBodyParameters,
    x_name: str,
    x: Sequence[float] | np.ndarray,
    y_name: str,
    y: Sequence[float] | np.ndarray,
    condition: str = "ground",
) -> StabilityMap:
    """The stability of ``base`` with two parameters swept over a grid (MBC, batched).

    Parameters
    ----------
    base : RotorBodyParameters
        Everything not swept; isotropic, ``lock_number = 0`` (in vacuo).
    x_name, y_name : str
        Parameter names (e.g. ``"interblade_stiffness"``, ``"lag_frequency"``).
    x, y : sequence of float
        Their values.
    condition : {"clamped", "ground", "hub"}
        The body's condition.

    Returns
    -------
    StabilityMap
        The largest real part at every grid point.

    Examples
    --------
    Ground resonance of a soft-inplane rotor, removed by stiffer interblade elements:

    >>> from rotorbody import RotorBodyParameters
    >>> from rotorbody.stability.stability_map import stability_map
    >>> base = RotorBodyParameters(lock_number=0.0, lag_damping=0.02, pitch_damping=0.05,
    ...                            roll_damping=0.05)
    >>> found = stability_map(base, "interblade_stiffness", [0.0, 0.3, 0.6],
    ...                       "lag_frequency", [0.3, 0.5])
    >>> found.unstable
    array([[ True,  True, False],
           [False, False, False]])
    """
    require_vacuum(base, "the in-vacuo stability map")
    system = RotorBodySystem(base, condition)
    if condition != "clamped" and base.n_blades < 3:
        raise PeriodicSystemError(
            f"n_blades={base.n_blades} with body motion has periodic multiblade equations: "
            "a stability map needs n_blades >= 3 (valid) or Floquet point by point"
        )
    xs, ys = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    points = [base.replace(**{x_name: float(a), y_name: float(b)}) for b in ys for a in xs]
    max_real = max_real_many(system, points).reshape(ys.size, xs.size)
    return StabilityMap(base, condition, x_name, xs, y_name, ys, max_real)


def max_real_many(system: RotorBodySystem, points: Sequence[RotorBodyParameters]) -> np.ndarray:
    """The largest real part of the in-vacuo exponents (per rev) of many isotropic parameter
    sets with ``system``'s structure (its Nb, blade model and condition; ``lock_number = 0``),
    from one batched linearisation (:meth:`RotorBodySystem.linearize_many`), multiblade
    transformation and eigenvalue solve (the body condition needs Nb >= 3)."""
    lin = system.linearize_many(points)
    speeds = np.array([p.rotor_speed for p in points])[:, None, None]
    psi = system.azimuths(0.0)
    kinds, n_body = system.model.dof_kinds, system.body_dofs
    t0 = mbc.transformation(psi, kinds, n_body, 0)
    t1 = speeds * mbc.transformation(psi, kinds, n_body, 1)
    t2 = speeds**2 * mbc.transformation(psi, kinds, n_body, 2)
    inverse = mbc.inverse_transformation(psi, kinds, n_body)
    m, c, k = lin.mass, lin.damping, lin.stiffness
    fixed = LinearSystem(
        mass=inverse @ m @ t0,
        damping=inverse @ (2.0 * m @ t1 + c @ t0),
        stiffness=inverse @ (m @ t2 + c @ t1 + k @ t0),
    )
    exponents = np.linalg.eigvals(first_order(fixed))
    return exponents.real.max(axis=-1)


def stability_boundaries(
    margin: Callable[[float], float], grid: Sequence[float] | np.ndarray, xtol: float = 1e-6
) -> np.ndarray:
    """Where the stability margin changes sign along one parameter, by root finding.

    ``margin(x)``: the largest real part at ``x`` (> 0 unstable), continuous in x. Every sign
    change between neighbours of ``grid`` is refined by Brent's method (scipy's ``brentq``)
    to ``xtol``, so a boundary does not depend on the grid's spacing, only on it resolving
    each band. Returns the boundaries, ascending.
    """
    from scipy.optimize import brentq

    points = np.asarray(grid, dtype=float)
    values = np.array([margin(float(x)) for x in points])
    edges = []
    for k in np.flatnonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0):
        edges.append(brentq(margin, points[k], points[k + 1], xtol=xtol))
    return np.array(edges)
