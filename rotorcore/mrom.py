"""MROM: reduced-order wake dynamics on the eigenmodes of the wake-only system (paper Eqs. 8-9, 20-21).

Everything here is nondimensional in the panel method's own units (doublet strengths and potentials per
Omega R^2, one discrete step = one wake row = ``dpsi`` of azimuth).  The body/Kutta vector has size
``n_b = n_body + n_kutta``; the wake vector has size ``n_wake = n_strips * n_rows`` (layout of
``rotorcore.aero.discrete``).

Wake-only system (THEORY §5.1, paper Eq. 8-9)
    With u^n = A11^{-1} w_b^n the direct model is
        Phi_w^{n+1} = T Phi_w^n + P u^n,       T = S_h - P A11^{-1} A12 .
    P only copies the Kutta strengths into row 0 of each strip, so P u = P_K u_K with u_K = u[n_body:]
    (n_kutta values) and P_K the (n_wake, n_kutta) injection.  The feedback is the rank-n_kutta product
        T = S_h - P_K G,   G = (A11^{-1} A12)[Kutta rows]   (n_kutta, n_wake),
    so T is applied in O(n_kutta n_wake) without ever forming it (``WakeOnlySystem.apply``).

Multipliers z are the eigenvalues of T itself (not of -T: the paper's Eq. 20 writes "+Z c" because its Z
belongs to the pencil with B_new; here the recursion reads c^{n+1} = Z c^n).

Static correction (Hall 1994; THEORY §5.2)
    H = (I - T)^{-1} P = H_K E_K^T with H_K = (I - T)^{-1} P_K (n_wake, n_kutta).  Because
    I - T = (I - S_h) + P_K G and (I - S_h) is lower bidiagonal per strip (a cumulative sum, with the last row
    divided by 1 - last_row_factor), H_K = (I - S_h)^{-1} P_K (I + G (I - S_h)^{-1} P_K)^{-1} by the
    push-through (Woodbury) identity: one n_kutta x n_kutta solve.

Reduced dynamics (paper Eq. 20-21, corrected signs)
    No correction:     Phi_w ~ X_r c,            c^{n+1} = Z_r c^n + Y_r^T P u^n
    Static correction: Phi_w ~ H u + X_r c,      c^{n+1} = Z_r c^n - Y_r^T H (u^{n+1} - u^n)
    The corrected recursion needs u^{n+1}.  ``ModalWake`` therefore carries the input-shifted modal state
    chat = c + Y_r^T H u (identical information), for which both variants take the same causal form
        chat^{n+1} = Z_r chat^n + B u_K^n,   Phi_w^n = X_r chat^n + D_w u_K^n,
    with B = (I - Z_r) Y_r^T H_K, D_w = (I - X_r Y_r^T) H_K (correction) or B = Y_r^T P_K, D_w = 0 (none).
    ``ModalWake.modal_coordinates`` returns the paper's c.  The direct model has the same form with
    A = T, B = P_K, C_w = I, D_w = 0, which is what lets the coupled system of THEORY §5.3 be assembled from
    ``state_space()`` blocks for either model.

Body recovery: Phi_b^n = A11^{-1}(w_b^n - A12 Phi_w^n) = u^n - A11^{-1} A12 Phi_w^n.

Mode selection (THEORY §5.2, §7.15): ``mode_order`` implements the paper's rule (largest |z|, ties by
smallest |arg z|, conjugate pairs whole; a request that would split a pair keeps one mode more) and, as an
option, the nearest-to-1 rule (smallest |z - 1|), which is what shift-invert Arnoldi about z = 1 computes
cheaply for long wakes.  Measured in tests/test_mrom.py: on the real BEM rotor the largest-|z| truncation
does not converge with r for harmonic input up to 2/rev, the nearest-to-1 truncation does.  T is strongly
non-normal (eigenvalue condition numbers ||x|| ||y|| up to ~1e6), and the slowest-decaying modes include
high-frequency ones (at dpsi = 10 deg and r = 200 the largest-|z| set reaches |arg z|/dpsi = 17/rev, median
5/rev; the nearest-to-1 set stays below 6.3/rev).  At the paper's panelling (28 x 10 per blade, dpsi = 5 deg,
n_wake = 2,880) the dense eigenvector basis is so ill-conditioned that the oblique model with *all* modes
matches the direct transfer function only to ~3e-4, and oblique truncations are erratic (errors of order
1-1e3 for some r); ``ModalWake(projection="orthogonal")`` stays at 1e-13 with all modes and degrades smoothly
(benchmarks/bench_mrom.py --convergence).

Modes are stored in real block-diagonal form: a conjugate pair z = a +- ib with right vector x and left
vector y (y^T x = 1) becomes the columns [Re x, Im x] of X_r, [2 Re y, -2 Im y] of Y_r and the block
[[a, b], [-b, a]] of Z_r, so that Y_r^T X_r = I and all reduced matrices are real.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from rotorcore.aero.discrete import DiscretePanelSystem, WakeLayout


def real_times(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a @ b for a real a (n, k) and a real or complex b (k,) or (k, m).  A complex b is multiplied as its
    (k, 2m) real view (real and imaginary parts interleaved), one real product, instead of promoting a to
    complex: about half the time of ``a @ b`` for the wake-sized products of the root tracking."""
    if np.iscomplexobj(a) or not np.iscomplexobj(b):
        return a @ b
    b = np.ascontiguousarray(b, dtype=complex)
    flat = b.reshape(b.shape[0], -1).view(np.float64)
    return np.ascontiguousarray(a @ flat).view(np.complex128).reshape(a.shape[:-1] + b.shape[1:])


#: wakes up to this many unknowns get a dense T (and dense eigen-decomposition by default)
DENSE_WAKE_LIMIT = 3000


# --------------------------------------------------------------------------------------------------------
# Wake-only system
# --------------------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class WakeOnlySystem:
    """The wake-only recursion Phi_w^{n+1} = T Phi_w^n + P u^n of the paper's Eq. (8)-(9), as an operator.

    Build it with :func:`wake_only_system`.  Shapes: n_b = n_body + n_kutta, n_wake = n_strips * n_rows.

    panel : DiscretePanelSystem          the A11, A12 and wake layout it came from
    a11_lu : (lu, piv)                    scipy.linalg.lu_factor(A11), factorised once
    shift : csr (n_wake, n_wake)          S_h, the wake convection
    kutta_injection : csr (n_wake, n_kutta)   P_K, Kutta strength of strip j -> row 0 of strip j
    kutta_feedback : (n_kutta, n_wake)    G = (A11^{-1} A12)[Kutta rows], so that T = S_h - P_K G
    transition_dense : (n_wake, n_wake) or None   T itself when n_wake <= dense_limit
    """

    panel: DiscretePanelSystem
    a11_lu: tuple
    shift: sp.csr_matrix
    kutta_injection: sp.csr_matrix
    kutta_feedback: np.ndarray
    transition_dense: np.ndarray | None

    # -- sizes ------------------------------------------------------------------------------------------
    @property
    def n_wake(self) -> int:
        return self.panel.layout.n_wake

    @property
    def n_b(self) -> int:
        return self.panel.A11.shape[0]

    @property
    def n_kutta(self) -> int:
        return self.panel.n_kutta

    @property
    def kutta_index(self) -> slice:
        """Position of the Kutta strengths mu_K inside a body/Kutta vector of length n_b."""
        return slice(self.panel.n_body, self.n_b)

    # -- inputs and outputs -----------------------------------------------------------------------------
    def body_input(self, w_b: np.ndarray) -> np.ndarray:
        """u = A11^{-1} w_b for a right-hand side w_b of shape (n_b,) or (n_b, k)."""
        return la.lu_solve(self.a11_lu, w_b)

    def kutta_input(self, u: np.ndarray) -> np.ndarray:
        """u_K = E_K^T u (n_kutta, ...): the only part of u the wake sees, since P u = P_K u_K."""
        return u[self.kutta_index]

    def input_matrix(self) -> sp.csr_matrix:
        """P (n_wake, n_b), the Kutta-to-wake injection of Eq. (8) acting on the whole body vector."""
        return self.panel.layout.kutta_injection_matrix(self.panel.n_body)

    def body_from_wake(self, phi_w: np.ndarray) -> np.ndarray:
        """A11^{-1} A12 Phi_w (n_b, ...) for Phi_w of shape (n_wake,) or (n_wake, k): one dense product + LU solve."""
        return la.lu_solve(self.a11_lu, self.panel.A12 @ phi_w)

    def wake_to_body(self) -> np.ndarray:
        """A11^{-1} A12 (n_b, n_wake) as a dense array: one LU solve on A12 itself (the map that
        ``body_from_wake`` applies, without multiplying A12 by an identity first)."""
        return la.lu_solve(self.a11_lu, self.panel.A12)

    def body_potential(self, phi_w: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Phi_b = u - A11^{-1} A12 Phi_w (body doublets and Kutta strengths), shapes (n_b,) / (n_b, k)."""
        return u - self.body_from_wake(phi_w)

    # -- the transition operator ------------------------------------------------------------------------
    def apply(self, phi_w: np.ndarray) -> np.ndarray:
        """T Phi_w = S_h Phi_w - P_K (G Phi_w) for (n_wake,) or (n_wake, k), O(n_kutta n_wake)."""
        return self.shift @ phi_w - self.kutta_injection @ (self.kutta_feedback @ phi_w)

    def apply_transpose(self, psi: np.ndarray) -> np.ndarray:
        """T^T psi = S_h^T psi - G^T (P_K^T psi) for (n_wake,) or (n_wake, k)."""
        return self.shift.T @ psi - self.kutta_feedback.T @ (self.kutta_injection.T @ psi)

    def step(self, phi_w: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Eq. (8): Phi_w^{n+1} = T Phi_w^n + P u^n, with u^n = A11^{-1} w_b^n of shape (n_b,) or (n_b, k)."""
        return self.apply(phi_w) + self.kutta_injection @ self.kutta_input(u)

    def operator(self) -> spla.LinearOperator:
        """T as a scipy LinearOperator (matvec = apply, rmatvec = apply_transpose)."""
        n = self.n_wake
        return spla.LinearOperator((n, n), matvec=self.apply, rmatvec=self.apply_transpose,
                                   matmat=self.apply, dtype=float)

    def transition_matrix(self) -> np.ndarray:
        """T (n_wake, n_wake) as a dense array (formed on demand if not cached; O(n_wake^2) memory)."""
        if self.transition_dense is not None:
            return self.transition_dense
        return _dense_transition(self.shift, self.kutta_injection, self.kutta_feedback)

    # -- static (quasi-steady) wake ---------------------------------------------------------------------
    def _shift_resolvent(self, b: np.ndarray) -> np.ndarray:
        """(I - S_h)^{-1} b: per strip a cumulative sum over rows, the last row divided by 1 - last_row_factor."""
        lay = self.panel.layout
        one_minus_f = 1.0 - lay.last_row_factor
        if one_minus_f <= 0.0:
            raise ZeroDivisionError("I - S_h is singular for last_row_factor = 1")
        trailing = b.shape[1:]
        x = np.cumsum(b.reshape((lay.n_strips, lay.n_rows) + trailing), axis=1)
        x[:, -1] /= one_minus_f
        return x.reshape(b.shape)

    def static_solve(self, rhs: np.ndarray) -> np.ndarray:
        """(I - T)^{-1} rhs for (n_wake,) or (n_wake, k), by Woodbury on I - T = (I - S_h) + P_K G.

        Falls back to a dense solve (small wakes) or GMRES when last_row_factor = 1 makes I - S_h singular.
        """
        if self.panel.layout.last_row_factor < 1.0:
            k_rhs = self._shift_resolvent(rhs)
            k_p = self._shift_resolvent(self.kutta_injection.toarray())
            capacitance = np.eye(self.n_kutta) + self.kutta_feedback @ k_p
            return k_rhs - k_p @ np.linalg.solve(capacitance, self.kutta_feedback @ k_rhs)
        if self.transition_dense is not None:
            return np.linalg.solve(np.eye(self.n_wake) - self.transition_dense, rhs)
        i_minus_t = spla.LinearOperator((self.n_wake,) * 2, matvec=lambda v: v - self.apply(v), dtype=float)
        cols = rhs.reshape(self.n_wake, -1)
        out = np.empty_like(cols, dtype=float)
        for j in range(cols.shape[1]):
            out[:, j], info = spla.gmres(i_minus_t, cols[:, j], rtol=1e-12, atol=0.0, restart=200, maxiter=200)
            if info != 0:
                raise RuntimeError(f"GMRES for (I - T)^-1 did not converge (info={info})")
        return out.reshape(rhs.shape)

    def static_solve_transpose(self, rhs: np.ndarray) -> np.ndarray:
        """(I - T)^{-T} rhs for (n_wake,) or (n_wake, k), by Woodbury (requires last_row_factor < 1)."""
        lay = self.panel.layout
        one_minus_f = 1.0 - lay.last_row_factor
        if one_minus_f <= 0.0:
            raise ZeroDivisionError("I - S_h is singular for last_row_factor = 1")

        def shift_resolvent_t(b):
            trailing = b.shape[1:]
            y = b.reshape((lay.n_strips, lay.n_rows) + trailing).copy()
            y[:, -1] /= one_minus_f
            return np.flip(np.cumsum(np.flip(y, axis=1), axis=1), axis=1).reshape(b.shape)

        k_rhs = shift_resolvent_t(rhs)
        k_g = shift_resolvent_t(self.kutta_feedback.T)                       # K^T G^T, (n_wake, n_kutta)
        capacitance = np.eye(self.n_kutta) + self.kutta_injection.T @ k_g    # (I + G K P_K)^T
        return k_rhs - k_g @ np.linalg.solve(capacitance, self.kutta_injection.T @ k_rhs)

    def resolvent_solver(self, z: complex):
        """rhs -> (z I - T)^{-1} rhs (real or complex z; rhs (n_wake,) or (n_wake, k)): Woodbury on
        z I - T = (z I - S_h) + P_K G with (z I - S_h)^{-1} from ``WakeLayout.shift_resolve``; the n_kutta
        capacitance is factorised once per z."""
        lay = self.panel.layout
        r_p = lay.shift_resolve(z, self.kutta_injection.toarray())          # (n_wake, n_kutta)
        capacitance = la.lu_factor(np.eye(self.n_kutta) + self.kutta_feedback @ r_p)

        def solve(rhs):
            r_b = lay.shift_resolve(z, rhs)
            return r_b - r_p @ la.lu_solve(capacitance, real_times(self.kutta_feedback, r_b))

        return solve

    def harmonic_wake(self, z: complex, u_kutta: np.ndarray) -> np.ndarray:
        """(z I - T)^{-1} P_K u_K (complex (n_wake,) or (n_wake, k)): the wake's response to u^n = u z^n."""
        r_p = self.panel.layout.shift_resolve(complex(z), self.kutta_injection.toarray())
        capacitance = np.eye(self.n_kutta) + self.kutta_feedback @ r_p
        return r_p @ np.linalg.solve(capacitance, u_kutta)

    def static_correction(self) -> np.ndarray:
        """H_K = (I - T)^{-1} P_K (n_wake, n_kutta); the full H = (I - T)^{-1} P of THEORY §5.2 is H_K E_K^T.

        Paper Eq. (21): G = (A_new + B_new)^{-1} B_21 A11^{-1} = -H A11^{-1}, i.e. G (E1 + E2 q) = H u.
        The steady wake for a constant input u is Phi_w = H_K u_K.
        """
        if self.panel.layout.last_row_factor < 1.0:
            k_p = self._shift_resolvent(self.kutta_injection.toarray())
            capacitance = np.eye(self.n_kutta) + self.kutta_feedback @ k_p
            return np.linalg.solve(capacitance.T, k_p.T).T
        return self.static_solve(self.kutta_injection.toarray())

    def last_row_multipliers(self) -> np.ndarray:
        """First-order estimate of the n_kutta multipliers born from the accumulated last row (complex, (n_kutta,)).

        S_h has the n_kutta-fold eigenvalue f = last_row_factor (right vectors on the last rows, left vectors
        f^r along each strip).  Keeping the full feedback of rows 0..N_r-2 in the steady sense gives
            z ~= f - eig[(I + sum_{r<N_r-1} G_r f^{-r-1})^{-1} G_{N_r-1}] f^{-(N_r-1)},
        with G_r the (n_kutta, n_kutta) block of G acting on row r of every strip.  A negative eigenvalue of
        that matrix (last-row feedback of the same sign) larger than about (1 - f) pushes z above 1: the wake-only
        system is then unstable through its accumulated last row, and 1 - f must be increased.
        """
        lay = self.panel.layout
        f, n_rows = lay.last_row_factor, lay.n_rows
        blocks = self.kutta_feedback.reshape(self.n_kutta, lay.n_strips, n_rows)
        weights = f ** -(np.arange(n_rows - 1) + 1.0)
        steady = np.eye(self.n_kutta) + np.tensordot(blocks[:, :, :-1], weights, axes=([2], [0]))
        return f - np.linalg.eigvals(np.linalg.solve(steady, blocks[:, :, -1])) * f ** -(n_rows - 1.0)

    def static_correction_matrix(self) -> np.ndarray:
        """The full H = (I - T)^{-1} P (n_wake, n_b) = H_K E_K^T (zero body columns); prefer ``static_correction``."""
        full = np.zeros((self.n_wake, self.n_b))
        full[:, self.kutta_index] = self.static_correction()
        return full


def _dense_transition(shift: sp.csr_matrix, kutta_injection: sp.csr_matrix, kutta_feedback: np.ndarray) -> np.ndarray:
    t = shift.toarray()
    rows = kutta_injection.nonzero()[0][np.argsort(kutta_injection.nonzero()[1])]
    t[rows] -= kutta_feedback
    return t


def wake_only_system(panel: DiscretePanelSystem, dense_limit: int = DENSE_WAKE_LIMIT) -> WakeOnlySystem:
    """Eliminate the body from the panel system: the wake-only recursion of Eq. (8)-(9).

    A11 is LU-factorised once; G = E_K^T A11^{-1} A12 costs one transposed LU solve with n_kutta right-hand
    sides and an (n_kutta, n_b) x (n_b, n_wake) product.  T is formed densely only if n_wake <= dense_limit.
    """
    lu = la.lu_factor(panel.A11)
    n_b, n_body = panel.A11.shape[0], panel.n_body
    selector = np.zeros((n_b, panel.n_kutta))
    selector[n_body + np.arange(panel.n_kutta), np.arange(panel.n_kutta)] = 1.0
    kutta_rows_of_inverse = la.lu_solve(lu, selector, trans=1)          # A11^{-T} E_K, (n_b, n_kutta)
    feedback = np.ascontiguousarray(kutta_rows_of_inverse.T @ panel.A12)  # (n_kutta, n_wake)
    shift = panel.layout.shift_matrix()
    injection = panel.layout.kutta_injection_matrix(n_body)[:, n_body:].tocsr()
    dense = _dense_transition(shift, injection, feedback) if panel.layout.n_wake <= dense_limit else None
    return WakeOnlySystem(panel=panel, a11_lu=lu, shift=shift, kutta_injection=injection,
                          kutta_feedback=feedback, transition_dense=dense)


def multipliers_near_one(wake: WakeOnlySystem, k: int = 12, shift: float = 1.005) -> np.ndarray:
    """The k multipliers of T nearest z = shift (complex, (k,)): shift-invert Arnoldi with (shift I - T)^{-1}
    applied by ``WakeOnlySystem.resolvent_solver``, or dense eigvals for small wakes.  The shift sits outside the
    unit circle so that multipliers just outside it are found before the cluster of n_kutta-fold rings just
    inside (a shift of exactly 1 can miss a |z| = 1.002 behind twelve multipliers at 0.999)."""
    n = wake.n_wake
    if n <= max(2 * k + 2, 64):
        z = np.linalg.eigvals(wake.transition_matrix())
        return z[np.argsort(np.abs(z - shift))][:k]
    solve = wake.resolvent_solver(shift)
    inverse = spla.LinearOperator((n, n), matvec=lambda v: -solve(np.asarray(v).ravel()),
                                  dtype=float)                       # OPinv = (T - shift I)^{-1}
    return spla.eigs(wake.operator(), k=min(k, n - 2), sigma=shift, OPinv=inverse, which="LM",
                     return_eigenvectors=False, v0=np.ones(n) / np.sqrt(n), tol=1e-10)


@dataclass(frozen=True)
class LastRowStabilisation:
    """Outcome of :func:`stabilise_last_row`: the system used, its decay 1 - last_row_factor (per step), the
    largest |z| nearest 1 with it, and the decay it started from."""

    system: DiscretePanelSystem
    decay: float
    max_abs_multiplier: float
    initial_decay: float

    @property
    def raised(self) -> bool:
        return self.decay > self.initial_decay


#: what else makes a wake-only system unstable (measured on the Table-1 rotor, 28 x 10 panels: the prescribed
#: fixed-point wake at 0, 0.25 and 0.5 deg collective, |z| 1.011 / 1.002 / 0.9995 whatever the last-row decay;
#: 0.75 deg is stabilised at decay 0.004).  ``bem.hover_prescribed_wake``'s min_wake_thrust floor (2.5e-4 in the
#: pipeline, ``wake.min_thrust_coefficient``) keeps the wake off the rotor plane there
_UNSTABLE_HINT = (" (an unconverged hover wake, or one lying close to the rotor plane at very low thrust, where "
                  "the returning wake passes through the next blade: on the Table-1 rotor below about 0.75 deg "
                  "collective without a floor on the wake's C_T, min_wake_thrust)")


class LastRowMarginError(ValueError):
    """:func:`stabilise_last_row` could not bring the wake-only system inside |z| = ``target``: its largest |z|
    near 1 was ``max_abs_multiplier`` at last-row decay ``decay``.  ``stable`` (|z| < 1 there): the wake-only
    system is stable at that decay, only not by the margin."""

    def __init__(self, message: str, max_abs_multiplier: float, decay: float, target: float):
        super().__init__(message)
        self.max_abs_multiplier = max_abs_multiplier
        self.decay = decay
        self.target = target

    @property
    def stable(self) -> bool:
        return self.max_abs_multiplier < 1.0

    def __reduce__(self):       # picklable with its fields (a stage's error crosses a process boundary)
        return type(self), (str(self), self.max_abs_multiplier, self.decay, self.target)


def _margin_failure(what: str, r: float, d: float, target: float) -> LastRowMarginError:
    if r < 1.0:
        why = ("the wake-only system is stable (|z| < 1) at that decay, only not by the margin: ask for a "
               "smaller margin, or none")
    else:
        why = f"the wake is unstable for another reason than the accumulated last row{_UNSTABLE_HINT}"
    return LastRowMarginError(f"{what} (|z| = {r:.6f} at decay {d:.3g}); {why}", r, d, target)


def stabilise_last_row(panel: DiscretePanelSystem, margin: float = 5e-4, max_decay: float = 0.05,
                       max_iterations: int = 24, growth: float = 4.0) -> LastRowStabilisation:
    """Raise the last-row decay of ``panel`` until the wake-only system has |z| <= 1 - margin near z = 1.

    The accumulated last wake row (``WakeLayout.last_row_factor`` f) carries n_kutta multipliers near f;
    the Kutta feedback of that row through the body shifts them (``WakeOnlySystem.last_row_multipliers``), at
    low collective outwards: the Table-1 rotor's rigid wake has |z| = 1.0013-1.0019 at 1-2 deg with
    f = 1 - 1e-3, an unstable wake that the direct time march and the static correction (1 / (1 - z)) amplify.
    At the 5 deg step the multipliers move almost one for one with f; on fine steps much less (a fifth or less
    at 0.625 deg on a coarse Table-1 rotor).  So the decay d = 1 - f is found by a secant on
    h(d) = max |z| - (1 - margin) from the configured decay, never lowering it: the first step assumes the
    one-for-one slope, later ones the secant's while |z| falls, each at most ``growth`` times the decay, and
    ``max_decay`` itself is tried before giving up.  Only the bookkeeping of the oldest row changes (S_h), not
    A11/A12 nor the steady solution (every row carries mu_K there).
    Raises :class:`LastRowMarginError` (a ValueError) naming the |z| and decay reached if even max_decay does
    not meet the margin or the search does not end in max_iterations.  The margin is on |z| per step: on a
    fine step it asks for more decay per radian (``panel_aero.dynamic_system`` says so in the error).
    """
    if not 0.0 < margin < 0.1:
        raise ValueError(f"last-row margin must lie in (0, 0.1), got {margin!r}")
    lay = panel.layout
    d0 = 1.0 - lay.last_row_factor
    if d0 <= 0.0:
        raise ValueError("stabilise_last_row needs last_row_factor < 1 (a decaying last row)")

    def radius(d):
        layout = WakeLayout(lay.n_strips, lay.n_rows, 1.0 - d)
        system = DiscretePanelSystem(A11=panel.A11, A12=panel.A12, source_influence=panel.source_influence,
                                     layout=layout)
        return system, float(np.abs(multipliers_near_one(wake_only_system(system, dense_limit=0))).max())

    target = 1.0 - margin
    d, (system, r) = d0, radius(d0)
    previous = None
    for _ in range(max_iterations):
        h = r - target
        if h <= 0.0:
            return LastRowStabilisation(system=system, decay=d, max_abs_multiplier=r, initial_decay=d0)
        slope = -1.0                                   # d|z|/d(decay) of a last-row multiplier, first order
        if previous is not None:
            secant = (h - previous[1]) / (d - previous[0])
            # a falling |z| is followed at its own rate: on fine steps the Kutta feedback makes it fall at a
            # fifth of the first-order rate or less (Table-1 rotor, 8 x 4 panels, 0.625 deg: -0.16 to -0.21)
            slope = secant if secant < 0.0 else slope
        previous = (d, h)
        trial = min(d + max(-1.05 * h / slope, 1e-6), growth * d)     # at most growth x the decay per step
        if trial > max_decay:
            if d >= max_decay:
                raise _margin_failure(f"last-row decay would exceed {max_decay:g} to bring the wake-only system "
                                      f"inside |z| = {target:g}", r, d, target)
            trial = max_decay                          # the largest decay allowed is tried before giving up
        d = trial
        system, r = radius(d)
    raise _margin_failure(f"last-row decay search did not reach |z| <= {target:g} in {max_iterations} steps",
                          r, d, target)


# --------------------------------------------------------------------------------------------------------
# Eigenbasis
# --------------------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class WakeEigenbasis:
    """Eigen-triplets of T: T X = X diag(z), Y^T T = diag(z) Y^T, Y^T X = I.

    multipliers : (k,) complex   ordered by :func:`mode_order` (largest |z| first, ties by smallest |arg z|),
                                 a conjugate pair adjacent with Im z > 0 first; k counts both members of a pair
    right, left : (n_wake, k) complex
    method : "dense" or "arnoldi"
    """

    multipliers: np.ndarray
    right: np.ndarray
    left: np.ndarray
    method: str

    @property
    def n_available(self) -> int:
        return self.multipliers.size

    def n_kept(self, n_modes: int) -> int:
        """Number of modes actually kept for a request of n_modes: rounded up by one to keep a pair whole."""
        n = min(n_modes, self.n_available)
        if n < self.n_available and n > 0 and self.multipliers[n - 1].imag > 0.0 \
                and np.isclose(self.multipliers[n], np.conj(self.multipliers[n - 1])):
            n += 1
        return n

    def real_form(self, n_modes: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(X_r, Y_r, Z_r), real, shapes (n_wake, r), (n_wake, r), (r, r) with r = n_kept(n_modes).

        Real block-diagonal form of the leading r modes: Y_r^T X_r = I and T X_r = X_r Z_r.
        """
        r = self.n_kept(n_modes)
        n_wake = self.right.shape[0]
        x_r, y_r, z_r = np.zeros((n_wake, r)), np.zeros((n_wake, r)), np.zeros((r, r))
        i = 0
        while i < r:
            z, x, y = self.multipliers[i], self.right[:, i], self.left[:, i]
            if z.imag > 0.0:
                x_r[:, i], x_r[:, i + 1] = x.real, x.imag
                y_r[:, i], y_r[:, i + 1] = 2.0 * y.real, -2.0 * y.imag
                z_r[i:i + 2, i:i + 2] = [[z.real, z.imag], [-z.imag, z.real]]
                i += 2
            else:
                x_r[:, i], y_r[:, i], z_r[i, i] = x.real, y.real, z.real
                i += 1
        return x_r, y_r, z_r


def mode_order(multipliers: np.ndarray, rule: str = "modulus", tie_digits: int = 12) -> np.ndarray:
    """Indices ordering multipliers for truncation.

    rule "modulus" (the paper's choice, THEORY §5.2): largest |z| first (slowest decay), ties (|z| equal to
    ``tie_digits`` decimals) by smallest |arg z|.  rule "nearest_one": smallest |z - 1| first (slow and
    low-frequency), ties by largest |z|; this is the set shift-invert Arnoldi about z = 1 delivers.
    Conjugates share both keys; among them the one with Im z >= 0 comes first.
    """
    z = np.asarray(multipliers)
    if rule == "modulus":
        primary, secondary = -np.round(np.abs(z), tie_digits), np.abs(np.angle(z))
    elif rule == "nearest_one":
        primary, secondary = np.round(np.abs(z - 1.0), tie_digits), -np.abs(z)
    else:
        raise ValueError(f"rule must be 'modulus' or 'nearest_one', got {rule!r}")
    return np.lexsort((-np.sign(z.imag), secondary, primary))


def _paired_triplets(z, x, y, imag_tol, dedupe, rule):
    """Order computed triplets by :func:`mode_order`, each conjugate pair as (Im z > 0, its conjugate).

    Only representatives (real, or Im z > 0) are kept and the partner is rebuilt by conjugation, so pairs are
    exact.  dedupe : an Arnoldi run may hold one or both members of a pair, or a mode twice; merge
    representatives with equal multipliers and parallel vectors.  A round-off pair becomes two real modes.
    """
    z = np.array(z, dtype=complex)
    scale = max(np.abs(z).max(initial=0.0), 1e-300)
    is_real = np.abs(z.imag) <= imag_tol * scale
    if dedupe:
        flip = (~is_real) & (z.imag < 0.0)
        z = np.where(flip, np.conj(z), z)
        x = np.where(flip[None, :], np.conj(x), x)
        y = np.where(flip[None, :], np.conj(y), y)
        # the same mode found twice: equal multipliers and parallel vectors (nearly equal multipliers with
        # independent vectors, as in the last-row cluster of the paper's rotor, 1e-8 apart, are distinct modes)
        unit = x / np.maximum(np.linalg.norm(x, axis=0), 1e-300)
        keep = np.ones(z.size, dtype=bool)
        for i in range(z.size):
            if keep[i]:
                dup = ((np.abs(z[i + 1:] - z[i]) <= 1e-8 * scale)
                       & (np.abs(np.conj(unit[:, i]) @ unit[:, i + 1:]) >= 1.0 - 1e-6))
                keep[i + 1:] &= ~dup
    else:
        keep = is_real | (z.imag > 0.0)
    # a round-off pair (nearly equal real multipliers that eig returns as z, conj z with 0 < |Im z| <=
    # imag_tol): the real and imaginary parts of x (real parts alone would be the same vector twice: the
    # 8-19 deg duplicates of the paper's rotor) and the left vectors dual to them, 2 Re y and -2 Im y
    x, y = x.astype(complex), y.astype(complex)
    for k in np.flatnonzero(keep & is_real & (z.imag > 0.0)):
        partners = np.flatnonzero(keep & is_real & (z.imag < 0.0))
        if partners.size:
            j = int(partners[np.argmin(np.abs(z[partners] - np.conj(z[k])))])
            if abs(z[j] - np.conj(z[k])) <= imag_tol * scale:
                xk, yk = x[:, k].copy(), y[:, k].copy()
                x[:, k], x[:, j] = xk.real, xk.imag
                y[:, k], y[:, j] = 2.0 * yk.real, -2.0 * yk.imag
                z[j] = z[k] = z[k].real
    z, x, y, is_real = z[keep], x[:, keep], y[:, keep], is_real[keep]
    z = np.where(is_real, z.real + 0.0j, z)
    x = np.where(is_real[None, :], x.real + 0.0j, x)
    y = np.where(is_real[None, :], y.real + 0.0j, y)
    order = mode_order(z, rule)
    cols = []
    for k in order:
        cols.append((k, False))
        if not is_real[k]:
            cols.append((k, True))
    idx = np.array([k for k, _ in cols], dtype=int)
    conj = np.array([c for _, c in cols], dtype=bool)
    out_z = np.where(conj, np.conj(z[idx]), z[idx])
    out_x = np.where(conj[None, :], np.conj(x[:, idx]), x[:, idx])
    out_y = np.where(conj[None, :], np.conj(y[:, idx]), y[:, idx])
    return out_z, out_x, out_y


def _biorthonormalise(right: np.ndarray, left: np.ndarray) -> np.ndarray:
    """Left vectors rescaled/recombined so that left^T right = I: Y^T <- (Y^T X)^{-1} Y^T."""
    gram = left.T @ right
    return np.linalg.solve(gram, left.T).T


def wake_eigenbasis(wake: WakeOnlySystem, n_modes: int | None = None, method: str = "auto", *,
                    selection: str | None = None, tol: float = 1e-12, ncv: int | None = None,
                    extra: int | None = None, imag_tol: float = 1e-10, maxiter: int | None = None) -> WakeEigenbasis:
    """Left and right eigenvectors of the wake-only T (THEORY §5.1), bi-orthonormalised Y^T X = I.

    method : "dense"         scipy.linalg.eig(T, left=True, right=True) on the dense T: all n_wake modes
                             (truncated to n_kept(n_modes) if n_modes is given)
             "arnoldi"       scipy.sparse.linalg.eigs(which="LM") on T and on T^T as LinearOperators
                             (O(n_kutta n_wake) per product): the n_modes largest |z|
             "shift-invert"  eigs with sigma = 1 on T and T^T, (T - I)^{-1} applied by the Woodbury solve of
                             ``static_solve``: the n_modes multipliers nearest z = 1.  Converges in a few
                             restarts where "arnoldi" crawls through the rings of nearly equal |z| of a long wake
             "auto"          "dense" if n_wake <= DENSE_WAKE_LIMIT, else "shift-invert"
    selection : ordering rule of :func:`mode_order`, "modulus" (default) or "nearest_one" (default for
                "shift-invert", whose computed set is the one nearest 1).
    Iterative methods compute n_modes + extra triplets on each side, pair left to right by multiplier and
    bi-orthonormalise the paired set with Y^T <- (Y^T X)^{-1} Y^T; the unpaired tail is dropped.  tol, ncv,
    maxiter are ARPACK controls; imag_tol is the relative |Im z| below which a multiplier counts as real.
    """
    if method == "auto":
        method = "dense" if wake.n_wake <= DENSE_WAKE_LIMIT else "shift-invert"
    if selection is None:
        selection = "nearest_one" if method == "shift-invert" else "modulus"
    if method == "dense":
        z, vl, vr = la.eig(wake.transition_matrix(), left=True, right=True)
        # vl^H T = Z vl^H, so conj(vl) are the left vectors.  All modes: biorthonormalised together.  The kept
        # n_modes: each scaled to y^T x = 1, then biorthonormalised over the kept set only; over all 2,880
        # modes of the paper's wake the gram is so ill-conditioned that the kept left vectors lose their
        # accuracy (residual 0.14 at 11 deg, 1.2 at 25 deg, against 1e-13 over the kept set)
        if n_modes is None:
            left = _biorthonormalise(vr, np.conj(vl))
        else:
            left = np.conj(vl) / np.sum(np.conj(vl) * vr, axis=0)
        z, right, left = _paired_triplets(z, vr, left, imag_tol, dedupe=False, rule=selection)
        if n_modes is not None:
            r = WakeEigenbasis(z, right, left, "dense").n_kept(n_modes)
            z, right = z[:r], right[:, :r]
            left = _biorthonormalise(right, left[:, :r])
        return WakeEigenbasis(multipliers=z, right=right, left=left, method="dense")
    if method not in ("arnoldi", "shift-invert"):
        raise ValueError(f"method must be 'auto', 'dense', 'arnoldi' or 'shift-invert', got {method!r}")
    if n_modes is None:
        raise ValueError(f"method {method!r} needs n_modes")
    n = wake.n_wake
    extra = max(6, n_modes // 4) if extra is None else extra
    k = min(n_modes + extra, n - 2)
    ncv = min(n, max(2 * k + 1, k + 32)) if ncv is None else ncv
    v0 = np.ones(n) / np.sqrt(n)
    shape = (n, n)
    op = spla.LinearOperator(shape, matvec=wake.apply, dtype=float)
    op_t = spla.LinearOperator(shape, matvec=wake.apply_transpose, dtype=float)
    if method == "arnoldi":
        z_r, x = spla.eigs(op, k=k, which="LM", tol=tol, ncv=ncv, v0=v0, maxiter=maxiter)
        z_l, y = spla.eigs(op_t, k=k, which="LM", tol=tol, ncv=ncv, v0=v0, maxiter=maxiter)
    else:
        inv = spla.LinearOperator(shape, matvec=lambda v: -wake.static_solve(v), dtype=float)
        inv_t = spla.LinearOperator(shape, matvec=lambda v: -wake.static_solve_transpose(v), dtype=float)
        z_r, x = spla.eigs(op, k=k, sigma=1.0, OPinv=inv, which="LM", tol=tol, ncv=ncv, v0=v0, maxiter=maxiter)
        z_l, y = spla.eigs(op_t, k=k, sigma=1.0, OPinv=inv_t, which="LM", tol=tol, ncv=ncv, v0=v0,
                           maxiter=maxiter)
    # pair each right triplet with the left one of the same multiplier (or of its conjugate)
    match_tol = 1e-6 * max(1.0, np.abs(z_r).max())
    keep_z, keep_x, keep_y, used = [], [], [], set()
    for i, zi in enumerate(z_r):
        for distance, flip in ((np.abs(z_l - zi), False), (np.abs(np.conj(z_l) - zi), True)):
            j = int(np.argmin(distance))
            if distance[j] <= match_tol and (j, flip) not in used:
                used.add((j, flip))
                yj = np.conj(y[:, j]) if flip else y[:, j]
                keep_z.append(zi)
                keep_x.append(x[:, i])
                keep_y.append(yj / (yj @ x[:, i]))
                break
    z, right, left = _paired_triplets(np.array(keep_z), np.array(keep_x).T, np.array(keep_y).T, imag_tol,
                                      dedupe=True, rule=selection)
    left = _biorthonormalise(right, left)
    r = WakeEigenbasis(z, right, left, method).n_kept(n_modes)
    return WakeEigenbasis(multipliers=z[:r], right=right[:, :r], left=left[:, :r], method=method)


# --------------------------------------------------------------------------------------------------------
# Reduced and direct wake models with one interface
# --------------------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class WakeStateSpace:
    """Blocks of a discrete-time wake model, the same for direct and modal wakes (THEORY §5.3):

        x^{n+1} = A x^n + B u_K^n
        Phi_w^n = C_wake x^n + D_wake u_K^n
        Phi_b^n = u^n + C_body x^n + D_body u_K^n          with u^n = A11^{-1} w_b^n, u_K = u[kutta_index]

    Shapes: A (n_x, n_x), B (n_x, n_kutta), C_wake (n_wake, n_x), D_wake (n_wake, n_kutta),
    C_body (n_b, n_x), D_body (n_b, n_kutta).  For a large direct wake A and C_body are LinearOperators and
    C_wake a sparse identity; modal blocks are dense real arrays.
    """

    A: object
    B: np.ndarray
    C_wake: object
    D_wake: np.ndarray
    C_body: object
    D_body: np.ndarray
    kutta_index: slice


class _WakeModel:
    """Shared stepping interface; subclasses provide the blocks."""

    wake: WakeOnlySystem

    @property
    def n_state(self) -> int:
        raise NotImplementedError

    def step(self, state: np.ndarray, u: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def wake_potential(self, state: np.ndarray, u: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def body_potential(self, state: np.ndarray, u: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def initial(self, u0: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def state_from_wake(self, phi_w: np.ndarray, u: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def state_space(self) -> WakeStateSpace:
        raise NotImplementedError

    def march(self, u_history: np.ndarray, state: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Run the recursion over inputs u_history (n_steps, n_b); returns Phi_b (n_steps, n_b) and the final state.

        Phi_b[n] is the body/Kutta solution at step n; the state starts at ``state`` (default: steady for u[0]).
        """
        u_history = np.asarray(u_history, dtype=float)
        state = self.initial(u_history[0]) if state is None else state
        body = np.empty_like(u_history)
        for n, u in enumerate(u_history):
            body[n], state = self.advance(state, u)
        return body, state

    def advance(self, state: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One time step: (Phi_b^n, state^{n+1}) from (state^n, u^n); same as body_potential then step."""
        return self.body_potential(state, u), self.step(state, u)


class DirectWake(_WakeModel):
    """The full wake (state Phi_w, n_wake unknowns) marched with Eq. (8); body recovered with A11^{-1}."""

    def __init__(self, wake: WakeOnlySystem):
        self.wake = wake
        self._static = None

    @property
    def n_state(self) -> int:
        return self.wake.n_wake

    def _static_map(self) -> np.ndarray:
        if self._static is None:
            self._static = self.wake.static_correction()
        return self._static

    def step(self, state, u):
        """Phi_w^{n+1} = T Phi_w^n + P u^n (Eq. 8)."""
        return self.wake.step(state, u)

    def wake_potential(self, state, u=None):
        return state

    def advance(self, state, u):
        """Body solve then shedding (the original recursion): Phi_w^{n+1} = S_h Phi_w^n + P_K mu_K^n."""
        body = self.body_potential(state, u)
        return body, self.wake.shift @ state + self.wake.kutta_injection @ body[self.wake.kutta_index]

    def body_potential(self, state, u):
        """Phi_b = u - A11^{-1} A12 Phi_w: one (n_b, n_wake) product and one LU solve per step."""
        return self.wake.body_potential(state, u)

    def initial(self, u0):
        """Steady wake for a constant input: Phi_w = H u0 = H_K u0_K."""
        return self._static_map() @ self.wake.kutta_input(u0)

    def state_from_wake(self, phi_w, u=None):
        return np.array(phi_w, dtype=float, copy=True)

    def frequency_response(self, z: complex, u: np.ndarray) -> np.ndarray:
        """Complex Phi_b (n_b,) for the harmonic input u^n = u z^n, z = exp(i omega dpsi), after transients."""
        phi_w = self.wake.harmonic_wake(z, self.wake.kutta_input(u))
        return u - la.lu_solve(self.wake.a11_lu, self.wake.panel.A12 @ phi_w)

    def state_space(self, dense: bool | None = None) -> WakeStateSpace:
        """Blocks A = T, B = P_K, C_wake = I, D_wake = 0, C_body = -A11^{-1} A12, D_body = 0.

        dense : form T and A11^{-1} A12 as arrays (default: if T is cached densely), else LinearOperators.
        """
        w = self.wake
        dense = (w.transition_dense is not None) if dense is None else dense
        n_w, n_b, n_k = w.n_wake, w.n_b, w.n_kutta
        if dense:
            a = w.transition_matrix()
            c_body = -w.wake_to_body()
        else:
            a = w.operator()
            adjoint = (lambda v: -w.panel.A12.T @ la.lu_solve(w.a11_lu, v, trans=1))   # (n_b,) or (n_b, k)
            c_body = spla.LinearOperator((n_b, n_w), matvec=lambda v: -w.body_from_wake(v),
                                         matmat=lambda v: -w.body_from_wake(v), rmatvec=adjoint,
                                         rmatmat=adjoint, dtype=float)
        return WakeStateSpace(A=a, B=w.kutta_injection.toarray(), C_wake=sp.identity(n_w, format="csr"),
                              D_wake=np.zeros((n_w, n_k)), C_body=c_body, D_body=np.zeros((n_b, n_k)),
                              kutta_index=w.kutta_index)


class ModalWake(_WakeModel):
    """MROM wake: r leading eigenmodes of T, with or without the static correction (paper Eq. 20-21).

    basis : WakeEigenbasis; n_modes : modes requested (rounded up by one if that splits a conjugate pair);
    static_correction : use Phi_w = H u + X_r c (default, THEORY §7.15) instead of Phi_w = X_r c.
    The state is chat = c + Y_r^T H u (correction) or c (none), shape (r,); see the module docstring.
    static : precomputed H_K (n_wake, n_kutta) to share between models of one wake (computed if None).
    projection : "oblique" (the paper: eigenvectors X_r, left vectors Y_r, diagonal Z_r in real block form) or
        "orthogonal" (an orthonormal basis Q of the same right-invariant subspace, R = Q^T T Q, projection Q^T:
        a Galerkin model with the same retained multipliers).  The oblique projector X_r Y_r^T of the real
        rotor has norm 1e4-1e6 and its truncations can be far off at small r; the orthogonal one is more
        robust there (tests/test_mrom.py::test_real_rotor_orthogonal_projection).  Both are exact with all
        modes and at steady state with the static correction.
    Attributes: right X_r, left Y_r (n_wake, r), multipliers Z_r (r, r) real block-diagonal, input_map B
    (r, n_kutta), feedthrough D_w (n_wake, n_kutta), body_state_map C_b (n_b, r), body_feedthrough D_b.
    """

    def __init__(self, wake: WakeOnlySystem, basis: WakeEigenbasis, n_modes: int, static_correction: bool = True,
                 static: np.ndarray | None = None, projection: str = "oblique"):
        self.wake = wake
        self.static_correction = bool(static_correction)
        self.projection = projection
        x_r, y_r, z_r = basis.real_form(n_modes)
        if projection == "orthogonal":
            # same invariant subspace, orthonormal basis: T Q = Q R exactly, projection Q^T instead of Y_r^T
            x_r, _ = np.linalg.qr(x_r)
            y_r = x_r
            z_r = x_r.T @ wake.apply(x_r)
        elif projection != "oblique":
            raise ValueError(f"projection must be 'oblique' or 'orthogonal', got {projection!r}")
        self.right, self.left, self.multipliers = x_r, y_r, z_r
        self.n_modes = z_r.shape[0]
        eye_r = np.eye(self.n_modes)
        if self.static_correction:
            h_k = wake.static_correction() if static is None else static
            self.static = h_k
            y_h = y_r.T @ h_k                                         # (r, n_kutta)
            self.input_map = (eye_r - z_r) @ y_h
            self.feedthrough = h_k - x_r @ y_h                        # (I - X_r Y_r^T) H_K
            self._y_h = y_h
        else:
            self.static = None
            self.input_map = np.asarray(y_r.T @ wake.kutta_injection.toarray())
            self.feedthrough = np.zeros((wake.n_wake, wake.n_kutta))
            self._y_h = np.zeros((self.n_modes, wake.n_kutta))
        self.body_state_map = -wake.body_from_wake(x_r)               # (n_b, r)
        self.body_feedthrough = -wake.body_from_wake(self.feedthrough)  # (n_b, n_kutta)
        # [Phi_b - u; chat^{n+1}] = [[C_b, D_b], [Z_r, B]] [chat; u_K]: one product per step in ``advance``
        self._stacked = np.block([[self.body_state_map, self.body_feedthrough], [self.multipliers, self.input_map]])

    @property
    def n_state(self) -> int:
        return self.n_modes

    def step(self, state, u):
        """chat^{n+1} = Z_r chat^n + B u_K^n (equivalent to Eq. 20 with the corrected sign of Z)."""
        return self.multipliers @ state + self.input_map @ self.wake.kutta_input(u)

    def wake_potential(self, state, u=None):
        """Phi_w = X_r chat + D_w u_K (= H u + X_r c with correction, X_r c without; u only needed with it)."""
        if u is None:
            if self.static_correction:
                raise ValueError("the statically corrected wake potential needs the current input u")
            return self.right @ state
        return self.right @ state + self.feedthrough @ self.wake.kutta_input(u)

    def body_potential(self, state, u):
        """Phi_b = u - A11^{-1} A12 Phi_w from precomputed (n_b, r) and (n_b, n_kutta) maps."""
        return u + self.body_state_map @ state + self.body_feedthrough @ self.wake.kutta_input(u)

    def advance(self, state, u):
        """(Phi_b^n, chat^{n+1}) with a single (n_b + r, r + n_kutta) product."""
        out = self._stacked @ np.concatenate((state, u[self.wake.kutta_index]))
        n_b = self.wake.n_b
        return u + out[:n_b], out[n_b:]

    def modal_coordinates(self, state, u):
        """The paper's c = chat - Y_r^T H u (correction) or chat (none)."""
        return state - self._y_h @ self.wake.kutta_input(u)

    def initial(self, u0):
        """Discrete steady state for a constant input: chat = (I - Z_r)^{-1} B u0_K (c = 0 with correction)."""
        if self.static_correction:
            return self._y_h @ self.wake.kutta_input(u0)
        return np.linalg.solve(np.eye(self.n_modes) - self.multipliers, self.input_map @ self.wake.kutta_input(u0))

    def state_from_wake(self, phi_w, u=None):
        """Oblique projection chat = Y_r^T Phi_w (Y_r^T D_w = 0, so this holds with and without correction)."""
        return self.left.T @ phi_w

    def frequency_response(self, z: complex, u: np.ndarray) -> np.ndarray:
        """Complex Phi_b (n_b,) for the harmonic input u^n = u z^n, z = exp(i omega dpsi), after transients."""
        u_k = self.wake.kutta_input(u)
        state = np.linalg.solve(z * np.eye(self.n_modes) - self.multipliers, self.input_map @ u_k)
        return u + self.body_state_map @ state + self.body_feedthrough @ u_k

    def state_space(self) -> WakeStateSpace:
        """Blocks A = Z_r, B, C_wake = X_r, D_wake, C_body, D_body (dense, real)."""
        return WakeStateSpace(A=self.multipliers, B=self.input_map, C_wake=self.right, D_wake=self.feedthrough,
                              C_body=self.body_state_map, D_body=self.body_feedthrough,
                              kutta_index=self.wake.kutta_index)
