"""Stage ``response``: time march of the perturbation equations from q_hat(0) = perturbation * q0.

Config subset: rotor, structure, aero, method, n_modes, dpsi_deg [deg], revolutions, perturbation.
Upstream: ``linearize`` and ``equilibrium`` (and for method root_matched the ``eigen`` stage of the same point,
whose stored reduced wake it marches). Datasets: the fields of ``rotorcore.response.TimeResponse``
(psi [rad], tip_lag and tip_flap [R, lead/up +], tip_torsion [rad, nose-up +], perturbations about the
equilibrium).
"""

from __future__ import annotations

import time

from .. import codec
from . import StageOutput, importable, is_available, unavailable_output
from ._models import MODEL_MODULES, blade_and_aero, deg, strip_modules
from ._chain import CHAIN_MODULES
from ._wakes import (BASIS_MODULES, ROOT_MATCHED_ARRAYS, basis_from_arrays, stored_linear_model,
                     stored_root_matched_space, wake_space)


class ResponseStage:
    name = "response"
    version = 2
    code_modules = ("pipeline.stages.response", "rotorcore.response", "rotorcore.linear", "rotorcore.equilibrium",
                    *MODEL_MODULES, *CHAIN_MODULES, *BASIS_MODULES)
    code_modules_by_model = strip_modules("pipeline.stages.response", "rotorcore.response", "rotorcore.linear",
                                          "rotorcore.equilibrium")
    units = {"psi": "rad", "tip_lag": "R, lead +", "tip_flap": "R, up +", "tip_torsion": "rad, nose-up +"}

    def available(self) -> bool:
        return importable("rotorcore.response")

    def compute(self, config, upstream) -> StageOutput:
        from rotorcore.equilibrium import Equilibrium
        from rotorcore.linear import LinearSystem
        from rotorcore.response import time_response

        if not is_available(upstream["linearize"]):
            return unavailable_output(upstream["linearize"].meta.get("reason", "no linear system"))
        if config["aero"]["model"] == "panel3d":
            return self._panel(config, upstream)
        if config["method"] != "direct":
            raise NotImplementedError(f"method={config['method']} needs aero=panel3d")
        blade, _ = blade_and_aero(config)
        lin = codec.to_dataclass(LinearSystem, upstream["linearize"])
        eq = codec.to_dataclass(Equilibrium, upstream["equilibrium"])
        n_steps = round(config["revolutions"] * 360.0 / config["dpsi_deg"])
        response = time_response(lin, eq, blade, deg(config["dpsi_deg"]), n_steps,
                                 perturbation=config["perturbation"])
        return codec.from_dataclass(response)

    @staticmethod
    def _panel(config, upstream) -> StageOutput:
        """``rotorcore.aeroelastic3d.panel_time_response`` with the direct or MROM wake; the time step is the
        wake shedding step of the linear model (solver.dpsi_deg)."""
        from rotorcore.aeroelastic3d import panel_time_response
        from rotorcore.equilibrium import Equilibrium

        blade, lin = stored_linear_model(config, upstream["linearize"])
        eq = codec.to_dataclass(Equilibrium, upstream["equilibrium"])
        n_steps = round(config["revolutions"] * 360.0 / config["dpsi_deg"])
        eigen = upstream.get("eigen")
        # the eigen stage's root-matched wake of this linear model (same projection, no second point iteration)
        stored = config["method"] == "root_matched" and eigen is not None and ROOT_MATCHED_ARRAYS[0] in eigen.arrays
        basis = (basis_from_arrays(upstream["mrom"].arrays, upstream["mrom"].meta.get("method", ""))
                 if config["method"] != "direct" and not stored else None)
        cpu0 = time.process_time()
        if stored:
            space = stored_root_matched_space(lin, eigen.arrays, config["static_correction"])
            wake_source = "eigen"
        else:
            wake_source = "built"
            space = wake_space(lin, config["method"], config["n_modes"], config["static_correction"], basis,
                               int(config["rotor"]["n_blades"]))
        cpu1 = time.process_time()
        response = panel_time_response(lin, blade, space, eq, n_steps, perturbation=config["perturbation"])
        cpu2 = time.process_time()
        # CPU seconds of the wake model set-up (MROM projection) and of the time march alone (paper Table 2)
        # wake_source: "eigen" when the reduced wake is the eigen stage's stored one, "built" when made here
        return codec.from_dataclass(response, {"n_wake_states": int(space.A.shape[0]), "wake_source": wake_source,
                                               "setup_cpu_s": cpu1 - cpu0, "march_cpu_s": cpu2 - cpu1})


STAGE = ResponseStage()
