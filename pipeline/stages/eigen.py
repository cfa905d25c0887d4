"""Stage ``eigen``: aeroelastic eigenvalues s (per rev) with mode family and damping ratio.

Config subset: rotor, structure, aero, method (direct | mrom | balanced), n_modes, static_correction (+ panel
settings with aero=panel3d). Upstream: ``linearize`` (and ``mrom``, the basis, for mrom and balanced).
Datasets: ``s`` complex [per rev (s/Omega)], ``order`` (1 = lowest root of its family), ``damping_ratio`` =
-Re s / |s|, ``energy_fractions`` (k, 3) the kinetic-energy share of the lag, flap and torsion coordinates in
each root's mode shape (``rotorcore.stability.energy_fractions``; version 3); the mode
families ("lag" | "flap" | "torsion" | "other") are in ``meta["mode"]``.

Strip model: the fields of ``rotorcore.stability.Roots``. Panel model: the structural roots of the coupled
discrete-time system (paper Eqs. 13-19) from ``rotorcore.aeroelastic3d.panel_roots``, labelled by
continuation from the structure alone (``StructuralRoot.mode``), with the multipliers ``z`` and the
iteration counts; the wake is direct (full) or the MROM on the leading n_modes of the rigid-geometry basis.
A root the continuation loses (a poor reduced wake on a coarse wake) is left out and named, with the
reason, in ``meta["lost_roots"]``; the run lists it and exits with status 3.  Method root_matched also
stores its reduced wake (``_wakes.ROOT_MATCHED_ARRAYS``), which the response stage reuses.
"""

from __future__ import annotations

from .. import codec
from . import StageOutput, importable, is_available, unavailable_output
from ._models import MODEL_MODULES, blade_and_aero, strip_modules
from ._chain import CHAIN_MODULES
from ._wakes import (BASIS_MODULES, basis_from_arrays, root_matched, root_matched_arrays, roots_output,
                     stored_linear_model, wake_space)


class EigenStage:
    name = "eigen"
    version = 3
    code_modules = ("pipeline.stages.eigen", "rotorcore.stability", "rotorcore.linear", *MODEL_MODULES,
                    *CHAIN_MODULES, *BASIS_MODULES)
    code_modules_by_model = strip_modules("pipeline.stages.eigen", "rotorcore.stability", "rotorcore.linear")
    units = {"s": "per rev (s/Omega)", "z": "per time step", "order": "-", "damping_ratio": "-",
             "iterations": "-", "energy_fractions": "- (lag, flap, torsion)"}

    def available(self) -> bool:
        return importable("rotorcore.stability")

    def compute(self, config, upstream) -> StageOutput:
        from rotorcore.linear import LinearSystem
        from rotorcore.stability import eigenanalysis

        if not is_available(upstream["linearize"]):
            return unavailable_output(upstream["linearize"].meta.get("reason", "no linear system"))
        if config["aero"]["model"] == "panel3d":
            from rotorcore.aeroelastic3d import panel_roots, root_energy_fractions

            blade, lin = stored_linear_model(config, upstream["linearize"])
            basis = (basis_from_arrays(upstream["mrom"].arrays, upstream["mrom"].meta.get("method", ""))
                     if config["method"] != "direct" else None)
            extra = {}
            if config["method"] == "root_matched":
                # the reduced wake is kept for the response stage (its point iteration is the costly part)
                rm = root_matched(lin, basis, config["n_modes"], config["static_correction"],
                                  int(config["rotor"]["n_blades"]))
                space, extra = rm.space, root_matched_arrays(rm)
            else:
                space = wake_space(lin, config["method"], config["n_modes"], config["static_correction"], basis,
                                   int(config["rotor"]["n_blades"]))
            roots, lost = _followed_roots(panel_roots, lin, blade, space)
            arrays, meta = roots_output(roots)
            arrays["energy_fractions"] = root_energy_fractions(lin, blade, roots)
            if lost:
                meta["lost_roots"] = lost
            return StageOutput(arrays={**arrays, **extra}, meta={**meta, "n_wake_states": int(space.A.shape[0])})
        if config["method"] != "direct":
            raise NotImplementedError(f"method={config['method']} needs aero=panel3d")
        blade, _ = blade_and_aero(config)
        lin = codec.to_dataclass(LinearSystem, upstream["linearize"])
        return codec.from_dataclass(eigenanalysis(lin, blade))


def _followed_roots(panel_roots, lin, blade, space):
    """Every structural root by continuation in the coupling; a root the continuation loses is left out and
    returned apart, as [{"mode", "order", "reason"}], while the others are kept (``panel_roots(..., lost=)``:
    one resolvent and one coupled family for all).  Raises RuntimeError when none is left."""
    missed = []
    roots = panel_roots(lin, blade, space, lost=missed)
    if not roots and missed:
        raise RuntimeError("; ".join(reason for _, _, reason in missed))
    return roots, [{"mode": mode, "order": order, "reason": reason} for mode, order, reason in missed]


STAGE = EigenStage()
