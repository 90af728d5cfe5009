"""The interblade elements' mass in the multibody model: uniform rods between the pins.

A uniform rod of mass M whose ends move with the pins i and j (velocities v_i, v_j), stretching
uniformly with the element, has the kinetic energy T = (M / 6)(v_i^2 + v_i . v_j + v_j^2): the
point-mass matrix [[M/3, M/6], [M/6, M/3]] on the pins (docs/conventions.md: mu_IB =
M_IB h^2 / I_b; the analytic element-mass component is the same rod). With the pins' positions
p(q) on the kinematic tree, v = J q' and a = J q'' + b (b = J' q'), Lagrange's equations gain

    M_rod(q) q'' = -f_rod,   M_rod = sum_ab m_ab J_a^T J_b,   f_rod = sum_ab m_ab J_a^T b_b,

which an ``ObjectGenericODE2`` on the tree's node adds (mass-matrix and force user functions).
J and b come from :class:`rotorbody.multibody.chain.BladeChain` (exact).
"""

from __future__ import annotations

import numpy as np

from rotorbody.multibody.chain import BladeChain


class ElementMass:
    """Mass matrix and force user functions of the elements' rods on a tree (module docstring)."""

    def __init__(self, model) -> None:
        p, scales = model.params, model.scales
        self.chain = BladeChain(model)
        self.n = self.chain.n
        self.pin = np.array([p.interblade_attachment * scales.radius])
        self.pairs = [(k, (k + 1) % p.n_blades) for k in range(p.n_elements)]
        arm = p.interblade_attachment * scales.radius
        self.masses = [
            p.element(k + 1).interblade_mass * scales.flap_inertia / arm**2
            for k in range(p.n_elements)
        ]

    def mass_matrix(self, mbs, t, item, q, q_t):
        jac = self.chain.points(np.asarray(q), None, self.pin)[3][:, 0]  # (Nb, 3, n)
        out = np.zeros((self.n, self.n))
        for mass, (i, j) in zip(self.masses, self.pairs, strict=True):
            ji, jj = jac[i], jac[j]
            out += mass / 3.0 * (ji.T @ ji + jj.T @ jj) + mass / 6.0 * (ji.T @ jj + jj.T @ ji)
        return out

    def force(self, mbs, t, item, q, q_t):
        q, q_t = np.asarray(q), np.asarray(q_t)
        jac = self.chain.points(q, None, self.pin)[3][:, 0]
        bias = self.chain.bias(q, q_t, self.pin)[:, 0]  # (Nb, 3)
        out = np.zeros(self.n)
        for mass, (i, j) in zip(self.masses, self.pairs, strict=True):
            out -= jac[i].T @ (mass / 3.0 * bias[i] + mass / 6.0 * bias[j])
            out -= jac[j].T @ (mass / 6.0 * bias[i] + mass / 3.0 * bias[j])
        return out.tolist()
