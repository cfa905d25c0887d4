"""Balanced truncation of the wake-only system: a reduced wake that is not built from eigenvectors.

Why: the wake-only transition T (rotorcore.mrom) is close to a delay line (each strip's shed strength is
convected row by row for two revolutions) with a dense rank-n_kutta Kutta feedback.  Its eigenvectors are
global along the wake and strongly non-normal (condition numbers up to 1e6), so the paper's truncation to the
r eigenmodes of largest |z| keeps modes whose contributions cancel, and the error does not fall steadily with
r (tests/test_mrom.py, benchmarks/bench_mrom.py).  Balanced truncation (Moore 1981; square-root form,
Tombs & Laub 1987) keeps instead the r state directions that are at once most reachable from the Kutta
input and most visible in the body potential, with the a-priori bound on the transfer-function error

    || G - G_r ||_inf <= 2 (sigma_{r+1} + ... + sigma_n)       (sigma = Hankel singular values).

System (same blocks as rotorcore.mrom):  Phi_w^{n+1} = T Phi_w^n + P_K u_K^n,   y^n = -A11^{-1} A12 Phi_w^n
(the wake part of the body/Kutta potential).  Gramians from the Stein equations
    P = T P T^T + P_K P_K^T,          Q = T^T Q T + C^T C,     C = -A11^{-1} A12,
factors P = L_p L_p^T, Q = L_q L_q^T, SVD L_q^T L_p = U S E^T, and the biorthogonal projection on the r
leading singular pairs
    V_r = L_p E_r S_r^{-1/2} (right),   W_r = L_q U_r S_r^{-1/2} (left),   W_r^T V_r = I,   Z_r = W_r^T T V_r.
With the blade-phasing restriction (``phasing``) all of this is done on E_b^T T E_b, E_b the orthonormal
basis of the wake vectors with that phasing, and V_r, W_r are lifted back with E_b.

``BalancedBasis.real_form`` has the signature of ``WakeEigenbasis.real_form``, so ``mrom.ModalWake`` and
``aeroelastic3d.modal_wake_space`` take either; with the static correction Phi_w = H u + V_r c the steady
state stays exact for any r (the same algebra as for eigenvectors: only W_r^T V_r = I is used).

Cost: two Stein solves by Smith's squared iteration (sharing the squared powers of T), O(n^3) per dense
doubling, about 15 doublings for the hover wake (|z|max ~ 0.999); T^(2^k) keeps single entries outside its
n_kutta 2^k dense rows, so the first 7-8 doublings multiply the other rows as a sparse matrix (``_RowSplit``:
the Stein solves 1.5 x faster, ``benchmarks/bench_stein.py``, the whole basis 1.37 x,
``benchmarks/bench_root_tracking.py --baseline c029487``); with the blade-phasing restriction
n = n_wake / N_b (1,440 at the paper's panelling: 8.6 s on one core, 6 s of it the two gramians; the
spectral radius, an eigvals of T, 1.6 s, is most of the rest).  The long 0.25-deg wakes would need a low-rank
(ADI / Krylov) gramian: not written, so this is for the default discretisation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp

from .mrom import WakeOnlySystem


@dataclass(frozen=True, eq=False)
class BalancedBasis:
    """Right/left balanced directions of the wake-only system, strongest first.

    right, left : (n_wake, k) real with left^T right = I;  hankel : (n,) all Hankel singular values,
    decreasing (of T / scale);  transition : (k, k) left^T T right of the system the basis was built from;
    method : "balanced".
    """

    right: np.ndarray
    left: np.ndarray
    hankel: np.ndarray
    transition: np.ndarray
    method: str = "balanced"
    spectral_radius: float = float("nan")    # max |z| of the (phasing-restricted) wake-only system
    scale: float = 1.0                       # gamma of the scaled gramians (1: the plain balanced truncation)

    @property
    def n_available(self) -> int:
        return self.right.shape[1]

    def n_kept(self, n_modes: int) -> int:
        return int(min(max(n_modes, 0), self.n_available))

    def real_form(self, n_modes: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(V_r, W_r, Z_r = W_r^T T V_r), shapes (n_wake, r), (n_wake, r), (r, r), r = n_kept(n_modes)."""
        r = self.n_kept(n_modes)
        return self.right[:, :r], self.left[:, :r], self.transition[:r, :r]

    def error_bound(self, n_modes: int) -> float:
        """2 (sigma_{r+1} + ... + sigma_n): bound on the H-infinity error of the r-state model (no static
        correction), in the units of the output map."""
        return float(2.0 * self.hankel[self.n_kept(n_modes):].sum())


class _RowSplit:
    """The products a @ y and a.T @ y of a square matrix whose rows are split into those with few nonzeros
    (at most ``cap``, stored CSR) and the dense rest (BLAS).  The wake transition T is a delay line with
    n_kutta dense Kutta rows, so T^(2^k) has about n_kutta 2^k dense rows and single entries elsewhere:
    the first Smith doublings cost a fraction of a dense product (``_stein_pair``).  Same arithmetic as the
    dense products, up to rounding order."""

    def __init__(self, a: np.ndarray, cap: int):
        nnz = np.count_nonzero(a, axis=1)
        self.n = a.shape[0]
        self.sparse_rows, self.dense_rows = np.flatnonzero(nnz <= cap), np.flatnonzero(nnz > cap)
        self.sparse = sp.csr_matrix(a[self.sparse_rows])
        self.dense = a[self.dense_rows]

    def __matmul__(self, y: np.ndarray) -> np.ndarray:
        out = np.empty((self.n, y.shape[1]))
        out[self.sparse_rows] = self.sparse @ y
        out[self.dense_rows] = self.dense @ y
        return out

    def transpose_matmul(self, y: np.ndarray) -> np.ndarray:
        return self.sparse.T @ y[self.sparse_rows] + self.dense.T @ y[self.dense_rows]


def _products(ak: np.ndarray, sparse_fraction: float):
    """(ak @ y, ak.T @ y) as functions: through a ``_RowSplit`` of ak or of ak.T (the one with fewer dense
    rows: T^(2^k) has the dense rows, its transpose, the observability gramian's, dense columns) while some
    row has at most sparse_fraction n nonzeros; plain dense products otherwise."""
    cap = int(sparse_fraction * ak.shape[0])
    dense_rows = [int(np.sum(np.count_nonzero(m, axis=1) > cap)) for m in (ak, ak.T)]
    if cap < 1 or min(dense_rows) == ak.shape[0]:
        return (lambda y: ak @ y), (lambda y: ak.T @ y)
    if dense_rows[0] <= dense_rows[1]:
        split = _RowSplit(ak, cap)
        return split.__matmul__, split.transpose_matmul
    split = _RowSplit(ak.T, cap)
    return split.transpose_matmul, split.__matmul__


def _stein(a: np.ndarray, q: np.ndarray, tol: float = 1e-13, max_doublings: int = 60) -> np.ndarray:
    """X = a X a^T + q for a Schur-stable a, by Smith's squared iteration X <- X + a_k X a_k^T, a_k <- a_k^2
    (X after k steps sums the first 2^k terms of the series q + a q a^T + ...); 3 products per doubling.
    Raises ValueError if it does not converge (a not stable)."""
    return _stein_pair(a, q, None, tol, max_doublings)[0]


def _stein_pair(a: np.ndarray, q_reach: np.ndarray | None, q_obs: np.ndarray | None, tol: float = 1e-13,
                max_doublings: int = 60,
                sparse_fraction: float = 0.0625) -> tuple[np.ndarray | None, np.ndarray | None]:
    """(P, Q) with P = a P a^T + q_reach and Q = a^T Q a + q_obs (None: that one is not wanted), both by
    Smith's squared iteration with the powers a_k = a^(2^k) shared: 5 products per doubling for the pair
    instead of 6.  Each stops when its increment falls below tol of its size.  Raises ValueError if either
    does not converge (a not stable).
    sparse_fraction : rows of a_k with at most this fraction of nonzeros are multiplied as a sparse matrix
        (``_RowSplit``; 0 for dense products throughout).  On the hover wake (n = 1,440, 15 doublings) the
        first 7-8 doublings then cost a fraction of a dense one: the gramians 1.5 x faster, the same to 5e-16
        (``benchmarks/bench_stein.py``)."""
    xs = {name: np.array(x, dtype=float, copy=True) for name, x in (("p", q_reach), ("q", q_obs))
          if x is not None}
    pending = list(xs)
    ak = np.array(a, dtype=float, copy=True)
    for _ in range(max_doublings):
        left, left_t = _products(ak, sparse_fraction)       # y -> a_k y and y -> a_k^T y
        for name in list(pending):
            x = xs[name]
            with np.errstate(over="ignore", invalid="ignore"):
                # a_k x a_k^T = a_k (a_k x^T)^T and a_k^T x a_k = a_k^T (a_k^T x^T)^T, for any x
                inc = left(left(x.T).T) if name == "p" else left_t(left_t(x.T).T)
            x += inc
            size = np.abs(x).max()
            if not np.isfinite(size):
                pending = ["diverged"]
                break
            if np.abs(inc).max() <= tol * size:
                xs[name] = 0.5 * (x + x.T)
                pending.remove(name)
        if not pending:
            return xs.get("p"), xs.get("q")
        if pending == ["diverged"]:
            break
        with np.errstate(over="ignore", invalid="ignore"):
            ak = left(ak)
    raise ValueError("the Stein equation of the wake gramian did not converge (is the wake-only system stable, "
                     "all |z| < 1?)")


def _psd_factor(x: np.ndarray, rel_tol: float = 1e-14) -> np.ndarray:
    """L with L L^T = x for a symmetric positive semi-definite x (eigen-factor; tiny/negative modes dropped)."""
    w, v = la.eigh(x)
    keep = w > rel_tol * max(w.max(), 1e-300)
    return v[:, keep] * np.sqrt(w[keep])


def square_root_projection(lp: np.ndarray, lq: np.ndarray, n_modes: int | None, subspace: np.ndarray | None = None,
                           keep_tol: float = 1e-14) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The square-root balancing projection from gramian factors P = L_p L_p^T, Q = L_q L_q^T (Tombs & Laub):
    SVD L_q^T L_p = U S E^T, V = L_p E_r S_r^{-1/2}, W = L_q U_r S_r^{-1/2} (W^T V = I), lifted by ``subspace``
    (the blade-phasing basis E, or None).  r = n_modes, at most the singular values above keep_tol of the largest
    (a zero one cannot be inverted); n_modes None keeps those above 1e-12.  Returns (V, W, all singular values)."""
    u, s, vt = la.svd(lq.T @ lp, full_matrices=False)
    k = int(np.sum(s > 1e-12 * s[0])) if n_modes is None else int(min(n_modes, np.sum(s > keep_tol * s[0])))
    scale = 1.0 / np.sqrt(s[:k])
    right = (lp @ vt[:k].T) * scale
    left = (lq @ u[:, :k]) * scale
    if subspace is not None:
        right, left = subspace @ right, subspace @ left
    return right, left, s


def _phasing_weights(n_blades: int, phasing: str) -> np.ndarray:
    """The blade weights of a phasing (unit norm): E = kron(weights[:, None], I)."""
    if phasing == "collective":
        signs = np.ones(n_blades)
    elif phasing == "differential":
        if n_blades != 2:
            raise ValueError(f"differential phasing needs 2 blades, got {n_blades}")
        signs = np.array([1.0, -1.0])
    else:
        raise ValueError(f"phasing must be 'collective', 'differential' or None, got {phasing!r}")
    return signs / np.sqrt(n_blades)


def phasing_subspace(n_blades: int, n_per_blade: int, phasing: str | None) -> np.ndarray | None:
    """Orthonormal basis E (N_b n, n) of the wake (or Kutta) vectors with a blade phasing: "collective" (the
    same strengths on every blade), "differential" (two blades, opposite strengths) or None (no restriction).
    Vectors are blade-major (blade 0's n values first), the layout of rotorcore.aero.discrete."""
    if phasing is None:
        return None
    return np.kron(_phasing_weights(n_blades, phasing)[:, None], np.eye(n_per_blade))


def phasing_restrict(matrix: np.ndarray, n_blades: int, phasing: str | None, rows: bool = True,
                     columns: bool = True) -> np.ndarray:
    """E^T M E (rows and columns), E^T M (rows) or M E (columns) with E = ``phasing_subspace`` of the matching
    size, as weighted sums of the blade blocks of M instead of dense products with E (which is mostly
    zeros): for the wake transition of the paper's panelling about 0.1 s instead of 1 s.  phasing None: M."""
    m = np.asarray(matrix, dtype=float)
    if phasing is None:
        return m
    w = _phasing_weights(n_blades, phasing)
    if columns:
        n = m.shape[1] // n_blades
        m = sum(wk * m[:, k * n:(k + 1) * n] for k, wk in enumerate(w))
    if rows:
        n = m.shape[0] // n_blades
        m = sum(wk * m[k * n:(k + 1) * n] for k, wk in enumerate(w))
    return m


def balanced_basis(wake: WakeOnlySystem, n_modes: int | None = None, *, n_blades: int = 1,
                   phasing: str | None = None, output: np.ndarray | None = None,
                   stability_margin: float = 1e-3) -> BalancedBasis:
    """Square-root balanced truncation of the wake-only system (dense; n_wake up to a few thousand).

    n_modes : directions kept (default: all with a Hankel singular value above 1e-12 of the largest).
    n_blades, phasing : restrict the state to the blade phasing of the perturbation ("collective": every
        blade's wake the same; "differential": two blades opposite).  The rotor's symmetry maps that subspace
        onto itself, so nothing is lost for that phasing, the gramians are N_b^3 times cheaper, and no state
        is spent on wake patterns the perturbation cannot excite (with the paper's eigenmode selection about
        half of the leading modes of a 2-bladed rotor are differential).
    output : (n_out, n_wake) output map C (default: the body/Kutta potential of the wake, -A11^-1 A12).
    stability_margin : if max |z| >= 1, the gramians are those of T / gamma, gamma = max|z| / (1 - margin)
        (recorded as ``BalancedBasis.scale``; 1 for a stable wake).
    Raises ValueError if the gramians do not converge.
    """
    t = wake.transition_matrix()
    b = wake.kutta_injection.toarray()
    c = -wake.wake_to_body() if output is None else np.asarray(output, dtype=float)
    if wake.n_wake % n_blades or wake.n_kutta % n_blades:
        raise ValueError(f"n_wake = {wake.n_wake} and n_kutta = {wake.n_kutta} must divide by n_blades = {n_blades}")
    e = phasing_subspace(n_blades, wake.n_wake // n_blades, phasing)
    t_s = phasing_restrict(t, n_blades, phasing)
    b_s = phasing_restrict(b, n_blades, phasing)             # wake rows and Kutta columns
    c_s = phasing_restrict(c, n_blades, phasing, rows=False)
    # gramians exist only for a Schur-stable T; if the accumulated last row of a wake puts a few multipliers
    # just outside the unit circle (Table-1 rotor, default decay: |z| = 1.0033 at 1 deg, 1.0002 at 4 deg),
    # balance the scaled system T / gamma with gamma = max|z| / (1 - stability_margin) instead (alpha-shifted
    # balanced truncation): V, W stay a valid biorthogonal projection of the real T, exact with every
    # direction kept.
    radius = float(np.abs(la.eigvals(t_s)).max()) if t_s.shape[0] <= 4000 else 0.0
    gamma = radius / (1.0 - stability_margin) if radius >= 1.0 else 1.0
    try:
        p, q = _stein_pair(t_s / gamma, b_s @ b_s.T, c_s.T @ c_s)
    except ValueError:
        raise ValueError(f"no balanced wake basis: the gramians of the wake-only system did not converge "
                         f"(max |z| = {radius:.6f}, scaled by {gamma:.6f})") from None
    right, left, s = square_root_projection(_psd_factor(p), _psd_factor(q), n_modes, e)
    return BalancedBasis(right=right, left=left, hankel=s, transition=left.T @ wake.apply(right),
                         spectral_radius=radius, scale=gamma)
