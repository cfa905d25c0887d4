"""The 3-D aeroelastic chain: panel equilibrium, linearisation, structural roots and time response,
with the wake direct (full) or reduced (MROM), paper §3-5 and THEORY.md §4.5-5.3.

    aero = PanelAerodynamics(params, settings, pitch, hover_wake(params, settings, pitch).model.wake)
    peq  = solve_panel_equilibrium(blade, aero)                       # outer load / geometry loop
    lin  = linearize_panel(blade, aero, peq)                          # M, C, K + panel sensitivities
    lin  = linearize_panel(blade, aero, peq, blade_velocity="none")   # the paper's Eqs. 10, 13, 14 literally
    space = direct_wake_space(lin)  or  modal_wake_space(lin, basis, n_modes, static_correction)
    roots = panel_roots(lin, blade, space)                            # labelled structural roots, per rev
    resp  = panel_time_response(lin, blade, space, peq.equilibrium, n_steps)
    rm    = root_matched_wake(lin, balanced_basis, n_balanced)        # reduced wake exact at the roots

The MROM basis may come from another geometry (the rigid blade at this pitch, so that it is shared by all
omega_v): the deformed-geometry transition T is projected onto it, Z = Y^T T X, which equals the direct
model when every mode is kept.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp

from .aero.panel_aero import PanelAerodynamics, SteadyPanelLoads, dynamic_system
from .aero.strip import ProfileDrag
from .coupled import (PanelLoadLinearization, StructuralRoot, assemble_coupled, coupling_family,
                      dense_resolvent, shifted_wake_resolvent, track_structural_roots)
from .equilibrium import Equilibrium, LoadIteration, solve_equilibrium, solve_loads_equilibrium
from .linear import LinearSystem, linearize
from .aero.strip import StripTheory
from .mrom import DirectWake, WakeEigenbasis, WakeOnlySystem, WakeStateSpace, wake_only_system
from .response import TimeResponse
from .stability import eigenanalysis, energy_fractions

#: which blade-velocity terms of the panel perturbation model ``linearize_panel`` keeps (THEORY.md §4.5-4.6):
#: "all" (the default, the physics), "source" (E3 q' in the source strengths only: the paper's Eq. 13 has
#: no F_A4 q'), "bernoulli" (F_A4 q' in the pressure only: the paper's Eqs. 10 and 14 have no E3 q'), "none"
#: (the paper's Eqs. 10, 13 and 14 as printed).  An ablation, to measure what the paper's equations would
#: give; only "all" is physically consistent (the 2-D strip theory keeps both effects).
BLADE_VELOCITY_TERMS = ("all", "source", "bernoulli", "none")


@dataclass(frozen=True)
class PanelEquilibrium:
    """Equilibrium with 3-D panel loads (+ profile drag): the state, the final panel solution, convergence."""

    equilibrium: Equilibrium
    loads: SteadyPanelLoads
    iteration: LoadIteration


def solve_panel_equilibrium(blade, aero: PanelAerodynamics, initial: np.ndarray | None = None,
                            tol: float = 1e-6, max_outer: int = 60) -> PanelEquilibrium:
    """Newton on the structure inside the outer loop that updates the blade geometry and panel matrices.

    Starts from the 2-D strip-theory equilibrium unless ``initial`` is given.  Raises EquilibriumError.
    """
    if initial is None:
        initial = solve_equilibrium(blade, StripTheory(blade.params), aero.pitch).q
    drag = ProfileDrag(blade.params)
    last = {}

    def load_fn(q):
        r = aero.steady_loads(blade, q)
        last["loads"] = r
        return r.generalized_forces, r.thrust_coefficient

    eq, hist = solve_loads_equilibrium(blade, load_fn, drag, aero.pitch, initial=initial, tol=tol,
                                       max_outer=max_outer)
    loads = last["loads"]
    if np.max(np.abs(eq.q - initial)) > 0 or "loads" not in last:
        loads = aero.steady_loads(blade, eq.q)
    return PanelEquilibrium(equilibrium=eq, loads=loads, iteration=hist)


@dataclass(frozen=True)
class PanelLinearModel:
    """Everything the perturbation analysis needs about one equilibrium.

    structure : LinearSystem of the blade with profile drag (strip term), about q0
    loads : PanelLoadLinearization (frozen equilibrium influence matrices)
    wake : WakeOnlySystem of the equilibrium geometry
    dpsi : time step = wake shedding step [rad]
    structure_roots : labelled roots of ``structure`` alone (the continuation start)
    phasing : blade phasing of the perturbation ("collective" or "differential")
    blade_velocity : the blade-velocity terms ``loads`` keeps (``BLADE_VELOCITY_TERMS``; "all" by default)
    """

    structure: LinearSystem
    loads: PanelLoadLinearization
    wake: WakeOnlySystem
    dpsi: float
    structure_roots: object
    phasing: str
    blade_velocity: str = "all"


def linearize_panel(blade, aero: PanelAerodynamics, peq: PanelEquilibrium, phasing: str = "collective",
                    blade_velocity: str = "all") -> PanelLinearModel:
    """The perturbation model about ``peq``: structure with profile drag (strip term, always with its velocity
    derivatives) and the panel-load sensitivities on the frozen equilibrium matrices.

    blade_velocity : which blade-velocity terms of the panel loads to keep, one of ``BLADE_VELOCITY_TERMS``:
        "all" keeps E3 q' (sources, rhs_y) and F_A4 q' (Bernoulli, force_y); "source" drops force_y;
        "bernoulli" drops rhs_y; "none" drops both (the paper's equations as printed).
    """
    if blade_velocity not in BLADE_VELOCITY_TERMS:
        raise ValueError(f"blade_velocity must be one of {', '.join(BLADE_VELOCITY_TERMS)}, got {blade_velocity!r}")
    eq = peq.equilibrium
    structure = linearize(blade, ProfileDrag(blade.params), eq)
    loads = aero.linearize(blade, eq.q, peq.loads.solution.mu_body, peq.loads.model, phasing=phasing)
    if blade_velocity in ("bernoulli", "none"):
        loads = replace(loads, rhs_y=np.zeros_like(loads.rhs_y))
    if blade_velocity in ("source", "none"):
        loads = replace(loads, force_y=np.zeros_like(loads.force_y))
    wake = wake_only_system(dynamic_system(peq.loads.model.system, aero.settings))
    return PanelLinearModel(structure=structure, loads=loads, wake=wake, dpsi=aero.settings.dpsi,
                            structure_roots=eigenanalysis(structure, blade), phasing=phasing,
                            blade_velocity=blade_velocity)


def direct_wake_space(lin: PanelLinearModel) -> WakeStateSpace:
    """The full wake as a state-space block (operators for large wakes)."""
    return DirectWake(lin.wake).state_space(dense=False)


def modal_wake_space(lin: PanelLinearModel, basis: WakeEigenbasis, n_modes: int,
                     static_correction: bool = True) -> WakeStateSpace:
    """MROM wake on the leading ``n_modes`` of ``basis`` (possibly of another geometry), projected onto
    this equilibrium's transition: Z = Y^T T X (THEORY.md §5.2; with correction Phi_w = H u + X c).

    State chat = c + Y^T H u (correction) or c:  chat^{n+1} = Z chat^n + B u_K^n,
    Phi_w = X chat + D u_K,  B = (I - Z) Y^T H_K, D = (I - X Y^T) H_K  (correction), B = Y^T P_K, D = 0 (none).
    """
    w = lin.wake
    x_r, y_r, z_diag = basis.real_form(n_modes)
    z = y_r.T @ w.apply(x_r)
    r = z.shape[0]
    if static_correction:
        h_k = w.static_solve(w.kutta_injection.toarray())            # (n_wake, n_kutta)
        y_h = y_r.T @ h_k
        b = (np.eye(r) - z) @ y_h
        d = h_k - x_r @ y_h
    else:
        b = np.asarray(y_r.T @ w.kutta_injection.toarray())
        d = np.zeros((w.n_wake, w.n_kutta))
    return WakeStateSpace(A=z, B=b, C_wake=x_r, D_wake=d, C_body=-w.body_from_wake(x_r),
                          D_body=-w.body_from_wake(d), kutta_index=w.kutta_index)


@dataclass(frozen=True)
class RootMatchedWake:
    """Result of ``root_matched_wake``: the reduced wake space and basis, the interpolation points (the reduced
    model's structural multipliers at the last iteration), the largest point change per iteration."""

    space: WakeStateSpace
    basis: object
    points: np.ndarray
    changes: tuple
    converged: bool

    @property
    def iterations(self) -> int:
        return len(self.changes)


def _kutta_input_maps(lin: PanelLinearModel) -> tuple[np.ndarray, np.ndarray]:
    """(U_q, U_y) (n_kutta, n_dof): the Kutta rows of A11^{-1} dw_b/dq and A11^{-1} dw_b/dq'."""
    k = lin.wake.kutta_index
    return lin.loads.a11_solve(lin.loads.rhs_q)[k], lin.loads.a11_solve(lin.loads.rhs_y)[k]


def _kutta_directions(lin: PanelLinearModel, vectors, maps=None) -> list[np.ndarray]:
    """Kutta-input direction b = U_q q + U_y y (n_kutta,) that the structural motion [q, y] imposes on the wake."""
    u_q, u_y = _kutta_input_maps(lin) if maps is None else maps
    n = lin.structure.n_dof
    return [u_q @ v[:n] + u_y @ v[n:] for v in vectors]


def root_matched_wake(lin: PanelLinearModel, balanced, n_balanced: int, *, n_blades: int = 1,
                      static_correction: bool = True, gramian=None, tol: float = 1e-7,
                      max_iterations: int = 30, memory: str = "derivative") -> RootMatchedWake:
    """Reduced wake on the first ``n_balanced`` directions of ``balanced`` (a ``BalancedBasis`` or anything with
    ``real_form``; 0 for none) plus tangential interpolation at every structural root, in the observability-gramian
    inner product (``rotorcore.mrom_interpolatory``).

    The points are found without the direct roots: start at the roots of the structure alone
    (``lin.structure_roots``, Crank-Nicolson images, y = s q), then repeat: interpolate at the current points,
    and move each point to the same-labelled structural root
    of the reduced coupled system, tracked from the structure alone exactly as ``panel_roots`` labels the
    direct model's roots (Newton from the previous point instead can settle on a nearby wake root of the
    coupled system: measured on flap 1 of a coarse 15 deg wake).  Stops when no point moves more than
    tol * max(1, |z|) (default 1e-7, about 1e-6 per rev in s at a 5 deg step; the changes level off at 1e-9 -
    1e-8 at the paper's panelling, the noise of the stacked, nearly dependent vectors).  At that fixed point
    every point is a root of the direct coupled system too (the reduced wake reproduces the direct one at it);
    ``converged`` is False if ``max_iterations`` ran out.
    memory : "derivative" (default) also matches the z-derivative of the wake response at each point (4 states
        per root; the basis then depends only on the final points), "previous" keeps the previous iteration's
        vectors instead (2-4 states per root, depending on the iteration history).  Both converge
        superlinearly (with the current vectors alone it is linear, 0.4 per step on torsion 1).  Measured on
        the time_response rotor (benchmarks/root_matched_wake.py), 10-rev tip-history error, worst component,
        11 / 13 deg: derivative with 4 / 10 / 20 balanced directions 2.4 / 1.5 / 0.9 % and 2.4 / 0.7 / 0.1 %
        (48 / 54 / 64 states); previous 7.6 / 1.7 / 2.2 % and 8.4 / 1.9 / 0.4 % (28 / 34 / 44-46 states).
        On the band-limited balanced basis of the equilibrium (``rotorcore.mrom_band``, band 4 per rev) instead
        of the rigid geometry's balanced one: 1.8 / 0.17 / 0.08 % and 0.28 / 0.15 / 0.07 % (same states).
    n_blades : blades of the rotor, for the blade-phasing restriction of the gramian (``lin.phasing``).
    """
    from .mrom_interpolatory import gramian_projection, interpolation_vectors, observability_gramian

    w, h = lin.wake, lin.dpsi
    if gramian is None:
        gramian = observability_gramian(w, n_blades=n_blades, phasing=lin.phasing)
    static = w.static_solve(w.kutta_injection.toarray()) if static_correction else None
    maps = _kutta_input_maps(lin)
    base = balanced.real_form(n_balanced)[0] if n_balanced > 0 else np.zeros((w.n_wake, 0))
    sr = lin.structure_roots
    s0 = np.asarray(sr.s, dtype=complex)
    points = (1 + s0 * h / 2) / (1 - s0 * h / 2)
    s_cn = 2 * (points - 1) / (h * (points + 1))
    vectors = [np.r_[sr.vectors[:, i], s_cn[i] * sr.vectors[:, i]] for i in range(s0.size)]
    if memory not in ("previous", "derivative"):
        raise ValueError(f"memory must be 'previous' or 'derivative', got {memory!r}")
    hermite = memory == "derivative"
    previous = np.zeros((w.n_wake, 0))
    changes = []
    converged = False
    for _ in range(max_iterations):
        current = interpolation_vectors(w, points, _kutta_directions(lin, vectors, maps), static, derivative=hermite)
        basis = gramian_projection(w, np.hstack([base, previous, current]), gramian, points=points,
                                   n_balanced=base.shape[1])
        space = modal_wake_space(lin, basis, basis.n_available, static_correction=static_correction)
        moved = panel_roots(lin, None, space)
        new_points = np.array([m.z for m in moved], dtype=complex)
        change = float(np.max(np.abs(new_points - points) / np.maximum(1.0, np.abs(points))))
        changes.append(change)
        previous = np.zeros((w.n_wake, 0)) if hermite else current
        points, vectors = new_points, [m.vector for m in moved]
        if change < tol:
            converged = True
            break
    current = interpolation_vectors(w, points, _kutta_directions(lin, vectors, maps), static, derivative=hermite)
    basis = gramian_projection(w, np.hstack([base, previous, current]), gramian, points=points,
                               n_balanced=base.shape[1])
    space = modal_wake_space(lin, basis, basis.n_available, static_correction=static_correction)
    return RootMatchedWake(space=space, basis=basis, points=points, changes=tuple(changes), converged=converged)


def _is_direct(space: WakeStateSpace) -> bool:
    """The direct wake's output map is the (sparse) identity; a modal one is the dense X_r, whatever its size."""
    return sp.issparse(space.C_wake)


def _resolvent(lin, space):
    if _is_direct(space):
        return shifted_wake_resolvent(lin.wake)
    return dense_resolvent(space.A)


def panel_roots(lin: PanelLinearModel, blade, space: WakeStateSpace, coupling_steps: int = 10,
                roots=None, lost: list | None = None) -> list[StructuralRoot]:
    """Structural roots of the coupled system, labelled by continuation from the structure alone
    (coupling 0 -> 1, ``coupled.track_structural_roots``); s per rev.
    roots : (mode, order) pairs to compute, e.g. [("lag", 1)] (default: every structural root).  Each root
    is followed on its own, so a subset gives the same values as the full set.  Raises ValueError for a pair
    the blade does not have.  A root the continuation loses raises RuntimeError, or with ``lost`` (a list) is
    left out and appended to it as (mode, order, message) while the others are kept
    (``coupled.track_structural_roots``)."""
    resolvent = _resolvent(lin, space)
    sr = lin.structure_roots
    select = None
    if roots is not None:
        have = [(str(m), int(o)) for m, o in zip(sr.mode, sr.order)]
        wanted = {(str(m), int(o)) for m, o in roots}
        missing = sorted(wanted - set(have))
        if missing:
            raise ValueError(f"no structural root {', '.join(f'{m} {o}' for m, o in missing)}; this blade has "
                             f"{', '.join(f'{m} {o}' for m, o in have)}")
        select = [i for i, pair in enumerate(have) if pair in wanted]
    return track_structural_roots(coupling_family(lin.structure, lin.loads, space, lin.dpsi),
                                  lambda _sys: resolvent, sr, lin.dpsi, n_steps=coupling_steps, select=select,
                                  lost=lost)


def root_energy_fractions(lin: PanelLinearModel, blade, roots) -> np.ndarray:
    """Kinetic-energy share (k, 3) of lag, flap and torsion in the displacement part of each coupled root's
    eigenvector (``StructuralRoot.vector[:n_dof]``), with the structure's mass matrix: the same measure as
    ``stability.Roots.energy_fractions`` of the strip model (``stability.energy_fractions``)."""
    n = blade.n_dof
    if not roots:
        return np.zeros((0, 3))
    vectors = np.array([np.asarray(r.vector)[:n] for r in roots]).T
    return energy_fractions(blade, lin.structure.M, vectors)


def panel_time_response(lin: PanelLinearModel, blade, space: WakeStateSpace, eq: Equilibrium, n_steps: int,
                        perturbation: float = 0.1) -> TimeResponse:
    """March the coupled system from q(0) = perturbation * q0, q'(0) = 0, with the wake state in steady
    equilibrium with the perturbed blade (Phi_w = H u(q(0)), THEORY.md ambiguity 19)."""
    system = assemble_coupled(lin.structure, lin.loads, space, lin.dpsi)
    q0 = perturbation * np.asarray(eq.q, dtype=float)
    y0 = np.zeros_like(q0)
    u0 = lin.loads.a11_solve(lin.loads.rhs_q @ q0)
    u_k = u0[space.kutta_index]
    if _is_direct(space):
        x0 = lin.wake.static_solve(lin.wake.kutta_injection @ u_k)
    else:
        x0 = np.linalg.solve(np.eye(space.A.shape[0]) - space.A, space.B @ u_k)
    q, y, _ = system.march(x0, q0, y0, n_steps)
    lag, flap, tors = blade.tip_deflections(q)
    return TimeResponse(psi=lin.dpsi * np.arange(n_steps + 1), q=q, q_dot=y, tip_lag=lag, tip_flap=flap,
                        tip_torsion=tors)
