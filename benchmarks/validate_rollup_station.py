"""How the prescribed wake's roll-up station moves the hover solution: integer against smooth stations.

    python benchmarks/validate_rollup_station.py [--sections ct_fixed,ct_hover,table1] [--n-span 10]

The roll-up Landgrebe wake (``rotorcore.aero.bem.hover_prescribed_wake``, rollup=True) puts the trailed lines
outboard of the bound-circulation peak on the tip-vortex law.  ``wake.rollup_station=integer`` (default) uses
whole lines (station argmax(mu_K) + 1); ``smooth`` a fractional, self-consistent station with the two lines
next to it blended between the laws (``rotorcore.aero.wake.tip_law_weights``).  Prints:

* ct_fixed: Caradonna-Tung rotor at 8 deg, 28 x 10 panels, the wake built at a fixed C_T = 0.0044 with the
  station set by hand (integer 7, 8, 9; blended 7 ... 9): the panel C_T on it and the peak station of its
  solution.  This is the sensitivity of the roll-up wake to which lines roll up.
* ct_hover: the self-consistent hover solution of the same rotor, prescribed and free wake, in both modes,
  against the measured C_T 0.00459 (../shared/reference).
* table1: the Table-1 rotor (pipeline defaults: 28 x 10, 5 deg, 2 + 20 revolutions, C_T floor 2.5e-4) at
  3 ... 15 deg in both modes: C_T, station, the C_T increment per degree.
--n-span refines the strips of ct_hover and table1; ct_fixed keeps 10 (its stations 7-9 are those of 10).

Nothing is tuned; the script only reports.  About 3 minutes on one core.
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
import pandas as pd  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from rotorcore.aero import bem, geometry  # noqa: E402
from rotorcore.aero.panel_aero import PanelSettings, hover_wake  # noqa: E402
from rotorcore.aero.wake import keep_clear_of_blades, landgrebe_hover_wake  # noqa: E402
from rotorcore.params import RotorParameters  # noqa: E402

REFERENCE = Path(__file__).resolve().parents[2] / "shared" / "reference" / "caradonna_tung_1981_thrust_CT_theta8.csv"
CT_CHORD = 1.0 / 6.0                       # aspect ratio 6, two blades, 10 % root cut-out
CT_SOLIDITY = 2 * CT_CHORD / math.pi


def ct_surface(n_span=10):
    return geometry.rotor_blades(n_blades=2, chord=CT_CHORD, root_cutout=0.1, collective=math.radians(8.0),
                                 n_chord=28, n_span=n_span, thickness_ratio=0.12)


def ct_fixed(surface, station, blend, wake_ct=0.0044):
    w = landgrebe_hover_wake(surface.te_points, thrust_coefficient=wake_ct, solidity=CT_SOLIDITY,
                             dpsi=math.radians(5.0), n_revolutions=2.0, first_tip_station=station,
                             far_revolutions=20.0, blend=blend)
    w = keep_clear_of_blades(w, surface, 0.15 * surface.chord)
    out = bem._steady_hover_on(surface, w, 1.0 - 1e-4)
    return out[5], bem.circulation_peak_station(surface, out[1].mu_kutta)


def measured_ct() -> float:
    """The measured C_T at 8 deg and 1250 rpm (the Cp table's run; the first such legend, Fig. 4)."""
    table = pd.read_csv(REFERENCE, comment="#")
    rows = table[(table["theta_c_deg"] == 8) & (table["omega_rpm"].astype(str) == "1250") & table["M_tip"].notna()]
    return float(rows["CT"].iloc[0])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sections", default="ct_fixed,ct_hover,table1")
    ap.add_argument("--n-span", type=int, default=10, help="spanwise strips per blade (ct_hover, table1)")
    args = ap.parse_args(argv)
    sections = set(args.sections.split(","))
    unknown = sections - {"ct_fixed", "ct_hover", "table1"}
    if unknown:
        ap.error(f"unknown section(s): {', '.join(sorted(unknown))}")

    if "ct_fixed" in sections:
        surface = ct_surface()
        print("Caradonna-Tung 8 deg, wake built at C_T = 0.0044 with the station set by hand")
        print(f"  {'station':>8} {'lines':>8} {'C_T on it':>10} {'peak station':>13}")
        for s in (7, 8, 9):
            ct, peak = ct_fixed(surface, s, False)
            print(f"  {s:8d} {'whole':>8} {ct:10.6f} {peak:13.3f}", flush=True)
        for s in (7.0, 7.5, 7.75, 7.9, 8.0, 8.1, 8.25, 8.5, 9.0):
            ct, peak = ct_fixed(surface, s, True)
            print(f"  {s:8.2f} {'blended':>8} {ct:10.6f} {peak:13.3f}", flush=True)

    if "ct_hover" in sections:
        surface = ct_surface(args.n_span)
        ref = measured_ct()
        print(f"\nCaradonna-Tung 8 deg, 28 x {args.n_span}, self-consistent hover (measured C_T {ref:.5f})")
        print(f"  {'wake':>10} {'station mode':>12} {'C_T':>9} {'vs meas.':>9} {'station':>8} {'CPU s':>6}")
        for wake in ("prescribed", "free"):
            for mode in ("integer", "smooth"):
                t = time.process_time()
                if wake == "prescribed":
                    h = bem.hover_prescribed_wake(surface, solidity=CT_SOLIDITY, dpsi=math.radians(5.0),
                                                  n_revolutions=2.0, far_revolutions=20.0, rollup=True,
                                                  clearance=0.15, station=mode)
                else:
                    h = bem.hover_free_wake(surface, solidity=CT_SOLIDITY, dpsi=math.radians(5.0),
                                            n_revolutions=2.0, far_revolutions=20.0, station=mode)
                station = "-" if h.rollup_station is None else f"{h.rollup_station:.3f}"
                print(f"  {wake:>10} {mode:>12} {h.thrust_coefficient:9.6f} "
                      f"{100 * (h.thrust_coefficient / ref - 1):+8.1f}% {station:>8} "
                      f"{time.process_time() - t:6.1f}", flush=True)

    if "table1" in sections:
        pitches = [3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0]
        print(f"\nTable-1 rotor (pipeline defaults, 28 x {args.n_span}), self-consistent prescribed hover wake")
        rows = {}
        for mode in ("integer", "smooth"):
            settings = PanelSettings(n_chord=28, n_span=args.n_span, dpsi=math.radians(5.0), far_revolutions=20.0,
                                     min_wake_thrust=2.5e-4, last_row_factor=1.0 - 1e-3, rollup_station=mode)
            rows[mode] = [hover_wake(RotorParameters(), settings, math.radians(p)) for p in pitches]
        print(f"  {'pitch':>5} | {'C_T int':>9} {'station':>7} {'dC_T/deg':>9} | {'C_T smooth':>10} {'station':>7} "
              f"{'dC_T/deg':>9}")
        prev = {}
        for i, p in enumerate(pitches):
            cells = []
            for mode in ("integer", "smooth"):
                h = rows[mode][i]
                d = "" if i == 0 else f"{(h.thrust_coefficient - prev[mode]) / (p - pitches[i - 1]):9.6f}"
                st = "-" if h.rollup_station is None else f"{h.rollup_station:.3f}"
                cells.append(f"{h.thrust_coefficient:9.6f} {st:>7} {d:>9}")
                prev[mode] = h.thrust_coefficient
            print(f"  {p:5.1f} | {cells[0]} | {cells[1]}")


if __name__ == "__main__":
    main()
