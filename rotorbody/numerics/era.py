"""Modal identification of a free response: the eigensystem realization algorithm.

Juang & Pappa, "An eigensystem realization algorithm for modal parameter identification and
model reduction", J. Guidance 8(5), 1985: block Hankel matrices of the sampled response, a
truncated SVD, the discrete-time state matrix, its eigenvalues z and s = log(z) / dt. The
response of a linear time-invariant system (an isotropic rotor in multiblade coordinates) is a
sum of exponentials, which ERA fits exactly up to the sampled data's error. Both models'
time simulations are identified with it (:mod:`rotorbody.multibody.simulate`,
:mod:`rotorbody.dynamics.simulation`).
"""

from __future__ import annotations

import numpy as np


def era(signals: np.ndarray, dt: float, order: int, rows: int | None = None) -> np.ndarray:
    """Continuous-time exponents of a free response by ERA (module docstring).

    ``signals`` (N, m): m outputs sampled every ``dt``; ``order``: the model order (twice the
    number of oscillatory modes to fit). Returns the exponents with Im >= 0.
    """
    signals = np.asarray(signals, dtype=float)
    count = signals.shape[0]
    rows = rows or count // 3
    cols = count - rows - 1
    if cols < order or rows * signals.shape[1] < order:
        raise ValueError(f"order={order} is too high for {count} samples: valid is fewer")
    hankel = np.vstack([signals[i : i + cols].T for i in range(rows)])  # (rows m, cols)
    shifted = np.vstack([signals[i + 1 : i + 1 + cols].T for i in range(rows)])
    u, sigma, vt = np.linalg.svd(hankel, full_matrices=False)
    u, sigma, vt = u[:, :order], sigma[:order], vt[:order]
    root = 1.0 / np.sqrt(sigma)
    a = (root[:, None] * (u.T @ shifted @ vt.T)) * root[None, :]
    values = np.log(np.linalg.eigvals(a).astype(complex)) / dt
    return values[values.imag >= 0.0]
