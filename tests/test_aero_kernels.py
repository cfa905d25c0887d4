"""Panel influence kernels against brute-force quadrature, analytic limits and each other (THEORY.md
section 6, items 5-6). Sign conventions: see rotorcore.aero.kernels."""

import numpy as np
import pytest

from rotorcore.aero.closed_body import sphere_corners
from rotorcore.aero.kernels import (
    doublet_potential,
    induced_velocity,
    panel_set,
    source_doublet_influence,
    vortex_ring_velocity,
)

FOUR_PI = 4.0 * np.pi
EXACT = {"far_field_factor": np.inf}


def rotation(angles):
    a, b, c = angles
    rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    rx = np.array([[1, 0, 0], [0, np.cos(c), -np.sin(c)], [0, np.sin(c), np.cos(c)]])
    return rz @ ry @ rx


def placed(local_corners, angles=(0.4, -0.7, 1.1), offset=(0.3, -1.2, 0.8)):
    """Corners given in a frame where the fluid side is +z (clockwise seen from +z), rotated and shifted."""
    return np.asarray(local_corners, float) @ rotation(angles).T + np.asarray(offset)


# Clockwise seen from +z (the fluid side): irregular planar quadrilateral, triangle, warped quadrilateral.
PLANAR = placed([[0.0, 0.0, 0.0], [0.15, 1.0, 0.0], [1.25, 1.1, 0.0], [0.95, -0.1, 0.0]])
TRIANGLE = placed([[0.0, 0.0, 0.0], [0.3, 0.9, 0.0], [0.3, 0.9, 0.0], [1.0, 0.1, 0.0]])


def warped(amplitude):
    base = np.array([[0.0, 0.0, 0.0], [0.15, 1.0, 0.0], [1.25, 1.1, 0.0], [0.95, -0.1, 0.0]])
    base[:, 2] = amplitude * np.array([1.0, -1.0, 1.0, -1.0])
    return placed(base)


def bilinear_quadrature(corners, points, n_cells=48, n_gauss=8):
    """Source and Green doublet potentials of the bilinear surface through the four corners, by composite
    Gauss-Legendre quadrature in the parameter square (the test's own brute force, no kernel code).
    n_cells: cells along c0 -> c1 and c0 -> c3 (one number for both, or a pair)."""
    g, w = np.polynomial.legendre.leggauss(n_gauss)
    n_u, n_v = (n_cells, n_cells) if np.isscalar(n_cells) else n_cells
    u = ((np.arange(n_u)[:, None] + 0.5 * (g[None, :] + 1.0)) / n_u).ravel()
    v = ((np.arange(n_v)[:, None] + 0.5 * (g[None, :] + 1.0)) / n_v).ravel()
    wu = np.tile(0.5 * w / n_u, n_u)
    wv = np.tile(0.5 * w / n_v, n_v)
    U, V = np.meshgrid(u, v, indexing="ij")
    W = np.outer(wu, wv)[..., None]
    c0, c1, c2, c3 = corners
    U, V = U[..., None], V[..., None]
    Q = (1 - U) * (1 - V) * c0 + U * (1 - V) * c1 + U * V * c2 + (1 - U) * V * c3
    dQ_du = (1 - V) * (c1 - c0) + V * (c2 - c3)
    dQ_dv = (1 - U) * (c3 - c0) + U * (c2 - c1)
    # c0 -> c1 -> c2 is clockwise seen from the fluid side, so dQ/dv x dQ/du points into the fluid.
    n_dS = np.cross(dQ_dv, dQ_du) * W
    dS = np.linalg.norm(n_dS, axis=-1)
    source, doublet = [], []
    for p in points:
        d = p - Q
        r = np.linalg.norm(d, axis=-1)
        source.append(-np.sum(dS / r) / FOUR_PI)
        doublet.append(np.sum(np.einsum("ijc,ijc->ij", n_dS, d) / r**3) / FOUR_PI)
    return np.array(source), np.array(doublet)


def near_points(panels):
    """Points 0.1-2 panel diameters from the panel: above and below the centroid, off the plane close to the
    edges and corners, and in the plane just outside the edges."""
    c, n, D = panels.centroids[0], panels.normals[0], panels.diameters[0]
    corners = panels.corners[0]
    pts = [c + h * D * n for h in (0.1, 0.5, 2.0, -0.1, -1.0)]
    for k in range(4):
        a, b = corners[k], corners[(k + 1) % 4]
        if np.linalg.norm(b - a) < 1e-12:
            continue
        mid = 0.5 * (a + b)
        outward = mid - c - np.dot(mid - c, n) * n
        outward /= np.linalg.norm(outward)
        pts += [
            mid + 0.05 * D * outward + 0.1 * D * n,  # just outside the edge, above
            mid - 0.05 * D * outward - 0.1 * D * n,  # just inside the edge, below
            mid + 0.1 * D * outward,  # in the plane, outside
            a + 0.1 * D * n + 0.03 * D * outward,  # above a corner
        ]
    return np.array(pts)


@pytest.mark.parametrize("corners", [PLANAR, TRIANGLE], ids=["quadrilateral", "triangle"])
def test_planar_panel_matches_quadrature_near_and_far(corners):
    panels = panel_set(corners)
    D = panels.diameters[0]
    rng = np.random.default_rng(3)
    directions = rng.standard_normal((8, 3))
    directions /= np.linalg.norm(directions, axis=1)[:, None]
    far = panels.centroids[0] + np.concatenate([3.0 * D * directions[:4], 12.0 * D * directions[4:]])
    pts = np.concatenate([near_points(panels), far])
    source, doublet = source_doublet_influence(panels, pts, **EXACT)
    source_q, doublet_q = bilinear_quadrature(corners, pts)
    assert np.max(np.abs(source[:, 0] - source_q)) < 1e-12 * np.max(np.abs(source_q))
    assert np.max(np.abs(doublet[:, 0] - doublet_q)) < 1e-12
    # doublet_potential is the same kernel without the source work
    assert np.allclose(doublet_potential(panels, pts, **EXACT), doublet, rtol=0, atol=1e-15)


def test_slender_blade_panel_matches_quadrature_close_to_it():
    """A span x chord panel of the rotor blade is ~30 times longer than wide: check points a fraction of the
    *width* away, including the collocation point of a chordwise neighbour on the curved surface."""
    width, length = 0.03, 1.0
    corners = placed([[0, 0, 0], [0, length, 0], [width, length, 0], [width, 0, 0]])
    panels = panel_set(corners)
    c, n, l, m = panels.centroids[0], panels.normals[0], panels.tangents_l[0], panels.tangents_m[0]
    across = l if abs(l @ (corners[3] - corners[0])) > abs(m @ (corners[3] - corners[0])) else m
    across = across * np.sign(across @ (corners[3] - corners[0]))
    pts = np.array(
        [c + h * width * n for h in (0.3, 1.0, 3.0, -0.5)]
        + [c + (0.5 + f) * width * across + z * width * n for f, z in ((0.3, 0.0), (0.3, 0.3), (-0.2, -0.3))]
        + [c + width * across - 0.1 * width * n]  # neighbour's centroid on a curved (convex) surface
        + [corners[1] + 0.3 * width * n]
    )
    source, doublet = source_doublet_influence(panels, pts, **EXACT)
    source_q, doublet_q = bilinear_quadrature(corners, pts, n_cells=(240, 12))
    assert np.max(np.abs(source[:, 0] - source_q)) < 1e-11 * np.max(np.abs(source_q))
    assert np.max(np.abs(doublet[:, 0] - doublet_q)) < 1e-11


def test_warped_panel_doublet_is_exact_and_source_error_is_first_order_in_warp():
    errors = []
    for amplitude in (0.02, 0.01):
        corners = warped(amplitude)
        panels = panel_set(corners)
        assert np.allclose(panels.local_corners[0, :, 2], amplitude * np.array([1, -1, 1, -1]), atol=1e-14)
        pts = near_points(panels)
        source, doublet = source_doublet_influence(panels, pts, **EXACT)
        source_q, doublet_q = bilinear_quadrature(corners, pts)
        # The doublet (solid angle) depends only on the four straight edges: exact for the bilinear sheet.
        assert np.max(np.abs(doublet[:, 0] - doublet_q)) < 1e-12
        # The source is the exact potential of the panel projected on its mean plane ...
        flat = panels.centroids[0] + np.einsum(
            "kc,cd->kd", panels.local_corners[0, :, :2], np.stack([panels.tangents_l[0], panels.tangents_m[0]])
        )
        source_flat, _ = bilinear_quadrature(flat, pts)
        assert np.max(np.abs(source[:, 0] - source_flat)) < 1e-12 * np.max(np.abs(source_flat))
        # ... which differs from the warped sheet at first order in the warp.
        errors.append(np.max(np.abs(source[:, 0] - source_q)) / np.max(np.abs(source_q)))
    assert errors[0] < 0.05
    assert 1.7 < errors[0] / errors[1] < 2.3


def test_self_term_and_limits_on_the_panel():
    square = panel_set(placed([[0, 0, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0]]))
    c, n = square.centroids[0], square.normals[0]
    source, doublet = source_doublet_influence(square, np.array([c]), self_panel=np.array([0]))
    # integral of 1/rho over the unit square from its centre = 4 ln(1 + sqrt 2)
    assert source[0, 0] == pytest.approx(-4.0 * np.log(1.0 + np.sqrt(2.0)) / FOUR_PI, rel=1e-13)
    assert doublet[0, 0] == -0.5
    # Limits from either side (the solid angle at height eps differs from 1/2 by O(eps / D)).
    eps = 1e-6
    s_pm, c_pm = source_doublet_influence(square, np.array([c + eps * n, c - eps * n]), **EXACT)
    assert c_pm[:, 0] == pytest.approx([0.5, -0.5], abs=1e-5)
    assert s_pm[:, 0] == pytest.approx([source[0, 0]] * 2, abs=1e-5)
    # in the plane outside the panel the doublet vanishes
    assert abs(doublet_potential(square, np.array([c + 3.0 * square.tangents_l[0]]), **EXACT)[0, 0]) < 1e-15


def test_point_singularity_limits_and_far_field_switch():
    panels = panel_set(PLANAR)
    c, n, A, D = panels.centroids[0], panels.normals[0], panels.areas[0], panels.diameters[0]
    direction = np.array([0.3, -0.5, 0.8])
    direction /= np.linalg.norm(direction)
    cos_n = direction @ n
    # Exact formulas far away tend to the point source -A/(4 pi r) and point doublet A cos / (4 pi r^2).
    rel_err = []
    for ratio in (10.0, 20.0, 1000.0):
        r = ratio * D
        s, d = source_doublet_influence(panels, np.array([c + r * direction]), **EXACT)
        rel_err.append(
            (abs(s[0, 0] * r * FOUR_PI / -A - 1.0), abs(d[0, 0] * r**2 * FOUR_PI / (A * cos_n) - 1.0))
        )
    rel_err = np.array(rel_err)
    assert np.all(rel_err[2] < 1e-5)
    # The neglected terms are quadrupole ones: relative error ~ (D / r)^2 (ratio 4 between 10 D and 20 D).
    assert np.all((rel_err[0] / rel_err[1] > 3.5) & (rel_err[0] / rel_err[1] < 4.5))
    # Default kernel: exact inside 5 diameters, point singularities beyond 6, a C1 blend in between.
    pts = c + D * np.outer([4.9, 6.1], direction)
    s_def, d_def = source_doublet_influence(panels, pts)
    s_ex, d_ex = source_doublet_influence(panels, pts, **EXACT)
    assert s_def[0, 0] == s_ex[0, 0] and d_def[0, 0] == d_ex[0, 0]
    r = 6.1 * D
    assert s_def[1, 0] == pytest.approx(-A / (FOUR_PI * r), rel=1e-14)
    assert d_def[1, 0] == pytest.approx(A * cos_n / (FOUR_PI * r**2), rel=1e-14)
    # and its error there is of the size of the quadrupole estimate, (D / r)^2 / 24 for the source of a
    # square (the panel is close to one); allow a factor 2 for its shape
    assert abs(s_def[1, 0] / s_ex[1, 0] - 1.0) < 2.0 * (1.0 / 6.1) ** 2 / 24.0


def test_far_field_blend_is_continuous_in_the_geometry():
    """Across the blend shell (5 to 6 diameters) the default influence moves smoothly from the exact value
    to the point singularity: no jump at either radius, and difference quotients of neighbouring points stay
    of the size of the exact kernel's derivative (an abrupt switch gave a jump of ~1 % of the coefficient)."""
    panels = panel_set(PLANAR)
    c, D = panels.centroids[0], panels.diameters[0]
    direction = np.array([0.3, -0.5, 0.8])
    direction /= np.linalg.norm(direction)
    ratios = np.linspace(4.8, 6.2, 1401)                          # steps of 1e-3 D
    s_def, d_def = source_doublet_influence(panels, c + D * np.outer(ratios, direction))
    s_ex, d_ex = source_doublet_influence(panels, c + D * np.outer(ratios, direction), **EXACT)
    for dflt, ex in ((s_def[:, 0], s_ex[:, 0]), (d_def[:, 0], d_ex[:, 0])):
        slope_exact = np.abs(np.diff(ex)).max()
        assert np.abs(np.diff(dflt)).max() < 1.5 * slope_exact
        # and the blend stays between the exact and point values' error bound
        assert np.abs(dflt / ex - 1.0).max() < 2.0 * (1.0 / 5.0) ** 2


@pytest.mark.parametrize("corners", [PLANAR, warped(0.05), TRIANGLE], ids=["planar", "warped", "triangle"])
def test_doublet_gradient_equals_vortex_ring_velocity(corners):
    panels = panel_set(corners)
    D = panels.diameters[0]
    rng = np.random.default_rng(7)
    pts = panels.centroids[0] + D * rng.uniform(-1.5, 1.5, size=(12, 3))
    pts = np.concatenate([pts, near_points(panels)[:6]])
    h = 1e-5 * D
    grad = np.empty((pts.shape[0], 3))
    for k in range(3):
        step = np.zeros(3)
        step[k] = h
        grad[:, k] = (
            doublet_potential(panels, pts + step, **EXACT)[:, 0] - doublet_potential(panels, pts - step, **EXACT)[:, 0]
        ) / (2 * h)
    velocity = vortex_ring_velocity(corners[None], pts)[:, 0]
    scale = np.linalg.norm(velocity, axis=1)
    assert np.all(np.linalg.norm(grad - velocity, axis=1) < 1e-7 * np.maximum(scale, 1.0 / D))


def _segment_reference(a, b, p, core):
    """Single straight segment by angles: Gamma / (4 pi h) (cos a1 - cos a2) times the Vatistas n = 2 factor."""
    e = (b - a) / np.linalg.norm(b - a)
    foot = a + np.dot(p - a, e) * e
    h_vec = p - foot
    h = np.linalg.norm(h_vec)
    cos1 = np.dot(p - a, e) / np.linalg.norm(p - a)
    cos2 = np.dot(p - b, e) / np.linalg.norm(p - b)
    speed = (cos1 - cos2) / (FOUR_PI * h) * h**2 / np.sqrt(core**4 + h**4)
    return speed * np.cross(e, h_vec / h)


def test_vortex_ring_core_matches_segment_reference():
    corners = placed([[0, 0, 0], [0, 3.0, 0], [0.5, 3.0, 0], [0.5, 0, 0]])
    core = 0.05
    n = panel_set(corners).normals[0]
    # Points near the middle of the first long edge, inside and outside the core, off the plane.
    a, b = corners[0], corners[1]
    mid = 0.5 * (a + b)
    side = np.cross(b - a, n)
    side /= np.linalg.norm(side)
    pts = np.array([mid + h * (np.cos(t) * side + np.sin(t) * n) for h in (0.01, 0.05, 0.2) for t in (0.3, 2.0)])
    expected = np.array([sum(_segment_reference(corners[k], corners[(k + 1) % 4], p, core) for k in range(4)) for p in pts])
    got = vortex_ring_velocity(corners[None], pts, core_radius=core)[:, 0]
    assert np.allclose(got, expected, rtol=1e-10, atol=0)
    # far from every edge the core hardly matters: the Vatistas factor is 1 - (r_c / h)^4 / 2 + ...
    far = np.array([mid + 1.3 * n])
    with_core = vortex_ring_velocity(corners[None], far, core_radius=core)
    without = vortex_ring_velocity(corners[None], far)
    assert 0.0 < np.linalg.norm(with_core - without) / np.linalg.norm(without) < 4.0 * (core / 1.3) ** 4
    # on an edge's line (its end node included) the velocity of that edge is zero, finite for the others
    on_node = vortex_ring_velocity(corners[None], corners[:1], core_radius=core)
    assert np.all(np.isfinite(on_node))
    assert np.allclose(
        on_node[0, 0], sum(_segment_reference(corners[k], corners[(k + 1) % 4], corners[0], core) for k in (1, 2)), rtol=1e-8
    )


def test_vortex_velocity_is_translation_invariant():
    """The Biot-Savart products are expanded about the geometry, so far-away coordinates cost no accuracy."""
    corners = placed([[0, 0, 0], [0, 0.05, 0], [0.01, 0.05, 0], [0.01, 0, 0]])
    pts = corners[0] + np.array([[0.003, 0.02, 0.002], [0.0, 0.0, 1e-3], [0.2, -0.1, 0.05]])
    shift = np.array([1e3, -2e3, 5e2])
    ref = vortex_ring_velocity(corners[None], pts, core_radius=1e-3)
    moved = vortex_ring_velocity(corners[None] + shift, pts + shift, core_radius=1e-3)
    summed = induced_velocity(corners[None] + shift, np.ones(1), pts + shift, core_radius=1e-3)
    assert np.allclose(moved, ref, rtol=1e-9, atol=0)
    assert np.allclose(summed, ref[:, 0], rtol=1e-9, atol=0)


@pytest.mark.parametrize("core", [0.0, 0.02])
def test_induced_velocity_equals_sum_of_rings_on_a_structured_sheet(core):
    # 6 x 5 wavy sheet: interior edges are shared, so the merged-edge path is exercised.
    s, t = np.meshgrid(np.linspace(0, 1, 7), np.linspace(0, 0.8, 6), indexing="ij")
    nodes = np.stack([s, t, 0.1 * np.sin(3 * s) * np.cos(2 * t)], axis=-1)
    i, j = np.meshgrid(np.arange(6), np.arange(5), indexing="ij")
    corners = np.stack([nodes[i, j], nodes[i, j + 1], nodes[i + 1, j + 1], nodes[i + 1, j]], axis=2).reshape(-1, 4, 3)
    rng = np.random.default_rng(11)
    strengths = rng.standard_normal(corners.shape[0])
    pts = np.concatenate([rng.uniform(-0.2, 1.2, size=(40, 3)), nodes[2:4, 2]])  # includes two sheet nodes
    expected = np.einsum("mnc,n->mc", vortex_ring_velocity(corners, pts, core_radius=core), strengths)
    got = induced_velocity(corners, strengths, pts, core_radius=core, block_size=7)
    if core == 0.0:
        # nodes of the sheet are singular without a core; compare the field points only
        got, expected = got[:40], expected[:40]
    assert np.allclose(got, expected, rtol=0, atol=1e-12 * np.abs(expected).max())
    # uniform strength: interior edges cancel and only the boundary loop remains
    uniform = induced_velocity(corners, np.ones(corners.shape[0]), pts[:40], core_radius=core)
    # same sense as each ring: along +t at s = 0, +s at the last t, -t at s = 1, -s at t = 0
    boundary = np.concatenate([nodes[0, :], nodes[1:, -1], nodes[-1, -2::-1], nodes[-2:0:-1, 0]])
    loop_start, loop_end = boundary, np.roll(boundary, -1, axis=0)
    ref = np.zeros_like(uniform)
    for a, b in zip(loop_start, loop_end):
        ref += np.array([_segment_reference(a, b, p, core) for p in pts[:40]])
    assert np.allclose(uniform, ref, rtol=0, atol=1e-11 * np.abs(ref).max())


def _cube_corners(n):
    """Cube [-1, 1]^3 with n x n panels per face, clockwise seen from outside."""
    g = np.linspace(-1, 1, n + 1)
    faces = []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            u, v = np.meshgrid(g, g, indexing="ij")
            nodes = np.zeros(u.shape + (3,))
            a1, a2 = (axis + 1) % 3, (axis + 2) % 3
            nodes[..., axis] = sign
            nodes[..., a1], nodes[..., a2] = u, v
            i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
            quad = np.stack([nodes[i, j], nodes[i, j + 1], nodes[i + 1, j + 1], nodes[i + 1, j]], axis=2)
            # (a1, a2, axis) is right-handed and the order goes +a2, +a1, -a2: clockwise seen from +axis
            if sign < 0:
                quad = quad[:, :, ::-1]
            faces.append(quad.reshape(-1, 4, 3))
    return np.concatenate(faces)


@pytest.mark.parametrize("body", ["cube", "sphere"])
def test_closed_body_doublet_sums(body):
    corners = _cube_corners(8) if body == "cube" else sphere_corners(10, 20)
    panels = panel_set(corners)
    assert np.all(np.einsum("nc,nc->n", panels.normals, panels.centroids) > 0)  # outward
    rng = np.random.default_rng(5)
    inside = rng.uniform(-0.5, 0.5, size=(10, 3))
    outside = rng.standard_normal((10, 3))
    outside *= (2.0 + rng.uniform(0, 2, 10) / np.linalg.norm(outside, axis=1))[:, None]
    n = panels.n_panels
    _, c_in = source_doublet_influence(panels, inside, **EXACT)
    _, c_out = source_doublet_influence(panels, outside, **EXACT)
    _, c_self = source_doublet_influence(panels, panels.centroids, self_panel=np.arange(n), **EXACT)
    assert np.allclose(c_in.sum(axis=1), -1.0, rtol=0, atol=1e-12)
    assert np.allclose(c_out.sum(axis=1), 0.0, rtol=0, atol=1e-12)
    assert np.allclose(c_self.sum(axis=1), -1.0, rtol=0, atol=1e-12)
    # The default far-field switch perturbs the sums only by the neglected quadrupole terms, relative size
    # below (3/16)(D/r)^2 per panel for a square (see test_point_singularity_limits_and_far_field_switch).
    _, c_self_default = source_doublet_influence(panels, panels.centroids, self_panel=np.arange(n))
    distance = np.linalg.norm(panels.centroids[:, None] - panels.centroids[None], axis=-1)
    far = distance > 5.0 * panels.diameters[None]
    assert far.mean() > 0.1
    ratio_sq = np.where(far, panels.diameters[None] / np.where(far, distance, 1.0), 0.0) ** 2
    quadrupole_bound = 3.0 / 16.0 * np.sum(np.abs(c_self) * ratio_sq, axis=1)
    deviation = np.abs(c_self_default.sum(axis=1) + 1.0)
    assert np.all(deviation <= quadrupole_bound + 1e-14)
    assert np.max(deviation) > 0.0


def test_green_identity_on_a_closed_body_fixes_source_relative_to_doublet():
    """Green's third identity for the exterior field phi = 1 / |x - x0| (x0 inside): sum_j C_j phi_j +
    sum_j S_j dphi/dn_j equals phi(P) outside, 0 inside and 0 at the collocation points (inner limit). This
    pins the sign and the normalisation of the source relative to the doublet (the Dirichlet equation of
    THEORY.md section 4.1); the constant-strength discretisation error falls at second order."""
    x0 = np.array([0.2, -0.1, 0.3])
    outside = np.array([[2.0, 0.3, -0.5], [0.1, 1.6, 0.9], [-1.5, -1.2, 0.2]])
    inside = np.array([[-0.3, 0.2, -0.1], [0.4, 0.1, 0.5]])
    exact = np.r_[1.0 / np.linalg.norm(outside - x0, axis=1), 0.0, 0.0]
    field_err, surface_err, h = [], [], []
    for n in (10, 14, 20):
        panels = panel_set(sphere_corners(n, 2 * n))
        d = panels.centroids - x0
        r = np.linalg.norm(d, axis=1)
        phi = 1.0 / r
        dphi_dn = -np.einsum("nc,nc->n", d, panels.normals) / r**3
        s_f, c_f = source_doublet_influence(panels, np.vstack([outside, inside]))
        s_s, c_s = source_doublet_influence(panels, panels.centroids, self_panel=np.arange(panels.n_panels))
        field_err.append(np.max(np.abs(c_f @ phi + s_f @ dphi_dn - exact)))
        surface_err.append(np.max(np.abs(c_s @ phi + s_s @ dphi_dn)))
        h.append(np.pi / n)
    assert field_err[-1] < 0.01 * np.max(exact)
    assert np.polyfit(np.log(h), np.log(field_err), 1)[0] > 1.7
    assert np.polyfit(np.log(h), np.log(surface_err), 1)[0] > 1.7


def test_blocking_does_not_change_results():
    panels = panel_set(sphere_corners(6, 10))
    pts = np.random.default_rng(2).standard_normal((23, 3))
    s1, c1 = source_doublet_influence(panels, pts, block_size=4)
    s2, c2 = source_doublet_influence(panels, pts, block_size=1000)
    assert np.array_equal(s1, s2) and np.array_equal(c1, c2)
    v1 = vortex_ring_velocity(panels.corners, pts, block_size=3)
    v2 = vortex_ring_velocity(panels.corners, pts)
    assert np.allclose(v1, v2, rtol=0, atol=1e-15 * np.abs(v2).max())


def test_panel_set_geometry_and_validation():
    base = np.array([[0.0, 0.0], [0.15, 1.0], [1.25, 1.1], [0.95, -0.1]])  # PLANAR before placing
    x, y = base[:, 0], base[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = -0.5 * cross.sum()  # clockwise, so the shoelace sum is negative
    centroid_2d = np.array([((x + xn) * cross).sum(), ((y + yn) * cross).sum()]) / (-6.0 * area)
    panels = panel_set(PLANAR)
    assert panels.areas[0] == pytest.approx(area, rel=1e-14)
    assert np.allclose(panels.centroids[0], placed([[*centroid_2d, 0.0]])[0], atol=1e-14)
    n, l, m = panels.normals[0], panels.tangents_l[0], panels.tangents_m[0]
    assert np.allclose([n @ n, l @ l, m @ m, n @ l, n @ m], [1, 1, 1, 0, 0], atol=1e-14)
    assert np.allclose(np.cross(l, m), n, atol=1e-14)
    assert np.allclose(n, rotation((0.4, -0.7, 1.1))[:, 2], atol=1e-14)  # the fluid side +z of the placing frame
    assert panels.diameters[0] == pytest.approx(max(np.linalg.norm(base[2] - base[0]), np.linalg.norm(base[3] - base[1])))
    tri = panel_set(TRIANGLE)
    assert np.allclose(tri.centroids[0], TRIANGLE[[0, 1, 3]].mean(axis=0), atol=1e-14)
    with pytest.raises(ValueError):
        panel_set(np.zeros((1, 4, 3)))
    with pytest.raises(ValueError):
        panel_set(np.zeros((2, 3, 3)))
