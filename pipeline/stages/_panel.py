"""Placeholder for the stages of the 3-D panel model, whose physics is not in rotorcore yet.

``available()`` is False, so selecting ``aero=panel3d`` stops at start with a clear message; ``compute``
raises rather than returning anything, so no artifact can ever be written by these placeholders.
"""

from __future__ import annotations

from . import StageUnavailable


class PanelStage:
    version = 0
    units: dict[str, str] = {}

    def __init__(self, name: str, what: str):
        self.name = name
        self.what = what

    def available(self) -> bool:
        return False

    def compute(self, config, upstream):
        raise StageUnavailable(f"aero=panel3d is not available yet: stage '{self.name}' ({self.what}) "
                               "has no implementation in rotorcore")

    def __reduce__(self):
        return (PanelStage, (self.name, self.what))
