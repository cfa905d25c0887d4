"""The discrete-time panel system of the paper's Eq. (1)/(14), as shared by the direct solver and the MROM.

Unknown partition (paper Eq. 3): Phi_b = [mu_body (n_body), mu_K (n_kutta)] and Phi_w (n_wake).
Wake ordering: wake index = strip * n_rows + row, row 0 being the free-wake row next to the Kutta panel of
that strip, row n_rows-1 the oldest.  Per step the Kutta strength of strip j moves to row 0 of strip j, each
row r moves to r+1, and the last row keeps ``last_row_factor`` times its own strength plus the row before it
(``last_row_factor = 0`` drops the oldest row; ``1 - eps`` accumulates it).

    A11 Phi_b^n = w_b^n - A12 Phi_w^n                         (body + Kutta rows, instantaneous)
    Phi_w^{n+1} = S_h Phi_w^n + P Phi_b^n                     (Kelvin/Helmholtz shedding, B of Eq. 5-7)

so that with u^n = A11^{-1} w_b^n the wake-only system (paper Eq. 8) is
    Phi_w^{n+1} = T Phi_w^n + P u^n,   T = S_h - P A11^{-1} A12 .
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from . import _kernels_jit

#: the wake-row recursion of WakeLayout.shift_resolve by the compiled loop where numba imports (False: the
#: numpy row sweep, the reference)
USE_COMPILED = True


@dataclass(frozen=True)
class WakeLayout:
    """Bookkeeping of the wake strengths: ``n_strips`` spanwise strips (one per Kutta panel) x ``n_rows``.

    The default last_row_factor is 1 - 1e-3: with 1 - 1e-4 the real rotor's wake-only system has multipliers
    just above 1 (the accumulated row's Kutta feedback exceeds the 1e-4 margin).
    """

    n_strips: int
    n_rows: int
    last_row_factor: float = 1.0 - 1e-3

    def __post_init__(self):
        if self.n_strips < 1 or self.n_rows < 1:
            raise ValueError(f"WakeLayout needs n_strips >= 1 and n_rows >= 1, got {self.n_strips}, {self.n_rows}")
        if not 0.0 <= self.last_row_factor <= 1.0:
            raise ValueError(f"last_row_factor must lie in [0, 1], got {self.last_row_factor}")

    @property
    def n_wake(self) -> int:
        return self.n_strips * self.n_rows

    def shift_matrix(self) -> sp.csr_matrix:
        """S_h (n_wake x n_wake): row r -> r+1 within each strip, last row kept with ``last_row_factor``."""
        nr, ns = self.n_rows, self.n_strips
        rows, cols, vals = [], [], []
        for j in range(ns):
            base = j * nr
            for r in range(nr - 1):
                rows.append(base + r + 1)
                cols.append(base + r)
                vals.append(1.0)
            if self.last_row_factor > 0.0:
                rows.append(base + nr - 1)
                cols.append(base + nr - 1)
                vals.append(self.last_row_factor)
        return sp.csr_matrix((vals, (rows, cols)), shape=(self.n_wake, self.n_wake))

    def shift_resolve(self, z: complex, b: np.ndarray) -> np.ndarray:
        """(z I - S_h)^{-1} b for b (n_wake,) or (n_wake, k), real or complex z != 0, f.

        Within each strip z x_0 = b_0, z x_r - x_{r-1} = b_r, and the last row z x - x_prev - f x = b: a
        first-order recursion along the rows, swept row by row for all strips and columns at once
        (``scipy.signal.lfilter`` does the same recursion but was 1.6x slower at the paper's 20 x 144 wake with
        20 columns: benchmarks/bench_hot_paths.py).
        """
        b = np.asarray(b)
        rows = b.reshape((self.n_strips, self.n_rows) + b.shape[1:])
        if _kernels_jit.AVAILABLE and USE_COMPILED:    # the same recursion, compiled (4-10x at 144 rows)
            flat = rows.reshape(self.n_strips, self.n_rows, -1)
            return _kernels_jit.row_recursion(flat, z, self.last_row_factor).reshape(b.shape)
        x = np.empty(rows.shape, dtype=np.result_type(rows, z, float))
        previous = 0.0
        for r in range(self.n_rows):
            pivot = (z - self.last_row_factor) if r == self.n_rows - 1 else z
            previous = (rows[:, r] + previous) / pivot
            x[:, r] = previous
        return x.reshape(b.shape)

    def kutta_injection_matrix(self, n_body: int) -> sp.csr_matrix:
        """P (n_wake x (n_body + n_strips)): copies mu_K of strip j into wake row 0 of strip j."""
        rows = np.arange(self.n_strips) * self.n_rows
        cols = n_body + np.arange(self.n_strips)
        return sp.csr_matrix((np.ones(self.n_strips), (rows, cols)), shape=(self.n_wake, n_body + self.n_strips))


@dataclass(frozen=True)
class DiscretePanelSystem:
    """Matrices of the time-invariant hover panel system (geometry frozen in the rotating frame).

    A11 : (n_body + n_kutta, n_body + n_kutta)  body-on-body doublets, Kutta-panel columns, Kutta rows [-D, I]
    A12 : (n_body + n_kutta, n_wake)             wake-doublet influence on the collocation points (zero Kutta rows)
    source_influence : (n_body, n_body)          S_ij, so that the body right-hand side is -S sigma
    layout : WakeLayout                          wake bookkeeping
    """

    A11: np.ndarray
    A12: np.ndarray
    source_influence: np.ndarray
    layout: WakeLayout

    def __post_init__(self):
        nb = self.A11.shape[0]
        n_body = self.source_influence.shape[0]
        if self.A11.shape != (nb, nb):
            raise ValueError(f"A11 must be square, got {self.A11.shape}")
        if nb != n_body + self.layout.n_strips:
            raise ValueError(f"A11 size {nb} != n_body {n_body} + n_kutta {self.layout.n_strips}")
        if self.A12.shape != (nb, self.layout.n_wake):
            raise ValueError(f"A12 must be {(nb, self.layout.n_wake)}, got {self.A12.shape}")

    @property
    def n_body(self) -> int:
        return self.source_influence.shape[0]

    @property
    def n_kutta(self) -> int:
        return self.layout.n_strips

    def body_rhs(self, sigma: np.ndarray) -> np.ndarray:
        """w_b = [-S sigma ; 0] for source strengths sigma (n_body,) or (n_body, k)."""
        rhs = -self.source_influence @ sigma
        pad = np.zeros((self.n_kutta,) + rhs.shape[1:])
        return np.concatenate([rhs, pad], axis=0)
