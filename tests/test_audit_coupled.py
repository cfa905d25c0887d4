"""Audit tests of rotorcore.coupled (THEORY §5.3): the sign and placement of every panel-load term against
the continuous equations they discretise, and the steady (z = 1) exactness of a statically corrected MROM in
the coupled system.  Synthetic matrices only (fast)."""

import math
from types import SimpleNamespace

import numpy as np
import pytest
import scipy.linalg as sla

from rotorcore.coupled import PanelLoadLinearization, assemble_coupled
from rotorcore.mrom import DirectWake, ModalWake, wake_eigenbasis, wake_only_system
from synthetic_panel import synthetic_panel


def _structure(n, rng):
    """Symmetric positive M, K and a damping C (n x n), as a LinearSystem-like namespace."""
    a = rng.standard_normal((n, n))
    m = np.eye(n) + 0.1 * (a @ a.T)
    k = np.diag(np.linspace(1.0, 6.0, n)) + 0.05 * (a + a.T)
    c = 0.05 * np.eye(n) + 0.02 * rng.standard_normal((n, n))
    return SimpleNamespace(M=m, C=c, K=k)


def _panel(n_strips, n_rows, rng, wake_strength):
    return synthetic_panel(n_strips, n_rows, rng, wake_strength, last_row_factor=1 - 1e-3)


def _aero(panel, n, rng, scale=0.3):
    nb = panel.A11.shape[0]
    lu = sla.lu_factor(panel.A11)
    return PanelLoadLinearization(
        rhs_q=scale * rng.standard_normal((nb, n)), rhs_y=scale * rng.standard_normal((nb, n)),
        force_q=scale * rng.standard_normal((n, n)), force_y=scale * rng.standard_normal((n, n)),
        force_phi=scale * rng.standard_normal((n, nb)), force_phi_rate=scale * rng.standard_normal((n, nb)),
        a11_solve=lambda b: sla.lu_solve(lu, b))


def test_without_wake_feedback_the_coupled_roots_are_the_crank_nicolson_images_of_the_continuous_ones():
    """With A12 = 0 the body potential is Phi_b = U_q q + U_y q' (U = A11^-1 dw_b/d(q, q')), and the loads
    F_q q + F_y q' + F_Phi Phi_b + F_Phidot Phi_b' turn M q'' + C q' + K q = Q into
        (M - F_Phidot U_y) q'' + (C - F_y - F_Phi U_y - F_Phidot U_q) q' + (K - F_q - F_Phi U_q) q = 0.
    The scheme of THEORY §5.3 is exactly the trapezoidal rule of that system (F_Phidot (Phi^{n+1} - Phi^n)/h
    = F_Phidot (U_q (y^{n+1} + y^n)/2 + U_y (y^{n+1} - y^n)/h) by the q-row), so its structural multipliers are
    z = (1 + s h/2) / (1 - s h/2) of the continuous roots s, to round-off."""
    rng = np.random.default_rng(11)
    n, h = 3, math.radians(5.0)
    structure = _structure(n, rng)
    panel = _panel(2, 6, rng, wake_strength=0.0)
    aero = _aero(panel, n, rng)
    system = assemble_coupled(structure, aero, DirectWake(wake_only_system(panel)).state_space(dense=True), h)
    z = system.multipliers()[0]
    u_q, u_y = np.linalg.solve(panel.A11, aero.rhs_q), np.linalg.solve(panel.A11, aero.rhs_y)
    m = structure.M - aero.force_phi_rate @ u_y
    c = structure.C - aero.force_y - aero.force_phi @ u_y - aero.force_phi_rate @ u_q
    k = structure.K - aero.force_q - aero.force_phi @ u_q
    state = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])
    s = np.linalg.eigvals(state)
    assert np.max(np.abs(s.imag)) > 0.1 and np.ptp(s.real) > 0.01      # oscillatory, distinct dampings
    for zc in (1 + s * h / 2) / (1 - s * h / 2):
        assert np.min(np.abs(z - zc)) < 1e-10 * abs(zc)


def _steady_schur(system):
    """(L - R) of the pencil with the wake states eliminated: the map from a steady (q, y) to the residual of
    the structural rows at X^{n+1} = X^n (the coupled system's steady, z = 1, response)."""
    left, right = system.pencil()
    d = left - right
    nx = system.n_wake_state
    return d[nx:, nx:] - d[nx:, :nx] @ np.linalg.solve(d[:nx, :nx], d[:nx, nx:])


@pytest.mark.parametrize("n_modes", [2, 6])
def test_statically_corrected_mrom_has_the_direct_steady_response_in_the_coupled_system(n_modes):
    """THEORY §5.2: with the static correction the steady response is exact for any r.  In the coupled
    system that is the z = 1 Schur complement of the pencil (the steady aeroelastic stiffness), which must
    equal the direct wake's; a truncated uncorrected MROM misses it."""
    rng = np.random.default_rng(4)
    n, h = 3, math.radians(5.0)
    structure = _structure(n, rng)
    panel = _panel(3, 16, rng, wake_strength=0.4)
    wake = wake_only_system(panel)
    aero = _aero(panel, n, rng)
    basis = wake_eigenbasis(wake, method="dense")
    direct = _steady_schur(assemble_coupled(structure, aero, DirectWake(wake).state_space(dense=True), h))
    corrected = ModalWake(wake, basis, n_modes, static_correction=True)
    assert corrected.n_modes < wake.n_wake
    reduced = _steady_schur(assemble_coupled(structure, aero, corrected.state_space(), h))
    np.testing.assert_allclose(reduced, direct, rtol=0, atol=1e-10 * np.abs(direct).max())
    plain = _steady_schur(assemble_coupled(structure, aero,
                                           ModalWake(wake, basis, n_modes, static_correction=False).state_space(), h))
    assert np.abs(plain - direct).max() > 1e-4 * np.abs(direct).max()


@pytest.mark.parametrize("dpsi", [0.0, -0.1, float("nan"), float("inf")])
def test_a_non_positive_or_non_finite_time_step_is_refused(dpsi):
    rng = np.random.default_rng(0)
    panel = _panel(2, 4, rng, wake_strength=0.1)
    space = DirectWake(wake_only_system(panel)).state_space(dense=True)
    with pytest.raises(ValueError, match="positive time step"):
        assemble_coupled(_structure(2, rng), _aero(panel, 2, rng), space, dpsi)
