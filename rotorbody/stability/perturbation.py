"""Perturbation equations of the rotor-body system with aerodynamics about a trim.

About a :class:`~rotorbody.trim.state.Trim` (the hover equilibrium or a periodic revolution) the
equations of :class:`~rotorbody.aero.aeroelastic_system.AeroelasticSystem` are linearised at any
times: the structure's own matrices (:meth:`rotorbody.model.system.RotorBodySystem.linearize`, at
the blades' control pitch) less the aerodynamic derivatives, by complex steps, and the inflow
equations' rows with the mass-flow parameters held at their trim values. The first-order
``A(tau)`` for ``x = (q, q', s)`` follows (:func:`state_matrix`).
"""

from __future__ import annotations

import numpy as np

from rotorbody.aero.aeroelastic_system import AeroelasticSystem
from rotorbody.model.system import LinearSystem
from rotorbody.trim.state import Trim

COMPLEX_STEP = 1e-30  # the aerodynamic derivatives' complex step (exact to round-off)


def linearize(
    system: AeroelasticSystem, trim: Trim, tau
) -> tuple[LinearSystem, np.ndarray, np.ndarray]:
    """Perturbation equations about a trim (hover or periodic) at times tau (array of k).

    Returns the second-order structural-aerodynamic matrices (M, C - dQ/dq', K - dQ/dq)
    (k, n, n), the coupling of the inflow states into the structure ``-dQ/ds`` (k, n, S)
    and the inflow rows (dR_in/dq, dR_in/dq', dR_in/ds) stacked as (k, S, 2n + S), the
    mass-flow parameters held at their trim values. The aerodynamic derivatives are
    complex steps (:mod:`analytic.linearize_aero`, arranged so that the costly parts run
    on few perturbations).
    """
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    n, ns = system.n_dofs, system.n_inflow
    state = trim.state_at(tau)  # once, for both parts
    flow = system.mass_flow(trim.thrust_coefficient, trim.disk_inflow)
    q0, qd0, qdd0, _ = state
    pitch = system.structural_pitch(tau, trim.controls)
    structural = system.structure.linearize(tau, q0, qd0, qdd0, pitch)
    jac, tau_c, tau_s = aerodynamic_jacobians(system, trim, tau, state, flow)
    lin = LinearSystem(
        structural.mass,
        structural.damping - jac[..., n : 2 * n],
        structural.stiffness - jac[..., :n],
    )
    coupling = -jac[..., 2 * n :]
    count = 2 * n + ns
    if ns:  # the inflow equations are linear in the states and the pressure coefficients
        d_states = np.zeros((tau.size, count, ns))
        d_states[:, 2 * n :] = np.eye(ns)
        r_in = system.inflow_residual(np.zeros_like(d_states), d_states, tau_c, tau_s, flow)
        inflow_rows = np.swapaxes(r_in, -1, -2)  # (k, S, 2n + S)
    else:
        inflow_rows = np.zeros((tau.size, 0, count))
    return lin, coupling, inflow_rows


def state_matrix(system: AeroelasticSystem, trim: Trim, tau) -> np.ndarray:
    """First-order A(tau) for x = (q, q', s) about the trim, (k, 2n + S, 2n + S)."""
    lin, coupling, inflow_rows = linearize(system, trim, tau)
    n, ns = system.n_dofs, system.n_inflow
    k = lin.mass.shape[0]
    a = np.zeros((k, 2 * n + ns, 2 * n + ns))
    a[:, :n, n : 2 * n] = np.eye(n)
    rhs = np.concatenate([lin.stiffness, lin.damping, coupling], axis=-1)
    a[:, n : 2 * n, :] = -np.linalg.solve(lin.mass, rhs)
    if ns:
        a[:, 2 * n :, :] = -np.linalg.solve(system.inflow_mass(), inflow_rows)
    return a


def aerodynamic_jacobians(system: AeroelasticSystem, trim: Trim, tau, state=None, flow=None):
    """The aerodynamic derivatives about a trim at the times tau (k,), by complex steps:
    ``(jac, tau_c, tau_s)``, jac (k, n, 2n + S) = dQ/d(q, q', s) and the pressure
    coefficients' derivatives (k, 2n + S, S_c), (k, 2n + S, S_s).

    Arranged so that the costly parts run on few perturbations:

    * a blade's loads depend on its own coordinates only (the blades couple through the body
      and the inflow), so one perturbation moves coordinate d of every blade at once and each
      blade's response is read apart ("colouring": Curtis, Powell & Reid, IMA J. Appl. Math.
      13, 1974); with the body's, nd + n_body perturbations of q;
    * the section velocity is linear in q' (its coefficients are the partial velocities), and
      q' and the inflow states leave the section axes alone: their perturbations reuse the
      kinematics of the trim state, only the section kinematics of the q perturbations are
      evaluated.

    ``state`` (``trim.state_at(tau)``) and ``flow`` (the system's ``mass_flow`` at the trim) may
    be given by a caller that has them already.
    """
    s, sections = system.structure, system.sections
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    n, ns, nb, nd = s.n_dofs, system.n_inflow, s.n_blades, s.blade_dofs
    state = trim.state_at(tau) if state is None else state  # linearize passes its own
    if flow is None:
        flow = system.mass_flow(trim.thrust_coefficient, trim.disk_inflow)
    lam = flow.uniform_inflow
    q0, qd0, _, states0 = state
    colours = nd + n - nb * nd  # perturbations of q (and of q'): coloured blade dofs, then body
    kick = _colour_kicks(nb, nd, n)
    stations, controls, h = system.quadrature.stations, trim.controls, 1j * COMPLEX_STEP
    q_moved = q0[:, None, :] + h * kick  # (k, colours, n)
    moved = sections.state(tau[:, None], q_moved, qd0[:, None, :], stations)
    shaft, pitch = sections.shaft_axis(q_moved), sections.pitch_lag(q_moved)
    loads_q = system.blade_loads(moved, shaft, states0[:, None], controls, lam, pitch)
    # q' perturbations move the velocity along the partial velocities; the inflow
    # perturbations keep it. Both share the trim state's axes (broadcast, not copied).
    psi, axes, velocity, partial, _ = sections.state(tau, q0, qd0, stations)
    velocities = np.repeat(velocity[:, None].astype(complex), colours + ns, axis=1)
    for c in range(colours):
        coordinate = c if c < nd else sections.index(s.body_names[c - nd])
        if coordinate is not None:
            velocities[:, c] += h * partial[..., coordinate, :]
    states = np.repeat(states0[:, None, :].astype(complex), colours + ns, axis=1)
    states[:, colours:] += h * np.eye(ns)
    shared = (psi[:, None], axes[:, None], velocities, partial[:, None], None)
    pitch0 = sections.pitch_lag(q0)
    pitch0 = pitch0 if np.isscalar(pitch0) else pitch0[:, None]
    shaft0 = sections.shaft_axis(q0)[:, None]
    loads_rest = system.blade_loads(shared, shaft0, states, controls, lam, pitch0)
    return _columns(system, tau.size, colours, loads_q, loads_rest)


def _colour_kicks(nb: int, nd: int, n: int) -> np.ndarray:
    """The coloured perturbation directions: coordinate d of every blade at once, then each
    body coordinate, (nd + n_body, n)."""
    body = n - nb * nd
    kick = np.zeros((nd + body, n))
    blade_index = np.arange(nb) * nd
    for d in range(nd):
        kick[d, blade_index + d] = 1.0
    kick[nd:, nb * nd :] = np.eye(body)
    return kick


def _columns(system, k: int, colours: int, loads_q, loads_rest):
    """Back from the coloured perturbations to one column per coordinate (a coloured column
    is read blade by blade): jac (k, n, 2n + S) and the pressure coefficients' derivatives."""
    s, assemble = system.structure, system.sections.assemble
    n, ns, nb, nd = s.n_dofs, system.n_inflow, s.n_blades, s.blade_dofs
    blade_index = np.arange(nb) * nd
    body = n - nb * nd

    def join(a, b):  # per perturbation (k, 2 colours + S, ...): q, then q', then the states
        return np.concatenate([a, b], axis=1).imag / COMPLEX_STEP

    forces = join(loads_q.generalized, loads_rest.generalized)  # (k, count, Nb, K)
    blade_tau_c = join(loads_q.tau_cos, loads_rest.tau_cos)  # (k, count, Nb, S_c)
    blade_tau_s = join(loads_q.tau_sin, loads_rest.tau_sin)
    count = 2 * n + ns
    jac = np.zeros((k, n, count))
    tau_c = np.zeros((k, count, blade_tau_c.shape[-1]))
    tau_s = np.zeros((k, count, blade_tau_s.shape[-1]))
    for offset, first in ((0, 0), (n, colours)):  # q then q' columns
        for d in range(nd):
            for j in range(nb):
                alone = np.zeros_like(forces[:, first + d])
                alone[:, j] = forces[:, first + d, j]
                jac[:, :, offset + blade_index[j] + d] = assemble(alone)
                tau_c[:, offset + blade_index[j] + d] = blade_tau_c[:, first + d, j]
                tau_s[:, offset + blade_index[j] + d] = blade_tau_s[:, first + d, j]
        for b in range(body):
            column, target = first + nd + b, offset + nb * nd + b
            jac[:, :, target] = assemble(forces[:, column])
            tau_c[:, target] = blade_tau_c[:, column].sum(axis=1)
            tau_s[:, target] = blade_tau_s[:, column].sum(axis=1)
    inflow = slice(2 * colours, 2 * colours + ns)
    jac[:, :, 2 * n :] = np.swapaxes(assemble(forces[:, inflow]), -1, -2)
    tau_c[:, 2 * n :] = blade_tau_c[:, inflow].sum(axis=2)
    tau_s[:, 2 * n :] = blade_tau_s[:, inflow].sum(axis=2)
    return jac, tau_c, tau_s
