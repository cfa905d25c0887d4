"""The mrom stage's eigenbasis: dense decomposition vs rotorcore.mrom_resolvent, on the paper's rotor.

    python benchmarks/bench_resolvent_basis.py [--pitch 11] [--modes 4,20,40] [override ...]

For the `time_response` rotor (flutter_boundary properties, default discretisation: 28 x 10 panels per blade,
5 deg step, n_wake = 2,880; Hydra overrides after the options) at each pitch it builds the rigid-geometry
wake-only system as the mrom stage does and the equilibrium and linear model as the flutter search does, then
prints, from one run with BLAS capped at one thread:
- the time of the dense basis (scipy.linalg.eig, every left and right vector) and of the resolvent basis for
  the largest mode count, with its multipliers from the blade-phasing blocks of T (as the mrom stage builds
  it) and from the whole T, and their ratios;
- per mode count: the method the resolvent basis used ("dense" if it fell back), the largest multiplier
  difference, the worst left-vector residual of each basis (the dense one, ``wake_eigenbasis`` for the
  largest count truncated, and the dense vectors biorthonormalised over the kept set only), and the largest
  difference of the structural roots of the coupled MROM (static correction) against the dense and the
  kept-set bases [per rev] ("nan" when a reference is singular or loses a root; the numerical rank of the
  dense right vectors is printed);
- prefix consistency: the roots of a basis built for n modes against the first n modes of the largest basis
  (what the mrom stage stores for the sweep's largest n_modes, while a flutter search rebuilds its own n).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from pathlib import Path

for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import numpy as np  # noqa: E402
import scipy.linalg as la  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from root_matched_wake import linearize_config  # noqa: E402

from pipeline.stages._panel import panel_settings, rigid_rotor  # noqa: E402
from pipeline.stages._wakes import equilibrium_chain  # noqa: E402
from rotorcore.aero.panel_aero import dynamic_system, hover_wake  # noqa: E402
from rotorcore.aeroelastic3d import modal_wake_space, panel_roots  # noqa: E402
from rotorcore.mrom import (WakeEigenbasis, _biorthonormalise, _paired_triplets, wake_eigenbasis,  # noqa: E402
                            wake_only_system)
from rotorcore.mrom_resolvent import resolvent_eigenbasis  # noqa: E402


def left_residual(wake, basis):
    y, z = basis.left, basis.multipliers
    return float((np.linalg.norm(wake.apply_transpose(y) - y * z, axis=0) / np.linalg.norm(y, axis=0)).max())


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pitch", default="11")
    ap.add_argument("--modes", default="4,20,40")
    args, overrides = ap.parse_known_args(argv)
    counts = [int(n) for n in args.modes.split(",")]
    for pitch in [float(p) for p in args.pitch.split(",")]:
        config = linearize_config(overrides, pitch)
        blade, lin, _ = equilibrium_chain(config, pitch)
        hover = hover_wake(rigid_rotor(config["rotor"]), panel_settings(config), math.radians(pitch))
        wake = wake_only_system(dynamic_system(hover.model.system, panel_settings(config)))
        t0 = time.perf_counter()
        dense = wake_eigenbasis(wake, n_modes=max(counts), method="dense")
        t_dense = time.perf_counter() - t0
        z_d, vl, vr = la.eig(wake.transition_matrix(), left=True, right=True)
        _, _, raw = _paired_triplets(z_d, vr, np.conj(vl) / np.sum(np.conj(vl) * vr, axis=0), 1e-10, False, "modulus")
        raw_left = raw
        t0 = time.perf_counter()
        n_blades = int(config["rotor"]["n_blades"])
        largest = resolvent_eigenbasis(wake, max(counts), n_blades=n_blades)
        t_fast = time.perf_counter() - t0
        t0 = time.perf_counter()
        whole = resolvent_eigenbasis(wake, max(counts))
        t_whole = time.perf_counter() - t0
        print(f"pitch {pitch:g} deg, n_wake {wake.n_wake}: dense {t_dense:.1f} s, resolvent {t_fast:.1f} s "
              f"({largest.method}; multipliers from the {n_blades} blade-phasing blocks) for {max(counts)} modes: "
              f"{t_dense / t_fast:.2f}x; from the whole T {t_whole:.1f} s ({whole.method}): {t_dense / t_whole:.2f}x, "
              f"max|dz| blocks vs whole {np.abs(largest.multipliers - whole.multipliers).max():.1e}")

        def roots(basis, n):
            if basis is None:
                return math.nan
            try:
                return np.array([r.s for r in panel_roots(lin, blade, modal_wake_space(lin, basis, n, True))])
            except RuntimeError:     # the root tracking lost a root: a degenerate reference (kept-set basis)
                return math.nan

        for n in counts:
            fast = resolvent_eigenbasis(wake, n, n_blades=n_blades)
            r = fast.n_kept(n)
            ref = roots(dense, n)
            prefix = WakeEigenbasis(largest.multipliers[:r], largest.right[:, :r], largest.left[:, :r], "prefix")
            # the dense vectors with their left ones biorthonormalised over the kept set only (not all modes)
            try:
                kept_left = _biorthonormalise(dense.right[:, :r], raw_left[:, :r])
                kept = WakeEigenbasis(dense.multipliers[:r], dense.right[:, :r], kept_left, "kept")
            except np.linalg.LinAlgError:       # the dense right vectors of a cluster are dependent
                kept = None
            rank = np.linalg.matrix_rank(dense.right[:, :r] / np.linalg.norm(dense.right[:, :r], axis=0), tol=1e-8)
            print(f"  n_modes {n:3d} ({fast.method}, {r} kept): max|dz| "
                  f"{np.abs(fast.multipliers - dense.multipliers[:r]).max():.1e}; left residual dense "
                  f"{left_residual(wake, WakeEigenbasis(dense.multipliers[:r], dense.right[:, :r], dense.left[:, :r], 'd')):.1e}"
                  f", kept-set {left_residual(wake, kept) if kept else math.nan:.1e}, resolvent "
                  f"{left_residual(wake, fast):.1e} (dense right vectors: rank {rank} of {r}); max|ds| vs dense "
                  f"{np.abs(roots(fast, n) - ref).max():.1e}, vs kept-set "
                  f"{np.abs(roots(fast, n) - roots(kept, n)).max():.1e}"
                  f", vs first {r} of {max(counts)} {np.abs(roots(fast, n) - roots(prefix, r)).max():.1e} per rev")


if __name__ == "__main__":
    main()
