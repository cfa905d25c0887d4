"""Reduced and direct wakes of the coupled blade, shared by the eigen, response, flutter and mrom_error stages:
a stored basis <-> rotorcore object, the wake block of a method (``wake_space``), the roots' artifact, and the
whole chain in one process (``equilibrium_chain``, the flutter search's).

``BASIS_MODULES`` is what these stages run on top of ``_chain.CHAIN_MODULES``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from ._chain import blade_model, linear_from_arrays, panel_aero
from ._eigenbasis import BASIS_BUILD_MODULES, stage_basis
from ._panel import complex_from, panel_settings, rigid_rotor

#: what the stages that build a reduced wake also run
BASIS_MODULES = ("pipeline.stages._wakes", "rotorcore.mrom_balanced", "rotorcore.mrom_band", *BASIS_BUILD_MODULES)


def stored_linear_model(config: Mapping[str, Any], linearize):
    """(blade, PanelLinearModel) of a stage downstream of ``linearize`` (its artifact), for config's rotor,
    structure and phasing."""
    _, blade = blade_model(config)
    return blade, linear_from_arrays(linearize.arrays, blade, config["phasing"],
                                     config.get("blade_velocity", "all"))


def basis_from_arrays(arrays: Mapping[str, np.ndarray], method: str):
    """The stored wake basis: a BalancedBasis (method "balanced"), a BandBalancedBasis ("band_balanced", the
    ``band_basis`` stage's) or a WakeEigenbasis."""
    from rotorcore.mrom import WakeEigenbasis

    if method == "band_balanced":
        from rotorcore.mrom_band import BandBalancedBasis

        radius = np.asarray(arrays["reduced_radius"], dtype=float)
        return BandBalancedBasis(right=np.array(arrays["right"]), left=np.array(arrays["left"]),
                                 hankel=np.array(arrays["hankel"]), transition=np.array(arrays["transition"]),
                                 reduced_radius={k + 1: float(r) for k, r in enumerate(radius)})

    if method == "balanced":
        from rotorcore.mrom_balanced import BalancedBasis

        return BalancedBasis(right=np.array(arrays["right"]), left=np.array(arrays["left"]),
                             hankel=np.array(arrays["hankel"]), transition=np.array(arrays["transition"]))

    return WakeEigenbasis(multipliers=complex_from(arrays, "multipliers"), right=complex_from(arrays, "right"),
                          left=complex_from(arrays, "left"), method=method)


def wake_space(lin, method: str, n_modes: int, static_correction: bool, basis=None, n_blades: int = 1):
    """The wake block of the coupled system: direct, or reduced on ``basis`` (the mrom or band_basis stage's).
    method "root_matched": n_modes directions of ``basis`` (band-balanced or balanced) plus interpolation at
    every structural root of this linear model (``rotorcore.aeroelastic3d.root_matched_wake``; n_blades for the
    phasing subspace);
    raises RuntimeError if its point iteration does not converge.  method "band_balanced": the leading n_modes
    of the ``band_basis`` stage's basis; raises RuntimeError if that reduced wake has a multiplier |z| >= 1
    (band-limited balancing does not guarantee stability)."""
    from rotorcore.aeroelastic3d import direct_wake_space, modal_wake_space

    if method == "direct":
        return direct_wake_space(lin)
    if basis is None:
        raise ValueError(f"method {method!r} needs a wake basis from the mrom stage")
    if method == "root_matched":
        return root_matched(lin, basis, n_modes, static_correction, n_blades).space
    if method == "band_balanced":
        radius = basis.radius(int(n_modes))
        if not radius < 1.0:
            raise RuntimeError(f"band_balanced wake with n_modes={n_modes}: a reduced multiplier has |z| = "
                               f"{radius:.6f} >= 1 (unstable reduced wake); change n_modes or mrom.band_per_rev")
    return modal_wake_space(lin, basis, int(n_modes), static_correction=bool(static_correction))


def root_matched(lin, basis, n_modes: int, static_correction: bool, n_blades: int = 1):
    """``rotorcore.aeroelastic3d.root_matched_wake`` on n_modes directions of ``basis``; raises RuntimeError if its
    point iteration does not converge."""
    from rotorcore.aeroelastic3d import root_matched_wake

    rm = root_matched_wake(lin, basis, int(n_modes), n_blades=int(n_blades),
                           static_correction=bool(static_correction))
    if not rm.converged:
        raise RuntimeError(f"root_matched wake: the interpolation points did not settle in {rm.iterations} "
                           f"iterations (last change {rm.changes[-1]:.1e}); try fewer n_modes than {int(n_modes)} "
                           f"(the interpolation directions grow nearly dependent on the balanced ones), or "
                           f"method balanced or mrom here")
    return rm


#: arrays of the eigen stage's artifact that hold a root-matched reduced wake (its whole projection basis)
ROOT_MATCHED_ARRAYS = ("wake_right", "wake_left", "wake_transition", "wake_points", "wake_n_balanced")


def root_matched_arrays(rm) -> dict[str, np.ndarray]:
    """The projection basis of a ``RootMatchedWake`` as eigen-stage arrays (``ROOT_MATCHED_ARRAYS``), so that
    the response stage rebuilds the same reduced wake without repeating the point iteration."""
    b = rm.basis
    return {"wake_right": np.asarray(b.right), "wake_left": np.asarray(b.left),
            "wake_transition": np.asarray(b.transition), "wake_points": np.asarray(b.points, dtype=complex),
            "wake_n_balanced": np.array(int(b.n_balanced))}


def stored_root_matched_space(lin, arrays: Mapping[str, np.ndarray], static_correction: bool):
    """The root-matched wake space of the eigen stage's artifact ``arrays`` on this linear model: the same
    projection (``modal_wake_space`` on the stored basis) that ``root_matched`` ends with."""
    from rotorcore.aeroelastic3d import modal_wake_space
    from rotorcore.mrom_interpolatory import ProjectedBasis

    basis = ProjectedBasis(right=np.array(arrays["wake_right"]), left=np.array(arrays["wake_left"]),
                           transition=np.array(arrays["wake_transition"]),
                           points=np.asarray(arrays["wake_points"], dtype=complex),
                           n_balanced=int(np.asarray(arrays["wake_n_balanced"])))
    return modal_wake_space(lin, basis, basis.n_available, static_correction=bool(static_correction))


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
    as the mrom stage builds it), or "band_balanced" (built on ``lin`` with config["band_per_rev"] and
    config["band_nodes"], as the band_basis stage does)."""
    from rotorcore.aero.panel_aero import hover_wake
    from rotorcore.aeroelastic3d import linearize_panel, solve_panel_equilibrium

    pitch = math.radians(pitch_deg)
    params, blade = blade_model(config)
    settings = panel_settings(config)
    hw = hover_wake(rigid_rotor(config["rotor"]), settings, pitch)
    aero = panel_aero(config, params, pitch, hw.model.wake)
    peq = solve_panel_equilibrium(blade, aero)
    lin = linearize_panel(blade, aero, peq, phasing=config.get("phasing", "collective"),
                          blade_velocity=config.get("blade_velocity", "all"))
    if not basis_n_modes:
        return blade, lin, None
    if basis_kind == "band_balanced":
        from rotorcore.mrom_band import band_balanced_basis

        return blade, lin, band_balanced_basis(lin, int(basis_n_modes), float(config["band_per_rev"]),
                                               nodes=int(config["band_nodes"]),
                                               n_blades=int(config["rotor"]["n_blades"]))
    return blade, lin, rigid_basis(config, hw, basis_n_modes, basis_kind)


def rigid_basis(config: Mapping[str, Any], hover, n_modes: int, basis_kind: str = "mrom"):
    """The reduced-wake basis of the rigid-blade hover wake ``hover`` (``bem.HoverSolution``), as the ``mrom``
    stage builds it: basis_kind "mrom" (eigenbasis, "auto"), "balanced" or "root_matched" (the balanced basis)."""
    from rotorcore.aero.panel_aero import dynamic_system
    from rotorcore.mrom import wake_only_system

    wake = wake_only_system(dynamic_system(hover.model.system, panel_settings(config)))
    return stage_basis(wake, "balanced" if basis_kind in ("balanced", "root_matched") else "auto", int(n_modes),
                       int(config["rotor"]["n_blades"]), config.get("phasing", "collective"))
