"""rotorcore result dataclasses survive the trip through an HDF5 artifact unchanged."""

import math

import numpy as np

from pipeline import codec
from pipeline.store import ArtifactStore


def _round_trip(tmp_path, obj, stage):
    out = codec.from_dataclass(obj)
    store = ArtifactStore(tmp_path)
    store.write(stage, "0" * 64, out.arrays, config={}, stage_version=1, meta=out.meta)
    return codec.to_dataclass(type(obj), store.read(stage, "0" * 64))


def test_equilibrium_roots_and_linear_system_round_trip(tmp_path):
    from rotorcore.aero.strip import StripTheory
    from rotorcore.equilibrium import solve_equilibrium
    from rotorcore.linear import linearize
    from rotorcore.params import RotorParameters
    from rotorcore.stability import eigenanalysis
    from rotorcore.structure.beam import BladeModel

    params = RotorParameters()
    blade = BladeModel(params, n_lag=2, n_flap=2, n_torsion=1, n_gauss=40)
    aero = StripTheory(params)
    eq = solve_equilibrium(blade, aero, math.radians(6.0))
    back = _round_trip(tmp_path, eq, "equilibrium")
    assert back.tip_flap == eq.tip_flap and back.iterations == eq.iterations
    np.testing.assert_array_equal(back.q, eq.q)
    lin = linearize(blade, aero, eq)
    lin_back = _round_trip(tmp_path, lin, "linearize")
    for name in ("M", "C", "K"):
        np.testing.assert_array_equal(getattr(lin_back, name), getattr(lin, name))
    roots = eigenanalysis(lin, blade)
    roots_back = _round_trip(tmp_path, roots, "eigen")
    np.testing.assert_array_equal(roots_back.s, roots.s)
    assert roots_back.mode == roots.mode and roots_back.order == roots.order
    # the rebuilt linear system gives the same roots as the original
    np.testing.assert_array_equal(eigenanalysis(lin_back, blade).s, roots.s)
