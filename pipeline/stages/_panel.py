"""Shared builders of the 3-D panel-model stages: settings, rigid-rotor parameters, artifacts <-> rotorcore objects.

Config subsets of the panel stages carry ``aero`` (n_chordwise, n_spanwise, root_cutout, airfoil), ``wake``
(``WAKE_FIELDS``) and ``dpsi_deg``; they map to
``rotorcore.aero.panel_aero.PanelSettings`` as

    n_chord = n_chordwise, n_span = n_spanwise, dpsi = radians(dpsi_deg), n_revolutions = revolutions,
    wake_model = kind, last_row_factor = 1 - last_row_decay, last_row_margin (null: no adaptation),
    blend_age = radians(near_wake_blend_deg),
    thickness_ratio = xx/100 of airfoil "naca00xx".

Stored arrays (all nondimensional: lengths / R, time psi = Omega t):

- wake: ``markers`` (n_blades, n_rows + 2, n_span + 1, 3), ``far_markers`` (optional), ``dpsi`` [rad]
- panel system (paper Eq. 1): ``A11`` (n_b, n_b), ``A12`` (n_b, n_wake), ``S`` (n_body, n_body) and the
  wake layout ``n_strips``, ``n_rows``, ``last_row_factor``
- wake eigenbasis (Eqs. 8-9): ``multipliers``, ``right``, ``left`` as ``*_real`` / ``*_imag``
"""

from __future__ import annotations

import functools
import json
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from ..cache import canonical_json

PANEL_MODULES = ("pipeline.stages._panel", "rotorcore.aero.panel_aero", "rotorcore.aero.bem",
                 "rotorcore.aero.wake", "rotorcore.aero.discrete", "rotorcore.aero.geometry",
                 "rotorcore.aero.kernels", "rotorcore.aero.loads")
CHAIN_MODULES = (*PANEL_MODULES, "rotorcore.aeroelastic3d", "rotorcore.mrom", "rotorcore.coupled")
#: what the stages that build a reduced wake from a stored basis also run
BASIS_MODULES = ("rotorcore.mrom_balanced",)

# the wake fields that PanelSettings reads
WAKE_FIELDS = ("kind", "revolutions", "near_wake_blend_deg", "last_row_decay", "last_row_margin",
               "free_wake_iterations", "free_wake_rollup_deg",
               "far_revolutions", "core_radius_over_chord", "relaxation", "prescribed_rollup")


def wake_subset(wake: Mapping[str, Any], kind: str | None = None) -> dict[str, Any]:
    out = {name: wake.get(name) for name in WAKE_FIELDS}
    if kind is not None:
        out["kind"] = kind
    return out


def thickness_ratio(airfoil: str | None) -> float:
    """t/c of a 4-digit symmetric NACA section name ("naca0012" -> 0.12)."""
    name = (airfoil or "naca0012").lower().replace(" ", "")
    if not (name.startswith("naca00") and len(name) == 8 and name[6:].isdigit()):
        raise ValueError(f"aero.airfoil: only symmetric 4-digit NACA 00xx sections are modelled, got {airfoil!r}")
    return int(name[6:]) / 100.0


def panel_settings(config: Mapping[str, Any]):
    """PanelSettings from a stage config subset holding ``aero``, ``wake`` and ``dpsi_deg``."""
    from rotorcore.aero.panel_aero import PanelSettings

    aero, wake = config["aero"], config["wake"]
    kw: dict[str, Any] = dict(n_chord=int(aero["n_chordwise"]), n_span=int(aero["n_spanwise"]),
                              root_cutout=float(aero["root_cutout"]), dpsi=math.radians(config["dpsi_deg"]),
                              wake_model=wake["kind"], thickness_ratio=thickness_ratio(aero.get("airfoil")))
    if wake.get("revolutions") is not None:
        kw["n_revolutions"] = float(wake["revolutions"])
    if wake.get("last_row_decay") is not None:
        kw["last_row_factor"] = 1.0 - float(wake["last_row_decay"])
    kw["last_row_margin"] = None if wake.get("last_row_margin") is None else float(wake["last_row_margin"])
    if wake.get("near_wake_blend_deg") is not None:
        kw["blend_age"] = math.radians(wake["near_wake_blend_deg"])
    rollup = wake.get("free_wake_rollup_deg")
    kw["free_wake_rollup"] = None if rollup is None else math.radians(float(rollup))
    if wake.get("free_wake_iterations") is not None:
        kw["free_wake_iterations"] = int(wake["free_wake_iterations"])
    for key, field, cast in (("far_revolutions", "far_revolutions", float),
                             ("core_radius_over_chord", "core_radius_over_chord", float),
                             ("relaxation", "free_wake_relaxation", float),
                             ("prescribed_rollup", "prescribed_rollup", bool)):
        if wake.get(key) is not None:
            kw[field] = cast(wake[key])
    return PanelSettings(**kw)


def rigid_rotor(rotor: Mapping[str, Any]):
    """RotorParameters of the rigid rotor: only chord_over_R and n_blades matter for its geometry and
    wake (solidity); the structural fields keep RotorParameters' defaults and are never read here."""
    from rotorcore.params import RotorParameters

    return RotorParameters(chord_over_R=float(rotor["chord_over_R"]), n_blades=int(rotor["n_blades"]))


def wake_arrays(wake) -> dict[str, np.ndarray]:
    out = {"markers": np.asarray(wake.markers), "dpsi": np.asarray(float(wake.dpsi))}
    far = getattr(wake, "far_markers", None)
    if far is not None:
        out["far_markers"] = np.asarray(far)
    return out


def wake_from_arrays(arrays: Mapping[str, np.ndarray]):
    from rotorcore.aero.wake import WakeGeometry

    kw = {"markers": np.array(arrays["markers"]), "dpsi": float(arrays["dpsi"])}
    if "far_markers" in arrays:
        kw["far_markers"] = np.array(arrays["far_markers"])
    return WakeGeometry(**kw)


def system_arrays(system, prefix: str = "") -> dict[str, np.ndarray]:
    return {f"{prefix}A11": system.A11, f"{prefix}A12": system.A12, f"{prefix}S": system.source_influence,
            f"{prefix}n_strips": np.asarray(system.layout.n_strips), f"{prefix}n_rows": np.asarray(system.layout.n_rows),
            f"{prefix}last_row_factor": np.asarray(system.layout.last_row_factor)}


def system_from_arrays(arrays: Mapping[str, np.ndarray], prefix: str = ""):
    from rotorcore.aero.discrete import DiscretePanelSystem, WakeLayout

    layout = WakeLayout(n_strips=int(arrays[f"{prefix}n_strips"]), n_rows=int(arrays[f"{prefix}n_rows"]),
                        last_row_factor=float(arrays[f"{prefix}last_row_factor"]))
    return DiscretePanelSystem(A11=np.array(arrays[f"{prefix}A11"]), A12=np.array(arrays[f"{prefix}A12"]),
                               source_influence=np.array(arrays[f"{prefix}S"]), layout=layout)


def complex_arrays(name: str, value: np.ndarray) -> dict[str, np.ndarray]:
    value = np.asarray(value, dtype=complex)
    return {f"{name}_real": value.real.copy(), f"{name}_imag": value.imag.copy()}


def complex_from(arrays: Mapping[str, np.ndarray], name: str) -> np.ndarray:
    return np.asarray(arrays[f"{name}_real"]) + 1j * np.asarray(arrays[f"{name}_imag"])


def basis_from_arrays(arrays: Mapping[str, np.ndarray], method: str):
    """The stored wake basis: a BalancedBasis (method "balanced") or a WakeEigenbasis."""
    from rotorcore.mrom import WakeEigenbasis

    if method == "balanced":
        from rotorcore.mrom_balanced import BalancedBasis

        return BalancedBasis(right=np.array(arrays["right"]), left=np.array(arrays["left"]),
                             hankel=np.array(arrays["hankel"]), transition=np.array(arrays["transition"]))

    return WakeEigenbasis(multipliers=complex_from(arrays, "multipliers"), right=complex_from(arrays, "right"),
                          left=complex_from(arrays, "left"), method=method)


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


def linear_from_arrays(arrays: Mapping[str, np.ndarray], blade, phasing: str):
    """Rebuild the PanelLinearModel (A11 factorised again, wake-only system and structural roots recomputed)."""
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
                            phasing=phasing)


def wake_space(lin, method: str, n_modes: int, static_correction: bool, basis=None, n_blades: int = 1):
    """The wake block of the coupled system: direct, or reduced on ``basis`` (the mrom stage's artifact).
    method "root_matched": n_modes balanced directions of ``basis`` plus interpolation at every structural root
    of this linear model (``rotorcore.aeroelastic3d.root_matched_wake``; n_blades for the phasing subspace);
    raises RuntimeError if its point iteration does not converge."""
    from rotorcore.aeroelastic3d import direct_wake_space, modal_wake_space, root_matched_wake

    if method == "direct":
        return direct_wake_space(lin)
    if basis is None:
        raise ValueError(f"method {method!r} needs a wake basis from the mrom stage")
    if method == "root_matched":
        rm = root_matched_wake(lin, basis, int(n_modes), n_blades=int(n_blades),
                               static_correction=bool(static_correction))
        if not rm.converged:
            raise RuntimeError(f"root_matched wake: the interpolation points did not settle in {rm.iterations} "
                               f"iterations (last change {rm.changes[-1]:.1e}); use method balanced or mrom here")
        return rm.space
    return modal_wake_space(lin, basis, int(n_modes), static_correction=bool(static_correction))


def roots_output(roots) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """Eigen-stage arrays/meta from a list of StructuralRoot: s [per rev], z, order, damping_ratio, mode labels."""
    s = np.array([r.s for r in roots], dtype=complex)
    arrays = {"s": s, "z": np.array([r.z for r in roots], dtype=complex),
              "order": np.array([int(r.order) for r in roots], dtype=int),
              "damping_ratio": -s.real / np.maximum(np.abs(s), 1e-300),
              "iterations": np.array([int(r.iterations) for r in roots], dtype=int)}
    return arrays, {"mode": [str(r.mode) for r in roots]}


def equilibrium_chain(config: Mapping[str, Any], pitch_deg: float, basis_n_modes: int | None = None,
                      basis_kind: str = "mrom"):
    """Everything from the rigid hover wake to the linear model at one pitch, in one process (used by the
    flutter search between grid points). Returns (blade, lin, basis or None); raises EquilibriumError.
    basis_kind : "mrom" (eigenbasis, the mrom stage's "auto"), "balanced" or "root_matched" (the balanced basis,
    as the mrom stage builds it)."""
    from rotorcore.aero.panel_aero import hover_wake
    from rotorcore.aeroelastic3d import linearize_panel, solve_panel_equilibrium

    pitch = math.radians(pitch_deg)
    params, blade = blade_model(config)
    settings = panel_settings(config)
    hw = hover_wake(rigid_rotor(config["rotor"]), settings, pitch)
    aero = panel_aero(config, params, pitch, hw.model.wake)
    peq = solve_panel_equilibrium(blade, aero)
    lin = linearize_panel(blade, aero, peq, phasing=config.get("phasing", "collective"))
    basis = rigid_basis(config, hw, basis_n_modes, basis_kind) if basis_n_modes else None
    return blade, lin, basis


def rigid_basis(config: Mapping[str, Any], hover, n_modes: int, basis_kind: str = "mrom"):
    """The reduced-wake basis of the rigid-blade hover wake ``hover`` (``bem.HoverSolution``), as the ``mrom``
    stage builds it: basis_kind "mrom" (eigenbasis, "auto"), "balanced" or "root_matched" (the balanced basis)."""
    from rotorcore.aero.panel_aero import dynamic_system
    from rotorcore.mrom import wake_only_system

    wake = wake_only_system(dynamic_system(hover.model.system, panel_settings(config)))
    return build_basis(wake, "balanced" if basis_kind in ("balanced", "root_matched") else "auto", int(n_modes),
                       int(config["rotor"]["n_blades"]), config.get("phasing", "collective"))


def build_basis(wake, method: str, n_modes: int, n_blades: int, phasing: str):
    """The reduced-wake basis the ``mrom`` stage stores: method "balanced" (rotorcore.mrom_balanced, on the
    blade-phasing subspace) or an eigenbasis method of ``rotorcore.mrom.wake_eigenbasis`` ("auto", ...)."""
    if method == "balanced":
        from rotorcore.mrom_balanced import balanced_basis

        return balanced_basis(wake, n_modes, n_blades=n_blades, phasing=phasing)
    from rotorcore.mrom import wake_eigenbasis

    return wake_eigenbasis(wake, n_modes=n_modes, method=method)
