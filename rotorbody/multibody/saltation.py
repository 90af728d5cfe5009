"""The multibody route's reverse-flow saltation: where a section's U_T crosses zero along the
trimmed revolution, from Exudyn's own equations.

Where U_T changes sign a section's lead force jumps (the shared sectional aerodynamics,
:func:`rotorbody.aero.strip_theory.sectional_force`). The Floquet analysis of
:mod:`rotorbody.multibody.floquet` linearises Exudyn's equations with each section's side held;
a perturbation also moves each crossing in time, which adds at the crossing the saltation
matrix

    S = I + (f+ - f-) grad(g)^T / (grad(g) . f- + dg/dtau)

(Aizerman & Gantmacher, "Stability of periodic motions", J. Appl. Math. Mech. 22, 1958; Leine
& Nijmeijer, *Dynamics and Bifurcations of Non-Smooth Mechanical Systems*, 2004, sec. 7.3),
with g the section's U_T and f- and f+ the first-order rates (q', q'') before and after. Here
all of it comes from the tree: U_T from its section kinematics
(:meth:`rotorbody.multibody.flight.TrajectoryLinearization.tangential_velocity`), the
accelerations from Exudyn's right-hand side and mass matrix with the section's side held on
either side (:meth:`~rotorbody.multibody.flight.TrajectoryLinearization.accelerations`), the
gradient and the time derivative by central differences, in the shared coordinates x = (q, q').
The crossings are the sign changes of U_T sampled along the revolution, each refined by
Brent's method; a section that dips into reverse flow and out between two samples is not
seen (:data:`SAMPLES` a revolution: 0.5 degree apart). It is written apart from the analytic
model's :mod:`rotorbody.stability.saltation`: the two models share the trajectory (the analytic
trim's) and the sectional aerodynamics, not the crossings or their matrices.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from rotorbody.multibody.flight import TrajectoryLinearization

__all__ = ["MultibodyJumps", "reverse_flow_jumps"]

SAMPLES = 720  # U_T's samples a revolution, where its sign changes are looked for
STEP = 1e-7  # the central differences' step, in each shared coordinate and in tau
GRAZING = 1e-6  # dU_T/dtau at a crossing below this of its largest on the orbit: refused


@dataclass(frozen=True)
class MultibodyJumps:
    """The reverse-flow crossings of a trimmed revolution in the multibody model.

    Parameters
    ----------
    times : ndarray, (K,)
        Each crossing's time tau = Omega t, increasing in [0, 2 pi / Omega_R] (a crossing at
        the revolution's end, where U_T rounds to the other side of zero than at its start,
        is the last).
    sections : ndarray of int, (K, 2)
        Its blade and quadrature point.
    modes : ndarray, (K + 1, Nb, P)
        Each segment's sides held, +1 or -1: before the first crossing, then after each.
    matrices : ndarray, (K, 2n, 2n)
        Each crossing's saltation matrix in the shared coordinates x = (q, q').

    Examples
    --------
    A revolution without reverse flow has no crossings, and one segment:

    >>> import numpy as np
    >>> from rotorbody.multibody.saltation import MultibodyJumps
    >>> modes, matrices = np.ones((1, 3, 8)), np.empty((0, 16, 16))
    >>> none = MultibodyJumps(np.empty(0), np.empty((0, 2), int), modes, matrices)
    >>> none.times.size, none.modes.shape
    (0, (1, 3, 8))
    """

    times: np.ndarray
    sections: np.ndarray
    modes: np.ndarray
    matrices: np.ndarray


def reverse_flow_jumps(
    linearization: TrajectoryLinearization, samples: int = SAMPLES
) -> MultibodyJumps:
    """The crossings of U_T = 0 along the linearisation's trajectory and their saltation
    matrices (module docstring).

    Parameters
    ----------
    linearization : TrajectoryLinearization
        The tree with aerodynamics about the trimmed revolution
        (:class:`rotorbody.multibody.flight.TrajectoryLinearization`).
    samples : int
        U_T's samples over the revolution (at least 8).

    Returns
    -------
    MultibodyJumps

    Raises
    ------
    ValueError
        A crossing where the trajectory only grazes U_T = 0 (:data:`GRAZING`), a section
        whose sides at the revolution's start and end differ (an odd number of crossings: one
        at the start itself, or one not found), or a bad ``samples``.

    Examples
    --------
    About the propulsive trim at mu = 0.2 (3 blades): two crossings a revolution for each blade's
    quadrature points inside the reverse-flow circle (r < mu: 0.020 and 0.102), 12 in all:

    >>> import rotorbody as rb
    >>> from rotorbody.compare import flight_linearization
    >>> from rotorbody.multibody.saltation import reverse_flow_jumps
    >>> p = rb.RotorBodyParameters(advance_ratio=0.2)
    >>> trim = rb.analysis.trim(p, "air", ordering="exact", inflow="uniform")
    >>> jumps = reverse_flow_jumps(flight_linearization(trim))
    >>> jumps.times.size, jumps.matrices.shape
    (12, (12, 16, 16))
    """
    if int(samples) != samples or samples < 8:
        raise ValueError(f"samples={samples!r} is invalid: valid range is an integer >= 8")
    period = 2.0 * math.pi / linearization.params.rotor_speed
    taus = period * np.arange(samples + 1) / samples  # the end too: the roots search there
    u_t = np.array([linearization.tangential_velocity(t) for t in taus])
    sides = np.where(u_t >= 0.0, 1.0, -1.0)
    found = []
    for blade, point in np.ndindex(*u_t.shape[1:]):
        side = sides[:, blade, point]
        changes = np.flatnonzero(side[:-1] != side[1:])
        for k in changes:

            def g(t, b=blade, p=point):
                return float(linearization.tangential_velocity(t)[b, p])

            # (a simple root takes about 10 iterations; a grazing one, 100 or more)
            root = brentq(g, taus[k], taus[k + 1], xtol=1e-13, maxiter=400)
            found.append((root, blade, point))
        if changes.size % 2:
            raise ValueError(
                f"blade {blade + 1}'s section {point + 1} crosses the reverse-flow boundary an "
                f"odd number of times on {samples} samples (its U_T at the revolution's end is "
                "on the other side of zero than at its start): move the advance ratio or the "
                "trim off the section's radius"
            )
    found.sort()
    modes = [sides[0]]
    for _, blade, point in found:
        after = modes[-1].copy()
        after[blade, point] *= -1.0
        modes.append(after)
    rates = np.abs(np.diff(u_t, axis=0)).max(axis=0) / (taus[1] - taus[0])  # (Nb, P)
    matrices = [
        _saltation(linearization, time, (blade, point), modes[k], modes[k + 1], rates[blade, point])
        for k, (time, blade, point) in enumerate(found)
    ]
    n = 2 * linearization.to_tree.shape[1]
    return MultibodyJumps(
        np.array([f[0] for f in found]),
        np.array([f[1:] for f in found], dtype=int).reshape(-1, 2),
        np.array(modes),
        np.array(matrices).reshape(-1, n, n),
    )


def _saltation(linearization, tau, section, before, after, typical) -> np.ndarray:
    """S at the crossing of ``section`` at tau, from the sides ``before`` to ``after``;
    ``typical``: the section's largest dU_T/dtau on the orbit (a crossing slower than
    :data:`GRAZING` of it is a grazing, refused)."""
    q, qd, _ = (np.asarray(v, dtype=float) for v in linearization.state(tau))
    n = q.size
    x = np.concatenate([q, qd])

    def g(y, t=tau):
        return float(linearization.tangential_velocity(t, y[:n], y[n:])[section])

    def rate(sign):
        return np.concatenate([qd, linearization.accelerations(tau, q, qd, sign)])

    eye = np.eye(2 * n)
    gradient = np.array([(g(x + STEP * e) - g(x - STEP * e)) / (2 * STEP) for e in eye])
    time_derivative = (g(x, tau + STEP) - g(x, tau - STEP)) / (2 * STEP)
    rate_before = rate(before)
    jump = rate(after) - rate_before
    crossing = float(gradient @ rate_before + time_derivative)
    if not abs(crossing) > GRAZING * typical:
        raise ValueError(
            f"at tau = {tau:.6g} blade {section[0] + 1}'s section {section[1] + 1} only grazes "
            f"the reverse-flow boundary (dU_T/dtau = {crossing:.3g}, up to {typical:.3g} on "
            "the orbit): no saltation matrix exists there; move the advance ratio off the "
            "section's radius"
        )
    return eye + np.outer(jump, gradient) / crossing
