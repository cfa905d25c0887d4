"""Stage ``influence``: source/doublet influence matrices of the paper's Eq. (1) on the rigid geometry.

Config subset: none of its own (everything comes from the ``geometry`` artifact and its config). Datasets:
``A11`` (n_b, n_b) body and Kutta rows, ``A12`` (n_b, n_wake) wake-doublet influence, ``S`` (n_body, n_body)
source influence, wake layout ``n_strips``, ``n_rows``, ``last_row_factor`` (``_panel.system_arrays``).
The last-row factor is the configured one unless ``wake.last_row_margin`` raised its decay for this geometry
(``rotorcore.aero.panel_aero.dynamic_system``); meta ``last_row_decay`` gives the one used.
"""

from __future__ import annotations

import math

from . import StageOutput, importable
from ._panel import PANEL_MODULES, panel_settings, rigid_precone, rigid_rotor, system_arrays, wake_from_arrays


class InfluenceStage:
    name = "influence"
    version = 2
    code_modules = ("pipeline.stages.influence", *PANEL_MODULES, "rotorcore.mrom")
    units = {"A11": "-", "A12": "-", "S": "-", "n_strips": "-", "n_rows": "-", "last_row_factor": "-"}

    def available(self) -> bool:
        return importable("rotorcore.aero", "bem")

    def compute(self, config, upstream) -> StageOutput:
        from rotorcore.aero import bem
        from rotorcore.aero.panel_aero import dynamic_system, rigid_surface
        from rotorcore.mrom import LastRowMarginError

        geometry = upstream["geometry"]
        gconf = geometry.config
        settings = panel_settings(gconf)
        surf = rigid_surface(rigid_rotor(gconf["rotor"]), settings, math.radians(gconf["pitch_deg"]),
                             rigid_precone(gconf["rotor"]))
        model = bem.assemble_panel_system(surf, wake_from_arrays(geometry.arrays),
                                          last_row_factor=settings.last_row_factor)
        try:
            system = dynamic_system(model.system, settings)
        except LastRowMarginError as exc:   # name the config key (the message speaks of PanelSettings fields)
            raise LastRowMarginError(f"wake.last_row_margin = {settings.last_row_margin:g} at solver.dpsi_deg = "
                                     f"{math.degrees(settings.dpsi):g}: {exc}", exc.max_abs_multiplier, exc.decay,
                                     exc.target) from exc
        return StageOutput(arrays=system_arrays(system),
                           meta={"n_body": int(system.n_body), "n_wake": int(system.layout.n_wake),
                                 "last_row_decay": 1.0 - float(system.layout.last_row_factor),
                                 "configured_last_row_decay": 1.0 - float(settings.last_row_factor)})


STAGE = InfluenceStage()
