"""Builders of rotorcore model objects from a stage's plain config subset (shared by the stage adapters).

Model objects are memoised per worker process by the canonical JSON of their config, because the blade
model calibrates its stiffnesses on construction and every stage of a point needs the same one.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from typing import Any

from ..cache import canonical_json

# Source files behind blade_and_aero (for the code fingerprint of every stage that uses it).
MODEL_MODULES = ("pipeline.stages._models", "pipeline.codec", "rotorcore.params", "rotorcore.structure.beam",
                 "rotorcore.aero.strip")


def strip_modules(stage_module: str, *rotorcore_modules: str) -> dict[str, tuple[str, ...]]:
    """``code_modules_by_model`` of a stage that serves both models: its 2-D strip tasks depend on the stage
    module, the blade / strip-theory models and the listed rotorcore modules only (and what they import),
    not on the panel code (checked by tracing a 2-D run, tests/pipeline/test_pipeline_fingerprint.py)."""
    return {"strip2d": (stage_module, *MODEL_MODULES, *rotorcore_modules)}


def rotor_parameters(rotor: Mapping[str, Any]):
    from rotorcore.params import RotorParameters

    return RotorParameters(**dict(rotor))


@functools.lru_cache(maxsize=64)
def _models(physics_json: str):
    import json

    physics = json.loads(physics_json)
    from rotorcore.structure.beam import BladeModel

    params = rotor_parameters(physics["rotor"])
    blade = BladeModel(params, **physics["structure"])
    model = physics["aero"]["model"]
    if model == "strip2d":
        from rotorcore.aero.strip import StripTheory

        aero = StripTheory(params)
    else:
        raise NotImplementedError(f"aero={model} is not available yet")
    return blade, aero


def blade_and_aero(config: Mapping[str, Any]):
    """(BladeModel, aerodynamic model) for a config subset holding ``rotor``, ``structure`` and ``aero``."""
    physics = {name: config[name] for name in ("rotor", "structure", "aero")}
    return _models(canonical_json(physics))


def deg(value_deg: float) -> float:
    return math.radians(float(value_deg))
