"""Surface pressure and integrated loads of the panel solution: unsteady Bernoulli in the body frame (THEORY §4.4).

Nondimensionalisation: pressure p_bar = (p - p_inf) / (rho V^2) with V = Omega R for a rotor (U for a wing),
areas by R^2, forces by rho V^2 R^2, moments by rho V^2 R^3, time psi = Omega t.

    p_bar = 1/2 (|V_b|^2 - |q|^2) - d mu / d psi,    q = grad_s mu - V_b,tangential   (normal part of q is zero)

The tangential perturbation velocity grad_s mu is the surface gradient of the doublet strength, by central
differences over the structured (strip x chordwise) panel grid, one-sided at the trailing edges, root and tip.
Cap panels carry no pressure (their loads are neglected: their normals are radial).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .geometry import LiftingSurface


def surface_gradient(surface: LiftingSurface, centroids: np.ndarray, normals: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """Tangential gradient of mu (N, 3) on every surface panel (zeros on caps).

    centroids, normals : (N, 3); mu : (N,).  Solves g . t_chord = d mu/d i, g . t_span = d mu/d j, g . n = 0 per
    panel, with t = d(centroid)/d(index) by numpy.gradient along each grid direction.
    """
    grad = np.zeros((surface.n_panels, 3))
    for k in range(surface.n_blades):
        idx = surface.surface_index(k)
        c, n, m = centroids[idx], normals[idx], mu[idx]
        t_c = np.gradient(c, axis=1)
        dm_c = np.gradient(m, axis=1)
        if surface.n_span > 1:
            t_s = np.gradient(c, axis=0)
            dm_s = np.gradient(m, axis=0)
        else:
            t_s = np.broadcast_to(surface.span_axis[k], c.shape)
            dm_s = np.zeros_like(m)
        lhs = np.stack([t_c, t_s, n], axis=-2)
        rhs = np.stack([dm_c, dm_s, np.zeros_like(m)], axis=-1)
        grad[idx] = np.linalg.solve(lhs, rhs[..., None])[..., 0]
    return grad


def surface_pressure(surface: LiftingSurface, centroids: np.ndarray, normals: np.ndarray, mu: np.ndarray,
                     surface_velocity: np.ndarray, dmu_dt: np.ndarray | None = None) -> np.ndarray:
    """p_bar (N,) from unsteady Bernoulli in the body frame; zero on cap panels.

    surface_velocity : (N, 3) kinematic velocity V_b at the centroids; dmu_dt : (N,) d mu / d psi (None: steady).
    """
    g = surface_gradient(surface, centroids, normals, mu)
    vn = np.einsum("ij,ij->i", surface_velocity, normals)
    q = g - (surface_velocity - vn[:, None] * normals)
    p = 0.5 * (np.einsum("ij,ij->i", surface_velocity, surface_velocity) - np.einsum("ij,ij->i", q, q))
    if dmu_dt is not None:
        p = p - dmu_dt
    p[surface.strip < 0] = 0.0
    return p


def pressure_coefficient(surface: LiftingSurface, pressure: np.ndarray, reference_speed: np.ndarray) -> np.ndarray:
    """Cp (N,) = p_bar / (1/2 V_ref^2) with V_ref per strip (n_blades, n_span) or a scalar; nan on caps.

    For a rotor, reference_speed = strip radius (local section speed Omega r) or 1 (tip speed).
    """
    vref = np.broadcast_to(np.asarray(reference_speed, dtype=float), (surface.n_blades, surface.n_span))
    on_strip = surface.strip >= 0
    out = np.full(surface.n_panels, np.nan)
    out[on_strip] = pressure[on_strip] / (0.5 * vref[surface.blade[on_strip], surface.strip[on_strip]] ** 2)
    return out


def prandtl_glauert(pressure: np.ndarray, surface: LiftingSurface, tip_mach: float, section_speed: np.ndarray) -> np.ndarray:
    """Compressibility-corrected p_bar (N,): divided by sqrt(1 - M^2) with M = tip_mach * section speed (per strip)."""
    speed = np.broadcast_to(np.asarray(section_speed, dtype=float), (surface.n_blades, surface.n_span))
    on_strip = surface.strip >= 0
    factor = np.ones(surface.n_panels)
    mach = tip_mach * speed[surface.blade[on_strip], surface.strip[on_strip]]
    if np.any(mach >= 1.0):
        raise ValueError("Prandtl-Glauert correction needs subsonic section Mach numbers")
    factor[on_strip] = 1.0 / np.sqrt(1.0 - mach**2)
    return pressure * factor


@dataclass(frozen=True)
class SectionLoads:
    """Strip loads (n_blades, n_span), coefficients on 1/2 rho V_ref^2 c (and c^2 for the moment).

    normal_force : along the section normal (perpendicular to the chord, up at zero pitch)
    chord_force  : along the chord, positive towards the trailing edge
    moment_c4    : about the quarter-chord spanwise axis, nose-up positive
    force        : (n_blades, n_span, 3) strip force / (rho V^2 R^2) in rotating-frame components
    """

    normal_force: np.ndarray
    chord_force: np.ndarray
    moment_c4: np.ndarray
    force: np.ndarray


def panel_forces(areas: np.ndarray, normals: np.ndarray, pressure: np.ndarray) -> np.ndarray:
    """Panel force (N, 3) = -p_bar A n (THEORY §4.4)."""
    return -(pressure * areas)[:, None] * normals


def section_loads(surface: LiftingSurface, centroids: np.ndarray, areas: np.ndarray, normals: np.ndarray,
                  pressure: np.ndarray, reference_speed: np.ndarray) -> SectionLoads:
    """Sectional normal/chordwise force and quarter-chord moment coefficients per strip (pressure only)."""
    vref = np.broadcast_to(np.asarray(reference_speed, dtype=float), (surface.n_blades, surface.n_span))
    f = panel_forces(areas, normals, pressure)
    force = np.zeros((surface.n_blades, surface.n_span, 3))
    moment = np.zeros((surface.n_blades, surface.n_span, 3))
    for k in range(surface.n_blades):
        idx = surface.surface_index(k)
        force[k] = f[idx].sum(axis=1)
        arm = centroids[idx] - surface.quarter_chord[k][:, None, :]
        moment[k] = np.cross(arm, f[idx]).sum(axis=1)
    dyn = 0.5 * vref**2 * surface.chord * surface.strip_width[None, :]
    cn = np.einsum("bsk,bsk->bs", force, surface.section_normal) / dyn
    cc = np.einsum("bsk,bsk->bs", force, surface.section_chordwise) / dyn
    cm = np.einsum("bsk,bk->bs", moment, surface.span_axis) / (dyn * surface.chord)
    return SectionLoads(normal_force=cn, chord_force=cc, moment_c4=cm, force=force)


def rotor_coefficients(centroids: np.ndarray, areas: np.ndarray, normals: np.ndarray,
                       pressure: np.ndarray) -> tuple[float, float]:
    """(C_T, C_Q) = (T, Q / R) / (rho pi R^2 (Omega R)^2) from p_bar; Q is the torque that drives the rotor."""
    f = panel_forces(areas, normals, pressure)
    thrust = f[:, 2].sum()
    torque = -np.cross(centroids, f)[:, 2].sum()
    return float(thrust / np.pi), float(torque / np.pi)


def interpolate_sections(surface: LiftingSurface, values: np.ndarray, stations: np.ndarray) -> np.ndarray:
    """Linear interpolation of a per-strip quantity (n_span,) to spanwise stations (m,) (clamped at the ends)."""
    return np.interp(np.asarray(stations, dtype=float), surface.strip_mid, values)


def chordwise_cp(surface: LiftingSurface, cp: np.ndarray, blade: int, station: float, upper: bool,
                 chord_fraction: np.ndarray) -> np.ndarray:
    """Cp (m,) at chord fractions on one surface of one blade at a spanwise station: linear in x/c within each
    bracketing strip (panel midpoints), then linear between the two strip midpoints.

    Chord fractions ahead of the surface's first panel midpoint (x/c < 0.0063 at 28 chordwise panels, 0.0016 at
    56) or behind its last take that panel's Cp: no value is extrapolated.  So x/c = 0 gets a different Cp on
    each surface (the first upper and the first lower panel's), not the flow at the nose itself."""
    mids = surface.strip_mid
    j1 = int(np.clip(np.searchsorted(mids, station), 1, surface.n_span - 1))
    j0 = j1 - 1
    w = float(np.clip((station - mids[j0]) / (mids[j1] - mids[j0]), 0.0, 1.0))
    idx = surface.surface_index(blade)
    half = surface.n_chord // 2
    sel = slice(half, None) if upper else slice(half - 1, None, -1)
    out = []
    for j in (j0, j1):
        panels = idx[j, sel]
        out.append(np.interp(chord_fraction, surface.chord_fraction[panels], cp[panels]))
    return (1.0 - w) * out[0] + w * out[1]
