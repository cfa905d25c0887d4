"""Benchmark: cost per time step of the direct wake vs MROM-4/20/40 (static correction), and cost of the basis.

Run from the repository root:  python benchmarks/bench_mrom.py [--fine] [--real] [--real-fine] [--lm] [--convergence]

BLAS is capped at one thread before numpy is imported, and every ratio is measured within this one run.
Systems: synthetic rotor-like panel systems (tests/test_mrom.py::synthetic_rotor_system) of the paper's
discretisation, 2 blades x 10 strips x 28 chordwise panels, two revolutions of wake:
    default  dpsi = 5 deg,    n_wake = 2 x 10 x 144  = 2,880
    fine     dpsi = 0.25 deg, n_wake = 2 x 10 x 2880 = 57,600  (--fine)
--real adds the real BEM rotor (rotorcore.aero.bem, Landgrebe wake, 8 deg collective, last row 1 - 1e-3) at 5 deg,
--real-fine the same rotor at the paper's 0.25 deg step (2 x 10 x 2880 = 57,600 wake panels).
--lm also times the which="LM" Arnoldi basis (slow on long wakes; capped by --lm-maxiter).

One "step" is ``advance``: what a time march of each model does per azimuth step, given u^n = A11^{-1} w_b^n:
    direct : Phi_b = u - A11^{-1} A12 Phi_w (dense (n_b, n_wake) product + LU solve), Phi_w <- S_h Phi_w + P Phi_b
    MROM   : [Phi_b - u; chat] <- [[C_b, D_b], [Z_r, B]] [chat; u_K]         (one small precomputed product)
The LU solve u = A11^{-1} w_b is common to both and reported separately (in the coupled aeroelastic
system it is folded into precomputed input maps).
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import resource  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "tests"))

from rotorcore.mrom import DirectWake, ModalWake, wake_eigenbasis, wake_only_system  # noqa: E402
from test_mrom import synthetic_rotor_system  # noqa: E402

MODE_COUNTS = (4, 20, 40)


def peak_rss_gb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6     # ru_maxrss is in kB on Linux


def time_per_call(function, n_calls: int, repeats: int = 3) -> float:
    """Best over ``repeats`` of the mean wall time of one call, in seconds."""
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(n_calls):
            function()
        best = min(best, (time.perf_counter() - t0) / n_calls)
    return best


def bench_system(label: str, panel, n_direct_steps: int, lm: bool, lm_maxiter: int, dpsi_deg: float,
                 accuracy: bool) -> dict:
    print(f"\n=== {label}: n_body = {panel.n_body}, n_kutta = {panel.n_kutta}, n_wake = {panel.layout.n_wake}")
    rss0 = peak_rss_gb()
    t0 = time.perf_counter()
    wake = wake_only_system(panel, dense_limit=0)
    t_wake = time.perf_counter() - t0
    t0 = time.perf_counter()
    static = wake.static_correction()
    t_static = time.perf_counter() - t0
    t0 = time.perf_counter()
    basis = wake_eigenbasis(wake, n_modes=max(MODE_COUNTS), method="shift-invert")
    t_basis = time.perf_counter() - t0
    t0 = time.perf_counter()
    models = {r: ModalWake(wake, basis, r, static_correction=True, static=static) for r in MODE_COUNTS}
    t_models = time.perf_counter() - t0
    rss_basis = peak_rss_gb()
    x, y = basis.right, basis.left
    biorth = np.abs(y.T @ x - np.eye(x.shape[1])).max()
    residual = (np.linalg.norm(wake.apply(x) - x * basis.multipliers, axis=0) / np.linalg.norm(x, axis=0)).max()
    print(f"basis (shift-invert about z = 1, {basis.n_available} modes): LU + Kutta feedback {t_wake:.3f} s, "
          f"H_K {t_static:.3f} s, eigs (T and T^T) {t_basis:.2f} s, reduced maps 4/20/40 {t_models:.3f} s")
    print(f"  total {t_wake + t_static + t_basis + t_models:.2f} s; peak RSS {rss_basis:.2f} GB "
          f"(before the basis {rss0:.2f} GB, the system itself included); max |Y^T X - I| = {biorth:.1e}; "
          f"max relative eigen-residual {residual:.1e}; |z| in [{np.abs(basis.multipliers).min():.5f}, "
          f"{np.abs(basis.multipliers).max():.5f}]")
    result = {"basis_s": t_wake + t_static + t_basis + t_models, "rss_gb": rss_basis}
    if lm:
        t0 = time.perf_counter()
        try:
            lm_basis = wake_eigenbasis(wake, n_modes=max(MODE_COUNTS), method="arnoldi", maxiter=lm_maxiter)
            t_lm = time.perf_counter() - t0
            print(f"  which='LM' Arnoldi basis: {t_lm:.1f} s ({lm_basis.n_available} modes, |z| >= "
                  f"{np.abs(lm_basis.multipliers).min():.5f}); shift-invert is {t_lm / t_basis:.0f}x faster")
        except Exception as err:                    # ARPACK no-convergence within maxiter
            print(f"  which='LM' Arnoldi basis: not converged after {time.perf_counter() - t0:.1f} s ({type(err).__name__})")

    rng = np.random.default_rng(0)
    w_b = panel.body_rhs(rng.standard_normal(panel.n_body))
    u = wake.body_input(w_b)
    direct = DirectWake(wake)
    state = {"direct": rng.standard_normal(wake.n_wake)}
    for r, model in models.items():
        state[r] = model.state_from_wake(state["direct"], u)

    def direct_step():
        _, state["direct"] = direct.advance(state["direct"], u)

    def direct_wake_only():
        state["direct"] = direct.step(state["direct"], u)

    t_solve = time_per_call(lambda: wake.body_input(w_b), max(20, n_direct_steps))
    t_direct = time_per_call(direct_step, n_direct_steps)
    t_direct_wake = time_per_call(direct_wake_only, n_direct_steps)
    print(f"per step: direct {t_direct * 1e3:.3f} ms (wake update alone {t_direct_wake * 1e3:.3f} ms), "
          f"shared input solve u = A11^-1 w_b {t_solve * 1e3:.3f} ms")
    print(f"{'model':>10} {'step [us]':>11} {'direct/MROM':>12} {'incl. input solve':>18} {'wake update only':>17}")
    result["ratios"] = {}
    for r, model in models.items():
        def modal_step(model=model, r=r):
            _, state[r] = model.advance(state[r], u)

        def modal_wake_only(model=model, r=r):
            state[r] = model.step(state[r], u)

        t_modal = time_per_call(modal_step, 2000)
        t_modal_wake = time_per_call(modal_wake_only, 2000)
        ratio = t_direct / t_modal
        result["ratios"][r] = ratio
        print(f"{'MROM-' + str(model.n_modes):>10} {t_modal * 1e6:11.1f} {ratio:12.0f} "
              f"{(t_direct + t_solve) / (t_modal + t_solve):18.1f} {t_direct_wake / t_modal_wake:17.1f}")
    if accuracy:
        dpsi = np.deg2rad(dpsi_deg)
        print("accuracy (not timing): periodic response to u^n = cos(omega n dpsi) u, max |Phi_b - Phi_b,direct| / "
              "max |Phi_b,direct| from the transfer functions, static correction, shift-invert basis")
        orthogonal = {r: ModalWake(wake, basis, r, static=static, projection="orthogonal") for r in MODE_COUNTS}
        for omega in (0.5, 1.0, 2.0):
            z = np.exp(1j * omega * dpsi)
            reference = direct.frequency_response(z, u)
            scale = np.abs(reference).max()
            errors = [f"MROM-{model.n_modes} {np.abs(model.frequency_response(z, u) - reference).max() / scale:.3f} "
                      f"(orthogonal {np.abs(orthogonal[r].frequency_response(z, u) - reference).max() / scale:.3f})"
                      for r, model in models.items()]
            print(f"  omega = {omega}/rev: " + ", ".join(errors))
    return result


def real_rotor_model(dpsi_deg: float):
    from rotorcore.aero.bem import assemble_panel_system
    from rotorcore.aero.geometry import rotor_blades
    from rotorcore.aero.wake import landgrebe_hover_wake

    surface = rotor_blades(n_blades=2, n_chord=28, n_span=10, collective=np.deg2rad(8.0))
    wake = landgrebe_hover_wake(surface.te_points, thrust_coefficient=0.004, solidity=0.05,
                                dpsi=np.deg2rad(dpsi_deg), n_revolutions=2.0)
    # 1 - 1e-3, not the shared default 1 - 1e-4: with 1e-4 this rotor's accumulated last row has |z| = 1.00006
    # (rotorcore.mrom.WakeOnlySystem.last_row_multipliers; tests/test_mrom.py::real_rotor)
    return assemble_panel_system(surface, wake, last_row_factor=1.0 - 1e-3)


def real_rotor_panel(dpsi_deg: float):
    return real_rotor_model(dpsi_deg).system


def convergence_table(counts=(4, 20, 40, 80, 160, 320, 640, 1280, 2880)):
    """Accuracy only: transfer-function error vs r on the real rotor at 5 deg, both selection rules and projections.

    Dense eigendecomposition of the 2,880-unknown T (about a minute on one thread).  Inputs: a random source
    distribution and a flap-like one, sigma = n_z r.
    """
    model = real_rotor_model(5.0)
    panel = model.system
    wake = wake_only_system(panel)
    radius = np.hypot(model.panels.centroids[:, 0], model.panels.centroids[:, 1])
    inputs = {"flap-like sigma = n_z r": model.panels.normals[:, 2] * radius,
              "random sigma": np.random.default_rng(0).standard_normal(panel.n_body)}
    print(f"\n=== convergence with r, real rotor at 5 deg (n_wake = {wake.n_wake}): transfer-function error of Phi_b")
    static = wake.static_correction()
    direct = DirectWake(wake)
    dpsi = np.deg2rad(5.0)
    bases = {rule: wake_eigenbasis(wake, method="dense", selection=rule) for rule in ("modulus", "nearest_one")}
    for name, sigma in inputs.items():
        u = wake.body_input(panel.body_rhs(sigma))
        for rule, basis in bases.items():
            for projection in ("oblique", "orthogonal"):
                print(f"{name}, selection {rule}, projection {projection}; r = {counts}")
                for omega in (0.5, 1.0, 2.0):
                    z = np.exp(1j * omega * dpsi)
                    reference = direct.frequency_response(z, u)
                    scale = np.abs(reference).max()
                    errors = [np.abs(ModalWake(wake, basis, r, static=static, projection=projection)
                                     .frequency_response(z, u) - reference).max() / scale for r in counts]
                    print(f"   {omega:.1f}/rev " + " ".join(f"{e:.3g}" for e in errors), flush=True)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--fine", action="store_true", help="also run n_wake = 57,600 (dpsi = 0.25 deg)")
    parser.add_argument("--real", action="store_true", help="also run the real BEM rotor at dpsi = 5 deg")
    parser.add_argument("--real-fine", action="store_true",
                        help="also run the real BEM rotor at dpsi = 0.25 deg (57,600 wake panels)")
    parser.add_argument("--lm", action="store_true", help="also time the which='LM' Arnoldi basis")
    parser.add_argument("--lm-maxiter", type=int, default=3000, help="ARPACK restarts cap for --lm")
    parser.add_argument("--convergence", action="store_true",
                        help="also print the accuracy-vs-r table of the real rotor (dense eig, ~1-5 min)")
    args = parser.parse_args(argv)
    print("BLAS threads capped at 1 (OPENBLAS/OMP/MKL_NUM_THREADS=1); synthetic systems from tests/test_mrom.py")
    results = {"default": bench_system("synthetic, dpsi = 5 deg",
                                       synthetic_rotor_system(n_span=10, n_chord=28, n_rows=144, dpsi_deg=5.0),
                                       n_direct_steps=200, lm=args.lm, lm_maxiter=args.lm_maxiter, dpsi_deg=5.0,
                                       accuracy=True)}
    if args.real:
        results["real"] = bench_system("real BEM rotor (bem.py, Landgrebe wake), dpsi = 5 deg", real_rotor_panel(5.0),
                                       n_direct_steps=200, lm=args.lm, lm_maxiter=args.lm_maxiter, dpsi_deg=5.0,
                                       accuracy=True)
    if args.real_fine:
        t0 = time.perf_counter()
        panel = real_rotor_panel(0.25)
        print(f"\nreal rotor at 0.25 deg: panel system (A11, A12 of {panel.A12.shape}) assembled in "
              f"{time.perf_counter() - t0:.1f} s")
        results["real fine"] = bench_system("real BEM rotor (bem.py, Landgrebe wake), dpsi = 0.25 deg", panel,
                                            n_direct_steps=20, lm=False, lm_maxiter=args.lm_maxiter,
                                            dpsi_deg=0.25, accuracy=True)
    if args.fine:
        results["fine"] = bench_system("synthetic, dpsi = 0.25 deg",
                                       synthetic_rotor_system(n_span=10, n_chord=28, n_rows=2880, dpsi_deg=0.25),
                                       n_direct_steps=20, lm=args.lm, lm_maxiter=args.lm_maxiter, dpsi_deg=0.25,
                                       accuracy=True)
    if args.convergence:
        convergence_table()
    print("\ntargets: MROM-20 >= 50x per step at 5 deg, >= 1000x at 57,600; 40-mode basis of 57,600 < 300 s, < 4 GB")
    for name, res in results.items():
        print(f"  {name}: MROM-20 {res['ratios'][20]:.0f}x per step; basis {res['basis_s']:.1f} s, "
              f"peak RSS {res['rss_gb']:.2f} GB")


if __name__ == "__main__":
    main()
