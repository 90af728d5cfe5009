"""The scatter of a component's rows into the system's arrays (:mod:`rotorbody.model.system`).

A component (the blades, the elements, the body) is evaluated for all its rows at once, each row
a blade or an element with its own coordinates; its residual, mass columns and Jacobians are
then added into the system's arrays at those coordinates. :func:`add_by_rows` is that addition;
:func:`columns_scatter` says where a component's mass columns go.
"""

from __future__ import annotations

import numpy as np

_ROWS_FROM = 4096
"""The values from which :func:`add_by_rows` goes row by row: measured on a 3-blade rigid
scatter, ``np.add.at`` 24 us against 30 at 2016 values, 62 against 50 at 5472."""


def add_by_rows(
    target: np.ndarray, index: tuple[np.ndarray, ...], values: np.ndarray, distinct: bool
) -> None:
    """``np.add.at(target, (..., *index), values)``, a component's rows one at a time.

    The index arrays' first axis is the component's rows (its blades or elements) and
    ``values`` has those axes last. Where a row's coordinates are ``distinct`` (those held
    at zero aside: index -1, whose entries past the system's the callers drop), a row's
    fancy-indexed ``+=`` adds every kept entry once, and the rows in order add as
    ``np.add.at`` does: the same sums in the same order, the same numbers, without its
    per-element cost. Otherwise, and below :data:`_ROWS_FROM` values (where the loop's own
    cost is more than it saves), ``np.add.at``.

    Examples
    --------
    Two blades' rows sharing the body's coordinate 4, the second holding one at zero (-1):

    >>> import numpy as np
    >>> from rotorbody.model.scatter import add_by_rows
    >>> total = np.zeros(6)
    >>> add_by_rows(total, (np.array([[0, 1, 4], [2, -1, 4]]),), np.ones((2, 3)), True)
    >>> total[:5].tolist()
    [1.0, 1.0, 1.0, 0.0, 2.0]
    """
    if not distinct or values.size < _ROWS_FROM:
        np.add.at(target, (..., *index), values)  # type: ignore[arg-type]  # stub lacks Ellipsis
        return
    depth = index[0].ndim
    for row in range(index[0].shape[0]):
        part = values[(..., row) + (slice(None),) * (depth - 1)]
        target[(..., *(i[row] for i in index))] += part


def columns_scatter(index: np.ndarray, columns: np.ndarray, n_dofs: int):
    """Where a component's mass columns go in a system's mass matrix, for the system's
    columns ``columns``.

    Parameters
    ----------
    index : ndarray of int, (rows, nc)
        Each row's coordinates in the system (-1: held at zero).
    columns : ndarray of int
        The system's coordinates whose mass columns are wanted.
    n_dofs : int
        The system's coordinates.

    Returns
    -------
    wanted : list of int
        The component's coordinates (positions in a row) whose acceleration moves a wanted
        column in some row.
    rows_index, column_index : ndarray of int, (rows, W, nc)
        The scatter's indices into the (n + 1, C + 1) matrix: row r's change with a unit
        acceleration of its coordinate ``wanted[w]`` adds into the rows of its coordinates,
        in the column of that coordinate (the last row and column: held or not wanted, which
        the caller drops). Each row's entries are distinct where its coordinates are
        (:func:`add_by_rows`).

    Examples
    --------
    Two rows of 2 coordinates, the system's columns 0 and 3 wanted (of 4):

    >>> import numpy as np
    >>> from rotorbody.model.scatter import columns_scatter
    >>> wanted, rows, cols = columns_scatter(np.array([[0, 1], [2, 3]]), np.array([0, 3]), 4)
    >>> wanted, rows[1].tolist(), cols[1].tolist()
    ([0, 1], [[2, 3], [2, 3]], [[2, 2], [1, 1]])
    """
    slot_of = np.full(n_dofs + 1, columns.size)  # a coordinate's column (the last: not wanted)
    slot_of[columns] = np.arange(columns.size)
    wanted = [j for j in range(index.shape[1]) if np.any(slot_of[index[:, j]] < columns.size)]
    rows, nc = index.shape
    rows_index = np.broadcast_to(index[:, None, :], (rows, len(wanted), nc))
    column_index = np.broadcast_to(slot_of[index[:, wanted]][:, :, None], rows_index.shape)
    return wanted, rows_index, column_index


def padded_states(batch: tuple[int, ...], n_dofs: int, *vectors) -> list[np.ndarray]:
    """States broadcast to ``batch`` with a zero appended, (*batch, n + 1) each: index -1
    reads a coordinate held at zero (the body in the clamped condition).

    Examples
    --------
    >>> import numpy as np
    >>> from rotorbody.model.scatter import padded_states
    >>> (q,) = padded_states((2,), 3, np.array([1.0, 2.0, 3.0]))
    >>> q.tolist()
    [[1.0, 2.0, 3.0, 0.0], [1.0, 2.0, 3.0, 0.0]]
    """
    out = []
    for v in vectors:
        v = np.asarray(v)
        v = np.broadcast_to(v.astype(np.result_type(v, float)), (*batch, n_dofs))
        out.append(np.concatenate([v, np.zeros((*batch, 1), dtype=v.dtype)], axis=-1))
    return out
