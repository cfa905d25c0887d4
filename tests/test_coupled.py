"""The coupled discrete aeroelastic system (THEORY.md §5.3) on a small synthetic panel system."""

import math

import numpy as np
import pytest

from rotorcore.aero.strip import ProfileDrag
from rotorcore.coupled import PanelLoadLinearization, assemble_coupled, continuous_roots
from rotorcore.equilibrium import solve_equilibrium
from rotorcore.linear import linearize
from rotorcore.mrom import DirectWake, ModalWake, wake_eigenbasis, wake_only_system
from rotorcore.params import RotorParameters
from rotorcore.structure.beam import BladeModel

import scipy.linalg as sla
from synthetic_panel import synthetic_panel


@pytest.fixture(scope="module")
def setup():
    params = RotorParameters(omega_v=1.2, omega_w=1.15, omega_phi=2.5)
    blade = BladeModel(params, n_lag=2, n_flap=2, n_torsion=1)
    eq = solve_equilibrium(blade, ProfileDrag(params), 0.0)
    structure = linearize(blade, ProfileDrag(params), eq)
    panel = synthetic_panel()
    wake = wake_only_system(panel)
    rng = np.random.default_rng(7)
    n, nb = blade.n_dof, panel.A11.shape[0]
    lu = sla.lu_factor(panel.A11)
    aero = PanelLoadLinearization(
        rhs_q=0.3 * rng.standard_normal((nb, n)), rhs_y=0.3 * rng.standard_normal((nb, n)),
        force_q=0.01 * rng.standard_normal((n, n)), force_y=0.01 * rng.standard_normal((n, n)),
        force_phi=0.01 * rng.standard_normal((n, nb)), force_phi_rate=0.01 * rng.standard_normal((n, nb)),
        a11_solve=lambda b: sla.lu_solve(lu, b))
    return blade, structure, wake, aero


def test_uncoupled_structural_multipliers_are_crank_nicolson_images(setup):
    blade, structure, wake, aero = setup
    h = math.radians(5)
    sys0 = assemble_coupled(structure, aero, DirectWake(wake).state_space(), h, coupling=0.0)
    z, _ = sys0.multipliers()
    s_struct = np.linalg.eigvals(structure.state_matrix())
    z_cn = (1 + s_struct * h / 2) / (1 - s_struct * h / 2)
    for zc in z_cn:
        assert np.min(np.abs(z - zc)) < 1e-10
    # and the remaining multipliers are those of the wake-only system
    t_eig = np.linalg.eigvals(wake.transition_matrix())
    for zt in t_eig:
        assert np.min(np.abs(z - zt)) < 1e-8


@pytest.mark.parametrize("dense", [True, False])
def test_march_equals_pencil_recursion(setup, dense):
    """Both march paths: dense blocks (the precomputed one-step matrix) and operators (step by step)."""
    blade, structure, wake, aero = setup
    h = math.radians(5)
    sys = assemble_coupled(structure, aero, DirectWake(wake).state_space(dense=dense), h)
    assert isinstance(sys.wake_A, np.ndarray) == dense
    left, right = assemble_coupled(structure, aero, DirectWake(wake).state_space(dense=True), h).pencil()
    rng = np.random.default_rng(3)
    x0 = rng.standard_normal(sys.n_wake_state)
    q0, y0 = rng.standard_normal(blade.n_dof), rng.standard_normal(blade.n_dof)
    q, y, x = sys.march(x0, q0, y0, 60)
    big = np.concatenate([x0, q0, y0])
    step = np.linalg.solve(left, right)
    for _ in range(60):
        big = step @ big
    scale = np.max(np.abs(big))
    assert np.max(np.abs(big[sys.n_wake_state:sys.n_wake_state + blade.n_dof] - q[-1])) < 1e-10 * scale
    assert np.max(np.abs(big[:sys.n_wake_state] - x)) < 1e-10 * scale


@pytest.mark.parametrize("static_correction", [True, False])
def test_mrom_with_all_modes_equals_direct(setup, static_correction):
    blade, structure, wake, aero = setup
    h = math.radians(5)
    direct = assemble_coupled(structure, aero, DirectWake(wake).state_space(), h)
    basis = wake_eigenbasis(wake, method="dense")
    modal = ModalWake(wake, basis, basis.n_available, static_correction=static_correction)
    reduced = assemble_coupled(structure, aero, modal.state_space(), h)
    zd = np.sort_complex(direct.multipliers()[0])
    zr = np.sort_complex(reduced.multipliers()[0])
    # structural roots: the ones nearest the CN images of the uncoupled roots
    s_struct = np.linalg.eigvals(structure.state_matrix())
    for zc in (1 + s_struct * h / 2) / (1 - s_struct * h / 2):
        a = zd[np.argmin(np.abs(zd - zc))]
        b = zr[np.argmin(np.abs(zr - a))]
        assert abs(a - b) < 1e-9
    # time histories from the same physical initial state (zero wake, perturbed structure)
    q0 = 0.01 * np.ones(blade.n_dof)
    qd, _, _ = direct.march(np.zeros(direct.n_wake_state), q0, 0 * q0, 200)
    # zero wake potential <-> modal state with X_r chat + D_w u_K = 0 (u = 0 at start is not implied by q0,
    # so start both from their states for Phi_w = 0 given u(q0))
    u0 = aero.a11_solve(aero.rhs_q @ q0)
    chat0 = modal.state_from_wake(np.zeros(wake.n_wake) - modal.feedthrough @ wake.kutta_input(u0))
    qr, _, _ = reduced.march(chat0, q0, 0 * q0, 200)
    assert np.max(np.abs(qr - qd)) < 1e-9 * np.max(np.abs(qd))


def test_continuous_roots():
    h = 0.1
    s = np.array([-0.1 + 1.0j, -0.01 + 2.0j])
    np.testing.assert_allclose(continuous_roots(np.exp(s * h), h), s, rtol=1e-13)


def test_schur_complement_roots_are_pencil_eigenvalues(setup):
    """Structural roots found by continuation on S(z) (wake eliminated exactly) are eigenvalues of the full
    pencil, for the direct wake (structured resolvent) and a modal wake (dense resolvent); S' matches a
    central difference."""
    from rotorcore.coupled import (dense_resolvent, schur_complement, shifted_wake_resolvent,
                                   track_structural_roots)
    from rotorcore.stability import eigenanalysis
    blade, structure, wake, aero = setup
    h = math.radians(5)
    roots0 = eigenanalysis(structure, blade)
    space = DirectWake(wake).state_space()
    res = shifted_wake_resolvent(wake)
    np.testing.assert_allclose(res(0.9 + 0.1j, np.eye(wake.n_wake)[:, :4]),
                               dense_resolvent(wake.transition_matrix())(0.9 + 0.1j, np.eye(wake.n_wake)[:, :4]),
                               atol=1e-12)
    system = assemble_coupled(structure, aero, space, h)
    z0 = 0.95 + 0.2j
    s, ds = schur_complement(system, res, z0, derivative=True)
    eps = 1e-6
    fd = (schur_complement(system, res, z0 + eps) - schur_complement(system, res, z0 - eps)) / (2 * eps)
    assert np.max(np.abs(fd - ds)) < 1e-7 * np.max(np.abs(ds))
    z_all = system.multipliers()[0]
    tracked = track_structural_roots(lambda a: assemble_coupled(structure, aero, space, h, coupling=a),
                                     lambda sys_: res, roots0, h)
    assert len(tracked) == len(roots0.s)
    for r in tracked:
        assert np.min(np.abs(z_all - r.z)) < 1e-9
    basis = wake_eigenbasis(wake, method="dense")
    modal = ModalWake(wake, basis, 10, static_correction=True).state_space()
    sys_m = assemble_coupled(structure, aero, modal, h)
    tracked_m = track_structural_roots(lambda a: assemble_coupled(structure, aero, modal, h, coupling=a),
                                       lambda sys_: dense_resolvent(modal.A), roots0, h)
    zm = sys_m.multipliers()[0]
    for r in tracked_m:
        assert np.min(np.abs(zm - r.z)) < 1e-9


def test_coupling_family_is_linear_in_the_coupling(setup):
    """The family's system at coupling a has the pencil of a build whose panel sensitivities are all scaled
    by a (its products are computed once, at coupling 1), for the operator (direct) and dense wake blocks;
    at a = 1 it is the plain build."""
    from dataclasses import replace

    from rotorcore.coupled import coupling_family
    blade, structure, wake, aero = setup
    h = math.radians(5)
    for dense in (False, True):
        space = DirectWake(wake).state_space(dense=dense)
        family = coupling_family(structure, aero, space, h)
        for a in (0.0, 0.3, 1.0):
            scaled = replace(aero, force_q=a * aero.force_q, force_y=a * aero.force_y,
                             force_phi=a * aero.force_phi, force_phi_rate=a * aero.force_phi_rate)
            ref = assemble_coupled(structure, scaled, DirectWake(wake).state_space(dense=True), h)
            got = family(a)
            for name in ("g_plus_ps", "g_minus_ps", "struct_left", "struct_right", "body_q", "wake_in_y"):
                np.testing.assert_allclose(getattr(got, name), getattr(ref, name), rtol=1e-12, atol=1e-14,
                                           err_msg=f"{name} at coupling {a} (dense={dense})")
        np.testing.assert_array_equal(family(1.0).g_plus_ps, assemble_coupled(structure, aero, space, h).g_plus_ps)


def test_root_subset_and_resolvent_memo(setup):
    """Following a subset of the structural roots gives the same roots as the full set; the direct resolvent
    (which keeps the solver of the last z) is right whatever the order of the z it is asked for."""
    from rotorcore.coupled import coupling_family, shifted_wake_resolvent, track_structural_roots
    from rotorcore.stability import eigenanalysis
    blade, structure, wake, aero = setup
    h = math.radians(5)
    roots0 = eigenanalysis(structure, blade)
    space = DirectWake(wake).state_space()
    res = shifted_wake_resolvent(wake)
    rhs = np.random.default_rng(3).standard_normal((wake.n_wake, 3))
    for z in (0.9 + 0.1j, 0.5 - 0.2j, 0.9 + 0.1j, 0.9 + 0.1j, 1.1):
        np.testing.assert_array_equal(res(z, rhs), wake.resolvent_solver(z)(rhs))
    family = coupling_family(structure, aero, space, h)
    full = track_structural_roots(family, lambda _s: res, roots0, h)
    subset = track_structural_roots(family, lambda _s: res, roots0, h, select=[3, 1])
    assert [(r.mode, r.order) for r in subset] == [(full[1].mode, full[1].order), (full[3].mode, full[3].order)]
    for got, ref in zip(subset, (full[1], full[3])):
        assert abs(got.z - ref.z) < 1e-12


def test_a_lost_root_raises_or_is_left_out_while_the_others_are_kept(setup, monkeypatch):
    """A root whose continuation fails (here: every refinement of the second root above coupling 0.5 fails)
    raises RuntimeError naming it; with ``lost`` it is left out and named, the others are the same roots as
    without the failure, and each coupling's system is built once for all roots."""
    from rotorcore import coupled
    from rotorcore.stability import eigenanalysis
    blade, structure, wake, aero = setup
    h = math.radians(5)
    roots0 = eigenanalysis(structure, blade)
    space = DirectWake(wake).state_space()
    res = coupled.shifted_wake_resolvent(wake)
    family = coupled.coupling_family(structure, aero, space, h)
    full = coupled.track_structural_roots(family, lambda _s: res, roots0, h)

    built, coupling_of = [], {}

    def build(a):
        system = family(a)
        built.append(a)
        coupling_of[id(system)] = a
        return system

    images = (1 + roots0.s * h / 2) / (1 - roots0.s * h / 2)
    target, following = 1, [None]
    refine = coupled.refine_root

    def failing_refine(system, resolvent, z0, tol=1e-12):
        a = coupling_of[id(system)]
        if a == 0.0:
            following[0] = int(np.argmin(np.abs(images - z0)))
        if following[0] == target and a > 0.5:
            raise RuntimeError("no convergence")
        return refine(system, resolvent, z0, tol)

    monkeypatch.setattr(coupled, "refine_root", failing_refine)
    name = f"lost the {roots0.mode[target]} #{roots0.order[target]} root at coupling 0.5000"
    with pytest.raises(RuntimeError, match=name):
        coupled.track_structural_roots(build, lambda _s: res, roots0, h)
    built.clear()
    lost = []
    kept = coupled.track_structural_roots(build, lambda _s: res, roots0, h, lost=lost)
    assert lost == [(str(roots0.mode[target]), int(roots0.order[target]), name)]
    others = [r for i, r in enumerate(full) if i != target]
    assert [(r.mode, r.order) for r in kept] == [(r.mode, r.order) for r in others]
    for got, ref in zip(kept, others):
        assert abs(got.z - ref.z) < 1e-12
    assert len(built) == len(set(built))


def test_root_energy_fractions_of_the_coupled_roots_use_the_strip_models_measure(setup):
    """With the aerodynamic coupling off, the coupled discrete-time roots are the Crank-Nicolson images of the
    structure's, with the same mode shapes: their kinetic-energy shares (``root_energy_fractions``, from the
    displacement part of the coupled eigenvector) equal ``eigenanalysis``'s ``energy_fractions``.  With the
    coupling on they move, and every row still sums to 1."""
    from types import SimpleNamespace

    from rotorcore.aeroelastic3d import root_energy_fractions
    from rotorcore.coupled import coupling_family, shifted_wake_resolvent, track_structural_roots
    from rotorcore.stability import eigenanalysis
    blade, structure, wake, aero = setup
    h = math.radians(5)
    roots0 = eigenanalysis(structure, blade)
    space = DirectWake(wake).state_space()
    res = shifted_wake_resolvent(wake)
    family = coupling_family(structure, aero, space, h)
    lin = SimpleNamespace(structure=structure)
    uncoupled = track_structural_roots(lambda _a: family(0.0), lambda _s: res, roots0, h)
    np.testing.assert_allclose(root_energy_fractions(lin, blade, uncoupled), roots0.energy_fractions,
                               rtol=0, atol=1e-10)
    coupled = root_energy_fractions(lin, blade, track_structural_roots(family, lambda _s: res, roots0, h))
    np.testing.assert_allclose(coupled.sum(axis=1), 1.0, rtol=0, atol=1e-12)
    assert np.all(coupled >= 0) and np.max(np.abs(coupled - roots0.energy_fractions)) > 1e-3
    assert root_energy_fractions(lin, blade, []).shape == (0, 3)
