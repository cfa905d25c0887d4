"""2-D incompressible potential flow about an aerofoil section: constant-strength source + vortex panels (Hess-Smith),
and the lift of constant source + doublet panels (``morino_lift``, the 2-D analogue of the 3-D method).

A reference for the section pressure of the 3-D panel method, not a load model of the chain: it answers "what
would exact potential flow give at this section loading?", e.g. at the pressure taps of a rotor experiment,
where the 3-D method's coarse leading-edge panels cannot.  Verified against the exact Karman-Trefftz aerofoil
(tests/test_section2d.py).

Units and signs: chord 1, free stream U = 1 at angle of attack alpha (rad, nose up positive) along +x, the
section's leading edge at x = 0 and trailing edge at x = 1, y up.  Contours run from the lower trailing edge
along the lower surface to the leading edge and back along the upper surface (the 3-D panels' chordwise order).
Cp = 1 - |V|^2.  c_n is the normal-force coefficient (perpendicular to the chord, up positive) and c_l the lift.

Method: one source strength per panel and one vortex strength shared by all panels; flow tangency at the panel
midpoints and the Kutta condition (equal speeds, flowing off the trailing edge, on the two trailing-edge
panels).  Second order in the panel size away from the trailing edge.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .geometry import cosine_chord_fractions, naca00_half_thickness


@dataclass(frozen=True)
class SectionSolution:
    """Panel-midpoint solution of one section: x, y, cp (n,), upper (n,) bool, and the force coefficients."""

    x: np.ndarray
    y: np.ndarray
    cp: np.ndarray
    upper: np.ndarray
    normal_force: float
    lift: float
    alpha: float

    def cp_at(self, chord_fraction: np.ndarray, upper: bool) -> np.ndarray:
        """Cp at chord fractions on one surface, linear between panel midpoints (clamped at the ends)."""
        sel = self.upper if upper else ~self.upper
        x, cp = self.x[sel], self.cp[sel]
        order = np.argsort(x)
        return np.interp(np.asarray(chord_fraction, dtype=float), x[order], cp[order])


def naca00_contour(n_panels: int, thickness_ratio: float = 0.12) -> tuple[np.ndarray, np.ndarray]:
    """Nodes (n_panels + 1,) x and y of a NACA 00xx section, cosine-clustered, lower TE -> LE -> upper TE."""
    if n_panels < 8 or n_panels % 2:
        raise ValueError(f"n_panels must be an even number >= 8, got {n_panels}")
    xi = cosine_chord_fractions(n_panels // 2)
    t = naca00_half_thickness(xi, thickness_ratio)
    return np.r_[xi[::-1], xi[1:]], np.r_[-t[::-1], t[1:]]


def _panel_frames(x_nodes, y_nodes):
    """Panels of the closed contour: lengths, direction cosines, midpoints, and the local coordinates (xl, yl)
    of every midpoint i in the frame of every panel j (panel j from (0, 0) to (S_j, 0))."""
    xn = np.asarray(x_nodes, dtype=float)
    yn = np.asarray(y_nodes, dtype=float)
    if xn.shape != yn.shape or xn.ndim != 1 or len(xn) < 5:
        raise ValueError("x_nodes and y_nodes must be equal-length 1-D arrays of at least 5 nodes")
    dx, dy = np.diff(xn), np.diff(yn)
    length = np.hypot(dx, dy)
    if np.any(length <= 0):
        raise ValueError("contour has repeated nodes")
    cos_t, sin_t = dx / length, dy / length
    xm, ym = 0.5 * (xn[1:] + xn[:-1]), 0.5 * (yn[1:] + yn[:-1])
    rx = xm[:, None] - xn[None, :-1]
    ry = ym[:, None] - yn[None, :-1]
    return length, cos_t, sin_t, xm, ym, rx * cos_t + ry * sin_t, -rx * sin_t + ry * cos_t


def solve_section(x_nodes: np.ndarray, y_nodes: np.ndarray, alpha: float) -> SectionSolution:
    """Hess-Smith solution about the closed contour (x_nodes, y_nodes) (n + 1,) at angle of attack alpha (rad)."""
    length, cos_t, sin_t, xm, ym, xl, yl = _panel_frames(x_nodes, y_nodes)
    n = len(length)
    r1 = np.hypot(xl, yl)
    r2 = np.hypot(xl - length, yl)
    diag = np.eye(n, dtype=bool)
    beta = np.where(diag, np.pi, np.arctan2(yl, xl - length) - np.arctan2(yl, xl))
    logr = np.where(diag, 0.0, np.log(np.where(diag, 1.0, r1) / np.where(diag, 1.0, r2)))
    # unit source: local (u, v) = (log(r1/r2), beta) / 2 pi; unit vortex: (beta, -log(r1/r2)) / 2 pi
    us, vs = logr / (2 * np.pi), beta / (2 * np.pi)
    c, s = cos_t[None, :], sin_t[None, :]
    src = (us * c - vs * s, us * s + vs * c)
    vor = (vs * c + us * s, vs * s - us * c)
    nx, ny = -sin_t, cos_t                          # outward normal (left of the contour direction)
    tx, ty = cos_t, sin_t
    a_src_n = src[0] * nx[:, None] + src[1] * ny[:, None]
    a_src_t = src[0] * tx[:, None] + src[1] * ty[:, None]
    a_vor_n = (vor[0] * nx[:, None] + vor[1] * ny[:, None]).sum(axis=1)
    a_vor_t = (vor[0] * tx[:, None] + vor[1] * ty[:, None]).sum(axis=1)
    ux, uy = np.cos(alpha), np.sin(alpha)

    lhs = np.zeros((n + 1, n + 1))
    rhs = np.zeros(n + 1)
    lhs[:n, :n] = a_src_n
    lhs[:n, n] = a_vor_n
    rhs[:n] = -(ux * nx + uy * ny)
    lhs[n, :n] = a_src_t[0] + a_src_t[-1]           # Kutta: V_t(first) + V_t(last) = 0 (both leave the TE)
    lhs[n, n] = a_vor_t[0] + a_vor_t[-1]
    rhs[n] = -(ux * (tx[0] + tx[-1]) + uy * (ty[0] + ty[-1]))
    sol = np.linalg.solve(lhs, rhs)
    vt = a_src_t @ sol[:n] + a_vor_t * sol[n] + ux * tx + uy * ty
    cp = 1.0 - vt**2

    fx = -np.sum(cp * nx * length)                  # force per unit span / (1/2 U^2 c), body axes
    fy = -np.sum(cp * ny * length)
    lift = fy * np.cos(alpha) - fx * np.sin(alpha)
    upper = np.arange(n) >= n // 2 if n % 2 == 0 else ym >= 0
    return SectionSolution(x=xm, y=ym, cp=cp, upper=np.asarray(upper), normal_force=float(fy), lift=float(lift),
                           alpha=float(alpha))


MORINO_KUTTA = ("centroid", "extrapolated", "velocity")


def _morino_operators(x_nodes, y_nodes):
    """Constant source + doublet influence at the panel midpoints (internal Dirichlet): the panel frames of
    ``_panel_frames`` plus ``doublet`` (n, n; self term from the closed-body identity sum_j C_ij = -1) and
    ``source`` (n, n), potentials per unit strength."""
    length, cos_t, sin_t, xm, ym, xl, yl = _panel_frames(x_nodes, y_nodes)
    n = len(length)
    diag = np.arange(n)
    # doublet potential = subtended angle / 2 pi (local y = inward normal of this clockwise contour)
    angle = np.arctan2(yl, xl - length) - np.arctan2(yl, xl)
    doublet = ((angle + np.pi) % (2.0 * np.pi) - np.pi) / (2.0 * np.pi)
    doublet[diag, diag] = 0.0
    doublet[diag, diag] = -1.0 - doublet.sum(axis=1)
    r1, r2 = xl**2 + yl**2, (xl - length) ** 2 + yl**2
    with np.errstate(divide="ignore", invalid="ignore"):
        source = xl * np.log(r1) - (xl - length) * np.log(r2) + 2.0 * yl * angle
    source[diag, diag] = xl[diag, diag] * np.log(r1[diag, diag]) - (xl[diag, diag] - length) * np.log(r2[diag, diag])
    source /= 4.0 * np.pi
    return length, cos_t, sin_t, xm, ym, doublet, source


def morino_surface_potential(x_nodes: np.ndarray, y_nodes: np.ndarray, alpha: float) -> np.ndarray:
    """Perturbation potential (n,) at the panel midpoints of a closed contour without lift (no wake, no Kutta
    condition) in the unit stream at alpha, by the same panels as ``morino_lift``: the check of the method away
    from a trailing edge (a circle's is exact as cos(theta) times the radius)."""
    length, cos_t, sin_t, xm, ym, doublet, source = _morino_operators(x_nodes, y_nodes)
    sigma = sin_t * np.cos(alpha) - cos_t * np.sin(alpha)
    return np.linalg.solve(doublet, -source @ sigma)


def _derivative_weights(s_points: np.ndarray, s_at: float) -> np.ndarray:
    """Weights w with sum w_k f(s_k) = f'(s_at) for the quadratic through the three points s_points."""
    vander = np.vander(np.asarray(s_points, dtype=float) - s_at, 3, increasing=True)
    return np.linalg.inv(vander)[1]


def morino_lift(x_nodes: np.ndarray, y_nodes: np.ndarray, alpha: float, kutta: str = "centroid") -> float:
    """c_l of the contour by constant-strength source + doublet panels, internal Dirichlet (Morino), the 2-D
    analogue of the 3-D method (paper Eq. 1): sigma = n . U and mu per panel, collocation at the midpoints,
    internal perturbation potential zero, a semi-infinite wake doublet from the trailing edge (1, 0) along +x;
    c_l = 2 Gamma, Gamma the wake doublet.

    ``kutta`` sets the wake doublet:

    - ``"centroid"`` (the paper's and the 3-D code's): mu_w = mu(last panel) - mu(first panel), upper minus
      lower trailing-edge panel at their midpoints;
    - ``"extrapolated"``: the same difference with each surface's mu extrapolated linearly in arc length from
      its two trailing-edge panels to the trailing edge;
    - ``"velocity"``: mu_w a separate unknown and the Kutta condition on the speeds, as Hess-Smith's: the
      tangential velocity U_t + dmu/ds (dmu/ds from the quadratic through each surface's last three panels, at
      the trailing-edge panel's midpoint) equal and leaving the edge on both sides.

    A reference for how fast that discretisation converges, not a load model: with every one of the three its
    lift error is first order in the panel size (tests/test_section2d.py), where ``solve_section``
    (Hess-Smith) is nearly converged on the same contour and the same panels' potential about a circle is
    second order (``morino_surface_potential``).  Contour as ``solve_section`` (lower TE -> LE -> upper TE).
    """
    if kutta not in MORINO_KUTTA:
        raise ValueError(f"kutta must be one of {', '.join(MORINO_KUTTA)}, got {kutta!r}")
    length, cos_t, sin_t, xm, ym, doublet, source = _morino_operators(x_nodes, y_nodes)
    n = len(length)
    if n < 6:
        raise ValueError("the contour needs at least 6 panels")
    wx, wy = xm - 1.0, ym
    wake = (np.pi * np.sign(wy) - np.arctan2(wy, wx)) / (2.0 * np.pi)
    sigma = sin_t * np.cos(alpha) - cos_t * np.sin(alpha)   # n . U, n outward = (sin, -cos) for this contour
    rhs = -source @ sigma
    if kutta == "velocity":
        arc = np.r_[0.0, np.cumsum(length)]
        mid = 0.5 * (arc[1:] + arc[:-1])
        lhs = np.zeros((n + 1, n + 1))
        lhs[:n, :n] = doublet
        lhs[:n, n] = wake
        lhs[n, [n - 1, n - 2, n - 3]] = _derivative_weights(mid[[n - 1, n - 2, n - 3]], mid[-1])
        lhs[n, [0, 1, 2]] += _derivative_weights(mid[[0, 1, 2]], mid[0])
        u_t = np.cos(alpha) * cos_t + np.sin(alpha) * sin_t   # along the contour direction
        # mu is the perturbation potential (morino_surface_potential): V_t = U_t + dmu/ds, and the two
        # trailing-edge speeds leave the edge when their signed sum along the contour vanishes
        mu = np.linalg.solve(lhs, np.r_[rhs, -(u_t[-1] + u_t[0])])
        return float(2.0 * mu[n])
    weights = np.zeros(n)
    if kutta == "centroid":
        weights[[-1, 0]] = 1.0, -1.0
    else:
        arc = np.r_[0.0, np.cumsum(length)]
        mid = 0.5 * (arc[1:] + arc[:-1])
        for last, inner, edge, sign in ((n - 1, n - 2, arc[-1], 1.0), (0, 1, 0.0, -1.0)):
            t = (edge - mid[inner]) / (mid[last] - mid[inner])
            weights[last] += sign * t
            weights[inner] += sign * (1.0 - t)
    mu = np.linalg.solve(doublet + np.outer(wake, weights), rhs)
    return float(2.0 * weights @ mu)


def naca00_section(alpha: float, thickness_ratio: float = 0.12, n_panels: int = 400) -> SectionSolution:
    """Hess-Smith solution of a NACA 00xx section at angle of attack alpha (rad)."""
    return solve_section(*naca00_contour(n_panels, thickness_ratio), alpha)


def naca00_section_at_normal_force(normal_force: float, thickness_ratio: float = 0.12,
                                   n_panels: int = 400) -> SectionSolution:
    """The NACA 00xx solution whose normal-force coefficient is `normal_force` (|c_n| < 1.2, about 10 deg)."""
    if not np.isfinite(normal_force) or abs(normal_force) > 1.2:
        raise ValueError(f"normal_force must be finite with |c_n| <= 1.2, got {normal_force}")
    contour = naca00_contour(n_panels, thickness_ratio)
    alpha = brentq(lambda a: solve_section(*contour, a).normal_force - normal_force, -0.25, 0.25, xtol=1e-12)
    return solve_section(*contour, alpha)
