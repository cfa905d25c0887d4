"""Stein solves of the wake gramians: dense Smith doubling against the row-split products of
``rotorcore.mrom_balanced._stein_pair`` (sparse rows of T^(2^k) as CSR, its dense Kutta rows by BLAS).

    python benchmarks/bench_stein.py [--pitch 11] [--repeat 2] [override ...]

Builds the time_response rotor's linear model at the pitch (default discretisation, the flutter stage's chain;
Hydra overrides after the options), restricts the wake-only transition T to the blade phasing as the gramian
code does, and times, in one process with BLAS at one thread, the observability gramian alone (the
root-matched wake's) and the reachability + observability pair (the balanced basis's) for each
sparse_fraction (0 = dense throughout), best of --repeat.  Prints the ratios to the dense solve and the
largest difference from it relative to the gramian's size.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from root_matched_wake import linearize_config  # noqa: E402

from pipeline.stages._wakes import equilibrium_chain  # noqa: E402
from rotorcore.mrom_balanced import _stein_pair, phasing_restrict  # noqa: E402


def _dense(m):
    return m.toarray() if hasattr(m, "toarray") else np.asarray(m, dtype=float)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pitch", type=float, default=11.0)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--fractions", default="0,0.0625,0.125,0.25")
    args, overrides = ap.parse_known_args(argv)
    config = linearize_config(overrides, args.pitch)
    _, lin, _ = equilibrium_chain(config, args.pitch)
    n_blades = int(config["rotor"]["n_blades"])
    t = phasing_restrict(_dense(lin.wake.transition_matrix()), n_blades, lin.phasing)
    c = phasing_restrict(_dense(-lin.wake.wake_to_body()), n_blades, lin.phasing, rows=False)
    b = phasing_restrict(_dense(lin.wake.kutta_injection), n_blades, lin.phasing)   # as balanced_basis
    q_obs, q_reach = c.T @ c, b @ b.T
    radius = float(np.abs(np.linalg.eigvals(t)).max())
    print(f"time_response rotor at {args.pitch:g} deg: T on the {lin.phasing} subspace {t.shape[0]} x "
          f"{t.shape[1]}, {np.count_nonzero(t) / t.size:.2%} nonzero, max |z| {radius:.6f}")
    cases = {"observability": (t.T, None, q_obs), "pair": (t, q_reach, q_obs)}
    for name, case in cases.items():
        results = {}
        for frac in [float(f) for f in args.fractions.split(",")]:
            best = np.inf
            for _ in range(args.repeat):
                t0 = time.perf_counter()
                out = _stein_pair(*case, sparse_fraction=frac)
                best = min(best, time.perf_counter() - t0)
            results[frac] = (best, out)
        dense_time, dense_out = results[0.0]
        for frac, (best, out) in results.items():
            diff = max(np.abs(x - y).max() / np.abs(x).max() for x, y in zip(dense_out, out) if x is not None)
            print(f"{name:14s} sparse_fraction {frac:6.4f}: {best:6.2f} s, dense / this {dense_time / best:5.2f}, "
                  f"max difference {diff:.1e}", flush=True)


if __name__ == "__main__":
    main()
