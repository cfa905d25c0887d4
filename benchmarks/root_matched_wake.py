"""Reduced wakes against the direct one on the coupled blade: every structural root and the 10-revolution time
histories, for the paper's MROM, the balanced wake, the band-limited balanced wake of the equilibrium
(rotorcore.mrom_band, band --band per rev) and the root-matched wake (rotorcore.mrom_interpolatory).

    python benchmarks/root_matched_wake.py [--pitch 11,13] [--balanced 0,10,20] [--band 4] [override ...]

For each pitch of the `time_response` rotor (flutter_boundary properties, default discretisation; any Hydra
overrides after the options) it builds the equilibrium and linear model once (the flutter stage's chain) and the
rigid-geometry MROM and balanced bases as the `mrom` stage does, then prints per wake model: the number of
states, the worst |d Re s| [per rev] and |d Im s / Im s| over every structural root against the direct model,
the worst tip-history error max|x_r - x_d| / max|x_d| over 10 revolutions from the 10 % perturbation (lag,
flap, torsion), the basis construction time and the march time.  The root-matched wake adds 4 states per
structural root (value and z-derivative of the wake response) to the count of band-limited ("band", the
pipeline's default mrom.root_matched_basis) or balanced ("bal") directions it starts from.
BLAS threads are capped at one.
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
from pipeline.stages._wakes import equilibrium_chain, rigid_basis  # noqa: E402
from rotorcore.aero.panel_aero import hover_wake  # noqa: E402
from rotorcore.aeroelastic3d import (direct_wake_space, modal_wake_space, panel_roots,  # noqa: E402
                                     panel_time_response, root_matched_wake)
from rotorcore.mrom_band import band_balanced_basis  # noqa: E402


def linearize_config(overrides, pitch):
    cfg = compose_config(["+study=time_response", f"sweep.pitch_deg=[{pitch}]", "sweep.methods=[direct]",
                          "sweep.n_modes=[0]", "sweep.response_pitch_deg=[]", *overrides])
    plan = build_plan(cfg, default_registry())
    return plan.by_stage("linearize")[0].config


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pitch", default="11,13")
    ap.add_argument("--balanced", default="0,4,10,20")
    ap.add_argument("--revolutions", type=float, default=10.0)
    ap.add_argument("--band", type=float, default=4.0, help="band_balanced band [per rev] (mrom.band_per_rev)")
    args, overrides = ap.parse_known_args(argv)
    for pitch in [float(p) for p in args.pitch.split(",")]:
        config = linearize_config(overrides, pitch)
        blade, lin, _ = equilibrium_chain(config, pitch)
        n_blades = int(config["rotor"]["n_blades"])
        hover = hover_wake(rigid_rotor(config["rotor"]), panel_settings(config), math.radians(pitch))
        t0 = time.perf_counter()
        bal = rigid_basis(config, hover, 40, "balanced")
        t_bal = time.perf_counter() - t0
        t0 = time.perf_counter()
        eig = rigid_basis(config, hover, 20, "mrom")
        t_eig = time.perf_counter() - t0

        class Eq:
            q = lin.structure.q0

        steps = int(round(args.revolutions * 2 * math.pi / lin.dpsi))
        direct = direct_wake_space(lin)
        t0 = time.perf_counter()
        droots = panel_roots(lin, blade, direct)
        t_roots = time.perf_counter() - t0
        t0 = time.perf_counter()
        rd = panel_time_response(lin, blade, direct, Eq, steps)
        t_direct = time.perf_counter() - t0
        print(f"\ntime_response rotor at {pitch:g} deg, {overrides or 'default discretisation'}: n_wake "
              f"{lin.wake.n_wake}, {len(droots)} structural roots, {steps} steps; direct roots {t_roots:.1f} s, "
              f"direct march {t_direct:.2f} s; bases: balanced-40 {t_bal:.1f} s, eigen-20 {t_eig:.1f} s")
        print(f"{'wake':22s} {'states':>6s} {'max|dRe s|':>10s} {'max dfreq':>9s} {'lag':>7s} {'flap':>7s} "
              f"{'torsion':>7s} {'basis s':>8s} {'march x':>8s}  worst root")
        models = [("mrom-4", lambda: modal_wake_space(lin, eig, 4), t_eig),
                  ("mrom-20", lambda: modal_wake_space(lin, eig, 20), t_eig)]
        models += [(f"balanced-{r}", (lambda r=r: modal_wake_space(lin, bal, r)), t_bal) for r in (4, 20, 40)]
        t0 = time.perf_counter()
        band = band_balanced_basis(lin, 40, args.band, n_blades=n_blades)
        t_band = time.perf_counter() - t0
        models += [(f"band-balanced-{r}", (lambda r=r: modal_wake_space(lin, band, r)), t_band) for r in (4, 20, 40)]
        info = {}
        for label, start, t_start in (("band", band, t_band), ("bal", bal, t_bal)):
            for nb in [int(b) for b in args.balanced.split(",")]:
                def build(nb=nb, start=start, tag=f"{label}-{nb}"):
                    rm = root_matched_wake(lin, start, nb, n_blades=n_blades)
                    info[tag] = (f"{rm.iterations} iterations, last point change {rm.changes[-1]:.1e}"
                                 + ("" if rm.converged else ", NOT converged"))
                    return rm.space
                build.tag = f"{label}-{nb}"
                models.append((f"root-matched+{label}-{nb}", build, t_start if nb else 0.0))
        for name, make, t_basis in models:
            t0 = time.perf_counter()
            space = make()
            t_build = time.perf_counter() - t0 + t_basis
            roots = panel_roots(lin, blade, space)
            d_re = [abs((b.s - a.s).real) for a, b in zip(droots, roots)]
            d_im = [abs(b.s.imag / a.s.imag - 1) for a, b in zip(droots, roots)]
            worst = int(np.argmax(d_re))
            t0 = time.perf_counter()
            rr = panel_time_response(lin, blade, space, Eq, steps)
            t_march = time.perf_counter() - t0
            errs = [np.max(np.abs(getattr(rr, c) - getattr(rd, c))) / np.max(np.abs(getattr(rd, c)))
                    for c in ("tip_lag", "tip_flap", "tip_torsion")]
            extra = info.get(getattr(make, "tag", None), "")
            print(f"{name:22s} {space.A.shape[0]:6d} {max(d_re):10.2e} {max(d_im):9.2e} {errs[0]:7.2%} "
                  f"{errs[1]:7.2%} {errs[2]:7.2%} {t_build:8.1f} {t_direct / t_march:8.0f}  "
                  f"{droots[worst].mode}{droots[worst].order} {extra}", flush=True)


if __name__ == "__main__":
    main()
