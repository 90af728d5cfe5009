"""Kinematics of points on the blades of the multibody model's kinematic tree.

For the forces the multibody model adds to Exudyn's tree through user functions (the
elements' rods, the aerodynamic loads), points on the blades are needed with their velocities
and Jacobians in the tree's own coordinates (SI, the joint angles and the hub translations).
The chain is the tree's of :mod:`rotorbody.multibody.tree`: body roll then pitch about the c.g. (or
the hub's translations), the hub turning about the body's z axis at (-X_cg, 0, h_f), per blade
the lag joint about the body's z axis at the hinge and the flap joint about the lag frame's y
axis. A point at distance x from blade k's hinge,

    p = o_hub + R_B (Rz(psi + phi_k) [e, 0, 0] + Rz(psi + phi_k) Rz(xi_k) Ry(f_k) [x, 0, 0]),

has the Jacobian column a_j x (p - o_j) for each revolute joint j on its path (axis a_j
through o_j) and a_j for each prismatic one; v = J q' and, by the complex step of v along q',
the bias acceleration J' q' exactly.

An elastic blade built as a segment chain (:mod:`rotorbody.multibody.flexible_blade`) is N straight
segments of length d from the hinge, each turned by its lag joint (about the previous
segment's normal) and then its flap joint (about the lagged lead axis); a point at x lies on
segment j = floor(x / d), at o_j + (x - j d) times its span axis, and its section axes are
that segment's.
"""

from __future__ import annotations

import math

import numpy as np

_STEP = 1e-30


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]], dtype=np.result_type(a, float))


def _ry(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]], dtype=np.result_type(a, float))


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]], dtype=np.result_type(a, float))


class BladeChain:
    """Positions, axes, velocities and Jacobians of points on the blades of a tree model."""

    def __init__(self, model) -> None:
        p, scales = model.params, model.scales
        self.model = model
        self.n = max(model.n_coordinates, len(model.flap) + len(model.lag) + 1 + len(model.body))
        self.chains = model.chains  # per segmented blade its (lag, flap) joint pairs, root out
        if self.chains:
            self.segment = (1.0 - p.hinge_offset) * scales.radius / (len(self.chains[0]) // 2)
        self.hinge = p.hinge_offset * scales.radius
        self.phase = [2.0 * math.pi * k / p.n_blades for k in range(p.n_blades)]
        self.hub_offset = np.array([-p.cg_offset, 0.0, p.hub_height]) * scales.radius
        kinds = {name: index for index, name, _ in model.body}
        self.roll, self.pitch = kinds.get("alpha_r"), kinds.get("alpha_p")
        self.x, self.y = kinds.get("x_h"), kinds.get("y_h")

    def shaft(self, q) -> np.ndarray:
        """The shaft direction R_B z (the body's rotation; z when the body is held)."""
        if self.roll is None:
            return np.array([0.0, 0.0, 1.0])
        return (_rx(q[self.roll]) @ _ry(q[self.pitch]))[:, 2]

    def points(self, q, qd, stations):
        """At distances ``stations`` (m, (P,)) from every hinge: section axes (Nb, P, 3, 3)
        (columns span, lead, normal), positions (Nb, P, 3), velocities (Nb, P, 3) (None
        without qd) and Jacobians (Nb, P, 3, n)."""
        m = self.model
        stations = np.asarray(stations, dtype=float)
        dtype = np.result_type(q, float)
        identity = np.eye(3, dtype=dtype)
        body, origin = identity, np.zeros(3, dtype=dtype)
        joints = {}  # index -> (kind, axis, point)
        if self.roll is not None:
            roll = _rx(q[self.roll])
            body = roll @ _ry(q[self.pitch])
            joints[self.roll] = ("revolute", identity[:, 0], np.zeros(3))
            joints[self.pitch] = ("revolute", roll[:, 1], np.zeros(3))
            origin = body @ self.hub_offset
        if self.x is not None:
            origin = np.array([q[self.x], q[self.y], 0.0], dtype=dtype)
            joints[self.x] = ("prismatic", identity[:, 0], None)
            joints[self.y] = ("prismatic", identity[:, 1], None)
        joints[m.hub] = ("revolute", body[:, 2], origin)
        axes, positions, jacobians = [], [], []
        for k, phase in enumerate(self.phase):
            frame = body @ _rz(q[m.hub] + phase)
            hinge = origin + frame @ np.array([self.hinge, 0.0, 0.0])
            pairs = self.chains[k] if self.chains else (m.lag[k], m.flap[k])
            count = len(pairs) // 2
            length = self.segment if self.chains else math.inf
            # each segment (the rigid blade: one, unbounded): its frame, origin and joints
            frames, origins, blade_joints = [], [], []
            at = hinge
            for j in range(count):
                lag, flap = pairs[2 * j], pairs[2 * j + 1]
                lag_axis = frame[:, 2]
                frame = frame @ _rz(q[lag])
                blade_joints += [(j, lag, lag_axis, at), (j, flap, frame[:, 1], at)]
                frame = frame @ _ry(q[flap])
                frames.append(frame)
                origins.append(at)
                at = at + length * frame[:, 0] if j + 1 < count else at
            segment = np.minimum((stations // length).astype(int), count - 1)
            local = stations - segment * (0.0 if not self.chains else length)
            section = np.array([frames[j] for j in segment])  # (P, 3, 3)
            point = np.array(origins)[segment] + local[:, None] * section[:, :, 0]
            jac = np.zeros((stations.size, 3, self.n), dtype=dtype)
            for index, (kind, axis, joint_at) in joints.items():
                jac[:, :, index] = axis if kind == "prismatic" else np.cross(axis, point - joint_at)
            for j, index, axis, joint_at in blade_joints:  # moves the points outboard of it
                outboard = segment >= j
                jac[outboard, :, index] = np.cross(axis, point[outboard] - joint_at)
            axes.append(section)
            positions.append(point)
            jacobians.append(jac)
        axes, positions, jacobians = np.array(axes), np.array(positions), np.array(jacobians)
        velocities = None if qd is None else jacobians @ qd
        return axes, positions, velocities, jacobians

    def bias(self, q, qd, stations) -> np.ndarray:
        """J' q' at the points (Nb, P, 3), exact by the complex step of v(q, q') along q'."""
        q, qd = np.asarray(q), np.asarray(qd)
        _, _, moved, _ = self.points(q + 1j * _STEP * qd, qd, stations)
        return moved.imag / _STEP
