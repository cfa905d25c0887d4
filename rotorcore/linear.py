"""Linearisation of the blade equations about equilibrium: M q'' + C(q0) q' + K(q0) q = 0.

M = dR/dq'', C = dR/dq', K = dR/dq of the full residual R = R_struct(q, q', q'') - Q_aero(q, q') at
(q0, 0, 0), by complex step (exact to round-off).  For the strip model the aerodynamic stiffness and damping
are inside C and K; the 3-D panel model adds aerodynamic states (THEORY.md §5.3) on top of these matrices.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .derivatives import complex_step_jacobian


@dataclass(frozen=True)
class LinearSystem:
    """Perturbation equations about an equilibrium: M q'' + C q' + K q = 0 (time psi, per rev)."""

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    pitch: float
    q0: np.ndarray

    @property
    def n_dof(self) -> int:
        return self.M.shape[0]

    def state_matrix(self) -> np.ndarray:
        """A of x' = A x with x = [q, q'] (2n x 2n)."""
        n = self.n_dof
        minv = np.linalg.inv(self.M)
        return np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ self.K, -minv @ self.C]])


def dynamic_residual(blade, aero, pitch, q, q_dot, q_ddot) -> np.ndarray:
    """R(q, q', q'') = R_struct - Q_aero, the nonlinear equations of motion (n_dof,)."""
    return blade.structural_residual(pitch, q, q_dot, q_ddot) - aero.generalized_forces(blade, pitch, q, q_dot)


def linearize(blade, aero, eq) -> LinearSystem:
    """M, C(q0), K(q0) about the equilibrium ``eq`` (anything with ``pitch`` and ``q``)."""
    q0 = np.asarray(eq.q, dtype=float)
    z = np.zeros_like(q0)
    pitch = eq.pitch
    K = complex_step_jacobian(lambda x: dynamic_residual(blade, aero, pitch, x, z, z), q0)
    C = complex_step_jacobian(lambda x: dynamic_residual(blade, aero, pitch, q0, x, z), z)
    M = complex_step_jacobian(lambda x: dynamic_residual(blade, aero, pitch, q0, z, x), z)
    return LinearSystem(M=M, C=C, K=K, pitch=float(pitch), q0=q0)
