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
