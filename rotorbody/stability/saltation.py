"""The reverse-flow jumps of the perturbation equations about a forward-flight trim.

Where a section's U_T changes sign its lead force jumps by U_P^2 in size
(:func:`rotorbody.aero.strip_theory.sectional_force`), so the equations' right-hand side f is
discontinuous on the switching surfaces g = U_T = 0 of every blade's quadrature points. A
linearisation that holds each section's side of the boundary, A(tau) of
:func:`rotorbody.stability.perturbation.state_matrix`, is that of the smooth fields on either
side. It leaves out that a perturbation moves each crossing in time: over the shift the two
fields differ by the jump. Each crossing of the trim's revolution therefore adds its saltation
matrix (:func:`rotorbody.numerics.switching.saltation_matrix`; Aizerman & Gantmacher 1958;
Leine & Nijmeijer 2004, sec. 7.3),

    S = I + (f+ - f-) grad(g)^T / (grad(g) . f- + dg/dt),

to the transition matrix, where the state is (q, q', s) and f is
:meth:`~rotorbody.aero.aeroelastic_system.AeroelasticSystem.accelerations` with the mass-flow
parameters held at the trim's, as the perturbation equations hold them. At mu = 0.2 the 12
crossings of the three blades' two inboard Gauss points move the lag multipliers by up to
2.1e-4 and the lag regressive damping by 0.3 % (``tests/test_forward_flight_simulation.py``
checks the Floquet multipliers against the time simulation's, whose crossings are located).

The crossings are found on the trim's revolution, the trim's state interpolated
(:meth:`~rotorbody.trim.state.Trim.state_at`): U_T of every section at :data:`SAMPLES` equal
steps, each sign change refined by the Illinois method
(:func:`rotorbody.numerics.switching.bracketed_roots`), and each sampled extremum that turns
back short of zero checked for a dip across it between the samples (a parabola through it and
its neighbours). grad(g) is a complex step (the section kinematics are complex-safe, as the
aerodynamic derivatives use them), dg/dt a central difference.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rotorbody.aero.aeroelastic_system import AeroelasticSystem
from rotorbody.errors import ConvergenceError
from rotorbody.numerics.switching import bracketed_roots, mode_of, saltation_matrix
from rotorbody.trim.state import Trim, trim_flow

__all__ = ["ReverseFlowJumps", "reverse_flow_jumps"]

SAMPLES = 180
"""U_T's samples over the revolution where sign changes and dips are looked for (every two
degrees: a section that dips into reverse flow for less than about that is seen only through
the parabola's check)."""
COMPLEX_STEP = 1e-30  # grad(g)'s complex step (exact to round-off)
TIME_STEP = 1e-6  # dg/dt's central difference (error about 1e-13 of U_T's third derivative)


@dataclass(frozen=True)
class ReverseFlowJumps:
    """The crossings of the reverse-flow boundary on a trim's revolution and their saltation
    matrices (from :func:`reverse_flow_jumps`).

    Parameters
    ----------
    times : ndarray, (J,)
        The crossings' times tau, in order over [0, T).
    sections : ndarray, (J,) of int
        The section that crosses: blade b's quadrature point p is ``b * P + p``.
    entering : ndarray, (J,) of bool
        Whether the section enters reverse flow there (U_T falls through zero).
    matrices : ndarray, (J, N, N)
        The saltation matrices, for the state (q, q', s).

    Examples
    --------
    A saltation matrix is the identity but for the columns that move the crossing:

    >>> import numpy as np
    >>> import rotorbody as rb
    >>> from rotorbody.stability.saltation import reverse_flow_jumps
    >>> from rotorbody.trim.state import system_of
    >>> trim = rb.analysis.trim(rb.RotorBodyParameters(advance_ratio=0.2), "air", ordering="exact")
    >>> jumps = reverse_flow_jumps(system_of(trim), trim)
    >>> time, matrix = jumps.jumps()[0]
    >>> bool(0.0 < time < 2 * np.pi), bool(np.abs(matrix - np.eye(matrix.shape[0])).max() > 1e-7)
    (True, True)
    """

    times: np.ndarray
    sections: np.ndarray
    entering: np.ndarray
    matrices: np.ndarray

    def jumps(self) -> list[tuple[float, np.ndarray]]:
        """The (time, matrix) pairs :func:`rotorbody.numerics.floquet.step_sequence` takes.

        Returns
        -------
        list of (float, ndarray)
            One per crossing.
        """
        return [(float(t), m) for t, m in zip(self.times, self.matrices, strict=True)]


def reverse_flow_jumps(system: AeroelasticSystem, trim: Trim) -> ReverseFlowJumps:
    """The crossings of U_T = 0 on a periodic trim's revolution and their saltation matrices.

    Parameters
    ----------
    system : AeroelasticSystem
        The system the trim was computed with.
    trim : Trim
        A periodic (forward-flight) trim.

    Returns
    -------
    ReverseFlowJumps
        Empty where no section meets reverse flow (mu below the innermost quadrature point).

    Raises
    ------
    ConvergenceError
        Where a section crosses an odd number of times over the revolution (a crossing not
        found), or grazes the boundary (U_T and its rate zero together).

    Examples
    --------
    At mu = 0.2 the two inboard Gauss points of each of the three blades enter and leave
    reverse flow once a revolution:

    >>> import rotorbody as rb
    >>> from rotorbody.stability.saltation import reverse_flow_jumps
    >>> from rotorbody.trim.state import system_of
    >>> trim = rb.analysis.trim(rb.RotorBodyParameters(advance_ratio=0.2), "air", ordering="exact")
    >>> jumps = reverse_flow_jumps(system_of(trim), trim)
    >>> jumps.times.size, int(jumps.entering.sum())
    (12, 6)
    """
    period = 2.0 * math.pi / system.structure.params.rotor_speed
    flow = trim_flow(trim)  # the mass flow the perturbation equations hold
    times, sections, start_mode = _crossings(system, trim, period, flow.uniform_inflow)
    n_state = 2 * system.n_dofs + system.n_inflow
    if not times.size:
        empty = np.zeros(0)
        return ReverseFlowJumps(
            empty, empty.astype(int), empty.astype(bool), np.zeros((0, n_state, n_state))
        )
    before = np.empty((times.size, start_mode.size))
    mode = start_mode.copy()
    for j, section in enumerate(sections):
        before[j] = mode
        mode[section] = -mode[section]
    after = before.copy()
    after[np.arange(times.size), sections] *= -1.0
    matrices = _saltations(system, trim, flow, times, sections, before, after)
    entering = before[np.arange(times.size), sections] > 0
    return ReverseFlowJumps(times, sections, entering, matrices)


def _velocities(system: AeroelasticSystem, trim: Trim, tau: np.ndarray, lam: float) -> np.ndarray:
    """U_T of every section along the trim at the times tau, (k, Nb * P), at the uniform
    inflow ``lam``."""
    q, qd, _, s = trim.state_at(tau)
    return system.tangential_velocity(tau, q, qd, s, trim.controls, lam).reshape(tau.size, -1)


def _crossings(system, trim, period, lam):
    """The crossings' times and sections in time order, and every section's mode at tau = 0
    (U_T at the uniform inflow ``lam``)."""
    grid = period * np.arange(SAMPLES + 1) / SAMPLES
    g = _velocities(system, trim, grid, lam)
    g[-1] = g[0]  # the revolution's end is its start
    low, high, section = _brackets(system, trim, grid, g, lam)
    if low.size:

        def at(index, t):
            return _velocities(system, trim, t, lam)[np.arange(t.size), section[index]]

        times = bracketed_roots(at, low, high, xtol=1e-12)  # 6e-12 in tau: the A's 1e-10
    else:
        times = low
    counts = np.bincount(section, minlength=g.shape[1])
    if np.any(counts % 2):
        odd = int(np.flatnonzero(counts % 2)[0])
        raise ConvergenceError(
            f"section {odd} crosses the reverse-flow boundary {counts[odd]} times a revolution "
            f"on {SAMPLES} samples (an odd number: a crossing was not found)",
            "move the advance ratio away from a quadrature point's radius (the section grazes "
            "the reverse-flow circle)",
        )
    # a dip about tau = 0 has a root below it: wrapped, then sorted (a root at the period
    # itself stays there, the last: wrapped to 0 it would come first, its sides swapped)
    times = np.where(times < 0.0, times + period, times)
    order = np.argsort(times, kind="stable")
    return times[order], section[order], mode_of(g[0])


def _brackets(system, trim, grid, g, lam):
    """Brackets of every crossing: the sample intervals where U_T changes sign, and on either
    side of a sampled extremum whose parabola (through it and its neighbours) dips across
    zero where U_T itself does. A side is the mode's (:func:`mode_of`: U_T = 0 is the forward
    side, as the strip theory takes it)."""
    side = mode_of(g)
    j, i = np.nonzero(side[1:] != side[:-1])
    low, high, section = [grid[j]], [grid[j + 1]], [i]
    middle = g[:-1]  # one revolution's samples, periodic
    left, right = np.roll(middle, 1, axis=0), np.roll(middle, -1, axis=0)
    turning = (np.abs(middle) < np.abs(left)) & (np.abs(middle) < np.abs(right))
    turning &= (mode_of(left) == mode_of(middle)) & (mode_of(right) == mode_of(middle))
    with np.errstate(divide="ignore", invalid="ignore"):
        offset = 0.5 * (left - right) / (left - 2 * middle + right)  # samples from the middle
        vertex = middle - 0.25 * (left - right) * offset
    k, i = np.nonzero(turning & (mode_of(vertex) != mode_of(middle)) & (np.abs(offset) < 1))
    if k.size:
        step = grid[1] - grid[0]
        t = grid[k] + step * offset[k, i]
        at_vertex = _velocities(system, trim, t, lam)[np.arange(t.size), i]
        dips = mode_of(at_vertex) != mode_of(middle[k, i])
        k, i, t = k[dips], i[dips], t[dips]
        low += [grid[k] - step, t]
        high += [t, grid[k] + step]
        section += [i, i]
    return np.concatenate(low), np.concatenate(high), np.concatenate(section)


def _saltations(system, trim, flow, times, sections, before, after):
    """The saltation matrix of each crossing, (J, N, N), at the trim's state there."""
    n = system.n_dofs
    q, qd, _, s = trim.state_at(times)
    x = np.concatenate([q, qd, s], axis=1)  # (J, N)
    controls = trim.controls
    sides = (times.size, system.structure.n_blades, -1)  # the modes, per blade and point
    both = np.concatenate([before, after]).reshape(2 * times.size, *sides[1:])  # one call
    doubled = [np.tile(v, (2, 1)) for v in (q, qd, s)]
    qdd, sd = system.accelerations(np.tile(times, 2), *doubled, controls, flow, both)
    f_before, f_after = np.concatenate([doubled[1], qdd, sd], axis=1).reshape(2, times.size, -1)
    size = x.shape[1]
    moved = x[:, None, :] + 1j * COMPLEX_STEP * np.eye(size)  # (J, N, N)
    lam = flow.uniform_inflow
    u = system.tangential_velocity(
        times[:, None], moved[..., :n], moved[..., n : 2 * n], moved[..., 2 * n :], controls, lam
    ).reshape(times.size, size, -1)
    gradient = u[np.arange(times.size), :, sections].imag / COMPLEX_STEP  # (J, N)
    shifted = np.concatenate([times + TIME_STEP, times - TIME_STEP])
    u_t = system.tangential_velocity(
        shifted, np.tile(q, (2, 1)), np.tile(qd, (2, 1)), np.tile(s, (2, 1)), controls, lam
    ).reshape(2, times.size, -1)[:, np.arange(times.size), sections]
    rate = (u_t[0] - u_t[1]) / (2.0 * TIME_STEP)
    matrices = np.empty((times.size, size, size))
    for j in range(times.size):
        try:
            matrices[j] = saltation_matrix(f_before[j], f_after[j], gradient[j], rate[j])
        except ValueError as error:
            raise ConvergenceError(
                f"section {sections[j]} at tau = {times[j]:.6g}: {error}",
                "move the advance ratio away from a quadrature point's radius",
            ) from None
    return matrices
