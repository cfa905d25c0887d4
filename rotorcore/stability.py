"""Eigenvalues of the linearised blade, root identification and tracking, and flutter onset.

Eigenvalues s are per rev (s/Omega); Re s < 0 is stable.  Damping is reported as -Re s (the Hodges-Ormiston
sigma/Omega) and as the damping ratio zeta = -Re s / |s|.  Each root is labelled by the direction (lag, flap,
torsion) that carries most of its kinetic energy, q^H M_ff q restricted to that direction's coordinates;
``track_roots`` carries labels along a sweep by continuity so that they stay consistent through couplings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
from scipy.optimize import brentq, linear_sum_assignment

FAMILIES = ("lag", "flap", "torsion")


@dataclass(frozen=True)
class Roots:
    """Structural roots at one operating point, one per complex-conjugate pair (Im s >= 0).

    s : (k,) complex eigenvalues per rev
    mode : (k,) family label, "lag" | "flap" | "torsion" | "other"
    order : (k,) 1 = lowest-frequency root of that family, 2 = next, ...
    damping_ratio : (k,) zeta = -Re s / |s|
    energy_fractions : (k, 3) kinetic-energy share of lag, flap, torsion coordinates
    vectors : (n_dof, k) displacement part of the eigenvectors
    """

    s: np.ndarray
    mode: tuple
    order: tuple
    damping_ratio: np.ndarray
    energy_fractions: np.ndarray
    vectors: np.ndarray

    def find(self, mode: str, order: int = 1) -> int:
        """Index of root (mode, order); KeyError if absent."""
        for i, (m, o) in enumerate(zip(self.mode, self.order)):
            if m == mode and o == order:
                return i
        raise KeyError(f"no root labelled {mode} #{order}")

    def as_records(self) -> list[dict]:
        return [dict(mode=m, order=int(o), real_per_rev=float(s.real), imag_per_rev=float(s.imag),
                     damping_ratio=float(z)) for s, m, o, z in zip(self.s, self.mode, self.order,
                                                                    self.damping_ratio)]


def _family_slices(blade):
    return (blade.lag_slice, blade.flap_slice, blade.torsion_slice)


def energy_fractions(blade, mass, vecs) -> np.ndarray:
    """Kinetic-energy share (k, 3) of the lag, flap and torsion coordinates in each of k mode shapes.

    vecs : (n_dof, k) displacement parts of eigenvectors (any complex scaling); mass : (n_dof, n_dof) M.
    Share of family f = |q_f^H M_ff q_f| / sum over the three families (the mass terms coupling two
    families are left out), so each row sums to 1.  Torsion carries little kinetic energy for its
    displacement (its inertia is the section's polar radius of gyration squared), so a torsion root's
    torsion share can be well below one half; the labels of ``eigenanalysis`` come from continuation.
    """
    vecs = np.asarray(vecs)
    if vecs.ndim == 1:
        vecs = vecs[:, None]
    fr = []
    for sl in _family_slices(blade):
        block = mass[sl, sl]
        v = vecs[sl]
        fr.append(np.real(np.einsum("ik,ij,jk->k", v.conj(), block, v)))
    fr = np.abs(np.array(fr).T)
    return fr / fr.sum(axis=1, keepdims=True)


def _damping_ratio(s):
    return -s.real / np.maximum(np.abs(s), 1e-300)


def _ordered(s, labels):
    order = np.zeros(len(s), dtype=int)
    for fam in set(labels):
        idx = [i for i, m in enumerate(labels) if m == fam]
        idx.sort(key=lambda i: (abs(s[i].imag), -s[i].real))
        for rank, i in enumerate(idx, 1):
            order[i] = rank
    return tuple(int(o) for o in order)


def roots_from_state(blade, mass, a_matrix) -> Roots:
    """Structural roots from a state matrix whose first n_dof states are the generalised displacements."""
    s, vec = sla.eig(a_matrix)
    n = blade.n_dof
    keep = s.imag >= -1e-12 * np.maximum(1.0, np.abs(s))
    # Real roots come without a conjugate partner; keep one per conjugate pair of complex roots.
    s, vec = s[keep], vec[:n, keep]
    frac = energy_fractions(blade, mass, vec)
    labels = tuple(FAMILIES[i] if frac[k, i] > 0.5 else "other" for k, i in enumerate(np.argmax(frac, 1)))
    idx = np.lexsort((s.real, np.abs(s.imag)))
    s, vec, frac = s[idx], vec[:, idx], frac[idx]
    labels = tuple(labels[i] for i in idx)
    return Roots(s=s, mode=labels, order=_ordered(s, labels), damping_ratio=_damping_ratio(s),
                 energy_fractions=frac, vectors=vec)


def _in_vacuo_reference(blade):
    from .aero.vacuum import InVacuo
    from .linear import linearize
    zero = np.zeros(blade.n_dof)
    return linearize(blade, InVacuo(), _Point(0.0, zero))


@dataclass(frozen=True)
class _Point:
    pitch: float
    q: np.ndarray


def _state(M, C, K):
    n = M.shape[0]
    minv = np.linalg.inv(M)
    return np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ K, -minv @ C]])


def eigenanalysis(lin, blade, homotopy_steps: int = 20) -> Roots:
    """Roots of M q'' + C q' + K q = 0 for a ``LinearSystem`` (one per conjugate pair).

    Labels come by continuity from the in-vacuo blade at zero pitch, whose roots are the pure uncoupled
    modes: the matrices are blended linearly from that reference to ``lin`` in ``homotopy_steps`` steps and
    the roots tracked along the way (THEORY.md §5.3: "identify the structural roots by continuity from the
    in-vacuo roots").  A torsion root that carries much flap motion through aerodynamic coupling is still
    called torsion.
    """
    ref = _in_vacuo_reference(blade)
    seq = []
    for a in np.linspace(0.0, 1.0, homotopy_steps + 1):
        M = ref.M + a * (lin.M - ref.M)
        C = ref.C + a * (lin.C - ref.C)
        K = ref.K + a * (lin.K - ref.K)
        seq.append(roots_from_state(blade, M, _state(M, C, K)))
    return track_roots(seq)[-1]


def _mac(a, b):
    num = np.abs(a.conj().T @ b) ** 2
    den = np.outer(np.real(np.sum(a.conj() * a, 0)), np.real(np.sum(b.conj() * b, 0)))
    return num / np.maximum(den, 1e-300)


def track_roots(sequence: list[Roots]) -> list[Roots]:
    """Relabel roots along a sweep by continuity with the first point's labels.

    Consecutive points are matched by an assignment on |Delta s| (scaled) plus (1 - MAC) of the
    displacement eigenvectors; a root inherits the label and order of its match.
    """
    if not sequence:
        return []
    out = [sequence[0]]
    for cur in sequence[1:]:
        prev = out[-1]
        ds = np.abs(prev.s[:, None] - cur.s[None, :]) / np.maximum(np.abs(prev.s)[:, None], 0.1)
        cost = ds + (1.0 - _mac(prev.vectors, cur.vectors))
        rows, cols = linear_sum_assignment(cost)
        mode = list(cur.mode)
        order = list(cur.order)
        for r, c in zip(rows, cols):
            mode[c], order[c] = prev.mode[r], prev.order[r]
        out.append(Roots(s=cur.s, mode=tuple(mode), order=tuple(order), damping_ratio=cur.damping_ratio,
                         energy_fractions=cur.energy_fractions, vectors=cur.vectors))
    return out


def root_locus(blade, aero, pitches, solve=None, linear=None) -> tuple[list, list[Roots]]:
    """Equilibria and tracked roots along ``pitches`` [rad] (continuation from each previous point)."""
    from .equilibrium import solve_equilibrium
    from .linear import linearize
    solve = solve or solve_equilibrium
    linear = linear or linearize
    eqs, roots, q = [], [], None
    for i, p in enumerate(pitches):
        eq = solve(blade, aero, float(p), initial=q) if i else solve(blade, aero, float(p))
        q = eq.q
        eqs.append(eq)
        roots.append(eigenanalysis(linear(blade, aero, eq), blade))
    return eqs, track_roots(roots)


def flutter_onset(blade, aero, mode: str, pitch_bracket: tuple[float, float], n_scan: int = 8,
                  order: int = 1, xtol: float = 1e-7):
    """Smallest collective pitch [rad] in ``pitch_bracket`` where root (mode, order) crosses Re s = 0
    from stable to unstable, by Brent root finding on the pitch; None if it does not cross in the bracket.

    The bracket is scanned on ``n_scan`` + 1 points (roots tracked by continuity from the lower end) to find
    the first sign change, which is then refined to ``xtol`` rad.
    """
    from .equilibrium import solve_equilibrium
    from .linear import linearize
    lo, hi = map(float, pitch_bracket)
    if not hi > lo:
        raise ValueError(f"pitch_bracket must be increasing, got {pitch_bracket}")
    grid = np.linspace(lo, hi, n_scan + 1)
    eqs, roots = root_locus(blade, aero, grid)
    try:
        idx = [r.find(mode, order) for r in roots]
    except KeyError as exc:
        raise ValueError(f"flutter_onset: {exc} at the lower end of the bracket") from None
    growth = np.array([r.s[i].real for r, i in zip(roots, idx)])
    for k in range(n_scan):
        if growth[k] < 0 <= growth[k + 1]:
            q_start = eqs[k].q

            def g(p):
                eq = solve_equilibrium(blade, aero, p, initial=q_start)
                r = eigenanalysis(linearize(blade, aero, eq), blade)
                return float(r.s[r.find(mode, order)].real)

            return float(brentq(g, grid[k], grid[k + 1], xtol=xtol))
    if growth[0] >= 0:
        return float(lo)
    return None
