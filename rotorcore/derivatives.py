"""Complex-step differentiation (exact to round-off for real-analytic functions)."""

from __future__ import annotations

import numpy as np

_STEP = 1e-30


def complex_step_jacobian(fun, x: np.ndarray) -> np.ndarray:
    """J_ij = d fun_i / d x_j at real x by complex step; ``fun`` must accept complex arrays."""
    x = np.asarray(x, dtype=float)
    cols = []
    for j in range(x.size):
        xc = x.astype(complex)
        xc[j] += 1j * _STEP
        cols.append(np.imag(fun(xc)) / _STEP)
    return np.stack(cols, axis=-1)


def central_difference_jacobian(fun, x: np.ndarray, step: float = 1e-6) -> np.ndarray:
    """J_ij by central differences with a relative step (for checking the complex-step Jacobians)."""
    x = np.asarray(x, dtype=float)
    cols = []
    for j in range(x.size):
        h = step * max(1.0, abs(x[j]))
        xp, xm = x.copy(), x.copy()
        xp[j] += h
        xm[j] -= h
        cols.append((np.asarray(fun(xp)) - np.asarray(fun(xm))) / (2 * h))
    return np.stack(cols, axis=-1)
