"""Stage ``mrom``: the reduced wake basis of the wake-only system (paper Eqs. 8-9) on the rigid geometry.

Two kinds, chosen by the config subset's ``method``:
- "auto" (method ``mrom`` of the sweep, the paper's): left/right eigenvectors of the leading modes,
  ``rotorcore.mrom_resolvent`` below rotorcore's dense limit (meta ``method`` "resolvent", or "dense" if it
  fell back to the full decomposition), shift-invert Arnoldi above (``_eigenbasis.stage_basis``).  Datasets
  ``multipliers`` (k,), ``right`` and ``left`` (n_wake, k) as ``*_real`` / ``*_imag`` (T X = X diag(z),
  Y^T X = I; largest |z| first); config n_blades (multipliers from the blade-phasing blocks of a symmetric
  rotor's T).
- "balanced" (method ``balanced``): square-root balanced truncation restricted to the blade phasing
  (``rotorcore.mrom_balanced``; config adds n_blades and phasing).  Datasets ``right``, ``left`` (n_wake, k)
  real with left^T right = I, ``hankel`` (all Hankel singular values), ``transition`` (k, k).
Config subset: method, n_modes (the largest of the sweep), n_blades (and phasing for "balanced").
Upstream: ``influence``.
"""

from __future__ import annotations

import numpy as np

from . import StageOutput, importable
from ._eigenbasis import BASIS_BUILD_MODULES, stage_basis
from ._panel import PANEL_MODULES, complex_arrays, system_from_arrays


class MromStage:
    name = "mrom"
    version = 1
    code_modules = ("pipeline.stages.mrom", "rotorcore.mrom", "rotorcore.mrom_balanced", *PANEL_MODULES,
                    *BASIS_BUILD_MODULES)
    units = {"multipliers_real": "-", "multipliers_imag": "-", "right_real": "-", "right_imag": "-",
             "left_real": "-", "left_imag": "-", "right": "-", "left": "-", "hankel": "potential per Kutta input",
             "transition": "-"}

    def available(self) -> bool:
        return importable("rotorcore.mrom", "wake_eigenbasis")

    def compute(self, config, upstream) -> StageOutput:
        from rotorcore.mrom import wake_only_system

        wake = wake_only_system(system_from_arrays(upstream["influence"].arrays))
        basis = stage_basis(wake, config["method"], int(config["n_modes"]), int(config.get("n_blades", 1)),
                            config.get("phasing"))
        if config["method"] == "balanced":
            arrays = {"right": basis.right, "left": basis.left, "hankel": basis.hankel,
                      "transition": basis.transition}
            return StageOutput(arrays=arrays, meta={"method": "balanced", "n_kept": int(basis.n_available),
                                                    "max_abs_multiplier": basis.spectral_radius,
                                                    "gramian_scale": basis.scale})
        arrays = {**complex_arrays("multipliers", basis.multipliers), **complex_arrays("right", basis.right),
                  **complex_arrays("left", basis.left)}
        return StageOutput(arrays=arrays, meta={"method": basis.method, "n_kept": int(basis.n_available),
                                                "max_abs_multiplier": float(np.abs(basis.multipliers).max())})


STAGE = MromStage()
