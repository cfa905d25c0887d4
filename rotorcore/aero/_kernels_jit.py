"""Compiled (numba) loops of two hot paths: the source/doublet influence kernel (the same arithmetic as
``kernels._influence`` and ``kernels._near_field``, pair by pair, without the block temporaries) and the
wake-row recursion of ``discrete.WakeLayout.shift_resolve`` (the resolvent solves of the root tracking).

Used by ``kernels._influence`` when numba imports (``AVAILABLE``); the numpy path stays as the reference and
the fallback (``tests/test_aero_kernels_jit.py`` holds the two to round-off). Compiled in memory on first
use in each process (no cache files are written).
"""

from __future__ import annotations

import math

import numpy as np

try:  # pragma: no cover - exercised by whichever environment runs the tests
    import numba

    AVAILABLE = True
except ImportError:  # pragma: no cover
    numba = None
    AVAILABLE = False

_FOUR_PI = 4.0 * math.pi


def _solid_angle(x, y, z, d):
    """Van Oosterom-Strackee solid angle of triangles (0, 1, 2) and (0, 2, 3); x, y, z, d: 4-element arrays."""
    cross_x = y[0] * z[2] - z[0] * y[2]
    cross_y = z[0] * x[2] - x[0] * z[2]
    cross_z = x[0] * y[2] - y[0] * x[2]
    triple_a = -(x[1] * cross_x + y[1] * cross_y + z[1] * cross_z)
    triple_b = x[3] * cross_x + y[3] * cross_y + z[3] * cross_z
    dot02 = x[0] * x[2] + y[0] * y[2] + z[0] * z[2]
    den_a = (d[0] * d[1] * d[2] + (x[0] * x[1] + y[0] * y[1] + z[0] * z[1]) * d[2] + dot02 * d[1]
             + (x[1] * x[2] + y[1] * y[2] + z[1] * z[2]) * d[0])
    den_b = (d[0] * d[2] * d[3] + dot02 * d[3] + (x[0] * x[3] + y[0] * y[3] + z[0] * z[3]) * d[2]
             + (x[2] * x[3] + y[2] * y[3] + z[2] * z[3]) * d[0])
    return 2.0 * (math.atan2(triple_a, den_a) + math.atan2(triple_b, den_b))


def _influence_loop(points, centroids, normals, tangents_l, tangents_m, local_corners, diameters, areas,
                    self_panel, far_radius, blend, use_far, with_source, source, doublet):
    """Fill doublet (M, N) and, if with_source, source (M, N) in place.

    far_radius (N,): exact inside it, point singularities beyond (1 + blend) far_radius, smoothstep blend
    between (use_far False: exact everywhere). self_panel (M,): the panel whose collocation point each point
    is, or -1.
    """
    n_points = points.shape[0]
    n_panels = centroids.shape[0]
    x = np.empty(4)
    y = np.empty(4)
    z = np.empty(4)
    d = np.empty(4)
    zp = np.empty(4)
    dp = np.empty(4)
    for i in range(n_points):
        px0 = points[i, 0]
        py0 = points[i, 1]
        pz0 = points[i, 2]
        own = self_panel[i]
        for j in range(n_panels):
            dx = px0 - centroids[j, 0]
            dy = py0 - centroids[j, 1]
            dz = pz0 - centroids[j, 2]
            r_sq = dx * dx + dy * dy + dz * dz
            on_panel = own == j
            near = on_panel or not use_far or r_sq <= (far_radius[j] * (1.0 + blend)) ** 2
            scale = areas[j] / _FOUR_PI
            if not near:
                inv_r = 1.0 / math.sqrt(r_sq)
                normal_dist = dx * normals[j, 0] + dy * normals[j, 1] + dz * normals[j, 2]
                doublet[i, j] = scale * normal_dist * inv_r * inv_r * inv_r
                if with_source:
                    source[i, j] = -scale * inv_r
                continue
            # exact near field, in the panel frame
            lx = dx * tangents_l[j, 0] + dy * tangents_l[j, 1] + dz * tangents_l[j, 2]
            ly = dx * tangents_m[j, 0] + dy * tangents_m[j, 1] + dz * tangents_m[j, 2]
            lz = dx * normals[j, 0] + dy * normals[j, 1] + dz * normals[j, 2]
            if on_panel:
                lz = 0.0
            warped = False
            for k in range(4):
                x[k] = local_corners[j, k, 0] - lx
                y[k] = local_corners[j, k, 1] - ly
                h = local_corners[j, k, 2]
                if h != 0.0:
                    warped = True
                z[k] = h - lz
                d[k] = math.sqrt(x[k] * x[k] + y[k] * y[k] + z[k] * z[k])
            c_near = -0.5 if on_panel else _solid_angle(x, y, z, d) / _FOUR_PI
            s_near = 0.0
            if with_source:
                if warped:      # the source of the projected panel: same in-plane corners, zero height
                    for k in range(4):
                        zp[k] = -lz
                        dp[k] = math.sqrt(x[k] * x[k] + y[k] * y[k] + zp[k] * zp[k])
                    planar = -0.5 if on_panel else _solid_angle(x, y, zp, dp) / _FOUR_PI
                else:
                    for k in range(4):
                        dp[k] = d[k]
                    planar = c_near
                edge_sum = 0.0
                for k in range(4):
                    kn = (k + 1) % 4
                    ex = x[kn] - x[k]
                    ey = y[kn] - y[k]
                    length = math.sqrt(ex * ex + ey * ey)
                    if not length > 1e-14 * diameters[j]:
                        continue
                    inward = (y[k] * ex - x[k] * ey) / length
                    sum_r = dp[k] + dp[kn]
                    log_den = sum_r - length
                    if log_den > 0.0 and inward != 0.0:
                        edge_sum += inward * math.log((sum_r + length) / log_den)
                s_near = -edge_sum / _FOUR_PI + lz * planar
            if use_far and blend > 0.0 and not on_panel:
                t = (math.sqrt(r_sq) / far_radius[j] - 1.0) / blend
                if t > 0.0:
                    if t > 1.0:
                        t = 1.0
                    w = 1.0 - t * t * (3.0 - 2.0 * t)
                    inv_r = 1.0 / math.sqrt(r_sq)
                    normal_dist = dx * normals[j, 0] + dy * normals[j, 1] + dz * normals[j, 2]
                    c_near = w * c_near + (1.0 - w) * scale * normal_dist * inv_r * inv_r * inv_r
                    if with_source:
                        s_near = w * s_near + (1.0 - w) * (-scale * inv_r)
            doublet[i, j] = c_near
            if with_source:
                source[i, j] = s_near


def _row_recursion(rows, z, last_row_factor, out):
    """out[s, r, c] = (rows[s, r, c] + out[s, r - 1, c]) / pivot_r, pivot z (z - last_row_factor on the last
    row): the per-strip wake-row recursion of ``discrete.WakeLayout.shift_resolve``; rows (n_strips, n_rows,
    k) of out's dtype."""
    n_strips, n_rows, n_cols = rows.shape
    last = z - last_row_factor
    for s in range(n_strips):
        for c in range(n_cols):
            out[s, 0, c] = rows[s, 0, c] / (last if n_rows == 1 else z)
        for r in range(1, n_rows):
            pivot = last if r == n_rows - 1 else z
            for c in range(n_cols):          # contiguous in c
                out[s, r, c] = (rows[s, r, c] + out[s, r - 1, c]) / pivot


if AVAILABLE:
    _solid_angle = numba.njit(cache=False, nogil=True)(_solid_angle)
    _influence_loop = numba.njit(cache=False, nogil=True)(_influence_loop)
    _row_recursion = numba.njit(cache=False, nogil=True)(_row_recursion)


def row_recursion(rows: np.ndarray, z, last_row_factor: float) -> np.ndarray:
    """(n_strips, n_rows, k) solution of the row recursion (see ``_row_recursion``), dtype of rows and z."""
    dtype = np.result_type(rows, z, float)
    rows = np.ascontiguousarray(rows, dtype=dtype)
    out = np.empty(rows.shape, dtype=dtype)
    scalar = complex(z) if np.issubdtype(dtype, np.complexfloating) else float(z)
    _row_recursion(rows, scalar, float(last_row_factor), out)
    return out


def influence(panels, points, self_panel, far_radius, blend, with_source):
    """(source or None, doublet) of ``kernels._influence`` by the compiled loop; far_radius None: exact."""
    n_points, n_panels = points.shape[0], panels.n_panels
    doublet = np.empty((n_points, n_panels))
    source = np.empty((n_points, n_panels)) if with_source else np.empty((0, 0))
    use_far = far_radius is not None
    radius = np.ascontiguousarray(far_radius if use_far else np.zeros(n_panels), dtype=float)
    _influence_loop(np.ascontiguousarray(points, dtype=float), np.ascontiguousarray(panels.centroids),
                    np.ascontiguousarray(panels.normals), np.ascontiguousarray(panels.tangents_l),
                    np.ascontiguousarray(panels.tangents_m), np.ascontiguousarray(panels.local_corners),
                    np.ascontiguousarray(panels.diameters), np.ascontiguousarray(panels.areas),
                    np.ascontiguousarray(self_panel, dtype=np.int64), radius, float(blend), use_far,
                    bool(with_source), source, doublet)
    return (source if with_source else None), doublet
