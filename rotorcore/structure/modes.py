"""Uniform rotating cantilever operators, their mode shapes, and stiffness calibration.

Nondimensional operators on 0 <= x <= 1 (x = r/R), tension T(x) = (1 - x^2)/2:

    flap     EI_y* w'''' - (T w')'       = omega^2 w          w(0) = w'(0) = 0, free tip
    lag      EI_z* v'''' - (T v')' - v   = omega^2 v          v(0) = v'(0) = 0, free tip
    torsion  -[(G + (K_A/K_m)^2 T) phi']' + d_k phi = omega^2 phi,   phi(0) = 0, phi'(1) = 0

with G = GJ*/(k_m/R)^2 and d_k = (K_m2^2 - K_m1^2)/K_m^2 (propeller moment at zero pitch).  They are solved by
a Rayleigh-Ritz method on polynomials that satisfy the essential boundary conditions, the span of
x^2 P_k(2x - 1) in bending and x P_k(2x - 1) in torsion; the natural conditions come out of the weak form.
The basis is the integrated Legendre one (second, resp. first, derivative sqrt(2k + 1) P_k(2x - 1)), whose
stiffness matrix is the identity, and the eigenproblem is solved through the Cholesky factor of the
stiffness part (``_pencil``), not of the mass matrix (condition 1e9).  Convergence is spectral and reaches
round-off: with lambda = 12, 16 -> 24 bending functions change the first five frequencies by 1e-10 and
20 -> 24 by 5e-15 (the x^2 P_k basis through the mass matrix's Cholesky factor stalled at 1e-9); 24 functions
give the reference table to 3e-7, its own accuracy.

The same Ritz discretisation is used to calibrate stiffnesses from target frequencies and to build the
mode shapes of the Galerkin model, so the model's zero-pitch in-vacuo frequencies equal the targets.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
from numpy.polynomial import Legendre
from scipy.optimize import brentq

RITZ_SIZE = 24


def gauss_points(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on [0, 1]."""
    t, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (t + 1.0), 0.5 * w


def tension(x: np.ndarray) -> np.ndarray:
    """Centrifugal tension T(x) = (1 - x^2)/2, in units of m Omega^2 R^2."""
    return 0.5 * (1.0 - x ** 2)


def _ritz_functions(root_power: int, size: int) -> list[Legendre]:
    """Integrated Legendre functions: f_k^(p) = sqrt(2k + 1) P_k(2x - 1) with f_k, ..., f_k^(p-1) zero at the
    root (p = root_power).  The same span as x^p P_k(2x - 1), k < size, with an orthonormal p-th derivative,
    so the stiffness matrix int f_i^(p) f_j^(p) is the identity (see ``bending_eigen``)."""
    return [np.sqrt(2.0 * k + 1.0) * Legendre.basis(k, domain=[0.0, 1.0]).integ(root_power, lbnd=0.0)
            for k in range(size)]


@functools.lru_cache(maxsize=32)
def _ritz_series(root_power: int, size: int, derivative: int) -> np.ndarray:
    """Legendre coefficients (in t = 2x - 1) of the ``derivative``-th derivative of every Ritz function,
    as the columns of one (degree + 1, size) array (read-only; built once per basis)."""
    series = [f.deriv(derivative).coef if derivative else f.coef for f in _ritz_functions(root_power, size)]
    out = np.zeros((max(len(c) for c in series), size))
    for k, c in enumerate(series):
        out[:len(c), k] = c
    out.setflags(write=False)
    return out


def ritz_values(root_power: int, size: int, x: np.ndarray, derivatives: int = 2) -> np.ndarray:
    """Values and derivatives of the Ritz functions at x: array (derivatives+1, size, len(x)).

    One ``numpy.polynomial.legendre.legval`` per derivative over all functions at once (the mode shapes are
    evaluated at every panel centroid many times per linearisation)."""
    x = np.asarray(x, dtype=float)
    t = 2.0 * x - 1.0
    return np.stack([np.polynomial.legendre.legval(t, _ritz_series(root_power, size, d)).reshape(size, len(x))
                     for d in range(derivatives + 1)])


@dataclass(frozen=True)
class RitzOperators:
    """Ritz matrices of one direction: mass, curvature (or slope) stiffness, tension stiffness."""

    mass: np.ndarray          # int f_i f_j
    stiffness: np.ndarray     # bending: int f_i'' f_j'' ; torsion: int f_i' f_j'
    tension: np.ndarray       # int T f_i' f_j'
    root_power: int

    @property
    def size(self) -> int:
        return self.mass.shape[0]


def _operators(root_power: int, size: int) -> RitzOperators:
    x, w = gauss_points(2 * size + 8)
    f = ritz_values(root_power, size, x)
    stiff_order = 2 if root_power == 2 else 1
    mass = (f[0] * w) @ f[0].T
    stiffness = (f[stiff_order] * w) @ f[stiff_order].T
    tens = (f[1] * (w * tension(x))) @ f[1].T
    return RitzOperators(mass, stiffness, tens, root_power)


def bending_operators(size: int = RITZ_SIZE) -> RitzOperators:
    """Ritz matrices for cantilever bending (twice-integrated Legendre functions, the span of x^2 P_k(2x-1))."""
    return _operators(2, size)


def torsion_operators(size: int = RITZ_SIZE) -> RitzOperators:
    """Ritz matrices for torsion fixed at the root (integrated Legendre functions, the span of x P_k(2x-1))."""
    return _operators(1, size)


def _pencil(positive: np.ndarray, mass: np.ndarray, shift: float):
    """Eigenvalues omega^2 (ascending) and eigenvectors of (positive + shift M) x = omega^2 M x.

    Solved as the inverted pencil M x = mu positive x, omega^2 = 1/mu + shift: the Cholesky factor is that
    of the positive-definite stiffness part (the identity plus the tension term in this basis), not of the
    mass matrix (condition 1e9 for 24 bending functions), so the low frequencies come out to a few eps
    instead of eps cond(M).  A semidefinite stiffness part (torsion with no stiffness and no trapeze term)
    falls back to the direct pencil."""
    try:
        mu, vecs = sla.eigh(mass, positive)
    except sla.LinAlgError:
        return sla.eigh(positive + shift * mass, mass)
    order = np.argsort(-mu)
    return 1.0 / mu[order] + shift, vecs[:, order]


def bending_eigen(ops: RitzOperators, stiffness: float, in_plane: bool, tension_scale: float = 1.0):
    """Eigenvalues omega^2 (ascending) and Ritz eigenvectors of EI* K + s T K_T (- s M if in-plane).

    ``tension_scale`` s multiplies the centrifugal terms, tension and in-plane softening (1 for the rotating
    blade; lambda^2 with ``stiffness`` = 1 gives the classical nondimensionalisation mu^2 = omega^2 m L^4/EI
    of the reference tables).  The in-plane softening is the shift of ``_pencil``: omega_v^2 is the flap
    pencil's value minus s, exactly as the operators say.
    """
    k = stiffness * ops.stiffness + tension_scale * ops.tension
    return _pencil(k, ops.mass, -tension_scale if in_plane else 0.0)


def torsion_eigen(ops: RitzOperators, torsion_stiffness: float, trapeze: float, propeller: float):
    """Eigenvalues omega^2 and eigenvectors of -[(G + trapeze T) phi']' + propeller phi (G = GJ*/k_m^2)."""
    k = torsion_stiffness * ops.stiffness + trapeze * ops.tension
    return _pencil(k, ops.mass, propeller)


def _calibrate(frequency_sq_of, target: float, name: str, lower_bound: float) -> float:
    target_sq = target ** 2
    if target_sq <= lower_bound * (1 + 1e-12):
        raise ValueError(
            f"{name} = {target:g}/rev is not reachable: with zero stiffness the blade's Ritz model gives "
            f"{np.sqrt(max(lower_bound, 0.0)):.6f}/rev; choose a larger {name}")

    def g(log_s):
        return frequency_sq_of(np.exp(log_s)) - target_sq

    lo, hi = np.log(1e-10), np.log(1e6)
    if g(hi) < 0:
        raise ValueError(f"{name} = {target:g}/rev needs a stiffness beyond the calibration range")
    return float(np.exp(brentq(g, lo, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200)))


def calibrate_bending_stiffness(target_frequency: float, in_plane: bool, ops: RitzOperators | None = None) -> float:
    """EI* such that the lowest rotating bending frequency is ``target_frequency`` /rev."""
    ops = ops or bending_operators()
    # EI* -> 0: a root-hinged string, omega^2 = 1 (lag: 1 - 1) exactly, but the Ritz basis (clamped
    # polynomials) keeps some stiffness of its own: lag 0.048467/rev, flap 1.0012/rev at zero EI*
    zero = bending_eigen(ops, 0.0, in_plane)[0][0]
    name = "omega_v" if in_plane else "omega_w"
    return _calibrate(lambda s: bending_eigen(ops, s, in_plane)[0][0], target_frequency, name, zero)


def calibrate_torsion_stiffness(target_frequency: float, trapeze: float, propeller: float,
                                ops: RitzOperators | None = None) -> float:
    """G = GJ*/(k_m/R)^2 such that the lowest rotating torsion frequency is ``target_frequency`` /rev."""
    ops = ops or torsion_operators()
    zero = torsion_eigen(ops, 0.0, trapeze, propeller)[0][0]
    return _calibrate(lambda s: torsion_eigen(ops, s, trapeze, propeller)[0][0], target_frequency,
                      "omega_phi", zero)


@dataclass(frozen=True)
class ModeShapes:
    """Rotating mode shapes of one direction, sampled at quadrature points, normalised to unit tip value.

    values, slopes, curvatures : (n_modes, n_points)   psi, psi', psi'' at ``x`` (curvatures zero-filled
                                                       for torsion, where they are not needed)
    frequencies : (n_modes,) rotating frequencies /rev of the uncoupled operator at zero pitch
    tip_values : (n_modes,) psi(1) (= 1 after normalisation)
    """

    x: np.ndarray
    values: np.ndarray
    slopes: np.ndarray
    curvatures: np.ndarray
    frequencies: np.ndarray
    tip_values: np.ndarray
    ritz_coefficients: np.ndarray      # (ritz_size, n_modes), tip-normalised
    root_power: int                    # 2 bending, 1 torsion

    @property
    def n_modes(self) -> int:
        return self.values.shape[0]

    def evaluate(self, x: np.ndarray, derivative: int = 0) -> np.ndarray:
        """Mode shapes (or their ``derivative``-th x-derivative) at arbitrary stations x: (n_modes, len(x))."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        f = ritz_values(self.root_power, self.ritz_coefficients.shape[0], x, derivatives=derivative)
        return self.ritz_coefficients.T @ f[derivative]


def sample_modes(ops: RitzOperators, eigvecs: np.ndarray, eigvals: np.ndarray, n_modes: int,
                 x: np.ndarray) -> ModeShapes:
    """Sample the first ``n_modes`` Ritz eigenvectors at x and normalise each to a tip value of +1."""
    if n_modes > ops.size // 3:
        raise ValueError(f"n_modes = {n_modes} is too many for a Ritz basis of {ops.size} functions")
    f = ritz_values(ops.root_power, ops.size, np.append(x, 1.0))
    coeff = eigvecs[:, :n_modes]
    vals = coeff.T @ f[0]
    tip = vals[:, -1]
    scale = 1.0 / tip
    vals = vals[:, :-1] * scale[:, None]
    slopes = (coeff.T @ f[1][:, :-1]) * scale[:, None]
    curv = (coeff.T @ f[2][:, :-1]) * scale[:, None] if ops.root_power == 2 else np.zeros_like(vals)
    freqs = np.sqrt(eigvals[:n_modes])
    return ModeShapes(x=x, values=vals, slopes=slopes, curvatures=curv, frequencies=freqs,
                      tip_values=np.ones(n_modes), ritz_coefficients=coeff * scale[None, :],
                      root_power=ops.root_power)
