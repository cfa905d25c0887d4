"""Benchmark of the compiled (numba) source/doublet influence loop against the vectorised numpy kernel, on the
package's own 3-D chain, both measured in this one run (BLAS capped at one thread).

    python benchmarks/bench_compiled_kernels.py [--pitch 11] [--repeat 2]

Table-1 rotor of the flutter case (omega_v 1.2, omega_w 1.15, omega_phi 2.5), 28 x 10 panels per blade, 5 deg
step, 2-revolution dynamic wake (the `flutter_boundary` defaults), at one collective:

1. ``source_doublet_influence`` of the two blades on their own collocation points (the body block of Eq. 1);
2. the rigid-rotor hover wake (the ``geometry`` stage: the thrust-iterated prescribed wake, a dozen panel
   solutions);
3. the 3-D equilibrium on the deflected blade (the ``equilibrium`` stage: outer load/geometry loop);
4. the direct wake's structural roots on the linear model of that equilibrium (the ``eigen`` stage: root
   tracking by Newton on Woodbury resolvents, whose wake-row recursion is ``discrete.USE_COMPILED``).

Pieces 1-3 run with ``kernels.USE_COMPILED`` False (numpy) and True (numba), piece 4 with
``discrete.USE_COMPILED``; everything is compiled once before timing, and the results are compared: matrices
entry by entry, C_T, the tip deflections and the roots.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402

from rotorcore.aero import kernels  # noqa: E402
from rotorcore.aero.panel_aero import PanelAerodynamics, PanelSettings, hover_wake  # noqa: E402
from rotorcore.aero import discrete  # noqa: E402
from rotorcore.aeroelastic3d import direct_wake_space, linearize_panel, panel_roots, solve_panel_equilibrium  # noqa: E402
from rotorcore.params import RotorParameters  # noqa: E402
from rotorcore.structure.beam import BladeModel  # noqa: E402

from _timing import best_of as _timed  # noqa: E402  (best of n runs: (seconds, result))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--pitch", type=float, default=11.0, help="collective [deg]")
    ap.add_argument("--repeat", type=int, default=2, help="best of this many runs per piece")
    args = ap.parse_args()
    if not kernels._kernels_jit.AVAILABLE:
        raise SystemExit("numba is not importable: nothing to compare")
    params = RotorParameters(omega_v=1.2, omega_w=1.15, omega_phi=2.5)
    settings = PanelSettings()
    pitch = math.radians(args.pitch)
    blade = BladeModel(params)

    # compile once outside the timings
    kernels.USE_COMPILED = True
    tiny = kernels.panel_set(np.array([[[0, 0, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0]]], float))
    kernels.source_doublet_influence(tiny, tiny.centroids, self_panel=np.array([0]))
    kernels.doublet_potential(tiny, tiny.centroids, self_panel=np.array([0]))

    results = {}
    for compiled in (False, True):
        kernels.USE_COMPILED = compiled
        t_wake, hover = _timed(lambda: hover_wake(params, settings, pitch), args.repeat)
        aero = PanelAerodynamics(params, settings, pitch, hover.model.wake)
        t_eq, eq = _timed(lambda: solve_panel_equilibrium(blade, aero), args.repeat)
        results[compiled] = {"wake_s": t_wake, "equilibrium_s": t_eq, "hover": hover, "eq": eq}

    # the body block alone, on the rigid blades of the hover solution
    body = results[False]["hover"].model.panels
    pieces = {}
    for compiled in (False, True):
        kernels.USE_COMPILED = compiled
        pieces[compiled] = _timed(lambda: kernels.source_doublet_influence(
            body, body.centroids, self_panel=np.arange(body.n_panels)), max(args.repeat, 3))
    (t_np, (s_np, c_np)), (t_jit, (s_jit, c_jit)) = pieces[False], pieces[True]

    # the direct roots of the linear model about the (compiled-kernel) equilibrium
    kernels.USE_COMPILED = True
    hover = results[True]["hover"]
    aero = PanelAerodynamics(params, settings, pitch, hover.model.wake)
    lin = linearize_panel(blade, aero, results[True]["eq"])
    space = direct_wake_space(lin)
    discrete.USE_COMPILED = True
    panel_roots(lin, blade, space)                      # compiles the row recursion
    roots = {}
    for compiled in (False, True):
        discrete.USE_COMPILED = compiled
        roots[compiled] = _timed(lambda: panel_roots(lin, blade, space), args.repeat)
    discrete.USE_COMPILED = True

    print(f"Table-1 rotor, omega_v 1.2 / omega_w 1.15 / omega_phi 2.5, {settings.n_chord} x {settings.n_span} "
          f"panels, dpsi {math.degrees(settings.dpsi):g} deg, {args.pitch:g} deg collective; best of "
          f"{args.repeat} (BLAS 1 thread)")
    print(f"{'piece':44s} {'numpy [s]':>10s} {'numba [s]':>10s} {'speed-up':>9s}")
    print(f"{'body source+doublet block (%d x %d)' % (body.n_panels, body.n_panels):44s} {t_np:10.3f} "
          f"{t_jit:10.3f} {t_np / t_jit:8.1f}x")
    for name, key in (("hover wake (geometry stage)", "wake_s"), ("3-D equilibrium (equilibrium stage)", "equilibrium_s")):
        a, b = results[False][key], results[True][key]
        print(f"{name:44s} {a:10.3f} {b:10.3f} {a / b:8.1f}x")
    (r_np, roots_np), (r_jit, roots_jit) = roots[False], roots[True]
    print(f"{'direct structural roots (eigen stage)':44s} {r_np:10.3f} {r_jit:10.3f} {r_np / r_jit:8.1f}x")
    print("agreement (numba against numpy):")
    worst = max(abs(a.s - b.s) for a, b in zip(roots_np, roots_jit))
    print(f"  direct roots: {len(roots_np)} roots, max |ds| {worst:.1e} per rev")
    print(f"  body block: max |dS| {np.abs(s_jit - s_np).max():.2e}, max |dC| {np.abs(c_jit - c_np).max():.2e}")
    h0, h1 = results[False]["hover"], results[True]["hover"]
    print(f"  hover wake C_T: {h0.thrust_coefficient:.12e} vs {h1.thrust_coefficient:.12e}")
    e0, e1 = results[False]["eq"], results[True]["eq"]
    for name in ("tip_flap", "tip_lag", "tip_torsion", "thrust_coefficient"):
        a, b = getattr(e0.equilibrium, name), getattr(e1.equilibrium, name)
        print(f"  equilibrium {name}: {a:.12e} vs {b:.12e} (rel {abs(b - a) / max(abs(a), 1e-300):.1e})")


if __name__ == "__main__":
    main()
