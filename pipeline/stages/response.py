"""Stage ``response``: time march of the perturbation equations from q_hat(0) = perturbation * q0.

Config subset: rotor, structure, aero, method, n_modes, dpsi_deg [deg], revolutions, perturbation.
Upstream: ``linearize`` and ``equilibrium``. Datasets: the fields of ``rotorcore.response.TimeResponse``
(psi [rad], tip_lag and tip_flap [R, lead/up +], tip_torsion [rad, nose-up +], perturbations about the
equilibrium).
"""

from __future__ import annotations

from .. import codec
from . import StageOutput, is_available, unavailable_output
from ._models import MODEL_MODULES, blade_and_aero, deg


class ResponseStage:
    name = "response"
    version = 1
    code_modules = ("pipeline.stages.response", "rotorcore.response", "rotorcore.linear", "rotorcore.equilibrium",
                    *MODEL_MODULES)
    units = {"psi": "rad", "tip_lag": "R, lead +", "tip_flap": "R, up +", "tip_torsion": "rad, nose-up +"}

    def available(self) -> bool:
        try:
            import rotorcore.response  # noqa: F401
        except ImportError:
            return False
        return True

    def compute(self, config, upstream) -> StageOutput:
        from rotorcore.equilibrium import Equilibrium
        from rotorcore.linear import LinearSystem
        from rotorcore.response import time_response

        if config["method"] != "direct":
            raise NotImplementedError(f"method={config['method']} is not available yet")
        if not is_available(upstream["linearize"]):
            return unavailable_output(upstream["linearize"].meta.get("reason", "no linear system"))
        blade, _ = blade_and_aero(config)
        lin = codec.to_dataclass(LinearSystem, upstream["linearize"])
        eq = codec.to_dataclass(Equilibrium, upstream["equilibrium"])
        n_steps = round(config["revolutions"] * 360.0 / config["dpsi_deg"])
        response = time_response(lin, eq, blade, deg(config["dpsi_deg"]), n_steps,
                                 perturbation=config["perturbation"])
        return codec.from_dataclass(response)


STAGE = ResponseStage()
