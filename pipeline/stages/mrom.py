"""Stage ``mrom``: left/right eigenbasis of the wake-only system, Eqs. (8)-(9) (panel model)."""

from ._panel import PanelStage

STAGE = PanelStage("mrom", "wake eigenbasis of Eqs. (8)-(9)")
