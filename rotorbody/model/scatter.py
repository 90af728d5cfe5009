"""The scatter of a component's rows into the system's arrays (:mod:`rotorbody.model.system`).

A component (the blades, the elements, the body) is evaluated for all its rows at once, each row
a blade or an element with its own coordinates; its residual, mass columns and Jacobians are
then added into the system's arrays at those coordinates. :func:`add_by_rows` is that addition.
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
