"""Audit tests (mutation audit of rotorcore.aero.panel_aero): the virtual displacements delta r_i are the
derivative of the deflected surface in q (THEORY §4.4: psi^v y + psi^w z + psi^phi x cross (r - r_EA)), on every
blade of a 3-blade rotor; force_y is the q' derivative of the Bernoulli loads at frozen mu."""

import math

import numpy as np
import pytest

from rotorcore.aero import bem, kernels, loads
from rotorcore.aero.panel_aero import PanelAerodynamics, PanelSettings
from rotorcore.params import RotorParameters
from rotorcore.structure.beam import BladeModel


def _surface_derivative(aero, blade, q, j, h=1e-6):
    cp = kernels.panel_set(bem.oriented(aero.surface(blade, q + h * np.eye(blade.n_dof)[j]).corners)).centroids
    cm = kernels.panel_set(bem.oriented(aero.surface(blade, q - h * np.eye(blade.n_dof)[j]).corners)).centroids
    return (cp - cm) / (2 * h)


@pytest.mark.parametrize("n_blades", [2, 3])
def test_modal_displacements_are_the_derivative_of_the_deflected_surface(n_blades):
    """delta r_i at the panel centroids = d(centroid)/dq_i of the surface ``PanelAerodynamics.surface`` builds
    (sections translated by v, w and twisted about the deflected quarter chord), on every blade (all blades move
    alike): checks the torsion arm r - r_EA about the *deflected* axis, its sign, and the blade-frame rotations.
    The centroid moves with the corner average of psi(x) x arm, not psi at the centroid: a second-order
    difference in the strip width, held to 3 % of the column norm."""
    params = RotorParameters(n_blades=n_blades, omega_v=1.2, omega_w=1.15, omega_phi=2.5)
    blade = BladeModel(params, n_lag=2, n_flap=2, n_torsion=2)
    settings = PanelSettings(n_chord=8, n_span=12)
    aero = PanelAerodynamics(params, settings, math.radians(8.0), wake=None)
    q = np.zeros(blade.n_dof)
    q[blade.flap_slice] = [0.06, -0.01]          # tip flap of order a chord: r_EA far from the undeflected axis
    q[blade.lag_slice] = [-0.03, 0.005]
    q[blade.torsion_slice] = [0.02, -0.01]
    surf = aero.surface(blade, q)
    cent = kernels.panel_set(bem.oriented(surf.corners)).centroids
    disp = aero.modal_displacements(blade, q, surf, cent)
    strip = surf.strip >= 0                       # the caps' centroids sit off the clipped station x
    for j in range(blade.n_dof):
        fd = _surface_derivative(aero, blade, q, j)
        for k in range(n_blades):
            sel = strip & (surf.blade == k)
            err = np.linalg.norm(disp[j, sel] - fd[sel])
            assert err < 0.03 * np.linalg.norm(fd[sel]), (j, k, err / np.linalg.norm(fd[sel]))


@pytest.fixture(scope="module")
def case(coarse_flutter_case):
    return coarse_flutter_case(n_chord=12, dpsi_deg=15.0, pitch_deg=8.0)


def test_force_y_is_the_rate_derivative_of_the_bernoulli_loads(case):
    """force_y = dQ/dq' at frozen mu (F_A4, the blade velocity in Bernoulli): a central difference with a finite
    q' step of the loads from surface_pressure with V_b = Omega x r + sum_i q'_i delta r_i (quadratic in q', so
    the central difference is exact up to rounding)."""
    params, blade, aero, q0 = case
    sl = aero.steady_loads(blade, q0)
    lin = aero.linearize(blade, q0, sl.solution.mu_body, sl.model)
    surf, panels = sl.model.surface, sl.model.panels
    disp = aero.modal_displacements(blade, q0, surf, panels.centroids)

    def gen(qd):
        vb = bem.rotor_surface_velocity(panels.centroids, np.einsum("i,ink->nk", qd, disp))
        p = loads.surface_pressure(surf, panels.centroids, panels.normals, sl.solution.mu_body, vb)
        f = loads.panel_forces(panels.areas, panels.normals, p)
        on0 = surf.blade == 0
        return params.density_ratio * np.einsum("ink,nk->i", disp[:, on0], f[on0])

    h = 1e-2
    fd = np.column_stack([(gen(h * e) - gen(-h * e)) / (2 * h) for e in np.eye(blade.n_dof)])
    np.testing.assert_allclose(lin.force_y, fd, rtol=1e-6, atol=1e-9 * np.abs(fd).max())


def test_force_phi_rate_is_the_mu_dot_derivative_of_the_loads_and_the_caps_carry_none(case):
    """force_phi_rate = dQ/d(dmu/dpsi): central difference of the projected loads from surface_pressure with a
    random mu_dot (linear in it); the end caps carry no pressure (``loads.surface_pressure``), so their columns
    (and the Kutta/wake columns) are zero."""
    params, blade, aero, q0 = case
    sl = aero.steady_loads(blade, q0)
    lin = aero.linearize(blade, q0, sl.solution.mu_body, sl.model)
    surf, panels = sl.model.surface, sl.model.panels
    vb = bem.rotor_surface_velocity(panels.centroids)
    disp = aero.modal_displacements(blade, q0, surf, panels.centroids)
    mu0 = sl.solution.mu_body
    on0 = surf.blade == 0

    def gen(mudot):
        p = loads.surface_pressure(surf, panels.centroids, panels.normals, mu0, vb, mudot)
        f = loads.panel_forces(panels.areas, panels.normals, p)
        return params.density_ratio * np.einsum("ink,nk->i", disp[:, on0], f[on0])

    dm = np.random.default_rng(3).standard_normal(mu0.size) * 1e-2
    fd = (gen(dm) - gen(-dm)) / 2
    np.testing.assert_allclose(lin.force_phi_rate[:, :mu0.size] @ dm, fd, rtol=1e-9, atol=1e-12 * np.abs(fd).max())
    caps = np.flatnonzero(surf.strip < 0)
    assert caps.size and np.all(lin.force_phi_rate[:, caps] == 0.0)
    assert np.all(lin.force_phi_rate[:, mu0.size:] == 0.0)


def test_differential_phasing_is_blade_one_moving_minus_q(case):
    """phasing="differential" (two blades, blade 1 moves -q): by superposition of the source perturbations,
    (rhs_coll + rhs_diff) / 2 is blade 0 moving alone and (rhs_coll - rhs_diff) / 2 blade 1 alone; sigma = n . V_b
    on a panel depends on its own blade only, so each is -B[:, blade] d sigma_blade / dq (central differences of
    the source strengths).  The loads on blade 0 at frozen mu do not change with the phasing.  Three blades are
    refused."""
    params, blade, aero, q0 = case
    sl = aero.steady_loads(blade, q0)
    coll = aero.linearize(blade, q0, sl.solution.mu_body, sl.model)
    diff = aero.linearize(blade, q0, sl.solution.mu_body, sl.model, phasing="differential")
    sys0, surf = sl.model.system, sl.model.surface
    nb = sys0.n_body

    def sigma(q):
        s = aero.surface(blade, q)
        panels = kernels.panel_set(bem.oriented(s.corners))
        return bem.source_strength(panels, bem.rotor_surface_velocity(panels.centroids))

    h = 1e-6
    dsig = np.column_stack([(sigma(q0 + h * e) - sigma(q0 - h * e)) / (2 * h) for e in np.eye(blade.n_dof)])
    for k, half in ((0, 0.5 * (coll.rhs_q + diff.rhs_q)), (1, 0.5 * (coll.rhs_q - diff.rhs_q))):
        alone = dsig * (surf.blade == k)[:, None]
        expected = -sys0.source_influence @ alone
        np.testing.assert_allclose(half[:nb], expected, rtol=1e-5, atol=1e-6 * np.abs(expected).max())
        assert np.all(half[nb:] == 0.0)
    assert np.abs(0.5 * (coll.rhs_q - diff.rhs_q)).max() > 1e-3 * np.abs(coll.rhs_q).max()
    # the rate terms: sigma = n . (Omega x r + sum_i q'_i delta r_i) is linear in q', d sigma / dq'_i = n . delta r_i
    panels = sl.model.panels
    dsig_y = np.einsum("ink,nk->ni", aero.modal_displacements(blade, q0, surf, panels.centroids), panels.normals)
    for k, half in ((0, 0.5 * (coll.rhs_y + diff.rhs_y)), (1, 0.5 * (coll.rhs_y - diff.rhs_y))):
        expected = -sys0.source_influence @ (dsig_y * (surf.blade == k)[:, None])
        np.testing.assert_allclose(half[:nb], expected, rtol=1e-6, atol=1e-8 * np.abs(expected).max())
    for name in ("force_q", "force_y", "force_phi", "force_phi_rate"):
        np.testing.assert_array_equal(getattr(diff, name), getattr(coll, name))

    three = RotorParameters(n_blades=3, omega_v=1.2, omega_w=1.15, omega_phi=2.5)
    aero3 = PanelAerodynamics(three, aero.settings, aero.pitch, wake=None)
    with pytest.raises(ValueError, match="two blades"):
        aero3.linearize(BladeModel(three, n_lag=2, n_flap=2, n_torsion=2), q0, None, None, phasing="differential")
    with pytest.raises(ValueError, match="phasing"):
        aero.linearize(blade, q0, sl.solution.mu_body, sl.model, phasing="cyclic")


def test_dynamic_system_raises_the_decay_just_until_the_margin_is_met():
    """dynamic_system raises the last-row decay *until* the wake-only system has |z| <= 1 - last_row_margin
    (a secant on max|z| - (1 - margin), ``mrom.stabilise_last_row``): on the coarse Table-1 rotor at 1 deg
    (floored wake, max|z| 1.004 at the configured 1e-3) the result sits on the margin, not well inside it;
    last_row_margin=None returns the system itself."""
    import dataclasses

    from rotorcore.aero.panel_aero import dynamic_system, hover_wake
    from rotorcore.mrom import wake_only_system

    params = RotorParameters()
    settings = PanelSettings(n_chord=12, n_span=6, dpsi=math.radians(10.0), min_wake_thrust=2.5e-4)
    system = hover_wake(params, settings, math.radians(1.0)).model.system

    def max_z(sy):
        return float(np.max(np.abs(np.linalg.eigvals(wake_only_system(sy).transition_dense))))

    assert max_z(system) > 1.0
    raised = dynamic_system(system, settings)
    m = settings.last_row_margin
    assert 1.0 - 1.2 * m < max_z(raised) <= 1.0 - m + 1e-9
    assert raised.layout.last_row_factor < system.layout.last_row_factor
    assert dynamic_system(system, dataclasses.replace(settings, last_row_margin=None)) is system


@pytest.mark.parametrize("field, bad", [
    ("wake_model", "vortex"), ("n_chord", 15), ("n_chord", 2), ("n_span", 1), ("root_cutout", 0.95),
    ("dpsi", 0.0), ("dpsi", math.radians(45.0)), ("n_revolutions", 0.0), ("far_revolutions", -1.0),
    ("core_radius_over_chord", 0.0), ("core_growth_a1", -1e-4), ("core_growth_a1", 0.02),
    ("last_row_margin", 0.0), ("last_row_margin", 0.2), ("free_wake_rollup", 0.0), ("free_wake_relaxation", 0.0),
    ("free_wake_relaxation", 1.5), ("free_wake_iterations", 0), ("free_wake_iterations", 2.5),
    ("kutta_fraction", 0.0), ("kutta_fraction", 1.5), ("blend_age", 0.0), ("blend_age", float("nan"))])
def test_panel_settings_refuse_values_outside_their_documented_ranges(field, bad):
    """Every documented range of PanelSettings (its docstring and field checks) refuses a value outside it,
    naming the field."""
    with pytest.raises(ValueError, match=field):
        PanelSettings(**{field: bad})
