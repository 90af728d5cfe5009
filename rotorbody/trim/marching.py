"""The time marching of the trim's equations: one revolution (or 1/Nb of one) of a batch.

The propulsive trims (:mod:`rotorbody.trim.propulsive`, :mod:`rotorbody.trim.batched`) march the
rotor's equations with the body held at its attitude: blade angles and rates and the inflow states,
q'' from the residual, which is linear in q'' (:meth:`RotorBodySystem.residual_and_mass`).
Two fixed-step integrators, four right-hand sides per step:

* classical RK4, whose step must keep the blade model's highest structural frequency inside
  its stability limit (:func:`stable_steps`: 24 steps per rev for the rigid blade, 64 for
  ``elastic-hinged``, 148 for ``elastic-4``);
* the exponential step of :mod:`rotorbody.numerics.exponential` (ETDRK4 about a constant linear part
  of the blade rows, :meth:`Marcher.use_exponential`), whose step does not follow the stiff
  frequencies: 24 steps per rev for every model.
"""

from __future__ import annotations

import math

import numpy as np

from rotorbody.aero.aeroelastic_system import AeroelasticSystem
from rotorbody.aero.inflow.base import MassFlow, stack_flows
from rotorbody.aero.strip_theory import Controls
from rotorbody.numerics.exponential import ExponentialStep


class Marcher:
    """March a batch of trajectories over one revolution (RK4), with the mean loads."""

    def __init__(
        self, system: AeroelasticSystem, steps: int, target: float, symmetry: bool = True
    ) -> None:
        self.system, self.steps, self.target = system, steps, target
        self.exponential: ExponentialStep | None = None  # None: classical RK4
        s = system.structure
        self.nb_dofs = s.n_blades * s.blade_dofs
        self.n = s.n_dofs
        self.ns = system.n_inflow
        self.period = 2.0 * math.pi / system.params.rotor_speed
        self.size = 2 * self.nb_dofs + self.ns
        nb, nd = s.n_blades, s.blade_dofs
        # Cyclic symmetry (isotropic rotor, Nb >= 3 in a closed ring of elements): the
        # periodic response repeats every 1/Nb rev with the blades shifted by one, so the
        # shooting marches steps / Nb steps (module docstring, "Cyclic symmetry").
        self.symmetric = symmetry and nb >= 3 and steps % nb == 0 and system.params.is_isotropic
        self.segment = steps // nb if self.symmetric else steps
        # x(T / Nb)[blade k] = x(0)[blade k + 1]: the state at psi = 0 that x_end must equal
        blades = (np.arange(nb)[:, None] + 1) % nb * nd + np.arange(nd)
        rotor = np.concatenate([blades.ravel(), self.nb_dofs + blades.ravel()])
        self.blade_shift = rotor  # the blade states moved one blade on
        self.shift = np.concatenate([rotor, 2 * self.nb_dofs + np.arange(self.ns)])
        if not self.symmetric:
            self.shift = np.arange(self.size)

    def target_state(self, x0):
        """What the end of the marched segment must equal for a periodic trim: ``x0`` itself
        over a full revolution, ``x0`` with the blades shifted by one over 1/Nb rev."""
        return x0[..., self.shift]

    def revolution(self, history):
        """The states at every step of the revolution from those of the marched segment:
        segment m is the first with blade k taking blade k + m's values."""
        if not self.symmetric:
            return history
        nb, blocks, index = self.system.structure.n_blades, [], np.arange(self.size)
        for _ in range(nb):
            blocks.append(history[..., index])
            index = index[self.shift]
        return np.concatenate(blocks, axis=0)

    def _full(self, x, u):
        """Full q, qd from the blade states and the attitude (body rates 0)."""
        batch = x.shape[:-1]
        q = np.zeros((*batch, self.n))
        qd = np.zeros((*batch, self.n))
        q[..., : self.nb_dofs] = x[..., : self.nb_dofs]
        qd[..., : self.nb_dofs] = x[..., self.nb_dofs : 2 * self.nb_dofs]
        if self.n > self.nb_dofs:
            q[..., self.nb_dofs :] = u[..., 3:5]
        return q, qd

    def flow_list(self, u) -> list[MassFlow]:
        """The wake's flow state of each trajectory of u (..., 5), flattened (it depends on u
        only: thrust and pitch)."""
        mu = self.system.params.advance_ratio
        disk = mu * np.sin(u[..., 3]) if self.n > self.nb_dofs else np.zeros(u.shape[:-1])
        flows: dict[float, MassFlow] = {}  # most trajectories share the body pitch
        for d in map(float, np.ravel(disk)):
            if d not in flows:
                flows[d] = self.system.mass_flow(self.target, d)
        return [flows[float(d)] for d in np.ravel(disk)]

    def flows(self, u) -> MassFlow:
        """The wake's flow states per trajectory, arrays with u's leading axes."""
        return stack_flows(self.flow_list(u), np.shape(u)[:-1])

    def rhs(self, tau, x, u, flows=None):
        """x' and the diagnostics (force coefficients, body-row residuals)."""
        system, s = self.system, self.system.structure
        q, qd = self._full(x, u)
        states = x[..., 2 * self.nb_dofs :]
        controls = Controls(u[..., 0], u[..., 1], u[..., 2])
        flow = self.flows(u) if flows is None else flows
        a = system.loads(tau, q, qd, states, controls, flow.uniform_inflow)
        q_aero, tau_c, tau_s, force = a.generalized, a.tau_cos, a.tau_sin, a.rotor_force
        # F at q'' = 0 and its columns for the blade accelerations: F is linear in q''
        nb = self.nb_dofs
        pitch = system.structural_pitch(tau, controls)  # the root springs'
        f0, columns = s.residual_and_mass(tau, q, qd, pitch, np.arange(nb))  # (..., n, nb)
        qdd_b = np.linalg.solve(columns[..., :nb, :], (q_aero - f0)[..., :nb, None])[..., 0]
        coupling = columns[..., nb:, :]  # body rows per unit blade acceleration
        body = f0[..., nb:] + np.einsum("...jk,...k->...j", coupling, qdd_b) - q_aero[..., nb:]
        out = np.empty_like(x)
        out[..., :nb] = x[..., nb : 2 * nb]
        out[..., nb : 2 * nb] = qdd_b
        if self.ns:
            r = system.inflow_residual(np.zeros_like(states), states, tau_c, tau_s, flow)
            out[..., 2 * nb :] = -np.linalg.solve(system.inflow_mass(), r[..., None])[..., 0]
        return out, force, body

    def use_exponential(self, x0, u0) -> None:
        """March by the exponential step (:mod:`rotorbody.numerics.exponential`) with the blades'
        linear part L at the start (x0, u0, psi = 0): the Jacobian of the blade rows on the blade
        states, averaged over the Nb shifts of the blades so that it commutes with the shift
        (the cyclic symmetry of the marched equations holds for the split ones too). The
        inflow rows and columns of L are zero (not stiff)."""
        self.exponential = ExponentialStep(self.linear_part(x0, u0), self.period / self.steps)

    def linear_part(self, x0, u0) -> np.ndarray:
        """L of :meth:`use_exponential` (size, size), by central differences."""
        blades = 2 * self.nb_dofs
        delta = 1e-6
        probes = np.concatenate([np.eye(blades), -np.eye(blades)]) * delta
        x = np.broadcast_to(x0, (2 * blades, self.size)).copy()
        x[:, :blades] += probes
        u = np.broadcast_to(u0, (2 * blades, 5))
        with np.errstate(all="ignore"):
            slopes = self.rhs(0.0, x, u)[0][:, :blades]
        jacobian = (slopes[:blades] - slopes[blades:]).T / (2.0 * delta)
        nb = self.system.structure.n_blades
        average, index = np.zeros_like(jacobian), np.arange(blades)
        for _ in range(nb):
            average += jacobian[np.ix_(index, index)]
            index = index[self.blade_shift]
        linear = np.zeros((self.size, self.size))
        linear[:blades, :blades] = average / nb
        return linear

    def step(self, tau, x, u, flows):
        """One step from x at the times tau (a scalar, or an array broadcasting against x's
        leading axes): x at tau + h, with the force coefficients and body-row residuals at
        the step's start."""
        h = self.period / self.steps
        k1, force, body = self.rhs(tau, x, u, flows)
        if self.exponential is not None:
            return (
                self.exponential(lambda t, y: self.rhs(t, y, u, flows)[0], tau, x, k1),
                force,
                body,
            )
        k2 = self.rhs(tau + h / 2, x + h / 2 * k1, u, flows)[0]
        k3 = self.rhs(tau + h / 2, x + h / 2 * k2, u, flows)[0]
        k4 = self.rhs(tau + h, x + h * k3, u, flows)[0]
        return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4), force, body

    def node_steps(self, nodes, u):
        """One step from each node of the segment at once: ``nodes`` (segment, ..., size) the
        states at the segment's steps, u (segment, ..., 5). Returns the states one step on
        and the force and body residuals at the nodes, each with the nodes' leading axes
        (:mod:`rotorbody.trim.shooting`'s multiple shooting)."""
        h = self.period / self.steps
        count = nodes.shape[0]
        tau = (h * np.arange(count)).reshape((count,) + (1,) * (nodes.ndim - 2))
        return self.step(tau, nodes, u, self.flows(np.asarray(u)))

    def march(self, x0, u, steps: int | None = None):
        """x at the end of the marched segment (one revolution, or 1/Nb of one where the
        rotor is cyclically symmetric), the states at its steps and the mean force and body
        residuals (over a 1/Nb segment the same as over the revolution: they are Nb/rev
        periodic). ``steps``: march that many steps instead (the autopilot's revolution)."""
        h = self.period / self.steps
        x = np.array(x0, dtype=float)
        flows = self.flows(np.asarray(u))
        history, forces, bodies = [], [], []
        for k in range(self.segment if steps is None else steps):
            history.append(x)
            x, force, body = self.step(k * h, x, u, flows)
            forces.append(force)
            bodies.append(body)
        mean_force = np.mean(forces, axis=0)  # periodic: the step average is spectrally exact
        mean_body = np.mean(bodies, axis=0)
        return x, np.array(history), mean_force, mean_body


STABLE_STEP = 2.0  # nu_max * step (rad): RK4's imaginary-axis limit is 2 sqrt(2), less margin


STEPS = 24  # steps per rev of the trim's marching where the blade model does not need more


def stable_steps(structure, minimum: int = STEPS) -> int:
    """RK4 steps per revolution for the trim's time marching: ``minimum`` (24, the rigid
    blade's accurate default), or more where the blade model's highest structural frequency
    nu_max (zero state, per nominal rev) needs them, nu_max * step <= :data:`STABLE_STEP`;
    rounded up to a multiple of 4 (the Floquet analysis uses half the trim's steps)."""
    return max(minimum, 4 * math.ceil(stability_steps_needed(structure) / 4))


def stability_steps_needed(structure) -> int:
    """The fewest RK4 steps per revolution with nu_max * step <= STABLE_STEP."""
    lin = structure.linearize()
    values = np.linalg.eigvals(np.linalg.solve(lin.mass, lin.stiffness))
    nu = math.sqrt(max(float(np.max(values.real)), 0.0))
    period = 2.0 * math.pi / structure.params.rotor_speed
    return math.ceil(nu * period / STABLE_STEP)
