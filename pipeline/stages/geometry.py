"""Stage ``geometry``: blade surface panels and the free wake of the rigid pitched blade (panel model)."""

from ._panel import PanelStage

STAGE = PanelStage("geometry", "blade panels and free-wake relaxation")
