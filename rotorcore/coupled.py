"""The coupled discrete-time aeroelastic system of the blade and the panel wake (paper Eqs. 13-19, corrected).

THEORY.md §5.3.  Structural state (q, y = q'), perturbations about equilibrium, time step h = dpsi [rad]:

    q^{n+1} - q^n = (h/2)(y^{n+1} + y^n)
    M (y^{n+1} - y^n)/h + C (y^{n+1} + y^n)/2 + K (q^{n+1} + q^n)/2
        = F_q (q^{n+1} + q^n)/2 + F_y (y^{n+1} + y^n)/2 + F_Phi (Phi_b^{n+1} + Phi_b^n)/2
          + F_Phidot (Phi_b^{n+1} - Phi_b^n)/h
    u^n = A11^{-1} w_b^n,   w_b^n = W_q q^n + W_y y^n                  (source-strength perturbation)
    x^{n+1} = A x^n + B u_K^n                                          (wake: direct T or MROM, ``WakeStateSpace``)
    Phi_b^n = u^n + C_body x^n + D_body u_K^n

M, C, K hold the structure and every aerodynamic term that is not in the panel unknowns (profile drag);
F_q, F_y, F_Phi, F_Phidot are the panel-load sensitivities (the paper's F_A1, F_A4, F_A2, F_A3).
Stacking X = [x, q, y] gives L X^{n+1} = R X^n; its generalised eigenvalues z give s = ln z / h per rev.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from .mrom import real_times


@dataclass(frozen=True)
class PanelLoadLinearization:
    """Sensitivities of the panel aerodynamics about an equilibrium (all perturbation quantities).

    rhs_q, rhs_y : (n_b, n_dof)  d w_b / d q and d w_b / d q'  (w_b = [-S sigma; 0], the body right-hand side)
    force_q, force_y : (n_dof, n_dof)  d Q / d q, d Q / d q' at frozen potentials (geometry, normal rotation,
        kinematic velocity in Bernoulli)
    force_phi, force_phi_rate : (n_dof, n_b)  d Q / d Phi_b and d Q / d Phi_b' (surface velocity and the
        unsteady Bernoulli term)
    a11_solve : callable, b -> A11^{-1} b for (n_b,) or (n_b, k)
    strip_lift_phi, strip_lift_phi_rate : (n_span, n_b) or None  the same sensitivities of the sectional lift
        of blade 0 (the vertical pressure force of each spanwise strip, per rho Omega^2 R^4 / m R like Q):
        for the sectional-lift error of a reduced wake (mrom_convergence); not used by the coupled system
    """

    rhs_q: np.ndarray
    rhs_y: np.ndarray
    force_q: np.ndarray
    force_y: np.ndarray
    force_phi: np.ndarray
    force_phi_rate: np.ndarray
    a11_solve: object
    strip_lift_phi: np.ndarray | None = None
    strip_lift_phi_rate: np.ndarray | None = None


@dataclass(frozen=True)
class CoupledSystem:
    """L X^{n+1} = R X^n with X = [x (n_x wake states), q (n_dof), y (n_dof)]; dense blocks where possible.

    The wake row is explicit, so ``march`` advances x first and then solves only the 2 n_dof structural rows.
    """

    dpsi: float
    n_wake_state: int
    n_dof: int
    wake_A: object                 # (n_x, n_x) array or LinearOperator
    wake_in_q: np.ndarray          # B U_qK   (n_x, n_dof)
    wake_in_y: np.ndarray          # B U_yK
    body_x: object                 # P_s = C_body (n_b, n_x) array or LinearOperator
    body_q: np.ndarray             # P_q (n_b, n_dof)
    body_y: np.ndarray             # P_y
    struct_left: np.ndarray        # (2n, 2n) structural rows at n+1 (q, y columns)
    struct_right: np.ndarray       # (2n, 2n) structural rows at n
    g_plus: np.ndarray             # (n_dof, n_b)  (h/2) F_Phi + F_Phidot
    g_minus: np.ndarray            # (n_dof, n_b)  (h/2) F_Phi - F_Phidot
    g_plus_ps: np.ndarray          # (n_dof, n_x)  G+ P_s, the wake state's direct effect on the loads
    g_minus_ps: np.ndarray         # (n_dof, n_x)  G- P_s

    @property
    def size(self) -> int:
        return self.n_wake_state + 2 * self.n_dof

    def _wake_dense(self):
        if not isinstance(self.wake_A, np.ndarray) or not isinstance(self.body_x, np.ndarray):
            raise ValueError("the wake blocks are operators (large direct wake): use march(), or a modal wake")
        return self.wake_A, self.body_x

    def pencil(self) -> tuple[np.ndarray, np.ndarray]:
        """Dense (L, R) of the stacked system."""
        a, ps = self._wake_dense()
        nx, n = self.n_wake_state, self.n_dof
        left = np.zeros((self.size, self.size))
        right = np.zeros_like(left)
        left[:nx, :nx] = np.eye(nx)
        right[:nx, :nx] = a
        right[:nx, nx:nx + n] = self.wake_in_q
        right[:nx, nx + n:] = self.wake_in_y
        left[nx:, nx:] = self.struct_left
        right[nx:, nx:] = self.struct_right
        # aerodynamic rows: the dynamics rows (last n) see Phi_b = P_s x + P_q q + P_y y at both levels
        dyn = slice(nx + n, nx + 2 * n)
        left[dyn, :nx] = -self.g_plus @ ps
        left[dyn, nx:nx + n] -= self.g_plus @ self.body_q
        left[dyn, nx + n:] -= self.g_plus @ self.body_y
        right[dyn, :nx] = self.g_minus @ ps
        right[dyn, nx:nx + n] += self.g_minus @ self.body_q
        right[dyn, nx + n:] += self.g_minus @ self.body_y
        return left, right

    def multipliers(self) -> tuple[np.ndarray, np.ndarray]:
        """All generalised eigenvalues z of R v = z L v and eigenvectors (dense)."""
        left, right = self.pencil()
        z, v = sla.eig(right, left)
        return z, v

    def _structural_lu(self):
        """LU of the structural rows at n+1 including the body-potential terms that depend on (q, y)^{n+1}."""
        n = self.n_dof
        lhs = self.struct_left.copy()
        lhs[n:, :n] -= self.g_plus @ self.body_q
        lhs[n:, n:] -= self.g_plus @ self.body_y
        return sla.lu_factor(lhs)

    def one_step_matrix(self) -> np.ndarray:
        """Phi with X^{n+1} = Phi X^n, X = [x, q, y], for a dense (modal) wake: the step of ``march`` as one
        (n_x + 2 n_dof) square matrix.  With x^{n+1} = A x + W s, s = [q, y], W = [B U_q, B U_y]:
            s^{n+1} = L^-1 [ E (G- P_s + G+ P_s A) x + (R_s + E (G- P + G+ P_s W)) s ],
        E = [0; I] placing the load rows, P = [P_q, P_y]."""
        if not isinstance(self.wake_A, np.ndarray) or not isinstance(self.body_x, np.ndarray):
            raise TypeError("one_step_matrix needs a dense wake model (the direct wake is an operator)")
        n, n_x = self.n_dof, self.n_wake_state
        lu = self._structural_lu()
        a = self.wake_A
        w = np.hstack([self.wake_in_q, self.wake_in_y])                    # (n_x, 2n)
        p = np.hstack([self.body_q, self.body_y])                          # (n_b, 2n)
        g_minus_ps = self.g_minus @ self.body_x                            # (n, n_x)
        g_plus_ps = self.g_plus @ self.body_x
        from_x = np.zeros((2 * n, n_x))
        from_x[n:] = g_minus_ps + g_plus_ps @ a
        from_s = self.struct_right.copy()
        from_s[n:] += self.g_minus @ p + g_plus_ps @ w
        phi = np.zeros((n_x + 2 * n, n_x + 2 * n))
        phi[:n_x, :n_x], phi[:n_x, n_x:] = a, w
        phi[n_x:, :n_x] = sla.lu_solve(lu, from_x)
        phi[n_x:, n_x:] = sla.lu_solve(lu, from_s)
        return phi

    def march(self, x0: np.ndarray, q0: np.ndarray, y0: np.ndarray, n_steps: int):
        """Advance n_steps; returns (q (n+1, n_dof), y (n+1, n_dof), x_final).

        A dense (modal) wake is marched with the precomputed ``one_step_matrix`` (one small product per step);
        the direct wake (operators) step by step: wake update, body potential, structural solve."""
        n = self.n_dof
        if isinstance(self.wake_A, np.ndarray) and isinstance(self.body_x, np.ndarray):
            phi = self.one_step_matrix()
            states = np.empty((n_steps + 1, phi.shape[0]))
            states[0] = np.concatenate([np.asarray(x0, dtype=float), q0, y0])
            for k in range(n_steps):
                states[k + 1] = phi @ states[k]
            n_x = self.n_wake_state
            return states[:, n_x:n_x + n].copy(), states[:, n_x + n:].copy(), states[-1, :n_x].copy()
        a_mat = self.wake_A
        apply_a = (lambda v: a_mat @ v)
        apply_ps = (lambda v: self.body_x @ v)
        lu = self._structural_lu()
        q = np.empty((n_steps + 1, n))
        y = np.empty((n_steps + 1, n))
        q[0], y[0] = q0, y0
        x = np.asarray(x0, dtype=float)
        phi_x = apply_ps(x)
        for k in range(n_steps):
            x_new = apply_a(x) + self.wake_in_q @ q[k] + self.wake_in_y @ y[k]
            phi_x_new = apply_ps(x_new)
            rhs = self.struct_right @ np.concatenate([q[k], y[k]])
            phi_old = phi_x + self.body_q @ q[k] + self.body_y @ y[k]
            rhs[n:] += self.g_minus @ phi_old + self.g_plus @ phi_x_new
            sol = sla.lu_solve(lu, rhs)
            q[k + 1], y[k + 1] = sol[:n], sol[n:]
            x, phi_x = x_new, phi_x_new
        return q, y, x


def assemble_coupled(structure, aero: PanelLoadLinearization | None, wake_space, dpsi: float,
                     coupling: float = 1.0) -> CoupledSystem:
    """Build the coupled system from a structural ``LinearSystem`` (M, C, K), panel sensitivities and a
    ``rotorcore.mrom.WakeStateSpace`` (direct or modal).  ``coupling`` scales every panel-load term (0 gives
    the structure alone, with the wake driven but not feeding back; used for root identification).
    """
    return coupling_family(structure, aero, wake_space, dpsi)(coupling)


def coupling_family(structure, aero: PanelLoadLinearization | None, wake_space, dpsi: float):
    """``coupling -> assemble_coupled(structure, aero, wake_space, dpsi, coupling)``, with the parts that do
    not depend on the coupling computed once: the source-strength maps A11^-1 dw_b/dq, A11^-1 dw_b/dq' and
    the load maps G+- P_s of the wake state (for the direct wake 2 n_dof adjoint wake-to-body products, the
    costly part of a build).  The panel-load terms are linear in the coupling, so the family's system at
    coupling a holds a times the coupling-1 products (equal to a build at a up to round-off; at a = 1 and 0
    exactly)."""
    if not (dpsi > 0 and np.isfinite(dpsi)):
        raise ValueError(f"dpsi must be a positive time step, got {dpsi!r}")
    n = structure.M.shape[0]
    h = float(dpsi)
    M, C, K = structure.M, structure.C, structure.K
    if aero is None:
        zero_nb = np.zeros((wake_space.D_body.shape[0], n))
        f_q = f_y = np.zeros((n, n))
        f_phi = f_phid = np.zeros((n, zero_nb.shape[0]))
        u_q = u_y = zero_nb
    else:
        f_q, f_y = aero.force_q, aero.force_y
        f_phi, f_phid = aero.force_phi, aero.force_phi_rate
        u_q = aero.a11_solve(aero.rhs_q)
        u_y = aero.a11_solve(aero.rhs_y)
    kx = wake_space.kutta_index
    b = np.asarray(wake_space.B)
    eye = np.eye(n)
    d_body = np.asarray(wake_space.D_body)
    g_plus1 = 0.5 * h * f_phi + f_phid
    g_minus1 = 0.5 * h * f_phi - f_phid
    ps = wake_space.C_body
    if isinstance(ps, np.ndarray):
        g_plus_ps1, g_minus_ps1 = g_plus1 @ ps, g_minus1 @ ps
    else:                                   # LinearOperator: (G P_s)^T = P_s^T G^T, n_dof adjoint products
        g_ps = np.asarray(ps.T @ np.vstack([g_plus1, g_minus1]).T).T
        g_plus_ps1, g_minus_ps1 = g_ps[:n], g_ps[n:]
    fixed = dict(dpsi=h, n_wake_state=b.shape[0], n_dof=n, wake_A=wake_space.A,
                 wake_in_q=b @ u_q[kx], wake_in_y=b @ u_y[kx], body_x=wake_space.C_body,
                 body_q=u_q + d_body @ u_q[kx], body_y=u_y + d_body @ u_y[kx])

    def at(coupling: float = 1.0) -> CoupledSystem:
        a = float(coupling)
        k_eff, c_eff = K - a * f_q, C - a * f_y
        struct_left = np.block([[eye, -0.5 * h * eye], [0.5 * h * k_eff, M + 0.5 * h * c_eff]])
        struct_right = np.block([[eye, 0.5 * h * eye], [-0.5 * h * k_eff, M - 0.5 * h * c_eff]])
        return CoupledSystem(**fixed, struct_left=struct_left, struct_right=struct_right,
                             g_plus=a * g_plus1, g_minus=a * g_minus1,
                             g_plus_ps=a * g_plus_ps1, g_minus_ps=a * g_minus_ps1)

    return at


def continuous_roots(z: np.ndarray, dpsi: float) -> np.ndarray:
    """s = ln z / dpsi (principal branch), per rev; valid for |Im s| < pi / dpsi."""
    return np.log(z.astype(complex)) / dpsi


# ------------------------------------------------------------------------------------------------------
# Structural roots without a full eigen-decomposition: the wake eliminated exactly (Schur complement)
# ------------------------------------------------------------------------------------------------------
def dense_resolvent(a: np.ndarray):
    """(z, rhs) -> (z I - A)^{-1} rhs for a dense A (modal wake): complex Schur form A = Q U Q^H computed
    once, then one triangular solve per call, O(n^2) instead of O(n^3)."""
    u, q = sla.schur(np.asarray(a, dtype=complex), output="complex")
    diag = np.diag(u)

    def solve(z, rhs):
        t = u * -1.0
        t[np.diag_indices_from(t)] = z - diag
        return q @ sla.solve_triangular(t, q.conj().T @ rhs)

    return solve


def shifted_wake_resolvent(wake):
    """(z, rhs) -> (z I - T)^{-1} rhs for the direct wake T = S_h - P_K G (``mrom.WakeOnlySystem``): the
    per-strip row recursion of ``WakeLayout.shift_resolve`` with the rank-n_kutta Kutta feedback added back by
    the Woodbury identity (``WakeOnlySystem.resolvent_solver``).  Cost O(n_wake (k + n_kutta)) per call."""

    last = {}                   # the solver of the last z: Newton asks for two right-hand sides per z

    def solve(z, rhs):
        if last.get("z") != z:
            last["z"], last["solve"] = z, wake.resolvent_solver(z)
        rhs2 = rhs.reshape(rhs.shape[0], -1)
        return last["solve"](rhs2).reshape(rhs.shape)

    return solve


@dataclass(frozen=True)
class StructuralRoot:
    """One structural root of the coupled system: multiplier z, s = ln z / dpsi, label and eigenvector."""

    z: complex
    s: complex
    mode: str
    order: int
    vector: np.ndarray     # (2 n_dof,) [q, y] part
    iterations: int


def _schur_parts(system: CoupledSystem):
    """(L_s, R_s, W, [G+ P_s; G- P_s]) of ``schur_complement``, computed once per system (Newton evaluates
    S(z) many times)."""
    cached = system.__dict__.get("_schur_parts")
    if cached is not None:
        return cached
    n = system.n_dof
    left_s = system.struct_left.copy()
    right_s = system.struct_right.copy()
    left_s[n:, :n] -= system.g_plus @ system.body_q
    left_s[n:, n:] -= system.g_plus @ system.body_y
    right_s[n:, :n] += system.g_minus @ system.body_q
    right_s[n:, n:] += system.g_minus @ system.body_y
    w_in = np.hstack([system.wake_in_q, system.wake_in_y])               # (nx, 2n)
    g_ps = np.vstack([system.g_plus_ps, system.g_minus_ps])              # (2n, nx): [G+ P_s; G- P_s]
    parts = (left_s, right_s, w_in, g_ps)
    system.__dict__["_schur_parts"] = parts     # frozen dataclass: a memo, not a field
    return parts


def schur_complement(system: CoupledSystem, resolvent, z: complex, derivative: bool = False):
    """S(z) (2n x 2n) with det S(z) = 0 at the multipliers of the coupled system that involve the structure:

        S(z) = z L_s - R_s - (z G+ + G-) P_s (z I - A)^{-1} W
    (and dS/dz if ``derivative``).  P_s is the wake-to-body map, W the structural input into the wake."""
    left_s, right_s, w_in, g_ps = _schur_parts(system)
    n = system.n_dof
    r1 = resolvent(z, w_in)
    g_r1 = real_times(g_ps, r1)                                          # [G+ P_s r1; G- P_s r1]
    coup = np.zeros((2 * n, w_in.shape[1]), dtype=complex)
    coup[n:] = z * g_r1[:n] + g_r1[n:]
    s = z * left_s - right_s - coup
    if not derivative:
        return s
    g_r2 = real_times(g_ps, resolvent(z, r1))
    dcoup = np.zeros_like(coup)
    dcoup[n:] = g_r1[:n] - (z * g_r2[:n] + g_r2[n:])
    return s, left_s - dcoup


def refine_root(system: CoupledSystem, resolvent, z0: complex, tol: float = 1e-12, max_iter: int = 40):
    """Newton for the nonlinear eigenproblem S(z) v = 0 from z0: z <- z - mu with mu the eigenvalue of
    S(z) v = mu S'(z) v nearest zero.  Returns (z, v, iterations); raises RuntimeError if it stalls."""
    z = complex(z0)
    for it in range(1, max_iter + 1):
        s, ds = schur_complement(system, resolvent, z, derivative=True)
        mu, vec = sla.eig(s, ds)
        finite = np.isfinite(mu)
        k = int(np.argmin(np.where(finite, np.abs(mu), np.inf)))
        z = z - mu[k]
        if abs(mu[k]) < tol * max(1.0, abs(z)):
            return z, vec[:, k], it
    raise RuntimeError(f"root refinement from z0 = {z0:.6f} did not converge (last step {abs(mu[k]):.2e})")


def track_structural_roots(build, resolvent_of, structure_roots, dpsi: float, n_steps: int = 10,
                           tol: float = 1e-12, select=None, path_tol: float = 1e-8, lost: list | None = None):
    """Structural roots of the coupled system, identified by continuation in the aerodynamic coupling.

    build(alpha) -> CoupledSystem with every panel-load term scaled by alpha; resolvent_of(system) -> the
    wake resolvent.  structure_roots : ``stability.Roots`` of the structure alone (M, C, K incl. profile
    drag) at the same equilibrium; at alpha = 0 their Crank-Nicolson images are exact multipliers of the
    coupled pencil (block-triangular), and each is followed to alpha = 1 with ``refine_root``: n_steps equal
    steps, each started from the last root (a secant predictor sent the first torsion root of the Table-1
    blade at 2 deg into a neighbouring root's basin), refined to ``path_tol`` on the way and to ``tol`` at
    alpha = 1; a step that does not converge, or jumps too far from the last root, is halved.
    select : indices into ``structure_roots`` to follow (default all; each root is followed on its own, so a
    subset gives the same roots).  Returns a list of StructuralRoot, in the order of ``structure_roots``.
    A root the continuation loses (the step halved below 1e-4) raises RuntimeError naming it and the coupling
    reached; with ``lost`` (a list) it is left out instead, (mode, order, message) appended to ``lost``, and
    the other roots are followed on the same systems.
    """
    h = dpsi
    out = []
    cache = {}

    def system_at(a):
        if a not in cache:
            sys_ = build(a)
            cache[a] = (sys_, resolvent_of(sys_))
        return cache[a]

    picked = range(len(structure_roots.s)) if select is None else sorted({int(i) for i in select})
    for i in picked:
        s0, mode, order = structure_roots.s[i], structure_roots.mode[i], structure_roots.order[i]
        z = (1 + s0 * h / 2) / (1 - s0 * h / 2)
        alpha, step, total_it = 0.0, 1.0 / n_steps, 0
        sys_, res = system_at(0.0)
        z, vec, it = refine_root(sys_, res, z, path_tol)
        failure = None
        while alpha < 1.0 - 1e-12:
            a_next = min(1.0, round(alpha + step, 12))
            sys_, res = system_at(a_next)
            last = a_next >= 1.0 - 1e-12
            try:
                z_new, vec_new, it = refine_root(sys_, res, z, tol if last else path_tol)
                ok = abs(z_new - z) < max(0.05, 0.5 * abs(1 - abs(z)) + 0.02)
            except RuntimeError:
                ok = False
            if ok:
                alpha, z, vec = a_next, z_new, vec_new
                total_it += it
            else:
                step *= 0.5
                if step < 1e-4:
                    failure = f"lost the {mode} #{order} root at coupling {alpha:.4f}"
                    break
        if failure is not None:
            if lost is None:
                raise RuntimeError(failure)
            lost.append((str(mode), int(order), failure))
            continue
        out.append(StructuralRoot(z=complex(z), s=complex(np.log(z) / h), mode=mode, order=int(order),
                                  vector=vec, iterations=total_it))
    return out
