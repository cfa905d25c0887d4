"""Caradonna-Tung (NASA TM-81232, 1981) hover validation of the 3-D panel method: prints comparison tables.

    python benchmarks/validate_caradonna_tung.py [--quick] [--no-free] [--no-convergence]

Tables: C_T (prescribed and free wake, incompressible and Prandtl-Glauert) against the measured 0.00459;
sectional normal force c_n against the trapezoidal integral of the measured Cp at r/R = 0.50 ... 0.96; RMS Cp
difference at the taps of r/R = 0.68 and 0.80 (Cp on the local section speed Omega r, as in the report);
a collective sweep 0-12 deg; a convergence table of C_T (chordwise, spanwise, wake step, wake length).
Reference data are read from ../shared/reference (never copied).  Nothing here is tuned to the data.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
REFERENCE = ROOT / ".." / "shared" / "reference"

from rotorcore.aero import bem, loads  # noqa: E402
from rotorcore.aero.geometry import rotor_blades  # noqa: E402

STATIONS = (0.50, 0.68, 0.80, 0.89, 0.96)
ROOT_CUTOUT = 0.1          # the paper's discretisation (§ "28 x 10, 10% cutout"); the report does not give one


def reference():
    cp = pd.read_csv(REFERENCE / "caradonna_tung_1981_cp_table17_theta8_1250rpm_M0439.csv", comment="#")
    ct = pd.read_csv(REFERENCE / "caradonna_tung_1981_thrust_CT_theta8.csv", comment="#")
    par = pd.read_csv(REFERENCE / "caradonna_tung_1981_rotor_parameters.csv", comment="#").set_index("parameter")
    rotor = dict(n_blades=int(float(par.loc["number_of_blades", "value"])),
                 aspect_ratio=float(par.loc["aspect_ratio", "value"]),
                 precone_deg=float(par.loc["precone", "value"]),
                 collective_deg=float(cp["theta_c_deg"].iloc[0]), tip_mach=float(cp["M_tip"].iloc[0]))
    ct_meas = float(ct[(ct["omega_rpm"].astype(str) == str(int(cp["omega_rpm"].iloc[0]))) & ct["M_tip"].notna()]["CT"].iloc[0])
    return cp, ct_meas, rotor


def measured_normal_force(cp: pd.DataFrame, station: float, closed: bool = True) -> float:
    """Trapezoidal integral of (Cp_lower - Cp_upper) d(x/c) over the taps of one station.

    closed=True closes the section: the more forward of the two first taps is shared by both surfaces (the
    leading-edge tap) and both surfaces end at x/c = 1 with the mean of their last taps (one pressure at a sharp
    trailing edge).  This reproduces the data compilers' check values in the CSV header at 0.50, 0.68, 0.80
    and 0.96 to 1e-4.  closed=False integrates the taps as they are.
    """
    rows = cp[np.isclose(cp["r_over_R"], station)]
    up = rows[rows["surface"] == "upper"].sort_values("x_over_c")
    lo = rows[rows["surface"] == "lower"].sort_values("x_over_c")
    xu, cu = up["x_over_c"].to_numpy(), up["Cp"].to_numpy()
    xl, cl = lo["x_over_c"].to_numpy(), lo["Cp"].to_numpy()
    if closed:
        if xu[0] <= xl[0]:
            xl, cl = np.r_[xu[0], xl], np.r_[cu[0], cl]
        else:
            xu, cu = np.r_[xl[0], xu], np.r_[cl[0], cu]
        te = 0.5 * (cu[-1] + cl[-1])
        xu, cu, xl, cl = np.r_[xu, 1.0], np.r_[cu, te], np.r_[xl, 1.0], np.r_[cl, te]
    return float(np.trapezoid(cl, xl) - np.trapezoid(cu, xu))


def blades(rotor, collective_deg=None, n_chord=28, n_span=10):
    chord = 1.0 / rotor["aspect_ratio"]
    theta = rotor["collective_deg"] if collective_deg is None else collective_deg
    return rotor_blades(n_blades=rotor["n_blades"], chord=chord, root_cutout=ROOT_CUTOUT,
                        collective=np.deg2rad(theta), precone=np.deg2rad(rotor["precone_deg"]),
                        n_chord=n_chord, n_span=n_span)


def solidity(rotor):
    return rotor["n_blades"] / (np.pi * rotor["aspect_ratio"])


def evaluate(hover: bem.HoverSolution, rotor, cp_ref: pd.DataFrame | None):
    """C_T, c_n at the stations and tap RMS, incompressible and with Prandtl-Glauert (local Mach = M_tip r)."""
    s, pan = hover.model.surface, hover.model.panels
    radius = s.strip_mid[None, :]
    out = {}
    for label, p in (("incomp", hover.pressure),
                     ("PG", loads.prandtl_glauert(hover.pressure, s, rotor["tip_mach"], radius))):
        ct, cq = loads.rotor_coefficients(pan.centroids, pan.areas, pan.normals, p)
        sec = loads.section_loads(s, pan.centroids, pan.areas, pan.normals, p, radius)
        cn = loads.interpolate_sections(s, sec.normal_force[0], STATIONS)
        res = {"CT": ct, "CQ": cq, "cn": cn}
        if cp_ref is not None:
            cp = loads.pressure_coefficient(s, p, radius)
            rms = {}
            for st in (0.68, 0.80):
                rows = cp_ref[np.isclose(cp_ref["r_over_R"], st)]
                diff = []
                for surf in ("upper", "lower"):
                    r = rows[rows["surface"] == surf]
                    calc = loads.chordwise_cp(s, cp, 0, st, surf == "upper", r["x_over_c"].to_numpy())
                    diff.append(calc - r["Cp"].to_numpy())
                rms[st] = float(np.sqrt(np.mean(np.concatenate(diff) ** 2)))
            res["rms"] = rms
        out[label] = res
    return out


def prescribed(rotor, *, n_chord=28, n_span=10, dpsi_deg=5.0, n_rev=2.0, collective_deg=None, rollup=True,
               clearance=0.15):
    """Landgrebe wake; roll-up variant with the 0.15-chord blade clearance safeguard, plain variant without."""
    s = blades(rotor, collective_deg, n_chord, n_span)
    return bem.hover_prescribed_wake(s, solidity=solidity(rotor), dpsi=np.deg2rad(dpsi_deg), n_revolutions=n_rev,
                                     rollup=rollup, clearance=clearance if rollup else None)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="10 deg wake step, coarse convergence table")
    ap.add_argument("--no-free", action="store_true", help="skip the free wake")
    ap.add_argument("--no-convergence", action="store_true", help="skip the convergence table")
    ap.add_argument("--free-iterations", type=int, default=20)
    args = ap.parse_args(argv)
    cp_ref, ct_meas, rotor = reference()
    dpsi = 10.0 if args.quick else 5.0
    cn_meas = np.array([measured_normal_force(cp_ref, st) for st in STATIONS])
    print(f"Caradonna-Tung: {rotor}, root cut-out {ROOT_CUTOUT}, sigma = {solidity(rotor):.4f}, "
          f"measured C_T = {ct_meas}")
    cn_open = [measured_normal_force(cp_ref, st, closed=False) for st in STATIONS]
    print("measured c_n (trapezoid of the Cp taps, closed section): "
          + ", ".join(f"{st:.2f}: {v:.4f}" for st, v in zip(STATIONS, cn_meas)))
    print("measured c_n (taps as they are, not closed):            "
          + ", ".join(f"{st:.2f}: {v:.4f}" for st, v in zip(STATIONS, cn_open)))

    cases = {}
    for label, kw in (("Landgrebe sheet, 2 rev", dict(rollup=False, n_rev=2.0)),
                      ("Landgrebe roll-up, 2 rev", dict(n_rev=2.0)),
                      ("Landgrebe roll-up, 4 rev", dict(n_rev=4.0)),
                      ("Landgrebe roll-up, 8 rev", dict(n_rev=8.0, dpsi_deg=10.0))):
        t0 = time.perf_counter()
        cases[label] = (prescribed(rotor, dpsi_deg=kw.pop("dpsi_deg", dpsi), **kw), time.perf_counter() - t0)
    hp = cases["Landgrebe roll-up, 2 rev"][0]
    if not args.no_free:
        t0 = time.perf_counter()
        hf = bem.hover_free_wake(hp.model.surface, solidity=solidity(rotor), dpsi=np.deg2rad(dpsi), initial=hp,
                                 max_iterations=args.free_iterations, relaxation=0.3,
                                 core_radius=0.1 / rotor["aspect_ratio"], tolerance=1e-12)
        cases["free (from roll-up), 2 rev"] = (hf, time.perf_counter() - t0)

    print("\nC_T and sectional normal force, 28 x 10 panels per blade, wake step %.1f deg (8 rev: 10 deg)" % dpsi)
    print(f"{'wake':28s} {'model':7s} {'C_T':>8s} {'C_T/meas':>8s} " + " ".join(f"cn{st:.2f} err%".rjust(13) for st in STATIONS)
          + "  rms0.68 rms0.80")
    for name, (h, wall) in cases.items():
        res = evaluate(h, rotor, cp_ref)
        for label, r in res.items():
            errs = 100 * (r["cn"] / cn_meas - 1)
            print(f"{name:28s} {label:7s} {r['CT']:8.5f} {r['CT'] / ct_meas:8.3f} "
                  + " ".join(f"{c:6.4f} {e:+6.1f}" for c, e in zip(r["cn"], errs))
                  + f"  {r['rms'][0.68]:.3f}   {r['rms'][0.80]:.3f}")
        print(f"{'':28s} C_T per wake iteration: " + ", ".join(f"{c:.5f}" for c in h.thrust_history)
              + f"   ({len(h.thrust_history)} solves, {wall:.1f} s)")
    if "free (from roll-up), 2 rev" in cases:
        hist = np.array(cases["free (from roll-up), 2 rev"][0].thrust_history)
        tail = hist[len(hist) // 2:]
        print(f"free wake, second half of the iterations: median C_T {np.median(tail):.5f}, "
              f"min {tail.min():.5f}, max {tail.max():.5f}; last relative change "
              f"{abs(hist[-1] - hist[-2]) / abs(hist[-1]):.3%}")

    hl = cases["Landgrebe roll-up, 8 rev"][0]
    print("\nCp (local section speed) at the taps, prescribed roll-up wake 8 rev, incompressible")
    s, pan = hl.model.surface, hl.model.panels
    cp_calc = loads.pressure_coefficient(s, hl.pressure, s.strip_mid[None, :])
    for st in (0.68, 0.80):
        rows = cp_ref[np.isclose(cp_ref["r_over_R"], st)]
        for surf in ("upper", "lower"):
            r = rows[rows["surface"] == surf]
            calc = loads.chordwise_cp(s, cp_calc, 0, st, surf == "upper", r["x_over_c"].to_numpy())
            print(f"  r/R {st:.2f} {surf:5s} x/c: " + " ".join(f"{x:5.2f}" for x in r["x_over_c"]))
            print(f"  {'':15s}meas: " + " ".join(f"{v:5.2f}" for v in r["Cp"]))
            print(f"  {'':15s}calc: " + " ".join(f"{v:5.2f}" for v in calc))

    print("\nCollective sweep (10 deg step; roll-up with 0.15 c clearance): the same study at any collective")
    print(f"{'theta deg':>9s} {'plain 2rev':>10s} {'roll 2rev':>9s} {'roll 4rev':>9s} {'roll 8rev':>9s} "
          f"{'C_Q 8rev':>9s} {'uniform mom.':>12s}")
    for th in (0.0, 2.0, 4.0, 8.0, 12.0):
        hp2 = prescribed(rotor, dpsi_deg=10.0, collective_deg=th, rollup=False)
        hr = {n: prescribed(rotor, dpsi_deg=10.0, collective_deg=th, n_rev=n) for n in (2.0, 4.0, 8.0)}
        sig, a, t = solidity(rotor), 2 * np.pi, np.deg2rad(th)
        mom = 2 * (sig * a / 16 * (np.sqrt(1 + 64 * t / (3 * sig * a)) - 1)) ** 2
        print(f"{th:9.1f} {hp2.thrust_coefficient:10.5f} " + " ".join(f"{hr[n].thrust_coefficient:9.5f}" for n in hr)
              + f" {hr[8.0].torque_coefficient:9.6f} {mom:12.5f}")

    if not args.no_convergence:
        print("\nConvergence of C_T (prescribed roll-up wake, incompressible); base 28 x 10, %.1f deg, 2 rev" % dpsi)
        base = dict(n_chord=28, n_span=10, dpsi_deg=dpsi, n_rev=2.0)
        sweeps = [("n_chord", (20, 28, 36)), ("n_span", (6, 10, 14)),
                  ("dpsi_deg", (10.0, 5.0) if args.quick else (10.0, 5.0, 2.5)), ("n_rev", (1.0, 2.0, 4.0, 8.0))]
        for key, values in sweeps:
            for v in values:
                kw = dict(base, **{key: v})
                t0 = time.perf_counter()
                h = prescribed(rotor, **kw)
                print(f"  {key:9s} = {v:6}: C_T = {h.thrust_coefficient:.5f}  ({time.perf_counter() - t0:.1f} s)")


if __name__ == "__main__":
    main()
