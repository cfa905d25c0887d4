"""Harmonic plunge and pitch of a thin high-aspect-ratio wing against Theodorsen: the tables of docs/VALIDATION.md's
"Harmonic motion" section.

    python benchmarks/theodorsen_wing.py [--quick]

Uses the frequency-domain solve of ``tests/test_wing.py`` (``harmonic_lift``: the frozen-wake discrete system
at z = exp(i omega dt)); aspect ratio 40, 24 spanwise panels, 2 % thick, U = 1, chord 1.
1. Chordwise refinement (16 / 32 / 64 panels) at U dt = 0.1 c, the newest shed vortex 0.25 U dt behind the
   edge, a 30-chord wake, k = 0.1 / 0.25 / 0.5.
2. The Kutta panel's length (``kutta_fraction`` 1, the rotor's plain lattice, against 0.25) against the step,
   U dt = 0.8 / 0.4 / 0.2 / 0.1 c, at k = 0.0625 (the flutter blade's lag mode at 0.75 R: U dt 0.83 c with the
   rotor's 5 deg step), 32 chordwise, a 120-chord wake.
Prints |CL| / |CL_Theodorsen| and the phase lead over Theodorsen's lift [deg].  10-40 s (the first run compiles
the kernels; --quick: 16 and 32 chordwise only).  BLAS threads are capped at one.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

import numpy as np  # noqa: E402
from test_wing import harmonic_lift, theodorsen_lift  # noqa: E402


def _row(label, lift):
    cells = []
    for key, value in lift.items():
        ratio = value / theodorsen_lift(*key)
        cells.append(f"{key[0]} k={key[1]:g}: {abs(ratio):.4f} {np.degrees(np.angle(ratio)):+6.2f}")
    print(f"  {label:28s} " + " | ".join(cells), flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="16 and 32 chordwise panels only; one step of part 2")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    print("1. chordwise refinement, U dt = 0.1 c, kutta_fraction 0.25 (|CL| ratio, phase lead deg)")
    for n in (16, 32) if args.quick else (16, 32, 64):
        _row(f"{n} chordwise", harmonic_lift((0.1, 0.25, 0.5), n_chord=n))
    print("2. plain lattice against the quarter step, k = 0.0625, 32 chordwise")
    for dt in (0.8,) if args.quick else (0.8, 0.4, 0.2, 0.1):
        for f in (1.0, 0.25):
            _row(f"U dt = {dt:g} c, f = {f:g}",
                 harmonic_lift((0.0625,), dt=dt, wake_chords=120.0, kutta_fraction=f))
    print(f"({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    main()
