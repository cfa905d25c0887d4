"""Stage ``equilibrium``: steady deflection of the blade at one collective pitch (Newton-Raphson).

Config subset: rotor (RotorParameters fields), structure (Galerkin sizes), aero (model), newton (tol,
max_iter, continuation_step_deg), pitch_deg [deg]. If Newton from the undeformed blade fails, the pitch is
approached by continuation from 0 in steps of at most ``continuation_step_deg``. A point that still fails
is stored as ``available = False`` with the solver's message, and reported as ``converged = False``.

Datasets: the fields of ``rotorcore.equilibrium.Equilibrium`` (q: generalised coordinates, tip_lag and
tip_flap divided by R, lead/up positive; tip_torsion [rad], nose-up positive; thrust_coefficient; ...).
"""

from __future__ import annotations

import math

import numpy as np

from .. import codec
from . import StageOutput, importable, unavailable_output
from ._models import MODEL_MODULES, blade_and_aero, deg, strip_modules
from ._chain import CHAIN_MODULES, blade_model, panel_aero
from ._panel import wake_from_arrays


class EquilibriumStage:
    name = "equilibrium"
    version = 2
    code_modules = ("pipeline.stages.equilibrium", "rotorcore.equilibrium", *MODEL_MODULES, *CHAIN_MODULES)
    code_modules_by_model = strip_modules("pipeline.stages.equilibrium", "rotorcore.equilibrium")
    units = {"pitch": "rad", "q": "generalised coordinates (tip-normalised modes, /R and rad)",
             "tip_lag": "R, lead +", "tip_flap": "R, up +", "tip_torsion": "rad, nose-up +",
             "thrust_coefficient": "-", "inflow_ratio": "-", "iterations": "-", "residual_norm": "-"}

    def available(self) -> bool:
        return importable("rotorcore.equilibrium")

    def compute(self, config, upstream) -> StageOutput:
        if config["aero"]["model"] == "panel3d":
            return self._panel(config, upstream)
        return self._strip(config, upstream)

    @staticmethod
    def _panel(config, upstream) -> StageOutput:
        """Outer load/geometry loop with 3-D panel loads on the deflected blade and the frozen far wake of the
        ``geometry`` artifact (``rotorcore.aeroelastic3d.solve_panel_equilibrium``); datasets as for the strip
        model plus ``step_norms`` and ``thrust_history`` of the outer iteration and ``torque_coefficient``."""
        from rotorcore.aeroelastic3d import solve_panel_equilibrium
        from rotorcore.equilibrium import EquilibriumError

        params, blade = blade_model(config)
        aero = panel_aero(config, params, deg(config["pitch_deg"]), wake_from_arrays(upstream["geometry"].arrays))
        try:
            peq = solve_panel_equilibrium(blade, aero)
        except EquilibriumError as exc:
            return StageOutput(meta={**unavailable_output(str(exc)).meta, "converged": False})
        out = codec.from_dataclass(peq.equilibrium, {"converged": True, "route": "panel outer loop"})
        out.arrays["step_norms"] = np.asarray(peq.iteration.step_norms, dtype=float)
        out.arrays["thrust_history"] = np.asarray(peq.iteration.thrust_history, dtype=float)
        out.arrays["torque_coefficient"] = np.asarray(float(peq.loads.torque_coefficient))
        return out

    @staticmethod
    def _strip(config, upstream) -> StageOutput:
        from rotorcore.equilibrium import EquilibriumError, solve_equilibrium

        blade, aero = blade_and_aero(config)
        newton = config["newton"]
        pitch = deg(config["pitch_deg"])
        solve = lambda theta, initial: solve_equilibrium(  # noqa: E731
            blade, aero, theta, initial=initial, tol=newton["tol"], max_iter=newton["max_iter"])
        try:
            eq = solve(pitch, None)
            route = "direct"
        except EquilibriumError:
            n_steps = max(1, math.ceil(abs(config["pitch_deg"]) / newton["continuation_step_deg"]))
            initial = None
            try:
                for i in range(1, n_steps + 1):
                    eq = solve(pitch * i / n_steps, initial)
                    initial = eq.q
            except EquilibriumError as exc:
                return StageOutput(meta={**unavailable_output(str(exc)).meta, "converged": False})
            route = f"continuation in {n_steps} steps"
        return codec.from_dataclass(eq, {"converged": True, "route": route})


STAGE = EquilibriumStage()
