"""Stage ``influence``: source/doublet influence matrices A, B, E of the paper's Eq. (1) (panel model)."""

from ._panel import PanelStage

STAGE = PanelStage("influence", "influence matrices of Eq. (1)")
