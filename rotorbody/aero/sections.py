"""The blades' sections on the moving structure: where the aerodynamics meet the equations.

The exact kinematics of every blade's sections at given distances from the hinges (the
generated section function of :func:`rotorbody.model.derive.section_kinematics`): the section axes
before pitch (columns span, lead, normal), the inertial velocity and position, and the partial
velocities d v / d q'_k of the coordinates they depend on. Also the shaft direction, the lead
angle that pitch-lag coupling sees, and the assembly of the blades' generalised forces into the
system's rows (each blade's own rows; the body rows summed over the blades).
"""

from __future__ import annotations

import numpy as np

from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.scatter import padded_states
from rotorbody.model.system import RotorBodySystem


class BladeSections:
    """The section kinematics of one assembled structure.

    Parameters
    ----------
    structure : RotorBodySystem
    params : RotorBodyParameters
        Its parameters (one view per blade is taken for the section function).
    """

    def __init__(self, structure: RotorBodySystem, params: RotorBodyParameters) -> None:
        self.structure = structure
        self.params = params
        hub = structure.condition == "hub"
        self._function, _, coordinates, names = structure.generated.section(hub)
        self.coordinates = coordinates
        views = [params.blade(k + 1) for k in range(params.n_blades)]
        values = [structure.symbol_values(v, structure.model) for v in views]
        self._values = tuple(np.array([v[n] for v in values])[:, None] for n in names)
        nb, nd, dofs = structure.n_blades, structure.blade_dofs, structure.model.dof_names
        body = structure.body_names

        def gathered(name):  # where each blade's value of a coordinate is in (q, 0)
            if name in dofs:
                return np.arange(nb) * nd + dofs.index(name)
            if name in body:
                return np.full(nb, nb * nd + body.index(name))
            return np.full(nb, structure.n_dofs)  # held at zero: the appended 0

        self._gather = np.array([gathered(c) for c in coordinates]).reshape(-1, nb)

    def state(self, tau, q, qd, stations, batch_extra=()):
        """Exact kinematics of every blade's sections at ``stations`` (distances from the
        hinges): ``(psi, axes, velocity, partial, position)`` with shapes (..., Nb),
        (..., Nb, P, 3, 3) (columns span, lead, normal), (..., Nb, P, 3), (..., Nb, P, K, 3),
        (..., Nb, P, 3). Leading axes of tau, q, qd (and ``batch_extra``) broadcast.
        """
        s = self.structure
        q, qd = np.asarray(q), np.asarray(qd)
        nb = s.n_blades
        psi = s.azimuths(np.asarray(tau, dtype=float))  # (..., Nb)
        batch = np.broadcast_shapes(q.shape[:-1], qd.shape[:-1], psi.shape[:-1], batch_extra)
        psi = np.broadcast_to(psi, (*batch, nb))
        x = []
        for v in (q, qd):  # each coordinate's value per blade, (..., Nb, 1)
            (padded,) = padded_states(v.shape[:-1], s.n_dofs, v)
            values = padded[..., self._gather, None]  # (..., K, Nb, 1)
            x += [values[..., k, :, :] for k in range(len(self.coordinates))]
        x += [psi[..., None], np.atleast_1d(np.asarray(stations, dtype=float))]
        k = len(self.coordinates)
        shape = np.broadcast_shapes(*(np.shape(a) for a in x))
        out = np.zeros((*shape, 15 + 3 * k), dtype=np.result_type(q, qd, float))
        self._function(out, x, self._values)
        axes = out[..., :9].reshape(*shape, 3, 3).swapaxes(-1, -2)
        partial = out[..., 12 : 12 + 3 * k].reshape(*shape, k, 3)
        return psi, axes, out[..., 9:12], partial, out[..., -3:]

    def stations(self, tau, q, qd, x):
        """Inertial position and velocity of every blade's section at distance x from its
        hinge, ``(position, velocity)`` each (..., Nb, 3) (exact kinematics)."""
        _, _, velocity, _, position = self.state(tau, q, qd, float(x))
        return position[..., 0, :], velocity[..., 0, :]

    def shaft_axis(self, q):
        """Shaft direction R_body z (inertial); the hub and clamped conditions keep it vertical."""
        names = self.structure.body_names
        if "alpha_p" not in names:
            return np.broadcast_to(np.array([0.0, 0.0, 1.0]), (*q.shape[:-1], 3))
        n0 = self.structure.n_blades * self.structure.blade_dofs
        ap, ar = q[..., n0 + names.index("alpha_p")], q[..., n0 + names.index("alpha_r")]
        return np.stack([-np.sin(ap), -np.sin(ar) * np.cos(ap), np.cos(ar) * np.cos(ap)], axis=-1)

    def pitch_lag(self, q):
        """Each blade's pitch change from pitch-lag coupling, K_pxi x its lead angle
        (``pitch_lag_coupling``; the blade model's lag_angle_weights), (..., Nb) rad."""
        s, coupling = self.structure, self.params.pitch_lag_coupling
        if coupling == 0.0:
            return 0.0
        q = np.asarray(q)
        blades = q[..., : s.n_blades * s.blade_dofs].reshape(
            *q.shape[:-1], s.n_blades, s.blade_dofs
        )
        return coupling * (blades @ s.model.lag_angle_weights(self.params))

    def assemble(self, forces):
        """Generalised forces (..., n) from the blades' (..., Nb, K): each blade's own rows,
        and the body rows summed over the blades."""
        s = self.structure
        nb, nd = s.n_blades, s.blade_dofs
        total = np.zeros((*forces.shape[:-2], s.n_dofs), dtype=forces.dtype)
        total[..., : nb * nd] = forces[..., :nd].reshape(*forces.shape[:-2], nb * nd)
        for b, name in enumerate(self.coordinates[nd:]):
            if name in s.body_names:
                total[..., nb * nd + s.body_names.index(name)] += forces[..., nd + b].sum(axis=-1)
        return total

    def index(self, name: str) -> int | None:
        """Index of a body coordinate among the section kinematics' coordinates."""
        return self.coordinates.index(name) if name in self.coordinates else None
