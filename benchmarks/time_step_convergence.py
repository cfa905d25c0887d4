"""Direct-wake structural roots of the flutter-case blade against the time (wake shedding) step.

    python benchmarks/time_step_convergence.py [--pitch 13] [--dpsi 5,2.5,1.25] [override ...]

The paper marches at 0.25 deg; the pipeline's default is 5 deg.  For one pitch of the `time_response` rotor
(flutter_boundary properties; any Hydra overrides after the options) this builds the equilibrium and linear
model at each step (the flutter stage's chain, ``pipeline.stages._wakes.equilibrium_chain``) and prints the
lag 1, flap 1 and torsion 1 roots s [per rev] of the direct wake, with the wake size and the wall time.
Measured at 13 deg (2026-12-24), lag 1 / torsion 1 at 5 / 2.5 / 1.25 / 0.625 deg, default 0.15 c blade
clearance (the same to 4 digits as with the clearance's earlier index rule and wake.blade_clearance=0.001:
that rule lifted each blade's own near wake at fine steps; ``keep_clear_of_blades`` now skips a blade's own
markers younger than half a revolution):
  plain lattice (wake.kutta_fraction=1, the default): Re s -0.0622 / -0.0626 / -0.0640 / -0.0659 and
    -0.440 / -0.444 / -0.441 / -0.433, torsion frequency 2.164 / 2.181 / 2.205 / 2.229 per rev;
  wake.kutta_fraction=0.25: -0.0686 / -0.0725 / -0.0743 / -0.0748 and -0.369 / -0.350 / -0.342 / -0.343,
    2.278 / 2.304 / 2.314 / 2.315 per rev.
The plain lattice converges slowly in the step (its shed vorticity a whole step behind the trailing edge;
tests/test_wing.py, benchmarks/theodorsen_wing.py), so its 5 deg roots are not step-converged: the lag root is
more stable at a finer step.  With the quarter step at 5 deg, closer to the step-converged roots, the
flutter_boundary onsets come 1.1-1.3 deg later, further from the paper's 11 deg; the flutter search at finer
steps (docs/VALIDATION.md, omega_v = 1.5) moves the onset later with either lattice, and converges only with the quarter
step (to about 9.3 deg; 8.10 at 5 deg, the plain lattice 6.79 at 5 and 7.51 at 0.625 deg).  Flap 1 moves by
< 0.004 at 13 deg.
BLAS threads are capped at one.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from root_matched_wake import linearize_config  # noqa: E402

from pipeline.stages._wakes import equilibrium_chain  # noqa: E402
from rotorcore.aeroelastic3d import direct_wake_space, panel_roots  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pitch", type=float, default=13.0)
    ap.add_argument("--dpsi", default="5,2.5,1.25", help="time steps [deg]")
    args, overrides = ap.parse_known_args(argv)
    print(f"time_response rotor at {args.pitch:g} deg, direct wake; roots s per rev (Re s < 0: stable)")
    for dpsi in [float(d) for d in args.dpsi.split(",")]:
        t0 = time.perf_counter()
        config = linearize_config([*overrides, f"solver.dpsi_deg={dpsi}"], args.pitch)
        blade, lin, _ = equilibrium_chain(config, args.pitch)
        roots = {f"{r.mode}{r.order}": r.s for r in panel_roots(lin, blade, direct_wake_space(lin))}
        text = "  ".join(f"{k} {roots[k].real:+.4f} {roots[k].imag:+.4f}j" for k in ("lag1", "flap1", "torsion1")
                         if k in roots)
        print(f"dpsi {dpsi:5.2f} deg  n_wake {lin.wake.n_wake:6d}  {text}  ({time.perf_counter() - t0:.0f} s)",
              flush=True)


if __name__ == "__main__":
    main()
