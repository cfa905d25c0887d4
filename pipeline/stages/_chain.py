"""The aeroelastic chain's shared builders: the blade model of a config subset, the panel aerodynamics of the
deflected blade, and the linear model (structure, load sensitivities, equilibrium panel system) <-> artifact.

Used by the equilibrium and linearize stages and everything downstream (``CHAIN_MODULES``); kept apart from
``_panel`` so that editing it does not recompute the geometry, influence, hover and basis stages.
"""

from __future__ import annotations

import functools
import json
from collections.abc import Mapping
from typing import Any

import numpy as np

from ..cache import canonical_json
from ._panel import PANEL_MODULES, panel_settings, system_arrays, system_from_arrays

CHAIN_MODULES = (*PANEL_MODULES, "pipeline.stages._chain", "rotorcore.aeroelastic3d", "rotorcore.mrom",
                 "rotorcore.coupled")


@functools.lru_cache(maxsize=16)
def _blade(physics_json: str):
    from rotorcore.params import RotorParameters
    from rotorcore.structure.beam import BladeModel

    physics = json.loads(physics_json)
    params = RotorParameters(**physics["rotor"])
    return params, BladeModel(params, **physics["structure"])


def blade_model(config: Mapping[str, Any]):
    """(RotorParameters, BladeModel) of a config subset with ``rotor`` and ``structure`` (memoised)."""
    return _blade(canonical_json({"rotor": config["rotor"], "structure": config["structure"]}))


def panel_aero(config: Mapping[str, Any], params, pitch: float, wake):
    from rotorcore.aero.panel_aero import PanelAerodynamics

    return PanelAerodynamics(params, panel_settings(config), pitch, wake)


# ------------------------------------------------------------------------------------------- linear model
LOAD_FIELDS = ("rhs_q", "rhs_y", "force_q", "force_y", "force_phi", "force_phi_rate")
#: optional load fields (absent from artifacts written before linearize version 3)
OPTIONAL_LOAD_FIELDS = ("strip_lift_phi", "strip_lift_phi_rate")


def linear_arrays(lin) -> dict[str, np.ndarray]:
    """Arrays of a rotorcore PanelLinearModel: structure M, C, K, q0; load sensitivities; equilibrium panel system."""
    out = {"M": lin.structure.M, "C": lin.structure.C, "K": lin.structure.K, "q0": lin.structure.q0,
           "pitch": np.asarray(lin.structure.pitch), "dpsi": np.asarray(lin.dpsi)}
    for name in LOAD_FIELDS:
        out[name] = getattr(lin.loads, name)
    for name in OPTIONAL_LOAD_FIELDS:
        if getattr(lin.loads, name, None) is not None:
            out[name] = getattr(lin.loads, name)
    out.update(system_arrays(lin.wake.panel, prefix="eq_"))
    return out


def linear_from_arrays(arrays: Mapping[str, np.ndarray], blade, phasing: str, blade_velocity: str = "all"):
    """Rebuild the PanelLinearModel (A11 factorised again, wake-only system and structural roots recomputed);
    ``blade_velocity`` only labels it (the stored sensitivities already hold the terms that were kept)."""
    import scipy.linalg as sla
    from rotorcore.aeroelastic3d import PanelLinearModel
    from rotorcore.coupled import PanelLoadLinearization
    from rotorcore.linear import LinearSystem
    from rotorcore.mrom import wake_only_system
    from rotorcore.stability import eigenanalysis

    structure = LinearSystem(M=np.array(arrays["M"]), C=np.array(arrays["C"]), K=np.array(arrays["K"]),
                             pitch=float(arrays["pitch"]), q0=np.array(arrays["q0"]))
    system = system_from_arrays(arrays, prefix="eq_")
    lu = sla.lu_factor(system.A11)
    loads = PanelLoadLinearization(**{name: np.array(arrays[name]) for name in LOAD_FIELDS},
                                   **{name: np.array(arrays[name]) for name in OPTIONAL_LOAD_FIELDS if name in arrays},
                                   a11_solve=lambda b: sla.lu_solve(lu, b))
    return PanelLinearModel(structure=structure, loads=loads, wake=wake_only_system(system),
                            dpsi=float(arrays["dpsi"]), structure_roots=eigenanalysis(structure, blade),
                            phasing=phasing, blade_velocity=blade_velocity)
