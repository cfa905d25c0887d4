"""Benchmark of the panel influence kernels (rotorcore.aero.kernels) on rotor-sized problems.

Run with BLAS threads capped at one, e.g.

    OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 python benchmarks/bench_influence.py

It prints timings, pair throughputs and their ratios to the targets of issue 4 (all influence matrices at the
default discretisation in < 10 s; a 57,600-panel wake assembly at ~5,000 points in < 2 min and < 4 GB), all
measured in this one run. The geometry is a stand-in built here (NACA 0012 rectangular blades with a helical
wake of constant pitch), sized like the paper's discretisation; it is not the package's blade geometry.
"""

from __future__ import annotations

import argparse
import os
import resource
import time
import tracemalloc

import numpy as np

from rotorcore.aero.kernels import doublet_potential, induced_velocity, panel_set, source_doublet_influence

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    if os.environ.get(_var) != "1":
        print(f"warning: {_var} is not 1; timings may use several BLAS threads")


def naca0012_blade(n_chord: int, n_span: int, chord: float, root: float, pitch: float, azimuth: float):
    """Corners (n_chord * n_span, 4, 3) of a rectangular NACA 0012 blade, quarter chord on the x axis.

    Chordwise nodes: cosine spacing from the trailing edge along the lower surface to the leading edge and
    back along the upper surface; spanwise uniform from ``root`` to 1. Leading edge towards +y.
    """
    half = n_chord // 2
    beta = np.linspace(0.0, np.pi, half + 1)
    xc = 0.5 * (1.0 - np.cos(beta))  # 0 at LE, 1 at TE
    t = 0.12
    thick = 5 * t * (0.2969 * np.sqrt(xc) - 0.1260 * xc - 0.3516 * xc**2 + 0.2843 * xc**3 - 0.1036 * xc**4)
    thick[-1] = 0.0
    # section loop: TE -> lower -> LE -> upper -> TE; y_sec towards the leading edge, z_sec up
    xs = np.concatenate([xc[::-1], xc[1:]])
    zs = np.concatenate([-thick[::-1], thick[1:]])
    y_sec = (0.25 - xs) * chord
    z_sec = zs * chord
    y_rot = y_sec * np.cos(pitch) - z_sec * np.sin(pitch)
    z_rot = y_sec * np.sin(pitch) + z_sec * np.cos(pitch)
    r = np.linspace(root, 1.0, n_span + 1)
    nodes = np.stack(np.broadcast_arrays(r[:, None], y_rot[None, :], z_rot[None, :]), axis=-1)  # (span, chord, 3)
    ca, sa = np.cos(azimuth), np.sin(azimuth)
    rot = np.array([[ca, -sa, 0.0], [sa, ca, 0.0], [0.0, 0.0, 1.0]])
    nodes = nodes @ rot.T
    i, j = np.meshgrid(np.arange(n_span), np.arange(n_chord), indexing="ij")
    # Clockwise seen from outside the section loop, so the normals point into the fluid.
    corners = np.stack([nodes[i, j], nodes[i + 1, j], nodes[i + 1, j + 1], nodes[i, j + 1]], axis=2)
    return corners.reshape(-1, 4, 3), nodes


def helical_wake(te_nodes: np.ndarray, n_rows: int, dpsi: float, descent: float):
    """Corners (n_strips * n_rows, 4, 3) of a wake trailing from the trailing-edge nodes (n_strips + 1, 3),
    rotating backwards by ``dpsi`` per row and descending ``descent`` per radian of wake age."""
    age = np.arange(n_rows + 1) * dpsi
    ca, sa = np.cos(-age), np.sin(-age)
    x = te_nodes[None, :, 0] * ca[:, None] - te_nodes[None, :, 1] * sa[:, None]
    y = te_nodes[None, :, 0] * sa[:, None] + te_nodes[None, :, 1] * ca[:, None]
    z = te_nodes[None, :, 2] - descent * age[:, None]
    nodes = np.stack([x, y, z], axis=-1)  # (rows+1, strips+1, 3)
    n_strips = te_nodes.shape[0] - 1
    s, r = np.meshgrid(np.arange(n_strips), np.arange(n_rows), indexing="ij")
    corners = np.stack([nodes[r, s], nodes[r, s + 1], nodes[r + 1, s + 1], nodes[r + 1, s]], axis=2)
    return corners.reshape(-1, 4, 3)


def rotor(n_rows: int, dpsi: float, n_chord=28, n_span=10, n_blades=2, chord=np.pi / 40, root=0.1):
    bodies, wakes = [], []
    for b in range(n_blades):
        body, nodes = naca0012_blade(n_chord, n_span, chord, root, np.radians(8.0), 2 * np.pi * b / n_blades)
        bodies.append(body)
        wakes.append(helical_wake(nodes[:, 0], n_rows, dpsi, descent=0.01))
    return np.concatenate(bodies), np.concatenate(wakes)


def timed(fn, *args, **kw):
    t0 = time.perf_counter()
    out = fn(*args, **kw)
    return out, time.perf_counter() - t0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=5000, help="field points for the large wake sum")
    parser.add_argument("--wake-rows", type=int, default=2880, help="rows per strip of the large wake")
    parser.add_argument("--numpy", action="store_true", help="time the numpy kernel instead of the compiled loop")
    args = parser.parse_args(argv)

    # Default discretisation: 2 blades x 28 x 10 body panels, 2 x 10 strips x 144 wake rows (5 deg, 2 revs).
    body_corners, wake_corners = rotor(n_rows=144, dpsi=np.radians(5.0))
    body = panel_set(body_corners)
    wake = panel_set(wake_corners)
    n_body, n_wake = body.n_panels, wake.n_panels
    import rotorcore.aero.kernels as kernels_module
    if args.numpy:
        kernels_module.USE_COMPILED = False
    if kernels_module.USE_COMPILED:     # compile the numba loop (once per process) outside the timings
        source_doublet_influence(body, body.centroids[:2], self_panel=np.arange(2))
    print(f"kernel: {'compiled (numba)' if kernels_module.USE_COMPILED else 'numpy'}")
    (s_bb, c_bb), t_bb = timed(source_doublet_influence, body, body.centroids, self_panel=np.arange(n_body))
    c_wb, t_wb = timed(doublet_potential, wake, body.centroids)
    _, t_bb_exact = timed(
        source_doublet_influence, body, body.centroids, self_panel=np.arange(n_body), far_field_factor=np.inf
    )
    total = t_bb + t_wb
    # the C1 far-field blend (kernels.FAR_FIELD_BLEND) against the abrupt switch it replaced, same run
    blend = kernels_module.FAR_FIELD_BLEND
    kernels_module.FAR_FIELD_BLEND = 0.0
    try:
        _, t_bb_abrupt = timed(source_doublet_influence, body, body.centroids, self_panel=np.arange(n_body))
        _, t_wb_abrupt = timed(doublet_potential, wake, body.centroids)
    finally:
        kernels_module.FAR_FIELD_BLEND = blend
    print(f"far-field blend {blend:.0%}: all matrices {total:.3f} s vs {t_bb_abrupt + t_wb_abrupt:.3f} s with the abrupt "
          f"switch (ratio {total / (t_bb_abrupt + t_wb_abrupt):.2f})")
    print(f"body panels {n_body}, wake panels {n_wake}")
    print(f"body on body  S+C : {t_bb:7.3f} s   {n_body**2 / t_bb:10.3e} pairs/s (far field disabled: {t_bb_exact:.3f} s)")
    print(f"wake on body  C   : {t_wb:7.3f} s   {n_body * n_wake / t_wb:10.3e} pairs/s")
    print(f"all influence matrices: {total:.3f} s = {total / 10.0:.3f} x the 10 s target")
    print(f"  orientation check: row sums of C on the open-ended blades range {c_bb.sum(1).min():.3f} .. "
          f"{c_bb.sum(1).max():.3f} (-1 plus the solid angle of the open root and tip over 4 pi)")

    # Large wake: 0.25 deg step, 2 revolutions -> 2 x 10 x 2880 = 57,600 panels, at ~5,000 points.
    _, big_wake = rotor(n_rows=args.wake_rows, dpsi=np.radians(720.0 / args.wake_rows))
    big_wake_panels = panel_set(big_wake)
    c_big, t_big_c = timed(doublet_potential, big_wake_panels, body.centroids)
    print(f"wake on body  C   : {t_big_c:7.3f} s   {n_body * big_wake.shape[0] / t_big_c:10.3e} pairs/s "
          f"({big_wake.shape[0]} wake panels, the 0.25 deg step of the paper)")
    del c_big
    rng = np.random.default_rng(1)
    strengths = rng.standard_normal(big_wake.shape[0])
    points = np.concatenate([body.centroids, big_wake[:: max(1, big_wake.shape[0] // args.points), 0]])[: args.points]
    core = 0.05 * np.pi / 40
    tracemalloc.start()
    velocity, t_big = timed(induced_velocity, big_wake, strengths, points, core_radius=core)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    pairs = big_wake.shape[0] * points.shape[0]
    print(f"vortex-ring wake {big_wake.shape[0]} panels at {points.shape[0]} points: {t_big:.2f} s "
          f"({pairs / t_big:.3e} ring-point pairs/s) = {t_big / 120.0:.3f} x the 2 min target")
    print(f"  peak traced numpy memory {peak / 2**20:.1f} MB = {peak / 4 / 2**30:.4f} x the 4 GB target; "
          f"process max RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**10:.0f} MB")
    # Cross-check of the merged-edge sum against the per-ring kernel on a subset (same run).
    sub = slice(0, 2000)
    from rotorcore.aero.kernels import vortex_ring_velocity

    ref = np.einsum("mnc,n->mc", vortex_ring_velocity(big_wake[sub], points[:200], core_radius=core), strengths[sub])
    got = induced_velocity(big_wake[sub], strengths[sub], points[:200], core_radius=core)
    print(f"  merged-edge sum vs per-ring sum on a subset: max |diff| / max |v| = "
          f"{np.abs(got - ref).max() / np.abs(ref).max():.2e}")
    return velocity


if __name__ == "__main__":
    main()
