"""Band-limited balanced wake: balanced truncation of the wake between the blade's own inputs and loads, with
gramians limited to the structural frequency band (beyond the paper).

Why.  The paper's eigenmode MROM and the plain balanced wake (rotorcore.mrom_balanced) reduce the whole
Kutta-input -> body-potential map of the wake, at every frequency up to the Nyquist rate of the time step.
The blade sees much less of it:
- inputs: the wake is driven only through the Kutta potentials that the blade's motion imposes,
  b = U_q q + U_y q' (U = Kutta rows of A11^{-1} dw_b/dq and A11^{-1} dw_b/dq'), 2 n_dof directions of the
  n_kutta;
- outputs: the structure sees the wake only through the generalised aerodynamic forces,
  Q_wake = (F_phi + F_phi' d/dpsi) C_body Phi_w, C_body = -A11^{-1} A12;
- frequencies: a blade motion at k per rev puts the wake on z = exp(i k dpsi); the coupled roots of interest
  sit at 0.3-3 per rev, the time-step Nyquist rate is 36 per rev at 5 deg.
Measured (rotor of ``mrom_convergence``, 8 deg, default discretisation, 20 states, static correction, max
over strips of the sectional-lift error of the wake-dependent part for unit harmonic pitch at 0.5 / 1 / 2 per
rev): plain balanced 4.5 / 4.3 / 6.9 %, balanced on the ports 2.1 / 5.5 / 2.6 %, band-limited on the ports
(band 4 per rev) 1.1 / 0.9 / 0.5 % (``mrom_convergence``'s mrom_error.csv).  The sectional lift is not one of the balanced outputs, so this is an
out-of-sample check.

System (phasing-restricted like the balanced basis, rotorcore.mrom_balanced.phasing_subspace):
    Phi_w^{n+1} = T Phi_w^n + P_K B u^n,   B = [U_q, W U_y]   (u = [q; q'/W]),
    y^n = C Phi_w^n,                       C = [F_phi; W F_phi'] C_body,
with W = band_per_rev (the largest weight k the rate terms get in the band), so that q and q' / W, and
F_phi and W F_phi', are of one size in the band.  Frequency-limited gramians (Gawronski & Juang 1990, discrete
time; theta = k dpsi):
    P = (1/2 pi) int_{-Theta}^{Theta} R B B^H R^H dtheta,   Q = (1/2 pi) int R^H C^T C R dtheta,
    R(theta) = (exp(i theta) I - T)^{-1},  Theta = band_per_rev dpsi.
For the real system the integral over [-Theta, Theta] is twice the real part of that over [0, Theta]; with
Gauss-Legendre nodes theta_j and weights w_j on [0, Theta]
    P ~= L_p L_p^T,  L_p = [sqrt(w_j / pi) Re R_j B,  sqrt(w_j / pi) Im R_j B]_j      (and L_q alike),
so the gramians come as low-rank factors directly (quadrature balanced truncation), without Stein solves and
whether or not T is Schur-stable.  SVD L_q^T L_p = U S E^T, V = L_p E_r S_r^{-1/2}, W = L_q U_r S_r^{-1/2},
W^T V = I, Z = W^T T V: the projection of ``mrom_balanced``, so ``modal_wake_space`` and the static correction
(steady response exact for every n_modes) take the result unchanged.

Frequency-limited balanced truncation has no a-priori stability guarantee: ``BandBalancedBasis`` carries the
largest reduced multiplier for each count (``reduced_radius``), and callers should refuse a reduced wake with
|z| >= 1.  Measured at the ``paper`` response points (three rotors, 11 and 13 deg): 0.9976-0.9991 with 4
and 20 states, at most 0.9993 over 1-20.

Cost: one dense LU of the (phasing-restricted) transition per node (1,440 unknowns at the paper's panelling:
~0.2 s per node, ~6 s for the default 32 nodes on one core); the basis depends on the linearisation (ports), so
it is built per equilibrium point, like the root-matched wake.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
import scipy.linalg as la

from .mrom import WakeOnlySystem
from .aeroelastic3d import _kutta_input_maps
from .mrom_balanced import BalancedBasis, phasing_restrict, phasing_subspace, square_root_projection

#: largest (phasing-restricted) wake for the dense per-node LU
DENSE_BAND_LIMIT = 8000


@dataclass(frozen=True, eq=False)
class BandBalancedBasis(BalancedBasis):
    """A BalancedBasis (right, left with left^T right = I, ``hankel`` = the band-limited Hankel singular values)
    of the band-limited balanced truncation; ``band_per_rev`` and ``nodes`` as built."""

    method: str = "band_balanced"
    band_per_rev: float = float("nan")
    nodes: int = 0
    reduced_radius: dict = field(default_factory=dict)

    def radius(self, n_modes: int) -> float:
        """max |z| of the reduced transition W_r^T T V_r with the leading n_modes directions."""
        k = self.n_kept(n_modes)
        if k not in self.reduced_radius:
            self.reduced_radius[k] = float(np.abs(la.eigvals(self.transition[:k, :k])).max()) if k else 0.0
        return self.reduced_radius[k]

    def error_bound(self, n_modes: int) -> float:
        """Not available: the twice-the-tail bound of balanced truncation does not hold for band-limited gramians."""
        return float("nan")


def aeroelastic_ports(lin, weight: float) -> tuple[np.ndarray, np.ndarray]:
    """(B, C) of the linear model ``lin`` (rotorcore.aeroelastic3d.PanelLinearModel):
    B (n_kutta, 2 n_dof) = [U_q, weight U_y], the Kutta inputs that the blade's displacement and (scaled)
    velocity impose; C (2 n_dof, n_wake) = [F_phi; weight F_phi'] C_body, the wake's part of the generalised
    aerodynamic forces and of their potential-rate part."""
    if not weight > 0.0:
        raise ValueError(f"the port weight must be positive, got {weight!r}")
    w, loads = lin.wake, lin.loads
    u_q, u_y = _kutta_input_maps(lin)                  # the maps root matching uses for its directions
    inputs = np.hstack([u_q, weight * u_y])
    c_body = -w.wake_to_body()
    outputs = np.vstack([loads.force_phi @ c_body, weight * (loads.force_phi_rate @ c_body)])
    return inputs, outputs


def band_gramian_factors(t: np.ndarray, b: np.ndarray, c: np.ndarray, theta_max: float,
                         nodes: int = 32) -> tuple[np.ndarray, np.ndarray]:
    """Real factors (L_p, L_q) of the frequency-limited gramians of x^{n+1} = t x^n + b u^n, y = c x on the band
    |theta| <= theta_max (0 < theta_max <= pi; pi gives the ordinary gramians of a stable t):
    P ~= L_p L_p^T, Q ~= L_q L_q^T, by Gauss-Legendre quadrature with ``nodes`` nodes on [0, theta_max].
    Shapes: t (n, n), b (n, m), c (p, n) -> L_p (n, 2 nodes m), L_q (n, 2 nodes p)."""
    x, wq = np.polynomial.legendre.leggauss(int(nodes))
    theta = 0.5 * theta_max * (x + 1.0)
    scale = np.sqrt(0.5 * theta_max * wq / np.pi)
    eye = np.eye(t.shape[0])
    reach, observe = [], []
    for th, sc in zip(theta, scale):
        lu = la.lu_factor(np.exp(1j * th) * eye - t)
        r = la.lu_solve(lu, b.astype(complex)) * sc                          # R B
        o = la.lu_solve(lu, c.T.astype(complex), trans=2) * sc               # R^H C^T
        reach += [r.real, r.imag]
        observe += [o.real, o.imag]
    return np.hstack(reach), np.hstack(observe)


def band_limited_basis(wake: WakeOnlySystem, inputs: np.ndarray, outputs: np.ndarray, theta_max: float,
                       n_modes: int | None = None, *, nodes: int = 32, n_blades: int = 1,
                       phasing: str | None = None) -> BandBalancedBasis:
    """Frequency-limited balanced truncation of Phi^{n+1} = T Phi^n + P_K inputs u^n, y = outputs Phi.

    inputs : (n_kutta, m) Kutta-input directions; outputs : (p, n_wake) output map.
    theta_max : the band [rad per time step], 0 < theta_max <= pi; nodes : Gauss-Legendre nodes on [0, theta_max].
    n_modes : directions kept (default: all with a singular value above 1e-12 of the largest).
    n_blades, phasing : the blade-phasing restriction of the state (``mrom_balanced.phasing_subspace``).
    Raises ValueError for a band outside (0, pi), fewer than 2 nodes, or a wake too large for the dense LU.
    """
    if not 0.0 < theta_max <= np.pi:
        raise ValueError(f"the band must lie in (0, pi] rad per time step (up to the Nyquist rate), got {theta_max!r}")
    if int(nodes) < 2:
        raise ValueError(f"band-limited gramians need at least 2 quadrature nodes, got {nodes!r}")
    inputs, outputs = np.asarray(inputs, dtype=float), np.asarray(outputs, dtype=float)
    if inputs.shape[0] != wake.n_kutta or outputs.shape[1] != wake.n_wake:
        raise ValueError(f"inputs must be (n_kutta={wake.n_kutta}, m) and outputs (p, n_wake={wake.n_wake}); got "
                         f"{inputs.shape} and {outputs.shape}")
    if wake.n_wake % n_blades:
        raise ValueError(f"n_wake = {wake.n_wake} must divide by n_blades = {n_blades}")
    e = phasing_subspace(n_blades, wake.n_wake // n_blades, phasing)
    size = wake.n_wake if e is None else e.shape[1]
    if size > DENSE_BAND_LIMIT:
        raise ValueError(f"the band-limited gramians use a dense LU: {size} wake unknowns exceed {DENSE_BAND_LIMIT} "
                         "(a shorter or coarser wake, or method mrom, which uses Arnoldi)")
    t = wake.transition_matrix()
    b = wake.kutta_injection @ inputs
    t_s = phasing_restrict(t, n_blades, phasing)
    b_s = phasing_restrict(b, n_blades, phasing, columns=False)
    c_s = phasing_restrict(outputs, n_blades, phasing, rows=False)
    right, left, s = square_root_projection(*band_gramian_factors(t_s, b_s, c_s, theta_max, nodes), n_modes, e)
    return BandBalancedBasis(right=right, left=left, hankel=s, transition=left.T @ wake.apply(right),
                             band_per_rev=float("nan"), nodes=int(nodes))


def band_balanced_basis(lin, n_modes: int, band_per_rev: float = 4.0, *, nodes: int = 32,
                        n_blades: int = 1) -> BandBalancedBasis:
    """The band-limited balanced wake of a linear model ``lin`` (PanelLinearModel): its aeroelastic ports
    (``aeroelastic_ports`` with weight band_per_rev), the band 0..band_per_rev per rev (theta_max =
    band_per_rev lin.dpsi), the state restricted to ``lin.phasing`` on a rotor of n_blades."""
    if not band_per_rev > 0.0:
        raise ValueError(f"band_per_rev must be positive, got {band_per_rev!r}")
    theta_max = float(band_per_rev) * float(lin.dpsi)
    if theta_max > np.pi:
        raise ValueError(f"band_per_rev = {band_per_rev} is above the Nyquist rate of the time step "
                         f"({np.pi / lin.dpsi:.1f} per rev)")
    inputs, outputs = aeroelastic_ports(lin, float(band_per_rev))
    basis = band_limited_basis(lin.wake, inputs, outputs, theta_max, n_modes, nodes=nodes, n_blades=n_blades,
                               phasing=lin.phasing)
    return replace(basis, band_per_rev=float(band_per_rev), reduced_radius={})
