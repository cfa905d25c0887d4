"""What the paper's eigenmode MROM keeps, and what that does to the structural roots: with the wake's
accumulated last row (the default, ``wake.last_row_decay`` 1e-3) and with the oldest row dropped
(``wake.last_row_decay=1``, a wake that ends after ``wake.revolutions``, as the paper's presumably does).

    python benchmarks/mrom_mode_content.py [--pitch 11,13] [--modes 4,20,40,80] [--dominant] [override ...]

For each wake end and pitch of the `flutter_boundary` rotor (omega 1.2 / 1.15 / 2.5, default discretisation;
Hydra overrides after the options) it builds the 3-D equilibrium and its linear model
(``pipeline.stages._wakes.equilibrium_chain``) and the eigenmode basis of the rigid-geometry hover wake as the
`mrom` stage does (``rigid_basis``: the wake-only system's modes of largest |z|, THEORY §5.2), then prints for
each mode count r

* how many of the kept modes are the accumulated last row's (multipliers z with |z - f| < 3 (1 - f) for the
  last-row factor f, real or in pairs of frequency below 0.001 per rev: one per Kutta strip, n_blades x
  n_spanwise of them, ``WakeOnlySystem.last_row_multipliers``), and
  the |z| and frequency range of the others (the wake's own dynamics);
* the largest root error of MROM-r with static correction against the direct wake over every structural root
  (|d Re s| per rev and |d Im s| / |Im s|, issue 6's 0.002 per rev and 2 %), which root it is, and the
  first lag root's |d Re s|.

--dominant adds, per wake end and pitch, the same eigenmodes chosen by dominance instead of by |z| (modal
truncation by dominant poles, e.g. Rommes & Martins, IEEE Trans. Power Syst. 21(3), 2006): the dense modes of
this equilibrium's wake-only system T ranked by the largest transfer error that leaving each out would make
after the static correction, max over 0..4 per rev of ||R_i|| |1 - z| / (|z - z_i| |1 - z_i|) on z = exp(i w
dpsi), with R_i = (G x_i)(y_i^T P_K) the residue from the Kutta inputs to the body potential the wake induces
(G = ``WakeOnlySystem.body_from_wake``); conjugate pairs whole.  About 70 s more per case (the dense
eigendecomposition of the 2,880-state T).

BLAS threads are capped at one.  A diagnostic, not a test; nothing is tuned.  About 25 s per wake end and pitch.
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
import scipy.linalg as la  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from reduced_wake_inside_disc import linearize_config  # noqa: E402

from pipeline.stages._panel import panel_settings, rigid_rotor  # noqa: E402
from pipeline.stages._wakes import equilibrium_chain, rigid_basis, wake_space  # noqa: E402
from rotorcore.aero.panel_aero import hover_wake  # noqa: E402
from rotorcore.aeroelastic3d import modal_wake_space, panel_roots  # noqa: E402
from rotorcore.mrom import WakeEigenbasis  # noqa: E402

WAKE_ENDS = {"accumulated last row (default)": [], "oldest row dropped": ["wake.last_row_decay=1"]}


def root_errors(reference: dict, reduced: dict) -> tuple[tuple[float, str], tuple[float, str]]:
    """((largest |d Re s|, root), (largest |d Im s| / |Im s|, root)) over the structural roots of both."""
    common = [k for k in reference if k in reduced]
    d_re = {k: abs(reduced[k].s.real - reference[k].s.real) for k in common}
    d_im = {k: abs(reduced[k].s.imag - reference[k].s.imag) / max(abs(reference[k].s.imag), 1e-9) for k in common}
    worst_re, worst_im = max(d_re, key=d_re.get), max(d_im, key=d_im.get)
    return (d_re[worst_re], worst_re), (d_im[worst_im], worst_im)


def dominant_basis(lin, band_per_rev: float = 4.0, n_band: int = 81) -> WakeEigenbasis:
    """All eigen-triplets of lin's wake-only system T (dense), ordered by the dominance index of the module
    docstring, largest first, conjugate pairs adjacent with Im z > 0 first."""
    w = lin.wake
    z, left, right = la.eig(w.transition_matrix(), left=True, right=True)
    left = left.conj() / np.sum(left.conj() * right, axis=0)          # y^T x = 1 column by column
    residue = (np.linalg.norm(w.body_from_wake(right), axis=0)
               * np.linalg.norm(left.T @ w.kutta_injection.toarray(), axis=1))   # ||(G x)(y^T P_K)||_2
    e = np.exp(1j * np.linspace(0.0, band_per_rev, n_band) * lin.dpsi)
    omitted = np.abs(1.0 - e)[None, :] / (np.abs(e[None, :] - z[:, None]) * np.abs(1.0 - z)[:, None])
    index = residue * omitted.max(axis=1)
    order, placed = [], np.zeros(z.size, bool)
    for i in np.argsort(-index, kind="stable"):
        if placed[i]:
            continue
        if abs(z[i].imag) > 1e-12:
            j = int(np.argmin(np.abs(z - np.conj(z[i])) + 1e9 * placed + 1e9 * (np.arange(z.size) == i)))
            pair = (i, j) if z[i].imag > 0 else (j, i)
        else:
            pair = (i,)
        order.extend(pair)
        placed[list(pair)] = True
    order = np.asarray(order)
    return WakeEigenbasis(multipliers=z[order], right=right[:, order], left=left[:, order], method="dense")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pitch", default="11,13")
    ap.add_argument("--modes", default="4,20,40,80")
    ap.add_argument("--dominant", action="store_true", help="also the eigenmodes chosen by dominance (+70 s a case)")
    args, overrides = ap.parse_known_args(argv)
    pitches = [float(p) for p in args.pitch.split(",")]
    modes = [int(m) for m in args.modes.split(",")]
    for label, end in WAKE_ENDS.items():
        for pitch in pitches:
            t0 = time.perf_counter()
            config = linearize_config([*end, *overrides], pitch)
            blade, lin, _ = equilibrium_chain(config, pitch)
            hover = hover_wake(rigid_rotor(config["rotor"]), panel_settings(config), math.radians(pitch))
            basis = rigid_basis(config, hover, max(modes), "mrom")
            f = lin.wake.panel.layout.last_row_factor
            reference = {f"{r.mode}{r.order}": r for r in panel_roots(lin, blade, wake_space(lin, "direct", 0, True))}
            print(f"\n{label}, {pitch:g} deg (last-row factor f = {f:g}, {len(reference)} structural roots; "
                  f"{time.perf_counter() - t0:.0f} s)")
            print(f"{'r':>4s} {'kept':>5s} {'last row':>8s} {'others |z|':>17s} {'others per rev':>15s} "
                  f"{'max|dRe s|':>11s} {'root':>9s} {'max dIm/Im':>10s} {'root':>9s} {'lag1 |dRe s|':>12s}")
            for n in modes:
                kept = basis.multipliers[:basis.n_kept(n)]
                last = np.abs(kept - f) < 3.0 * (1.0 - f) if f > 0 else \
                    np.zeros(len(kept), bool)
                others = kept[~last]
                span = (f"{np.abs(others).min():.4f}-{np.abs(others).max():.4f}" if len(others) else "-")
                freq = np.abs(np.angle(others)) / lin.dpsi
                fspan = f"{freq.min():.2f}-{freq.max():.2f}" if len(others) else "-"
                reduced = {f"{r.mode}{r.order}": r for r in panel_roots(lin, blade,
                                                                         wake_space(lin, "mrom", n, True, basis))}
                (re_err, re_root), (im_err, im_root) = root_errors(reference, reduced)
                lag = abs(reduced["lag1"].s.real - reference["lag1"].s.real)
                print(f"{n:4d} {len(kept):5d} {int(last.sum()):8d} {span:>17s} {fspan:>15s} {re_err:11.4f} "
                      f"{re_root:>9s} {im_err:10.2%} {im_root:>9s} {lag:12.4f}", flush=True)
            if not args.dominant:
                continue
            t0 = time.perf_counter()
            dominant = dominant_basis(lin)
            print(f"  the same eigenmodes chosen by dominance ({time.perf_counter() - t0:.0f} s):")
            for n in modes:
                kept = dominant.multipliers[:dominant.n_kept(n)]
                freq = np.abs(np.angle(kept)) / lin.dpsi
                reduced = {f"{r.mode}{r.order}": r for r in panel_roots(lin, blade,
                                                                         modal_wake_space(lin, dominant, n, True))}
                (re_err, re_root), (im_err, im_root) = root_errors(reference, reduced)
                lag = abs(reduced["lag1"].s.real - reference["lag1"].s.real)
                print(f"{n:4d} {len(kept):5d} {'':8s} {np.abs(kept).min():8.4f}-{np.abs(kept).max():.4f} "
                      f"{freq.min():7.2f}-{freq.max():.2f} {re_err:11.4f} {re_root:>9s} {im_err:10.2%} "
                      f"{im_root:>9s} {lag:12.4f}", flush=True)


if __name__ == "__main__":
    main()
