"""Steady Dirichlet (Morino) panel solution for a closed, non-lifting body in uniform flow (validation only).

Formulation (THEORY.md section 4.1, with the kernels' signs): the perturbation potential phi is harmonic
outside the body and the internal potential is zero. Green's third identity for the exterior, written at the
collocation points with the inner limit (C_ii = -1/2), reads

    sum_j C_ij mu_j = - sum_j S_ij sigma_j,     mu = phi on the surface,   sigma = d phi / d n,

and the no-penetration condition (V_inf + grad phi) . n = 0 gives sigma = -n . V_inf (n outward, into the
fluid). The total surface velocity is tangential: q = grad_s mu + V_inf - (n . V_inf) n, and the steady
pressure coefficient is Cp = 1 - |q|^2 / |V_inf|^2. Lengths and velocities are in any consistent unit
(e.g. radius 1 and |V_inf| = 1); mu has units of length x velocity.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from rotorcore.aero.kernels import PanelSet, source_doublet_influence


@dataclass(frozen=True, eq=False)
class ClosedBodySolution:
    """Panel solution at the N collocation points (panel centroids).

    doublet : (N,)             mu, the perturbation potential on the surface
    source : (N,)              sigma = -n . V_inf
    surface_velocity : (N, 3)  total (tangential) velocity q = grad_s mu + V_inf,t
    pressure_coefficient : (N,) Cp = 1 - |q|^2 / |V_inf|^2
    """

    doublet: np.ndarray
    source: np.ndarray
    surface_velocity: np.ndarray
    pressure_coefficient: np.ndarray


def sphere_corners(n_polar: int, n_azimuth: int, radius: float = 1.0) -> np.ndarray:
    """Latitude-longitude panels of a sphere about the origin, (n_polar * n_azimuth, 4, 3).

    Polar angle theta from +z in n_polar equal steps, azimuth in n_azimuth equal steps; the panels touching
    the poles are triangles (two coincident corners). Corners are clockwise seen from outside, so the
    normals point outward. Every quadrilateral is planar (an isosceles trapezoid).
    """
    if n_polar < 2 or n_azimuth < 3:
        raise ValueError(f"need n_polar >= 2 and n_azimuth >= 3, got {n_polar}, {n_azimuth}")
    theta = np.linspace(0.0, np.pi, n_polar + 1)
    azimuth = np.linspace(0.0, 2.0 * np.pi, n_azimuth + 1)
    st, ct = np.sin(theta), np.cos(theta)
    st[[0, -1]] = 0.0
    nodes = radius * np.stack(
        [st[:, None] * np.cos(azimuth)[None], st[:, None] * np.sin(azimuth)[None], ct[:, None] + 0 * azimuth],
        axis=-1,
    )
    nodes[:, -1] = nodes[:, 0]  # close the seam bit for bit, so neighbouring panels share corners exactly
    i, j = np.meshgrid(np.arange(n_polar), np.arange(n_azimuth), indexing="ij")
    # Seen from outside, theta grows downwards and azimuth to the right, so north-west -> north-east ->
    # south-east -> south-west, i.e. (i, j) -> (i, j+1) -> (i+1, j+1) -> (i+1, j), is clockwise.
    corners = np.stack([nodes[i, j], nodes[i, j + 1], nodes[i + 1, j + 1], nodes[i + 1, j]], axis=2)
    return corners.reshape(-1, 4, 3)


def edge_neighbours(panels: PanelSet, *, tolerance: float = 1e-9) -> list[np.ndarray]:
    """For each panel, the indices of the panels sharing one of its (non-degenerate) edges.

    Corners closer than ``tolerance`` x (largest panel diameter) are treated as one node.
    """
    scale = tolerance * float(np.max(panels.diameters))
    keys = np.round(panels.corners.reshape(-1, 3) / scale).astype(np.int64)
    _, node_id = np.unique(keys, axis=0, return_inverse=True)
    node_id = node_id.reshape(-1, 4)
    a = node_id.ravel()
    b = np.roll(node_id, -1, axis=1).ravel()
    owner = np.repeat(np.arange(panels.n_panels), 4)
    keep = a != b
    lo, hi, owner = np.minimum(a, b)[keep], np.maximum(a, b)[keep], owner[keep]
    order = np.lexsort((owner, hi, lo))
    lo, hi, owner = lo[order], hi[order], owner[order]
    neighbours: list[list[int]] = [[] for _ in range(panels.n_panels)]
    same = (lo[1:] == lo[:-1]) & (hi[1:] == hi[:-1])
    for k in np.flatnonzero(same):
        p, q = owner[k], owner[k + 1]
        if p != q:
            neighbours[p].append(q)
            neighbours[q].append(p)
    return [np.unique(np.array(n, dtype=np.int64)) for n in neighbours]


def surface_gradient(panels: PanelSet, values: np.ndarray, neighbours: list[np.ndarray] | None = None) -> np.ndarray:
    """Tangential gradient (N, 3) of a panel-centroid field ``values`` (N,).

    Least-squares fit of values_k - values_i = g . t_k over the edge neighbours k, with t_k the centroid
    offset projected on the tangent plane of panel i (a central difference on a regular grid, second order).
    """
    values = np.asarray(values, dtype=float)
    if values.shape != (panels.n_panels,):
        raise ValueError(f"values must have shape ({panels.n_panels},), got {values.shape}")
    if neighbours is None:
        neighbours = edge_neighbours(panels)
    grad = np.zeros((panels.n_panels, 3))
    for i, nb in enumerate(neighbours):
        if nb.size < 2:
            raise ValueError(f"panel {i} has fewer than two edge neighbours; the gradient is undetermined")
        offset = panels.centroids[nb] - panels.centroids[i]
        basis = np.stack([panels.tangents_l[i], panels.tangents_m[i]])  # (2, 3)
        t = offset @ basis.T  # (k, 2)
        coef, *_ = np.linalg.lstsq(t, values[nb] - values[i], rcond=None)
        grad[i] = coef @ basis
    return grad


def dirichlet_influence(panels: PanelSet, *, far_field_factor: float = 5.0) -> tuple[np.ndarray, np.ndarray]:
    """(S, C), each (N, N): source and doublet influence of every panel on every collocation point, with the
    inner-limit self-terms. Independent of the flow, so one pair serves any number of free streams."""
    return source_doublet_influence(
        panels, panels.centroids, self_panel=np.arange(panels.n_panels), far_field_factor=far_field_factor
    )


def solve_uniform_flow(
    panels: PanelSet,
    freestream: np.ndarray,
    *,
    far_field_factor: float = 5.0,
    influence: tuple[np.ndarray, np.ndarray] | None = None,
) -> ClosedBodySolution:
    """Solve the steady Dirichlet problem of a closed body (outward normals) in the uniform flow ``freestream``
    (3,), collocating at the panel centroids with the inner-limit self-term. See the module docstring.

    influence : optional (S, C) from :func:`dirichlet_influence` of the same panels (then far_field_factor is
    not used), to reuse the matrices between free streams.
    """
    freestream = np.asarray(freestream, dtype=float)
    if freestream.shape != (3,) or not np.any(freestream):
        raise ValueError(f"freestream must be a non-zero 3-vector, got {freestream}")
    n = panels.n_panels
    if influence is None:
        influence = dirichlet_influence(panels, far_field_factor=far_field_factor)
    source_inf, doublet_inf = influence
    if source_inf.shape != (n, n) or doublet_inf.shape != (n, n):
        raise ValueError(f"influence matrices must be ({n}, {n})")
    sigma = -panels.normals @ freestream
    mu = scipy.linalg.solve(doublet_inf, -source_inf @ sigma)
    tangential_freestream = freestream[None, :] - (panels.normals @ freestream)[:, None] * panels.normals
    q = surface_gradient(panels, mu) + tangential_freestream
    cp = 1.0 - np.einsum("nc,nc->n", q, q) / float(freestream @ freestream)
    return ClosedBodySolution(doublet=mu, source=sigma, surface_velocity=q, pressure_coefficient=cp)
