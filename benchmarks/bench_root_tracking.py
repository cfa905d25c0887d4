"""Benchmark of the structural-root tracking and the wake gramians: this code against a baseline revision,
measured in one run.

    python benchmarks/bench_root_tracking.py [--baseline REV] [--pitch 11] [--repeat 2]

Pieces (Table-1 flutter blade, omega_v 1.2 / omega_w 1.15 / omega_phi 2.5, 28 x 10 panels, 5 deg step,
BLAS 1 thread):

1. the direct structural roots, all 11, by continuation in the coupling (``aeroelastic3d.panel_roots``:
   the ``eigen`` stage of the direct method);
2. one evaluation of the flutter search between grid points: the first lag root only (a baseline without
   the ``roots`` argument computes all 11, as its ``flutter`` stage did);
3. the balanced basis of the rigid hover wake, 20 directions, collective phasing (the ``mrom`` stage,
   method balanced: both gramians);
4. the observability gramian of the equilibrium wake (the ``root_matched`` wake's inner product).

With ``--baseline REV`` the same measurements run in a temporary git worktree of REV (a subprocess that
imports REV's rotorcore, on the same machine in the same run); the script prints both columns, the ratios,
and how far the roots and Hankel singular values of the two revisions differ.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

_HERE = Path(__file__).resolve()
_CODE = Path(os.environ.get("BENCH_CODE_ROOT", _HERE.parents[1]))
sys.path.insert(0, str(_CODE))

import math  # noqa: E402

import numpy as np  # noqa: E402

from _timing import best_of  # noqa: E402  (standard library only: no sys.path change)


def measure(pitch_deg: float, repeat: int) -> dict:
    """Times [s] and results of the four pieces with the rotorcore on sys.path."""
    import rotorcore
    if Path(rotorcore.__file__).resolve().parents[1] != _CODE.resolve():
        raise SystemExit(f"measuring {rotorcore.__file__}, not the code under {_CODE}")
    from rotorcore.aero.panel_aero import PanelAerodynamics, PanelSettings, hover_wake
    from rotorcore.aeroelastic3d import direct_wake_space, linearize_panel, panel_roots, solve_panel_equilibrium
    from rotorcore.mrom import wake_only_system
    from rotorcore.mrom_balanced import balanced_basis
    from rotorcore.mrom_interpolatory import observability_gramian
    from rotorcore.params import RotorParameters
    from rotorcore.structure.beam import BladeModel

    params = RotorParameters(omega_v=1.2, omega_w=1.15, omega_phi=2.5)
    blade = BladeModel(params)
    settings = PanelSettings()
    pitch = math.radians(pitch_deg)
    hover = hover_wake(params, settings, pitch)
    aero = PanelAerodynamics(params, settings, pitch, hover.model.wake)
    lin = linearize_panel(blade, aero, solve_panel_equilibrium(blade, aero))
    space = direct_wake_space(lin)
    panel_roots(lin, blade, space)                          # compiles the row recursion outside the timings

    def lag_only():
        try:
            roots = panel_roots(lin, blade, space, roots=[("lag", 1)])
        except TypeError:                                   # a revision without the argument: all roots
            roots = panel_roots(lin, blade, space)
        return [r for r in roots if r.mode == "lag" and r.order == 1]

    t_all, roots = best_of(lambda: panel_roots(lin, blade, space), repeat)
    t_lag, lag = best_of(lag_only, repeat)
    rigid = wake_only_system(hover.model.system)
    t_bal, basis = best_of(lambda: balanced_basis(rigid, 20, n_blades=2, phasing="collective"), 1)
    t_obs, gram = best_of(lambda: observability_gramian(lin.wake, n_blades=2, phasing=lin.phasing), 1)
    return {"times": {"all 11 direct roots": t_all, "lag root only (flutter search)": t_lag,
                      "balanced basis, 20 directions": t_bal, "observability gramian": t_obs},
            "roots": [[r.mode, int(r.order), float(r.s.real), float(r.s.imag)] for r in roots],
            "lag": [float(lag[0].s.real), float(lag[0].s.imag)],
            "hankel": [float(v) for v in basis.hankel[:40]],
            "gramian_trace": float(np.trace(gram.q_sub))}


def _baseline(rev: str, pitch_deg: float, repeat: int) -> dict:
    """``measure`` in a temporary worktree of rev (this file run there as a subprocess)."""
    repo = _HERE.parents[1]
    with tempfile.TemporaryDirectory(prefix="bench_baseline_") as tmp:
        tree = Path(tmp) / "tree"
        subprocess.run(["git", "-C", str(repo), "worktree", "add", "--detach", "-q", str(tree), rev], check=True)
        try:
            env = {**os.environ, "BENCH_CODE_ROOT": str(tree), "PYTHONPATH": str(tree)}
            out = subprocess.run([sys.executable, str(_HERE), "--json", "--pitch", str(pitch_deg),
                                  "--repeat", str(repeat)], cwd=tree, env=env, check=True, capture_output=True,
                                 text=True)
        finally:
            subprocess.run(["git", "-C", str(repo), "worktree", "remove", "--force", str(tree)], check=False)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--baseline", default=None, help="git revision to compare with (e.g. HEAD~1)")
    ap.add_argument("--pitch", type=float, default=11.0, help="collective [deg]")
    ap.add_argument("--repeat", type=int, default=2, help="best of this many runs (roots)")
    ap.add_argument("--json", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.json:
        print(json.dumps(measure(args.pitch, args.repeat)))
        return
    base = _baseline(args.baseline, args.pitch, args.repeat) if args.baseline else None
    this = measure(args.pitch, args.repeat)
    print(f"Table-1 rotor, omega_v 1.2 / omega_w 1.15 / omega_phi 2.5, 28 x 10 panels, 5 deg step, "
          f"{args.pitch:g} deg collective; BLAS 1 thread; roots best of {args.repeat}")
    if base is None:
        for name, t in this["times"].items():
            print(f"  {name:36s} {t:8.3f} s")
        return
    print(f"  {'piece':36s} {args.baseline:>12s} {'this code':>10s} {'speed-up':>9s}")
    for name, t in this["times"].items():
        b = base["times"][name]
        print(f"  {name:36s} {b:10.3f} s {t:8.3f} s {b / t:8.2f}x")
    ds = max(abs(complex(*a[2:]) - complex(*b[2:])) for a, b in zip(this["roots"], base["roots"]))
    same_labels = [a[:2] for a in this["roots"]] == [b[:2] for b in base["roots"]]
    print(f"agreement: {len(this['roots'])} direct roots, labels {'identical' if same_labels else 'DIFFER'}, "
          f"max |ds| {ds:.1e} per rev; lag root |ds| {abs(complex(*this['lag']) - complex(*base['lag'])):.1e}")
    hk = np.max(np.abs(np.subtract(this["hankel"], base["hankel"])) / np.abs(base["hankel"]))
    print(f"           Hankel singular values (40) max relative difference {hk:.1e}; observability gramian "
          f"trace {this['gramian_trace']:.10e} vs {base['gramian_trace']:.10e}")


if __name__ == "__main__":
    main()
