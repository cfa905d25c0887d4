"""Caradonna-Tung (NASA TM-81232, 1981) hover validation of the 3-D panel method: prints comparison tables.

    python benchmarks/validate_caradonna_tung.py [--quick] [--plot PNG]
        [--sections far,main,cp,cp_convergence,sensitivity,free_sensitivity,relaxation,sweep,convergence,viscous,
                    fixed_point] [--newton K]

The default study (``DEFAULT``, the pipeline's `caradonna_tung` defaults): free wake relaxed from the roll-up
Landgrebe wake, with Betz roll-up of its outboard lines (15 deg e-folding age), 2 revolutions of dynamic wake
closed by 20 revolutions of steady far wake, 28 x 10 panels, 5 deg wake step, core 0.05 c, relaxation 0.3,
converged when C_T changes < 0.5 % over 3 sweeps; loads incompressible (Prandtl-Glauert reported beside).
Tables: C_T against the far-wake length (prescribed and free); C_T, sectional normal force c_n (against the
trapezoidal integral of the measured Cp at r/R = 0.50 ... 0.96) and RMS Cp difference at the taps of r/R = 0.68
and 0.80 (Cp on the local section speed Omega r, as in the report) for the wake variants, incompressible and
Prandtl-Glauert; Cp at the taps; sensitivity of the prescribed wake to the (recalled, unverified) Landgrebe
sheet constants and of the free wake to its core radius, roll-up age and relaxation; the free-wake C_T per
sweep under a 10x tighter stopping rule; a collective sweep 0-12 deg; a convergence table of C_T (chordwise, spanwise, wake step,
far-wake and dynamic-wake length), refined from the default; the tap RMS under chordwise refinement, with and
without the nose tap at 0.80 R, beside the exact 2-D potential-flow floor at the measured section loading;
``viscous``: how much lift a boundary layer takes from the potential-flow section (measured NACA 0012 lift
slope against the exact potential one) and what that would do to C_T by momentum theory -- an estimate of the
part of the free wake's C_T excess that an inviscid model has by construction, not a correction applied;
``fixed_point`` (not in the default list, about 1 min; with ``--newton K`` K more Newton-Krylov iterations,
about 40 s each): whether the 8 deg relaxation plateau is a steady wake, i.e. a fixed point of one full
(unrelaxed) sweep, and whether a Newton-Krylov solve of that fixed point from the plateau gets further.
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

from pipeline.hover_report import measured_normal_force, potential_flow_cp  # noqa: E402
from rotorcore.aero import bem, loads  # noqa: E402
from rotorcore.aero.geometry import rotor_blades  # noqa: E402
from rotorcore.aero.wake import LandgrebeConstants, tip_law_weights  # noqa: E402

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


DEFAULT = dict(n_chord=28, n_span=10, dpsi_deg=5.0, n_rev=2.0, far_rev=20.0)   # free wake, start "far"
FREE = dict(relaxation=0.3, core_chords=0.05, max_iterations=24, tolerance=5e-3, converged_sweeps=3, rollup_deg=15.0)


def prescribed(rotor, *, n_chord=28, n_span=10, dpsi_deg=5.0, n_rev=2.0, far_rev=20.0, collective_deg=None,
               rollup=True, clearance=0.15, rollup_age_deg=None, constants=None):
    """Landgrebe wake; roll-up variant with the 0.15-chord blade clearance safeguard, plain variant without."""
    s = blades(rotor, collective_deg, n_chord, n_span)
    return bem.hover_prescribed_wake(s, solidity=solidity(rotor), dpsi=np.deg2rad(dpsi_deg), n_revolutions=n_rev,
                                     rollup=rollup, clearance=clearance if rollup else None,
                                     far_revolutions=far_rev, wake_constants=constants,
                                     rollup_age=None if rollup_age_deg is None else np.deg2rad(rollup_age_deg))


def free(rotor, *, n_chord=28, n_span=10, dpsi_deg=5.0, n_rev=2.0, far_rev=20.0, collective_deg=None,
         relaxation=FREE["relaxation"], core_chords=FREE["core_chords"], max_iterations=FREE["max_iterations"],
         tolerance=FREE["tolerance"], converged_sweeps=FREE["converged_sweeps"], start="far",
         rollup_deg=FREE["rollup_deg"]):
    """Free wake from hover_free_wake's start ("far": the roll-up prescribed wake iterated with the far wake;
    "extended": iterated without, then extended); the far wake is carried rigidly.  rollup_deg None: the
    outboard lines stay separate filaments."""
    s = blades(rotor, collective_deg, n_chord, n_span)
    return bem.hover_free_wake(s, solidity=solidity(rotor), dpsi=np.deg2rad(dpsi_deg), n_revolutions=n_rev,
                               relaxation=relaxation, core_radius=core_chords * s.chord,
                               max_iterations=max_iterations, tolerance=tolerance, far_revolutions=far_rev,
                               converged_sweeps=converged_sweeps, start=start,
                               rollup_age=None if rollup_deg is None else np.deg2rad(rollup_deg))


def last_change(h: bem.HoverSolution) -> float:
    hist = h.thrust_history
    return abs(hist[-1] - hist[-2]) / abs(hist[-1]) if len(hist) > 1 and hist[-1] != 0 else 0.0


def print_loads(name, h, rotor, cp_ref, ct_meas, cn_meas, wall):
    for label, r in evaluate(h, rotor, cp_ref).items():
        errs = 100 * (r["cn"] / cn_meas - 1)
        print(f"{name:34s} {label:7s} {r['CT']:8.5f} {100 * (r['CT'] / ct_meas - 1):+6.1f} "
              + " ".join(f"{c:6.4f} {e:+6.1f}" for c, e in zip(r["cn"], errs))
              + f"  {r['rms'][0.68]:.3f}   {r['rms'][0.80]:.3f}")
    print(f"{'':34s} C_T per wake iteration: " + ", ".join(f"{c:.5f}" for c in h.thrust_history)
          + f"   (last change {last_change(h):.2%}, {wall:.0f} s)")


def tip_vortex_geometry(h: bem.HoverSolution, ages_deg=(0, 90, 180, 360, 540, 720)):
    w = h.model.wake
    tip = w.markers[0, :, -1]
    idx = [min(int(round(np.deg2rad(a) / w.dpsi)), tip.shape[0] - 1) for a in ages_deg]
    r = np.hypot(tip[idx, 0], tip[idx, 1])
    return ("tip vortex at ages " + "/".join(str(a) for a in ages_deg) + " deg: r/R "
            + " ".join(f"{x:.3f}" for x in r) + ", z/R " + " ".join(f"{tip[i, 2]:+.3f}" for i in idx))


def _plot_relaxation(histories, path):
    """C_T / measured per sweep of the relaxation section: one panel per collective, the default stop (dots at
    its end) and the tighter one (lines), per relaxation factor."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    thetas = sorted({h[0] for h in histories})
    fig, axes = plt.subplots(1, len(thetas), figsize=(4.2 * len(thetas), 3.8), squeeze=False)
    for ax, theta in zip(axes[0], thetas):
        for th, relax, tol, ratio in (h for h in histories if h[0] == theta):
            color = {0.15: "tab:blue", 0.3: "tab:orange", 0.5: "tab:green"}.get(relax, "k")
            if tol < 5e-3:
                ax.plot(np.arange(len(ratio)), ratio, "-", color=color, lw=1.2,
                        label=f"relaxation {relax:g}, stop 0.05 %")
            else:
                ax.plot(len(ratio) - 1, ratio[-1], "o", color=color, ms=6,
                        label=f"relaxation {relax:g}, default stop 0.5 %")
        ax.axhline(1.0, color="k", lw=0.8, ls="--", label="measured")
        ax.set_title(f"Caradonna-Tung, {theta:g} deg, 28 x 10, free wake", fontsize=9)
        ax.set_xlabel("relaxation sweep")
        ax.set_ylabel("C_T / measured C_T")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(f"figure: {path}")


def timed(fn, *a, **kw):
    t0 = time.perf_counter()
    out = fn(*a, **kw)
    return out, time.perf_counter() - t0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="coarser tables (fewer variants and refinements)")
    ap.add_argument("--sections",
                    default="far,main,cp,cp_convergence,sensitivity,free_sensitivity,relaxation,sweep,convergence,"
                            "viscous")
    ap.add_argument("--chordwise", default="28,56,112",
                    help="panels around the section for the convergence table (28,56,112,224: +13 min for 224)")
    ap.add_argument("--plot", default=None, help="relaxation section: write C_T per sweep to this PNG")
    ap.add_argument("--newton", type=int, default=0,
                    help="fixed_point section: Newton-Krylov iterations from the plateau (0: residual only)")
    args = ap.parse_args(argv)
    sections = set(args.sections.split(","))
    cp_ref, ct_meas, rotor = reference()
    cn_meas = np.array([measured_normal_force(cp_ref, st) for st in STATIONS])
    print(f"Caradonna-Tung: {rotor}, root cut-out {ROOT_CUTOUT}, sigma = {solidity(rotor):.4f}, "
          f"measured C_T = {ct_meas}")
    print("measured c_n (trapezoid of the Cp taps, closed section): "
          + ", ".join(f"{st:.2f}: {v:.4f}" for st, v in zip(STATIONS, cn_meas)))
    print(f"default study: {DEFAULT}, free wake {FREE}, incompressible")

    if "far" in sections:
        print("\nC_T against the far-wake length (2 rev dynamic wake, 28 x 10, 5 deg; far-wake step 10 deg)")
        print(f"{'far rev':>7s} {'plain':>8s} {'roll-up':>8s} {'free':>8s}")
        for far in ((0.0, 20.0) if args.quick else (0.0, 5.0, 10.0, 20.0, 40.0)):
            hp = prescribed(rotor, far_rev=far, rollup=False)
            hr = prescribed(rotor, far_rev=far)
            hf = free(rotor, far_rev=far) if far in (0.0, 10.0, 20.0, 40.0) else None
            print(f"{far:7.0f} {hp.thrust_coefficient:8.5f} {hr.thrust_coefficient:8.5f} "
                  + (f"{hf.thrust_coefficient:8.5f} (last change {last_change(hf):.2%})" if hf else ""), flush=True)

    if "main" in sections or "cp" in sections:
        print("\nC_T, error % and sectional normal force, 28 x 10 panels per blade, 5 deg wake step")
        print(f"{'wake':34s} {'model':7s} {'C_T':>8s} {'err%':>6s} "
              + " ".join(f"cn{st:.2f} err%".rjust(13) for st in STATIONS) + "  rms0.68 rms0.80")
        variants = [("plain Landgrebe, 2 rev", prescribed, dict(rollup=False, far_rev=0.0)),
                    ("plain Landgrebe, 2 + 20 far", prescribed, dict(rollup=False)),
                    ("roll-up Landgrebe, 2 rev", prescribed, dict(far_rev=0.0)),
                    ("roll-up Landgrebe, 2 + 20 far", prescribed, dict()),
                    ("roll-up (Betz 30 deg), 2 + 20 far", prescribed, dict(rollup_age_deg=30.0)),
                    ("free, 2 rev (no far wake)", free, dict(far_rev=0.0)),
                    ("free, 2+20, 1 sweep < 0.5%", free, dict(converged_sweeps=1)),
                    ("free, 2+20, no roll-up", free, dict(rollup_deg=None)),
                    ("free, 2+20, roll-up 30 deg", free, dict(rollup_deg=30.0)),
                    ("free, 2+20, extended start", free, dict(start="extended")),
                    ("free, 2 + 20 far [DEFAULT]", free, dict())]
        if "main" not in sections:
            variants = variants[-1:]
        for name, fn, kw in variants:
            h, wall = timed(fn, rotor, **kw)
            print_loads(name, h, rotor, cp_ref, ct_meas, cn_meas, wall)
            if fn is free:
                print(f"{'':34s} {tip_vortex_geometry(h)}")
        if "cp" in sections:
            print("\nCp (local section speed) at the taps, default study, incompressible")
            s = h.model.surface
            cp_calc = loads.pressure_coefficient(s, h.pressure, s.strip_mid[None, :])
            for st in (0.68, 0.80):
                rows = cp_ref[np.isclose(cp_ref["r_over_R"], st)]
                for surf in ("upper", "lower"):
                    r = rows[rows["surface"] == surf]
                    calc = loads.chordwise_cp(s, cp_calc, 0, st, surf == "upper", r["x_over_c"].to_numpy())
                    print(f"  r/R {st:.2f} {surf:5s} x/c: " + " ".join(f"{x:5.2f}" for x in r["x_over_c"]))
                    print(f"  {'':15s}meas: " + " ".join(f"{v:5.2f}" for v in r["Cp"]))
                    print(f"  {'':15s}calc: " + " ".join(f"{v:5.2f}" for v in calc))

    if "cp_convergence" in sections:
        nose = (0.80, "upper", 0.0)
        print("\nRMS Cp at the taps under chordwise refinement (free wake, incompressible), all taps and without the"
              " tap printed at 0.80 R upper x/c = 0.00;\nfloor: exact 2-D potential flow (NACA 0012) at the measured"
              " section normal force, the same taps")
        floor = {}
        for st in (0.68, 0.80):
            section = potential_flow_cp(measured_normal_force(cp_ref, st), 0.0)
            rows = cp_ref[np.isclose(cp_ref["r_over_R"], st)]
            floor[st] = np.concatenate([section(r["x_over_c"].to_numpy(), surf == "upper") - r["Cp"].to_numpy()
                                        for surf in ("upper", "lower")
                                        for r in (rows[rows["surface"] == surf],)])
        keep80 = np.concatenate([~((surf == "upper") & np.isclose(r["x_over_c"].to_numpy(), nose[2]))
                                 for surf in ("upper", "lower")
                                 for r in (cp_ref[np.isclose(cp_ref["r_over_R"], 0.80)
                                                  & (cp_ref["surface"] == surf)],)])

        def rms(e, keep=None):
            return float(np.sqrt(np.mean((e if keep is None else e[keep]) ** 2)))

        print(f"{'n_chord':>7s} {'C_T':>8s} {'0.68':>6s} {'0.80':>6s} {'0.80 w/o nose':>13s} {'nose tap err':>12s}")
        print(f"{'2-D':>7s} {'':8s} {rms(floor[0.68]):6.3f} {rms(floor[0.80]):6.3f} {rms(floor[0.80], keep80):13.3f} "
              f"{floor[0.80][~keep80][0]:+12.2f}")
        for n in ((28, 56) if args.quick else (28, 42, 56, 84)):
            h, wall = timed(free, rotor, n_chord=n)
            s = h.model.surface
            cp_calc = loads.pressure_coefficient(s, h.pressure, s.strip_mid[None, :])
            err = {}
            for st in (0.68, 0.80):
                rows = cp_ref[np.isclose(cp_ref["r_over_R"], st)]
                err[st] = np.concatenate([
                    loads.chordwise_cp(s, cp_calc, 0, st, surf == "upper", r["x_over_c"].to_numpy())
                    - r["Cp"].to_numpy() for surf in ("upper", "lower") for r in (rows[rows["surface"] == surf],)])
            print(f"{n:7d} {h.thrust_coefficient:8.5f} {rms(err[0.68]):6.3f} {rms(err[0.80]):6.3f} "
                  f"{rms(err[0.80], keep80):13.3f} {err[0.80][~keep80][0]:+12.2f}  ({wall:.0f} s)", flush=True)

    if "sensitivity" in sections:
        print("\nSensitivity of the prescribed roll-up wake (2 + 20 far) to the recalled Landgrebe constants "
              "(evidence, not a fit)")
        print(f"{'constants':34s} {'model':7s} {'C_T':>8s} {'err%':>6s}")
        base = LandgrebeConstants()
        for name, cst in (("as recalled (THEORY 4.3)", base),
                          ("sheet rates x 0.5", LandgrebeConstants(sheet_root=0.5 * base.sheet_root,
                                                                  sheet_tip=0.5 * base.sheet_tip)),
                          ("sheet root/tip rates swapped", LandgrebeConstants(sheet_root=base.sheet_tip,
                                                                             sheet_tip=base.sheet_root)),
                          ("contraction limit 0.85", LandgrebeConstants(contraction_limit=0.85))):
            h, wall = timed(prescribed, rotor, constants=cst)
            print_loads(name, h, rotor, cp_ref, ct_meas, cn_meas, wall)

    if "free_sensitivity" in sections:
        print("\nSensitivity of the free wake (2 + 20 far, 28 x 10) to its own modelling parameters, one at a time "
              "(evidence, not a fit):\nvortex core radius, e-folding age of the tip roll-up, relaxation factor")
        print(f"{'variant':34s} {'model':7s} {'C_T':>8s} {'err%':>6s} "
              + " ".join(f"cn{st:.2f} err%".rjust(13) for st in STATIONS) + "  rms0.68 rms0.80")
        variants = [("core 0.025 c", dict(core_chords=0.025)), ("core 0.05 c [DEFAULT]", dict()),
                    ("core 0.10 c", dict(core_chords=0.10)), ("core 0.20 c", dict(core_chords=0.20)),
                    ("roll-up 7.5 deg", dict(rollup_deg=7.5)), ("roll-up 30 deg", dict(rollup_deg=30.0)),
                    ("relaxation 0.15", dict(relaxation=0.15)), ("relaxation 0.5", dict(relaxation=0.5))]
        if args.quick:
            variants = variants[:4]
        for name, kw in variants:
            h, wall = timed(free, rotor, **kw)
            print_loads(name, h, rotor, cp_ref, ct_meas, cn_meas, wall)
            print(f"{'':34s} {tip_vortex_geometry(h)}", flush=True)

    if "relaxation" in sections:
        print("\nThe free-wake relaxation under a 10x tighter stopping rule (C_T change < 0.05 % over 3 sweeps, up to "
              "40 sweeps) against the default (0.5 %):\nC_T per sweep; a plateau that several relaxation factors "
              "reach is the relaxation's steady wake, drift or scatter after it the hover wake's instability")
        cases = [(8.0, 0.15), (8.0, 0.3), (8.0, 0.5), (5.0, 0.3), (12.0, 0.3)]
        if args.quick:
            cases = cases[1:2]
        measured = {5.0: 0.00213, 8.0: ct_meas, 12.0: 0.00796}   # 5 / 12 deg: report legends, not ../shared
        histories = []
        for theta, relax in cases:
            for tol in (5e-3, 5e-4):
                h, wall = timed(free, rotor, collective_deg=theta, relaxation=relax, tolerance=tol, max_iterations=40)
                histories.append((theta, relax, tol, np.asarray(h.thrust_history) / measured[theta]))
                print(f"  {theta:4.1f} deg relaxation {relax:4.2f} stop {tol:6.2%}: C_T {h.thrust_coefficient:.5f} "
                      f"({100 * (h.thrust_coefficient / measured[theta] - 1):+5.1f} %), {len(h.thrust_history) - 1} "
                      f"sweeps, {'converged' if h.converged else 'NOT converged'}, {wall:.0f} s", flush=True)
                if tol < 5e-3:
                    print("      " + " ".join(f"{c:.5f}" for c in h.thrust_history), flush=True)
        if args.plot:
            _plot_relaxation(histories, args.plot)

    if "sweep" in sections:
        print("\nCollective sweep, 28 x 10, 5 deg, 2 + 20 far: the same study unchanged at any collective")
        print(f"{'theta deg':>9s} {'plain':>8s} {'roll-up':>8s} {'free':>8s} {'free iter':>9s} {'last chg':>8s} "
              f"{'C_Q free':>9s} {'uniform mom.':>12s}")
        for th in (0.0, 2.0, 4.0, 5.0, 8.0, 12.0):
            hp = prescribed(rotor, collective_deg=th, rollup=False)
            hr = prescribed(rotor, collective_deg=th)
            hf = free(rotor, collective_deg=th)
            he = free(rotor, collective_deg=th, start="extended")
            sig, a, t = solidity(rotor), 2 * np.pi, np.deg2rad(th)
            mom = bem.uniform_momentum_thrust(t, sig, a)
            print(f"{th:9.1f} {hp.thrust_coefficient:8.5f} {hr.thrust_coefficient:8.5f} {hf.thrust_coefficient:8.5f} "
                  f"{len(hf.thrust_history) - 1:9d} {last_change(hf):8.2%} {hf.torque_coefficient:9.6f} {mom:12.5f}",
                  flush=True)
            print(f"{'':9s} {tip_vortex_geometry(hf)}")
            print(f"{'':9s} extended start: C_T {he.thrust_coefficient:.5f}, {len(he.thrust_history) - 1} sweeps, "
                  f"last change {last_change(he):.2%}; {tip_vortex_geometry(he)}", flush=True)

    if "convergence" in sections:
        print("\nConvergence of C_T (default study: free wake, 2 + 20 far; prescribed roll-up beside), incompressible")
        # chordwise by doublings: C_T converges at first order there (free wake +1.3 / +1.0 / +0.6 % for
        # 28 -> 56 -> 112 -> 224), as constant-strength source + doublet (Morino) panels do in 2-D too
        # (benchmarks/morino_2d_convergence.py)
        try:
            chordwise = tuple(int(n) for n in args.chordwise.split(","))
        except ValueError:
            raise SystemExit(f"--chordwise: comma-separated even panel counts, got {args.chordwise!r}")
        if any(n < 4 or n % 2 for n in chordwise):
            raise SystemExit(f"--chordwise: panel counts must be even and >= 4, got {chordwise}")
        sweeps = [("n_chord", chordwise), ("n_span", (10, 16, 24)), ("dpsi_deg", (5.0, 2.5)),
                  ("far_rev", (10.0, 20.0, 40.0)), ("n_rev", (1.0, 2.0, 4.0))]
        if args.quick:
            sweeps = [(k, v[:2]) for k, v in sweeps]
        for key, values in sweeps:
            prev = prev_r = None
            for v in values:
                kw = dict(DEFAULT, **{key: v})
                hr = prescribed(rotor, **kw)
                hf, wall = timed(free, rotor, **kw)
                ct, ctr = hf.thrust_coefficient, hr.thrust_coefficient
                step = "" if prev is None else f"{100 * (ct / prev - 1):+6.2f}%"
                step_r = "" if prev_r is None else f"{100 * (ctr / prev_r - 1):+6.2f}%"
                state = "converged" if hf.converged else "NOT converged"
                print(f"  {key:9s} = {v:6}: free C_T = {ct:.5f} {step:>8s} ({state}, "
                      f"last change {last_change(hf):.2%}, {wall:.0f} s); prescribed roll-up {ctr:.5f} {step_r:>8s} "
                      f"(station {hr.rollup_station})", flush=True)
                prev, prev_r = ct, ctr

    if "viscous" in sections:
        _viscous_estimate(rotor)

    if "fixed_point" in sections:
        _fixed_point(rotor, ct_meas, args.newton)


# Ladson, "Effects of independent variation of Mach and Reynolds numbers on the low-speed aerodynamic
# characteristics of the NACA 0012 airfoil section", NASA TM-4074 (1988), Re = 6 million, M = 0.15, transition
# tripped (80 / 120 / 180 grit), as tabulated in the NASA Turbulence Modeling Resource's
# NACA0012_validation/CLCD_Ladson_expdata.dat: (alpha deg, c_l) at about -4 and +4 deg.  Literature context,
# not part of ../shared/reference.
LADSON_1988_LINEAR = {"80 grit": ((-4.04, -0.4417), (4.04, 0.4316)),
                      "120 grit": ((-4.01, -0.4466), (4.11, 0.4397)),
                      "180 grit": ((-3.99, -0.4363), (4.06, 0.4365))}


def _viscous_estimate(rotor, theta_deg: float = 8.0):
    """The lift a boundary layer takes from the potential-flow NACA 0012 and the C_T change it implies."""
    from rotorcore.aero import section2d

    alpha = np.deg2rad(1.0)
    exact = section2d.naca00_section(alpha, n_panels=800).lift           # at 1 deg: per deg
    x, z = section2d.naca00_contour(28)
    coarse = section2d.morino_lift(x, z, alpha)
    slopes = {k: (b[1] - a[1]) / (b[0] - a[0]) for k, (a, b) in LADSON_1988_LINEAR.items()}
    measured = float(np.mean(list(slopes.values())))
    ratio = measured / exact
    sig, th = solidity(rotor), np.deg2rad(theta_deg)
    a = 2.0 * np.pi
    ct = bem.uniform_momentum_thrust(th, sig, a)
    up, down = (bem.uniform_momentum_thrust(th, sig, f * a) for f in (1.01, 0.99))
    sens = (np.log(up) - np.log(down)) / (np.log(1.01) - np.log(0.99))            # d ln C_T / d ln a
    shift = bem.uniform_momentum_thrust(th, sig, ratio * a) / ct - 1.0
    print("\nViscous lift of the section (an estimate of what an inviscid model has by construction; nothing applied)")
    print(f"  NACA 0012 lift slope, exact 2-D potential flow (800 panels): {exact:.4f} per deg "
          f"({exact / np.deg2rad(1.0) / (2 * np.pi):.3f} x 2 pi); constant Morino panels at 28: {coarse:.4f} per deg")
    print("  measured (Ladson, NASA TM-4074, 1988; Re 6e6, M 0.15, tripped; secant -4 -> +4 deg): "
          + ", ".join(f"{k} {v:.4f}" for k, v in slopes.items()) + f" per deg, mean {measured:.4f}")
    print(f"  measured / potential slope {ratio:.3f} (the Caradonna-Tung blade runs at Re about 1.5e6 at 0.80 R, "
          f"Omega r 120 m/s, c 0.19 m: below the 6e6 of these data, whose report covers Re 2-12e6)")
    print(f"  uniform-inflow momentum theory at {theta_deg:g} deg: d ln C_T / d ln a = {sens:.2f}, so the measured "
          f"slope lowers C_T by {100 * shift:+.1f} % against a potential-flow section")


def _sweep_map(h: bem.HoverSolution, *, core_chords=FREE["core_chords"], rollup_deg=FREE["rollup_deg"],
               clearance=0.15, free_fraction=0.75, last_row_factor=1.0 - 1e-4):
    """One unrelaxed sweep of bem.hover_free_wake's iteration (panel solve on the wake, induced velocity at the
    markers, then ``bem.relaxed_wake`` with relaxation 1: re-integration of the trailed lines, Betz roll-up,
    blade clearance) as a map of blade 0's free
    markers (ages >= 1), the other blades by rotation: x -> (G(x), C_T on x).  Its fixed points are the steady
    wakes of the relaxation, whatever the relaxation factor."""
    from rotorcore.aero.wake import _rotate_z

    s, w0 = h.model.surface, h.model.wake
    m0 = w0.markers
    n_b = m0.shape[0]
    core = core_chords * s.chord
    free_ages = max(2, int(round(free_fraction * (w0.n_rows + 2))))

    def full(x):
        b0 = np.concatenate([m0[0, :1], x.reshape(m0.shape[1] - 1, m0.shape[2], 3)])
        return np.stack([_rotate_z(b0, 2.0 * np.pi * k / n_b) for k in range(n_b)])

    def sweep(x):
        markers = full(x)
        wake = w0.with_markers(markers)
        model, sol, sigma, *_rest, ct, _cq = bem._steady_hover_on(s, wake, last_row_factor)
        vel = bem.induced_velocity_field(model, sol, sigma, markers.reshape(-1, 3), core_radius=core,
                                         body="lifting_line").reshape(markers.shape)
        moved = bem.relaxed_wake(s, wake, vel, sol.mu_kutta, relaxation=1.0, free_ages=free_ages,
                                 rollup_station=h.rollup_station,
                                 rollup_age=None if rollup_deg is None else np.deg2rad(rollup_deg),
                                 clearance=clearance)
        return moved.markers[0, 1:].ravel(), ct

    return sweep, m0[0, 1:].ravel().copy(), w0


def _fixed_point(rotor, ct_meas, newton_iterations: int, theta_deg: float = 8.0, sweeps: int = 20):
    """Is the relaxation's C_T plateau a steady wake?  The residual of one full sweep there, per trailed line
    and wake age, and (newton_iterations > 0) scipy's Newton-Krylov on G(x) - x from the plateau."""
    h, wall = timed(free, rotor, collective_deg=theta_deg, tolerance=1e-12, max_iterations=sweeps)
    print(f"\nIs the relaxation's plateau a steady wake?  {theta_deg:g} deg, 28 x 10, {sweeps} sweeps of relaxation "
          f"{FREE['relaxation']} ({wall:.0f} s): C_T {h.thrust_coefficient:.5f} "
          f"({100 * (h.thrust_coefficient / ct_meas - 1):+.2f} %), last sweeps "
          + ", ".join(f"{c:.5f}" for c in h.thrust_history[-4:]))
    sweep, x0, w0 = _sweep_map(h)
    g0, _ = sweep(x0)
    shape = (w0.markers.shape[1] - 1, w0.markers.shape[2], 3)
    d = np.linalg.norm((g0 - x0).reshape(shape), axis=-1)             # (age 1.., line)
    ages = np.arange(1, shape[0] + 1) * np.rad2deg(w0.dpsi)
    first = int(np.flatnonzero(tip_law_weights(shape[1], h.rollup_station) > 0.0)[0])
    print(f"  one full sweep moves the markers by (R; lines 0 = root ... {shape[1] - 1} = tip, the roll-up group "
          f"from line {first}):")
    print("    largest per line: " + " ".join(f"{v:.4f}" for v in d.max(axis=0)))
    bands = [(0, 90), (90, 180), (180, 360), (360, 540), (540, 730)]
    print("    largest per wake-age band (deg): " + ", ".join(
        f"{a}-{min(b, 720)}: {d[(ages > a) & (ages <= b)].max():.4f}" for a, b in bands))
    if not newton_iterations:
        return
    from scipy.optimize import NoConvergence, newton_krylov

    count, t0 = [0], time.perf_counter()
    last = {}

    def residual(x):
        g, ct = sweep(x)
        count[0] += 1
        last["ct"] = ct
        return g - x

    def largest(f):                                        # the largest marker displacement [R]
        return float(np.linalg.norm(f.reshape(-1, 3), axis=1).max())

    def report(x, f):
        print(f"    Newton-Krylov: {count[0]:4d} sweep evaluations, C_T {last['ct']:.5f} "
              f"({100 * (last['ct'] / ct_meas - 1):+.2f} %), largest residual {largest(f):.4f} R, "
              f"{time.perf_counter() - t0:.0f} s", flush=True)

    try:
        x = newton_krylov(residual, x0, method="lgmres", inner_maxiter=30, maxiter=newton_iterations,
                          f_tol=1e-5, callback=report)
        state = "converged"
    except NoConvergence as exc:
        x, state = exc.args[0], f"not converged in {newton_iterations} iterations"
    f = residual(x)
    print(f"  Newton-Krylov {state}: C_T {last['ct']:.5f} ({100 * (last['ct'] / ct_meas - 1):+.2f} %), largest "
          f"residual {largest(f):.4f} R after {count[0]} sweep evaluations")


if __name__ == "__main__":
    main()
