"""Why reduced wakes miss the heavily damped structural roots: their error is controlled on the unit circle,
and the structural roots of flap 1 and torsion 1 lie well inside it, where the 2-revolution wake amplifies it.

    python benchmarks/reduced_wake_inside_disc.py [--pitch 8] [--modes 20,40,80,160] [override ...]

For one pitch of the `flutter_boundary` rotor (default discretisation, any Hydra overrides after the options)
it builds the 3-D equilibrium and its linear model once (``pipeline.stages._wakes.equilibrium_chain``, the
flutter stage's chain), the balanced and the eigenmode (MROM) bases of one rigid-geometry hover wake as the
`mrom` stage does (``rigid_basis``), and prints for each reduced wake and mode count the relative error of the aerodynamic part of the
structural Schur complement S(z) (``rotorcore.coupled.schur_complement`` minus its uncoupled value)

    e(z) = || S_r(z) - S(z) || / || S(z) - S_0(z) ||   (Frobenius)

at two points of the unit circle (the flap and torsion frequencies) and at the direct model's flap 1, lag 1 and
torsion 1 multipliers z = exp(s dpsi), with |z| and the amplification bound |z|^-N of an N-row delay line;
then the root errors |dRe s| of the three roots.  BLAS threads are capped at one.  A diagnostic, not a test.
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

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pipeline.app import compose_config  # noqa: E402
from pipeline.plan import build_plan  # noqa: E402
from pipeline.stages import default_registry  # noqa: E402
from pipeline.stages._panel import panel_settings, rigid_rotor  # noqa: E402
from pipeline.stages._wakes import equilibrium_chain, rigid_basis, wake_space  # noqa: E402
from rotorcore.aero.panel_aero import hover_wake  # noqa: E402
from rotorcore.aeroelastic3d import _resolvent, panel_roots  # noqa: E402
from rotorcore.coupled import assemble_coupled, schur_complement  # noqa: E402


def linearize_config(overrides, pitch):
    cfg = compose_config(["+study=flutter_boundary", f"sweep.pitch_deg=[{pitch}]", "sweep.methods=[direct]",
                          "sweep.n_modes=[0]", "sweep.flutter_modes=[]", "sweep.compare_strip2d=false",
                          *overrides])
    plan = build_plan(cfg, default_registry())
    return plan.by_stage("linearize")[0].config


def aero_part(lin, space):
    full = assemble_coupled(lin.structure, lin.loads, space, lin.dpsi)
    bare = assemble_coupled(lin.structure, lin.loads, space, lin.dpsi, coupling=0.0)
    res = _resolvent(lin, space)
    return lambda z: schur_complement(full, res, z) - schur_complement(bare, res, z)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pitch", type=float, default=8.0)
    ap.add_argument("--modes", default="20,40,80,160")
    args, overrides = ap.parse_known_args(argv)
    modes = [int(m) for m in args.modes.split(",")]
    t0 = time.perf_counter()
    config = linearize_config(overrides, args.pitch)
    blade, lin, _ = equilibrium_chain(config, args.pitch)
    hover = hover_wake(rigid_rotor(config["rotor"]), panel_settings(config), math.radians(args.pitch))
    bases = {kind: rigid_basis(config, hover, max(modes), kind) for kind in ("balanced", "mrom")}
    direct = wake_space(lin, "direct", 0, True)
    roots = {f"{r.mode}{r.order}": r for r in panel_roots(lin, blade, direct) if r.order == 1}
    n_rows = lin.wake.panel.layout.n_rows
    h = lin.dpsi
    points = {"circle@flap": np.exp(1j * roots["flap1"].s.imag * h),
              "circle@torsion": np.exp(1j * roots["torsion1"].s.imag * h)}
    points.update({name: r.z for name, r in roots.items()})
    g_direct = aero_part(lin, direct)
    ref = {k: g_direct(z) for k, z in points.items()}
    print(f"flutter_boundary rotor at {args.pitch:g} deg, {overrides or 'default discretisation'}; "
          f"chain + bases in {time.perf_counter() - t0:.0f} s")
    for name, r in roots.items():
        amp = f", |z|^-N = {abs(r.z) ** -n_rows:.3g} (N = {n_rows} rows)"
        print(f"  direct {name}: s = {r.s.real:+.4f} {r.s.imag:+.4f}i per rev, |z| = {abs(r.z):.5f}{amp}")
    print("\nrelative error of the aerodynamic part of S(z):")
    print(f"{'wake':>14s} " + " ".join(f"{k:>15s}" for k in points) + "   |dRe s| flap1 lag1 torsion1")
    for kind, basis in bases.items():
        for n in modes:
            space = wake_space(lin, kind, n, True, basis)
            g = aero_part(lin, space)
            errs = [np.linalg.norm(g(z) - ref[k]) / np.linalg.norm(ref[k]) for k, z in points.items()]
            reduced = {f"{r.mode}{r.order}": r for r in panel_roots(lin, blade, space) if r.order == 1}
            d_re = [abs(reduced[k].s.real - roots[k].s.real) for k in ("flap1", "lag1", "torsion1")]
            print(f"{kind + '-' + str(n):>14s} " + " ".join(f"{e:15.2%}" for e in errs)
                  + "   " + " ".join(f"{d:.4f}" for d in d_re), flush=True)


if __name__ == "__main__":
    main()
