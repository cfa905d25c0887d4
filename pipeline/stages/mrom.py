"""Stage ``mrom``: left/right eigenbasis of the wake-only system, paper Eqs. (8)-(9), on the rigid geometry.

Config subset: n_modes (the largest of the sweep), method ("auto": dense below rotorcore's dense limit,
shift-invert Arnoldi above). Upstream: ``influence``. Datasets: ``multipliers`` (k,), ``right`` and
``left`` (n_wake, k) as ``*_real`` / ``*_imag`` (T X = X diag(z), Y^T X = I; largest |z| first).
"""

from __future__ import annotations

import numpy as np

from . import StageOutput, importable
from ._panel import PANEL_MODULES, complex_arrays, system_from_arrays


class MromStage:
    name = "mrom"
    version = 1
    code_modules = ("pipeline.stages.mrom", "rotorcore.mrom", *PANEL_MODULES)
    units = {"multipliers_real": "-", "multipliers_imag": "-", "right_real": "-", "right_imag": "-",
             "left_real": "-", "left_imag": "-"}

    def available(self) -> bool:
        return importable("rotorcore.mrom", "wake_eigenbasis")

    def compute(self, config, upstream) -> StageOutput:
        from rotorcore.mrom import wake_eigenbasis, wake_only_system

        wake = wake_only_system(system_from_arrays(upstream["influence"].arrays))
        basis = wake_eigenbasis(wake, n_modes=int(config["n_modes"]), method=config["method"])
        arrays = {**complex_arrays("multipliers", basis.multipliers), **complex_arrays("right", basis.right),
                  **complex_arrays("left", basis.left)}
        return StageOutput(arrays=arrays, meta={"method": basis.method, "n_kept": int(basis.n_available),
                                                "max_abs_multiplier": float(np.abs(basis.multipliers).max())})


STAGE = MromStage()
