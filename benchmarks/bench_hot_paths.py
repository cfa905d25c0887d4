"""Benchmark of two hot paths of the 3-D chain, each before vs after, measured in this one run (BLAS 1 thread).

    python benchmarks/bench_hot_paths.py

1. Panel linearisation (PanelAerodynamics.linearize, Table-1 rotor, omega_v 1.2 / omega_phi 2.5, 11 deg, 28 x 10
   panels, 5 deg step): mode shapes evaluated with one ``legval`` per derivative over all Ritz functions
   (rotorcore.structure.modes.ritz_values) vs the previous loop over 24 ``Legendre`` objects rebuilt per call.
   The results are compared entry by entry.
2. One controllability gramian of the collective wake-only system of that rotor (n = 1,440): Smith's squared
   iteration (rotorcore.mrom_balanced._stein) vs ``scipy.linalg.solve_discrete_lyapunov``; then the whole
   balanced basis.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import math  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import scipy.linalg as la  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from rotorcore.aero.panel_aero import PanelAerodynamics, PanelSettings, hover_wake  # noqa: E402
from rotorcore.aero.strip import StripTheory  # noqa: E402
from rotorcore.equilibrium import solve_equilibrium  # noqa: E402
from rotorcore.mrom import wake_only_system  # noqa: E402
from rotorcore.mrom_balanced import _stein, balanced_basis, phasing_subspace  # noqa: E402
from rotorcore.params import RotorParameters  # noqa: E402
from rotorcore.structure import modes  # noqa: E402
from rotorcore.structure.beam import BladeModel  # noqa: E402
from _timing import best_of  # noqa: E402


def _ritz_values_loop(root_power, size, x, derivatives=2):
    """The previous implementation: every Legendre object (and its derivative) rebuilt at each call."""
    funcs = modes._ritz_functions(root_power, size)
    out = np.empty((derivatives + 1, size, len(x)))
    for k, f in enumerate(funcs):
        for d in range(derivatives + 1):
            out[d, k] = f.deriv(d)(x) if d else f(x)
    return out


def _shift_resolve_lfilter(layout, z, b):
    """(z I - S_h)^{-1} b by scipy.signal.lfilter along the rows: the library alternative to the row sweep of
    WakeLayout.shift_resolve (for the benchmark only)."""
    from scipy.signal import lfilter

    rows = b.reshape((layout.n_strips, layout.n_rows) + b.shape[1:])
    x = np.empty(rows.shape, dtype=complex)
    x[:, :-1] = lfilter([1.0 / z], [1.0, -1.0 / z], rows[:, :-1], axis=1)
    x[:, -1] = (rows[:, -1] + x[:, -2]) / (z - layout.last_row_factor)
    return x.reshape(b.shape)


def main():
    params = RotorParameters(omega_v=1.2, omega_w=1.15, omega_phi=2.5)
    blade = BladeModel(params)
    settings = PanelSettings()
    pitch = math.radians(11.0)
    hw = hover_wake(RotorParameters(chord_over_R=params.chord_over_R, n_blades=params.n_blades), settings, pitch)
    aero = PanelAerodynamics(params, settings, pitch, hw.model.wake)
    q0 = solve_equilibrium(blade, StripTheory(params), pitch).q
    steady = aero.steady_loads(blade, q0)

    def linearise():
        return aero.linearize(blade, q0, steady.solution.mu_body, steady.model)

    t_new, new = best_of(linearise)
    fast = modes.ritz_values
    modes.ritz_values = _ritz_values_loop
    try:
        t_old, old = best_of(linearise)
    finally:
        modes.ritz_values = fast
    diff = max(np.abs(getattr(new, f) - getattr(old, f)).max() / max(np.abs(getattr(old, f)).max(), 1e-300)
               for f in ("rhs_q", "rhs_y", "force_q", "force_y", "force_phi", "force_phi_rate"))
    print(f"linearize: {t_new:.3f} s (legval over all Ritz functions) vs {t_old:.3f} s (Legendre objects per "
          f"call): {t_old / t_new:.1f}x; max relative difference of the sensitivities {diff:.1e}")

    wake = wake_only_system(steady.model.system)
    e = phasing_subspace(2, wake.n_wake // 2, "collective")
    e_k = phasing_subspace(2, wake.n_kutta // 2, "collective")
    t_s = e.T @ wake.transition_matrix() @ e
    b_s = e.T @ wake.kutta_injection.toarray() @ e_k
    q = b_s @ b_s.T
    t_smith, p_smith = best_of(lambda: _stein(t_s, q), repeats=1)
    t_scipy, p_scipy = best_of(lambda: la.solve_discrete_lyapunov(t_s, q), repeats=1)
    rel = np.abs(p_smith - p_scipy).max() / np.abs(p_scipy).max()
    print(f"gramian (n = {t_s.shape[0]}, max |z| = {np.abs(la.eigvals(t_s)).max():.6f}): Smith {t_smith:.2f} s vs "
          f"scipy solve_discrete_lyapunov {t_scipy:.2f} s: {t_scipy / t_smith:.1f}x; relative difference {rel:.1e}")
    t_basis, basis = best_of(lambda: balanced_basis(wake, 40, n_blades=2, phasing="collective"), repeats=1)
    print(f"balanced basis (40 directions, both gramians, SVD): {t_basis:.2f} s")

    # the row-shift resolvent (z I - S_h)^{-1} used by every root-tracking and shift-invert solve
    lay = wake.panel.layout
    rhs = np.random.default_rng(0).standard_normal((wake.n_wake, wake.n_kutta)) + 0j
    z = 0.999 * np.exp(0.1j)
    t_new, x_new = best_of(lambda: lay.shift_resolve(z, rhs), repeats=20)
    t_old, x_old = best_of(lambda: _shift_resolve_lfilter(lay, z, rhs), repeats=20)
    print(f"row-shift resolvent (n_wake = {wake.n_wake}, {rhs.shape[1]} columns): row sweep {1e3 * t_new:.2f} ms vs "
          f"scipy.signal.lfilter {1e3 * t_old:.2f} ms: {t_old / t_new:.1f}x; max difference "
          f"{np.abs(x_new - x_old).max():.1e}")


if __name__ == "__main__":
    argparse.ArgumentParser(description=__doc__.splitlines()[0], epilog="No options: it runs every benchmark "
                            "in turn.").parse_args()
    main()
