"""How fast do constant-strength panel methods converge in lift?  A 2-D check of the chordwise rate.

    python benchmarks/morino_2d_convergence.py [--alpha 5] [--panels 28,56,112,224,448,896]

The 3-D panel method converges slowly under chordwise refinement: Caradonna-Tung C_T +1.3 / +1.0 / +0.6 % for
28 -> 56 -> 112 -> 224 panels around the section, an aspect-ratio-100 wing's lift slope +1.5 / +1.1 / +0.7 %.
To separate the discretisation from a possible defect of the 3-D code, this prints the 2-D NACA 0012 lift on
the 3-D code's own section contour (``rotorcore.aero.section2d.naca00_contour``: the same cosine stations and
closed trailing edge) from two 2-D methods of ``rotorcore.aero.section2d``:

* ``morino_lift``: constant source + doublet panels, internal Dirichlet, wake doublet = upper minus lower
  trailing-edge panel (the 2-D analogue of the paper's Eq. 1); lift from the circulation.
* ``solve_section``: Hess-Smith source + vortex panels (verified against the exact Karman-Trefftz aerofoil in
  tests/test_section2d.py); lift from the pressure.

``--panels`` counts panels around the section, as the 3-D code's n_chord does.  Printed: c_l / (2 pi alpha),
the change per refinement, and the observed order of the Morino values on the last three doublings.

``--kutta`` adds the Morino lift with the other Kutta conditions of ``morino_lift`` (the doublet extrapolated to
the trailing edge; equal trailing-edge speeds) and, as the control without a trailing edge, the same panels'
surface-potential error about a circle (``morino_surface_potential``): is the first order the trailing
edge's, and does a different Kutta condition cure it?  (Measured 2026-12-21: the circle is second order; the
variants reach the Hess-Smith lift at order 1.0-1.3, none under 1 % per doubling from 28 panels.)
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from rotorcore.aero import section2d  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--alpha", type=float, default=5.0, help="angle of attack [deg]")
    ap.add_argument("--panels", default="28,56,112,224,448,896", help="panels around the section, comma-separated")
    ap.add_argument("--kutta", action="store_true",
                    help="also the other Kutta conditions of morino_lift and the circle control")
    args = ap.parse_args(argv)
    try:
        panels = [int(p) for p in args.panels.split(",")]
    except ValueError:
        ap.error(f"--panels: comma-separated integers, got {args.panels!r}")
    if any(p < 8 or p % 2 for p in panels):
        ap.error("--panels: even counts >= 8")
    alpha = np.radians(args.alpha)
    scale = 2.0 * np.pi * alpha
    print(f"NACA 0012 (closed TE), alpha = {args.alpha:g} deg: c_l / (2 pi alpha); change per refinement")
    print(f"{'panels':>6s} {'Morino':>9s} {'step':>7s} {'Hess-Smith':>11s} {'step':>7s}")
    prev = None
    morino = []
    for p in panels:
        contour = section2d.naca00_contour(p)
        m = section2d.morino_lift(*contour, alpha) / scale
        h = section2d.solve_section(*contour, alpha).lift / scale
        morino.append(m)
        steps = ("", "") if prev is None else (f"{100 * (m / prev[0] - 1):+6.2f}%", f"{100 * (h / prev[1] - 1):+6.2f}%")
        print(f"{p:6d} {m:9.5f} {steps[0]:>7s} {h:11.5f} {steps[1]:>7s}")
        prev = (m, h)
    if len(morino) >= 3 and all(b == 2 * a for a, b in zip(panels[-3:], panels[-2:])):
        d1, d2 = morino[-2] - morino[-3], morino[-1] - morino[-2]
        if d1 != 0 and d2 / d1 > 0:
            order = np.log2(d1 / d2)
            print(f"Morino observed order on the last three doublings: {order:.2f} "
                  f"(Richardson limit {morino[-1] + d2 / (2**order - 1):.5f})")
    if args.kutta:
        reference = section2d.solve_section(*section2d.naca00_contour(max(1600, 2 * panels[-1])), alpha).lift
        print(f"\nlift error against Hess-Smith at {max(1600, 2 * panels[-1])} panels, per Kutta condition; "
              "circle: max |phi - cos theta| at the panel midpoints")
        print(f"{'panels':>6s} " + " ".join(f"{k:>13s}" for k in section2d.MORINO_KUTTA) + f" {'circle':>10s}")
        for p in panels:
            contour = section2d.naca00_contour(p)
            errs = [100 * (section2d.morino_lift(*contour, alpha, k) / reference - 1) for k in section2d.MORINO_KUTTA]
            theta = np.linspace(0.0, -2.0 * np.pi, p + 1)
            xn, yn = np.cos(theta), np.sin(theta)
            mid = np.arctan2(0.5 * (yn[1:] + yn[:-1]), 0.5 * (xn[1:] + xn[:-1]))
            circle = np.max(np.abs(section2d.morino_surface_potential(xn, yn, 0.0) - np.cos(mid)))
            print(f"{p:6d} " + " ".join(f"{e:+12.3f}%" for e in errs) + f" {circle:10.2e}")


if __name__ == "__main__":
    main()
