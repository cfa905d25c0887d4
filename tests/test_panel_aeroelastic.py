"""3-D panel loads on the elastic blade: generalised forces and their linearisation (OpenMDAO-style FD checks).

Coarse panels (16 x 6, 10 deg wake step, prescribed wake) keep it fast; the checks are of consistency, not of
discretisation accuracy.
"""

import math

import numpy as np
import pytest

from rotorcore.aero import bem, kernels, loads
from rotorcore.aero.strip import ProfileDrag
from rotorcore.equilibrium import solve_loads_equilibrium


@pytest.fixture(scope="module")
def case(coarse_flutter_case):
    return coarse_flutter_case(n_chord=16, dpsi_deg=10.0, pitch_deg=8.0)


def test_generalized_forces_are_the_virtual_work_of_the_panel_forces(case):
    params, blade, aero, q0 = case
    sl = aero.steady_loads(blade, q0)
    panels = sl.model.panels
    f = loads.panel_forces(panels.areas, panels.normals, sl.pressure)
    on0 = sl.model.surface.blade == 0
    x = panels.centroids[on0, 0]
    flap = params.density_ratio * blade.flap_modes.evaluate(x) @ f[on0, 2]
    lag = params.density_ratio * blade.lag_modes.evaluate(x) @ f[on0, 1]
    np.testing.assert_allclose(sl.generalized_forces[blade.flap_slice], flap, rtol=1e-10)
    np.testing.assert_allclose(sl.generalized_forces[blade.lag_slice], lag, rtol=1e-10)
    # the thrust of blade 0 is the flap virtual work of a unit vertical translation
    assert params.density_ratio * f[on0, 2].sum() == pytest.approx(
        params.density_ratio * np.pi * sl.thrust_coefficient / params.n_blades, rel=1e-10)


@pytest.fixture(scope="module")
def linearised(case):
    """Steady loads at q0, their linearisation, and the steady-wake system matrix A11 + (all rows = mu_K)."""
    params, blade, aero, q0 = case
    sl = aero.steady_loads(blade, q0)
    lin = aero.linearize(blade, q0, sl.solution.mu_body, sl.model)
    a_steady = sl.model.system.A11.copy()
    a_steady[:, sl.model.system.n_body:] += sl.model.kutta_sum
    return sl, lin, a_steady


def test_linearisation_matches_the_frozen_matrix_model(case, linearised):
    """F_q + F_Phi dPhi/dq (steady wake, frozen influence matrices) against central differences of the same
    frozen-matrix steady model: exact consistency of rhs_q, force_q and force_phi."""
    params, blade, aero, q0 = case
    sl, lin, a_steady = linearised
    sys0 = sl.model.system
    jac = lin.force_q + lin.force_phi @ np.linalg.solve(a_steady, lin.rhs_q)

    def frozen_loads(q):
        surf = aero.surface(blade, q)
        panels = kernels.panel_set(bem.oriented(surf.corners))
        vb, disp = aero._kinematics(blade, q, np.zeros(blade.n_dof), surf, panels)
        sigma = bem.source_strength(panels, vb)
        phi = np.linalg.solve(a_steady, sys0.body_rhs(sigma))
        p = loads.surface_pressure(surf, panels.centroids, panels.normals, phi[:sys0.n_body], vb)
        return aero._project(disp, panels, p, surf)

    h = 1e-5
    fd = np.column_stack([(frozen_loads(q0 + h * e) - frozen_loads(q0 - h * e)) / (2 * h)
                          for e in np.eye(blade.n_dof)])
    assert np.linalg.norm(jac - fd) < 1e-5 * np.linalg.norm(fd)

    # and the frozen-matrix model (paper §5) against re-assembling the panels at every deflection: the dominant
    # aerodynamic coupling, flap load per unit twist, agrees to < 1 % (asserted 2 %); what the frozen matrices
    # miss is the change of blade-wake distances with the deflection itself, mostly in the flap-flap and
    # lag-flap stiffness (flap-flap 0.0063 frozen vs 0.0157 re-assembled at this coarse 16 x 6, 10 deg case).
    # Whole-matrix difference measured: 5.8 % with the 2-revolution wake alone, 10.5 % with the 20-revolution
    # steady far wake; held below 15 % so that a larger drift shows up.
    full = np.column_stack([(aero.steady_loads(blade, q0 + h * e).generalized_forces
                             - aero.steady_loads(blade, q0 - h * e).generalized_forces) / (2 * h)
                            for e in np.eye(blade.n_dof)])
    flap, twist = blade.flap_slice, blade.torsion_slice
    np.testing.assert_allclose(jac[flap, twist], full[flap, twist], rtol=0.02)
    assert np.linalg.norm(jac - full) < 0.15 * np.linalg.norm(full)


def test_velocity_terms_are_linear_and_match_difference_quotients(case, linearised):
    params, blade, aero, q0 = case
    sl, lin, a_steady = linearised
    # flap rate lowers the angle of attack: negative flap damping force (positive damping), quasi-steady
    damping = lin.force_y + lin.force_phi @ np.linalg.solve(a_steady, lin.rhs_y)
    fl = blade.flap_slice
    assert np.all(np.diag(damping[fl, fl]) < 0)
    # the unsteady Bernoulli term: d Q / d mu_dot = rho R^2/m * A n . delta r on blade-0 strip panels
    k = int(np.flatnonzero((sl.model.surface.blade == 0) & (sl.model.surface.strip == 3))[5])
    disp = aero.modal_displacements(blade, q0, sl.model.surface, sl.model.panels.centroids)
    expected = params.density_ratio * sl.model.panels.areas[k] * disp[:, k] @ sl.model.panels.normals[k]
    np.testing.assert_allclose(lin.force_phi_rate[:, k], expected, rtol=1e-12)


def test_three_dimensional_equilibrium_converges(case):
    params, blade, aero, q0 = case

    def load_fn(q):
        r = aero.steady_loads(blade, q)
        return r.generalized_forces, r.thrust_coefficient

    eq, hist = solve_loads_equilibrium(blade, load_fn, ProfileDrag(params), aero.pitch, initial=q0, tol=1e-7)
    assert hist.step_norms[-1] < 1e-7 and len(hist.step_norms) < 20
    # at the converged state the structural residual balances panel loads + drag
    r = blade.structural_residual(aero.pitch, eq.q) - load_fn(eq.q)[0] \
        - ProfileDrag(params).generalized_forces(blade, aero.pitch, eq.q)
    assert np.max(np.abs(r)) < 1e-6
    assert eq.tip_flap > 0 and eq.tip_lag < 0 and eq.tip_torsion < 0


def test_mrom_with_every_mode_reproduces_direct_roots_and_response(case):
    """Full wake basis (of the rigid blade, projected on the deflected blade's T) = the direct model."""
    from rotorcore.aeroelastic3d import (direct_wake_space, linearize_panel, modal_wake_space, panel_roots,
                                         panel_time_response, solve_panel_equilibrium)
    from rotorcore.mrom import wake_eigenbasis, wake_only_system
    params, blade, aero, q0 = case
    peq = solve_panel_equilibrium(blade, aero, initial=q0)
    lin = linearize_panel(blade, aero, peq)
    rigid = bem.assemble_panel_system(aero.surface(blade, np.zeros(blade.n_dof)), aero.wake,
                                      last_row_factor=aero.settings.last_row_factor)
    basis = wake_eigenbasis(wake_only_system(rigid.system), method="dense")
    direct = panel_roots(lin, blade, direct_wake_space(lin), coupling_steps=5)
    for sc in (True, False):
        full = panel_roots(lin, blade, modal_wake_space(lin, basis, basis.n_available, static_correction=sc),
                           coupling_steps=5)
        for a, b in zip(direct, full):
            assert (a.mode, a.order) == (b.mode, b.order)
            assert abs(a.s - b.s) < 1e-6
    rd = panel_time_response(lin, blade, direct_wake_space(lin), peq.equilibrium, 72)
    rf = panel_time_response(lin, blade, modal_wake_space(lin, basis, basis.n_available), peq.equilibrium, 72)
    assert np.max(np.abs(rd.tip_flap - rf.tip_flap)) < 1e-6 * np.max(np.abs(rd.tip_flap))
    # the labels do not depend on the continuation path: twice the coupling steps, the same roots
    finer = panel_roots(lin, blade, direct_wake_space(lin), coupling_steps=10)
    assert [(r.mode, r.order) for r in finer] == [(r.mode, r.order) for r in direct]
    assert max(abs(a.s - b.s) for a, b in zip(finer, direct)) < 1e-9
    # the flutter search's subset: the same roots as the full set, in the blade's order; an unknown pair refused
    subset = panel_roots(lin, blade, direct_wake_space(lin), coupling_steps=5, roots=[("torsion", 1), ("lag", 1)])
    ref = [r for r in direct if (r.mode, r.order) in {("torsion", 1), ("lag", 1)}]
    assert [(r.mode, r.order) for r in subset] == [(r.mode, r.order) for r in ref] and len(ref) == 2
    assert max(abs(a.s - b.s) for a, b in zip(subset, ref)) < 1e-12
    with pytest.raises(ValueError, match="no structural root lagg 1"):
        panel_roots(lin, blade, direct_wake_space(lin), roots=[("lagg", 1)])


def test_time_response_agrees_with_the_tracked_roots(case):
    """The coupled march (direct wake) carries exactly the tracked structural roots: a matrix-pencil fit of
    the 10-revolution history (first revolution dropped, order 40 for the wake content) gives every
    structural root within 1 % in growth rate and frequency (measured: worst 0.8 %, torsion 1, the weakest
    component; lag 1 and flap 1 to 1e-4 or better)."""
    from rotorcore.aeroelastic3d import (direct_wake_space, linearize_panel, panel_roots, panel_time_response,
                                         solve_panel_equilibrium)
    from rotorcore.modal_fit import fit_exponentials
    params, blade, aero, q0 = case
    peq = solve_panel_equilibrium(blade, aero, initial=q0)
    lin = linearize_panel(blade, aero, peq)
    space = direct_wake_space(lin)
    roots = panel_roots(lin, blade, space, coupling_steps=5)
    steps_per_rev = round(2 * math.pi / lin.dpsi)
    resp = panel_time_response(lin, blade, space, peq.equilibrium, 10 * steps_per_rev)
    fit = fit_exponentials(resp.q[steps_per_rev:], lin.dpsi, order=40)
    assert fit.residual < 1e-5
    for root in roots:
        s = fit.s[fit.nearest(root.s)]
        assert abs(s.imag - root.s.imag) < 0.01 * abs(root.s.imag), (root.mode, root.order, s, root.s)
        assert abs(s.real - root.s.real) < 0.01 * abs(root.s.real), (root.mode, root.order, s, root.s)


def test_sectional_lift_sensitivities(case, linearised):
    """strip_lift_phi / _rate: per spanwise strip of blade 0, the vertical pressure force; the steady strip
    lifts from the panel solution differentiate to strip_lift_phi (Bernoulli is quadratic in mu, so a
    central difference is exact), they sum to the blade's vertical force, and the unsteady term is
    rho R^2 / m * A n_z on the strip's panels."""
    params, blade, aero, q0 = case
    sl, lin, _ = linearised
    surf, panels = sl.model.surface, sl.model.panels
    vb = bem.rotor_surface_velocity(panels.centroids)
    strips = np.unique(surf.strip[(surf.strip >= 0) & (surf.blade == 0)])
    assert lin.strip_lift_phi.shape == (strips.size, sl.model.system.A11.shape[0])

    def strip_lift(mu):
        p = loads.surface_pressure(surf, panels.centroids, panels.normals, mu, vb)
        f = loads.panel_forces(panels.areas, panels.normals, p)
        return np.array([params.density_ratio * f[(surf.strip == j) & (surf.blade == 0), 2].sum() for j in strips])

    mu0 = sl.solution.mu_body
    dmu = np.random.default_rng(5).standard_normal(mu0.size) * 1e-2
    fd = (strip_lift(mu0 + dmu) - strip_lift(mu0 - dmu)) / 2
    np.testing.assert_allclose(lin.strip_lift_phi[:, :mu0.size] @ dmu, fd, rtol=1e-9, atol=1e-12 * np.abs(fd).max())
    on = np.flatnonzero((surf.blade == 0) & (surf.strip == strips[2]))
    np.testing.assert_allclose(lin.strip_lift_phi_rate[2, on], params.density_ratio * panels.areas[on]
                               * panels.normals[on, 2], rtol=1e-12)
    assert np.all(lin.strip_lift_phi_rate[np.arange(strips.size) != 2][:, on] == 0)


def test_blade_velocity_ablation_drops_exactly_its_terms_and_the_source_term_damps_flap(case):
    """linearize_panel(blade_velocity=...) keeps E3 q' (rhs_y) and F_A4 q' (force_y) by default and drops the
    ones the paper's printed equations omit; nothing else changes.  THEORY §4.5: E3 (the blade's own velocity
    in the source strengths) is what produces the aerodynamic flap damping, so without it the flap root loses
    most of its damping (measured on this coarse case at 8 deg: flap Re s -0.23 per rev with E3, -0.10 without)."""
    from rotorcore.aeroelastic3d import (BLADE_VELOCITY_TERMS, direct_wake_space, linearize_panel, panel_roots,
                                         solve_panel_equilibrium)
    from pipeline.config import BLADE_VELOCITY_TERMS as CONFIG_TERMS
    assert CONFIG_TERMS == BLADE_VELOCITY_TERMS
    params, blade, aero, q0 = case
    peq = solve_panel_equilibrium(blade, aero, initial=q0)
    lins = {v: linearize_panel(blade, aero, peq, blade_velocity=v) for v in BLADE_VELOCITY_TERMS}
    full = lins["all"].loads
    assert np.max(np.abs(full.rhs_y)) > 0 and np.max(np.abs(full.force_y)) > 0
    for v, lin in lins.items():
        assert lin.blade_velocity == v
        kept = {"rhs_y": v in ("all", "source"), "force_y": v in ("all", "bernoulli")}
        for name, keep in kept.items():
            np.testing.assert_array_equal(getattr(lin.loads, name), getattr(full, name) if keep else 0.0)
        for name in ("rhs_q", "force_q", "force_phi", "force_phi_rate"):
            np.testing.assert_array_equal(getattr(lin.loads, name), getattr(full, name))
    flap = {}
    for v in ("all", "bernoulli"):
        roots = panel_roots(lins[v], blade, direct_wake_space(lins[v]), coupling_steps=5)
        flap[v] = next(r.s for r in roots if r.mode == "flap")
    assert flap["all"].real < 0 and flap["bernoulli"].real > 0.5 * flap["all"].real, flap
    with pytest.raises(ValueError, match="blade_velocity"):
        linearize_panel(blade, aero, peq, blade_velocity="paper")
