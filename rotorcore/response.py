"""Time response of the linearised perturbation equations (the paper's Figs. 11-16 set-up).

Crank-Nicolson (trapezoid) on x = [q, y = q']:  (E - h/2 A) x^{n+1} = (E + h/2 A) x^n with
E = diag(I, M), A = [[0, I], [-K, -C]] -- the paper's "central difference at n + 1/2".  It conserves the
energy 1/2 y^T M y + 1/2 q^T K q exactly when C is skew and K symmetric (in vacuo).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla


@dataclass(frozen=True)
class TimeResponse:
    """Perturbation history about equilibrium.

    psi : (n+1,) azimuth [rad];  q, q_dot : (n+1, n_dof);  tip_lag, tip_flap : tip perturbation / R;
    tip_torsion : tip twist perturbation [rad]
    """

    psi: np.ndarray
    q: np.ndarray
    q_dot: np.ndarray
    tip_lag: np.ndarray
    tip_flap: np.ndarray
    tip_torsion: np.ndarray


def crank_nicolson_matrices(lin, dpsi: float):
    """(L, R) with L x^{n+1} = R x^n for the structural state x = [q, q']."""
    n = lin.n_dof
    eye, zero = np.eye(n), np.zeros((n, n))
    e = np.block([[eye, zero], [zero, lin.M]])
    a = np.block([[zero, eye], [-lin.K, -lin.C]])
    return e - 0.5 * dpsi * a, e + 0.5 * dpsi * a


def time_response(lin, eq, blade, dpsi: float, n_steps: int, perturbation: float = 0.1,
                  initial_q: np.ndarray | None = None) -> TimeResponse:
    """March from q(0) = perturbation * q0 (or ``initial_q``), q'(0) = 0 for ``n_steps`` steps of dpsi [rad]."""
    if not (dpsi > 0 and np.isfinite(dpsi)):
        raise ValueError(f"dpsi must be a positive time step, got {dpsi!r}")
    if not (isinstance(n_steps, (int, np.integer)) and n_steps >= 1):
        raise ValueError(f"n_steps must be a positive integer, got {n_steps!r}")
    n = lin.n_dof
    q0 = perturbation * np.asarray(eq.q, dtype=float) if initial_q is None else np.asarray(initial_q, float)
    left, right = crank_nicolson_matrices(lin, dpsi)
    step = sla.solve(left, right)
    x = np.empty((n_steps + 1, 2 * n))
    x[0] = np.concatenate([q0, np.zeros(n)])
    for k in range(n_steps):
        x[k + 1] = step @ x[k]
    q, qd = x[:, :n], x[:, n:]
    lag, flap, tors = blade.tip_deflections(q)
    return TimeResponse(psi=dpsi * np.arange(n_steps + 1), q=q, q_dot=qd, tip_lag=lag, tip_flap=flap,
                        tip_torsion=tors)
