"""Stage ``linearize``: M, C, K of the perturbation equations about an equilibrium (THEORY 2.2).

Config subset: rotor, structure, aero. Upstream: ``equilibrium``. Datasets: the fields of
``rotorcore.linear.LinearSystem`` (n_dof x n_dof matrices, nondimensional, time psi).
"""

from __future__ import annotations

from .. import codec
from . import StageOutput, importable, is_available, unavailable_output
from ._models import MODEL_MODULES, blade_and_aero, deg, strip_modules
from ._chain import CHAIN_MODULES, blade_model, linear_arrays, panel_aero
from ._panel import wake_from_arrays


class LinearizeStage:
    name = "linearize"
    version = 3
    code_modules = ("pipeline.stages.linearize", "rotorcore.linear", "rotorcore.equilibrium", *MODEL_MODULES,
                    *CHAIN_MODULES)
    code_modules_by_model = strip_modules("pipeline.stages.linearize", "rotorcore.linear", "rotorcore.equilibrium")
    units = {"M": "-", "C": "per rev", "K": "per rev^2", "dpsi": "rad"}

    def available(self) -> bool:
        return importable("rotorcore.linear")

    def compute(self, config, upstream) -> StageOutput:
        from rotorcore.equilibrium import Equilibrium
        from rotorcore.linear import linearize

        if not is_available(upstream["equilibrium"]):
            return unavailable_output("equilibrium did not converge")
        eq = codec.to_dataclass(Equilibrium, upstream["equilibrium"])
        if config["aero"]["model"] == "panel3d":
            return self._panel(config, upstream, eq)
        blade, aero = blade_and_aero(config)
        return codec.from_dataclass(linearize(blade, aero, eq))

    @staticmethod
    def _panel(config, upstream, eq) -> StageOutput:
        """``rotorcore.aeroelastic3d.linearize_panel`` about the stored equilibrium (its panel solution is
        recomputed from q0: one steady solve). Datasets: structure M, C, K [per rev], q0, pitch; load
        sensitivities rhs_q, rhs_y, force_q, force_y, force_phi, force_phi_rate; the equilibrium-geometry
        panel system eq_A11, eq_A12, eq_S and layout; dpsi [rad] (``_chain.linear_arrays``)."""
        from rotorcore.aeroelastic3d import PanelEquilibrium, linearize_panel
        from rotorcore.equilibrium import LoadIteration

        params, blade = blade_model(config)
        aero = panel_aero(config, params, deg(config["pitch_deg"]), wake_from_arrays(upstream["geometry"].arrays))
        peq = PanelEquilibrium(equilibrium=eq, loads=aero.steady_loads(blade, eq.q),
                               iteration=LoadIteration(step_norms=(), thrust_history=()))
        lin = linearize_panel(blade, aero, peq, phasing=config["phasing"],
                              blade_velocity=config.get("blade_velocity", "all"))
        return StageOutput(arrays=linear_arrays(lin), meta={"phasing": lin.phasing,
                                                            "blade_velocity": lin.blade_velocity})


STAGE = LinearizeStage()
