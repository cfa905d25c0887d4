"""Stage ``flutter``: collective pitch at which one mode family's damping crosses zero.

Config subset: rotor, structure, aero, mode (lag | flap | torsion), pitch_bracket_deg [deg] (the swept
range), n_scan. Dataset ``critical_pitch`` [rad] is NaN when the mode stays on one side of neutral
stability over the whole bracket (``meta["found"] = False``).
"""

from __future__ import annotations

import math

import numpy as np

from . import StageOutput
from ._models import MODEL_MODULES, blade_and_aero, deg


class FlutterStage:
    name = "flutter"
    version = 1
    code_modules = ("pipeline.stages.flutter", "rotorcore.stability", *MODEL_MODULES)
    units = {"critical_pitch": "rad"}

    def available(self) -> bool:
        try:
            from rotorcore.stability import flutter_onset  # noqa: F401
        except ImportError:
            return False
        return True

    def compute(self, config, upstream) -> StageOutput:
        from rotorcore.stability import flutter_onset

        blade, aero = blade_and_aero(config)
        low, high = (deg(p) for p in config["pitch_bracket_deg"])
        onset = flutter_onset(blade, aero, config["mode"], (low, high), n_scan=config["n_scan"])
        value = math.nan if onset is None else float(onset)
        return StageOutput(arrays={"critical_pitch": np.asarray(value)}, meta={"found": onset is not None})


STAGE = FlutterStage()
