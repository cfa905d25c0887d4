"""Root-matched reduced wake: balanced directions plus rational interpolation at the coupled structural roots,
projected in the inner product of the observability gramian (so that the reduced wake stays stable).

Why (benchmarks/reduced_wake_inside_disc.py): the paper's eigenmode MROM and balanced truncation control the
error of the wake's transfer function on the unit circle, but the structural roots of flap 1 and torsion 1 lie
well inside it (|z|^-N_rows up to 270 at the paper's discretisation), where that error is amplified, so no
mode count of either reaches 0.002 per rev on every root.  This basis puts the structural roots themselves
into the projection.

Wake-only system and static correction as in rotorcore.mrom:  Phi_w^{n+1} = T Phi_w^n + P_K u_K^n and, with
the correction, Phi_w = H_K u_K + e, e^{n+1} = T e^n - H_K (u_K^{n+1} - u_K^n).

Tangential interpolation.  For a point z (not a multiplier of T) and a Kutta-input direction b (complex,
n_kutta), let v = (z I - T)^{-1} H_K b (with the static correction; (z I - T)^{-1} P_K b without).  If v (real
and imaginary parts) lies in the span of the right basis V, then for ANY left basis W with W^T V = I the reduced
wake Z = W^T T V reproduces the direct wake's response to u_K = b z^n exactly:
    V (z I - Z)^{-1} W^T H_K b = (z I - T)^{-1} H_K b          (proof: write v = V a; W^T (z I - T) V a = W^T H_K b).
At a coupled structural root z_k with eigenvector [q_k, y_k] the structure drives the wake with
b_k = U_q q_k + U_y y_k (U = Kutta rows of A11^{-1} dw_b/dq, dw_b/dq'), so if V holds v(z_k, b_k), z_k is also an
exact root of the reduced coupled system.  ``rotorcore.aeroelastic3d.root_matched_wake`` finds these points
without the direct roots: it starts from the roots of the structure alone and repeats "interpolate at the
current roots, recompute the roots of the reduced coupled system".  With the z-derivative (z I - T)^{-2} H_K b
matched as well (Hermite, the default) the iteration converges superlinearly, in 5-6 steps.

Stability.  A Galerkin projection (W = V) of the strongly non-normal T can put multipliers outside the unit
circle (measured: |z| = 1.004 with 22 interpolation vectors at 11 deg, time histories off by 30-300 %).  With
the observability gramian Q of the wake (Q = T^T Q T + C^T C, C = -A11^{-1} A12, as in balanced truncation),
T is a contraction in the norm ||x||_Q, and the Q-orthogonal projection W = Q V (V^T Q V)^{-1} inherits that:
||Z a||_{V^T Q V} <= ||a||_{V^T Q V}, so every reduced multiplier has |z| <= 1.  Restricted to the blade phasing
of the perturbation like the balanced basis (rotorcore.mrom_balanced.phasing_subspace).

Cost: one Stein solve for Q (dense, n_wake / N_b unknowns: ~4 s at the paper's panelling), two Woodbury
resolvent solves per root per iteration (O(n_wake (n_rows + n_kutta))), and the small reduced root problems.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la

from .mrom import WakeOnlySystem
from .mrom_balanced import _stein, phasing_restrict, phasing_subspace

#: largest (phasing-restricted) wake for the dense gramian: 8,000 unknowns is ~0.5 GB per dense matrix
DENSE_GRAMIAN_LIMIT = 8000


@dataclass(frozen=True, eq=False)
class GramianInnerProduct:
    """x^T Q y with the observability gramian Q = E Q_s E^T of the wake (E: the blade-phasing subspace or None)."""

    q_sub: np.ndarray
    subspace: np.ndarray | None
    scale: float = 1.0          # gamma: Q is that of T / gamma (1 for a stable wake)

    def apply(self, v: np.ndarray) -> np.ndarray:
        """Q v for (n_wake,) or (n_wake, k)."""
        if self.subspace is None:
            return self.q_sub @ v
        return self.subspace @ (self.q_sub @ (self.subspace.T @ v))


def observability_gramian(wake: WakeOnlySystem, n_blades: int = 1, phasing: str | None = None,
                          output: np.ndarray | None = None, stability_margin: float = 1e-3) -> GramianInnerProduct:
    """Observability gramian of the wake-only system with output C (default -A11^{-1} A12), on the blade-phasing
    subspace (dense).  A wake with max |z| >= 1 gets the gramian of T / gamma, gamma = max|z| / (1 - margin).
    Raises ValueError if the Stein iteration does not converge."""
    t = wake.transition_matrix()
    c = -wake.wake_to_body() if output is None else np.asarray(output, dtype=float)
    if wake.n_wake % n_blades:
        raise ValueError(f"n_wake = {wake.n_wake} must divide by n_blades = {n_blades}")
    size = wake.n_wake // n_blades if phasing is not None else wake.n_wake
    if size > DENSE_GRAMIAN_LIMIT:
        raise ValueError(f"the observability gramian is dense: {size} wake unknowns exceed {DENSE_GRAMIAN_LIMIT} "
                         "(a shorter or coarser wake, or method mrom, which uses Arnoldi)")
    e = phasing_subspace(n_blades, wake.n_wake // n_blades, phasing)
    t_s, c_s = phasing_restrict(t, n_blades, phasing), phasing_restrict(c, n_blades, phasing, rows=False)
    radius = float(np.abs(la.eigvals(t_s)).max())
    gamma = radius / (1.0 - stability_margin) if radius >= 1.0 else 1.0
    try:
        q = _stein(t_s.T / gamma, c_s.T @ c_s)
    except ValueError:
        raise ValueError(f"no observability gramian: the Stein iteration did not converge (max |z| = {radius:.6f})") \
            from None
    return GramianInnerProduct(q_sub=q, subspace=e, scale=gamma)


@dataclass(frozen=True, eq=False)
class ProjectedBasis:
    """A reduced-wake basis used whole: right V (n_wake, r) orthonormal, left W = Q V (V^T Q V)^{-1}, W^T V = I,
    transition Z = W^T T V.  ``real_form`` has the signature of ``WakeEigenbasis.real_form`` (any n_modes returns
    the whole basis: interpolation vectors cannot be truncated).  points : the interpolation points z."""

    right: np.ndarray
    left: np.ndarray
    transition: np.ndarray
    points: np.ndarray
    n_balanced: int = 0
    method: str = "root_matched"

    @property
    def n_available(self) -> int:
        return self.right.shape[1]

    def n_kept(self, n_modes: int | None = None) -> int:
        return self.n_available

    def real_form(self, n_modes: int | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self.right, self.left, self.transition


def interpolation_vectors(wake: WakeOnlySystem, points, kutta_directions,
                          static: np.ndarray | None = None, derivative: bool = False) -> np.ndarray:
    """Real (n_wake, 2 k): [Re v, Im v] of v = (z I - T)^{-1} H_K b per point z and direction b (n_kutta,);
    static : H_K (n_wake, n_kutta) for the statically corrected wake, None for the plain one (P_K instead);
    derivative : also (z I - T)^{-2} H_K b (Hermite: the z-derivative of the response matched too), 4 k columns."""
    inject = wake.kutta_injection.toarray() if static is None else static
    cols = []
    for z, b in zip(points, kutta_directions):
        solve = wake.resolvent_solver(complex(z))
        v = solve(inject @ np.asarray(b, dtype=complex))
        cols += [v.real, v.imag]
        if derivative:
            dv = solve(v)
            cols += [dv.real, dv.imag]
    return np.array(cols).T if cols else np.zeros((wake.n_wake, 0))


def gramian_projection(wake: WakeOnlySystem, vectors: np.ndarray, inner: GramianInnerProduct,
                       points=(), n_balanced: int = 0, rank_tol: float = 1e-10) -> ProjectedBasis:
    """The Q-orthogonal projection onto span(vectors): V orthonormal (directions with singular value below
    rank_tol of the largest dropped), W = Q V (V^T Q V)^{-1}, Z = W^T T V."""
    u, s, _ = la.svd(np.asarray(vectors, dtype=float), full_matrices=False)
    if s.size == 0 or s[0] == 0.0:
        raise ValueError("gramian_projection needs at least one non-zero vector")
    v = u[:, s > rank_tol * s[0]]
    qv = inner.apply(v)
    w = qv @ la.inv(v.T @ qv)
    return ProjectedBasis(right=v, left=w, transition=w.T @ wake.apply(v), points=np.asarray(points, dtype=complex),
                          n_balanced=int(n_balanced))
