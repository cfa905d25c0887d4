"""Stage ``eigen``: aeroelastic eigenvalues s (per rev) with mode family and damping ratio.

Config subset: rotor, structure, aero, method (direct | mrom), n_modes, static_correction. Upstream:
``linearize`` (and ``mrom`` for method = mrom). Datasets: the fields of ``rotorcore.stability.Roots``
(s complex [per rev], order, damping_ratio = -Re s / |s|); the mode families are in the metadata.
"""

from __future__ import annotations

from .. import codec
from . import StageOutput, is_available, unavailable_output
from ._models import MODEL_MODULES, blade_and_aero


class EigenStage:
    name = "eigen"
    version = 1
    code_modules = ("pipeline.stages.eigen", "rotorcore.stability", "rotorcore.linear", *MODEL_MODULES)
    units = {"s": "per rev (s/Omega)", "order": "-", "damping_ratio": "-"}

    def available(self) -> bool:
        try:
            import rotorcore.stability  # noqa: F401
        except ImportError:
            return False
        return True

    def compute(self, config, upstream) -> StageOutput:
        from rotorcore.linear import LinearSystem
        from rotorcore.stability import eigenanalysis

        if config["method"] != "direct":
            raise NotImplementedError(f"method={config['method']} is not available yet")
        if not is_available(upstream["linearize"]):
            return unavailable_output(upstream["linearize"].meta.get("reason", "no linear system"))
        blade, _ = blade_and_aero(config)
        lin = codec.to_dataclass(LinearSystem, upstream["linearize"])
        return codec.from_dataclass(eigenanalysis(lin, blade))


STAGE = EigenStage()
