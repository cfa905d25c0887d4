"""Cost of dask's default ``MALLOC_TRIM_THRESHOLD_=65536`` on the 3-D chain (why ``cluster=local`` unsets it).

    python benchmarks/worker_malloc_trim.py [--pitch 8] [--repeats 1]

dask's nanny starts every worker with MALLOC_TRIM_THRESHOLD_=65536 (``distributed.nanny.pre-spawn-environ``),
so that glibc returns freed memory to the kernel at once.  The panel stages allocate and free arrays of tens
of MB per call, which then come back as fresh pages: the time goes into page faults (system time).  This
runs the same work -- hover wake, panel equilibrium, linearisation and direct roots of the flutter blade at
one pitch, default discretisation, BLAS capped at one thread -- in a fresh process with and without the
variable, one after the other in this run, and prints wall, user and system time and their ratio.  It
measures the process environment only; ``pipeline.cluster.make_executor`` is what applies the result.
Not a test.
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

WORK = """
import math, sys
sys.path.insert(0, {root!r})
from rotorcore import aeroelastic3d as a3
from rotorcore.aero.panel_aero import PanelAerodynamics, PanelSettings, hover_wake
from rotorcore.params import RotorParameters
from rotorcore.structure.beam import BladeModel
params = RotorParameters(omega_v=1.2, omega_w=1.15, omega_phi=2.5)
blade = BladeModel(params)
settings = PanelSettings()
pitch = math.radians({pitch})
aero = PanelAerodynamics(params, settings, pitch, hover_wake(params, settings, pitch).model.wake)
peq = a3.solve_panel_equilibrium(blade, aero)
lin = a3.linearize_panel(blade, aero, peq)
lag = next(r.s for r in a3.panel_roots(lin, blade, a3.direct_wake_space(lin)) if r.mode == "lag")
print(f"{{lag.real:+.6f}} {{lag.imag:.6f}}")
"""


def run(pitch: float, trim: str | None) -> dict[str, float | str]:
    env = {k: v for k, v in os.environ.items() if k != "MALLOC_TRIM_THRESHOLD_"}
    env.update({name: "1" for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")})
    if trim is not None:
        env["MALLOC_TRIM_THRESHOLD_"] = trim
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", WORK.format(root=str(ROOT), pitch=pitch)], env=env, check=True,
                         capture_output=True, text=True).stdout.strip()
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return {"wall": wall, "user": after.ru_utime - before.ru_utime, "sys": after.ru_stime - before.ru_stime,
            "lag": out}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--pitch", type=float, default=8.0, help="collective [deg]")
    parser.add_argument("--repeats", type=int, default=1)
    args = parser.parse_args()
    cases = {"glibc default (cluster=local now)": None, "MALLOC_TRIM_THRESHOLD_=65536 (dask default)": "65536"}
    results = {name: [run(args.pitch, trim) for _ in range(args.repeats)] for name, trim in cases.items()}
    best = {name: min(r, key=lambda x: x["wall"]) for name, r in results.items()}
    print(f"3-D chain of the flutter blade at {args.pitch:g} deg (28 x 10 panels, one BLAS thread), best of "
          f"{args.repeats}:")
    for name, r in best.items():
        print(f"  {name:45s} wall {r['wall']:6.1f} s  user {r['user']:6.1f} s  sys {r['sys']:6.1f} s  "
              f"lag root {r['lag']}")
    base, trimmed = best["glibc default (cluster=local now)"], best["MALLOC_TRIM_THRESHOLD_=65536 (dask default)"]
    print(f"ratio trimmed / default: wall {trimmed['wall'] / base['wall']:.2f}x, "
          f"system time {trimmed['sys'] / max(base['sys'], 1e-9):.1f}x; same lag root: "
          f"{trimmed['lag'] == base['lag']}")


if __name__ == "__main__":
    main()
