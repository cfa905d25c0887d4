"""Cp at the pressure taps from a constant-strength panel solution: the package's evaluation against a spline one.

    python benchmarks/cp_tap_evaluation.py [--skip-rotor]

The package (``rotorcore.aero.loads.chordwise_cp``) takes the Cp of the panel centroids (surface velocity by
central differences of mu over the panel grid) and interpolates it linearly in x/c, holding the first / last
centroid's value outside them.  The alternative tried here evaluates the flow at the tap itself: cubic splines
in arc length along the chordwise row of centroids (through the nose) of mu, of the position and of the
velocities; the chordwise perturbation velocity is d mu / d s there, Cp from the same Bernoulli equation.

1. 2-D, NACA 0012, the 3-D method's panels (constant source + doublet, internal Dirichlet, centroid Kutta
   condition, cosine spacing) at 28 and 56 panels, against exact potential flow (Hess-Smith, 1600 panels) at the
   same angle of attack, at the Caradonna-Tung report's tap positions of r/R = 0.68 and 0.80 other than the nose
   (x/c = 0): RMS and largest error of each evaluation.
2. The Caradonna-Tung rotor at 8 deg (28 x 10, prescribed roll-up wake, the validation script's), against the
   measured taps: RMS per station and surface, each evaluation.

Reference data are read from ../shared/reference.  About 30 s.  Nothing here is tuned to the data: the
spline evaluation was tried on 2026-12-24 and not adopted (docs/VALIDATION.md, "Hover study outputs").
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import numpy as np  # noqa: E402
from scipy.interpolate import CubicSpline, PchipInterpolator  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from rotorcore.aero import loads, section2d  # noqa: E402


# --- 2-D -----------------------------------------------------------------------------------------------------

def morino_section(x_nodes, y_nodes, alpha):
    """mu (n,) of the centroid-Kutta Morino solution (``section2d.morino_lift``'s), with the panel midpoints."""
    length, cos_t, sin_t, xm, ym, doublet, source = section2d._morino_operators(x_nodes, y_nodes)
    n = len(length)
    wake = (np.pi * np.sign(ym) - np.arctan2(ym, xm - 1.0)) / (2.0 * np.pi)
    sigma = sin_t * np.cos(alpha) - cos_t * np.sin(alpha)
    weights = np.zeros(n)
    weights[[-1, 0]] = 1.0, -1.0
    mu = np.linalg.solve(doublet + np.outer(wake, weights), -source @ sigma)
    return mu, length, xm, ym


def cp_centroids_linear(x_nodes, y_nodes, alpha, x_taps, upper):
    """The package's scheme in 2-D: central differences over the centroids (numpy.gradient by index), Cp at
    the centroids, linear in x/c between them (held outside)."""
    mu, _, xm, ym = morino_section(x_nodes, y_nodes, alpha)
    tx, ty = np.gradient(xm), np.gradient(ym)
    vt = (np.gradient(mu) + np.cos(alpha) * tx + np.sin(alpha) * ty) / np.hypot(tx, ty)
    cp = 1.0 - vt**2
    half = len(mu) // 2
    sel = slice(half, None) if upper else slice(half - 1, None, -1)
    return np.interp(x_taps, xm[sel], cp[sel])


def cp_spline_2d(x_nodes, y_nodes, alpha, x_taps, upper):
    """The flow at the taps: cubic splines of mu, x and y in arc length (panel midpoints), through the nose."""
    mu, length, xm, ym = morino_section(x_nodes, y_nodes, alpha)
    arc = np.r_[0.0, np.cumsum(length)]
    mid = 0.5 * (arc[1:] + arc[:-1])
    f_mu, f_x, f_y = CubicSpline(mid, mu), CubicSpline(mid, xm), CubicSpline(mid, ym)
    half = len(mu) // 2
    grid = np.linspace(arc[half], mid[-1], 4001) if upper else np.linspace(mid[0], arc[half], 4001)[::-1]
    at = np.interp(x_taps, f_x(grid), grid)
    dx, dy = f_x(at, 1), f_y(at, 1)
    ds = np.hypot(dx, dy)
    vt = f_mu(at, 1) / ds + (np.cos(alpha) * dx + np.sin(alpha) * dy) / ds
    return 1.0 - vt**2


# --- 3-D -----------------------------------------------------------------------------------------------------

def cp_spline_rotor(surface, centroids, normals, mu, surface_velocity, reference_speed, blade, station, upper,
                    x_taps):
    """The rotor analogue of ``cp_spline_2d``: per strip, cubic splines in arc length along its row of
    centroids of mu, the position, the in-surface velocity across the row and the kinematic velocity; at each
    tap q = (d mu/ds - V_b . t) t + q_across, p_bar = (|V_b|^2 - |q|^2) / 2; then linear between the strip
    midpoints, as ``loads.chordwise_cp``."""
    vref = np.broadcast_to(np.asarray(reference_speed, dtype=float), (surface.n_blades, surface.n_span))
    g = loads.surface_gradient(surface, centroids, normals, mu)
    vn = np.einsum("ij,ij->i", surface_velocity, normals)
    q = g - (surface_velocity - vn[:, None] * normals)
    idx = surface.surface_index(blade)
    half = surface.n_chord // 2
    per_strip = []
    for j in range(surface.n_span):
        row = idx[j]
        c = centroids[row]
        s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(c, axis=0), axis=1))]
        pos = CubicSpline(s, c)
        tangent = pos(s, 1)
        tangent /= np.linalg.norm(tangent, axis=1)[:, None]
        across = np.cross(normals[row], tangent)
        signed = np.where(np.arange(surface.n_chord) >= half, 1.0, -1.0) * surface.chord_fraction[row]
        fine = np.linspace(s[0], s[-1], 40 * surface.n_chord + 1)
        at = np.interp(x_taps if upper else -x_taps, PchipInterpolator(s, signed)(fine), fine)
        d_pos = pos(at, 1)
        d_len = np.linalg.norm(d_pos, axis=1)
        v_at = CubicSpline(s, surface_velocity[row])(at)
        q_t = CubicSpline(s, mu[row])(at, 1) / d_len - np.einsum("ij,ij->i", v_at, d_pos) / d_len
        q_b = CubicSpline(s, np.einsum("ij,ij->i", q[row], across))(at)
        p = 0.5 * (np.einsum("ij,ij->i", v_at, v_at) - q_t**2 - q_b**2)
        per_strip.append(p / (0.5 * vref[blade, j] ** 2))
    per_strip = np.asarray(per_strip)                       # (n_span, taps); linear in span, held at the ends
    return np.array([np.interp(station, surface.strip_mid, per_strip[:, i]) for i in range(per_strip.shape[1])])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--skip-rotor", action="store_true", help="the 2-D part only (a few seconds)")
    args = ap.parse_args(argv)
    import validate_caradonna_tung as vct

    cp_ref, _, rotor = vct.reference()
    taps = {surf: np.unique(cp_ref[np.isclose(cp_ref["r_over_R"], 0.68) | np.isclose(cp_ref["r_over_R"], 0.80)]
                            .query("surface == @surf and x_over_c > 0")["x_over_c"].to_numpy())
            for surf in ("upper", "lower")}
    print("1. 2-D NACA 0012, constant source + doublet (centroid Kutta) against exact potential flow at the same "
          "alpha,\n   at the report's 0.68 / 0.80 R tap positions without the nose "
          f"({taps['upper'].size} upper, {taps['lower'].size} lower)")
    print(f"{'alpha':>6s} {'panels':>6s} {'RMS linear':>11s} {'RMS spline':>11s} {'max linear':>11s} {'max spline':>11s}")
    for alpha_deg in (0.0, 2.5, 5.0):
        alpha = np.radians(alpha_deg)
        exact = section2d.naca00_section(alpha, n_panels=1600)
        for n in (28, 56):
            xn, yn = section2d.naca00_contour(n)
            err = {"linear": [], "spline": []}
            for surf, x in taps.items():
                ref = exact.cp_at(x, surf == "upper")
                err["linear"].append(cp_centroids_linear(xn, yn, alpha, x, surf == "upper") - ref)
                err["spline"].append(cp_spline_2d(xn, yn, alpha, x, surf == "upper") - ref)
            e = {k: np.concatenate(v) for k, v in err.items()}
            print(f"{alpha_deg:6.1f} {n:6d} {np.sqrt(np.mean(e['linear']**2)):11.3f} "
                  f"{np.sqrt(np.mean(e['spline']**2)):11.3f} {np.abs(e['linear']).max():11.3f} "
                  f"{np.abs(e['spline']).max():11.3f}", flush=True)
    if args.skip_rotor:
        return
    print("\n2. Caradonna-Tung, 8 deg, 28 x 10, prescribed roll-up wake: RMS against the measured taps")
    h = vct.prescribed(rotor)
    s, pan = h.model.surface, h.model.panels
    radius = s.strip_mid[None, :]
    cp = loads.pressure_coefficient(s, h.pressure, radius)
    print(f"   C_T = {h.thrust_coefficient:.5f}")
    print(f"{'r/R':>5s} {'surface':>8s} {'taps':>5s} {'linear':>7s} {'spline':>7s}")
    for st in vct.STATIONS:
        rows = cp_ref[np.isclose(cp_ref["r_over_R"], st)]
        both = {"linear": [], "spline": []}
        for surf in ("upper", "lower"):
            r = rows[rows["surface"] == surf]
            x, measured = r["x_over_c"].to_numpy(), r["Cp"].to_numpy()
            a = loads.chordwise_cp(s, cp, 0, st, surf == "upper", x) - measured
            b = cp_spline_rotor(s, pan.centroids, pan.normals, h.solution.mu_body, h.surface_velocity, radius, 0,
                                st, surf == "upper", x) - measured
            both["linear"].append(a)
            both["spline"].append(b)
            print(f"{st:5.2f} {surf:>8s} {x.size:5d} {np.sqrt(np.mean(a**2)):7.3f} {np.sqrt(np.mean(b**2)):7.3f}")
        a, b = np.concatenate(both["linear"]), np.concatenate(both["spline"])
        print(f"{st:5.2f} {'both':>8s} {a.size:5d} {np.sqrt(np.mean(a**2)):7.3f} {np.sqrt(np.mean(b**2)):7.3f}")


if __name__ == "__main__":
    main()
