"""Multiple shooting of the periodic trim: the state at every step of the segment an unknown.

Single shooting (:func:`rotorbody.trim.propulsive.shooting_residual`) marches the segment's M steps
one after another from x(0), so a Newton iteration costs M sequential steps of its batch (the
residual and its forward differences), each a call of the generated code whose cost is mostly
per call. Multiple shooting takes the states at the segment's steps X_0 ... X_{M-1} as
unknowns with the controls u, and asks

    Phi_k(X_k, u) = X_{k+1} (k < M - 1),    Phi_{M-1}(X_{M-1}, u) = S X_0,
    (1/M) sum_k loads_k(X_k, u) = targets,

with Phi_k the step from tau_k = k h (RK4, or the exponential step: :class:`Marcher.step`), S
the shift by one blade (the identity over a whole revolution) and loads_k the force and
body-row residuals at node k. These are single shooting's discrete equations (its marched
states satisfy them exactly), so both give the same trim to the Newton tolerance; but all M
steps are taken at once, one batched step (four right-hand sides) per iteration.

The Jacobian is block-sparse: a step depends on its own node and the controls only. So
perturbing component j of every node at once (colouring: Curtis, Powell & Reid, "On the
estimation of sparse Jacobian matrices", IMA J. Appl. Math. 13, 1974) gives all of its
blocks with size + m + 1 trajectories per node (m the trim variables), and the Newton system
(M size + m unknowns) is assembled from the blocks and solved densely.
"""

from __future__ import annotations

import numpy as np

from rotorbody.trim.marching import Marcher

DELTA = 1e-7  # the forward-difference step


def trim_variables(values, free_body: bool):
    """(theta_0, theta_1c, theta_1s, alpha_p, alpha_r) from the trim's unknown controls:
    five in free flight, the three pitch controls with the body level when clamped."""
    values = np.asarray(values)
    if free_body:
        return values
    zeros = np.zeros((*values.shape[:-1], 2))
    return np.concatenate([values, zeros], axis=-1)


def load_errors(force, body, goal, free_body: bool):
    """Mean force minus its goal, and (free body) the mean c.g. moments."""
    return np.concatenate([force - goal, body], axis=-1) if free_body else force - goal


def split(marcher: Marcher, w):
    """The nodes (segment, size) and the unknown controls of w."""
    count = marcher.segment * marcher.size
    return w[:count].reshape(marcher.segment, marcher.size), w[count:]


def node_residual(marcher: Marcher, goal, free_body: bool, w, jacobian: bool = True):
    """The multiple-shooting residual at w (module docstring), and (``jacobian``) its
    Jacobian from one batched step of the coloured forward differences.

    Returns ``(residual, jacobian or None, nodes, mean force)``.
    """
    nodes, controls = split(marcher, w)
    segment, size, m = marcher.segment, marcher.size, controls.size
    columns = 1 + size + m if jacobian else 1
    x = np.repeat(nodes[:, None, :], columns, axis=1)
    unknown = np.repeat(controls[None, :], columns, axis=0)
    if jacobian:
        x[:, 1 : 1 + size, :] += DELTA * np.eye(size)
        unknown[1 + size :] += DELTA * np.eye(m)
    u = np.broadcast_to(trim_variables(unknown, free_body), (segment, columns, 5))
    after, force, body = marcher.node_steps(x, u)
    loads = np.concatenate([force, body], axis=-1) if free_body else force
    target = np.roll(nodes, -1, axis=0)
    target[-1] = marcher.target_state(nodes[0])
    mean_force = force[:, 0].mean(axis=0)
    errors = load_errors(mean_force, body[:, 0].mean(axis=0), goal, free_body)
    residual = np.concatenate([(after[:, 0] - target).ravel(), errors])
    if not jacobian:
        return residual, None, nodes, mean_force
    count = segment * size
    matrix = np.zeros((count + m, count + m))
    on_node = (after[:, 1 : 1 + size] - after[:, :1]) / DELTA  # (segment, j, out)
    on_controls = (after[:, 1 + size :] - after[:, :1]) / DELTA  # (segment, i, out)
    loads_on_node = (loads[:, 1 : 1 + size] - loads[:, :1]) / (DELTA * segment)
    shift = np.zeros((size, size))
    shift[np.arange(size), marcher.shift] = 1.0  # d(S x0)/d x0
    for k in range(segment):
        rows = slice(k * size, (k + 1) * size)
        matrix[rows, rows] = on_node[k].T
        matrix[rows, count:] = on_controls[k].T
        matrix[count:, rows] = loads_on_node[k].T
        if k < segment - 1:
            matrix[rows, (k + 1) * size : (k + 2) * size] -= np.eye(size)
        else:
            matrix[rows, :size] -= shift
    matrix[count:, count:] = ((loads[:, 1 + size :] - loads[:, :1]) / DELTA).mean(axis=0).T
    return residual, matrix, nodes, mean_force
