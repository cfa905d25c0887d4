"""BLAS threads in-process: the 3-D chain at one pitch with OpenBLAS at 2 threads and at 1 (why cluster=sync holds 1).

    python benchmarks/bench_sync_blas_threads.py [--pitch 6] [--dpsi 2.5] [--threads 2,1]

``cluster=sync`` runs the tasks in the launching process, whose OpenBLAS pool has as many threads as cores
unless the environment says otherwise; the dask workers are capped at one.  This runs the same work -- hover
wake, panel equilibrium, linearisation and the direct structural roots of the flutter blade (omega 1.5 / 1.15 /
2.5, 28 x 10 panels) at one pitch and wake step -- in a fresh process per thread count, the pool set the way
``pipeline.cluster.SyncExecutor`` sets it (threadpoolctl), one after the other in this run, and prints the
wall time of each part, the ratios to the first count and the lag root (the same to round-off).  Not a test.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

WORK = """
import json, math, sys, time
sys.path.insert(0, {root!r})
from threadpoolctl import threadpool_limits
from rotorcore import aeroelastic3d as a3
from rotorcore.aero.panel_aero import PanelAerodynamics, PanelSettings, hover_wake
from rotorcore.params import RotorParameters
from rotorcore.structure.beam import BladeModel
params = RotorParameters(omega_v=1.5, omega_w=1.15, omega_phi=2.5)
blade = BladeModel(params)
settings = PanelSettings(dpsi=math.radians({dpsi}))
pitch = math.radians({pitch})
t = {{}}
with threadpool_limits(limits={threads}, user_api="blas"):
    start = time.perf_counter()
    wake = hover_wake(params, settings, pitch).model.wake
    aero = PanelAerodynamics(params, settings, pitch, wake)
    t["wake and influence"] = time.perf_counter() - start
    start = time.perf_counter()
    peq = a3.solve_panel_equilibrium(blade, aero)
    t["equilibrium"] = time.perf_counter() - start
    start = time.perf_counter()
    lin = a3.linearize_panel(blade, aero, peq)
    t["linearisation"] = time.perf_counter() - start
    start = time.perf_counter()
    roots = a3.panel_roots(lin, blade, a3.direct_wake_space(lin))
    t["direct roots"] = time.perf_counter() - start
lag = next(r.s for r in roots if r.mode == "lag")
print(json.dumps({{"times": t, "lag": [lag.real, lag.imag], "n_wake": int(lin.wake.n_wake)}}))
"""


def run(pitch: float, dpsi: float, threads: int) -> dict:
    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")}
    out = subprocess.run([sys.executable, "-c", WORK.format(root=str(ROOT), pitch=pitch, dpsi=dpsi,
                                                            threads=threads)],
                         env=env, check=True, capture_output=True, text=True).stdout.strip().splitlines()[-1]
    return json.loads(out)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--pitch", type=float, default=6.0, help="collective [deg]")
    parser.add_argument("--dpsi", type=float, default=2.5, help="wake step [deg] (the studies use 5)")
    parser.add_argument("--threads", default="2,1", help="BLAS thread counts, comma-separated; ratios to the first")
    args = parser.parse_args()
    counts = [int(c) for c in args.threads.split(",")]
    results = {c: run(args.pitch, args.dpsi, c) for c in counts}
    first = results[counts[0]]
    print(f"flutter blade (omega 1.5 / 1.15 / 2.5), 28 x 10 panels, {args.pitch:g} deg, step {args.dpsi:g} deg "
          f"({first['n_wake']} wake states); wall time [s] per part, os.cpu_count() = {os.cpu_count()}:")
    parts = list(first["times"])
    print(f"  {'BLAS threads':14s}" + "".join(f"{p:>20s}" for p in parts) + f"{'total':>10s}   lag root s [per rev]")
    for c, r in results.items():
        total = sum(r["times"].values())
        print(f"  {c:<14d}" + "".join(f"{r['times'][p]:20.2f}" for p in parts) + f"{total:10.2f}   "
              f"{r['lag'][0]:+.9f} {r['lag'][1]:.9f}")
    for c in counts[1:]:
        r = results[c]
        ratios = [first["times"][p] / r["times"][p] for p in parts]
        total = sum(first["times"].values()) / sum(r["times"].values())
        shift = abs(complex(*r["lag"]) - complex(*first["lag"]))
        print(f"  {counts[0]} / {c} threads: " + ", ".join(f"{p} {q:.2f}x" for p, q in zip(parts, ratios))
              + f"; total {total:.2f}x; lag root moves by {shift:.1e} per rev")


if __name__ == "__main__":
    main()
