"""Stage ``band_basis``: the band-limited balanced wake basis of one equilibrium (method ``band_balanced``).

Unlike the ``mrom`` stage's bases (of the rigid blade's hover wake), this one is built on the equilibrium's
linear model: balanced truncation between the blade's Kutta inputs and its generalised aerodynamic forces,
with gramians limited to the band 0..band_per_rev per rev (``rotorcore.mrom_band.band_balanced_basis``).
One task per linearisation serves every state count of the sweep and both the eigen and response stages.

Config subset: rotor, structure, aero, panel settings, phasing, pitch_deg, n_modes (the largest of the sweep),
band_per_rev [per rev], band_nodes. Upstream: ``linearize``.
Datasets: ``right``, ``left`` (n_wake, k) real with left^T right = I, ``hankel`` (the band-limited Hankel
singular values), ``transition`` (k, k) = left^T T right; ``reduced_radius`` (k,): max |z| of the reduced
transition with the leading 1..k directions.
"""

from __future__ import annotations

import numpy as np

from . import StageOutput, importable, is_available, unavailable_output
from ._chain import CHAIN_MODULES
from ._wakes import BASIS_MODULES, stored_linear_model


class BandBasisStage:
    name = "band_basis"
    version = 1
    code_modules = ("pipeline.stages.band_basis", *CHAIN_MODULES, *BASIS_MODULES)
    units = {"right": "-", "left": "-", "hankel": "generalised force per Kutta input", "transition": "-",
             "reduced_radius": "-"}

    def available(self) -> bool:
        return importable("rotorcore.mrom_band", "band_balanced_basis")

    def compute(self, config, upstream) -> StageOutput:
        from rotorcore.mrom_band import band_balanced_basis

        if not is_available(upstream["linearize"]):
            return unavailable_output(upstream["linearize"].meta.get("reason", "no linear system"))
        blade, lin = stored_linear_model(config, upstream["linearize"])
        basis = band_balanced_basis(lin, int(config["n_modes"]), float(config["band_per_rev"]),
                                    nodes=int(config["band_nodes"]), n_blades=int(config["rotor"]["n_blades"]))
        radius = np.array([basis.radius(k) for k in range(1, basis.n_available + 1)])
        return StageOutput(arrays={"right": basis.right, "left": basis.left, "hankel": basis.hankel,
                                   "transition": basis.transition, "reduced_radius": radius},
                           meta={"method": "band_balanced", "n_kept": int(basis.n_available),
                                 "band_per_rev": basis.band_per_rev, "nodes": basis.nodes,
                                 "max_reduced_radius": float(radius.max()) if radius.size else 0.0})


STAGE = BandBasisStage()
