"""Stage ``linearize``: M, C, K of the perturbation equations about an equilibrium (THEORY 2.2).

Config subset: rotor, structure, aero. Upstream: ``equilibrium``. Datasets: the fields of
``rotorcore.linear.LinearSystem`` (n_dof x n_dof matrices, nondimensional, time psi).
"""

from __future__ import annotations

from .. import codec
from . import StageOutput, is_available, unavailable_output
from ._models import MODEL_MODULES, blade_and_aero


class LinearizeStage:
    name = "linearize"
    version = 1
    code_modules = ("pipeline.stages.linearize", "rotorcore.linear", "rotorcore.equilibrium", *MODEL_MODULES)
    units = {"M": "-", "C": "per rev", "K": "per rev^2"}

    def available(self) -> bool:
        try:
            import rotorcore.linear  # noqa: F401
        except ImportError:
            return False
        return True

    def compute(self, config, upstream) -> StageOutput:
        from rotorcore.equilibrium import Equilibrium
        from rotorcore.linear import linearize

        if not is_available(upstream["equilibrium"]):
            return unavailable_output("equilibrium did not converge")
        blade, aero = blade_and_aero(config)
        eq = codec.to_dataclass(Equilibrium, upstream["equilibrium"])
        return codec.from_dataclass(linearize(blade, aero, eq))


STAGE = LinearizeStage()
