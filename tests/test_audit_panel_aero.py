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
