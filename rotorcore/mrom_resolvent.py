"""The leading wake eigenmodes of a dense-size wake-only system without its full eigendecomposition.

``rotorcore.mrom.wake_eigenbasis(method="dense")`` computes every left and right eigenvector of the
(n_wake x n_wake) T with ``scipy.linalg.eig`` and keeps the leading n_modes: about 21 s at the paper's panelling
(28 x 10 per blade, 5 deg, n_wake = 2,880; 27 s when it was a quarter of the ``flutter_boundary`` study's CPU),
paid again at every step of an MROM flutter search.  :func:`resolvent_eigenbasis` gives the same modes in
about 3.5 s for the paper's two-bladed rotor (9 s from the whole T's multipliers):

1. all multipliers by ``scipy.linalg.eigvals`` (no Schur vectors), of the blade-phasing blocks of T for a
   symmetric rotor (:func:`blade_symmetric_multipliers`, n_blades times smaller);
2. the n_modes leading ones by :func:`rotorcore.mrom.mode_order` (the paper's largest |z|), grouped into
   clusters of nearly equal multipliers (closer than 1e-8, transitively).  The accumulated last row gives one
   multiplier per strip near its factor f, equal to 1e-11 - 1e-15 on the paper's rotor, where single vectors
   are not determined but their invariant subspace is;
3. per cluster, right and left invariant subspaces by block inverse iteration with the structured resolvent
   (:class:`_Resolvent`: a row recursion plus a 2 n_strips capacitance, never the dense T), started from
   the capacitance's null directions, then the oblique Rayleigh-Ritz of T on them;
4. left vectors biorthonormalised over the kept set (Y^T X = I).

Every kept mode is checked (relative residuals of T x = z x and T^T y = z y below 1e-10, real vectors for real
multipliers, independent vectors); if one fails, steps 2-4 are repeated with clusters at 1e-7, then 1e-6
(clusters closer than their vectors tell apart are then computed as one), and if none resolves, the dense
decomposition is used instead.  The kept vectors are accurate to round-off on both sides, and so are the
dense basis's since it biorthonormalises its left vectors over the kept modes and splits round-off pairs into
two modes (``rotorcore.mrom``; before, over all 2,880 modes, their left residuals were 0.07-1.4 at 11-25 deg,
and at 8, 13, 14 and 19 deg one or two of the 20 kept right vectors were duplicates).  The structural roots of
the coupled MROM-4 / -20 / -40 of the two bases agree within 2e-12 per rev at 7-25 deg, and the basis is
5.4-6.3x faster (``benchmarks/bench_resolvent_basis.py``, one run per pitch).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as la
from scipy.cluster.hierarchy import fcluster, linkage

from rotorcore.aero.discrete import WakeLayout

from rotorcore.mrom import (DENSE_WAKE_LIMIT, WakeEigenbasis, WakeOnlySystem, _biorthonormalise,
                            _paired_triplets, mode_order, wake_eigenbasis)


class _Resolvent:
    """(sigma I - T)^{-1} and its transpose for the wake-only T, well scaled for sigma near the last-row factor f.

    T = S_0 + f E_L E_L^T - P_K G with S_0 the pure row shift (nilpotent) and E_L the last-row selector, so
    sigma I - T = (sigma I - S_0) + U V with U = [P_K, -E_L] (n_wake, 2 n_strips), V = [G; f E_L^T].  The
    delay part (sigma I - S_0)^{-1} is a row recursion with entries sigma^-r (no 1/(sigma - f) pivot, which is
    ~1e12 at the accumulated row's multipliers and would make the Woodbury terms cancel); everything near
    singular sits in the 2 n_strips capacitance C = I + V (sigma I - S_0)^{-1} U.  A multiplier z of T is a
    sigma where C is singular, with right vectors (z I - S_0)^{-1} U c (C c = 0) and left vectors
    (z I - S_0)^{-T} V^T d (C^T d = 0).
    """

    def __init__(self, wake: WakeOnlySystem, sigma: complex):
        lay = wake.panel.layout
        sigma = complex(sigma)
        self.n_strips, self.n_rows = lay.n_strips, lay.n_rows
        self.sigma = sigma.real if sigma.imag == 0.0 else sigma        # real arithmetic for a real cluster
        self.pure_shift = WakeLayout(lay.n_strips, lay.n_rows, 0.0)   # S_0: no last-row self-loop
        last = np.arange(lay.n_strips) * lay.n_rows + lay.n_rows - 1
        e_last = np.zeros((lay.n_wake, lay.n_strips))
        e_last[last, np.arange(lay.n_strips)] = 1.0
        self.u = np.hstack([wake.kutta_injection.toarray(), -e_last])
        self.v = np.vstack([wake.kutta_feedback, lay.last_row_factor * e_last.T])
        self.ru = self.delay(self.u)
        self.rtv = self.delay(self.v.T, transpose=True)
        self.capacitance = np.eye(self.u.shape[1]) + self.v @ self.ru
        self.lu = la.lu_factor(self.capacitance)

    def delay(self, b: np.ndarray, transpose: bool = False) -> np.ndarray:
        """(sigma I - S_0)^{-1} b (``WakeLayout.shift_resolve`` with no last-row factor), or its transpose:
        within each strip y_r = (b_r + y_(r+1)) / sigma, rows backward."""
        if not transpose:
            return self.pure_shift.shift_resolve(self.sigma, b)
        rows = b.reshape((self.n_strips, self.n_rows) + b.shape[1:])
        y = np.empty(rows.shape, dtype=np.result_type(rows, self.sigma, float))
        following = 0.0
        for r in reversed(range(self.n_rows)):
            following = (rows[:, r] + following) / self.sigma
            y[:, r] = following
        return y.reshape(b.shape)

    def solve(self, b: np.ndarray) -> np.ndarray:
        rb = self.delay(b)
        return rb - self.ru @ la.lu_solve(self.lu, self.v @ rb)

    def solve_transpose(self, b: np.ndarray) -> np.ndarray:
        rb = self.delay(b, transpose=True)
        return rb - self.rtv @ la.lu_solve(self.lu, self.u.T @ rb, trans=1)

    def null_starts(self, m: int) -> tuple[np.ndarray, np.ndarray]:
        """Right and left start blocks (n_wake, m) from the m smallest singular directions of C."""
        w_left, _, vh = la.svd(self.capacitance)
        return self.ru @ np.conj(vh[-m:]).T, self.rtv @ np.conj(w_left[:, -m:])


def _blade_fourier_blocks(n_blades: int) -> list[np.ndarray]:
    """Columns of the real orthogonal discrete Fourier basis over n_blades blades, grouped by wavenumber: the
    collective vector (k = 0), each cos/sin pair (0 < k < n_blades / 2) and, for an even count, the alternating
    vector (k = n_blades / 2).  For two blades: collective and differential."""
    j = np.arange(n_blades)
    blocks = [np.full((n_blades, 1), 1.0 / np.sqrt(n_blades))]
    for k in range(1, (n_blades + 1) // 2):
        blocks.append(np.sqrt(2.0 / n_blades) * np.column_stack([np.cos(2 * np.pi * k * j / n_blades),
                                                                 np.sin(2 * np.pi * k * j / n_blades)]))
    if n_blades % 2 == 0:
        blocks.append(((-1.0) ** j / np.sqrt(n_blades))[:, None])
    return blocks


def blade_symmetric_multipliers(t: np.ndarray, n_blades: int, coupling_tol: float = 1e-9) -> np.ndarray | None:
    """All eigenvalues of the wake transition T of a rotor of n_blades identical, evenly spaced blades from its
    blade-phasing blocks, or None if T is not blade-symmetric to coupling_tol (relative to max |T|).

    The wake vectors are blade-major (rotorcore.aero.discrete), and the blade-to-blade blocks T_ij of a symmetric
    rotor depend on j - i (mod n_blades) only, so T commutes with the cyclic blade shift and the real Fourier
    vectors over the blades (kron(F_k, I)) span invariant subspaces.  Their blocks are n_blades times smaller;
    eigvals is O(n^3), about 2x faster in all on the paper's two-bladed wake (8.5 -> 4.1 s, n_wake 2,880; the
    off-block coupling is 8e-12 there, the leading 60 multipliers agree with the full eigvals to 1.3e-12)."""
    n = t.shape[0]
    if n_blades < 2 or n % n_blades:
        return None
    m = n // n_blades
    f = np.hstack(_blade_fourier_blocks(n_blades))                     # (N, N), orthogonal
    blocks = t.reshape(n_blades, m, n_blades, m)
    transformed = np.einsum("ia,ipjq,jb->apbq", f, blocks, f).reshape(n, n)
    sizes = [b.shape[1] * m for b in _blade_fourier_blocks(n_blades)]
    edges = np.cumsum([0] + sizes)
    scale = max(np.abs(t).max(initial=0.0), 1e-300)
    z = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        off = np.abs(np.concatenate([transformed[lo:hi, :lo], transformed[lo:hi, hi:]], axis=1))
        if off.size and off.max() > coupling_tol * scale:
            return None
        z.append(la.eigvals(transformed[lo:hi, lo:hi]))
    return np.concatenate(z)


def _clusters(z: np.ndarray, seeds, tol: float) -> list[list[int]]:
    """Groups of indices of z around the seed indices: single-linkage clusters of the points z in the complex
    plane at distance tol * max(1, max |z|) (members chained by steps no longer than that share a group,
    ``scipy.cluster.hierarchy``); each seed is in exactly one group."""
    points = np.column_stack([z.real, z.imag])
    labels = fcluster(linkage(points, method="single"), t=tol * max(1.0, float(np.abs(z).max())),
                      criterion="distance")
    groups = []
    for label in dict.fromkeys(labels[np.asarray(seeds, dtype=int)]):
        groups.append(np.flatnonzero(labels == label).tolist())
    return groups


def _ritz(wake: WakeOnlySystem, x: np.ndarray, y: np.ndarray, real_tol: float):
    """Oblique Rayleigh-Ritz of T on the right/left blocks x, y: (z, right, left) with unit-norm right vectors
    and left^T right = I, and the largest relative residual of either side.  For real blocks, a conjugate pair
    of Ritz values with |Im z| <= real_tol (nearly equal real multipliers that round-off split into a pair) is
    returned as two real modes: the real and imaginary parts of its vector, which span the same invariant
    subspace, with multiplier Re z.  The residual is that of the Ritz pairs before this conversion, i.e. of the
    invariant subspace; the conversion itself changes the pair's 2 x 2 real block [[a, b], [-b, a]] by its
    b = Im z, at most real_tol, the tolerance below which a multiplier counts as real (as the dense basis
    treats it).  Measured on the converted vectors, the residual would be b ||Im v|| / ||Re v||: 3e-10 in the
    last-row cluster of the paper's rotor at 13 deg for a pair with b = 4e-11, which is not an inaccuracy."""
    gram = y.T @ x
    ritz = la.solve(gram, y.T @ wake.apply(x))
    z, s = la.eig(ritz)
    right, left = _ritz_vectors(x, y, gram, s)
    residual = _ritz_residual(wake, right, left, z)
    round_off = (z.imag > 0.0) & (z.imag <= real_tol) if np.isrealobj(ritz) else np.zeros(z.size, dtype=bool)
    if np.any(round_off):
        s = s.astype(complex)
        for k in np.flatnonzero(round_off):
            j = int(np.argmin(np.abs(z - np.conj(z[k])) + np.where(np.arange(z.size) == k, np.inf, 0.0)))
            v = s[:, k].copy()
            s[:, k], s[:, j] = v.real, v.imag
            z[k] = z[j] = z[k].real
        right, left = _ritz_vectors(x, y, gram, s)
    return z, right, left, residual


def _ritz_vectors(x, y, gram, s):
    """Unit-norm right vectors x s and their left vectors with left^T right = I."""
    right = x @ s
    norms = np.linalg.norm(right, axis=0)
    return right / norms, (y @ la.solve(gram.T, la.inv(s).T)) * norms[None, :]


def _ritz_residual(wake, right, left, z) -> float:
    """Largest relative residual ||T v - z v|| / ||v|| of the (unit-norm right, left) Ritz vectors on either side."""
    r_right = np.linalg.norm(wake.apply(right) - right * z, axis=0)
    r_left = np.linalg.norm(wake.apply_transpose(left) - left * z, axis=0) / np.linalg.norm(left, axis=0)
    return float(max(r_right.max(), r_left.max()))


def _cluster_modes(wake: WakeOnlySystem, centre: complex, size: int, residual_tol: float, max_iterations: int,
                   real_tol: float = 0.0):
    """(z, right, left, residual) of one cluster of ``size`` nearly equal multipliers about ``centre``: block
    inverse iteration about the centre (shifted by 1e-10), from the capacitance null directions, on the right
    and on the left invariant subspace, with the oblique Rayleigh-Ritz of T after each step; stops when both
    residuals are below residual_tol and returns the best step."""
    # shifted off the multipliers by 1e-10 (relative), well inside the 1e-8 cluster gap, so that the
    # capacitance is not exactly singular for an exactly repeated multiplier
    res = _Resolvent(wake, centre + 1e-10 * max(1.0, abs(centre)))
    x, y = res.null_starts(size)
    best = None
    for _ in range(max_iterations):
        x = la.qr(res.solve(la.qr(x, mode="economic")[0]), mode="economic")[0]
        y = la.qr(res.solve_transpose(la.qr(y, mode="economic")[0]), mode="economic")[0]
        found = _ritz(wake, x, y, real_tol)
        if best is None or found[3] < best[3]:
            best = found
        if found[3] <= residual_tol:
            break
    return best


def _resolvent_modes(wake: WakeOnlySystem, n_modes: int, selection: str, imag_tol: float, n_blades: int = 1,
                     cluster_tols: tuple[float, ...] = (1e-8, 1e-7, 1e-6), residual_tol: float = 1e-10,
                     max_iterations: int = 12):
    """Steps 1-4 of the module docstring: (z, right, left) of the computed modes ordered as the dense basis
    (whole clusters, so possibly more than n_kept(n_modes)), or None if no cluster tolerance of cluster_tols
    (tried in turn, on the same multipliers) resolves every computed mode (the caller then falls back to the
    dense decomposition): see :func:`_modes_for_clusters` for the checks.

    A wider tolerance joins nearby clusters.  That is needed where two clusters are closer than their vectors
    can tell apart: on the paper's rotor at 7 deg a pair 0.99900006 +- 2.1e-8 i sits 6e-8 from a cluster of 8
    within 7.5e-9 of 0.999, and computed apart their left vectors are biorthogonal to the other's right ones
    only to 2e-7 (left residual 5e-8 after the correction); joined at 1e-7 the 11 modes resolve to 5e-14."""
    t = wake.transition_matrix()
    z_all = blade_symmetric_multipliers(t, n_blades)
    if z_all is None:
        z_all = la.eigvals(t)
    scale = max(np.abs(z_all).max(initial=0.0), 1e-300)
    is_real = np.abs(z_all.imag) <= imag_tol * scale
    z_all = np.where(is_real, z_all.real + 0.0j, z_all)
    rep_index = np.flatnonzero(is_real | (z_all.imag > 0.0))
    reps = z_all[rep_index]
    wanted, columns = [], 0
    for k in mode_order(reps, selection):
        if columns >= n_modes:
            break
        wanted.append(int(rep_index[k]))
        columns += 1 if reps[k].imag == 0.0 else 2
    for cluster_tol in cluster_tols:
        try:
            found = _modes_for_clusters(wake, z_all, wanted, selection, imag_tol * scale, imag_tol, cluster_tol,
                                        residual_tol, max_iterations)
        except np.linalg.LinAlgError:    # a singular gram or Ritz eigenvector matrix: not resolved at this tol
            found = None
        if found is not None:
            return found
    return None


def _modes_for_clusters(wake, z_all, wanted, selection, real_tol, imag_tol, cluster_tol, residual_tol,
                        max_iterations):
    """The modes of the clusters (tolerance cluster_tol) of z_all holding the wanted indices, or None if a
    computed mode's relative residual ||T x - z x|| / ||x|| or ||T^T y - z y|| / ||y|| stays above residual_tol
    after max_iterations (100 residual_tol for the left vectors after the final biorthonormalisation), a real
    multiplier got a complex vector, or the right vectors are nearly dependent.

    Clusters are formed over all multipliers, conjugates included: one that touches the real axis (a real
    member, or a pair with a small imaginary part) holds both members of each pair and is computed in real
    arithmetic about its real mean; one in the upper half plane in complex arithmetic, its conjugate by
    conjugation."""
    zs, xs, ys = [], [], []
    for g in _clusters(z_all, wanted, cluster_tol):
        members = z_all[np.array(g)]
        real_group = bool(np.any(members.imag <= 0.0))
        if real_group:                      # closed under conjugation: add any partner the chain missed
            g = sorted(set(g) | {int(np.argmin(np.abs(z_all - np.conj(v)))) for v in members})
            members = z_all[np.array(g)]
        centre = members.mean().real if real_group else members.mean()
        z, x, y, residual = _cluster_modes(wake, centre, members.size, 1e-3 * residual_tol, max_iterations,
                                           real_tol)
        if not residual <= residual_tol:
            return None
        zs.append(z), xs.append(x), ys.append(y)
    z, x, y = np.concatenate(zs), np.hstack(xs), np.hstack(ys)
    real = np.abs(z.imag) <= real_tol
    if np.any(real & (np.abs(x.imag).max(axis=0) > 1e-8)):   # a real multiplier needs a real vector
        return None
    z, x, y = _paired_triplets(z, x, y, imag_tol, dedupe=False, rule=selection)
    # Left vectors of different clusters are biorthogonal to the right ones only to about residual * ||y|| / gap
    # (1e-6 - 2e-3 between the last-row clusters, 1e-8 apart, of the paper's rotor, with ||y|| up to 800):
    # biorthonormalise over the computed set, which mixes mainly the left vectors of nearly equal multipliers,
    # then check that the right vectors are independent and the corrected left vectors still eigenvectors
    if la.svdvals(x)[-1] < 1e-8:
        return None
    y = _biorthonormalise(x, y)
    r_left = np.linalg.norm(wake.apply_transpose(y) - y * z, axis=0) / np.linalg.norm(y, axis=0)
    if not r_left.max() <= 100.0 * residual_tol or np.abs(y.T @ x - np.eye(z.size)).max() > 1e-8:
        return None
    return z, x, y


def resolvent_eigenbasis(wake: WakeOnlySystem, n_modes: int, selection: str = "modulus",
                         imag_tol: float = 1e-10, n_blades: int = 1) -> WakeEigenbasis:
    """The n_kept(n_modes) leading modes of ``wake``'s T (rule ``selection`` of ``mode_order``), left^T right = I,
    as ``wake_eigenbasis(wake, n_modes, method="dense")`` gives them (method "resolvent"); that dense basis
    itself (method "dense") if a mode does not resolve.  Needs n_wake <= DENSE_WAKE_LIMIT (the multipliers come
    from a dense eigvals).  n_blades > 1: the multipliers from the blade-phasing blocks of T
    (:func:`blade_symmetric_multipliers`) when the rotor is blade-symmetric, else from the whole T; the vectors
    are computed on the whole T either way."""
    if wake.n_wake > DENSE_WAKE_LIMIT:
        raise ValueError(f"resolvent_eigenbasis needs a dense-size wake (n_wake <= {DENSE_WAKE_LIMIT}), got "
                         f"{wake.n_wake}: use wake_eigenbasis(method='shift-invert')")
    if n_modes < 1:
        raise ValueError(f"n_modes must be >= 1, got {n_modes}")
    try:
        found = _resolvent_modes(wake, int(n_modes), selection, imag_tol, int(n_blades))
    except np.linalg.LinAlgError:            # a singular gram or Ritz eigenvector matrix: not resolved either
        found = None
    if found is None:
        return wake_eigenbasis(wake, n_modes=n_modes, method="dense", selection=selection, imag_tol=imag_tol)
    z, right, left = found
    r = WakeEigenbasis(z, right, left, "resolvent").n_kept(n_modes)
    return WakeEigenbasis(multipliers=z[:r], right=right[:, :r], left=left[:, :r], method="resolvent")
